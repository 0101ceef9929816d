"""trk-replay: play a capture into pseudo-terminals (and candump logs onto SocketCAN).

Every source of the capture gets its own pty; a reader (trackd, a pyserial program, minicom)
opens the slave side and reads the recorded bytes as if the sniffer were plugged in, at the
recorded pace (or scaled, or as fast as possible).  The slave is put in raw mode so the line
discipline passes every byte unchanged.

By default the clock starts only once every pty has been opened by a reader (a closed slave
shows as POLLHUP on the master), plus a short settle time because serial libraries flush
their input right after opening.  At the end replay waits until each reader has taken all
bytes (the slave's input queue is empty), then closes the masters: readers see a hang-up,
just like an unplugged USB sniffer.
"""
from __future__ import annotations

import argparse
import fcntl
import json
import os
import select
import signal
import socket
import struct
import sys
import termios
import threading
import time
import tty
from pathlib import Path
from typing import Dict, List, Optional

from . import capfile

NO_CAN_HINT = ("on a kernel with CAN support: `modprobe can_raw vcan && ip link add dev vcan0 "
               "type vcan && ip link set up vcan0`; without it, candump captures can still be "
               "replayed into a pty as text (leave out --can)")


class ReplayError(RuntimeError):
    """Replay cannot run (bad arguments, missing kernel support)."""


def socketcan_problem(iface: str) -> Optional[str]:
    """None if frames can be sent on SocketCAN interface iface, else a message saying why not."""
    if not hasattr(socket, "AF_CAN"):
        return f"this Python has no socket.AF_CAN, so SocketCAN cannot be used ({NO_CAN_HINT})"
    try:
        s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    except OSError as e:
        return (f"this kernel has no SocketCAN: socket(AF_CAN, SOCK_RAW, CAN_RAW) failed with "
                f"'{e.strerror}' (errno {e.errno}), so candump logs cannot be played onto "
                f"'{iface}' ({NO_CAN_HINT})")
    s.close()
    if not Path("/sys/class/net", iface).exists():
        return f"no network interface '{iface}' ({NO_CAN_HINT})"
    return None


