"""Misuse of the FMI 2.0 Model Exchange C ABI, case by case, through ctypes.

The companion of tests/test_misuse.py (Co-Simulation), in the same style and
with its ctypes layer: every case checks the return code, the message the FMU
logs (an exact substring of "<function name>: <reason>") and that the process
survives: a fresh Model Exchange instance is initialised and evaluated after
each case.

The expected behaviour comes from the FMI 2.0 standard, not from the FMU's
own tables: the state machine of section 3.2.3 (which function may be called
in which state), the footnotes of that table on which variables fmi2SetReal
and fmi2SetInteger may set in which state, and "nx is provided for checking
purposes" of the functions with a state vector (section 3.2.1). One deliberate
exception: fmi2SetupExperiment's "if the environment tries to compute past
stopTime the FMU has to return fmi2Error" (section 2.1.6) holds for
Co-Simulation only; in Model Exchange the model is evaluated past the stop
time, where a host's variable-step solver may go before it interpolates back
(said once, as information). Where the standard is silent the cases
follow the Co-Simulation suite (an fmi2Error moves the instance to the error
state, where fmi2Terminate is accepted too; the message names the function).

A case that fails is a finding about the FMU. The findings known when this
file was written are listed once, in FINDINGS, with the standard's text; their
cases are strict xfails, so that fixing the FMU turns them into failures until
the entry is removed.

Value references, the number of states, their order (the order of
<Derivatives>), names and nominal values come from the packaged
modelDescription.xml through the `model` fixture; variables are named, and
the common ones through the five role constants below.
"""

import ctypes as C
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pytest
from fmpy.fmi2 import fmi2EventInfo

from mrbd import fmi_logging
from mrbd.fmi_logging import MESSAGES
from support.fmi2_abi import (
    CO_SIMULATION,
    DISCARD,
    ERROR,
    INF,
    LIFECYCLE_WORD,
    MODE_WORD,
    MODEL_EXCHANGE,
    NAN,
    OK,
    WARNING,
    assert_logged,
    assert_no_error_logged,
    doubles,
    ints,
    patch_word,
    uints,
)
from support.model_exchange import SENTINEL, MEInst, Model, model_of, valid_states
from support.parts import CORNERS, PART_NAMES
from support.parts import ROLES as PART_ROLES

# The variables the cases use, by the role they play (checked against the XML below).
INPUT = "road.front.z"  # causality input, variability continuous
TUNABLE = "current"  # a Real parameter, tunable
FIXED_REAL = "speed"  # a Real parameter, fixed
FIXED_INTEGER = "mount"  # an Enumeration parameter, fixed
OUTPUT = "battery.z"  # an output that is also a continuous state
ROLES = {
    INPUT: ("input", "continuous"),
    TUNABLE: ("parameter", "tunable"),
    FIXED_REAL: ("parameter", "fixed"),
    FIXED_INTEGER: ("parameter", "fixed"),
    OUTPUT: ("output", "continuous"),
}

#: The full car's names of the half car's variables the cases use (front: front-left).
FULL_CAR_NAMES = {
    INPUT: "road.frontLeft.z",
    "wheel.front.v": "wheel.frontLeft.v",
    "vehicle.k_t1": "vehicle.front.k_t",
    "vehicle.m_u1": "vehicle.front.m_u",
}


def role(m, name):
    """The variable of model m that plays the half car's `name`."""
    if m.identifier in PART_ROLES and name in (INPUT, OUTPUT):
        return PART_ROLES[m.identifier]["input" if name == INPUT else "output"]
    return name if name in m.vr else FULL_CAR_NAMES[name]


HUGE_N = 1 << 40  # an array length no host has: nx is "provided for checking purposes"
EULER_STEP = 1e-3  # s: how bring_to() moves a continuous-time instance off its rest state
EULER_STEPS = 10


# ------------------------------------------------------------- the model


@pytest.fixture(scope="session")
def model(model_description):
    return model_of(model_description)


def test_the_roles_match_the_model_description(model_description, model):
    by_name = {v.name: v for v in model_description.modelVariables}
    assert {n: (by_name[n].causality, by_name[n].variability) for n in ROLES} == ROLES
    assert OUTPUT in model.states
    assert model_description.modelExchange is not None and model.nx > 0
    assert model.n_event_indicators == 2  # the tyres' contact indicators: the cases below use both


# ------------------------------------------------------------ the instance


def instances(lib, guid, model):
    """Yields a factory of raw Model Exchange (or, with fmu_type, Co-Simulation) instances of
    `model` and frees them afterwards (the body of the instance fixtures)."""
    made = []
    yield part_factory(lib, guid, model, made)
    for inst in made:
        inst.free()


@pytest.fixture
def make_me(lib, guid, model):
    """Factory for raw Model Exchange (or, with fmu_type, Co-Simulation) instances."""
    yield from instances(lib, guid, model)


def evaluate(i):
    """One right-hand side at the instance's present time and state."""
    status, dx = i.get_derivatives()
    assert status == OK, [m[3] for m in i.logged()]
    assert all(math.isfinite(v) for v in dx), dx
    return dx


def run_to_continuous_time_mode(i):
    """From event mode at the start: the event iteration, then continuous-time mode."""
    status, info = i.new_discrete_states()
    assert status == OK and not info.newDiscreteStatesNeeded and not info.terminateSimulation
    assert i.enter_continuous_time_mode() == OK


def euler(i, steps=EULER_STEPS, h=EULER_STEP):
    """What a host's explicit Euler solver does: x += h * f(t, x)."""
    status, x = i.get_states()
    assert status == OK
    for _ in range(steps):
        dx = evaluate(i)
        x = [a + h * b for a, b in zip(x, dx)]
        assert i.set_time(i.time + h) == OK
        assert i.set_states(x) == OK
    return x


def assert_fresh_me_instance_works(lib, guid, model):
    """The process survived and the FMU still works: a new ME instance runs."""
    inst = MEInst(lib, guid, model, "survivor")
    try:
        assert inst.setup() == OK and inst.enter() == OK and inst.exit() == OK
        run_to_continuous_time_mode(inst)
        euler(inst, steps=2)
        status, (z,) = inst.get_real(inst.vrs(role(model, OUTPUT)))
        assert status == OK and math.isfinite(z)
        assert_no_error_logged(inst)
    finally:
        inst.free()


# ------------------------------------------------------------- the states

ME_STATES = ("instantiated", "initializationMode", "eventMode", "continuousTimeMode", "terminated", "error")


def bring_to(i, state, start=0.0, stop=None):
    """Puts a fresh ME instance into `state` with valid calls.

    eventMode is right after initialisation (at the start time);
    continuousTimeMode is after the event iteration and ten explicit Euler
    steps of 1 ms (so the states are off their rest values); terminated and
    error are reached from there, error by fmi2EnterContinuousTimeMode, which
    the standard allows only in event mode. The fatal state cannot be
    reached with an importer's calls: fmu-src/tests/fatal_state.rs injects a
    fault to test it."""
    i.time = start
    if state == "instantiated":
        return
    assert i.setup(start, stop) == OK
    assert i.enter() == OK
    if state == "initializationMode":
        return
    assert i.exit() == OK
    if state == "eventMode":
        return
    run_to_continuous_time_mode(i)
    euler(i)
    if state == "continuousTimeMode":
        return
    if state == "terminated":
        assert i.terminate() == OK
        return
    if state == "error":
        assert i.enter_continuous_time_mode() == ERROR
        return
    raise ValueError(state)


