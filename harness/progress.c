/* progress.c: progress lines and the progress bar of a study (see progress.h).
 * The time left is a cost model (progress.h): per spec a fixed start-up per cell
 * plus a per-vertex rate, a prior (the table below) replaced by the measurements
 * as vertices accumulate; the same for making the meshes.  HARNESS_PROGRESS_TRACE
 * = FILE writes one line per mesh and per cell (vertices, seconds, elapsed, the
 * model's time left), the record the test group eta replays.                    */
#include "progress.h"

#include "hx.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <time.h>
#include <unistd.h>

int progress_auto(int quiet, FILE *fp)
{
    if (quiet)
        return PROGRESS_NONE;
    const char *env = getenv("HARNESS_PROGRESS");
    if (env && strcmp(env, "bar") == 0)
        return PROGRESS_BAR;
    if (env && strcmp(env, "lines") == 0)
        return PROGRESS_LINES;
    if (env && strcmp(env, "none") == 0)
        return PROGRESS_NONE;
    /* Under make (possibly -j, several cells at once) a log reads better than bars. */
    if (getenv("MAKELEVEL"))
        return PROGRESS_LINES;
    return isatty(fileno(fp)) ? PROGRESS_BAR : PROGRESS_LINES;
}

/* The planned vertex count of a mesh (0 when it cannot be planned). */
double progress_vertices(const run_exp *x, int sfi, int mi, int si)
{
    samp_info info;
    return run_plan_mesh(x, sfi, mi, si, &info) == HX_OK ? (double) info.nv : 0.0;
}

const char *progress_duration(double d, char *buf)
{
    if (!isfinite(d) || d < 0.0)
        snprintf(buf, 16, "--");
    else if (d < 59.5)
        snprintf(buf, 16, "%.0fs", d);
    else if (d < 3600.0 - 0.5)
        snprintf(buf, 16, "%dm%02ds", (int) (d + 0.5) / 60, (int) (d + 0.5) % 60);
    else if (d < 100.0 * 3600.0)
        snprintf(buf, 16, "%dh%02dm", (int) (d / 3600.0), (int) fmod(d / 60.0, 60.0));
    else
        snprintf(buf, 16, ">99h");
    return buf;
}

static double fraction(const progress *p)
{
    return p->total > 0.0 ? fmin(1.0, p->done / p->total) : 0.0;
}

/* ---- the cost model (progress.h) ---------------------------------------------- */

/* CPU seconds of the process (all threads). */
static double cpu_now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return 0.0;
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

/* The prior rates b0: each registered estimator's compute time per vertex, one
 * thread (the process's CPU time of compute: robust on a loaded machine; cells run
 * with all threads, but on this shared machine they were not faster), median of 5
 * runs on the perturbed exp graph of 200 596 vertices, in ns, measured by
 *     bin/bench --sizes 200000 --repeats 5 --no-samplers
 * on this 2-core machine (AMD EPYC) on 2026-12-18.  PROGRESS_PER_QUANTITY and
 * PROGRESS_MESH_RATE come from a recorded run of experiments/normals.exp
 * (results/reference/progress/normals.trace; CPU seconds of a cell less the
 * table's time, median over its five normal estimators at the two largest
 * sizes: 0.6 us per vertex for its one quantity; a mesh's CPU seconds, 1.25 and
 * 1.45 us per vertex at the largest size), a study the test group eta does not
 * replay.  An estimator missing here gets the table's median; a faster or
 * slower processor scales every rate, which the measurements correct as the
 * vertices accumulate (a busier machine is the share, progress.h).              */
static const struct {
    const char *name;
    double ns;
} prior_ns[] = {
    {"angle_defect_barycentric", 139}, {"angle_defect_mixed", 64}, {"angle_defect_voronoi", 69},
    {"bsw", 3504},                     {"cotan_mixed", 60},        {"cotan_voronoi", 56},
    {"euler_fit", 1469},               {"gi_cubic", 394},          {"iccm", 221},
    {"jet", 772},                      {"jet2", 488},              {"jet3", 761},
    {"normal_angle", 180},             {"normal_area", 15},        {"normal_max", 42},
    {"normal_meancurv", 134},          {"normal_uniform", 59},     {"quadric", 307},
    {"rusinkiewicz", 266},             {"stable_gauss", 3011},     {"stable_mean", 1634},
    {"stable_tensor", 3036},           {"tangent", 35},            {"tangent_beta", 233},
    {"tangent_gauss", 366},            {"tangent_gauss_beta", 357}, {"taubin", 110},
    {"taubin_quad", 408},              {"taubin_quad_beta", 400},  {"uniform", 11},
};
enum { NPRIOR = sizeof prior_ns / sizeof prior_ns[0] };
#define PRIOR_MEDIAN_NS 266.0 /* the median of prior_ns */

