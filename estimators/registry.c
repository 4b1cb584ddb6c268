/* registry.c: the table of estimators, generated from list.h, and look-ups. */
#include "estimator.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define EST(id, kind) extern const estimator est_##id;
#include "list.h"
#undef EST

const estimator *const est_registry[] = {
#define EST(id, kind) &est_##id,
#include "list.h"
#undef EST
    NULL};

const est_kind est_registry_listed_kind[] = {
#define EST(id, kind) kind,
#include "list.h"
#undef EST
};

static const char *const kind_names[] = {"normal", "mean", "gauss", "tensor"};

void est_out_free(est_out *o)
{
    free(o->n);
    free(o->H);
    free(o->K);
    free(o->k1);
    free(o->k2);
    free(o->d1);
    memset(o, 0, sizeof *o);
}

void est_defaults(const estimator *e, double *par)
{
    for (int k = 0; k < EST_MAXPAR; k++)
        par[k] = 0.0;
    hx_param_defaults(e->params, e->nparam, par);
}

int est_yields_normal(const estimator *e) { return e->kind == EST_NORMAL || e->gives_normal; }

void est_support_of(const estimator *e, const double *par, est_support *s)
{
    s->kind = EST_SUPPORT_RINGS;
    s->size = e->rings > 0 ? e->rings : 1;
    if (e->support) {
        double def[EST_MAXPAR];
        if (!par) {
            est_defaults(e, def);
            par = def;
        }
        e->support(par, s);
    }
}

int est_run(const estimator *e, const double *par, const mesh *m, const double *n, int want_normal,
            est_out *o, double *secs)
{
    double def[EST_MAXPAR];
    if (!par) {
        est_defaults(e, def);
        par = def;
    }
    if (want_normal && !est_yields_normal(e))
        HX_ERROR(HX_EINVAL, "%s yields no normal, so it cannot be a normal source", e->name);
    if (est_out_alloc_n(e->kind, want_normal, m->nv, o))
        return HX_ENOMEM;
    est_timing t;
    int rc = est_run_into(e, par, m, n, o, &t);
    *secs = t.wall;
    if (rc)
        est_out_free(o);
    return rc;
}

/* CPU seconds of the process (all its threads). */
static double cpu_now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) != 0)
        return (double) clock() / CLOCKS_PER_SEC;
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

/* CPU seconds of the calling thread (the process's where that clock is missing). */
static double self_now(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0)
        return cpu_now();
    return (double) ts.tv_sec + 1e-9 * (double) ts.tv_nsec;
}

int est_run_into(const estimator *e, const double *par, const mesh *m, const double *n, est_out *o,
                 est_timing *t)
{
    double def[EST_MAXPAR];
    if (!par) {
        est_defaults(e, def);
        par = def;
    }
    long g0 = hx_gsl_errors();
    double w0 = hx_now(), c0 = t ? cpu_now() : 0.0, s0 = t ? self_now() : 0.0;
    int rc = e->compute(m, e->needs_normal ? n : NULL, par, o);
    if (t) {
        t->self = self_now() - s0;
        t->cpu = cpu_now() - c0;
        t->wall = hx_now() - w0;
    }
    if (hx_gsl_errors() > g0)
        fprintf(stderr, "harness: %s: %ld GSL errors, first: %s\n", e->name, hx_gsl_errors() - g0,
                hx_gsl_first());
    return rc;
}

int est_compute_default(const estimator *e, const mesh *m, const double *n, est_out *o)
{
    return est_run_into(e, NULL, m, n, o, NULL);
}

int est_out_alloc(est_kind k, size_t nv, est_out *o) { return est_out_alloc_n(k, 0, nv, o); }

