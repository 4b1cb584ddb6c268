/* store.c: per-vertex result stores (format in store.h): writing (a mesh record in
 * one call, or streamed in pieces: the same bytes, the hashes running over them as
 * they go), reading with the
 * version, build and hash checks, the per-vertex mesh fields (hop distance to the
 * boundary by mask_hops, one multi-source breadth-first search, O(n); valence; the smallest
 * and largest triangle angle and the longest / shortest edge ratio at each vertex,
 * from its faces), and the cells' timing files.                                   */
#include "store.h"

#include "hx.h"
#include "mask.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifndef HX_BUILD_FLAGS
#define HX_BUILD_FLAGS "unknown"
#endif

static const char store_magic[8] = {'H', 'X', 'S', 'T', 'O', 'R', 'E', '\n'};
static uint64_t build_override;

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}
#define FNV0 14695981039346656037ull

uint64_t store_build_id(void)
{
    if (build_override)
        return build_override;
    char id[1024];
    snprintf(id, sizeof id, "store %u; cc %s; flags %s; double %zu", STORE_VERSION, __VERSION__, HX_BUILD_FLAGS,
             sizeof(double));
    return fnv(FNV0, id, strlen(id));
}

void store_build_id_override(uint64_t id) { build_override = id; }

/* ---- little-endian encoding ------------------------------------------------------- */

static void w_bytes(store_writer *w, const void *p, size_t n)
{
    if (w->err || n == 0)
        return;
    if (fwrite(p, 1, n, w->fp) != n)
        w->err = 1;
    w->hash = fnv(w->hash, p, n);
    w->mhash = fnv(w->mhash, p, n);
}

static void w_u32(store_writer *w, uint32_t v)
{
    unsigned char b[4];
    for (int k = 0; k < 4; k++)
        b[k] = (unsigned char) (v >> (8 * k));
    w_bytes(w, b, 4);
}

static void w_u64(store_writer *w, uint64_t v)
{
    unsigned char b[8];
    for (int k = 0; k < 8; k++)
        b[k] = (unsigned char) (v >> (8 * k));
    w_bytes(w, b, 8);
}

static void w_f64(store_writer *w, double d)
{
    uint64_t v;
    memcpy(&v, &d, 8);
    w_u64(w, v);
}

static void w_str(store_writer *w, const char *s)
{
    w_u32(w, (uint32_t) strlen(s));
    w_bytes(w, s, strlen(s));
}

/* n doubles (or floats: size 4), encoded in chunks. */
static void w_array(store_writer *w, const void *p, size_t n, int size)
{
    unsigned char buf[8192];
    const unsigned char *src = p;
    size_t per = sizeof buf / (size_t) size;
    for (size_t i = 0; i < n; i += per) {
        size_t k = n - i < per ? n - i : per;
        for (size_t j = 0; j < k; j++) {
            uint64_t v = 0;
            if (size == 8) {
                memcpy(&v, src + 8 * (i + j), 8);
            } else {
                uint32_t u;
                memcpy(&u, src + 4 * (i + j), 4);
                v = u;
            }
            for (int b = 0; b < size; b++)
                buf[(size_t) size * j + (size_t) b] = (unsigned char) (v >> (8 * b));
        }
        w_bytes(w, buf, k * (size_t) size);
    }
}

/* Angles in degrees as u16 hundredths (65535: not a number). */
static void w_angles(store_writer *w, const float *a, size_t n)
{
    unsigned char buf[8192];
    for (size_t i = 0; i < n; i += sizeof buf / 2) {
        size_t k = n - i < sizeof buf / 2 ? n - i : sizeof buf / 2;
        for (size_t j = 0; j < k; j++) {
            float v = a[i + j];
            unsigned u = isfinite(v) && v >= 0.0f && v <= 180.0f ? (unsigned) lrintf(v * 100.0f) : 65535u;
            buf[2 * j] = (unsigned char) (u & 255u);
            buf[2 * j + 1] = (unsigned char) (u >> 8);
        }
        w_bytes(w, buf, 2 * k);
    }
}

