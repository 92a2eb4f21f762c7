#!/usr/bin/python3
"""The GUI as a person uses it: real X events under Xvfb.

    gui_x11_test.py GRANULAR_BINARY SEND_WM_CLOSE CASE

Each case starts its own Xvfb and `granular gui`, drives it with xdotool (XTEST:
the events a keyboard and a mouse make), and checks what a user would see: the
state the GUI writes for tests (GRANULAR_GUI_STATE: values, messages, where each
control is) and screenshots taken with the p key. Widget positions come from that
state, so a test clicks where the control is drawn now, not at a guessed pixel.
"""
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from PIL import Image

BINARY, WM_CLOSE, CASE = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2]), sys.argv[3]


TIME_SCALE = float(os.environ.get("GRANULAR_TEST_TIME_SCALE", "4"))

class Fail(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Fail(what)


class Session:
    def __init__(self):
        self.proc = self.xvfb = self.log = None
        self.tmp = tempfile.mkdtemp(prefix="granular_gui_" + CASE + "_")
        self.config = os.path.join(self.tmp, "config")
        self.out = os.path.join(self.tmp, "out")
        self.state_path = os.path.join(self.tmp, "state.json")
        os.makedirs(os.path.join(self.config, "granular"))

    def start(self, scene, args=(), screen="1600x900", window=None, env_extra=None):
        """Xvfb, then the GUI on it; close() stops whatever of it started. On a
        loaded machine where other suites start X servers too, a server has
        reported its display and then refused the GUI ("no display"): such a
        server is replaced, up to three tries, before the case fails."""
        if window:
            with open(os.path.join(self.config, "granular", "gui.toml"), "w") as f:
                f.write("window_width = %d\nwindow_height = %d\nlast_scene = \"seed\"\n" % window)
        for attempt in range(3):
            self.start_xvfb(screen)
            self.env.update(env_extra or {})
            self.log = open(os.path.join(self.tmp, "gui.log"), "w")
            self.proc = subprocess.Popen([BINARY, "gui", *([scene] if scene else []), *args], env=self.env,
                                         stdout=self.log, stderr=subprocess.STDOUT, cwd=self.tmp)
            try:
                self.wait(lambda s: s.get("frames", 0) >= 5 and "widgets" in s, 60, "the window to come up")
                break
            except Fail:
                if attempt == 2 or self.proc.poll() is None or "no display" not in self.logtext():
                    raise
                print("the X server of try %d refused the GUI; a new one" % (attempt + 1), flush=True)
                self.log.close()
                self.xvfb.terminate()
                self.xvfb.wait()
        self.window = self.xdo("search", "--sync", "--onlyvisible", "--pid", str(self.proc.pid)).split()[0]
        self.xdo("windowfocus", "--sync", self.window)

    def start_xvfb(self, screen):
        r, w = os.pipe()
        self.xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(w), "-screen", "0", screen + "x24", "-nolisten", "tcp"],
                                     pass_fds=(w,), stderr=subprocess.DEVNULL)
        os.close(w)
        number = b""
        while not number.endswith(b"\n"):
            chunk = os.read(r, 16)
            check(chunk, "Xvfb did not start")
            number += chunk
        os.close(r)
        self.env = dict(os.environ, DISPLAY=":" + number.decode().strip(), XDG_CONFIG_HOME=self.config,
                        GRANULAR_OUTPUT_DIR=self.out, GRANULAR_GUI_STATE=self.state_path)

    # --- reading
    def state(self):
        for _ in range(50):
            try:
                with open(self.state_path) as f:
                    return json.load(f)
            except (OSError, ValueError):
                time.sleep(0.02)
        raise Fail("no readable state from the GUI")

    def wait(self, pred, timeout, what):
        # Waits end as soon as the state comes; the deadline is only for a GUI that
        # never gets there, so it is sized for a busy machine (load 5 on 2 cores,
        # a sanitizer build): GRANULAR_TEST_TIME_SCALE times the time named.
        end = time.time() + timeout * TIME_SCALE
        while time.time() < end:
            if self.proc.poll() is not None:
                raise Fail("the GUI exited (%d) while waiting for %s; log:\n%s" % (self.proc.returncode, what, self.logtext()))
            try:
                s = self.state()
                if pred(s):
                    return s
            except Fail:
                pass
            time.sleep(0.05)
        raise Fail("timed out waiting for " + what + "; last state: " + json.dumps(self.state())[:1500])

    def logtext(self):
        self.log.flush()
        with open(os.path.join(self.tmp, "gui.log")) as f:
            return f.read()[-3000:]

    # --- acting, with XTEST events
    def xdo(self, *args):
        return subprocess.run(["xdotool", *args], env=self.env, check=True, capture_output=True, text=True).stdout

    def widget(self, name, state=None):
        s = state or self.wait(lambda s: name in s.get("widgets", {}), 10, "control " + name)
        x, y, w, h = s["widgets"][name]
        return x + w / 2, y + h / 2

    def frames(self, n=2):
        """Let the GUI draw n more frames: what it does with an event shows then,
        however slow a loaded machine makes each frame."""
        now = self.state()["frames"]
        self.wait(lambda s: s["frames"] >= now + n, 30, "%d more frames" % n)

    def move(self, x, y):
        self.xdo("mousemove", "--window", self.window, str(int(round(x))), str(int(round(y))))
        self.frames(2)  # ImGui sees the pointer there

    def click(self, name=None, at=None, ctrl=False, state=None):
        x, y = at if at else self.widget(name, state)
        self.move(x, y)
        if ctrl:
            self.xdo("keydown", "ctrl")
        self.xdo("mousedown", "1")
        time.sleep(0.03)
        self.xdo("mouseup", "1")
        if ctrl:
            self.frames(1)
            self.xdo("keyup", "ctrl")
        self.frames(2)

    def tap(self, key, ms=12):
        self.xdo("keydown", key)
        time.sleep(ms / 1000.0)
        self.xdo("keyup", key)

    def type_text(self, name, text, delay=20):
        """Click a text field, select what it holds, type over it: as a person does,
        waiting for the box to take keys and for Ctrl to be released before typing
        (a character arriving while Ctrl still reads as held is dropped by ImGui)."""
        self.click(name)
        self.wait(lambda st: st.get("text_input"), 5, "the text box " + name)
        self.xdo("key", "ctrl+a")
        self.frames(2)
        self.xdo("type", "--delay", str(delay), "--", text)
        self.frames(2)

    def type_value(self, name, text):
        """Ctrl+click a slider, type a value, Enter: as a user types a number."""
        self.click(name, ctrl=True)
        # As a person does: type once the slider has become an input box, and go on
        # once Enter has closed it (on a loaded machine a frame can take longer
        # than the events).
        self.wait(lambda st: st.get("text_input"), 5, "the input box of " + name)
        self.xdo("key", "ctrl+a")
        # ImGui drops a character that reaches it in a frame where Ctrl still
        # reads as held; a person's next key comes frames later.
        self.frames(2)
        self.xdo("type", "--delay", "30", "--", text)
        self.xdo("key", "Return")
        self.wait(lambda st: not st.get("text_input"), 5, "Enter to close the input box of " + name)
        self.frames(3)

    def screenshot(self):
        before = set(os.listdir(self.out)) if os.path.isdir(self.out) else set()
        old = self.state().get("notice", "")
        self.tap("p", 30)
        self.wait(lambda s: s.get("notice", "").startswith("screenshot ") and s["notice"] != old, 10, "the screenshot")
        path = self.state()["notice"][len("screenshot "):]
        check(os.path.isfile(path) and os.path.basename(path) not in before, "no new screenshot at " + path)
        keep = os.path.join(os.environ.get("GRANULAR_GUI_TEST_OUTPUT", self.tmp), CASE + "_" + os.path.basename(path))
        os.makedirs(os.path.dirname(keep), exist_ok=True)
        shutil.copy(path, keep)  # for a person to look at
        return Image.open(path).convert("RGB")

    def finish(self, expect_exit=0, timeout=20):
        try:
            rc = self.proc.wait(timeout * TIME_SCALE)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            raise Fail("the GUI did not exit within %d s" % (timeout * TIME_SCALE))
        check(rc == expect_exit, "exit code %d, expected %d; log:\n%s" % (rc, expect_exit, self.logtext()))
        return rc

    def close(self):
        """Whatever was started is stopped, however far the start got."""
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGKILL)
            self.proc.wait()
        if self.xvfb:
            self.xvfb.terminate()
            self.xvfb.wait()
        if self.log:
            self.log.close()


# ---------------------------------------------------------------- cases

def grain_pixels(img, d):
    """Pixels of the drawing region d (x, y, w, h) in the plain grey of a free
    grain, every 4th in each direction: a blank canvas has none."""
    px = img.load()
    return sum(1 for x in range(int(d[0]) + 10, int(d[0] + d[2]) - 10, 4) for y in range(40, int(d[3]) - 10, 4)
               if abs(px[x, y][0] - px[x, y][1]) < 12 and 55 <= px[x, y][1] <= 150)


def case_brisk_keys(s):
    """Space, s and r tapped for 12 ms each take effect, every time."""
    running = s.state()["running"]
    for k in range(6):
        s.tap("space", 12)
        # The engine's word and the button agree once the press has landed.
        running = s.wait(lambda st, r=running: st["running"] != r and st["shown_running"] == st["running"], 5,
                         "space tap %d" % k)["running"]
    if running:
        s.tap("space", 12)
        s.wait(lambda st: not st["running"], 5, "paused")
    for k in range(3):
        before = s.state()["steps"]
        s.tap("s", 12)
        s.wait(lambda st, b=before: st["steps"] == b + 1, 5, "one step after tap %d" % k)
    s.tap("space", 12)
    s.wait(lambda st: st["running"] and st["steps"] > 2000, 20, "running on")
    before = s.state()["steps"]
    s.tap("r", 12)
    s.wait(lambda st, b=before: st["steps"] < b, 10, "the reset")


def case_quit_key(s):
    """Ctrl+Q quits with 0 and keeps the preferences."""
    s.xdo("key", "ctrl+q")
    s.finish(0)
    prefs = os.path.join(s.config, "granular", "gui.toml")
    check(os.path.isfile(prefs), "no preferences saved")
    check("window_width" in open(prefs).read(), "preferences without the window size")


def case_refused_scene_on_stderr(s):
    """A scene named on the command line and refused is said on stderr too (issue 31,
    item 10), and the window opens on the seed's scene with the refusal in it."""
    st = s.wait(lambda st: "JUNK.toml" in st["load_error"], 10, "the refusal in the window")
    check(st["scene"] == "seed", "opened on " + st["scene"])
    log = s.logtext()
    check("granular: error: no such file: 'JUNK.toml'" in log, "no refusal on stderr: " + log)
    check("opening the seed's scene instead" in log, "stderr does not say what opened: " + log)


def case_wm_close(s):
    """The window manager's close request quits with 0 and keeps the preferences."""
    subprocess.run([WM_CLOSE, s.window], env=s.env, check=True)
    s.finish(0)
    check(os.path.isfile(os.path.join(s.config, "granular", "gui.toml")), "no preferences saved")


def case_window_destroyed(s):
    """A window destroyed from outside (xdotool windowclose) ends cleanly too."""
    s.xdo("windowclose", s.window)
    s.finish(0)
    check(os.path.isfile(os.path.join(s.config, "granular", "gui.toml")), "no preferences saved")


def case_typed_values(s):
    """A typed value is the value typed, applied on Enter, checked like any other."""
    s.type_value("time.dt", "0.005")
    st = s.wait(lambda st: abs(st["parameters"]["time.dt"] - 0.005) < 1e-12, 5, "dt = 0.005")
    check(st["message"] == "", "a good value paused: " + st["message"])
    s.type_value("contact.gamma_n", "2")
    s.wait(lambda st: abs(st["parameters"]["contact.gamma_n"] - 2.0) < 1e-12, 5, "gamma_n = 2")
    s.type_value("time.dt", "5")
    st = s.wait(lambda st: "time.dt = 5" in st["message"], 5, "dt = 5 refused by name")
    check(abs(st["parameters"]["time.dt"] - 0.005) < 1e-12, "a refused value was applied")
    check(not st["running"], "not paused by a refused value")
    s.type_value("time.dt", "-2")
    s.wait(lambda st: "time.dt = -2" in st["message"], 5, "dt = -2 refused by name")


