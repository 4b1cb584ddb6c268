/* cmd_eval.c: the "eval" subcommand (estimators on a mesh file).
 *
 *   harness eval --mesh FILE --estimators SPEC[,SPEC...] [--normals exact|NAME]
 *                [--no-weld] [--ascii] [--quiet] -o OUT.ply [--tsv OUT.tsv]
 *     reads a PLY/OFF/OBJ mesh and prints one survey line (meshio_survey: interior,
 *     boundary, non-manifold and isolated = unreferenced vertices, interior vertices
 *     of valence < 3, zero-area faces and their vertices, duplicate positions).
 *     Vertices at identical positions (STL-derived "soups", where every triangle has
 *     its own corners and every vertex is a boundary vertex) are welded by default
 *     (meshio_weld: "welded N duplicate vertices, dropped M degenerate faces", then
 *     the survey of the welded mesh); --no-weld keeps the mesh as read.  A weld that
 *     makes an edge non-manifold is refused (exit 1, message naming the edge).  All
 *     outputs then refer to the welded vertices, numbered in the order of their first
 *     occurrence in the file; "input_vertex" is that first occurrence's index in the
 *     file (= the vertex's own index when nothing was welded).
 *     It runs the estimators and writes x y z, "flags" (vflag), "input_vertex",
 *     the file's nx ny nz if it had them (those of each first occurrence), and
 *     per-vertex results named
 *     PREFIX_Q, where PREFIX is the estimator name, or NAME_SOURCE when the normal
 *     comes from a normal estimator ("tangent@normal_max" -> tangent_normal_max_H),
 *     and Q is nx ny nz (normal kind), H (mean), K (gauss), or H K k1 k2 d1x d1y d1z
 *     (tensor).  The TSV has the header "vertex input_vertex x y z flags PREFIX_Q ..."
 *     and one row per (welded) vertex (%.17g, NaN as "nan"); vertex = the index in
 *     the output mesh.  "exact" normals are the file's nx ny nz
 *     (normalised); a file without them needs a normal estimator (@normal_max).
 * Outputs: -o and --tsv must be two different files, and neither may be the mesh
 * (same inode: refused before anything is computed, naming both).  They are
 * committed together (out_commit_all): both temporaries are written, checked and
 * synced before either is renamed, so a failure of one replaces neither.
 * Exit status: 0 success, 1 bad input (one error line), 2 usage error.
 *
 * The command is a sequence of steps, each a function: options (eval_options),
 * output checks (eval_check_paths), the mesh and its normals (eval_load), survey
 * and weld (eval_clean), the estimators (eval_run), the columns (eval_columns),
 * and the outputs (eval_write).                                                   */
#include "cmds.h"

#include "../estimators/estimator.h"
#include "hx.h"
#include "meshio.h"
#include "out.h"
#include "vec3.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EVAL_MAX 32
#define EVAL_COLS (5 + 10 * EVAL_MAX)

static const char eval_help[] =
    "usage: harness eval --mesh FILE --estimators SPEC[,SPEC...] [--normals exact|NAME]\n"
    "                    [--no-weld] [--ascii] [--quiet] -o OUT.ply [--tsv OUT.tsv]\n"
    "Run estimators on a PLY, OFF or OBJ triangle mesh and write the per-vertex results\n"
    "as PLY properties PREFIX_Q (PREFIX = estimator, or estimator_source for an estimated\n"
    "normal; Q = H, K, k1 k2 d1x d1y d1z, or nx ny nz) and optionally as TSV.  SPEC is\n"
    "name or name@source; --normals sets the source of specs without @ (default exact =\n"
    "the file's nx ny nz vertex properties; otherwise a normal estimator, e.g. normal_max).\n"
    "Vertices at identical positions (STL-style triangle soups) are welded first, and\n"
    "faces that collapse are dropped; --no-weld keeps the mesh as read (soup vertices\n"
    "are then boundary vertices, NaN for interior-only estimators).  The outputs refer\n"
    "to the welded vertices in the order of their first occurrence; the column\n"
    "input_vertex (PLY property and TSV) is that first occurrence's index in FILE.\n"
    "A survey line (stderr, not with --quiet) counts interior, boundary, non-manifold and\n"
    "isolated (unreferenced) vertices, interior vertices of valence < 3, zero-area\n"
    "faces (|e1 x e2| <= 1e-14 longest_edge^2) and duplicate positions.\n"
    "OUT.ply and OUT.tsv are written together (neither is replaced unless both are\n"
    "complete) and must differ from each other and from FILE.\n"
    "Estimators: 'harness list'.\n";

