"""The model says when it leaves its ground: the validity monitors (validity.* counts, one
logValidity warning per episode), the warnings for parameters without effect, and FMU
states whose values are outside their declared ranges. Each warning is raised when it
should be and silent in the nine paper scenarios."""

import math

import pytest
from fmpy.fmi1 import FMICallException

from mrbd.fmi_logging import MESSAGES
from support.fmi2_abi import OK, WARNING, patch_word, payload
from support.model_exchange import MEInst, model_of

COUNTS = ("validity.tyreLiftOff", "validity.suspensionTravel", "validity.mreDeflection", "validity.mreRate")
#: A wheel hop: a 0.25 m bump at 100 km/h, MRE 1 A (the tyres leave the road on it).
HOP = {"speed": 100 / 3.6, "road.profile": 3, "road.bump.height": 0.25, "current": 1.0}


def validity_messages(d):
    return [(m[1], m[3]) for m in MESSAGES if m[0] == d.name and m[2] == "logValidity"]


def counts(d):
    vrs = [d.variables[n].valueReference for n in COUNTS]
    return dict(zip(COUNTS, d.fmu.getInteger(vrs)))


def run(make_instance, name, start_values, stop_time):
    d = make_instance(name)
    d.initialize(start_values, stop_time=stop_time)
    d.run(stop_time, 1e-2, ["battery.z"])
    return d


@pytest.mark.parametrize("kmh", [10, 20, 30])
@pytest.mark.parametrize("mount", ["bolted", "mre_1A", "mre_2A"])
def test_the_paper_scenarios_are_silent(make_instance, kmh, mount):
    # The paper's scenarios (mrbd_validation.paper.scenarios) over their first 3 s, where
    # the peaks are (the road's entry). Measured over 20 s: pad deflection at most 4.22 mm
    # and rate 126 mm/s (30 km/h, 1 A) against 6 mm and 151 mm/s, suspension 55 mm against
    # 100 mm, no lift-off.
    start = {"speed": kmh / 3.6, "mount": 1 if mount == "bolted" else 2, "mre.parameterSet": 1}
    if mount != "bolted":
        start["current"] = float(mount[4])
    d = run(make_instance, f"validity-paper-{kmh}-{mount}", start, 3.0)
    assert validity_messages(d) == []
    assert counts(d) == dict.fromkeys(COUNTS, 0)


def test_a_wheel_hop_is_counted_and_logged(make_instance):
    d = run(make_instance, "validity-hop", HOP, 2.0)
    c = counts(d)
    # Measured: both tyres lift off once (front at 0.197 s, rear at 0.277 s), the rear
    # suspension exceeds 100 mm once, a pad's deflection once and its rate 8 times.
    assert c == {
        "validity.tyreLiftOff": 2,
        "validity.suspensionTravel": 1,
        "validity.mreDeflection": 1,
        "validity.mreRate": 8,
    }, c
    logged = validity_messages(d)
    assert all(status == WARNING for status, _ in logged)
    lift_offs = [text for _, text in logged if "lifts off" in text]
    assert len(lift_offs) == 2 and "front tyre" in lift_offs[0] and "rear tyre" in lift_offs[1], lift_offs
    # Time, element, value against the limit, with units.
    assert lift_offs[0].startswith("t = 0.19") and " N <= 0 N" in lift_offs[0], lift_offs[0]
    assert len(logged) == sum(c.values())


def test_the_counts_are_zero_before_initialisation_ends_and_the_limits_are_parameters(make_instance):
    d = make_instance("validity-before")
    d.fmu.setupExperiment(startTime=0.0)
    d.fmu.enterInitializationMode()
    assert counts(d) == dict.fromkeys(COUNTS, 0)
    # A travel limit of 1 m and a range factor of 100: the same hop leaves only the tyres.
    wide = {**HOP, "vehicle.suspensionTravel": 1.0, "mre.rangeFactor": 100.0}
    d = run(make_instance, "validity-wide", wide, 2.0)
    assert counts(d) == {**dict.fromkeys(COUNTS, 0), "validity.tyreLiftOff": 2}


def test_results_are_unchanged_by_the_monitors(make_instance):
    # The monitors only observe: a hop run with every monitor tripping and one that trips
    # none (limits moved away) give the same trajectory bit for bit.
    names = ["battery.z", "battery.a", "wheel.front.z", "mount.front.force"]
    tripped = make_instance("validity-tripped")
    tripped.initialize(HOP, stop_time=1.0)
    quiet = make_instance("validity-quiet")
    quiet.initialize({**HOP, "vehicle.suspensionTravel": 1.0, "mre.rangeFactor": 100.0}, stop_time=1.0)
    a, b = (x.run(1.0, 1e-3, names) for x in (tripped, quiet))
    for n in names:
        assert a[n].tobytes() == b[n].tobytes(), n
    assert sum(counts(tripped).values()) > sum(counts(quiet).values())


def test_a_parameter_without_effect_is_named(make_instance):
    # Away from the start value (0.1 m) only: an importer that writes every start value
    # must not be told about nineteen parameters it never chose.
    d = make_instance("validity-bump-on-sine")
    d.initialize({"road.bump.height": 0.2})
    (warning,) = validity_messages(d)
    assert warning[0] == WARNING
    assert warning[1].startswith("road.bump.height = 0.2 is set") and "not the bump" in warning[1], warning
    d = make_instance("validity-gains-passive")
    d.initialize({"control.k": 20.0, "mount": 1, "current": 1.0})
    texts = sorted(t for _, t in validity_messages(d))
    assert len(texts) == 2 and texts[0].startswith("control.k = 20") and texts[1].startswith("current = 1")
    assert "mount = bolted" in texts[1]
    # Used, or left at the start value: silent.
    d = make_instance("validity-used")
    d.initialize(
        # The leakage law: the paper's has its own warning (it drifts; tests/test_adaptation.py).
        {
            "road.profile": 3,
            "road.bump.height": 0.1,
            "control.mode": 2,
            "control.adaptation": 2,
            "control.k": 20.0,
        }
    )
    assert validity_messages(d) == []


