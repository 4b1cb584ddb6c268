/* study_parse.c: experiment files (run.h), read through one declarative key table.
 *
 * Each key is a row {name, setter, doc}; the parser, the list of valid keys in its
 * messages and `bin/harness list keys` all read the table.  Sampler keys
 * (diagonal, aspect, ...) are declared by the samplers themselves (samp.h) and are
 * applied once the study's sampler is known, so a key that belongs to another
 * sampler is refused naming the sampler it belongs to.  Numbers go through num.h. */
#include "run.h"

#include "dump.h"
#include "num.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Run an inner check silently, so its message is reported once, with our prefix. */
#define QUIET(call) (quiet_old = hx_set_quiet(1), quiet_rc = (call), hx_set_quiet(quiet_old), quiet_rc)
static int quiet_old, quiet_rc;

typedef struct {               /* what is applied after the whole file is read */
    char params[512], specs[4096];
    int spec_line, params_line;
    int dump_line;             /* the key dump's line, for check_dump */
    struct {
        char key[32], val[256];
        int line;
    } skey[16];                /* sampler keys, in file order */
    int nskey;
} pctx;

typedef int key_fn(run_exp *x, pctx *c, const char *where, char *val);

/* ---- small parsers ------------------------------------------------------------- */

static char *trim(char *s)
{
    while (isspace((unsigned char) *s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char) e[-1]))
        *--e = '\0';
    return s;
}

/* Split val into at most RUN_MAX tokens (spaces or commas). */
static int split(const char *where, const char *key, char *val, char **tok, int *n)
{
    *n = 0;
    for (char *save = NULL, *t = strtok_r(val, " \t,", &save); t; t = strtok_r(NULL, " \t,", &save)) {
        if (*n == RUN_MAX)
            HX_ERROR(HX_EINVAL, "%s: %s: more than %d values", where, key, RUN_MAX);
        tok[(*n)++] = t;
    }
    if (*n == 0)
        HX_ERROR(HX_EINVAL, "%s: %s: no value", where, key);
    return HX_OK;
}

/* A list of reals in [lo, hi], no value twice. */
static int real_list(const char *where, const char *key, char *val, double lo, double hi, double *v, int *n)
{
    char *tok[RUN_MAX], what[700];
    snprintf(what, sizeof what, "%s: %s", where, key);
    if (split(where, key, val, tok, n))
        return HX_EINVAL;
    for (int i = 0; i < *n; i++) {
        if (num_double(what, tok[i], lo, hi, &v[i]))
            return HX_EINVAL;
        for (int j = 0; j < i; j++)
            if (v[j] == v[i])
                HX_ERROR(HX_EINVAL, "%s: value '%s' given twice", what, tok[i]);
    }
    return HX_OK;
}

/* ---- the keys ---------------------------------------------------------------------- */

static int k_surface(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX];
    int n;
    if (split(where, "surface", val, tok, &n))
        return HX_EINVAL;
    for (int i = 0; i < n; i++) {
        if (QUIET(surf_lookup(tok[i], &x->surf[i])))
            HX_ERROR(HX_EINVAL, "%s: surface: %s", where, hx_last_error());
        for (int j = 0; j < i; j++)
            if (x->surf[j] == x->surf[i])
                HX_ERROR(HX_EINVAL, "%s: surface: '%s' given twice", where, tok[i]);
    }
    x->nsurf = n;
    return HX_OK;
}

static int k_params(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) x;
    (void) where;
    snprintf(c->params, sizeof c->params, "%s", val);
    return HX_OK;
}

static int k_h(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    if (real_list(where, "h", val, -1e300, 1e300, x->h, &x->nsize))
        return HX_EINVAL;
    for (int i = 0; i < x->nsize; i++) {
        if (!(x->h[i] > 0.0))
            HX_ERROR(HX_EINVAL, "%s: h = %g is not valid; h must be > 0", where, x->h[i]);
        x->nu[i] = x->nv[i] = 0;
    }
    return HX_OK;
}

static int k_grid(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX], what[700];
    int n;
    snprintf(what, sizeof what, "%s: grid", where);
    if (split(where, "grid", val, tok, &n))
        return HX_EINVAL;
    for (int i = 0; i < n; i++) {
        long a, b;
        if (num_pair(what, tok[i], 3, 100000, &a, &b))
            return HX_EINVAL;
        x->nu[i] = (int) a;
        x->nv[i] = (int) b;
        x->h[i] = 0.0;
        for (int j = 0; j < i; j++)
            if (x->nu[j] == x->nu[i] && x->nv[j] == x->nv[i])
                HX_ERROR(HX_EINVAL, "%s: value '%s' given twice", what, tok[i]);
    }
    x->nsize = n;
    return HX_OK;
}

