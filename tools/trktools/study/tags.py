"""Part tags: several tags per person and body compensation (seed tables 3.1 / 3.2)."""
from __future__ import annotations

import math
from itertools import combinations
from pathlib import Path

from .. import libtrack, sim
from .common import (
    _map, _pool, _ssite, _tsite, errors, run_basic, run_viterbi, stats, trajectories, windowed)
from .report import _f1, _f2, _header


# Ch. 3 compensation variants: (label, libtrack.Body model, calibration offset per tag).
TAG_COMPS = (("none", None, False), ("offset only", None, True), ("OU", "ou", True),
             ("table", "table", True))
TAG_MOUNTS = ("chest", "back", "right_wrist")
# Seed tables 3.1 / 3.2 (mean error [m]): 1 -> 3 tags without compensation, 3 tags with it.
SEED_T31 = {"1": 3.76, "3": 2.59}
SEED_T32_COMP = 2.33


def job_tags(a):
    """Ch. 3: one walk wearing all three tags, each tag subset tracked by Basic and by the
    tracker without compensation, with OU and with the direction table (trk/body.h)."""
    cfg, k, person, sim_path, radio, seeds = a
    ss = _ssite(sim_path)
    site, _ = _tsite(Path(sim_path))
    out = []
    for rep in seeds:
        truth, meas = windowed(ss, person, radio, seed=5000 + 17 * k + rep)
        T = len(meas)
        for n in (1, 2, 3):
            for combo in combinations(range(len(person.tags)), n):
                m = [[w[s] for s in combo] for w in meas]
                m = [x[0] if len(x) == 1 else x for x in m]
                est = {"Basic|none": run_basic(site, m, T)}
                for label, model, calib in TAG_COMPS:
                    body = libtrack.Body([(person.tags[s].id, person.tags[s].mount) for s in combo],
                                         model=model, calibrate=calib)
                    rt, sm = run_viterbi(site, m, T, max_paths=cfg.mp, lag=cfg.lag, body=body)
                    est[f"Viterbi-RT|{label}"], est[f"Viterbi|{label}"] = rt, sm
                out.append((str(n), rep, {mm: errors(e, truth) for mm, e in est.items()}))
    return out


def part_tags(cfg, sim_path, simsite, setup):
    mounts = TAG_MOUNTS
    people = trajectories(simsite, cfg.n_traj, cfg.length_m, cfg.speed, mounts=mounts)
    radio = sim.Radio(noise_db=4.0, body_scale=1.0, quant_db=1.0, rss_max_dbm=0.0,
                      sensitivity_dbm=-95.0, rate_hz=10.0)
    jobs = [(cfg, k, p, sim_path, radio, list(range(cfg.reps))) for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_tags, jobs), lambda it: ((it[0],), it[2]))
    what = ("Tags on chest, back and right wrist, body loss from trk-sim's parametric "
            f"model (A_max 12 / 12 / 6 dB, towards the AP's real direction from the walker's "
            f"true heading), noise {radio.noise_db:g} dB per packet, 10 packets/s averaged per "
            "1 s like trackd, all 57 APs, the site's own model. 1 and 2 tags pool every "
            "combination (as the seed averages them). Every variant tracks the same windows. "
            "Compensation through trk/body.h (libtrack.Body, called as trackd does): *none* = "
            "no model, no offset (bit for bit the plain tracker); *offset only* = the calibration "
            "offset below without an orientation term; *OU* = eq. 3.8 with the "
            "library's default range; *table* = trackd's per-mount direction table "
            "(parametric default, zero mean per row). OU and table add each tag's calibration "
            "offset of sec. 3.6.2.2 (the parametric model's mean over a full rotation at "
            "elevation 0: -5.09 dB chest/back, -2.55 dB wrist). The heading is the tracker's "
            "own RT estimate (eq. 3.5/3.6), never the truth. Basic has no compensation: "
            "trk/baseline.h has no hook and no heading. " + setup)
    md = [_header(cfg, "Table 3.1 equivalent: 1 / 2 / 3 tags, no compensation", what)]
    md.append("| tags | Basic mu / sigma / 50th / 95th [m] | Viterbi-RT | Viterbi | "
              "Viterbi vs 1 tag (mu) [%] | seed (mu) [m] |")
    md.append("|---|---:|---:|---:|---:|---:|")
    rows = {}
    for n in ("1", "2", "3"):
        d = res.get((n,))
        if d:
            rows[n] = {key: stats(e) for key, e in d.items()}
    base = rows.get("1", {}).get("Viterbi|none", (math.nan,))[0]
    for n, s in rows.items():
        cols = [s["Basic|none"], s["Viterbi-RT|none"], s["Viterbi|none"]]
        md.append(f"| {n} | " + " | ".join(" / ".join(_f2(v) for v in c) for c in cols)
                  + f" | {_f1(100 * (1 - s['Viterbi|none'][0] / base))} | "
                  + f"{_f2(SEED_T31.get(n))} |")
    (cfg.out / "table_3_1.md").write_text("\n".join(md) + "\n")

    md = [_header(cfg, "Table 3.2 equivalent: 1 / 2 / 3 tags with body-shadowing compensation",
                  what)]
    md.append("| tags | compensation | Viterbi-RT mu / sigma / 50th / 95th [m] | Viterbi [m] | "
              "Viterbi vs none (mu) [%] | Viterbi vs 1 tag none (mu) [%] |")
    md.append("|---|---|---:|---:|---:|---:|")
    for n, s in rows.items():
        for label, _, _ in TAG_COMPS:
            v, rt = s[f"Viterbi|{label}"], s[f"Viterbi-RT|{label}"]
            md.append(f"| {n} | {label} | " + " / ".join(_f2(x) for x in rt) + " | "
                      + " / ".join(_f2(x) for x in v) + " | "
                      + f"{_f1(100 * (1 - v[0] / s['Viterbi|none'][0]))} | "
                      + f"{_f1(100 * (1 - v[0] / base))} |")
    md.append(f"\nSeed (tables 3.1 / 3.2): 1 -> 3 tags {SEED_T31['1']:.2f} -> "
              f"{SEED_T31['3']:.2f} m mean (-31.1 %); 3 tags with compensation "
              f"{SEED_T32_COMP:.2f} m.")
    (cfg.out / "table_3_2.md").write_text("\n".join(md) + "\n")
    return res
