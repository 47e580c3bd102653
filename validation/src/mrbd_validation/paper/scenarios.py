"""The paper's nine vehicle scenarios, simulated with the MRBDHalfCar FMU.

Scenarios: vehicle speed 10, 20 and 30 km/h, each with the battery pack
  * bolted to the chassis          (mount = 1, "bolted"),
  * on the MRE dampers at 1 A      (mount = 2, current = 1 A, "mre_1A"),
  * on the MRE dampers at 2 A      (mount = 2, current = 2 A, "mre_2A").
The road is the FMU's default sine (amplitude 35 mm, wavelength 2 m), so the
excitation frequency is v / 2 m: 1.39, 2.78 and 4.17 Hz.

Every output variable of the FMU is recorded and written to one CSV per
scenario (``20kmh_mre_2A.csv``, ``10kmh_bolted.csv``, ...). A summary table
(peak-to-peak battery displacement, battery acceleration peak and RMS, peak
mount force, dissipated mount energy) is printed and written to
``summary.csv``, and two PNG figures are drawn: battery displacement and
acceleration, and front mount force, versus time.

Units: the FMU works in SI (m, s, kg, N, rad, A, J, W); speed is passed in
m/s (km/h / 3.6). The CSV files keep SI; the summary and the figures show
displacement in mm.

All statistics are taken over the whole simulated window [0, stop_time],
start-up transient included (every state starts at zero at t = 0).

Run:  mrbd-paper-scenarios [--parameter-set paper_units]   (bash validation/run_paper_scenarios.sh
      builds the FMU first)
Build the FMU first if it is missing:  cargo run --release -p packaging

Importing this module has no side effects; tests may call scenarios(),
run_scenario(), write_csv(), summarize() and plot() directly.
"""

import argparse
import csv
import math
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mrbd import paths

DEFAULT_FMU = paths.default_fmu()
DEFAULT_OUT = paths.output_dir("scenarios")
BUILD_COMMAND = "cargo run --release -p packaging"

#: Enumeration values of the FMU's "mre.parameterSet" (type MreParameterSet).
PARAMETER_SETS = {"optimized": 1, "yu2016": 2, "paper_units": 3}
#: Enumeration values of the FMU's "mount" (type MountType).
MOUNT_BOLTED = 1
MOUNT_MRE = 2

SPEEDS_KMH = (10.0, 20.0, 30.0)
#: Road wavelength of the FMU's default road, m (used only for labels).
ROAD_WAVELENGTH_M = 2.0

#: Summary columns: (key, header with unit).
SUMMARY_COLUMNS = (
    ("scenario", "scenario"),
    ("speed_kmh", "speed [km/h]"),
    ("config", "config"),
    ("ptp_z_mm", "p2p battery.z [mm]"),
    ("peak_a", "peak |battery.a| [m/s2]"),
    ("rms_a", "RMS battery.a [m/s2]"),
    ("peak_force", "peak |mount force| [N]"),
    ("energy", "mount.energy end [J]"),
)


@dataclass(frozen=True)
class Scenario:
    """One vehicle scenario.

    speed_kmh: vehicle speed in km/h; mount: FMU enumeration (1 bolted,
    2 mre); current_a: coil current in A (None for bolted, the FMU default
    is then left alone; the FMU reports 0 A for a bolted pack anyway).
    """

    speed_kmh: float
    mount: int
    current_a: float | None

    @property
    def config(self) -> str:
        """'bolted', 'mre_1A' or 'mre_2A'."""
        if self.mount == MOUNT_BOLTED:
            return "bolted"
        return f"mre_{self.current_a:g}A"

    @property
    def label(self) -> str:
        """Legend label, e.g. 'MRE 2 A'."""
        if self.mount == MOUNT_BOLTED:
            return "bolted"
        return f"MRE {self.current_a:g} A"

    @property
    def name(self) -> str:
        """File stem, e.g. '20kmh_mre_2A' or '10kmh_bolted'."""
        return f"{self.speed_kmh:g}kmh_{self.config}"

    @property
    def speed_ms(self) -> float:
        """Vehicle speed in m/s (what the FMU's "speed" expects)."""
        return self.speed_kmh / 3.6


