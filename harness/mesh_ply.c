/* mesh_ply.c: PLY reading and writing (Greg Turk, "The PLY polygon file format",
 * 1994; meshio.h says what is accepted).
 *
 * The magic "ply" is checked on the first four bytes, then the header is read line
 * by line (any line length up to MIO_MAXLINE, any number of elements and
 * properties, at most PLY_MAXHEADER bytes in all); the data the header promises
 * is checked against the file's size before anything is allocated (a regular
 * file), or the arrays grow as items arrive (a stream).  Binary values are
 * assembled byte by byte in the file's byte order, so the code does not depend
 * on the host's endianness; ascii values go through num.h (mio_real, mio_int).   */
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

#define PLY_MAXHEADER ((unsigned long long) 16 << 20)
#define LOC(line) mio_loc(where, sizeof where, path, (line))

enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 };
static const int t_size[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};
static const char *const t_names[] = {"?", "char", "uchar", "short", "ushort", "int", "uint",
                                      "float", "double"};
static const long t_lo[] = {0, -128, 0, -32768, 0, -2147483647L - 1, 0, 0, 0};
static const long t_hi[] = {0, 127, 255, 32767, 65535, 2147483647L, 4294967295L, 0, 0};

static int ply_type(const char *name)
{
    static const struct {
        const char *name;
        int type;
    } tab[] = {{"char", T_I8},     {"int8", T_I8},     {"uchar", T_U8},  {"uint8", T_U8},
               {"short", T_I16},   {"int16", T_I16},   {"ushort", T_U16}, {"uint16", T_U16},
               {"int", T_I32},     {"int32", T_I32},   {"uint", T_U32},  {"uint32", T_U32},
               {"float", T_F32},   {"float32", T_F32}, {"double", T_F64}, {"float64", T_F64},
               {NULL, T_NONE}};
    for (int k = 0; tab[k].name; k++)
        if (strcmp(tab[k].name, name) == 0)
            return tab[k].type;
    return T_NONE;
}

enum { PLY_ASCII, PLY_LE, PLY_BE };

typedef struct {
    char *name;
    int type;         /* item type of a list */
    int list;
    int count_type;
} ply_prop;

typedef struct {
    char *name;
    size_t count;
    int nprop;
    size_t cprop;
    ply_prop *prop;
} ply_elem;

typedef struct {
    int format;       /* PLY_*, or -1 before the format line */
    int nelem;
    size_t celem;
    ply_elem *elem;
} ply_header;

static void header_free(ply_header *hd)
{
    for (int e = 0; e < hd->nelem; e++) {
        for (int p = 0; p < hd->elem[e].nprop; p++)
            free(hd->elem[e].prop[p].name);
        free(hd->elem[e].prop);
        free(hd->elem[e].name);
    }
    free(hd->elem);
    memset(hd, 0, sizeof *hd);
}

/* ---- header ------------------------------------------------------------------------- */

static int add_element(const char *path, long ln, ply_header *hd, char **w, int nw)
{
    char where[1100];
    if (nw != 3)
        HX_ERROR(HX_EINVAL, "%s: expected 'element NAME COUNT'", LOC(ln));
    long c;
    int r = mio_int(w[2], 0, LONG_MAX, &c);
    if (r)
        HX_ERROR(HX_EINVAL, "%s: element %s: count '%s' %s (want an integer >= 0)", LOC(ln), w[1],
                 w[2], mio_why(r));
    if (mio_grow((void **) &hd->elem, &hd->celem, (size_t) hd->nelem + 1, INT_MAX, sizeof *hd->elem,
                 "PLY elements"))
        return HX_ENOMEM;
    ply_elem *el = hd->elem + hd->nelem;
    memset(el, 0, sizeof *el);
    if (!(el->name = hx_strdup(w[1], "a PLY element name")))
        return HX_ENOMEM;
    hd->nelem++;
    el->count = (size_t) c;
    return HX_OK;
}

