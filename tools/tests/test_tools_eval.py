"""trk-eval: the statistics of a hand-made case, and a capture with a known answer run
through the real parsers and the real tracker."""
import csv
import json
import math

import pytest

from trktools import eval as ev
from trktools import capfile, sim, tinysite


def _truth(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "entity", "x", "y", "floor", "room", "heading"])
        w.writerows(rows)


def _positions(path, objs):
    with open(path, "w") as f:
        f.write('{"class":"VERSION","release":"x"}\n')
        for o in objs:
            f.write(json.dumps({"class": "POSITION", **o}) + "\n")


@pytest.fixture
def handmade(tmp_path):
    # a walks along x at 1 m/s from t=100 to t=110; rooms r1 (x < 5) and r2.
    _truth(tmp_path / "h.truth.csv",
           [[100 + i, "a", i, 0, 0, "r1" if i < 5 else "r2", 0] for i in range(11)])
    _positions(tmp_path / "h.jsonl", [
        {"entity": "a", "t": 101, "kind": "rt", "x": 1, "y": 3, "room": "r1"},      # 3
        {"entity": "a", "t": 102.5, "kind": "rt", "x": 6.5, "y": 0, "room": "r2"},  # 4, wrong room
        {"entity": "a", "t": 103, "kind": "rt", "x": 3, "y": -3, "room": "r1"},     # 3
        {"entity": "a", "t": 107, "kind": "rt", "x": 10, "y": 4, "room": "r2"},     # 5
        {"entity": "a", "t": 104, "kind": "smoothed", "x": 4, "y": 0, "room": "r1"},  # 0
        {"entity": "a", "t": 99, "kind": "rt", "x": 50, "y": 0},    # before the truth: left out
        {"entity": "zed", "t": 101, "kind": "rt", "x": 0, "y": 0},  # no truth: left out
    ])
    return tmp_path


def test_known_statistics(handmade):
    truth = ev.load_truth(handmade / "h.truth.csv")
    res = ev.compare(truth, ev.load_positions(handmade / "h.jsonl"))
    rows = ev.summarize([("", res)])
    rt = next(r for r in rows if r["trajectory"] == "a" and r["kind"] == "rt")
    assert rt["n"] == 4
    assert rt["mean"] == pytest.approx(3.75)
    assert rt["std"] == pytest.approx(math.sqrt(0.6875))
    assert rt["median"] == pytest.approx(3.5)
    assert rt["p95"] == pytest.approx(4.85)
    assert rt["room_acc"] == pytest.approx(75.0)
    sm = next(r for r in rows if r["trajectory"] == "a" and r["kind"] == "smoothed")
    assert (sm["n"], sm["mean"], sm["room_acc"]) == (1, 0.0, 100.0)
    assert [r["trajectory"] for r in rows] == ["a", "a", "overall", "overall"]


def test_time_shift_moves_the_comparison_point(handmade):
    truth = ev.load_truth(handmade / "h.truth.csv")
    pos = [{"entity": "a", "t": 103.0, "kind": "rt", "x": 3.5, "y": 0}]
    assert ev.compare(truth, pos)[("a", "rt")][0] == [pytest.approx(0.5)]
    assert ev.compare(truth, pos, time_shift_s=0.5)[("a", "rt")][0] == [pytest.approx(0.0)]


def test_table_formats(handmade, capsys):
    args = ["--positions", str(handmade / "h.jsonl"), "--truth", str(handmade / "h.truth.csv")]
    assert ev.main(args) == 0
    text = capsys.readouterr().out.splitlines()
    assert text[0].split()[:3] == ["trajectory", "kind", "n"]
    assert text[1].split() == ["a", "rt", "4", "3.75", "0.83", "3.50", "4.85", "75.0"]
    assert ev.main(args + ["--format", "markdown"]) == 0
    md = capsys.readouterr().out.splitlines()
    assert md[0].startswith("| trajectory | kind | n | mean [m]")
    assert md[2] == "| a | rt | 4 | 3.75 | 0.83 | 3.50 | 4.85 | 75.0 |"
    assert ev.main(args + ["--format", "csv"]) == 0
    rows = list(csv.DictReader(capsys.readouterr().out.splitlines()))
    assert rows[0]["mean"] == "3.7500" and rows[-1]["trajectory"] == "overall"


def test_bad_truth_names_the_line(tmp_path, capsys):
    (tmp_path / "t.csv").write_text("t,entity,x,y\n1,a,0,0\n2,a,zero,0\n")
    (tmp_path / "p.jsonl").write_text("")
    assert ev.main(["--positions", str(tmp_path / "p.jsonl"), "--truth",
                    str(tmp_path / "t.csv")]) == 2
    assert "t.csv:3:" in capsys.readouterr().err