static int k_rho(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    if (real_list(where, "rho", val, 0.0, 0.5, x->rho, &x->nrho))
        return HX_EINVAL;
    for (int i = 0; i < x->nrho; i++)
        if (x->rho[i] >= 0.5)
            HX_ERROR(HX_EINVAL, "%s: rho = %g is not valid; 0 <= rho < 0.5", where, x->rho[i]);
    return HX_OK;
}

static int k_seeds(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX], what[700];
    snprintf(what, sizeof what, "%s: seeds", where);
    if (split(where, "seeds", val, tok, &x->nseed))
        return HX_EINVAL;
    for (int i = 0; i < x->nseed; i++) {
        if (num_seed(what, tok[i], &x->seed[i]))
            return HX_EINVAL;
        for (int j = 0; j < i; j++)
            if (x->seed[j] == x->seed[i])
                HX_ERROR(HX_EINVAL, "%s: seed %s given twice", what, tok[i]);
    }
    return HX_OK;
}

static int k_sampler(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX];
    int n;
    if (split(where, "sampler", val, tok, &n))
        return HX_EINVAL;
    if (n > RUN_MAXSAMP)
        HX_ERROR(HX_EINVAL, "%s: sampler: more than %d samplers", where, RUN_MAXSAMP);
    for (int i = 0; i < n; i++) {
        if (QUIET(samp_lookup(tok[i], &x->samplers[i])))
            HX_ERROR(HX_EINVAL, "%s: sampler: %s", where, hx_last_error());
        for (int j = 0; j < i; j++)
            if (x->samplers[j] == x->samplers[i])
                HX_ERROR(HX_EINVAL, "%s: sampler: '%s' given twice", where, tok[i]);
    }
    x->nsamp = n;
    return HX_OK;
}

static int k_noise(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    if (QUIET(samp_noise_parse(val, &x->noise)))
        HX_ERROR(HX_EINVAL, "%s: noise: %s", where, hx_last_error());
    return HX_OK;
}

static int k_sigma(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    return real_list(where, "sigma", val, 0.0, 1e6, x->sigma, &x->nsigma);
}

static int k_power(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    return real_list(where, "noise_power", val, 0.0, 10.0, x->power, &x->npower);
}

static int k_estimators(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) x;
    (void) where;
    snprintf(c->specs, sizeof c->specs, "%s", val);
    return HX_OK;
}

static int k_normals(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    const estimator *e;
    if (strcmp(val, "exact") != 0 && QUIET(est_lookup(val, EST_NORMAL, &e)))
        HX_ERROR(HX_EINVAL, "%s: normals: %s (or exact)", where, hx_last_error());
    snprintf(x->normals, sizeof x->normals, "%s", val);
    return HX_OK;
}

static int k_quantities(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX];
    int n;
    if (split(where, "quantities", val, tok, &n))
        return HX_EINVAL;
    x->quantities = 0;
    for (int i = 0; i < n; i++) {
        int q = 0;
        while (q < Q_COUNT && strcmp(run_quantity_name(q), tok[i]) != 0)
            q++;
        if (q == Q_COUNT)
            HX_ERROR(HX_EINVAL, "%s: quantities: unknown '%s'; valid: H K k1 k2 theta normal", where, tok[i]);
        if (x->quantities & (1u << q))
            HX_ERROR(HX_EINVAL, "%s: quantities: '%s' given twice", where, tok[i]);
        x->quantities |= 1u << q;
    }
    return HX_OK;
}

static int k_umbilic(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char what[700];
    snprintf(what, sizeof what, "%s: umbilic", where);
    return num_double(what, val, 0.0, 1e300, &x->umbilic);
}

static int k_threads(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char what[700];
    long t;
    snprintf(what, sizeof what, "%s: threads", where);
    if (num_long(what, val, 0, 1024, &t))
        return HX_EINVAL;
    x->threads = (int) t;
    return HX_OK;
}

