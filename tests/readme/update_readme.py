#!/usr/bin/python3
"""Regenerates every number the README quotes, from the binaries at this commit.

    /usr/bin/python3 tests/readme/update_readme.py [--build build/release] [--only NAME,...] [--list]

The README's numbers live between markers, <!-- begin:NAME --> ... <!-- end:NAME -->;
each NAME below runs its commands and writes its block (the prose around the
blocks carries no numbers of its own). Fast blocks take seconds; `front`,
`accuracy`, `stability`, `throughput`, `gui` and `gui_mechanics` run benchmarks for minutes each
(a quiet machine: nothing else running); `soak` (the GUI for 30 minutes) runs only
when named in --only. The CSVs are kept in build/readme/.
"""
import argparse
import csv
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def sh(cmd, cwd=None, env=None):
    r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("update_readme: %s failed (%d):\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))
    return r.stdout


def rows(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]


def machine():
    """The model, the cores, the widest vector unit (one model name covers machines
    with and without AVX-512) and the system."""
    model = "unknown CPU"
    flags = []
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name") and model == "unknown CPU":
                model = line.split(":", 1)[1].strip()
            elif line.startswith("flags") and not flags:
                flags = line.split(":", 1)[1].split()
    vectors = "AVX-512" if "avx512f" in flags else "AVX2" if "avx2" in flags else "SSE2"
    return "%s, %d cores, widest vectors %s, %s" % (model, os.cpu_count(), vectors, platform.platform(terse=True))


class Ctx:
    def __init__(self, build):
        self.build = os.path.abspath(build)
        self.bin = os.path.join(self.build, "app", "granular")
        self.bench = os.path.join(self.build, "tests", "bench")
        self.out = os.path.join(self.build, "readme")
        os.makedirs(self.out, exist_ok=True)


# ---------------------------------------------------------------- blocks

def block_machine(c):
    return "Machine: %s; Release build, one engine thread unless said.\n" % machine()


def block_scene_reference(c):
    """docs/scene_reference.md's table, from the settings' specs."""
    return sh([os.path.join(c.build, "tests", "granular_scene_reference")])


def block_runs(c):
    out = []
    for scene in ("seed", "seed-gamma2"):
        line = sh([c.bin, "run", scene, "--quiet"], cwd=tempfile.mkdtemp()).strip()  # exactly as quoted
        out.append("    $ granular run %s --quiet\n    %s" % (scene, line))
    return "\n".join(out) + "\n"


def block_jam(c):
    out = []
    for scene in ("seed", "periodic", "teaching"):
        line = sh([c.bin, "jam", scene, "--quiet"], cwd=tempfile.mkdtemp()).strip()  # exactly as quoted
        out.append("    $ granular jam %s --quiet\n    %s" % (scene, line))
    return "\n".join(out) + "\n"


def block_ensemble(c):
    out = []
    for scene, seeds in (("seed", "1-16"), ("periodic", "1-8")):
        cmd = "ensemble %s --seeds %s --out %s_ensemble --quiet" % (scene, seeds, scene)
        text = sh([c.bin] + cmd.split(), cwd=tempfile.mkdtemp()).strip()  # exactly as quoted
        out.append("    $ granular %s\n%s" % (cmd, "\n".join("    " + line for line in text.splitlines())))
    return "\n".join(out) + "\n\n(%s; the two members of a pair run at once on the two cores.)\n" % machine()


def block_certified(c):
    path = os.path.join(c.out, "certified.csv")
    sh([os.path.join(c.bench, "bench_certified"), "--csv", path, "--repeats", "3"])
    r = {x["task"]: x for x in rows(path)}
    def t(name):
        return "%.2f s" % float(r[name]["median_seconds"])
    lines = ["| task | median of 3 | MD steps | target |", "|---|---|---|---|"]
    lines.append("| certified seed sweep (nu 0.75 -> 0.90) | %s | %s | |" % (t("seed_certified"), r["seed_certified"]["steps"]))
    lines.append("| `granular jam seed` to dnu = 1e-4 | %s | %s | |" % (t("seed_jam"), r["seed_jam"]["steps"]))
    lines.append("| certified teaching sweep (nu 0.78 -> 0.88, step 0.01) | %s | %s | <= 2 s |"
                 % (t("teaching_certified"), r["teaching_certified"]["steps"]))
    lines.append("| the same sweep, the seed's literal relaxation (baseline) | %s | %s | |"
                 % (t("teaching_seed_literal"), r["teaching_seed_literal"]["steps"]))
    lines.append("| `granular jam teaching --threads 1` to dnu = 1e-4 | %s | %s | |" % (t("teaching_jam"), r["teaching_jam"]["steps"]))
    lines.append("| the same, FIRE on the scene's masses (baseline) | %s | %s | |"
                 % (t("teaching_jam_scene_masses"), r["teaching_jam_scene_masses"]["steps"]))
    lines.append("| `granular jam teaching` as it runs on 2 cores: the next trial ahead on a second thread | %s | %s "
                 "| <= 5 s |" % (t("teaching_jam_two_threads"), r["teaching_jam_two_threads"]["steps"]))
    ratio = float(r["teaching_certified"]["median_seconds"]) / float(r["teaching_seed_literal"]["median_seconds"])
    jam_ratio = float(r["teaching_jam"]["median_seconds"]) / float(r["teaching_jam_scene_masses"]["median_seconds"])
    two = float(r["teaching_jam_two_threads"]["median_seconds"]) / float(r["teaching_jam"]["median_seconds"])
    lines.append("")
    lines.append("With the trials ahead the finder takes %.2f times its one-thread time, with the same trials, "
                 "steps and nu_J. " % two)
    lines.append("The certified teaching sweep takes %.2f times the seed's literal one, and the jamming finder with one "
                 "inertia %.2f times the finder on the scene's masses, measured in the same process; "
                 "`bench_certified --csv certified.csv` (%s)." % (ratio, jam_ratio, machine()))
    return "\n".join(lines) + "\n"


def block_front(c):
    path = os.path.join(c.out, "rest.csv")
    sh([os.path.join(c.bench, "bench_rest"), "--csv", path, "--seeds", "4"])
    data = rows(path)
    groups = {}
    for r in data:
        groups.setdefault((r["scene"], r["method"], r["tolerance"]), []).append(r)
    def med(v):
        v = [float(x) for x in v if x not in ("", "nan") and x == x]
        v = [x for x in v if x == x]
        return statistics.median(v) if v else float("nan")
    lines = ["| scene | relaxation | tolerance | sweeps at rest | median time | worst \\|F\\|/<f> | worst wall mismatch | Z_rf at onset | nu_c (onset) | transients |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    order = {"seed-literal": 0, "dashpot": 1, "fire": 2, "dashpot-fire": 3}
    for key in sorted(groups, key=lambda k: (k[0], order.get(k[1], 9), -float(k[2]) if k[2] != "nan" else 1)):
        g = groups[key]
        ok = [r for r in g if r["status"] == "ok"]
        rest = sum(1 for r in ok if r["at_rest"] == r["states"])
        tol = "kinetic only" if key[2] == "nan" else key[2]
        def f(name, fmtstr):
            v = med([r[name] for r in ok])
            return fmtstr % v if v == v else "-"
        worst = lambda name: max([float(r[name]) for r in ok if r[name] not in ("nan", "")] or [float("nan")])
        wm = worst("mismatch_max")
        lines.append("| %s | %s | %s | %d of %d | %.2f s | %s | %s | %s | %s | %d |" % (
            key[0], key[1], tol, rest, len(g), med([r["seconds"] for r in g]),
            "%.2g" % worst("fb_max") if ok else "-", "%.2g" % wm if wm == wm else "-",
            f("z_c", "%.2f"), f("nu_c_onset", "%.3f"), sum(int(r["transients"]) for r in ok)))
    lines.append("")
    lines.append("Radii seeds 1-4 each; a sweep not at rest in every state counts against 'sweeps at rest' (the seed's "
                 "literal protocol is judged by the certificate it does not ask for); 'dashpot' runs capped at 2e5 "
                 "relaxation steps a state. `bench_rest --csv rest.csv` (%s)." % machine())
    return "\n".join(lines) + "\n"


def block_throughput(c):
    tp = os.path.join(c.out, "throughput.csv")
    lm = os.path.join(c.out, "lammps.csv")
    huge = os.path.join(c.out, "throughput_1e7.csv")
    sh([os.path.join(c.bench, "bench_throughput"), "--csv", tp])
    # 10^7 grains on their own: the packing alone takes gigabytes, so it is not
    # held beside the others; 20 steps a round.
    sh([os.path.join(c.bench, "bench_throughput"), "--csv", huge, "--sizes", "10000000", "--repeats", "3"])
    sh([os.path.join(c.bench, "bench_lammps"), "--csv", lm, "--work", os.path.join(c.out, "lammps_work")])
    # 10^6 grains with fewer steps and rounds (bench_lammps.cpp says why).
    lm6 = os.path.join(c.out, "lammps_1e6.csv")
    sh([os.path.join(c.bench, "bench_lammps"), "--csv", lm6, "--sizes", "1000000", "--steps", "100", "--repeats", "3",
        "--work", os.path.join(c.out, "lammps_work")])
    sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "plot_throughput.py"), tp, lm, "--out",
        os.path.join(ROOT, "assets", "readme", "throughput.png")])
    t = rows(tp) + rows(huge)
    l = rows(lm) + rows(lm6)
    by, memory = {}, {}
    for r in t:
        by.setdefault(int(r["particles"]), {})[int(r["threads"])] = float(r["particle_steps_per_second"])
        if int(r["threads"]) == 1:
            memory[int(r["particles"])] = float(r["bytes_per_particle"])
    lines = ["| N | granular, 1 thread | granular, 2 threads | ns per particle-step (1 thread) | memory, bytes per "
             "particle |", "|---|---|---|---|---|"]
    for n in sorted(by):
        one, two = by[n].get(1), by[n].get(2)
        lines.append("| %d | %.3g | %s | %.1f | %.0f |" % (n, one, "%.3g" % two if two else "", 1e9 / one, memory[n]))
    small, big = min(by), max(by)
    lines += ["", "From %d to %d particles the time per particle-step grows %.2fx (one thread). Memory is the growth "
              "of the resident set over building the packing and its World, per particle (at 10^3 the program's fixed "
              "pages dominate); at %d particles that is %.1f GB. The largest size is run on its own, three rounds "
              "of 20 steps." % (small, big, by[small][1] / by[big][1], big, big * memory[big] / 1e9)]
    lines += suite_table(l)
    lines.append("")
    lines.append("(%s)" % machine())
    return "\n".join(lines) + "\n"


