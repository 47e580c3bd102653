"""How well the MRE pad law's parameters can be identified from one
hysteresis loop: the Cramér–Rao bound, and mrbd-fit's spread over noise draws.

The rig's law F = k0·x + c0·ẋ + α·sinh(β·x) (mm, N) is fitted to a loop
x = A sin(2πft) with Gaussian force noise of σ = `noise` × the peak force
(the synthetic loops of mrbd.fit_reference and mrbd-fit's tests). For
independent Gaussian noise the covariance of any unbiased estimator is at
least σ² (JᵀJ)⁻¹, J the model's Jacobian with respect to (k0, c0, α, β) at
the sample points; its diagonal's square roots over the parameters are the
relative standard deviations this module reports. Velocity noise (the fit
differentiates x) is ignored: x is noise-free here.

    .venv/bin/python -m mrbd_validation.fit_identifiability            # the bounds (instant)
    .venv/bin/python -m mrbd_validation.fit_identifiability --draws 40  # and mrbd-fit's spread (minutes)

The README's "How well it can work" quotes this command's output.
"""

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from mrbd import fit_reference, paths
from mrbd.reference import TABLE1

NAMES = ("k0", "c0", "alpha", "beta")
JSON_NAMES = ("k0_n_per_mm", "c0_n_s_per_mm", "alpha_n", "beta_per_mm")

#: The parameter sets of the README's figures (mm units): mrbd-fit's recovery
#: test sets (mre-fit/tests/recovery.rs), the fit reference test's 1 A set
#: (tests/test_fit_reference.py) and Table 1's 'optimized' 1 A and 2 A sets.
SETS = {
    "recovery set 0": (10.0, 0.8, 0.4, 3.0),
    "recovery set 1": (15.0, 0.6, 0.5, 2.8),
    "recovery set 2": (10.0, 0.5, 1.0, 2.5),
    "fit reference 1 A": (12.0, 0.6, 1.2, 2.2),
    "Table 1 optimized 1 A": tuple(TABLE1["optimized"][1][n] for n in NAMES),
    "Table 1 optimized 2 A": tuple(TABLE1["optimized"][2][n] for n in NAMES),
}

#: The two loops of the README: the paper-like 2 000 points (8 cycles at
#: 1 kHz) and the tests' 50 000 points (20 cycles at 10 kHz).
LOOPS = {"2000 points": dict(points=2000, dt=1e-3), "50000 points": dict(points=50_000, dt=1e-4)}


def loop(points=2000, dt=1e-3, amplitude=2.0, frequency=4.0):
    """Displacement [mm] and velocity [mm/s] of the test loop."""
    t = np.arange(points) * dt
    w = 2 * np.pi * frequency
    return amplitude * np.sin(w * t), amplitude * w * np.cos(w * t)


def cramer_rao(params, noise=0.01, **loop_kwargs):
    """The Cramér–Rao bound: 1-sigma of (k0, c0, alpha, beta) as fractions of
    their values, for force noise sigma = noise x the peak force."""
    k0, c0, alpha, beta = params
    x, v = loop(**loop_kwargs)
    sigma = noise * np.abs(fit_reference.model(np.asarray(params, float), x, v)).max()
    jacobian = np.stack([x, v, np.sinh(beta * x), alpha * x * np.cosh(beta * x)], axis=1)
    covariance = sigma**2 * np.linalg.inv(jacobian.T @ jacobian)
    return np.sqrt(np.diag(covariance)) / np.abs(np.asarray(params, float))


def fit_spread(params, draws, root, seed=11, **loop_kwargs):
    """mrbd-fit (GA and its local finish, as a user runs it) on `draws` noise
    draws of one loop: (relative standard deviation, relative mean error) of
    (k0, c0, alpha, beta). The draws are the records of one CSV, told apart
    by a 'current' label (mrbd-fit fits each current on its own)."""
    exe = fit_reference.mrbd_fit_command(root, profile="release")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        labels = [round(0.05 * (k + 1), 2) for k in range(draws)]
        csv = fit_reference.synthetic_csv(
            tmp / "draws.csv", [(c, params) for c in labels], seed=seed, **loop_kwargs
        )
        subprocess.run(
            [str(exe), "--seed", "1", "--quiet", "--no-plots", "--out", str(tmp / "fit.json"), str(csv)],
            check=True,
        )
        fits = json.loads((tmp / "fit.json").read_text())["fits"]
    found = np.array([[f["parameters_mm"][n] for n in JSON_NAMES] for f in fits])
    assert len(found) == draws, f"mrbd-fit fitted {len(found)} of {draws} records"
    relative = found / np.asarray(params, float) - 1
    return relative.std(axis=0, ddof=1), relative.mean(axis=0)


def percent(values):
    return ", ".join(f"{n} {100 * v:.2f} %" for n, v in zip(NAMES, values))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--draws",
        type=int,
        default=0,
        help="also run mrbd-fit on this many noise draws of the 50 000-point loop",
    )
    ap.add_argument("--set", default="recovery set 2", choices=list(SETS), help="the set of the spread run")
    ap.add_argument("--root", default=None, help="the checkout that builds mrbd-fit (default: this one)")
    a = ap.parse_args(argv)
    result = {"cramer_rao": {}}
    for loop_name, kwargs in LOOPS.items():
        for set_name, params in SETS.items():
            bound = cramer_rao(params, **kwargs)
            result["cramer_rao"][f"{set_name}, {loop_name}"] = dict(zip(NAMES, bound.tolist()))
            print(f"Cramer-Rao 1-sigma, {set_name}, {loop_name}: {percent(bound)}")
    if a.draws:
        root = Path(a.root) if a.root else paths.require_checkout("the spread run (it builds mrbd-fit)")
        params = SETS[a.set]
        print(
            f"mrbd-fit on {a.draws} noise draws of {a.set}, 50000 points (builds mrbd-fit, then fits; "
            "minutes) ...",
            flush=True,
        )
        spread, bias = fit_spread(params, a.draws, root, **LOOPS["50000 points"])
        bound = cramer_rao(params, **LOOPS["50000 points"])
        result["spread"] = {
            "set": a.set,
            "draws": a.draws,
            "std": dict(zip(NAMES, spread.tolist())),
            "mean_error": dict(zip(NAMES, bias.tolist())),
            "cramer_rao": dict(zip(NAMES, bound.tolist())),
        }
        print(f"spread over {a.draws} draws: {percent(spread)}")
        print(f"mean error:          {percent(bias)}")
        print(f"Cramer-Rao bound:    {percent(bound)}")
    return result


if __name__ == "__main__":
    main()
