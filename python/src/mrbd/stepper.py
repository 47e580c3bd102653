"""The compiled stepping loop: a Co-Simulation run of the packaged FMU in one call.

fmpy's simulate_fmu steps an FMU from Python, one fmi2DoStep and one
fmi2GetReal per communication point; at 20 000 points a run spends ~90 % of
its CPU in the interpreter and ctypes, not in the FMU. Here everything around
the loop is done as simulate_fmu does it, through fmpy's FMU2Slave (the
instance, setupExperiment with the DefaultExperiment's tolerance, the start
values before and during initialisation by fmpy's own apply_start_values,
terminate), but the loop runs in compiled code: the library mrbd/_stepper
(python/stepper/, Rust, no dependencies) takes the FMU's own fmi2DoStep and
fmi2GetReal, the instance, the communication points and an output buffer. So a
run still goes through the packaged .fmu's FMI 2.0 C interface, call for call
as simulate_fmu makes them (same points, same step sizes, same order), and
its outputs are simulate_fmu's bit for bit.

Value references and the number of outputs come from the model description
(never hard-coded). Only Real outputs can be recorded.

    stepper = CosimStepper(unzipdir, model_description)
    run = stepper.simulate({"speed": 20 / 3.6, "mount": 2, "current": 1.0}, stop_time=20.0,
                           output_interval=1e-3, outputs=["battery.a", "battery.z"])
    run["battery.a"], run["time"], run.fmu_cpu_s

The loop releases the GIL (ctypes does, for the length of the call); the FMU's
log messages reach Python through mrbd.fmi_logging's callback as before.
"""

import ctypes
import functools
import importlib.util
import math
import threading
import time

import numpy as np

from mrbd import fmi_logging

#: The C interface version this module speaks (mrbd-stepper's ABI_VERSION).
ABI_VERSION = 1
FAILED_CALL = {1: "fmi2DoStep", 2: "fmi2GetReal", -1: "mrbd_stepper_run (bad arguments)"}


class StepperUnavailable(RuntimeError):
    """The compiled part (mrbd/_stepper.*) is not installed or does not fit."""


class _RunOutcome(ctypes.Structure):
    _fields_ = [("rows", ctypes.c_size_t), ("status", ctypes.c_int), ("failed_call", ctypes.c_int)]


@functools.lru_cache(maxsize=1)
def library():
    """The compiled stepping loop, loaded once per process."""
    spec = importlib.util.find_spec("mrbd._stepper")
    if spec is None or not spec.origin:
        raise StepperUnavailable(
            "mrbd's compiled stepping loop (mrbd/_stepper) is not installed: install the mrbd "
            "wheel, or the package from a checkout with `pip install -e python/` (needs cargo); "
            "mrbd-sweep --runner fmpy runs without it"
        )
    lib = ctypes.CDLL(spec.origin)
    lib.mrbd_stepper_abi_version.restype = ctypes.c_uint
    lib.mrbd_stepper_abi_version.argtypes = []
    found = lib.mrbd_stepper_abi_version()
    if found != ABI_VERSION:
        raise StepperUnavailable(
            f"{spec.origin} speaks stepper ABI {found}, this module {ABI_VERSION}: reinstall the mrbd package"
        )
    lib.mrbd_stepper_run.restype = ctypes.c_int
    lib.mrbd_stepper_run.argtypes = [
        ctypes.c_void_p,
        ctypes.c_void_p,
        ctypes.c_void_p,  # do_step, get_real, component
        ctypes.c_void_p,
        ctypes.c_size_t,  # times, n_times
        ctypes.c_void_p,
        ctypes.c_size_t,  # vrs, n_vr
        ctypes.c_void_p,
        ctypes.POINTER(_RunOutcome),
    ]  # values, outcome
    return lib


@functools.lru_cache(maxsize=64)
def communication_points(
    start_time: float, stop_time: float, interval: float, variable_step: bool
) -> np.ndarray:
    """The points fmpy's simulate_fmu steps a Co-Simulation FMU through (no
    inputs): start + n·interval while it does not pass the stop time (to
    math.isclose), then the stop time itself if the FMU can take a shorter
    last step. Read-only (shared between runs)."""
    # Every point well below the stop time is in, so the loop starts two short of it
    # (unless the interval is so fine that math.isclose could take an earlier point).
    n = 0
    if interval > 1e-6 * abs(stop_time):
        n = max(0, int((stop_time - start_time) / interval) - 2)
    while True:
        nxt = start_time + (n + 1) * interval
        if nxt > stop_time and not math.isclose(nxt, stop_time):
            break
        n += 1
        if nxt > stop_time or math.isclose(nxt, stop_time):
            break
    points = start_time + np.arange(n + 1, dtype=np.float64) * interval
    last = float(points[-1])
    if variable_step and not (last > stop_time or math.isclose(last, stop_time)):
        points = np.append(points, stop_time)
    points.setflags(write=False)
    return points


class Run(dict):
    """The recorded outputs by name (and "time"), plus what the run cost."""

    def __init__(self, columns, fmu_cpu_s, validity=None):
        super().__init__(columns)
        #: CPU time of this thread inside the compiled loop, i.e. in the FMU's
        #: fmi2DoStep and fmi2GetReal (s).
        self.fmu_cpu_s = fmu_cpu_s
        #: The FMU's validity.* counts at the end of the run (Integer outputs), by name.
        self.validity = dict(validity or {})