static int add_property(const char *path, long ln, ply_header *hd, char **w, int nw)
{
    char where[1100];
    if (hd->nelem == 0)
        HX_ERROR(HX_EINVAL, "%s: property before any element", LOC(ln));
    ply_elem *el = hd->elem + hd->nelem - 1;
    int list = nw >= 2 && strcmp(w[1], "list") == 0;
    if (nw != (list ? 5 : 3))
        HX_ERROR(HX_EINVAL, "%s: expected 'property TYPE NAME' or 'property list CTYPE TYPE NAME'",
                 LOC(ln));
    ply_prop p = {NULL, ply_type(w[list ? 3 : 1]), list, list ? ply_type(w[2]) : T_NONE};
    if (p.type == T_NONE || (list && p.count_type == T_NONE))
        HX_ERROR(HX_EINVAL, "%s: unknown property type '%s'", LOC(ln),
                 p.type == T_NONE ? w[list ? 3 : 1] : w[2]);
    if (list && (p.count_type == T_F32 || p.count_type == T_F64))
        HX_ERROR(HX_EINVAL, "%s: list count type '%s' is not an integer type", LOC(ln), w[2]);
    if (mio_grow((void **) &el->prop, &el->cprop, (size_t) el->nprop + 1, INT_MAX, sizeof p,
                 "PLY properties"))
        return HX_ENOMEM;
    if (!(p.name = hx_strdup(w[list ? 4 : 2], "a PLY property name")))
        return HX_ENOMEM;
    el->prop[el->nprop++] = p;
    return HX_OK;
}

static int format_line(const char *path, long ln, ply_header *hd, char **w, int nw)
{
    char where[1100];
    if (nw != 3 || hd->format >= 0)
        HX_ERROR(HX_EINVAL, "%s: bad format line", LOC(ln));
    static const char *const names[] = {"ascii", "binary_little_endian", "binary_big_endian"};
    for (int k = 0; k < 3; k++)
        if (strcmp(w[1], names[k]) == 0) {
            hd->format = k;
            return HX_OK;
        }
    HX_ERROR(HX_EINVAL, "%s: unknown PLY format '%s'; valid: ascii, binary_little_endian, "
             "binary_big_endian", LOC(ln), w[1]);
}

/* The header lines after "ply" up to end_header (*done = 1). */
static int header_line(const char *path, long ln, char *line, ply_header *hd, int *done)
{
    char where[1100], *save = NULL, *w[6] = {NULL};
    int nw = 0;
    for (char *tok = strtok_r(line, " \t\r", &save); tok; tok = strtok_r(NULL, " \t\r", &save))
        if (nw < 6)
            w[nw++] = tok;
        else
            nw++;
    if (nw == 0 || strcmp(w[0], "comment") == 0 || strcmp(w[0], "obj_info") == 0)
        return HX_OK;
    if (strcmp(w[0], "format") == 0)
        return format_line(path, ln, hd, w, nw);
    if (strcmp(w[0], "element") == 0)
        return add_element(path, ln, hd, w, nw);
    if (strcmp(w[0], "property") == 0)
        return add_property(path, ln, hd, w, nw);
    if (strcmp(w[0], "end_header") == 0) {
        if (hd->format < 0)
            HX_ERROR(HX_EINVAL, "%s: no format line before end_header", path);
        *done = 1;
        return HX_OK;
    }
    HX_ERROR(HX_EINVAL, "%s: unknown header keyword '%s'", LOC(ln), w[0]);
}

static int parse_header(mio_in *in, ply_header *hd)
{
    const char *path = in->path;
    memset(hd, 0, sizeof *hd);
    hd->format = -1;
    const unsigned char *magic = mio_peek(in, 4);
    if (!magic || memcmp(magic, "ply", 3) != 0 || (magic[3] != '\n' && magic[3] != '\r'))
        HX_ERROR(HX_EINVAL, "%s: not a PLY file (the first line is not 'ply')", path);
    in->text = 1;
    size_t n;
    char *line = mio_line(in, &n);   /* NULL: a NUL byte in "ply\r...", reported */
    if (!line)
        return in->rc;
    if (strcmp(line, "ply") != 0)
        HX_ERROR(HX_EINVAL, "%s: not a PLY file (the first line is not 'ply')", path);
    for (int done = 0; !done;) {
        if (mio_offset(in) > PLY_MAXHEADER)
            HX_ERROR(HX_EINVAL, "%s: no end_header in the first %llu bytes", path, PLY_MAXHEADER);
        if (!(line = mio_line(in, &n)) || !in->nl) {   /* end_header's line ends in '\n' too */
            if (in->rc)
                return in->rc;
            HX_ERROR(HX_EINVAL, "%s: no end_header line (truncated, or not a PLY file)", path);
        }
        int rc = header_line(path, in->line, line, hd, &done);
        if (rc)
            return rc;
    }
    in->text = 0;
    return HX_OK;
}