def inconsistent_state(i, mode):
    """This instance's state taken before initialisation (no simulation yet),
    its lifecycle word edited to `mode` and resealed."""
    status, s = i.get_state()
    assert status == OK
    data = i.serialize(s)
    assert i.free_state(s) == OK
    return patch_word(data, LIFECYCLE_WORD, MODE_WORD[mode])


# -------------------------------------------------------------- findings

# Every finding of the first run (the nominals' states, SetTime past the stop
# time, since accepted by intent, the NULL pointers of fmi2CompletedIntegratorStep, FMU states
# without a
# simulation, the message of the other interface's functions) has been mended.
FINDINGS = {}


def param(case, case_id):
    """pytest.param, a strict xfail if the case is a known finding."""
    reason = FINDINGS.get(case_id)
    marks = [pytest.mark.xfail(strict=True, reason=reason)] if reason else []
    return pytest.param(case, id=case_id, marks=marks)


# ------------------------------------------------------------------ cases

Message = None | str | Callable[[Model], str]


@dataclass
class Case:
    state: str
    call: Callable[[MEInst], int]
    status: int
    message: Message = None
    #: Run right after instantiation, before bring_to (e.g. to set a parameter).
    pre: Callable[[MEInst], None] | None = None
    #: Extra checks after the call.
    post: Callable[[MEInst], None] | None = None
    start: float = 0.0
    stop: float | None = None
    #: Checks the message itself (for messages that are not one exact text).
    check: Callable[[MEInst], None] | None = None


def run_case(make_me, lib, guid, model, case):
    i = make_me(case.state)
    if case.pre:
        case.pre(i)
    bring_to(i, case.state, start=case.start, stop=case.stop)
    i.mark()
    i.before = (i.get_outputs(), i.get_states()) if case.state in READABLE else None
    i.mark()
    status = case.call(i)
    logged = [m[3] for m in i.logged()]
    assert status == case.status, f"returned {status}, expected {case.status}; logged: {logged}"
    message = case.message(model) if callable(case.message) else case.message
    if case.check:
        case.check(i)
    elif message is None:
        assert_no_error_logged(i)
    elif case.status == DISCARD:
        assert_discard_logged(i, message)
    else:
        assert_logged(i, message, case.status)
    if case.post:
        case.post(i)
    assert_fresh_me_instance_works(lib, guid, model)


def assert_discard_logged(i, message):
    """fmi2Discard with its message (logged as a warning: there is no discard category)."""
    hits = [m for m in i.logged() if message in m[3]]
    assert hits, f"expected {message!r}; logged: {[m[3] for m in i.logged()]}"
    assert hits[0][3].startswith(message.split(":", 1)[0] + ": ")
    assert hits[0][1] in (WARNING, DISCARD) and hits[0][2] == "logStatusWarning", hits[0]


def unchanged(i):
    """A refused call left the outputs and the states as they were (readable in
    every state after initialisation, the error state included)."""
    outputs, states = i.before
    assert i.get_outputs()[0] == OK and i.get_states()[0] == OK
    assert np.array(i.get_outputs()[1]).tobytes() == np.array(outputs[1]).tobytes()
    assert np.array(i.get_states()[1]).tobytes() == np.array(states[1]).tobytes()


# -- 1. the state machine -----------------------------------------------------
# FMI 2.0, section 3.2.3, for the states an instance reaches. "7" of the
# table (error: "always, but retrieved values are usable for debugging
# only") counts as allowed. fmi2Terminate in error: the project's choice,
# as in Co-Simulation (README: after an fmi2Error only reading, fmi2Terminate,
# fmi2Reset, fmi2SetFMUstate and fmi2FreeInstance are accepted).
ALIVE = set(ME_STATES)
READABLE = {"initializationMode", "eventMode", "continuousTimeMode", "terminated", "error"}
RUNNING = {"eventMode", "continuousTimeMode"}
ME_FUNCTIONS = (
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
)
ALLOWED_BY_THE_STANDARD = {
    # the ten Model Exchange functions
    "fmi2EnterEventMode": RUNNING,
    "fmi2NewDiscreteStates": {"eventMode"},
    "fmi2EnterContinuousTimeMode": {"eventMode"},
    "fmi2CompletedIntegratorStep": {"continuousTimeMode"},
    "fmi2SetTime": RUNNING,
    "fmi2SetContinuousStates": {"continuousTimeMode"},
    "fmi2GetDerivatives": READABLE,
    "fmi2GetEventIndicators": READABLE,
    "fmi2GetContinuousStates": READABLE,
    "fmi2GetNominalsOfContinuousStates": {
        "instantiated",
        "eventMode",
        "continuousTimeMode",
        "terminated",
        "error",
    },
    # the common functions, where their rows differ from Co-Simulation's or matter for ME
    "fmi2SetDebugLogging": ALIVE,
    "fmi2SetupExperiment": {"instantiated"},
    "fmi2EnterInitializationMode": {"instantiated"},
    "fmi2ExitInitializationMode": {"initializationMode"},
    "fmi2Terminate": RUNNING | {"error"},
    "fmi2Reset": ALIVE,
    "fmi2GetReal": READABLE,
    "fmi2GetFMUstate": ALIVE,
    # fmi2SetReal footnotes 1, 3, 4, 5: instantiated: initial exact/approx; Initialization Mode: initial
    # exact or inputs; Event Mode: inputs and tunable parameters; Continuous-Time Mode: continuous inputs.
    f"fmi2SetReal-{INPUT}": {"initializationMode", "eventMode", "continuousTimeMode"},
    f"fmi2SetReal-{TUNABLE}": {"instantiated", "initializationMode", "eventMode"},
    f"fmi2SetReal-{FIXED_REAL}": {"instantiated", "initializationMode"},
    f"fmi2SetInteger-{FIXED_INTEGER}": {"instantiated", "initializationMode"},
}
# Cells where a legal call is refused for the variable (the function is allowed, the variable is not).
FIXED_AFTER_INIT = "is a fixed parameter and cannot be set after initialisation"
SPECIAL_CELLS = {
    (
        f"fmi2SetReal-{TUNABLE}",
        "continuousTimeMode",
    ): f"fmi2SetReal: {TUNABLE} is a tunable parameter: it can be set in event mode, "
    "not in continuous-time mode",
    (f"fmi2SetReal-{FIXED_REAL}", "eventMode"): f"fmi2SetReal: {FIXED_REAL} {FIXED_AFTER_INIT}",
    (f"fmi2SetReal-{FIXED_REAL}", "continuousTimeMode"): f"fmi2SetReal: {FIXED_REAL} {FIXED_AFTER_INIT}",
    (f"fmi2SetInteger-{FIXED_INTEGER}", "eventMode"): f"fmi2SetInteger: {FIXED_INTEGER} {FIXED_AFTER_INIT}",
}
# An input in state instantiated: footnote 1 ("initial = exact or approx") does
# not fit inputs, which have a start value but no initial attribute; left out.
NOT_IN_MATRIX = {(f"fmi2SetReal-{INPUT}", "instantiated")}


def get_state_and_free(i):
    status, s = i.get_state()
    if status == OK:
        assert i.free_state(s) == OK
    return status


def new_value_of(name, value):
    def check(i):
        status, (v,) = i.get_real(i.vrs(name))
        assert status == OK and v == value

    return check


def keeps_start_value(name):
    return lambda i: new_value_of(name, i.m.start[name])(i)


def runs_after_reset(i):
    """After fmi2Reset the instance is as new: it initialises and evaluates."""
    i.mark()
    bring_to(i, "continuousTimeMode")
    assert_no_error_logged(i)


