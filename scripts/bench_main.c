/* bench_main.c: bin/bench, speed and memory of every registered estimator (make bench).
 *
 * Meshes: the perturbed exp graph of Figure 4 (expgraph, rho = 0.3, seed 1), sampled
 * by --sampler NAME (default grid, with its default parameters: main diagonal) at
 * h = sqrt(A / N), A = 3 x 4 = 12 the area of the parameter domain, so that the mesh
 * has about N vertices (grid side for the grid, sqrt(area / N) for the point sets).
 * Per size N (ascending):
 *   sample+build   samp_mesh (sampling, faces, one-rings, checks), R times with one
 *                  thread and R times with all threads
 *   rings          mesh_need_rings alone (after mesh_drop_derived; serial), R times
 *   truth          the exact truth at every vertex, as the runner holds it
 *                  (n, d1 nv by 3; H, K, k1, k2), R times
 *   touch          the floor of a one-ring loop: every vertex reads its normal and
 *                  the positions of its one-ring and writes three doubles (no
 *                  arithmetic to speak of), timed like an estimator (one thread and
 *                  all threads); tangent and the normals have targets relative to it
 *   every estimator of est_registry at its defaults, then the parameterised specs
 *                  of --specs (default BENCH_SPECS: jet(degree=4)), each with the
 *                  exact normal when it needs one: compute R times with one thread
 *                  and R times with all threads (omp_set_num_threads), outputs
 *                  allocated and NaN-filled once, timed by est_run_into (the one
 *                  caller of compute, estimators/estimator.h) after dropping the
 *                  mesh's shared quantities (mesh_drop_quantities: every run pays
 *                  for the mixed areas, ring faces, ... it asks for, as an estimator
 *                  of a study does; before, only the first run did, and the median
 *                  left them out): one-thread rows are
 *                  the calling thread's CPU time of compute (robust on a loaded
 *                  machine; est_timing's self: the process's CPU time also counted
 *                  the spinning idle workers of the all-threads row before, +40 ns
 *                  per vertex on the first runs at 1e5), all-threads rows its wall
 *                  time.
 * Time per vertex t = seconds / N; a row gives the median, min, max and the
 * quartiles q1, q3 over the R runs (the spread says how noisy the machine was).
 * R = 11 at N <= 2e4 (--repeats-small: short runs, where a thread that the
 * scheduler delays shows most), R = 5 (--repeats and --repeats-large); fewer when
 * the first run shows that R runs would exceed --budget seconds (default 6), but
 * never below 5 (BENCH_MINRUNS) unless R itself is smaller for every row a target
 * of the performance issue judges (one thread: the touch floor, sample+build and
 * every estimator with perf = 1 below, at every size, 1e7 included) and for the
 * rows of issue 7's targets alone (perf = 0: the tangent variants and the Taubin
 * tensors) below --large; those get 3 (BENCH_SLOWRUNS) from --large on, a median of
 * three as issue 7 asks.  The rows no target judges (rings, truth, estimators
 * without a target, every all-threads row) get 3 (BENCH_SLOWRUNS) at N >= 1e6
 * (--few-from), and the estimators' of those as many as fit the budget, at least
 * one (bsw, taking 3 s per run at 1e6, runs once; the fast one-ring estimators,
 * whose two-thread speed-up a target judges, keep their 3); the
 * all-threads rows of the estimators at N >= 5e6 (--large, which also sets where
 * --repeats-large and --skip-slow apply) get one run (BENCH_LARGEALLRUNS; their
 * repeats column says so).  So make bench stays near ten minutes.  At sizes
 * N >= 5e6 an
 * estimator slower than --skip-slow ns per vertex (default 1000, one thread) at the
 * previous size is skipped: its rows carry NaN and status "skipped"; every target
 * below is then still judged at the largest size where it was timed (1e6 at least),
 * and the summary says so.
 * Samplers (with the default sizes, or --sampler-sizes): every sampler of the
 * registry samples and builds the same surface at N = 1e5 and 1e6, R runs with one
 * thread, h chosen from each sampler's plan so that its mesh has about N vertices:
 * rows "sample+build:NAME" of kind "sampler" (as many of the R runs as fit
 * --budget, at least one: the point sets get one at 1e6, where a mesh takes 6 and
 * 10 s; no target judges them); a sampler that
 * does not support the surface is left out with a note on stdout (and a row with
 * status "unsupported").  --no-samplers skips this step.
 * With these defaults bin/bench's table took 352 s on this 2-core machine (load ~1;
 * the whole make bench with the peers, on a fresh clone with the build, 579 s; the
 * previous plan, five runs for issue 7's rows at 1e7 and three for the slow
 * estimators no target judges, 479 and 738 s).
 *
 * Memory, bytes per vertex:
 *   bytes_per_vertex (model) = the arrays a study of that estimator's quantities
 *   with exact normals holds while the estimator runs (one size, one seed):
 *     mesh  x 24 N + f 12 nf + ring_off 4 (N + 1)
 *           + ring 4 ring_off[N] + vflag N                        (mesh.c; the
 *           runner frees uv, 16 N, once the truth is stored; the sample+build
 *           rows count it; the ring faces, 4 ring_off[N], and the mesh's other
 *           shared quantities are made only for an estimator that asks for
 *           them, mesh_need_*, and are counted in rss only)
 *     truth the fields the study reads (run.c truth_needs): n 24 N when the
 *           estimator takes the exact normal or is a normal estimator; H 8 N
 *           (mean), K 8 N (gauss), H, K, k1, k2, d1 56 N (tensor)
 *     out   the est_out fields of the kind: normal 24 N, mean or gauss 8 N,
 *           tensor 56 N                                           (run.c out_alloc)
 *     err   8 N                                                   (run.c error array)
 *   rss_bytes_per_vertex = the peak resident set size while that estimator ran
 *     (VmHWM of /proc/self/status, reset by writing 5 to /proc/self/clear_refs
 *     just before; it includes the estimator's own scratch) divided by N.  The bench
 *     holds the arrays of the model (the truth other than n as one touched block)
 *     plus, always, the exact normals (24 N) and the process's small fixed part.
 *     It is exact at the largest sizes only: glibc maps blocks above 32 MB (4e6
 *     doubles) separately and unmaps them on free, while smaller freed blocks stay
 *     in its heap and still count.  NaN where the reset is not permitted.
 *
 * Also (stdout): how noisy the runs were (over the rows with >= 3 runs, one thread
 * and all threads apart: the median and the largest of q3/q1 and of max/min, naming
 * the noisiest row); the fitted exponent b of time ~ N^b per estimator and thread count
 * (met_order, a least-squares log-log slope), flagged outside [0.95, 1.1]; the
 * one-core throughput targets (issue 7 and the performance issue) with PASS or MISS
 * at every size >= 1e6 measured (and at the largest size otherwise); and, with
 * --table1 EXP, the timing column of Table 1 of Langer, Belyaev, Seidel, "Exact and
 * interpolatory quadratures for curvature tensor estimation" (2007): seconds for the
 * whole mesh of that study (torus 63 x 63), one thread, CPU time of compute, median of --table1-repeats
 * runs, beside the paper's 2007 seconds (1.8 GHz Xeon).
 *
 * A given mesh (--mesh FILE, for the side-by-side peer timing, make bench-peers and
 * scripts/peers/bench_peers.py): instead of the sizes, samplers and Table 1, the
 * specs of --only (est_spec_list: names or name(p=v,...), no @source) run on the
 * mesh read from FILE (PLY, OFF or OBJ, harness/meshio.h), each with the file's
 * nx ny nz vertex properties as its normal when it needs one ("harness export"
 * writes the exact normal there; an estimator that needs a normal on a file
 * without them is refused with one line naming the file), one thread, --repeats R
 * runs (default 5; never fewer: no budget cut), outputs allocated and NaN-filled
 * once.  --clock cpu (default, as the one-thread rows above) takes the calling
 * thread's CPU time of compute, --clock wall its wall time (the peers' own timers are wall
 * clocks, so the peer/ours ratios use wall for both).  The table has the columns
 * below (h nan, kind = the estimator's kind, threads 1) and, last, the median CPU
 * time of the same runs, cpu_ns_per_vertex_median, after a "# provenance: "
 * line (harness/provenance.h) and a "# bench --mesh" line naming the file, the
 * clock and the runs.
 *
 * Usage: bench [-o TABLE] [--table1 EXP] [--table1-out FILE] [--sizes N,N,...]
 *              [--repeats R] [--repeats-small R] [--repeats-large R] [--budget S] [--skip-slow NS]
 *              [--large N] [--few-from N]
 *              [--only NAME,NAME,...] [--specs SPEC,...] [--threads T] [--sampler NAME]
 *              [--sampler-sizes N,N,...] [--no-samplers]
 *        bench --mesh FILE --only SPEC,... [--repeats R] [--clock cpu|wall] [-o TABLE]
 *        bench --summary TABLE      (exponents and targets of an existing table)
 * Exit status 0 (targets are recorded, not asserted), 1 on an error, 2 usage.   */
