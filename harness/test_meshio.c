/* test_meshio.c: mesh files (PLY, OFF, OBJ) and the export / eval commands.
 *
 * Round trips must be exact (binary PLY bit for bit, %.17g text as well), rings
 * rebuilt identically; hand-made files check big-endian binary PLY with float
 * coordinates and skipped elements, and OBJ reference forms; every bad file must
 * fail with a message naming the file and the problem, leaving *out NULL; the
 * commands must write nothing on bad input, and eval must give the same numbers as
 * calling the estimator directly.  Meshes from other tools: a triangle soup (each
 * face with its own corners, as converted from STL) welds back to the closed mesh
 * exactly (counts, positions, faces, first-occurrence map), a sliver collapses and
 * is dropped, a weld that would make a non-manifold or misoriented edge is refused
 * leaving the mesh as it was, the survey counts are exact (including the documented
 * zero-area threshold and -0 = +0), and eval welds by default (finite interior
 * results, input_vertex column) or not with --no-weld (every vertex a boundary
 * vertex: NaN).  All files live in a mkdtemp directory.                        */
#include "../estimators/estimator.h"
#include "../surfaces/surface.h"
#include "cmds.h"
#include "hx.h"
#include "hxtest.h"
#include "meshio.h"
#include "samp.h"
#include "test_util.h"

#include <dirent.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char tdir[64];

static const char *tpath(char *buf, const char *name)
{
    snprintf(buf, 256, "%s/%s", tdir, name);
    return buf;
}

static void put_text(const char *path, const char *text) { tu_put_file(path, text, strlen(text)); }

static int exists(const char *path) { return access(path, F_OK) == 0; }

/* Bits equal, or both NaN. */
static int same_value(double a, double b)
{
    return (isnan(a) && isnan(b)) || memcmp(&a, &b, sizeof a) == 0;
}

/* The mesh that is written and read back: 9 x 7 perturbed samples of expgraph. */
static mesh *sample_mesh(void)
{
    const surface *s = surf_find("expgraph");
    HX_ASSERT(s);
    double par[SURF_MAXPAR];
    HX_ASSERT(surf_params(s, NULL, par) == HX_OK);
    samp_opts o = {.nu = 9, .nv = 7, .rho = 0.3, .seed = 5, .p = {SAMP_DIAG_ALTERNATE}};
    mesh *m;
    HX_ASSERT(samp_grid_mesh(s, par, &o, &m, NULL) == HX_OK);
    return m;
}

/* b has the positions, faces and rings of a, and no uv. */
static void check_same_mesh(const mesh *a, const mesh *b)
{
    CHECK(b != NULL);
    if (!b)
        return;
    CHECK(b->nv == a->nv && b->nf == a->nf);
    if (b->nv != a->nv || b->nf != a->nf)
        return;
    CHECK(memcmp(a->x, b->x, 3 * a->nv * sizeof(double)) == 0);
    CHECK(memcmp(a->f, b->f, 3 * a->nf * sizeof(int)) == 0);
    CHECK(b->uv == NULL);
    CHECK(b->ring_off != NULL && b->vflag != NULL);
    if (!b->ring_off)
        return;
    CHECK(memcmp(a->vflag, b->vflag, a->nv) == 0);
    CHECK(memcmp(a->ring_off, b->ring_off, (a->nv + 1) * sizeof(int)) == 0);
    CHECK(memcmp(a->ring, b->ring, (size_t) a->ring_off[a->nv] * sizeof(int)) == 0);
    CHECK(b->max_valence == a->max_valence);
}

static void test_round_trips(void)
{
    char p1[256], p2[256], p3[256];
    mesh *m = sample_mesh();
    size_t nv = m->nv;
    double *w = malloc(nv * 2 * sizeof(double));
    for (size_t i = 0; i < nv; i++) {
        w[2 * i] = sin(2.385 * (double) i) * 1e-3 + 1.0 / 3.0;  /* not representable in short form */
        w[2 * i + 1] = (double) (i % 7);
    }
    w[3 * 2] = (double) NAN;
    meshio_vprop props[2] = {{"w", w, 2, 0, MESHIO_DOUBLE}, {"tag", w, 2, 1, MESHIO_UCHAR}};
    const char *names[3] = {"w", "tag", "missing"};

    /* Binary and ASCII PLY with properties, OFF without. */
    for (int ascii = 0; ascii <= 1; ascii++) {
        tpath(p1, ascii ? "rt_ascii.ply" : "rt_bin.ply");
        CHECK(meshio_write_ply(p1, m, props, 2, ascii) == HX_OK);
        mesh *r = NULL;
        double *vals[3];
        CHECK(meshio_read_vprops(p1, &r, 3, names, vals) == HX_OK);
        check_same_mesh(m, r);
        CHECK(vals[0] != NULL && vals[1] != NULL && vals[2] == NULL);
        int wok = vals[0] != NULL, tok = vals[1] != NULL;
        for (size_t i = 0; i < nv && wok && tok; i++) {
            wok &= same_value(vals[0][i], w[2 * i]);
            tok &= vals[1][i] == w[2 * i + 1];
        }
        CHECK(wok);
        CHECK(tok);
        for (int k = 0; k < 3; k++)
            free(vals[k]);
        mesh_free(r);
    }
    tpath(p2, "rt.off");
    CHECK(meshio_write_off(p2, m) == HX_OK);
    mesh *r = NULL;
    CHECK(meshio_read(p2, &r) == HX_OK);
    check_same_mesh(m, r);
    mesh_free(r);

    /* The binary file is exactly header + 8 bytes per double + 13 per face. */
    tpath(p3, "rt_bin.ply");
    FILE *fp = fopen(p3, "rb");
    HX_ASSERT(fp);
    fseek(fp, 0, SEEK_END);
    long size = ftell(fp);
    char head[1024];
    rewind(fp);
    size_t got = fread(head, 1, sizeof head - 1, fp);
    fclose(fp);
    head[got] = '\0';
    char *eh = strstr(head, "end_header\n");
    CHECK(eh != NULL);
    if (eh)
        CHECK(size == (long) (eh + 11 - head) + (long) (nv * (4 * 8 + 1) + m->nf * 13));
    CHECK(strstr(head, "format binary_little_endian 1.0\n") != NULL);
    CHECK(strstr(head, "property list uchar int vertex_indices\n") != NULL);
    free(w);
    mesh_free(m);
}

/* Big-endian helpers for the hand-made binary file. */
static unsigned char *be(unsigned char *p, uint64_t v, int n)
{
    for (int k = n - 1; k >= 0; k--)
        *p++ = (unsigned char) (v >> (8 * k));
    return p;
}

static unsigned char *be_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    return be(p, u, 4);
}

static unsigned char *be_f64(unsigned char *p, double d)
{
    uint64_t u;
    memcpy(&u, &d, 8);
    return be(p, u, 8);
}

