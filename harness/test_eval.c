/* test_eval.c: eval against truth (group "eval"; issue 11 item 5, issue 13 items 4-5).
 *
 *   truth    a mesh written by `export` and scored with `eval --truth --table`
 *            reproduces every metric column (rms mean max median p99) and every
 *            count (vertices measured nonfinite nonfinite_boundary skipped) and the
 *            mesh-quality columns of the study's row for that mesh exactly (same
 *            printed text), for measure complete, interior and common, on a
 *            perturbed grid and on a noisy Delaunay torus (truth = the sampled
 *            point's); a truth property missing is refused naming it, nothing
 *            written.
 *   surface  on the exported mesh with unchanged positions the closest-point
 *            distance is ~0 and the rows equal those of --truth to 1e-12 relative,
 *            also from an OFF file (no uv hints, no normals); on a noisy mesh no
 *            distance exceeds the vertex's distance to its own sample point (the
 *            closest point is at most that far: a theorem, not a tolerance).
 *   values   another tool's values (the eval TSV's columns renamed, rows in reverse
 *            order, an extra column) give the estimator's rows; bad files (a row
 *            missing, a non-number, a vertex twice, half a vector, no vertex
 *            column) are refused naming file, line and column, nothing written.
 *   colour   the maps' endpoints, monotone luminance, the diverging map's neutral
 *            middle; --color writes quality = the error and the colours of the map.
 *   outputs  --tsv without -o works and equals the TSV written beside a PLY.
 * Files live in a mkdtemp directory.                                             */
#include "../estimators/estimator.h"
#include "closest.h"
#include "cmds.h"
#include "colormap.h"
#include "hx.h"
#include "hxtest.h"
#include "meshio.h"
#include "run.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char edir[64];

static const char *epath(char *buf, const char *name)
{
    snprintf(buf, 256, "%s/%s", edir, name);
    return buf;
}

static int eexists(const char *path) { return access(path, F_OK) == 0; }

#define NARG(a) ((int) (sizeof(a) / sizeof(a[0])))

/* A table read whole: rows of tab-separated fields, header row 0. */
typedef struct {
    int nrow, ncol;
    char *buf;
    char **f; /* nrow * ncol */
} etable;

static int etable_read(const char *path, etable *t)
{
    memset(t, 0, sizeof *t);
    FILE *fp = fopen(path, "r");
    if (!fp)
        return 1;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    rewind(fp);
    t->buf = calloc((size_t) n + 1, 1);
    if (fread(t->buf, 1, (size_t) n, fp) != (size_t) n) {
        fclose(fp);
        return 1;
    }
    fclose(fp);
    for (long i = 0; i < n; i++)
        t->nrow += t->buf[i] == '\n';
    char *nl = strchr(t->buf, '\n');
    t->ncol = 1;
    for (char *p = t->buf; p < nl; p++)
        t->ncol += *p == '\t';
    t->f = calloc((size_t) (t->nrow * t->ncol), sizeof *t->f);
    char *p = t->buf;
    for (int r = 0; r < t->nrow; r++) {
        char *end = strchr(p, '\n');
        *end = '\0';
        int k = run_split_tabs(p, t->f + r * t->ncol, t->ncol);
        if (k != t->ncol)
            return 1;
        p = end + 1;
    }
    return 0;
}

static void etable_free(etable *t)
{
    free(t->buf);
    free(t->f);
}

static const char *cell(const etable *t, int r, const char *col)
{
    int c = run_col(t->f, t->ncol, col);
    return c < 0 ? "(no column)" : t->f[r * t->ncol + c];
}

/* Columns of a study's row that describe how the mesh was made or how long the
 * estimator took: not compared (a file mesh has no sampler; timing varies).
 * Every other column of the second table (the study's) must be in the first.    */
static const char *const skip_cols[] = {"surface", "rho", "h", "seed", "seconds", "us_per_vertex", "threads",
                                        "sampler", "noise", "sigma", "noise_power", "spacing"};