int store_begin(store_writer *w, FILE *fp, const char *name, store_head *h)
{
    memset(w, 0, sizeof *w);
    w->fp = fp;
    w->name = name;
    w->hash = FNV0;
    w->nmesh = h->nmesh;
    w->has_est = h->has_est;
    h->build = store_build_id();
    w_bytes(w, store_magic, 8);
    w_u32(w, STORE_VERSION);
    w_u32(w, h->has_est ? 1u : 0u);
    w_u64(w, h->build);
    w_str(w, h->study);
    w_str(w, h->path);
    w_str(w, h->spec);
    w_str(w, h->name);
    w_str(w, h->source);
    w_str(w, h->label);
    w_u32(w, h->quantities);
    w_f64(w, h->umbilic);
    w_u32(w, h->nmesh);
    if (w->err)
        HX_ERROR(HX_EIO, "cannot write the store %s: %s", name, strerror(errno));
    return HX_OK;
}

int store_put_mesh_begin(store_writer *w, const store_mesh *m, unsigned quantities)
{
    if (w->open)
        HX_ERROR(HX_EINVAL, "store %s: a mesh record begun before the last one ended", w->name);
    w->mhash = FNV0;
    w_bytes(w, "MESH", 4);
    w_str(w, m->surface);
    w_str(w, m->sampler);
    w_str(w, m->noise);
    w_f64(w, m->rho);
    w_f64(w, m->sigma);
    w_f64(w, m->power);
    w_f64(w, m->h);
    w_f64(w, m->spacing);
    w_u64(w, m->seed);
    w_u32(w, m->index);
    w_u32(w, m->seed_index);
    w_u32(w, m->nseed);
    w_f64(w, m->q.min_angle);
    w_f64(w, m->q.max_angle);
    w_u32(w, (uint32_t) m->q.valence_min);
    w_u32(w, (uint32_t) m->q.valence_max);
    w_u64(w, m->nv);
    w_bytes(w, m->flags, m->nv);
    w_bytes(w, m->hop, m->nv);
    w_angles(w, m->min_angle, m->nv);
    uint64_t arrays = 0;
    for (int q = 0; q < Q_COUNT; q++)
        if (quantities & (1u << q))
            arrays += w->has_est ? 2 : 1;
    w->left = arrays * (uint64_t) m->nv;
    w->open = 1;
    if (w->err)
        HX_ERROR(HX_EIO, "cannot write the store %s: %s", w->name, strerror(errno));
    return HX_OK;
}

int store_put_values(store_writer *w, const double *v, size_t n)
{
    if (!w->open || n > w->left)
        HX_ERROR(HX_EINVAL, "store %s: %zu values more than the mesh record holds", w->name,
                 w->open ? n - (size_t) w->left : n);
    w_array(w, v, n, 8);
    w->left -= n;
    if (w->err)
        HX_ERROR(HX_EIO, "cannot write the store %s: %s", w->name, strerror(errno));
    return HX_OK;
}

int store_put_mesh_end(store_writer *w)
{
    if (!w->open || w->left != 0)
        HX_ERROR(HX_EINVAL, "store %s: a mesh record ended with %llu values missing", w->name,
                 (unsigned long long) w->left);
    w->open = 0;
    uint64_t mh = w->mhash;
    w_u64(w, mh);
    w->written++;
    if (w->err)
        HX_ERROR(HX_EIO, "cannot write the store %s: %s", w->name, strerror(errno));
    return HX_OK;
}

int store_put_mesh(store_writer *w, const store_mesh *m, unsigned quantities)
{
    int rc = store_put_mesh_begin(w, m, quantities);
    for (int q = 0; q < Q_COUNT && !rc; q++)
        if (quantities & (1u << q)) {
            if (w->has_est)
                rc = store_put_values(w, m->est[q], m->nv);
            if (!rc)
                rc = store_put_values(w, m->err[q], m->nv);
        }
    return rc ? rc : store_put_mesh_end(w);
}

