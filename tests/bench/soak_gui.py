#!/usr/bin/python3
"""A soak: the GUI and its engine for a long time under Xvfb, driven at random.

    /usr/bin/python3 tests/bench/soak_gui.py [BUILD_DIR] [MINUTES] [CSV]   (default 30 minutes)

Not part of CI. Real X events (xdotool, the same Session as the GUI tests): every
0.3 to 2 s one of Play/Pause, Step, Reset, a scene typed into the Scene panel and
loaded (seed, periodic, teaching, seed-gamma2), a slider value typed (gamma_n,
the compression step, the relaxation threshold, the force tolerance), a wheel
zoom, a window resize. Every 10 s it samples the GUI's resident memory
(/proc/PID/status VmRSS), the heap it has in use and the heap malloc holds from
the system (the GUI's own mallinfo2 count over every arena: a leak grows the
heap in use, fragmentation only what is held and resident), its frame counter
and frame rate, and any message the GUI shows (a pause names its reason there).
CSV columns: seconds, rss_mib, heap_mib, heap_held_mib, frames, fps, scene,
message. At the end it prints the memory at 10 % and at the end of the run (after
the warm-up a flat line is the claim), the frames drawn per second over the run,
and every distinct message seen, with how often.
"""
import csv
import os
import random
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
build = sys.argv[1] if len(sys.argv) > 1 else "build/release"
minutes = float(sys.argv[2]) if len(sys.argv) > 2 else 30.0
out_csv = sys.argv[3] if len(sys.argv) > 3 else "soak_gui.csv"
# The GUI tests' Session reads its binary and case from argv.
sys.argv = [sys.argv[0], os.path.join(build, "app", "granular"), os.path.join(build, "tests", "gui", "send_wm_close"),
            "soak"]
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "gui"))
import gui_x11_test as x11  # noqa: E402

SCENES = ["seed", "periodic", "teaching", "seed-gamma2"]
SLIDERS = {"contact.gamma_n": ["0.5", "1", "1.5", "2"], "protocol.step": ["0.005", "0.01", "0.02"],
           "protocol.relaxation_threshold": ["1e-5", "1e-6", "1e-7"], "protocol.force_tolerance": ["1e-2", "1e-3"]}


def rss_mib(pid):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def act(s, rng, scene):
    """One random thing a person does; returns the scene now shown."""
    what = rng.choice(["play", "play", "step", "reset", "scene", "slider", "slider", "zoom", "resize"])
    st = s.state()
    if what == "play":
        s.tap("space", 20)
    elif what == "step":
        s.tap("s", 20)
    elif what == "reset":
        s.tap("r", 20)
    elif what == "scene":
        scene = rng.choice(SCENES)
        if "file" not in st["widgets"]:
            s.click("scene_header")
        s.click("file")
        s.xdo("key", "ctrl+a")
        s.xdo("type", "--delay", "10", scene)
        s.click("load")
    elif what == "slider":
        key = rng.choice(sorted(SLIDERS))
        if key in st["widgets"]:
            s.type_value(key, rng.choice(SLIDERS[key]))
    elif what == "zoom":
        d = st["regions"]["drawing"]
        s.move(d[0] + d[2] * rng.random(), d[1] + d[3] * rng.random())
        s.xdo("click", rng.choice(["4", "5"]))
    else:
        s.xdo("windowsize", s.window, str(rng.randint(900, 1600)), str(rng.randint(600, 900)))
    return scene


def main():
    rng = random.Random(1)
    session = x11.Session()
    rows, messages = [], {}
    try:
        session.start("seed", screen="1600x900", window=(1600, 900))
        pid = session.proc.pid
        start = time.time()
        next_sample = 0.0
        scene = "seed"
        while time.time() - start < minutes * 60.0:
            if session.proc.poll() is not None:
                raise x11.Fail("the GUI exited (%d) during the soak; log:\n%s" % (session.proc.returncode,
                                                                                 session.logtext()))
            now = time.time() - start
            if now >= next_sample:
                st = session.state()
                msg = st.get("message", "") or ""
                if msg:
                    messages[msg] = messages.get(msg, 0) + 1
                rows.append({"seconds": round(now, 1), "rss_mib": round(rss_mib(pid), 1),
                             "heap_mib": round(st.get("heap_mib", float("nan")), 1),
                             "heap_held_mib": round(st.get("heap_held_mib", float("nan")), 1), "frames": st["frames"],
                             "fps": round(st.get("fps", 0.0), 1), "scene": st.get("scene", scene), "message": msg})
                next_sample += 10.0
            try:
                scene = act(session, rng, scene)
            except x11.Fail as e:  # a control scrolled out of view: a person would scroll; go on
                key = "(soak) an action skipped: " + str(e)[:80]
                messages[key] = messages.get(key, 0) + 1
            time.sleep(rng.uniform(0.3, 2.0))
        session.xdo("key", "ctrl+q")
        session.finish(0, timeout=30)
    finally:
        session.close()
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["seconds", "rss_mib", "heap_mib", "heap_held_mib", "frames", "fps", "scene",
                                          "message"])
        w.writeheader()
        w.writerows(rows)
    tenth = rows[min(len(rows) - 1, len(rows) // 10)]
    print("soak: %.1f minutes, %d samples in %s" % (minutes, len(rows), out_csv))
    print("soak: resident memory %.1f MiB at %.0f s, %.1f MiB at the end (max %.1f)" %
          (tenth["rss_mib"], tenth["seconds"], rows[-1]["rss_mib"], max(r["rss_mib"] for r in rows)))
    print("soak: heap in use %.1f MiB at %.0f s, %.1f MiB at the end (max %.1f)" %
          (tenth["heap_mib"], tenth["seconds"], rows[-1]["heap_mib"], max(r["heap_mib"] for r in rows)))
    print("soak: %.1f frames per second over the run (median sampled fps %.1f)" %
          ((rows[-1]["frames"] - rows[0]["frames"]) / max(1.0, rows[-1]["seconds"] - rows[0]["seconds"]),
           statistics.median(r["fps"] for r in rows)))
    for m, n in sorted(messages.items(), key=lambda kv: -kv[1]):
        print("soak: message seen %d x: %s" % (n, m))
    return 0


if __name__ == "__main__":
    sys.exit(main())
