"""Steps the packaged FMU through fmpy's FMU2Slave, call by call, so tests
can change parameters between steps and read the FMU's log messages."""

import numpy as np
from fmpy.fmi2 import FMU2Slave

from mrbd import fmi_logging

ENUM_OR_INT = ("Enumeration", "Integer")


class Driver:
    """One FMU instance, instantiated and ready to be initialised."""

    def __init__(self, unzipdir, model_description, name="instance", logging_on=False):
        self.md = model_description
        self.name = name
        self.variables = {v.name: v for v in model_description.modelVariables}
        self.fmu = FMU2Slave(
            guid=model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=fmi_logging.callbacks(), loggingOn=logging_on)
        self.time = 0.0
        self.freed = False

    def messages(self):
        """Texts this instance has logged so far."""
        return fmi_logging.messages_of(self.name)

    def set(self, **values):
        """Sets variables by name (use a dict for dotted names)."""
        self.set_values(values)

    def set_values(self, values):
        for name, value in values.items():
            v = self.variables[name]
            if v.type in ENUM_OR_INT:
                self.fmu.setInteger([v.valueReference], [int(value)])
            else:
                self.fmu.setReal([v.valueReference], [float(value)])

    def get(self, names):
        vrs = [self.variables[n].valueReference for n in names]
        return np.array(self.fmu.getReal(vrs))

    def initialize(self, start_values=None, start_time=0.0, stop_time=None):
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        self.set_values(start_values or {})
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start_time

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def run(self, stop_time, step, names, start_index=0):
        """Steps with time start + n*step (never accumulated) and records
        `names` at every communication point, the start included."""
        n_steps = int(round((stop_time - self.time) / step))
        t0 = self.time
        rows = [self.get(names)]
        times = [t0]
        for n in range(1, n_steps + 1):
            t = t0 + n * step
            self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=t - self.time)
            self.time = t
            rows.append(self.get(names))
            times.append(t)
        out = {"time": np.array(times)}
        data = np.array(rows)
        for i, name in enumerate(names):
            out[name] = data[:, i]
        return out

    def free(self):
        if not self.freed:
            self.fmu.freeInstance()
            self.freed = True
