"""The full car's reference (mrbd.full_car_reference) against the half car's and against the
equations of docs/full-car.md.

With the same road under both sides and the half car's parameters mapped by the page's table, the
full car's heave and pitch are the half car's (mrbd.reference, mrbd.controller_reference) and its
roll stays exactly 0; with different roads left and right it rolls. The static loads are the page's
numbers, the bolt reactions solve the battery's three equations with the minimum-norm sharing, and
an energy audit closes (it is what checks the roll terms' signs: a wrong sign in a moment is a force
that does work without a potential).
"""

import math
import os

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson

from mrbd import controller_reference as cr
from mrbd import full_car_reference as fc
from mrbd import reference as rm
from mrbd import road as roads

V20, V60 = 20 / 3.6, 60 / 3.6  # m/s
TIGHT = dict(rtol=1e-11, atol=1e-13)  # the half car's defaults
SLOW = pytest.mark.skipif(not os.environ.get("MRBD_SLOW_TESTS"), reason="set MRBD_SLOW_TESTS=1")
SLOW_CI = pytest.mark.skip_allowed_in_ci("one of the exhaustive checks, behind MRBD_SLOW_TESTS=1")
ROLL_KEYS = tuple(
    f"{body}.{name}" for body in ("battery", "chassis") for name in ("phi", "rollRate", "rollAcceleration")
)
# A half car away from the defaults (the mapping halves what it must, keeps what it must).
HALF_VEHICLE = {"k_s1": 20000.0, "c_s2": 1800.0, "m_u2": 40.0, "k_t1": 110000.0, "c_t1": 300.0, "r_1": 0.3}


