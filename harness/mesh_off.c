/* mesh_off.c: OFF reading (text and Geomview's "OFF BINARY") and writing (text).
 * Geomview file formats: [ST][C][N][4][n]OFF, "nv nf ne", vertices, faces.
 *
 * The counts are checked against the size of a regular file before anything is
 * allocated (a text vertex takes at least 6 bytes "0 0 0\n", a face 8 "3 0 1 2\n";
 * binary 4 bytes per float, 20 per triangle), so a header that lies about its
 * counts is refused at once; a stream's arrays grow as lines arrive.  Numbers go
 * through num.h (mio_real, mio_int).                                            */
#include "meshio.h"

#include "hx.h"
#include "mesh_fmt.h"
#include "out.h"

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define LOC(line) mio_loc(where, sizeof where, path, (line))

typedef struct {
    const char *path;
    mio_in *in;
    long nv, nf;
    int nfloat;          /* binary: floats per vertex */
    double *x;
    int *f, *fline;
    size_t cx, cf, cl;
} off_ctx;

/* The next line with content, its "#" comment removed, leading space skipped. */
static char *off_line(mio_in *in)
{
    size_t n;
    for (char *s; (s = mio_line(in, &n));) {
        char *hash = strchr(s, '#');
        if (hash)
            *hash = '\0';
        while (isspace((unsigned char) *s))
            s++;
        if (*s)
            return s;
    }
    return NULL;
}

/* The next token of *s (NUL-terminated in place), or NULL at the end of the line. */
static char *next_tok(char **s)
{
    char *c = *s;
    while (isspace((unsigned char) *c))
        c++;
    if (!*c) {
        *s = c;
        return NULL;
    }
    char *t = c;
    while (*c && !isspace((unsigned char) *c))
        c++;
    if (*c)
        *c++ = '\0';
    *s = c;
    return t;
}

/* The keyword [ST][C][N][4][n]OFF [BINARY]: *binary and the floats per binary vertex. */
static int off_keyword(off_ctx *c, char **s, int *binary)
{
    char where[1100];
    const char *path = c->path;
    long ln = c->in->line;
    char *kw = next_tok(s), tk[40];   /* *s has content (off_line): kw is set */
    snprintf(tk, sizeof tk, "%s", kw);
    const char *p = tk;
    int st = strncmp(p, "ST", 2) == 0;
    p += st ? 2 : 0;
    int col = *p == 'C';
    p += col;
    int nrm = *p == 'N';
    p += nrm;
    int four = *p == '4';
    p += four;
    int ndim = *p == 'n';
    p += ndim;
    if (strcmp(p, "OFF") != 0)
        HX_ERROR(HX_EINVAL, "%s: not an OFF file: first line starts with '%s', expected 'OFF'",
                 LOC(ln), tk);
    if (four || ndim)
        HX_ERROR(HX_EINVAL, "%s: '%s' (%s vertices) is not supported; only 3-D OFF", LOC(ln), tk,
                 four ? "homogeneous 4-D" : "n-dimensional");
    c->nfloat = 3 + (nrm ? 3 : 0) + (col ? 4 : 0) + (st ? 2 : 0);
    char *w = *s;
    while (isspace((unsigned char) *w))
        w++;
    *binary = strncmp(w, "BINARY", 6) == 0 && (!w[6] || isspace((unsigned char) w[6]));
    if (*binary)
        *s = w + 6;
    return HX_OK;
}

/* "nv nf [ne]" from the text s (rest of the keyword line, or the next line). */
static int off_counts(off_ctx *c, char *s)
{
    char where[1100];
    const char *path = c->path;
    long ne, ln = c->in->line;
    char *t[4];
    for (int k = 0; k < 4; k++)
        t[k] = next_tok(&s);
    int r = 0;   /* s has content (the caller skipped empty lines): t[0] is set */
    if (!t[1] || t[3] || (r = mio_int(t[0], 0, INT_MAX, &c->nv)) ||
        (r = mio_int(t[1], 0, INT_MAX / 3, &c->nf)) || (t[2] && (r = mio_int(t[2], 0, LONG_MAX, &ne))))
        HX_ERROR(HX_EINVAL, "%s: expected the counts 'nv nf ne' (integers, 0 <= nv <= %d, "
                 "0 <= nf <= %d)%s", LOC(ln), INT_MAX, INT_MAX / 3,
                 r == MIO_RANGE ? ": a count is out of range" : "");
    return HX_OK;
}

