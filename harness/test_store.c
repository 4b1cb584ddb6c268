/* test_store.c: the per-vertex result stores (store.h) and tables from them.
 *   - a cell is byte-deterministic: the same cell run twice, with 1 and 2
 *     threads, gives identical bytes (timing lives in CELL.time);
 *   - the stored errors are the estimator's: a metric the table does not have
 *     (mean absolute error) computed from the store equals the one computed from
 *     a direct est_run on the same mesh, to round-off;
 *   - the pooled rows (seed "all") equal the statistics recomputed here from the
 *     stores' errors over the measured vertices of every seed;
 *   - measure complete: a two-ring fit (jet3) on an N x N grid is measured on the
 *     (N-4)^2 vertices at hop distance >= 2 from the boundary, a one-ring method
 *     on the (N-2)^2 interior ones, and interior gives (N-2)^2 for both;
 *   - measure common: every estimator of the study the same measured count, and
 *     no non-finite among them;
 *   - the vertex dump (dump.c; "harness dump", run_study's dump sink) computed
 *     from a cell's store is byte-identical to the dump written here from a direct
 *     est_run and the surface's truth on the same mesh (the format the cell run
 *     wrote before dumps moved to stores), on a perturbed grid and on a Delaunay
 *     mesh; a dump of a cell whose study changed is refused;
 *   - bad stores: another build, another format version, an old text cell, a
 *     truncated or altered file are refused naming the cell and "rm CELL";
 *   - the chunked writer (store_put_mesh_begin / store_put_values / end) writes
 *     the bytes of store_put_mesh whatever the piece sizes, and refuses a value
 *     too many, a record ended short and a store ended inside a record;
 *   - the runner's streamed errors (truth spilled and read back in chunks, the
 *     errors streamed into the store) are bit for bit the errors and estimates
 *     computed here from whole arrays (est_run, the surface's eval at every
 *     vertex, run_vertex_error) on a mesh of several chunks, for a spec taking the
 *     exact normal, one taking an estimated normal and a tensor fit, with the
 *     estimates stored (a histogram study).                                       */
#include "cmds.h"
#include "hx.h"
#include "hxtest.h"
#include "metrics.h"
#include "run.h"
#include "samp.h"
#include "store.h"
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static char dir[64];

/* Run spec k of x into DIR/NAME.cell (+ .time); threads > 0 overrides. */
static int make_cell(const run_exp *x, int k, const char *name, int threads, char *path, size_t cap)
{
    run_exp y = *x;
    if (threads > 0)
        y.threads = threads;
    snprintf(path, cap, "%s/%s.cell", dir, name);
    char tp[600];
    snprintf(tp, sizeof tp, "%s.time", path);
    FILE *fs = fopen(path, "wb"), *ft = fopen(tp, "w");
    run_cell_sinks ck = {fs, ft, path};
    int rc = fs && ft ? run_cell_mon(&y, x->spec_text[k], &ck, NULL) : HX_EIO;
    if (fs)
        fclose(fs);
    if (ft)
        fclose(ft);
    return rc;
}

static long file_bytes(const char *path, char **buf)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return -1;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    rewind(fp);
    *buf = malloc((size_t) n + 1);
    if (!*buf || fread(*buf, 1, (size_t) n, fp) != (size_t) n)
        n = -1;
    fclose(fp);
    return n;
}

/* A table's rows: up to cap rows, each field of column col as a double. */
typedef struct {
    char est[64], q[16], seed[16];
    double rms, median, max, p99;
    long measured, nonfinite;
} trow;

static int read_table(FILE *fp, trow *r, int cap)
{
    char line[8192], *f[64];
    rewind(fp);
    do /* the provenance line comes first */
        if (!fgets(line, sizeof line, fp))
            return 0;
    while (line[0] == '#');
    int nh = run_split_tabs(line, f, 64);
    int ce = run_col(f, nh, "estimator"), cq = run_col(f, nh, "quantity"), cs = run_col(f, nh, "seed"),
        cr = run_col(f, nh, "rms"), cm = run_col(f, nh, "median"), cx = run_col(f, nh, "max"),
        cp = run_col(f, nh, "p99"), cn = run_col(f, nh, "measured"), cf = run_col(f, nh, "nonfinite");
    int n = 0;
    while (n < cap && fgets(line, sizeof line, fp)) {
        if (run_split_tabs(line, f, 64) != nh)
            continue;
        snprintf(r[n].est, sizeof r[n].est, "%s", f[ce]);
        snprintf(r[n].q, sizeof r[n].q, "%s", f[cq]);
        snprintf(r[n].seed, sizeof r[n].seed, "%s", f[cs]);
        r[n].rms = strtod(f[cr], NULL);
        r[n].median = strtod(f[cm], NULL);
        r[n].max = strtod(f[cx], NULL);
        r[n].p99 = strtod(f[cp], NULL);
        r[n].measured = strtol(f[cn], NULL, 10);
        r[n].nonfinite = strtol(f[cf], NULL, 10);
        n++;
    }
    return n;
}

