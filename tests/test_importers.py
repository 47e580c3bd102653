"""The packaged FMU in other importers: each simulates the default experiment
(20 s at 1 ms, the FMU's start values: 20 km/h, MRE mount, 2 A) and must
match fmpy's result to 1e-9 of the peak, and print no warning or error.
MRBDFullCar likewise over its first 2 s (below).

Several of these tools print errors but exit 0, so their output is read.
Install the importers with `bash tests/importers/install.sh`; the glue of each
one is in tests/importers/.
"""

import importlib.util
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from importers import fmutool_check
from importers.common import (
    BODY_ROLL,
    FMI_SIM_TOLERANCE,
    FULL_CAR_OUTPUTS,
    FULL_CAR_ROLL,
    FULL_CAR_STOP_TIME,
    OUTPUTS,
    STEP,
    STOP_TIME,
    TOLERANCE,
    assert_agrees,
    check_covers_the_run,
    complaints,
    run_in_subprocess,
    scenario_of,
    tail,
)
from importers.fmi_sim import FMI_SIM, run_fmi_sim, run_fmi_sim_columns, write_inputs
from importers.libcosim_log import SPURIOUS, drop_enumeration_warnings, drop_spurious_time_start_errors
from support.parts import PART_NAMES

INSTALL_HINT = "run `bash tests/importers/install.sh`"


def require_module(name):
    """Skip when the importer's package is not installed at all; any failure
    after that (a missing system library, a crash) fails the test."""
    if importlib.util.find_spec(name) is None:
        pytest.skip(f"{name} is not installed: {INSTALL_HINT}")


def assert_quiet(log, importer):
    found = complaints(log)
    assert not found, f"{importer} printed warnings or errors:\n" + "\n".join(found)


def check_importer(
    importer,
    result,
    log,
    reference,
    first_time,
    tolerance=TOLERANCE,
    stop_time=STOP_TIME,
    outputs=OUTPUTS,
    zero=(),
):
    """The importer covered the run to stop_time, holds the outputs `zero` at exactly 0, agrees with
    fmpy on `outputs` and printed no complaint. Agreement is checked (and its figure printed) even when
    the log is not clean."""
    check_covers_the_run(result, first_time, stop_time)
    try:
        for name in zero:
            assert np.all(result[name] == 0.0), f"{importer}: {name} is not 0 on the same road both sides"
        assert_agrees(result, reference, importer, tolerance, outputs)
    finally:
        assert_quiet(log, importer)


@pytest.fixture(scope="module")
def fmpy_run(fmu_path, tmp_path_factory):
    """fmpy's simulate_fmu on the default experiment: the reference of every test."""
    return run_in_subprocess("run_fmpy.py", fmu_path, tmp_path_factory.mktemp("fmpy"))


@pytest.fixture(scope="module")
def reference(fmpy_run):
    return fmpy_run[0]


def test_default_experiment_is_the_issue_scenario(model_description):
    experiment = model_description.defaultExperiment
    assert float(experiment.startTime) == 0 and float(experiment.stopTime) == 20
    assert float(experiment.stepSize) == STEP
    start = {v.name: v.start for v in model_description.modelVariables}
    assert float(start["speed"]) * 3.6 == pytest.approx(20, rel=1e-15)
    assert int(start["mount"]) == 2  # mre
    assert float(start["current"]) == 2


def test_fmpy(fmpy_run):
    result, log, seconds = fmpy_run
    print(f"fmpy: {seconds:.1f} s")
    assert_quiet(log, "fmpy")
    check_covers_the_run(result, first_time=0.0)
    for name, values in result.items():
        assert np.all(np.isfinite(values)), name
    assert np.ptp(result["battery.z"]) > 1e-3  # not a trivially quiet run


