"""Misuse of the FMI 2.0 Co-Simulation C ABI, case by case, through ctypes.

Every case checks three things: the return code (or the NULL/non-NULL
component of fmi2Instantiate), the message the FMU logs (an exact substring of
"<function name>: <reason>"), and that the process survives: a fresh instance
is instantiated, initialised and stepped after each case.

The expected behaviour comes from the FMI 2.0 standard (the Co-Simulation
state table of section 4.2.4, restricted to the states this FMU can reach)
and from the project's issue, not from the FMU's own tables: a case that
fails here is a finding about the FMU.

All instances log through the one process-wide callback struct of
mrbd.fmi_logging; the few cases that need no logger at all pass a
struct whose logger is NULL (nothing is registered with fmpy for it).
"""

import ctypes as C
import math
import random
import struct
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    calloc,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    free,
)

from mrbd import fmi_logging
from mrbd.fmi_logging import MESSAGES
from support.fmi2_abi import (
    CO_SIMULATION,
    DO_STEP_STATUS,
    ERROR,
    FORMAT_VERSION,
    INF,
    INTERFACE_WORD,
    LAST_SUCCESSFUL_TIME,
    LIFECYCLE_WORD,
    MODE_WORD,
    MODEL_EXCHANGE,
    NAN,
    OK,
    PARAMETER_WORD,
    PENDING_STATUS,
    STOP_WORD,
    TERMINATED,
    Inst,
    assert_logged,
    assert_no_error_logged,
    doubles,
    ints,
    load_library,
    patch_word,
    payload,
    reseal,
    strings,
    uints,
    unique_name,
)
from support.parts import PART_NAMES, drive
from support.parts import ROLES as PART_ROLES

# Value references: the position in modelDescription/src/variables.rs
# (checked against the packaged modelDescription.xml below).
SPEED, CURRENT, MOUNT, PARAMETER_SET, N_PAD = 0, 1, 2, 3, 4
TOLERANCE, M_S, R_1, R_2, K_T1 = 7, 8, 18, 19, 24
BATTERY_Z, CHASSIS_Z, MOUNT_FRONT_CURRENT, MODES_FREQUENCY_1 = 28, 33, 47, 51
UNKNOWN_VR = 9999
EXPECTED_VRS = {
    "speed": SPEED,
    "current": CURRENT,
    "mount": MOUNT,
    "mre.parameterSet": PARAMETER_SET,
    "mre.nPad": N_PAD,
    "solver.tolerance": TOLERANCE,
    "vehicle.m_s": M_S,
    "vehicle.r_1": R_1,
    "vehicle.r_2": R_2,
    "vehicle.k_t1": K_T1,
    "battery.z": BATTERY_Z,
    "chassis.z": CHASSIS_Z,
    "mount.front.current": MOUNT_FRONT_CURRENT,
    "modes.frequency[1]": MODES_FREQUENCY_1,
}

# Callback structs without a logger: the FMU must then write to stderr.
# Module-level so that they outlive every instance that copied them.
NO_LOGGER = fmi2CallbackFunctions()
NO_LOGGER.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
NO_LOGGER.freeMemory = fmi2CallbackFreeMemoryTYPE(free)


@pytest.fixture
def make(lib, guid):
    """Factory for raw instances; frees them after the test."""
    made = []

    def factory(tag="case", **kwargs):
        inst = Inst(lib, guid, tag, **kwargs)
        inst.battery_z, inst.front_current = BATTERY_Z, MOUNT_FRONT_CURRENT
        made.append(inst)
        return inst

    yield factory
    for inst in made:
        inst.free()


def assert_fresh_instance_works(lib, guid, battery_z=BATTERY_Z):
    """The process survived and the FMU still works: a new instance runs."""
    inst = Inst(lib, guid, "survivor")
    try:
        assert inst.setup() == OK
        assert inst.enter() == OK
        assert inst.exit() == OK
        assert inst.step(0.01) == OK
        status, (z,) = inst.get_real([battery_z])
        assert status == OK and math.isfinite(z)
        assert [m for m in inst.logged() if m[1] >= ERROR] == []
    finally:
        inst.free()


def bring_to(inst, state, stop=None):
    """Puts a fresh instance into `state` with valid calls.

    stepComplete is at t = 0; "stepped" is stepComplete at t = 1 s (four steps
    of 0.25 s, so the time is exact and the outputs are not zero); terminated
    and error are reached from "stepped", error by a step of size -1 s."""
    if state == "instantiated":
        return
    assert inst.setup(stop=stop) == OK
    assert inst.enter() == OK
    if state == "initializationMode":
        return
    assert inst.exit() == OK
    if state == "stepComplete":
        return
    for _ in range(4):
        assert inst.step(0.25) == OK
    assert inst.time == 1.0
    if state == "stepped":
        return
    if state == "terminated":
        assert inst.terminate() == OK
        return
    if state == "error":
        assert inst.step(-1.0) == ERROR
        return
    raise ValueError(state)


# ------------------------------------------------------------------ cases


@dataclass
class Case:
    state: str
    call: Callable[[Inst], int]
    status: int
    message: str | None = None
    #: Run right after instantiation, before bring_to (e.g. to set a parameter).
    pre: Callable[[Inst], None] | None = None
    #: Extra checks after the call.
    post: Callable[[Inst], None] | None = None
    stop: float | None = None


def run_case(make, lib, guid, case, battery_z=BATTERY_Z):
    inst = make(case.state)
    if case.pre:
        case.pre(inst)
    bring_to(inst, case.state, stop=case.stop)
    inst.mark()
    status = case.call(inst)
    assert status == case.status, (
        f"returned {status}, expected {case.status}; logged: {[m[3] for m in inst.logged()]}"
    )
    if case.message is None:
        assert_no_error_logged(inst)
    else:
        assert_logged(inst, case.message, case.status)
    if case.post:
        case.post(inst)
    assert_fresh_instance_works(lib, guid, battery_z)


# -- 1. the state machine ---------------------------------------------------
# FMI 2.0 section 4.2.4, for the states this FMU reaches (it never returns
# fmi2Pending or fmi2Discard, so stepInProgress/stepFailed/stepCanceled do not
# occur). Terminate after an error is allowed as the issue asks.
STATES = ("instantiated", "initializationMode", "stepComplete", "terminated", "error")
ALL = set(STATES)
READABLE = {"initializationMode", "stepComplete", "terminated", "error"}
SETTABLE = {"instantiated", "initializationMode", "stepComplete"}

ALLOWED_BY_THE_STANDARD = {
    "fmi2SetDebugLogging": ALL,
    "fmi2SetupExperiment": {"instantiated"},
    "fmi2EnterInitializationMode": {"instantiated"},
    "fmi2ExitInitializationMode": {"initializationMode"},
    "fmi2Terminate": {"stepComplete", "error"},
    "fmi2Reset": ALL,
    "fmi2GetReal": READABLE,
    "fmi2GetInteger": READABLE,
    "fmi2SetReal": SETTABLE,
    "fmi2SetInteger": SETTABLE,
    "fmi2GetFMUstate": ALL,
    "fmi2DoStep": {"stepComplete"},
    "fmi2CancelStep": set(),  # no asynchronous steps: never a step to cancel
    "fmi2GetRealStatus": {"stepComplete", "terminated"},
    "fmi2GetBooleanStatus": {"stepComplete", "terminated"},
}


def get_state_and_free(i):
    status, s = i.get_state()
    if status == OK:
        assert i.free_state(s) == OK
    return status


def run_after_reset(i):
    """After fmi2Reset the instance is as new: it initialises and steps."""
    i.mark()
    i.time = 0.0
    assert i.setup() == OK and i.enter() == OK and i.exit() == OK
    assert i.step(0.01) == OK
    assert_no_error_logged(i)


VALID_CALLS = {
    "fmi2SetDebugLogging": lambda i: i.lib.fmi2SetDebugLogging(i.c, 0, 0, None),
    "fmi2SetupExperiment": lambda i: i.setup(0.0, 10.0),
    "fmi2EnterInitializationMode": lambda i: i.enter(),
    "fmi2ExitInitializationMode": lambda i: i.exit(),
    "fmi2Terminate": lambda i: i.terminate(),
    "fmi2Reset": lambda i: i.reset(),
    "fmi2GetReal": lambda i: i.get_real([i.battery_z, SPEED])[0],
    "fmi2GetInteger": lambda i: i.get_integer([MOUNT])[0],
    "fmi2SetReal": lambda i: i.set_real([CURRENT], [1.5]),
    "fmi2SetInteger": lambda i: i.set_integer([MOUNT], [1]),
    "fmi2GetFMUstate": get_state_and_free,
    "fmi2DoStep": lambda i: i.step(0.01),
    "fmi2CancelStep": lambda i: i.lib.fmi2CancelStep(i.c),
    "fmi2GetRealStatus": lambda i: i.real_status()[0],
    "fmi2GetBooleanStatus": lambda i: i.lib.fmi2GetBooleanStatus(i.c, TERMINATED, C.byref(C.c_int(7))),
}

# Cells that are neither plain OK nor "illegal call".
SPECIAL_CELLS = {
    ("fmi2SetInteger", "stepComplete"): (
        ERROR,
        "fmi2SetInteger: mount is a fixed parameter and cannot be set after initialisation",
    ),
}
# fmi2GetRealStatus in the error state is tested with the integrator failure below.
NOT_IN_MATRIX = {("fmi2GetRealStatus", "error")}


def state_machine_cases():
    for function, allowed in ALLOWED_BY_THE_STANDARD.items():
        for state in STATES:
            if (function, state) in NOT_IN_MATRIX:
                continue
            post = run_after_reset if function == "fmi2Reset" else None
            if (function, state) in SPECIAL_CELLS:
                status, message = SPECIAL_CELLS[(function, state)]
                verdict = "special"
            elif state in allowed:
                status, message, verdict = OK, None, "allowed"
            else:
                status, message, verdict = ERROR, f"{function}: illegal call in state {state}", "illegal"
            yield pytest.param(
                Case(state, VALID_CALLS[function], status, message, post=post),
                id=f"{function}-in-{state}-{verdict}",
            )


@pytest.mark.parametrize("case", list(state_machine_cases()))
def test_state_machine(make, lib, guid, case):
    run_case(make, lib, guid, case)


def speed_is_default(i):
    status, (speed,) = i.get_real([SPEED])
    assert status == OK and speed == pytest.approx(20 / 3.6, rel=1e-15), speed