def case_resize(s):
    """The regions follow the window: small, and large, none covering another."""
    for w, h in ((800, 600), (2400, 1400), (1280, 720)):
        s.xdo("windowsize", "--sync", s.window, str(w), str(h))
        st = s.wait(lambda st: st["window"] == [w, h] and abs(st["regions"]["status"][2] - w) < 1, 10,
                    "the window at %dx%d" % (w, h))
        d, p, b = st["regions"]["drawing"], st["regions"]["panel"], st["regions"]["status"]
        check(abs(d[2] + p[2] - w) < 1 and d[0] + d[2] <= p[0] + 0.5, "drawing and panel overlap at %dx%d" % (w, h))
        check(p[2] >= 299 and d[2] >= 0.35 * w, "panel %g, drawing %g wide at %dx%d" % (p[2], d[2], w, h))
        check(abs(b[1] + b[3] - h) < 1 and b[1] >= d[1] + d[3] - 0.5, "status bar misplaced at %dx%d" % (w, h))
        play = st["widgets"]["play"]
        check(play[0] >= p[0] and play[0] + play[2] <= w, "Play is off the panel at %dx%d" % (w, h))
        img = s.screenshot()
        check(img.size == (w, h), "screenshot %s at %dx%d" % (img.size, w, h))
        # The colour bar's top labels are in the drawing, not under the panel: bright
        # text pixels in the drawing's right 30 %, in the top quarter below the title
        # rows. Cell and bar are centred together, so where the labels stand depends
        # on the box's aspect, which the compression changes, and on how many digits
        # the top force has: only that band is fixed.
        px = img.load()
        bright = sum(1 for x in range(int(p[0] - 0.3 * d[2]), int(p[0]) - 2) for y in range(h // 12, h // 4)
                     if sum(px[x, y]) > 600)
        check(bright > 5, "no colour-bar label left of the panel at %dx%d" % (w, h))


def case_messages_do_not_move_controls(s):
    """An error message has a fixed place: no control moves when one appears."""
    before = s.state()["widgets"]
    s.type_value("time.dt", "5")
    st = s.wait(lambda st: "time.dt = 5" in st["message"], 5, "the refusal")
    for name in ("play", "step", "time.dt", "contact.gamma_n", "scene_header"):
        check(st["widgets"][name] == before[name], name + " moved: %s -> %s" % (before[name], st["widgets"][name]))
    # Nor when a button's label changes: Play becomes Pause (a wider word), the
    # buttons after it stay on their row.
    s.click("dismiss") if "dismiss" in st["widgets"] else None
    paused = s.state()["widgets"]
    s.tap("space", 30)
    st = s.wait(lambda st: st["shown_running"], 5, "Pause shown")
    s.frames(2)
    st = s.state()
    for name in ("step", "reset", "screenshot", "export_frame", "record", "find_nu_j", "scene_header"):
        check(st["widgets"][name] == paused[name], name + " moved when Play became Pause: %s -> %s" %
              (paused[name], st["widgets"][name]))
    # Nor while a recording counts its frames.
    s.click("record")
    s.wait(lambda st: st["recording"], 5, "recording")
    s.frames(30)
    st = s.state()
    for name in ("record", "find_nu_j", "lesson", "scene_header"):
        check(st["widgets"][name] == paused[name], name + " moved while recording: %s -> %s" %
              (paused[name], st["widgets"][name]))
    s.click("record")
    s.wait(lambda st: not st["recording"], 10, "the recording stopped")


def case_scene_switch_fits_view(s):
    """A new scene fits the view; hover and selection are cleared."""
    s.move(300, 400)
    for _ in range(8):
        s.xdo("click", "4")  # wheel up: zoom in
        s.frames(1)
    s.wait(lambda st: st["zoom"] > 2.0, 5, "zoomed in")
    s.click("scene_header")
    s.type_text("file", "seed-gamma2")
    s.click("load")
    st = s.wait(lambda st: st["scene"] == "seed-gamma2", 10, "the new scene")
    check(st["zoom"] == 1.0 and st["pan"] == [0.0, 0.0], "view not fitted: zoom %g pan %s" % (st["zoom"], st["pan"]))
    check(st["selected"] is None, "a selection carried over")
    check("loaded preset seed-gamma2" in st["notice"], "no confirmation: " + st["notice"])
    img = s.screenshot()
    d = st["regions"]["drawing"]
    grey = grain_pixels(img, d)
    check(grey > 500, "the canvas is blank after switching (%d grain pixels)" % grey)
    # A missing file says so.
    s.type_text("file", "no/such/scene.toml")
    s.click("load")
    s.wait(lambda st: "no such file" in st["load_error"], 5, "'no such file'")


def case_files(s):
    """Screenshots and recordings go to one folder, named in full; the MP4 is real."""
    img = s.screenshot()
    check(img.size[0] > 800, "a screenshot of %s" % (img.size,))
    st = s.state()
    check(st["notice"].split()[1].startswith(s.out), "not in the output folder: " + st["notice"])
    s.click("record")
    s.wait(lambda st: st["recording"], 5, "recording")
    time.sleep(1.5)
    s.frames(15)  # every drawn frame is recorded: enough of them however loaded the machine
    s.click("record")
    st = s.wait(lambda st: st["notice"].startswith("recorded "), 60, "the MP4")
    mp4 = st["notice"].split()[1]
    check(mp4.startswith(s.out) and os.path.isfile(mp4), "no MP4 at " + mp4)
    frames = int(st["notice"].split("(")[1].split()[0])
    probe = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                            "stream=nb_read_frames", "-of", "csv=p=0", mp4], capture_output=True, text=True, check=True)
    counted = int(probe.stdout.strip())
    check(frames > 10 and abs(counted - frames) <= 1, "MP4 has %d frames, %d recorded" % (counted, frames))


def case_export_frame(s):
    """The state now as files other tools read: a brisk 'e', then the button. ASE
    reads the .xyz, VTK the .vtp; both hold exactly the configuration CSV saved with
    them, and the .dump lists the contacts the .xyz counts."""
    s.wait(lambda st: st.get("done"), 120, "the end of the sweep (the layout settles)")
    s.frames(3)
    saved = []
    for how in ("key", "button"):
        old = s.state().get("notice", "")
        if how == "key":
            s.tap("e", 12)
        else:
            s.click("export_frame")
        st = s.wait(lambda st: "saved: " in st.get("notice", "") and st["notice"] != old, 20, "the export (%s)" % how)
        paths = st["notice"].split("saved: ")[1].split(", ")
        check([os.path.splitext(p)[1] for p in paths] == [".xyz", ".vtp", ".dump", ".csv"], "files: %s" % paths)
        check(all(p.startswith(s.out) and os.path.isfile(p) for p in paths), "not all in %s: %s" % (s.out, paths))
        saved.append(paths)
    check(saved[0][0] != saved[1][0], "a second export overwrote the first: %s" % saved)
    xyz, vtp, dump, conf = saved[-1]
    import csv as csvmod
    with open(conf) as f:
        rows = list(csvmod.DictReader(f))
    code = """
import json, sys, ase.io, vtk
from vtk.util.numpy_support import vtk_to_numpy
a = ase.io.read(sys.argv[1], format='extxyz')
r = vtk.vtkXMLPolyDataReader(); r.SetFileName(sys.argv[2]); r.Update()
n = len(a)
print(json.dumps({"x_ase": [float(v) for v in a.get_positions()[:, 0]],
                  "x_vtk": [float(v) for v in vtk_to_numpy(r.GetOutput().GetPoints().GetData())[:n, 0]],
                  "contacts": int(a.info['contacts_total']), "lines": r.GetOutput().GetNumberOfLines()}))
"""
    out = subprocess.run(["/usr/bin/python3", "-c", code, xyz, vtp], capture_output=True, text=True)
    check(out.returncode == 0, "ASE/VTK could not read the export: " + out.stderr[-500:])
    got = json.loads(out.stdout)
    xs_ase, xs_vtk, contacts, lines = got["x_ase"], got["x_vtk"], got["contacts"], got["lines"]
    xs_csv = [float(r["x"]) for r in rows]
    check(xs_ase == xs_csv and xs_vtk == xs_csv, "x differs between .xyz, .vtp and .csv")
    with open(dump) as f:
        entries = int(f.read().splitlines()[3])
    check(entries == contacts == lines and contacts > 0, "contacts: dump %d, xyz %d, vtp %d" % (entries, contacts, lines))


def case_large_scene_stays_responsive(s):
    """10^5 grains on a software rasteriser: the drawing is cached and copied, so the
    panel runs faster than the drawing updates, the copy shows the grains, and a
    tapped Pause shows at once."""
    s.wait(lambda st: st.get("canvas_frames", 0) >= 4 and st["frames"] >= 20, 120, "a few drawings of 10^5 grains")
    a = s.state()
    time.sleep(3)
    b = s.state()
    frames, canvas = b["frames"] - a["frames"], b["canvas_frames"] - a["canvas_frames"]
    check(canvas >= 1 and frames > canvas, "the panel (%d frames) does not run ahead of the drawing (%d updates)" %
          (frames, canvas))
    img = s.screenshot()
    d = b["regions"]["drawing"]
    grey = grain_pixels(img, d)
    check(grey > 2000, "the copied drawing is blank (%d grain pixels)" % grey)
    check(b["running"], "the engine is not running")
    t0 = time.time()
    s.tap("space", 12)
    s.wait(lambda st: not st["shown_running"], 5, "Pause shown")
    check(time.time() - t0 < 1.0, "Pause took %.2f s to show at 10^5 grains" % (time.time() - t0))


def case_results_table(s):
    """The Results section shows every recorded state with every column of the results CSV."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep to finish")
    panel = st["regions"]["panel"]
    s.move(panel[0] + panel[2] / 2, panel[1] + panel[3] / 2)
    # The section is last in the panel: wheel down until its header is in view.
    for _ in range(40):
        s.frames(2)  # the scroll has moved the layout before its positions are read
        st = s.state()
        x, y, w, h = st["widgets"]["results_header"]
        if y >= panel[1] and y + h < panel[1] + panel[3] - 5:
            break
        s.xdo("click", "5")
    check(y + h < panel[1] + panel[3] - 5, "the wheel did not bring the Results header into view: %s" % [x, y, w, h])
    s.click("results_header", state=st)
    # The table opens below the fold: a person wheels on until it is drawn.
    for _ in range(40):
        s.frames(2)
        st = s.state()
        if st["results_columns"] > 0 and "results" in st["widgets"]:
            x, y, w, h = st["widgets"]["results"]
            if y + h < panel[1] + panel[3]:
                break
        s.xdo("click", "5")
    check(st["results_columns"] > 0, "the Results table never came into view")
    shot = s.screenshot()
    csv_path = os.path.join(s.tmp, "rows.csv")
    subprocess.run([BINARY, "run", "seed", "--out", csv_path, "--quiet"], check=True, capture_output=True)
    header = open(csv_path).readline().strip().split(",")
    check(st["results_columns"] == len(header),
          "the table has %d columns, the CSV %d" % (st["results_columns"], len(header)))
    check(st["rows"] == sum(1 for _ in open(csv_path)) - 1, "the GUI recorded %d rows, the CLI run %d"
          % (st["rows"], sum(1 for _ in open(csv_path)) - 1))
    x, y, w, h = st["widgets"]["results"]
    check(h > 50, "the table is not drawn: %s" % st["widgets"]["results"])
    # Drawn, not only laid out: the table's rows are striped, so its area has more than one colour.
    colours = len(set(shot.crop((int(x), int(y + 25), int(x + w), int(y + h))).getdata()))
    check(colours > 3, "the table area is blank (%d colours)" % colours)


def case_finished_sweep(s):
    """After nu_end, Play says so and offers to extend or decompress; both work."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep to finish")
    s.tap("space", 30)
    st = s.wait(lambda st: "finished" in st["notice"], 5, "a word on Play")
    check("extend" in st["notice"] and "decompress" in st["notice"], st["notice"])
    rows = st["rows"]
    s.click("extend")
    st = s.wait(lambda st: st["rows"] > rows and st["nu"] > 0.895, 60, "the extended sweep")
    st = s.wait(lambda st: st.get("done"), 60, "the extended sweep to finish")
    s.click("reverse")
    st = s.wait(lambda st: st["direction"] == -1 and st["nu"] < 0.93, 30, "decompression")


