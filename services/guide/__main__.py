"""`python -m services.guide` is `hri service guide`."""

import sys

from hri.cli import main

sys.exit(main(["service", "guide", *sys.argv[1:]]))
