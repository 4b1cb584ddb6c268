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
#include "dump.h"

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

/* The memory model (docs/metrics.md, "Memory"): while an estimator runs, the
 * process holds the mesh (x, f, rings, flags: about 77 bytes per vertex on a
 * grid; the mesh's shared quantities, mesh_need_*, only while an estimator that
 * asks for them runs), the estimator's outputs (8 to 56), the normal it takes (24,
 * when one), the store record (flags, hop, smallest angle and the spec's flags:
 * 7) and the estimator's own scratch; nothing else is whole-mesh.  The truth is
 * evaluated once per mesh, in chunks; the exact normal is kept as an array only
 * while a spec still takes it as input, and every field the errors need is
 * spilled, field by field, to a temporary file, read back in chunks while a
 * spec's errors are formed and streamed into its store (store_put_values), so
 * neither whole-mesh truth nor whole-mesh estimate and error arrays exist.  The
 * values are the same doubles as before (the same eval, the same
 * run_vertex_error), so stores and tables are byte-identical to the whole-array
 * layout.                                                                      */

/* Truth fields, as spilled (one file each); widths in doubles. */
enum { TF_N, TF_H, TF_K, TF_K1, TF_K2, TF_D1, TF_COUNT };
static const int tf_width[TF_COUNT] = {3, 1, 1, 1, 1, 3};
/* Vertices per chunk of truth, estimates and errors. */
#define RUN_CHUNK 16384

/* What a study needs of the truth (bits): the exact normal as an estimator's input
 * (a whole array), the spilled fields (1 << TF_x), the near-umbilic flag.       */
typedef struct {
    int normal_input;
    unsigned spill;
    int umbilic;
} truth_need;

/* The truth fields quantity q's errors read (run_vertex_error reads k1 and k2 for
 * theta's umbilic test too). */
static unsigned quantity_fields(int q)
{
    switch (q) {
    case Q_H: return 1u << TF_H;
    case Q_K: return 1u << TF_K;
    case Q_K1: return 1u << TF_K1;
    case Q_K2: return 1u << TF_K2;
    case Q_THETA: return (1u << TF_D1) | (1u << TF_K1) | (1u << TF_K2);
    case Q_NORMAL: return 1u << TF_N;
    }
    return 0;
}

static unsigned spec_quantities(const run_exp *x, const est_spec *s)
{
    unsigned qs = run_kind_quantities(s->e->kind);
    return x->quantities ? qs & x->quantities : qs;
}

/* Does spec s take the exact normal as input? */
static int takes_exact_normal(const est_spec *s) { return s->e->needs_normal && !s->normal; }

static truth_need truth_needs(const run_exp *x, const int *sel, int nsel)
{
    truth_need need = {0, 0, 0};
    for (int k = 0; k < nsel; k++) {
        const est_spec *s = &x->spec[sel[k]];
        unsigned qs = spec_quantities(x, s);
        need.normal_input |= takes_exact_normal(s);
        for (int q = 0; q < Q_COUNT; q++)
            if (qs & (1u << q))
                need.spill |= quantity_fields(q);
        if (qs & ((1u << Q_K1) | (1u << Q_K2) | (1u << Q_THETA)))
            need.umbilic = 1;                      /* theta skips near-umbilic k1 - k2 */
    }
    return need;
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
    int idx[DUMP_MAXSPEC], n = 0;
    uint32_t mesh_n;
    if (!x->dump[0] || dump_spec_list(x, x->path, idx, &n, &mesh_n))
        return 0;
    for (int i = 0; i < x->nspec; i++)
        if (strcmp(x->spec_text[i], spec) == 0 || strcmp(x->spec[i].label, spec) == 0) {
            for (int k = 0; k < n; k++)
                if (idx[k] == i)
                    return 1;
            return 0;
        }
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
    store_mesh sm;                  /* the current mesh's record (store_mesh_fill_record) */
    unsigned char *flags;           /* a spec's flags: sm.flags and its complete bit */
    truth_need need;                /* of the selected specs */
    FILE *spill[TF_COUNT];          /* the truth fields of the current mesh */
    double *tbuf[TF_COUNT];         /* a chunk of each (RUN_CHUNK vertices) */
    double *ubuf;                   /* a chunk of uv */
    double *vbuf;                   /* a chunk of estimates or errors */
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
    mesh *m;
    double *normal;                 /* the exact normal (nv by 3) while a spec takes it */
    samp_info info;
    uint32_t index;
} mesh_ctx;

static int spill_error(const char *what)
{
    HX_ERROR(HX_EIO, "cannot %s the temporary truth file: %s", what, strerror(errno));
}