def current_output_is(value):
    def check(i):
        assert i.step(0.01) == OK
        status, (current,) = i.get_real([i.front_current])
        assert status == OK and current == value

    return check


def refuses_everything_but_the_allowed(i):
    """After an fmi2Error: DoStep and setters are refused, getters, Terminate,
    Reset and FreeInstance work."""
    i.mark()
    assert i.step(0.01) == ERROR
    assert_logged(i, "fmi2DoStep: illegal call in state error")
    assert i.set_real([CURRENT], [1.0]) == ERROR
    assert_logged(i, "fmi2SetReal: illegal call in state error")
    assert i.get_real([i.battery_z])[0] == OK
    assert i.get_integer([MOUNT])[0] == OK
    assert i.terminate() == OK
    assert i.reset() == OK
    run_after_reset(i)


def restore_after_error(i):
    """The standard's recovery path: fmi2SetFMUstate to the state saved at
    t = 1 s, before the error; stepping works again."""
    assert i.lib.fmi2SetFMUstate(i.c, i.saved) == OK
    i.time = 1.0
    assert i.step(0.25) == OK
    assert i.free_state(i.saved) == OK


def save_state(i):
    status, i.saved = i.get_state()
    assert status == OK


def save_state_at_one_second_then_fail(i):
    bring_to(i, "stepped")
    save_state(i)
    return i.step(0.0)


LIFECYCLE_CASES = [
    pytest.param(
        Case(
            "stepComplete",
            lambda i: i.exit(),
            ERROR,
            "fmi2ExitInitializationMode: illegal call in state stepComplete",
        ),
        id="ExitInitializationMode-twice",
    ),
    pytest.param(
        Case(
            "initializationMode",
            lambda i: i.enter(),
            ERROR,
            "fmi2EnterInitializationMode: illegal call in state initializationMode",
        ),
        id="EnterInitializationMode-twice",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.setup(0.0, 10.0),
            ERROR,
            "fmi2SetupExperiment: illegal call in state stepComplete",
        ),
        id="SetupExperiment-after-init",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.set_real([SPEED], [10.0]),
            ERROR,
            "fmi2SetReal: speed is a fixed parameter and cannot be set after initialisation",
        ),
        id="fixed-Real-parameter-after-init",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.set_integer([N_PAD], [3]),
            ERROR,
            "fmi2SetInteger: mre.nPad is a fixed parameter and cannot be set after initialisation",
        ),
        id="fixed-Integer-parameter-after-init",
    ),
    pytest.param(
        Case("initializationMode", lambda i: i.set_real([SPEED], [10.0]), OK),
        id="fixed-parameter-in-initializationMode-ok",
    ),
    pytest.param(
        Case("stepped", lambda i: i.set_real([CURRENT], [0.5]), OK, post=current_output_is(0.5)),
        id="tunable-current-between-steps-ok",
    ),
    pytest.param(
        Case("stepped", lambda i: i.set_real([CURRENT], [0.0]), OK, post=current_output_is(0.0)),
        id="tunable-current-to-its-min-ok",
    ),
    pytest.param(
        Case("terminated", lambda i: i.step(0.25), ERROR, "fmi2DoStep: illegal call in state terminated"),
        id="DoStep-after-Terminate",
    ),
    pytest.param(
        Case(
            "terminated",
            lambda i: i.set_real([CURRENT], [1.0]),
            ERROR,
            "fmi2SetReal: illegal call in state terminated",
        ),
        id="SetReal-after-Terminate",
    ),
    pytest.param(
        Case("terminated", lambda i: i.get_real([i.battery_z])[0], OK), id="GetReal-after-Terminate-ok"
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2CancelStep(i.c),
            ERROR,
            "fmi2CancelStep: illegal call in state stepComplete",
        ),
        id="CancelStep-between-steps",
    ),
    pytest.param(
        Case("error", lambda i: OK, OK, post=refuses_everything_but_the_allowed),
        id="after-an-error-only-the-allowed-calls-work",
    ),
    pytest.param(
        Case(
            "instantiated",
            save_state_at_one_second_then_fail,
            ERROR,
            "fmi2DoStep: communicationStepSize = 0 s must be finite and > 0",
            post=restore_after_error,
        ),
        id="SetFMUstate-recovers-from-an-error",
    ),
]


@pytest.mark.parametrize("case", LIFECYCLE_CASES)
def test_lifecycle(make, lib, guid, case):
    run_case(make, lib, guid, case)


# -- 2. bad input -------------------------------------------------------------


def null_vr(function, array):
    return lambda i: getattr(i.lib, function)(i.c, None, 2, array(0, 0))


def null_value(function, vrs):
    return lambda i: getattr(i.lib, function)(i.c, uints(*vrs), 2, None)


def set_all_or_nothing(i):
    return i.set_real([SPEED, CURRENT], [10.0, 3.0])


def set_m_s_zero(i):
    assert i.set_real([M_S], [0.0]) == OK


def set_k_t1_huge(i):
    assert i.set_real([K_T1], [1e308]) == OK


def set_r_zero(i):
    assert i.set_real([R_1, R_2], [0.0, 0.0]) == OK


