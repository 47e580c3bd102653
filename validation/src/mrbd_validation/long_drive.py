"""Long drives through the packaged FMU (fmpy): the semi-active controller's
estimates, the battery acceleration and the CPU cost per 100 s window, against
the passive and bolted cars (docs/controller.md, "Long drives").

    r = long_drive.drive(fmu_path, {"control.mode": 2}, stop_time=1200.0)
    r.windows  # one dict per 100 s window: rms_a, peak_a, cpu_s, and the estimates at its end

The run is one fmpy FMU2Slave stepped by 10 ms communication steps from Python,
so the CPU of each window (thread time, FMU and the Python loop together) can be
read off as the drive goes on; the Python part is the same in every window.
"""

import time
from dataclasses import dataclass, field

import numpy as np

from mrbd import fmi_logging

STOP_TIME = 1200.0  # s
WINDOW = 100.0  # s
STEP = 0.01  # s: the communication (output) interval
SINE_KMH = 20.0  # the default road: the paper's sine at the default speed
ISO_KMH, ISO_CLASS, ISO_SEED = 60.0, "C", 1  # as the report's road section

ROADS = {
    "sine 20 km/h": {"speed": SINE_KMH / 3.6},
    f"ISO class {ISO_CLASS} {ISO_KMH:g} km/h": {
        "speed": ISO_KMH / 3.6,
        "road.profile": 2,
        "road.iso.class": "ABCDEFGH".index(ISO_CLASS) + 1,
        "road.iso.seed": ISO_SEED,
    },
}
PAPER, LEAKAGE = 1, 2  # control.adaptation
CONFIGS = {
    "bolted": {"mount": 1},
    "MRE 0 A": {"mount": 2, "current": 0.0},
    "MRE 1 A": {"mount": 2, "current": 1.0},
    "MRE 2 A": {"mount": 2, "current": 2.0},
    "semi-active, paper's law": {"mount": 2, "control.mode": 2, "control.adaptation": PAPER},
    "semi-active, leakage": {"mount": 2, "control.mode": 2, "control.adaptation": LEAKAGE},
}
ESTIMATES = ("control.rhoHat", "control.gHat[1]", "control.gHat[2]", "control.gHat[3]", "control.gHat[4]")


@dataclass
class Drive:
    """One long drive: the samples (every STEP) and the per-window figures."""

    time: np.ndarray
    acceleration: np.ndarray
    estimates: dict
    windows: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


def drive(fmu_path, start_values, stop_time=STOP_TIME, window=WINDOW, step=STEP, instance_name="long-drive"):
    """Steps the Co-Simulation FMU from 0 to stop_time by `step` and returns a Drive."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    from fmpy.simulation import apply_start_values, settable_in_initialization_mode, settable_in_instantiated

    md = read_model_description(str(fmu_path))
    unzipdir = extract(str(fmu_path))
    variables = {v.name: v for v in md.modelVariables}
    names = ["battery.a", *ESTIMATES]
    vrs = [variables[n].valueReference for n in names]
    n_steps = int(round(stop_time / step))
    per_window = int(round(window / step))
    samples = np.empty((n_steps + 1, len(names)))
    warnings = []

    def sink(entry):
        instance, status, _category, text = entry
        if instance == instance_name and status == 1:
            warnings.append(text)

    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=instance_name,
    )
    fmi_logging.add_sink(sink)
    windows = []
    try:
        slave.instantiate(callbacks=fmi_logging.callbacks())
        experiment = md.defaultExperiment
        tolerance = float(experiment.tolerance) if experiment and experiment.tolerance else None
        slave.setupExperiment(tolerance=tolerance, startTime=0.0, stopTime=stop_time)
        rest = apply_start_values(slave, md, dict(start_values), settable=settable_in_instantiated)
        slave.enterInitializationMode()
        rest = apply_start_values(slave, md, rest, settable=settable_in_initialization_mode)
        slave.exitInitializationMode()
        if rest:
            raise ValueError("start values not set: " + ", ".join(rest))
        samples[0] = slave.getReal(vrs)
        cpu0 = time.thread_time()
        for n in range(n_steps):
            slave.doStep(currentCommunicationPoint=n * step, communicationStepSize=step)
            samples[n + 1] = slave.getReal(vrs)
            if (n + 1) % per_window == 0 or n + 1 == n_steps:
                cpu = time.thread_time()
                windows.append({"cpu_s": cpu - cpu0})
                cpu0 = cpu
        slave.terminate()
    finally:
        fmi_logging.remove_sink(sink)
        slave.freeInstance()
    t = np.arange(n_steps + 1) * step
    a = samples[:, 0]
    for k, w in enumerate(windows):
        lo, hi = k * per_window + 1, min((k + 1) * per_window, n_steps) + 1
        w.update(
            start=(lo - 1) * step,
            end=(hi - 1) * step,
            rms_a=float(np.sqrt(np.mean(a[lo:hi] ** 2))),
            peak_a=float(np.max(np.abs(a[lo:hi]))),
            **{name: float(samples[hi - 1, j + 1]) for j, name in enumerate(ESTIMATES)},
        )
    estimates = {name: samples[:, j + 1] for j, name in enumerate(ESTIMATES)}
    return Drive(t, a, estimates, windows, warnings)


def run_all(fmu_path, stop_time=STOP_TIME, log=print):
    """Every configuration on both roads: {(road, config): Drive}, one progress line per run."""
    out = {}
    for road_name, road_values in ROADS.items():
        for name, config in CONFIGS.items():
            t0 = time.perf_counter()
            d = drive(fmu_path, {**road_values, **config}, stop_time=stop_time)
            out[(road_name, name)] = d
            w = d.windows
            log(
                f"  long drive {road_name}, {name}: {stop_time:g} s in {time.perf_counter() - t0:.1f} s; "
                f"RMS a first/last window {w[0]['rms_a']:.3f}/{w[-1]['rms_a']:.3f} m/s2, "
                f"CPU first/last window {w[0]['cpu_s']:.2f}/{w[-1]['cpu_s']:.2f} s"
            )
    return out
