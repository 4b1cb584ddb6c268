/* test_figures.c: the figure styles and "harness plot" (group figures).
 *   - the palette has FIG_NPALETTE distinct colours and the dash patterns differ by
 *     normal source (none, exact, a normal estimator);
 *   - styles are stable: a frozen estimator keeps its slot whatever else is
 *     registered, and an estimator added later gets a slot beyond the frozen ones;
 *   - no two curves of any study of experiments/ share colour and dash;
 *   - plot on a tiny table writes a PNG and a PDF; a table without a required
 *     column fails naming it and leaves no figure;
 *   - study --plot writes the rows, the PNG and the PDF; a --plot path that is
 *     not .png is refused before the study runs.                                */
#include "cli.h"
#include "cmds.h"
#include "figure.h"
#include "hxtest.h"
#include "run.h"

#include "../estimators/estimator.h"
#include "hx.h"

#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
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

void test_figures(void)
{
    /* Distinct colours. */
    for (int i = 0; i < FIG_NPALETTE; i++)
        for (int j = i + 1; j < FIG_NPALETTE; j++)
            CHECK(strcmp(fig_palette[i], fig_palette[j]) != 0);
    /* Slots: frozen names keep their position; all registered names have one. */
    for (int k = 0; k < FIG_NFROZEN; k++)
        CHECK(fig_slot(fig_style_names[k]) == k);
    int extra = 0;
    for (const estimator *const *p = est_registry; *p; p++) {
        int s = fig_slot((*p)->name);
        CHECK(s >= 0);
        extra += s >= FIG_NFROZEN;
    }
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
                        snprintf(m, sizeof m, "%s: %s and %s share colour and dash", g.gl_pathv[f], x.spec[i].label,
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
}
