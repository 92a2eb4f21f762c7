#!/usr/bin/python3
"""Throughput plot: time per particle-step against N for the engine (1 and 2
threads, bench_throughput's CSV) and LAMMPS (serial and 2 MPI ranks,
bench_lammps's CSV), log-log.

    /usr/bin/python3 tests/bench/plot_throughput.py THROUGHPUT.csv LAMMPS.csv --out PNG
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("throughput")
    ap.add_argument("lammps", nargs="?")
    ap.add_argument("--out", default="throughput.png")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    t = rows(args.throughput)
    machine = ""
    for threads in sorted({r["threads"] for r in t}, key=int):
        pts = sorted((int(r["particles"]), float(r["ns_per_particle_step"])) for r in t if r["threads"] == threads)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"granular, {threads} thread(s)")
    if args.lammps:
        # bench_lammps's suite: its dense periodic scene is bench_throughput's.
        lam = [r for r in rows(args.lammps) if r.get("scene", "compressed") == "compressed"]
        machine = lam[0].get("machine", "") if lam else ""
        for key, label in (("lammps_particle_steps_per_second", "LAMMPS serial"),
                           ("lammps_np_particle_steps_per_second", "LAMMPS, 2 MPI ranks")):
            pts = sorted((int(r["particles"]), 1e9 / float(r[key])) for r in lam if float(r[key]) > 0)
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "s--", label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles N")
    ax.set_ylabel("ns per particle-step (lower is faster)")
    # The machine the benchmarks name (bench_common.hpp), not one written here.
    ax.set_title("Dense packing near jamming" + ("\n" + machine if machine else ""), fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=9)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)


if __name__ == "__main__":
    main()
