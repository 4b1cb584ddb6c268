#!/usr/bin/env python3
"""bench_peers.py: the peers timed beside our estimators on the same meshes in one run
(make bench-peers, which make bench runs when the peers are installed; docs/peers.md
"Side by side in make bench"; issue 16, "Side by side, in one run").

    bench_peers.py run --harness BIN/harness --bench BIN/bench --work DIR -o TABLE.tsv
                       [--cgal PROGRAM] [--figure OUT.png] [--surfaces expgraph,torus]
                       [--vertices N] [--runs R] [--peers cgal,vtk,meshlab]
                       [--cgal-stride S] [--meshlab-copies C] [--if-installed] [--keep]
    bench_peers.py meshlab IN.off OUTDIR RUNS     (MeshLab's part, under run's Xvfb)

run: for each surface (default the perturbed exp graph and the torus, rho = 0.3,
seed 1, grid sampler, h = sqrt(A / N) with A the parameter area: 12 for the exp
graph, 4 pi^2 for the torus, so about N = --vertices vertices, default 1e6) the mesh
is written once by "harness export" as a PLY with its truth and once as an OFF with
the same positions (%.17g, exact), and then, one after the other on that mesh:
  ours      bin/bench --mesh PLY --only SPECS --repeats R --clock wall: each of our
            estimators of the comparable pairs R times, one thread, the wall time of
            compute alone (exact normals from the PLY for those that take one)
  cgal      the CGAL driver (scripts/peers/cgal_jet.cpp) once, in its timing mode
            "--subset S R": after one mesh load, R passes over the fixed subset of
            every S-th vertex (--cgal-stride, default 20; 1 = every vertex), each the
            summed steady_clock time of Monge_via_jet_fitting::operator() over the
            subset, per degree, and the pass's CPU time (reading, the two-ring
            gathering and writing are outside them); time per vertex = pass / subset
            size.  A fit's cost depends only on its point set, so this estimates the
            full run's time per vertex (measured: docs/peers.md).  Its values are
            the subset's; the RMS is over the subset's vertices in the mask, and the
            mask's vertices outside it are not counted as non-finite (a column
            cgal_subset_H, 0 on the subset and nan elsewhere, scored with them, counts
            them); notes and peer_timed_vertices say so
  vtk       scripts/peers/bench_vtk.py: vtkCurvatures.Update() R times per type
            (time.perf_counter, as scripts/peers/vtk_curv.py), polydata built once
  meshlab   meshlabserver, which has no timer of its own (cmd_meshlab): per timed
            filter one run with C executions of it (--meshlab-copies, default 3; the
            filter takes 1.4 to 4.3 s per execution at 1e6 vertices, the duplicate's
            run-to-run jitter 0.07 s, so three give the time to about 1%; the last after a
            "Duplicate Current layer", both layers saved: they give the values, H
            and K for the principal-directions filter) and, before and after them,
            two runs of the duplicate alone (wall(0)); the time per filter is
            (wall(C) - median wall(0)) / C: C executions in one process, start-up,
            load and saves cancelled; six runs per mesh.  Its spread is the range
            that the wall(0) jitter leaves: (wall(C) - min wall(0)) / (wall(C) - max
            wall(0)).  The child's CPU time (os.wait4) gives the same difference in
            CPU seconds (notes, peer_cpu_ns_per_vertex).
Every value file is scored by "harness eval --mesh PLY --truth --values V
--values-rings K" (K = the peer's support: 2 for CGAL and MeshLab's quadric fit, 1
otherwise) and ours by "harness eval --truth --estimators": the RMS error of H or K
over each method's complete-support mask, with the count of non-finite estimates.
TABLE: one row per comparable pair and quantity (PAIRS), columns COLUMNS; ratio =
peer median / ours median (above 1: ours is faster); a "# provenance:" line (from
bin/bench) and a "# bench-peers:" line (machine, load average before and after,
runs, clocks).  A peer that is not installed gives rows with status "missing"; one
that fails "crashed" / "garbage" / "wrong vertex count" / "unscored" (peers.py's
statuses); their numbers are "-", the other peers go on.  Beside the wall-clock
ratio, cpu_ratio compares the peers' CPU times (VTK: time.process_time around
Update(); MeshLab: the child's CPU time, same difference; CGAL: the driver's
CLOCK_PROCESS_CPUTIME_ID per pass) with our median CPU time of the same runs: on a
loaded machine, where wall clocks count the time a process waits for a core, it is
the steadier of the two.  --figure: time per vertex
against RMS error on the exp graph (scripts/peers/bench_peers.gp), PNG and PDF.
--if-installed: when scripts/peers/setup.sh --check says a peer package is missing
(or HX_NO_PEERS is set), print one line saying the peer timing was skipped and how
to get it, write nothing and exit 0.  The meshes and value files in the work
directory (about 1 GB per surface at 1e6 vertices) are removed after each surface
unless --keep; the times and score tables stay.
Exit status 0 when the table was written (whatever the rows' status), 1 on a usage,
harness or bench error (nothing written)."""

