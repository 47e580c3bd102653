"""Misuse of the FMI 3.0 C ABI (Model Exchange and Co-Simulation), case by
case, through ctypes (tests/fmi3_ctypes.py): every function that takes an
instance, called with valid arguments in every state of both interfaces;
then NULL pointers, NaN and infinity, wrong nValues and array sizes, unknown
value references, the time variable, wrong-type accessors, out-of-range
enumerations, fmi3DoStep's output flags and step sizes, and instantiation
with wrong arguments.

Each case checks the status, the message logged (an exact substring of
"<function>: <reason>", logged with the status returned), and that the
process survives: a fresh instance runs after it.

The expected answers come from the FMI 3.0 standard, not from the FMU's
tables (fmu-src/src/fmi3/state.rs): section 2.3 (common states: Instantiated,
Initialization Mode, Event Mode, Terminated, the super states FMU State
Setable and Initialized), 3.2 (Model Exchange: Continuous-Time Mode) and 4.2
(Co-Simulation: Step Mode; without eventModeUsed, Event Mode is never
entered, so fmi3EnterEventMode, fmi3EnterStepMode, fmi3UpdateDiscreteStates
and fmi3EvaluateDiscreteStates are never allowed). Readings:
- After fmi3Error the standard puts the instance in Terminated (2.3.1),
  whose values serve debugging only, and 2.2.3 lets it continue only by
  fmi3SetFMUState, fmi3Reset or fmi3FreeInstance. So in "error" every call
  Terminated allows that reads (getters, state vectors, FMU-state copies,
  structure queries) must work, and everything Terminated refuses must be
  refused; fmi3GetFMUState and the derivative functions there are left open
  (ROOM: OK, or fmi3Error with a message).
- fmi3Get{VariableType} in Instantiated ("get start values", 2.3.2's table,
  but not in its list of allowed calls) and fmi3GetNominalsOfContinuousStates
  in Instantiated (listed under Initialization Mode and Initialized only)
  are left open too.
  The open cells are pinned to the FMU's answer (OPEN_AND_TAKEN), so that a
  change of either is seen.
- Setters follow the variable: road.front.z is a continuous input (settable
  in Instantiated, Initialization Mode, Event Mode, Continuous-Time Mode and
  Step Mode), mount and mre.nPad are fixed parameters (settable only in
  Instantiated and Initialization Mode; later the refusal names the fixed
  parameter); the types without variables are called with no value
  references, so only the state decides (Float32 as a continuous type, the
  others as discrete ones, which Continuous-Time Mode does not take).
- The clock functions are called with no value references and left open
  (the standard's entries for them presuppose clocks); with any value
  reference they must fail in every state (test_clock_functions_refuse_any_reference).
"""

import ctypes as C
import math

import pytest
from fmpy import extract, read_model_description

import fmi3_ctypes as F
from fmi3_ctypes import (
    BATTERY_Z,
    CS,
    CURRENT,
    ERROR,
    FRONT_COMMAND,
    ME,
    MODES_FREQUENCY,
    MOUNT,
    N_PAD,
    OK,
    ROAD_FRONT_Z,
    SIZE,
    SPEED,
    STATE_NAMES,
    STATES,
    TIME,
    UNKNOWN_VR,
    D,
    Inst3,
    bring_to,
    doubles,
    uints,
)
from support.parts import CORNERS, PART_NAMES, drive
from support.parts import ROLES as PART_ROLES

ACCELERATION = 30  # an output with many dependencies (body.a of the table)
N_EVENT_INDICATORS = 2  # the tyres' contact indicators (test_event_indicators_in_every_state)


@pytest.fixture(scope="session")
def fmi3_fmu(fmu_path):
    path = fmu_path.parent / "fmi3" / "MRBDHalfCar.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `cargo run --release -p packaging`")
    return path


@pytest.fixture(scope="session")
def fmi3_md(fmi3_fmu):
    return read_model_description(str(fmi3_fmu))


@pytest.fixture(scope="session")
def lib3(fmi3_fmu, tmp_path_factory):
    return F.load(extract(str(fmi3_fmu), unzipdir=str(tmp_path_factory.mktemp("fmi3"))))


@pytest.fixture(scope="session")
def token(fmi3_fmu):
    return F.token_of(fmi3_fmu)


@pytest.fixture
def make(lib3, token):
    made = []

    def factory(interface=CS, **kwargs):
        inst = Inst3(lib3, token, interface, **kwargs)
        made.append(inst)
        return inst

    yield factory
    for inst in made:
        inst.free()


def assert_fresh_instance_works(lib3, token, battery_z=BATTERY_Z):
    """The process survived and the binary still works: a new instance steps."""
    inst = Inst3(lib3, token, CS)
    try:
        assert inst.enter() == OK and inst.exit() == OK
        assert inst.step(0.01) == OK
        status, (z,) = inst.get_float64([battery_z])
        assert status == OK and math.isfinite(z)
        assert [m for m in inst.logged() if m[1] >= ERROR] == []
    finally:
        inst.free()


def assert_logged(inst, message, status=ERROR):
    """`message` (an exact substring) was logged since mark() as "<function>: ...", with `status`."""
    logged = inst.logged()
    hits = [m for m in logged if message in m[3]]
    assert hits, f"expected a message containing {message!r}; logged: {[m[3] for m in logged]}"
    function = message.split(":", 1)[0]
    if function.startswith("fmi3"):
        assert hits[0][3].startswith(function + ": "), hits[0][3]
    assert hits[0][1] == status, f"logged with status {hits[0][1]}: {hits[0][3]}"
    assert hits[0][2] == "logStatusError" or status != ERROR, hits[0]


def assert_no_error_logged(inst):
    bad = [m[3] for m in inst.logged() if m[1] >= ERROR]
    assert bad == [], bad


# -- 1. the state machine -------------------------------------------------------

ME_ALL, CS_ALL = set(STATES[ME]), set(STATES[CS])
INS, N, E, CT, S, T, X = (
    "instantiated",
    "initializationMode",
    "eventMode",
    "continuousTimeMode",
    "stepMode",
    "terminated",
    "error",
)


def both(me, cs):
    return {ME: set(me), CS: set(cs)}


GETTERS = both({N, E, CT, T, X}, {N, S, T, X})
CONTINUOUS_SETTERS = both({INS, N, E, CT}, {INS, N, S})
DISCRETE_SETTERS = both({INS, N, E}, {INS, N, S})
ALL = both(ME_ALL, CS_ALL)
NEVER = both(set(), set())
FMU_STATE_COPIES = ALL
ROOM_IN_ERROR = both({X}, {X})

#: function: (allowed by the standard per interface, open cells per interface)
STANDARD = {
    "fmi3SetDebugLogging": (ALL, None),
    "fmi3FreeInstance": (ALL, None),
    "fmi3EnterInitializationMode": (both({INS}, {INS}), None),
    "fmi3ExitInitializationMode": (both({N}, {N}), None),
    "fmi3EnterEventMode": (both({CT}, set()), None),
    "fmi3Terminate": (both({E, CT}, {S}), None),
    "fmi3Reset": (ALL, None),
    "fmi3GetFloat64": (GETTERS, both({INS}, {INS})),
    "fmi3GetInt32": (GETTERS, both({INS}, {INS})),
    "fmi3GetInt64": (GETTERS, both({INS}, {INS})),
    "fmi3SetFloat64": (CONTINUOUS_SETTERS, None),
    "fmi3SetFloat32": (CONTINUOUS_SETTERS, None),
    "fmi3SetInt32": (both({INS, N}, {INS, N}), None),
    "fmi3SetInt64": (both({INS, N}, {INS, N}), None),
    "fmi3GetNumberOfVariableDependencies": (ALL, None),
    "fmi3GetVariableDependencies": (ALL, None),
    "fmi3GetFMUState": (both(ME_ALL - {X}, CS_ALL - {X}), ROOM_IN_ERROR),
    "fmi3SetFMUState": (FMU_STATE_COPIES, None),
    "fmi3FreeFMUState": (FMU_STATE_COPIES, None),
    "fmi3SerializedFMUStateSize": (FMU_STATE_COPIES, None),
    "fmi3SerializeFMUState": (FMU_STATE_COPIES, None),
    "fmi3DeserializeFMUState": (FMU_STATE_COPIES, None),
    "fmi3GetDirectionalDerivative": (both({N, E, CT, T}, {N, S, T}), ROOM_IN_ERROR),
    "fmi3GetAdjointDerivative": (both({N, E, CT, T}, {N, S, T}), ROOM_IN_ERROR),
    "fmi3EnterConfigurationMode": (NEVER, None),
    "fmi3ExitConfigurationMode": (NEVER, None),
    "fmi3EvaluateDiscreteStates": (both({E}, set()), None),
    "fmi3UpdateDiscreteStates": (both({E}, set()), None),
    "fmi3ActivateModelPartition": (NEVER, None),
    # Model Exchange
    "fmi3EnterContinuousTimeMode": (both({E}, set()), None),
    "fmi3CompletedIntegratorStep": (both({CT}, set()), None),
    "fmi3SetTime": (both({E, CT}, set()), None),
    "fmi3SetContinuousStates": (both({CT}, set()), None),
    "fmi3GetContinuousStateDerivatives": (both({N, E, CT, T, X}, set()), None),
    "fmi3GetEventIndicators": (both({N, E, CT, T, X}, set()), None),
    "fmi3GetContinuousStates": (both({N, E, CT, T, X}, set()), None),
    "fmi3GetNominalsOfContinuousStates": (both({N, E, CT, T, X}, set()), both({INS}, set())),
    "fmi3GetNumberOfEventIndicators": (both(ME_ALL, set()), None),
    "fmi3GetNumberOfContinuousStates": (both(ME_ALL, set()), None),
    # Co-Simulation
    "fmi3EnterStepMode": (NEVER, None),
    "fmi3GetOutputDerivatives": (both(set(), {S, T, X}), None),
    "fmi3DoStep": (both(set(), {S}), None),
}
NO_VARIABLE_TYPES = (
    "Float32",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "UInt32",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
)
for _t in NO_VARIABLE_TYPES:
    STANDARD[f"fmi3Get{_t}"] = (GETTERS, both({INS}, {INS}))
    if _t != "Float32":
        STANDARD[f"fmi3Set{_t}"] = (DISCRETE_SETTERS, None)
CLOCK_FUNCTIONS = (
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
)
for _f in CLOCK_FUNCTIONS:
    STANDARD[_f] = (NEVER, ALL)
ME_ONLY = {
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
}
CS_ONLY = {"fmi3EnterStepMode", "fmi3GetOutputDerivatives", "fmi3DoStep"}
NOT_INSTANCE = {
    "fmi3GetVersion",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
}
assert set(STANDARD) | NOT_INSTANCE == set(F.SIGNATURES), set(F.SIGNATURES) ^ (set(STANDARD) | NOT_INSTANCE)

#: Cells where the standard's answer is an error for another reason than the state.
FIXED = "is a fixed parameter and cannot be set after initialisation"
SPECIAL = {
    ("fmi3SetInt32", ME, E): f"fmi3SetInt32: mre.nPad {FIXED}",
    ("fmi3SetInt64", ME, E): f"fmi3SetInt64: mount {FIXED}",
    ("fmi3SetInt32", CS, S): f"fmi3SetInt32: mre.nPad {FIXED}",
    ("fmi3SetInt64", CS, S): f"fmi3SetInt64: mount {FIXED}",
    (
        "fmi3EnterConfigurationMode",
        ME,
        INS,
    ): "fmi3EnterConfigurationMode: this FMU has no structural parameters",
    (
        "fmi3EnterConfigurationMode",
        CS,
        INS,
    ): "fmi3EnterConfigurationMode: this FMU has no structural parameters",
}


def dependencies_of(inst, vr):
    n = SIZE(0)
    return inst.lib.fmi3GetNumberOfVariableDependencies(inst.c, vr, C.byref(n)), n.value


