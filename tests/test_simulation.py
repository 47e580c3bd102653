"""The packaged FMU stepped by fmpy: the paper's nine scenarios against the
independent reference, communication-step independence, instances, tunable
current, bad values and standstill."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from mrbd import reference as reference_model

SPEEDS_KMH = (10, 20, 30)
CONFIGS = {
    "bolted": dict(mount=1),
    "mre_1A": dict(mount=2, current=1.0),
    "mre_2A": dict(mount=2, current=2.0),
}
COMPARED = ("battery.z", "battery.a", "mount.front.force", "mount.rear.force")
SET_NAMES = {1: "optimized", 2: "yu2016", 3: "paper_units"}


def start_values(kmh, config, parameter_set=1):
    values = {"speed": kmh / 3.6, "mre.parameterSet": parameter_set}
    values.update(config)
    return values


def simulate(fmu_path, values, stop_time=20.0, step=1e-3, outputs=None):
    return simulate_fmu(
        str(fmu_path),
        start_values=values,
        stop_time=stop_time,
        output_interval=step,
        output=list(outputs) if outputs else None,
    )


def reference(values, t_eval, current_schedule=None):
    return reference_model.simulate(
        t_eval,
        speed=values["speed"],
        mount="bolted" if values.get("mount") == 1 else "mre",
        current=values.get("current", 2.0),
        parameter_set=SET_NAMES[values.get("mre.parameterSet", 1)],
        current_schedule=current_schedule,
    )


def peak_relative_error(a, b):
    """max |a - b| as a fraction of the signal's peak |b|."""
    peak = np.max(np.abs(b))
    return np.max(np.abs(a - b)) / peak if peak > 0 else np.max(np.abs(a - b))


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("kmh", SPEEDS_KMH)
def test_paper_scenario_matches_the_independent_reference(fmu_path, kmh, config):
    values = start_values(kmh, CONFIGS[config])
    result = simulate(fmu_path, values, outputs=COMPARED)
    t = result["time"]
    assert t[-1] == pytest.approx(20.0, rel=1e-12) and len(t) == 20001
    ref = reference(values, t)
    for name in COMPARED:
        error = peak_relative_error(result[name], ref[name])
        # Measured: at most 1.43e-8 (20 km/h bolted, mount.rear.force); the FMU's
        # default solver.tolerance is 1e-8, the reference's rtol 1e-11.
        assert error < 1.5e-7, f"{name}: {error:.2e} of peak"
    # Not a trivially quiet run: the battery moves by 15-64 mm peak to peak.
    assert np.ptp(result["battery.z"]) > 1e-3


@pytest.mark.parametrize(
    "values",
    [
        start_values(10, CONFIGS["bolted"]),
        start_values(20, CONFIGS["mre_1A"]),
        start_values(30, CONFIGS["mre_2A"]),
        start_values(20, CONFIGS["mre_2A"], parameter_set=3),
    ],
    ids=["bolted-10", "mre1A-20", "mre2A-30", "paper_units-20"],
)
def test_results_do_not_depend_on_the_communication_step(fmu_path, model_description, values):
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    fine = simulate(fmu_path, values, step=1e-3, outputs=outputs)
    coarse = simulate(fmu_path, values, step=20e-3, outputs=outputs)
    assert len(coarse["time"]) == 1001
    np.testing.assert_allclose(fine["time"][::20], coarse["time"], rtol=0, atol=1e-12)
    # The integrator's steps follow its error control, not the communication
    # points, and each point is interpolated inside the step that covers it:
    # the same points of a 1 ms and a 20 ms run are bit-identical (measured).
    for name in outputs:
        np.testing.assert_array_equal(fine[name][::20], coarse[name], err_msg=name)


