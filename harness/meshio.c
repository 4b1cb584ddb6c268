/* meshio.c: the format table, the streamed input (mio_*, mesh_fmt.h) and the one
 * check every reader ends with (formats in meshio.h; each format in its own file:
 * mesh_ply.c, mesh_off.c, mesh_obj.c; welding and survey in mesh_clean.c).
 *
 * The common check (meshio_finish):
 *   1. at least one vertex and one face;
 *   2. no face repeats a vertex;
 *   3. edge pass: the 3 nf half-edges (a -> b of face t) are bucketed by the smaller
 *      end point (counting sort, O(nv + nf)) and each small bucket is sorted by the
 *      other end; an undirected edge must carry at most two half-edges, and two of
 *      them must run in opposite directions (consistent orientation);
 *   4. mesh_need_rings.
 * Input is never read whole: mio_in keeps a window of at most about 2 MIO_MAXLINE
 * bytes, reads at most its limit, and tells the readers the size of a regular
 * file, so that counts in a header are checked against what the file can hold
 * before anything is allocated.  Numbers go through num.h (mio_real, mio_int).    */
#include "meshio.h"

#include "hx.h"
#include "mesh_fmt.h"
#include "num.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- streamed input ---------------------------------------------------------------- */

#define MIO_CHUNK ((size_t) 1 << 16)

/* Keep the error (reported by the caller); every caller stops reading after it. */
static void mio_fail(mio_in *in, int code) { in->rc = code; }

int mio_open(mio_in *in, const char *path)
{
    memset(in, 0, sizeof *in);
    in->path = path;
    in->size = -1;
    in->limit = MIO_DEFAULT_LIMIT;
    const char *lim = getenv("HX_MESH_MAX_BYTES");
    long lv;
    char what[1100];
    snprintf(what, sizeof what, "%s: HX_MESH_MAX_BYTES (environment)", path);
    if (lim && num_long(what, lim, 1, LONG_MAX, &lv))
        return HX_EINVAL;
    if (lim)
        in->limit = (unsigned long long) lv;
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        HX_ERROR(HX_EIO, "cannot open %s: %s", path, strerror(errno));
    /* fstat of an open descriptor cannot fail here; if it did, st_mode 0 would make
     * the file a stream of unknown size, still read within the limit.           */
    struct stat st = {0};
    (void) fstat(fd, &st);
    if (S_ISDIR(st.st_mode)) {
        close(fd);
        HX_ERROR(HX_EIO, "cannot read %s: %s", path, strerror(EISDIR));
    }
    if (S_ISREG(st.st_mode)) {
        in->size = (long long) st.st_size;
        if ((unsigned long long) st.st_size > in->limit) {
            close(fd);
            HX_ERROR(HX_EINVAL, "%s: %lld bytes, more than the limit of %llu bytes for a mesh file "
                     "(HX_MESH_MAX_BYTES)", path, in->size, in->limit);
        }
    }
    in->cap = MIO_CHUNK + 1;
    snprintf(what, sizeof what, "the read buffer of %s", path);
    in->buf = hx_alloc(in->cap, 1, what);
    if (!in->buf) {
        close(fd);
        return HX_ENOMEM;
    }
    in->fp = hx_fault("alloc") ? NULL : fdopen(fd, "rb");   /* the FILE is memory too */
    if (!in->fp) {
        close(fd);
        free(in->buf);
        HX_ERROR(HX_ENOMEM, "out of memory reading %s", path);
    }
    setvbuf(in->fp, NULL, _IONBF, 0);
    return HX_OK;
}

void mio_close(mio_in *in)   /* after a successful mio_open */
{
    fclose(in->fp);
    free(in->buf);
    in->fp = NULL;
    in->buf = NULL;
}