#include "../estimators/estimator.h"
#include "../harness/hx.h"
#include "../harness/num.h"
#include "../harness/mesh.h"
#include "../harness/meshio.h"
#include "../harness/metrics.h"
#include "../harness/out.h"
#include "../harness/provenance.h"
#include "../harness/run.h"
#include "../harness/samp.h"
#include "../surfaces/surface.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define BENCH_MAXSIZE 16
#define BENCH_MAXREP 64
#define BENCH_MAXROW 2048
#define BENCH_MAXEST 256
#define BENCH_MAXSPEC 16

typedef struct {
    char name[64];
    char kind[16];
    size_t nv;
    double h;
    int threads, repeats;
    double med, min, max;   /* ns per vertex */
    double q1, q3;          /* quartiles of the runs, ns per vertex */
    double bytes_model;     /* per vertex */
    double bytes_rss;       /* per vertex */
    char status[16];
    int order;              /* first appearance of the name, for sorting */
} bench_row;

typedef struct {
    size_t nsize;
    double size[BENCH_MAXSIZE];
    int repeats, repeats_small, repeats_large;
    double budget, skip_slow, large;
    double fewn;            /* --few-from: BENCH_FEWN */
    char only[1024];
    int threads_all;
    const sampler *sm;      /* --sampler */
    size_t nssize;          /* --sampler-sizes */
    double ssize[BENCH_MAXSIZE];
    int samplers;           /* time every sampler (0: --no-samplers) */
    est_spec specs[BENCH_MAXSPEC];  /* --specs: parameterised estimators after the registry */
    int nspec;
} bench_opts;

/* The specs timed after the registry's defaults (the order-2 candidates). */
#define BENCH_SPECS "jet(degree=4)"

#define BENCH_MINRUNS 5
#define BENCH_SLOWRUNS 3
#define BENCH_FEWN 1e6          /* from this size (--few-from) the rows no target judges get BENCH_SLOWRUNS */
#define BENCH_LARGEALLRUNS 1    /* all-threads runs at N >= --large (5e6) */

static bench_row rows[BENCH_MAXROW];
static int nrows;
static double peak_seen;   /* largest VmHWM read (the resets lower ru_maxrss) */

/* ---- small helpers ------------------------------------------------------------ */

static void set_threads(int t)
{
#ifdef _OPENMP
    omp_set_num_threads(t);
#else
    (void) t;
#endif
}

static int all_threads(void)
{
#ifdef _OPENMP
    return omp_get_num_procs();
#else
    return 1;
#endif
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return (x > y) - (x < y);
}

/* Quantile p of the sorted t[0..n-1] (linear interpolation between order statistics). */
static double quantile(const double *t, int n, double p)
{
    double x = p * (n - 1);
    int k = (int) floor(x);
    if (k >= n - 1)
        return t[n - 1];
    return t[k] + (x - k) * (t[k + 1] - t[k]);
}

/* Median, min and max of t[0..n-1] (t is sorted in place). */
static void spread(double *t, int n, double *med, double *lo, double *hi)
{
    qsort(t, (size_t) n, sizeof *t, cmp_double);
    *lo = t[0];
    *hi = t[n - 1];
    *med = n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* All of a row's statistics from its runs t[0..n-1] (sorted in place). */
static void row_stats(bench_row *r, double *t, int n)
{
    spread(t, n, &r->med, &r->min, &r->max);
    r->q1 = quantile(t, n, 0.25);
    r->q3 = quantile(t, n, 0.75);
    r->repeats = n;
}

/* Table order: by name (in order of first appearance), threads, vertices. */
static int cmp_row(const void *a, const void *b)
{
    const bench_row *x = a, *y = b;
    if (x->order != y->order)
        return x->order - y->order;
    if (x->threads != y->threads)
        return x->threads - y->threads;
    return (x->nv > y->nv) - (x->nv < y->nv);
}

/* Is name selected by the comma-separated list only ("" selects all)? */
static int selected(const char *only, const char *name)
{
    if (!only[0])
        return 1;
    size_t len = strlen(name);
    for (const char *p = only; *p;) {
        const char *c = strchr(p, ',');
        size_t l = c ? (size_t) (c - p) : strlen(p);
        if (l == len && strncmp(p, name, l) == 0)
            return 1;
        p += l + (c != NULL);
    }
    return 0;
}

/* Peak resident set size (VmHWM) in bytes, or NaN. */
static double rss_peak(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    if (!fp)
        return (double) NAN;
    char line[256];
    double kb = (double) NAN;
    while (fgets(line, sizeof line, fp))
        if (strncmp(line, "VmHWM:", 6) == 0)
            kb = strtod(line + 6, NULL);
    fclose(fp);
    return 1024.0 * kb;
}

/* Reset the peak to the current RSS; 0 when the kernel does not allow it. */
static int rss_reset(void)
{
    FILE *fp = fopen("/proc/self/clear_refs", "w");
    if (!fp)
        return 0;
    int ok = fputs("5", fp) >= 0;
    ok &= fclose(fp) == 0;
    return ok;
}

/* Bytes of the mesh arrays (see the file header). */
static double mesh_bytes(const mesh *m)
{
    double nv = (double) m->nv, nf = (double) m->nf;
    double slots = (double) m->ring_off[m->nv];
    return 24.0 * nv + (m->uv ? 16.0 * nv : 0.0) + 12.0 * nf + 4.0 * (nv + 1.0) + 4.0 * slots + nv;
}

static double out_doubles(est_kind k)
{
    switch (k) {
    case EST_NORMAL: return 3.0;
    case EST_MEAN: return 1.0;
    case EST_GAUSS: return 1.0;
    case EST_TENSOR: return 7.0;
    }
    return 0.0;
}

/* Doubles per vertex of the truth a study of e's quantities stores, other than n. */
static double truth_doubles(est_kind k)
{
    switch (k) {
    case EST_NORMAL: return 0.0;
    case EST_MEAN: return 1.0;
    case EST_GAUSS: return 1.0;
    case EST_TENSOR: return 7.0;
    }
    return 0.0;
}

static void cpu_model(char *buf, size_t cap)
{
    snprintf(buf, cap, "unknown CPU");
    FILE *fp = fopen("/proc/cpuinfo", "r");
    if (!fp)
        return;
    char line[512];
    while (fgets(line, sizeof line, fp)) {
        if (strncmp(line, "model name", 10) == 0) {
            char *c = strchr(line, ':');
            if (c) {
                c++;
                while (*c == ' ' || *c == '\t')
                    c++;
                c[strcspn(c, "\n")] = '\0';
                snprintf(buf, cap, "%s", c);
            }
            break;
        }
    }
    fclose(fp);
}

static bench_row *add_row(const char *name, const char *kind, size_t nv, double h, int threads)
{
    HX_ASSERT(nrows < BENCH_MAXROW);
    bench_row *r = &rows[nrows++];
    memset(r, 0, sizeof *r);
    snprintf(r->name, sizeof r->name, "%s", name);
    snprintf(r->kind, sizeof r->kind, "%s", kind);
    r->nv = nv;
    r->h = h;
    r->threads = threads;
    r->med = r->min = r->max = r->q1 = r->q3 = r->bytes_model = r->bytes_rss = (double) NAN;
    snprintf(r->status, sizeof r->status, "ok");
    return r;
}

/* How many runs: R, cut so that R runs of first seconds fit budget, but never below
 * min_runs (or R, if that is smaller).                                            */
static int runs_for_min(int R, double first, double budget, int min_runs)
{
    if (first * R <= budget)
        return R;
    int r = (int) (budget / first), floor_runs = R < min_runs ? R : min_runs;
    return r < floor_runs ? floor_runs : r;
}

static int runs_for(int R, double first, double budget)
{
    return runs_for_min(R, first, budget, BENCH_MINRUNS);
}

/* ---- the measured steps --------------------------------------------------------- */

typedef est_out truth; /* exact values at every vertex; NULL where not needed */

/* The truth has the fields of an estimator's output; it is freed the same way. */
static void truth_free(truth *t) { est_out_free(t); }

static int truth_alloc(size_t nv, truth *t)
{
    t->n = hx_alloc(3 * nv, sizeof(double), "exact normals");
    t->d1 = hx_alloc(3 * nv, sizeof(double), "exact directions");
    t->H = hx_alloc(nv, sizeof(double), "exact H");
    t->K = hx_alloc(nv, sizeof(double), "exact K");
    t->k1 = hx_alloc(nv, sizeof(double), "exact k1");
    t->k2 = hx_alloc(nv, sizeof(double), "exact k2");
    if (!t->n || !t->d1 || !t->H || !t->K || !t->k1 || !t->k2) {
        truth_free(t);
        return HX_ENOMEM;
    }
    return HX_OK;
}

/* The exact truth at every vertex's (u,v), in parallel like run.c truth_eval. */
static void truth_fill(const surface *sf, const double *par, const mesh *m, truth *t)
{
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        surf_point p;
        sf->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(t->n + 3 * i, p.n, sizeof p.n);
        memcpy(t->d1 + 3 * i, p.d1, sizeof p.d1);
        t->H[i] = p.H;
        t->K[i] = p.K;
        t->k1[i] = p.k1;
        t->k2[i] = p.k2;
    }
}

