"""HalfCarBody + MRBDPack against the monolithic MRBDHalfCar: the coupling
error of examples/cosimulation.py's master per exchange mode and step, and
MRBDSystem.ssp run by fmpy's SSP master.

The convergence runs are the issue's scenario, 20 s at 20 km/h with 2 A
(about 12 s for the twelve coupled runs); the largest errors fall in the
start-up and at the rear tyre's entry (L/v = 0.405 s), so 3 s would give the
same table. The fmpy SSP comparison runs 1 s.
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
# The example is a script, not a module of the package: loaded from its file.
_spec = importlib.util.spec_from_file_location("cosimulation", ROOT / "examples" / "cosimulation.py")
cosimulation = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cosimulation)

STOP_TIME = 20.0
STEPS = (4e-3, 2e-3, 1e-3, 5e-4)
SSP_PATH = ROOT / "target" / "fmu" / "MRBDSystem.ssp"


@pytest.fixture(scope="module")
def fmu_dir():
    for name in ("HalfCarBody", "MRBDPack", "MRBDHalfCar"):
        if not (cosimulation.FMU_DIR / f"{name}.fmu").is_file():
            pytest.fail(
                f"{name}.fmu is missing in {cosimulation.FMU_DIR}: build it with bash validation/build_fmu.sh"
            )
    return cosimulation.FMU_DIR


@pytest.fixture(scope="module")
def monolithic(fmu_dir):
    # Its results do not depend on the communication step (to ~1e-9 of the
    # peak), so one run on the finest grid serves every step.
    return cosimulation.run_monolithic(min(STEPS), STOP_TIME, fmu_dir)


def observed_order(steps, errors):
    """Slope of log(error) over log(step), least squares."""
    return float(np.polyfit(np.log(steps), np.log(errors), 1)[0])


def test_coupling_error_converges_with_the_order_of_the_exchange(fmu_dir, monolithic):
    errors = {}
    for mode in cosimulation.MODES:
        errors[mode] = [
            cosimulation.relative_errors(cosimulation.run_coupled(h, mode, STOP_TIME, fmu_dir), monolithic)
            for h in STEPS
        ]
    orders = {
        mode: {name: observed_order(STEPS, [e[name] for e in errors[mode]]) for name in cosimulation.COMPARED}
        for mode in cosimulation.MODES
    }
    print(f"\nco-simulation error vs monolithic, % of peak ({STOP_TIME:g} s, 20 km/h, 2 A)")
    print(f"{'mode':13s} {'variable':11s}" + "".join(f"{h * 1e3:>10g} ms" for h in STEPS) + "     order")
    for mode in cosimulation.MODES:
        for name in cosimulation.COMPARED:
            row = "".join(f"{100 * e[name]:13.2e}" for e in errors[mode])
            print(f"{mode:13s} {name:11s}{row}  {orders[mode][name]:8.2f}")

    battery = {mode: [e["battery.a"] for e in errors[mode]] for mode in cosimulation.MODES}
    assert orders["derivatives"]["battery.a"] >= 1.8, orders
    assert battery["derivatives"][STEPS.index(1e-3)] < 1e-3, battery
    for mode in ("held", "extrapolated"):
        assert all(a > b for a, b in zip(battery[mode], battery[mode][1:])), (mode, battery[mode])
    # The derivatives are what buys the accuracy: at 1 ms they beat holding.
    assert battery["derivatives"][2] < 0.1 * battery["held"][2], battery


def test_fmpy_reads_the_ssp():
    from fmpy.ssp.ssd import read_ssd

    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} is missing: build it with bash validation/build_fmu.sh")
    ssd = read_ssd(str(SSP_PATH))  # validates against the SSP 1.0 schema
    components = {c.name: c for c in ssd.system.elements}
    assert {n: c.source for n, c in components.items()} == {
        "HalfCarBody": "resources/HalfCarBody.fmu",
        "MRBDPack": "resources/MRBDPack.fmu",
    }
    connections = {
        (c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections
    }
    wanted = {("HalfCarBody", n, "MRBDPack", n) for n in cosimulation.CHASSIS}
    wanted |= {("MRBDPack", n, "HalfCarBody", n) for n in cosimulation.PACK}
    assert connections == wanted
    kinds = {(c.name, k.name): k.kind for c in ssd.system.elements for k in c.connectors}
    assert kinds[("MRBDPack", "chassis.z")] == "input" and kinds[("MRBDPack", "pack.force")] == "output"
    assert {u.name for u in ssd.units} >= {"m", "rad", "m/s", "rad/s", "N", "N.m"}


def test_fmpy_simulates_the_ssp_like_the_extrapolated_master(fmu_dir):
    """fmpy's simulate_ssp sets no input derivatives, so MRBDPack extrapolates
    z and theta with its velocity inputs and HalfCarBody holds the force: the
    example's "extrapolated" mode. fmpy labels each row with the time at the
    start of the step but records the outputs at its end, and it starts the
    connectors at 0 (here equal to the initial outputs)."""
    from fmpy.ssp.simulation import simulate_ssp

    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} is missing: build it with bash validation/build_fmu.sh")
    step, stop = 1e-3, 1.0
    ssp = simulate_ssp(str(SSP_PATH), stop_time=stop, step_size=step)
    ours = cosimulation.run_coupled(step, "extrapolated", stop, fmu_dir)
    held = cosimulation.run_coupled(step, "held", stop, fmu_dir)
    n = min(len(ssp), len(ours["time"]) - 1)
    # Measured: 7.8e-16 s.
    assert np.allclose(ssp["time"][:n], ours["time"][:n], rtol=0, atol=1e-12)
    pairs = {
        "MRBDPack.battery.a": "battery.a",
        "HalfCarBody.chassis.z": "chassis.z",
        "MRBDPack.pack.force": "pack.force",
        "MRBDPack.pack.moment": "pack.moment",
    }
    for theirs, name in pairs.items():
        peak = np.max(np.abs(ours[name]))
        same = np.max(np.abs(ssp[theirs][:n] - ours[name][1 : n + 1])) / peak
        other = np.max(np.abs(ssp[theirs][:n] - held[name][1 : n + 1])) / peak
        print(f"{name}: fmpy SSP vs extrapolated master {same:.1e}, vs held {other:.1e} of the peak")
        # fmpy accumulates time (t += h), the master computes n·h: a last-bit difference.
        # Measured: at most 1.3e-14.
        assert same < 1.5e-13, name
        assert other > 1e-6, name