static int skipped_col(const char *name, int skip_names)
{
    for (size_t k = 0; k < sizeof skip_cols / sizeof skip_cols[0]; k++)
        if (strcmp(name, skip_cols[k]) == 0)
            return 1;
    return skip_names && (strcmp(name, "estimator") == 0 || strcmp(name, "normals") == 0);
}

static int is_name_col(const char *name)
{
    return strcmp(name, "estimator") == 0 || strcmp(name, "normals") == 0 || strcmp(name, "quantity") == 0 ||
           strcmp(name, "measure") == 0;
}

/* Rows of a and b (in order, same count) equal in every column of b but those of
 * skip_cols (and estimator, normals when skip_names): exactly (text) when tol < 0,
 * else the numbers to tol relative.                                              */
static int rows_match(const etable *a, const etable *b, double tol, int skip_names, const char *what)
{
    char msg[512];
    if (!(a->nrow == b->nrow && a->nrow > 1)) {
        snprintf(msg, sizeof msg, "%s: %d rows against %d", what, a->nrow, b->nrow);
        hxt_fail_msg(__FILE__, __LINE__, msg);
        return 0;
    }
    for (int c = 0; c < b->ncol; c++) {
        const char *col = b->f[c];
        if (skipped_col(col, skip_names))
            continue;
        if (run_col(a->f, a->ncol, col) < 0) {
            snprintf(msg, sizeof msg, "%s: eval's table has no column '%s'", what, col);
            hxt_fail_msg(__FILE__, __LINE__, msg);
            return 0;
        }
        for (int r = 1; r < a->nrow; r++) {
            const char *x = cell(a, r, col), *y = cell(b, r, col);
            int same = strcmp(x, y) == 0;
            if (!same && tol >= 0 && !is_name_col(col)) {
                char *e1, *e2;
                double u = strtod(x, &e1), v = strtod(y, &e2);
                same = !*e1 && !*e2 && hxt_close(u, v, tol);
            }
            if (!same) {
                snprintf(msg, sizeof msg, "%s: row %d (%s %s %s) column %s: '%s' against '%s'", what, r,
                         cell(a, r, "estimator"), cell(a, r, "normals"), cell(a, r, "quantity"), col, x, y);
                hxt_fail_msg(__FILE__, __LINE__, msg);
                return 0;
            }
        }
    }
    return 1;
}

/* The study text as a one-mesh study with measure m, run to path. */
static int run_text(const char *text, const char *measure, const char *path)
{
    static run_exp x;
    char full[2048];
    snprintf(full, sizeof full, "%smeasure = %s\n", text, measure);
    if (run_parse_text("eval-test", full, &x))
        return 1;
    FILE *fp = fopen(path, "w");
    run_sinks sk = {fp, NULL, NULL};
    int rc = run_study(&x, NULL, &sk, 0);
    fclose(fp);
    return rc;
}

static const char *const ests = "cotan_mixed,tangent,jet3,tangent@normal_max,normal_max,stable_mean";

/* export + study + eval --truth for each measure. */
static void truth_case(const char *tag, char **exp_args, int nexp, const char *study)
{
    char mp[256], st[256], tb[256];
    epath(mp, "m.ply");
    CHECK(cmd_export(nexp, exp_args) == 0);
    static const char *const measures[3] = {"complete", "interior", "common"};
    for (int k = 0; k < 3; k++) {
        epath(st, "study.tsv");
        epath(tb, "eval.tsv");
        CHECK(run_text(study, measures[k], st) == 0);
        char *ev[] = {"eval", "--mesh", mp, "--estimators", (char *) ests, "--truth", "--table", tb,
                      "--measure", (char *) measures[k], "--quiet"};
        CHECK(cmd_eval(NARG(ev), ev) == 0);
        etable a, b;
        int ra = etable_read(tb, &a), rb = etable_read(st, &b);
        CHECK(ra == 0 && rb == 0);
        char what[128];
        snprintf(what, sizeof what, "eval --truth %s, measure %s", tag, measures[k]);
        CHECK(rows_match(&a, &b, -1.0, 0, what));
        /* the study's rows are not trivially alike: counts differ between masks */
        etable_free(&a);
        etable_free(&b);
    }
}