/* ---- values ------------------------------------------------------------------------- */

enum { GET_OK, GET_EOF, GET_BAD };

typedef struct {
    mio_in *in;
    int format;
    const char *tok;   /* ascii: the last token */
    int why;           /* ascii: mio_real / mio_int code of a bad token */
} ply_in;

static double decode(const unsigned char *p, int t, int big)
{
    size_t n = (size_t) t_size[t];
    uint64_t bits = 0;
    for (size_t k = 0; k < n; k++)
        bits = bits << 8 | p[big ? k : n - 1 - k];
    switch (t) {
    case T_I8:
    case T_I16:
    case T_I32: {
        int64_t sv = (int64_t) bits;
        if (bits >> (8 * n - 1))
            sv -= (int64_t) 1 << (8 * n);
        return (double) sv;
    }
    case T_F32: {
        uint32_t u = (uint32_t) bits;
        float fl;
        memcpy(&fl, &u, sizeof fl);
        return (double) fl;
    }
    case T_F64: {
        double d;
        memcpy(&d, &bits, sizeof d);
        return d;
    }
    default:
        return (double) bits;
    }
}

/* One value of type t as a double. */
static int ply_get(ply_in *pi, int t, double *v)
{
    if (pi->format != PLY_ASCII) {
        const unsigned char *p = mio_bytes(pi->in, (size_t) t_size[t]);
        if (!p)
            return GET_EOF;
        *v = decode(p, t, pi->format == PLY_BE);
        return GET_OK;
    }
    pi->tok = mio_token(pi->in);
    if (!pi->tok)
        return GET_EOF;
    long l;
    /* nan and inf are values (eval writes NaN where a method is undefined); a
     * non-finite coordinate is refused by the caller.                            */
    pi->why = t == T_F32 || t == T_F64 ? mio_real_nf(pi->tok, v) : mio_int(pi->tok, t_lo[t], t_hi[t], &l);
    if (pi->why)
        return GET_BAD;
    if (t != T_F32 && t != T_F64)
        *v = (double) l;
    return GET_OK;
}

static int ply_fail(const char *path, const ply_in *pi, int r, const ply_elem *el, size_t i,
                    const char *what, int t)
{
    char where[1100];
    if (pi->in->rc)
        return pi->in->rc;
    if (r == GET_EOF)
        HX_ERROR(HX_EINVAL, "%s: truncated: the data ends in element '%s' item %zu of %zu",
                 path, el->name, i, el->count);
    /* GET_BAD: a token that is not a value, so ascii (binary bytes are always one) */
    int real = t == T_F32 || t == T_F64;
    HX_ERROR(HX_EINVAL, "%s: element '%s' item %zu: %s '%s' %s (want a %s%s)",
             LOC(pi->in->tok_line), el->name, i, what, pi->tok, mio_why(pi->why), t_names[t],
             real && pi->why == MIO_RANGE ? ": no overflow, and no non-zero magnitude below 2.2e-308"
             : !real && pi->why == MIO_RANGE ? " in its range" : "");
}

/* ---- the body ----------------------------------------------------------------------- */

/* Roles of vertex properties. */
enum { R_SKIP = -4, R_X = -3, R_Y = -2, R_Z = -1 };

typedef struct {
    const char *path;
    ply_header hd;
    ply_in pi;
    int ve, fe, fp;           /* vertex element, face element, its index list */
    int *role;                /* per vertex property */
    size_t nv, nf;
    double *x;
    int *f, *fline;
    size_t cx, cf, cl, *cval;
    int nnames;
    double **vals;
} ply_ctx;

