/* test_report.c: the report filler (cmd_report.c), the fitted orders with their
 * uncertainty (orders.c) and the provenance line (provenance.c); group "report".
 *
 *   - a placeholder whose row, column or table is missing, or that matches two rows,
 *     fails naming the placeholder, and nothing is written;
 *   - the real templates scripts/report/{10-fig4-top,30-table1,50-sphere,
 *     76-fitted-normals}.md.in on
 *     synthetic tables whose errors are exact powers of h: each comparative sentence
 *     appears, and flipping its condition in the table drops or changes it;
 *   - no number is typed in template prose: every digit outside {{ }} and outside
 *     directive lines is part of an identifier (fig4-top, jet3) or of a whitelisted
 *     citation literal ("Table 1", "Theorem 2.2", ...);
 *   - orders: e = C h^p gives p to round-off with zero standard error; a coarse size
 *     off the asymptotic line is dropped by the rule; the seed spread is the range
 *     of the single seeds' slopes;
 *   - provenance: SOURCE_DATE_EPOCH fixes the date.
 * bin/test runs from the repository root (the templates are read from there).    */
#include "hx.h"
#include "hxtest.h"
#include "orders.h"
#include "provenance.h"
#include "report.h"

#include <ctype.h>
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[64];

static void put(const char *name, const char *text)
{
    char p[128];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

/* Fill a template text; returns the output (malloc'd) or NULL on error. */
static char *fill(const char *text)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    int old = hx_set_quiet(1);
    int rc = report_fill_text("test.md.in", text, dir, m, NULL);
    hx_set_quiet(old);
    fclose(m);
    if (rc) {
        free(buf);
        return NULL;
    }
    return buf;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    int ch;
    while ((ch = fgetc(f)) != EOF)
        fputc(ch, m);
    fclose(f);
    fclose(m);
    return buf;
}

static char *fill_file(const char *tmpl)
{
    char *t = slurp(tmpl);
    if (!t)
        return NULL;
    char *o = fill(t);
    free(t);
    return o;
}

static void test_missing(void)
{
    put("t.tsv", "estimator\tnormals\th\trms\n"
                 "tangent\texact\t0.1\t0.5\n"
                 "tangent\texact\t0.05\t0.25\n"
                 "cotan\t-\t0.1\tnan\n");
    char *o = fill("% table T t.tsv\nx {{T.rms[estimator=tangent, h=0.05]}} y {{T.rms[estimator=cotan] | .2f}}\n");
    CHECK(o && strcmp(o, "x 0.25 y -\n") == 0);
    free(o);
    o = fill("% table T t.tsv\nvalue {{T.rms[estimator=nosuch, h=0.1]}}\n");
    CHECK(o == NULL && strstr(hx_last_error(), "{{T.rms[estimator=nosuch, h=0.1]}}") &&
          strstr(hx_last_error(), "test.md.in:2") && strstr(hx_last_error(), "no row"));
    free(o);
    o = fill("% table T t.tsv\nvalue {{T.p99[estimator=tangent, h=0.1]}}\n");
    CHECK(o == NULL && strstr(hx_last_error(), "{{T.p99[estimator=tangent, h=0.1]}}") &&
          strstr(hx_last_error(), "no column 'p99'"));
    free(o);
    o = fill("% table T t.tsv\nvalue {{T.rms[estimator=tangent]}}\n");
    CHECK(o == NULL && strstr(hx_last_error(), "2 rows"));
    free(o);
    o = fill("% table T nosuch.tsv\nvalue\n");
    CHECK(o == NULL && strstr(hx_last_error(), "nosuch.tsv"));
    free(o);
    o = fill("% optional T nosuch-*.tsv\nvalue {{T.rms[h=1]}}\n");
    CHECK(o && o[0] == '\0');   /* an optional table that does not exist: no section */
    free(o);
    o = fill("% table T t.tsv\n% if T.rms[estimator=tangent, h=@min] < 0.3\nsmall\n% else\nlarge\n% endif\n"
             "{{argmax(T.rms, h)}} {{count(T[normals=exact])}} {{rank(T.rms, 0.3)}}\n");
    CHECK(o && strcmp(o, "small\n0.1 2 2\n") == 0);
    free(o);
}

