/* fuzz_obj.c: libFuzzer target for the OBJ reader alone (harness/mesh_obj.c through
 * meshio_read_vprops): fuzz_mesh.c with FUZZ_FORMAT = 2, so the whole input is
 * the .obj file and no input byte is spent on choosing the format.  The checks are
 * fuzz_mesh.c's.  Run by "make fuzz-long" (scripts/fuzz-long.mk); seeds in
 * corpus/obj/, dictionary obj.dict.                                                   */
#define FUZZ_FORMAT 2
#include "fuzz_mesh.c"
