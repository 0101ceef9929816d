"""trk-sim: simulate people walking on a site; write a capture in any adapter's wire format
and a ground-truth file.

The RSS of every packet starts from the site's own radio model, evaluated in C at the tag's
exact position (trk_site_model_rss(); never a Python path-loss model).  The simulator adds
its own effects, all seeded and deterministic (numpy default_rng, one child stream each):

* per-AP receiver offset and per-tag (device) offset, fixed for the run, and a tag level
  common to every tag;
* room deviation DIFF_room[room, AP] and local deviation DIFF_local[cell, AP] (seed sec.
  4.5.1: zero-mean Gaussians fixed per room / per grid cell), and spatially correlated
  fields per AP (simfield.py: map deviations over about a metre, one part fixed and one
  drawn anew per person, i.e. per walk; small-scale fading per receiver module over
  centimetres);
* optionally several receiver modules per AP, each with its own offset, fading, noise and
  loss, reporting the same packet (same seq) a millisecond apart;
* body shadowing per tag from its mount and the person's heading (docs/body.md
  parametric model: A(phi) = A_max ((1 - cos phi) / 2)^k, times cos^m of the elevation);
* temporal noise per packet (Gaussian), radio quantisation, clipping at the top of the
  radio's range, sensitivity (packets below it are not heard) and random packet loss.

Each surviving reception becomes a trka frame and is encoded by libtrka (trka_encode()), so
the capture holds what that sniffer firmware would send and goes through the real parsers.
"""
from __future__ import annotations

import argparse
import csv
import datetime
import json
import math
import shlex
import sys
from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

import numpy as np

from . import capfile, simfield, trka
from . import simfloors
from .simwalk import Person, Tag, random_walk_points, waypoint_track  # noqa: F401 (sim.Person etc.)
from .sitelib import ROOM_NONE, Site, body_param_gains, mount_defaults

# Adapters whose frames name the node that heard them: their capture has one shared source.
SHARED_SOURCE = {"candump": "can0", "csv": "log0"}
UNIX_TIME_ADAPTERS = ("candump", "csv")

# Body mounts: libtrack's (trk/body.h) plus "none" (a tag without a body, at the radio map's
# tag height). Their normal angle, height and A_max come from trk_body_mount_defaults().
MOUNT_NAMES = ("chest", "back", "left_wrist", "right_wrist", "hand", "custom", "none")
MOUNT_OFFSET = {"chest": (0.12, 0.0), "back": (-0.12, 0.0), "left_wrist": (0.0, 0.25),
                "right_wrist": (0.0, -0.25), "hand": (0.3, -0.2), "custom": (0.0, 0.0),
                "none": (0.0, 0.0)}


def mount_geometry(name: str, site: Optional[Site] = None) -> Tuple[float, float, float]:
    """(normal [deg], height [m], A_max [dB]) of a mount; "none" has no body at the site's
    tag height (1.5 m without a site)."""
    if name == "none":
        return 0.0, site.rx_height_m if site else 1.5, 0.0
    if name not in MOUNT_NAMES:
        raise ValueError(f"unknown mount '{name}' ({', '.join(MOUNT_NAMES)})")
    return mount_defaults(name)


@dataclass
class Radio:
    """The simulator's own effects on top of the model RSS (see the module docstring)."""
    noise_db: float = 4.0
    room_dev_db: float = 0.0
    local_dev_db: float = 0.0
    ap_offset_db: float = 0.0
    device_offset_db: float = 0.0
    tag_level_db: float = 0.0       # fixed offset of every tag (a weak BLE tag: -16)
    node_rate_hz: float = 0.0       # node-to-node beacons per second per node (0 = none)
    body_scale: float = 1.0
    body_k: float = 1.5
    body_m: float = 1.0
    quant_db: float = 1.0
    rss_max_dbm: float = 0.0
    sensitivity_dbm: float = -95.0
    loss: float = 0.0
    rate_hz: float = 10.0
    field_dev_db: float = 0.0        # sd of the correlated map deviation per AP
    field_corr_m: float = 0.8        # its correlation length
    session_dev_db: float = 0.0      # sd of a correlated deviation per AP drawn anew per person
    fading_db: float = 0.0           # sd of the small-scale fading per AP and module
    fading_corr_m: float = 0.05      # its correlation length
    modules: int = 1                 # receiver modules per AP
    module_offset_db: float = 0.0    # mean of module k+1 - module k, per AP
    module_offset_sd_db: float = 0.0  # its sd over the APs
    module_delay_s: float = 0.001    # module k+1 reports the packet this much after module k


