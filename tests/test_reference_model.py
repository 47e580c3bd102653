"""Self-checks of the independent reference model (mrbd.reference).

Each check compares two formulations that share no code path where possible
(time integration vs. element-assembled matrices, energy audit vs. equations
of motion, finite differences vs. reported accelerations), so a sign or lever
arm error in one of them makes a test fail.
"""

import math

import numpy as np
import pytest

from mrbd import reference as rm
from mrbd import road

V20 = 20 / 3.6  # m/s


# --- data -----------------------------------------------------------------


@pytest.mark.parametrize("name", ["optimized", "yu2016"])
def test_mre_params_reproduce_table1_in_si(name):
    for current in (1, 2):
        got = rm.mre_params(name, float(current))
        for key, value in rm.TABLE1[name][current].items():
            factor = 1.0 if key == "alpha" else 1000.0
            assert got[key] == pytest.approx(value * factor, rel=1e-14)


def test_mre_params_current_law():
    p1, p2 = rm.mre_params("optimized", 1.0), rm.mre_params("optimized", 2.0)
    mid = rm.mre_params("optimized", 1.5)
    for key in ("k0", "c0", "beta"):  # linear through the two values
        assert mid[key] == pytest.approx((p1[key] + p2[key]) / 2, rel=1e-14)
    exponent = math.log2(p2["alpha"] / p1["alpha"])
    assert mid["alpha"] == pytest.approx(p1["alpha"] * 1.5**exponent, rel=1e-14)
    zero = rm.mre_params("optimized", 0.0)
    assert zero["alpha"] == 0.0
    assert min(zero["k0"], zero["c0"], zero["beta"]) > 0.0
    raw = rm.mre_params("paper_units", 2.0)
    assert raw == pytest.approx(rm.TABLE1["optimized"][2], rel=1e-14)
    with pytest.raises(ValueError):
        rm.mre_params("optimized", 2.1)
    with pytest.raises(ValueError):
        rm.mre_params("optimized", -0.1)
    with pytest.raises(ValueError):
        rm.mre_params("nonsense", 1.0)


@pytest.mark.parametrize(
    "name,current,area",
    [("yu2016", 1, 2045.28), ("optimized", 1, 2249.90), ("yu2016", 2, 3356.38), ("optimized", 2, 3357.77)],
)
def test_table3_loop_area(name, current, area):
    """docs/mre-mount.md: 10 * loop integral of F d(delta) [N*mm] matches Table 3 to 0.1 %."""
    p = rm.mre_params(name, float(current))
    w, X = 2 * math.pi * 4.0, 2e-3
    t = np.linspace(0.0, 0.25, 200001)
    d, dd = X * np.sin(w * t), X * w * np.cos(w * t)
    work = np.trapezoid(rm.mre_pad_force(d, dd, p) * dd, t)  # J = N*m
    # Measured: 1.7e-16 (relative).
    assert work == pytest.approx(math.pi * p["c0"] * w * X**2, rel=1e-12)
    assert 10 * work * 1000 == pytest.approx(area, rel=1e-3)


# --- energy ---------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(mount="mre", current=2.0),
        dict(mount="mre", current=1.0, parameter_set="yu2016"),
        dict(mount="mre", current=0.5, speed=30 / 3.6, amplitude=0.1, wavelength=0.7),
        dict(mount="bolted"),
    ],
)
def test_energy_balance(kwargs):
    """Road work through the tyres = kinetic + potential + dissipation (5 s)."""
    t = np.linspace(0.0, 5.0, 501)
    b = rm.energy_budget(t, **kwargs)
    scale = np.max(np.abs(b["road_work"]))
    assert scale > 1.0  # the check is not vacuous
    for key in ("kinetic", "potential", "dissipated_tyre", "dissipated_suspension"):
        assert np.max(b[key]) > 1e-3 * scale
    if kwargs["mount"] == "mre":
        assert np.max(b["dissipated_mount"]) > 1e-3 * scale
    # Measured: 1.6e-13 of the scale.
    assert np.max(np.abs(b["residual"])) < 2e-12 * scale


