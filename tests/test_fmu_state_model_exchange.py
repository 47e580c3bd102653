"""FMU states of Model Exchange instances (canGetAndSetFMUstate,
canSerializeFMUstate in <ModelExchange>), through fmpy's FMU2Model: a state
taken in continuous-time mode or in event mode and restored continues the
host's integration bit for bit, in the same instance and, through bytes, in a
fresh one; a Model Exchange state is refused by a Co-Simulation instance and
the other way round, with a message that says why.

The host is a fixed-step classical Runge-Kutta solver (RK4, 1 ms) written
here, that stops at the time event the FMU announces (the rear tyre's entry,
fmi2EventInfo.nextEventTime) and runs the event iteration there, as FMI 2.0
section 3.2.3 prescribes. Two runs from the same state make the same calls,
so their results must be equal to the last bit.

The companion of tests/test_fmu_state.py (Co-Simulation); known findings are
strict xfails with their reason, as in tests/test_misuse_model_exchange.py.
"""

from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model, FMU2Slave

from mrbd import fmi_logging
from support.fmu_state import assert_bit_identical

STEP = 1e-3  # s, the host's RK4 step
SAVE_AT = 0.2  # s, before the rear tyre's entry (at 0.405 s with the default speed)
STOP = 0.6  # s, after it


def pointer(a):
    return a.ctypes.data_as(POINTER(c_double))


class Host:
    """One ME instance driven by a fixed-step RK4 host solver."""

    def __init__(self, unzipdir, model_description, name):
        md = model_description
        self.md = md
        self.name = name
        self.nx = len(md.derivatives)
        self.outputs = [
            v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"
        ]
        self.fmu = FMU2Model(
            guid=md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.modelExchange.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=fmi_logging.callbacks())
        self.x = np.zeros(self.nx)
        self.dx = np.zeros(self.nx)
        self.time = 0.0
        self.next_event = None
        self.freed = False

    def messages(self):
        return fmi_logging.messages_of(self.name)

    def to_event_mode(self):
        """Initialised: event mode at the start time."""
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def initialize(self):
        self.to_event_mode()
        self.event_iteration()
        self.fmu.enterContinuousTimeMode()

    def to_the_event(self):
        """Integrates exactly to the announced time event and enters event mode there."""
        te = self.next_event
        self.run(te - 0.003)
        self.rk4_step(te - self.time)
        self.fmu.enterEventMode()
        return te

    def serialized_state(self):
        s = self.fmu.getFMUstate()
        data = self.fmu.serializeFMUstate(s)
        self.fmu.freeFMUstate(s)
        return data

    def event_iteration(self):
        while True:
            needed, terminate, _, _, defined, when = self.fmu.newDiscreteStates()
            assert not terminate
            if not needed:
                break
        self.next_event = when if defined else None

    def read_states(self):
        self.fmu.getContinuousStates(pointer(self.x), self.nx)

    def rhs(self, t, x):
        self.fmu.setTime(t)
        self.fmu.setContinuousStates(pointer(np.ascontiguousarray(x)), self.nx)
        self.fmu.getDerivatives(pointer(self.dx), self.nx)
        return self.dx.copy()

    def rk4_step(self, h):
        t, x = self.time, self.x.copy()
        k1 = self.rhs(t, x)
        k2 = self.rhs(t + h / 2, x + h / 2 * k1)
        k3 = self.rhs(t + h / 2, x + h / 2 * k2)
        k4 = self.rhs(t + h, x + h * k3)
        self.x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        self.time = t + h
        self.fmu.setTime(self.time)
        self.fmu.setContinuousStates(pointer(self.x), self.nx)

    def run(self, stop, h=STEP):
        """Integrates to `stop`, handling the time event on the way; returns
        one row per step: time, states, derivatives and every output."""
        self.read_states()
        rows = []
        while self.time < stop - 1e-12:
            target = min(self.time + h, stop)
            at_event = self.next_event is not None and self.next_event <= target
            if at_event:
                target = self.next_event
            self.rk4_step(target - self.time)
            if at_event:
                self.fmu.enterEventMode()
                self.event_iteration()
                self.fmu.enterContinuousTimeMode()
                self.read_states()  # valuesOfContinuousStatesChanged is false, but a host may read them
            self.fmu.getDerivatives(pointer(self.dx), self.nx)
            rows.append(np.concatenate([[self.time], self.x, self.dx, self.fmu.getReal(self.outputs)]))
        return np.array(rows)

    def free(self):
        if not self.freed:
            self.fmu.freeInstance()
            self.freed = True


