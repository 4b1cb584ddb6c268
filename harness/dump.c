/* dump.c: vertex dumps (CELL.vtx) computed from a cell's per-vertex store.
 *
 * The format, which "harness picture DUMP.vtx" (scripts/meshcolor.gp) draws:
 *   # STUDY LABEL SURFACE rho RHO h H seed SEED: x y z error_Q interior (per face: a b, c c)
 * then for every triangle (a, b, c) the lines of its corners a, b, an empty line,
 * c, c and two empty lines: two gnuplot scans per face, so pm3d draws any mesh,
 * grid or not.  A corner line is "x y z error interior" (%.9g; interior is 1 where
 * the vertex flag is 0).  The error is that of the cell's first quantity (Q_
 * order), as stored (NaN where the estimate is not finite); theta's is 0 at the
 * vertices the study skips as near-umbilic (STORE_UMBILIC).  Q "none" and NaN
 * errors when the cell has no quantity.  The bytes are those the cell run wrote
 * before dumps were computed from stores (test_store.c checks them against a dump
 * written from the estimator's outputs directly).
 *
 * Errors and flags come from the store; positions and triangles from the mesh,
 * resampled from the study (deterministic; through the mesh cache where there is
 * one) and checked against the store by vertex count and the smallest angle at
 * every vertex.  No estimator runs.  Not numeric code (the Makefile's NOT_NUMERIC):
 * editing it reruns no cell.                                                     */
#include "store.h"

#include "dump.h"
#include "hx.h"
#include "num.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Write the dump of store mesh sm (cell header h) on the mesh m it was run on. */
static void write_dump(FILE *fp, const store_head *h, const store_mesh *sm, const mesh *m)
{
    int q0 = 0;
    while (q0 < Q_COUNT && !(h->quantities & (1u << q0)))
        q0++;
    fprintf(fp, "# %s %s %s rho %g h %g seed %lu: x y z error_%s interior (per face: a b, c c)\n", h->study,
            h->label, sm->surface, sm->rho, sm->h, sm->seed, q0 < Q_COUNT ? run_quantity_name(q0) : "none");
    for (size_t f = 0; f < m->nf; f++) {
        const int *t = m->f + 3 * f;
        const int order[4] = {t[0], t[1], t[2], t[2]};
        for (int c = 0; c < 4; c++) {
            size_t i = (size_t) order[c];
            double e = (double) NAN;
            if (q0 < Q_COUNT)
                e = q0 == Q_THETA && (sm->flags[i] & STORE_UMBILIC) ? 0.0 : sm->err[q0][i];
            fprintf(fp, "%.9g %.9g %.9g %.9g %d\n%s", m->x[3 * i], m->x[3 * i + 1], m->x[3 * i + 2], e,
                    (sm->flags[i] & STORE_VFLAG) == 0, c == 1 ? "\n" : c == 3 ? "\n\n" : "");
        }
    }
}

/* Resample mesh mi (0-based) of the cell's study and check it against sm. */
static int dump_mesh(const char *cell, const store_head *h, uint32_t mi, const store_mesh *sm, const run_exp *x,
                     const char *cache_dir, mesh **out)
{
    *out = NULL;
    if (mi >= run_mesh_count(x))
        HX_ERROR(HX_EINVAL, "dump: %s: mesh %u is not in %s (the study changed; rebuild the cell)", cell, mi + 1,
                 h->path);
    samp_info info;
    mesh *m = NULL;
    if (run_resample_mesh(x, mi, cache_dir, &m, &info))
        HX_ERROR(HX_EINVAL, "dump: %s: cannot resample mesh %u of %s", cell, mi + 1, h->path);
    if (m->nv != sm->nv) {
        size_t nv = m->nv;
        mesh_free(m);
        HX_ERROR(HX_EINVAL, "dump: %s: mesh %u of %s now has %zu vertices, the cell %zu (the study changed; "
                 "rebuild the cell)", cell, mi + 1, h->path, nv, sm->nv);
    }
    store_mesh q;
    memset(&q, 0, sizeof q);
    int rc = store_mesh_fill(&q, m, NULL, 0);
    for (size_t v = 0; v < m->nv && !rc; v++)
        if (!(fabsf(q.min_angle[v] - sm->min_angle[v]) <= 0.01f) &&
            !(isnan(q.min_angle[v]) && isnan(sm->min_angle[v])))
            HX_REPORT(rc = HX_EINVAL, "dump: %s: mesh %u of %s differs from the cell's at vertex %zu (the study "
                      "changed; rebuild the cell)", cell, mi + 1, h->path, v);
    store_mesh_free(&q);
    if (rc) {
        mesh_free(m);
        return rc;
    }
    *out = m;
    return HX_OK;
}

