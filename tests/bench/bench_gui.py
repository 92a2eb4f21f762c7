#!/usr/bin/python3
"""The GUI's frame rate and its answer to a key, under Xvfb (software GL).

    /usr/bin/python3 tests/bench/bench_gui.py [BUILD_DIR] [N,N,...] [CSV]

For each N: the teaching scene's density at N grains (the width grows as sqrt(N)),
the engine running flat out on its own thread. After a warm-up the GUI writes its
median frame time over 150 frames (its script's `fps`), and again over 150 frames
while it records a video (fps_recording); then space is pressed for
real (xdotool, XTEST) R times and the time until the GUI's state says "paused" is
the input-to-screen latency of Pause (the state is written after the frame that
shows it); the time until the engine's own status says it has stopped is the
engine's latency. Medians; CSV columns grains, frames, median_frame_ms, fps, canvas_per_second,
engine_steps_per_second, fps_recording, pause_latency_ms, engine_pause_ms.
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
sizes = [int(n) for n in (sys.argv[2] if len(sys.argv) > 2 else "2000,10000,100000").split(",")]
out_csv = sys.argv[3] if len(sys.argv) > 3 else "bench_gui.csv"
binary = os.path.join(build, "app", "granular")


def state(path):
    for _ in range(100):
        try:
            with open(path) as f:
                return json.load(f)
        except (OSError, ValueError):
            time.sleep(0.01)
    return {}


rows = []
for n in sizes:
    tmp = tempfile.mkdtemp()
    width = 50 * (n / 2000) ** 0.5
    script = os.path.join(tmp, "script")
    with open(script, "w") as f:
        # Then the same while recording (a video piped to ffmpeg on the side).
        f.write("wait 5\nframes 150\nfps %s/fps.csv\nrecord\nwait 1\nframes 1\nfps %s/skip.csv\nframes 150\n"
                "fps %s/fps_recording.csv\nrecord\nwait 600\nquit\n" % (tmp, tmp, tmp))
    r, w = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", "1600x900x24", "-nolisten", "tcp"],
                            pass_fds=(w,), stderr=subprocess.DEVNULL)
    os.close(w)
    display = ":" + os.read(r, 16).decode().strip()
    os.close(r)
    state_path = os.path.join(tmp, "state.json")
    env = dict(os.environ, DISPLAY=display, XDG_CONFIG_HOME=os.path.join(tmp, "config"),
               GRANULAR_GUI_STATE=state_path, GRANULAR_OUTPUT_DIR=os.path.join(tmp, "out"))
    # A fine step up to a high nu: the sweep is still running while it is measured.
    gui = subprocess.Popen([binary, "gui", "teaching", "--set", "grains.count=%d" % n, "--set", "box.width=%.1f" % width,
                            "--set", "protocol.step=0.001", "--set", "protocol.nu_end=0.95",
                            "--script", script], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    fps_path = os.path.join(tmp, "fps.csv")
    while not os.path.exists(fps_path) and gui.poll() is None:
        time.sleep(0.2)
    with open(fps_path) as f:
        row = list(csv.DictReader(f))[0]
    recording_path = os.path.join(tmp, "fps_recording.csv")
    while not os.path.exists(recording_path) and gui.poll() is None:
        time.sleep(0.2)
    with open(recording_path) as f:
        row["fps_recording"] = list(csv.DictReader(f))[0]["fps"]
    t0 = time.time()  # the video finished, so that its encoder does not slow the Pause timed next
    while not state(state_path).get("notice", "").startswith("recorded ") and time.time() - t0 < 120:
        time.sleep(0.2)
    window = subprocess.run(["xdotool", "search", "--sync", "--onlyvisible", "--pid", str(gui.pid)], env=env,
                            capture_output=True, text=True).stdout.split()[0]
    subprocess.run(["xdotool", "windowfocus", "--sync", window], env=env)
    shown, engine = [], []
    for k in range(6):
        want_running = k % 2 == 1  # the first press pauses, the next plays
        t0 = time.time()
        subprocess.run(["xdotool", "key", "space"], env=env)
        t_shown = t_engine = None
        while time.time() - t0 < 20 and (t_shown is None or t_engine is None):
            s = state(state_path)
            if t_shown is None and s.get("shown_running") == want_running:
                t_shown = time.time()
            if t_engine is None and s.get("running") == want_running:
                t_engine = time.time()
            time.sleep(0.005)
        if not want_running:
            shown.append(1e3 * ((t_shown or time.time()) - t0))
            engine.append(1e3 * ((t_engine or time.time()) - t0))
        time.sleep(0.5)
    row["pause_latency_ms"] = "%.0f" % statistics.median(shown)
    row["engine_pause_ms"] = "%.0f" % statistics.median(engine)
    rows.append(row)
    print("N = %d: %s" % (n, row), flush=True)
    gui.kill()
    gui.wait()
    xvfb.terminate()
    xvfb.wait()

with open(out_csv, "w", newline="") as f:
    wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    wr.writeheader()
    wr.writerows(rows)
with open("/proc/cpuinfo") as f:
    model = next((l.split(":", 1)[1].strip() for l in f if l.startswith("model name")), "?")
print("machine: %s, %d cores; CSV in %s" % (model, os.cpu_count(), out_csv))
