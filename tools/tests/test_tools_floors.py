"""Two floors in the tools: the connectors through the bindings, trk-sim walks that change
floor only through stairs and lifts, trk-eval's floor accuracy, trk-plot's panel per floor
(examples/two-floor compiled by the real track-site)."""
import json
import math
import subprocess

import numpy as np
import pytest

from trktools import build, plot, sim
from trktools import eval as ev
from trktools.sitelib import Site


@pytest.fixture(scope="module")
def two_floor(tmp_path_factory):
    out = tmp_path_factory.mktemp("two") / "two_floor.site"
    exe = build.artefact("daemon", "track-site", "track-site")
    build.need(exe, "track-site")
    src = build.REPO / "examples" / "two-floor" / "two_floor.json"
    subprocess.run([str(exe), "compile", str(src), "-o", str(out)], check=True, capture_output=True)
    return out


def test_connectors_through_the_bindings(two_floor):
    s = Site.load(str(two_floor))
    assert s.n_floors == 2
    names = {c["name"]: c for c in s.connectors}
    assert set(names) == {"stairs", "lift"}
    lift = names["lift"]
    assert lift["kind"] == "lift" and lift["travel_s"] == pytest.approx(8.5)
    assert lift["n_cells"] == 8 and s.cell_transit.sum() == names["stairs"]["n_cells"] + 8
    # A floor's grid cell reaches another floor only at a connector's end, into its chain.
    ends = {c[k] for c in s.connectors for k in ("cell_a", "cell_b")}
    for c in range(s.n_cells):
        if s.cell_transit[c]:
            continue
        for n in s.reach(c):
            if s.cell_floor[n] != s.cell_floor[c] or s.cell_transit[n]:
                assert c in ends


def _walk(tmp_path, site, *args, name="w"):
    cap = tmp_path / f"{name}.trkcap"
    assert sim.main(["--site", str(site), "-o", str(cap), "--adapter", "csv", "--apset", "ap10",
                     "--rate", "1"] + list(args)) == 0
    return cap, ev.load_truth(cap.with_name(f"{name}.truth.csv"))


def _on_connector(c, x, y, tol=0.05):
    """Is (x, y) on the connector's line (its point, for a lift)?"""
    (ax, ay), (bx, by) = c["a"], c["b"]
    L = math.dist(c["a"], c["b"])
    if L < 1e-6:
        return math.dist((x, y), c["a"]) < tol
    return (abs((bx - ax) * (y - ay) - (by - ay) * (x - ax)) / L < tol and
            min(ax, bx) - tol <= x <= max(ax, bx) + tol and min(ay, by) - tol <= y <= max(ay, by) + tol)


@pytest.mark.parametrize("walk,used", [("carol:25,8.4,0;40,8.4,0;55,8.4,1", "lift"),
                                       ("carol:44.5,12,0;44.5,14,1", "stairs")])
def test_waypoints_change_floor_through_a_connector(tmp_path, two_floor, walk, used):
    s = Site.load(str(two_floor))
    c = [k for k in s.connectors if k["name"] == used][0]
    _, truth = _walk(tmp_path, two_floor, "--walk", walk)
    tr = truth["carol"]
    changes = np.nonzero(np.diff(tr.floor))[0]
    assert len(changes) == 1 and tr.floor[0] == 0 and tr.floor[-1] == 1
    # The floor changes half way (the nearer end's floor), on the connector chosen: the one
    # with the shortest straight walk to it and from it.
    i = changes[0] + 1
    mid = ((c["a"][0] + c["b"][0]) / 2, (c["a"][1] + c["b"][1]) / 2)
    assert math.dist((tr.x[i], tr.y[i]), mid) < 0.6
    # The traversal takes the connector's travel time, on its line: from the last row at
    # its lower end to the first row at its upper end.
    at = lambda k, p: math.dist((tr.x[k], tr.y[k]), p) < 0.02
    if math.dist(c["a"], c["b"]) < 1e-6:      # a lift: the ride is the stay at its point
        k0, k1 = i, i
        while k0 > 0 and at(k0 - 1, c["a"]):
            k0 -= 1
        while k1 + 1 < len(tr.t) and at(k1 + 1, c["b"]):
            k1 += 1
    else:
        k0 = max(k for k in range(i) if at(k, c["a"]))
        k1 = min(k for k in range(i, len(tr.t)) if at(k, c["b"]))
    assert tr.t[k1] - tr.t[k0] == pytest.approx(c["travel_s"], abs=0.2)  # 10 truth rows per s
    assert all(_on_connector(c, tr.x[k], tr.y[k]) for k in range(k0, k1 + 1))
    # Walking legs stay on walkable cells (the legs to and from it go round walls).
    for k in range(len(tr.t)):
        assert s.cell_at(int(tr.floor[k]), tr.x[k], tr.y[k]) is not None


