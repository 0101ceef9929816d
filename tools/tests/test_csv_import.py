"""Issue #16 item 9: a CSV measurement log replays through the real trackd on its own clock,
directly (`trackd --replay log.csv`) and through `trk-capture import`; about one window per
second of log, stamped with the log's times, not one window at the wall clock."""
import json
import random
import subprocess

import pytest

from trktools import build, capfile, csvimport

REPO = build.REPO
SITE_JSON = REPO / "tests" / "trackd" / "site.json"
EPOCH = 1_700_000_000.0

CONFIG = """\
sources:
  - name: replay
    type: replay
    path: unused.csv
entities:
  - id: alice
    tags: [0x11f4]
output:
  stdout: true
  measurements: true
log:
  level: warning
"""


def one_minute_csv(path, t0=0.0, header="t,ap,tag,rssi,module,note"):
    """60 s, 4 APs, 4 readings per AP per second, one extra column and a free-text one."""
    rnd = random.Random(7)
    with open(path, "w") as f:
        f.write(header + "\n")
        for k in range(240):
            for ap in (11, 12, 13, 14):
                t = t0 + k * 0.25 + ap * 0.001
                f.write(f"{t:.3f},{ap},0x11f4,{-50 - rnd.randint(0, 20)},{1 + k % 2},x\n")
    return path


def trackd(tmp_path, replay):
    conf = tmp_path / "csv.yaml"
    conf.write_text(CONFIG)
    exe = build.need(build.artefact("daemon", "trackd", "trackd"), "trackd")
    return subprocess.run([str(exe), "-c", str(conf), "--site", str(SITE_JSON), "--replay",
                           str(replay)], capture_output=True, text=True)


def lines(stdout, cls):
    return [o for o in map(json.loads, stdout.splitlines()) if o["class"] == cls]


@pytest.mark.parametrize("t0", [0.0, EPOCH])
def test_a_one_minute_csv_replays_into_60_windows_on_its_own_clock(tmp_path, t0):
    log = one_minute_csv(tmp_path / "log.csv", t0)
    r = trackd(tmp_path, log)
    assert r.returncode == 0, r.stderr
    meas = lines(r.stdout, "MEASUREMENT")
    # Windows are aligned to whole seconds: the 60 s log fills windows 0..59 after t0.
    assert [m["t"] for m in meas] == [pytest.approx(t0 + k + 0.5) for k in range(60)]
    assert all(len(m["tags"][0]["aps"]) == 4 for m in meas)
    pos = lines(r.stdout, "POSITION")
    assert {p["kind"] for p in pos} == {"rt", "smoothed"}
    assert min(p["t"] for p in pos) >= t0 and max(p["t"] for p in pos) < t0 + 60


def test_import_gives_trackd_the_same_input_as_the_direct_csv(tmp_path):
    log = one_minute_csv(tmp_path / "log.csv")
    cap = tmp_path / "log.trkcap"
    assert csvimport.main([str(log), "-o", str(cap)]) == 0
    h, recs = capfile.read(cap)
    assert [(s.name, s.adapter) for s in h.sources] == [("csv0", "csv")]
    assert h.command == f"trk-capture import {log} -o {cap}"
    assert recs[0].t_us == recs[1].t_us == 11000  # the header line at the first row's time
    assert len(recs) == 1 + 960
    direct, imported = trackd(tmp_path, log), trackd(tmp_path, cap)
    assert direct.returncode == imported.returncode == 0
    assert direct.stdout == imported.stdout and len(lines(direct.stdout, "POSITION")) > 100


def test_import_t0_shifts_relative_times(tmp_path):
    log = one_minute_csv(tmp_path / "log.csv")
    cap = tmp_path / "log.trkcap"
    assert csvimport.main([str(log), "-o", str(cap), "--t0", str(EPOCH)]) == 0
    meas = lines(trackd(tmp_path, cap).stdout, "MEASUREMENT")
    assert len(meas) == 60 and meas[0]["t"] == pytest.approx(EPOCH + 0.5)


def test_a_headerless_log_uses_the_default_column_order(tmp_path):
    log = tmp_path / "plain.log"  # no .csv extension: detected by the comma
    log.write_text("".join(f"{k * 0.5:.1f},11,0x11f4,-60\n" for k in range(20)))
    r = trackd(tmp_path, log)
    assert r.returncode == 0, r.stderr
    assert len(lines(r.stdout, "MEASUREMENT")) == 10


@pytest.mark.parametrize("row,what", [
    ("0.500,11,0x11f4,loud", "CSV row not understood by the csv adapter"),
    ("0.100,11,0x11f4,-60", "time goes back"),
])
def test_bad_rows_name_file_and_line(tmp_path, row, what):
    log = tmp_path / "bad.csv"
    log.write_text("t,ap,tag,rssi\n0.200,11,0x11f4,-61\n" + row + "\n")
    r = trackd(tmp_path, log)
    assert r.returncode == 3
    assert f"{log}:3: {what}" in r.stderr
    with pytest.raises(csvimport.ImportError_, match=f"{log}:3: {what}"):
        csvimport.convert(str(log), open(tmp_path / "x.trkcap", "w"), "test")
