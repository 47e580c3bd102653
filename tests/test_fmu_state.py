"""FMU states (canGetAndSetFMUstate, canSerializeFMUstate): a restored state
replays the run bit for bit, in the same instance, in a fresh instance, and in
another process; states taken before initialisation and tunable changes after
a restore behave as a fresh run would.

Stepping is done by mrbd.fmu_driver.Driver (fmpy's FMU2Slave with the one shared
logger of mrbd.fmi_logging); communication points are t0 + n*h, so
two runs from the same state see exactly the same calls.
"""

import subprocess
import sys
import textwrap
from ctypes import byref

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from support.fmu_state import assert_bit_identical

STEP = 1e-3
LAST_SUCCESSFUL_TIME = 2


@pytest.fixture(scope="module")
def outputs(model_description):
    return [v.name for v in model_description.modelVariables if v.causality == "output" and v.type == "Real"]


def table(result, names):
    """A run as one array: time, then the outputs in `names` order."""
    return np.column_stack([result["time"]] + [result[n] for n in names])


def assert_not_trivial(run, outputs):
    z = run[:, 1 + outputs.index("battery.z")]
    assert np.ptp(z) > 1e-4, "the battery hardly moves: the comparison would prove little"


def run_to(d, stop, outputs):
    return table(d.run(stop, STEP, outputs), outputs)


def started(make_instance, name, values=None):
    d = make_instance(name)
    d.initialize(values or {})
    return d


def test_replay_after_restore_is_bit_identical(make_instance, outputs):
    d = started(make_instance, "replay")
    run_to(d, 5.0, outputs)
    t5 = d.time
    s = d.fmu.getFMUstate()
    first = run_to(d, 10.0, outputs)
    assert_not_trivial(first, outputs)
    for _ in range(2):  # a state can be restored more than once
        d.fmu.setFMUstate(s)
        assert d.fmu.getRealStatus(LAST_SUCCESSFUL_TIME) == t5
        d.time = t5
        again = run_to(d, 10.0, outputs)
        assert_bit_identical(again, first)
    d.fmu.freeFMUstate(s)


def test_get_fmu_state_into_an_existing_state_overwrites_it(make_instance, outputs):
    d = started(make_instance, "overwrite")
    run_to(d, 2.0, outputs)
    s = d.fmu.getFMUstate()
    run_to(d, 5.0, outputs)
    t5 = d.time
    # The standard lets the importer pass a state to be overwritten.
    d.fmu.fmi2GetFMUstate(d.fmu.component, byref(s))
    first = run_to(d, 7.0, outputs)
    d.fmu.setFMUstate(s)
    assert d.fmu.getRealStatus(LAST_SUCCESSFUL_TIME) == t5
    d.time = t5
    assert_bit_identical(run_to(d, 7.0, outputs), first)
    d.fmu.freeFMUstate(s)


def saved_at_five_seconds(make_instance, outputs, name, values=None):
    """(serialized state at t = 5 s, that time, the run from 5 to 10 s)."""
    d = started(make_instance, name, values)
    run_to(d, 5.0, outputs)
    s = d.fmu.getFMUstate()
    data = d.fmu.serializeFMUstate(s)
    d.fmu.freeFMUstate(s)
    t5 = d.time
    return data, t5, run_to(d, 10.0, outputs)


def test_serialized_state_continues_in_a_fresh_instance(make_instance, outputs):
    data, t5, first = saved_at_five_seconds(make_instance, outputs, "serialize-source")
    assert_not_trivial(first, outputs)
    fresh = make_instance("serialize-target")  # instantiated only: no setup, no initialisation
    s = fresh.fmu.deSerializeFMUstate(data)
    fresh.fmu.setFMUstate(s)
    # The bytes round-trip exactly.
    assert fresh.fmu.serializeFMUstate(s) == data
    assert fresh.fmu.getRealStatus(LAST_SUCCESSFUL_TIME) == t5
    fresh.time = t5
    assert_bit_identical(run_to(fresh, 10.0, outputs), first)
    fresh.fmu.freeFMUstate(s)


def test_deserialize_into_an_existing_state_overwrites_it(make_instance, outputs):
    data, t5, first = saved_at_five_seconds(make_instance, outputs, "deserialize-overwrite-source")
    d = started(make_instance, "deserialize-overwrite-target", {"speed": 30 / 3.6})
    run_to(d, 1.0, outputs)
    s = d.fmu.getFMUstate()  # a state of this instance at 1 s, 30 km/h
    d.fmu.deSerializeFMUstate(data, state=s)
    d.fmu.setFMUstate(s)
    d.time = t5
    assert_bit_identical(run_to(d, 10.0, outputs), first)
    d.fmu.freeFMUstate(s)


OTHER_PROCESS = textwrap.dedent(
    """
    import sys
    from pathlib import Path

    unzipdir, state_file, out_file, t_hex, stop, step, *names = sys.argv[1:]
    import numpy as np
    from fmpy import read_model_description
    from mrbd.fmu_driver import Driver

    md = read_model_description(unzipdir)
    d = Driver(unzipdir, md, name="other-process")
    s = d.fmu.deSerializeFMUstate(Path(state_file).read_bytes())
    d.fmu.setFMUstate(s)
    d.time = float.fromhex(t_hex)
    r = d.run(float(stop), float(step), names)
    np.save(out_file, np.column_stack([r["time"]] + [r[n] for n in names]))
    d.fmu.freeFMUstate(s)
    d.free()
    """
)