static void test_deterministic(void)
{
    run_exp x;
    CHECK(run_parse_text("det.exp", "surface = expgraph\nh = 0.1\nrho = 0.3\nseeds = 1 2\n"
                                    "estimators = jet3\nquantities = H K theta\n", &x) == HX_OK);
    char a[600], b[600];
    CHECK(make_cell(&x, 0, "det1", 1, a, sizeof a) == HX_OK);
    CHECK(make_cell(&x, 0, "det2", 2, b, sizeof b) == HX_OK);
    char *ba = NULL, *bb = NULL;
    long na = file_bytes(a, &ba), nb = file_bytes(b, &bb);
    CHECK(na > 0 && na == nb && memcmp(ba, bb, (size_t) na) == 0);
    free(ba);
    free(bb);
}

/* Mean |error| of H at interior vertices from the store, against a direct run. */
static void test_new_metric(void)
{
    run_exp x;
    CHECK(run_parse_text("metric.exp", "surface = expgraph\nh = 0.1\nrho = 0.3\nestimators = cotan_mixed\n"
                                       "quantities = H\n", &x) == HX_OK);
    char path[600];
    CHECK(make_cell(&x, 0, "metric", 0, path, sizeof path) == HX_OK);
    store_reader r;
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    double from_store = 0.0;
    size_t n = 0;
    if (store_open(&r, path) == HX_OK) {
        CHECK(store_next_mesh(&r, &sm) == HX_OK);
        for (size_t i = 0; i < sm.nv; i++)
            if ((sm.flags[i] & STORE_VFLAG) == 0 && isfinite(sm.err[Q_H][i])) {
                from_store += fabs(sm.err[Q_H][i]);
                n++;
            }
        store_close(&r);
    } else {
        CHECK(0);
    }
    from_store /= (double) (n ? n : 1);
    /* The same mesh sampled again, the estimator run directly. */
    samp_opts o;
    samp_info info;
    run_mesh_opts(&x, 0, 0, 0, 0, &o);
    samp_noise nz = {SAMP_NOISE_NONE, 0.0, 1.0};
    mesh *m = NULL;
    CHECK(samp_mesh_cached(NULL, x.samplers[0], x.surf[0], x.par[0], &o, &nz, &m, &info) == HX_OK);
    if (!m)
        return;
    est_out out;
    double secs;
    CHECK(est_run(x.spec[0].e, NULL, m, NULL, 0, &out, &secs) == HX_OK);
    double direct = 0.0;
    size_t nd = 0;
    for (size_t i = 0; i < m->nv; i++) {
        surf_point p;
        x.surf[0]->eval(x.par[0], m->uv[2 * i], m->uv[2 * i + 1], &p);
        if (m->vflag[i] == 0 && isfinite(out.H[i])) {
            direct += fabs(out.H[i] - p.H);
            nd++;
        }
    }
    direct /= (double) (nd ? nd : 1);
    CHECK(n == nd && n > 0 && n == mesh_interior_count(m));
    CHECK_CLOSE(from_store, direct, 1e-14);
    est_out_free(&out);
    mesh_free(m);
    store_mesh_free(&sm);
}

