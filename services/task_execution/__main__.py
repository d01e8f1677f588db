"""`python -m services.task_execution` is `hri service task_execution`."""

import sys

from hri.cli import main

sys.exit(main(["service", "task_execution", *sys.argv[1:]]))
