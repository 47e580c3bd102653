"""One case as a simulation of the FMU, and what a Dask worker needs to run it.

simulate_case() is the same function in a serial run and on a Dask worker,
which is why both give the same rows bit for bit (on the same machine). A case
runs through the FMU's FMI 2.0 C interface either by the compiled stepping loop
(mrbd.stepper, the default) or by fmpy.simulate_fmu (runner "fmpy", the way
before it, kept as the reference the tests and the benchmark compare with);
both give the same rows bit for bit.

Each FMU instance is created by us (fmpy.fmi2.FMU2Slave with the project's one
long-lived callback struct from fmi_logging, never simulate_fmu(logger=...):
fmpy's logger proxy is process-global) and named after its case id, so the
messages it logs are picked out of the process-wide stream by instance name,
also when a worker runs several cases at once in threads.

The .fmu reaches the workers through FmuPlugin, a Dask worker plugin that
carries the file's bytes: Dask sends it once to every worker (also to workers
that join later), and each worker extracts it once into a temporary directory
that is removed when the worker closes.
"""

import hashlib
import json
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from mrbd import stepper

from . import metrics as metrics_mod

try:
    from distributed.diagnostics.plugin import WorkerPlugin
except ImportError:  # serial runs do not need Dask
    WorkerPlugin = object

#: FMI status names, by status number.
STATUS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")