/* ---- synthetic study tables ---------------------------------------------------- */

static const double hs[] = {0.128, 0.064, 0.032, 0.016, 0.008, 0.004};
enum { NH = 6 };

typedef struct {
    const char *est, *src, *q;
    double c_med, p_med, c_rms, p_rms, c_max;   /* median = c h^p, rms = c h^p, max = c_max rms */
} curve;

static void write_study(const char *name, const char *surf, const curve *cv, int n, int seeds)
{
    char p[128];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (!f)
        return;
    fprintf(f, "estimator\tnormals\tquantity\tsurface\trho\th\tvertices\tmeasured\tseed\trms\tmax\tmedian\tp99\t"
               "nonfinite\tnonfinite_boundary\tsampler\tnoise\tsigma\tnoise_power\n");
    for (int k = 0; k < n; k++)
        for (int s = 0; s <= seeds; s++)
            for (int i = 0; i < NH; i++) {
                double h = hs[i], wob = s ? 1.0 + 0.01 * s * (i % 2) : 1.0;
                double med = cv[k].c_med * pow(h, cv[k].p_med) * wob, rms = cv[k].c_rms * pow(h, cv[k].p_rms) * wob;
                char sd[8];
                snprintf(sd, sizeof sd, "%d", s);
                fprintf(f, "%s\t%s\t%s\t%s\t0.3\t%g\t%d\t%d\t%s\t%.9e\t%.9e\t%.9e\t%.9e\t0\t10\tgrid\tnone\t0\t1\n",
                        cv[k].est, cv[k].src, cv[k].q, surf, h, (int) (1.0 / (h * h)), (int) (0.9 / (h * h)),
                        s ? sd : "all", rms, cv[k].c_max * rms, med, 3 * med);
            }
    fclose(f);
}

static void test_fig4_top(void)
{
    curve cv[] = {{"tangent", "exact", "H", 0.01, 1, 1, 0.3, 1000},
                  {"cotan_mixed", "-", "H", 0.005, 0, 0.07, 0, 10},
                  {"stable_mean", "exact", "H", 0.005, 1, 0.05, 1, 10},
                  {"euler_fit", "exact", "H", 0.005, 1, 0.05, 1, 10},
                  {"tangent", "normal_max", "H", 0.005, 0, 5, 0, 1000}};
    write_study("fig4-top.tsv", "expgraph", cv, 5, 2);
    const char *tm = "scripts/report/10-fig4-top.md.in";
    char *o = fill_file(tm);
    CHECK(o && strstr(o, "so the claim holds for the bulk of the vertices"));
    CHECK(o && strstr(o, "The tangent weights' RMS, however, has order 0.30"));
    CHECK(o && strstr(o, "- stable_mean@exact converges at order 1 in RMS too"));
    CHECK(o && strstr(o, "- euler_fit@exact converges at order 1 in RMS too"));
    CHECK(o && strstr(o, "so the one-ring method does not converge"));
    free(o);
    /* flipped: cotangent converges, tangent's RMS follows its median, euler_fit's RMS
     * order is one half, Max's normals converge */
    cv[1].p_med = 1;
    cv[0].p_rms = 1;
    cv[3].p_rms = 0.5;
    cv[4].p_med = 1;
    write_study("fig4-top.tsv", "expgraph", cv, 5, 2);
    o = fill_file(tm);
    CHECK(o && !strstr(o, "so the claim holds") && strstr(o, "Ours does not match it within"));
    CHECK(o && !strstr(o, "RMS, however"));
    CHECK(o && strstr(o, "- stable_mean@exact converges") && !strstr(o, "- euler_fit@exact converges"));
    CHECK(o && !strstr(o, "does not converge (tangent@normal_max"));
    free(o);
}