def case_picking_across_the_seam(s):
    """In a periodic box, hovering just inside the top edge finds grains (images of
    the bottom ones), and a click selects a contact."""
    st = s.wait(lambda st: st.get("rows", 0) >= 1, 60, "a relaxed state")
    s.tap("space", 30)  # pause: the grains stay put
    st = s.wait(lambda st: not st["running"], 5, "paused")
    v, cell, d = st["view"], st["cell"], st["regions"]["drawing"]
    k = v["fb_scale"]
    def screen(wx, wy):
        px = (wx - v["origin"][0]) * v["scale"] / k
        py = (wy - v["origin"][1]) * v["scale"] / k
        return d[0] + px, d[1] + d[3] - py
    found = 0
    for i in range(20):
        x, y = screen(cell[0] * (i + 0.5) / 20, cell[1] - 0.15)
        s.move(x, y)
        found += s.state()["hover"] >= 0
    check(found >= 10, "only %d of 20 points just under the top seam found a grain" % found)
    # Beside the cell (over the colour bar) nothing is drawn, so nothing is found,
    # though a periodic distance from there would reach grains at the far side.
    for wx in (cell[0] + 0.5, cell[0] + 1.5, -0.5):
        x, y = screen(wx, cell[1] * 0.5)
        if d[0] < x < d[0] + d[2]:
            s.move(x, y)
            check(s.state()["hover"] < 0, "a grain found at x = %.1f, beside the cell" % wx)
    clicks = 0
    for i in range(10):
        x, y = screen(cell[0] * (i + 0.5) / 10, cell[1] * 0.5)
        s.click(at=(x, y))
        clicks += s.state()["selected"] is not None
    check(clicks >= 3, "no contact selected in 10 clicks")
    img = s.screenshot()
    check(img.size[0] > 0, "screenshot")


def case_poke(s):
    """Dragging a grain pulls it through a spring; letting go releases it."""
    st = s.wait(lambda st: st.get("rows", 0) >= 6, 60, "a packing")
    v, cell, d = st["view"], st["cell"], st["regions"]["drawing"]
    k = v["fb_scale"]
    cx = d[0] + d[2] / 2
    grabbed = None
    for dy in range(0, 200, 7):  # find a grain near the middle
        s.move(cx, d[1] + d[3] / 2 + dy)
        if s.state()["hover"] >= 0:
            grabbed = (cx, d[1] + d[3] / 2 + dy)
            break
    check(grabbed, "no grain under the pointer")
    s.xdo("mousedown", "1")
    for step in range(1, 8):
        s.move(grabbed[0] + 12 * step, grabbed[1])
    st = s.wait(lambda st: st["poke_force"] > 0, 5, "the pull")
    s.xdo("mouseup", "1")
    s.wait(lambda st: st["poke_force"] == 0, 5, "the release")


def grain_near_middle(s, st):
    d = st["regions"]["drawing"]
    cx = d[0] + d[2] / 2
    for dy in range(0, 200, 7):
        s.move(cx, d[1] + d[3] / 2 + dy)
        if s.state()["hover"] >= 0:
            return cx, d[1] + d[3] / 2 + dy
    raise Fail("no grain under the pointer")


def pull(s, at, fast, hold):
    """Press on a grain, drag 200 px to the right (in one move, or 12 px a frame),
    hold there `hold` seconds; the state then, the pointer still down."""
    s.xdo("mousedown", "1")
    s.frames(2)
    if fast:
        s.move(at[0] + 200, at[1])
    else:
        for step in range(1, 17):
            s.move(at[0] + 12.5 * step, at[1])
    time.sleep(hold)
    return s.state()


def case_poke_rigid_holds(s):
    """#30 item 7: a grain of a rigid packing (the seed at nu = 0.88, past nu_c), dragged
    far and fast, is pulled by a bounded force and barely moves; slow or fast, the
    force is the same (its spring pulled it through the packing, by a force that
    grew with the drag)."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep to 0.88")
    at = grain_near_middle(s, st)
    for fast in (True, False):  # the grain stays where the first pull left it: the second moves it no further
        st = pull(s, at, fast, 3.0)
        check(st["pulling"] and st["poke_force"] > 0, "not pulling: %s" % st["status_items"])
        check(st["poke_force"] <= st["poke_max_force"] * 1.0001 and st["poke_max_force"] < 0.05,
              "a pull of %.3g k_n x0 (the most %.3g)" % (st["poke_force"], st["poke_max_force"]))
        check(st["poke_moved"] < 0.3, "a rigid packing let the grain go %.2f x0" % st["poke_moved"])
        check(not fast or st["poke_moved"] > 0.005, "the pulled grain has not moved: %.4f x0" % st["poke_moved"])
        print("%s drag at nu = %.2f: pull %.3g k_n x0, moved %.3f x0" % ("fast" if fast else "slow", st["nu"],
                                                                        st["poke_force"], st["poke_moved"]))
        if fast:
            s.screenshot()
        s.xdo("mouseup", "1")
        s.wait(lambda st: st["poke_force"] == 0, 5, "the release")
        s.move(*at)


def case_poke_loose_yields(s):
    """#30 item 7: the same pull on a loose packing (nu = 0.80, below nu_c) takes the
    grain along: the number beside the cursor says so."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep to 0.80")
    at = grain_near_middle(s, st)
    pull(s, at, True, 0.1)
    st = s.wait(lambda st: st["poke_moved"] > 1.0, 20, "the grain to follow the pull")
    print("fast drag at nu = %.2f: pull %.3g k_n x0, moved %.3f x0" % (st["nu"], st["poke_force"], st["poke_moved"]))
    s.screenshot()
    s.xdo("mouseup", "1")
    s.wait(lambda st: st["poke_force"] == 0, 5, "the release")


def case_contact_click_selects(s):
    """#30 item 7: a click on a contact line selects the contact, even when the hand
    moves a few pixels (it pulled the grain under it), and the contact is deselected,
    with a word, once it has opened (it stayed drawn with its old force)."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep")
    d = st["regions"]["drawing"]
    selected = None
    for i in range(24):
        x, y = d[0] + d[2] * (0.3 + 0.017 * i), d[1] + d[3] * (0.45 + 0.004 * i)
        s.move(x, y)
        s.xdo("mousedown", "1")
        s.frames(2)
        s.xdo("mousemove_relative", "--", "6", "-4")  # a hand, not a drag
        s.frames(3)
        during = s.state()
        s.xdo("mouseup", "1")
        s.frames(2)
        after = s.state()
        if during["selected"] is not None:
            check(during["poke_force"] == 0 and not during["pulling"],
                  "a click on contact %s pulled grain (force %.3g)" % (during["selected"], during["poke_force"]))
            check(after["selected"] == during["selected"], "the click did not keep contact %s selected" % during["selected"])
            selected = after["selected"]
            break
    check(selected, "no contact selected in 24 clicks")
    # #30 item 14: drawn as one white line (it was a stack of offset disks).
    s.move(d[0] + 5, d[1] + 5)  # the pointer off the grains: no hover mark
    img, (x0, y0, w, h) = s.screenshot(), [int(v) for v in d]
    white = sum(1 for p in img.crop((x0, y0, x0 + w, y0 + h)).getdata() if p == (255, 255, 255))
    check(white > 30, "the selected contact is not drawn as a line: %d white pixels" % white)
    s.click("reverse")  # decompress: below nu_c the contacts open
    st = s.wait(lambda st: st["selected"] is None, 60, "the opened contact deselected")
    check("%d-%d" % tuple(selected) in st["notice"] and "opened" in st["notice"], "no word: %r" % st["notice"])


def case_scene_edits_say_what(s):
    """#30 item 14: Apply and reset with other grains says what the scene now is (the
    message kept "(100 grains)", the header the preset's name), and a scene loaded
    is named in the header only once it is drawn (the new name showed over the old
    scene for a moment)."""
    s.click("scene_header")
    x, y = s.widget("n_grains")
    s.click(at=(x - 60, y))  # the number, not its - and + buttons
    s.wait(lambda st: st.get("text_input"), 5, "the N grains box")
    s.xdo("key", "ctrl+a")
    s.frames(2)
    s.xdo("type", "--delay", "30", "60")
    s.xdo("key", "Return")
    s.frames(2)
    s.click("apply_reset")
    st = s.wait(lambda st: st.get("drawn_grains") == 60, 30, "the scene rebuilt with 60 grains")
    check("60 grains" in st["notice"] and "(changed)" in st["notice"], "the message: %r" % st["notice"])
    check(st["title"].endswith("(changed)"), "the header names %r" % st["title"])
    s.type_text("file", "teaching")
    s.click("load")
    end = time.time() + 60 * TIME_SCALE
    while time.time() < end:
        st = s.state()
        check(st["title"] != "teaching" or st["drawn_grains"] == 2000,
              "the header says teaching over %d grains" % st["drawn_grains"])
        if st["drawn_grains"] == 2000:
            break
        time.sleep(0.01)
    check(st["title"] == "teaching" and st["drawn_grains"] == 2000, "teaching not drawn: %s" % st["title"])
    check("2000 grains" in st["notice"], st["notice"])


def case_window_size_kept_on_close(s):
    """#30 item 14: the window resized, then closed by the window manager
    (xdotool windowclose destroys it): the new size is kept (only the scene was)."""
    s.xdo("windowsize", s.window, "1100", "700")
    s.wait(lambda st: st["window"] == [1100, 700], 10, "the new size")
    s.frames(3)
    s.xdo("windowclose", s.window)
    s.finish(0)
    with open(os.path.join(s.config, "granular", "gui.toml")) as f:
        text = f.read()
    check("window_width = 1100" in text and "window_height = 700" in text, "gui.toml: " + text)


def case_lesson(s):
    """Lesson mode pauses where the packing turns rigid and says so on the drawing;
    Play goes on to the next chapter."""
    st = s.wait(lambda st: st["annotation"] != "" and not st["running"], 120, "the onset pause")
    check(st["lesson"] == 2, "chapter %d at the onset" % st["lesson"])
    check("rigid" in st["annotation"], st["annotation"])
    img = s.screenshot()
    rows = st["rows"]
    s.tap("space", 30)
    s.wait(lambda st: st["annotation"] == "" and st["rows"] > rows, 20, "the note cleared on Play, the sweep going on")
    s.wait(lambda st: st["lesson"] == 3, 120, "chapter 3")


def case_find_nu_j(s):
    """Find nu_J, clicked as a person does: the panel follows the search (the
    screenshots show its status line), the result lands in the panel, and the
    sweep can go on after it."""
    s.click("find_nu_j")
    st = s.wait(lambda st: st["jam_running"] and st["jam_trials"] >= 3, 60, "the search under way")
    s.screenshot()
    st = s.wait(lambda st: not st["jam_running"] and st["nu_j"] is not None, 120, "nu_J found")
    check(0.82 < st["nu_j"] < 0.87, "nu_J = %s" % st["nu_j"])
    check(st["jam_result"].startswith("nu_J = "), "the result line: %r" % st["jam_result"])
    check(st["jam_trials"] >= 8, "%d trials: probes, a step down and a bisection to 1e-4" % st["jam_trials"])
    s.screenshot()
    rows = st["rows"]
    s.tap("space", 30)
    s.wait(lambda st: st["rows"] > rows, 60, "the sweep going on after the search")


def case_plots_follow_the_boundary(s):
    """The periodic box's pressure plot is the virial's, with a unit."""
    st = s.wait(lambda st: st.get("plots"), 30, "the plots")
    check(any("virial" in t for t in st["plots"]), "plots: %s" % st["plots"])
    check(not any("walls" in t for t in st["plots"]), "a wall-less scene says walls: %s" % st["plots"])


def case_ensemble_folder(s):
    """An ensemble's folder typed into the panel: a wrong one and an unfinished one are
    refused with the reason, a finished one shows its summary and plots over the drawing."""
    good, part = os.path.join(s.tmp, "ens"), os.path.join(s.tmp, "ens_part")
    subprocess.run([BINARY, "ensemble", "seed", "--seeds", "1-3", "--sizes", "60,100", "--out", good, "--quiet"],
                   check=True, capture_output=True)
    p = subprocess.run([BINARY, "ensemble", "seed", "--seeds", "1-3", "--out", part, "--quiet", "--jobs", "1",
                        "--stop-after-members", "1"], capture_output=True)
    check(p.returncode == 130, "the interrupted ensemble exited %d" % p.returncode)
    s.click("ensemble_header")

    def open_folder(path):
        s.type_text("ensemble_folder", path, delay=15)
        s.click("ensemble_open")
        return s.frames(3) or s.state()

    st = open_folder(os.path.join(s.tmp, "nope"))
    check("is not a folder" in st["ensemble"]["error"] and not st["ensemble"]["open"], "a missing folder: %s" % st["ensemble"])
    st = open_folder(part)
    check("not finished" in st["ensemble"]["error"] and "run the same granular ensemble command again" in
          st["ensemble"]["error"] and not st["ensemble"]["open"], "an unfinished ensemble: %s" % st["ensemble"])
    st = open_folder(good)
    e = st["ensemble"]
    # Nine: the three laws, the histogram, two against N, moduli, omega* and D(omega).
    check(e["open"] and e["dir"] == good and e["plots"] == 9 and e["rows"] == 2 and e["error"] == "",
          "the finished ensemble: %s" % e)
    check("opened the ensemble" in st["notice"], "notice: " + st["notice"])
    # The plots are on screen: the plot area's colour (Style::cell, 34 35 41) fills much of the window.
    x, y, w, h = [int(v) for v in st["widgets"]["ensemble_window"]]
    check(w > 400 and h > 300, "the ensemble window is %dx%d" % (w, h))
    img = s.screenshot()
    px = img.load()
    cell = sum(1 for yy in range(y, min(y + h, img.size[1]), 3) for xx in range(x, min(x + w, img.size[0]), 3)
               if all(abs(a - b) <= 3 for a, b in zip(px[xx, yy], (34, 35, 41))))
    total = len(range(y, min(y + h, img.size[1]), 3)) * len(range(x, min(x + w, img.size[0]), 3))
    check(cell > 0.2 * total, "plot area pixels: %d of %d in the ensemble window" % (cell, total))
    s.click("ensemble_close")
    # As a person watches for it: the window goes within a few frames of the click
    # (on a loaded machine a frame can take longer than the click's two).
    st = s.wait(lambda st: not st["ensemble"]["open"] and "ensemble_window" not in st["widgets"], 10,
                "Close to close the ensemble window")
    # Again, closed by the window's own button (its title bar's x): the drawing goes on without an error.
    st = open_folder(good)
    x, y, w, h = st["widgets"]["ensemble_window"]
    s.click(at=(x + w - 11, y + 9))
    st = s.wait(lambda st: not st["ensemble"]["open"], 10, "the window's close button to close it")
    s.frames(5)
    st = s.state()
    check(st.get("render_error", "") == "" and st["message"] == "", "after closing: %s / %s" %
          (st.get("render_error"), st["message"]))


# ---------------------------------------------------------------- the Mechanics

ARROW = (255, 90, 200)  # the mode arrows' colour (mechanics_view.cpp), magenta


def arrow_pixels(img, d):
    """Pixels of the drawing region d in the arrows' colour (blended over the grains)."""
    px = img.load()
    n = 0
    for x in range(int(d[0]), int(d[0] + d[2]), 2):
        for y in range(int(d[1]), int(d[1] + d[3]), 2):
            r, g, b = px[x, y]
            if r > 190 and b > 140 and g < 140 and r - g > 80:
                n += 1
    return n


