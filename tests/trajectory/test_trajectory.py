#!/usr/bin/python3
"""Trajectories and force networks read back by independent readers.

    test_trajectory.py CASE GRANULAR OUTPUT_DIR [LMP]

Cases: extxyz (ASE), vtk (VTK's XML readers), dump_local (the layout LAMMPS
documents, and LAMMPS's own dump local of the same state when LMP is given),
resume (an interrupted and resumed run writes the same files, byte for byte, as one
that never stopped), bad_input (clear errors, nothing overwritten).

Every value is checked against what does not come from the file under test: the
configuration CSV of the same state (--dump) for positions, velocities, radii,
masses and kinds, and a brute-force recount (all pairs, minimum image) of the
contacts, their forces (F = k_n delta - gamma_n m_ij v_n), each grain's net force,
contact count and rattler flag.
"""
import csv
import glob
import math
import os
import re
import shutil
import subprocess
import sys

import numpy as np

CASE, GRANULAR, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
LMP = sys.argv[4] if len(sys.argv) > 4 else ""
WORK = os.path.join(OUT, CASE)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def run(args, expect=0):
    p = subprocess.run([GRANULAR] + args, capture_output=True, text=True, timeout=240)
    if p.returncode != expect:
        print(p.stdout, p.stderr)
        raise SystemExit("granular %s: exit %d, expected %d" % (" ".join(args), p.returncode, expect))
    return p