static void test_eval_truth(void)
{
    char mp[256];
    epath(mp, "m.ply");
    char *grid[] = {"export", "--surface", "expgraph", "--grid", "15x13", "--rho", "0.3", "--seed", "3", "-o", mp,
                    "--quiet"};
    truth_case("grid", grid, NARG(grid),
               "surface = expgraph\ngrid = 15x13\nrho = 0.3\nseeds = 3\n"
               "estimators = cotan_mixed tangent jet3 tangent@normal_max normal_max stable_mean\n");
    /* positions moved by noise after sampling: the truth is the sampled point's */
    char *noisy[] = {"export", "--surface", "torus", "--sampler", "delaunay", "--h", "0.3", "--seed", "2",
                     "--noise", "normal", "--sigma", "0.05", "-o", mp, "--quiet"};
    truth_case("noisy delaunay torus", noisy, NARG(noisy),
               "surface = torus\nsampler = delaunay\nh = 0.3\nseeds = 2\nnoise = normal\nsigma = 0.05\n"
               "estimators = cotan_mixed tangent jet3 tangent@normal_max normal_max stable_mean\n");

    /* the masks matter here: complete measures jet3 on fewer vertices than interior */
    char tb[256], tb2[256];
    epath(tb, "c.tsv");
    epath(tb2, "i.tsv");
    char *grid2[] = {"export", "--surface", "expgraph", "--grid", "15x13", "--rho", "0.3", "--seed", "3", "-o", mp,
                     "--quiet"};
    CHECK(cmd_export(NARG(grid2), grid2) == 0);
    char *ec[] = {"eval", "--mesh", mp, "--estimators", "jet3", "--truth", "--table", tb, "--quiet"};
    char *ei[] = {"eval", "--mesh", mp, "--estimators", "jet3", "--truth", "--table", tb2, "--measure", "interior",
                  "--quiet"};
    CHECK(cmd_eval(NARG(ec), ec) == 0 && cmd_eval(NARG(ei), ei) == 0);
    etable a, b;
    if (!etable_read(tb, &a) && !etable_read(tb2, &b)) {
        CHECK(atoi(cell(&a, 1, "measured")) == 11 * 9);   /* two rings inside a 15 x 13 grid */
        CHECK(atoi(cell(&b, 1, "measured")) == 13 * 11);
        etable_free(&a);
        etable_free(&b);
    }

    /* a truth property missing: one error naming it, nothing written */
    mesh *m = NULL;
    const char *names[4] = {"nx", "ny", "nz", "H"};
    double *v[4];
    CHECK(meshio_read_vprops(mp, &m, 4, names, v) == 0);
    char part[256], out[256];
    epath(part, "partial.ply");
    epath(out, "partial-out.tsv");
    meshio_vprop pr[4];
    for (int k = 0; k < 4; k++)
        pr[k] = (meshio_vprop){names[k], v[k], 1, 0, MESHIO_DOUBLE};
    CHECK(meshio_write_ply(part, m, pr, 4, 0) == 0);
    int q = hx_set_quiet(1);
    char *miss[] = {"eval", "--mesh", part, "--estimators", "cotan_mixed,jet3", "--truth", "--table", out, "--quiet"};
    CHECK(cmd_eval(NARG(miss), miss) == 1);
    CHECK(strstr(hx_last_error(), "no vertex property 'K'") != NULL && strstr(hx_last_error(), "jet3") != NULL);
    CHECK(!eexists(out));
    char *enough[] = {"eval", "--mesh", part, "--estimators", "cotan_mixed,tangent", "--truth", "--table", out,
                      "--quiet"};
    CHECK(cmd_eval(NARG(enough), enough) == 0);   /* H and the normal are all these need */
    CHECK(eexists(out));
    char *notable[] = {"eval", "--mesh", part, "--estimators", "cotan_mixed", "--table", out, "--quiet"};
    CHECK(cmd_eval(NARG(notable), notable) == 2);   /* --table needs a truth */
    hx_set_quiet(q);
    unlink(out);
    unlink(part);
    for (int k = 0; k < 4; k++)
        free(v[k]);
    mesh_free(m);
}