BAD_INPUT_CASES = [
    # NULL arrays with nvr > 0
    pytest.param(
        Case(
            "stepped",
            null_vr("fmi2GetReal", doubles),
            ERROR,
            "fmi2GetReal: vr is NULL but 2 values were announced",
        ),
        id="GetReal-NULL-vr",
    ),
    pytest.param(
        Case(
            "stepped",
            null_value("fmi2GetReal", [BATTERY_Z, CHASSIS_Z]),
            ERROR,
            "fmi2GetReal: value is NULL but 2 values were announced",
        ),
        id="GetReal-NULL-value",
    ),
    pytest.param(
        Case(
            "instantiated",
            null_vr("fmi2SetReal", doubles),
            ERROR,
            "fmi2SetReal: vr is NULL but 2 values were announced",
        ),
        id="SetReal-NULL-vr",
    ),
    pytest.param(
        Case(
            "instantiated",
            null_value("fmi2SetReal", [SPEED, CURRENT]),
            ERROR,
            "fmi2SetReal: value is NULL but 2 values were announced",
        ),
        id="SetReal-NULL-value",
    ),
    pytest.param(
        Case(
            "stepped",
            null_vr("fmi2GetInteger", ints),
            ERROR,
            "fmi2GetInteger: vr is NULL but 2 values were announced",
        ),
        id="GetInteger-NULL-vr",
    ),
    pytest.param(
        Case(
            "stepped",
            null_value("fmi2GetInteger", [MOUNT, N_PAD]),
            ERROR,
            "fmi2GetInteger: value is NULL but 2 values were announced",
        ),
        id="GetInteger-NULL-value",
    ),
    pytest.param(
        Case(
            "instantiated",
            null_vr("fmi2SetInteger", ints),
            ERROR,
            "fmi2SetInteger: vr is NULL but 2 values were announced",
        ),
        id="SetInteger-NULL-vr",
    ),
    pytest.param(
        Case(
            "instantiated",
            null_value("fmi2SetInteger", [MOUNT, N_PAD]),
            ERROR,
            "fmi2SetInteger: value is NULL but 2 values were announced",
        ),
        id="SetInteger-NULL-value",
    ),
    pytest.param(
        Case("stepped", lambda i: i.lib.fmi2GetReal(i.c, None, 0, None), OK),
        id="GetReal-nvr-0-NULL-arrays-ok",
    ),
    pytest.param(
        Case("instantiated", lambda i: i.lib.fmi2SetReal(i.c, None, 0, None), OK),
        id="SetReal-nvr-0-NULL-arrays-ok",
    ),
    # unknown value references
    pytest.param(
        Case(
            "stepped",
            lambda i: i.get_real([BATTERY_Z, UNKNOWN_VR])[0],
            ERROR,
            "fmi2GetReal: unknown value reference 9999",
        ),
        id="GetReal-unknown-vr",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([UNKNOWN_VR], [1.0]),
            ERROR,
            "fmi2SetReal: unknown value reference 9999",
        ),
        id="SetReal-unknown-vr",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.get_integer([UNKNOWN_VR])[0],
            ERROR,
            "fmi2GetInteger: unknown value reference 9999",
        ),
        id="GetInteger-unknown-vr",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2GetBoolean(i.c, uints(UNKNOWN_VR), 1, ints(0)),
            ERROR,
            "fmi2GetBoolean: unknown value reference 9999",
        ),
        id="GetBoolean-unknown-vr",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.lib.fmi2SetString(i.c, uints(UNKNOWN_VR), 1, strings("x")),
            ERROR,
            "fmi2SetString: unknown value reference 9999",
        ),
        id="SetString-unknown-vr",
    ),
    # a value reference of the wrong type
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_integer([SPEED], [10]),
            ERROR,
            "fmi2SetInteger: value reference 0 (speed) is of type Real, not Integer",
        ),
        id="SetInteger-on-a-Real",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([MOUNT], [1.0]),
            ERROR,
            "fmi2SetReal: value reference 2 (mount) is of type Integer, not Real",
        ),
        id="SetReal-on-an-Enumeration",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.get_real([N_PAD])[0],
            ERROR,
            "fmi2GetReal: value reference 4 (mre.nPad) is of type Integer, not Real",
        ),
        id="GetReal-on-an-Integer",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.get_integer([BATTERY_Z])[0],
            ERROR,
            "fmi2GetInteger: value reference 28 (battery.z) is of type Real, not Integer",
        ),
        id="GetInteger-on-a-Real",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2GetBoolean(i.c, uints(SPEED), 1, ints(0)),
            ERROR,
            "fmi2GetBoolean: value reference 0 (speed) is of type Real, not Boolean",
        ),
        id="GetBoolean-on-a-Real",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2GetString(i.c, uints(MOUNT), 1, strings(None)),
            ERROR,
            "fmi2GetString: value reference 2 (mount) is of type Integer, not String",
        ),
        id="GetString-on-an-Enumeration",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.lib.fmi2SetBoolean(i.c, uints(SPEED), 1, ints(1)),
            ERROR,
            "fmi2SetBoolean: value reference 0 (speed) is of type Real, not Boolean",
        ),
        id="SetBoolean-on-a-Real",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([BATTERY_Z], [0.0]),
            ERROR,
            "fmi2SetReal: battery.z is an output and cannot be set",
        ),
        id="SetReal-on-an-output",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.set_real([MODES_FREQUENCY_1], [1.0]),
            ERROR,
            "fmi2SetReal: modes.frequency[1] is calculated and cannot be set",
        ),
        id="SetReal-on-a-calculatedParameter",
    ),
    # non-finite values
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([SPEED], [NAN]),
            ERROR,
            "fmi2SetReal: speed = NaN is not a finite number",
        ),
        id="speed-NaN",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([SPEED], [INF]),
            ERROR,
            "fmi2SetReal: speed = inf is not a finite number",
        ),
        id="speed-plus-Inf",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([K_T1], [-INF]),
            ERROR,
            "fmi2SetReal: vehicle.k_t1 = -inf is not a finite number",
        ),
        id="k_t1-minus-Inf",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.set_real([CURRENT], [NAN]),
            ERROR,
            "fmi2SetReal: current = NaN is not a finite number",
        ),
        id="current-NaN-between-steps",
    ),
    # outside min/max, not an enumeration item
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([CURRENT], [3.0]),
            ERROR,
            "fmi2SetReal: current = 3 A is outside its range [0, 2] A",
        ),
        id="current-3A",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.set_real([CURRENT], [3.0]),
            ERROR,
            "fmi2SetReal: current = 3 A is outside its range [0, 2] A",
        ),
        id="current-3A-between-steps",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.set_real([CURRENT], [-0.5]),
            ERROR,
            "fmi2SetReal: current = -0.5 A is outside its range [0, 2] A",
        ),
        id="current-negative-between-steps",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([SPEED], [-1.0]),
            ERROR,
            "fmi2SetReal: speed = -1 m/s is outside its range [0, ..] m/s",
        ),
        id="speed-minus-1",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_integer([N_PAD], [0]),
            ERROR,
            "fmi2SetInteger: mre.nPad = 0 is outside its range [1, ..]",
        ),
        id="nPad-0",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_integer([MOUNT], [3]),
            ERROR,
            "fmi2SetInteger: mount = 3 is not one of 1 (bolted), 2 (mre)",
        ),
        id="mount-not-an-item",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_integer([PARAMETER_SET], [0]),
            ERROR,
            "fmi2SetInteger: mre.parameterSet = 0 is not one of 1 (optimized), 2 (yu2016), 3 (paper_units)",
        ),
        id="parameterSet-not-an-item",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.set_real([TOLERANCE], [1.0]),
            ERROR,
            "fmi2SetReal: solver.tolerance = 1 is outside its range [",
        ),
        id="tolerance-above-max",
    ),
    pytest.param(
        Case(
            "instantiated",
            set_all_or_nothing,
            ERROR,
            "fmi2SetReal: current = 3 A is outside its range [0, 2] A",
            post=speed_is_default,
        ),
        id="SetReal-is-all-or-nothing",
    ),
    # values each in range that make no vehicle
    pytest.param(
        Case(
            "initializationMode",
            lambda i: i.exit(),
            ERROR,
            "fmi2ExitInitializationMode: vehicle.m_s must be > 0 (got 0)",
            pre=set_m_s_zero,
        ),
        id="ExitInitializationMode-with-zero-mass",
    ),
    pytest.param(
        Case(
            "initializationMode",
            lambda i: i.exit(),
            ERROR,
            "fmi2ExitInitializationMode: vehicle.r_1 + vehicle.r_2 must be > 0",
            pre=set_r_zero,
        ),
        id="ExitInitializationMode-with-a-point-battery",
    ),
    pytest.param(
        Case(
            "initializationMode",
            lambda i: i.get_real([MODES_FREQUENCY_1])[0],
            ERROR,
            "fmi2GetReal: vehicle.m_s must be > 0 (got 0)",
            pre=set_m_s_zero,
        ),
        id="GetReal-modes-with-zero-mass",
    ),
    # fmi2DoStep arguments
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(0.0),
            ERROR,
            "fmi2DoStep: communicationStepSize = 0 s must be finite and > 0",
        ),
        id="DoStep-h-0",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(-0.01),
            ERROR,
            "fmi2DoStep: communicationStepSize = -0.01 s must be finite and > 0",
        ),
        id="DoStep-h-negative",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(NAN),
            ERROR,
            "fmi2DoStep: communicationStepSize = NaN s must be finite and > 0",
        ),
        id="DoStep-h-NaN",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(INF),
            ERROR,
            "fmi2DoStep: communicationStepSize = inf s must be finite and > 0",
        ),
        id="DoStep-h-Inf",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(0.01, at=2.0),
            ERROR,
            "fmi2DoStep: currentCommunicationPoint = 2 s does not match the instance's time 1 s",
        ),
        id="DoStep-communication-point-ahead",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(0.01, at=0.75),
            ERROR,
            "fmi2DoStep: currentCommunicationPoint = 0.75 s does not match the instance's time 1 s",
        ),
        id="DoStep-communication-point-behind",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(0.01, at=NAN),
            ERROR,
            "fmi2DoStep: currentCommunicationPoint = NaN s does not match the instance's time 1 s",
        ),
        id="DoStep-communication-point-NaN",
    ),
    pytest.param(
        Case("stepped", lambda i: i.step(0.01, at=1.0 + 1e-12), OK),
        id="DoStep-communication-point-ulps-off-ok",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.step(0.5),
            ERROR,
            "fmi2DoStep: a step to t = 1.5 s goes past stopTime = 1.25 s",
            stop=1.25,
        ),
        id="DoStep-past-stopTime",
    ),
    pytest.param(Case("stepped", lambda i: i.step(0.25), OK, stop=1.25), id="DoStep-to-exactly-stopTime-ok"),
    # fmi2SetupExperiment arguments
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.setup(2.0, 1.0),
            ERROR,
            "fmi2SetupExperiment: stopTime = 1 must be finite and >= startTime = 2",
        ),
        id="SetupExperiment-stop-before-start",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.setup(NAN),
            ERROR,
            "fmi2SetupExperiment: startTime = NaN is not finite",
        ),
        id="SetupExperiment-start-NaN",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.setup(0.0, INF),
            ERROR,
            "fmi2SetupExperiment: stopTime = inf must be finite and >= startTime = 0",
        ),
        id="SetupExperiment-stop-Inf",
    ),
    pytest.param(
        Case("instantiated", lambda i: i.lib.fmi2SetupExperiment(i.c, 0, NAN, 0.0, 0, NAN), OK),
        id="SetupExperiment-undefined-NaN-stop-and-tolerance-ok",
    ),
    # status queries
    pytest.param(
        Case(
            "stepped",
            lambda i: i.real_status(DO_STEP_STATUS)[0],
            ERROR,
            "fmi2GetRealStatus: status kind 0 is not a Real status; fmi2LastSuccessfulTime (2) is",
        ),
        id="GetRealStatus-wrong-kind",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2GetRealStatus(i.c, LAST_SUCCESSFUL_TIME, None),
            ERROR,
            "fmi2GetRealStatus: the output pointer is NULL",
        ),
        id="GetRealStatus-NULL-value",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2GetBooleanStatus(i.c, LAST_SUCCESSFUL_TIME, C.byref(C.c_int())),
            ERROR,
            "fmi2GetBooleanStatus: status kind 2 is not a Boolean status; fmi2Terminated (3) is",
        ),
        id="GetBooleanStatus-wrong-kind",
    ),
]


@pytest.mark.parametrize("case", BAD_INPUT_CASES)
def test_bad_input(make, lib, guid, case):
    run_case(make, lib, guid, case)


def test_last_successful_time_is_the_instance_time(make):
    i = make("status")
    bring_to(i, "stepped")
    assert i.real_status() == (OK, 1.0)
    status = C.c_int(7)
    assert i.lib.fmi2GetBooleanStatus(i.c, TERMINATED, C.byref(status)) == OK and status.value == 0


# NULL instance: fmi2Error, no crash, and nothing logged (there is no logger).
NULL_INSTANCE_CALLS = {
    "fmi2SetDebugLogging": lambda lib: lib.fmi2SetDebugLogging(None, 1, 0, None),
    "fmi2SetupExperiment": lambda lib: lib.fmi2SetupExperiment(None, 0, 0.0, 0.0, 0, 0.0),
    "fmi2EnterInitializationMode": lambda lib: lib.fmi2EnterInitializationMode(None),
    "fmi2ExitInitializationMode": lambda lib: lib.fmi2ExitInitializationMode(None),
    "fmi2Terminate": lambda lib: lib.fmi2Terminate(None),
    "fmi2Reset": lambda lib: lib.fmi2Reset(None),
    "fmi2GetReal": lambda lib: lib.fmi2GetReal(None, uints(BATTERY_Z), 1, doubles(0.0)),
    "fmi2SetReal": lambda lib: lib.fmi2SetReal(None, uints(CURRENT), 1, doubles(1.0)),
    "fmi2GetInteger": lambda lib: lib.fmi2GetInteger(None, uints(MOUNT), 1, ints(0)),
    "fmi2SetInteger": lambda lib: lib.fmi2SetInteger(None, uints(MOUNT), 1, ints(1)),
    "fmi2GetFMUstate": lambda lib: lib.fmi2GetFMUstate(None, C.byref(C.c_void_p())),
    "fmi2SetFMUstate": lambda lib: lib.fmi2SetFMUstate(None, None),
    "fmi2DoStep": lambda lib: lib.fmi2DoStep(None, 0.0, 0.01, 1),
    "fmi2CancelStep": lambda lib: lib.fmi2CancelStep(None),
    "fmi2GetRealStatus": lambda lib: lib.fmi2GetRealStatus(None, LAST_SUCCESSFUL_TIME, C.byref(C.c_double())),
    "fmi2GetStatus": lambda lib: lib.fmi2GetStatus(None, DO_STEP_STATUS, C.byref(C.c_int())),
}


@pytest.mark.parametrize("function", NULL_INSTANCE_CALLS)
def test_null_instance(lib, guid, function):
    before = len(MESSAGES)
    assert NULL_INSTANCE_CALLS[function](lib) == ERROR
    assert MESSAGES[before:] == []
    assert_fresh_instance_works(lib, guid)


@pytest.mark.parametrize("memory", ["zeros", "random"])
@pytest.mark.parametrize("function", ["fmi2DoStep", "fmi2GetReal", "fmi2FreeInstance"])
def test_foreign_component_pointer(lib, guid, function, memory):
    """Not NULL, but no instance either (no magic number): refused, nothing logged."""
    c = foreign(memory)
    before = len(MESSAGES)
    if function == "fmi2DoStep":
        assert lib.fmi2DoStep(c, 0.0, 0.01, 1) == ERROR
    elif function == "fmi2GetReal":
        assert lib.fmi2GetReal(c, uints(BATTERY_Z), 1, doubles(0.0)) == ERROR
    else:
        lib.fmi2FreeInstance(c)
    assert MESSAGES[before:] == []
    assert_fresh_instance_works(lib, guid)


