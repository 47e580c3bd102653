"""The three FMUs as FMI 2.0 Model Exchange under fmpy: integrated by fmpy's
CVode (rtol 1e-10) they reproduce the Co-Simulation result of the same FMU,
run with a tight internal tolerance so that it is the accurate side, in
every paper scenario, with the controller, bolted, and with external road,
chassis, load and current inputs (how the inputs are given to both:
mrbd_validation.model_exchange_agreement). fmpy's explicit Euler converges to
it at first order; one scipy solver integrates HalfCarBody and MRBDPack
together exactly (examples/model_exchange.py); the ABI's directional
derivative is the Jacobian of fmi2GetDerivatives."""

import ctypes as C
import os

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model

from mrbd import fmi_logging
from mrbd_validation.model_exchange_agreement import (
    COMMANDS,
    CS_TOLERANCE,
    PAPER,
    after_events,
    both,
    disagreement,
    outputs_of,
    signal,
    sine,
    start_values,
)


@pytest.fixture(scope="module")
def fmus(fmu_path):
    folder = fmu_path.parent
    return {name: folder / f"{name}.fmu" for name in ("MRBDHalfCar", "MRBDPack", "HalfCarBody")}


@pytest.fixture(scope="module")
def unzipped(fmus, tmp_path_factory):
    return {
        name: extract(str(path), unzipdir=str(tmp_path_factory.mktemp(name))) for name, path in fmus.items()
    }


@pytest.mark.parametrize("kmh, mount", PAPER, ids=[f"{k}kmh_{m}" for k, m in PAPER])
def test_paper_scenarios_agree_with_co_simulation(fmus, kmh, mount):
    cs, me, names = both(fmus["MRBDHalfCar"], 20.0, start_values(mount, kmh))
    worst, name = disagreement(cs, me, names)
    # Measured 2.6e-8 (wheel.rear.a, bolted) at most over the nine; 10x that.
    assert worst < 3e-7, f"{name}: {worst:.2e}"


def test_semi_active_agrees_with_co_simulation(fmus):
    cs, me, names = both(fmus["MRBDHalfCar"], 20.0, {"control.mode": 2})
    worst, name = disagreement(cs, me, names)
    # Measured 4.8e-7 (control.rear.currentCommand: the on-off switch is steep); the issue asks 1e-6.
    assert worst < 1e-6, f"{name}: {worst:.2e}"


def test_external_road_agrees_with_co_simulation(fmus, unzipped):
    front, front_v = sine(0.02, 2.8)
    rear, rear_v = sine(0.02, 2.8, -1.0)
    road = signal(
        5.0, {"road.front.z": front, "road.front.v": front_v, "road.rear.z": rear, "road.rear.v": rear_v}
    )
    cs, me, names = both(fmus["MRBDHalfCar"], 5.0, {"road.source": 2}, road, unzipped["MRBDHalfCar"])
    worst, name = disagreement(cs, me, names)
    # Measured: 3.2e-9 (CVode's error).
    assert worst < 3e-8, f"{name}: {worst:.2e}"


def test_external_current_commands_agree_with_co_simulation(fmus, unzipped):
    commands = signal(5.0, COMMANDS)
    cs, me, names = both(fmus["MRBDHalfCar"], 5.0, {"control.mode": 3}, commands, unzipped["MRBDHalfCar"])
    worst, name = disagreement(cs, me, names)
    assert worst < 1e-6, f"{name}: {worst:.2e}"


@pytest.mark.parametrize("mode", ["passive", "semiActive"])
def test_the_pack_driven_by_a_chassis_motion_agrees_with_co_simulation(fmus, unzipped, mode):
    z, v = sine(0.01, 2.8)
    th, w = sine(0.004, 2.8, 1.2)
    chassis = signal(5.0, {"chassis.z": z, "chassis.v": v, "chassis.theta": th, "chassis.omega": w})
    control = {"passive": 1, "semiActive": 2}[mode]
    cs, me, names = both(fmus["MRBDPack"], 5.0, {"control.mode": control}, chassis, unzipped["MRBDPack"])
    commands = ["control.front.currentCommand", "control.rear.currentCommand"]
    worst, name = disagreement(cs, me, [n for n in names if n not in commands])
    # Measured 6.3e-8 (semi-active, mount.front.current); the issue asks 1e-6.
    assert worst < 1e-6, f"{name}: {worst:.2e}"
    # The on-off law's commands amplify the solver's error near a zero mount
    # force (dI/dF up to ~5 A/N there): measured 5.0e-6 of their peak at
    # rtol 1e-10 (1.1e-6 at 1e-11: it is CVode's error); 10x that.
    worst, name = disagreement(cs, me, commands)
    assert worst < 5e-5, f"{name}: {worst:.2e}"