int store_end(store_writer *w)
{
    if (w->open)
        HX_ERROR(HX_EINVAL, "store %s: ended inside a mesh record", w->name);
    if (w->written != w->nmesh)
        HX_ERROR(HX_EINVAL, "store %s: %u meshes written, the header promises %u", w->name, w->written, w->nmesh);
    w_bytes(w, "END!", 4);
    uint64_t h = w->hash;
    w_u64(w, h);
    if (w->err || fflush(w->fp) != 0)
        HX_ERROR(HX_EIO, "cannot write the store %s: %s", w->name, strerror(errno));
    return HX_OK;
}

/* ---- reading ---------------------------------------------------------------------- */

#define REBUILD "rebuild it: rm %s, then make reproduce (or harness run --cell)"

static int r_bytes(store_reader *r, void *p, size_t n, uint64_t *mh)
{
    if (n && fread(p, 1, n, r->fp) != n)
        HX_ERROR(HX_EINVAL, "%s: store is truncated (%s); " REBUILD, r->name,
                 ferror(r->fp) ? strerror(errno) : "end of file", r->name);
    r->hash = fnv(r->hash, p, n);
    if (mh)
        *mh = fnv(*mh, p, n);
    return HX_OK;
}

static int r_u32(store_reader *r, uint32_t *v, uint64_t *mh)
{
    unsigned char b[4];
    if (r_bytes(r, b, 4, mh))
        return HX_EINVAL;
    *v = (uint32_t) b[0] | (uint32_t) b[1] << 8 | (uint32_t) b[2] << 16 | (uint32_t) b[3] << 24;
    return HX_OK;
}

static int r_u64(store_reader *r, uint64_t *v, uint64_t *mh)
{
    unsigned char b[8];
    if (r_bytes(r, b, 8, mh))
        return HX_EINVAL;
    *v = 0;
    for (int k = 7; k >= 0; k--)
        *v = *v << 8 | b[k];
    return HX_OK;
}

static int r_f64(store_reader *r, double *d, uint64_t *mh)
{
    uint64_t v;
    if (r_u64(r, &v, mh))
        return HX_EINVAL;
    memcpy(d, &v, 8);
    return HX_OK;
}

static int r_str(store_reader *r, char *s, size_t cap, uint64_t *mh)
{
    uint32_t n;
    if (r_u32(r, &n, mh))
        return HX_EINVAL;
    if (n >= cap)
        HX_ERROR(HX_EINVAL, "%s: damaged store (a name of %u bytes); " REBUILD, r->name, n, r->name);
    if (r_bytes(r, s, n, mh))
        return HX_EINVAL;
    s[n] = '\0';
    return HX_OK;
}

static int r_array(store_reader *r, void *p, size_t n, int size, uint64_t *mh)
{
    unsigned char buf[8192];
    unsigned char *dst = p;
    size_t per = sizeof buf / (size_t) size;
    for (size_t i = 0; i < n; i += per) {
        size_t k = n - i < per ? n - i : per;
        if (r_bytes(r, buf, k * (size_t) size, mh))
            return HX_EINVAL;
        for (size_t j = 0; j < k; j++) {
            uint64_t v = 0;
            for (int b = size - 1; b >= 0; b--)
                v = v << 8 | buf[(size_t) size * j + (size_t) b];
            if (size == 8) {
                memcpy(dst + 8 * (i + j), &v, 8);
            } else {
                uint32_t u = (uint32_t) v;
                memcpy(dst + 4 * (i + j), &u, 4);
            }
        }
    }
    return HX_OK;
}