def test_two_instances_in_one_process_are_bit_identical(make_instance):
    names = list(COMPARED) + ["chassis.z", "mount.energy", "mount.front.current"]
    values_ab, values_c = start_values(20, CONFIGS["mre_2A"]), start_values(30, CONFIGS["mre_1A"])

    def step(d, n):
        """Step n (1, 2, ...) of 1 ms; the outputs after it."""
        d.fmu.doStep(currentCommunicationPoint=(n - 1) * 1e-3, communicationStepSize=1e-3)
        return d.get(names)

    def alone(name, values):
        d = make_instance(name)
        d.initialize(values)
        rows = [step(d, n) for n in range(1, 3001)]
        d.free()
        return np.array(rows)

    solo_ab, solo_c = alone("solo-ab", values_ab), alone("solo-c", values_c)
    assert not np.array_equal(solo_ab, solo_c)
    a, b = make_instance("first"), make_instance("second")
    a.initialize(values_ab)
    b.initialize(values_ab)
    rows = {"first": [], "second": [], "third": []}
    running = [a, b]
    # Interleaved: any state shared between instances would show up. Half way
    # a third instance with other parameters (speed, current) joins them.
    for n in range(1, 3001):
        if n == 1501:
            c = make_instance("third")
            c.initialize(values_c)
            rows["third"] = [step(c, k) for k in range(1, n)]
            running.append(c)
        for d in running:
            rows[d.name].append(step(d, n))
    # Each instance equals the same run made alone, bit for bit.
    for name, solo in (("first", solo_ab), ("second", solo_ab), ("third", solo_c)):
        assert np.array_equal(np.array(rows[name]), solo), name


def test_changing_current_between_steps_takes_effect(make_instance):
    names = list(COMPARED) + ["mount.front.current", "mount.rear.current"]
    values = start_values(20, CONFIGS["mre_2A"])
    switched, constant = make_instance("switched"), make_instance("constant")
    for d in (switched, constant):
        d.initialize(values)
    first = switched.run(5.0, 1e-3, names)
    first_constant = constant.run(5.0, 1e-3, names)
    switched.set(current=1.0)
    second = switched.run(10.0, 1e-3, names)
    second_constant = constant.run(10.0, 1e-3, names)
    for name in COMPARED:
        assert np.array_equal(first[name], first_constant[name])
        # After the switch the response differs from the 2 A run ...
        assert np.max(np.abs(second[name][1:] - second_constant[name][1:])) > 1e-3 * np.max(
            np.abs(second_constant[name])
        )
    assert np.all(second["mount.front.current"] == 1.0) and np.all(first["mount.rear.current"] == 2.0)
    # ... at once: the values read right after the set, at t = 5 s before any
    # step, already use 1 A. The state is continuous, the mount forces jump.
    assert second["battery.z"][0] == first["battery.z"][-1]
    assert second["mount.rear.current"][0] == 1.0
    for name in ("mount.front.force", "mount.rear.force"):
        assert second[name][0] != first[name][-1], name
    # ... and equals the reference with the same current schedule (whose
    # current steps are right-continuous: at t = 5 s it has 1 A), the sample
    # at the switch being the one read after the set.
    t = np.concatenate([first["time"][:-1], second["time"]])
    ref = reference(values, t, current_schedule=[(5.0, 1.0)])
    for name in COMPARED:
        fmu = np.concatenate([first[name][:-1], second[name]])
        error = peak_relative_error(fmu, ref[name])
        # Measured: at most 1.0e-8 (mount.rear.force); 2.8e-10 at the switch.
        assert error < 1e-7, f"{name}: {error:.2e} of peak"


