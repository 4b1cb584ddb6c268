/* fuzz_off.c: libFuzzer target for the OFF reader alone (harness/mesh_off.c through
 * meshio_read_vprops): fuzz_mesh.c with FUZZ_FORMAT = 1, so the whole input is
 * the .off file and no input byte is spent on choosing the format.  The checks are
 * fuzz_mesh.c's.  Run by "make fuzz-long" (scripts/fuzz-long.mk); seeds in
 * corpus/off/, dictionary off.dict.                                                   */
#define FUZZ_FORMAT 1
#include "fuzz_mesh.c"
