"""trk-sim: deterministic for a seed, RSS from the C radio model, the capture passes through
the real parsers for every adapter, and the simulator's effects do what they claim."""
import csv
import math

import numpy as np
import pytest

from trktools import capfile, sim, tinysite, trka
from trktools.sitelib import Site

WALK = "alice:" + ";".join(f"{x},{y}" for x, y in tinysite.WALK)


@pytest.fixture(scope="module")
def site_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("site") / "tiny.site"
    tinysite.write(p)
    return p


def _run(tmp_path, site_file, *extra, name="w"):
    out = tmp_path / f"{name}.trkcap"
    rc = sim.main(["--site", str(site_file), "-o", str(out), "--walk", WALK] + list(extra))
    assert rc == 0
    return out, tmp_path / f"{name}.truth.csv"


def _frames(path):
    """Decodes every source of a capture with the C parsers: [(source, frame)]."""
    h, recs = capfile.read(path)
    out = []
    for name, data in capfile.source_streams(recs, h).items():
        src = h.sources[h.find_source(name)]
        out += [(src, f) for f in trka.decode(src.adapter, data)]
    return h, recs, out


def test_same_seed_same_bytes_other_seed_other_bytes(tmp_path, site_file):
    a, ta = _run(tmp_path, site_file, "--seed", "5", "--random-walk", "bob:15", name="a")
    a_bytes, ta_bytes = a.read_bytes(), ta.read_bytes()
    a2, ta2 = _run(tmp_path, site_file, "--seed", "5", "--random-walk", "bob:15", name="a")
    assert a2.read_bytes() == a_bytes and ta2.read_bytes() == ta_bytes
    b, _ = _run(tmp_path, site_file, "--seed", "6", "--random-walk", "bob:15", name="b")
    strip = lambda p: [ln for ln in p.read_text().splitlines() if not ln.startswith("#")]
    assert strip(b) != strip(a)


def test_header_names_command_entities_and_sources(tmp_path, site_file):
    cap, _ = _run(tmp_path, site_file, "--mounts", "chest,back", "--seed", "2")
    h, _ = capfile.read(cap)
    assert h.command.startswith("trk-sim --site ")
    assert "--seed 2" in h.command
    assert ("entity", "alice tags=0x1001,0x1002 mounts=chest,back") in h.extra
    assert [(s.name, s.adapter, s.ap) for s in h.sources] == \
        [(f"ap{a['id']}", "sensniff", a["id"]) for a in tinysite.APS]


def test_clean_rss_is_the_c_model_rss_rounded(site_file):
    """Without noise, offsets and body, every reception is round(trk_site_model_rss())."""
    site = Site.load(site_file)
    t, x, y = sim.waypoint_track(tinysite.WALK, 1.1)
    person = sim.Person("p", [sim.Tag(0x1001, "none")], 0, t, x, y)
    radio = sim.Radio(noise_db=0, body_scale=0, sensitivity_dbm=-200)
    recs = sim.simulate(site, [person], radio, seed=1)
    assert len(recs) == pytest.approx(site.n_aps * 10 * person.duration, abs=site.n_aps)
    for r in recs[::7]:
        px, py, _ = person.at(np.array([r.t]))
        want = site.model_rss(r.ap, float(px[0]), float(py[0]), site.rx_height_m, 0)
        assert r.rss == round(want)


def test_noise_room_and_local_deviation_have_their_std(site_file):
    site = Site.load(site_file)
    t, x, y = sim.waypoint_track(tinysite.WALK, 1.1)
    person = sim.Person("p", [sim.Tag(0x1001, "none")], 0, t, x, y)
    base = sim.simulate(site, [person], sim.Radio(noise_db=0, quant_db=0, sensitivity_dbm=-300,
                                                  rss_max_dbm=100), 1)
    noisy = sim.simulate(site, [person], sim.Radio(noise_db=6, quant_db=0, sensitivity_dbm=-300,
                                                   rss_max_dbm=100), 1)
    d = np.array([n.rss - b.rss for n, b in zip(noisy, base)])
    assert len(d) > 500
    assert abs(d.mean()) < 0.5 and d.std() == pytest.approx(6, rel=0.1)
    room = sim.simulate(site, [person], sim.Radio(noise_db=0, quant_db=0, room_dev_db=5,
                                                  sensitivity_dbm=-300, rss_max_dbm=100), 1)
    dr = {}
    for r, b in zip(room, base):
        px, py, _ = person.at(np.array([r.t]))
        dr.setdefault((site.room_at(0, px[0], py[0]), r.ap), set()).add(round(r.rss - b.rss, 4))
    # One fixed deviation per (room, AP): never a different value in the same room.
    assert all(len(v) == 1 for v in dr.values())
    assert len({next(iter(v)) for v in dr.values()}) == len(dr)


