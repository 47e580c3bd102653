"""Independent reference for mrbd-fit (paper Sec. 2.3): the same MRE fit
done with scipy's least_squares and with pymoo's GA (SBX + PM, the paper's
settings), on the same CSV.

Model (test-rig units, as the CSV): F = k0*x + c0*dx/dt + alpha*sinh(beta*x) [+ F0],
x in mm, F in N. Velocity: scipy's Savitzky-Golay derivative (window 11,
cubic, mode="interp"), which equals mrbd-fit's on uniformly sampled records.

    .venv/bin/python -m mrbd.fit_reference loops.csv [--current A] [--out ref.json]
        [--offset] [--seed N] [--generations N] [--ftol X] [--bounds-from mrbd-fit.json] [--no-ga]

Records: a `current` column splits the file where the current changes;
without it, --current gives the current of the whole file.
"""

import argparse
import json
import sys
import time

import numpy as np
from scipy.optimize import least_squares
from scipy.signal import savgol_filter

NAMES = ["k0", "c0", "alpha", "beta", "f0"]


def read_records(path, current=None):
    """[(current, t, x, f)], one per run of rows at one current."""
    with open(path) as fh:
        lines = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    header = [h.strip().lower() for h in lines[0].split(",")]
    data = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    col = {name: header.index(name) for name in header}
    t, x, f = (data[:, col[n]] for n in ("time", "displacement", "force"))
    if "current" in col:
        i = data[:, col["current"]]
    elif current is not None:
        i = np.full(t.size, float(current))
    else:
        raise SystemExit(f"{path}: no current column; give --current")
    starts = np.r_[0, np.flatnonzero(np.diff(i) != 0) + 1, t.size]
    return [(i[a], t[a:b], x[a:b], f[a:b]) for a, b in zip(starts[:-1], starts[1:])]


def velocity(t, x, window=11, order=3):
    dt = np.diff(t)
    if np.ptp(dt) > 1e-6 * dt.mean():
        raise SystemExit("the reference needs uniformly sampled records (scipy's savgol_filter)")
    return savgol_filter(x, window, order, deriv=1, delta=dt.mean(), mode="interp")


def datasets(records):
    """{current: (x, v, f)} with the records of one current concatenated."""
    out = {}
    for current, t, x, f in records:
        key = round(float(current), 9)
        xs, vs, fs = out.get(key, ([], [], []))
        out[key] = (xs + [x], vs + [velocity(t, x)], fs + [f])
    return {k: tuple(np.concatenate(a) for a in v) for k, v in sorted(out.items())}


def model(p, x, v):
    f0 = p[4] if len(p) > 4 else 0.0
    return p[0] * x + p[1] * v + p[2] * np.sinh(p[3] * x) + f0


def rmse(p, x, v, f):
    return float(np.sqrt(np.mean((f - model(p, x, v)) ** 2)))


def linear_at_beta(beta, x, v, f, offset):
    cols = [x, v, np.sinh(beta * x)] + ([np.ones_like(x)] if offset else [])
    theta = np.linalg.lstsq(np.stack(cols, 1), f, rcond=None)[0]
    return np.r_[theta[:3], beta, theta[3:]]


def estimate(x, v, f, offset):
    """The best point of a log grid in beta (1 % steps), linear LSQ for the rest."""
    peak = np.abs(x).max()
    grid = np.geomspace(0.05 / peak, 12.0 / peak, 550)
    fits = [linear_at_beta(b, x, v, f, offset) for b in grid]
    return min(fits, key=lambda p: rmse(p, x, v, f))


def scipy_fit(x, v, f, start):
    """scipy least_squares (trust-region reflective) from the grid estimate, unbounded."""
    res = least_squares(
        lambda p: f - model(p, x, v),
        start,
        method="trf",
        x_scale="jac",
        ftol=1e-15,
        xtol=1e-15,
        gtol=1e-15,
        max_nfev=10_000,
    )
    return res.x, rmse(res.x, x, v, f)


def pymoo_ga(x, v, f, lower, upper, seed, generations, ftol, stall=50):
    """pymoo's GA with the paper's operators: population 100, binary tournament,
    SBX (eta 10, p_c 0.8), PM (eta 20, 0.1 per gene), (mu+lambda) survival, and
    mrbd-fit's stop rule (best RMSE improves by < ftol over `stall` generations)."""
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import Problem
    from pymoo.core.termination import Termination
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.optimize import minimize

    class Fit(Problem):
        def __init__(self):
            super().__init__(n_var=len(lower), n_obj=1, xl=np.asarray(lower), xu=np.asarray(upper))

        def _evaluate(self, X, out, *args, **kwargs):
            m = X[:, 0:1] * x + X[:, 1:2] * v + X[:, 2:3] * np.sinh(X[:, 3:4] * x)
            if X.shape[1] > 4:
                m = m + X[:, 4:5]
            out["F"] = np.sqrt(np.mean((f - m) ** 2, axis=1))

    class Stall(Termination):
        def __init__(self):
            super().__init__()
            self.best = []

        def _update(self, algorithm):
            self.best.append(float(algorithm.opt.get("F").min()))
            done = algorithm.n_gen > generations
            if ftol > 0 and len(self.best) > stall:
                done = done or self.best[-1 - stall] - self.best[-1] < ftol
            return 1.0 if done else 0.0

    algorithm = GA(
        pop_size=100,
        crossover=SBX(eta=10, prob=0.8),
        mutation=PM(eta=20, prob=1.0, prob_var=0.1),
        eliminate_duplicates=True,
    )
    start = time.perf_counter()
    res = minimize(Fit(), algorithm, Stall(), seed=seed, verbose=False)
    wall = time.perf_counter() - start
    stop = res.algorithm.termination  # minimize works on a copy
    # pymoo counts the initial population as generation 1.
    return res.X, float(res.F[0]), len(stop.best) - 1, wall, stop.best


