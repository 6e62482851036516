#!/usr/bin/env python3
"""The view in a real browser: headless Chromium driven by Selenium.

    browser_test.py CASE --rprime PATH --sim PATH [--out DIR]

CASE is one of:
  live-sim    rprime-sim --tcp --view, driven by `rprime run --tcp`: the
              canvas draws the world and the robot (page state and the
              pixels of a screenshot), the drawn pose moves between two
              frames as the stream reports them, and the sonar readings
              shown are the stream's.
  live-train  the same against `rprime train --view --realtime`, plus the
              phase, the agent's panel and the chart; saves a screenshot
              (DIR/view.png).
  reconnect   killing rprime-sim shows the "disconnected" banner;
              restarting it on the same port hides it and frames flow again.
  replay      `rprime view DIR` of a short training run: seeking to step N
              draws trajectory.csv row N (pose, heading, sonar).

The stream is read independently by this script (urllib on /events), so
what the page drew is checked against what the server sent for the same
frame (seq). Exits 77 (ctest: skipped) when Chromium, chromedriver,
Selenium or PIL is missing, unless RPRIME_BROWSER_REQUIRED=1 (CI), which
makes that a failure.
"""
import argparse
import csv
import io
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

SKIP = 77
ROBOT_RGB = (0x1F, 0x5F, 0xB4)
BUMP_RGB = (0xE0, 0x00, 0x00)


def fail(msg):
    print(f"browser_test: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def skip(msg):
    if os.environ.get("RPRIME_BROWSER_REQUIRED") == "1":
        fail(f"{msg} (RPRIME_BROWSER_REQUIRED=1: install tools/deps/browser.txt)")
    print(f"browser_test: skipped: {msg}", file=sys.stderr)
    sys.exit(SKIP)


def find_browser():
    try:
        from selenium import webdriver  # noqa: F401
        from PIL import Image  # noqa: F401
    except ImportError as e:
        skip(f"python module missing: {e.name}")
    chrome = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver") or (
        "/usr/bin/chromedriver" if os.path.exists("/usr/bin/chromedriver") else None)
    if not chrome or not driver:
        skip("chromium or chromedriver not installed")
    return chrome, driver


