"""A raw Model Exchange instance through the FMI 2.0 C ABI (MEInst, on top of
support.fmi2_abi.Inst) and what it needs to know of the FMU (Model), for
tests/test_misuse_model_exchange.py and test_fuzz_model_exchange.py."""

import ctypes as C
from dataclasses import dataclass

from fmpy.fmi2 import fmi2EventInfo

from support.fmi2_abi import MODEL_EXCHANGE, OK, Inst, doubles

SENTINEL = -12345.678  # fills output buffers, to see what a refused call wrote


@dataclass(frozen=True)
class Model:
    """What the cases need to know of the FMU, from its modelDescription.xml."""

    identifier: str
    nx: int
    states: tuple  # state names, in the order of <Derivatives>
    derivatives: tuple  # the derivatives' names, same order
    nominals: tuple
    vr: dict  # name -> value reference
    start: dict  # name -> start value
    n_event_indicators: int
    outputs: tuple  # value references of every Real output

    def index(self, state):
        return self.states.index(state)


def model_of(md):
    """The Model of an fmpy model description."""
    states = [d.variable.derivative for d in md.derivatives]
    variables = md.modelVariables
    return Model(
        identifier=md.modelExchange.modelIdentifier,
        nx=len(states),
        states=tuple(s.name for s in states),
        derivatives=tuple(d.variable.name for d in md.derivatives),
        nominals=tuple(float(s.nominal) if s.nominal is not None else 1.0 for s in states),
        vr={v.name: v.valueReference for v in variables},
        start={v.name: float(v.start) for v in variables if v.start is not None},
        n_event_indicators=md.numberOfEventIndicators,
        outputs=tuple(v.valueReference for v in variables if v.causality == "output" and v.type == "Real"),
    )


class MEInst(Inst):
    """An instance instantiated for Model Exchange, with the ME calls."""

    def __init__(self, lib, guid, model, tag="me", **kwargs):
        super().__init__(lib, guid, tag, fmu_type=kwargs.pop("fmu_type", MODEL_EXCHANGE), **kwargs)
        self.m = model
        self.time = 0.0

    def vrs(self, *names):
        return [self.m.vr[n] for n in names]

    def new_discrete_states(self, info=None):
        info = fmi2EventInfo() if info is None else info
        return self.lib.fmi2NewDiscreteStates(self.c, C.byref(info)), info

    def enter_event_mode(self):
        return self.lib.fmi2EnterEventMode(self.c)

    def enter_continuous_time_mode(self):
        return self.lib.fmi2EnterContinuousTimeMode(self.c)

    def completed_integrator_step(self):
        enter, terminate = C.c_int(7), C.c_int(7)
        status = self.lib.fmi2CompletedIntegratorStep(self.c, 1, C.byref(enter), C.byref(terminate))
        return status, enter.value, terminate.value

    def set_time(self, t):
        status = self.lib.fmi2SetTime(self.c, t)
        if status == OK:
            self.time = t
        return status

    def set_states(self, x, n=None):
        return self.lib.fmi2SetContinuousStates(self.c, doubles(*x), len(x) if n is None else n)

    def _vector(self, function, n=None, size=None):
        n = self.m.nx if n is None else n
        out = doubles(*([SENTINEL] * (n if size is None else size)))
        return getattr(self.lib, function)(self.c, out, n), list(out)

    def get_derivatives(self, n=None, size=None):
        return self._vector("fmi2GetDerivatives", n, size)

    def get_states(self, n=None, size=None):
        return self._vector("fmi2GetContinuousStates", n, size)

    def get_nominals(self, n=None, size=None):
        return self._vector("fmi2GetNominalsOfContinuousStates", n, size)

    def get_outputs(self):
        return self.get_real(list(self.m.outputs))


def valid_states(model):
    """A finite state vector near rest: half a nominal value each."""
    return [0.5 * n for n in model.nominals]