/* At least want bytes in the window, or the end of the file. */
static void mio_fill(mio_in *in, size_t want)
{
    while (!in->rc && !in->eof && in->len - in->pos < want) {
        if (in->pos > 0) {
            memmove(in->buf, in->buf + in->pos, in->len - in->pos);
            in->base += in->pos;
            in->len -= in->pos;
            in->pos = 0;
        }
        /* want <= MIO_MAXLINE + 1 (a line is refused beyond MIO_MAXLINE, binary
         * reads ask for at most 64 bytes) and len < want here, so the window grows
         * only while cap - 1 < MIO_MAXLINE + MIO_CHUNK: it stays below
         * 2 (MIO_MAXLINE + MIO_CHUNK) bytes whatever the input.                  */
        if (in->cap - 1 - in->len < MIO_CHUNK) {
            size_t nc = 2 * (in->cap - 1) + 1;
            char what[1100];
            snprintf(what, sizeof what, "the read buffer of %s", in->path);
            unsigned char *nb = hx_realloc(in->buf, nc, 1, what);
            if (!nb) {
                mio_fail(in, HX_ENOMEM);
                return;
            }
            in->buf = nb;
            in->cap = nc;
        }
        unsigned long long got = in->base + in->len;
        if (got > in->limit) {
            HX_REPORT(HX_EINVAL, "%s: more than %llu bytes, the limit for a mesh file "
                      "(HX_MESH_MAX_BYTES); an endless stream?", in->path, in->limit);
            mio_fail(in, HX_EINVAL);
            return;
        }
        size_t room = in->cap - 1 - in->len;
        if ((unsigned long long) room > in->limit + 1 - got)
            room = (size_t) (in->limit + 1 - got);
        size_t n = fread(in->buf + in->len, 1, room, in->fp);
        if (n == 0) {
            if (ferror(in->fp)) {
                HX_REPORT(HX_EIO, "cannot read %s: %s", in->path, strerror(errno));
                mio_fail(in, HX_EIO);
                return;
            }
            in->eof = 1;
        }
        in->len += n;
    }
}

char *mio_line(mio_in *in, size_t *n)
{
    char where[1100];
    *n = 0;
    for (;;) {
        if (in->rc)
            return NULL;
        unsigned char *s = in->buf + in->pos;
        size_t avail = in->len - in->pos;
        unsigned char *nl = memchr(s + in->scan, '\n', avail - in->scan);
        size_t end = nl ? (size_t) (nl - s) : avail;
        if (in->text && memchr(s + in->scan, '\0', end - in->scan)) {
            HX_REPORT(HX_EINVAL, "%s: not a text file (a NUL byte in line %ld)",
                      mio_loc(where, sizeof where, in->path, in->line + 1), in->line + 1);
            mio_fail(in, HX_EINVAL);
            return NULL;
        }
        if (end > MIO_MAXLINE) {
            HX_REPORT(HX_EINVAL, "%s: line longer than %zu bytes",
                      mio_loc(where, sizeof where, in->path, in->line + 1), MIO_MAXLINE);
            mio_fail(in, HX_EINVAL);
            return NULL;
        }
        if (nl || in->eof) {
            if (!nl && avail == 0)
                return NULL;
            in->pos += end + (nl ? 1 : 0);
            in->nl = nl != NULL;
            in->scan = 0;
            in->line++;
            if (end > 0 && s[end - 1] == '\r')
                end--;
            s[end] = '\0';   /* the window always keeps one spare byte */
            *n = end;
            return (char *) s;
        }
        in->scan = end;
        mio_fill(in, avail + 1);
    }
}

char *mio_token(mio_in *in)
{
    for (;;) {
        char *c = in->cur;
        while (c && *c && isspace((unsigned char) *c))
            c++;
        if (c && *c) {
            char *t = c;
            while (*c && !isspace((unsigned char) *c))
                c++;
            if (*c)
                *c++ = '\0';
            in->cur = c;
            in->tok_line = in->line;
            return t;
        }
        size_t n;
        in->cur = mio_line(in, &n);
        if (!in->cur)
            return NULL;
    }
}