/* Pooled rows against the statistics of the stores' errors over the seeds. */
static void test_pooled(void)
{
    run_exp x;
    CHECK(run_parse_text("pool.exp", "surface = torus\nh = 0.2 0.1\nrho = 0.3\nseeds = 1 2 3\n"
                                     "estimators = taubin_quad\nquantities = H theta\n", &x) == HX_OK);
    char path[600];
    CHECK(make_cell(&x, 0, "pool", 0, path, sizeof path) == HX_OK);
    FILE *t = tmpfile();
    char *cells[] = {path};
    CHECK(run_table(&x, 1, cells, t, NULL, NULL) == HX_OK);
    trow rows[64];
    int nr = read_table(t, rows, 64);
    fclose(t);
    CHECK(nr == 2 * (3 + 1) * 2);
    store_reader r;
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    if (store_open(&r, path) != HX_OK) {
        CHECK(0);
        return;
    }
    double *e[2] = {NULL, NULL};
    size_t ne[2] = {0, 0}, cap = 0;
    int checked = 0;
    for (uint32_t k = 0; k < r.h.nmesh; k++) {
        CHECK(store_next_mesh(&r, &sm) == HX_OK);
        if (sm.seed_index == 0)
            ne[0] = ne[1] = 0;
        if (cap < 3 * sm.nv) {
            cap = 3 * sm.nv;
            e[0] = realloc(e[0], cap * sizeof(double));
            e[1] = realloc(e[1], cap * sizeof(double));
        }
        for (size_t i = 0; i < sm.nv; i++) {
            if ((sm.flags[i] & STORE_VFLAG) || !(sm.flags[i] & STORE_COMPLETE))
                continue;
            e[0][ne[0]++] = sm.err[Q_H][i];
            if (!(sm.flags[i] & STORE_UMBILIC))
                e[1][ne[1]++] = sm.err[Q_THETA][i];
        }
        if (sm.seed_index + 1 < sm.nseed)
            continue;
        for (int q = 0; q < 2; q++) {
            met_stats st;
            met_compute(e[q], ne[q], &st);
            /* Rows of this size: 3 seeds x 2 quantities, then 2 pooled. */
            const trow *pr = &rows[(int) (k / 3) * 8 + 6 + q];
            CHECK(strcmp(pr->seed, "all") == 0 && strcmp(pr->q, q ? "theta" : "H") == 0);
            CHECK(pr->measured == (long) st.n);
            CHECK_CLOSE(pr->rms, st.rms, 1e-6);
            CHECK_CLOSE(pr->median, st.median, 1e-6);
            CHECK_CLOSE(pr->p99, st.p99, 1e-6);
            CHECK_CLOSE(pr->max, st.max, 1e-6);
            checked++;
        }
    }
    CHECK(checked == 4);
    store_close(&r);
    store_mesh_free(&sm);
    free(e[0]);
    free(e[1]);
}

/* Tables of a study with one-ring, two-ring and composed specs under each measure. */
static int measure_table(const char *measure, char cells[][600], trow *rows, int cap)
{
    char text[600];
    snprintf(text, sizeof text,
             "surface = expgraph\ngrid = 20x20\nrho = 0.3\nestimators = cotan_mixed jet3 tangent@normal_max\n"
             "quantities = H\nmeasure = %s\n", measure);
    run_exp x;
    if (run_parse_text("measure.exp", text, &x) != HX_OK)
        return -1;
    char *cp[3] = {cells[0], cells[1], cells[2]};
    if (!cells[0][0]) {
        const char *names[3] = {"m_cotan", "m_jet3", "m_tangent"};
        for (int k = 0; k < 3; k++)
            if (make_cell(&x, k, names[k], 0, cells[k], 600) != HX_OK)
                return -1;
    }
    FILE *t = tmpfile();
    int rc = run_table(&x, 3, cp, t, NULL, NULL);
    int n = rc ? -1 : read_table(t, rows, cap);
    fclose(t);
    return n;
}

static void test_measures(void)
{
    char cells[3][600] = {"", "", ""};
    trow r[8];
    /* 20 x 20 grid: 400 vertices, 18^2 interior, 16^2 at hop distance >= 2. */
    CHECK(measure_table("complete", cells, r, 8) == 3);
    CHECK(strcmp(r[0].est, "cotan_mixed") == 0 && r[0].measured == 18 * 18);
    CHECK(strcmp(r[1].est, "jet3") == 0 && r[1].measured == 16 * 16);
    /* tangent (one ring) over normal_max (one ring): hop distance >= 2 too */
    CHECK(strcmp(r[2].est, "tangent") == 0 && r[2].measured == 16 * 16);
    /* Same cells, other masks: no estimator reruns (the cells are reused). */
    CHECK(measure_table("interior", cells, r, 8) == 3);
    CHECK(r[0].measured == 18 * 18 && r[1].measured == 18 * 18 && r[2].measured == 18 * 18);
    CHECK(measure_table("common", cells, r, 8) == 3);
    CHECK(r[0].measured == r[1].measured && r[1].measured == r[2].measured && r[0].measured > 0 &&
          r[0].measured <= 16 * 16);
    CHECK(r[0].nonfinite == 0 && r[1].nonfinite == 0 && r[2].nonfinite == 0);
}