class PtyReplay:
    """Plays the data records of some sources of a capture into one pty each.

    With events=True the capture's events are played too: `!close` hangs the source's pty up
    (after its reader took the bytes so far), like an unplug; data of a closed source is
    dropped; a later `!open` makes a new pty for it (a new /dev/pts path, reported through
    on_new_pty(name, path), e.g. to move a --link-dir symlink), like a replug."""

    def __init__(self, header: capfile.Header, records: List[capfile.Record],
                 sources: Optional[List[str]] = None, speed: float = 1.0,
                 events: bool = False, hold: float = 5.0, on_new_pty=None):
        if speed < 0:
            raise ReplayError("--speed must be >= 0 (0 = as fast as possible)")
        names = [s.name for s in header.sources]
        for n in sources or []:
            if n not in names:
                raise ReplayError(f"source '{n}' is not in the capture (it has: {', '.join(names)})")
        self.names = list(sources) if sources else names
        self.records = [r for r in records if r.source_name in self.names]
        self.speed = speed
        self.events = events
        self.hold = hold
        self.on_new_pty = on_new_pty
        self.dropped = 0
        self.masters: Dict[str, int] = {}
        self.slaves: Dict[str, str] = {}

    def _new_pty(self, name: str) -> str:
        m, s = os.openpty()
        tty.setraw(s)  # raw: no echo, no CR/LF mapping, every byte passes unchanged
        self.masters[name] = m
        self.slaves[name] = os.ttyname(s)
        os.close(s)  # the reader opens it; until then the master shows POLLHUP
        return self.slaves[name]

    def open(self) -> Dict[str, str]:
        """Creates the ptys; returns source name -> slave device path."""
        for name in self.names:
            self._new_pty(name)
        return dict(self.slaves)

    def wait_readers(self, timeout: Optional[float] = None, settle: float = 0.5) -> bool:
        """Waits until every slave is open (no POLLHUP on its master). False on timeout."""
        end = None if timeout is None else time.monotonic() + timeout
        while True:
            p = select.poll()
            for m in self.masters.values():
                p.register(m, select.POLLHUP)
            if not [fd for fd, ev in p.poll(0) if ev & select.POLLHUP]:
                break
            if end is not None and time.monotonic() > end:
                return False
            time.sleep(0.02)
        time.sleep(settle)
        return True

    def _event(self, r: capfile.Record, log) -> None:
        name = r.source_name
        if r.event == "close" and name in self.masters:
            self._drain([name], self.hold)
            os.close(self.masters.pop(name))
            if log:
                log(f"{name}: hung up (!close {r.text})".rstrip())
        elif r.event == "open" and name not in self.masters:
            path = self._new_pty(name)
            if log:
                log(f"{name}: replugged as {path}")
            if self.on_new_pty:
                self.on_new_pty(name, path)

    def play(self, log=None) -> int:
        """Writes every record at its (scaled) time; returns the number of bytes written."""
        if not self.records:
            return 0
        t0 = self.records[0].t_us
        start = time.monotonic()
        total = 0
        for r in self.records:
            if self.speed > 0:
                due = start + (r.t_us - t0) / 1e6 / self.speed
                delay = due - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            if r.kind == "event":
                if self.events:
                    self._event(r, log)
                elif log:
                    log(f"{capfile.format_time(r.t_us)} {r.source_name} event !{r.event} {r.text}")
                continue
            fd = self.masters.get(r.source_name)
            if fd is None:  # unplugged (events mode): the bytes were never read
                self.dropped += len(r.data)
                continue
            view = memoryview(r.data)
            while view:
                n = os.write(fd, view)
                view = view[n:]
            total += len(r.data)
        return total

    def _drain(self, names: List[str], timeout: float) -> None:
        """Waits (up to timeout s) until the readers of these sources took every byte."""
        fds = {}
        for name in names:
            try:
                fds[name] = os.open(self.slaves[name], os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
            except OSError:
                pass
        end = time.monotonic() + timeout
        empty_since = None
        try:
            # Bytes written to a master reach the slave's queue through the kernel's flip
            # buffer a moment later, so the queue must stay empty for a while, not just once.
            while time.monotonic() < end:
                pending = 0
                for fd in fds.values():
                    buf = fcntl.ioctl(fd, termios.FIONREAD, b"\0\0\0\0")
                    pending += struct.unpack("i", buf)[0]
                now = time.monotonic()
                if pending:
                    empty_since = None
                elif empty_since is None:
                    empty_since = now
                elif now - empty_since >= 0.3:
                    break
                time.sleep(0.02)
        finally:
            for fd in fds.values():
                os.close(fd)

    def drain_and_close(self, timeout: float = 5.0, linger: float = 0.0) -> None:
        """Waits (up to timeout s) until readers have taken every byte, lingers, hangs up."""
        try:
            self._drain(list(self.masters), timeout)
            time.sleep(linger)
        finally:
            self.close()

    def close(self) -> None:
        for m in self.masters.values():
            try:
                os.close(m)
            except OSError:
                pass
        self.masters.clear()


def play_can(iface: str, lines: bytes, speed: float, log=None,
             interface: str = "socketcan") -> int:
    """Sends the frames of candump log text onto SocketCAN interface iface with python-can
    (its canutils reader parses the log), paced by the log's timestamps. interface is the
    python-can interface (tests use "virtual")."""
    import io

    import can
    problem = socketcan_problem(iface) if interface == "socketcan" else None
    if problem:
        raise ReplayError(problem)
    reader = can.CanutilsLogReader(io.StringIO(lines.decode("ascii", "replace")))
    n = 0
    with can.Bus(interface=interface, channel=iface) as bus:
        start = time.monotonic()
        first = None
        for msg in reader:
            if first is None:
                first = msg.timestamp
            if speed > 0:
                delay = start + (msg.timestamp - first) / speed - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            bus.send(msg)
            n += 1
    if log:
        log(f"sent {n} CAN frames on {iface}")
    return n


def _write_ready(path: str, slaves: Dict[str, str]) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(slaves, f)
    os.replace(tmp, path)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="trk-replay",
        description="Play a capture (docs/capture-format.md) into pseudo-terminals, one per "
                    "source, so trackd or any serial reader reads it as from hardware; or play "
                    "candump logs onto a SocketCAN interface (python-can). Prints "
                    "'<source> <pty path>' per source once the ptys exist.")
    p.add_argument("capture", nargs="?", help="capture file (.trkcap); '-' for stdin")
    p.add_argument("--speed", type=float, default=1.0,
                   help="playback speed: 1 = recorded pace (default), 2 = twice as fast, "
                        "0 = as fast as possible")
    p.add_argument("--source", action="append", metavar="NAME",
                   help="play only this source (repeatable; default: all)")
    p.add_argument("--no-wait", action="store_true",
                   help="start at once instead of waiting until every pty has a reader")
    p.add_argument("--start-on-usr1", action="store_true",
                   help="start when this process receives SIGUSR1 instead of when the readers "
                        "open the ptys (for scripts that know when their reader is ready)")
    p.add_argument("--wait-timeout", type=float, default=None, metavar="S",
                   help="give up (exit 3) if the readers have not opened the ptys (or SIGUSR1 "
                        "has not come, with --start-on-usr1) after S seconds")
    p.add_argument("--settle", type=float, default=0.5, metavar="S",
                   help="seconds between the last reader opening its pty and the first byte "
                        "(serial libraries flush their input on open; default 0.5)")
    p.add_argument("--hold", type=float, default=5.0, metavar="S",
                   help="at the end, wait up to S seconds for readers to take every byte "
                        "before hanging up (default 5)")
    p.add_argument("--linger", type=float, default=0.0, metavar="S",
                   help="keep the ptys open S more seconds after the readers took every byte "
                        "(a sniffer that stays plugged in but quiet; default 0)")
    p.add_argument("--events", action="store_true",
                   help="play the capture's events: !close hangs the source's pty up (an "
                        "unplug; its data until the next !open is dropped), a later !open "
                        "makes a new pty (announced again, --link-dir symlink moved)")
    p.add_argument("--link-dir", metavar="DIR",
                   help="also create symlinks DIR/<source> -> pty (stable device paths for a "
                        "trackd config)")
    p.add_argument("--ready-file", metavar="FILE",
                   help="write {source: pty path} as JSON to FILE once the ptys exist")
    p.add_argument("--can", metavar="IFACE",
                   help="play sources with adapter=candump onto SocketCAN interface IFACE "
                        "instead of a pty (fails with a clear message when the kernel has no "
                        "SocketCAN)")
    p.add_argument("--candump", metavar="LOG",
                   help="play a plain candump log file (candump -l format) onto --can IFACE")
    p.add_argument("-v", "--verbose", action="store_true", help="log events and totals to stderr")
    return p


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if args.start_on_usr1:  # blocked before the ptys are announced, so none can be missed
        signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGUSR1])

    def log(msg):
        if args.verbose:
            print(f"trk-replay: {msg}", file=sys.stderr)

    try:
        if args.candump:
            if not args.can:
                raise ReplayError("--candump needs --can IFACE")
            play_can(args.can, Path(args.candump).read_bytes(), args.speed, log)
            return 0
        if not args.capture:
            raise ReplayError("give a capture file (or --candump LOG --can IFACE)")
        if args.can:
            problem = socketcan_problem(args.can)
            if problem:
                raise ReplayError(problem)
        header, records = capfile.read(args.capture)
        names = args.source or [s.name for s in header.sources]
        can_names = [s.name for s in header.sources if s.name in names and args.can
                     and s.adapter == "candump"]
        pty_names = [n for n in names if n not in can_names]
        def announce(name, path):
            print(f"{name} {path}", flush=True)
            if args.link_dir:
                link = Path(args.link_dir, name)
                tmp = link.with_name(f".{name}.new")
                if tmp.is_symlink() or tmp.exists():
                    tmp.unlink()
                tmp.symlink_to(path)
                os.replace(tmp, link)  # readers see the old or the new pty, never none
            if args.ready_file and rp:
                _write_ready(args.ready_file, dict(rp.slaves))
        rp = PtyReplay(header, records, pty_names, args.speed, events=args.events,
                       hold=args.hold, on_new_pty=announce) if pty_names else None
        slaves = rp.open() if rp else {}
        for name, path in slaves.items():
            announce(name, path)
        if args.ready_file and not rp:
            _write_ready(args.ready_file, {})
        if args.start_on_usr1:
            log("waiting for SIGUSR1")
            got = signal.sigtimedwait([signal.SIGUSR1], args.wait_timeout) \
                if args.wait_timeout is not None else signal.sigwaitinfo([signal.SIGUSR1])
            if got is None:
                print("trk-replay: timed out waiting for SIGUSR1", file=sys.stderr)
                if rp:
                    rp.close()
                return 3
        elif rp and not args.no_wait:
            log("waiting for readers to open " + ", ".join(slaves.values()))
            if not rp.wait_readers(args.wait_timeout, args.settle):
                print("trk-replay: timed out waiting for readers", file=sys.stderr)
                rp.close()
                return 3
        threads = []
        for name in can_names:
            data = b"".join(r.data for r in records if r.source_name == name and r.kind == "data")
            th = threading.Thread(target=play_can, args=(args.can, data, args.speed, log))
            th.start()
            threads.append(th)
        if rp:
            n = rp.play(log)
            log(f"wrote {n} bytes to {len(slaves)} ptys"
                + (f"; {rp.dropped} bytes of unplugged ports dropped" if rp.dropped else ""))
            rp.drain_and_close(args.hold, args.linger)
        for th in threads:
            th.join()
        return 0
    except (ReplayError, capfile.CaptureError) as e:
        print(f"trk-replay: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
