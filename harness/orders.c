/* orders.c: fitted convergence orders of result tables, with their uncertainty:
 * the `orders` command, the orders printed after `study`, and the report's order
 * columns (definitions and the coarse-size rule: orders.h and docs/metrics.md).
 *
 * For the points (x_i, e_i) kept, gsl_fit_linear fits log e = c0 + c1 log x by least
 * squares; the order is c1 and its standard error sqrt(cov11), where GSL estimates
 * the residual variance as sum of squared residuals / (n - 2).  Columns are looked
 * up by name; rows are held in one growing array.                                */
#include "orders.h"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { NCOL = 64 };

static int read_header(FILE *fp, char *line, size_t cap)
{
    while (fgets(line, (int) cap, fp))
        if (line[0] != '#')
            return 1;
    return 0;
}

/* The key columns of a curve, in the order of ord_fit's fields. */
enum { K_EST, K_SRC, K_Q, K_SURF, K_RHO, K_SAMP, K_NOISE, K_SIGMA, K_PW, K_N };
static const char *const key_names[K_N] = {"estimator", "normals", "quantity", "surface", "rho",
                                           "sampler", "noise", "sigma", "noise_power"};
enum { K_REQUIRED = K_RHO + 1 };   /* estimator .. rho must exist */

typedef struct {
    size_t curve;             /* index into the fits */
    char seed[32];
    double x, rms, med;
} ord_row;

static char *key_field(ord_fit *f, int k)
{
    switch (k) {
    case K_EST: return f->est;
    case K_SRC: return f->src;
    case K_Q: return f->q;
    case K_SURF: return f->surf;
    case K_RHO: return f->rho;
    case K_SAMP: return f->samp;
    case K_NOISE: return f->noise;
    case K_SIGMA: return f->sigma;
    default: return f->pw;
    }
}

static size_t key_cap(int k)
{
    ord_fit f;
    switch (k) {
    case K_EST: return sizeof f.est;
    case K_SRC: return sizeof f.src;
    case K_Q: return sizeof f.q;
    case K_SURF: return sizeof f.surf;
    case K_RHO: return sizeof f.rho;
    case K_SAMP: return sizeof f.samp;
    case K_NOISE: return sizeof f.noise;
    case K_SIGMA: return sizeof f.sigma;
    default: return sizeof f.pw;
    }
}

/* The printed label: as before, sampler and noise only when not the defaults. */
static void make_label(ord_fit *f)
{
    size_t cap = sizeof f->label;
    int k = strcmp(f->src, "-") == 0 || !f->src[0]
                ? snprintf(f->label, cap, "%s %s %s rho=%s", f->est, f->q, f->surf, f->rho)
                : snprintf(f->label, cap, "%s@%s %s %s rho=%s", f->est, f->src, f->q, f->surf, f->rho);
    size_t len = k > 0 ? (size_t) k : 0;
    if (f->samp[0] && strcmp(f->samp, "grid") != 0 && len < cap)
        len += (size_t) snprintf(f->label + len, cap - len, " %s", f->samp);
    if (f->noise[0] && strcmp(f->noise, "none") != 0 && len < cap)
        snprintf(f->label + len, cap - len, " %s sigma=%s p=%s", f->noise, f->sigma[0] ? f->sigma : "-",
                 f->pw[0] ? f->pw : "-");
}

static void fit_init(ord_fit *f)
{
    memset(f, 0, sizeof *f);
    f->x_hi = f->x_lo = (double) NAN;
    f->rms = f->rms_se = f->med = f->med_se = (double) NAN;
    f->med_seed_lo = f->med_seed_hi = f->med_seed_sd = (double) NAN;
    f->rms_seed_lo = f->rms_seed_hi = f->rms_seed_sd = (double) NAN;
}