def radio_fields() -> Tuple[str, ...]:
    return tuple(Radio.__dataclass_fields__)


def body_loss(mount: str, heading: np.ndarray, tag_xyz: np.ndarray, ap_xyz: np.ndarray,
              radio: Radio) -> np.ndarray:
    """Shadowing loss [dB] of a tag worn at mount, facing heading [rad], towards an AP."""
    rel_deg, _, a_max = mount_geometry(mount)
    if a_max == 0 or radio.body_scale == 0:
        return np.zeros(len(heading))
    normal = heading + math.radians(rel_deg)
    dx, dy = ap_xyz[0] - tag_xyz[:, 0], ap_xyz[1] - tag_xyz[:, 1]
    dz = ap_xyz[2] - tag_xyz[:, 2]
    phi = np.arctan2(dy, dx) - normal
    elev = np.arctan2(np.abs(dz), np.hypot(dx, dy))
    # libtrack's parametric model (the tracker's default direction tables come from it).
    return -body_param_gains(radio.body_scale * a_max, radio.body_k, radio.body_m, phi, elev)


@dataclass
class Reception:
    t: float            # packet time [s since start]
    ap: int             # AP index
    tag: int            # tag id
    seq: int
    rss: float          # quantised dBm
    rx: int = 1         # receiver module of the AP (1..Radio.modules)