def is_in_event_mode(i):
    assert i.new_discrete_states()[0] == OK


VALID_CALLS = {
    "fmi2EnterEventMode": lambda i: i.enter_event_mode(),
    "fmi2NewDiscreteStates": lambda i: i.new_discrete_states()[0],
    "fmi2EnterContinuousTimeMode": lambda i: i.enter_continuous_time_mode(),
    "fmi2CompletedIntegratorStep": lambda i: i.completed_integrator_step()[0],
    "fmi2SetTime": lambda i: i.set_time(i.time + EULER_STEP),
    "fmi2SetContinuousStates": lambda i: i.set_states(valid_states(i.m)),
    "fmi2GetDerivatives": lambda i: i.get_derivatives()[0],
    "fmi2GetEventIndicators": lambda i: i.lib.fmi2GetEventIndicators(
        i.c, doubles(*[0.0] * i.m.n_event_indicators), i.m.n_event_indicators
    ),
    "fmi2GetContinuousStates": lambda i: i.get_states()[0],
    "fmi2GetNominalsOfContinuousStates": lambda i: i.get_nominals()[0],
    "fmi2SetDebugLogging": lambda i: i.lib.fmi2SetDebugLogging(i.c, 0, 0, None),
    "fmi2SetupExperiment": lambda i: i.setup(0.0, 10.0),
    "fmi2EnterInitializationMode": lambda i: i.enter(),
    "fmi2ExitInitializationMode": lambda i: i.exit(),
    "fmi2Terminate": lambda i: i.terminate(),
    "fmi2Reset": lambda i: i.reset(),
    "fmi2GetReal": lambda i: i.get_real(i.vrs(OUTPUT, TUNABLE, role(i.m, INPUT)))[0],
    "fmi2GetFMUstate": get_state_and_free,
    f"fmi2SetReal-{INPUT}": lambda i: i.set_real(i.vrs(role(i.m, INPUT)), [0.001]),
    f"fmi2SetReal-{TUNABLE}": lambda i: i.set_real(i.vrs(TUNABLE), [1.5]),
    f"fmi2SetReal-{FIXED_REAL}": lambda i: i.set_real(i.vrs(FIXED_REAL), [10.0]),
    f"fmi2SetInteger-{FIXED_INTEGER}": lambda i: i.set_integer(i.vrs(FIXED_INTEGER), [1]),
}
POST = {
    "fmi2Reset": runs_after_reset,
    "fmi2ExitInitializationMode": is_in_event_mode,
    f"fmi2SetReal-{INPUT}": lambda i: new_value_of(role(i.m, INPUT), 0.001)(i),
    f"fmi2SetReal-{TUNABLE}": new_value_of(TUNABLE, 1.5),
}


def state_machine_cases():
    for key, allowed in ALLOWED_BY_THE_STANDARD.items():
        function = key.split("-", 1)[0]
        for state in ME_STATES:
            if (key, state) in NOT_IN_MATRIX:
                continue
            if (key, state) in SPECIAL_CELLS:
                status, message, verdict = ERROR, SPECIAL_CELLS[(key, state)], "refused-for-the-variable"
            elif state in allowed:
                status, message, verdict = OK, None, "allowed"
            else:
                status, message, verdict = ERROR, f"{function}: illegal call in state {state}", "illegal"
            post = POST.get(key) if status == OK and (state in READABLE or key == "fmi2Reset") else None
            yield param(
                Case(state, VALID_CALLS[key], status, message, post=post), f"{key}-in-{state}-{verdict}"
            )


