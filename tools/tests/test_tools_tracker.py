"""Bindings of libtrack's tracker and baselines (tools/trktools/libtrack.py) on a small site."""
from __future__ import annotations

import math

import numpy as np
import pytest

from trktools import ffi as trkffi

if not trkffi.lib_path().exists():
    pytest.skip(f"{trkffi.lib_path()} not built (run `make` first)", allow_module_level=True)

from trktools import libtrack as lt  # noqa: E402

import _synth_site as synth  # noqa: E402

WALK = [(1.5, 4.5), (2.5, 3.5), (3.5, 2.5), (3.5, 1.5), (4.5, 0.5), (5.5, 0.5), (6.5, 1.5),
        (7.5, 2.5), (8.5, 3.5), (8.5, 4.5), (7.5, 5.5), (6.5, 5.5)]


@pytest.fixture(scope="module")
def site_arrays():
    return synth.build()


@pytest.fixture(scope="module")
def site(site_arrays):
    xy, rmap, off, idx, rooms = site_arrays
    return lt.Site.from_arrays(xy, rmap, off, idx, synth.AP_IDS, step_m=2.0, dt_s=1.0,
                               rooms=rooms, room_names=["west", "east"], ap_xyz=[(x, y, 1.0) for x, y in synth.APS])


def test_site_view(site, site_arrays):
    xy = site_arrays[0]
    assert site.n_cells == 60 and site.n_aps == 6
    np.testing.assert_allclose(site.cells_xy(), xy)
    assert list(site.ap_ids()) == synth.AP_IDS
    assert site.room_name(1) == "east"
    assert list(site.cell_rooms()[:5]) == [0] * 5
    np.testing.assert_allclose(site.rss_dbm(), site_arrays[1], atol=0.006)


def test_noiseless_walk_reconstructed(site, site_arrays):
    rmap = site_arrays[1]
    trk = lt.Tracker(site, lag=3, entity=42, **lt.SEED_SETTINGS)  # exact cells: hard output
    got_sm = []
    for i, (x, y) in enumerate(WALK):
        res = trk.update(synth.meas_at_cell(rmap, synth.cell_at(x, y)), dt=1.0, t=float(i))
        assert res.rt is not None and res.rt.kind == "rt"
        assert (res.rt.x, res.rt.y) == (x, y)
        assert res.rt.entity == 42
        assert res.rt.room == (0 if x < 5 else 1)
        assert res.restarted == (i == 0)
        assert len(res.smoothed) == (1 if i >= 3 else 0)
        got_sm += res.smoothed
    got_sm += trk.flush()
    assert [(p.x, p.y) for p in got_sm] == WALK
    assert all(p.kind == "smoothed" for p in got_sm)
    assert [p.t for p in got_sm] == [float(i) for i in range(len(WALK))]


def test_run_arrays_and_determinism(site, site_arrays):
    rmap = site_arrays[1]
    rng = np.random.default_rng(5)
    ms = []
    for x, y in WALK * 3:
        m = synth.meas_at_cell(rmap, synth.cell_at(x, y))
        ms.append({k: v + float(rng.normal(0, 4)) for k, v in m.items()})
    a = lt.Tracker(site, max_paths=20).run(ms)
    b = lt.Tracker(site, max_paths=20).run(ms)
    assert a["rt_xy"].shape == (len(ms), 2) and a["sm_xy"].shape == (len(ms), 2)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    # the smoothed track is walkable: consecutive cells are in the reach table
    off, idx = site_arrays[2], site_arrays[3]
    for c0, c1 in zip(a["sm_cell"][:-1], a["sm_cell"][1:]):
        assert c1 in idx[off[c0]:off[c0 + 1]]


def test_empty_and_unknown(site, site_arrays):
    rmap = site_arrays[1]
    trk = lt.Tracker(site)
    m = synth.meas_at_cell(rmap, 13)
    m[987654] = -40.0
    res = trk.update(m)
    assert res.n_unknown_aps == 1 and res.n_pairs == 6
    res = trk.update({})
    assert res.rt is None and res.smoothed == []
    res = trk.update(synth.meas_at_cell(rmap, 13))
    assert res.steps == 2


def test_multi_tag(site, site_arrays):
    rmap = site_arrays[1]
    trk = lt.Tracker(site, **lt.SEED_SETTINGS)
    m = synth.meas_at_cell(rmap, 20)
    res = trk.update([m, {k: v - 1.0 for k, v in m.items()}])
    assert res.n_pairs == 12 and res.rt.cell == 20