@pytest.fixture
def make_host(unzipdir, model_description):
    made = []

    def make(name):
        h = Host(unzipdir, model_description, name)
        made.append(h)
        return h

    yield make
    for h in made:
        h.free()


def started(make_host, name):
    h = make_host(name)
    h.initialize()
    return h


def assert_moves(run, host):
    """The run is no trivial comparison: the battery moves and the event lies inside it."""
    z = run[:, 1 + [d.variable.derivative.name for d in host.md.derivatives].index("battery.z")]
    assert np.ptp(z) > 1e-4
    assert run[0, 0] < 0.405 < run[-1, 0]


def restore(host, state, time, next_event):
    host.fmu.setFMUstate(state)
    host.time = time
    host.next_event = next_event


def test_continuous_time_state_replays_bit_identically(make_host):
    h = started(make_host, "me-replay")
    h.run(SAVE_AT)
    t, te = h.time, h.next_event
    s = h.fmu.getFMUstate()
    first = h.run(STOP)
    assert_moves(first, h)
    for _ in range(2):  # a state can be restored more than once
        restore(h, s, t, te)
        assert_bit_identical(h.run(STOP), first)
    h.fmu.freeFMUstate(s)


def test_event_mode_state_replays_bit_identically(make_host):
    """A state taken in event mode at the time event, before the event
    iteration: restored, the iteration reports the same, and the run after it
    is the same."""
    h = started(make_host, "me-event-replay")
    h.run(SAVE_AT)
    te = h.to_the_event()
    s = h.fmu.getFMUstate()
    h.event_iteration()
    assert h.next_event is None  # the one time event is handled
    h.fmu.enterContinuousTimeMode()
    first = h.run(STOP)
    restore(h, s, te, te)
    h.event_iteration()
    assert h.next_event is None
    h.fmu.enterContinuousTimeMode()
    assert_bit_identical(h.run(STOP), first)
    h.fmu.freeFMUstate(s)


def test_state_from_event_mode_at_the_start_serialises_into_a_fresh_instance(make_host):
    """Right after initialisation (event mode at the start time)."""
    h = make_host("me-start-source")
    h.to_event_mode()
    data = h.serialized_state()
    h.event_iteration()
    h.fmu.enterContinuousTimeMode()
    first = h.run(STOP)

    fresh = make_host("me-start-target")  # instantiated only
    s = fresh.fmu.deSerializeFMUstate(data)
    fresh.fmu.setFMUstate(s)
    assert fresh.fmu.serializeFMUstate(s) == data  # the bytes round-trip exactly
    fresh.fmu.freeFMUstate(s)
    fresh.event_iteration()
    fresh.fmu.enterContinuousTimeMode()
    assert_bit_identical(fresh.run(STOP), first)


def test_continuous_time_state_serialises_into_a_fresh_instance(make_host):
    h = started(make_host, "me-ct-bytes-source")
    h.run(SAVE_AT)
    t, te = h.time, h.next_event
    data = h.serialized_state()
    first = h.run(STOP)
    fresh = make_host("me-ct-bytes-target")
    s = fresh.fmu.deSerializeFMUstate(data)
    fresh.fmu.setFMUstate(s)
    fresh.fmu.freeFMUstate(s)
    fresh.time, fresh.next_event = t, te
    assert_bit_identical(fresh.run(STOP), first)


