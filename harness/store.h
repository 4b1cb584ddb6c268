/* store.h: per-vertex result stores (the cells of a study; issue 11).
 *
 * A cell is one estimator spec on one study: for every mesh of the study (surface,
 * sampler, rho, sigma, noise power, size, seed, in the study's loop order) and every
 * quantity the spec reports, each vertex's estimate and error, with the vertex's
 * flags, its hop distance to the boundary and its local mesh quality.  Tables,
 * metrics, masks, histograms and "harness worst" are computed from stores, so a new
 * metric or a new mask needs no estimator to rerun.  The estimator's timing is not
 * in the store (it would make the bytes depend on the machine's load): it goes to
 * the small text file CELL.time, so a store is byte-deterministic for a given build.
 *
 * File format, version STORE_VERSION, every number little-endian whatever the host:
 *   header   "HXSTORE\n" (8 bytes), u32 version, u32 bits (1: estimates stored),
 *            u64 build id (store_build_id), str study name, str study file, str spec
 *            (as written), str name, str normals source, str label, u32 quantities
 *            (bit 1 << Q_x), f64 umbilic, u32 meshes
 *            (str = u32 length, then the bytes, no NUL)
 *   meshes   per mesh: u32 "MESH", str surface, str sampler, str noise,
 *            f64 rho sigma noise_power h spacing, u64 seed, u32 mesh index in the study,
 *            u32 seed index, u32 seeds, f64 min_angle max_angle (mesh), i32
 *            valence_min valence_max (mesh), u64 nv, then per-vertex arrays of nv:
 *              u8  flags     bits 0-2 the mesh's vflag (1 boundary, 2 non-manifold,
 *                            4 isolated); STORE_COMPLETE: the spec's support is
 *                            complete there (mask_complete); STORE_UMBILIC: |k1 - k2|
 *                            of the truth below the study's umbilic (theta skips it)
 *              u8  hop       edges to the nearest non-interior vertex, saturated at
 *                            255 (255 everywhere on a closed mesh)
 *              u16 min_angle smallest triangle angle at the vertex in hundredths of
 *                            a degree (65535: none), for the angle table
 *              per quantity, in Q_ order: [f64 estimate, only with bit 1], f64 error
 *            and u64 FNV-1a hash of the mesh record's bytes (from "MESH").
 *   trailer  u32 "END!" and u64 FNV-1a hash of every byte before it.
 * Errors are doubles: the tables must equal those computed before the stores
 * existed (medians and maxima are single values, which a float would round at
 * 6e-8).  Estimates are stored only when the study draws histograms of them (key
 * histogram, which is therefore a cell key); otherwise every use of an estimate
 * is its finiteness, which is that of the error (the truth is finite).  The
 * estimate of theta is d1's first component and that of normal n's first
 * component; errors as in docs/metrics.md.  The valence, parameter point, largest
 * angle and edge ratio of a vertex are not stored: "harness worst" resamples the
 * mesh from the study file (deterministic; the mesh cache where there is one) and
 * computes them there.  Size: 4 bytes per vertex plus 8 per quantity (16 with
 * estimates): 12 for a mean-curvature method, 36 for H K theta normal; the whole
 * make reproduce store in README.
 *
 * A store of another version or build is refused, naming the file and how to
 * rebuild it; a truncated or damaged one by its hash.                             */
#ifndef STORE_H
#define STORE_H

#include "mesh.h"
#include "run.h"

#include <stdint.h>
#include <stdio.h>

#define STORE_VERSION 1u
enum { STORE_VFLAG = 7, STORE_COMPLETE = 8, STORE_UMBILIC = 16 };

/* The build id written into stores and required of stores read: a hash of the
 * store format version, the compiler and the compile flags of this build (the
 * Makefile passes them), so cells of a differently built harness are refused.     */
uint64_t store_build_id(void);
/* Tests: make store_build_id return id (0: the real one again). */
void store_build_id_override(uint64_t id);

typedef struct {
    char study[128];
    char path[512];        /* the study file (worst resamples meshes from it) */
    int has_est;           /* estimates stored too (studies with histograms) */
    char spec[EST_LABEL_MAX], name[EST_LABEL_MAX], source[EST_LABEL_MAX], label[EST_LABEL_MAX];
    unsigned quantities;   /* bits 1 << Q_x */
    double umbilic;
    uint32_t nmesh;
    uint64_t build;
} store_head;

