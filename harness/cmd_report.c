/* cmd_report.c: the report filler, "harness report" (template language:
 * scripts/report/README.md; API: report.h).
 *
 * A template is Markdown.  Text lines are copied with every {{ EXPR [| FORMAT] }}
 * replaced by its value; lines starting with '%' are directives:
 *   % table NAME FILE         load results/FILE (a glob: the matches concatenated,
 *                             one header) as NAME; missing -> error
 *   % optional NAME FILE      the same, but a missing FILE skips the whole section
 *   % orders NAME TABLE [X]   NAME = the fitted orders of TABLE against column X (h):
 *                             one row per curve (harness/orders.h)
 *   % let VAR = EXPR          a named value ($VAR)
 *   % if / % elif EXPR / % else / % endif       conditional text
 *   % for VAR in TABLE[SEL] by COL,COL ... / % endfor
 *                             the body once per distinct value of the by columns
 *                             among the selected rows, in the order met
 *   %% ...                    a comment
 * Expressions: numbers, "strings", + - * /, < <= > >= == !=, and or not, ( ),
 * functions abs log10 min max round finite, aggregates over a selection count has
 * first maxof minof argmax argmin rank distinct list, pooled prov, references
 * TABLE.COL[SEL] and $VAR / $VAR.COL.  A selection is COL=VALUE, COL!=VALUE,
 * COL<VALUE (<= > >=: numeric) (VALUE a bare word up to ',' or ']', a "string", $VAR,
 * $VAR.COL, or @min / @max: the rows where COL is smallest / largest) and $VAR (a
 * loop variable: its by columns, those the table has).  Numbers compare numerically (relative 1e-9),
 * anything else as text.  A reference must match exactly one row.
 * Formats: .Ng .Nf .Ne (printf), int, and the default: an integral value as an
 * integer, anything else %.3g; NaN and infinities print as "-".                 */
#include "report.h"

#include "hx.h"
#include "orders.h"
#include "out.h"
#include "provenance.h"
#include "run.h"

#include <ctype.h>
#include <errno.h>
#include <glob.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---- tables ------------------------------------------------------------------ */

typedef struct {
    char *path;        /* as given (results-relative pattern) */
    char *prov;        /* its "# provenance: " line, or NULL */
    int ncol;
    char **col;
    size_t nrow;
    char **cell;       /* nrow * ncol */
} rtab;

typedef struct {
    char name[64];
    int tab;           /* index into ctx tables */
} rname;

typedef struct {
    char name[64];
    int is_row;        /* loop variable: a row of tab with by columns */
    int tab;
    size_t row;
    int nby, by[16];
    int num;           /* scalar: number or string */
    double x;
    char *s;
} rvar;

typedef struct {
    const char *results;
    rtab *tabs;
    int ntab, captab;
    rname names[64];
    int nname;
    rvar vars[64];
    int nvar;
    char **arena;      /* strings to free */
    size_t narena, caparena;
    /* error state of the current evaluation */
    int err;
    char msg[600];
    /* where we are */
    const char *file;
    int line;
    int skip;          /* optional table missing: section skipped */
} rctx;

typedef struct {
    int num;
    double x;
    const char *s;     /* text (also kept for numbers read from cells) */
} rval;

static char *keep_str(rctx *c, const char *s, size_t n)
{
    if (c->narena == c->caparena) {
        size_t nc = c->caparena ? 2 * c->caparena : 256;
        char **na = realloc(c->arena, nc * sizeof *na);
        if (!na)
            return NULL;
        c->arena = na;
        c->caparena = nc;
    }
    char *d = malloc(n + 1);
    if (!d)
        return NULL;
    memcpy(d, s, n);
    d[n] = '\0';
    c->arena[c->narena++] = d;
    return d;
}

static void fail(rctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void fail(rctx *c, const char *fmt, ...)
{
    if (c->err)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->msg, sizeof c->msg, fmt, ap);
    va_end(ap);
    c->err = 1;
}

/* A number when the whole text is one (strtod), e.g. "0.004", "4e-03", "nan". */
static int parse_num(const char *s, double *x)
{
    if (!s || !*s)
        return 0;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0')
        return 0;
    *x = v;
    return 1;
}

static void free_tab(rtab *t)
{
    free(t->path);
    free(t->prov);
    if (t->col)
        free(t->col[0]);
    free(t->col);
    for (size_t i = 0; t->cell && i < t->nrow * (size_t) t->ncol; i++)
        free(t->cell[i]);
    free(t->cell);
}

static int split_line(char *line, char ***f, int *cap)
{
    int n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line;; p++) {
        if (n == *cap) {
            int nc = *cap ? 2 * *cap : 64;
            char **nf = realloc(*f, (size_t) nc * sizeof *nf);
            if (!nf)
                return -1;
            *f = nf;
            *cap = nc;
        }
        (*f)[n++] = p;
        p = strchr(p, '\t');
        if (!p)
            break;
        *p = '\0';
    }
    return n;
}

/* Append the rows of one file to t (the first file sets the header). */
static int load_file(rctx *c, rtab *t, const char *path, size_t *cap)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        fail(c, "cannot read %s: %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL, **f = NULL;
    size_t lcap = 0;
    int fcap = 0, lineno = 0, header = 0, rc = 0;
    while (getline(&line, &lcap, fp) > 0) {
        lineno++;
        if (line[0] == '#') {
            const char *pp = "# provenance: ";
            if (!t->prov && strncmp(line, pp, strlen(pp)) == 0) {
                line[strcspn(line, "\r\n")] = '\0';
                t->prov = strdup(line + strlen(pp));
            }
            continue;
        }
        if (line[0] == '\n' || line[0] == '\0')
            continue;
        int n = split_line(line, &f, &fcap);
        if (n < 0) {
            fail(c, "out of memory reading %s", path);
            rc = -1;
            break;
        }
        if (!header) {
            header = 1;
            if (!t->col) {
                size_t len = 0;
                for (int k = 0; k < n; k++)
                    len += strlen(f[k]) + 1;
                char *buf = malloc(len), *p = buf;
                t->col = malloc((size_t) n * sizeof *t->col);
                if (!buf || !t->col) {
                    free(buf);
                    fail(c, "out of memory reading %s", path);
                    rc = -1;
                    break;
                }
                for (int k = 0; k < n; k++) {
                    t->col[k] = p;
                    strcpy(p, f[k]);
                    p += strlen(f[k]) + 1;
                }
                t->ncol = n;
            } else {
                int same = n == t->ncol;
                for (int k = 0; k < n && same; k++)
                    same = strcmp(f[k], t->col[k]) == 0;
                if (!same) {
                    fail(c, "%s:%d: header differs from the other files of '%s'", path, lineno, t->path);
                    rc = -1;
                    break;
                }
            }
            continue;
        }
        if (n != t->ncol) {
            fail(c, "%s:%d: %d fields, the header has %d", path, lineno, n, t->ncol);
            rc = -1;
            break;
        }
        if ((t->nrow + 1) * (size_t) t->ncol > *cap) {
            size_t nc = *cap ? 2 * *cap : 1024;
            while (nc < (t->nrow + 1) * (size_t) t->ncol)
                nc *= 2;
            char **ncell = realloc(t->cell, nc * sizeof *ncell);
            if (!ncell) {
                fail(c, "out of memory reading %s", path);
                rc = -1;
                break;
            }
            t->cell = ncell;
            *cap = nc;
        }
        for (int k = 0; k < n; k++)
            if (!(t->cell[t->nrow * (size_t) t->ncol + (size_t) k] = strdup(f[k]))) {
                for (int j = 0; j < k; j++)
                    free(t->cell[t->nrow * (size_t) t->ncol + (size_t) j]);
                fail(c, "out of memory reading %s", path);
                rc = -1;
                break;
            }
        if (rc)
            break;
        t->nrow++;
    }
    if (!rc && !header) {
        fail(c, "%s: empty table (no header row)", path);
        rc = -1;
    }
    free(line);
    free(f);
    fclose(fp);
    return rc;
}