/* The one-core targets: issue 7 (M vertices per second) and the performance issue
 * (perf = 1: the fits, rusinkiewicz, the angle defect 1.5 times faster than its 245
 * ns per vertex before, where VTK's Gaussian curvature took 0.64-0.77 of that, the
 * cotangent estimators; tangent and the normals within 3 times the touch floor).
 * mvps = 0: no throughput target; touch = 0: no touch target.                     */
static const struct {
    const char *name;
    double mvps, touch;
    int perf;
} targets[] = {
    {"sample+build", 5.0, 0.0, 0},        {"tangent", 10.0, 3.0, 1},
    {"tangent_beta", 10.0, 0.0, 0},       {"tangent_gauss", 10.0, 0.0, 0},
    {"tangent_gauss_beta", 10.0, 0.0, 0}, {"cotan_mixed", 10.0, 0.0, 1},
    {"cotan_voronoi", 10.0, 0.0, 1},      {"taubin", 5.0, 0.0, 0},
    {"taubin_quad", 5.0, 0.0, 0},         {"taubin_quad_beta", 5.0, 0.0, 0},
    {"angle_defect_mixed", 1e3 / 160.0, 0.0, 1}, {"angle_defect_voronoi", 1e3 / 160.0, 0.0, 1},
    {"jet2", 1.0, 0.0, 1},                {"jet3", 1.0, 0.0, 1},
    {"gi_cubic", 1.0, 0.0, 1},            {"quadric", 3.0, 0.0, 1},
    {"rusinkiewicz", 2.5, 0.0, 1},        {"normal_uniform", 0.0, 3.0, 1},
    {"normal_area", 0.0, 3.0, 1},         {"normal_angle", 0.0, 3.0, 1},
    {"normal_max", 0.0, 3.0, 1},          {"normal_meancurv", 0.0, 3.0, 1},
    {"jet(degree=4)", 0.5, 0.0, 1},       /* issue 12: the degree-4 jet, >= 0.5 M/s */
};

/* 2: a target of the performance issue (and the touch floor they are judged
 * against), 1: of issue 7 only, 0: none.                                          */
static int target_level(const char *name)
{
    if (strcmp(name, "touch") == 0)
        return 2;
    for (size_t t = 0; t < sizeof targets / sizeof targets[0]; t++)
        if (strcmp(targets[t].name, name) == 0)
            return targets[t].perf ? 2 : 1;
    return 0;
}

/* Outputs come from est_out_alloc (NaN-filled, so no page is first touched while
 * timing) and go back through est_out_free (estimators/estimator.h).             */

/* One timed entry: an estimator with its parameters and its row name. */
typedef struct {
    const estimator *e;
    double par[EST_MAXPAR];
    const char *name;       /* e->name, or the spec's name with its parameters */
} bench_est;

/* One timed run of compute: the mesh's shared quantities (mesh_need_*: mixed and
 * barycentric areas, ring faces and corners, ...) are dropped first, outside the
 * timer, so that every run pays for the ones its estimator asks for, as each
 * estimator of a study does (run.c drops them after each); the rings stay (they
 * are timed in sample+build).                                                    */
static int bench_run_once(const estimator *e, const double *par, mesh *m, const double *n, est_out *o,
                          est_timing *tm)
{
    mesh_drop_quantities(m);
    return est_run_into(e, par, m, n, o, tm);
}

/* Time one estimator R times on m with the given thread count, into a row: the
 * CPU time of compute with one thread, its wall time with more (est_run_into). */
static int time_estimator(const bench_est *be, mesh *m, const double *n, est_out *o, int threads,
                          int R, double budget, int min_runs, bench_row *row)
{
    double t[BENCH_MAXREP];
    set_threads(threads);
    int runs = R;
    for (int r = 0; r < runs; r++) {
        est_timing tm;
        int rc = bench_run_once(be->e, be->par, m, n, o, &tm);
        t[r] = threads == 1 ? tm.self : tm.wall;
        if (rc) {
            snprintf(row->status, sizeof row->status, "failed");
            return rc;
        }
        if (r == 0)
            runs = runs_for_min(R, t[0], budget, min_runs);
    }
    for (int r = 0; r < runs; r++)
        t[r] *= 1e9 / (double) m->nv;
    row_stats(row, t, runs);
    return HX_OK;
}

/* The touch floor: every vertex reads its normal and its one-ring's positions and
 * writes three doubles (the data a normal estimator or tangent moves, with next to
 * no arithmetic: the sums keep the loads from being optimised away).               */
static int touch_compute(const mesh *m, const double *n, const double *par, est_out *out)
{
    (void) par;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) m->nv; i++) {
        double acc = m->x[3 * i];
        for (int a = m->ring_off[i]; a < m->ring_off[i + 1]; a++) {
            const double *q = m->x + 3 * m->ring[a];
            acc += q[0] + q[1] + q[2];
        }
        out->n[3 * i] = acc;
        out->n[3 * i + 1] = n[3 * i] + n[3 * i + 1];
        out->n[3 * i + 2] = n[3 * i + 2];
    }
    return HX_OK;
}

static const estimator bench_touch = {
    .name = "touch",
    .kind = EST_NORMAL,
    .compute = touch_compute,
    .needs_normal = 1,
    .description = "read the normal and the one-ring positions, write three doubles (the floor)",
};

/* Print one timing line. */
static void print_row(const bench_row *row)
{
    printf("bench: %-20s %zu vertices, %d thread%s: %9.1f ns per vertex (min %.1f, q1 %.1f, q3 %.1f, max %.1f, "
           "%d runs)\n", row->name, row->nv, row->threads, row->threads > 1 ? "s" : " ", row->med, row->min,
           row->q1, row->q3, row->max, row->repeats);
    fflush(stdout);
}

/* Options of the bench's mesh of about N vertices with sampler sm. */
static void bench_mesh_opts(const sampler *sm, const surface *sf, double N, samp_opts *so)
{
    memset(so, 0, sizeof *so);
    samp_defaults(sm, so);
    double area = (sf->u1 - sf->u0) * (sf->v1 - sf->v0);
    so->h = sqrt(area / N);
    so->rho = sm->rho_ok ? 0.3 : 0.0;
    so->seed = 1;
}

/* ---- one size ------------------------------------------------------------------- */

/* Measure everything on a mesh of about N vertices.  prev_ns[k] holds estimator k's
 * one-thread median at the previous size (read for skipping, then updated).       */