int est_out_alloc_n(est_kind k, int with_normal, size_t nv, est_out *o)
{
    memset(o, 0, sizeof *o);
    double **f[6] = {&o->n, &o->H, &o->K, &o->k1, &o->k2, &o->d1};
    int want[6] = {k == EST_NORMAL || with_normal, k == EST_MEAN || k == EST_TENSOR, k == EST_GAUSS || k == EST_TENSOR,
                   k == EST_TENSOR, k == EST_TENSOR, k == EST_TENSOR};
    size_t width[6] = {3, 1, 1, 1, 1, 3};
    for (int q = 0; q < 6; q++) {
        if (!want[q])
            continue;
        *f[q] = hx_alloc(width[q] * nv, sizeof(double), "estimator output");
        if (!*f[q]) {
            est_out_free(o);
            return HX_ENOMEM;
        }
        /* Filled by the worker threads, so that each first touches (and so places)
         * the pages that its static share of a vertex loop writes.                 */
        double *p = *f[q];
        long len = (long) (width[q] * nv);
#pragma omp parallel for schedule(static)
        for (long i = 0; i < len; i++)
            p[i] = (double) NAN;
    }
    return HX_OK;
}

const char *est_kind_name(est_kind k) { return kind_names[k]; }

const estimator *est_find(const char *name)
{
    for (const estimator *const *e = est_registry; *e; e++)
        if (strcmp((*e)->name, name) == 0)
            return *e;
    return NULL;
}

/* Edit distance (Levenshtein: insertions, deletions, substitutions, each 1) of a
 * and b, for the "did you mean" hint; names longer than 63 characters get a
 * large distance.                                                               */
static int edit_distance(const char *a, const char *b)
{
    enum { L = 64 };
    size_t na = strlen(a), nb = strlen(b);
    if (na >= L || nb >= L)
        return 1 << 20;
    int row[L], prev[L];
    for (size_t j = 0; j <= nb; j++)
        prev[j] = (int) j;
    for (size_t i = 1; i <= na; i++) {
        row[0] = (int) i;
        for (size_t j = 1; j <= nb; j++) {
            int sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
            int del = prev[j] + 1, ins = row[j - 1] + 1;
            row[j] = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
        }
        memcpy(prev, row, (nb + 1) * sizeof *row);
    }
    return prev[nb];
}

int est_lookup(const char *name, int kind, const estimator **out)
{
    const estimator *e = est_find(name);
    if (e && (kind < 0 || (int) e->kind == kind)) {
        *out = e;
        return HX_OK;
    }
    char list[2048] = "";
    for (const estimator *const *p = est_registry; *p; p++) {
        if (kind >= 0 && (int) (*p)->kind != kind)
            continue;
        strncat(list, *list ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, (*p)->name, sizeof list - strlen(list) - 1);
    }
    if (e)
        HX_ERROR(HX_EINVAL, "estimator '%s' is a %s estimator, not a %s one; valid: %s", name,
                 kind_names[e->kind], kind_names[kind], list);
    /* The closest valid name, when it is close: at most 2 edits, or a third of the
     * name's length for long names (so "tangnet" -> tangent, "xyz" -> nothing).    */
    const char *best = NULL;
    int bd = 1 << 20, len = (int) strlen(name);
    for (const estimator *const *p = est_registry; *p; p++) {
        if (kind >= 0 && (int) (*p)->kind != kind)
            continue;
        int d = edit_distance(name, (*p)->name);
        if (d < bd) {
            bd = d;
            best = (*p)->name;
        }
    }
    if (best && bd <= (len / 3 > 2 ? len / 3 : 2) && bd < len)
        HX_ERROR(HX_EINVAL, "unknown %sestimator '%s' (did you mean %s?); valid: %s", kind >= 0 ? "normal " : "",
                 name, best, list);
    HX_ERROR(HX_EINVAL, "unknown %sestimator '%s'; valid: %s", kind >= 0 ? "normal " : "", name,
             list);
}

/* Parse "name" or "name(p=v,...)" (len bytes of text) into *e and par; the label
 * (name with its non-default parameters) goes to label.                          */
