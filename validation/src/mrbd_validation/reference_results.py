"""Writes the independent reference's results of the FMU's default experiment
as MRBDHalfCar_out.csv, for packaging into the .fmu under
extra/org.fmi-standard.fmi-ls-ref/ (the Reference FMUs' convention), so that
any importer can check itself against our numbers.

The default experiment is 0..20 s at 1 ms steps with every parameter at its
start value; the CSV samples it every 10 ms (each 10th communication point)
to keep the .fmu small. Usage:
    mrbd-reference-results [--out DIR]   (default target/reference-results)
"""

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

from mrbd import paths
from mrbd import reference as reference_model

FILE_NAME = "MRBDHalfCar_out.csv"
STOP_TIME, SAMPLE_INTERVAL = 20.0, 10e-3


def default_experiment():
    """The reference's outputs at the FMU defaults (20 km/h, MRE, 2 A, optimized)."""
    t = np.arange(int(round(STOP_TIME / SAMPLE_INTERVAL)) + 1) * SAMPLE_INTERVAL
    return reference_model.simulate(t, speed=20 / 3.6, mount="mre", current=2.0, parameter_set="optimized")


def write(result, path):
    names = ["time"] + [k for k in reference_model.OUTPUT_KEYS if k != "time"]
    with open(path, "w", newline="") as f:
        writer = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC)
        writer.writerow(names)
        for i in range(len(result["time"])):
            # csv writes a float as its shortest round-trip text.
            writer.writerow([float(result[n][i]) for n in names])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=paths.target_dir() / "reference-results")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    result = default_experiment()
    path = args.out / FILE_NAME
    write(result, path)
    print(
        f"reference_results: wrote {path} ({len(result['time'])} rows) in {time.perf_counter() - t0:.1f} s",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
