"""trk-study: the seed's ch. 2 / ch. 3 studies on the example office, as markdown + PNG.

Everything radio comes from the C code: the sites are compiled by track-site, the RSS is the
simulator's (trktools.sim.simulate(), i.e. trk_site_model_rss() at the walker's position),
the tracker and the basic fix run through the libtrack bindings, the reference filters are
trktools.filters on the same compiled site.

Ch. 2 simulation (seed sec. 2.6): one packet per second, every AP hears every packet,
zero-mean Gaussian noise of the given level added to the model RSS. The model pass is done
once per trajectory (simulate() with all its effects off) and the noise is added per run,
so one C pass serves all noise levels and repetitions.

Parts (--parts, default all; one module each, registered in cli.py): noise (table 2.2, fig. 2.8), grid (table 2.6), mp, semantic
(table 2.8), model (table 2.7), lag (fig. 2.10), nstrongest (APs used per update),
proto (proposed tracker changes on a numpy prototype), realistic, tags (tables 3.1/3.2),
real (the flat_ble recording through trackd: realeval.py, docs/eval/real.md), floors
(floor accuracy on examples/two-floor through trackd: floorstudy.py, docs/eval/floors.md).

Modules: common.py (configuration, sites, trajectories, measurements, runners, statistics,
the worker pool), report.py (markdown helpers), one module per part (noise, sens, proto,
realistic, tags; the real and floors parts are trktools.realeval and trktools.floorstudy),
cli.py (the command line and the registry of parts).
"""
from .cli import ALL_PARTS, build_parser, main
from .common import METHODS
from .tags import TAG_COMPS

__all__ = ["ALL_PARTS", "METHODS", "TAG_COMPS", "build_parser", "main"]
