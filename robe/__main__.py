"""``python -m robe``: the same command line as the ``robe`` script."""

import sys

from robe.cli import main

sys.exit(main())
