/* cmd_eval.c: the "eval" subcommand (estimators on a mesh file, scored against
 * truth when there is one).
 *
 *   harness eval --mesh FILE [--estimators SPEC[,SPEC...]] [--normals exact|NAME]
 *                [--values V.tsv [--values-normals TEXT] [--values-rings K]]
 *                [--truth | --surface NAME [--params TEXT]] [--table OUT.tsv]
 *                [--measure interior|complete|common] [--umbilic U]
 *                [--context KEY=VALUE,...] [--color SPEC:QUANTITY[:error]]
 *                [--color-range LO:HI] [--no-weld] [--ascii] [--quiet]
 *                [-o OUT.ply] [--tsv OUT.tsv]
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
 *     file (= the vertex's own index when nothing was welded).  Every per-vertex
 *     array read with the mesh (file normals, truth, --values) follows the first
 *     occurrences the same way.
 *     It runs the estimators and writes x y z, "flags" (vflag), "input_vertex",
 *     the file's nx ny nz if it had them (those of each first occurrence), and
 *     per-vertex results named
 *     PREFIX_Q, where PREFIX is the estimator name, or NAME_SOURCE when the normal
 *     comes from a normal estimator ("tangent@normal_max" -> tangent_normal_max_H),
 *     and Q is nx ny nz (normal kind), H (mean), K (gauss), or H K k1 k2 d1x d1y d1z
 *     (tensor).  The TSV has the header "vertex input_vertex x y z flags PREFIX_Q ..."
 *     and one row per (welded) vertex (%.17g, NaN as "nan"); vertex = the index in
 *     the output mesh.  "exact" normals are the file's nx ny nz (normalised);
 *     a file without them needs a normal estimator (@normal_max).
 *
 * Truth (issue 11 item 5; docs/eval.md):
 *   --truth    the file carries the truth per vertex as `harness export` writes it
 *              (nx ny nz H K k1 k2 d1x d1y d1z; after another tool moved the
 *              positions, e.g. added noise, it is still that of the sampled point).
 *              Only the properties the scored quantities need are required; a
 *              missing one is one error line naming it.  "exact" normals are then
 *              the truth's nx ny nz as stored (not renormalised), as in a study.
 *   --surface  the truth at each vertex's closest point on the analytic surface
 *              (closest_points, harness/closest.h; the file's u v, when present,
 *              are the starting guesses); the mesh is not moved.  Per vertex the
 *              outputs get surface_u surface_v surface_distance surface_status
 *              (0 converged, 1 clamped to the domain boundary, 2 failed); the
 *              distance is summarised on stderr and as a table row (estimator
 *              closest_point, quantity distance, over every vertex; failures in
 *              nonfinite).  A vertex whose closest point failed is measured by no
 *              row (counted on stderr).  "exact" normals are the surface normals
 *              at the closest points.
 *   Scoring is the study's (run.c): the error of H, K, k1, k2 is estimate - truth,
 *   theta the angle modulo pi between d1 and the truth's (vertices with
 *   |k1 - k2| < umbilic of the truth skipped and counted), normal the angle between
 *   normals; statistics by met_compute over the mask (--measure: interior = vflag 0,
 *   complete = the spec's support closed (mask_complete), common = every scored
 *   item's complete mask and every estimate finite); one row per (item, quantity)
 *   in the study's columns (run_columns, table.c) to --table, a one-line summary of
 *   each on stderr.  nonfinite counts measured vertices with a non-finite estimate,
 *   nonfinite_boundary boundary vertices with one (as the study).  The mesh columns
 *   (surface, rho, h, seed, sampler, noise, sigma, noise_power, spacing) are unknown
 *   for a file: "-" and nan unless --context sets them; vertices and the quality
 *   columns are the mesh's.
 *   --values   other tools' per-vertex results: a TSV whose header has "vertex" and
 *              any of NAME_H NAME_K NAME_k1 NAME_k2 NAME_d1x NAME_d1y NAME_d1z
 *              NAME_nx NAME_ny NAME_nz (several NAMEs; other columns ignored), one
 *              row per vertex of the mesh AS READ (vertex = its index in FILE,
 *              before welding; any order), values with %g-like numbers or nan/inf.
 *              Each NAME is scored like an estimator (estimator column NAME,
 *              normals column --values-normals, default "-"), for the quantities
 *              it has (H, K, k1, k2, theta from d1, normal from n); its support for
 *              --measure complete is --values-rings K rings (default 1).
 * Colour (issue 13 item 4): --color SPEC:QUANTITY[:error] adds PLY properties
 *   "quality" (float: the estimate of QUANTITY by SPEC, an estimator label, output
 *   prefix or values NAME, or with :error its error against the truth) and
 *   "red green blue" (uchar) from the colour maps of colormap.h: sequential for
 *   values and angle errors, symmetric diverging (0 = neutral grey) for signed
 *   errors, over [p1, p99] of the finite values (errors: [-p99, p99] of |e|, angles
 *   [0, p99]) unless --color-range LO:HI; grey for a missing value.  MeshLab shows
 *   both.  The range is printed on stderr.
 * Outputs: any of -o, --tsv and --table (at least one); each must differ from the
 * others and from the mesh and values files (same inode: refused before anything is
 * computed, naming both).  They are committed together (out_commit_all): every
 * temporary is written, checked and synced before any is renamed, so a failure of
 * one replaces none.
 * Exit status: 0 success, 1 bad input (one error line), 2 usage error.
 *
 * The command is a sequence of steps, each a function: options (eval_options),
 * output checks (eval_check_paths), the mesh, its properties and the values
 * (eval_load, eval_read_values), survey and weld (eval_clean), the truth
 * (eval_truth), the estimators (eval_run), the scores (eval_score), the columns
 * (eval_columns, eval_color), and the outputs (eval_write).                       */
#include "cmds.h"

#include "../estimators/estimator.h"
#include "../surfaces/surface.h"
#include "closest.h"
#include "colormap.h"
#include "hx.h"
#include "mask.h"
#include "meshio.h"
#include "metrics.h"
#include "num.h"
#include "out.h"
#include "run.h"
#include "vec3.h"

#include <errno.h>
#include <getopt.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define EVAL_MAX 32
#define EVAL_ITEMS (2 * EVAL_MAX)
#define EVAL_COLS (16 + 10 * EVAL_ITEMS)