/* A tetrahedron with outward faces (closed: every vertex interior). */
static const double tet_x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const int tet_f[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

static void check_tet(const mesh *m)
{
    CHECK(m != NULL);
    if (!m)
        return;
    CHECK(m->nv == 4 && m->nf == 4);
    if (m->nv != 4 || m->nf != 4)
        return;
    CHECK(memcmp(m->x, tet_x, sizeof tet_x) == 0);
    CHECK(memcmp(m->f, tet_f, sizeof tet_f) == 0);
    CHECK(mesh_interior_count(m) == 4);
    CHECK(m->uv == NULL);
}

static void test_handmade(void)
{
    char p[256];
    /* Big endian, float x y z, a leading element to skip, lists in the vertex
     * element, a signed short property, uint list counts, face flags. */
    const char *hdr = "ply\r\nformat binary_big_endian 1.0\r\ncomment hand made\r\n"
                      "element info 1\r\nproperty list uchar short junk\r\n"
                      "element vertex 4\r\nproperty float x\r\nproperty short tag\r\n"
                      "property float y\r\nproperty float z\r\nproperty list uint uchar extra\r\n"
                      "property double w\r\nelement face 4\r\nproperty uchar flags\r\n"
                      "property list uchar uint vertex_indices\r\nend_header\r\n";
    unsigned char buf[1024], *q = buf;
    memcpy(q, hdr, strlen(hdr));
    q += strlen(hdr);
    *q++ = 2;
    q = be(q, 7, 2);
    q = be(q, 65535, 2);
    for (int i = 0; i < 4; i++) {
        q = be_f32(q, (float) tet_x[3 * i]);
        q = be(q, (uint64_t) (uint16_t) (int16_t) (-300 * i), 2);
        q = be_f32(q, (float) tet_x[3 * i + 1]);
        q = be_f32(q, (float) tet_x[3 * i + 2]);
        q = be(q, 1, 4);
        *q++ = 9;
        q = be_f64(q, i + 0.125);
    }
    for (int t = 0; t < 4; t++) {
        *q++ = 0xff;
        *q++ = 3;
        for (int c = 0; c < 3; c++)
            q = be(q, (uint64_t) tet_f[3 * t + c], 4);
    }
    tpath(p, "tet_be.ply");
    tu_put_file(p, buf, (size_t) (q - buf));
    mesh *m = NULL;
    const char *names[2] = {"w", "tag"};
    double *vals[2];
    CHECK(meshio_read_vprops(p, &m, 2, names, vals) == HX_OK);
    check_tet(m);
    CHECK(vals[0] && vals[1]);
    if (vals[0] && vals[1])
        for (int i = 0; i < 4; i++) {
            CHECK(vals[0][i] == i + 0.125);
            CHECK(vals[1][i] == -300.0 * i);
        }
    free(vals[0]);
    free(vals[1]);
    mesh_free(m);

    /* OBJ: v/vt/vn forms, negative indices, other statements, CRLF lines. */
    tpath(p, "tet.obj");
    put_text(p, "# tetrahedron\r\nmtllib none.mtl\no tet\nv 0 0 0\nv 1 0 0\r\nv 0 1 0\nv 0 0 1\n"
                "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\ng side\ns off\nusemtl x\n"
                "f 1/1/1 3/3/1 2/2/1\nf 1//1 2//1 4//1\r\nf -4/1 -1/2 -2/3\nf 2 3 4\n");
    m = NULL;
    CHECK(meshio_read(p, &m) == HX_OK);
    check_tet(m);
    mesh_free(m);

    /* ASCII PLY with vertex_index, int counts, extra element after the faces. */
    tpath(p, "tet_ascii.ply");
    put_text(p, "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
                "property double z\nproperty uchar red\nelement face 4\n"
                "property list int int vertex_index\nelement edge 1\nproperty int a\nproperty int b\n"
                "end_header\n0 0 0 255\n1 0 0 0\n0 1 0 1\n0 0 1 2\n3 0 2 1\n3 0 1 3\n3 0 3 2\n"
                "3 1 2 3\n0 1\n");
    m = NULL;
    CHECK(meshio_read(p, &m) == HX_OK);
    check_tet(m);
    mesh_free(m);

    /* OFF with comments, counts on the first line, colours after faces. */
    tpath(p, "tet.off");
    put_text(p, "OFF 4 4 6 # counts here\n# comment\n0 0 0\n1 0 0\n\n0 1 0\n0 0 1\n"
                "3 0 2 1 255 0 0\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    m = NULL;
    CHECK(meshio_read(p, &m) == HX_OK);
    check_tet(m);
    mesh_free(m);
}

typedef struct {
    const char *name;    /* file in the temporary directory */
    const char *text;    /* content (NULL: already written) */
    const char *want;    /* substring of the message */
} bad_case;

static void test_bad_files(void)
{
    char p[256];
    /* A truncated binary PLY: a good file minus its last 5 bytes. */
    {
        mesh *m = sample_mesh();
        tpath(p, "full.ply");
        HX_ASSERT(meshio_write_ply(p, m, NULL, 0, 0) == HX_OK);
        mesh_free(m);
        FILE *fp = fopen(p, "rb");
        HX_ASSERT(fp);
        static unsigned char buf[1 << 16];
        size_t n = fread(buf, 1, sizeof buf, fp);
        fclose(fp);
        HX_ASSERT(n > 100 && n < sizeof buf);
        tu_put_file(tpath(p, "trunc.ply"), buf, n - 5);
        /* Cut inside the header as well. */
        tu_put_file(tpath(p, "trunc_head.ply"), buf, 40);
    }
    tu_put_file(tpath(p, "empty.obj"), "", 0);
    static const char tri3[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\n";
    char nonman[256], orient[256], objrange[256];
    snprintf(nonman, sizeof nonman, "%sf 1 2 3\nf 2 1 4\nf 1 2 5\n", tri3);
    snprintf(orient, sizeof orient, "%sf 1 2 3\nf 1 2 4\n", tri3);
    snprintf(objrange, sizeof objrange, "%sf 1 2 6\n", tri3);
    const bad_case cases[] = {
        {"trunc.ply", NULL, "truncated"},
        {"trunc_head.ply", NULL, "end_header"},
        {"count.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n", "counts in the header"},
        {"count2.off", "OFF\n2 1 0\n0 0 0\n1 0 0\n0.5 1 0\n3 0 1 2\n", "wrong vertex count"},
        {"count3.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n", "after the last face"},
        {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "range.off:6: face 0 uses vertex 3, out of range"},
        {"range.obj", objrange, "range.obj:6: face 0 uses vertex 6, out of range"},
        {"range.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "out of range"},
        {"negrange.obj", "v 0 0 0\nv 1 0 0\nf 1 2 -3\n", "out of range"},
        {"zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "start at 1"},
        {"quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
         "quad.off:7: face 0 has 4 vertices; only triangles are supported"},
        {"quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 2 3 4\n",
         "face 1 has 4 vertices; only triangles are supported"},
        {"quad.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                     "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                     "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
         "face 0 has 4 vertices; only triangles are supported"},
        {"nonman.obj", nonman, "edge 0-1 is shared by 3 faces"},
        {"orient.obj", orient, "inconsistent orientation"},
        {"repeat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", "repeats a vertex"},
        {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj:2: vertex 1 has a non-finite coordinate"},
        {"inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n", "non-finite"},
        {"nan.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                    "property double z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n", "non-finite"},
        {"mesh.stl", "solid x\n", "unknown mesh format '.stl'; supported: .ply .off .obj"},
        {"noext", "OFF\n", "unknown mesh format"},
        {"empty.obj", NULL, "empty file"},
        {"nofaces.obj", "v 0 0 0\n# nothing else\n", "empty mesh"},
        {"notoff.off", "PLY\n3 1 0\n", "not an OFF file"},
        {"notply.ply", "OFF\n3 1 0\n", "not a PLY file"},
        {"missing.off", NULL, "cannot open"},
    };
    int quiet = hx_set_quiet(1);
    mesh dummy;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const bad_case *c = cases + k;
        tpath(p, c->name);
        if (c->text)
            put_text(p, c->text);
        mesh *m = &dummy;
        int rc = meshio_read(p, &m);
        const char *msg = hx_last_error();
        char what[600];
        snprintf(what, sizeof what, "bad file %s: rc %d, *out %s, message '%s' (want '%s')",
                 c->name, rc, m ? "set" : "NULL", rc ? msg : "(none)", c->want);
        if (rc == HX_OK || m != NULL || !strstr(msg, p) || !strstr(msg, c->want))
            hxt_fail_msg(__FILE__, __LINE__, what);
        else
            CHECK(1);
        if (rc == HX_OK && m != &dummy)
            mesh_free(m);
    }
    /* Requested properties are NULL after a failure. */
    const char *names[1] = {"x"};
    double *vals[1] = {(double *) &dummy};
    mesh *m = &dummy;
    CHECK(meshio_read_vprops(tpath(p, "range.ply"), &m, 1, names, vals) != HX_OK);
    CHECK(m == NULL && vals[0] == NULL);
    hx_set_quiet(quiet);
}

/* Run a command with stdout sent to /dev/null (for --help). */
static int run_silent(int (*cmd)(int, char **), int argc, char **argv)
{
    fflush(stdout);
    int saved = dup(1), nul = open("/dev/null", O_WRONLY);
    HX_ASSERT(saved >= 0 && nul >= 0);
    dup2(nul, 1);
    close(nul);
    int rc = cmd(argc, argv);
    fflush(stdout);
    dup2(saved, 1);
    close(saved);
    return rc;
}

#define ARGC(a) ((int) (sizeof(a) / sizeof(a[0])))

static void test_commands(void)
{
    char out[256], out2[256], evp[256], tsv[256], offp[256];
    int quiet = hx_set_quiet(1);

    /* export: help, usage errors (2), bad input (1) with nothing written. */
    char *help[] = {"export", "--help"};
    CHECK(run_silent(cmd_export, ARGC(help), help) == 0);
    char *ehelp[] = {"eval", "--help"};
    CHECK(run_silent(cmd_eval, ARGC(ehelp), ehelp) == 0);
    tpath(out, "bad.ply");
    char *bad_surf[] = {"export", "--surface", "nosuch", "--h", "0.5", "-o", out, "--quiet"};
    CHECK(cmd_export(ARGC(bad_surf), bad_surf) == 1);
    CHECK(strstr(hx_last_error(), "unknown surface 'nosuch'") != NULL);
    CHECK(strstr(hx_last_error(), "expgraph") != NULL);
    CHECK(!exists(out));
    char *bad_h[] = {"export", "--surface", "expgraph", "--h", "-0.5", "-o", out};
    CHECK(cmd_export(ARGC(bad_h), bad_h) == 1);
    CHECK(strstr(hx_last_error(), "--h: '-0.5'") != NULL);
    char *bad_num[] = {"export", "--surface", "expgraph", "--h", "0.5", "--rho", "0.1x", "-o", out};
    CHECK(cmd_export(ARGC(bad_num), bad_num) == 1);
    CHECK(strstr(hx_last_error(), "--rho: '0.1x'") != NULL);
    char *bad_grid[] = {"export", "--surface", "expgraph", "--grid", "12by5", "-o", out};
    CHECK(cmd_export(ARGC(bad_grid), bad_grid) == 1);
    CHECK(strstr(hx_last_error(), "--grid: '12by5'") != NULL);
    char *no_out[] = {"export", "--surface", "expgraph", "--h", "0.5"};
    CHECK(cmd_export(ARGC(no_out), no_out) == 2);
    char *both[] = {"export", "--surface", "expgraph", "--h", "0.5", "--grid", "5x5", "-o", out};
    CHECK(cmd_export(ARGC(both), both) == 2);
    char *unknown[] = {"export", "--bogus", "-o", out};
    CHECK(cmd_export(ARGC(unknown), unknown) == 2);
    CHECK(!exists(out));

    /* export with truth: the file's truth is the surface at the file's (u, v). */
    tpath(out, "g.ply");
    char *exp_ok[] = {"export", "--surface", "expgraph", "--grid", "15x13", "--rho", "0.3",
                      "--seed", "3", "--diagonal", "shortest", "-o", out, "--quiet"};
    CHECK(cmd_export(ARGC(exp_ok), exp_ok) == 0);
    const char *tn[8] = {"u", "v", "H", "k1", "d1z", "nx", "interior", "K"};
    double *tv[8];
    mesh *m = NULL;
    CHECK(meshio_read_vprops(out, &m, 8, tn, tv) == HX_OK);
    int all = 1;
    for (int k = 0; k < 8; k++)
        all &= tv[k] != NULL;
    CHECK(all);
    if (m && all) {
        const surface *s = surf_find("expgraph");
        double par[SURF_MAXPAR];
        surf_params(s, NULL, par);
        int ok_x = 1, ok_t = 1, ok_i = 1;
        for (size_t i = 0; i < m->nv; i++) {
            surf_point sp;
            s->eval(par, tv[0][i], tv[1][i], &sp);
            ok_x &= memcmp(sp.x, m->x + 3 * i, sizeof sp.x) == 0;
            ok_t &= sp.H == tv[2][i] && sp.k1 == tv[3][i] && sp.d1[2] == tv[4][i] &&
                    sp.n[0] == tv[5][i] && sp.K == tv[7][i];
            ok_i &= tv[6][i] == (m->vflag[i] == 0 ? 1.0 : 0.0);
        }
        CHECK(m->nv == 15 * 13 && m->nf == 2 * 14 * 12);
        CHECK(ok_x);
        CHECK(ok_t);
        CHECK(ok_i);
        CHECK(mesh_interior_count(m) == 13 * 11);
    }
    for (int k = 0; k < 8; k++)
        free(tv[k]);

    /* eval: the outputs equal the estimators called directly on the read mesh. */
    tpath(evp, "e.ply");
    tpath(tsv, "e.tsv");
    char *ev[] = {"eval", "--mesh", out, "--estimators", "cotan_mixed,tangent,tangent@normal_max",
                  "-o", evp, "--tsv", tsv, "--quiet"};
    CHECK(cmd_eval(ARGC(ev), ev) == 0);
    const char *en[6] = {"cotan_mixed_H", "tangent_H", "tangent_normal_max_H", "flags", "nx", "ny"};
    double *evv[6];
    mesh *me = NULL;
    CHECK(meshio_read_vprops(evp, &me, 6, en, evv) == HX_OK);
    all = 1;
    for (int k = 0; k < 6; k++)
        all &= evv[k] != NULL;
    CHECK(all);
    if (m && me && all) {
        check_same_mesh(m, me);
        size_t nv = m->nv;
        const double *nf_ = NULL;
        const char *nn[3] = {"nx", "ny", "nz"};
        double *nc[3];
        mesh *m2 = NULL;
        CHECK(meshio_read_vprops(out, &m2, 3, nn, nc) == HX_OK);
        double *n = malloc(3 * nv * sizeof(double)), *H = malloc(nv * sizeof(double));
        for (size_t i = 0; i < nv; i++) {
            vec3 v = v3_unit(v3(nc[0][i], nc[1][i], nc[2][i]));
            v3_store(n + 3 * i, v);
        }
        nf_ = n;
        est_out o = {.H = H};
        int eq_t = 1, eq_c = 1, fin = 1, eq_f = 1;
        for (size_t i = 0; i < nv; i++)
            H[i] = (double) NAN;
        est_compute_default(est_find("tangent"), m, nf_, &o);
        for (size_t i = 0; i < nv; i++)
            eq_t &= same_value(H[i], evv[1][i]);
        for (size_t i = 0; i < nv; i++)
            H[i] = (double) NAN;
        est_compute_default(est_find("cotan_mixed"), m, NULL, &o);
        for (size_t i = 0; i < nv; i++) {
            eq_c &= same_value(H[i], evv[0][i]);
            eq_f &= evv[3][i] == m->vflag[i];
            if (m->vflag[i] == 0)
                fin &= isfinite(evv[0][i]) && isfinite(evv[1][i]) && isfinite(evv[2][i]);
        }
        CHECK(eq_t);
        CHECK(eq_c);
        CHECK(eq_f);
        CHECK(fin);
        free(n);
        free(H);
        for (int k = 0; k < 3; k++)
            free(nc[k]);
        mesh_free(m2);
    }
    for (int k = 0; k < 6; k++)
        free(evv[k]);
    mesh_free(me);

    /* The TSV: header row, one row per vertex. */
    FILE *fp = fopen(tsv, "r");
    CHECK(fp != NULL);
    if (fp) {
        char line[4096];
        CHECK(fgets(line, sizeof line, fp) != NULL);
        CHECK(strcmp(line, "vertex\tinput_vertex\tx\ty\tz\tflags\tcotan_mixed_H\ttangent_H\t"
                           "tangent_normal_max_H\n") == 0);
        size_t rows = 0;
        int ident = 1;   /* nothing to weld: input_vertex = vertex */
        while (fgets(line, sizeof line, fp)) {
            long a = -1, b = -2;
            ident &= sscanf(line, "%ld\t%ld", &a, &b) == 2 && a == (long) rows && b == a;
            rows++;
        }
        fclose(fp);
        CHECK(m && rows == m->nv);
        CHECK(ident);
    }
    mesh_free(m);

    /* A mesh without normals: "exact" is refused, naming the fix; nothing written. */
    tpath(offp, "g.off");
    char *exp_off[] = {"export", "--surface", "expgraph", "--h", "0.5", "-o", offp, "--quiet"};
    CHECK(cmd_export(ARGC(exp_off), exp_off) == 0);
    tpath(out2, "e2.ply");
    char *ev_nonormal[] = {"eval", "--mesh", offp, "--estimators", "cotan_mixed,tangent", "-o", out2,
                           "--quiet"};
    CHECK(cmd_eval(ARGC(ev_nonormal), ev_nonormal) == 1);
    CHECK(strstr(hx_last_error(), "no nx ny nz") != NULL);
    CHECK(strstr(hx_last_error(), "tangent@normal_") != NULL);
    CHECK(!exists(out2));
    char *ev_est[] = {"eval", "--mesh", offp, "--estimators", "tangent,normal_max", "--normals",
                      "normal_max", "-o", out2, "--quiet"};
    CHECK(cmd_eval(ARGC(ev_est), ev_est) == 0);
    const char *nn2[2] = {"tangent_normal_max_H", "normal_max_nz"};
    double *v2[2];
    m = NULL;
    CHECK(meshio_read_vprops(out2, &m, 2, nn2, v2) == HX_OK);
    CHECK(v2[0] != NULL && v2[1] != NULL);
    if (v2[1]) {
        int up = 1;   /* expgraph's normals point up (+z) */
        for (size_t i = 0; i < m->nv; i++)
            up &= !(m->vflag[i] == 0) || v2[1][i] > 0.0;
        CHECK(up);
    }
    free(v2[0]);
    free(v2[1]);
    mesh_free(m);
    char *ev_bad[] = {"eval", "--mesh", offp, "--estimators", "cotan_mixed,nosuch", "-o", out2};
    CHECK(cmd_eval(ARGC(ev_bad), ev_bad) == 1);
    CHECK(strstr(hx_last_error(), "nosuch") != NULL);
    char *ev_nomesh[] = {"eval", "--estimators", "cotan_mixed", "-o", out2};
    CHECK(cmd_eval(ARGC(ev_nomesh), ev_nomesh) == 2);
    hx_set_quiet(quiet);
}

/* ---- meshes from other tools: soups, welding, survey -------------------------------- */

/* The octahedron (+x -x +y -y +z -z), one outward face per octant. */
static void octahedron(double x[18], int f[24])
{
    memset(x, 0, 18 * sizeof(double));
    for (int a = 0; a < 3; a++) {
        x[3 * (2 * a) + a] = 1.0;
        x[3 * (2 * a + 1) + a] = -1.0;
    }
    int t = 0;
    for (int sx = 0; sx < 2; sx++)
        for (int sy = 0; sy < 2; sy++)
            for (int sz = 0; sz < 2; sz++, t++) {
                int X = sx, Y = 2 + sy, Z = 4 + sz;   /* sx = 1: -x, ... */
                int odd = (sx + sy + sz) % 2;         /* an odd number of minus signs */
                f[3 * t] = X;
                f[3 * t + 1] = odd ? Z : Y;
                f[3 * t + 2] = odd ? Y : Z;
            }
}

/* The soup of (x, f): face t of the result uses vertices 3t, 3t+1, 3t+2 at the
 * positions of face t's corners; room for `extra` more faces (and vertices),
 * filled by the caller.                                                         */
static mesh *soup_of(const double *x, const int *f, size_t nf, size_t extra)
{
    mesh *s = mesh_alloc(3 * (nf + extra), nf + extra, 0);
    HX_ASSERT(s);
    for (size_t t = 0; t < nf; t++)
        for (int c = 0; c < 3; c++) {
            size_t v = 3 * t + (size_t) c;
            memcpy(s->x + 3 * v, x + 3 * f[3 * t + c], 3 * sizeof(double));
            s->f[v] = (int) v;
        }
    return s;
}

/* Write m as OFF and read it back (rings built). */
static mesh *via_off(const mesh *m, const char *name)
{
    char p[256];
    tpath(p, name);
    HX_ASSERT(meshio_write_off(p, m) == HX_OK);
    mesh *r = NULL;
    HX_ASSERT(meshio_read(p, &r) == HX_OK);
    return r;
}

/* Brute force: the first index with the position of vertex i (bit for bit). */
static size_t first_at(const mesh *m, size_t i)
{
    for (size_t j = 0; j < i; j++)
        if (m->x[3 * j] == m->x[3 * i] && m->x[3 * j + 1] == m->x[3 * i + 1] &&
            m->x[3 * j + 2] == m->x[3 * i + 2])
            return j;
    return i;
}

static size_t count_flag(const mesh *m, unsigned char flag)
{
    size_t n = 0;
    for (size_t i = 0; i < m->nv; i++)
        n += m->vflag[i] == flag;
    return n;
}

/* w is the weld of soup s (read back): positions, faces and map checked face by
 * face against the soup, plus the brute-force first occurrences.                 */
static void check_weld_of(const mesh *s, const mesh *w, const int *map, size_t nf_keep)
{
    int ok_map = 1, ok_x = 1, ok_f = 1;
    size_t j = 0;
    for (size_t i = 0; i < s->nv; i++)
        if (first_at(s, i) == i)
            ok_map &= j < w->nv && map[j++] == (int) i;
    ok_map &= j == w->nv;
    for (size_t k = 0; k < w->nv && ok_map; k++)
        ok_x &= memcmp(w->x + 3 * k, s->x + 3 * (size_t) map[k], 3 * sizeof(double)) == 0;
    for (size_t t = 0; t < nf_keep && ok_map && t < w->nf; t++)
        for (int c = 0; c < 3; c++)
            ok_f &= memcmp(w->x + 3 * w->f[3 * t + c], s->x + 3 * s->f[3 * t + c],
                           3 * sizeof(double)) == 0;
    CHECK(ok_map);
    CHECK(ok_x);
    CHECK(ok_f);
}

static void test_weld(void)
{
    char p[256];
    double ox[18];
    int of[24];
    octahedron(ox, of);

    /* The octahedron soup: 24 boundary vertices, 18 duplicates; welded: closed. */
    mesh *s0 = soup_of(ox, of, 8, 0);
    mesh *s = via_off(s0, "octa_soup.off");
    mesh_free(s0);
    CHECK(s->nv == 24 && s->nf == 8);
    CHECK(count_flag(s, MESH_BOUNDARY) == 24);
    meshio_stats sv;
    CHECK(meshio_survey(s, &sv) == HX_OK);
    CHECK(sv.duplicate == 18 && sv.boundary == 24 && sv.interior == 0 && sv.zero_area == 0 &&
          sv.isolated == 0 && sv.nonmanifold == 0);
    mesh *w = via_off(s, "octa_soup2.off");   /* a copy to weld */
    int map[64];
    size_t merged = 99, dropped = 99;
    CHECK(meshio_weld(w, tpath(p, "octa_soup2.off"), map, &merged, &dropped) == HX_OK);
    CHECK(merged == 18);
    CHECK(dropped == 0);
    CHECK(w->nv == 6 && w->nf == 8);
    if (w->nv == 6 && w->nf == 8) {
        CHECK(count_flag(w, 0) == 6);
        int val4 = 1;
        for (size_t i = 0; i < 6; i++)
            val4 &= mesh_ring_len(w, i) == 4;
        CHECK(val4);
        check_weld_of(s, w, map, 8);
        CHECK(meshio_survey(w, &sv) == HX_OK);
        CHECK(sv.duplicate == 0 && sv.interior == 6 && sv.low_valence == 0 && sv.boundary == 0);
    }
    /* Welding again changes nothing; the map is the identity. */
    CHECK(meshio_weld(w, NULL, map, &merged, &dropped) == HX_OK);
    CHECK(merged == 0 && dropped == 0 && w->nv == 6 && w->nf == 8);
    CHECK(map[0] == 0 && map[5] == 5);
    mesh_free(w);
    mesh_free(s);

    /* A tetrahedron soup plus a sliver with two coincident corners: dropped. */
    s0 = soup_of(tet_x, tet_f, 4, 1);
    memcpy(s0->x + 3 * 12, tet_x, 3 * sizeof(double));        /* corner 0 */
    memcpy(s0->x + 3 * 13, tet_x, 3 * sizeof(double));        /* corner 0 again */
    memcpy(s0->x + 3 * 14, tet_x + 3, 3 * sizeof(double));    /* corner 1 */
    s0->f[12] = 12, s0->f[13] = 13, s0->f[14] = 14;
    s = via_off(s0, "tet_sliver.off");
    mesh_free(s0);
    CHECK(meshio_survey(s, &sv) == HX_OK);
    CHECK(sv.nv == 15 && sv.nf == 5);
    CHECK(sv.zero_area == 1 && sv.zero_area_vertices == 3);
    CHECK(sv.duplicate == 11);
    w = via_off(s, "tet_sliver2.off");
    CHECK(meshio_weld(w, NULL, map, &merged, &dropped) == HX_OK);
    CHECK(merged == 11);
    CHECK(dropped == 1);
    CHECK(w->nv == 4 && w->nf == 4);
    if (w->nv == 4 && w->nf == 4) {
        CHECK(count_flag(w, 0) == 4);
        check_weld_of(s, w, map, 4);
    }
    mesh_free(w);
    mesh_free(s);

    /* Refused welds: three faces on one edge, and two faces using it one way.  The
     * mesh is left exactly as it was.                                             */
    static const char *const fin =
        "OFF\n9 3 0\n0 0 0\n1 0 0\n0 1 0\n1 0 0\n0 0 0\n0 -1 0\n0 0 0\n1 0 0\n0 0 1\n"
        "3 0 1 2\n3 3 4 5\n3 6 7 8\n";
    static const char *const twist =
        "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 0\n1 0 0\n0 -1 0\n3 0 1 2\n3 3 4 5\n";
    const struct {
        const char *name, *text, *want;
    } bad[] = {{"fin.off", fin, "after welding duplicate vertices, edge 0-1 is shared by 3 faces (0, 1, 2)"},
               {"twist.off", twist, "after welding duplicate vertices, faces 0 and 1 both use edge "
                                    "0->1 in the same direction"}};
    int quiet = hx_set_quiet(1);
    for (int k = 0; k < 2; k++) {
        tpath(p, bad[k].name);
        put_text(p, bad[k].text);
        mesh *b = NULL;
        CHECK(meshio_read(p, &b) == HX_OK);   /* the soup itself is fine */
        if (!b)
            continue;
        mesh *keep = via_off(b, "keep.off");
        int *ring_off = b->ring_off;
        merged = dropped = 99;
        int rc = meshio_weld(b, p, map, &merged, &dropped);
        const char *msg = hx_last_error();
        char what[700];
        snprintf(what, sizeof what, "weld of %s: rc %d, message '%s' (want '%s')", bad[k].name, rc,
                 msg, bad[k].want);
        if (rc != HX_EINVAL || !strstr(msg, p) || !strstr(msg, bad[k].want))
            hxt_fail_msg(__FILE__, __LINE__, what);
        else
            CHECK(1);
        CHECK(merged == 0 && dropped == 0);
        CHECK(b->ring_off == ring_off);
        check_same_mesh(keep, b);
        mesh_free(keep);
        mesh_free(b);
    }
    hx_set_quiet(quiet);
}

static void test_survey(void)
{
    char p[256];
    /* A tetrahedron with vertex 4 on edge 0-1 and the zero-area face (0, 1, 4);
     * vertex 5 in no face, 6 and 7 in no face at the position of vertex 3 (7 with
     * -0).  The height of face (0, 1, 4) over its longest edge (length 1) is y4. */
    const double y4[3] = {0.0, 5e-15, 2e-14};
    const size_t want_zero[3] = {1, 1, 0};
    for (int k = 0; k < 3; k++) {
        char text[512];
        snprintf(text, sizeof text,
                 "OFF\n8 6 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 %.17g 0\n5 5 5\n0 0 1\n-0 0 1\n"
                 "3 0 2 1\n3 0 4 3\n3 4 1 3\n3 0 3 2\n3 1 2 3\n3 0 1 4\n", y4[k]);
        put_text(tpath(p, "survey.off"), text);
        mesh *m = NULL;
        CHECK(meshio_read(p, &m) == HX_OK);
        if (!m)
            continue;
        meshio_stats sv;
        CHECK(meshio_survey(m, &sv) == HX_OK);
        CHECK(sv.nv == 8 && sv.nf == 6);
        CHECK(sv.interior == 5 && sv.boundary == 0 && sv.nonmanifold == 0);
        CHECK(sv.isolated == 3);
        CHECK(sv.low_valence == 0);
        CHECK(sv.zero_area == want_zero[k]);
        CHECK(sv.zero_area_vertices == 3 * want_zero[k]);
        CHECK(sv.duplicate == 2);
        mesh_free(m);
    }

    /* A pillow (two faces back to back): three interior vertices of valence 2. */
    put_text(tpath(p, "pillow.off"), "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n");
    mesh *m = NULL;
    CHECK(meshio_read(p, &m) == HX_OK);
    if (m) {
        meshio_stats sv;
        CHECK(meshio_survey(m, &sv) == HX_OK);
        CHECK(sv.interior == 3 && sv.low_valence == 3 && sv.zero_area == 0 && sv.duplicate == 0);
    }
    mesh_free(m);
}

/* eval on a sphere soup: welded by default, kept apart with --no-weld. */
static void test_eval_weld(void)
{
    char sp[256], out[256], tsv[256];
    mesh *ball = tu_sphere(1, 1.0);
    mesh *s = soup_of(ball->x, ball->f, ball->nf, 0);
    tpath(sp, "ball_soup.off");
    HX_ASSERT(meshio_write_off(sp, s) == HX_OK);
    tpath(out, "ball.ply");
    tpath(tsv, "ball.tsv");
    const char *names[5] = {"cotan_mixed_H", "tangent_normal_max_H", "normal_max_nz", "input_vertex",
                            "flags"};

    for (int weld = 1; weld >= 0; weld--) {
        char *args[] = {"eval", "--mesh", sp, "--estimators", "cotan_mixed,tangent@normal_max,normal_max",
                        "-o", out, "--tsv", tsv, "--quiet", "--no-weld"};
        CHECK(cmd_eval(ARGC(args) - weld, args) == 0);
        double *v[5];
        mesh *r = NULL;
        CHECK(meshio_read_vprops(out, &r, 5, names, v) == HX_OK);
        int all = r != NULL;
        for (int k = 0; k < 5; k++)
            all &= v[k] != NULL;
        CHECK(all);
        if (all && weld) {
            /* Closed again: every vertex interior, finite, H near 1, first occurrences. */
            CHECK(r->nv == ball->nv && r->nf == ball->nf);
            int fin = 1, close = 1, first = 1;
            for (size_t i = 0; i < r->nv; i++) {
                fin &= v[4][i] == 0.0 && isfinite(v[0][i]) && isfinite(v[1][i]) && isfinite(v[2][i]);
                close &= fabs(v[0][i] - 1.0) < 0.1 && fabs(v[1][i] - 1.0) < 0.1 &&
                         fabs(v[2][i] - r->x[3 * i + 2]) < 0.1;
                size_t in = (size_t) v[3][i];
                first &= v[3][i] == (double) in && in < s->nv && first_at(s, in) == in &&
                         memcmp(r->x + 3 * i, s->x + 3 * in, 3 * sizeof(double)) == 0 &&
                         (i == 0 || v[3][i] > v[3][i - 1]);
            }
            CHECK(fin);
            CHECK(close);
            CHECK(first);
        } else if (all) {
            /* As read: 240 boundary vertices, interior-only estimators NaN everywhere. */
            CHECK(r->nv == s->nv);
            int bnd = 1, nan = 1, ident = 1;
            for (size_t i = 0; i < r->nv; i++) {
                bnd &= v[4][i] == MESH_BOUNDARY;
                nan &= isnan(v[0][i]) && isnan(v[1][i]);
                ident &= v[3][i] == (double) i;
            }
            CHECK(bnd);
            CHECK(nan);
            CHECK(ident);
        }
        for (int k = 0; k < 5; k++)
            free(v[k]);
        mesh_free(r);

        /* The TSV: vertex = row, input_vertex = the first occurrence in the soup. */
        FILE *fp = fopen(tsv, "r");
        CHECK(fp != NULL);
        if (!fp)
            continue;
        char line[4096];
        CHECK(fgets(line, sizeof line, fp) != NULL);
        CHECK(strncmp(line, "vertex\tinput_vertex\tx\ty\tz\tflags\tcotan_mixed_H\t", 46) == 0);
        size_t rows = 0;
        int ok = 1;
        while (fgets(line, sizeof line, fp)) {
            long a, b;
            double x[3];
            if (sscanf(line, "%ld\t%ld\t%lf\t%lf\t%lf", &a, &b, x, x + 1, x + 2) != 5 || a != (long) rows ||
                b < 0 || (size_t) b >= s->nv) {
                ok = 0;
                break;
            }
            size_t want = weld ? first_at(s, (size_t) b) : rows;
            ok &= (size_t) b == want && memcmp(x, s->x + 3 * (size_t) b, sizeof x) == 0;
            rows++;
        }
        fclose(fp);
        CHECK(ok);
        CHECK(rows == (weld ? ball->nv : s->nv));
    }

    /* A PLY soup with normals: each welded vertex keeps its first occurrence's. */
    {
        double *n = malloc(3 * s->nv * sizeof(double));
        for (size_t i = 0; i < s->nv; i++)
            for (int c = 0; c < 3; c++)
                n[3 * i + c] = s->x[3 * i + c] + (c == 0 ? 0.01 * (double) (i % 3) : 0.0);
        meshio_vprop np[3] = {{"nx", n, 3, 0, MESHIO_DOUBLE}, {"ny", n, 3, 1, MESHIO_DOUBLE},
                              {"nz", n, 3, 2, MESHIO_DOUBLE}};
        char plyp[256];
        tpath(plyp, "ball_soup.ply");
        HX_ASSERT(meshio_write_ply(plyp, s, np, 3, 0) == HX_OK);
        char *args[] = {"eval", "--mesh", plyp, "--estimators", "tangent", "-o", out, "--quiet"};
        CHECK(cmd_eval(ARGC(args), args) == 0);
        const char *nm[5] = {"nx", "ny", "nz", "input_vertex", "tangent_H"};
        double *v[5];
        mesh *r = NULL;
        CHECK(meshio_read_vprops(out, &r, 5, nm, v) == HX_OK);
        int all = r != NULL;
        for (int k = 0; k < 5; k++)
            all &= v[k] != NULL;
        CHECK(all);
        if (all) {
            CHECK(r->nv == ball->nv);
            int same = 1, fin = 1;
            for (size_t i = 0; i < r->nv; i++) {
                size_t in = (size_t) v[3][i];
                vec3 want = v3_unit(v3_load(n + 3 * in));
                same &= fabs(v[0][i] - want.x) < 1e-15 && fabs(v[1][i] - want.y) < 1e-15 &&
                        fabs(v[2][i] - want.z) < 1e-15;
                fin &= isfinite(v[4][i]);
            }
            CHECK(same);
            CHECK(fin);
        }
        for (int k = 0; k < 5; k++)
            free(v[k]);
        mesh_free(r);
        free(n);
    }

    /* A soup whose weld makes an edge non-manifold: refused, nothing written;
     * --no-weld takes it as is.                                                   */
    char fp_[256], out2[256];
    tpath(fp_, "fin.off");   /* written by test_weld */
    tpath(out2, "fin.ply");
    int quiet = hx_set_quiet(1);
    char *args[] = {"eval", "--mesh", fp_, "--estimators", "cotan_mixed", "-o", out2, "--quiet",
                    "--no-weld"};
    CHECK(cmd_eval(ARGC(args) - 1, args) == 1);
    CHECK(strstr(hx_last_error(), fp_) != NULL);
    CHECK(strstr(hx_last_error(), "edge 0-1 is shared by 3 faces") != NULL);
    CHECK(!exists(out2));
    CHECK(cmd_eval(ARGC(args), args) == 0);
    CHECK(exists(out2));
    hx_set_quiet(quiet);
    mesh_free(s);
    mesh_free(ball);
}

/* ---- hostile files: bounded reads, num.h numbers, limits that rejected valid files */

static int read_ok(const char *path)
{
    mesh *m = NULL;
    int rc = meshio_read(path, &m);
    int ok = rc == HX_OK && m && m->nv > 0;
    mesh_free(m);
    return ok;
}

/* rc != HX_OK, *out NULL, one line naming the file and containing want, in time. */
static void check_refused(const char *path, const char *want, double seconds)
{
    mesh *m = (mesh *) &tdir;
    double t0 = hx_now();
    int rc = meshio_read(path, &m);
    double dt = hx_now() - t0;
    const char *msg = hx_last_error();
    int ok = rc != HX_OK && m == NULL && strstr(msg, path) && strstr(msg, want) &&
             !strchr(msg, '\n') && dt < seconds;
    if (!ok) {
        char what[900];
        snprintf(what, sizeof what, "refused %s: rc %d, %.2f s, message '%s' (want '%s')", path, rc,
                 dt, msg, want);
        hxt_fail_msg(__FILE__, __LINE__, what);
    } else {
        CHECK(1);
    }
    if (rc == HX_OK)
        mesh_free(m);
}

static const char tet_ply_body[] =
    "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

static void test_hostile_files(void)
{
    char p[256], q[256];
    int quiet = hx_set_quiet(1);

    /* Limits that rejected valid files: a 3000-character header line, 40 elements,
     * OFF BINARY, OBJ line continuations.                                          */
    static char text[16384];
    snprintf(text, sizeof text, "ply\nformat ascii 1.0\ncomment %03000d\n", 7);
    for (int e = 0; e < 40; e++)
        snprintf(text + strlen(text), sizeof text - strlen(text), "element extra%d 0\n", e);
    snprintf(text + strlen(text), sizeof text - strlen(text), "%s", tet_ply_body);
    put_text(tpath(p, "long_header.ply"), text);
    mesh *m = NULL;
    CHECK(meshio_read(p, &m) == HX_OK);
    check_tet(m);
    mesh_free(m);
    {
        unsigned char b[512], *w = b;
        memcpy(w, "OFF BINARY\n", 11);
        w += 11;
        w = be(w, 4, 4), w = be(w, 4, 4), w = be(w, 6, 4);
        for (int k = 0; k < 12; k++)
            w = be_f32(w, (float) tet_x[k]);
        for (int t = 0; t < 4; t++) {
            w = be(w, 3, 4);
            for (int c = 0; c < 3; c++)
                w = be(w, (uint64_t) tet_f[3 * t + c], 4);
            w = be(w, t == 1 ? 3 : 0, 4);   /* face 1 has an RGB colour */
            for (int c = 0; t == 1 && c < 3; c++)
                w = be_f32(w, 0.5f);
        }
        tu_put_file(tpath(p, "tet_bin.off"), b, (size_t) (w - b));
        m = NULL;
        CHECK(meshio_read(p, &m) == HX_OK);
        check_tet(m);
        mesh_free(m);
        tu_put_file(tpath(p, "tet_bin_trunc.off"), b, (size_t) (w - b) - 3);
        check_refused(p, "truncated", 1.0);
    }
    put_text(tpath(p, "cont.obj"), "v 0 0 \\\n0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                     "f 1 3 \\\n  2\nf 1 2 4\nf 1 4 3\nf 2 3 \\\n\\\n4\n");
    m = NULL;
    CHECK(meshio_read(p, &m) == HX_OK);
    check_tet(m);
    mesh_free(m);
    put_text(tpath(p, "v4.off"), "4OFF\n3 1 0\n0 0 0 1\n1 0 0 1\n0 1 0 1\n3 0 1 2\n");
    check_refused(p, "'4OFF' (homogeneous 4-D vertices) is not supported", 1.0);
    put_text(tpath(p, "crlf.off"), "OFF\r\n4 4 6\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n"
                                     "3 0 2 1\r\n3 0 1 3\r\n3 0 3 2\r\n3 1 2 3\r\n");
    CHECK(read_ok(p));

    /* Bounded reads: a 1 GiB sparse file, devices, a header that lies about counts. */
    tpath(p, "sparse.ply");
    put_text(p, "ply\nformat ascii 1.0\n");
    HX_ASSERT(truncate(p, (off_t) 1 << 30) == 0);
    check_refused(p, "not a text file", 1.0);
    tpath(p, "sparse.off");
    put_text(p, "OFF\n");
    HX_ASSERT(truncate(p, (off_t) 1 << 30) == 0);
    check_refused(p, "not a text file", 1.0);
    remove(p);
    remove(tpath(q, "sparse.ply"));
    static const char *const devs[][2] = {{"dzero.ply", "/dev/zero"}, {"dzero.off", "/dev/zero"},
                                          {"dzero.obj", "/dev/zero"}, {"drandom.ply", "/dev/urandom"},
                                          {"drandom.off", "/dev/urandom"}};
    for (size_t k = 0; k < sizeof devs / sizeof devs[0]; k++) {
        tpath(p, devs[k][0]);
        remove(p);
        HX_ASSERT(symlink(devs[k][1], p) == 0);
        check_refused(p, k < 3 && k != 0 ? "not a text file" : ":", 1.0);
        remove(p);
    }
    put_text(tpath(p, "lies.off"), "OFF\n100000000 200000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    check_refused(p, "wrong counts in the header", 0.5);
    put_text(tpath(p, "lies.ply"), "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\n"
                                     "property float x\nproperty float y\nproperty float z\n"
                                     "element face 1\nproperty list uchar int vertex_indices\n"
                                     "end_header\n");
    check_refused(p, "truncated", 0.5);
    /* An endless stream stops at HX_MESH_MAX_BYTES. */
    setenv("HX_MESH_MAX_BYTES", "1000", 1);
    snprintf(text, sizeof text, "#");
    for (int k = 0; k < 300; k++)
        strcat(text, "v 0 0 0\n");
    put_text(tpath(p, "over.obj"), text);
    check_refused(p, "HX_MESH_MAX_BYTES", 1.0);
    setenv("HX_MESH_MAX_BYTES", "lots", 1);
    check_refused(p, "HX_MESH_MAX_BYTES", 1.0);
    unsetenv("HX_MESH_MAX_BYTES");

    /* Numbers through num.h: edge values are refused by name, never wrapped. */
    static const struct {
        const char *name, *text, *want;
    } nums[] = {
        {"lmin.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -9223372036854775808 1 2\n", "'-9223372036854775808' is out of range"},
        {"lmax.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9223372036854775808\n", "is out of range"},
        {"imin.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -2147483648 1 2\n", "is out of range"},
        {"imax.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 2147483647 1 2\n", "uses vertex 2147483647, out of range"},
        {"hex.obj", "v 0 0 0\nv 1 0 0\nv 0x1p3 1 0\nf 1 2 3\n", "expected three coordinates"},
        {"over.off", "OFF\n3 1 0\n0 0 0\n1e400 0 0\n0 1 0\n3 0 1 2\n", "'1e400' is out of range"},
        {"under.obj", "v 0 0 0\nv 1e-400 0 0\nv 0 1 0\nf 1 2 3\n", "'1e-400' is out of range"},
        {"subn.off", "OFF\n3 1 0\n0 0 0\n4.9e-324 0 0\n0 1 0\n3 0 1 2\n", "'4.9e-324' is out of range"},
        {"cnt.off", "OFF\n99999999999999999999 1 0\n", "counts"},
        {"neg.off", "OFF\n-3 1 0\n", "counts"},
        {"idx.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999999999\n", "out of range"},
        {"idx.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 4294967296\n", "is out of range"},
        {"uchar.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n0 0 0\n1 0 0\n0 1 0\n256 0 1 2\n", "'256' is out of range"},
        {"count.ply", "ply\nformat ascii 1.0\nelement vertex 18446744073709551617\n", "is out of range"},
        {"nul.obj", "v 0 0 0\nv 1 0\0 0\n", "not a text file"},
        {"nohead.ply", "ply\nformat ascii 1.0\nelement vertex 3", "no end_header"},
    };
    for (size_t k = 0; k < sizeof nums / sizeof nums[0]; k++) {
        size_t len = strlen(nums[k].text);
        if (strcmp(nums[k].name, "nul.obj") == 0)
            len += 1 + strlen(nums[k].text + len + 1);
        tu_put_file(tpath(p, nums[k].name), nums[k].text, len);
        check_refused(p, nums[k].want, 1.0);
    }
    /* nan in a PLY property is a value (eval writes it), in a coordinate an error. */
    snprintf(text, sizeof text, "ply\nformat ascii 1.0\n%s", tet_ply_body);
    char *w = strstr(text, "element face");
    memmove(w + 19, w, strlen(w) + 1);
    memcpy(w, "property double wt\n", 19);
    char *v = strstr(text, "end_header\n") + 11;
    const char *rows = "0 0 0 nan\n1 0 0 -inf\n0 1 0 1\n0 0 1 2\n";
    memcpy(v, rows, strlen(rows));
    snprintf(v + strlen(rows), sizeof text - (size_t) (v - text) - strlen(rows),
             "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    put_text(tpath(p, "nanprop.ply"), text);
    const char *wn[1] = {"wt"};
    double *wv[1];
    m = NULL;
    CHECK(meshio_read_vprops(p, &m, 1, wn, wv) == HX_OK);
    CHECK(m && wv[0] && isnan(wv[0][0]) && isinf(wv[0][1]) && wv[0][1] < 0 && wv[0][3] == 2.0);
    if (m)
        free(wv[0]);
    mesh_free(m);
    hx_set_quiet(quiet);
}

/* eval's outputs: never the input, never one file twice, committed together. */
static void test_eval_outputs(void)
{
    char mp[256], o1[256], o2[256], buf[4096];
    int quiet = hx_set_quiet(1);
    mesh *m = sample_mesh();
    tpath(mp, "evin.ply");
    HX_ASSERT(meshio_write_ply(mp, m, NULL, 0, 0) == HX_OK);
    mesh_free(m);
    FILE *fp = fopen(mp, "rb");
    size_t n0 = fread(buf, 1, sizeof buf, fp);
    fclose(fp);
    tpath(o1, "evout.ply");
    tpath(o2, "evout.tsv");
    put_text(o1, "precious ply\n");
    put_text(o2, "precious tsv\n");

    /* -o X --tsv X: refused before anything is computed, X untouched. */
    char *same[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", o1, "--tsv", o1, "--quiet"};
    CHECK(cmd_eval(ARGC(same), same) == 1);
    CHECK(strstr(hx_last_error(), "name the same file") && strstr(hx_last_error(), o1));
    /* -o M: the input mesh is refused, naming both. */
    char *over[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", mp, "--quiet"};
    CHECK(cmd_eval(ARGC(over), over) == 1);
    CHECK(strstr(hx_last_error(), "refusing to overwrite an input") && strstr(hx_last_error(), "--mesh"));
    char *overt[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", o1, "--tsv", mp, "--quiet"};
    CHECK(cmd_eval(ARGC(overt), overt) == 1);
    /* --tsv /dev/full: exit 1 naming it, and the PLY is not replaced either. */
    char *full[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", o1, "--tsv", "/dev/full", "--quiet"};
    CHECK(cmd_eval(ARGC(full), full) == 1);
    CHECK(strstr(hx_last_error(), "/dev/full") && strstr(hx_last_error(), "No space left"));
    char *fullo[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", "/dev/full", "--tsv", o2, "--quiet"};
    CHECK(cmd_eval(ARGC(fullo), fullo) == 1);
    CHECK(strstr(hx_last_error(), "/dev/full"));
    char now[4096];
    fp = fopen(o1, "r");
    size_t n1 = fread(now, 1, sizeof now - 1, fp);
    fclose(fp);
    now[n1] = '\0';
    CHECK(strcmp(now, "precious ply\n") == 0);
    fp = fopen(o2, "r");
    n1 = fread(now, 1, sizeof now - 1, fp);
    fclose(fp);
    now[n1] = '\0';
    CHECK(strcmp(now, "precious tsv\n") == 0);
    fp = fopen(mp, "rb");
    n1 = fread(now, 1, sizeof now, fp);
    fclose(fp);
    CHECK(n1 == n0 && memcmp(now, buf, n0) == 0);
    char *both_out[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", "-", "--tsv", "-", "--quiet"};
    CHECK(cmd_eval(ARGC(both_out), both_out) == 1 && strstr(hx_last_error(), "standard output"));
    /* export: /dev/full and seeds outside 1 .. 2^32 - 1 (no wrap, no saturation). */
    char *exfull[] = {"export", "--surface", "torus", "--grid", "12x10", "--quiet", "-o", "/dev/full"};
    CHECK(cmd_export(ARGC(exfull), exfull) == 1 && strstr(hx_last_error(), "/dev/full") &&
          strstr(hx_last_error(), "No space left"));
    static const char *const seeds[] = {"4294967301", "99999999999999999999999", "0", "4294967296"};
    for (size_t k = 0; k < sizeof seeds / sizeof seeds[0]; k++) {
        char *ex[] = {"export", "--surface", "torus", "--grid", "12x10", "--seed", (char *) seeds[k],
                      "--quiet", "-o", o1};
        CHECK(cmd_export(ARGC(ex), ex) == 1 && strstr(hx_last_error(), "--seed") &&
              strstr(hx_last_error(), seeds[k]));
    }
    char *exrho[] = {"export", "--surface", "torus", "--grid", "12x10", "--rho", "1e-400", "--quiet", "-o", o1};
    CHECK(cmd_export(ARGC(exrho), exrho) == 1 && strstr(hx_last_error(), "1e-400"));
    /* Both fine: both replaced. */
    char *good[] = {"eval", "--mesh", mp, "--estimators", "jet3", "-o", o1, "--tsv", o2, "--quiet"};
    CHECK(cmd_eval(ARGC(good), good) == 0);
    CHECK(read_ok(o1));
    fp = fopen(o2, "r");
    CHECK(fp && fgets(now, sizeof now, fp) && strncmp(now, "vertex\tinput_vertex", 19) == 0);
    if (fp)
        fclose(fp);
    hx_set_quiet(quiet);
}

void test_meshio(void)
{
    snprintf(tdir, sizeof tdir, "/tmp/hx-meshio-XXXXXX");
    if (!mkdtemp(tdir)) {
        hxt_fail_msg(__FILE__, __LINE__, "mkdtemp failed");
        return;
    }
    test_round_trips();
    test_handmade();
    test_bad_files();
    test_commands();
    test_weld();
    test_survey();
    test_eval_weld();
    test_hostile_files();
    test_eval_outputs();

    /* Atomic writes leave no temporaries; then remove the directory. */
    DIR *d = opendir(tdir);
    int tmp_left = 0;
    char p[512];
    for (struct dirent *e; d && (e = readdir(d));) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        tmp_left |= strstr(e->d_name, ".tmp.") != NULL;
        snprintf(p, sizeof p, "%s/%s", tdir, e->d_name);
        remove(p);
    }
    if (d)
        closedir(d);
    CHECK(!tmp_left);
    CHECK(rmdir(tdir) == 0);
}