static int r_angles(store_reader *r, float *a, size_t n, uint64_t *mh)
{
    unsigned char buf[8192];
    for (size_t i = 0; i < n; i += sizeof buf / 2) {
        size_t k = n - i < sizeof buf / 2 ? n - i : sizeof buf / 2;
        if (r_bytes(r, buf, 2 * k, mh))
            return HX_EINVAL;
        for (size_t j = 0; j < k; j++) {
            unsigned u = buf[2 * j] | (unsigned) buf[2 * j + 1] << 8;
            a[i + j] = u == 65535u ? (float) NAN : (float) u / 100.0f;
        }
    }
    return HX_OK;
}

int store_open_fp(store_reader *r, FILE *fp, const char *name)
{
    memset(r, 0, sizeof *r);
    r->fp = fp;
    snprintf(r->name, sizeof r->name, "%s", name);
    r->hash = FNV0;
    char magic[8];
    if (fread(magic, 1, 8, fp) != 8 || memcmp(magic, store_magic, 8) != 0)
        HX_ERROR(HX_EINVAL, "%s: not a result store of this harness (an older text cell?); " REBUILD, name, name);
    r->hash = fnv(r->hash, magic, 8);
    uint32_t ver, zero;
    store_head *h = &r->h;
    if (r_u32(r, &ver, NULL) || r_u32(r, &zero, NULL))
        return HX_EINVAL;
    h->has_est = (zero & 1u) != 0;
    if (ver != STORE_VERSION)
        HX_ERROR(HX_EINVAL, "%s: store format version %u, this harness reads version %u; " REBUILD, name, ver,
                 STORE_VERSION, name);
    if (r_u64(r, &h->build, NULL))
        return HX_EINVAL;
    if (h->build != store_build_id())
        HX_ERROR(HX_EINVAL, "%s: store written by another build (id %016llx, this build %016llx); " REBUILD, name,
                 (unsigned long long) h->build, (unsigned long long) store_build_id(), name);
    uint32_t qs;
    if (r_str(r, h->study, sizeof h->study, NULL) || r_str(r, h->path, sizeof h->path, NULL) ||
        r_str(r, h->spec, sizeof h->spec, NULL) ||
        r_str(r, h->name, sizeof h->name, NULL) || r_str(r, h->source, sizeof h->source, NULL) ||
        r_str(r, h->label, sizeof h->label, NULL) || r_u32(r, &qs, NULL) || r_f64(r, &h->umbilic, NULL) ||
        r_u32(r, &h->nmesh, NULL))
        return HX_EINVAL;
    if (qs >= (1u << Q_COUNT))
        HX_ERROR(HX_EINVAL, "%s: damaged store (quantities %#x); " REBUILD, name, qs, name);
    h->quantities = qs;
    return HX_OK;
}

int store_open(store_reader *r, const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        HX_ERROR(HX_EIO, "cannot read the store %s: %s", path, strerror(errno));
    if (store_open_fp(r, fp, path)) {
        fclose(fp);
        r->fp = NULL;
        return HX_EINVAL;
    }
    return HX_OK;
}

void store_close(store_reader *r)
{
    if (r->fp)
        fclose(r->fp);
    r->fp = NULL;
}

void store_mesh_free(store_mesh *m)
{
    free(m->flags);
    free(m->hop);
    free(m->valence);
    free(m->uv);
    free(m->min_angle);
    free(m->max_angle);
    free(m->edge_ratio);
    for (int q = 0; q < Q_COUNT; q++) {
        free(m->est[q]);
        free(m->err[q]);
    }
    memset(m, 0, sizeof *m);
}

