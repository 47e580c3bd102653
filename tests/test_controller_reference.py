"""Self-checks of the controller reference (mrbd.controller_reference).

The controller's states are checked against what docs/controller.md says they
integrate, recomputed from the outputs by quadrature (not by the module's own
right-hand side); the vehicle coupling against reference_model's passive runs,
its force law and an energy audit that includes the coil current's work.
"""

import math

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson, cumulative_trapezoid

from mrbd import controller_reference as cr
from mrbd import reference as rm

V20 = 20 / 3.6  # m/s
TAU = cr.CONTROL_DEFAULTS["coilTimeConstant"]
FAST = dict(rtol=1e-9, atol=1e-11)  # ~1e-7 of the peak over 20 s (rtol 1e-12 as truth)


@pytest.fixture(scope="module")
def semi_active():
    """3 s of the default semi-active run at 0.1 ms, with the energy audit."""
    t = np.arange(30001) * 1e-4
    return cr.simulate(t, audit=True, **FAST)


def peak_error(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def test_current_rule_is_reference_models():
    rule = cr.current_rule("yu2016")
    currents = np.linspace(0.0, 2.0, 41)
    as_array = rule(currents)
    for j, i in enumerate(currents):
        expected = rm.mre_params("yu2016", float(i))
        for key, value in rule(float(i)).items():
            assert value == pytest.approx(expected[key], rel=1e-13, abs=1e-300)
            assert as_array[key][j] == pytest.approx(expected[key], rel=1e-13, abs=1e-300)
    assert rule(-0.1) == rule(0.0) and rule(2.5) == rule(2.0)  # round-off guard only


def test_at_rest_the_motion_stays_at_rest_and_the_coils_settle_at_half_current():
    t = np.linspace(0.0, 0.2, 201)
    r = cr.simulate(t, amplitude=0.0)
    adapting = (
        "mount.front.current",
        "mount.rear.current",
        "control.front.currentCommand",
        "control.rear.currentCommand",
        "control.rhoHat",
        "time",
    )
    for key in set(cr.OUTPUT_KEYS) - set(adapting):
        assert np.all(r[key] == 0.0), key
    # u = 0 gives H = 1/2 exactly, so I_cmd = 1 A and the lag decays from 2 A.
    assert np.all(r["control.front.currentCommand"] == 1.0)
    for key in ("mount.front.current", "mount.rear.current"):
        assert np.max(np.abs(r[key] - (1.0 + np.exp(-t / TAU)))) < 1e-9
    assert np.all(r["control.rhoHat"] == 1.0 / (1.2 * 200.0))


@pytest.mark.parametrize("command", [(2.0, 2.0), (3.0, 7.5)])
def test_external_full_current_is_the_passive_2A_run(command):
    """I(0) = 2 A, so a command of 2 A (or above, clamped) is passive 2 A."""
    t = np.linspace(0.0, 3.0, 3001)
    r = cr.simulate(t, mode="external", command=command, **FAST)
    p = rm.simulate(t, current=2.0, rtol=1e-11, atol=1e-13)
    assert np.all(r["mount.front.current"] == 2.0) and np.all(r["control.rear.currentCommand"] == 2.0)
    for key in ("battery.z", "battery.a", "mount.front.force", "mount.rear.force", "mount.energy"):
        assert peak_error(r[key], p[key]) < 1e-8, key


def test_external_constant_command_settles_to_the_passive_run():
    t = np.linspace(0.0, 6.0, 6001)
    r = cr.simulate(t, mode="external", command=(1.0, 1.0), **FAST)
    p = rm.simulate(t, current=1.0, rtol=1e-11, atol=1e-13)
    assert np.max(np.abs(r["mount.rear.current"] - (1.0 + np.exp(-t / TAU)))) < 1e-7
    diff = np.abs(r["battery.z"] - p["battery.z"]) / np.max(np.abs(p["battery.z"]))
    # The 10 ms at about 2 A leave a small transient that the damping removes.
    assert np.max(diff[t < 1.0]) > 1e-5
    assert np.max(diff[t > 5.0]) < 1e-2 * np.max(diff[t < 1.0])


def test_each_mount_uses_its_own_current():
    """Mount forces from the outputs by reference_model's force law at each
    mount's own current, and Newton for the battery."""
    t = np.linspace(0.5, 2.0, 1501)
    r = cr.simulate(t, mode="external", command=(lambda s: 0.3 + 0.5 * s, 0.0), **FAST)
    for side in ("front", "rear"):
        force = r[f"mount.{side}.force"]
        expected = np.array(
            [
                2 * rm.mre_pad_force(d, dd, rm.mre_params("optimized", i))
                for d, dd, i in zip(
                    r[f"mount.{side}.deflection"],
                    r[f"mount.{side}.deflectionRate"],
                    r[f"mount.{side}.current"],
                )
            ]
        )
        assert np.max(np.abs(force - expected)) < 1e-12 * np.max(np.abs(force)), side
    assert r["mount.rear.current"][-1] < 1e-6 < 1.0 < r["mount.front.current"][-1]
    total = r["mount.front.force"] + r["mount.rear.force"]
    assert np.max(np.abs(total - 200.0 * r["battery.a"])) < 1e-12 * np.max(np.abs(total))


def test_currents_and_commands_stay_in_range(semi_active):
    r = semi_active
    for key in (
        "mount.front.current",
        "mount.rear.current",
        "control.front.currentCommand",
        "control.rear.currentCommand",
    ):
        assert np.all((r[key] >= 0.0) & (r[key] <= 2.0)), key
        assert r[key].min() < 0.1 and r[key].max() > 1.9, key  # the law does switch


def test_clipped_law_at_the_output_points(semi_active):
    r = semi_active
    for side in ("front", "rear"):
        f = r[f"mount.{side}.force"]
        u = (r["control.forceDemand"] / 2 - f) * f
        cmd = r[f"control.{side}.currentCommand"]
        assert np.max(np.abs(cmd - 2.0 * 0.5 * (1 + np.tanh(u / 1e3)))) < 1e-12
        # Above I_max/2 exactly when u > 0 (a |u| below ~1e-13 N^2 rounds H to 1/2).
        clear = np.abs(u) > 1e-12
        assert np.array_equal(cmd[clear] > 1.0, u[clear] > 0.0)
        assert np.all(cmd[u > 0.0] >= 1.0) and np.all(cmd[u <= 0.0] <= 1.0)
        assert np.mean(u > 0.0) > 0.1 and np.mean(u < 0.0) > 0.1


def test_coil_current_integrates_the_first_order_lag(semi_active):
    """I(t) - I(0) = integral of (I_cmd - I)/tau, by Simpson's rule on 0.1 ms.

    The on-off command crosses from 0 to 2 A within ~0.4 ms when a mount force
    changes sign, which 0.1 ms samples resolve to ~2e-4 A; a 10 % error in
    tau would show as ~0.1 A."""
    r = semi_active
    t = r["time"]
    for side in ("front", "rear"):
        i = r[f"mount.{side}.current"]
        rate = (r[f"control.{side}.currentCommand"] - i) / TAU
        assert np.max(np.abs(cumulative_simpson(rate, x=t, initial=0.0) - (i - 2.0))) < 1e-3, side


def test_adaptation_laws_with_the_corrected_sign(semi_active):
    """g_hat' = sigma2 S phi and rho_hat' = -sigma1 S U / rho_hat = sigma1 S F_c
    (F_c = -U/rho_hat), integrated from the outputs."""
    r = semi_active
    t = r["time"]
    S = r["battery.v"] + 10.0 * r["battery.z"]
    assert np.max(np.abs(r["control.surface"] - S)) < 1e-15
    phi = [r["battery.v"], r["battery.omega"], r["battery.z"], r["battery.theta"]]
    for j, x in enumerate(phi):
        g = r[f"control.gHat[{j + 1}]"]
        expected = cumulative_trapezoid(S * x, t, initial=0.0)
        # Measured: at most 4.0e-8 of the peak (the trapezoid rule on 0.1 ms samples).
        assert np.max(np.abs(g - expected)) < 5e-7 * np.max(np.abs(g)), j
    rho = r["control.rhoHat"]
    drift = cumulative_trapezoid(1e-7 * S * r["control.forceDemand"], t, initial=0.0)
    # Measured: 2.9e-8 of the drift.
    assert np.max(np.abs(rho - rho[0] - drift)) < 3e-7 * np.max(np.abs(drift))
    assert rho[-1] < rho[0]  # S*U > 0 on average: the estimate falls (the printed sign would raise it)


def test_leakage_law_from_the_outputs():
    """With control.adaptation = 2: g_hat' = sigma2 S phi - sigma_l g_hat and
    rho_hat' = sigma1 S F_c - sigma_l (rho_hat - rho_hat(0)), integrated from the outputs."""
    sigma_l = 2.0  # 1/s: large, so the leakage is most of the change over 1.5 s
    t = np.arange(15001) * 1e-4
    r = cr.simulate(t, control={"adaptation": 2, "leakage": sigma_l}, **FAST)
    S = r["control.surface"]
    phi = [r["battery.v"], r["battery.omega"], r["battery.z"], r["battery.theta"]]
    for j, x in enumerate(phi):
        g = r[f"control.gHat[{j + 1}]"]
        expected = cumulative_trapezoid(S * x - sigma_l * g, t, initial=0.0)
        # Measured: at most 1e-7 of the peak.
        assert np.max(np.abs(g - expected)) < 1e-6 * np.max(np.abs(g)), j
    rho = r["control.rhoHat"]
    rate = 1e-7 * S * r["control.forceDemand"] - sigma_l * (rho - rho[0])
    change = cumulative_trapezoid(rate, t, initial=0.0)
    assert np.max(np.abs(rho - rho[0] - change)) < 1e-6 * np.max(np.abs(rho - rho[0]))
    paper = cr.simulate(t[::100], **FAST)
    assert abs(r["control.gHat[1]"][-1]) < 0.5 * abs(paper["control.gHat[1]"][-1])


def test_rho_hat_is_kept_above_its_floor():
    t = np.linspace(0.0, 3.0, 3001)
    r = cr.simulate(t, control={"sigma1": 1e-4}, **FAST)
    floor = 0.2 / 200.0
    rho = r["control.rhoHat"]
    # The projection stops the fall; the integrator's error control allows a
    # round-off-sized undershoot (the law divides by max(rho_hat, floor)).
    assert rho.min() >= floor * (1 - 1e-5)
    assert np.mean(rho < floor * 1.001) > 0.2  # the floor is actually reached and held


def test_energy_audit_with_the_coil_current_work(semi_active):
    r = semi_active
    scale = np.max(np.abs(r["road_work"]))
    assert scale > 1.0
    assert np.max(np.abs(r["field_work"])) > 1e-3 * scale  # the current's work is not negligible
    # Measured: 9.1e-12 of the scale.
    assert np.max(np.abs(r["residual"])) < 1e-10 * scale
    # Without the field work the balance fails: the audit sees the current law.
    assert np.max(np.abs(r["residual"] - r["field_work"])) > 1e3 * np.max(np.abs(r["residual"]))


@pytest.mark.parametrize(
    "gain,value",
    [("k", 40.0), ("lambda", 3.0), ("coilTimeConstant", 0.05), ("epsilonH", 1e5), ("Gamma", 20.0)],
)
def test_every_gain_changes_the_result(semi_active, gain, value):
    t = np.linspace(0.0, 1.5, 1501)
    r = cr.simulate(t, control={gain: value}, **FAST)
    base = semi_active["battery.a"][::10][: t.size]
    assert peak_error(r["battery.a"], base) > 1e-2


def test_integration_tolerance_is_not_the_limit(semi_active):
    t = np.arange(15001)[::10] * 1e-4
    tight = cr.simulate(t, rtol=1e-12, atol=1e-14)
    for key in ("battery.a", "mount.front.force", "mount.rear.current", "control.forceDemand"):
        assert peak_error(semi_active[key][:15001:10], tight[key]) < 1e-7, key


def test_bad_arguments():
    t = np.linspace(0.0, 0.1, 11)
    with pytest.raises(ValueError):
        cr.simulate(t, mode="passive")
    with pytest.raises(ValueError):
        cr.simulate(t, mode="external")
    with pytest.raises(ValueError):
        cr.simulate(t, command=(1.0, 1.0))
    with pytest.raises(KeyError):
        cr.simulate(t, control={"kk": 1.0})
    with pytest.raises(ValueError):
        cr.simulate(t[::-1])
    assert math.isfinite(cr.simulate(t, speed=0.0)["battery.z"][-1])
