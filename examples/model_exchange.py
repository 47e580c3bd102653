#!/usr/bin/env python3
"""Model Exchange of the half-car: HalfCarBody + MRBDPack integrated as one
ODE by one scipy solver, compared with the monolithic MRBDHalfCar.fmu.

Both FMUs are instantiated for Model Exchange. At every right-hand-side call
the solver's state vector is split between them (fmi2SetContinuousStates),
the body's chassis motion (its states: no feedthrough) is set as the pack's
inputs, the pack's force and moment on the chassis (which depend on those
inputs) as the body's, and the two derivative vectors (fmi2GetDerivatives)
are joined: the host's solver integrates the coupled system, with no
communication step and no coupling error beyond its own tolerance. This is
what a system simulator does with a Model Exchange FMU beside its own
vehicle model.

The rear tyre's entry onto the sine is a time event of HalfCarBody (its
nextEventTime): the solver integrates up to it, the FMUs handle it in event
mode, and integration restarts there.

The run (default 20 km/h, 2 A, 20 s, scipy's DOP853 at rtol 1e-10, atol
1e-10 times the states' nominal values) prints the largest difference of
battery.a, chassis.z and pack.force from the monolithic FMU (Co-Simulation at
solver.tolerance 1e-10) as a fraction of its peak, the number of right-hand
sides, and writes a PNG.

Run:    .venv/bin/python examples/model_exchange.py
Build the FMUs first:   bash validation/build_fmu.sh

Importing this module has no side effects; the tests call run_coupled().
"""

import argparse
import ctypes as C
import importlib.util
import tempfile
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = REPO_ROOT / "target" / "fmu"
DEFAULT_OUT = REPO_ROOT / "target" / "model_exchange"

# The Co-Simulation example beside this file (a script, not a module of the package): its
# monolithic reference, plot and error measure are reused here.
_spec = importlib.util.spec_from_file_location(
    "cosimulation", Path(__file__).resolve().parent / "cosimulation.py"
)
_cosimulation = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_cosimulation)
CHASSIS, COMPARED, CURRENT_A, PACK, SPEED_KMH = (
    _cosimulation.CHASSIS,
    _cosimulation.COMPARED,
    _cosimulation.CURRENT_A,
    _cosimulation.PACK,
    _cosimulation.SPEED_KMH,
)
plot, relative_errors, run_monolithic = (
    _cosimulation.plot,
    _cosimulation.relative_errors,
    _cosimulation.run_monolithic,
)

RTOL = 1e-10


class ModelExchangeFmu:
    """One FMU instance for Model Exchange, driven through fmpy's FMU2Model."""

    def __init__(self, fmu_path, instance_name, tmpdir):
        import fmpy
        from fmpy.fmi2 import FMU2Model

        from mrbd import fmi_logging

        self.name = instance_name
        self.md = fmpy.read_model_description(str(fmu_path))
        unzipdir = fmpy.extract(str(fmu_path), unzipdir=str(Path(tmpdir) / instance_name))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.nx = len(self.md.derivatives)
        self.fmu = FMU2Model(
            guid=self.md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=self.md.modelExchange.modelIdentifier,
            instanceName=instance_name,
        )
        self.fmu.instantiate(callbacks=fmi_logging.callbacks())
        self._x = (C.c_double * self.nx)()
        self._dx = (C.c_double * self.nx)()

    def refs(self, names):
        return [self.vr[n] for n in names]

    def initialize(self, start_values):
        """Initialisation, then the event iteration at the start; returns the
        next time event, or None."""
        self.fmu.setupExperiment(startTime=0.0)
        for name, value in start_values.items():
            if self.types[name] in ("Enumeration", "Integer"):
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        return self.handle_events()

    def handle_events(self):
        """In event mode: iterate the discrete states, back to continuous time."""
        while True:
            needed, terminate, _, _, defined, next_time = self.fmu.newDiscreteStates()
            if terminate:
                raise RuntimeError(f"{self.name} asked to terminate")
            if not needed:
                break
        self.fmu.enterContinuousTimeMode()
        return next_time if defined else None

    def enter_event_mode(self):
        self.fmu.enterEventMode()
        return self.handle_events()

    def states(self):
        self.fmu.getContinuousStates(self._x, self.nx)
        return np.array(self._x)

    def nominals(self):
        nominals = (C.c_double * self.nx)()
        self.fmu.getNominalsOfContinuousStates(nominals, self.nx)
        return np.array(nominals)

    def set_states(self, t, x):
        self.fmu.setTime(t)
        self._x[:] = x
        self.fmu.setContinuousStates(self._x, self.nx)

    def derivatives(self):
        self.fmu.getDerivatives(self._dx, self.nx)
        return np.array(self._dx)

    def get(self, names):
        return np.array(self.fmu.getReal(self.refs(names)))

    def set_inputs(self, names, values):
        self.fmu.setReal(self.refs(names), [float(x) for x in values])

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