static const char eval_help[] =
    "usage: harness eval --mesh FILE [--estimators SPEC[,SPEC...]] [--normals exact|NAME]\n"
    "                    [--values V.tsv [--values-normals TEXT] [--values-rings K]]\n"
    "                    [--truth | --surface NAME [--params TEXT]] [--table OUT.tsv]\n"
    "                    [--measure interior|complete|common] [--umbilic U]\n"
    "                    [--context KEY=VALUE,...] [--color SPEC:QUANTITY[:error]]\n"
    "                    [--color-range LO:HI] [--no-weld] [--ascii] [--quiet]\n"
    "                    [-o OUT.ply] [--tsv OUT.tsv]\n"
    "Run estimators on a PLY, OFF or OBJ triangle mesh and write the per-vertex results\n"
    "as PLY properties PREFIX_Q (PREFIX = estimator, or estimator_source for an estimated\n"
    "normal; Q = H, K, k1 k2 d1x d1y d1z, or nx ny nz) and optionally as TSV.  SPEC is\n"
    "name or name@source; --normals sets the source of specs without @ (default exact =\n"
    "the file's nx ny nz vertex properties; otherwise a normal estimator, e.g. normal_max).\n"
    "Truth: --truth reads it from FILE (nx ny nz H K k1 k2 d1x d1y d1z as 'harness export'\n"
    "writes them); --surface NAME takes it at each vertex's closest point on that\n"
    "surface (PLY/TSV columns surface_u surface_v surface_distance surface_status).  With\n"
    "a truth every estimator (and every NAME of --values) is scored as in a study: one\n"
    "row per quantity in the study's columns to --table (and a summary on stderr), over\n"
    "the vertices of --measure (default complete, as a study); --context sets the mesh columns\n"
    "(surface rho h seed sampler noise sigma noise_power spacing), '-'/nan otherwise.\n"
    "--values V.tsv: other tools' results, header 'vertex' and NAME_H NAME_K NAME_k1\n"
    "NAME_k2 NAME_d1x NAME_d1y NAME_d1z NAME_nx NAME_ny NAME_nz (any subset, several\n"
    "NAMEs), one row per vertex of FILE as read (before welding); each NAME is scored\n"
    "like an estimator (normals column --values-normals, default '-'; support for\n"
    "--measure complete: --values-rings K rings, default 1).\n"
    "--color SPEC:QUANTITY[:error] adds PLY 'quality' (float) and 'red green blue'\n"
    "(uchar) from that estimate or its error (MeshLab shows them): sequential map, or\n"
    "diverging around 0 for signed errors, over [p1, p99] (errors: p99 of |e|) unless\n"
    "--color-range LO:HI.\n"
    "Vertices at identical positions (STL-style triangle soups) are welded first, and\n"
    "faces that collapse are dropped; --no-weld keeps the mesh as read (soup vertices\n"
    "are then boundary vertices, NaN for interior-only estimators).  The outputs refer\n"
    "to the welded vertices in the order of their first occurrence; the column\n"
    "input_vertex (PLY property and TSV) is that first occurrence's index in FILE.\n"
    "A survey line (stderr, not with --quiet) counts interior, boundary, non-manifold and\n"
    "isolated (unreferenced) vertices, interior vertices of valence < 3, zero-area\n"
    "faces (|e1 x e2| <= 1e-14 longest_edge^2) and duplicate positions.\n"
    "OUT.ply, OUT.tsv and the table are written together (none is replaced unless all\n"
    "are complete); at least one is required, and they must differ from each other and\n"
    "from FILE and V.tsv.  Details: docs/eval.md.  Estimators: 'harness list'.\n";

enum { MEASURE_INTERIOR, MEASURE_COMPLETE, MEASURE_COMMON };
static const char *const measure_names[] = {"interior", "complete", "common"};

typedef struct {
    const char *mesh, *ests, *source, *output, *tsv, *table;
    const char *surface, *params, *values, *values_normals, *context, *color, *color_range;
    int ascii, quiet, no_weld, truth, measure, values_rings;
    double umbilic;
} eval_args;

/* The mesh columns of the rows (--context). */
typedef struct {
    char surface[64], seed[32], sampler[64], noise[32];
    double rho, h, sigma, power, spacing;
} eval_context;

/* One scored thing: an estimator spec, or a NAME of --values. */
typedef struct {
    const char *label;          /* for messages */
    char name[EST_LABEL_MAX];   /* estimator column */
    char normals[EST_LABEL_MAX];
    char prefix[EST_LABEL_MAX]; /* output columns PREFIX_Q */
    const est_spec *spec;       /* NULL for values */
    est_out *o;
    double secs;                /* NaN for values */
    unsigned qs;                /* quantities (1 << Q_x) */
} eval_item;

typedef struct {
    int nspec;
    est_spec spec[EVAL_MAX];
    char prefix[EVAL_MAX][EST_LABEL_MAX];
    est_out out[EVAL_MAX];
    double secs[EVAL_MAX];
    int ncache;                       /* normal fields from normal estimators */
    const char *cache_e[EVAL_MAX]; /* source labels */
    est_out cache[EVAL_MAX];
    /* --values: NAMEs and their fields (nv as read, then welded like the rest) */
    int nval;
    char vname[EVAL_MAX][EST_LABEL_MAX];
    est_out vout[EVAL_MAX];
    int nitem;
    eval_item item[EVAL_ITEMS];
    double *n_file;                   /* the file's normals (normalised), or NULL */
    size_t bad_n;                     /* zero or non-finite normals in the file */
    double *fprop[12];                /* the file's nx ny nz H K k1 k2 d1x d1y d1z u v */
    est_out truth;                    /* the truth (--truth, --surface), fields NULL when absent */
    const double *n_exact;            /* the normals "exact" means */
    double *cuv, *cdist, *cstat;      /* --surface: closest points */
    unsigned char *cstatus;
    size_t ccount[3];
    double *flags;
    double *input;                    /* input_vertex of each output vertex */
    meshio_stats sv;
    unsigned char *mask_all;          /* common mask, or NULL */
    eval_context ctx;
    /* --color */
    double *quality, *rgb;
    /* columns of the outputs: flags, input_vertex, file normals, then results */
    int ncol, first_out;
    meshio_vprop col[EVAL_COLS];
    char cname[EVAL_COLS][EST_LABEL_MAX + 16];
} eval_state;

static void eval_state_free(eval_state *st)
{
    for (int k = 0; k < st->nspec; k++)
        est_out_free(st->out + k);
    for (int k = 0; k < st->ncache; k++)
        est_out_free(st->cache + k);
    for (int k = 0; k < st->nval; k++)
        est_out_free(st->vout + k);
    for (int k = 0; k < 12; k++)
        free(st->fprop[k]);
    est_out_free(&st->truth);
    free(st->cuv);
    free(st->cdist);
    free(st->cstat);
    free(st->cstatus);
    free(st->n_file);
    free(st->flags);
    free(st->input);
    free(st->mask_all);
    free(st->quality);
    free(st->rgb);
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
        {"no-weld", no_argument, 0, 'W'},      {"truth", no_argument, 0, 'T'},
        {"surface", required_argument, 0, 's'}, {"params", required_argument, 0, 'p'},
        {"table", required_argument, 0, 'b'},  {"measure", required_argument, 0, 'M'},
        {"values", required_argument, 0, 'v'}, {"values-normals", required_argument, 0, 'N'},
        {"values-rings", required_argument, 0, 'R'}, {"umbilic", required_argument, 0, 'u'},
        {"context", required_argument, 0, 'c'}, {"color", required_argument, 0, 'C'},
        {"color-range", required_argument, 0, 'r'}, {0, 0, 0, 0}};
    const char *measure = NULL, *rings = NULL, *umbilic = NULL;
    memset(a, 0, sizeof *a);
    a->source = "exact";
    a->values_normals = "-";
    a->umbilic = 1e-3;
    a->values_rings = 1;
    a->measure = MEASURE_COMPLETE;   /* the studies' default (study_parse.c) */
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
        case 'T': a->truth = 1; break;
        case 's': a->surface = optarg; break;
        case 'p': a->params = optarg; break;
        case 'b': a->table = optarg; break;
        case 'M': measure = optarg; break;
        case 'v': a->values = optarg; break;
        case 'N': a->values_normals = optarg; break;
        case 'R': rings = optarg; break;
        case 'u': umbilic = optarg; break;
        case 'c': a->context = optarg; break;
        case 'C': a->color = optarg; break;
        case 'r': a->color_range = optarg; break;
        case 'x': fputs(eval_help, stdout); *done = 1; return 0;
        case ':': return usage_error("missing value for", argv[optind - 1]);
        default: return usage_error("unknown option", argv[optind - 1]);
        }
    }
    if (optind < argc)
        return usage_error("unexpected argument", argv[optind]);
    if (!a->mesh)
        return usage_error("--mesh FILE is required", NULL);
    if (!a->ests && !a->values)
        return usage_error("--estimators SPEC[,SPEC...] (or --values V.tsv) is required", NULL);
    if (!a->output && !a->tsv && !a->table)
        return usage_error("an output is required: -o OUT.ply, --tsv OUT.tsv or --table OUT.tsv", NULL);
    if (a->truth && a->surface)
        return usage_error("give one of --truth and --surface NAME, not both", NULL);
    if (a->params && !a->surface)
        return usage_error("--params needs --surface NAME", NULL);
    if (a->table && !a->truth && !a->surface)
        return usage_error("--table needs a truth: --truth or --surface NAME", NULL);
    if (measure && !a->truth && !a->surface)
        return usage_error("--measure needs a truth: --truth or --surface NAME", NULL);
    if (a->color_range && !a->color)
        return usage_error("--color-range needs --color SPEC:QUANTITY", NULL);
    if (a->context && !a->table)
        return usage_error("--context only labels the rows of --table OUT.tsv", NULL);
    if (measure) {
        a->measure = -1;
        for (int k = 0; k < 3; k++)
            if (strcmp(measure, measure_names[k]) == 0)
                a->measure = k;
        if (a->measure < 0) {
            HX_REPORT(HX_EINVAL, "eval: --measure '%s' is not one of interior, complete, common", measure);
            return 1;
        }
    }
    long k;
    if (rings && num_long("eval: --values-rings", rings, 1, 64, &k))
        return 1;
    if (rings)
        a->values_rings = (int) k;
    if (umbilic && num_double("eval: --umbilic", umbilic, 0.0, HUGE_VAL, &a->umbilic))
        return 1;
    return 0;
}