class CosimStepper:
    """One extracted FMU, run case after case. Thread-safe: each thread keeps
    its own fmpy FMU2Slave (the FMU's library stays loaded for the process)."""

    def __init__(self, unzipdir, model_description):
        self.unzipdir = str(unzipdir)
        self.md = model_description
        if model_description.coSimulation is None:
            raise ValueError(f"{unzipdir}: the FMU has no Co-Simulation interface")
        self.variables = {v.name: v for v in model_description.modelVariables}
        #: The validity monitors' episode counts the FMU has (Integer outputs validity.*).
        self.validity = [
            v
            for v in model_description.modelVariables
            if v.name.startswith("validity.") and v.type == "Integer"
        ]
        self.variable_step = bool(model_description.coSimulation.canHandleVariableCommunicationStepSize)
        experiment = model_description.defaultExperiment
        self.tolerance = (
            float(experiment.tolerance)
            if experiment is not None and experiment.tolerance is not None
            else None
        )
        self._local = threading.local()
        self._slaves = []  # every thread's FMU2Slave, for close()
        self._slaves_lock = threading.Lock()
        self._lib = library()

    def _slave(self):
        from fmpy.fmi2 import FMU2Slave

        slave = getattr(self._local, "slave", None)
        if slave is None:
            slave = FMU2Slave(
                guid=self.md.guid,
                unzipDirectory=self.unzipdir,
                modelIdentifier=self.md.coSimulation.modelIdentifier,
                instanceName="mrbd-stepper",
            )
            self._local.slave = slave
            with self._slaves_lock:
                self._slaves.append(slave)
            self._local.do_step = ctypes.cast(slave.dll.fmi2DoStep, ctypes.c_void_p).value
            self._local.get_real = ctypes.cast(slave.dll.fmi2GetReal, ctypes.c_void_p).value
        return slave

    def close(self):
        """Unload the FMU's library for every thread's FMU2Slave (no run may be going on)."""
        with self._slaves_lock:
            slaves, self._slaves = self._slaves, []
        for slave in slaves:
            slave.freeLibrary()
        self._local = threading.local()

    def value_references(self, outputs) -> np.ndarray:
        vrs = []
        for name in outputs:
            v = self.variables.get(name)
            if v is None:
                raise ValueError(f"{name!r} is not a variable of {self.md.modelName}")
            if v.type != "Real":
                raise ValueError(f"{name!r} is of type {v.type}; the stepper records Real variables only")
            vrs.append(v.valueReference)
        return np.array(vrs, dtype=np.uint32)

    def simulate(
        self,
        start_values: dict,
        stop_time: float,
        output_interval: float,
        outputs,
        instance_name: str = "mrbd-stepper",
        start_time: float = 0.0,
    ) -> Run:
        """One run from start_time to stop_time, outputs recorded at every
        communication point (the first included), as fmpy.simulate_fmu(...,
        start_values=..., output=outputs, output_interval=...) would.

        Raises fmpy's FMICallException (with the FMU's status) when an FMI call
        fails, and Exception for start values that cannot be set, as simulate_fmu does."""
        from fmpy.fmi1 import FMICallException
        from fmpy.simulation import (
            apply_start_values,
            settable_in_initialization_mode,
            settable_in_instantiated,
        )

        outputs = list(outputs)
        vrs = self.value_references(outputs)
        times = communication_points(
            float(start_time), float(stop_time), float(output_interval), self.variable_step
        )
        # Column-major (one contiguous series per output), as the loop writes it.
        values = np.empty((len(outputs), times.size), dtype=np.float64)
        slave = self._slave()
        slave.instanceName = instance_name
        slave.instantiate(callbacks=fmi_logging.callbacks())
        try:
            slave.setupExperiment(
                tolerance=self.tolerance, startTime=float(start_time), stopTime=float(stop_time)
            )
            rest = apply_start_values(slave, self.md, dict(start_values), settable=settable_in_instantiated)
            slave.enterInitializationMode()
            rest = apply_start_values(slave, self.md, rest, settable=settable_in_initialization_mode)
            slave.exitInitializationMode()
            if rest:
                raise Exception(
                    "The start values for the following variables could not be set: " + ", ".join(rest)
                )
            outcome = _RunOutcome()
            cpu0 = time.thread_time()
            rc = self._lib.mrbd_stepper_run(
                self._local.do_step,
                self._local.get_real,
                slave.component,
                times.ctypes.data,
                times.size,
                vrs.ctypes.data,
                vrs.size,
                values.ctypes.data,
                ctypes.byref(outcome),
            )
            fmu_cpu_s = time.thread_time() - cpu0
            if rc != 0 or outcome.failed_call:
                # Any status above fmi2Warning ends the run as an error, fmi2Discard
                # included (simulate_fmu would stop early if the FMU also reported
                # fmi2Terminated; MRBDHalfCar never discards a step).
                raise FMICallException(
                    function=FAILED_CALL.get(outcome.failed_call, "?"), status=outcome.status
                )
            counts = slave.getInteger([v.valueReference for v in self.validity]) if self.validity else []
            validity = {v.name: int(n) for v, n in zip(self.validity, counts)}
            slave.terminate()
        finally:
            slave.fmi2FreeInstance(slave.component)
        columns = {"time": times}
        for j, name in enumerate(outputs):
            columns[name] = values[j]
        return Run(columns, fmu_cpu_s, validity)


_STEPPERS = {}
_STEPPERS_LOCK = threading.Lock()


def for_fmu(unzipdir, model_description) -> CosimStepper:
    """The process's CosimStepper of an extracted FMU (one per folder, until forget())."""
    key = str(unzipdir)
    with _STEPPERS_LOCK:
        s = _STEPPERS.get(key)
        if s is None or s.md.guid != model_description.guid:
            if s is not None:
                s.close()
            s = _STEPPERS[key] = CosimStepper(unzipdir, model_description)
        return s


def forget(unzipdir):
    """Close and drop the CosimStepper of a folder (before the folder is deleted)."""
    with _STEPPERS_LOCK:
        s = _STEPPERS.pop(str(unzipdir), None)
    if s is not None:
        s.close()