def accuracy_cell(v, digits=2):
    return "–" if v != v else "%.*g" % (digits, v)


# bench_accuracy's errors, by column, and their names in the verdicts.
ACCURACY_ERRORS = (("err_nu_c", "nu_c"), ("err_nu_j", "nu_J"), ("err_z_rf", "Z_rf"), ("err_p", "P"), ("err_g", "G"))


def accuracy_body(path):
    """The accuracy block from bench_accuracy's CSV: the front, its floor, the
    collisions."""
    data = rows(path)
    num = lambda r, k: float(r[k]) if r.get(k) not in (None, "", "nan") else float("nan")
    lines = ["Whole certified sweeps plus `granular jam` (dnu = 1e-4), one thread (CPU seconds), against each scene's reference "
             "(its default path at a quarter of the default dt and a force tolerance 10^4 - 10^5 times the "
             "default's; err P: the largest relative |P - P_ref| over the states jammed in both). **Bold**: the "
             "defaults. The floor rows are the reference itself rerun with dt changed by -0.5 % and +0.5 %; the "
             "seeds row the standard deviation over radius seeds 1 - 4 at the defaults (P and G relative): an "
             "error below them measures the chaos of one packing, not accuracy.", "",
             "| scene | path | force tolerance | dt / t_col | sweep + jam (s) | err nu_c | err nu_J | err Z_rf | "
             "err P | err G | status |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    scenes = []
    for r in data:
        if r["part"] == "reference" and r["scene"] not in scenes:
            scenes.append(r["scene"])
    verdicts = []
    for scene in scenes:
        mine = [r for r in data if r["scene"] == scene]
        ref = next(r for r in mine if r["part"] == "reference")
        default_path = ref["path"]
        for r in mine:
            if r["part"] not in ("grid", "floor", "spread"):
                continue
            t = num(r, "sweep_s") + num(r, "jam_s")
            is_default = (r["part"] == "grid" and r["path"] == default_path and abs(num(r, "tolerance") - 1e-3) < 1e-12
                          and abs(num(r, "dt_fraction") - 0.02) < 1e-12)
            path_text = {"grid": r["path"], "floor": "floor: reference, dt x %.3f" % (num(r, "dt_fraction") /
                                                                                     num(ref, "dt_fraction")),
                         "spread": "seeds: sd over 4"}[r["part"]]
            cells = [scene, path_text, "%.0e" % num(r, "tolerance") if r["part"] != "spread" else "1e-03",
                     "%.3g" % num(r, "dt_fraction"), "–" if r["part"] == "spread" else accuracy_cell(t, 3)]
            cells += [accuracy_cell(num(r, k)) for k, _ in ACCURACY_ERRORS]
            cells.append(r["status"] if r["part"] != "spread" else "")
            if is_default:
                cells = ["**%s**" % x if x else x for x in cells]
            lines.append("| " + " | ".join(cells) + " |")
        # Is the defaults' point on the front in each quantity, and is its error above the floor?
        grid = [r for r in mine if r["part"] == "grid" and r["status"] == "ok"]
        floor = [r for r in mine if r["part"] == "floor"]
        d = next((r for r in grid if r["path"] == default_path and abs(num(r, "tolerance") - 1e-3) < 1e-12
                  and abs(num(r, "dt_fraction") - 0.02) < 1e-12), None)
        if d:
            td = num(d, "sweep_s") + num(d, "jam_s")
            words = []
            for key, name in ACCURACY_ERRORS:
                e = num(d, key)
                fl = max(num(r, key) for r in floor)
                if e != e:
                    continue
                beaten = [r for r in grid if num(r, "sweep_s") + num(r, "jam_s") < td and num(r, key) < e]
                if e <= fl:
                    verdict = "below the floor, so no setting is measurably more accurate"
                elif beaten:
                    verdict = "above the floor; %d faster settings are closer (%s)" % (
                        len(beaten), ", ".join(sorted({r["path"] for r in beaten})))
                else:
                    verdict = "above the floor, on the front"
                words.append("%s error %s (floor up to %s): %s" % (name, accuracy_cell(e), accuracy_cell(fl), verdict))
            # On the front of all five at once: no faster setting closer in every quantity.
            better = [r for r in grid if num(r, "sweep_s") + num(r, "jam_s") < td
                      and all(num(r, k) <= num(d, k) for k, _ in ACCURACY_ERRORS if num(d, k) == num(d, k))]
            words.append("in all five at once, %s" % (
                "on the front: no faster setting is closer in every one" if not better else
                "%d faster settings are closer in every one (%s)" % (
                    len(better), ", ".join("%s %s t_col/%.0f" % (r["path"], r["tolerance"], 1 / num(r, "dt_fraction"))
                                           for r in better))))
            verdicts.append("%s, defaults (%s, 1e-3, t_col/50, %.2f s): %s." % (scene, default_path, td, "; ".join(words)))
    lines += [""] + ["- " + v for v in verdicts]
    coll = [r for r in data if r["part"] == "collision"]
    ns = sorted({int(r["n_per_t_col"]) for r in coll})
    lines += ["", "Collisions: the mean over 16 onset phases of |e_n - closed form| / e_n, dt = t_col/N of the pair, "
              "the largest over the pairs 1:1 and 0.2:2.19, gamma_n 1 and 1.5, clamped and not "
              "(`time.contact_onset`, docs/physics.md):", "",
              "| damping velocity | contact onset | " + " | ".join("N = %d" % n for n in ns) + " | order (N 50 -> 200) |",
              "|---|---|" + "---|" * len(ns) + "---|"]
    for scheme in ("half-step", "predicted", "corrected"):
        for onset in ("step", "crossing"):
            worst = {}
            for r in coll:
                if r["scheme"] == scheme and r["onset"] == onset:
                    n = int(r["n_per_t_col"])
                    worst[n] = max(worst.get(n, 0.0), num(r, "e_n_mean_abs"))
            if not worst:
                continue
            order = math.log(worst[50] / worst[200]) / math.log(4.0) if 50 in worst and 200 in worst else float("nan")
            lines.append("| %s | %s | %s | %s |" % (scheme, onset, " | ".join("%.1e" % worst[n] for n in ns),
                                                  accuracy_cell(order)))
    total = [l for l in open(path) if l.startswith("# total")]
    lines += ["", "`bench_accuracy --scene seed --scene periodic --scene teaching --csv accuracy.csv`%s (%s; one "
                  "engine thread, run time as CPU time)." % (
        ", " + total[0][2:].strip() if total else "", machine())]
    return "\n".join(lines) + "\n"


def suite_table(l):
    """bench_lammps's suite: each scene and size against LAMMPS, the phase shares
    and rebuilds beside each ratio, then the issue's targets met or missed and the
    roofline they are measured against."""
    if not l:
        return []
    np_ = l[0]["lammps_np"]
    f = lambda r, k: float(r[k])
    runs = []
    for r in l:
        run = "%s steps, median of %s interleaved rounds" % (r["steps"], r["repeats"])
        if not runs or runs[-1][1] != run:
            runs.append((r["particles"], run))
    how = "; ".join(run if k == 0 else "from %s grains on %s" % (n, run) for k, (n, run) in enumerate(runs))
    lines = ["", "Against LAMMPS over a suite of scenes (`bench_lammps`: the same state handed to both, %s), "
             "particle-steps per second; phases and neighbour-list rebuilds of our step beside each ratio:" % how, "",
             "| scene | N | granular, 1 thread | LAMMPS serial | ratio | forces / neighbours / integrate | rebuilds, ms "
             "each | granular, {0} threads | LAMMPS, {0} ranks | ratio | neighbours ({0} threads) | load |".format(np_),
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in l:
        lines.append("| %s | %s | %.3g | %.3g | %.2fx | %.0f / %.0f / %.0f %% | %s, %.3g | %.3g | %.3g | %.2fx | %.0f %% | "
                     "%.1f |" % (
                         r["scene"], r["particles"], f(r, "engine_particle_steps_per_second"),
                         f(r, "lammps_particle_steps_per_second"), f(r, "ratio_engine_to_lammps"),
                         100 * f(r, "forces"), 100 * f(r, "neighbours"), 100 * f(r, "integrate"),
                         r["neighbour_builds"], f(r, "ms_per_build"), f(r, "engine_np_particle_steps_per_second"),
                         f(r, "lammps_np_particle_steps_per_second"), f(r, "ratio_engine_np_to_lammps_np"),
                         100 * f(r, "neighbours_np"), f(r, "load_1min_median")))

    def verdict(value, target, higher=True):
        ratio = value / target if higher else target / value
        return "met by %.0f %%" % (100 * (ratio - 1)) if ratio >= 1 else "missed by %.0f %%" % (100 * (1 - ratio))

    def share_verdict(share, most):
        return "%.0f %%, %s" % (100 * share, "met" if share <= most else "over by %.0f points" % (100 * (share - most)))

    lines += ["", "Issue 29's targets (>= 3.5x LAMMPS serial on 1 thread, >= 3x LAMMPS on %s ranks with %s threads, "
              "neighbours <= 12 %% of the step on 1 thread, <= 200 bytes a particle), and the roofline: bytes and flops "
              "a grain-step (counted from what the step's passes read and write, `bench_lammps.cpp`) against the "
              "machine's triad bandwidth (%.1f GB/s on 1 thread, %.1f GB/s on 2) and peak (%.1f Gflop/s a core, "
              "multiply + add):" % (np_, np_, f(l[0], "stream_bytes_per_second") / 1e9,
                                    f(l[0], "stream_np_bytes_per_second") / 1e9, f(l[0], "peak_flops_per_second") / 1e9),
              "", "| scene | N | 1 thread vs serial | %s threads vs %s ranks | neighbours | memory, bytes a particle | "
              "bytes, flops a grain-step | roofline, ns | measured, ns | of the roofline | 3.5x needs, ns (bytes at "
              "the triad's bandwidth) |" % (np_, np_),
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in l:
        ns = 1e9 / f(r, "engine_particle_steps_per_second")
        need = ns * f(r, "ratio_engine_to_lammps") / 3.5
        lines.append("| %s | %s | %s | %s | %s | %.0f, %s | %.0f, %.0f | %.1f | %.1f | %.0f %% | %.1f (%.0f) |" % (
            r["scene"], r["particles"], verdict(f(r, "ratio_engine_to_lammps"), 3.5),
            verdict(f(r, "ratio_engine_np_to_lammps_np"), 3.0),
            share_verdict(f(r, "neighbours"), 0.12), f(r, "bytes_per_particle"),
            verdict(f(r, "bytes_per_particle"), 200, higher=False), f(r, "bytes_per_grain_step"),
            f(r, "flops_per_grain_step"), f(r, "roofline_ns_per_grain_step"), ns,
            100 * f(r, "roofline_ns_per_grain_step") / ns, need, need * 1e-9 * f(r, "stream_bytes_per_second")))
    loads = [f(r, "load_1min_max") for r in l]
    lines += ["", "The load column is the median 1-minute load average over a row's rounds (at most %.1f): the two "
              "cores were shared, and each side of a ratio ran in the same rounds. Memory is the heap a World holds "
              "after a few steps, per particle (the first table's counts the benchmark's own copy of the packing "
              "too)." % max(loads)]
    return lines


def block_accuracy(c):
    path = os.path.join(c.out, "accuracy.csv")
    sh([os.path.join(c.bench, "bench_accuracy"), "--scene", "seed", "--scene", "periodic", "--scene", "teaching",
        "--csv", path])
    sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "plot_accuracy.py"), path, "--out",
        os.path.join(ROOT, "assets", "readme", "accuracy_front.png")])
    return accuracy_body(path)