/* PLY property name of a file, or NULL (caller frees). */
static double *read_prop(const char *path, const char *name, mesh **mp)
{
    double *v = NULL;
    const char *n[1] = {name};
    if (meshio_read_vprops(path, mp, 1, n, &v))
        return NULL;
    return v;
}

static void test_eval_surface(void)
{
    char mp[256], off[256], ts[256], tt[256], op[256];
    epath(mp, "s.ply");
    epath(off, "s.off");
    epath(ts, "s-surface.tsv");
    epath(tt, "s-truth.tsv");
    epath(op, "s-out.ply");
    char *ex[] = {"export", "--surface", "torus", "--sampler", "delaunay", "--h", "0.3", "--seed", "2", "-o", mp,
                  "--quiet"};
    char *exo[] = {"export", "--surface", "torus", "--sampler", "delaunay", "--h", "0.3", "--seed", "2", "-o", off,
                   "--quiet"};
    CHECK(cmd_export(NARG(ex), ex) == 0 && cmd_export(NARG(exo), exo) == 0);
    char *et[] = {"eval", "--mesh", mp, "--estimators", (char *) ests, "--truth", "--table", tt, "--quiet"};
    CHECK(cmd_eval(NARG(et), et) == 0);
    for (int f = 0; f < 2; f++) {
        char *es[] = {"eval", "--mesh", f ? off : mp, "--estimators", (char *) ests, "--surface", "torus", "--table",
                      ts, "-o", op, "--quiet"};
        CHECK(cmd_eval(NARG(es), es) == 0);
        mesh *m = NULL;
        double *d = read_prop(op, "surface_distance", &m);
        CHECK(d != NULL);
        double dmax = 0.0;
        for (size_t i = 0; d && i < m->nv; i++)
            dmax = fmax(dmax, fabs(d[i]));
        CHECK_LE(dmax, 1e-12);
        free(d);
        mesh_free(m);
        etable a, b;
        int ra = etable_read(ts, &a), rb = etable_read(tt, &b);
        CHECK(ra == 0 && rb == 0);
        /* the last row of --surface is the distance summary */
        CHECK(strcmp(cell(&a, a.nrow - 1, "quantity"), "distance") == 0);
        CHECK_LE(strtod(cell(&a, a.nrow - 1, "max"), NULL), 1e-12);
        a.nrow--;
        CHECK(rows_match(&a, &b, 1e-12, 0, f ? "eval --surface (OFF) vs --truth" : "eval --surface vs --truth"));
        etable_free(&a);
        etable_free(&b);
    }
    /* noise moved the positions: the closest point is no farther than the sample */
    char *en[] = {"export", "--surface", "torus", "--sampler", "delaunay", "--h", "0.3", "--seed", "2", "--noise",
                  "iso", "--sigma", "0.1", "-o", mp, "--quiet"};
    CHECK(cmd_export(NARG(en), en) == 0);
    char *es[] = {"eval", "--mesh", mp, "--estimators", "cotan_mixed", "--surface", "torus", "-o", op, "--quiet"};
    CHECK(cmd_eval(NARG(es), es) == 0);
    mesh *m = NULL, *m2 = NULL;
    const char *uvn[2] = {"u", "v"};
    double *uv[2];
    CHECK(meshio_read_vprops(mp, &m, 2, uvn, uv) == 0);
    double *d = read_prop(op, "surface_distance", &m2);
    const surface *sf = surf_find("torus");
    double par[SURF_MAXPAR];
    surf_params(sf, NULL, par);
    int ok = d != NULL && m && uv[0] && uv[1];
    double dmax = 0.0;
    for (size_t i = 0; ok && i < m->nv; i++) {
        surf_point p;
        sf->eval(par, uv[0][i], uv[1][i], &p);
        double dx = m->x[3 * i] - p.x[0], dy = m->x[3 * i + 1] - p.x[1], dz = m->x[3 * i + 2] - p.x[2];
        double ds = sqrt(dx * dx + dy * dy + dz * dz);
        ok &= d[i] <= ds * (1.0 + 1e-12) + 1e-15;
        dmax = fmax(dmax, d[i]);
    }
    CHECK(ok);
    CHECK(dmax > 1e-3);   /* the noise is there */
    free(d);
    free(uv[0]);
    free(uv[1]);
    mesh_free(m);
    mesh_free(m2);
}