/* Vertex and face elements, the roles of the vertex properties. */
static int find_elements(ply_ctx *c, const char *const *names)
{
    const char *path = c->path;
    ply_header *hd = &c->hd;
    c->ve = c->fe = c->fp = -1;
    for (int e = 0; e < hd->nelem; e++) {
        if (strcmp(hd->elem[e].name, "vertex") == 0 && c->ve < 0)
            c->ve = e;
        if (strcmp(hd->elem[e].name, "face") == 0 && c->fe < 0)
            c->fe = e;
    }
    if (c->ve < 0)
        HX_ERROR(HX_EINVAL, "%s: no 'vertex' element", path);
    const ply_elem *vel = hd->elem + c->ve;
    c->role = hx_alloc((size_t) vel->nprop, sizeof(int), "PLY roles");
    if (!c->role)
        return HX_ENOMEM;
    int have[3] = {0, 0, 0};
    for (int p = 0; p < vel->nprop; p++) {
        const ply_prop *pp = vel->prop + p;
        c->role[p] = R_SKIP;
        if (pp->list)
            continue;
        if (strcmp(pp->name, "x") == 0 || strcmp(pp->name, "y") == 0 || strcmp(pp->name, "z") == 0) {
            int k = pp->name[0] - 'x';
            if (!have[k])
                c->role[p] = R_X + k;
            have[k] = 1;
            continue;
        }
        for (int k = 0; k < c->nnames && c->role[p] == R_SKIP; k++) {
            int dup = 0;   /* the first of duplicate names wins */
            for (int q = 0; q < p; q++)
                dup |= c->role[q] == k;
            if (strcmp(pp->name, names[k]) == 0 && !dup)
                c->role[p] = k;
        }
    }
    if (!have[0] || !have[1] || !have[2])
        HX_ERROR(HX_EINVAL, "%s: the vertex element lacks a scalar property %s", path,
                 !have[0] ? "x" : !have[1] ? "y" : "z");
    for (int p = 0; c->fe >= 0 && p < hd->elem[c->fe].nprop; p++) {
        const char *nm = hd->elem[c->fe].prop[p].name;
        if ((strcmp(nm, "vertex_indices") == 0 || strcmp(nm, "vertex_index") == 0) && c->fp < 0)
            c->fp = p;
    }
    if (c->fe < 0 || c->fp < 0 || hd->elem[c->fe].count == 0)
        HX_ERROR(HX_EINVAL, "%s: empty mesh: no faces (%s)", path,
                 c->fe < 0 ? "no 'face' element" : c->fp < 0 ? "the face element has no list vertex_indices"
                                                              : "face count 0");
    const ply_prop *fpp = hd->elem[c->fe].prop + c->fp;
    if (!fpp->list || fpp->type == T_F32 || fpp->type == T_F64)
        HX_ERROR(HX_EINVAL, "%s: face property %s must be a list of integers", path, fpp->name);
    return HX_OK;
}