typedef struct {
    const char *mesh, *ests, *source, *output, *tsv;
    int ascii, quiet, no_weld;
} eval_args;

typedef struct {
    int nspec;
    est_spec spec[EVAL_MAX];
    char prefix[EVAL_MAX][EST_LABEL_MAX];
    est_out out[EVAL_MAX];
    double secs[EVAL_MAX];
    int ncache;                       /* normal fields from normal estimators */
    const char *cache_e[EVAL_MAX]; /* source labels */
    est_out cache[EVAL_MAX];
    double *n_file;                   /* the file's normals (normalised), or NULL */
    size_t bad_n;                     /* zero or non-finite normals in the file */
    double *flags;
    double *input;                    /* input_vertex of each output vertex */
    meshio_stats sv;
    /* columns of the outputs: flags, input_vertex, file normals, then results */
    int ncol, first_out;
    meshio_vprop col[EVAL_COLS];
    char cname[EVAL_COLS][128];
} eval_state;

static void eval_state_free(eval_state *st)
{
    for (int k = 0; k < st->nspec; k++)
        est_out_free(st->out + k);
    for (int k = 0; k < st->ncache; k++)
        est_out_free(st->cache + k);
    free(st->n_file);
    free(st->flags);
    free(st->input);
}

static int usage_error(const char *msg, const char *arg)
{
    HX_REPORT(HX_EINVAL, "eval: %s%s%s%s; see 'harness eval --help'", msg, arg ? " '" : "",
              arg ? arg : "", arg ? "'" : "");
    return 2;
}

/* ---- step 1: options and output paths ------------------------------------------- */

/* 0 to go on, else the exit status (--help printed: 0 via *done). */
static int eval_options(int argc, char **argv, eval_args *a, int *done)
{
    static const struct option opts[] = {
        {"mesh", required_argument, 0, 'm'},   {"estimators", required_argument, 0, 'e'},
        {"normals", required_argument, 0, 'n'}, {"output", required_argument, 0, 'o'},
        {"tsv", required_argument, 0, 't'},    {"ascii", no_argument, 0, 'a'},
        {"quiet", no_argument, 0, 'q'},        {"help", no_argument, 0, 'x'},
        {"no-weld", no_argument, 0, 'W'},      {0, 0, 0, 0}};
    memset(a, 0, sizeof *a);
    a->source = "exact";
    *done = 0;
    int c;
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:q", opts, NULL)) != -1) {
        switch (c) {
        case 'm': a->mesh = optarg; break;
        case 'e': a->ests = optarg; break;
        case 'n': a->source = optarg; break;
        case 'o': a->output = optarg; break;
        case 't': a->tsv = optarg; break;
        case 'a': a->ascii = 1; break;
        case 'q': a->quiet = 1; break;
        case 'W': a->no_weld = 1; break;
        case 'x': fputs(eval_help, stdout); *done = 1; return 0;
        case ':': return usage_error("missing value for", argv[optind - 1]);
        default: return usage_error("unknown option", argv[optind - 1]);
        }
    }
    if (optind < argc)
        return usage_error("unexpected argument", argv[optind]);
    if (!a->mesh)
        return usage_error("--mesh FILE is required", NULL);
    if (!a->ests)
        return usage_error("--estimators SPEC[,SPEC...] is required", NULL);
    if (!a->output)
        return usage_error("-o OUT.ply is required", NULL);
    return 0;
}

/* Two different outputs, neither of them the input mesh. */
static int eval_check_paths(const eval_args *a)
{
    if (out_refuse_input("eval", "-o", a->output, "--mesh", a->mesh) ||
        (a->tsv && out_refuse_input("eval", "--tsv", a->tsv, "--mesh", a->mesh)))
        return HX_EINVAL;
    if (a->tsv && strcmp(a->output, "-") == 0 && strcmp(a->tsv, "-") == 0)
        HX_ERROR(HX_EINVAL, "eval: -o - and --tsv - would both write to standard output; give "
                 "a file for one of them");
    if (a->tsv && out_same_file(a->output, a->tsv))
        HX_ERROR(HX_EINVAL, "eval: -o %s and --tsv %s name the same file; give two different "
                 "files", a->output, a->tsv);
    return HX_OK;
}

/* ---- step 2: estimators, the mesh, the file's normals ------------------------------ */

