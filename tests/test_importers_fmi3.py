"""The FMI 3.0 FMUs, and Model Exchange, in importers other than fmpy
(tests/test_importers.py does FMI 2.0 Co-Simulation of MRBDHalfCar).

- fmi-sim 0.7.0 runs each of the six FMUs as FMI 2.0 Model Exchange and as
  FMI 3.0 Co-Simulation and Model Exchange, on the default experiment (20 s,
  1 ms; MRBDFullCar, MRBDPack4 and FullCarBody their first 2 s, MRBDPack4 with
  its attachment points driven from an input file, importers.common.inputs_of).
  Its FMI 3.0 reader refuses valid descriptions (two bugs of its fmi-schema
  0.8.0, see importers/fmi_sim.py), so it gets a copy of each FMI 3.0 FMU
  with the description rewritten; test_fmi_sim_still_needs_the_rewrite
  fails once fmi-sim reads the real one. Its Co-Simulation must agree with
  fmpy's FMI 2.0 run to 1e-9 of each output's peak; its Model Exchange is
  forward Euler with one step per output point, so it must equal fmpy's Euler
  solver at the same step bit for bit, for both standards. fmi-sim is not
  built by the test command (about 11 min of CPU), so these tests skip without it.
- ecos (ecospy 0.7.2) runs the FMI 3.0 MRBDHalfCar, MRBDFullCar, MRBDPack4 and FullCarBody like the
  FMI 2.0 ones.
- fmu-manipulation-toolbox's `fmutool -check` checks the six FMI 3.0 FMUs.
- libcosimpy 0.0.6 cannot load an FMI 3.0 FMU: it crashes (SIGSEGV) in
  add_local_slave before it opens the FMU's binary; recorded as an expected
  failure that turns into a comparison once it can.
"""

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from importers import fmutool_check
from importers.common import (
    BODY_ROLL,
    FULL_CAR_ROLL,
    FULL_CAR_STOP_TIME,
    HERE,
    STEP,
    STOP_TIME,
    assert_agrees,
    check_covers_the_run,
    complaints,
    input_signals,
    run_in_subprocess,
    scenario_of,
)
from importers.fmi_sim import (
    FMI_SIM,
    copy_for_fmi_sim,
    description_for_fmi_sim,
    run_fmi_sim_columns,
    write_inputs,
)

MODELS = ("MRBDHalfCar", "MRBDPack", "HalfCarBody", "MRBDFullCar", "MRBDPack4", "FullCarBody")
#: How long fmi-sim runs each model: the default experiment; the full car and its parts their first 2 s.
STOP = {m: STOP_TIME for m in MODELS} | {
    m: FULL_CAR_STOP_TIME for m in ("MRBDFullCar", "MRBDPack4", "FullCarBody")
}
INSTALL_HINT = "run `bash tests/importers/install.sh`"
NO_FMI_SIM = "fmi-sim is not installed by the test command (about 11 min of CPU to build)"
#: Agreement with fmpy the issue asks for, of each output's peak.
TOLERANCE = 1e-9


@pytest.fixture(scope="module")
def fmus(fmu_path):
    return {m: (fmu_path.parent / f"{m}.fmu", fmu_path.parent / "fmi3" / f"{m}.fmu") for m in MODELS}


def require_fmi_sim():
    if shutil.which(FMI_SIM) is None:
        pytest.skip(
            f"{FMI_SIM} is not installed: `cargo install fmi-sim --locked` "
            "(or tests/importers/install.sh --with-fmi-sim)"
        )


@pytest.fixture(scope="module")
def fmi_sim_copies(fmus, tmp_path_factory):
    folder = tmp_path_factory.mktemp("fmi-sim-fmi3")
    return {m: copy_for_fmi_sim(fmi3, folder / f"{m}.fmu") for m, (_, fmi3) in fmus.items()}


def fmi_sim(fmu, workdir, mode, stop_time=None, inputs_of_fmu=None):
    """fmi-sim's (header, rows), clean; with the inputs of the scenario of `inputs_of_fmu` (MRBDPack4's
    attachment drive, importers.common.inputs_of) if it has any."""
    inputs = None
    if inputs_of_fmu is not None:
        Path(workdir).mkdir(parents=True, exist_ok=True)
        inputs = write_inputs(inputs_of_fmu, Path(workdir) / "inputs.csv")
    header, rows, log, seconds = run_fmi_sim_columns(
        fmu, workdir, mode, stop_time=stop_time, input_file=inputs
    )
    print(f"fmi-sim {mode} {Path(fmu).name}: {seconds:.1f} s")
    found = complaints(log)
    assert not found, "fmi-sim printed warnings or errors:\n" + "\n".join(found)
    return header, rows