def simulate(site: Site, people: List[Person], radio: Radio, seed: int,
             aps: Optional[Sequence[int]] = None) -> List[Reception]:
    """Every reception of every packet of every tag, in time order; only the AP indices in
    aps hear anything when given (node density experiments)."""
    root = np.random.SeedSequence(seed)
    g_fixed, g_phase, g_noise, g_loss = (np.random.default_rng(s) for s in root.spawn(4))
    n_aps = site.n_aps
    ap_off = g_fixed.normal(0, radio.ap_offset_db, n_aps) if radio.ap_offset_db else np.zeros(n_aps)
    room_dev = (g_fixed.normal(0, radio.room_dev_db, (site.n_rooms + 1, n_aps))
                if radio.room_dev_db else np.zeros((site.n_rooms + 1, n_aps)))
    local_dev = (g_fixed.normal(0, radio.local_dev_db, (site.n_cells, n_aps))
                 if radio.local_dev_db else None)
    ap_xyz = [np.array([a["x"], a["y"], a["z"] + site.floors[a["floor"]]["z"]]) for a in site.aps]
    fields, fading, mod_off = _spatial(radio, n_aps, root.spawn(1)[0])
    g_session = np.random.default_rng(root.spawn(1)[0])
    out: List[Reception] = []
    for person in people:
        session = [simfield.Field(g_session, radio.session_dev_db, radio.field_corr_m)
                   if radio.session_dev_db else None for _ in range(n_aps)]
        dev_off = {tg.id: (g_fixed.normal(0, radio.device_offset_db) if radio.device_offset_db
                           else 0.0) for tg in person.tags}
        for tg in person.tags:
            phase = g_phase.uniform(0, 1.0 / radio.rate_hz)
            tq = np.arange(phase, person.duration, 1.0 / radio.rate_hz)
            tq = tq + g_phase.uniform(-0.002, 0.002, len(tq))
            tq = np.clip(tq, 0, None)
            cx, cy, hd = person.at(tq)
            fq = person.floor_at(tq)             # the floor of each packet (stairs: the nearer end's)
            hq = person.height_at(tq, site)      # above that floor (0 but inside stairs and lifts)
            fwd, left = MOUNT_OFFSET[tg.mount]   # the tag itself sits off the body centre ...
            x = cx + fwd * np.cos(hd) - left * np.sin(hd)
            y = cy + fwd * np.sin(hd) + left * np.cos(hd)
            if fwd or left:                      # ... but never on the far side of a wall
                through = np.array([site.segment_loss(int(f), (a, b), (c, d)) > 0
                                    for f, a, b, c, d in zip(fq, cx, cy, x, y)], dtype=bool)
                x, y = np.where(through, cx, x), np.where(through, cy, y)
            _, height, _ = mount_geometry(tg.mount, site)
            z = height + hq + np.array([site.floors[int(f)]["z"] for f in fq])
            tag_xyz = np.column_stack([x, y, z])
            cells = [site.cell_at(int(f), xi, yi) for f, xi, yi in zip(fq, x, y)]
            rooms = np.array([site.cell_room[c] if c is not None else ROOM_NONE for c in cells])
            rooms = np.where(rooms == ROOM_NONE, site.n_rooms, rooms)
            for a in (range(n_aps) if aps is None else aps):
                model = np.array([site.model_rss(a, xi, yi, height + hi, int(f))
                                  for f, xi, yi, hi in zip(fq, x, y, hq)])
                base = model + ap_off[a] + dev_off[tg.id] + room_dev[rooms, a]
                if local_dev is not None:
                    base += np.array([local_dev[c, a] if c is not None else 0.0 for c in cells])
                if radio.tag_level_db:
                    base += radio.tag_level_db
                if fields[a] is not None:
                    base += fields[a](x, y, fq)
                if session[a] is not None:
                    base += session[a](x, y, fq)
                base -= body_loss(tg.mount, hd, tag_xyz, ap_xyz[a], radio)
                for m in range(radio.modules):
                    rss = base + mod_off[a, m] if radio.modules > 1 else base
                    if fading[a][m] is not None:
                        rss = rss + fading[a][m](x, y, fq)
                    rss = rss + (g_noise.normal(0, radio.noise_db, len(rss)) if radio.noise_db else 0.0)
                    if radio.quant_db > 0:
                        rss = np.round(rss / radio.quant_db) * radio.quant_db
                    rss = np.minimum(rss, radio.rss_max_dbm)
                    heard = rss >= radio.sensitivity_dbm
                    if radio.loss > 0:
                        heard &= g_loss.random(len(rss)) >= radio.loss
                    for i in np.nonzero(heard)[0]:
                        out.append(Reception(float(tq[i]) + m * radio.module_delay_s, a, tg.id,
                                             int(i % 256), float(rss[i]), m + 1))
    if radio.node_rate_hz > 0 and people:
        out += node_reports(site, radio, max(p.duration for p in people), aps, ap_off, room_dev,
                            local_dev, np.random.default_rng(root.spawn(1)[0]))
    out.sort(key=lambda r: (r.t, r.ap, r.tag))
    return out


def _spatial(radio: Radio, n_aps: int, seed: np.random.SeedSequence):
    """Per AP the correlated deviation field (or None), per AP and module the fading field
    (or None), and the module offsets [n_aps, modules] (centred: the AP's level is their
    mean). Drawn from their own stream, so runs without them are as before."""
    g = np.random.default_rng(seed)
    if radio.modules < 1:
        raise ValueError("modules must be >= 1")
    fields = [simfield.Field(g, radio.field_dev_db, radio.field_corr_m) if radio.field_dev_db else None
              for _ in range(n_aps)]
    fading = [[simfield.Field(g, radio.fading_db, radio.fading_corr_m) if radio.fading_db else None
               for _ in range(radio.modules)] for _ in range(n_aps)]
    step = g.normal(radio.module_offset_db, radio.module_offset_sd_db, n_aps) \
        if radio.module_offset_sd_db else np.full(n_aps, radio.module_offset_db)
    k = np.arange(radio.modules) - (radio.modules - 1) / 2.0
    return fields, fading, step[:, None] * k[None, :]


