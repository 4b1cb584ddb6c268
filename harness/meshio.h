/* meshio.h: triangle meshes from and to PLY, OFF and OBJ files.
 *
 * Reading (meshio_read, meshio_read_vprops) picks the format from the extension
 * (.ply .off .obj, any letter case; one table in meshio.c, one file per format:
 * mesh_ply.c, mesh_off.c, mesh_obj.c):
 *   PLY  ascii, binary_little_endian and binary_big_endian; element "vertex" with
 *        x y z of any scalar type (other properties are skipped, scalar or list);
 *        element "face" with a list "vertex_indices" (or "vertex_index") whose
 *        count and index types are integer; any other element is skipped.  Header
 *        lines of any length (up to 1 MiB), any number of elements and properties,
 *        at most 16 MiB of header.
 *   OFF  [ST][C][N]OFF (extra per-vertex numbers are ignored), then "nv nf ne", nv
 *        lines "x y z", nf lines "3 a b c" (0-based; trailing colour values
 *        ignored); "#" starts a comment.  "OFF BINARY" (Geomview's binary form:
 *        big-endian int32 counts and indices, float32 coordinates, per face an
 *        int32 colour count and that many float32) is read too.  4OFF and nOFF
 *        (homogeneous or n-dimensional vertices) are refused by name.
 *   OBJ  "v x y z" and "f a b c" lines with a, b, c of the forms i, i/t, i/t/n,
 *        i//n; 1-based, negative indices count back from the last vertex defined so
 *        far; a backslash at the end of a line continues it on the next; every
 *        other line (vt, vn, g, o, s, usemtl, ...) is ignored.
 * Numbers in text go through num.h: a value that is not a decimal number, is not
 * finite, overflows, or is a non-zero value below DBL_MIN (num.h's rule) is
 * refused, as is an index outside the int range (no wrap, no undefined negation).
 * Files are streamed, never read whole: the magic and the header are checked
 * first; the counts a header promises are compared with the size of a regular
 * file before anything is allocated (OFF and PLY), and arrays grow as data arrives
 * from a stream of unknown size (a pipe); a text file with a NUL byte is refused
 * at that line; at most HX_MESH_MAX_BYTES bytes are read (environment, default
 * 16 GiB), so /dev/zero or /dev/urandom fail fast and an endless stream stops.
 * The result is a manifold, consistently oriented triangle mesh with uv = NULL and
 * rings built (mesh_need_rings).  Anything else is rejected with one error line
 * "FILE[:LINE]: problem" (LINE for text formats), HX_EINVAL for bad content and
 * HX_EIO for a file that cannot be read, and *out = NULL (never a partial mesh):
 * an empty file or mesh, a truncated file, counts that disagree with the data, an
 * index out of range, a face that is not a triangle ("face N has K vertices; only
 * triangles are supported", N counted from 0), a face repeating a vertex, a
 * non-finite coordinate, an edge shared by more than two faces, two faces using an
 * edge in the same direction (inconsistent orientation), an unknown extension.
 * Vertices that are not manifold (two fans meeting at one vertex) are accepted
 * and flagged MESH_NONMANIFOLD by mesh_need_rings.
 *
 * Meshes from other tools (STL conversions above all) often store each triangle
 * with its own three vertices; such a "soup" passes the checks above trivially and
 * every vertex is a boundary vertex.  meshio_survey counts the usual defects and
 * meshio_weld merges vertices at the same position (mesh_clean.c); the welded
 * faces are checked again (non-manifold edges, orientation) and refused with the
 * same kind of message.
 *
 * Writing goes through out.h (temporary file, checked, synced, renamed), so a
 * failed write leaves no partial file; "-" writes to stdout.  meshio_put_ply and
 * meshio_put_off write to a stream the caller opened (out_open), for commands that
 * commit several outputs together (out_commit_all).                          */
#ifndef MESHIO_H
#define MESHIO_H

#include "mesh.h"

#include <stdio.h>

enum { MESHIO_DOUBLE = 0, MESHIO_UCHAR = 1, MESHIO_FLOAT = 2 };

/* One per-vertex PLY property: the value of vertex i is data[i * stride + offset]
 * (stride 0 means 1).  type MESHIO_DOUBLE writes "property double NAME";
 * MESHIO_UCHAR writes "property uchar NAME" with the value rounded and clamped
 * to 0..255 (NaN gives 0), for flags; MESHIO_FLOAT writes "property float NAME"
 * (the value rounded to float; MeshLab's "quality").  Names are single tokens (no white space);
 * MeshLab reads normals named nx ny nz.                                        */