def get_dependencies(inst):
    # Known from <ModelStructure>: the acceleration output's knowns (its initial unknown's before
    # initialisation ends).
    n = inst.expected_dependencies
    arrays = [(C.c_size_t * n)(), (C.c_uint * n)(), (C.c_size_t * n)(), (C.c_int * n)()]
    return inst.lib.fmi3GetVariableDependencies(inst.c, ACCELERATION, *arrays, n)


def get_state_and_free(i):
    status, s = i.get_state()
    if status == OK:
        assert i.free_state(s) == OK
    return status


def free_a_copy(i):
    """Frees a copy of the saved state (deserialised while the instance could), not the saved state itself."""
    s = C.c_void_p(i.copy)
    status = i.free_state(s)
    if status == OK:
        i.copy = None
    return status


def deserialize_and_free(i):
    status, s = i.deserialize(i.blob)
    if status == OK:
        assert i.free_state(s) == OK
    return status


def serialize(i):
    # The size of the saved state (allowed wherever serialising is): it grows once the model is initialised.
    size = SIZE()
    assert i.lib.fmi3SerializedFMUStateSize(i.c, i.saved, C.byref(size)) == OK
    buf = C.create_string_buffer(size.value)
    return i.lib.fmi3SerializeFMUState(i.c, i.saved, buf, size.value)


def run_after_reset(i):
    """After fmi3Reset the instance is as new: it initialises and runs."""
    i.mark()
    i.time = 0.0
    assert i.enter() == OK and i.exit() == OK
    if i.interface == CS:
        assert i.step(0.01) == OK
    else:
        assert i.lib.fmi3EnterContinuousTimeMode(i.c) == OK
        i.euler(0.01, 2)
    assert_no_error_logged(i)


def derivative(function):
    def call(i):
        out = doubles(0.0)
        return getattr(i.lib, function)(
            i.c, uints(ACCELERATION), 1, uints(ROAD_FRONT_Z), 1, doubles(1.0), 1, out, 1
        )

    return call


def state_vector(function):
    def call(i):
        n = i.n_states
        return getattr(i.lib, function)(i.c, doubles(*[0.0] * n), n)

    return call


def set_states(i):
    n = i.n_states
    x = doubles(*[0.0] * n)  # any finite vector is a state vector
    return i.lib.fmi3SetContinuousStates(i.c, x, n)


def update_discrete_states(i):
    flags = (C.c_bool * 5)()
    t = D(-1.0)
    return i.lib.fmi3UpdateDiscreteStates(i.c, *[C.byref(flags, k) for k in range(5)], C.byref(t))


def completed_integrator_step(i):
    flags = (C.c_bool * 2)()
    return i.lib.fmi3CompletedIntegratorStep(i.c, True, C.byref(flags, 0), C.byref(flags, 1))


def output_derivatives(i):
    out = doubles(math.nan)
    return i.lib.fmi3GetOutputDerivatives(i.c, uints(BATTERY_Z), 1, (C.c_int * 1)(1), out, 1)


def no_variables(function):
    if function in ("fmi3GetBinary", "fmi3SetBinary"):
        return lambda i: getattr(i.lib, function)(i.c, None, 0, None, None, 0)
    if function in (
        "fmi3GetClock",
        "fmi3SetClock",
        "fmi3GetShiftDecimal",
        "fmi3SetIntervalDecimal",
        "fmi3SetShiftDecimal",
    ):
        return lambda i: getattr(i.lib, function)(i.c, None, 0, None)
    if function in (
        "fmi3GetIntervalDecimal",
        "fmi3GetShiftFraction",
        "fmi3SetIntervalFraction",
        "fmi3SetShiftFraction",
    ):
        return lambda i: getattr(i.lib, function)(i.c, None, 0, None, None)
    if function == "fmi3GetIntervalFraction":
        return lambda i: getattr(i.lib, function)(i.c, None, 0, None, None, None)
    return lambda i: getattr(i.lib, function)(i.c, None, 0, None, 0)


def get_typed(function, ctype, vrs, n):
    return lambda i: getattr(i.lib, function)(i.c, uints(*vrs), len(vrs), (ctype * n)(), n)


def set_typed(function, ctype, vrs, values):
    return lambda i: getattr(i.lib, function)(
        i.c, uints(*vrs), len(vrs), (ctype * len(values))(*values), len(values)
    )


def free_instance(i):
    i.free()
    return OK


VALID_CALLS = {
    "fmi3SetDebugLogging": lambda i: i.lib.fmi3SetDebugLogging(i.c, False, 0, None),
    "fmi3FreeInstance": free_instance,
    "fmi3EnterInitializationMode": lambda i: i.enter(),
    "fmi3ExitInitializationMode": lambda i: i.exit(),
    "fmi3EnterEventMode": lambda i: i.lib.fmi3EnterEventMode(i.c),
    "fmi3Terminate": lambda i: i.lib.fmi3Terminate(i.c),
    "fmi3Reset": lambda i: i.lib.fmi3Reset(i.c),
    # A scalar, an array of 6 and time: 8 values.
    "fmi3GetFloat64": get_typed("fmi3GetFloat64", C.c_double, [BATTERY_Z, MODES_FREQUENCY, TIME], 8),
    "fmi3GetInt32": get_typed("fmi3GetInt32", C.c_int32, [N_PAD], 1),
    "fmi3GetInt64": get_typed("fmi3GetInt64", C.c_int64, [MOUNT], 1),
    "fmi3SetFloat64": set_typed("fmi3SetFloat64", C.c_double, [ROAD_FRONT_Z], [0.001]),
    "fmi3SetInt32": set_typed("fmi3SetInt32", C.c_int32, [N_PAD], [2]),
    "fmi3SetInt64": set_typed("fmi3SetInt64", C.c_int64, [MOUNT], [2]),
    "fmi3GetNumberOfVariableDependencies": lambda i: dependencies_of(i, ACCELERATION)[0],
    "fmi3GetVariableDependencies": get_dependencies,
    "fmi3GetFMUState": get_state_and_free,
    "fmi3SetFMUState": lambda i: i.lib.fmi3SetFMUState(i.c, i.saved),
    "fmi3FreeFMUState": free_a_copy,
    "fmi3SerializedFMUStateSize": lambda i: i.lib.fmi3SerializedFMUStateSize(i.c, i.saved, C.byref(SIZE())),
    "fmi3SerializeFMUState": serialize,
    "fmi3DeserializeFMUState": deserialize_and_free,
    "fmi3GetDirectionalDerivative": derivative("fmi3GetDirectionalDerivative"),
    "fmi3GetAdjointDerivative": derivative("fmi3GetAdjointDerivative"),
    "fmi3EnterConfigurationMode": lambda i: i.lib.fmi3EnterConfigurationMode(i.c),
    "fmi3ExitConfigurationMode": lambda i: i.lib.fmi3ExitConfigurationMode(i.c),
    "fmi3EvaluateDiscreteStates": lambda i: i.lib.fmi3EvaluateDiscreteStates(i.c),
    "fmi3UpdateDiscreteStates": update_discrete_states,
    "fmi3ActivateModelPartition": lambda i: i.lib.fmi3ActivateModelPartition(i.c, 0, 0.0),
    "fmi3EnterContinuousTimeMode": lambda i: i.lib.fmi3EnterContinuousTimeMode(i.c),
    "fmi3CompletedIntegratorStep": completed_integrator_step,
    "fmi3SetTime": lambda i: i.lib.fmi3SetTime(i.c, i.time + 0.001),
    "fmi3SetContinuousStates": set_states,
    "fmi3GetContinuousStateDerivatives": state_vector("fmi3GetContinuousStateDerivatives"),
    "fmi3GetEventIndicators": lambda i: i.lib.fmi3GetEventIndicators(
        i.c, doubles(*[0.0] * N_EVENT_INDICATORS), N_EVENT_INDICATORS
    ),
    "fmi3GetContinuousStates": state_vector("fmi3GetContinuousStates"),
    "fmi3GetNominalsOfContinuousStates": state_vector("fmi3GetNominalsOfContinuousStates"),
    "fmi3GetNumberOfEventIndicators": lambda i: i.lib.fmi3GetNumberOfEventIndicators(i.c, C.byref(SIZE())),
    "fmi3GetNumberOfContinuousStates": lambda i: i.lib.fmi3GetNumberOfContinuousStates(i.c, C.byref(SIZE())),
    "fmi3EnterStepMode": lambda i: i.lib.fmi3EnterStepMode(i.c),
    "fmi3GetOutputDerivatives": output_derivatives,
    "fmi3DoStep": lambda i: i.step(0.01),
}
for _f in STANDARD:
    VALID_CALLS.setdefault(_f, no_variables(_f))


@pytest.fixture(scope="module")
def fixtures_of(lib3, token, fmi3_md):
    return structure_of(lib3, token, fmi3_md, ACCELERATION)


def structure_of(lib3, token, md, acceleration):
    """Per interface: a serialised state, the number of states, the acceleration output's dependency
    counts."""
    structure = {}
    for interface in (ME, CS):
        inst = Inst3(lib3, token, interface)
        status, s = inst.get_state()
        assert status == OK
        blob = inst.serialize(s)
        assert inst.free_state(s) == OK
        inst.free()
        structure[interface] = blob
    outputs = {u.variable.valueReference: len(u.dependencies) for u in md.outputs}
    initial = {u.variable.valueReference: len(u.dependencies) for u in md.initialUnknowns}
    return structure, len(md.derivatives), outputs[acceleration], initial[acceleration]


def prepare(inst, fixtures):
    blobs, n_states, after, before = fixtures
    inst.blob = blobs[inst.interface]
    inst.n_states = n_states
    inst.expected_dependencies = before
    inst.copy = None


def matrix():
    for interface in (ME, CS):
        for function, (allowed, room) in STANDARD.items():
            for state in STATES[interface]:
                foreign = function in (CS_ONLY if interface == ME else ME_ONLY)
                if foreign:
                    verdict = "illegal"
                elif (function, interface, state) in SPECIAL:
                    verdict = "special"
                elif room and state in room[interface]:
                    verdict = "open"
                elif state in allowed[interface]:
                    verdict = "allowed"
                else:
                    verdict = "illegal"
                yield pytest.param(
                    interface, function, state, verdict, id=f"{interface}-{function}-in-{state}-{verdict}"
                )


MATRIX = list(matrix())
#: The open cells (see the module's doc) are pinned to the FMU's choice, so that a change is seen: these
#: functions work there (a clock call without references does nothing; the nominals are known from
#: instantiation), the others (getters in Instantiated, fmi3GetFMUState and the derivatives after an
#: error) are refused.
OPEN_AND_TAKEN = set(CLOCK_FUNCTIONS) | {"fmi3GetNominalsOfContinuousStates"}


@pytest.mark.parametrize("interface,function,state,verdict", MATRIX)
def test_state_machine(make, lib3, token, fixtures_of, interface, function, state, verdict):
    check_cell(make, lib3, token, fixtures_of, VALID_CALLS, BATTERY_Z, interface, function, state, verdict)


def check_cell(make, lib3, token, fixtures_of, calls, battery_z, interface, function, state, verdict):
    """One cell of the matrix: `function` called validly (calls[function]) in `state`."""
    inst = make(interface)
    prepare(inst, fixtures_of)
    bring_to(inst, state)
    if state in (INS, N):
        inst.expected_dependencies = fixtures_of[3]
    else:
        inst.expected_dependencies = fixtures_of[2]
    if function == "fmi3FreeFMUState":
        status, inst.copy = inst.deserialize(inst.blob)
        inst.copy = inst.copy.value
        assert status == OK or state == X
    inst.mark()
    status = calls[function](inst)
    logged = [m[3] for m in inst.logged()]
    if verdict == "allowed":
        assert status == OK, f"returned {status}, expected OK; logged: {logged}"
        assert_no_error_logged(inst)
    elif verdict == "special":
        assert status == ERROR, f"returned {status}; logged: {logged}"
        assert_logged(inst, SPECIAL[(function, interface, state)])
    elif verdict == "illegal":
        assert status == ERROR, f"returned {status}, expected fmi3Error; logged: {logged}"
        foreign = function in (CS_ONLY if interface == ME else ME_ONLY)
        if foreign:
            other = "Co-Simulation" if interface == ME else "Model Exchange"
            assert_logged(inst, f"{function}: a {other} function, but the instance was instantiated for")
        elif function in ("fmi3ExitConfigurationMode", "fmi3ActivateModelPartition"):
            assert_logged(inst, f"{function}: ")
        else:
            assert_logged(inst, f"{function}: illegal call in state {STATE_NAMES[state]}")
    elif function in OPEN_AND_TAKEN:
        assert status == OK, f"returned {status}; logged: {logged}"
        assert_no_error_logged(inst)
    else:
        assert status == ERROR, f"returned {status}; logged: {logged}"
        assert_logged(inst, f"{function}: illegal call in state {STATE_NAMES[state]}")
    if function == "fmi3Reset" and status == OK:
        run_after_reset(inst)
    if inst.copy:
        assert inst.free_state(C.c_void_p(inst.copy)) in (OK, ERROR)
    assert_fresh_instance_works(lib3, token, battery_z)