def test_baselines(site, site_arrays):
    rmap = site_arrays[1]
    for c in (0, 17, 59):
        m = synth.meas_at_cell(rmap, c)
        f = lt.basic(site, m)
        assert f.cell == c and f.cost < 1e-6 and f.n_pairs == 6
        w = lt.wls(site, m)
        assert w.cell == c
    assert lt.basic(site, synth.meas_at_cell(rmap, 5), n_strongest=2).n_pairs == 2
    with pytest.raises(lt.TrkError) as e:
        lt.basic(site, {})
    assert e.value.status == -9


def test_start_cells(site, site_arrays):
    rmap = site_arrays[1]
    cells = lt.start_cells(site, synth.meas_at_cell(rmap, 24))
    assert cells[0] == 24 and len(set(cells.tolist())) == len(cells) <= 41
    assert len(lt.start_cells(site, synth.meas_at_cell(rmap, 24), start_levels=0)) == 1


def test_memory_and_errors(site):
    assert lt.tracker_mem_size() <= 16384
    assert lt.Tracker(site).mem_size == lt.tracker_mem_size()
    assert lt.tracker_mem_size(max_paths=1000) > lt.tracker_mem_size()
    with pytest.raises(lt.TrkError) as e:
        lt.Tracker(site, max_paths=0)
    assert e.value.status == -1
    with pytest.raises(lt.TrkError) as e:
        lt.Tracker(site, lag=100000)
    assert e.value.status == -3
    with pytest.raises(TypeError):
        lt.Tracker(site, no_such_setting=1)
    trk = lt.Tracker(site)
    with pytest.raises(lt.TrkError):
        trk.update({1000: float("nan")})
    with pytest.raises(lt.TrkError):
        trk.update({1000: -50.0}, dt=-1.0)


def test_heading(site, site_arrays):
    rmap = site_arrays[1]
    trk = lt.Tracker(site, **lt.SEED_SETTINGS)   # heading arithmetic on exact cell centres
    hs = [trk.update(synth.meas_at_cell(rmap, synth.cell_at(0.5 + i, 3.5))).rt.heading
          for i in range(4)]
    assert hs[0] is None and all(abs(h) < 1e-5 for h in hs[1:])
    assert math.isclose(trk.update(synth.meas_at_cell(rmap, synth.cell_at(3.5, 5.5))).rt.heading,
                        math.atan2(5.5 - 3.5, 3.5 - 2.0), abs_tol=1e-5)


def test_load_compiled_office(tmp_path):
    """A site file compiled by track-site from examples/office, loaded by the C loader."""
    import subprocess

    from trktools import build
    exe = build.artefact("daemon", "track-site", "track-site")
    if not exe.exists():
        pytest.skip(f"{exe} not built (run `make` first)")
    office = build.REPO / "examples" / "office" / "office.json"
    out = tmp_path / "office-2.site"
    subprocess.run([str(exe), "compile", str(office), "-o", str(out), "--cell", "2"], check=True,
                   stdout=subprocess.DEVNULL)
    site = lt.Site.load(out)
    assert site.n_aps == 57 and site.n_cells > 300
    xy = site.cells_xy()
    ids = site.ap_ids()
    ffi, _ = trkffi.load()
    # a noiseless measurement of a cell's own fingerprint (the 10 strongest APs)
    c = int(np.argmin(np.hypot(xy[:, 0] - 45.0, xy[:, 1] - 8.4)))
    row = np.nan_to_num(site.rss_dbm()[c], nan=-999.0)
    best = np.argsort(row)[::-1][:10]
    meas = {int(ids[a]): float(row[a]) for a in best}
    assert lt.basic(site, meas).cell == c
    res = lt.Tracker(site).update(meas)
    assert res.rt.cell == c and site.room_name(res.rt.room) == "corridor"


def test_one_declaration_for_both_bindings(tmp_path):
    """sitelib and ffi share one cffi instance (one cdef of trk_site_t), so a site loaded by
    sitelib is handed to the tracker as is, and both loaders see the same tables."""
    import subprocess

    from trktools import build, sitelib
    assert sitelib.load()[0] is trkffi.load()[0]
    ffi, lib = trkffi.load()
    assert ffi.sizeof("trk_site_store_t") == lib.trk_abi_sizeof(b"trk_site_store_t")
    exe = build.artefact("daemon", "track-site", "track-site")
    if not exe.exists():
        pytest.skip(f"{exe} not built (run `make` first)")
    out = tmp_path / "office-2.site"
    subprocess.run([str(exe), "compile", str(build.REPO / "examples" / "office" / "office.json"),
                    "-o", str(out), "--cell", "2"], check=True, stdout=subprocess.DEVNULL)
    s = sitelib.Site.load(out)
    via_sitelib = lt.Site(s.c, [s])
    direct = lt.Site.load(out)
    assert via_sitelib.n_cells == direct.n_cells == s.n_cells
    assert np.array_equal(via_sitelib.cells_xy(), direct.cells_xy())
    assert direct.ptr.plan.n_walls == s.c.plan.n_walls > 0
    meas = {int(a): -60.0 for a in direct.ap_ids()[:5]}
    assert lt.basic(via_sitelib, meas).cell == lt.basic(direct, meas).cell


