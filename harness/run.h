/* run.h: experiment files, the study runner, tables and orders.
 *
 * An experiment (experiments/NAME.exp) is "key = value" lines; "#" starts a comment.
 * The keys are declared in one table (study_parse.c), which the parser reads and
 * `bin/harness list keys` prints; the main ones:
 *   surface    = expgraph torus           registered surface(s) (bin/harness list)
 *   params     = c=0.1                    shape parameters (one surface only)
 *   sampler    = grid delaunay            how a surface becomes a mesh (bin/harness list
 *                                         samplers): grid (default), anisotropic,
 *                                         delaunay, poisson, lantern, icosphere; a
 *                                         study dimension; a sampler's own keys
 *                                         (diagonal, aspect, ...) are study keys too,
 *                                         applied to the samplers that declare them and
 *                                         refused when none of the study's does
 *   h          = 0.128 0.064 ...          sizes (meaning: the sampler's), or:
 *   grid       = 63x63 ...                explicit sample counts (grid sampler)
 *   rho        = 0 0.3                    perturbation length(s) / h (default 0)
 *   noise      = normal                   none | normal | tangent | iso (samp.h)
 *   sigma      = 0.01 0.1                 noise standard deviation / h^noise_power
 *   noise_power = 1 2 3                   (default 1)
 *   seeds      = 1 2 3                    generator seeds in [1, 2^32-1] (default 1)
 *   estimators = tangent cotan_mixed tangent@max     (name or name@normal source)
 *   normals    = exact                    normal source for estimators without @
 *   quantities = H K                      report only these (default: all yielded)
 *   umbilic    = 1e-3                     theta skips vertices with |k1 - k2| below
 *   threads    = 0                        OpenMP threads (0: all)
 *   histogram  = -0.5 0.5 41              per-estimator histograms of the estimates
 *                                         of the first quantity (lo hi bins)
 *   dump       = tangent@normal_max cotan_mixed mesh=3
 *                                         the mesh picture draws each listed spec's
 *                                         per-face corners x y z error interior on mesh
 *                                         N of the study (default 1; dump.h; CELL.vtx,
 *                                         written from the cell's store by "harness
 *                                         dump", dump.c), one panel per spec
 *   layout     = long | summary | histogram   (see below)
 *   measure    = complete                 interior | complete (default) | common: the
 *                                         vertices a table compares (docs/studies.md)
 *   angle_bins = 0 60 12                  TABLE-angle.tsv: error binned by the smallest
 *                                         triangle angle at the vertex (lo hi bins)
 *   plot       = convergence              scripts/NAME.gp draws the figure
 *   title      = ...                      figure title
 * The study runs every surface x sampler x rho x sigma x noise_power x size x seed.  Unknown
 * keys, bad values, duplicate list values and unknown names are errors naming
 * file:line, and every mesh of the study is planned (sizes checked) before any work.
 *
 * Output rows (cells and tables), tab-separated, one header line; the columns are
 * declared once in run_columns[] (table.c) and readers look them up by name:
 *   estimator normals quantity surface rho h vertices measured seed rms mean max
 *   median p99 nonfinite nonfinite_boundary skipped seconds us_per_vertex threads
 *   sampler noise sigma noise_power spacing min_angle max_angle valence_min
 *   valence_max
 * "measured" counts the vertices of the study's measure (default: where the spec's
 * support is complete), less near-umbilic ones for theta; "nonfinite" those of them whose estimate is
 * not finite (excluded from the statistics, never dropped silently);
 * "nonfinite_boundary" the same on boundary vertices (not measured); "skipped" the
 * near-umbilic vertices theta leaves out; seed "all" pools every seed of a size.
 * seconds is the estimator's wall time on the whole mesh (normal estimation not
 * included), us_per_vertex = seconds / vertices * 1e6.  spacing is sqrt(parameter
 * area / vertices); min_angle and max_angle (degrees) and the valence range of
 * interior vertices describe the mesh (over all seeds in pooled rows).           */
#ifndef RUN_H
#define RUN_H

#include "../estimators/estimator.h"
#include "../surfaces/surface.h"
#include "samp.h"

#include <stdint.h>
#include <stdio.h>

#define RUN_MAX 64
#define RUN_MAXSAMP 8

enum { Q_H, Q_K, Q_K1, Q_K2, Q_THETA, Q_NORMAL, Q_COUNT };

