/* mesh_obj.c: OBJ reading (Wavefront Technologies, "Object files (.obj)",
 * Advanced Visualizer manual, appendix B1): "v x y z" and "f a b c" lines, a, b, c
 * of the forms i, i/t, i/t/n, i//n (1-based; negative ones count back from the
 * last vertex defined so far); a backslash at the end of a line continues it on
 * the next one; every other statement is ignored.  The file is streamed and the
 * arrays grow as lines arrive (OBJ has no counts).  Indices are read with num.h
 * in [-(2^31 - 1), 2^31 - 1], so no value can wrap or overflow a negation.       */
#include "meshio.h"

#include "hx.h"
#include "mesh_fmt.h"

#include <ctype.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#define LOC(line) mio_loc(where, sizeof where, path, (line))

typedef struct {
    const char *path;
    mio_in *in;
    double *x;
    int *f, *fline;
    size_t nv, nf, cx, cf, cl;
    char *join;              /* a continued line, joined */
    size_t cjoin;
    long line;               /* first line of the statement being read */
} obj_ctx;

/* Append n bytes of s and a space to the joined line. */
static int join_add(obj_ctx *c, size_t *len, const char *s, size_t n)
{
    char where[1100];
    const char *path = c->path;
    if (*len + n + 2 > MIO_MAXLINE)
        HX_ERROR(HX_EINVAL, "%s: continued line longer than %zu bytes", LOC(c->line), MIO_MAXLINE);
    if (mio_grow((void **) &c->join, &c->cjoin, *len + n + 2, MIO_MAXLINE, 1, "OBJ line"))
        return HX_ENOMEM;
    memcpy(c->join + *len, s, n);
    *len += n;
    c->join[(*len)++] = ' ';
    c->join[*len] = '\0';
    return HX_OK;
}

/* The next statement, continuation lines joined; NULL at the end or on an error. */
static char *obj_line(obj_ctx *c, int *rc)
{
    size_t n, len = 0;
    char *s = mio_line(c->in, &n);
    *rc = HX_OK;
    if (!s)
        return NULL;
    c->line = c->in->line;
    if (n == 0 || s[n - 1] != '\\')
        return s;
    while (s && n > 0 && s[n - 1] == '\\') {
        if ((*rc = join_add(c, &len, s, n - 1)))
            return NULL;
        s = mio_line(c->in, &n);
    }
    if (s && (*rc = join_add(c, &len, s, n)))
        return NULL;
    return c->in->rc ? NULL : c->join;
}

static int obj_vertex(obj_ctx *c, char *s)
{
    char where[1100];
    const char *path = c->path;
    if (c->nv >= (size_t) INT_MAX)
        HX_ERROR(HX_EINVAL, "%s: mesh too large (more than %d vertices)", path, INT_MAX);
    if (mio_grow((void **) &c->x, &c->cx, 3 * (c->nv + 1), 3 * (size_t) INT_MAX, sizeof *c->x,
                 "vertex positions"))
        return HX_ENOMEM;
    double *p = c->x + 3 * c->nv;
    for (int k = 0; k < 3; k++) {   /* x y z; w and vertex colours after them are ignored */
        while (isspace((unsigned char) *s))
            s++;
        char *t = s;
        while (*s && !isspace((unsigned char) *s))
            s++;
        if (*s)
            *s++ = '\0';
        int r = *t ? mio_real(t, p + k) : MIO_NOT;
        if (r == MIO_NONFINITE)
            HX_ERROR(HX_EINVAL, "%s: vertex %zu has a non-finite coordinate '%s'", LOC(c->line), c->nv, t);
        if (r == MIO_RANGE)
            HX_ERROR(HX_EINVAL, "%s: vertex %zu: coordinate '%s' is out of range (overflow, or "
                     "non-zero below 2.2e-308)", LOC(c->line), c->nv, t);
        if (r)
            HX_ERROR(HX_EINVAL, "%s: vertex %zu: expected three coordinates 'v x y z', found '%.30s'",
                     LOC(c->line), c->nv, *t ? t : "end of line");
    }
    c->nv++;
    return HX_OK;
}

