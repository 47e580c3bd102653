"""The peers of issue 7 part (d), and the accuracy of part (c), on the
benchmark's scenario (MRE 2 A, 20 km/h, 20 s, 1 ms output):

- our FMU under fmpy: its error against the reference at its default
  `solver.tolerance` and at each tolerance of the C-ABI sweep, and the
  in-FMU and end-to-end times at the default;
- scipy's solve_ivp on the Python reference (mrbd.reference.simulate,
  DOP853) and a pythonfmu FMU of the same equations under fmpy, each at the
  loosest relative tolerance on a half-decade grid (found by bisection) whose errors (battery.a
  and battery.z, fraction of peak) are no larger than our FMU's at its
  default: that is "matched accuracy".

Times are medians of REPEATS runs. Writes OUT/peers.json for table.py.
Usage: python -m mrbd_validation.bench.peers [--out DIR] [--fmu PATH]
"""

import argparse
import json
import statistics
from pathlib import Path

from mrbd import paths
from mrbd_validation.bench import accuracy, pythonfmu_peer
from mrbd_validation.bench.stepping import SteppableFmu

REPEATS = 3
#: Relative tolerances tried for the peers, loosest first.
GRID = [10 ** (-k / 2) for k in range(8, 27)]  # 1e-4 ... 1e-13
SCENARIO_STARTS = {"mount": 2, "current": 2.0}


def median_run(run_once, first=None):
    """run_once() -> (errors, {timing: seconds}); medians of each timing over
    REPEATS runs, `first` (an earlier result of run_once) among them."""
    runs = ([first] if first else []) + [run_once() for _ in range(REPEATS - bool(first))]
    timings = {key: statistics.median(r[1][key] for r in runs) for key in runs[0][1]}
    return runs[0][0], timings


def match(run_at, target, grid):
    """The loosest grid tolerance whose run is at least as accurate as target,
    found by bisection (error falls as the tolerance tightens).

    run_at(rtol) -> (errors, timings). Returns the tolerance, its errors and
    median timings; "matched" is False when even the tightest one falls short.
    """
    runs = {}

    def accurate(i):
        if i not in runs:
            runs[i] = run_at(grid[i])
        return accuracy.at_most(runs[i][0], target)

    lo, hi = -1, len(grid)  # grid[lo] is too loose, grid[hi] accurate enough (virtually, at first)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if accurate(mid):
            hi = mid
        else:
            lo = mid
    tried = [{"rtol": grid[i], "errors": runs[i][0]} for i in sorted(runs)]
    if hi == len(grid):
        errs, timings = runs[len(grid) - 1]
        return {"rtol": grid[-1], "errors": errs, "timings": timings, "matched": False, "tried": tried}
    errs, timings = median_run(lambda: run_at(grid[hi]), runs[hi])
    return {"rtol": grid[hi], "errors": errs, "timings": timings, "matched": True, "tried": tried}


def fmu_runner(fmu, reference, starts, tolerance_name="solver.tolerance"):
    def run_at(rtol):
        run = fmu.run(
            dict(starts, **{tolerance_name: rtol}), stop_time=accuracy.STOP_TIME, step=accuracy.OUTPUT_STEP
        )
        errs = accuracy.errors(reference, {n: fmu.output(run, n) for n in accuracy.COMPARED})
        return errs, {
            "in_fmu_cpu_s": run.in_fmu_cpu_s,
            "in_fmu_wall_s": run.in_fmu_wall_s,
            "end_to_end_cpu_s": run.end_to_end_cpu_s,
            "end_to_end_wall_s": run.end_to_end_wall_s,
        }

    return run_at


def scipy_runner(reference):
    def run_at(rtol):
        out, cpu = accuracy.simulate(rtol)
        return accuracy.errors(reference, out), {"cpu_s": cpu}

    return run_at


def grid_near(rtol):
    """The grid within a decade of rtol: the pythonfmu peer integrates the same
    equations with the same stepper as scipy, so its match lies close by."""
    i = min(range(len(GRID)), key=lambda j: abs(GRID[j] / rtol - 1))
    return GRID[max(i - 2, 0) : i + 3]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=paths.target_dir() / "bench")
    parser.add_argument("--fmu", type=Path, default=paths.default_fmu())
    args = parser.parse_args()
    out = args.out
    sweep = json.loads((out / "c_abi.json").read_text())
    reference = accuracy.reference(out)

    ours = SteppableFmu(args.fmu, out / "peers" / "MRBDHalfCar")
    default_tol = float(ours.variables["solver.tolerance"].start)
    run_ours = fmu_runner(ours, reference, SCENARIO_STARTS)
    print(f"peers: our FMU under fmpy at its default solver.tolerance {default_tol:g}", flush=True)
    target, ours_timings = median_run(lambda: run_ours(default_tol))
    sweep_errors = [{"tolerance": tol, "errors": run_ours(tol)[0]} for tol in sweep["tolerances"]]

    print("peers: scipy solve_ivp (DOP853) on the Python reference", flush=True)
    scipy_match = match(scipy_runner(reference), target, GRID)

    print("peers: pythonfmu FMU of the same equations under fmpy", flush=True)
    problem = pythonfmu_peer.check_libpython()
    if problem is None:
        try:
            peer = SteppableFmu(pythonfmu_peer.build(out / "peers"), out / "peers" / "MRBDHalfCarPy")
            python_fmu = match(
                fmu_runner(peer, reference, {"current": 2.0}), target, grid_near(scipy_match["rtol"])
            )
        except Exception as e:  # noqa: BLE001 - reported in the table, not fatal for the rest
            python_fmu = {"skipped": f"{type(e).__name__}: {e}"}
    else:
        python_fmu = {"skipped": problem}

    result = {
        "scenario": {
            "label": "MRE 2 A",
            "speed_m_s": accuracy.SCENARIO["speed"],
            "stop_time_s": accuracy.STOP_TIME,
            "output_step_s": accuracy.OUTPUT_STEP,
            "reference_rtol": accuracy.REFERENCE_RTOL,
            "compared": list(accuracy.COMPARED),
            "repeats": REPEATS,
        },
        "ours": {"tolerance": default_tol, "errors": target, "timings": ours_timings},
        "sweep": sweep_errors,
        "scipy": scipy_match,
        "pythonfmu": python_fmu,
    }
    (out / "peers.json").write_text(json.dumps(result, indent=1) + "\n")
    print(f"peers: wrote {out / 'peers.json'}")


if __name__ == "__main__":
    main()
