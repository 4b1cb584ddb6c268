/* table.c: the column table of result rows, and tables from cells: every row,
 * histogram and angle bin is computed from the cells' per-vertex stores
 * (store.h) over the vertices of the study's measure (interior, complete or
 * common; docs/studies.md), so a new metric or mask needs no estimator to rerun.
 * Fitted orders: orders.c.
 * Every reader here looks columns up by header name (run_col), never by position,
 * and holds rows in growing arrays: no fixed row limits.                         */
#include "run.h"

#include "metrics.h"
#include "store.h"
#include "provenance.h"

#include <gsl/gsl_histogram.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

const run_column run_columns[] = {
    {"estimator", "text", "estimator name"},
    {"normals", "text", "normal source: exact, a normal estimator, or - when none is used"},
    {"quantity", "text", "H K k1 k2 theta normal"},
    {"surface", "text", "surface name"},
    {"rho", "real", "perturbation length / h"},
    {"h", "real", "the sampler's h for this mesh"},
    {"vertices", "count", "vertices of the mesh (mean over seeds in pooled rows)"},
    {"measured", "count",
     "vertices compared: the measure's set (interior, complete support, or common to all "
     "estimators) less the near-umbilic ones for theta; the non-finite among them are in nonfinite"},
    {"seed", "text", "generator seed, or all for the pooled rows"},
    {"rms", "real", "root mean square of the error"},
    {"mean", "real", "mean signed error (bias)"},
    {"max", "real", "largest absolute error"},
    {"median", "real", "median absolute error"},
    {"p99", "real", "99th percentile of the absolute error"},
    {"nonfinite", "count", "measured vertices whose estimate is NaN or infinite (not in the statistics)"},
    {"nonfinite_boundary", "count", "boundary vertices whose estimate is not finite (not measured)"},
    {"skipped", "count", "near-umbilic vertices the direction error leaves out"},
    {"seconds", "real", "wall time of the estimator on the whole mesh"},
    {"us_per_vertex", "real", "seconds / vertices * 1e6"},
    {"threads", "count", "OpenMP threads"},
    {"sampler", "text", "the sampler that made the mesh"},
    {"noise", "text", "none normal tangent iso"},
    {"sigma", "real", "noise standard deviation / h^noise_power"},
    {"noise_power", "real", "exponent of h in the noise's standard deviation"},
    {"spacing", "real", "sqrt(parameter-domain area / vertices)"},
    {"min_angle", "real", "smallest triangle angle of the mesh, degrees (over all seeds when pooled)"},
    {"max_angle", "real", "largest triangle angle of the mesh, degrees"},
    {"valence_min", "count", "smallest valence of an interior vertex"},
    {"valence_max", "count", "largest valence of an interior vertex"},
    {NULL, NULL, NULL}};

const char run_header[] =
    "estimator\tnormals\tquantity\tsurface\trho\th\tvertices\tmeasured\tseed\trms\tmean\tmax\tmedian\tp99\t"
    "nonfinite\tnonfinite_boundary\tskipped\tseconds\tus_per_vertex\tthreads\t"
    "sampler\tnoise\tsigma\tnoise_power\tspacing\tmin_angle\tmax_angle\tvalence_min\tvalence_max";

int run_col(char *const *f, int n, const char *name)
{
    for (int k = 0; k < n; k++)
        if (strcmp(f[k], name) == 0)
            return k;
    return -1;
}

int run_split_tabs(char *line, char **f, int cap)
{
    int n = 0;
    line[strcspn(line, "\n")] = '\0';
    for (char *p = line;; p++) {
        if (n < cap)
            f[n++] = p;
        p = strchr(p, '\t');
        if (!p)
            break;
        *p = '\0';
    }
    return n;
}

/* ---- the summary pivot ------------------------------------------------------------- */

enum { NCOL = 64 };

typedef struct {          /* the columns a reader needs, found by name */
    const char *name;
    int at;
} colref;

static int find_cols(char **hdr, int n, colref *c, int nc, const char *table)
{
    for (int k = 0; k < nc; k++)
        if ((c[k].at = run_col(hdr, n, c[k].name)) < 0)
            HX_ERROR(HX_EINVAL, "%s: no column '%s' in the header", table, c[k].name);
    return HX_OK;
}

typedef struct {
    char key[512], est[96], src[96], rest[256];
    double rms[3], med, p99, max, secs, us;
    long nonfinite;
} sum_row;

