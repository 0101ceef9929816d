"""replay -> real ptys -> capture: the recorded bytes come out unchanged; CAN says clearly
when the kernel has no SocketCAN; capture stops cleanly on SIGINT without losing bytes."""
import json
import os
import random
import signal
import subprocess
import sys
import time

import pytest

from trktools import capfile, replay

PY = [sys.executable, "-m"]


def _make_capture(path, n_sources=2, seed=7):
    rng = random.Random(seed)
    h = capfile.Header(created="2026-12-13T08:00:00Z", command="test",
                       sources=[capfile.Source(f"port{i}", "sensniff", ap=10 + i)
                                for i in range(n_sources)])
    t = 1700000000000000
    with capfile.Writer(str(path), h) as w:
        for s in h.sources:
            w.event(t, s.name, "open")
        # Bytes a cooked tty would eat or rewrite: CR, LF, ^C, ^D, ^S, ^Q, DEL, 0xff.
        for s in h.sources:
            t += 1000
            w.data(t, s.name, bytes([0x0d, 0x0a, 0x03, 0x04, 0x13, 0x11, 0x7f, 0xff, 0x00]))
        for _ in range(300):
            t += rng.randrange(100, 3000)
            s = rng.choice(h.sources)
            w.data(t, s.name, bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200))))
    return h


def _wait_file(path, proc, timeout=20):
    end = time.monotonic() + timeout
    while not os.path.exists(path):
        if proc.poll() is not None:
            raise AssertionError(f"replay exited early: {proc.stderr.read()}")
        if time.monotonic() > end:
            raise AssertionError("replay did not create its ptys")
        time.sleep(0.02)
    with open(path) as f:
        return json.load(f)


def _start_when_recording(cap, n_ports, rp, timeout=30):
    """Sends replay its start signal once the capture has opened every port (its `!open`
    records are written after pyserial opened and flushed the ports), so no byte can be
    flushed away by the reader's open, however loaded the machine is."""
    end = time.monotonic() + timeout
    while True:
        text = cap.read_text() if cap.exists() else ""
        if text.count(" !open") >= n_ports:
            break
        assert time.monotonic() < end, "capture did not open its ports"
        time.sleep(0.02)
    rp.send_signal(signal.SIGUSR1)


