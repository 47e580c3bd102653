"""MRBDFullCar.fmu through fmpy (docs/full-car.md): with the same road on both sides it is
MRBDHalfCar (heave and pitch equal, roll exactly 0); with a left-right phase on the sine and with
independent ISO 8608 roads per side it rolls and agrees with the independent reference
(mrbd.full_car_reference); both standards and both interfaces; bad values are refused.
"""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT
from mrbd import full_car_reference as fc

FULL = {
    "fmi2": ROOT / "target" / "fmu" / "MRBDFullCar.fmu",
    "fmi3": ROOT / "target" / "fmu" / "fmi3" / "MRBDFullCar.fmu",
}
HALF = ROOT / "target" / "fmu" / "MRBDHalfCar.fmu"
HEAVE_PITCH = ("battery.z", "battery.v", "battery.a", "battery.theta", "battery.omega", "battery.alpha")
HEAVE_PITCH += ("chassis.z", "chassis.v", "chassis.a", "chassis.theta", "chassis.omega", "chassis.alpha")
HEAVE_PITCH += ("mount.power", "mount.energy")
ROLL = tuple(
    f"{body}.{n}" for body in ("battery", "chassis") for n in ("phi", "rollRate", "rollAcceleration")
)
V20, V60 = 20 / 3.6, 60 / 3.6  # m/s


def run(fmu, start, outputs, stop=20.0, interval=1e-3, fmi_type="CoSimulation"):
    return simulate_fmu(
        str(fmu),
        stop_time=stop,
        output_interval=interval,
        start_values=start,
        output=list(outputs),
        fmi_type=fmi_type,
    )


def peak_error(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
@pytest.mark.parametrize("model", ["MRBDFullCar", "MRBDPack4", "FullCarBody"])
def test_fmpy_validates_the_full_car_and_its_parts(standard, model):
    assert validate_fmu(str(FULL[standard].with_name(f"{model}.fmu"))) == []


@pytest.mark.parametrize(
    "case",
    [{"mount": 2}, {"mount": 1}, {"mount": 2, "control.mode": 2}, {"mount": 2, "road.profile": 3}],
    ids=["mre", "bolted", "semiActive", "bump"],
)
def test_with_the_same_road_on_both_sides_the_full_car_is_the_half_car(case):
    # Both at solver.tolerance 1e-11 (at the default tolerance they differ by the integrators' step
    # choices); the full car's defaults are the half car's mapped (docs/full-car.md).
    start = dict(case, **{"solver.tolerance": 1e-11})
    half = run(HALF, start, HEAVE_PITCH + ("mount.front.force", "wheel.rear.z"))
    corners = ("mount.frontLeft.force", "mount.frontRight.force", "wheel.rearLeft.z", "wheel.rearRight.z")
    full = run(FULL["fmi2"], start, HEAVE_PITCH + ROLL + corners)
    worst = max(peak_error(full[n], half[n]) for n in HEAVE_PITCH if np.max(np.abs(half[n])) > 0)
    # Measured: 1.0e-11 (MRE 2 A), 6.6e-12 (bolted), 1.7e-10 (semi-active), 1.2e-11 (bump) of peak; the
    # bound is the one the full car promises (docs/full-car.md).
    assert worst <= 1e-9, worst
    for n in ROLL:
        assert np.all(full[n] == 0.0), n
    # Left equals right bit for bit, and a pair is the half car's element.
    assert np.array_equal(full["mount.frontLeft.force"], full["mount.frontRight.force"])
    assert np.array_equal(full["wheel.rearLeft.z"], full["wheel.rearRight.z"])
    pair = full["mount.frontLeft.force"] + full["mount.frontRight.force"]
    assert peak_error(pair, half["mount.front.force"]) <= 1e-9
    assert peak_error(full["wheel.rearLeft.z"], half["wheel.rear.z"]) <= 1e-9


ROLL_CASES = {
    "sine 90 deg": (
        {"road.phaseLeftRight": math.pi / 2},
        dict(road=dict(profile="sine", phase_left_right=math.pi / 2)),
        V20,
    ),
    "ISO C seeds 1 and 2": (
        {"road.profile": 2, "road.iso.class": 3, "road.iso.seed": 1, "road.iso.seedRight": 2, "speed": V60},
        dict(speed=V60, road=dict(profile="iso8608", iso_class="C", seed=1, seed_right=2)),
        V60,
    ),
}


@pytest.mark.parametrize("name", list(ROLL_CASES))
@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_the_rolling_car_agrees_with_the_reference(name, fmi_type):
    start, reference_kw, speed = ROLL_CASES[name]
    stop = 4.0
    names = HEAVE_PITCH[:-2] + ROLL + ("mount.rearRight.force", "wheel.frontLeft.z", "road.frontRight.height")
    fmu = run(
        FULL["fmi2"],
        dict(start, **{"solver.tolerance": 1e-10, "speed": speed}),
        names,
        stop=stop,
        interval=1e-2,
        fmi_type=fmi_type,
    )
    ref = fc.simulate(fmu["time"], current=2.0, **reference_kw, rtol=1e-11, atol=1e-13)
    errors = {n: peak_error(fmu[n], ref[n]) for n in names}
    # Measured, largest over the outputs: Co-Simulation 9.1e-11 (sine) and 2.9e-10 (ISO) of peak, against
    # the promised 1e-6; Model Exchange under fmpy's CVode at its own tolerance 9.1e-7 and 1.8e-7 (10x).
    bound = 1e-6 if fmi_type == "CoSimulation" else 1e-5
    assert max(errors.values()) <= bound, errors
    assert np.max(np.abs(fmu["battery.phi"])) > 1e-3, "the battery rolls"


def test_fmi3_gives_the_fmi2_results():
    start = {"road.phaseLeftRight": math.pi / 2}
    names = ("battery.phi", "battery.a", "mount.frontLeft.force")
    a = run(FULL["fmi2"], start, names, stop=2.0)
    b = run(FULL["fmi3"], start, names, stop=2.0)
    for n in names:
        assert np.array_equal(a[n], b[n]), n


def test_a_bump_on_the_left_rolls_the_car_left_side_up_first():
    out = run(
        FULL["fmi2"],
        {"road.profile": 3, "road.bump.sides": 2, "road.bump.height": 0.05},
        ("chassis.phi", "road.frontLeft.height", "road.frontRight.height"),
        stop=3.0,
    )
    assert np.max(out["road.frontLeft.height"]) == pytest.approx(0.05)
    assert np.all(out["road.frontRight.height"] == 0.0)
    first = np.argmax(np.abs(out["chassis.phi"]) > 1e-5)
    assert out["chassis.phi"][first] > 0.0, "left side up"


@pytest.mark.parametrize("phase", [-0.1, 2 * math.pi, 7.0])
def test_a_phase_outside_0_to_2pi_is_refused(phase):
    with pytest.raises(Exception) as refused:
        run(FULL["fmi2"], {"road.phaseLeftRight": phase}, ("battery.z",), stop=0.1)
    assert refused.value is not None