typedef struct {
    char surface[64], sampler[64], noise[16];
    double rho, sigma, power, h, spacing;
    unsigned long seed;
    uint32_t index;        /* mesh index in the study's loops */
    uint32_t seed_index, nseed;
    mesh_qual q;
    size_t nv;
    unsigned char *flags, *hop;
    float *min_angle;      /* smallest triangle angle at the vertex, degrees */
    /* Not stored (store_mesh_fill computes them from a mesh; a reader leaves them
     * 0 and NaN): valence, parameter point, largest angle, edge ratio.          */
    unsigned char *valence;
    float *uv, *max_angle, *edge_ratio;
    double *est[Q_COUNT], *err[Q_COUNT];   /* NULL for quantities not stored; a
                                            * reader of a store without estimates
                                            * copies the errors into est (finite
                                            * exactly where the estimate is)     */
    size_t cap;            /* allocated vertices (a reader reuses its buffers) */
} store_mesh;

/* ---- writing ---------------------------------------------------------------- */
typedef struct {
    FILE *fp;
    const char *name;      /* for messages */
    uint64_t hash, mhash;  /* of the whole file, of the current mesh */
    uint32_t nmesh, written;
    int err, has_est;
    uint64_t left;         /* per-vertex values the open mesh record still needs */
    int open;              /* a record begun by store_put_mesh_begin */
} store_writer;

/* Start a store on fp (the header; h->build is set to store_build_id()). */
int store_begin(store_writer *w, FILE *fp, const char *name, store_head *h);
/* Append one mesh record (m->est / m->err for h->quantities). */
int store_put_mesh(store_writer *w, const store_mesh *m, unsigned quantities);
/* The same record in pieces, so that no whole-mesh array of estimates or errors
 * is needed (the study runner streams them; the bytes are those of
 * store_put_mesh): begin writes the record's head and m's flags, hop and
 * min_angle (m->est and m->err are not read); then the per-vertex arrays follow
 * in the format's order, each quantity of quantities in Q_ order: its m->nv
 * estimates when the store keeps them, then its m->nv errors, handed to
 * store_put_values in pieces of any length; end writes the record's hash and
 * refuses a record with values missing (store_put_values refuses extra ones).   */
int store_put_mesh_begin(store_writer *w, const store_mesh *m, unsigned quantities);
int store_put_values(store_writer *w, const double *v, size_t n);
int store_put_mesh_end(store_writer *w);
/* The trailer; refuses when fewer meshes were written than the header promised.  */
int store_end(store_writer *w);

/* ---- reading ---------------------------------------------------------------- */
typedef struct {
    FILE *fp;
    char name[1024];
    store_head h;
    uint64_t hash;
    uint32_t read;
} store_reader;

/* Open path and read its header; refuses another format, version or build (one
 * line naming the file and how to rebuild it).                                    */
int store_open(store_reader *r, const char *path);
/* Read the header from an open stream (from its current position). */
int store_open_fp(store_reader *r, FILE *fp, const char *name);
/* The next mesh into m (its buffers grown as needed; zero m before the first call);
 * the record's hash is checked; after the last mesh the trailer is checked too.   */
int store_next_mesh(store_reader *r, store_mesh *m);
void store_close(store_reader *r);     /* closes the file store_open opened */
void store_mesh_free(store_mesh *m);

/* Fill the per-vertex mesh fields of sm (flags without the mask bits, hop,
 * valence, uv, the local quality) from m (rings built; uv may be NULL: then 0),
 * allocating them and est/err of quantities.  HX_OK or HX_ENOMEM.                 */
int store_mesh_fill(store_mesh *sm, const mesh *m, const double *uv, unsigned quantities);
/* Only what a writer stores of the mesh: nv, flags (the mesh's vflag bits), hop
 * and min_angle, equal to store_mesh_fill's; the other arrays are not allocated
 * (6 bytes per vertex in all; the study runner's record).  HX_OK or HX_ENOMEM.  */
int store_mesh_fill_record(store_mesh *sm, const mesh *m);

/* The vertex dump of mesh mesh_n (1-based) of the open store r (header read, no
 * mesh yet) to fp: the format of cmd_dump.c (harness picture DUMP.vtx), the
 * errors from the store, positions and triangles from the mesh resampled from
 * study x (NULL: the study file named in the store) through cache_dir (NULL:
 * none), checked against the store (vertex count, smallest angles); a mismatch
 * is one error line naming the cell.  Write errors are left to the caller's
 * out_commit (which names the file).                                            */
int store_write_dump(FILE *fp, store_reader *r, uint32_t mesh_n, const run_exp *x, const char *cache_dir);

/* The timing file of a cell: "threads N" then one "mesh SECONDS" line per mesh. */
int store_write_time(FILE *fp, int threads, const double *secs, uint32_t nmesh);
/* Read CELL.time (path); *secs allocated with nmesh values.                      */
int store_read_time(const char *path, uint32_t nmesh, int *threads, double **secs);

#endif