/* Write V.tsv from eval's TSV: columns renamed, rows reversed, an extra column. */
static int write_values(const char *from, const char *to, int drop_row, const char *bad_value, int dup_row,
                        int half_vector, int nan_a)
{
    etable t;
    if (etable_read(from, &t))
        return 1;
    FILE *fp = fopen(to, "w");
    static const char *const map[][2] = {
        {"cotan_mixed_H", "A_H"}, {"jet3_H", "B_H"},     {"jet3_K", "B_K"},   {"jet3_k1", "B_k1"},
        {"jet3_k2", "B_k2"},      {"jet3_d1x", "B_d1x"}, {"jet3_d1y", "B_d1y"}, {"jet3_d1z", "B_d1z"},
        {"normal_max_nx", "C_nx"}, {"normal_max_ny", "C_ny"}, {"normal_max_nz", "C_nz"}};
    int nm = (int) (sizeof map / sizeof map[0]) - (half_vector ? 1 : 0);
    fprintf(fp, "note\tvertex");
    for (int k = 0; k < nm; k++)
        fprintf(fp, "\t%s", map[k][1]);
    fputc('\n', fp);
    for (int r = t.nrow - 1; r >= 1; r--) {
        if (r == drop_row)
            continue;
        int reps = r == dup_row ? 2 : 1;
        for (int rep = 0; rep < reps; rep++) {
            fprintf(fp, "x\t%s", cell(&t, r, "input_vertex"));
            int v = atoi(cell(&t, r, "input_vertex"));
            for (int k = 0; k < nm; k++)
                fprintf(fp, "\t%s", bad_value && r == 5 && k == 2 ? bad_value
                                    : nan_a && k == 0 && (v == 20 || v == 41 || v == 82) ? "nan"
                                    : cell(&t, r, map[k][0]));
            fputc('\n', fp);
        }
    }
    fclose(fp);
    etable_free(&t);
    return 0;
}

