/* cmd_dump.c: harness dump -- a cell's vertex dump (CELL.vtx), from its store.
 *
 *   harness dump CELL [--mesh N] -o DUMP.vtx
 *
 * Writes the vertex dump of mesh N (1-based, default 1: the study's first mesh) of
 * the cell: per-face corners x y z error interior, which "harness picture
 * DUMP.vtx" draws (format and sources: dump.c).  The errors come from the store,
 * the positions and triangles from the mesh resampled from the study file named
 * in the cell (the mesh cache CELLDIR/meshes where it exists, as make reproduce
 * keeps it): no estimator runs.  make reproduce writes CELL.vtx this way for the
 * mesh figure of a study with the key dump ($(B)/plan.mk, cmd_plan.c).          */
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
    "usage: harness dump CELL [--mesh N] -o DUMP.vtx\n"
    "The vertex dump of a cell (a per-vertex store written by 'harness run --cell'):\n"
    "per-face corners x y z error interior of mesh N (1-based, default 1) for\n"
    "'harness picture DUMP.vtx'.  The error is the cell's first quantity's, from the\n"
    "store; positions and triangles from the mesh, resampled from the study file\n"
    "(the mesh cache CELLDIR/meshes where it exists).  Written atomically.\n";

static int dump_usage(const char *msg, const char *arg)
{
    HX_REPORT(HX_EINVAL, "dump: %s%s; see 'harness dump --help'", msg, arg);
    return 2;
}

int cmd_dump(int argc, char **argv)
{
    static const struct option opts[] = {{"mesh", required_argument, 0, 'm'},
                                         {"output", required_argument, 0, 'o'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    long mesh_n = 1;
    const char *output = NULL;
    int c;
    optind = 0;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'm':
            if (num_long("dump: --mesh", optarg, 1, 1L << 30, &mesh_n))
                return 1;
            break;
        case 'o': output = optarg; break;
        case 'h': fputs(dump_help, stdout); return 0;
        case ':': return dump_usage("option needs a value: ", argv[optind - 1]);
        default: return dump_usage("unknown option ", argv[optind - 1]);
        }
    }
    if (optind != argc - 1)
        return dump_usage("give exactly one cell", "");
    if (!output)
        return dump_usage("give the dump file with -o DUMP.vtx", "");
    const char *cell = argv[optind];
    if (out_same_file(cell, output)) {
        HX_REPORT(HX_EINVAL, "dump: -o %s names the cell itself", output);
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
    return rc ? 1 : 0;
}
