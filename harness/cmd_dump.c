/* cmd_dump.c: harness dump -- a cell's vertex dump (CELL.vtx), from its store.
 *
 *   harness dump CELL [--mesh N] [-o DUMP.vtx] [--info MESH.tsv]
 *   harness dump CELL --list
 *
 * Writes the vertex dump of mesh N (1-based, default 1: the study's first mesh) of
 * the cell: per-face corners x y z error interior, which "harness picture
 * DUMP.vtx" draws (format and sources: dump.c).  The errors come from the store,
 * the positions and triangles from the mesh resampled from the study file named
 * in the cell (the mesh cache CELLDIR/meshes where it exists, as make reproduce
 * keeps it): no estimator runs.  make reproduce writes CELL.vtx this way for the
 * mesh figure of a study with the key dump ($(B)/plan.mk, cmd_plan.c).
 * --info writes a one-row table of that mesh, from the store (columns study spec
 * quantity mesh nmesh surface sampler noise rho sigma noise_power h spacing seed
 * vertices interior min_angle max_angle): the report's caption of a mesh picture
 * reads it (TABLE-mesh.tsv).  --list prints the same row for every mesh of the
 * cell, so a study's key "dump = ... mesh=N" can name the mesh to draw.          */
#include "cmds.h"

#include "hx.h"
#include "num.h"
#include "out.h"
#include "run.h"
#include "store.h"

#include <getopt.h>
#include <libgen.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char dump_help[] =
    "usage: harness dump CELL [--mesh N] [-o DUMP.vtx] [--info MESH.tsv]\n"
    "       harness dump CELL --list\n"
    "The vertex dump of a cell (a per-vertex store written by 'harness run --cell'):\n"
    "per-face corners x y z error interior of mesh N (1-based, default 1) for\n"
    "'harness picture DUMP.vtx'.  The error is the cell's first quantity's, from the\n"
    "store; positions and triangles from the mesh, resampled from the study file\n"
    "(the mesh cache CELLDIR/meshes where it exists).  Written atomically.\n"
    "  --info MESH.tsv  a one-row table of mesh N (surface, sampler, h, vertices, ...)\n"
    "  --list           that row for every mesh of the cell, on standard output\n";

static const char info_header[] = "study\tspec\tquantity\tmesh\tnmesh\tsurface\tsampler\tnoise\trho\tsigma\t"
                                  "noise_power\th\tspacing\tseed\tvertices\tinterior\tmin_angle\tmax_angle\n";

/* The row of mesh sm (1-based number n) of the cell with header h. */
static void info_row(FILE *fp, const store_head *h, const store_mesh *sm, uint32_t n)
{
    int q0 = 0;
    while (q0 < Q_COUNT && !(h->quantities & (1u << q0)))
        q0++;
    size_t interior = 0;
    for (size_t v = 0; v < sm->nv; v++)
        interior += (sm->flags[v] & STORE_VFLAG) == 0;
    fprintf(fp, "%s\t%s\t%s\t%u\t%u\t%s\t%s\t%s\t%g\t%g\t%g\t%g\t%.6g\t%lu\t%zu\t%zu\t%.4f\t%.4f\n", h->study,
            h->label, q0 < Q_COUNT ? run_quantity_name(q0) : "none", n, h->nmesh, sm->surface, sm->sampler,
            sm->noise, sm->rho, sm->sigma, sm->power, sm->h, sm->spacing, sm->seed, sm->nv, interior,
            sm->q.min_angle, sm->q.max_angle);
}

/* --list (mesh_n 0: every mesh, to stdout) or --info (mesh mesh_n, to path). */
static int write_info(store_reader *r, uint32_t mesh_n, const char *path)
{
    out_file o;
    FILE *fp = stdout;
    if (path) {
        if (out_open(&o, path))
            return HX_EIO;
        fp = o.fp;
    }
    fputs(info_header, fp);
    store_mesh sm;
    memset(&sm, 0, sizeof sm);
    int rc = HX_OK;
    for (uint32_t i = 1; i <= r->h.nmesh && !rc; i++) {
        rc = store_next_mesh(r, &sm);
        if (!rc && (mesh_n == 0 || i == mesh_n))
            info_row(fp, &r->h, &sm, i);
        if (mesh_n && i == mesh_n)
            break;
    }
    store_mesh_free(&sm);
    if (!path)
        return rc;
    if (rc) {
        out_abort(&o);
        return rc;
    }
    return out_commit(&o);
}

static int dump_usage(const char *msg, const char *arg)
{
    HX_REPORT(HX_EINVAL, "dump: %s%s; see 'harness dump --help'", msg, arg);
    return 2;
}

int cmd_dump(int argc, char **argv)
{
    static const struct option opts[] = {{"mesh", required_argument, 0, 'm'},
                                         {"output", required_argument, 0, 'o'},
                                         {"info", required_argument, 0, 'i'},
                                         {"list", no_argument, 0, 'l'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    long mesh_n = 1;
    const char *output = NULL, *info = NULL;
    int c, list = 0;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'm':
            if (num_long("dump: --mesh", optarg, 1, 1L << 30, &mesh_n))
                return 1;
            break;
        case 'o': output = optarg; break;
        case 'i': info = optarg; break;
        case 'l': list = 1; break;
        case 'h': fputs(dump_help, stdout); return 0;
        case ':': return dump_usage("option needs a value: ", argv[optind - 1]);
        default: return dump_usage("unknown option ", argv[optind - 1]);
        }
    }
    if (optind != argc - 1)
        return dump_usage("give exactly one cell", "");
    if (list && (output || info))
        return dump_usage("--list prints to standard output; it takes no -o or --info", "");
    if (!output && !info && !list)
        return dump_usage("give the dump file with -o DUMP.vtx (or --info MESH.tsv, --list)", "");
    const char *cell = argv[optind];
    if ((output && out_same_file(cell, output)) || (info && out_same_file(cell, info))) {
        HX_REPORT(HX_EINVAL, "dump: %s names the cell itself", output && out_same_file(cell, output) ? output : info);
        return 1;
    }
    if (output && info && out_same_file(output, info)) {
        HX_REPORT(HX_EINVAL, "dump: -o and --info name the same file %s", output);
        return 1;
    }
    store_reader r;
    if (store_open(&r, cell))
        return 1;
    if (mesh_n > (long) r.h.nmesh) {
        store_close(&r);
        HX_REPORT(HX_EINVAL, "dump: --mesh %ld: %s has %u meshes", mesh_n, cell, r.h.nmesh);
        return 1;
    }
    if (list || (info && !output)) {
        int rl = write_info(&r, list ? 0 : (uint32_t) mesh_n, list ? NULL : info);
        store_close(&r);
        return rl ? 1 : 0;
    }
    char cdir[1100], tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", cell);
    snprintf(cdir, sizeof cdir, "%s/meshes", dirname(tmp));
    struct stat stt;
    int cached = stat(cdir, &stt) == 0 && S_ISDIR(stt.st_mode);
    out_file o;
    int rc = out_open(&o, output);
    if (!rc) {
        rc = store_write_dump(o.fp, &r, (uint32_t) mesh_n, NULL, cached ? cdir : NULL);
        if (rc)
            out_abort(&o);
        else
            rc = out_commit(&o);
    }
    store_close(&r);
    if (!rc && info) {   /* a second pass over the store for the mesh's row */
        rc = store_open(&r, cell);
        if (!rc) {
            rc = write_info(&r, (uint32_t) mesh_n, info);
            store_close(&r);
        }
    }
    return rc ? 1 : 0;
}