def test_libcosim(fmu_path, reference, tmp_path):
    require_module("libcosimpy")
    result, log, seconds = run_in_subprocess("run_libcosim.py", fmu_path, tmp_path)
    print(f"libcosim: {seconds:.1f} s")
    # The one line the issue lets through (FMI Library's wrong demand for a
    # start value on the time variable); see importers/libcosim_log.py.
    log = drop_spurious_time_start_errors(log, fmu_path)
    # libcosim ignores Enumeration variables (a documented limitation of the
    # tool); accept its warning for exactly the FMU's Enumeration parameters,
    # each named once.
    log, ignored = drop_enumeration_warnings(log)
    enumerations = [
        v.name for v in read_model_description(str(fmu_path)).modelVariables if v.type == "Enumeration"
    ]
    assert sorted(ignored) == sorted(enumerations), ignored
    assert set(enumerations) == {
        "mount",
        "mre.parameterSet",
        "road.source",
        "control.mode",
        "road.profile",
        "road.iso.class",
        "road.bump.shape",
        "tyre.contact",
        "control.adaptation",
    }
    # libcosim initialises the FMU in its first step: its first sample is at 1 ms.
    check_importer("libcosim", result, log, reference, first_time=STEP)


def test_ecos(fmu_path, reference, tmp_path):
    require_module("ecospy")
    result, log, seconds = run_in_subprocess("run_ecos.py", fmu_path, tmp_path)
    print(f"ecos: {seconds:.1f} s")
    check_importer("ecos", result, log, reference, first_time=0.0)


def test_fmutool_check_reports_no_error(fmu_path):
    if fmutool_check.executable() is None:
        pytest.skip(f"fmutool (fmu-manipulation-toolbox) is not installed: {INSTALL_HINT}")
    code, output = fmutool_check.run(fmu_path)
    print(output)
    found = fmutool_check.problems(output)
    assert not found, "fmutool -check:\n" + "\n".join(found)
    assert code == 0, f"fmutool -check exited with {code}:\n{tail(output)}"


# Not installed by the test command: building fmi-sim takes ~11 min of CPU
# (measured: 648 s), so CI runs this only where it is already installed; run it
# with `bash tests/importers/fmi_sim_check.sh --install`.
@pytest.mark.skip_allowed_in_ci("fmi-sim is not installed by the test command (about 11 min of CPU to build)")
def test_fmi_sim(fmu_path, reference, tmp_path):
    if shutil.which(FMI_SIM) is None:
        pytest.skip(
            f"{FMI_SIM} is not installed: `cargo install fmi-sim --locked` "
            "(or tests/importers/install.sh --with-fmi-sim)"
        )
    result, log, seconds = run_fmi_sim(fmu_path, tmp_path)
    print(f"fmi-sim: {seconds:.1f} s")
    check_importer("fmi-sim", result, log, reference, first_time=0.0, tolerance=FMI_SIM_TOLERANCE)


# -- MRBDFullCar ----------------------------------------------------------------
# Its first 2 s (importers.common.FULL_CAR_STOP_TIME) in each importer, Co-Simulation, against fmpy's
# run of the same. fmpy's run itself is held to the half car's: with the same road under both sides the
# full car is the half car (docs/full-car.md), each pad carrying half its axle's mount force, and every
# roll output exactly 0. (Measured: 2.3 s in all, fmi-sim 0.2 s of it.)

FULL_CAR_COMPARED = tuple(n for n in FULL_CAR_OUTPUTS if n not in FULL_CAR_ROLL)
FULL_CAR_ENUMERATIONS = {
    "mount",
    "mre.parameterSet",
    "road.source",
    "control.mode",
    "control.adaptation",
    "road.profile",
    "road.iso.class",
    "road.bump.shape",
    "road.bump.sides",
    "tyre.contact",
}


@pytest.fixture(scope="module")
def full_car_fmu(fmu_path):
    return fmu_path.with_name("MRBDFullCar.fmu")


@pytest.fixture(scope="module")
def full_car_fmpy_run(full_car_fmu, tmp_path_factory):
    return run_in_subprocess("run_fmpy.py", full_car_fmu, tmp_path_factory.mktemp("fmpy-full-car"))


@pytest.fixture(scope="module")
def full_car_reference(full_car_fmpy_run):
    return full_car_fmpy_run[0]


def check_full_car(importer, result, log, reference, first_time, tolerance=TOLERANCE):
    """As check_importer, over the full car's 2 s; its roll outputs are exactly 0 in every importer."""
    check_importer(
        importer,
        result,
        log,
        reference,
        first_time,
        tolerance,
        FULL_CAR_STOP_TIME,
        FULL_CAR_COMPARED,
        FULL_CAR_ROLL,
    )