static void test_sphere(void)
{
    curve cv[] = {{"stable_mean", "normal_max", "H", 1e-17, -2, 1e-17, -2, 10},
                  {"cotan_voronoi", "-", "H", 0.1, 2, 0.1, 0, 10},
                  {"cotan_mixed", "-", "H", 0.3, 0, 0.3, 0, 10}};
    write_study("sphere.tsv", "sphere", cv, 3, 2);
    const char *tm = "scripts/report/50-sphere.md.in";
    char *o = fill_file(tm);
    CHECK(o && strstr(o, "- stable_mean@normal_max (H) is exact to round-off") &&
          strstr(o, "The round-off grows as h falls") && !strstr(o, "It stays at that level"));
    CHECK(o && strstr(o, "converges in the median") && strstr(o, "do not converge on this perturbed mesh"));
    free(o);
    cv[0].p_rms = cv[0].p_med = 0;   /* flipped: the round-off stays */
    cv[0].c_rms = cv[0].c_med = 1e-12;
    cv[1].p_med = 0;                 /* the Voronoi median no longer converges */
    cv[1].p_rms = 2;                 /* its RMS does */
    write_study("sphere.tsv", "sphere", cv, 3, 2);
    o = fill_file(tm);
    CHECK(o && strstr(o, "It stays at that level") && !strstr(o, "The round-off grows"));
    CHECK(o && !strstr(o, "converges in the median") && !strstr(o, "do not converge on this perturbed mesh"));
    free(o);
}

static void write_table1(double taubin_h, double gi_secs, double tg_k, double sm_secs)
{
    char t[2048];
    snprintf(t, sizeof t,
             "estimator\tnormals\trms_H\trms_K\trms_theta\tseconds\tus_per_vertex\tnonfinite\tvertices\trho\n"
             "taubin\texact\t%g\t0.38\t0.16\t0.005\t1.2\t0\t3969\t0\n"
             "taubin_quad\texact\t0.0008\t0.11\t0.12\t0.002\t0.5\t0\t3969\t0\n"
             "gi_cubic\texact\t0.003\t0.004\t0.001\t%g\t7\t0\t3969\t0\n"
             "tangent_gauss\texact\tnan\t%g\tnan\t0.001\t0.3\t0\t3969\t0\n"
             "stable_mean\texact\t0.0004\tnan\tnan\t%g\t30\t0\t3969\t0\n",
             taubin_h, gi_secs, tg_k, sm_secs);
    put("table1.tsv", t);
}

static void test_table1(void)
{
    const char *tm = "scripts/report/30-table1.md.in";
    write_table1(0.082, 0.03, 0.040, 0.12);
    char *o = fill_file(tm);
    CHECK(o && strstr(o, "Classic Taubin matches the paper's three errors to within 5 percent"));
    CHECK(o && strstr(o, "most likely comes from Theorem 3.3"));
    CHECK(o && strstr(o, "the slowest is stable_mean") && !strstr(o, "As in the paper, the cubic fit is the slowest"));
    CHECK(o && strstr(o, "| tangent_gauss | - | - | - | - | 0.04 |"));   /* "-" for what a method does not give */
    free(o);
    write_table1(0.1, 0.5, 0.2, 0.12);   /* flipped: Taubin off by a fifth, K far off, the cubic fit slowest */
    o = fill_file(tm);
    CHECK(o && !strstr(o, "Classic Taubin matches") && strstr(o, "Classic Taubin does not match the paper"));
    CHECK(o && !strstr(o, "most likely comes from Theorem 3.3"));
    CHECK(o && strstr(o, "As in the paper, the cubic fit is the slowest method of the table"));
    free(o);
}

/* ---- no typed numbers in the templates' prose ---------------------------------- */

static const char *const whitelist[] = {
    "Figure 4", "Fig. 4", "Table 1", "Theorems 2.2 and 2.3", "Theorem 2.2", "Theorem 2.3", "Theorem 3.3",
    "Corollary 3.4", "Definition 2.1", "Sec. 2", "Sec. 3.3", "Sec. 4.1", "Section 2", "2007", NULL};

/* The first typed number of a prose line (NULL if none): placeholders, whitelisted
 * literals and identifiers (a token with a letter: fig4-top, jet3, k1) removed.   */
