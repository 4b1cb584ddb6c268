/* test_figures.c: the figure styles and "harness plot" (group figures).
 *   - the palette has FIG_NPALETTE distinct colours and the dash patterns differ by
 *     normal source (none, exact, a normal estimator);
 *   - styles are stable: a frozen estimator keeps its slot whatever else is
 *     registered, and an estimator added later gets a slot beyond the frozen ones;
 *   - no two curves of any study of experiments/ share colour and dash;
 *   - plot on a tiny table writes a PNG and a PDF; a table without a required
 *     column fails naming it and leaves no figure;
 *   - study --plot writes the rows, the PNG and the PDF; a --plot path that is
 *     not .png is refused before the study runs;
 *   - mesh pictures of several dumps (test_picture_panels): two cells of a tiny
 *     Delaunay torus dumped by "harness dump --mesh 2" (and its --info row:
 *     torus, delaunay, mesh 2 of 2, the vertex count of the store) are drawn by
 *     "harness picture A.vtx B.vtx" as one PNG and one PDF, two panels with one
 *     colour bar whose symmetric limit is the 99th percentile of |error| over the
 *     interior corners of both dumps (recomputed here from the dump files), and
 *     five inputs are refused writing nothing;
 *   - the study key dump (test_dump_key): "SPEC ... mesh=N" gives the panels'
 *     spec indices and the mesh; an unknown estimator, a spec the study does not
 *     run, a spec twice, mesh=0, mesh beyond the study's meshes, mesh= twice, no
 *     spec and five specs are each refused with "FILE:LINE: dump: ...".          */
#include "cli.h"
#include "cmds.h"
#include "dump.h"
#include "figure.h"
#include "hxtest.h"
#include "run.h"

#include "../estimators/estimator.h"
#include "hx.h"

#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int magic(const char *path, const char *m)
{
    char b[8] = {0};
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    size_t n = fread(b, 1, strlen(m), fp);
    fclose(fp);
    return n == strlen(m) && memcmp(b, m, n) == 0;
}

/* ---- mesh pictures of several dumps ---------------------------------------------- */

static int cmp_abs(const void *a, const void *b)
{
    double x = *(const double *) a, y = *(const double *) b;
    return (x > y) - (x < y);
}

/* |error| at the interior corners a, b, c of every face of dump path (its lines
 * are a b c c), appended to v[*n] (cap).                                        */
static void dump_abs(const char *path, double *v, size_t *n, size_t cap)
{
    FILE *fp = fopen(path, "r");
    char line[512];
    int corner = 0;
    while (fp && fgets(line, sizeof line, fp)) {
        double x, y, z, e;
        int in;
        if (line[0] == '#' || sscanf(line, "%lf %lf %lf %lf %d", &x, &y, &z, &e, &in) != 5)
            continue;
        if (corner++ < 3 && in == 1 && isfinite(e) && *n < cap)
            v[(*n)++] = fabs(e);
        corner %= 4;
    }
    if (fp)
        fclose(fp);
}

static size_t count_in(const char *path, const char *what)
{
    FILE *fp = fopen(path, "r");
    char line[4096];
    size_t n = 0;
    while (fp && fgets(line, sizeof line, fp))
        n += strstr(line, what) != NULL;
    if (fp)
        fclose(fp);
    return n;
}

