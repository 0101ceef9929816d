"""Reader and writer of the capture format (docs/capture-format.md).

The lines are parsed and written by trackd's own line codec (daemon/capture/capline.h,
libtrkd_capline.so, through cffi), so a file written here reads the same in trackd, a file
written by trackd reads the same here, every error message is the C reader's, and a capture
read and written back is byte-identical. This module does the file handling and keeps what the
C header struct does not: whole header values and the keys the format leaves to its writers
(`extra`, e.g. the simulator's `entity:` lines). Times are integer microseconds (never floats),
as in C: a float second cannot hold 1700000000.123456 exactly.

    with capfile.Reader("walk.trkcap") as r:
        print(r.header.sources)
        for rec in r:
            ...
"""
from __future__ import annotations

import dataclasses
import os
from typing import IO, Iterator, List, Optional, Tuple, Union

import cffi

from . import build

VERSION = 1
MAX_SOURCES = 64
NAME_MAX = 32          # bytes including the C terminator: names have 1..31 characters
LINE_MAX = 4096
CHUNK = 64             # writers put at most this many data bytes on one line
EVENTS = ("open", "close", "error")

# trk_status_t values (libtrack/include/trk/status.h) carried by CaptureError.status.
TRK_E_NOMEM = -2
TRK_E_RANGE = -3
TRK_E_FORMAT = -4
TRK_E_VERSION = -5
TRK_E_IO = -10

# daemon/capture/capture_types.h and capline.h; checked against the library's own sizes at
# load time (trkd_capline_abi_sizeof), so a drift is an error, not corrupted memory.
CDEF = f"""
typedef int trk_status_t;
typedef struct trkd_capture_source {{
    char name[{NAME_MAX}]; char adapter[{NAME_MAX}]; uint32_t ap; int has_ap; char device[256];
    uint32_t baud; char framing[8];
}} trkd_capture_source_t;
typedef struct trkd_capture_header {{
    int version; char created[64]; char command[1024]; char site[256]; char notes[1024];
    unsigned n_sources; trkd_capture_source_t sources[{MAX_SOURCES}];
}} trkd_capture_header_t;
typedef struct trkd_capture_rec {{
    int64_t t_us; unsigned source; int kind; size_t len; uint8_t data[{LINE_MAX // 2}];
    char event[16]; char text[256]; unsigned long line;
}} trkd_capture_rec_t;
int trkd_capline_is_magic(const char *line);
trk_status_t trkd_capline_magic(const char *line, int *version, char *what, size_t whatlen);
trk_status_t trkd_capline_header(trkd_capture_header_t *h, char *line, int *other, size_t *key_off,
                                 size_t *val_off, char *what, size_t whatlen);
trk_status_t trkd_capline_record(const trkd_capture_header_t *h, char *line, int64_t last_t_us,
                                 trkd_capture_rec_t *rec, char *what, size_t whatlen);
trk_status_t trkd_capline_time(const char *text, int64_t *t_us);
trk_status_t trkd_capline_time_text(int64_t t_us, char *buf, size_t cap);
trk_status_t trkd_capline_header_text(const trkd_capture_header_t *h, int with_sources, char *buf,
                                      size_t cap, size_t *len);
trk_status_t trkd_capline_source_text(const trkd_capture_source_t *s, char *buf, size_t cap, size_t *len);
trk_status_t trkd_capline_field_text(const char *key, const char *value, char *buf, size_t cap,
                                     size_t *len);
trk_status_t trkd_capline_data_text(int64_t t_us, const char *src, const uint8_t *data, size_t len,
                                    char *buf, size_t cap, size_t *out_len);
trk_status_t trkd_capline_event_text(int64_t t_us, const char *src, const char *event,
                                     const char *text, char *buf, size_t cap, size_t *out_len);
size_t trkd_capline_abi_sizeof(const char *name);
"""
WHAT_MAX = LINE_MAX + 128   # TRKD_CAPLINE_WHAT_MAX

_ffi: Optional[cffi.FFI] = None
_lib = None


