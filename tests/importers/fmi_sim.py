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
    proc = subprocess.run(
        command(fmu_path, out),
        cwd=workdir,
        env=env,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
    )
    seconds = time.monotonic() - start
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"fmi-sim exited with {proc.returncode}:\n{tail(log)}"
    return read_csv(out), log, seconds


# -- FMI 3.0 and Model Exchange ----------------------------------------------------------

#: fmi-sim 0.7.0 reads FMI 3.0 descriptions with fmi-schema 0.8.0, which has two bugs that make it refuse
#: a valid description before it loads the binary:
#: - it spells the SI base-unit exponents of <BaseUnit> `a` and `k`, where the standard (FMI 3.0, 2.4.3,
#:   fmi3Unit.xsd) says `A` and `K` ('Error: unknown field "A" in element "BaseUnit"');
#: - its <Float64> element takes none of the attributes unit, displayUnit, nominal, quantity, which
#:   fmi3Variable.xsd gives every Float64.
#: The workaround, for fmi-sim only: rewrite a COPY of the FMU whose description spells A/K as a/k and
#: drops those four attributes (nothing the simulation uses: fmi-sim writes values, not units). The FMU
#: itself stays as the standard wants it (fmpy validates it with no message).
FMI3_BASE_UNIT_SPELLING = {"A": "a", "K": "k"}
FMI3_FLOAT64_ATTRIBUTES_REFUSED = ("unit", "displayUnit", "nominal", "quantity")


def description_for_fmi_sim(xml):
    """The FMI 3.0 description as fmi-schema 0.8.0 reads it (see above)."""
    import re

    def base_unit(m):
        return re.sub(r'\s(A|K)="', lambda a: f' {FMI3_BASE_UNIT_SPELLING[a.group(1)]}="', m.group(0))

    def float64(m):
        refused = "|".join(FMI3_FLOAT64_ATTRIBUTES_REFUSED)
        return re.sub(rf'\s({refused})="[^"]*"', "", m.group(0))

    return re.sub(r"<Float64\b[^>]*>", float64, re.sub(r"<BaseUnit\b[^>]*>", base_unit, xml))


def copy_for_fmi_sim(fmu_path, out_path):
    """A copy of an FMI 3.0 FMU with the description rewritten for fmi-sim; everything else byte for byte."""
    import zipfile

    with zipfile.ZipFile(fmu_path) as src, zipfile.ZipFile(out_path, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            data = src.read(item.filename)
            if item.filename == "modelDescription.xml":
                data = description_for_fmi_sim(data.decode("utf-8")).encode("utf-8")
            dst.writestr(item, data)
    return Path(out_path)


def write_inputs(fmu_path, path):
    """The scenario's inputs (common.inputs_of) as fmi-sim's input CSV at `path` (time, then one column
    per input, full precision); None when the FMU's scenario has none. fmi-sim interpolates linearly
    between the rows: at the communication points it sets the samples."""
    from .common import STEP, inputs_of

    names, values = inputs_of(fmu_path)
    if not names:
        return None
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(("time", *names))
        for k, row in enumerate(values):
            out.writerow([repr(k * STEP), *(repr(float(v)) for v in row)])
    return Path(path)


def run_fmi_sim_columns(
    fmu_path, workdir, mode="co-simulation", timeout=600, start_values=None, stop_time=None, input_file=None
):
    """(header, rows, log, seconds) of fmi-sim in `mode` ("co-simulation" or "model-exchange") on the
    FMU's default experiment, with `start_values` ({name: value}, through --init-values), `stop_time` and
    the inputs of `input_file` (write_inputs) if given; rows is an array, one column per header entry
    (time first, then every output). Model Exchange is fmi-sim's forward Euler with the experiment's
    step, one row per step and one more at an event."""
    fmu_path = Path(fmu_path).resolve()
    workdir = Path(workdir).resolve()
    workdir.mkdir(parents=True, exist_ok=True)
    out = workdir / f"fmi-sim-{mode}.csv"
    start = time.monotonic()
    proc = subprocess.run(
        [FMI_SIM, "--model", str(fmu_path), "-o", str(out)]
        + ([] if input_file is None else ["-i", str(Path(input_file).resolve())])
        + [mode]
        + [f"--init-values={k}={v!r}" for k, v in (start_values or {}).items()]
        + ([] if stop_time is None else ["-f", repr(stop_time)]),
        cwd=workdir,
        env=dict(os.environ, RUST_LOG="info"),
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
    )
    seconds = time.monotonic() - start
    log = proc.stdout + proc.stderr
    assert proc.returncode == 0, f"fmi-sim {mode} exited with {proc.returncode}:\n{tail(log)}"
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float), log, seconds
