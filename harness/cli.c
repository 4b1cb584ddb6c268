/* cli.c: the harness subcommands (cli.h): getopt_long options, help texts, checks of
 * the numbers given on the command line, and ad hoc studies ("study"), which are
 * composed into experiment text, parsed by run_parse_text and run by the same
 * runner as experiment files, so a study from flags and one from a file agree.
 * Every result file is written through out.h (temporary, then rename).          */
#include "cli.h"

#include "cmds.h"
#include "figure.h"
#include "hx.h"
#include "orders.h"
#include "out.h"
#include "num.h"
#include "progress.h"
#include "provenance.h"
#include "run.h"

#include <ctype.h>
#include <errno.h>
#include <getopt.h>
#include <glob.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

/* ---- shared: usage errors, option errors, numbers ------------------------------ */

/* Report a usage error "CMD: problem; see 'harness CMD --help'" and return 2. */
static int usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int usage_error(const char *cmd, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    HX_REPORT(HX_EINVAL, "%s: %s; see 'harness %s --help'", cmd, msg, cmd);
    return 2;
}

/* getopt_long returned ':' (missing value) or '?' (unknown option). */
static int option_error(const char *cmd, int c, char **argv)
{
    const char *arg = argv[optind - 1];
    char shortopt[3] = {'-', (char) optopt, '\0'};
    /* A short option inside a cluster ("-qx") is named by itself. */
    if (optopt && !(arg[0] == '-' && arg[1] == optopt && arg[2] == '\0') && strncmp(arg, "--", 2) != 0)
        arg = shortopt;
    if (c == ':')
        return usage_error(cmd, "option '%s' needs a value", arg);
    return usage_error(cmd, "unknown option '%s'", arg);
}

/* Start a fresh getopt scan (glibc: optind = 0 also resets its internal state). */
static void getopt_reset(void)
{
    optind = 0;
    opterr = 0;
}

/* An integer option in [lo, hi]: HX_EINVAL naming the option and the value. */
static int int_option(const char *cmd, const char *opt, const char *s, long lo, long hi, int *v)
{
    char what[128];
    long x;
    snprintf(what, sizeof what, "%s: %s", cmd, opt);
    if (num_long(what, s, lo, hi, &x))
        return HX_EINVAL;
    *v = (int) x;
    return HX_OK;
}

enum { LIST_H, LIST_GRID, LIST_RHO, LIST_SEEDS, LIST_SIGMA, LIST_POWER };

/* Check every number of a list option (values separated by commas or spaces), with
 * the same ranges as the experiment keys; HX_EINVAL names the option and value.  */
static int list_option(const char *cmd, const char *opt, const char *arg, int kind)
{
    char buf[4096], *save = NULL;
    if (strlen(arg) >= sizeof buf)
        HX_ERROR(HX_EINVAL, "%s: %s: value longer than %zu characters", cmd, opt, sizeof buf - 1);
    snprintf(buf, sizeof buf, "%s", arg);
    int n = 0;
    for (char *t = strtok_r(buf, " \t,", &save); t; t = strtok_r(NULL, " \t,", &save)) {
        if (++n > RUN_MAX)
            HX_ERROR(HX_EINVAL, "%s: %s: more than %d values", cmd, opt, RUN_MAX);
        char what[128];
        snprintf(what, sizeof what, "%s: %s", cmd, opt);
        double v;
        long a, b;
        unsigned long sd;
        int bad = kind == LIST_H      ? num_double(what, t, 1e-300, 1e300, &v)
                  : kind == LIST_RHO  ? num_double(what, t, 0.0, 0.5, &v) || (v >= 0.5 && (HX_REPORT(HX_EINVAL,
                                            "%s: '%s' is not valid; 0 <= rho < 0.5", what, t), 1))
                  : kind == LIST_SEEDS ? num_seed(what, t, &sd)
                  : kind == LIST_SIGMA ? num_double(what, t, 0.0, 1e6, &v)
                  : kind == LIST_POWER ? num_double(what, t, 0.0, 10.0, &v)
                                       : num_pair(what, t, 3, 100000, &a, &b);
        if (bad)
            return HX_EINVAL;
    }
    if (n == 0)
        HX_ERROR(HX_EINVAL, "%s: %s: no value", cmd, opt);
    return HX_OK;
}

