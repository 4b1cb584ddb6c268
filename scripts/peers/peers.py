#!/usr/bin/env python3
"""peers.py: peer libraries on the studies' own meshes, scored by the harness
(docs/peers.md; "make peers" runs it).

    peers.py run --harness BIN/harness --work DIR --out DIR [--peers cgal,vtk,meshlab]
                 [--cgal PROGRAM] [--meshlab-max-vertices N] [--max-vertices N] EXP...
    peers.py meshlab IN.off OUT.tsv TIMES.tsv [--untimed]   (one mesh: cmd_meshlab)
    peers.py compare A.tsv COLA B.tsv COLB [MASK.ply]   (relative RMS difference)
    peers.py summary --harness BIN/harness --results DIR -o OUT.tsv STUDY...
                 (each peer curve next to our closest method: cmd_summary)

run: for each study file EXP, every mesh of the study (each surface x sampler x rho x
size x seed, the same keys the study has) is written once by "harness export" as a
binary PLY with its truth; an OFF with the same positions (printed with repr, so
exact) goes to the peers.  Each peer writes per-vertex values as a TSV with the
columns "harness eval --values" reads (vertex NAME_H NAME_K NAME_k1 NAME_k2
NAME_d1x NAME_d1y NAME_d1z NAME_nx NAME_ny NAME_nz, any subset) and the time of its
library calls; the harness scores them ("harness eval --mesh M.ply --truth --values
V.tsv --table T.tsv": the same metric code and vertex masks as the study) and the rows
go to OUT/peers-STUDY.tsv: the study's row columns plus "status".  With several
seeds each size also gets pooled rows (seed "all": pool_ply, pooled_rows).
status: ok | missing (the peer is not installed) | crashed (non-zero exit or a
signal, or a time-out) | garbage (an unreadable or non-numeric output) | wrong vertex
count | skipped (MeshLab above --meshlab-max-vertices, any peer above --max-vertices;
0, the default, is no limit) | unscored (the harness's eval refused the values).  A row that is not ok has its identifying columns and "-" for
every number; the other peers and meshes go on.
seconds and us_per_vertex are the peer's own time around the library call only (not
I/O, not process start): CGAL and VTK time their calls inside the driver; MeshLab's
meshlabserver cannot, so it is (cpu(N filters) - cpu(empty script)) / N, the CPU time
of two meshlabserver runs, per algorithm, N = 2e5 / vertices clamped to [1, 200]
(meshlab_times), on the study's first seed of each size only (the other seeds' rows
have "-"; pooled rows take the timed seeds').  A difference below the start-up jitter
can come out negative: it is written as measured (docs/peers.md).
MeshLab runs in one Xvfb per peers.py run (start_xvfb) and computes all its ten
quantities in one meshlabserver run (meshlab_values).
Every child runs in its own process group; SIGINT, SIGTERM and SIGHUP kill them all,
remove the temporaries and exit with 128 + the signal; tables are written to a
temporary and renamed, so an interrupted run leaves no partial table.
Exit status: 0 when every study was processed (whatever the rows' status), 1 on a
usage or harness error, 128 + N on signal N."""

import array
import atexit
import math
import os
import resource
import select
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
QUANT_COLS = ("H", "K", "k1", "k2", "d1x", "d1y", "d1z", "nx", "ny", "nz")


TIMEOUT = 1800


def fail(msg):
    sys.stderr.write("peers: %s\n" % msg)
    sys.exit(1)


class PeerError(Exception):
    def __init__(self, status, detail):
        Exception.__init__(self, detail)
        self.status = status
        self.detail = detail


