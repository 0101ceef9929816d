"""A tiny two-room site compiled in memory by libtrack, for tests and quick experiments.

    west room (0..10 x 0..6) | east room (10..20 x 0..6), a drywall between them with a
    1 m wooden door at x = 10, y = 2..3; concrete outer walls; four APs.
"""
from __future__ import annotations

from .sitelib import Site

ROOMS = [dict(name="west", pts=[(0, 0), (10, 0), (10, 6), (0, 6)]),
         dict(name="east", pts=[(10, 0), (20, 0), (20, 6), (10, 6)])]
WALLS = [dict(a=(0, 0), b=(20, 0), material="concrete"),
         dict(a=(20, 0), b=(20, 6), material="concrete"),
         dict(a=(20, 6), b=(0, 6), material="concrete"),
         dict(a=(0, 6), b=(0, 0), material="concrete"),
         dict(a=(10, 0), b=(10, 6), material="layered_drywall")]
DOORS = [dict(a=(10, 2), b=(10, 3), material="wood")]
APS = [dict(id=1, x=1, y=1, z=2.5), dict(id=2, x=19, y=1, z=2.5),
       dict(id=3, x=10, y=5, z=2.5), dict(id=4, x=5, y=3, z=2.5)]
# A walk from the west room through the door into the east room.
WALK = [(1.5, 1.5), (9.0, 2.5), (11.0, 2.5), (18.5, 4.5)]


def build(model: str = "multi_wall") -> Site:
    """The tiny site compiled with the given radio model."""
    return Site.from_plan(floors=[dict(name="ground")], rooms=ROOMS, walls=WALLS, doors=DOORS,
                          aps=APS, model=model)


def write(path, model: str = "multi_wall") -> Site:
    """Compiles the tiny site and writes its compiled site file to path."""
    s = build(model)
    s.write(path)
    return s