/* --threads N: 0 means every core (not just OpenMP's default). */
static void apply_threads(run_exp *x, int threads)
{
    x->threads = threads;
#ifdef _OPENMP
    if (threads == 0)
        omp_set_num_threads(omp_get_num_procs());
#endif
}

/* ---- list ----------------------------------------------------------------------- */

static const char list_help[] =
    "usage: harness list [surfaces|estimators|samplers|experiments|keys ...]\n"
    "List the registered surfaces, estimators and samplers (with their parameters)\n"
    "and the experiment files in ./experiments, each with its one-line description\n"
    "(all four by default); keys lists the study-file keys.\n"
    "Estimators show their kind (normal, mean, gauss, tensor) and [normal] when they\n"
    "need a normal field (write NAME@exact or NAME@normal_estimator in a study).\n";

static void list_surfaces(void)
{
    printf("surfaces:\n");
    for (const surface *const *s = surf_registry; *s; s++)
        printf("  %-16s %s\n", (*s)->name, (*s)->description);
}

static void list_estimators(void)
{
    printf("estimators:\n");
    for (const estimator *const *e = est_registry; *e; e++)
        printf("  %-20s %-6s %s %s\n", (*e)->name, est_kind_name((*e)->kind),
               (*e)->needs_normal ? "[normal]" : "        ", (*e)->description);
}

static void list_samplers(void)
{
    printf("samplers:\n");
    for (const sampler *const *sm = samp_registry; *sm; sm++) {
        printf("  %-16s %s; h: %s\n", (*sm)->name, (*sm)->description, (*sm)->h_doc);
        for (int k = 0; k < (*sm)->nparam; k++) {
            const hx_param *p = &(*sm)->params[k];
            char valid[256], def[64];
            hx_param_valid(p, valid, sizeof valid);
            hx_param_format(p, p->def, def, sizeof def);
            printf("    %-14s %s (%s; default %s)\n", p->name, p->doc, valid, def);
        }
    }
}

static void list_experiments(void)
{
    printf("experiments:\n");
    glob_t g;
    if (glob("experiments/*.exp", 0, NULL, &g) != 0) {
        printf("  (none in ./experiments)\n");
        return;
    }
    for (size_t i = 0; i < g.gl_pathc; i++) {
        run_exp x;
        int old = hx_set_quiet(1);
        int rc = run_parse(g.gl_pathv[i], &x);
        hx_set_quiet(old);
        if (rc)
            printf("  %-16s (does not parse: %s)\n", x.name, hx_last_error());
        else
            printf("  %-16s %s\n", x.name, x.title[0] ? x.title : "(no title)");
    }
    globfree(&g);
}

static int cmd_list(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    int c;
    getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        if (c == 'h') {
            fputs(list_help, stdout);
            return 0;
        }
        return option_error("list", c, argv);
    }
    int all = optind == argc, want[5] = {all, all, all, all, 0};
    for (int a = optind; a < argc; a++) {
        const char *w = argv[a];
        if (strcmp(w, "surfaces") == 0 || strcmp(w, "surface") == 0)
            want[0] = 1;
        else if (strcmp(w, "estimators") == 0 || strcmp(w, "estimator") == 0)
            want[1] = 1;
        else if (strcmp(w, "experiments") == 0 || strcmp(w, "experiment") == 0)
            want[2] = 1;
        else if (strcmp(w, "samplers") == 0 || strcmp(w, "sampler") == 0)
            want[3] = 1;
        else if (strcmp(w, "keys") == 0)
            want[4] = 1;
        else
            return usage_error("list", "unknown category '%s'; valid: surfaces estimators samplers experiments keys", w);
    }
    if (want[0])
        list_surfaces();
    if (want[1])
        list_estimators();
    if (want[3])
        list_samplers();
    if (want[2])
        list_experiments();
    if (want[4]) {
        printf("study-file keys:\n");
        run_print_keys(stdout);
    }
    return 0;   /* write errors: cli_main's out_stdout_check */
}

/* ---- run ------------------------------------------------------------------------ */