def test_free_instance_null(lib, guid):
    lib.fmi2FreeInstance(None)
    assert_fresh_instance_works(lib, guid)


def test_types_platform_and_version(lib):
    assert lib.fmi2GetTypesPlatform() == b"default"
    assert lib.fmi2GetVersion() == b"2.0"


def test_value_references_match_the_model_description(model_description):
    vrs = {v.name: v.valueReference for v in model_description.modelVariables}
    assert {name: vrs[name] for name in EXPECTED_VRS} == EXPECTED_VRS
    assert UNKNOWN_VR not in vrs.values()
    # The outputs of earlier releases keep their references; newer ones follow the table's end
    # (sorted: <ModelVariables> lists a derivative after its state, whatever its reference).
    first = sorted(output_vrs(model_description))[: MODES_FREQUENCY_1 - BATTERY_Z]
    assert first == list(range(BATTERY_Z, MODES_FREQUENCY_1))


def test_first_value_reference_past_the_table(make, lib, guid, model_description):
    past = len(model_description.modelVariables)
    run_case(
        make,
        lib,
        guid,
        Case(
            "instantiated",
            lambda i: i.set_integer([past], [1]),
            ERROR,
            f"fmi2SetInteger: unknown value reference {past}",
        ),
    )


# -- fmi2Instantiate -----------------------------------------------------------

GOOD = object()  # placeholder for the model's GUID


@dataclass
class InstantiateCase:
    name: str | None = "inst"
    fmu_type: int = CO_SIMULATION
    guid: object = GOOD
    resource: str | None = "file:///tmp/MRBDHalfCar/resources"
    callbacks: str = "shared"  # "shared", "null", "no-logger"
    visible: int = 0
    logging_on: int = 0
    ok: bool = True
    message: str | None = None  # logged (or printed to stderr without a logger)


INSTANTIATE_CASES = [
    pytest.param(InstantiateCase(), id="valid"),
    pytest.param(InstantiateCase(resource=None), id="resourceLocation-NULL-ok"),
    pytest.param(
        InstantiateCase(resource="file:///tmp/with%20space/resources"), id="resourceLocation-percent-20-ok"
    ),
    pytest.param(InstantiateCase(resource="file:///"), id="resourceLocation-file-root-ok"),
    pytest.param(InstantiateCase(resource=""), id="resourceLocation-empty-ok"),
    pytest.param(InstantiateCase(visible=1, logging_on=1), id="visible-and-loggingOn-ok"),
    pytest.param(
        InstantiateCase(
            guid="{00000000-0000-0000-0000-000000000000}",
            ok=False,
            message="fmi2Instantiate: GUID {00000000-0000-0000-0000-000000000000} does not match "
            "this binary's (MRBDHalfCar {",
        ),
        id="wrong-GUID",
    ),
    pytest.param(
        InstantiateCase(
            guid=None,
            ok=False,
            message="fmi2Instantiate: GUID NULL does not match this binary's (MRBDHalfCar {",
        ),
        id="NULL-GUID",
    ),
    pytest.param(
        InstantiateCase(
            name=None, ok=False, message="fmi2Instantiate: instanceName must be a non-empty string"
        ),
        id="NULL-instanceName",
    ),
    pytest.param(
        InstantiateCase(
            name="", ok=False, message="fmi2Instantiate: instanceName must be a non-empty string"
        ),
        id="empty-instanceName",
    ),
    # The FMUs declare <ModelExchange> too (tests/test_misuse_model_exchange.py).
    pytest.param(InstantiateCase(fmu_type=MODEL_EXCHANGE), id="ModelExchange-fmuType-ok"),
    pytest.param(
        InstantiateCase(
            fmu_type=7,
            ok=False,
            message="fmi2Instantiate: fmuType = 7 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)",
        ),
        id="fmuType-out-of-the-enum",
    ),
    pytest.param(InstantiateCase(callbacks="no-logger"), id="NULL-logger-in-the-struct-ok"),
    pytest.param(
        InstantiateCase(
            callbacks="no-logger",
            guid="{bad}",
            ok=False,
            message="fmi2Instantiate: GUID {bad} does not match this binary's (MRBDHalfCar {",
        ),
        id="NULL-logger-and-wrong-GUID-to-stderr",
    ),
    # Nobody to log to: the message goes to stderr, as with a NULL logger.
    pytest.param(
        InstantiateCase(callbacks="null", ok=False, message="fmi2Instantiate: "), id="NULL-callback-functions"
    ),
]


@pytest.mark.parametrize("case", INSTANTIATE_CASES)
def test_instantiate(lib, guid, capfd, case):
    callbacks = {"shared": C.byref(fmi_logging.callbacks()), "null": None, "no-logger": C.byref(NO_LOGGER)}[
        case.callbacks
    ]
    name = None if case.name is None else unique_name(case.name) if case.name else ""
    given_guid = guid if case.guid is GOOD else case.guid
    capfd.readouterr()
    before = len(MESSAGES)
    c = lib.fmi2Instantiate(
        None if name is None else name.encode(),
        case.fmu_type,
        None if given_guid is None else given_guid.encode(),
        None if case.resource is None else case.resource.encode(),
        callbacks,
        case.visible,
        case.logging_on,
    )
    try:
        logged = MESSAGES[before:]
        err = capfd.readouterr().err
        if case.ok:
            assert c, f"fmi2Instantiate returned NULL: {logged} {err}"
            assert [m for m in logged if m[1] >= ERROR] == []
            # The instance works.
            assert lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
            assert lib.fmi2EnterInitializationMode(c) == OK
            assert lib.fmi2ExitInitializationMode(c) == OK
            if case.fmu_type == CO_SIMULATION:
                assert lib.fmi2DoStep(c, 0.0, 0.01, 1) == OK
            else:
                assert lib.fmi2EnterContinuousTimeMode(c) == OK
        else:
            assert not c, "fmi2Instantiate should have returned NULL"
            if case.callbacks == "shared":
                hits = [m for m in logged if case.message in m[3]]
                assert hits, f"expected {case.message!r}; logged: {logged}"
                assert hits[0][0] == (name or "") and hits[0][1] == ERROR and hits[0][2] == "logStatusError"
                assert hits[0][3].startswith("fmi2Instantiate: ")
            else:
                assert logged == []
                lines = [line for line in err.splitlines() if case.message in line]
                assert lines, f"expected {case.message!r} on stderr, got {err!r}"
                if case.callbacks == "null":
                    assert "NULL" in lines[0], lines[0]
    finally:
        if c:
            lib.fmi2FreeInstance(c)
    assert_fresh_instance_works(lib, guid)


def test_null_logger_sends_messages_to_stderr(lib, guid, make, capfd):
    i = make("nolog", callbacks=NO_LOGGER)
    capfd.readouterr()
    assert i.step(0.01) == ERROR
    err = capfd.readouterr().err
    assert f"{i.name} [logStatusError] fmi2DoStep: illegal call in state instantiated" in err, err
    assert i.logged() == []
    # Reset, then a normal run with a NULL logger is silent and works.
    assert i.reset() == OK
    capfd.readouterr()
    bring_to(i, "stepped")
    assert capfd.readouterr().err == ""
    assert_fresh_instance_works(lib, guid)


# -- integrator failure --------------------------------------------------------
# vehicle.k_t1 = 1e308 is in range (min 0, no max) but the first trial step
# overflows the tyre force: the state becomes non-finite at once.


def output_vrs(model_description):
    return [
        v.valueReference
        for v in model_description.modelVariables
        if v.causality == "output" and v.type == "Real"
    ]


@pytest.fixture(scope="session")
def outputs(model_description):
    return output_vrs(model_description)


def fail_at_start(make, outputs):
    i = make("blowup")
    set_k_t1_huge(i)
    bring_to(i, "stepComplete")
    status, before = i.get_real(outputs)
    assert status == OK
    i.mark()
    return i, before, i.step(0.01)


# The same failure in the middle of a run, where the kept state is not zero:
# a state saved at t = 1 s is edited to have k_t1 = 1e308 (the checksum
# recomputed) and restored.
LAYOUT = {}


def has_simulation_word():
    return PARAMETER_WORD + LAYOUT["parameters"]


def current_word():
    return has_simulation_word() + 1


@pytest.fixture(scope="module", autouse=True)
def layout(model_description):
    # The snapshot holds every parameter in value-reference order; the ones
    # edited here (vehicle and MRE) come first, at word PARAMETER_WORD + vr.
    parameters = [v.valueReference for v in model_description.modelVariables if v.causality == "parameter"]
    assert parameters[: K_T1 + 4] == list(range(K_T1 + 4))
    LAYOUT["parameters"] = len(parameters)


def test_serialized_layout_is_as_assumed(make):
    """The white-box edits above rely on this layout (snapshot.rs)."""
    i = make("layout")
    bring_to(i, "stepped")
    status, s = i.get_state()
    assert status == OK
    data = i.serialize(s)
    assert i.free_state(s) == OK
    w = payload(data)
    assert data[:8] == b"MRBDFMUS" and struct.unpack_from("<IQ", data, 8) == (FORMAT_VERSION, len(data))
    # Co-Simulation, stepComplete, start 0, no stop time
    assert w[:PARAMETER_WORD] == (float(CO_SIMULATION), MODE_WORD["stepComplete"], 0.0, 0.0, 0.0)
    assert w[PARAMETER_WORD + SPEED] == 20 / 3.6 and w[PARAMETER_WORD + K_T1] == 90_000.0
    assert w[PARAMETER_WORD + MOUNT] == 2.0 and w[PARAMETER_WORD + N_PAD] == 2.0
    h = has_simulation_word()
    assert w[h : h + 4] == (1.0, 2.0, 0.0, 1.0)  # simulation, current 2 A, t_start 0, t 1 s


def fail_mid_run(make, outputs):
    i = make("blowup-mid")
    bring_to(i, "stepped")
    status, s = i.get_state()
    assert status == OK
    edited = patch_word(i.serialize(s), PARAMETER_WORD + K_T1, 1e308)
    assert i.free_state(s) == OK
    status, s = i.deserialize(edited)
    assert status == OK, [m[3] for m in i.logged()]
    assert i.lib.fmi2SetFMUstate(i.c, s) == OK
    assert i.free_state(s) == OK
    status, before = i.get_real(outputs)
    assert status == OK
    i.mark()
    return i, before, i.step(0.25)


