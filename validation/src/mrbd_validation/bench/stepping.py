"""Steps an FMU with fmpy's FMU2Slave the way an importer's loop does:
fmi2DoStep, then fmi2GetReal of every Real output, every communication step.

Returns the outputs and these timings of the run:
- in_fmu_cpu_s / in_fmu_wall_s: time inside the fmi2DoStep calls only,
  clocked around the ctypes call itself (fmpy's Python wrapper is outside,
  the ctypes call's own overhead inside). CPU time is the
  process's, because pythonfmu runs the model on a worker thread of its own;
  the cost of reading the clock twice is measured and taken off. Wall time
  also counts waiting: pythonfmu's hand-over to its thread, other processes;
- end_to_end_cpu_s / end_to_end_wall_s: process CPU (without the clock
  readings) and wall time from fmi2Instantiate to fmi2FreeInstance, getters
  and the Python loop included.
"""

import time
from dataclasses import dataclass

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from mrbd import fmi_logging


@dataclass
class Run:
    names: list
    values: np.ndarray  # (steps + 1) x outputs, the first row after initialisation
    in_fmu_cpu_s: float
    in_fmu_wall_s: float
    end_to_end_cpu_s: float
    end_to_end_wall_s: float


def _clock_pair_ns(samples=20000):
    """CPU time that the two clock pairs around one call cost by themselves [ns]."""
    cpu, wall = time.process_time_ns, time.perf_counter_ns
    start = cpu()
    for _ in range(samples):
        c, w = cpu(), wall()
        wall() - w
        cpu() - c
    return (cpu() - start) / samples


class SteppableFmu:
    """An .fmu extracted once, ready for any number of runs."""

    def __init__(self, path, unzip_dir):
        self.path = str(path)
        self.description = read_model_description(self.path)
        self.unzip_dir = extract(self.path, unzipdir=str(unzip_dir))
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.outputs = [
            v for v in self.description.modelVariables if v.causality == "output" and v.type == "Real"
        ]

    def has(self, name):
        return name in self.variables

    def run(self, start_values, stop_time=20.0, step=1e-3, name="bench"):
        n = int(round(stop_time / step))
        refs = [v.valueReference for v in self.outputs]
        values = np.empty((n + 1, len(refs)))
        cpu0, wall0 = time.process_time(), time.perf_counter()
        fmu = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=name,
        )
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
        cpu, wall = time.process_time_ns, time.perf_counter_ns
        in_cpu = in_wall = 0
        for k in range(n):
            c, w = cpu(), wall()
            status = do_step(component, k * step, step, 1)
            in_wall += wall() - w
            in_cpu += cpu() - c
            if status != 0:
                raise RuntimeError(
                    f"{self.path}: fmi2DoStep at t = {k * step} s returned {status}: "
                    f"{fmi_logging.messages_of(name)[-3:]}"
                )
            values[k + 1] = fmu.getReal(refs)
        fmu.terminate()
        fmu.freeInstance()
        end_to_end_cpu_s, end_to_end_wall_s = time.process_time() - cpu0, time.perf_counter() - wall0
        clocks_s = n * _clock_pair_ns() * 1e-9
        return Run(
            names=[v.name for v in self.outputs],
            values=values,
            in_fmu_cpu_s=max(in_cpu * 1e-9 - clocks_s, 0.0),
            in_fmu_wall_s=in_wall * 1e-9,
            end_to_end_cpu_s=end_to_end_cpu_s - clocks_s,
            end_to_end_wall_s=end_to_end_wall_s,
        )

    def output(self, run, name):
        return run.values[:, run.names.index(name)]