static int bench_size(const bench_opts *bo, double N, double *prev_ns)
{
    const surface *sf = surf_find("expgraph");
    HX_ASSERT(sf);
    double par[SURF_MAXPAR];
    if (surf_params(sf, NULL, par))
        return HX_EINVAL;
    samp_opts so;
    bench_mesh_opts(bo->sm, sf, N, &so);
    int large = N >= bo->large;
    int R = large ? bo->repeats_large : N <= 2e4 ? bo->repeats_small : bo->repeats;
    int T = bo->threads_all;

    /* Step 1: sample and build, one thread and all threads.  The mesh of the last
     * run is kept.                                                                */
    mesh *m = NULL;
    samp_info info;
    double t[BENCH_MAXREP];
    int rc, nthr = T > 1 ? 2 : 1, thr[2] = {1, T};
    bench_row *srow[2] = {NULL, NULL};
    for (int c = 0; c < nthr; c++) {
        set_threads(thr[c]);
        int runs = c > 0 && N >= bo->fewn && R > BENCH_SLOWRUNS ? BENCH_SLOWRUNS : R;
        for (int r = 0; r < runs; r++) {
            mesh_free(m);
            m = NULL;
            double t0 = hx_now();
            if ((rc = samp_mesh(bo->sm, sf, par, &so, NULL, &m, &info)) != 0)
                return rc;
            t[r] = hx_now() - t0;
            if (r == 0)
                runs = runs_for_min(runs, t[0], bo->budget, c == 0 ? BENCH_MINRUNS : BENCH_SLOWRUNS);
        }
        if (selected(bo->only, "sample+build")) {
            srow[c] = add_row("sample+build", "mesh", m->nv, info.h, thr[c]);
            for (int r = 0; r < runs; r++)
                t[r] *= 1e9 / (double) m->nv;
            row_stats(srow[c], t, runs);
        }
    }
    size_t nv = m->nv;
    printf("bench: N = %.0e: sampler %s, h = %.6g, %s = %zu vertices, %zu faces\n", N, bo->sm->name, info.h,
           info.shape, nv, m->nf);
    fflush(stdout);
    double mb = mesh_bytes(m) / (double) nv;
    for (int c = 0; c < nthr; c++)
        if (srow[c])
            srow[c]->bytes_model = mb;
    int runs;
    set_threads(1);

    /* Step 2: the one-rings alone (part of step 1). */
    if (selected(bo->only, "rings")) {
        runs = N >= bo->fewn && R > BENCH_SLOWRUNS ? BENCH_SLOWRUNS : R;   /* no target */
        for (int r = 0; r < runs; r++) {
            mesh_drop_derived(m);
            double t0 = hx_now();
            if ((rc = mesh_need_rings(m)) != 0) {
                mesh_free(m);
                return rc;
            }
            t[r] = (hx_now() - t0) * 1e9 / (double) nv;
            if (r == 0)
                runs = runs_for(runs, t[0] * 1e-9 * (double) nv, bo->budget);
        }
        bench_row *row = add_row("rings", "mesh", nv, info.h, 1);
        row_stats(row, t, runs);
        row->bytes_model = mb;
    }

    /* Step 3: the truth, as the runner evaluates it (parallel: all threads). */
    truth tr = {0};
    if ((rc = truth_alloc(nv, &tr)) != 0) {
        mesh_free(m);
        return rc;
    }
    set_threads(T);
    runs = N >= bo->fewn && R > BENCH_SLOWRUNS ? BENCH_SLOWRUNS : R;   /* no target */
    for (int r = 0; r < runs; r++) {
        double t0 = hx_now();
        truth_fill(sf, par, m, &tr);
        t[r] = (hx_now() - t0) * 1e9 / (double) nv;
        if (r == 0)
            runs = runs_for(runs, t[0] * 1e-9 * (double) nv, bo->budget);
    }
    if (selected(bo->only, "truth")) {
        bench_row *row = add_row("truth", "mesh", nv, info.h, T);
        row_stats(row, t, runs);
        row->bytes_model = 80.0;
    }
    /* Keep only the exact normals: a study stores the truth it reads, and the
     * runner frees uv once the truth is stored (run.c).                            */
    double *exact_n = tr.n;
    tr.n = NULL;
    truth_free(&tr);
    free(m->uv);
    m->uv = NULL;
    double mb_run = mesh_bytes(m) / (double) nv;

    /* Step 4: the touch floor and every estimator, one thread and all threads. */
    static bench_est list[BENCH_MAXEST];
    int nlist = 0;
    list[nlist].e = &bench_touch;
    list[nlist++].name = bench_touch.name;
    for (const estimator *const *ep = est_registry; *ep; ep++) {
        HX_ASSERT(nlist < BENCH_MAXEST);
        list[nlist].e = *ep;
        est_defaults(*ep, list[nlist].par);
        list[nlist++].name = (*ep)->name;
    }
    for (int s = 0; s < bo->nspec; s++) {
        HX_ASSERT(nlist < BENCH_MAXEST);
        list[nlist].e = bo->specs[s].e;
        memcpy(list[nlist].par, bo->specs[s].par, sizeof list[nlist].par);
        list[nlist++].name = bo->specs[s].name;
    }
    for (int k = 0; k < nlist && !rc; k++) {
        const estimator *e = list[k].e;
        const char *ename = list[k].name;
        if (!selected(bo->only, ename))
            continue;
        int with_n = e->needs_normal || e->kind == EST_NORMAL;
        double model = mb_run + (with_n ? 24.0 : 0.0) + 8.0 * truth_doubles(e->kind) + 8.0 * out_doubles(e->kind) + 8.0;
        if (large && prev_ns[k] > bo->skip_slow) {
            for (int c = 0; c < nthr; c++) {
                bench_row *row = add_row(ename, e == &bench_touch ? "mesh" : est_kind_name(e->kind), nv,
                                         info.h, thr[c]);
                snprintf(row->status, sizeof row->status, "skipped");
                row->bytes_model = model;
            }
            printf("bench: %-20s skipped at %zu vertices (%.0f ns per vertex > %.0f at the previous size)\n",
                   ename, nv, prev_ns[k], bo->skip_slow);
            fflush(stdout);
            prev_ns[k] = (double) NAN;
            continue;
        }
        /* The study's other arrays: truth fields and errors, touched like the runner's. */
        size_t nextra = (size_t) truth_doubles(e->kind) * nv + nv;
        double *extra = hx_alloc(nextra, sizeof *extra, "truth and errors");
        est_out o;
        if (!extra || (rc = est_out_alloc(e->kind, nv, &o)) != 0) {
            free(extra);
            rc = HX_ENOMEM;
            break;
        }
        memset(extra, 0, nextra * sizeof *extra);
        int have_rss = rss_reset();
        for (int c = 0; c < nthr && !rc; c++) {
            bench_row *row = add_row(ename, e == &bench_touch ? "mesh" : est_kind_name(e->kind), nv, info.h,
                                     thr[c]);
            row->bytes_model = model;
            /* Five runs at least for every row a target judges (one thread, a
             * target of the performance issue or the touch floor, at every size;
             * a target of issue 7 alone below --large, three runs from there on).
             * The rows no target judges (all threads, estimators without a
             * target) get BENCH_SLOWRUNS at N >= --few-from (1e6), as many of
             * those as fit the budget (at least one), and the all-threads rows at
             * N >= --large (5e6) one run (BENCH_LARGEALLRUNS), so that make bench
             * stays near ten minutes.                                              */
            int level = c == 0 ? target_level(ename) : 0;
            int judged = level == 2 || (level == 1 && !large);
            int min_runs = judged ? BENCH_MINRUNS : level == 1 ? BENCH_SLOWRUNS : 1;
            int Rc = judged || R <= BENCH_SLOWRUNS ? R : c > 0 && large ? BENCH_LARGEALLRUNS
                     : level == 1 || N >= bo->fewn ? BENCH_SLOWRUNS : R;
            rc = time_estimator(&list[k], m, exact_n, &o, thr[c], Rc, bo->budget, min_runs, row);
            if (c == 0)
                prev_ns[k] = row->med;
            print_row(row);
        }
        double hwm = rss_peak();
        peak_seen = fmax(peak_seen, isfinite(hwm) ? hwm : 0.0);
        double rss = have_rss ? hwm / (double) nv : (double) NAN;
        for (int c = 0; c < nthr; c++)
            rows[nrows - 1 - c].bytes_rss = rss;
        est_out_free(&o);
        free(extra);
    }
    free(exact_n);
    mesh_free(m);
    return rc;
}

/* ---- every sampler -------------------------------------------------------------- */

/* Sample and build the bench surface with every sampler of the registry at the sizes
 * of --sampler-sizes, one thread: rows "sample+build:NAME" (kind "sampler").       */