static int k_histogram(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX];
    int n;
    long b;
    if (split(where, "histogram", val, tok, &n))
        return HX_EINVAL;
    if (n != 3 || num_double_q(tok[0], -1e300, 1e300, &x->hist_lo) ||
        num_double_q(tok[1], -1e300, 1e300, &x->hist_hi) || num_long_q(tok[2], 1, 100000, &b) ||
        !(x->hist_lo < x->hist_hi))
        HX_ERROR(HX_EINVAL, "%s: histogram: want 'lo hi bins' with lo < hi, 1 <= bins <= 100000", where);
    x->hist_bins = (int) b;
    return HX_OK;
}

/* dump = SPEC [SPEC ...] [mesh=N]: the mesh picture's panels (figure.h,
 * dump_spec_list reads the text back); checked once the specs and the meshes are
 * known (check_dump, from apply_specs), errors at the key's line.              */
static int k_dump(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    if (strlen(val) >= sizeof x->dump)
        HX_ERROR(HX_EINVAL, "%s: dump: '%s' is too long (at most %zu characters)", where, val, sizeof x->dump - 1);
    snprintf(x->dump, sizeof x->dump, "%s", val);
    return HX_OK;
}

static int check_dump(const run_exp *x, const pctx *c, const char *name)
{
    if (!x->dump[0])
        return HX_OK;
    char where[600];
    snprintf(where, sizeof where, "%s:%d", name, c->dump_line);
    int idx[DUMP_MAXSPEC], n;
    uint32_t mesh_n;
    return dump_spec_list(x, where, idx, &n, &mesh_n);
}

static int k_layout(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    static const char *const names[] = {"long", "summary", "histogram"};
    for (int k = 0; k < 3; k++)
        if (strcmp(val, names[k]) == 0) {
            x->layout = k;
            return HX_OK;
        }
    HX_ERROR(HX_EINVAL, "%s: layout: unknown '%s'; valid: long summary histogram", where, val);
}

static int k_measure(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    for (int k = 0; k < 3; k++)
        if (strcmp(val, run_measure_name(k)) == 0) {
            x->measure = k;
            return HX_OK;
        }
    HX_ERROR(HX_EINVAL, "%s: measure: unknown '%s'; valid: interior complete common", where, val);
}

static int k_angle_bins(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    char *tok[RUN_MAX];
    int n;
    long b;
    if (split(where, "angle_bins", val, tok, &n))
        return HX_EINVAL;
    if (n != 3 || num_double_q(tok[0], 0.0, 180.0, &x->angle_lo) || num_double_q(tok[1], 0.0, 180.0, &x->angle_hi) ||
        num_long_q(tok[2], 1, 10000, &b) || !(x->angle_lo < x->angle_hi))
        HX_ERROR(HX_EINVAL, "%s: angle_bins: want 'lo hi bins' in degrees with 0 <= lo < hi <= 180, 1 <= bins <= 10000",
                 where);
    x->angle_bins = (int) b;
    return HX_OK;
}

static int k_plot(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    for (const char *ch = val; *ch; ch++)
        if (!(isalnum((unsigned char) *ch) || *ch == '_' || *ch == '-'))
            HX_ERROR(HX_EINVAL, "%s: plot: '%s' is not a script name [A-Za-z0-9_-]", where, val);
    if (strlen(val) >= sizeof x->plot)
        HX_ERROR(HX_EINVAL, "%s: plot: '%s' is too long", where, val);
    snprintf(x->plot, sizeof x->plot, "%s", val);
    return HX_OK;
}

static int k_title(run_exp *x, pctx *c, const char *where, char *val)
{
    (void) c;
    (void) where;
    snprintf(x->title, sizeof x->title, "%s", val);
    return HX_OK;
}