# Measured 3.9e-13 and 3.4e-11 of the peak: t - t0 rounds to the last bit of t,
# whose size grows with t0.
@pytest.mark.parametrize("t0,limit", [(7.3, 4e-12), (1000.25, 3.4e-10)])
def test_a_run_started_at_t0_is_the_run_from_0_shifted_by_t0(make_instance, model_description, t0, limit):
    """README, Modelling choices: the front tyre reaches the sine at the
    experiment's start time, so the whole run moves with it (the rear tyre's
    entry too, 0.49 s later at 20 km/h)."""
    outputs = [
        v.name for v in model_description.modelVariables if v.causality == "output" and v.type == "Real"
    ]
    values = start_values(20, CONFIGS["mre_2A"])
    runs = []
    for start in (0.0, t0):
        d = make_instance(f"start-{start}")
        d.initialize(values, start_time=start)
        runs.append(d.run(start + 3.0, 1e-3, outputs))
    from_0, shifted = runs
    # Measured: 8.9e-16 s (ulp(1000 s) is 1.1e-13 s).
    np.testing.assert_allclose(shifted["time"] - t0, from_0["time"], rtol=0, atol=1e-12)
    worst = max(peak_relative_error(shifted[n], from_0[n]) for n in outputs if np.any(from_0[n]))
    assert worst < limit, f"{worst:.2e} of the peak"
    assert np.ptp(from_0["battery.z"]) > 1e-3


@pytest.mark.parametrize(
    "name,value,expected",
    [
        ("current", 3.0, "current = 3 A is outside its range [0, 2] A"),
        ("speed", -1.0, "speed = -1 m/s is outside its range [0, ..] m/s"),
        ("current", float("nan"), "current = NaN is not a finite number"),
    ],
)
def test_out_of_range_values_fail_with_fmi2error_and_a_clear_message(make_instance, name, value, expected):
    d = make_instance(f"bad-{name}")
    with pytest.raises(FMICallException, match=r"fmi2SetReal failed with status 3 \(error\)"):
        d.set_values({name: value})
    assert f"fmi2SetReal: {expected}" in d.messages()


def test_a_bad_current_between_steps_fails_and_the_instance_refuses_to_go_on(make_instance):
    d = make_instance("bad-later")
    d.initialize(start_values(20, CONFIGS["mre_2A"]))
    d.run(0.1, 1e-3, ["battery.z"])
    with pytest.raises(FMICallException, match="status 3"):
        d.set(current=3.0)
    with pytest.raises(FMICallException, match="status 3"):
        d.step(1e-3)
    assert "fmi2DoStep: illegal call in state error" in d.messages()


def test_fixed_parameters_cannot_change_after_initialisation(make_instance):
    d = make_instance("fixed")
    d.initialize(start_values(20, CONFIGS["mre_2A"]))
    with pytest.raises(FMICallException):
        d.set(speed=5.0)
    assert "fmi2SetReal: speed is a fixed parameter and cannot be set after initialisation" in d.messages()


def test_standstill_keeps_everything_at_rest(fmu_path, model_description):
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    result = simulate(fmu_path, {"speed": 0.0}, stop_time=2.0, outputs=outputs)
    for name in outputs:
        expected = 2.0 if name.endswith((".current", ".currentCommand")) else 0.0
        assert np.all(result[name] == expected), name


def test_reset_starts_over_with_default_parameters(make_instance, model_description):
    names = ["battery.z", "mount.front.force", "mount.front.current"]
    fresh = make_instance("fresh")
    fresh.initialize()
    default = fresh.run(1.0, 1e-3, names)
    d = make_instance("reset")
    d.initialize(start_values(30, CONFIGS["bolted"]))
    bolted = d.run(1.0, 1e-3, names)
    d.fmu.reset()
    d.time = 0.0
    # Nothing set after the reset: the start values of modelDescription.xml hold.
    d.fmu.setupExperiment(startTime=0.0)
    d.fmu.enterInitializationMode()
    starts = {
        v.name: float(v.start) for v in model_description.modelVariables if v.name in ("speed", "current")
    }
    assert dict(zip(starts, d.get(list(starts)))) == starts
    assert d.fmu.getInteger([d.variables["mount"].valueReference]) == [2]  # mre, not bolted
    d.fmu.exitInitializationMode()
    again = d.run(1.0, 1e-3, names)
    for name in names:
        assert np.array_equal(again[name], default[name]), name
    assert not np.array_equal(again["battery.z"], bolted["battery.z"])
    assert d.fmu.getRealStatus(2) == pytest.approx(1.0, rel=1e-12)  # fmi2LastSuccessfulTime