# -- 2. bad input -----------------------------------------------------------------

NAN, INF = math.nan, math.inf


class Case:
    def __init__(self, interface, state, call, status, message=None, post=None, stop=10.0):
        self.interface, self.state, self.call, self.status = interface, state, call, status
        self.message, self.post, self.stop = message, post, stop


def case(id_, *args, **kwargs):
    return pytest.param(Case(*args, **kwargs), id=id_)


def run_case(make, lib3, token, fixtures, c):
    inst = make(c.interface)
    prepare(inst, fixtures)
    if c.stop != 10.0:
        inst.enter = lambda start=0.0, stop=c.stop: inst.lib.fmi3EnterInitializationMode(
            inst.c, False, 0.0, start, True, stop
        )
    bring_to(inst, c.state)
    inst.mark()
    status = c.call(inst)
    logged = [m[3] for m in inst.logged()]
    assert status == c.status, f"returned {status}, expected {c.status}; logged: {logged}"
    if c.message is None:
        assert_no_error_logged(inst)
    else:
        assert_logged(inst, c.message, c.status)
    if c.post:
        c.post(inst)
    assert_fresh_instance_works(lib3, token)


def call(function, *args):
    """fmi3<function>(instance, *args), an argument given as a function of the instance evaluated at call
    time."""
    return lambda i: getattr(i.lib, function)(i.c, *[a(i) if callable(a) else a for a in args])


def get(function, ctype, vrs, n, nvr=None, values=True):
    vr = uints(*vrs) if vrs is not None else None
    return lambda i: getattr(i.lib, function)(
        i.c, vr, len(vrs or [0, 0]) if nvr is None else nvr, (ctype * max(n, 1))() if values else None, n
    )


def put(function, ctype, vrs, values, n=None, nvr=None):
    vr = uints(*vrs) if vrs is not None else None
    vals = (ctype * len(values))(*values) if values is not None else None
    count = len(values or [0, 0]) if n is None else n
    return lambda i: getattr(i.lib, function)(
        i.c, vr, len(vrs or [0, 0]) if nvr is None else nvr, vals, count
    )


def value_is(vr, expected):
    def check(i):
        status, (v,) = i.get_float64([vr])
        assert status == OK and v == expected, (status, v)

    return check


def finite_derivatives(i):
    nx = i.nx()
    dx = doubles(*[math.nan] * nx)
    assert i.lib.fmi3GetContinuousStateDerivatives(i.c, dx, nx) == OK, [m[3] for m in i.logged()]
    assert all(math.isfinite(v) for v in dx), list(dx)


def step_with(h=0.01, at=None, null=None):
    """fmi3DoStep with one output pointer NULL (0-3: eventHandlingNeeded, terminateSimulation, earlyReturn,
    lastSuccessfulTime)."""

    def run(i):
        flags, last = (C.c_bool * 3)(True, True, True), D(-1.0)
        pointers = [C.byref(flags, 0), C.byref(flags, 1), C.byref(flags, 2), C.byref(last)]
        if null is not None:
            pointers[null] = None
        status = i.lib.fmi3DoStep(i.c, i.time if at is None else at, h, True, *pointers)
        i.flags, i.last = list(flags), last.value
        return status

    return run


def step_outputs_are(flags, last):
    def check(i):
        assert (i.flags, i.last) == (flags, last)

    return check


def directional(
    function,
    unknowns=(ACCELERATION,),
    knowns=(ROAD_FRONT_Z,),
    seed=(1.0,),
    n_seed=None,
    n_out=None,
    null_seed=False,
    null_out=False,
):
    def run(i):
        n_s = len(seed) if n_seed is None else n_seed
        n_o = (
            (len(unknowns) if function == "fmi3GetDirectionalDerivative" else len(knowns))
            if n_out is None
            else n_out
        )
        return getattr(i.lib, function)(
            i.c,
            uints(*unknowns),
            len(unknowns),
            uints(*knowns),
            len(knowns),
            None if null_seed else doubles(*seed),
            n_s,
            None if null_out else doubles(*[0.0] * max(n_o, 1)),
            n_o,
        )

    return run


def with_states(edit, n_delta=0, null=False):
    def run(i):
        n = i.n_states
        x = doubles(*[0.0] * n)
        assert i.lib.fmi3GetContinuousStates(i.c, x, n) == OK
        values = edit(list(x))
        return i.lib.fmi3SetContinuousStates(i.c, None if null else doubles(*values), n + n_delta)

    return run


def states_unchanged(i):
    n = i.n_states
    x = doubles(*[0.0] * n)
    assert i.lib.fmi3GetContinuousStates(i.c, x, n) == OK
    assert all(math.isfinite(v) for v in x)


def state_of_the_other_interface(lib3, token):
    def run(i):
        other = Inst3(lib3, token, CS if i.interface == ME else ME)
        try:
            status, s = other.get_state()
            assert status == OK
            result = i.lib.fmi3SetFMUState(i.c, s)
            assert other.free_state(s) == OK
            return result
        finally:
            other.free()

    return run


def serialize_into(delta):
    def run(i):
        size = SIZE()
        assert i.lib.fmi3SerializedFMUStateSize(i.c, i.saved, C.byref(size)) == OK
        buf = C.create_string_buffer(size.value + 8)
        return i.lib.fmi3SerializeFMUState(i.c, i.saved, buf, size.value + delta)

    return run


def categories(*names):
    return (C.c_char_p * len(names))(*[None if n is None else n.encode() for n in names])


UNKNOWN = f"value reference {UNKNOWN_VR} is not a variable of MRBDHalfCar (FMI 3.0)"
TIME_SET = "time is the independent variable: set it with fmi3SetTime (Model Exchange)"
F64, I32, I64 = C.c_double, C.c_int32, C.c_int64