PLOT_IDS = ("z_plot", "p_plot", "f_plot", "ke_plot", "ledger_plot", "plots_from_nu_j")


def scroll_into_view(s, name):
    """Wheel the panel until the control is inside it, as a person does; a plot
    docked by the drawing (a compact window), its own window."""
    st = s.state()
    docked = name in PLOT_IDS and st.get("plots_at", "panel") != "panel"
    panel = st["regions"]["plots" if docked else "panel"]
    s.move(panel[0] + panel[2] / 2, panel[1] + panel[3] / 2)
    for _ in range(40):
        s.frames(2)
        st = s.state()
        if name in st["widgets"]:
            x, y, w, h = st["widgets"][name]
            if y >= panel[1] and y + h < panel[1] + panel[3] - 5:
                return st
            s.xdo("click", "5" if y + h >= panel[1] + panel[3] - 5 else "4")
        else:
            s.xdo("click", "5")
    raise Fail("the wheel did not bring %s into view" % name)


def drag(s, x0, y, x1, steps=8):
    """Press at (x0, y), move to (x1, y) in steps, release: a slider dragged by hand."""
    s.move(x0, y)
    s.xdo("mousedown", "1")
    s.frames(2)
    for k in range(1, steps + 1):
        s.move(x0 + (x1 - x0) * k / steps, y)
    s.xdo("mouseup", "1")
    s.frames(3)


def open_mechanics(s):
    st = scroll_into_view(s, "mechanics_header")
    if not st.get("mechanics", {}).get("open"):
        s.click("mechanics_header", state=st)
    return s.wait(lambda st: st["mechanics"]["open"] and st["mechanics"]["on"], 10, "the Mechanics section open")


def wait_measured(s, what, timeout=120):
    """The numbers of the state on screen: measured, not stale, the sweep finished."""
    return s.wait(lambda st: st.get("done") and st["mechanics"].get("has") and st["mechanics"].get("ok")
                  and not st["mechanics"]["stale"] and not st["mechanics"]["measuring"], timeout, what)


def check_modes(m, k=8):
    check(len(m["eigenvalues"]) == k, "%d modes, expected %d" % (len(m["eigenvalues"]), k))
    check(all(a <= b for a, b in zip(m["eigenvalues"], m["eigenvalues"][1:])), "modes not ascending: %s" % m["eigenvalues"])
    check(all(0 < p <= 1 for p in m["participation"]), "participation ratios: %s" % m["participation"])
    check(m["lowest_eigenvalue"] == m["eigenvalues"][0], "lowest omega^2 %s is not mode 0's" % m["lowest_eigenvalue"])


def mode_slider_drags(s):
    """Dragged to its far right, the mode slider shows the highest mode; to the far
    left, mode 0; to the middle, one between. Each redraws the arrows."""
    st = scroll_into_view(s, "mode_slider")
    x, y, w, h = st["widgets"]["mode_slider"]
    cy = y + h / 2
    drag(s, x + 10, cy, x + w + 60)
    st = s.wait(lambda st: st["mechanics"]["mode"] == 7, 10, "mode 7 at the slider's right end")
    check(st["mechanics"]["arrows"] > 0, "no arrows for mode 7")
    s.frames(2)
    s.screenshot()
    drag(s, x + w - 60, cy, x - 60)
    st = s.wait(lambda st: st["mechanics"]["mode"] == 0, 10, "mode 0 at the slider's left end")
    # The frame is the item less its label ("mode", on the right).
    drag(s, x + 5, cy, x + (w - 40) / 2)
    st = s.wait(lambda st: 2 <= st["mechanics"]["mode"] <= 5, 10, "a middle mode at the slider's middle")
    drag(s, x + (w - 40) / 2, cy, x - 60)
    return s.wait(lambda st: st["mechanics"]["mode"] == 0, 10, "back to mode 0")


def animation_moves_the_drawing(s):
    """The animation moves the grains on screen (drawing only): two screenshots at
    different phases differ inside the drawing, while the engine's step count stays."""
    st = s.state()
    steps = st["steps"]
    s.click("mode_animate")
    st = s.wait(lambda st: st["mechanics"]["animate"] and st["mechanics"]["phase"] != 0, 10, "the animation on")
    d = st["regions"]["drawing"]
    a = s.screenshot()
    time.sleep(0.4)  # a quarter of a cycle on
    b = s.screenshot()
    box = (int(d[0]), int(d[1]), int(d[0] + d[2]), int(d[1] + d[3]))
    diff = sum(1 for p, q in zip(a.crop(box).getdata(), b.crop(box).getdata()) if sum(abs(x - y) for x, y in zip(p, q)) > 60)
    check(diff > 200, "the animated drawing did not move (%d pixels changed)" % diff)
    st = s.state()
    check(st["steps"] == steps, "the animation ran the engine: steps %d -> %d" % (steps, st["steps"]))
    s.click("mode_animate")
    return s.wait(lambda st: not st["mechanics"]["animate"], 10, "the animation off")


def arrows_at_sizes(s, sizes=((800, 600), (1600, 900))):
    for w, h in sizes:
        s.xdo("windowsize", "--sync", s.window, str(w), str(h))
        st = s.wait(lambda st: st["window"] == [w, h] and st["mechanics"]["arrows"] > 0, 20, "arrows at %dx%d" % (w, h))
        s.frames(3)
        st = s.state()
        img = s.screenshot()
        check(img.size == (w, h), "screenshot %s at %dx%d" % (img.size, w, h))
        m, d = st["mechanics"], st["regions"]["drawing"]
        check(m["arrow_max_px"] >= 12, "the longest arrow is %.1f px at %dx%d" % (m["arrow_max_px"], w, h))
        check(m["arrow_max_px"] <= max(12, min(d[2], d[3]) / 6) + 0.5, "arrows of %.0f px overrun the drawing at %dx%d"
              % (m["arrow_max_px"], w, h))
        n = arrow_pixels(img, d)
        check(n > 100, "%d arrow pixels in the drawing at %dx%d (%d arrows drawn)" % (n, w, h, m["arrows"]))


def case_mechanics_walls(s):
    """The teaching scene (2000 grains, walls): the Mechanics section opened by a
    click shows the wall stiffnesses of the state at rest, its lowest 8 modes as
    arrows on the backbone grains; the mode slider and the animation work by drag
    and click; the arrows are seen at 800x600 and 1600x900."""
    open_mechanics(s)
    s.tap("space", 30)  # started paused: every state of the sweep is measured
    st = wait_measured(s, "the teaching scene's numbers")
    m = st["mechanics"]
    check(not m["periodic"] and m["B"] is None and m["G_simple"] is None, "walls but periodic moduli: %s" % m)
    check(m["wall_normal"] > 0 and m["wall_shear"] > 0, "wall stiffnesses %s, %s" % (m["wall_normal"], m["wall_shear"]))
    check(m["wall_shear"] < m["wall_normal"], "shear stiffness %g above the normal %g" % (m["wall_shear"], m["wall_normal"]))
    check(m["grains"] == 2000 and 1800 < m["backbone"] < 2000, "backbone %d of %d" % (m["backbone"], m["grains"]))
    check(m["negative_modes"] == 0 and m["lowest_eigenvalue"] > 0, "unstable? %s" % m)
    check_modes(m)
    check(m["step"] is not None and m["row"] == st["rows"] - 1, "not the last state at rest: row %s of %d" % (m["row"], st["rows"]))
    check(len(m["history"]) == st["rows"], "history %d, rows %d" % (len(m["history"]), st["rows"]))
    check(m["arrows"] > 100 and m["mode_shown"], "%d arrows drawn" % m["arrows"])
    check(any("wall shear stiffness" in t for t in st["plots"]), "no shear plot: %s" % st["plots"])
    # The latency from rest to the numbers on screen was measured, per state.
    check(len(m["latencies"]) >= 1 and all(0 < t["latency"] < 120 for t in m["latencies"]), "latencies %s" % m["latencies"])
    s.screenshot()
    mode_slider_drags(s)
    animation_moves_the_drawing(s)
    arrows_at_sizes(s)


def case_mechanics_periodic(s):
    """The periodic scene: B, G_simple and G_pure of the state at rest; a pulled
    grain makes them stale (no arrows), and Measure on a state not at rest is
    refused with the reason."""
    open_mechanics(s)
    st = wait_measured(s, "the periodic scene's numbers")
    m = st["mechanics"]
    check(m["periodic"] and m["wall_normal"] is None, "periodic but wall numbers: %s" % m)
    check(m["B"] > 0 and m["G_simple"] > 0 and m["G_pure"] > 0, "B %s, G %s, %s" % (m["B"], m["G_simple"], m["G_pure"]))
    check(m["G_simple"] < m["B"] and m["G_pure"] < m["B"], "G above B: %s" % m)
    check_modes(m)
    check(m["arrows"] > 50, "%d arrows" % m["arrows"])
    check(any("shear modulus" in t for t in st["plots"]), "no G plot: %s" % st["plots"])
    s.screenshot()
    arrows_at_sizes(s, ((800, 600),))
    # Pull a grain: the state moves off rest, the numbers go stale, the arrows go.
    st = s.state()
    d = st["regions"]["drawing"]
    cx, cy = d[0] + d[2] / 2, d[1] + d[3] / 2
    grabbed = None
    for dy in range(0, 200, 7):
        s.move(cx, cy + dy)
        if s.state()["hover"] >= 0:
            grabbed = (cx, cy + dy)
            break
    check(grabbed, "no grain under the pointer")
    s.xdo("mousedown", "1")
    for k in range(1, 6):
        s.move(grabbed[0] + 10 * k, grabbed[1])
    st = s.wait(lambda st: st["mechanics"]["stale"] and st["poke_force"] > 0, 10, "stale numbers while pulling")
    check(st["mechanics"]["arrows"] == 0 and not st["mechanics"]["mode_shown"], "arrows on a moved state")
    s.xdo("mouseup", "1")
    s.wait(lambda st: st["poke_force"] == 0, 10, "the release")
    st = scroll_into_view(s, "mechanics_measure")
    s.click("mechanics_measure", state=st)
    st = s.wait(lambda st: "not at rest" in st["mechanics"]["refused"], 10, "Measure refused off rest")
    check(st["mechanics"]["stale"], "the old numbers are no longer marked stale")
    s.screenshot()