static const char run_help[] =
    "usage: harness run EXP [--only SPEC] [--cell FILE | -o FILE] [--threads N] [--quiet]\n"
    "Run the study of experiment file EXP (keys: see harness/run.h) and write its rows\n"
    "(TSV) to FILE, default stdout.  Files are written atomically: a failed or\n"
    "interrupted run leaves the previous FILE as it was.\n"
    "  --only SPEC    run one estimator of the study, as written in the file\n"
    "  --mesh-cache DIR  keep meshes of the costly (random) samplers in DIR, so the\n"
    "                 cells of one study sample each mesh once (make reproduce uses it)\n"
    "  --cell FILE    write the per-vertex store of one estimator (--only) to FILE\n"
    "                 and its timings to FILE.time (the make data flow: 'harness\n"
    "                 table' makes the rows, 'harness dump' the vertex dump)\n"
    "  -o FILE        write the rows to FILE\n"
    "  --threads N    OpenMP threads, overriding the key threads (0 = all cores)\n"
    "  --quiet        no progress report\n"
    "Progress goes to stderr: a bar with the cell being computed and the time left\n"
    "when stderr is a terminal, one line per mesh otherwise or under make;\n"
    "HARNESS_PROGRESS=bar|lines|none in the environment chooses.\n";

/* Run x with the progress report chosen by quiet and stderr. */
static int study_with_progress(const run_exp *x, const char *only, const run_sinks *sk,
                               const run_cell_sinks *ck, int quiet)
{
    progress p;
    run_monitor mon = progress_start(&p, progress_auto(quiet, stderr), stderr, x, only);
    int rc = ck ? run_cell_mon(x, only, ck, &mon) : run_study_mon(x, only, sk, &mon);
    progress_finish(&p);
    return rc;
}

/* Run x into target: for a cell, its per-vertex store (store.h) with CELL.time
 * (timings; the vertex dump is "harness dump" from the store); otherwise the
 * rows.  Committed together (out_commit_all), so a failure anywhere replaces none
 * of them.                                                                       */
static int run_to_outputs(const run_exp *x, const char *only, const char *target, const char *cell,
                          int quiet)
{
    out_file o, oh;
    out_file *all[2] = {&o, &oh};
    memset(&oh, 0, sizeof oh);
    int with_time = cell != NULL;
    char hp[OUT_PATH_MAX + 8];
    snprintf(hp, sizeof hp, "%s.time", cell ? cell : "");
    if (out_open(&o, target) || (with_time && out_open(&oh, hp))) {
        out_abort_all(all, 2);
        return HX_EIO;
    }
    run_sinks sk = {o.fp, NULL, NULL};
    run_cell_sinks ck = {o.fp, with_time ? oh.fp : NULL, target};
    int rc = study_with_progress(x, only, cell ? NULL : &sk, cell ? &ck : NULL, quiet);
    if (rc) {
        out_abort_all(all, 2);
        return rc;
    }
    return out_commit_all(all, 2);
}

static int cmd_run(int argc, char **argv)
{
    static const struct option opts[] = {{"only", required_argument, 0, 's'},
                                         {"cell", required_argument, 0, 'c'},
                                         {"output", required_argument, 0, 'o'},
                                         {"threads", required_argument, 0, 't'},
                                         {"quiet", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},
                                         {"mesh-cache", required_argument, 0, 'm'},
                                         {0, 0, 0, 0}};
    const char *only = NULL, *cell = NULL, *output = NULL, *threads_text = NULL, *cache = NULL;
    int quiet = 0, c;
    getopt_reset();
    while ((c = getopt_long(argc, argv, ":o:qh", opts, NULL)) != -1) {
        switch (c) {
        case 's': only = optarg; break;
        case 'c': cell = optarg; break;
        case 'o': output = optarg; break;
        case 't': threads_text = optarg; break;
        case 'q': quiet = 1; break;
        case 'm': cache = optarg; break;
        case 'h': fputs(run_help, stdout); return 0;
        default: return option_error("run", c, argv);
        }
    }
    if (optind != argc - 1)
        return usage_error("run", "give exactly one experiment file");
    if (cell && output)
        return usage_error("run", "give --cell FILE or -o FILE, not both");
    int threads = 0;
    if (threads_text && int_option("run", "--threads", threads_text, 0, 1024, &threads))
        return 1;
    run_exp x;
    if (run_parse(argv[optind], &x))
        return 1;
    if (threads_text)
        apply_threads(&x, threads);
    if (cache && strlen(cache) >= sizeof x.cache_dir)
        return usage_error("run", "--mesh-cache: directory name too long");
    if (cache)
        snprintf(x.cache_dir, sizeof x.cache_dir, "%s", cache);
    const char *target = cell ? cell : output ? output : "-";
    if (out_refuse_input("run", cell ? "--cell" : "-o", target, "the experiment file", argv[optind]))
        return 1;
    return run_to_outputs(&x, only, target, cell, quiet) ? 1 : 0;
}