/* A refused store: the message names the cell and says how to rebuild it. */
static void refused(const run_exp *x, const char *path, const char *why)
{
    FILE *t = tmpfile();
    char *cells[] = {(char *) path};
    hx_set_quiet(1);
    int rc = run_table(x, 1, cells, t, NULL, NULL);
    hx_set_quiet(0);
    fclose(t);
    const char *msg = hx_last_error();
    int ok = rc != HX_OK && strstr(msg, path) && strstr(msg, "rm ") && strstr(msg, why);
    if (!ok)
        printf("  refusal message: %s\n", msg);
    CHECK(ok);
}

static void test_refused(void)
{
    run_exp x;
    CHECK(run_parse_text("bad.exp", "surface = expgraph\nh = 0.2\nestimators = cotan_mixed\nquantities = H\n", &x) ==
          HX_OK);
    char path[600], other[600], tp[700];
    CHECK(make_cell(&x, 0, "good", 0, path, sizeof path) == HX_OK);
    /* Another build: written under another id. */
    store_build_id_override(0x1234);
    CHECK(make_cell(&x, 0, "other", 0, other, sizeof other) == HX_OK);
    store_build_id_override(0);
    refused(&x, other, "another build");
    /* The file's bytes, altered in several ways. */
    char *buf = NULL;
    long n = file_bytes(path, &buf);
    CHECK(n > 64);
    if (n <= 64)
        return;
    struct {
        const char *name, *why;
        long at;
        int len;
    } cases[] = {{"version", "format version", 8, 0}, {"truncated", "truncated", 0, -100},
                 {"flipped", "hash", n / 2, 0}, {"text", "not a result store", 0, 0}};
    for (int c = 0; c < 4; c++) {
        char bad[600];
        snprintf(bad, sizeof bad, "%s/%s.cell", dir, cases[c].name);
        snprintf(tp, sizeof tp, "%s.time", bad);
        char *copy = malloc((size_t) n);
        memcpy(copy, buf, (size_t) n);
        long len = n;
        if (c == 0)
            copy[8] = 0;                 /* version 0 */
        if (c == 1)
            len = n - 100;
        if (c == 2)
            copy[n / 2] ^= 1;
        FILE *fp = fopen(bad, "wb");
        if (c == 3)
            fputs(run_header, fp), fputc('\n', fp);
        else
            fwrite(copy, 1, (size_t) len, fp);
        fclose(fp);
        char src[1500];
        snprintf(src, sizeof src, "cp %s.time %s", path, tp);
        CHECK(system(src) == 0);
        refused(&x, bad, cases[c].why);
        free(copy);
    }
    free(buf);
    /* The good one is read. */
    FILE *t = tmpfile();
    char *cells[] = {path};
    CHECK(run_table(&x, 1, cells, t, NULL, NULL) == HX_OK);
    fclose(t);
}

/* The dump as the cell run wrote it, from a direct run of spec 0 (quantity H). */
static int reference_dump(const run_exp *x, const char *path)
{
    samp_opts o;
    samp_info info;
    run_mesh_opts(x, 0, 0, 0, 0, &o);
    samp_noise nz = {SAMP_NOISE_NONE, 0.0, 1.0};
    mesh *m = NULL;
    if (samp_mesh_cached(NULL, x->samplers[0], x->surf[0], x->par[0], &o, &nz, &m, &info))
        return HX_EINVAL;
    est_out out;
    double secs;
    FILE *fp = fopen(path, "w");
    int rc = fp ? est_run(x->spec[0].e, NULL, m, NULL, 0, &out, &secs) : HX_EIO;
    if (!rc) {
        fprintf(fp, "# %s %s %s rho %g h %g seed %lu: x y z error_H interior (per face: a b, c c)\n", x->name,
                x->spec[0].label, x->surf[0]->name, x->rho[0], info.h, x->seed[0]);
        for (size_t f = 0; f < m->nf; f++)
            for (int c = 0; c < 4; c++) {
                size_t i = (size_t) m->f[3 * f + (c < 3 ? c : 2)];
                surf_point p;
                x->surf[0]->eval(x->par[0], m->uv[2 * i], m->uv[2 * i + 1], &p);
                fprintf(fp, "%.9g %.9g %.9g %.9g %d\n%s", m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2],
                        out.H[i] - p.H, m->vflag[i] == 0, c == 1 ? "\n" : c == 3 ? "\n\n" : "");
            }
        est_out_free(&out);
    }
    if (fp)
        fclose(fp);
    mesh_free(m);
    return rc;
}