static int add_tab(rctx *c, rtab *t)
{
    if (c->ntab == c->captab) {
        int nc = c->captab ? 2 * c->captab : 16;
        rtab *nt = realloc(c->tabs, (size_t) nc * sizeof *nt);
        if (!nt) {
            fail(c, "out of memory");
            return -1;
        }
        c->tabs = nt;
        c->captab = nc;
    }
    c->tabs[c->ntab] = *t;
    return c->ntab++;
}

/* Load (or find loaded) pattern under results; returns the table index, -2 when
 * no file matches, -1 on error.                                                  */
static int load_table(rctx *c, const char *pattern)
{
    for (int i = 0; i < c->ntab; i++)
        if (strcmp(c->tabs[i].path, pattern) == 0)
            return i;
    char full[OUT_PATH_MAX];
    snprintf(full, sizeof full, "%s/%s", c->results, pattern);
    glob_t g;
    int gr = glob(full, 0, NULL, &g);
    if (gr == GLOB_NOMATCH) {
        globfree(&g);
        return -2;
    }
    if (gr != 0) {
        globfree(&g);
        fail(c, "cannot list %s", full);
        return -1;
    }
    rtab t = {0};
    size_t cap = 0;
    t.path = strdup(pattern);
    int rc = t.path ? 0 : -1;
    for (size_t i = 0; i < g.gl_pathc && !rc; i++)
        rc = load_file(c, &t, g.gl_pathv[i], &cap);
    globfree(&g);
    if (rc) {
        free_tab(&t);
        return -1;
    }
    int k = add_tab(c, &t);
    if (k < 0)
        free_tab(&t);
    return k;
}

static int tab_col(const rtab *t, const char *name)
{
    for (int k = 0; k < t->ncol; k++)
        if (strcmp(t->col[k], name) == 0)
            return k;
    return -1;
}

static const char *cellp(const rtab *t, size_t r, int k)
{
    return t->cell[r * (size_t) t->ncol + (size_t) k];
}

/* The orders of table src against column x, as a table. */
static int orders_table(rctx *c, int src, const char *x)
{
    char key[600];
    snprintf(key, sizeof key, "orders(%s,%s)", c->tabs[src].path, x);
    for (int i = 0; i < c->ntab; i++)
        if (strcmp(c->tabs[i].path, key) == 0)
            return i;
    /* write the source back to a temporary and fit it: one reader for orders */
    FILE *tmp = tmpfile();
    if (!tmp) {
        fail(c, "cannot create a temporary file: %s", strerror(errno));
        return -1;
    }
    const rtab *s = &c->tabs[src];
    for (int k = 0; k < s->ncol; k++)
        fprintf(tmp, "%s%c", s->col[k], k + 1 < s->ncol ? '\t' : '\n');
    for (size_t r = 0; r < s->nrow; r++)
        for (int k = 0; k < s->ncol; k++)
            fprintf(tmp, "%s%c", cellp(s, r, k), k + 1 < s->ncol ? '\t' : '\n');
    rewind(tmp);
    ord_fit *fits;
    size_t n;
    int rc = ord_fit_fp(tmp, s->path, x, &fits, &n);
    fclose(tmp);
    if (rc) {
        fail(c, "cannot fit the orders of %s: %s", s->path, hx_last_error());
        return -1;
    }
    static const char *const cols[] = {"estimator", "normals", "quantity", "surface", "rho", "sampler", "noise",
                                       "sigma", "noise_power", "label", "seed", "sizes", "fitted", "dropped",
                                       "x_hi", "x_lo", "rms", "rms_se", "median", "median_se", "nseed",
                                       "median_seed_lo", "median_seed_hi", "median_seed_sd", "rms_seed_lo",
                                       "rms_seed_hi", "rms_seed_sd"};
    enum { NC = (int) (sizeof cols / sizeof cols[0]) };
    rtab t = {0};
    t.path = strdup(key);
    t.ncol = NC;
    t.col = malloc(NC * sizeof *t.col);
    size_t len = 0;
    for (int k = 0; k < NC; k++)
        len += strlen(cols[k]) + 1;
    char *buf = malloc(len);
    t.cell = calloc(n * NC + 1, sizeof *t.cell);
    if (!t.path || !t.col || !buf || !t.cell) {
        free(buf);
        free(fits);
        free_tab(&t);
        fail(c, "out of memory");
        return -1;
    }
    for (int k = 0, o = 0; k < NC; k++) {
        t.col[k] = buf + o;
        strcpy(buf + o, cols[k]);
        o += (int) strlen(cols[k]) + 1;
    }
    for (size_t i = 0; i < n; i++) {
        const ord_fit *f = &fits[i];
        char v[NC][64];
        const char *str[] = {f->est, f->src, f->q, f->surf, f->rho, f->samp, f->noise, f->sigma, f->pw};
        for (int k = 0; k < 9; k++)
            snprintf(v[k], sizeof v[k], "%s", str[k]);
        const double d[] = {f->x_hi, f->x_lo, f->rms, f->rms_se, f->med, f->med_se, (double) f->nseed,
                            f->med_seed_lo, f->med_seed_hi, f->med_seed_sd, f->rms_seed_lo, f->rms_seed_hi,
                            f->rms_seed_sd};
        size_t fitted = f->fitted_med > f->fitted_rms ? f->fitted_med : f->fitted_rms;
        snprintf(v[11], sizeof v[11], "%zu", f->sizes);
        snprintf(v[12], sizeof v[12], "%zu", fitted);
        snprintf(v[13], sizeof v[13], "%zu", f->dropped);
        for (int k = 0; k < 13; k++)
            snprintf(v[14 + k], sizeof v[14 + k], "%.17g", d[k]);
        for (int k = 0; k < NC; k++) {
            const char *val = k == 9 ? f->label : k == 10 ? f->seed : v[k];
            if (!(t.cell[i * NC + (size_t) k] = strdup(val))) {
                t.nrow = i + 1;
                free(fits);
                free_tab(&t);
                fail(c, "out of memory");
                return -1;
            }
        }
        t.nrow = i + 1;
    }
    free(fits);
    int k = add_tab(c, &t);
    if (k < 0)
        free_tab(&t);
    return k;
}