static const struct {
    const char *name;
    key_fn *set;
    const char *doc;
} keys[] = {
    {"surface", k_surface, "registered surface(s); the study runs each"},
    {"params", k_params, "shape parameters name=value ... (one surface only)"},
    {"sampler", k_sampler, "how a surface becomes a mesh, one or more (default grid; bin/harness list samplers)"},
    {"h", k_h, "sizes: the sampler's h, decreasing for a convergence study"},
    {"grid", k_grid, "explicit sizes NUxNV instead of h (grid sampler)"},
    {"rho", k_rho, "perturbation length(s) / h, 0 <= rho < 0.5 (default 0)"},
    {"noise", k_noise, "none | normal | tangent | iso: a Gaussian move of every vertex"},
    {"sigma", k_sigma, "noise standard deviation(s) in units of h^noise_power"},
    {"noise_power", k_power, "exponent(s) of h in the noise's standard deviation (default 1)"},
    {"seeds", k_seeds, "generator seeds in [1, 4294967295] (default 1)"},
    {"estimators", k_estimators, "estimator specs NAME[(P=V,...)][@SOURCE]; P=A|B|C sweeps P"},
    {"normals", k_normals, "normal source of specs written without @ (default exact)"},
    {"quantities", k_quantities, "report only these: H K k1 k2 theta normal (default all)"},
    {"umbilic", k_umbilic, "theta skips vertices with |k1 - k2| below this (default 1e-3)"},
    {"threads", k_threads, "OpenMP threads, 0 = all (default 0)"},
    {"histogram", k_histogram, "lo hi bins: histograms of the first quantity's estimates"},
    {"dump", k_dump, "SPEC ... [mesh=N]: the mesh picture, one panel per spec (of the study's), mesh N (default 1)"},
    {"layout", k_layout, "long | summary | histogram: the table's shape (default long)"},
    {"measure", k_measure, "interior | complete | common: the vertices a table compares (default complete)"},
    {"angle_bins", k_angle_bins, "lo hi bins (degrees): TABLE-angle.tsv, error binned by the vertex's smallest angle"},
    {"plot", k_plot, "scripts/NAME.gp draws the figure"},
    {"title", k_title, "figure title"},
};
enum { NKEYS = sizeof keys / sizeof keys[0] };

static int key_index(const char *name)
{
    for (int k = 0; k < NKEYS; k++)
        if (strcmp(keys[k].name, name) == 0)
            return k;
    return -1;
}

/* The sampler that declares key name (first in registry order), or NULL. */
static const sampler *key_sampler(const char *name)
{
    for (int k = 0; samp_registry[k]; k++)
        if (hx_param_index(samp_registry[k]->params, samp_registry[k]->nparam, name) >= 0)
            return samp_registry[k];
    return NULL;
}

void run_print_keys(FILE *out)
{
    for (int k = 0; k < NKEYS; k++)
        fprintf(out, "%-12s %s\n", keys[k].name, keys[k].doc);
    for (int s = 0; samp_registry[s]; s++)
        for (int k = 0; k < samp_registry[s]->nparam; k++) {
            const hx_param *p = &samp_registry[s]->params[k];
            char valid[256], def[64];
            hx_param_valid(p, valid, sizeof valid);
            hx_param_format(p, p->def, def, sizeof def);
            fprintf(out, "%-12s [sampler %s] %s; %s, default %s\n", p->name, samp_registry[s]->name, p->doc,
                    valid, def);
        }
}

static void valid_keys(char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (int k = 0; k < NKEYS && len + 1 < cap; k++)
        len += (size_t) snprintf(buf + len, cap - len, "%s%s", k ? " " : "", keys[k].name);
    for (int s = 0; samp_registry[s]; s++)
        for (int k = 0; k < samp_registry[s]->nparam && len + 1 < cap; k++)
            if (key_sampler(samp_registry[s]->params[k].name) == samp_registry[s])
                len += (size_t) snprintf(buf + len, cap - len, " %s", samp_registry[s]->params[k].name);
}

/* ---- one line ------------------------------------------------------------------- */

static int parse_line(run_exp *x, pctx *c, int *have, const char *name, int lineno, char *line)
{
    char where[600];
    snprintf(where, sizeof where, "%s:%d", name, lineno);
    char *hash = strchr(line, '#');
    if (hash)
        *hash = '\0';
    char *s = trim(line);
    if (!*s)
        return HX_OK;
    char *eq = strchr(s, '=');
    if (!eq)
        HX_ERROR(HX_EINVAL, "%s: '%s' is not 'key = value'", where, s);
    *eq = '\0';
    char *key = trim(s), *val = trim(eq + 1);
    int k = key_index(key);
    if (k < 0 && key_sampler(key)) {
        for (int j = 0; j < c->nskey; j++)
            if (strcmp(c->skey[j].key, key) == 0)
                HX_ERROR(HX_EINVAL, "%s: key '%s' given twice", where, key);
        if (!*val)
            HX_ERROR(HX_EINVAL, "%s: key '%s' has no value", where, key);
        if (c->nskey == 16 || strlen(val) >= sizeof c->skey[0].val)
            HX_ERROR(HX_EINVAL, "%s: key '%s': too many sampler keys or too long a value", where, key);
        snprintf(c->skey[c->nskey].key, sizeof c->skey[0].key, "%s", key);
        snprintf(c->skey[c->nskey].val, sizeof c->skey[0].val, "%s", val);
        c->skey[c->nskey++].line = lineno;
        return HX_OK;
    }
    if (k < 0) {
        char list[1024];
        valid_keys(list, sizeof list);
        HX_ERROR(HX_EINVAL, "%s: unknown key '%s'; valid: %s", where, key, list);
    }
    if (have[k])
        HX_ERROR(HX_EINVAL, "%s: key '%s' given twice", where, key);
    have[k] = lineno;
    if (!*val)
        HX_ERROR(HX_EINVAL, "%s: key '%s' has no value", where, key);
    if (keys[k].set == k_estimators)
        c->spec_line = lineno;
    if (keys[k].set == k_params)
        c->params_line = lineno;
    if (keys[k].set == k_dump)
        c->dump_line = lineno;
    if (keys[k].set == k_h || keys[k].set == k_grid)
        x->h_line = lineno;
    return keys[k].set(x, c, where, val);
}

