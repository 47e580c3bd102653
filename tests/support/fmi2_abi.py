"""The FMI 2.0 C ABI through ctypes, for the tests that call the binary directly
(tests/test_misuse.py, test_misuse_model_exchange.py, test_fuzz_model_exchange.py):
the status codes, the functions' signatures, a raw instance (Inst) whose log
messages can be checked, and the byte layout of a serialized FMU state."""

import ctypes as C
import itertools
import math
import struct

from fmpy.fmi2 import fmi2CallbackFunctions

from mrbd import fmi_logging
from mrbd.fmi_logging import MESSAGES

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
MODEL_EXCHANGE, CO_SIMULATION = 0, 1
DO_STEP_STATUS, PENDING_STATUS, LAST_SUCCESSFUL_TIME, TERMINATED = 0, 1, 2, 3
NAN, INF = math.nan, math.inf

# --------------------------------------------------------------- the C ABI

c_component = C.c_void_p
c_state = C.c_void_p
p_uint = C.POINTER(C.c_uint)
p_double = C.POINTER(C.c_double)
p_int = C.POINTER(C.c_int)
p_string = C.POINTER(C.c_char_p)
p_state = C.POINTER(C.c_void_p)
p_callbacks = C.POINTER(fmi2CallbackFunctions)

SIGNATURES = {
    # name: (restype, argtypes)
    "fmi2GetTypesPlatform": (C.c_char_p, []),
    "fmi2GetVersion": (C.c_char_p, []),
    "fmi2Instantiate": (
        c_component,
        [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, p_callbacks, C.c_int, C.c_int],
    ),
    "fmi2FreeInstance": (None, [c_component]),
    "fmi2SetDebugLogging": (C.c_int, [c_component, C.c_int, C.c_size_t, p_string]),
    "fmi2SetupExperiment": (C.c_int, [c_component, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]),
    "fmi2EnterInitializationMode": (C.c_int, [c_component]),
    "fmi2ExitInitializationMode": (C.c_int, [c_component]),
    "fmi2Terminate": (C.c_int, [c_component]),
    "fmi2Reset": (C.c_int, [c_component]),
    "fmi2GetReal": (C.c_int, [c_component, p_uint, C.c_size_t, p_double]),
    "fmi2GetInteger": (C.c_int, [c_component, p_uint, C.c_size_t, p_int]),
    "fmi2GetBoolean": (C.c_int, [c_component, p_uint, C.c_size_t, p_int]),
    "fmi2GetString": (C.c_int, [c_component, p_uint, C.c_size_t, p_string]),
    "fmi2SetReal": (C.c_int, [c_component, p_uint, C.c_size_t, p_double]),
    "fmi2SetInteger": (C.c_int, [c_component, p_uint, C.c_size_t, p_int]),
    "fmi2SetBoolean": (C.c_int, [c_component, p_uint, C.c_size_t, p_int]),
    "fmi2SetString": (C.c_int, [c_component, p_uint, C.c_size_t, p_string]),
    "fmi2GetFMUstate": (C.c_int, [c_component, p_state]),
    "fmi2SetFMUstate": (C.c_int, [c_component, c_state]),
    "fmi2FreeFMUstate": (C.c_int, [c_component, p_state]),
    "fmi2SerializedFMUstateSize": (C.c_int, [c_component, c_state, C.POINTER(C.c_size_t)]),
    "fmi2SerializeFMUstate": (C.c_int, [c_component, c_state, C.c_void_p, C.c_size_t]),
    "fmi2DeSerializeFMUstate": (C.c_int, [c_component, C.c_void_p, C.c_size_t, p_state]),
    "fmi2GetDirectionalDerivative": (
        C.c_int,
        [c_component, p_uint, C.c_size_t, p_uint, C.c_size_t, p_double, p_double],
    ),
    "fmi2SetRealInputDerivatives": (C.c_int, [c_component, p_uint, C.c_size_t, p_int, p_double]),
    "fmi2GetRealOutputDerivatives": (C.c_int, [c_component, p_uint, C.c_size_t, p_int, p_double]),
    "fmi2DoStep": (C.c_int, [c_component, C.c_double, C.c_double, C.c_int]),
    "fmi2CancelStep": (C.c_int, [c_component]),
    "fmi2GetStatus": (C.c_int, [c_component, C.c_int, p_int]),
    "fmi2GetRealStatus": (C.c_int, [c_component, C.c_int, p_double]),
    "fmi2GetIntegerStatus": (C.c_int, [c_component, C.c_int, p_int]),
    "fmi2GetBooleanStatus": (C.c_int, [c_component, C.c_int, p_int]),
    "fmi2GetStringStatus": (C.c_int, [c_component, C.c_int, p_string]),
    # Model Exchange
    "fmi2EnterEventMode": (C.c_int, [c_component]),
    "fmi2NewDiscreteStates": (C.c_int, [c_component, C.c_void_p]),
    "fmi2EnterContinuousTimeMode": (C.c_int, [c_component]),
    "fmi2CompletedIntegratorStep": (C.c_int, [c_component, C.c_int, p_int, p_int]),
    "fmi2SetTime": (C.c_int, [c_component, C.c_double]),
    "fmi2SetContinuousStates": (C.c_int, [c_component, p_double, C.c_size_t]),
    "fmi2GetDerivatives": (C.c_int, [c_component, p_double, C.c_size_t]),
    "fmi2GetEventIndicators": (C.c_int, [c_component, p_double, C.c_size_t]),
    "fmi2GetContinuousStates": (C.c_int, [c_component, p_double, C.c_size_t]),
    "fmi2GetNominalsOfContinuousStates": (C.c_int, [c_component, p_double, C.c_size_t]),
}