def test_full_car_fmpy_is_the_half_car(full_car_fmpy_run, fmu_path):
    from fmpy import simulate_fmu

    result, log, seconds = full_car_fmpy_run
    print(f"fmpy MRBDFullCar: {seconds:.1f} s")
    assert_quiet(log, "fmpy")
    check_covers_the_run(result, 0.0, FULL_CAR_STOP_TIME)
    for name in FULL_CAR_ROLL:
        assert np.all(result[name] == 0.0), name
    half = simulate_fmu(
        str(fmu_path),
        stop_time=FULL_CAR_STOP_TIME,
        output_interval=STEP,
        output=["battery.z", "battery.a", "chassis.a", "mount.front.force", "mount.rear.force"],
    )
    pairs = {
        "battery.z": half["battery.z"],
        "battery.a": half["battery.a"],
        "chassis.a": half["chassis.a"],
        "mount.frontLeft.force": half["mount.front.force"] / 2,
        "mount.rearRight.force": half["mount.rear.force"] / 2,
    }
    errors = {n: float(np.max(np.abs(result[n] - h)) / np.max(np.abs(h))) for n, h in pairs.items()}
    print("MRBDFullCar vs MRBDHalfCar, of the peak:", {n: f"{e:.1e}" for n, e in errors.items()})
    # Measured at the default solver.tolerance: 8.7e-11 (battery.z) to 4.5e-9 (chassis.a), the two
    # integrators' own step choices; 5e-8 is ten times that.
    assert max(errors.values()) < 5e-8, errors
    # Not a quiet run: measured 26.6 mm peak to peak (battery.z), 5.1 m/s2 (battery.a).
    assert np.ptp(result["battery.z"]) == pytest.approx(0.02662, abs=1e-4)


def test_full_car_libcosim(full_car_fmu, full_car_reference, tmp_path):
    require_module("libcosimpy")
    result, log, seconds = run_in_subprocess("run_libcosim.py", full_car_fmu, tmp_path)
    print(f"libcosim MRBDFullCar: {seconds:.1f} s")
    log = drop_spurious_time_start_errors(log, full_car_fmu)
    log, ignored = drop_enumeration_warnings(log)
    assert sorted(ignored) == sorted(FULL_CAR_ENUMERATIONS), ignored
    check_full_car("libcosim", result, log, full_car_reference, first_time=STEP)


def test_full_car_ecos(full_car_fmu, full_car_reference, tmp_path):
    require_module("ecospy")
    result, log, seconds = run_in_subprocess("run_ecos.py", full_car_fmu, tmp_path)
    print(f"ecos MRBDFullCar: {seconds:.1f} s")
    check_full_car("ecos", result, log, full_car_reference, first_time=0.0)


def test_full_car_fmutool_check_reports_no_error(full_car_fmu):
    test_fmutool_check_reports_no_error(full_car_fmu)


@pytest.mark.skip_allowed_in_ci("fmi-sim is not installed by the test command (about 11 min of CPU to build)")
def test_full_car_fmi_sim(full_car_fmu, full_car_reference, tmp_path):
    if shutil.which(FMI_SIM) is None:
        pytest.skip(f"{FMI_SIM} is not installed: `cargo install fmi-sim --locked`")
    header, rows, log, seconds = run_fmi_sim_columns(full_car_fmu, tmp_path, stop_time=FULL_CAR_STOP_TIME)
    print(f"fmi-sim MRBDFullCar: {seconds:.1f} s")
    result = {name: rows[:, j] for j, name in enumerate(header)}
    check_full_car("fmi-sim", result, log, full_car_reference, first_time=0.0, tolerance=FMI_SIM_TOLERANCE)


# -- MRBDPack4 and FullCarBody -----------------------------------------------------
# Each part's first 2 s (importers.common.scenario_of) in each importer, Co-Simulation, against fmpy's
# run of the same: the pack with its attachment points driven (common.inputs_of: 4 mm at 2.8 Hz, the
# right-hand points a quarter period behind), set by each importer at every communication point; the
# body on its default road with the pack forces at 0, its roll exactly 0. (Measured: 4.7 s in all; each
# importer agrees with fmpy to 2.5e-13 of the peak or better.)