static void test_picture_panels(void)
{
    char dir[] = "/tmp/hxtest-pic-XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0);
        return;
    }
    char ep[128], cell[2][128], vtx[2][128], info[128], png[128], pdf[128], gp[128];
    snprintf(ep, sizeof ep, "%s/pic.exp", dir);
    FILE *fp = fopen(ep, "w");
    CHECK(fp != NULL);
    if (!fp)
        return;
    fputs("surface = torus\nsampler = delaunay\nh = 0.5 0.4\nestimators = tangent cotan_mixed\nquantities = H\n"
          "dump = tangent cotan_mixed mesh=2\n", fp);
    fclose(fp);
    run_exp x;
    CHECK(run_parse(ep, &x) == HX_OK);
    const char *names[2] = {"tangent", "cotan_mixed"};
    for (int k = 0; k < 2; k++) {
        snprintf(cell[k], sizeof cell[k], "%s/%s.cell", dir, names[k]);
        snprintf(vtx[k], sizeof vtx[k], "%s/%s.vtx", dir, names[k]);
        FILE *fs = fopen(cell[k], "wb");
        run_cell_sinks ck = {fs, NULL, cell[k]};
        CHECK(fs && run_cell_mon(&x, names[k], &ck, NULL) == HX_OK);
        if (fs)
            fclose(fs);
        char *av[] = {"dump", cell[k], "--mesh", "2", "-o", vtx[k], NULL};
        CHECK(cmd_dump(6, av) == 0);
    }
    snprintf(info, sizeof info, "%s/mesh.tsv", dir);
    char *ai[] = {"dump", cell[0], "--mesh", "2", "--info", info, NULL};
    CHECK(cmd_dump(6, ai) == 0);
    samp_info si;
    CHECK(run_plan_mesh(&x, 0, 0, 1, &si) == HX_OK);
    char want[128];
    snprintf(want, sizeof want, "pic\ttangent@exact\tH\t2\t2\ttorus\tdelaunay\tnone\t0\t0\t1\t0.4\t");
    CHECK(count_in(info, want) == 1);
    CHECK(count_in(info, "study\tspec\tquantity\tmesh\tnmesh\tsurface\tsampler") == 1);
    /* the two panels on one scale */
    snprintf(png, sizeof png, "%s/pic.png", dir);
    snprintf(pdf, sizeof pdf, "%s/pic.pdf", dir);
    snprintf(gp, sizeof gp, "%s/pic.gp", dir);
    char *ap[] = {"picture", vtx[0], vtx[1], "--title", "two panels", "--script", gp, "-o", png, NULL};
    CHECK(cmd_picture(9, ap) == 0);
    CHECK(magic(png, "\x89PNG"));
    CHECK(magic(pdf, "%PDF"));
    CHECK(count_in(gp, "set multiplot title") == 2);   /* PNG and PDF */
    CHECK(count_in(gp, "splot $T0") == 2 && count_in(gp, "splot $T1") == 2);
    CHECK(count_in(gp, "set colorbox vertical") == 2); /* one bar per figure, */
    CHECK(count_in(gp, "unset colorbox") == 2);        /* not on the first panel */
    CHECK(count_in(gp, "tangent@exact: error of H") == 2 && count_in(gp, "cotan_mixed: error of H") == 2);
    size_t cap = 1u << 18, n = 0;
    double *v = malloc(cap * sizeof *v), lo = 0, hi = 0;
    if (v) {
        dump_abs(vtx[0], v, &n, cap);
        size_t n0 = n;
        dump_abs(vtx[1], v, &n, cap);
        CHECK(n0 > 100 && n > n0);
        qsort(v, n, sizeof *v, cmp_abs);
        double lim = v[(size_t) floor(0.99 * (double) (n - 1) + 0.5)];
        FILE *g = fopen(gp, "r");
        char line[4096];
        int got = 0;
        while (g && fgets(line, sizeof line, g))
            if (!got && sscanf(line, "set cbrange [%lf:%lf]", &lo, &hi) == 2)
                got = 1;
        if (g)
            fclose(g);
        CHECK(got);
        CHECK_CLOSE(hi, lim, 1e-6 * lim);
        CHECK_CLOSE(lo, -lim, 1e-6 * lim);
        /* the first panel alone has its own, smaller or larger, limit: the scale
         * above really pools both */
        qsort(v, n0, sizeof *v, cmp_abs);
        CHECK(fabs(v[(size_t) floor(0.99 * (double) (n0 - 1) + 0.5)] - lim) > 1e-3 * lim);
        free(v);
    }
    unlink(png);
    unlink(pdf);
    /* five inputs: refused, nothing written */
    char *a5[] = {"picture", vtx[0], vtx[1], vtx[0], vtx[1], vtx[0], "-o", png, NULL};
    int old = hx_set_quiet(1);
    CHECK(cmd_picture(8, a5) == 2);
    hx_set_quiet(old);
    CHECK(access(png, F_OK) != 0 && access(pdf, F_OK) != 0);
    const char *files[] = {cell[0], cell[1], vtx[0], vtx[1], info, gp, ep};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        unlink(files[i]);
    char mc[160];
    snprintf(mc, sizeof mc, "%s/meshes", dir);
    rmdir(mc);
    rmdir(dir);
}

/* The study key dump: one good case and every refusal with FILE:LINE. */
static void dump_refused(const char *val, const char *want)
{
    char text[512];
    snprintf(text, sizeof text, "surface = torus\nsampler = delaunay\nh = 0.5 0.4\nestimators = tangent cotan_mixed\n"
             "quantities = H\ndump = %s\n", val);
    static run_exp x;
    int old = hx_set_quiet(1);
    int rc = run_parse_text("k.exp", text, &x);
    hx_set_quiet(old);
    CHECK(rc == HX_EINVAL);
    CHECK(strstr(hx_last_error(), "k.exp:6: dump") != NULL);
    if (!strstr(hx_last_error(), want)) {
        fprintf(stderr, "  dump = %s: got '%s', want '%s'\n", val, hx_last_error(), want);
        CHECK(0);
    }
}