@pytest.mark.parametrize("case", list(state_machine_cases()))
def test_state_machine(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


# -- 2. the other interface's functions ------------------------------------------

CS_CALLS = {
    "fmi2DoStep": lambda i: i.lib.fmi2DoStep(i.c, i.time, 0.01, 1),
    "fmi2CancelStep": lambda i: i.lib.fmi2CancelStep(i.c),
    "fmi2SetRealInputDerivatives": lambda i: i.lib.fmi2SetRealInputDerivatives(
        i.c, uints(*i.vrs(role(i.m, INPUT))), 1, ints(1), doubles(0.1)
    ),
    "fmi2GetRealOutputDerivatives": lambda i: i.lib.fmi2GetRealOutputDerivatives(
        i.c, uints(*i.vrs(OUTPUT)), 1, ints(1), doubles(0.0)
    ),
    "fmi2GetStatus": lambda i: i.lib.fmi2GetStatus(i.c, 0, C.byref(C.c_int())),
    "fmi2GetRealStatus": lambda i: i.lib.fmi2GetRealStatus(i.c, 2, C.byref(C.c_double())),
    "fmi2GetIntegerStatus": lambda i: i.lib.fmi2GetIntegerStatus(i.c, 0, C.byref(C.c_int())),
    "fmi2GetBooleanStatus": lambda i: i.lib.fmi2GetBooleanStatus(i.c, 3, C.byref(C.c_int())),
    "fmi2GetStringStatus": lambda i: i.lib.fmi2GetStringStatus(i.c, 1, C.byref(C.c_char_p())),
}
INTERFACE_NAMES = {MODEL_EXCHANGE: "Model Exchange", CO_SIMULATION: "Co-Simulation"}


def refused_as_the_other_interfaces(function, own, other):
    """fmi2Error, logged as '<function>: <reason>' naming both interfaces."""

    def check(i):
        hits = [m for m in i.logged() if INTERFACE_NAMES[own] in m[3] and INTERFACE_NAMES[other] in m[3]]
        assert hits, (
            f"expected a message naming {INTERFACE_NAMES[own]} and {INTERFACE_NAMES[other]}: {i.logged()}"
        )
        assert hits[0][1] == ERROR and hits[0][2] == "logStatusError"
        assert hits[0][3].startswith(f"{function}: "), hits[0][3]

    return check


def wrong_interface_cases():
    for function, call in CS_CALLS.items():
        for state in ("eventMode", "continuousTimeMode"):
            check = refused_as_the_other_interfaces(function, MODEL_EXCHANGE, CO_SIMULATION)
            yield param(Case(state, call, ERROR, check=check), f"wrong-interface-{function}-on-ME-in-{state}")


@pytest.mark.parametrize("case", list(wrong_interface_cases()))
def test_co_simulation_function_on_a_model_exchange_instance(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


def cs_instance_in_step_complete(make_me):
    i = make_me("cs", fmu_type=CO_SIMULATION)
    assert i.setup() == OK and i.enter() == OK and i.exit() == OK
    assert i.lib.fmi2DoStep(i.c, 0.0, 0.01, 1) == OK
    i.time = 0.01
    i.mark()
    return i


@pytest.mark.parametrize("function", [param(f, f"wrong-interface-{f}-on-CS") for f in ME_FUNCTIONS])
def test_model_exchange_function_on_a_co_simulation_instance(make_me, lib, guid, model, function):
    i = cs_instance_in_step_complete(make_me)
    assert VALID_CALLS[function](i) == ERROR
    refused_as_the_other_interfaces(function, CO_SIMULATION, MODEL_EXCHANGE)(i)
    assert_fresh_me_instance_works(lib, guid, model)


def test_the_ten_model_exchange_functions_are_all_covered(lib):
    assert len(set(ME_FUNCTIONS)) == 10 and all(hasattr(lib, f) for f in ME_FUNCTIONS)
    assert set(ME_FUNCTIONS) <= set(ALLOWED_BY_THE_STANDARD) and set(ALLOWED_BY_THE_STANDARD) <= set(
        VALID_CALLS
    )


# NULL instance: fmi2Error, no crash, and nothing logged (there is no logger).
NULL_INSTANCE_CALLS = {
    "fmi2EnterEventMode": lambda lib, nx: lib.fmi2EnterEventMode(None),
    "fmi2NewDiscreteStates": lambda lib, nx: lib.fmi2NewDiscreteStates(None, C.byref(fmi2EventInfo())),
    "fmi2EnterContinuousTimeMode": lambda lib, nx: lib.fmi2EnterContinuousTimeMode(None),
    "fmi2CompletedIntegratorStep": lambda lib, nx: lib.fmi2CompletedIntegratorStep(
        None, 1, C.byref(C.c_int()), C.byref(C.c_int())
    ),
    "fmi2SetTime": lambda lib, nx: lib.fmi2SetTime(None, 0.0),
    "fmi2SetContinuousStates": lambda lib, nx: lib.fmi2SetContinuousStates(None, doubles(*[0.0] * nx), nx),
    "fmi2GetDerivatives": lambda lib, nx: lib.fmi2GetDerivatives(None, doubles(*[0.0] * nx), nx),
    "fmi2GetEventIndicators": lambda lib, nx: lib.fmi2GetEventIndicators(None, None, 0),
    "fmi2GetContinuousStates": lambda lib, nx: lib.fmi2GetContinuousStates(None, doubles(*[0.0] * nx), nx),
    "fmi2GetNominalsOfContinuousStates": lambda lib, nx: lib.fmi2GetNominalsOfContinuousStates(
        None, doubles(*[0.0] * nx), nx
    ),
}


@pytest.mark.parametrize("function", ME_FUNCTIONS)
def test_null_instance(lib, guid, model, function):
    before = len(MESSAGES)
    assert NULL_INSTANCE_CALLS[function](lib, model.nx) == ERROR
    assert MESSAGES[before:] == []
    assert_fresh_me_instance_works(lib, guid, model)


# -- 3. NULL pointers --------------------------------------------------------------


def info_untouched(i):
    assert bytes(i.info) == bytes(sentinel_info())


def sentinel_info():
    info = fmi2EventInfo()
    C.memset(C.byref(info), 0x5A, C.sizeof(info))
    return info


def new_discrete_states_into_sentinel(i):
    i.info = sentinel_info()
    return i.new_discrete_states(i.info)[0]


def completed_step_with(enter_null, terminate_null):
    def call(i):
        i.enter, i.terminate_flag = C.c_int(7), C.c_int(7)
        enter = None if enter_null else C.byref(i.enter)
        terminate = None if terminate_null else C.byref(i.terminate_flag)
        return i.lib.fmi2CompletedIntegratorStep(i.c, 1, enter, terminate)

    return call


def enter_event_mode_untouched(i):
    assert i.enter.value == 7, "a refused call wrote enterEventMode"


def vector_call(function, n=lambda m: m.nx, null=False):
    """`function`(c, buffer, n) with a buffer of nx + 1 values (or NULL)."""

    def call(i):
        count = n(i.m)
        i.buffer = None if null else doubles(*(valid_states(i.m) + [SENTINEL]))
        return getattr(i.lib, function)(i.c, i.buffer, count)

    return call


def buffer_untouched(i):
    assert list(i.buffer) == valid_states(i.m) + [SENTINEL]


NULL_CASES = [
    param(
        Case(
            "eventMode",
            lambda i: i.lib.fmi2NewDiscreteStates(i.c, None),
            ERROR,
            "fmi2NewDiscreteStates: fmi2EventInfo is NULL",
        ),
        "NewDiscreteStates-NULL-eventInfo",
    ),
    param(
        Case(
            "continuousTimeMode",
            vector_call("fmi2SetContinuousStates", null=True),
            ERROR,
            lambda m: f"fmi2SetContinuousStates: x is NULL but {m.nx} values were announced",
            post=unchanged,
        ),
        "SetContinuousStates-NULL-x",
    ),
    param(
        Case(
            "continuousTimeMode",
            vector_call("fmi2GetDerivatives", null=True),
            ERROR,
            lambda m: f"fmi2GetDerivatives: derivatives is NULL but {m.nx} values were announced",
        ),
        "GetDerivatives-NULL-derivatives",
    ),
    param(
        Case(
            "continuousTimeMode",
            vector_call("fmi2GetContinuousStates", null=True),
            ERROR,
            lambda m: f"fmi2GetContinuousStates: x is NULL but {m.nx} values were announced",
        ),
        "GetContinuousStates-NULL-x",
    ),
    param(
        Case(
            "eventMode",
            vector_call("fmi2GetNominalsOfContinuousStates", null=True),
            ERROR,
            lambda m: (
                f"fmi2GetNominalsOfContinuousStates: x_nominal is NULL but {m.nx} values were announced"
            ),
        ),
        "GetNominalsOfContinuousStates-NULL-x_nominal",
    ),
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.lib.fmi2GetEventIndicators(i.c, None, i.m.n_event_indicators),
            ERROR,
            lambda m: (
                "fmi2GetEventIndicators: eventIndicators is NULL "
                f"but {m.n_event_indicators} values were announced"
            ),
        ),
        "GetEventIndicators-NULL",
    ),
    param(
        Case(
            "continuousTimeMode",
            completed_step_with(True, False),
            ERROR,
            "fmi2CompletedIntegratorStep: enterEventMode is NULL",
        ),
        "CompletedIntegratorStep-NULL-enterEventMode",
    ),
    param(
        Case(
            "continuousTimeMode",
            completed_step_with(False, True),
            ERROR,
            "fmi2CompletedIntegratorStep: terminateSimulation is NULL",
            post=lambda i: enter_event_mode_untouched(i),
        ),
        "CompletedIntegratorStep-NULL-terminateSimulation",
    ),
    param(
        Case("continuousTimeMode", completed_step_with(True, True), ERROR, "fmi2CompletedIntegratorStep: "),
        "CompletedIntegratorStep-both-NULL",
    ),
    # refused calls write nothing
    param(
        Case(
            "continuousTimeMode",
            new_discrete_states_into_sentinel,
            ERROR,
            "fmi2NewDiscreteStates: illegal call in state continuousTimeMode",
            post=info_untouched,
        ),
        "NewDiscreteStates-refused-leaves-eventInfo-untouched",
    ),
]


