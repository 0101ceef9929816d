"""Reference filters (trktools.filters) on the synthetic two-room site of _synth_site: the
map view mirrors the site, the KF follows a walk, the PF respects the wall (and crosses it
when the reach table allows), the smoother beats the filter on a noisy walk."""
from __future__ import annotations

import numpy as np
import pytest

from trktools import ffi as trkffi

if not trkffi.lib_path().exists():
    pytest.skip(f"{trkffi.lib_path()} not built (run `make` first)", allow_module_level=True)

from trktools import filters  # noqa: E402
from trktools import libtrack as lt  # noqa: E402

import _synth_site as synth  # noqa: E402


def _site(reach=None):
    xy, rmap, off, idx, rooms = synth.build()
    if reach is not None:
        off, idx = reach
    return lt.Site.from_arrays(xy, rmap, off, idx, synth.AP_IDS, step_m=2.0, dt_s=1.0,
                               rooms=rooms, room_names=["west", "east"]), rmap


def _euclid_reach(xy, step=2.0):
    """Every cell within step in a straight line: the wall does not count."""
    d = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    off, idx = [0], []
    for c in range(len(xy)):
        idx.extend(np.nonzero(d[c] <= step + 1e-6)[0].tolist())
        off.append(len(idx))
    return np.array(off), np.array(idx)


@pytest.fixture(scope="module")
def walled():
    return _site()


def test_mapview_mirrors_the_site(walled):
    site, rmap = walled
    mv = filters.MapView.of(site)
    np.testing.assert_allclose(mv.rss, np.round(rmap, 2), atol=0.006)
    pts = np.array([[0.2, 0.2], [9.9, 5.9], [5.5, 4.5], [-1.0, 2.0], [10.5, 1.0]])
    assert list(mv.cell_of(pts)) == [0, 59, synth.cell_at(5.5, 4.5), -1, -1]
    a, b = synth.cell_at(4.5, 4.5), synth.cell_at(5.5, 4.5)        # across the wall
    c = synth.cell_at(3.5, 4.5)
    assert list(mv.allowed(np.array([a, a, a, -1]), np.array([b, c, a, a]))) == [False, True, True, False]
    m = mv.allowed_matrix(np.array([a, c]), np.array([b, c, a]))
    assert m.tolist() == [[False, True, True], [False, True, True]]


def test_kalman_follows_a_noiseless_walk(walled):
    site, rmap = walled
    path = [(0.5 + k * 0.5, 2.5) for k in range(9)]      # 0.5 m/s along y = 2.5, west room
    meas = [synth.meas_at_cell(rmap, synth.cell_at(x, y)) for x, y in path]
    est = filters.kalman(site, meas, noise_db=0.0)
    err = np.hypot(*(est - np.array(path)).T)
    assert est.shape == (9, 2)
    assert err.max() < 1.0 and err[-3:].mean() < 0.7


def _jump_run(site, rmap, **kw):
    """4 updates at (3.5, 4.5), then 3 at (5.5, 4.5): 2 m away straight across the wall,
    much farther through the door (y < 1)."""
    a, b = synth.cell_at(3.5, 4.5), synth.cell_at(5.5, 4.5)
    meas = [synth.meas_at_cell(rmap, a)] * 4 + [synth.meas_at_cell(rmap, b)] * 3
    return filters.particle(site, meas, noise_db=1.0, n_particles=400, seed=3, inject=0.0, **kw)


def _east_weight(run, t):
    return float(run.ws[t][run.xs[t][:, 0] > 5.0].sum())


def test_particles_do_not_cross_the_wall(walled):
    site, rmap = walled
    run = _jump_run(site, rmap)
    mv = filters.MapView.of(site)
    assert run.est[3, 0] < 5.0
    for t in range(1, 7):               # no weighted particle made a move the table forbids
        w = run.ws[t] > 0
        assert np.all(mv.allowed(run.prev[t][w], run.cs[t][w]))
        assert np.all(run.ws[t][run.cs[t] < 0] == 0)
    assert _east_weight(run, 4) < 0.5   # the measurement says east, the wall says no


def test_particles_cross_where_the_reach_table_allows():
    xy = synth.build()[0]
    site, rmap = _site(_euclid_reach(xy))
    run = _jump_run(site, rmap)
    assert run.est[3, 0] < 5.0
    assert _east_weight(run, 4) > 0.5
    assert run.est[5, 0] > 5.0


def test_smoother_beats_filter_on_a_noisy_walk(walled):
    site, rmap = walled
    rng = np.random.default_rng(11)
    path = [(1.5, 5.5), (2.5, 4.5), (3.5, 3.5), (3.5, 2.5), (4.5, 1.5), (4.5, 0.5), (5.5, 0.5),
            (6.5, 1.5), (7.5, 2.5), (8.5, 3.5), (8.5, 4.5), (7.5, 5.5), (6.5, 5.5)]
    errs_pf, errs_pfs = [], []
    mv = filters.MapView.of(site)
    for rep in range(4):
        meas = [{ap: v + rng.normal(0, 6.0) for ap, v in
                 synth.meas_at_cell(rmap, synth.cell_at(x, y)).items()} for x, y in path]
        run = filters.particle(site, meas, noise_db=6.0, n_particles=300, seed=rep, mapview=mv)
        sm = filters.smooth(run, mv)
        truth = np.array(path)
        errs_pf.append(np.hypot(*(run.est - truth).T).mean())
        errs_pfs.append(np.hypot(*(sm - truth).T).mean())
        assert np.isfinite(sm).all()
    assert np.mean(errs_pfs) < np.mean(errs_pf)


def test_smoother_of_an_empty_run_is_nan(walled):
    site, _ = walled
    run = filters.particle(site, [{}, {}], noise_db=4.0, n_particles=50)
    assert np.isnan(run.est).all()
    assert np.isnan(filters.smooth(run, filters.MapView.of(site))).all()
