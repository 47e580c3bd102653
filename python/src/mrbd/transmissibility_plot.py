"""mrbd-transmissibility: draws the battery transmissibility |T_b(f)| of the linear analysis.

|T_b| is the road-referenced battery transmissibility of docs/linear-analysis.md (the paper's
Eq. 40 referred to the road): |Z_b| / sqrt(|Z_r1|^2 + |Z_r2|^2), which tends to 1/sqrt(2) as
f -> 0. One figure holds the bolted pack and the MRE-mounted pack at any coil currents, with
the natural frequencies of each configuration marked on its curve; a CSV beside it holds the
numbers.

Run:  mrbd-transmissibility [--config bolted|mre ...] [--current A ...] [--speed km/h]
          [--parameter-set optimized|yu2016|paper_units] [--f-min Hz] [--f-max Hz] [--points N]
          [--source python|rust] [--out PATH.png] [--csv PATH.csv]
      (also: python -m mrbd.transmissibility_plot ...)

--source python (the default) computes from the independent reference (mrbd.reference);
--source rust runs mrbd-linear, the FMU's own model code, built by
`cargo build --release -p mrbd-fmu --bin mrbd-linear`.
"""

import argparse
import csv
import math
import os
import re
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mrbd import paths
from mrbd import reference as rm

CONFIGS = ("bolted", "mre")
DEFAULT_CURRENTS_A = (0.0, 1.0, 2.0)
STATIC_LIMIT = 1.0 / math.sqrt(2.0)  # |T_b| at f -> 0: the whole car follows a slow road
#: The paper's excitation frequencies: 10-30 km/h over the default 2 m road wavelength
#: (docs/road.md, "Excitation frequency").
EXCITATION_BAND_HZ = (10.0 / 3.6 / 2.0, 30.0 / 3.6 / 2.0)
LINEAR_BIN = "mrbd-linear"
BUILD_COMMAND = f"cargo build --release -p mrbd-fmu --bin {LINEAR_BIN}"
_RUST_HEADER = "frequency [Hz],road_transmissibility [1],wheel_transmissibility [1]"
_MODE_LINE = re.compile(r"^\s*(\d+)\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*$")


class CommandError(RuntimeError):
    """A failure the command reports in one line (missing tool, tool error)."""


@dataclass(frozen=True)
class Configuration:
    mount: str  # "bolted" or "mre"
    current: float = 0.0  # coil current of both MRE mounts, A (unused when bolted)

    @property
    def label(self) -> str:
        return "bolted pack" if self.mount == "bolted" else f"MRE mounts, {self.current:g} A"

    @property
    def column(self) -> str:
        name = "bolted" if self.mount == "bolted" else f"MRE {self.current:g} A"
        return f"T_b {name} [-]"


@dataclass
class Curve:
    config: Configuration
    f_hz: np.ndarray
    t_b: np.ndarray  # |T_b| [-]
    modes_hz: np.ndarray  # undamped natural frequencies, Hz

    @property
    def peak(self) -> tuple[float, float, bool]:
        """(f [Hz], |T_b| [-], at_edge) of the largest value on the grid; at_edge: it is the
        first or last point (the curve's maximum lies outside the range, or there is none)."""
        i = int(np.argmax(self.t_b))
        return float(self.f_hz[i]), float(self.t_b[i]), i in (0, len(self.t_b) - 1)


# ---------------------------------------------------------------------------
# The two sources
# ---------------------------------------------------------------------------


def python_curve(config, f_hz, speed_kmh, parameter_set) -> Curve:
    """|T_b(f)| and the modes from the independent reference (mrbd.reference)."""
    kw = dict(mount=config.mount, current=config.current, parameter_set=parameter_set)
    t_b = rm.transmissibility(f_hz, speed_kmh / 3.6, **kw)
    return Curve(config, np.asarray(f_hz, dtype=float), t_b, rm.modal_analysis(**kw)[0])


def find_linear_tool(explicit=None) -> Path:
    """The mrbd-linear binary: `explicit`, else <target>/release/mrbd-linear; CommandError if absent."""
    exe = Path(explicit) if explicit else paths.target_dir() / "release" / LINEAR_BIN
    if os.name == "nt" and not explicit:
        exe = exe.with_suffix(".exe")
    if not exe.is_file():
        raise CommandError(
            f"{LINEAR_BIN} not found at {exe}; build it in the checkout with "
            f"`{BUILD_COMMAND}`, name it with --mrbd-linear PATH, or use --source python"
        )
    return exe