# ---- meshes -------------------------------------------------------------------
def read_ply(path):
    """A PLY's vertex properties (dict name -> list) and faces (list of tuples);
    ascii or binary little endian; scalar vertex properties, one face list."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise PeerError("garbage", "%s: not a PLY file" % path)
    nl = data.index(b"\n", end)
    header = data[:nl].decode("ascii", "replace").splitlines()
    body = data[nl + 1:]
    fmt, elements = None, []
    for line in header:
        w = line.split()
        if not w:
            continue
        if w[0] == "format":
            fmt = w[1]
        elif w[0] == "element":
            elements.append([w[1], int(w[2]), []])
        elif w[0] == "property" and elements:
            elements[-1][2].append(w[1:])
    sizes = {"char": "b", "uchar": "B", "int8": "b", "uint8": "B", "short": "h", "ushort": "H",
             "int16": "h", "uint16": "H", "int": "i", "uint": "I", "int32": "i", "uint32": "I",
             "float": "f", "float32": "f", "double": "d", "float64": "d"}
    verts, faces = {}, []
    if fmt == "ascii":
        toks = body.split()
        pos = 0
        for name, count, props in elements:
            for _ in range(count):
                if name == "vertex":
                    for p in props:
                        verts.setdefault(p[1], []).append(float(toks[pos]))
                        pos += 1
                else:
                    for p in props:
                        if p[0] == "list":
                            k = int(toks[pos])
                            vals = tuple(int(t) for t in toks[pos + 1:pos + 1 + k])
                            pos += 1 + k
                            if name == "face":
                                faces.append(vals)
                        else:
                            pos += 1
        return verts, faces
    if fmt != "binary_little_endian":
        raise PeerError("garbage", "%s: PLY format %s not read" % (path, fmt))
    pos = 0
    for name, count, props in elements:
        if all(p[0] != "list" for p in props):
            rec = struct.Struct("<" + "".join(sizes[p[0]] for p in props))
            names = [p[1] for p in props]
            cols = [[] for _ in props]
            for vals in rec.iter_unpack(body[pos:pos + rec.size * count]):
                for c, v in zip(cols, vals):
                    c.append(v)
            pos += rec.size * count
            if name == "vertex":
                verts = dict(zip(names, cols))
        else:
            for _ in range(count):
                for p in props:
                    if p[0] == "list":
                        cnt = struct.Struct("<" + sizes[p[1]])
                        idx = struct.Struct("<" + sizes[p[2]])
                        (k,) = cnt.unpack_from(body, pos)
                        pos += cnt.size
                        vals = struct.unpack_from("<%d%s" % (k, sizes[p[2]]), body, pos)
                        pos += idx.size * k
                        if name == "face":
                            faces.append(vals)
                    else:
                        pos += struct.calcsize("<" + sizes[p[0]])
    return verts, faces


def read_ply_vertices(path):
    """The vertex properties of a PLY (dict name -> sequence), faces not read: the
    fast path for MeshLab's outputs (binary little endian, the vertex element first,
    every vertex property a float: one array.array), else read_ply."""
    with open(path, "rb") as f:
        data = f.read()
    lines, pos = ply_header(data, path)
    elements = [l.split() for l in lines if l.startswith("element")]
    if "format binary_little_endian 1.0" in lines and elements and elements[0][1] == "vertex":
        props, seen = [], False
        for l in lines:
            w = l.split()
            if w[:1] == ["element"]:
                if seen:
                    break
                seen = w[1] == "vertex"
            elif w[:1] == ["property"] and seen:
                props.append(w[1:])
        if props and all(pr[0] in ("float", "float32") for pr in props) and sys.byteorder == "little":
            nv, k = int(elements[0][2]), len(props)
            arr = array.array("f")
            arr.frombytes(data[pos:pos + 4 * k * nv])
            if len(arr) != k * nv:
                raise PeerError("garbage", "%s: %d vertex values for %d" % (path, len(arr), k * nv))
            return {pr[1]: arr[i::k] for i, pr in enumerate(props)}
    return read_ply(path)[0]


def write_off(path, verts, faces):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(verts["x"]), len(faces)))
        for x, y, z in zip(verts["x"], verts["y"], verts["z"]):
            f.write("%r %r %r\n" % (x, y, z))
        for t in faces:
            f.write("3 %d %d %d\n" % t)


def ply_header(data, path):
    """(header lines, body offset) of a PLY read as bytes."""
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise PeerError("garbage", "%s: not a PLY file" % path)
    nl = data.index(b"\n", end)
    return data[:nl].decode("ascii", "replace").splitlines(), nl + 1


def pool_ply(paths, out):
    """The meshes of several seeds as one mesh of disjoint components (binary PLYs
    as "harness export" writes them: scalar vertex properties, then triangles as
    'list uchar int'): the vertex records concatenated, face indices offset.  Scoring
    it with "harness eval --no-weld" pools the seeds' per-vertex errors exactly as a
    study's "seed all" rows do (the masks are per vertex and local, and components
    do not touch).  Returns the vertex counts."""
    heads, vblocks, fblocks, counts = None, [], [], []
    off = 0
    tri = struct.Struct("<B3i")
    for path in paths:
        with open(path, "rb") as f:
            data = f.read()
        lines, pos = ply_header(data, path)
        vprops = [l for l in lines if l.startswith("property") and "list" not in l]
        if heads is None:
            heads = lines
            vprops0 = vprops
        elif vprops != vprops0:
            raise PeerError("garbage", "%s: vertex properties differ from %s" % (path, paths[0]))
        sizes = {"uchar": 1, "char": 1, "short": 2, "ushort": 2, "int": 4, "uint": 4, "float": 4, "double": 8}
        rec = sum(sizes[l.split()[1]] for l in vprops)
        nv = nf = None
        for l in lines:
            w = l.split()
            if w[:2] == ["element", "vertex"]:
                nv = int(w[2])
            elif w[:2] == ["element", "face"]:
                nf = int(w[2])
        if "property list uchar int vertex_indices" not in lines or nv is None or nf is None:
            raise PeerError("garbage", "%s: not a mesh as harness export writes it" % path)
        vblocks.append(data[pos:pos + rec * nv])
        faces = bytearray(data[pos + rec * nv:pos + rec * nv + tri.size * nf])
        for k, (c, a, b, d) in enumerate(tri.iter_unpack(bytes(faces))):
            if c != 3:
                raise PeerError("garbage", "%s: face %d is not a triangle" % (path, k))
            tri.pack_into(faces, k * tri.size, 3, a + off, b + off, d + off)
        fblocks.append(bytes(faces))
        counts.append(nv)
        off += nv
    nf_all = sum(len(b) for b in fblocks) // tri.size
    hdr = []
    for l in heads:
        w = l.split()
        if w[:2] == ["element", "vertex"]:
            l = "element vertex %d" % off
        elif w[:2] == ["element", "face"]:
            l = "element face %d" % nf_all
        hdr.append(l)
    tmp = temp_for(out)
    with open(tmp, "wb") as f:
        f.write(("\n".join(hdr) + "\n").encode("ascii"))
        for b in vblocks:
            f.write(b)
        for b in fblocks:
            f.write(b)
    commit(tmp, out)
    return counts


def pool_values(paths, counts, out):
    """The seeds' value files (rows in vertex order, as check_values accepted them)
    with the vertex indices offset like pool_ply's."""
    off = 0
    tmp = temp_for(out)
    with open(tmp, "w") as o:
        for k, (path, nv) in enumerate(zip(paths, counts)):
            with open(path) as f:
                head = f.readline()
                if k == 0:
                    o.write(head)
                for line in f:
                    i, rest = line.split("\t", 1)
                    o.write("%d\t%s" % (int(i) + off, rest))
            off += nv
    commit(tmp, out)


# ---- study files: the mesh keys ------------------------------------------------
MESH_KEYS = ("surface", "params", "sampler", "h", "grid", "rho", "seeds", "diagonal", "noise",
             "sigma", "noise_power", "aspect", "ring_power", "quantities", "estimators")