static int bench_samplers(const bench_opts *bo)
{
    const surface *sf = surf_find("expgraph");
    HX_ASSERT(sf);
    double par[SURF_MAXPAR];
    if (surf_params(sf, NULL, par))
        return HX_EINVAL;
    set_threads(1);
    for (const sampler *const *sp = samp_registry; *sp; sp++) {
        const sampler *sm = *sp;
        char name[64];
        snprintf(name, sizeof name, "sample+build:%s", sm->name);
        if (sm->supports) {
            int q = hx_set_quiet(1), ok = sm->supports(sf) == HX_OK;
            hx_set_quiet(q);
            if (!ok) {
                printf("bench: sampler %-12s skipped: it does not support the bench surface %s\n", sm->name,
                       sf->name);
                bench_row *row = add_row(name, "sampler", 0, (double) NAN, 1);
                snprintf(row->status, sizeof row->status, "unsupported");
                continue;
            }
        }
        for (size_t z = 0; z < bo->nssize; z++) {
            samp_opts so;
            bench_mesh_opts(sm, sf, bo->ssize[z], &so);
            samp_info info;
            /* h from the plan, so that every sampler's mesh has about N vertices
             * (h means different things to different samplers).                 */
            int q = hx_set_quiet(1), rc = samp_plan(sm, sf, par, &so, &info);
            for (int it = 0; it < 3 && rc == HX_OK && info.nv > 0; it++) {
                so.h *= sqrt((double) info.nv / bo->ssize[z]);
                rc = samp_plan(sm, sf, par, &so, &info);
            }
            hx_set_quiet(q);
            if (rc) {
                printf("bench: sampler %-12s skipped at N = %.0e: %s\n", sm->name, bo->ssize[z], hx_last_error());
                continue;
            }
            double t[BENCH_MAXREP];
            mesh *m = NULL;
            int R = bo->repeats, runs = R;
            for (int r = 0; r < runs; r++) {
                mesh_free(m);
                m = NULL;
                double t0 = hx_now();
                if ((rc = samp_mesh(sm, sf, par, &so, NULL, &m, &info)) != 0)
                    return rc;
                t[r] = hx_now() - t0;
                /* As many runs as fit the budget, at least one: no target judges
                 * the point sets, which take seconds per mesh at 1e6 (6 and 10 s:
                 * one run each, far above the timer's resolution; the repeats
                 * column says how many ran), and make bench must stay near ten
                 * minutes.  The grid-based samplers (issue 10: >= 2 M vertices per
                 * second) take 0.07 s per mesh at 1e6, so they always get R.      */
                if (r == 0)
                    runs = runs_for_min(R, t[0], bo->budget, 1);
            }
            for (int r = 0; r < runs; r++)
                t[r] *= 1e9 / (double) m->nv;
            bench_row *row = add_row(name, "sampler", m->nv, info.h, 1);
            row_stats(row, t, runs);
            row->bytes_model = mesh_bytes(m) / (double) m->nv;
            printf("bench: sampler %-12s N = %.0e: %s = %zu vertices, %zu faces\n", sm->name, bo->ssize[z],
                   info.shape, m->nv, m->nf);
            print_row(row);
            mesh_free(m);
        }
    }
    return HX_OK;
}

/* ---- Table 1 ---------------------------------------------------------------------- */

/* The paper's seconds for its three methods (Table 1, 1.8 GHz Xeon). */
static double paper_seconds(const char *name)
{
    if (strcmp(name, "taubin") == 0)
        return 0.11;
    if (strcmp(name, "taubin_quad") == 0)
        return 0.21;
    if (strcmp(name, "gi_cubic") == 0)
        return 0.53;
    return (double) NAN;
}

static int bench_table1(const char *exp_path, const char *out_path, int R)
{
    run_exp x;
    if (run_parse(exp_path, &x))
        return HX_EINVAL;
    samp_opts so;
    run_mesh_opts(&x, 0, 0, 0, 0, &so);
    mesh *m = NULL;
    samp_info info;
    int rc = samp_mesh(x.samplers[0], x.surf[0], x.par[0], &so, NULL, &m, &info);
    if (rc)
        return rc;
    truth tr = {0};
    if ((rc = truth_alloc(m->nv, &tr)) != 0) {
        mesh_free(m);
        return rc;
    }
    truth_fill(x.surf[0], x.par[0], m, &tr);
    out_file of;
    if ((rc = out_open(&of, out_path)) != 0) {
        truth_free(&tr);
        mesh_free(m);
        return rc;
    }
    fprintf(of.fp, "# Table 1 timing (Langer, Belyaev, Seidel 2007): %s, %zu vertices, 1 thread, CPU time, "
                   "median of %d runs; paper: 1.8 GHz Intel Xeon\n", x.name, m->nv, R);
    fprintf(of.fp, "estimator\tnormals\tvertices\tseconds_median\tseconds_min\tseconds_max\tpaper_seconds\t"
                   "paper_over_ours\n");
    printf("Table 1 timing (%s, %zu vertices, one thread, median of %d runs):\n", x.name, m->nv, R);
    printf("  %-18s %12s %12s %10s\n", "estimator", "seconds", "paper (2007)", "speed-up");
    set_threads(1);
    for (int s = 0; s < x.nspec && !rc; s++) {
        const est_spec *sp = &x.spec[s];
        const double *n = tr.n;
        est_out nout = {0}, o;
        if (sp->e->needs_normal && sp->normal) {
            if ((rc = est_out_alloc_n(sp->normal->kind, 1, m->nv, &nout)) != 0 ||
                (rc = est_run_into(sp->normal, sp->npar, m, NULL, &nout, NULL)) != 0)
                break;
            n = nout.n;
        }
        if ((rc = est_out_alloc(sp->e->kind, m->nv, &o)) != 0) {
            est_out_free(&nout);
            break;
        }
        double t[BENCH_MAXREP], med, lo, hi;
        for (int r = 0; r < R && !rc; r++) {
            est_timing tm;
            rc = bench_run_once(sp->e, sp->par, m, n, &o, &tm);
            t[r] = tm.self;  /* one thread: its CPU time */
        }
        est_out_free(&o);
        est_out_free(&nout);
        if (rc)
            break;
        spread(t, R, &med, &lo, &hi);
        double ps = paper_seconds(sp->e->name);
        fprintf(of.fp, "%s\t%s\t%zu\t%.6e\t%.6e\t%.6e\t%.2f\t%.1f\n", sp->e->name, est_spec_source(sp), m->nv,
                med, lo, hi, ps, ps / med);
        printf("  %-18s %12.3e %12.2f %10.0f\n", sp->e->name, med, ps, ps / med);
    }
    truth_free(&tr);
    mesh_free(m);
    if (rc) {
        out_abort(&of);
        return rc;
    }
    return out_commit(&of);
}

/* ---- summary: exponents and targets ------------------------------------------------- */

/* Fitted exponent of total time against N for one (name, threads); NaN if < 2 sizes. */
static double exponent(const char *name, int threads, int use_min, size_t *npts)
{
    double N[BENCH_MAXSIZE], T[BENCH_MAXSIZE];
    size_t n = 0;
    for (int i = 0; i < nrows && n < BENCH_MAXSIZE; i++)
        if (strcmp(rows[i].name, name) == 0 && rows[i].threads == threads && isfinite(rows[i].med)) {
            N[n] = (double) rows[i].nv;
            T[n] = (use_min ? rows[i].min : rows[i].med) * (double) rows[i].nv;
            n++;
        }
    return met_order(N, T, n, npts);
}

/* One-thread median (and *lo, the min) at the largest size measured for name; *nv
 * gets that size.                                                                  */
static double largest_ns(const char *name, size_t *nv, double *lo)
{
    double ns = (double) NAN;
    *nv = 0;
    *lo = (double) NAN;
    for (int i = 0; i < nrows; i++)
        if (strcmp(rows[i].name, name) == 0 && rows[i].threads == 1 && isfinite(rows[i].med) &&
            rows[i].nv > *nv) {
            *nv = rows[i].nv;
            ns = rows[i].med;
            *lo = rows[i].min;
        }
    return ns;
}

/* One-thread row of name at nv vertices, or NULL. */
static const bench_row *find_row(const char *name, size_t nv)
{
    for (int i = 0; i < nrows; i++)
        if (strcmp(rows[i].name, name) == 0 && rows[i].threads == 1 && rows[i].nv == nv)
            return &rows[i];
    return NULL;
}