def worst_relative(header, rows, reference):
    """max over outputs of max |fmi-sim - reference| / peak |reference|, and the output where it is."""
    worst, where = 0.0, None
    for j, name in enumerate(header[1:], start=1):
        peak = np.max(np.abs(reference[name]))
        diff = np.max(np.abs(rows[:, j] - reference[name]))
        rel = diff / peak if peak > 0 else (0.0 if diff == 0 else np.inf)
        if rel > worst:
            worst, where = rel, name
    return worst, where


@pytest.mark.skip_allowed_in_ci(NO_FMI_SIM)
@pytest.mark.parametrize("model", MODELS)
def test_fmi_sim_fmi3_co_simulation(fmus, fmi_sim_copies, model, tmp_path):
    require_fmi_sim()
    fmi2, _ = fmus[model]
    stop = STOP[model] if STOP[model] != STOP_TIME else None  # None: the default experiment
    header, rows = fmi_sim(fmi_sim_copies[model], tmp_path / "fmi3", "co-simulation", stop, fmi2)
    header2, rows2 = fmi_sim(fmi2, tmp_path / "fmi2", "co-simulation", stop, fmi2)
    assert header == header2 and len(header) > 1
    assert rows.shape == (round(STOP[model] / STEP) + 1, len(header))
    assert np.array_equal(rows[:, 0], rows2[:, 0])
    reference = simulate_fmu(
        str(fmi2),
        stop_time=STOP[model],
        output_interval=STEP,
        output=header[1:],
        input=input_signals(fmi2, STOP[model]),
    )
    assert np.array_equal(reference["time"], rows[:, 0])
    worst, where = worst_relative(header, rows, reference)
    worst2, where2 = worst_relative(header, rows2, reference)
    print(
        f"fmi-sim CS {model}: FMI 3.0 {worst:.2e} ({where}), FMI 2.0 {worst2:.2e} ({where2}) of the peak "
        "from fmpy's FMI 2.0 CS"
    )
    # Measured: FMI 3.0 0 (bit for bit) for all four; FMI 2.0 3.6e-13 for MRBDHalfCar and HalfCarBody
    # (wheel.front.a), 3.3e-14 for MRBDFullCar (wheel.frontLeft.a, 2 s), 0 for MRBDPack (at rest):
    # fmi-sim's FMI 2.0 loop hands fmi2DoStep other communication points than its FMI 3.0 loop (within
    # the FMU's 1e-9 s tolerance). MRBDPack4 (driven, 2 s): 0 and 8.1e-15 (mount.frontLeft.deflection);
    # FullCarBody (2 s): 0 and 3.8e-14 (wheel.frontLeft.a). The issue asks 1e-9.
    assert worst < TOLERANCE, f"{model}: {where} differs by {worst:.2e} of its peak"
    assert worst2 < TOLERANCE, f"{model} (FMI 2.0): {where2} differs by {worst2:.2e} of its peak"
    assert_moves(model, header, rows)


@pytest.mark.skip_allowed_in_ci(NO_FMI_SIM)
@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
@pytest.mark.parametrize("model", MODELS)
def test_fmi_sim_model_exchange_is_euler(fmus, fmi_sim_copies, model, standard, tmp_path):
    """fmi-sim's Model Exchange is explicit Euler at the experiment's step (1 ms), one output per step plus
    the time event: fmpy's Euler solver with the same step gives the same numbers bit for bit (measured)."""
    require_fmi_sim()
    fmi2, _ = fmus[model]
    fmu = fmi2 if standard == "fmi2" else fmi_sim_copies[model]
    stop = STOP[model] if STOP[model] != STOP_TIME else None  # None: the default experiment
    header, rows = fmi_sim(fmu, tmp_path, "model-exchange", stop, fmi2)
    if model not in ("MRBDPack", "MRBDPack4"):
        # fmi-sim 0.7.0's Euler keeps its previous event indicators at 0 before the first step (its
        # reset() reads them into the current ones), so with event indicators (the tyres' contact) it
        # sees a crossing at its first step and handles a state event there that changes nothing: the
        # row at t = 1 ms is written twice, equal. fmpy's Euler does not; drop the copy.
        (first,) = np.nonzero(rows[:, 0] == STEP)
        assert len(first) == 2 and np.array_equal(rows[first[0]], rows[first[1]]), rows[first]
        rows = np.delete(rows, first[1], axis=0)
    euler = simulate_fmu(
        str(fmi2),
        fmi_type="ModelExchange",
        solver="Euler",
        step_size=STEP,
        output_interval=STEP,
        stop_time=STOP[model],
        output=header[1:],
        input=input_signals(fmi2, STOP[model]),
    )
    assert rows.shape[0] == len(euler) >= round(STOP[model] / STEP) + 1
    differing = [n for j, n in enumerate(["time"] + header[1:]) if not np.array_equal(rows[:, j], euler[n])]
    if model == "MRBDPack4":
        # Its inputs are interpolated by each tool in its input table, at times a rounding apart: the
        # outputs that depend on them directly differ by an ulp now and then (measured: 1.5e-16 of the
        # peak at most, mount.frontLeft.deflection); the states agree bit for bit.
        worst = max(
            np.max(np.abs(rows[:, header.index(n)] - euler[n])) / np.max(np.abs(euler[n])) for n in differing
        )
        assert worst < 2e-15 and not {"battery.z", "battery.phi"} & set(differing), (worst, differing)
        differing = []
    assert differing == [], (model, standard, differing[:5])
    assert_moves(model, header, rows)