/* ---- after the file: what depends on several keys --------------------------------- */

/* Each sampler key goes to every sampler of the study that declares it; a key no
 * sampler of the study declares is refused, naming the one it belongs to.       */
static int apply_sampler_keys(run_exp *x, const pctx *c, const char *name)
{
    if (x->nsamp == 0) {
        x->nsamp = 1;
        x->samplers[0] = samp_registry[0];
    }
    for (int mi = 0; mi < x->nsamp; mi++)
        hx_param_defaults(x->samplers[mi]->params, x->samplers[mi]->nparam, x->samp_p[mi]);
    for (int j = 0; j < c->nskey; j++) {
        char where[600], owner[700];
        snprintf(where, sizeof where, "%s:%d", name, c->skey[j].line);
        int used = 0;
        for (int mi = 0; mi < x->nsamp; mi++) {
            const sampler *sm = x->samplers[mi];
            int k = hx_param_index(sm->params, sm->nparam, c->skey[j].key);
            if (k < 0)
                continue;
            used = 1;
            snprintf(owner, sizeof owner, "%s: sampler %s", where, sm->name);
            if (hx_param_parse(owner, &sm->params[k], c->skey[j].val, &x->samp_p[mi][k]))
                return HX_EINVAL;
        }
        if (!used)
            HX_ERROR(HX_EINVAL, "%s: key '%s' belongs to sampler %s, not to this study's sampler%s %s%s", where,
                     c->skey[j].key, key_sampler(c->skey[j].key)->name, x->nsamp > 1 ? "s" : "",
                     x->samplers[0]->name, x->nsamp > 1 ? " ..." : "");
    }
    return HX_OK;
}

static int apply_noise_keys(run_exp *x, const int *have, const char *name)
{
    int li_sigma = have[key_index("sigma")], li_power = have[key_index("noise_power")];
    if (x->noise == SAMP_NOISE_NONE && (li_sigma || li_power))
        HX_ERROR(HX_EINVAL, "%s:%d: %s needs 'noise = normal | tangent | iso'", name, li_sigma ? li_sigma : li_power,
                 li_sigma ? "sigma" : "noise_power");
    if (x->noise != SAMP_NOISE_NONE && !li_sigma)
        HX_ERROR(HX_EINVAL, "%s:%d: noise = %s needs the key 'sigma'", name, have[key_index("noise")],
                 samp_noise_name(x->noise));
    if (x->nsigma == 0)
        x->nsigma = 1; /* sigma[0] = 0 */
    if (x->npower == 0) {
        x->npower = 1;
        x->power[0] = 1.0;
    }
    return HX_OK;
}

static int apply_specs(run_exp *x, pctx *c, const char *name)
{
    char where[600];
    snprintf(where, sizeof where, "%s:%d: estimators", name, c->spec_line);
    if (est_spec_list(where, c->specs, x->normals, x->spec, x->spec_text, RUN_MAX, &x->nspec))
        return HX_EINVAL;
    return check_dump(x, c, name);
}