const unsigned char *mio_peek(mio_in *in, size_t n)
{
    mio_fill(in, n);
    return in->len - in->pos >= n ? in->buf + in->pos : NULL;
}

const unsigned char *mio_bytes(mio_in *in, size_t n)
{
    const unsigned char *p = mio_peek(in, n);
    if (p)
        in->pos += n;
    return p;
}

int mio_at_end(mio_in *in)
{
    mio_fill(in, 1);
    return in->len == in->pos;
}

unsigned long long mio_offset(const mio_in *in) { return in->base + in->pos; }

long long mio_left(const mio_in *in)
{
    return in->size < 0 ? -1 : in->size - (long long) mio_offset(in);
}

/* ---- numbers (num.h) ---------------------------------------------------------------- */

/* [+-] (digits [. [digits]] | . digits) [e [+-] digits]: the literal num.h reads. */
static int is_decimal(const char *t)
{
    const char *c = t + (*t == '+' || *t == '-');
    int digits = 0;
    while (isdigit((unsigned char) *c))
        c++, digits++;
    if (*c == '.')
        for (c++; isdigit((unsigned char) *c); c++)
            digits++;
    if (!digits)
        return 0;
    if (*c == 'e' || *c == 'E') {
        c++;
        c += *c == '+' || *c == '-';
        if (!isdigit((unsigned char) *c))
            return 0;
        while (isdigit((unsigned char) *c))
            c++;
    }
    return *c == '\0';
}

int mio_real(const char *tok, double *v)
{
    if (num_double_q(tok, -HUGE_VAL, HUGE_VAL, v) == 0)
        return MIO_OK;
    const char *c = tok + (*tok == '+' || *tok == '-');
    if (strncasecmp(c, "nan", 3) == 0 || strncasecmp(c, "inf", 3) == 0)
        return MIO_NONFINITE;
    return is_decimal(tok) ? MIO_RANGE : MIO_NOT;
}

int mio_real_nf(const char *tok, double *v)
{
    int r = mio_real(tok, v);
    if (r != MIO_NONFINITE)
        return r;
    const char *c = tok + (*tok == '+' || *tok == '-');
    if (strcasecmp(c, "nan") == 0)
        *v = (double) NAN;
    else if (strcasecmp(c, "inf") == 0 || strcasecmp(c, "infinity") == 0)
        *v = *tok == '-' ? -HUGE_VAL : HUGE_VAL;
    else
        return MIO_NOT;
    return MIO_OK;
}

int mio_int(const char *tok, long lo, long hi, long *v)
{
    if (num_long_q(tok, lo, hi, v) == 0)
        return MIO_OK;
    const char *c = tok + (*tok == '+' || *tok == '-');
    if (!*c)
        return MIO_NOT;
    for (; *c; c++)
        if (!isdigit((unsigned char) *c))
            return MIO_NOT;
    return MIO_RANGE;
}

const char *mio_why(int code)
{
    switch (code) {
    case MIO_NONFINITE: return "is not finite";
    case MIO_RANGE: return "is out of range";
    default: return "is not a number";
    }
}

int mio_grow(void **p, size_t *cap, size_t need, size_t max, size_t el, const char *what)
{
    if (need <= *cap)
        return HX_OK;
    size_t c = *cap ? *cap : 1024;
    while (c < need)
        c = c > ((size_t) -1) / 4 ? need : 2 * c;
    if (c > max)
        c = max > need ? max : need;
    void *q = hx_realloc(*p, c, el, what);   /* reports "out of memory: WHAT needs ..." */
    if (!q)
        return HX_ENOMEM;
    *p = q;
    *cap = c;
    return HX_OK;
}

const char *mio_loc(char *buf, size_t size, const char *path, long line)
{
    if (line > 0)
        snprintf(buf, size, "%s:%ld", path, line);
    else
        snprintf(buf, size, "%s", path);
    return buf;
}
#define LOC(line) mio_loc(where, sizeof where, path, (line))

