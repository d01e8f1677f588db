"""`python -m services.web` is `hri service web`."""

import sys

from hri.cli import main

sys.exit(main(["service", "web", *sys.argv[1:]]))
