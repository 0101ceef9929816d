"""cffi bindings (ABI mode) of libtrka.so: the adapters' decoders and encoders.

The simulator writes captures in any adapter's wire format by calling the C encoders, and
the tools decode captures with the C parsers, so Python never reimplements a wire format.

    frames = trka.decode("sensniff", data)
    raw = trka.encode("nrf", trka.Frame(tag=0x1001, rssi_dbm=-60, seq=3))
"""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Optional, Tuple

import cffi

from . import build

CDEF = """
typedef int trk_status_t;
typedef struct trka_frame {
    uint64_t tag; int64_t t; float rssi_dbm; uint32_t ap; uint16_t pan;
    uint8_t tag_mode; uint8_t seq; uint8_t lqi; uint8_t channel; uint8_t t_kind;
    uint8_t has_ap; uint8_t has_seq; uint8_t has_lqi; uint8_t has_channel; uint8_t has_pan;
} trka_frame_t;
typedef struct trka_counters {
    uint64_t frames_good; uint64_t frames_bad; uint64_t frames_ignored; uint64_t bytes_skipped;
} trka_counters_t;
typedef struct trka_adapter trka_adapter_t;
typedef struct trka_parser trka_parser_t;
typedef void (*trka_frame_fn)(void *user, const trka_frame_t *frame);

const trka_adapter_t *trka_adapter_find(const char *name);
size_t trka_adapter_count(void);
const trka_adapter_t *trka_adapter_at(size_t i);
const char *trka_adapter_name(const trka_adapter_t *a);
const char *trka_adapter_description(const trka_adapter_t *a);
trk_status_t trka_parser_init(trka_parser_t *p, const trka_adapter_t *a, trka_frame_fn on_frame,
                              void *user);
trk_status_t trka_parser_set_options(trka_parser_t *p, uint32_t options);
trk_status_t trka_parser_set_channel(trka_parser_t *p, uint8_t channel);
trk_status_t trka_parser_feed(trka_parser_t *p, const uint8_t *data, size_t len);
trk_status_t trka_parser_finish(trka_parser_t *p);
trk_status_t trka_parser_counters(const trka_parser_t *p, trka_counters_t *out);
trk_status_t trka_encode(const trka_adapter_t *a, const trka_frame_t *frame, uint8_t *out,
                         size_t cap, size_t *out_len);
const char *trka_csv_header(void);
size_t trka_parser_size(void);
trk_status_t trka_tag_format(uint64_t tag, uint8_t mode, char *buf, size_t cap);
trk_status_t trka_tag_format_id(uint64_t id, char *buf, size_t cap);
trk_status_t trka_tag_parse(const char *s, size_t n, unsigned flags, uint64_t *tag,
                            uint8_t *mode);
"""

ENCODE_CAP = 4096        # >= TRKA_BUF_SIZE, which "always suffices"

T_NONE, T_DEVICE, T_UNIX = 0, 1, 2
ADDR_SHORT, ADDR_BLE, ADDR_EXT = 16, 48, 64
TAG_LOOSE = 1            # trka_tag_parse(): also decimal and 0x + 5..15 digits (CSV logs)
_TAG_TEXT_MAX = 19
OPT_NO_FCS, OPT_KEEP_BAD_CRC = 1, 2



class TrkaError(RuntimeError):
    """A libtrka call failed; status is the trk_status_t value."""

    def __init__(self, call: str, status: int):
        super().__init__(f"{call}: {status_str(status)} ({status})")
        self.status = status


_ffi: Optional[cffi.FFI] = None
_lib = None


def _load():
    global _ffi, _lib
    if _lib is None:
        _ffi, _lib = build.load_library(CDEF, "firmware-adapters", "libtrka.so")
    return _ffi, _lib


def parser_size() -> int:
    """sizeof(trka_parser_t) of the loaded libtrka.so (trka_parser_size()): the handle is
    opaque in the declarations above because its size follows the library's compile-time
    options (TRKA_BUF_SIZE), so only the library can say how much memory it needs."""
    _, lib = _load()
    return int(lib.trka_parser_size())


def status_str(st: int) -> str:
    """trk_status_str() of libtrack.so (the one wording of every status), or the number."""
    global _status_lib
    try:
        if _status_lib is None:
            ffi = cffi.FFI()
            ffi.cdef("const char *trk_status_str(int st);")
            _status_lib = (ffi, ffi.dlopen(str(build.need(build.artefact("libtrack", "libtrack.so"),
                                                           "libtrack.so"))))
        ffi, lib = _status_lib
        return ffi.string(lib.trk_status_str(st)).decode()
    except (OSError, build.MissingBuild):
        return f"status {st}"


_status_lib = None


@dataclasses.dataclass
class Frame:
    """trka_frame_t in Python (field names as in trka/frame.h; None = absent)."""
    tag: int
    rssi_dbm: float
    tag_mode: int = ADDR_SHORT
    ap: Optional[int] = None
    seq: Optional[int] = None
    lqi: Optional[int] = None
    channel: Optional[int] = None
    pan: Optional[int] = None
    t: int = 0
    t_kind: int = T_NONE

    def to_c(self):
        ffi, _ = _load()
        f = ffi.new("trka_frame_t *")
        f.tag, f.rssi_dbm, f.tag_mode = self.tag, self.rssi_dbm, self.tag_mode
        f.t, f.t_kind = self.t, self.t_kind
        for name in ("ap", "seq", "lqi", "channel", "pan"):
            v = getattr(self, name)
            if v is not None:
                setattr(f, name, v)
                setattr(f, "has_" + name, 1)
        return f

    @classmethod
    def from_c(cls, f) -> "Frame":
        def opt(name):
            return getattr(f, name) if getattr(f, "has_" + name) else None
        return cls(tag=int(f.tag), rssi_dbm=float(f.rssi_dbm), tag_mode=int(f.tag_mode),
                   ap=opt("ap"), seq=opt("seq"), lqi=opt("lqi"), channel=opt("channel"),
                   pan=opt("pan"), t=int(f.t), t_kind=int(f.t_kind))