static int parse_inst(const char *text, size_t len, int kind, const estimator **e, double *par, char *label)
{
    char buf[EST_LABEL_MAX], name[EST_LABEL_MAX];
    if (len == 0 || len >= sizeof buf)
        HX_ERROR(HX_EINVAL, "estimator '%.*s' is empty or longer than %d characters", (int) len, text,
                 EST_LABEL_MAX - 1);
    memcpy(buf, text, len);
    buf[len] = '\0';
    char *open = strchr(buf, '('), *args = NULL;
    if (open) {
        size_t l = strlen(open);
        if (open[l - 1] != ')' || strchr(open + 1, '(') || strchr(open, ')') != open + l - 1)
            HX_ERROR(HX_EINVAL, "estimator '%s' is not of the form name(p=v,...)", buf);
        open[l - 1] = '\0';
        *open = '\0';
        args = open + 1;
    }
    snprintf(name, sizeof name, "%s", buf);
    if (est_lookup(name, kind, e))
        return HX_EINVAL;
    est_defaults(*e, par);
    if (args && *args) {
        if ((*e)->nparam == 0)
            HX_ERROR(HX_EINVAL, "estimator %s takes no parameters, so '%s' is not valid", name, args);
        if (hx_param_apply(name, (*e)->params, (*e)->nparam, args, par))
            return HX_EINVAL;
    }
    size_t n = (size_t) snprintf(label, EST_LABEL_MAX, "%s", name);
    int any = 0;
    for (int k = 0; k < (*e)->nparam; k++) {
        if (par[k] == (*e)->params[k].def)
            continue;
        char v[64];
        hx_param_format(&(*e)->params[k], par[k], v, sizeof v);
        n += (size_t) snprintf(label + n, n < EST_LABEL_MAX ? EST_LABEL_MAX - n : 0, "%s%s=%s", any++ ? "," : "(",
                               (*e)->params[k].name, v);
    }
    if (any)
        n += (size_t) snprintf(label + n, n < EST_LABEL_MAX ? EST_LABEL_MAX - n : 0, ")");
    if (n >= EST_LABEL_MAX)
        HX_ERROR(HX_EINVAL, "estimator '%s': label longer than %d characters", buf, EST_LABEL_MAX - 1);
    return HX_OK;
}

/* The '@' that separates the estimator from its source: the first one outside
 * parentheses, or NULL.                                                          */
static const char *spec_at(const char *text)
{
    int depth = 0;
    for (const char *p = text; *p; p++) {
        depth += (*p == '(') - (*p == ')');
        if (*p == '@' && depth == 0)
            return p;
    }
    return NULL;
}

int est_spec_parse(const char *text, const char *default_source, est_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    const char *at = spec_at(text);
    size_t len = at ? (size_t) (at - text) : strlen(text);
    if (len == 0 || (at && !at[1]))
        HX_ERROR(HX_EINVAL, "estimator '%s' is not of the form name or name@normals", text);
    if (parse_inst(text, len, -1, &spec->e, spec->par, spec->name))
        return HX_EINVAL;
    spec->normal = NULL;
    if (!spec->e->needs_normal) {
        if (at)
            HX_ERROR(HX_EINVAL, "estimator '%s' uses no normal, so '%s' is not valid; write '%s'",
                     spec->name, text, spec->name);
        snprintf(spec->source, sizeof spec->source, "-");
        snprintf(spec->label, sizeof spec->label, "%s", spec->name);
        return HX_OK;
    }
    const char *src = at ? at + 1 : default_source ? default_source : "exact";
    if (strcmp(src, "exact") == 0) {
        snprintf(spec->source, sizeof spec->source, "exact");
    } else {
        if (parse_inst(src, strlen(src), -1, &spec->normal, spec->npar, spec->source))
            return HX_EINVAL;
        if (!est_yields_normal(spec->normal)) {
            char list[2048] = "";
            for (const estimator *const *p = est_registry; *p; p++)
                if (est_yields_normal(*p) && !(*p)->needs_normal) {
                    strncat(list, *list ? ", " : "", sizeof list - strlen(list) - 1);
                    strncat(list, (*p)->name, sizeof list - strlen(list) - 1);
                }
            HX_ERROR(HX_EINVAL, "'%s' yields no normal, so it cannot feed '%s'; normal sources: exact, %s",
                     spec->normal->name, spec->name, list);
        }
        if (spec->normal->needs_normal)
            HX_ERROR(HX_EINVAL, "normal source '%s' itself needs a normal; it cannot feed '%s'", src, spec->name);
    }
    if ((size_t) snprintf(spec->label, sizeof spec->label, "%s@%s", spec->name, spec->source) >= sizeof spec->label)
        HX_ERROR(HX_EINVAL, "estimator '%s': label longer than %d characters", text, EST_LABEL_MAX - 1);
    return HX_OK;
}

