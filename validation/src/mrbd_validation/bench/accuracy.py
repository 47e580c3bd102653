"""Accuracy of a run against the independent reference (mrbd.reference)
integrated far tighter than anything benchmarked: the error of an output is
max |x - x_ref| over the run, as a fraction of the peak |x_ref|."""

import time
from pathlib import Path

import numpy as np

from mrbd import reference as ref

#: The benchmark's scenario: MRE mounts at 2 A, 20 km/h, 20 s at 1 ms output.
SCENARIO = {"speed": 20 / 3.6, "mount": "mre", "current": 2.0}
STOP_TIME = 20.0
OUTPUT_STEP = 1e-3
TIMES = np.arange(int(round(STOP_TIME / OUTPUT_STEP)) + 1) * OUTPUT_STEP
#: Outputs compared; the first is the one the issue's targets name.
COMPARED = ("battery.a", "battery.z")
REFERENCE_RTOL = 1e-12
#: Absolute tolerances scale as in MRBDHalfCar: 1e-3 of the relative one.
ATOL_PER_RTOL = 1e-3


def simulate(rtol):
    """The reference at `rtol` on the benchmark's grid; (outputs, CPU seconds)."""
    start = time.process_time()
    out = ref.simulate(TIMES, rtol=rtol, atol=rtol * ATOL_PER_RTOL, **SCENARIO)
    return out, time.process_time() - start


def reference(cache_dir):
    """The compared outputs at REFERENCE_RTOL, computed once per cache_dir."""
    cache = Path(cache_dir) / f"reference_rtol{REFERENCE_RTOL:.0e}.npz"
    if cache.exists():
        with np.load(cache) as data:
            return {name: data[name] for name in COMPARED}
    out, _ = simulate(REFERENCE_RTOL)
    result = {name: out[name] for name in COMPARED}
    cache.parent.mkdir(parents=True, exist_ok=True)
    np.savez(cache, **result)
    return result


def errors(reference_outputs, outputs):
    """{name: max abs error / peak} for each compared output; outputs maps names to arrays."""
    return {
        name: float(np.max(np.abs(np.asarray(outputs[name]) - r)) / np.max(np.abs(r)))
        for name, r in reference_outputs.items()
    }


def at_most(errs, target):
    """Whether every error is within the target's error of the same output."""
    return all(errs[name] <= target[name] for name in target)