static double prior_of(const estimator *e)
{
    for (int i = 0; e && i < NPRIOR; i++)
        if (strcmp(prior_ns[i].name, e->name) == 0)
            return prior_ns[i].ns * 1e-9;
    return PRIOR_MEDIAN_NS * 1e-9;
}

double progress_prior_rate(const est_spec *s, int nq)
{
    double r = prior_of(s ? s->e : NULL);
    if (s && s->normal)
        r += prior_of(s->normal);
    return r + nq * PROGRESS_PER_QUANTITY;
}

void progress_model_init(progress *p, int nsel, int nmesh, double vmesh)
{
    p->nsel = nsel < RUN_MAX ? nsel : RUN_MAX;
    p->nmesh = nmesh;
    p->vmesh = vmesh;
    p->total = vmesh * p->nsel;
    p->prior_v = PROGRESS_PRIOR_V;
    p->startup = PROGRESS_STARTUP;
    p->mesh_rate = PROGRESS_MESH_RATE;
    for (int k = 0; k < p->nsel; k++)
        p->rate0[k] = progress_prior_rate(NULL, 1);
}

void progress_model_prior(progress *p, int k, double secs_per_vertex)
{
    if (k >= 0 && k < p->nsel)
        p->rate0[k] = secs_per_vertex;
}

void progress_note_mesh(progress *p, double vertices, double planned, double secs, double cpu)
{
    p->wall_seen += secs;
    p->cpu_seen += cpu;
    double dv = vertices - planned;
    p->total += dv * p->nsel;
    p->vmesh += dv;
    p->vbuilt += vertices;
    p->nbuilt++;
    p->tmake += cpu;
    p->nmake += 1.0;
}

void progress_note_cell(progress *p, int k, double vertices, double secs, double cpu)
{
    p->wall_seen += secs;
    p->cpu_seen += cpu;
    p->done += vertices;
    if (k < 0 || k >= p->nsel)
        return;
    p->vdone[k] += vertices;
    p->ndone[k]++;
    p->twork[k] += fmax(0.0, cpu - p->startup);
}

/* Prior weight w (vertices) and rate r0 blended with measured work t over v
 * vertices; without a prior (w = 0) and without data, NaN.                      */
static double blend(double w, double r0, double t, double v)
{
    return w + v > 0.0 ? (r0 * w + t) / (w + v) : (double) NAN;
}

double progress_model_left(const progress *p)
{
    int any = 0;
    for (int k = 0; k < p->nsel; k++)
        any |= p->ndone[k] > 0;
    if (!any)   /* nothing to scale the work by yet: "--" */
        return (double) NAN;
    double left = 0.0;
    for (int k = 0; k < p->nsel; k++) {
        double b = blend(p->prior_v, p->rate0[k], p->twork[k], p->vdone[k]);
        if (!isfinite(b)) /* no prior and not run yet: the mean rate of those that ran */
            b = 0.0;
        left += p->startup * fmax(0.0, (double) (p->nmesh - p->ndone[k])) + b * fmax(0.0, p->vmesh - p->vdone[k]);
    }
    if (p->prior_v == 0.0) {  /* without a prior, a spec not run yet costs the others' mean */
        double tw = 0.0, vw = 0.0;
        for (int k = 0; k < p->nsel; k++) {
            tw += p->twork[k];
            vw += p->vdone[k];
        }
        for (int k = 0; k < p->nsel; k++)
            if (p->ndone[k] == 0 && vw > 0.0)
                left += tw / vw * fmax(0.0, p->vmesh - p->vdone[k]);
    }
    double m = blend(p->prior_v, p->mesh_rate, p->tmake, p->vbuilt);
    if (isfinite(m))
        left += m * fmax(0.0, p->vmesh - p->vbuilt);
    /* CPU seconds of work to wall seconds: the cores the run has had so far. */
    double share = p->wall_seen > 0.0 && p->cpu_seen > 0.0 ? p->cpu_seen / p->wall_seen : 1.0;
    return left / share;
}

