"""OSP libcosim (through libcosimpy) on the FMU's default experiment (the full car, the pack and
the body: their first 2 s, the pack driven by common.inputs_of).

Usage: python run_libcosim.py FMU OUT.npz
libcosim writes its log (and the FMU's messages, relayed by FMI Library) to
stdout as "[timestamp] [thread] [level] text".
"""

import sys

from common import STEP, inputs_of, save_result, scenario_of
from libcosimpy.CosimEnums import CosimExecutionState
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NANOSECONDS = 1_000_000_000  # libcosim's time unit


def value_references(execution, slave, outputs):
    by_name = {v.name.decode(): v.reference for v in execution.slave_variables(slave)}
    missing = [n for n in outputs if n not in by_name]
    assert not missing, f"libcosim does not see the outputs {missing}"
    return [by_name[n] for n in outputs]


def simulate(fmu_path):
    stop_time, outputs = scenario_of(fmu_path)
    # INFO and above: every warning and error is kept, but not the debug
    # trace of each FMI call and the FMU's one logAll line per step.
    log_output_level(CosimLogLevel.INFO)
    execution = CosimExecution.from_step_size(step_size=round(STEP * NANOSECONDS))
    slave = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name="car"))
    assert slave >= 0, "libcosim could not load the FMU"
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    refs = value_references(execution, slave, outputs)
    names, values = inputs_of(fmu_path)
    if names:
        # The inputs through an override manipulator, set before each step (libcosim applies them
        # when it steps).
        manipulator = CosimManipulator.create_override()
        assert execution.add_manipulator(manipulator)
        input_refs = value_references(execution, slave, names)

    # No initial values: the FMU's own start values are the scenario. libcosim
    # initialises the FMU in its first step, so the first sample is at 1 ms.
    times, rows = [], []
    for k in range(round(stop_time / STEP)):
        if names:
            assert manipulator.slave_real_values(slave, input_refs, [float(v) for v in values[k]])
        assert execution.step(1), f"step failed: {execution.status()}"
        times.append(execution.status().current_time / NANOSECONDS)
        rows.append(observer.last_real_values(slave, refs))
    status = execution.status()
    assert status.state != CosimExecutionState.ERROR.value and status.error_code == 0, status
    columns = {name: [row[i] for row in rows] for i, name in enumerate(outputs)}
    return times, columns


if __name__ == "__main__":
    fmu, out = sys.argv[1:3]
    save_result(out, *simulate(fmu))
