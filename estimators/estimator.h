/* estimator.h: the estimator plugin table.
 *
 * An estimator is one file estimators/NAME.c that defines
 *     const estimator est_NAME = { .name = "NAME", .kind = ..., ... };
 * plus one line EST(NAME, EST_KIND) in estimators/list.h.  Nothing else changes.
 *
 * Outputs are allocated by the runner, one slot per vertex, for the fields the
 * kind yields (others are NULL):
 *   EST_NORMAL  n               unit normals, nv by 3, oriented like the faces
 *   EST_MEAN    H               mean curvature
 *   EST_GAUSS   K               Gaussian curvature
 *   EST_TENSOR  H K k1 k2 d1    k1 >= k2 (signed), d1 nv by 3 unit tangent along k1
 * Every curvature is pointwise (per unit area), never integrated, and signed as in
 * docs/conventions.md: positive where the surface bends away from the normal (faces
 * counter-clockwise seen from the normal side; unit sphere with outward faces:
 * H = k1 = k2 = 1, K = 1).  A vertex where the method is undefined (boundary, too
 * few neighbours, degenerate triangle, singular fit) gets (double) NAN: the runner
 * counts those; never a silent zero.  Boundary vertices may get NAN or a value;
 * metrics only use interior vertices.
 *
 * compute(m, n, par, out): m has rings built.  n (nv by 3, unit) is the normal the
 * estimator should use, from the exact normals or from a normal source chosen by
 * the study ("tangent@normal_max", "tangent@jet3"); it is NULL unless the estimator
 * sets needs_normal, so an estimator cannot read the exact normal without declaring
 * it.  par holds the values of the estimator's declared parameters (params, in
 * their order; the defaults unless a spec sets them, never NULL).
 *
 * Optional normal output: an estimator of another kind that computes a normal
 * (every fit) sets gives_normal and writes unit normals into out->n when out->n is
 * not NULL; the runner allocates out->n only when a study uses the estimator as a
 * normal source ("stable_mean@jet3").  Normal estimators always write out->n.
 *
 * Support: the vertices an estimate at P may read, declared as k rings (the
 * vertices within k edges of P; .rings, 0 meaning 1) or, through .support when it
 * depends on the parameters, k rings or a Euclidean ball of radius r in units of
 * the mean length of P's one-ring edges.  A spec "e@src" reads src's normal at
 * every vertex of e's support, so its support is e's composed with src's.
 * Returns HX_OK, or an HX_E* code after reporting.  No heap allocation per vertex:
 * allocate scratch once, or use stack buffers with GSL views.  Loops over vertices
 * may use "#pragma omp parallel for"; results must not depend on the thread count. */
#ifndef ESTIMATOR_H
#define ESTIMATOR_H

#include "../harness/estbase.h"
#include "../harness/hx.h"
#include "../harness/mesh.h"
#include "../harness/param.h"
#include "../harness/vec3.h"

typedef enum { EST_NORMAL, EST_MEAN, EST_GAUSS, EST_TENSOR } est_kind;

/* est_out (the outputs, one slot per vertex) lives in harness/estbase.h, shared
 * with the numerical kernels. */

#define EST_MAXPAR 8      /* declared parameters per estimator */
#define EST_LABEL_MAX 256 /* a spec's text and labels, with the terminating NUL */

typedef int est_compute_fn(const mesh *m, const double *n, const double *par, est_out *out);

typedef enum { EST_SUPPORT_RINGS = 0, EST_SUPPORT_RADIUS = 1 } est_support_kind;
typedef struct {
    est_support_kind kind;
    double size;             /* rings: k >= 1; radius: r > 0 in mean one-ring edge lengths */
} est_support;
typedef void est_support_fn(const double *par, est_support *s);

typedef struct {
    const char *name;        /* = file stem, [a-z0-9_]+ */
    est_kind kind;
    est_compute_fn *compute;
    int needs_normal;        /* gets a normal field (exact or estimated) */
    const char *description; /* one line: method, authors, year */
    const hx_param *params;  /* declared parameters (NULL when none) */
    int nparam;              /* <= EST_MAXPAR */
    int rings;               /* fixed support in rings (0: the one-ring) */
    est_support_fn *support; /* support from the parameters; overrides rings */
    int gives_normal;        /* not EST_NORMAL, but writes out->n when it is allocated */
} estimator;

/* Allocate the outputs of kind k for nv vertices (the fields it yields; others
 * NULL), filled with NaN, so a vertex an estimator leaves alone counts as failed,
 * never as a silent zero.  HX_OK, or HX_ENOMEM after reporting (nothing left
 * allocated).  est_out_free frees every field and zeroes o (a zeroed o is fine).  */