/* Room for nv vertices with the given quantities. */
static int mesh_room(store_mesh *m, size_t nv, unsigned qs)
{
    if (nv > m->cap) {
        free(m->flags), free(m->hop), free(m->valence), free(m->uv);
        free(m->min_angle), free(m->max_angle), free(m->edge_ratio);
        for (int q = 0; q < Q_COUNT; q++) {
            free(m->est[q]);
            free(m->err[q]);
            m->est[q] = m->err[q] = NULL;
        }
        size_t n = nv ? nv : 1;
        m->flags = hx_alloc(n, 1, "store flags");
        m->hop = hx_alloc(n, 1, "store hop distances");
        m->valence = hx_alloc(n, 1, "store valences");
        m->uv = hx_alloc(2 * n, sizeof(float), "store uv");
        m->min_angle = hx_alloc(n, sizeof(float), "store angles");
        m->max_angle = hx_alloc(n, sizeof(float), "store angles");
        m->edge_ratio = hx_alloc(n, sizeof(float), "store edge ratios");
        m->cap = n;
        if (!m->flags || !m->hop || !m->valence || !m->uv || !m->min_angle || !m->max_angle || !m->edge_ratio) {
            m->cap = 0;
            return HX_ENOMEM;
        }
    }
    for (int q = 0; q < Q_COUNT; q++)
        if ((qs & (1u << q)) && !m->est[q]) {
            m->est[q] = hx_alloc(m->cap, sizeof(double), "store estimates");
            m->err[q] = hx_alloc(m->cap, sizeof(double), "store errors");
            if (!m->est[q] || !m->err[q])
                return HX_ENOMEM;
        }
    return HX_OK;
}

int store_next_mesh(store_reader *r, store_mesh *m)
{
    if (r->read >= r->h.nmesh)
        HX_ERROR(HX_EINVAL, "%s: asked for mesh %u of a store of %u meshes", r->name, r->read + 1, r->h.nmesh);
    uint64_t mh = FNV0, nv, seed, stored;
    uint32_t u[5];
    char tag[4];
    if (r_bytes(r, tag, 4, &mh))
        return HX_EINVAL;
    if (memcmp(tag, "MESH", 4) != 0)
        HX_ERROR(HX_EINVAL, "%s: damaged store (mesh %u has no MESH tag); " REBUILD, r->name, r->read + 1, r->name);
    if (r_str(r, m->surface, sizeof m->surface, &mh) || r_str(r, m->sampler, sizeof m->sampler, &mh) ||
        r_str(r, m->noise, sizeof m->noise, &mh) || r_f64(r, &m->rho, &mh) || r_f64(r, &m->sigma, &mh) ||
        r_f64(r, &m->power, &mh) || r_f64(r, &m->h, &mh) || r_f64(r, &m->spacing, &mh) || r_u64(r, &seed, &mh) ||
        r_u32(r, &m->index, &mh) || r_u32(r, &m->seed_index, &mh) || r_u32(r, &m->nseed, &mh) ||
        r_f64(r, &m->q.min_angle, &mh) || r_f64(r, &m->q.max_angle, &mh) || r_u32(r, &u[0], &mh) ||
        r_u32(r, &u[1], &mh) || r_u64(r, &nv, &mh))
        return HX_EINVAL;
    m->seed = (unsigned long) seed;
    m->q.valence_min = (int) u[0];
    m->q.valence_max = (int) u[1];
    if (nv > ((uint64_t) 1 << 40))
        HX_ERROR(HX_EINVAL, "%s: damaged store (mesh %u has %llu vertices); " REBUILD, r->name, r->read + 1,
                 (unsigned long long) nv, r->name);
    m->nv = (size_t) nv;
    if (mesh_room(m, m->nv, r->h.quantities))
        return HX_ENOMEM;
    if (r_bytes(r, m->flags, m->nv, &mh) || r_bytes(r, m->hop, m->nv, &mh) || r_angles(r, m->min_angle, m->nv, &mh))
        return HX_EINVAL;
    for (size_t i = 0; i < m->nv; i++) {   /* not stored: recomputed from the mesh (worst) */
        m->valence[i] = 0;
        m->uv[2 * i] = m->uv[2 * i + 1] = m->max_angle[i] = m->edge_ratio[i] = (float) NAN;
    }
    for (int q = 0; q < Q_COUNT; q++)
        if (r->h.quantities & (1u << q)) {
            if (r->h.has_est && r_array(r, m->est[q], m->nv, 8, &mh))
                return HX_EINVAL;
            if (r_array(r, m->err[q], m->nv, 8, &mh))
                return HX_EINVAL;
            if (!r->h.has_est)   /* finite exactly where the error is */
                memcpy(m->est[q], m->err[q], m->nv * sizeof(double));
        }
    uint64_t want = mh;
    if (r_u64(r, &stored, NULL))
        return HX_EINVAL;
    if (stored != want)
        HX_ERROR(HX_EINVAL, "%s: damaged store (hash of mesh %u differs); " REBUILD, r->name, r->read + 1, r->name);
    r->read++;
    if (r->read == r->h.nmesh) {
        uint64_t fh;
        if (r_bytes(r, tag, 4, NULL))
            return HX_EINVAL;
        want = r->hash;
        if (memcmp(tag, "END!", 4) != 0 || r_u64(r, &fh, NULL) || fh != want)
            HX_ERROR(HX_EINVAL, "%s: damaged store (trailer); " REBUILD, r->name, r->name);
        int c = fgetc(r->fp);
        if (c != EOF)
            HX_ERROR(HX_EINVAL, "%s: damaged store (bytes after the trailer); " REBUILD, r->name, r->name);
    }
    return HX_OK;
}

