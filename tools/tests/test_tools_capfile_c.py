"""capfile against the C capture code (daemon/capture) through the real trackd: C-written
captures are rewritten byte for byte, and both readers reject bad files with the same
message."""
import subprocess

import pytest

from trktools import build, capfile

REPO = build.REPO
CONFIG = REPO / "tests" / "trackd" / "replay.yaml"
HEAD = "# trk-capture 1\n# source: ap11 adapter=sensniff ap=11\n"


@pytest.fixture(scope="module")
def trackd(tmp_path_factory):
    exe = build.need(build.artefact("daemon", "trackd", "trackd"), "trackd")
    ts = build.need(build.artefact("daemon", "track-site", "track-site"), "track-site")
    site = tmp_path_factory.mktemp("site") / "t.site"
    subprocess.run([str(ts), "compile", str(REPO / "tests/trackd/site.json"), "-o", str(site)],
                   check=True, capture_output=True)

    def run(cap, *extra):
        return subprocess.run([str(exe), "-c", str(CONFIG), "--site", str(site), "--replay",
                               str(cap)] + list(extra), capture_output=True, text=True)
    return run


def test_c_written_capture_is_rewritten_byte_for_byte(tmp_path, trackd):
    src = REPO / "tests" / "trackd" / "captures" / "tools-sensniff.trkcap"
    rec = tmp_path / "rec.trkcap"
    assert trackd(src, "--record", str(rec)).returncode == 0
    h, recs = capfile.read(rec)
    out = tmp_path / "again.trkcap"
    with capfile.Writer(str(out), h) as w:
        for r in recs:
            w.record(r)
    assert out.read_bytes() == rec.read_bytes()
    h0, r0 = capfile.read(src)
    assert capfile.source_streams(recs, h) == capfile.source_streams(r0, h0)


@pytest.mark.parametrize("text", [
    "hello\n",
    "# trk-capture 7\n",
    "# trk-capture 1\n# source: a/b adapter=nrf\n",
    "# trk-capture 1\n# source: ap11 adapter=sensniff ap=x\n",
    "# trk-capture 1\n# source: ap11 adapter=sensniff baud=0\n",
    "# trk-capture 1\n# source: ap11\n",
    HEAD + "1700000000.000000 ap11 0g\n",
    HEAD + "1700000000.000000 ap11 abc\n",
    HEAD + "1700000000.1234567 ap11 00\n",
    HEAD + "1700000001 ap11 00\n1700000000 ap11 00\n",
    HEAD + "1700000000 ap99 00\n",
    HEAD + "1700000000 ap11 !reboot\n",
    HEAD + "1700000000 ap11\n",
])
def test_same_error_message_as_the_c_reader(tmp_path, trackd, text):
    cap = tmp_path / "bad.trkcap"
    cap.write_text(text)
    with pytest.raises(capfile.CaptureError) as e:
        capfile.read(cap)
    p = trackd(cap)
    assert p.returncode != 0
    assert f"trackd: error: {e.value}" in p.stderr.splitlines()
