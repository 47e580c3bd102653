#!/usr/bin/env python3
"""Co-simulation of the half-car: HalfCarBody + MRBDPack coupled by a plain
fmpy master loop, compared with the monolithic MRBDHalfCar.fmu.

The body sends the chassis motion (chassis.z, chassis.theta, chassis.v,
chassis.omega) to the pack; the pack sends its force and moment on the chassis
(pack.force, pack.moment) back. The master is a Jacobi scheme: both FMUs step
from t_k to t_k + h from the values exchanged at t_k, and the outputs they have
at t_k + h (right after their step) are exchanged for the next step.

What an FMU does with its inputs inside a step is the exchange mode:

* ``held``: every input is constant over the step. The master must say so:
  without an input derivative MRBDPack extrapolates chassis.z with the
  velocity input chassis.v (and chassis.theta with chassis.omega), as its
  documentation/index.html says. So the master sets the first derivative of
  every input, of both FMUs, to 0 before each step.
* ``extrapolated``: no input derivative is set. MRBDPack extrapolates
  z(t) = z_k + v_k·(t - t_k) and theta likewise with omega, holds v and omega;
  HalfCarBody holds the force and moment. This is what a master that knows
  nothing of input derivatives gets (fmpy's simulate_ssp, for instance).
* ``derivatives``: after each step the master reads each FMU's output
  derivatives of order 1 (fmi2GetRealOutputDerivatives) and passes them to the
  other FMU (fmi2SetRealInputDerivatives): z and theta ramp with v and omega,
  v and omega with the chassis accelerations, force and moment with their
  time derivatives. Every input is then first-order accurate in the step, so
  the coupling error falls with h² instead of h.

Setting an input's value clears its derivative (the FMU re-anchors the
input's straight line there), so the master sets the derivatives after the
values, before every step.

The run (default 20 km/h, 2 A, 20 s) prints the largest difference from the
monolithic FMU (mount = mre, the same parameters) of battery.a, chassis.z and
pack.force as a fraction of the monolithic peak, and plots the coupled run
over the monolithic one to a PNG. pack.force of the monolithic FMU is
-(mount.front.force + mount.rear.force).

Run:    .venv/bin/python examples/cosimulation.py --step 1e-3 --mode derivatives
Build the FMUs first:   bash validation/build_fmu.sh

Importing this module has no side effects; the tests call run_coupled(),
run_monolithic() and relative_errors().
"""

import argparse
import tempfile
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = REPO_ROOT / "target" / "fmu"
DEFAULT_OUT = REPO_ROOT / "target" / "cosimulation"

MODES = ("held", "extrapolated", "derivatives")
SPEED_KMH = 20.0
CURRENT_A = 2.0
MOUNT_MRE = 2

#: What HalfCarBody sends (in this order), and what MRBDPack receives.
CHASSIS = ["chassis.z", "chassis.theta", "chassis.v", "chassis.omega"]
#: What MRBDPack sends, and what HalfCarBody receives.
PACK = ["pack.force", "pack.moment"]
#: Compared with the monolithic FMU.
COMPARED = ["battery.a", "chassis.z", "pack.force"]
MOUNT_FORCES = ["mount.front.force", "mount.rear.force"]