import math
import os
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True   # no __pycache__ in the source tree
sys.path.insert(0, HERE)
import peers  # noqa: E402  (the studies' peer code: PLY reader, value-file checks, statuses, run_peer)

AREA = {"expgraph": 12.0, "torus": 4.0 * math.pi ** 2}
# (peer values NAME, quantity, ours, the peer's timing key, peer group, support rings)
PAIRS = [
    ("cgal_jet3", "H", "jet3", "cgal_jet3", "cgal", 2),
    ("cgal_jet3", "K", "jet3", "cgal_jet3", "cgal", 2),
    ("cgal_jet2", "H", "jet2", "cgal_jet2", "cgal", 2),
    ("cgal_jet2", "K", "jet2", "cgal_jet2", "cgal", 2),
    ("vtk", "H", "cotan_mixed", "vtk_H", "vtk", 1),
    ("vtk", "K", "angle_defect_barycentric", "vtk_K", "vtk", 1),
    ("vtk", "K", "angle_defect_mixed", "vtk_K", "vtk", 1),
    ("meshlab_discrete", "H", "cotan_mixed", "meshlab_discrete_H", "meshlab", 1),
    ("meshlab_discrete", "K", "angle_defect_mixed", "meshlab_discrete_K", "meshlab", 1),
    ("meshlab_taubin", "H", "taubin", "meshlab_taubin", "meshlab", 1),
    ("meshlab_taubin", "K", "taubin", "meshlab_taubin", "meshlab", 1),
    ("meshlab_quadric", "H", "quadric", "meshlab_quadric", "meshlab", 2),
    ("meshlab_quadric", "K", "quadric", "meshlab_quadric", "meshlab", 2),
]
COLUMNS = ("surface", "vertices", "peer", "ours", "quantity", "peer_ns_per_vertex", "ours_ns_per_vertex", "ratio",
           "runs", "peer_spread", "ours_spread", "peer_rms", "ours_rms", "status", "peer_ns_min", "peer_ns_max",
           "ours_ns_min", "ours_ns_max", "peer_nonfinite", "ours_nonfinite", "peer_timer", "peer_cpu_ns_per_vertex",
           "ours_cpu_ns_per_vertex", "cpu_ratio", "notes", "peer_timed_vertices")
TIMER = {"cgal": "steady_clock around each Monge_via_jet_fitting call, summed, every %(cgal_stride)d-th vertex",
         "vtk": "perf_counter around vtkCurvatures.Update()",
         "meshlab": "(wall(R filters) - median wall(no filter)) / R, one process"}
# MeshLab runs: NAME -> (script, method, {quantity: CurvColorMethod or CurvatureType})
MESHLAB = [("meshlab_discrete", "discrete.mlx", 0, {"H": 0, "K": 1}),
           ("meshlab_taubin", "principal.mlx", 0, {"H": 0, "K": 1}),
           ("meshlab_quadric", "principal.mlx", 3, {"H": 0, "K": 1})]


def fail(msg):
    sys.stderr.write("bench-peers: %s\n" % msg)
    sys.exit(1)


def say(msg):
    sys.stderr.write("bench-peers: %s\n" % msg)
    sys.stderr.flush()


def loadavg():
    try:
        return open("/proc/loadavg").read().split()[0]
    except OSError:
        return "?"


def run(cmd, what):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if r.returncode != 0:
        fail("%s: %s" % (what, r.stderr.decode("utf-8", "replace").strip()[-400:]))
    return r


def read_rows(path):
    """Rows of a TSV with a header (lines starting with # skipped) as dicts."""
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if l.strip() and not l.startswith("#")]
    hdr = lines[0].split("\t")
    return [dict(zip(hdr, l.split("\t"))) for l in lines[1:]]


def fmt(x, spec="%.4g"):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) else spec % x


# ---- scoring ----------------------------------------------------------------------
def score(harness, ply, work, tag, values=None, rings=1, estimators=None):
    """{(name, quantity): (rms, nonfinite)} from harness eval --truth."""
    table = os.path.join(work, "score-%s.tsv" % tag)
    args = [harness, "eval", "--mesh", ply, "--truth", "--table", table, "--quiet"]
    if values:
        args += ["--values", values, "--values-rings", str(rings)]
    if estimators:
        args += ["--estimators", ",".join(estimators)]
    r = subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    if r.returncode != 0:
        raise peers.PeerError("unscored", "harness eval: " + r.stderr.decode("utf-8", "replace").strip()[:300])
    return {(w["estimator"], w["quantity"]): (float(w["rms"]), w["nonfinite"], w["measured"]) for w in read_rows(table)}


