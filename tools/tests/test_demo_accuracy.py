"""The bundled demo (make demo) as an accuracy gate: the real track-site, the real trackd
replaying examples/demo/office-demo.trkcap (four adapters, three people, one with three
tags and body compensation), scored by trk-eval against the simulation's ground truth.

The bounds sit about 40 % above what the code achieved when the demo was recorded
(overall mean real time 3.17 m, smoothed 2.34 m), so a regression in the parsers, the
aggregator, the compensation or the tracker fails here, while an improvement passes."""
import csv
import io
import os
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("TRK_BUILD_DIR", REPO / "build"))
DEMO = REPO / "examples" / "demo"


def _need(path: Path) -> Path:
    if not path.exists():
        pytest.fail(f"{path} is missing: build the project first (make build)")
    return path


@pytest.fixture(scope="module")
def demo_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("demo")
    site = tmp / "office.site"
    subprocess.run([str(_need(BUILD / "daemon/track-site/track-site")), "compile",
                    str(REPO / "examples/office/office.json"), "-o", str(site)],
                   check=True, capture_output=True)
    out = subprocess.run([str(_need(BUILD / "daemon/trackd/trackd")), "-c", str(DEMO / "demo.yaml"),
                          "--site", str(site), "--replay", str(DEMO / "office-demo.trkcap"),
                          "--speed", "fast", "-l", "info"],
                         check=True, capture_output=True, text=True)
    positions = tmp / "positions.jsonl"
    positions.write_text(out.stdout)
    ev = subprocess.run([str(REPO / ".venv/bin/trk-eval"), "--positions", str(positions),
                         "--truth", str(DEMO / "office-demo.truth.csv"), "--site", str(site),
                         "--format", "csv"], check=True, capture_output=True, text=True,
                        env={**os.environ, "TRK_BUILD_DIR": str(BUILD)})
    rows = {(r["trajectory"], r["kind"]): r for r in csv.DictReader(io.StringIO(ev.stdout))}
    return out, rows


def test_every_person_is_tracked_in_both_kinds(demo_run):
    _, rows = demo_run
    for who in ("alice", "bob", "carol"):
        for kind in ("rt", "smoothed"):
            assert int(rows[(who, kind)]["n"]) >= 45, (who, kind)


def test_overall_accuracy_stays_within_bounds(demo_run):
    _, rows = demo_run
    assert float(rows[("overall", "rt")]["mean"]) < 4.5
    assert float(rows[("overall", "smoothed")]["mean"]) < 3.3
    assert float(rows[("overall", "smoothed")]["p95"]) < 7.0
    assert float(rows[("overall", "smoothed")]["room_acc"]) > 70.0


def test_smoothing_beats_real_time(demo_run):
    _, rows = demo_run
    assert float(rows[("overall", "smoothed")]["mean"]) < float(rows[("overall", "rt")]["mean"])


def test_replay_loses_no_frame(demo_run):
    # trk-sim reported 43810 receptions when it wrote the capture (examples/demo/README.md);
    # every one must pass the four parsers and reach the aggregator.
    out, _ = demo_run
    m = re.search(r"aggregator: (\d+) frames used, (\d+) duplicates, (\d+) late", out.stderr)
    assert m, out.stderr[-2000:]
    assert (int(m.group(1)), int(m.group(2)), int(m.group(3))) == (43810, 0, 0)
    assert "0 bad" in out.stderr and not re.search(r"[1-9]\d* bad", out.stderr)
