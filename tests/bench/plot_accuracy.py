#!/usr/bin/python3
"""Draw bench_accuracy's run-time-versus-error fronts into one PNG.

    /usr/bin/python3 tests/bench/plot_accuracy.py bench_accuracy.csv [more.csv ...] [--out accuracy_front.png]

Use Debian's /usr/bin/python3 (python3-matplotlib); a python3 earlier on PATH may
lack matplotlib. Several CSV files are merged (a later file's rows of a part
replace an earlier file's rows of that part), so parts run separately
(bench_accuracy --part ...) plot together.

Panels, log-log, one series per scheme and method:
  1  collisions: max |e_n error| over onset phases of the smallest pair (solid) and
     the mean pair (dashed) against the seed packing's run time per unit simulated
     time, labelled with N in dt = t_col / N;
  2  |e_n bias| (mean error over phases), smallest pair, the same axes;
  3  sweeps, nu_c error against the run time of a whole seed sweep, labelled with
     the threshold's exponent (solid, dt = t_col/50) and the dt series at 1e-6
     (dotted, labelled 1/N), against the reference (FIRE, t_col/400, 1e-12);
  4  the same for the largest |P - P_ref| over the states above both nu_c + 0.02;
  5  the same for the largest |Z - Z_ref| over the whole grid;
  6  self-convergence: nu_c error against the series' own tightest threshold.
Grey lines on 3 - 5: the noise floor (part floor), the largest error between two
sweeps whose dt differs by 0.25 - 0.5%: below it an error says nothing.
Sweeps that did not finish are drawn as crosses at the time they took, on the
panel's top edge, and listed in the panel's corner. Errors of exactly 0 are drawn at the panel's floor.
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"half-step": "tab:blue", "predicted": "tab:orange", "corrected": "tab:green"}
MARKERS = {"dashpot": "o", "fire": "s", "md": "o"}


def read(paths):
    parts = {}
    machine = ""
    for path in paths:
        with open(path) as f:
            lines = [l for l in f if l.strip()]
        comments = [l for l in lines if l.startswith("#")]
        if comments and not machine:
            machine = comments[0].lstrip("# ").strip()
        rows = list(csv.DictReader([l for l in lines if not l.startswith("#")]))
        by_part = {}
        for r in rows:
            by_part.setdefault(r["part"], []).append(r)
        parts.update(by_part)  # a later file's part replaces an earlier one's
    return parts, machine


def num(r, key):
    try:
        v = float(r[key])
    except (KeyError, ValueError):
        return math.nan
    return v


def floor_of(values, default=1e-8):
    pos = [v for v in values if v > 0 and math.isfinite(v)]
    return min(pos) / 3 if pos else default


def series_plot(ax, rows, xkey, ykey, label_of, style="-", label_prefix="", floor=None):
    """One line per (method, scheme), points in the rows' order."""
    groups = {}
    plotted = 0
    for r in rows:
        groups.setdefault((r["method"], r["scheme"]), []).append(r)
    for (method, scheme), rs in groups.items():
        xs, ys, labels = [], [], []
        fails = []
        for r in rs:
            x, y = num(r, xkey), num(r, ykey)
            if r.get("status", "ok") != "ok":
                fails.append((x, r))
                continue
            if not math.isfinite(x) or not math.isfinite(y):
                continue
            xs.append(x)
            ys.append(max(y, floor) if floor else y)
            labels.append(label_of(r))
        colour = COLOURS.get(scheme, "black")
        name = f"{label_prefix}{method} {scheme}".strip()
        plotted += len(xs) + len(fails)
        ax._granular_x = getattr(ax, "_granular_x", []) + xs + [x for x, _ in fails if math.isfinite(x)]
        ax._granular_y = getattr(ax, "_granular_y", []) + ys
        if xs:
            ax.plot(xs, ys, style, marker=MARKERS.get(method, "o"), color=colour, ms=4,
                    mfc="white" if method == "fire" else colour, label=name, lw=1.2)
            for x, y, t in zip(xs, ys, labels):
                ax.annotate(t, (x, y), textcoords="offset points", xytext=(3, 3), fontsize=6, color=colour)
        for x, r in fails:
            if math.isfinite(x):
                ax.plot([x], [0.97], "x", color=colour, ms=6, transform=ax.get_xaxis_transform(), clip_on=False)
        if fails:
            done = getattr(ax, "_granular_fails", [])
            times = [x for x, _ in fails if math.isfinite(x)]
            done.append(f"{name}: {', '.join(label_of(r) for _, r in fails)} "
                        f"({min(times):.0f} - {max(times):.0f} s)" if times else name)
            ax._granular_fails = done
    ax._granular_points = getattr(ax, "_granular_points", 0) + plotted


def exponent(r):
    t = num(r, "threshold")
    return f"{math.log10(t):.0f}" if t > 0 else "?"