def case_lesson_rigid_means_g(s):
    """The lesson's chapter 4: after the sweep, Decompress; the shear stiffness
    measured at each state falls as the packing comes down, to 0 below nu_J, and
    the chapter says so."""
    st = s.wait(lambda st: st["annotation"] != "" and not st["running"], 120, "the onset pause")
    st = s.wait(lambda st: "shear stiffness" in st["annotation"], 60, "the onset note with the measured stiffness")
    s.tap("space", 30)
    st = s.wait(lambda st: st.get("done"), 120, "the sweep to finish")
    check(st["lesson"] == 3, "chapter %d at the end of the sweep" % st["lesson"])
    s.click("reverse")
    st = s.wait(lambda st: st["lesson"] == 4, 60, "chapter 4 on decompressing")
    st = s.wait(lambda st: st["mechanics"]["open"], 10, "chapter 4 opening the Mechanics")
    s.screenshot()
    st = s.wait(lambda st: st.get("done") and st["direction"] == -1 and not st["mechanics"]["measuring"], 150,
                "the decompression to nu_start")
    down = [p for p in st["mechanics"]["history"] if p["direction"] == -1]
    check(len(down) >= 5, "%d decompressed states measured" % len(down))
    def shear(p):
        return 0.0 if p["backbone"] == 0 or p["wall_shear"] is None else p["wall_shear"]
    rigid = [p for p in down if shear(p) > 0]
    loose = [p for p in down if shear(p) == 0]
    check(rigid and loose, "decompressed: %d rigid, %d not" % (len(rigid), len(loose)))
    check(max(p["nu"] for p in loose) < min(p["nu"] for p in rigid), "G = 0 above a rigid state: %s" % down)
    top = max(rigid, key=lambda p: p["nu"])
    low = min(rigid, key=lambda p: p["nu"])
    check(shear(low) < shear(top), "G did not fall on decompressing: %g at %.3f, %g at %.3f" %
          (shear(top), top["nu"], shear(low), low["nu"]))
    check("unjammed" in st.get("lesson_now", ""), "the chapter's line: %r" % st.get("lesson_now"))
    check(any("wall shear stiffness" in t for t in st["plots"]), "no shear plot: %s" % st["plots"])
    s.screenshot()
    s.xdo("windowsize", "--sync", s.window, "800", "600")
    s.wait(lambda st: st["window"] == [800, 600], 10, "800x600")
    s.frames(3)
    s.screenshot()


def case_ensemble_window_fits(s):
    """#30 item 2: the ensemble window fits the drawing at every window size (opened
    at 1600x900, then the window made 800x600, and back), scrolls what does not fit,
    and closes by its own button at 800x600."""
    good = os.path.join(s.tmp, "ens")
    subprocess.run([BINARY, "ensemble", "seed", "--seeds", "1-3", "--sizes", "60,100", "--out", good, "--quiet"],
                   check=True, capture_output=True)
    st = scroll_into_view(s, "ensemble_header")
    s.click("ensemble_header", state=st)
    s.type_text("ensemble_folder", good, delay=15)
    s.click("ensemble_open")
    s.wait(lambda st: st["ensemble"]["open"] and "ensemble_window" in st["widgets"], 10, "the ensemble window")

    def fits(w, h):
        s.xdo("windowsize", "--sync", s.window, str(w), str(h))
        st = s.wait(lambda st: st["window"] == [w, h] and "ensemble_window" in st["widgets"], 10, "%dx%d" % (w, h))
        s.frames(4)
        st = s.state()
        x, y, ww, hh = st["widgets"]["ensemble_window"]
        d = st["regions"]["drawing"]
        check(x >= d[0] - 0.5 and y >= d[1] - 0.5 and x + ww <= d[0] + d[2] + 0.5 and y + hh <= d[1] + d[3] + 0.5,
              "the ensemble window %s leaves the drawing %s at %dx%d" % ([x, y, ww, hh], d, w, h))
        img = s.screenshot()
        check(img.size == (w, h), "screenshot %s" % (img.size,))
        return st

    fits(1600, 900)
    st = fits(800, 600)
    check(st["ensemble"]["scroll_max_y"] > 0, "at 800x600 the plots do not scroll: %s" % st["ensemble"])
    fits(1280, 720)
    st = fits(800, 600)
    x, y, w, h = st["widgets"]["ensemble_window"]
    s.click(at=(x + w - 11, y + 9))  # the title bar's close button
    s.wait(lambda st: not st["ensemble"]["open"] and "ensemble_window" not in st["widgets"], 10,
           "the close button to close the window at 800x600")


# ---------------------------------------------------------------- issue 30


def case_messages_in_sight(s):
    """#30 item 3: at 800x600 the newest message is in sight in the message box,
    from its first line, and every line wraps inside the box: after three
    screenshots, after Record then Stop, after a refused ensemble folder, beside the
    finished sweep's line."""
    s.xdo("windowsize", "--sync", s.window, "800", "600")
    s.wait(lambda st: st["window"] == [800, 600] and st.get("done"), 120, "800x600 and the sweep finished")
    s.frames(3)

    def in_sight(name, what):
        s.frames(3)
        st = s.state()
        check(name in st["widgets"], "no %s drawn (%s)" % (name, what))
        bx, by, bw, bh = st["widgets"]["messages"]
        x, y, w, h = st["widgets"][name]
        line = 13
        check(by - 0.5 <= y and y + line <= by + bh + 0.5, "%s: %s at y %.0f..%.0f, the box shows %.0f..%.0f" %
              (what, name, y, y + h, by, by + bh))
        check(x + w <= bx + bw + 0.5, "%s: %s runs past the box's right edge (%.0f > %.0f)" % (what, name, x + w, bx + bw))
        return st

    st = in_sight("sweep_finished", "the finished sweep's line")
    for k in range(3):
        s.screenshot()
        st = in_sight("notice", "screenshot %d" % (k + 1))
        check(st["notice"].startswith("screenshot "), st["notice"])
    s.click("record")
    s.wait(lambda st: st["recording"], 5, "recording")
    s.frames(12)
    s.click("record")
    s.wait(lambda st: st["notice"].startswith("recorded "), 60, "the MP4")
    in_sight("notice", "Record then Stop")
    st = scroll_into_view(s, "ensemble_header")
    s.click("ensemble_header", state=st)
    s.type_text("ensemble_folder", os.path.join(s.tmp, "no", "such", "folder", "for", "an", "ensemble"), delay=10)
    s.click("ensemble_open")
    s.wait(lambda st: "is not a folder" in st["ensemble"]["error"], 10, "the refusal")
    st = in_sight("ensemble_error", "a refused ensemble folder")
    s.screenshot()

def case_lesson_reads_true(s):
    """#30 items 4 and 8, the teaching scene as fast as possible: the lesson holds each
    state at rest for its pace and says so; chapter 1's words follow the newest state
    (its nu and Z, never "Z stays small" at Z = 3.5); at the onset the engine finds the
    edge of rigidity by bisection and shows it, a few contacts above isostatic, and
    the note and the plots' nu_J marker give the same number, each marker naming its
    estimate; Decompress walks on to chapter 4 down to the loose end, and Compress
    again walks back through chapter 1 to a second pause at the onset."""
    pace = 1.0
    st = s.state()
    check(st["target_real_time_factor"] <= 0, "not as fast as possible: %s" % st["target_real_time_factor"])
    arrivals, rows, seen_ch1 = [], st["rows"], 0
    end = time.time() + 240 * TIME_SCALE
    while True:
        check(time.time() < end, "no onset pause; last state: %s" % json.dumps(s.state())[:1500])
        st = s.state()
        if st["rows"] != rows:
            arrivals.append(time.time())
            rows = st["rows"]
        if st["lesson"] == 1 and st.get("last_row"):
            m = st["last_row"]
            seen_ch1 += 1
            ch1_widgets = st
            check("stays small" not in st["lesson_text"], "chapter 1 says Z stays small: %r" % st["lesson_text"])
            check("nu = %.3f" % m["nu"] in st["lesson_now"] and "Z = %.2f" % m["z"] in st["lesson_now"],
                  "chapter 1's line %r is not about the newest state %s" % (st["lesson_now"], m))
            check("stays on screen" in st["lesson_pace_text"], "the pace is not said: %r" % st["lesson_pace_text"])
        if st["lesson"] == 2 and st["edge"]["shown"] and not st["running"] and st["annotation"]:
            break
        time.sleep(0.05)
    check(seen_ch1 > 0, "chapter 1 was never read with a state at rest")
    # #30 item 12: chapters of different lengths move no control.
    fixed = ("lesson_pace", "time.dt", "contact.gamma_n", "max_speed", "reverse")
    places = {}

    def same_places(st, chapter):
        for name in fixed:
            places.setdefault(name, st["widgets"][name])
            check(st["widgets"][name] == places[name], "%s moved in chapter %d: %s -> %s" %
                  (name, chapter, places[name], st["widgets"][name]))
    # Each arrival is seen up to a frame and a poll late (more on a busy machine),
    # which can only shorten one gap by lengthening the next: the mean holds.
    gaps = [b - a for a, b in zip(arrivals, arrivals[1:])]
    check(len(gaps) >= 4 and sum(gaps) / len(gaps) >= 0.95 * pace and min(gaps) >= 0.5 * pace,
          "states came %s s apart, the pace is %g s" % (["%.2f" % g for g in gaps], pace))
    e, grid = st["edge"], st["last_row"]
    check(0 <= e["excess"] <= 20 and e["excess"] < grid["excess"],
          "the edge has %s contacts above isostatic (the grid's state %s)" % (e["excess"], grid["excess"]))
    check(e["nu"] < grid["nu"] and abs(st["nu_j"] - e["nu"]) < 1e-12, "edge %s, grid %s, nu_J %s" %
          (e["nu"], grid["nu"], st["nu_j"]))
    check(abs(st["nu"] - e["nu"]) < 1e-12, "the screen's nu %s is not the edge's %s" % (st["nu"], e["nu"]))
    # The status bar certifies the state drawn, the edge's, not the grid's last row.
    cert = [i for i in st["status_items"] if i.startswith("edge of rigidity nu %.4f: at rest" % e["nu"])]
    check(cert and ("isostatic excess %+d" % e["excess"]) in cert[0],
          "the status bar's certificate is not the edge's (excess %s): %s" % (e["excess"], st["status_items"]))
    label = "%.4f" % e["nu"]
    check(label in st["annotation"] and label in st["lesson_now"], "the note does not say nu_J = %s: %r" %
          (label, st["annotation"]))
    check("nu_J %s (bisection)" % label in st["markers"], "markers %s, the note says %s" % (st["markers"], label))
    check(all("(" in m for m in st["markers"]), "a marker does not name its estimate: %s" % st["markers"])
    same_places(ch1_widgets, 1)
    same_places(st, 2)
    s.screenshot()
    s.tap("space", 30)
    st = s.wait(lambda st: st["lesson"] == 3 and st["running"], 20, "chapter 3 after Play")
    st = s.wait(lambda st: st.get("done"), 120, "the end of the sweep")
    check("P = " in st["lesson_now"] and "nu = %.3f" % st["last_row"]["nu"] in st["lesson_now"], st["lesson_now"])
    same_places(st, 3)
    s.click("reverse")
    st = s.wait(lambda st: st["lesson"] == 4 and st["direction"] == -1, 30, "chapter 4 on decompressing")
    st = s.wait(lambda st: st.get("done") and st["direction"] == -1, 240, "the decompression to nu_start")
    check(st["lesson"] == 4 and "unjammed" in st["lesson_now"] and st["last_row"]["z"] < 1.0,
          "at nu = %.3f, Z = %.2f: chapter %d, %r" % (st["nu"], st["last_row"]["z"], st["lesson"], st["lesson_now"]))
    same_places(st, 4)
    s.screenshot()
    s.click("reverse")
    st = s.wait(lambda st: st["lesson"] == 1 and st["direction"] == 1 and st["running"], 30, "chapter 1 on compressing again")
    st = s.wait(lambda st: st["lesson"] == 2 and not st["running"] and st["paused_at_rigidity"], 240,
                "a second pause at the onset")
    s.wait(lambda st: st["edge"]["shown"], 120, "the second edge of rigidity")
    s.screenshot()


