/* provenance.h: where a result came from -- the commit, the compiler and its flags,
 * the GSL version and the date -- for table headers, figure captions and the report.
 *
 *   commit    `git describe --always --tags --abbrev=12` of the source tree at build
 *             time, with "-dirty" when tracked files differ from HEAD; "unknown" when
 *             the tree is not the top of a git work tree (a tarball, a copy)
 *   compiler  the compiler's own version string (__VERSION__), e.g. "gcc 12.2.0"
 *   cflags    the make variable CFLAGS the harness was built with (optimisation,
 *             OpenMP, EXTRA_CFLAGS), "unknown" in a binary built without the
 *             generated object (bin/bench, the fuzz targets)
 *   gsl       the GSL library's run-time version (gsl_version); "2.7.1 (built with
 *             2.7)" when the headers were another version
 *   date      now, UTC, ISO 8601 (YYYY-MM-DDTHH:MM:SSZ); SOURCE_DATE_EPOCH (seconds
 *             since 1970, the reproducible-builds convention) replaces now when set
 *             to a valid integer, so a rebuilt report can be byte-identical
 * The commit and flags are baked in by scripts/provenance.mk, which writes
 * $(B)/gen/provenance_build.c and rewrites it only when its content changes; its
 * object is linked into bin/harness and bin/test (not a numeric object: no cell
 * reruns when the commit changes).                                               */
#ifndef PROVENANCE_H
#define PROVENANCE_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *commit, *compiler, *cflags;
    char gsl[48];
    char date[24];
} hx_prov;

/* Fill p (never fails; missing items are "unknown"). */
void prov_get(hx_prov *p);
/* One line into buf (truncated to cap):
 *   commit 42b3309a1c2d, gcc 12.2.0 -O2 -g -fopenmp, GSL 2.7.1, 2025-01-31T12:00:00Z
 * Returns the length the full line has (as snprintf).                            */
int prov_line(char *buf, size_t cap);
/* Write prefix, the line of prov_line and a newline to out; e.g.
 * prov_fprint(out, "# provenance: ") for a comment row that every table reader of the
 * harness skips (lines starting with '#'), or prov_fprint(out, "") for a caption. */
void prov_fprint(FILE *out, const char *prefix);

#endif