BAD_INPUT_CASES = [
    # NULL arrays with announced lengths; none needed when nothing is announced
    case(
        "GetFloat64-NULL-vr",
        CS,
        S,
        get("fmi3GetFloat64", F64, None, 2, nvr=2),
        ERROR,
        "fmi3GetFloat64: valueReferences is NULL but 2 values were announced",
    ),
    case(
        "GetFloat64-NULL-values",
        CS,
        S,
        get("fmi3GetFloat64", F64, [BATTERY_Z, SPEED], 2, values=False),
        ERROR,
        "fmi3GetFloat64: values is NULL but 2 values were announced",
    ),
    case(
        "SetFloat64-NULL-vr",
        CS,
        INS,
        put("fmi3SetFloat64", F64, None, [1.0, 1.0], nvr=2),
        ERROR,
        "fmi3SetFloat64: valueReferences is NULL but 2 values were announced",
    ),
    case(
        "SetFloat64-NULL-values",
        CS,
        INS,
        put("fmi3SetFloat64", F64, [SPEED, CURRENT], None, n=2),
        ERROR,
        "fmi3SetFloat64: values is NULL but 2 values were announced",
    ),
    case(
        "GetInt32-NULL-values",
        ME,
        E,
        get("fmi3GetInt32", I32, [N_PAD], 1, values=False),
        ERROR,
        "fmi3GetInt32: values is NULL but 1 values were announced",
    ),
    case(
        "GetInt64-NULL-vr",
        ME,
        CT,
        get("fmi3GetInt64", I64, None, 1, nvr=1),
        ERROR,
        "fmi3GetInt64: valueReferences is NULL but 1 values were announced",
    ),
    case(
        "SetInt32-NULL-values",
        CS,
        INS,
        put("fmi3SetInt32", I32, [N_PAD], None, n=1),
        ERROR,
        "fmi3SetInt32: values is NULL but 1 values were announced",
    ),
    case(
        "SetInt64-NULL-vr",
        ME,
        INS,
        put("fmi3SetInt64", I64, None, [1], nvr=1),
        ERROR,
        "fmi3SetInt64: valueReferences is NULL but 1 values were announced",
    ),
    case("GetFloat64-nothing-NULL-ok", CS, S, call("fmi3GetFloat64", None, 0, None, 0), OK),
    case("SetFloat64-nothing-NULL-ok", ME, CT, call("fmi3SetFloat64", None, 0, None, 0), OK),
    # nValues and array sizes
    case(
        "GetFloat64-array-nValues-short",
        CS,
        S,
        get("fmi3GetFloat64", F64, [MODES_FREQUENCY], 1),
        ERROR,
        "fmi3GetFloat64: nValues = 1, but the 1 value references hold 6 values",
    ),
    case(
        "GetFloat64-array-nValues-long",
        ME,
        E,
        get("fmi3GetFloat64", F64, [MODES_FREQUENCY], 7),
        ERROR,
        "fmi3GetFloat64: nValues = 7, but the 1 value references hold 6 values",
    ),
    case(
        "GetFloat64-scalars-nValues-mismatch",
        CS,
        S,
        get("fmi3GetFloat64", F64, [BATTERY_Z, SPEED], 3),
        ERROR,
        "fmi3GetFloat64: nValues = 3, but the 2 value references hold 2 values",
    ),
    case(
        "GetFloat64-array-and-scalar-ok",
        CS,
        S,
        get("fmi3GetFloat64", F64, [MODES_FREQUENCY, BATTERY_Z], 7),
        OK,
    ),
    case(
        "SetFloat64-nValues-mismatch",
        CS,
        S,
        put("fmi3SetFloat64", F64, [ROAD_FRONT_Z], [0.1, 0.2]),
        ERROR,
        "fmi3SetFloat64: nValues = 2, but the 1 value references hold 1 values",
        post=value_is(ROAD_FRONT_Z, 0.0),
    ),
    case(
        "SetInt64-nValues-zero",
        CS,
        INS,
        put("fmi3SetInt64", I64, [MOUNT], [1], n=0),
        ERROR,
        "fmi3SetInt64: nValues = 0, but the 1 value references hold 1 values",
    ),
    case(
        "GetInt32-nValues-mismatch",
        ME,
        E,
        get("fmi3GetInt32", I32, [N_PAD], 2),
        ERROR,
        "fmi3GetInt32: nValues = 2, but the 1 value references hold 1 values",
    ),
    # unknown references: past the table, an array's inner element
    case(
        "GetFloat64-unknown-vr",
        CS,
        S,
        get("fmi3GetFloat64", F64, [UNKNOWN_VR], 1),
        ERROR,
        f"fmi3GetFloat64: {UNKNOWN}",
    ),
    case(
        "SetFloat64-unknown-vr",
        ME,
        CT,
        put("fmi3SetFloat64", F64, [UNKNOWN_VR], [1.0]),
        ERROR,
        f"fmi3SetFloat64: {UNKNOWN}",
    ),
    case(
        "GetInt64-unknown-vr",
        CS,
        N,
        get("fmi3GetInt64", I64, [UNKNOWN_VR], 1),
        ERROR,
        f"fmi3GetInt64: {UNKNOWN}",
    ),
    case(
        "SetInt32-unknown-vr",
        CS,
        INS,
        put("fmi3SetInt32", I32, [UNKNOWN_VR], [1]),
        ERROR,
        f"fmi3SetInt32: {UNKNOWN}",
    ),
    case(
        "GetFloat64-array-inner-element",
        CS,
        S,
        get("fmi3GetFloat64", F64, [MODES_FREQUENCY + 1], 1),
        ERROR,
        f"fmi3GetFloat64: value reference {MODES_FREQUENCY + 1} is not a variable of MRBDHalfCar (FMI 3.0)",
    ),
    case(
        "GetFloat64-vr-2^32-1",
        ME,
        E,
        get("fmi3GetFloat64", F64, [2**32 - 1], 1),
        ERROR,
        f"fmi3GetFloat64: value reference {2**32 - 1} is not a variable",
    ),
    case(
        "GetFloat32-a-Float64-vr",
        CS,
        S,
        get("fmi3GetFloat32", C.c_float, [BATTERY_Z], 1),
        ERROR,
        "fmi3GetFloat32: value reference 28 (battery.z) is of type Float64, not Float32",
    ),
    # time
    case(
        "SetFloat64-time-CS",
        CS,
        S,
        put("fmi3SetFloat64", F64, [TIME], [2.0]),
        ERROR,
        f"fmi3SetFloat64: {TIME_SET}",
    ),
    case(
        "SetFloat64-time-ME",
        ME,
        CT,
        put("fmi3SetFloat64", F64, [TIME], [2.0]),
        ERROR,
        f"fmi3SetFloat64: {TIME_SET}",
    ),
    case(
        "SetFloat64-time-in-Instantiated",
        CS,
        INS,
        put("fmi3SetFloat64", F64, [TIME], [0.0]),
        ERROR,
        f"fmi3SetFloat64: {TIME_SET}",
    ),
    case("GetFloat64-time-is-the-step-time", CS, S, lambda i: OK, OK, post=value_is(TIME, 1.0)),
    case("GetFloat64-time-is-SetTime", ME, CT, lambda i: OK, OK, post=lambda i: value_is(TIME, i.time)(i)),
    case(
        "GetInt64-on-time",
        CS,
        S,
        get("fmi3GetInt64", I64, [TIME], 1),
        ERROR,
        "fmi3GetInt64: value reference 1000000 (time) is of type Float64, not Int64",
    ),
    case(
        "directional-time-as-known",
        ME,
        CT,
        directional("fmi3GetDirectionalDerivative", knowns=(TIME,)),
        ERROR,
        "fmi3GetDirectionalDerivative: time cannot be among the knowns",
    ),
    # wrong-type accessors
    case(
        "GetFloat64-on-an-enumeration",
        CS,
        S,
        get("fmi3GetFloat64", F64, [MOUNT], 1),
        ERROR,
        "fmi3GetFloat64: value reference 2 (mount) is of type Int64, not Float64",
    ),
    case(
        "GetInt32-on-an-enumeration",
        CS,
        S,
        get("fmi3GetInt32", I32, [MOUNT], 1),
        ERROR,
        "fmi3GetInt32: value reference 2 (mount) is of type Int64, not Int32",
    ),
    case(
        "GetInt64-on-an-Int32",
        ME,
        E,
        get("fmi3GetInt64", I64, [N_PAD], 1),
        ERROR,
        "fmi3GetInt64: value reference 4 (mre.nPad) is of type Int32, not Int64",
    ),
    case(
        "SetFloat64-on-an-enumeration",
        CS,
        INS,
        put("fmi3SetFloat64", F64, [MOUNT], [1.0]),
        ERROR,
        "fmi3SetFloat64: value reference 2 (mount) is of type Int64, not Float64",
    ),
    case(
        "SetInt32-on-a-Float64",
        CS,
        INS,
        put("fmi3SetInt32", I32, [SPEED], [1]),
        ERROR,
        "fmi3SetInt32: value reference 0 (speed) is of type Float64, not Int32",
    ),
    case(
        "GetBoolean-on-a-Float64",
        ME,
        CT,
        get("fmi3GetBoolean", C.c_bool, [SPEED], 1),
        ERROR,
        "fmi3GetBoolean: value reference 0 (speed) is of type Float64, not Boolean",
    ),
    case(
        "SetString-on-an-enumeration",
        CS,
        INS,
        put("fmi3SetString", C.c_char_p, [MOUNT], [b"mre"]),
        ERROR,
        "fmi3SetString: value reference 2 (mount) is of type Int64, not String",
    ),
    case(
        "GetUInt64-on-an-enumeration",
        CS,
        S,
        get("fmi3GetUInt64", C.c_uint64, [MOUNT], 1),
        ERROR,
        "fmi3GetUInt64: value reference 2 (mount) is of type Int64, not UInt64",
    ),
    case(
        "GetBinary-on-a-Float64",
        CS,
        S,
        call("fmi3GetBinary", uints(SPEED), 1, None, None, 1),
        ERROR,
        "fmi3GetBinary: value reference 0 (speed) is of type Float64, not Binary",
    ),
    # enumerations and ranges
    case(
        "SetInt64-enumeration-beyond-Int32",
        CS,
        INS,
        put("fmi3SetInt64", I64, [MOUNT], [1 << 40]),
        ERROR,
        f"fmi3SetInt64: mount = {1 << 40} is not a value of its enumeration",
    ),
    case(
        "SetInt64-enumeration-minimum",
        ME,
        INS,
        put("fmi3SetInt64", I64, [MOUNT], [-(1 << 63)]),
        ERROR,
        f"fmi3SetInt64: mount = {-(1 << 63)} is not a value of its enumeration",
    ),
    case(
        "SetInt64-not-an-item",
        CS,
        INS,
        put("fmi3SetInt64", I64, [MOUNT], [3]),
        ERROR,
        "fmi3SetInt64: mount = 3 is not one of 1 (bolted), 2 (mre)",
    ),
    case("SetInt64-an-item-ok", CS, INS, put("fmi3SetInt64", I64, [MOUNT], [1]), OK),
    case(
        "SetInt32-below-min",
        CS,
        N,
        put("fmi3SetInt32", I32, [N_PAD], [0]),
        ERROR,
        "fmi3SetInt32: mre.nPad = 0 is outside its range [1, ..]",
    ),
    case(
        "SetFloat64-above-max",
        CS,
        S,
        put("fmi3SetFloat64", F64, [CURRENT], [3.0]),
        ERROR,
        "fmi3SetFloat64: current = 3 A is outside its range [0, 2] A",
    ),
    case(
        "SetFloat64-all-or-nothing",
        CS,
        S,
        put("fmi3SetFloat64", F64, [ROAD_FRONT_Z, CURRENT], [0.25, 3.0]),
        ERROR,
        "fmi3SetFloat64: current = 3 A is outside its range [0, 2] A",
        post=value_is(ROAD_FRONT_Z, 0.0),
    ),
    case(
        "SetFloat64-output",
        ME,
        E,
        put("fmi3SetFloat64", F64, [BATTERY_Z], [0.0]),
        ERROR,
        "fmi3SetFloat64: battery.z is an output and cannot be set",
    ),
    case(
        "SetFloat64-calculated-array",
        CS,
        INS,
        put("fmi3SetFloat64", F64, [MODES_FREQUENCY], [1.0] * 6),
        ERROR,
        "fmi3SetFloat64: modes.frequency[1] is calculated and cannot be set",
    ),
    case(
        "SetFloat64-fixed-after-init",
        ME,
        E,
        put("fmi3SetFloat64", F64, [SPEED], [10.0]),
        ERROR,
        f"fmi3SetFloat64: speed {FIXED}",
    ),
    # NaN and infinity
    case(
        "SetFloat64-NaN",
        CS,
        INS,
        put("fmi3SetFloat64", F64, [SPEED], [NAN]),
        ERROR,
        "fmi3SetFloat64: speed = NaN is not a finite number",
    ),
    case(
        "SetFloat64-inf-input",
        ME,
        CT,
        put("fmi3SetFloat64", F64, [ROAD_FRONT_Z], [INF]),
        ERROR,
        "fmi3SetFloat64: road.front.z = inf is not a finite number",
        post=value_is(ROAD_FRONT_Z, 0.0),
    ),
    case(
        "SetFloat64-minus-inf-tunable",
        CS,
        S,
        put("fmi3SetFloat64", F64, [CURRENT], [-INF]),
        ERROR,
        "fmi3SetFloat64: current = -inf is not a finite number",
    ),
    case(
        "EnterInitializationMode-start-NaN",
        CS,
        INS,
        call("fmi3EnterInitializationMode", False, 0.0, NAN, True, 1.0),
        ERROR,
        "fmi3EnterInitializationMode: startTime = NaN is not finite",
    ),
    case(
        "EnterInitializationMode-stop-before-start",
        ME,
        INS,
        call("fmi3EnterInitializationMode", False, 0.0, 2.0, True, 1.0),
        ERROR,
        "fmi3EnterInitializationMode: stopTime = 1 must be finite and >= startTime = 2",
    ),
    case(
        "EnterInitializationMode-undefined-NaN-stop-ok",
        CS,
        INS,
        call("fmi3EnterInitializationMode", False, NAN, 0.0, False, NAN),
        OK,
    ),
    case("SetTime-NaN", ME, CT, call("fmi3SetTime", NAN), ERROR, "fmi3SetTime: time = NaN s is not finite"),
    # Model Exchange evaluates past the stop time (10 s), where a variable-step host overshoots.
    case("SetTime-twice-stopTime-ok", ME, CT, call("fmi3SetTime", 20.0), OK, post=finite_derivatives),
    case(
        "SetContinuousStates-NaN",
        ME,
        CT,
        with_states(lambda x: [NAN] + x[1:]),
        ERROR,
        "is not finite; the states are unchanged",
        post=states_unchanged,
    ),
    case(
        "directional-seed-inf",
        CS,
        S,
        directional("fmi3GetDirectionalDerivative", seed=(INF,)),
        ERROR,
        "fmi3GetDirectionalDerivative: the seed for road.front.z = inf is not finite",
    ),
    # fmi3DoStep
    case(
        "DoStep-ok-and-its-outputs",
        CS,
        S,
        step_with(0.25),
        OK,
        post=step_outputs_are([False, False, False], 1.25),
    ),
    case(
        "DoStep-NULL-eventHandlingNeeded",
        CS,
        S,
        step_with(null=0),
        ERROR,
        "fmi3DoStep: eventHandlingNeeded is NULL",
    ),
    case(
        "DoStep-NULL-terminateSimulation",
        CS,
        S,
        step_with(null=1),
        ERROR,
        "fmi3DoStep: terminateSimulation is NULL",
    ),
    case("DoStep-NULL-earlyReturn", CS, S, step_with(null=2), ERROR, "fmi3DoStep: earlyReturn is NULL"),
    case(
        "DoStep-NULL-lastSuccessfulTime",
        CS,
        S,
        step_with(null=3),
        ERROR,
        "fmi3DoStep: lastSuccessfulTime is NULL",
    ),
    case(
        "DoStep-h-0",
        CS,
        S,
        step_with(0.0),
        ERROR,
        "fmi3DoStep: communicationStepSize = 0 s must be finite and > 0",
        post=step_outputs_are([False, False, False], 1.0),
    ),
    case(
        "DoStep-h-negative",
        CS,
        S,
        step_with(-0.01),
        ERROR,
        "fmi3DoStep: communicationStepSize = -0.01 s must be finite and > 0",
    ),
    case(
        "DoStep-h-NaN",
        CS,
        S,
        step_with(NAN),
        ERROR,
        "fmi3DoStep: communicationStepSize = NaN s must be finite and > 0",
    ),
    case(
        "DoStep-h-inf",
        CS,
        S,
        step_with(INF),
        ERROR,
        "fmi3DoStep: communicationStepSize = inf s must be finite and > 0",
    ),
    case(
        "DoStep-communication-point-behind",
        CS,
        S,
        step_with(0.01, at=0.75),
        ERROR,
        "fmi3DoStep: currentCommunicationPoint = 0.75 s does not match the instance's time 1 s",
    ),
    case(
        "DoStep-communication-point-NaN",
        CS,
        S,
        step_with(0.01, at=NAN),
        ERROR,
        "fmi3DoStep: currentCommunicationPoint = NaN s does not match the instance's time 1 s",
    ),
    case(
        "DoStep-past-stopTime",
        CS,
        S,
        step_with(0.5),
        ERROR,
        "fmi3DoStep: a step to t = 1.5 s goes past stopTime = 1.25 s",
        stop=1.25,
    ),
    case("DoStep-to-exactly-stopTime-ok", CS, S, step_with(0.25), OK, stop=1.25),
    # derivatives
    case(
        "directional-NULL-seed",
        CS,
        S,
        directional("fmi3GetDirectionalDerivative", null_seed=True),
        ERROR,
        "fmi3GetDirectionalDerivative: seed is NULL but 1 values were announced",
    ),
    case(
        "adjoint-NULL-sensitivity",
        ME,
        CT,
        directional("fmi3GetAdjointDerivative", null_out=True),
        ERROR,
        "fmi3GetAdjointDerivative: sensitivity is NULL but 1 values were announced",
    ),
    case(
        "directional-nSeed-wrong",
        CS,
        S,
        directional("fmi3GetDirectionalDerivative", seed=(1.0, 1.0)),
        ERROR,
        "fmi3GetDirectionalDerivative: nSeed = 2 and nSensitivity = 1, but the references hold 1 and 1 "
        "values",
    ),
    case(
        "adjoint-array-unknown-needs-6-seeds",
        ME,
        E,
        directional("fmi3GetAdjointDerivative", unknowns=(MODES_FREQUENCY,), seed=(1.0,)),
        ERROR,
        "fmi3GetAdjointDerivative: nSeed = 1 and nSensitivity = 1, but the references hold 6 and 1 values",
    ),
    case(
        "directional-unknown-vr",
        CS,
        S,
        directional("fmi3GetDirectionalDerivative", unknowns=(UNKNOWN_VR,)),
        ERROR,
        f"fmi3GetDirectionalDerivative: {UNKNOWN}",
    ),
    case(
        "adjoint-enumeration-known",
        CS,
        S,
        directional("fmi3GetAdjointDerivative", knowns=(MOUNT,)),
        ERROR,
        "fmi3GetAdjointDerivative: value reference 2 (mount) is of type Int64, not Float64",
    ),
    case(
        "output-derivative-order-2",
        CS,
        S,
        call("fmi3GetOutputDerivatives", uints(BATTERY_Z), 1, (C.c_int * 1)(2), doubles(0.0), 1),
        ERROR,
        "fmi3GetOutputDerivatives: ",
    ),
    case(
        "output-derivative-nValues",
        CS,
        S,
        call("fmi3GetOutputDerivatives", uints(BATTERY_Z), 1, (C.c_int * 1)(1), doubles(0.0, 0.0), 2),
        ERROR,
        "fmi3GetOutputDerivatives: nValues = 2, but the 1 outputs hold 1 values",
    ),
    case(
        "output-derivative-of-an-array",
        CS,
        S,
        call("fmi3GetOutputDerivatives", uints(MODES_FREQUENCY), 1, (C.c_int * 1)(1), doubles(0.0), 1),
        ERROR,
        "fmi3GetOutputDerivatives: modes.frequency is not an output",
    ),
    case(
        "output-derivative-NULL-orders",
        CS,
        S,
        call("fmi3GetOutputDerivatives", uints(BATTERY_Z), 1, None, doubles(0.0), 1),
        ERROR,
        "fmi3GetOutputDerivatives: orders is NULL but 1 values were announced",
    ),
    # Model Exchange vectors and flags
    case(
        "SetContinuousStates-nx-short",
        ME,
        CT,
        with_states(lambda x: x[:-1], n_delta=-1),
        ERROR,
        "fmi3SetContinuousStates: ",
    ),
    case(
        "SetContinuousStates-NULL",
        ME,
        CT,
        with_states(lambda x: x, null=True),
        ERROR,
        "fmi3SetContinuousStates: continuousStates is NULL",
    ),
    case(
        "GetContinuousStateDerivatives-nx-long",
        ME,
        CT,
        lambda i: i.lib.fmi3GetContinuousStateDerivatives(
            i.c, doubles(*[0.0] * (i.n_states + 1)), i.n_states + 1
        ),
        ERROR,
        "fmi3GetContinuousStateDerivatives: ",
    ),
    case(
        "GetContinuousStates-NULL",
        ME,
        E,
        lambda i: i.lib.fmi3GetContinuousStates(i.c, None, i.n_states),
        ERROR,
        "fmi3GetContinuousStates: continuousStates is NULL",
    ),
    case(
        "GetEventIndicators-one-of-two",
        ME,
        CT,
        call("fmi3GetEventIndicators", doubles(0.0), 1),
        ERROR,
        "fmi3GetEventIndicators: MRBDHalfCar has 2 event indicators, but 1 were asked for",
    ),
    case(
        "GetEventIndicators-none-of-two",
        ME,
        E,
        call("fmi3GetEventIndicators", None, 0),
        ERROR,
        "fmi3GetEventIndicators: MRBDHalfCar has 2 event indicators, but 0 were asked for",
    ),
    case(
        "GetEventIndicators-NULL",
        ME,
        CT,
        call("fmi3GetEventIndicators", None, 2),
        ERROR,
        "fmi3GetEventIndicators: eventIndicators is NULL",
    ),
    case(
        "GetNumberOfContinuousStates-NULL",
        ME,
        INS,
        call("fmi3GetNumberOfContinuousStates", None),
        ERROR,
        "fmi3GetNumberOfContinuousStates: the output pointer is NULL",
    ),
    case(
        "GetNumberOfEventIndicators-NULL",
        ME,
        CT,
        call("fmi3GetNumberOfEventIndicators", None),
        ERROR,
        "fmi3GetNumberOfEventIndicators: the output pointer is NULL",
    ),
    case(
        "UpdateDiscreteStates-NULL-nextEventTime",
        ME,
        E,
        call("fmi3UpdateDiscreteStates", *[C.byref(C.c_bool()) for _ in range(5)], None),
        ERROR,
        "fmi3UpdateDiscreteStates: nextEventTime is NULL",
    ),
    case(
        "UpdateDiscreteStates-NULL-flag",
        ME,
        E,
        call(
            "fmi3UpdateDiscreteStates",
            C.byref(C.c_bool()),
            None,
            *[C.byref(C.c_bool()) for _ in range(3)],
            C.byref(D()),
        ),
        ERROR,
        "fmi3UpdateDiscreteStates: terminateSimulation is NULL",
    ),
    case(
        "CompletedIntegratorStep-NULL-flag",
        ME,
        CT,
        call("fmi3CompletedIntegratorStep", True, None, C.byref(C.c_bool())),
        ERROR,
        "fmi3CompletedIntegratorStep: enterEventMode is NULL",
    ),
    # dependencies
    case(
        "GetNumberOfVariableDependencies-unknown-vr",
        CS,
        S,
        call("fmi3GetNumberOfVariableDependencies", UNKNOWN_VR, C.byref(SIZE())),
        ERROR,
        UNKNOWN,
    ),
    case(
        "GetNumberOfVariableDependencies-NULL",
        ME,
        E,
        call("fmi3GetNumberOfVariableDependencies", ACCELERATION, None),
        ERROR,
        "fmi3GetNumberOfVariableDependencies: the output pointer is NULL",
    ),
    case(
        "GetNumberOfVariableDependencies-of-time",
        CS,
        S,
        call("fmi3GetNumberOfVariableDependencies", TIME, C.byref(SIZE())),
        ERROR,
        "fmi3GetNumberOfVariableDependencies: time is the independent variable: it depends on nothing",
    ),
    case(
        "GetNumberOfVariableDependencies-of-a-parameter",
        CS,
        S,
        call("fmi3GetNumberOfVariableDependencies", SPEED, C.byref(SIZE())),
        ERROR,
        "fmi3GetNumberOfVariableDependencies: speed is not an unknown of <ModelStructure>",
    ),
    case(
        "GetVariableDependencies-wrong-n",
        CS,
        S,
        call("fmi3GetVariableDependencies", ACCELERATION, None, None, None, None, 3),
        ERROR,
        "fmi3GetVariableDependencies: nDependencies = 3, but it has 15",
    ),
    case(
        "GetVariableDependencies-NULL-arrays",
        CS,
        S,
        call("fmi3GetVariableDependencies", ACCELERATION, None, None, None, None, 15),
        ERROR,
        "fmi3GetVariableDependencies: elementIndicesOfDependent is NULL but 15 values were announced",
    ),
    # debug logging
    case(
        "SetDebugLogging-unknown-category",
        CS,
        S,
        call("fmi3SetDebugLogging", True, 1, categories("logNothing")),
        ERROR,
        'fmi3SetDebugLogging: unknown log category "logNothing"',
    ),
    case(
        "SetDebugLogging-NULL-categories",
        ME,
        CT,
        call("fmi3SetDebugLogging", True, 2, None),
        ERROR,
        "fmi3SetDebugLogging: ",
    ),
    case(
        "SetDebugLogging-a-category-ok",
        CS,
        S,
        call("fmi3SetDebugLogging", True, 1, categories("logEvents")),
        OK,
    ),
    # FMU states
    case(
        "SetFMUState-NULL",
        CS,
        S,
        call("fmi3SetFMUState", None),
        ERROR,
        "fmi3SetFMUState: FMUstate is NULL or not a state of this FMU",
    ),
    case(
        "SetFMUState-foreign-pointer",
        ME,
        CT,
        lambda i: i.lib.fmi3SetFMUState(i.c, C.cast(doubles(*[0.0] * 64), C.c_void_p)),
        ERROR,
        "fmi3SetFMUState: FMUstate is NULL or not a state of this FMU",
    ),
    case(
        "GetFMUState-NULL", CS, S, call("fmi3GetFMUState", None), ERROR, "fmi3GetFMUState: FMUstate is NULL"
    ),
    case("FreeFMUState-NULL-ok", CS, S, call("fmi3FreeFMUState", None), OK),
    case("FreeFMUState-pointer-to-NULL-ok", ME, E, call("fmi3FreeFMUState", C.byref(C.c_void_p())), OK),
    case(
        "SerializedFMUStateSize-NULL-size",
        CS,
        S,
        lambda i: i.lib.fmi3SerializedFMUStateSize(i.c, i.saved, None),
        ERROR,
        "fmi3SerializedFMUStateSize: ",
    ),
    case(
        "SerializeFMUState-buffer-short",
        CS,
        S,
        serialize_into(-1),
        ERROR,
        "fmi3SerializeFMUState: the buffer holds",
    ),
    case(
        "SerializeFMUState-NULL-buffer",
        ME,
        CT,
        lambda i: i.lib.fmi3SerializeFMUState(i.c, i.saved, None, 100),
        ERROR,
        "fmi3SerializeFMUState: ",
    ),
    case(
        "DeserializeFMUState-NULL-bytes",
        CS,
        S,
        call("fmi3DeserializeFMUState", None, 100, C.byref(C.c_void_p())),
        ERROR,
        "fmi3DeserializeFMUState: ",
    ),
    case(
        "DeserializeFMUState-NULL-state",
        CS,
        S,
        lambda i: i.lib.fmi3DeserializeFMUState(i.c, C.create_string_buffer(i.blob), len(i.blob), None),
        ERROR,
        "fmi3DeserializeFMUState: ",
    ),
    # clocks: none exist, so any reference fails
    case(
        "GetClock-a-Float64",
        ME,
        E,
        call("fmi3GetClock", uints(BATTERY_Z), 1, (C.c_bool * 1)()),
        ERROR,
        "fmi3GetClock: value reference 28 (battery.z) is of type Float64, not Clock",
    ),
    case(
        "SetClock-unknown",
        ME,
        E,
        call("fmi3SetClock", uints(UNKNOWN_VR), 1, (C.c_bool * 1)()),
        ERROR,
        f"fmi3SetClock: {UNKNOWN}",
    ),
    case(
        "GetIntervalDecimal-a-Float64",
        CS,
        S,
        call("fmi3GetIntervalDecimal", uints(SPEED), 1, doubles(0.0), (C.c_int * 1)()),
        ERROR,
        "fmi3GetIntervalDecimal: value reference 0 (speed) is of type Float64, not Clock",
    ),
]
BAD_INPUT_CASES.append(case("SetFMUState-of-the-other-interface", CS, S, None, ERROR, "fmi3SetFMUState: "))