def tag_text(tag: int, mode: Optional[int] = None) -> str:
    """The one text form of a tag (trka/tag.h): 0x11f4, 0x00124b0001020304, aa:bb:cc:dd:ee:ff.
    Without mode (an id whose mode is not known): short when it fits 16 bits, else extended."""
    ffi, lib = _load()
    buf = ffi.new("char[]", _TAG_TEXT_MAX)
    st = (lib.trka_tag_format_id(tag, buf, _TAG_TEXT_MAX) if mode is None
          else lib.trka_tag_format(tag, mode, buf, _TAG_TEXT_MAX))
    if st != 0:
        raise TrkaError("trka_tag_format", st)
    return ffi.string(buf).decode()


def parse_tag(text: str, loose: bool = False) -> Tuple[int, int]:
    """(tag, mode) of a tag address in any form trka_tag_parse() accepts; ValueError if none."""
    ffi, lib = _load()
    raw = text.encode()
    tag, mode = ffi.new("uint64_t *"), ffi.new("uint8_t *")
    if lib.trka_tag_parse(raw, len(raw), TAG_LOOSE if loose else 0, tag, mode) != 0:
        raise ValueError(f"'{text}' is not a tag address")
    return int(tag[0]), int(mode[0])


def _adapter(name: str):
    ffi, lib = _load()
    a = lib.trka_adapter_find(name.encode())
    if a == ffi.NULL:
        raise KeyError(f"unknown adapter '{name}' (known: {', '.join(n for n, _ in adapters())})")
    return a


def adapters() -> List[Tuple[str, str]]:
    """(name, description) of every adapter libtrka knows, in its order."""
    ffi, lib = _load()
    out = []
    for i in range(lib.trka_adapter_count()):
        a = lib.trka_adapter_at(i)
        out.append((ffi.string(lib.trka_adapter_name(a)).decode(),
                    ffi.string(lib.trka_adapter_description(a)).decode()))
    return out


def encode(adapter: str, frame: Frame) -> bytes:
    """The bytes that adapter's sniffer / node would send for frame (trka_encode())."""
    ffi, lib = _load()
    out = ffi.new("uint8_t[]", ENCODE_CAP)
    n = ffi.new("size_t *")
    st = lib.trka_encode(_adapter(adapter), frame.to_c(), out, ENCODE_CAP, n)
    if st != 0:
        raise TrkaError(f"trka_encode({adapter})", st)
    return bytes(ffi.buffer(out, n[0]))


def csv_header() -> str:
    """The header line the csv encoder writes rows for."""
    ffi, lib = _load()
    return ffi.string(lib.trka_csv_header()).decode()


class Parser:
    """A streaming parser of one adapter: feed() any chunks, get the frames decoded so far."""

    def __init__(self, adapter: str, options: int = 0, channel: Optional[int] = None):
        ffi, lib = _load()
        self.adapter = adapter
        # uint64_t words: the handle must be aligned for uint64_t (trka/adapter.h)
        self._mem = ffi.new("uint64_t[]", max(1, (parser_size() + 7) // 8))
        self._p = ffi.cast("trka_parser_t *", self._mem)
        self._out: List[Frame] = []
        out = self._out
        self._cb = ffi.callback("void(void *, const trka_frame_t *)",
                                lambda user, f: out.append(Frame.from_c(f)))
        self._check("trka_parser_init", lib.trka_parser_init(self._p, _adapter(adapter),
                                                             self._cb, ffi.NULL))
        if options:
            self._check("trka_parser_set_options", lib.trka_parser_set_options(self._p, options))
        if channel is not None:
            self._check("trka_parser_set_channel", lib.trka_parser_set_channel(self._p, channel))

    @staticmethod
    def _check(call: str, st: int) -> None:
        if st != 0:
            raise TrkaError(call, st)

    def _take(self) -> List[Frame]:
        got = list(self._out)
        self._out.clear()
        return got

    def feed(self, data: bytes) -> List[Frame]:
        """Frames completed by these bytes, in stream order."""
        ffi, lib = _load()
        buf = ffi.from_buffer("uint8_t[]", data) if data else ffi.NULL
        self._check("trka_parser_feed", lib.trka_parser_feed(self._p, buf, len(data)))
        return self._take()

    def finish(self) -> List[Frame]:
        """End of stream: a last unterminated text line is decoded."""
        _, lib = _load()
        self._check("trka_parser_finish", lib.trka_parser_finish(self._p))
        return self._take()

    def counters(self) -> Dict[str, int]:
        """frames_good, frames_bad, frames_ignored, bytes_skipped."""
        ffi, lib = _load()
        c = ffi.new("trka_counters_t *")
        self._check("trka_parser_counters", lib.trka_parser_counters(self._p, c))
        return {k: int(getattr(c, k)) for k in
                ("frames_good", "frames_bad", "frames_ignored", "bytes_skipped")}


def decode(adapter: str, data: bytes, channel: Optional[int] = None) -> List[Frame]:
    """Every frame in data (one whole stream)."""
    p = Parser(adapter, channel=channel)
    return p.feed(data) + p.finish()