/* The counts against the bytes left (known size); the first arrays. */
static int off_plan(off_ctx *c, double vbytes, double fbytes, int with_lines)
{
    const char *path = c->path;
    long long left = mio_left(c->in);
    double need = vbytes * (double) c->nv + fbytes * (double) c->nf;
    if (left >= 0 && need > (double) left + 1.0)
        HX_ERROR(HX_EINVAL, "%s: header counts %ld vertices and %ld faces, which need at least %.0f "
                 "bytes; the file has %lld after the header (wrong counts in the header?)", path,
                 c->nv, c->nf, need, left);
    size_t nv = (size_t) c->nv, nf = (size_t) c->nf;
    size_t v0 = left >= 0 || nv < 65536 ? nv : 65536, f0 = left >= 0 || nf < 65536 ? nf : 65536;
    if (mio_grow((void **) &c->x, &c->cx, 3 * v0, 3 * nv, sizeof *c->x, "vertex positions") ||
        mio_grow((void **) &c->f, &c->cf, 3 * f0, 3 * nf, sizeof *c->f, "faces") ||
        (with_lines && mio_grow((void **) &c->fline, &c->cl, f0, nf, sizeof *c->fline, "face lines")))
        return HX_ENOMEM;
    return HX_OK;
}

static int vertex_text(off_ctx *c, long i, char *s)
{
    char where[1100];
    const char *path = c->path;
    long ln = c->in->line;
    double *x = c->x + 3 * i;
    for (int k = 0; k < 3; k++) {
        char *t = next_tok(&s);
        int r = t ? mio_real(t, x + k) : MIO_NOT;
        if (r == MIO_NONFINITE)
            HX_ERROR(HX_EINVAL, "%s: vertex %ld has a non-finite coordinate '%s'", LOC(ln), i, t);
        if (r == MIO_RANGE)
            HX_ERROR(HX_EINVAL, "%s: vertex %ld: coordinate '%s' is out of range (overflow, or "
                     "non-zero below 2.2e-308)", LOC(ln), i, t);
        if (r)
            HX_ERROR(HX_EINVAL, "%s: vertex %ld: expected three coordinates x y z, found '%s' "
                     "(wrong counts in the header?)", LOC(ln), i, t ? t : "end of line");
    }
    return HX_OK;
}

static int face_text(off_ctx *c, long j, char *s)
{
    char where[1100];
    const char *path = c->path;
    long ln = c->in->line, cnt, idx;
    c->fline[j] = (int) ln;
    char *t = next_tok(&s);
    if (mio_int(t, 0, LONG_MAX, &cnt))
        HX_ERROR(HX_EINVAL, "%s: face %ld: expected a vertex count, found '%s' (wrong vertex "
                 "count in the header?)", LOC(ln), j, t);
    if (cnt != 3)
        HX_ERROR(HX_EINVAL, "%s: face %ld has %ld vertices; only triangles are supported", LOC(ln),
                 j, cnt);
    for (int k = 0; k < 3; k++) {   /* anything after the indices (colours) is ignored */
        t = next_tok(&s);
        int r = t ? mio_int(t, LONG_MIN, LONG_MAX, &idx) : MIO_NOT;
        if (r == MIO_NOT)
            HX_ERROR(HX_EINVAL, "%s: face %ld: expected three vertex indices, found '%s'", LOC(ln),
                     j, t ? t : "end of line");
        if (r || idx < 0 || idx >= c->nv)
            HX_ERROR(HX_EINVAL, "%s: face %ld uses vertex %s, out of range (the mesh has %ld "
                     "vertices, indices from 0)", LOC(ln), j, t, c->nv);
        c->f[3 * j + k] = (int) idx;
    }
    return HX_OK;
}

