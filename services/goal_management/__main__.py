"""`python -m services.goal_management` is `hri service goal_management`."""

import sys

from hri.cli import main

sys.exit(main(["service", "goal_management", *sys.argv[1:]]))