class Slave:
    """One FMU instance driven through fmpy's FMU2Slave by variable name."""

    def __init__(self, fmu_path, instance_name, tmpdir):
        import fmpy
        from fmpy.fmi2 import FMU2Slave

        from mrbd import fmi_logging

        self.name = instance_name
        self.md = fmpy.read_model_description(str(fmu_path))
        unzipdir = fmpy.extract(str(fmu_path), unzipdir=str(Path(tmpdir) / instance_name))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.types = {v.name: v.type for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        # The project's one long-lived callback struct (see mrbd.fmi_logging).
        self.fmu.instantiate(callbacks=fmi_logging.callbacks())

    def refs(self, names):
        return [self.vr[n] for n in names]

    def initialize(self, start_values):
        self.fmu.setupExperiment(startTime=0.0)
        for name, value in start_values.items():
            if self.types[name] in ("Enumeration", "Integer"):
                self.fmu.setInteger([self.vr[name]], [int(value)])
            else:
                self.fmu.setReal([self.vr[name]], [float(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def get(self, names):
        return np.array(self.fmu.getReal(self.refs(names)))

    def output_derivatives(self, names):
        return np.array(self.fmu.getRealOutputDerivatives(self.refs(names), [1] * len(names)))

    def set_inputs(self, names, values, derivatives=None):
        """Sets the inputs; with `derivatives`, also their first derivatives
        for the next step (None leaves them unset)."""
        self.fmu.setReal(self.refs(names), [float(x) for x in values])
        if derivatives is not None:
            self.fmu.setRealInputDerivatives(
                self.refs(names), [1] * len(names), [float(x) for x in derivatives]
            )

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def _messages(*slaves):
    from mrbd import fmi_logging

    return "\n".join(f"  {s.name}: {text}" for s in slaves for text in fmi_logging.messages_of(s.name))


def run_coupled(step, mode, stop_time, fmu_dir=FMU_DIR, speed_kmh=SPEED_KMH, current=CURRENT_A):
    """HalfCarBody + MRBDPack from 0 to stop_time with the Jacobi master.

    Returns {"time": t_n = n·step, name: values at t_n} for the chassis
    outputs, chassis.a, pack.force, pack.moment, battery.a and battery.z, the
    start included."""
    if mode not in MODES:
        raise ValueError(f"unknown mode {mode!r}; choose one of {', '.join(MODES)}")
    n_steps = int(round(stop_time / step))
    with tempfile.TemporaryDirectory(prefix="mrbd_cosim_") as tmp:
        body = Slave(Path(fmu_dir) / "HalfCarBody.fmu", "HalfCarBody", tmp)
        pack = Slave(Path(fmu_dir) / "MRBDPack.fmu", "MRBDPack", tmp)
        try:
            body.initialize({"speed": speed_kmh / 3.6})
            pack.initialize({"current": current})
            return _master_loop(body, pack, step, mode, n_steps)
        except Exception as exc:
            raise RuntimeError(f"{exc}; FMU messages:\n{_messages(body, pack)}") from exc
        finally:
            body.free()
            pack.free()


def _master_loop(body, pack, step, mode, n_steps, motion=CHASSIS, loads=PACK, body_out=None, pack_out=None):
    """The Jacobi master: the body sends `motion`, the pack returns `loads` (the half car's chassis
    motion and pack force and moment by default; the full car's pair exchanges its attachment points
    and pad forces). Records `body_out` and `pack_out`, which start with `motion` and `loads`."""
    body_out = body_out or CHASSIS + ["chassis.a"]
    pack_out = pack_out or PACK + ["battery.a", "battery.z"]
    rows = []
    for n in range(n_steps + 1):
        body_values, pack_values = body.get(body_out), pack.get(pack_out)
        rows.append(np.concatenate([body_values, pack_values]))
        if n == n_steps:
            break
        chassis, forces = body_values[: len(motion)], pack_values[: len(loads)]
        if mode == "derivatives":
            d_chassis, d_forces = body.output_derivatives(motion), pack.output_derivatives(loads)
        elif mode == "held":
            d_chassis, d_forces = np.zeros(len(motion)), np.zeros(len(loads))
        else:
            d_chassis = d_forces = None
        pack.set_inputs(motion, chassis, d_chassis)
        body.set_inputs(loads, forces, d_forces)
        # Time as n·h, never accumulated; both FMUs step from the same values.
        t, h = n * step, (n + 1) * step - n * step
        body.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        pack.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
    data = np.array(rows)
    out = {"time": np.arange(n_steps + 1) * step}
    out.update({name: data[:, i] for i, name in enumerate(body_out + pack_out)})
    return out


def run_monolithic(step, stop_time, fmu_dir=FMU_DIR, speed_kmh=SPEED_KMH, current=CURRENT_A, tolerance=None):
    """MRBDHalfCar (mount = mre) on the grid n·step, with pack.force derived
    from the mount forces; `tolerance` sets solver.tolerance."""
    names = ["battery.a", "battery.z", "chassis.z", "chassis.theta"] + MOUNT_FORCES
    n_steps = int(round(stop_time / step))
    with tempfile.TemporaryDirectory(prefix="mrbd_mono_") as tmp:
        car = Slave(Path(fmu_dir) / "MRBDHalfCar.fmu", "MRBDHalfCar", tmp)
        try:
            start = {"speed": speed_kmh / 3.6, "current": current, "mount": MOUNT_MRE}
            if tolerance is not None:
                start["solver.tolerance"] = tolerance
            car.initialize(start)
            rows = [car.get(names)]
            for n in range(n_steps):
                t, h = n * step, (n + 1) * step - n * step
                car.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                rows.append(car.get(names))
        except Exception as exc:
            raise RuntimeError(f"{exc}; FMU messages:\n{_messages(car)}") from exc
        finally:
            car.free()
    data = np.array(rows)
    out = {"time": np.arange(n_steps + 1) * step}
    out.update({name: data[:, i] for i, name in enumerate(names)})
    # The pack pushes the chassis with minus the mount forces on the battery.
    out["pack.force"] = -(out["mount.front.force"] + out["mount.rear.force"])
    return out


def on_grid(reference, times):
    """The samples of `reference` at `times`, which must be on its grid."""
    dt = reference["time"][1] - reference["time"][0]
    index = np.rint(np.asarray(times) / dt).astype(int)
    if index[-1] >= len(reference["time"]) or np.max(np.abs(reference["time"][index] - times)) > 1e-9:
        raise ValueError("the times are not on the reference's grid")
    return {name: values[index] for name, values in reference.items()}


def relative_errors(coupled, monolithic, names=COMPARED):
    """max_n |coupled - monolithic| / max_n |monolithic| for each name."""
    ref = on_grid(monolithic, coupled["time"])
    return {n: float(np.max(np.abs(coupled[n] - ref[n])) / np.max(np.abs(ref[n]))) for n in names}


#: Units of the compared outputs (the FMUs' modelDescription.xml) for the axes.
UNITS = {"battery.a": "m/s²", "chassis.z": "m", "pack.force": "N"}
#: The zoomed column shows the last ZOOM_S seconds, where a long run's oscillation, a solid band
#: on the whole-run axis, is resolved.
ZOOM_S = 1.0


def plot(coupled, monolithic, path, title):
    """Coupled over monolithic, one row per compared variable, and the
    difference of battery.a; the whole run on the left and, for a run longer
    than 4 ZOOM_S, its last ZOOM_S seconds on the right."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    reference = on_grid(monolithic, coupled["time"])
    t_end = float(coupled["time"][-1])
    windows = [(None, "whole run")]
    if t_end > 4 * ZOOM_S:
        windows.append((t_end - ZOOM_S, f"last {ZOOM_S:g} s"))
    fig, axes = plt.subplots(
        len(COMPARED) + 1,
        len(windows),
        figsize=(10 + 5 * (len(windows) - 1), 10),
        sharex="col",
        squeeze=False,
        gridspec_kw={"width_ratios": [2, 1][: len(windows)]},
    )
    for col, (t_from, what) in enumerate(windows):

        def shown(run, t_from=t_from):
            return slice(None) if t_from is None else run["time"] >= t_from

        m, c = shown(monolithic), shown(coupled)
        for ax, name in zip(axes[:, col], COMPARED):
            ax.plot(monolithic["time"][m], monolithic[name][m], "k-", lw=1.5, label="monolithic MRBDHalfCar")
            ax.plot(coupled["time"][c], coupled[name][c], "r--", lw=1, label="HalfCarBody + MRBDPack")
            ax.set_ylabel(f"{name} [{UNITS[name]}]")
        difference = coupled["battery.a"][c] - reference["battery.a"][c]
        axes[-1, col].plot(coupled["time"][c], difference, "r-", lw=0.8)
        axes[-1, col].set_ylabel("battery.a: coupled −\nmonolithic [m/s²]")
        axes[-1, col].set_xlabel("time [s]")
        axes[0, col].set_title(f"{title}: {what}" if col == 0 else what)
        for ax in axes[:, col]:
            ax.grid(True, alpha=0.3)
    axes[0, 0].legend(loc="upper right")
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--step", type=float, default=1e-3, help="communication step [s] (default 1e-3)")
    parser.add_argument(
        "--mode", choices=MODES, default="derivatives", help="input exchange (default derivatives)"
    )
    parser.add_argument("--stop-time", type=float, default=20.0, help="end of the run [s] (default 20)")
    parser.add_argument(
        "--out", type=Path, default=DEFAULT_OUT, help=f"folder of the PNG (default {DEFAULT_OUT})"
    )
    parser.add_argument("--fmu-dir", type=Path, default=FMU_DIR, help="folder with the three .fmu files")
    args = parser.parse_args(argv)
    for name in ("HalfCarBody", "MRBDPack", "MRBDHalfCar"):
        if not (args.fmu_dir / f"{name}.fmu").is_file():
            parser.error(f"{args.fmu_dir / name}.fmu is missing: build it with bash validation/build_fmu.sh")
    coupled = run_coupled(args.step, args.mode, args.stop_time, args.fmu_dir)
    monolithic = run_monolithic(args.step, args.stop_time, args.fmu_dir)
    print(
        f"{SPEED_KMH:g} km/h, {CURRENT_A:g} A, {args.stop_time:g} s, step {args.step:g} s, mode {args.mode}"
    )
    print("largest difference from the monolithic FMU, as a fraction of its peak:")
    for name, err in relative_errors(coupled, monolithic).items():
        print(f"  {name:12s} {err:.3e}  ({100 * err:.4f} % of peak)")
    title = (
        f"{SPEED_KMH:g} km/h, {CURRENT_A:g} A: co-simulation ({args.mode}, h = {args.step:g} s) vs monolithic"
    )
    png = plot(coupled, monolithic, args.out / f"cosimulation_{args.mode}_{args.step:g}s.png", title)
    print(f"plot: {png}")


if __name__ == "__main__":
    main()