/* ---- study: an experiment from flags -------------------------------------------- */

static const char study_help[] =
    "usage: harness study --surface NAME[,NAME...] --estimators SPEC[,SPEC...]\n"
    "                     (--h LIST | --grid LIST) [--rho LIST] [--seeds LIST]\n"
    "                     [--sampler SPEC] [--diagonal main|anti|alternate|shortest]\n"
    "                     [--noise normal|tangent|iso --sigma LIST [--noise-power LIST]]\n"
    "                     [--normals exact|NAME]\n"
    "                     [--quantities LIST] [--params \"name=value ...\"] [-o FILE]\n"
    "                     [--threads N] [--quiet] [--plot FIG.png]\n"
    "Run an ad hoc study without writing an experiment file: every surface x rho x\n"
    "size x seed is sampled and every estimator runs on it.  The rows (TSV, columns as\n"
    "in harness/run.h) go to FILE (default stdout), written atomically; the fitted\n"
    "convergence orders (slope of log error against log h) go to stderr.  LISTs are\n"
    "separated by commas (or spaces, quoted).\n"
    "  --surface      registered surfaces ('harness list surfaces')\n"
    "  --estimators   NAME, or NAME@SOURCE for an estimator that needs a normal, SOURCE\n"
    "                 = exact or a normal estimator ('harness list estimators')\n"
    "  --h            grid sides in parameter units (> 0), e.g. 0.1,0.05,0.025\n"
    "  --grid         instead of --h: sample counts NUxNV, e.g. 33x33,65x65\n"
    "  --rho          perturbation length / h, 0 <= rho < 0.5 (default 0; paper 0.3)\n"
    "  --seeds        generator seeds (default 1); several seeds add pooled rows \"all\"\n"
    "  --normals      SOURCE of estimators written without @ (default exact)\n"
    "  --sampler      how a surface becomes a mesh: NAME or NAME(key=value,...), e.g.\n"
    "                 delaunay, anisotropic(aspect=8) ('harness list samplers'; default grid)\n"
    "  --diagonal     how grid cells are split into triangles (default main)\n"
    "  --noise        move every vertex by a Gaussian of standard deviation sigma h^power\n"
    "                 along its normal, in its tangent plane, or isotropically\n"
    "  --sigma, --noise-power   the noise's LISTs (power default 1)\n"
    "  --quantities   report only these of H K k1 k2 theta normal (default all)\n"
    "  --params       shape parameters of a single surface, e.g. \"R=2 r=1\" (torus)\n"
    "  --threads N    OpenMP threads (0 = all cores; default OpenMP's default)\n"
    "  --quiet        no progress report and no orders on stderr\n"
    "  --plot FIG.png also draw the rows as 'harness plot' does: FIG.png and FIG.pdf\n"
    "Progress as for 'harness run' (a bar on a terminal, else one line per mesh).\n"
    "Example:\n"
    "  harness study --surface expgraph --estimators tangent,cotan_mixed \\\n"
    "                --h 0.128,0.064,0.032 --rho 0.3 -o out.tsv\n";

enum { STUDY_MAXLINE = 16 };

typedef struct {
    char text[16384];
    int nline;
    const char *opt[STUDY_MAXLINE], *key[STUDY_MAXLINE];
} study_text;

/* Append "key = value" for option opt; the value must stay on its line. */
static int study_line(study_text *t, const char *opt, const char *key, const char *val)
{
    if (strpbrk(val, "\n\r#"))
        HX_ERROR(HX_EINVAL, "study: %s: the value must not contain '#' or a line break", opt);
    if (strlen(val) > 3000)
        HX_ERROR(HX_EINVAL, "study: %s: value longer than 3000 characters", opt);
    HX_ASSERT(t->nline < STUDY_MAXLINE);
    size_t len = strlen(t->text);
    snprintf(t->text + len, sizeof t->text - len, "%s = %s\n", key, val);
    t->opt[t->nline] = opt;
    t->key[t->nline] = key;
    t->nline++;
    return HX_OK;
}

/* Report a parse error of the composed text, "study:N: key: problem", as
 * "study: --option: problem": the user wrote options, not lines.                */