static void targets_print(FILE *fp)
{
    /* The sizes: every one >= 1e6, else the largest. */
    size_t sizes[BENCH_MAXSIZE], nsz = 0, nmax = 0;
    for (int i = 0; i < nrows; i++)
        if (strcmp(rows[i].kind, "sampler") != 0 && rows[i].nv > nmax)
            nmax = rows[i].nv;
    for (int i = 0; i < nrows; i++) {
        size_t nv = rows[i].nv;
        if (strcmp(rows[i].kind, "sampler") == 0 || !(nv >= 1000000 || nv == nmax))
            continue;
        int seen = 0;
        for (size_t z = 0; z < nsz; z++)
            seen |= sizes[z] == nv;
        if (!seen && nsz < BENCH_MAXSIZE)
            sizes[nsz++] = nv;
    }
    fprintf(fp, "targets (one thread, median of the runs; best run and the quartiles in brackets):\n");
    for (size_t t = 0; t < sizeof targets / sizeof targets[0]; t++)
        for (size_t z = 0; z < nsz; z++) {
            const bench_row *r = find_row(targets[t].name, sizes[z]);
            if (!r)
                continue;
            if (!(r->med > 0.0)) {
                size_t nv;
                double lo, ns = largest_ns(targets[t].name, &nv, &lo);
                fprintf(fp, "  ---- %-20s %s at %zu vertices (judged at %zu vertices: %.1f ns per vertex)\n",
                        targets[t].name, r->status, sizes[z], nv, ns);
                continue;
            }
            double mvps = 1e3 / r->med;
            if (targets[t].mvps > 0.0)
                fprintf(fp, "  %s %-20s %7.2f M vertices/s = %7.1f ns per vertex (best %.1f, q1..q3 %.1f..%.1f) "
                            "at %zu vertices (target >= %.3g M/s)\n",
                        mvps >= targets[t].mvps ? "PASS" : "MISS", targets[t].name, mvps, r->med, r->min, r->q1,
                        r->q3, r->nv, targets[t].mvps);
            const bench_row *tr = find_row("touch", sizes[z]);
            if (targets[t].touch > 0.0 && tr && tr->med > 0.0)
                fprintf(fp, "  %s %-20s %7.2f x the touch floor (%.1f / %.1f ns per vertex, best %.1f) at %zu "
                            "vertices (target <= %g x)\n",
                        r->med <= targets[t].touch * tr->med ? "PASS" : "MISS", targets[t].name, r->med / tr->med,
                        r->med, tr->med, r->min, r->nv, targets[t].touch);
        }
}

/* How noisy the runs were: over the rows with >= 3 runs (one thread and all
 * threads apart), the median and the largest of q3/q1 and of max/min.            */
static void noise_print(FILE *fp)
{
    for (int multi = 0; multi < 2; multi++) {
        static double iqr[BENCH_MAXROW], rng[BENCH_MAXROW];
        int n = 0, worst = -1;
        for (int i = 0; i < nrows; i++) {
            const bench_row *r = &rows[i];
            if ((r->threads > 1) != multi || r->repeats < 3 || !(r->min > 0.0) || !isfinite(r->max))
                continue;
            iqr[n] = isfinite(r->q1) && r->q1 > 0.0 ? r->q3 / r->q1 : (double) NAN;
            rng[n] = r->max / r->min;
            if (worst < 0 || rng[n] > rows[worst].max / rows[worst].min)
                worst = i;
            n++;
        }
        if (!n)
            continue;
        double iqr_med = (double) NAN, iqr_max = (double) NAN, rng_med, lo, rng_max;
        int ni = 0;
        for (int k = 0; k < n; k++)
            if (isfinite(iqr[k]))
                iqr[ni++] = iqr[k];
        if (ni)
            spread(iqr, ni, &iqr_med, &lo, &iqr_max);
        spread(rng, n, &rng_med, &lo, &rng_max);
        fprintf(fp, "noise of the runs (%s rows, %d with >= 3 runs): q3/q1 median %.3f, largest %.3f; max/min median "
                    "%.3f, largest %.3f (%s, %zu vertices, %d runs)\n", multi ? "all-threads" : "one-thread", n,
                iqr_med, iqr_max, rng_med, rng_max, rows[worst].name, rows[worst].nv, rows[worst].repeats);
    }
}

static void summary(FILE *fp, int T)
{
    noise_print(fp);
    /* Exponents, in the order of the table. */
    fprintf(fp, "fitted exponent b of time ~ N^b (least squares over the sizes, of the median and of the "
                "fastest run; want 0.95 <= b <= 1.1):\n");
    fprintf(fp, "  %-20s %10s %10s %10s %10s\n", "estimator", "median, 1", "median, all", "min, 1", "min, all");
    for (int i = 0; i < nrows; i++) {
        int first = 1;
        for (int j = 0; j < i; j++)
            first &= strcmp(rows[j].name, rows[i].name) != 0;
        if (!first)
            continue;
        size_t np;
        double b[4];
        b[0] = exponent(rows[i].name, 1, 0, &np);
        b[1] = T > 1 ? exponent(rows[i].name, T, 0, &np) : (double) NAN;
        b[2] = exponent(rows[i].name, 1, 1, &np);
        b[3] = T > 1 ? exponent(rows[i].name, T, 1, &np) : (double) NAN;
        int bad = 0, badmin = 0;
        for (int c = 0; c < 2; c++) {
            bad |= isfinite(b[c]) && (b[c] < 0.95 || b[c] > 1.1);
            badmin |= isfinite(b[c + 2]) && (b[c + 2] < 0.95 || b[c + 2] > 1.1);
        }
        fprintf(fp, "  %-20s %10.3f %10.3f %10.3f %10.3f%s\n", rows[i].name, b[0], b[1], b[2], b[3],
                bad ? (badmin ? "   <- outside [0.95, 1.1] (median and min)" : "   <- outside [0.95, 1.1] (median)")
                    : badmin ? "   <- outside [0.95, 1.1] (min)" : "");
    }

    /* Throughput targets, one thread, at every size >= 1e6 measured. */
    targets_print(fp);
    /* Memory per kind at the largest size, scaled to 1e7 vertices. */
    size_t nmax = 0;
    for (int i = 0; i < nrows; i++)
        if (rows[i].nv > nmax)
            nmax = rows[i].nv;
    if (nmax < 1000000)
        return;
    /* The bench's own arrays (it keeps a whole-mesh truth and error arrays to score
     * every run) and its process peak, scaled to 1e7 vertices: a guide to the
     * bench's footprint, not a study's.  A study streams its truth and errors
     * (harness/run.c), and its peak at 1e7 vertices is what "make bench-memory"
     * measures against issue 16's targets, so no pass/fail here.                 */
    fprintf(fp, "memory of this bench at 1e7 vertices (%zu measured; its array model: mesh + rings + truth + "
                "outputs + errors; rss: the process peak so far; a study's peak: make bench-memory):\n", nmax);
    static const char *const kinds[] = {"normal", "mean", "gauss", "tensor"};
    for (int k = 0; k < 4; k++) {
        double model = 0.0, rss = 0.0;
        const char *rname = "-";
        for (int i = 0; i < nrows; i++) {
            if (rows[i].nv != nmax || strcmp(rows[i].kind, kinds[k]) != 0)
                continue;
            model = fmax(model, rows[i].bytes_model);
            if (isfinite(rows[i].bytes_rss) && rows[i].bytes_rss > rss) {
                rss = rows[i].bytes_rss;
                rname = rows[i].name;
            }
        }
        if (model > 0.0)
            fprintf(fp, "  %-7s model %.2f GB (%.0f bytes per vertex); process peak by then %.2f GB (at %s, %.0f "
                        "bytes per vertex)\n", kinds[k], model * 1e7 / 1e9, model, rss * 1e7 / 1e9, rname, rss);
    }
}

/* Read the rows of a table written by bench (for --summary); HX_OK or HX_EIO/EINVAL. */
static int read_table(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "cannot read %s", path);
    char line[1024];
    int lineno = 0;
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        if (line[0] == '#' || strncmp(line, "estimator\t", 10) == 0)
            continue;
        HX_ASSERT(nrows < BENCH_MAXROW);
        bench_row *r = &rows[nrows];
        memset(r, 0, sizeof *r);
        char name[64], kind[16], status[16];
        double mvps;
        r->q1 = r->q3 = (double) NAN;
        int nf = sscanf(line, "%63s %15s %zu %lf %d %d %lf %lf %lf %lf %lf %lf %15s %lf %lf", name, kind, &r->nv,
                        &r->h, &r->threads, &r->repeats, &r->med, &r->min, &r->max, &mvps, &r->bytes_model,
                        &r->bytes_rss, status, &r->q1, &r->q3);
        if (nf != 13 && nf != 15) {   /* 13: a table from before the quartile columns */
            fclose(fp);
            HX_ERROR(HX_EINVAL, "%s:%d: not a bench row", path, lineno);
        }
        snprintf(r->name, sizeof r->name, "%s", name);
        snprintf(r->kind, sizeof r->kind, "%s", kind);
        snprintf(r->status, sizeof r->status, "%s", status);
        nrows++;
    }
    fclose(fp);
    return HX_OK;
}

/* ---- a given mesh (--mesh) --------------------------------------------------------- */

/* Time the specs of list on the mesh in path, one thread, R runs each (clock: 1 wall,
 * 0 CPU), and write their rows to output (see the file header).                    */