static void test_dump_key(void)
{
    static run_exp x;
    CHECK(run_parse_text("k.exp", "surface = torus\nsampler = delaunay\nh = 0.5 0.4\n"
                         "estimators = tangent cotan_mixed\ndump = cotan_mixed, tangent@exact mesh=2\n", &x) == HX_OK);
    int idx[DUMP_MAXSPEC], n = 0;
    uint32_t m = 0;
    CHECK(dump_spec_list(&x, "k.exp", idx, &n, &m) == HX_OK);
    CHECK(n == 2 && idx[0] == 1 && idx[1] == 0 && m == 2);
    /* run_is_dump (run_study's dump): every listed spec, by its text or label */
    CHECK(run_is_dump(&x, "cotan_mixed") && run_is_dump(&x, "tangent") && run_is_dump(&x, "tangent@exact"));
    CHECK(run_parse_text("k.exp", "surface = torus\nh = 0.5\nestimators = tangent\ndump = tangent\n", &x) == HX_OK);
    CHECK(dump_spec_list(&x, "k.exp", idx, &n, &m) == HX_OK && n == 1 && idx[0] == 0 && m == 1);
    CHECK(run_is_dump(&x, "tangent"));
    CHECK(run_parse_text("k.exp", "surface = torus\nh = 0.5\nestimators = tangent cotan_mixed\n", &x) == HX_OK);
    CHECK(!run_is_dump(&x, "tangent") && !run_is_dump(&x, "cotan_mixed"));
    dump_refused("tangnet", "did you mean tangent");
    dump_refused("tangent jet3", "'jet3' is not one of the study's estimators (tangent@exact cotan_mixed)");
    dump_refused("tangent tangent@exact", "twice");
    dump_refused("tangent mesh=0", "'mesh=0': the study has 2 meshes; give mesh=1..2");
    dump_refused("tangent mesh=3", "'mesh=3': the study has 2 meshes");
    dump_refused("tangent mesh=two", "'mesh=two'");
    dump_refused("tangent mesh=1 mesh=2", "mesh= given twice");
    dump_refused("mesh=1", "no estimator spec");
    dump_refused("tangent cotan_mixed tangent@normal_max cotan_voronoi uniform", "more than");
}