/* Seconds left now: the model, less what the running cell has already spent. */
static double time_left(const progress *p)
{
    double left = progress_model_left(p);
    if (isfinite(left) && p->tstart > 0.0)
        left -= fmin(left, hx_now() - p->tstart);
    return left;
}

/* "12% 3m07s left": into buf[64]. */
static const char *state(const progress *p, char *buf)
{
    char d[16];
    double left = time_left(p);
    snprintf(buf, 64, "%3.0f%%, %s left", 100.0 * fraction(p), progress_duration(left, d));
    return buf;
}

static void on_mesh(void *ctx, const run_event *ev)
{
    progress *p = ctx;
    const run_exp *x = p->x;
    /* Replace this mesh's planned vertex count by the real one; the mesh took the
     * time since the last cell (or the start).                                   */
    double now = hx_now();
    double cpu = cpu_now();
    double planned = progress_vertices(x, ev->sfi, ev->mi, ev->si);
    progress_note_mesh(p, (double) ev->vertices, planned, now - p->tmark, cpu - p->cmark);
    if (p->trace)
        fprintf(p->trace, "mesh %zu %.0f %.6f %.6f %.6f %.6f\n", ev->vertices, planned, now - p->tmark,
                cpu - p->cmark, now - p->t0, progress_model_left(p));
    p->tmark = now;
    p->cmark = cpu;
    if (p->mode == PROGRESS_LINES) {
        char st[64];
        fprintf(p->fp, "%s: %s rho %g h = %g (%s, %zu vertices), seed %lu  [mesh %d/%d, %s]\n",
                ev->study, ev->surface, ev->rho, ev->h, ev->shape, ev->vertices, ev->seed,
                ev->mesh + 1, ev->nmesh, state(p, st));
    }
}

/* Terminal width of fp (80 if unknown; no limit when fp is not a terminal). */
static int columns(FILE *fp)
{
    struct winsize ws;
    if (!isatty(fileno(fp)))
        return 1 << 16;
    if (ioctl(fileno(fp), TIOCGWINSZ, &ws) == 0 && ws.ws_col >= 20)
        return ws.ws_col;
    return 80;
}

/* "42% [######..........] 1m05s left  expgraph rho 0.3 h 0.016 seed 1 tangent@exact
 * (mesh 3/6, est 1/3)", cut to the terminal's width so "\r" can redraw it.          */
static void draw(progress *p, const run_event *ev)
{
    enum { BAR = 16 };
    char bar[BAR + 1], d[16], line[1024];
    double f = fraction(p);
    double left = time_left(p);
    int fill = (int) (BAR * f + 0.5);
    for (int i = 0; i < BAR; i++)
        bar[i] = i < fill ? '#' : '.';
    bar[BAR] = '\0';
    snprintf(line, sizeof line, "%3.0f%% [%s] %s left  %s rho %g h %g seed %lu %s  (mesh %d/%d, est %d/%d)",
             100.0 * f, bar, progress_duration(left, d), ev->surface, ev->rho, ev->h, ev->seed, ev->spec,
             ev->mesh + 1, ev->nmesh, ev->spec_index + 1, ev->nspec);
    /* Too wide for the terminal: drop the bar, then the mesh counters, never the
     * cell's names (a line longer than the terminal wraps and "\r" cannot redraw
     * it, so as the last resort the line is cut at the end).                    */
    int w = columns(p->fp) - 1;
    if ((int) strlen(line) > w)
        snprintf(line, sizeof line, "%3.0f%% %s left  %s rho %g h %g seed %lu %s  (%d/%d)", 100.0 * f,
                 progress_duration(left, d), ev->surface, ev->rho, ev->h, ev->seed, ev->spec, ev->mesh + 1,
                 ev->nmesh);
    if ((int) strlen(line) > w)
        snprintf(line, sizeof line, "%3.0f%% %s  %s h %g %s", 100.0 * f, progress_duration(left, d), ev->surface,
                 ev->h, ev->spec);
    if (w < (int) sizeof line)
        line[w] = '\0';
    /* \r back to column 0, ESC[K erases the rest of the previous line. */
    fprintf(p->fp, "\r%s\033[K", line);
    fflush(p->fp);
    p->drawn = 1;
}