static int same_bytes(const char *a, const char *b)
{
    char *ba = NULL, *bb = NULL;
    long na = file_bytes(a, &ba), nb = file_bytes(b, &bb);
    int same = na > 0 && na == nb && memcmp(ba, bb, (size_t) na) == 0;
    free(ba);
    free(bb);
    return same;
}

static void dump_case(const char *tag, const char *text)
{
    char ep[600], ref[600], cmdv[600], study[600], cell[600];
    snprintf(ep, sizeof ep, "%s/%s.exp", dir, tag);
    FILE *fp = fopen(ep, "w");
    CHECK(fp != NULL);
    if (!fp)
        return;
    fputs(text, fp);
    fclose(fp);
    run_exp x;
    CHECK(run_parse(ep, &x) == HX_OK);
    CHECK(make_cell(&x, 0, tag, 0, cell, sizeof cell) == HX_OK);
    snprintf(ref, sizeof ref, "%s/%s-ref.vtx", dir, tag);
    snprintf(cmdv, sizeof cmdv, "%s/%s-cmd.vtx", dir, tag);
    snprintf(study, sizeof study, "%s/%s-study.vtx", dir, tag);
    CHECK(reference_dump(&x, ref) == HX_OK);
    /* harness dump CELL -o FILE (the study file named in the cell) */
    char *argv[] = {"dump", cell, "-o", cmdv, NULL};
    CHECK(cmd_dump(4, argv) == 0);
    CHECK(same_bytes(ref, cmdv));
    /* run_study's dump sink, from its temporary store */
    FILE *rows = tmpfile(), *vtx = fopen(study, "w");
    run_sinks sk = {rows, NULL, vtx};
    CHECK(rows && vtx && run_study(&x, NULL, &sk, 0) == HX_OK);
    if (rows)
        fclose(rows);
    if (vtx)
        fclose(vtx);
    CHECK(same_bytes(ref, study));
}

static void test_dump(void)
{
    dump_case("dgrid", "surface = expgraph\ngrid = 9x9\nrho = 0.3\nestimators = cotan_mixed tangent\n"
                       "quantities = H\ndump = cotan_mixed\n");
    dump_case("ddel", "surface = torus\nsampler = delaunay\nh = 0.3\nseeds = 4\nestimators = jet2\n"
                      "quantities = H\ndump = jet2\n");
    /* The study changed under the cell: refused, nothing written. */
    char ep[600], cell[600], out[600];
    snprintf(ep, sizeof ep, "%s/dgrid.exp", dir);
    snprintf(cell, sizeof cell, "%s/dgrid.cell", dir);
    snprintf(out, sizeof out, "%s/changed.vtx", dir);
    FILE *fp = fopen(ep, "w");
    if (fp) {
        fputs("surface = expgraph\ngrid = 11x11\nrho = 0.3\nestimators = cotan_mixed\nquantities = H\n", fp);
        fclose(fp);
    }
    char *argv[] = {"dump", cell, "-o", out, NULL};
    int q = hx_set_quiet(1);
    CHECK(cmd_dump(4, argv) == 1);
    hx_set_quiet(q);
    CHECK(access(out, F_OK) != 0);
}