/* Evaluate the truth of every vertex of m at its (u,v) once, in chunks (in
 * parallel within a chunk): the exact normal into mc->normal when a spec takes
 * it, the near-umbilic bit into the record's flags, and every field the errors
 * need into its spill file (each chunk at its place).  The exact normal takes
 * uv's place: uv is grown to 3 doubles per vertex and overwritten from the last
 * chunk back (each chunk's uv copied out first; a chunk's normals land at or
 * after its own uv, on chunks already done), so uv (16 bytes per vertex) and the
 * normal (24) never both exist; m->uv is NULL afterwards either way.          */
static int truth_eval(study *st, mesh_ctx *mc)
{
    const run_exp *x = st->x;
    mesh *m = mc->m;
    const surface *sf = mc->sf;
    const double *par = mc->par;
    size_t nv = m->nv;
    truth_need need = st->need;
    if (!m->uv)
        HX_ERROR(HX_EINVAL, "%s: a sampled mesh without parameter points (sampler %s)", x->path,
                 x->samplers[mc->ix.mi]->name);
    for (int f = 0; f < TF_COUNT; f++)
        if ((need.spill & (1u << f)) && !st->spill[f] && !(st->spill[f] = tmpfile()))
            return spill_error("create");
    double *n = NULL;
    if (need.normal_input) {
        n = realloc(m->uv, 3 * (nv ? nv : 1) * sizeof(double));
        if (!n)
            HX_ERROR(HX_ENOMEM, "out of memory: exact normals need %.3g MB", 24e-6 * (double) nv);
        m->uv = n;
    }
    unsigned char *flags = st->sm.flags;
    double *tb[TF_COUNT], *ub = st->ubuf;
    memcpy(tb, st->tbuf, sizeof tb);
    size_t nchunk = (nv + RUN_CHUNK - 1) / RUN_CHUNK;
    for (size_t c = nchunk; c-- > 0;) {
        size_t i0 = c * RUN_CHUNK, nc = nv - i0 < RUN_CHUNK ? nv - i0 : RUN_CHUNK;
        memcpy(ub, m->uv + 2 * i0, 2 * nc * sizeof(double));
#pragma omp parallel for schedule(static)
        for (long j = 0; j < (long) nc; j++) {
            size_t i = i0 + (size_t) j;
            surf_point p;
            sf->eval(par, ub[2 * j], ub[2 * j + 1], &p);
            if (n)
                memcpy(n + 3 * i, p.n, sizeof p.n);
            memcpy(tb[TF_N] + 3 * j, p.n, sizeof p.n);
            tb[TF_H][j] = p.H;
            tb[TF_K][j] = p.K;
            tb[TF_K1][j] = p.k1;
            tb[TF_K2][j] = p.k2;
            memcpy(tb[TF_D1] + 3 * j, p.d1, sizeof p.d1);
            if (need.umbilic && fabs(p.k1 - p.k2) < x->umbilic)
                flags[i] |= STORE_UMBILIC;
        }
        for (int f = 0; f < TF_COUNT; f++) {
            if (!(need.spill & (1u << f)))
                continue;
            size_t w = sizeof(double) * (size_t) tf_width[f];
            if (fseeko(st->spill[f], (off_t) (i0 * w), SEEK_SET) != 0 || fwrite(tb[f], w, nc, st->spill[f]) != nc)
                return spill_error("write");
        }
    }
    for (int f = 0; f < TF_COUNT; f++)
        if ((need.spill & (1u << f)) && fflush(st->spill[f]) != 0)
            return spill_error("write");
    if (n) {
        mc->normal = n;
    } else {
        free(m->uv);
    }
    m->uv = NULL;
    return HX_OK;
}

/* Outputs o seen from vertex i0 on (a view into the same arrays). */
static est_out out_from(const est_out *o, size_t i0)
{
    est_out v;
    v.n = o->n ? o->n + 3 * i0 : NULL;
    v.H = o->H ? o->H + i0 : NULL;
    v.K = o->K ? o->K + i0 : NULL;
    v.k1 = o->k1 ? o->k1 + i0 : NULL;
    v.k2 = o->k2 ? o->k2 + i0 : NULL;
    v.d1 = o->d1 ? o->d1 + 3 * i0 : NULL;
    return v;
}

/* Append spec k's outputs o on the current mesh to its store, streamed in chunks:
 * per quantity its estimates (when the store keeps them) and its errors (theta's
 * also at near-umbilic vertices, which carry STORE_UMBILIC), against the truth
 * read back from the spill files; the flags with the complete-support bit are in
 * st->flags (spec_flags).                                                        */