def read_exp(path):
    """The keys of a study file that say which meshes it samples (harness/run.h)."""
    keys = {}
    try:
        lines = open(path).read().splitlines()
    except OSError as e:
        fail("%s: cannot read (%s)" % (path, e.strerror))
    for n, line in enumerate(lines, 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" not in line:
            fail("%s:%d: not 'key = value'" % (path, n))
        k, v = line.split("=", 1)
        keys[k.strip()] = v.strip()
    return keys


def split_list(text):
    """Values separated by spaces or commas, keeping parentheses together:
    'delaunay poisson', 'anisotropic(aspect=8) grid'."""
    out, cur, depth = [], "", 0
    for ch in text:
        if ch in " \t," and depth == 0:
            if cur:
                out.append(cur)
            cur = ""
            continue
        depth += ch == "("
        depth -= ch == ")"
        cur += ch
    if cur:
        out.append(cur)
    return out


def study_meshes(keys):
    """Every mesh of a study: dicts of export options, in the study's order."""
    meshes = []
    sizes = [("--grid", g) for g in split_list(keys["grid"])] if "grid" in keys else \
            [("--h", h) for h in split_list(keys.get("h", ""))]
    for surf in split_list(keys.get("surface", "")):
        for samp in split_list(keys.get("sampler", "grid")):
            for rho in split_list(keys.get("rho", "0")):
                for sigma in split_list(keys.get("sigma", "0")):
                    for power in split_list(keys.get("noise_power", "1")):
                        for opt, size in sizes:
                            for seed in split_list(keys.get("seeds", "1")):
                                meshes.append({"surface": surf, "sampler": samp, "rho": rho, "sigma": sigma,
                                               "power": power, "size_opt": opt, "size": size, "seed": seed})
    return meshes


def export_args(keys, m):
    a = ["export", "--surface", m["surface"], "--sampler", m["sampler"], m["size_opt"], m["size"],
         "--rho", m["rho"], "--seed", m["seed"]]
    if "params" in keys:
        a += ["--params", keys["params"]]
    if "diagonal" in keys and m["sampler"].startswith("grid"):
        a += ["--diagonal", keys["diagonal"]]
    if keys.get("noise", "none") != "none":
        a += ["--noise", keys["noise"], "--sigma", m["sigma"], "--noise-power", m["power"]]
    return a


# ---- per-vertex value files ------------------------------------------------------
def check_values(path, nv):
    """A peer's TSV: header with 'vertex', nv rows, numbers (nan allowed)."""
    try:
        lines = open(path).read().splitlines()
    except OSError:
        raise PeerError("garbage", "%s: no output" % path)
    if not lines or lines[0].split("\t")[0] != "vertex":
        raise PeerError("garbage", "%s: no 'vertex' header" % path)
    ncol = len(lines[0].split("\t"))
    rows = lines[1:]
    if len(rows) != nv:
        raise PeerError("wrong vertex count", "%s: %d rows for %d vertices" % (path, len(rows), nv))
    for i, r in enumerate(rows):
        w = r.split("\t")
        if len(w) != ncol or w[0] != str(i):
            raise PeerError("garbage", "%s:%d: %d fields or vertex %s" % (path, i + 2, len(w), w[0]))
        for x in w[1:]:
            try:
                float(x)
            except ValueError:
                raise PeerError("garbage", "%s:%d: not a number: %r" % (path, i + 2, x[:20]))
    return lines[0].split("\t")[1:]


def read_times(path):
    t = {}
    try:
        for line in open(path).read().splitlines()[1:]:
            w = line.split("\t")
            t[w[0]] = float(w[1])
    except (OSError, IndexError, ValueError):
        raise PeerError("garbage", "%s: unreadable times" % path)
    return t


# ---- child processes, temporaries and signals --------------------------------------
# Every child runs in a process group of its own (start_new_session) unless this
# process leads its own group and the child may share it (own_group=False: the
# MeshLab driver's meshlabserver, so that killing the driver's group kills it too).
# On SIGINT, SIGTERM or SIGHUP, and at exit, every live group is killed (SIGTERM,
# then SIGKILL after GRACE seconds), the registered temporaries are removed and the
# Xvfb server (if this process started one) is stopped; a signal then exits with
# 128 + its number.  Outputs are written to a temporary and renamed, so an
# interrupted run leaves no partial table.
LIVE = {}          # pid -> Popen of running children
TEMPS = set()      # paths to remove on a signal (temporaries not yet renamed)
XVFB = {}          # "proc", "sock", "display" of the Xvfb server this process started
GRACE = 3.0


def spawn(cmd, own_group=True, **kw):
    share = not own_group and os.getpgrp() == os.getpid()
    p = subprocess.Popen(cmd, start_new_session=not share, **kw)
    LIVE[p.pid] = (p, not share)
    return p


def reap(p):
    LIVE.pop(p.pid, None)


def kill_children():
    """SIGTERM to every live child's process group (or the child alone when it shares
    ours), then SIGKILL to whatever is left after GRACE seconds."""
    procs = list(LIVE.values())
    for p, group in procs:
        try:
            if group:
                os.killpg(p.pid, signal.SIGTERM)
            else:
                p.send_signal(signal.SIGTERM)
        except (ProcessLookupError, PermissionError):
            pass
    t_end = time.time() + GRACE
    for p, group in procs:
        try:
            p.wait(timeout=max(0.0, t_end - time.time()))
        except subprocess.TimeoutExpired:
            pass
        try:   # the group may outlive its leader (e.g. a grandchild)
            if group:
                os.killpg(p.pid, signal.SIGKILL)
            elif p.poll() is None:
                p.kill()
        except (ProcessLookupError, PermissionError):
            pass
        try:
            p.wait(timeout=GRACE)
        except subprocess.TimeoutExpired:
            pass
        reap(p)


def stop_xvfb():
    if not XVFB:
        return
    p = XVFB.pop("proc")
    XVFB.pop("sock").close()    # with -terminate Xvfb exits when its last client goes
    try:
        os.killpg(p.pid, signal.SIGTERM)
        p.wait(timeout=GRACE)
    except (ProcessLookupError, PermissionError):
        pass
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
    XVFB.clear()


def remove_temps():
    for t in list(TEMPS):
        try:
            if os.path.isdir(t):
                shutil.rmtree(t, ignore_errors=True)
            else:
                os.remove(t)
        except OSError:
            pass
        TEMPS.discard(t)


def cleanup():
    kill_children()
    remove_temps()
    stop_xvfb()


def on_signal(signo, frame):
    signal.signal(signo, signal.SIG_IGN)   # no second handler run while cleaning up
    sys.stderr.write("peers: %s: stopping the peers' processes, no table written\n" % signal.Signals(signo).name)
    cleanup()
    os._exit(128 + signo)


def install_handlers():
    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, on_signal)
    atexit.register(cleanup)


def commit(tmp, dest):
    """Rename a finished temporary onto its destination."""
    os.replace(tmp, dest)
    TEMPS.discard(tmp)


def temp_for(dest):
    tmp = "%s.tmp.%d" % (dest, os.getpid())
    TEMPS.add(tmp)
    return tmp


