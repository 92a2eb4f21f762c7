#!/usr/bin/python3
"""Draw bench_accuracy's run-time-against-error fronts into one PNG.

    /usr/bin/python3 tests/bench/plot_accuracy.py bench_accuracy.csv [--out accuracy_front.png]

Use Debian's /usr/bin/python3 (python3-matplotlib).

One row of panels per scene (part `front`): the error in nu_c, in nu_J and in P
(the largest relative |P - P_ref| over the states jammed in both) against the run
time of the whole certified sweep plus `granular jam`, one colour per relaxation
path, the marker's size growing with the force tolerance's tightness, hollow
markers for dt_fraction 0.05, filled for 0.02 and 0.01 (a smaller dt darker).
The black line is the Pareto front over all paths; the star is the scene's
defaults. Grey band: the noise floor, from the smallest to the largest error of
the reference rerun with dt changed by 0.5 % (part `floor`); the dotted line:
the standard deviation over four radius seeds at the defaults (part `spread`).
A point inside the band measures chaos, not accuracy. Configurations that did
not finish are crosses on the top edge.

Last row (part `collision`): the mean over onset phases of |e_n error| / e_n
against N in dt = t_col / N, the largest over the pairs, gamma_n and clamps, for
each damping scheme with time.contact_onset "step" (dashed) and "crossing"
(solid).
"""
import argparse
import csv
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

PATHS = {"dashpot-fire": "tab:blue", "fire": "tab:orange", "dashpot": "tab:green"}
SCHEMES = {"half-step": "tab:blue", "predicted": "tab:orange", "corrected": "tab:green"}
DEFAULTS = {"tolerance": 1e-3, "dt_fraction": 0.02}


def num(r, key):
    try:
        return float(r[key])
    except (KeyError, ValueError, TypeError):
        return math.nan


def read(path):
    with open(path) as f:
        lines = [l for l in f if l.strip()]
    machine = next((l.lstrip("# ").strip() for l in lines if l.startswith("#")), "")
    return list(csv.DictReader(l for l in lines if not l.startswith("#"))), machine


def pareto(points):
    """The points no other point beats in both time and error, by time."""
    front, best = [], math.inf
    for t, e in sorted(points):
        if e < best:
            front.append((t, e))
            best = e
    return front


