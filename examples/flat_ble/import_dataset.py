#!/usr/bin/env python3
"""Copies the parts of the flat_ble dataset that the evaluation uses into data/ (run once,
when the dataset changes; the product's tests and `make eval` read only data/).

    python3 examples/flat_ble/import_dataset.py DATASET_DIR

DATASET_DIR is the converted dataset (README.md here: attribution and the list of changes).
Changes made here: the runs' reception files keep the columns t, anchor (renamed ap, the
csv adapter's name for it), tag, rssi and rx (t_report and steps dropped), so trackd
replays them as CSV logs directly; anchors, walls, floor plan, survey and the robot and walk
truth files are copied unchanged. Standard library only.
"""
import csv
import shutil
import sys
from pathlib import Path

RUNS = {"robot": "robot/test_robot", "walk": "walk/test_walk", "calib1": "calib/calib1",
        "calib2": "calib/calib2", "calib3": "calib/calib3", "calib4": "calib/calib4"}
COPY = {"anchors.csv": "anchors.csv", "walls.csv": "walls.csv",
        "floorplan.json": "floorplan.json", "survey.csv": "survey.csv",
        "robot.truth.csv": "robot/test_robot.truth.csv",
        "walk.truth.csv": "walk/test_walk.truth.csv"}


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    src, out = Path(argv[0]), Path(__file__).resolve().parent / "data"
    out.mkdir(exist_ok=True)
    for dst, rel in COPY.items():
        shutil.copyfile(src / rel, out / dst)
    for name, rel in RUNS.items():
        with open(src / f"{rel}.csv", newline="") as f, \
                open(out / f"{name}.csv", "w", newline="") as g:
            w = csv.writer(g, lineterminator="\n")
            w.writerow(["t", "ap", "tag", "rssi", "rx"])
            for r in csv.DictReader(f):
                w.writerow([r["t"], r["anchor"], r["tag"], r["rssi"], r["rx"]])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
