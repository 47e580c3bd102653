"""FullCarBody + MRBDPack4 against the monolithic MRBDFullCar: as Model Exchange FMUs under one
solver they are the full car; coupled as Co-Simulation FMUs by a Jacobi master that exchanges
output derivatives, the coupling error falls with the square of the step; fmpy reads and runs
MRBDFullSystem.ssp. The road has a 90° left-right phase, so the car heaves, pitches and rolls.

The FMU drivers are the examples' (examples/cosimulation.py, examples/model_exchange.py).
"""

import importlib.util
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
SSP_PATH = FMU_DIR / "MRBDFullSystem.ssp"


def _example(name):
    # The examples are scripts, not modules of the package: loaded from their files.
    spec = importlib.util.spec_from_file_location(name, ROOT / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


cosimulation, model_exchange = _example("cosimulation"), _example("model_exchange")

CORNERS = ("frontLeft", "frontRight", "rearLeft", "rearRight")
#: What FullCarBody sends and MRBDPack4 receives, and back.
ATTACHMENTS = [f"attachment.{c}.z" for c in CORNERS] + [f"attachment.{c}.v" for c in CORNERS]
FORCES = [f"pack.{c}.force" for c in CORNERS]
BODY_OUT = ATTACHMENTS + ["chassis.z", "chassis.phi"]
PACK_OUT = FORCES + ["battery.a", "battery.phi", "battery.z"]
COMPARED = (
    "battery.a",
    "battery.phi",
    "chassis.z",
    "chassis.phi",
    "pack.frontLeft.force",
    "pack.rearRight.force",
)
ROAD = {"road.phaseLeftRight": math.pi / 2}
STOP = 1.5


def monolithic(step, stop=STOP, tolerance=1e-10):
    """MRBDFullCar on the grid n·step; each pad's force on the chassis is -mount.<corner>.force."""
    names = ["battery.a", "battery.phi", "battery.z", "chassis.z", "chassis.phi"]
    names += [f"mount.{c}.force" for c in CORNERS]
    n_steps = int(round(stop / step))
    with tempfile.TemporaryDirectory(prefix="mrbd_full_") as tmp:
        car = cosimulation.Slave(FMU_DIR / "MRBDFullCar.fmu", "MRBDFullCar", tmp)
        try:
            car.initialize(dict(ROAD, **{"solver.tolerance": tolerance}))
            rows = [car.get(names)]
            for n in range(n_steps):
                car.fmu.doStep(
                    currentCommunicationPoint=n * step, communicationStepSize=(n + 1) * step - n * step
                )
                rows.append(car.get(names))
        finally:
            car.free()
    data = np.array(rows)
    out = {name: data[:, i] for i, name in enumerate(names)}
    for c in CORNERS:
        out[f"pack.{c}.force"] = -out[f"mount.{c}.force"]
    out["time"] = np.arange(n_steps + 1) * step
    return out


def errors(coupled, reference):
    """Largest difference of each compared output as a fraction of the reference's peak."""
    return {
        n: float(np.max(np.abs(coupled[n] - reference[n])) / np.max(np.abs(reference[n]))) for n in COMPARED
    }


@pytest.fixture(scope="module")
def reference():
    return monolithic(1e-3)


def run_model_exchange(step=1e-3, stop=STOP, rtol=1e-10):
    """The two FMUs as one ODE under scipy's DOP853, the body's time events (the tyres' entries)
    handled in event mode."""
    from scipy.integrate import solve_ivp

    grid = np.round(np.arange(0.0, stop + step / 2, step), 12)
    with tempfile.TemporaryDirectory(prefix="mrbd_full_me_") as tmp:
        body = model_exchange.ModelExchangeFmu(FMU_DIR / "FullCarBody.fmu", "FullCarBody-ME", tmp)
        pack = model_exchange.ModelExchangeFmu(FMU_DIR / "MRBDPack4.fmu", "MRBDPack4-ME", tmp)
        try:
            next_event = body.initialize(ROAD)
            pack.initialize({})
            split = body.nx

            def exchange(t, x):
                body.set_states(t, x[:split])
                pack.set_states(t, x[split:])
                pack.set_inputs(ATTACHMENTS, body.get(ATTACHMENTS))
                body.set_inputs(FORCES, pack.get(FORCES))

            def rhs(t, x):
                exchange(t, x)
                return np.concatenate([body.derivatives(), pack.derivatives()])

            x = np.concatenate([body.states(), pack.states()])
            atol = rtol * np.concatenate([body.nominals(), pack.nominals()])
            rows, t = [], 0.0
            exchange(0.0, x)
            rows.append(np.concatenate([body.get(BODY_OUT), pack.get(PACK_OUT)]))
            while t < stop:
                t_end = min(next_event, stop) if next_event is not None else stop
                inside = grid[(grid > t) & (grid <= t_end)]
                sol = solve_ivp(rhs, (t, t_end), x, method="DOP853", rtol=rtol, atol=atol, t_eval=inside)
                for k, tk in enumerate(sol.t):
                    exchange(tk, sol.y[:, k])
                    rows.append(np.concatenate([body.get(BODY_OUT), pack.get(PACK_OUT)]))
                t, x = t_end, sol.y[:, -1] if sol.t.size and sol.t[-1] == t_end else sol.sol(t_end)
                exchange(t, x)
                if next_event is not None and t == next_event:
                    next_event = body.enter_event_mode()
                    pack.enter_event_mode()
                    x = np.concatenate([body.states(), pack.states()])
        finally:
            body.free()
            pack.free()
    data = np.array(rows)
    out = {name: data[:, i] for i, name in enumerate(BODY_OUT + PACK_OUT)}
    out["time"] = grid[: len(data)]
    return out


def test_body_and_pack_under_one_solver_are_the_full_car(reference):
    coupled = run_model_exchange()
    assert len(coupled["time"]) == len(reference["time"])
    found = errors(coupled, reference)
    print(f"\nModel Exchange pair against MRBDFullCar, fraction of peak: {found}")
    # Measured: at most 1.2e-10 of the peak (battery.a); the bound the pair promises is 1e-8.
    assert max(found.values()) <= 1e-8, found
    assert np.max(np.abs(reference["battery.phi"])) > 1e-3, "the battery rolls"


def run_co_simulation(step, mode, stop=STOP, road=ROAD):
    """The Jacobi master of examples/cosimulation.py for the full car's pair; `mode` as there."""
    n_steps = int(round(stop / step))
    with tempfile.TemporaryDirectory(prefix="mrbd_full_cs_") as tmp:
        body = cosimulation.Slave(FMU_DIR / "FullCarBody.fmu", "FullCarBody", tmp)
        pack = cosimulation.Slave(FMU_DIR / "MRBDPack4.fmu", "MRBDPack4", tmp)
        try:
            body.initialize(road)
            pack.initialize({})
            return cosimulation._master_loop(
                body, pack, step, mode, n_steps, ATTACHMENTS, FORCES, BODY_OUT, PACK_OUT
            )
        finally:
            body.free()
            pack.free()


def test_the_co_simulation_with_derivative_exchange_converges_at_second_order():
    steps = (4e-3, 2e-3, 1e-3)
    fine = monolithic(1e-3)
    found = []
    for h in steps:
        coupled = run_co_simulation(h, "derivatives")
        k = int(round(h / 1e-3))
        found.append(errors(coupled, {n: v[::k] for n, v in fine.items()}))
    orders = {
        n: float(np.polyfit(np.log(steps), np.log([e[n] for e in found]), 1)[0])
        for n in ("battery.a", "battery.phi")
    }
    print(f"\nco-simulation error vs MRBDFullCar: {found}; orders {orders}")
    # Measured: orders 1.98 (battery.a) and 1.97 (battery.phi); at 1 ms 4.7e-4 and 3.1e-4 of the peak.
    assert min(orders.values()) >= 1.8, orders
    assert found[-1]["battery.a"] < 1e-3, found


def test_fmpy_reads_and_runs_the_full_system():
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import read_ssd

    if not SSP_PATH.is_file():
        pytest.fail(f"{SSP_PATH} is missing: build it with bash validation/build_fmu.sh")
    ssd = read_ssd(str(SSP_PATH))  # validates against the SSP 1.0 schema
    assert {c.name: c.source for c in ssd.system.elements} == {
        "FullCarBody": "resources/FullCarBody.fmu",
        "MRBDPack4": "resources/MRBDPack4.fmu",
    }
    connections = {
        (c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections
    }
    wanted = {("FullCarBody", n, "MRBDPack4", n) for n in ATTACHMENTS} | {
        ("MRBDPack4", n, "FullCarBody", n) for n in FORCES
    }
    assert connections == wanted
    # fmpy sets no input derivatives: the pack extrapolates the positions with the velocities, the body
    # holds the forces, the examples' "extrapolated" mode; it labels a row with the start of its step.
    # The system runs the FMUs' defaults: the same road on both sides.
    step, stop = 1e-3, 0.5
    ssp = simulate_ssp(str(SSP_PATH), stop_time=stop, step_size=step)
    ours = run_co_simulation(step, "extrapolated", stop, road={})
    n = min(len(ssp), len(ours["time"]) - 1)
    for name in ("battery.a", "battery.z"):
        peak = np.max(np.abs(ours[name]))
        same = np.max(np.abs(ssp[f"MRBDPack4.{name}"][:n] - ours[name][1 : n + 1])) / peak
        # The half car's system measured at most 1.3e-14 (fmpy accumulates time, the master computes n·h).
        assert same < 1.5e-13, (name, same)
