/* run.c: the study runner.  Data flow: sample a mesh per (surface, rho, sigma,
 * noise power, size, seed) with the study's sampler, evaluate the exact truth at
 * each vertex's (u,v), run each estimator (with the normal it asked for), compare
 * over interior vertices, write one row per (estimator, quantity, mesh) and pooled
 * rows over the seeds of a size.  Parsing is in study_parse.c, tables and orders in
 * table.c.                                                                       */
#include "run.h"

#include "metrics.h"
#include "samp.h"

#include <gsl/gsl_histogram.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

const char run_hist_header[] =
    "estimator\tnormals\tquantity\tsurface\trho\th\tseed\tbin_lo\tbin_hi\tcount";

static const char *const qnames[Q_COUNT] = {"H", "K", "k1", "k2", "theta", "normal"};

const char *run_quantity_name(int q) { return qnames[q]; }

unsigned run_kind_quantities(est_kind k)
{
    switch (k) {
    case EST_NORMAL: return 1u << Q_NORMAL;
    case EST_MEAN: return 1u << Q_H;
    case EST_GAUSS: return 1u << Q_K;
    case EST_TENSOR: return (1u << Q_H) | (1u << Q_K) | (1u << Q_K1) | (1u << Q_K2) | (1u << Q_THETA);
    }
    return 0;
}

void run_mesh_opts(const run_exp *x, int mi, int si, int ri, int sd, samp_opts *o)
{
    memset(o, 0, sizeof *o);
    o->h = x->h[si];
    o->nu = x->nu[si];
    o->nv = x->nv[si];
    o->rho = x->rho[ri];
    o->seed = x->seed[sd];
    memcpy(o->p, x->samp_p[mi], sizeof o->p);
}

int run_plan_mesh(const run_exp *x, int sfi, int mi, int si, samp_info *info)
{
    samp_opts o;
    run_mesh_opts(x, mi, si, 0, 0, &o);
    int q = hx_set_quiet(1), rc = samp_plan(x->samplers[mi], x->surf[sfi], x->par[sfi], &o, info);
    hx_set_quiet(q);
    return rc;
}

/* ---- running ---------------------------------------------------------------- */

typedef est_out truth; /* exact values at every vertex; NULL where not needed */

/* Truth fields a study reads (bits), so that only those are stored: at 10 million
 * vertices all of them take 800 MB, a study of H with exact normals needs 320 MB.  */
enum { TRUTH_N = 1, TRUTH_H = 2, TRUTH_K = 4, TRUTH_K12 = 8, TRUTH_D1 = 16 };

static unsigned truth_needs(const run_exp *x, const int *sel, int nsel)
{
    unsigned need = 0;
    for (int k = 0; k < nsel; k++) {
        const est_spec *s = &x->spec[sel[k]];
        unsigned qs = run_kind_quantities(s->e->kind);
        if (x->quantities)
            qs &= x->quantities;
        if ((s->e->needs_normal && !s->normal) || (qs & (1u << Q_NORMAL)))
            need |= TRUTH_N;                       /* the exact normal as input, or as truth */
        if (qs & (1u << Q_H))
            need |= TRUTH_H;
        if (qs & (1u << Q_K))
            need |= TRUTH_K;
        if (qs & ((1u << Q_K1) | (1u << Q_K2) | (1u << Q_THETA)))
            need |= TRUTH_K12;                     /* theta skips near-umbilic k1 - k2 */
        if (qs & (1u << Q_THETA))
            need |= TRUTH_D1;
    }
    return need;
}

/* The truth has the fields of an estimator's output; it is freed the same way. */
static void truth_free(truth *t) { est_out_free(t); }