/* One reference "i[/t[/n]]": the 0-based vertex (it may point forward). */
static int obj_ref(obj_ctx *c, const char *t, long *idx)
{
    char where[1100], part[32];
    const char *path = c->path;
    size_t n = strcspn(t, "/");
    long r = 0;
    int code = n < sizeof part ? MIO_OK : MIO_RANGE;
    if (code == MIO_OK) {
        memcpy(part, t, n);
        part[n] = '\0';
        code = mio_int(part, -(long) INT_MAX, INT_MAX, &r);
    }
    if (code == MIO_NOT)
        HX_ERROR(HX_EINVAL, "%s: face %zu: '%.30s' is not a vertex reference", LOC(c->line), c->nf, t);
    if (code == MIO_RANGE)
        HX_ERROR(HX_EINVAL, "%s: face %zu: vertex reference '%.30s' is out of range (indices are "
                 "at most %d in magnitude)", LOC(c->line), c->nf, t, INT_MAX);
    /* The texture and normal references are not used, but must be integers (or
     * empty, as in "1//3"): "1/x" and "1/2/3/4" are refused, not skipped.        */
    const char *rest = t + n;
    for (int k = 0; *rest; k++) {
        size_t m = strcspn(rest + 1, "/");
        long ignored;
        if (k == 2 || (m > 0 && (m >= sizeof part || (memcpy(part, rest + 1, m), part[m] = '\0',
                                                      mio_int(part, -(long) INT_MAX, INT_MAX, &ignored)))))
            HX_ERROR(HX_EINVAL, "%s: face %zu: '%.30s' is not a vertex reference v[/vt[/vn]]", LOC(c->line),
                     c->nf, t);
        rest += 1 + m;
    }
    if (r == 0)
        HX_ERROR(HX_EINVAL, "%s: face %zu uses vertex 0; OBJ indices start at 1", LOC(c->line), c->nf);
    if (r < 0 && -r > (long) c->nv)
        HX_ERROR(HX_EINVAL, "%s: face %zu uses vertex %ld, out of range (%zu vertices defined so "
                 "far)", LOC(c->line), c->nf, r, c->nv);
    *idx = r < 0 ? (long) c->nv + r : r - 1;
    return HX_OK;
}

static int obj_face(obj_ctx *c, char *s)
{
    char where[1100];
    const char *path = c->path;
    if (c->nf >= (size_t) INT_MAX / 3)
        HX_ERROR(HX_EINVAL, "%s: mesh too large (more than %d faces)", path, INT_MAX / 3);
    if (mio_grow((void **) &c->f, &c->cf, 3 * (c->nf + 1), (size_t) INT_MAX, sizeof *c->f, "faces") ||
        mio_grow((void **) &c->fline, &c->cl, c->nf + 1, (size_t) INT_MAX / 3, sizeof *c->fline, "face lines"))
        return HX_ENOMEM;
    c->fline[c->nf] = (int) c->line;
    int cnt = 0;
    for (;;) {
        while (isspace((unsigned char) *s))
            s++;
        if (!*s)
            break;
        char *t = s;
        while (*s && !isspace((unsigned char) *s))
            s++;
        if (*s)
            *s++ = '\0';
        long idx;
        int rc = obj_ref(c, t, &idx);
        if (rc)
            return rc;
        if (cnt < 3)
            c->f[3 * c->nf + (size_t) cnt] = (int) idx;
        cnt++;
    }
    if (cnt != 3)
        HX_ERROR(HX_EINVAL, "%s: face %zu has %d vertices; only triangles are supported",
                 LOC(c->line), c->nf, cnt);
    c->nf++;
    return HX_OK;
}

static int obj_statements(obj_ctx *c)
{
    int rc = HX_OK;
    for (char *s; !rc && (s = obj_line(c, &rc));) {
        char *hash = strchr(s, '#');
        if (hash)
            *hash = '\0';
        while (isspace((unsigned char) *s))
            s++;
        if (s[0] == 'v' && (!s[1] || isspace((unsigned char) s[1])))
            rc = obj_vertex(c, s + 1);
        else if (s[0] == 'f' && (!s[1] || isspace((unsigned char) s[1])))
            rc = obj_face(c, s + 1);
    }
    return rc ? rc : c->in->rc;
}

int meshio_read_obj(mio_in *in, mesh **out, int nnames, const char *const *names, double **vals)
{
    (void) nnames, (void) names, (void) vals;   /* OBJ has no named vertex properties */
    char where[1100];
    const char *path = in->path;
    obj_ctx c;
    memset(&c, 0, sizeof c);
    c.path = path;
    c.in = in;
    int rc = obj_statements(&c);
    /* Positive references may point forward; check them against the final count. */
    for (size_t j = 0; j < c.nf && !rc; j++)
        for (int k = 0; k < 3 && !rc; k++)
            if ((size_t) c.f[3 * j + (size_t) k] >= c.nv) {
                HX_REPORT(HX_EINVAL, "%s: face %zu uses vertex %d, out of range (the file has %zu "
                          "vertices, indices from 1)", LOC(c.fline[j]), j, c.f[3 * j + (size_t) k] + 1,
                          c.nv);
                rc = HX_EINVAL;
            }
    free(c.join);
    if (rc) {
        free(c.x);
        free(c.f);
        free(c.fline);
        return rc;
    }
    rc = meshio_finish(path, c.x, c.nv, c.f, c.nf, c.fline, out);
    free(c.fline);
    return rc;
}