static void clear(progress *p)
{
    if (p->drawn) {
        fprintf(p->fp, "\r\033[K");
        fflush(p->fp);
        p->drawn = 0;
    }
}

static void on_cell(void *ctx, const run_event *ev, int done)
{
    progress *p = ctx;
    if (!done) {
        p->tstart = hx_now();
        if (p->mode == PROGRESS_BAR)
            draw(p, ev);
        return;
    }
    /* The cell's time runs from the previous event, so that what happens between
     * cells (its normal source, scoring the previous cell) is charged too.       */
    double now = hx_now(), cpu = cpu_now();
    progress_note_cell(p, ev->spec_index, (double) ev->vertices, now - p->tmark, cpu - p->cmark);
    if (p->trace)
        fprintf(p->trace, "cell %d %zu %.6f %.6f %.6f %.6f\n", ev->spec_index, ev->vertices, now - p->tmark,
                cpu - p->cmark, now - p->t0, progress_model_left(p));
    p->tstart = 0.0;
    p->tmark = now;
    p->cmark = cpu;
    /* The rows come next; when they go to the same terminal, give them a clean line. */
    if (p->mode == PROGRESS_BAR && isatty(STDOUT_FILENO))
        clear(p);
}

run_monitor progress_start(progress *p, int mode, FILE *fp, const run_exp *x, const char *only)
{
    memset(p, 0, sizeof *p);
    p->mode = mode;
    p->fp = fp;
    p->t0 = p->tmark = hx_now();
    p->cmark = cpu_now();
    int nsel = 0;
    for (int i = 0; i < x->nspec; i++)
        nsel += !only || strcmp(only, x->spec_text[i]) == 0 || strcmp(only, x->spec[i].label) == 0;
    double vmesh = 0.0;
    int per = x->nrho * x->nsigma * x->npower * x->nseed, nmesh = 0;
    for (int sfi = 0; sfi < x->nsurf; sfi++)
        for (int mi = 0; mi < x->nsamp; mi++)
            for (int si = 0; si < x->nsize; si++) {
                vmesh += progress_vertices(x, sfi, mi, si) * per;
                nmesh += per;
            }
    progress_model_init(p, nsel, nmesh, vmesh);
    for (int i = 0, k = 0; i < x->nspec && k < p->nsel; i++)
        if (!only || strcmp(only, x->spec_text[i]) == 0 || strcmp(only, x->spec[i].label) == 0) {
            unsigned qs = run_kind_quantities(x->spec[i].e->kind);
            if (x->quantities)
                qs &= x->quantities;
            int nq = 0;
            for (int q = 0; q < Q_COUNT; q++)
                nq += (qs >> q) & 1u;
            progress_model_prior(p, k++, progress_prior_rate(&x->spec[i], nq));
        }
    p->x = x;
    const char *tr = getenv("HARNESS_PROGRESS_TRACE");
    if (tr && *tr && mode != PROGRESS_NONE) {
        p->trace = fopen(tr, "w");
        if (p->trace)
            fprintf(p->trace, "# progress trace of %s: study %s, %d estimators, %d meshes, %.0f planned vertices\n"
                    "# mesh VERTICES PLANNED SECS CPU ELAPSED LEFT / cell K VERTICES SECS CPU ELAPSED LEFT\n",
                    x->path, x->name, nsel, nmesh, vmesh);
    }
    run_monitor mon = {NULL, NULL, NULL};
    if (mode != PROGRESS_NONE) {
        mon.mesh = on_mesh;
        mon.cell = on_cell;
        mon.ctx = p;
    }
    return mon;
}

void progress_finish(progress *p)
{
    clear(p);
    if (p->trace)
        fclose(p->trace);
    p->trace = NULL;
}