def test_energy_balance_with_the_unilateral_tyre():
    """Over a 0.2 m bump at 80 km/h both wheels leave the road: the balance still closes, with the
    tyre's potential a function of its deflection alone (k d^2/2, then the work of minus the static
    load below -F0/k) and its dissipation (F - F_spring) * rate never negative."""
    t = np.linspace(0.0, 1.0, 1001)
    kwargs = dict(speed=80 / 3.6, road=road.Bump(0.2, 0.5, 2.0), tyre_contact="unilateral")
    b = rm.energy_budget(t, **kwargs)
    sim = rm.simulate(t, **kwargs)
    assert all(np.any(sim[n] < 0.0) for n in rm.CONTACT_KEYS)  # both wheels were off the road
    scale = np.max(np.abs(b["road_work"]))
    assert scale > 1.0
    assert np.all(np.diff(b["dissipated_tyre"]) >= -1e-12 * scale)
    # Measured: 2.3e-11 of the scale (3.2e-12 with the linear tyre over the same bump, 9e-13 at
    # rtol 1e-12: the integrator's error over the violent impact, not a term missing).
    assert np.max(np.abs(b["residual"])) < 2e-10 * scale


def test_energy_balance_sees_sinh_potential():
    """Dropping the sinh potential must break the balance at large deflection."""
    t = np.linspace(0.0, 5.0, 501)
    b = rm.energy_budget(t, amplitude=0.1)
    sim = rm.simulate(t, amplitude=0.1)
    p = rm.mre_params("optimized", 2.0)
    sinh_pot = sum(
        2 * p["alpha"] / p["beta"] * np.sinh(p["beta"] * sim[k] / 2) ** 2
        for k in ("mount.front.deflection", "mount.rear.deflection")
    )
    assert np.max(np.abs(b["residual"] + 2 * sinh_pot)) > 1e3 * np.max(np.abs(b["residual"]))


def test_mount_energy_is_integral_of_power():
    t = np.linspace(0.0, 5.0, 50001)
    r = rm.simulate(t)
    from scipy.integrate import cumulative_simpson

    e = cumulative_simpson(r["mount.power"], x=t, initial=0.0)
    # Measured: 9.1e-13 of the end value.
    assert np.max(np.abs(e - r["mount.energy"])) < 1e-11 * r["mount.energy"][-1]
    assert np.all(np.diff(r["mount.energy"]) >= 0.0)


# --- equations of motion --------------------------------------------------


def _second_difference(y, h):
    return (y[2:] - 2 * y[1:-1] + y[:-2]) / h**2


@pytest.mark.parametrize("mount", ["mre", "bolted"])
def test_accelerations_match_finite_differences(mount):
    h = 1e-4
    t = 1.7 + h * np.arange(2001)  # a smooth window, away from the rear-wheel entry
    r = rm.simulate(t, mount=mount)
    for z, a in (("battery.z", "battery.a"), ("chassis.z", "chassis.a")):
        fd = _second_difference(r[z], h)
        assert np.max(np.abs(fd - r[a][1:-1])) < 1e-5 * np.max(np.abs(r[a]))
    fd_v = (r["battery.v"][2:] - r["battery.v"][:-2]) / (2 * h)
    assert np.max(np.abs(fd_v - r["battery.a"][1:-1])) < 1e-5 * np.max(np.abs(r["battery.a"]))


@pytest.mark.parametrize("mount", ["mre", "bolted"])
@pytest.mark.parametrize("vehicle", [None, {"r_1": 0.35, "r_2": 0.18}])
def test_mount_forces_drive_the_battery(mount, vehicle):
    """F1 + F2 = m_b*z_b'' and -r1*F1 + r2*F2 = I_b*theta_b'' (bolt reactions too)."""
    p = rm.vehicle_params(vehicle)
    h = 1e-4
    t = 2.3 + h * np.arange(2001)
    r = rm.simulate(t, mount=mount, vehicle=vehicle)
    f1, f2 = r["mount.front.force"], r["mount.rear.force"]
    total = f1 + f2
    # Measured: 3.3e-16 (rounding).
    assert np.max(np.abs(total - p["m_b"] * r["battery.a"])) < 1e-12 * np.max(np.abs(total))
    moment = -p["r_1"] * f1 + p["r_2"] * f2
    fd = p["I_b"] * _second_difference(r["battery.theta"], h)
    # Measured: 5.7e-7 (the second difference's truncation).
    assert np.max(np.abs(fd - moment[1:-1])) < 6e-6 * np.max(np.abs(moment))
    if mount == "bolted":
        assert np.all(r["mount.front.deflection"] == 0) and np.all(r["mount.power"] == 0)
        assert np.all(r["mount.front.current"] == 0) and np.all(r["mount.energy"] == 0)
        x_b = -(p["r_f"] + p["r_r"]) / 2
        assert np.allclose(r["battery.z"], r["chassis.z"] - x_b * r["chassis.theta"], rtol=0, atol=1e-15)