def _load():
    global _ffi, _lib
    if _lib is None:
        ffi, lib = build.load_library(CDEF, "daemon", "capture", "libtrkd_capline.so")
        for name, ctype in (("header", "trkd_capture_header_t"), ("source", "trkd_capture_source_t"),
                            ("rec", "trkd_capture_rec_t")):
            if lib.trkd_capline_abi_sizeof(name.encode()) != ffi.sizeof(ctype):
                raise RuntimeError(f"libtrkd_capline.so: {ctype} is {lib.trkd_capline_abi_sizeof(name.encode())}"
                                   f" bytes, trktools.capfile declares {ffi.sizeof(ctype)}: rebuild"
                                   " or update capfile.CDEF")
        _ffi, _lib = ffi, lib
    return _ffi, _lib


def _text(fn, *args) -> str:
    """Calls a capline *_text function (..., buf, cap, &len) with a buffer that fits."""
    ffi, _ = _load()
    n = ffi.new("size_t *")
    cap = 256
    while True:
        buf = ffi.new("char[]", cap)
        st = fn(*args, buf, cap, n)
        if st == 0:
            return ffi.unpack(buf, n[0]).decode("utf-8", "surrogateescape")
        if st != TRK_E_NOMEM:
            raise ValueError(f"cannot write this capture line (status {st})")
        cap = n[0] + 1


def _enc(s: str) -> bytes:
    return s.encode("utf-8", "surrogateescape")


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
        """The `# source:` line (trkd_capline_source_text())."""
        ffi, lib = _load()
        c = ffi.new("trkd_capture_source_t *")
        for field, value in (("name", self.name), ("adapter", self.adapter), ("device", self.device),
                             ("framing", self.framing)):
            raw = _enc(value)
            if len(raw) >= len(getattr(c, field)):
                raise ValueError(f"source {self.name}: {field} '{value}' is longer than "
                                 f"{len(getattr(c, field)) - 1} bytes")
            setattr(c, field, raw)
        if self.ap is not None:
            c.ap, c.has_ap = self.ap, 1
        c.baud = self.baud
        return _text(lib.trkd_capline_source_text, c).rstrip("\n")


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
        """The header's lines: the magic, created, command, site, notes, the extra keys, the
        sources (each made by the line codec, values whole)."""
        ffi, lib = _load()
        out = [_text(lib.trkd_capline_header_text, ffi.new("trkd_capture_header_t *"), 0)]
        fields = [(k, getattr(self, k)) for k in ("created", "command", "site") if getattr(self, k)]
        for k, v in fields + [("notes", n) for n in self.notes] + list(self.extra):
            try:
                out.append(_text(lib.trkd_capline_field_text, _enc(k), _enc(v)))
            except ValueError:
                raise ValueError(f"header key {k!r}: not writable as '# key: value' (empty, a "
                                 "newline, or ': ' in the key)") from None
        out += [s.line() + "\n" for s in self.sources]
        return [ln.rstrip("\n") for ln in out]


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
    ffi, lib = _load()
    buf = ffi.new("char[32]")
    lib.trkd_capline_time_text(t_us, buf, 32)
    return ffi.string(buf).decode()


def parse_time(s: str) -> Optional[int]:
    """"1700000000.123456" -> microseconds, or None (trkd_capline_time())."""
    ffi, lib = _load()
    out = ffi.new("int64_t *")
    return int(out[0]) if lib.trkd_capline_time(_enc(s), out) == 0 else None