static void study_error(const study_text *t)
{
    char msg[512];
    snprintf(msg, sizeof msg, "%s", hx_last_error());
    const char *p = msg;
    int line = 0;
    if (strncmp(p, "study", 5) == 0) {
        p += 5;
        if (*p == ':' && isdigit((unsigned char) p[1])) {
            char *end;
            line = (int) strtol(p + 1, &end, 10);
            p = end;
        }
        if (*p == ':')
            p++;
        while (*p == ' ')
            p++;
    }
    const char *opt = line >= 1 && line <= t->nline ? t->opt[line - 1] : NULL;
    if (opt) {
        size_t k = strlen(t->key[line - 1]);
        if (strncmp(p, t->key[line - 1], k) == 0 && p[k] == ':' && p[k + 1] == ' ')
            p += k + 2;
        HX_REPORT(HX_EINVAL, "study: %s: %s", opt, p);
    } else {
        HX_REPORT(HX_EINVAL, "study: %s", p);
    }
}

/* Copy the rows in tmp to the output path (atomically) and, unless quiet, print
 * the fitted orders to stderr; with plot, draw the rows into plot (.png and .pdf). */
static int study_output(FILE *tmp, out_file *o, const char *label, const char *plot, int quiet)
{
    char buf[1 << 15];
    size_t n;
    rewind(tmp);
    while ((n = fread(buf, 1, sizeof buf, tmp)) > 0)
        if (fwrite(buf, 1, n, o->fp) != n)
            break;
    if (ferror(tmp)) {
        out_abort(o);
        HX_ERROR(HX_EIO, "study: cannot read back the rows from a temporary file");
    }
    if (out_commit(o))
        return HX_EIO;
    if (!quiet) {
        rewind(tmp);
        run_orders_fp(tmp, label, stderr);
    }
    /* --plot: the figure of the rows just written, as 'harness plot' draws it. */
    if (plot) {
        rewind(tmp);
        plot_opts po = {0};
        po.title = label;
        if (plot_table_fp(tmp, label, plot, &po))
            return HX_EIO;
    }
    return HX_OK;
}

/* Run an ad hoc study; rows go to a temporary first: the output is written
 * (atomically) only after the whole study succeeded, and the orders are read back
 * from it.                                                                       */
static int study_run_write(const run_exp *x, const char *output, const char *plot, int quiet)
{
    out_file o;
    if (out_open(&o, output))
        return 1;
    FILE *tmp = tmpfile();
    if (!tmp) {
        out_abort(&o);
        HX_REPORT(HX_EIO, "study: cannot create a temporary file: %s", strerror(errno));
        return 1;
    }
    run_sinks sk = {tmp, NULL, NULL};
    int rc = study_with_progress(x, NULL, &sk, NULL, quiet);
    if (!rc && (fflush(tmp) != 0 || ferror(tmp))) {
        HX_REPORT(HX_EIO, "study: write error on a temporary file: %s", strerror(errno));
        rc = HX_EIO;
    }
    if (rc)
        out_abort(&o);
    else
        rc = study_output(tmp, &o, strcmp(output, "-") == 0 ? "study" : output, plot, quiet);
    fclose(tmp);
    return rc ? 1 : 0;
}

/* --sampler NAME(k=v,...): the line "sampler = NAME" and one line per parameter. */
static int sampler_lines(study_text *t, const char *spec)
{
    const sampler *sm;
    samp_opts o;
    if (samp_spec_parse(spec, &sm, &o))
        return HX_EINVAL;
    if (study_line(t, "--sampler", "sampler", sm->name))
        return HX_EINVAL;
    const char *paren = strchr(spec, '(');
    if (!paren)
        return HX_OK;
    char args[512];
    snprintf(args, sizeof args, "%s", paren + 1);
    args[strcspn(args, ")")] = '\0';
    for (char *save = NULL, *kv = strtok_r(args, ",", &save); kv; kv = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(kv, '=');
        *eq = '\0';   /* samp_spec_parse accepted it: name=value */
        if (study_line(t, "--sampler", kv, eq + 1))
            return HX_EINVAL;
    }
    return HX_OK;
}

