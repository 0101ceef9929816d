"""python -m trktools.study: the same as trk-study."""
import sys

from .cli import main

sys.exit(main())