def load_library(path):
    """The FMU's shared library at `path`, every function of SIGNATURES typed."""
    lib = C.CDLL(str(path))
    for name, (restype, argtypes) in SIGNATURES.items():
        f = getattr(lib, name)
        f.restype = restype
        f.argtypes = argtypes
    return lib


def uints(*xs):
    return (C.c_uint * len(xs))(*xs)


def doubles(*xs):
    return (C.c_double * len(xs))(*xs)


def ints(*xs):
    return (C.c_int * len(xs))(*xs)


def strings(*xs):
    return (C.c_char_p * len(xs))(*[None if x is None else x.encode() for x in xs])


_names = itertools.count()


def unique_name(tag):
    return f"misuse-{next(_names)}-{tag}"


class Inst:
    """One instance made through the raw C ABI."""

    def __init__(self, lib, guid, tag="case", callbacks=None, logging_on=0, fmu_type=CO_SIMULATION):
        self.lib = lib
        self.name = unique_name(tag)
        cb = fmi_logging.callbacks() if callbacks is None else callbacks
        self.c = lib.fmi2Instantiate(
            self.name.encode(), fmu_type, guid.encode(), None, C.byref(cb), 0, logging_on
        )
        assert self.c, f"fmi2Instantiate({self.name}) returned NULL: {self.all_logged()}"
        self.time = 0.0
        self.freed = False
        self.mark()

    # -- messages
    def mark(self):
        self._mark = len(MESSAGES)

    def logged(self):
        """(instance, status, category, text) logged by this instance since mark()."""
        return [m for m in MESSAGES[self._mark :] if m[0] == self.name]

    def all_logged(self):
        return [m[3] for m in MESSAGES if m[0] == self.name]

    # -- lifecycle
    def setup(self, start=0.0, stop=None):
        return self.lib.fmi2SetupExperiment(
            self.c, 0, 0.0, start, int(stop is not None), 0.0 if stop is None else stop
        )

    def enter(self):
        return self.lib.fmi2EnterInitializationMode(self.c)

    def exit(self):
        return self.lib.fmi2ExitInitializationMode(self.c)

    def step(self, h, at=None):
        status = self.lib.fmi2DoStep(self.c, self.time if at is None else at, h, 1)
        if status == OK:
            self.time += h
        return status

    def terminate(self):
        return self.lib.fmi2Terminate(self.c)

    def reset(self):
        return self.lib.fmi2Reset(self.c)

    def free(self):
        if not self.freed:
            self.lib.fmi2FreeInstance(self.c)
            self.freed = True

    # -- values
    def set_real(self, vrs, values):
        return self.lib.fmi2SetReal(self.c, uints(*vrs), len(vrs), doubles(*values))

    def set_integer(self, vrs, values):
        return self.lib.fmi2SetInteger(self.c, uints(*vrs), len(vrs), ints(*values))

    def get_real(self, vrs):
        out = doubles(*([0.0] * len(vrs)))
        status = self.lib.fmi2GetReal(self.c, uints(*vrs), len(vrs), out)
        return status, list(out)

    def get_integer(self, vrs):
        out = ints(*([0] * len(vrs)))
        status = self.lib.fmi2GetInteger(self.c, uints(*vrs), len(vrs), out)
        return status, list(out)

    def real_status(self, kind=LAST_SUCCESSFUL_TIME):
        value = C.c_double(-1.0)
        return self.lib.fmi2GetRealStatus(self.c, kind, C.byref(value)), value.value

    # -- FMU states
    def get_state(self):
        s = C.c_void_p()
        return self.lib.fmi2GetFMUstate(self.c, C.byref(s)), s

    def free_state(self, s):
        return self.lib.fmi2FreeFMUstate(self.c, C.byref(s))

    def serialize(self, s):
        size = C.c_size_t()
        assert self.lib.fmi2SerializedFMUstateSize(self.c, s, C.byref(size)) == OK
        buf = C.create_string_buffer(size.value)
        assert self.lib.fmi2SerializeFMUstate(self.c, s, buf, size.value) == OK
        return buf.raw

    def deserialize(self, data):
        s = C.c_void_p()
        buf = C.create_string_buffer(data, len(data))
        return self.lib.fmi2DeSerializeFMUstate(self.c, buf, len(data), C.byref(s)), s


