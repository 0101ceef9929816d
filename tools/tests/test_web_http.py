"""The live map's HTTP side without a browser: the real trackd on a paced replay of the demo
capture (docs/trackd.md, "Live map"): the access token, /site.json, the SSE stream's
POSITION events, and a stalled client that must not hold the daemon up (its drops counted)."""
import json
import re
import socket
import threading
import urllib.error
import urllib.request

import pytest

from _trackd_web import Trackd

TOKEN = "s3cret-Token_1"


def get(url, headers=None):
    req = urllib.request.Request(url, headers=headers or {})
    try:
        with urllib.request.urlopen(req, timeout=10) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def sse_events(url, stop, timeout=30):
    """Yields the decoded JSON of each `data:` event until stop(event) is true."""
    with urllib.request.urlopen(url, timeout=timeout) as r:
        assert r.headers["Content-Type"].startswith("text/event-stream")
        for raw in r:
            line = raw.decode().rstrip("\n")
            if line.startswith("data: "):
                ev = json.loads(line[6:])
                yield ev
                if stop(ev):
                    return


@pytest.fixture()
def trackd(tmp_path):
    t = Trackd(tmp_path, speed="2", token=TOKEN)
    yield t
    t.stop()


def test_token_is_required_and_accepted(trackd):
    base = trackd.base
    # The data needs the token ...
    assert get(base + "/events")[0] == 401
    assert get(base + "/site.json?token=wrong")[0] == 401
    assert get(base + "/stats", {"Authorization": "Bearer nope"})[0] == 401
    assert get(base + "/site.json?token=" + TOKEN[:-1])[0] == 401
    assert get(f"{base}/site.json", {"Authorization": f"Bearer {TOKEN}"})[0] == 200
    # ... the page's own files (code, the same for everyone) do not.
    status, body = get(f"{base}/")
    assert status == 200 and b'<canvas id="map"' in body
    status, body = get(base + "/app.js")
    assert status == 200 and b"EventSource" in body
    assert get(f"{base}/nothing")[0] == 404
    status, body = get(f"{base}/stats?token={TOKEN}")
    stats = json.loads(body)
    assert status == 200 and stats["class"] == "STATS"
    assert stats["web"]["refused"] == 4 and stats["web"]["requests"] == 9


def test_site_json_is_the_loaded_site(trackd):
    status, body = get(f"{trackd.base}/site.json?token={TOKEN}")
    site = json.loads(body)
    assert status == 200
    assert site["name"] == "office" and len(site["aps"]) == 57
    assert len(site["rooms"]) == 24 and all(len(r["poly"]) >= 3 for r in site["rooms"])
    assert len(site["walls"]) > 0 and len(site["doors"]) > 0
    assert site["floors"][0]["nx"] > 0 and len(site["floors"][0]["outline"]) >= 3


def test_event_stream_delivers_positions(trackd):
    seen = []
    for ev in sse_events(f"{trackd.base}/events?token={TOKEN}",
                         lambda e: sum(1 for s in seen if s["class"] == "POSITION") >= 12):
        seen.append(ev)
    assert seen[0]["class"] == "VERSION" and seen[0]["proto_major"] == 1
    pos = [e for e in seen if e["class"] == "POSITION"]
    assert {p["entity"] for p in pos} <= {"alice", "bob", "carol"} and len({p["entity"] for p in pos}) == 3
    assert all(isinstance(p["x"], float) and isinstance(p["y"], float) for p in pos)
    aps = [e for e in seen if e["class"] == "APS"]
    assert aps and any("last" in a for a in aps[-1]["aps"])


def test_stalled_client_does_not_block_and_its_drops_are_counted(tmp_path):
    t = Trackd(tmp_path, speed="2", client_buf=16384)
    try:
        # A browser that stopped reading: tiny receive window, the request sent, nothing read.
        stalled = socket.socket()
        stalled.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        stalled.connect(("127.0.0.1", t.port))
        stalled.sendall(b"GET /events HTTP/1.1\r\nHost: x\r\n\r\n")
        got = []

        def reader():
            try:
                for ev in sse_events(t.base + "/events", lambda e: False, timeout=120):
                    got.append(ev)
            except (OSError, ValueError):
                pass  # the stream ends when trackd exits at the end of the replay

        th = threading.Thread(target=reader, daemon=True)
        th.start()
        # The replay (48 s of capture at 2x) ends and trackd exits by itself: nothing waited.
        assert t.wait(timeout=120) == 0
        th.join(timeout=10)
        stalled.close()
    finally:
        t.stop()
    log = t.text()
    m = re.search(r"web: \d+ live map clients, \d+ requests .*?(\d+) streams .*?(\d+) events, (\d+) dropped", log)
    assert m, log
    streams, events, dropped = map(int, m.groups())
    assert streams == 2 and dropped > 0, log
    assert "a browser does not keep up" in log
    # The reading client got the whole replay, every person to the end: 48 s of capture at
    # 2x are 24 s of gateway time (a paced replay is stamped with the wall clock).
    pos = [e for e in got if e["class"] == "POSITION"]
    assert {p["entity"] for p in pos} == {"alice", "bob", "carol"}
    assert max(p["t"] for p in pos) - min(p["t"] for p in pos) > 20
    # Per stream: the reader lost nothing and got every event queued for it; the drops are
    # all the stalled client's.
    closed = sorted((int(a), int(b)) for a, b in re.findall(r"event stream closed \((\d+) events, (\d+) dropped\)", log))
    assert len(closed) == 2, log
    (stalled_events, stalled_dropped), (reader_events, reader_dropped) = closed
    assert reader_dropped == 0 and reader_events == len(got)
    # (the stalled client connected first: it may have been offered an event or two more)
    assert stalled_dropped == dropped and stalled_events + stalled_dropped >= reader_events