static int cmd_study(int argc, char **argv)
{
    enum { O_SURF = 1000, O_EST, O_H, O_GRID, O_RHO, O_SEEDS, O_NORMALS, O_DIAG, O_QUANT, O_PARAMS,
           O_SAMPLER, O_NOISE, O_SIGMA, O_POWER, O_THREADS, O_PLOT };
    static const struct option opts[] = {
        {"surface", required_argument, 0, O_SURF},     {"estimators", required_argument, 0, O_EST},
        {"h", required_argument, 0, O_H},              {"grid", required_argument, 0, O_GRID},
        {"rho", required_argument, 0, O_RHO},          {"seeds", required_argument, 0, O_SEEDS},
        {"normals", required_argument, 0, O_NORMALS},  {"diagonal", required_argument, 0, O_DIAG},
        {"quantities", required_argument, 0, O_QUANT}, {"params", required_argument, 0, O_PARAMS},
        {"sampler", required_argument, 0, O_SAMPLER},  {"noise", required_argument, 0, O_NOISE},
        {"sigma", required_argument, 0, O_SIGMA},      {"noise-power", required_argument, 0, O_POWER},
        {"threads", required_argument, 0, O_THREADS},  {"output", required_argument, 0, 'o'},
        {"quiet", no_argument, 0, 'q'},                {"help", no_argument, 0, 'x'},
        {"plot", required_argument, 0, O_PLOT},
        {0, 0, 0, 0}};
    const char *val[O_THREADS - O_SURF + 1] = {0};
    const char *output = "-", *plot = NULL;
    int quiet = 0, c;
    getopt_reset();
    while ((c = getopt_long(argc, argv, ":o:q", opts, NULL)) != -1) {
        if (c >= O_SURF && c <= O_THREADS) {
            if (val[c - O_SURF])
                return usage_error("study", "option '--%s' given twice", opts[c - O_SURF].name);
            val[c - O_SURF] = optarg;
            continue;
        }
        switch (c) {
        case 'o': output = optarg; break;
        case 'q': quiet = 1; break;
        case O_PLOT: plot = optarg; break;
        case 'x': fputs(study_help, stdout); return 0;
        default: return option_error("study", c, argv);
        }
    }
#define V(o) val[(o) - O_SURF]
    if (optind < argc)
        return usage_error("study", "unexpected argument '%s'", argv[optind]);
    if (!V(O_SURF))
        return usage_error("study", "--surface NAME is required");
    if (!V(O_EST))
        return usage_error("study", "--estimators SPEC[,SPEC...] is required");
    if (!V(O_H) == !V(O_GRID))
        return usage_error("study", "give exactly one of --h LIST and --grid LIST");

    /* Numbers first, each named by its option. */
    int threads = 0;
    if ((V(O_H) && list_option("study", "--h", V(O_H), LIST_H)) ||
        (V(O_GRID) && list_option("study", "--grid", V(O_GRID), LIST_GRID)) ||
        (V(O_RHO) && list_option("study", "--rho", V(O_RHO), LIST_RHO)) ||
        (V(O_SEEDS) && list_option("study", "--seeds", V(O_SEEDS), LIST_SEEDS)) ||
        (V(O_SIGMA) && list_option("study", "--sigma", V(O_SIGMA), LIST_SIGMA)) ||
        (V(O_POWER) && list_option("study", "--noise-power", V(O_POWER), LIST_POWER)) ||
        (V(O_THREADS) && int_option("study", "--threads", V(O_THREADS), 0, 1024, &threads)))
        return 1;

    /* The experiment text, one line per option. */
    static const struct {
        int o;
        const char *opt, *key;
    } map[] = {{O_SURF, "--surface", "surface"},   {O_PARAMS, "--params", "params"},
               {O_H, "--h", "h"},                  {O_GRID, "--grid", "grid"},
               {O_RHO, "--rho", "rho"},            {O_SEEDS, "--seeds", "seeds"},
               {O_DIAG, "--diagonal", "diagonal"}, {O_NORMALS, "--normals", "normals"},
               {O_QUANT, "--quantities", "quantities"}, {O_EST, "--estimators", "estimators"},
               {O_NOISE, "--noise", "noise"},      {O_SIGMA, "--sigma", "sigma"},
               {O_POWER, "--noise-power", "noise_power"}};
    static study_text t;
    memset(&t, 0, sizeof t);
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (V(map[i].o) && study_line(&t, map[i].opt, map[i].key, V(map[i].o)))
            return 1;
    if (V(O_SAMPLER) && sampler_lines(&t, V(O_SAMPLER)))
        return 1;
    static run_exp x;
    int old = hx_set_quiet(1);
    int prc = run_parse_text("study", t.text, &x);
    hx_set_quiet(old);
    if (prc) {
        study_error(&t);
        return 1;
    }
    if (V(O_THREADS))
        apply_threads(&x, threads);
#undef V

    /* --plot FIG.png: checked before anything runs (a .png path, not the table). */
    if (plot) {
        char pdf[4096];
        if (fig_pdf_path("study", plot, pdf, sizeof pdf))
            return 1;
        if (out_same_file(output, plot) || out_same_file(output, pdf)) {
            HX_REPORT(HX_EINVAL, "study: -o %s and --plot %s name the same file", output, plot);
            return 1;
        }
    }
    return study_run_write(&x, output, plot, quiet);
}