/* The list of normal estimators, for messages. */
static const char *normal_list(char *buf, size_t size, const char **first)
{
    buf[0] = '\0';
    *first = NULL;
    for (const estimator *const *e = est_registry; *e; e++) {
        if ((*e)->kind != EST_NORMAL || (*e)->needs_normal)
            continue;
        if (!*first)
            *first = (*e)->name;
        strncat(buf, *buf ? ", " : "", size - strlen(buf) - 1);
        strncat(buf, (*e)->name, size - strlen(buf) - 1);
    }
    if (!*first)
        snprintf(buf, size, "none registered");
    return buf;
}

/* Parse the specs (est_spec_list) and give each a unique output prefix: its label
 * with every character outside [a-z0-9_] written as '_' ("tangent@normal_max" ->
 * tangent_normal_max; with the exact normal, the name alone).                 */
static int eval_parse_specs(const char *text, const char *source, eval_state *st)
{
    if (est_spec_list("eval: --estimators", text, source, st->spec, NULL, EVAL_MAX, &st->nspec))
        return HX_EINVAL;
    for (int i = 0; i < st->nspec; i++) {
        const est_spec *sp = st->spec + i;
        char *pre = st->prefix[i];
        snprintf(pre, sizeof st->prefix[0], "%s", sp->normal ? sp->label : sp->name);
        for (char *p = pre; *p; p++)
            if (!((*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_'))
                *p = '_';
        for (int k = 0; k < i; k++)
            if (strcmp(st->prefix[k], pre) == 0)
                HX_ERROR(HX_EINVAL, "eval: estimators '%s' and '%s' would both write %s_*", st->spec[k].label,
                         sp->label, pre);
    }
    return HX_OK;
}

/* The file's normals, normalised; a zero or non-finite one gives NaN. */
static int eval_file_normals(eval_state *st, size_t nv, double *const nc[3])
{
    if (!(nc[0] && nc[1] && nc[2]))
        return HX_OK;
    if (!(st->n_file = hx_alloc(3 * nv, sizeof(double), "file normals")))
        return HX_ENOMEM;
    for (size_t i = 0; i < nv; i++) {
        vec3 n = v3(nc[0][i], nc[1][i], nc[2][i]);
        double len = v3_norm(n);
        if (!(len > 0.0) || !isfinite(len)) {
            st->bad_n++;
            v3_store(st->n_file + 3 * i, v3((double) NAN, (double) NAN, (double) NAN));
        } else {
            v3_store(st->n_file + 3 * i, v3_scale(n, 1.0 / len));
        }
    }
    return HX_OK;
}

/* Every spec that needs the file's normals has them. */
static int eval_need_normals(const eval_args *a, const eval_state *st)
{
    for (int k = 0; k < st->nspec; k++) {
        const est_spec *sp = st->spec + k;
        if (sp->e->needs_normal && !sp->normal && !st->n_file) {
            char list[512];
            const char *first;
            normal_list(list, sizeof list, &first);
            HX_ERROR(HX_EINVAL, "eval: %s needs a normal, and %s has no nx ny nz vertex "
                     "properties for 'exact'; choose a normal estimator, e.g. %s@%s or --normals "
                     "%s (normal estimators: %s)", sp->label, a->mesh, sp->e->name,
                     first ? first : "normal_max", first ? first : "normal_max", list);
        }
    }
    return HX_OK;
}

static int eval_load(const eval_args *a, eval_state *st, mesh **mp)
{
    const estimator *src_e;
    *mp = NULL;
    if (strcmp(a->source, "exact") != 0 && est_lookup(a->source, EST_NORMAL, &src_e))
        return HX_EINVAL;
    if (eval_parse_specs(a->ests, a->source, st))
        return HX_EINVAL;
    static const char *const nn[3] = {"nx", "ny", "nz"};
    double *nc[3];
    if (meshio_read_vprops(a->mesh, mp, 3, nn, nc))
        return HX_EINVAL;
    int rc = eval_file_normals(st, (*mp)->nv, nc);
    for (int k = 0; k < 3; k++)
        free(nc[k]);
    return rc ? rc : eval_need_normals(a, st);
}

/* ---- step 3: survey and weld ------------------------------------------------------ */

static void print_survey(const eval_args *a, const eval_state *st, const mesh *m)
{
    const meshio_stats *sv = &st->sv;
    fprintf(stderr, "eval: %s: %zu vertices, %zu faces: %zu interior, %zu boundary, "
            "%zu non-manifold, %zu isolated (in no face), %zu interior of valence < 3, "
            "%zu zero-area faces (%zu vertices), %zu duplicate positions%s; normals: %s\n",
            a->mesh, m->nv, m->nf, sv->interior, sv->boundary, sv->nonmanifold, sv->isolated,
            sv->low_valence, sv->zero_area, sv->zero_area_vertices, sv->duplicate,
            sv->duplicate && a->no_weld ? " (not welded: --no-weld)" : "",
            st->n_file ? "from the file" : "none in the file");
    if (st->bad_n)
        fprintf(stderr, "eval: %s: %zu zero or non-finite normals (their vertices get NaN)\n",
                a->mesh, st->bad_n);
}

/* Weld m; the input map and the file's normals follow the first occurrences. */
static int eval_weld(const eval_args *a, eval_state *st, mesh *m)
{
    size_t nv = m->nv, merged, dropped;
    int *first = hx_alloc(nv, sizeof(int), "weld map");
    int rc = first ? meshio_weld(m, a->mesh, first, &merged, &dropped) : HX_ENOMEM;
    if (!rc) {
        /* Welded vertex j is input vertex first[j] >= j: copy forward in place. */
        for (size_t j = 0; j < m->nv; j++) {
            st->input[j] = first[j];
            if (st->n_file)
                memmove(st->n_file + 3 * j, st->n_file + 3 * (size_t) first[j], 3 * sizeof(double));
        }
        rc = meshio_survey(m, &st->sv);
    }
    free(first);
    const meshio_stats *sv = &st->sv;
    if (!rc && !a->quiet)
        fprintf(stderr, "eval: %s: welded %zu duplicate vertices, dropped %zu degenerate "
                "faces: %zu vertices, %zu faces: %zu interior, %zu boundary, %zu non-manifold, "
                "%zu isolated, %zu interior of valence < 3, %zu zero-area faces (%zu vertices)\n",
                a->mesh, merged, dropped, m->nv, m->nf, sv->interior, sv->boundary,
                sv->nonmanifold, sv->isolated, sv->low_valence, sv->zero_area,
                sv->zero_area_vertices);
    return rc;
}

static int eval_clean(const eval_args *a, eval_state *st, mesh *m)
{
    int rc = meshio_survey(m, &st->sv);
    if (rc)
        return rc;
    if (!a->quiet)
        print_survey(a, st, m);
    if (!(st->input = hx_alloc(m->nv, sizeof(double), "input vertex numbers")))
        return HX_ENOMEM;
    if (st->sv.duplicate && !a->no_weld)
        return eval_weld(a, st, m);
    for (size_t i = 0; i < m->nv; i++)
        st->input[i] = (double) i;
    return HX_OK;
}

/* ---- step 4: the estimators ------------------------------------------------------- */

/* The normal field spec k runs with: NULL, the file's, or a cached estimate. */
static int eval_normals_for(eval_state *st, int k, const mesh *m, const double **n)
{
    const est_spec *sp = st->spec + k;
    *n = NULL;
    if (!sp->e->needs_normal)
        return HX_OK;
    if (!sp->normal) {
        *n = st->n_file;
        return HX_OK;
    }
    int c = 0;
    while (c < st->ncache && strcmp(st->cache_e[c], sp->source) != 0)
        c++;
    if (c == st->ncache) {
        double secs;
        st->cache_e[c] = sp->source;
        st->ncache++;
        if (est_run(sp->normal, sp->npar, m, NULL, 1, st->cache + c, &secs))
            return HX_EINVAL;
    }
    *n = st->cache[c].n;
    return HX_OK;
}

static int eval_run(const eval_args *a, eval_state *st, const mesh *m)
{
    size_t interior = mesh_interior_count(m);
    for (int k = 0; k < st->nspec; k++) {
        const double *n;
        if (eval_normals_for(st, k, m, &n) || est_run(st->spec[k].e, st->spec[k].par, m, n, 0, st->out + k, st->secs + k))
            return HX_EINVAL;
        const est_out *o = st->out + k;
        const double *first = o->n ? o->n : o->H ? o->H : o->K;
        size_t fin = 0;
        for (size_t i = 0; i < m->nv; i++)
            fin += m->vflag[i] == 0 && isfinite(first[(o->n ? 3 : 1) * i]);
        if (!a->quiet)
            fprintf(stderr, "eval: %-28s %zu of %zu interior vertices finite (%.3f s)\n",
                    st->spec[k].label, fin, interior, st->secs[k]);
    }
    return HX_OK;
}

/* ---- step 5: columns and outputs -------------------------------------------------- */

static void add_col(eval_state *st, const char *name, const double *data, int stride, int offset,
                    int type)
{
    HX_ASSERT(st->ncol < EVAL_COLS);
    snprintf(st->cname[st->ncol], sizeof st->cname[0], "%s", name);
    st->col[st->ncol] = (meshio_vprop){st->cname[st->ncol], data, stride, offset, type};
    st->ncol++;
}

static int eval_columns(eval_state *st, const mesh *m)
{
    if (!(st->flags = hx_alloc(m->nv, sizeof(double), "flags")))
        return HX_ENOMEM;
    for (size_t i = 0; i < m->nv; i++)
        st->flags[i] = m->vflag[i];
    add_col(st, "flags", st->flags, 1, 0, MESHIO_UCHAR);
    add_col(st, "input_vertex", st->input, 1, 0, MESHIO_DOUBLE);
    static const char *const nn[3] = {"nx", "ny", "nz"};
    for (int d = 0; d < 3 && st->n_file; d++)
        add_col(st, nn[d], st->n_file, 3, d, MESHIO_DOUBLE);
    st->first_out = st->ncol;
    for (int k = 0; k < st->nspec; k++) {
        const est_out *o = st->out + k;
        const struct {
            const char *q;
            const double *data;
            int stride, offset;
        } q[] = {{"nx", o->n, 3, 0},  {"ny", o->n, 3, 1},  {"nz", o->n, 3, 2}, {"H", o->H, 1, 0},
                 {"K", o->K, 1, 0},   {"k1", o->k1, 1, 0}, {"k2", o->k2, 1, 0},
                 {"d1x", o->d1, 3, 0}, {"d1y", o->d1, 3, 1}, {"d1z", o->d1, 3, 2}};
        for (size_t j = 0; j < sizeof q / sizeof q[0]; j++) {
            char name[128];
            if (!q[j].data)
                continue;
            snprintf(name, sizeof name, "%s_%s", st->prefix[k], q[j].q);
            add_col(st, name, q[j].data, q[j].stride, q[j].offset, MESHIO_DOUBLE);
        }
    }
    return HX_OK;
}

static void put_tsv(FILE *fp, const eval_state *st, const mesh *m)
{
    fprintf(fp, "vertex\tinput_vertex\tx\ty\tz\tflags");
    for (int j = st->first_out; j < st->ncol; j++)
        fprintf(fp, "\t%s", st->col[j].name);
    fputc('\n', fp);
    for (size_t i = 0; i < m->nv; i++) {
        const double *x = m->x + 3 * i;
        fprintf(fp, "%zu\t%.0f\t%.17g\t%.17g\t%.17g\t%d", i, st->input[i], x[0], x[1], x[2],
                (int) m->vflag[i]);
        for (int j = st->first_out; j < st->ncol; j++) {
            const meshio_vprop *c = st->col + j;
            fprintf(fp, "\t%.17g", c->data[i * (size_t) c->stride + (size_t) c->offset]);
        }
        fputc('\n', fp);
    }
}

/* Both outputs to temporaries, then one group commit. */
static int eval_write(const eval_args *a, const eval_state *st, const mesh *m)
{
    out_file op, ot;
    out_file *all[2] = {&op, a->tsv ? &ot : NULL};
    memset(&ot, 0, sizeof ot);
    if (out_open(&op, a->output))
        return HX_EIO;
    if (a->tsv && out_open(&ot, a->tsv)) {
        out_abort(&op);
        return HX_EIO;
    }
    int rc = meshio_put_ply(op.fp, a->output, m, st->col, st->ncol, a->ascii);
    if (!rc && a->tsv)
        put_tsv(ot.fp, st, m);
    if (rc) {
        out_abort_all(all, 2);
        return rc;
    }
    if ((rc = out_commit_all(all, 2)))
        return rc;
    if (!a->quiet)
        fprintf(stderr, "eval: wrote %s%s%s (%d properties)\n", a->output, a->tsv ? " and " : "",
                a->tsv ? a->tsv : "", st->ncol);
    return HX_OK;
}

int cmd_eval(int argc, char **argv)
{
    eval_args a;
    int done, status = eval_options(argc, argv, &a, &done);
    if (status || done)
        return status;
    if (eval_check_paths(&a))
        return 1;
    static eval_state st;   /* large (column names): not on the stack */
    memset(&st, 0, sizeof st);
    mesh *m = NULL;
    int rc = eval_load(&a, &st, &m);
    if (!rc)
        rc = eval_clean(&a, &st, m);
    if (!rc)
        rc = eval_run(&a, &st, m);
    if (!rc)
        rc = eval_columns(&st, m);
    if (!rc)
        rc = eval_write(&a, &st, m);
    eval_state_free(&st);
    mesh_free(m);
    return rc ? 1 : 0;
}
