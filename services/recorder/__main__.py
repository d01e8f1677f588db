"""`python -m services.recorder` is `hri service recorder`."""

import sys

from hri.cli import main

sys.exit(main(["service", "recorder", *sys.argv[1:]]))
