"""trktools: capture, replay, simulate, evaluate and plot, driving libtrack through cffi."""
__version__ = "0.1.0"