/* Outputs all different, none of them an input. */
static int eval_check_paths(const eval_args *a)
{
    const char *what[3] = {"-o", "--tsv", "--table"};
    const char *path[3] = {a->output, a->tsv, a->table};
    int dash = 0;
    for (int i = 0; i < 3; i++) {
        if (!path[i])
            continue;
        if (out_refuse_input("eval", what[i], path[i], "--mesh", a->mesh) ||
            (a->values && out_refuse_input("eval", what[i], path[i], "--values", a->values)))
            return HX_EINVAL;
        if (strcmp(path[i], "-") == 0 && dash++)
            HX_ERROR(HX_EINVAL, "eval: two outputs would write to standard output ('-'); give "
                     "a file for all but one of them");
        for (int j = 0; j < i; j++)
            if (path[j] && out_same_file(path[j], path[i]))
                HX_ERROR(HX_EINVAL, "eval: %s %s and %s %s name the same file; give different "
                         "files", what[j], path[j], what[i], path[i]);
    }
    return HX_OK;
}

/* --context KEY=VALUE,...: the mesh columns of the rows. */
static int eval_parse_context(const eval_args *a, eval_context *c)
{
    memset(c, 0, sizeof *c);
    snprintf(c->surface, sizeof c->surface, "%s", a->surface ? a->surface : "-");
    snprintf(c->seed, sizeof c->seed, "-");
    snprintf(c->sampler, sizeof c->sampler, "-");
    snprintf(c->noise, sizeof c->noise, "-");
    c->rho = c->h = c->sigma = c->power = c->spacing = (double) NAN;
    if (!a->context)
        return HX_OK;
    char buf[1024];
    if (strlen(a->context) >= sizeof buf)
        HX_ERROR(HX_EINVAL, "eval: --context is longer than %zu characters", sizeof buf - 1);
    snprintf(buf, sizeof buf, "%s", a->context);
    for (char *save = NULL, *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1])
            HX_ERROR(HX_EINVAL, "eval: --context: '%s' is not KEY=VALUE", tok);
        *eq = '\0';
        const char *v = eq + 1;
        struct {
            const char *key;
            char *s;
            size_t size;
            double *d;
        } keys[] = {{"surface", c->surface, sizeof c->surface, NULL}, {"seed", c->seed, sizeof c->seed, NULL},
                    {"sampler", c->sampler, sizeof c->sampler, NULL}, {"noise", c->noise, sizeof c->noise, NULL},
                    {"rho", NULL, 0, &c->rho},       {"h", NULL, 0, &c->h},
                    {"sigma", NULL, 0, &c->sigma},   {"noise_power", NULL, 0, &c->power},
                    {"spacing", NULL, 0, &c->spacing}};
        size_t k = 0, nk = sizeof keys / sizeof keys[0];
        while (k < nk && strcmp(keys[k].key, tok) != 0)
            k++;
        if (k == nk)
            HX_ERROR(HX_EINVAL, "eval: --context: unknown key '%s'; valid: surface rho h seed sampler "
                     "noise sigma noise_power spacing", tok);
        if (keys[k].d) {
            char what[96];
            snprintf(what, sizeof what, "eval: --context %s", tok);
            if (num_double(what, v, -HUGE_VAL, HUGE_VAL, keys[k].d))
                return HX_EINVAL;
        } else {
            if (strlen(v) >= keys[k].size)
                HX_ERROR(HX_EINVAL, "eval: --context %s: '%s' is longer than %zu characters", tok, v,
                         keys[k].size - 1);
            snprintf(keys[k].s, keys[k].size, "%s", v);
        }
    }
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
    if (!text)
        return HX_OK;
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

