/* progress.h: progress reports of a study on stderr (a run_monitor, run.h).
 *
 *   PROGRESS_NONE   nothing (--quiet)
 *   PROGRESS_LINES  one plain line per mesh, with the share of the work done and the
 *                   time left (stderr is a file or a pipe: logs stay readable)
 *   PROGRESS_BAR    one line redrawn in place with "\r" while each estimator runs:
 *                   the percentage, a bar, the time left and the cell (surface,
 *                   rho, h, seed, estimator) (stderr is a terminal)
 * The time left comes from a cost model (harness/progress.c): every cell (one
 * estimator on one mesh) costs a + b v seconds for a mesh of v vertices, a fixed
 * start-up a (threads waking, buffers, first touch of memory: on a loaded machine
 * tens of milliseconds) and a per-vertex rate b, both per estimator and fitted by
 * least squares over the cells it has run once it has run on two mesh sizes;
 * making a mesh (sampling, truth, scoring) likewise.  The vertex counts of the
 * meshes to come are planned (the sampler's rule, samp.h; replaced by the real
 * count once a mesh is made).  Before an estimator has two sizes its a is the
 * median intercept of the estimators that have (or, before any has, half of its
 * shortest cell: a prior, since one size cannot separate a from b), and b the rest
 * of its time over its vertices.  An estimator that has not run yet is charged the
 * mean a and b of those that have.  The old linear rule elapsed * (total - done)
 * / done started at 44 minutes for a 32-second run, and charging each estimator
 * its latest cell's time per vertex was still 5x high after the first mesh:
 * both read a small mesh's start-up as per-vertex cost.                         */
#ifndef PROGRESS_H
#define PROGRESS_H

#include "run.h"

#include <stdio.h>

enum { PROGRESS_NONE, PROGRESS_LINES, PROGRESS_BAR };

/* Least-squares sums of cell times t against vertex counts v. */
typedef struct {
    double n, sv, st, svv, svt, vmin, vmax, tmin;
} progress_fit;

typedef struct {
    int mode;
    FILE *fp;
    const run_exp *x;        /* the study being run */
    double t0;
    double total, done;      /* work units (vertices) */
    int drawn;               /* a bar line is on screen */
    /* The cost model (see above). */
    int nsel;                /* estimators run on each mesh */
    int nmesh, nbuilt;       /* meshes of the study, made so far */
    double vmesh;            /* planned (then real) vertices of all meshes */
    double vbuilt;           /* vertices of the meshes made so far */
    double tmark;            /* end of the last cell or mesh (mesh time starts here) */
    double tstart;           /* start of the running cell (0: none) */
    progress_fit make;       /* making meshes */
    progress_fit cell[RUN_MAX];             /* per selected estimator */
    double vdone[RUN_MAX];                  /* per selected estimator: vertices done */
    int ndone[RUN_MAX];                     /* per selected estimator: cells done */
} progress;

/* The mode for a command: NONE when quiet; else HARNESS_PROGRESS=bar|lines|none from
 * the environment; else LINES under make (MAKELEVEL set: cells may run in parallel);
 * else BAR when fp is a terminal, LINES otherwise.                               */
int progress_auto(int quiet, FILE *fp);
/* Start reporting on study x (only as for run_study) to fp; returns the monitor
 * to pass to run_study_mon (it points into p).                                  */
run_monitor progress_start(progress *p, int mode, FILE *fp, const run_exp *x, const char *only);
/* Clear the bar line (if any); call once after run_study_mon returns. */
void progress_finish(progress *p);

/* The cost model alone (tests feed it a made-up sequence): start it for nsel
 * estimators on nmesh meshes of vmesh vertices in all; note a mesh made (its
 * vertices, the seconds it took and the planned count it replaces) and a cell
 * done (estimator k, vertices, seconds); the seconds left by the model, not
 * counting a running cell (NaN before anything was measured).                   */
void progress_model_init(progress *p, int nsel, int nmesh, double vmesh);
void progress_note_mesh(progress *p, double vertices, double planned, double secs);
void progress_note_cell(progress *p, int k, double vertices, double secs);
double progress_model_left(const progress *p);

/* Vertices of size si of surface sfi of x, by the sampler's rule (0 if the size is
 * invalid: the sampler will report it).                                         */
double progress_vertices(const run_exp *x, int sfi, int mi, int si);
/* "1h02m", "3m07s", "12s": d seconds in at most 6 characters (into buf[16]). */
const char *progress_duration(double d, char *buf);

#endif