def node_reports(site: Site, radio: Radio, duration: float, aps, ap_off, room_dev, local_dev,
                 g) -> List[Reception]:
    """Ceiling nodes beaconing with their AP id as the tag address, heard by the other nodes:
    the same reality as the tags' (the receiver's AP offset, the room and cell deviations at
    the transmitter's position; the transmitter at the model's tx level, at its ceiling
    height), temporal noise, quantisation, sensitivity (docs/learning.md, node-to-node)."""
    out: List[Reception] = []
    idx = list(range(site.n_aps)) if aps is None else list(aps)
    for t in idx:
        a = site.aps[t]
        tq = np.arange(g.uniform(0, 1.0 / radio.node_rate_hz), duration, 1.0 / radio.node_rate_hz)
        cell = site.cell_at(a["floor"], a["x"], a["y"])
        room = site.cell_room[cell] if cell is not None else ROOM_NONE
        room = site.n_rooms if room == ROOM_NONE else room
        for r in idx:
            if r == t:
                continue
            base = site.model_rss(r, a["x"], a["y"], a["z"], a["floor"]) + ap_off[r] + room_dev[room, r]
            if local_dev is not None and cell is not None:
                base += local_dev[cell, r]
            rss = base + (g.normal(0, radio.noise_db, len(tq)) if radio.noise_db else np.zeros(len(tq)))
            if radio.quant_db > 0:
                rss = np.round(rss / radio.quant_db) * radio.quant_db
            rss = np.minimum(rss, radio.rss_max_dbm)
            for i in np.nonzero(rss >= radio.sensitivity_dbm)[0]:
                out.append(Reception(float(tq[i]), r, int(a["id"]), int(i % 256), float(rss[i])))
    return out


def lqi_of(rss: float) -> int:
    """A plausible LQI (0..127, CC2420-like) for an RSS, so LQI fields are filled."""
    return int(min(127, max(0, round((rss + 100) * 2))))


def write_capture(path, site: Site, people: List[Person], recs: List[Reception], adapter: str,
                  start_us: int, header: capfile.Header, seed: int, channel: int = 15,
                  latency_us: int = 2000, aps: Optional[Sequence[int]] = None) -> int:
    """Encodes every reception with libtrka's encoder into a capture file: one source per AP
    of aps (default all) for the per-port formats, one shared source for candump/csv.

    adapter is one adapter name, or a comma list of per-port adapters ("sensniff,nrf,ti,node")
    given to the APs in turn (AP i gets adapters[i % n]), so one capture exercises several
    parsers at once, as a gateway with mixed sniffers does."""
    rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(5)[4])
    boot_us = [int(v) for v in rng.integers(0, 10**9, site.n_aps)]  # each node's clock
    adapters = adapter.split(",")
    shared = SHARED_SOURCE.get(adapter)
    if len(adapters) > 1 and any(a in SHARED_SOURCE for a in adapters):
        raise ValueError(f"{', '.join(SHARED_SOURCE)} write one shared source and cannot be "
                         "mixed with other adapters")
    if shared:
        header.sources = [capfile.Source(shared, adapter)]
        names = [shared] * site.n_aps
        per_ap = [adapter] * site.n_aps
    else:
        ids = [a["id"] for a in site.aps]
        per_ap = [adapters[a % len(adapters)] for a in range(site.n_aps)]
        names = [f"{'node' if per_ap[a] == 'node' else 'ap'}{ids[a]}" for a in range(site.n_aps)]
        header.sources = [capfile.Source(names[a], per_ap[a],
                                         ap=None if per_ap[a] == "node" else ids[a])
                          for a in (range(site.n_aps) if aps is None else aps)]
    n = 0
    with capfile.Writer(path, header) as w:
        if adapter == "csv":
            w.data(start_us, shared, (trka.csv_header() + "\n").encode())
        for r in recs:
            t_us = start_us + int(round(r.t * 1e6))
            ap = site.aps[r.ap]
            f = trka.Frame(tag=r.tag, rssi_dbm=r.rss, tag_mode=16 if r.tag <= 0xFFFF else 64,
                           ap=ap["id"], seq=r.seq, lqi=lqi_of(r.rss), channel=channel)
            if per_ap[r.ap] in UNIX_TIME_ADAPTERS:
                f.t, f.t_kind = t_us, trka.T_UNIX
            else:
                f.t, f.t_kind = boot_us[r.ap] + t_us - start_us, trka.T_DEVICE
            w.data(t_us + latency_us, names[r.ap], trka.encode(per_ap[r.ap], f))
            n += 1
    return n


