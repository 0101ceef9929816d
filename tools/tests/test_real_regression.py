"""Issue #21 item 3: an accuracy regression on real data fails CI.

A one-minute slice (t 220-280 s) of the flat_ble robot run (examples/flat_ble/data/robot.csv,
its own times) is replayed through the real trackd binary with the survey map
(examples/flat_ble/flat_survey.json, compiled by trackd at its 0.5 m grid) and scored against
the LiDAR truth (positions inside truth gaps > 0.7 s are not scored).

Measured on 17 Dec 2026 (commit 2c566eb, trackd defaults: tracker v2 with MP 100, L 9, the 10
strongest plus the map's 5 nearest readings, the per-tag joint calibration on): smoothed mean
0.916 m, real-time mean 0.866 m over 56 scored positions each (the whole robot run at 0.5 m:
1.02 / 1.06 m, docs/eval/real.md). Bounds: measured + 30 % (1.19 / 1.13 m), so a tracker
change may move these a little, while the model-only map (about 2.5-2.9 m on this run without
calibration) or a broken replay fails. Rerun `python -m trktools.realeval` and update the
numbers here when a tracker change improves them.
"""
import csv

import pytest

from trktools import build, real

T0, T1 = 220.0, 280.0
MEASURED = {"smoothed": 0.916, "rt": 0.866}
MARGIN = 1.30


@pytest.fixture(scope="module")
def positions(tmp_path_factory):
    build.need(build.artefact("daemon", "trackd", "trackd"), "trackd")
    work = tmp_path_factory.mktemp("real")
    log = work / "robot_slice.csv"
    with open(real.DATA_DIR / "data" / "robot.csv", newline="") as f, open(log, "w") as g:
        rows = csv.reader(f)
        g.write(",".join(next(rows)) + "\n")
        g.writelines(",".join(r) + "\n" for r in rows if T0 <= float(r[0]) < T1)
    meas, pos = real.run_trackd(work, log, real.DATA_DIR / "flat_survey.json", {})
    assert len(meas) == 60, "one window per second of the slice, on the log's own clock"
    assert meas[0][0] == pytest.approx(T0 + 0.5)
    return pos


@pytest.mark.parametrize("kind", ["smoothed", "rt"])
def test_robot_slice_mean_error_bound(positions, kind):
    truth = real.RunTruth("robot")
    est = [(p["t"], p["x"], p["y"]) for p in positions if p["kind"] == kind]
    s = real.score(truth, lambda x, y: "", est)
    assert s["n"] >= 50
    bound = MEASURED[kind] * MARGIN
    assert s["mean"] <= bound, f"{kind} mean error {s['mean']:.3f} m > {bound:.3f} m"