# -- body shadowing compensation (trk/body.h through libtrack.Body) ---------------------------
BODY_TAG = 0x10


def _shadowed_walk(rmap, a_max_db: float, noise_db: float, seed: int):
    """A chest tag walking WALK four times: the map RSS minus the parametric body loss of
    docs/body.md (the AP behind the walker loses up to a_max_db), plus noise."""
    rng = np.random.default_rng(seed)
    pts = WALK * 4
    truth, ms = [], []
    for i, (x, y) in enumerate(pts):
        (px, py), (qx, qy) = pts[max(i - 1, 0)], pts[min(i + 1, len(pts) - 1)]
        heading = math.atan2(qy - py, qx - px)   # the walking direction
        m = synth.meas_at_cell(rmap, synth.cell_at(x, y))
        out = {}
        for ap, v in m.items():
            ax, ay = synth.APS[synth.AP_IDS.index(ap)]
            phi = math.atan2(ay - y, ax - x) - heading
            elev = math.atan2(0.3, math.hypot(ax - x, ay - y))
            loss = a_max_db * ((1 - math.cos(phi)) / 2) ** 1.5 * math.cos(elev)
            out[ap] = v - loss + float(rng.normal(0, noise_db))
        truth.append((x, y))
        ms.append(out)
    return np.array(truth), ms


def _mean_err(res, truth):
    return float(np.mean(np.hypot(*(res["sm_xy"] - truth).T)))


def test_body_none_is_bit_identical(site, site_arrays):
    truth, ms = _shadowed_walk(site_arrays[1], 12.0, 2.0, seed=3)
    plain = lt.Tracker(site, max_paths=30, lag=3).run(ms)
    trk = lt.Tracker(site, max_paths=30, lag=3, body=lt.Body([(BODY_TAG, "chest")]))
    assert not trk.compensating
    with_body = trk.run(ms)
    for k in plain:
        np.testing.assert_array_equal(plain[k], with_body[k])


def test_body_compensation_lowers_error(site, site_arrays):
    truth, ms = _shadowed_walk(site_arrays[1], 25.0, 1.0, seed=7)
    errs = {}
    for model in (None, "ou", "table"):
        trk = lt.Tracker(site, max_paths=30, lag=3,
                         body=lt.Body([(BODY_TAG, "chest")], model=model, normalize=False))
        assert trk.compensating == (model is not None)
        errs[model] = _mean_err(trk.run(ms), truth)
        if model is not None:
            assert trk.body_heading is not None   # the tracker's heading reached the body
    assert errs["table"] < errs[None]


def test_body_settings_rejected(site):
    with pytest.raises(ValueError):
        lt.Body([(1, "chest")], model="magic")
    with pytest.raises(lt.TrkError):
        lt.Body([(1, "elbow")])
    with pytest.raises(lt.TrkError):   # duplicate tag id
        lt.Tracker(site, body=lt.Body([(1, "chest"), (1, "back")]))
    trk = lt.Tracker(site, body=lt.Body([(1, "chest"), (2, "back")], model="ou"))
    trk.update([{1000: -60.0}, {}], dt=1.0)
    assert trk.body_tag_flags(0) == 0
    assert trk.body_tag_flags(1) & 0x2     # TRK_BODY_TAG_MISSING: back tag not in the update


def test_body_calibration_offset(site):
    chest = lt.Body.rotation_mean_db(0)
    wrist = lt.Body.rotation_mean_db(2)
    assert chest < wrist < 0          # A_max 12 dB on the chest, 6 dB on the wrist
    body = lt.Body([(1, "chest"), (2, "right_wrist"), (3, "back", 0.0)], calibrate=True)
    assert [t[2] for t in body.tags] == [chest, wrist, 0.0]
    assert lt.Tracker(site, body=body).compensating   # an offset alone installs the hook
    assert not lt.Tracker(site, body=lt.Body([(1, "chest")], model=None)).compensating
