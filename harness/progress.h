/* progress.h: progress reports of a study on stderr (a run_monitor, run.h).
 *
 *   PROGRESS_NONE   nothing (--quiet)
 *   PROGRESS_LINES  one plain line per mesh, with the share of the work done and the
 *                   time left (stderr is a file or a pipe: logs stay readable)
 *   PROGRESS_BAR    one line redrawn in place with "\r" while each estimator runs:
 *                   the percentage, a bar, the time left and the cell (surface,
 *                   rho, h, seed, estimator) (stderr is a terminal)
 * The time left comes from a cost model (harness/progress.c) in two parts: the
 * work left in CPU seconds, and the share of the machine the run gets.
 * Work: every cell (one spec on one mesh) costs a + b_k v CPU seconds for a mesh
 * of v vertices, a fixed start-up a (PROGRESS_STARTUP) and a per-vertex rate b_k
 * per selected spec k; making a mesh costs m v.  The rates start from a prior and
 * are replaced by the measurements as vertices accumulate:
 *     b_k = (b0_k V0 + sum over k's cells of max(0, c - a)) / (V0 + its vertices)
 *     m   = (m0 V0 + the meshes' CPU seconds) / (V0 + the vertices made)
 * (c a cell's CPU seconds), V0 = PROGRESS_PRIOR_V vertices of prior weight.  b0_k
 * is the spec's estimator's one-thread CPU time per vertex from a committed table
 * (progress.c, measured by bin/bench; plus its normal source's) and
 * PROGRESS_PER_QUANTITY per scored quantity (errors, masks, the store); m0 =
 * PROGRESS_MESH_RATE.  Share: the CPU seconds the process has used per wall
 * second since it started (all threads; 2 on an idle 2-core machine, 0.3 when
 * six other jobs share it); time left = work left / share.  So a loaded machine
 * is seen from the first cell on, while the work, which the first cells cannot
 * measure, comes from the prior.  The vertex counts of the meshes to come are
 * planned (the sampler's rule, samp.h; replaced by the real count once a mesh is
 * made).  Why a prior: the first cells run on the smallest meshes, whose time is
 * start-up and timer noise (a cell of 768 vertices took 0.04 ms to 30 ms on this
 * machine, the very first one of a process 8 to 28 ms), so no rate fitted from
 * them extrapolates; the previous model, a + b v fitted per estimator in wall
 * time, was 4-12x high after the first cell, and the first rule elapsed * (total
 * - done) / done started at 44 minutes for a 32-second run.  The test group eta
 * replays recorded runs of fig4-top and tensor-convergence
 * (results/reference/progress/) through the model.                             */
#ifndef PROGRESS_H
#define PROGRESS_H

#include "run.h"

#include <stdio.h>

enum { PROGRESS_NONE, PROGRESS_LINES, PROGRESS_BAR };

typedef struct {
    int mode;
    FILE *fp;
    const run_exp *x;        /* the study being run */
    double t0;
    double total, done;      /* work units (vertices) */
    int drawn;               /* a bar line is on screen */
    FILE *trace;             /* HARNESS_PROGRESS_TRACE=FILE: one line per mesh and cell */
    /* The cost model (see above). */
    int nsel;                /* estimators run on each mesh */
    int nmesh, nbuilt;       /* meshes of the study, made so far */
    double vmesh;            /* planned (then real) vertices of all meshes */
    double vbuilt;           /* vertices of the meshes made so far */
    double tmark;            /* end of the last cell or mesh (mesh time starts here) */
    double tstart;           /* start of the running cell (0: none) */
    double prior_v;          /* V0 (PROGRESS_PRIOR_V; 0: no prior, the data alone) */
    double startup;          /* a, seconds per cell */
    double mesh_rate;        /* m0, seconds per vertex */
    double tmake, nmake;     /* mesh CPU times summed, meshes timed */
    double cmark;            /* process CPU time at tmark */
    double wall_seen, cpu_seen;  /* wall and CPU seconds of the meshes and cells noted */
    double rate0[RUN_MAX];                  /* b0_k, seconds per vertex */
    double twork[RUN_MAX];                  /* per selected spec: sum of max(0, cpu - a) */
    double vdone[RUN_MAX];                  /* per selected spec: vertices done */
    int ndone[RUN_MAX];                     /* per selected spec: cells done */
} progress;

/* The model's constants (progress.c says where they come from). */
#define PROGRESS_PRIOR_V 2e5          /* vertices of prior weight */
#define PROGRESS_STARTUP 2e-4         /* CPU seconds per cell */
#define PROGRESS_PER_QUANTITY 6e-7    /* CPU seconds per vertex per scored quantity */
#define PROGRESS_MESH_RATE 1.4e-6     /* CPU seconds per vertex to make, score and store a mesh */

/* The mode for a command: NONE when quiet; else HARNESS_PROGRESS=bar|lines|none from
 * the environment; else LINES under make (MAKELEVEL set: cells may run in parallel);
 * else BAR when fp is a terminal, LINES otherwise.                               */
int progress_auto(int quiet, FILE *fp);
/* Start reporting on study x (only as for run_study) to fp; returns the monitor
 * to pass to run_study_mon (it points into p).                                  */
run_monitor progress_start(progress *p, int mode, FILE *fp, const run_exp *x, const char *only);
/* Clear the bar line (if any); call once after run_study_mon returns. */
void progress_finish(progress *p);

/* The cost model alone (tests replay recorded runs through it): start it for nsel
 * specs on nmesh meshes of vmesh vertices in all (every prior rate
 * progress_prior_rate(NULL, 1)), set spec k's prior rate b0_k (seconds per
 * vertex); note a mesh made (its vertices, the seconds it took and the planned
 * count it replaces) and a cell done (spec k, vertices, seconds); the seconds left
 * by the model, not counting a running cell (NaN before the first cell is done).
 * secs is wall time, cpu the process's CPU seconds (all threads) over the same
 * interval.                                                                      */
void progress_model_init(progress *p, int nsel, int nmesh, double vmesh);
void progress_model_prior(progress *p, int k, double secs_per_vertex);
/* b0 of spec s scoring nq quantities: the table's one-thread time per vertex of
 * its estimator (the table's median for one it does not list; NULL: that median)
 * plus its normal source's, plus nq PROGRESS_PER_QUANTITY; seconds per vertex.  */
double progress_prior_rate(const est_spec *s, int nq);
void progress_note_mesh(progress *p, double vertices, double planned, double secs, double cpu);
void progress_note_cell(progress *p, int k, double vertices, double secs, double cpu);
double progress_model_left(const progress *p);

/* Vertices of size si of surface sfi of x, by the sampler's rule (0 if the size is
 * invalid: the sampler will report it).                                         */
double progress_vertices(const run_exp *x, int sfi, int mi, int si);
/* "1h02m", "3m07s", "12s": d seconds in at most 6 characters (into buf[16]). */
const char *progress_duration(double d, char *buf);

#endif