def test_serialized_state_continues_in_another_process(make_instance, outputs, unzipdir, tmp_path):
    data, t5, first = saved_at_five_seconds(make_instance, outputs, "other-process-source")
    state_file = tmp_path / "state.bin"
    state_file.write_bytes(data)
    script = tmp_path / "continue_state.py"
    script.write_text(OTHER_PROCESS)
    out_file = tmp_path / "continued.npy"
    done = subprocess.run(
        [
            sys.executable,
            str(script),
            str(unzipdir),
            str(state_file),
            str(out_file),
            t5.hex(),
            "10.0",
            repr(STEP),
            *outputs,
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, f"the other process failed:\n{done.stdout}\n{done.stderr}"
    assert_bit_identical(np.load(out_file), first)


def test_state_taken_before_initialisation(make_instance, outputs):
    values = {"speed": 10 / 3.6, "current": 1.0}
    d = make_instance("before-init")
    d.set_values(values)
    s0 = d.fmu.getFMUstate()  # state "instantiated", with the two parameters set
    data0 = d.fmu.serializeFMUstate(s0)
    d.initialize({})
    first = run_to(d, 2.0, outputs)
    assert_not_trivial(first, outputs)

    # Restored from stepComplete: back to "instantiated" (setupExperiment is
    # allowed again) with the parameters of the saved state.
    d.fmu.setFMUstate(s0)
    d.initialize({})
    assert_bit_identical(run_to(d, 2.0, outputs), first)

    # After a reset and other parameters, the state brings its own back.
    d.fmu.reset()
    d.set_values({"speed": 30 / 3.6, "current": 0.5, "mount": 1})
    d.fmu.setFMUstate(s0)
    d.initialize({})
    assert list(d.get(["speed", "current"])) == [10 / 3.6, 1.0]
    assert_bit_identical(run_to(d, 2.0, outputs), first)
    d.fmu.freeFMUstate(s0)

    # The same through bytes, in a fresh instance.
    fresh = make_instance("before-init-target")
    s = fresh.fmu.deSerializeFMUstate(data0)
    fresh.fmu.setFMUstate(s)
    fresh.initialize({})
    assert_bit_identical(run_to(fresh, 2.0, outputs), first)
    fresh.fmu.freeFMUstate(s)


def test_before_initialisation_a_restored_state_cannot_step(make_instance):
    d = make_instance("before-init-no-step")
    s0 = d.fmu.getFMUstate()
    d.initialize({})
    d.step(0.1)
    d.fmu.setFMUstate(s0)
    with pytest.raises(FMICallException):
        d.fmu.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.1)
    assert "fmi2DoStep: illegal call in state instantiated" in d.messages()
    d.fmu.freeFMUstate(s0)


def test_tunable_current_after_restore(make_instance, outputs):
    d = started(make_instance, "current-after-restore")
    run_to(d, 5.0, outputs)
    t5 = d.time
    s5 = d.fmu.getFMUstate()
    data5 = d.fmu.serializeFMUstate(s5)
    at_2A = run_to(d, 10.0, outputs)

    def from_five(current=None):
        d.fmu.setFMUstate(s5)
        d.time = t5
        if current is not None:
            d.set(current=current)
        return run_to(d, 10.0, outputs)

    at_half = from_five(0.5)
    col = 1 + outputs.index("mount.front.current")
    assert np.all(at_half[:, col] == 0.5) and np.all(at_2A[:, col] == 2.0)
    z = 1 + outputs.index("battery.z")
    assert not np.array_equal(at_half[:, z], at_2A[:, z]), "the current had no effect"
    # Bit-identical replays of both branches; the restore brings back 2 A.
    assert_bit_identical(from_five(0.5), at_half)
    assert_bit_identical(from_five(), at_2A)
    assert list(d.get(["current"])) == [2.0]
    # Setting the saved value itself changes nothing.
    assert_bit_identical(from_five(2.0), at_2A)
    d.fmu.freeFMUstate(s5)

    # The same change after deserialising into a fresh instance.
    fresh = make_instance("current-after-restore-target")
    s = fresh.fmu.deSerializeFMUstate(data5)
    fresh.fmu.setFMUstate(s)
    fresh.time = t5
    fresh.set(current=0.5)
    assert_bit_identical(run_to(fresh, 10.0, outputs), at_half)
    fresh.fmu.freeFMUstate(s)


def test_restore_after_terminate_and_after_an_error(make_instance, outputs):
    d = started(make_instance, "restore-after")
    run_to(d, 5.0, outputs)
    t5 = d.time
    s5 = d.fmu.getFMUstate()
    first = run_to(d, 10.0, outputs)

    d.fmu.terminate()
    d.fmu.setFMUstate(s5)
    d.time = t5
    assert_bit_identical(run_to(d, 10.0, outputs), first)

    # fmi2Error (a wrong communication point) puts the instance in the error
    # state; the standard's way out is a state saved before.
    with pytest.raises(FMICallException):
        d.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=STEP)
    assert any("does not match the instance's time" in m for m in d.messages())
    d.fmu.setFMUstate(s5)
    d.time = t5
    assert_bit_identical(run_to(d, 10.0, outputs), first)
    d.fmu.freeFMUstate(s5)