static int store_cell(study *st, const mesh_ctx *mc, int k, const est_out *o, double secs)
{
    const run_exp *x = st->x;
    const est_spec *s = &x->spec[st->sel[k]];
    unsigned qs = spec_quantities(x, s);
    size_t nv = mc->m->nv;
    store_writer *w = &st->w[k];
    store_mesh rec = st->sm;
    rec.flags = st->flags;
    int rc = store_put_mesh_begin(w, &rec, qs);
    double *v = st->vbuf;
    for (int q = 0; q < Q_COUNT && !rc; q++) {
        if (!(qs & (1u << q)))
            continue;
        for (size_t i0 = 0; i0 < nv && !rc && w->has_est; i0 += RUN_CHUNK) {
            size_t nc = nv - i0 < RUN_CHUNK ? nv - i0 : RUN_CHUNK;
            est_out ov = out_from(o, i0);
#pragma omp parallel for schedule(static)
            for (long j = 0; j < (long) nc; j++)
                v[j] = run_vertex_estimate(q, &ov, (size_t) j);
            rc = store_put_values(w, v, nc);
        }
        unsigned fields = quantity_fields(q);
        for (int f = 0; f < TF_COUNT; f++)
            if (fields & (1u << f))
                rewind(st->spill[f]);
        for (size_t i0 = 0; i0 < nv && !rc; i0 += RUN_CHUNK) {
            size_t nc = nv - i0 < RUN_CHUNK ? nv - i0 : RUN_CHUNK;
            est_out ov = out_from(o, i0), tc = {0};
            double **slot[TF_COUNT] = {&tc.n, &tc.H, &tc.K, &tc.k1, &tc.k2, &tc.d1};
            for (int f = 0; f < TF_COUNT && !rc; f++) {
                if (!(fields & (1u << f)))
                    continue;
                if (fread(st->tbuf[f], sizeof(double) * (size_t) tf_width[f], nc, st->spill[f]) != nc)
                    rc = spill_error("read");
                *slot[f] = st->tbuf[f];
            }
            if (rc)
                break;
#pragma omp parallel for schedule(static)
            for (long j = 0; j < (long) nc; j++) {
                int skip;
                v[j] = run_vertex_error(q, &ov, &tc, (size_t) j, -1.0, &skip);
            }
            rc = store_put_values(w, v, nc);
        }
    }
    if (!rc)
        rc = store_put_mesh_end(w);
    st->secs[k][mc->index] = secs;
    return rc;
}

/* Spec s's flags on m: the mesh's (st->sm.flags) with STORE_COMPLETE where its
 * support is complete (mask_complete, which depends on the mesh and the spec
 * only, so it is computed before the estimator runs, not beside its outputs).   */
static int spec_flags(study *st, const mesh *m, const est_spec *s)
{
    int rc = mask_complete(m, s, st->flags);
    if (rc)
        return rc;
    for (size_t i = 0; i < m->nv; i++)
        st->flags[i] = (unsigned char) (st->sm.flags[i] | (st->flags[i] ? STORE_COMPLETE : 0));
    return HX_OK;
}

/* Keep only the normal of a normal source's outputs (the rest is not read). */
static void keep_normal(est_out *o)
{
    double *n = o->n;
    o->n = NULL;
    est_out_free(o);
    o->n = n;
}

/* Run every selected spec on one sampled mesh; normal fields from normal estimators
 * are computed once per mesh and shared, each freed after the last spec that
 * takes it, like the exact normal; the mesh's cached quantities (mesh_need_*)
 * are dropped after each estimator, so each pays for its own, as in a cell.     */