static int read_text(off_ctx *c)
{
    char where[1100];
    const char *path = c->path;
    mio_in *in = c->in;
    int rc = off_plan(c, 6.0, 8.0, 1);
    for (long i = 0; i < c->nv && !rc; i++) {
        char *s = off_line(in);
        if (!s && !in->rc)
            HX_ERROR(HX_EINVAL, "%s: file ends after %ld of %ld vertices (truncated, or wrong "
                     "vertex count in the header)", LOC(in->line), i, c->nv);
        if (!(rc = in->rc) &&
            !(rc = mio_grow((void **) &c->x, &c->cx, 3 * (size_t) (i + 1), 3 * (size_t) c->nv,
                            sizeof *c->x, "vertex positions")))
            rc = vertex_text(c, i, s);
    }
    for (long j = 0; j < c->nf && !rc; j++) {
        char *s = off_line(in);
        if (!s && !in->rc)
            HX_ERROR(HX_EINVAL, "%s: file ends after %ld of %ld faces (truncated, or wrong counts "
                     "in the header)", LOC(in->line), j, c->nf);
        if (!(rc = in->rc) &&
            !(rc = mio_grow((void **) &c->f, &c->cf, 3 * (size_t) (j + 1), 3 * (size_t) c->nf,
                            sizeof *c->f, "faces")) &&
            !(rc = mio_grow((void **) &c->fline, &c->cl, (size_t) j + 1, (size_t) c->nf,
                            sizeof *c->fline, "face lines")))
            rc = face_text(c, j, s);
    }
    char *s = rc ? NULL : off_line(in);
    if (!rc && in->rc)
        return in->rc;
    if (s) {
        char *t = next_tok(&s);
        HX_ERROR(HX_EINVAL, "%s: unexpected data '%.30s' after the last face (wrong counts in the "
                 "header?)", LOC(in->line), t);
    }
    return rc;
}

static long be32(const unsigned char *p)
{
    uint32_t u = (uint32_t) p[0] << 24 | (uint32_t) p[1] << 16 | (uint32_t) p[2] << 8 | p[3];
    return (long) (int32_t) u;
}

static double be_f32(const unsigned char *p)
{
    uint32_t u = (uint32_t) p[0] << 24 | (uint32_t) p[1] << 16 | (uint32_t) p[2] << 8 | p[3];
    float f;
    memcpy(&f, &u, sizeof f);
    return (double) f;
}

/* Geomview binary OFF: int32 counts, float32 vertices, faces "3 a b c ncol col...". */
static int read_binary(off_ctx *c)
{
    const char *path = c->path;
    mio_in *in = c->in;
    in->text = 0;
    const unsigned char *p = mio_bytes(in, 12);
    if (!p)
        HX_ERROR(HX_EINVAL, "%s: binary OFF: file ends before the counts", path);
    c->nv = be32(p);
    c->nf = be32(p + 4);
    if (c->nv < 0 || c->nf < 0 || c->nf > INT_MAX / 3)
        HX_ERROR(HX_EINVAL, "%s: binary OFF: bad counts %ld vertices, %ld faces", path, c->nv, c->nf);
    int rc = off_plan(c, 4.0 * c->nfloat, 20.0, 0);
    for (long i = 0; i < c->nv && !rc; i++) {
        if ((rc = mio_grow((void **) &c->x, &c->cx, 3 * (size_t) (i + 1), 3 * (size_t) c->nv,
                           sizeof *c->x, "vertex positions")))
            return rc;
        for (int k = 0; k < c->nfloat; k++) {
            if (!(p = mio_bytes(in, 4)))
                HX_ERROR(HX_EINVAL, "%s: truncated: binary OFF ends in vertex %ld of %ld", path, i, c->nv);
            if (k < 3 && !isfinite(c->x[3 * i + k] = be_f32(p)))
                HX_ERROR(HX_EINVAL, "%s: vertex %ld has a non-finite coordinate", path, i);
        }
    }
    for (long j = 0; j < c->nf && !rc; j++) {
        if ((rc = mio_grow((void **) &c->f, &c->cf, 3 * (size_t) (j + 1), 3 * (size_t) c->nf,
                           sizeof *c->f, "faces")))
            return rc;
        if (!(p = mio_bytes(in, 4)))
            HX_ERROR(HX_EINVAL, "%s: truncated: binary OFF ends in face %ld of %ld", path, j, c->nf);
        if (be32(p) != 3)
            HX_ERROR(HX_EINVAL, "%s: face %ld has %ld vertices; only triangles are supported", path,
                     j, be32(p));
        for (int k = 0; k < 4; k++) {
            if (!(p = mio_bytes(in, 4)))
                HX_ERROR(HX_EINVAL, "%s: truncated: binary OFF ends in face %ld of %ld", path, j, c->nf);
            long v = be32(p);
            if (k < 3 && (v < 0 || v >= c->nv))
                HX_ERROR(HX_EINVAL, "%s: face %ld uses vertex %ld, out of range (the mesh has %ld "
                         "vertices, indices from 0)", path, j, v, c->nv);
            if (k < 3)
                c->f[3 * j + k] = (int) v;
            else if (v < 0 || v > 4)
                HX_ERROR(HX_EINVAL, "%s: face %ld: colour count %ld (want 0 to 4)", path, j, v);
            else if (!mio_bytes(in, 4 * (size_t) v))
                HX_ERROR(HX_EINVAL, "%s: truncated: binary OFF ends in face %ld of %ld", path, j, c->nf);
        }
    }
    if (!rc && !mio_at_end(in))   /* an error at the end leaves mio_at_end true, kept in in->rc */
        HX_ERROR(HX_EINVAL, "%s: unexpected data after the last face, at byte %llu (wrong counts "
                 "in the header?)", path, mio_offset(in));
    return rc ? rc : in->rc;
}