static int find_name(rctx *c, const char *name, size_t n)
{
    for (int i = c->nname - 1; i >= 0; i--)
        if (strlen(c->names[i].name) == n && strncmp(c->names[i].name, name, n) == 0)
            return c->names[i].tab;
    return -1;
}

static rvar *find_var(rctx *c, const char *name, size_t n)
{
    for (int i = c->nvar - 1; i >= 0; i--)
        if (strlen(c->vars[i].name) == n && strncmp(c->vars[i].name, name, n) == 0)
            return &c->vars[i];
    return NULL;
}

/* ---- expressions ------------------------------------------------------------- */

typedef struct {
    rctx *c;
    const char *p, *end;
} lex;

static void skip_ws(lex *L)
{
    while (L->p < L->end && isspace((unsigned char) *L->p))
        L->p++;
}

static int peek(lex *L, const char *tok)
{
    skip_ws(L);
    size_t n = strlen(tok);
    if ((size_t) (L->end - L->p) < n || strncmp(L->p, tok, n) != 0)
        return 0;
    if (isalpha((unsigned char) tok[0]) && L->p + n < L->end &&
        (isalnum((unsigned char) L->p[n]) || L->p[n] == '_'))
        return 0;
    return 1;
}

static int accept(lex *L, const char *tok)
{
    if (!peek(L, tok))
        return 0;
    L->p += strlen(tok);
    return 1;
}

static void expect(lex *L, const char *tok)
{
    if (!accept(L, tok))
        fail(L->c, "expected '%s' at '%.*s'", tok, (int) (L->end - L->p > 20 ? 20 : L->end - L->p), L->p);
}

static size_t ident(lex *L, const char **s)
{
    skip_ws(L);
    *s = L->p;
    while (L->p < L->end && (isalnum((unsigned char) *L->p) || *L->p == '_'))
        L->p++;
    return (size_t) (L->p - *s);
}

static rval num(double x)
{
    return (rval){1, x, NULL};
}

static rval str_val(rctx *c, const char *s)
{
    double x;
    if (parse_num(s, &x))
        return (rval){1, x, s};
    (void) c;
    return (rval){0, 0.0, s};
}

static rval expr(lex *L);

/* A selection: conditions on rows of table t. */
typedef struct {
    int col;
    int op;            /* 0 ==, 1 !=, 2 @min, 3 @max, 4 <, 5 <=, 6 >, 7 >= */
    rval v;
} cond;

typedef struct {
    cond k[24];
    int n;
    char text[300];
} sel;

static int parse_sel(lex *L, int t, sel *S)
{
    rctx *c = L->c;
    S->n = 0;
    S->text[0] = '\0';
    const char *start = L->p;
    if (!accept(L, "["))
        return 0;
    const rtab *T = &c->tabs[t];
    while (!c->err && !accept(L, "]")) {
        if (S->n)
            expect(L, ",");
        if (c->err)
            break;
        skip_ws(L);
        if (*L->p == '$') {  /* a loop variable: its by columns */
            L->p++;
            const char *nm;
            size_t nn = ident(L, &nm);
            rvar *v = find_var(c, nm, nn);
            if (!v || !v->is_row) {
                fail(c, "'$%.*s' is not a loop variable", (int) nn, nm);
                break;
            }
            for (int b = 0; b < v->nby && S->n < 24; b++) {
                const rtab *V = &c->tabs[v->tab];
                int k = tab_col(T, V->col[v->by[b]]);
                if (k < 0)   /* a by column the table lacks: no condition (a reference still needs one row) */
                    continue;
                S->k[S->n++] = (cond){k, 0, str_val(c, cellp(V, v->row, v->by[b]))};
            }
            continue;
        }
        const char *cn;
        size_t cl = ident(L, &cn);
        if (!cl) {
            fail(c, "expected a column name at '%.*s'", (int) (L->end - L->p > 20 ? 20 : L->end - L->p), L->p);
            break;
        }
        char col[64];
        snprintf(col, sizeof col, "%.*s", (int) cl, cn);
        int k = tab_col(T, col);
        if (k < 0) {
            fail(c, "%s has no column '%s'", T->path, col);
            break;
        }
        int op = accept(L, "!=") ? 1 : accept(L, "<=") ? 5 : accept(L, ">=") ? 7 : accept(L, "<") ? 4
               : accept(L, ">") ? 6 : (expect(L, "="), 0);
        if (c->err)
            break;
        if (S->n == 24) {
            fail(c, "too many conditions");
            break;
        }
        skip_ws(L);
        rval v = {0, 0.0, ""};
        if (op == 0 && accept(L, "@min"))
            op = 2;
        else if (op == 0 && accept(L, "@max"))
            op = 3;
        else if (*L->p == '$' || *L->p == '"' || *L->p == '(')
            v = expr(L);
        else {  /* a bare word up to ',' or ']' */
            const char *b = L->p;
            while (L->p < L->end && *L->p != ',' && *L->p != ']')
                L->p++;
            const char *e = L->p;
            while (e > b && isspace((unsigned char) e[-1]))
                e--;
            v = str_val(c, keep_str(c, b, (size_t) (e - b)));
        }
        S->k[S->n++] = (cond){k, op, v};
    }
    snprintf(S->text, sizeof S->text, "%.*s", (int) (L->p - start), start);
    return 1;
}

static int val_eq(rval a, const char *cell)
{
    double x;
    if (a.num && parse_num(cell, &x)) {
        if (isnan(a.x) || isnan(x))
            return isnan(a.x) && isnan(x);
        return a.x == x || fabs(a.x - x) <= 1e-9 * fmax(fabs(a.x), fabs(x));
    }
    return a.s ? strcmp(a.s, cell) == 0 : 0;
}

