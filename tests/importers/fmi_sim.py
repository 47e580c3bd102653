"""fmi-sim (the rust-fmi crate's command-line simulator) on the FMU's
default experiment.

    fmi-sim --model FMU -o OUT.csv co-simulation

With no -s/-f/--output-interval it takes start, stop and step from the FMU's
DefaultExperiment (0, 20 s, 1 ms) and does one fmi2DoStep per output point.
It writes every output as a CSV column at full float64 precision; it logs
through the `log` crate (level from RUST_LOG), the FMU's messages included.
"""

import csv
import os
import subprocess
import time
from pathlib import Path

import numpy as np

from .common import OUTPUTS, tail

FMI_SIM = "fmi-sim"


def command(fmu_path, out_csv):
    return [FMI_SIM, "--model", str(fmu_path), "-o", str(out_csv), "co-simulation"]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    columns = {name: data[:, i] for i, name in enumerate(header)}
    missing = [n for n in ("time",) + OUTPUTS if n not in columns]
    assert not missing, f"fmi-sim wrote no column {missing}; it wrote {header}"
    return {name: columns[name] for name in ("time",) + OUTPUTS}


def run_fmi_sim(fmu_path, workdir, timeout=600):
    """(result, log, seconds) of fmi-sim on the default experiment."""
    fmu_path = Path(fmu_path).resolve()  # the process runs in workdir
    out = Path(workdir).resolve() / "fmi-sim.csv"
    # "info" makes fmi-sim print its warnings, errors and the FMU's messages;
    # without RUST_LOG it would print errors only.
    env = dict(os.environ, RUST_LOG="info")
    start = time.monotonic()
    proc = subprocess.run(command(fmu_path, out), cwd=workdir, env=env, capture_output=True, text=True,
                          errors="replace", timeout=timeout)
    seconds = time.monotonic() - start
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"fmi-sim exited with {proc.returncode}:\n{tail(log)}"
    return read_csv(out), log, seconds