void test_figures(void)
{
    /* Distinct colours. */
    for (int i = 0; i < FIG_NPALETTE; i++)
        for (int j = i + 1; j < FIG_NPALETTE; j++)
            CHECK(strcmp(fig_palette[i], fig_palette[j]) != 0);
    /* Slots: frozen names keep their position; all registered names have one. */
    for (int k = 0; k < FIG_NFROZEN; k++)
        CHECK(fig_slot(fig_style_names[k]) == k);
    for (const estimator *const *p = est_registry; *p; p++)
        CHECK(fig_slot((*p)->name) >= 0);
    CHECK(fig_slot("no_such_estimator") == -1);
    CHECK(fig_slot("jet3(rings=3)") == fig_slot("jet3"));
    /* Dash by source. */
    fig_style a, b, c;
    fig_style_of("tangent", "exact", &a);
    fig_style_of("tangent", "normal_max", &b);
    fig_style_of("cotan_mixed", "-", &c);
    CHECK(a.dash == 1 && b.dash >= 2 && c.dash == 0 && strcmp(a.color, b.color) == 0);
    CHECK(strcmp(a.color, c.color) != 0);
    /* Every normal source has its own dash pattern. */
    for (const estimator *const *p = est_registry; *p; p++)
        for (const estimator *const *q = p + 1; *q; q++) {
            fig_style sp, sq;
            fig_style_of("tangent", (*p)->name, &sp);
            fig_style_of("tangent", (*q)->name, &sq);
            CHECK(strcmp(sp.dt, sq.dt) != 0);
        }
    /* gnuplot takes at most 8 elements in a dash pattern ("too many pattern elements"). */
    for (const estimator *const *p = est_registry; *p; p++) {
        fig_style sp;
        fig_style_of("tangent", (*p)->name, &sp);
        int commas = 0;
        for (const char *t = sp.dt; *t; t++)
            commas += *t == ',';
        CHECK(commas <= 7);
    }
    /* Every study's curves: distinct (colour, dash). */
    glob_t g;
    int nstudy = 0;
    if (glob("experiments/*.exp", 0, NULL, &g) == 0) {
        for (size_t f = 0; f < g.gl_pathc; f++) {
            static run_exp x;
            int old = hx_set_quiet(1);
            int rc = run_parse(g.gl_pathv[f], &x);
            hx_set_quiet(old);
            if (rc)
                continue;
            nstudy++;
            for (int i = 0; i < x.nspec; i++)
                for (int j = i + 1; j < x.nspec; j++) {
                    fig_style si, sj;
                    fig_style_of(x.spec[i].e->name, est_spec_source(&x.spec[i]), &si);
                    fig_style_of(x.spec[j].e->name, est_spec_source(&x.spec[j]), &sj);
                    int same = strcmp(si.color, sj.color) == 0 && si.dash == sj.dash;
                    if (same && strcmp(x.spec[i].label, x.spec[j].label) != 0) {
                        char m[512];
                        snprintf(m, sizeof m, "%.200s: %.140s and %.140s share colour and dash", g.gl_pathv[f], x.spec[i].label,
                                 x.spec[j].label);
                        hxt_fail_msg(__FILE__, __LINE__, m);
                    } else {
                        CHECK(1);
                    }
                }
        }
        globfree(&g);
    }
    CHECK(nstudy >= 5);
    /* plot on a tiny table. */
    char dir[] = "/tmp/hxtest-fig-XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0);
        return;
    }
    char tab[256], png[256], pdf[256], bad[256];
    snprintf(tab, sizeof tab, "%s/t.tsv", dir);
    snprintf(png, sizeof png, "%s/t.png", dir);
    snprintf(pdf, sizeof pdf, "%s/t.pdf", dir);
    snprintf(bad, sizeof bad, "%s/bad.tsv", dir);
    FILE *fp = fopen(tab, "w");
    fprintf(fp, "# provenance: test\nestimator\tnormals\tquantity\tsurface\trho\th\tseed\trms\tmedian\tp99\tmax\tnonfinite\n");
    double h[3] = {0.1, 0.05, 0.025};
    for (int i = 0; i < 3; i++) {
        fprintf(fp, "tangent\texact\tH\texpgraph\t0.3\t%g\t1\t%g\t%g\t%g\t%g\t%d\n", h[i], h[i], h[i] / 2, h[i] * 2,
                h[i] * 3, i);
        fprintf(fp, "cotan_mixed\t-\tH\texpgraph\t0.3\t%g\t1\t0.1\t0.05\tnan\t0.3\t0\n", h[i]);
        fprintf(fp, "stable_mean\texact\tH\texpgraph\t0.3\t%g\t1\t%g\t1e-15\t1e-15\t1e-15\t0\n", h[i], 1e-14 * h[i]);
    }
    fclose(fp);
    char *argv[] = {"plot", tab, "--stat", "all", "-o", png, NULL};
    CHECK(cmd_plot(6, argv) == 0);
    CHECK(magic(png, "\x89PNG"));
    CHECK(magic(pdf, "%PDF"));
    unlink(png);
    unlink(pdf);
    fp = fopen(bad, "w");
    fprintf(fp, "estimator\tnormals\tquantity\th\tseed\nx\t-\tH\t0.1\t1\n");
    fclose(fp);
    char *argv2[] = {"plot", bad, "-o", png, NULL};
    int old = hx_set_quiet(1);
    CHECK(cmd_plot(4, argv2) == 1);
    hx_set_quiet(old);
    CHECK(strstr(hx_last_error(), "no statistic column") != NULL);
    CHECK(access(png, F_OK) != 0 && access(pdf, F_OK) != 0);
    /* study --plot: the rows and their figure; a --plot that is not .png is
     * refused before anything runs, leaving no table.                         */
    char *argv3[] = {"harness", "study", "--surface", "expgraph", "--estimators", "tangent,cotan_mixed",
                     "--h", "0.2,0.1", "--rho", "0.3", "--quantities", "H", "--quiet", "-o", tab,
                     "--plot", png, NULL};
    CHECK(cli_main(17, argv3) == 0);
    CHECK(access(tab, F_OK) == 0);
    CHECK(magic(png, "\x89PNG"));
    CHECK(magic(pdf, "%PDF"));
    unlink(tab);
    unlink(png);
    unlink(pdf);
    argv3[16] = bad;
    old = hx_set_quiet(1);
    CHECK(cli_main(17, argv3) == 1);
    hx_set_quiet(old);
    CHECK(strstr(hx_last_error(), "must be a .png path") != NULL);
    CHECK(access(tab, F_OK) != 0);
    unlink(tab);
    unlink(bad);
    rmdir(dir);
    test_picture_panels();
    test_dump_key();
}