static void test_eval_values(void)
{
    char mp[256], tsv[256], vt[256], te[256], tv[256];
    epath(mp, "v.ply");
    epath(tsv, "v-eval.tsv");
    epath(vt, "v-values.tsv");
    epath(te, "v-est-table.tsv");
    epath(tv, "v-val-table.tsv");
    char *ex[] = {"export", "--surface", "expgraph", "--grid", "15x13", "--rho", "0.3", "--seed", "3", "-o", mp,
                  "--quiet"};
    CHECK(cmd_export(NARG(ex), ex) == 0);
    /* eval --tsv without -o (issue 13 item 5) */
    char *e1[] = {"eval", "--mesh", mp, "--estimators", "cotan_mixed,jet3,normal_max", "--truth", "--table", te,
                  "--measure", "interior", "--tsv", tsv, "--quiet"};
    CHECK(cmd_eval(NARG(e1), e1) == 0);
    CHECK(write_values(tsv, vt, -1, NULL, -1, 0, 0) == 0);
    char *e2[] = {"eval", "--mesh", mp, "--values", vt, "--values-normals", "exact", "--truth", "--table", tv,
                  "--measure", "interior", "--quiet"};
    CHECK(cmd_eval(NARG(e2), e2) == 0);
    etable a, b;
    if (!etable_read(tv, &a) && !etable_read(te, &b)) {
        CHECK(rows_match(&a, &b, 1e-12, 1, "eval --values vs the estimators"));
        CHECK(a.nrow == 1 + 1 + 5 + 1);   /* A: H; B: H K k1 k2 theta; C: normal */
        CHECK(strcmp(cell(&a, 1, "estimator"), "A") == 0 && strcmp(cell(&a, 1, "normals"), "exact") == 0);
        CHECK(strcmp(cell(&a, 7, "estimator"), "C") == 0 && strcmp(cell(&a, 7, "quantity"), "normal") == 0);
        CHECK(strcmp(cell(&a, 1, "seconds"), "nan") == 0);
        etable_free(&a);
        etable_free(&b);
    }
    /* measure complete: B with two rings is measured where jet3 is */
    char *e3[] = {"eval", "--mesh", mp, "--estimators", "jet3", "--truth", "--table", te, "--quiet"};
    char *e4[] = {"eval", "--mesh", mp, "--values", vt, "--values-rings", "2", "--truth", "--table", tv, "--quiet"};
    CHECK(cmd_eval(NARG(e3), e3) == 0 && cmd_eval(NARG(e4), e4) == 0);
    if (!etable_read(tv, &a) && !etable_read(te, &b)) {
        CHECK(strcmp(cell(&a, 2, "measured"), cell(&b, 1, "measured")) == 0);
        CHECK(strcmp(cell(&a, 2, "rms"), cell(&b, 1, "rms")) == 0);
        etable_free(&a);
        etable_free(&b);
    }

    /* NaN at three interior vertices (20, 41, 82) of A: counted in nonfinite, not in
     * nonfinite_boundary; measure common drops them for every NAME            */
    CHECK(write_values(tsv, vt, -1, NULL, -1, 0, 1) == 0);
    char *e5[] = {"eval", "--mesh", mp, "--values", vt, "--truth", "--table", tv, "--measure", "interior", "--quiet"};
    char *e6[] = {"eval", "--mesh", mp, "--values", vt, "--truth", "--table", te, "--measure", "common", "--quiet"};
    CHECK(cmd_eval(NARG(e5), e5) == 0 && cmd_eval(NARG(e6), e6) == 0);
    if (!etable_read(tv, &a) && !etable_read(te, &b)) {
        CHECK(strcmp(cell(&a, 1, "measured"), "143") == 0 && strcmp(cell(&a, 1, "nonfinite"), "3") == 0 &&
              strcmp(cell(&a, 1, "nonfinite_boundary"), "52") == 0);
        int all140 = b.nrow == 8;
        for (int r = 1; r < b.nrow; r++)
            all140 &= strcmp(cell(&b, r, "measured"), strcmp(cell(&b, r, "quantity"), "theta") ? "140" : "139") == 0 &&
                      strcmp(cell(&b, r, "nonfinite"), "0") == 0;
        CHECK(all140);
        CHECK(strcmp(cell(&b, 1, "nonfinite_boundary"), "52") == 0);
        etable_free(&a);
        etable_free(&b);
    }

    /* bad values files: one error naming file, line, column; nothing written */
    int q = hx_set_quiet(1);
    unlink(tv);
    struct {
        int drop, dup, half;
        const char *bad, *msg;
    } bad[] = {{10, -1, 0, NULL, "194 rows for the 195 vertices"},
               {-1, -1, 0, "1.5e", "column B_K: '1.5e' is not a number"},
               {-1, 7, 0, NULL, "given twice"},
               {-1, -1, 1, NULL, "but not all three"}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        CHECK(write_values(tsv, vt, bad[k].drop, bad[k].bad, bad[k].dup, bad[k].half, 0) == 0);
        CHECK(cmd_eval(NARG(e2), e2) == 1);
        int named = strstr(hx_last_error(), vt) != NULL && strstr(hx_last_error(), bad[k].msg) != NULL;
        if (!named)
            hxt_fail_msg(__FILE__, __LINE__, hx_last_error());
        CHECK(named);
        CHECK(!eexists(tv));
    }
    /* the line of a bad number: the header is line 1, the reversed row 5 is line 195 - 5 + 1 */
    CHECK(write_values(tsv, vt, -1, "x", -1, 0, 0) == 0);
    CHECK(cmd_eval(NARG(e2), e2) == 1);
    CHECK(strstr(hx_last_error(), ":192: column B_K") != NULL);
    FILE *fp = fopen(vt, "w");
    fprintf(fp, "A_H\n0.5\n");
    fclose(fp);
    CHECK(cmd_eval(NARG(e2), e2) == 1);
    CHECK(strstr(hx_last_error(), "no column 'vertex'") != NULL);
    CHECK(!eexists(tv));
    hx_set_quiet(q);
}

