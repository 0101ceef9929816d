"""trk-calib: the per-tag offset of seed sec. 3.6.2.2 (mean over a full rotation of measured
minus reference RSS) from a capture of a person turning in place, decoded by the real parsers."""
import json
import math

import numpy as np
import pytest

from trktools import calib, capfile, sim, tinysite
from trktools.sitelib import Site

SPOT = (5.0, 3.0)
TAGS = {0x1001: ("chest", -4.0), 0x1002: ("back", 2.5)}  # mount, device offset [dB]
TURN_S = 72.0    # one full turn, 5 deg/s
RATE_HZ = 10.0


@pytest.fixture(scope="module")
def site_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("site") / "tiny.site"
    tinysite.write(p)
    return p


def _turn(site, radio):
    """Receptions of every tag while the wearer turns once in place (counter-clockwise)."""
    x, y = SPOT
    tq = np.arange(0.0, TURN_S, 1.0 / RATE_HZ)
    heading = 2 * math.pi * tq / TURN_S
    z = site.rx_height_m
    tag_xyz = np.column_stack([np.full(len(tq), x), np.full(len(tq), y), np.full(len(tq), z)])
    recs, expected = [], {}
    for tag, (mount, dev) in TAGS.items():
        diffs = []
        for a, ap in enumerate(site.aps):
            ap_xyz = np.array([ap["x"], ap["y"], ap["z"]])
            model = site.model_rss(a, x, y, z, 0)
            rss = np.round(model + dev - sim.body_loss(mount, heading, tag_xyz, ap_xyz, radio))
            diffs.append(rss.mean() - model)
            recs += [sim.Reception(float(t), a, tag, i % 256, float(v))
                     for i, (t, v) in enumerate(zip(tq, rss))]
        expected[tag] = float(np.mean(diffs))
    recs.sort(key=lambda r: (r.t, r.ap, r.tag))
    return recs, expected


@pytest.fixture(scope="module")
def capture(site_file, tmp_path_factory):
    site = Site.load(site_file)
    recs, expected = _turn(site, sim.Radio(noise_db=0.0))
    path = tmp_path_factory.mktemp("cap") / "turn.trkcap"
    header = capfile.Header(created="2026-12-13T09:00:00Z", command="test_body_calib.py",
                            notes=["one person turning in place"])
    sim.write_capture(path, site, [], recs, "sensniff", 1_700_000_000_000_000, header, seed=1)
    return path, expected


def test_offset_is_the_mean_over_the_turn(site_file, capture, tmp_path, capsys):
    path, expected = capture
    out = tmp_path / "calib.json"
    rc = calib.main(["--site", str(site_file), "--capture", str(path), "--at", "5,3",
                     "--reference", "model", "--json", str(out)])
    assert rc == 0
    doc = json.loads(out.read_text())
    got = {t["id"]: t for t in doc["tags"]}
    assert set(got) == set(TAGS)
    for tag, want in expected.items():
        # 1 s windows of a uniform turn weigh every orientation alike: the result is the mean
        # over the rotation, device offset plus mean body loss (quantisation included).
        assert got[tag]["offset_db"] == pytest.approx(want, abs=0.05)
        assert got[tag]["n_aps"] == len(tinysite.APS)
        assert got[tag]["n_windows"] == int(TURN_S)
    # The body loss is negative on average, so the offset is below the device offset, and the
    # two tags differ by their device offsets (their body losses average alike over a turn).
    assert got[0x1001]["offset_db"] < -4.0
    assert got[0x1002]["offset_db"] - got[0x1001]["offset_db"] == pytest.approx(6.5, abs=0.3)
    text = capsys.readouterr().out
    assert "tag,offset_db,std_db,n_aps,n_windows,n_packets" in text
    assert "0x1001," in text


def test_map_reference_and_tag_selection(site_file, capture, capsys):
    path, expected = capture
    site = Site.load(site_file)
    cell = site.cell_at(0, *SPOT)
    ref = calib.reference(site, *SPOT, 0, "map")
    assert ref == {a["id"]: pytest.approx(v) for a, v in zip(site.aps, site.rss_map()[cell])}
    rd = calib.read_capture(path)
    assert {r.ap for r in rd} == {a["id"] for a in tinysite.APS}
    res = calib.tag_offsets(rd, ref, {}, tags=[0x1002])
    assert [r.tag for r in res] == [0x1002]
    # The map cell differs from the exact point by the map's own error, averaged over the APs.
    model = calib.reference(site, *SPOT, 0, "model")
    shift = np.mean([model[k] - ref[k] for k in ref])
    assert res[0].offset_db == pytest.approx(expected[0x1002] + shift, abs=0.05)


def test_coverage_drops_aps_that_hear_only_one_side(site_file, capture):
    path, _ = capture
    rd = calib.read_capture(path)
    site = Site.load(site_file)
    ref = calib.reference(site, *SPOT, 0, "model")
    # AP 1 hears the chest tag only during the first quarter of the turn.
    t0 = min(r.t for r in rd)
    cut = [r for r in rd if not (r.ap == 1 and r.tag == 0x1001 and r.t - t0 > TURN_S / 4)]
    full = calib.tag_offsets(rd, ref, {}, tags=[0x1001])[0]
    part = calib.tag_offsets(cut, ref, {}, tags=[0x1001], min_coverage=0.5)[0]
    assert full.n_aps == 4 and part.n_aps == 3 and 1 not in part.per_ap
    assert part.offset_db == pytest.approx(np.mean([full.per_ap[a] for a in (2, 3, 4)]))
    kept = calib.tag_offsets(cut, ref, {}, tags=[0x1001], min_coverage=0.0)[0]
    assert kept.n_aps == 4 and kept.per_ap[1] != pytest.approx(full.per_ap[1])


def test_errors(site_file, capture, tmp_path, capsys):
    path, _ = capture
    base = ["--site", str(site_file), "--capture", str(path)]
    assert calib.main(base + ["--at", "5,3", "--tag", "0x9999"]) == 1
    assert "tag 0x9999: no AP heard" in capsys.readouterr().err
    assert calib.main(base + ["--at", "500,3"]) == 2
    assert "not on the site's walkable grid" in capsys.readouterr().err
    assert calib.main(base + ["--at", "5,3", "--from", "1800000000"]) == 2
    bad = tmp_path / "bad.trkcap"
    bad.write_text("# trk-capture 9\n")
    assert calib.main(["--site", str(site_file), "--capture", str(bad), "--at", "5,3"]) == 2
    assert "bad.trkcap:1" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        calib.main(base + ["--at", "5"])