def test_mre_force_law_in_outputs():
    t = np.linspace(0.0, 3.0, 3001)
    r = rm.simulate(t, current=1.3)
    p = rm.mre_params("optimized", 1.3)
    d = r["mount.front.deflection"]
    h = t[1] - t[0]
    dd = np.gradient(d, h, edge_order=2)
    expected = 2 * rm.mre_pad_force(d, dd, p)
    # the numerical derivative limits this comparison, not the model
    assert np.max(np.abs(expected - r["mount.front.force"])[5:-5]) < 1e-3 * np.max(
        np.abs(r["mount.front.force"])
    )
    assert np.all(r["mount.front.current"] == 1.3)


# --- road and speed 0 ------------------------------------------------------


def test_speed_zero_gives_all_zeros():
    t = np.linspace(0.0, 2.0, 201)
    for mount in ("mre", "bolted"):
        r = rm.simulate(t, speed=0.0, mount=mount)
        assert set(r) == set(rm.OUTPUT_KEYS + rm.CONTACT_KEYS)
        for key, val in r.items():
            assert val.shape == t.shape
            if key == "time":
                assert np.array_equal(val, t)
            elif key.endswith("current"):
                assert np.all(val == (2.0 if mount == "mre" else 0.0))
            elif key in rm.CONTACT_KEYS:  # at rest: the static loads
                assert np.all(val == rm.static_tyre_loads(mount=mount)[rm.CONTACT_KEYS.index(key)])
            else:
                assert np.all(val == 0.0), key


def test_road_profile_and_rear_entry():
    L = rm.VEHICLE_DEFAULTS["l_f"] + rm.VEHICLE_DEFAULTS["l_r"]
    t_in = L / V20
    t = np.sort(np.concatenate([np.linspace(0, 2, 401), [t_in]]))
    r = rm.simulate(t)
    k = 2 * math.pi / 2.0
    assert np.allclose(r["road.front.height"], 0.035 * np.sin(k * V20 * t), rtol=0, atol=1e-15)
    rear = np.where(t >= t_in, 0.035 * np.sin(k * (V20 * t - L)), 0.0)
    assert np.allclose(r["road.rear.height"], rear, rtol=0, atol=1e-15)
    assert np.all(r["road.rear.height"][t < t_in] == 0.0)
    # The output grid must not change the integration path.
    r2 = rm.simulate(np.array([0.3, 1.0, 2.0]))
    for key in ("battery.z", "chassis.theta", "mount.energy"):
        # Measured: equal (the same integration path).
        assert np.allclose(r2[key], np.interp([0.3, 1.0, 2.0], t, r[key]), rtol=1e-14, atol=1e-15)


def test_unsorted_and_duplicate_t_eval():
    t = np.array([1.0, 0.5, 1.0, 0.0, 0.25])
    r = rm.simulate(t)
    s = rm.simulate(np.array([0.0, 0.25, 0.5, 1.0]))
    assert np.array_equal(r["time"], t)
    assert r["battery.z"][0] == r["battery.z"][2] == s["battery.z"][3]
    assert r["battery.z"][1] == s["battery.z"][2]


# --- current schedule ------------------------------------------------------


def test_current_schedule():
    t = np.linspace(0.0, 4.0, 4001)
    base = rm.simulate(t, current=2.0)
    same = rm.simulate(t, current=2.0, current_schedule=[(1.3, 2.0)])
    assert np.allclose(same["battery.z"], base["battery.z"], rtol=0, atol=1e-12)
    assert np.array_equal(
        rm.simulate(t, current=1.0)["battery.z"],
        rm.simulate(t, current=2.0, current_schedule=[(0.0, 1.0)])["battery.z"],
    )
    sw = rm.simulate(t, current=2.0, current_schedule=[(2.5, 0.0), (1.0, 1.0)])
    cur = sw["mount.rear.current"]
    assert np.all(cur[t < 1.0] == 2.0)
    assert np.all(cur[(t >= 1.0) & (t < 2.5)] == 1.0)
    assert np.all(cur[t >= 2.5] == 0.0)
    before = t <= 1.0
    assert np.allclose(sw["battery.z"][before], base["battery.z"][before], rtol=0, atol=1e-13)
    assert np.max(np.abs(sw["battery.z"] - base["battery.z"])) > 1e-4
    # At the switch the states are continuous, the current steps (right-
    # continuous) and, as deflection rates are continuous, the power steps
    # by the ratio of c0.
    edge = rm.simulate(np.array([2.5 - 1e-9, 2.5]), current=2.0, current_schedule=[(2.5, 0.0), (1.0, 1.0)])
    assert abs(edge["battery.z"][1] - edge["battery.z"][0]) < 1e-9
    c0 = {i: rm.mre_params("optimized", i)["c0"] for i in (0.0, 1.0)}
    assert list(edge["mount.front.current"]) == [1.0, 0.0]
    # Measured: 1.4e-8 (relative).
    assert edge["mount.power"][1] / edge["mount.power"][0] == pytest.approx(c0[0.0] / c0[1.0], rel=1.5e-7)
    with pytest.raises(ValueError):
        rm.simulate(t, current_schedule=[(1.0, 3.0)])