/* Every spec that needs the exact normals has them. */
static int eval_need_normals(const eval_args *a, const eval_state *st)
{
    for (int k = 0; k < st->nspec; k++) {
        const est_spec *sp = st->spec + k;
        if (sp->e->needs_normal && !sp->normal && !st->n_file && !a->surface) {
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

static const char *const fprop_names[12] = {"nx", "ny", "nz", "H", "K", "k1", "k2",
                                            "d1x", "d1y", "d1z", "u", "v"};

static int eval_load(const eval_args *a, eval_state *st, mesh **mp)
{
    const estimator *src_e;
    *mp = NULL;
    if (strcmp(a->source, "exact") != 0 && est_lookup(a->source, EST_NORMAL, &src_e))
        return HX_EINVAL;
    if (eval_parse_specs(a->ests, a->source, st))
        return HX_EINVAL;
    if (meshio_read_vprops(a->mesh, mp, 12, fprop_names, st->fprop))
        return HX_EINVAL;
    return eval_file_normals(st, (*mp)->nv, st->fprop);
}

/* ---- step 2b: --values ------------------------------------------------------------- */

static const char *const vq_names[10] = {"H", "K", "k1", "k2", "d1x", "d1y", "d1z", "nx", "ny", "nz"};

/* Field of out for suffix j of vq_names, allocating it (NaN-filled) on first use. */
static double *vq_field(est_out *o, int j, size_t nv, int alloc)
{
    double **f = j == 0 ? &o->H : j == 1 ? &o->K : j == 2 ? &o->k1 : j == 3 ? &o->k2 : j < 7 ? &o->d1 : &o->n;
    if (!*f && alloc) {
        size_t n = j < 4 ? nv : 3 * nv;
        if (!(*f = hx_alloc(n, sizeof(double), "values")))
            return NULL;
        for (size_t i = 0; i < n; i++)
            (*f)[i] = (double) NAN;
    }
    return *f;
}

/* One value: a number (num.h), or nan / inf with an optional sign. */
static int parse_value(const char *s, double *v)
{
    const char *p = s + (*s == '-' || *s == '+');
    if (strcasecmp(p, "nan") == 0) {
        *v = (double) NAN;
        return 0;
    }
    if (strcasecmp(p, "inf") == 0 || strcasecmp(p, "infinity") == 0) {
        *v = *s == '-' ? -HUGE_VAL : HUGE_VAL;
        return 0;
    }
    return num_double_q(s, -HUGE_VAL, HUGE_VAL, v);
}

/* Parse V.tsv into st->vname / st->vout (see the top of the file). */
static int eval_read_values(const eval_args *a, eval_state *st, size_t nv)
{
    if (!a->values)
        return HX_OK;
    const char *path = a->values;
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "eval: --values %s: cannot open: %s", path, strerror(errno));
    char *line = NULL, **f = NULL;
    size_t cap = 0;
    int rc = HX_OK, nf = 0, vcol = -1, ncol = 0;
    int *cmap = NULL;            /* column -> value index * 10 + suffix, or -1 */
    long *seen = NULL;           /* line of each vertex */
    size_t rows = 0;
    long lineno = 0;
    ssize_t len;
    if ((len = getline(&line, &cap, fp)) < 0) {
        rc = HX_EINVAL;
        HX_REPORT(rc, "eval: --values %s: empty file; expected a header with 'vertex' and NAME_Q columns", path);
        goto done;
    }
    lineno = 1;
    for (ssize_t i = 0; i < len; i++)
        ncol += line[i] == '\t';
    ncol++;
    if (!(f = hx_alloc((size_t) ncol + 1, sizeof *f, "values columns")) ||
        !(cmap = hx_alloc((size_t) ncol, sizeof *cmap, "values columns")) ||
        !(seen = hx_alloc(nv ? nv : 1, sizeof *seen, "values rows"))) {
        rc = HX_ENOMEM;
        goto done;
    }
    if (line[len - 1] == '\n')
        line[--len] = '\0';
    if (len > 0 && line[len - 1] == '\r')
        line[--len] = '\0';
    nf = run_split_tabs(line, f, ncol);
    /* header: vertex, NAME_Q, others ignored */
    for (int c = 0; c < nf && !rc; c++) {
        cmap[c] = -1;
        if (strcmp(f[c], "vertex") == 0) {
            if (vcol >= 0) {
                rc = HX_EINVAL;
                HX_REPORT(rc, "eval: --values %s:1: column 'vertex' appears twice", path);
            }
            vcol = c;
            continue;
        }
        char *us = strrchr(f[c], '_');
        int j = -1;
        for (int q = 0; us && us != f[c] && q < 10; q++)
            if (strcmp(us + 1, vq_names[q]) == 0)
                j = q;
        if (j < 0)
            continue;
        size_t nl = (size_t) (us - f[c]);
        if (nl >= EST_LABEL_MAX) {
            rc = HX_EINVAL;
            HX_REPORT(rc, "eval: --values %s:1: column '%s': name longer than %d characters", path, f[c],
                      EST_LABEL_MAX - 1);
            break;
        }
        int k = 0;
        while (k < st->nval && (strlen(st->vname[k]) != nl || strncmp(st->vname[k], f[c], nl) != 0))
            k++;
        if (k == st->nval) {
            if (k == EVAL_MAX) {
                rc = HX_EINVAL;
                HX_REPORT(rc, "eval: --values %s:1: more than %d NAMEs", path, EVAL_MAX);
                break;
            }
            memcpy(st->vname[k], f[c], nl);
            st->vname[k][nl] = '\0';
            st->nval++;
        }
        for (int d = 0; d < c; d++)
            if (cmap[d] == 10 * k + j) {
                rc = HX_EINVAL;
                HX_REPORT(rc, "eval: --values %s:1: column '%s' appears twice", path, f[c]);
            }
        cmap[c] = 10 * k + j;
        if (!rc && !vq_field(st->vout + k, j, nv, 1))
            rc = HX_ENOMEM;
    }
    if (!rc && vcol < 0) {
        rc = HX_EINVAL;
        HX_REPORT(rc, "eval: --values %s:1: no column 'vertex' in the header (the vertex index in %s, "
                  "0-based, before welding)", path, a->mesh);
    }
    if (!rc && st->nval == 0) {
        rc = HX_EINVAL;
        HX_REPORT(rc, "eval: --values %s:1: no column NAME_Q (Q one of H K k1 k2 d1x d1y d1z nx ny nz)", path);
    }
    /* vector fields need all three components */
    for (int k = 0; k < st->nval && !rc; k++)
        for (int g = 4; g <= 7 && !rc; g += 3) {
            int have[3] = {0, 0, 0};
            for (int c = 0; c < nf; c++)
                if (cmap[c] >= 0 && cmap[c] / 10 == k && cmap[c] % 10 >= g && cmap[c] % 10 < g + 3)
                    have[cmap[c] % 10 - g] = 1;
            if ((have[0] || have[1] || have[2]) && !(have[0] && have[1] && have[2])) {
                rc = HX_EINVAL;
                HX_REPORT(rc, "eval: --values %s:1: %s has some of %s_%s %s_%s %s_%s but not all three", path,
                          st->vname[k], st->vname[k], vq_names[g], st->vname[k], vq_names[g + 1], st->vname[k],
                          vq_names[g + 2]);
            }
        }
    for (size_t i = 0; i < nv; i++)
        seen[i] = 0;
    while (!rc && (len = getline(&line, &cap, fp)) >= 0) {
        lineno++;
        if (len > 0 && line[len - 1] == '\n')
            line[--len] = '\0';
        if (len > 0 && line[len - 1] == '\r')
            line[--len] = '\0';
        if (len == 0) {
            rc = HX_EINVAL;
            HX_REPORT(rc, "eval: --values %s:%ld: empty line", path, lineno);
            break;
        }
        int n = run_split_tabs(line, f, ncol + 1);
        if (n != nf) {
            rc = HX_EINVAL;
            HX_REPORT(rc, "eval: --values %s:%ld: %s%d fields, the header has %d", path, lineno,
                      n > ncol ? "more than " : "", n > ncol ? ncol : n, nf);
            break;
        }
        long vi;
        if (num_long_q(f[vcol], 0, (long) nv - 1, &vi)) {
            rc = HX_EINVAL;
            HX_REPORT(rc, "eval: --values %s:%ld: column vertex: '%s' is not a vertex index in [0, %zu] of %s "
                      "(as read, before welding)", path, lineno, f[vcol], nv - 1, a->mesh);
            break;
        }
        if (seen[vi]) {
            rc = HX_EINVAL;
            HX_REPORT(rc, "eval: --values %s:%ld: vertex %ld given twice (first on line %ld)", path, lineno, vi,
                      seen[vi]);
            break;
        }
        seen[vi] = lineno;
        rows++;
        for (int c = 0; c < nf && !rc; c++) {
            if (cmap[c] < 0)
                continue;
            int k = cmap[c] / 10, j = cmap[c] % 10;
            double v;
            if (parse_value(f[c], &v)) {
                rc = HX_EINVAL;
                HX_REPORT(rc, "eval: --values %s:%ld: column %s_%s: '%s' is not a number (nan and inf "
                          "are allowed)", path, lineno, st->vname[k], vq_names[j], f[c]);
                break;
            }
            double *fld = vq_field(st->vout + k, j, nv, 0);
            if (j < 4)
                fld[vi] = v;
            else
                fld[3 * (size_t) vi + (size_t) (j - (j < 7 ? 4 : 7))] = v;
        }
    }
    if (!rc && ferror(fp)) {
        rc = HX_EIO;
        HX_REPORT(rc, "eval: --values %s: read error: %s", path, strerror(errno));
    }
    if (!rc && rows != nv) {
        size_t miss = 0;
        while (miss < nv && seen[miss])
            miss++;
        rc = HX_EINVAL;
        HX_REPORT(rc, "eval: --values %s: %zu rows for the %zu vertices of %s (as read, before welding); "
                  "vertex %zu is missing", path, rows, nv, a->mesh, miss);
    }
    /* normals: unit length (a zero or non-finite one is NaN) */
    for (int k = 0; k < st->nval && !rc; k++) {
        double *n = st->vout[k].n;
        for (size_t i = 0; n && i < nv; i++) {
            vec3 x = v3_load(n + 3 * i);
            double l = v3_norm(x);
            v3_store(n + 3 * i, l > 0.0 && isfinite(l) ? v3_scale(x, 1.0 / l)
                                                       : v3((double) NAN, (double) NAN, (double) NAN));
        }
    }
done:
    free(line);
    free(f);
    free(cmap);
    free(seen);
    fclose(fp);
    return rc;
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

/* Welded vertex j is input vertex first[j] >= j: copy forward in place. */
static void follow(double *a, size_t stride, const int *first, size_t nv)
{
    if (!a)
        return;
    for (size_t j = 0; j < nv; j++)
        memmove(a + stride * j, a + stride * (size_t) first[j], stride * sizeof(double));
}

/* Weld m; the input map and every per-vertex array follow the first occurrences. */
static int eval_weld(const eval_args *a, eval_state *st, mesh *m)
{
    size_t nv = m->nv, merged, dropped;
    int *first = hx_alloc(nv, sizeof(int), "weld map");
    int rc = first ? meshio_weld(m, a->mesh, first, &merged, &dropped) : HX_ENOMEM;
    if (!rc) {
        for (size_t j = 0; j < m->nv; j++)
            st->input[j] = first[j];
        follow(st->n_file, 3, first, m->nv);
        for (int k = 0; k < 12; k++)
            follow(st->fprop[k], 1, first, m->nv);
        for (int k = 0; k < st->nval; k++) {
            est_out *o = st->vout + k;
            follow(o->H, 1, first, m->nv);
            follow(o->K, 1, first, m->nv);
            follow(o->k1, 1, first, m->nv);
            follow(o->k2, 1, first, m->nv);
            follow(o->d1, 3, first, m->nv);
            follow(o->n, 3, first, m->nv);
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

/* ---- step 3b: the items and the truth --------------------------------------------- */

static unsigned out_quantities(const est_out *o)
{
    return (o->H ? 1u << Q_H : 0) | (o->K ? 1u << Q_K : 0) | (o->k1 ? 1u << Q_K1 : 0) |
           (o->k2 ? 1u << Q_K2 : 0) | (o->d1 ? 1u << Q_THETA : 0) | (o->n ? 1u << Q_NORMAL : 0);
}

/* Items: the specs (in order), then the NAMEs of --values; unique prefixes. */
static int eval_items(const eval_args *a, eval_state *st)
{
    st->nitem = 0;
    for (int k = 0; k < st->nspec; k++) {
        eval_item *it = st->item + st->nitem++;
        const est_spec *sp = st->spec + k;
        it->label = sp->label;
        snprintf(it->name, sizeof it->name, "%s", sp->name);
        snprintf(it->normals, sizeof it->normals, "%s", est_spec_source(sp));
        snprintf(it->prefix, sizeof it->prefix, "%s", st->prefix[k]);
        it->spec = sp;
        it->o = st->out + k;
        it->qs = run_kind_quantities(sp->e->kind);
    }
    for (int k = 0; k < st->nval; k++) {
        eval_item *it = st->item + st->nitem++;
        it->label = st->vname[k];
        snprintf(it->name, sizeof it->name, "%s", st->vname[k]);
        snprintf(it->normals, sizeof it->normals, "%s", a->values_normals);
        snprintf(it->prefix, sizeof it->prefix, "%s", st->vname[k]);
        it->spec = NULL;
        it->o = st->vout + k;
        it->secs = (double) NAN;
        it->qs = out_quantities(it->o);
        for (int j = 0; j < st->nitem - 1; j++)
            if (strcmp(st->item[j].prefix, it->prefix) == 0)
                HX_ERROR(HX_EINVAL, "eval: --values %s: NAME %s is also %s; rename the columns", a->values,
                         it->prefix, st->item[j].spec ? "an estimator's output prefix" : "another NAME");
    }
    return HX_OK;
}

/* Truth fields the items need (run.c's rule), with the item that first needs each
 * for messages.  need bits: 1 n, 2 H, 4 K, 8 k1 k2, 16 d1.                          */
static unsigned truth_needs(const eval_state *st, const char **who)
{
    unsigned need = 0;
    for (int k = 0; k < 5; k++)
        who[k] = NULL;
    for (int i = 0; i < st->nitem; i++) {
        const eval_item *it = st->item + i;
        unsigned add = 0;
        if ((it->spec && it->spec->e->needs_normal && !it->spec->normal) || (it->qs & (1u << Q_NORMAL)))
            add |= 1;
        if (it->qs & (1u << Q_H))
            add |= 2;
        if (it->qs & (1u << Q_K))
            add |= 4;
        if (it->qs & ((1u << Q_K1) | (1u << Q_K2) | (1u << Q_THETA)))
            add |= 8;
        if (it->qs & (1u << Q_THETA))
            add |= 16;
        for (int k = 0; k < 5; k++)
            if ((add & (1u << k)) && !who[k])
                who[k] = it->label;
        need |= add;
    }
    return need;
}

/* --truth: the truth is the file's properties, copied into st->truth (the fields
 * the items need; the vectors gathered from their three components).             */
static int eval_truth_file(const eval_args *a, eval_state *st, const mesh *m)
{
    const char *who[5];
    unsigned need = truth_needs(st, who);
    static const char *const why[5] = {"the normal (exact normal or normal error)", "the H error",
                                       "the K error", "the k1, k2 and theta errors", "the theta error"};
    static const int first_prop[5][3] = {{0, 1, 2}, {3, -1, -1}, {4, -1, -1}, {5, 6, -1}, {7, 8, 9}};
    for (int k = 0; k < 5; k++)
        for (int j = 0; j < 3 && (need & (1u << k)); j++) {
            int p = first_prop[k][j];
            if (p >= 0 && !st->fprop[p])
                HX_ERROR(HX_EINVAL, "eval: --truth: %s has no vertex property '%s' (needed for %s of %s); "
                         "'harness export' writes nx ny nz H K k1 k2 d1x d1y d1z", a->mesh, fprop_names[p],
                         why[k], who[k]);
        }
    size_t nv = m->nv;
    est_out *t = &st->truth;
    if (need & 1) {
        if (!(t->n = hx_alloc(3 * nv, sizeof(double), "truth normals")))
            return HX_ENOMEM;
        for (size_t i = 0; i < nv; i++)
            for (int d = 0; d < 3; d++)
                t->n[3 * i + (size_t) d] = st->fprop[d][i];
    }
    if (need & 16) {
        if (!(t->d1 = hx_alloc(3 * nv, sizeof(double), "truth directions")))
            return HX_ENOMEM;
        for (size_t i = 0; i < nv; i++)
            for (int d = 0; d < 3; d++)
                t->d1[3 * i + (size_t) d] = st->fprop[7 + d][i];
    }
    double **sc[4] = {&t->H, &t->K, &t->k1, &t->k2};
    unsigned bit[4] = {2, 4, 8, 8};
    for (int k = 0; k < 4; k++)
        if (need & bit[k]) {
            if (!(*sc[k] = hx_alloc(nv, sizeof(double), "truth")))
                return HX_ENOMEM;
            memcpy(*sc[k], st->fprop[3 + k], nv * sizeof(double));
        }
    st->n_exact = t->n;
    return HX_OK;
}

/* --surface: the truth at the closest points. */
static int eval_truth_surface(const eval_args *a, eval_state *st, const mesh *m)
{
    const surface *sf;
    double par[SURF_MAXPAR];
    if (surf_lookup(a->surface, &sf) || surf_params(sf, a->params, par))
        return HX_EINVAL;
    size_t nv = m->nv;
    surf_point *p = hx_alloc(nv, sizeof *p, "closest points");
    double *hint = NULL;
    int rc = HX_OK;
    est_out *t = &st->truth;
    if (!p || !(st->cuv = hx_alloc(2 * nv, sizeof(double), "closest uv")) ||
        !(st->cdist = hx_alloc(nv, sizeof(double), "distances")) ||
        !(st->cstat = hx_alloc(nv, sizeof(double), "status")) ||
        !(st->cstatus = hx_alloc(nv, 1, "status")) || est_out_alloc(EST_TENSOR, nv, t) ||
        !(t->n = hx_alloc(3 * nv, sizeof(double), "truth normals"))) {
        free(p);
        return HX_ENOMEM;
    }
    if (st->fprop[10] && st->fprop[11]) {
        if (!(hint = hx_alloc(2 * nv, sizeof(double), "uv hints"))) {
            free(p);
            return HX_ENOMEM;
        }
        for (size_t i = 0; i < nv; i++) {
            hint[2 * i] = st->fprop[10][i];
            hint[2 * i + 1] = st->fprop[11][i];
        }
    }
    rc = closest_points(sf, par, nv, m->x, hint, st->cuv, p, st->cdist, st->cstatus);
    free(hint);
    if (rc) {
        free(p);
        return rc;
    }
    for (size_t i = 0; i < nv; i++) {
        memcpy(t->n + 3 * i, p[i].n, sizeof p[i].n);
        memcpy(t->d1 + 3 * i, p[i].d1, sizeof p[i].d1);
        t->H[i] = p[i].H;
        t->K[i] = p[i].K;
        t->k1[i] = p[i].k1;
        t->k2[i] = p[i].k2;
        st->cstat[i] = st->cstatus[i];
    }
    free(p);
    closest_status_counts(st->cstatus, nv, st->ccount);
    st->n_exact = t->n;
    if (!a->quiet) {
        /* summary over the vertices with a closest point */
        double *d = hx_alloc(nv, sizeof(double), "distances");
        if (!d)
            return HX_ENOMEM;
        size_t n = 0;
        for (size_t i = 0; i < nv; i++)
            if (isfinite(st->cdist[i]))
                d[n++] = st->cdist[i];
        met_stats ms;
        met_compute(d, n, &ms);
        free(d);
        fprintf(stderr, "eval: closest points on %s: %zu vertices, distance max %.3e rms %.3e median %.3e; "
                "%zu clamped to the domain boundary, %zu failed (not measured)\n", sf->name, nv, ms.max, ms.rms,
                ms.median, st->ccount[CLOSEST_CLAMPED], st->ccount[CLOSEST_FAILED]);
    }
    return HX_OK;
}

static int eval_truth(const eval_args *a, eval_state *st, const mesh *m)
{
    if (eval_items(a, st))
        return HX_EINVAL;
    if (a->truth)
        return eval_truth_file(a, st, m);
    if (a->surface)
        return eval_truth_surface(a, st, m);
    st->n_exact = st->n_file;
    return HX_OK;
}

/* ---- step 4: the estimators ------------------------------------------------------- */

/* The normal field spec k runs with: NULL, the exact one, or a cached estimate. */
static int eval_normals_for(eval_state *st, int k, const mesh *m, const double **n)
{
    const est_spec *sp = st->spec + k;
    *n = NULL;
    if (!sp->e->needs_normal)
        return HX_OK;
    if (!sp->normal) {
        *n = st->n_exact;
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
        st->item[k].secs = st->secs[k];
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

/* ---- step 5: scores ---------------------------------------------------------------- */

/* The complete mask of item it (its spec's support, or --values-rings rings). */
static int item_complete(const eval_args *a, const eval_item *it, const mesh *m, unsigned char *mask)
{
    if (it->spec)
        return mask_complete(m, it->spec, mask);
    est_support sup = {EST_SUPPORT_RINGS, (double) a->values_rings};
    return mask_support(m, &sup, NULL, mask);
}

/* The mask of item it under --measure, without failed closest points. */
static int item_mask(const eval_args *a, const eval_state *st, const eval_item *it, const mesh *m,
                     unsigned char *mask)
{
    int rc = HX_OK;
    if (a->measure == MEASURE_INTERIOR)
        mask_interior(m, mask);
    else if (a->measure == MEASURE_COMPLETE)
        rc = item_complete(a, it, m, mask);
    else
        memcpy(mask, st->mask_all, m->nv);
    for (size_t i = 0; st->cstatus && i < m->nv; i++)
        mask[i] &= st->cstatus[i] != CLOSEST_FAILED;
    return rc;
}

/* measure common: every item's complete mask and every estimate finite. */
static int eval_common_mask(const eval_args *a, eval_state *st, const mesh *m)
{
    size_t nv = m->nv;
    unsigned char *tmp = hx_alloc(nv, 1, "mask");
    if (!tmp || !(st->mask_all = hx_alloc(nv, 1, "mask"))) {
        free(tmp);
        return HX_ENOMEM;
    }
    memset(st->mask_all, 1, nv);
    int rc = HX_OK;
    for (int k = 0; k < st->nitem && !rc; k++) {
        const eval_item *it = st->item + k;
        if ((rc = item_complete(a, it, m, tmp)))
            break;
        mask_and(st->mask_all, tmp, nv);
        const est_out *o = it->o;
        mask_and_finite(st->mask_all, o->H, 1, nv);
        mask_and_finite(st->mask_all, o->K, 1, nv);
        mask_and_finite(st->mask_all, o->k1, 1, nv);
        mask_and_finite(st->mask_all, o->k2, 1, nv);
        for (int d = 0; d < 3; d++) {
            mask_and_finite(st->mask_all, o->d1 ? o->d1 + d : NULL, 3, nv);
            mask_and_finite(st->mask_all, o->n ? o->n + d : NULL, 3, nv);
        }
    }
    free(tmp);
    return rc;
}

/* What one row says, before formatting. */
typedef struct {
    const char *name, *normals, *quantity, *measure;
    size_t vertices, nf_b, skipped;
    const met_stats *ms;
    double secs;
    int threads;
    const mesh_qual *mq;
} eval_row;

/* One row in the study's columns, looked up by name in run_columns (table.c), with
 * the formats of the study's rows (run.c), so that equal numbers print equally.
 * A column this command does not know is written "-" (the eval tests compare every
 * column of a study's row, so a new one shows up there).                         */
static void put_row(FILE *out, const eval_state *st, const eval_row *r)
{
    const eval_context *c = &st->ctx;
    const met_stats *ms = r->ms;
    for (const run_column *col = run_columns; col->name; col++) {
        const char *n = col->name;
        if (col != run_columns)
            fputc('\t', out);
#define IS(x) (strcmp(n, x) == 0)
        if (IS("estimator")) fputs(r->name, out);
        else if (IS("normals")) fputs(r->normals, out);
        else if (IS("quantity")) fputs(r->quantity, out);
        else if (IS("surface")) fputs(c->surface, out);
        else if (IS("rho")) fprintf(out, "%g", c->rho);
        else if (IS("h")) fprintf(out, "%.9g", c->h);
        else if (IS("vertices")) fprintf(out, "%zu", r->vertices);
        else if (IS("measured")) fprintf(out, "%zu", ms->n);
        else if (IS("seed")) fputs(c->seed, out);
        else if (IS("rms")) fprintf(out, "%.6e", ms->rms);
        else if (IS("mean")) fprintf(out, "%.6e", ms->mean);
        else if (IS("max")) fprintf(out, "%.6e", ms->max);
        else if (IS("median")) fprintf(out, "%.6e", ms->median);
        else if (IS("p99")) fprintf(out, "%.6e", ms->p99);
        else if (IS("nonfinite")) fprintf(out, "%zu", ms->nonfinite);
        else if (IS("nonfinite_boundary")) fprintf(out, "%zu", r->nf_b);
        else if (IS("skipped")) fprintf(out, "%zu", r->skipped);
        else if (IS("seconds")) fprintf(out, "%.6f", r->secs);
        else if (IS("us_per_vertex")) fprintf(out, "%.6f", 1e6 * r->secs / (double) r->vertices);
        else if (IS("threads")) fprintf(out, "%d", r->threads);
        else if (IS("sampler")) fputs(c->sampler, out);
        else if (IS("noise")) fputs(c->noise, out);
        else if (IS("sigma")) fprintf(out, "%g", c->sigma);
        else if (IS("noise_power")) fprintf(out, "%g", c->power);
        else if (IS("spacing")) fprintf(out, "%.6g", c->spacing);
        else if (IS("min_angle")) fprintf(out, "%.4f", r->mq->min_angle);
        else if (IS("max_angle")) fprintf(out, "%.4f", r->mq->max_angle);
        else if (IS("valence_min")) fprintf(out, "%d", r->mq->valence_min);
        else if (IS("valence_max")) fprintf(out, "%d", r->mq->valence_max);
        else if (IS("measure")) fputs(r->measure, out);
        else fputs("-", out);
#undef IS
    }
    fputc('\n', out);
}

/* Every (item, quantity) row to tab (NULL: summaries only), and the distance row. */
static int eval_score(const eval_args *a, eval_state *st, const mesh *m, FILE *tab)
{
    if (!a->truth && !a->surface)
        return HX_OK;
    size_t nv = m->nv;
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    mesh_qual mq;
    mesh_quality(m, &mq);
    if (eval_parse_context(a, &st->ctx))
        return HX_EINVAL;
    if (a->measure == MEASURE_COMMON && eval_common_mask(a, st, m))
        return HX_ENOMEM;
    double *err = hx_alloc(nv ? nv : 1, sizeof(double), "errors");
    unsigned char *mask = hx_alloc(nv ? nv : 1, 1, "mask");
    if (!err || !mask) {
        free(err);
        free(mask);
        return HX_ENOMEM;
    }
    if (tab)
        fprintf(tab, "%s\n", run_header);
    int rc = HX_OK;
    for (int k = 0; k < st->nitem && !rc; k++) {
        const eval_item *it = st->item + k;
        if ((rc = item_mask(a, st, it, m, mask)))
            break;
        for (int q = 0; q < Q_COUNT; q++) {
            if (!(it->qs & (1u << q)))
                continue;
            size_t ne = 0, nf_b = 0, skipped = 0;
            for (size_t i = 0; i < nv; i++) {
                int skip;
                double e = run_vertex_error(q, it->o, &st->truth, i, a->umbilic, &skip);
                if (!mask[i]) {
                    nf_b += m->vflag[i] == MESH_BOUNDARY && !isfinite(run_vertex_estimate(q, it->o, i));
                    continue;
                }
                if (skip) {
                    skipped++;
                    continue;
                }
                err[ne++] = e;
            }
            met_stats ms;
            met_compute(err, ne, &ms);
            const char *qn = run_quantity_name(q);
            eval_row row = {it->name, it->normals, qn, measure_names[a->measure], nv, nf_b, skipped, &ms,
                            it->secs, threads, &mq};
            if (tab)
                put_row(tab, st, &row);
            if (!a->quiet)
                fprintf(stderr, "eval: %-22s %-6s rms %.3e mean %+.3e median %.3e p99 %.3e max %.3e over %zu "
                        "%s vertices (%zu non-finite, %zu skipped)\n", it->label, qn, ms.rms, ms.mean, ms.median,
                        ms.p99, ms.max, ms.n, measure_names[a->measure], ms.nonfinite, skipped);
        }
    }
    if (!rc && tab && st->cdist) {
        memcpy(err, st->cdist, nv * sizeof(double));
        met_stats ms;
        met_compute(err, nv, &ms);
        eval_row row = {"closest_point", "-", "distance", "all", nv, 0, 0, &ms, (double) NAN, threads, &mq};
        put_row(tab, st, &row);
    }
    if (!rc && st->cstatus && st->ccount[CLOSEST_FAILED] && !a->quiet)
        fprintf(stderr, "eval: %zu vertices without a closest point on %s are measured by no row\n",
                st->ccount[CLOSEST_FAILED], a->surface);
    free(err);
    free(mask);
    return rc;
}

/* ---- step 6: columns and outputs -------------------------------------------------- */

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
    if (st->cstatus) {
        add_col(st, "surface_u", st->cuv, 2, 0, MESHIO_DOUBLE);
        add_col(st, "surface_v", st->cuv, 2, 1, MESHIO_DOUBLE);
        add_col(st, "surface_distance", st->cdist, 1, 0, MESHIO_DOUBLE);
        add_col(st, "surface_status", st->cstat, 1, 0, MESHIO_UCHAR);
    }
    for (int k = 0; k < st->nitem; k++) {
        const est_out *o = st->item[k].o;
        const struct {
            const char *q;
            const double *data;
            int stride, offset;
        } q[] = {{"nx", o->n, 3, 0},  {"ny", o->n, 3, 1},  {"nz", o->n, 3, 2}, {"H", o->H, 1, 0},
                 {"K", o->K, 1, 0},   {"k1", o->k1, 1, 0}, {"k2", o->k2, 1, 0},
                 {"d1x", o->d1, 3, 0}, {"d1y", o->d1, 3, 1}, {"d1z", o->d1, 3, 2}};
        for (size_t j = 0; j < sizeof q / sizeof q[0]; j++) {
            char name[EST_LABEL_MAX + 8];
            if (!q[j].data)
                continue;
            snprintf(name, sizeof name, "%s_%s", st->item[k].prefix, q[j].q);
            add_col(st, name, q[j].data, q[j].stride, q[j].offset, MESHIO_DOUBLE);
        }
    }
    return HX_OK;
}

/* p-quantile of the finite values of v[0 .. n-1] (a sorted copy). */
static double quantile_finite(const double *v, size_t n, double p, int absval)
{
    double *s = hx_alloc(n ? n : 1, sizeof(double), "colour range");
    if (!s)
        return (double) NAN;
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]))
            s[k++] = absval ? fabs(v[i]) : v[i];
    double q = (double) NAN;
    if (k) {
        gsl_sort(s, 1, k);
        q = gsl_stats_quantile_from_sorted_data(s, 1, k, p);
    }
    free(s);
    return q;
}

/* --color SPEC:QUANTITY[:error]: quality, red, green, blue. */
static int eval_color(const eval_args *a, eval_state *st, const mesh *m)
{
    if (!a->color)
        return HX_OK;
    char spec[EST_LABEL_MAX], qname[16] = "", mode[16] = "";
    const char *c1 = strchr(a->color, ':');
    if (!c1 || (size_t) (c1 - a->color) >= sizeof spec)
        HX_ERROR(HX_EINVAL, "eval: --color '%s' is not SPEC:QUANTITY[:error]", a->color);
    memcpy(spec, a->color, (size_t) (c1 - a->color));
    spec[c1 - a->color] = '\0';
    const char *c2 = strchr(c1 + 1, ':');
    size_t ql = c2 ? (size_t) (c2 - c1 - 1) : strlen(c1 + 1);
    if (ql >= sizeof qname || (c2 && strlen(c2 + 1) >= sizeof mode))
        HX_ERROR(HX_EINVAL, "eval: --color '%s' is not SPEC:QUANTITY[:error]", a->color);
    memcpy(qname, c1 + 1, ql);
    if (c2)
        snprintf(mode, sizeof mode, "%s", c2 + 1);
    int want_err = c2 != NULL;
    if (want_err && strcmp(mode, "error") != 0)
        HX_ERROR(HX_EINVAL, "eval: --color '%s': '%s' is not 'error'", a->color, mode);
    const eval_item *it = NULL;
    for (int k = 0; k < st->nitem && !it; k++)
        if (strcmp(st->item[k].label, spec) == 0 || strcmp(st->item[k].prefix, spec) == 0)
            it = st->item + k;
    if (!it) {
        char list[1024] = "";
        for (int k = 0; k < st->nitem; k++) {
            strncat(list, k ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, st->item[k].label, sizeof list - strlen(list) - 1);
        }
        HX_ERROR(HX_EINVAL, "eval: --color: '%s' is none of the estimators or values of this run (%s)", spec,
                 list);
    }
    int q = -1;
    for (int k = 0; k < Q_COUNT; k++)
        if (strcmp(run_quantity_name(k), qname) == 0)
            q = k;
    if (q < 0 || !(it->qs & (1u << q)))
        HX_ERROR(HX_EINVAL, "eval: --color: %s does not yield quantity '%s'", it->label, qname);
    if (!want_err && (q == Q_THETA || q == Q_NORMAL))
        HX_ERROR(HX_EINVAL, "eval: --color: %s of %s is a direction, not a value; colour its error (%s:%s:error)",
                 qname, it->label, spec, qname);
    if (want_err && !a->truth && !a->surface)
        HX_ERROR(HX_EINVAL, "eval: --color %s: an error needs a truth (--truth or --surface NAME)", a->color);
    size_t nv = m->nv;
    if (!(st->quality = hx_alloc(nv ? nv : 1, sizeof(double), "quality")) ||
        !(st->rgb = hx_alloc(3 * (nv ? nv : 1), sizeof(double), "colours")))
        return HX_ENOMEM;
    for (size_t i = 0; i < nv; i++) {
        int skip = 0;
        double v = want_err ? run_vertex_error(q, it->o, &st->truth, i, a->umbilic, &skip) : run_vertex_estimate(q, it->o, i);
        int dead = skip || (st->cstatus && st->cstatus[i] == CLOSEST_FAILED);
        st->quality[i] = dead || !isfinite(run_vertex_estimate(q, it->o, i)) ? (double) NAN : v;
    }
    int diverging = want_err && q != Q_THETA && q != Q_NORMAL;
    double lo, hi;
    if (a->color_range) {
        char what[] = "eval: --color-range";
        char buf[128];
        snprintf(buf, sizeof buf, "%s", a->color_range);
        char *colon = strchr(buf, ':');
        if (!colon)
            HX_ERROR(HX_EINVAL, "eval: --color-range '%s' is not LO:HI", a->color_range);
        *colon = '\0';
        if (num_double(what, buf, -HUGE_VAL, HUGE_VAL, &lo) || num_double(what, colon + 1, -HUGE_VAL, HUGE_VAL, &hi))
            return HX_EINVAL;
        if (!(hi > lo))
            HX_ERROR(HX_EINVAL, "eval: --color-range '%s': LO must be below HI", a->color_range);
    } else if (diverging) {
        hi = quantile_finite(st->quality, nv, 0.99, 1);
        lo = -hi;
    } else if (want_err) {
        lo = 0.0;
        hi = quantile_finite(st->quality, nv, 0.99, 1);
    } else {
        lo = quantile_finite(st->quality, nv, 0.01, 0);
        hi = quantile_finite(st->quality, nv, 0.99, 0);
    }
    size_t grey = 0;
    for (size_t i = 0; i < nv; i++) {
        unsigned char c[3];
        double t = cmap_scale(st->quality[i], lo, hi, diverging);
        grey += isnan(t);
        if (diverging)
            cmap_diverging(t, c);
        else
            cmap_sequential(t, c);
        for (int d = 0; d < 3; d++)
            st->rgb[3 * i + (size_t) d] = c[d];
    }
    add_col(st, "quality", st->quality, 1, 0, MESHIO_FLOAT);
    add_col(st, "red", st->rgb, 3, 0, MESHIO_UCHAR);
    add_col(st, "green", st->rgb, 3, 1, MESHIO_UCHAR);
    add_col(st, "blue", st->rgb, 3, 2, MESHIO_UCHAR);
    if (!a->quiet)
        fprintf(stderr, "eval: colour: quality = %s %s of %s, %s map over [%.6g, %.6g]%s, %zu vertices "
                "without a value (grey)\n", want_err ? "error of" : "estimated", qname, it->label,
                diverging ? "diverging" : "sequential", diverging ? -fmax(fabs(lo), fabs(hi)) : lo,
                diverging ? fmax(fabs(lo), fabs(hi)) : hi, a->color_range ? " (--color-range)" : "", grey);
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
            double v = c->data[i * (size_t) c->stride + (size_t) c->offset];
            if (c->type == MESHIO_UCHAR)
                fprintf(fp, "\t%d", (int) v);
            else if (c->type == MESHIO_FLOAT)
                fprintf(fp, "\t%.9g", (double) (float) v);
            else
                fprintf(fp, "\t%.17g", v);
        }
        fputc('\n', fp);
    }
}

/* Every output to a temporary, then one group commit. */
static int eval_write(const eval_args *a, eval_state *st, const mesh *m)
{
    out_file op, ot, ob;
    memset(&op, 0, sizeof op);
    memset(&ot, 0, sizeof ot);
    memset(&ob, 0, sizeof ob);
    out_file *all[3] = {a->output ? &op : NULL, a->tsv ? &ot : NULL, a->table ? &ob : NULL};
    int rc = HX_OK;
    if ((a->output && out_open(&op, a->output)) || (a->tsv && out_open(&ot, a->tsv)) ||
        (a->table && out_open(&ob, a->table))) {
        out_abort_all(all, 3);
        return HX_EIO;
    }
    rc = eval_score(a, st, m, a->table ? ob.fp : NULL);
    if (!rc && a->output)
        rc = meshio_put_ply(op.fp, a->output, m, st->col, st->ncol, a->ascii);
    if (!rc && a->tsv)
        put_tsv(ot.fp, st, m);
    if (rc) {
        out_abort_all(all, 3);
        return rc;
    }
    if ((rc = out_commit_all(all, 3)))
        return rc;
    if (!a->quiet) {
        fprintf(stderr, "eval: wrote");
        const char *sep = " ";
        if (a->output)
            fprintf(stderr, "%s%s (%d properties)", sep, a->output, st->ncol), sep = ", ";
        if (a->tsv)
            fprintf(stderr, "%s%s", sep, a->tsv), sep = ", ";
        if (a->table)
            fprintf(stderr, "%s%s (rows measured on %s vertices)", sep, a->table, measure_names[a->measure]);
        fputc('\n', stderr);
    }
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
        rc = eval_read_values(&a, &st, m->nv);
    if (!rc)
        rc = eval_clean(&a, &st, m);
    if (!rc)
        rc = eval_truth(&a, &st, m);
    if (!rc)
        rc = eval_need_normals(&a, &st);
    if (!rc)
        rc = eval_run(&a, &st, m);
    if (!rc)
        rc = eval_columns(&st, m);
    if (!rc)
        rc = eval_color(&a, &st, m);
    if (!rc)
        rc = eval_write(&a, &st, m);
    eval_state_free(&st);
    mesh_free(m);
    return rc ? 1 : 0;
}