/* ---- table, orders -------------------------------------------------------------- */

static const char table_help[] =
    "usage: harness table --study EXP -o TABLE.tsv CELL...\n"
    "Build a study's table from its cells (the per-vertex stores 'harness run --cell'\n"
    "writes), over the vertices of the study's key measure.  With\n"
    "layout summary the long rows also go to TABLE-long.tsv; with layout histogram\n"
    "the table is the histogram and the rows go to TABLE-stats.tsv; with the key\n"
    "angle_bins the error against minimum angle goes to TABLE-angle.tsv.  Written\n"
    "atomically.\n";

static int cmd_table(int argc, char **argv)
{
    static const struct option opts[] = {{"study", required_argument, 0, 's'},
                                         {"output", required_argument, 0, 'o'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    const char *output = NULL, *study = NULL;
    int c;
    getopt_reset();
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        switch (c) {
        case 's': study = optarg; break;
        case 'o': output = optarg; break;
        case 'h': fputs(table_help, stdout); return 0;
        default: return option_error("table", c, argv);
        }
    }
    if (!study || !output || optind >= argc)
        return usage_error("table", "give --study EXP, -o TABLE.tsv and at least one cell");
    run_exp x;
    if (run_parse(study, &x))
        return 1;
    char side_path[1100], angle_path[1100];
    size_t len = strlen(output);
    int has_ext = len > 4 && strcmp(output + len - 4, ".tsv") == 0;
    snprintf(side_path, sizeof side_path, "%.*s-%s.tsv", (int) (has_ext ? len - 4 : len), output,
             x.layout == RUN_LAYOUT_SUMMARY ? "long" : "stats");
    snprintf(angle_path, sizeof angle_path, "%.*s-angle.tsv", (int) (has_ext ? len - 4 : len), output);
    out_file o, os, oa;
    out_file *all[3] = {&o, &os, &oa};
    int with_side = x.layout != RUN_LAYOUT_LONG, with_angle = x.angle_bins > 0;
    memset(&os, 0, sizeof os);
    memset(&oa, 0, sizeof oa);
    for (int i = optind - 1; i < argc; i++) {   /* the study file, then the cells */
        const char *in = i < optind ? study : argv[i];
        if (out_refuse_input("table", "-o", output, i < optind ? "--study" : "the cell", in) ||
            (with_side && out_refuse_input("table", "the side table", side_path, "the input", in)) ||
            (with_angle && out_refuse_input("table", "the angle table", angle_path, "the input", in)))
            return 1;
    }
    if (out_open(&o, output) || (with_side && out_open(&os, side_path)) || (with_angle && out_open(&oa, angle_path))) {
        out_abort_all(all, 3);
        return 1;
    }
    if (run_table(&x, argc - optind, argv + optind, o.fp, with_side ? os.fp : NULL, with_angle ? oa.fp : NULL)) {
        out_abort_all(all, 3);
        return 1;
    }
    return out_commit_all(all, 3) ? 1 : 0;
}

static const char orders_help[] =
    "usage: harness orders TABLE...\n"
    "Print the fitted convergence orders (least-squares slope of log error against\n"
    "log h, for the rms and the median) of every (estimator, quantity, surface, rho)\n"
    "of each table, using the pooled rows (seed \"all\") where present.\n";

static int cmd_orders(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    int c;
    getopt_reset();
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        if (c == 'h') {
            fputs(orders_help, stdout);
            return 0;
        }
        return option_error("orders", c, argv);
    }
    if (optind >= argc)
        return usage_error("orders", "give at least one table");
    int rc = 0;
    for (int i = optind; i < argc; i++)
        rc |= run_orders(argv[i], stdout);
    return rc ? 1 : 0;
}

/* ---- the command table ---------------------------------------------------------- */

static int cmd_help(int argc, char **argv);

