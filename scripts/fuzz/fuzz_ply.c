/* fuzz_ply.c: libFuzzer target for the PLY reader alone (harness/mesh_ply.c through
 * meshio_read_vprops): fuzz_mesh.c with FUZZ_FORMAT = 0, so the whole input is
 * the .ply file and no input byte is spent on choosing the format.  The checks are
 * fuzz_mesh.c's.  Run by "make fuzz-long" (scripts/fuzz-long.mk); seeds in
 * corpus/ply/, dictionary ply.dict.                                                   */
#define FUZZ_FORMAT 0
#include "fuzz_mesh.c"