static const char *typed_number(char *s)
{
    for (char *o; (o = strstr(s, "{{"));) {
        char *e = strstr(o, "}}");
        if (!e)
            return o;
        memset(o, ' ', (size_t) (e + 2 - o));
    }
    for (int w = 0; whitelist[w]; w++)
        for (char *p; (p = strstr(s, whitelist[w]));)
            memset(p, ' ', strlen(whitelist[w]));
    for (char *p = s; *p;) {
        if (!(isalnum((unsigned char) *p) || *p == '_')) {
            p++;
            continue;
        }
        char *b = p;
        int letter = 0, digit = 0;
        while (*p && (isalnum((unsigned char) *p) || *p == '_' || *p == '-' || *p == '.') &&
               !(*p == '.' && !isalnum((unsigned char) p[1]))) {
            letter |= isalpha((unsigned char) *p) || *p == '_';
            digit |= isdigit((unsigned char) *p);
            p++;
        }
        if (digit && !letter)
            return b;
    }
    return NULL;
}

static void test_no_typed_numbers(void)
{
    glob_t g;
    if (glob("scripts/report/*.md.in", 0, NULL, &g) != 0 || g.gl_pathc == 0) {
        hxt_fail_msg(__FILE__, __LINE__, "no scripts/report/*.md.in (run bin/test from the repository root)");
        return;
    }
    int bad = 0;
    for (size_t i = 0; i < g.gl_pathc; i++) {
        FILE *f = fopen(g.gl_pathv[i], "r");
        char line[4096];
        for (int ln = 1; f && fgets(line, sizeof line, f); ln++) {
            if (line[0] == '%')
                continue;
            const char *n = typed_number(line);
            if (n) {
                printf("FAIL: %s:%d: a number typed in prose: '%.12s'\n", g.gl_pathv[i], ln, n);
                bad++;
            }
        }
        if (f)
            fclose(f);
    }
    CHECK(bad == 0);
    char probe[] = "order 1.00 here";   /* the checker itself catches a typed number */
    CHECK(typed_number(probe) != NULL);
    char ok[] = "see fig4-top.png, Table 1, jet3 and {{T.rms[h=0.004]}}";
    CHECK(typed_number(ok) == NULL);
    globfree(&g);
}

/* ---- orders ------------------------------------------------------------------ */

static void test_orders(void)
{
    char p[128];
    snprintf(p, sizeof p, "%s/o.tsv", dir);
    FILE *f = fopen(p, "w");
    if (!f)
        return;
    fprintf(f, "estimator\tnormals\tquantity\tsurface\trho\th\tseed\trms\tmedian\n");
    for (int i = 0; i < NH; i++) {   /* curve a: exact power laws, pooled and two seeds */
        double h = hs[i];
        fprintf(f, "a\t-\tH\ts\t0\t%g\tall\t%.17g\t%.17g\n", h, 2 * pow(h, 1.5), 3 * pow(h, 2.0));
        fprintf(f, "a\t-\tH\ts\t0\t%g\t1\t%.17g\t%.17g\n", h, 2 * pow(h, 1.5), 3 * pow(h, 2.0));
        fprintf(f, "a\t-\tH\ts\t0\t%g\t2\t%.17g\t%.17g\n", h, 2 * pow(h, 1.5), 3 * pow(h, 2.5));
        /* curve b: order two, but the coarsest size sits off the line (pre-asymptotic) */
        double mb = i == 0 ? 0.5 * 0.064 * 0.064 * 4 : pow(h, 2.0);
        fprintf(f, "b\t-\tH\ts\t0\t%g\tall\t%.17g\t%.17g\n", h, mb, mb);
    }
    fclose(f);
    ord_fit *fits;
    size_t n;
    CHECK(ord_fit_file(p, "h", &fits, &n) == HX_OK && n == 2);
    if (n == 2) {
        CHECK_CLOSE(fits[0].rms, 1.5, 1e-12);
        CHECK_CLOSE(fits[0].med, 2.0, 1e-12);
        CHECK_LE(fits[0].med_se, 1e-12);
        CHECK(fits[0].fitted_med == NH && fits[0].sizes == NH && fits[0].dropped == 0);
        CHECK_CLOSE(fits[0].x_hi, 0.128, 1e-12);
        CHECK_CLOSE(fits[0].x_lo, 0.004, 1e-12);
        CHECK(fits[0].nseed == 2);
        CHECK_CLOSE(fits[0].med_seed_lo, 2.0, 1e-12);
        CHECK_CLOSE(fits[0].med_seed_hi, 2.5, 1e-12);
        CHECK(fits[1].dropped == 1 && fits[1].fitted_med == NH - 1);
        CHECK_CLOSE(fits[1].med, 2.0, 1e-12);
        CHECK_CLOSE(fits[1].x_hi, 0.064, 1e-12);
        char line[512];
        ord_format(&fits[1], "h", line, sizeof line);
        CHECK(strstr(line, "5 of 6 sizes") != NULL);
    }
    free(fits);
    /* a noisy line: the standard error is that of the textbook formula */
    f = fopen(p, "w");
    if (!f)
        return;
    const double e[] = {1.0, 0.55, 0.2, 0.13};   /* residuals, but no size the coarse rule drops */
    const double xs[] = {1.0, 0.5, 0.25, 0.125};
    fprintf(f, "estimator\tnormals\tquantity\tsurface\trho\th\tseed\trms\tmedian\n");
    for (int i = 0; i < 4; i++)
        fprintf(f, "c\t-\tH\ts\t0\t%.17g\t1\t%.17g\t%.17g\n", xs[i], e[i], e[i]);
    fclose(f);
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < 4; i++) {
        double X = log(xs[i]), Y = log(e[i]);
        sx += X;
        sy += Y;
        sxx += X * X;
        sxy += X * Y;
    }
    double b = (4 * sxy - sx * sy) / (4 * sxx - sx * sx), a = (sy - b * sx) / 4, ss = 0;
    for (int i = 0; i < 4; i++) {
        double r = log(e[i]) - a - b * log(xs[i]);
        ss += r * r;
    }
    double se = sqrt(ss / 2 / (sxx - sx * sx / 4));
    CHECK(ord_fit_file(p, "h", &fits, &n) == HX_OK && n == 1);
    if (n == 1) {
        CHECK_CLOSE(fits[0].med, b, 1e-12);
        CHECK_CLOSE(fits[0].med_se, se, 1e-10);
    }
    free(fits);
    unlink(p);
}

