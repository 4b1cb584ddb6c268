/* cmd_worst.c: harness worst -- where an estimator breaks, from its cell's store.
 *
 *   harness worst CELL [-k K] [--quantity Q] [--mesh N] [--measure M]
 *
 * Lists the K (default 10) measured vertices of the cell with the largest absolute
 * error of quantity Q (default: the cell's first), over every mesh of the cell or
 * only mesh N (1-based, in the study's order), largest first, one TSV row each:
 * the mesh (index, surface, sampler, rho, h, seed), the vertex index, its parameter
 * point (u, v), the error and the estimate, and the local mesh quality the store
 * (valence, smallest and largest angle of its triangles in degrees, longest /
 * shortest edge at it, hop distance to the boundary).  Measured: measure complete
 * (default; the spec's support is closed), or interior.  Non-finite errors at
 * measured vertices are not ranked; their count is the first comment line.  The
 * cell stores the flags, hop distance, smallest angle and errors; the parameter
 * point, valence, largest angle and edge ratio are recomputed from the mesh, which
 * is resampled from the study file named in the cell (sampling is deterministic;
 * the study's mesh cache CELLDIR/meshes is used where it exists) and checked
 * against the cell (vertex count, smallest angles).                              */
#include "cmds.h"

#include "hx.h"
#include "num.h"
#include "run.h"
#include "store.h"

#include <getopt.h>
#include <libgen.h>
#include <sys/stat.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char worst_help[] =
    "usage: harness worst CELL [-k K] [--quantity Q] [--mesh N] [--measure complete|interior]\n"
    "The K (default 10) measured vertices of a cell (a per-vertex store written by\n"
    "'harness run --cell') with the largest absolute error of quantity Q (default the\n"
    "cell's first), over all its meshes or mesh N (1-based), with their parameter\n"
    "point and local mesh quality: valence, smallest and largest triangle angle at\n"
    "the vertex (degrees), longest / shortest edge at it, hop distance to the boundary.\n";

typedef struct {
    double abs_e, e, est;
    uint32_t mesh;
    size_t v;
    float u, uv2, amin, amax, ratio;
    int valence, hop;
    char surface[64], sampler[64];
    double rho, h;
    unsigned long seed;
    size_t nv;
} worst_row;

static int worst_usage(const char *msg, const char *arg)
{
    HX_REPORT(HX_EINVAL, "worst: %s%s; see 'harness worst --help'", msg, arg);
    return 2;
}

/* Resample mesh index mi (0-based) of study x and fill the rows of w that sit on it
 * with the parameter point and local quality.                                    */
static int mesh_quality_rows(const run_exp *x, const char *cell, uint32_t mi, size_t nv, worst_row *w, size_t n)
{
    char cdir[1100], tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", cell);
    snprintf(cdir, sizeof cdir, "%s/meshes", dirname(tmp));
    struct stat stt;
    int cached = stat(cdir, &stt) == 0 && S_ISDIR(stt.st_mode);
    samp_info info;
    mesh *m = NULL;
    if (mi >= run_mesh_count(x))
        HX_ERROR(HX_EINVAL, "worst: %s: mesh %u is not in %s (the study changed; rebuild the cell)", cell, mi + 1,
                 x->path);
    int rc = run_resample_mesh(x, mi, cached ? cdir : NULL, &m, &info);
    if (rc)
        HX_ERROR(HX_EINVAL, "worst: %s: cannot resample mesh %u of %s", cell, mi + 1, x->path);
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    if (m->nv != nv) {
        mesh_free(m);
        HX_ERROR(HX_EINVAL, "worst: %s: mesh %u of %s now has %zu vertices, the cell %zu (the study changed; "
                 "rebuild the cell)", cell, mi + 1, x->path, m->nv, nv);
    }
    rc = store_mesh_fill(&sm, m, m->uv, 0);
    for (size_t k = 0; k < n && !rc; k++) {
        if (w[k].mesh != mi + 1)
            continue;
        size_t v = w[k].v;
        w[k].u = sm.uv[2 * v];
        w[k].uv2 = sm.uv[2 * v + 1];
        w[k].valence = sm.valence[v];
        w[k].amax = sm.max_angle[v];
        w[k].ratio = sm.edge_ratio[v];
        if (!(fabsf(sm.min_angle[v] - w[k].amin) <= 0.01f))
            HX_REPORT(rc = HX_EINVAL, "worst: %s: mesh %u of %s differs from the cell's at vertex %zu (the study "
                      "changed; rebuild the cell)", cell, mi + 1, x->path, v);
    }
    store_mesh_free(&sm);
    mesh_free(m);
    return rc;
}