@pytest.mark.parametrize("case", NULL_CASES)
def test_null_pointers(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


def test_completed_integrator_step_reports_no_event(make_me):
    """fmi2CompletedIntegratorStep at rest: no validity episode, so 'no event, carry on'."""
    i = make_me("completed-step")
    bring_to(i, "continuousTimeMode")
    assert i.completed_integrator_step() == (OK, 0, 0)


# -- 4. wrong lengths -----------------------------------------------------------------

LENGTHS = {
    "nx-1": lambda m: m.nx - 1,
    "nx+1": lambda m: m.nx + 1,
    "0": lambda m: 0,
    "huge": lambda m: HUGE_N,
}
VECTOR_FUNCTIONS = {
    # function: (argument name, state to call it in)
    "fmi2SetContinuousStates": ("x", "continuousTimeMode"),
    "fmi2GetDerivatives": ("derivatives", "continuousTimeMode"),
    "fmi2GetContinuousStates": ("x", "continuousTimeMode"),
    "fmi2GetNominalsOfContinuousStates": ("x_nominal", "eventMode"),
}


def length_cases():
    for function, (argument, state) in VECTOR_FUNCTIONS.items():
        for label, n in LENGTHS.items():

            def message(m, function=function, argument=argument, n=n):
                return (
                    f"{function}: {argument} has {n(m)} elements, but {m.identifier} has {m.nx} "
                    "continuous states"
                )

            def post(i):
                buffer_untouched(i)
                unchanged(i)

            # a length 0 comes with a NULL pointer, as a host with no buffer would pass
            call = vector_call(function, n, null=label == "0")
            yield param(
                Case(state, call, ERROR, message, post=None if label == "0" else post),
                f"{function.removeprefix('fmi2')}-nx-{label}",
            )


@pytest.mark.parametrize("case", list(length_cases()))
def test_wrong_lengths(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


def test_event_indicators_other_than_two_are_refused(make_me, lib, guid, model):
    for n in (0, 1, 3, model.nx, HUGE_N):
        run_case(
            make_me,
            lib,
            guid,
            model,
            Case(
                "continuousTimeMode",
                lambda i, n=n: i.lib.fmi2GetEventIndicators(i.c, doubles(0.0), n),
                ERROR,
                f"fmi2GetEventIndicators: {model.identifier} has 2 event indicators, but {n} were asked for",
            ),
        )


def test_event_indicators_in_every_state(make_me, model):
    """The two indicators in every state: refused where the standard forbids them, else the tyres'
    static loads plus their dynamic forces, the values of tyre.*.contactIndicator (static loads
    4 426.5 N and 6 458.9 N by docs/model.md "Static loads"); a wheel lifted 0.1 m
    above the road unloads the front tyre below zero (90 kN/m x 0.1 m > 4 426.5 N)."""
    names = ["tyre.front.contactIndicator", "tyre.rear.contactIndicator"]
    loads = ["tyre.front.staticLoad", "tyre.rear.staticLoad"]
    for state in ME_STATES:
        i = make_me(state)
        bring_to(i, state)
        z = doubles(0.0, 0.0)
        status = i.lib.fmi2GetEventIndicators(i.c, z, 2)
        if state not in ALLOWED_BY_THE_STANDARD["fmi2GetEventIndicators"]:
            assert status == ERROR, state
            continue
        assert status == OK, state
        if state == "error":
            continue
        assert i.get_real(i.vrs(*names)) == (OK, list(z))
        status, static = i.get_real(i.vrs(*loads))
        assert status == OK and static == pytest.approx([4426.5, 6458.9], abs=0.1)
        if state in ("initializationMode", "eventMode"):
            # At rest on the sine at t = 0: the road's velocity acts through the tyre damping.
            status, rate = i.get_real(i.vrs("road.front.heightRate", "road.rear.heightRate"))
            damping = [model.start["vehicle.c_t1"], model.start["vehicle.c_t2"]]
            assert list(z) == pytest.approx([s + c * v for s, c, v in zip(static, damping, rate)], rel=1e-12)
        else:
            assert list(z) != static and list(z) == pytest.approx(static, rel=0.2), state
        if state == "continuousTimeMode":
            x = i.get_states()[1]
            x[model.states.index("wheel.front.z")] += 0.1
            assert i.set_states(x) == OK
            assert i.lib.fmi2GetEventIndicators(i.c, z, 2) == OK
            assert z[0] < 0.0 < z[1]


# -- 5. values: NaN, infinities, huge, denormal -------------------------------------------


def states_with(k, value):
    """valid_states with element k (negative: from the end) replaced."""

    def call(i):
        x = valid_states(i.m)
        x[k] = value
        return i.set_states(x)

    return call


def not_finite_message(k, text):
    def message(m):
        index = k % m.nx
        return (
            f"fmi2SetContinuousStates: x[{index}] ({m.states[index]}) = {text} is not finite; "
            "the states are unchanged"
        )

    return message


def all_states(value):
    return lambda i: i.set_states([value] * i.m.nx)


def derivatives_discarded_then_usable(i):
    """Huge states: the right-hand side overflows. fmi2Discard (the standard's
    'perform a smaller step size and evaluate the model equations again'), and
    the instance stays in continuous-time mode: valid states evaluate again."""
    i.mark()
    status, _ = i.get_derivatives()
    assert status == DISCARD
    assert_discard_logged(i, "fmi2GetDerivatives: the derivative of ")
    assert i.set_states(valid_states(i.m)) == OK
    evaluate(i)
    assert i.completed_integrator_step() == (OK, 0, 0)


def states_read_back(value):
    def check(i):
        status, x = i.get_states()
        assert status == OK and np.array(x).tobytes() == np.array([value] * i.m.nx).tobytes()
        evaluate(i)

    return check


DENORMAL = 5e-324
VALUE_CASES = [
    param(
        Case("continuousTimeMode", states_with(0, NAN), ERROR, not_finite_message(0, "NaN"), post=unchanged),
        "SetContinuousStates-NaN-first",
    ),
    param(
        Case(
            "continuousTimeMode", states_with(-1, NAN), ERROR, not_finite_message(-1, "NaN"), post=unchanged
        ),
        "SetContinuousStates-NaN-last",
    ),
    param(
        Case("continuousTimeMode", states_with(1, INF), ERROR, not_finite_message(1, "inf"), post=unchanged),
        "SetContinuousStates-plus-inf",
    ),
    param(
        Case(
            "continuousTimeMode", states_with(-2, -INF), ERROR, not_finite_message(-2, "-inf"), post=unchanged
        ),
        "SetContinuousStates-minus-inf",
    ),
    param(
        Case("continuousTimeMode", all_states(1e300), OK, post=derivatives_discarded_then_usable),
        "SetContinuousStates-1e300-then-GetDerivatives-discards",
    ),
    param(
        Case("continuousTimeMode", all_states(-1e300), OK, post=derivatives_discarded_then_usable),
        "SetContinuousStates-minus-1e300-then-GetDerivatives-discards",
    ),
    param(
        Case("continuousTimeMode", all_states(DENORMAL), OK, post=states_read_back(DENORMAL)),
        "SetContinuousStates-denormal-ok",
    ),
    param(
        Case("continuousTimeMode", all_states(-0.0), OK, post=states_read_back(-0.0)),
        "SetContinuousStates-minus-zero-ok",
    ),
]


@pytest.mark.parametrize("case", VALUE_CASES)
def test_state_values(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


def test_set_states_then_get_states_round_trips_bit_for_bit(make_me, model):
    i = make_me("round-trip")
    bring_to(i, "continuousTimeMode")
    x = [n * (k + 0.1) / 3.0 for k, n in enumerate(model.nominals)]
    assert i.set_states(x) == OK
    status, back = i.get_states()
    assert status == OK and np.array(back).tobytes() == np.array(x).tobytes()


def test_nominals_are_those_of_the_model_description(make_me, model):
    """'x_nominal[i] > 0.0', and 1.0 where the FMU knows none (FMI 2.0, 3.2.2)."""
    i = make_me("nominals")
    bring_to(i, "eventMode")
    status, nominals = i.get_nominals()
    assert status == OK and tuple(nominals) == model.nominals and all(n > 0 for n in nominals)


# -- 6. fmi2SetTime -----------------------------------------------------------------------


def time_message(text):
    return f"fmi2SetTime: time = {text}"


def evaluates_there(i):
    """Any finite time at or after the start is a time the model can be evaluated at."""
    status, dx = i.get_derivatives()
    assert status in (OK, DISCARD)
    assert status == DISCARD or all(math.isfinite(v) for v in dx)


def back_in_time(i):
    """A solver that rejects a step sets an earlier time again."""
    t = i.time
    i.first = evaluate(i)
    assert i.set_time(t + 0.005) == OK
    evaluate(i)
    return i.set_time(t)


def derivatives_as_before(i):
    """The right-hand side at (t, x) is what it was there (a function of t and x)."""
    assert evaluate(i) == i.first


def log_events(i):
    assert i.lib.fmi2SetDebugLogging(i.c, 1, 1, (C.c_char_p * 1)(b"logEvents")) == OK


def past_stop_told_once(i):
    """Past the stop time is said once, as information (logEvents), however often the host goes there."""
    assert i.set_time(12.0) == OK and i.set_time(10.5) == OK and i.set_time(13.0) == OK
    hits = [m for m in i.logged() if "past the stop time" in m[3]]
    assert [(m[1], m[2]) for m in hits] == [(OK, "logEvents")], [m[3] for m in i.logged()]
    told = "time = 11 s is past the stop time 10 s; evaluated there (Model Exchange)"
    assert hits[0][3] == told, hits[0][3]
    assert_no_error_logged(i)


def evaluates_past_stop(i):
    """An overshooting solver's trial point: OK and finite derivatives."""
    evaluate(i)


TIME_CASES = [
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_time(NAN),
            ERROR,
            time_message("NaN s is not finite"),
            post=unchanged,
        ),
        "SetTime-NaN",
    ),
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_time(INF),
            ERROR,
            time_message("inf s is not finite"),
            post=unchanged,
        ),
        "SetTime-plus-inf",
    ),
    param(
        Case(
            "eventMode",
            lambda i: i.set_time(-INF),
            ERROR,
            time_message("-inf s is not finite"),
            post=unchanged,
        ),
        "SetTime-minus-inf-in-eventMode",
    ),
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_time(-1.0),
            ERROR,
            time_message("-1 s is before the start time 0 s"),
            post=unchanged,
        ),
        "SetTime-before-start",
    ),
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_time(4.5),
            ERROR,
            time_message("4.5 s is before the start time 5 s"),
            start=5.0,
            post=unchanged,
        ),
        "SetTime-before-a-start-of-5-s",
    ),
    param(
        Case("continuousTimeMode", lambda i: i.set_time(1e300), OK, post=evaluates_there),
        "SetTime-1e300-without-stopTime-ok",
    ),
    param(
        Case("continuousTimeMode", lambda i: i.set_time(DENORMAL), OK, post=evaluates_there),
        "SetTime-denormal-ok",
    ),
    param(
        Case("continuousTimeMode", lambda i: i.set_time(-0.0), OK, post=evaluates_there),
        "SetTime-minus-zero-at-start-0-ok",
    ),
    param(
        Case("continuousTimeMode", lambda i: i.set_time(10.0), OK, stop=10.0, post=evaluates_there),
        "SetTime-at-stopTime-ok",
    ),
    # Model Exchange accepts a time past the stop time (a variable-step host overshoots and
    # interpolates back); Co-Simulation refuses a step past it (test_misuse.py).
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_time(11.0),
            OK,
            stop=10.0,
            pre=log_events,
            check=past_stop_told_once,
            post=evaluates_past_stop,
        ),
        "SetTime-past-stopTime-ok",
    ),
    param(
        Case("continuousTimeMode", lambda i: i.set_time(20.0), OK, stop=10.0, post=evaluates_past_stop),
        "SetTime-twice-stopTime-ok",
    ),
    param(
        Case("continuousTimeMode", back_in_time, OK, post=derivatives_as_before), "SetTime-back-in-time-ok"
    ),
]


