/* test_cli.c: the command line (cli.h), progress reports (progress.h), thread-count
 * independence of every registered estimator, the template estimator uniform, and
 * regression inputs found by the fuzz targets (scripts/fuzz/).
 *
 * Command tests call cli_main with argv arrays and check the exit status (0 ok,
 * 1 error, 2 usage), the one error line (hx_last_error) and that output files are
 * never created or changed by a failed run.  Files live in a mkdtemp directory.   */
#include "cli.h"
#include "hx.h"
#include "hxtest.h"
#include "meshio.h"
#include "progress.h"
#include "run.h"
#include "samp.h"
#include "test_util.h"

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

void test_cli(void);

static char tdir[256];

static const char *tpath(char *buf, const char *name)
{
    snprintf(buf, 512, "%s/%s", tdir, name);
    return buf;
}

static int exists(const char *path) { return access(path, F_OK) == 0; }

static void write_file(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    HX_ASSERT(fp != NULL);
    fputs(text, fp);
    HX_ASSERT(fclose(fp) == 0);
}

/* The whole file into buf (NUL-terminated); -1 if it cannot be read. */
static long read_file(const char *path, char *buf, size_t cap)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return -1;
    size_t n = fread(buf, 1, cap - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    return (long) n;
}

/* Number of entries in the test directory (temporaries left behind show up). */
static int dir_entries(void)
{
    DIR *d = opendir(tdir);
    HX_ASSERT(d != NULL);
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

static void clean_dir(void)
{
    DIR *d = opendir(tdir);
    if (!d)
        return;
    char p[512];
    for (struct dirent *e; (e = readdir(d));)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            remove(tpath(p, e->d_name));
    closedir(d);
    rmdir(tdir);
}

/* cli_main with stdout sent to /dev/null (help and list texts). */
static int cli_silent(int argc, char **argv)
{
    fflush(stdout);
    int saved = dup(1), nul = open("/dev/null", O_WRONLY);
    HX_ASSERT(saved >= 0 && nul >= 0);
    dup2(nul, 1);
    close(nul);
    int rc = cli_main(argc, argv);
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    return rc;
}

#define ARGC(a) ((int) (sizeof(a) / sizeof(a[0])))
#define HAS(s) (strstr(hx_last_error(), (s)) != NULL)

/* ---- exit status, help and messages ------------------------------------------- */

static void test_usage(void)
{
    char *none[] = {"harness"};
    CHECK(cli_silent(ARGC(none), none) == 2);
    char *bogus[] = {"harness", "bogus"};
    CHECK(cli_silent(ARGC(bogus), bogus) == 2);
    CHECK(HAS("unknown command 'bogus'") && HAS("study") && HAS("export"));
    char *help[] = {"harness", "--help"};
    CHECK(cli_silent(ARGC(help), help) == 0);
    char *version[] = {"harness", "--version"};
    CHECK(cli_silent(ARGC(version), version) == 0);

    /* Every command answers --help with 0, and "help CMD" does the same. */
    const char *cmds[] = {"list", "run", "study", "table", "orders", "export", "eval", "help"};
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        char *av[] = {"harness", (char *) cmds[i], "--help"};
        int rc = cli_silent(ARGC(av), av);
        CHECK(rc == 0);
        if (rc != 0)
            printf("  (%s --help gave %d)\n", cmds[i], rc);
        char *hv[] = {"harness", "help", (char *) cmds[i]};
        CHECK(cli_silent(ARGC(hv), hv) == 0);
    }
    char *help_bad[] = {"harness", "help", "nosuch"};
    CHECK(cli_silent(ARGC(help_bad), help_bad) == 2);

    /* list and its filters. */
    char *list_all[] = {"harness", "list"};
    CHECK(cli_silent(ARGC(list_all), list_all) == 0);
    char *list_some[] = {"harness", "list", "surfaces", "estimators", "experiments"};
    CHECK(cli_silent(ARGC(list_some), list_some) == 0);
    char *list_bad[] = {"harness", "list", "colours"};
    CHECK(cli_silent(ARGC(list_bad), list_bad) == 2);
    CHECK(HAS("unknown category 'colours'") && HAS("surfaces estimators samplers experiments keys"));

    /* Usage errors of the commands. */
    char *run_none[] = {"harness", "run"};
    CHECK(cli_silent(ARGC(run_none), run_none) == 2);
    char *run_missing[] = {"harness", "run", "/nonexistent/x.exp"};
    CHECK(cli_silent(ARGC(run_missing), run_missing) == 1);
    CHECK(HAS("/nonexistent/x.exp"));
    char *orders_none[] = {"harness", "orders"};
    CHECK(cli_silent(ARGC(orders_none), orders_none) == 2);
    char *table_none[] = {"harness", "table", "-o", "x.tsv"};
    CHECK(cli_silent(ARGC(table_none), table_none) == 2);
    char *unknown_opt[] = {"harness", "study", "--surface", "expgraph", "--frobnicate"};
    CHECK(cli_silent(ARGC(unknown_opt), unknown_opt) == 2);
    CHECK(HAS("unknown option '--frobnicate'"));
    char *no_value[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent", "--h"};
    CHECK(cli_silent(ARGC(no_value), no_value) == 2);
    CHECK(HAS("'--h' needs a value"));
    char *no_surf[] = {"harness", "study", "--estimators", "tangent", "--h", "0.1"};
    CHECK(cli_silent(ARGC(no_surf), no_surf) == 2);
    CHECK(HAS("--surface"));
    char *both[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent",
                    "--h", "0.1", "--grid", "9x9"};
    CHECK(cli_silent(ARGC(both), both) == 2);
    char *extra[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent", "--h", "0.1", "junk"};
    CHECK(cli_silent(ARGC(extra), extra) == 2);
    CHECK(HAS("unexpected argument 'junk'"));
    char *twice[] = {"harness", "study", "--surface", "expgraph", "--surface", "torus", "--estimators",
                     "tangent", "--h", "0.1"};
    CHECK(cli_silent(ARGC(twice), twice) == 2);
}

/* Bad names and numbers: exit 1, one line naming the option and the value. */
static void test_bad_values(void)
{
    static const struct {
        const char *opt, *value, *want1, *want2;
    } bad[] = {
        {"--surface", "nosuch", "unknown surface 'nosuch'", "expgraph"},
        {"--estimators", "tangent,nosuch", "--estimators: unknown estimator 'nosuch'", "cotan_mixed"},
        {"--estimators", "cotan_mixed@exact", "--estimators", "uses no normal"},
        {"--estimators", "tangent@cotan_mixed", "--estimators", "yields no normal"},
        {"--h", "-1", "--h", "'-1'"},
        {"--h", "0.1,abc", "--h", "'abc'"},
        {"--h", "nan", "--h", "'nan'"},
        {"--h", "1e999", "--h", "'1e999'"},
        {"--h", ",", "--h", "no value"},
        {"--rho", "0.5", "--rho", "'0.5'"},
        {"--rho", "-0.1", "--rho", "'-0.1'"},
        {"--seeds", "-3", "--seeds", "'-3'"},
        {"--seeds", "4294967296", "--seeds", "'4294967296'"},
        {"--seeds", "1.5", "--seeds", "'1.5'"},
        {"--threads", "x", "--threads", "'x'"},
        {"--threads", "-1", "--threads", "'-1'"},
        {"--threads", "2000", "--threads", "'2000'"},
        {"--normals", "nosuch", "--normals", "nosuch"},
        {"--normals", "tangent", "--normals", "not a normal one"},
        {"--diagonal", "sideways", "--diagonal", "'sideways'"},
        {"--quantities", "H,Z", "--quantities", "'Z'"},
        {"--params", "c=abc", "--params", "abc"},
        {"--params", "zz=1", "--params", "zz"},
        {"--params", "c=1 # comment", "--params", "'#'"},
        {"--surface", "expgraph\nh = 0.5", "--surface", "line break"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        /* The bad option replaces its default in a valid study. */
        const char *surf = "expgraph", *est = "tangent", *h = "0.1";
        char *av[16];
        int ac = 0;
        av[ac++] = "harness";
        av[ac++] = "study";
        if (strcmp(bad[i].opt, "--surface") == 0)
            surf = bad[i].value;
        if (strcmp(bad[i].opt, "--estimators") == 0)
            est = bad[i].value;
        if (strcmp(bad[i].opt, "--h") == 0)
            h = bad[i].value;
        av[ac++] = "--surface";
        av[ac++] = (char *) surf;
        av[ac++] = "--estimators";
        av[ac++] = (char *) est;
        av[ac++] = "--h";
        av[ac++] = (char *) h;
        if (strcmp(bad[i].opt, "--surface") && strcmp(bad[i].opt, "--estimators") && strcmp(bad[i].opt, "--h")) {
            av[ac++] = (char *) bad[i].opt;
            av[ac++] = (char *) bad[i].value;
        }
        av[ac++] = "--quiet";
        av[ac] = NULL;
        int rc = cli_silent(ac, av);
        int ok = rc == 1 && HAS(bad[i].want1) && HAS(bad[i].want2) && !strchr(hx_last_error(), '\n');
        CHECK(ok);
        if (!ok)
            printf("  (%s '%s': status %d, message: %s)\n", bad[i].opt, bad[i].value, rc, hx_last_error());
    }
    /* run: --threads is checked too. */
    char *run_threads[] = {"harness", "run", "experiments/fig4-top.exp", "--threads", "two"};
    CHECK(cli_silent(ARGC(run_threads), run_threads) == 1);
    CHECK(HAS("--threads") && HAS("'two'"));
}

/* ---- atomic output ---------------------------------------------------------------- */

static void test_outputs(void)
{
    char keep[512], fresh[512], exp_path[512], buf[1 << 16];
    const char precious[] = "previous complete results\n";
    tpath(keep, "keep.tsv");
    tpath(fresh, "fresh.tsv");
    write_file(keep, precious);

    /* A study that fails while parsing (unknown estimator) leaves keep.tsv as it was. */
    char *bad_est[] = {"harness", "study", "--surface", "expgraph", "--estimators", "nosuch",
                       "--h", "0.2", "--quiet", "-o", keep};
    CHECK(cli_silent(ARGC(bad_est), bad_est) == 1);
    CHECK(read_file(keep, buf, sizeof buf) == (long) strlen(precious) && strcmp(buf, precious) == 0);
    CHECK(dir_entries() == 1);

    /* A study that fails while running (the second h is too large for the domain:
     * the sampler refuses it after the first size has been written).             */
    char *bad_run[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent",
                       "--h", "0.2,5", "--quiet", "-o", keep};
    CHECK(cli_silent(ARGC(bad_run), bad_run) == 1);
    CHECK(HAS("h"));
    CHECK(read_file(keep, buf, sizeof buf) >= 0 && strcmp(buf, precious) == 0);
    CHECK(dir_entries() == 1);
    bad_run[ARGC(bad_run) - 1] = fresh;
    CHECK(cli_silent(ARGC(bad_run), bad_run) == 1);
    CHECK(!exists(fresh));
    CHECK(dir_entries() == 1);

    /* An output in a missing directory: error 1 naming the path, nothing written. */
    char missing[512];
    tpath(missing, "no/such/dir/out.tsv");
    char *bad_dir[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent",
                       "--h", "0.2", "--quiet", "-o", missing};
    CHECK(cli_silent(ARGC(bad_dir), bad_dir) == 1);
    CHECK(HAS("no/such/dir/out.tsv"));

    /* The same study succeeding: header and one row per h, overwriting keep.tsv. */
    char *good[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent,uniform@normal_max",
                    "--h", "0.2 0.1", "--rho", "0.3", "--quantities", "H", "--threads", "1", "--quiet", "-o", keep};
    CHECK(cli_silent(ARGC(good), good) == 0);
    CHECK(read_file(keep, buf, sizeof buf) > 0);
    CHECK(strncmp(buf, run_header, strlen(run_header)) == 0);
    int rows = 0, tangent = 0, uniform = 0;
    for (char *l = strchr(buf, '\n'); l && l[1]; l = strchr(l + 1, '\n')) {
        rows++;
        tangent += strncmp(l + 1, "tangent\texact\tH\texpgraph\t0.3\t", 29) == 0;
        uniform += strncmp(l + 1, "uniform\tnormal_max\tH\texpgraph\t0.3\t", 34) == 0;
    }
    CHECK(rows == 4 && tangent == 2 && uniform == 2);
    CHECK(dir_entries() == 1);

    /* run -o: a failing experiment file leaves the previous table untouched. */
    tpath(exp_path, "bad.exp");
    write_file(exp_path, "surface = expgraph\nh = 0.2\nestimators = tangent nosuch\n");
    char *run_bad[] = {"harness", "run", exp_path, "--quiet", "-o", keep};
    memcpy(buf + sizeof buf / 2, buf, strlen(buf) + 1);
    CHECK(cli_silent(ARGC(run_bad), run_bad) == 1);
    CHECK(HAS("bad.exp:3") && HAS("nosuch"));
    char now[1 << 15];
    CHECK(read_file(keep, now, sizeof now) > 0 && strcmp(now, buf + sizeof buf / 2) == 0);
    /* run -o with a valid file writes the same rows as the equivalent study. */
    write_file(exp_path, "surface = expgraph\nh = 0.2 0.1\nrho = 0.3\nquantities = H\nthreads = 1\n"
                         "estimators = tangent uniform@normal_max\n");
    char *run_good[] = {"harness", "run", exp_path, "--quiet", "-o", fresh};
    CHECK(cli_silent(ARGC(run_good), run_good) == 0);
    CHECK(read_file(fresh, now, sizeof now) > 0);
    /* Identical except the timing columns: compare the leading columns of row 1. */
    char *r1 = strchr(now, '\n'), *r2 = strchr(buf + sizeof buf / 2, '\n');
    CHECK(r1 && r2 && strncmp(r1, r2, 60) == 0);
    remove(exp_path);
    remove(fresh);
    remove(keep);
}


/* ---- write errors, outputs that are inputs, interrupted runs ----------------------- */

/* cli_main with standard output on /dev/full. */
static int cli_full(int argc, char **argv)
{
    fflush(stdout);
    int saved = dup(1), full = open("/dev/full", O_WRONLY);
    HX_ASSERT(saved >= 0 && full >= 0);
    dup2(full, 1);
    close(full);
    int rc = cli_main(argc, argv);
    fflush(stdout);
    clearerr(stdout);
    dup2(saved, 1);
    close(saved);
    return rc;
}

static void kill_job(const void *arg)
{
    char **av = (char **) arg;
    int ac = 0;
    while (av[ac])
        ac++;
    setenv("HX_TEST_KILL_AFTER", "2", 1);
    hx_set_quiet(1);
    cli_main(ac, av);
    _exit(5);   /* not reached: killed after the second row */
}

static void test_write_errors(void)
{
    char e[512], keep[512], tab[512], buf[1 << 15], now[1 << 15];
    tpath(e, "w.exp");
    write_file(e, "surface = expgraph\nh = 0.2 0.1\nestimators = tangent\nquantities = H\nthreads = 1\n");
    tpath(tab, "w.tsv");
    char *mk[] = {"harness", "run", e, "--quiet", "-o", tab};
    CHECK(cli_silent(ARGC(mk), mk) == 0);

    /* Standard output on /dev/full: exit 1 and one line with the reason. */
    char *list[] = {"harness", "list"};
    CHECK(cli_full(ARGC(list), list) == 1 && HAS("list: cannot write standard output") && HAS("No space left"));
    char *help[] = {"harness", "--help"};
    CHECK(cli_full(ARGC(help), help) == 1 && HAS("standard output"));
    char *rhelp[] = {"harness", "run", "--help"};
    CHECK(cli_full(ARGC(rhelp), rhelp) == 1 && HAS("run: cannot write standard output"));
    char *orders[] = {"harness", "orders", tab};
    CHECK(cli_full(ARGC(orders), orders) == 1 && HAS("orders: cannot write standard output"));
    char *run_out[] = {"harness", "run", e, "--quiet"};
    CHECK(cli_full(ARGC(run_out), run_out) == 1 && HAS("standard output") && HAS("No space left"));
    char *study_out[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent", "--h", "0.2", "--quiet"};
    CHECK(cli_full(ARGC(study_out), study_out) == 1 && HAS("standard output"));

    /* -o /dev/full: the file and the reason. */
    char *run_full[] = {"harness", "run", e, "--quiet", "-o", "/dev/full"};
    CHECK(cli_silent(ARGC(run_full), run_full) == 1 && HAS("cannot write /dev/full: No space left"));
    char *cell_full[] = {"harness", "run", e, "--quiet", "--cell", "/dev/full"};
    CHECK(cli_silent(ARGC(cell_full), cell_full) == 1 && HAS("/dev/full"));
    char *study_full[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent",
                          "--h", "0.2", "--quiet", "-o", "/dev/full"};
    CHECK(cli_silent(ARGC(study_full), study_full) == 1 && HAS("/dev/full"));
    char wcell[512];   /* a cell (per-vertex store) for table */
    tpath(wcell, "w.cell");
    char *mkcell[] = {"harness", "run", e, "--quiet", "--cell", wcell};
    CHECK(cli_silent(ARGC(mkcell), mkcell) == 0);
    char *table_full[] = {"harness", "table", "--study", e, "-o", "/dev/full", wcell};
    CHECK(cli_silent(ARGC(table_full), table_full) == 1 && HAS("/dev/full"));

    /* An output that is an input: refused, naming both, nothing changed. */
    read_file(e, buf, sizeof buf);
    char *self[] = {"harness", "run", e, "--quiet", "-o", e};
    CHECK(cli_silent(ARGC(self), self) == 1 && HAS("refusing to overwrite an input") && HAS("w.exp"));
    char *selfc[] = {"harness", "run", e, "--quiet", "--cell", e};
    CHECK(cli_silent(ARGC(selfc), selfc) == 1 && HAS("refusing to overwrite an input"));
    read_file(e, now, sizeof now);
    CHECK(strcmp(buf, now) == 0);
    read_file(tab, buf, sizeof buf);
    char *tself[] = {"harness", "table", "--study", e, "-o", tab, tab};
    CHECK(cli_silent(ARGC(tself), tself) == 1 && HAS("refusing to overwrite an input") && HAS("the cell"));
    char *tstudy[] = {"harness", "table", "--study", e, "-o", e, tab};
    CHECK(cli_silent(ARGC(tstudy), tstudy) == 1 && HAS("--study"));
    read_file(tab, now, sizeof now);
    CHECK(strcmp(buf, now) == 0);

    /* run's numbers through num.h. */
    char *thr[] = {"harness", "run", e, "--threads", "99999999999999999999"};
    CHECK(cli_silent(ARGC(thr), thr) == 1 && HAS("--threads") && HAS("'99999999999999999999'"));
    char *thr2[] = {"harness", "run", e, "--threads", " 2"};
    CHECK(cli_silent(ARGC(thr2), thr2) == 1 && HAS("--threads"));

    /* A run killed by SIGTERM after its second row: the previous file is intact and
     * no temporary is left; a stale temporary of a dead process is swept later.   */
    tpath(keep, "k.tsv");
    write_file(keep, "previous\n");
    char *kv[] = {"harness", "run", e, "--quiet", "-o", keep, NULL};
    pid_t pid = fork();
    HX_ASSERT(pid >= 0);
    if (pid == 0)
        kill_job(kv);
    int st;
    HX_ASSERT(waitpid(pid, &st, 0) == pid);
    CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGTERM);
    CHECK(read_file(keep, now, sizeof now) > 0 && strcmp(now, "previous\n") == 0);
    char host[128] = "localhost", stale[700];
    if (gethostname(host, sizeof host - 1) != 0)
        snprintf(host, sizeof host, "localhost");
    snprintf(stale, sizeof stale, "%s.tmp.%s.%ld", keep, host, (long) pid);   /* pid is dead */
    write_file(stale, "half a table\n");
    int before = dir_entries();
    char *again[] = {"harness", "run", e, "--quiet", "-o", keep};
    CHECK(cli_silent(ARGC(again), again) == 0);
    CHECK(!exists(stale) && dir_entries() == before - 1);
    remove(keep);
    remove(tab);
    remove(e);
}

/* ---- progress ------------------------------------------------------------------- */

typedef struct {
    int meshes, begins, ends, bad_order;
    double vertices;
    int open;
} counter;

static void count_mesh(void *ctx, const run_event *ev)
{
    counter *c = ctx;
    c->meshes++;
    c->bad_order |= ev->spec != NULL || ev->mesh != c->meshes - 1 || c->open;
}

static void count_cell(void *ctx, const run_event *ev, int done)
{
    counter *c = ctx;
    if (!done) {
        c->begins++;
        c->bad_order |= c->open || !ev->spec;
        c->open = 1;
    } else {
        c->ends++;
        c->bad_order |= !c->open;
        c->open = 0;
        c->vertices += (double) ev->vertices;
    }
}

static void test_progress(void)
{
    /* The estimate of a size's vertex count is the sampler's count (h and grid,
     * periodic and not). */
    static const char text[] = "surface = expgraph torus sphere\nh = 0.3 0.1 0.0375\nestimators = tangent\n";
    run_exp x;
    CHECK(run_parse_text("p.exp", text, &x) == HX_OK);
    int same = 1;
    for (int sfi = 0; sfi < x.nsurf; sfi++)
        for (int si = 0; si < x.nsize; si++) {
            samp_opts o = {.h = x.h[si], .rho = 0.0, .seed = 1};
            mesh *m = NULL;
            HX_ASSERT(samp_grid_mesh(x.surf[sfi], x.par[sfi], &o, &m, NULL) == HX_OK);
            same &= (double) m->nv == progress_vertices(&x, sfi, 0, si);
            mesh_free(m);
        }
    CHECK(same);
    run_exp g;
    CHECK(run_parse_text("g.exp", "surface = torus\ngrid = 7x9 12x5\nestimators = tangent\n", &g) == HX_OK);
    CHECK(progress_vertices(&g, 0, 0, 0) == 63.0 && progress_vertices(&g, 0, 0, 1) == 60.0);

    char d[16];
    CHECK(strcmp(progress_duration(12.4, d), "12s") == 0);
    CHECK(strcmp(progress_duration(187.0, d), "3m07s") == 0);
    CHECK(strcmp(progress_duration(3725.0, d), "1h02m") == 0);
    CHECK(strcmp(progress_duration((double) NAN, d), "--") == 0);

    /* The events of a study: one mesh event per mesh, begin/end pairs per estimator,
     * in order, and the work done adds up to the estimate the bar divides by.      */
    run_exp s;
    CHECK(run_parse_text("s.exp", "surface = expgraph\nh = 0.4 0.2\nseeds = 1 2\nrho = 0.2\n"
                         "estimators = tangent cotan_mixed uniform@normal_max\n", &s) == HX_OK);
    FILE *rows = tmpfile();
    HX_ASSERT(rows != NULL);
    counter c = {0};
    run_monitor mon = {count_mesh, count_cell, &c};
    run_sinks sk = {rows, NULL, NULL};
    CHECK(run_study_mon(&s, NULL, &sk, &mon) == HX_OK);
    CHECK(c.meshes == 4 && c.begins == 12 && c.ends == 12 && !c.bad_order && !c.open);
    double total = 3.0 * 2.0 * (progress_vertices(&s, 0, 0, 0) + progress_vertices(&s, 0, 0, 1));
    CHECK_CLOSE(c.vertices, total, 0.0);
    /* --only selects one estimator: a third of the work. */
    memset(&c, 0, sizeof c);
    rewind(rows);
    CHECK(run_study_mon(&s, "cotan_mixed", &sk, &mon) == HX_OK);
    CHECK(c.meshes == 4 && c.begins == 4 && c.ends == 4);

    /* Plain lines: one per mesh, with the mesh count and the share done. */
    FILE *log = tmpfile();
    HX_ASSERT(log != NULL);
    progress p;
    mon = progress_start(&p, PROGRESS_LINES, log, &s, NULL);
    CHECK(p.total == total);
    rewind(rows);
    CHECK(run_study_mon(&s, NULL, &sk, &mon) == HX_OK);
    progress_finish(&p);
    CHECK(p.done == total);
    rewind(log);
    char line[512], want_last[64];
    double v0 = progress_vertices(&s, 0, 0, 0), v1 = progress_vertices(&s, 0, 0, 1);
    snprintf(want_last, sizeof want_last, "[mesh 4/4, %3.0f%%,", 100.0 * (2.0 * v0 + v1) / (2.0 * (v0 + v1)));
    int nl = 0, first = 0, last = 0;
    while (fgets(line, sizeof line, log)) {
        nl++;
        first += strstr(line, "[mesh 1/4,   0%, -- left]") != NULL;
        last += strstr(line, want_last) != NULL;
    }
    CHECK(nl == 4 && first == 1 && last == 1);
    fclose(log);
    /* Bar mode to a file: one \r-line per estimator run, nothing with NONE. */
    log = tmpfile();
    HX_ASSERT(log != NULL);
    mon = progress_start(&p, PROGRESS_BAR, log, &s, "tangent");
    rewind(rows);
    CHECK(run_study_mon(&s, "tangent", &sk, &mon) == HX_OK);
    progress_finish(&p);
    rewind(log);
    int ncr = 0, cell = 0, ch;
    long len = 0;
    while ((ch = fgetc(log)) != EOF) {
        ncr += ch == '\r';
        len++;
    }
    rewind(log);
    char all[8192];
    size_t got = fread(all, 1, sizeof all - 1, log);
    all[got] = '\0';
    cell = strstr(all, "expgraph rho 0.2 h 0.2 seed 2 tangent@exact") != NULL;
    CHECK(ncr >= 5 && cell && !strchr(all, '\n'));
    fclose(log);
    log = tmpfile();
    mon = progress_start(&p, PROGRESS_NONE, log, &s, NULL);
    CHECK(mon.mesh == NULL && mon.cell == NULL);
    fclose(log);
    fclose(rows);
    CHECK(progress_auto(1, stderr) == PROGRESS_NONE);
}

/* ---- thread-count independence of every estimator -------------------------------- */

/* Run text's study into a string (malloc'd) with nthreads OpenMP threads. */
static char *study_rows(const run_exp *x, int nthreads)
{
#ifdef _OPENMP
    omp_set_num_threads(nthreads);
#else
    (void) nthreads;
#endif
    FILE *fp = tmpfile();
    HX_ASSERT(fp != NULL);
    run_sinks sk = {fp, NULL, NULL};
    int rc = run_study(x, NULL, &sk, 0);
    CHECK(rc == HX_OK);
    long n = ftell(fp);
    char *s = malloc((size_t) n + 1);
    HX_ASSERT(s != NULL);
    rewind(fp);
    size_t got = fread(s, 1, (size_t) n, fp);
    s[got] = '\0';
    fclose(fp);
    return s;
}

/* Compare two row sets field by field, skipping seconds, us_per_vertex and threads;
 * the threads field must read want_a and want_b.  Returns the mismatching rows.   */
static int compare_rows(char *a, char *b, int want_a, int want_b, int *rows)
{
    int bad = 0;
    *rows = 0;
    char *sa = NULL, *sb = NULL;
    char *la = strtok_r(a, "\n", &sa), *lb = strtok_r(b, "\n", &sb);
    for (; la && lb; la = strtok_r(NULL, "\n", &sa), lb = strtok_r(NULL, "\n", &sb)) {
        char *fa[40], *fb[40], *pa = NULL, *pb = NULL;
        int na = 0, nb = 0;
        for (char *t = strtok_r(la, "\t", &pa); t && na < 40; t = strtok_r(NULL, "\t", &pa))
            fa[na++] = t;
        for (char *t = strtok_r(lb, "\t", &pb); t && nb < 40; t = strtok_r(NULL, "\t", &pb))
            fb[nb++] = t;
        int row_bad = na != 29 || nb != 29;   /* every column but seconds, us_per_vertex, threads */
        for (int k = 0; k < 29 && !row_bad; k++)
            if ((k < 17 || k > 19) && strcmp(fa[k], fb[k]) != 0)
                row_bad = 1;
        if (*rows > 0 && !row_bad)
            row_bad = atoi(fa[19]) != want_a || atoi(fb[19]) != want_b;
        if (row_bad && bad++ < 5)
            printf("  rows differ: %s %s %s %s ...\n", na > 2 ? fa[0] : "?", na > 2 ? fa[1] : "?",
                   na > 2 ? fa[2] : "?", na > 5 ? fa[5] : "?");
        (*rows)++;
    }
    if (la || lb)
        bad++;
    return bad;
}

static void test_threads(void)
{
    /* Every estimator of every kind; those needing a normal with the exact one and
     * with Max's normals.                                                          */
    char specs[4096] = "";
    int nspec = 0;
    const int have_max = est_find("normal_max") != NULL;
    for (const estimator *const *e = est_registry; *e; e++) {
        const char *sources[2] = {"exact", "normal_max"};
        int ns = (*e)->needs_normal ? 1 + have_max : 1;
        for (int k = 0; k < ns; k++) {
            size_t len = strlen(specs);
            snprintf(specs + len, sizeof specs - len, "%s%s%s%s", nspec ? " " : "", (*e)->name,
                     (*e)->needs_normal ? "@" : "", (*e)->needs_normal ? sources[k] : "");
            nspec++;
        }
    }
    CHECK(nspec <= RUN_MAX);
    char text[5000];
    snprintf(text, sizeof text, "surface = expgraph\nh = 0.1 0.05\nrho = 0.3\nestimators = %s\n", specs);
    run_exp x;
    CHECK(run_parse_text("threads.exp", text, &x) == HX_OK);
    if (x.nspec != nspec)
        return;
#ifdef _OPENMP
    int old = omp_get_max_threads();
#endif
    char *one = study_rows(&x, 1), *two = study_rows(&x, 2);
#ifdef _OPENMP
    omp_set_num_threads(old);
    int want2 = 2;
#else
    int want2 = 1;
#endif
    int rows = 0, bad = compare_rows(one, two, 1, want2, &rows);
    CHECK(bad == 0);
    /* Header plus at least one row per (spec, size). */
    CHECK(rows >= 1 + 2 * nspec);
    free(one);
    free(two);
}

/* The outputs of e on m (normals n) with nthreads threads, in one block of 10 nv
 * doubles (n 3, H, K, k1, k2, d1 3), NaN where the kind yields nothing.            */
static double *estimate_all(const estimator *e, const mesh *m, const double *n, int nthreads)
{
    size_t nv = m->nv;
    double *b = malloc(10 * nv * sizeof *b);
    HX_ASSERT(b != NULL);
    for (size_t i = 0; i < 10 * nv; i++)
        b[i] = (double) NAN;
    est_out o = {0};
    int k = (int) e->kind;
    o.n = k == EST_NORMAL ? b : NULL;
    o.H = k == EST_MEAN || k == EST_TENSOR ? b + 3 * nv : NULL;
    o.K = k == EST_GAUSS || k == EST_TENSOR ? b + 4 * nv : NULL;
    o.k1 = k == EST_TENSOR ? b + 5 * nv : NULL;
    o.k2 = k == EST_TENSOR ? b + 6 * nv : NULL;
    o.d1 = k == EST_TENSOR ? b + 7 * nv : NULL;
#ifdef _OPENMP
    omp_set_num_threads(nthreads);
#else
    (void) nthreads;
#endif
    CHECK(est_compute_default(e, m, e->needs_normal ? n : NULL, &o) == HX_OK);
    return b;
}

/* Per vertex and bit for bit: every estimator, 1 thread against 3 threads. */
static void test_threads_bits(void)
{
    const surface *sf = surf_find("expgraph");
    double par[SURF_MAXPAR];
    HX_ASSERT(sf && surf_params(sf, NULL, par) == HX_OK);
    samp_opts so = {.h = 0.05, .rho = 0.3, .seed = 7};
    mesh *m = NULL;
    HX_ASSERT(samp_grid_mesh(sf, par, &so, &m, NULL) == HX_OK);
    double *exact = malloc(3 * m->nv * sizeof *exact);
    HX_ASSERT(exact != NULL);
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        sf->eval(par, m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(exact + 3 * i, p.n, sizeof p.n);
    }
    const estimator *nmax = est_find("normal_max");
    double *maxn = nmax ? estimate_all(nmax, m, NULL, 1) : NULL;
#ifdef _OPENMP
    int old = omp_get_max_threads();
#endif
    int bad = 0, runs = 0;
    for (const estimator *const *e = est_registry; *e; e++)
        for (int src = 0; src < ((*e)->needs_normal && maxn ? 2 : 1); src++) {
            const double *n = src ? maxn : exact;
            double *a = estimate_all(*e, m, n, 1), *b = estimate_all(*e, m, n, 3);
            runs++;
            if (memcmp(a, b, 10 * m->nv * sizeof *a) != 0 && bad++ < 5)
                printf("  %s%s: results depend on the thread count\n", (*e)->name, src ? "@normal_max" : "");
            free(a);
            free(b);
        }
#ifdef _OPENMP
    omp_set_num_threads(old);
#endif
    CHECK(bad == 0);
    CHECK(runs >= 2);
    free(maxn);
    free(exact);
    mesh_free(m);
}

/* ---- the template estimator ------------------------------------------------------ */

static double uniform_at0(mesh *m)
{
    const estimator *e = est_find("uniform");
    double *n = tu_normals(m), *H = malloc(m->nv * sizeof *H);
    HX_ASSERT(H != NULL);
    for (size_t i = 0; i < m->nv; i++)
        H[i] = 12345.0;
    est_out o = {0};
    o.H = H;
    CHECK(est_compute_default(e, m, n, &o) == HX_OK);
    double h0 = H[0];
    CHECK(isnan(H[1]));    /* a boundary vertex of the fan */
    free(n);
    free(H);
    return h0;
}

static void test_uniform(void)
{
    const estimator *e = est_find("uniform");
    CHECK(e != NULL);
    if (!e)
        return;
    CHECK(e->kind == EST_MEAN && e->needs_normal == 1 && strcmp(e->name, "uniform") == 0);

    /* Evenly spaced directions: sum e^{2i phi_j} = 0, so the mean of Euler's
     * kappa(phi) = H + D cos 2(phi - theta0) is H exactly (valence 5 and 6).      */
    const double k1 = 2.385, k2 = -0.7, th = 0.4, H = 0.5 * (k1 + k2), D = 0.5 * (k1 - k2);
    for (int deg = 5; deg <= 6; deg++) {
        double phi[6], kap[6];
        for (int j = 0; j < deg; j++) {
            phi[j] = 0.3 + 2.0 * HX_PI * j / deg;
            kap[j] = tu_euler_kappa(k1, k2, th, phi[j]);
        }
        mesh *m = tu_fan(deg, phi, kap, NULL);
        CHECK_CLOSE(uniform_at0(m), H, 1e-12);
        mesh_free(m);
    }
    /* Uneven directions: the uniform average is biased by exactly
     * D * mean_j cos 2(phi_j - theta0) (the reason for the paper's weights).      */
    double phi[5] = {0.0, 0.5, 1.0, 2.5, 4.0}, kap[5], bias = 0.0;
    for (int j = 0; j < 5; j++) {
        kap[j] = tu_euler_kappa(k1, k2, th, phi[j]);
        bias += D * cos(2.0 * (phi[j] - th)) / 5.0;
    }
    mesh *m = tu_fan(5, phi, kap, NULL);
    double got = uniform_at0(m);
    CHECK_CLOSE(got, H + bias, 1e-12);
    CHECK(fabs(got - H) > 0.1);
    mesh_free(m);

    /* Sphere of radius r, outward normals: every chord curvature is exactly 1/r. */
    const double r = 2.385;
    mesh *s = tu_sphere(2, r);
    double *n = malloc(3 * s->nv * sizeof *n), *Hs = malloc(s->nv * sizeof *Hs);
    HX_ASSERT(n && Hs && mesh_need_rings(s) == HX_OK);
    for (size_t i = 0; i < s->nv; i++) {
        vec3 u = v3_unit(v3_load(s->x + 3 * i));
        v3_store(n + 3 * i, u);
    }
    est_out o = {0};
    o.H = Hs;
    CHECK(est_compute_default(e, s, n, &o) == HX_OK);
    double worst = 0.0;
    for (size_t i = 0; i < s->nv; i++)
        worst = fmax(worst, isfinite(Hs[i]) ? fabs(Hs[i] - 1.0 / r) : INFINITY);
    CHECK_LE(worst, 1e-12);
    free(n);
    free(Hs);
    mesh_free(s);
}

/* ---- regressions found by fuzzing ------------------------------------------------- */

/* fuzz_mesh (timeout): a 4 x 3 grid with subnormal and huge coordinates.  With
 * normal_area normals, rusinkiewicz's 2 x 2 eigenproblem got subnormal entries on
 * which gsl_eigen_symmv (GSL 2.7) never returns.  Every estimator must finish.     */
static const char fuzz_mesh_subnormal[] =
    "ply\nformat ascii 1.0\nelement vertex 12\nproperty double x\nproperty double y\n"
    "property double z\nelement face 16\nproperty list uchar int vertex_indices\nend_header\n"
    "0.26749882862458735 0.0 -0.963558185417193\n"
    "7.968533639900863e+59 9.637494575802655e-163 1.042639106448004e-309\n"
    "3.47328271065196e-310 0.0 0.0\n"
    "3.2902921957428e-310 3.47328271065196e-310 3.47328271065196e-310\n"
    "1.28527038896e-312 1.35675105885e-312 1.332063670719509e-210\n"
    "0.0 0.0 1.35675105885e-312\n"
    "1.35675105885e-312 0.0 1.35675105885e-312\n"
    "3.47328271065196e-310 3.47328271065196e-310 3.47328271065196e-310\n"
    "3.47328271065196e-310 3.47328271065196e-310 3.47328271065196e-310\n"
    "3.47328271065196e-310 9.637494561295187e-163 3.47303525664504e-310\n"
    "0.0 0.963558185417193 1.0\n"
    "0.26749882862458735 0.963558185417193 1.0\n"
    "3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n"
    "3 4 5 9\n3 4 9 8\n3 5 6 10\n3 5 10 9\n3 6 7 11\n3 6 11 10\n3 7 4 8\n3 7 8 11\n";

/* fuzz_mesh (timeout): a PLY element without properties and a huge count; the
 * reader looped over its 10^11 empty records.                                     */
static const char fuzz_ply_empty_element[] =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
    "property double z\nelement junk 99999999999\nelement face 1\n"
    "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

/* The mesh of fuzz_mesh_subnormal, written as binary PLY to path and read back. */
static mesh *subnormal_mesh(const char *path)
{
    const char *p = strstr(fuzz_mesh_subnormal, "end_header\n") + 11;
    mesh *t = mesh_alloc(12, 16, 0);
    HX_ASSERT(t != NULL);
    for (int i = 0; i < 36; i++) {
        char *end;
        t->x[i] = strtod(p, &end);
        p = end;
    }
    for (int j = 0; j < 16; j++) {
        char *end;
        HX_ASSERT(strtol(p, &end, 10) == 3);
        p = end;
        for (int c = 0; c < 3; c++) {
            t->f[3 * j + c] = (int) strtol(p, &end, 10);
            p = end;
        }
    }
    HX_ASSERT(meshio_write_ply(path, t, NULL, 0, 0) == HX_OK);
    mesh_free(t);
    mesh *m = NULL;
    return meshio_read(path, &m) == HX_OK ? m : NULL;
}

/* Run fn(arg) in a child process with one thread and an alarm: 0 when it returned
 * in time, else 1 (hung or crashed), so that a hang cannot stop the suite.        */
static int bounded(void (*fn)(const void *), const void *arg, unsigned seconds)
{
    fflush(stdout);
    pid_t pid = fork();
    HX_ASSERT(pid >= 0);
    if (pid == 0) {
        alarm(seconds);
#ifdef _OPENMP
        omp_set_num_threads(1);
#endif
        fn(arg);
        _exit(0);
    }
    int status = 0;
    HX_ASSERT(waitpid(pid, &status, 0) == pid);
    return !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

typedef struct {
    const estimator *e;
    const mesh *m;
    const double *n;
} est_job;

static void run_est_job(const void *arg)
{
    const est_job *j = arg;
    free(estimate_all(j->e, j->m, j->n, 1));
}

/* Read a mesh file: accepted, or rejected with one line naming the file. */
static void read_job(const void *arg)
{
    const char *path = arg;
    mesh *m = NULL;
    int rc = meshio_read(path, &m);
    if (rc && (m != NULL || !strstr(hx_last_error(), path) || strchr(hx_last_error(), '\n')))
        _exit(3);
    mesh_free(m);
}

static void test_fuzz_regressions(void)
{
    /* Experiment texts: rejected with one line naming the file, or accepted. */
    static const struct {
        const char *text;
        int ok;
    } cases[] = {
        {"surface = expgraph\nh = 0.1\nestimators = tangent\n", 1},
        {"", 0},
        {"=\n", 0},
        {"surface = expgraph\nsurface = torus\n", 0},
        {"surface = torus\nh = 0.1\nestimators = tangent\numbilic = 2#-3\n", 1},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        run_exp x;
        int rc = run_parse_text("fuzz.exp", cases[i].text, &x);
        CHECK((rc == HX_OK) == cases[i].ok);
        if (rc)
            CHECK(strncmp(hx_last_error(), "fuzz.exp", 8) == 0 && !strchr(hx_last_error(), '\n'));
    }

    /* fuzz_exp (UBSan, run.c pool_add): every theta vertex skipped as near-umbilic
     * with two seeds pooled an empty error list (memcpy to a NULL pool).  The rows
     * must say: nothing measured, every interior vertex skipped.                   */
    run_exp x;
    CHECK(run_parse_text("fuzz.exp", "surface = torus\ngrid = 8x4\nseeds = 1 2\nestimators = taubin_quad\n"
                                     "quantities = theta\numbilic = 100\n", &x) == HX_OK);
    FILE *fp = tmpfile();
    HX_ASSERT(fp != NULL);
    run_sinks sk = {fp, NULL, NULL};
    CHECK(run_study(&x, NULL, &sk, 0) == HX_OK);
    rewind(fp);
    char line[1024];
    int rows = 0, empty = 0;
    while (fgets(line, sizeof line, fp)) {
        char *f[40], *save = NULL;
        int nf = 0;
        for (char *t = strtok_r(line, "\t\n", &save); t && nf < 40; t = strtok_r(NULL, "\t\n", &save))
            f[nf++] = t;
        if (nf != 29 || strcmp(f[0], "taubin_quad") != 0)
            continue;
        rows++;
        /* torus 8 x 4: 32 vertices, all interior (closed) */
        int pooled = strcmp(f[8], "all") == 0;
        empty += strcmp(f[7], "0") == 0 && atoi(f[16]) == (pooled ? 64 : 32) && strcmp(f[2], "theta") == 0;
    }
    fclose(fp);
    CHECK(rows == 3 && empty == 3);

    /* fuzz_mesh (timeout): every estimator finishes on the subnormal mesh.  Text
     * numbers below DBL_MIN are refused (num.h), so the mesh goes through binary
     * PLY, which keeps the bits; the ascii file is refused with its line named.  */
    char path[512];
    tpath(path, "fuzz_subnormal.ply");
    write_file(path, fuzz_mesh_subnormal);
    mesh *m = NULL;
    CHECK(meshio_read(path, &m) != HX_OK && HAS(":11:") && HAS("1.042639106448004e-309"));
    remove(path);
    m = subnormal_mesh(path);
    CHECK(m != NULL);
    remove(path);
    const estimator *na = est_find("normal_area");
    if (!m || !na)
        return;
    double *n = estimate_all(na, m, NULL, 1);
    for (const estimator *const *e = est_registry; *e; e++) {
        est_job job = {*e, m, n};
        int bad = bounded(run_est_job, &job, 5);
        CHECK(bad == 0);
        if (bad)
            printf("  %s did not finish in 5 s (or crashed) on the subnormal fuzz mesh\n", (*e)->name);
    }
    free(n);
    mesh_free(m);

    /* fuzz_mesh (timeout): the reader finishes on an empty element with a huge count. */
    tpath(path, "fuzz_empty_element.ply");
    write_file(path, fuzz_ply_empty_element);
    int bad = bounded(read_job, path, 5);
    CHECK(bad == 0);
    if (bad)
        printf("  meshio_read did not finish in 5 s (or failed badly) on a PLY element with no properties\n");
    remove(path);
}

void test_cli(void)
{
    snprintf(tdir, sizeof tdir, "/tmp/hx_cli_XXXXXX");
    HX_ASSERT(mkdtemp(tdir) != NULL);
    int quiet = hx_set_quiet(1);
#ifdef _OPENMP
    int threads = omp_get_max_threads(); /* --threads and the key threads persist */
#endif
    test_usage();
    test_bad_values();
    test_outputs();
    test_write_errors();
    test_progress();
    test_threads();
    test_threads_bits();
    test_uniform();
    test_fuzz_regressions();
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    hx_set_quiet(quiet);
    clean_dir();
}
