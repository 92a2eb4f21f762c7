#!/usr/bin/python3
"""The step's vector paths against the baseline one (README, "Vector paths").

    /usr/bin/python3 tests/bench/bench_vector_paths.py [BUILD_DIR] [CSV] [REPEATS]

For each path this processor has (GRANULAR_VECTOR_PATH=baseline|avx2|avx512),
interleaved so that every path sees the same machine: `granular jam teaching
--threads 1 --quiet` (FIRE, one thread: the first half step is a fifth of its step on the baseline path)
and `granular bench teaching --steps 2000 --quiet` (dashpot MD from the loose
placement, where integration is half the step), and the seed's and the teaching
scene's certified sweeps, `granular run seed|teaching --threads 1 --quiet` (the
baseline path is the engine before its vector paths, the best one after). Every
path must print the same `jam` and `run` lines as the baseline: the paths give
the same bits. CSV columns: path, task, repeat, seconds (wall time; bench:
seconds per 2000 steps from its rate), output (the jam or run line). Prints two
Markdown tables of the medians and the ratios to the baseline.
"""
import csv
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
out_csv = sys.argv[2] if len(sys.argv) > 2 else "bench_vector_paths.csv"
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
binary = os.path.abspath(os.path.join(build, "app", "granular"))


def supported():
    paths = ["baseline"]
    flags = open("/proc/cpuinfo").read().split()
    if "avx2" in flags:
        paths.append("avx2")
    if "avx512f" in flags:
        paths.append("avx512")
    return paths


SWEEPS = {"seed_sweep": "seed", "teaching_sweep": "teaching"}  # the certified sweeps, `granular run`


def run(path, task, repeat):
    env = dict(os.environ, GRANULAR_VECTOR_PATH=path)
    work = tempfile.mkdtemp()
    if task == "jam":
        cmd = [binary, "jam", "teaching", "--threads", "1", "--quiet", "--out", os.path.join(work, "j.csv")]
    elif task in SWEEPS:
        cmd = [binary, "run", SWEEPS[task], "--threads", "1", "--quiet"]  # results CSV into the scratch folder
    else:
        cmd = [binary, "bench", "teaching", "--steps", "2000", "--quiet"]
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True, cwd=work)
    seconds = time.perf_counter() - t0
    if "GRANULAR_VECTOR_PATH" in r.stderr:
        raise SystemExit("bench_vector_paths: %s was not followed: %s" % (path, r.stderr))
    output = re.sub(r" is in \S+$", "", r.stdout.strip())  # the --out path differs run to run
    if task == "bench":
        rate = float(r.stdout.split()[0])  # grain-steps per second (median of its repeats)
        grains = 2000
        seconds = grains * 2000 / rate
        output = ""
    return {"path": path, "task": task, "repeat": repeat, "seconds": "%.4f" % seconds, "output": output}


paths = supported()
rows = []
for repeat in range(1, repeats + 1):
    for task in ("jam", "bench", "seed_sweep", "teaching_sweep"):
        for path in paths:
            rows.append(run(path, task, repeat))
with open(out_csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=["path", "task", "repeat", "seconds", "output"])
    w.writeheader()
    w.writerows(rows)


def median(path, task):
    return statistics.median(float(r["seconds"]) for r in rows if r["path"] == path and r["task"] == task)


def same_as_baseline(path, task):
    base = {r["output"] for r in rows if r["path"] == "baseline" and r["task"] == task}
    return {r["output"] for r in rows if r["path"] == path and r["task"] == task} == base and len(base) == 1



print("| path | `granular jam teaching --threads 1` | ratio | same result as baseline | `granular bench teaching`, "
      "ns per grain-step | ratio |")
print("|---|---|---|---|---|---|")
for path in paths:
    same = same_as_baseline(path, "jam")
    jam, bench = median(path, "jam"), median(path, "bench")
    print("| %s | %.2f s | %.2f | %s | %.2f | %.2f |" % (
        path, jam, jam / median("baseline", "jam"), "yes, bit for bit" if same else "NO",
        bench / (2000 * 2000) * 1e9, bench / median("baseline", "bench")))
print("")
print("| path | certified seed sweep (`granular run seed --threads 1`) | ratio | certified teaching sweep "
      "(`granular run teaching --threads 1`) | ratio | same results as baseline |")
print("|---|---|---|---|---|---|")
for path in paths:
    seed, teaching = median(path, "seed_sweep"), median(path, "teaching_sweep")
    same = same_as_baseline(path, "seed_sweep") and same_as_baseline(path, "teaching_sweep")
    print("| %s | %.2f s | %.2f | %.2f s | %.2f | %s |" % (
        path, seed, seed / median("baseline", "seed_sweep"), teaching, teaching / median("baseline", "teaching_sweep"),
        "yes, bit for bit" if same else "NO"))
print("")
print("Medians of %d interleaved runs each; ratios to the baseline path in the same script." % repeats)