/* The rows of t matching S, into rows (malloc'd); returns the count. */
static size_t select_rows(rctx *c, int t, const sel *S, size_t **rows)
{
    const rtab *T = &c->tabs[t];
    size_t n = 0;
    *rows = malloc((T->nrow + 1) * sizeof **rows);
    if (!*rows) {
        fail(c, "out of memory");
        return 0;
    }
    for (size_t r = 0; r < T->nrow; r++) {
        int ok = 1;
        for (int i = 0; i < S->n && ok; i++) {
            int op = S->k[i].op;
            if (op == 2 || op == 3)
                continue;
            const char *cv = cellp(T, r, S->k[i].col);
            if (op >= 4) {   /* numeric order: a cell or value that is not a number never matches */
                double x;
                ok = S->k[i].v.num && parse_num(cv, &x) &&
                     (op == 4 ? x < S->k[i].v.x : op == 5 ? x <= S->k[i].v.x : op == 6 ? x > S->k[i].v.x
                                                                                     : x >= S->k[i].v.x);
                continue;
            }
            int eq = val_eq(S->k[i].v, cv);
            ok = op == 0 ? eq : !eq;
        }
        if (ok)
            (*rows)[n++] = r;
    }
    for (int i = 0; i < S->n; i++) {  /* @min / @max, in the order written */
        if ((S->k[i].op != 2 && S->k[i].op != 3) || !n)
            continue;
        double best = (double) NAN;
        for (size_t j = 0; j < n; j++) {
            double x;
            if (parse_num(cellp(T, (*rows)[j], S->k[i].col), &x) && !isnan(x) &&
                (isnan(best) || (S->k[i].op == 2 ? x < best : x > best)))
                best = x;
        }
        size_t m = 0;
        for (size_t j = 0; j < n; j++) {
            double x;
            if (parse_num(cellp(T, (*rows)[j], S->k[i].col), &x) && x == best)
                (*rows)[m++] = (*rows)[j];
        }
        n = m;
    }
    return n;
}

/* TABLE.COL[SEL] or TABLE[SEL]: table index, column (or -1 when want_col is 0). */
static int parse_tabref(lex *L, int want_col, int *col, sel *S, char *desc, size_t dcap)
{
    rctx *c = L->c;
    const char *start = L->p, *nm;
    size_t nn = ident(L, &nm);
    int t = find_name(c, nm, nn);
    if (t < 0) {
        fail(c, "no table named '%.*s' in this section (declare it with '%% table')", (int) nn, nm);
        return -1;
    }
    *col = -1;
    if (want_col) {
        expect(L, ".");
        const char *cn;
        size_t cl = ident(L, &cn);
        char cname[64];
        snprintf(cname, sizeof cname, "%.*s", (int) cl, cn);
        if (!c->err && (*col = tab_col(&c->tabs[t], cname)) < 0) {
            fail(c, "%s has no column '%s'", c->tabs[t].path, cname);
            return -1;
        }
    }
    if (c->err)
        return -1;
    if (!parse_sel(L, t, S))
        S->n = 0;
    snprintf(desc, dcap, "%.*s", (int) (L->p - start), start);
    return c->err ? -1 : t;
}

static rval ref_value(lex *L)
{
    rctx *c = L->c;
    int col;
    sel S;
    char desc[400];
    int t = parse_tabref(L, 1, &col, &S, desc, sizeof desc);
    if (t < 0)
        return num((double) NAN);
    size_t *rows, n = select_rows(c, t, &S, &rows);
    rval v = num((double) NAN);
    if (c->err) {
    } else if (n == 0)
        fail(c, "no row of %s matches %s", c->tabs[t].path, S.n ? S.text : "(no selection)");
    else if (n > 1)
        fail(c, "%zu rows of %s match %s; a reference needs exactly one", n, c->tabs[t].path,
             S.n ? S.text : "(no selection)");
    else
        v = str_val(c, cellp(&c->tabs[t], rows[0], col));
    free(rows);
    return v;
}

/* Aggregates over TABLE.COL[SEL] (or TABLE[SEL] for count/has). */
static rval aggregate(lex *L, const char *fn)
{
    rctx *c = L->c;
    int want_col = strcmp(fn, "count") != 0 && strcmp(fn, "has") != 0 && strcmp(fn, "pooled") != 0 &&
                   strcmp(fn, "prov") != 0;
    int col;
    sel S;
    char desc[400];
    int t = parse_tabref(L, want_col, &col, &S, desc, sizeof desc);
    if (t < 0)
        return num((double) NAN);
    const rtab *T = &c->tabs[t];
    if (strcmp(fn, "prov") == 0)
        return (rval){0, 0.0, T->prov ? T->prov : "not recorded in the table"};
    if (strcmp(fn, "pooled") == 0) {   /* "all" when the table has pooled rows, else the first seed */
        int k = tab_col(T, "seed");
        if (k < 0) {
            fail(c, "%s has no column 'seed'", T->path);
            return num((double) NAN);
        }
        for (size_t r = 0; r < T->nrow; r++)
            if (strcmp(cellp(T, r, k), "all") == 0)
                return str_val(c, "all");
        if (!T->nrow) {
            fail(c, "%s has no rows", T->path);
            return num((double) NAN);
        }
        return str_val(c, cellp(T, 0, k));
    }
    size_t *rows, n = select_rows(c, t, &S, &rows);
    rval out = num((double) NAN);
    if (c->err) {
        free(rows);
        return out;
    }
    if (strcmp(fn, "count") == 0 || strcmp(fn, "has") == 0) {
        free(rows);
        return num(strcmp(fn, "has") == 0 ? (double) (n > 0) : (double) n);
    }
    if (strcmp(fn, "first") == 0) {   /* the first matching row: for columns equal on all of them */
        if (!n)
            fail(c, "first(%s): no row of %s matches", desc, T->path);
        else
            out = str_val(c, cellp(T, rows[0], col));
        free(rows);
        return out;
    }
    if (strcmp(fn, "distinct") == 0 || strcmp(fn, "list") == 0) {   /* distinct values, in the order met */
        char *buf = NULL;
        size_t len = 0, nd = 0;
        FILE *m = open_memstream(&buf, &len);
        for (size_t j = 0; m && j < n; j++) {
            const char *v = cellp(T, rows[j], col);
            int seen = 0;
            for (size_t q = 0; q < j && !seen; q++)
                seen = strcmp(cellp(T, rows[q], col), v) == 0;
            if (!seen)
                fprintf(m, "%s%s", nd++ ? ", " : "", v);
        }
        if (m)
            fclose(m);
        out = strcmp(fn, "distinct") == 0 ? num((double) nd) : (rval){0, 0.0, buf ? keep_str(c, buf, len) : ""};
        free(buf);
        free(rows);
        return out;
    }
    int key = -1;
    rval ref = num((double) NAN);
    if (strcmp(fn, "argmax") == 0 || strcmp(fn, "argmin") == 0) {
        expect(L, ",");
        const char *kn;
        size_t kl = ident(L, &kn);
        char kname[64];
        snprintf(kname, sizeof kname, "%.*s", (int) kl, kn);
        if (!c->err && (key = tab_col(T, kname)) < 0)
            fail(c, "%s has no column '%s'", T->path, kname);
    } else if (strcmp(fn, "rank") == 0) {
        expect(L, ",");
        ref = expr(L);
    }
    if (c->err) {
        free(rows);
        return out;
    }
    if (n == 0) {
        fail(c, "%s(%s): no row of %s matches", fn, desc, T->path);
        free(rows);
        return out;
    }
    int hi = strcmp(fn, "maxof") == 0 || strcmp(fn, "argmax") == 0;
    double best = (double) NAN, nbig = 0;
    size_t at = 0, nnum = 0;
    for (size_t j = 0; j < n; j++) {
        double x;
        if (!parse_num(cellp(T, rows[j], col), &x) || isnan(x))
            continue;
        nnum++;
        if (isnan(best) || (hi ? x > best : x < best)) {
            best = x;
            at = rows[j];
        }
        if (ref.num && x > ref.x)
            nbig++;
    }
    if (!nnum)
        fail(c, "%s(%s): no finite number among %zu rows", fn, desc, n);
    else if (strcmp(fn, "rank") == 0)
        out = ref.num ? num(nbig + 1) : (fail(c, "rank(%s, ...): the value is not a number", desc), out);
    else if (key >= 0)
        out = str_val(c, cellp(T, at, key));
    else
        out = num(best);
    free(rows);
    return out;
}