/* Read the rows; each gets its curve, found by its key fields. */
static int read_rows(FILE *fp, const char *name, const char *xcol, ord_fit **fits, size_t *nfit,
                     ord_row **rows, size_t *nrow)
{
    char line[8192], *f[NCOL];
    if (!read_header(fp, line, sizeof line))
        HX_ERROR(HX_EINVAL, "%s: empty table", name);
    int nh = run_split_tabs(line, f, NCOL);
    int kc[K_N], cx = run_col(f, nh, xcol), cs = run_col(f, nh, "seed"), cr = run_col(f, nh, "rms"),
        cm = run_col(f, nh, "median");
    for (int k = 0; k < K_N; k++) {
        kc[k] = strcmp(key_names[k], xcol) == 0 ? -1 : run_col(f, nh, key_names[k]);
        if (k < K_REQUIRED && kc[k] < 0 && strcmp(key_names[k], xcol) != 0)
            HX_ERROR(HX_EINVAL, "%s: no column '%s' in the header", name, key_names[k]);
    }
    const char *miss = cx < 0 ? xcol : cs < 0 ? "seed" : cr < 0 ? "rms" : cm < 0 ? "median" : NULL;
    if (miss)
        HX_ERROR(HX_EINVAL, "%s: no column '%s' in the header", name, miss);
    size_t rcap = 0, fcap = 0;
    for (int lineno = 2; fgets(line, sizeof line, fp); lineno++) {
        if (line[0] == '#')
            continue;
        if (run_split_tabs(line, f, NCOL) != nh)
            HX_ERROR(HX_EINVAL, "%s:%d: row does not have the header's %d fields", name, lineno, nh);
        ord_fit key;
        fit_init(&key);
        for (int k = 0; k < K_N; k++)
            if (kc[k] >= 0)
                snprintf(key_field(&key, k), key_cap(k), "%s", f[kc[k]]);
        size_t c = 0;
        for (; c < *nfit; c++) {
            int same = 1;
            for (int k = 0; k < K_N && same; k++)
                same = strcmp(key_field(&(*fits)[c], k), key_field(&key, k)) == 0;
            if (same)
                break;
        }
        if (c == *nfit) {
            if (*nfit == fcap) {
                fcap = fcap ? 2 * fcap : 64;
                ord_fit *nf = realloc(*fits, fcap * sizeof *nf);
                if (!nf)
                    HX_ERROR(HX_ENOMEM, "out of memory reading %s", name);
                *fits = nf;
            }
            make_label(&key);
            snprintf(key.seed, sizeof key.seed, "%s", f[cs]);
            (*fits)[(*nfit)++] = key;
        }
        if (*nrow == rcap) {
            rcap = rcap ? 2 * rcap : 1024;
            ord_row *nr = realloc(*rows, rcap * sizeof *nr);
            if (!nr)
                HX_ERROR(HX_ENOMEM, "out of memory reading %s", name);
            *rows = nr;
        }
        ord_row *r = &(*rows)[(*nrow)++];
        r->curve = c;
        snprintf(r->seed, sizeof r->seed, "%s", f[cs]);
        r->x = strtod(f[cx], NULL);
        r->rms = strtod(f[cr], NULL);
        r->med = strtod(f[cm], NULL);
        if (strcmp(r->seed, "all") == 0)
            snprintf((*fits)[c].seed, sizeof (*fits)[c].seed, "all");
    }
    return HX_OK;
}

static int usable(double x, double e)
{
    return isfinite(x) && x > 0.0 && isfinite(e) && e > 0.0;
}

/* Slope of log e against log x over the points i with keep[i] and usable values;
 * *se its standard error (NaN below three points), *k the points used.            */
static double slope(const double *x, const double *e, const char *keep, size_t n, double *lx, double *ly,
                    double *se, size_t *k)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (keep[i] && usable(x[i], e[i])) {
            lx[m] = log(x[i]);
            ly[m] = log(e[i]);
            m++;
        }
    *k = m;
    *se = (double) NAN;
    double c0, c1, cov00, cov01, cov11, sumsq;
    if (m < 2 || gsl_fit_linear(lx, 1, ly, 1, m, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) != 0 || !isfinite(c1))
        return (double) NAN;
    if (m > 2 && isfinite(cov11) && cov11 >= 0.0)
        *se = sqrt(cov11);
    return c1;
}

typedef struct {
    double x, rms, med;
} pt;

static int by_x_desc(const void *a, const void *b)
{
    double u = ((const pt *) a)->x, v = ((const pt *) b)->x;
    return (u < v) - (u > v);
}

typedef struct {          /* workspace of nrow + 1 entries each */
    pt *p;
    char *keep, *sdone, *skeep;
    double *xs, *es, *rs, *lx, *ly, *vm, *vr;
    size_t *idx;
} ord_ws;

/* The coarse rule on points sorted coarse to fine: keep[i] = 0 for the dropped
 * coarse sizes; returns their count.  Decided on the median error.               */