@pytest.mark.parametrize("case", TIME_CASES)
def test_set_time(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


# -- 7. setting variables while the host integrates -------------------------------------


def external_road(i):
    assert i.set_integer(i.vrs("road.source"), [2]) == OK


def input_acts_at_once(i):
    """In continuous-time mode an input enters the very next right-hand side:
    the front tyre force changes by k_t1 * dz, so the front wheel's
    acceleration by k_t1 * dz / m_u1 (the model's Eq. for the unsprung mass)."""
    before = evaluate(i)
    dz = 0.001
    assert i.set_real(i.vrs(role(i.m, INPUT)), [dz]) == OK
    after = evaluate(i)
    k = i.m.index(role(i.m, "wheel.front.v"))
    expected = i.m.start[role(i.m, "vehicle.k_t1")] * dz / i.m.start[role(i.m, "vehicle.m_u1")]
    assert after[k] - before[k] == pytest.approx(expected, rel=1e-14)  # measured: exact
    others = [a - b for j, (a, b) in enumerate(zip(after, before)) if j != k]
    assert others == [0.0] * (i.m.nx - 1)  # nothing else depends on the road directly


def input_then_outputs(i):
    return i.set_real(i.vrs(role(i.m, INPUT)), [0.0])


SETTING_CASES = [
    param(
        Case("continuousTimeMode", input_then_outputs, OK, pre=external_road, post=input_acts_at_once),
        "SetReal-input-in-continuousTimeMode-acts-at-once",
    ),
    param(
        Case(
            "eventMode",
            lambda i: i.set_real(i.vrs(TUNABLE, FIXED_REAL), [1.0, 10.0]),
            ERROR,
            f"fmi2SetReal: {FIXED_REAL} {FIXED_AFTER_INIT}",
            post=keeps_start_value(TUNABLE),
        ),
        "SetReal-tunable-and-fixed-in-eventMode-is-all-or-nothing",
    ),
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_real(i.vrs(OUTPUT), [0.0]),
            ERROR,
            f"fmi2SetReal: {OUTPUT} is an output and cannot be set",
            post=unchanged,
        ),
        "SetReal-on-a-state-that-is-an-output",
    ),
    param(
        Case(
            "continuousTimeMode",
            lambda i: i.set_real(i.vrs(role(i.m, INPUT)), [NAN]),
            ERROR,
            lambda m: f"fmi2SetReal: {role(m, INPUT)} = NaN is not a finite number",
            post=unchanged,
        ),
        "SetReal-input-NaN-in-continuousTimeMode",
    ),
    param(
        Case(
            "eventMode",
            lambda i: i.set_real(i.vrs(TUNABLE), [3.0]),
            ERROR,
            f"fmi2SetReal: {TUNABLE} = 3 A is outside its range [0, 2] A",
            post=keeps_start_value(TUNABLE),
        ),
        "SetReal-tunable-out-of-range-in-eventMode",
    ),
]