static void test_eval_color(void)
{
    /* the maps */
    unsigned char c[3], d[3];
    cmap_sequential(0.0, c);
    CHECK(c[0] == 48 && c[1] == 18 && c[2] == 80);
    cmap_sequential(1.0, c);
    CHECK(c[0] == 250 && c[1] == 235 && c[2] == 120);
    cmap_sequential(-3.0, d);
    cmap_sequential(0.0, c);
    CHECK(memcmp(c, d, 3) == 0);   /* clamped */
    cmap_diverging(0.5, c);
    CHECK(c[0] == c[1] && c[1] == c[2] && c[0] > 200);   /* neutral at error 0 */
    cmap_diverging(0.0, c);
    CHECK(c[2] > c[0]);   /* blue for negative */
    cmap_diverging(1.0, c);
    CHECK(c[0] > c[2]);   /* red for positive */
    cmap_sequential((double) NAN, c);
    CHECK(c[0] == 128 && c[1] == 128 && c[2] == 128);
    int mono = 1, strict = 1, dmono = 1;
    double prev = -1.0;
    for (int i = 0; i <= 1000; i++) {
        cmap_sequential(i / 1000.0, c);
        double y = cmap_luminance(c);
        mono &= y >= prev - 1e-3;   /* 8-bit rounding of one channel moves Y by < 1e-3 */
        prev = y;
    }
    prev = -1.0;
    for (int i = 0; i <= 64; i++) {
        cmap_sequential(i / 64.0, c);
        double y = cmap_luminance(c);
        strict &= y > prev;
        prev = y;
    }
    prev = -1.0;
    for (int i = 0; i <= 500; i++) {   /* up to the middle, then down */
        cmap_diverging(i / 1000.0, c);
        cmap_diverging(1.0 - i / 1000.0, d);
        double y = cmap_luminance(c), z = cmap_luminance(d);
        dmono &= y >= prev - 1e-15 && fabs(y - z) < 0.05;
        prev = y;
    }
    CHECK(mono);
    CHECK(strict);
    CHECK(dmono);
    CHECK(cmap_scale(0.0, -1.0, 3.0, 1) == 0.5);
    CHECK(cmap_scale(-3.0, -1.0, 3.0, 1) == 0.0);
    CHECK(cmap_scale(2.0, 0.0, 4.0, 0) == 0.5);
    CHECK(isnan(cmap_scale((double) NAN, 0.0, 1.0, 0)));

    /* --color: quality = the error, colours of the diverging map over the range */
    char mp[256], op[256], tsv[256], tsv2[256];
    epath(mp, "c.ply");
    epath(op, "c-out.ply");
    epath(tsv, "c-a.tsv");
    epath(tsv2, "c-b.tsv");
    char *ex[] = {"export", "--surface", "expgraph", "--grid", "15x13", "--rho", "0.3", "--seed", "3", "-o", mp,
                  "--quiet"};
    CHECK(cmd_export(NARG(ex), ex) == 0);
    char *ev[] = {"eval", "--mesh", mp, "--estimators", "cotan_mixed", "--truth", "--color", "cotan_mixed:H:error",
                  "--color-range", "-0.05:0.05", "-o", op, "--tsv", tsv, "--quiet"};
    CHECK(cmd_eval(NARG(ev), ev) == 0);
    const char *names[6] = {"quality", "red", "green", "blue", "cotan_mixed_H", "H"};
    double *v[6], *t[6];
    mesh *m = NULL, *mt = NULL;
    CHECK(meshio_read_vprops(op, &m, 6, names, v) == 0);
    CHECK(meshio_read_vprops(mp, &mt, 6, names, t) == 0);
    int ok = m && v[0] && v[1] && v[2] && v[3] && v[4] && t[5];
    size_t grey = 0;
    for (size_t i = 0; ok && i < m->nv; i++) {
        double e = v[4][i] - t[5][i];
        if (!isfinite(e)) {
            ok &= isnan(v[0][i]) && v[1][i] == 128 && v[2][i] == 128 && v[3][i] == 128;
            grey++;
            continue;
        }
        ok &= v[0][i] == (double) (float) e;
        cmap_diverging(cmap_scale(v[0][i], -0.05, 0.05, 1), c);
        ok &= v[1][i] == c[0] && v[2][i] == c[1] && v[3][i] == c[2];
    }
    CHECK(ok);
    CHECK(grey == 52);   /* cotan_mixed is NaN on the 52 boundary vertices */
    for (int k = 0; k < 6; k++) {
        free(v[k]);
        free(t[k]);
    }
    mesh_free(m);
    mesh_free(mt);
    /* --tsv without -o writes the same TSV */
    char *ev2[] = {"eval", "--mesh", mp, "--estimators", "cotan_mixed", "--truth", "--color", "cotan_mixed:H:error",
                   "--color-range", "-0.05:0.05", "--tsv", tsv2, "--quiet"};
    CHECK(cmd_eval(NARG(ev2), ev2) == 0);
    etable a, b;
    if (!etable_read(tsv, &a) && !etable_read(tsv2, &b)) {
        int same = a.nrow == b.nrow && a.ncol == b.ncol && a.nrow == 196;
        for (int i = 0; same && i < a.nrow * a.ncol; i++)
            same = strcmp(a.f[i], b.f[i]) == 0;
        CHECK(same);
        etable_free(&a);
        etable_free(&b);
    }
    int q = hx_set_quiet(1);
    char *bad[] = {"eval", "--mesh", mp, "--estimators", "cotan_mixed", "--color", "cotan_mixed:H:error", "--tsv",
                   tsv2, "--quiet"};
    CHECK(cmd_eval(NARG(bad), bad) == 1);   /* an error needs a truth */
    char *bad2[] = {"eval", "--mesh", mp, "--estimators", "cotan_mixed", "--color", "jet3:H", "--tsv", tsv2,
                    "--quiet"};
    CHECK(cmd_eval(NARG(bad2), bad2) == 1);
    CHECK(strstr(hx_last_error(), "'jet3' is none of") != NULL);
    hx_set_quiet(q);
}

static void rm_dir(const char *dir)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "test_eval: could not remove %s\n", dir);
}

void test_eval(void)
{
    snprintf(edir, sizeof edir, "/tmp/hx-eval-XXXXXX");
    HX_ASSERT(mkdtemp(edir));
    test_eval_truth();
    test_eval_surface();
    test_eval_values();
    test_eval_color();
    rm_dir(edir);
}