enum { S_EST, S_SRC, S_Q, S_SURF, S_RHO, S_H, S_VERT, S_SEED, S_RMS, S_MAX, S_MED, S_P99, S_NF, S_SECS, S_US,
       S_SAMP, S_NOISE, S_SIGMA, S_POW, S_N };

static sum_row *sum_find(sum_row **r, size_t *n, size_t *cap, char **f, const colref *c)
{
    char key[512];
    snprintf(key, sizeof key, "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s", f[c[S_EST].at], f[c[S_SRC].at],
             f[c[S_SURF].at], f[c[S_RHO].at], f[c[S_H].at], f[c[S_SEED].at], f[c[S_SAMP].at],
             f[c[S_NOISE].at], f[c[S_SIGMA].at], f[c[S_POW].at]);
    for (size_t k = 0; k < *n; k++)
        if (strcmp((*r)[k].key, key) == 0)
            return &(*r)[k];
    if (*n == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
        sum_row *nr = realloc(*r, nc * sizeof *nr);
        if (!nr)
            return NULL;
        *r = nr;
        *cap = nc;
    }
    sum_row *s = &(*r)[(*n)++];
    memset(s, 0, sizeof *s);
    snprintf(s->key, sizeof s->key, "%s", key);
    snprintf(s->est, sizeof s->est, "%s", f[c[S_EST].at]);
    snprintf(s->src, sizeof s->src, "%s", f[c[S_SRC].at]);
    snprintf(s->rest, sizeof s->rest, "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s", f[c[S_SURF].at], f[c[S_RHO].at],
             f[c[S_H].at], f[c[S_VERT].at], f[c[S_SEED].at], f[c[S_SAMP].at], f[c[S_NOISE].at],
             f[c[S_SIGMA].at], f[c[S_POW].at]);
    s->rms[0] = s->rms[1] = s->rms[2] = (double) NAN;
    s->med = s->p99 = s->max = (double) NAN;
    return s;
}

/* The summary (pivot) of long rows: one line per (estimator, normals, surface, rho,
 * h, seed, sampler, noise) with the RMS of H, K and theta side by side, plus H's
 * outlier statistics.                                                            */
static int write_summary(FILE *longrows, FILE *out)
{
    fprintf(out, "estimator\tnormals\trms_H\trms_K\trms_theta\tseconds\tus_per_vertex\t"
                 "median_H\tp99_H\tmax_H\tnonfinite\tsurface\trho\th\tvertices\tseed\t"
                 "sampler\tnoise\tsigma\tnoise_power\n");
    colref c[S_N] = {{"estimator", 0}, {"normals", 0}, {"quantity", 0}, {"surface", 0}, {"rho", 0}, {"h", 0},
                     {"vertices", 0}, {"seed", 0}, {"rms", 0}, {"max", 0}, {"median", 0}, {"p99", 0},
                     {"nonfinite", 0}, {"seconds", 0}, {"us_per_vertex", 0}, {"sampler", 0}, {"noise", 0},
                     {"sigma", 0}, {"noise_power", 0}};
    char line[8192], *f[NCOL];
    rewind(longrows);
    if (!fgets(line, sizeof line, longrows))
        return HX_OK;
    int nh = run_split_tabs(line, f, NCOL);
    if (find_cols(f, nh, c, S_N, "summary"))
        return HX_EINVAL;
    sum_row *r = NULL;
    size_t n = 0, cap = 0;
    while (fgets(line, sizeof line, longrows)) {
        if (run_split_tabs(line, f, NCOL) != nh)
            continue;
        sum_row *s = sum_find(&r, &n, &cap, f, c);
        if (!s) {
            free(r);
            HX_ERROR(HX_ENOMEM, "out of memory building a summary");
        }
        const char *qn = f[c[S_Q].at];
        int q = strcmp(qn, "H") == 0 ? 0 : strcmp(qn, "K") == 0 ? 1 : strcmp(qn, "theta") == 0 ? 2 : -1;
        if (q < 0)
            continue;
        s->rms[q] = strtod(f[c[S_RMS].at], NULL);
        if (q == 0) {
            s->med = strtod(f[c[S_MED].at], NULL);
            s->p99 = strtod(f[c[S_P99].at], NULL);
            s->max = strtod(f[c[S_MAX].at], NULL);
        }
        s->nonfinite += strtol(f[c[S_NF].at], NULL, 10);
        s->secs = strtod(f[c[S_SECS].at], NULL);
        s->us = strtod(f[c[S_US].at], NULL);
    }
    for (size_t k = 0; k < n; k++)
        fprintf(out, "%s\t%s\t%.6e\t%.6e\t%.6e\t%.6f\t%.6f\t%.6e\t%.6e\t%.6e\t%ld\t%s\n", r[k].est, r[k].src,
                r[k].rms[0], r[k].rms[1], r[k].rms[2], r[k].secs, r[k].us, r[k].med, r[k].p99, r[k].max,
                r[k].nonfinite, r[k].rest);
    free(r);
    return HX_OK;
}