static int bench_file(const char *path, const char *list, int R, int wall, const char *output)
{
    static est_spec spec[BENCH_MAXEST];
    static double cpu_med[BENCH_MAXROW];   /* per row: the median CPU time, ns per vertex */
    int nspec = 0;
    if (!list[0])
        HX_ERROR(HX_EINVAL, "bench: --mesh %s needs --only SPEC,... (the estimators to time)", path);
    if (est_spec_list("bench: --only", list, "exact", spec, NULL, BENCH_MAXEST, &nspec))
        return HX_EINVAL;
    for (int s = 0; s < nspec; s++) {
        if (spec[s].normal)
            HX_ERROR(HX_EINVAL, "bench: --only: %s: with --mesh the normal is the file's (nx ny nz); drop '@%s'",
                     spec[s].label, spec[s].source);
        if (strlen(spec[s].name) >= sizeof rows[0].name)
            HX_ERROR(HX_EINVAL, "bench: --only: '%s' is longer than %zu characters", spec[s].name,
                     sizeof rows[0].name - 1);
    }
    static const char *const nn[3] = {"nx", "ny", "nz"};
    double *nv3[3] = {NULL, NULL, NULL};
    mesh *m = NULL;
    int rc = meshio_read_vprops(path, &m, 3, nn, nv3);
    if (rc)
        return rc;
    size_t nv = m->nv;
    double *n = NULL;
    if (nv3[0] && nv3[1] && nv3[2]) {
        n = hx_alloc(3 * nv, sizeof *n, "the file's normals");
        if (!n)
            rc = HX_ENOMEM;
        for (size_t i = 0; n && i < nv; i++)
            for (int c = 0; c < 3; c++)
                n[3 * i + c] = nv3[c][i];
    }
    for (int c = 0; c < 3; c++)
        free(nv3[c]);
    for (int s = 0; s < nspec && !rc; s++)
        if (spec[s].e->needs_normal && !n) {
            HX_REPORT(HX_EINVAL, "bench: %s: %s needs a normal and the file has no nx ny nz vertex properties "
                     "(write the mesh with 'harness export', PLY)", path, spec[s].name);
            rc = HX_EINVAL;
        }
    set_threads(1);
    if (!rc)
        printf("bench: %s: %zu vertices, %zu faces; %d spec%s, one thread, %d runs each, %s time\n", path, nv,
               m->nf, nspec, nspec == 1 ? "" : "s", R, wall ? "wall" : "CPU");
    fflush(stdout);
    for (int s = 0; s < nspec && !rc; s++) {
        const est_spec *sp = &spec[s];
        est_out o;
        if ((rc = est_out_alloc(sp->e->kind, nv, &o)) != 0)
            break;
        bench_row *row = add_row(sp->name, est_kind_name(sp->e->kind), nv, (double) NAN, 1);
        double t[BENCH_MAXREP], tc[BENCH_MAXREP], lo, hi;
        for (int r = 0; r < R && !rc; r++) {
            est_timing tm;
            rc = bench_run_once(sp->e, sp->par, m, n, &o, &tm);
            t[r] = (wall ? tm.wall : tm.self) * 1e9 / (double) nv;
            tc[r] = tm.self * 1e9 / (double) nv;
        }
        if (!rc)
            spread(tc, R, &cpu_med[nrows - 1], &lo, &hi);
        est_out_free(&o);
        if (rc) {
            snprintf(row->status, sizeof row->status, "failed");
            break;
        }
        row_stats(row, t, R);
        print_row(row);
    }
    free(n);
    mesh_free(m);
    if (rc)
        return rc;
    out_file of;
    if ((rc = out_open(&of, output)) != 0)
        return rc;
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    prov_fprint(of.fp, "# provenance: ");
    fprintf(of.fp, "# bench --mesh %s: %s; one thread, %s time of compute, %d runs per spec; normals: the file's "
                   "nx ny nz\n", path, cpu, wall ? "wall" : "CPU", R);
    fprintf(of.fp, "estimator\tkind\tvertices\th\tthreads\trepeats\tns_per_vertex_median\tns_per_vertex_min\t"
                   "ns_per_vertex_max\tmvertices_per_s\tbytes_per_vertex\trss_bytes_per_vertex\tstatus\t"
                   "ns_per_vertex_q1\tns_per_vertex_q3\tcpu_ns_per_vertex_median\n");
    for (int i = 0; i < nrows; i++) {
        const bench_row *r = &rows[i];
        fprintf(of.fp, "%s\t%s\t%zu\t%.6g\t%d\t%d\t%.4g\t%.4g\t%.4g\t%.4g\t%.1f\t%.1f\t%s\t%.4g\t%.4g\t%.4g\n",
                r->name, r->kind, r->nv, r->h, r->threads, r->repeats, r->med, r->min, r->max, 1e3 / r->med,
                r->bytes_model, r->bytes_rss, r->status, r->q1, r->q3, cpu_med[i]);
    }
    return out_commit(&of);
}

/* ---- main ------------------------------------------------------------------------- */

static int usage(const char *msg)
{
    if (msg)
        fprintf(stderr, "bench: %s\n", msg);
    fprintf(stderr, "usage: bench [-o TABLE] [--table1 EXP] [--table1-out FILE] [--sizes N,N,...]\n"
                    "             [--repeats R] [--repeats-small R] [--repeats-large R] [--budget S]\n"
                    "             [--skip-slow NS] [--large N] [--few-from N] [--only NAME,...] [--specs SPEC,...]\n"
                    "             [--threads T]\n"
                    "             [--sampler NAME]\n"
                    "             [--sampler-sizes N,N,...] [--no-samplers]\n"
                    "       bench --mesh FILE --only SPEC,... [--repeats R] [--clock cpu|wall] [-o TABLE]\n"
                    "       bench --summary TABLE\n");
    return 2;
}

/* An integer option in [lo, hi] through the one number parser (num.h). */
static int opt_int(const char *opt, const char *text, long lo, long hi, int *v)
{
    char what[64];
    long x;
    snprintf(what, sizeof what, "bench: %s", opt);
    if (num_long(what, text, lo, hi, &x))
        return HX_EINVAL;
    *v = (int) x;
    return HX_OK;
}

static int parse_sizes(const char *s, bench_opts *bo)
{
    bo->nsize = 0;
    char buf[512];
    if (strlen(s) >= sizeof buf)
        return 1;
    snprintf(buf, sizeof buf, "%s", s);
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        double v;
        if (num_double_q(t, 100.0, 1e9, &v) || bo->nsize == BENCH_MAXSIZE)
            return 1;
        bo->size[bo->nsize++] = v;
    }
    return bo->nsize == 0;
}

/* --specs: estimators with parameters, exact normals (no @source), names short
 * enough for a row (bench_row.name).                                           */
