"""The FMI 3.0 C ABI of the packaged binary through ctypes, for the FMI 3.0
misuse and fuzz tests: the 75 functions of fmi3Functions.h, one logger
callback for every instance (FMI 3.0's logger gets no instance name, so each
instance passes its own number as instanceEnvironment), and `Inst3`, an
instance made by hand that can be brought into every state of Model Exchange
(FMI 3.0 section 3.2) or Co-Simulation (section 4.2).

Every pointer argument is declared `c_void_p`, so a test can pass NULL (None),
an array, or `byref(...)` to any of them."""

import ctypes as C
import itertools
import math
import re
import zipfile
from pathlib import Path

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
P = C.c_void_p
SIZE = C.c_size_t
B = C.c_bool
D = C.c_double
VR = C.c_uint

# MRBDHalfCar's FMI 3.0 value references (the test that uses them checks them against the XML).
SPEED, CURRENT, MOUNT, N_PAD = 0, 1, 2, 4
BATTERY_Z, MODES_FREQUENCY, ROAD_FRONT_Z, FRONT_COMMAND = 28, 51, 74, 78
TIME = 1000000
UNKNOWN_VR = 9999

_status = C.c_int
_getset = [P, P, SIZE, P, SIZE]
SIGNATURES = {
    "fmi3GetVersion": (C.c_char_p, []),
    "fmi3SetDebugLogging": (_status, [P, B, SIZE, P]),
    "fmi3InstantiateModelExchange": (P, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, P]),
    "fmi3InstantiateCoSimulation": (P, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, B, B, P, SIZE, P, P, P]),
    "fmi3InstantiateScheduledExecution": (P, [C.c_char_p, C.c_char_p, C.c_char_p, B, B, P, P, P, P, P]),
    "fmi3FreeInstance": (None, [P]),
    "fmi3EnterInitializationMode": (_status, [P, B, D, D, B, D]),
    "fmi3ExitInitializationMode": (_status, [P]),
    "fmi3EnterEventMode": (_status, [P]),
    "fmi3Terminate": (_status, [P]),
    "fmi3Reset": (_status, [P]),
    "fmi3GetBinary": (_status, [P, P, SIZE, P, P, SIZE]),
    "fmi3SetBinary": (_status, [P, P, SIZE, P, P, SIZE]),
    "fmi3GetClock": (_status, [P, P, SIZE, P]),
    "fmi3SetClock": (_status, [P, P, SIZE, P]),
    "fmi3GetNumberOfVariableDependencies": (_status, [P, VR, P]),
    "fmi3GetVariableDependencies": (_status, [P, VR, P, P, P, P, SIZE]),
    "fmi3GetFMUState": (_status, [P, P]),
    "fmi3SetFMUState": (_status, [P, P]),
    "fmi3FreeFMUState": (_status, [P, P]),
    "fmi3SerializedFMUStateSize": (_status, [P, P, P]),
    "fmi3SerializeFMUState": (_status, [P, P, P, SIZE]),
    "fmi3DeserializeFMUState": (_status, [P, P, SIZE, P]),
    "fmi3GetDirectionalDerivative": (_status, [P, P, SIZE, P, SIZE, P, SIZE, P, SIZE]),
    "fmi3GetAdjointDerivative": (_status, [P, P, SIZE, P, SIZE, P, SIZE, P, SIZE]),
    "fmi3EnterConfigurationMode": (_status, [P]),
    "fmi3ExitConfigurationMode": (_status, [P]),
    "fmi3GetIntervalDecimal": (_status, [P, P, SIZE, P, P]),
    "fmi3GetIntervalFraction": (_status, [P, P, SIZE, P, P, P]),
    "fmi3GetShiftDecimal": (_status, [P, P, SIZE, P]),
    "fmi3GetShiftFraction": (_status, [P, P, SIZE, P, P]),
    "fmi3SetIntervalDecimal": (_status, [P, P, SIZE, P]),
    "fmi3SetIntervalFraction": (_status, [P, P, SIZE, P, P]),
    "fmi3SetShiftDecimal": (_status, [P, P, SIZE, P]),
    "fmi3SetShiftFraction": (_status, [P, P, SIZE, P, P]),
    "fmi3EvaluateDiscreteStates": (_status, [P]),
    "fmi3UpdateDiscreteStates": (_status, [P, P, P, P, P, P, P]),
    "fmi3EnterContinuousTimeMode": (_status, [P]),
    "fmi3CompletedIntegratorStep": (_status, [P, B, P, P]),
    "fmi3SetTime": (_status, [P, D]),
    "fmi3SetContinuousStates": (_status, [P, P, SIZE]),
    "fmi3GetContinuousStateDerivatives": (_status, [P, P, SIZE]),
    "fmi3GetEventIndicators": (_status, [P, P, SIZE]),
    "fmi3GetContinuousStates": (_status, [P, P, SIZE]),
    "fmi3GetNominalsOfContinuousStates": (_status, [P, P, SIZE]),
    "fmi3GetNumberOfEventIndicators": (_status, [P, P]),
    "fmi3GetNumberOfContinuousStates": (_status, [P, P]),
    "fmi3EnterStepMode": (_status, [P]),
    "fmi3GetOutputDerivatives": (_status, [P, P, SIZE, P, P, SIZE]),
    "fmi3DoStep": (_status, [P, D, D, B, P, P, P, P]),
    "fmi3ActivateModelPartition": (_status, [P, VR, D]),
}
#: The value types; each has fmi3Get<T> and fmi3Set<T> (Binary and Clock are declared above).
VALUE_TYPES = (
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Clock",
)
for _t in VALUE_TYPES:
    SIGNATURES.setdefault(f"fmi3Get{_t}", (_status, _getset))
    SIGNATURES.setdefault(f"fmi3Set{_t}", (_status, _getset))