/* ---- rows from per-vertex stores ------------------------------------------------- */

static const char *const measure_names[] = {"interior", "complete", "common"};

const char *run_measure_name(int measure) { return measure_names[measure]; }

int run_row_from_errors(FILE *out, const run_row_meta *r, size_t n, const double *est, const double *err,
                        const unsigned char *vflag, const unsigned char *use, const unsigned char *umbilic,
                        double *scratch)
{
    double *e = scratch ? scratch : hx_alloc(n ? n : 1, sizeof *e, "errors");
    if (!e)
        return HX_ENOMEM;
    size_t ne = 0, nf_b = 0, skipped = 0;
    for (size_t i = 0; i < n; i++) {
        if (vflag[i] == MESH_BOUNDARY && !isfinite(est[i]))
            nf_b++;
        if (use ? !use[i] : vflag[i] != 0)
            continue;
        if (r->quantity == Q_THETA && umbilic && umbilic[i]) {
            skipped++;
            continue;
        }
        e[ne++] = err[i];
    }
    met_stats st;
    met_compute(e, ne, &st);
    fprintf(out,
            "%s\t%s\t%s\t%s\t%g\t%.9g\t%zu\t%zu\t%s\t%.6e\t%.6e\t%.6e\t%.6e\t%.6e\t%zu\t%zu\t%zu\t%.6f\t%.6f\t%d",
            r->estimator, r->normals, run_quantity_name(r->quantity), r->surface, r->rho, r->h, r->vertices, st.n,
            r->seed, st.rms, st.mean, st.max, st.median, st.p99, st.nonfinite, nf_b, skipped, r->seconds,
            1e6 * r->seconds / (double) r->vertices, r->threads);
    fprintf(out, "\t%s\t%s\t%g\t%g\t%.6g\t%.4f\t%.4f\t%d\t%d\n", r->sampler, r->noise, r->sigma, r->power,
            r->spacing, r->q.min_angle, r->q.max_angle, r->q.valence_min, r->q.valence_max);
    if (!scratch)
        free(e);
    return HX_OK;
}

/* Growing arrays of doubles and bytes (pooled over the seeds of a size). */
typedef struct {
    double *est, *err;
    unsigned char *vflag, *use, *umb;
    float *angle;
    size_t n, cap;
} pool;

static int pool_room(pool *p, size_t more)
{
    if (p->n + more <= p->cap)
        return HX_OK;
    size_t cap = 2 * (p->n + more);
    double *a = realloc(p->est, cap * sizeof *a);
    if (a)
        p->est = a;
    double *b = a ? realloc(p->err, cap * sizeof *b) : NULL;
    if (b)
        p->err = b;
    unsigned char *c = b ? realloc(p->vflag, cap) : NULL;
    if (c)
        p->vflag = c;
    unsigned char *d = c ? realloc(p->use, cap) : NULL;
    if (d)
        p->use = d;
    unsigned char *e = d ? realloc(p->umb, cap) : NULL;
    if (e)
        p->umb = e;
    float *f = e ? realloc(p->angle, cap * sizeof *f) : NULL;
    if (f)
        p->angle = f;
    if (!f)
        HX_ERROR(HX_ENOMEM, "out of memory pooling errors");
    p->cap = cap;
    return HX_OK;
}

static void pool_free(pool *p)
{
    free(p->est), free(p->err), free(p->vflag), free(p->use), free(p->umb), free(p->angle);
    memset(p, 0, sizeof *p);
}

/* What the table code holds for one cell while it reads it. */
typedef struct {
    const run_exp *x;
    const run_cell_src *c;
    store_head h;
    FILE *rows, *hist, *angle;
    const unsigned char *common;  /* the common mask of every mesh, concatenated */
    size_t common_at;
    pool pools[Q_COUNT];
    size_t pool_vertices;
    double pool_secs, pool_spacing;
    mesh_qual pool_q;
    double *scratch;
    size_t scratch_n;
} cell_read;

