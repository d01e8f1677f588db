"""`python -m services.sim` is `hri service sim`."""

import sys

from hri.cli import main

sys.exit(main(["service", "sim", *sys.argv[1:]]))
