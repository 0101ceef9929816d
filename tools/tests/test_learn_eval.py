"""trk-learn eval: AP subsets and site variants, and a small end-to-end run of the whole
chain (trk-sim -> track-learn -> trk-eval) on the tiny example site."""
import json
from pathlib import Path

import pytest

from trktools import build
from trktools import learn

REPO = Path(__file__).resolve().parents[2]


def test_pick_aps_spreads_and_is_deterministic():
    aps = [{"id": i} for i in range(57, 0, -1)]
    got = [a["id"] for a in learn.pick_aps(aps, 9)]
    assert got == [1, 8, 15, 22, 29, 36, 43, 50, 57]
    assert len(set(a["id"] for a in learn.pick_aps(aps, 35))) == 35
    assert len(learn.pick_aps(aps, 80)) == 57
    assert [a["id"] for a in learn.pick_aps(aps, 1)] == [1]


def test_variant_changes_model_and_aps_only():
    site = json.loads((REPO / "examples" / "tiny" / "tiny.json").read_text())
    v = learn.variant(site, "free_space", site["aps"][:2])
    assert v["radio"]["model"] == "free_space"
    assert [a["id"] for a in v["aps"]] == [11, 12]
    assert "ap_sets" not in v
    assert site["radio"]["model"] == "dominant_path" and "ap_sets" in site  # input untouched
    assert v["walls"] == site["walls"]


def _built():
    return (build.artefact("daemon", "track-learn", "track-learn").exists()
            and build.artefact("daemon", "track-site", "track-site").exists()
            and build.artefact("libtrack", "libtrack.so").exists())


@pytest.mark.skipif(not _built(), reason="needs track-learn, track-site and libtrack.so built")
def test_eval_end_to_end_tiny(tmp_path):
    out = tmp_path / "table.md"
    rc = learn.main(["eval", "--site-json", str(REPO / "examples" / "tiny" / "tiny.json"),
                     "--aps", "3", "--models", "dominant_path", "--train-s", "240",
                     "--test-s", "120", "--room-dev", "6", "--local-dev", "0", "--noise", "1",
                     "--workdir", str(tmp_path / "w"), "-o", str(out)])
    assert rc == 0
    rows = [ln for ln in out.read_text().splitlines() if ln.startswith("| 3 |")]
    assert len(rows) == 1
    # The learned site was written, carries provenance, and the table has before -> after.
    assert (tmp_path / "w" / "dominant_path-3.learned.site").exists()
    assert rows[0].count("->") == 7