def scenarios(speeds_kmh=SPEEDS_KMH) -> list[Scenario]:
    """The paper's scenarios: each speed (km/h) x {bolted, MRE 1 A, MRE 2 A}."""
    out = []
    for v in speeds_kmh:
        out.append(Scenario(float(v), MOUNT_BOLTED, None))
        out.append(Scenario(float(v), MOUNT_MRE, 1.0))
        out.append(Scenario(float(v), MOUNT_MRE, 2.0))
    return out


def output_variables(model_description) -> list[tuple[str, str]]:
    """(name, unit) of every variable with causality 'output', in file order.

    model_description: result of fmpy.read_model_description. A variable
    without a unit gets '1'.
    """
    return [(v.name, v.unit or "1") for v in model_description.modelVariables if v.causality == "output"]


def _print_stderr(text: str) -> None:
    """Default sink for FMU log messages: one indented line on stderr."""
    print(f"  {text}", file=sys.stderr)


def run_scenario(
    fmu,
    scenario: Scenario,
    parameter_set: str = "optimized",
    stop_time: float = 20.0,
    output_interval: float = 1e-3,
    model_description=None,
    log=None,
) -> np.ndarray:
    """Simulate one scenario with fmpy.simulate_fmu.

    fmu: path of the .fmu file or of a directory it was extracted to.
    parameter_set: 'optimized', 'yu2016' or 'paper_units'.
    stop_time: end of the simulation, s (start at 0 s).
    output_interval: communication/output step, s.
    model_description: fmpy ModelDescription of the FMU (read if None).
    log: callable(str) receiving the FMU's log messages (default: stderr).

    Returns fmpy's structured array with field 'time' [s] and one field per
    output variable of the FMU, in SI units.
    """
    if parameter_set not in PARAMETER_SETS:
        raise ValueError(
            f"unknown parameter set {parameter_set!r}; choose one of {', '.join(PARAMETER_SETS)}"
        )
    start_values = {
        "speed": scenario.speed_ms,
        "mount": scenario.mount,
        "mre.parameterSet": PARAMETER_SETS[parameter_set],
    }
    if scenario.current_a is not None:
        start_values["current"] = scenario.current_a
    return run_fmu(fmu, start_values, scenario.name, stop_time, output_interval, model_description, log)


def run_fmu(
    fmu,
    start_values: dict,
    instance_name: str,
    stop_time: float = 20.0,
    output_interval: float = 1e-3,
    model_description=None,
    log=None,
) -> np.ndarray:
    """Simulate the FMU with fmpy.simulate_fmu from the given start values
    (FMU variable names), recording every output; arguments and result as
    for run_scenario()."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    from mrbd import fmi_logging

    fmu = Path(fmu)
    if model_description is None:
        model_description = fmpy.read_model_description(str(fmu))
    names = [name for name, _ in output_variables(model_description)]
    log = log if log is not None else _print_stderr
    labels = ["OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING"]

    def sink(entry):
        instance, status, _category, text = entry
        if instance == instance_name:
            label = labels[status] if 0 <= status < len(labels) else str(status)
            log(f"[FMU {label}] {text}")

    with tempfile.TemporaryDirectory(prefix="mrbd_fmu_") as tmp:
        unzipdir = str(fmu) if fmu.is_dir() else fmpy.extract(str(fmu), unzipdir=tmp)
        # Our own instance with the project's one long-lived logger struct
        # (see fmi_logging for why simulate_fmu(logger=...) is not used).
        instance = FMU2Slave(
            guid=model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        fmi_logging.add_sink(sink)
        try:
            instance.instantiate(callbacks=fmi_logging.callbacks())
            return fmpy.simulate_fmu(
                unzipdir,
                start_time=0.0,
                stop_time=stop_time,
                output_interval=output_interval,
                start_values=start_values,
                output=names,
                model_description=model_description,
                fmu_instance=instance,
            )
        finally:
            fmi_logging.remove_sink(sink)
            instance.freeInstance()


def write_csv(path, result: np.ndarray, units: dict[str, str]) -> Path:
    """Write a result array as CSV with a 'name [unit]' header row.

    path: file to write; result: structured array from run_scenario();
    units: variable name -> unit ('time' is always 's'). Values are written
    with '%.17g' (round-trips every float64 exactly). Returns the path.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    names = list(result.dtype.names)
    header = ",".join(f"{n} [{'s' if n == 'time' else units.get(n, '1')}]" for n in names)
    data = np.column_stack([np.asarray(result[n], dtype=float) for n in names])
    np.savetxt(path, data, fmt="%.17g", delimiter=",", header=header, comments="")
    return path


