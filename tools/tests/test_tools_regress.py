"""Item 6: trackd regression captures made by trk-sim -> trk-replay (ptys) -> trk-capture, and
trk-eval on them through the real trackd and through the bindings."""
import csv
import subprocess

import pytest

from trktools import build, capfile
from trktools import eval as ev
from trktools import regress

REPO = build.REPO
SITE_JSON = REPO / "tests" / "trackd" / "site.json"
CAPTURES = REPO / "tests" / "trackd" / "captures"


@pytest.fixture(scope="module")
def trackd_site(tmp_path_factory):
    ts = build.need(build.artefact("daemon", "track-site", "track-site"), "track-site")
    out = tmp_path_factory.mktemp("site") / "trackd-test.site"
    subprocess.run([str(ts), "compile", str(SITE_JSON), "-o", str(out)], check=True,
                   capture_output=True)
    return out


def test_pipeline_writes_a_capture_with_its_commands(tmp_path, trackd_site):
    work = tmp_path / "work"
    work.mkdir()
    out = regress.make("tools-sensniff", trackd_site, "tests/trackd/site.json", tmp_path, 8.0,
                       ["--site-json", "tests/trackd/site.json", "--out", "x"], work)
    h, recs = capfile.read(out)
    assert h.command == "python -m trktools.regress --site-json tests/trackd/site.json --out x"
    assert h.notes[1].startswith("step 1: trk-sim --site tests/trackd/site.json ")
    assert h.notes[2].startswith("step 2: trk-replay tools-sensniff.sim.trkcap --speed 8.0")
    assert h.notes[3].startswith("step 3: trk-capture -o tools-sensniff.trkcap --port <pty of ap11>")
    assert ("entity", "alice tags=0x11f4 mounts=chest") in h.extra
    assert [s.name for s in h.sources] == ["ap11", "ap12", "ap13", "ap14"]
    assert all(s.device == "" for s in h.sources)
    # Recorded on the simulated clock (origin and pace), through real ttys.
    data = [r for r in recs if r.kind == "data"]
    assert 1700000000000000 <= data[0].t_us < 1700000001000000
    assert [r.event for r in recs if r.kind == "event"].count("close") == 4
    assert (tmp_path / "tools-sensniff.truth.csv").exists()


@pytest.mark.parametrize("name", ["tools-sensniff", "tools-multi"])
def test_committed_regression_captures_evaluate_through_trackd(name, trackd_site, tmp_path):
    cap = CAPTURES / f"{name}.trkcap"
    h, _ = capfile.read(cap)
    assert h.command.startswith("python -m trktools.regress ")
    out = tmp_path / "t.csv"
    assert ev.main(["--via", "trackd", "--config", str(REPO / "tests/trackd/replay.yaml"),
                    "--site", str(trackd_site), "--capture", str(cap), "--format", "csv",
                    "-o", str(out)]) == 0
    via_trackd = {(r["trajectory"], r["kind"]): r for r in csv.DictReader(out.open())}
    # The bindings path (trackd's windows, the bindings' tracker at lag 4) agrees with trackd closely.
    assert ev.main(["--site", str(trackd_site), "--capture", str(cap), "--format", "csv",
                    "-o", str(out), "--lag", "4"]) == 0
    via_bindings = {(r["trajectory"], r["kind"]): r for r in csv.DictReader(out.open())}
    for kind in ("rt", "smoothed"):
        a, b = via_trackd[("overall", kind)], via_bindings[("overall", kind)]
        assert int(a["n"]) >= 10
        assert abs(int(a["n"]) - int(b["n"])) <= 2
        assert float(a["mean"]) < 4.0   # a 12 x 6 m site: sane, not random
        assert abs(float(a["mean"]) - float(b["mean"])) < 0.5


def test_trackd_config_made_from_the_capture_header(trackd_site, tmp_path):
    """Without --config, trk-eval --via trackd describes the capture's people to trackd
    itself; trackd and the bindings then run the same tracker on the same windows."""
    cap = CAPTURES / "tools-multi.trkcap"
    text = ev.trackd_config(cap, capfile.read(cap)[0], {"lag": 4})
    assert "      - {id: 0x2203, body: left_wrist}" in text.splitlines()
    assert "  lag: 4" in text.splitlines()
    rows = {}
    for via in ("trackd", "bindings"):
        out = tmp_path / f"{via}.csv"
        assert ev.main(["--via", via, "--site", str(trackd_site), "--capture", str(cap),
                        "--format", "csv", "-o", str(out)]) == 0
        rows[via] = {(r["trajectory"], r["kind"]): r for r in csv.DictReader(out.open())}
    for key in (("overall", "rt"), ("overall", "smoothed")):
        a, b = rows["trackd"][key], rows["bindings"][key]
        assert a["n"] == b["n"]
        assert float(a["mean"]) == pytest.approx(float(b["mean"]), abs=0.1)
