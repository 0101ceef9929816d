"""trk-sim's measured effects (simfield.py, --radio presets): correlated fields have the
asked spread and correlation, receiver modules report each packet with their offsets, the
per-person field changes between people while the fixed one does not, and the defaults are
untouched by the new effects."""
import numpy as np
import pytest

from trktools import sim, simfield, tinysite
from trktools.sitelib import Site


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    p = tmp_path_factory.mktemp("site") / "tiny.site"
    tinysite.write(p)
    return Site.load(p)


def test_field_spread_and_correlation():
    rng = np.random.default_rng(4)
    sds, near, far = [], [], []
    for _ in range(40):
        f = simfield.Field(rng, 3.0, 0.8)
        x, y = rng.uniform(0, 50, 400), rng.uniform(0, 50, 400)
        v, v_near, v_far = f(x, y), f(x + 0.1, y), f(x + 4.0, y)
        sds.append(np.std(v))
        near.append(np.corrcoef(v, v_near)[0, 1])
        far.append(np.corrcoef(v, v_far)[0, 1])
    assert np.mean(sds) == pytest.approx(3.0, rel=0.1)
    assert np.mean(near) == pytest.approx(np.exp(-0.1 ** 2 / (2 * 0.8 ** 2)), abs=0.03)
    assert abs(np.mean(far)) < 0.05            # exp(-12.5): nothing left at 5 L
    assert np.all(simfield.Field(rng, 0.0, 0.8)(x, y) == 0)
    with pytest.raises(ValueError):
        simfield.Field(rng, 1.0, 0.0)


def _person(name, tag):
    t, x, y = sim.waypoint_track(tinysite.WALK, 1.1)
    return sim.Person(name, [sim.Tag(tag, "none")], 0, t, x, y)


def test_two_modules_report_each_packet_with_their_offset(site):
    radio = sim.Radio(noise_db=0, quant_db=0, sensitivity_dbm=-300, rss_max_dbm=1e9, modules=2,
                      module_offset_db=4.0, rate_hz=5)
    recs = sim.simulate(site, [_person("a", 1)], radio, seed=3)
    one = sim.simulate(site, [_person("a", 1)], sim.Radio(noise_db=0, quant_db=0, sensitivity_dbm=-300,
                                                            rss_max_dbm=1e9, rate_hz=5), seed=3)
    m1 = {(r.ap, r.seq, round(r.t, 6)): r for r in recs if r.rx == 1}
    m2 = {(r.ap, r.seq, round(r.t - 0.001, 6)): r for r in recs if r.rx == 2}
    assert len(m1) == len(m2) == len(one) and set(m1) == set(m2)
    for k in m1:
        assert m2[k].rss - m1[k].rss == pytest.approx(4.0)
    # centred: the modules' mean is the one-module RSS
    ref = {(r.ap, r.seq, round(r.t, 6)): r.rss for r in one}
    for k, r in m1.items():
        assert (r.rss + m2[k].rss) / 2 == pytest.approx(ref[k])


def test_session_field_is_per_person_the_fixed_field_is_not(site):
    base = dict(noise_db=0, quant_db=0, sensitivity_dbm=-300, rss_max_dbm=1e9, rate_hz=20)
    def diff(**kw):
        recs = sim.simulate(site, [_person("a", 1), _person("b", 2)], sim.Radio(**base, **kw), seed=9)
        a = {(r.ap, r.seq): r.rss for r in recs if r.tag == 1}
        b = {(r.ap, r.seq): r.rss for r in recs if r.tag == 2}
        return np.array([a[k] - b[k] for k in a if k in b])
    # same path: small differences only from each tag's own random phase along the path
    fixed, session = diff(field_dev_db=4.0), diff(session_dev_db=4.0)
    assert np.std(session) > 2.0 > 4 * np.std(fixed)


def test_defaults_unchanged_by_the_new_effects(site):
    """The new effects draw from their own streams: off, the receptions are bit-identical to
    those of a Radio that sets them to their defaults explicitly and of the old fields only."""
    p = [_person("a", 1)]
    a = sim.simulate(site, p, sim.Radio(room_dev_db=3, ap_offset_db=2, loss=0.1), seed=5)
    b = sim.simulate(site, p, sim.Radio(room_dev_db=3, ap_offset_db=2, loss=0.1, modules=1,
                                        module_offset_db=0, field_dev_db=0, fading_db=0), seed=5)
    assert [(r.t, r.ap, r.rss, r.rx) for r in a] == [(r.t, r.ap, r.rss, r.rx) for r in b]
    assert {r.rx for r in a} == {1}


def test_radio_preset_then_options(tmp_path):
    args = sim.build_parser().parse_args(["--site", "s", "-o", "o", "--radio", "ble-flat",
                                          "--noise-db", "2"])
    r = sim.radio_of_args(args)
    assert r.noise_db == 2 and r.rate_hz == 3.2 and r.modules == 2
    d = sim.radio_of_args(sim.build_parser().parse_args(["--site", "s", "-o", "o"]))
    assert d == sim.Radio()