def peak_error(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


def heave_pitch_errors(full, half, controlled=False):
    """Each heave and pitch output of the full car against the half car's, as a fraction of its peak:
    bodies as they are, a wheel, road and deflection per corner as its axle's, forces and contact
    indicators as half the axle's, power and energy as the sums."""
    pairs = {key: key for key in ("battery.z", "battery.v", "battery.a", "battery.theta", "chassis.z")}
    pairs.update({key: key for key in ("chassis.theta", "chassis.a", "mount.energy", "mount.power")})
    if controlled:
        pairs.update({key: key for key in ("battery.omega", "chassis.v", "chassis.omega", "control.rhoHat")})
        pairs.update({key: key for key in ("control.surface", "control.forceDemand", "control.gHat[1]")})
    halves = {}
    for side, axle in (("Left", "front"), ("Right", "front"), ("Left", "rear"), ("Right", "rear")):
        corner = f"{axle}{side}"
        pairs[f"wheel.{corner}.z"] = f"wheel.{axle}.z"
        pairs[f"road.{corner}.height"] = f"road.{axle}.height"
        pairs[f"mount.{corner}.deflection"] = f"mount.{axle}.deflection"
        pairs[f"mount.{corner}.current"] = f"mount.{axle}.current"
        halves[f"mount.{corner}.force"] = f"mount.{axle}.force"
        if controlled:
            pairs[f"control.{corner}.currentCommand"] = f"control.{axle}.currentCommand"
        else:
            halves[f"tyre.{corner}.contactIndicator"] = f"tyre.{axle}.contactIndicator"
    errors = {}
    for mine, theirs in list(pairs.items()) + list(halves.items()):
        scale = 2.0 if mine in halves else 1.0
        if np.max(np.abs(half[theirs])) > 0.0:
            errors[mine] = peak_error(scale * full[mine], half[theirs])
        else:
            assert np.all(full[mine] == 0.0), mine
    return errors


def assert_symmetric(full):
    """Roll exactly 0, each left corner exactly its right corner."""
    for key in ROLL_KEYS:
        assert np.all(full[key] == 0.0), key
    for key in full:
        if ".frontLeft." in key or ".rearLeft." in key:
            right = key.replace("Left.", "Right.")
            assert np.array_equal(full[key], full[right]), key


# (name, full-car keywords, half-car keywords, seconds, bound). Measured agreement (the largest over
# the outputs of heave_pitch_errors, as a fraction of the peak) and the test's cost (both runs):
SYMMETRIC = [
    # 5.9e-11 (mount.power); 0.7 s
    ("sine MRE 2 A", {}, {}, 1.0, 6e-10),
    # 1.4e-10 (mount.power); 0.8 s. Another vehicle's wheels, springs, tyres and pads, through the
    # mapping.
    (
        "sine MRE 0.5 A, another vehicle",
        dict(current=0.5),
        dict(current=0.5, vehicle=HALF_VEHICLE),
        1.0,
        1.5e-9,
    ),
    # 1.0e-10 (mount.rearLeft.force); 0.6 s
    ("sine bolted", dict(mount="bolted"), dict(mount="bolted"), 1.0, 1e-9),
    # 3.9e-11 (mount.power); 1.6 s
    (
        "ISO C 60 km/h MRE 1 A, equal seeds",
        dict(speed=V60, current=1.0, road=dict(profile="iso8608", iso_class="C", seed=7, seed_right=7)),
        dict(speed=V60, current=1.0, road=roads.Iso8608(roads.iso_class_gd0("C"), seed=7)),
        0.5,
        4e-10,
    ),
    # 5.6e-11 (chassis.a); 0.7 s
    ("bump on both sides MRE 2 A", dict(road=dict(profile="bump")), dict(road=roads.Bump()), 2.0, 6e-10),
    # 1.7e-11 (chassis.a); 0.5 s
    (
        "cosine pothole bolted",
        dict(mount="bolted", road=dict(profile="bump", shape="cosine", height=-0.05, sides="both")),
        dict(mount="bolted", road=roads.Bump(height=-0.05, shape="cosine")),
        2.0,
        2e-10,
    ),
    # 6.5e-11 (chassis.a); 1.0 s. The default bump lifts the front tyres off: the contact
    # changes, with the static loads mapped too.
    (
        "bump on both sides, unilateral tyres",
        dict(road=dict(profile="bump"), tyre_contact="unilateral"),
        dict(road=roads.Bump(), tyre_contact="unilateral"),
        2.0,
        7e-10,
    ),
]


@pytest.mark.parametrize("name, full_kw, half_kw, seconds, bound", SYMMETRIC, ids=[c[0] for c in SYMMETRIC])
def test_same_road_on_both_sides_is_the_half_car(name, full_kw, half_kw, seconds, bound):
    t = np.linspace(0.0, seconds, int(round(seconds * 1000)) + 1)
    mapped = fc.half_car_parameters(half_kw.get("vehicle"))
    full = fc.simulate(t, **mapped, **full_kw, **TIGHT)
    half = rm.simulate(t, **half_kw, **TIGHT)
    assert_symmetric(full)
    errors = heave_pitch_errors(full, half)
    worst = max(errors, key=errors.get)
    print(f"{name}: {errors[worst]:.2e} ({worst})")
    assert errors[worst] < bound, (worst, errors[worst])


def test_unilateral_bump_lifts_the_tyres_off():
    """The unilateral case above is not trivially the linear one: the front tyres leave the road."""
    t = np.linspace(0.0, 2.0, 2001)
    full = fc.simulate(t, road=dict(profile="bump"), tyre_contact="unilateral", **TIGHT)
    assert full["tyre.frontLeft.contactIndicator"].min() < -1000.0  # Measured: -2.6e3 N


# Semi-active: the on-off switching makes the commands sensitive (the half car against itself at
# rtol 1e-10 and 1e-12 differs by 8e-7 in its commands), so the bounds are per kind of output.
CONTROLLED = [
    # Measured: 9.4e-10 (mount.rearLeft.force), commands 5.6e-8; 3 s (1 s of driving; over the first
    # 0.6 s, before the switching is hard, 5.6e-11 and 1.8e-11)
    ("semi-active", dict(mode="semiActive"), dict(mode="semiActive"), 1e-8, 6e-7),
    # Measured: 8.2e-11 (mount.power), the commands the same clamp of the same functions (exact);
    # 0.9 s
    (
        "external, front 1 A, rear ramp",
        dict(mode="external", command=(1.0, 1.0, lambda t: 0.5 + t, lambda t: 0.5 + t)),
        dict(mode="external", command=(1.0, lambda t: 0.5 + t)),
        1e-9,
        0.0,
    ),
]


@pytest.mark.parametrize(
    "name, full_kw, half_kw, bound, command_bound", CONTROLLED, ids=[c[0] for c in CONTROLLED]
)
def test_same_road_on_both_sides_with_the_controller_is_the_half_car(
    name, full_kw, half_kw, bound, command_bound
):
    t = np.linspace(0.0, 1.0, 1001)
    full = fc.simulate(t, **full_kw, **TIGHT)
    half = cr.simulate(t, **half_kw, **TIGHT)
    assert_symmetric(full)
    errors = heave_pitch_errors(full, half, controlled=True)
    commands = {key: errors.pop(key) for key in list(errors) if key.endswith("currentCommand")}
    worst = max(errors, key=errors.get)
    print(f"{name}: {errors[worst]:.2e} ({worst}), commands {max(commands.values()):.2e}")
    assert errors[worst] < bound, (worst, errors[worst])
    assert max(commands.values()) <= command_bound
    assert np.ptp(full["control.rearLeft.currentCommand"]) > 0.5  # the law switches, the ramp ramps


def test_half_car_parameters_are_the_pages_defaults():
    mapped = fc.half_car_parameters()
    assert mapped["n_pad"] == 1.0
    for key, value in mapped["vehicle"].items():
        assert value == fc.VEHICLE_DEFAULTS[key], key
    assert set(fc.VEHICLE_DEFAULTS) - set(mapped["vehicle"]) == {
        "vehicle.t_f",
        "vehicle.t_r",
        "vehicle.I_sx",
        "vehicle.I_bx",
        "vehicle.y_p",
    }
    assert fc.VEHICLE_DEFAULTS["vehicle.I_sx"] == pytest.approx(255.0, rel=1e-15)
    assert fc.VEHICLE_DEFAULTS["vehicle.I_bx"] == pytest.approx(24.6667, abs=5e-5)
    other = fc.half_car_parameters(HALF_VEHICLE, n_pad=4)
    assert other["n_pad"] == 2.0
    assert other["vehicle"]["vehicle.front.k_s"] == 10000.0 and other["vehicle"]["vehicle.rear.m_u"] == 20.0
    assert other["vehicle"]["vehicle.r_1"] == 0.3


def test_static_loads_are_the_pages_and_carry_the_weight():
    loads = fc.static_loads()
    # docs/full-car.md: 2 213.3 N per front corner and 3 229.4 N per rear corner.
    assert round(loads[0], 1) == 2213.3 and round(loads[2], 1) == 3229.4
    assert loads[0] == loads[1] and loads[2] == loads[3]
    p = fc.VEHICLE_DEFAULTS
    weight = (
        p["vehicle.m_s"] + p["vehicle.m_b"] + 2 * p["vehicle.front.m_u"] + 2 * p["vehicle.rear.m_u"]
    ) * 9.80665
    assert sum(loads) == pytest.approx(weight, rel=1e-15)
    # Half the half car's, for another vehicle too, on the pads and bolted (r_1 != r_2 tells them apart).
    for mount in ("mre", "bolted"):
        half = rm.static_tyre_loads(HALF_VEHICLE, mount)
        full = fc.static_loads(fc.half_car_parameters(HALF_VEHICLE)["vehicle"], mount)
        assert full[0] == pytest.approx(half[0] / 2, rel=1e-14) and full[3] == pytest.approx(
            half[1] / 2, rel=1e-14
        )
    other = fc.half_car_parameters(HALF_VEHICLE)["vehicle"]
    assert fc.static_loads(other, "mre")[0] != fc.static_loads(other, "bolted")[0]


@pytest.fixture(scope="module")
def quarter_phase():
    """1.5 s on the default sine with the right track a quarter wavelength behind, on the pads and bolted."""
    t = np.linspace(0.0, 1.5, 1501)
    road = dict(profile="sine", phase_left_right=math.pi / 2)
    return t, {mount: fc.simulate(t, mount=mount, road=road, **TIGHT) for mount in ("mre", "bolted")}


def test_a_quarter_phase_between_the_tracks_rolls_the_car(quarter_phase):
    _t, runs = quarter_phase
    for mount, run in runs.items():
        for key in ("battery.phi", "chassis.phi"):
            # Measured: 0.0218 and 0.0196 rad on the pads, 0.0193 bolted.
            assert np.max(np.abs(run[key])) > 5e-3, (mount, key)
        # Measured: 183 N on the pads, 70 N bolted.
        assert np.max(np.abs(run["mount.frontLeft.force"] - run["mount.frontRight.force"])) > 20.0, mount
    mre = runs["mre"]
    assert np.max(np.abs(mre["battery.phi"] - mre["chassis.phi"])) > 1e-4  # the pack rolls on its pads


def test_each_tyre_is_on_its_track(quarter_phase):
    """Left track the sine, right track the sine a quarter wavelength later, rear tyres L/v after."""
    t, runs = quarter_phase
    run = runs["mre"]
    amplitude, k = 0.035, 2.0 * math.pi / 2.0
    d = 2.0 * (math.pi / 2) / (2.0 * math.pi)
    lag = (1.13 + 1.12) / V20
    for corner, delay in (
        ("frontLeft", 0.0),
        ("frontRight", d / V20),
        ("rearLeft", lag),
        ("rearRight", lag + d / V20),
    ):
        x = V20 * (t - delay)
        expected = np.where(x >= 0.0, amplitude * np.sin(k * x), 0.0)
        rate = np.where(x >= 0.0, amplitude * k * V20 * np.cos(k * x), 0.0)
        assert np.max(np.abs(run[f"road.{corner}.height"] - expected)) < 1e-15, corner  # the same sum
        inside = np.abs(x) > 1e-9  # the rate's own kink at the entry
        assert np.max(np.abs(run[f"road.{corner}.heightRate"] - rate)[inside]) < 1e-13, corner


def test_independent_iso_tracks_roll_the_car():
    t = np.linspace(0.0, 0.5, 501)
    run = fc.simulate(
        t, speed=V60, road=dict(profile="iso8608", iso_class="C", seed=1, seed_right=2), **TIGHT
    )
    assert np.max(np.abs(run["road.frontLeft.height"] - run["road.frontRight.height"])) > 1e-3
    for key in ("battery.phi", "chassis.phi"):
        assert np.max(np.abs(run[key])) > 3e-3, key  # Measured: 0.014 and 0.013 rad in 1 s
    # Measured: 63 N in 1 s.
    assert np.max(np.abs(run["mount.rearLeft.force"] - run["mount.rearRight.force"])) > 10.0


def test_a_bump_under_the_left_track_lifts_the_left_side():
    """Roll is positive left side up: the left front tyre's bump rolls the car positive first."""
    t = np.linspace(0.0, 1.2, 1201)
    run = fc.simulate(t, mount="bolted", road=dict(profile="bump", sides="left"), **TIGHT)
    assert np.all(run["road.frontRight.height"] == 0.0) and run["road.frontLeft.height"].max() > 0.09
    for key in ("chassis.phi", "battery.phi", "wheel.frontLeft.z"):
        first = np.nonzero(np.abs(run[key]) > 1e-6)[0][0]
        assert run[key][first] > 0.0, key
    assert run["chassis.phi"].max() > 1e-3  # Measured: 0.0088 rad


def test_bolt_reactions_solve_the_battery_with_the_minimum_norm(quarter_phase):
    _t, runs = quarter_phase
    run = runs["bolted"]
    p = fc.VEHICLE_DEFAULTS
    forces = np.array([run[f"mount.{c}.force"] for c in fc.CORNERS])
    needed = np.array(
        [
            p["vehicle.m_b"] * run["battery.a"],
            p["vehicle.I_b"] * run["battery.alpha"],
            p["vehicle.I_bx"] * run["battery.rollAcceleration"],
        ]
    )
    # The battery's equations in its four bolts at (r_1, +-y_p), (-r_2, +-y_p), written from the page.
    r1, r2, yp = p["vehicle.r_1"], p["vehicle.r_2"], p["vehicle.y_p"]
    A = np.array([[1.0, 1.0, 1.0, 1.0], [-r1, -r1, r2, r2], [yp, -yp, yp, -yp]])
    assert np.array_equal(fc.bolt_reaction_matrix(), A)
    residual = A @ forces - needed
    for row in range(3):
        # Measured: 1.1e-16, 2.8e-17, 4.4e-17 of the peak.
        error = np.max(np.abs(residual[row])) / np.max(np.abs(needed[row]))
        print(f"bolt equation {row}: {error:.2e}")
        assert error < 1e-14, row
    minimum_norm = np.linalg.lstsq(A, needed, rcond=None)[0]
    assert peak_error(forces, minimum_norm) < 1e-13  # Measured: 1.6e-16
    assert np.max(np.abs(np.array([1.0, -1.0, -1.0, 1.0]) @ forces)) < 1e-11 * np.max(np.abs(forces))
    # The battery moves with the chassis.
    xb = -(p["vehicle.r_f"] + p["vehicle.r_r"]) / 2
    assert np.array_equal(run["battery.phi"], run["chassis.phi"])
    assert np.max(np.abs(run["battery.z"] - (run["chassis.z"] - xb * run["chassis.theta"]))) < 1e-18
    assert np.all(run["mount.energy"] == 0.0) and np.all(run["mount.frontLeft.deflection"] == 0.0)


AUDITS = [
    # Measured residual: 2.0e-10 J of 1.0e3 J road work; 0.9 s.
    ("sine MRE 2 A, phase 1 rad", dict(road=dict(profile="sine", phase_left_right=1.0)), 2e-9),
    # Measured: 2.3e-10 J of 9.1e2 J; 0.5 s.
    ("left bump MRE 0.5 A", dict(current=0.5, road=dict(profile="bump", sides="left")), 2e-9),
    # Measured: 5.3e-9 J of 5.8e2 J; 0.3 s.
    ("right bump bolted", dict(mount="bolted", road=dict(profile="bump", sides="right", height=0.08)), 5e-8),
]


@pytest.mark.parametrize("name, kwargs, bound", AUDITS, ids=[a[0] for a in AUDITS])
def test_energy_audit_closes_with_roll(name, kwargs, bound):
    t = np.linspace(0.0, 1.5, 1501)
    run = fc.simulate(t, audit=True, **kwargs, **TIGHT)
    assert np.max(np.abs(run["chassis.phi"])) > 1e-3
    residual = np.max(np.abs(run["residual"]))
    print(f"{name}: residual {residual:.2e} J of {run['road_work'].max():.2e} J")
    assert residual < bound
    if kwargs["road"]["profile"] == "sine":
        # The integrated pad energy against the reported power's quadrature (on the bumps their
        # kinks would be the quadrature's error). Measured: 1.6e-8 of 5.3 J.
        energy = run["mount.energy"]
        quadrature = cumulative_simpson(run["mount.power"], x=t, initial=0.0)
        error = np.max(np.abs(quadrature - energy)) / energy[-1]
        print(f"  mount.energy against the quadrature of mount.power: {error:.2e} of {energy[-1]:.1f} J")
        assert error < 2e-7


@SLOW_CI
@SLOW
@pytest.mark.parametrize("mode", ["passive", "semiActive"])
def test_ten_seconds_on_the_same_road_are_the_half_car(mode):
    """The symmetric cases over 10 s (costs 6 s passive, 25 s semi-active)."""
    t = np.linspace(0.0, 10.0, 10001)
    full = fc.simulate(t, mode=mode, **TIGHT)
    half = rm.simulate(t, **TIGHT) if mode == "passive" else cr.simulate(t, **TIGHT)
    assert_symmetric(full)
    errors = heave_pitch_errors(full, half, controlled=mode != "passive")
    commands = {key: errors.pop(key) for key in list(errors) if key.endswith("currentCommand")}
    worst = max(errors, key=errors.get)
    print(
        f"10 s {mode}: {errors[worst]:.2e} ({worst})", commands and f"commands {max(commands.values()):.2e}"
    )
    assert errors[worst] < (1e-9 if mode == "passive" else 1e-8)