def panel(ax, rows, floor, spread, key, label, relative):
    grid = [r for r in rows if r["part"] == "grid"]
    ok = [r for r in grid if r["status"] == "ok" and num(r, key) > 0]
    ys = [num(r, key) for r in ok] + [num(r, key) for r in floor if num(r, key) > 0]
    top = max(ys) * 3 if ys else 1.0
    for r in grid:
        t = num(r, "sweep_s") + (num(r, "jam_s") if math.isfinite(num(r, "jam_s")) else 0.0)
        colour = PATHS.get(r["path"], "grey")
        size = 12 + 10 * (-math.log10(num(r, "tolerance")) - 2)
        f = num(r, "dt_fraction")
        if r["status"] != "ok" or not num(r, key) > 0:
            if math.isfinite(t) and r["status"] != "skipped":
                ax.scatter([t], [top], marker="x", color=colour, s=size)
            continue
        shade = {0.05: 0.0, 0.02: 0.6, 0.01: 1.0}.get(round(f, 4), 0.6)
        face = "none" if shade == 0.0 else colour
        ax.scatter([t], [num(r, key)], s=size, edgecolors=colour, facecolors=face, alpha=0.5 + 0.5 * shade)
        if r["path"] == rows[0].get("default_path", "dashpot-fire") and abs(num(r, "tolerance") - DEFAULTS["tolerance"]) < 1e-12 \
                and abs(f - DEFAULTS["dt_fraction"]) < 1e-12:
            ax.scatter([t], [num(r, key)], marker="*", s=160, color="black", zorder=5)
    front = pareto([(num(r, "sweep_s") + num(r, "jam_s"), num(r, key)) for r in ok
                    if math.isfinite(num(r, "jam_s"))])
    if front:
        ax.step([p[0] for p in front], [p[1] for p in front], where="post", color="black", lw=1)
    fl = [num(r, key) for r in floor if num(r, key) > 0]
    if fl:
        ax.axhspan(min(fl), max(fl), color="grey", alpha=0.25, lw=0)
    for r in spread:
        if num(r, key) > 0:
            ax.axhline(num(r, key), color="grey", ls=":", lw=1)
    ax.set_xscale("log")
    # Ticks at 1, 2 and 5 of each decade, labelled plainly: matplotlib's own minor
    # labels on a range under a decade ran into each other ("3x10^-1 4x10^-1").
    ax.xaxis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v))
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("sweep + jam run time (s)")
    ax.set_ylabel(label + (" (relative)" if relative else ""))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("--out", default="accuracy_front.png")
    a = ap.parse_args()
    rows, machine = read(a.csv)
    scenes = []
    for r in rows:
        if r["part"] in ("grid", "reference") and r["scene"] not in scenes:
            scenes.append(r["scene"])
    keys = [("err_nu_c", "|nu_c - nu_c,ref|", False), ("err_nu_j", "|nu_J - nu_J,ref|", False),
            ("err_p", "max |P - P_ref| / P_ref", False)]
    fig, axes = plt.subplots(len(scenes) + 1, 3, figsize=(14, 4.2 * (len(scenes) + 1)), squeeze=False)
    for k, scene in enumerate(scenes):
        mine = [r for r in rows if r["scene"] == scene]
        ref = next((r for r in mine if r["part"] == "reference"), None)
        for r in mine:
            r["default_path"] = ref["path"] if ref else "dashpot-fire"
        floor = [r for r in mine if r["part"] == "floor"]
        spread = [r for r in mine if r["part"] == "spread"]
        for c, (key, label, rel) in enumerate(keys):
            panel(axes[k][c], mine, floor, spread, key, label, rel)
            axes[k][c].set_title("%s: %s" % (scene, label), fontsize=10)
    handles = [plt.Line2D([], [], marker="o", ls="", color=col, label=p) for p, col in PATHS.items()]
    handles += [plt.Line2D([], [], marker="*", ls="", color="black", label="defaults"),
                plt.Line2D([], [], color="black", label="Pareto front"),
                plt.Rectangle((0, 0), 1, 1, color="grey", alpha=0.25, label="noise floor (dt +- 0.5 %)"),
                plt.Line2D([], [], color="grey", ls=":", label="sd over radius seeds")]
    axes[0][0].legend(handles=handles, fontsize=7, loc="lower left")
    coll = [r for r in rows if r["part"] == "collision"]
    for c, scheme in enumerate(SCHEMES):
        ax = axes[len(scenes)][c]
        for onset, style in (("step", "--"), ("crossing", "-")):
            by_n = {}
            for r in coll:
                if r["scheme"] == scheme and r.get("onset") == onset:
                    n = int(r["n_per_t_col"])
                    by_n[n] = max(by_n.get(n, 0.0), num(r, "e_n_mean_abs"))
            ns = sorted(by_n)
            if ns:
                ax.plot(ns, [by_n[n] for n in ns], style, marker="o", color=SCHEMES[scheme],
                        label="contact_onset = %s" % onset)
        ns = sorted({int(r["n_per_t_col"]) for r in coll})
        if ns:
            ax.plot(ns, [1e-5] * len(ns), ":", color="grey", label="1e-5")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("N, dt = t_col / N")
        ax.set_ylabel("mean over onset phases |e_n error| / e_n")
        ax.set_title("collisions, %s (worst pair, gamma_n, clamp)" % scheme, fontsize=10)
        ax.legend(fontsize=7)
    fig.suptitle("Run time against error (%s)" % machine, fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)


if __name__ == "__main__":
    main()