def write_truth(path, site: Site, people: List[Person], start_s: float, rate_hz: float) -> int:
    """Ground truth CSV t,entity,x,y,floor,room,heading (docs/tools.md)."""
    n = 0
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["t", "entity", "x", "y", "floor", "room", "heading"])
        rows = []
        for p in people:
            tq = np.arange(0.0, p.duration + 1e-9, 1.0 / rate_hz)
            x, y, hd = p.at(tq)
            for ti, xi, yi, hi, fi in zip(tq, x, y, hd, p.floor_at(tq)):
                rows.append((round(start_s + ti, 6), p.name, xi, yi, hi, int(fi)))
        rows.sort(key=lambda r: (r[0], r[1]))
        for t, name, x, y, hd, fl in rows:
            w.writerow([f"{t:.6f}", name, f"{x:.3f}", f"{y:.3f}", fl, site.room_at(fl, x, y),
                        f"{math.degrees(hd) % 360.0:.1f}"])
            n += 1
    return n


def parse_tag_list(text: str) -> List[Tag]:
    """"0x1001:chest,0x1002:back" -> tags."""
    tags = []
    for item in text.split(","):
        tid, _, mount = item.partition(":")
        mount = mount or "chest"
        if mount not in MOUNT_NAMES:
            raise ValueError(f"unknown mount '{mount}' ({', '.join(MOUNT_NAMES)})")
        tags.append(Tag(int(tid, 0), mount))
    return tags


def _multi_floor(site: Site, spec: dict, tags: List[Tag], floor: int, speed: float, vr, pause: float,
                 walk_floors, rng: np.random.Generator) -> Person:
    """A person whose walk changes floor through the site's connectors (simfloors.py):
    waypoints [x, y, floor], or a random walk over `floors`."""
    vmax = vr[1] if vr else speed

    def walk(pts):
        return waypoint_track(pts, speed, rng, vr, pause)

    def walk_points(f, dur, here, goal=None):
        return random_walk_points(site, f, dur, vmax, rng, here, goal=goal)
    if "random_walk" in spec:
        floors = sorted(set(int(f) for f in walk_floors) | {floor})
        t, x, y, fl, dz = simfloors.random_walk(site, floor, float(spec["random_walk"]), floors,
                                                walk_points, walk, rng,
                                                tuple(spec["start"]) if "start" in spec else None)
    else:
        pts = [(p[0], p[1], int(p[2]) if len(p) > 2 else floor) for p in spec["waypoints"]]
        for x0, y0, f0 in pts:
            if site.cell_at(f0, x0, y0) is None:
                print(f"trk-sim: warning: waypoint ({x0}, {y0}) on floor {f0} of {spec['name']} is not "
                      "on a walkable cell", file=sys.stderr)
        t, x, y, fl, dz = simfloors.route(site, pts, walk, walk_points)
    return Person(spec["name"], tags, int(fl[0]), t, x, y, fl, dz)