# --- linear analysis -------------------------------------------------------


@pytest.mark.parametrize("mount", ["mre", "bolted"])
def test_matrices_symmetric_and_definite(mount):
    M, C, K = rm.linear_matrices(mount, 2.0, "optimized")
    n = 6 if mount == "mre" else 4
    for X in (M, C, K):
        assert X.shape == (n, n)
        assert np.array_equal(X, X.T)
        assert np.all(np.linalg.eigvalsh(X) > 0)


@pytest.mark.parametrize(
    "mount,current,pset", [("mre", 2.0, "optimized"), ("mre", 0.7, "yu2016"), ("bolted", 2.0, "optimized")]
)
def test_rhs_jacobian_equals_matrices(mount, current, pset):
    """The ODE right-hand side and the element-assembled matrices agree."""
    vehicle = {"r_1": 0.3, "r_2": 0.2, "c_t1": 200.0}  # break left/right symmetry
    M, C, K = rm.linear_matrices(mount, current, pset, vehicle=vehicle)
    n = M.shape[0]
    s = rm._make_setup(0.0, mount, 2, 0.0, 2.0, vehicle)
    seg = {"rear_on": True, "current": current, "mre": rm.mre_params(pset, current)}
    f = rm._rhs_factory(s, seg, audit=False)
    ny = 2 * n + (1 if mount == "mre" else 0)
    J = np.zeros((2 * n, 2 * n))
    h = 1e-6
    for j in range(2 * n):
        e = np.zeros(ny)
        e[j] = h
        J[:, j] = (np.array(f(0.0, e))[: 2 * n] - np.array(f(0.0, -e))[: 2 * n]) / (2 * h)
    Minv = np.linalg.inv(M)
    expected = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    assert np.allclose(J, expected, rtol=1e-7, atol=1e-7 * np.max(np.abs(expected)))


def test_static_transmissibility():
    for mount in ("mre", "bolted"):
        # Measured: 1.8e-10 (relative).
        assert rm.transmissibility(1e-5, V20, mount=mount) == pytest.approx(1 / math.sqrt(2), rel=2e-9)


@pytest.mark.parametrize(
    "mount,speed,current,pset",
    [
        ("mre", V20, 2.0, "optimized"),
        ("mre", 30 / 3.6, 1.0, "yu2016"),
        ("bolted", 10 / 3.6, 2.0, "optimized"),
    ],
)
def test_small_amplitude_steady_state_equals_frequency_response(mount, speed, current, pset):
    A = 1e-6
    f = speed / 2.0
    w = 2 * math.pi * f
    # Slowest mode decays at about 1/s: after 25 s the transient is below 1e-10.
    t = np.linspace(23.0, 25.0, 2001)
    r = rm.simulate(t, speed=speed, mount=mount, current=current, parameter_set=pset, amplitude=A, atol=1e-19)
    H = rm.frequency_response(f, speed, mount=mount, current=current, parameter_set=pset)
    expected = A * np.imag(H * np.exp(1j * w * t))
    # Measured: 1.9e-9 of the amplitude.
    assert np.max(np.abs(r["battery.z"] - expected)) < 2e-8 * A * abs(H)


def test_modal_analysis_is_consistent():
    f_n, zeta, f_abs = rm.modal_analysis("mre", 2.0, "optimized")
    assert np.all(np.diff(f_n) > 0) and np.all((zeta > 0) & (zeta < 1))
    # Undamped and |s| frequencies of matched modes stay close for zeta < 1.
    # Measured: at most 6.0 % apart (the damping is not proportional).
    assert np.allclose(f_abs, f_n, rtol=0.5)