static rval primary(lex *L)
{
    rctx *c = L->c;
    skip_ws(L);
    if (c->err || L->p >= L->end) {
        fail(c, "expression ends too early");
        return num((double) NAN);
    }
    if (accept(L, "(")) {
        rval v = expr(L);
        expect(L, ")");
        return v;
    }
    if (*L->p == '"') {
        const char *b = ++L->p;
        while (L->p < L->end && *L->p != '"')
            L->p++;
        if (L->p >= L->end) {
            fail(c, "unterminated string");
            return num((double) NAN);
        }
        const char *s = keep_str(c, b, (size_t) (L->p - b));
        L->p++;
        return (rval){0, 0.0, s ? s : ""};
    }
    if (isdigit((unsigned char) *L->p) || *L->p == '.') {
        char *end;
        double x = strtod(L->p, &end);
        L->p = end;
        return num(x);
    }
    if (*L->p == '$') {
        L->p++;
        const char *nm;
        size_t nn = ident(L, &nm);
        rvar *v = find_var(c, nm, nn);
        if (!v) {
            fail(c, "no variable '$%.*s'", (int) nn, nm);
            return num((double) NAN);
        }
        if (v->is_row) {
            expect(L, ".");
            const char *cn;
            size_t cl = ident(L, &cn);
            char cname[64];
            snprintf(cname, sizeof cname, "%.*s", (int) cl, cn);
            int k = c->err ? -1 : tab_col(&c->tabs[v->tab], cname);
            if (!c->err && k < 0)
                fail(c, "%s has no column '%s' (via $%s)", c->tabs[v->tab].path, cname, v->name);
            return c->err ? num((double) NAN) : str_val(c, cellp(&c->tabs[v->tab], v->row, k));
        }
        return v->num ? (rval){1, v->x, v->s} : (rval){0, 0.0, v->s};
    }
    const char *save = L->p, *nm;
    size_t nn = ident(L, &nm);
    if (!nn) {
        fail(c, "unexpected '%.*s'", (int) (L->end - L->p > 20 ? 20 : L->end - L->p), L->p);
        return num((double) NAN);
    }
    char fn[32];
    snprintf(fn, sizeof fn, "%.*s", (int) nn, nm);
    if (accept(L, "(")) {
        static const char *const agg[] = {"count", "has", "maxof", "minof", "argmax", "argmin", "rank",
                                          "pooled", "prov", "first", "distinct", "list", NULL};
        for (int i = 0; agg[i]; i++)
            if (strcmp(fn, agg[i]) == 0) {
                rval v;
                if (strcmp(fn, "prov") == 0 && peek(L, ")")) {
                    char line[512];
                    prov_line(line, sizeof line);
                    v = (rval){0, 0.0, keep_str(c, line, strlen(line))};
                } else
                    v = aggregate(L, fn);
                expect(L, ")");
                return v;
            }
        rval a = expr(L), b = num((double) NAN);
        int two = strcmp(fn, "min") == 0 || strcmp(fn, "max") == 0;
        if (two) {
            expect(L, ",");
            b = expr(L);
        }
        expect(L, ")");
        if (c->err)
            return num((double) NAN);
        if (!a.num || (two && !b.num)) {
            fail(c, "%s() of a value that is not a number", fn);
            return num((double) NAN);
        }
        if (strcmp(fn, "abs") == 0)
            return num(fabs(a.x));
        if (strcmp(fn, "log10") == 0)
            return num(log10(a.x));
        if (strcmp(fn, "round") == 0)
            return num(round(a.x));
        if (strcmp(fn, "finite") == 0)
            return num(isfinite(a.x) ? 1.0 : 0.0);
        if (strcmp(fn, "min") == 0)
            return num(fmin(a.x, b.x));
        if (strcmp(fn, "max") == 0)
            return num(fmax(a.x, b.x));
        fail(c, "unknown function '%s'", fn);
        return num((double) NAN);
    }
    L->p = save;
    return ref_value(L);
}

static rval unary(lex *L)
{
    if (accept(L, "-")) {
        rval v = unary(L);
        if (!v.num)
            fail(L->c, "'-' of a value that is not a number");
        return num(-v.x);
    }
    return primary(L);
}

static rval arith(lex *L, rval a, char op, rval b)
{
    if (!a.num || !b.num) {
        fail(L->c, "'%c' of a value that is not a number ('%s')", op, !a.num ? a.s : b.s);
        return num((double) NAN);
    }
    return num(op == '+' ? a.x + b.x : op == '-' ? a.x - b.x : op == '*' ? a.x * b.x : a.x / b.x);
}

static rval mul(lex *L)
{
    rval a = unary(L);
    for (;;) {
        if (accept(L, "*"))
            a = arith(L, a, '*', unary(L));
        else if (accept(L, "/"))
            a = arith(L, a, '/', unary(L));
        else
            return a;
    }
}

static rval add(lex *L)
{
    rval a = mul(L);
    for (;;) {
        if (accept(L, "+"))
            a = arith(L, a, '+', mul(L));
        else if (peek(L, "-")) {
            L->p++;
            a = arith(L, a, '-', mul(L));
        } else
            return a;
    }
}

static rval cmp(lex *L)
{
    rval a = add(L);
    static const char *const ops[] = {"<=", ">=", "==", "!=", "<", ">", NULL};
    for (int i = 0; ops[i]; i++)
        if (accept(L, ops[i])) {
            rval b = add(L);
            if (L->c->err)
                return num((double) NAN);
            const char *o = ops[i];
            if (a.num && b.num) {   /* NaN compares false, except != */
                double x = a.x, y = b.x;
                int r = o[0] == '<' ? (o[1] ? x <= y : x < y)
                      : o[0] == '>' ? (o[1] ? x >= y : x > y)
                      : o[0] == '=' ? x == y : !(x == y);
                return num(r);
            }
            if (o[0] == '=' || o[0] == '!') {
                int eq = a.s && b.s && strcmp(a.s, b.s) == 0;
                return num(o[0] == '=' ? eq : !eq);
            }
            fail(L->c, "'%s' between values that are not both numbers", o);
            return num((double) NAN);
        }
    return a;
}