def start_xvfb():
    """A virtual X server for meshlabserver (which needs an OpenGL context even
    headless: QT_QPA_PLATFORM=offscreen aborts with "GLEW initialization failed"),
    started once per peers.py process and shared by every meshlabserver run: DISPLAY
    is exported to the children.  -displayfd picks a free display; this process holds
    one X connection open and Xvfb runs with -terminate, so the server exits when
    that connection closes, even if this process is killed with SIGKILL.  Returns
    None when DISPLAY is already set, else the display name; raises PeerError when
    Xvfb does not start."""
    if os.environ.get("DISPLAY"):
        return None
    exe = shutil.which("Xvfb")
    if not exe:
        raise PeerError("missing", "Xvfb not installed (xvfb)")
    r, w = os.pipe()
    p = subprocess.Popen([exe, "-displayfd", str(w), "-nolisten", "tcp", "-terminate", "-screen", "0", "640x480x24"],
                         pass_fds=(w,), start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(w)
    buf = b""
    t_end = time.time() + 30
    while not buf.endswith(b"\n") and time.time() < t_end:
        ready, _, _ = select.select([r], [], [], max(0.0, t_end - time.time()))
        if not ready:
            break
        c = os.read(r, 64)
        if not c:
            break
        buf += c
    os.close(r)
    try:
        num = int(buf)
    except ValueError:
        p.kill()
        err = p.communicate()[1].decode("utf-8", "replace").strip().splitlines()[-1:] or [""]
        raise PeerError("crashed", "Xvfb did not start (%s)" % err[0][:200])
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.connect("/tmp/.X11-unix/X%d" % num)
        # X11 connection setup, little endian, protocol 11.0, no authorisation
        sock.sendall(b"l\0\x0b\0\0\0\0\0\0\0\0\0")
        ok = sock.recv(8)[:1] == b"\x01"
    except OSError:
        ok = False
    if not ok:
        sock.close()
        p.kill()
        p.wait()
        raise PeerError("crashed", "Xvfb :%d refused the connection" % num)
    XVFB.update(proc=p, sock=sock, display=":%d" % num)
    os.environ["DISPLAY"] = ":%d" % num
    sys.stderr.write("peers: Xvfb :%d (pid %d) for meshlabserver\n" % (num, p.pid))
    return ":%d" % num


def run_cmd(cmd):
    """subprocess.run for the harness's own commands, as a tracked child (killed with
    the others on a signal)."""
    p = spawn(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        out, err = p.communicate()
    finally:
        reap(p)
    return subprocess.CompletedProcess(cmd, p.returncode, out, err)


def run_peer(cmd, label, own_group=True):
    """Run a peer program (stdout, stderr kept); returns (stdout, stderr, CPU seconds
    of the child: user + system, the growth of this process's RUSAGE_CHILDREN, which
    is the child's own when one child runs at a time, as here)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    try:
        p = spawn(cmd, own_group=own_group, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    except FileNotFoundError:
        raise PeerError("missing", "%s: %s not found" % (label, cmd[0]))
    except PermissionError:
        raise PeerError("missing", "%s: %s not executable" % (label, cmd[0]))
    out, err = b"", b""
    try:
        out, err = p.communicate(timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        kill_children()
        raise PeerError("crashed", "%s: no result after %d s" % (label, TIMEOUT))
    finally:
        reap(p)
    rc = p.returncode
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    if rc != 0:
        how = "signal %d" % -rc if rc < 0 else "exit status %d" % rc
        last = err.decode("utf-8", "replace").strip().splitlines()[-1:] or [""]
        raise PeerError("crashed", "%s: %s (%s)" % (label, how, last[0][:200]))
    return out, err, cpu


# ---- MeshLab: one scalar per layer, as vertex quality ------------------------------
# (label, template, Method, ((quantity, CurvatureType or CurvColorMethod), ...))
MESHLAB_RUNS = (("meshlab_discrete", "discrete.mlx", 0, (("H", 0), ("K", 1))),
                ("meshlab_taubin", "principal.mlx", 0, (("H", 0), ("K", 1), ("min", 2), ("max", 3))),
                ("meshlab_quadric", "principal.mlx", 3, (("H", 0), ("K", 1), ("min", 2), ("max", 3))))


def meshlab_filter(template, method=0, qtype=0):
    """The <filter> element(s) of a template, its @METHOD@ and @TYPE@ set."""
    text = open(os.path.join(HERE, "meshlab", template)).read()
    text = text.replace("@METHOD@", str(method)).replace("@TYPE@", str(qtype))
    return text.split("<FilterScript>", 1)[1].split("</FilterScript>", 1)[0]


def meshlab_write_script(path, filters):
    tmp = temp_for(path)
    with open(tmp, "w") as f:
        f.write("<!DOCTYPE FilterScript>\n<FilterScript>\n" + "".join(filters) + "</FilterScript>\n")
    commit(tmp, path)


def meshlab_server(off, outs, mlx, label):
    """One meshlabserver run on OFF with script MLX saving layer k to outs[k] (vertex
    quality only); returns the run's (CPU seconds, wall seconds).  meshlabserver
    shares this process's group when this process leads one (so that killing the
    group of "peers.py meshlab" kills it too)."""
    exe = os.environ.get("MESHLABSERVER", "meshlabserver")
    cmd = [exe, "-i", off]
    for k, o in enumerate(outs):
        if os.path.exists(o):
            os.remove(o)
        TEMPS.add(o)
        cmd += ["-o", o, "-l", str(k), "-m", "vq"]
    t0 = time.perf_counter()
    _, _, cpu = run_peer(cmd + ["-s", mlx], label, own_group=False)
    return cpu, time.perf_counter() - t0


def meshlab_read(ply, nv):
    if not os.path.exists(ply):
        raise PeerError("crashed", "meshlabserver wrote no %s" % ply)
    verts = read_ply_vertices(ply)
    os.remove(ply)
    TEMPS.discard(ply)
    q = verts.get("quality")
    if q is None:
        raise PeerError("garbage", "%s: no vertex quality" % ply)
    if len(q) != nv:
        raise PeerError("wrong vertex count", "meshlabserver: %d vertices for %d" % (len(q), nv))
    return verts, q


def meshlab_values(off, nv, pts, work):
    """Every MeshLab quantity of one mesh in one meshlabserver run: the ten filters in
    one script with "Duplicate Current layer" (meshlab/duplicate.mlx) between them, so
    layer k holds quantity k as vertex quality, and one "-o -l k -m vq" per layer
    (checked to equal ten single-filter runs bit for bit: scripts/peers/test.sh,
    case meshlab_layers).  Returns {(label, quantity): values}."""
    names, filters = [], []
    for label, tmpl, method, qs in MESHLAB_RUNS:
        for qn, qt in qs:
            if filters:
                filters.append(meshlab_filter("duplicate.mlx"))
            filters.append(meshlab_filter(tmpl, method, qt))
            names.append((label, qn))
    mlx = os.path.join(work, "meshlab-layers.mlx")
    meshlab_write_script(mlx, filters)
    outs = [os.path.join(work, "meshlab-layer%d.ply" % k) for k in range(len(names))]
    meshlab_server(off, outs, mlx, "meshlabserver")
    cols = {}
    for k, (name, o) in enumerate(zip(names, outs)):
        verts, q = meshlab_read(o, nv)
        if k == 0:   # same vertices in the same order (MeshLab stores floats)
            for i in range(nv):
                for c, ax in enumerate("xyz"):
                    if abs(verts[ax][i] - pts[i][c]) > 1e-6 * (1 + abs(pts[i][c])):
                        raise PeerError("wrong vertex count", "meshlabserver moved or reordered vertex %d" % i)
        cols[name] = q
    return cols


def meshlab_repeat(nv):
    """N for MeshLab's timing: about MESHLAB_BUDGET vertex-filters (~1 s of CPU at
    MeshLab's 2-10 us per vertex), 1 to 200 copies."""
    return int(max(1, min(200, math.ceil(MESHLAB_BUDGET / max(nv, 1)))))


MESHLAB_BUDGET = 2e5


def meshlab_times(off, nv, work):
    """Seconds of each MeshLab filter on this mesh.  meshlabserver cannot time its
    filters, so: one run with an empty script (load, save) and per algorithm one run
    with N copies of its filter (meshlab_repeat), each saving the same output; the
    filter's time is (cpu(N filters) - cpu(empty)) / N with cpu the process's user +
    system time.  CPU time, not wall time, because on a shared machine the wall time
    of two process starts differs by far more than a small mesh's filter time; the
    filters run on one thread, so on an idle machine the two agree."""
    empty = os.path.join(work, "meshlab-empty.mlx")
    meshlab_write_script(empty, [])
    out = [os.path.join(work, "meshlab-time.ply")]
    cpu0, _ = meshlab_server(off, out, empty, "meshlabserver")
    meshlab_read(out[0], nv)
    nrep = meshlab_repeat(nv)
    secs = {}
    for label, tmpl, method, qs in MESHLAB_RUNS:
        mlx = os.path.join(work, "meshlab-time-%s.mlx" % label)
        meshlab_write_script(mlx, [meshlab_filter(tmpl, method, qs[0][1])] * nrep)
        cpu, _ = meshlab_server(off, out, mlx, "meshlabserver")
        meshlab_read(out[0], nv)
        secs[label] = (cpu - cpu0) / nrep
    return secs


def cmd_meshlab(argv):
    """peers.py meshlab IN.off OUT.tsv TIMES.tsv [--untimed]: every MeshLab quantity of
    one mesh (one meshlabserver run), and unless --untimed the filters' times
    (meshlab_times; TIMES.tsv has only its header with --untimed).  Starts its own
    Xvfb when DISPLAY is not set."""
    untimed = "--untimed" in argv
    argv = [a for a in argv if a != "--untimed"]
    if len(argv) != 3:
        fail("usage: peers.py meshlab IN.off OUT.tsv TIMES.tsv [--untimed]")
    install_handlers()
    off, out, times = argv
    with open(off) as f:
        f.readline()
        nv = int(f.readline().split()[0])
        pts = [tuple(float(t) for t in f.readline().split()) for _ in range(nv)]
    work = os.path.dirname(os.path.abspath(out))
    try:
        start_xvfb()
        cols = meshlab_values(off, nv, pts, work)
        secs = {} if untimed else meshlab_times(off, nv, work)
    except PeerError as e:
        sys.stderr.write("peers: meshlab: %s\n" % e.detail)
        cleanup()
        sys.exit({"crashed": 3, "garbage": 4, "wrong vertex count": 5, "missing": 6}.get(e.status, 1))
    names = ["meshlab_discrete_H", "meshlab_discrete_K"]
    for name in ("meshlab_taubin", "meshlab_quadric"):
        names += [name + "_" + s for s in ("H", "K", "k1", "k2")]
        a, b = cols[(name, "min")], cols[(name, "max")]
        cols[(name, "k1")] = [max(x, y) for x, y in zip(a, b)]   # MeshLab's Min/Max are unordered
        cols[(name, "k2")] = [min(x, y) for x, y in zip(a, b)]
    tmp = temp_for(out)
    with open(tmp, "w") as f:
        f.write("vertex\t" + "\t".join(names) + "\n")
        for i in range(nv):
            vals = [cols[tuple(n.rsplit("_", 1))][i] for n in names]
            f.write("%d\t%s\n" % (i, "\t".join(repr(float(v)) for v in vals)))
    tmpt = temp_for(times)
    with open(tmpt, "w") as f:
        f.write("name\tseconds\tvertices\n")
        for name, s in secs.items():
            f.write("%s\t%.9g\t%d\n" % (name, s, nv))
    commit(tmp, out)
    commit(tmpt, times)


# ---- the peers -----------------------------------------------------------------
def vtk_python():
    for py in ("/usr/bin/python3", sys.executable):
        if py and os.path.exists(py) and run_cmd([py, "-c", "import vtk"]).returncode == 0:
            return py
    return None


def peer_table(opts):
    """name -> (labels with their normals text, runner or the reason it is missing).
    With HX_NO_PEERS set in the environment every peer is missing (a machine without
    them, for the tests)."""
    peers = {}
    cgal = opts["cgal"] if not os.environ.get("HX_NO_PEERS") else None
    peers["cgal"] = ({"cgal_jet2": ("cgal_fit(sign:faces)", 2), "cgal_jet3": ("cgal_fit(sign:faces)", 2)},
                     (lambda off, tsv, tim, timed=True: run_peer([cgal, off, tsv, tim], "cgal_jet"))
                     if cgal and os.access(cgal, os.X_OK) else "CGAL driver not built (libcgal-dev libeigen3-dev)")
    py = vtk_python() if not os.environ.get("HX_NO_PEERS") else None
    peers["vtk"] = ({"vtk": ("faces", 1)},
                    (lambda off, tsv, tim, timed=True: run_peer([py, os.path.join(HERE, "vtk_curv.py"), off, tsv, tim],
                                                                 "vtk_curv"))
                    if py else "python3-vtk9 not installed")
    ml = shutil.which(os.environ.get("MESHLABSERVER", "meshlabserver")) if not os.environ.get("HX_NO_PEERS") else None
    xv = shutil.which("Xvfb") or os.environ.get("DISPLAY")
    peers["meshlab"] = ({"meshlab_discrete": ("faces", 1), "meshlab_taubin": ("meshlab_vertex", 1),
                         "meshlab_quadric": ("meshlab_vertex", 2)},
                        (lambda off, tsv, tim, timed=True: (
                            display_once(),
                            run_peer([sys.executable, os.path.abspath(__file__), "meshlab", off, tsv, tim] +
                                     ([] if timed else ["--untimed"]), "meshlab")))
                        if ml and xv else "meshlab or xvfb not installed")
    return peers


XVFB_FAILED = []


def display_once():
    """One Xvfb for every meshlabserver run of this peers.py run (start_xvfb); a
    failure is remembered and given to every later mesh."""
    if XVFB_FAILED:
        raise XVFB_FAILED[0]
    try:
        start_xvfb()
    except PeerError as e:
        XVFB_FAILED.append(e)
        raise


def harness_provenance(harness):
    """The "# provenance:" line of the harness build (harness --version), which heads
    the peer tables as it heads the harness's own published tables."""
    r = run_cmd([harness, "--version"])
    line = [l for l in r.stdout.decode(errors="replace").splitlines() if l.startswith("# provenance:")]
    if r.returncode != 0 or not line:
        fail("%s --version: no provenance line" % harness)
    return line[0]


def harness_header(harness, work):
    """The study row columns, from a tiny study (harness/table.c run_columns)."""
    p = os.path.join(work, "header.tsv")
    r = run_cmd([harness, "study", "--surface", "torus", "--grid", "5x5", "--estimators", "taubin",
                 "--quiet", "-o", p])
    if r.returncode != 0:
        fail("%s study: %s" % (harness, r.stderr.decode().strip()))
    return open(p).readline().rstrip("\n").split("\t")


def blank_rows(header, label, normals, quants, mesh, status, keys):
    """Rows with the identifying columns (the curve's, as score() writes them) and "-"."""
    noisy = keys.get("noise", "none") != "none"
    rows = []
    for q in quants:
        row = {c: "-" for c in header}
        row.update({"estimator": label, "normals": normals, "quantity": q, "surface": mesh["surface"],
                    "rho": mesh["rho"], "h": mesh.get("h", mesh["size"]), "seed": mesh["seed"],
                    "sampler": mesh["sampler"], "noise": keys["noise"] if noisy else "none",
                    "sigma": mesh["sigma"] if noisy else "0", "noise_power": mesh["power"] if noisy else "1",
                    "status": status})
        rows.append(row)
    return rows


def label_values(tsv, label, work):
    """The columns of one label of a peer's TSV, as its own --values file."""
    sub = os.path.join(work, "values-%s.tsv" % label)
    with open(tsv) as f:
        lines = f.read().splitlines()
    hdr = lines[0].split("\t")
    keep = [0] + [i for i, c in enumerate(hdr) if c.startswith(label + "_") and c[len(label) + 1:] in QUANT_COLS]
    with open(sub, "w") as f:
        for line in lines:
            w = line.split("\t")
            f.write("\t".join(w[i] for i in keep) + "\n")
    return sub


def peer_seconds(times, label, quantity):
    return times.get(label + "_" + quantity, times.get(label))


def score(opts, ply, sub, label, normals, quants, work, mesh, keys, seed, pooled=False):
    """Rows of one label from harness eval --values (seconds not yet set)."""
    table = os.path.join(work, "score-%s.tsv" % label)
    normals, rings = normals
    ctx = "surface=%s,rho=%s,h=%s,seed=%s,sampler=%s" % (mesh["surface"], mesh["rho"], mesh.get("h", mesh["size"]),
                                                       seed, mesh["sampler"])
    if keys.get("noise", "none") != "none":
        ctx += ",noise=%s,sigma=%s,noise_power=%s" % (keys["noise"], mesh["sigma"], mesh["power"])
    else:   # what a study writes without noise
        ctx += ",noise=none,sigma=0,noise_power=1"
    args = [opts["harness"], "eval", "--mesh", ply, "--truth", "--values", sub, "--values-normals", normals,
            "--values-rings", str(rings), "--context", ctx, "--table", table, "--quiet"]
    if pooled:
        args.append("--no-weld")   # the seeds' components stay apart even where positions coincide
    if "umbilic" in keys:
        args += ["--umbilic", keys["umbilic"]]
    r = run_cmd(args)
    if r.returncode != 0:
        raise PeerError("unscored", "harness eval: " + r.stderr.decode("utf-8", "replace").strip()[:300])
    out = []
    with open(table) as f:
        th = f.readline().rstrip("\n").split("\t")
        for line in f:
            row = dict(zip(th, line.rstrip("\n").split("\t")))
            if row.get("quantity") not in quants:
                continue
            row["threads"] = "1"
            row["status"] = "ok"
            out.append(row)
    return out


def set_time(row, t, nv):
    """The peer's own time (None: not timed, "-")."""
    if t is None:
        row["seconds"] = row["us_per_vertex"] = "-"
    else:
        row["seconds"] = "%.6f" % t
        row["us_per_vertex"] = "%.6f" % (1e6 * t / nv)


def pooled_rows(opts, header, group, labels, quants, keys, work):
    """The "seed all" rows of one peer on one size: the seeds' meshes and values pooled
    into one mesh (pool_ply) and scored once, as a study pools a size's seeds.  seconds
    and vertices are the means over the seeds (as the study's pooled rows); a peer
    that failed on any seed gets its status and no numbers."""
    mesh = group[0]["mesh"]
    bad = [g["status"] for g in group if g["status"] != "ok"]
    rows = []
    if bad:
        for label, normals in labels.items():
            rows += blank_rows(header, label, normals[0], quants, dict(mesh, seed="all"), bad[0], keys)
        return rows
    os.makedirs(work, exist_ok=True)
    ply = os.path.join(work, "pooled.ply")
    try:
        counts = pool_ply([g["ply"] for g in group], ply)
        nmean = sum(counts) // len(counts)   # as the study's pooled rows: integer mean
        for label, normals in labels.items():
            sub = os.path.join(work, "values-%s.tsv" % label)
            pool_values([os.path.join(os.path.dirname(g["ply"]), "values-%s.tsv" % label) for g in group], counts, sub)
            for row in score(opts, ply, sub, label, normals, quants, work, mesh, keys, "all", pooled=True):
                # the seeds that were timed (MeshLab: the first only): mean seconds, and
                # us_per_vertex over their vertices
                ts = [(peer_seconds(g["times"], label, row["quantity"]), n) for g, n in zip(group, counts)]
                ts = [(t, n) for t, n in ts if t is not None]
                set_time(row, sum(t for t, _ in ts) / len(ts) if ts else None,
                         sum(n for _, n in ts) / len(ts) if ts else 1)
                row["vertices"] = "%d" % nmean
                rows.append(row)
    except PeerError as e:
        sys.stderr.write("peers: pooled %s %s %s: %s: %s\n" % (mesh["surface"], mesh["sampler"], mesh["size"],
                                                             e.status, e.detail))
        rows = []
        for label, normals in labels.items():
            rows += blank_rows(header, label, normals[0], quants, dict(mesh, seed="all"), e.status, keys)
    return rows


def cmd_run(argv):
    opts = {"harness": None, "work": None, "out": "results", "peers": "cgal,vtk,meshlab", "cgal": None,
            "meshlab_max": 300000, "max": 0}
    exps = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("--harness", "--work", "--out", "--peers", "--cgal", "--meshlab-max-vertices", "--max-vertices"):
            if i + 1 >= len(argv):
                fail("%s needs a value" % a)
            key = {"--meshlab-max-vertices": "meshlab_max", "--max-vertices": "max"}.get(a, a[2:])
            opts[key] = argv[i + 1]
            i += 2
        elif a.startswith("-"):
            fail("unknown option %s" % a)
        else:
            exps.append(a)
            i += 1
    if not opts["harness"] or not opts["work"] or not exps:
        fail("usage: peers.py run --harness BIN --work DIR --out DIR [--peers LIST] [--cgal PROG] EXP...")
    for k, name in (("meshlab_max", "--meshlab-max-vertices"), ("max", "--max-vertices")):
        try:
            opts[k] = int(opts[k])
            if opts[k] < 0:
                raise ValueError
        except ValueError:
            fail("%s %s: not a whole number >= 0 (0: no limit for --max-vertices)" % (name, opts[k]))
    install_handlers()
    os.makedirs(opts["work"], exist_ok=True)
    os.makedirs(opts["out"], exist_ok=True)
    header = harness_header(opts["harness"], opts["work"]) + ["status"]
    table = peer_table(opts)
    chosen = [p for p in split_list(opts["peers"])]
    for p in chosen:
        if p not in table:
            fail("unknown peer %s (cgal, vtk, meshlab)" % p)
    for exp in exps:
        keys = read_exp(exp)
        study = os.path.splitext(os.path.basename(exp))[0]
        quants = [q for q in split_list(keys.get("quantities", "H K theta normal"))]
        rows, counts, groups = [], {}, {}
        seeds = split_list(keys.get("seeds", "1"))
        nseed = len(seeds)
        for mi, mesh in enumerate(study_meshes(keys)):
            mdir = os.path.join(opts["work"], study, "m%03d" % mi)
            os.makedirs(mdir, exist_ok=True)
            ply, off = os.path.join(mdir, "mesh.ply"), os.path.join(mdir, "mesh.off")
            r = run_cmd([opts["harness"]] + export_args(keys, mesh) + ["-o", ply])
            if r.returncode != 0:
                fail("%s: export: %s" % (exp, r.stderr.decode().strip()))
            # the h the study reports (for --grid sizes: the smaller spacing), from export's summary line
            said = r.stderr.decode("utf-8", "replace")
            if "(h = " in said:
                mesh["h"] = said.split("(h = ", 1)[1].split(",", 1)[0]
            verts, faces = read_ply(ply)
            nv = len(verts["x"])
            write_off(off, verts, faces)
            for p in chosen:
                labels, runner = table[p]
                status, detail, got = "ok", "", []
                tsv, tim = os.path.join(mdir, p + ".tsv"), os.path.join(mdir, p + "-times.tsv")
                try:
                    if isinstance(runner, str):
                        raise PeerError("missing", runner)
                    if p == "meshlab" and nv > opts["meshlab_max"]:
                        raise PeerError("skipped", "%d vertices > --meshlab-max-vertices %d" % (nv, opts["meshlab_max"]))
                    if opts["max"] and nv > opts["max"]:
                        raise PeerError("skipped", "%d vertices > --max-vertices %d" % (nv, opts["max"]))
                    for f in (tsv, tim):
                        if os.path.exists(f):
                            os.remove(f)
                        TEMPS.add(f)   # removed if this run is interrupted
                    t0 = time.time()
                    # MeshLab's timing runs (meshlab_times) only on the study's first seed of each size
                    runner(off, tsv, tim, p != "meshlab" or mesh["seed"] == seeds[0])
                    check_values(tsv, nv)
                    times = read_times(tim)
                    TEMPS.difference_update((tsv, tim))
                    sys.stderr.write("peers: %s %s %s %s seed %s (%d vertices): %s in %.1f s\n" %
                                     (study, mesh["surface"], mesh["sampler"], mesh["size"], mesh["seed"], nv, p,
                                      time.time() - t0))
                    for label, normals in labels.items():
                        sub = label_values(tsv, label, mdir)
                        for row in score(opts, ply, sub, label, normals, quants, mdir, mesh, keys, mesh["seed"]):
                            set_time(row, peer_seconds(times, label, row["quantity"]), nv)
                            got.append(row)
                except PeerError as e:
                    status, detail = e.status, e.detail
                if status == "ok":
                    rows += got
                else:
                    sys.stderr.write("peers: %s mesh %d, %s: %s: %s\n" % (study, mi, p, status, detail))
                    for label, normals in labels.items():
                        rows += blank_rows(header, label, normals[0], quants, mesh, status, keys)
                counts[status] = counts.get(status, 0) + 1
                # the seeds of one size are consecutive (study_meshes): pool them after the last
                gk = (p,) + tuple(mesh[k] for k in ("surface", "sampler", "rho", "sigma", "power", "size"))
                groups.setdefault(gk, []).append({"mesh": mesh, "ply": ply, "status": status,
                                                  "times": times if status == "ok" else {}})
                if len(groups[gk]) == nseed and nseed > 1:
                    rows += pooled_rows(opts, header, groups[gk], labels, quants, keys,
                                        os.path.join(opts["work"], study, "pool%03d-%s" % (mi, p)))
        dest = os.path.join(opts["out"], "peers-%s.tsv" % study)
        tmp = temp_for(dest)
        with open(tmp, "w") as f:
            f.write(harness_provenance(opts["harness"]) + "\n")
            f.write("\t".join(header) + "\n")
            for row in rows:
                f.write("\t".join(row.get(c, "-") for c in header) + "\n")
            f.flush()
            os.fsync(f.fileno())
        commit(tmp, dest)
        sys.stderr.write("peers: wrote %s (%d rows; %s)\n" % (dest, len(rows), ", ".join(
            "%s %d" % kv for kv in sorted(counts.items()))))


# ---- the side-by-side table: each peer next to our closest method ---------------
# (peer label, quantity) -> our estimators, the first one the study has is used.
CLOSEST = {
    ("cgal_jet2", None): ["jet2"], ("cgal_jet3", None): ["jet3"],
    ("vtk", "H"): ["cotan_mixed"],
    ("vtk", "K"): ["angle_defect_barycentric", "angle_defect_mixed"],
    ("meshlab_discrete", "H"): ["cotan_mixed"], ("meshlab_discrete", "K"): ["angle_defect_mixed"],
    ("meshlab_taubin", None): ["taubin"], ("meshlab_quadric", None): ["quadric"],
}
CURVE = ("surface", "sampler", "rho", "noise", "sigma", "noise_power")
SUMMARY_COLS = ("study", "peer", "quantity", "peer_normals", "ours", "ours_normals") + CURVE + (
    "sizes", "h_finest", "seed", "status", "peer_rms", "ours_rms", "rms_ratio", "peer_median", "ours_median",
    "peer_order_rms", "ours_order_rms", "peer_order_median", "ours_order_median",
    "peer_us_per_vertex", "ours_us_per_vertex", "note")


def read_table(path):
    """Rows of a TSV table as dicts (columns by name); None when the file is absent."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        lines = [l for l in f.read().splitlines() if l and not l.startswith("#")]
    if not lines:
        return []
    hdr = lines[0].split("\t")
    return [dict(zip(hdr, l.split("\t"))) for l in lines[1:]]


def fitted_orders(harness, header, rows, work):
    """(rms order, median order) of one curve by "harness orders" (the study's fit and
    coarse-size rule, harness/orders.h) on a table holding only that curve's rows."""
    sizes = {r["h"] for r in rows}
    if len(sizes) < 2:
        return "-", "-"
    p = os.path.join(work, "curve.tsv")
    with open(p, "w") as f:
        f.write("\t".join(header) + "\n")
        for r in rows:
            f.write("\t".join(r.get(c, "-") for c in header) + "\n")
    r = run_cmd([harness, "orders", p])
    if r.returncode != 0:
        fail("harness orders: %s" % r.stderr.decode("utf-8", "replace").strip()[:300])
    text = (r.stdout + r.stderr).decode("utf-8", "replace")
    for line in text.splitlines():
        w = line.split()
        if "rms" in w and "median" in w:
            i, j = w.index("rms"), w.index("median")
            return w[i + 1], w[j + 1]
    return "-", "-"


def cmd_summary(argv):
    """peers.py summary --harness BIN --results DIR -o OUT.tsv STUDY...: for every
    peer curve of DIR/peers-STUDY.tsv the row of our closest method in DIR/STUDY.tsv
    on the same meshes: RMS and median at the finest size both have (pooled seed
    "all" when the tables have it), their ratio, the fitted orders and the time per
    vertex."""
    opts = {"harness": None, "results": "results", "o": None}
    studies, i = [], 0
    while i < len(argv):
        a = argv[i]
        if a in ("--harness", "--results", "-o"):
            if i + 1 >= len(argv):
                fail("%s needs a value" % a)
            opts[a.lstrip("-")] = argv[i + 1]
            i += 2
        elif a.startswith("-"):
            fail("summary: unknown option %s" % a)
        else:
            studies.append(a)
            i += 1
    if not opts["harness"] or not opts["o"]:
        fail("usage: peers.py summary --harness BIN --results DIR -o OUT.tsv STUDY...")
    install_handlers()
    work = tempfile.mkdtemp(prefix="hx-peers-summary.")
    TEMPS.add(work)
    try:
        summary_rows(opts, studies, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def summary_rows(opts, studies, work):
    out = []
    for study in studies:
        peer = read_table(os.path.join(opts["results"], "peers-%s.tsv" % study))
        if peer is None:
            continue
        # the study's long table (one row per estimator, quantity, mesh): STUDY-long.tsv
        # beside a summary-layout STUDY.tsv, else STUDY.tsv
        ours = None
        for name in ("%s-long.tsv" % study, "%s.tsv" % study):
            t = read_table(os.path.join(opts["results"], name))
            if t is not None and (not t or all(c in t[0] for c in ("estimator", "quantity", "h", "seed", "rms"))):
                ours = t
                break
        with open(os.path.join(opts["results"], "peers-%s.tsv" % study)) as f:
            pheader = next(l for l in f if not l.startswith("#")).rstrip("\n").split("\t")
        curves = {}
        for r in peer:
            curves.setdefault((r["estimator"], r["quantity"]) + tuple(r.get(c, "-") for c in CURVE), []).append(r)
        for key, prows in curves.items():
            label, q = key[:2]
            want = CLOSEST.get((label, q), CLOSEST.get((label, None), []))
            orows, name = [], want[0] if want else "-"
            if ours:
                for cand in want:
                    orows = [r for r in ours if r.get("estimator") == cand and r.get("quantity") == q and
                             tuple(r.get(c, "-") for c in CURVE) == key[2:]]
                    if orows:
                        name = cand
                        break
                # one normal source of ours: the study's first for this estimator
                if orows:
                    src = orows[0]["normals"]
                    orows = [r for r in orows if r["normals"] == src]
            ok = [r for r in prows if r.get("status") == "ok"]
            notok = sorted({r["status"] for r in prows if r.get("status") != "ok"})
            # a curve with some sizes skipped (MeshLab above its vertex limit) is still
            # compared on the sizes it has; "note" names the others
            status = "ok" if ok and set(notok) <= {"skipped"} else "; ".join(notok) or "ok"
            note = "; ".join("%s at h = %s" % (st, ", ".join(sorted({r["h"] for r in prows if r["status"] == st},
                                                                   key=float, reverse=True))) for st in notok) or "-"
            if status == "ok" and ours is None:
                status = "no study table (make reproduce)"
            elif status == "ok" and not orows:
                # the estimator may be in the study without this quantity (irregular's
                # jet2 and jet3 write no normal rows)
                status = ("%s has no %s rows in the study" % (name, q)
                          if any(r.get("estimator") == name for r in ours) else "%s not in the study" % name)
            pooled = any(r["seed"] == "all" for r in prows)
            seed = "all" if pooled else prows[0]["seed"]
            pick = lambda rows: {"%.6g" % float(r["h"]): r for r in rows if r["seed"] == seed}
            pp, oo = pick(ok), pick(orows)
            common = [h for h in pp if h in oo] if orows else list(pp)
            row = {c: "-" for c in SUMMARY_COLS}
            row.update({"study": study, "peer": label, "quantity": q, "peer_normals": prows[0]["normals"],
                        "ours": name, "ours_normals": orows[0]["normals"] if orows else "-",
                        "sizes": str(len({r["h"] for r in prows})), "seed": seed, "status": status, "note": note})
            row.update(dict(zip(CURVE, key[2:])))
            if common:
                hf = min(common, key=float)
                p = pp[hf]
                row["h_finest"] = p["h"]
                row.update({"peer_rms": p["rms"], "peer_median": p["median"], "peer_us_per_vertex": p["us_per_vertex"]})
                if orows:
                    o = oo[hf]
                    row.update({"ours_rms": o["rms"], "ours_median": o["median"],
                                "ours_us_per_vertex": o["us_per_vertex"]})
                    try:
                        row["rms_ratio"] = "%.4g" % (float(p["rms"]) / float(o["rms"]))
                    except (ValueError, ZeroDivisionError):
                        pass
            if ok:
                row["peer_order_rms"], row["peer_order_median"] = fitted_orders(opts["harness"], pheader, ok, work)
            if orows:
                # ours fitted on the sizes the peer has (the same range of h)
                hs = {"%.6g" % float(r["h"]) for r in ok}
                same = [r for r in orows if "%.6g" % float(r["h"]) in hs]
                row["ours_order_rms"], row["ours_order_median"] = fitted_orders(opts["harness"], pheader[:-1], same, work)
            out.append(row)
    tmp = temp_for(opts["o"])
    with open(tmp, "w") as f:
        f.write("\t".join(SUMMARY_COLS) + "\n")
        for r in out:
            f.write("\t".join(r[c] for c in SUMMARY_COLS) + "\n")
    commit(tmp, opts["o"])
    sys.stderr.write("peers: wrote %s (%d rows)\n" % (opts["o"], len(out)))


# ---- agreement: relative RMS difference of two per-vertex columns ------------------
def column(path, name):
    with open(path) as f:
        hdr = f.readline().rstrip("\n").split("\t")
        if name not in hdr:
            fail("%s: no column %s" % (path, name))
        k = hdr.index(name)
        return [float(line.rstrip("\n").split("\t")[k]) for line in f]


def cmd_compare(argv):
    """relative RMS difference sqrt(sum (a-b)^2 / sum b^2) over the vertices where the
    mask PLY's interior is 1 (all vertices without a mask) and both are finite; prints
    'relrms N_compared N_nonfinite'."""
    if len(argv) not in (4, 5):
        fail("usage: peers.py compare A.tsv COLA B.tsv COLB [MASK.ply]")
    a, b = column(argv[0], argv[1]), column(argv[2], argv[3])
    if len(a) != len(b):
        fail("%s has %d rows, %s %d" % (argv[0], len(a), argv[2], len(b)))
    mask = [1] * len(a)
    if len(argv) == 5:
        verts, _ = read_ply(argv[4])
        mask = verts["interior"]
    num = den = 0.0
    n = bad = 0
    for x, y, m in zip(a, b, mask):
        if not m:
            continue
        if not (math.isfinite(x) and math.isfinite(y)):
            bad += 1
            continue
        num += (x - y) ** 2
        den += y * y
        n += 1
    print("%.6e %d %d" % (math.sqrt(num / den) if den > 0 else float("nan"), n, bad))


def main():
    if len(sys.argv) < 2:
        fail("usage: peers.py run|meshlab|compare|summary ... (see the top of %s)" % __file__)
    cmd = {"run": cmd_run, "meshlab": cmd_meshlab, "compare": cmd_compare, "summary": cmd_summary}.get(sys.argv[1])
    if cmd is None:
        fail("unknown command %s (run, meshlab, compare, summary)" % sys.argv[1])
    cmd(sys.argv[2:])


if __name__ == "__main__":
    main()