def block_stability(c):
    path = os.path.join(c.out, "stability.csv")
    sh([os.path.join(c.bench, "bench_stability"), "--csv", path, "--quick"])
    data = rows(path)
    lines = ["| scene | nu | pushed | damping | conditions | last stable | first unstable | unit |", "|---|---|---|---|---|---|---|---|"]
    for r in data:
        if r.get("parameter") in ("dt", "gamma", "jump", "strain"):
            lines.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (r["preset"], r["nu"], r["parameter"], r["damping"],
                                                                      r["conditions"], r["last_stable"],
                                                                      r["first_unstable"], r["scaled_unit"]))
    lines += ["", "`bench_stability --quick --csv envelope.csv` (%s)." % machine()]
    return "\n".join(lines) + "\n"


def block_long_runs(c):
    path = os.path.join(c.out, "long.csv")
    factors = ["0.032", "0.05", "0.1", "0.2", "0.4"]
    cmd = [os.path.join(c.bench, "bench_stability"), "--long", "10000000", "--csv", path]
    for x in factors:
        cmd += ["--long-dt", x]
    sh(cmd)
    lines = ["| run | Δt / 2√(m_ij,min/k_n) | steps | outcome |", "|---|---|---|---|"]
    for r in rows(path):
        steps = int(r["steps"])
        if r["run"] == "undamped":
            what = ("stopped as diverged at step %d" % -steps if steps < 0 else
                    "max \\|E − E0\\|/E0 %s; mean E/E0 − 1 over the first tenth %s, the last %s"
                    % (r["max_rel_dev"], r["first_tenth_mean_rel"], r["last_tenth_mean_rel"]))
            name = "γ_n = 0, heated to E_k = 1e-3 a grain"
        else:
            what = "ledger residual / gross work %s" % r["final_residual_over_gross_work"]
            name = "γ_n = %s, cyclic 1%% strain every 2000 steps%s" % (
                r["gamma_n"], ", corrected, crossing onset" if r["run"] == "damped_cyclic_crossing" else "")
        lines.append("| %s | %s | %d | %s |" % (name, r["dt_over_pair_bound"], abs(steps), what))
    lines += ["", "The seed preset's relaxed state at ν = 0.85; `bench_stability --long 10000000 %s` (%s)."
              % (" ".join("--long-dt " + x for x in factors), machine())]
    return "\n".join(lines) + "\n"