static int truth(lex *L, rval v)
{
    if (!v.num) {
        fail(L->c, "a condition of text '%s' (not a number)", v.s ? v.s : "");
        return 0;
    }
    return v.x != 0.0 && !isnan(v.x);
}

static rval not_(lex *L)
{
    if (accept(L, "not"))
        return num(!truth(L, not_(L)));
    return cmp(L);
}

static rval and_(lex *L)
{
    rval a = not_(L);
    while (accept(L, "and")) {
        rval b = not_(L);   /* both sides are evaluated: a missing value is an error either way */
        a = num(truth(L, a) && truth(L, b));
    }
    return a;
}

static rval expr(lex *L)
{
    rval a = and_(L);
    while (accept(L, "or")) {
        rval b = and_(L);
        a = num(truth(L, a) || truth(L, b));
    }
    return a;
}

/* Evaluate text[0..n) completely. */
static rval eval(rctx *c, const char *text, size_t n)
{
    lex L = {c, text, text + n};
    rval v = expr(&L);
    skip_ws(&L);
    if (!c->err && L.p < L.end)
        fail(c, "unexpected '%.*s' after the expression", (int) (L.end - L.p), L.p);
    return v;
}

static void format(FILE *out, rval v, const char *fmt, size_t fl, rctx *c)
{
    if (!v.num) {
        fputs(v.s ? v.s : "", out);
        return;
    }
    if (!isfinite(v.x)) {
        fputs("-", out);
        return;
    }
    char f[16];
    snprintf(f, sizeof f, "%.*s", (int) fl, fmt);
    if (!fl) {   /* a cell written as an integer, or a computed integral value */
        int integral = v.s ? v.s[strspn(v.s, "-0123456789")] == '\0' : v.x == floor(v.x) && fabs(v.x) < 1e9;
        if (integral)
            fprintf(out, "%.0f", v.x);
        else
            fprintf(out, "%.3g", v.x);
        return;
    }
    if (strcmp(f, "int") == 0) {
        fprintf(out, "%.0f", v.x);
        return;
    }
    int prec;
    char conv, extra;
    if (sscanf(f, ".%d%c%c", &prec, &conv, &extra) == 2 && prec >= 0 && prec <= 17 &&
        (conv == 'g' || conv == 'f' || conv == 'e')) {
        char pf[16];
        snprintf(pf, sizeof pf, "%%.%d%c", prec, conv);
        fprintf(out, pf, v.x);
        return;
    }
    fail(c, "unknown format '%s' (use .Ng, .Nf, .Ne or int)", f);
}

/* Copy a text line with its placeholders filled. */
static int fill_line(rctx *c, const char *line, FILE *out)
{
    const char *p = line;
    for (;;) {
        const char *o = strstr(p, "{{");
        if (!o) {
            fputs(p, out);
            break;
        }
        fwrite(p, 1, (size_t) (o - p), out);
        const char *e = strstr(o + 2, "}}");
        if (!e)
            HX_ERROR(HX_EINVAL, "report: %s:%d: '{{' without '}}'", c->file, c->line);
        const char *bar = NULL;
        for (const char *q = o + 2, *s = NULL; q < e; q++) {   /* the last '|' outside a string */
            if (*q == '"')
                s = s ? NULL : q;
            else if (*q == '|' && !s)
                bar = q;
        }
        const char *xe = bar ? bar : e;
        rval v = eval(c, o + 2, (size_t) (xe - o - 2));
        const char *fs = bar ? bar + 1 : e;
        while (fs < e && isspace((unsigned char) *fs))
            fs++;
        const char *fe = e;
        while (fe > fs && isspace((unsigned char) fe[-1]))
            fe--;
        if (!c->err)
            format(out, v, fs, (size_t) (fe - fs), c);
        if (c->err)
            HX_ERROR(HX_EINVAL, "report: %s:%d: %.*s: %s", c->file, c->line, (int) (e + 2 - o), o, c->msg);
        p = e + 2;
    }
    return HX_OK;
}

/* ---- directives -------------------------------------------------------------- */

typedef struct {
    char **l;          /* lines, without newline */
    int n;
} lines;

static int is_dir(const char *s, const char *word)
{
    if (s[0] != '%' || s[1] == '%')
        return 0;
    s++;
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(word);
    return strncmp(s, word, n) == 0 && (s[n] == '\0' || isspace((unsigned char) s[n]));
}

static const char *dir_arg(const char *s, const char *word)
{
    s++;
    while (*s == ' ' || *s == '\t')
        s++;
    s += strlen(word);
    while (*s == ' ' || *s == '\t')
        s++;
    return s;
}

/* The line that closes the block opened at line a (endif / endfor), skipping nested
 * blocks; -1 if none.                                                           */
static int block_end(const lines *L, int a, int b, const char *open, const char *close)
{
    int depth = 0;
    for (int i = a + 1; i < b; i++) {
        if (is_dir(L->l[i], open))
            depth++;
        else if (is_dir(L->l[i], close)) {
            if (!depth)
                return i;
            depth--;
        }
    }
    return -1;
}

static int run_lines(rctx *c, const lines *L, int a, int b, FILE *out);

static int err_at(rctx *c, int line, const char *what)
{
    HX_ERROR(HX_EINVAL, "report: %s:%d: %s: %s", c->file, line, what, c->msg);
}

static int bind_name(rctx *c, const char *name, size_t n, int tab)
{
    if (c->nname == 64)
        HX_ERROR(HX_EINVAL, "report: %s:%d: too many tables in one section", c->file, c->line);
    snprintf(c->names[c->nname].name, sizeof c->names[c->nname].name, "%.*s", (int) n, name);
    c->names[c->nname++].tab = tab;
    return HX_OK;
}

static int do_table(rctx *c, const char *arg, int optional, int line)
{
    char name[64], file[512];
    if (sscanf(arg, "%63s %511s", name, file) != 2)
        HX_ERROR(HX_EINVAL, "report: %s:%d: usage: %% %s NAME FILE", c->file, line, optional ? "optional" : "table");
    int t = load_table(c, file);
    if (t == -2) {
        if (optional) {
            c->skip = 1;
            return HX_OK;
        }
        HX_ERROR(HX_EINVAL, "report: %s:%d: table %s/%s not found (run 'make reproduce')", c->file, line,
                 c->results, file);
    }
    if (t < 0)
        return err_at(c, line, file);
    return bind_name(c, name, strlen(name), t);
}