def split_values(tsv, names, out):
    """The H and K columns of the given NAMEs of a peer's value file, as one file."""
    with open(tsv) as f, open(out, "w") as o:
        hdr = f.readline().rstrip("\n").split("\t")
        keep = [0] + [i for i, c in enumerate(hdr) if any(c in (n + "_H", n + "_K") for n in names)]
        o.write("\t".join(hdr[i] for i in keep) + "\n")
        for line in f:
            w = line.rstrip("\n").split("\t")
            o.write("\t".join(w[i] for i in keep) + "\n")
    return out


# ---- the peers ----------------------------------------------------------------------
def peer_cgal(opts, off, nv, work, R):
    """{key: [seconds per vertex, per run], key:cpu: [...]}, value files, {"timed": vertices
    per timed run, "subset": True}: one driver process (cgal_jet --subset STRIDE R),
    R passes over every STRIDE-th vertex after one mesh load."""
    prog = opts["cgal"]
    if os.environ.get("HX_NO_PEERS") or not prog or not os.access(prog, os.X_OK):
        raise peers.PeerError("missing", "CGAL driver not built (libcgal-dev libeigen3-dev; make peers)")
    S = opts["cgal_stride"]
    tsv, tim = os.path.join(work, "cgal.tsv"), os.path.join(work, "cgal-times.tsv")
    peers.run_peer([prog, off, tsv, tim, "--subset", str(S), str(R)], "cgal_jet")
    times, nsub = {}, None
    try:
        for w in read_rows(tim):
            n = int(w["vertices"])
            if n < 1 or (nsub is not None and n != nsub) or int(w["stride"]) != S:
                raise ValueError
            nsub = n
            times.setdefault(w["name"], []).append(float(w["seconds"]) / n)
            times.setdefault(w["name"] + ":cpu", []).append(float(w["cpu_seconds"]) / n)
    except (OSError, KeyError, ValueError, IndexError):
        raise peers.PeerError("garbage", "%s: unreadable times" % tim)
    if nsub != (nv + S - 1) // S:
        raise peers.PeerError("garbage", "%s: %s subset vertices, not %d" % (tim, nsub, (nv + S - 1) // S))
    # H and K only (the pairs' quantities), checked as peers.py checks a value file,
    # and cgal_subset_H: 0 on the subset, nan elsewhere, whose non-finite count is the
    # number of the mask's vertices outside the subset (subtracted from CGAL's)
    vals = split_values(tsv, ["cgal_jet2", "cgal_jet3"], os.path.join(work, "values-cgal.tsv"))
    peers.check_values(vals, nv)
    if S > 1:
        with open(vals) as f, open(vals + ".tmp", "w") as o:
            o.write(f.readline().rstrip("\n") + "\tcgal_subset_H\n")
            for i, line in enumerate(f):
                o.write(line.rstrip("\n") + ("\t0\n" if i % S == 0 else "\tnan\n"))
        os.replace(vals + ".tmp", vals)
    return times, {2: vals}, {"timed": nsub, "subset": S > 1}


def peer_vtk(opts, off, nv, work, R):
    py = peers.vtk_python() if not os.environ.get("HX_NO_PEERS") else None
    if not py:
        raise peers.PeerError("missing", "python3-vtk9 not installed")
    tsv, tim = os.path.join(work, "vtk.tsv"), os.path.join(work, "vtk-times.tsv")
    peers.run_peer([py, os.path.join(HERE, "bench_vtk.py"), off, tsv, tim, str(R)], "bench_vtk")
    peers.check_values(tsv, nv)
    times = {}
    try:
        for w in read_rows(tim):
            times.setdefault(w["name"], []).append(float(w["seconds"]) / nv)
            times.setdefault(w["name"] + ":cpu", []).append(float(w["cpu_seconds"]) / nv)
    except (OSError, KeyError, ValueError, IndexError):
        raise peers.PeerError("garbage", "%s: unreadable times" % tim)
    return times, {1: tsv}, {"timed": nv}


def peer_meshlab(opts, off, nv, work, R):
    ml = shutil.which(os.environ.get("MESHLABSERVER", "meshlabserver")) if not os.environ.get("HX_NO_PEERS") else None
    if not ml:
        raise peers.PeerError("missing", "meshlab not installed")
    peers.start_xvfb()   # one X server for every MeshLab run of this process (peers.py)
    cmd = [sys.executable, os.path.abspath(__file__), "meshlab", off, work, str(opts["meshlab_copies"])]
    peers.run_peer(cmd, "meshlab")
    v1 = os.path.join(work, "meshlab-1.tsv")
    v2 = os.path.join(work, "meshlab-2.tsv")
    peers.check_values(v1, nv)
    peers.check_values(v2, nv)
    times, notes = {}, {}
    for w in read_rows(os.path.join(work, "meshlab-times.tsv")):
        times[w["name"]] = w
    notes["timed"] = nv
    return times, {1: v1, 2: v2}, notes


def meshlab_run(off, work, tag, filters, layers):
    """(quality lists of layers 0 .. layers-1, wall seconds, CPU seconds) of one
    meshlabserver run of the script made of `filters` (<filter> elements,
    peers.meshlab_filter) saving each layer's vertex quality (-o -l k -m vq, binary
    PLY); the CPU time is the child's (os.wait4).  Reading the outputs is after the
    timed wait."""
    exe = os.environ.get("MESHLABSERVER", "meshlabserver")
    mlx = os.path.join(work, "b_%s.mlx" % tag)
    peers.meshlab_write_script(mlx, filters)
    outs = [os.path.join(work, "b_%s_%d.ply" % (tag, k)) for k in range(layers)]
    cmd = [exe, "-i", off]
    for k, o in enumerate(outs):
        if os.path.exists(o):
            os.remove(o)
        cmd += ["-o", o, "-l", str(k), "-m", "vq"]
    log = open(os.path.join(work, "meshlab.log"), "ab")
    t0 = time.perf_counter()
    try:
        p = subprocess.Popen(cmd + ["-s", mlx], stdout=log, stderr=log)
    except FileNotFoundError:
        raise peers.PeerError("missing", "%s not found" % exe)
    _, status, ru = os.wait4(p.pid, 0)
    p.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t0
    log.close()
    if p.returncode != 0:
        raise peers.PeerError("crashed", "meshlabserver: exit status %d (%s)" % (p.returncode, mlx))
    with open(off) as f:
        f.readline()
        nv = int(f.readline().split()[0])
    qs = [peers.meshlab_read(o, nv)[1] for o in outs]   # (checks the count; removes the file)
    return qs, wall, ru.ru_utime + ru.ru_stime


def cmd_meshlab(argv):
    """bench_peers.py meshlab IN.off OUTDIR RUNS: MeshLab's values (OUTDIR/meshlab-1.tsv:
    the one-ring filters, meshlab-2.tsv: the quadric fit) and times
    (OUTDIR/meshlab-times.tsv: name wall0 wallN cpu0 cpuN copies seconds lo hi
    cpu_seconds wall0_runs), from six meshlabserver runs, each loading IN.off:
      base     twice (first and last): "Duplicate Current layer" alone, saving both
               layers' quality (wall0, cpu0)
      timed    per timed filter F (discrete Mean, discrete Gaussian, Taubin, quadric
               fit) C = max(RUNS, 2) executions: C - 1 copies of F, the duplicate,
               one more copy of F, saving both layers (wallN, cpuN); for the
               principal-directions filter (which computes k1 and k2 whatever it
               writes to quality) the last copy writes the Gaussian curvature and
               the others the mean, so layer 0 holds H and layer 1 K; for the
               discrete filter both layers hold the timed setting's quantity
    seconds = (wallN - median wall0) / C: C executions of F in one process, the
    start-up, the load, the duplicate and the saves cancelled; lo and hi with the
    larger and the smaller wall0; cpu_seconds the same difference of the child's
    CPU time.  Every value comes from a timed run (layers checked by peers.py's
    test meshlab_layers to equal single-filter runs bit for bit)."""
    if len(argv) != 3:
        fail("usage: bench_peers.py meshlab IN.off OUTDIR RUNS")
    off, work, R = argv[0], argv[1], int(argv[2])
    C = max(R, 2)
    with open(off) as f:
        f.readline()
        nv = int(f.readline().split()[0])
    cols, trows = {}, []
    dup = peers.meshlab_filter("duplicate.mlx")
    try:
        w0, c0, runs = [], [], []
        _, wall, cpu = meshlab_run(off, work, "base", [dup], 2)
        w0.append(wall)
        c0.append(cpu)
        for name, tmpl, method, qs in MESHLAB:
            # discrete: Mean and Gaussian are two filter settings, each timed; the
            # principal-directions filter computes everything once, timed once.
            if tmpl == "discrete.mlx":
                plan = [(name + "_" + qn, qt, qt, (name + "_" + qn,)) for qn, qt in qs.items()]
            else:
                plan = [(name, qs["H"], qs["K"], (name + "_H", name + "_K"))]
            for key, qa, qb, names in plan:
                fa, fb = peers.meshlab_filter(tmpl, method, qa), peers.meshlab_filter(tmpl, method, qb)
                q, walln, cpun = meshlab_run(off, work, "time", [fa] * (C - 1) + [dup, fb], 2)
                for k, n in enumerate(names):
                    cols[n] = q[k]
                runs.append((key, walln, cpun))
        _, wall, cpu = meshlab_run(off, work, "base", [dup], 2)
        w0.append(wall)
        c0.append(cpu)
        med0, cmed0 = statistics.median(w0), statistics.median(c0)
        for key, walln, cpun in runs:
            trows.append((key, med0, walln, cmed0, cpun, C, (walln - med0) / C, (walln - max(w0)) / C,
                          (walln - min(w0)) / C, (cpun - cmed0) / C, ",".join("%.3f" % w for w in w0)))
    except peers.PeerError as e:
        sys.stderr.write("bench-peers: meshlab: %s\n" % e.detail)
        sys.exit({"crashed": 3, "garbage": 4, "wrong vertex count": 5, "missing": 6}.get(e.status, 1))
    for path, names in ((os.path.join(work, "meshlab-1.tsv"), ["meshlab_discrete", "meshlab_taubin"]),
                        (os.path.join(work, "meshlab-2.tsv"), ["meshlab_quadric"])):
        keys = [n + "_" + q for n in names for q in ("H", "K")]
        with open(path + ".tmp", "w") as f:
            f.write("vertex\t" + "\t".join(keys) + "\n")
            for i in range(nv):
                f.write("%d\t%s\n" % (i, "\t".join(repr(float(cols[k][i])) for k in keys)))
        os.replace(path + ".tmp", path)
    with open(os.path.join(work, "meshlab-times.tsv"), "w") as f:
        f.write("name\twall0\twallN\tcpu0\tcpuN\tcopies\tseconds\tlo\thi\tcpu_seconds\twall0_runs\n")
        for t in trows:
            f.write("%s\t%.6f\t%.6f\t%.6f\t%.6f\t%d\t%.6f\t%.6f\t%.6f\t%.6f\t%s\n" % t)


# ---- one surface ---------------------------------------------------------------------
def bench_surface(opts, surface, out_rows, fig_points):
    R, N = opts["runs"], opts["vertices"]
    work = os.path.join(opts["work"], surface)
    os.makedirs(work, exist_ok=True)
    h = "%.8g" % math.sqrt(AREA[surface] / N)
    ply, off = os.path.join(work, "mesh.ply"), os.path.join(work, "mesh.off")
    common = ["export", "--surface", surface, "--sampler", "grid", "--h", h, "--rho", "0.3", "--seed", "1"]
    said = run([opts["harness"]] + common + ["-o", ply], "harness export").stderr.decode()
    run([opts["harness"]] + common + ["--format", "off", "-o", off], "harness export")
    with open(off) as f:
        f.readline()
        nv = int(f.readline().split()[0])
    say("%s: %s" % (surface, said.strip()))

    ours = sorted({p[2] for p in PAIRS})
    btab = os.path.join(work, "ours-times.tsv")
    t0 = time.time()
    run([opts["bench"], "--mesh", ply, "--only", ",".join(ours), "--repeats", str(R), "--clock", "wall",
         "-o", btab], "bench --mesh")
    with open(btab) as f:
        prov = [l.rstrip("\n") for l in f if l.startswith("# provenance:")]
    if prov and not opts.get("prov"):
        opts["prov"] = prov[0]
    otime = {w["estimator"]: w for w in read_rows(btab)}
    oscore = score(opts["harness"], ply, work, "ours", estimators=ours)
    say("%s: ours timed and scored in %.0f s" % (surface, time.time() - t0))

    results = {}
    for group, fn in (("cgal", peer_cgal), ("vtk", peer_vtk), ("meshlab", peer_meshlab)):
        if group not in opts["peers"]:
            continue
        t0 = time.time()
        try:
            times, values, info = fn(opts, off, nv, work, R)
            sc = {}
            for rings, v in values.items():
                sc.update(score(opts["harness"], ply, work, "%s-%d" % (group, rings), values=v, rings=rings))
            if info.get("subset"):   # CGAL on every STRIDE-th vertex: the mask's others are not evaluated
                off_subset = int(sc.pop(("cgal_subset", "H"))[1])
                sc = {k: (v[0], str(int(v[1]) - off_subset), str(int(v[2]) - off_subset)) for k, v in sc.items()}
            results[group] = ("ok", "", times, sc, info)
            say("%s: %s in %.0f s (load average %s)" % (surface, group, time.time() - t0, loadavg()))
        except peers.PeerError as e:
            results[group] = (e.status, e.detail, {}, {}, {})
            say("%s: %s: %s: %s" % (surface, group, e.status, e.detail))

    for name, q, our, key, group, rings in PAIRS:
        if group not in opts["peers"]:
            continue
        status, detail, times, sc, info = results[group]
        row = {c: "-" for c in COLUMNS}
        row.update({"surface": surface, "vertices": str(nv), "peer": name, "ours": our, "quantity": q,
                    "status": status, "peer_timer": TIMER[group] % opts, "notes": detail[:200] or "-",
                    "peer_timed_vertices": str(info.get("timed", "-"))})
        ot = otime.get(our)
        if ot:
            row.update({"ours_ns_per_vertex": ot["ns_per_vertex_median"], "ours_ns_min": ot["ns_per_vertex_min"],
                        "ours_ns_max": ot["ns_per_vertex_max"], "runs": ot["repeats"],
                        "ours_cpu_ns_per_vertex": ot.get("cpu_ns_per_vertex_median", "-")})
            try:
                row["ours_spread"] = fmt(float(ot["ns_per_vertex_max"]) / float(ot["ns_per_vertex_min"]), "%.3f")
            except (ValueError, ZeroDivisionError):
                pass
        if (our, q) in oscore:
            row["ours_rms"], row["ours_nonfinite"] = "%.6e" % oscore[(our, q)][0], oscore[(our, q)][1]
        if status == "ok":
            if group == "meshlab":
                t = times.get(key)
                if t is None:
                    row["status"] = "garbage"
                else:
                    med, lo, hi = float(t["seconds"]), float(t["lo"]), float(t["hi"])
                    row.update({"peer_ns_per_vertex": fmt(1e9 * med / nv), "peer_ns_min": fmt(1e9 * lo / nv),
                                "peer_ns_max": fmt(1e9 * hi / nv), "runs": "%s" % t["copies"]})
                    row["peer_spread"] = fmt(hi / lo, "%.3f") if lo > 0 else "-"
                    row["notes"] = ("%s filters in one process; wall(no filter) runs %s s, wall(%s) %s s; CPU: "
                                    "%.4g ns per vertex" % (t["copies"], t["wall0_runs"], t["copies"], t["wallN"],
                                                            1e9 * float(t["cpu_seconds"]) / nv))
                    row["peer_cpu_ns_per_vertex"] = fmt(1e9 * float(t["cpu_seconds"]) / nv)
                    if not lo > 0:
                        row["status"] = "unreliable (per-filter time below the start-up jitter)"
            else:
                ts = sorted(times.get(key, []))
                if len(ts) < 1:
                    row["status"] = "garbage"
                else:
                    med = statistics.median(ts)   # seconds per vertex (of the timed vertices)
                    row.update({"peer_ns_per_vertex": fmt(1e9 * med), "peer_ns_min": fmt(1e9 * ts[0]),
                                "peer_ns_max": fmt(1e9 * ts[-1])})
                    row["peer_spread"] = fmt(ts[-1] / ts[0], "%.3f") if ts[0] > 0 else "-"
                    if ot and ot["repeats"] != str(len(ts)):
                        row["runs"] = "%d/%s" % (len(ts), ot["repeats"])
                    if times.get(key + ":cpu"):
                        row["peer_cpu_ns_per_vertex"] = fmt(1e9 * statistics.median(times[key + ":cpu"]))
                    if info.get("subset"):
                        row["notes"] = ("timed on the %s vertices 0, %d, 2 x %d, ... (one process, %d passes); "
                                        "peer_rms over the %s of them in the complete-support mask"
                                        % (info["timed"], opts["cgal_stride"], opts["cgal_stride"], len(ts),
                                           sc.get((name, q), ("", "", "?"))[2]))
            if (name, q) in sc:
                row["peer_rms"], row["peer_nonfinite"] = "%.6e" % sc[(name, q)][0], sc[(name, q)][1]
            try:
                if row["status"] == "ok":
                    row["ratio"] = fmt(float(row["peer_ns_per_vertex"]) / float(row["ours_ns_per_vertex"]), "%.3f")
            except (ValueError, ZeroDivisionError):
                pass
            try:
                if row["status"] == "ok":
                    row["cpu_ratio"] = fmt(float(row["peer_cpu_ns_per_vertex"]) / float(row["ours_cpu_ns_per_vertex"]),
                                           "%.3f")
            except (ValueError, ZeroDivisionError):
                pass
        out_rows.append(row)
        if surface == "expgraph":
            fig_points.append(row)
    if not opts["keep"]:   # the meshes and value files (about 1 GB at 1e6 vertices)
        for f in os.listdir(work):
            if f.endswith((".ply", ".off")) or (f.endswith(".tsv") and "times" not in f and not f.startswith("score")):
                os.remove(os.path.join(work, f))


# ---- the figure ------------------------------------------------------------------------
def figure(opts, points, nv):
    """Time per vertex against RMS error, one point per method and quantity (ours
    once each, every peer), panels H and K; scripts/peers/bench_peers.gp."""
    data = os.path.join(opts["work"], "front.tsv")
    seen, pts = set(), []
    for r in points:
        for who, ns, rms, label in (("ours", r["ours_ns_per_vertex"], r["ours_rms"], r["ours"]),
                                    ("peer", r["peer_ns_per_vertex"], r["peer_rms"], r["peer"])):
            if (who, label, r["quantity"]) in seen:
                continue
            try:
                x, y = float(ns), float(rms)
            except ValueError:
                continue
            if not (x > 0 and y > 0):
                continue
            seen.add((who, label, r["quantity"]))
            pts.append([r["quantity"], who, label, x, y])
    # axis ranges (shared x, one y range per panel) with room for the labels, and
    # label positions: beside the point (right, left, above, below, diagonals),
    # the first whose text box (estimated from the panel's scale: about 7 by 14
    # pixels a character on a 640 by 540 pixel plot) overlaps no point and no label
    # placed before, else the one overlapping least.
    lg = math.log10
    xs = [lg(p[3]) for p in pts] or [1.0, 2.0]
    xlo, xhi = math.floor(min(xs) - 0.15), math.ceil(max(xs) + 0.6)
    ranges = [xlo, xhi]
    for q in ("H", "K"):
        ys = [lg(p[4]) for p in pts if p[0] == q] or [-3.0, -1.0]
        ylo, yhi = min(ys) - 0.25, max(ys) + 0.25
        if yhi - ylo < 1.0:
            ylo, yhi = (ylo + yhi) / 2 - 0.5, (ylo + yhi) / 2 + 0.5
        ranges += [ylo, yhi]
        cw, ch = (xhi - xlo) * 7.0 / 640.0, (yhi - ylo) * 14.0 / 540.0
        mine = [p for p in pts if p[0] == q]
        boxes = [(lg(p[3]) - cw / 2, lg(p[3]) + cw / 2, lg(p[4]) - ch / 2, lg(p[4]) + ch / 2) for p in mine]

        def overlap(a, b):
            return max(0.0, min(a[1], b[1]) - max(a[0], b[0])) * max(0.0, min(a[3], b[3]) - max(a[2], b[2]))
        for k, p in enumerate(sorted(mine, key=lambda p: (p[3], p[4]))):
            x, y, w = lg(p[3]), lg(p[4]), cw * (len(p[2]) + 1)
            best = None
            for align, bx, by in (("left", x + 0.9 * cw, y), ("right", x - 0.9 * cw, y), ("center", x, y + ch),
                                  ("center", x, y - ch), ("left", x + 0.6 * cw, y + 0.8 * ch),
                                  ("left", x + 0.6 * cw, y - 0.8 * ch), ("right", x - 0.6 * cw, y + 0.8 * ch),
                                  ("right", x - 0.6 * cw, y - 0.8 * ch), ("center", x, y + 2 * ch),
                                  ("center", x, y - 2 * ch)):
                x0 = bx if align == "left" else bx - w if align == "right" else bx - w / 2
                box = (x0, x0 + w, by - ch / 2, by + ch / 2)
                own = (x - cw / 2, x + cw / 2, y - ch / 2, y + ch / 2)
                cost = sum(overlap(box, b) for b in boxes if b != own)
                cost += 10.0 * (max(0.0, xlo - box[0]) + max(0.0, box[1] - xhi))
                if best is None or cost < best[0] - 1e-12:
                    best = (cost, align, bx, by, box)
                if cost == 0.0:
                    break
            boxes.append(best[4])
            p += [best[1], 10 ** best[2], 10 ** best[3]]
    with open(data, "w") as f:
        f.write("quantity\twho\tlabel\tns\trms\talign\tlx\tly\n")
        for p in pts:
            f.write("%s\t%s\t%s\t%.6g\t%.6g\t%s\t%.6g\t%.6g\n" % tuple(p))
    png = opts["figure"]
    pdf = png[:-4] + ".pdf" if png.endswith(".png") else png + ".pdf"
    title = "speed against accuracy: perturbed exp graph (rho = 0.3, grid), %d vertices, one thread" % nv
    r = subprocess.run(["gnuplot", "-c", os.path.join(HERE, "bench_peers.gp"), data, png + ".tmp.png",
                        pdf + ".tmp.pdf", title, " ".join("%.4f" % v for v in ranges)],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    tmps = (png + ".tmp.png", pdf + ".tmp.pdf")
    bad = [f for f in tmps if not os.path.exists(f) or os.path.getsize(f) == 0]
    if r.returncode != 0 or bad:
        for f in tmps:
            if os.path.exists(f):
                os.remove(f)
        if r.returncode != 0:
            fail("gnuplot: %s" % r.stderr.decode("utf-8", "replace").strip()[-300:])
        fail("gnuplot (scripts/peers/bench_peers.gp) wrote no %s" % bad[0])
    os.replace(png + ".tmp.png", png)
    os.replace(pdf + ".tmp.pdf", pdf)
    say("wrote %s and %s (%d points)" % (png, pdf, len(pts)))


# ---- run -----------------------------------------------------------------------------
def cmd_run(argv):
    opts = {"harness": None, "bench": None, "work": None, "o": None, "cgal": None, "figure": None,
            "surfaces": "expgraph,torus", "vertices": "1e6", "runs": "5", "peers": "cgal,vtk,meshlab",
            "cgal-stride": "20", "meshlab-copies": "3"}
    check, i = False, 0
    opts["keep"] = False
    while i < len(argv):
        a = argv[i]
        if a == "--if-installed":
            check = True
            i += 1
        elif a == "--keep":
            opts["keep"] = True
            i += 1
        elif a in ("--harness", "--bench", "--work", "-o", "--cgal", "--figure", "--surfaces", "--vertices",
                   "--runs", "--peers", "--cgal-stride", "--meshlab-copies"):
            if i + 1 >= len(argv):
                fail("%s needs a value" % a)
            opts[a.lstrip("-")] = argv[i + 1]
            i += 2
        else:
            fail("unknown argument %s (see the top of %s)" % (a, __file__))
    if not opts["harness"] or not opts["bench"] or not opts["work"] or not opts["o"]:
        fail("usage: bench_peers.py run --harness BIN --bench BIN --work DIR -o TABLE [--cgal PROG] "
             "[--figure OUT.png] [--surfaces LIST] [--vertices N] [--runs R] [--peers LIST] [--if-installed]")
    if check:
        r = subprocess.run(["sh", os.path.join(HERE, "setup.sh"), "--missing"], stdout=subprocess.PIPE,
                           stderr=subprocess.DEVNULL)
        missing = r.stdout.decode().strip()
        if r.returncode != 0 or missing:
            print("bench: peer timing skipped (not installed: %s); get the peers with 'make peers' (as root it "
                  "installs them; otherwise it prints the apt-get line)" % (missing or "?"))
            return
    try:
        opts["vertices"] = float(opts["vertices"])
        opts["runs"] = int(opts["runs"])
        opts["cgal_stride"] = int(opts["cgal-stride"])
        opts["meshlab_copies"] = int(opts["meshlab-copies"])
    except ValueError:
        fail("--vertices wants a number, --runs, --cgal-stride and --meshlab-copies integers")
    if not 100 <= opts["vertices"] <= 1e8 or not 1 <= opts["runs"] <= 64 or not 1 <= opts["cgal_stride"] <= 1000 \
            or not 2 <= opts["meshlab_copies"] <= 64:
        fail("--vertices in [100, 1e8], --runs in [1, 64], --cgal-stride in [1, 1000], --meshlab-copies in [2, 64]")
    opts["surfaces"] = peers.split_list(opts["surfaces"])
    opts["peers"] = peers.split_list(opts["peers"])
    for s in opts["surfaces"]:
        if s not in AREA:
            fail("--surfaces: %s is not one of %s" % (s, ", ".join(sorted(AREA))))
    for p in opts["peers"]:
        if p not in ("cgal", "vtk", "meshlab"):
            fail("--peers: %s is not one of cgal, vtk, meshlab" % p)
    if opts["figure"] and "expgraph" not in opts["surfaces"]:
        fail("--figure is of the exp graph: --surfaces must include expgraph")
    # the peers' children killed and Xvfb stopped on SIGINT/SIGTERM/SIGHUP and at exit
    peers.install_handlers()
    os.makedirs(opts["work"], exist_ok=True)
    t_start, load0 = time.time(), loadavg()
    rows, fig = [], []
    for s in opts["surfaces"]:
        bench_surface(opts, s, rows, fig)
    if opts["figure"]:
        figure(opts, fig, int(fig[0]["vertices"]) if fig else 0)
    dest = opts["o"]
    tmp = dest + ".tmp.%d" % os.getpid()
    cpu = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    with open(tmp, "w") as f:
        f.write((opts.get("prov") or "# provenance: unknown") + "\n")
        f.write("# bench-peers: %s, %d cores; grid sampler, rho 0.3, seed 1, h = sqrt(area / %.0f); %d runs; "
                "ours: bin/bench --mesh, one thread, wall time of compute; peers: their own timers (peer_timer); "
                "ratio = peer median / ours median; spread = max / min; rms over each method's complete-support "
                "mask (CGAL: the part of it in its timed subset, every %d-th vertex); load average %s before, "
                "%s after; %.0f s\n"
                % (cpu, os.cpu_count() or 0, opts["vertices"], opts["runs"], opts["cgal_stride"], load0, loadavg(),
                   time.time() - t_start))
        f.write("\t".join(COLUMNS) + "\n")
        for r in rows:
            f.write("\t".join(str(r[c]) for c in COLUMNS) + "\n")
    os.replace(tmp, dest)
    say("wrote %s (%d rows; %s) in %.0f s" % (dest, len(rows), ", ".join(
        "%s %d" % (k, sum(1 for r in rows if r["status"] == k)) for k in sorted({r["status"] for r in rows})),
        time.time() - t_start))


def main():
    if len(sys.argv) < 2:
        fail("usage: bench_peers.py run|meshlab ... (see the top of %s)" % __file__)
    cmd = {"run": cmd_run, "meshlab": cmd_meshlab}.get(sys.argv[1])
    if cmd is None:
        fail("unknown command %s (run, meshlab)" % sys.argv[1])
    cmd(sys.argv[2:])


if __name__ == "__main__":
    main()
