#!/usr/bin/env python3
"""Fault suite of trackd (issue 17): every fault class against the real binary, with real
pipes, ptys, sockets, a real mosquitto, rlimits and a small tmpfs. Each test checks that
nothing is lost that the docs say is kept: what goes in equals what comes out plus what the
counters say was dropped. Time bounds are generous (exit within 10 s of SIGTERM, not "fast").

    faults.py "<emulator>" TRACKD SITE.site TESTDIR GEN_CAPTURE [test names...]

Tests that need what the machine lacks (mosquitto, mount for tmpfs) are skipped with the reason.
"""
import os
import re
import resource
import signal
import shlex
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import tty
import unittest

EMU, TRACKD, SITE, TESTDIR, GEN = sys.argv[1:6]
PREFIX = shlex.split(EMU)
BOUND = 10.0  # seconds: the longest any trackd may take after SIGTERM


def trackd_cmd(*args):
    return PREFIX + [TRACKD, *args]


def exit_summary(err):
    """The counters of the exit summary (see trkd_app_stats / stats.c) as a dict."""
    out = {}
    for name in ("stdout", "record"):
        m = re.search(name + r": (\d+) records, (\d+) dropped \(buffer full or stopped\), (\d+) lost \(write error\); "
                      r"(\d+) bytes written", err)
        if m:
            out[name] = tuple(int(x) for x in m.groups())  # records, dropped, lost, bytes
    m = re.search(r"socket: (\d+) clients, (\d+) accepted, (\d+) rejected, (\d+) dropped \(too slow\), (\d+) lines", err)
    if m:
        out["socket"] = tuple(int(x) for x in m.groups())
    m = re.search(r"aggregator: (\d+) frames used, (\d+) duplicates, (\d+) late, (\d+) unknown tags, "
                  r"(\d+) over the unknown-tag limit", err)
    if m:
        out["agg"] = tuple(int(x) for x in m.groups())
    m = re.search(r"mqtt: (\w+(?: \w+)?), (\d+) connects, (\d+) disconnects, (\d+) published, (\d+) queued, "
                  r"(\d+) dropped", err)
    if m:
        out["mqtt"] = (m.group(1),) + tuple(int(x) for x in m.groups()[1:])
    out["sources"] = {n: (int(b), int(f), int(na)) for n, b, f, na in re.findall(
        r"trackd: info: (\S+): (\d+) bytes, (\d+) frames, \d+ bad, \d+ ignored, \d+ bytes skipped, (\d+) without AP id", err)}
    return out


def wait_for(pred, timeout, step=0.05):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(step)
    return pred()


def stop(p, sig=signal.SIGTERM):
    """Signal trackd and return (exit status, seconds until it exited)."""
    t0 = time.monotonic()
    p.send_signal(sig)
    try:
        rc = p.wait(timeout=BOUND)
    except subprocess.TimeoutExpired:
        p.kill()
        p.wait()
        return None, BOUND
    return rc, time.monotonic() - t0


def capture_bytes(path, source):
    """The raw bytes of one source of a capture, as its sniffer sent them."""
    data = bytearray()
    with open(path) as f:
        for line in f:
            if line[0] in "#\n":
                continue
            _, src, payload = line.rstrip("\n").split(" ", 2)
            if src == source and not payload.startswith("!"):
                data += bytes.fromhex(payload)
    return bytes(data)


def capture_data_bytes(path):
    """Bytes of all data records of a capture (what its sources read)."""
    n = 0
    with open(path) as f:
        for line in f:
            if line[0] in "#\n":
                continue
            parts = line.rstrip("\n").split(" ", 2)
            if len(parts) == 3 and not parts[2].startswith("!"):
                n += len(parts[2]) // 2
    return n


def slurp(path):
    with open(path, "rb") as f:
        return f.read()


class SocketReader(threading.Thread):
    """A socket client that reads everything until the daemon closes the connection."""

    def __init__(self, path, send=b"", half_close=False):
        super().__init__(daemon=True)
        self.s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.s.connect(path)
        if send:
            self.s.sendall(send)
        if half_close:
            self.s.shutdown(socket.SHUT_WR)
        self.data = bytearray()
        self.start()

    def run(self):
        while True:
            b = self.s.recv(65536)
            if not b:
                break
            self.data += b
        self.s.close()

    def lines(self):
        return self.data.decode().splitlines()


