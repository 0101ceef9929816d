"""Reader and writer of the capture format (docs/capture-format.md), in Python.

It follows daemon/capture/capture.c rule for rule and message for message, so a file written
here reads the same in trackd, a file written by trackd reads the same here, and a capture
read and written back is byte-identical.  Times are integer microseconds (never floats), for
the same reason as in C: a float second cannot hold 1700000000.123456 exactly.

    with capfile.Reader("walk.trkcap") as r:
        print(r.header.sources)
        for rec in r:
            ...
"""
from __future__ import annotations

import dataclasses
import os
import re
from typing import IO, Iterator, List, Optional, Tuple, Union

VERSION = 1
MAX_SOURCES = 64
NAME_MAX = 32          # bytes including the C terminator: names have 1..31 characters
LINE_MAX = 4096
CHUNK = 64             # writers put at most this many data bytes on one line
EVENTS = ("open", "close", "error")

# trk_status_t values (libtrack/include/trk/status.h) carried by CaptureError.status.
TRK_E_RANGE = -3
TRK_E_FORMAT = -4
TRK_E_VERSION = -5
TRK_E_IO = -10

_NAME_RE = re.compile(r"[A-Za-z0-9_.:\-]{1,31}\Z")


class CaptureError(Exception):
    """A capture that cannot be read: str() is "file:line: what" exactly as the C reader says."""

    def __init__(self, message: str, status: int = TRK_E_FORMAT, path: str = "", line: int = 0):
        super().__init__(message)
        self.status = status
        self.path = path
        self.line = line


@dataclasses.dataclass
class Source:
    """One `# source:` line. ap is None when the port has no fixed AP id."""
    name: str
    adapter: str
    ap: Optional[int] = None
    device: str = ""
    baud: int = 0
    framing: str = ""

    def line(self) -> str:
        s = f"# source: {self.name} adapter={self.adapter}"
        if self.ap is not None:
            s += f" ap={self.ap}"
        if self.device:
            s += f" device={self.device}"
        if self.baud:
            s += f" baud={self.baud}"
        if self.framing:
            s += f" framing={self.framing}"
        return s


@dataclasses.dataclass
class Header:
    """The header. `extra` keeps keys the format does not define (written before the sources,
    ignored by the C reader), e.g. the simulator's `entity:` lines."""
    version: int = VERSION
    created: str = ""
    command: str = ""
    site: str = ""
    notes: List[str] = dataclasses.field(default_factory=list)
    sources: List[Source] = dataclasses.field(default_factory=list)
    extra: List[Tuple[str, str]] = dataclasses.field(default_factory=list)

    def find_source(self, name: str) -> int:
        """Index of the source called name, or -1 (trkd_capture_find_source())."""
        for i, s in enumerate(self.sources):
            if s.name == name:
                return i
        return -1

    def lines(self) -> List[str]:
        out = [f"# trk-capture {VERSION}"]
        if self.created:
            out.append(f"# created: {self.created}")
        if self.command:
            out.append(f"# command: {self.command}")
        if self.site:
            out.append(f"# site: {self.site}")
        for n in self.notes:
            out.append(f"# notes: {n}")
        for k, v in self.extra:
            out.append(f"# {k}: {v}")
        out.extend(s.line() for s in self.sources)
        return out


@dataclasses.dataclass
class Record:
    """One record: kind "data" (data holds the bytes) or "event" (event, text)."""
    t_us: int
    source: int
    source_name: str
    kind: str
    data: bytes = b""
    event: str = ""
    text: str = ""
    line: int = 0


def format_time(t_us: int) -> str:
    """Microseconds since the epoch as the format writes them: seconds with 6 decimals."""
    if t_us < 0:
        raise ValueError("capture times are never negative")
    return f"{t_us // 1000000}.{t_us % 1000000:06d}"


def parse_time(s: str) -> Optional[int]:
    """"1700000000.123456" -> microseconds, or None (same rules as the C parse_time())."""
    m = re.fullmatch(r"([0-9]{1,12})(?:\.([0-9]{1,6}))?", s)
    if not m:
        return None
    frac = (m.group(2) or "").ljust(6, "0")
    return int(m.group(1)) * 1000000 + int(frac)


def _strtoul0(v: str) -> Optional[int]:
    """strtoul(v, &end, 0) with the C reader's checks; None when it would reject v.
    Negative values are rejected as on a 64-bit host (where "-1" exceeds UINT32_MAX)."""
    m = re.fullmatch(r"\s*([+-]?)(0[xX][0-9a-fA-F]+|0[0-7]*|[1-9][0-9]*)", v)
    if not m:
        return None
    body = m.group(2)
    if body[:2].lower() == "0x":
        n = int(body[2:], 16)
    elif body.startswith("0"):
        n = int(body, 8)
    else:
        n = int(body)
    if m.group(1) == "-" and n:
        return None
    return n