def start_browser(profile):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    chrome, driver = find_browser()
    opts = webdriver.ChromeOptions()
    opts.binary_location = chrome
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--disable-dev-shm-usage", "--window-size=1280,800", "--force-device-scale-factor=1",
              f"--user-data-dir={profile}"):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service(executable_path=driver), options=opts)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Proc:
    """A program whose stdout is collected on a thread."""

    def __init__(self, args):
        self.args = args
        self.lines = []
        self.p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.t = threading.Thread(target=self._read, daemon=True)
        self.t.start()

    def _read(self):
        for line in self.p.stdout:
            self.lines.append(line.rstrip("\n"))

    def wait_for(self, pattern, timeout=30):
        rx = re.compile(pattern)
        end = time.time() + timeout
        while time.time() < end:
            for line in list(self.lines):
                m = rx.search(line)
                if m:
                    return m
            if self.p.poll() is not None and not self.t.is_alive():
                break
            time.sleep(0.05)
        fail(f"{os.path.basename(self.args[0])} never printed /{pattern}/; output:\n" + "\n".join(self.lines))

    def stop(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
            try:
                self.p.wait(10)
            except subprocess.TimeoutExpired:
                self.p.kill()
                self.p.wait()


class Stream:
    """Reads /events on a thread; keeps every frame by seq."""

    def __init__(self, url):
        self.frames = {}
        self.stop = False
        self.t = threading.Thread(target=self._run, args=(url,), daemon=True)
        self.t.start()

    def _run(self, url):
        with urllib.request.urlopen(url + "events", timeout=10) as r:
            data = []
            for raw in r:
                if self.stop:
                    return
                line = raw.decode().rstrip("\n")
                if line.startswith("data: "):
                    data.append(line[6:])
                elif not line and data:
                    f = json.loads("".join(data))
                    data = []
                    if f.get("schema") == "rprime-view/1":
                        self.frames[f["seq"]] = f


def page_state(drv):
    return drv.execute_script("""
        const V = window.rprimeView;
        const cells = [...document.querySelectorAll('[id^="sonar-"]')].map((c) => c.textContent);
        return {ready: !!V.ready, connected: V.connected, drawn: V.drawn, sonar: V.sonarShown, cells,
                seq: V.snapshot ? V.snapshot.seq : null, frames: V.frames, mode: V.mode,
                received: V.received, paused: V.paused,
                banner: getComputedStyle(document.getElementById('banner')).display,
                phase: document.getElementById('phase').textContent,
                state: document.getElementById('state').textContent,
                step: document.getElementById('step').textContent,
                link_state: document.getElementById('link-state').textContent,
                link_client: document.getElementById('link-client').textContent,
                link_sips: document.getElementById('link-sips').textContent,
                trail: V.trail.length};""")


def wait_until(drv, what, cond, timeout=30):
    end = time.time() + timeout
    st = None
    while time.time() < end:
        st = page_state(drv)
        if cond(st):
            return st
        time.sleep(0.1)
    fail(f"timed out waiting for {what}; page state: {json.dumps(st)[:1500]}")


def screenshot(drv):
    from PIL import Image
    return Image.open(io.BytesIO(drv.get_screenshot_as_png())).convert("RGB")


def at(img, x, y):
    return img.getpixel((int(round(x)), int(round(y))))


def close(rgb, ref, tol=60):
    return sum(abs(a - b) for a, b in zip(rgb, ref)) <= tol


class Frozen:
    """The live picture paused (the page's pause button) for a frame-consistent
    check: the page state read inside is the frame the screenshot shows.
    Checks on entry that the pause holds: frames keep arriving, none drawn."""

    def __init__(self, drv):
        self.drv = drv

    def __enter__(self):
        self.drv.find_element("id", "live-pause").click()
        # Two animation frames: the canvas of the drawn frame is on screen.
        self.drv.execute_async_script(
            "const done = arguments[0]; requestAnimationFrame(() => requestAnimationFrame(() => done()));")
        st = page_state(self.drv)
        if not st["paused"] or self.drv.find_element("id", "live-pause").text != "resume":
            fail(f"the pause button did not pause the view: {st}")
        return st

    def __exit__(self, *exc):
        self.drv.find_element("id", "live-pause").click()
        if page_state(self.drv)["paused"]:
            fail("resume did not resume the view")
        return False


def check_world_and_robot(drv):
    """On a paused frame: the robot's disc is where the page says, in the
    robot's colour; a wall is drawn; pixels beside the robot are not the
    robot's colour. While paused, the drawn frame stays and frames keep
    coming; resuming draws a newer one."""
    with Frozen(drv) as st:
        img = screenshot(drv)
        d = st["drawn"]
        rgb = at(img, d["px"], d["py"])
        if not (close(rgb, ROBOT_RGB) or close(rgb, BUMP_RGB)):
            fail(f"no robot at its drawn position ({d['px']:.0f}, {d['py']:.0f}) of frame {d['seq']}: pixel {rgb}")
        # A wall: the middle of the world's longest segment is dark.
        mid = drv.execute_script("""
            const s = [...window.rprimeView.world.segments].sort((a, b) =>
                Math.hypot(b[2]-b[0], b[3]-b[1]) - Math.hypot(a[2]-a[0], a[3]-a[1]))[0];
            return window.rprimeView.project((s[0]+s[2])/2, (s[1]+s[3])/2);""")
        wall = at(img, mid["x"], mid["y"])
        if sum(wall) > 3 * 110:
            fail(f"no wall drawn at the middle of the longest segment ({mid['x']:.0f}, {mid['y']:.0f}): pixel {wall}")
        # Pixels away from the robot are not robot-coloured: the check means something.
        off = at(img, d["px"] + d["radius_px"] + 30, d["py"])
        if close(off, ROBOT_RGB, 20):
            fail(f"robot colour 30 px beside the robot too: {off}")
        # The pause holds while the stream flows.
        received = st["received"]
        end = time.time() + 10
        while page_state(drv)["received"] < received + 3 and time.time() < end:
            time.sleep(0.05)
        held = page_state(drv)
        if held["received"] < received + 3:
            fail(f"no frames arrived while paused: {held}")
        if held["drawn"]["seq"] != d["seq"] or held["frames"] != st["frames"]:
            fail(f"a frame was drawn while paused: frame {d['seq']} then {held['drawn']['seq']}")
    wait_until(drv, "a newer frame after resuming", lambda s: s["drawn"]["seq"] > d["seq"], 10)
    return st


def matched(drv, stream, timeout=10):
    """A page state whose drawn frame the independent stream also received."""
    end = time.time() + timeout
    while time.time() < end:
        st = page_state(drv)
        d = st["drawn"]
        if d and d["seq"] in stream.frames:
            return st, stream.frames[d["seq"]]
        time.sleep(0.05)
    fail("the page never drew a frame this script's stream also received")


def check_frame(st, f):
    d = st["drawn"]
    r = f["robot"]
    for k in ("x_mm", "y_mm", "theta_deg"):
        if abs(d[k] - r[k]) > 0.05:
            fail(f"drawn {k} {d[k]} but the stream's frame {f['seq']} says {r[k]}")
    ranges = f["sonar"]["range_mm"]
    if st["cells"] != [str(v) for v in ranges]:
        fail(f"sonar shown {st['cells']} but frame {f['seq']} says {ranges}")


def check_moves(drv, stream, min_mm=20.0):
    st1, f1 = matched(drv, stream)
    check_frame(st1, f1)
    end = time.time() + 20
    while time.time() < end:
        time.sleep(0.5)
        st2, f2 = matched(drv, stream)
        check_frame(st2, f2)
        a, b = st1["drawn"], st2["drawn"]
        if f2["seq"] > f1["seq"] and (math_dist(a, b) >= min_mm or abs(a["theta_deg"] - b["theta_deg"]) >= 5):
            return st2
    fail(f"the drawn robot did not move: {st1['drawn']} then {st2['drawn']}")


def math_dist(a, b):
    return ((a["x_mm"] - b["x_mm"]) ** 2 + (a["y_mm"] - b["y_mm"]) ** 2) ** 0.5


def url_of(proc, pattern):
    return proc.wait_for(pattern).group(1)


def case_live_sim(args, work):
    sim = Proc([args.sim, "--tcp", "0", "--view", "0", "--world", "corridor", "--seed", "3"])
    run = None
    drv = None
    try:
        tcp = sim.wait_for(r"listening on 127\.0\.0\.1:(\d+)").group(1)
        url = url_of(sim, r"view (http://\S+/)")
        run = Proc([args.rprime, "run", "--tcp", f"127.0.0.1:{tcp}", "--steps", "100000"])
        stream = Stream(url)
        drv = start_browser(os.path.join(work, "profile"))
        drv.get(url)
        wait_until(drv, "the first frame", lambda s: s["connected"] and s["drawn"] is not None)
        st = check_world_and_robot(drv)
        if st["banner"] != "none":
            fail("the disconnected banner shows while connected")
        # The link panel names the connected client (rprime run's own socket).
        st = wait_until(drv, "the link panel to show the client", lambda s: s["link_state"] == "open"
                        and re.match(r"^tcp 127\.0\.0\.1:\d+$", s["link_client"] or "")
                        and re.match(r"^\d+\.\d$", s["link_sips"]) and float(s["link_sips"]) > 0)
        sips = float(st["link_sips"])
        if not 5 <= sips <= 15:
            fail(f"the link panel shows {sips} SIPs/s; rprime-sim sends 10")
        check_moves(drv, stream)
        print("live-sim: world, robot, motion and sonar match the stream")
    finally:
        if drv:
            drv.quit()
        if run:
            run.stop()
        sim.stop()


def case_live_train(args, work):
    out = os.path.join(work, "train")
    train = Proc([args.rprime, "train", "--view", "0", "--realtime", "10", "--teacher-steps", "300",
                  "--steps", "100000", "--out", out, "--no-plot", "--world", "corridor"])
    drv = None
    try:
        url = url_of(train, r"view: (http://\S+/)")
        stream = Stream(url)
        drv = start_browser(os.path.join(work, "profile"))
        drv.get(url)
        st = wait_until(drv, "the first frame", lambda s: s["connected"] and s["drawn"] is not None)
        if st["phase"] not in ("teacher", "learn"):
            fail(f"phase shown: {st['phase']!r}")
        check_world_and_robot(drv)
        st = check_moves(drv, stream)
        if not re.match(r"^(L=\w+ F=\w+ R=\w+|bump)$", st["state"]):
            fail(f"the encoded state shown is {st['state']!r}")
        steps = [int(page_state(drv)["step"])]
        time.sleep(1.0)
        steps.append(int(page_state(drv)["step"]))
        # --realtime 10: 100 steps/s; allow a loaded machine a wide margin.
        if not 20 <= steps[1] - steps[0] <= 200:
            fail(f"--realtime 10 should run ~100 steps/s, the page shows {steps}")
        if args.out:
            os.makedirs(args.out, exist_ok=True)
            drv.save_screenshot(os.path.join(args.out, "view.png"))
        print(f"live-train: phase {st['phase']}, state {st['state']}, steps/s {steps[1] - steps[0]}")
    finally:
        if drv:
            drv.quit()
        train.stop()


def case_reconnect(args, work):
    port = free_port()
    cmd = [args.sim, "--tcp", "0", "--view", str(port), "--world", "corridor"]
    sim = Proc(cmd)
    drv = None
    try:
        url = url_of(sim, r"view (http://\S+/)")
        drv = start_browser(os.path.join(work, "profile"))
        drv.get(url)
        wait_until(drv, "the first frame", lambda s: s["connected"] and s["drawn"] is not None)
        sim.stop()
        wait_until(drv, "the disconnected banner", lambda s: s["banner"] != "none" and not s["connected"], 15)
        sim = Proc(cmd)
        sim.wait_for(r"view (http://\S+/)")
        before = page_state(drv)["frames"]
        wait_until(drv, "the reconnection", lambda s: s["banner"] == "none" and s["connected"]
                   and s["frames"] > before + 3, 20)
        print("reconnect: banner shown while down, hidden and frames flowing after the restart")
    finally:
        if drv:
            drv.quit()
        sim.stop()


def case_replay(args, work):
    out = os.path.join(work, "run")
    r = subprocess.run([args.rprime, "train", "--teacher-steps", "100", "--steps", "300", "--out", out,
                        "--no-plot", "--seed", "5"], capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"rprime train failed: {r.stdout}{r.stderr}")
    with open(os.path.join(out, "trajectory.csv")) as f:
        rows = list(csv.DictReader(f))
    if len(rows) != 400 or "theta_deg" not in rows[0] or "r6" not in rows[0]:
        fail(f"trajectory.csv: {len(rows)} rows, columns {list(rows[0])}")
    view = Proc([args.rprime, "view", out, "--view", "0"])
    drv = None
    try:
        url = url_of(view, r"at (http://\S+/)")
        drv = start_browser(os.path.join(work, "profile"))
        drv.get(url)
        wait_until(drv, "the replay to load", lambda s: s["ready"] and s["mode"] == "replay" and s["drawn"])
        for n in (250, 37):
            drv.execute_script("""
                const s = document.getElementById('seek');
                s.value = String(arguments[0]);
                s.dispatchEvent(new Event('input'));""", n)
            st = page_state(drv)
            d, row = st["drawn"], rows[n]
            if d["row"] != n:
                fail(f"seeked to {n}, drew row {d['row']}")
            for k in ("x_mm", "y_mm", "theta_deg"):
                if abs(d[k] - float(row[k])) > 0.01:
                    fail(f"row {n}: drawn {k} {d[k]}, trajectory.csv says {row[k]}")
            if st["step"] != row["step"]:
                fail(f"row {n}: step shown {st['step']}, trajectory.csv says {row['step']}")
            if st["cells"] != [row[f"r{i}"] for i in range(7)]:
                fail(f"row {n}: sonar shown {st['cells']}, trajectory.csv says {[row[f'r{i}'] for i in range(7)]}")
            rgb = at(screenshot(drv), d["px"], d["py"])
            if not (close(rgb, ROBOT_RGB) or close(rgb, BUMP_RGB)):
                fail(f"row {n}: no robot drawn at ({d['px']:.0f}, {d['py']:.0f}): pixel {rgb}")
        # Play advances the slider.
        drv.find_element("id", "play").click()
        time.sleep(1.0)
        moved = page_state(drv)["drawn"]["row"]
        if moved <= 37:
            fail(f"play did not advance the replay (row {moved})")
        print("replay: rows 250 and 37 drawn as trajectory.csv says; play advances")
    finally:
        if drv:
            drv.quit()
        view.stop()


CASES = {"live-sim": case_live_sim, "live-train": case_live_train, "reconnect": case_reconnect,
         "replay": case_replay}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--rprime", required=True)
    ap.add_argument("--sim", required=True)
    ap.add_argument("--out", help="live-train: save the screenshot here (view.png)")
    args = ap.parse_args()
    find_browser()
    work = tempfile.mkdtemp(prefix="rprime-browser-")
    try:
        CASES[args.case](args, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
