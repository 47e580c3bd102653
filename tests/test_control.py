"""The FMU's semi-active controller (control.mode = semiActive, docs/controller.md)
and its external current command (control.mode = external), against the
independent mrbd.controller_reference and against the passive FMU."""

import numpy as np
import pytest

from mrbd import controller_reference as cr
from mrbd.fmi_logging import MESSAGES
from mrbd.fmu_driver import Driver

PASSIVE, SEMI_ACTIVE, EXTERNAL = 1, 2, 3
V20 = 20 / 3.6
I_MAX = 2.0
EPSILON_H = 1e3  # N^2, control.epsilonH default
TAU = 0.01  # s, control.coilTimeConstant default
# The reference at rtol 1e-8 is within ~2e-6 of the peak of its rtol-1e-12 run over 20 s.
REF_TOL = dict(rtol=1e-8, atol=1e-10)
COMPARED = (
    "battery.a",
    "battery.z",
    "mount.front.force",
    "mount.rear.force",
    "mount.front.current",
    "mount.rear.current",
    "control.surface",
    "control.forceDemand",
)
RECORDED = COMPARED + ("control.front.currentCommand", "control.rear.currentCommand")


def run(unzipdir, model_description, start_values, stop_time, name, step=1e-3, names=RECORDED):
    d = Driver(unzipdir, model_description, name=name)
    try:
        d.initialize(dict({"speed": V20}, **start_values))
        return d.run(stop_time, step, list(names))
    finally:
        d.free()