@pytest.mark.parametrize("c", BAD_INPUT_CASES)
def test_bad_input(make, lib3, token, fixtures_of, c):
    if c.call is None:
        c.call = state_of_the_other_interface(lib3, token)
    run_case(make, lib3, token, fixtures_of, c)


# -- 3. NULL and foreign instances ----------------------------------------------------

INSTANCE_FUNCTIONS = sorted(STANDARD)


def zero_args(function):
    """The function's arguments after the instance, all zero or NULL."""
    restype, argtypes = F.SIGNATURES[function]
    return [
        0.0 if t is D else (False if t is C.c_bool else (None if t is C.c_void_p else 0))
        for t in argtypes[1:]
    ]


@pytest.mark.parametrize("function", INSTANCE_FUNCTIONS)
def test_null_instance(lib3, token, function):
    """Every function refuses a NULL instance (fmi3FreeInstance ignores it, as 2.3.1 asks)."""
    result = getattr(lib3, function)(None, *zero_args(function))
    assert result == (None if function == "fmi3FreeInstance" else ERROR)
    assert_fresh_instance_works(lib3, token)


@pytest.mark.parametrize(
    "function", ["fmi3DoStep", "fmi3GetFloat64", "fmi3SetContinuousStates", "fmi3FreeInstance"]
)
def test_foreign_instance_pointer(lib3, token, function):
    """Memory that is not an instance (zeros) is refused, not dereferenced as one."""
    junk = (C.c_double * 512)()
    result = getattr(lib3, function)(C.cast(junk, C.c_void_p), *zero_args(function))
    assert result == (None if function == "fmi3FreeInstance" else ERROR)
    assert_fresh_instance_works(lib3, token)


