"""ecos (through ecospy) on the FMU's default experiment (the full car, the pack and the body: their
first 2 s, the pack driven by common.inputs_of).

Usage: python run_ecos.py FMU OUT.npz
ecos writes its log to stdout as "[timestamp] [ecos] [level] text".

The FMU runs in-process: ecos's own CSV writer (and the `ecos simulate`
command) print only six decimals, too few to compare to 1e-9 of the peak, so
the outputs are read with get_real after each step instead.
"""

import sys

from common import STEP, inputs_of, save_result, scenario_of
from ecospy import EcosLib, EcosSimulation, EcosSimulationStructure

INSTANCE = "car"


def simulate(fmu_path):
    stop_time, outputs = scenario_of(fmu_path)
    # "debug", because ecos relays the FMU's own messages, errors included
    # ("fmi2Error fmi2SetReal: ..."), at its debug level: "info" would hide them.
    EcosLib.set_log_level("debug")
    print(f"ecos library {EcosLib.version()}", flush=True)
    with EcosSimulationStructure() as structure:
        structure.add_model(INSTANCE, str(fmu_path))
        with EcosSimulation(structure=structure, step_size=STEP) as sim:
            # No parameter set: the FMU's own start values are the scenario.
            assert sim.init(), f"init failed: {EcosLib.get_last_error()}"
            names, values = inputs_of(fmu_path)

            def set_inputs(k):
                for j, name in enumerate(names):
                    sim.set_real(f"{INSTANCE}::{name}", float(values[k, j]))

            # With inputs, the first sample is at 1 ms: at 0, ecos returns the outputs it read at
            # initialisation, before any input was set (those that depend on the inputs directly are
            # then 0).
            times, rows = ([], []) if names else ([sim.get_time()], [read_outputs(sim, outputs)])
            for k in range(round(stop_time / STEP)):
                set_inputs(k)
                times.append(sim.step(1))
                rows.append(read_outputs(sim, outputs))
            sim.terminate()
    columns = {name: [row[i] for row in rows] for i, name in enumerate(outputs)}
    return times, columns


def read_outputs(sim, outputs):
    return [sim.get_real(f"{INSTANCE}::{name}") for name in outputs]


if __name__ == "__main__":
    fmu, out = sys.argv[1:3]
    save_result(out, *simulate(fmu))