def test_a_standstill_on_the_internal_road_is_named(make_instance):
    d = make_instance("validity-standstill")
    d.initialize({"speed": 0.0})
    (warning,) = validity_messages(d)
    assert warning[1].startswith("speed = 0 on the internal road"), warning
    d = make_instance("validity-standstill-external")
    d.initialize({"speed": 0.0, "road.source": 2})
    assert validity_messages(d) == []


@pytest.fixture(scope="module")
def me_model(model_description):
    return model_of(model_description)


def test_model_exchange_asks_for_a_step_event_and_counts_in_event_mode(lib, guid, me_model):
    i = MEInst(lib, guid, me_model, "me-validity")
    try:
        assert i.setup(0.0, 10.0) == OK and i.enter() == OK and i.exit() == OK
        status, info = i.new_discrete_states()
        assert status == OK
        assert i.enter_continuous_time_mode() == OK
        lift_off = i.vrs("validity.tyreLiftOff")
        # A step the host's solver accepted that puts the front wheel 60 mm above the road
        # (static load 4 426.5 N, k_t1 = 90 kN/m: the tyre's total force is -974 N).
        x = [0.0] * me_model.nx
        x[me_model.index("wheel.front.z")] = 0.06
        assert i.set_time(0.01) == OK and i.set_states(x) == OK
        assert i.completed_integrator_step() == (OK, 1, 0)
        # Discrete: the count changes at the event, not before.
        assert i.get_integer(lift_off) == (OK, [0])
        assert i.enter_event_mode() == OK
        assert i.new_discrete_states()[0] == OK
        assert i.get_integer(lift_off) == (OK, [1])
        assert any("front tyre lifts off" in m[3] for m in i.logged())
        # The same episode goes on: no second event.
        assert i.enter_continuous_time_mode() == OK
        assert i.completed_integrator_step() == (OK, 0, 0)
    finally:
        i.free()


def test_a_state_with_a_coil_current_outside_its_range_is_refused(make_instance, model_description):
    d = make_instance("validity-crafted")
    d.initialize({"control.mode": 2})
    d.run(0.1, 1e-2, ["battery.z"])
    state = d.fmu.serializeFMUstate(d.fmu.getFMUstate())
    words = payload(state)
    # Payload: 5 header words, the parameters, the simulation flag, current, t_start, t, the
    # integrator's time, the horizon, then the 20 states (the front coil at slot 18).
    n_parameters = sum(v.causality == "parameter" for v in model_description.modelVariables)
    coil = 5 + n_parameters + 1 + 5 + 18
    assert 0.0 <= words[coil] <= 2.0, words[coil]
    crafted = patch_word(state, coil, 6.8e38)
    with pytest.raises(FMICallException):
        d.fmu.setFMUstate(d.fmu.deSerializeFMUstate(crafted))
    assert any(
        "control.front.coilCurrent = 6.8e38" in t and "declared range [0, 2]" in t for t in d.messages()
    )
    # Within the range (a solver's overshoot of 1 uA included): accepted.
    d2 = make_instance("validity-crafted-ok")
    d2.initialize({"control.mode": 2})
    d2.fmu.setFMUstate(d2.fmu.deSerializeFMUstate(patch_word(state, coil, 2.0 + 1e-6)))
    d2.time = 0.1
    d2.step(1e-2)
    assert math.isfinite(d2.get(["battery.z"])[0])


def test_the_subsystems_watch_their_own_elements(fmu_path):
    import fmpy
    import numpy as np

    body = fmpy.simulate_fmu(
        str(fmu_path.parent / "HalfCarBody.fmu"),
        stop_time=2.0,
        start_values={"speed": 100 / 3.6, "road.profile": 3, "road.bump.height": 0.25},
        output=["validity.tyreLiftOff", "validity.suspensionTravel"],
    )
    # Measured: as the whole half-car on the same bump (the pack's load left at 0).
    assert (int(body["validity.tyreLiftOff"][-1]), int(body["validity.suspensionTravel"][-1])) == (2, 1)
    t = np.linspace(0.0, 2.0, 2001)

    def pack(amplitude):
        w = 2 * np.pi * 8.0
        heave = np.zeros(t.size, dtype=[("time", float), ("chassis.z", float), ("chassis.v", float)])
        heave["time"], heave["chassis.z"], heave["chassis.v"] = (
            t,
            amplitude * np.sin(w * t),
            amplitude * w * np.cos(w * t),
        )
        r = fmpy.simulate_fmu(
            str(fmu_path.parent / "MRBDPack.fmu"),
            stop_time=2.0,
            input=heave,
            output=["validity.mreDeflection", "validity.mreRate"],
        )
        return int(r["validity.mreDeflection"][-1]), int(r["validity.mreRate"][-1])

    # A 20 mm chassis heave at 8 Hz: the pads deflect up to 11 mm; measured 68 and 106 episodes,
    # about one per half cycle and pad. A 1 mm heave stays inside.
    deflection, rate = pack(0.02)
    assert deflection > 30 and rate > 30, (deflection, rate)
    assert pack(0.001) == (0, 0)