/* Every mesh of the study planned before any work: samplers, sizes, rho checked. */
static int plan_all(const run_exp *x, const char *name)
{
    for (int sfi = 0; sfi < x->nsurf; sfi++)
        for (int mi = 0; mi < x->nsamp; mi++)
            for (int si = 0; si < x->nsize; si++)
                for (int ri = 0; ri < x->nrho; ri++) {
                    samp_opts o;
                    samp_info info;
                    run_mesh_opts(x, mi, si, ri, 0, &o);
                    if (QUIET(samp_plan(x->samplers[mi], x->surf[sfi], x->par[sfi], &o, &info)))
                        HX_ERROR(HX_EINVAL, "%s:%d: %s: %s", name, x->h_line, x->surf[sfi]->name,
                                 hx_last_error());
                }
    return HX_OK;
}

static int finish(run_exp *x, pctx *c, const int *have, const char *name)
{
    if (x->nsurf == 0)
        HX_ERROR(HX_EINVAL, "%s: missing key 'surface'", name);
    if (x->nsize == 0)
        HX_ERROR(HX_EINVAL, "%s: missing key 'h' (or 'grid')", name);
    if (!c->spec_line)
        HX_ERROR(HX_EINVAL, "%s: missing key 'estimators'", name);
    if (have[key_index("h")] && have[key_index("grid")])
        HX_ERROR(HX_EINVAL, "%s: give either 'h' or 'grid', not both", name);
    if (c->params[0] && x->nsurf > 1)
        HX_ERROR(HX_EINVAL, "%s:%d: params: only for a study of one surface", name, c->params_line);
    for (int i = 0; i < x->nsurf; i++)
        if (QUIET(surf_params(x->surf[i], c->params, x->par[i])))
            HX_ERROR(HX_EINVAL, "%s:%d: params: %s", name, c->params_line ? c->params_line : 1, hx_last_error());
    if (x->nrho == 0)
        x->nrho = 1; /* rho[0] = 0 */
    if (apply_sampler_keys(x, c, name) || apply_noise_keys(x, have, name) || apply_specs(x, c, name))
        return HX_EINVAL;
    if (x->layout == RUN_LAYOUT_HISTOGRAM && x->hist_bins == 0)
        HX_ERROR(HX_EINVAL, "%s: layout = histogram needs the key 'histogram = lo hi bins'", name);
    return plan_all(x, name);
}

static void set_defaults(run_exp *x, const char *name)
{
    memset(x, 0, sizeof *x);
    snprintf(x->path, sizeof x->path, "%s", name);
    const char *base = strrchr(name, '/');
    base = base ? base + 1 : name;
    snprintf(x->name, sizeof x->name, "%s", base);
    char *dot = strrchr(x->name, '.');
    if (dot && dot != x->name)
        *dot = '\0';
    x->nseed = 1;
    x->seed[0] = 1;
    x->umbilic = 1e-3;
    x->measure = RUN_MEASURE_COMPLETE;
    snprintf(x->normals, sizeof x->normals, "exact");
}

int run_parse_text(const char *name, const char *text, run_exp *x)
{
    set_defaults(x, name);
    static pctx c;
    memset(&c, 0, sizeof c);
    int have[NKEYS] = {0};
    const char *p = text;
    for (int lineno = 1; *p; lineno++) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t) (nl - p) : strlen(p);
        char line[4096];
        if (len >= sizeof line)
            HX_ERROR(HX_EINVAL, "%s:%d: line longer than %zu characters", name, lineno, sizeof line - 1);
        memcpy(line, p, len);
        line[len] = '\0';
        p = nl ? nl + 1 : p + len;
        if (parse_line(x, &c, have, name, lineno, line))
            return HX_EINVAL;
    }
    return finish(x, &c, have, name);
}

int run_parse(const char *path, run_exp *x)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "cannot read experiment %s: %s", path, strerror(errno));
    size_t cap = 1 << 16, len = 0;
    char *buf = malloc(cap);
    if (!buf) {
        fclose(fp);
        HX_ERROR(HX_ENOMEM, "out of memory reading %s", path);
    }
    size_t got;
    while ((got = fread(buf + len, 1, cap - 1 - len, fp)) > 0) {
        len += got;
        if (len == cap - 1) {
            free(buf);
            fclose(fp);
            HX_ERROR(HX_EINVAL, "%s: experiment file larger than %zu bytes", path, cap - 1);
        }
    }
    int rd = ferror(fp);
    fclose(fp);
    buf[len] = '\0';
    if (rd || memchr(buf, '\0', len)) {
        free(buf);
        HX_ERROR(HX_EINVAL, "%s: not a text file", path);
    }
    int rc = run_parse_text(path, buf, x);
    free(buf);
    return rc;
}
