/* vloop.h: the estimators' vertex loop, written once: per-thread scratch, the
 * allocation-failure flag and the OpenMP worksharing over the vertices.
 *
 * The scratch is described by a type that states its workspace size, as GSL's
 * workspace types do (gsl_rng_type's size, the *_alloc(n) of gsl_eigen and
 * gsl_multifit): a vloop_type gives
 *   what     the name an out-of-memory message uses ("taubin scratch"),
 *   size     bytes of one thread's block for this context (0: no scratch at all;
 *            the vertex function then gets NULL and must not read it),
 *   init     optional: set up the block (workspaces that own inner allocations:
 *            a neighbourhood, a GSL eigen workspace); 0, or non-zero after
 *            reporting the failure,
 *   clear    optional: free what init allocated inside the block (called with a
 *            block whose init failed too, so init must leave it clearable).
 * The driver allocates the block (hx_alloc, zero-filled) once per thread, never
 * per vertex, calls init, runs the vertices, calls clear and frees the block.
 *
 * VLOOP_RUN(status, m, ctx, type, vertex):
 *   inside one "omp parallel" region, each thread gets its block (NULL when the
 *   allocation or init failed: that was reported, the loop still runs so every
 *   vertex gets its NaN, and status becomes HX_ENOMEM, else HX_OK), then calls
 *   vertex(ctx, scratch, i) for its share of i = 0..nv-1 ("omp for
 *   schedule(static)": each vertex's arithmetic is the same for any thread count,
 *   so the results are bit-identical).
 *   vertex must write every output of vertex i, NaN when a needed scratch is NULL
 *   (test it only when type->size(ctx) > 0).
 * vloop_doubles_size: the common size function's helper, n doubles (at least one).
 * Nothing is allocated per vertex.                                                */
#ifndef VLOOP_H
#define VLOOP_H

#include "hx.h"
#include "mesh.h"

#include <stdlib.h>
#include <string.h>

typedef struct {
    const char *what;                            /* names the scratch in messages */
    size_t (*size)(const void *ctx);             /* bytes per thread; 0: none */
    int (*init)(const void *ctx, void *scratch); /* NULL: the zeroed block is ready */
    void (*clear)(void *scratch);                /* NULL: nothing inside to free */
} vloop_type;

/* One thread's block of type t for ctx: NULL on failure (reported) or when the
 * type needs no scratch (*failed tells them apart).                            */
static inline void *vloop_scratch_alloc(const vloop_type *t, const void *ctx, int *failed)
{
    size_t bytes = t->size ? t->size(ctx) : 0;
    *failed = 0;
    if (bytes == 0)
        return NULL;
    void *s = hx_alloc(bytes, 1, t->what);
    if (!s) {
        *failed = 1;
        return NULL;
    }
    memset(s, 0, bytes);
    if (t->init && t->init(ctx, s) != 0) {
        if (t->clear)
            t->clear(s);
        free(s);
        *failed = 1;
        return NULL;
    }
    return s;
}

static inline void vloop_scratch_free(const vloop_type *t, void *s)
{
    if (!s)
        return;
    if (t->clear)
        t->clear(s);
    free(s);
}

/* A macro, not a function taking function pointers: the vertex call is direct, so
 * the compiler inlines the vertex function into the loop (an indirect call per
 * vertex measured 2% more instructions on taubin).  The type's functions are
 * called once per thread only.  vertex is a function name.                     */
#define VLOOP_RUN(status, m, ctx, type, vertex)                                           \
    do {                                                                                  \
        int vl_fail_ = 0;                                                                 \
        _Pragma("omp parallel")                                                           \
        {                                                                                 \
            int vl_bad_;                                                                  \
            void *vl_scratch_ = vloop_scratch_alloc((type), (ctx), &vl_bad_);             \
            if (vl_bad_) {                                                                \
                _Pragma("omp atomic write")                                               \
                vl_fail_ = 1;                                                             \
            }                                                                             \
            _Pragma("omp for schedule(static)")                                           \
            for (long vl_i_ = 0; vl_i_ < (long) (m)->nv; vl_i_++)                         \
                vertex(ctx, vl_scratch_, (size_t) vl_i_);                                 \
            vloop_scratch_free((type), vl_scratch_);                                      \
        }                                                                                 \
        (status) = vl_fail_ ? HX_ENOMEM : HX_OK;                                          \
    } while (0)

/* Bytes of n doubles, at least one (a size function's usual body). */
static inline size_t vloop_doubles_size(size_t n)
{
    return (n > 0 ? n : 1) * sizeof(double);
}

#endif