int est_out_alloc(est_kind k, size_t nv, est_out *o);
/* The same, with o->n allocated too when with_normal (for a normal source). */
int est_out_alloc_n(est_kind k, int with_normal, size_t nv, est_out *o);
void est_out_free(est_out *o);

/* Run e with parameters par (NULL: its defaults) on m once: allocate o (with o->n
 * when want_normal, refused unless e yields a normal), call compute with n (passed
 * only if e declares needs_normal), *secs = its wall time; GSL errors raised
 * meanwhile are reported on one stderr line.  On failure o is freed (and zeroed)
 * and the code returned.                                                         */
int est_run(const estimator *e, const double *par, const mesh *m, const double *n, int want_normal,
            est_out *o, double *secs);
/* The one place that calls e->compute: into outputs the caller owns (o's fields of
 * e's kind allocated, o->n too when it wants e's normal), with par (NULL: the
 * defaults), n passed only if e declares needs_normal, the GSL errors raised
 * meanwhile reported on one stderr line, and, when t is not NULL, the time of
 * compute alone: t->wall seconds of wall clock, t->cpu seconds of the process's
 * CPU time (all threads) and t->self of the calling thread's.  With one OpenMP
 * thread compute runs on the calling thread alone, and t->self is the robust
 * measure on a loaded machine: t->cpu also counts the idle workers of an earlier
 * parallel region while they spin (libgomp spins some milliseconds before it
 * sleeps), which made the bench's first one-thread runs after an all-threads row
 * 40 ns per vertex slower at 1e5 vertices.  est_run and the bench
 * (scripts/bench_main.c) time through it.                                       */
typedef struct {
    double wall, cpu, self;
} est_timing;
int est_run_into(const estimator *e, const double *par, const mesh *m, const double *n, est_out *o,
                 est_timing *t);
/* est_run_into with the defaults and no timing (tests and tools that call one
 * estimator directly). */
int est_compute_default(const estimator *e, const mesh *m, const double *n, est_out *o);
/* The kind of each registry entry as estimators/list.h states it (same order as
 * est_registry); the registry test checks it against each descriptor's kind.  */
extern const est_kind est_registry_listed_kind[];
/* par[0 .. nparam-1] = the defaults. */
void est_defaults(const estimator *e, double *par);
/* The support of e at parameters par (NULL: defaults). */
void est_support_of(const estimator *e, const double *par, est_support *s);
/* Does e yield a normal (a normal estimator, or gives_normal)? */
int est_yields_normal(const estimator *e);

extern const estimator *const est_registry[];  /* NULL-terminated, order of list.h */
const estimator *est_find(const char *name);   /* NULL if unknown */
/* est_find, else HX_EINVAL listing the valid names (of kind, or all if kind < 0). */
int est_lookup(const char *name, int kind, const estimator **out);
const char *est_kind_name(est_kind k);

/* A study's choice: an estimator with its parameters and, if it needs one, where
 * its normal comes from (normal == NULL: the exact normal).  Written
 *     name[(p=v,...)][@source]     source = exact | estimator[(p=v,...)]
 * e.g. "jet(degree=4,rings=3)", "tangent@normal_max", "stable_mean@jet(degree=4)".
 * Labels carry the parameters that differ from the defaults, in declared order,
 * so "jet(degree=3)" and "jet" are the same spec.                                 */
typedef struct {
    const estimator *e;
    double par[EST_MAXPAR];
    const estimator *normal;     /* the normal source; NULL: exact, or none */
    double npar[EST_MAXPAR];     /* its parameters */
    char name[EST_LABEL_MAX];    /* e with its non-default parameters: "jet(degree=4)" */
    char source[EST_LABEL_MAX];  /* "exact", the source's name with parameters, or "-" */
    char label[EST_LABEL_MAX];   /* "name@source", or "name" when e takes no normal */
} est_spec;

/* Parse one spec; default_source ("exact" or a normal source spec) applies when no
 * @ is given and the estimator needs a normal.  HX_EINVAL names the problem (the
 * estimator, parameter, value and valid range for a bad parameter).             */
int est_spec_parse(const char *text, const char *default_source, est_spec *spec);
const char *est_spec_source(const est_spec *spec);  /* spec->source */

/* A list of specs, separated by spaces or by commas outside parentheses; a
 * parameter value "a|b|c" sweeps it (one spec per value, in order; several sweeps
 * give every combination).  Fills spec[0 .. *n-1] and, when text is not NULL, the
 * expanded text of each in text[k]; refuses more than max specs and any spec
 * listed twice (same label).  where prefixes every error ("study.exp:4: estimators").  */
int est_spec_list(const char *where, const char *list, const char *default_source, est_spec *spec,
                  char (*text)[EST_LABEL_MAX], int max, int *n);

#endif
