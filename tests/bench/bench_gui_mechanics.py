#!/usr/bin/python3
"""How soon the GUI's Mechanics numbers are on screen after a state comes to rest
(#24 item 7: within 0.5 s on the teaching scene), under Xvfb (software GL).

    /usr/bin/python3 tests/bench/bench_gui_mechanics.py [BUILD_DIR] [RUNS] [CSV]

Each run starts `granular gui teaching` paused, with the sweep from nu = 0.82 in steps
of 0.005 to 0.88 (the states about jamming and above it, where the measurement costs:
below, nothing is rigid and it takes milliseconds), opens the Mechanics section with a
real click (xdotool, XTEST), presses Play, and lets the sweep run to its end. The GUI
times each state itself on one clock: from the engine recording it at rest to the
swap of the first frame that shows its numbers (state.json: mechanics.latencies), and
the worker's measurement alone (seconds). The sweep keeps running meanwhile, so the
engine, the worker, the drawing and Xvfb share the cores. CSV: one row per state
shown; the medians over the states with a backbone (and over all) are printed with
the machine.
"""
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
out_csv = sys.argv[3] if len(sys.argv) > 3 else "bench_gui_mechanics.csv"
binary = os.path.abspath(os.path.join(build, "app", "granular"))


def state(path):
    for _ in range(100):
        try:
            with open(path) as f:
                return json.load(f)
        except (OSError, ValueError):
            time.sleep(0.01)
    return {}


def wait(path, pred, timeout, what, proc):
    end = time.time() + timeout
    while time.time() < end:
        if proc.poll() is not None:
            raise SystemExit("bench_gui_mechanics: the GUI exited while waiting for %s (log in %s)"
                             % (what, os.path.dirname(path)))
        s = state(path)
        if s and pred(s):
            return s
        time.sleep(0.05)
    raise SystemExit("bench_gui_mechanics: timed out waiting for " + what)


rows = []
for run in range(runs):
    tmp = tempfile.mkdtemp(prefix="bench_gui_mechanics_")
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1600x900x24", "-nolisten", "tcp"],
                            pass_fds=(w,), stderr=subprocess.DEVNULL)
    os.close(w)
    number = b""
    while not number.endswith(b"\n"):  # the whole number: a read can return part of it
        chunk = os.read(r, 16)
        if not chunk:
            raise SystemExit("bench_gui_mechanics: Xvfb did not start")
        number += chunk
    os.close(r)
    display = ":" + number.decode().strip()
    state_path = os.path.join(tmp, "state.json")
    config = os.path.join(tmp, "config")
    os.makedirs(os.path.join(config, "granular"))
    with open(os.path.join(config, "granular", "gui.toml"), "w") as f:
        f.write('window_width = 1600\nwindow_height = 900\nlast_scene = "teaching"\n')
    env = dict(os.environ, DISPLAY=display, XDG_CONFIG_HOME=config, GRANULAR_GUI_STATE=state_path,
               GRANULAR_OUTPUT_DIR=os.path.join(tmp, "out"))
    log = open(os.path.join(tmp, "gui.log"), "w")
    gui = subprocess.Popen([binary, "gui", "teaching", "--paused", "--set", "protocol.nu_start=0.82",
                            "--set", "protocol.step=0.005", "--set", "protocol.nu_end=0.88"],
                           env=env, stdout=log, stderr=subprocess.STDOUT, cwd=tmp)
    try:
        s = wait(state_path, lambda s: s.get("frames", 0) >= 5 and "mechanics_header" in s.get("widgets", {}), 60,
                 "the window", gui)
        xdo = lambda *a: subprocess.run(["xdotool", *a], env=env, check=True, capture_output=True, text=True).stdout
        window = xdo("search", "--sync", "--onlyvisible", "--pid", str(gui.pid)).split()[0]
        xdo("windowfocus", "--sync", window)
        x, y, w_, h_ = s["widgets"]["mechanics_header"]
        xdo("mousemove", "--window", window, str(int(x + w_ / 2)), str(int(y + h_ / 2)))
        time.sleep(0.2)
        xdo("click", "1")
        wait(state_path, lambda s: s.get("mechanics", {}).get("on"), 10, "the Mechanics on", gui)
        xdo("key", "space")
        s = wait(state_path, lambda s: s.get("done") and not s["mechanics"]["measuring"] and
                 len(s["mechanics"]["latencies"]) >= 1 and s["mechanics"].get("row") == s["rows"] - 1, 600,
                 "the sweep's end", gui)
        for q in s["mechanics"]["latencies"]:
            rows.append({"run": run, "nu": "%.4f" % q["nu"], "backbone": q["backbone"],
                         "queued_s": "%.4f" % q["queued"], "measure_s": "%.4f" % q["seconds"],
                         "delivered_s": "%.4f" % q["delivered"], "rest_to_screen_s": "%.4f" % q["latency"]})
        print("run %d: %d states shown, rows %d" % (run, len(s["mechanics"]["latencies"]), s["rows"]), flush=True)
    finally:
        gui.kill()
        gui.wait()
        xvfb.terminate()
        xvfb.wait()

with open(out_csv, "w", newline="") as f:
    wr = csv.DictWriter(f, fieldnames=["run", "nu", "backbone", "queued_s", "measure_s", "delivered_s",
                                       "rest_to_screen_s"])
    wr.writeheader()
    wr.writerows(rows)
rigid = [float(r["rest_to_screen_s"]) for r in rows if int(r["backbone"]) > 0]
every = [float(r["rest_to_screen_s"]) for r in rows]
measure = [float(r["measure_s"]) for r in rows if int(r["backbone"]) > 0]
with open("/proc/cpuinfo") as f:
    model = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "?")
print("states with a backbone: %d, median rest to screen %.3f s (max %.3f), median measurement %.3f s" %
      (len(rigid), statistics.median(rigid) if rigid else float("nan"), max(rigid) if rigid else float("nan"),
       statistics.median(measure) if measure else float("nan")))
print("all states: %d, median rest to screen %.3f s" % (len(every), statistics.median(every) if every else float("nan")))
print("machine: %s, %d cores; CSV in %s" % (model, os.cpu_count(), out_csv))