def summarize(scenario: Scenario, result: np.ndarray) -> dict:
    """Key figures of one run, over the whole window [0, stop_time].

    Returns a dict with
      scenario, speed_kmh, config,
      ptp_z_mm    peak-to-peak battery.z, mm
      peak_a      max |battery.a|, m/s^2
      rms_a       RMS of battery.a, m/s^2 (over the samples)
      peak_force  max |mount.front.force|, |mount.rear.force|, N
      energy      mount.energy at the last sample, J
    """
    z = np.asarray(result["battery.z"], dtype=float)
    a = np.asarray(result["battery.a"], dtype=float)
    ff = np.asarray(result["mount.front.force"], dtype=float)
    fr = np.asarray(result["mount.rear.force"], dtype=float)
    return {
        "scenario": scenario.name,
        "speed_kmh": scenario.speed_kmh,
        "config": scenario.config,
        "ptp_z_mm": float(np.ptp(z) * 1e3),
        "peak_a": float(np.max(np.abs(a))),
        "rms_a": float(np.sqrt(np.mean(a * a))),
        "peak_force": float(max(np.max(np.abs(ff)), np.max(np.abs(fr)))),
        "energy": float(result["mount.energy"][-1]),
    }


def write_summary_csv(path, rows: list[dict]) -> Path:
    """Write the summary rows of summarize() as CSV (full float precision)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([h for _, h in SUMMARY_COLUMNS])
        for r in rows:
            w.writerow([f"{r[k]:.17g}" if isinstance(r[k], float) else r[k] for k, _ in SUMMARY_COLUMNS])
    return path


def format_summary(rows: list[dict]) -> str:
    """The summary rows as a fixed-width text table."""
    head = (
        f"{'scenario':<14} {'p2p z [mm]':>11} {'peak|a| [m/s2]':>15} "
        f"{'RMS a [m/s2]':>13} {'peak|F| [N]':>12} {'energy [J]':>12}"
    )
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['scenario']:<14} {r['ptp_z_mm']:>11.4f} {r['peak_a']:>15.5g} "
            f"{r['rms_a']:>13.5g} {r['peak_force']:>12.5g} {r['energy']:>12.5g}"
        )
    return "\n".join(lines)


def comparison(rows: list[dict]) -> list[dict]:
    """Per speed: MRE-vs-bolted change of peak-to-peak battery displacement.

    Returns dicts with speed_kmh, f_hz (excitation frequency on the default
    2 m road, Hz), bolted_mm and change_pct = {config: % change}, where
    % = 100 (ptp_mre - ptp_bolted) / ptp_bolted (negative = reduction).
    """
    out = []
    for v in sorted({r["speed_kmh"] for r in rows}):
        at_v = {r["config"]: r for r in rows if r["speed_kmh"] == v}
        if "bolted" not in at_v:
            continue
        base = at_v["bolted"]["ptp_z_mm"]
        changes = {
            c: 100.0 * (r["ptp_z_mm"] - base) / base if base > 0 else math.nan
            for c, r in at_v.items()
            if c != "bolted"
        }
        out.append(
            {"speed_kmh": v, "f_hz": v / 3.6 / ROAD_WAVELENGTH_M, "bolted_mm": base, "change_pct": changes}
        )
    return out


def format_comparison(comp: list[dict], parameter_set: str) -> str:
    """Text of the per-speed % changes plus one line of interpretation.

    The interpretation is derived from the computed numbers only, plus the
    documented status of the parameter set (paper_units is not physical).
    """
    lines = ["MRE vs bolted, change in peak-to-peak battery displacement (negative = reduction):"]
    all_changes = []
    for c in comp:
        parts = []
        for cfg in sorted(c["change_pct"]):
            pct = c["change_pct"][cfg]
            all_changes.append(pct)
            parts.append(f"MRE {cfg[4:-1]} A: {pct:+8.2f} %")
        lines.append(
            f"  {c['speed_kmh']:>4g} km/h ({c['f_hz']:.2f} Hz, bolted "
            f"{c['bolted_mm']:.3f} mm)   " + "   ".join(parts)
        )
    finite = [p for p in all_changes if math.isfinite(p)]
    n_red = sum(p < 0 for p in finite)
    if not finite:
        verdict = "no comparison possible (bolted displacement is zero)."
    elif n_red == len(finite):
        verdict = (
            f"the MRE mounts reduce battery displacement in all {len(finite)} "
            f"MRE runs (by {-max(finite):.1f} to {-min(finite):.1f} %)."
        )
    elif n_red == 0:
        verdict = (
            f"the MRE mounts do not reduce battery displacement in any of the "
            f"{len(finite)} MRE runs (change {min(finite):+.1f} to "
            f"{max(finite):+.1f} %); the bolted pack moves less."
        )
    else:
        verdict = (
            f"the MRE mounts reduce battery displacement in {n_red} of "
            f"{len(finite)} MRE runs (change {min(finite):+.1f} to "
            f"{max(finite):+.1f} %)."
        )
    if parameter_set == "paper_units":
        caveat = (
            " Parameter set paper_units reads Table 1 literally as SI; it is not "
            "physical (the pack would sag about 4 m), so these numbers only show "
            "what the paper's units imply."
        )
    else:
        caveat = (
            f" Parameter set {parameter_set} uses physical units (Table 1 read in "
            "test-rig units); values are over 0..stop_time including the start-up "
            "transient."
        )
    lines.append("Interpretation: " + verdict + caveat)
    return "\n".join(lines)


_CONFIG_STYLE = {
    "bolted": dict(color="black", lw=1.4, ls="-"),
    "mre_1A": dict(color="tab:blue", lw=1.0, ls="-"),
    "mre_2A": dict(color="tab:red", lw=1.0, ls="--"),
}


def _grid_figure(results, panels, title, path, t_from=None):
    """Draw one figure: rows = speeds, columns = panels.

    results: list of (Scenario, result array); panels: list of
    (column title, y label, function result -> y array); t_from: if given,
    only samples with time >= t_from [s] are drawn. Saves a PNG.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    speeds = sorted({s.speed_kmh for s, _ in results})
    ncol = len(panels)
    fig, axes = plt.subplots(
        len(speeds), ncol, figsize=(7.0 * ncol, 3.2 * len(speeds)), sharex=True, squeeze=False
    )
    for i, v in enumerate(speeds):
        for j, (col_title, ylabel, fn) in enumerate(panels):
            ax = axes[i][j]
            for s, r in results:
                if s.speed_kmh != v:
                    continue
                style = _CONFIG_STYLE.get(s.config, {})
                keep = slice(None) if t_from is None else r["time"] >= t_from
                ax.plot(r["time"][keep], fn(r)[keep], label=s.label, **style)
            ax.set_title(f"{col_title} at {v:g} km/h ({v / 3.6 / ROAD_WAVELENGTH_M:.2f} Hz)", fontsize=10)
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
            if i == len(speeds) - 1:
                ax.set_xlabel("time [s]")
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.suptitle(title, y=0.995)
    fig.legend(
        handles,
        labels,
        loc="upper center",
        ncol=len(labels),
        frameon=False,
        bbox_to_anchor=(0.5, 0.975 - 0.005 * len(speeds)),
    )
    fig.tight_layout(rect=(0, 0, 1, 0.985 - 0.1 / len(speeds) - 0.005 * len(speeds)))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot(results, out_dir, parameter_set: str = "optimized", zoom_s: float | None = 2.0) -> list[Path]:
    """Draw the scenario figures as PNG (matplotlib Agg backend, no display).

    results: list of (Scenario, result array from run_scenario()).
    Writes <out_dir>/battery_<parameter_set>.png (3x2: battery displacement
    in mm, battery acceleration in m/s^2, whole window),
    <out_dir>/battery_<parameter_set>_zoom.png (the same for the last
    zoom_s seconds, where the curves can be told apart; skipped if zoom_s is
    None), <out_dir>/mount_force_<parameter_set>.png (front mount force
    in N) and its _zoom.png. Rows are the speeds; bolted, MRE 1 A and MRE 2 A
    are overlaid.
    Returns the paths written.
    """
    out_dir = Path(out_dir)
    battery_panels = [
        ("Battery displacement", "battery.z [mm]", lambda r: r["battery.z"] * 1e3),
        ("Battery acceleration", "battery.a [m/s²]", lambda r: r["battery.a"]),
    ]
    paths = [
        _grid_figure(
            results,
            battery_panels,
            f"MRBDHalfCar: battery response, bolted vs MRE (parameter set {parameter_set})",
            out_dir / f"battery_{parameter_set}.png",
        )
    ]
    t_end = max(float(r["time"][-1]) for _, r in results)
    if zoom_s is not None and 0 < zoom_s < t_end:
        paths.append(
            _grid_figure(
                results,
                battery_panels,
                f"MRBDHalfCar: battery response, last {zoom_s:g} s (parameter set {parameter_set})",
                out_dir / f"battery_{parameter_set}_zoom.png",
                t_from=t_end - zoom_s,
            )
        )
    force_panels = [("Front mount force", "mount.front.force [N]", lambda r: r["mount.front.force"])]
    paths.append(
        _grid_figure(
            results,
            force_panels,
            f"MRBDHalfCar: front mount force on the battery (parameter set {parameter_set})",
            out_dir / f"mount_force_{parameter_set}.png",
        )
    )
    if zoom_s is not None and 0 < zoom_s < t_end:
        paths.append(
            _grid_figure(
                results,
                force_panels,
                f"MRBDHalfCar: front mount force on the battery, last {zoom_s:g} s "
                f"(parameter set {parameter_set})",
                out_dir / f"mount_force_{parameter_set}_zoom.png",
                t_from=t_end - zoom_s,
            )
        )
    return paths