def block_gui(c):
    path = os.path.join(c.out, "gui.csv")
    sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "bench_gui.py"), c.build, "2000,10000,100000", path])
    lines = ["| grains | median frame | frames per second | drawing updates per second | engine steps per second | "
             "Pause to screen | engine stopped |", "|---|---|---|---|---|---|---|"]
    for r in rows(path):
        lines.append("| %s | %s ms | %s | %s | %s | %s ms | %s ms |" % (
            r["grains"], r["median_frame_ms"], r["fps"], r["canvas_per_second"], r["engine_steps_per_second"],
            r["pause_latency_ms"], r["engine_pause_ms"]))
    lines += ["", "Under Xvfb (software GL, llvmpipe), the engine running flat out on its own thread; a frame redraws "
              "the panel and copies the drawing, which is rasterised again only when it changed (drawing updates "
              "per second: new engine frames drawn, over the whole run); "
              "`tests/bench/bench_gui.py build/release 2000,10000,100000 gui.csv` (%s)." % machine()]
    return "\n".join(lines) + "\n"


def block_gui_mechanics(c):
    path = os.path.join(c.out, "gui_mechanics.csv")
    load = os.getloadavg()[0]
    sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "bench_gui_mechanics.py"), c.build, "3", path])
    rs = [r for r in rows(path) if int(r["backbone"]) > 0]
    med = lambda k: statistics.median(float(r[k]) for r in rs)
    lines = ["| states | rest to screen, median | slowest | measurement, median | waiting for the worker | "
             "result to screen |", "|---|---|---|---|---|---|",
             "| %d | %.2f s | %.2f s | %.2f s | %.2f s | %.2f s |" % (
                 len(rs), med("rest_to_screen_s"), max(float(r["rest_to_screen_s"]) for r in rs), med("measure_s"),
                 med("queued_s"), med("delivered_s"))]
    lines += ["", "The teaching scene (2000 grains, walls), its states with a backbone from nu = 0.82 to 0.88 in steps "
              "of 0.005, three runs, the sweep running on meanwhile; from the engine recording a state at rest to the "
              "first frame on screen with its numbers, timed by the GUI on one clock; "
              "`tests/bench/bench_gui_mechanics.py build/release 3 gui_mechanics.csv` (%s; load average %.1f from "
              "other jobs when it started)." % (machine(), load)]
    return "\n".join(lines) + "\n"


