"""The real-data harness (trktools.real): module combinations keep a replayable log, the
survey and kNN use the calibration drives only, truth gaps are not scored."""
import csv

import numpy as np

from trktools import real


def _rows(path):
    return list(csv.DictReader(open(path, newline="")))


def test_module_modes_keep_time_order_and_one_row_per_event(tmp_path):
    src = _rows(real.DATA_DIR / "data" / "walk.csv")
    for mode in ("rx1", "rx2", "max"):
        rows = _rows(real.module_csv(tmp_path, "walk", mode))
        t = [float(r["t"]) for r in rows]
        assert t == sorted(t), mode
        if mode != "max":
            assert {r["rx"] for r in rows} == {mode[2]}
    mx = _rows(real.module_csv(tmp_path, "walk", "max"))
    # Both modules usually hear an event: max keeps about half the rows, never more.
    assert 0.5 * len(src) <= len(mx) < 0.8 * len(src)


def test_survey_points_are_calibration_drives_only():
    xy, rss, aps = real.survey_points()
    sessions = {r["session"] for r in _rows(real.DATA_DIR / "data" / "survey.csv")}
    assert sessions <= set(real.CALIB)
    assert aps == [1, 2, 3, 4, 5, 6] and len(xy) == 1391 and rss.shape == (1391, 6)


def test_knn_at_a_survey_point_returns_near_it():
    xy, rss, aps = real.survey_points()
    i = int(np.nanargmax(np.sum(np.isfinite(rss), axis=1)))
    m = {a: float(v) for a, v in zip(aps, rss[i]) if np.isfinite(v)}
    (t, x, y), = real.knn(np.array([0.0]), [m], k=1)
    assert (x, y) == tuple(xy[i])


def test_truth_gaps_are_not_scored():
    tr = real.RunTruth("robot")
    assert tr.at(90.0) is None          # inside the 20 s gap the author left (79.8-100.1 s)
    assert tr.at(float(tr.t[5]) + 0.1) is not None
    s = real.score(tr, lambda x, y: "", [(90.0, 0.0, 0.0), (float(tr.t[5]), tr.x[5] + 3, tr.y[5] + 4)])
    assert s["n"] == 1 and abs(s["mean"] - 5.0) < 1e-9


def test_committed_site_files_are_what_make_site_writes(tmp_path):
    import subprocess
    import sys
    subprocess.run([sys.executable, str(real.DATA_DIR / "make_site.py"), str(tmp_path)], check=True)
    for name in ("flat.json", "flat_survey.json", "survey_calib.csv"):
        assert (tmp_path / name).read_bytes() == (real.DATA_DIR / name).read_bytes(), name