typedef struct {
    char path[512];
    char name[128];
    char title[256];
    char plot[64];
    int nsurf;
    const surface *surf[RUN_MAX];
    double par[RUN_MAX][SURF_MAXPAR];
    int nsize;
    double h[RUN_MAX];
    int nu[RUN_MAX], nv[RUN_MAX];   /* 0 when h is used */
    int nrho;
    double rho[RUN_MAX];
    int nseed;
    unsigned long seed[RUN_MAX];
    int nsamp;                      /* samplers (a study dimension; default: the grid) */
    const sampler *samplers[RUN_MAXSAMP];
    double samp_p[RUN_MAXSAMP][SAMP_MAXPAR];   /* each sampler's parameters */
    int noise;                      /* SAMP_NOISE_* */
    int nsigma, npower;             /* 1 and 1 (sigma 0, power 1) without noise */
    double sigma[RUN_MAX], power[RUN_MAX];
    int h_line;                     /* line of the h (or grid) key, for messages */
    char cache_dir[512];            /* sampled-mesh cache (run --mesh-cache), or "" */
    char normals[64];
    int nspec;
    est_spec spec[RUN_MAX];
    char spec_text[RUN_MAX][EST_LABEL_MAX]; /* each spec as written, sweeps expanded */
    unsigned quantities;            /* bit (1 << Q_x); 0 = all */
    double umbilic;
    int threads;
    int hist_bins;
    double hist_lo, hist_hi;
    char dump[96];
    int layout;                     /* RUN_LAYOUT_* */
    int measure;                    /* RUN_MEASURE_*: the vertices a table compares */
    int angle_bins;                 /* error against minimum angle table (0: none) */
    double angle_lo, angle_hi;
} run_exp;

enum { RUN_LAYOUT_LONG, RUN_LAYOUT_SUMMARY, RUN_LAYOUT_HISTOGRAM };
/* measure: interior (vflag == 0), complete (the spec's support is closed; the
 * default), common (complete for every spec of the study and every estimate
 * finite).  docs/studies.md, "Which vertices are measured".                      */
enum { RUN_MEASURE_INTERIOR, RUN_MEASURE_COMPLETE, RUN_MEASURE_COMMON };
const char *run_measure_name(int measure);

/* Where a study's output goes: rows (required), histograms and the vertex dump
 * (NULL: not written).                                                          */
typedef struct {
    FILE *rows, *hist, *vtx;
} run_sinks;
/* Where a cell's outputs go: its store and CELL.time (NULL: not written); name
 * labels messages.  A cell's vertex dump is computed from its store afterwards
 * ("harness dump", dump.c).                                                      */
typedef struct {
    FILE *store, *time;
    const char *name;
} run_cell_sinks;

/* Parse an experiment file; HX_EINVAL with "file:line: ..." on any problem. */
int run_parse(const char *path, run_exp *x);
/* Parse from a string (for tests and ad hoc studies); name labels messages. */
int run_parse_text(const char *name, const char *text, run_exp *x);

/* Run the study for the specs whose written text equals only (NULL: all): their
 * per-vertex stores go to temporary files and the long rows (with header)
 * computed from them (run_rows_from_stores, spec by spec in the study's order, as
 * "harness table" writes them) to sk->rows; histograms (when the study asks for
 * them) to sk->hist; the vertex dump of the first spec of key dump on its mesh
 * (mesh=N, default 1), from its store as "harness dump" writes it (dump.c), to
 * sk->vtx (NULL: none).  progress: print one line per mesh to stderr.                    */
int run_study(const run_exp *x, const char *only, const run_sinks *sk, int progress);

/* Progress of a study, reported to a run_monitor: mesh() once each mesh is sampled,
 * cell() before (done = 0) and after (done = 1) each selected estimator runs on it
 * (after: before its rows are written).  Both are called from the calling thread,
 * outside parallel regions; either may be NULL.                                  */
typedef struct {
    const char *study;       /* the study's name */
    const char *surface;
    double rho, h;           /* h: the one the sampler used */
    unsigned long seed;
    const char *shape;       /* the sampler's words for the mesh size */
    size_t vertices;         /* of this mesh */
    int sfi, mi, si;         /* surface, sampler and size index */
    int mesh, nmesh;         /* 0-based index of this mesh, meshes in the study */
    const char *spec;        /* estimator label; NULL in mesh events */
    int spec_index, nspec;   /* among the selected estimators */
} run_event;

typedef struct {
    void (*mesh)(void *ctx, const run_event *ev);
    void (*cell)(void *ctx, const run_event *ev, int done);
    void *ctx;
} run_monitor;

/* run_study reporting to mon (NULL: silent). */
int run_study_mon(const run_exp *x, const char *only, const run_sinks *sk, const run_monitor *mon);
/* A cell: run the one spec only selects (NULL: the study must have one) and write
 * its per-vertex store (store.h) to ck->store and its timings to ck->time.     */
int run_cell_mon(const run_exp *x, const char *only, const run_cell_sinks *ck, const run_monitor *mon);
/* Does spec text (as in the experiment) match the study's dump key? */
int run_is_dump(const run_exp *x, const char *spec);

/* The options of sampler mi at size si, rho ri, seed sd (with the study's parameters). */
void run_mesh_opts(const run_exp *x, int mi, int si, int ri, int sd, samp_opts *o);
/* The plan (vertex count, work, shape) of surface sfi with sampler mi at size si,
 * without sampling.                                                              */