def block_bench(c):
    lines = []
    for scene, steps in (("teaching", "2000"), ("large", "200")):
        for threads in ("1", "2"):
            cmd = ["bench", scene, "--steps", steps, "--threads", threads, "--quiet"]
            out = sh([c.bin] + cmd).strip()
            lines += ["    $ granular " + " ".join(cmd), "    " + out]
    lines += ["", "(%s)" % machine()]
    return "\n".join(lines) + "\n"


def block_trajectory(c):
    path = os.path.join(c.out, "trajectory.csv")
    sh([os.path.join(c.bench, "bench_trajectory"), "--csv", path, "--repeats", "5"])
    lines = ["| format | bytes per grain per frame | copy out of the world (engine) | find contacts (writer) | format "
             "(writer) | write (writer) | run, frame every 100 steps |", "|---|---|---|---|---|---|---|"]
    r0 = rows(path)
    for r in r0:
        slow = ("x%.3f (%s s without, %s s with)" % (float(r["slowdown"]), r["seconds_plain"], r["seconds_writing"])
                if r["slowdown"] else "(written with each state at rest)")
        lines.append("| %s | %s | %s ms | %s ms | %s ms | %s ms | %s |" % (
            r["format"], r["bytes_per_grain"], r["capture_ms"], r["contacts_ms"], r["format_ms"], r["write_ms"], slow))
    lines += ["", "A dense packing of %s particles (%s contacts), %s plain MD steps, medians of %s, the runs with and "
              "without frames interleaved (run to run they vary by several per cent, so a ratio below 1 is noise); "
              "the time with frames includes waiting for the last one to be on disk; `bench_trajectory --repeats 5` "
              "(%s)." % (r0[0]["grains"], r0[0]["contacts"], r0[0]["steps"], r0[0]["repeats"], machine())]
    return "\n".join(lines) + "\n"


def block_soak(c):
    path = os.path.join(c.out, "soak.csv")
    out = sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "soak_gui.py"), c.build, "30", path])
    r = rows(path)
    rss = [float(x["rss_mib"]) for x in r]
    heap = [float(x["heap_mib"]) for x in r]
    secs = [float(x["seconds"]) for x in r]
    frames = [int(x["frames"]) for x in r]
    tenth = len(r) // 10
    half = len(r) // 2
    messages = [line.split("message seen ", 1)[1] for line in out.splitlines() if "message seen " in line]
    lines = ["| minutes | samples | heap in use: after 10 % / at the end / max, and the median of each half | "
             "resident: after 10 % / at the end / max | frames per second over the run | messages seen |",
             "|---|---|---|---|---|---|",
             "| %.0f | %d | %.0f / %.0f / %.0f MiB; %.1f, %.1f MiB | %.0f / %.0f / %.0f MiB | %.1f | %s |" % (
                 (secs[-1] - secs[0]) / 60, len(r), heap[tenth], heap[-1], max(heap),
                 statistics.median(heap[tenth:half]), statistics.median(heap[half:]), rss[tenth], rss[-1], max(rss),
                 (frames[-1] - frames[0]) / max(1.0, secs[-1] - secs[0]),
                 "; ".join(m.replace("|", "\\|") for m in messages) or "none")]
    lines += ["", "Random real X events for 30 minutes (Play/Pause, Step, Reset, a scene typed and loaded, a slider "
              "value typed, zoom, resize; every 0.3 to 2 s) under Xvfb; `tests/bench/soak_gui.py build/release 30` (%s). "
              "The heap in use is the GUI's own count (glibc's mallinfo2, every arena); it rises and falls with the "
              "scene shown (the 2000-grain teaching scene holds the most) and the window's size, so a leak shows as "
              "a second half above the first." % machine()]
    return "\n".join(lines) + "\n"


def block_pictures(c):
    sh([c.bin, "render", "teaching", "--out", os.path.join(ROOT, "assets", "readme"), "--at-nu", "0.80,0.85,0.88",
        "--size", "960x720"])
    for nu in ("0.800", "0.850", "0.880"):
        src = os.path.join(ROOT, "assets", "readme", "nu_%s.png" % nu)
        os.replace(src, os.path.join(ROOT, "assets", "readme", "teaching_nu_%s.png" % nu))
    sh([c.bin, "render", "teaching", "--out", os.path.join(ROOT, "assets", "readme"), "--at-nu", "0.88",
        "--size", "960x720", "--color-by", "photoelastic"])
    os.replace(os.path.join(ROOT, "assets", "readme", "nu_0.880.png"),
               os.path.join(ROOT, "assets", "readme", "teaching_photoelastic_nu_0.880.png"))
    env = dict(os.environ, XDG_CONFIG_HOME=tempfile.mkdtemp())
    sh(["xvfb-run", "-a", "-s", "-screen 0 1600x900x24", c.bin, "gui", "teaching", "--lesson", "--script",
        os.path.join(ROOT, "assets", "readme", "gui_screenshot.script")], cwd=ROOT, env=env)
    return "Pictures made at this commit: `granular render teaching --at-nu 0.80,0.85,0.88` (and with " \
           "`--color-by photoelastic` at 0.88) and the GUI under Xvfb (`assets/readme/gui_screenshot.script`).\n"


# The ensembles behind the literature comparison: their folders are kept in
# build/readme/ and continued when there (a finished member is never rerun), so a
# second regeneration takes seconds; remove them to compute every member again.
ENSEMBLE_SIZES = "250,500,1000,2000,4000,8000"