class Faults(unittest.TestCase):
    crowd = None

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="trkd-faults.")
        # 100 people, 60 s, four sniffers (the benchmark input): output enough to fill pipes.
        cls.crowd = os.path.join(cls.tmp, "crowd.trkcap")
        subprocess.run(PREFIX + [GEN, SITE, "crowd", cls.crowd], check=True, stdout=subprocess.DEVNULL)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def config(self, name, text):
        p = self.path(name)
        with open(p, "w") as f:
            f.write(text)
        return p

    def crowd_config(self, name, extra_output="", speed=None, extra=""):
        spd = "" if speed is None else ", speed: %s" % speed
        return self.config(name, f"""
sources: [{{name: replay, type: replay, path: {self.crowd}{spd}}}]
unknown_tags: {{track: true, max: 200}}
silence_timeout: 5
tracker: {{lag: 4}}
output: {{{extra_output}}}
log: {{level: info}}
{extra}""")

    # --- 1. never block on a consumer ---------------------------------------------------

    def test_stalled_stdout_does_not_starve_the_socket(self):
        """stdout is a pipe nobody reads; a socket client still gets every line, the stdout
        buffer's drops are counted (records + dropped = lines published), SIGTERM ends it."""
        sock = self.path("s1.sock")
        # Real speed: 100 people make about 40 KB of lines per second, and tracking must keep
        # that pace while stdout is stuck.
        cfg = self.crowd_config("s1.yaml", f"stdout_buffer: 65536, socket: {{path: {sock}, client_buf: 16777216}}",
                                speed=1)
        r, w = os.pipe()  # never read
        p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE), stdout=w, stderr=subprocess.PIPE)
        self.addCleanup(p.stderr.close)
        os.close(w)
        try:
            self.assertTrue(wait_for(lambda: os.path.exists(sock), 10), "socket never appeared")
            reader = SocketReader(sock)
            # A second client asks for STATS and half-closes: it must keep receiving lines.
            half = SocketReader(sock, send=b"STATS\n", half_close=True)
            # Let the replay run past the point where pipe (64 KiB) and buffer (64 KiB) are full.
            self.assertTrue(wait_for(lambda: len(reader.data) > 300000, 40), "socket starved: %d bytes" % len(reader.data))
            rc, dt = stop(p)
            err = p.stderr.read().decode()
        finally:
            if p.poll() is None:
                p.kill()
            os.close(r)
        self.assertEqual(rc, 0, err[-2000:])
        self.assertLess(dt, BOUND)
        reader.join(5)
        half.join(5)
        s = exit_summary(err)
        records, dropped, lost, _ = s["stdout"]
        lines = s["socket"][4]
        self.assertEqual(lost, 0)
        self.assertGreater(dropped, 0)
        self.assertIn("stdout: consumer too slow", err)
        self.assertEqual(records + dropped, lines, "every line is either in the stdout buffer or counted dropped")
        got = reader.lines()
        self.assertTrue(got[0].startswith('{"class":"VERSION"'))
        # Every published line reached the reading client, the last ones at exit.
        self.assertEqual(len(got) - 1, lines)
        hl = half.lines()
        self.assertTrue(any(x.startswith('{"class":"STATS"') for x in hl), hl[:3])
        self.assertGreater(sum(1 for x in hl if x.startswith('{"class":"POSITION"')), 10)

    def test_fast_replay_waits_for_a_slow_reader(self):
        """A fast replay into a reader that pauses loses nothing: same bytes as into a file."""
        cfg = self.crowd_config("f.yaml", "stdout_buffer: 65536")
        ref = self.path("f.ref")
        with open(ref, "wb") as f:
            subprocess.run(trackd_cmd("-c", cfg, "--site", SITE), stdout=f, stderr=subprocess.DEVNULL,
                           check=True, timeout=120)
        p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE), stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE)
        time.sleep(1.5)  # the reader stalls; trackd must wait, not drop
        out, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 0)
        self.assertNotIn(b"dropped since", err)
        self.assertNotIn(b"consumer too slow", err)
        self.assertEqual(out, slurp(ref))
        self.assertGreater(len(out), 200000)

    def test_sigterm_while_stdout_stalled_in_fast_replay(self):
        cfg = self.crowd_config("t.yaml", "stdout_buffer: 65536")
        r, w = os.pipe()
        p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE), stdout=w, stderr=subprocess.PIPE)
        self.addCleanup(p.stderr.close)
        os.close(w)
        time.sleep(1.0)
        self.assertIsNone(p.poll(), "trackd should be waiting for the reader")
        rc, dt = stop(p)
        err = p.stderr.read().decode()
        os.close(r)
        self.assertEqual(rc, 0, err[-2000:])
        self.assertLess(dt, BOUND)
        self.assertIn("not written at exit", err)

    # --- 2. no silent loss ----------------------------------------------------------------

    def check_cut_recording(self, rec, err, why):
        self.assertRegex(err, r"record: write failed \(%s\); output stopped, file cut back to the last complete "
                              r"record \(\d+ bytes\)" % re.escape(why))
        # The cut recording replays to its end without error or truncation warning.
        res = subprocess.run(trackd_cmd("--replay", rec, "-c", self.crowd_config("rr.yaml"), "--site", SITE),
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=120)
        self.assertEqual(res.returncode, 0, res.stderr.decode()[-1000:])
        self.assertNotIn(b"middle of a record", res.stderr)
        self.assertGreater(capture_data_bytes(rec), 0)

    def test_file_size_limit_stops_recording_at_a_record(self):
        """`ulimit -f`: SIGXFSZ must not kill trackd; the recording stops at a record boundary
        with one log line; tracking and stdout are unaffected."""
        cfg = self.crowd_config("u.yaml")
        rec = self.path("u.trkcap")
        limit = 200000

        def lim():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))

        ref = subprocess.run(trackd_cmd("-c", cfg, "--site", SITE), capture_output=True, timeout=120).stdout
        res = subprocess.run(trackd_cmd("-c", cfg, "--site", SITE, "--record", rec), capture_output=True,
                             preexec_fn=lim, timeout=120)
        err = res.stderr.decode()
        self.assertEqual(res.returncode, 0, err[-2000:])
        self.assertEqual(res.stdout, ref)
        self.assertLessEqual(os.path.getsize(rec), limit)
        self.assertTrue(slurp(rec).endswith(b"\n"))
        self.check_cut_recording(rec, err, "File too large")
        s = exit_summary(err)
        self.assertGreater(s["record"][2], 0)  # records cut off by the error are counted as lost

    def test_disk_full_stops_recording_at_a_record(self):
        mnt = self.path("mnt")
        os.mkdir(mnt)
        if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=128k", "tmpfs", mnt],
                          stderr=subprocess.DEVNULL).returncode != 0:
            self.skipTest("cannot mount a tmpfs here (needs root)")
        try:
            rec = os.path.join(mnt, "full.trkcap")
            cfg = self.crowd_config("d.yaml")
            res = subprocess.run(trackd_cmd("-c", cfg, "--site", SITE, "--record", rec), capture_output=True,
                                 timeout=120)
            err = res.stderr.decode()
            self.assertEqual(res.returncode, 0, err[-2000:])
            self.check_cut_recording(rec, err, "No space left on device")
        finally:
            subprocess.run(["umount", mnt])

    def test_stdout_write_error_is_logged_and_counted(self):
        cfg = self.crowd_config("w.yaml")
        with open("/dev/full", "wb") as full:
            res = subprocess.run(trackd_cmd("-c", cfg, "--site", SITE), stdout=full, stderr=subprocess.PIPE,
                                 timeout=120)
        err = res.stderr.decode()
        self.assertEqual(res.returncode, 0, err[-2000:])
        self.assertEqual(err.count("stdout: write failed (No space left on device); output stopped"), 1)
        s = exit_summary(err)["stdout"]
        self.assertEqual(s[0], 1)  # taken, then lost to the error
        self.assertEqual(s[2], 1)
        self.assertEqual(s[0] + s[1], 12100)  # every position: taken or dropped
        self.assertIn("; stopped: No space left on device", err)

    def test_reader_gone_is_logged_once(self):
        cfg = self.crowd_config("g.yaml")
        p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        p.stdout.read(1000)
        p.stdout.close()  # the reader goes away: EPIPE, not SIGPIPE
        _, err = p.communicate(timeout=120)
        self.assertEqual(p.returncode, 0, err.decode()[-2000:])
        self.assertEqual(err.decode().count("stdout: write failed (Broken pipe); output stopped"), 1)

    def test_started_with_stdout_closed(self):
        """A closed stdout at start must not let JSON lines land in the next file opened."""
        rec = self.path("closed.trkcap")
        res = subprocess.run(trackd_cmd("-c", os.path.join(TESTDIR, "replay.yaml"), "--site", SITE, "--replay",
                                        os.path.join(TESTDIR, "captures", "sensniff.trkcap"), "--record", rec),
                             preexec_fn=lambda: os.close(1), stderr=subprocess.PIPE, timeout=60)
        self.assertEqual(res.returncode, 0, res.stderr.decode())
        # stdout is /dev/null then: no write goes astray into whatever took descriptor 1.
        self.assertNotIn(b"stdout: write failed", res.stderr)
        self.assertNotIn(b'"class"', slurp(rec))
        again = subprocess.run(trackd_cmd("-c", os.path.join(TESTDIR, "replay.yaml"), "--site", SITE, "--replay", rec),
                               capture_output=True, timeout=60)
        self.assertEqual(again.returncode, 0, again.stderr.decode())

    def test_truncated_capture_replays_up_to_the_cut(self):
        src = os.path.join(TESTDIR, "captures", "multi.trkcap")
        text = slurp(src)
        cut = self.path("cut.trkcap")
        with open(cut, "wb") as f:
            f.write(text[: len(text) * 2 // 3 + 7])  # somewhere inside a line
        res = subprocess.run(trackd_cmd("-c", os.path.join(TESTDIR, "replay.yaml"), "--site", SITE,
                                        "--replay", cut), capture_output=True, timeout=60)
        err = res.stderr.decode()
        self.assertEqual(res.returncode, 0, err)
        self.assertIn("the capture ends in the middle of a record (cut off?)", err)
        self.assertGreater(res.stdout.count(b'"class":"POSITION"'), 20)

    def test_sigterm_while_recording_keeps_every_read(self):
        """A live source (stdin FIFO), SIGHUP with a broken config while recording, then
        SIGTERM: exit 0, and the recording holds every byte the source read, whole records."""
        data = capture_bytes(os.path.join(TESTDIR, "captures", "sensniff.trkcap"), "ap11")
        cfgtext = ("sources: [{name: in, type: stdin, adapter: sensniff, ap: 11}]\n"
                   "entities: [{id: alice, tags: [0x11f4]}]\nlog: {level: info}\n")
        cfg = self.config("rec.yaml", cfgtext)
        rec = self.path("live.trkcap")
        p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE, "--record", rec), stdin=subprocess.PIPE,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.addCleanup(p.stderr.close)
        half = len(data) // 2
        p.stdin.write(data[:half])
        p.stdin.flush()
        time.sleep(0.5)
        with open(cfg, "w") as f:
            f.write("sources: [{name: in, type: stdin, adapter: nosuch}]\n")
        p.send_signal(signal.SIGHUP)
        time.sleep(0.5)
        p.stdin.write(data[half:])
        p.stdin.flush()
        time.sleep(0.5)
        rc, dt = stop(p)
        err = p.stderr.read().decode()
        p.stdin.close()
        self.assertEqual(rc, 0, err[-2000:])
        self.assertLess(dt, BOUND)
        self.assertIn("reload failed; keeping the running configuration", err)
        read = exit_summary(err)["sources"]["in"][0]
        self.assertEqual(read, len(data))
        self.assertEqual(capture_data_bytes(rec), read)
        self.assertTrue(slurp(rec).endswith(b"\n"))

    # --- hostile and broken inputs ----------------------------------------------------

    def unknown_flood(self, n_tags, frames):
        """CSV frames of n_tags distinct unknown tags on stdin; the counters and the child's
        own peak RSS (wait4)."""
        cfg = self.config("flood.yaml", "sources: [{name: in, type: stdin, adapter: csv}]\n"
                                        "unknown_tags: {track: true, max: 16}\nlog: {level: info}\n")
        inp, errp = self.path("flood.csv"), self.path("flood.err")
        with open(inp, "w") as f:
            f.write("t,ap,tag,rssi,seq\n")
            for i in range(frames):
                f.write("%.4f,%d,0x%04x,-60,%d\n" % (1700000000.0 + i * 0.0005, 11 + i % 4,
                                                     0x1000 + (i * 7919) % n_tags, i % 256))
        with open(inp, "rb") as fin, open(errp, "wb") as ferr:
            p = subprocess.Popen(trackd_cmd("-c", cfg), stdin=fin, stdout=subprocess.DEVNULL, stderr=ferr)
            _, status, ru = os.wait4(p.pid, 0)
            p.returncode = os.waitstatus_to_exitcode(status)
        err = slurp(errp).decode()
        self.assertEqual(p.returncode, 0, err[-2000:])
        return exit_summary(err), ru.ru_maxrss, err

    def test_unknown_tag_flood_is_bounded_and_counted(self):
        """A flood of new tag ids: every frame is counted once (used, duplicate, late, unknown,
        over the limit, without AP), the log stays rate-limited, and memory does not follow
        the number of distinct tags (500 or 50 000 ids: the same peak within 8 MB)."""
        s, rss_many, err = self.unknown_flood(50000, 100000)
        frames = s["sources"]["in"][1]
        used, dup, late, unknown, full = s["agg"]
        no_ap = s["sources"]["in"][2]
        self.assertEqual(frames, 100000)
        self.assertEqual(used + dup + late + unknown + full + no_ap, frames, "every frame counted once")
        self.assertGreater(full, 90000)
        self.assertLessEqual(err.count("unknown_tags.max reached"), 2)  # rate-limited
        _, rss_few, _ = self.unknown_flood(500, 100000)
        self.assertLess(abs(rss_many - rss_few), 8192, (rss_many, rss_few))  # KiB; one 300-byte slot per id would be 15 MB

    def test_garbage_flood_is_rate_limited(self):
        data = capture_bytes(os.path.join(TESTDIR, "captures", "sensniff.trkcap"), "ap11")
        junk = os.urandom(2 * 1024 * 1024)
        cfg = self.config("junk.yaml", "sources: [{name: in, type: stdin, adapter: sensniff, ap: 11}]\n"
                                       "entities: [{id: alice, tags: [0x11f4]}]\nlog: {level: info}\n")
        res = subprocess.run(trackd_cmd("-c", cfg, "--site", SITE), input=junk + data, capture_output=True,
                             timeout=120)
        err = res.stderr.decode()
        self.assertEqual(res.returncode, 0, err[-2000:])
        self.assertLessEqual(err.count("bad data:"), 3)
        self.assertEqual(exit_summary(err)["sources"]["in"][0], len(junk) + len(data))

    def test_unplug_and_replug_a_pty(self):
        """The port's path is a symlink to a pty; unplug = the pty goes away, replug = the
        symlink points to a new one. trackd reopens it and decodes what comes after."""
        data = capture_bytes(os.path.join(TESTDIR, "captures", "sensniff.trkcap"), "ap11")
        link = self.path("ttyFAKE")
        sock = self.path("pty.sock")
        cfg = self.config("pty.yaml", f"sources: [{{name: ap11, type: serial, device: {link}, adapter: sensniff, "
                                      f"ap: 11}}]\nentities: [{{id: alice, tags: [0x11f4]}}]\n"
                                      f"output: {{stdout: false, socket: {{path: {sock}}}}}\nlog: {{level: info}}\n")

        def plug():
            m, s = os.openpty()
            tty.setraw(s)  # bytes written before trackd opens it must arrive as they are
            if os.path.lexists(link):
                os.unlink(link)
            os.symlink(os.ttyname(s), link)
            return m, s

        m, s = plug()
        p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.addCleanup(p.stderr.close)
        try:
            self.assertTrue(wait_for(lambda: os.path.exists(sock), 10))
            half = len(data) // 2
            os.write(m, data[:half])
            time.sleep(1.0)
            os.close(s)
            os.close(m)  # unplug
            time.sleep(0.5)
            m, s = plug()  # replug, on another pts number
            time.sleep(5.0)  # reopened within two 2 s retry periods
            os.write(m, data[half:])
            time.sleep(1.0)
            rc, dt = stop(p)
            err = p.stderr.read().decode()
        finally:
            if p.poll() is None:
                p.kill()
            os.close(m)
            os.close(s)
        self.assertEqual(rc, 0, err)
        self.assertIn("ap11: lost", err)
        self.assertEqual(err.count("ap11: %s opened" % link), 2, err)
        # Frames of both halves were decoded (the one cut by the unplug may be lost).
        frames = exit_summary(err)["sources"]["ap11"][1]
        self.assertGreaterEqual(frames, 198)

    def test_watchdog_and_readiness(self):
        """Under systemd (NOTIFY_SOCKET, WATCHDOG_USEC) trackd says READY=1, keeps the watchdog
        fed from its loop, and STOPPING=1 at SIGTERM."""
        ns = self.path("notify.sock")
        srv = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        srv.bind(ns)
        srv.settimeout(0.2)
        cfg = self.config("wd.yaml", "sources: [{name: in, type: stdin, adapter: sensniff, ap: 11}]\n")
        env = dict(os.environ, NOTIFY_SOCKET=ns, WATCHDOG_USEC="400000")
        r, w = os.pipe()  # stdin that stays open and silent
        p = subprocess.Popen(trackd_cmd("-c", cfg), stdin=r, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             env=env)
        msgs = []
        end = time.monotonic() + 3.0
        while time.monotonic() < end:
            try:
                msgs.append(srv.recv(256).decode())
            except socket.timeout:
                pass
        rc, _ = stop(p)
        try:
            while True:
                msgs.append(srv.recv(256).decode())
        except socket.timeout:
            pass
        os.close(r)
        os.close(w)
        srv.close()
        self.assertEqual(rc, 0)
        self.assertIn("READY=1", msgs)
        self.assertGreaterEqual(msgs.count("WATCHDOG=1"), 5, msgs)  # every 0.2 s for 3 s
        self.assertEqual(msgs[-1], "STOPPING=1")

    # --- 3. MQTT while the broker is away or hangs ------------------------------------

    def broker(self, port, conf):
        return subprocess.Popen(["/usr/sbin/mosquitto", "-c", conf], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL)

    def wait_broker(self, port):
        def up():
            try:
                socket.create_connection(("127.0.0.1", port), 0.2).close()
                return True
            except OSError:
                return False
        self.assertTrue(wait_for(up, 10), "broker did not start")

    def retained(self, port, topic):
        res = subprocess.run(["mosquitto_sub", "-h", "127.0.0.1", "-p", str(port), "-t", topic, "-C", "1",
                              "-W", "5", "--retained-only"], capture_output=True, timeout=20)
        return res.stdout.decode().strip()

    def mqtt_run(self, fault):
        if not os.access("/usr/sbin/mosquitto", os.X_OK) or shutil.which("mosquitto_sub") is None:
            self.skipTest("mosquitto or mosquitto_sub missing")
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        os.chmod(self.tmp, 0o755)
        conf = self.path("mosquitto-%s.conf" % fault)
        with open(conf, "w") as f:
            f.write("listener %d 127.0.0.1\nallow_anonymous true\npersistence false\n" % port)
        os.chmod(conf, 0o644)
        b = self.broker(port, conf)
        try:
            self.wait_broker(port)
            cfg = self.config("mq-%s.yaml" % fault, f"""
sources: [{{name: replay, type: replay, path: {os.path.join(TESTDIR, "captures", "sensniff.trkcap")}, speed: 1}}]
entities: [{{id: alice, tags: [0x11f4]}}]
silence_timeout: 60
tracker: {{lag: 4}}
output:
  kinds: [rt]
  mqtt: {{host: 127.0.0.1, port: {port}, discovery: false, qos: 1, keepalive: 5, persistent: true,
          backoff_min: 0.2, backoff_max: 1}}
log: {{level: info}}
""")
            p = subprocess.Popen(trackd_cmd("-c", cfg, "--site", SITE), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            self.addCleanup(p.stdout.close)
            self.addCleanup(p.stderr.close)
            lines = []
            t = threading.Thread(target=lambda: lines.extend(p.stdout), daemon=True)
            t.start()
            self.assertTrue(wait_for(lambda: len(lines) >= 3, 15), "no positions")
            if fault == "hang":
                b.send_signal(signal.SIGSTOP)
                n0 = len(lines)
                time.sleep(9.0)  # > 1.5 x keepalive: the connection is given up meanwhile
                n1 = len(lines)
                b.send_signal(signal.SIGCONT)
                self.assertGreater(n1 - n0, 5, "tracking stalled while the broker hung")
            else:
                b.kill()
                b.wait()
                time.sleep(2.0)
                b = self.broker(port, conf)
                self.wait_broker(port)
            t.join(60)
            p.wait(30)
            err = p.stderr.read().decode()
            self.assertEqual(p.returncode, 0, err[-2000:])
            last = [x.decode().strip() for x in lines if b'"entity":"alice"' in x][-1]
            self.assertEqual(self.retained(port, "trackd/alice/attributes"), last)
            s = exit_summary(err)
            self.assertGreaterEqual(s["mqtt"][2], 1, "the outage was noticed")
            self.assertEqual(s["mqtt"][5], 0, "nothing dropped from the queue")
        finally:
            b.send_signal(signal.SIGCONT)
            b.kill()
            b.wait()

    def test_mqtt_broker_killed_and_restarted(self):
        self.mqtt_run("kill")

    def test_mqtt_broker_hangs(self):
        self.mqtt_run("hang")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[6:], verbosity=2)