/* The mask of the study's measure on mesh sm of a cell. */
static void measure_mask(const cell_read *cr, const store_mesh *sm, unsigned char *use)
{
    for (size_t i = 0; i < sm->nv; i++) {
        int interior = (sm->flags[i] & STORE_VFLAG) == 0;
        switch (cr->x->measure) {
        case RUN_MEASURE_INTERIOR: use[i] = (unsigned char) interior; break;
        case RUN_MEASURE_COMPLETE: use[i] = (unsigned char) (interior && (sm->flags[i] & STORE_COMPLETE)); break;
        default: use[i] = cr->common[cr->common_at + i]; break;
        }
    }
}

/* Histogram of the estimates of quantity q at measured vertices; the outer bins
 * also count everything beyond them (paper, Fig. 4 bottom).                      */
static void write_hist(const cell_read *cr, const store_mesh *sm, int q, const unsigned char *use, const char *seed)
{
    const run_exp *x = cr->x;
    gsl_histogram *g = gsl_histogram_alloc((size_t) x->hist_bins);
    gsl_histogram_set_ranges_uniform(g, x->hist_lo, x->hist_hi);
    double eps = 1e-12 * (x->hist_hi - x->hist_lo);
    for (size_t i = 0; i < sm->nv; i++) {
        double v = sm->est[q][i];
        if (!use[i] || !isfinite(v))
            continue;
        v = fmin(fmax(v, x->hist_lo), x->hist_hi - eps);
        gsl_histogram_increment(g, v);
    }
    for (size_t b = 0; b < g->n; b++)
        fprintf(cr->hist, "%s\t%s\t%s\t%s\t%g\t%.9g\t%s\t%.9g\t%.9g\t%.0f\n", cr->h.name, cr->h.source,
                run_quantity_name(q), sm->surface, sm->rho, sm->h, seed, g->range[b], g->range[b + 1], g->bin[b]);
    gsl_histogram_free(g);
}

const char run_angle_header[] = "estimator\tnormals\tquantity\tsurface\tsampler\trho\tsigma\tnoise_power\th\tseed\t"
                                "angle_lo\tangle_hi\tvertices\tnonfinite\trms\tmedian\tp99\tmax";

/* The angle table of one (cell, quantity, size): measured vertices binned by the
 * smallest triangle angle at the vertex; per bin the count, the non-finite count
 * and the rms, median, p99 and max of the finite errors.                         */
static int write_angle(cell_read *cr, const store_mesh *sm, int q, const pool *p, const char *seed)
{
    const run_exp *x = cr->x;
    double w = (x->angle_hi - x->angle_lo) / x->angle_bins;
    for (int b = 0; b < x->angle_bins; b++) {
        double lo = x->angle_lo + b * w, hi = b + 1 == x->angle_bins ? x->angle_hi : lo + w;
        size_t ne = 0;
        for (size_t i = 0; i < p->n; i++) {
            double a = p->angle[i];
            int in = a >= lo && (a < hi || (b + 1 == x->angle_bins && a <= hi));
            if (in && p->use[i] && !(q == Q_THETA && p->umb[i]))
                cr->scratch[ne++] = p->err[i];
        }
        met_stats st;
        met_compute(cr->scratch, ne, &st);
        fprintf(cr->angle, "%s\t%s\t%s\t%s\t%s\t%g\t%g\t%g\t%.9g\t%s\t%g\t%g\t%zu\t%zu\t%.6e\t%.6e\t%.6e\t%.6e\n",
                cr->h.name, cr->h.source, run_quantity_name(q), sm->surface, sm->sampler, sm->rho, sm->sigma,
                sm->power, sm->h, seed, lo, hi, st.n, st.nonfinite, st.rms, st.median, st.p99, st.max);
    }
    return HX_OK;
}

static int scratch_room(cell_read *cr, size_t n)
{
    if (n <= cr->scratch_n)
        return HX_OK;
    free(cr->scratch);
    cr->scratch_n = 0;
    cr->scratch = hx_alloc(n, sizeof *cr->scratch, "errors");
    if (!cr->scratch)
        return HX_ENOMEM;
    cr->scratch_n = n;
    return HX_OK;
}