def block_ensemble_sizes(c):
    runs = (("teaching", "teaching_16", []), ("periodic", "periodic_sizes", ["--sizes", ENSEMBLE_SIZES]))
    lines = ["| scene | N | seeds | ν_J | Z_c | β_iso (contacts above isostatic ∝ Δν^β_iso) | β (Z_rf − Z_c ∝ Δν^β) "
             "| ψ (P − P_J ∝ Δν^ψ) |", "|---|---|---|---|---|---|---|---|"]
    commits = set()
    summary = []
    for scene, name, extra in runs:
        d = os.path.join(c.out, name)
        sh([c.bin, "ensemble", scene, "--seeds", "1-16", *extra, "--out", d, "--quiet"])
        for r in rows(os.path.join(d, "summary.csv")):
            summary.append((scene, int(r["N"]), r))
            f = lambda k, digits: ("%." + str(digits) + "f") % float(r[k])
            lines.append("| %s | %s | %s | %s ± %s | %s ± %s | %s ± %s | %s ± %s | %s ± %s |" % (
                scene, r["N"], r["seeds"], f("nu_J_mean", 4), f("nu_J_sd", 4), f("Z_c_mean", 3), f("Z_c_sd", 3),
                f("beta_iso", 3), f("beta_iso_err", 3), f("beta", 3), f("beta_err", 3), f("psi", 3), f("psi_err", 3)))
        for m in os.listdir(os.path.join(d, "members")):
            if m.endswith(".json"):
                with open(os.path.join(d, "members", m)) as fh:
                    commits.add(json.load(fh).get("commit", "unrecorded"))
    pics = os.path.join(ROOT, "assets", "readme")
    for src, dst in (("isostatic_excess.png", "ensemble_isostatic_excess.png"),
                     ("nu_j_width_vs_n.png", "ensemble_nu_j_width.png")):
        shutil.copy(os.path.join(c.out, "periodic_sizes", src), os.path.join(pics, dst))
    # The ranges the prose below the table discusses.
    big = [r for _, n, r in summary if n >= 500]
    rng = lambda rs, k: (min(float(r[k]) for r in rs), max(float(r[k]) for r in rs))
    b_lo, b_hi = rng(big, "beta_iso")
    p_lo, p_hi = rng(big, "psi")
    small = [r for sc, n, r in summary if sc == "periodic" and n == 250]
    periodic = [r for sc, _, r in summary if sc == "periodic"]
    j_lo, j_hi = rng(periodic, "nu_J_mean")
    lines.append("")
    lines.append("From 500 grains on, periodic or walled: β_iso %.2f–%.2f, ψ %.2f–%.2f; periodic ν_J %.4f–%.4f over "
                 "all sizes%s." % (b_lo, b_hi, p_lo, p_hi, j_lo, j_hi,
                                   "; at 250 grains β_iso = %.2f ± %.2f" % (float(small[0]["beta_iso"]),
                                                                          float(small[0]["beta_iso_err"]))
                                   if small else ""))
    return "\n".join(lines) + (
        "\n\n16 seeds per size; ν_J, Z_c: mean ± sd over the seeds; β_iso, β, ψ: pooled fit ± bootstrap error "
        "over the seeds. `granular ensemble teaching --seeds 1-16` and `granular ensemble periodic --seeds 1-16 "
        "--sizes %s` (their folders, with report.md and the plots, in %s; members computed at %s; %s).\n" % (
            ENSEMBLE_SIZES, os.path.relpath(c.out, ROOT), ", ".join("`%s`" % x for x in sorted(commits)), machine()))


# The mechanics over the ensemble: its folder is kept in build/readme/ and
# continued, as the sizes' (above).
MECHANICS_SIZES = "500,1000,2000"


def block_ensemble_mechanics(c):
    d = os.path.join(c.out, "periodic_mechanics")
    sh([c.bin, "ensemble", "periodic", "--seeds", "1-16", "--sizes", MECHANICS_SIZES, "--jobs", "2", "--out", d,
        "--quiet"])
    summary = rows(os.path.join(d, "summary.csv"))
    f = lambda r, k, digits: ("%." + str(digits) + "f") % float(r[k]) if r[k] else "-"
    lines = ["| N | seeds | γ (G ∝ Δν^γ) | B (mean ± sd) | B's means, max/min | x (ω* ∝ Δν^x, pooled D) "
             "| x (the seeds' own ω*) | G < 0 |", "|---|---|---|---|---|---|---|---|"]
    for r in summary:
        lines.append("| %s | %s | %s ± %s | %s ± %s | %s | %s ± %s | %s ± %s | %s of %s |" % (
            r["N"], r["seeds"], f(r, "G_exponent", 3), f(r, "G_exponent_err", 3), f(r, "B_mean", 3), f(r, "B_sd", 3),
            f(r, "B_ratio", 2), f(r, "omega_star_exponent", 3), f(r, "omega_star_exponent_err", 3),
            f(r, "omega_star_seeds_exponent", 3), f(r, "omega_star_seeds_exponent_err", 3), r["G_negative"],
            r["states"]))
    commits, seconds, mechanics = set(), 0.0, 0.0
    for m in os.listdir(os.path.join(d, "members")):
        if m.endswith(".json"):
            with open(os.path.join(d, "members", m)) as fh:
                j = json.load(fh)
            commits.add(j.get("commit", "unrecorded"))
            seconds += j["seconds"]
            mechanics += j["mechanics_seconds"]
    rng = lambda k: (min(float(r[k]) for r in summary), max(float(r[k]) for r in summary))
    g_lo, g_hi = rng("G_exponent")
    w_lo, w_hi = rng("omega_star_exponent")
    b_lo, b_hi = rng("B_ratio")
    # How far from ½, in errors, each size's exponent lies.
    off = lambda k: sorted(abs(float(r[k]) - 0.5) / float(r[k + "_err"]) for r in summary)
    say = lambda k: ("within %.1f errors of ½ at every size" % off(k)[-1] if off(k)[-1] <= 2 else
                     "%.1f–%.1f errors from ½" % (off(k)[0], off(k)[-1]))
    lines.append("")
    lines.append("γ %.2f–%.2f over the sizes, %s; B's means over Δν within a factor %.2f–%.2f (B ∝ Δν^%.3f–%.3f); "
                 "ω* ∝ Δν^x with x %.2f–%.2f, %s. The mechanics took %.0f s of the members' %.0f s (one core each, "
                 "summed)." % (g_lo, g_hi, say("G_exponent"), b_lo, b_hi, *rng("B_exponent"), w_lo, w_hi,
                               say("omega_star_exponent"), mechanics, seconds))
    return "\n".join(lines) + (
        "\n\nG, B: the seeds' means fitted ± bootstrap error over the seeds; `granular ensemble periodic --seeds 1-16 "
        "--sizes %s` (its folder, with report.md and moduli.png, omega_star.png, dos.png, in %s; members computed at "
        "%s; %s).\n" % (MECHANICS_SIZES, os.path.relpath(d, ROOT), ", ".join("`%s`" % x for x in sorted(commits)),
                         machine()))