def test_tags_sit_at_their_mount_on_the_body(site_file):
    """Walking east, the chest tag is 0.12 m ahead (1.3 m high) and the left wrist 0.25 m to
    the north (1.0 m high)."""
    site = Site.load(site_file)
    t, x, y = sim.waypoint_track([(2.0, 3.0), (8.0, 3.0)], 1.0)
    radio = sim.Radio(noise_db=0, body_scale=0, quant_db=0, sensitivity_dbm=-300,
                      rss_max_dbm=100)
    for mount, dx, dy, h in (("chest", 0.12, 0.0, 1.3), ("left_wrist", 0.0, 0.25, 1.0)):
        assert sim.mount_geometry(mount)[1] == pytest.approx(h)  # libtrack's mount height
        p = sim.Person("p", [sim.Tag(0x1001, mount)], 0, t, x, y)
        for r in sim.simulate(site, [p], radio, 1)[::11]:
            px, py, _ = p.at(np.array([r.t]))
            want = site.model_rss(r.ap, float(px[0]) + dx, float(py[0]) + dy, h, 0)
            assert r.rss == pytest.approx(want, abs=1e-4)


def test_a_tag_never_sits_behind_a_wall(site_file):
    """Walking north 0.15 m west of the drywall at x = 10, the right wrist would be east of
    the wall: it stays at the person's centre instead."""
    site = Site.load(site_file)
    t, x, y = sim.waypoint_track([(9.85, 3.5), (9.85, 5.5)], 1.0)
    p = sim.Person("p", [sim.Tag(0x1001, "right_wrist")], 0, t, x, y)
    radio = sim.Radio(noise_db=0, body_scale=0, quant_db=0, sensitivity_dbm=-300,
                      rss_max_dbm=100)
    h = sim.mount_geometry("right_wrist")[1]
    for r in sim.simulate(site, [p], radio, 1)[::5]:
        px, py, _ = p.at(np.array([r.t]))
        assert r.rss == pytest.approx(site.model_rss(r.ap, float(px[0]), float(py[0]), h, 0),
                                      abs=1e-4)


def test_body_shadowing_model():
    radio = sim.Radio()
    tag = np.array([[0.0, 0.0, 1.5]])
    ap_front, ap_back = np.array([10.0, 0.0, 1.5]), np.array([-10.0, 0.0, 1.5])
    east = np.array([0.0])
    assert sim.body_loss("chest", east, tag, ap_front, radio)[0] == pytest.approx(0)
    assert sim.body_loss("chest", east, tag, ap_back, radio)[0] == pytest.approx(12)
    assert sim.body_loss("back", east, tag, ap_front, radio)[0] == pytest.approx(12)
    side = sim.body_loss("chest", east, tag, np.array([0.0, 10.0, 1.5]), radio)[0]
    assert side == pytest.approx(12 * 0.5 ** 1.5)
    above = sim.body_loss("chest", east, tag, np.array([-1.0, 0.0, 2.5]), radio)[0]
    assert above == pytest.approx(12 * math.cos(math.atan2(1.0, 1.0)))
    assert sim.body_loss("none", east, tag, ap_back, radio)[0] == 0


def test_sensitivity_loss_and_rate(tmp_path, site_file):
    cap, _ = _run(tmp_path, site_file, "--sensitivity-dbm", "-60", "--noise-db", "0")
    _, _, frames = _frames(cap)
    assert frames and all(f.rssi_dbm >= -60 for _, f in frames)
    full, _ = _run(tmp_path, site_file, "--sensitivity-dbm", "-200", name="full")
    lossy, _ = _run(tmp_path, site_file, "--sensitivity-dbm", "-200", "--loss", "0.3",
                    name="lossy")
    n_full, n_lossy = len(_frames(full)[2]), len(_frames(lossy)[2])
    dur = sum(math.dist(a, b) for a, b in zip(tinysite.WALK, tinysite.WALK[1:])) / 1.1
    assert n_full == pytest.approx(10 * dur * len(tinysite.APS), abs=len(tinysite.APS))
    assert n_lossy / n_full == pytest.approx(0.7, abs=0.05)