assert len(SIGNATURES) == 75, len(SIGNATURES)

# -------------------------------------------------------------- the logger

#: Every message of every FMI 3.0 instance: (instance number, status, category, text).
MESSAGES3 = []
LOG_MESSAGE = C.CFUNCTYPE(None, P, C.c_int, C.c_char_p, C.c_char_p)


def _log(env, status, category, message):
    MESSAGES3.append(
        (env or 0, status, (category or b"").decode(), (message or b"").decode("utf-8", "replace"))
    )


#: Module-level, so it outlives every instance that keeps it.
LOGGER = LOG_MESSAGE(_log)
_numbers = itertools.count(1)


def load(unzipdir, model="MRBDHalfCar"):
    lib = C.CDLL(str(Path(unzipdir) / "binaries" / "x86_64-linux" / f"{model}.so"))
    for name, (restype, argtypes) in SIGNATURES.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = restype, argtypes
    return lib


def token_of(fmu):
    xml = zipfile.ZipFile(fmu).read("modelDescription.xml").decode()
    return re.search(r'instantiationToken="([^"]*)"', xml).group(1)


def uints(*xs):
    return (C.c_uint * len(xs))(*xs)


def doubles(*xs):
    return (C.c_double * len(xs))(*xs)


def bools(n):
    return (C.c_bool * n)()


# ------------------------------------------------------------ an instance

ME, CS = "ME", "CS"
#: The states each interface reaches here, with the standard's names.
STATE_NAMES = {
    "instantiated": "Instantiated",
    "initializationMode": "Initialization Mode",
    "eventMode": "Event Mode",
    "continuousTimeMode": "Continuous-Time Mode",
    "stepMode": "Step Mode",
    "terminated": "Terminated",
    "error": "an error state",
}
STATES = {
    ME: ("instantiated", "initializationMode", "eventMode", "continuousTimeMode", "terminated", "error"),
    CS: ("instantiated", "initializationMode", "stepMode", "terminated", "error"),
}