/* ---- the common check ------------------------------------------------------------- */

int meshio_too_large(size_t nv, size_t nf)
{
    return nv > (size_t) INT_MAX || nf > (size_t) INT_MAX / 3;
}

typedef struct {
    int lo, hi;   /* end points, lo < hi */
    int face;
    int fwd;      /* 1 when the face runs lo -> hi */
} hedge;

static int hedge_cmp(const void *pa, const void *pb)
{
    const hedge *a = pa, *b = pb;
    if (a->hi != b->hi)
        return a->hi < b->hi ? -1 : 1;
    return (a->face > b->face) - (a->face < b->face);
}

/* The half-edges of m bucketed by their smaller end: bucket v is h[off[v] .. off[v+1]). */
static int bucket_edges(const mesh *m, int **offp, hedge **hp)
{
    size_t nv = m->nv, nf = m->nf;
    int *off = hx_calloc(nv + 1, sizeof(int), "edge buckets");
    int *cur = hx_alloc(nv, sizeof(int), "edge buckets");
    hedge *h = hx_alloc(3 * nf, sizeof(hedge), "half-edges");
    if (!off || !cur || !h) {
        free(off);
        free(cur);
        free(h);
        return HX_ENOMEM;
    }
    for (size_t t = 0; t < nf; t++)
        for (int c = 0; c < 3; c++) {
            int a = m->f[3 * t + (size_t) c], b = m->f[3 * t + (size_t) (c + 1) % 3];
            off[(a < b ? a : b) + 1]++;
        }
    for (size_t i = 0; i < nv; i++)
        off[i + 1] += off[i];
    memcpy(cur, off, nv * sizeof(int));
    for (size_t t = 0; t < nf; t++)
        for (int c = 0; c < 3; c++) {
            int a = m->f[3 * t + (size_t) c], b = m->f[3 * t + (size_t) (c + 1) % 3];
            hedge e = {a < b ? a : b, a < b ? b : a, (int) t, a < b};
            h[cur[e.lo]++] = e;
        }
    free(cur);
    *offp = off;
    *hp = h;
    return HX_OK;
}

int meshio_check_faces(const char *path, const mesh *m, const int *fline, const int *vmap,
                       const int *fmap)
{
    char where[1100];
    size_t nv = m->nv, nf = m->nf;
    const char *pre = vmap ? "after welding duplicate vertices, " : "";
    const char *post = vmap ? " (vertex and face numbers of the input; 'eval --no-weld' keeps "
                              "duplicates apart)" : "";
#define VIN(v) (vmap ? vmap[v] : (v))
#define FIN(t) (fmap ? fmap[t] : (t))
    for (size_t t = 0; t < nf; t++) {
        const int *ft = m->f + 3 * t;
        if (ft[0] == ft[1] || ft[1] == ft[2] || ft[0] == ft[2])
            HX_ERROR(HX_EINVAL, "%s: face %zu repeats a vertex (%d %d %d)",
                     LOC(fline ? fline[t] : 0), t, ft[0], ft[1], ft[2]);
    }
    int *off;
    hedge *h;
    if (bucket_edges(m, &off, &h))
        return HX_ENOMEM;   /* reported by hx_alloc */

    /* Sort each bucket by the other end point and inspect runs of one edge. */
    int rc = HX_OK;
    for (size_t v = 0; v < nv && !rc; v++) {
        hedge *bk = h + off[v];
        size_t len = (size_t) (off[v + 1] - off[v]);
        qsort(bk, len, sizeof *bk, hedge_cmp);
        for (size_t s = 0; s < len && !rc;) {
            size_t e = s + 1;
            while (e < len && bk[e].hi == bk[s].hi)
                e++;
            const hedge *x = bk + s;
            if (e - s > 2) {
                HX_REPORT(HX_EINVAL,
                          "%s: %sedge %d-%d is shared by %zu faces (%d, %d, %d%s); only manifold "
                          "meshes are supported%s", LOC(fline ? fline[x[2].face] : 0), pre,
                          VIN(x->lo), VIN(x->hi), e - s, FIN(x[0].face), FIN(x[1].face),
                          FIN(x[2].face), e - s > 3 ? ", ..." : "", post);
                rc = HX_EINVAL;
            } else if (e - s == 2 && x[0].fwd == x[1].fwd) {
                int a = x->fwd ? x->lo : x->hi, b = x->fwd ? x->hi : x->lo;
                HX_REPORT(HX_EINVAL,
                          "%s: %sfaces %d and %d both use edge %d->%d in the same direction "
                          "(inconsistent orientation)%s", LOC(fline ? fline[x[1].face] : 0), pre,
                          FIN(x[0].face), FIN(x[1].face), VIN(a), VIN(b), post);
                rc = HX_EINVAL;
            }
            s = e;
        }
    }
#undef VIN
#undef FIN
    free(off);
    free(h);
    return rc;
}