int store_write_dump(FILE *fp, store_reader *r, uint32_t mesh_n, const run_exp *x, const char *cache_dir)
{
    static run_exp own; /* large */
    const char *cell = r->name;
    if (mesh_n < 1 || mesh_n > r->h.nmesh)
        HX_ERROR(HX_EINVAL, "dump: --mesh %u: %s has %u meshes", mesh_n, cell, r->h.nmesh);
    if (!x) {
        if (run_parse(r->h.path, &own))
            HX_ERROR(HX_EINVAL, "dump: %s: cannot read its study file %s (rebuild the cell)", cell, r->h.path);
        x = &own;
    }
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    int rc = HX_OK;
    for (uint32_t i = 0; i < mesh_n && !rc; i++)
        rc = store_next_mesh(r, &sm);
    mesh *m = NULL;
    if (!rc)
        rc = dump_mesh(cell, &r->h, sm.index, &sm, x, cache_dir, &m);
    if (!rc)   /* write errors: the caller's out_commit names the file */
        write_dump(fp, &r->h, &sm, m);
    mesh_free(m);
    store_mesh_free(&sm);
    return rc;
}

/* ---- the key dump's panels (figure.h) --------------------------------------------- */

int dump_spec_list(const run_exp *x, const char *where, int *idx, int *n, uint32_t *mesh_n)
{
    *n = 0;
    *mesh_n = 1;
    if (!x->dump[0])
        return HX_OK;
    char text[sizeof x->dump], specs[sizeof x->dump] = "";
    snprintf(text, sizeof text, "%s", x->dump);
    /* mesh=N: a word at parenthesis depth 0 (no spec starts with "mesh="). */
    int depth = 0, have_mesh = 0;
    size_t len = 0;
    for (char *w = text; *w;) {
        while (*w == ' ' || *w == '\t' || (*w == ',' && depth == 0))
            w++;
        if (!*w)
            break;
        char *e = w;
        while (*e && (depth > 0 || (*e != ' ' && *e != '\t' && *e != ','))) {
            depth += *e == '(';
            depth -= *e == ')' && depth > 0;
            e++;
        }
        char save = *e;
        *e = '\0';
        if (strncmp(w, "mesh=", 5) == 0) {
            long v;
            uint32_t nm = run_mesh_count(x);
            if (have_mesh)
                HX_ERROR(HX_EINVAL, "%s: dump: mesh= given twice", where);
            if (num_long_q(w + 5, 1, (long) nm, &v))
                HX_ERROR(HX_EINVAL, "%s: dump: '%s': the study has %u mesh%s; give mesh=1..%u (in the order "
                         "surface, sampler, rho, sigma, noise_power, size, seed; harness dump --list CELL)",
                         where, w, nm, nm == 1 ? "" : "es", nm);
            *mesh_n = (uint32_t) v;
            have_mesh = 1;
        } else {
            len += (size_t) snprintf(specs + len, sizeof specs - len, "%s%s", len ? " " : "", w);
        }
        *e = save;
        w = e;
    }
    if (!specs[0])
        HX_ERROR(HX_EINVAL, "%s: dump: no estimator spec (dump = SPEC [SPEC ...] [mesh=N])", where);
    est_spec sp[DUMP_MAXSPEC];
    char w2[700];
    snprintf(w2, sizeof w2, "%s: dump", where);
    if (est_spec_list(w2, specs, x->normals, sp, NULL, DUMP_MAXSPEC, n))
        return HX_EINVAL;
    for (int k = 0; k < *n; k++) {
        idx[k] = -1;
        for (int i = 0; i < x->nspec && idx[k] < 0; i++)
            if (strcmp(sp[k].label, x->spec[i].label) == 0)
                idx[k] = i;
        if (idx[k] < 0) {
            char list[1024];
            size_t l = 0;
            list[0] = '\0';
            for (int i = 0; i < x->nspec && l + 1 < sizeof list; i++)
                l += (size_t) snprintf(list + l, sizeof list - l, "%s%s", i ? " " : "", x->spec[i].label);
            HX_ERROR(HX_EINVAL, "%s: dump: '%s' is not one of the study's estimators (%s)", where, sp[k].label,
                     list);
        }
    }
    return HX_OK;
}
