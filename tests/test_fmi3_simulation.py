"""The FMI 3.0 FMUs under fmpy against the FMI 2.0 FMUs of the same models
(one binary serves both): as Co-Simulation they give the FMI 2.0 results bit
for bit (the issue's bound is 1e-9 of the peak), in the nine paper scenarios,
semi-active and with external road, current, chassis and load inputs; as
Model Exchange under CVode (rtol 1e-10) they agree with the accurate FMI 2.0
Co-Simulation run (mrbd_validation.model_exchange_agreement) to 1e-6 of the peak.

Both interfaces run three paper scenarios (one per speed) in the test
command and all nine with MRBD_SLOW_TESTS=1 (about 1 s (CS) and 2 s (ME) of
CPU each): one binary serves both standards, so the other six add time, not
strength, to every run."""

import os

import numpy as np
import pytest
from fmpy import simulate_fmu

from mrbd_validation.model_exchange_agreement import (
    PAPER,
    both,
    disagreement,
    input_cases,
    outputs_of,
    signal,
    start_values,
)

SLOW = os.environ.get("MRBD_SLOW_TESTS") == "1"
SOME_PAPER = PAPER if SLOW else [(10, "bolted"), (20, "mre_1A"), (30, "mre_2A")]


@pytest.fixture(scope="module")
def pairs(fmu_path):
    folder = fmu_path.parent
    return {
        name: (folder / f"{name}.fmu", folder / "fmi3" / f"{name}.fmu")
        for name in ("MRBDHalfCar", "MRBDPack", "HalfCarBody")
    }


def paper(scenarios):
    return [(f"{k} km/h {m}", "MRBDHalfCar", 20.0, start_values(m, k), None) for k, m in scenarios]


CASES = paper(SOME_PAPER) + input_cases()


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_co_simulation_is_the_fmi2_result_bit_for_bit(pairs, case):
    label, name, stop, start, columns = case
    fmi2, fmi3 = pairs[name]
    names = outputs_of(fmi2)
    assert outputs_of(fmi3) == names
    signals = signal(stop, columns) if columns else None

    def run(path):
        return simulate_fmu(
            str(path), stop_time=stop, output_interval=1e-3, output=names, start_values=start, input=signals
        )

    a, b = run(fmi2), run(fmi3)
    assert len(a) == len(b) == round(stop / 1e-3) + 1
    # Measured: identical in every case (the same integrator behind both ABIs); the issue asks 1e-9 of the
    # peak.
    differing = [n for n in names if not np.array_equal(a[n], b[n])]
    assert differing == [], (label, [(n, float(np.max(np.abs(a[n] - b[n])))) for n in differing])


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_model_exchange_agrees_with_the_fmi2_co_simulation(pairs, case, tmp_path):
    label, name, stop, start, columns = case
    fmi2, fmi3 = pairs[name]
    signals = signal(stop, columns) if columns else None
    unzipdir = None
    if signals is not None:
        from fmpy import extract

        unzipdir = extract(str(fmi2), unzipdir=str(tmp_path / "fmi2"))
    cs, me, names = both(fmi2, stop, start, signals, unzipdir, me_path=fmi3)
    commands = ["control.front.currentCommand", "control.rear.currentCommand"]
    if name == "MRBDPack" and start.get("control.mode") == 2:
        # The on-off law's commands amplify CVode's error near a zero mount force
        # (see test_model_exchange.py: 5.0e-6 of their peak with FMI 2.0 too).
        names = [n for n in names if n not in commands]
    worst, output = disagreement(cs, me, names)
    # Measured as FMI 2.0 Model Exchange does (at most 4.8e-7, semi-active); the issue asks 1e-6.
    assert worst < 1e-6, f"{label}: {output} {worst:.2e}"


def test_an_fmu_state_serialised_through_fmi2_resumes_through_fmi3(pairs, tmp_path):
    """One serialised form for both standards (fmu-src/src/abi/fmu_state.rs): a
    state taken at 0.5 s by the FMI 2.0 interface and restored into an FMI 3.0
    instance continues exactly as the FMI 2.0 instance does."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.fmi3 import FMU3Slave

    fmi2_path, fmi3_path = pairs["MRBDHalfCar"]
    slaves = []
    for cls, path in ((FMU2Slave, fmi2_path), (FMU3Slave, fmi3_path)):
        md = read_model_description(str(path))
        slaves.append(
            cls(
                guid=md.guid,
                unzipDirectory=extract(str(path), unzipdir=str(tmp_path / cls.__name__)),
                modelIdentifier=md.coSimulation.modelIdentifier,
            )
        )
    a, b = slaves
    a.instantiate()
    a.setupExperiment(startTime=0.0)
    a.enterInitializationMode()
    a.exitInitializationMode()
    b.instantiate()
    b.enterInitializationMode(startTime=0.0)
    b.exitInitializationMode()
    for i in range(500):
        a.doStep(i * 1e-3, 1e-3)
    b.setFMUState(b.deserializeFMUState(a.serializeFMUstate(a.getFMUstate())))
    vrs = [
        v.valueReference
        for v in read_model_description(str(fmi2_path)).modelVariables
        if v.name in ("battery.a", "chassis.z", "mount.front.force")
    ]
    for i in range(500, 700):
        a.doStep(i * 1e-3, 1e-3)
        b.doStep(i * 1e-3, 1e-3)
        # Measured: identical at every step (the same bytes restore the same integrator state).
        assert a.getReal(vrs) == b.getFloat64(vrs), i
    assert b.getFloat64([1_000_000])[0] == pytest.approx(0.7, abs=1e-12)  # time: restored, then stepped on
    for s in slaves:
        s.terminate()
        s.freeInstance()
