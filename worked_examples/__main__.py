"""``python -m worked_examples [NAME] [--json] [--figure out.png]``: the same as ``raster-edu example``."""

import sys

from raster_edu.cli import main

sys.exit(main(["example", *sys.argv[1:]]))
