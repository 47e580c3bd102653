"""Model Exchange against Co-Simulation, for the three FMUs under fmpy: the
cases of tests/test_model_exchange.py and the README's agreement table.

Each case runs the same FMU twice: as Co-Simulation with a tight internal
tolerance (solver.tolerance 1e-10, the accurate side) and as Model Exchange
under fmpy's CVode (rtol 1e-10), and reports the worst max |CS - ME| / peak
|CS| over all outputs.

Inputs are given to both interfaces as the same staircase, held for 10 ms:
fmpy 0.3.32 applies Model Exchange inputs only at its output points, never
inside CVode's right-hand side, so an input that changes between steps must
do so at an input event (a repeated time stamp), where fmpy restarts CVode.
In Model Exchange the FMU holds an input at the value set last; the
Co-Simulation loop here sets the same staircase at every step with a zero
input derivative, which holds it there too (without one, a position input
would be extrapolated with its velocity input). Model Exchange records the
rear tyre's entry (a time event) twice; the row after the event is the one
compared (Co-Simulation reports the right limit there too). Events between
output points (a bump's ends, the tyres' contact changes, which are state
events) add rows off the grid: those are left out.

Run:    .venv/bin/python -m mrbd_validation.model_exchange_agreement [FMU folder]   (about a minute)
"""

import sys
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from mrbd import fmi_logging, paths

CS_TOLERANCE = 1e-10  # solver.tolerance of the Co-Simulation run, the accurate side
ME_RTOL = 1e-10
PAPER = [(kmh, mount) for kmh in (10, 20, 30) for mount in ("bolted", "mre_1A", "mre_2A")]


def start_values(mount, kmh):
    values = {"speed": kmh / 3.6}
    if mount == "bolted":
        values["mount"] = 1
    else:
        values.update({"mount": 2, "current": 1.0 if mount == "mre_1A" else 2.0})
    return values


def outputs_of(path):
    return [
        v.name
        for v in read_model_description(str(path)).modelVariables
        if v.causality == "output" and v.type in ("Real", "Float64")
    ]


def after_events(result, interval=1e-3):
    """The rows on the output grid (`interval`), after any event there: fmpy also records each
    event off the grid (a bump's end, a tyre's contact change: the state events of the contact
    indicators) as two rows, and each event on it as two rows at the same time; the first of
    two rows at one time is dropped (before the event)."""
    t = result["time"]
    steps = t / interval
    result = result[np.abs(steps - np.round(steps)) < 1e-6]
    t = result["time"]
    return result[np.r_[t[1:] != t[:-1], True]]


def disagreement(cs, me, names):
    """Worst max |CS - ME| / peak |CS| over the outputs, and which output."""
    worst = (0.0, "")
    for n in names:
        peak = np.max(np.abs(cs[n]))
        if peak > 0:
            worst = max(worst, (float(np.max(np.abs(cs[n] - me[n])) / peak), n))
    return worst


HOLD = 0.01  # s, the staircase's step