def test_version(lib3):
    assert lib3.fmi3GetVersion() == b"3.0"


def test_value_references_match_the_model_description(fmi3_md):
    vrs = {v.name: v.valueReference for v in fmi3_md.modelVariables}
    assert (vrs["speed"], vrs["current"], vrs["mount"], vrs["mre.nPad"], vrs["battery.z"]) == (
        SPEED,
        CURRENT,
        MOUNT,
        N_PAD,
        BATTERY_Z,
    )
    assert (vrs["modes.frequency"], vrs["road.front.z"], vrs["mount.front.currentCommand"], vrs["time"]) == (
        MODES_FREQUENCY,
        ROAD_FRONT_Z,
        FRONT_COMMAND,
        TIME,
    )
    assert UNKNOWN_VR not in vrs.values() and MODES_FREQUENCY + 1 not in vrs.values()


# -- 4. instantiation ---------------------------------------------------------------

#: instanceEnvironment of the instantiation cases, so their messages can be told apart.
ENV = 777000


def instantiate(
    kind,
    name=b"inst",
    token=None,
    resource=None,
    logger=True,
    event_mode=False,
    early_return=False,
    n_intermediate=0,
):
    def run(lib3, good_token):
        t = good_token.encode() if token is None else (None if token is False else token)
        log = F.LOGGER if logger else None
        env = C.c_void_p(ENV)
        if kind == ME:
            return lib3.fmi3InstantiateModelExchange(name, t, resource, False, False, env, log)
        if kind == CS:
            required = uints(BATTERY_Z) if n_intermediate else None
            return lib3.fmi3InstantiateCoSimulation(
                name,
                t,
                resource,
                False,
                False,
                event_mode,
                early_return,
                required,
                n_intermediate,
                env,
                log,
                None,
            )
        return lib3.fmi3InstantiateScheduledExecution(
            name, t, resource, False, False, env, log, None, None, None
        )

    return run


INSTANTIATE_CASES = [
    pytest.param(instantiate(CS), None, id="CS-ok"),
    pytest.param(instantiate(ME), None, id="ME-ok"),
    pytest.param(
        instantiate(CS, resource=b"file:///nowhere/resources"), None, id="CS-any-resource-location-ok"
    ),
    pytest.param(instantiate(ME, resource=None), None, id="ME-no-resource-location-ok"),
    pytest.param(instantiate(CS, early_return=True), None, id="CS-earlyReturnAllowed-ok-never-used"),
    pytest.param(
        instantiate(CS, token=b"{00000000-0000-0000-0000-000000000000}"),
        "fmi3InstantiateCoSimulation: instantiationToken {00000000-0000-0000-0000-000000000000} does not "
        "match",
        id="CS-wrong-token",
    ),
    pytest.param(
        instantiate(ME, token=False),
        "fmi3InstantiateModelExchange: instantiationToken NULL does not match",
        id="ME-NULL-token",
    ),
    pytest.param(
        instantiate(ME, name=b""),
        "fmi3InstantiateModelExchange: instanceName must be a non-empty string",
        id="ME-empty-name",
    ),
    pytest.param(
        instantiate(CS, name=b"  "),
        "fmi3InstantiateCoSimulation: instanceName must be a non-empty string",
        id="CS-blank-name",
    ),
    pytest.param(
        instantiate(CS, name=None),
        "fmi3InstantiateCoSimulation: instanceName must be a non-empty string",
        id="CS-NULL-name",
    ),
    pytest.param(
        instantiate(CS, event_mode=True),
        "fmi3InstantiateCoSimulation: eventModeUsed = true, but this FMU has no event mode",
        id="CS-eventModeUsed",
    ),
    pytest.param(
        instantiate(CS, n_intermediate=1),
        "fmi3InstantiateCoSimulation: 1 required intermediate variables, but this FMU provides no "
        "intermediate update",
        id="CS-intermediate-variables",
    ),
    pytest.param(
        instantiate("SE"),
        "fmi3InstantiateScheduledExecution: this FMU provides Model Exchange and Co-Simulation, "
        "not Scheduled Execution",
        id="Scheduled-Execution",
    ),
    pytest.param(
        instantiate("SE", token=False),
        "fmi3InstantiateScheduledExecution: ",
        id="Scheduled-Execution-NULL-token",
    ),
]


@pytest.mark.parametrize("run,message", INSTANTIATE_CASES)
def test_instantiate(lib3, token, run, message):
    start = len(F.MESSAGES3)
    c = run(lib3, token)
    logged = [m for m in F.MESSAGES3[start:] if m[0] == ENV]
    try:
        if message is None:
            assert c, [m[3] for m in logged]
            assert [m for m in logged if m[1] >= ERROR] == []
        else:
            assert not c, "instantiated where the standard asks a refusal"
            assert any(m[3].startswith(message) and m[1] == ERROR for m in logged), [m[3] for m in logged]
    finally:
        if c:
            lib3.fmi3FreeInstance(c)
    assert_fresh_instance_works(lib3, token)


def test_no_logger_sends_the_refusal_to_stderr(lib3, token, capfd):
    assert not instantiate(CS, event_mode=True, logger=False)(lib3, token)
    assert "eventModeUsed = true" in capfd.readouterr().err


def test_the_fmi2_guid_is_not_the_token(lib3, token, model_description):
    guid = model_description.guid.encode()
    start = len(F.MESSAGES3)
    assert not instantiate(CS, token=guid)(lib3, token)
    assert any(
        m[3].startswith(f"fmi3InstantiateCoSimulation: instantiationToken {guid.decode()} does not match")
        for m in F.MESSAGES3[start:]
    ), F.MESSAGES3[start:]


def clock_call(function, vr):
    """A clock function with one value reference and arrays for one value."""
    args = {
        "fmi3GetClock": [(C.c_bool * 1)()],
        "fmi3SetClock": [(C.c_bool * 1)()],
        "fmi3GetIntervalDecimal": [doubles(0.0), (C.c_int * 1)()],
        "fmi3SetIntervalDecimal": [doubles(1.0)],
        "fmi3GetIntervalFraction": [(C.c_uint64 * 1)(), (C.c_uint64 * 1)(), (C.c_int * 1)()],
        "fmi3SetIntervalFraction": [(C.c_uint64 * 1)(1), (C.c_uint64 * 1)(1)],
        "fmi3GetShiftDecimal": [doubles(0.0)],
        "fmi3SetShiftDecimal": [doubles(0.0)],
        "fmi3GetShiftFraction": [(C.c_uint64 * 1)(), (C.c_uint64 * 1)()],
        "fmi3SetShiftFraction": [(C.c_uint64 * 1)(0), (C.c_uint64 * 1)(1)],
    }[function]
    return lambda i: getattr(i.lib, function)(i.c, uints(vr), 1, *args)


CLOCK_CASES = [
    pytest.param(interface, function, state, vr, id=f"{interface}-{function}-in-{state}-vr-{vr}")
    for interface in (ME, CS)
    for function in CLOCK_FUNCTIONS
    for state in STATES[interface]
    for vr in ((BATTERY_Z, UNKNOWN_VR) if state == STATES[interface][1] else (BATTERY_Z,))
]


@pytest.mark.parametrize("interface,function,state,vr", CLOCK_CASES)
def test_clock_functions_refuse_any_reference(make, lib3, token, fixtures_of, interface, function, state, vr):
    """No variable is a clock: a clock function given any value reference fails in every state, with a message
    naming the reference (or, where the state already forbids it, the state)."""
    inst = make(interface)
    prepare(inst, fixtures_of)
    bring_to(inst, state)
    inst.mark()
    assert clock_call(function, vr)(inst) == ERROR
    assert_logged(inst, f"{function}: ")
    text = inst.logged()[0][3]
    assert f"value reference {vr}" in text or "illegal call in state" in text, text
    assert_fresh_instance_works(lib3, token)


def test_event_indicators_in_every_state(make, fmi3_md):
    """Two event indicators, declared and reported; in every state that may read them they are
    the tyres' static loads plus the dynamic forces (at rest, the static loads), and they are
    refused in the states that may not."""
    by_vr = {v.valueReference: v.name for v in fmi3_md.modelVariables}
    declared = [by_vr[e.variable.valueReference] for e in fmi3_md.eventIndicators]
    assert declared == ["tyre.front.contactIndicator", "tyre.rear.contactIndicator"]
    vr = {v.name: v.valueReference for v in fmi3_md.modelVariables}
    allowed = STANDARD["fmi3GetEventIndicators"][0][ME]
    for state in F.STATES[ME]:
        inst = make(ME)
        bring_to(inst, state)
        n = F.SIZE(0)
        assert inst.lib.fmi3GetNumberOfEventIndicators(inst.c, C.byref(n)) == OK
        assert n.value == N_EVENT_INDICATORS
        z = doubles(0.0, 0.0)
        status = inst.lib.fmi3GetEventIndicators(inst.c, z, 2)
        if state not in allowed:
            assert status == ERROR, state
            continue
        assert status == OK, state
        if state == "error":
            continue
        status, loads = inst.get_float64([vr["tyre.front.staticLoad"], vr["tyre.rear.staticLoad"]])
        assert status == OK
        # docs/model.md "Static loads": 4 426.5 N and 6 458.9 N with the default data.
        assert loads == pytest.approx([4426.5, 6458.9], abs=0.1)
        status, named = inst.get_float64([vr[name] for name in declared])
        assert status == OK and list(z) == named, state
        if state in ("instantiated", "initializationMode", "eventMode"):
            # At rest on the sine at t = 0 (before the first Euler step): the road's velocity acts
            # through the tyre damping, c_t1 = 180 and c_t2 = 130 N.s/m.
            status, rate = inst.get_float64([vr["road.front.heightRate"], vr["road.rear.heightRate"]])
            assert status == OK
            assert list(z) == pytest.approx(
                [s + c * v for s, c, v in zip(loads, (180.0, 130.0), rate)], rel=1e-12
            )
        else:
            # The Euler steps moved the wheels a little: near the static loads, not at them.
            assert list(z) != loads and list(z) == pytest.approx(loads, rel=0.2)