def block_ensemble_speed(c):
    path = os.path.join(c.out, "ensemble_speed.csv")
    text = sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "bench_ensemble.py"), c.build, path, "5"])
    return "\n".join("    " + line for line in text.strip().splitlines()) + (
        "\n\n`tests/bench/bench_ensemble.py` (%s; the runs with one and two jobs interleaved).\n" % machine())


def block_force_paths(c):
    path = os.path.join(c.out, "force_paths.csv")
    text = sh([os.path.join(c.bench, "bench_force_paths"), "--csv", path])
    # Two tables, each a run of "|" lines.
    tables, current = [], []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            current.append(line)
        elif current:
            tables.append("\n".join(current))
            current = []
    return "\n\n".join(tables) + (
        "\n\nMedians over 41 blocks of steps, the paths (then the kernels) taking turns block by block from the "
        "same state, every path's and kernel's grains bit-identical to the baseline's at the end; ratios are "
        "medians of the per-block ratios; `bench_force_paths` (%s).\n" % machine())


def block_vector_paths(c):
    path = os.path.join(c.out, "vector_paths.csv")
    text = sh(["/usr/bin/python3", os.path.join(ROOT, "tests", "bench", "bench_vector_paths.py"), c.build, path, "5"])
    return text.strip() + "\n\n`tests/bench/bench_vector_paths.py` (%s).\n" % machine()


def block_moduli(c):
    """granular moduli above the jamming point of the periodic and the seed's scenes."""
    dnu = "1e-4,3e-4,1e-3,3e-3,1e-2,3e-2"
    out = []
    for scene in ("periodic", "seed"):
        work = tempfile.mkdtemp()
        sh([c.bin, "moduli", scene, "--above-jam", dnu, "--spectrum", "spec", "--out", "m.csv", "--quiet"], cwd=work)
        r = rows(os.path.join(work, "m.csv"))
        shutil.copy(os.path.join(work, "m.csv"), os.path.join(c.out, "moduli_%s.csv" % scene))
        f = lambda x, d="%.4g": (d % float(x)) if x not in ("", "nan") else "—"
        if scene == "periodic":
            out += ["`granular moduli periodic --above-jam %s --spectrum DIR` (500 grains, nu_J = %.6f):" %
                    (dnu, float(r[0]["nu"]) - float(r[0]["dnu"])), "",
                    "| dnu | Z_rf | P | B | G_simple | G_pure | G_pure / B | affine G_pure | lowest omega^2 | omega* |",
                    "|---|---|---|---|---|---|---|---|---|---|"]
            for x in r:
                out.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    f(x["dnu"], "%.0e"), f(x["Z_rattler_free"], "%.3f"), f(x["P"], "%.3g"), f(x["B"]),
                    f(x["G_simple"]), f(x["G_pure"]), f(str(float(x["G_pure"]) / float(x["B"]))),
                    f(x["G_pure_affine"]), f(x["lowest_eigenvalue"], "%.3g"), f(x["omega_star"], "%.3g")))
        else:
            out += ["", "`granular moduli seed --above-jam %s` (100 grains between rough walls), the top wall's "
                    "stiffness per unit length:" % dnu, "",
                    "| dnu | Z_rf | P | normal | affine normal | shear | affine shear | lowest omega^2 |",
                    "|---|---|---|---|---|---|---|---|"]
            for x in r:
                out.append("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
                    f(x["dnu"], "%.0e"), f(x["Z_rattler_free"], "%.3f"), f(x["P"], "%.3g"),
                    f(x["wall_normal_stiffness"]), f(x["wall_normal_affine"]), f(x["wall_shear_stiffness"]),
                    f(x["wall_shear_affine"]), f(x["lowest_eigenvalue"], "%.3g")))
    out += ["", "(%s)" % machine()]
    return "\n".join(out) + "\n"


def block_moduli_speed(c):
    path = os.path.join(c.out, "bench_moduli.csv")
    sh([os.path.join(c.bench, "bench_moduli"), "--sizes", "1000,2000,10000", "--repeat", "5", "--csv", path])
    r = rows(path)
    target = {("moduli", "2000"): "<= 0.2 s", ("moduli", "10000"): "<= 2 s",
              ("lowest_20_modes", "10000"): "<= 5 s", ("full_spectrum", "1000"): "<= 2 s"}
    tasks = ["hessian", "moduli", "moduli_solve_simplicial", "moduli_solve_cholmod", "lowest_20_modes", "full_spectrum"]
    names = {"hessian": "Hessian", "moduli": "moduli (contacts, rattlers, Hessian, LDL^T, 3 strains)",
             "moduli_solve_simplicial": "the solve, simplicial LDL^T (used)",
             "moduli_solve_cholmod": "the solve, CHOLMOD supernodal LL^T",
             "lowest_20_modes": "lowest 20 modes (shift-invert Lanczos)",
             "full_spectrum": "whole spectrum with vectors (LAPACK dsyevd)"}
    out = ["| scene | grains | task | median | target |", "|---|---|---|---|---|"]
    for scene in ("periodic", "seed"):
        for n in ("1000", "2000", "10000"):
            by = {x["task"]: x for x in r if x["scene"] == scene and x["grains"] == n}
            for t in tasks:
                if t in by:
                    out.append("| %s | %s | %s | %.3f s | %s |" % (scene, n, names[t], float(by[t]["median_s"]),
                                                                  target.get((t, n), "")))
            if "cholmod_over_simplicial" in by:
                out.append("| %s | %s | CHOLMOD / LDL^T | %.2f | |" % (scene, n, float(by["cholmod_over_simplicial"]["median_s"])))
    out += ["", "(%s; medians of 5, 3 for the modes and the spectrum)" % machine()]
    return "\n".join(out) + "\n"


def block_moduli_accuracy(c):
    path = os.path.join(c.out, "bench_moduli_accuracy.csv")
    sh([os.path.join(c.bench, "bench_moduli_accuracy"), "--csv", path])
    r = rows(path)
    out = ["| dnu | polish to | FIRE steps | seconds | B | G_pure | error of B | error of G_pure | error of G_simple |",
           "|---|---|---|---|---|---|---|---|---|"]
    for x in r:
        tol = "none (1e-3)" if float(x["tolerance"]) == 0 else "%g" % float(x["tolerance"])
        out.append("| %.0e | %s | %s | %.3f | %.6g | %.6g | %.1e | %.1e | %.1e |" % (
            float(x["dnu"]), tol, x["polish_steps"], float(x["seconds"]), float(x["B"]), float(x["G_pure"]),
            float(x["err_B"]), float(x["err_G_pure"]), float(x["err_G_simple"])))
    out += ["", "The state polished to 1e-9 against finite strain (strain 1e-3 dnu, relaxed to 1e-10):", "",
            "| dnu | B | finite strain | G_simple | finite strain | G_pure | finite strain |", "|---|---|---|---|---|---|---|"]
    seen = set()
    for x in r:
        if x["dnu"] in seen or float(x["tolerance"]) != 1e-9:
            continue
        seen.add(x["dnu"])
        out.append("| %.0e | %.7g | %.7g | %.7g | %.7g | %.7g | %.7g |" % (
            float(x["dnu"]), float(x["B"]), float(x["fs_B"]), float(x["G_simple"]), float(x["fs_G_simple"]),
            float(x["G_pure"]), float(x["fs_G_pure"])))
    out += ["", "(%s)" % machine()]
    return "\n".join(out) + "\n"