PART_ENUMERATIONS = {
    "MRBDPack4": {"mre.parameterSet", "control.mode", "control.adaptation"},
    "FullCarBody": {"road.profile", "road.iso.class", "road.bump.shape", "road.bump.sides", "tyre.contact"},
}


@pytest.fixture(scope="module", params=PART_NAMES)
def part_fmu(request, fmu_path):
    return fmu_path.with_name(f"{request.param}.fmu")


@pytest.fixture(scope="module")
def part_fmpy_run(part_fmu, tmp_path_factory):
    return run_in_subprocess("run_fmpy.py", part_fmu, tmp_path_factory.mktemp(f"fmpy-{part_fmu.stem}"))


def check_part(importer, fmu, result, log, reference, first_time, tolerance=TOLERANCE):
    """As check_importer, over the part's 2 s and its outputs; the body's roll is exactly 0."""
    stop_time, outputs = scenario_of(fmu)
    zero = BODY_ROLL if fmu.stem == "FullCarBody" else ()
    compared = tuple(n for n in outputs if n not in BODY_ROLL)
    check_importer(importer, result, log, reference, first_time, tolerance, stop_time, compared, zero)


def test_part_fmpy(part_fmpy_run, part_fmu):
    result, log, seconds = part_fmpy_run
    print(f"fmpy {part_fmu.stem}: {seconds:.1f} s")
    assert_quiet(log, "fmpy")
    stop_time, outputs = scenario_of(part_fmu)
    check_covers_the_run(result, 0.0, stop_time)
    assert set(result) == {"time", *outputs}
    for name, values in result.items():
        assert np.all(np.isfinite(values)), name
    if part_fmu.stem == "MRBDPack4":
        # The battery follows the points: it heaves about their 4 mm and rolls, the right-hand points
        # lagging. Measured: battery.z 7.97 mm peak to peak, battery.phi 13.3 mrad.
        assert np.ptp(result["battery.z"]) == pytest.approx(7.969e-3, abs=1e-5)
        assert np.ptp(result["battery.phi"]) == pytest.approx(13.34e-3, abs=1e-4)
        # The right-hand pads start 4 mm compressed (their points at sin(-pi/2)): measured peaks
        # 74.8 N (front-left pad on the battery), 313.6 N (rear-right pad on the chassis), at 0 s.
        assert np.max(np.abs(result["mount.frontLeft.force"])) == pytest.approx(74.81, abs=0.5)
        assert np.max(np.abs(result["pack.rearRight.force"])) == pytest.approx(313.6, abs=2)
    else:
        for name in BODY_ROLL:
            assert np.all(result[name] == 0.0), name
        # Measured: chassis.z 25.6 mm peak to peak on the 35 mm sine (no pack: 200 kg lighter).
        assert np.ptp(result["chassis.z"]) == pytest.approx(25.61e-3, abs=1e-4)


def test_part_libcosim(part_fmu, part_fmpy_run, tmp_path):
    require_module("libcosimpy")
    result, log, seconds = run_in_subprocess("run_libcosim.py", part_fmu, tmp_path)
    print(f"libcosim {part_fmu.stem}: {seconds:.1f} s")
    log = drop_spurious_time_start_errors(log, part_fmu)
    log, ignored = drop_enumeration_warnings(log)
    assert sorted(ignored) == sorted(PART_ENUMERATIONS[part_fmu.stem]), ignored
    check_part("libcosim", part_fmu, result, log, part_fmpy_run[0], first_time=STEP)


def test_part_ecos(part_fmu, part_fmpy_run, tmp_path):
    require_module("ecospy")
    result, log, seconds = run_in_subprocess("run_ecos.py", part_fmu, tmp_path)
    print(f"ecos {part_fmu.stem}: {seconds:.1f} s")
    # With inputs ecos's first sample is at 1 ms (run_ecos.py).
    first = STEP if part_fmu.stem == "MRBDPack4" else 0.0
    check_part("ecos", part_fmu, result, log, part_fmpy_run[0], first_time=first)