/* The rows of one mesh of a cell (and its pooled rows after the last seed). */
static int cell_mesh_rows(cell_read *cr, const store_mesh *sm, unsigned char *use, unsigned char *umb)
{
    const run_exp *x = cr->x;
    char seed[32];
    snprintf(seed, sizeof seed, "%lu", sm->seed);
    measure_mask(cr, sm, use);
    unsigned char *vflag = umb + sm->nv;
    for (size_t i = 0; i < sm->nv; i++) {
        umb[i] = (sm->flags[i] & STORE_UMBILIC) != 0;
        vflag[i] = sm->flags[i] & STORE_VFLAG;
    }
    double secs = cr->c->secs[sm->index];
    if (sm->seed_index == 0) {
        cr->pool_vertices = 0;
        cr->pool_secs = cr->pool_spacing = 0.0;
        cr->pool_q = sm->q;
        for (int q = 0; q < Q_COUNT; q++)
            cr->pools[q].n = 0;
    } else {
        cr->pool_q.min_angle = fmin(cr->pool_q.min_angle, sm->q.min_angle);
        cr->pool_q.max_angle = fmax(cr->pool_q.max_angle, sm->q.max_angle);
        if (sm->q.valence_min < cr->pool_q.valence_min)
            cr->pool_q.valence_min = sm->q.valence_min;
        if (sm->q.valence_max > cr->pool_q.valence_max)
            cr->pool_q.valence_max = sm->q.valence_max;
    }
    cr->pool_vertices += sm->nv;
    cr->pool_secs += secs;
    cr->pool_spacing += sm->spacing / sm->nseed;
    int last = sm->seed_index + 1 == sm->nseed, rc = HX_OK, first_q = 1;
    if (scratch_room(cr, sm->nv))
        return HX_ENOMEM;
    run_row_meta meta = {cr->h.name, cr->h.source, sm->surface, sm->sampler, sm->noise, seed,
                         run_measure_name(x->measure), 0, sm->rho, sm->h, sm->sigma, sm->power, sm->spacing, secs,
                         cr->c->threads, sm->nv, sm->q};
    for (int q = 0; q < Q_COUNT && !rc; q++) {
        if (!(cr->h.quantities & (1u << q)))
            continue;
        meta.quantity = q;
        if (cr->hist && first_q)
            write_hist(cr, sm, q, use, seed);
        first_q = 0;
        rc = run_row_from_errors(cr->rows, &meta, sm->nv, sm->est[q], sm->err[q], vflag, use, umb, cr->scratch);
        pool *p = &cr->pools[q];
        if (rc || (sm->nseed == 1 && !cr->angle))
            continue;
        if ((rc = pool_room(p, sm->nv)) != HX_OK)
            break;
        memcpy(p->est + p->n, sm->est[q], sm->nv * sizeof(double));
        memcpy(p->err + p->n, sm->err[q], sm->nv * sizeof(double));
        memcpy(p->vflag + p->n, vflag, sm->nv);
        memcpy(p->use + p->n, use, sm->nv);
        memcpy(p->umb + p->n, umb, sm->nv);
        memcpy(p->angle + p->n, sm->min_angle, sm->nv * sizeof(float));
        p->n += sm->nv;
    }
    if (rc || !last)
        return rc;
    /* Seed "all": every seed of this size pooled. */
    run_row_meta pm = {cr->h.name, cr->h.source, sm->surface, sm->sampler, sm->noise, "all",
                       run_measure_name(x->measure), 0, sm->rho, sm->h, sm->sigma, sm->power, cr->pool_spacing,
                       cr->pool_secs / sm->nseed, cr->c->threads, cr->pool_vertices / sm->nseed, cr->pool_q};
    for (int q = 0; q < Q_COUNT && !rc; q++) {
        if (!(cr->h.quantities & (1u << q)))
            continue;
        pool *p = &cr->pools[q];
        if ((rc = scratch_room(cr, p->n)) != HX_OK)
            break;
        pm.quantity = q;
        if (sm->nseed > 1)
            rc = run_row_from_errors(cr->rows, &pm, p->n, p->est, p->err, p->vflag, p->use, p->umb, cr->scratch);
        if (!rc && cr->angle)
            rc = write_angle(cr, sm, q, p, sm->nseed > 1 ? "all" : seed);
    }
    return rc;
}