/* The header's counts against the file's size and the index range; first arrays. */
static int plan_body(ply_ctx *c, mio_in *in)
{
    const char *path = c->path;
    const ply_header *hd = &c->hd;
    double need = 0.0;   /* the least number of data bytes the counts imply */
    for (int e = 0; e < hd->nelem; e++) {
        double item = 0.0;
        for (int p = 0; p < hd->elem[e].nprop; p++) {
            const ply_prop *pp = hd->elem[e].prop + p;
            item += hd->format == PLY_ASCII ? 2.0 : (double) t_size[pp->list ? pp->count_type : pp->type];
        }
        need += item * (double) hd->elem[e].count;
    }
    long long left = mio_left(in);
    if (left >= 0 && need > (double) left + (hd->format == PLY_ASCII ? 1.0 : 0.0))
        HX_ERROR(HX_EINVAL, "%s: truncated: the header's element counts need at least %.0f bytes "
                 "of data, the file has %lld", path, need, left);
    c->nv = hd->elem[c->ve].count;
    c->nf = hd->elem[c->fe].count;
    if (meshio_too_large(c->nv, c->nf))
        HX_ERROR(HX_EINVAL, "%s: mesh too large (%zu vertices, %zu faces)", path, c->nv, c->nf);
    /* Known size: the counts fit the file, allocate them; a stream: grow. */
    size_t v0 = left >= 0 ? c->nv : c->nv < 65536 ? c->nv : 65536;
    size_t f0 = left >= 0 ? c->nf : c->nf < 65536 ? c->nf : 65536;
    c->cval = hx_calloc((size_t) c->nnames + 1, sizeof *c->cval, "PLY property capacities");
    if (!c->cval || mio_grow((void **) &c->x, &c->cx, 3 * v0, 3 * c->nv, sizeof *c->x, "vertex positions") ||
        mio_grow((void **) &c->f, &c->cf, 3 * f0, 3 * c->nf, sizeof *c->f, "faces") ||
        (hd->format == PLY_ASCII &&
         mio_grow((void **) &c->fline, &c->cl, f0, c->nf, sizeof *c->fline, "face lines")))
        return HX_ENOMEM;
    for (int k = 0; k < c->nnames; k++) {
        int found = 0;
        for (int p = 0; p < hd->elem[c->ve].nprop; p++)
            found |= c->role[p] == k;
        if (found && mio_grow((void **) &c->vals[k], &c->cval[k], v0, c->nv, sizeof(double), "vertex property"))
            return HX_ENOMEM;
    }
    return HX_OK;
}

/* Room for vertex i or face i in the arrays of a stream. */
static int room_for(ply_ctx *c, int e, size_t i)
{
    if (e == c->ve) {
        if (mio_grow((void **) &c->x, &c->cx, 3 * (i + 1), 3 * c->nv, sizeof *c->x, "vertex positions"))
            return HX_ENOMEM;
        for (int k = 0; k < c->nnames; k++)
            if (c->vals[k] && mio_grow((void **) &c->vals[k], &c->cval[k], i + 1, c->nv, sizeof(double),
                                       "vertex property"))
                return HX_ENOMEM;
    } else if (e == c->fe) {
        if (mio_grow((void **) &c->f, &c->cf, 3 * (i + 1), 3 * c->nf, sizeof *c->f, "faces") ||
            (c->fline && mio_grow((void **) &c->fline, &c->cl, i + 1, c->nf, sizeof *c->fline, "face lines")))
            return HX_ENOMEM;
    }
    return HX_OK;
}

/* The vertex list of face i: three indices in range. */
static int read_face(ply_ctx *c, const ply_elem *el, const ply_prop *pp, size_t i, double cnt)
{
    char where[1100];
    const char *path = c->path;
    int ascii = c->hd.format == PLY_ASCII;
    if (c->fline)
        c->fline[i] = (int) c->pi.in->tok_line;
    if (cnt != 3)
        HX_ERROR(HX_EINVAL, "%s: face %zu has %.0f vertices; only triangles are supported",
                 LOC(ascii ? c->pi.in->tok_line : 0), i, cnt);
    for (int k = 0; k < 3; k++) {
        double v;
        int r = ply_get(&c->pi, pp->type, &v);
        if (r)
            return ply_fail(path, &c->pi, r, el, i, "vertex index", pp->type);
        if (!(v >= 0 && v < (double) c->nv))
            HX_ERROR(HX_EINVAL, "%s: face %zu uses vertex %.0f, out of range (the mesh has %zu "
                     "vertices, indices from 0)", LOC(ascii ? c->pi.in->tok_line : 0), i, v, c->nv);
        c->f[3 * i + (size_t) k] = (int) v;
    }
    return HX_OK;
}

