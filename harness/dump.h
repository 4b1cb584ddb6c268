/* dump.h: the study key dump (study_parse.c stores its text, cmd_plan.c makes the
 * rules, harness picture draws the panels; dump.c).  A header of its own so that
 * the study parser, which is numeric code, does not depend on the figures'
 * header.                                                                        */
#ifndef DUMP_H
#define DUMP_H

#include "run.h"

#include <stdint.h>

/* The mesh picture of a study: its key dump holds "SPEC [SPEC ...] [mesh=N]",
 * one panel per spec (specs as est_spec_list reads them, with the study's normals
 * as default source; each must be one of the study's specs, none twice, at most
 * DUMP_MAXSPEC), drawn on mesh N of the study (1-based, the order of
 * run_resample_mesh: surface, sampler, rho, sigma, noise power, size, seed;
 * default 1, as "harness dump --mesh N").  idx[k] = the index in x->spec of
 * panel k; *n panels (0 when the study has no dump key).  HX_EINVAL after one
 * line "WHERE: dump: ..." naming the bad spec or mesh.                          */
enum { DUMP_MAXSPEC = 4 };
int dump_spec_list(const run_exp *x, const char *where, int *idx, int *n, uint32_t *mesh_n);

#endif