static int truth_eval(const surface *sf, const double *par, const mesh *m, unsigned need, truth *t)
{
    size_t nv = m->nv;
    int bad = 0;
    memset(t, 0, sizeof *t);
    if (need & TRUTH_N)
        bad |= !(t->n = hx_alloc(3 * nv, sizeof(double), "exact normals"));
    if (need & TRUTH_D1)
        bad |= !(t->d1 = hx_alloc(3 * nv, sizeof(double), "exact directions"));
    if (need & TRUTH_H)
        bad |= !(t->H = hx_alloc(nv, sizeof(double), "exact H"));
    if (need & TRUTH_K)
        bad |= !(t->K = hx_alloc(nv, sizeof(double), "exact K"));
    if (need & TRUTH_K12) {
        bad |= !(t->k1 = hx_alloc(nv, sizeof(double), "exact k1"));
        bad |= !(t->k2 = hx_alloc(nv, sizeof(double), "exact k2"));
    }
    if (bad) {
        truth_free(t);
        return HX_ENOMEM;
    }
#pragma omp parallel for schedule(static)
    for (long i = 0; i < (long) nv; i++) {
        surf_point p;
        sf->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        if (t->n)
            memcpy(t->n + 3 * i, p.n, sizeof p.n);
        if (t->d1)
            memcpy(t->d1 + 3 * i, p.d1, sizeof p.d1);
        if (t->H)
            t->H[i] = p.H;
        if (t->K)
            t->K[i] = p.K;
        if (t->k1) {
            t->k1[i] = p.k1;
            t->k2[i] = p.k2;
        }
    }
    return HX_OK;
}


/* Error of quantity q at vertex i (NaN when the estimate is not finite); for theta,
 * *skip is set at near-umbilic vertices.                                          */
static double error_at(int q, const est_out *o, const truth *t, size_t i, double umbilic, int *skip)
{
    *skip = 0;
    switch (q) {
    case Q_H: return o->H[i] - t->H[i];
    case Q_K: return o->K[i] - t->K[i];
    case Q_K1: return o->k1[i] - t->k1[i];
    case Q_K2: return o->k2[i] - t->k2[i];
    case Q_THETA:
        if (fabs(t->k1[i] - t->k2[i]) < umbilic) {
            *skip = 1;
            return 0.0;
        }
        return met_dir_angle(o->d1 + 3 * i, t->d1 + 3 * i);
    case Q_NORMAL: return met_vec_angle(o->n + 3 * i, t->n + 3 * i);
    }
    return (double) NAN;
}

static double estimate_at(int q, const est_out *o, size_t i)
{
    switch (q) {
    case Q_H: return o->H[i];
    case Q_K: return o->K[i];
    case Q_K1: return o->k1[i];
    case Q_K2: return o->k2[i];
    case Q_THETA: return o->d1[3 * i];
    case Q_NORMAL: return o->n[3 * i];
    }
    return (double) NAN;
}

typedef struct {   /* pooled errors of one (spec, quantity) over the seeds of a size */
    double *e;
    size_t n, cap;
    size_t nonfinite_b, skipped, vertices;
    double seconds;
} pool;

static int pool_add(pool *p, const double *e, size_t n)
{
    if (n == 0)
        return HX_OK;
    if (p->n + n > p->cap) {
        size_t cap = 2 * (p->n + n);
        double *ne = realloc(p->e, cap * sizeof *ne);
        if (!ne)
            HX_ERROR(HX_ENOMEM, "out of memory pooling errors");
        p->e = ne;
        p->cap = cap;
    }
    memcpy(p->e + p->n, e, n * sizeof *e);
    p->n += n;
    return HX_OK;
}

/* What a row says about its mesh (the columns after the statistics). */
typedef struct {
    const char *surface, *sampler, *noise;
    double rho, sigma, power, h, spacing;
    mesh_qual q;
} row_ctx;

/* Mesh quality pooled over seeds: the extremes of all. */
static void qual_merge(mesh_qual *a, const mesh_qual *b, int first)
{
    if (first) {
        *a = *b;
        return;
    }
    a->min_angle = fmin(a->min_angle, b->min_angle);
    a->max_angle = fmax(a->max_angle, b->max_angle);
    a->valence_min = a->valence_min < b->valence_min ? a->valence_min : b->valence_min;
    a->valence_max = a->valence_max > b->valence_max ? a->valence_max : b->valence_max;
}

typedef struct {
    size_t vertices, nf_b, skipped;
    const char *seed;
    double secs;
    int threads;
} row_counts;

