"""Spatially correlated radio-map deviations for trk-sim, and its measured presets.

A field is a zero-mean Gaussian random function of the position with a given standard
deviation and a Gaussian correlation exp(-d^2 / (2 L^2)) (L = corr_m), drawn once per run
from random Fourier features (K plane waves with wave vectors ~ N(0, 1/L^2) and uniform
phases): deterministic for a seed, no grid, any position. trk-sim uses one field per AP (the
furniture, walls and people the plan does not know, correlated over about a metre), one per
AP drawn anew for each person (what changes between two walks: doors, people, the tag's
orientation), and one per AP and receiver module for small-scale fading (correlated over a few centimetres: a
moving tag sees it as extra per-packet noise, a standing one as a fixed offset).

PRESETS are named radio settings measured on real recordings (`trk-sim --radio NAME`,
docs/tools.md); the numbers and how they were measured: docs/eval/real.md, "Simulator
against the real data".
"""
from __future__ import annotations

from typing import Dict

import numpy as np

N_FEATURES = 256


class Field:
    """sd * sqrt(2 / K) * sum_k cos(w_k . (x, y) + b_k); floors are 1 km apart in x."""

    def __init__(self, rng: np.random.Generator, sd_db: float, corr_m: float, k: int = N_FEATURES):
        if corr_m <= 0:
            raise ValueError("a field's correlation length must be > 0")
        self.sd = float(sd_db)
        self.w = rng.normal(0.0, 1.0 / corr_m, (k, 2))
        self.b = rng.uniform(0.0, 2 * np.pi, k)

    def __call__(self, x: np.ndarray, y: np.ndarray, floor: int = 0) -> np.ndarray:
        if self.sd == 0:
            return np.zeros(len(x))
        p = np.column_stack([np.asarray(x, float) + 1000.0 * floor, np.asarray(y, float)])
        return self.sd * np.sqrt(2.0 / len(self.b)) * np.cos(p @ self.w.T + self.b).sum(axis=1)


# Radio fields (sim.Radio) of each preset; everything not named keeps its default.
PRESETS: Dict[str, Dict[str, float]] = {
    # examples/flat_ble, calibration drives (trktools.realfind): one BLE tag, two modules per
    # anchor. Per-reading noise 3.1 dB at standstills; 3.2 advertising events/s per anchor;
    # tag + anchor vs the default model: mean -5.9 dB, sd 2.0 over the anchors; module 2
    # minus module 1: mean +4.9 dB, sd 2.5 over the anchors; each module hears an event with
    # p 0.87 / 0.91 (loss 0.11); survey - model spread 5.0 dB rms of which 48 % correlated
    # (Gaussian, L 0.8 m) and the rest uncorrelated beyond 0.25 m; of the correlated part,
    # points < 0.3 m apart share 0.30 across drives and 0.50 within one drive: a fixed field
    # of about sqrt(0.30) x 5.0 = 2.7 dB and one per drive of sqrt(0.20) x 5.0 = 2.2 dB
    # (3.0 and 2.4: what reproduces those correlations through `python -m
    # trktools.simcheck`, where fading and noise also count); the module
    # difference at one standstill varies by 4.4 dB (= sqrt(2) x 3.1, the noise), across
    # standstills by 6.2 dB: per-module fading sd 6.2 / sqrt(2) = 4.4 dB.
    "ble-flat": dict(rate_hz=3.2, noise_db=3.1, tag_level_db=-5.9, ap_offset_db=2.0,
                     field_dev_db=3.0, session_dev_db=2.4, field_corr_m=0.8, fading_db=4.4,
                     fading_corr_m=0.05,
                     modules=2, module_offset_db=4.9, module_offset_sd_db=2.5, loss=0.11,
                     quant_db=1.0),
}