# -- 6. the full car ----------------------------------------------------------------
# One binary serves every model, told apart by the token. The cases above run on MRBDHalfCar; on
# MRBDFullCar (its own packaged FMU) run the state machine for the functions that touch variables,
# states, event indicators and FMU states (the rows of the types without variables and of the clocks do
# not depend on the model), and, on both models, the answers about the ABI that name the model or its
# variables: instantiation with a wrong token, unknown value references, out-of-range values, FMU states
# of the other car. (About 470 cases, 1.2 s measured.)

MODEL_INDEPENDENT_ROWS = {f"fmi3Get{t}" for t in NO_VARIABLE_TYPES} | {
    f"fmi3Set{t}" for t in NO_VARIABLE_TYPES
}
MODEL_INDEPENDENT_ROWS |= set(CLOCK_FUNCTIONS) | {"fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode"}


class Model:
    """One packaged FMI 3.0 FMU: its library, token, model description and value references."""

    def __init__(self, fmu, tmp_path_factory):
        self.md = read_model_description(str(fmu))
        self.name = self.md.modelName
        self.lib = F.load(extract(str(fmu), unzipdir=str(tmp_path_factory.mktemp(self.name))), self.name)
        self.token = F.token_of(fmu)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        # The table's length: its references run from 0, then the time variable (TIME).
        self.n_variables = max(r for r in self.vr.values() if r != TIME) + 1
        # A continuous output (a state), read by the survivor: the body has no battery.
        self.battery_z = self.vr.get("battery.z", self.vr.get("chassis.z"))
        # The front (front-left) road height: a continuous input of both cars.
        self.road_z = self.vr.get("road.front.z", self.vr.get("road.frontLeft.z"))


@pytest.fixture(scope="module")
def models(fmi3_fmu, tmp_path_factory):
    names = ("MRBDHalfCar", "MRBDFullCar", *PART_NAMES)
    return {m: Model(fmi3_fmu.with_name(f"{m}.fmu"), tmp_path_factory) for m in names}


@pytest.fixture(params=["MRBDHalfCar", "MRBDFullCar"])
def model(request, models):
    return models[request.param]


@pytest.fixture(scope="module")
def full_car(models):
    return models["MRBDFullCar"]


@pytest.fixture(scope="module")
def full_car_fixtures(full_car):
    return structure_of(full_car.lib, full_car.token, full_car.md, full_car.vr["battery.a"])


def make_for(model, made):
    def factory(interface=CS, **kwargs):
        inst = Inst3(model.lib, model.token, interface, **kwargs)
        made.append(inst)
        return inst

    return factory


def instances_of(model):
    """Yields make_for(model) and frees what it made afterwards (the body of the instance fixtures)."""
    made = []
    yield make_for(model, made)
    for inst in made:
        inst.free()


@pytest.fixture
def make_model(model):
    yield from instances_of(model)


@pytest.fixture
def make_full_car(full_car):
    yield from instances_of(full_car)


def test_the_full_car_declares_what_the_cases_assume(full_car):
    """speed, current, mount and mre.nPad at the half car's references; four event indicators."""
    assert [full_car.vr[n] for n in ("speed", "current", "mount", "mre.nPad")] == [
        SPEED,
        CURRENT,
        MOUNT,
        N_PAD,
    ]
    assert full_car.md.numberOfEventIndicators == 4 and full_car.n_variables == 167
    assert len(full_car.vr) == 168 and full_car.vr["time"] == TIME
    assert UNKNOWN_VR not in full_car.vr.values()


def full_car_calls(m):
    """VALID_CALLS with the full car's variables and sizes."""
    acceleration, n_indicators = m.vr["battery.a"], m.md.numberOfEventIndicators

    def derivative_of(function):
        return lambda i: getattr(i.lib, function)(
            i.c, uints(acceleration), 1, uints(m.road_z), 1, doubles(1.0), 1, doubles(0.0), 1
        )

    def dependencies(i):
        n = i.expected_dependencies
        arrays = [(C.c_size_t * n)(), (C.c_uint * n)(), (C.c_size_t * n)(), (C.c_int * n)()]
        return i.lib.fmi3GetVariableDependencies(i.c, acceleration, *arrays, n)

    return {
        **VALID_CALLS,
        "fmi3GetFloat64": get_typed(
            "fmi3GetFloat64", C.c_double, [m.battery_z, m.vr["chassis.phi"], TIME], 3
        ),
        "fmi3SetFloat64": set_typed("fmi3SetFloat64", C.c_double, [m.road_z], [0.001]),
        "fmi3GetNumberOfVariableDependencies": lambda i: dependencies_of(i, acceleration)[0],
        "fmi3GetVariableDependencies": dependencies,
        "fmi3GetDirectionalDerivative": derivative_of("fmi3GetDirectionalDerivative"),
        "fmi3GetAdjointDerivative": derivative_of("fmi3GetAdjointDerivative"),
        "fmi3GetEventIndicators": lambda i: i.lib.fmi3GetEventIndicators(
            i.c, doubles(*[0.0] * n_indicators), n_indicators
        ),
        "fmi3GetOutputDerivatives": lambda i: i.lib.fmi3GetOutputDerivatives(
            i.c, uints(m.battery_z), 1, (C.c_int * 1)(1), doubles(math.nan), 1
        ),
    }


FULL_CAR_MATRIX = [p for p in MATRIX if p.values[1] not in MODEL_INDEPENDENT_ROWS]


@pytest.mark.parametrize("interface,function,state,verdict", FULL_CAR_MATRIX)
def test_full_car_state_machine(
    make_full_car, full_car, full_car_fixtures, interface, function, state, verdict
):
    calls = full_car_calls(full_car)
    check_cell(
        make_full_car,
        full_car.lib,
        full_car.token,
        full_car_fixtures,
        calls,
        full_car.battery_z,
        interface,
        function,
        state,
        verdict,
    )


@pytest.mark.parametrize("interface", [CS, ME])
@pytest.mark.parametrize("given", [b"{00000000-0000-0000-0000-000000000000}", False])
def test_a_wrong_token_is_refused_naming_every_model(models, model, interface, given):
    start = len(F.MESSAGES3)
    c = instantiate(interface, token=given)(model.lib, model.token)
    logged = [m[3] for m in F.MESSAGES3[start:] if m[0] == ENV and m[1] == ERROR]
    try:
        assert not c
        function = "fmi3InstantiateCoSimulation" if interface == CS else "fmi3InstantiateModelExchange"
        shown = "NULL" if given is False else given.decode()
        assert len(logged) == 1 and logged[0].startswith(
            f"{function}: instantiationToken {shown} does not match"
        ), logged
        for other in models.values():
            assert f"{other.name} {other.token}" in logged[0], logged
    finally:
        if c:
            model.lib.fmi3FreeInstance(c)
    assert_fresh_instance_works(model.lib, model.token, model.battery_z)


def bad_value_cases(m):
    """(id, interface, state, call, message) about references and values, with m's own names."""
    unknown = f"value reference {UNKNOWN_VR} is not a variable of {m.name} (FMI 3.0)"
    past = m.n_variables
    road = "road.front.z" if m.name == "MRBDHalfCar" else "road.frontLeft.z"
    return [
        ("GetFloat64-unknown-vr", CS, S, get("fmi3GetFloat64", F64, [m.battery_z, UNKNOWN_VR], 2), unknown),
        ("SetFloat64-unknown-vr", ME, CT, put("fmi3SetFloat64", F64, [UNKNOWN_VR], [1.0]), unknown),
        (
            "GetFloat64-first-vr-past-the-table",
            CS,
            S,
            get("fmi3GetFloat64", F64, [past], 1),
            f"value reference {past} is not a variable of {m.name} (FMI 3.0)",
        ),
        ("GetInt64-unknown-vr", ME, E, get("fmi3GetInt64", I64, [UNKNOWN_VR], 1), unknown),
        (
            "SetFloat64-above-max",
            CS,
            S,
            put("fmi3SetFloat64", F64, [CURRENT], [3.0]),
            "fmi3SetFloat64: current = 3 A is outside its range [0, 2] A",
        ),
        (
            "SetFloat64-NaN",
            CS,
            INS,
            put("fmi3SetFloat64", F64, [SPEED], [NAN]),
            "fmi3SetFloat64: speed = NaN is not a finite number",
        ),
        (
            "SetFloat64-road-input-inf",
            ME,
            CT,
            put("fmi3SetFloat64", F64, [m.road_z], [INF]),
            f"fmi3SetFloat64: {road} = inf is not a finite number",
        ),
        (
            "SetInt32-below-min",
            CS,
            N,
            put("fmi3SetInt32", I32, [N_PAD], [0]),
            "fmi3SetInt32: mre.nPad = 0 is outside its range [1, ..]",
        ),
        (
            "SetInt64-not-an-item",
            ME,
            INS,
            put("fmi3SetInt64", I64, [MOUNT], [3]),
            "fmi3SetInt64: mount = 3 is not one of 1 (bolted), 2 (mre)",
        ),
        (
            "GetEventIndicators-one-short",
            ME,
            CT,
            lambda i: i.lib.fmi3GetEventIndicators(
                i.c, doubles(*[0.0] * 8), m.md.numberOfEventIndicators - 1
            ),
            f"fmi3GetEventIndicators: {m.name} has {m.md.numberOfEventIndicators} event indicators, but "
            f"{m.md.numberOfEventIndicators - 1} were asked for",
        ),
        (
            "SetContinuousStates-one-short",
            ME,
            CT,
            lambda i: i.lib.fmi3SetContinuousStates(i.c, doubles(*[0.0] * 64), len(m.md.derivatives) - 1),
            f"fmi3SetContinuousStates: continuousStates has {len(m.md.derivatives) - 1} elements, but "
            f"{m.name} has {len(m.md.derivatives)} continuous states",
        ),
        (
            "DeserializeFMUState-truncated",
            CS,
            S,
            lambda i: i.deserialize(i.serialize(i.saved)[:-1])[0],
            "fmi3DeserializeFMUState: cannot read the state: the state declares ",
        ),
        (
            "DeserializeFMUState-flipped-magic",
            ME,
            CT,
            lambda i: i.deserialize(b"\xff" + i.serialize(i.saved)[1:])[0],
            "fmi3DeserializeFMUState: cannot read the state: not a serialised ",
        ),
        (
            "SetFMUState-NULL",
            ME,
            E,
            call("fmi3SetFMUState", None),
            "fmi3SetFMUState: FMUstate is NULL or not a state of this FMU",
        ),
    ]


BAD_VALUE_IDS = (
    "GetFloat64-unknown-vr",
    "SetFloat64-unknown-vr",
    "GetFloat64-first-vr-past-the-table",
    "GetInt64-unknown-vr",
    "SetFloat64-above-max",
    "SetFloat64-NaN",
    "SetFloat64-road-input-inf",
    "SetInt32-below-min",
    "SetInt64-not-an-item",
    "GetEventIndicators-one-short",
    "SetContinuousStates-one-short",
    "DeserializeFMUState-truncated",
    "DeserializeFMUState-flipped-magic",
    "SetFMUState-NULL",
)


@pytest.mark.parametrize("which", BAD_VALUE_IDS)
def test_bad_values_on_each_model(make_model, model, which):
    cases = {c[0]: c[1:] for c in bad_value_cases(model)}
    assert tuple(cases) == BAD_VALUE_IDS
    interface, state, run, message = cases[which]
    inst = make_model(interface)
    bring_to(inst, state)
    inst.mark()
    status = run(inst)
    assert status == ERROR, [m[3] for m in inst.logged()]
    assert_logged(inst, message)
    assert_fresh_instance_works(model.lib, model.token, model.battery_z)