/* A record of nv vertices with quantities qs and values of every kind (NaN too). */
static void fake_record(store_mesh *m, size_t nv, unsigned qs)
{
    memset(m, 0, sizeof *m);
    snprintf(m->surface, sizeof m->surface, "expgraph");
    snprintf(m->sampler, sizeof m->sampler, "grid");
    snprintf(m->noise, sizeof m->noise, "none");
    m->rho = 0.3;
    m->h = 0.01;
    m->seed = 7;
    m->nseed = 1;
    m->nv = nv;
    m->flags = calloc(nv, 1);
    m->hop = calloc(nv, 1);
    m->min_angle = calloc(nv, sizeof(float));
    for (size_t i = 0; i < nv; i++) {
        m->flags[i] = (unsigned char) (i % 32);
        m->hop[i] = (unsigned char) (i % 256);
        m->min_angle[i] = i % 17 == 0 ? (float) NAN : (float) (i % 6000) / 100.0f;
    }
    for (int q = 0; q < Q_COUNT; q++)
        if (qs & (1u << q)) {
            m->est[q] = malloc(nv * sizeof(double));
            m->err[q] = malloc(nv * sizeof(double));
            for (size_t i = 0; i < nv; i++) {
                m->est[q][i] = i % 13 == 0 ? (double) NAN : sin((double) (i + 31 * (size_t) q));
                m->err[q][i] = i % 11 == 0 ? (double) INFINITY : 1e-3 * cos((double) i * 0.7 + q);
            }
        }
}

static long stream_bytes(FILE *fp, char **buf)
{
    long n = ftell(fp);
    rewind(fp);
    *buf = malloc((size_t) n + 1);
    if (!*buf || fread(*buf, 1, (size_t) n, fp) != (size_t) n)
        return -1;
    return n;
}

/* store_put_mesh against the chunked writer, with and without estimates. */
static void test_chunked_writer(void)
{
    const size_t nv = 3001;
    const unsigned qs = (1u << Q_H) | (1u << Q_K) | (1u << Q_THETA);
    const size_t piece[] = {1, 7, 1000, 4096};
    for (int has_est = 0; has_est < 2; has_est++) {
        store_mesh m;
        fake_record(&m, nv, qs);
        store_head h;
        memset(&h, 0, sizeof h);
        snprintf(h.study, sizeof h.study, "chunks");
        snprintf(h.spec, sizeof h.spec, "jet3");
        h.has_est = has_est;
        h.quantities = qs;
        h.umbilic = 1e-3;
        h.nmesh = 2;
        FILE *a = tmpfile(), *b = tmpfile();
        store_writer wa, wb;
        CHECK(a && b);
        if (!a || !b)
            return;
        CHECK(store_begin(&wa, a, "whole", &h) == HX_OK);
        CHECK(store_begin(&wb, b, "chunked", &h) == HX_OK);
        for (int rec = 0; rec < 2; rec++) {
            CHECK(store_put_mesh(&wa, &m, qs) == HX_OK);
            CHECK(store_put_mesh_begin(&wb, &m, qs) == HX_OK);
            int k = rec;   /* a different piece pattern per record */
            for (int q = 0; q < Q_COUNT; q++) {
                if (!(qs & (1u << q)))
                    continue;
                for (int part = 0; part < 1 + has_est; part++) {
                    const double *v = part == 0 && has_est ? m.est[q] : m.err[q];
                    for (size_t i = 0; i < nv;) {
                        size_t n = piece[k++ % 4];
                        n = n < nv - i ? n : nv - i;
                        CHECK(store_put_values(&wb, v + i, n) == HX_OK);
                        i += n;
                    }
                }
            }
            CHECK(store_put_mesh_end(&wb) == HX_OK);
        }
        CHECK(store_end(&wa) == HX_OK);
        CHECK(store_end(&wb) == HX_OK);
        char *ba = NULL, *bb = NULL;
        long na = stream_bytes(a, &ba), nb = stream_bytes(b, &bb);
        CHECK(na > (long) (2 * nv * (has_est ? 6 : 3) * 8) && na == nb && memcmp(ba, bb, (size_t) na) == 0);
        free(ba);
        free(bb);
        /* A value too many, a record ended short, a store ended inside a record. */
        rewind(b);
        h.nmesh = 1;
        int quiet = hx_set_quiet(1);
        CHECK(store_begin(&wb, b, "chunked", &h) == HX_OK);
        CHECK(store_put_mesh_begin(&wb, &m, qs) == HX_OK);
        CHECK(store_put_values(&wb, m.err[Q_H], nv) == HX_OK);
        CHECK(store_put_mesh_end(&wb) == HX_EINVAL);
        CHECK(store_end(&wb) == HX_EINVAL);
        CHECK(store_put_values(&wb, m.err[Q_H], nv * (has_est ? 6 : 3)) == HX_EINVAL);
        CHECK(store_put_mesh_begin(&wb, &m, qs) == HX_EINVAL);
        hx_set_quiet(quiet);
        fclose(a);
        fclose(b);
        store_mesh_free(&m);
    }
}

