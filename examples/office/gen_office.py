#!/usr/bin/env python3
"""Generate examples/office/office.json: a 90 m x 17 m office floor shaped like the seed's
testbed (sec. 2.5, fig. 2.4): a corridor along the length, rooms on both sides, a concrete
core in the middle, layered-drywall partitions, wooden doors, glazing with metal blinds on the
facades, 57 ceiling nodes at 2.5 m, and the 5/10/20-AP subsets of sec. 2.6.1 as AP sets.

Run: python3 examples/office/gen_office.py > examples/office/office.json
The output is deterministic (no randomness)."""
import json
import math

W, H = 90.0, 17.0
CS, CN = 7.2, 9.6          # corridor south / north wall
CORE = (42.0, 48.0)        # concrete core, x range, both sides of the corridor

SOUTH = [0, 6, 12, 24, 30, 36, 42, 48, 54, 66, 72, 78, 84, 90]
NORTH = [0, 12, 18, 24, 30, 42, 48, 54, 60, 72, 78, 84, 90]
GLASS_TO_CORRIDOR = {("N", 24.0), ("S", 72.0), ("N", 78.0)}   # meeting rooms with glass fronts
CLASSROOMS_DESKS = {("S", 12.0), ("N", 60.0)}                 # computer classes with desk rows


def pt(x, y):
    return [round(x, 3), round(y, 3)]


def parts():
    """The floor's geometry: (walls, doors, rooms, obstacles, aps, ap_sets), for main() and
    for examples/two-floor/gen_two_floor.py, which stacks two of these floors."""
    walls, doors, rooms, obstacles = [], [], [], []

    # Facades: glazing with metal blinds on the long sides, thick concrete gables.
    walls.append({"from": pt(0, 0), "to": pt(W, 0), "material": "glass_blinds"})
    walls.append({"from": pt(0, H), "to": pt(W, H), "material": "glass_blinds"})
    walls.append({"from": pt(0, 0), "to": pt(0, H), "material": "concrete_thick"})
    walls.append({"from": pt(W, 0), "to": pt(W, H), "material": "concrete_thick"})

    # Concrete core: lifts/shafts south of the corridor, stairs north of it.
    cx0, cx1 = CORE
    for y0, y1 in ((0.0, CS), (CN, H)):
        walls.append({"from": pt(cx0, y0), "to": pt(cx0, y1), "material": "concrete"})
        walls.append({"from": pt(cx1, y0), "to": pt(cx1, y1), "material": "concrete"})
        obstacles.append({"name": "core-south" if y0 == 0 else "core-north",
                          "polygon": [pt(cx0, y0), pt(cx1, y0), pt(cx1, y1), pt(cx0, y1)]})
    walls.append({"from": pt(cx0, CS), "to": pt(cx1, CS), "material": "concrete"})
    walls.append({"from": pt(cx0, CN), "to": pt(cx1, CN), "material": "concrete"})

    rooms.append({"name": "corridor", "polygon": [pt(0, CS), pt(W, CS), pt(W, CN), pt(0, CN)]})

    def side(name, xs, y0, y1, ywall):
        n = 0
        for a, b in zip(xs, xs[1:]):
            if (a, b) == CORE:
                continue
            n += 1
            rname = "%s%02d" % (name, n)
            rooms.append({"name": rname, "polygon": [pt(a, y0), pt(b, y0), pt(b, y1), pt(a, y1)]})
            # Partition walls between rooms (the core has its own concrete walls).
            if a not in CORE and a != 0:
                walls.append({"from": pt(a, y0), "to": pt(a, y1), "material": "layered_drywall"})
            mat = "glass" if (name, float(a)) in GLASS_TO_CORRIDOR else "layered_drywall"
            walls.append({"from": pt(a, ywall), "to": pt(b, ywall), "material": mat})
            doors.append({"from": pt(a + 1.0, ywall), "to": pt(a + 2.0, ywall), "material": "wood"})
            if b - a >= 12:
                doors.append({"from": pt(b - 2.0, ywall), "to": pt(b - 1.0, ywall),
                              "material": "wood"})
            if (name, float(a)) in CLASSROOMS_DESKS:
                # Two rows of fixed desks (non-walkable), parallel to the facade.
                yy = (y0 + 2.0, y0 + 2.8) if name == "S" else (y1 - 2.8, y1 - 2.0)
                obstacles.append({"name": rname + "-desks",
                                  "polygon": [pt(a + 2, yy[0]), pt(b - 2, yy[0]),
                                              pt(b - 2, yy[1]), pt(a + 2, yy[1])]})

    side("S", SOUTH, 0.0, CS, CS)
    side("N", NORTH, CN, H, CN)

    # 57 ceiling nodes at 2.5 m: three rows of 19 (south rooms, corridor, north rooms).
    aps = []
    dx = W / 19
    for r, y in enumerate((3.6, 8.4, 13.3)):
        for k in range(19):
            x, yy = dx * (k + 0.5), y
            if r != 1 and CORE[0] < x < CORE[1]:
                # No node inside the core: move it into the neighbouring room.
                x, yy = (CORE[0] - 2.0, 1.5) if r == 0 else (CORE[1] + 2.0, 15.5)
            aps.append({"id": 1 + r * 19 + k, "x": round(x, 2), "y": yy, "z": 2.5})

    def subset(k):
        """Nearest unused AP to each of k targets zig-zagging along the floor (sec. 2.6.1:
        the sparse, normal and dense networks spread their nodes evenly over the surface)."""
        used, out = set(), []
        for i in range(k):
            tx, ty = W * (i + 0.5) / k, (4.2 if i % 2 == 0 else 12.8)
            best = min((a for a in aps if a["id"] not in used),
                       key=lambda a: (a["x"] - tx) ** 2 + (a["y"] - ty) ** 2)
            used.add(best["id"])
            out.append(best["id"])
        return sorted(out)

    ap_sets = {"ap5": subset(5), "ap10": subset(10), "ap20": subset(20),
               "all": [a["id"] for a in aps]}
    return walls, doors, rooms, obstacles, aps, ap_sets


def main():
    walls, doors, rooms, obstacles, aps, ap_sets = parts()

    site = {
        "format": "trk-site",
        "version": 1,
        "name": "office",
        "notes": "Generated by examples/office/gen_office.py; shaped like the seed's testbed "
                 "(sec. 2.5): 90 m x 17 m, concrete core, layered drywall, wooden doors, "
                 "glazing with metal blinds, 57 nodes at 2.5 m.",
        "grid": {"cell_m": 1.0, "vmax_mps": 2.0, "dt_s": 1.0},
        "radio": {"model": "dominant_path", "tx_dbm": 0.0, "pl0_db": 40.05, "gamma": 2.0,
                  "interaction_db_per_90": 5.0, "rx_height_m": 1.5},
        "outline": [pt(0, 0), pt(W, 0), pt(W, H), pt(0, H)],
        "walls": walls,
        "doors": doors,
        "rooms": rooms,
        "obstacles": obstacles,
        "aps": aps,
        "ap_sets": ap_sets,
    }
    print(json.dumps(site, indent=1))


if __name__ == "__main__":
    main()