class Inst3:
    """One FMI 3.0 instance made through the raw C ABI."""

    def __init__(self, lib, token, interface=CS, logging_on=False):
        self.lib, self.interface = lib, interface
        self.number = next(_numbers)
        env = P(self.number)
        if interface == ME:
            self.c = lib.fmi3InstantiateModelExchange(
                b"misuse3", token.encode(), None, False, logging_on, env, LOGGER
            )
        else:
            self.c = lib.fmi3InstantiateCoSimulation(
                b"misuse3", token.encode(), None, False, logging_on, False, False, None, 0, env, LOGGER, None
            )
        assert self.c, f"instantiation failed: {self.all_logged()}"
        self.freed = False
        self.time = 0.0
        self.saved = None
        self.mark()

    def mark(self):
        self._mark = len(MESSAGES3)

    def logged(self):
        return [m for m in MESSAGES3[self._mark :] if m[0] == self.number]

    def all_logged(self):
        return [m[3] for m in MESSAGES3 if m[0] == self.number]

    def free(self):
        if not self.freed:
            if self.saved is not None:
                self.lib.fmi3FreeFMUState(self.c, C.byref(self.saved))
            self.lib.fmi3FreeInstance(self.c)
            self.freed = True

    # -- lifecycle
    def enter(self, start=0.0, stop=10.0):
        return self.lib.fmi3EnterInitializationMode(self.c, False, 0.0, start, True, stop)

    def exit(self):
        return self.lib.fmi3ExitInitializationMode(self.c)

    def step(self, h, at=None):
        flags = bools(3)
        last = D(-1.0)
        status = self.lib.fmi3DoStep(
            self.c,
            self.time if at is None else at,
            h,
            True,
            C.byref(flags, 0),
            C.byref(flags, 1),
            C.byref(flags, 2),
            C.byref(last),
        )
        if status == OK:
            self.time = last.value
        return status

    def nx(self):
        n = SIZE(0)
        assert self.lib.fmi3GetNumberOfContinuousStates(self.c, C.byref(n)) == OK
        return n.value

    def euler(self, h, n):
        """n explicit Euler steps of h in Continuous-Time Mode (the time and the states move)."""
        nx = self.nx()
        x, dx = doubles(*[0.0] * nx), doubles(*[0.0] * nx)
        for _ in range(n):
            assert self.lib.fmi3GetContinuousStates(self.c, x, nx) == OK
            assert self.lib.fmi3GetContinuousStateDerivatives(self.c, dx, nx) == OK
            self.time += h
            assert self.lib.fmi3SetTime(self.c, self.time) == OK
            assert (
                self.lib.fmi3SetContinuousStates(self.c, doubles(*[a + h * b for a, b in zip(x, dx)]), nx)
                == OK
            )

    def get_float64(self, vrs, n_values=None):
        n = len(vrs) if n_values is None else n_values
        out = doubles(*[math.nan] * n)
        return self.lib.fmi3GetFloat64(self.c, uints(*vrs), len(vrs), out, n), list(out)

    def get_state(self):
        s = P()
        return self.lib.fmi3GetFMUState(self.c, C.byref(s)), s

    def serialize(self, s):
        size = SIZE()
        assert self.lib.fmi3SerializedFMUStateSize(self.c, s, C.byref(size)) == OK
        buf = C.create_string_buffer(size.value)
        assert self.lib.fmi3SerializeFMUState(self.c, s, buf, size.value) == OK
        return buf.raw

    def deserialize(self, data):
        s = P()
        buf = C.create_string_buffer(bytes(data), len(data))
        return self.lib.fmi3DeserializeFMUState(self.c, buf, len(data), C.byref(s)), s

    def free_state(self, s):
        return self.lib.fmi3FreeFMUState(self.c, C.byref(s))

    def save(self):
        """Keeps an FMU state of the present moment in self.saved (freed with the instance)."""
        if self.saved is not None:
            assert self.free_state(self.saved) == OK
        status, self.saved = self.get_state()
        assert status == OK, self.all_logged()


def bring_to(inst, state):
    """Puts a fresh instance into `state` with valid calls, and keeps an FMU
    state of the last moment before it in inst.saved (for the error state: of
    the moment before the error). Model Exchange's Continuous-Time Mode is
    reached after ten Euler steps of 10 ms (t = 0.1 s); Co-Simulation's Step
    Mode after four steps of 0.25 s (t = 1 s); Terminated from there; the
    error state by an unknown value reference read there."""
    if state != "error":
        _advance(inst, state)
        inst.save()
        return
    _advance(inst, "continuousTimeMode" if inst.interface == ME else "stepMode")
    inst.save()
    status, _ = inst.get_float64([UNKNOWN_VR])
    assert status == ERROR


def _advance(inst, state):
    order = STATES[inst.interface]
    if state not in order:
        raise ValueError(state)
    target = order.index(state)
    if target >= 1:
        assert inst.enter() == OK
    if target >= 2:
        assert inst.exit() == OK
        if inst.interface == CS:
            for _ in range(4):
                assert inst.step(0.25) == OK
            assert inst.time == 1.0
    if inst.interface == ME and target >= 3:
        assert inst.lib.fmi3EnterContinuousTimeMode(inst.c) == OK
        inst.euler(0.01, 10)
    if state == "terminated":
        assert inst.lib.fmi3Terminate(inst.c) == OK
