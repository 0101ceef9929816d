#!/usr/bin/env python3
"""Layout conversion of the flat_ble data (data/) into the product's inputs, nothing else:

    python3 examples/flat_ble/make_site.py [OUT_DIR]   # rewrites flat.json, flat_survey.json
                                                      # and survey_calib.csv (default: here)

* flat.json: site JSON (docs/site-format.md) with the walls of walls.csv (every segment of
  the plan's outline, material layered_drywall: the source gives no materials, and each
  inner wall is drawn as its two faces, so crossing it costs 2 x 2 dB), the floor outline,
  the six anchors as APs 1..6 with their heights, zones (the plan has no rooms: the five
  areas that the thick walls separate, named by position, see ZONES), the two wall stubs
  inside the hall as obstacles, the tag height 1.3 m, and the product's default radio model
  (multi_wall, tx 0 dBm, PL0 40.05 dB, gamma 2): the "model-only" map of a user with a plan.
* flat_survey.json: the same plan with radio.model survey over survey_calib.csv.
* survey_calib.csv: survey.csv restricted to the calibration drives (calib1-4) and to rows
  where the anchor heard the tag, as x,y,floor,ap,rss_dbm (the mean over both receiver
  modules, as survey.csv gives it).
Standard library only; the radio, timing and tracking stay the product's (track-site,
trackd, libtrack).
"""
import csv
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
# Zones: axis-aligned areas bounded by the plan's thick walls (coordinates from walls.csv).
ZONES = {
    "hall": [[0, 0], [3.88, 0], [3.88, 2.07], [0, 2.07]],          # entrance / corridor
    "room_se": [[4.05, 0], [6.22, 0], [6.22, 1.93], [4.05, 1.93]],  # room of anchor 5
    "room_w": [[0, 2.18], [2.58, 2.18], [2.58, 7.1], [0, 7.1]],     # room of anchor 2
    "living": [[2.7, 2.07], [6.27, 2.07], [6.27, 4.82], [6.37, 4.82], [6.37, 7.1],
               [2.7, 7.1]],                                         # anchors 1 and 4
    "room_e": [[6.37, 4.19], [9.07, 4.19], [9.07, 7.1], [6.37, 7.1]],  # room of anchor 6
}
# Parts of the outline's exterior that lie inside a zone rectangle: a wall stub and a pillar.
OBSTACLES = {
    "stub_s": [[1.93, 0], [2.04, 0], [2.04, 0.64], [1.93, 0.64]],
    "pillar": [[1.61, 1.74], [2.05, 1.74], [2.05, 2.07], [1.61, 2.07]],
}
MATERIAL = "layered_drywall"
SESSIONS = ("calib1", "calib2", "calib3", "calib4")


def plan():
    fp = json.loads((DATA / "floorplan.json").read_text())
    walls = [{"from": [float(r["x1"]), float(r["y1"])], "to": [float(r["x2"]), float(r["y2"])],
              "material": MATERIAL} for r in csv.DictReader(open(DATA / "walls.csv"))]
    aps = [{"id": int(r["id"]), "x": float(r["x"]), "y": float(r["y"]), "z": float(r["z"]),
            "name": f"anchor{r['id']}"} for r in csv.DictReader(open(DATA / "anchors.csv"))]
    return {
        "format": "trk-site", "version": 1, "name": "flat_ble",
        "notes": "Written by examples/flat_ble/make_site.py from the flat_ble dataset "
                 "(CC BY 4.0, M. Kolakowski; see examples/flat_ble/README.md).",
        "grid": {"cell_m": 0.5, "vmax_mps": 2.0, "dt_s": 1.0},
        "radio": {"model": "multi_wall", "rx_height_m": fp["tag_height_m"]},
        "outline": fp["outline"],
        "walls": walls,
        "rooms": [{"name": k, "polygon": v} for k, v in ZONES.items()],
        "obstacles": [{"name": k, "polygon": v} for k, v in OBSTACLES.items()],
        "aps": aps,
    }


def survey_rows():
    for r in csv.DictReader(open(DATA / "survey.csv")):
        if r["session"] in SESSIONS and int(r["n"]) > 0:
            yield [r["x"], r["y"], 0, r["anchor"], r["rss_dbm"]]


def main(out: Path = HERE):
    out.mkdir(parents=True, exist_ok=True)
    p = plan()
    (out / "flat.json").write_text(json.dumps(p, indent=1) + "\n")
    with open(out / "survey_calib.csv", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["x", "y", "floor", "ap", "rss_dbm"])
        w.writerows(survey_rows())
    p["name"] = "flat_ble_survey"
    p["radio"] = dict(p["radio"], model="survey")
    p["survey"] = {"csv": "survey_calib.csv"}
    (out / "flat_survey.json").write_text(json.dumps(p, indent=1) + "\n")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