def people_from_args(args, site: Site, rng: np.random.Generator) -> List[Person]:
    people: List[Person] = []
    specs = []
    if args.scenario:
        with open(args.scenario) as f:
            sc = json.load(f)
        specs = sc.get("people", [])
    for i, w in enumerate(args.walk or []):
        name, _, pts = w.partition(":")
        specs.append({"name": name, "waypoints": [[float(v) for v in p.split(",")]
                                                  for p in pts.split(";") if p]})
    for w in args.random_walk or []:
        name, _, dur = w.partition(":")
        specs.append({"name": name, "random_walk": float(dur or 60)})
    if not specs:
        raise ValueError("nothing to simulate: give --walk, --random-walk or --scenario")
    next_tag = args.first_tag
    for spec in specs:
        if "tags" in spec:
            tags = [Tag(int(str(t["id"]), 0), t.get("mount", "chest")) for t in spec["tags"]]
        else:
            mounts = args.mounts.split(",")
            tags = [Tag(next_tag + k, m) for k, m in enumerate(mounts)]
            next_tag += len(mounts)
        floor = int(spec.get("floor", 0))
        speed = float(spec.get("speed", args.speed))
        vr = spec.get("speed_range", args.speed_range)
        vr = tuple(float(v) for v in vr) if vr else None
        pause = float(spec.get("pause", args.pause))
        walk_floors = spec.get("floors", args.walk_floors)
        multi = (("random_walk" in spec and walk_floors and len(set(walk_floors) | {floor}) > 1) or
                 ("waypoints" in spec and any(len(p) > 2 and int(p[2]) != floor for p in spec["waypoints"])))
        if multi:
            people.append(_multi_floor(site, spec, tags, floor, speed, vr, pause, walk_floors, rng))
            continue
        if "random_walk" in spec:
            vmax = vr[1] if vr else speed
            pts = random_walk_points(site, floor, float(spec["random_walk"]), vmax, rng,
                                     tuple(spec["start"]) if "start" in spec else None)
        else:
            pts = [p[:2] for p in spec["waypoints"]]
            for x, y in pts:
                if site.cell_at(floor, x, y) is None:
                    print(f"trk-sim: warning: waypoint ({x}, {y}) of {spec['name']} is not on a "
                          "walkable cell", file=sys.stderr)
        t, x, y = waypoint_track(pts, speed, rng, vr, pause)
        if "random_walk" in spec:  # cut to the asked duration
            d = float(spec["random_walk"])
            keep = t <= d
            x_end, y_end = np.interp(d, t, x), np.interp(d, t, y)
            t, x, y = (np.append(t[keep], d), np.append(x[keep], x_end), np.append(y[keep], y_end))
        people.append(Person(spec["name"], tags, floor, t, x, y))
    for tg in (tg for p in people for tg in p.tags):
        if tg.mount not in MOUNT_NAMES:
            raise ValueError(f"unknown mount '{tg.mount}' ({', '.join(MOUNT_NAMES)})")
    ids = [tg.id for p in people for tg in p.tags]
    if len(set(ids)) != len(ids):
        raise ValueError("two tags have the same id")
    return people


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="trk-sim",
        description="Simulate people walking on a compiled site: model RSS from the site's "
                    "radio model (libtrack, in C) plus the simulator's noise, offsets, body "
                    "shadowing, quantisation, sensitivity and packet loss; write a capture in "
                    "any adapter's wire format (libtrka encoders) and a ground-truth CSV. "
                    "Deterministic for a seed.")
    p.add_argument("--site", required=True, help="compiled site file (track-site compile)")
    p.add_argument("-o", "--output", required=True, help="capture file to write (.trkcap)")
    p.add_argument("--truth", help="ground-truth CSV (default: <output without .trkcap>.truth.csv)")
    p.add_argument("--adapter", default="sensniff",
                   help="wire format of the capture: an adapter name (trka; default sensniff), "
                        "or a comma list of per-port adapters given to the APs in turn "
                        "(e.g. sensniff,nrf,ti,node)")
    p.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    g = p.add_argument_group("trajectories")
    g.add_argument("--walk", action="append", metavar="NAME:X,Y[,F];X,Y[,F];...",
                   help="a person walking through waypoints [m], optionally on floor F: a floor "
                        "change goes through the nearest stairs or lift (repeatable)")
    g.add_argument("--random-walk", action="append", metavar="NAME:SECONDS",
                   help="a person walking randomly for SECONDS over walkable cells (repeatable)")
    g.add_argument("--walk-floors", type=lambda v: [int(f) for f in v.split(",")], metavar="F,F,...",
                   help="random walks visit these floors, changing floor through the site's "
                        "stairs and lifts (default: stay on the start floor)")
    g.add_argument("--scenario", help="JSON file with people (docs/tools.md)")
    g.add_argument("--speed", type=float, default=1.1, help="walking speed [m/s] (default 1.1)")
    g.add_argument("--speed-range", type=float, nargs=2, metavar=("MIN", "MAX"),
                   help="variable speed: each leg drawn uniformly from [MIN, MAX] m/s")
    g.add_argument("--pause", type=float, default=0.0, help="seconds standing at each inner "
                   "waypoint (default 0)")
    g.add_argument("--mounts", default="chest", help="tags per person when the scenario does "
                   "not list them: comma list of mounts (chest, back, left_wrist, right_wrist, "
                   "hand, none; default chest)")
    g.add_argument("--first-tag", type=lambda v: int(v, 0), default=0x1001,
                   help="id of the first automatically numbered tag (default 0x1001)")
    g.add_argument("--start", type=float, default=1700000000.0,
                   help="gateway time of the start [s since epoch] (default 1700000000)")
    r = p.add_argument_group("radio (simulator effects on top of the model RSS)")
    r.add_argument("--radio", choices=sorted(simfield.PRESETS), help="a measured preset of "
                   "the settings below (ble-flat: the flat_ble recording, docs/eval/real.md); "
                   "options given as well override it")
    r.add_argument("--apset", help="only the APs of this AP set of the site hear the tags "
                   "(e.g. ap10; seed sec. 2.6.1 node densities)")
    opt = lambda flag, field, help_, type_=float: r.add_argument(
        flag, dest=field, type=type_, default=None, help=help_)
    opt("--rate", "rate_hz", "packets per second per tag (10)")
    opt("--noise-db", "noise_db", "temporal Gaussian noise std per reading (4)")
    opt("--room-dev-db", "room_dev_db", "std of the fixed per-(room, AP) deviation, seed sec. "
        "4.5.1 (0; seed's measured value 5.7)")
    opt("--local-dev-db", "local_dev_db", "std of the fixed per-(cell, AP) deviation (0; seed's "
        "measured 3.7)")
    opt("--ap-offset-db", "ap_offset_db", "std of a fixed per-AP receiver offset (0)")
    opt("--device-offset-db", "device_offset_db", "std of a fixed per-tag offset (0; models.md "
        "suggests 3-6)")
    opt("--tag-level-db", "tag_level_db", "level added to every tag's RSS, the transmit level "
        "against the site model (0)")
    opt("--field-dev-db", "field_dev_db", "std of the spatially correlated deviation per AP (0)")
    opt("--field-corr-m", "field_corr_m", "its correlation length [m] (0.8)")
    opt("--session-dev-db", "session_dev_db", "std of a correlated deviation per AP drawn anew "
        "for every person (the building's state during that walk; 0)")
    opt("--fading-db", "fading_db", "std of the small-scale fading per AP and module (0)")
    opt("--fading-corr-m", "fading_corr_m", "its correlation length [m] (0.05)")
    opt("--modules", "modules", "receiver modules per AP, each reporting every packet it hears "
        "(1)", int)
    opt("--module-offset-db", "module_offset_db", "mean of module k+1 - module k per AP (0)")
    opt("--module-offset-sd-db", "module_offset_sd_db", "its std over the APs (0)")
    opt("--node-rate", "node_rate_hz", "node-to-node beacons per second per node, heard by the "
        "other nodes with the node's AP id as the tag address (0 = none; trackd "
        "calibration.node_reports)")
    opt("--body-scale", "body_scale", "scale of the body shadowing (1 = chest/back 12 dB, wrist "
        "6, hand 8 at the back side; 0 = off)")
    opt("--quant-db", "quant_db", "RSS quantisation step (1; 0 = off)")
    opt("--rss-max-dbm", "rss_max_dbm", "top of the radio's range (0)")
    opt("--sensitivity-dbm", "sensitivity_dbm", "readings below this RSS are not heard (-95, "
        "CC2420)")
    opt("--loss", "loss", "loss probability per reading (0)")
    r.add_argument("--channel", type=int, default=15, help="802.15.4 channel in the frames (15)")
    p.add_argument("--truth-rate", type=float, default=10.0, help="ground-truth rows per second "
                   "per person (10)")
    p.add_argument("--notes", action="append", default=[], help="extra header notes")
    return p


