/* run.c: the study runner.  Data flow: sample a mesh per (surface, rho, sigma,
 * noise power, size, seed) with the study's sampler, evaluate the exact truth at
 * each vertex's (u,v), run each estimator (with the normal it asked for), and
 * append to that estimator's per-vertex store (store.h) every vertex's estimate
 * and error of each quantity, its flags (boundary, complete support of the spec
 * from mask_complete, near-umbilic), hop distance and local mesh quality; the
 * estimator's time goes to a separate timing record.  A cell ("run --cell") is one
 * spec's store plus CELL.time; for rows ("run -o", "study", the tests) the stores
 * go to temporary files and the rows are computed from them by the same code as
 * "harness table" (table.c), so a cell's table and a direct run agree exactly.
 * Parsing is in study_parse.c, tables in table.c, orders in orders.c.            */
#include "run.h"

#include "mask.h"
#include "metrics.h"
#include "samp.h"
#include "store.h"

#include <errno.h>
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

uint32_t run_mesh_count(const run_exp *x)
{
    return (uint32_t) (x->nsurf * x->nsamp * x->nrho * x->nsigma * x->npower * x->nsize * x->nseed);
}

int run_resample_mesh(const run_exp *x, uint32_t index, const char *cache_dir, mesh **m, samp_info *info)
{
    uint32_t i = index;
    int sd = (int) (i % (uint32_t) x->nseed);
    i /= (uint32_t) x->nseed;
    int si = (int) (i % (uint32_t) x->nsize);
    i /= (uint32_t) x->nsize;
    int pi = (int) (i % (uint32_t) x->npower);
    i /= (uint32_t) x->npower;
    int gi = (int) (i % (uint32_t) x->nsigma);
    i /= (uint32_t) x->nsigma;
    int ri = (int) (i % (uint32_t) x->nrho);
    i /= (uint32_t) x->nrho;
    int smi = (int) (i % (uint32_t) x->nsamp);
    int sfi = (int) (i / (uint32_t) x->nsamp);
    *m = NULL;
    if (sfi >= x->nsurf)
        return HX_EINVAL;
    samp_opts o;
    run_mesh_opts(x, smi, si, ri, sd, &o);
    samp_noise nz = {x->noise, x->sigma[gi], x->power[pi]};
    int q = hx_set_quiet(1);
    int rc = samp_mesh_cached(cache_dir, x->samplers[smi], x->surf[sfi], x->par[sfi], &o, &nz, m, info);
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


/* Error of quantity q at vertex i (run.h). */
double run_vertex_error(int q, const est_out *o, const est_out *t, size_t i, double umbilic, int *skip)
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

double run_vertex_estimate(int q, const est_out *o, size_t i)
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
    run_cell_sinks sk;              /* store and time NULL: rows mode */
    const run_monitor *mon;
    int sel[RUN_MAX], nsel;         /* the selected specs, indices into x->spec */
    int threads;
    uint32_t nmesh;                 /* meshes in the study */
    store_writer w[RUN_MAX];        /* one store per selected spec */
    FILE *tmp[RUN_MAX];             /* its temporary file (rows mode), or NULL */
    double *secs[RUN_MAX];          /* estimator time per mesh, per spec */
    store_mesh sm;                  /* the current mesh's per-vertex record */
    unsigned char *base_flags;      /* its flags without the spec's mask bit */
    unsigned char *mask;            /* a spec's complete mask */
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
    char seed[32];
    double rho;
    const mesh *m;
    const truth *t;
    samp_info info;
    uint32_t index;
} mesh_ctx;

static unsigned spec_quantities(const run_exp *x, const est_spec *s)
{
    unsigned qs = run_kind_quantities(s->e->kind);
    return x->quantities ? qs & x->quantities : qs;
}

/* Append spec k's outputs o on the current mesh to its store: estimates and errors
 * of its quantities (theta's error also at near-umbilic vertices, which carry
 * STORE_UMBILIC), the complete-support bit.                                     */