static int bench_specs(const char *list, bench_opts *bo)
{
    bo->nspec = 0;
    if (!*list)
        return HX_OK;
    if (est_spec_list("bench: --specs", list, "exact", bo->specs, NULL, BENCH_MAXSPEC, &bo->nspec))
        return HX_EINVAL;
    for (int s = 0; s < bo->nspec; s++) {
        const est_spec *sp = &bo->specs[s];
        if (sp->normal)
            HX_ERROR(HX_EINVAL, "bench: --specs: %s: the bench gives every estimator the exact normal; "
                     "drop '@%s'", sp->label, sp->source);
        if (strlen(sp->name) >= sizeof rows[0].name)
            HX_ERROR(HX_EINVAL, "bench: --specs: '%s' is longer than %zu characters", sp->name,
                     sizeof rows[0].name - 1);
    }
    return HX_OK;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {{"output", required_argument, 0, 'o'},
                                         {"table1", required_argument, 0, 't'},
                                         {"table1-out", required_argument, 0, 'u'},
                                         {"table1-repeats", required_argument, 0, 'v'},
                                         {"sizes", required_argument, 0, 's'},
                                         {"repeats", required_argument, 0, 'r'},
                                         {"repeats-large", required_argument, 0, 'R'},
                                         {"repeats-small", required_argument, 0, 'S'},
                                         {"budget", required_argument, 0, 'b'},
                                         {"skip-slow", required_argument, 0, 'k'},
                                         {"only", required_argument, 0, 'y'},
                                         {"specs", required_argument, 0, 'E'},
                                         {"threads", required_argument, 0, 'T'},
                                         {"summary", required_argument, 0, 'm'},
                                         {"sampler", required_argument, 0, 'P'},
                                         {"sampler-sizes", required_argument, 0, 'Z'},
                                         {"no-samplers", no_argument, 0, 'N'},
                                         {"mesh", required_argument, 0, 'M'},
                                         {"clock", required_argument, 0, 'C'},
                                         {"large", required_argument, 0, 'L'},
                                         {"few-from", required_argument, 0, 'F'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    bench_opts bo = {.repeats = 5, .repeats_small = 11, .repeats_large = 5, .budget = 6.0, .skip_slow = 1000.0,
                     .large = 5e6, .fewn = BENCH_FEWN, .samplers = 1};
    parse_sizes("1e4,1e5,1e6,1e7", &bo);
    bo.sm = samp_find("grid");
    bo.nssize = 2;
    bo.ssize[0] = 1e5;
    bo.ssize[1] = 1e6;
    bo.threads_all = all_threads();
    if (bench_specs(BENCH_SPECS, &bo))
        return 1;
    const char *output = "-", *t1 = NULL, *t1out = "results/bench-table1.tsv", *sum = NULL;
    const char *mesh_file = NULL;   /* --mesh */
    int wall_clock = 0;             /* --clock wall */
    int t1rep = 21, c;
    hx_gsl_install();
    hx_malloc_reuse();
    while ((c = getopt_long(argc, argv, "o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'o': output = optarg; break;
        case 't': t1 = optarg; break;
        case 'u': t1out = optarg; break;
        case 'v': if (opt_int("--table1-repeats", optarg, 1, BENCH_MAXREP, &t1rep)) return 2; break;
        case 's':
            if (parse_sizes(optarg, &bo))
                return usage("--sizes: want N,N,... with 100 <= N <= 1e9, at most 16");
            break;
        case 'r': if (opt_int("--repeats", optarg, 1, BENCH_MAXREP, &bo.repeats)) return 2; break;
        case 'R': if (opt_int("--repeats-large", optarg, 1, BENCH_MAXREP, &bo.repeats_large)) return 2; break;
        case 'S': if (opt_int("--repeats-small", optarg, 1, BENCH_MAXREP, &bo.repeats_small)) return 2; break;
        case 'b': if (num_double("bench: --budget", optarg, 1e-9, 1e6, &bo.budget)) return 2; break;
        case 'k': if (num_double("bench: --skip-slow", optarg, 0.0, 1e9, &bo.skip_slow)) return 2; break;
        case 'y': snprintf(bo.only, sizeof bo.only, "%s", optarg); break;
        case 'E':
            if (bench_specs(optarg, &bo))
                return 2;
            break;
        case 'T': if (opt_int("--threads", optarg, 1, 4096, &bo.threads_all)) return 2; break;
        case 'm': sum = optarg; break;
        case 'P':
            if (samp_lookup(optarg, &bo.sm))
                return usage("--sampler: not a sampler (bin/harness list samplers)");
            break;
        case 'Z': {
            bench_opts tmp = bo;
            if (parse_sizes(optarg, &tmp))
                return usage("--sampler-sizes: want N,N,... with 100 <= N <= 1e9, at most 16");
            bo.nssize = tmp.nsize;
            memcpy(bo.ssize, tmp.size, sizeof bo.ssize);
            break;
        }
        case 'N': bo.samplers = 0; break;
        case 'M': mesh_file = optarg; break;
        case 'L': if (num_double("bench: --large", optarg, 1.0, 1e9, &bo.large)) return 2; break;
        case 'F': if (num_double("bench: --few-from", optarg, 1.0, 1e9, &bo.fewn)) return 2; break;
        case 'C':
            if (strcmp(optarg, "wall") != 0 && strcmp(optarg, "cpu") != 0)
                return usage("--clock: want cpu or wall");
            wall_clock = strcmp(optarg, "wall") == 0;
            break;
        case 'h':
            usage(NULL);
            return 0;
        default: return usage(NULL);
        }
    }
    if (optind != argc)
        return usage("no positional arguments");
    if (bo.repeats < 1 || bo.repeats > BENCH_MAXREP || bo.repeats_large < 1 || bo.repeats_large > BENCH_MAXREP ||
        bo.repeats_small < 1 || bo.repeats_small > BENCH_MAXREP || !bo.sm ||
        t1rep < 1 || t1rep > BENCH_MAXREP || bo.threads_all < 1 || !(bo.budget > 0.0))
        return usage("--repeats, --repeats-small, --repeats-large, --table1-repeats in [1, 64], --threads >= 1, "
                     "--budget > 0");
    qsort(bo.size, bo.nsize, sizeof bo.size[0], cmp_double);
    if (mesh_file)   /* a given mesh: the specs of --only on it, nothing else */
        return bench_file(mesh_file, bo.only, bo.repeats, wall_clock, output) ? 1 : 0;
    if (sum) {   /* print the exponents and targets of an existing table */
        if (read_table(sum))
            return 1;
        int tmax = 1;
        for (int i = 0; i < nrows; i++)
            tmax = rows[i].threads > tmax ? rows[i].threads : tmax;
        summary(stdout, tmax);
        return 0;
    }

    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    printf("bench: %s, %ld cores, all threads = %d\n", cpu, cores, bo.threads_all);
    double t_start = hx_now();

    int rc = HX_OK;
    if (t1)
        rc = bench_table1(t1, t1out, t1rep);
    double prev_ns[256];
    for (int k = 0; k < 256; k++)
        prev_ns[k] = (double) NAN;
    for (size_t s = 0; s < bo.nsize && !rc; s++)
        rc = bench_size(&bo, bo.size[s], prev_ns);
    if (!rc && bo.samplers && (!bo.only[0] || selected(bo.only, "samplers")))
        rc = bench_samplers(&bo);
    if (rc)
        return 1;

    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    double maxrss = fmax(1024.0 * (double) ru.ru_maxrss, peak_seen);
    size_t nmax = 0;
    for (int i = 0; i < nrows; i++)
        if (rows[i].nv > nmax)
            nmax = rows[i].nv;

    for (int i = 0; i < nrows; i++) {
        rows[i].order = i;
        for (int j = 0; j < i; j++)
            if (strcmp(rows[j].name, rows[i].name) == 0) {
                rows[i].order = rows[j].order;
                break;
            }
    }
    qsort(rows, (size_t) nrows, sizeof rows[0], cmp_row);
    out_file of;
    if (out_open(&of, output))
        return 1;
    FILE *fp = of.fp;
    const char *tun = getenv("GLIBC_TUNABLES");
    fprintf(fp, "# bench: %s, %ld cores, all threads = %d; GLIBC_TUNABLES=%s; expgraph rho 0.3, sampler %s "
                "(default parameters), seed 1, h = sqrt(12/N); exact normals\n", cpu, cores, bo.threads_all,
            tun ? tun : "(unset)", bo.sm->name);
    fprintf(fp, "# ns_per_vertex: median/min/max and quartiles q1/q3 over 'repeats' runs of the whole mesh; "
                "bytes_per_vertex: mesh + rings + runner truth + est_out + errors (array model); rss: peak RSS "
                "while it ran / vertices; kind sampler: every sampler's sample+build, one thread\n");
    fprintf(fp, "# process peak RSS (max of getrusage ru_maxrss and the VmHWM readings): %.0f bytes = %.1f bytes per vertex of the largest mesh "
                "(%zu vertices); skipped rows: slower than %.0f ns per vertex at the previous size; "
                "wall time %.0f s\n", maxrss, maxrss / (double) (nmax ? nmax : 1), nmax, bo.skip_slow,
            hx_now() - t_start);
    fprintf(fp, "estimator\tkind\tvertices\th\tthreads\trepeats\tns_per_vertex_median\tns_per_vertex_min\t"
                "ns_per_vertex_max\tmvertices_per_s\tbytes_per_vertex\trss_bytes_per_vertex\tstatus\t"
                "ns_per_vertex_q1\tns_per_vertex_q3\n");
    for (int i = 0; i < nrows; i++) {
        const bench_row *r = &rows[i];
        fprintf(fp, "%s\t%s\t%zu\t%.6g\t%d\t%d\t%.4g\t%.4g\t%.4g\t%.4g\t%.1f\t%.1f\t%s\t%.4g\t%.4g\n", r->name,
                r->kind, r->nv, r->h, r->threads, r->repeats, r->med, r->min, r->max, 1e3 / r->med, r->bytes_model,
                r->bytes_rss, r->status, r->q1, r->q3);
    }
    if (out_commit(&of))
        return 1;
    printf("peak RSS of the bench (max of getrusage ru_maxrss and the VmHWM readings): %.2f GB = %.1f bytes per vertex of %zu vertices\n",
           maxrss / 1e9, maxrss / (double) (nmax ? nmax : 1), nmax);
    summary(stdout, bo.threads_all);
    printf("bench: %.0f s\n", hx_now() - t_start);
    return 0;
}