int run_plan_mesh(const run_exp *x, int sfi, int mi, int si, samp_info *info);
/* The number of meshes of study x (every surface x sampler x ... x seed). */
uint32_t run_mesh_count(const run_exp *x);
/* Sample mesh number index of study x again (0-based, in the study's loop order:
 * surface, sampler, rho, sigma, noise power, size, seed; store.h's mesh index),
 * through the mesh cache cache_dir (NULL: none), quietly.  Sampling is
 * deterministic, so this is the mesh the cell ran on.  HX_EINVAL when the study
 * has no such mesh; *m NULL on failure.                                          */
int run_resample_mesh(const run_exp *x, uint32_t index, const char *cache_dir, mesh **m, samp_info *info);
/* Print the study-file keys (name and doc, sampler keys with their sampler). */
void run_print_keys(FILE *out);

/* Error of quantity q at vertex i of outputs o against the truth t (fields as an
 * est_out): signed difference for H K k1 k2, the angle modulo pi between d1 and
 * the true direction for theta (*skip = 1 and 0 returned where |k1 - k2| of the
 * truth is below umbilic), the angle between normals for normal; NaN when the
 * estimate is not finite.  The estimate itself (d1's or n's first component for
 * theta and normal): run_vertex_estimate.                                        */
double run_vertex_error(int q, const est_out *o, const est_out *t, size_t i, double umbilic, int *skip);
double run_vertex_estimate(int q, const est_out *o, size_t i);

/* Quantity names "H" "K" "k1" "k2" "theta" "normal". */
const char *run_quantity_name(int q);
/* Bit mask of quantities an estimator kind yields. */
unsigned run_kind_quantities(est_kind k);

/* The columns of tables, in order: name, type and meaning (the one schema; every
 * reader looks columns up by name, run_col).                                    */
typedef struct {
    const char *name;
    const char *type;        /* text | count (an integer) | real */
    const char *doc;
} run_column;
extern const run_column run_columns[];    /* NULL-terminated */
/* The header row of cells and tables (no newline): the names of run_columns. */
extern const char run_header[];
/* The header row of histogram files (no newline). */
extern const char run_hist_header[];
/* The header row of the error against minimum angle table (TABLE-angle.tsv). */
extern const char run_angle_header[];
/* Split a table line at tabs in place (its newline dropped) into at most cap fields
 * f[]; returns the number of fields.                                            */
int run_split_tabs(char *line, char **f, int cap);
/* Index of column name in a header row split into f[0 .. n-1], or -1. */
int run_col(char *const *f, int n, const char *name);

/* A study's table from its cells (per-vertex stores, store.h, with CELL.time):
 * the long rows over the vertex set of the study's measure; with layout summary
 * the pivot to out and the long rows to side (NULL: skip); with layout histogram
 * the histograms to out and the rows to side; the error against minimum angle
 * table (key angle_bins) to angle (NULL: skip).  Cells of another format or build
 * are refused naming the cell.                                                   */
int run_table(const run_exp *x, int ncell, char **cells, FILE *out, FILE *side, FILE *angle);

/* One cell for run_rows_from_stores: its store stream (at its start), the
 * estimator time per mesh and the thread count.                                  */
typedef struct {
    const char *name;
    FILE *fp;
    const double *secs;
    int threads;
} run_cell_src;
/* The long rows (header first) of cells c[0 .. ncell-1] of study x to rows (one
 * row per mesh and quantity, the pooled rows "all" after the seeds of a size,
 * cell by cell), the histograms of each cell's first quantity to hist and the
 * angle table to angle (NULL: skip either).                                      */
int run_rows_from_stores(const run_exp *x, int ncell, const run_cell_src *c, FILE *rows, FILE *hist, FILE *angle);

/* One result row from per-vertex values, for any caller (eval --truth): what the
 * row says besides its statistics.                                               */
typedef struct {
    const char *estimator, *normals, *surface, *sampler, *noise, *seed, *measure;
    int quantity;                  /* Q_* */
    double rho, h, sigma, power, spacing, seconds;
    int threads;
    size_t vertices;
    mesh_qual q;                   /* of the mesh (mesh_quality) */
} run_row_meta;
/* Write the row of quantity meta->quantity over n vertices to out, exactly as a
 * study's table does: measured are the vertices with use[i] != 0 (NULL: vflag
 * == 0) that are not near-umbilic for theta (umbilic[i] != 0; NULL: none);
 * nonfinite_boundary counts vflag == MESH_BOUNDARY vertices whose est[i] is not
 * finite; err[i] is the vertex's error (run_vertex_error).  scratch holds n
 * doubles (NULL: allocated).  HX_OK or HX_ENOMEM.                                 */
int run_row_from_errors(FILE *out, const run_row_meta *meta, size_t n, const double *est, const double *err,
                        const unsigned char *vflag, const unsigned char *use, const unsigned char *umbilic,
                        double *scratch);
/* The order fits (run_orders, run_orders_fp) are in orders.h. */

#endif