def _replay(cap, ready, *extra):
    return subprocess.Popen(PY + ["trktools.replay", str(cap), "--ready-file", str(ready)]
                            + list(extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def _capture_cmd(out, ptys, header, *extra):
    cmd = PY + ["trktools.capture", "-o", str(out), "-q"]
    for s in header.sources:
        cmd += ["--port", f"{ptys[s.name]},adapter={s.adapter},name={s.name},ap={s.ap},"
                          f"baud=460800"]
    return cmd + list(extra)


def _twice(test, tmp_path):
    """Runs test(dir) and once more if it fails: a process elsewhere on the machine that keeps
    reopening a freed /dev/pts path (a reconnecting daemon, e.g. trackd's own pty test run
    concurrently) can open our pty and read some bytes. That is not a bug here; a real bug
    fails twice."""
    for attempt in range(2):
        work = tmp_path / f"try{attempt}"
        work.mkdir()
        try:
            return test(work)
        except AssertionError:
            if attempt:
                raise


def test_capture_replay_capture_gives_the_same_bytes(tmp_path):
    _twice(_round_trip, tmp_path)


def _round_trip(tmp_path):
    cap1, cap2, ready = tmp_path / "a.trkcap", tmp_path / "b.trkcap", tmp_path / "ptys.json"
    h = _make_capture(cap1)
    rp = _replay(cap1, ready, "--speed", "50", "--start-on-usr1")
    ptys = _wait_file(ready, rp)
    assert sorted(ptys) == ["port0", "port1"]
    assert all(p.startswith("/dev/pts/") for p in ptys.values())
    cp = subprocess.Popen(_capture_cmd(cap2, ptys, h), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True)
    _start_when_recording(cap2, 2, rp)
    assert cp.wait(timeout=60) == 0, cp.stderr.read()
    assert rp.wait(timeout=30) == 0, rp.stderr.read()

    h1, r1 = capfile.read(cap1)
    h2, r2 = capfile.read(cap2)
    assert capfile.source_streams(r2, h2) == capfile.source_streams(r1, h1)
    assert sum(len(v) for v in capfile.source_streams(r1, h1).values()) > 10000
    # The second capture describes its ports and carries its own command line.
    assert [(s.name, s.adapter, s.ap, s.baud) for s in h2.sources] == \
        [(s.name, s.adapter, s.ap, 460800) for s in h1.sources]
    assert h2.command.startswith("trk-capture -o ")
    assert "--port" in h2.command
    # Each port was opened, and closed when replay hung up.
    for s in h2.sources:
        evs = [r.event for r in r2 if r.source_name == s.name and r.kind == "event"]
        assert evs == ["open", "close"]
    # Replay announced the ptys on stdout too.
    out = rp.stdout.read().split()
    assert out[0] == "port0" and out[1] == ptys["port0"]


def test_capture_stops_cleanly_on_sigint_with_nothing_lost(tmp_path):
    _twice(_sigint, tmp_path)


def _sigint(tmp_path):
    cap1, cap2, ready = tmp_path / "a.trkcap", tmp_path / "b.trkcap", tmp_path / "ptys.json"
    h = _make_capture(cap1, n_sources=1, seed=3)
    # Stop the capture with SIGINT once the file holds every byte, while replay still holds
    # the pty open (--linger).
    rp = _replay(cap1, ready, "--speed", "0", "--start-on-usr1", "--linger", "60")
    try:
        ptys = _wait_file(ready, rp)
        cp = subprocess.Popen(_capture_cmd(cap2, ptys, h), stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True)
        _start_when_recording(cap2, 1, rp)
        want = capfile.source_streams(*reversed(capfile.read(cap1)))["port0"]
        end = time.monotonic() + 15
        while True:
            try:
                h2, r2 = capfile.read(cap2)
                got = capfile.source_streams(r2, h2)["port0"]
            except capfile.CaptureError:
                got = b""
            if len(got) >= len(want) or time.monotonic() > end:
                break
            time.sleep(0.05)
        cp.send_signal(signal.SIGINT)
        assert cp.wait(timeout=20) == 0, cp.stderr.read()
        h2, r2 = capfile.read(cap2)
        assert capfile.source_streams(r2, h2)["port0"] == want
        # Stopped by the signal, not by the port going away.
        assert [r.event for r in r2 if r.kind == "event"] == ["open"]
    finally:
        rp.terminate()
        rp.wait(timeout=30)


def test_replay_without_readers_times_out_clearly(tmp_path):
    cap1, ready = tmp_path / "a.trkcap", tmp_path / "ptys.json"
    _make_capture(cap1, n_sources=1)
    rp = _replay(cap1, ready, "--wait-timeout", "0.3")
    assert rp.wait(timeout=20) == 3
    assert "timed out waiting for readers" in rp.stderr.read()


def test_replay_rejects_unknown_source(tmp_path):
    cap1 = tmp_path / "a.trkcap"
    _make_capture(cap1, n_sources=1)
    assert replay.main([str(cap1), "--source", "nope"]) == 2


@pytest.mark.skipif(replay.socketcan_problem("vcan0") is None,
                    reason="this kernel has SocketCAN; the no-CAN message cannot be tested")
def test_can_replay_says_clearly_that_the_kernel_has_no_socketcan(tmp_path, capsys):
    log = tmp_path / "x.log"
    log.write_text("(1700000000.000000) can0 48C#0110077CB40F\n")
    assert replay.main(["--candump", str(log), "--can", "vcan0"]) == 2
    err = capsys.readouterr().err
    assert "this kernel has no SocketCAN" in err
    assert "socket(AF_CAN, SOCK_RAW, CAN_RAW) failed" in err
    assert "modprobe" in err


def test_capture_rejects_bad_port_specs(capsys):
    from trktools import capture
    assert capture.main(["-o", "/dev/null", "--port", "/dev/null"]) == 2
    assert "missing adapter=" in capsys.readouterr().err
    assert capture.main(["-o", "/dev/null", "--port", "/dev/null,adapter=nrf,name=a/b"]) == 2
    assert "bad or missing name 'a/b'" in capsys.readouterr().err
    assert capture.main(["-o", "/dev/null", "--port", "/nonexistent/tty,adapter=nrf"]) == 2
    assert "cannot open /nonexistent/tty" in capsys.readouterr().err


def test_candump_log_frames_are_sent_as_logged():
    """The CAN path up to the bus (log parsing by python-can, pacing, sending), on
    python-can's virtual bus since this kernel has no SocketCAN."""
    import can
    from trktools import trka
    frames = [trka.Frame(tag=0x11f4, rssi_dbm=-50 - i, ap=12, seq=i, lqi=80,
                         t=1700000000000000 + 10000 * i, t_kind=trka.T_UNIX) for i in range(5)]
    log = b"".join(trka.encode("candump", f) for f in frames)
    with can.Bus(interface="virtual", channel="trk-test") as rx:
        assert replay.play_can("trk-test", log, 0, interface="virtual") == 5
        got = [rx.recv(timeout=1) for _ in range(5)]
    assert all(m is not None for m in got)
    assert [m.arbitration_id for m in got] == [0x480 + 12] * 5
    # What the C decoder reads back from the sent frames is what was logged.
    for m, f in zip(got, frames):
        line = f"(0.000000) can0 {m.arbitration_id:03X}#{m.data.hex().upper()}\n".encode()
        (back,) = trka.decode("candump", line)
        assert (back.tag, back.rssi_dbm, back.seq, back.ap) == (f.tag, f.rssi_dbm, f.seq, 12)


def test_events_unplug_and_replug_the_pty(tmp_path):
    """--events: !close hangs up (the reader gets EIO), data while unplugged is dropped, and
    !open makes a new pty that the --link-dir symlink then points at."""
    import threading
    cap, links = tmp_path / "e.trkcap", tmp_path / "links"
    links.mkdir()
    h = capfile.Header(sources=[capfile.Source("p0", "nrf", ap=1)])
    t = 1700000000000000
    with capfile.Writer(str(cap), h) as w:
        w.event(t, "p0", "open")
        w.data(t, "p0", b"A" * 100)
        w.event(t + 500000, "p0", "close", "unplugged")
        w.data(t + 600000, "p0", b"B" * 100)
        w.event(t + 1000000, "p0", "open")
        w.data(t + 1500000, "p0", b"C" * 100)
    rp = subprocess.Popen(PY + ["trktools.replay", str(cap), "--events", "--link-dir",
                                str(links), "--start-on-usr1", "-v"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    got, opened, stop = [], [], threading.Event()

    def reader():   # a reader that reopens the link after a hang-up, like trackd does
        while not stop.is_set():
            try:
                fd = os.open(links / "p0", os.O_RDONLY | os.O_NOCTTY)
            except OSError:
                time.sleep(0.01)
                continue
            opened.append(os.readlink(links / "p0"))
            try:
                while True:
                    b = os.read(fd, 4096)
                    if not b:
                        break
                    got.append(b)
            except OSError:
                pass
            finally:
                os.close(fd)
    th = threading.Thread(target=reader, daemon=True)
    th.start()
    try:
        end = time.monotonic() + 20
        while not opened:
            assert time.monotonic() < end and rp.poll() is None, "reader could not open the pty"
            time.sleep(0.01)
        rp.send_signal(signal.SIGUSR1)
        assert rp.wait(timeout=30) == 0
    finally:
        stop.set()
        th.join(timeout=5)
    out, err = rp.communicate()
    assert b"".join(got) == b"A" * 100 + b"C" * 100
    assert len(opened) >= 2                 # reopened after the hang-up
    assert "p0: hung up (!close unplugged)" in err
    assert "100 bytes of unplugged ports dropped" in err
    assert [ln.split()[0] for ln in out.splitlines()] == ["p0", "p0"]   # announced twice
