"""Working without a survey (issue 14): trk-sim's tag level and node-to-node beacons, and
the true-map site of trk-learn nosurvey."""
import numpy as np
import pytest

from trktools import nosurvey, sim, tinysite
from trktools.sitelib import Site


@pytest.fixture(scope="module")
def site_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("site") / "tiny.site"
    tinysite.write(p)
    return p


def _person():
    t, x, y = sim.waypoint_track(tinysite.WALK, 1.1)
    return sim.Person("p", [sim.Tag(0x1001, "none")], 0, t, x, y)


def _clean(**kw):
    return sim.Radio(noise_db=0, quant_db=0, sensitivity_dbm=-300, rss_max_dbm=100, body_scale=0, **kw)


def test_tag_level_shifts_every_tag_reading(site_file):
    site = Site.load(site_file)
    p = _person()
    base = sim.simulate(site, [p], _clean(), 1)
    weak = sim.simulate(site, [p], _clean(tag_level_db=-16), 1)
    assert len(base) == len(weak) > 100
    assert all(w.rss - b.rss == pytest.approx(-16) for w, b in zip(weak, base))


def test_node_beacons_are_the_model_between_nodes_and_leave_the_tags_alone(site_file):
    site = Site.load(site_file)
    p = _person()
    ids = {a["id"] for a in site.aps}
    tags_only = sim.simulate(site, [p], _clean(ap_offset_db=3), 2)
    both = sim.simulate(site, [p], _clean(ap_offset_db=3, node_rate_hz=2), 2)
    nodes = [r for r in both if r.tag in ids]
    tags = [r for r in both if r.tag not in ids]
    # The tags' receptions are the same with and without the beacons (own random stream).
    assert [(r.t, r.ap, r.rss) for r in tags] == [(r.t, r.ap, r.rss) for r in tags_only]
    # Every ordered pair of distinct nodes, about 2 beacons per second.
    pairs = {(r.ap, r.tag) for r in nodes}
    assert len(pairs) == site.n_aps * (site.n_aps - 1)
    assert len(nodes) == pytest.approx(2 * p.duration * len(pairs), rel=0.05)
    assert all(site.aps[r.ap]["id"] != r.tag for r in nodes)
    # Without noise each pair reads one value: the receiver's model at the transmitter's
    # position and height plus the receiver's AP offset (the same for every node it hears).
    off = {}
    for r in nodes:
        tx = next(a for a in site.aps if a["id"] == r.tag)
        model = site.model_rss(r.ap, tx["x"], tx["y"], tx["z"], tx["floor"])
        off.setdefault(r.ap, set()).add(round(r.rss - model, 3))
    assert all(len(v) == 1 for v in off.values())
    assert len({next(iter(v)) for v in off.values()}) == site.n_aps   # the offsets differ


def test_true_map_site_is_the_simulators_reality(site_file, tmp_path):
    """The true map at a cell centre is what trk-sim reads there without noise."""
    site = Site.load(site_file)
    out = tmp_path / "true.site"
    nosurvey.true_map_site(site_file, out, seed=4, room_dev=5.0, local_dev=2.0, ap_off=3.0)
    true = Site.load(out)                      # the loader checks the rewritten CRC
    base_map, true_map = site.rss_map(), true.rss_map()
    assert true_map.shape == base_map.shape
    assert not np.allclose(true_map, base_map)
    # trk-sim at a few cell centres, standing still, no noise: the same values.
    for c in range(0, site.n_cells, max(1, site.n_cells // 7)):
        x, y = float(site.cell_x[c]), float(site.cell_y[c])
        p = sim.Person("s", [sim.Tag(0x1001, "none")], 0, np.array([0.0, 1.0]), np.array([x, x]),
                       np.array([y, y]))
        recs = sim.simulate(site, [p], _clean(room_dev_db=5.0, local_dev_db=2.0, ap_offset_db=3.0), 4)
        for r in recs[:site.n_aps]:
            assert r.rss - site.model_rss(r.ap, x, y, site.rx_height_m, 0) == pytest.approx(
                true_map[c, r.ap] - base_map[c, r.ap], abs=0.011)