def sha256_bytes(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


#: How a case is run: "compiled" (mrbd.stepper: the FMU's C interface stepped by the
#: compiled loop, the default) or "fmpy" (fmpy.simulate_fmu, stepping from Python; the
#: same rows bit for bit, ~10x the CPU).
RUNNERS = ("compiled", "fmpy")


def simulate_case(
    unzipdir,
    model_description,
    case: dict,
    settings: dict,
    worker_name: str = "serial",
    runner: str = "compiled",
) -> dict:
    """Run one case; return its result row (a flat dict).

    case: Case.to_dict(); settings: Study.settings(); runner: one of RUNNERS.
    Never raises for a failing simulation: the row then has status 'failed',
    the FMU's error messages (or the exception) in 'error', and null metrics."""
    from mrbd import fmi_logging

    if runner not in RUNNERS:
        raise ValueError(f"runner {runner!r}: give one of {', '.join(RUNNERS)}")
    instance_name = f"case-{case['case_id']}"
    messages = []

    def sink(entry):
        if entry[0] == instance_name:
            messages.append((entry[1], entry[3]))

    row = {"case_id": case["case_id"], "variant": case["variant"]}
    row.update(case["params"])
    row.update(case["derived"])
    row["start_values"] = json.dumps(case["start_values"], sort_keys=True)
    t0, cpu0 = time.perf_counter(), time.thread_time()
    error = None
    result = None
    fmu_cpu_s = None
    fmi_logging.add_sink(sink)
    try:
        if runner == "compiled":
            result = stepper.for_fmu(unzipdir, model_description).simulate(
                case["start_values"],
                stop_time=settings["stop_time"],
                output_interval=settings["output_interval"],
                outputs=settings["outputs"],
                instance_name=instance_name,
            )
            fmu_cpu_s = result.fmu_cpu_s
        else:
            result = simulate_with_fmpy(
                unzipdir, model_description, case["start_values"], settings, instance_name
            )
        values = metrics_mod.compute(result, settings["metrics"], settings["metrics_from"])
        values.update(metrics_mod.validity_counts(result))
    except Exception as exc:  # noqa: BLE001 - every failure becomes a recorded case
        fmu_errors = [text for status, text in messages if status >= 3]
        error = "; ".join(fmu_errors) if fmu_errors else f"{type(exc).__name__}: {exc}"
        values = {m: None for m in settings["metrics"]}
        values.update(dict.fromkeys(metrics_mod.VALIDITY))
    finally:
        fmi_logging.remove_sink(sink)
        # fmi_logging keeps every message of the process; a long-lived worker
        # would accumulate them over millions of cases. This case's are in `messages`.
        fmi_logging.MESSAGES[:] = [m for m in fmi_logging.MESSAGES if m[0] != instance_name]
    row["status"] = "ok" if error is None else "failed"
    row["error"] = error
    row["fmu_log"] = (
        "\n".join(f"[{STATUS[s] if 0 <= s < len(STATUS) else s}] {text}" for s, text in messages) or None
    )
    row.update(values)
    if settings["keep"]:
        row.update(_kept_series(result if error is None else None, settings))
    row["run_worker"] = worker_name
    row["run_wall_s"] = time.perf_counter() - t0
    row["run_cpu_s"] = time.thread_time() - cpu0
    row["run_fmu_cpu_s"] = fmu_cpu_s
    return row


def simulate_with_fmpy(unzipdir, model_description, start_values, settings, instance_name):
    """One case the way mrbd-sweep ran it before the compiled loop: fmpy.simulate_fmu
    on an instance of our own (the one shared logger, see mrbd.fmi_logging)."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    from mrbd import fmi_logging

    instance = FMU2Slave(
        guid=model_description.guid,
        unzipDirectory=str(unzipdir),
        modelIdentifier=model_description.coSimulation.modelIdentifier,
        instanceName=instance_name,
    )
    try:
        instance.instantiate(callbacks=fmi_logging.callbacks())
    except Exception:
        instance.freeLibrary()
        raise
    counts = [
        v.name
        for v in model_description.modelVariables
        if v.name in metrics_mod.VALIDITY and v.type == "Integer"
    ]
    try:
        return fmpy.simulate_fmu(
            str(unzipdir),
            start_time=0.0,
            stop_time=settings["stop_time"],
            output_interval=settings["output_interval"],
            start_values=dict(start_values),
            output=list(settings["outputs"]) + counts,
            model_description=model_description,
            fmu_instance=instance,
        )
    finally:
        instance.freeInstance()


def _kept_series(result, settings) -> dict:
    """The kept outputs as lists, sampled every keep_interval (a multiple of
    the output interval, rounded to the nearest)."""
    names = ["time"] + list(settings["keep"])
    if result is None:
        return {f"ts:{n}": None for n in names}
    every = 1
    if settings["keep_interval"]:
        every = max(1, int(round(settings["keep_interval"] / settings["output_interval"])))
    return {f"ts:{n}": np.asarray(result[n], dtype=float)[::every].tolist() for n in names}


def failed_row(case: dict, settings: dict, message: str) -> dict:
    """The row of a case that could not run at all (e.g. its worker died)."""
    row = {"case_id": case["case_id"], "variant": case["variant"]}
    row.update(case["params"])
    row.update(case["derived"])
    row["start_values"] = json.dumps(case["start_values"], sort_keys=True)
    row.update({"status": "failed", "error": message, "fmu_log": None})
    row.update({m: None for m in settings["metrics"]})
    row.update(dict.fromkeys(metrics_mod.VALIDITY))
    if settings["keep"]:
        row.update(_kept_series(None, settings))
    row.update({"run_worker": None, "run_wall_s": None, "run_cpu_s": None, "run_fmu_cpu_s": None})
    return row


class FmuPlugin(WorkerPlugin):
    """Worker plugin carrying the .fmu: extracted once per worker.

    The plugin's name includes the FMU's SHA-256, so registering the same FMU
    again is a no-op (idempotent) and two different FMUs can coexist."""

    idempotent = True

    def __init__(self, fmu_bytes: bytes):
        self.fmu_bytes = fmu_bytes
        self.sha256 = sha256_bytes(fmu_bytes)
        self.name = plugin_name(self.sha256)
        self.tmpdir = None
        self.unzipdir = None
        self.model_description = None

    def setup(self, worker=None):
        import fmpy

        base = getattr(worker, "local_directory", None)
        self.tmpdir = tempfile.mkdtemp(prefix="mrbd_sweep_fmu_", dir=base)
        fmu = Path(self.tmpdir) / "model.fmu"
        fmu.write_bytes(self.fmu_bytes)
        if sha256_bytes(fmu.read_bytes()) != self.sha256:
            raise RuntimeError("the .fmu arrived corrupted on this worker")
        self.unzipdir = fmpy.extract(str(fmu), unzipdir=str(Path(self.tmpdir) / "fmu"))
        self.model_description = fmpy.read_model_description(str(fmu))
        self.fmu_bytes = None  # the extracted copy is all this worker needs
        # Load what the first case would otherwise load on the clock: the FMU's
        # library, the compiled loop (if installed) and scipy.signal for the metrics.
        from mrbd import signal_analysis  # noqa: F401

        try:
            stepper.for_fmu(self.unzipdir, self.model_description)
        except stepper.StepperUnavailable:
            pass  # a compiled case then fails with the reason; --runner fmpy still works

    def teardown(self, worker=None):
        if self.unzipdir:
            stepper.forget(self.unzipdir)
        if self.tmpdir:
            shutil.rmtree(self.tmpdir, ignore_errors=True)
            self.tmpdir = None


def plugin_name(sha256: str) -> str:
    return f"mrbd-sweep-fmu-{sha256[:16]}"


def run_cases_task(cases: list, settings: dict, plugin: str, runner: str = "compiled") -> list:
    """The Dask task: a few cases, one after the other, on this worker's
    extracted copy of the FMU; their rows in the same order."""
    from distributed import get_worker

    w = get_worker()
    p = w.plugins.get(plugin)
    if p is None or p.unzipdir is None:
        raise RuntimeError(f"worker {w.address} has no FMU plugin {plugin!r}")
    return [
        simulate_case(p.unzipdir, p.model_description, case, settings, worker_name=w.address, runner=runner)
        for case in cases
    ]