static int store_cell(study *st, const mesh_ctx *mc, int k, const est_out *o, double secs)
{
    const run_exp *x = st->x;
    const est_spec *s = &x->spec[st->sel[k]];
    unsigned qs = spec_quantities(x, s);
    const mesh *m = mc->m;
    store_mesh *sm = &st->sm;
    if (mask_complete(m, s, st->mask))
        return HX_ENOMEM;
    for (size_t i = 0; i < m->nv; i++)
        sm->flags[i] = (unsigned char) (st->base_flags[i] | (st->mask[i] ? STORE_COMPLETE : 0));
    for (int q = 0; q < Q_COUNT; q++) {
        if (!(qs & (1u << q)))
            continue;
        double *est = sm->est[q], *err = sm->err[q];
#pragma omp parallel for schedule(static)
        for (long i = 0; i < (long) m->nv; i++) {
            int skip;
            est[i] = run_vertex_estimate(q, o, (size_t) i);
            err[i] = run_vertex_error(q, o, mc->t, (size_t) i, -1.0, &skip);
        }
    }
    st->secs[k][mc->index] = secs;
    return store_put_mesh(&st->w[k], sm, qs);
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
        rc = store_cell(st, mc, k, &o, secs);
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

/* The per-vertex record of the mesh (shared by every spec): flags, hop distance,
 * quality, uv, the mesh's description; the near-umbilic bit where k1, k2 known.   */
static int fill_record(study *st, const mesh_ctx *mc, const mesh *m, const truth *t)
{
    const run_exp *x = st->x;
    store_mesh *sm = &st->sm;
    unsigned all = 0;
    for (int k = 0; k < st->nsel; k++)
        all |= spec_quantities(x, &x->spec[st->sel[k]]);
    if (store_mesh_fill(sm, m, m->uv, all))
        return HX_ENOMEM;
    snprintf(sm->surface, sizeof sm->surface, "%s", mc->sf->name);
    snprintf(sm->sampler, sizeof sm->sampler, "%s", x->samplers[mc->ix.mi]->name);
    snprintf(sm->noise, sizeof sm->noise, "%s", samp_noise_name(x->noise));
    sm->rho = x->rho[mc->ix.ri];
    sm->sigma = x->sigma[mc->ix.gi];
    sm->power = x->power[mc->ix.pi];
    sm->h = mc->info.h;
    sm->spacing = mc->info.spacing;
    sm->seed = x->seed[mc->ix.sd];
    sm->index = mc->index;
    sm->seed_index = (uint32_t) mc->ix.sd;
    sm->nseed = (uint32_t) x->nseed;
    mesh_quality(m, &sm->q);
    free(st->base_flags);
    free(st->mask);
    st->base_flags = hx_alloc(m->nv ? m->nv : 1, 1, "vertex flags");
    st->mask = hx_alloc(m->nv ? m->nv : 1, 1, "support mask");
    if (!st->base_flags || !st->mask)
        return HX_ENOMEM;
    for (size_t i = 0; i < m->nv; i++) {
        unsigned char f = sm->flags[i];
        if (t->k1 && fabs(t->k1[i] - t->k2[i]) < x->umbilic)
            f |= STORE_UMBILIC;
        st->base_flags[i] = f;
    }
    return HX_OK;
}

/* Sample the mesh at ix, evaluate its truth and run the specs on it. */
static int run_one_mesh(study *st, const mesh_idx *ix)
{
    const run_exp *x = st->x;
    mesh_ctx mc = {.ix = *ix, .sf = x->surf[ix->sfi], .par = x->par[ix->sfi], .rho = x->rho[ix->ri]};
    mc.index = (uint32_t) mesh_number(x, ix);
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
    if ((rc = truth_eval(mc.sf, mc.par, m, truth_needs(x, st->sel, st->nsel), &t)) != 0 ||
        (rc = fill_record(st, &mc, m, &t)) != 0) {
        truth_free(&t);
        mesh_free(m);
        return rc;
    }
    /* The truth and uv are stored; estimators never read uv (meshes from files have
     * none), so give its 16 bytes per vertex back before they run.                */
    free(m->uv);
    m->uv = NULL;
    mc.m = m;
    mc.t = &t;
    run_event ev = {x->name, mc.sf->name, mc.rho, mc.info.h, x->seed[ix->sd], mc.info.shape, m->nv,
                    ix->sfi, ix->mi, ix->si, (int) mc.index, (int) st->nmesh, NULL, 0, st->nsel};
    if (st->mon && st->mon->mesh)
        st->mon->mesh(st->mon->ctx, &ev);
    rc = run_mesh_specs(st, &mc, &ev);
    truth_free(&t);
    mesh_free(m);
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

/* Every surface x sampler x rho x sigma x power x size x seed. */
static int run_meshes(study *st)
{
    const run_exp *x = st->x;
    int rc = HX_OK;
    mesh_idx ix = {0};
    for (ix.sfi = 0; ix.sfi < x->nsurf && !rc; ix.sfi++)
        for (ix.mi = 0; ix.mi < x->nsamp && !rc; ix.mi++)
            for (ix.ri = 0; ix.ri < x->nrho && !rc; ix.ri++)
                for (ix.gi = 0; ix.gi < x->nsigma && !rc; ix.gi++)
                    for (ix.pi = 0; ix.pi < x->npower && !rc; ix.pi++)
                        for (ix.si = 0; ix.si < x->nsize && !rc; ix.si++)
                            for (ix.sd = 0; ix.sd < x->nseed && !rc; ix.sd++)
                                rc = run_one_mesh(st, &ix);
    return rc;
}

/* Start the store of selected spec k on fp. */
static int begin_store(study *st, int k, FILE *fp, const char *name)
{
    const run_exp *x = st->x;
    const est_spec *s = &x->spec[st->sel[k]];
    store_head h;
    memset(&h, 0, sizeof h);
    snprintf(h.study, sizeof h.study, "%s", x->name);
    snprintf(h.path, sizeof h.path, "%s", x->path);
    h.has_est = x->hist_bins > 0;
    snprintf(h.spec, sizeof h.spec, "%s", x->spec_text[st->sel[k]]);
    snprintf(h.name, sizeof h.name, "%s", s->name);
    snprintf(h.source, sizeof h.source, "%s", est_spec_source(s));
    snprintf(h.label, sizeof h.label, "%s", s->label);
    h.quantities = spec_quantities(x, s);
    h.umbilic = x->umbilic;
    h.nmesh = st->nmesh;
    st->secs[k] = hx_alloc(st->nmesh ? st->nmesh : 1, sizeof(double), "timings");
    if (!st->secs[k])
        return HX_ENOMEM;
    return store_begin(&st->w[k], fp, name, &h);
}

/* Run the selected specs into stores (ck: a cell; NULL: temporaries, rows to rows). */
static int study_run(const run_exp *x, const char *only, const run_cell_sinks *ck, const run_sinks *rs,
                     const run_monitor *mon)
{
    static study st; /* large; one study at a time per process */
    memset(&st, 0, sizeof st);
    st.x = x;
    if (ck)
        st.sk = *ck;
    const run_cell_sinks *sk = &st.sk;
    st.mon = mon;
    if (select_specs(&st, only))
        return HX_EINVAL;
    if (sk->store && st.nsel != 1)
        HX_ERROR(HX_EINVAL, "%s: a cell holds one estimator; select one with --only", x->path);
    st.threads = x->threads;
#ifdef _OPENMP
    if (st.threads > 0)
        omp_set_num_threads(st.threads);
    st.threads = omp_get_max_threads();
#else
    st.threads = 1;
#endif
    st.nmesh = (uint32_t) (x->nsurf * x->nsamp * x->nrho * x->nsigma * x->npower * x->nsize * x->nseed);
    int rc = HX_OK;
    for (int k = 0; k < st.nsel && !rc; k++) {
        FILE *fp = sk->store;
        if (!fp) {
            fp = st.tmp[k] = tmpfile();
            if (!fp)
                HX_REPORT(rc = HX_EIO, "cannot create a temporary store: %s", strerror(errno));
        }
        if (!rc)
            rc = begin_store(&st, k, fp, sk->name ? sk->name : "a temporary store");
    }
    if (!rc)
        rc = run_meshes(&st);
    for (int k = 0; k < st.nsel && !rc; k++)
        rc = store_end(&st.w[k]);
    if (!rc && sk->time)
        rc = store_write_time(sk->time, st.threads, st.secs[0], st.nmesh);
    if (!rc && !ck) {
        /* The rows from the stores, by the code of "harness table". */
        run_cell_src src[RUN_MAX];
        for (int k = 0; k < st.nsel; k++) {
            rewind(st.tmp[k]);
            src[k] = (run_cell_src){"a temporary store", st.tmp[k], st.secs[k], st.threads};
        }
        rc = run_rows_from_stores(x, st.nsel, src, rs->rows, x->hist_bins > 0 ? rs->hist : NULL, NULL);
        /* The vertex dump from the dump spec's store, as "harness dump" writes it. */
        for (int k = 0; k < st.nsel && !rc && rs->vtx; k++) {
            if (!run_is_dump(x, x->spec_text[st.sel[k]]))
                continue;
            store_reader r;
            rewind(st.tmp[k]);
            if (!(rc = store_open_fp(&r, st.tmp[k], "a temporary store")))
                rc = store_write_dump(rs->vtx, &r, 1, x, x->cache_dir[0] ? x->cache_dir : NULL);
            break;
        }
    }
    for (int k = 0; k < st.nsel; k++) {
        if (st.tmp[k])
            fclose(st.tmp[k]);
        free(st.secs[k]);
    }
    store_mesh_free(&st.sm);
    free(st.base_flags);
    free(st.mask);
    return rc;
}

int run_study_mon(const run_exp *x, const char *only, const run_sinks *sk, const run_monitor *mon)
{
    return study_run(x, only, NULL, sk, mon);
}

int run_cell_mon(const run_exp *x, const char *only, const run_cell_sinks *ck, const run_monitor *mon)
{
    if (!ck->store)
        HX_ERROR(HX_EINVAL, "%s: a cell needs a store", x->path);
    return study_run(x, only, ck, NULL, mon);
}
