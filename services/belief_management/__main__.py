"""`python -m services.belief_management` is `hri service belief_management`."""

import sys

from hri.cli import main

sys.exit(main(["service", "belief_management", *sys.argv[1:]]))
