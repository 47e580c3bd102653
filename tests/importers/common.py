"""What every importer check shares: the scenario, how a result is stored,
how it is compared with fmpy's, and how a tool's output is read.

Each importer runs in its own Python process (see run_in_subprocess) and
leaves its result in an .npz file with the arrays 'time' and one per output
of the FMU's scenario (scenario_of: OUTPUTS over 20 s for MRBDHalfCar,
FULL_CAR_OUTPUTS over 2 s for MRBDFullCar, PACK4_OUTPUTS and BODY_OUTPUTS over
2 s for MRBDPack4 driven by inputs_of and FullCarBody); its log is what that
process printed.
"""

import re
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# The FMU's DefaultExperiment: 0..20 s at a 1 ms communication step. The
# parameters are left at their start values (20 km/h, MRE mount, 2 A).
STOP_TIME = 20.0
STEP = 1e-3
N_STEPS = 20000
OUTPUTS = ("battery.z", "battery.a", "mount.front.force", "mount.rear.force")

#: MRBDFullCar's scenario: the first 2 s of its default experiment (the same sine under both sides, so
#: every roll output stays exactly 0: FULL_CAR_ROLL), both axles on the road (the rear tyres reach it
#: at (l_f + l_r) / v = 0.405 s), a tenth of the 20 s run's cost.
FULL_CAR_STOP_TIME = 2.0
FULL_CAR_ROLL = ("battery.phi", "chassis.phi")
FULL_CAR_OUTPUTS = (
    "battery.z",
    "battery.a",
    "chassis.a",
    "mount.frontLeft.force",
    "mount.rearRight.force",
) + FULL_CAR_ROLL


#: MRBDPack4's scenario: 2 s with its attachment points driven by support.parts.drive (4 mm at 2.8 Hz,
#: the right-hand points a quarter period behind: the battery heaves, pitches not, rolls), the inputs
#: set at every communication point from the step's index, so that every importer sets the same ones.
PACK4_STOP_TIME = 2.0
PACK4_OUTPUTS = (
    "battery.z",
    "battery.a",
    "battery.phi",
    "battery.rollAcceleration",
    "mount.frontLeft.force",
    "pack.rearRight.force",
)
#: FullCarBody's scenario: its default road (the same sine under both sides) with the pack forces at
#: their start value 0, 2 s; its roll stays exactly 0 (BODY_ROLL).
BODY_STOP_TIME = 2.0
BODY_ROLL = ("chassis.phi",)
BODY_OUTPUTS = ("chassis.z", "chassis.a", "wheel.frontLeft.z", "attachment.rearRight.z") + BODY_ROLL


def model_name(fmu_path):
    """The modelName of an FMU's modelDescription.xml (FMI 2.0 or 3.0)."""
    xml = zipfile.ZipFile(fmu_path).read("modelDescription.xml").decode()
    return re.search(r'modelName="([^"]*)"', xml).group(1)


def scenario_of(fmu_path):
    """(stop time, outputs) an importer runs for this FMU: the full car's, the pack's or the body's,
    else the half car's."""
    return {
        "MRBDFullCar": (FULL_CAR_STOP_TIME, FULL_CAR_OUTPUTS),
        "MRBDPack4": (PACK4_STOP_TIME, PACK4_OUTPUTS),
        "FullCarBody": (BODY_STOP_TIME, BODY_OUTPUTS),
    }.get(model_name(fmu_path), (STOP_TIME, OUTPUTS))


def inputs_of(fmu_path):
    """(names, values) an importer sets before the step from k * STEP, values[k] for k = 0 ... n:
    MRBDPack4's attachment drive and coil commands; no inputs (names ()) for the other FMUs."""
    if model_name(fmu_path) != "MRBDPack4":
        return (), np.zeros((0, 0))
    sys.path.insert(0, str(HERE.parent))  # tests/, for support.parts
    from support.parts import drive

    stop_time, _ = scenario_of(fmu_path)
    # The coil commands too (0, unused in the default passive mode): fmpy warns of an input not given.
    commands = {
        f"mount.{c}.currentCommand": 0.0 for c in ("frontLeft", "frontRight", "rearLeft", "rearRight")
    }
    samples = [drive(k * STEP) | commands for k in range(round(stop_time / STEP) + 1)]
    names = tuple(samples[0])
    return names, np.array([[d[n] for n in names] for d in samples])


def input_signals(fmu_path, stop_time):
    """fmpy's input table of the scenario's inputs (None without), on the 1 ms grid: fmpy applies it at
    each communication point, where its linear interpolation returns the samples."""
    names, values = inputs_of(fmu_path)
    if not names:
        return None
    n = values.shape[0]
    table = np.zeros(n, dtype=[("time", float)] + [(name, float) for name in names])
    table["time"] = np.arange(n) * STEP
    for j, name in enumerate(names):
        table[name] = values[:, j]
    return table


