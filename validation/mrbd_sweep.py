#!/usr/bin/env python3
"""mrbd-sweep: parameter studies (grids, Monte-Carlo) over the MRBDHalfCar FMU on Dask.

Run:  .venv/bin/python validation/mrbd_sweep.py validation/studies/isolation_map.toml
      .venv/bin/python validation/mrbd_sweep.py STUDY.toml --scheduler tcp://host:8786
See --help, validation/sweep/ (the package) and validation/studies/ (examples).
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from sweep.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