const char *est_spec_source(const est_spec *spec) { return spec->source; }

/* Expand the first sweep "a|b|c" of text into one text per value (recursively),
 * appended to out[*n ...].                                                       */
static int expand_sweeps(const char *where, const char *text, char (*out)[EST_LABEL_MAX], int max, int *n)
{
    const char *bar = strchr(text, '|');
    if (!bar) {
        if (*n >= max)
            HX_ERROR(HX_EINVAL, "%s: more than %d estimator specs", where, max);
        snprintf(out[(*n)++], EST_LABEL_MAX, "%s", text);
        return HX_OK;
    }
    const char *lo = bar, *hi = bar;
    while (lo > text && !strchr("=,(", lo[-1]))
        lo--;
    while (*hi && !strchr(",)", *hi))
        hi++;
    if (lo == text || lo[-1] != '=')
        HX_ERROR(HX_EINVAL, "%s: '%s': a sweep a|b is only valid as a parameter value, e.g. jet(degree=2|3|4)", where,
                 text);
    for (const char *v = lo; v < hi;) {
        const char *e = v;
        while (e < hi && *e != '|')
            e++;
        if (e == v)
            HX_ERROR(HX_EINVAL, "%s: '%s': empty value in a sweep", where, text);
        char one[EST_LABEL_MAX];
        if ((size_t) snprintf(one, sizeof one, "%.*s%.*s%s", (int) (lo - text), text, (int) (e - v), v, hi) >=
            sizeof one)
            HX_ERROR(HX_EINVAL, "%s: '%s' is longer than %d characters", where, text, EST_LABEL_MAX - 1);
        if (expand_sweeps(where, one, out, max, n))
            return HX_EINVAL;
        v = e < hi ? e + 1 : e;
    }
    return HX_OK;
}

int est_spec_list(const char *where, const char *list, const char *default_source, est_spec *spec,
                  char (*text)[EST_LABEL_MAX], int max, int *n)
{
    *n = 0;
    char (*tx)[EST_LABEL_MAX] = text;
    char (*own)[EST_LABEL_MAX] = NULL;
    if (!tx && !(tx = own = hx_alloc((size_t) max, EST_LABEL_MAX, "estimator specs")))
        return HX_ENOMEM;
    int rc = HX_OK;
    const char *p = list;
    while (!rc && *p) {
        while (*p == ' ' || *p == '\t' || *p == ',')
            p++;
        if (!*p)
            break;
        const char *q = p;
        int depth = 0;
        while (*q && (depth > 0 || !strchr(" \t,", *q))) {
            depth += (*q == '(') - (*q == ')');
            q++;
        }
        char one[EST_LABEL_MAX];
        if (depth != 0 || (size_t) (q - p) >= sizeof one) {
            HX_REPORT(HX_EINVAL, "%s: '%.*s' %s", where, (int) (q - p), p,
                     depth ? "has unbalanced parentheses" : "is too long");
            rc = HX_EINVAL;
            break;
        }
        memcpy(one, p, (size_t) (q - p));
        one[q - p] = '\0';
        int first = *n;
        if ((rc = expand_sweeps(where, one, tx, max, n)))
            break;
        for (int k = first; k < *n && !rc; k++) {
            int old = hx_set_quiet(1), bad = est_spec_parse(tx[k], default_source, &spec[k]);
            hx_set_quiet(old);
            if (bad) {
                HX_REPORT(HX_EINVAL, "%s: %s", where, hx_last_error());
                rc = HX_EINVAL;
            }
            for (int j = 0; j < k && !rc; j++)
                if (strcmp(spec[j].label, spec[k].label) == 0) {
                    HX_REPORT(HX_EINVAL, "%s: '%s' listed twice (as %s)", where, tx[k], spec[k].label);
                    rc = HX_EINVAL;
                }
        }
        p = q;
    }
    if (!rc && *n == 0) {
        HX_REPORT(HX_EINVAL, "%s: names no estimator", where);
        rc = HX_EINVAL;
    }
    free(own);
    return rc;
}
