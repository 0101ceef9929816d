"""aggregator.combine through the real trackd replaying a CSV log: two receiver modules per
AP report each packet 0-2 ms apart (no sequence numbers, as the flat_ble logs), or with the
same sequence number 20 ms apart; max_per_packet keeps each packet's stronger copy, mean
averages every row (docs/config.md, aggregator)."""
import json
import random
import subprocess
from collections import defaultdict

import pytest

from trktools import build, real

SITE_JSON = build.REPO / "tests" / "trackd" / "site.json"
APS = (11, 12, 13, 14)


def config(combine, gap=None):
    agg = ("" if combine is None else
           f"aggregator: {{combine: {combine}" + (f", packet_gap: {gap}" if gap is not None else "") + "}")
    return f"""\
sources:
  - name: replay
    type: replay
    path: unused.csv
{agg}
entities:
  - id: alice
    tags: [0x11f4]
output:
  stdout: true
  measurements: true
log:
  level: info
"""


def two_module_log(path, seq=False, second_after=0.002, n_packets=60):
    """n_packets / 3 s (20 s), 3 packets/s per AP, each heard by module 1 and (mostly) module 2 `second_after`
    s later, module 2 about 5 dB stronger. Returns {(window, ap): [per-packet rows]}."""
    rnd = random.Random(3)
    packets = defaultdict(list)
    rows = []
    for k in range(n_packets):
        for ap in APS:
            t = k / 3 + ap * 0.01 + 0.004
            copies = [(t, -70 + rnd.randint(-4, 4), 1)]
            if rnd.random() < 0.75:
                copies.append((t + second_after, -65 + rnd.randint(-4, 4), 2))
            rows += [(tt, f"{tt:.3f},{ap},0x11f4,{r},{m}" + (f",{k % 256}" if seq else ""))
                     for tt, r, m in copies]
            packets[(int(t), ap)].append([r for _, r, _ in copies])
    with open(path, "w") as f:
        f.write("t,ap,tag,rssi,rx" + (",seq" if seq else "") + "\n")
        f.writelines(line + "\n" for _, line in sorted(rows))
    return packets


def run(tmp_path, log, combine, gap=None):
    conf = tmp_path / f"{combine or 'default'}.yaml"
    conf.write_text(config(combine, gap))
    exe = build.need(build.artefact("daemon", "trackd", "trackd"), "trackd")
    p = subprocess.run([str(exe), "-c", str(conf), "--site", str(SITE_JSON), "--replay", str(log)],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    meas = {}
    for o in map(json.loads, p.stdout.splitlines()):
        if o["class"] == "MEASUREMENT":
            for ap, r in o["tags"][0]["aps"]:
                meas[(int(o["t"]), ap)] = r
    return meas, p.stderr


def expected(packets, how):
    out = {}
    for key, pk in packets.items():
        vals = [max(p) for p in pk] if how == "max" else [r for p in pk for r in p]
        out[key] = sum(vals) / len(vals)
    return out


@pytest.mark.parametrize("seq,second_after", [(False, 0.002), (True, 0.020)])
def test_max_per_packet_keeps_the_stronger_copy(tmp_path, seq, second_after):
    packets = two_module_log(tmp_path / "log.csv", seq, second_after)
    got, err = run(tmp_path, tmp_path / "log.csv", "max_per_packet")
    want = expected(packets, "max")
    assert set(got) == set(want)
    for k in want:
        assert got[k] == pytest.approx(want[k], abs=0.006), k
    copies = sum(len(p) - 1 for pk in packets.values() for p in pk)
    assert f"{copies} merged receiver copies" in err


def test_mean_averages_every_row(tmp_path):
    packets = two_module_log(tmp_path / "log.csv")
    got, err = run(tmp_path, tmp_path / "log.csv", "mean")
    want = expected(packets, "mean")
    assert set(got) == set(want)
    for k in want:
        assert got[k] == pytest.approx(want[k], abs=0.006), k
    assert "0 merged receiver copies" in err
    # and the two settings really differ on this log (module 2 is stronger)
    assert sum(abs(want[k] - expected(packets, "max")[k]) for k in want) > 50


def test_a_gap_shorter_than_the_modules_delay_keeps_both(tmp_path):
    """packet_gap 1 ms < the 2 ms between the modules: every row is its own packet."""
    packets = two_module_log(tmp_path / "log.csv")
    got, _ = run(tmp_path, tmp_path / "log.csv", "max_per_packet", 0.001)
    want = expected(packets, "mean")
    for k in want:
        assert got[k] == pytest.approx(want[k], abs=0.006), k


def test_the_default_is_the_one_the_real_data_harness_assumes(tmp_path):
    """real.DEFAULT_COMBINE picks the survey map the harness builds (docs/eval/real.md)."""
    packets = two_module_log(tmp_path / "log.csv")
    got, _ = run(tmp_path, tmp_path / "log.csv", None)
    want = expected(packets, "max" if real.DEFAULT_COMBINE == "max_per_packet" else "mean")
    for k in want:
        assert got[k] == pytest.approx(want[k], abs=0.006), k


def test_track_learn_merges_the_same_copies(tmp_path):
    """track-learn --combine max_per_packet trains on windows combined as trackd's are."""
    packets = two_module_log(tmp_path / "log.csv", n_packets=600)
    exe = build.need(build.artefact("daemon", "track-learn", "track-learn"), "track-learn")
    site = tmp_path / "t.site"
    subprocess.run([str(build.need(build.artefact("daemon", "track-site", "track-site"), "track-site")),
                    "compile", str(SITE_JSON), "-o", str(site)], check=True, capture_output=True)
    copies = sum(len(p) - 1 for pk in packets.values() for p in pk)
    for combine, want in (("max_per_packet", copies), ("mean", None)):
        p = subprocess.run([str(exe), "calib", "--site", str(site), "--log", str(tmp_path / "log.csv"),
                            "--combine", combine], capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        merged = [ln for ln in p.stderr.splitlines() if ln.startswith("combine:")]
        assert merged == ([f"combine: max_per_packet: {want} receiver copies merged"] if want else [])
    p = subprocess.run([str(exe), "calib", "--site", str(site), "--log", str(tmp_path / "log.csv"),
                        "--combine", "median"], capture_output=True, text=True)
    assert p.returncode == 1 and "bad value 'median'" in p.stderr
