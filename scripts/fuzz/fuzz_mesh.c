/* fuzz_mesh.c: libFuzzer target for the mesh readers (harness/meshio.c and
 * mesh_ply.c, mesh_off.c, mesh_obj.c).
 *
 * The first input byte picks the format (byte % 3: 0 PLY, 1 OFF, 2 OBJ); the rest
 * is written to a temporary file with that extension and read with
 * meshio_read_vprops (asking for nx ny nz).  A file must be accepted as a mesh with
 * rings, or rejected with one message line that names the file, and *out NULL;
 * never a crash, out-of-bounds access or undefined behaviour (ASan, UBSan).  An
 * accepted mesh of at most 300 vertices is also given to every registered
 * estimator (normals from normal_area), so odd meshes from files (valence 1 or 2,
 * non-manifold vertices, boundaries, slivers) exercise the estimators too.
 * FUZZ_SKIP="name,name" in the environment leaves those estimators out (to keep
 * fuzzing past a known, reported problem).
 * Built and run by "make fuzz" (scripts/cli.mk); seeds in corpus/mesh/.
 * fuzz_ply.c, fuzz_off.c and fuzz_obj.c include this file with FUZZ_FORMAT set
 * (0, 1, 2): one reader per target, the whole input is the file, seeds in
 * corpus/ply/, corpus/off/, corpus/obj/ ("make fuzz-long", scripts/fuzz-long.mk). */
#include "../../estimators/estimator.h"
#include "../../harness/hx.h"
#include "../../harness/meshio.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Run e on m with NaN-filled outputs of its kind. */
static void run_one(const estimator *e, const mesh *m, const double *n)
{
    est_out o;
    if (est_out_alloc(e->kind, m->nv, &o) != HX_OK)
        return;
    est_compute_default(e, m, e->needs_normal ? n : NULL, &o);
    est_out_free(&o);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int init;
    static char path[3][64];
    static const char *const ext[3] = {"ply", "off", "obj"};
    if (!init) {
        hx_set_quiet(1);
        hx_gsl_install();
        for (int k = 0; k < 3; k++)
            snprintf(path[k], sizeof path[k], "/tmp/fuzz_mesh_%ld.%s", (long) getpid(), ext[k]);
        init = 1;
    }
#ifdef FUZZ_FORMAT
    /* One format per target (fuzz_ply.c, fuzz_off.c, fuzz_obj.c): the whole input
     * is the file.                                                                  */
    const char *p = path[FUZZ_FORMAT];
#else
    if (size < 1)
        return 0;
    const char *p = path[data[0] % 3];
    data++;
    size--;
#endif
    FILE *fp = fopen(p, "wb");
    if (!fp)
        return 0;
    fwrite(data, 1, size, fp);
    fclose(fp);

    static const char *const names[3] = {"nx", "ny", "nz"};
    double *vals[3] = {NULL, NULL, NULL};
    mesh *m = (mesh *) &init; /* must be overwritten */
    int rc = meshio_read_vprops(p, &m, 3, names, vals);
    remove(p);
    if (rc) {
        const char *msg = hx_last_error();
        if (m != NULL || strstr(msg, p) == NULL || strchr(msg, '\n') || vals[0] || vals[1] || vals[2])
            abort();
        return 0;
    }
    if (!m || m->nv == 0 || !m->ring_off || !m->vflag)
        abort();
    if (m->nv <= 300) {
        const estimator *ne = est_find("normal_area");
        double *n = ne ? calloc(3 * m->nv, sizeof *n) : NULL;
        if (n) {
            est_out o = {0};
            o.n = n;
            for (size_t i = 0; i < 3 * m->nv; i++)
                n[i] = (double) NAN;
            est_compute_default(ne, m, NULL, &o);
            const char *skip = getenv("FUZZ_SKIP");
            for (const estimator *const *e = est_registry; *e; e++) {
                size_t len = strlen((*e)->name);
                const char *hit = skip ? strstr(skip, (*e)->name) : NULL;
                if (hit && (hit == skip || hit[-1] == ',') && (hit[len] == ',' || hit[len] == '\0'))
                    continue;
                run_one(*e, m, n);
            }
            free(n);
        }
    }
    for (int k = 0; k < 3; k++)
        free(vals[k]);
    mesh_free(m);
    return 0;
}
