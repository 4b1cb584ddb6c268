/* progress.c: progress lines and the progress bar of a study (see progress.h).
 * The time left is a cost model (progress.h): per estimator, a fixed start-up per
 * cell plus a per-vertex rate, fitted by least squares on the cells it has run;
 * the same for making the meshes.                                               */
#include "progress.h"

#include "hx.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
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

static void fit_add(progress_fit *f, double v, double t)
{
    if (f->n == 0.0 || v < f->vmin)
        f->vmin = v;
    if (f->n == 0.0 || v > f->vmax)
        f->vmax = v;
    if (f->n == 0.0 || t < f->tmin)
        f->tmin = t;
    f->n += 1.0;
    f->sv += v;
    f->st += t;
    f->svv += v * v;
    f->svt += v * t;
}

/* The least-squares line t = a + b v of f when f has two sizes (vmax > 1.01 vmin)
 * and the line is physical (a >= 0, b > 0); 0 otherwise.                        */
static int fit_line(const progress_fit *f, double *a, double *b)
{
    if (f->n < 2.0 || !(f->vmax > 1.01 * f->vmin))
        return 0;
    double d = f->n * f->svv - f->sv * f->sv;
    if (!(d > 0.0))
        return 0;
    double bb = (f->n * f->svt - f->sv * f->st) / d, aa = (f->st - bb * f->sv) / f->n;
    if (!(bb > 0.0) || !(aa >= 0.0))
        return 0;
    *a = aa;
    *b = bb;
    return 1;
}

/* a and b of f: its own line, else the start-up a0 (clamped below its shortest
 * time, when have_a0) or half its shortest time, and b the rest per vertex.     */
static void fit_cost(const progress_fit *f, int have_a0, double a0, double *a, double *b)
{
    if (fit_line(f, a, b))
        return;
    double aa = have_a0 ? fmin(a0, 0.9 * f->tmin) : 0.5 * f->tmin;
    *a = aa;
    *b = f->sv > 0.0 ? fmax(0.0, f->st - f->n * aa) / f->sv : 0.0;
}

static int cmp_dbl(const void *x, const void *y)
{
    double u = *(const double *) x, w = *(const double *) y;
    return (u > w) - (u < w);
}

void progress_model_init(progress *p, int nsel, int nmesh, double vmesh)
{
    p->nsel = nsel < RUN_MAX ? nsel : RUN_MAX;
    p->nmesh = nmesh;
    p->vmesh = vmesh;
    p->total = vmesh * p->nsel;
}

void progress_note_mesh(progress *p, double vertices, double planned, double secs)
{
    double dv = vertices - planned;
    p->total += dv * p->nsel;
    p->vmesh += dv;
    p->vbuilt += vertices;
    p->nbuilt++;
    fit_add(&p->make, vertices, secs);
}

void progress_note_cell(progress *p, int k, double vertices, double secs)
{
    p->done += vertices;
    if (k < 0 || k >= p->nsel)
        return;
    p->vdone[k] += vertices;
    p->ndone[k]++;
    fit_add(&p->cell[k], vertices, secs);
}

double progress_model_left(const progress *p)
{
    /* The start-up shared by estimators that cannot fit their own: the median
     * intercept of those that can.                                              */
    double ints[RUN_MAX], a, b;
    int ni = 0, nr = 0;
    for (int k = 0; k < p->nsel; k++)
        if (fit_line(&p->cell[k], &a, &b))
            ints[ni++] = a;
    qsort(ints, (size_t) ni, sizeof *ints, cmp_dbl);
    double a0 = ni ? (ni % 2 ? ints[ni / 2] : 0.5 * (ints[ni / 2 - 1] + ints[ni / 2])) : 0.0;
    double ak[RUN_MAX], bk[RUN_MAX], asum = 0.0, bsum = 0.0;
    for (int k = 0; k < p->nsel; k++)
        if (p->cell[k].n > 0.0) {
            fit_cost(&p->cell[k], ni > 0, a0, &ak[k], &bk[k]);
            asum += ak[k];
            bsum += bk[k];
            nr++;
        }
    if (nr == 0)
        return (double) NAN;
    double left = 0.0;
    for (int k = 0; k < p->nsel; k++) {
        int run = p->cell[k].n > 0.0;
        double cells = fmax(0.0, (double) (p->nmesh - p->ndone[k]));
        left += (run ? ak[k] : asum / nr) * cells + (run ? bk[k] : bsum / nr) * fmax(0.0, p->vmesh - p->vdone[k]);
    }
    if (p->make.n > 0.0) {
        fit_cost(&p->make, 0, 0.0, &a, &b);
        left += a * fmax(0.0, (double) (p->nmesh - p->nbuilt)) + b * fmax(0.0, p->vmesh - p->vbuilt);
    }
    return left;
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
    progress_note_mesh(p, (double) ev->vertices, progress_vertices(x, ev->sfi, ev->mi, ev->si), now - p->tmark);
    p->tmark = now;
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
    double now = hx_now();
    progress_note_cell(p, ev->spec_index, (double) ev->vertices, now - p->tmark);
    p->tstart = 0.0;
    p->tmark = now;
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
    p->x = x;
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
}