def _strtol_version(v: str) -> Optional[int]:
    m = re.fullmatch(r"\s*([+-]?[0-9]+)", v)
    return int(m.group(1)) if m else None


class Reader:
    """Reads a capture: the header at construction, then records by iteration.

    path may be "-" for stdin; stream (a binary file object) overrides opening path, which
    is then only used in messages.  Raises CaptureError naming file:line on the first error.
    """

    def __init__(self, path: Union[str, os.PathLike], stream: Optional[IO[bytes]] = None):
        self.path = str(path)
        self.line = 0
        self._last_t = 0
        self._pending: Optional[str] = None
        self._owns = False
        if stream is not None:
            self._f = stream
        elif self.path == "-":
            import sys
            self._f = sys.stdin.buffer
            self.path = "<stdin>"
        else:
            try:
                self._f = open(self.path, "rb")
            except OSError as e:
                raise CaptureError(f"{self.path}: cannot open: {os.strerror(e.errno or 0)}",
                                   TRK_E_IO, self.path, 0) from None
            self._owns = True
        self.header = Header()
        try:
            self._read_header()
        except CaptureError:
            self.close()
            raise

    # -- plumbing ---------------------------------------------------------------------------
    def _fail(self, what: str, status: int = TRK_E_FORMAT) -> CaptureError:
        return CaptureError(f"{self.path}:{self.line}: {what}", status, self.path, self.line)

    def _read_line(self) -> Optional[str]:
        raw = self._f.readline(LINE_MAX + 2)
        if not raw:
            return None
        self.line += 1
        if raw.endswith(b"\n"):
            raw = raw[:-1]
        elif len(raw) > LINE_MAX:
            while True:  # skip the rest of the over-long line, as the C reader does
                more = self._f.readline(65536)
                if not more or more.endswith(b"\n"):
                    break
            raise self._fail(f"line longer than {LINE_MAX} characters")
        if len(raw) > LINE_MAX:
            raise self._fail(f"line longer than {LINE_MAX} characters")
        if raw.endswith(b"\r"):
            raw = raw[:-1]
        return raw.decode("utf-8", "surrogateescape")

    def _read_header(self) -> None:
        first = self._read_line()
        if first is None or not first.startswith("# trk-capture "):
            if self.line == 0:
                self.line = 1
            raise self._fail("not a capture file (first line must be '# trk-capture 1')")
        vtext = first[len("# trk-capture "):]
        v = _strtol_version(vtext)
        if v is None:
            raise self._fail(f"bad version '{vtext}'")
        if v != VERSION:
            raise self._fail(f"capture version {v} is not supported (this reader reads {VERSION})",
                             TRK_E_VERSION)
        self.header.version = v
        while True:
            ln = self._read_line()
            if ln is None:
                return
            if ln.startswith("#"):
                self._header_line(ln)
                continue
            if ln == "":
                continue
            self._pending = ln
            return

    def _header_line(self, ln: str) -> None:
        p = ln[1:].lstrip(" ")
        colon = p.find(": ")
        if colon < 0:
            return
        key, val = p[:colon], p[colon + 2:]
        h = self.header
        if key == "created":
            h.created = val
        elif key == "command":
            h.command = val
        elif key == "site":
            h.site = val
        elif key == "notes":
            h.notes.append(val)
        elif key == "source":
            self._source(val)
        else:
            h.extra.append((key, val))

    def _source(self, val: str) -> None:
        h = self.header
        if len(h.sources) >= MAX_SOURCES:
            raise self._fail(f"more than {MAX_SOURCES} sources", TRK_E_RANGE)
        toks = [t for t in re.split(r"[ \t]", val) if t]
        name = toks[0] if toks else ""
        if not _NAME_RE.match(name):
            raise self._fail(f"source: bad or missing name '{name}'")
        if h.find_source(name) >= 0:
            raise self._fail(f"source: duplicate name '{name}'")
        s = Source(name=name, adapter="")
        for tok in toks[1:]:
            if "=" not in tok:
                raise self._fail(f"source {name}: expected key=value, got '{tok}'")
            k, v = tok.split("=", 1)
            if k == "adapter":
                if not _NAME_RE.match(v):
                    raise self._fail(f"source {name}: bad adapter name '{v}'")
                s.adapter = v
            elif k == "ap":
                ap = _strtoul0(v)
                if ap is None or ap > 0xFFFFFFFF:
                    raise self._fail(f"source {name}: bad ap '{v}'")
                s.ap = ap
            elif k == "device":
                s.device = v
            elif k == "baud":
                b = int(v) if re.fullmatch(r"\s*\+?[0-9]+", v) else None
                if b is None or b == 0 or b > 100000000:
                    raise self._fail(f"source {name}: bad baud '{v}'")
                s.baud = b
            elif k == "framing":
                s.framing = v
        if not s.adapter:
            raise self._fail(f"source {name}: missing adapter=")
        h.sources.append(s)

    def _record(self, ln: str) -> Record:
        sp1 = ln.find(" ")
        if sp1 < 0:
            raise self._fail("expected '<time> <source> <payload>'")
        ttext = ln[:sp1]
        t_us = parse_time(ttext)
        if t_us is None:
            raise self._fail(f"bad time '{ttext}' (seconds with up to 6 decimals)")
        if t_us < self._last_t:
            raise self._fail(f"time goes back ({ttext} s is before the previous record)")
        rest = ln[sp1 + 1:]
        sp2 = rest.find(" ")
        if sp2 < 0:
            raise self._fail(f"missing payload after source '{rest}'")
        name = rest[:sp2]
        src = self.header.find_source(name)
        if src < 0:
            raise self._fail(f"source '{name}' is not declared in the header")
        payload = rest[sp2 + 1:]
        rec = Record(t_us=t_us, source=src, source_name=name, kind="data", line=self.line)
        if payload.startswith("!"):
            ev, _, text = payload.partition(" ")
            if ev[1:] not in EVENTS:
                raise self._fail(f"unknown event '{ev}' (open, close, error)")
            rec.kind, rec.event, rec.text = "event", ev[1:], text
        else:
            n = len(payload)
            if n == 0 or n % 2:
                raise self._fail("data must be an even, non-zero number of hex digits")
            base = sp1 + 1 + sp2 + 1  # column offset of the payload in the line
            for i in range(0, n, 2):
                hi, lo = payload[i] in _HEX, payload[i + 1] in _HEX
                if not hi or not lo:
                    raise self._fail(f"bad hex digit at column {base + i + (1 if not hi else 2)}")
            rec.data = bytes.fromhex(payload)
        self._last_t = t_us
        return rec

    # -- public -----------------------------------------------------------------------------
    def __iter__(self) -> Iterator[Record]:
        while True:
            if self._pending is not None:
                ln, self._pending = self._pending, None
            else:
                ln = self._read_line()
                if ln is None:
                    return
            if ln.startswith("#") or ln == "":
                continue
            yield self._record(ln)

    def close(self) -> None:
        if self._owns and self._f:
            self._f.close()
        self._owns = False

    def __enter__(self) -> "Reader":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