/* Check a cell's header against the study. */
static int cell_check(const run_exp *x, const store_reader *r, uint32_t nmesh)
{
    int found = 0;
    for (int i = 0; i < x->nspec && !found; i++)
        found = strcmp(x->spec_text[i], r->h.spec) == 0 || strcmp(x->spec[i].label, r->h.label) == 0;
    if (strcmp(r->h.study, x->name) != 0 || !found)
        HX_ERROR(HX_EINVAL, "%s: a cell of study %s, spec %s: not a cell of %s; rebuild it: rm %s, then make reproduce",
                 r->name, r->h.study, r->h.spec, x->path, r->name);
    if (r->h.nmesh != nmesh)
        HX_ERROR(HX_EINVAL, "%s: %u meshes, study %s has %u; rebuild it: rm %s, then make reproduce", r->name,
                 r->h.nmesh, x->path, nmesh, r->name);
    return HX_OK;
}

/* The common mask of every mesh of the study: complete support for every cell and
 * every stored estimate finite, concatenated over the meshes in order.  The cells'
 * streams are read once, side by side, and rewound.                             */
static int common_masks(const run_exp *x, int ncell, const run_cell_src *c, uint32_t nmesh, unsigned char **out)
{
    store_reader *r = calloc((size_t) ncell, sizeof *r);
    store_mesh *sm = calloc((size_t) ncell, sizeof *sm);
    unsigned char *all = NULL;
    size_t total = 0, cap = 0;
    int rc = r && sm ? HX_OK : HX_ENOMEM;
    if (rc)
        HX_REPORT(rc, "out of memory reading cells");
    for (int k = 0; k < ncell && !rc; k++)
        if (!(rc = store_open_fp(&r[k], c[k].fp, c[k].name)))
            rc = cell_check(x, &r[k], nmesh);
    for (uint32_t mi = 0; mi < nmesh && !rc; mi++) {
        for (int k = 0; k < ncell && !rc; k++)
            rc = store_next_mesh(&r[k], &sm[k]);
        if (rc)
            break;
        size_t nv = sm[0].nv;
        for (int k = 1; k < ncell && !rc; k++)
            if (sm[k].nv != nv)
                HX_REPORT(rc = HX_EINVAL, "%s and %s: mesh %u has %zu and %zu vertices (cells of different runs; "
                          "rebuild them: make reproduce)", c[0].name, c[k].name, mi + 1, nv, sm[k].nv);
        if (rc)
            break;
        if (total + nv > cap) {
            cap = 2 * (total + nv);
            unsigned char *na = realloc(all, cap);
            if (!na) {
                HX_REPORT(rc = HX_ENOMEM, "out of memory for the common mask");
                break;
            }
            all = na;
        }
        unsigned char *m = all + total;
        for (size_t i = 0; i < nv; i++)
            m[i] = (sm[0].flags[i] & STORE_VFLAG) == 0;
        for (int k = 0; k < ncell; k++)
            for (size_t i = 0; i < nv; i++) {
                int ok = (sm[k].flags[i] & STORE_COMPLETE) != 0;
                for (int q = 0; q < Q_COUNT && ok; q++)
                    if (r[k].h.quantities & (1u << q))
                        ok = isfinite(sm[k].est[q][i]) && isfinite(sm[k].err[q][i]);
                m[i] &= (unsigned char) ok;
            }
        total += nv;
    }
    for (int k = 0; k < ncell; k++) {
        if (sm)
            store_mesh_free(&sm[k]);
        rewind(c[k].fp);
    }
    free(r);
    free(sm);
    if (rc)
        free(all);
    else
        *out = all;
    return rc;
}