int meshio_read_off(mio_in *in, mesh **out, int nnames, const char *const *names, double **vals)
{
    (void) nnames, (void) names, (void) vals;   /* OFF has no named vertex properties */
    char where[1100];
    const char *path = in->path;
    off_ctx c;
    memset(&c, 0, sizeof c);
    c.path = path;
    c.in = in;
    char *s = off_line(in);
    if (!s && in->rc)
        return in->rc;
    if (!s)
        HX_ERROR(HX_EINVAL, "%s: no OFF header (only comments or blank lines)", path);
    int binary = 0, rc = off_keyword(&c, &s, &binary);
    if (!rc && binary) {
        while (isspace((unsigned char) *s))
            s++;
        if (*s)
            HX_ERROR(HX_EINVAL, "%s: unexpected '%s' after 'OFF BINARY'", LOC(in->line), s);
        rc = read_binary(&c);
    } else if (!rc) {
        while (isspace((unsigned char) *s))
            s++;
        if (!*s && !(s = off_line(in)) && in->rc)
            return in->rc;
        if (!s)
            HX_ERROR(HX_EINVAL, "%s: file ends before the counts line 'nv nf ne'", LOC(in->line));
        if (!(rc = off_counts(&c, s)))
            rc = read_text(&c);
    }
    if (rc) {
        free(c.x);
        free(c.f);
        free(c.fline);
        return rc;
    }
    rc = meshio_finish(path, c.x, (size_t) c.nv, c.f, (size_t) c.nf, c.fline, out);
    free(c.fline);
    return rc;
}

int meshio_put_off(FILE *fp, const mesh *m)
{
    fprintf(fp, "OFF\n%zu %zu 0\n", m->nv, m->nf);
    for (size_t i = 0; i < m->nv; i++)
        fprintf(fp, "%.17g %.17g %.17g\n", m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2]);
    for (size_t t = 0; t < m->nf; t++)
        fprintf(fp, "3 %d %d %d\n", m->f[3 * t], m->f[3 * t + 1], m->f[3 * t + 2]);
    return HX_OK;
}

int meshio_write_off(const char *path, const mesh *m)
{
    out_file o;
    int orc = out_open(&o, path);   /* HX_EIO, HX_EINVAL or HX_ENOMEM, reported */
    if (orc)
        return orc;
    meshio_put_off(o.fp, m);
    return out_commit(&o) ? HX_EIO : HX_OK;
}
