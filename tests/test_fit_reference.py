"""mrbd-fit against the independent reference of mrbd.fit_reference:
scipy's least_squares and pymoo's GA with the paper's operators, on the same
synthetic 2 000-point loop (2 mm at 4 Hz, 1 % force noise)."""

import json
import subprocess

import numpy as np
import pytest

from conftest import ROOT
from mrbd import fit_reference as ref

# Not in Table 1.
ONE_A = (12.0, 0.6, 1.2, 2.2)
NAMES = {"k0": "k0_n_per_mm", "c0": "c0_n_s_per_mm", "alpha": "alpha_n", "beta": "beta_per_mm"}


@pytest.fixture(scope="module")
def fitted(tmp_path_factory):
    """(csv, mrbd-fit's JSON, the reference's result) for one current."""
    d = tmp_path_factory.mktemp("fit_reference")
    csv = ref.synthetic_csv(d / "loop.csv", [(1.0, ONE_A)], seed=5)
    exe = ref.mrbd_fit_command(ROOT)
    subprocess.run(
        [str(exe), "--seed", "3", "--quiet", "--no-plots", "--out", str(d / "fit.json"), str(csv)],
        check=True,
        capture_output=True,
    )
    ours = json.loads((d / "fit.json").read_text())
    theirs = ref.main([str(csv), "--seed", "3", "--bounds-from", str(d / "fit.json")])
    return csv, ours["fits"][0], theirs["fits"][0]


def test_least_squares_optimum_agrees_with_scipy(fitted):
    _, ours, theirs = fitted
    scipy = theirs["least_squares"]
    # mrbd-fit's result (GA + local finish) and its own least-squares optimum
    # both equal scipy's: same velocity, same objective, same minimum.
    # Measured: the RMSEs 1.5e-15 apart (relative), the parameters 2.3e-8 (alpha;
    # the minimum is flat along the k0-alpha-beta valley, so they agree less well).
    for rmse in (ours["rmse_n"], ours["least_squares"]["rmse_n"]):
        assert rmse == pytest.approx(scipy["rmse_n"], rel=2e-14)
    for short, long in NAMES.items():
        assert ours["parameters_mm"][long] == pytest.approx(scipy["parameters_mm"][short], rel=2.5e-7), short
    # The truth is recovered as well as 2 000 noisy points allow: statistical
    # bounds of about 5 standard deviations of the Cramer-Rao bound (k0 1.08 %,
    # c0 0.08 %; python -m mrbd_validation.fit_identifiability); measured 0.94 % and 0.012 %.
    assert ours["parameters_mm"]["k0_n_per_mm"] == pytest.approx(ONE_A[0], rel=0.05)
    assert ours["parameters_mm"]["c0_n_s_per_mm"] == pytest.approx(ONE_A[1], rel=0.004)


def test_both_gas_end_within_one_percent_of_the_optimum(fitted):
    csv, ours, theirs = fitted
    optimum = theirs["least_squares"]["rmse_n"]
    # Measured: mrbd-fit's GA 0.12 %, pymoo's 0.084 % above the optimum (the
    # name's 1 % is the claim; a GA's end point varies with the seed).
    assert optimum <= ours["ga"]["rmse_n"] <= 1.01 * optimum
    assert optimum * (1 - 1e-9) <= theirs["pymoo_ga"]["rmse_n"] <= 1.01 * optimum
    # mrbd-fit's box is the documented rule (+-10 % of the grid estimate)
    # applied to the reference's own estimate (measured: equal to 1e-13)...
    x, v, f = next(iter(ref.datasets(ref.read_records(str(csv))).values()))
    estimate = np.array([theirs["estimate"][n] for n in NAMES])
    lower, upper = ref.box_around(estimate, np.abs(f).max())
    # Measured: 6.5e-14 (relative).
    np.testing.assert_allclose(ours["bounds"]["lower"], lower, rtol=1e-12)
    np.testing.assert_allclose(ours["bounds"]["upper"], upper, rtol=1e-12)
    # ... and both GAs searched it (pymoo was given mrbd-fit's box) and ended inside.
    assert theirs["pymoo_ga"]["bounds"] == {
        "lower": ours["bounds"]["lower"],
        "upper": ours["bounds"]["upper"],
    }
    for p in (
        np.array([theirs["pymoo_ga"]["parameters_mm"][n] for n in NAMES]),
        np.array([ours["ga"]["parameters_mm"][n] for n in NAMES.values()]),
    ):
        assert np.all((lower <= p) & (p <= upper)), p
    # The same stop rule: at least its 50-generation window, at most 500.
    assert 50 <= theirs["pymoo_ga"]["generations"] <= 500
    assert 50 <= ours["generations"] <= 500


def test_reference_velocity_matches_the_exact_derivative(tmp_path):
    t = np.arange(500) * 1e-3
    w = 2 * np.pi * 4
    v = ref.velocity(t, 2 * np.sin(w * t))
    assert np.max(np.abs(v - 2 * w * np.cos(w * t))) < 3e-5 * 2 * w
    with pytest.raises(SystemExit, match="uniformly sampled"):
        ref.velocity(np.r_[t[:-1], t[-1] + 0.5e-3], np.sin(t))