static void test_provenance(void)
{
    setenv("SOURCE_DATE_EPOCH", "86400", 1);
    hx_prov pv;
    prov_get(&pv);
    CHECK(strcmp(pv.date, "1970-01-02T00:00:00Z") == 0);
    char line[512];
    prov_line(line, sizeof line);
    CHECK(strstr(line, "commit ") == line && strstr(line, "GSL ") && strstr(line, "1970-01-02T00:00:00Z"));
    setenv("SOURCE_DATE_EPOCH", "not a number", 1);
    prov_get(&pv);
    CHECK(strcmp(pv.date, "1970-01-02T00:00:00Z") != 0 && strlen(pv.date) == 20);
    unsetenv("SOURCE_DATE_EPOCH");
}

/* 76-fitted-normals: each expectation's sentence on tables whose RMS orders are
 * exact (stable_mean@jet3 and euler_fit@jet3 order 1, gi_cubic@jet3 order 2,
 * stable_mean@normal_max order 0), and its negation when an order moves away;
 * the mesh picture's caption takes surface, sampler, h, vertices ... from the
 * study's TABLE-mesh.tsv (harness dump --info).                                */
static void test_fitted_normals(void)
{
    curve cv[] = {{"stable_mean", "jet3", "H", 0.01, 1, 0.05, 1, 10},
                  {"euler_fit", "jet3", "H", 0.01, 1, 0.05, 1, 10},
                  {"gi_cubic", "jet3", "H", 0.01, 2, 0.05, 2, 10},
                  {"stable_mean", "normal_max", "H", 0.01, 0, 0.05, 0, 10}};
    write_study("fitted-normals.tsv", "expgraph", cv, 4, 1);
    write_study("fitted-normals-delaunay.tsv", "torus", cv, 4, 1);
    /* the mesh picture's row (harness dump --info), for its caption */
    put("fitted-normals-delaunay-mesh.tsv",
        "study\tspec\tquantity\tmesh\tnmesh\tsurface\tsampler\tnoise\trho\tsigma\tnoise_power\th\tspacing\tseed\t"
        "vertices\tinterior\tmin_angle\tmax_angle\n"
        "fitted-normals-delaunay\ttangent@normal_max\tH\t4\t6\ttorus\tdelaunay\tnone\t0\t0\t1\t0.1\t0.099998\t1\t"
        "3948\t3948\t0.5744\t170.2919\n");
    const char *tm = "scripts/report/76-fitted-normals.md.in";
    char *o = fill_file(tm);
    CHECK(o && strstr(o, "the delaunay mesh of the\ntorus (rho = 0) at h = 0.1, seed 1, with\n3948 vertices (3948 "
                         "interior; mesh 4 of the study's\n6; smallest triangle angle 0.57 degrees)"));
    CHECK(o && strstr(o, "- perturbed grid, expgraph: stable_mean@jet3 (H) converges at order about 1 in RMS (1.00"));
    CHECK(o && strstr(o, "- perturbed grid, expgraph: euler_fit@jet3 (H) converges at order about 1 in RMS"));
    CHECK(o && strstr(o, "- perturbed grid, expgraph: gi_cubic@jet3 (H) converges at order about 2 in RMS (2.00"));
    CHECK(o && strstr(o, "- perturbed grid, expgraph: stable_mean@normal_max (H) does not converge in RMS"));
    CHECK(o && strstr(o, "- Delaunay, torus: stable_mean@jet3 (H) converges at order about 1"));
    CHECK(o && strstr(o, "- Delaunay, torus: gi_cubic@jet3 (H) converges at order about 2"));
    CHECK(o && !strstr(o, "not within"));
    free(o);
    /* flipped on the grid only: stable_mean@jet3 at RMS order 0.5, gi_cubic@jet3 at 1,
     * stable_mean@normal_max at 1 */
    cv[0].p_rms = 0.5;
    cv[2].p_rms = 1;
    cv[3].p_rms = 1;
    write_study("fitted-normals.tsv", "expgraph", cv, 4, 1);
    o = fill_file(tm);
    CHECK(o && strstr(o, "- perturbed grid, expgraph: stable_mean@jet3 (H) has RMS order 0.50 +- 0.00, not within 0.3 "
                         "of the expected 1."));
    CHECK(o && strstr(o, "- perturbed grid, expgraph: gi_cubic@jet3 (H) has RMS order 1.00 +- 0.00, not within 0.3 of "
                         "the expected 2."));
    CHECK(o && strstr(o, "- perturbed grid, expgraph: stable_mean@normal_max (H) has RMS order 1.00"));
    CHECK(o && !strstr(o, "expgraph: stable_mean@jet3 (H) converges") &&
          strstr(o, "- perturbed grid, expgraph: euler_fit@jet3 (H) converges at order about 1"));
    CHECK(o && strstr(o, "- Delaunay, torus: stable_mean@jet3 (H) converges at order about 1"));
    free(o);
}

