"""fmpy's simulate_fmu on the FMU's default experiment (the full car, the pack and the body: their
first 2 s, the pack driven by common.inputs_of): the reference result.

Usage: python run_fmpy.py FMU OUT.npz
fmpy's default logger prints the FMU's messages as "[WARNING] ...", "[ERROR] ...".
"""

import sys

from common import STEP, input_signals, save_result, scenario_of
from fmpy import simulate_fmu


def simulate(fmu_path):
    stop_time, outputs = scenario_of(fmu_path)
    # No start values: the FMU's own defaults are the scenario.
    result = simulate_fmu(
        str(fmu_path),
        start_time=0.0,
        stop_time=stop_time,
        output_interval=STEP,
        output=list(outputs),
        input=input_signals(fmu_path, stop_time),
    )
    assert len(result) == round(stop_time / STEP) + 1, len(result)
    return result["time"], {name: result[name] for name in outputs}


if __name__ == "__main__":
    fmu, out = sys.argv[1:3]
    save_result(out, *simulate(fmu))