int run_rows_from_stores(const run_exp *x, int ncell, const run_cell_src *c, FILE *rows, FILE *hist, FILE *angle)
{
    uint32_t nmesh = (uint32_t) (x->nsurf * x->nsamp * x->nrho * x->nsigma * x->npower * x->nsize * x->nseed);
    unsigned char *common = NULL;
    if (x->measure == RUN_MEASURE_COMMON && common_masks(x, ncell, c, nmesh, &common))
        return HX_EINVAL;
    fprintf(rows, "%s\n", run_header);
    if (hist)
        fprintf(hist, "%s\n", run_hist_header);
    if (angle)
        fprintf(angle, "%s\n", run_angle_header);
    int rc = HX_OK;
    unsigned char *use = NULL, *umb = NULL;
    size_t cap = 0;
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    for (int k = 0; k < ncell && !rc; k++) {
        cell_read cr;
        memset(&cr, 0, sizeof cr);
        cr.x = x;
        cr.c = &c[k];
        cr.rows = rows;
        cr.hist = hist;
        cr.angle = angle;
        cr.common = common;
        store_reader r;
        if ((rc = store_open_fp(&r, c[k].fp, c[k].name)) || (rc = cell_check(x, &r, nmesh)))
            break;
        cr.h = r.h;
        for (uint32_t mi = 0; mi < nmesh && !rc; mi++) {
            if ((rc = store_next_mesh(&r, &sm)))
                break;
            if (sm.nv > cap) {
                free(use);
                free(umb);
                cap = sm.nv;
                use = hx_alloc(cap, 1, "masks");
                umb = hx_alloc(2 * cap, 1, "masks");
                if (!use || !umb) {
                    rc = HX_ENOMEM;
                    break;
                }
            }
            rc = cell_mesh_rows(&cr, &sm, use, umb);
            cr.common_at += sm.nv;
        }
        for (int q = 0; q < Q_COUNT; q++)
            pool_free(&cr.pools[q]);
        free(cr.scratch);
    }
    store_mesh_free(&sm);
    free(use);
    free(umb);
    free(common);
    if (!rc && (ferror(rows) || (hist && ferror(hist)) || (angle && ferror(angle))))
        HX_REPORT(rc = HX_EIO, "write error on a table");
    return rc;
}

int run_table(const run_exp *x, int ncell, char **cells, FILE *out, FILE *side, FILE *angle)
{
    FILE *rows = x->layout == RUN_LAYOUT_LONG ? out : side;
    FILE *tmp = NULL, *hist = x->layout == RUN_LAYOUT_HISTOGRAM && x->hist_bins > 0 ? out : NULL;
    if (x->layout == RUN_LAYOUT_HISTOGRAM && x->hist_bins == 0)
        HX_ERROR(HX_EINVAL, "%s: layout histogram needs the key histogram", x->path);
    if (x->layout == RUN_LAYOUT_SUMMARY || !rows) {
        tmp = tmpfile();
        if (!tmp)
            HX_ERROR(HX_EIO, "cannot create a temporary file: %s", strerror(errno));
    }
    run_cell_src *src = calloc((size_t) (ncell ? ncell : 1), sizeof *src);
    double **secs = calloc((size_t) (ncell ? ncell : 1), sizeof *secs);
    uint32_t nmesh = (uint32_t) (x->nsurf * x->nsamp * x->nrho * x->nsigma * x->npower * x->nsize * x->nseed);
    int rc = src && secs ? HX_OK : HX_ENOMEM;
    if (rc)
        HX_REPORT(rc, "out of memory");
    for (int k = 0; k < ncell && !rc; k++) {
        char tp[1100];
        snprintf(tp, sizeof tp, "%s.time", cells[k]);
        src[k].name = cells[k];
        src[k].fp = fopen(cells[k], "rb");
        if (!src[k].fp)
            HX_REPORT(rc = HX_EIO, "cannot read the cell %s: %s", cells[k], strerror(errno));
        else
            rc = store_read_time(tp, nmesh, &src[k].threads, &secs[k]);
        src[k].secs = secs[k];
    }
    /* Every published table starts with its provenance (commit, compiler and flags,
     * GSL, date; provenance.h), a '#' line that every reader skips.             */
    FILE *pub[4] = {out, side, angle, hist};
    for (int k = 0; k < 4 && !rc; k++)
        if (pub[k] && pub[k] != tmp && (k == 0 || pub[k] != out))
            prov_fprint(pub[k], "# provenance: ");
    if (!rc)
        rc = run_rows_from_stores(x, ncell, src, tmp ? tmp : rows, hist, angle);
    if (!rc && x->layout == RUN_LAYOUT_SUMMARY) {
        if (side) {
            rewind(tmp);
            char buf[1 << 15];
            size_t n;
            while ((n = fread(buf, 1, sizeof buf, tmp)) > 0)
                fwrite(buf, 1, n, side);
        }
        rc = write_summary(tmp, out);
    }
    for (int k = 0; k < ncell; k++) {
        if (src && src[k].fp)
            fclose(src[k].fp);
        if (secs)
            free(secs[k]);
    }
    free(src);
    free(secs);
    if (tmp)
        fclose(tmp);
    return rc;
}