def _run_linear_tool(exe, config, f_hz, speed_kmh, parameter_set, csv_path):
    """One call of mrbd-linear at the frequencies f_hz; returns (rows [f, road, wheel], modes Hz)."""
    cmd = [
        str(exe),
        "--mount",
        config.mount,
        "--parameter-set",
        parameter_set,
        "--speed-kmh",
        repr(float(speed_kmh)),
        "--csv",
        str(csv_path),
        "--frequencies",
        ",".join(repr(float(f)) for f in f_hz),
    ]
    if config.mount == "mre":
        cmd[3:3] = ["--current", repr(float(config.current))]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise CommandError(f"cannot run {exe}: {e}") from None
    if p.returncode != 0:
        raise CommandError(f"{LINEAR_BIN} failed (exit {p.returncode}): {p.stderr.strip()}")
    with open(csv_path, newline="") as fh:
        header = fh.readline().strip()
        rows = np.loadtxt(fh, delimiter=",", ndmin=2)
    if header != _RUST_HEADER or rows.shape[0] != len(f_hz) or not np.array_equal(rows[:, 0], f_hz):
        raise CommandError(f"unexpected output from {LINEAR_BIN} in {csv_path} (header {header!r})")
    # mrbd-linear lists six modes; a bolted pack's entries 5-6 are 0 (it has four).
    modes = [float(m.group(2)) for m in map(_MODE_LINE.match, p.stdout.splitlines()) if m]
    return rows, np.array([f for f in modes if f > 0.0])


#: Frequencies per mrbd-linear call: its --frequencies list is one argument, and Linux caps
#: one argument at 128 kB (about 5000 numbers of up to 24 characters).
_FREQUENCIES_PER_CALL = 2000


def rust_curve(exe, config, f_hz, speed_kmh, parameter_set, workdir) -> Curve:
    """|T_b(f)| and the modes from mrbd-linear (the FMU's model code) at exactly f_hz."""
    csv_path = Path(workdir) / f"{config.mount}_{config.current:g}A.csv"
    parts = [
        _run_linear_tool(exe, config, f_hz[i : i + _FREQUENCIES_PER_CALL], speed_kmh, parameter_set, csv_path)
        for i in range(0, len(f_hz), _FREQUENCIES_PER_CALL)
    ]
    rows = np.concatenate([rows for rows, _ in parts])
    return Curve(config, rows[:, 0], rows[:, 1], parts[0][1])


def curves(configs, f_hz, speed_kmh, parameter_set, source="python", exe=None) -> list[Curve]:
    if source == "python":
        return [python_curve(c, f_hz, speed_kmh, parameter_set) for c in configs]
    with tempfile.TemporaryDirectory(prefix="mrbd_transmissibility_") as workdir:
        return [rust_curve(exe, c, f_hz, speed_kmh, parameter_set, workdir) for c in configs]


# ---------------------------------------------------------------------------
# Outputs
# ---------------------------------------------------------------------------