@pytest.mark.parametrize("interface", [CS, ME])
@pytest.mark.parametrize("source", ["MRBDHalfCar", "MRBDFullCar"])
def test_a_state_of_the_other_car_is_refused(models, source, interface):
    """The binary is one, but a state keeps its model's token: the other car refuses it."""
    a = models[source]
    b = next(m for n, m in models.items() if n != source)
    src, dst = Inst3(a.lib, a.token, interface), Inst3(b.lib, b.token, interface)
    try:
        bring_to(src, "stepMode" if interface == CS else "continuousTimeMode")
        bring_to(dst, "stepMode" if interface == CS else "continuousTimeMode")
        dst.mark()
        status, s = dst.deserialize(src.serialize(src.saved))
        assert status == ERROR and s.value is None
        assert_logged(dst, "fmi3DeserializeFMUState: cannot read the state: the state belongs to another FMU")
        assert dst.lib.fmi3SetFMUState(dst.c, dst.saved) == OK
    finally:
        src.free()
        dst.free()
    assert_fresh_instance_works(b.lib, b.token, b.battery_z)


# -- 7. the pack alone and the body alone ----------------------------------------------
# MRBDPack4 and FullCarBody come from the same binary too, each with its own table and token. On
# each (its own packaged FMU, the variables of support.parts.ROLES): a wrong token, unknown value
# references and the first one past the table, out-of-range and non-finite values, the event
# indicators (the body's four tyres, none for the pack), the state vector's length, FMU states
# edited, taken after steps and set back, and the other models' states refused. (56 cases,
# 0.1 s measured.)


@pytest.fixture(params=PART_NAMES)
def part(request, models):
    return models[request.param]


@pytest.fixture
def make_part(part):
    yield from instances_of(part)


def test_each_part_declares_what_the_cases_assume(part):
    roles = PART_ROLES[part.name]
    assert part.n_variables == roles["n_variables"] and len(part.vr) == roles["n_variables"] + 1
    assert part.vr["time"] == TIME and UNKNOWN_VR not in part.vr.values()
    assert part.md.numberOfEventIndicators == roles["n_event_indicators"]
    assert len(part.md.derivatives) == roles["nx"]
    assert part.battery_z == part.vr[roles["output"]]


def part_bad_value_cases(m):
    """{id: (interface, state, call, message)} about references and values, with m's own names."""
    roles, vr, name = PART_ROLES[m.name], m.vr, m.name
    past, n_indicators, nx = roles["n_variables"], roles["n_event_indicators"], roles["nx"]
    high, high_value, high_text = roles["above_max"]
    low, low_value, low_text = roles["below_min"]
    enum, item, items = roles["not_an_item"]
    unknown = f"value reference {UNKNOWN_VR} is not a variable of {name} (FMI 3.0)"
    return {
        "GetFloat64-unknown-vr": (CS, S, get("fmi3GetFloat64", F64, [m.battery_z, UNKNOWN_VR], 2), unknown),
        "SetFloat64-unknown-vr": (ME, CT, put("fmi3SetFloat64", F64, [UNKNOWN_VR], [1.0]), unknown),
        "GetFloat64-first-vr-past-the-table": (
            CS,
            S,
            get("fmi3GetFloat64", F64, [past], 1),
            f"value reference {past} is not a variable of {name} (FMI 3.0)",
        ),
        "SetFloat64-first-vr-past-the-table": (
            ME,
            INS,
            put("fmi3SetFloat64", F64, [past], [1.0]),
            f"value reference {past} is not a variable of {name} (FMI 3.0)",
        ),
        "GetInt32-unknown-vr": (ME, E, get("fmi3GetInt32", I32, [UNKNOWN_VR], 1), unknown),
        "SetFloat64-input-NaN": (
            CS,
            S,
            put("fmi3SetFloat64", F64, [vr[roles["input"]]], [NAN]),
            f"fmi3SetFloat64: {roles['input']} = NaN is not a finite number",
        ),
        "SetFloat64-input-inf": (
            ME,
            CT,
            put("fmi3SetFloat64", F64, [vr[roles["input"]]], [INF]),
            f"fmi3SetFloat64: {roles['input']} = inf is not a finite number",
        ),
        "SetFloat64-above-max": (CS, INS, put("fmi3SetFloat64", F64, [vr[high]], [high_value]), high_text),
        "SetInt32-below-min": (ME, N, put("fmi3SetInt32", I32, [vr[low]], [low_value]), low_text),
        "SetInt64-not-an-item": (CS, INS, put("fmi3SetInt64", I64, [vr[enum]], [item]), items),
        "SetFloat64-fixed-after-init": (
            CS,
            S,
            put("fmi3SetFloat64", F64, [vr[roles["mass"][0]]], [1.0]),
            f"fmi3SetFloat64: {roles['mass'][0]} is a fixed parameter",
        ),
        "GetEventIndicators-one-more": (
            ME,
            CT,
            lambda i: i.lib.fmi3GetEventIndicators(i.c, doubles(*[0.0] * 8), n_indicators + 1),
            f"fmi3GetEventIndicators: {name} has {n_indicators} event indicators, but "
            f"{n_indicators + 1} were asked for",
        ),
        "SetContinuousStates-one-short": (
            ME,
            CT,
            lambda i: i.lib.fmi3SetContinuousStates(i.c, doubles(*[0.0] * 64), nx - 1),
            f"fmi3SetContinuousStates: continuousStates has {nx - 1} elements, but {name} has {nx} "
            "continuous states",
        ),
        "DeserializeFMUState-truncated": (
            CS,
            S,
            lambda i: i.deserialize(i.serialize(i.saved)[:-1])[0],
            "fmi3DeserializeFMUState: cannot read the state: the state declares ",
        ),
        "DeserializeFMUState-flipped-magic": (
            ME,
            CT,
            lambda i: i.deserialize(b"\xff" + i.serialize(i.saved)[1:])[0],
            "fmi3DeserializeFMUState: cannot read the state: not a serialised ",
        ),
        "DoStep-on-a-Model-Exchange-instance": (
            ME,
            CT,
            lambda i: i.step(0.01),
            "fmi3DoStep: ",
        ),
    }


PART_BAD_VALUE_IDS = (
    "GetFloat64-unknown-vr",
    "SetFloat64-unknown-vr",
    "GetFloat64-first-vr-past-the-table",
    "SetFloat64-first-vr-past-the-table",
    "GetInt32-unknown-vr",
    "SetFloat64-input-NaN",
    "SetFloat64-input-inf",
    "SetFloat64-above-max",
    "SetInt32-below-min",
    "SetInt64-not-an-item",
    "SetFloat64-fixed-after-init",
    "GetEventIndicators-one-more",
    "SetContinuousStates-one-short",
    "DeserializeFMUState-truncated",
    "DeserializeFMUState-flipped-magic",
    "DoStep-on-a-Model-Exchange-instance",
)


@pytest.mark.parametrize("which", PART_BAD_VALUE_IDS)
def test_bad_values_on_each_part(make_part, part, which):
    cases = part_bad_value_cases(part)
    assert tuple(cases) == PART_BAD_VALUE_IDS
    interface, state, run, message = cases[which]
    inst = make_part(interface)
    bring_to(inst, state)
    inst.mark()
    status = run(inst)
    assert status == ERROR, [m[3] for m in inst.logged()]
    assert_logged(inst, message)
    assert_fresh_instance_works(part.lib, part.token, part.battery_z)


def test_the_event_indicators_of_each_part(make_part, part):
    """All of them in one call in Continuous-Time Mode (none for the pack): the body's are its tyres'
    contact indicators."""
    n = PART_ROLES[part.name]["n_event_indicators"]
    inst = make_part(ME)
    bring_to(inst, CT)
    z = doubles(*[math.nan] * max(n, 1))
    assert inst.lib.fmi3GetEventIndicators(inst.c, z, n) == OK
    if n:
        status, named = inst.get_float64([part.vr[f"tyre.{c}.contactIndicator"] for c in CORNERS])
        assert status == OK and list(z) == named
        # Near the static loads (2 213.3 N front, 3 229.4 N rear), not at them after the steps.
        assert list(z) == pytest.approx([2213.25, 2213.25, 3229.45, 3229.45], rel=0.2)
    else:
        assert math.isnan(z[0])  # nothing written
    assert_no_error_logged(inst)


def drive_part3(inst, m, t):
    if m.name == "MRBDPack4":
        inputs = drive(t)
        vrs = uints(*[m.vr[n] for n in inputs])
        assert inst.lib.fmi3SetFloat64(inst.c, vrs, len(inputs), doubles(*inputs.values()), len(inputs)) == OK


def outputs3(inst, m):
    vrs = [v.valueReference for v in m.md.modelVariables if v.causality == "output" and v.type == "Float64"]
    status, values = inst.get_float64(vrs)
    assert status == OK
    return values


@pytest.mark.parametrize(
    "name,through",
    [
        ("MRBDPack4", "memory"),
        ("FullCarBody", "memory"),
        ("FullCarBody", "bytes"),
        ("MRBDPack4", "bytes"),
    ],
)
def test_a_part_takes_back_its_stepped_state(models, name, through):
    """After 1 s of Co-Simulation steps of 50 ms (the pack driven by support.parts.drive), a state set
    back (as it is, or through its bytes) gives the steps after it bit for bit."""
    m, h = models[name], 0.05
    inst = Inst3(m.lib, m.token, CS)
    try:
        assert inst.enter() == OK and inst.exit() == OK
        for k in range(20):
            drive_part3(inst, m, k * h)
            assert inst.step(h, at=k * h) == OK
        status, s = inst.get_state()
        assert status == OK
        if through == "bytes":
            status, t = inst.deserialize(inst.serialize(s))
            assert status == OK and inst.free_state(s) == OK
            s = t

        def next_steps():
            for k in (20, 21):
                drive_part3(inst, m, k * h)
                assert inst.step(h, at=k * h) == OK
            return outputs3(inst, m)

        ahead = next_steps()
        assert inst.lib.fmi3SetFMUState(inst.c, s) == OK
        again = next_steps()
        assert inst.free_state(s) == OK
        assert any(v != 0.0 for v in ahead) and ahead == again
        assert_no_error_logged(inst)
    finally:
        inst.free()


@pytest.mark.parametrize("interface", [CS, ME])
@pytest.mark.parametrize(
    "source,target",
    [
        ("MRBDPack4", "MRBDFullCar"),
        ("MRBDFullCar", "MRBDPack4"),
        ("FullCarBody", "MRBDFullCar"),
        ("MRBDFullCar", "FullCarBody"),
        ("MRBDPack4", "FullCarBody"),
        ("FullCarBody", "MRBDPack4"),
    ],
)
def test_a_state_of_another_model_is_refused_by_each_part(models, source, target, interface):
    a, b = models[source], models[target]
    src, dst = Inst3(a.lib, a.token, interface), Inst3(b.lib, b.token, interface)
    try:
        bring_to(src, S if interface == CS else CT)
        bring_to(dst, S if interface == CS else CT)
        dst.mark()
        status, s = dst.deserialize(src.serialize(src.saved))
        assert status == ERROR and s.value is None
        assert_logged(dst, "fmi3DeserializeFMUState: cannot read the state: the state belongs to another FMU")
        assert dst.lib.fmi3SetFMUState(dst.c, dst.saved) == OK
    finally:
        src.free()
        dst.free()
    assert_fresh_instance_works(b.lib, b.token, b.battery_z)


@pytest.mark.parametrize("interface", [CS, ME])
def test_a_wrong_token_is_refused_naming_each_part(models, part, interface):
    given = b"{00000000-0000-0000-0000-000000000000}"
    start = len(F.MESSAGES3)
    c = instantiate(interface, token=given)(part.lib, part.token)
    logged = [m[3] for m in F.MESSAGES3[start:] if m[0] == ENV and m[1] == ERROR]
    try:
        assert not c
        assert len(logged) == 1 and f"instantiationToken {given.decode()} does not match" in logged[0], logged
        for other in models.values():
            assert f"{other.name} {other.token}" in logged[0], logged
    finally:
        if c:
            part.lib.fmi3FreeInstance(c)
    assert_fresh_instance_works(part.lib, part.token, part.battery_z)
