"""trk-capture: record serial ports (pyserial) into a capture file (docs/capture-format.md).

`trk-capture import LOG.csv -o F.trkcap` converts a CSV measurement log instead
(csvimport.py).

Every read is written at once with the gateway clock (microseconds) and flushed, so a
SIGINT / SIGTERM (Ctrl-C) loses nothing: the signal only sets a flag; the loop then takes
whatever the ports still hold, flushes and exits 0.  A port that goes away (unplugged, or
the replaying pty hung up) gets a `!close` record; recording ends when every port is gone,
after --duration seconds, or on the signal.
"""
from __future__ import annotations

import argparse
import datetime
import os
import selectors
import shlex
import signal
import sys
import time
from typing import Dict, List, Optional

import serial

from . import capfile

FRAMING_BYTESIZE = {"5": serial.FIVEBITS, "6": serial.SIXBITS, "7": serial.SEVENBITS,
                    "8": serial.EIGHTBITS}
FRAMING_PARITY = {"N": serial.PARITY_NONE, "E": serial.PARITY_EVEN, "O": serial.PARITY_ODD,
                  "M": serial.PARITY_MARK, "S": serial.PARITY_SPACE}
FRAMING_STOP = {"1": serial.STOPBITS_ONE, "2": serial.STOPBITS_TWO}


class CaptureSetupError(RuntimeError):
    """Bad port specification, or a port that cannot be opened."""


def parse_port_spec(spec: str, index: int) -> capfile.Source:
    """"DEVICE,adapter=A[,name=N][,ap=ID][,baud=B][,framing=8N1]" -> a header source."""
    parts = spec.split(",")
    device, opts = parts[0], {}
    for p in parts[1:]:
        if "=" not in p:
            raise CaptureSetupError(f"--port {spec}: expected key=value, got '{p}'")
        k, v = p.split("=", 1)
        if k not in ("adapter", "name", "ap", "baud", "framing"):
            raise CaptureSetupError(f"--port {spec}: unknown key '{k}' "
                                    "(adapter, name, ap, baud, framing)")
        opts[k] = v
    if not device:
        raise CaptureSetupError(f"--port {spec}: missing device path")
    if "adapter" not in opts:
        raise CaptureSetupError(f"--port {spec}: missing adapter= (see track-decode --list)")
    src = capfile.Source(name=opts.get("name", f"port{index}"), adapter=opts["adapter"],
                         device=device, framing=opts.get("framing", "8N1").upper())
    try:
        src.baud = int(opts.get("baud", "115200"))
        if "ap" in opts:
            src.ap = int(opts["ap"], 0)
    except ValueError as e:
        raise CaptureSetupError(f"--port {spec}: {e}") from None
    f = src.framing
    if len(f) != 3 or f[0] not in FRAMING_BYTESIZE or f[1] not in FRAMING_PARITY \
            or f[2] not in FRAMING_STOP:
        raise CaptureSetupError(f"--port {spec}: bad framing '{f}' (like 8N1, 7E1)")
    # The capture file's own rules for names and adapters (capfile is the reference).
    try:
        capfile.Reader("--port", stream=_one_source_header(src))
    except capfile.CaptureError as e:
        raise CaptureSetupError(f"--port {spec}: {str(e).split(': ', 1)[1]}") from None
    return src


def _one_source_header(src: capfile.Source):
    import io
    return io.BytesIO(("\n".join(capfile.Header(sources=[src]).lines()) + "\n").encode())


def open_port(src: capfile.Source) -> serial.Serial:
    f = src.framing
    try:
        return serial.Serial(port=src.device, baudrate=src.baud, bytesize=FRAMING_BYTESIZE[f[0]],
                             parity=FRAMING_PARITY[f[1]], stopbits=FRAMING_STOP[f[2]], timeout=0)
    except (serial.SerialException, OSError) as e:
        raise CaptureSetupError(f"cannot open {src.device}: {e}") from None


