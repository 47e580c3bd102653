"""The peer FMU of the benchmark: the independent reference's equations
(mrbd/reference.py, MRE mounts) as a pythonfmu Co-Simulation
FMU, integrated by scipy's DOP853 stepper, which carries its step size
across communication points and interpolates to them with its dense output.

Built at run time by mrbd_validation.bench.pythonfmu_peer into target/bench/peers/;
never committed as an .fmu. Only the MRE mount is modelled (the benchmark's
scenario); parameters `speed`, `current`, `solver.tolerance` (relative; the
absolute tolerance is 1e-3 of it, as in MRBDHalfCar).
"""

import math

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real
from scipy.integrate import DOP853

# Inside the FMU the reference is shipped beside this file in its resources (a
# pythonfmu project file); pythonfmu's builder also imports this file, where the
# installed package provides it. Its equations and outputs are used as they are.
try:
    import reference as ref
except ImportError:
    from mrbd import reference as ref

OUTPUTS = ref.OUTPUT_KEYS[1:]  # without "time"


class MRBDHalfCarPy(Fmi2Slave):
    author = "mrbd-fmu benchmark"
    description = "Half-car with MRE battery mounts: the Python reference's equations stepped by scipy DOP853"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.parameters = {"speed": 20 / 3.6, "current": 2.0, "solver.tolerance": 1e-10}
        for name in self.parameters:
            self.register_variable(
                Real(
                    name,
                    causality=Fmi2Causality.parameter,
                    variability=Fmi2Variability.fixed,
                    getter=lambda n=name: self.parameters[n],
                    setter=lambda v, n=name: self.parameters.__setitem__(n, float(v)),
                )
            )
        self.values = dict.fromkeys(OUTPUTS, 0.0)
        for name in OUTPUTS:
            self.register_variable(
                Real(
                    name,
                    causality=Fmi2Causality.output,
                    variability=Fmi2Variability.continuous,
                    getter=lambda n=name: self.values[n],
                )
            )
        self.stop_time = math.inf
        self.solver = None

    def setup_experiment(self, start_time, stop_time, tolerance):
        # Like MRBDHalfCar, the importer's tolerance is ignored; the run starts at 0.
        if stop_time is not None:
            self.stop_time = stop_time

    def exit_initialization_mode(self):
        p = self.parameters
        self.setup = ref._make_setup(
            p["speed"], "mre", n_pad=2, amplitude=0.035, wavelength=2.0, vehicle=None
        )
        mre = ref.mre_params("optimized", p["current"])
        self.segments = [{"rear_on": on, "current": p["current"], "mre": mre} for on in (False, True)]
        self.t_entry = self.setup.wheelbase / self.setup.speed if self.setup.speed > 0 else math.inf
        self._start(0.0, np.zeros(13), rear_on=False)
        self._publish(0.0, self.solver.y)

    def _start(self, t, y, rear_on):
        """A new stepper for one road segment (the rear road input kinks between them)."""
        rtol = self.parameters["solver.tolerance"]
        t_bound = self.stop_time if rear_on else min(self.t_entry, self.stop_time)
        rhs = ref._rhs_factory(self.setup, self.segments[rear_on], audit=False)
        self.rear_on = rear_on
        self.solver = DOP853(rhs, t, y, t_bound, rtol=rtol, atol=rtol * 1e-3)

    def _publish(self, t, y):
        seg = self.segments[t >= self.t_entry]
        yl = list(y)  # plain floats: _evaluate is fastest on them
        ev = ref._evaluate(t, yl, self.setup, seg, math)
        self.values = ref._output_values(self.setup, yl, ev, seg)

    def do_step(self, current_time, step_size):
        t_end = current_time + step_size
        solver = self.solver
        while solver.t < t_end:
            if solver.status == "finished":
                if self.rear_on:
                    return False  # past the stop time
                self._start(solver.t, solver.y, rear_on=True)
                solver = self.solver
                continue
            if solver.step() is not None:
                return False  # the stepper failed
        y = solver.y if solver.t == t_end else solver.dense_output()(t_end)
        self._publish(t_end, y)
        return True