static int do_orders(rctx *c, const char *arg, int line)
{
    char name[64], src[64], x[64] = "h";
    if (sscanf(arg, "%63s %63s %63s", name, src, x) < 2)
        HX_ERROR(HX_EINVAL, "report: %s:%d: usage: %% orders NAME TABLE [COLUMN]", c->file, line);
    int s = find_name(c, src, strlen(src));
    if (s < 0)
        HX_ERROR(HX_EINVAL, "report: %s:%d: no table named '%s' in this section", c->file, line, src);
    int t = orders_table(c, s, x);
    if (t < 0)
        return err_at(c, line, arg);
    return bind_name(c, name, strlen(name), t);
}

static int set_var(rctx *c, const rvar *v)
{
    for (int i = c->nvar - 1; i >= 0; i--)
        if (strcmp(c->vars[i].name, v->name) == 0) {
            c->vars[i] = *v;
            return HX_OK;
        }
    if (c->nvar == 64)
        HX_ERROR(HX_EINVAL, "report: %s:%d: too many variables", c->file, c->line);
    c->vars[c->nvar++] = *v;
    return HX_OK;
}

static int do_let(rctx *c, const char *arg, int line)
{
    const char *eq = strchr(arg, '=');
    const char *nm = arg + (*arg == '$');
    size_t nn = 0;
    while (isalnum((unsigned char) nm[nn]) || nm[nn] == '_')
        nn++;
    if (!eq || !nn || nn >= 64)
        HX_ERROR(HX_EINVAL, "report: %s:%d: usage: %% let NAME = EXPR", c->file, line);
    rval v = eval(c, eq + 1, strlen(eq + 1));
    if (c->err)
        return err_at(c, line, arg);
    rvar r = {0};
    snprintf(r.name, sizeof r.name, "%.*s", (int) nn, nm);
    r.num = v.num;
    r.x = v.x;
    r.s = (char *) v.s;
    return set_var(c, &r);
}

static int do_for(rctx *c, const lines *L, int i, int end, FILE *out)
{
    const char *arg = dir_arg(L->l[i], "for");
    const char *nm = arg + (*arg == '$');
    size_t nn = 0;
    while (isalnum((unsigned char) nm[nn]) || nm[nn] == '_')
        nn++;
    const char *in = nm + nn;
    while (*in == ' ')
        in++;
    if (!nn || nn >= 64 || strncmp(in, "in ", 3) != 0)
        HX_ERROR(HX_EINVAL, "report: %s:%d: usage: %% for VAR in TABLE[SEL] by COL,...", c->file, i + 1);
    const char *spec = in + 3, *by = strstr(spec, " by ");
    size_t sl = by ? (size_t) (by - spec) : strlen(spec);
    lex X = {c, spec, spec + sl};
    int col;
    sel S;
    char desc[400];
    int t = parse_tabref(&X, 0, &col, &S, desc, sizeof desc);
    skip_ws(&X);
    if (!c->err && X.p < X.end)
        fail(c, "unexpected '%.*s'", (int) (X.end - X.p), X.p);
    if (c->err)
        return err_at(c, i + 1, spec);
    const rtab *T = &c->tabs[t];
    rvar v = {0};
    snprintf(v.name, sizeof v.name, "%.*s", (int) nn, nm);
    v.is_row = 1;
    v.tab = t;
    if (by) {
        const char *p = by + 4;
        while (*p) {
            while (*p == ' ' || *p == ',')
                p++;
            size_t k = strcspn(p, " ,");
            if (!k)
                break;
            char cn[64];
            snprintf(cn, sizeof cn, "%.*s", (int) k, p);
            int ci = tab_col(T, cn);
            if (ci < 0)
                HX_ERROR(HX_EINVAL, "report: %s:%d: %s has no column '%s'", c->file, i + 1, T->path, cn);
            if (v.nby == 16)
                HX_ERROR(HX_EINVAL, "report: %s:%d: too many by columns", c->file, i + 1);
            v.by[v.nby++] = ci;
            p += k;
        }
    }
    size_t *rows, n = select_rows(c, t, &S, &rows);
    if (c->err)
        return err_at(c, i + 1, spec);
    int rc = HX_OK;
    int nv0 = c->nvar;
    for (size_t j = 0; j < n && !rc; j++) {
        int seen = 0;   /* a group already met earlier */
        for (size_t q = 0; q < j && !seen && v.nby; q++) {
            int same = 1;
            for (int b = 0; b < v.nby && same; b++)
                same = strcmp(cellp(T, rows[q], v.by[b]), cellp(T, rows[j], v.by[b])) == 0;
            seen = same;
        }
        if (seen)
            continue;
        v.row = rows[j];
        if ((rc = set_var(c, &v)))
            break;
        rc = run_lines(c, L, i + 1, end, out);
        if (c->skip)
            break;
    }
    c->nvar = nv0 < c->nvar ? nv0 : c->nvar;
    free(rows);
    return rc;
}

static int do_if(rctx *c, const lines *L, int i, int end, FILE *out)
{
    /* branches: the if line and every elif / else at depth 0 up to end */
    int start = i, depth = 0, taken = 0, rc = HX_OK;
    for (int j = i + 1; j <= end && !rc; j++) {
        const char *s = j < end ? L->l[j] : NULL;
        if (s && is_dir(s, "if")) {
            depth++;
            continue;
        }
        if (s && is_dir(s, "endif")) {
            depth--;
            continue;
        }
        int boundary = j == end || (!depth && s && (is_dir(s, "elif") || is_dir(s, "else")));
        if (!boundary)
            continue;
        /* the branch start..j */
        const char *h = L->l[start];
        int holds;
        if (is_dir(h, "else"))
            holds = 1;
        else {
            const char *e = is_dir(h, "if") ? dir_arg(h, "if") : dir_arg(h, "elif");
            lex X = {c, e, e + strlen(e)};
            c->line = start + 1;
            rval v = expr(&X);
            skip_ws(&X);
            if (!c->err && X.p < X.end)
                fail(c, "unexpected '%.*s' after the condition", (int) (X.end - X.p), X.p);
            holds = c->err ? 0 : truth(&X, v);
            if (c->err)
                return err_at(c, start + 1, e);
        }
        if (holds && !taken) {
            taken = 1;
            rc = run_lines(c, L, start + 1, j, out);
        }
        start = j;
    }
    return rc;
}

