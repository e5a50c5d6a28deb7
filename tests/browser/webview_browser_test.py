#!/usr/bin/python3
"""The web view in a real browser (docs/webview.md): headless Chromium, driven by Selenium,
opens teleop-monitor --http's page while a short real pipeline runs (hand-sim, hand-server,
mapper, glove, arm-server, tracker), waits until the page's displayed sample count changes,
checks displayed values against /snapshot, and saves a screenshot.

The arm in 3-D: the WebGL canvas exists and really drew (pixels read back from it), and the
page's own forward kinematics (JavaScript, from /model and the joints) puts the flange
within 1 mm of the ee_pose the arm server computed (C++) for the same state, as /snapshot
serves it. The latency histogram and the status timeline hold data and change.

  webview_browser_test.py BIN_DIR SCREENSHOT.png

Exits 0 when every check holds, 1 when one fails, 77 (ctest: skipped, never passed) when
Chromium, its driver or python3-selenium is missing.
"""
import fcntl
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

SKIP = 77
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
DRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"


def skip(why):
    print(f"SKIPPED: {why}")
    sys.exit(SKIP)


def fail(why):
    print(f"FAILED: {why}")
    sys.exit(1)


def test_domain():
    """A DDS domain no other test holds: the flock scheme of tests/integration/support."""
    folder = "/tmp/teleop-dds-test-domains"
    os.makedirs(folder, exist_ok=True)
    for n in range(100):
        domain = 1 + (os.getpid() + n) % 100
        fd = os.open(f"{folder}/{domain}.lock", os.O_RDWR | os.O_CREAT, 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return domain, fd
        except OSError:
            os.close(fd)
    fail("no free DDS test domain in 1..100")


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    bin_dir, screenshot = sys.argv[1], sys.argv[2]
    if not (os.access(CHROMIUM, os.X_OK) and os.access(DRIVER, os.X_OK)):
        skip("chromium or chromium-driver is not installed (deploy/setup.sh installs them)")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
        from selenium.webdriver.common.by import By
        from selenium.common.exceptions import TimeoutException
    except ImportError:
        skip("python3-selenium is not installed (deploy/setup.sh installs it)")

    domain, lock = test_domain()
    # A second domain: a TX90 arm server (standard DH) and a monitor told so, for the page's
    # kinematics in the other convention.
    domain2, lock2 = test_domain()
    tx90 = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "config", "arm",
                        "tx90.yaml")
    work = tempfile.mkdtemp(prefix="teleop-webview-browser-")
    procs = []

    def start(name, *args, on=None, log=None):
        err = open(os.path.join(work, (log or name) + ".err"), "w")
        p = subprocess.Popen([os.path.join(bin_dir, name), "--domain", str(on or domain), *args],
                             stdout=subprocess.DEVNULL, stderr=err)
        procs.append(p)
        return p

    def logged_port(log):
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            m = re.search(r"web view on http://127\.0\.0\.1:(\d+)/",
                          open(os.path.join(work, log + ".err")).read())
            if m:
                return int(m.group(1))
            time.sleep(0.05)
        fail(f"{log} never logged its web view's port")

    driver = None
    try:
        for name in ("teleop-hand-sim", "teleop-hand-server", "teleop-arm-server", "teleop-mapper"):
            start(name)
        start("teleop-monitor", "--http", "0")
        start("teleop-arm-server", "--config", tx90, on=domain2, log="tx90-arm-server")
        start("teleop-monitor", "--http", "0", "--arm-model", tx90, on=domain2, log="tx90-monitor")
        url = f"http://127.0.0.1:{logged_port('teleop-monitor')}"
        url2 = f"http://127.0.0.1:{logged_port('tx90-monitor')}"
        # Until the test stops them: a run on a loaded machine outlasts any fixed duration,
        # and the histogram's check needs samples to keep coming.
        start("teleop-glove", "--rate", "100", "--duration", "0")
        start("teleop-tracker", "--rate", "100", "--duration", "0")

        def snapshot(base=None, path="/snapshot"):
            with urllib.request.urlopen((base or url) + path, timeout=5) as r:
                return json.load(r)

        # Wait for the pipeline (the hand OK) before the browser starts.
        deadline = time.monotonic() + 15
        while snapshot()["servers"]["hand"]["status"] != "OK":
            if time.monotonic() > deadline:
                fail(f"the hand never reached OK: {snapshot()['servers']}")
            time.sleep(0.1)

        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        # WebGL without a GPU: SwiftShader, Chromium's software renderer.
        for flag in ("--headless", "--no-sandbox", "--use-angle=swiftshader",
                     "--enable-unsafe-swiftshader", "--disable-quic",
                     "--no-first-run", "--disable-background-networking",
                     "--disable-component-update", "--disable-sync",
                     "--disable-dev-shm-usage", "--window-size=1280,1900",
                     f"--user-data-dir={os.path.join(work, 'chromium-profile')}"):
            options.add_argument(flag)
        # Not waiting for the load in get(): on a loaded machine three.js takes seconds to
        # parse, past chromedriver's own timeout; the waits below wait for what they need.
        options.page_load_strategy = "none"
        driver = webdriver.Chrome(service=Service(DRIVER), options=options)
        driver.set_page_load_timeout(60)
        driver.set_script_timeout(30)
        driver.get(url + "/")

        def text(element_id):
            els = driver.find_elements(By.ID, element_id)
            return els[0].text if els else ""

        def wait_for(pred, seconds, what):
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                v = pred()
                if v:
                    return v
                time.sleep(0.1)
            fail(f"timed out waiting for {what}")

        first = wait_for(lambda: text("samples-teleop-hand-state").isdigit() and
                         text("samples-teleop-hand-state"), 40, "the hand state's sample count")
        second = wait_for(lambda: text("samples-teleop-hand-state") != first and
                          text("samples-teleop-hand-state"), 30, "the sample count to change")
        if int(second) <= int(first):
            fail(f"the displayed hand-state samples went from {first} to {second}")
        # Displayed values against the server's snapshot.
        s = snapshot()
        hand = wait_for(lambda: text("hand-status") == s["servers"]["hand"]["status"] and
                        text("hand-status"), 30, f"hand status {s['servers']['hand']['status']}")
        cls = driver.find_element(By.ID, "hand-status").get_attribute("class")
        if hand == "OK" and "ok" not in cls.split():
            fail(f"hand status OK shown without its colour (class '{cls}')")
        if text("domain") != str(s["domain"]):
            fail(f"page shows domain {text('domain')}, snapshot {s['domain']}")
        if text("arm-status") not in ("TRACKING", "HOLDING", "NO_COMMAND", "STALE_COMMAND"):
            fail(f"arm status shown: '{text('arm-status')}'")
        shown = int(text("samples-teleop-glove"))
        now = int(next(t["samples"] for t in snapshot()["topics"] if t["topic"] == "teleop/glove"))
        if not 0 < shown <= now:
            fail(f"page shows {shown} glove samples, the snapshot after it {now}")
        if len(driver.find_elements(By.CSS_SELECTOR, "#joints canvas")) != 13:
            fail("not 13 joint charts")
        conn = text("conn")
        if conn != "live":
            fail(f"the page's connection says '{conn}'")

        # The arm in 3-D: a WebGL canvas that drew the arm (not only the background).
        wait_for(lambda: driver.execute_script("return window.teleopView.frames()") > 5, 60,
                 "the 3-D view's first frames")
        webgl = driver.execute_script(
            "const c = document.getElementById('arm3d-canvas');"
            "return !!c && !!(c.getContext('webgl') || c.getContext('webgl2'));")
        if not webgl:
            fail("no WebGL canvas for the arm")
        px = driver.execute_script("return window.teleopView.drawnPixels()")
        if not px or px["drawn"] < 0.01 * px["width"] * px["height"] or px["colours"] < 8:
            fail(f"the 3-D view drew nothing but its background: {px}")
        model = driver.execute_script("return window.teleopView.model")
        if model["name"] != "fr3" or model["dof"] != 7:
            fail(f"the page's arm model: {model}")

        # Its forward kinematics against the arm server's, for the same states. The test polls
        # /snapshot (the latest of the snapshots /events pushes) and keeps every arm state it saw;
        # the page's record of the snapshots it drew is read beside it. On a loaded machine the
        # page may lag the server by seconds (the stream's bytes wait in the socket), so states
        # are matched whenever the page gets to them, not within a fixed delay of the fetch.
        seen = {}       # stamp_ns -> the arm state of a /snapshot
        found = {}      # stamp_ns -> (the page's fk_position, the arm server's ee_pose)
        lag = []        # newest /snapshot stamp minus the page's newest, s
        end = time.monotonic() + 60
        next_page = 0.0
        while len(found) < 8 and time.monotonic() < end:
            arm = snapshot()["arm"]
            if "ee_pose" in arm:
                seen.setdefault(int(arm["stamp_ns"]), arm)
            if time.monotonic() >= next_page:
                next_page = time.monotonic() + 0.5
                history = driver.execute_script("return window.teleopView.armHistory")
                if history and seen:
                    lag.append((max(seen) - history[-1]["stamp_ns"]) * 1e-9)
                for h in history:
                    # stamp_ns is beyond 2^53 in JavaScript: the nearest stamp, and the joints.
                    stamp = min(seen, key=lambda k: abs(k - h["stamp_ns"]), default=None)
                    if stamp is None or abs(stamp - h["stamp_ns"]) >= 2000 or stamp in found:
                        continue
                    if h["joints"] == seen[stamp]["joints"]:
                        found[stamp] = (h["fk_position"], seen[stamp]["ee_pose"]["position"])
            time.sleep(0.1)
        matched = len(found)
        positions = [e for _, e in found.values()]
        worst = max((max(abs(a - b) for a, b in zip(fk, e)) for fk, e in found.values()),
                    default=0.0)
        print(f"arm states matched: {matched} of {len(seen)} fetched; the page's lag behind "
              f"/snapshot: {max(lag, default=0):.2f} s at most", flush=True)
        if matched < 5:
            fail(f"only {matched} arm states found both in /snapshot ({len(seen)} fetched) and "
                 f"on the page (lag up to {max(lag, default=0):.2f} s)")
        if worst > 1e-3:
            fail(f"the page's forward kinematics is {worst * 1e3:.3f} mm from the arm server's ee_pose")
        spread = max(max(p[i] for p in positions) - min(p[i] for p in positions) for i in range(3))

        # The other convention: the TX90's model from the second monitor, its held pose's
        # joints and ee_pose from that arm server; the page's kinematics on them.
        model2 = snapshot(url2, "/model")
        deadline = time.monotonic() + 15
        while "ee_pose" not in (s2 := snapshot(url2))["arm"]:
            if time.monotonic() > deadline:
                fail(f"the TX90 arm server published no state: {s2['arm']}")
            time.sleep(0.2)
        m = driver.execute_script("return Arm3d.forward(arguments[0], arguments[1]).flange",
                                  model2, s2["arm"]["joints"])
        w, x, y, z = s2["arm"]["ee_pose"]["orientation"]
        rot = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
               [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
               [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
        tx90_mm = 1e3 * max(abs(m[4 * i + 3] - s2["arm"]["ee_pose"]["position"][i]) for i in range(3))
        tx90_rot = max(abs(m[4 * i + j] - rot[i][j]) for i in range(3) for j in range(3))
        if model2["convention"] != "standard" or tx90_mm > 1.0 or tx90_rot > 1e-6:
            fail(f"TX90 ({model2['convention']} DH): the page's flange is {tx90_mm:.6f} mm and "
                 f"{tx90_rot:.2g} (rotation matrix) from the arm server's ee_pose")
        # The comparison can fail: a forearm 1 cm longer in the model moves the flange by cm.
        wrong = json.loads(json.dumps(model2))
        wrong["joints"][3]["d_m"] += 0.01
        mw = driver.execute_script("return Arm3d.forward(arguments[0], arguments[1]).flange",
                                   wrong, s2["arm"]["joints"])
        wrong_mm = 1e3 * max(abs(mw[4 * i + 3] - s2["arm"]["ee_pose"]["position"][i])
                             for i in range(3))
        if wrong_mm < 5.0:
            fail(f"a wrong model's flange is only {wrong_mm:.3f} mm from ee_pose")

        # The latency histogram and the status timeline: data, and it changes.
        def hist_total():
            h = driver.execute_script("return window.teleopView.histogram")
            return sum(h["topics"]["teleop/hand/state"]) if h else 0
        def timeline():
            t = driver.execute_script("return window.teleopView.timeline")
            return t if t and t["hand"] else None
        h1, t1 = hist_total(), timeline()
        if not h1 or t1 is None:
            fail(f"the histogram ({h1}) or the timeline ({t1}) holds no data")
        # The page redraws when its budget allows (a fifth of its time): wait for the next.
        wait_for(lambda: hist_total() > h1 and timeline() != t1, 30,
                 "the histogram and the timeline to change")
        h2, t2 = hist_total(), timeline()
        if not h2 > h1:
            fail(f"the histogram did not change: {h1} -> {h2} hand-state samples")
        # It moves: every stretch lies further back (or, if the status flapped past the
        # timeline's 240 stretches, the oldest were dropped), and the newest ends now.
        if t2 is None or t2 == t1 or not t2["hand"][-1]["to_s"] > -1.0:
            fail(f"the timeline did not move: {t1} -> {t2}")
        moved = t1["hand"][0]["from_s"] - t2["hand"][0]["from_s"]
        if not t2["arm"]:
            fail("no arm timeline")
        # It ends in the hand's status now (the page draws 5 times a second and a loaded
        # machine flaps between OK and STALE_COMMAND: the same within a few tries).
        wait_for(lambda: timeline()["hand"][-1]["status"] == snapshot()["servers"]["hand"]["status"],
                 30, "the timeline to end in the hand's status of /snapshot")

        time.sleep(2)  # a few seconds of history in the charts for the picture
        errors = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        if errors:
            fail(f"the page logged errors: {errors}")
        # The picture is for people, not a check: on a loaded machine the software renderer
        # missed chromedriver's 10 s for one (seen in CI runs, after every check above had
        # passed), so one try, and a note when it does not come.
        try:
            if not driver.save_screenshot(screenshot):
                print("no screenshot: chromedriver saved none", file=sys.stderr)
        except TimeoutException as e:
            print(f"no screenshot: the renderer did not answer: {e.msg}", file=sys.stderr)
        shown_n, skipped_n = driver.execute_script(
            "return [window.teleopView.snapshots, window.teleopView.skipped]")
        print(f"snapshots shown {shown_n}, skipped while the page was busy {skipped_n}")
        print(f"hand-state samples shown {first} -> {second}, hand {hand}, arm "
              f"{text('arm-status')}; 3-D view: {px['drawn']} of {px['width']}x{px['height']} "
              f"pixels drawn, {px['colours']} colours; forward kinematics vs ee_pose: "
              f"{matched} states, worst {worst * 1e3:.3g} mm, the flange moved over "
              f"{spread * 1e3:.1f} mm; TX90 held pose {tx90_mm:.3g} mm, rotation {tx90_rot:.1g} (a 1 cm longer forearm: "
              f"{wrong_mm:.1f} mm); histogram {h1} -> {h2} hand-state samples, timeline "
              f"{len(t1['hand'])} -> {len(t2['hand'])} hand stretches, the first moved back "
              f"{moved:.1f} s; screenshot {screenshot}")
        print("1 passed, 0 failed")
        return 0
    finally:
        if driver is not None:
            driver.quit()
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(5)
            except subprocess.TimeoutExpired:
                p.kill()
        os.close(lock)
        os.close(lock2)
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