@pytest.mark.parametrize("adapter", ["nrf", "sensniff", "ti", "xbee", "xbee2", "node",
                                     "candump", "csv"])
def test_every_adapter_round_trips_through_the_c_parser(tmp_path, site_file, adapter):
    cap, _ = _run(tmp_path, site_file, "--adapter", adapter, "--seed", "4", "--random-walk",
                  "bob:5", name=adapter)
    h, recs, frames = _frames(cap)
    ref, _ = _run(tmp_path, site_file, "--adapter", "sensniff", "--seed", "4", "--random-walk",
                  "bob:5", name=adapter + "_ref")
    _, _, ref_frames = _frames(ref)
    assert len(frames) == len(ref_frames) > 500
    got = sorted((f.ap if f.ap is not None else s.ap, f.tag, f.rssi_dbm) for s, f in frames)
    want = sorted((s.ap, f.tag, f.rssi_dbm) for s, f in ref_frames)
    assert got == want
    assert {f.tag for _, f in frames} == {0x1001, 0x1002}


def test_truth_file(tmp_path, site_file):
    _, truth = _run(tmp_path, site_file)
    rows = list(csv.DictReader(truth.open()))
    assert list(rows[0]) == ["t", "entity", "x", "y", "floor", "room", "heading"]
    assert (float(rows[0]["x"]), float(rows[0]["y"])) == tinysite.WALK[0]
    assert (float(rows[-1]["x"]), float(rows[-1]["y"])) == pytest.approx(tinysite.WALK[-1],
                                                                         abs=0.12)
    assert rows[0]["room"] == "west" and rows[-1]["room"] == "east"
    assert float(rows[1]["t"]) - float(rows[0]["t"]) == pytest.approx(0.1)
    step = math.dist((float(rows[1]["x"]), float(rows[1]["y"])),
                     (float(rows[0]["x"]), float(rows[0]["y"])))
    assert step == pytest.approx(0.11, abs=1e-3)  # 1.1 m/s at 10 rows/s
    assert float(rows[0]["heading"]) == pytest.approx(math.degrees(math.atan2(1.0, 7.5)), abs=0.1)


def test_random_walk_never_crosses_a_wall(site_file):
    site = Site.load(site_file)
    rng = np.random.default_rng(3)
    pts = sim.random_walk_points(site, 0, 60, 1.5, rng)
    door = 0
    for a, b in zip(pts, pts[1:]):
        assert math.dist(a, b) <= (1.5 + 2 * 0.3 * math.sqrt(2)) * site.cell_size_m + 1e-3
        if (a[0] - 10) * (b[0] - 10) < 0:  # crossed the inner wall line: only at the door
            door += 1
            y = a[1] + (b[1] - a[1]) * (10 - a[0]) / (b[0] - a[0])
            assert 2 <= y <= 3
        assert site.cell_at(0, *b) is not None
    assert len(pts) > 40
    # Not on the cell centres (the grid lines of the tracker).
    assert sum(1 for x, y in pts if abs(x % 1 - 0.5) > 0.05) > len(pts) / 2


def test_bad_arguments_are_reported(tmp_path, site_file, capsys):
    out = str(tmp_path / "x.trkcap")
    assert sim.main(["--site", str(site_file), "-o", out]) == 2
    assert "nothing to simulate" in capsys.readouterr().err
    assert sim.main(["--site", str(site_file), "-o", out, "--walk", WALK,
                     "--adapter", "nosuch"]) == 2
    assert "unknown adapter 'nosuch'" in capsys.readouterr().err


def test_apset_limits_the_hearing_aps(tmp_path, site_file, capsys):
    site = Site.load(site_file)
    assert site.apset("all") == list(range(len(tinysite.APS)))
    t, x, y = sim.waypoint_track(tinysite.WALK, 1.1)
    person = sim.Person("p", [sim.Tag(0x1001, "none")], 0, t, x, y)
    recs = sim.simulate(site, [person], sim.Radio(sensitivity_dbm=-200), 1, aps=[1, 3])
    assert {r.ap for r in recs} == {1, 3}
    assert sim.main(["--site", str(site_file), "-o", str(tmp_path / "x.trkcap"), "--walk", WALK,
                     "--apset", "nope"]) == 2
    assert "AP set 'nope': not found" in capsys.readouterr().err