_HEX = frozenset("0123456789abcdefABCDEF")


def read(path: Union[str, os.PathLike]) -> Tuple[Header, List[Record]]:
    """The whole capture: (header, records)."""
    with Reader(path) as r:
        return r.header, list(r)


class Writer:
    """Writes a capture exactly as the C writer does (header, then records in call order).

    f is a text file object (opened with newline="\\n") or a path; every record is flushed
    by flush() or close(), and by the caller at any time (capture flushes on every read so a
    SIGINT loses nothing).
    """

    def __init__(self, f: Union[str, os.PathLike, IO[str]], header: Header):
        if isinstance(f, (str, os.PathLike)):
            self._f: IO[str] = open(f, "w", encoding="utf-8", newline="\n",
                                    errors="surrogateescape")
            self._owns = True
        else:
            self._f = f
            self._owns = False
        self.header = header
        self._names = {s.name for s in header.sources}
        self._f.write("\n".join(header.lines()) + "\n")

    def _check(self, t_us: int, src: str) -> None:
        if src not in self._names:
            raise ValueError(f"source '{src}' is not declared in the header")
        if t_us < 0:
            raise ValueError("capture times are never negative")

    def data(self, t_us: int, src: str, data: bytes) -> None:
        """Bytes of source src read at gateway time t_us, split into lines of CHUNK bytes."""
        self._check(t_us, src)
        if not data:
            raise ValueError("a data record needs at least one byte")
        ts = format_time(t_us)
        for off in range(0, len(data), CHUNK):
            self._f.write(f"{ts} {src} {bytes(data[off:off + CHUNK]).hex()}\n")

    def event(self, t_us: int, src: str, event: str, text: str = "") -> None:
        """An event record: event is "open", "close" or "error"."""
        self._check(t_us, src)
        if event not in EVENTS:
            raise ValueError(f"unknown event '{event}' (open, close, error)")
        self._f.write(f"{format_time(t_us)} {src} !{event}" + (f" {text}" if text else "") + "\n")

    def record(self, rec: Record) -> None:
        """Writes a record read from another capture."""
        name = self.header.sources[rec.source].name
        if rec.kind == "event":
            self.event(rec.t_us, name, rec.event, rec.text)
        else:
            self.data(rec.t_us, name, rec.data)

    def flush(self) -> None:
        self._f.flush()

    def close(self) -> None:
        self._f.flush()
        if self._owns:
            self._f.close()
            self._owns = False

    def __enter__(self) -> "Writer":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def source_streams(records: List[Record], header: Header) -> dict:
    """Concatenated data bytes of every source, by name (what a reader of each port sees)."""
    out = {s.name: bytearray() for s in header.sources}
    for r in records:
        if r.kind == "data":
            out[r.source_name] += r.data
    return {k: bytes(v) for k, v in out.items()}