static int run_mesh_specs(study *st, mesh_ctx *mc, run_event *ev)
{
    const run_exp *x = st->x;
    const char *ncache_e[RUN_MAX]; /* source labels: a source with its parameters */
    est_out ncache[RUN_MAX];
    int ncached = 0, rc = HX_OK;
    for (int k = 0; k < st->nsel && !rc; k++) {
        const est_spec *s = &x->spec[st->sel[k]];
        const double *nin = mc->normal;
        int c = -1;
        if (s->e->needs_normal && s->normal) {
            c = 0;
            while (c < ncached && strcmp(ncache_e[c], s->source) != 0)
                c++;
            if (c == ncached) {
                double ns;
                rc = est_run(s->normal, s->npar, mc->m, NULL, 1, &ncache[c], &ns);
                mesh_drop_quantities(mc->m);
                if (rc)
                    break;
                keep_normal(&ncache[c]);
                ncache_e[ncached++] = s->source;
            }
            nin = ncache[c].n;
        }
        if ((rc = spec_flags(st, mc->m, s)) != 0)
            break;
        ev->spec = s->label;
        ev->spec_index = k;
        if (st->mon && st->mon->cell)
            st->mon->cell(st->mon->ctx, ev, 0);
        est_out o;
        double secs;
        rc = est_run(s->e, s->par, mc->m, nin, 0, &o, &secs);
        mesh_drop_quantities(mc->m);
        if (st->mon && st->mon->cell)
            st->mon->cell(st->mon->ctx, ev, 1);
        if (rc)
            break;
        rc = store_cell(st, mc, k, &o, secs);
        est_out_free(&o);
        /* Give back a normal no later spec takes. */
        int later_exact = 0, later_src = 0;
        for (int l = k + 1; l < st->nsel; l++) {
            const est_spec *t = &x->spec[st->sel[l]];
            later_exact |= takes_exact_normal(t);
            later_src |= c >= 0 && t->e->needs_normal && t->normal && strcmp(t->source, s->source) == 0;
        }
        if (!later_exact) {
            free(mc->normal);
            mc->normal = NULL;
        }
        if (c >= 0 && !later_src)
            est_out_free(&ncache[c]);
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
 * smallest angle (store_mesh_fill_record), the mesh's description, and room for
 * a spec's flags.                                                                */
static int fill_record(study *st, const mesh_ctx *mc, const mesh *m)
{
    const run_exp *x = st->x;
    store_mesh *sm = &st->sm;
    if (store_mesh_fill_record(sm, m))
        return HX_ENOMEM;
    /* sm->flags are the spec-independent flags (truth_eval adds the near-umbilic
     * bit); a spec's, with its complete bit, go to st->flags (spec_flags).      */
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
    free(st->flags);
    st->flags = hx_alloc(m->nv ? m->nv : 1, 1, "support mask");
    return st->flags ? HX_OK : HX_ENOMEM;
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
    int rc = samp_mesh_cached(x->cache_dir[0] ? x->cache_dir : NULL, x->samplers[ix->mi], mc.sf, mc.par, &o, &nz, &m,
                              &mc.info);
    if (rc)
        return rc;
    mc.m = m;
    /* truth_eval consumes uv (estimators never read it; meshes from files have
     * none): it becomes the exact normal or is freed before the estimators run. */
    if ((rc = fill_record(st, &mc, m)) != 0 || (rc = truth_eval(st, &mc)) != 0) {
        free(mc.normal);
        mesh_free(m);
        return rc;
    }
    run_event ev = {x->name, mc.sf->name, mc.rho, mc.info.h, x->seed[ix->sd], mc.info.shape, m->nv,
                    ix->sfi, ix->mi, ix->si, (int) mc.index, (int) st->nmesh, NULL, 0, st->nsel};
    if (st->mon && st->mon->mesh)
        st->mon->mesh(st->mon->ctx, &ev);
    rc = run_mesh_specs(st, &mc, &ev);
    free(mc.normal);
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
    st.need = truth_needs(x, st.sel, st.nsel);
    int rc = HX_OK;
    for (int f = 0; f < TF_COUNT && !rc; f++)
        if (!(st.tbuf[f] = hx_alloc(RUN_CHUNK * (size_t) tf_width[f], sizeof(double), "truth chunk")))
            rc = HX_ENOMEM;
    if (!rc && (!(st.vbuf = hx_alloc(RUN_CHUNK, sizeof(double), "value chunk")) ||
                !(st.ubuf = hx_alloc(2 * RUN_CHUNK, sizeof(double), "uv chunk"))))
        rc = HX_ENOMEM;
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
    /* The run's per-vertex state is not needed for the rows. */
    store_mesh_free(&st.sm);
    free(st.flags);
    st.flags = NULL;
    for (int f = 0; f < TF_COUNT; f++) {
        if (st.spill[f])
            fclose(st.spill[f]);
        free(st.tbuf[f]);
    }
    free(st.vbuf);
    free(st.ubuf);
    if (!rc && !ck) {
        /* The rows from the stores, by the code of "harness table". */
        run_cell_src src[RUN_MAX];
        for (int k = 0; k < st.nsel; k++) {
            rewind(st.tmp[k]);
            src[k] = (run_cell_src){"a temporary store", st.tmp[k], st.secs[k], st.threads};
        }
        rc = run_rows_from_stores(x, st.nsel, src, rs->rows, x->hist_bins > 0 ? rs->hist : NULL, NULL);
        /* The vertex dump of the dump key's first spec on its mesh (mesh=N, default
         * 1), from that spec's store, as "harness dump --mesh N" writes it.       */
        int didx[DUMP_MAXSPEC], nd = 0;
        uint32_t dmesh = 1;
        if (!rc && rs->vtx && x->dump[0])
            rc = dump_spec_list(x, x->path, didx, &nd, &dmesh);
        for (int k = 0; k < st.nsel && !rc && rs->vtx && nd > 0; k++) {
            if (st.sel[k] != didx[0])
                continue;
            store_reader r;
            rewind(st.tmp[k]);
            if (!(rc = store_open_fp(&r, st.tmp[k], "a temporary store")))
                rc = store_write_dump(rs->vtx, &r, dmesh, x, x->cache_dir[0] ? x->cache_dir : NULL);
            break;
        }
    }
    for (int k = 0; k < st.nsel; k++) {
        if (st.tmp[k])
            fclose(st.tmp[k]);
        free(st.secs[k]);
    }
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
