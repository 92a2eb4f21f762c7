#!/usr/bin/python3
"""What calling the engine from Python costs (issue #26, Speed): a benchmark,
not a test.

    PYTHONPATH=build/release/python /usr/bin/python3 python/bench/bench_python.py \
        build/release/app/granular [--runs 5] [--out bench_python.csv]

1. The teaching sweep: `granular run teaching` (the process's wall time) against
   list(granular.run("teaching")) in this process, alternating, medians of
   --runs, wall and CPU time; the target is at most 1.05 of the CLI.
2. Reading State.positions of a 10^6-grain state (a view, no copy): the median
   of 1000 reads; the target is under 1 ms. The one copy, World.state (which
   also measures the state), is timed beside it.

Writes a CSV (what, median_s, runs, ratio, machine) and prints it.
"""
import argparse
import csv
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np

import granular


def machine():
    model = "unknown CPU"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return f"{model}, {os.cpu_count()} hardware threads"


def median(v):
    return float(np.median(v))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("granular", help="the granular binary of the same build")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out", default="bench_python.csv")
    ap.add_argument("--grains", type=int, default=1_000_000)
    a = ap.parse_args()

    # Wall time, and CPU time (on a shared machine the steadier of the two).
    cli, py, cli_cpu, py_cpu = [], [], [], []
    work = tempfile.mkdtemp()
    for _ in range(a.runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run([a.granular, "run", "teaching", "--quiet", "--out", os.path.join(work, "t.csv")], check=True,
                       capture_output=True)
        cli.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cli_cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        t, c = time.perf_counter(), time.process_time()
        rows = list(granular.run("teaching"))
        py.append(time.perf_counter() - t)
        py_cpu.append(time.process_time() - c)
    assert [granular.results_header()] + [s.csv_row() for s in rows] == \
        open(os.path.join(work, "t.csv")).read().splitlines(), "the sweeps differ"

    # A 10^6-grain packing: the seed's grains in a box as tall as the seed's at
    # the same nu (width 10 sqrt(N / 100)).
    scene = granular.Scene("seed", **{"grains.count": a.grains, "box.width": 10.0 * (a.grains / 100) ** 0.5})
    world = granular.World(scene)
    t = time.perf_counter()
    state = world.state
    capture = time.perf_counter() - t
    reads = []
    for _ in range(1000):
        t = time.perf_counter()
        p = state.positions
        reads.append(time.perf_counter() - t)
    assert p.shape == (len(state.radii), 2) and not p.flags.owndata

    name = machine()
    table = [
        ("teaching sweep, granular run (process), wall", median(cli), a.runs, 1.0),
        ("teaching sweep, granular.run (in process), wall", median(py), a.runs, median(py) / median(cli)),
        ("teaching sweep, granular run (process), CPU", median(cli_cpu), a.runs, 1.0),
        ("teaching sweep, granular.run (in process), CPU", median(py_cpu), a.runs, median(py_cpu) / median(cli_cpu)),
        (f"State.positions read, {len(state.radii)} particles", median(reads), 1000, ""),
        (f"World.state (the one copy, and measure()), {len(state.radii)} particles", capture, 1, ""),
    ]
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["what", "median_s", "runs", "ratio", "machine"])
        for row in table:
            w.writerow([row[0], f"{row[1]:.6g}", row[2], f"{row[3]:.4f}" if row[3] != "" else "", name])
    print(open(a.out).read(), end="")
    ratio = median(py_cpu) / median(cli_cpu)
    ok = ratio <= 1.05 and median(reads) < 1e-3
    print(f"targets: Python/CLI CPU time {ratio:.3f} (<= 1.05), positions {median(reads) * 1e6:.2f} us "
          f"(< 1000 us): {'met' if ok else 'NOT met'}", file=sys.stderr)


if __name__ == "__main__":
    main()
