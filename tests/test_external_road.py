"""MRBDHalfCar with road.source = external, fed the internal road's sine
(docs/road.md: front z = A·sin(2π·v·t/λ) from t = 0, the rear the same L/v
later with a flat approach, L = l_f + l_r) at every communication point, must
reproduce the internal-road run; with the exact input derivatives set it must
come closer.

Inside a step the FMU ramps z with the velocity input and holds the velocity
(no derivatives), or ramps both with their derivatives. Holding the road
velocity delays the tyre damping force by h/2 on average, a relative error of
about (c_t·ω/k_t)·(ω·h/2) ≈ 0.035 · 0.009 ≈ 3e-4 at 1 ms and 2.78 Hz: the
inputs-only error is first order in h and about 4.5e-4 of the peak at 1 ms,
not below 1e-4 (that takes 0.25 ms). With the derivatives only z's missing
a·τ²/2 is left, second order, about 1e-4 at 1 ms. The test checks both
orders between 1 ms and 0.5 ms. L/v = 0.405 s lies on both grids, so the
rear tyre's kink falls on a communication point."""

import numpy as np

ROAD_SOURCE_EXTERNAL = 2
MOUNT_MRE = 2
STEPS = (1e-3, 5e-4)
STOP_TIME = 3.0
START = {"speed": 20 / 3.6, "current": 2.0, "mount": MOUNT_MRE}
ROAD_INPUTS = ["road.front.z", "road.rear.z", "road.front.v", "road.rear.v"]
OUTPUTS = [
    "battery.z",
    "battery.a",
    "battery.theta",
    "chassis.z",
    "chassis.a",
    "chassis.theta",
    "wheel.front.z",
    "wheel.rear.z",
    "mount.front.force",
    "mount.rear.force",
    "road.front.height",
    "road.rear.height",
]


def sine_road(t, amplitude, wavelength, speed):
    """Height, its first and second time derivative of the road under a tyre
    that reaches the sine at t = 0 (flat before)."""
    if t < 0:
        return 0.0, 0.0, 0.0
    w = 2 * np.pi * speed / wavelength
    return amplitude * np.sin(w * t), amplitude * w * np.cos(w * t), -amplitude * w**2 * np.sin(w * t)


def run_external(d, step, with_derivatives):
    d.initialize(dict(START, **{"road.source": ROAD_SOURCE_EXTERNAL}))
    amplitude, wavelength, speed, l_f, l_r = d.get(
        ["road.amplitude", "road.wavelength", "speed", "vehicle.l_f", "vehicle.l_r"]
    )
    delay = (l_f + l_r) / speed
    vrs = [d.variables[n].valueReference for n in ROAD_INPUTS]
    n_steps = int(round(STOP_TIME / step))
    rows = []
    for n in range(n_steps + 1):
        t = n * step
        zf, vf, af = sine_road(t, amplitude, wavelength, speed)
        zr, vr, ar = sine_road(t - delay, amplitude, wavelength, speed)
        d.fmu.setReal(vrs, [zf, zr, vf, vr])
        if with_derivatives:
            d.fmu.setRealInputDerivatives(vrs, [1] * 4, [vf, vr, af, ar])
        # Outputs at t_n with the inputs of t_n, as the internal road gives them.
        rows.append(d.get(OUTPUTS))
        if n < n_steps:
            d.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=(n + 1) * step - t)
    return np.array(rows)


def relative_error(run, reference):
    """Per output: max |run - reference| / max |reference|."""
    return np.max(np.abs(run - reference), axis=0) / np.max(np.abs(reference), axis=0)


def errors_at(make_instance, step):
    """(inputs only, with derivatives): per output max error / peak at `step`."""
    internal = make_instance(f"internal-{step:g}")
    internal.initialize(START)
    result = internal.run(STOP_TIME, step, OUTPUTS)
    reference = np.column_stack([result[n] for n in OUTPUTS])
    plain = relative_error(run_external(make_instance(f"external-{step:g}"), step, False), reference)
    ramped = relative_error(run_external(make_instance(f"external-der-{step:g}"), step, True), reference)
    return plain, ramped


def test_external_road_reproduces_the_internal_road(make_instance):
    (plain, ramped), (plain_fine, ramped_fine) = (errors_at(make_instance, h) for h in STEPS)
    print(f"\nexternal vs internal road, {STOP_TIME:g} s: max error / peak")
    print(
        f"{'output':18s}"
        + "".join(f"{'inputs ' + format(h * 1e3, 'g') + ' ms':>16s}{'+ derivatives':>15s}" for h in STEPS)
    )
    for i, name in enumerate(OUTPUTS):
        print(f"{name:18s}{plain[i]:16.2e}{ramped[i]:15.2e}{plain_fine[i]:16.2e}{ramped_fine[i]:15.2e}")
    print(
        f"{'largest':18s}{plain.max():16.2e}{ramped.max():15.2e}{plain_fine.max():16.2e}{ramped_fine.max():15.2e}"
    )
    order_plain = np.log2(plain.max() / plain_fine.max())
    order_ramped = np.log2(ramped.max() / ramped_fine.max())
    print(f"observed order: inputs only {order_plain:.2f}, with derivatives {order_ramped:.2f}")

    assert plain.max() < 1e-3, dict(zip(OUTPUTS, plain))
    assert ramped.max() < 0.3 * plain.max(), (ramped.max(), plain.max())
    assert 0.8 < order_plain < 1.4
    assert order_ramped > 1.8
    # The road under the tyres at the communication points is the input itself.
    heights = [OUTPUTS.index("road.front.height"), OUTPUTS.index("road.rear.height")]
    assert np.all(plain[heights] < 1e-12) and np.all(ramped[heights] < 1e-12)