/* Item i of element e. */
static int read_item(ply_ctx *c, int e, size_t i)
{
    const ply_elem *el = c->hd.elem + e;
    for (int p = 0; p < el->nprop; p++) {
        const ply_prop *pp = el->prop + p;
        double v;
        int r;
        if (!pp->list) {
            if ((r = ply_get(&c->pi, pp->type, &v)))
                return ply_fail(c->path, &c->pi, r, el, i, pp->name, pp->type);
            if (e == c->ve && c->role[p] >= R_X && c->role[p] <= R_Z)
                c->x[3 * i + (size_t) (c->role[p] - R_X)] = v;
            else if (e == c->ve && c->role[p] >= 0)
                c->vals[c->role[p]][i] = v;
            continue;
        }
        if ((r = ply_get(&c->pi, pp->count_type, &v)))
            return ply_fail(c->path, &c->pi, r, el, i, "list count", pp->count_type);
        if (v < 0) {
            char where[1100];
            const char *path = c->path;
            HX_ERROR(HX_EINVAL, "%s: element '%s' item %zu: negative list count %.0f",
                     LOC(c->hd.format == PLY_ASCII ? c->pi.in->tok_line : 0), el->name, i, v);
        }
        if (e == c->fe && p == c->fp) {
            if ((r = read_face(c, el, pp, i, v)))
                return r;
            continue;
        }
        for (double j = 0; j < v; j++) {
            double skip;
            if ((r = ply_get(&c->pi, pp->type, &skip)))
                return ply_fail(c->path, &c->pi, r, el, i, pp->name, pp->type);
        }
    }
    return HX_OK;
}

static int read_body(ply_ctx *c, mio_in *in)
{
    char where[1100];
    const char *path = c->path;
    int ascii = c->hd.format == PLY_ASCII;
    for (int e = 0; e < c->hd.nelem; e++) {
        const ply_elem *el = c->hd.elem + e;
        if (el->nprop == 0)
            continue; /* records of no bytes: nothing to read, whatever the count */
        for (size_t i = 0; i < el->count; i++) {
            int rc = room_for(c, e, i);
            if (!rc)
                rc = read_item(c, e, i);
            if (rc)
                return rc;
            const double *x = e == c->ve ? c->x + 3 * i : NULL;
            if (x && !(isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2])))
                HX_ERROR(HX_EINVAL, "%s: vertex %zu has a non-finite coordinate (%g %g %g)",
                         LOC(ascii ? in->tok_line : 0), i, x[0], x[1], x[2]);
        }
    }
    const char *extra = ascii ? mio_token(in) : NULL;
    if (in->rc)
        return in->rc;
    if (extra || (!ascii && !mio_at_end(in)))
        HX_ERROR(HX_EINVAL, "%s: unexpected data after the last element, at byte %llu (wrong "
                 "element counts in the header?)", path, mio_offset(in));
    return in->rc;
}

int meshio_read_ply(mio_in *in, mesh **out, int nnames, const char *const *names, double **vals)
{
    ply_ctx c;
    memset(&c, 0, sizeof c);
    c.path = in->path;
    c.nnames = nnames;
    c.vals = vals;
    int rc = parse_header(in, &c.hd);
    if (!rc)
        rc = find_elements(&c, names);
    if (!rc)
        rc = plan_body(&c, in);
    c.pi = (ply_in){in, c.hd.format, NULL, 0};
    if (!rc)
        rc = read_body(&c, in);
    header_free(&c.hd);
    free(c.role);
    free(c.cval);
    if (rc) {
        free(c.x);
        free(c.f);
        free(c.fline);
        return rc;
    }
    rc = meshio_finish(c.path, c.x, c.nv, c.f, c.nf, c.fline, out);
    free(c.fline);
    return rc;
}

/* ---- writing ------------------------------------------------------------------------ */

static unsigned char *put_le(unsigned char *p, uint64_t bits, int n)
{
    for (int k = 0; k < n; k++)
        *p++ = (unsigned char) (bits >> (8 * k));
    return p;
}

static unsigned char *put_f64(unsigned char *p, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    return put_le(p, bits, 8);
}

static unsigned char *put_f32(unsigned char *p, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    return put_le(p, bits, 4);
}

static unsigned char to_uchar(double v)
{
    if (!(v > 0.0))
        return 0;
    return v >= 255.0 ? 255 : (unsigned char) lrint(v);
}

static double prop_at(const meshio_vprop *p, size_t i)
{
    size_t stride = p->stride > 0 ? (size_t) p->stride : 1;
    return p->data[i * stride + (size_t) p->offset];
}