static const struct {
    const char *name;
    int (*fn)(int, char **);
    const char *synopsis, *summary;
} cmds[] = {
    {"list", cmd_list, "[surfaces|estimators|experiments]", "registered names, one line each"},
    {"run", cmd_run, "EXP [--only SPEC] [--cell FILE | -o FILE] [--threads N]", "run an experiment file"},
    {"study", cmd_study, "--surface S --estimators E (--h LIST | --grid LIST) ...",
     "run an ad hoc study from flags"},
    {"table", cmd_table, "--study EXP -o TABLE CELL...", "build a study's table from its cells"},
    {"orders", cmd_orders, "TABLE...", "fitted convergence orders of tables"},
    {"export", cmd_export, "--surface S (--h H | --grid G) -o FILE", "write a sampled mesh with its truth"},
    {"eval", cmd_eval, "--mesh FILE --estimators E -o OUT.ply", "estimators on a PLY/OFF/OBJ mesh"},
    {"describe", cmd_describe, "[NAME]", "documentation of an estimator or surface (docs/)"},
    {"plan", cmd_plan, "[-o FRAGMENT] EXP...", "make's plan of studies: cells, prerequisites, key stamps"},
    {"worst", cmd_worst, "CELL [-k K] [--quantity Q] [--mesh N]", "a cell's worst vertices and their mesh quality"},
    {"dump", cmd_dump, "CELL [--mesh N] -o DUMP.vtx", "a cell's vertex dump for 'picture', from its store"},
    {"plot", cmd_plot, "TABLE [--stat S] [--x COL] -o FIG.png", "figure (PNG and PDF) of a result table"},
    {"picture", cmd_picture, "MESH.ply --color PROP -o FIG.png", "a mesh coloured by a vertex value"},
    {"report", cmd_report, "[--templates DIR] [--results DIR] [-o FILE]", "fill the report templates from the tables"},
    {"help", cmd_help, "[COMMAND]", "this text, or a command's options"},
    {NULL, NULL, NULL, NULL}};

static void program_usage(FILE *fp)
{
    fprintf(fp, "usage: harness COMMAND [OPTIONS] [ARGUMENTS]\n"
                "Discrete curvature estimators against exact truth on sampled surfaces.\n"
                "commands:\n");
    for (int i = 0; cmds[i].name; i++)
        fprintf(fp, "  %-7s %s\n  %-7s   %s\n", cmds[i].name, cmds[i].synopsis, "", cmds[i].summary);
    fprintf(fp, "'harness COMMAND --help' shows a command's options; 'harness --version' the\n"
                "version and the build's provenance line.  Exit status: 0 success, 1 error,\n"
                "2 usage error.\n");
}

static int cmd_help(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        program_usage(stdout);
        return 0;
    }
    for (int i = 0; cmds[i].name; i++)
        if (strcmp(argv[1], cmds[i].name) == 0 && cmds[i].fn != cmd_help) {
            char *av[] = {argv[1], "--help", NULL};
            return cmds[i].fn(2, av);
        }
    return usage_error("help", "unknown command '%s'", argv[1]);
}

/* A command's exit status, made 1 (after one line) when its standard output
 * could not be written: help texts, lists, orders (never exit 0 on a lost write). */
static int stdout_status(const char *cmd, int rc)
{
    if (out_stdout_check(cmd) && rc == 0)
        return 1;
    return rc;
}

int cli_main(int argc, char **argv)
{
    hx_gsl_install();
    hx_malloc_reuse();
    char list[256] = "";
    for (int i = 0; cmds[i].name; i++) {
        strncat(list, i ? " " : "", sizeof list - strlen(list) - 1);
        strncat(list, cmds[i].name, sizeof list - strlen(list) - 1);
    }
    if (argc < 2) {
        HX_REPORT(HX_EINVAL, "no command given; valid: %s; see 'harness --help'", list);
        return 2;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        program_usage(stdout);
        return stdout_status("--help", 0);
    }
    if (strcmp(argv[1], "--version") == 0) {
        /* and the provenance line that heads published tables (provenance.h), for
         * scripts that write tables of their own (scripts/peers/)              */
        printf("harness %s\n", HARNESS_VERSION);
        prov_fprint(stdout, "# provenance: ");
        return stdout_status("--version", 0);
    }
    for (int i = 0; cmds[i].name; i++)
        if (strcmp(argv[1], cmds[i].name) == 0)
            return stdout_status(argv[1], cmds[i].fn(argc - 1, argv + 1));
    HX_REPORT(HX_EINVAL, "unknown command '%s'; valid: %s; see 'harness --help'", argv[1], list);
    return 2;
}