int meshio_finish(const char *path, double *x, size_t nv, int *f, size_t nf, const int *fline,
                  mesh **out)
{
    mesh *m = hx_calloc(1, sizeof *m, "a mesh");
    if (!m) {
        free(x);
        free(f);
        return HX_ENOMEM;
    }
    m->x = x;
    m->f = f;
    m->nv = nv;
    m->nf = nf;
    int rc;
    if (nv == 0 || nf == 0) {
        HX_REPORT(HX_EINVAL, "%s: empty mesh (%zu vertices, %zu faces)", path, nv, nf);
        rc = HX_EINVAL;
    } else if ((rc = meshio_check_faces(path, m, fline, NULL, NULL)) == HX_OK) {
        rc = mesh_need_rings(m);   /* only HX_ENOMEM is left after the checks above */
    }
    if (rc) {
        mesh_free(m);
        return rc;
    }
    *out = m;
    return HX_OK;
}

/* ---- reading: the format table ------------------------------------------------------ */

static const meshio_format formats[] = {
    {".ply", "PLY", 0, meshio_read_ply},
    {".off", "OFF", 1, meshio_read_off},
    {".obj", "OBJ", 1, meshio_read_obj},
};
#define NFORMATS ((int) (sizeof formats / sizeof formats[0]))

static const meshio_format *format_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(slash ? slash : path, '.');
    for (int k = 0; dot && k < NFORMATS; k++)
        if (strcasecmp(dot, formats[k].ext) == 0)
            return formats + k;
    return NULL;
}

int meshio_read_vprops(const char *path, mesh **out, int nnames, const char *const *names,
                       double **vals)
{
    *out = NULL;
    for (int k = 0; k < nnames; k++)
        vals[k] = NULL;
    const meshio_format *fmt = format_of(path);
    if (!fmt) {
        const char *slash = strrchr(path, '/');
        const char *dot = strrchr(slash ? slash : path, '.');
        char list[64] = "";
        for (int k = 0; k < NFORMATS; k++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", k ? " " : "",
                     formats[k].ext);
        HX_ERROR(HX_EINVAL, "%s: unknown mesh format '%s'; supported: %s", path,
                 dot ? dot : "(no extension)", list);
    }
    mio_in in;
    int rc = mio_open(&in, path);
    if (rc)
        return rc;
    in.text = fmt->text;
    if (mio_at_end(&in)) {
        rc = in.rc;
        if (!rc)
            HX_REPORT(HX_EINVAL, "%s: empty file", path);
        rc = rc ? rc : HX_EINVAL;
    } else {
        rc = fmt->read(&in, out, nnames, names, vals);
    }
    mio_close(&in);
    if (rc) {
        *out = NULL;
        for (int k = 0; k < nnames; k++) {
            free(vals[k]);
            vals[k] = NULL;
        }
    }
    return rc;
}

int meshio_read(const char *path, mesh **out)
{
    return meshio_read_vprops(path, out, 0, NULL, NULL);
}
