"""mrbd_validation.fit_identifiability: the Cramér–Rao bounds the README quotes, the
bound itself against the spread of scipy's least squares over noise draws,
and (MRBD_SLOW_TESTS=1) mrbd-fit's spread over 40 draws against the bound."""

import os

import numpy as np
import pytest

from conftest import ROOT
from mrbd import fit_reference as ref
from mrbd_validation import fit_identifiability as fi

RECOVERY_SETS = ("recovery set 0", "recovery set 1", "recovery set 2")


def bound(name, loop):
    return dict(zip(fi.NAMES, fi.cramer_rao(fi.SETS[name], **fi.LOOPS[loop])))


def test_the_readme_figures():
    # One 2 000-point loop: alpha to 2.6-3.0 % for the recovery test's sets,
    # Table 1's 2 A set hardly identifiable (k0 59 %, alpha 85 %).
    alphas = [bound(name, "2000 points")["alpha"] for name in RECOVERY_SETS]
    assert 0.025 < min(alphas) and max(alphas) < 0.031, alphas
    table1_2a = bound("Table 1 optimized 2 A", "2000 points")
    assert table1_2a["k0"] == pytest.approx(0.5865, abs=5e-4) and table1_2a["alpha"] == pytest.approx(
        0.8511, abs=5e-4
    )
    # 50 000 points: alpha to 0.52-0.61 %.
    alphas = [bound(name, "50000 points")["alpha"] for name in RECOVERY_SETS]
    assert 0.0051 < min(alphas) and max(alphas) < 0.0062, alphas


def test_the_bound_is_the_spread_of_least_squares():
    """40 noise draws of a 2 000-point loop, each fitted by scipy from the truth:
    the spread of each parameter estimates the bound (the least-squares
    estimator is efficient here: the noise is Gaussian, the loop long)."""
    params = np.array(fi.SETS["recovery set 0"])
    x, v = fi.loop()
    clean = ref.model(params, x, v)
    sigma = 0.01 * np.abs(clean).max()
    rng = np.random.default_rng(4)
    found = [ref.scipy_fit(x, v, clean + sigma * rng.standard_normal(x.size), params)[0] for _ in range(40)]
    spread = np.std(np.array(found) / params - 1, axis=0, ddof=1)
    cramer_rao = fi.cramer_rao(params)
    print("spread / bound:", dict(zip(fi.NAMES, np.round(spread / cramer_rao, 3))))
    # A standard deviation from 40 draws is itself uncertain by 1/sqrt(78) = 11 %:
    # within 35 % is three of its standard deviations.
    np.testing.assert_allclose(spread, cramer_rao, rtol=0.35)


@pytest.mark.skip_allowed_in_ci("one of the exhaustive checks, behind MRBD_SLOW_TESTS=1")
@pytest.mark.skipif(not os.environ.get("MRBD_SLOW_TESTS"), reason="slow (~2 min CPU): set MRBD_SLOW_TESTS=1")
def test_mrbd_fit_spread_over_40_draws_meets_the_bound():
    """The README's figure: mrbd-fit on 40 draws of the 50 000-point loop."""
    name = "recovery set 2"
    spread, bias = fi.fit_spread(fi.SETS[name], 40, ROOT, **fi.LOOPS["50000 points"])
    cramer_rao = fi.cramer_rao(fi.SETS[name], **fi.LOOPS["50000 points"])
    print("spread:", fi.percent(spread), "| bias:", fi.percent(bias), "| bound:", fi.percent(cramer_rao))
    np.testing.assert_allclose(spread, cramer_rao, rtol=0.35)
    # No bias: the mean of 40 draws lies within 3 standard errors of the truth.
    assert np.all(np.abs(bias) < 3 * cramer_rao / np.sqrt(40)), fi.percent(bias)