static void write_row(FILE *out, const row_ctx *c, const est_spec *s, int q, const row_counts *n,
                      const met_stats *st)
{
    fprintf(out, "%s\t%s\t%s\t%s\t%g\t%.9g\t%zu\t%zu\t%s\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%zu\t%zu\t%zu\t%.6f\t%.6f\t%d",
            s->name, est_spec_source(s), qnames[q], c->surface, c->rho, c->h, n->vertices, st->n, n->seed,
            st->rms, st->mean, st->max, st->median, st->p99, st->nonfinite, n->nf_b, n->skipped, n->secs,
            1e6 * n->secs / (double) n->vertices, n->threads);
    fprintf(out, "\t%s\t%s\t%g\t%g\t%.6g\t%.4f\t%.4f\t%d\t%d\n", c->sampler, c->noise, c->sigma, c->power,
            c->spacing, c->q.min_angle, c->q.max_angle, c->q.valence_min, c->q.valence_max);
}

int run_is_dump(const run_exp *x, const char *spec)
{
    if (!x->dump[0])
        return 0;
    for (int i = 0; i < x->nspec; i++)
        if (strcmp(x->spec_text[i], spec) == 0 || strcmp(x->spec[i].label, spec) == 0)
            return strcmp(x->dump, x->spec_text[i]) == 0 || strcmp(x->dump, x->spec[i].label) == 0;
    return 0;
}

/* The plain progress line of run_study(..., progress = 1). */
static void line_mesh(void *ctx, const run_event *ev)
{
    (void) ctx;
    fprintf(stderr, "%s: %s rho %g h = %g (%s, %zu vertices), seed %lu\n", ev->study, ev->surface, ev->rho,
            ev->h, ev->shape, ev->vertices, ev->seed);
}

int run_study(const run_exp *x, const char *only, const run_sinks *sk, int progress)
{
    static const run_monitor lines = {line_mesh, NULL, NULL};
    return run_study_mon(x, only, sk, progress ? &lines : NULL);
}

/* The state of one study run, shared by the steps below. */
typedef struct {
    const run_exp *x;
    const run_sinks *sk;
    FILE *hist;                     /* NULL unless the study asks for histograms */
    const run_monitor *mon;
    int sel[RUN_MAX], nsel;         /* the selected specs, indices into x->spec */
    int threads;
    int dumped;                     /* the vertex dump is written once */
    pool pools[RUN_MAX][Q_COUNT];   /* pooled errors over the seeds of one size */
    mesh_qual pool_q;               /* and the pooled mesh quality */
    double pool_spacing, pool_h;
    double *err;                    /* one error per vertex of the current mesh */
} study;

/* Where a mesh sits in the study's loops. */
typedef struct {
    int sfi, mi, ri, gi, pi, si, sd;
} mesh_idx;

/* One mesh of the study: where it sits in the loops, and what it is. */
typedef struct {
    mesh_idx ix;
    const surface *sf;
    const double *par;
    row_ctx ctx;
    char seed[32];
    const mesh *m;
    const truth *t;
    samp_info info;
} mesh_ctx;

static unsigned spec_quantities(const run_exp *x, const est_spec *s)
{
    unsigned qs = run_kind_quantities(s->e->kind);
    return x->quantities ? qs & x->quantities : qs;
}

/* Histogram of the estimates of quantity q at interior vertices; the outer bins
 * also count everything beyond them (paper, Fig. 4 bottom).                      */
static void write_hist(const study *st, const mesh_ctx *mc, const est_spec *s, int q, const est_out *o)
{
    const run_exp *x = st->x;
    gsl_histogram *g = gsl_histogram_alloc((size_t) x->hist_bins);
    gsl_histogram_set_ranges_uniform(g, x->hist_lo, x->hist_hi);
    double eps = 1e-12 * (x->hist_hi - x->hist_lo);
    for (size_t i = 0; i < mc->m->nv; i++) {
        if (mc->m->vflag[i] != 0)
            continue;
        double v = estimate_at(q, o, i);
        if (!isfinite(v))
            continue;
        v = fmin(fmax(v, x->hist_lo), x->hist_hi - eps);
        gsl_histogram_increment(g, v);
    }
    for (size_t b = 0; b < g->n; b++)
        fprintf(st->hist, "%s\t%s\t%s\t%s\t%g\t%.9g\t%s\t%.9g\t%.9g\t%.0f\n", s->name,
                est_spec_source(s), qnames[q], mc->sf->name, mc->ctx.rho, mc->info.h, mc->seed,
                g->range[b], g->range[b + 1], g->bin[b]);
    gsl_histogram_free(g);
}

