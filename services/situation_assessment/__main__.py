"""`python -m services.situation_assessment` is `hri service situation_assessment`."""

import sys

from hri.cli import main

sys.exit(main(["service", "situation_assessment", *sys.argv[1:]]))
