"""The derivatives a co-simulation master reads from MRBDPack and HalfCarBody.

* fmi2GetDirectionalDerivative of MRBDPack's outputs with respect to its four
  chassis inputs against central finite differences of the outputs (the
  outputs follow a changed input at once, without a step), at states along a
  run driven by a sinusoidal chassis motion, and against the Jacobian written
  out from the independent reference's mount law (mrbd.reference):
  the FMU's are exact (chain rule), so those agree to rounding.
* fmi2GetRealOutputDerivatives of pack.force is its time derivative along
  the trajectory the FMU will take in the next step, i.e. with the inputs
  moving as their input derivatives say. So it must match a finite
  difference in time over a small step taken with those same input
  derivatives, and it must change when they change (held inputs give a
  different, equally checkable, derivative).
* HalfCarBody's output derivatives of the chassis position outputs are its
  velocity outputs and those of the velocities its accelerations (to the
  documented ~1e-9 of a difference along the solution).
"""

import tempfile
from pathlib import Path

import numpy as np
import pytest

from mrbd import reference as reference_model
from mrbd.fmu_driver import Driver

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
CHASSIS = ["chassis.z", "chassis.theta", "chassis.v", "chassis.omega"]
UNKNOWNS = ["pack.force", "pack.moment", "battery.a", "mount.front.force", "mount.rear.force"]
STEP = 1e-3
CHECK_TIMES = (0.25, 0.6, 1.1)
#: Chassis heave and pitch amplitude [m], [rad] and frequency [Hz]: road-like motion.
HEAVE, PITCH, FREQUENCY = 0.02, 0.01, 2.78


def chassis_motion(t):
    """(z, theta, v, omega) and their time derivatives at t."""
    w = 2 * np.pi * FREQUENCY
    s, c, s2, c2 = np.sin(w * t), np.cos(w * t), np.sin(w * t + 1.0), np.cos(w * t + 1.0)
    values = np.array([HEAVE * s, PITCH * s2, HEAVE * w * c, PITCH * w * c2])
    rates = np.array([HEAVE * w * c, PITCH * w * c2, -HEAVE * w**2 * s, -PITCH * w**2 * s2])
    return values, rates


@pytest.fixture(scope="module")
def extracted():
    import fmpy

    with tempfile.TemporaryDirectory(prefix="mrbd_derivatives_") as tmp:
        out = {}
        for name in ("MRBDPack", "HalfCarBody"):
            path = FMU_DIR / f"{name}.fmu"
            if not path.is_file():
                pytest.fail(f"{path} is missing: build it with bash validation/build_fmu.sh")
            out[name] = (
                fmpy.extract(str(path), unzipdir=str(Path(tmp) / name)),
                fmpy.read_model_description(str(path)),
            )
        yield out


@pytest.fixture()
def pack(extracted):
    d = Driver(*extracted["MRBDPack"], name="pack-derivatives")
    d.initialize({"current": 2.0})
    yield d
    d.free()


def refs(d, names):
    return [d.variables[n].valueReference for n in names]


def set_inputs(d, values, rates):
    d.fmu.setReal(refs(d, CHASSIS), list(values))
    d.fmu.setRealInputDerivatives(refs(d, CHASSIS), [1] * 4, list(rates))


def drive_to(d, t_end):
    """Steps the pack with the chassis motion, its derivatives set, to t_end."""
    while d.time < t_end - 1e-12:
        set_inputs(d, *chassis_motion(d.time))
        d.step(STEP)
    set_inputs(d, *chassis_motion(d.time))


def reference_jacobian(deflections, current=2.0):
    """d(UNKNOWNS)/d(CHASSIS) from the reference's pad law F = n·(k0·δ + c0·δ' + α·sinh(β·δ)),
    with δ_i = z + r_i·θ − (battery attachment), r_i = r_f, r_r."""
    p = reference_model.vehicle_params()
    m = reference_model.mre_params("optimized", current)
    n_pad = 2
    arms = np.array([p["r_f"], p["r_r"]])
    stiffness = n_pad * (m["k0"] + m["alpha"] * m["beta"] * np.cosh(m["beta"] * np.asarray(deflections)))
    damping = n_pad * m["c0"]
    # Rows F_1, F_2 (mount forces on the battery) over z, theta, v, omega.
    mounts = np.array([[k, k * r, damping, damping * r] for k, r in zip(stiffness, arms)])
    return np.vstack(
        [-mounts.sum(axis=0), -(arms[:, None] * mounts).sum(axis=0), mounts.sum(axis=0) / p["m_b"], mounts]
    )