static size_t coarse_rule(const pt *p, size_t n, ord_ws *ws)
{
    size_t *idx = ws->idx, m = 0;   /* the usable sizes, coarse to fine */
    double *ls = ws->lx, *tmp = ws->ly;
    for (size_t i = 0; i < n; i++) {
        ws->keep[i] = 1;
        if (usable(p[i].x, p[i].med))
            idx[m++] = i;
    }
    size_t minkeep = m / 2 + m % 2;
    if (minkeep < 3)
        minkeep = 3;
    if (m <= minkeep)
        return 0;
    for (size_t j = 0; j + 1 < m; j++) {
        const pt *a = &p[idx[j]], *b = &p[idx[j + 1]];
        ls[j] = (log(b->med) - log(a->med)) / (log(b->x) - log(a->x));
    }
    size_t first = 0;
    while (m - first > minkeep) {
        size_t nrest = m - 2 - first;   /* local slopes after the first one */
        memcpy(tmp, ls + first + 1, nrest * sizeof *tmp);
        gsl_sort(tmp, 1, nrest);
        double med = gsl_stats_median_from_sorted_data(tmp, 1, nrest);
        if (!(fabs(ls[first] - med) > ORD_COARSE_TOL))
            break;
        first++;
    }
    /* the dropped sizes: everything coarser than the first kept usable one */
    for (size_t i = 0; first > 0 && i < idx[first]; i++)
        ws->keep[i] = 0;
    return first;
}

static void seed_spread(const double *v, size_t n, double *lo, double *hi, double *sd)
{
    *lo = *hi = *sd = (double) NAN;
    if (n < 2)
        return;
    *lo = *hi = v[0];
    for (size_t i = 1; i < n; i++) {
        if (v[i] < *lo)
            *lo = v[i];
        if (v[i] > *hi)
            *hi = v[i];
    }
    *sd = gsl_stats_sd(v, 1, n);
}

static int same_x(double a, double b)
{
    return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b));
}

/* Fit curve c from its rows. */
static void fit_curve(ord_fit *f, size_t c, const ord_row *rows, size_t nrow, ord_ws *ws)
{
    pt *p = ws->p;
    size_t n = 0;
    for (size_t r = 0; r < nrow; r++)
        if (rows[r].curve == c && strcmp(rows[r].seed, f->seed) == 0)
            p[n++] = (pt){rows[r].x, rows[r].rms, rows[r].med};
    qsort(p, n, sizeof *p, by_x_desc);
    f->sizes = n;
    f->dropped = coarse_rule(p, n, ws);
    for (size_t i = 0; i < n; i++) {
        ws->xs[i] = p[i].x;
        ws->es[i] = p[i].med;
        ws->rs[i] = p[i].rms;
    }
    f->rms = slope(ws->xs, ws->rs, ws->keep, n, ws->lx, ws->ly, &f->rms_se, &f->fitted_rms);
    f->med = slope(ws->xs, ws->es, ws->keep, n, ws->lx, ws->ly, &f->med_se, &f->fitted_med);
    for (size_t i = 0; i < n; i++)
        if (ws->keep[i] && (usable(p[i].x, p[i].med) || usable(p[i].x, p[i].rms))) {
            if (!(p[i].x <= f->x_hi))
                f->x_hi = p[i].x;
            if (!(p[i].x >= f->x_lo))
                f->x_lo = p[i].x;
        }
    /* each single seed, on the sizes the pooled fit kept */
    size_t nm = 0, nr = 0;
    memset(ws->sdone, 0, nrow);
    for (size_t r = 0; r < nrow; r++) {
        if (rows[r].curve != c || ws->sdone[r] || strcmp(rows[r].seed, "all") == 0)
            continue;
        size_t m = 0;
        for (size_t s = r; s < nrow; s++) {
            if (rows[s].curve != c || strcmp(rows[s].seed, rows[r].seed) != 0)
                continue;
            ws->sdone[s] = 1;
            int kept = 0;
            for (size_t i = 0; i < n && !kept; i++)
                kept = ws->keep[i] && same_x(p[i].x, rows[s].x);
            ws->xs[m] = rows[s].x;
            ws->es[m] = rows[s].med;
            ws->rs[m] = rows[s].rms;
            ws->skeep[m] = (char) kept;
            m++;
        }
        double se;
        size_t k;
        double o = slope(ws->xs, ws->es, ws->skeep, m, ws->lx, ws->ly, &se, &k);
        if (isfinite(o))
            ws->vm[nm++] = o;
        o = slope(ws->xs, ws->rs, ws->skeep, m, ws->lx, ws->ly, &se, &k);
        if (isfinite(o))
            ws->vr[nr++] = o;
    }
    f->nseed = nm;
    seed_spread(ws->vm, nm, &f->med_seed_lo, &f->med_seed_hi, &f->med_seed_sd);
    seed_spread(ws->vr, nr, &f->rms_seed_lo, &f->rms_seed_hi, &f->rms_seed_sd);
}

