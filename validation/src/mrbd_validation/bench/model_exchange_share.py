"""How much of fmpy's Model Exchange run is spent inside the FMU (issue 18; part
(h) of the benchmark table).

The run: the paper's 20 s scenario at 20 km/h, MRE 2 A, as Model Exchange under
fmpy's CVode (its default relative tolerance), battery.a and battery.z recorded
every 1 ms. Its CPU time (the running thread, median of REPEATS) is the whole
run, fmpy and FMU together.

The FMU's part is counted, not timed: a per-call timer costs more than the FMU's
calls themselves (clock_gettime of a thread clock is a system call of about a
microsecond; the FMU's calls take 0.03-0.3 us). So the run is repeated once with
each of fmpy's C function pointers wrapped by a counter, and the FMU's CPU is
sum(calls x cost per call), with the costs per call that `--bench fmi_calls`
measured in compiled code (criterion medians of `model_exchange/*`):

- fmi2SetTime + fmi2SetContinuousStates: "set states" per pair;
- fmi2GetDerivatives: "set states+derivatives" - "set states";
- fmi2GetReal of the two outputs: "set states+all outputs" - "set states" (all
  outputs at a new state: an upper bound for two of them);
- every other call (fmi2GetContinuousStates, fmi2CompletedIntegratorStep, ...):
  "set states" each, an upper bound for calls that copy or check a few values.

fmpy's part is the rest. Target: the FMU's part smaller than fmpy's.

Usage: python -m mrbd_validation.bench.model_exchange_share [--out target/bench] [--fmu PATH]
       [--criterion DIR]
Writes OUT/model_exchange_share.json for mrbd_validation.bench.table.
"""

import argparse
import collections
import json
import os
import statistics
import tempfile
import time
from pathlib import Path

from mrbd import paths

REPEATS = 5
STOP_TIME = 20.0
START_VALUES = {"speed": 20 / 3.6, "mount": 2, "current": 2.0}
RECORDED = ["battery.a", "battery.z"]


class _Counted:
    """A C function of fmpy's table that counts its calls (fmpy reads argnames,
    argtypes and restype from it when logging or checking the status)."""

    def __init__(self, function, counts, name):
        self._function, self._counts, self._name = function, counts, name
        self.argnames, self.argtypes, self.restype = function.argnames, function.argtypes, function.restype

    def __call__(self, *args):
        self._counts[self._name] += 1
        return self._function(*args)


def run(fmu_path, md, unzipdir, counts=None):
    """One Model Exchange run; its thread CPU time [s]. With `counts`, every C call is counted into it."""
    from fmpy import simulate_fmu
    from fmpy.fmi2 import FMU2Model

    fmu = FMU2Model(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.modelExchange.modelIdentifier,
        instanceName="share",
    )
    fmu.instantiate()
    if counts is not None:
        for name, function in list(fmu._functions.items()):
            fmu._functions[name] = _Counted(function, counts, name)
    start = time.thread_time()
    simulate_fmu(
        str(fmu_path),
        fmi_type="ModelExchange",
        stop_time=STOP_TIME,
        output_interval=1e-3,
        start_values=START_VALUES,
        output=RECORDED,
        model_description=md,
        fmu_instance=fmu,
    )
    cpu = time.thread_time() - start
    fmu.freeInstance()
    return cpu


def call_costs(criterion_home):
    """Cost per call [s] by function, from fmi_calls' criterion medians; None if they are missing."""
    from mrbd_validation.bench.table import criterion_medians

    medians = criterion_medians(criterion_home)
    get = lambda what: medians.get(("model_exchange", what, "per call"))  # noqa: E731
    pair, derivatives, outputs = (
        get("set states"),
        get("set states+derivatives"),
        get("set states+all outputs"),
    )
    if None in (pair, derivatives, outputs):
        return None
    return {
        "pair": pair * 1e-9,
        "derivatives": (derivatives - pair) * 1e-9,
        "outputs": (outputs - pair) * 1e-9,
        "other": pair * 1e-9,
    }


def fmu_cpu(counts, costs):
    """sum(calls x cost) [s]: the pairs, the derivatives, the reads and everything else."""
    pairs = min(counts["fmi2SetTime"], counts["fmi2SetContinuousStates"])
    counted = {"fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives", "fmi2GetReal"}
    other = sum(n for name, n in counts.items() if name not in counted)
    unpaired = counts["fmi2SetTime"] + counts["fmi2SetContinuousStates"] - 2 * pairs
    return (
        pairs * costs["pair"]
        + counts["fmi2GetDerivatives"] * costs["derivatives"]
        + counts["fmi2GetReal"] * costs["outputs"]
        + (other + unpaired) * costs["other"]
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=paths.target_dir() / "bench")
    parser.add_argument("--fmu", type=Path, default=paths.default_fmu())
    parser.add_argument(
        "--criterion",
        type=Path,
        default=Path(os.environ.get("CRITERION_HOME", paths.target_dir() / "bench" / "criterion")),
    )
    args = parser.parse_args()
    import fmpy

    md = fmpy.read_model_description(str(args.fmu))
    with tempfile.TemporaryDirectory(prefix="mrbd_me_share_") as tmp:
        unzipdir = fmpy.extract(str(args.fmu), unzipdir=tmp)
        run(args.fmu, md, unzipdir)  # warm-up
        cpu = statistics.median(run(args.fmu, md, unzipdir) for _ in range(REPEATS))
        counts = collections.Counter()
        run(args.fmu, md, unzipdir, counts)
    costs = call_costs(args.criterion)
    inside = None if costs is None else fmu_cpu(counts, costs)
    result = {
        "run_cpu_s": cpu,
        "fmu_cpu_s": inside,
        "fmpy_cpu_s": None if inside is None else cpu - inside,
        "calls": dict(counts),
        "costs_per_call_s": costs,
        "stop_time": STOP_TIME,
        "start_values": START_VALUES,
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "model_exchange_share.json").write_text(json.dumps(result, indent=1))
    rhs = counts["fmi2GetDerivatives"]
    print(
        f"model_exchange_share: {cpu * 1e3:.1f} ms CPU for {STOP_TIME:g} s under fmpy's CVode, {rhs} "
        "right-hand sides"
        + (
            ""
            if inside is None
            else f"; inside the FMU about {inside * 1e3:.1f} ms ({100 * inside / cpu:.1f} %)"
        )
    )


if __name__ == "__main__":
    main()