class Recorder:
    """Reads a set of open ports into a capfile.Writer until stopped or all ports are gone."""

    def __init__(self, writer: capfile.Writer, ports: Dict[str, serial.Serial],
                 clock=lambda: time.time_ns() // 1000):
        self.w = writer
        self.ports = dict(ports)
        self.clock = clock
        self.last_t = 0
        self.stop = False
        self.bytes = 0

    def now(self) -> int:
        # The format needs non-decreasing times; the wall clock may step back (NTP).
        self.last_t = max(self.last_t, self.clock())
        return self.last_t

    def _read(self, name: str, ser: serial.Serial, sel) -> None:
        try:
            data = ser.read(max(ser.in_waiting, 1))
        except (serial.SerialException, OSError) as e:
            self.w.event(self.now(), name, "close", str(e).replace("\n", " "))
            self.w.flush()
            sel.unregister(ser)
            ser.close()
            del self.ports[name]
            return
        if data:
            self.w.data(self.now(), name, data)
            self.w.flush()
            self.bytes += len(data)

    def run(self, duration: Optional[float] = None) -> None:
        sel = selectors.DefaultSelector()
        for name, ser in self.ports.items():
            self.w.event(self.now(), name, "open")
            sel.register(ser, selectors.EVENT_READ, name)
        self.w.flush()
        end = None if duration is None else time.monotonic() + duration
        while self.ports and not self.stop:
            timeout = 0.2 if end is None else max(0.0, min(0.2, end - time.monotonic()))
            for key, _ in sel.select(timeout):
                if key.data in self.ports:
                    self._read(key.data, key.fileobj, sel)
            if end is not None and time.monotonic() >= end:
                break
        # Stopped: whatever the ports already hold still belongs to the capture.
        for name, ser in list(self.ports.items()):
            try:
                while ser.in_waiting:
                    self._read(name, ser, sel)
                    if name not in self.ports:
                        break
            except (serial.SerialException, OSError):
                pass
        self.w.flush()
        for ser in self.ports.values():
            ser.close()


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="trk-capture",
        epilog="trk-capture import LOG.csv -o F.trkcap: convert a CSV measurement log "
               "(t,ap,tag,rssi) instead; trk-capture import --help for its options.",
        description="Record one or more serial ports into a capture file "
                    "(docs/capture-format.md): every read with the gateway time in "
                    "microseconds, the header with the sources and this exact command line. "
                    "Ctrl-C stops cleanly; nothing read is lost.")
    p.add_argument("-o", "--output", required=True, help="capture file to write ('-' = stdout)")
    p.add_argument("--port", action="append", required=True, metavar="SPEC",
                   help="DEVICE,adapter=NAME[,name=SRC][,ap=ID][,baud=B][,framing=8N1] "
                        "(repeatable; name defaults to port<i>, baud to 115200; ap is the "
                        "node id for protocols that do not name the node)")
    p.add_argument("--site", default="", help="site file the capture is recorded for (header)")
    p.add_argument("--notes", action="append", default=[], help="free text for the header "
                   "(repeatable)")
    p.add_argument("--duration", type=float, default=None, metavar="S",
                   help="stop after S seconds (default: until Ctrl-C or all ports gone)")
    p.add_argument("--time-scale", type=float, default=1.0, metavar="X",
                   help="recorded times advance X times as fast as the wall clock (record a "
                        "replay played at --speed X at its original pace; default 1)")
    p.add_argument("--time-origin", type=float, default=None, metavar="T",
                   help="time of the start [s since epoch] (default: the wall clock)")
    p.add_argument("-q", "--quiet", action="store_true", help="no summary on stderr")
    return p


def scaled_clock(origin_s: Optional[float], scale: float):
    """A clock in microseconds: origin + scale * (monotonic time elapsed since now)."""
    origin_us = time.time_ns() // 1000 if origin_s is None else int(round(origin_s * 1e6))
    if origin_s is None and scale == 1.0:
        return lambda: time.time_ns() // 1000
    t0 = time.monotonic_ns()
    return lambda: origin_us + int((time.monotonic_ns() - t0) * scale) // 1000


def main(argv: Optional[List[str]] = None) -> int:
    raw = sys.argv[1:] if argv is None else list(argv)
    if raw[:1] == ["import"]:
        from . import csvimport  # the CSV log import: no serial ports involved
        return csvimport.main(raw[1:])
    args = build_parser().parse_args(raw)
    if args.time_scale <= 0:
        print("trk-capture: --time-scale must be > 0", file=sys.stderr)
        return 2
    try:
        sources = [parse_port_spec(s, i) for i, s in enumerate(args.port)]
        names = [s.name for s in sources]
        if len(set(names)) != len(names):
            raise CaptureSetupError("two --port options have the same name=")
        ports = {s.name: open_port(s) for s in sources}
    except CaptureSetupError as e:
        print(f"trk-capture: {e}", file=sys.stderr)
        return 2
    header = capfile.Header(
        created=(datetime.datetime.now(datetime.timezone.utc) if args.time_origin is None else
                 datetime.datetime.fromtimestamp(args.time_origin, datetime.timezone.utc))
        .strftime("%Y-%m-%dT%H:%M:%SZ"),
        command=shlex.join(["trk-capture"] + raw), site=args.site, notes=args.notes,
        sources=sources)
    try:
        out = sys.stdout if args.output == "-" else open(args.output, "w", encoding="utf-8",
                                                          newline="\n")
    except OSError as e:
        print(f"trk-capture: cannot write {args.output}: {e.strerror}", file=sys.stderr)
        for ser in ports.values():
            ser.close()
        return 2
    rec = Recorder(capfile.Writer(out, header), ports,
                   scaled_clock(args.time_origin, args.time_scale))

    def on_signal(signum, frame):
        rec.stop = True
    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        rec.run(args.duration)
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        rec.w.close()
        if out is not sys.stdout:
            out.close()
    if not args.quiet:
        print(f"trk-capture: {rec.bytes} bytes from {len(sources)} ports -> {args.output}",
              file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
