/* orders.h: fitted convergence orders of result tables, with their uncertainty
 * (harness/orders.c; the rule and the definitions are in docs/metrics.md).
 *
 * A curve is the rows of one (estimator, normals, quantity, surface, rho, sampler,
 * noise, sigma, noise_power), the column fitted against (x: h, or sigma) left out
 * of the key.  Its order is the least-squares slope of log(error) against log(x)
 * (gsl_fit_linear) over the curve's pooled rows (seed "all") when the table has
 * them, else over the rows of the curve's first seed.  With it come
 *   se          the slope's standard error, sqrt(cov11) of gsl_fit_linear (the
 *               residual variance over n - 2): NaN with two sizes
 *   seed spread the range (lo .. hi) and standard deviation of the same slope
 *               fitted to each single seed on the same sizes (NaN below 2 seeds)
 *   x range     the largest and smallest x fitted
 *   fitted      the sizes fitted, of the sizes given (rows): a size counts when its
 *               error is finite and positive and the coarse rule keeps it
 * The coarse rule (ORD_COARSE_TOL, decided on the median error, then used for both
 * statistics and every seed): sort the sizes from coarse to fine and take the local
 * slopes between neighbours; while more than max(3, ceil(n/2)) sizes remain, drop
 * the coarsest when its local slope differs from the median of the remaining local
 * slopes by more than ORD_COARSE_TOL.                                            */
#ifndef ORDERS_H
#define ORDERS_H

#include "run.h"

#include <stdio.h>

#define ORD_COARSE_TOL 0.25   /* orders: a quarter of an order */

typedef struct {
    /* the curve: its columns' values ("" when the table lacks the column or it is x) */
    char est[96], src[96], q[16], surf[64], rho[32], samp[160], noise[16], sigma[32], pw[16];
    char label[400];          /* "est[@src] q surf rho=R [sampler] [noise sigma=S p=P]" */
    char seed[32];            /* the seed fitted: "all" or the first seed */
    size_t sizes;             /* sizes given (rows of that seed) */
    size_t dropped;           /* coarse sizes left out by the rule */
    size_t fitted_rms, fitted_med;  /* sizes in each fit */
    double x_hi, x_lo;        /* fitted range of x (coarsest, finest); NaN if none */
    double rms, rms_se, med, med_se;   /* slopes and standard errors; NaN if unfitted */
    size_t nseed;             /* single seeds with a median slope */
    double med_seed_lo, med_seed_hi, med_seed_sd;
    double rms_seed_lo, rms_seed_hi, rms_seed_sd;
} ord_fit;

/* Fit every curve of the table read from fp (from its current position) against the
 * column xcol ("h" or "sigma"); *fits (malloc'd, free() it) gets *n curves in the
 * order of their first row.  name labels the messages.  A missing column is one
 * error naming it.                                                               */
int ord_fit_fp(FILE *fp, const char *name, const char *xcol, ord_fit **fits, size_t *n);
/* The same on a file. */
int ord_fit_file(const char *path, const char *xcol, ord_fit **fits, size_t *n);
/* One line (no newline) for fit f: label, orders with standard errors, the seeds'
 * range, the x range and "k of n sizes".                                         */
void ord_format(const ord_fit *f, const char *xcol, char *buf, size_t cap);

/* Print fitted orders for every curve of a table against h (ord_format lines
 * under one heading line); curves with fewer than two sizes are not printed.      */
int run_orders(const char *table, FILE *out);
/* run_orders on an open table (read from its current position); name labels the
 * output and messages.                                                           */
int run_orders_fp(FILE *in, const char *name, FILE *out);

#endif
