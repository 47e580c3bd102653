"""Steps an FMU with fmpy's FMU2Slave the way an importer's loop does:
fmi2DoStep, then fmi2GetReal of every Real output, every communication step.

Returns the outputs and three timings of the run:
- in_fmu_s: wall time inside the fmi2DoStep calls only, timed around the
  ctypes call itself (so fmpy's Python wrapper is outside, the ctypes call
  overhead of about a microsecond inside);
- end_to_end_cpu_s / end_to_end_wall_s: process CPU and wall time from
  fmi2Instantiate to fmi2FreeInstance, getters and the Python loop included.
Wall time for the in-FMU part because pythonfmu runs the model on a worker
thread of its own, which the calling thread's CPU clock would not see.
"""

import time
from dataclasses import dataclass

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

import fmi_logging


@dataclass
class Run:
    names: list
    values: np.ndarray  # (steps + 1) x outputs, the first row after initialisation
    in_fmu_s: float
    end_to_end_cpu_s: float
    end_to_end_wall_s: float


class SteppableFmu:
    """An .fmu extracted once, ready for any number of runs."""

    def __init__(self, path, unzip_dir):
        self.path = str(path)
        self.description = read_model_description(self.path)
        self.unzip_dir = extract(self.path, unzipdir=str(unzip_dir))
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.outputs = [v for v in self.description.modelVariables
                        if v.causality == "output" and v.type == "Real"]

    def has(self, name):
        return name in self.variables

    def run(self, start_values, stop_time=20.0, step=1e-3, name="bench"):
        n = int(round(stop_time / step))
        refs = [v.valueReference for v in self.outputs]
        values = np.empty((n + 1, len(refs)))
        cpu0, wall0 = time.process_time(), time.perf_counter()
        fmu = FMU2Slave(guid=self.description.guid, unzipDirectory=self.unzip_dir,
                        modelIdentifier=self.description.coSimulation.modelIdentifier,
                        instanceName=name)
        fmu.instantiate(callbacks=fmi_logging.callbacks())
        fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        for key, value in start_values.items():
            v = self.variables[key]
            if v.type == "Real":
                fmu.setReal([v.valueReference], [float(value)])
            else:
                fmu.setInteger([v.valueReference], [int(value)])
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        values[0] = fmu.getReal(refs)
        do_step = fmu.dll.fmi2DoStep  # the ctypes function, argtypes set by fmpy
        component = fmu.component
        clock = time.perf_counter_ns
        in_fmu_ns = 0
        for k in range(n):
            before = clock()
            status = do_step(component, k * step, step, 1)
            in_fmu_ns += clock() - before
            if status != 0:
                raise RuntimeError(f"{self.path}: fmi2DoStep at t = {k * step} s returned {status}: "
                                   f"{fmi_logging.messages_of(name)[-3:]}")
            values[k + 1] = fmu.getReal(refs)
        fmu.terminate()
        fmu.freeInstance()
        return Run(names=[v.name for v in self.outputs], values=values, in_fmu_s=in_fmu_ns * 1e-9,
                   end_to_end_cpu_s=time.process_time() - cpu0,
                   end_to_end_wall_s=time.perf_counter() - wall0)

    def output(self, run, name):
        return run.values[:, run.names.index(name)]