def test_event_mode_state_at_the_event_serialises_into_a_fresh_instance(make_host):
    h = started(make_host, "me-event-bytes-source")
    te = h.to_the_event()
    data = h.serialized_state()
    h.event_iteration()
    h.fmu.enterContinuousTimeMode()
    first = h.run(STOP)
    fresh = make_host("me-event-bytes-target")
    s = fresh.fmu.deSerializeFMUstate(data)
    fresh.fmu.setFMUstate(s)
    fresh.fmu.freeFMUstate(s)
    fresh.time, fresh.next_event = te, te
    fresh.event_iteration()
    fresh.fmu.enterContinuousTimeMode()
    assert_bit_identical(fresh.run(STOP), first)


def test_restore_after_an_error_continues(make_host):
    """fmi2Error (a state vector of the wrong length) puts the instance in the
    error state; the standard's way out is a state saved before."""
    h = started(make_host, "me-after-error")
    h.run(SAVE_AT)
    t, te = h.time, h.next_event
    s = h.fmu.getFMUstate()
    first = h.run(STOP)
    with pytest.raises(FMICallException):
        h.fmu.setContinuousStates(pointer(h.x), h.nx - 1)
    assert any("fmi2SetContinuousStates: x has" in m for m in h.messages())
    with pytest.raises(FMICallException):  # the error state: the host's calls are refused
        h.fmu.setTime(t)
    restore(h, s, t, te)
    assert_bit_identical(h.run(STOP), first)
    h.fmu.freeFMUstate(s)


# -- across interfaces -----------------------------------------------------------------


@pytest.fixture
def cs_instance(unzipdir, model_description):
    md = model_description
    name = "cs-target"
    cs = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    cs.instantiate(callbacks=fmi_logging.callbacks())
    cs.setupExperiment(startTime=0.0)
    cs.enterInitializationMode()
    cs.exitInitializationMode()
    cs.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    yield cs, name
    cs.freeInstance()


OTHER_INTERFACE = "fmi2SetFMUstate: the state was taken from an instance of the other interface"


def refused_by_the_other_interface(target, name, state=None, data=None):
    """Restoring a state of the other interface fails, with a message saying so;
    the target instance is then in the error state and can be reset."""
    before = len(fmi_logging.messages_of(name))
    with pytest.raises(FMICallException):
        if data is not None:
            state = target.deSerializeFMUstate(data)
        target.setFMUstate(state)
    new = fmi_logging.messages_of(name)[before:]
    assert any(OTHER_INTERFACE in m for m in new), new
    if data is not None:
        target.freeFMUstate(state)
    target.reset()


def test_a_model_exchange_state_is_refused_by_a_co_simulation_instance(make_host, cs_instance):
    cs, name = cs_instance
    h = started(make_host, "me-source")
    h.run(SAVE_AT)
    s = h.fmu.getFMUstate()
    # In memory (one process, two instances) and as bytes (taken right after initialisation,
    # the one without a time step since).
    refused_by_the_other_interface(cs, name, state=s)
    h.fmu.freeFMUstate(s)
    fresh = make_host("me-start")
    fresh.to_event_mode()
    refused_by_the_other_interface(cs, name, data=fresh.serialized_state())


def test_a_co_simulation_state_is_refused_by_a_model_exchange_instance(make_host, cs_instance):
    cs, _ = cs_instance
    s = cs.getFMUstate()
    data = cs.serializeFMUstate(s)
    h = started(make_host, "me-target")
    state = h.fmu.deSerializeFMUstate(data)
    before = len(h.messages())
    with pytest.raises(FMICallException):
        h.fmu.setFMUstate(state)
    assert any(OTHER_INTERFACE in m for m in h.messages()[before:]), h.messages()
    h.fmu.freeFMUstate(state)
    cs.freeFMUstate(s)