def test_part_fmutool_check_reports_no_error(part_fmu):
    test_fmutool_check_reports_no_error(part_fmu)


@pytest.mark.skip_allowed_in_ci("fmi-sim is not installed by the test command (about 11 min of CPU to build)")
def test_part_fmi_sim(part_fmu, part_fmpy_run, tmp_path):
    if shutil.which(FMI_SIM) is None:
        pytest.skip(f"{FMI_SIM} is not installed: `cargo install fmi-sim --locked`")
    stop_time, _ = scenario_of(part_fmu)
    inputs = write_inputs(part_fmu, tmp_path / "inputs.csv")
    header, rows, log, seconds = run_fmi_sim_columns(
        part_fmu, tmp_path, stop_time=stop_time, input_file=inputs
    )
    print(f"fmi-sim {part_fmu.stem}: {seconds:.1f} s")
    result = {name: rows[:, j] for j, name in enumerate(header)}
    check_part(
        "fmi-sim", part_fmu, result, log, part_fmpy_run[0], first_time=0.0, tolerance=FMI_SIM_TOLERANCE
    )


# The log reading itself, on lines these tools printed here.
COMPLAINTS = [
    "[WARNING] mre.parameterSet = paper_units takes Table 1's N/mm numbers as N/m",  # fmpy
    "[2026-12-12 10:53:35.975080] [0x00007f45ff007b80] [warning] FMI 2.0 Enumeration variable type "
    "not supported, variable with name mount will be ignored",  # libcosim
    "[2026-12-12 11:01:36.559] [ecos] [debug] [/x/MRBDHalfCar.fmu] fmi2Error fmi2SetReal: current = 5 A "
    "is outside its range [0, 2] A",  # ecos relays FMU errors at debug level
    "WARN [logger] mre.parameterSet = paper_units takes Table 1's N/mm numbers as N/m",  # fmi-sim
    "ERROR [logger] fmi2SetupExperiment: illegal call in state error",  # fmi-sim
    "thread 'main' panicked at src/main.rs:1:1:",
    "Traceback (most recent call last):",
]
CLEAN = [
    "[2026-12-12 10:55:05.259667] [0x00007fbdda216b80] [info]    [FMI Library: FMILIB] Loading 'linux64' "
    "binary with 'default' platform types",
    "[2026-12-12 10:55:06.498] [ecos] [debug] Initialized.",
    "ecos library v0.7.2",
    "INFO [logger] step to t = 0.001 s",
    "Recorded outputs at time 0.001",
]


def test_complaints_are_found_in_every_tool_format():
    assert complaints("\n".join(COMPLAINTS + CLEAN)) == COMPLAINTS


def test_only_the_time_variable_start_error_is_dropped(tmp_path):
    md = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{0}">
  <ModelVariables>
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="p" valueReference="1" causality="parameter" variability="fixed" initial="exact">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
"""
    fmu = tmp_path / "m.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", md)
    where = "[info]    [FMI Library: FMI2XML] [Line:{}] Detected during parsing:"
    error = "[error]   [FMI Library: FMI2XML] " + SPURIOUS
    log = "\n".join([where.format(5), error, where.format(8), error, where.format(5), error])
    # Lines 5 and 8 are the <Real> elements of 'time' and of the parameter 'p'.
    assert complaints(drop_spurious_time_start_errors(log, fmu)) == [error]


def test_fmutool_output_is_read():
    clean = (
        "INFO     | FMU Manipulation Toolbox version 2.0\n"
        "INFO     | This FMU seems to be compliant with FMI-2.0.\n"
        "INFO     |      => FMU Semantic Checks\n"
        "INFO     | No semantic error against the FMI-2 standard.\n"
    )
    assert fmutool_check.problems(clean) == []
    bad = clean.replace("INFO     | No semantic", "ERROR    | 1 semantic error(s). No semantic")
    assert fmutool_check.problems(bad) == [
        "ERROR    | 1 semantic error(s). No semantic error against the FMI-2 standard.",
        "missing: No semantic error against the FMI-2 standard.",
    ]
    assert fmutool_check.problems(clean + "Traceback (most recent call last):\n") == [
        "unexpected output: Traceback (most recent call last):"
    ]