/* Per-face corners with the error of the first quantity: each triangle (a, b, c)
 * as two gnuplot scans (a b) and (c c), so pm3d draws any mesh, grid or not.    */
static void write_vtx(const study *st, const mesh_ctx *mc, const est_spec *s, unsigned qs, const est_out *o)
{
    const run_exp *x = st->x;
    FILE *vtx = st->sk->vtx;
    const mesh *m = mc->m;
    int q0 = 0;
    while (q0 < Q_COUNT && !(qs & (1u << q0)))
        q0++;
    fprintf(vtx, "# %s %s %s rho %g h %g seed %s: x y z error_%s interior (per face: a b, c c)\n", x->name,
            s->label, mc->sf->name, mc->ctx.rho, mc->info.h, mc->seed, q0 < Q_COUNT ? qnames[q0] : "none");
    for (size_t f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        const int order[4] = {t[0], t[1], t[2], t[2]};
        for (int c = 0; c < 4; c++) {
            size_t i = (size_t) order[c];
            int skip;
            double e = q0 < Q_COUNT ? error_at(q0, o, mc->t, i, x->umbilic, &skip) : (double) NAN;
            fprintf(vtx, "%.9g %.9g %.9g %.9g %d\n%s", m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2], e,
                    m->vflag[i] == 0, c == 1 ? "\n" : c == 3 ? "\n\n" : "");
        }
    }
}

/* Errors of quantity q at interior vertices into st->err; non-finite boundary
 * estimates and skipped near-umbilic vertices are counted.                        */
static size_t collect_errors(study *st, const mesh_ctx *mc, int q, const est_out *o, size_t *nf_b, size_t *skipped)
{
    const mesh *m = mc->m;
    size_t ne = 0;
    *nf_b = *skipped = 0;
    for (size_t i = 0; i < m->nv; i++) {
        int skip;
        double e = error_at(q, o, mc->t, i, st->x->umbilic, &skip);
        if (m->vflag[i] != 0) {
            *nf_b += m->vflag[i] == MESH_BOUNDARY && !isfinite(estimate_at(q, o, i));
            continue;
        }
        if (skip) {
            (*skipped)++;
            continue;
        }
        st->err[ne++] = e;
    }
    return ne;
}

/* Compare the outputs o of spec k (run in secs) with the truth: one row per quantity,
 * the histogram and the vertex dump where asked, errors pooled over seeds.        */
static int score_cell(study *st, const mesh_ctx *mc, int k, const est_out *o, double secs)
{
    const run_exp *x = st->x;
    const est_spec *s = &x->spec[st->sel[k]];
    unsigned qs = spec_quantities(x, s);
    int rc = HX_OK, first_q = 1;
    for (int q = 0; q < Q_COUNT && !rc; q++) {
        if (!(qs & (1u << q)))
            continue;
        size_t nf_b, skipped, ne = collect_errors(st, mc, q, o, &nf_b, &skipped);
        if (st->hist && first_q)
            write_hist(st, mc, s, q, o);
        first_q = 0;
        if (x->nseed > 1) {
            pool *p = &st->pools[k][q];
            rc = pool_add(p, st->err, ne);
            p->nonfinite_b += nf_b;
            p->skipped += skipped;
            p->vertices += mc->m->nv;
            p->seconds += secs;
        }
        met_stats ms;
        met_compute(st->err, ne, &ms);
        row_counts n = {mc->m->nv, nf_b, skipped, mc->seed, secs, st->threads};
        write_row(st->sk->rows, &mc->ctx, s, q, &n, &ms);
    }
    if (st->sk->vtx && !st->dumped && run_is_dump(x, x->spec_text[st->sel[k]])) {
        write_vtx(st, mc, s, qs, o);
        st->dumped = 1;
    }
    return rc;
}

/* Run every selected spec on one sampled mesh; normal fields from normal estimators
 * are computed once per mesh and shared.                                          */