def write_csv(path, results):
    """One row per frequency: f [Hz] and |T_b| [-] per configuration, full precision."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["frequency [Hz]"] + [r.config.column for r in results])
        for i, f in enumerate(results[0].f_hz):
            w.writerow([repr(float(f))] + [repr(float(r.t_b[i])) for r in results])


def _colours(results):
    import matplotlib

    cmap = matplotlib.colormaps["viridis"]
    return [
        "black" if r.config.mount == "bolted" else cmap(0.8 * r.config.current / rm.I_MAX) for r in results
    ]


def plot(path, results, speed_kmh, parameter_set, source):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    f_lo, f_hi = float(results[0].f_hz[0]), float(results[0].f_hz[-1])
    fig, ax = plt.subplots(figsize=(8.0, 5.0), layout="constrained")
    band_lo, band_hi = max(EXCITATION_BAND_HZ[0], f_lo), min(EXCITATION_BAND_HZ[1], f_hi)
    if band_lo < band_hi:
        ax.axvspan(
            band_lo,
            band_hi,
            color="tab:orange",
            alpha=0.15,
            lw=0,
            label=f"paper's excitation band {EXCITATION_BAND_HZ[0]:.2f}–"
            f"{EXCITATION_BAND_HZ[1]:.2f} Hz (10–30 km/h)",
        )
    ax.axhline(STATIC_LIMIT, color="grey", ls=":", lw=1.0, label="static limit 1/√2 ≈ 0.707 [-]")
    for r, colour in zip(results, _colours(results), strict=True):
        ax.plot(r.f_hz, r.t_b, color=colour, lw=1.4, label=r.config.label)
        shown = r.modes_hz[(r.modes_hz >= f_lo) & (r.modes_hz <= f_hi)]
        # On the curve, interpolated in log-log (the grid is log-spaced).
        at = np.exp(np.interp(np.log(shown), np.log(r.f_hz), np.log(r.t_b)))
        ax.plot(shown, at, ls="none", marker="o", ms=5, mfc="white", mec=colour, mew=1.3)
    ax.plot(
        [],
        [],
        ls="none",
        marker="o",
        ms=5,
        mfc="white",
        mec="black",
        mew=1.3,
        label="natural frequencies (modal analysis)",
    )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(f_lo, f_hi)
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel(r"battery transmissibility $|T_b|$ [-]")
    where = "mrbd-linear, the FMU's model code" if source == "rust" else "the Python reference"
    ax.set_title(
        f"Battery transmissibility at {speed_kmh:g} km/h, parameter set {parameter_set}; from {where}",
        fontsize=10,
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ---------------------------------------------------------------------------
# Command line
# ---------------------------------------------------------------------------


def parse_args(argv=None):
    p = argparse.ArgumentParser(
        prog="mrbd-transmissibility",
        description="Draw the battery transmissibility |T_b(f)| of the linear analysis "
        "(road-referenced, docs/linear-analysis.md) for the bolted pack and the MRE mounts.",
    )
    p.add_argument(
        "--config",
        action="append",
        choices=CONFIGS,
        help="configuration to draw; repeat for several (default: bolted and mre)",
    )
    p.add_argument(
        "--current",
        type=float,
        nargs="+",
        metavar="A",
        help=f"MRE coil current(s) in A, 0..{rm.I_MAX:g} (default 0 1 2)",
    )
    p.add_argument(
        "--speed",
        type=float,
        default=20.0,
        metavar="KM/H",
        help="vehicle speed in km/h; sets the front-rear delay (default 20)",
    )
    p.add_argument(
        "--parameter-set",
        default="optimized",
        choices=sorted(rm.PARAMETER_SETS),
        help="MRE parameter set (default optimized)",
    )
    p.add_argument(
        "--f-min", type=float, default=0.5, metavar="HZ", help="lowest frequency, Hz (default 0.5)"
    )
    p.add_argument(
        "--f-max", type=float, default=30.0, metavar="HZ", help="highest frequency, Hz (default 30)"
    )
    p.add_argument(
        "--points", type=int, default=400, metavar="N", help="log-spaced frequencies (default 400)"
    )
    p.add_argument(
        "--source",
        choices=("python", "rust"),
        default="python",
        help="python: the independent reference (default); rust: mrbd-linear, the FMU's code",
    )
    p.add_argument(
        "--mrbd-linear",
        type=Path,
        metavar="PATH",
        help=f"the {LINEAR_BIN} binary for --source rust (default <checkout>/target/release/)",
    )
    p.add_argument(
        "--out",
        type=Path,
        metavar="PATH.png",
        help="the PNG (default validation/output/transmissibility.png in a checkout, "
        "else ./mrbd-output/transmissibility.png)",
    )
    p.add_argument("--csv", type=Path, metavar="PATH.csv", help="the CSV (default: the PNG's path with .csv)")
    a = p.parse_args(argv)
    a.config = a.config or list(CONFIGS)
    if a.current is not None and "mre" not in a.config:
        p.error("--current sets the MRE mounts' current; add --config mre")
    a.current = DEFAULT_CURRENTS_A if a.current is None else a.current
    for i in a.current:
        if not 0.0 <= i <= rm.I_MAX:
            p.error(f"--current {i:g} A is outside the valid range [0, {rm.I_MAX:g}] A")
    if not (math.isfinite(a.speed) and a.speed > 0.0):
        p.error(f"--speed must be a positive number of km/h, not {a.speed:g}")
    if not (math.isfinite(a.f_min) and math.isfinite(a.f_max) and a.f_min > 0.0):
        p.error("--f-min and --f-max must be positive numbers of Hz")
    if a.f_min >= a.f_max:
        p.error(f"--f-min ({a.f_min:g} Hz) must be below --f-max ({a.f_max:g} Hz)")
    if a.points < 2:
        p.error("--points must be at least 2")
    a.out = a.out or paths.output_dir("transmissibility.png")
    a.csv = a.csv or a.out.with_suffix(".csv")
    return a


def configurations(names, currents_a) -> list[Configuration]:
    out = []
    for name in dict.fromkeys(names):  # each once, in the order given
        if name == "bolted":
            out.append(Configuration("bolted"))
        else:
            out.extend(Configuration("mre", float(i)) for i in dict.fromkeys(currents_a))
    return out


def main(argv=None) -> int:
    a = parse_args(argv)
    f_hz = np.geomspace(a.f_min, a.f_max, a.points)
    try:
        exe = find_linear_tool(a.mrbd_linear) if a.source == "rust" else None
        results = curves(configurations(a.config, a.current), f_hz, a.speed, a.parameter_set, a.source, exe)
    except CommandError as e:
        print(f"mrbd-transmissibility: error: {e}", file=sys.stderr)
        return 2
    for path in (a.out, a.csv):
        path.parent.mkdir(parents=True, exist_ok=True)
    write_csv(a.csv, results)
    plot(a.out, results, a.speed, a.parameter_set, a.source)
    print(
        f"|T_b(f)| at {a.speed:g} km/h, parameter set {a.parameter_set}, "
        f"{a.points} points from {a.f_min:g} to {a.f_max:g} Hz, "
        f"source {'mrbd-linear ' + str(exe) if exe else 'Python reference'}"
    )
    width = max(len(r.config.label) for r in results)
    print(f"{'configuration':<{width}}  peak |T_b| [-]  at f [Hz]  natural frequencies [Hz]")
    for r in results:
        f_peak, t_peak, at_edge = r.peak
        modes = ", ".join(f"{f:.3f}" for f in r.modes_hz)
        edge = "  (peak at the range's edge)" if at_edge else ""
        print(f"{r.config.label:<{width}}  {t_peak:14.4f}  {f_peak:9.4f}  {modes}{edge}")
    print(f"figure: {a.out}")
    print(f"csv:    {a.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