/* ---- per-vertex mesh fields ------------------------------------------------------- */


static double dist3(const double *a, const double *b)
{
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* flags (the mesh's vflag bits) and hop: the distance to the nearest non-interior
 * vertex (mask_hops: one breadth-first search from them), saturated at 255.      */
static int fill_flags_hops(store_mesh *sm, const mesh *m)
{
    size_t nv = m->nv;
    int *hops = hx_alloc(nv ? nv : 1, sizeof *hops, "boundary distances");
    if (!hops)
        return HX_ENOMEM;
    mask_interior(m, sm->flags);
    if (mask_hops(m, sm->flags, 255, hops)) {
        free(hops);
        return HX_ENOMEM;
    }
    for (size_t i = 0; i < nv; i++) {
        sm->flags[i] = (unsigned char) (m->vflag[i] & STORE_VFLAG);
        sm->hop[i] = (unsigned char) (hops[i] > 255 ? 255 : hops[i]);
    }
    free(hops);
    return HX_OK;
}

int store_mesh_fill_record(store_mesh *sm, const mesh *m)
{
    size_t nv = m->nv, n = nv ? nv : 1;
    store_mesh_free(sm);   /* cap stays 0: a later store_mesh_fill allocates all */
    sm->nv = nv;
    sm->flags = hx_alloc(n, 1, "store flags");
    sm->hop = hx_alloc(n, 1, "store hop distances");
    sm->min_angle = hx_alloc(n, sizeof(float), "store angles");
    if (!sm->flags || !sm->hop || !sm->min_angle || fill_flags_hops(sm, m))
        return HX_ENOMEM;
    for (size_t i = 0; i < nv; i++)
        sm->min_angle[i] = (float) NAN;
    /* As in store_mesh_fill: the smallest angle of each face at its corners. */
    for (size_t f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        const double *p[3] = {m->x + 3 * t[0], m->x + 3 * t[1], m->x + 3 * t[2]};
        double g[3] = {mesh_corner_deg(p[0], p[1], p[2]), mesh_corner_deg(p[1], p[2], p[0]), mesh_corner_deg(p[2], p[0], p[1])};
        double lo = fmin(g[0], fmin(g[1], g[2]));
        for (int c = 0; c < 3; c++)
            if (!(sm->min_angle[t[c]] <= lo))
                sm->min_angle[t[c]] = (float) lo;
    }
    return HX_OK;
}

int store_mesh_fill(store_mesh *sm, const mesh *m, const double *uv, unsigned quantities)
{
    size_t nv = m->nv;
    sm->nv = nv;
    if (mesh_room(sm, nv, quantities) || fill_flags_hops(sm, m))
        return HX_ENOMEM;
    for (size_t i = 0; i < nv; i++) {
        int len = mesh_ring_len(m, i);
        sm->valence[i] = (unsigned char) (len > 255 ? 255 : len);
        sm->uv[2 * i] = uv ? (float) uv[2 * i] : 0.0f;
        sm->uv[2 * i + 1] = uv ? (float) uv[2 * i + 1] : 0.0f;
        sm->min_angle[i] = (float) NAN;
        sm->max_angle[i] = (float) NAN;
        sm->edge_ratio[i] = (float) NAN;
    }
    /* Local quality from the faces: each face updates its three corners (serial:
     * a face writes three vertices; O(nf)).  Then lo/hi edge length -> ratio.     */
    float *emin = sm->edge_ratio; /* shortest edge first, ratio after */
    float *emax = hx_alloc(nv ? nv : 1, sizeof *emax, "edge lengths");
    if (!emax)
        return HX_ENOMEM;
    for (size_t i = 0; i < nv; i++)
        emax[i] = 0.0f;
    for (size_t f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        const double *p[3] = {m->x + 3 * t[0], m->x + 3 * t[1], m->x + 3 * t[2]};
        double g[3] = {mesh_corner_deg(p[0], p[1], p[2]), mesh_corner_deg(p[1], p[2], p[0]), mesh_corner_deg(p[2], p[0], p[1])};
        double lo = fmin(g[0], fmin(g[1], g[2])), hi = fmax(g[0], fmax(g[1], g[2]));
        for (int c = 0; c < 3; c++) {
            int v = t[c];
            if (!(sm->min_angle[v] <= lo))
                sm->min_angle[v] = (float) lo;
            if (!(sm->max_angle[v] >= hi))
                sm->max_angle[v] = (float) hi;
            double e1 = dist3(p[c], p[(c + 1) % 3]), e2 = dist3(p[c], p[(c + 2) % 3]);
            double el = fmin(e1, e2), eh = fmax(e1, e2);
            if (!(emin[v] <= el))
                emin[v] = (float) el;
            if (emax[v] < eh)
                emax[v] = (float) eh;
        }
    }
    for (size_t i = 0; i < nv; i++)
        emin[i] = isfinite(emin[i]) ? emax[i] / emin[i] : (float) NAN;
    free(emax);
    return HX_OK;
}

/* ---- timing files ------------------------------------------------------------------- */

int store_write_time(FILE *fp, int threads, const double *secs, uint32_t nmesh)
{
    fprintf(fp, "# estimator wall time per mesh (seconds), not part of the store\nthreads %d\n", threads);
    for (uint32_t k = 0; k < nmesh; k++)
        fprintf(fp, "%u %.6f\n", k, secs[k]);
    return ferror(fp) ? HX_EIO : HX_OK;
}

int store_read_time(const char *path, uint32_t nmesh, int *threads, double **secs)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        HX_ERROR(HX_EIO, "cannot read the timing file %s: %s (it is written with its cell; rebuild the cell)", path,
                 strerror(errno));
    *secs = hx_alloc(nmesh ? nmesh : 1, sizeof **secs, "timings");
    if (!*secs) {
        fclose(fp);
        return HX_ENOMEM;
    }
    char line[256];
    uint32_t got = 0;
    int have_threads = 0, lineno = 0;
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        unsigned k;
        double s;
        if (line[0] == '#')
            continue;
        if (sscanf(line, "threads %d", threads) == 1) {
            have_threads = 1;
        } else if (sscanf(line, "%u %lf", &k, &s) == 2 && k == got && got < nmesh) {
            (*secs)[got++] = s;
        } else {
            fclose(fp);
            free(*secs);
            *secs = NULL;
            HX_ERROR(HX_EINVAL, "%s:%d: not a timing line ('threads N' or 'MESH SECONDS' for mesh %u of %u)", path,
                     lineno, got, nmesh);
        }
    }
    fclose(fp);
    if (!have_threads || got != nmesh) {
        free(*secs);
        *secs = NULL;
        HX_ERROR(HX_EINVAL, "%s: %u timings for %u meshes; rebuild the cell", path, got, nmesh);
    }
    return HX_OK;
}