static int run_lines(rctx *c, const lines *L, int a, int b, FILE *out)
{
    for (int i = a; i < b && !c->skip; i++) {
        const char *s = L->l[i];
        c->line = i + 1;
        c->err = 0;
        int rc = HX_OK;
        if (s[0] != '%') {
            rc = fill_line(c, s, out);
            fputc('\n', out);
        } else if (s[1] == '%') {
            continue;
        } else if (is_dir(s, "table") || is_dir(s, "optional")) {
            int opt = is_dir(s, "optional");
            rc = do_table(c, dir_arg(s, opt ? "optional" : "table"), opt, i + 1);
        } else if (is_dir(s, "orders")) {
            rc = do_orders(c, dir_arg(s, "orders"), i + 1);
        } else if (is_dir(s, "let")) {
            rc = do_let(c, dir_arg(s, "let"), i + 1);
        } else if (is_dir(s, "if")) {
            int e = block_end(L, i, b, "if", "endif");
            if (e < 0)
                HX_ERROR(HX_EINVAL, "report: %s:%d: '%% if' without '%% endif'", c->file, i + 1);
            rc = do_if(c, L, i, e, out);
            i = e;
        } else if (is_dir(s, "for")) {
            int e = block_end(L, i, b, "for", "endfor");
            if (e < 0)
                HX_ERROR(HX_EINVAL, "report: %s:%d: '%% for' without '%% endfor'", c->file, i + 1);
            rc = do_for(c, L, i, e, out);
            i = e;
        } else {
            HX_ERROR(HX_EINVAL, "report: %s:%d: unknown directive '%s' (table optional orders let if elif "
                     "else endif for endfor, or %%%% for a comment)", c->file, i + 1, s);
        }
        if (rc)
            return rc;
    }
    return HX_OK;
}

/* ---- sections ---------------------------------------------------------------- */

static void ctx_free(rctx *c)
{
    for (int i = 0; i < c->ntab; i++)
        free_tab(&c->tabs[i]);
    free(c->tabs);
    for (size_t i = 0; i < c->narena; i++)
        free(c->arena[i]);
    free(c->arena);
}

static int fill_section(rctx *c, const char *name, const char *text, FILE *out, int *skipped)
{
    char *copy = strdup(text);
    lines L = {NULL, 0};
    int cap = 0;
    if (!copy)
        HX_ERROR(HX_ENOMEM, "report: out of memory");
    for (char *p = copy; *p;) {
        if (L.n == cap) {
            cap = cap ? 2 * cap : 256;
            char **nl = realloc(L.l, (size_t) cap * sizeof *nl);
            if (!nl) {
                free(L.l);
                free(copy);
                HX_ERROR(HX_ENOMEM, "report: out of memory");
            }
            L.l = nl;
        }
        L.l[L.n++] = p;
        char *nlp = strchr(p, '\n');
        if (!nlp)
            break;
        *nlp = '\0';
        p = nlp + 1;
    }
    c->file = name;
    c->nname = 0;
    c->nvar = 0;
    c->skip = 0;
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    int rc = mem ? run_lines(c, &L, 0, L.n, mem) : HX_ENOMEM;
    if (mem && fclose(mem) != 0 && !rc)
        rc = HX_ENOMEM;
    if (!rc && !c->skip)
        fwrite(buf, 1, len, out);
    if (skipped)
        *skipped = !rc && c->skip;
    free(buf);
    free(L.l);
    free(copy);
    return rc;
}

int report_fill_text(const char *name, const char *text, const char *results, FILE *out, int *skipped)
{
    rctx c = {0};
    c.results = results;
    int rc = fill_section(&c, name, text, out, skipped);
    ctx_free(&c);
    return rc;
}

static char *read_all(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    char *buf = NULL;
    size_t len = 0, cap = 0, n;
    char chunk[8192];
    while ((n = fread(chunk, 1, sizeof chunk, fp)) > 0) {
        if (len + n + 1 > cap) {
            cap = 2 * (len + n + 1);
            char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(fp);
                return NULL;
            }
            buf = nb;
        }
        memcpy(buf + len, chunk, n);
        len += n;
    }
    fclose(fp);
    if (!buf)
        buf = calloc(1, 1);
    else
        buf[len] = '\0';
    return buf;
}

int report_fill_dir(const char *dir, const char *results, FILE *out, int *nsec, int *nskip)
{
    char pat[OUT_PATH_MAX];
    snprintf(pat, sizeof pat, "%s/*.md.in", dir);
    glob_t g;
    int gr = glob(pat, 0, NULL, &g);   /* sorted by name */
    if (gr != 0) {
        globfree(&g);
        HX_ERROR(HX_EINVAL, "report: no templates %s", pat);
    }
    rctx c = {0};
    c.results = results;
    int rc = HX_OK, ns = 0, nk = 0;
    for (size_t i = 0; i < g.gl_pathc && !rc; i++) {
        char *text = read_all(g.gl_pathv[i]);
        if (!text) {
            HX_REPORT(HX_EIO, "report: cannot read %s: %s", g.gl_pathv[i], strerror(errno));
            rc = HX_EIO;
            break;
        }
        int sk = 0;
        if (ns + nk)
            fputc('\n', out);
        rc = fill_section(&c, g.gl_pathv[i], text, out, &sk);
        free(text);
        ns += !rc && !sk;
        nk += !rc && sk;
    }
    globfree(&g);
    ctx_free(&c);
    if (nsec)
        *nsec = ns;
    if (nskip)
        *nskip = nk;
    return rc;
}

/* ---- the command ------------------------------------------------------------- */

static const char report_help[] =
    "usage: harness report [--templates DIR] [--results DIR] [-o FILE]\n"
    "Fill the report templates DIR/*.md.in (default scripts/report), in name order,\n"
    "from the tables under --results (default results) into FILE (default\n"
    "results/REPORT.md; - for standard output).  Every placeholder must resolve: a\n"
    "missing table, column or row is one error naming the template line and the\n"
    "placeholder, and no file is written.  The template language:\n"
    "scripts/report/README.md.\n";

int cmd_report(int argc, char **argv)
{
    const char *dir = "scripts/report", *results = "results", *output = "results/REPORT.md";
    for (int a = 1; a < argc; a++) {
        const char *o = argv[a];
        if (strcmp(o, "--help") == 0 || strcmp(o, "-h") == 0) {
            fputs(report_help, stdout);
            return out_stdout_check("report") ? 1 : 0;
        }
        const char **dst = strcmp(o, "--templates") == 0 ? &dir
                         : strcmp(o, "--results") == 0 ? &results
                         : strcmp(o, "-o") == 0 || strcmp(o, "--output") == 0 ? &output : NULL;
        if (!dst) {
            HX_REPORT(HX_EINVAL, "report: unknown %s '%s'; see 'harness report --help'",
                      o[0] == '-' ? "option" : "argument", o);
            return 2;
        }
        if (a + 1 >= argc) {
            HX_REPORT(HX_EINVAL, "report: option '%s' needs a value; see 'harness report --help'", o);
            return 2;
        }
        *dst = argv[++a];
    }
    out_file of;
    if (out_open(&of, output))
        return 1;
    int ns = 0, nk = 0;
    if (report_fill_dir(dir, results, of.fp, &ns, &nk)) {
        out_abort(&of);
        return 1;
    }
    if (out_commit(&of))
        return 1;
    if (strcmp(output, "-") != 0)
        fprintf(stderr, "report: %s (%d sections, %d skipped: their tables do not exist)\n", output, ns, nk);
    return 0;
}