#: The agreement the issue asks for: max |diff| / max |fmpy| below this.
#: Measured: libcosim 6.1e-10, ecos 6.4e-10 (both step from their own
#: accumulated time); fmi-sim 6.0e-14, which FMI_SIM_TOLERANCE holds to.
TOLERANCE = 1e-9
FMI_SIM_TOLERANCE = 6e-13

# A line is a complaint when it contains one of these (any case, anywhere in a
# word). Tools mark problems differently ("[warning]", "WARN", "[ERROR]",
# "panicked", "Traceback") and ecos relays the FMU's own errors at its *debug*
# level as "... fmi2Error fmi2SetReal: ...", so match substrings, not one
# tool's level format. A clean run of every importer contains none of them.
_COMPLAINT = re.compile(
    r"warn|error|fatal|critical|panic|exception|traceback|fail|discard|\berr\b", re.IGNORECASE
)
_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")


def save_result(path, time_points, columns):
    """Write one importer's samples: time_points, and columns[name] for each output."""
    np.savez(
        path,
        time=np.asarray(time_points, dtype=float),
        **{name: np.asarray(values, dtype=float) for name, values in columns.items()},
    )


def load_result(path):
    with np.load(path) as data:
        return {name: data[name] for name in data.files}


def run_in_subprocess(script, fmu_path, workdir, timeout=600):
    """Run `python script FMU OUT.npz` in workdir; returns (result, log, seconds).

    A process of its own, because the importers' native libraries write their
    logs straight to file descriptors 1 and 2 (which only a subprocess
    captures completely), a native crash must not take pytest down, and fmpy
    keeps one process-wide logger pointer that must not be shared.
    """
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    out = workdir / "result.npz"
    start = time.monotonic()
    fmu_path = Path(fmu_path).resolve()  # the process runs in workdir
    proc = subprocess.run(
        [sys.executable, str(HERE / script), str(fmu_path), str(out)],
        cwd=workdir,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=timeout,
    )
    seconds = time.monotonic() - start
    log = proc.stdout + proc.stderr
    if proc.returncode != 0:
        raise AssertionError(f"{script} exited with {proc.returncode}:\n{tail(log)}")
    return load_result(out), log, seconds


def complaints(log):
    """The lines of log that report a warning or an error."""
    lines = (_ANSI.sub("", line).rstrip() for line in log.splitlines())
    return [line for line in lines if _COMPLAINT.search(line)]


def tail(text, lines=40):
    return "\n".join(text.splitlines()[-lines:])


def check_covers_the_run(result, first_time, stop_time=STOP_TIME):
    """The importer reported every step from first_time to stop_time."""
    t = result["time"]
    expected = int(round((stop_time - first_time) / STEP)) + 1
    assert len(t) == expected, f"{len(t)} samples, expected {expected}"
    # 1e-9 s: a tool that accumulates t += h over 20 000 steps may drift by up
    # to ~7e-11 s (20 000 ulps of 20 s); measured 3.6e-15 s.
    assert abs(t[0] - first_time) < 1e-9 and abs(t[-1] - stop_time) < 1e-9, (t[0], t[-1])
    assert np.all(np.abs(np.diff(t) - STEP) < 1e-9), "time points are not on the 1 ms grid"


def peak_relative_diffs(result, reference, outputs=OUTPUTS):
    """For each output: max |result - reference| / max |reference|, taken at
    the importer's time points (matched to fmpy's by index on the 1 ms grid)."""
    idx = np.rint(result["time"] / STEP).astype(int)
    assert np.all(np.abs(reference["time"][idx] - result["time"]) < 1e-9), "time points differ"
    diffs = {}
    for name in outputs:
        ref = reference[name]
        peak = np.max(np.abs(ref))
        assert peak > 0, f"fmpy's {name} is identically 0"
        diffs[name] = float(np.max(np.abs(result[name] - ref[idx])) / peak)
    return diffs


def assert_agrees(result, reference, importer, tolerance=TOLERANCE, outputs=OUTPUTS):
    diffs = peak_relative_diffs(result, reference, outputs)
    report = ", ".join(f"{n} {d:.1e}" for n, d in diffs.items())
    print(f"{importer}: max |diff| / max |fmpy| = {max(diffs.values()):.2e} ({report})")
    bad = {n: d for n, d in diffs.items() if not d < tolerance}
    assert not bad, f"{importer} differs from fmpy by more than {tolerance:g} of the peak: {report}"