def test_the_body_loaded_by_the_pack_agrees_with_co_simulation(fmus, unzipped):
    f, _ = sine(400.0, 3.1)
    m, _ = sine(250.0, 1.7, 0.4)
    loads = signal(5.0, {"pack.force": f, "pack.moment": m})
    cs, me, names = both(fmus["HalfCarBody"], 5.0, {}, loads, unzipped["HalfCarBody"])
    worst, name = disagreement(cs, me, names)
    # Measured: 9.0e-9 (CVode's error).
    assert worst < 1e-7, f"{name}: {worst:.2e}"


def euler_error(path, h, stop=0.5):
    """fmpy's explicit Euler at step h against the accurate Co-Simulation."""
    names = outputs_of(path)
    cs = simulate_fmu(
        str(path),
        stop_time=stop,
        output_interval=1e-3,
        output=names,
        start_values={"solver.tolerance": CS_TOLERANCE},
    )
    euler = after_events(
        simulate_fmu(
            str(path),
            fmi_type="ModelExchange",
            solver="Euler",
            stop_time=stop,
            step_size=h,
            output_interval=h,
            output=names,
        ),
        interval=h,
    )
    keep = np.isin(np.round(euler["time"] * 1e6), np.round(cs["time"] * 1e6))
    return disagreement(cs, euler[keep], names)[0]


def test_fmpy_euler_converges_at_first_order(fmus):
    coarse, fine = (euler_error(fmus["MRBDHalfCar"], h) for h in (4e-5, 2e-5))
    assert 0.8 < np.log2(coarse / fine) < 1.2, (coarse, fine)
    # Measured 3.0e-3 of the peak at 2e-5 s (mount.power; 6.0e-3 at 4e-5 s); 10x that.
    assert fine < 3e-2


@pytest.mark.skip_allowed_in_ci("one of the exhaustive checks, behind MRBD_SLOW_TESTS=1")
@pytest.mark.skipif(not os.environ.get("MRBD_SLOW_TESTS"), reason="slow (10 s): set MRBD_SLOW_TESTS=1")
def test_fmpy_euler_at_ten_microseconds(fmus):
    # Measured 1.5e-3 of the peak (mount.power; battery.a 4.4e-4) over 0.5 s; 10x that.
    assert euler_error(fmus["MRBDHalfCar"], 1e-5) < 1.5e-2


def test_directional_derivative_of_the_state_derivatives_through_the_abi(fmus, unzipped):
    """fmi2GetDirectionalDerivative with states as knowns equals a central
    difference of fmi2GetDerivatives with fmi2SetContinuousStates."""
    path = fmus["MRBDHalfCar"]
    md = read_model_description(str(path))
    unzipdir = unzipped["MRBDHalfCar"]
    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="jacobian",
    )
    fmu.instantiate(callbacks=fmi_logging.callbacks())
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu.setInteger([vr["control.mode"]], [2])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    states = [d.variable.derivative for d in md.derivatives]
    derivatives = [d.variable for d in md.derivatives]
    nx = len(states)
    rng = np.random.default_rng(3)
    x = 1e-3 * rng.standard_normal(nx)
    x[[i for i, s in enumerate(states) if s.name.startswith("control.")]] = 0.5
    fmu.setTime(0.7)
    fmu.setContinuousStates((C.c_double * nx)(*x), nx)
    seed = rng.standard_normal(nx)
    unknown = (C.c_uint * nx)(*[d.valueReference for d in derivatives])
    known = (C.c_uint * nx)(*[s.valueReference for s in states])
    exact = (C.c_double * nx)()
    fmu.fmi2GetDirectionalDerivative(fmu.component, unknown, nx, known, nx, (C.c_double * nx)(*seed), exact)

    def rhs(x):
        fmu.setContinuousStates((C.c_double * nx)(*x), nx)
        dx = (C.c_double * nx)()
        fmu.getDerivatives(dx, nx)
        return np.array(dx)

    h = 1e-8
    numeric = (rhs(x + h * seed) - rhs(x - h * seed)) / (2 * h)
    exact = np.array(exact)
    scale = np.max(np.abs(numeric))
    # Measured: 2.0e-10 of the largest entry (the central difference's rounding).
    assert np.max(np.abs(exact - numeric)) < 2e-9 * scale, np.max(np.abs(exact - numeric)) / scale
    fmu.terminate()
    fmu.freeInstance()


def test_the_example_integrates_body_and_pack_as_one_ode_exactly(fmu_path):
    """examples/model_exchange.py: HalfCarBody + MRBDPack under one scipy
    solver equal the monolithic MRBDHalfCar, the rear tyre's time event
    included (0.405 s)."""
    import importlib.util

    # The example is a script, not a module of the package: loaded from its file.
    spec = importlib.util.spec_from_file_location(
        "model_exchange", fmu_path.parents[2] / "examples" / "model_exchange.py"
    )
    model_exchange = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(model_exchange)

    coupled, rhs_calls = model_exchange.run_coupled(2.0, fmu_path.parent)
    monolithic = model_exchange.run_monolithic(1e-3, 2.0, fmu_path.parent, tolerance=1e-10)
    errors = model_exchange.relative_errors(coupled, monolithic)
    # Measured 4.4e-10 of the peak for battery.a and pack.force (20 km/h, 2 A, 3 s); 10x that.
    assert errors["battery.a"] < 4.4e-9 and errors["pack.force"] < 4.4e-9, errors
    assert rhs_calls > 1000


