"""Starts the real trackd with its live map (the `web:` section) on a replay of the bundled
demo capture, for test_web_http.py and test_web_browser.py."""
import os
import re
import subprocess
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("TRK_BUILD_DIR", REPO / "build"))
DEMO = REPO / "examples" / "demo"
TRACKD = BUILD / "daemon/trackd/trackd"
TRACK_SITE = BUILD / "daemon/track-site/track-site"

ENTITIES = """entities:
  - id: alice
    tags: [{id: 0x11f4, body: chest}]
  - id: bob
    tags:
      - {id: 0x2201, body: chest}
      - {id: 0x2202, body: back}
      - {id: 0x2203, body: left_wrist}
  - id: carol
    tags: [{id: 0x3301, body: hand}]
tracker: {body_model: table, rss_span: 20}
"""


def need_build():
    for p in (TRACKD, TRACK_SITE):
        if not p.exists():
            pytest.fail(f"{p} is missing: build the project first (make build)")


def compile_site(tmp: Path) -> Path:
    need_build()
    site = tmp / "office.site"
    if not site.exists():
        subprocess.run([str(TRACK_SITE), "compile", str(REPO / "examples/office/office.json"), "-o", str(site)],
                       check=True, capture_output=True)
    return site


class Trackd:
    """trackd replaying the demo capture at @speed with web: {port: 0, ...}; the port is read
    from its log line "web: live map on http://127.0.0.1:PORT/"."""

    def __init__(self, tmp: Path, speed="2", token=None, client_buf=None, extra=""):
        site = compile_site(tmp)
        web = ["web:", "  enable: true", "  port: 0"]
        if token:
            web.append(f"  token: {token}")
        if client_buf:
            web.append(f"  client_buf: {client_buf}")
        cfg = tmp / "trackd.yaml"
        cfg.write_text(f"site: {site}\nsources:\n  - name: replay\n    type: replay\n"
                       f"    path: {DEMO / 'office-demo.trkcap'}\n    speed: {speed}\n"
                       f"{ENTITIES}output:\n  stdout: false\n{extra}" + "\n".join(web) + "\n")
        self.log_path = tmp / "trackd.log"
        self.log = open(self.log_path, "w+")
        self.proc = subprocess.Popen([str(TRACKD), "-c", str(cfg), "-l", "info"], stdout=subprocess.DEVNULL,
                                     stderr=self.log, text=True)
        self.port = self._port()
        self.base = f"http://127.0.0.1:{self.port}"

    def _port(self) -> int:
        end = time.monotonic() + 20
        while time.monotonic() < end:
            m = re.search(r"web: live map on http://127\.0\.0\.1:(\d+)/", self.log_path.read_text())
            if m:
                return int(m.group(1))
            if self.proc.poll() is not None:
                pytest.fail(f"trackd exited ({self.proc.returncode}): {self.log_path.read_text()}")
            time.sleep(0.05)
        pytest.fail("trackd did not log its live map port within 20 s")

    def wait(self, timeout=60) -> int:
        return self.proc.wait(timeout=timeout)

    def text(self) -> str:
        return self.log_path.read_text()

    def stop(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