@pytest.fixture(scope="module")
def site_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("site") / "tiny.site"
    tinysite.write(p)
    return p


def test_capture_with_a_known_answer(tmp_path, site_file, capsys):
    """Two people stand still at cell centres, no noise: every estimator must put them on
    their cell. The truth file says p stands 3 m north of where the radio says it is, so the
    right answer for p is exactly 3 m, and 0 m for q."""
    cap = tmp_path / "s.trkcap"
    assert sim.main(["--site", str(site_file), "-o", str(cap), "--walk", "p:4.5,2.5;4.5,2.5;4.5,2.5",
                     "--walk", "q:15.5,4.5;15.5,4.5;15.5,4.5", "--pause", "20", "--noise-db", "0",
                     "--body-scale", "0", "--quant-db", "0", "--adapter", "nrf"]) == 0
    _truth(tmp_path / "s.truth.csv",
           [[1700000000 + t, e, x, y, 0, r, 0] for t in (0, 20)
            for e, x, y, r in (("p", 4.5, 5.5, "west"), ("q", 15.5, 4.5, "east"))])
    capsys.readouterr()
    assert ev.main(["--site", str(site_file), "--capture", str(cap), "--baseline", "basic",
                    "--format", "csv", "--save-positions", str(tmp_path / "pos.jsonl")]) == 0
    rows = {(r["trajectory"], r["kind"]): r for r in csv.DictReader(capsys.readouterr().out
                                                                     .splitlines())}
    # basic is a cell centre: exact. The tracker's outputs are soft (cost-weighted means of the
    # kept paths' ends, docs/tracker.md): within a cell of the answer (measured: q 0.76 m, the
    # first updates after the start spread over the start cells).
    for kind, tol in (("rt", 1.0), ("smoothed", 1.0), ("basic", 1e-4)):
        assert rows[("p", kind)]["n"] == "20"
        assert float(rows[("p", kind)]["mean"]) == pytest.approx(3.0, abs=tol)
        assert float(rows[("p", kind)]["p95"]) == pytest.approx(3.0, abs=tol)
        assert float(rows[("q", kind)]["mean"]) == pytest.approx(0.0, abs=tol)
        assert rows[("q", kind)]["room_acc"] == "100.0000"
    assert float(rows[("overall", "basic")]["mean"]) == pytest.approx(1.5, abs=1e-4)
    saved = ev.load_positions(tmp_path / "pos.jsonl")
    assert {p["kind"] for p in saved} == {"rt", "smoothed", "basic"}


def test_walking_noise_free_tracks_within_a_cell(tmp_path, site_file, capsys):
    cap = tmp_path / "w.trkcap"
    walk = "alice:" + ";".join(f"{x},{y}" for x, y in tinysite.WALK)
    assert sim.main(["--site", str(site_file), "-o", str(cap), "--walk", walk, "--noise-db", "0",
                     "--body-scale", "0", "--quant-db", "0"]) == 0
    capsys.readouterr()
    assert ev.main(["--site", str(site_file), "--capture", str(cap), "--format", "csv"]) == 0
    rows = {r["kind"]: r for r in csv.DictReader(capsys.readouterr().out.splitlines())
            if r["trajectory"] == "overall"}
    assert int(rows["rt"]["n"]) >= 15
    assert float(rows["smoothed"]["mean"]) < 1.0


def test_windows_are_trackds_own(tmp_path, site_file):
    """The bindings path reads its windows from trackd's aggregator (MEASUREMENT objects):
    one per window, stamped at the window centre, at the window length asked for."""
    cap = tmp_path / "s.trkcap"
    assert sim.main(["--site", str(site_file), "-o", str(cap), "--walk", "p:4.5,2.5;4.5,2.5;4.5,2.5",
                     "--pause", "20", "--noise-db", "0", "--body-scale", "0", "--quant-db", "0",
                     "--adapter", "nrf"]) == 0
    tags = ev.entities_from_header(capfile.read(cap)[0])
    for window_s in (1.0, 2.0):
        wins = ev.windows_from_capture(cap, site_file, tags, window_s)
        assert list(wins) == ["p"]
        ts = [t for t, _ in wins["p"]]
        assert len(ts) == pytest.approx(20 / window_s, abs=1)
        assert all((t / window_s) % 1 == pytest.approx(0.5) for t in ts)
        for _, meas in wins["p"]:
            assert len(meas) == 1 and 0 < len(meas[0]) <= 64
    with pytest.raises(ValueError, match="tag slots"):
        ev.windows_config(cap, {0x11: ("p", 1)}, 1.0)