# Each failure with the message it must give: the time, the reason, and
# that the last good state is kept.
FAILURES = {
    "at-start": (
        fail_at_start,
        "fmi2DoStep: integration from t = 0 s to 0.01 s failed: "
        "the state became non-finite at t = 0 s; the state at t = 0 s is kept",
    ),
    # The integrator may be a little past the communication point (dense
    # output), so the failure's own time is only known to start with "1".
    "mid-run": (
        fail_mid_run,
        "fmi2DoStep: integration from t = 1 s to 1.25 s failed: the state became non-finite at t = 1",
    ),
}


@pytest.mark.parametrize("when", FAILURES)
@pytest.mark.parametrize("aspect", ["message", "status-query-follows-the-standard", "outputs-unchanged"])
def test_non_finite_state(make, lib, guid, outputs, when, aspect):
    fail, message = FAILURES[when]
    i, before, status = fail(make, outputs)
    assert status == ERROR
    if aspect == "message":
        assert_logged(i, message)
    elif aspect == "status-query-follows-the-standard":
        # FMI 2.0 allows fmi2GetRealStatus only in stepComplete, stepFailed
        # and terminated; after fmi2Error the kept time is in the message.
        i.mark()
        assert i.real_status()[0] == ERROR
        assert_logged(i, "fmi2GetRealStatus: illegal call in state error")
    elif aspect == "outputs-unchanged":
        status, after = i.get_real(outputs)
        assert status == OK
        assert np.array(after).tobytes() == np.array(before).tobytes()
        assert when == "at-start" or np.any(np.array(before) != 0.0)
    assert_fresh_instance_works(lib, guid)


# -- 3. unsupported optional functions -----------------------------------------

ASYNC = 'fmi2DoStep never runs asynchronously (canRunAsynchronuously="false"), so there is no such status'
# Directional derivatives are provided (exact; tests/test_model_exchange.py),
# with respect to inputs (and, in Model Exchange, states) only.
DIRECTIONAL_MISUSE = {
    "with-respect-to-a-parameter": (
        lambda i: i.lib.fmi2GetDirectionalDerivative(
            i.c, uints(BATTERY_Z), 1, uints(SPEED), 1, doubles(1.0), doubles(0.0)
        ),
        "fmi2GetDirectionalDerivative: speed is not a known: directional derivatives are taken with respect "
        "to inputs",
    ),
    "with-respect-to-a-state-in-co-simulation": (
        lambda i: i.lib.fmi2GetDirectionalDerivative(
            i.c, uints(BATTERY_Z), 1, uints(BATTERY_Z), 1, doubles(1.0), doubles(0.0)
        ),
        "fmi2GetDirectionalDerivative: battery.z is not a known",
    ),
    "of-a-parameter": (
        lambda i: i.lib.fmi2GetDirectionalDerivative(
            i.c, uints(SPEED), 1, uints(), 0, doubles(), doubles(0.0)
        ),
        "fmi2GetDirectionalDerivative: speed is not an unknown",
    ),
    "NULL-arrays": (
        lambda i: i.lib.fmi2GetDirectionalDerivative(i.c, None, 3, None, 3, None, None),
        "fmi2GetDirectionalDerivative: vUnknown_ref is NULL but 3 values were announced",
    ),
}


@pytest.mark.parametrize("case", DIRECTIONAL_MISUSE)
def test_directional_derivative_misuse(make, lib, guid, case):
    call, message = DIRECTIONAL_MISUSE[case]
    run_case(make, lib, guid, Case("stepped", call, ERROR, message))


UNSUPPORTED = {
    "fmi2GetStatus": (
        lambda i: i.lib.fmi2GetStatus(i.c, DO_STEP_STATUS, C.byref(C.c_int())),
        f"fmi2GetStatus: {ASYNC}",
    ),
    "fmi2GetStatus-NULL-value": (
        lambda i: i.lib.fmi2GetStatus(i.c, PENDING_STATUS, None),
        f"fmi2GetStatus: {ASYNC}",
    ),
    "fmi2GetIntegerStatus": (
        lambda i: i.lib.fmi2GetIntegerStatus(i.c, DO_STEP_STATUS, C.byref(C.c_int())),
        "fmi2GetIntegerStatus: FMI 2.0 defines no Integer status",
    ),
    "fmi2GetStringStatus": (
        lambda i: i.lib.fmi2GetStringStatus(i.c, PENDING_STATUS, C.byref(C.c_char_p())),
        f"fmi2GetStringStatus: {ASYNC}",
    ),
}


@pytest.mark.parametrize("function", UNSUPPORTED)
def test_unsupported_function(make, lib, guid, function):
    call, message = UNSUPPORTED[function]
    run_case(make, lib, guid, Case("stepped", call, ERROR, message))


# Input and output derivatives exist (order 1); misuse is refused by name.
DERIVATIVE_MISUSE = {
    "input-derivative-of-a-parameter": (
        lambda i: i.lib.fmi2SetRealInputDerivatives(i.c, uints(CURRENT), 1, ints(1), doubles(0.1)),
        "fmi2SetRealInputDerivatives: current is not an input: fmi2SetRealInputDerivatives applies to Real "
        "inputs only",
    ),
    "input-derivative-NULL-arrays": (
        lambda i: i.lib.fmi2SetRealInputDerivatives(i.c, None, 5, None, None),
        "fmi2SetRealInputDerivatives: vr is NULL but 5 values were announced",
    ),
    "output-derivative-of-order-2": (
        lambda i: i.lib.fmi2GetRealOutputDerivatives(i.c, uints(BATTERY_Z), 1, ints(2), doubles(0.0)),
        "fmi2GetRealOutputDerivatives: order = 2 for battery.z: this FMU provides first derivatives only",
    ),
    "output-derivative-of-a-parameter": (
        lambda i: i.lib.fmi2GetRealOutputDerivatives(i.c, uints(SPEED), 1, ints(1), doubles(0.0)),
        "fmi2GetRealOutputDerivatives: speed is not an output",
    ),
}


@pytest.mark.parametrize("case", DERIVATIVE_MISUSE)
def test_derivative_misuse(make, lib, guid, case):
    call, message = DERIVATIVE_MISUSE[case]
    run_case(make, lib, guid, Case("stepped", call, ERROR, message))


def test_output_derivative_of_battery_z_is_battery_v(make):
    i = make("output-derivative")
    bring_to(i, "stepped")
    rate = doubles(0.0)
    assert i.lib.fmi2GetRealOutputDerivatives(i.c, uints(BATTERY_Z), 1, ints(1), rate) == OK
    status, (v,) = i.get_real([BATTERY_Z + 1])
    assert status == OK and abs(v) > 1e-3
    # Measured: 2.8e-13 (relative).
    assert abs(rate[0] - v) <= 3e-12 * abs(v)


# -- 4. FMU state misuse ---------------------------------------------------------

FOREIGN_SIZE = 1 << 16
_FOREIGN = {
    "zeros": C.create_string_buffer(FOREIGN_SIZE),
    "random": C.create_string_buffer(random.Random(1).randbytes(FOREIGN_SIZE), FOREIGN_SIZE),
}


def foreign(kind):
    return C.cast(_FOREIGN[kind], C.c_void_p)


def serialized(i):
    status, s = i.get_state()
    assert status == OK
    data = i.serialize(s)
    assert i.free_state(s) == OK
    return data


def deserialize_edited(edit):
    def call(i):
        data = edit(serialized(i))
        status, s = i.deserialize(data)
        if status == OK:
            i.free_state(s)
        return status

    return call


def flip(data, at):
    b = bytearray(data)
    b[at] ^= 0x01
    return bytes(b)


def with_version(data, version):
    b = bytearray(data)
    struct.pack_into("<I", b, 8, version)
    return bytes(b)


def with_other_guid(data):
    b = bytearray(data)
    at = 24 + 1  # the first hex digit after "{"
    b[at] = ord("0") if b[at] != ord("0") else ord("1")
    return reseal(b)


def free_twice_same_variable(i):
    status, s = i.get_state()
    assert status == OK
    assert i.free_state(s) == OK
    assert s.value is None  # the FMU sets the importer's pointer to NULL
    return i.free_state(s)


def free_twice_copied_pointer(i):
    status, s = i.get_state()
    assert status == OK
    copy = C.c_void_p(s.value)
    assert i.free_state(s) == OK
    return i.free_state(copy)


def state_and_size(i):
    """A fresh FMU state and the byte size it serialises to (kept on i.needed)."""
    status, s = i.get_state()
    assert status == OK
    need = C.c_size_t()
    assert i.lib.fmi2SerializedFMUstateSize(i.c, s, C.byref(need)) == OK
    i.needed = need.value
    return s


def serialize_into(size_delta):
    def call(i):
        s = state_and_size(i)
        buf = C.create_string_buffer(max(i.needed + size_delta, 1))
        status = i.lib.fmi2SerializeFMUstate(i.c, s, buf, i.needed + size_delta)
        assert i.free_state(s) == OK
        return status

    return call


def serialize_small_message(i):
    assert_logged(
        i, f"fmi2SerializeFMUstate: the buffer holds {i.needed - 1} bytes but the state needs {i.needed}"
    )


def serialize_null_buffer(i):
    s = state_and_size(i)
    status = i.lib.fmi2SerializeFMUstate(i.c, s, None, i.needed)
    assert i.free_state(s) == OK
    return status


def serialize_null_message(i):
    assert_logged(i, f"fmi2SerializeFMUstate: serializedState is NULL but {i.needed} values were announced")


def deserialize_bytes(data):
    def call(i):
        status, s = i.deserialize(data)
        if status == OK:
            i.free_state(s)
        return status

    return call


def deserialize_truncated(i):
    data = serialized(i)
    i.size = len(data)
    status, _ = i.deserialize(data[:-1])
    return status


def truncated_message(i):
    assert_logged(
        i,
        f"fmi2DeSerializeFMUstate: cannot read the state: the state declares {i.size} bytes but "
        f"{i.size - 1} were given",
    )


def deserialize_random_of_the_right_size(i):
    data = serialized(i)
    return deserialize_bytes(random.Random(2).randbytes(len(data)))(i)


def state_is_still_usable(i):
    """A refused state operation leaves the instance's own states intact: a
    state taken now can be restored (fmi2SetFMUstate is allowed in error)."""
    status, s = i.get_state()
    assert status == OK
    assert i.lib.fmi2SetFMUstate(i.c, s) == OK
    assert i.free_state(s) == OK


