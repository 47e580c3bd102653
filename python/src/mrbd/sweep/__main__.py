"""python -m mrbd.sweep: the same as the console script mrbd-sweep."""

import sys

from .cli import main

sys.exit(main())