def radio_of_args(args) -> Radio:
    """Radio from the defaults, then the --radio preset, then the options given."""
    v = dict(simfield.PRESETS[args.radio]) if args.radio else {}
    v.update({f: getattr(args, f) for f in radio_fields() if getattr(args, f, None) is not None})
    return Radio(**v)


def main(argv: Optional[List[str]] = None) -> int:
    raw = sys.argv[1:] if argv is None else list(argv)
    args = build_parser().parse_args(raw)
    try:
        site = Site.load(args.site)
        rng = np.random.default_rng(np.random.SeedSequence(args.seed).spawn(6)[5])
        people = people_from_args(args, site, rng)
        radio = radio_of_args(args)
        for name in args.adapter.split(","):
            trka.Parser(name)  # fails early, listing the adapters, on a bad name
    except (ValueError, KeyError, OSError) as e:
        print(f"trk-sim: {e}", file=sys.stderr)
        return 2
    try:
        aps = site.apset(args.apset) if args.apset else None
    except RuntimeError as e:
        print(f"trk-sim: {e}", file=sys.stderr)
        return 2
    recs = simulate(site, people, radio, args.seed, aps)
    start_us = int(round(args.start * 1e6))
    created = datetime.datetime.fromtimestamp(args.start, datetime.timezone.utc)
    header = capfile.Header(
        created=created.strftime("%Y-%m-%dT%H:%M:%SZ"), command=shlex.join(["trk-sim"] + raw),
        site=args.site,
        notes=[f"simulated: {len(people)} people, {sum(len(p.tags) for p in people)} tags, "
               f"seed {args.seed}, model RSS from the site's {site.model} model"] + args.notes,
        extra=[("entity", f"{p.name} tags=" + ",".join(f"0x{t.id:04x}" for t in p.tags)
                + " mounts=" + ",".join(t.mount for t in p.tags)) for p in people])
    truth = args.truth or (args.output[:-7] if args.output.endswith(".trkcap")
                           else args.output) + ".truth.csv"
    try:
        n = write_capture(args.output, site, people, recs, args.adapter, start_us, header,
                          args.seed, args.channel, aps=aps)
        nt = write_truth(truth, site, people, args.start, args.truth_rate)
    except OSError as e:
        print(f"trk-sim: cannot write {e.filename}: {e.strerror}", file=sys.stderr)
        return 2
    print(f"trk-sim: {n} receptions of {len(people)} people -> {args.output}; "
          f"{nt} truth rows -> {truth}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