DESER = "fmi2DeSerializeFMUstate: cannot read the state: "
STATE_CASES = [
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SetFMUstate(i.c, None),
            ERROR,
            "fmi2SetFMUstate: FMUstate is NULL or not a state of this FMU",
        ),
        id="SetFMUstate-NULL",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SetFMUstate(i.c, foreign("zeros")),
            ERROR,
            "fmi2SetFMUstate: FMUstate is NULL or not a state of this FMU",
            post=state_is_still_usable,
        ),
        id="SetFMUstate-foreign-zeroed-memory",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SetFMUstate(i.c, foreign("random")),
            ERROR,
            "fmi2SetFMUstate: FMUstate is NULL or not a state of this FMU",
        ),
        id="SetFMUstate-foreign-random-memory",
    ),
    pytest.param(
        Case(
            "stepped", lambda i: i.lib.fmi2GetFMUstate(i.c, None), ERROR, "fmi2GetFMUstate: FMUstate is NULL"
        ),
        id="GetFMUstate-NULL-pointer",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2GetFMUstate(i.c, C.byref(C.c_void_p(foreign("zeros").value))),
            ERROR,
            "fmi2GetFMUstate: *FMUstate is not a state of this FMU",
        ),
        id="GetFMUstate-into-a-foreign-state",
    ),
    pytest.param(Case("stepped", free_twice_same_variable, OK), id="FreeFMUstate-twice-same-variable-ok"),
    pytest.param(
        Case(
            "stepped",
            free_twice_copied_pointer,
            ERROR,
            "fmi2FreeFMUstate: *FMUstate is not a state of this FMU",
        ),
        id="FreeFMUstate-twice-copied-pointer",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2FreeFMUstate(i.c, C.byref(C.c_void_p(foreign("random").value))),
            ERROR,
            "fmi2FreeFMUstate: *FMUstate is not a state of this FMU",
        ),
        id="FreeFMUstate-foreign",
    ),
    pytest.param(Case("stepped", lambda i: i.lib.fmi2FreeFMUstate(i.c, None), OK), id="FreeFMUstate-NULL-ok"),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SerializedFMUstateSize(i.c, None, C.byref(C.c_size_t())),
            ERROR,
            "fmi2SerializedFMUstateSize: FMUstate is NULL or not a state of this FMU",
        ),
        id="SerializedFMUstateSize-NULL-state",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SerializedFMUstateSize(i.c, foreign("zeros"), C.byref(C.c_size_t())),
            ERROR,
            "fmi2SerializedFMUstateSize: FMUstate is NULL or not a state of this FMU",
        ),
        id="SerializedFMUstateSize-foreign-state",
    ),
    pytest.param(
        Case(
            "stepped",
            serialize_into(-1),
            ERROR,
            "fmi2SerializeFMUstate: the buffer holds ",
            post=serialize_small_message,
        ),
        id="SerializeFMUstate-buffer-one-byte-short",
    ),
    pytest.param(Case("stepped", serialize_into(0), OK), id="SerializeFMUstate-exact-buffer-ok"),
    pytest.param(
        Case(
            "stepped",
            serialize_null_buffer,
            ERROR,
            "fmi2SerializeFMUstate: serializedState is NULL",
            post=serialize_null_message,
        ),
        id="SerializeFMUstate-NULL-buffer",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SerializeFMUstate(i.c, foreign("random"), C.create_string_buffer(4096), 4096),
            ERROR,
            "fmi2SerializeFMUstate: FMUstate is NULL or not a state of this FMU",
        ),
        id="SerializeFMUstate-foreign-state",
    ),
    pytest.param(
        Case("stepped", deserialize_truncated, ERROR, DESER + "the state declares ", post=truncated_message),
        id="DeSerializeFMUstate-one-byte-short",
    ),
    pytest.param(
        Case("stepped", deserialize_edited(lambda d: d[:5]), ERROR, DESER + "truncated: 5 bytes"),
        id="DeSerializeFMUstate-5-bytes",
    ),
    pytest.param(
        Case("stepped", deserialize_edited(lambda d: d[:16]), ERROR, DESER + "truncated: 16 bytes"),
        id="DeSerializeFMUstate-16-bytes",
    ),
    pytest.param(
        Case("stepped", deserialize_edited(lambda d: d + b"\0"), ERROR, DESER + "the state declares "),
        id="DeSerializeFMUstate-one-byte-too-many",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: flip(d, len(d) // 2)),
            ERROR,
            DESER + "checksum mismatch: the bytes are corrupt",
        ),
        id="DeSerializeFMUstate-flipped-payload-byte",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: flip(d, len(d) - 1)),
            ERROR,
            DESER + "checksum mismatch: the bytes are corrupt",
        ),
        id="DeSerializeFMUstate-flipped-checksum-byte",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: flip(d, 30)),
            ERROR,
            DESER + "checksum mismatch: the bytes are corrupt",
        ),
        id="DeSerializeFMUstate-flipped-GUID-byte",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: flip(d, 0)),
            ERROR,
            DESER + "not a serialised state of these FMUs (wrong magic bytes)",
        ),
        id="DeSerializeFMUstate-flipped-magic-byte",
    ),
    pytest.param(
        Case("stepped", deserialize_edited(lambda d: flip(d, 12)), ERROR, DESER + "the state declares "),
        id="DeSerializeFMUstate-flipped-length-byte",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_random_of_the_right_size,
            ERROR,
            DESER + "not a serialised state of these FMUs (wrong magic bytes)",
        ),
        id="DeSerializeFMUstate-random-bytes",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: with_version(d, FORMAT_VERSION + 1)),
            ERROR,
            DESER + f"format version {FORMAT_VERSION + 1} is not supported (this FMU reads version "
            f"{FORMAT_VERSION})",
        ),
        id="DeSerializeFMUstate-next-format-version",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: with_version(d, 0)),
            ERROR,
            DESER + f"format version 0 is not supported (this FMU reads version {FORMAT_VERSION})",
        ),
        id="DeSerializeFMUstate-format-version-0",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(with_other_guid),
            ERROR,
            DESER + "the state belongs to another FMU or build (GUID {",
        ),
        id="DeSerializeFMUstate-other-GUID-resealed",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(d, LIFECYCLE_WORD, 12.0)),
            ERROR,
            DESER + "invalid lifecycle state",
        ),
        id="DeSerializeFMUstate-invalid-lifecycle-state-resealed",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(d, INTERFACE_WORD, 2.0)),
            ERROR,
            DESER + "invalid interface",
        ),
        id="DeSerializeFMUstate-invalid-interface-resealed",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(d, current_word(), 5.0)),
            ERROR,
            DESER + "the saved current 5 A is outside [0, 2] A",
        ),
        id="DeSerializeFMUstate-current-5A-resealed",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(d, has_simulation_word(), 0.5)),
            ERROR,
            DESER + "invalid simulation flag",
        ),
        id="DeSerializeFMUstate-invalid-flag-resealed",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(d, PARAMETER_WORD + M_S, NAN)),
            ERROR,
            DESER + "vehicle.m_s = NaN is not a finite number",
        ),
        id="DeSerializeFMUstate-NaN-mass-resealed",
    ),
    # GetFMUstate is refused in the fatal state, so no genuine state is fatal;
    # one that says so would leave an instance that only fmi2FreeInstance accepts.
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(d, LIFECYCLE_WORD, MODE_WORD["fatal"])),
            ERROR,
            DESER + "invalid lifecycle state",
        ),
        id="DeSerializeFMUstate-fatal-lifecycle-resealed",
    ),
    # A defined but NaN stop time would silently switch off the stop-time check
    # (fmi2SetupExperiment refuses it).
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: patch_word(patch_word(d, STOP_WORD, 1.0), STOP_WORD + 1, NAN)),
            ERROR,
            DESER + "invalid stop time",
        ),
        id="DeSerializeFMUstate-NaN-stopTime-resealed",
    ),
    pytest.param(
        Case("stepped", deserialize_bytes(b""), ERROR, DESER + "truncated: 0 bytes"),
        id="DeSerializeFMUstate-zero-length",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2DeSerializeFMUstate(i.c, None, 606, C.byref(C.c_void_p())),
            ERROR,
            "fmi2DeSerializeFMUstate: serializedState is NULL",
        ),
        id="DeSerializeFMUstate-NULL-bytes",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2DeSerializeFMUstate(i.c, C.create_string_buffer(8), 8, None),
            ERROR,
            "fmi2DeSerializeFMUstate: FMUstate is NULL",
        ),
        id="DeSerializeFMUstate-NULL-state-pointer",
    ),
    pytest.param(
        Case("stepped", deserialize_edited(lambda d: d), OK), id="DeSerializeFMUstate-intact-bytes-ok"
    ),
]


@pytest.mark.parametrize("case", STATE_CASES)
def test_fmu_state_misuse(make, lib, guid, case):
    run_case(make, lib, guid, case)


# -- 5. debug logging ----------------------------------------------------------

DEBUG_CASES = [
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SetDebugLogging(i.c, 1, 1, strings("noSuchCategory")),
            ERROR,
            'fmi2SetDebugLogging: unknown log category "noSuchCategory"; declared: logStatusWarning, '
            "logStatusError, logStatusFatal, logValidity, logEvents, logAll",
        ),
        id="unknown-category",
    ),
    pytest.param(
        Case(
            "instantiated",
            lambda i: i.lib.fmi2SetDebugLogging(i.c, 1, 1, strings("")),
            ERROR,
            'fmi2SetDebugLogging: unknown log category ""',
        ),
        id="empty-category-name",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SetDebugLogging(i.c, 1, 2, None),
            ERROR,
            "fmi2SetDebugLogging: categories is NULL but 2 values were announced",
        ),
        id="NULL-categories-with-n-2",
    ),
    pytest.param(
        Case(
            "stepped",
            lambda i: i.lib.fmi2SetDebugLogging(i.c, 1, 2, strings("logEvents", None)),
            ERROR,
            "fmi2SetDebugLogging: a category name is NULL",
        ),
        id="NULL-category-name-in-the-array",
    ),
    pytest.param(
        Case("stepped", lambda i: i.lib.fmi2SetDebugLogging(i.c, 1, 2, strings("logEvents", "logAll")), OK),
        id="known-categories-ok",
    ),
    pytest.param(
        Case("stepped", lambda i: i.lib.fmi2SetDebugLogging(i.c, 0, 0, None), OK),
        id="all-off-NULL-with-n-0-ok",
    ),
]


