"""mrbd-sweep's compiled runner (mrbd.stepper) against the way before it
(fmpy.simulate_fmu stepping the FMU from Python): the same 24 cases of
tests/test_sweep.py's study, run for 20 s at a 1 ms output interval with the
metric window from 5 s, the way the example study runs, give the same metrics
and kept series. Each case is an own instance of the packaged .fmu in both runs.
"""

import math

import numpy as np
import pytest

from mrbd import stepper
from mrbd.sweep import study as study_mod
from mrbd.sweep.engine import run_study
from mrbd.sweep.store import load_results
from support.studies import STUDY_24, write_study

#: Relative difference allowed per metric: |new - old| <= REL * max(|new|, |old|).
#: Measured: 0 for every metric of every case (the two runners make the same FMI
#: calls with the same arguments, so the outputs agree bit for bit); a rounding
#: allowance, in case numpy sums a metric in another order.
REL = 1e-14


@pytest.fixture(scope="module")
def both_runs(tmp_path_factory, fmu_path):
    tmp = tmp_path_factory.mktemp("runners")
    text = STUDY_24.replace("stop_time = 2.0", "stop_time = 20.0").replace(
        "metrics_from = 0.5", "metrics_from = 5.0"
    )
    study = study_mod.load(write_study(tmp, text))
    import fmpy

    cases = study.cases(fmpy.read_model_description(str(fmu_path)))
    tables = {}
    for runner in ("fmpy", "compiled"):
        s = run_study(study, fmu_path, tmp / runner, serial=True, progress=False, runner=runner)
        assert (s.ok, s.failed) == (24, 0), s.failures
        tables[runner] = load_results(tmp / runner, cases).to_pylist()
    return study, tables


def test_24_cases_give_the_same_metrics_both_ways(both_runs):
    study, tables = both_runs
    old, new = tables["fmpy"], tables["compiled"]
    assert [r["case_id"] for r in old] == [r["case_id"] for r in new]
    worst = 0.0
    for a, b in zip(old, new):
        for m in study.metrics:
            x, y = a[m], b[m]
            assert x is not None and y is not None and math.isfinite(x) and math.isfinite(y)
            worst = max(worst, abs(x - y) / max(abs(x), abs(y), 1e-300))
            assert abs(x - y) <= REL * max(abs(x), abs(y)), (a["case_id"], m, x, y)
        for name in ("ts:time", "ts:battery.z"):
            assert np.allclose(a[name], b[name], rtol=REL, atol=0.0), (a["case_id"], name)
    print(f"largest relative metric difference over 24 cases x {len(study.metrics)} metrics: {worst:.3g}")
    # Not a degenerate comparison: the cases differ, and the bolted ones carry no deflection.
    assert len({round(r["rms_a"], 12) for r in new}) == 24
    assert all(r["peak_deflection"] == 0.0 for r in new if r["variant"] == "bolted")


def test_only_the_compiled_runner_times_the_fmu(both_runs):
    _, tables = both_runs
    assert all(r["run_fmu_cpu_s"] is None for r in tables["fmpy"])
    for r in tables["compiled"]:
        # The FMU's stepping is most of the case (measured ~85 %), never all of it.
        assert 0 < r["run_fmu_cpu_s"] < r["run_cpu_s"]


def test_communication_points_are_simulate_fmus():
    # fmpy's rule: start + n * interval, plus the stop time when it is not on the grid.
    t = stepper.communication_points(0.0, 20.0, 1e-3, True)
    assert t.size == 20001 and t[0] == 0.0 and t[-1] == 20000 * 1e-3
    assert np.array_equal(t, np.arange(20001) * 1e-3)
    t = stepper.communication_points(0.0, 1.05, 0.1, True)
    assert t.size == 12 and t[-1] == 1.05 and t[-2] == 10 * 0.1
    assert stepper.communication_points(0.0, 1.05, 0.1, False).size == 11
    assert stepper.communication_points(1.0, 1.0, 0.1, True).tolist() == [1.0]


HOP_STUDY = """
[study]
name = "hop"
stop_time = 2.0
output_interval = 1e-3
metrics = ["rms_a"]

[fixed]
"road.profile" = "bump"
current = 1.0
speed_kmh = 100

[grid]
"road.bump.height" = [0.01, 0.25]
"""


@pytest.mark.parametrize("runner", ["compiled", "fmpy"])
def test_rows_carry_the_validity_counts_and_the_summary_counts_the_cases(tmp_path, fmu_path, runner):
    """A 0.25 m bump at 100 km/h makes the wheels hop; a 10 mm one stays inside every range."""
    import fmpy

    from mrbd.sweep.cli import validity_line

    study = study_mod.load(write_study(tmp_path, HOP_STUDY))
    s = run_study(study, fmu_path, tmp_path / "out", serial=True, progress=False, runner=runner)
    assert (s.ok, s.failed) == (2, 0), s.failures
    rows = load_results(tmp_path / "out", study.cases(fmpy.read_model_description(str(fmu_path)))).to_pylist()
    small, large = sorted(rows, key=lambda r: r["road.bump.height"])
    counts = (
        "validity.tyreLiftOff",
        "validity.suspensionTravel",
        "validity.mreDeflection",
        "validity.mreRate",
    )
    assert [small[c] for c in counts] == [0, 0, 0, 0]
    # Measured (tests/test_validity.py, the same case): 2, 1, 1 and 8 episodes.
    assert [large[c] for c in counts] == [2, 1, 1, 8]
    assert validity_line(rows).startswith("valid range: 1 of 2 ok cases left it")