def assert_moves(model, header, rows):
    """MRBDHalfCar, HalfCarBody, MRBDFullCar and FullCarBody ride the internal road; MRBDPack's inputs
    (the chassis motion) stay at their start values, 0, so it rests exactly where it starts, MRBDPack4's
    are driven. The full car and its body have the same sine under both sides: they do not roll at
    all."""
    moving = [n for j, n in enumerate(header[1:], start=1) if np.ptp(rows[:, j]) > 0]
    roll = [n for n in header[1:] if n.rsplit(".", 1)[-1] in ("phi", "rollRate", "rollAcceleration")]
    if model == "MRBDPack":
        assert moving == [], moving
    elif model == "MRBDPack4":
        # Driven at its attachment points (importers.common.inputs_of): it heaves and rolls.
        assert "battery.z" in moving and set(roll) <= set(moving) and len(roll) == 3, (moving, roll)
    else:
        assert "chassis.z" in moving and len(moving) >= 10, moving
    if model in ("MRBDFullCar", "FullCarBody"):
        expected = 6 if model == "MRBDFullCar" else 3
        assert len(roll) == expected and all(np.all(rows[:, header.index(n)] == 0.0) for n in roll), roll


@pytest.mark.skip_allowed_in_ci(NO_FMI_SIM)
def test_fmi_sim_still_needs_the_rewrite(fmus, tmp_path):
    """fmi-sim refuses the real FMI 3.0 description with the BaseUnit bug; when a version reads it, drop
    the rewrite (importers/fmi_sim.py)."""
    require_fmi_sim()
    _, fmi3 = fmus["MRBDHalfCar"]
    proc = subprocess.run(
        [FMI_SIM, "--model", str(fmi3), "-o", str(tmp_path / "out.csv"), "co-simulation"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode != 0 and 'unknown field "A" in element "BaseUnit"' in proc.stderr, proc.stderr[
        -2000:
    ]


def test_the_rewrite_touches_only_what_fmi_sim_refuses():
    xml = (
        '<Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit><Unit name="K"><BaseUnit K="1"/></Unit>'
        '<Float64 name="x" valueReference="1" causality="output" unit="m" displayUnit="mm" nominal="0.1" '
        'quantity="Length" start="0"><Dimension start="6"/></Float64>'
        '<Int32 name="n" valueReference="2" min="1"/><Float64Type name="T" unit="m"/>'
    )
    assert description_for_fmi_sim(xml) == (
        '<Unit name="V"><BaseUnit kg="1" m="2" s="-3" a="-1"/></Unit><Unit name="K"><BaseUnit k="1"/></Unit>'
        '<Float64 name="x" valueReference="1" causality="output" start="0"><Dimension start="6"/></Float64>'
        '<Int32 name="n" valueReference="2" min="1"/><Float64Type name="T" unit="m"/>'
    )


#: The Enumeration parameters of each model ecos runs (it skips each with a warning).
ENUMERATIONS = (
    "mount",
    "mre.parameterSet",
    "road.source",
    "control.mode",
    "road.profile",
    "road.iso.class",
    "road.bump.shape",
    "tyre.contact",
    "control.adaptation",
)
ECOS_ENUMERATIONS = {
    "MRBDHalfCar": ENUMERATIONS,
    "MRBDFullCar": ENUMERATIONS + ("road.bump.sides",),
    "MRBDPack4": ("mre.parameterSet", "control.mode", "control.adaptation"),
    "FullCarBody": ("road.profile", "road.iso.class", "road.bump.shape", "road.bump.sides", "tyre.contact"),
}


@pytest.mark.parametrize("model", ECOS_ENUMERATIONS)
def test_ecos_fmi3(fmus, tmp_path, model):
    """ecos through fmi4c: the FMI 3.0 MRBDHalfCar (MRBDFullCar: its first 2 s) against fmpy's FMI 2.0
    run (the outputs of tests/test_importers.py). ecos skips the nine (ten) Enumeration parameters with a
    warning each (it reads no FMI 3.0 enumerations), so they keep their start values, which is the
    scenario; every other line is clean. fmi4c also prints 'Function "fmi3GetVersion" is not provided by
    this FMU.' from its placeholder, before it binds the binary's functions (the export is there:
    tests/test_misuse_fmi3.py::test_version)."""
    if importlib_spec("ecospy") is None:
        pytest.skip(f"ecospy is not installed: {INSTALL_HINT}")
    fmi2, fmi3 = fmus[model]
    reference, _, _ = run_in_subprocess("run_fmpy.py", fmi2, tmp_path / "fmpy")
    result, log, seconds = run_in_subprocess("run_ecos.py", fmi3, tmp_path / "ecos")
    print(f"ecos FMI 3.0 {model}: {seconds:.1f} s")
    skipped = [f"Variable named '{n}' is of unsupported type, skipping." for n in ECOS_ENUMERATIONS[model]]
    found = [
        line for line in complaints(log) if not any(line.endswith(s) and "[warning]" in line for s in skipped)
    ]
    assert len(complaints(log)) - len(found) == len(skipped), complaints(log)
    # With inputs ecos's first sample is at 1 ms (importers/run_ecos.py).
    check_covers_the_run(result, first_time=STEP if model == "MRBDPack4" else 0.0, stop_time=STOP[model])
    if model in ("MRBDFullCar", "FullCarBody"):
        roll = FULL_CAR_ROLL if model == "MRBDFullCar" else BODY_ROLL
        assert all(np.all(result[n] == 0.0) for n in roll)  # the same road under both sides
        compared = tuple(n for n in scenario_of(fmi2)[1] if n not in roll)
    else:
        compared = scenario_of(fmi2)[1]
    assert_agrees(result, reference, f"ecos FMI 3.0 {model}", outputs=compared)
    assert not found, "ecos printed warnings or errors:\n" + "\n".join(found)


def importlib_spec(name):
    import importlib.util

    return importlib.util.find_spec(name)


@pytest.mark.parametrize("model", MODELS)
def test_fmutool_check_fmi3(fmus, model):
    if fmutool_check.executable() is None:
        pytest.skip(f"fmutool (fmu-manipulation-toolbox) is not installed: {INSTALL_HINT}")
    code, output = fmutool_check.run(fmus[model][1])
    print(output)
    found = fmutool_check.problems(output, fmutool_check.PASSED_FMI3)
    assert not found, "fmutool -check:\n" + "\n".join(found)
    assert code == 0, output


def test_libcosim_cannot_load_fmi3(fmus, tmp_path):
    """libcosimpy 0.0.6 (libcosim on FMI Library) has no FMI 3.0: it dies of SIGSEGV in add_local_slave,
    before it opens the FMU's binary (LD_DEBUG=files shows no MRBDHalfCar.so). If a version loads it, this
    becomes the FMI 2.0 test's comparison."""
    if importlib_spec("libcosimpy") is None:
        pytest.skip(f"libcosimpy is not installed: {INSTALL_HINT}")
    fmi2, fmi3 = fmus["MRBDHalfCar"]
    out = tmp_path / "result.npz"
    proc = subprocess.run(
        [sys.executable, str(HERE / "run_libcosim.py"), str(fmi3), str(out)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        errors="replace",
        timeout=300,
        env=dict(os.environ, LD_DEBUG="files", LD_DEBUG_OUTPUT=str(tmp_path / "ld")),
    )
    loaded = any("MRBDHalfCar.so" in p.read_text(errors="replace") for p in tmp_path.glob("ld*"))
    if proc.returncode == -signal.SIGSEGV and not loaded:
        pytest.xfail("libcosimpy 0.0.6 crashes loading an FMI 3.0 FMU before it opens the binary")
    assert proc.returncode == 0, (
        f"run_libcosim.py exited with {proc.returncode} (binary loaded: {loaded}):\n{proc.stdout[-2000:]}"
    )
    reference, _, _ = run_in_subprocess("run_fmpy.py", fmi2, tmp_path / "fmpy")
    from importers.common import load_result

    result = load_result(out)
    check_covers_the_run(result, first_time=STEP)
    assert_agrees(result, reference, "libcosim FMI 3.0")
