#!/usr/bin/python3
"""vtk_curv.py: the VTK peer (scripts/peers/, docs/peers.md).  VTK 9's vtkCurvatures,
mean and Gaussian curvature, on an OFF triangle mesh.

    /usr/bin/python3 vtk_curv.py IN.off OUT.tsv TIMES.tsv

IN.off is read here (positions as doubles, in the file's order; VTK's own readers
are not used, so nothing is reordered, merged or converted to float) into a
vtkPolyData of triangles.  OUT.tsv has the header "vertex vtk_H vtk_K" (the columns
harness eval --values reads), one row per vertex.  TIMES.tsv: "name seconds
vertices", the wall time (time.perf_counter) of vtkCurvatures.Update() alone, once
per curvature type (vtk_H: the mean run, vtk_K: the Gaussian run); building the
polydata and writing are outside it.

What vtkCurvatures computes (VTK 9.1 documentation, "vtkCurvatures"):
  Gaussian: the angle defect (2 pi - sum of the angles at P) divided by one third
            of the area of P's faces (a barycentric area), per vertex.
  Mean:     from the dihedral angles of the edges at P: the sum over P's edges of
            length * dihedral angle, divided by one third of the area of P's
            faces, with VTK's factor; a different discretisation from the
            cotangent formula.
Sign: vtkCurvatures' mean curvature is positive where the surface bends away from
the face normal for counter-clockwise faces (checked on the exported unit sphere:
+1, docs/peers.md), i.e. already our convention; InvertMeanCurvature stays off.
Boundary vertices get whatever VTK writes (the metrics measure interior vertices
only)."""

import sys
import time


def fail(msg):
    sys.stderr.write("vtk_curv: %s\n" % msg)
    sys.exit(1)


def read_off(path):
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        fail("%s: cannot read (%s)" % (path, e.strerror))
    toks = []
    for line in text.splitlines():
        line = line.split("#", 1)[0]
        toks.extend(line.split())
    if not toks or toks[0] != "OFF":
        fail("%s: not an OFF file (no OFF magic)" % path)
    try:
        nv, nf = int(toks[1]), int(toks[2])
        pos = 4
        pts = [(float(toks[pos + 3 * i]), float(toks[pos + 3 * i + 1]), float(toks[pos + 3 * i + 2]))
               for i in range(nv)]
        pos += 3 * nv
        faces = []
        for i in range(nf):
            k = int(toks[pos])
            if k != 3:
                fail("%s: face %d is not a triangle" % (path, i))
            tri = (int(toks[pos + 1]), int(toks[pos + 2]), int(toks[pos + 3]))
            if min(tri) < 0 or max(tri) >= nv:
                fail("%s: face %d has a bad vertex index" % (path, i))
            faces.append(tri)
            pos += 4
    except (IndexError, ValueError):
        fail("%s: truncated or malformed OFF" % path)
    return pts, faces


def build_polydata(vtk, pts, faces):
    """The vtkPolyData of an OFF's points (doubles, as read) and triangles."""
    points = vtk.vtkPoints()
    points.SetDataTypeToDouble()
    points.SetNumberOfPoints(len(pts))
    for i, p in enumerate(pts):
        points.SetPoint(i, p)
    cells = vtk.vtkCellArray()
    for tri in faces:
        cells.InsertNextCell(3)
        for v in tri:
            cells.InsertCellPoint(v)
    poly = vtk.vtkPolyData()
    poly.SetPoints(points)
    poly.SetPolys(cells)
    return poly


def curvature_values(c, n, fail_with=fail):
    """The per-point curvatures of an updated vtkCurvatures c over n points (a list),
    or fail_with(reason) when it returned another point count or no scalars."""
    out = c.GetOutput()
    if out.GetNumberOfPoints() != n:
        fail_with("vtkCurvatures returned %d points for %d" % (out.GetNumberOfPoints(), n))
    arr = out.GetPointData().GetScalars()
    if arr is None:
        fail_with("vtkCurvatures returned no scalars")
    return [arr.GetValue(i) for i in range(n)]


def main():
    if len(sys.argv) != 4:
        sys.stderr.write("usage: vtk_curv.py IN.off OUT.tsv TIMES.tsv\n")
        sys.exit(2)
    try:
        import vtk
    except ImportError:
        fail("python3-vtk9 is not installed (apt-get install python3-vtk9)")
    pts, faces = read_off(sys.argv[1])
    poly = build_polydata(vtk, pts, faces)

    values, times = {}, {}
    for name, setter in (("vtk_H", "SetCurvatureTypeToMean"), ("vtk_K", "SetCurvatureTypeToGaussian")):
        c = vtk.vtkCurvatures()
        c.SetInputData(poly)
        getattr(c, setter)()
        t0 = time.perf_counter()
        c.Update()
        times[name] = time.perf_counter() - t0
        values[name] = curvature_values(c, len(pts))

    with open(sys.argv[2], "w") as f:
        f.write("vertex\tvtk_H\tvtk_K\n")
        for i in range(len(pts)):
            f.write("%d\t%s\t%s\n" % (i, repr(float(values["vtk_H"][i])), repr(float(values["vtk_K"][i]))))
    with open(sys.argv[3], "w") as f:
        f.write("name\tseconds\tvertices\n")
        for name in ("vtk_H", "vtk_K"):
            f.write("%s\t%.9g\t%d\n" % (name, times[name], len(pts)))


if __name__ == "__main__":
    main()
