"""trk-capture import: a CSV measurement log (t,ap,tag,rssi[,...]) into a capture file.

The capture holds one source `csv0` with adapter `csv`; each CSV row becomes one data record
(its bytes and LF) stamped with the row's own time, so `trackd --replay` plays the log on
its own clock: epoch times as they are, relative times as seconds since 1970-01-01 (or since
--t0). The row's time is read by the C csv adapter through the bindings (trka.Parser), the
same parser trackd runs on the bytes, and the same rule as trackd's direct CSV replay
(daemon/capture/csvlog.c): both give trackd identical input.
"""
from __future__ import annotations

import argparse
import datetime
import shlex
import sys
from typing import List, Optional

from . import capfile, trka

SOURCE = "csv0"


class ImportError_(RuntimeError):
    """A CSV row the csv adapter rejects, or a time going back; names file:line."""


def _rows(path: str):
    """(line number, line without its newline) of every line of the log."""
    f = sys.stdin.buffer if path == "-" else open(path, "rb")
    try:
        for i, raw in enumerate(f, 1):
            yield i, raw.rstrip(b"\n").rstrip(b"\r")
    finally:
        if f is not sys.stdin.buffer:
            f.close()


def convert(path: str, out, command: str, t0_s: float = 0.0, notes: Optional[List[str]] = None) -> int:
    """Writes the capture of the CSV log at path to the text stream out; returns the rows."""
    parser = trka.Parser("csv")
    shift_us = int(round(t0_s * 1e6))
    writer = None
    pending_header: List[bytes] = []
    last_us, n_rows = 0, 0
    for lineno, line in _rows(path):
        s = line.strip()
        if not s or s.startswith(b"#"):
            continue
        bad = parser.counters()["frames_bad"]
        frames = parser.feed(line + b"\n")
        if parser.counters()["frames_bad"] != bad:
            raise ImportError_(f"{path}:{lineno}: CSV row not understood by the csv adapter "
                               "(columns t,ap,tag,rssi by header names or in this order; "
                               "docs/adapters.md)")
        if not frames:
            pending_header.append(line + b"\n")  # a header: written at the next row's time
            continue
        t_us = frames[0].t + (shift_us if frames[0].t_kind == trka.T_DEVICE else 0)
        if t_us < 0:
            raise ImportError_(f"{path}:{lineno}: negative time in column t")
        if t_us < last_us:
            raise ImportError_(f"{path}:{lineno}: time goes back (t is before the previous "
                               "row; sort the log by t)")
        last_us = t_us
        if writer is None:
            created = datetime.datetime.fromtimestamp(t_us / 1e6, datetime.timezone.utc)
            header = capfile.Header(created=created.strftime("%Y-%m-%dT%H:%M:%SZ"),
                                    command=command, notes=(notes or []) +
                                    [f"CSV measurement log {path}"],
                                    sources=[capfile.Source(name=SOURCE, adapter="csv")])
            writer = capfile.Writer(out, header)
        for h in pending_header:
            writer.data(t_us, SOURCE, h)
        pending_header.clear()
        writer.data(t_us, SOURCE, line + b"\n")
        n_rows += 1
    if writer is None:
        raise ImportError_(f"{path}: no measurement row")
    writer.flush()
    return n_rows


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="trk-capture import",
        description="Turn a CSV measurement log (t,ap,tag,rssi; extra columns ignored; epoch "
                    "or relative times) into a capture that trackd --replay plays on the "
                    "log's own clock (docs/capture-format.md, CSV logs).")
    p.add_argument("csv", help="the CSV log ('-' = stdin)")
    p.add_argument("-o", "--output", required=True, help="capture file to write ('-' = stdout)")
    p.add_argument("--t0", type=float, default=0.0, metavar="EPOCH",
                   help="add EPOCH seconds to relative times (rows before 2000-01-01), e.g. "
                        "the log's start; epoch rows are kept as they are (default 0)")
    p.add_argument("--notes", action="append", default=[], help="free text for the header")
    return p


def main(argv: Optional[List[str]] = None, prog_words: Optional[List[str]] = None) -> int:
    raw = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(raw)
    command = shlex.join((prog_words or ["trk-capture", "import"]) + raw)
    try:
        out = sys.stdout if args.output == "-" else open(args.output, "w", encoding="utf-8",
                                                          newline="\n")
    except OSError as e:
        print(f"trk-capture import: cannot write {args.output}: {e.strerror}", file=sys.stderr)
        return 2
    try:
        n = convert(args.csv, out, command, args.t0, args.notes)
    except (ImportError_, OSError) as e:
        print(f"trk-capture import: {e}", file=sys.stderr)
        return 2
    finally:
        if out is not sys.stdout:
            out.close()
    print(f"trk-capture import: {n} rows -> {args.output}", file=sys.stderr)
    return 0