def parse_args(argv=None) -> argparse.Namespace:
    """Command-line options (see --help)."""
    p = argparse.ArgumentParser(
        description="Simulate the paper's nine scenarios (10/20/30 km/h x bolted, "
        "MRE 1 A, MRE 2 A) with the MRBDHalfCar FMU."
    )
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help=f"FMU file (default: {DEFAULT_FMU})")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default: {DEFAULT_OUT})")
    p.add_argument("--stop-time", type=float, default=20.0, help="simulated time, s (default 20)")
    p.add_argument("--output-interval", type=float, default=1e-3, help="output interval, s (default 1e-3)")
    p.add_argument(
        "--parameter-set",
        choices=list(PARAMETER_SETS),
        default="optimized",
        help="MRE parameter set (default optimized)",
    )
    args = p.parse_args(argv)
    if not (args.stop_time > 0 and math.isfinite(args.stop_time)):
        p.error("--stop-time must be a positive number of seconds")
    if not (0 < args.output_interval <= args.stop_time):
        p.error("--output-interval must be > 0 and <= --stop-time")
    return args


def main(argv=None) -> int:
    """Run all scenarios, write CSVs, summary.csv and PNGs; return exit code."""
    args = parse_args(argv)
    fmu_path = args.fmu.resolve()
    if not fmu_path.is_file():
        print(
            f"error: FMU not found: {fmu_path}\n"
            f"Build it in the mrbd-fmu checkout ({paths.checkout() or 'not found'}) with:\n"
            f"    {BUILD_COMMAND}",
            file=sys.stderr,
        )
        return 2

    import fmpy

    model_description = fmpy.read_model_description(str(fmu_path))
    units = dict(output_variables(model_description))
    out_dir = args.out.resolve()
    out_dir.mkdir(parents=True, exist_ok=True)

    results, rows = [], []
    t_total = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="mrbd_fmu_") as unzipdir:
        fmpy.extract(str(fmu_path), unzipdir=unzipdir)
        todo = scenarios()
        for k, sc in enumerate(todo, 1):
            messages = []
            t0 = time.perf_counter()
            res = run_scenario(
                unzipdir,
                sc,
                args.parameter_set,
                args.stop_time,
                args.output_interval,
                model_description,
                log=messages.append,
            )
            wall = time.perf_counter() - t0
            write_csv(out_dir / f"{sc.name}.csv", res, units)
            results.append((sc, res))
            rows.append(summarize(sc, res))
            print(
                f"[{k}/{len(todo)}] {sc.name:<14} simulated in {wall:6.2f} s wall ({len(res)} samples)",
                file=sys.stderr,
                flush=True,
            )
            for m in messages:
                _print_stderr(m)

    summary_path = write_summary_csv(out_dir / "summary.csv", rows)
    pngs = plot(results, out_dir, args.parameter_set)
    t_total = time.perf_counter() - t_total

    print(
        f"Parameter set: {args.parameter_set}   stop time {args.stop_time:g} s   "
        f"output interval {args.output_interval:g} s   FMU {fmu_path}"
    )
    print(format_summary(rows))
    print()
    print(format_comparison(comparison(rows), args.parameter_set))
    print()
    print(f"CSV folder:  {out_dir}")
    print(f"Summary CSV: {summary_path}")
    for p in pngs:
        print(f"Figure:      {p}")
    print(f"Total wall time: {t_total:.2f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