def test_directional_derivatives_match_central_differences(pack):
    knowns = refs(pack, CHASSIS)
    unknowns = refs(pack, UNKNOWNS)
    # Steps of about 1e-5 of each input's scale: truncation ~1e-10, rounding ~1e-11.
    deltas = np.array([HEAVE, PITCH, HEAVE * 17.5, PITCH * 17.5]) * 1e-5
    worst = worst_reference = 0.0
    for t in CHECK_TIMES:
        drive_to(pack, t)
        x = np.array(pack.get(CHASSIS))
        deflection = pack.get(["mount.front.deflection", "mount.rear.deflection"])
        jacobian = np.column_stack(
            [pack.fmu.getDirectionalDerivative(unknowns, knowns, list(np.eye(4)[j])) for j in range(4)]
        )
        differences = np.zeros_like(jacobian)
        for j in range(4):
            columns = []
            for sign in (+1, -1):
                shifted = x.copy()
                shifted[j] += sign * deltas[j]
                pack.fmu.setReal(knowns, list(shifted))
                columns.append(np.array(pack.get(UNKNOWNS)))
            differences[:, j] = (columns[0] - columns[1]) / (2 * deltas[j])
        pack.fmu.setReal(knowns, list(x))
        # A seed is applied linearly: J·s for a mixed direction.
        seed = np.array([0.3, -1.7, 0.05, 2.0])
        mixed = np.array(pack.fmu.getDirectionalDerivative(unknowns, knowns, list(seed)))
        assert np.allclose(mixed, jacobian @ seed, rtol=1e-12, atol=0)

        scale = np.max(np.abs(differences), axis=1, keepdims=True)
        relative = np.abs(jacobian - differences) / np.maximum(np.abs(differences), 1e-9 * scale)
        analytic = reference_jacobian(deflection)
        from_reference = np.abs(jacobian - analytic) / np.abs(analytic)
        worst = max(worst, float(relative.max()))
        worst_reference = max(worst_reference, float(from_reference.max()))
        print(
            f"\nt = {t:g} s, mount deflections {deflection[0] * 1e3:.2f}, {deflection[1] * 1e3:.2f} mm: "
            f"largest relative difference {relative.max():.1e} from central differences, "
            f"{from_reference.max():.1e} from the reference's Jacobian"
        )
        for name, row_j, row_d in zip(UNKNOWNS, jacobian, differences):
            print(
                f"  {name:18s} "
                + " ".join(f"{a: .6e}" for a in row_j)
                + "   (central differences "
                + " ".join(f"{b: .6e}" for b in row_d)
                + ")"
            )
        # Measured: at most 2.7e-9.
        assert np.all(relative < 3e-8), relative
        assert np.all(from_reference < 1e-12), from_reference
    print(
        f"largest relative difference over {len(CHECK_TIMES)} states: {worst:.1e} from central differences, "
        f"{worst_reference:.1e} from the reference's Jacobian"
    )


def time_difference(d, state, values, rates, h):
    """(pack.force after a step h - pack.force now) / h from `state`."""
    d.fmu.setFMUstate(state)
    set_inputs(d, values, rates)
    before = d.get(["pack.force"])[0]
    d.fmu.doStep(currentCommunicationPoint=d.time, communicationStepSize=h)
    return (d.get(["pack.force"])[0] - before) / h


def test_output_derivative_of_the_pack_force_is_its_rate_along_the_next_step(pack):
    vr = refs(pack, ["pack.force"])
    for t in CHECK_TIMES:
        drive_to(pack, t)
        values, rates = chassis_motion(pack.time)
        state = pack.fmu.getFMUstate()
        try:
            reported = {}
            differenced = {}
            # "ramped": the inputs move as the chassis does; "held": every input derivative 0.
            for label, r in (("ramped", rates), ("held", np.zeros(4))):
                pack.fmu.setFMUstate(state)
                set_inputs(pack, values, r)
                reported[label] = pack.fmu.getRealOutputDerivatives(vr, [1])[0]
                # Forward differences, Richardson-extrapolated: error O(h²), ~1e-5
                # here (the pack's mount modes are near 100 rad/s); the
                # integrator's 1e-8 tolerance adds ~1e-5 more at this h.
                h = 5e-5
                coarse = time_difference(pack, state, values, r, h)
                fine = time_difference(pack, state, values, r, h / 2)
                differenced[label] = 2 * fine - coarse
            pack.fmu.setFMUstate(state)
        finally:
            pack.fmu.freeFMUstate(state)
        print(
            f"\nt = {t:g} s: d(pack.force)/dt reported / from differences: ramped {reported['ramped']:.6e} / "
            f"{differenced['ramped']:.6e}, held {reported['held']:.6e} / {differenced['held']:.6e} N/s"
        )
        for label in ("ramped", "held"):
            assert reported[label] == pytest.approx(differenced[label], rel=1e-4), label
        assert abs(reported["ramped"] - reported["held"]) > 1e-2 * abs(reported["ramped"])


def test_body_output_derivatives_are_its_rate_outputs(extracted):
    body = Driver(*extracted["HalfCarBody"], name="body-derivatives")
    try:
        body.initialize({"speed": 20 / 3.6})
        pack_inputs = refs(body, ["pack.force", "pack.moment"])
        for _ in range(600):
            # A pack force and moment of the size the pack gives.
            body.fmu.setReal(pack_inputs, [800 * np.sin(17.5 * body.time), 300 * np.cos(17.5 * body.time)])
            body.step(STEP)
        reported = body.fmu.getRealOutputDerivatives(refs(body, ["chassis.z", "chassis.v"]), [1, 1])
        v, a = body.get(["chassis.v", "chassis.a"])
        # Measured: 1.5e-12 (relative).
        assert reported == pytest.approx([v, a], rel=1.5e-11) and abs(a) > 0
    finally:
        body.free()