def co_simulation_with_held_inputs(path, stop, start, signals, unzipdir):
    """Co-Simulation at 1 ms with the staircase's value set at every step
    and held (zero input derivative)."""
    md = read_model_description(str(path))
    by_name = {v.name: v for v in md.modelVariables}
    names = outputs_of(path)
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="cs-reference",
    )
    slave.instantiate(callbacks=fmi_logging.callbacks())
    slave.setupExperiment(startTime=0.0, stopTime=stop)
    for name, value in {**start, "solver.tolerance": CS_TOLERANCE}.items():
        v = by_name[name]
        if v.type in ("Integer", "Enumeration"):
            slave.setInteger([v.valueReference], [int(value)])
        else:
            slave.setReal([v.valueReference], [float(value)])
    inputs = [n for n in signals.dtype.names if n != "time"]
    in_vrs = [by_name[n].valueReference for n in inputs]
    out_vrs = [by_name[n].valueReference for n in names]
    # The staircase's values, one per hold (the rows after each repeated stamp).
    levels = np.stack([signals[n][::2] for n in inputs])
    t = np.round(np.arange(0, stop + 5e-4, 1e-3), 12)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    rows = []
    for k, tk in enumerate(t):
        level = min(int(round(tk / HOLD, 9)), levels.shape[1] - 1)
        slave.setReal(in_vrs, list(levels[:, level]))
        slave.setRealInputDerivatives(in_vrs, [1] * len(in_vrs), [0.0] * len(in_vrs))
        rows.append(slave.getReal(out_vrs))
        if k + 1 < len(t):
            slave.doStep(currentCommunicationPoint=tk, communicationStepSize=t[k + 1] - tk)
    slave.terminate()
    slave.freeInstance()
    result = np.zeros(len(t), dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    result["time"] = t
    for i, n in enumerate(names):
        result[n] = np.array(rows)[:, i]
    return result


def both(path, stop, start, signals=None, unzipdir=None, me_path=None):
    """The accurate Co-Simulation of `path` and fmpy's CVode run of `me_path`
    (the same FMU unless given: the FMI 3.0 one of the same model, say)."""
    names = outputs_of(path)
    # No logger argument: simulate_fmu(logger=...) registers a callback struct
    # with fmpy's process-wide log proxy and then drops it (mrbd.fmi_logging).
    common = dict(stop_time=stop, output_interval=1e-3, output=names)
    if signals is None:
        cs = simulate_fmu(
            str(path),
            fmi_type="CoSimulation",
            start_values={**start, "solver.tolerance": CS_TOLERANCE},
            **common,
        )
    else:
        cs = co_simulation_with_held_inputs(path, stop, start, signals, unzipdir)
    me = simulate_fmu(
        str(me_path or path),
        fmi_type="ModelExchange",
        solver="CVode",
        relative_tolerance=ME_RTOL,
        start_values=start,
        input=signals,
        **common,
    )
    me = after_events(me)
    assert len(cs) == len(me) and np.allclose(cs["time"], me["time"], rtol=0, atol=1e-9)
    return cs, me, names


def signal(stop, columns):
    """A staircase of the functions in `columns`, held for HOLD seconds: each
    change at a repeated time stamp, an input event for fmpy."""
    starts = np.arange(0, stop, HOLD)
    t = np.repeat(np.append(starts, stop), 2)[1:-1]  # 0, h, h, 2h, 2h, ..., stop
    dtype = [("time", np.float64)] + [(name, np.float64) for name in columns]
    rows = np.zeros(len(t), dtype=dtype)
    rows["time"] = t
    for name, f in columns.items():
        rows[name] = np.repeat(f(starts), 2)
    return rows


def sine(amplitude, hz, phase=0.0):
    w = 2 * np.pi * hz
    return (lambda t: amplitude * np.sin(w * t + phase)), (lambda t: amplitude * w * np.cos(w * t + phase))


def paper_cases():
    return [
        (f"{k} km/h {m.replace('_', ' ')}", "MRBDHalfCar", 20.0, start_values(m, k), None) for k, m in PAPER
    ]


def input_cases():
    front, front_v = sine(0.02, 2.8)
    rear, rear_v = sine(0.02, 2.8, -1.0)
    z, v = sine(0.01, 2.8)
    th, w = sine(0.004, 2.8, 1.2)
    f, _ = sine(400.0, 3.1)
    m, _ = sine(250.0, 1.7, 0.4)
    return [
        ("semi-active, 20 km/h", "MRBDHalfCar", 20.0, {"control.mode": 2}, None),
        (
            "external road",
            "MRBDHalfCar",
            5.0,
            {"road.source": 2},
            {"road.front.z": front, "road.front.v": front_v, "road.rear.z": rear, "road.rear.v": rear_v},
        ),
        ("external current commands", "MRBDHalfCar", 5.0, {"control.mode": 3}, COMMANDS),
        (
            "MRBDPack, passive, chassis input",
            "MRBDPack",
            5.0,
            {"control.mode": 1},
            {"chassis.z": z, "chassis.v": v, "chassis.theta": th, "chassis.omega": w},
        ),
        (
            "MRBDPack, semi-active, chassis input",
            "MRBDPack",
            5.0,
            {"control.mode": 2},
            {"chassis.z": z, "chassis.v": v, "chassis.theta": th, "chassis.omega": w},
        ),
        ("HalfCarBody, pack loads", "HalfCarBody", 5.0, {}, {"pack.force": f, "pack.moment": m}),
    ]


COMMANDS = {
    "mount.front.currentCommand": lambda t: 1.0 + 0.8 * np.sin(2 * np.pi * 1.3 * t),
    "mount.rear.currentCommand": lambda t: 1.0 - 0.8 * np.cos(2 * np.pi * 0.7 * t),
}


def run_case(fmu_dir, unzip_root, case):
    label, name, stop, start, columns = case
    path = Path(fmu_dir) / f"{name}.fmu"
    unzipdir = extract(str(path), unzipdir=str(Path(unzip_root) / label.replace(" ", "_").replace(",", "")))
    signals = signal(stop, columns) if columns else None
    cs, me, names = both(path, stop, start, signals, unzipdir)
    return disagreement(cs, me, names)


def main(argv=None):
    import tempfile

    fmu_dir = Path(argv[0]) if argv else paths.default_fmu().parent
    print("| case | stop [s] | worst max abs(CS - ME) / peak | output |")
    print("|---|---|---|---|")
    with tempfile.TemporaryDirectory(prefix="mrbd_me_agreement_") as tmp:
        for case in paper_cases() + input_cases():
            worst, output = run_case(fmu_dir, tmp, case)
            print(f"| {case[0]} | {case[2]:g} | {worst:.1e} | {output} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