def test_an_overshooting_host_evaluates_the_model_past_the_stop_time(fmus, unzipped):
    """A host whose solver is given no stop time (Reference-FMUs' fmusim with
    CVODE) steps beyond the experiment's end and interpolates back to it. Here
    the last stretch is integrated to twice the stop time (the rear tyre's
    entry is handled as the time event it is): every fmi2SetTime and
    fmi2GetDerivatives there is OK, the FMU says so once as information, and
    the state interpolated back at the stop time is the Co-Simulation's. At
    twice the stop time the right-hand side is that of an instance without a
    stop time, bit for bit."""
    from scipy.integrate import solve_ivp

    stop = 1.0
    path = fmus["MRBDHalfCar"]
    md = read_model_description(str(path))
    nx = len(md.derivatives)
    states = [d.variable.derivative.name for d in md.derivatives]

    def instance(name, stop_time):
        fmu = FMU2Model(
            guid=md.guid,
            unzipDirectory=unzipped["MRBDHalfCar"],
            modelIdentifier=md.modelExchange.modelIdentifier,
            instanceName=name,
        )
        fmu.instantiate(callbacks=fmi_logging.callbacks())
        fmu.setDebugLogging(True, ["logEvents"])
        fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return fmu

    def event_iteration(fmu):
        while True:
            needed, _, _, _, defined, next_time = fmu.newDiscreteStates()
            if not needed:
                break
        fmu.enterContinuousTimeMode()
        return next_time if defined else None

    def rhs_of(fmu):
        def rhs(t, x):
            fmu.setTime(t)  # fmpy raises unless fmi2OK
            fmu.setContinuousStates((C.c_double * nx)(*x), nx)
            dx = (C.c_double * nx)()
            fmu.getDerivatives(dx, nx)
            rhs.latest = max(rhs.latest, t)
            rhs.calls_past_stop += t > stop
            return np.array(dx)

        rhs.latest, rhs.calls_past_stop = 0.0, 0
        return rhs

    host = instance("overshoot", stop)
    rhs = rhs_of(host)
    next_event = event_iteration(host)
    x0 = (C.c_double * nx)()
    host.getContinuousStates(x0, nx)
    t, x = 0.0, np.array(x0)
    atol = 1e-12 * np.ones(nx)
    while True:
        last = next_event is None or next_event >= stop
        t_end = 2 * stop if last else next_event
        solution = solve_ivp(rhs, (t, t_end), x, method="DOP853", rtol=1e-11, atol=atol, dense_output=True)
        assert solution.success, solution.message
        if last:
            at_stop = solution.sol(stop)
            break
        t, x = t_end, solution.y[:, -1]
        rhs(t, x)
        host.enterEventMode()
        next_event = event_iteration(host)
    assert rhs.latest == 2 * stop

    told = [m for m in fmi_logging.MESSAGES if m[0] == "overshoot" and "past the stop time" in m[3]]
    assert len(told) == 1 and told[0][1:3] == (0, "logEvents"), told  # fmi2OK, once

    cs = simulate_fmu(
        str(path),
        stop_time=stop,
        output_interval=1e-3,
        output=states,
        start_values={"solver.tolerance": CS_TOLERANCE},
    )
    # Each state's error over its peak (a state that stays 0, such as a passive controller's, absolutely).
    errors = {
        name: abs(at_stop[k] - cs[name][-1]) / (np.max(np.abs(cs[name])) or 1.0)
        for k, name in enumerate(states)
    }
    worst = max(errors.values())
    print(
        f"\nstate at the stop time, overshooting host vs Co-Simulation: {worst:.2e} of the peak "
        f"({max(errors, key=errors.get)}); {rhs.calls_past_stop} right-hand sides past the stop time"
    )
    # Measured 4.3e-11 of the peak (wheel.rear.v; DOP853 at rtol 1e-11 against the CS integrator), with
    # 4815 right-hand sides past the stop time; 10x that.
    assert worst < 4.3e-10, errors
    assert rhs.calls_past_stop > 100

    # Twice the stop time: OK, finite, and the model as without a stop time (past
    # every time event, both see the road after them).
    free = instance("no-stop-time", None)
    event_iteration(free)
    x = solution.y[:, -1]
    there, reference = rhs(2 * stop, x), rhs_of(free)(2 * stop, x)
    assert np.all(np.isfinite(there)) and np.array_equal(there, reference)
    for fmu in (host, free):
        fmu.terminate()
        fmu.freeInstance()
