"""The semi-active controller's adaptation laws (control.adaptation, docs/controller.md
"Adaptation" and "Long drives"): the paper's drifts, the leakage's stays bounded; the FMU
against the independent mrbd.controller_reference, cheaply by default and over the whole
1 200 s drive behind MRBD_SLOW_TESTS=1."""

import os

import numpy as np
import pytest

from mrbd import controller_reference as cr
from mrbd.fmi_logging import MESSAGES
from mrbd.fmu_driver import Driver

SEMI_ACTIVE, PAPER, LEAKAGE = 2, 1, 2
V20 = 20 / 3.6
REF_TOL = dict(rtol=1e-8, atol=1e-10)
ESTIMATES = ("control.rhoHat", "control.gHat[1]", "control.gHat[2]", "control.gHat[3]", "control.gHat[4]")


def fmu_run(unzipdir, model_description, start_values, stop_time, name, step=1e-2):
    d = Driver(unzipdir, model_description, name=name)
    try:
        d.initialize({"speed": V20, "control.mode": SEMI_ACTIVE, **start_values})
        return d.run(stop_time, step, list(ESTIMATES) + ["battery.a"])
    finally:
        d.free()


def relative(a, b):
    return abs(a - b) / abs(b)


def test_the_paper_law_warns_once_that_it_drifts_and_the_leakage_does_not(unzipdir, model_description):
    for law, expected in ((PAPER, 1), (LEAKAGE, 0)):
        name = f"warn-{law}"
        fmu_run(unzipdir, model_description, {"control.adaptation": law}, 0.1, name)
        drift = [m for m in MESSAGES if m[0] == name and m[2] == "logValidity" and "drift" in m[3]]
        assert len(drift) == expected, drift


def test_passive_runs_do_not_warn(make_instance):
    d = make_instance("passive-no-drift-warning")
    d.initialize({"speed": V20, "current": 2.0})
    d.step(0.01)
    assert not [m for m in MESSAGES if m[0] == d.name and "drift" in m[3]]


# A leakage of 1/s makes the law's difference from the paper's visible within seconds.
def test_the_leakage_law_is_the_reference(unzipdir, model_description):
    values = {"control.adaptation": LEAKAGE, "control.leakage": 1.0}
    fmu = fmu_run(unzipdir, model_description, values, 5.0, "leakage-vs-reference")
    paper = fmu_run(unzipdir, model_description, {"control.adaptation": PAPER}, 5.0, "paper-5s")
    ref = cr.simulate(fmu["time"], speed=V20, control={"adaptation": LEAKAGE, "leakage": 1.0}, **REF_TOL)
    for name in ESTIMATES:
        # Measured: at most 9.4e-9 relative at 5 s (g_hat[4]; the others 3e-12-4e-10).
        assert relative(fmu[name][-1], ref[name][-1]) < 1e-7, name
    # The leakage holds g_hat[1] near sigma2*mean(v_b^2)/sigma_l (measured 0.0075 against the
    # paper law's 0.036 at 5 s).
    assert fmu["control.gHat[1]"][-1] < 0.3 * paper["control.gHat[1]"][-1]


def test_the_leakage_keeps_the_estimates_bounded_where_the_paper_law_drifts(unzipdir, model_description):
    """200 s on the default road: the paper's g_hat[1] grows about linearly, the leakage's settles."""
    paper = fmu_run(unzipdir, model_description, {"control.adaptation": PAPER}, 200.0, "paper-200s")
    leaky = fmu_run(unzipdir, model_description, {"control.adaptation": LEAKAGE}, 200.0, "leakage-200s")
    g_paper, g_leaky = paper["control.gHat[1]"], leaky["control.gHat[1]"]
    at = {t: int(round(t / 1e-2)) for t in (100.0, 200.0)}
    # Measured: 0.750 at 100 s and 1.469 at 200 s (0.0075/s).
    assert 0.5 < g_paper[at[100.0]] < 1.0 and g_paper[at[200.0]] > 1.7 * g_paper[at[100.0]]
    # Measured: within 0.0767-0.0778 from 50 s on, and a change of -2.9e-4 from 100 s to 200 s.
    assert np.all((g_leaky[5000:] > 0.05) & (g_leaky[5000:] < 0.1))
    assert abs(g_leaky[at[200.0]] - g_leaky[at[100.0]]) < 3e-3


@pytest.mark.skip_allowed_in_ci("one of the exhaustive checks, behind MRBD_SLOW_TESTS=1")
@pytest.mark.skipif(
    not os.environ.get("MRBD_SLOW_TESTS"), reason="1 200 s of the reference: set MRBD_SLOW_TESTS=1"
)
@pytest.mark.parametrize("law", [PAPER, LEAKAGE])
def test_the_reference_reproduces_the_long_drive(unzipdir, model_description, law):
    """The whole 1 200 s drive: the FMU's estimates and the reference's within 1e-3 relative."""
    # Measured (the same runs, 10 ms outputs): leakage at most 8.6e-9 relative at 1 200 s (8e-8 at
    # most at any 100 s mark); the paper's law 2.6e-7 at 1 200 s (2.1e-6 at most at any 100 s mark;
    # the reference costs 650 s of CPU, the FMU 52 s). The bound is the capability's 1e-3: the
    # drift itself moves the FMU's estimates by up to 2.3e-6 between solver tolerances 1e-8 and 1e-10.
    fmu = fmu_run(unzipdir, model_description, {"control.adaptation": law}, 1200.0, f"long-{law}")
    # Once the paper law's rho_hat sits on its floor the switching is stiff: DOP853 then needs about
    # 190 000 right-hand sides per simulated second (4.5 s of CPU), LSODA 8x less CPU.
    method = "LSODA" if law == PAPER else "DOP853"
    ref = cr.simulate(fmu["time"], speed=V20, control={"adaptation": law}, method=method, **REF_TOL)
    worst = {name: relative(fmu[name][-1], ref[name][-1]) for name in ESTIMATES}
    print(f"law {law}: relative difference at 1 200 s", {n: f"{w:.1e}" for n, w in worst.items()})
    for name in ESTIMATES:
        assert worst[name] < 1e-3, name
