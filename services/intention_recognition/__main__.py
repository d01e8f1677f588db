"""`python -m services.intention_recognition` is `hri service intention_recognition`."""

import sys

from hri.cli import main

sys.exit(main(["service", "intention_recognition", *sys.argv[1:]]))