static void put_ascii_body(FILE *fp, const mesh *m, const meshio_vprop *props, int nprops)
{
    for (size_t i = 0; i < m->nv; i++) {
        const double *x = m->x + 3 * i;
        fprintf(fp, "%.17g %.17g %.17g", x[0], x[1], x[2]);
        for (int k = 0; k < nprops; k++) {
            double v = prop_at(props + k, i);
            if (props[k].type == MESHIO_UCHAR)
                fprintf(fp, " %d", (int) to_uchar(v));
            else if (props[k].type == MESHIO_FLOAT)
                fprintf(fp, " %.9g", (double) (float) v);
            else
                fprintf(fp, " %.17g", v);
        }
        fputc('\n', fp);
    }
    for (size_t t = 0; t < m->nf; t++)
        fprintf(fp, "3 %d %d %d\n", m->f[3 * t], m->f[3 * t + 1], m->f[3 * t + 2]);
}

static int put_binary_body(FILE *fp, const mesh *m, const meshio_vprop *props, int nprops)
{
    unsigned char *rec = hx_alloc((size_t) (3 + nprops), 8, "PLY record");
    if (!rec)
        return HX_ENOMEM;
    for (size_t i = 0; i < m->nv; i++) {
        unsigned char *p = rec;
        for (int c = 0; c < 3; c++)
            p = put_f64(p, m->x[3 * i + (size_t) c]);
        for (int k = 0; k < nprops; k++) {
            double v = prop_at(props + k, i);
            if (props[k].type == MESHIO_UCHAR)
                *p++ = to_uchar(v);
            else if (props[k].type == MESHIO_FLOAT)
                p = put_f32(p, (float) v);
            else
                p = put_f64(p, v);
        }
        fwrite(rec, 1, (size_t) (p - rec), fp);
    }
    for (size_t t = 0; t < m->nf; t++) {
        unsigned char face[13], *p = face;
        *p++ = 3;
        for (int c = 0; c < 3; c++)
            p = put_le(p, (uint64_t) (uint32_t) m->f[3 * t + (size_t) c], 4);
        fwrite(face, 1, sizeof face, fp);
    }
    free(rec);
    return HX_OK;
}

int meshio_put_ply(FILE *fp, const char *name, const mesh *m, const meshio_vprop *props,
                   int nprops, int ascii)
{
    for (int k = 0; k < nprops; k++) {
        const char *nm = props[k].name;
        int ok = nm && *nm && props[k].data && props[k].offset >= 0;
        for (const char *c = nm; ok && *c; c++)
            ok = isgraph((unsigned char) *c);
        if (!ok)
            HX_ERROR(HX_EINVAL, "%s: PLY vertex property %d has no valid name or data", name, k);
    }
    fprintf(fp, "ply\nformat %s 1.0\ncomment written by harness (mesh_ply.c)\n",
            ascii ? "ascii" : "binary_little_endian");
    fprintf(fp, "element vertex %zu\nproperty double x\nproperty double y\nproperty double z\n", m->nv);
    for (int k = 0; k < nprops; k++)
        fprintf(fp, "property %s %s\n", props[k].type == MESHIO_UCHAR ? "uchar" : props[k].type == MESHIO_FLOAT ? "float" : "double",
                props[k].name);
    fprintf(fp, "element face %zu\nproperty list uchar int vertex_indices\nend_header\n", m->nf);
    if (ascii) {
        put_ascii_body(fp, m, props, nprops);
        return HX_OK;
    }
    return put_binary_body(fp, m, props, nprops);
}

int meshio_write_ply(const char *path, const mesh *m, const meshio_vprop *props, int nprops,
                     int ascii)
{
    out_file o;
    for (int k = 0; k < nprops; k++)
        if (!props[k].name || !*props[k].name || !props[k].data)
            HX_ERROR(HX_EINVAL, "%s: PLY vertex property %d has no valid name or data", path, k);
    int orc = out_open(&o, path);   /* HX_EIO, HX_EINVAL or HX_ENOMEM, reported */
    if (orc)
        return orc;
    int rc = meshio_put_ply(o.fp, path, m, props, nprops, ascii);
    if (rc) {
        out_abort(&o);
        return rc;
    }
    return out_commit(&o) ? HX_EIO : HX_OK;
}
