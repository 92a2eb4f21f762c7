#!/usr/bin/python3
"""The wall time of `granular ensemble`: one job against two, and the teaching ensemble.

    /usr/bin/python3 tests/bench/bench_ensemble.py [BUILD_DIR] [CSV] [REPEATS]

Each repeat runs the same ensemble (the seed scene, 16 seeds) into a fresh folder
with --jobs 1 and with --jobs 2, interleaved, so both see the same machine; the
ratio of their medians is what the second core buys. Then the teaching scene's
16-seed ensemble once with --jobs 2 (issue 9's target: 60 s on 2 cores). CSV
columns: scene, seeds, jobs, repeat, seconds, members_seconds (the members' own
times summed), steps. Prints the medians and the ratio.
"""
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
out_csv = sys.argv[2] if len(sys.argv) > 2 else "bench_ensemble.csv"
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
binary = os.path.join(build, "app", "granular")


def run(scene, seeds, jobs, repeat):
    out = os.path.join(tempfile.mkdtemp(prefix="bench_ensemble_"), "e")
    t0 = time.perf_counter()
    subprocess.run([binary, "ensemble", scene, "--seeds", seeds, "--jobs", str(jobs), "--out", out, "--quiet"],
                   check=True, capture_output=True)
    seconds = time.perf_counter() - t0
    with open(os.path.join(out, "seeds.csv"), newline="") as f:
        members = list(csv.DictReader(f))
    return {"scene": scene, "seeds": seeds, "jobs": jobs, "repeat": repeat, "seconds": "%.3f" % seconds,
            "members_seconds": "%.3f" % sum(float(m["seconds"]) for m in members),
            "steps": sum(int(m["steps"]) for m in members)}


rows = []
for r in range(repeats):
    for jobs in (1, 2):
        rows.append(run("seed", "1-16", jobs, r))
rows.append(run("teaching", "1-16", 2, 0))
with open(out_csv, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)


def med(jobs, scene="seed"):
    return statistics.median(float(x["seconds"]) for x in rows if x["jobs"] == jobs and x["scene"] == scene)


print("seed, 16 seeds: %.2f s on 1 job, %.2f s on 2 (median of %d): 2 jobs take %.3f of 1 (target <= 0.55)" %
      (med(1), med(2), repeats, med(2) / med(1)))
print("teaching, 16 seeds, 2 jobs: %.1f s (target <= 60 s)" % med(2, "teaching"))