int ord_fit_fp(FILE *fp, const char *name, const char *xcol, ord_fit **fits, size_t *n)
{
    ord_row *rows = NULL;
    size_t nrow = 0;
    *fits = NULL;
    *n = 0;
    int rc = read_rows(fp, name, xcol, fits, n, &rows, &nrow);
    size_t m = nrow + 1;
    ord_ws ws = {0};
    double *w = NULL;
    if (!rc) {
        ws.p = malloc(m * sizeof *ws.p);
        ws.keep = malloc(3 * m);
        ws.idx = malloc(m * sizeof *ws.idx);
        w = malloc(7 * m * sizeof *w);
        if (!ws.p || !ws.keep || !ws.idx || !w) {
            HX_REPORT(HX_ENOMEM, "out of memory fitting orders of %s", name);
            rc = HX_ENOMEM;
        } else {
            ws.sdone = ws.keep + m;
            ws.skeep = ws.keep + 2 * m;
            double **d[7] = {&ws.xs, &ws.es, &ws.rs, &ws.lx, &ws.ly, &ws.vm, &ws.vr};
            for (int i = 0; i < 7; i++)
                *d[i] = w + (size_t) i * m;
        }
    }
    for (size_t c = 0; c < *n && !rc; c++)
        fit_curve(&(*fits)[c], c, rows, nrow, &ws);
    free(ws.p);
    free(ws.keep);
    free(ws.idx);
    free(w);
    free(rows);
    if (rc) {
        free(*fits);
        *fits = NULL;
        *n = 0;
    }
    return rc;
}

int ord_fit_file(const char *path, const char *xcol, ord_fit **fits, size_t *n)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "cannot read table %s: %s", path, strerror(errno));
    int rc = ord_fit_fp(fp, path, xcol, fits, n);
    fclose(fp);
    return rc;
}

static int fmt_num(char *buf, size_t cap, const char *fmt, double v)
{
    return isfinite(v) ? snprintf(buf, cap, fmt, v) : snprintf(buf, cap, "-");
}

void ord_format(const ord_fit *f, const char *xcol, char *buf, size_t cap)
{
    char r[16], rs[16], m[16], ms[16], lo[16], hi[16], xh[16], xl[16];
    fmt_num(r, sizeof r, "%.2f", f->rms);
    fmt_num(rs, sizeof rs, "%.2f", f->rms_se);
    fmt_num(m, sizeof m, "%.2f", f->med);
    fmt_num(ms, sizeof ms, "%.2f", f->med_se);
    fmt_num(lo, sizeof lo, "%.2f", f->med_seed_lo);
    fmt_num(hi, sizeof hi, "%.2f", f->med_seed_hi);
    fmt_num(xh, sizeof xh, "%.3g", f->x_hi);
    fmt_num(xl, sizeof xl, "%.3g", f->x_lo);
    size_t fitted = f->fitted_med > f->fitted_rms ? f->fitted_med : f->fitted_rms;
    char sd[40];
    if (isfinite(f->med_seed_lo))
        snprintf(sd, sizeof sd, "%s..%s", lo, hi);
    else
        snprintf(sd, sizeof sd, "-");
    snprintf(buf, cap, "%-46s rms %6s +- %-5s median %6s +- %-5s seeds %-11s %s %s..%s  %zu of %zu sizes",
             f->label, r, rs, m, ms, sd, xcol, xh, xl, fitted, f->sizes);
}

int run_orders(const char *table, FILE *out)
{
    FILE *fp = fopen(table, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "cannot read table %s: %s", table, strerror(errno));
    int rc = run_orders_fp(fp, table, out);
    fclose(fp);
    return rc;
}

int run_orders_fp(FILE *fp, const char *table, FILE *out)
{
    ord_fit *fits;
    size_t n;
    int rc = ord_fit_fp(fp, table, "h", &fits, &n);
    if (rc)
        return rc;
    const char *base = strrchr(table, '/');
    base = base ? base + 1 : table;
    int printed = 0;
    char line[1024];
    for (size_t c = 0; c < n; c++) {
        if (fits[c].sizes < 2)
            continue;
        if (!printed++)
            fprintf(out, "%s: convergence orders (slope of log error against log h +- its standard error;\n"
                         "  seeds: range of the single seeds' median orders; the h range and sizes fitted,\n"
                         "  coarse sizes left out by the rule of docs/metrics.md)\n", base);
        ord_format(&fits[c], "h", line, sizeof line);
        fprintf(out, "  %s\n", line);
    }
    free(fits);
    return HX_OK;
}