class Reader:
    """Reads a capture: the header at construction, then records by iteration.

    path may be "-" for stdin; stream (a binary file object) overrides opening path, which
    is then only used in messages.  Raises CaptureError naming file:line on the first error.
    """

    def __init__(self, path: Union[str, os.PathLike], stream: Optional[IO[bytes]] = None):
        self.path = str(path)
        self.line = 0
        self._last_t = 0
        self._pending: Optional[bytes] = None
        self._owns = False
        self._ffi, self._lib = _load()
        self._c = self._ffi.new("trkd_capture_header_t *")
        self._rec = self._ffi.new("trkd_capture_rec_t *")
        self._what = self._ffi.new("char[]", WHAT_MAX)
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

    def _c_fail(self, status: int) -> CaptureError:
        return self._fail(self._ffi.string(self._what).decode("utf-8", "surrogateescape"), status)

    def _read_line(self) -> Optional[bytes]:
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
        if b"\0" in raw:
            raise self._fail(f"NUL byte at column {raw.index(0) + 1} (a binary file, or a disk error?)")
        if raw.endswith(b"\r"):
            raw = raw[:-1]
        return raw

    def _read_header(self) -> None:
        first = self._read_line()
        if self.line == 0:
            self.line = 1
        v = self._ffi.new("int *")
        st = self._lib.trkd_capline_magic(first or b"", v, self._what, WHAT_MAX)
        if st != 0:
            raise self._c_fail(st)
        self.header.version = v[0]
        while True:
            ln = self._read_line()
            if ln is None:
                break
            if ln.startswith(b"#"):
                self._header_line(ln)
                continue
            if ln == b"":
                continue
            self._pending = ln
            break
        c = self._c
        self.header.sources = [Source(name=self._ffi.string(s.name).decode(),
                                      adapter=self._ffi.string(s.adapter).decode(),
                                      ap=int(s.ap) if s.has_ap else None,
                                      device=self._ffi.string(s.device).decode("utf-8", "surrogateescape"),
                                      baud=int(s.baud),
                                      framing=self._ffi.string(s.framing).decode())
                               for s in self._ffi.unpack(c.sources, c.n_sources)]

    def _header_line(self, ln: bytes) -> None:
        buf = self._ffi.new("char[]", ln)
        other = self._ffi.new("int *")
        ko, vo = self._ffi.new("size_t *"), self._ffi.new("size_t *")
        st = self._lib.trkd_capline_header(self._c, buf, other, ko, vo, self._what, WHAT_MAX)
        if st != 0:
            raise self._c_fail(st)
        if not vo[0]:
            return            # a plain comment
        key = self._ffi.string(buf + ko[0]).decode("utf-8", "surrogateescape")
        val = ln[vo[0]:].decode("utf-8", "surrogateescape")   # whole, not cut at the C size
        h = self.header
        if other[0]:
            h.extra.append((key, val))
        elif key == "notes":
            h.notes.append(val)
        elif key in ("created", "command", "site"):
            setattr(h, key, val)

    def _record(self, ln: bytes) -> Record:
        rec = self._rec
        st = self._lib.trkd_capline_record(self._c, self._ffi.new("char[]", ln), self._last_t, rec,
                                           self._what, WHAT_MAX)
        if st != 0:
            raise self._c_fail(st)
        self._last_t = int(rec.t_us)
        out = Record(t_us=int(rec.t_us), source=int(rec.source),
                     source_name=self.header.sources[rec.source].name,
                     kind="event" if rec.kind else "data", line=self.line)
        if rec.kind:
            out.event = self._ffi.string(rec.event).decode()
            out.text = self._ffi.string(rec.text).decode("utf-8", "surrogateescape")
        else:
            out.data = self._ffi.buffer(rec.data, rec.len)[:]
        return out

    # -- public -----------------------------------------------------------------------------
    def __iter__(self) -> Iterator[Record]:
        while True:
            if self._pending is not None:
                ln, self._pending = self._pending, None
            else:
                ln = self._read_line()
                if ln is None:
                    return
            if ln.startswith(b"#") or ln == b"":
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


def read(path: Union[str, os.PathLike]) -> Tuple[Header, List[Record]]:
    """The whole capture: (header, records)."""
    with Reader(path) as r:
        return r.header, list(r)


class Writer:
    """Writes a capture exactly as the C writer does (header, then records in call order),
    every line made by the line codec.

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
        _, lib = _load()
        self._f.write(_text(lib.trkd_capline_data_text, t_us, _enc(src), bytes(data), len(data)))

    def event(self, t_us: int, src: str, event: str, text: str = "") -> None:
        """An event record: event is "open", "close" or "error"."""
        self._check(t_us, src)
        if event not in EVENTS:
            raise ValueError(f"unknown event '{event}' (open, close, error)")
        _, lib = _load()
        self._f.write(_text(lib.trkd_capline_event_text, t_us, _enc(src), _enc(event), _enc(text)))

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
