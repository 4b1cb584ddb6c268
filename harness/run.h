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
 *   dump       = tangent@normal_max       that estimator's cell also writes per-face
 *                                         corners x y z error interior to CELL.vtx (first
 *                                         mesh of the study), each triangle as two
 *                                         gnuplot scans (pm3d draws any mesh)
 *   layout     = long | summary | histogram   (see below)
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
 * "measured" counts interior vertices; "nonfinite" those of them whose estimate is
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
} run_exp;

enum { RUN_LAYOUT_LONG, RUN_LAYOUT_SUMMARY, RUN_LAYOUT_HISTOGRAM };

/* Where a study's output goes: rows (required), histograms and the vertex dump
 * (NULL: not written).                                                          */
typedef struct {
    FILE *rows, *hist, *vtx;
} run_sinks;

/* Parse an experiment file; HX_EINVAL with "file:line: ..." on any problem. */
int run_parse(const char *path, run_exp *x);
/* Parse from a string (for tests and ad hoc studies); name labels messages. */
int run_parse_text(const char *name, const char *text, run_exp *x);

/* Run the study for the specs whose written text equals only (NULL: all) and write
 * the rows (with header) to sk->rows; histograms (when the study asks for them) to
 * sk->hist, the vertex dump of the spec named by key dump to sk->vtx.
 * progress: print one line per mesh to stderr.                                   */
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
/* Does spec text (as in the experiment) match the study's dump key? */
int run_is_dump(const run_exp *x, const char *spec);

/* The options of sampler mi at size si, rho ri, seed sd (with the study's parameters). */
void run_mesh_opts(const run_exp *x, int mi, int si, int ri, int sd, samp_opts *o);
/* The plan (vertex count, work, shape) of surface sfi with sampler mi at size si,
 * without sampling.                                                              */
int run_plan_mesh(const run_exp *x, int sfi, int mi, int si, samp_info *info);
/* Print the study-file keys (name and doc, sampler keys with their sampler). */
void run_print_keys(FILE *out);

/* Quantity names "H" "K" "k1" "k2" "theta" "normal". */
const char *run_quantity_name(int q);
/* Bit mask of quantities an estimator kind yields. */
unsigned run_kind_quantities(est_kind k);

/* The columns of cells and tables, in order: name and meaning. */
typedef struct {
    const char *name, *doc;
} run_column;
extern const run_column run_columns[];    /* NULL-terminated */
/* The header row of cells and tables (no newline): the names of run_columns. */
extern const char run_header[];
/* The header row of histogram files (no newline). */
extern const char run_hist_header[];
/* Split a table line at tabs in place (its newline dropped) into at most cap fields
 * f[]; returns the number of fields.                                            */
int run_split_tabs(char *line, char **f, int cap);
/* Index of column name in a header row split into f[0 .. n-1], or -1. */
int run_col(char *const *f, int n, const char *name);

/* Concatenate cells into a table, checking each has the same header row; with
 * layout summary write the pivot to out and the long rows to side (NULL: skip);
 * with layout histogram write the cells' .hist files to out and the rows to side.  */
int run_table(const run_exp *x, int ncell, char **cells, FILE *out, FILE *side);
/* Print fitted orders (rms and median against h) for every (estimator, quantity) of
 * a table, using pooled rows (seed "all") where present.                         */
int run_orders(const char *table, FILE *out);
/* run_orders on an open table (read from its current position); name labels the
 * output and messages.                                                           */
int run_orders_fp(FILE *in, const char *name, FILE *out);

#endif