def one_over(r):
    f = num(r, "dt_fraction")
    return f"1/{round(1 / f)}" if f > 0 else "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out", default="accuracy_front.png")
    args = ap.parse_args()
    parts, machine = read(args.csv)

    fig, axes = plt.subplots(3, 2, figsize=(13, 15))
    (a1, a2), (a3, a4), (a5, a6) = axes

    coll = parts.get("collision", [])
    if coll:
        small = [r for r in coll if r["pair"].startswith("smallest")]
        mean = [r for r in coll if r["pair"].startswith("mean")]
        floor = floor_of([num(r, "e_n_error") for r in coll])
        series_plot(a1, small, "time_per_sim_time", "e_n_error", one_over, "-", "smallest pair: ", floor)
        series_plot(a1, mean, "time_per_sim_time", "e_n_error", one_over, "--", "mean pair: ", floor)
        a1.set_title("collision: max |e_n - closed form| over onset phases (gamma_n = 1)")
        floor = floor_of([num(r, "e_n_bias") for r in small])
        series_plot(a2, small, "time_per_sim_time", "e_n_bias", one_over, "-", "smallest pair: ", floor)
        a2.set_title("collision: |mean e_n error| over onset phases, smallest pair")
        for a in (a1, a2):
            a.set_xlabel("run time per unit simulated time, seed packing at nu = 0.86 [s / t0]")
            a.set_ylabel("e_n error")

    thr = parts.get("threshold", [])
    dts = [r for r in parts.get("dt", []) if r["method"] == "dashpot"]
    ref = parts.get("reference", [])
    panels = [(a3, "err_nu_c", "|nu_c - nu_c,ref|"),
              (a4, "err_p_above", "max |P - P_ref| above both nu_c + 0.02 [k_n]"),
              (a5, "err_z", "max |Z - Z_ref| over the grid")]
    noise = parts.get("floor", [])
    for ax, key, title in panels:
        floor = floor_of([num(r, key) for r in thr + dts])
        series_plot(ax, thr, "time_s", key, exponent, "-", "", floor)
        series_plot(ax, dts, "time_s", key, one_over, ":", "dt series: ", floor)
        # The noise floor: the largest error between sweeps whose dt differs by 0.5%.
        for method, ls in (("fire", "--"), ("dashpot", "-.")):
            vals = [num(r, key) for r in noise if r["method"] == method and math.isfinite(num(r, key))]
            if vals:
                ax.axhline(max(vals), color="grey", ls=ls, lw=1,
                           label=f"noise floor, {method} (dt changed by 0.5%)")
        ax.set_title("seed sweep 0.75 -> 0.90: " + title)
        ax.set_xlabel("run time of the whole sweep [s]")
        ax.set_ylabel(title)
    # The tightest threshold of each series is its own reference (error 0): left out.
    selfs = [r for r in thr if r.get("status") != "ok" or num(r, "err_nu_c_self") != 0.0]
    floor = floor_of([num(r, "err_nu_c_self") for r in selfs])
    series_plot(a6, selfs, "time_s", "err_nu_c_self", exponent, "-", "", floor)
    a6.set_title("seed sweep: |nu_c - nu_c at the series' tightest finished threshold|")
    a6.set_xlabel("run time of the whole sweep [s]")
    a6.set_ylabel("self-convergence of nu_c")

    for a in axes.flat:
        if not getattr(a, "_granular_points", 0):
            a.text(0.5, 0.5, "no data in the CSV", ha="center", va="center", transform=a.transAxes)
            continue
        a.set_xscale("log")
        a.set_yscale("log")
        xs = [v for v in a._granular_x if v > 0]
        ys = [v for v in getattr(a, "_granular_y", []) if v > 0]
        if xs:
            a.set_xlim(min(xs) / 1.5, max(xs) * 2.5)
        if ys:
            a.set_ylim(min(ys) / 2, max(ys) * 6)
        a.grid(True, which="both", alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=6, loc="upper right", framealpha=0.7)
        fails = getattr(a, "_granular_fails", [])
        if fails:
            a.text(0.01, 0.01, "x at the top: not relaxed within max_relax_steps\n" + "\n".join(fails),
                   transform=a.transAxes, fontsize=6, va="bottom", ha="left",
                   bbox=dict(facecolor="white", alpha=0.7, lw=0))
    note = "labels: thresholds as log10, dt as 1/N of t_col (smallest pair)"
    if ref:
        r = ref[0]
        note += f"; reference: FIRE, dt = t_col/{round(1 / num(r, 'dt_fraction'))}, threshold {num(r, 'threshold'):.0e}, " \
                f"nu_c = {num(r, 'nu_c'):.4f}, max|F| = {num(r, 'max_force'):.1e}"
    fig.suptitle(f"granular bench_accuracy: run time against error\n{machine}\n{note}", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
