"""`python -m services.plan_management` is `hri service plan_management`."""

import sys

from hri.cli import main

sys.exit(main(["service", "plan_management", *sys.argv[1:]]))