@pytest.mark.parametrize("case", DEBUG_CASES)
def test_debug_logging(make, lib, guid, case):
    run_case(make, lib, guid, case)


# -- 6. the full car -------------------------------------------------------------
# One binary serves every model, told apart by the GUID. The cases above run on
# MRBDHalfCar; a representative subset about the ABI runs on MRBDFullCar too, from
# its own packaged FMU: the whole state machine, the lifecycle, bad value
# references, out-of-range values, FMU state misuse, and the answers that name
# the model (about 160 cases, 0.5 s measured).


@dataclass(frozen=True)
class Model:
    lib: object
    guid: str
    vrs: dict  # name -> value reference
    n_variables: int
    outputs: tuple = ()  # value references of the Real outputs


def model_of_fmu(path, tmp_path_factory):
    md = read_model_description(str(path))
    unzipped = extract(str(path), unzipdir=str(tmp_path_factory.mktemp(md.coSimulation.modelIdentifier)))
    lib = load_library(Path(unzipped) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so")
    outputs = tuple(
        v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"
    )
    return Model(
        lib, md.guid, {v.name: v.valueReference for v in md.modelVariables}, len(md.modelVariables), outputs
    )


@pytest.fixture(scope="module")
def full_car(fmu_path, tmp_path_factory):
    return model_of_fmu(fmu_path.with_name("MRBDFullCar.fmu"), tmp_path_factory)


@pytest.fixture
def make_full_car(full_car):
    made = []

    def factory(tag="case", **kwargs):
        inst = Inst(full_car.lib, full_car.guid, tag, **kwargs)
        inst.battery_z, inst.front_current = (
            full_car.vrs["battery.z"],
            full_car.vrs["mount.frontLeft.current"],
        )
        made.append(inst)
        return inst

    yield factory
    for inst in made:
        inst.free()


def test_the_full_car_shares_the_value_references_the_cases_use(full_car):
    """The cases picked below address speed, current, mount, mre.*, solver.tolerance and vehicle.m_s
    by the half car's references; the full car declares them at the same ones."""
    shared = {n: r for n, r in EXPECTED_VRS.items() if r <= M_S}
    assert {n: full_car.vrs[n] for n in shared} == shared
    assert UNKNOWN_VR not in full_car.vrs.values()


def pick(params, *ids):
    """The cases of `params` with these ids (each must exist)."""
    by_id = {p.id: p for p in params}
    assert set(ids) <= set(by_id), set(ids) - set(by_id)
    return [by_id[i] for i in ids]


def said(text):
    """The last message logged since mark() contains `text`."""

    def check(i):
        assert text in i.logged()[-1][3], i.logged()

    return check


FULL_CAR_CASES = [
    *state_machine_cases(),
    *LIFECYCLE_CASES,
    *pick(
        BAD_INPUT_CASES,
        "GetReal-NULL-vr",
        "SetReal-NULL-value",
        "SetInteger-NULL-vr",
        "SetReal-nvr-0-NULL-arrays-ok",
        "SetReal-unknown-vr",
        "GetInteger-unknown-vr",
        "GetBoolean-unknown-vr",
        "speed-NaN",
        "speed-plus-Inf",
        "current-NaN-between-steps",
        "current-3A",
        "current-3A-between-steps",
        "current-negative-between-steps",
        "speed-minus-1",
        "nPad-0",
        "mount-not-an-item",
        "parameterSet-not-an-item",
        "tolerance-above-max",
        "SetReal-is-all-or-nothing",
        "ExitInitializationMode-with-zero-mass",
        "DoStep-h-0",
        "DoStep-h-negative",
        "DoStep-h-NaN",
        "DoStep-communication-point-ahead",
        "DoStep-past-stopTime",
        "DoStep-to-exactly-stopTime-ok",
        "SetupExperiment-stop-before-start",
    ),
    *[
        p
        for p in STATE_CASES
        # These read the half car's snapshot layout or name the half car; the full car's own follow.
        if p.id
        not in (
            "DeSerializeFMUstate-flipped-magic-byte",
            "DeSerializeFMUstate-random-bytes",
            "DeSerializeFMUstate-current-5A-resealed",
            "DeSerializeFMUstate-invalid-flag-resealed",
            "DeSerializeFMUstate-intact-bytes-ok",
        )
    ],
    *pick(DEBUG_CASES, "unknown-category", "known-categories-ok"),
    pytest.param(
        Case("stepped", deserialize_edited(lambda d: d), OK),
        id="DeSerializeFMUstate-intact-full-car-bytes-ok",
    ),
    # The message is the same for every model (fmu-src/src/error.rs); only the reason is checked.
    pytest.param(
        Case(
            "stepped",
            deserialize_edited(lambda d: flip(d, 0)),
            ERROR,
            DESER + "not a serialised ",
            post=said("of these FMUs (wrong magic bytes)"),
        ),
        id="DeSerializeFMUstate-flipped-magic-byte",
    ),
    pytest.param(
        Case(
            "stepped",
            deserialize_random_of_the_right_size,
            ERROR,
            DESER + "not a serialised ",
            post=said("of these FMUs (wrong magic bytes)"),
        ),
        id="DeSerializeFMUstate-random-bytes",
    ),
]


@pytest.mark.parametrize("case", FULL_CAR_CASES)
def test_full_car_abi_case(make_full_car, full_car, case):
    run_case(make_full_car, full_car.lib, full_car.guid, case, full_car.vrs["battery.z"])


def test_full_car_first_value_reference_past_the_table(make_full_car, full_car):
    past = full_car.n_variables
    assert past == 167 and max(full_car.vrs.values()) == past - 1
    case = Case(
        "instantiated",
        lambda i: i.set_real([past], [1.0]),
        ERROR,
        f"fmi2SetReal: unknown value reference {past}",
    )
    run_case(make_full_car, full_car.lib, full_car.guid, case, full_car.vrs["battery.z"])


@pytest.mark.parametrize("given", ["{00000000-0000-0000-0000-000000000000}", "half car"])
def test_full_car_wrong_guid_is_refused_naming_the_models(full_car, guid, given):
    """A wrong GUID (or the half car's given to the full car's binary file: the binary is one, so
    that GUID is accepted, and gives a half car) is answered with every model's GUID."""
    lib = full_car.lib
    name = unique_name("guid")
    before = len(MESSAGES)
    given_guid = guid if given == "half car" else given
    c = lib.fmi2Instantiate(
        name.encode(), CO_SIMULATION, given_guid.encode(), None, C.byref(fmi_logging.callbacks()), 0, 0
    )
    try:
        if given == "half car":
            assert c  # the same binary: MRBDHalfCar's GUID instantiates a half car
            assert lib.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == OK
            assert lib.fmi2EnterInitializationMode(c) == OK and lib.fmi2ExitInitializationMode(c) == OK
            assert lib.fmi2DoStep(c, 0.0, 0.01, 1) == OK
            out = doubles(7.0)
            # vr 28 is the half car's battery.z (a parameter of the full car's table would read otherwise).
            assert lib.fmi2GetReal(c, uints(BATTERY_Z), 1, out) == OK and math.isfinite(out[0])
        else:
            assert not c
            hits = [m for m in MESSAGES[before:] if m[0] == name and m[1] == ERROR]
            assert len(hits) == 1, MESSAGES[before:]
            assert hits[0][3].startswith(f"fmi2Instantiate: GUID {given} does not match this binary's ("), (
                hits
            )
            assert f"MRBDFullCar {full_car.guid}" in hits[0][3] and f"MRBDHalfCar {guid}" in hits[0][3], hits
    finally:
        if c:
            lib.fmi2FreeInstance(c)
    assert_fresh_instance_works(lib, full_car.guid, full_car.vrs["battery.z"])


@pytest.mark.parametrize("direction", ["half-car-state-into-full-car", "full-car-state-into-half-car"])
def test_a_state_of_the_other_car_is_refused(make, make_full_car, lib, guid, full_car, direction):
    half, full = make("half"), make_full_car("full")
    for i in (half, full):
        bring_to(i, "stepped")
    source, target = (half, full) if direction.startswith("half") else (full, half)
    data = serialized(source)
    target.mark()
    status, s = target.deserialize(data)
    assert status == ERROR and s.value is None
    assert_logged(target, DESER + "the state belongs to another FMU or build (GUID {")
    state_is_still_usable(target)


# -- 7. the pack alone and the body alone --------------------------------------
# MRBDPack4 and FullCarBody come from the same binary too, each with its own table. A
# representative subset about the ABI runs on each, from its own packaged FMU, with the variables
# of support.parts.ROLES: unknown value references and the first one past the table, out-of-range
# and non-finite values, the lifecycle's refusals, FMU states edited, taken after steps and set back,
# the states of the other models and a wrong GUID refused. (56 cases, 0.2 s measured.)


@pytest.fixture(scope="module")
def parts(fmu_path, tmp_path_factory):
    return {name: model_of_fmu(fmu_path.with_name(f"{name}.fmu"), tmp_path_factory) for name in PART_NAMES}


def part_factory(model, output, made):
    """Instances of `model` whose survivor reads `output` (a continuous state)."""

    def factory(tag="case", **kwargs):
        inst = Inst(model.lib, model.guid, tag, **kwargs)
        inst.battery_z = model.vrs[output]
        made.append(inst)
        return inst

    return factory


@pytest.fixture
def made():
    instances = []
    yield instances
    for inst in instances:
        inst.free()


@pytest.mark.parametrize("name", PART_NAMES)
def test_each_part_declares_what_the_cases_assume(parts, name):
    model, roles = parts[name], PART_ROLES[name]
    assert model.n_variables == roles["n_variables"] and max(model.vrs.values()) == model.n_variables - 1
    assert UNKNOWN_VR not in model.vrs.values()
    names = [roles[r] for r in ("output", "roll", "input")]
    names += [roles[r][0] for r in ("mass", "above_max", "below_min", "not_an_item")]
    assert set(names) <= set(model.vrs), set(names) - set(model.vrs)


def part_cases(name, vrs):
    """{id: Case} of the subset, with the part's own variables."""
    roles = PART_ROLES[name]
    past = roles["n_variables"]
    (mass_name, mass_default), inp = roles["mass"], vrs[roles["input"]]
    high, high_value, high_text = roles["above_max"]
    low, low_value, low_text = roles["below_min"]
    enum, item, items = roles["not_an_item"]
    mass = vrs[mass_name]

    def mass_is_default(i):
        status, (value,) = i.get_real([mass])
        assert status == OK and value == mass_default

    return {
        "SetReal-unknown-vr": Case(
            "instantiated",
            lambda i: i.set_real([UNKNOWN_VR], [1.0]),
            ERROR,
            f"fmi2SetReal: unknown value reference {UNKNOWN_VR}",
        ),
        "GetReal-first-vr-past-the-table": Case(
            "stepped",
            lambda i: i.get_real([i.battery_z, past])[0],
            ERROR,
            f"fmi2GetReal: unknown value reference {past}",
        ),
        "SetReal-first-vr-past-the-table": Case(
            "instantiated",
            lambda i: i.set_real([past], [1.0]),
            ERROR,
            f"fmi2SetReal: unknown value reference {past}",
        ),
        "GetInteger-unknown-vr": Case(
            "stepped",
            lambda i: i.get_integer([UNKNOWN_VR])[0],
            ERROR,
            f"fmi2GetInteger: unknown value reference {UNKNOWN_VR}",
        ),
        "input-NaN-between-steps": Case(
            "stepped",
            lambda i: i.set_real([inp], [NAN]),
            ERROR,
            f"fmi2SetReal: {roles['input']} = NaN is not a finite number",
        ),
        "input-between-steps-ok": Case("stepped", lambda i: i.set_real([inp], [0.001]), OK),
        "Real-above-max": Case(
            "instantiated",
            lambda i: i.set_real([vrs[high]], [high_value]),
            ERROR,
            "fmi2SetReal: " + high_text,
        ),
        "Integer-below-min": Case(
            "instantiated",
            lambda i: i.set_integer([vrs[low]], [low_value]),
            ERROR,
            "fmi2SetInteger: " + low_text,
        ),
        "enumeration-not-an-item": Case(
            "instantiated", lambda i: i.set_integer([vrs[enum]], [item]), ERROR, "fmi2SetInteger: " + items
        ),
        "tolerance-above-max": Case(
            "instantiated",
            lambda i: i.set_real([vrs["solver.tolerance"]], [1.0]),
            ERROR,
            "fmi2SetReal: solver.tolerance = 1 is outside its range [0.00000000000001, 0.001]",
        ),
        "SetReal-is-all-or-nothing": Case(
            "instantiated",
            lambda i: i.set_real([mass, vrs[high]], [123.0, high_value]),
            ERROR,
            "fmi2SetReal: " + high_text,
            post=mass_is_default,
        ),
        "fixed-parameter-after-init": Case(
            "stepped",
            lambda i: i.set_real([mass], [1.0]),
            ERROR,
            f"fmi2SetReal: {mass_name} is a fixed parameter and cannot be set after initialisation",
        ),
        "ExitInitializationMode-with-zero-mass": Case(
            "initializationMode",
            lambda i: i.exit(),
            ERROR,
            f"fmi2ExitInitializationMode: {mass_name} must be > 0 (got 0)",
            pre=lambda i: i.set_real([mass], [0.0]),
        ),
        "DoStep-before-init": Case(
            "instantiated", lambda i: i.step(0.1), ERROR, "fmi2DoStep: illegal call in state instantiated"
        ),
        "DoStep-h-0": Case(
            "stepped",
            lambda i: i.step(0.0),
            ERROR,
            "fmi2DoStep: communicationStepSize = 0 s must be finite and > 0",
        ),
        "DoStep-after-Terminate": Case(
            "terminated", lambda i: i.step(0.25), ERROR, "fmi2DoStep: illegal call in state terminated"
        ),
        "after-an-error-only-the-allowed-calls-work": Case(
            "error", lambda i: OK, OK, post=refuses_everything_but_the_allowed_of(inp)
        ),
        "SetFMUstate-recovers-from-an-error": Case(
            "instantiated",
            save_state_at_one_second_then_fail,
            ERROR,
            "fmi2DoStep: communicationStepSize = 0 s must be finite and > 0",
            post=restore_after_error,
        ),
        "DeSerializeFMUstate-flipped-magic-byte": Case(
            "stepped", deserialize_edited(lambda d: flip(d, 0)), ERROR, DESER + "not a serialised "
        ),
        "DeSerializeFMUstate-truncated": Case(
            "stepped", deserialize_truncated, ERROR, DESER, post=truncated_message
        ),
        "DeSerializeFMUstate-intact-bytes-ok": Case("stepped", deserialize_edited(lambda d: d), OK),
    }


def refuses_everything_but_the_allowed_of(inp):
    """refuses_everything_but_the_allowed with a part's own variables."""

    def check(i):
        i.mark()
        assert i.step(0.01) == ERROR
        assert_logged(i, "fmi2DoStep: illegal call in state error")
        assert i.set_real([inp], [0.0]) == ERROR
        assert_logged(i, "fmi2SetReal: illegal call in state error")
        assert i.get_real([i.battery_z])[0] == OK
        assert i.terminate() == OK and i.reset() == OK
        run_after_reset(i)

    return check


PART_CASE_IDS = tuple(part_cases("MRBDPack4", defaultdict(int)))


@pytest.mark.parametrize("which", PART_CASE_IDS)
@pytest.mark.parametrize("name", PART_NAMES)
def test_part_abi_case(parts, made, name, which):
    model = parts[name]
    case = part_cases(name, model.vrs)[which]
    output = PART_ROLES[name]["output"]
    run_case(part_factory(model, output, made), model.lib, model.guid, case, model.vrs[output])


def drive_part(i, name, vrs, t):
    """The pack's attachment points moved (support.parts.drive); the body runs on its default road."""
    if name == "MRBDPack4":
        inputs = drive(t)
        assert i.set_real([vrs[n] for n in inputs], list(inputs.values())) == OK


def outputs_of(i, model):
    status, values = i.get_real(sorted(model.outputs))
    assert status == OK
    return np.array(values)


def stepped_for_one_second(model, name, made, h):
    """An instance after 1 s of steps of h (the pack driven by support.parts.drive)."""
    i = part_factory(model, PART_ROLES[name]["output"], made)("round-trip")
    assert i.setup() == OK and i.enter() == OK and i.exit() == OK
    for k in range(round(1.0 / h)):
        drive_part(i, name, model.vrs, k * h)
        assert i.step(h, at=k * h) == OK
    status, (roll,) = i.get_real([model.vrs[PART_ROLES[name]["roll"]]])
    # Measured at 1 s: battery.phi -5.1e-3 rad (the pack driven), chassis.phi 0 (the same road on
    # both sides).
    assert status == OK and (abs(roll) > 5e-4 if name == "MRBDPack4" else roll == 0.0)
    return i


def next_steps(i, model, name, h, n=2):
    """The outputs after the next n steps from 1 s."""
    first = round(1.0 / h)
    for k in range(first, first + n):
        drive_part(i, name, model.vrs, k * h)
        assert i.step(h, at=k * h) == OK
    return outputs_of(i, model)


@pytest.mark.parametrize(
    "name,through",
    [
        ("MRBDPack4", "memory"),
        ("FullCarBody", "memory"),
        ("FullCarBody", "bytes"),
        ("MRBDPack4", "bytes"),
    ],
)
def test_a_part_takes_back_its_stepped_state(parts, made, name, through):
    """A state taken after 1 s of steps and set back (as it is, or through its bytes) gives the
    steps after it bit for bit."""
    model, h = parts[name], 0.05
    i = stepped_for_one_second(model, name, made, h)
    status, s = i.get_state()
    assert status == OK
    if through == "bytes":
        status, t = i.deserialize(i.serialize(s))
        assert status == OK and i.free_state(s) == OK
        s = t
    ahead = next_steps(i, model, name, h)
    assert i.lib.fmi2SetFMUstate(i.c, s) == OK
    again = next_steps(i, model, name, h)
    assert i.free_state(s) == OK
    assert np.any(ahead != 0.0)
    assert ahead.tobytes() == again.tobytes(), np.abs(ahead - again).max()
    assert_no_error_logged(i)


OTHER_MODEL_PAIRS = [
    ("MRBDPack4", "MRBDFullCar"),
    ("MRBDFullCar", "MRBDPack4"),
    ("FullCarBody", "MRBDFullCar"),
    ("MRBDFullCar", "FullCarBody"),
    ("MRBDPack4", "FullCarBody"),
    ("FullCarBody", "MRBDPack4"),
]


@pytest.mark.parametrize("source,target", OTHER_MODEL_PAIRS)
def test_a_state_of_another_model_is_refused(parts, full_car, made, source, target):
    models = {**parts, "MRBDFullCar": full_car}
    outputs = {**{n: r["output"] for n, r in PART_ROLES.items()}, "MRBDFullCar": "battery.z"}
    src, dst = (part_factory(models[n], outputs[n], made)(n) for n in (source, target))
    for i in (src, dst):
        bring_to(i, "stepped")
    dst.mark()
    status, s = dst.deserialize(serialized(src))
    assert status == ERROR and s.value is None
    assert_logged(dst, DESER + "the state belongs to another FMU or build (GUID {")
    state_is_still_usable(dst)


@pytest.mark.parametrize("name", PART_NAMES)
def test_a_wrong_guid_is_refused_naming_the_part(parts, name):
    model = parts[name]
    given = "{00000000-0000-0000-0000-000000000000}"
    inst_name = unique_name("guid")
    before = len(MESSAGES)
    c = model.lib.fmi2Instantiate(
        inst_name.encode(), CO_SIMULATION, given.encode(), None, C.byref(fmi_logging.callbacks()), 0, 0
    )
    assert not c
    hits = [m for m in MESSAGES[before:] if m[0] == inst_name and m[1] == ERROR]
    assert len(hits) == 1 and hits[0][3].startswith(f"fmi2Instantiate: GUID {given} does not match"), hits
    assert f"{name} {model.guid}" in hits[0][3], hits
    assert_fresh_instance_works(model.lib, model.guid, model.vrs[PART_ROLES[name]["output"]])


# -- 8. fmi2FreeInstance twice (last: the second call sees a dangling pointer) ----


def test_zz_free_instance_twice_does_not_crash(lib, guid):
    i = Inst(lib, guid, "free-twice")
    bring_to(i, "stepped")
    lib.fmi2FreeInstance(i.c)
    # The magic number was cleared before the memory was freed, so the second
    # call must recognise the pointer as no instance and do nothing. (The
    # pointer is dangling: this is the one case that touches freed memory.)
    lib.fmi2FreeInstance(i.c)
    i.freed = True
    assert_fresh_instance_works(lib, guid)
