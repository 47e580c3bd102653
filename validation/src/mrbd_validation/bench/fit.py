"""Benchmark: a full GA run (population 100, 500 generations, no early stop)
on a 2 000-point loop, mrbd-fit against pymoo's GA with the same operators,
the same box and the same data, on this machine. Not a test: it prints the
wall times, their ratio and both final RMSEs (the GA's own best, without
mrbd-fit's local finish), and writes validation/output/bench_fit.json.

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE .venv/bin/python -m mrbd_validation.bench.fit [--repeats 3]

mrbd-fit's time is the whole process (start, CSV, estimates, GA, JSON);
pymoo's is its `minimize` call alone. The objective's numpy work is
elementwise (no BLAS), so the OpenBLAS settings do not enter.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from mrbd import fit_reference as ref
from mrbd import paths

TRUTH = (12.0, 0.6, 1.2, 2.2)


def run_mrbd_fit(exe, csv, out, seed, threads=None):
    env = dict(os.environ)
    if threads:
        env["RAYON_NUM_THREADS"] = str(threads)
    cmd = [
        str(exe),
        "--seed",
        str(seed),
        "--ftol",
        "0",
        "--no-polish",
        "--quiet",
        "--no-plots",
        "--out",
        str(out),
        str(csv),
    ]
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, env=env)
    wall = time.perf_counter() - start
    fit = json.loads(Path(out).read_text())["fits"][0]
    return wall, fit


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    blas = {k: os.environ[k] for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if k in os.environ}
    print(
        f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; OpenBLAS settings "
        f"{blas or 'unset'}"
    )
    exe = ref.mrbd_fit_command(paths.require_checkout("the mrbd-fit benchmark"), profile="release")
    tmp = Path(tempfile.mkdtemp(prefix="bench_fit_"))
    csv = ref.synthetic_csv(tmp / "loop.csv", [(1.0, TRUTH)], points=2000, seed=21)
    x, v, f = ref.datasets(ref.read_records(csv))[1.0]

    ours, ours_1t, theirs = [], [], []
    for k in range(a.repeats):
        wall, fit = run_mrbd_fit(exe, csv, tmp / "fit.json", seed=k + 1)
        assert fit["generations"] == 500 and fit["evaluations"] == 100 * 501
        ours.append((wall, fit["ga"]["rmse_n"]))
        ours_1t.append(run_mrbd_fit(exe, csv, tmp / "fit1.json", seed=k + 1, threads=1)[0])
        lower, upper = fit["bounds"]["lower"], fit["bounds"]["upper"]
        _, rmse, gens, pwall, _ = ref.pymoo_ga(x, v, f, lower, upper, seed=k + 1, generations=500, ftol=0.0)
        assert gens == 500, gens
        theirs.append((pwall, rmse))
        print(
            f"run {k + 1}: mrbd-fit {wall:.3f} s (1 thread {ours_1t[-1]:.3f} s) RMSE "
            f"{fit['ga']['rmse_n']:.7f} N | pymoo {pwall:.2f} s RMSE {rmse:.7f} N"
        )
    optimum = ref.scipy_fit(x, v, f, ref.estimate(x, v, f, False))[1]
    t_ours = statistics.median(w for w, _ in ours)
    t_theirs = statistics.median(w for w, _ in theirs)
    summary = {
        "points": int(x.size),
        "population": 100,
        "generations": 500,
        "mrbd_fit_wall_s": t_ours,
        "mrbd_fit_one_thread_wall_s": statistics.median(ours_1t),
        "pymoo_wall_s": t_theirs,
        "speedup": t_theirs / t_ours,
        "mrbd_fit_rmse_n": [r for _, r in ours],
        "pymoo_rmse_n": [r for _, r in theirs],
        "least_squares_rmse_n": optimum,
        "load_average": os.getloadavg()[0],
    }
    print(
        f"median wall time: mrbd-fit {t_ours:.3f} s, pymoo {t_theirs:.2f} s -> {summary['speedup']:.1f}x; "
        f"median final RMSE mrbd-fit {statistics.median(summary['mrbd_fit_rmse_n']):.7f} N, "
        f"pymoo {statistics.median(summary['pymoo_rmse_n']):.7f} N, least squares {optimum:.7f} N"
    )
    out = paths.output_dir("bench_fit.json")
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(summary, indent=1) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