static int run_mesh_specs(study *st, const mesh_ctx *mc, run_event *ev)
{
    const run_exp *x = st->x;
    const char *ncache_e[RUN_MAX]; /* source labels: a source with its parameters */
    est_out ncache[RUN_MAX];
    int ncached = 0, rc = HX_OK;
    for (int k = 0; k < st->nsel && !rc; k++) {
        const est_spec *s = &x->spec[st->sel[k]];
        const double *nin = mc->t->n;
        if (s->e->needs_normal && s->normal) {
            int c = 0;
            while (c < ncached && strcmp(ncache_e[c], s->source) != 0)
                c++;
            if (c == ncached) {
                double ns;
                if ((rc = est_run(s->normal, s->npar, mc->m, NULL, 1, &ncache[c], &ns)))
                    break;
                ncache_e[ncached++] = s->source;
            }
            nin = ncache[c].n;
        }
        ev->spec = s->label;
        ev->spec_index = k;
        if (st->mon && st->mon->cell)
            st->mon->cell(st->mon->ctx, ev, 0);
        est_out o;
        double secs;
        rc = est_run(s->e, s->par, mc->m, nin, 0, &o, &secs);
        if (st->mon && st->mon->cell)
            st->mon->cell(st->mon->ctx, ev, 1);
        if (rc)
            break;
        rc = score_cell(st, mc, k, &o, secs);
        est_out_free(&o);
    }
    for (int c = 0; c < ncached; c++)
        est_out_free(&ncache[c]);
    return rc;
}

static int mesh_number(const run_exp *x, const mesh_idx *ix)
{
    return ((((((ix->sfi * x->nsamp + ix->mi) * x->nrho + ix->ri) * x->nsigma + ix->gi) * x->npower + ix->pi) *
                 x->nsize +
             ix->si) *
                x->nseed +
            ix->sd);
}

/* Sample the mesh at ix, evaluate its truth and run the specs on it. */
static int run_one_mesh(study *st, const mesh_idx *ix)
{
    const run_exp *x = st->x;
    mesh_ctx mc = {.ix = *ix, .sf = x->surf[ix->sfi], .par = x->par[ix->sfi]};
    mc.ctx = (row_ctx){.surface = mc.sf->name, .sampler = x->samplers[ix->mi]->name, .noise = samp_noise_name(x->noise),
                       .rho = x->rho[ix->ri], .sigma = x->sigma[ix->gi], .power = x->power[ix->pi]};
    snprintf(mc.seed, sizeof mc.seed, "%lu", x->seed[ix->sd]);
    samp_opts o;
    run_mesh_opts(x, ix->mi, ix->si, ix->ri, ix->sd, &o);
    samp_noise nz = {x->noise, x->sigma[ix->gi], x->power[ix->pi]};
    mesh *m = NULL;
    truth t = {0};
    int rc = samp_mesh_cached(x->cache_dir[0] ? x->cache_dir : NULL, x->samplers[ix->mi], mc.sf, mc.par, &o, &nz, &m,
                              &mc.info);
    if (rc)
        return rc;
    mc.ctx.h = mc.info.h;
    mc.ctx.spacing = mc.info.spacing;
    mesh_quality(m, &mc.ctx.q);
    qual_merge(&st->pool_q, &mc.ctx.q, ix->sd == 0);
    st->pool_spacing += mc.info.spacing / x->nseed;
    st->pool_h = mc.info.h;
    if ((rc = truth_eval(mc.sf, mc.par, m, truth_needs(x, st->sel, st->nsel), &t)) != 0) {
        mesh_free(m);
        return rc;
    }
    /* The truth is stored; estimators never read uv (meshes from files have none),
     * so give its 16 bytes per vertex back before they run.                       */
    free(m->uv);
    m->uv = NULL;
    free(st->err);
    st->err = hx_alloc(m->nv, sizeof *st->err, "errors");
    if (!st->err) {
        truth_free(&t);
        mesh_free(m);
        return HX_ENOMEM;
    }
    mc.m = m;
    mc.t = &t;
    int nmesh = x->nsurf * x->nsamp * x->nrho * x->nsigma * x->npower * x->nsize * x->nseed;
    run_event ev = {x->name, mc.sf->name, mc.ctx.rho, mc.info.h, x->seed[ix->sd], mc.info.shape, m->nv,
                    ix->sfi, ix->mi, ix->si, mesh_number(x, ix), nmesh, NULL, 0, st->nsel};
    if (st->mon && st->mon->mesh)
        st->mon->mesh(st->mon->ctx, &ev);
    rc = run_mesh_specs(st, &mc, &ev);
    truth_free(&t);
    mesh_free(m);
    return rc;
}

