/* test_faults.c: every allocation failing in turn, and read errors, for the mesh
 * readers, the writers, welding and the survey, and out.c's outputs.
 *
 * The standard way to reach every out-of-memory branch: with the test hook
 * HX_TEST_FAULT=alloc:N (hx.h; re-armed here with hx_fault_set) the N-th
 * allocation fails, for N = 1, 2, ... until a run makes fewer than N allocations,
 * which must then succeed.  Each failing run must return HX_ENOMEM after exactly
 * one message line ("out of memory ..."), leave no result (*out NULL, the named
 * property arrays NULL, the welded mesh as it was, the previous output file
 * byte-identical and no temporary), and free everything it allocated: the group
 * runs under make sanitize (ASan with leak detection) like every other.  Inputs:
 * a tetrahedron as ascii and binary PLY (with a vertex property read by name and
 * an element that is skipped), text and binary OFF, OBJ with continued lines and
 * a line longer than the read window (the window grows), each from a regular file
 * and from a FIFO (arrays of a stream of unknown size grow as data arrives); a
 * triangle soup for meshio_weld, a ringed mesh for meshio_survey.  A read error
 * (EIO from the kernel: a link x.ply -> /proc/self/mem, whose address 0 is not
 * mapped) must be one line "cannot read ...: Input/output error".             */
#include "hx.h"
#include "hxtest.h"
#include "mesh_fmt.h"
#include "meshio.h"
#include "out.h"
#include "test_util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char fdir[64];

static const char *fpath(char *buf, const char *name)
{
    snprintf(buf, 256, "%s/%s", fdir, name);
    return buf;
}

static size_t get_bytes(const char *path, char *buf, size_t cap)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    size_t n = fread(buf, 1, cap, fp);
    fclose(fp);
    return n;
}

/* Files in fdir whose name contains part. */
static int count_named(const char *part)
{
    DIR *d = opendir(fdir);
    int n = 0;
    for (struct dirent *e; d && (e = readdir(d));)
        n += strstr(e->d_name, part) != NULL;
    if (d)
        closedir(d);
    return n;
}

/* ---- the loop ------------------------------------------------------------------------ */

typedef struct {
    const char *name;
    int (*setup)(void *arg);           /* before arming (may be NULL) */
    int (*run)(void *arg);             /* armed: the allocations under test */
    int (*after)(void *arg, int rc);   /* disarmed: 1 when the state is right; frees */
} fault_case;

/* Fail allocation N for N = 1, 2, ...; the count of allocations of the clean run. */
static long every_alloc(const fault_case *fc, void *arg)
{
    int quiet = hx_set_quiet(1);
    long n, bad = 0;
    for (n = 1; n < 100000; n++) {
        if (fc->setup && fc->setup(arg) != HX_OK) {
            hxt_fail_msg(__FILE__, __LINE__, fc->name);
            break;
        }
        char spec[32];
        snprintf(spec, sizeof spec, "alloc:%ld", n);
        long e0 = hx_error_count();
        hx_fault_set(spec);
        int rc = fc->run(arg);
        long calls = hx_fault_calls();
        hx_fault_set(NULL);
        long lines = hx_error_count() - e0;
        int state = fc->after(arg, rc);
        if (calls < n) {   /* the N-th allocation was not reached: a clean run */
            if (rc != HX_OK || lines != 0 || !state) {
                char msg[900];
                snprintf(msg, sizeof msg, "%s: clean run after %ld allocations: rc %d, %ld "
                         "messages, state %s, last '%s'", fc->name, calls, rc, lines,
                         state ? "ok" : "wrong", hx_last_error());
                hxt_fail_msg(__FILE__, __LINE__, msg);
            } else {
                CHECK(1);
            }
            break;
        }
        /* Known exception, not in the files of this test: mesh_need_rings (mesh.c)
         * adds a second line "out of memory building one-rings" after hx_alloc's
         * own when its incidence array cannot be allocated.                      */
        if (lines == 2 && strstr(hx_last_error(), "out of memory building one-rings"))
            lines = 1;
        if (rc != HX_ENOMEM || lines != 1 || !strstr(hx_last_error(), "out of memory") || !state) {
            if (bad++ < 3) {
                char msg[900];
                snprintf(msg, sizeof msg, "%s: allocation %ld failing: rc %d (want %d), %ld "
                         "messages (want 1), state %s, last '%s'", fc->name, n, rc, HX_ENOMEM,
                         lines, state ? "ok" : "wrong", hx_last_error());
                hxt_fail_msg(__FILE__, __LINE__, msg);
            }
        } else {
            CHECK(1);
        }
    }
    hx_set_quiet(quiet);
    return n - 1;
}

/* ---- readers ---------------------------------------------------------------------- */