typedef struct {
    const char *name;
    const double *data;
    int stride, offset;
    int type;
} meshio_vprop;

/* Write m as PLY: vertex element "x y z" (double) followed by props[0..nprops-1],
 * face element "property list uchar int vertex_indices".  Binary little endian,
 * or ascii (values printed with %.17g, so they read back exactly) when ascii != 0.
 * HX_OK, HX_EINVAL (bad property name or NULL data), HX_ENOMEM, HX_EIO.        */
int meshio_write_ply(const char *path, const mesh *m, const meshio_vprop *props, int nprops,
                     int ascii);

/* Write positions (%.17g) and faces as OFF.  HX_OK or HX_EIO. */
int meshio_write_off(const char *path, const mesh *m);

/* The same to an open stream fp (write errors are the stream's: out_commit finds
 * them); name is the file for messages.  HX_OK, HX_EINVAL (a bad property),
 * HX_ENOMEM.                                                                   */
int meshio_put_ply(FILE *fp, const char *name, const mesh *m, const meshio_vprop *props,
                   int nprops, int ascii);
int meshio_put_off(FILE *fp, const mesh *m);

/* Read a PLY, OFF or OBJ triangle mesh (see above) into a new mesh *out. */
int meshio_read(const char *path, mesh **out);

/* meshio_read, and also the scalar vertex properties called names[0..nnames-1]:
 * vals[k] gets a new array of nv doubles (the caller frees it), or NULL when the
 * file has no such vertex property (OFF and OBJ files never have any).  On error
 * every vals[k] is NULL.                                                         */
int meshio_read_vprops(const char *path, mesh **out, int nnames, const char *const *names,
                       double **vals);

/* Zero-area threshold of meshio_survey (relative to the squared longest edge). */
#define MESHIO_ZERO_AREA_EPSREL 1e-14

/* What meshio_survey counts (vertices unless named faces). */
typedef struct {
    size_t nv, nf;
    size_t interior;            /* vflag == 0 */
    size_t boundary;            /* MESH_BOUNDARY */
    size_t nonmanifold;         /* MESH_NONMANIFOLD */
    size_t isolated;            /* MESH_ISOLATED: unreferenced, in no face */
    size_t low_valence;         /* interior vertices with valence < 3 */
    size_t zero_area;           /* faces with |e1 x e2| <= 1e-14 (longest edge)^2 */
    size_t zero_area_vertices;  /* vertices of at least one zero-area face */
    size_t duplicate;           /* vertices at the position of a vertex with a smaller
                                   index: what meshio_weld would merge */
} meshio_stats;

/* Count the defects of m (rings built, e.g. by meshio_read) into *s.  A face is
 * zero-area when |(p1 - p0) x (p2 - p0)| <= MESHIO_ZERO_AREA_EPSREL * L^2 with L its
 * longest edge (its height is below 1e-14 L: zero up to rounding; an exactly
 * collinear or coincident triple always counts).  Positions are duplicates when
 * x, y and z are equal bit for bit (-0 equal to +0).  O(nv log nv + nf).
 * HX_OK or HX_ENOMEM.                                                            */
int meshio_survey(const mesh *m, meshio_stats *s);

/* Merge the vertices of m with identical positions (as in meshio_survey): each
 * welded vertex keeps the position (and uv, if any) of its first occurrence, the
 * first occurrences keep their order, faces are renumbered, and a face that then
 * repeats a vertex (a sliver with two coincident corners) is dropped.  The welded
 * faces must pass meshio_read's edge check: an edge shared by more than two faces
 * or used twice in one direction is refused, HX_EINVAL, with one message
 * "NAME: after welding duplicate vertices, edge A-B is shared by 3 faces (...)"
 * giving vertex and face numbers of the input; so is a weld that leaves no face.
 * On success the rings are rebuilt, *merged = nv before - nv after, *dropped = the
 * faces dropped, and input_vertex (NULL, or room for the input's nv ints) gets,
 * for each welded vertex j, the input index of its first occurrence.  Without
 * duplicates the mesh is unchanged (input_vertex[j] = j).  On any error (HX_EINVAL,
 * HX_ENOMEM) *m is left exactly as it was, and *merged = *dropped = 0.  name (may
 * be NULL) is the file name for messages.  O(nv log nv + nf).                 */
int meshio_weld(mesh *m, const char *name, int *input_vertex, size_t *merged, size_t *dropped);

#endif
