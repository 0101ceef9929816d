"""capfile: the Python reader/writer agrees with docs/capture-format.md and the C reader."""
import io

import pytest

from trktools import capfile

DOC_EXAMPLE = """\
# trk-capture 1
# created: 2026-12-13T08:00:00Z
# command: trk-sim --site examples/office/office.json --seed 1 -o walk.trkcap
# site: examples/office/office.site
# notes: three people walking, one with three tags
# source: port0 adapter=sensniff ap=12 device=/dev/ttyACM0 baud=460800 framing=8N1
# source: port1 adapter=nrf ap=13 device=/dev/serial/by-id/usb-Nordic_xxx
# source: can0 adapter=candump
1700000000.000000 port0 !open
1700000000.104512 port0 c11ffe720200000d41885d3412ffff01006869c4e9
1700000000.110000 port1 72656365697665643a20
1700000012.500000 port0 !close unplugged
"""


def _write(tmp_path, text, name="c.trkcap"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_reads_the_documented_example(tmp_path):
    h, recs = capfile.read(_write(tmp_path, DOC_EXAMPLE))
    assert h.created == "2026-12-13T08:00:00Z"
    assert h.command.startswith("trk-sim --site")
    assert [s.name for s in h.sources] == ["port0", "port1", "can0"]
    s0 = h.sources[0]
    assert (s0.adapter, s0.ap, s0.baud, s0.framing) == ("sensniff", 12, 460800, "8N1")
    assert h.sources[2].ap is None
    assert [r.kind for r in recs] == ["event", "data", "data", "event"]
    assert recs[1].t_us == 1700000000104512
    assert recs[1].data == bytes.fromhex("c11ffe720200000d41885d3412ffff01006869c4e9")
    assert recs[2].data == b"received: "
    assert (recs[3].event, recs[3].text, recs[3].line) == ("close", "unplugged", 12)


def test_read_write_is_byte_identical(tmp_path):
    p = _write(tmp_path, DOC_EXAMPLE)
    h, recs = capfile.read(p)
    out = io.StringIO()
    w = capfile.Writer(out, h)
    for r in recs:
        w.record(r)
    assert out.getvalue() == DOC_EXAMPLE


def test_writer_splits_like_the_c_writer():
    h = capfile.Header(created="x", sources=[capfile.Source("p", "nrf", ap=1)])
    out = io.StringIO()
    w = capfile.Writer(out, h)
    w.data(1700000000000001, "p", bytes(range(150)))
    w.event(5, "p", "error", "")
    lines = out.getvalue().splitlines()
    assert lines[:3] == ["# trk-capture 1", "# created: x", "# source: p adapter=nrf ap=1"]
    data = lines[3:6]
    assert [len(ln.split()[2]) for ln in data] == [128, 128, 44]
    assert all(ln.startswith("1700000000.000001 p ") for ln in data)
    assert lines[6] == "0.000005 p !error"
    with pytest.raises(ValueError):
        w.data(1, "nope", b"x")
    with pytest.raises(ValueError):
        w.event(1, "p", "reboot")


@pytest.mark.parametrize("body, line, message", [
    ("1.5 port0\n", 3, "missing payload after source 'port0'"),
    ("1.5\n", 3, "expected '<time> <source> <payload>'"),
    ("1.1234567 port0 00\n", 3, "bad time '1.1234567' (seconds with up to 6 decimals)"),
    ("-1 port0 00\n", 3, "bad time '-1' (seconds with up to 6 decimals)"),
    ("2 port0 00\n1 port0 00\n", 4, "time goes back (1 s is before the previous record)"),
    ("1 portX 00\n", 3, "source 'portX' is not declared in the header"),
    ("1 port0 !reboot now\n", 3, "unknown event '!reboot' (open, close, error)"),
    ("1 port0 abc\n", 3, "data must be an even, non-zero number of hex digits"),
    ("1 port0 0g\n", 3, "bad hex digit at column 10"),
    ("1 port0 zz\n", 3, "bad hex digit at column 9"),
])
def test_record_errors_name_file_and_line(tmp_path, body, line, message):
    p = _write(tmp_path, "# trk-capture 1\n# source: port0 adapter=nrf\n" + body)
    with pytest.raises(capfile.CaptureError) as e:
        capfile.read(p)
    assert str(e.value) == f"{p}:{line}: {message}"
    assert e.value.line == line
    assert e.value.status == capfile.TRK_E_FORMAT


@pytest.mark.parametrize("text, message, status", [
    ("", "1: not a capture file (first line must be '# trk-capture 1')", capfile.TRK_E_FORMAT),
    ("hello\n", "1: not a capture file (first line must be '# trk-capture 1')", capfile.TRK_E_FORMAT),
    ("# trk-capture 2\n", "1: capture version 2 is not supported (this reader reads 1)",
     capfile.TRK_E_VERSION),
    ("# trk-capture 1x\n", "1: bad version '1x'", capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n# source: a adapter=nrf\n# source: a adapter=ti\n",
     "3: source: duplicate name 'a'", capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n# source: a/b adapter=nrf\n", "2: source: bad or missing name 'a/b'",
     capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n# source: a ap=1\n", "2: source a: missing adapter=", capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n# source: a adapter=nrf ap=x\n", "2: source a: bad ap 'x'",
     capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n# source: a adapter=nrf baud=0\n", "2: source a: bad baud '0'",
     capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n# source: a adapter=nrf junk\n", "2: source a: expected key=value, got 'junk'",
     capfile.TRK_E_FORMAT),
    ("# trk-capture 1\n" + "".join(f"# source: s{i} adapter=nrf\n" for i in range(65)),
     "66: more than 64 sources", capfile.TRK_E_RANGE),
])
def test_header_errors(tmp_path, text, message, status):
    p = _write(tmp_path, text)
    with pytest.raises(capfile.CaptureError) as e:
        capfile.read(p)
    assert str(e.value) == f"{p}:{message}"
    assert e.value.status == status


def test_hex_ap_comments_blank_lines_and_unknown_keys(tmp_path):
    text = ("# trk-capture 1\n\n# source: a adapter=node ap=0x10 future=1\n# just a comment\n"
            "# entity: alice tags=0x1001\n1 a 00\n\n# comment after records\n2 a 01\r\n")
    h, recs = capfile.read(_write(tmp_path, text))
    assert h.sources[0].ap == 16
    assert h.extra == [("entity", "alice tags=0x1001")]
    assert [r.data for r in recs] == [b"\x00", b"\x01"]
    assert [r.line for r in recs] == [6, 9]


def test_long_line_is_an_error(tmp_path):
    p = _write(tmp_path, "# trk-capture 1\n# source: a adapter=nrf\n1 a " + "00" * 2100 + "\n")
    with pytest.raises(capfile.CaptureError, match=r":3: line longer than 4096 characters"):
        capfile.read(p)


def test_missing_file_message(tmp_path):
    p = tmp_path / "none.trkcap"
    with pytest.raises(capfile.CaptureError) as e:
        capfile.read(p)
    assert str(e.value) == f"{p}: cannot open: No such file or directory"
    assert e.value.status == capfile.TRK_E_IO


def test_time_helpers():
    assert capfile.format_time(1700000000000001) == "1700000000.000001"
    assert capfile.parse_time("1700000000.5") == 1700000000500000
    assert capfile.parse_time("12") == 12000000
    assert capfile.parse_time("1.") is None
    assert capfile.parse_time("1e3") is None