def function_of(message):
    return message.split(":", 1)[0]


def assert_logged(inst, message, status=ERROR, function=None):
    """`message` (an exact substring) was logged since mark(), as
    "<function>: <reason>", with the status returned; categories follow.
    `function` defaults to the message's own prefix."""
    logged = inst.logged()
    hits = [m for m in logged if message in m[3]]
    assert hits, f"expected a message containing {message!r}; logged: {[m[3] for m in logged]}"
    text = hits[0][3]
    assert text.startswith((function or function_of(message)) + ": "), text
    assert hits[0][1] == status, f"logged with status {hits[0][1]}, returned {status}: {text}"
    category = {WARNING: "logStatusWarning", ERROR: "logStatusError", FATAL: "logStatusFatal"}.get(status)
    if category:
        assert hits[0][2] == category, hits[0]


def assert_no_error_logged(inst):
    bad = [m[3] for m in inst.logged() if m[1] >= ERROR]
    assert bad == [], bad


# -------------------------------------------------- serialized FMU states
# Byte layout as in fmu-src/src/fmi2/snapshot.rs.


def fnv1a_64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def reseal(data):
    body = bytes(data[:-8])
    return body + struct.pack("<Q", fnv1a_64(body))


def payload_offset(data):
    (guid_len,) = struct.unpack_from("<I", data, 20)
    return 24 + guid_len


def patch_word(data, index, value):
    """Payload word `index` (f64) set to `value`, checksum recomputed."""
    b = bytearray(data)
    struct.pack_into("<d", b, payload_offset(data) + 8 * index, value)
    return reseal(b)


def payload(data):
    return struct.unpack_from(f"<{(len(data) - payload_offset(data) - 8) // 8}d", data, payload_offset(data))


# Payload words (format version 4): 0 interface (0 Model Exchange, 1
# Co-Simulation), 1 lifecycle state (the index in MODE_WORD), 2 start time, 3-4
# stop time (defined flag, value), then the parameters in value-reference order
# (the first 28 are vr 0-27), then the has-simulation flag, current, t_start, t,
# the integrator time, the horizon, the states at t and at the integrator time,
# the inputs, the solver, the road events handled, then per validity monitor the
# front and rear outside flags, the count shown and the count pending.
FORMAT_VERSION = 5
INTERFACE_WORD, LIFECYCLE_WORD, START_WORD, STOP_WORD = 0, 1, 2, 3
PARAMETER_WORD = 5
MODE_WORD = {
    name: float(k)
    for k, name in enumerate(
        (
            "instantiated",
            "configurationMode",
            "initializationMode",
            "eventMode",
            "continuousTimeMode",
            "stepComplete",
            "terminated",
            "error",
            "fatal",
        )
    )
}