int cmd_worst(int argc, char **argv)
{
    static const struct option opts[] = {{"quantity", required_argument, 0, 'q'},
                                         {"mesh", required_argument, 0, 'm'},
                                         {"measure", required_argument, 0, 'M'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    long k = 10, mesh_n = 0;
    const char *qname = NULL, *measure = "complete";
    int c;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":k:h", opts, NULL)) != -1) {
        switch (c) {
        case 'k':
            if (num_long("worst: -k", optarg, 1, 1000000, &k))
                return 1;
            break;
        case 'q': qname = optarg; break;
        case 'm':
            if (num_long("worst: --mesh", optarg, 1, 1L << 30, &mesh_n))
                return 1;
            break;
        case 'M': measure = optarg; break;
        case 'h': fputs(worst_help, stdout); return 0;
        case ':': return worst_usage("option needs a value: ", argv[optind - 1]);
        default: return worst_usage("unknown option ", argv[optind - 1]);
        }
    }
    if (optind != argc - 1)
        return worst_usage("give exactly one cell", "");
    int complete = strcmp(measure, "complete") == 0;
    if (!complete && strcmp(measure, "interior") != 0)
        return worst_usage("--measure: valid: complete interior; not ", measure);
    store_reader r;
    if (store_open(&r, argv[optind]))
        return 1;
    int q = -1;
    for (int i = 0; i < Q_COUNT; i++)
        if ((r.h.quantities & (1u << i)) && (qname ? strcmp(qname, run_quantity_name(i)) == 0 : q < 0))
            q = i;
    if (q < 0) {
        char have[128] = "";
        for (int i = 0; i < Q_COUNT; i++)
            if (r.h.quantities & (1u << i))
                snprintf(have + strlen(have), sizeof have - strlen(have), " %s", run_quantity_name(i));
        store_close(&r);
        HX_REPORT(HX_EINVAL, "worst: %s has no quantity '%s'; it has:%s", argv[optind], qname ? qname : "", have);
        return 1;
    }
    if (mesh_n > (long) r.h.nmesh) {
        store_close(&r);
        HX_REPORT(HX_EINVAL, "worst: --mesh %ld: %s has %u meshes", mesh_n, argv[optind], r.h.nmesh);
        return 1;
    }
    worst_row *w = calloc((size_t) k, sizeof *w);
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    size_t have = 0, nonfinite = 0, measured = 0;
    int rc = w ? HX_OK : HX_ENOMEM;
    for (uint32_t mi = 0; mi < r.h.nmesh && !rc; mi++) {
        if ((rc = store_next_mesh(&r, &sm)))
            break;
        if (mesh_n && mi + 1 != (uint32_t) mesh_n)
            continue;
        for (size_t i = 0; i < sm.nv; i++) {
            unsigned f = sm.flags[i];
            if ((f & STORE_VFLAG) || (complete && !(f & STORE_COMPLETE)) || (q == Q_THETA && (f & STORE_UMBILIC)))
                continue;
            measured++;
            double e = sm.err[q][i];
            if (!isfinite(e)) {
                nonfinite++;
                continue;
            }
            double a = fabs(e);
            if (have == (size_t) k && a <= w[have - 1].abs_e)
                continue;
            size_t at = have < (size_t) k ? have++ : have - 1;
            while (at > 0 && w[at - 1].abs_e < a) {
                w[at] = w[at - 1];
                at--;
            }
            worst_row *o = &w[at];
            *o = (worst_row){a, e, sm.est[q][i], mi + 1, i, 0.0f, 0.0f, sm.min_angle[i], 0.0f, 0.0f, 0, sm.hop[i],
                             "", "", sm.rho, sm.h, sm.seed, sm.nv};
            snprintf(o->surface, sizeof o->surface, "%s", sm.surface);
            snprintf(o->sampler, sizeof o->sampler, "%s", sm.sampler);
        }
    }
    if (!rc && have) {   /* the local quality from the resampled meshes */
        run_exp x;
        if (run_parse(r.h.path, &x)) {
            rc = HX_EINVAL;
        } else {
            for (size_t i = 0; i < have && !rc; i++) {
                int seen = 0;
                for (size_t j = 0; j < i; j++)
                    seen |= w[j].mesh == w[i].mesh;
                if (!seen)
                    rc = mesh_quality_rows(&x, argv[optind], w[i].mesh - 1, w[i].nv, w, have);
            }
        }
    }
    if (!rc) {
        printf("# %s: %s (%s), quantity %s, measure %s: %zu measured vertices, %zu non-finite (not ranked)\n",
               argv[optind], r.h.label, r.h.study, run_quantity_name(q), measure, measured, nonfinite);
        printf("mesh\tsurface\tsampler\trho\th\tseed\tvertex\tu\tv\terror\testimate\tvalence\tmin_angle\t"
               "max_angle\tedge_ratio\thop\n");
        for (size_t i = 0; i < have; i++)
            printf("%u\t%s\t%s\t%g\t%.9g\t%lu\t%zu\t%.7g\t%.7g\t%.6e\t%.6e\t%d\t%.3f\t%.3f\t%.4g\t%d\n", w[i].mesh,
                   w[i].surface, w[i].sampler, w[i].rho, w[i].h, w[i].seed, w[i].v, (double) w[i].u,
                   (double) w[i].uv2, w[i].e, w[i].est, w[i].valence, (double) w[i].amin, (double) w[i].amax,
                   (double) w[i].ratio, w[i].hop);
    }
    free(w);
    store_mesh_free(&sm);
    store_close(&r);
    return rc ? 1 : 0;
}
