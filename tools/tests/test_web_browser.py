"""The live map in a real browser: headless Chromium (Debian's `chromium`, installed by
scripts/bootstrap.sh) opens the page that the real trackd serves while it replays the demo
capture at twice real speed, waits until the people have moved, checks the page's state
(entity markers present and moving, the canvas drawn, no console error) and saves a
screenshot as <build>/web-test/live-map.png.

Chromium is driven over the DevTools protocol on a pipe (--remote-debugging-pipe: JSON
messages separated by NUL on descriptors 3 and 4), so no WebSocket library is needed."""
import base64
import json
import os
import shutil
import subprocess
import time

import pytest

from _trackd_web import BUILD, Trackd

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if CHROMIUM is None:
    pytest.skip("chromium is not installed (scripts/bootstrap.sh installs it)", allow_module_level=True)

TOKEN = "map-test"


class Browser:
    """One headless Chromium with one page, spoken to over the DevTools pipe."""

    def __init__(self, profile):
        to_chrome_r, self._w = os.pipe()
        self._r, from_chrome_w = os.pipe()

        def fds():  # the browser reads commands on 3 and writes replies on 4
            a, b = os.dup(to_chrome_r), os.dup(from_chrome_w)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless=new", "--remote-debugging-pipe", "--no-sandbox", "--disable-gpu",
             "--no-first-run", "--disable-extensions", "--window-size=1400,800", f"--user-data-dir={profile}",
             "about:blank"],
            preexec_fn=fds, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, close_fds=False)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._id = 0
        self.events = []
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Runtime.enable", "Log.enable", "Page.enable"):
            self.call(domain, session=True)

    def _recv(self, timeout=30):
        end = time.monotonic() + timeout
        while b"\0" not in self._buf:
            if time.monotonic() > end:
                raise TimeoutError("no reply from chromium")
            chunk = os.read(self._r, 65536)
            if not chunk:
                raise EOFError("chromium closed the pipe")
            self._buf += chunk
        msg, self._buf = self._buf.split(b"\0", 1)
        return json.loads(msg)

    def call(self, method, session=False, **params):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params}
        if session:
            msg["sessionId"] = self.session
        os.write(self._w, json.dumps(msg).encode() + b"\0")
        while True:
            m = self._recv()
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def eval(self, expr):
        r = self.call("Runtime.evaluate", session=True, expression=expr, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"{expr}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def errors(self):
        """Console errors, uncaught exceptions and browser log errors seen so far."""
        out = []
        for m in self.events:
            p = m.get("params", {})
            if m.get("method") == "Runtime.exceptionThrown":
                out.append(p["exceptionDetails"].get("text", "exception"))
            elif m.get("method") == "Runtime.consoleAPICalled" and p.get("type") == "error":
                out.append(" ".join(str(a.get("value", a.get("description"))) for a in p.get("args", [])))
            elif m.get("method") == "Log.entryAdded" and p["entry"]["level"] == "error":
                out.append(p["entry"]["text"])
        return out

    def close(self):
        try:
            self.call("Browser.close")
        except (OSError, EOFError, TimeoutError, RuntimeError):
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._r)
        os.close(self._w)


def test_live_map_in_headless_chromium(tmp_path):
    trackd = Trackd(tmp_path, speed="2", token=TOKEN)
    browser = Browser(tmp_path / "profile")
    try:
        browser.call("Page.navigate", session=True, url=f"{trackd.base}/?token={TOKEN}")
        state = lambda: browser.eval("window.trkState ? window.trkState() : null")  # noqa: E731

        def wait_for(cond, what, timeout=40):
            end = time.monotonic() + timeout
            while time.monotonic() < end:
                s = state()
                if s and cond(s):
                    return s
                time.sleep(0.25)
            pytest.fail(f"page never showed {what}: {state()} (errors: {browser.errors()})")

        first = wait_for(lambda s: s["connected"] and len(s["entities"]) == 3, "three people connected")
        # Six more seconds of capture (3 s at 2x): everyone should have walked on.
        # The smoothed path follows about 9 s of capture behind.
        later = wait_for(lambda s: all(e["n"] >= first["entities"][k]["n"] + 6 and e["sm"] >= 3
                                       for k, e in s["entities"].items()), "new positions for everyone")
        moved = {k for k, e in later["entities"].items()
                 if abs(e["last"]["x"] - first["entities"][k]["last"]["x"]) + abs(e["last"]["y"] - first["entities"][k]["last"]["y"]) > 0.5}
        assert moved, (first, later)
        assert later["aps_heard"] >= 10
        # The DOM mirrors it: one list item per person with its position, the body's counters.
        dom = browser.eval("""(() => ({
            items: [...document.querySelectorAll('#entities li')].map(li => [li.dataset.entity, +li.dataset.x, +li.dataset.y]),
            body: {...document.body.dataset},
            conn: document.getElementById('conn').textContent,
            site: document.getElementById('site-name').textContent,
            aps: document.querySelectorAll('#aps li').length,
            okAps: document.querySelectorAll('#aps li.ok').length}))()""")
        assert sorted(i[0] for i in dom["items"]) == ["alice", "bob", "carol"]
        assert all(0 <= x <= 100 and 0 <= y <= 30 for _, x, y in dom["items"]), dom
        assert dom["body"]["connected"] == "1" and int(dom["body"]["positions"]) > 0 and dom["conn"] == "live"
        assert dom["site"] == "office" and dom["aps"] == 57 and dom["okAps"] >= 10
        # The canvas was drawn: it holds more than its background colour.
        colours = browser.eval("""(() => { const c = document.getElementById('map');
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data; const seen = new Set();
            for (let i = 0; i < d.length; i += 4 * 97) seen.add(d[i] << 16 | d[i + 1] << 8 | d[i + 2]);
            return seen.size; })()""")
        assert colours > 5
        assert browser.errors() == [] and dom["body"]["errors"] == "0"
        shot = base64.b64decode(browser.call("Page.captureScreenshot", session=True, format="png")["data"])
        out = BUILD / "web-test"
        out.mkdir(parents=True, exist_ok=True)
        (out / "live-map.png").write_bytes(shot)
        assert shot[:8] == b"\x89PNG\r\n\x1a\n" and len(shot) > 10000
    finally:
        browser.close()
        trackd.stop()
