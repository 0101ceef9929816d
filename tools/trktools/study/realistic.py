"""Part realistic: trk-sim's full radio, tracked with the site's and a simpler model."""
from __future__ import annotations

import math
from pathlib import Path

from .. import filters, sim
from .common import (
    METHODS, _map, _pool, _ssite, _tsite, errors, run_basic, run_viterbi, trajectories, windowed)
from .report import _f2, _header, _stats_rows


def job_windowed(a):
    """Realistic / multi-tag: full simulation, windows, then each tracking site and tag set."""
    cfg, k, person, sim_path, radio, track, seeds = a
    ss = _ssite(sim_path)
    out = []
    for rep in seeds:
        truth, meas = windowed(ss, person, radio, seed=5000 + 17 * k + rep)
        for label, path, slots, methods, shift in track:
            site, mv = _tsite(Path(path))
            m = [[{ap: v + shift for ap, v in w[s].items()} for s in slots] for w in meas]
            m = [x[0] if len(x) == 1 else x for x in m]
            est = {}
            T = len(m)
            single = all(isinstance(x, dict) for x in m)
            if "Basic" in methods:
                est["Basic"] = run_basic(site, m, T)
            if single and ("KF" in methods):
                est["KF"] = filters.kalman(site, m, radio.noise_db)
            if single and ("PF" in methods or "PFS" in methods):
                pr = filters.particle(site, m, math.hypot(radio.noise_db, radio.room_dev_db),
                                      n_particles=cfg.particles, seed=rep, mapview=mv)
                est["PF"] = pr.est
                est["PFS"] = filters.smooth(pr, mv)
            rt, sm = run_viterbi(site, m, T, max_paths=cfg.mp, lag=cfg.lag)
            est["Viterbi-RT"], est["Viterbi"] = rt, sm
            out.append((label, rep, {mm: errors(e, truth) for mm, e in est.items()}))
    return out


REALISTIC = sim.Radio(noise_db=4.0, room_dev_db=3.0, local_dev_db=2.0, ap_offset_db=2.0,
                      device_offset_db=4.0, body_scale=1.0, quant_db=1.0, rss_max_dbm=0.0,
                      sensitivity_dbm=-95.0, loss=0.05, rate_hz=10.0)


def part_realistic(cfg, sim_path, sites, simsite, setup):
    people = trajectories(simsite, cfg.n_traj, cfg.length_m, cfg.speed, mounts=("chest",))
    mw_path, mw_shift = sites["models"]["multi_wall"]
    track = [("track dominant_path (same model)", str(sim_path), [0], METHODS, 0.0),
             (f"track multi_wall (simpler; calibration shift {mw_shift:+.2f} dB as in table 2.7)",
              str(mw_path), [0], METHODS, mw_shift)]
    jobs = [(cfg, k, p, sim_path, REALISTIC, track, list(range(cfg.reps)))
            for k, p in enumerate(people)]
    res = _pool(_map(cfg, job_windowed, jobs), lambda it: ((it[0],), it[2]))
    r = REALISTIC
    note = (f"Simulated with trk-sim's full radio (dominant_path model of the site, "
            f"10 packets/s averaged per 1 s window like trackd, Gaussian noise {r.noise_db:g} dB "
            f"per packet, room deviation {r.room_dev_db:g} dB and local deviation "
            f"{r.local_dev_db:g} dB (fixed per room / cell and AP), AP offsets {r.ap_offset_db:g} "
            f"dB, device offset {r.device_offset_db:g} dB (not calibrated out), body loss of a "
            f"chest tag (parametric model), 1 dB quantisation, sensitivity "
            f"{r.sensitivity_dbm:g} dBm, {100 * r.loss:g} % packet loss); all 57 APs. "
            "Tracked with the site's model and with the simpler multi-wall model. " + setup)
    md = [_header(cfg, "Realistic mode", note)]
    for (label,), d in res.items():
        md.append(f"## {label}\n")
        md.append("| algorithm | mu [m] | sigma [m] | 50th [m] | 95th [m] |")
        md.append("|---|---:|---:|---:|---:|")
        for m, s, _ in _stats_rows(d):
            md.append(f"| {m} | " + " | ".join(_f2(v) for v in s) + " |")
        md.append("")
    (cfg.out / "realistic.md").write_text("\n".join(md) + "\n")
    return res