def synthetic_csv(path, sets, points=2000, dt=1e-3, amplitude=2.0, frequency=4.0, noise=0.01, seed=1):
    """Writes loops x = A sin(2 pi f t) [mm] with force from the law plus Gaussian
    noise (sigma = `noise` x the peak force), one record per (current, params)."""
    rng = np.random.default_rng(seed)
    t = np.arange(points) * dt
    w = 2 * np.pi * frequency
    x, v = amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)
    rows = ["time,displacement,force,current"]
    for current, p in sets:
        f = model(np.asarray(p, float), x, v)
        f = f + noise * np.abs(f).max() * rng.standard_normal(points)
        rows += [f"{float(a)!r},{float(b)!r},{float(c)!r},{float(current)!r}" for a, b, c in zip(t, x, f)]
    with open(path, "w") as fh:
        fh.write("\n".join(rows) + "\n")
    return path


def mrbd_fit_command(root, profile="release"):
    """Builds mrbd-fit and returns its path. The release profile reuses what
    the test command's `cargo test --release --workspace` built."""
    import subprocess
    from pathlib import Path

    subprocess.run(
        ["cargo", "build", "-q", "--profile", profile, "-p", "mrbd-fit", "--bin", "mrbd-fit"],
        cwd=root,
        check=True,
    )
    return Path(root) / "target" / ("release" if profile == "release" else "debug") / "mrbd-fit"


def box_around(p, peak_force, fraction=0.1):
    """mrbd-fit's rule: +-10 % of each estimate, F0's half-width at least 0.1 % of the peak force."""
    half = fraction * np.abs(p)
    if len(p) > 4:
        half[4] = fraction * max(abs(p[4]), 0.01 * peak_force)
    return p - half, p + half


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--current", type=float)
    ap.add_argument("--out")
    ap.add_argument("--offset", action="store_true")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--generations", type=int, default=500)
    ap.add_argument("--ftol", type=float, default=1e-6)
    ap.add_argument("--bounds-from", help="an mrbd-fit JSON: use its GA boxes, so both search the same space")
    ap.add_argument("--no-ga", action="store_true")
    a = ap.parse_args(argv)

    boxes = {}
    if a.bounds_from:
        with open(a.bounds_from) as fh:
            for fit in json.load(fh)["fits"]:
                boxes[round(fit["current_a"], 9)] = (fit["bounds"]["lower"], fit["bounds"]["upper"])
    result = {"tool": "mrbd.fit_reference", "fits": []}
    for current, (x, v, f) in datasets(read_records(a.csv, a.current)).items():
        est = estimate(x, v, f, a.offset)
        p_lsq, r_lsq = scipy_fit(x, v, f, est)
        entry = {
            "current_a": current,
            "points": int(x.size),
            "estimate": dict(zip(NAMES, map(float, est))),
            "least_squares": {"parameters_mm": dict(zip(NAMES, map(float, p_lsq))), "rmse_n": r_lsq},
        }
        if not a.no_ga:
            lower, upper = boxes.get(current) or box_around(est, np.abs(f).max())
            p_ga, r_ga, gens, wall, history = pymoo_ga(x, v, f, lower, upper, a.seed, a.generations, a.ftol)
            entry["pymoo_ga"] = {
                "parameters_mm": dict(zip(NAMES, map(float, p_ga))),
                "rmse_n": r_ga,
                "generations": gens,
                "wall_time_s": wall,
                "bounds": {"lower": list(map(float, lower)), "upper": list(map(float, upper))},
                "history": history,
            }
        result["fits"].append(entry)
        ga = entry.get("pymoo_ga")
        print(
            f"{current} A: least_squares RMSE {r_lsq:.6f} N"
            + (
                f", pymoo GA {ga['rmse_n']:.6f} N in {ga['generations']} generations, "
                f"{ga['wall_time_s']:.2f} s"
                if ga
                else ""
            )
        )
    if a.out:
        with open(a.out, "w") as fh:
            json.dump(result, fh, indent=1)
    return result


if __name__ == "__main__":
    sys.exit(0 if main() else 1)