/* A study's streamed cells against errors and estimates from whole arrays. */
static void test_streamed_exact(void)
{
    static const char *const specs[] = {"tangent", "tangent@normal_max", "jet3"};
    run_exp x;
    /* 151 x 151 = 22801 vertices: more than one chunk of the runner (16384). */
    CHECK(run_parse_text("stream.exp", "surface = expgraph\ngrid = 151x151\nrho = 0.3\n"
                                       "estimators = tangent tangent@normal_max jet3\nquantities = H K theta\n"
                                       "histogram = -1 1 11\n", &x) == HX_OK);
    mesh *m = NULL;
    samp_info info;
    CHECK(run_resample_mesh(&x, 0, NULL, &m, &info) == HX_OK);
    if (!m)
        return;
    size_t nv = m->nv;
    CHECK(nv == 22801);
    est_out t;
    memset(&t, 0, sizeof t);
    t.n = malloc(3 * nv * sizeof(double));
    t.H = malloc(nv * sizeof(double));
    t.K = malloc(nv * sizeof(double));
    t.k1 = malloc(nv * sizeof(double));
    t.k2 = malloc(nv * sizeof(double));
    t.d1 = malloc(3 * nv * sizeof(double));
    for (size_t i = 0; i < nv; i++) {
        surf_point p;
        x.surf[0]->eval(x.par[0], m->uv[2 * i], m->uv[2 * i + 1], &p);
        memcpy(t.n + 3 * i, p.n, sizeof p.n);
        memcpy(t.d1 + 3 * i, p.d1, sizeof p.d1);
        t.H[i] = p.H;
        t.K[i] = p.K;
        t.k1[i] = p.k1;
        t.k2[i] = p.k2;
    }
    for (int k = 0; k < 3; k++) {
        char path[600];
        CHECK(make_cell(&x, k, "stream", 2, path, sizeof path) == HX_OK);
        const est_spec *s = &x.spec[k];
        est_out nrm, o;
        double secs;
        memset(&nrm, 0, sizeof nrm);
        const double *nin = t.n;
        if (s->normal) {
            CHECK(est_run(s->normal, s->npar, m, NULL, 1, &nrm, &secs) == HX_OK);
            nin = nrm.n;
        }
        CHECK(est_run(s->e, s->par, m, nin, 0, &o, &secs) == HX_OK);
        store_reader r;
        store_mesh sm;
        memset(&sm, 0, sizeof sm);
        long bad_err = 0, bad_est = 0, checked = 0;
        if (store_open(&r, path) == HX_OK && store_next_mesh(&r, &sm) == HX_OK && sm.nv == nv) {
            CHECK(r.h.has_est);
            for (int q = 0; q < Q_COUNT; q++) {
                if (!(r.h.quantities & (1u << q)))
                    continue;
                for (size_t i = 0; i < nv; i++) {
                    int skip;
                    double e = run_vertex_error(q, &o, &t, i, -1.0, &skip), v = run_vertex_estimate(q, &o, i);
                    bad_err += memcmp(&e, &sm.err[q][i], sizeof e) != 0;
                    bad_est += memcmp(&v, &sm.est[q][i], sizeof v) != 0;
                    checked++;
                }
            }
        } else {
            CHECK(0);
        }
        store_close(&r);
        CHECK(checked == (long) nv * (k == 2 ? 3 : 1));
        if (bad_err || bad_est)
            fprintf(stderr, "  %s: %ld errors and %ld estimates differ from whole arrays\n", specs[k], bad_err,
                    bad_est);
        CHECK(bad_err == 0 && bad_est == 0);
        store_mesh_free(&sm);
        est_out_free(&o);
        est_out_free(&nrm);
    }
    est_out_free(&t);
    mesh_free(m);
}

void test_store(void)
{
    snprintf(dir, sizeof dir, "/tmp/hx-store-XXXXXX");
    if (!mkdtemp(dir)) {
        CHECK(0);
        return;
    }
    test_deterministic();
    test_new_metric();
    test_pooled();
    test_measures();
    test_refused();
    test_dump();
    test_chunked_writer();
    test_streamed_exact();
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    CHECK(system(cmd) == 0);
}