def test_random_walk_over_floors(tmp_path, two_floor):
    s = Site.load(str(two_floor))
    ends = [(c["a"], c["floor_a"]) for c in s.connectors] + [(c["b"], c["floor_b"]) for c in s.connectors]
    _, truth = _walk(tmp_path, two_floor, "--random-walk", "dave:400", "--walk-floors", "0,1",
                     "--seed", "4")
    tr = truth["dave"]
    assert set(tr.floor.tolist()) == {0, 1}
    assert tr.t[-1] - tr.t[0] == pytest.approx(400.0, abs=0.25)  # rows every 0.1 s
    # Every floor change happens inside a connector: a row near the middle of a stairs or
    # lift line, within a few seconds after being at one of its ends.
    for i in np.nonzero(np.diff(tr.floor))[0] + 1:
        near_end = any(math.dist((tr.x[k], tr.y[k]), e) < 0.3 and tr.floor[k] == f
                       for k in range(max(0, i - 150), i) for e, f in ends)
        assert near_end


def test_eval_floor_accuracy(tmp_path):
    truth_csv = tmp_path / "t.csv"
    truth_csv.write_text("t,entity,x,y,floor,room,heading\n0,a,0,0,0,,0\n1,a,1,0,0,,0\n"
                         "2,a,2,0,1,,0\n3,a,3,0,1,,0\n")
    pos = [dict(entity="a", t=float(t), kind="rt", x=float(t), y=0.0, floor=f)
           for t, f in ((0, 0), (1, 1), (2, 1), (3, 1))]
    truth = ev.load_truth(truth_csv)
    assert ev.multi_floor(truth)
    rows = ev.summarize([("", ev.compare(truth, pos, floors=True))])
    assert rows[0]["floor_acc"] == pytest.approx(75.0)
    text = ev.format_table(rows)
    assert "floor acc [%]" in text.splitlines()[0] and "75.0" in text
    # A one-floor truth keeps the table as it was.
    flat = ev.summarize([("", ev.compare(truth, pos))])
    assert "floor acc" not in ev.format_table(flat)


def test_plot_one_panel_per_floor(tmp_path, two_floor):
    cap, truth = _walk(tmp_path, two_floor, "--walk", "carol:25,8.4,0;40,8.4,0;55,8.4,1", name="p")
    s = Site.load(str(two_floor))
    pos = [dict(entity="carol", t=float(t), kind="rt", x=float(x), y=float(y), floor=int(f))
           for t, x, y, f in zip(truth["carol"].t, truth["carol"].x, truth["carol"].y, truth["carol"].floor)]
    fig = plot.fig_paths(s, truth, pos)
    titles = [ax.get_title() for ax in fig.axes]
    assert titles == ["carol: ground truth vs tracker, floor 'ground'",
                      "carol: ground truth vs tracker, floor 'first'"]
    assert len(plot.fig_floor(s).axes) == 2
    assert len(plot.fig_floor(s, 1).axes) == 1
    assert json.dumps(pos[0])
