#!/usr/bin/python3
"""bench_vtk.py: the VTK peer's timing for the side-by-side benchmark (make bench-peers,
scripts/peers/bench_peers.py, docs/peers.md "Side by side in make bench").

    /usr/bin/python3 bench_vtk.py IN.off OUT.tsv TIMES.tsv RUNS

The same library call as scripts/peers/vtk_curv.py (the studies' VTK driver, whose
OFF reader this uses: positions as doubles in the file's order, nothing merged or
reordered): vtkCurvatures, mean and Gaussian, on a vtkPolyData of the OFF's
triangles.  The polydata is built once and each curvature type runs RUNS times, each
time on a new vtkCurvatures (a filter that already ran would skip its Update), so a
1 M-vertex mesh is parsed once rather than RUNS times.
OUT.tsv: "vertex vtk_H vtk_K", the values of the last run (the columns harness eval
--values reads; every run computes the same values).
TIMES.tsv: "name run seconds vertices cpu_seconds", one row per type and run: the
wall time (time.perf_counter) of vtkCurvatures.Update() alone, as vtk_curv.py times
it (building the polydata, copying the scalars out and writing are outside it), and
the process's CPU time of the same call (time.process_time).
Exit status 0, 1 on a bad input or a VTK failure (one line on stderr), 2 usage."""

import os
import sys
import time

sys.dont_write_bytecode = True   # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def fail(msg):
    sys.stderr.write("bench_vtk: %s\n" % msg)
    sys.exit(1)


def main():
    if len(sys.argv) != 5:
        sys.stderr.write("usage: bench_vtk.py IN.off OUT.tsv TIMES.tsv RUNS\n")
        sys.exit(2)
    try:
        runs = int(sys.argv[4])
    except ValueError:
        runs = 0
    if not 1 <= runs <= 100:
        fail("RUNS '%s' is not an integer in [1, 100]" % sys.argv[4])
    try:
        import vtk
    except ImportError:
        fail("python3-vtk9 is not installed (apt-get install python3-vtk9)")
    import vtk_curv
    pts, faces = vtk_curv.read_off(sys.argv[1])
    poly = vtk_curv.build_polydata(vtk, pts, faces)

    values, times = {}, []
    for name, setter in (("vtk_H", "SetCurvatureTypeToMean"), ("vtk_K", "SetCurvatureTypeToGaussian")):
        for r in range(runs):
            c = vtk.vtkCurvatures()
            c.SetInputData(poly)
            getattr(c, setter)()
            t0, c0 = time.perf_counter(), time.process_time()
            c.Update()
            times.append((name, r + 1, time.perf_counter() - t0, time.process_time() - c0))
            if r == runs - 1:
                values[name] = vtk_curv.curvature_values(c, len(pts), fail)
            del c

    with open(sys.argv[2] + ".tmp", "w") as f:
        f.write("vertex\tvtk_H\tvtk_K\n")
        for i in range(len(pts)):
            f.write("%d\t%r\t%r\n" % (i, float(values["vtk_H"][i]), float(values["vtk_K"][i])))
    with open(sys.argv[3] + ".tmp", "w") as f:
        f.write("name\trun\tseconds\tvertices\tcpu_seconds\n")
        for n, r, s, c in times:
            f.write("%s\t%d\t%.9g\t%d\t%.9g\n" % (n, r, s, len(pts), c))
    os.replace(sys.argv[2] + ".tmp", sys.argv[2])
    os.replace(sys.argv[3] + ".tmp", sys.argv[3])

if __name__ == "__main__":
    main()