def case_real_time_factor_held(s):
    """#30 item 5, the teaching scene (FIRE): the real-time factor set to 100, then
    typed as 5, is what the world's clock does (FIRE's adaptive step ran it at
    x250-300 and x10-16), the status bar reads it, and names FIRE's clock."""
    s.wait(lambda st: st["rows"] >= 1, 60, "the first state at rest (past the approach)")
    s.click("max_speed")
    st = s.wait(lambda st: st["target_real_time_factor"] == 100, 10, "the factor 100 asked")

    def held(factor):
        s.wait(lambda st: st["phase"] == "FIRE" and st["target_real_time_factor"] == factor, 20, "FIRE at x%g" % factor)
        time.sleep(1.0)  # the measured factor averages over the last second
        a, ta = s.state(), time.time()
        time.sleep(3.0)
        b, tb = s.state(), time.time()
        clock = (b["time"] - a["time"]) / (tb - ta)
        check(0.75 * factor < clock < 1.25 * factor, "x%g asked, the world's clock ran x%.3g" % (factor, clock))
        check(0.75 * factor < b["real_time_factor"] < 1.25 * factor,
              "x%g asked, x%.3g measured" % (factor, b["real_time_factor"]))
        line = [t for t in b["status_items"] if t.startswith("real-time")]
        check(line and "FIRE's clock" in line[0], "the status bar during FIRE: %s" % b["status_items"])

    held(100)
    s.type_value("speed.frame", "5")
    held(5)


def probe_duration(mp4):
    out = subprocess.run(["ffprobe", "-v", "error", "-show_entries", "format=duration", "-of", "csv=p=0", mp4],
                         capture_output=True, text=True, check=True)
    return float(out.stdout.strip())


def frame_rate(s, seconds):
    a, ta = s.state(), time.time()
    time.sleep(seconds)
    b, tb = s.state(), time.time()
    return (b["frames"] - a["frames"]) / (tb - ta)


def case_recording_plays_at_speed(s):
    """#30 item 6: a recording is as long as the time it was recorded (its frames
    are timed to the wall clock, 30 a second), no frame is left on disk, and the
    window keeps most of its frame rate while it records (PNG frames written on the
    window's thread took it from 31 to 6 a second)."""
    s.wait(lambda st: st["rows"] >= 1, 60, "a state at rest")
    s.frames(10)
    before = frame_rate(s, 3)
    s.click("record")
    st = s.wait(lambda st: st["recording"], 5, "recording")
    t0 = time.time()
    time.sleep(0.5)
    during = frame_rate(s, 3)
    time.sleep(1.0)
    s.click("record")
    t1 = time.time()
    st = s.wait(lambda st: st["notice"].startswith("recorded "), 60, "the MP4")
    mp4 = st["notice"].split()[1]
    length = probe_duration(mp4)
    # The clicks land a frame or two after the times taken here.
    check(abs(length - (t1 - t0)) < 0.1 * (t1 - t0) + 0.3, "%.2f s recorded became a %.2f s video" % (t1 - t0, length))
    left = [f for f in os.listdir(s.out) if f != os.path.basename(mp4)]
    check(not left, "left in the output folder besides the MP4: %s" % left)
    check(during >= 0.4 * before, "%.1f frames a second while recording, %.1f before" % (during, before))
    print("fps %.1f before, %.1f while recording; %.2f s -> %.2f s video" % (before, during, t1 - t0, length))


def recording_finished_on_quit(s, how):
    s.click("record")
    s.wait(lambda st: st["recording"], 5, "recording")
    time.sleep(2.0)
    if how == "key":
        s.xdo("key", "ctrl+q")
    else:
        s.xdo("windowclose", s.window)
    s.finish(0, timeout=60)
    mp4s = [f for f in os.listdir(s.out) if f.endswith(".mp4")]
    check(len(mp4s) == 1 and sorted(os.listdir(s.out)) == mp4s, "in the output folder: %s" % os.listdir(s.out))
    length = probe_duration(os.path.join(s.out, mp4s[0]))
    check(length > 1.5, "a %.2f s video of 2 s recorded" % length)
    check("recorded " + os.path.join(s.out, mp4s[0]) in s.logtext(), "no word on stderr: " + s.logtext())


def case_record_again_at_once(s):
    """#30 item 6: Record again while the last video is still being finished: that
    one is finished first, both videos are whole (two writers on one encoder ended
    the program)."""
    def recording_to(st):
        return st["recording"] and "recording to " in st["notice"] and st["notice"].rsplit("recording to ", 1)[1]

    s.click("record")
    first = s.wait(recording_to, 5, "recording")
    time.sleep(1.0)
    s.move(*s.widget("record"))
    for _ in range(2):  # Stop and Record as a brisk double click: 0.15 s and a frame apart
        s.xdo("mousedown", "1")
        time.sleep(0.03)
        s.xdo("mouseup", "1")
        time.sleep(0.15)
        s.frames(1)
    st = s.wait(lambda st: recording_to(st) not in (False, recording_to(first)), 10, "the second recording")
    print("the second recording began with: " + st["notice"])
    time.sleep(1.0)
    s.click("record")
    s.wait(lambda st: st["notice"].startswith("recorded "), 60, "the second MP4")
    mp4s = sorted(f for f in os.listdir(s.out) if f.endswith(".mp4"))
    check(len(mp4s) == 2 and sorted(os.listdir(s.out)) == mp4s, "in the output folder: %s" % os.listdir(s.out))
    for f in mp4s:
        check(probe_duration(os.path.join(s.out, f)) > 0.7, "%s is not a video of 1 s" % f)


def case_quit_while_recording(s):
    """#30 item 6: Ctrl+Q while recording finishes the video, says where on stderr, exits 0."""
    recording_finished_on_quit(s, "key")


def case_destroyed_while_recording(s):
    """#30 item 6: the window destroyed while recording: the video is finished all the same."""
    recording_finished_on_quit(s, "destroy")


LOG_KEYS = ("contact.gamma_n", "time.dt", "protocol.step", "protocol.relaxation_threshold", "protocol.force_tolerance")


def press_at(s, x, y, to_x=None):
    """Press on a slider, move (a drag) to to_x if given, release."""
    s.move(x, y)
    s.xdo("mousedown", "1")
    s.frames(2)
    if to_x is not None:
        for k in range(1, 5):
            s.move(x + (to_x - x) * k / 4, y)
    s.xdo("mouseup", "1")
    s.frames(3)


def case_log_sliders_map_right(s):
    """#30 item 1: every log control maps position to log(value) over its whole
    track: dragged to 0 %, 50 % and 100 % of the track it reads its low end, the
    geometric middle and its high end; so does the fixed force scale."""
    for key in LOG_KEYS:
        for frac in (0.0, 0.5, 1.0):
            st = s.state()
            lo, hi = st["ranges"][key]
            x, y, w, h = st["widgets"][key + ".frame"]
            # The grab's centre travels from x + pad + grab/2 to the other end: the
            # frame's middle is 50 % exactly; past either end is 0 % or 100 %.
            target = x - 40 if frac == 0 else x + w + 40 if frac == 1 else x + w / 2
            press_at(s, x + w * 0.3, y + h / 2, target)
            want = lo if frac == 0 else hi if frac == 1 else math.sqrt(lo * hi)
            # Two pixels of the track in log10, on either side of the middle.
            tol = 10 ** (2.5 * math.log10(hi / lo) / max(w - 14, 1))
            st = s.wait(lambda st, k=key, v=want, t=tol: st["parameters"][k] > 0 and
                        (abs(st["parameters"][k] / v - 1) < 1e-6 if frac != 0.5 else 1 / t < st["parameters"][k] / v < t),
                        10, "%s at %d %% of its track: %.4g (got %s)" % (key, frac * 100, want,
                                                                          s.state()["parameters"][key]))
            check(st["message"] == "", "%s = %s refused: %s" % (key, st["parameters"][key], st["message"]))
    # The real-time factor, 0.1 to 1e5.
    s.click("max_speed")
    for frac, want in ((0.0, 0.1), (0.5, math.sqrt(0.1 * 1e5)), (1.0, 1e5)):
        st = s.wait(lambda st: "speed.frame" in st["widgets"], 10, "the real-time factor's slider")
        x, y, w, h = st["widgets"]["speed.frame"]
        target = x - 40 if frac == 0 else x + w + 40 if frac == 1 else x + w / 2
        press_at(s, x + w * 0.3, y + h / 2, target)
        tol = 10 ** (2.5 * 6 / max(w - 14, 1))
        s.wait(lambda st, v=want: (abs(st["speed"] / v - 1) < 1e-6 if frac != 0.5 else 1 / tol < st["speed"] / v < tol),
               10, "the real-time factor at %d %%: %.4g (got %s)" % (frac * 100, want, s.state()["speed"]))
    # The drawing's fixed force scale, 1e-6 to 10.
    st = scroll_into_view(s, "drawing_header")
    s.click("drawing_header", state=st)
    st = scroll_into_view(s, "fixed_force_scale")
    s.click("fixed_force_scale", state=st)
    for frac, want in ((0.0, 1e-6), (0.5, math.sqrt(1e-6 * 10)), (1.0, 10.0)):
        st = scroll_into_view(s, "force_scale.frame")
        x, y, w, h = st["widgets"]["force_scale.frame"]
        target = x - 40 if frac == 0 else x + w + 40 if frac == 1 else x + w / 2
        press_at(s, x + w * 0.3, y + h / 2, target)
        tol = 10 ** (2.5 * 7 / max(w - 14, 1))
        st = s.wait(lambda st, v=want: (abs(st["force_scale"] / v - 1) < 1e-6 if frac != 0.5
                                        else 1 / tol < st["force_scale"] / v < tol), 10,
                    "the force scale at %d %%: %.4g (got %s)" % (frac * 100, want, s.state()["force_scale"]))


# ---------------------------------------------------------------- issue 30, second pass


def case_results_table_opens_at_top(s):
    """#30 item 14: the Results table, opened, comes into view by itself at its first
    row (it opened below the fold, and the wheel that brought it up, once over it,
    scrolled the table to its last row)."""
    st = s.wait(lambda st: st.get("done") and st["rows"] >= 8, 60, "the sweep to finish")
    st = scroll_into_view(s, "results_header")
    s.click("results_header", state=st)
    s.frames(4)
    st = s.state()
    panel = st["regions"]["panel"]
    check("results" in st["widgets"], "the Results table is not drawn")
    x, y, w, h = st["widgets"]["results"]
    check(y >= panel[1] - 0.5 and y + h <= panel[1] + panel[3] + 0.5,
          "the table %s is not in the panel's view %s after opening" % ([x, y, w, h], panel))
    scroll, most = st["results_scroll"]
    check(most > 0, "the table does not scroll: %d rows fit (%s)" % (st["rows"], st["results_scroll"]))
    check(scroll == 0, "the table opened scrolled to %.0f of %.0f px, not at its first row" % (scroll, most))
    s.screenshot()


def case_typed_junk_said(s):
    """#30 item 14: letters typed into a slider's box are dropped by it; the message box
    says so, naming the control and what it takes, and the value stays."""
    before = s.state()["parameters"]["time.dt"]
    s.type_value("time.dt", "abc")
    st = s.wait(lambda st: "is not a number" in st["notice"], 5, "a word on 'abc'")
    check("dt (time step) (time.dt)" in st["notice"] and '"abc"' in st["notice"] and "It takes " in st["notice"],
          "the message: %r" % st["notice"])
    check(st["parameters"]["time.dt"] == before, "dt changed to %s" % st["parameters"]["time.dt"])
    st = in_box(s, "notice", "the word on 'abc'")
    s.screenshot()
    # A number still goes through, and says nothing.
    s.type_value("time.dt", "0.005")
    s.wait(lambda st: abs(st["parameters"]["time.dt"] - 0.005) < 1e-12, 5, "dt = 0.005")
    # The real-time factor's slider too.
    s.click("max_speed")
    s.wait(lambda st: "speed.frame" in st["widgets"], 10, "the real-time factor's slider")
    x, y, w, h = s.state()["widgets"]["speed.frame"]
    s.click(at=(x + w / 2, y + h / 2), ctrl=True)
    s.wait(lambda st: st.get("text_input"), 5, "the real-time factor's input box")
    s.xdo("key", "ctrl+a")
    s.frames(2)
    s.xdo("type", "--delay", "30", "--", "fast")
    s.xdo("key", "Return")
    s.wait(lambda st: "real-time factor" in st["notice"] and '"fast"' in st["notice"], 5, "a word on 'fast'")


