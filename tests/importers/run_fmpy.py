"""fmpy's simulate_fmu on the FMU's default experiment: the reference result.

Usage: python run_fmpy.py FMU OUT.npz
fmpy's default logger prints the FMU's messages as "[WARNING] ...", "[ERROR] ...".
"""

import sys

from common import N_STEPS, OUTPUTS, STEP, STOP_TIME, save_result
from fmpy import simulate_fmu


def simulate(fmu_path):
    # No start values: the FMU's own defaults are the scenario.
    result = simulate_fmu(
        str(fmu_path), start_time=0.0, stop_time=STOP_TIME, output_interval=STEP, output=list(OUTPUTS)
    )
    assert len(result) == N_STEPS + 1, len(result)
    return result["time"], {name: result[name] for name in OUTPUTS}


if __name__ == "__main__":
    fmu, out = sys.argv[1:3]
    save_result(out, *simulate(fmu))
