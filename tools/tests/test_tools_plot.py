"""trk-plot: every figure is drawn from the real site / eval data and written to a file."""
import json

import numpy as np
import pytest

from trktools import eval as ev
from trktools import plot, tinysite
from trktools.sitelib import Site


@pytest.fixture(scope="module")
def site_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("site") / "tiny.site"
    tinysite.write(p)
    return p


@pytest.fixture
def run(tmp_path):
    (tmp_path / "t.csv").write_text("t,entity,x,y,floor,room,heading\n"
                                    "0,a,1.5,1.5,0,west,0\n10,a,18.5,4.5,0,east,0\n")
    with open(tmp_path / "p.jsonl", "w") as f:
        for t in range(11):
            for kind, dy in (("rt", 0.5), ("smoothed", 0.2)):
                f.write(json.dumps({"class": "POSITION", "entity": "a", "t": t, "kind": kind,
                                    "x": 1.5 + 1.7 * t, "y": 1.5 + 0.3 * t + dy}) + "\n")
    return tmp_path


def _png(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_floor_draws_walls_doors_and_aps(site_file, tmp_path):
    site = Site.load(site_file)
    fig = plot.fig_floor(site)
    ax = fig.axes[0]
    assert len(ax.lines) == len(tinysite.WALLS) + len(tinysite.DOORS)
    offsets = ax.collections[0].get_offsets()
    assert sorted(map(tuple, np.asarray(offsets))) == sorted((a["x"], a["y"]) for a in tinysite.APS)
    assert {t.get_text() for t in ax.texts} >= {"west", "east", "1", "4"}
    assert plot.main(["floor", "--site", str(site_file), "-o", str(tmp_path / "f.png")]) == 0
    _png(tmp_path / "f.png")


def test_paths_and_cdf(site_file, run):
    site = Site.load(site_file)
    truth = ev.load_truth(run / "t.csv")
    pos = ev.load_positions(run / "p.jsonl")
    fig = plot.fig_paths(site, truth, pos)
    # one panel per entity, titled with its name
    assert fig.axes[0].get_title().startswith("a:")
    labels = [ln.get_label() for ln in fig.axes[0].lines]
    assert {"ground truth", "real time", "smoothed"} <= set(labels)
    fig = plot.fig_cdf([("", ev.compare(truth, pos))])
    steps = {ln.get_label(): ln for ln in fig.axes[0].lines}
    rt = steps["real time"].get_xdata()
    assert len(rt) == 11 and np.allclose(rt, 0.5)    # every rt error is exactly 0.5 m
    assert np.allclose(steps["smoothed"].get_xdata(), 0.2)
    for cmd in (["paths", "--site", str(site_file), "--truth", str(run / "t.csv"),
                 "--positions", str(run / "p.jsonl")],
                ["cdf", "--truth", str(run / "t.csv"), "--positions", str(run / "p.jsonl")]):
        out = run / (cmd[0] + ".png")
        assert plot.main(cmd + ["-o", str(out)]) == 0
        _png(out)


def test_radiomap_shows_the_compiled_map_and_the_model(site_file, tmp_path):
    site = Site.load(site_file)
    fig = plot.fig_radiomap(site, 1)
    img = fig.axes[0].images[0].get_array()
    assert img.shape == (6, 20)
    c = site.cell_at(0, 1.5, 1.5)
    assert img[1, 1] == pytest.approx(site.rss_map()[c, 0])
    fig = plot.fig_radiomap(site, 1, model=True, res_m=0.5)
    img = fig.axes[0].images[0].get_array()
    assert img.shape == (12, 40)
    assert img[0, 0] == pytest.approx(site.model_rss(0, 0.25, 0.25, site.rx_height_m, 0))
    with pytest.raises(ValueError, match="no AP with id 99"):
        plot.fig_radiomap(site, 99)
    assert plot.main(["radiomap", "--site", str(site_file), "--ap", "2", "-o",
                      str(tmp_path / "r.png")]) == 0
    _png(tmp_path / "r.png")


def test_bench_curves(tmp_path, capsys):
    p = tmp_path / "b.csv"
    p.write_text("# comment\nmp,grid_m,us_mean\n10,1,5\n100,1,50\n10,0.5,20\n100,0.5,200\n")
    fig = plot.fig_bench(plot.read_bench_csv(p), "mp", "us_mean", "grid_m", logx=True)
    lines = fig.axes[0].lines
    assert [ln.get_label() for ln in lines] == ["grid_m = 0.5", "grid_m = 1"]  # numeric order
    assert list(lines[0].get_ydata()) == [20, 200]
    assert plot.main(["bench", str(p), "--x", "mp", "--y", "nope", "-o", str(tmp_path / "x.png")]) == 2
    assert "no column 'nope'" in capsys.readouterr().err