def fresh_dir(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(os.path.dirname(d), exist_ok=True)
    return d


def read_configuration(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    cols = {k: np.array([float(r[k]) for r in rows]) for k in ("x", "y", "radius", "vx", "vy", "mass")}
    cols["kind"] = np.array([r["kind"] for r in rows])
    return cols


def recount(c, width, height_or_none, k_n, gamma_n):
    """Contacts by brute force over all pairs (i free, i < j), minimum image in x
    (and y when periodic): (i, j, dx, dy, force, overlap); net force, counts, rattlers."""
    n = len(c["x"])
    free = c["kind"] == "free"
    out = []
    fx, fy = np.zeros(n), np.zeros(n)
    count = np.zeros(n, dtype=int)
    for i in range(n):
        if not free[i]:
            continue
        for j in range(i + 1, n):
            dx = c["x"][i] - c["x"][j]
            dx -= width * round(dx / width)
            dy = c["y"][i] - c["y"][j]
            if height_or_none:
                dy -= height_or_none * round(dy / height_or_none)
            r = math.hypot(dx, dy)
            reach = c["radius"][i] + c["radius"][j]
            if r >= reach:
                continue
            nx, ny = dx / r, dy / r
            vn = (c["vx"][i] - c["vx"][j]) * nx + (c["vy"][i] - c["vy"][j]) * ny
            m = c["mass"][i] * c["mass"][j] / (c["mass"][i] + c["mass"][j])
            f = k_n * (reach - r) - gamma_n * m * vn
            out.append((i, j, dx, dy, f, reach - r))
            fx[i] += f * nx
            fy[i] += f * ny
            fx[j] -= f * nx
            fy[j] -= f * ny
            count[i] += 1
            count[j] += 1
    # Rattlers: free grains with fewer than 3 contacts, removed until none is left.
    deg = count.copy()
    rattler = np.zeros(n, dtype=int)
    changed = True
    while changed:
        changed = False
        for i in range(n):
            if free[i] and not rattler[i] and deg[i] < 3:
                rattler[i] = 1
                changed = True
                for (a, b, *_rest) in out:
                    other = b if a == i else a if b == i else None
                    if other is not None and free[other] and not rattler[other]:
                        deg[other] -= 1
    return out, fx, fy, count, rattler


def close(a, b, tol=1e-12):
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def compare_grains(label, c, got, tol=0.0):
    """Per-particle values from a reader against the configuration CSV (exact)."""
    for key in ("x", "y", "radius", "vx", "vy", "mass"):
        diff = np.max(np.abs(got[key] - c[key]))
        check(diff <= tol, "%s: %s differs from the configuration CSV by %g" % (label, key, diff))
    check(list(got["kind"]) == list(c["kind"]), "%s: kinds differ from the configuration CSV" % label)


def compare_network(label, truth, contacts):
    """contacts: {(i, j): (dx, dy, force, overlap)} read from the file (0-based ids)."""
    want = {(i, j): (dx, dy, f, o) for (i, j, dx, dy, f, o) in truth}
    check(set(want) == set(contacts), "%s: contact set differs from a brute-force recount (%d vs %d; missing %s, "
          "extra %s)" % (label, len(contacts), len(want), sorted(set(want) - set(contacts))[:3],
                         sorted(set(contacts) - set(want))[:3]))
    worst = 0.0
    for key in set(want) & set(contacts):
        for a, b in zip(want[key], contacts[key]):
            worst = max(worst, abs(a - b) / max(1.0, abs(a)))
    check(worst <= 1e-12, "%s: contact values differ from the recount by %g (relative)" % (label, worst))


# ---------------------------------------------------------------------------
def case_extxyz():
    import ase.io
    d = fresh_dir("traj")
    dump = os.path.join(WORK, "final.csv")
    run(["run", "seed", "--quiet", "--set", "protocol.nu_end=0.88", "--set", "contact.gamma_n=0.5",
         "--out", os.path.join(WORK, "seed.csv"), "--dump", dump, "--trajectory", d])
    frames = sorted(glob.glob(os.path.join(d, "frame_*.xyz")))
    with open(os.path.join(WORK, "seed.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(frames) == len(rows), "one frame per recorded state: %d frames, %d rows" % (len(frames), len(rows)))
    check(len(glob.glob(os.path.join(d, "contacts_*.dump"))) == len(rows), "one force network per recorded state")
    # Every frame: its steps and nu are the CSV's, its contacts the recount of its own positions.
    for path, row in zip(frames, rows):
        a = ase.io.read(path, format="extxyz")
        check(a.info["step"] == int(row["step"]), "%s: step %s, the CSV row says %s" % (path, a.info["step"], row["step"]))
        check(abs(a.info["nu"] - float(row["nu"])) < 1e-9, "%s: nu %s vs CSV %s" % (path, a.info["nu"], row["nu"]))
        check(a.info["relaxed"] is True or a.info["relaxed"] == "T", "%s: relaxed flag" % path)
    # The last frame against the final configuration, value by value.
    a = ase.io.read(frames[-1], format="extxyz")
    c = read_configuration(dump)
    pos, velo = a.get_positions(), a.arrays["velo"]
    got = {"x": pos[:, 0], "y": pos[:, 1], "radius": a.arrays["radius"], "vx": velo[:, 0], "vy": velo[:, 1],
           "mass": a.arrays["mass"], "kind": a.arrays["kind"]}
    compare_grains("extxyz (ASE)", c, got)
    check(list(a.arrays["id"]) == list(range(1, len(c["x"]) + 1)), "ids are 1..N in configuration order")
    check(list(a.arrays["type"]) == [{"free": 1, "bottom": 2, "top": 3}[k] for k in c["kind"]], "types 1/2/3")
    width = a.cell[0][0]
    check(width == 10.0, "the cell width is the box's (%s)" % width)
    check(list(a.pbc) == [True, False, False], "pbc: periodic in x only between walls (%s)" % a.pbc)
    check(a.info["k_n"] == 1.0 and a.info["gamma_n"] == 0.5, "the contact law is the scene's")
    # Every frame's per-grain columns against a recount of its own positions.
    rattlers_seen = contacts_seen = 0
    for path in frames:
        a = ase.io.read(path, format="extxyz")
        pos, velo = a.get_positions(), a.arrays["velo"]
        own = {"x": pos[:, 0], "y": pos[:, 1], "radius": a.arrays["radius"], "vx": velo[:, 0], "vy": velo[:, 1],
               "mass": a.arrays["mass"], "kind": a.arrays["kind"]}
        truth, fx, fy, count, rattler = recount(own, width, None, a.info["k_n"], a.info["gamma_n"])
        check(a.info["contacts_total"] == len(truth), "%s: contacts_total %s vs %d" % (path, a.info["contacts_total"],
                                                                                       len(truth)))
        f = a.arrays["forces"]
        worst = np.max(np.abs(f[:, :2] - np.c_[fx, fy]))
        check(worst < 1e-12, "%s: net forces are the sum of the recounted contacts (max diff %g)" % (path, worst))
        check(list(a.arrays["contacts"]) == list(count), "%s: contact counts" % path)
        check(list(a.arrays["rattler"]) == list(rattler), "%s: rattler flags (%d vs %d rattlers)" %
              (path, sum(a.arrays["rattler"]), sum(rattler)))
        rattlers_seen += sum(rattler)
        contacts_seen += len(truth)
    check(rattlers_seen > 0 and contacts_seen > 100, "the frames test something: contacts and rattlers")
    # --every K: a frame at step 0 and every K steps, none in between.
    d2 = fresh_dir("every")
    run(["run", "seed", "--quiet", "--set", "protocol.nu_end=0.80", "--out", os.path.join(WORK, "e.csv"),
         "--trajectory", d2, "--every", "2500"])
    steps = [int(re.search(r"frame_(\d+)", p).group(1)) for p in sorted(glob.glob(os.path.join(d2, "frame_*.xyz")))]
    check(steps[:3] == [0, 2500, 5000] and all(s % 2500 == 0 for s in steps), "--every 2500 steps: %s" % steps[:5])
    check(steps == list(range(0, steps[-1] + 1, 2500)), "no frame missing with --every")
    last = ase.io.read(os.path.join(d2, "frame_%010d.xyz" % steps[-1]), format="extxyz")
    check(last.info["step"] == steps[-1], "the frame's step is its name's")
    moving = ase.io.read(os.path.join(d2, "frame_%010d.xyz" % 2500), format="extxyz")
    check(np.any(moving.arrays["velo"] != 0), "frames between states are moving states (velocities written)")


def case_vtk():
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    d = fresh_dir("traj")
    dump = os.path.join(WORK, "final.csv")
    # The periodic box: contacts across both seams end at image points.
    run(["run", "periodic", "--quiet", "--set", "protocol.nu_end=0.86", "--out", os.path.join(WORK, "p.csv"),
         "--dump", dump, "--trajectory", d, "--format", "vtk"])
    frames = sorted(glob.glob(os.path.join(d, "frame_*.vtp")))
    with open(os.path.join(WORK, "p.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(frames) == len(rows) and len(frames) > 2, "one .vtp per recorded state (%d, %d)" % (len(frames), len(rows)))
    # The .pvd through VTK's own reader of collections: every frame, in time order.
    pvd = os.path.join(d, "trajectory.pvd")
    files = re.findall(r'file="([^"]+)"', open(pvd).read())
    times = [float(t) for t in re.findall(r'timestep="([^"]+)"', open(pvd).read())]
    check(files == [os.path.basename(p) for p in frames], "the .pvd lists every frame in order")
    check(all(b > a for a, b in zip(times, times[1:])), "the .pvd's times increase")
    if hasattr(vtk, "vtkPVDReader"):
        pr = vtk.vtkPVDReader()
        pr.SetFileName(pvd)
        pr.UpdateInformation()
        check(pr.GetNumberOfTimeSteps() == len(frames), "vtkPVDReader sees %d steps" % pr.GetNumberOfTimeSteps())
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(frames[-1])
    r.Update()
    o = r.GetOutput()
    pd, cd = o.GetPointData(), o.GetCellData()
    arr = lambda data, name: vtk_to_numpy(data.GetArray(name))
    c = read_configuration(dump)
    n = len(c["x"])
    pts = vtk_to_numpy(o.GetPoints().GetData())
    image = arr(pd, "image")
    check(list(image[:n]) == [0] * n and all(image[n:] == 1), "grains first, then image points")
    ids = arr(pd, "id")
    check(list(ids[:n]) == list(range(1, n + 1)), "ids 1..N")
    vel, force = arr(pd, "velocity"), arr(pd, "force")
    kind = np.array([{1: "free", 2: "bottom", 3: "top"}[t] for t in arr(pd, "type")[:n]])
    got = {"x": pts[:n, 0], "y": pts[:n, 1], "radius": arr(pd, "radius")[:n], "vx": vel[:n, 0], "vy": vel[:n, 1],
           "mass": arr(pd, "mass")[:n], "kind": kind}
    compare_grains("vtp (VTK)", c, got)
    field = o.GetFieldData()
    cell = vtk_to_numpy(field.GetArray("cell")).ravel()
    width, height = cell[1], cell[3] - cell[2]
    check(vtk_to_numpy(field.GetArray("periodic_y"))[0] == 1, "periodic_y in the field data")
    gamma = 1.0  # the periodic preset's gamma_n (the scene's default)
    truth, fx, fy, count, rattler = recount(c, width, height, 1.0, gamma)
    # Lines: one per contact, from grain i to grain j or to j's image.
    lines = o.GetLines()
    conn = vtk_to_numpy(lines.GetConnectivityArray())
    offs = vtk_to_numpy(lines.GetOffsetsArray())
    check(o.GetNumberOfLines() == len(truth), "one line per contact (%d vs %d)" % (o.GetNumberOfLines(), len(truth)))
    check(all(np.diff(offs) == 2), "every line has two points")
    cforce, overlap, branch = arr(cd, "force"), arr(cd, "overlap"), arr(cd, "branch")
    id1, id2 = arr(cd, "id1"), arr(cd, "id2")
    seen = {}
    crossing = 0
    for k in range(o.GetNumberOfLines()):
        a, b = conn[offs[k]], conn[offs[k] + 1]
        i, j = ids[a] - 1, ids[b] - 1
        check(i == id1[k] - 1 and j == id2[k] - 1, "line %d joins the points of its ids" % k)
        # The segment is the contact's branch vector, whether or not it crosses a seam.
        seg = pts[a, :2] - pts[b, :2]
        check(np.max(np.abs(seg - branch[k, :2])) < 1e-12, "line %d is the branch vector" % k)
        crossing += image[b]
        seen[(i, j)] = (branch[k, 0], branch[k, 1], cforce[k], overlap[k])
    compare_network("vtp lines", truth, seen)
    check(crossing > 0, "some contact crosses a seam (an image point is used): %d" % crossing)
    check(np.max(np.abs(force[:n, 0] - fx)) < 1e-12 and np.max(np.abs(force[:n, 1] - fy)) < 1e-12, "net forces")
    check(list(arr(pd, "contacts")[:n]) == list(count), "contact counts")
    check(list(arr(pd, "rattler")[:n]) == list(rattler), "rattler flags")


def parse_dump_local(path):
    """LAMMPS dump local, by its documented layout (dump local command): ITEM:
    TIMESTEP, the step; ITEM: NUMBER OF ENTRIES, the count; ITEM: BOX BOUNDS and
    three boundary flags, three lines of lo hi; ITEM: ENTRIES and the column names;
    one line per entry."""
    lines = open(path).read().splitlines()
    assert lines[0] == "ITEM: TIMESTEP", lines[0]
    step = int(lines[1])
    assert lines[2] == "ITEM: NUMBER OF ENTRIES", lines[2]
    n = int(lines[3])
    m = re.fullmatch(r"ITEM: BOX BOUNDS( [pfsm]{2}){3}", lines[4])
    assert m, lines[4]
    flags = lines[4].split()[3:]
    bounds = [tuple(float(v) for v in lines[5 + k].split()) for k in range(3)]
    assert lines[8].startswith("ITEM: ENTRIES "), lines[8]
    columns = lines[8].split()[2:]
    entries = [l.split() for l in lines[9:]]
    assert len(entries) == n, (len(entries), n)
    assert all(len(e) == len(columns) for e in entries)
    return step, flags, bounds, columns, entries, lines


def case_dump_local():
    d = fresh_dir("traj")
    dump = os.path.join(WORK, "final.csv")
    run(["run", "seed", "--quiet", "--set", "protocol.nu_end=0.87", "--out", os.path.join(WORK, "s.csv"),
         "--dump", dump, "--trajectory", d])
    nets = sorted(glob.glob(os.path.join(d, "contacts_*.dump")))
    step, flags, bounds, columns, entries, lines = parse_dump_local(nets[-1])
    check(columns == ["index", "id1", "id2", "dx", "dy", "force", "overlap"], "columns %s" % columns)
    check(flags == ["pp", "ff", "pp"], "boundary flags: periodic x, fixed y, 2D z (%s)" % flags)
    check(bounds[0] == (0.0, 10.0), "x bounds are the box width")
    check([int(e[0]) for e in entries] == list(range(1, len(entries) + 1)), "index runs 1..n")
    c = read_configuration(dump)
    check(bounds[1][0] <= min(c["y"] - c["radius"]) and bounds[1][1] >= max(c["y"] + c["radius"]),
          "y bounds hold every particle")
    truth, *_ = recount(c, 10.0, None, 1.0, 1.0)
    got = {(int(e[1]) - 1, int(e[2]) - 1): tuple(float(v) for v in e[3:7]) for e in entries}
    compare_network("dump local", truth, got)
    with open(os.path.join(WORK, "s.csv")) as f:
        rows = list(csv.DictReader(f))
    check(step == int(rows[-1]["step"]), "the dump's TIMESTEP is the state's step")
    check(len(nets) == len(rows), "a force network per recorded state")
    if not LMP:
        print("lmp not found: LAMMPS's own dump local not compared (apt-get install lammps)")
        return
    # LAMMPS itself: the same state, its gran/hooke contacts through compute
    # pair/local, written by dump local. Its header must read as ours does, and
    # its touching pairs and forces must be ours.
    lw = os.path.join(WORK, "lammps")
    os.makedirs(lw, exist_ok=True)
    types = {"free": 1, "bottom": 2, "top": 3}
    with open(os.path.join(lw, "data.state"), "w") as f:
        f.write("state from %s\n\n%d atoms\n3 atom types\n\n" % (dump, len(c["x"])))
        f.write("0 10 xlo xhi\n%r %r ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n" % bounds[1])
        for i in range(len(c["x"])):
            f.write("%d %d %r 1 %r %r 0\n" % (i + 1, types[c["kind"][i]], 2 * c["radius"][i], c["x"][i], c["y"][i]))
        f.write("\nVelocities\n\n")
        for i in range(len(c["x"])):
            f.write("%d %r %r 0 0 0 0\n" % (i + 1, c["vx"][i], c["vy"][i]))
    with open(os.path.join(lw, "in.state"), "w") as f:
        f.write("units lj\natom_style sphere\ndimension 2\nboundary p f p\ncomm_modify vel yes\n"
                "read_data data.state\n")
        for i in range(len(c["x"])):
            f.write("set atom %d mass %r\n" % (i + 1, c["mass"][i]))
        f.write("pair_style gran/hooke 1 0 1 0 0 0\npair_coeff * *\n"
                "neigh_modify exclude type 2 2 exclude type 3 3 exclude type 2 3\n"
                "compute pairs all pair/local dist force\ncompute ids all property/local patom1 patom2\n"
                "dump net all local 1 lammps.dump index c_ids[1] c_ids[2] c_pairs[1] c_pairs[2]\n"
                "dump_modify net format float %%.17g\n"
                "reset_timestep %d\nrun 0\n" % step)
    p = subprocess.run([LMP, "-in", "in.state", "-log", "none", "-screen", "none"], cwd=lw, capture_output=True,
                       text=True, timeout=120)
    check(p.returncode == 0, "lmp ran the state (%s)" % p.stderr[-300:])
    if p.returncode != 0:
        return
    lstep, lflags, lbounds, lcolumns, lentries, llines = parse_dump_local(os.path.join(lw, "lammps.dump"))
    check(lstep == step, "LAMMPS wrote the same TIMESTEP")
    check(lflags == flags, "LAMMPS's boundary flags %s are ours %s" % (lflags, flags))
    check([l for l in llines[:9] if l.startswith("ITEM:")][:3] == [l for l in lines[:9] if l.startswith("ITEM:")][:3],
          "the ITEM lines before ENTRIES are LAMMPS's")
    check(all(len(a.split()) == len(b.split()) for a, b in zip(llines[5:8], lines[5:8])), "bounds lines as LAMMPS's")
    lam = {}
    for e in lentries:
        i, j, dist, force = int(e[1]) - 1, int(e[2]) - 1, float(e[3]), float(e[4])
        if dist < c["radius"][i] + c["radius"][j]:
            lam[tuple(sorted((i, j)))] = force
    ours = {k: v[2] for k, v in got.items()}
    check(set(lam) == set(ours), "LAMMPS's touching pairs are ours (%d vs %d)" % (len(lam), len(ours)))
    worst = max((abs(lam[k] - ours[k]) for k in set(lam) & set(ours)), default=0.0)
    check(worst < 1e-12, "LAMMPS's pair forces are ours to %g" % worst)


def listing(d):
    return {os.path.basename(p): open(p, "rb").read() for p in sorted(glob.glob(os.path.join(d, "*")))}


def case_resume():
    for fmt, every in (("extxyz", ["--every", "1500"]), ("vtk", ["--every", "1500"]), ("extxyz", ["--relaxed-only"])):
        tag = fmt + every[0]
        whole = fresh_dir("whole_" + tag)
        base = ["run", "seed", "--quiet", "--set", "protocol.nu_end=0.80"]
        run(base + ["--out", os.path.join(WORK, "whole_%s.csv" % tag), "--trajectory", whole, "--format", fmt] + every)
        cut = fresh_dir("cut_" + tag)
        csv_cut = os.path.join(WORK, "cut_%s.csv" % tag)
        ckpt = csv_cut + ".ckpt"
        # Stopped as by Ctrl-C at a step that is not a frame step, then at one that is.
        run(base + ["--out", csv_cut, "--trajectory", cut, "--format", fmt, "--stop-after-steps", "4000"] + every,
            expect=130)
        shutil.copy(ckpt, ckpt + ".first")
        run(["run", "--resume", ckpt, "--quiet", "--stop-after-steps", "2000"], expect=130)
        run(["run", "--resume", ckpt, "--quiet"])
        a, b = listing(whole), listing(cut)
        check(sorted(a) == sorted(b), "%s: the resumed trajectory has the same files (%d vs %d; missing %s, extra %s)"
              % (tag, len(a), len(b), sorted(set(a) - set(b))[:3], sorted(set(b) - set(a))[:3]))
        different = [k for k in a if k in b and a[k] != b[k]]
        check(not different, "%s: resumed files differ byte for byte: %s" % (tag, different[:3]))
        check(not glob.glob(os.path.join(cut, "*.tmp")), "no temporary file left")
        # Resumed again from the first, older checkpoint: the folder holds frames
        # past it, which are dropped and written again; the same files result.
        run(["run", "--resume", ckpt + ".first", "--quiet"])
        c = listing(cut)
        check(sorted(a) == sorted(c) and all(a[k] == c[k] for k in a),
              "%s: resumed from an older checkpoint, the same files again" % tag)
    print("resume: frames and networks identical to an uninterrupted run")


def case_bad_input():
    d = fresh_dir("used")
    run(["run", "seed", "--quiet", "--set", "protocol.nu_end=0.76", "--out", os.path.join(WORK, "u.csv"),
         "--trajectory", d])
    before = listing(d)
    p = run(["run", "seed", "--quiet", "--out", os.path.join(WORK, "u2.csv"), "--trajectory", d], expect=4)
    check("already holds" in p.stderr and "nothing was overwritten" in p.stderr and "--trajectory DIR" in p.stderr,
          "a used folder is refused: %s" % p.stderr.strip())
    check(listing(d) == before, "the earlier trajectory is untouched")
    check(not os.path.exists(os.path.join(WORK, "u2.csv")), "a refused run leaves no CSV")
    blocker = os.path.join(WORK, "a_file")
    open(blocker, "w").write("x")
    p = run(["run", "seed", "--quiet", "--out", os.path.join(WORK, "u3.csv"), "--trajectory", blocker], expect=4)
    check("is a file" in p.stderr, "a file as the folder: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--out", os.path.join(WORK, "u4.csv"), "--trajectory",
             os.path.join(blocker, "sub")], expect=4)
    check("cannot write the trajectory folder" in p.stderr, "a folder under a file: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--trajectory", fresh_dir("z"), "--every", "0"], expect=1)
    check("'0' must be a whole number of MD steps >= 1" in p.stderr, "--every 0: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--trajectory", fresh_dir("z"), "--format", "pdb"], expect=1)
    check("pdb" in p.stderr and "extxyz" in p.stderr, "an unknown format names the choices: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--every", "10"], expect=1)
    check("--trajectory DIR" in p.stderr, "--every without a folder: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--trajectory", fresh_dir("z"), "--every", "5", "--relaxed-only"], expect=1)
    check("excludes" in p.stderr, "--every with --relaxed-only: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--set", "output.trajectory_every=-3"], expect=2)
    check("output.trajectory_every = -3" in p.stderr and "0 writes one frame per recorded state" in p.stderr,
          "a negative interval in the scene: %s" % p.stderr.strip())
    p = run(["run", "seed", "--quiet", "--set", "output.trajectory_format=xyz"], expect=2)
    check("extxyz" in p.stderr, "an unknown format in the scene: %s" % p.stderr.strip())


os.makedirs(WORK, exist_ok=True)
{"extxyz": case_extxyz, "vtk": case_vtk, "dump_local": case_dump_local, "resume": case_resume,
 "bad_input": case_bad_input}[CASE]()
if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("ok")