/* Rows with seed "all": the errors of every seed of one size pooled. */
static void write_pooled(study *st, const mesh_idx *ix, double h)
{
    const run_exp *x = st->x;
    row_ctx ctx = {x->surf[ix->sfi]->name, x->samplers[ix->mi]->name, samp_noise_name(x->noise), x->rho[ix->ri],
                   x->sigma[ix->gi], x->power[ix->pi], h, st->pool_spacing, st->pool_q};
    for (int k = 0; k < st->nsel; k++) {
        const est_spec *s = &x->spec[st->sel[k]];
        unsigned qs = spec_quantities(x, s);
        for (int q = 0; q < Q_COUNT; q++) {
            if (!(qs & (1u << q)))
                continue;
            pool *p = &st->pools[k][q];
            met_stats ms;
            met_compute(p->e, p->n, &ms);
            row_counts n = {p->vertices / (size_t) x->nseed, p->nonfinite_b, p->skipped, "all",
                            p->seconds / x->nseed, st->threads};
            write_row(st->sk->rows, &ctx, s, q, &n, &ms);
        }
    }
}

/* All seeds of one size, then the pooled rows. */
static int run_size(study *st, mesh_idx ix)
{
    const run_exp *x = st->x;
    for (int k = 0; k < st->nsel; k++)
        for (int q = 0; q < Q_COUNT; q++) {
            pool *p = &st->pools[k][q];
            p->n = p->nonfinite_b = p->skipped = p->vertices = 0;
            p->seconds = 0.0;
        }
    st->pool_spacing = 0.0;
    int rc = HX_OK;
    for (ix.sd = 0; ix.sd < x->nseed && !rc; ix.sd++)
        rc = run_one_mesh(st, &ix);
    if (!rc && x->nseed > 1) {
        ix.sd = 0;
        write_pooled(st, &ix, st->pool_h);
    }
    return rc;
}

static int select_specs(study *st, const char *only)
{
    const run_exp *x = st->x;
    for (int i = 0; i < x->nspec; i++)
        if (!only || strcmp(only, x->spec_text[i]) == 0 || strcmp(only, x->spec[i].label) == 0)
            st->sel[st->nsel++] = i;
    if (st->nsel > 0)
        return HX_OK;
    char list[2048] = "";
    for (int i = 0; i < x->nspec; i++) {
        strncat(list, i ? " " : "", sizeof list - strlen(list) - 1);
        strncat(list, x->spec_text[i], sizeof list - strlen(list) - 1);
    }
    HX_ERROR(HX_EINVAL, "%s: no estimator '%s' in this study; it has: %s", x->path, only, list);
}

int run_study_mon(const run_exp *x, const char *only, const run_sinks *sk, const run_monitor *mon)
{
    static study st; /* large (pools); one study at a time per process */
    memset(&st, 0, sizeof st);
    st.x = x;
    st.sk = sk;
    st.hist = x->hist_bins > 0 ? sk->hist : NULL;
    st.mon = mon;
    if (select_specs(&st, only))
        return HX_EINVAL;
    st.threads = x->threads;
#ifdef _OPENMP
    if (st.threads > 0)
        omp_set_num_threads(st.threads);
    st.threads = omp_get_max_threads();
#else
    st.threads = 1;
#endif
    fprintf(sk->rows, "%s\n", run_header);
    if (st.hist)
        fprintf(st.hist, "%s\n", run_hist_header);

    /* Every surface x sampler x rho x sigma x power x size x seed. */
    int rc = HX_OK;
    mesh_idx ix = {0};
    for (ix.sfi = 0; ix.sfi < x->nsurf && !rc; ix.sfi++)
        for (ix.mi = 0; ix.mi < x->nsamp && !rc; ix.mi++)
            for (ix.ri = 0; ix.ri < x->nrho && !rc; ix.ri++)
                for (ix.gi = 0; ix.gi < x->nsigma && !rc; ix.gi++)
                    for (ix.pi = 0; ix.pi < x->npower && !rc; ix.pi++)
                        for (ix.si = 0; ix.si < x->nsize && !rc; ix.si++)
                            rc = run_size(&st, ix);
    for (int k = 0; k < RUN_MAX; k++)
        for (int q = 0; q < Q_COUNT; q++)
            free(st.pools[k][q].e);
    free(st.err);
    return rc;
}