void test_report(void)
{
    snprintf(dir, sizeof dir, "/tmp/hx-report-XXXXXX");
    if (!mkdtemp(dir)) {
        hxt_fail_msg(__FILE__, __LINE__, "cannot create a temporary directory");
        return;
    }
    char pd[128];
    snprintf(pd, sizeof pd, "%s/reference", dir);
    mkdir(pd, 0700);
    snprintf(pd, sizeof pd, "%s/reference/paper", dir);
    mkdir(pd, 0700);
    char *paper = slurp("results/reference/paper/langer2007.tsv");
    CHECK(paper != NULL);
    if (paper) {
        put("reference/paper/langer2007.tsv", paper);
        free(paper);
    }
    test_missing();
    test_fig4_top();
    test_sphere();
    test_table1();
    test_fitted_normals();
    test_no_typed_numbers();
    test_orders();
    test_provenance();
    const char *files[] = {"t.tsv", "fig4-top.tsv", "sphere.tsv", "table1.tsv", "reference/paper/langer2007.tsv",
                           "fitted-normals.tsv", "fitted-normals-delaunay.tsv", "fitted-normals-delaunay-mesh.tsv"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        char p[160];
        snprintf(p, sizeof p, "%s/%s", dir, files[i]);
        unlink(p);
    }
    snprintf(pd, sizeof pd, "%s/reference/paper", dir);
    rmdir(pd);
    snprintf(pd, sizeof pd, "%s/reference", dir);
    rmdir(pd);
    rmdir(dir);
}