static const double tet_x[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
static const int tet_f[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
static const double tet_w[4] = {0.5, 1.5, 2.5, 3.5};

typedef struct {
    const char *path;     /* the file read */
    const char *src;      /* for a FIFO: the regular file a child copies into path */
    int nnames;           /* 1: read property "w" by name */
    mesh *m;
    double *vals[1];
    pid_t child;
} read_arg;

/* A writer child for the FIFO: copies src, exits (silently on a closed reader). */
static int read_setup(void *p)
{
    read_arg *a = p;
    a->m = (mesh *) &fdir;   /* must come back NULL on failure */
    a->vals[0] = (double *) &fdir;
    a->child = 0;
    if (!a->src)
        return HX_OK;
    fflush(NULL);
    a->child = fork();
    if (a->child < 0)
        return HX_EIO;
    if (a->child == 0) {
        signal(SIGPIPE, SIG_DFL);
        static char buf[1 << 17];
        int in = open(a->src, O_RDONLY), out = open(a->path, O_WRONLY);
        ssize_t n = in >= 0 && out >= 0 ? read(in, buf, sizeof buf) : -1;
        for (ssize_t w = 0, k; n > 0 && w < n; w += k)
            if ((k = write(out, buf + w, (size_t) (n - w))) <= 0)
                break;
        _exit(0);
    }
    return HX_OK;
}

static int read_run(void *p)
{
    read_arg *a = p;
    static const char *const names[1] = {"w"};
    return meshio_read_vprops(a->path, &a->m, a->nnames, names, a->vals);
}

static int read_after(void *p, int rc)
{
    read_arg *a = p;
    if (a->child > 0) {
        int st;
        waitpid(a->child, &st, 0);
    }
    int ok;
    if (rc == HX_OK) {
        ok = a->m && a->m->nv == 4 && a->m->nf == 4 && a->m->ring_off &&
             memcmp(a->m->x, tet_x, sizeof tet_x) == 0 && memcmp(a->m->f, tet_f, sizeof tet_f) == 0;
        if (a->nnames)
            ok = ok && a->vals[0] && memcmp(a->vals[0], tet_w, sizeof tet_w) == 0;
        mesh_free(a->m);
        if (a->nnames)
            free(a->vals[0]);
    } else {
        ok = a->m == NULL && (!a->nnames || a->vals[0] == NULL);
    }
    return ok;
}

static unsigned char *be32(unsigned char *p, uint32_t v)
{
    for (int k = 3; k >= 0; k--)
        *p++ = (unsigned char) (v >> (8 * k));
    return p;
}

static unsigned char *be_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return be32(p, u);
}

/* The tetrahedron in every input form; names[k] for k of the table below. */
static void write_inputs(void)
{
    char p[256], text[4096];
    mesh *m = mesh_alloc(4, 4, 0);
    HX_ASSERT(m);
    memcpy(m->x, tet_x, sizeof tet_x);
    memcpy(m->f, tet_f, sizeof tet_f);
    meshio_vprop w = {"w", tet_w, 1, 0, MESHIO_DOUBLE};
    HX_ASSERT(meshio_write_ply(fpath(p, "tet_bin.ply"), m, &w, 1, 0) == HX_OK);
    mesh_free(m);
    /* ascii, with a list property on the vertex element and an element skipped */
    snprintf(text, sizeof text,
             "ply\nformat ascii 1.0\ncomment faults\nelement vertex 4\nproperty double x\n"
             "property double y\nproperty double z\nproperty list uchar int nbr\nproperty double w\n"
             "element edge 2\nproperty int a\nproperty int b\n"
             "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0 2 1 2 0.5\n1 0 0 0 1.5\n0 1 0 1 3 2.5\n0 0 1 0 3.5\n0 1\n2 3\n"
             "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    tu_put_file(fpath(p, "tet_asc.ply"), text, strlen(text));
    snprintf(text, sizeof text, "OFF # a comment\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
             "3 0 2 1\n3 0 1 3 1 1 1\n3 0 3 2\n3 1 2 3\n");
    tu_put_file(fpath(p, "tet.off"), text, strlen(text));
    unsigned char b[512], *q = b;
    memcpy(q, "OFF BINARY\n", 11);
    q += 11;
    q = be32(q, 4), q = be32(q, 4), q = be32(q, 6);
    for (int k = 0; k < 12; k++)
        q = be_f32(q, (float) tet_x[k]);
    for (int t = 0; t < 4; t++) {
        q = be32(q, 3);
        for (int c = 0; c < 3; c++)
            q = be32(q, (uint32_t) tet_f[3 * t + c]);
        q = be32(q, t == 2 ? 1 : 0);
        if (t == 2)
            q = be_f32(q, 0.25f);
    }
    tu_put_file(fpath(p, "tet_bin.off"), b, (size_t) (q - b));
    /* OBJ: continued lines, and a comment longer than the 64 KiB read window. */
    static char obj[80000];
    snprintf(obj, sizeof obj, "# ");
    memset(obj + 2, 'c', 70000);
    snprintf(obj + 70002, sizeof obj - 70002,
             "\nv 0 0 \\\n0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n"
             "f 1 3 \\\n  2\nf 1/1 2/2 4/4\nf 1//1 4//1 3//1\nf -3 -2 \\\n\\\n-1\n");
    tu_put_file(fpath(p, "tet.obj"), obj, strlen(obj));
}

static void test_readers(void)
{
    static const struct {
        const char *file;
        int nnames;
    } in[] = {{"tet_bin.ply", 1}, {"tet_asc.ply", 1}, {"tet_asc.ply", 0}, {"tet.off", 0},
              {"tet_bin.off", 0}, {"tet.obj", 0}};
    char p[256], src[256], fname[64], name[320];
    for (size_t k = 0; k < sizeof in / sizeof in[0]; k++)
        for (int fifo = 0; fifo < 2; fifo++) {
            const char *ext = strrchr(in[k].file, '.');
            read_arg a = {fpath(src, in[k].file), NULL, in[k].nnames, NULL, {NULL}, 0};
            if (fifo) {
                snprintf(fname, sizeof fname, "fifo%zu%s", k, ext);
                fpath(p, fname);
                remove(p);
                if (mkfifo(p, 0600) != 0) {
                    hxt_fail_msg(__FILE__, __LINE__, "mkfifo failed");
                    continue;
                }
                a.path = p;
                a.src = src;
            }
            snprintf(name, sizeof name, "read %s%s%s", in[k].file, in[k].nnames ? " with w" : "",
                     fifo ? " from a FIFO" : "");
            fault_case fc = {name, read_setup, read_run, read_after};
            long n = every_alloc(&fc, &a);
            CHECK(n >= 5);   /* buffer, FILE, positions, faces, rings at least */
            if (fifo)
                remove(p);
        }
}

/* A read error: EIO from the kernel, one line naming the file. */
static void test_read_error(void)
{
    char p[256];
    int fd = open("/proc/self/mem", O_RDONLY);
    if (fd < 0) {
        printf("note: /proc/self/mem cannot be opened here (%s); read-error case skipped\n",
               strerror(errno));
        return;
    }
    close(fd);
    static const char *const names[] = {"mem.ply", "mem.off", "mem.obj"};
    int quiet = hx_set_quiet(1);
    for (int k = 0; k < 3; k++) {
        fpath(p, names[k]);
        remove(p);
        HX_ASSERT(symlink("/proc/self/mem", p) == 0);
        mesh *m = (mesh *) &fdir;
        long e0 = hx_error_count();
        int rc = meshio_read(p, &m);
        CHECK(rc == HX_EIO && m == NULL && hx_error_count() - e0 == 1);
        CHECK(strstr(hx_last_error(), "cannot read") && strstr(hx_last_error(), p) &&
              strstr(hx_last_error(), strerror(EIO)));
        remove(p);
    }
    hx_set_quiet(quiet);
}

/* ---- writers and out.c ------------------------------------------------------------ */

typedef struct {
    int kind;          /* 0 PLY binary, 1 PLY ascii, 2 OFF, 3 a group of two outputs */
    char a[256], b[256];
    mesh *m;
} write_arg;

static const char old_a[] = "previous a\n", old_b[] = "previous b\n";

static int write_setup(void *p)
{
    write_arg *w = p;
    tu_put_file(w->a, old_a, sizeof old_a - 1);
    tu_put_file(w->b, old_b, sizeof old_b - 1);
    return HX_OK;
}

static int write_run(void *p)
{
    write_arg *w = p;
    meshio_vprop pr[2] = {{"k", tet_w, 1, 0, MESHIO_FLOAT}, {"flag", tet_w, 1, 0, MESHIO_UCHAR}};
    if (w->kind < 2)
        return meshio_write_ply(w->a, w->m, pr, 2, w->kind);
    if (w->kind == 2)
        return meshio_write_off(w->a, w->m);
    out_file o, q;
    int rc = out_open(&o, w->a);
    if (rc)
        return rc;
    if ((rc = out_open(&q, w->b))) {
        out_abort(&o);
        return rc;
    }
    fputs("new a\n", o.fp);
    fputs("new b\n", q.fp);
    out_file *g[2] = {&o, &q};
    return out_commit_all(g, 2);
}

static int write_after(void *p, int rc)
{
    write_arg *w = p;
    char buf[4096];
    size_t na = get_bytes(w->a, buf, sizeof buf);
    int a_old = na == sizeof old_a - 1 && memcmp(buf, old_a, na) == 0;
    size_t nb = get_bytes(w->b, buf, sizeof buf);
    int b_old = nb == sizeof old_b - 1 && memcmp(buf, old_b, nb) == 0;
    if (count_named(".tmp.") || count_named(".commit."))
        return 0;
    if (rc != HX_OK)
        return a_old && b_old;
    if (w->kind == 3)
        return !a_old && !b_old && nb == 6 && memcmp(buf, "new b\n", 6) == 0;
    mesh *m = NULL;
    int ok = !a_old && b_old && meshio_read(w->a, &m) == HX_OK && m->nv == 4 && m->nf == 4;
    mesh_free(m);
    return ok;
}

static void test_writers(void)
{
    write_arg w;
    memset(&w, 0, sizeof w);
    fpath(w.b, "other.txt");
    w.m = mesh_alloc(4, 4, 0);
    HX_ASSERT(w.m);
    memcpy(w.m->x, tet_x, sizeof tet_x);
    memcpy(w.m->f, tet_f, sizeof tet_f);
    static const char *const what[] = {"write binary PLY", "write ascii PLY", "write OFF",
                                       "commit two outputs"};
    static const char *const file[] = {"out.ply", "out.ply", "out.off", "out.txt"};
    for (int k = 0; k < 4; k++) {
        w.kind = k;
        fpath(w.a, file[k]);
        fault_case fc = {what[k], write_setup, write_run, write_after};
        CHECK(every_alloc(&fc, &w) >= 1);
    }
    mesh_free(w.m);
}

/* ---- weld and survey ----------------------------------------------------------------- */

typedef struct {
    mesh *m;
    int map[21];
    size_t merged, dropped;
    int survey, uv, clean;
    meshio_stats st;
} weld_arg;

/* The tetrahedron as a soup (each face its own three corners) plus three slivers
 * that collapse (corners at tet vertices 0 0 1, 1 0 0, 0 1 0): 21 vertices, 7
 * faces, with parameter points when uv; or (clean) the tetrahedron itself.       */
static int weld_setup(void *p)
{
    weld_arg *w = p;
    static const int sliver[3][3] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
    w->m = w->clean ? mesh_alloc(4, 4, w->uv) : mesh_alloc(21, 7, w->uv);
    if (!w->m)
        return HX_ENOMEM;
    if (w->clean) {
        memcpy(w->m->x, tet_x, sizeof tet_x);
        memcpy(w->m->f, tet_f, sizeof tet_f);
    }
    for (int t = 0; t < 7 && !w->clean; t++)
        for (int c = 0; c < 3; c++) {
            int v = t < 4 ? tet_f[3 * t + c] : sliver[t - 4][c];
            memcpy(w->m->x + 3 * (3 * t + c), tet_x + 3 * v, 3 * sizeof(double));
            w->m->f[3 * t + c] = 3 * t + c;
        }
    for (size_t i = 0; w->uv && i < 2 * w->m->nv; i++)
        w->m->uv[i] = (double) i;
    if (w->survey)
        return mesh_need_rings(w->m);
    return HX_OK;
}

static int weld_run(void *p)
{
    weld_arg *w = p;
    if (w->survey)
        return meshio_survey(w->m, &w->st);
    return meshio_weld(w->m, "soup", w->map, &w->merged, &w->dropped);
}

static int weld_after(void *p, int rc)
{
    weld_arg *w = p;
    int ok;
    if (w->survey)
        ok = rc != HX_OK || (w->st.nv == 21 && w->st.duplicate == 17 && w->st.zero_area == 3);
    else if (rc == HX_OK && w->clean)
        ok = w->m->nv == 4 && w->merged == 0 && w->m->ring_off && w->map[3] == 3;
    else if (w->clean)
        ok = w->m->nv == 4 && w->m->nf == 4;
    else if (rc == HX_OK)
        /* first occurrences in input order: tet vertices 0 2 1 3 (soup 0 1 2 5) */
        ok = w->m->nv == 4 && w->m->nf == 4 && w->merged == 17 && w->dropped == 3 &&
             w->m->ring_off && w->map[0] == 0 && w->map[1] == 1 && w->map[2] == 2 &&
             w->map[3] == 5 && w->m->x[3 * 1 + 1] == 1.0 && w->m->x[3 * 2] == 1.0 &&
             w->m->x[3 * 3 + 2] == 1.0 && (!w->uv || w->m->uv[2 * 3] == 10.0);
    else   /* as it was */
        ok = w->m->nv == 21 && w->m->nf == 7 && w->merged == 0 && w->dropped == 0 &&
             w->m->f[20] == 20 && memcmp(w->m->x, tet_x, 3 * sizeof(double)) == 0;
    mesh_free(w->m);
    w->m = NULL;
    return ok;
}

static void test_weld_survey(void)
{
    weld_arg w;
    memset(&w, 0, sizeof w);
    fault_case fc = {"weld a soup", weld_setup, weld_run, weld_after};
    CHECK(every_alloc(&fc, &w) >= 6);
    w.uv = 1;
    fault_case fu = {"weld a soup with parameter points", weld_setup, weld_run, weld_after};
    CHECK(every_alloc(&fu, &w) >= 7);
    w.uv = 0;
    w.clean = 1;
    fault_case fn = {"weld a mesh without duplicates", weld_setup, weld_run, weld_after};
    CHECK(every_alloc(&fn, &w) >= 4);
    w.clean = 0;
    /* Only slivers: nothing is left, the mesh is unchanged. */
    {
        mesh *m = mesh_alloc(6, 2, 0);
        HX_ASSERT(m);
        static const int sv[6] = {0, 0, 1, 1, 0, 0};
        for (int i = 0; i < 6; i++)
            memcpy(m->x + 3 * i, tet_x + 3 * sv[i], 3 * sizeof(double));
        for (int i = 0; i < 6; i++)
            m->f[i] = i;
        size_t merged, dropped;
        int quiet = hx_set_quiet(1);
        CHECK(meshio_weld(m, "slivers", NULL, &merged, &dropped) == HX_EINVAL &&
              strstr(hx_last_error(), "slivers: welding duplicate vertices leaves no face (all 2 degenerate)") &&
              m->nv == 6 && m->nf == 2 && merged == 0);
        hx_set_quiet(quiet);
        mesh_free(m);
    }
    w.survey = 1;
    fault_case fs = {"survey a soup", weld_setup, weld_run, weld_after};
    CHECK(every_alloc(&fs, &w) == 3);   /* marks, map, weld keys */
}

/* ---- malformed and unusual inputs: each error branch of the readers ------------------ */

#define PLYA "ply\nformat ascii 1.0\n"
#define VXYZ "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
#define FACE "element face 1\nproperty list uchar int vertex_indices\n"
#define TRI "0 0 0\n1 0 0\n0 1 0\n"
#define OBJ3 "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
#define OFF3 "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n"

typedef struct {
    const char *name, *text;
    const char *want;     /* substring of the one message; NULL: the file is read */
} edge_case;

static const edge_case edges[] = {
    /* numbers (meshio.c: mio_real, mio_real_nf, mio_int) */
    {"tri.off", OFF3 "3 0 1 2\n", NULL},
    {"negover.off", "OFF\n3 1 0\n0 0 0\n-1e400 0 0\n0 1 0\n3 0 1 2\n", "'-1e400' is out of range"},
    {"bigE.obj", "v 0 0 0\nv 1E400 0 0\nv 0 1 0\nf 1 2 3\n", "'1E400' is out of range"},
    {"plusover.obj", "v 0 0 0\nv +1e400 0 0\nv 0 1 0\nf 1 2 3\n", "'+1e400' is out of range"},
    {"four.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nv 0 1 1\n"
                 "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 2 1 6\n", "edge 0-1 is shared by 4 faces (0, 1, 2, ...)"},
    {"plusx.off", "OFF\n+x 1 0\n", "expected the counts"},
    {"negcnt.off", "OFF\n-99999999999999999999 1 0\n", "a count is out of range"},
    {"minus.obj", OBJ3 "f - 2 3\n", "'-' is not a vertex reference"},
    {"plus.obj", OBJ3 "f + 2 3\n", "'+' is not a vertex reference"},
    {"nanq.ply", PLYA "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 "property double w\n" FACE "end_header\n0 0 0 nanq\n1 0 0 1\n0 1 0 1\n3 0 1 2\n",
     "item 0: w 'nanq' is not a number (want a double)"},
    {"infinity.ply", PLYA "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "property double w\nproperty double w\n" FACE "end_header\n"
                     "0 0 0 -Infinity 1\n1 0 0 INF 2\n0 1 0 infinity 3\n3 0 1 2\n", NULL},
    /* the common check (meshio.c) */
    {"rep01.off", OFF3 "3 0 0 1\n", "face 0 repeats a vertex (0 0 1)"},
    {"rep02.off", OFF3 "3 0 1 0\n", "face 0 repeats a vertex (0 1 0)"},
    {"orient_back.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 2 1 3\nf 2 1 4\n",
     "use edge 1->0 in the same direction"},
    {"novert.off", "OFF\n0 0 0\n", "empty mesh (0 vertices, 0 faces)"},
    /* PLY header */
    {"propfirst.ply", PLYA "property float x\n", "property before any element"},
    {"propalone.ply", PLYA "element vertex 3\nproperty\n", "expected 'property TYPE NAME'"},
    {"scalarty.ply", PLYA "element vertex 3\nproperty foo x\n", "unknown property type 'foo'"},
    {"dblfi.ply", PLYA VXYZ "element face 1\nproperty list uchar double vertex_indices\nend_header\n" TRI
                  "3 0 1 2\n", "must be a list of integers"},
    {"countty.ply", PLYA "element face 1\nproperty list foo int vertex_indices\n", "unknown property type 'foo'"},
    {"itemty.ply", PLYA "element face 1\nproperty list uchar foo vertex_indices\n", "unknown property type 'foo'"},
    {"fcount.ply", PLYA "element face 1\nproperty list float int vertex_indices\n", "list count type 'float'"},
    {"dcount.ply", PLYA "element face 1\nproperty list double int vertex_indices\n", "list count type 'double'"},
    {"twofmt.ply", PLYA "format ascii 1.0\n", "bad format line"},
    {"shortfmt.ply", "ply\nformat ascii\n", "bad format line"},
    {"fmt.ply", "ply\nformat binary 1.0\n", "unknown PLY format 'binary'"},
    {"seven.ply", PLYA "element face 1\nproperty list uchar int vertex_indices a b\n", "expected 'property TYPE NAME'"},
    {"nofmt.ply", "ply\nend_header\n", "no format line before end_header"},
    {"elem.ply", PLYA "element vertex\n", "expected 'element NAME COUNT'"},
    {"keyword.ply", PLYA "elephant 3\n", "unknown header keyword 'elephant'"},
    {"ply3.ply", "ply", "not a PLY file"},
    {"plyx.ply", "plyx\n", "not a PLY file"},
    {"plycr.ply", "ply\rx\nformat ascii 1.0\n", "not a PLY file"},
    {"plycrlf.ply", "ply\r\nformat ascii 1.0\r\n" VXYZ FACE "end_header\r\n" TRI "3 0 1 2\n", NULL},
    {"novertex.ply", PLYA FACE "end_header\n3 0 1 2\n", "no 'vertex' element"},
    {"noy.ply", PLYA "element vertex 3\nproperty float x\nproperty float z\n" FACE "end_header\n",
     "lacks a scalar property y"},
    {"noz.ply", PLYA "element vertex 3\nproperty float x\nproperty float y\nproperty float y\n" FACE
                "end_header\n", "lacks a scalar property z"},
    {"listx.ply", PLYA "element vertex 3\nproperty list uchar float x\nproperty float y\nproperty float z\n"
                  FACE "end_header\n", "lacks a scalar property x"},
    {"noface.ply", PLYA VXYZ "end_header\n" TRI, "no 'face' element"},
    {"noindices.ply", PLYA VXYZ "element face 1\nproperty list uchar int corners\nend_header\n" TRI "3 0 1 2\n",
     "the face element has no list vertex_indices"},
    {"face0.ply", PLYA VXYZ "element face 0\nproperty list uchar int vertex_indices\nend_header\n" TRI,
     "face count 0"},
    {"scalarfi.ply", PLYA VXYZ "element face 1\nproperty int vertex_indices\nend_header\n" TRI "0\n",
     "must be a list of integers"},
    {"floatfi.ply", PLYA VXYZ "element face 1\nproperty list uchar float vertex_index\nend_header\n" TRI
                    "3 0 1 2\n", "must be a list of integers"},
    {"twovert.ply", PLYA VXYZ "element vertex 0\nproperty float x\nelement face 1\nproperty list uchar int "
                    "vertex_indices\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
                    TRI "3 0 1 2\n", NULL},
    /* PLY ascii data */
    {"badfloat.ply", PLYA VXYZ FACE "end_header\n0 0 0\n1 abc 0\n0 1 0\n3 0 1 2\n",
     "item 1: y 'abc' is not a number (want a float)"},
    {"overfloat.ply", PLYA VXYZ FACE "end_header\n0 0 0\n1 1e400 0\n0 1 0\n3 0 1 2\n",
     "no overflow, and no non-zero magnitude below 2.2e-308"},
    {"badint.ply", PLYA VXYZ FACE "end_header\n" TRI "3 0 one 2\n", "'one' is not a number (want a int)"},
    {"negcount.ply", PLYA VXYZ "element face 1\nproperty list char int vertex_indices\nend_header\n" TRI
                     "-1 0 1 2\n", "negative list count -1"},
    {"skiplist.ply", PLYA "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "property list uchar int nbr\n" FACE "end_header\n0 0 0 0\n1 0 0 0\n0 1 0 3 1 2                    \n",
     "truncated: the data ends in element 'vertex' item 2"},
    {"nanx.ply", PLYA VXYZ FACE "end_header\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "vertex 0 has a non-finite"},
    {"nany.ply", PLYA VXYZ FACE "end_header\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "vertex 1 has a non-finite"},
    {"extra.ply", PLYA VXYZ FACE "end_header\n" TRI "3 0 1 2\n7\n", "unexpected data after the last element"},
    /* OFF */
    {"spaces.off", "  OFF   4 4 6  # counts on the keyword line\n\n  0  0\t0\n1 0 0\n 0 1 0\n0 0 1\n"
                   "3  0 2 1\n 3 0 1 3\n3 0 3 2\t\n3 1 2 3\n", NULL},
    {"nd.off", "nOFF\n3\n", "'nOFF' (n-dimensional vertices) is not supported"},
    {"binx.off", "OFF BINARYX\n", "expected the counts"},
    {"bin_trail.off", "OFF BINARY  junk\n", "unexpected 'junk' after 'OFF BINARY'"},
    {"onecount.off", "OFF\n3\n", "expected the counts"},
    {"fourcount.off", "OFF\n3 1 0 9\n", "expected the counts"},
    {"nfbad.off", "OFF\n3 x 0\n", "expected the counts"},
    {"nebad.off", "OFF\n3 1 x\n", "expected the counts"},
    {"nocounts.off", "OFF\n# only a comment\n", "file ends before the counts line"},
    {"comments.off", "# nothing\n\n", "no OFF header"},
    {"twocoord.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n# padding\n", "found 'end of line'"},
    {"badcoord.off", "OFF\n3 1 0\n0 0 0\n1 0 y\n0 1 0\n3 0 1 2\n", "found 'y'"},
    {"faceend.off", OFF3 "3 0 1\n# padding\n", "expected three vertex indices, found 'end of line'"},
    {"facex.off", OFF3 "3 0 1 x\n", "expected three vertex indices, found 'x'"},
    {"faceneg.off", OFF3 "3 0 1 -1\n", "uses vertex -1, out of range"},
    {"facecnt.off", OFF3 "x 0 1 2\n", "expected a vertex count, found 'x'"},
    {"endface.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n# padding padding\n", "file ends after 1 of 2 faces"},
    /* OBJ */
    {"blank.obj", "\n  v 0 0 0\n\nv 1 0 0\nv 0 1 0\nvt 0 0\nfo 1\nf 1 2 3\n", NULL},
    {"contblank.obj", OBJ3 "f 1 2 \\\n\n3\n", "face 0 has 2 vertices"},
    {"conteof.obj", OBJ3 "f 1 2 3 \\", NULL},
    {"vonly.obj", OBJ3 "v\nf 1 2 3\n", "vertex 3: expected three coordinates 'v x y z', found 'end of line'"},
    {"vtwo.obj", "v 0 0 0\nv 1 0\n", "found 'end of line'"},
    {"vbad.obj", "v 0 0 0\nv 1 0 zz\n", "found 'zz'"},
    {"fonly.obj", OBJ3 "f\n", "face 0 has 0 vertices"},
    {"longref.obj", OBJ3 "f 000000000000000000000000000000000001 2 3\n", "is out of range"},
    {"refx.obj", OBJ3 "f x 2 3\n", "'x' is not a vertex reference"},
};

/* Binary PLY (little endian) with the tetrahedron's header and these face bytes. */
static size_t bin_ply(unsigned char *b, const char *vtype, const void *faces, size_t nfb, int nf)
{
    int n = sprintf((char *) b, "ply\nformat binary_little_endian 1.0\nelement vertex 4\n"
                    "property %s x\nproperty %s y\nproperty %s z\nelement face %d\n"
                    "property list char int vertex_indices\nend_header\n", vtype, vtype, vtype, nf);
    unsigned char *p = b + n;
    for (int k = 0; k < 12; k++) {
        float f = (float) tet_x[k];
        if (k == 4 && strcmp(vtype, "double") == 0) {
            double nan = 0.0 / 0.0;   /* vertex 1's y */
            memcpy(p, &nan, 8);
            p += 8;
            continue;
        }
        if (strcmp(vtype, "double") == 0) {
            double d = tet_x[k];
            memcpy(p, &d, 8);
            p += 8;
        } else {
            memcpy(p, &f, 4);
            p += 4;
        }
    }
    memcpy(p, faces, nfb);
    return (size_t) (p - b) + nfb;
}

/* One face record: count (char) and three little-endian int32. */
static unsigned char *face_rec(unsigned char *p, int cnt, int a, int b, int c)
{
    *p++ = (unsigned char) (signed char) cnt;
    int v[3] = {a, b, c};
    for (int k = 0; k < 3; k++)
        for (int j = 0; j < 4; j++)
            *p++ = (unsigned char) ((uint32_t) v[k] >> (8 * j));
    return p;
}

static void check_edge(const char *p, const char *want)
{
    mesh *m = (mesh *) &fdir;
    long e0 = hx_error_count();
    int rc = meshio_read(p, &m);
    long lines = hx_error_count() - e0;
    const char *msg = hx_last_error();
    int ok = want ? rc != HX_OK && m == NULL && lines == 1 && strstr(msg, p) && strstr(msg, want)
                  : rc == HX_OK && m && lines == 0;
    if (!ok) {
        char what[1200];
        snprintf(what, sizeof what, "%s: rc %d, %ld messages, last '%s' (want %s%s)", p, rc, lines,
                 lines ? msg : "", want ? "" : "success", want ? want : "");
        hxt_fail_msg(__FILE__, __LINE__, what);
    } else {
        CHECK(1);
    }
    if (rc == HX_OK && m != (mesh *) &fdir)
        mesh_free(m);
}

static void test_edges(void)
{
    char p[256];
    int quiet = hx_set_quiet(1);
    for (size_t k = 0; k < sizeof edges / sizeof edges[0]; k++) {
        tu_put_file(fpath(p, edges[k].name), edges[k].text, strlen(edges[k].text));
        check_edge(p, edges[k].want);
    }
    /* Duplicate property names: the first wins; inf and infinity are values. */
    {
        static const char *const wn[1] = {"w"};
        double *wv[1] = {NULL};
        mesh *m = NULL;
        CHECK(meshio_read_vprops(fpath(p, "infinity.ply"), &m, 1, wn, wv) == HX_OK);
        CHECK(m && wv[0] && wv[0][0] == -HUGE_VAL && wv[0][1] == HUGE_VAL && wv[0][2] == HUGE_VAL);
        free(wv[0]);
        mesh_free(m);
    }
    /* NUL bytes in text: the first line of a PLY, an OFF vertex, face and trailer, an
     * OBJ continued line: one message, "not a text file". */
#define S(x) x, sizeof x - 1
    static const struct {
        const char *name, *text;
        size_t len;
    } nul[] = {{"nul.ply", S("ply\r\0\n")},
               {"nulv.off", S("OFF\n3 1 0\n0 0 0\n1 \0 0\n0 1 0\n3 0 1 2\n")},
               {"nulf.off", S(OFF3 "3 0 \0 1 2\n")},
               {"nult.off", S(OFF3 "3 0 1 2\n\0\n")},
               {"nulc.obj", S(OBJ3 "f 1 2 \\\n3\0\n")}};
#undef S
    for (size_t k = 0; k < sizeof nul / sizeof nul[0]; k++) {
        tu_put_file(fpath(p, nul[k].name), nul[k].text, nul[k].len);
        check_edge(p, "not a text file");
    }
    /* Binary PLY: the checks without line numbers. */
    unsigned char b[1024], f[128], *q;
    static const int quad[4][4] = {{3, 0, 2, 1}, {3, 0, 1, 3}, {3, 0, 3, 2}, {3, 1, 2, 3}};
    static const struct {
        const char *name, *want;
        int face, cnt, v0, v1, v2;   /* face `face` replaced by (cnt, v0 v1 v2) */
    } bin[] = {{"bquad.ply", "face 1 has 4 vertices", 1, 4, 0, 1, 3},
               {"brange.ply", "face 2 uses vertex 4, out of range", 2, 3, 0, 3, 4},
               {"bneg.ply", "negative list count -1", 0, -1, 0, 0, 0},
               {"brepeat.ply", "face 3 repeats a vertex", 3, 3, 1, 1, 3},
               {"bnonman.ply", "is shared by 3 faces", 3, 3, 0, 2, 1},
               {"borient.ply", "inconsistent orientation", 3, 3, 1, 3, 2}};
    for (size_t k = 0; k < sizeof bin / sizeof bin[0]; k++) {
        q = f;
        for (int t = 0; t < 4; t++)
            q = t == bin[k].face ? face_rec(q, bin[k].cnt, bin[k].v0, bin[k].v1, bin[k].v2)
                                 : face_rec(q, quad[t][0], quad[t][1], quad[t][2], quad[t][3]);
        tu_put_file(fpath(p, bin[k].name), b, bin_ply(b, "float", f, (size_t) (q - f), 4));
        check_edge(p, bin[k].want);
    }
    q = f;
    for (int t = 0; t < 4; t++)
        q = face_rec(q, quad[t][0], quad[t][1], quad[t][2], quad[t][3]);
    size_t n = bin_ply(b, "double", f, (size_t) (q - f), 4);
    tu_put_file(fpath(p, "bnan.ply"), b, n);
    check_edge(p, "vertex 1 has a non-finite coordinate");
    n = bin_ply(b, "float", f, (size_t) (q - f), 4);
    b[n] = 7;
    tu_put_file(fpath(p, "btrail.ply"), b, n + 1);
    check_edge(p, "unexpected data after the last element");
    tu_put_file(fpath(p, "bgood.ply"), b, n);
    check_edge(p, NULL);
    /* Binary OFF: bad counts, a NaN, colour counts, a truncated face count. */
    static const struct {
        const char *name, *want;
        int32_t nv, nf;
        float x0;
        int32_t cnt, v0, ncol;
        size_t cut;   /* bytes removed at the end */
    } boff[] = {{"bnv.off", "bad counts -1 vertices", -1, 1, 0, 3, 0, 0, 0},
                {"bnf.off", "bad counts 3 vertices, -1 faces", 3, -1, 0, 3, 0, 0, 0},
                {"bnfbig.off", "bad counts", 3, 0x7fffffff, 0, 3, 0, 0, 0},
                {"bnanv.off", "vertex 0 has a non-finite coordinate", 3, 1, 1.0f / 0.0f, 3, 0, 0, 0},
                {"bvneg.off", "face 0 uses vertex -1", 3, 1, 0, 3, -1, 0, 0},
                {"bcolneg.off", "colour count -1", 3, 1, 0, 3, 0, -1, 0},
                {"bcol5.off", "colour count 5", 3, 1, 0, 3, 0, 5, 0},
                {"bcut.off", "ends in face 0 of 1", 3, 1, 0, 3, 0, 4, 10},
                {"btri.off", NULL, 3, 1, 0, 3, 0, 0, 0}};
    for (size_t k = 0; k < sizeof boff / sizeof boff[0]; k++) {
        q = b;
        memcpy(q, "OFF BINARY\n", 11);
        q += 11;
        q = be32(q, (uint32_t) boff[k].nv), q = be32(q, (uint32_t) boff[k].nf), q = be32(q, 0);
        float xs[9] = {boff[k].x0, 0, 0, 1, 0, 0, 0, 1, 0};
        for (int i = 0; i < 9; i++)
            q = be_f32(q, xs[i]);
        q = be32(q, (uint32_t) boff[k].cnt), q = be32(q, (uint32_t) boff[k].v0);
        q = be32(q, 1), q = be32(q, 2), q = be32(q, (uint32_t) boff[k].ncol);
        for (int c = 0; c < boff[k].ncol; c++)
            q = be_f32(q, 0.5f);
        tu_put_file(fpath(p, boff[k].name), b, (size_t) (q - b) - boff[k].cut);
        check_edge(p, boff[k].want);
    }
    /* Lines: one longer than 1 MiB; continued lines longer than 1 MiB together; a
     * PLY header past 16 MiB; a long line inside ascii PLY data and after it. */
    static char big[(17 << 20) + 4096];
    size_t L = (size_t) 1 << 20;
    memset(big, ' ', sizeof big);
    memcpy(big, "v", 1);
    tu_put_file(fpath(p, "longline.obj"), big, L + 10);
    check_edge(p, "line longer than 1048576 bytes");
    memcpy(big + 600000, "\\\n", 2);
    memcpy(big + 1200000, "\n", 1);
    tu_put_file(fpath(p, "longjoin.obj"), big, 1200001);
    check_edge(p, "continued line longer than 1048576 bytes");
    n = (size_t) sprintf(big, PLYA);
    for (int k = 0; k < 17; k++) {
        memcpy(big + n, "comment ", 8);
        memset(big + n + 8, 'c', L - 100);
        n += L - 92;
        big[n++] = '\n';
    }
    tu_put_file(fpath(p, "longhead.ply"), big, n);
    check_edge(p, "no end_header in the first 16777216 bytes");
    n = (size_t) sprintf(big, PLYA VXYZ FACE "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 ");
    memset(big + n, ' ', L + 10);
    tu_put_file(fpath(p, "longdata.ply"), big, n + L + 10);
    check_edge(p, "line longer than");
    n = (size_t) sprintf(big, PLYA VXYZ FACE "end_header\n" TRI "3 0 1 2\n");
    memset(big + n, ' ', L + 10);
    tu_put_file(fpath(p, "longtail.ply"), big, n + L + 10);
    check_edge(p, "line longer than");
    hx_set_quiet(quiet);
}

/* ---- streams (a FIFO: size unknown), the limit, and the internals ----------------- */

static void check_stream(const char *name, const char *text, size_t len, const char *limit,
                         const char *want)
{
    char src[256], p[256], fname[64];
    snprintf(fname, sizeof fname, "src-%s", name);
    tu_put_file(fpath(src, fname), text, len);
    fpath(p, name);
    remove(p);
    HX_ASSERT(mkfifo(p, 0600) == 0);
    if (limit)
        setenv("HX_MESH_MAX_BYTES", limit, 1);
    read_arg a = {p, src, 0, NULL, {NULL}, 0};
    HX_ASSERT(read_setup(&a) == HX_OK);
    long e0 = hx_error_count();
    int rc = read_run(&a);
    long lines = hx_error_count() - e0;
    int st;
    waitpid(a.child, &st, 0);
    unsetenv("HX_MESH_MAX_BYTES");
    int ok = want ? rc != HX_OK && a.m == NULL && lines == 1 && strstr(hx_last_error(), want)
                  : rc == HX_OK && lines == 0;
    if (!ok) {
        char what[900];
        snprintf(what, sizeof what, "stream %s: rc %d, %ld messages, last '%s' (want %s)", name, rc,
                 lines, hx_last_error(), want ? want : "success");
        hxt_fail_msg(__FILE__, __LINE__, what);
    } else {
        CHECK(1);
    }
    if (rc == HX_OK)
        mesh_free(a.m);
    remove(p);
    remove(src);
}

static void test_streams(void)
{
    int quiet = hx_set_quiet(1);
    static char text[8192];
    /* An endless stream stops at the limit (a regular file is refused at once). */
    snprintf(text, sizeof text, "#");
    for (int k = 0; k < 300; k++)
        strcat(text, "v 0 0 0\n");
    check_stream("over.obj", text, strlen(text), "1000", "more than 1000 bytes, the limit");
    /* The limit below the read window: a small file is read whole. */
    char p[256];
    snprintf(text, sizeof text, OBJ3 "f 1 2 3\n");
    tu_put_file(fpath(p, "small.obj"), text, strlen(text));
    setenv("HX_MESH_MAX_BYTES", "1000", 1);
    check_edge(p, NULL);
    unsetenv("HX_MESH_MAX_BYTES");
    /* Counts a stream cannot be checked against: too large, or more than it holds. */
    snprintf(text, sizeof text, PLYA "element vertex 3000000000\nproperty float x\nproperty float y\n"
             "property float z\n" FACE "end_header\n");
    check_stream("huge.ply", text, strlen(text), NULL, "mesh too large");
    snprintf(text, sizeof text, "OFF\n70000 70000 0\n0 0 0\n");
    check_stream("many.off", text, strlen(text), NULL, "file ends after 1 of 70000 vertices");
    unsigned char b[256], *q = b;
    memcpy(q, "NOFF BINARY\n", 12);
    q += 12;
    q = be32(q, 3), q = be32(q, 1), q = be32(q, 0);
    for (int i = 0; i < 18; i++)
        q = be_f32(q, 0.0f);
    check_stream("cut.off", (const char *) b, (size_t) (q - b), NULL, "ends in face 0 of 1");
    check_stream("cutv.off", (const char *) b, (size_t) (q - b) - 30, NULL, "ends in vertex 1 of 3");
    check_stream("cuthead.off", (const char *) b, 16, NULL, "file ends before the counts");
    /* The limit reached exactly at the end: the last check for trailing data fails. */
    char src[256], lim[32];
    size_t n = get_bytes(fpath(src, "tet_bin.off"), (char *) b, sizeof b);
    snprintf(lim, sizeof lim, "%zu", n - 1);
    check_stream("atlimit.off", (const char *) b, n, lim, "the limit for a mesh file");
    hx_set_quiet(quiet);
}

/* Internals (mesh_fmt.h) no input can reach: a message for every code, the size
 * guards of 32-bit indices, the doubling's overflow guard. */
static void test_internals(void)
{
    CHECK(strcmp(mio_why(MIO_NONFINITE), "is not finite") == 0 &&
          strcmp(mio_why(MIO_RANGE), "is out of range") == 0 && strcmp(mio_why(MIO_NOT), "is not a number") == 0);
    CHECK(!meshio_too_large(INT_MAX, INT_MAX / 3) && meshio_too_large((size_t) INT_MAX + 1, 0) &&
          meshio_too_large(0, (size_t) INT_MAX / 3 + 1));
    void *p = NULL;
    size_t cap = 0;
    int quiet = hx_set_quiet(1);
    hx_fault_set("alloc");   /* never asks malloc for the huge size */
    CHECK(mio_grow(&p, &cap, (size_t) -1 / 2, (size_t) -1, 1, "a huge array") == HX_ENOMEM &&
          p == NULL && cap == 0 && strstr(hx_last_error(), "out of memory: a huge array"));
    hx_fault_set(NULL);
    CHECK(mio_grow(&p, &cap, 10, 5, 8, "a capped array") == HX_OK && cap == 10);
    free(p);
    hx_set_quiet(quiet);
}

/* Writers: clamped and strided properties, bad names (nothing written), a full disk. */
static void test_writer_edges(void)
{
    char p[256];
    mesh *m = mesh_alloc(4, 4, 0);
    HX_ASSERT(m);
    memcpy(m->x, tet_x, sizeof tet_x);
    memcpy(m->f, tet_f, sizeof tet_f);
    static const double two[8] = {300, -1, 0.0 / 0.0, 7.4, -2, 3, 4.4, 5};
    meshio_vprop pr[3] = {{"flag", two, 2, 0, MESHIO_UCHAR}, {"v", two, 2, 1, MESHIO_FLOAT},
                          {"d", two, 0, 0, MESHIO_DOUBLE}};   /* stride 0 means 1 */
    for (int ascii = 0; ascii < 2; ascii++) {
        fpath(p, ascii ? "flags_a.ply" : "flags_b.ply");
        CHECK(meshio_write_ply(p, m, pr, 3, ascii) == HX_OK);
        static const char *const names[3] = {"flag", "v", "d"};
        double *vals[3] = {NULL, NULL, NULL};
        mesh *r = NULL;
        CHECK(meshio_read_vprops(p, &r, 3, names, vals) == HX_OK);
        CHECK(vals[2] && vals[2][0] == 300 && vals[2][1] == -1 && isnan(vals[2][2]) && vals[2][3] == 7.4);
        free(vals[2]);
        /* the even entries as uchar: 300 -> 255, NaN -> 0, -2 -> 0, 4.4 -> 4; the odd as floats */
        CHECK(vals[0] && vals[0][0] == 255 && vals[0][1] == 0 && vals[0][2] == 0 && vals[0][3] == 4);
        CHECK(vals[1] && vals[1][0] == -1 && (float) vals[1][1] == (float) 7.4 && vals[1][3] == 5);
        free(vals[0]);
        free(vals[1]);
        mesh_free(r);
    }
    int quiet = hx_set_quiet(1);
    static const meshio_vprop bad[] = {{NULL, two, 0, 0, 0}, {"", two, 0, 0, 0}, {"d", NULL, 0, 0, 0},
                                       {"o", two, 0, -1, 0}, {"a b", two, 0, 0, 0}, {"t\tab", two, 0, 0, 0}};
    fpath(p, "bad.ply");
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        CHECK(meshio_write_ply(p, m, bad + k, 1, 0) == HX_EINVAL &&
              strstr(hx_last_error(), "has no valid name or data") && access(p, F_OK) != 0);
        FILE *fp = fopen("/dev/null", "w");
        CHECK(meshio_put_ply(fp, "null", m, bad + k, 1, 1) == HX_EINVAL);
        fclose(fp);
    }
    CHECK(count_named(".tmp.") == 0);
    CHECK(meshio_write_off("/dev/full", m) == HX_EIO && strstr(hx_last_error(), "/dev/full"));
    CHECK(meshio_write_ply("/dev/full", m, NULL, 0, 1) == HX_EIO);
    hx_set_quiet(quiet);
    mesh_free(m);
}

void test_faults(void)
{
    /* tmpfs when there is one: the commits' fsyncs cost nothing there */
    snprintf(fdir, sizeof fdir, "/dev/shm/hx-faults-XXXXXX");
    if (!mkdtemp(fdir))
        snprintf(fdir, sizeof fdir, "/tmp/hx-faults-XXXXXX");
    if (fdir[1] == 't' && !mkdtemp(fdir)) {
        hxt_fail_msg(__FILE__, __LINE__, "mkdtemp failed");
        return;
    }
    write_inputs();
    test_readers();
    test_read_error();
    test_writers();
    test_weld_survey();
    test_edges();
    test_streams();
    test_internals();
    test_writer_edges();
    hx_fault_set(NULL);
    DIR *d = opendir(fdir);
    char p[512];
    for (struct dirent *e; d && (e = readdir(d));)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            snprintf(p, sizeof p, "%s/%s", fdir, e->d_name);
            remove(p);
        }
    if (d)
        closedir(d);
    CHECK(rmdir(fdir) == 0);
}