class CoupledSystem:
    """HalfCarBody and MRBDPack as one ODE: x = [x_body, x_pack]."""

    def __init__(self, body, pack):
        self.body, self.pack = body, pack
        self.split = body.nx
        self.rhs_calls = 0

    def set(self, t, x):
        """Sets both FMUs to (t, x) and exchanges the coupling variables."""
        self.body.set_states(t, x[: self.split])
        self.pack.set_states(t, x[self.split :])
        self.pack.set_inputs(CHASSIS, self.body.get(CHASSIS))
        self.body.set_inputs(PACK, self.pack.get(PACK))

    def rhs(self, t, x):
        self.rhs_calls += 1
        self.set(t, x)
        return np.concatenate([self.body.derivatives(), self.pack.derivatives()])

    def states(self):
        return np.concatenate([self.body.states(), self.pack.states()])


def run_coupled(
    stop_time, fmu_dir=FMU_DIR, speed_kmh=SPEED_KMH, current=CURRENT_A, output_interval=1e-3, rtol=RTOL
):
    """HalfCarBody + MRBDPack from 0 to stop_time as one ODE.

    Returns {"time": the output grid, name: values} for the chassis outputs,
    chassis.a, pack.force, pack.moment, battery.a and battery.z, and the
    number of right-hand sides."""
    from scipy.integrate import solve_ivp

    times = np.round(np.arange(0.0, stop_time + output_interval / 2, output_interval), 12)
    body_out, pack_out = CHASSIS + ["chassis.a"], PACK + ["battery.a", "battery.z"]
    with tempfile.TemporaryDirectory(prefix="mrbd_me_") as tmp:
        body = ModelExchangeFmu(Path(fmu_dir) / "HalfCarBody.fmu", "HalfCarBody-ME", tmp)
        pack = ModelExchangeFmu(Path(fmu_dir) / "MRBDPack.fmu", "MRBDPack-ME", tmp)
        try:
            events = [body.initialize({"speed": speed_kmh / 3.6}), pack.initialize({"current": current})]
            system = CoupledSystem(body, pack)
            x = system.states()
            atol = rtol * np.concatenate([body.nominals(), pack.nominals()])
            rows, t = [], 0.0

            def record(tk):
                rows.append(np.concatenate([[tk], body.get(body_out), pack.get(pack_out)]))

            while True:
                next_event = min((e for e in events if e is not None), default=None)
                t_end = stop_time if next_event is None else min(next_event, stop_time)
                solution = solve_ivp(
                    system.rhs, (t, t_end), x, method="DOP853", rtol=rtol, atol=atol, dense_output=True
                )
                if not solution.success:
                    raise RuntimeError(f"solve_ivp failed at t = {solution.t[-1]} s: {solution.message}")
                # The segment's start is recorded after the event that began it (the right limit).
                for tk in times[(times >= t) & (times < t_end)]:
                    system.set(tk, solution.sol(tk))
                    record(tk)
                t, x = t_end, solution.y[:, -1]
                system.set(t, x)
                if t >= stop_time:
                    record(t)
                    break
                # The time event: both FMUs at the event time, in event mode.
                events = [body.enter_event_mode(), pack.enter_event_mode()]
                x = system.states()
        finally:
            body.free()
            pack.free()
    data = np.array(rows)
    out = {"time": data[:, 0]}
    out.update({name: data[:, i + 1] for i, name in enumerate(body_out + pack_out)})
    return out, system.rhs_calls


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--stop-time", type=float, default=20.0, help="end of the run [s] (default 20)")
    parser.add_argument(
        "--rtol", type=float, default=RTOL, help=f"solve_ivp's relative tolerance (default {RTOL:g})"
    )
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help=f"folder of the PNG (default {DEFAULT_OUT})"
    )
    parser.add_argument("--fmu-dir", type=Path, default=FMU_DIR, help="folder with the three .fmu files")
    args = parser.parse_args(argv)
    for name in ("HalfCarBody", "MRBDPack", "MRBDHalfCar"):
        if not (args.fmu_dir / f"{name}.fmu").is_file():
            parser.error(f"{args.fmu_dir / name}.fmu is missing: build it with bash validation/build_fmu.sh")
    print(
        f"integrating HalfCarBody + MRBDPack as one ODE over {args.stop_time:g} s (DOP853, rtol "
        f"{args.rtol:g}) ..."
    )
    coupled, rhs_calls = run_coupled(args.stop_time, args.fmu_dir, rtol=args.rtol)
    monolithic = run_monolithic(1e-3, args.stop_time, args.fmu_dir, tolerance=1e-10)
    print(f"{SPEED_KMH:g} km/h, {CURRENT_A:g} A, {args.stop_time:g} s: {rhs_calls} right-hand sides")
    print(
        "largest difference from the monolithic FMU (Co-Simulation, solver.tolerance 1e-10), as a fraction "
        "of its peak:"
    )
    for name, err in relative_errors(coupled, monolithic).items():
        print(f"  {name:12s} {err:.3e}")
    title = (
        f"{SPEED_KMH:g} km/h, {CURRENT_A:g} A: Model Exchange (one DOP853, rtol {args.rtol:g}) vs monolithic"
    )
    png = plot(coupled, monolithic, args.out / f"model_exchange_rtol{args.rtol:g}.png", title)
    print(f"plot: {png}")
    assert set(COMPARED) <= set(coupled)


if __name__ == "__main__":
    main()