def in_box(s, name, what):
    """The widget `name` is inside the message box, from its first line."""
    s.frames(3)
    st = s.state()
    bx, by, bw, bh = st["widgets"]["messages"]
    x, y, w, h = st["widgets"][name]
    check(by - 0.5 <= y and y + 13 <= by + bh + 0.5 and x + w <= bx + bw + 0.5,
          "%s: %s at %s, the box at %s" % (what, name, [x, y, w, h], [bx, by, bw, bh]))
    return st


def case_refusal_leads_with_key(s):
    """#30 item 14: gamma_n = 100, typed, is refused by a message that begins with
    gamma_n and says its bound at the running dt, in a few lines (it began with dt
    and ran six lines)."""
    s.type_value("contact.gamma_n", "100")
    st = s.wait(lambda st: st["message"] != "", 5, "the refusal")
    m = st["message"]
    check(m.startswith("contact.gamma_n = 100 "), "the refusal begins %r" % m[:80])
    check("contact.gamma_n <= " in m and len(m) < 300, "the refusal (%d characters): %r" % (len(m), m))
    check(st["parameters"]["contact.gamma_n"] < 100, "gamma_n was applied")
    s.screenshot()


def case_grain_tip_in_drawing(s):
    """#30 item 14: the hovered grain's numbers stay inside the drawing, beside a grain
    at the cell's right edge and at its bottom right (ImGui's tooltip spilled onto
    the panel)."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep")
    v, cell, d = st["view"], st["cell"], st["regions"]["drawing"]
    k = v["fb_scale"]

    def screen(wx, wy):
        return (d[0] + (wx - v["origin"][0]) * v["scale"] / k, d[1] + d[3] - (wy - v["origin"][1]) * v["scale"] / k)

    for name, wy in (("the right edge", 0.5 * (cell[2] + cell[3])), ("the bottom right", cell[2] + 1.2)):
        found = None
        for dx in (0.3, 0.5, 0.7, 0.9, 1.1):
            x, y = screen(cell[0] - dx, wy)
            s.move(x, y)
            s.frames(2)
            st = s.state()
            if st["hover"] >= 0 and "grain_tip" in st["widgets"]:
                found = st
                break
        check(found, "no grain's numbers at %s of the cell" % name)
        tx, ty, tw, th = found["widgets"]["grain_tip"]
        check(tw > 50 and th > 30, "the grain's numbers are %gx%g" % (tw, th))
        check(tx >= d[0] - 0.5 and ty >= d[1] - 0.5 and tx + tw <= d[0] + d[2] + 0.5 and ty + th <= d[1] + d[3] + 0.5,
              "at %s the grain's numbers %s leave the drawing %s" % (name, [tx, ty, tw, th], d))
        s.screenshot()


def case_decompression_points_seen(s):
    """#30 item 14: the decompression's points on the Z plot are seen: rings of a colour
    of their own, opaque, drawn (they were paler dots of the compression's colour)."""
    st = s.wait(lambda st: st.get("done"), 60, "the sweep")
    s.click("reverse")

    def down_points(st):
        for q in st.get("plot_boxes", {}).get("z_plot", {}).get("series", []):
            if q["label"] == "Z, decompressing":
                return q
        return None

    st = s.wait(lambda st: st["direction"] == -1 and (down_points(st) or {}).get("points", 0) >= 3, 60,
                "three decompressed states")
    s.tap("space", 30)  # pause: the plot holds still for the picture
    s.frames(4)
    st = s.state()
    q, up = down_points(st), [q for q in st["plot_boxes"]["z_plot"]["series"] if q["label"] == "Z"][0]
    check(q["hollow"] and q["rgba"][3] == 255, "the decompression's points: %s" % q)
    rgb = q["rgba"][:3]
    check(sum(abs(a - b) for a, b in zip(rgb, up["rgba"][:3])) > 150, "the same colour as the compression's: %s, %s" %
          (rgb, up["rgba"]))
    img = s.screenshot()
    x, y, w, h = [int(v) for v in st["plot_boxes"]["z_plot"]["area"]]
    px = img.load()
    seen = sum(1 for xx in range(x, x + w) for yy in range(y, y + h)
               if sum(abs(a - b) for a, b in zip(px[xx, yy], rgb)) < 60)
    check(seen >= 12 * q["points"], "%d pixels of the decompression's colour for %d points" % (seen, q["points"]))


def overlaps(a, b):
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def labels_read(st, what, log_ids=()):
    """Every plot's labels: no two overlap, none leaves the plot's width, the markers'
    labels stand off the data; the log plots named have two labels on each axis."""
    for pid, p in st["plot_boxes"].items():
        boxes = [("x " + l["text"], l["box"]) for l in p["x_labels"]] + \
                [("y " + l["text"], l["box"]) for l in p["y_labels"]] + \
                [("marker " + l["text"], l["box"]) for l in p["marker_labels"]]
        for i, (na, a) in enumerate(boxes):
            for nb, b in boxes[i + 1:]:
                check(not overlaps(a, b), "%s, %s: %r %s overlaps %r %s" % (what, pid, na, a, nb, b))
        area = p["area"]
        for l in p["marker_labels"]:
            check(not overlaps(l["box"], area), "%s, %s: the marker label %r lies on the data" % (what, pid, l["text"]))
        for l in p["x_labels"]:
            check(l["box"][0] + l["box"][2] <= area[0] + area[2] + 4.5, "%s, %s: %r past the plot" % (what, pid, l["text"]))
        if pid in log_ids:
            check(len(p["x_labels"]) >= 2 and len(p["y_labels"]) >= 2, "%s, %s on log axes: x labels %s, y labels %s" %
                  (what, pid, [l["text"] for l in p["x_labels"]], [l["text"] for l in p["y_labels"]]))


def case_plot_labels_read(s):
    """#30 item 9: after Find nu_J, the log-log plots of Z_rf - 4 and P against
    nu - nu_J have labels on both axes (the Z plot had no y labels and one x label),
    no two labels of a plot overlap (the E_k time axis ran "1.4e+04" into
    "1.6e+04"), and nu_c and nu_J are labelled above the data, not on the curves;
    at 1600x900 and at 800x600."""
    st = s.wait(lambda st: st.get("done"), 90, "the sweep")
    s.click("find_nu_j")
    st = s.wait(lambda st: not st["jam_running"] and st["nu_j"] is not None, 120, "nu_J found")
    check(st["nu_j"] < st["nu"] - 0.02, "nu_J %s: too few states above it up to %s" % (st["nu_j"], st["nu"]))
    st = scroll_into_view(s, "z_plot")
    s.frames(3)
    labels_read(s.state(), "linear, 1600x900")
    check(any("nu_J" in l["text"] for l in s.state()["plot_boxes"]["z_plot"]["marker_labels"]), "no nu_J label")
    s.screenshot()
    st = scroll_into_view(s, "plots_from_nu_j")
    s.click("plots_from_nu_j", state=st)
    for w, h in ((1600, 900), (800, 600)):
        s.xdo("windowsize", "--sync", s.window, str(w), str(h))
        s.wait(lambda st: st["window"] == [w, h], 10, "%dx%d" % (w, h))
        for pid in ("z_plot", "p_plot", "ke_plot"):
            scroll_into_view(s, pid)
            s.frames(3)
            st = s.state()
            check("Z_rf - 4" in " ".join(st["plots"]), "not the log-log plots: %s" % st["plots"])
            labels_read(st, "log-log, %dx%d" % (w, h), log_ids=("z_plot", "p_plot"))
            if pid != "ke_plot":
                print("%s at %dx%d: x %s, y %s" % (pid, w, h, [l["text"] for l in st["plot_boxes"][pid]["x_labels"]],
                                                  [l["text"] for l in st["plot_boxes"][pid]["y_labels"]]))
            s.screenshot()


def case_controls_stay_when_scrollbar_appears(s):
    """#30 item 12: the panel's scrollbar coming (a section opened) moves no control
    and rewraps no button row (Record, Find nu_J and Lesson dropped 21 px)."""
    s.click("plots_header")  # closed: the panel fits, no scrollbar
    st = s.wait(lambda st: st["panel_scroll_max"] == 0, 10, "the panel without a scrollbar")
    s.frames(3)
    before = s.state()["widgets"]
    s.click("plots_header")
    st = s.wait(lambda st: st["panel_scroll_max"] > 0, 10, "the panel scrolling with the plots open")
    s.frames(3)
    st = s.state()
    for name in ("play", "step", "reset", "screenshot", "export_frame", "record", "find_nu_j", "lesson", "time.dt",
                 "contact.gamma_n", "max_speed", "scene_header"):
        check(st["widgets"][name] == before[name], "%s moved when the scrollbar came: %s -> %s" %
              (name, before[name], st["widgets"][name]))


def case_scene_saved_in_output_folder(s):
    """#30 item 13: Save puts a scene named without a folder into the output folder (the
    screenshots'), says where; Load finds it there; the last scene is kept as an
    absolute path, which a launch from another folder opens (it was relative: "no
    such file", and the seed instead)."""
    s.click("scene_header")
    s.type_text("file", "my-demo.toml")
    s.click("save")
    st = s.wait(lambda st: st["notice"].startswith("saved "), 10, "the save")
    want = os.path.join(s.out, "my-demo.toml")
    check(st["notice"].split()[1] == want and os.path.isfile(want), "saved: %r, not %s" % (st["notice"], want))
    check(not os.path.exists(os.path.join(s.tmp, "my-demo.toml")), "saved into the folder the GUI started in")
    s.type_text("file", "my-demo.toml")
    s.click("load")
    st = s.wait(lambda st: st["notice"].startswith("loaded "), 10, "the load")
    check(st["notice"].startswith("loaded " + want) and st["scene"] == want, "loaded: %r, scene %r" %
          (st["notice"], st["scene"]))
    s.xdo("key", "ctrl+q")
    s.finish(0)
    prefs = open(os.path.join(s.config, "granular", "gui.toml")).read()
    check(("last_scene = '%s'" % want) in prefs or ('last_scene = "%s"' % want) in prefs, "gui.toml: " + prefs)
    # From another folder, with no scene named: the last one, by its absolute path.
    again = Session()
    try:
        os.makedirs(os.path.join(again.config, "granular"), exist_ok=True)
        shutil.copy(os.path.join(s.config, "granular", "gui.toml"), os.path.join(again.config, "granular", "gui.toml"))
        again.start(None, ("--paused",))
        st = again.wait(lambda st: st["frames"] > 5, 10, "the second start")
        check(st["scene"] == want and st["load_error"] == "", "opened %r (%r)" % (st["scene"], st["load_error"]))
        again.xdo("key", "ctrl+q")
        again.finish(0)
    finally:
        again.close()


def case_net_force_has_its_bar(s):
    """#30 item 10: grains coloured by net force, picked in the Drawing section as a
    person does, get a colour bar of their own beside the contacts' (the one bar
    showed contact |F|; the grains' scale was only in a caption): the map dimmed as
    the grains are, from its foot to its top, inside the drawing at 1600x900 and
    at 800x600."""
    s.wait(lambda st: st.get("done"), 60, "the sweep")
    st = scroll_into_view(s, "drawing_header")
    s.click("drawing_header", state=st)
    st = scroll_into_view(s, "grain_colour")
    s.click("grain_colour", state=st)
    s.wait(lambda st: "grain_colour.net force" in st["widgets"], 10, "the grain colour's choices")
    s.frames(3)  # the list is placed once it has been measured, a frame after it opens
    s.click("grain_colour.net force")
    s.wait(lambda st: st["color_by"] == "force", 10, "grains coloured by net force")
    s.move(5, 5)  # off the grains: no hover mark
    viridis_top, viridis_foot = (253, 231, 37), (68, 1, 84)
    for w, h in ((1600, 900), (800, 600)):
        s.xdo("windowsize", "--sync", s.window, str(w), str(h))
        s.wait(lambda st: st["window"] == [w, h], 10, "%dx%d" % (w, h))
        s.frames(4)
        st = s.state()
        img = s.screenshot()
        px, d = img.load(), st["regions"]["drawing"]
        gx, gy, gw, gh = st["colour_bars"]["grains"]
        cx, cy, cw, ch = st["colour_bars"]["contacts"]
        check(gh > 50 and gx > cx + cw + 20, "at %dx%d the bars: contacts %s, grains %s" %
              (w, h, st["colour_bars"]["contacts"], st["colour_bars"]["grains"]))
        check(gx + gw + 50 <= d[0] + d[2], "at %dx%d the grains' bar %s leaves no room for its labels in %s" %
              (w, h, st["colour_bars"]["grains"], d))
        mid = int(gx + gw / 2)

        def near(p, c, tol=12):
            return all(abs(a - b) <= tol for a, b in zip(p, c))
        dim = lambda c: tuple(v * 3 // 4 for v in c)
        check(near(px[mid, int(gy + 2)], dim(viridis_top)), "at %dx%d the grains' bar's top is %s, not %s" %
              (w, h, px[mid, int(gy + 2)], dim(viridis_top)))
        check(near(px[mid, int(gy + gh - 3)], dim(viridis_foot)), "at %dx%d the grains' bar's foot is %s, not %s" %
              (w, h, px[mid, int(gy + gh - 3)], dim(viridis_foot)))
        check(near(px[int(cx + cw / 2), int(cy + 2)], viridis_top), "the contacts' bar's top is %s" %
              (px[int(cx + cw / 2), int(cy + 2)],))



# ---------------------------------------------------------------- issue 30 item 11: a projector


def inside(a, b, slack=1):
    """Box a (x, y, w, h) lies within box b."""
    return (a[0] >= b[0] - slack and a[1] >= b[1] - slack and a[0] + a[2] <= b[0] + b[2] + slack
            and a[1] + a[3] <= b[1] + b[3] + slack)


def numbers_clear_of_grabs(s, where):
    """Every slider's number is inside its track and beside its grab, by the boxes
    the GUI reports and by the pixels: on a screenshot the grab's colour is found
    in no column of the number's box, and the grab is where the GUI says."""
    st = s.state()
    check(len(st["sliders"]) >= 5, "%s: sliders reported: %s" % (where, list(st["sliders"])))
    img = s.screenshot()
    px = img.load()
    for label, p in st["sliders"].items():
        f, g, t = p["frame"], p["grab"], p["text"]
        check(inside(t, f), "%s: %s's number %r at %s runs out of its track %s" % (where, label, p["shown"], t, f))
        check(t[0] + t[2] <= g[0] or t[0] >= g[0] + g[2],
              "%s: %s's grab %s covers its number %r at %s" % (where, label, g, p["shown"], t))
        y = int(f[1] + f[3] / 2)
        grab_cols = [x for x in range(int(f[0]), int(f[0] + f[2])) if
                     abs(px[x, y][0] - 61) < 30 and abs(px[x, y][1] - 133) < 30 and abs(px[x, y][2] - 224) < 30
                     or abs(px[x, y][0] - 66) < 30 and abs(px[x, y][1] - 150) < 30 and abs(px[x, y][2] - 250) < 30]
        check(grab_cols, "%s: no grab drawn in %s's track %s" % (where, label, f))
        check(min(grab_cols) >= g[0] - 2 and max(grab_cols) <= g[0] + g[2] + 2,
              "%s: %s's grab drawn at x %d-%d, reported %s" % (where, label, min(grab_cols), max(grab_cols), g))
        check(not any(t[0] <= x < t[0] + t[2] for x in grab_cols),
              "%s: %s's grab pixels fall in its number's box %s" % (where, label, t))


def choose_plot_place(s, place):
    """Open the Plots section's placement list and pick one, as a person does."""
    st = scroll_into_view(s, "plots_place")
    s.click("plots_place", state=st)
    s.wait(lambda st: "plots_place." + place in st["widgets"], 10, "the plots' placements")
    s.frames(3)  # the list is placed once it has been measured, a frame after it opens
    s.click("plots_place." + place)


def case_projector_layout(s):
    """#30 item 11: at 800x600 the packing and its Z and P plots are in view
    together (the plots docked under the drawing), no slider's grab covers its
    number wherever it is dragged, and the status bar keeps the real-time factor on
    a line of its own rather than cutting it. The plots can be put beside the
    drawing or back in the panel, and the choice is kept; at 1600x900 auto keeps
    them in the panel."""
    s.xdo("windowsize", "--sync", s.window, "800", "600")
    st = s.wait(lambda st: st["window"] == [800, 600] and st["plots_at"] == "under", 10, "800x600, plots under")
    s.frames(3)
    st = s.wait(lambda st: "z_plot" in st["widgets"] and "p_plot" in st["widgets"], 10, "the plots")
    d, pl, panel = st["regions"]["drawing"], st["regions"]["plots"], st["regions"]["panel"]
    check(st["compact"], "800x600 is not compact")
    check(d[2] >= 300 and d[3] >= 250, "the drawing is only %s" % d)
    check(d[1] + d[3] <= pl[1] + 1 and pl[0] + pl[2] <= panel[0] + 1, "plots %s overlap drawing %s or panel %s" % (pl, d, panel))
    for name in ("z_plot", "p_plot"):
        check(inside(st["widgets"][name], pl), "%s at %s is not in view in the plots' window %s" % (name, st["widgets"][name], pl))
    check(st["plot_window_scroll"][0] == 0, "the plots' window opened scrolled: %s" % st["plot_window_scroll"])
    # The status bar: every item there, none cut at the window's edge.
    st = s.wait(lambda st: st["running"] or st["done"], 10, "a running sweep")
    check(any(i.startswith("real-time") for i in st["status_items"]), "status items: %s" % st["status_items"])
    numbers_clear_of_grabs(s, "800x600 as started")
    s.tap("space", 30)
    s.wait(lambda st: not st["running"], 10, "paused")
    for frac in (0.0, 0.5, 1.0):
        for key in LOG_KEYS:
            st = s.state()
            x, y, w, h = st["widgets"][key + ".frame"]
            target = x - 40 if frac == 0 else x + w + 40 if frac == 1 else x + w / 2
            press_at(s, x + w * 0.3, y + h / 2, target)
        s.frames(3)
        numbers_clear_of_grabs(s, "800x600, every slider dragged to %d %%" % (frac * 100))
    # Beside the drawing, chosen in the Plots section; kept in the preferences.
    choose_plot_place(s, "beside")
    st = s.wait(lambda st: st["plots_at"] == "beside", 10, "the plots beside the drawing")
    s.frames(3)
    st = s.state()
    d, pl = st["regions"]["drawing"], st["regions"]["plots"]
    check(d[0] + d[2] <= pl[0] + 1 and pl[3] >= d[3] - 1, "beside: plots %s, drawing %s" % (pl, d))
    for name in ("z_plot", "p_plot"):
        check(inside(st["widgets"][name], pl), "beside: %s at %s not in view in %s" % (name, st["widgets"][name], pl))
    s.screenshot()
    # At 1600x900 auto keeps them in the panel, with the numbers clear there too.
    choose_plot_place(s, "auto")
    s.xdo("windowsize", "--sync", s.window, "1600", "900")
    st = s.wait(lambda st: st["window"] == [1600, 900] and st["plots_at"] == "panel", 10, "1600x900, plots in the panel")
    check(not st["compact"] and st["regions"]["plots"][2] == 0, "1600x900: %s" % st["regions"])
    numbers_clear_of_grabs(s, "1600x900")
    choose_plot_place(s, "beside")
    s.wait(lambda st: st["plots_at"] == "beside", 10, "beside at 1600x900")
    s.xdo("key", "ctrl+q")
    s.finish(0)
    prefs = open(os.path.join(s.config, "granular", "gui.toml")).read()
    check("plots = 'beside'" in prefs or 'plots = "beside"' in prefs, "the choice was not kept: %s" % prefs)


CASES = {
    "brisk_keys": ("teaching", ("--set", "protocol.relaxation=dashpot-fire", "--set", "protocol.step=0.002")),
    "quit_key": ("seed", ()),
    "wm_close": ("seed", ()),
    "refused_scene_on_stderr": ("JUNK.toml", ()),
    "window_destroyed": ("seed", ()),
    "typed_values": ("seed", ("--paused",)),
    "resize": ("teaching", ()),
    "messages_do_not_move_controls": ("seed", ("--paused",)),
    "scene_switch_fits_view": ("teaching", ()),
    "files": ("seed", ()),
    "finished_sweep": ("seed", ("--set", "protocol.nu_start=0.86", "--set", "protocol.nu_end=0.88")),
    "results_table": ("seed", ()),
    "export_frame": ("seed", ()),
    "large_scene_stays_responsive": ("large", ()),
    "picking_across_the_seam": ("periodic", ("--set", "protocol.nu_end=0.86")),
    "poke": ("seed", ("--set", "protocol.nu_start=0.84", "--set", "protocol.nu_end=0.9")),
    "poke_rigid_holds": ("seed", ("--set", "protocol.nu_start=0.84", "--set", "protocol.nu_end=0.88")),
    "poke_loose_yields": ("seed", ("--set", "protocol.nu_start=0.76", "--set", "protocol.nu_end=0.80")),
    "scene_edits_say_what": ("seed", ()),
    "window_size_kept_on_close": ("seed", ()),
    "contact_click_selects": ("seed", ("--set", "protocol.nu_start=0.84", "--set", "protocol.nu_end=0.86")),
    "lesson": ("seed", ("--lesson", "--lesson-pace", "0.3")),
    "lesson_reads_true": ("teaching", ("--lesson", "--lesson-pace", "1")),
    "real_time_factor_held": ("teaching", ()),
    "recording_plays_at_speed": ("teaching", ()),
    "record_again_at_once": ("seed", ()),
    "quit_while_recording": ("seed", ()),
    "destroyed_while_recording": ("seed", ()),
    "plots_follow_the_boundary": ("periodic", ()),
    "find_nu_j": ("teaching", ("--paused",)),
    "ensemble_folder": ("seed", ("--paused",)),
    "mechanics_walls": ("teaching", ("--paused", "--set", "protocol.nu_start=0.85", "--set", "protocol.nu_end=0.86")),
    "mechanics_periodic": ("periodic", ("--set", "protocol.nu_start=0.86", "--set", "protocol.nu_end=0.87")),
    "lesson_rigid_means_g": ("seed", ("--lesson", "--lesson-pace", "0.3")),
    "log_sliders_map_right": ("seed", ("--paused",)),
    "ensemble_window_fits": ("seed", ("--paused",)),
    "messages_in_sight": ("seed", ("--set", "protocol.nu_start=0.86", "--set", "protocol.nu_end=0.87")),
    "results_table_opens_at_top": ("seed", ("--set", "protocol.nu_start=0.76", "--set", "protocol.nu_end=0.88")),
    "typed_junk_said": ("seed", ("--paused",)),
    "refusal_leads_with_key": ("seed", ("--paused", "--set", "time.dt=0.005")),
    "grain_tip_in_drawing": ("seed", ("--set", "protocol.nu_start=0.84", "--set", "protocol.nu_end=0.85")),
    "decompression_points_seen": ("seed", ("--set", "protocol.nu_start=0.80", "--set", "protocol.nu_end=0.88")),
    "plot_labels_read": ("seed", ("--set", "protocol.nu_start=0.80", "--set", "protocol.nu_end=0.90")),
    "controls_stay_when_scrollbar_appears": ("seed", ("--paused",)),
    "scene_saved_in_output_folder": ("seed", ("--paused",)),
    "net_force_has_its_bar": ("seed", ("--set", "protocol.nu_start=0.84", "--set", "protocol.nu_end=0.85")),
    "projector_layout": ("teaching", ()),
}


def main():
    # A timeout's SIGTERM still runs the finally below: no Xvfb is left behind.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    scene, args = CASES[CASE]
    screen = "2560x1600" if CASE == "resize" else "1600x900"
    session = Session()
    try:
        session.start(scene, args, screen=screen, window=(1600, 900))
        globals()["case_" + CASE](session)
        if session.proc.poll() is None:
            session.xdo("key", "ctrl+q")
            session.finish(0)
        print("PASS", CASE)
        return 0
    except Fail as e:
        print("FAIL [%s]: %s" % (CASE, e))
        print("(files in %s)" % session.tmp)
        return 1
    finally:
        session.close()


if __name__ == "__main__":
    sys.exit(main())