def peak_error(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.fixture(scope="module")
def semi_active(unzipdir, model_description):
    """The default semi-active run, 20 s at 1 ms, and the reference on its time grid."""
    fmu = run(unzipdir, model_description, {"control.mode": SEMI_ACTIVE}, 20.0, "semi-active")
    return fmu, cr.simulate(fmu["time"], speed=V20, **REF_TOL)


def test_currents_stay_in_range(semi_active):
    fmu, _ = semi_active
    for key in (
        "mount.front.current",
        "mount.rear.current",
        "control.front.currentCommand",
        "control.rear.currentCommand",
    ):
        assert np.all((fmu[key] >= 0.0) & (fmu[key] <= I_MAX)), key
        assert fmu[key].min() < 0.1 and fmu[key].max() > 1.9, key  # the law switches


@pytest.mark.parametrize("side", ["front", "rear"])
def test_clipped_law_holds_at_every_output_point(semi_active, side):
    """I_cmd = I_max H((F_c/2 - F_i) F_i), H(u) = (1 + tanh(u/eps_H))/2, from the outputs."""
    fmu, _ = semi_active
    force = fmu[f"mount.{side}.force"]
    u = (fmu["control.forceDemand"] / 2 - force) * force
    cmd = fmu[f"control.{side}.currentCommand"]
    # Measured: 4.4e-16 A (the same formula in Rust and numpy; rounding).
    assert np.max(np.abs(cmd - I_MAX * 0.5 * (1 + np.tanh(u / EPSILON_H)))) < 5e-15
    # Above I_max/2 exactly when u > 0 (a |u| below ~1e-13 N^2 rounds H to 1/2).
    clear = np.abs(u) > 1e-9
    assert np.array_equal(cmd[clear] > I_MAX / 2, u[clear] > 0.0)
    assert np.mean(u > 0.0) > 0.1 and np.mean(u < 0.0) > 0.1  # both branches are exercised


@pytest.mark.parametrize("name", COMPARED)
def test_semi_active_matches_the_reference(semi_active, name):
    fmu, ref = semi_active
    assert fmu["time"][-1] == pytest.approx(20.0) and fmu["time"].size == 20001
    error = peak_error(fmu[name], ref[name])
    # Measured: at most 8.6e-7 of the peak.
    assert error < 1e-5, f"{name}: {error:.2e} of peak"


def test_semi_active_is_not_the_passive_run(semi_active, unzipdir, model_description):
    fmu, _ = semi_active
    passive = run(unzipdir, model_description, {"current": 2.0}, 20.0, "passive-2A", names=("battery.a",))
    assert peak_error(fmu["battery.a"], passive["battery.a"]) > 0.05


def test_external_command_is_clamped_with_one_warning(make_instance):
    d = make_instance("external-clamp")
    d.initialize({"speed": V20, "control.mode": EXTERNAL})
    names = [
        "control.front.currentCommand",
        "control.rear.currentCommand",
        "mount.front.current",
        "mount.rear.current",
    ]
    for k, (front, rear) in enumerate([(3.0, -1.0), (2.5, -0.5), (1e3, -1e3)] * 10):
        d.set_values({"mount.front.currentCommand": front, "mount.rear.currentCommand": rear})
        d.step(0.01)
        cmd_front, cmd_rear, i_front, i_rear = d.get(names)
        assert (cmd_front, cmd_rear) == (I_MAX, 0.0), k
        assert i_front == I_MAX  # I(0) = I_max and the command holds it there (measured: exactly)
        # Measured: at most 2.4e-9 A from the exponential.
        assert i_rear == pytest.approx(I_MAX * np.exp(-d.time / TAU), abs=2.5e-8)
    warnings = [m for m in MESSAGES if m[0] == d.name and m[2] == "logStatusWarning"]
    assert len(warnings) == 1 and warnings[0][1] == 1, warnings  # fmi2Warning, once per instance


def test_external_constant_command_settles_to_the_passive_result(unzipdir, model_description):
    names = ("battery.z", "mount.front.current", "mount.rear.current")
    ext = run(
        unzipdir,
        model_description,
        {"control.mode": EXTERNAL, "mount.front.currentCommand": 1.0, "mount.rear.currentCommand": 1.0},
        6.0,
        "external-1A",
        names=names,
    )
    passive = run(unzipdir, model_description, {"current": 1.0}, 6.0, "passive-1A", names=names)
    t = ext["time"]
    for key in ("mount.front.current", "mount.rear.current"):
        assert np.all(passive[key] == 1.0)
        # The coil starts at I_max and follows the 1 A command with tau_coil.
        # Measured: 1.0e-9 A.
        assert np.max(np.abs(ext[key] - passive[key] - np.exp(-t / TAU))) < 1e-8, key
        assert np.max(np.abs(ext[key] - passive[key])[t >= 10 * TAU]) < 1e-4, key
    diff = np.abs(ext["battery.z"] - passive["battery.z"]) / np.max(np.abs(passive["battery.z"]))
    assert np.max(diff[t < 1.0]) > 1e-5  # the start-up at 2 A shows...
    assert np.max(diff[t > 5.0]) < 1e-2 * np.max(diff[t < 1.0])  # ...and dies away


def test_external_command_matches_the_reference(unzipdir, model_description):
    command = (1.5, 0.4)
    fmu = run(
        unzipdir,
        model_description,
        {
            "control.mode": EXTERNAL,
            "mount.front.currentCommand": command[0],
            "mount.rear.currentCommand": command[1],
        },
        4.0,
        "external-ref",
    )
    ref = cr.simulate(fmu["time"], speed=V20, mode="external", command=command, **REF_TOL)
    for name in (
        "battery.a",
        "battery.z",
        "mount.front.force",
        "mount.rear.force",
        "mount.front.current",
        "mount.rear.current",
    ):
        # Measured: at most 7.6e-8 of the peak.
        assert peak_error(fmu[name], ref[name]) < 1e-6, name
    assert np.all(fmu["control.front.currentCommand"] == 1.5)


GAINS = {
    "control.lambda": 3.0,
    "control.k": 40.0,
    "control.Gamma": 20.0,
    "control.boundaryLayer": 1.0,
    "control.sigma1": 1e-4,
    "control.sigma2": 1e3,
    "control.initialMassRatio": 0.6,
    "control.epsilonH": 1e5,
    "control.coilTimeConstant": 0.05,
}


@pytest.mark.parametrize("name", GAINS)
def test_every_controller_setting_changes_the_result(semi_active, unzipdir, model_description, name):
    fmu = run(
        unzipdir,
        model_description,
        {"control.mode": SEMI_ACTIVE, name: GAINS[name]},
        2.0,
        f"setting-{name}",
        names=("battery.a",),
    )
    base = semi_active[0]["battery.a"][: fmu["time"].size]
    assert peak_error(fmu["battery.a"], base) > 1e-3


# sigma1 = 1e-4 drives rho_hat onto its floor 0.2/m_b within ~1 s and holds it there.
@pytest.mark.parametrize("name,value", [("k", 40.0), ("sigma1", 1e-4)])
def test_a_changed_gain_is_the_reference_with_that_gain(unzipdir, model_description, name, value):
    fmu = run(
        unzipdir,
        model_description,
        {"control.mode": SEMI_ACTIVE, f"control.{name}": value},
        3.0,
        f"gain-{name}",
    )
    ref = cr.simulate(fmu["time"], speed=V20, control={name: value}, **REF_TOL)
    for name in ("battery.a", "mount.front.force", "mount.rear.current", "control.forceDemand"):
        assert peak_error(fmu[name], ref[name]) < 1e-4, name


def test_gain_is_tunable_between_steps(semi_active, make_instance):
    d = make_instance("tuned")
    d.initialize({"speed": V20, "control.mode": SEMI_ACTIVE})
    before = d.run(2.0, 1e-3, ["battery.a"])
    d.set_values({"control.k": 40.0})
    after = d.run(3.0, 1e-3, ["battery.a"])
    base = semi_active[0]["battery.a"]
    # Bit-identical (measured): the same run until the gain changes.
    np.testing.assert_array_equal(before["battery.a"], base[:2001])
    assert peak_error(after["battery.a"], base[2000:3001]) > 1e-3