@pytest.mark.parametrize("case", SETTING_CASES)
def test_setting_variables(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


# -- 8. events ------------------------------------------------------------------------------


def rear_entry_time(model, start=0.0):
    """The rear tyre reaches the sine (l_f + l_r) / v after the front one, which
    does at the start time (README, modelling choices)."""
    s = model.start
    return start + (s["vehicle.l_f"] + s["vehicle.l_r"]) / s[FIXED_REAL]


@pytest.mark.parametrize("start", [0.0, 2.5])
def test_the_rear_tyre_entry_is_the_one_time_event(make_me, model, start):
    i = make_me("events")
    bring_to(i, "eventMode", start=start)
    status, info = i.new_discrete_states()
    assert status == OK
    assert (
        info.newDiscreteStatesNeeded,
        info.terminateSimulation,
        info.nominalsOfContinuousStatesChanged,
        info.valuesOfContinuousStatesChanged,
        info.nextEventTimeDefined,
    ) == (0, 0, 0, 0, 1)
    te = rear_entry_time(model, start)
    assert info.nextEventTime == pytest.approx(te, rel=1e-15, abs=1e-15)
    assert i.enter_continuous_time_mode() == OK
    # The host integrates up to the event, then handles it at that time.
    assert i.set_time(te) == OK
    evaluate(i)
    assert i.enter_event_mode() == OK
    status, info = i.new_discrete_states()
    assert status == OK and (info.nextEventTimeDefined, info.valuesOfContinuousStatesChanged) == (0, 0)
    assert i.enter_continuous_time_mode() == OK
    evaluate(i)
    assert_no_error_logged(i)


def test_no_time_event_at_standstill(make_me):
    i = make_me("standstill")
    assert i.set_real(i.vrs(FIXED_REAL), [0.0]) == OK
    bring_to(i, "eventMode")
    status, info = i.new_discrete_states()
    assert status == OK and info.nextEventTimeDefined == 0


def test_an_event_iteration_before_the_event_keeps_the_event_ahead(make_me, model):
    """fmi2EnterEventMode is allowed in continuous-time mode at any time (an
    external event); the time event stays where it was."""
    i = make_me("early-event")
    bring_to(i, "continuousTimeMode")
    assert i.enter_event_mode() == OK
    status, info = i.new_discrete_states()
    assert status == OK and info.nextEventTimeDefined == 1
    assert info.nextEventTime == pytest.approx(rear_entry_time(model), rel=1e-15)


# -- 9. FMU states that no instance can be in -------------------------------------------------


def deserialize_inconsistent(mode):
    def call(i):
        status, s = i.deserialize(inconsistent_state(i, mode))
        if status == OK:
            i.free_state(s)
        return status

    return call


DESER = "fmi2DeSerializeFMUstate: cannot read the state: "
INCONSISTENT_STATE_CASES = [
    param(
        Case("instantiated", deserialize_inconsistent("eventMode"), ERROR, DESER),
        "DeSerializeFMUstate-eventMode-without-simulation",
    ),
    param(
        Case("instantiated", deserialize_inconsistent("continuousTimeMode"), ERROR, DESER),
        "DeSerializeFMUstate-continuousTimeMode-without-simulation",
    ),
]


@pytest.mark.parametrize("case", INCONSISTENT_STATE_CASES)
def test_inconsistent_fmu_states(make_me, lib, guid, model, case):
    run_case(make_me, lib, guid, model, case)


def test_inconsistent_co_simulation_state(make_me, lib, guid, model):
    i = make_me("cs-inconsistent", fmu_type=CO_SIMULATION)
    assert deserialize_inconsistent("stepComplete")(i) == ERROR
    assert_logged(i, DESER)


# -- 10. the full car ---------------------------------------------------------------
# One binary serves every model, told apart by the GUID. The cases above run on MRBDHalfCar; the ones
# about the ABI run on MRBDFullCar too (its own packaged FMU, 30 states, four event indicators), with
# its names for the half car's front input, wheel and tyre (FULL_CAR_NAMES): the state machine, the
# other interface's functions, NULL pointers, wrong lengths, non-finite states, fmi2SetTime, setting
# variables and inconsistent FMU states. (About 200 cases, 0.4 s measured.)


@pytest.fixture(scope="module")
def full_car(fmu_path, tmp_path_factory):
    """(library, GUID, Model) of the packaged MRBDFullCar.fmu."""
    from pathlib import Path

    from fmpy import extract, read_model_description

    from support.fmi2_abi import load_library

    path = fmu_path.with_name("MRBDFullCar.fmu")
    md = read_model_description(str(path))
    unzipped = extract(str(path), unzipdir=str(tmp_path_factory.mktemp("MRBDFullCar")))
    return load_library(Path(unzipped) / "binaries" / "linux64" / "MRBDFullCar.so"), md.guid, model_of(md)


@pytest.fixture
def make_full_car(full_car):
    yield from instances(*full_car)


def test_the_full_car_is_what_the_cases_assume(full_car):
    _, _, model = full_car
    assert model.identifier == "MRBDFullCar" and model.nx == 30 and model.n_event_indicators == 4
    assert all(role(model, n) in model.vr for n in (*ROLES, *FULL_CAR_NAMES))
    assert OUTPUT in model.states


FULL_CAR_CASES = [
    *state_machine_cases(),
    *wrong_interface_cases(),
    *NULL_CASES,
    *length_cases(),
    *VALUE_CASES,
    *TIME_CASES,
    *SETTING_CASES,
    *INCONSISTENT_STATE_CASES,
]


@pytest.mark.parametrize("case", FULL_CAR_CASES)
def test_full_car_case(make_full_car, full_car, case):
    run_case(make_full_car, *full_car, case)


def test_full_car_event_indicators_other_than_four_are_refused(make_full_car, full_car):
    lib, guid, model = full_car
    for n in (0, 2, 3, 5, model.nx, HUGE_N):
        run_case(
            make_full_car,
            lib,
            guid,
            model,
            Case(
                "continuousTimeMode",
                lambda i, n=n: i.lib.fmi2GetEventIndicators(i.c, doubles(*[SENTINEL] * 8), n),
                ERROR,
                f"fmi2GetEventIndicators: MRBDFullCar has 4 event indicators, but {n} were asked for",
            ),
        )


def test_full_car_event_indicators_are_its_four_tyres(make_full_car, full_car):
    """In continuous-time mode the four indicators are tyre.<corner>.contactIndicator, near the
    static loads (the Euler steps moved the wheels a little)."""
    _, _, model = full_car
    corners = ("frontLeft", "frontRight", "rearLeft", "rearRight")
    i = make_full_car("indicators")
    bring_to(i, "continuousTimeMode")
    z = doubles(*[SENTINEL] * 4)
    assert i.lib.fmi2GetEventIndicators(i.c, z, 4) == OK
    status, named = i.get_real(i.vrs(*[f"tyre.{c}.contactIndicator" for c in corners]))
    assert status == OK and list(z) == named
    status, loads = i.get_real(i.vrs(*[f"tyre.{c}.staticLoad" for c in corners]))
    assert status == OK
    # The half car's 4 426.5 N and 6 458.9 N (docs/model.md "Static loads") shared by two tyres each.
    assert loads == pytest.approx([2213.25, 2213.25, 3229.45, 3229.45], abs=0.1)
    assert list(z) != loads and list(z) == pytest.approx(loads, rel=0.2)


# -- 11. the pack alone and the body alone -------------------------------------------------
# MRBDPack4 (16 states, no event indicators) and FullCarBody (14 states, its four tyres' contact
# indicators) from their own packaged FMUs: the cases above that need no half-car variable, with
# each part's input and output (support.parts.ROLES), then the event indicators, bad value
# references, FMU states taken and set back, the other models' states and a wrong GUID. (About 360
# cases, 0.5 s measured.)


@pytest.fixture(scope="module")
def parts(fmu_path, tmp_path_factory):
    """{name: (library, GUID, Model)} of the packaged MRBDPack4.fmu and FullCarBody.fmu."""
    from pathlib import Path

    from fmpy import extract, read_model_description

    from support.fmi2_abi import load_library

    loaded = {}
    for name in PART_NAMES:
        path = fmu_path.with_name(f"{name}.fmu")
        md = read_model_description(str(path))
        unzipped = extract(str(path), unzipdir=str(tmp_path_factory.mktemp(name)))
        loaded[name] = (
            load_library(Path(unzipped) / "binaries" / "linux64" / f"{name}.so"),
            md.guid,
            model_of(md),
        )
    return loaded


@pytest.fixture
def made():
    instances = []
    yield instances
    for inst in instances:
        inst.free()


def part_factory(lib, guid, model, made):
    """A factory of raw instances of `model`, each added to `made` (which the caller frees)."""

    def factory(tag="me", **kwargs):
        inst = MEInst(lib, guid, model, tag, **kwargs)
        made.append(inst)
        return inst

    return factory


# The cases above that name no half-car variable the parts lack (speed, mount, current, the front
# wheel), less three whose premise the part does not have: the body's equations are linear (huge
# states give huge, finite derivatives: no fmi2Discard), the pack has no event indicators (a NULL
# array for none is no error), fmi2GetRealOutputDerivatives reads battery.z.
NOT_FOR_THE_PARTS = ("-speed-", "-mount-", "-current-", "fmi2GetReal-in-", "OutputDerivatives")
NOT_FOR = {
    "FullCarBody": (
        "SetContinuousStates-1e300-then-GetDerivatives-discards",
        "SetContinuousStates-minus-1e300-then-GetDerivatives-discards",
    ),
    "MRBDPack4": ("GetEventIndicators-NULL",),
}
PART_CASES = [
    pytest.param(name, p.values[0], id=f"{name}-{p.id}", marks=p.marks)
    for name in PART_NAMES
    for p in [
        *state_machine_cases(),
        *wrong_interface_cases(),
        *NULL_CASES,
        *length_cases(),
        *VALUE_CASES,
        *TIME_CASES,
        *INCONSISTENT_STATE_CASES,
    ]
    if not any(word in p.id for word in NOT_FOR_THE_PARTS) and p.id not in NOT_FOR[name]
]


@pytest.mark.parametrize("name,case", PART_CASES)
def test_part_case(parts, made, name, case):
    lib, guid, model = parts[name]
    run_case(part_factory(lib, guid, model, made), lib, guid, model, case)


def test_each_part_is_what_the_cases_assume(parts):
    for name, (_, _, model) in parts.items():
        roles = PART_ROLES[name]
        assert model.identifier == name and model.nx == roles["nx"]
        assert model.n_event_indicators == roles["n_event_indicators"]
        assert role(model, OUTPUT) in model.states and role(model, INPUT) in model.vr


@pytest.mark.parametrize("name", PART_NAMES)
def test_event_indicators_of_another_count_are_refused_by_each_part(parts, made, name):
    lib, guid, model = parts[name]
    n_own = model.n_event_indicators
    for n in sorted({0, 1, 2, 3, 5, model.nx, HUGE_N} - {n_own}):
        run_case(
            part_factory(lib, guid, model, made),
            lib,
            guid,
            model,
            Case(
                "continuousTimeMode",
                lambda i, n=n: i.lib.fmi2GetEventIndicators(i.c, doubles(*[SENTINEL] * 8), n),
                ERROR,
                f"fmi2GetEventIndicators: {name} has {n_own} event indicators, but {n} were asked for",
            ),
        )
    i = part_factory(lib, guid, model, made)("indicators")
    bring_to(i, "continuousTimeMode")
    z = doubles(*[SENTINEL] * 4)
    assert i.lib.fmi2GetEventIndicators(i.c, z, n_own) == OK
    if name == "FullCarBody":
        status, named = i.get_real(i.vrs(*[f"tyre.{c}.contactIndicator" for c in CORNERS]))
        assert status == OK and list(z) == named
        # Near the static loads (2 213.3 N front, 3 229.4 N rear) after the Euler steps, not at them.
        assert list(z) != [2213.25, 2213.25, 3229.45, 3229.45]
        assert list(z) == pytest.approx([2213.25, 2213.25, 3229.45, 3229.45], rel=0.2)
    else:
        assert list(z) == [SENTINEL] * 4  # nothing to write


@pytest.mark.parametrize("name", PART_NAMES)
@pytest.mark.parametrize("vr", ["unknown", "first-past-the-table"])
def test_bad_value_references_are_refused_by_each_part(parts, made, name, vr):
    lib, guid, model = parts[name]
    bad = PART_ROLES[name]["n_variables"] if vr != "unknown" else 9999
    for call, text in (
        (lambda i: i.get_real([bad])[0], f"fmi2GetReal: unknown value reference {bad}"),
        (lambda i: i.set_real([bad], [0.0]), f"fmi2SetReal: unknown value reference {bad}"),
    ):
        run_case(
            part_factory(lib, guid, model, made),
            lib,
            guid,
            model,
            Case("continuousTimeMode", call, ERROR, text),
        )


@pytest.mark.parametrize(
    "name,through",
    [
        ("MRBDPack4", "memory"),
        ("FullCarBody", "memory"),
        ("FullCarBody", "bytes"),
        ("MRBDPack4", "bytes"),
    ],
)
def test_a_part_takes_back_its_state_in_continuous_time_mode(parts, made, name, through):
    """A state taken after ten Euler steps and set back (as it is, or through its bytes) after ten
    more gives the derivatives it gave, bit for bit; the pack with its attachment points displaced."""
    lib, guid, model = parts[name]
    i = part_factory(lib, guid, model, made)("round-trip")
    if name == "MRBDPack4":  # the right-hand points up, the left down: the battery heaves and rolls
        assert (
            i.set_real(i.vrs(*[f"attachment.{c}.z" for c in CORNERS]), [-0.002, 0.002, -0.002, 0.002]) == OK
        )
    bring_to(i, "continuousTimeMode")
    before = evaluate(i)
    assert any(d != 0.0 for d in before)
    status, s = i.get_state()
    assert status == OK
    if through == "bytes":
        status, t = i.deserialize(i.serialize(s))
        assert status == OK and i.free_state(s) == OK
        s = t
    euler(i)
    assert evaluate(i) != before
    assert i.lib.fmi2SetFMUstate(i.c, s) == OK and i.free_state(s) == OK
    assert np.array(evaluate(i)).tobytes() == np.array(before).tobytes()
    assert_no_error_logged(i)


@pytest.mark.parametrize(
    "source,target",
    [
        ("MRBDPack4", "FullCarBody"),
        ("FullCarBody", "MRBDPack4"),
        ("MRBDPack4", "MRBDFullCar"),
        ("MRBDFullCar", "FullCarBody"),
    ],
)
def test_a_state_of_another_model_is_refused_by_each_part(parts, full_car, made, source, target):
    models = {**parts, "MRBDFullCar": full_car}
    src, dst = (part_factory(*models[n], made)(n) for n in (source, target))
    for i in (src, dst):
        bring_to(i, "continuousTimeMode")
    status, s = src.get_state()
    data = src.serialize(s)
    assert status == OK and src.free_state(s) == OK
    dst.mark()
    status, s = dst.deserialize(data)
    assert status == ERROR and s.value is None
    assert_logged(
        dst, "fmi2DeSerializeFMUstate: cannot read the state: the state belongs to another FMU or build"
    )
    evaluate(dst)


@pytest.mark.parametrize("name", PART_NAMES)
def test_a_wrong_guid_is_refused_by_each_part(parts, name):
    lib, guid, model = parts[name]
    before = len(MESSAGES)
    c = lib.fmi2Instantiate(
        b"wrong-guid",
        MODEL_EXCHANGE,
        b"{00000000-0000-0000-0000-000000000000}",
        None,
        C.byref(fmi_logging.callbacks()),
        0,
        0,
    )
    assert not c
    hits = [m[3] for m in MESSAGES[before:] if m[0] == "wrong-guid" and m[1] == ERROR]
    assert len(hits) == 1 and hits[0].startswith(
        "fmi2Instantiate: GUID {00000000-0000-0000-0000-000000000000}"
    ), hits
    assert f"{name} {guid}" in hits[0], hits
    assert_fresh_me_instance_works(lib, guid, model)
