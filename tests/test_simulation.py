"""The packaged FMU stepped by fmpy: the paper's nine scenarios against the
independent reference, communication-step independence, instances, tunable
current, bad values and standstill."""

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException

from mrbd import reference as reference_model

SPEEDS_KMH = (10, 20, 30)
CONFIGS = {"bolted": dict(mount=1), "mre_1A": dict(mount=2, current=1.0), "mre_2A": dict(mount=2, current=2.0)}
COMPARED = ("battery.z", "battery.a", "mount.front.force", "mount.rear.force")
SET_NAMES = {1: "optimized", 2: "yu2016", 3: "paper_units"}


def start_values(kmh, config, parameter_set=1):
    values = {"speed": kmh / 3.6, "mre.parameterSet": parameter_set}
    values.update(config)
    return values


def simulate(fmu_path, values, stop_time=20.0, step=1e-3, outputs=None):
    return simulate_fmu(str(fmu_path), start_values=values, stop_time=stop_time, output_interval=step,
                        output=list(outputs) if outputs else None)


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
    assert t[-1] == pytest.approx(20.0) and len(t) == 20001
    ref = reference(values, t)
    for name in COMPARED:
        error = peak_relative_error(result[name], ref[name])
        assert error < 1e-6, f"{name}: {error:.2e} of peak"
    # Not a trivially quiet run: the battery moves by millimetres.
    assert np.ptp(result["battery.z"]) > 1e-3


@pytest.mark.parametrize(
    "values",
    [start_values(10, CONFIGS["bolted"]), start_values(20, CONFIGS["mre_1A"]),
     start_values(30, CONFIGS["mre_2A"]), start_values(20, CONFIGS["mre_2A"], parameter_set=3)],
    ids=["bolted-10", "mre1A-20", "mre2A-30", "paper_units-20"],
)
def test_results_do_not_depend_on_the_communication_step(fmu_path, model_description, values):
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    fine = simulate(fmu_path, values, step=1e-3, outputs=outputs)
    coarse = simulate(fmu_path, values, step=20e-3, outputs=outputs)
    assert len(coarse["time"]) == 1001
    np.testing.assert_allclose(fine["time"][::20], coarse["time"], rtol=0, atol=1e-12)
    for name in outputs:
        a, b = fine[name][::20], coarse[name]
        peak = np.max(np.abs(fine[name]))
        if peak == 0:
            assert np.all(b == 0), name
            continue
        assert np.max(np.abs(a - b)) / peak < 1e-6, f"{name}: {np.max(np.abs(a - b)) / peak:.2e}"


def test_two_instances_in_one_process_are_bit_identical(make_instance):
    names = list(COMPARED) + ["chassis.z", "mount.energy"]
    a, b = make_instance("first"), make_instance("second")
    values = start_values(20, CONFIGS["mre_2A"])
    a.initialize(values)
    b.initialize(values)
    rows_a, rows_b = [], []
    # Interleaved: any shared state between instances would show up.
    for n in range(1, 3001):
        for d, rows in ((a, rows_a), (b, rows_b)):
            d.fmu.doStep(currentCommunicationPoint=(n - 1) * 1e-3, communicationStepSize=1e-3)
            rows.append(d.get(names))
    assert np.array_equal(np.array(rows_a), np.array(rows_b))
    # A third instance with other parameters alongside does not disturb them.
    c = make_instance("third")
    c.initialize(start_values(30, CONFIGS["bolted"]))
    c.run(0.5, 1e-3, names)
    assert not np.array_equal(c.get(names), a.get(names))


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
        assert np.max(np.abs(second[name][1:] - second_constant[name][1:])) > 1e-3 * np.max(np.abs(second_constant[name]))
    assert np.all(second["mount.front.current"][1:] == 1.0) and np.all(first["mount.rear.current"] == 2.0)
    # ... and equals the reference with the same current schedule.
    t = np.concatenate([first["time"], second["time"][1:]])
    ref = reference(values, t, current_schedule=[(5.0, 1.0)])
    for name in COMPARED:
        fmu = np.concatenate([first[name], second[name][1:]])
        # The sample exactly at the switch holds the pre-switch value in the FMU.
        mask = t != 5.0
        assert peak_relative_error(fmu[mask], ref[name][mask]) < 1e-6, name


@pytest.mark.parametrize("name,value,expected", [
    ("current", 3.0, "current = 3 A is outside its range [0, 2] A"),
    ("speed", -1.0, "speed = -1 m/s is outside its range [0, ..] m/s"),
    ("current", float("nan"), "current = NaN is not a finite number"),
])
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


def test_reset_starts_over_with_default_parameters(make_instance):
    d = make_instance("reset")
    d.initialize(start_values(30, CONFIGS["bolted"]))
    first = d.run(1.0, 1e-3, ["battery.z"])
    d.fmu.reset()
    d.time = 0.0
    d.initialize(start_values(30, CONFIGS["bolted"]))
    again = d.run(1.0, 1e-3, ["battery.z"])
    assert np.array_equal(first["battery.z"], again["battery.z"])
    assert d.fmu.getRealStatus(2) == pytest.approx(1.0)  # fmi2LastSuccessfulTime