def block_cluster_costs(c):
    """What one ensemble member costs, by size: wall seconds and peak memory of the
    array task `granular ensemble --out DIR --member 0` of the periodic scene at N
    grains (one member, one core), each in a fresh process so that its peak is its own."""
    probe = ("import resource, subprocess, sys, time\n"
             "t0 = time.time()\n"
             "r = subprocess.run(sys.argv[1:], capture_output=True)\n"
             "print(r.returncode, time.time() - t0, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n")
    out = ["| grains | seconds | peak memory (MB) |", "|---|---|---|"]
    for n in (500, 1000, 2000, 4000, 8000):
        work = tempfile.mkdtemp()
        # As an array task runs it: the folder planned (--slurm writes the scripts
        # and runs nothing), then the member alone (no plots, no GL context).
        sh([c.bin, "ensemble", "periodic", "--seeds", "1", "--sizes", str(n), "--out", "e", "--slurm"], cwd=work)
        rc, seconds, peak_kib = sh(["/usr/bin/python3", "-c", probe, c.bin, "ensemble", "--out", "e", "--member", "0",
                                    "--quiet"], cwd=work).split()
        if rc != "0":
            raise SystemExit("update_readme: the member of %d grains failed (%s)" % (n, rc))
        out.append("| %d | %.1f | %.0f |" % (n, float(seconds), int(peak_kib) / 1024.0))
    out += ["", "(%s; `granular ensemble --out DIR --member I`, as an array task runs it, one core, the other "
            "idle)" % machine()]
    return "\n".join(out) + "\n"

def block_python_speed(c):
    """What calling the engine from Python costs: python/bench/bench_python.py."""
    path = os.path.join(c.out, "bench_python.csv")
    env = dict(os.environ, PYTHONPATH=os.path.join(c.build, "python"), PYTHONDONTWRITEBYTECODE="1")
    sh(["/usr/bin/python3", os.path.join(ROOT, "python", "bench", "bench_python.py"), c.bin, "--runs", "7", "--out",
        path], env=env)
    r = {x["what"]: x for x in rows(path)}
    get = lambda prefix: next(x for w, x in r.items() if w.startswith(prefix))
    sec = lambda prefix: float(get(prefix)["median_s"])
    pos = get("State.positions read")
    copy = get("World.state")
    n = pos["what"].split(", ")[1].split()[0]
    out = ["| what | median | target |", "| --- | --- | --- |",
           "| teaching sweep, `granular run teaching` (the process) | %.2f s CPU, %.2f s wall | |" % (
               sec("teaching sweep, granular run (process), CPU"), sec("teaching sweep, granular run (process), wall")),
           "| teaching sweep, `list(granular.run(\"teaching\"))` | %.2f s CPU (%.2f of the CLI), %.2f s wall (%.2f) | "
           "at most 1.05 |" % (sec("teaching sweep, granular.run (in process), CPU"),
                               float(get("teaching sweep, granular.run (in process), CPU")["ratio"]),
                               sec("teaching sweep, granular.run (in process), wall"),
                               float(get("teaching sweep, granular.run (in process), wall")["ratio"])),
           "| `State.positions` of a %s-particle state | %.2f us (a view) | under 1 ms |" % (n, 1e6 * float(pos["median_s"])),
           "| `World.state` of that world: the one copy, and `measure()` | %.2f s | |" % float(copy["median_s"]),
           "", "`PYTHONPATH=build/release/python /usr/bin/python3 python/bench/bench_python.py build/release/app/granular "
           "--runs 7`: medians of 7 alternating runs (%s)." % machine()]
    return "\n".join(out) + "\n"


BLOCKS = {
    "machine": block_machine, "runs": block_runs, "jam": block_jam, "certified": block_certified,
    "ensemble": block_ensemble, "ensemble_sizes": block_ensemble_sizes,
    "ensemble_speed": block_ensemble_speed, "ensemble_mechanics": block_ensemble_mechanics,
    "front": block_front, "throughput": block_throughput, "accuracy": block_accuracy,
    "stability": block_stability, "long_runs": block_long_runs, "gui": block_gui,
    "gui_mechanics": block_gui_mechanics, "pictures": block_pictures,
    "trajectory": block_trajectory, "bench": block_bench, "vector_paths": block_vector_paths, "force_paths": block_force_paths, "soak": block_soak,
    "moduli": block_moduli, "moduli_speed": block_moduli_speed, "moduli_accuracy": block_moduli_accuracy,
    "cluster_costs": block_cluster_costs, "python_speed": block_python_speed,
    "scene_reference": block_scene_reference,
}
# Run only when named in --only (30 minutes of the GUI under random events).
ON_REQUEST = {"soak"}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--only", default="")
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    if a.list:
        print("\n".join(BLOCKS))
        return 0
    c = Ctx(a.build)
    # The blocks live in the README and in docs/*.md; each is written where its markers are.
    docs = [os.path.join(ROOT, "README.md")] + sorted(
        os.path.join(ROOT, "docs", f) for f in os.listdir(os.path.join(ROOT, "docs")) if f.endswith(".md"))
    names = [n for n in a.only.split(",") if n] or [n for n in BLOCKS if n not in ON_REQUEST]
    for name in names:
        pattern = re.compile(r"(<!-- begin:%s -->\n)(.*?)(<!-- end:%s -->)" % (name, name), re.S)
        where = [p for p in docs if pattern.search(open(p).read())]
        if not where:
            print("update_readme: no block %s in README.md or docs/" % name, file=sys.stderr)
            continue
        print("update_readme: %s ..." % name, file=sys.stderr)
        body = BLOCKS[name](c)
        for path in where:
            text = pattern.sub(lambda m: m.group(1) + body + m.group(3), open(path).read())
            open(path, "w").write(text)  # after each block: a long run interrupted keeps what it made
    return 0


if __name__ == "__main__":
    sys.exit(main())
