"""Reproduce the paper's results (Tables 3-6, Figs. 7-12) with the MRBDHalfCar FMU.

Nothing here is tuned to the paper: the FMU runs with its defaults (Table 2,
docs/), once per MRE unit reading:
  * "optimized":   Table 1 "Optimized" read in test-rig units and converted to SI
                   (the physical reading, the FMU's default);
  * "paper_units": the same printed numbers taken literally as SI (not physical;
                   it is what the paper's vehicle figures imply).

Pieces (each usable on its own; mrbd.report strings them together):
  PAPER                       every number the paper states in Sec. 3.1-3.6 and the abstract
  table3()                    the MRE element alone at 2 mm / 4 Hz (Table 3, Fig. 7)
  simulate_all()              the nine scenarios of mrbd.paper.scenarios, through the FMU
  analyse_runs()              per run: peak-to-peak, steady acceleration, Table 4/5 forms
  transmissibility_all()      T_b(f) from the Rust tool mrbd-linear, with the Python
                              reference (mrbd.reference.transmissibility) as a check
  modes_all()                 modes from the FMU's calculated parameters, the Rust tool
                              and the Python reference (mrbd.reference.modal_analysis)
  road_work_fraction()        mount dissipation as a share of the road's work (reference)
  figures()                   the PNG analogues of Figs. 7-12
  comparison_rows()           the paper-vs-FMU table, both unit readings, with reasons

Units: SI inside; the MRE element of Table 3 in test-rig units (mm, N).
"""

import math
import os
import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from mrbd import paths
from mrbd import reference as rm
from mrbd import signal_analysis as sa
from mrbd.paper import scenarios as ps

DEFAULT_FMU = ps.DEFAULT_FMU
UNIT_READINGS = ("optimized", "paper_units")
SPEEDS_KMH = ps.SPEEDS_KMH
CONFIGS = ("bolted", "mre_1A", "mre_2A")
CONFIG_LABEL = {"bolted": "WOMRBD (bolted)", "mre_1A": "MRBD 1A", "mre_2A": "MRBD 2A"}
CONFIG_STYLE = {
    "bolted": dict(color="black", lw=1.3, ls="-"),
    "mre_1A": dict(color="tab:blue", lw=1.0, ls="-"),
    "mre_2A": dict(color="tab:red", lw=1.0, ls="--"),
}
READING_TEXT = {
    "optimized": "optimized (Table 1 in test-rig units, converted to SI: physical)",
    "paper_units": "paper_units (Table 1 printed numbers taken as SI: not physical)",
}

# ---------------------------------------------------------------------------
# The paper's numbers (seed/000_23e3a303d9fa210f.txt), exactly as printed
# ---------------------------------------------------------------------------

#: Table 3: (F_min N, F_max N, "hysteresis loop area [mm^2]").
TABLE3_PAPER = {
    "yu2016_1A": (-63.25, 64.43, 2045.28),
    "optimized_1A": (-74.5, 75.97, 2249.90),
    "yu2016_2A": (-109.1, 110.16, 3356.38),
    "optimized_2A": (-114.5, 115.92, 3357.77),
}
TABLE3_LABEL = {
    "yu2016_1A": "Yu et al. 1A",
    "optimized_1A": "Optimized 1A",
    "yu2016_2A": "Yu et al. 2A",
    "optimized_2A": "Optimized 2A",
}
TABLE3_AMPLITUDE_MM = 2.0
TABLE3_FREQUENCY_HZ = 4.0

#: Table 4: {(speed km/h, config): ((v, F) restore, (v, F) compress)}; v in m/s
#: (unit not printed), F in N.
TABLE4_PAPER = {
    (10, "bolted"): ((0.91, 2.36), (-1.14, -1.63)),
    (10, "mre_1A"): ((0.04, 8.89), (-0.05, -4.54)),
    (10, "mre_2A"): ((0.08, 21.59), (-0.08, -20.14)),
    (20, "bolted"): ((0.93, 1.79), (-1.07, -1.19)),
    (20, "mre_1A"): ((0.07, 22.08), (-0.08, -21.29)),
    (20, "mre_2A"): ((0.15, 38.48), (-0.14, -35.57)),
    (30, "bolted"): ((1.08, 1.01), (-1.19, -0.34)),
    (30, "mre_1A"): ((0.10, 36.16), (-0.10, -31.19)),
    (30, "mre_2A"): ((0.18, 54.40), (-0.18, -52.13)),
}

#: Table 5: {(speed, config): (S_x,max dB/Hz, at f Hz, E_tot "kW/Hz")}.
TABLE5_PAPER = {
    (10, "bolted"): (-47.45, 5.85, 0.0109),
    (10, "mre_1A"): (-57.75, 17.19, 0.00102),
    (10, "mre_2A"): (-55.65, 14.45, 0.00186),
    (20, "bolted"): (-51.55, 8.98, 0.00532),
    (20, "mre_1A"): (-57.75, 17.19, 0.00102),
    (20, "mre_2A"): (-55.65, 14.45, 0.00186),
    (30, "bolted"): (-53.17, 12.89, 0.00285),
    (30, "mre_1A"): (-61.54, 21.09, 0.000426),
    (30, "mre_2A"): (-58.85, 18.36, 0.000784),
}

#: Table 6: {(speed, config): [(T, f Hz), ...]} in the printed row order. The
#: row "0.117 @ 24.6, 0.126 @ 22.4" at 30 km/h has no WOMRBD entry; it is read
#: as MRBD 1A and MRBD 2A by column position.
TABLE6_PAPER = {
    (10, "bolted"): [(0.229, 3.9), (0.196, 6.4), (0.682, 12.7), (0.677, 13.3), (0.540, 15.6), (0.446, 34.8)],
    (10, "mre_1A"): [(0.224, 8.1), (0.398, 12.7), (0.199, 17.6), (0.127, 39.3)],
    (10, "mre_2A"): [(0.116, 16.3)],
    (20, "bolted"): [(0.139, 3.9), (0.199, 6.4), (0.412, 12.7), (0.409, 13.3), (0.326, 15.6), (0.269, 34.8)],
    (20, "mre_1A"): [(0.109, 8.1), (0.134, 12.9), (0.135, 13.9), (0.189, 18.9), (0.065, 39.2)],
    (20, "mre_2A"): [(0.079, 13.6), (0.116, 19.9)],
    (30, "bolted"): [(0.122, 3.9), (0.104, 6.4), (0.361, 12.7), (0.359, 13.3), (0.286, 15.6), (0.236, 34.8)],
    (30, "mre_1A"): [(0.069, 8.1), (0.083, 12.9), (0.082, 13.9), (0.069, 17.7), (0.117, 24.6), (0.043, 39.1)],
    (30, "mre_2A"): [(0.086, 13.4), (0.126, 22.4)],
}

#: The other numbers of Sec. 3.2-3.6 and the abstract.
PAPER = {
    "excitation_hz": {10: 1.39, 20: 2.78, 30: 4.17},
    "road_amplitude_m": 0.035,
    "ptp_reduction_pct": 94.88,
    # Sec. 3.3 "stable" accelerations, m/s^2. The sentence on 1A ("0.002 m/s^2 and
    # 0.01 m/s^2 lower than MRBD 2A") is ambiguous; read as the 1A values.
    "steady_acc": {
        (10, "mre_2A"): 0.014,
        (20, "mre_2A"): 0.014,
        (10, "mre_1A"): 0.002,
        (20, "mre_1A"): 0.01,
        (30, "mre_1A"): 0.001,
        (30, "mre_2A"): 0.003,
    },
    # Sec. 3.4 text: 54.4 N and -52.43 N (Table 4 prints -52.13 N), 36.16 / -31.19 N.
    "sec34_text": {(30, "mre_2A"): (54.4, -52.43), (30, "mre_1A"): (36.16, -31.19)},
    # Abstract: MRBD 2A peak 0.086 at 13.4 Hz (the 30 km/h entry of Table 6).
    "abstract_peak": (30, "mre_2A", 0.086, 13.4),
    # Abstract / Sec. 3.5: "efficiencies" at 20 km/h.
    "efficiency_pct": {"mre_1A": 51.4, "mre_2A": 39.3},
}

# ---------------------------------------------------------------------------
# Table 3: the MRE element alone (test rig)
# ---------------------------------------------------------------------------


def table1_column(name: str) -> dict:
    """Table 1 column as printed, e.g. 'optimized_2A' -> {k0, c0, alpha, beta}
    in test-rig units (N/mm, N*s/mm, N, 1/mm)."""
    source, current = name.rsplit("_", 1)
    return dict(rm.TABLE1[source][int(current[0])])


def hysteresis_loop(params: dict, amplitude=TABLE3_AMPLITUDE_MM, frequency_hz=TABLE3_FREQUENCY_HZ, n=4001):
    """One cycle of F = k0 d + c0 d' + alpha sinh(beta d), d = X sin(w t).

    params and amplitude in any consistent unit system (test rig: mm, N).
    Returns (t, d, F) with n samples over exactly one period, end included."""
    w = 2.0 * math.pi * frequency_hz
    t = np.linspace(0.0, 1.0 / frequency_hz, n)
    d = amplitude * np.sin(w * t)
    dd = amplitude * w * np.cos(w * t)
    F = params["k0"] * d + params["c0"] * dd + params["alpha"] * np.sinh(params["beta"] * d)
    return t, d, F


def table3(n=4001) -> list[dict]:
    """Table 3 for the four columns of Table 1, in both unit readings.

    Test-rig reading (d in mm, F in N): F_min, F_max, the loop integral
    W = closed integral of F dd [N*mm] by the trapezoidal rule over the sampled
    cycle and analytically (pi c0 w X^2), and "area" = 10 W, which docs/mre-mount.md reads
    as what Table 3 prints as [mm^2]. SI-literal reading (the printed numbers as
    N/m, N*s/m, N, 1/m; d = 0.002 m): the same quantities, W converted to N*mm.
    """
    rows = []
    w = 2.0 * math.pi * TABLE3_FREQUENCY_HZ
    for name, (pmin, pmax, parea) in TABLE3_PAPER.items():
        par = table1_column(name)
        _, d, F = hysteresis_loop(par, n=n)
        loop = float(np.trapezoid(F, d))  # closed loop: integral of F dd, N*mm
        analytic = math.pi * par["c0"] * w * TABLE3_AMPLITUDE_MM**2
        _, d_si, F_si = hysteresis_loop(par, amplitude=TABLE3_AMPLITUDE_MM / 1000.0, n=n)
        loop_si_nmm = float(np.trapezoid(F_si, d_si)) * 1000.0
        row = {
            "name": name,
            "label": TABLE3_LABEL[name],
            "params": par,
            "F_min": float(F.min()),
            "F_max": float(F.max()),
            "loop_Nmm": loop,
            "loop_analytic_Nmm": analytic,
            "area": 10.0 * loop,
            "area_analytic": 10.0 * analytic,
            "paper": {"F_min": pmin, "F_max": pmax, "area": parea},
            "si_literal": {
                "F_min": float(F_si.min()),
                "F_max": float(F_si.max()),
                "area": 10.0 * loop_si_nmm,
            },
        }
        row["area_err_pct"] = 100.0 * (row["area"] - parea) / parea
        row["F_max_err_pct"] = 100.0 * (row["F_max"] - pmax) / pmax
        row["F_min_err_pct"] = 100.0 * (row["F_min"] - pmin) / pmin
        rows.append(row)
    return rows


# ---------------------------------------------------------------------------
# FMU runs
# ---------------------------------------------------------------------------


def simulate_all(
    fmu=DEFAULT_FMU, parameter_set="optimized", stop_time=20.0, output_interval=1e-3, log=None
) -> dict:
    """The paper's nine scenarios through the FMU (scenarios.run_scenario).

    Returns {"runs": {(speed, config): (Scenario, result)}, "wall_s": {...},
    "messages": [FMU log lines], "parameter_set": ...}."""
    import fmpy

    fmu = Path(fmu)
    md = fmpy.read_model_description(str(fmu))
    out = {"runs": {}, "wall_s": {}, "messages": [], "parameter_set": parameter_set}
    with tempfile.TemporaryDirectory(prefix="mrbd_repro_") as tmp:
        unzipdir = fmpy.extract(str(fmu), unzipdir=tmp)
        for sc in ps.scenarios():
            t0 = time.perf_counter()
            res = ps.run_scenario(
                unzipdir,
                sc,
                parameter_set,
                stop_time,
                output_interval,
                md,
                log=lambda m, name=sc.name: out["messages"].append(f"{name}: {m}"),
            )
            key = (int(sc.speed_kmh), sc.config)
            out["runs"][key] = (sc, res)
            out["wall_s"][key] = time.perf_counter() - t0
            if log:
                log(f"{parameter_set} {sc.name}: {len(res)} samples in {out['wall_s'][key]:.2f} s")
    return out


def _col(res, name):
    return np.asarray(res[name], dtype=float)


def analyse_runs(sim: dict) -> dict:
    """Per run of simulate_all(): the quantities the paper reports.

    {(speed, config): {ptp_z [m], steady_acc [m/s^2] (max |a| for t >= 0.6 t_end),
    table4 (front mount force vs battery velocity, whole run), energy (energy_balance
    of battery.a), psd_a (f, S), psd_z (f, S), psd_z_peak, t_end}}"""
    out = {}
    for key, (_sc, res) in sim["runs"].items():
        t = _col(res, "time")
        a = _col(res, "battery.a")
        z = _col(res, "battery.z")
        fs = sa.sample_rate(t)
        fa, Sa = sa.psd(a, fs)
        fz, Sz = sa.psd(z, fs)
        out[key] = {
            "t_end": float(t[-1]),
            "fs": fs,
            "ptp_z": float(np.ptp(z)),
            "steady_acc": sa.steady_amplitude(t, a),
            "peak_acc": float(np.max(np.abs(a))),
            "vmax": float(np.max(np.abs(_col(res, "battery.v")))),
            "table4": sa.force_velocity_peaks(_col(res, "battery.v"), _col(res, "mount.front.force")),
            "table4_rear": sa.force_velocity_peaks(_col(res, "battery.v"), _col(res, "mount.rear.force")),
            "energy": sa.energy_balance(t, a, _col(res, "mount.power"), _col(res, "mount.energy")),
            "energy_z": sa.energy_balance(
                t, z, _col(res, "mount.power"), _col(res, "mount.energy"), signal_unit="m"
            ),
            "psd_a": (fa, Sa),
            "psd_z": (fz, Sz),
            "psd_z_peak": sa.psd_peak(fz, Sz),
        }
    return out


def ptp_reductions(analysis: dict) -> dict:
    """{(speed, config): % reduction of peak-to-peak battery.z vs bolted}."""
    out = {}
    for (v, cfg), r in analysis.items():
        if cfg != "bolted" and (v, "bolted") in analysis:
            out[(v, cfg)] = sa.peak_to_peak_reduction(analysis[(v, "bolted")]["ptp_z"], r["ptp_z"])
    return out


def road_work_fraction(
    parameter_set, speed_kmh=20, stop_time=20.0, output_interval=1e-3, fmu_energy=None
) -> dict:
    """Share of the road's work that the mounts dissipate, 0..stop_time.

    The FMU does not output the road's work, so it comes from the Python
    reference's energy audit (mrbd.reference.energy_budget), which also gives
    its own mount dissipation to check the FMU's mount.energy against.
    fmu_energy: {config: FMU mount.energy at the end [J]}.
    Returns {config: {road_work J, E_dis_ref J, E_dis_fmu J, pct}}."""
    t = np.arange(int(round(stop_time / output_interval)) + 1) * output_interval
    out = {}
    for cfg, cur in (("mre_1A", 1.0), ("mre_2A", 2.0)):
        e = rm.energy_budget(
            t,
            speed=speed_kmh / 3.6,
            mount="mre",
            current=cur,
            parameter_set=parameter_set,
            rtol=1e-9,
            atol=1e-12,
        )
        w = float(e["road_work"][-1])
        ref = float(e["dissipated_mount"][-1])
        fm = (fmu_energy or {}).get(cfg, math.nan)
        out[cfg] = {
            "road_work": w,
            "E_dis_ref": ref,
            "E_dis_fmu": fm,
            "pct": 100.0 * (fm if math.isfinite(fm) else ref) / w,
        }
    return out


# ---------------------------------------------------------------------------
# Linear analysis: the Rust tool, the FMU's calculated parameters, the reference
# ---------------------------------------------------------------------------

LINEAR_BIN = "mrbd-linear"


def build_linear_tool(log=None) -> Path | None:
    """Builds the Rust tool once (cargo build --release -p mrbd-fmu --bin
    mrbd-linear) and returns the binary, or None if that fails."""
    cmd = ["cargo", "build", "--release", "-q", "-p", "mrbd-fmu", "--bin", LINEAR_BIN]
    try:
        p = subprocess.run(
            cmd, cwd=paths.require_checkout(LINEAR_BIN), capture_output=True, text=True, timeout=900
        )
    except (OSError, subprocess.TimeoutExpired, paths.CheckoutError) as e:
        if log:
            log(f"cannot build {LINEAR_BIN}: {e}")
        return None
    exe = paths.target_dir() / "release" / LINEAR_BIN
    if p.returncode != 0 or not exe.is_file():
        if log:
            log(f"cannot build {LINEAR_BIN} (exit {p.returncode}): {p.stderr.strip()[-400:]}")
        return None
    return exe


_MODE_LINE = re.compile(r"^\s*(\d+)\s+([-+0-9.eE]+)\s+([-+0-9.eE]+)\s*$")


def run_linear_tool(exe, mount, current, parameter_set, speed_kmh, csv_path):
    """One call of `mrbd-linear`; returns {"modes": [(f Hz, zeta)], "f", "road",
    "wheel", "stdout"}. Raises RuntimeError on failure."""
    cmd = [
        str(exe),
        "--mount",
        mount,
        "--current",
        f"{current:g}",
        "--parameter-set",
        parameter_set,
        "--speed-kmh",
        f"{speed_kmh:g}",
        "--csv",
        str(csv_path),
    ]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    modes = [
        (float(m.group(2)), float(m.group(3))) for m in map(_MODE_LINE.match, p.stdout.splitlines()) if m
    ]
    data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
    with open(csv_path) as fh:
        header = fh.readline().strip()
    if header != "frequency [Hz],road_transmissibility [1],wheel_transmissibility [1]":
        raise RuntimeError(f"unexpected CSV header from {LINEAR_BIN}: {header!r}")
    return {
        "modes": modes,
        "f": data[:, 0],
        "road": data[:, 1],
        "wheel": data[:, 2],
        "stdout": p.stdout,
        "command": " ".join(["mrbd-linear"] + cmd[1:-2]),
    }


def reference_transmissibility(f_hz, speed_kmh, mount, current, parameter_set):
    """Road- and wheel-referenced T_b(f) from the Python reference's matrices.

    road = |Z_b| / sqrt(|Z_r1|^2 + |Z_r2|^2) (mrbd.reference.transmissibility),
    wheel = |Z_b| / sqrt(|Z_u1|^2 + |Z_u2|^2) (the paper's Eq. 40 literally)."""
    road = rm.transmissibility(
        f_hz, speed_kmh / 3.6, mount=mount, current=current, parameter_set=parameter_set
    )
    M, C, K = rm.linear_matrices(mount, current, parameter_set)
    p = rm.vehicle_params()
    n = M.shape[0]
    xb = rm.battery_cg_on_chassis(p)
    wheel = np.empty(len(f_hz))
    for i, f in enumerate(f_hz):
        w = 2 * math.pi * f
        B = np.zeros(n, dtype=complex)
        B[0] = p["k_t1"] + 1j * w * p["c_t1"]
        B[1] = (p["k_t2"] + 1j * w * p["c_t2"]) * np.exp(-1j * w * (p["l_f"] + p["l_r"]) / (speed_kmh / 3.6))
        Z = np.linalg.solve(-w * w * M + 1j * w * C + K, B)
        zb = Z[4] if n == 6 else Z[2] - xb * Z[3]
        wheel[i] = abs(zb) / math.sqrt(abs(Z[0]) ** 2 + abs(Z[1]) ** 2)
    return road, wheel


def _mount_current(cfg):
    return ("bolted", 2.0) if cfg == "bolted" else ("mre", float(cfg[4:-1]))


def transmissibility_all(parameter_set, exe=None, workdir=None, log=None) -> dict:
    """T_b(f) for every (speed, config), from the Rust tool when `exe` is given
    (else from the Python reference alone, flagged source="reference").

    Returns {(speed, config): {f, road, wheel, road_ref, wheel_ref, source,
    max_rel_diff, peaks_road, peaks_wheel, modes_cli, command}}."""
    out = {}
    workdir = Path(workdir or tempfile.mkdtemp(prefix="mrbd_linear_"))
    workdir.mkdir(parents=True, exist_ok=True)
    for v in SPEEDS_KMH:
        for cfg in CONFIGS:
            mount, cur = _mount_current(cfg)
            entry = {"source": "reference", "modes_cli": None, "command": None}
            if exe is not None:
                csv_path = workdir / f"T_{parameter_set}_{v:g}kmh_{cfg}.csv"
                r = run_linear_tool(exe, mount, cur, parameter_set, v, csv_path)
                entry.update(
                    f=r["f"],
                    road=r["road"],
                    wheel=r["wheel"],
                    source=LINEAR_BIN,
                    modes_cli=r["modes"],
                    command=r["command"],
                )
            else:
                entry["f"] = np.geomspace(0.1, 50.0, 400)
            road_ref, wheel_ref = reference_transmissibility(entry["f"], v, mount, cur, parameter_set)
            entry["road_ref"], entry["wheel_ref"] = road_ref, wheel_ref
            if exe is None:
                entry["road"], entry["wheel"] = road_ref, wheel_ref
            entry["max_rel_diff"] = float(
                max(
                    np.max(np.abs(entry["road"] - road_ref) / road_ref),
                    np.max(np.abs(entry["wheel"] - wheel_ref) / wheel_ref),
                )
            )
            entry["peaks_road"] = sa.transmissibility_peaks(entry["f"], entry["road"])
            entry["peaks_wheel"] = sa.transmissibility_peaks(entry["f"], entry["wheel"])
            out[(int(v), cfg)] = entry
    if log:
        log(
            f"{parameter_set}: T_b(f) for {len(out)} cases from "
            f"{'mrbd-linear' if exe else 'the Python reference only'}"
        )
    return out


def fmu_modes(fmu, parameter_set, log=None) -> dict | None:
    """modes.frequency[1..6] and modes.dampingRatio[1..6] after initialisation,
    for each config. Returns {config: (freqs, zetas)} or None if the FMU has no
    such variables."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    from mrbd import fmi_logging

    md = fmpy.read_model_description(str(fmu))
    var = {v.name: v for v in md.modelVariables}
    f_names = [f"modes.frequency[{i}]" for i in range(1, 7)]
    z_names = [f"modes.dampingRatio[{i}]" for i in range(1, 7)]
    if not all(n in var for n in f_names + z_names):
        if log:
            log("the FMU has no modes.frequency[i] / modes.dampingRatio[i]")
        return None
    out = {}
    with tempfile.TemporaryDirectory(prefix="mrbd_modes_") as tmp:
        unzipdir = fmpy.extract(str(fmu), unzipdir=tmp)
        for cfg in CONFIGS:
            mount, cur = _mount_current(cfg)
            inst = FMU2Slave(
                guid=md.guid,
                unzipDirectory=unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName=f"modes_{parameter_set}_{cfg}",
            )
            inst.instantiate(callbacks=fmi_logging.callbacks())
            try:
                inst.setupExperiment(startTime=0.0)
                inst.setInteger(
                    [var["mount"].valueReference], [ps.MOUNT_BOLTED if mount == "bolted" else ps.MOUNT_MRE]
                )
                inst.setInteger([var["mre.parameterSet"].valueReference], [ps.PARAMETER_SETS[parameter_set]])
                inst.setReal([var["current"].valueReference], [cur])
                inst.enterInitializationMode()
                inst.exitInitializationMode()
                fr = np.array(inst.getReal([var[n].valueReference for n in f_names]))
                zr = np.array(inst.getReal([var[n].valueReference for n in z_names]))
                inst.terminate()
            finally:
                inst.freeInstance()
            out[cfg] = (fr, zr)
    return out


def modes_all(fmu, parameter_set, trans=None, log=None) -> dict:
    """{config: {"fmu": (f, zeta) or None, "cli": [(f, zeta)] or None,
    "reference": (f, zeta)}}; the CLI modes are those printed for 20 km/h."""
    fm = fmu_modes(fmu, parameter_set, log)
    out = {}
    for cfg in CONFIGS:
        mount, cur = _mount_current(cfg)
        f_ref, z_ref, _ = rm.modal_analysis(mount, cur, parameter_set)
        cli = trans.get((20, cfg), {}).get("modes_cli") if trans else None
        out[cfg] = {"fmu": fm[cfg] if fm else None, "cli": cli or None, "reference": (f_ref, z_ref)}
    return out


# ---------------------------------------------------------------------------
# Figures (matplotlib, Agg)
# ---------------------------------------------------------------------------


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path, dpi=90):
    """Save as a palette PNG (256 colours): a third of the size of a full-colour
    PNG for these line plots, which matters because validation.html embeds them."""
    import io

    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    _plt().close(fig)
    buf.seek(0)
    with Image.open(buf) as im:
        im.convert("RGB").quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(
            path, format="PNG", optimize=True
        )
    return path


def fig7_hysteresis(t3, sim, reading, path):
    """Fig. 7 analogue: (a) 1A, (b) 2A element loops at 2 mm / 4 Hz for Yu et al.
    and Optimized in the given unit reading, (c) the in-vehicle front mount loop
    (force vs deflection) from the FMU at 30 km/h, last 40 % of the run."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6))
    si = reading == "paper_units"
    for ax, cur in zip(axes[:2], ("1A", "2A")):
        for src, style in (
            ("yu2016", dict(color="tab:gray", ls="--")),
            ("optimized", dict(color="tab:red", ls="-")),
        ):
            name = f"{src}_{cur}"
            par = table1_column(name)
            amp = TABLE3_AMPLITUDE_MM / 1000.0 if si else TABLE3_AMPLITUDE_MM
            _, d, F = hysteresis_loop(par, amplitude=amp)
            row = next(r for r in t3 if r["name"] == name)
            area = row["si_literal"]["area"] if si else row["area"]
            ax.plot(
                d * (1000.0 if si else 1.0),
                F,
                label=f"{TABLE3_LABEL[name]}: F {F.min():.3g}..{F.max():.3g} N, 10∮F dδ = {area:.4g}",
                **style,
            )
            pmin, pmax, parea = TABLE3_PAPER[name]
            for k, fval in enumerate((pmin, pmax) if not si else ()):
                ax.axhline(
                    fval,
                    color=style["color"],
                    ls=":",
                    lw=1.0,
                    label=(f"paper Table 3 ({TABLE3_LABEL[name]}): F {pmin}..{pmax} N, area {parea}")
                    if k == 0
                    else None,
                )
        ax.set_xlabel("displacement δ [mm]")
        ax.set_ylabel("force F [N]")
        units = (
            "printed numbers as SI, δ = 0.002 m (paper's ±64..116 N are off scale)"
            if si
            else "test-rig units: δ in mm, F in N"
        )
        ax.set_title(f"({'a' if cur == '1A' else 'b'}) MRE element {cur}, 2 mm, 4 Hz\n{units}", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    ax = axes[2]
    for cfg in ("mre_1A", "mre_2A"):
        _sc, res = sim["runs"][(30, cfg)]
        t = _col(res, "time")
        keep = sa.steady_window(t)
        ax.plot(
            _col(res, "mount.front.deflection")[keep] * 1000,
            _col(res, "mount.front.force")[keep],
            label=CONFIG_LABEL[cfg],
            **CONFIG_STYLE[cfg],
        )
    ax.set_xlabel("front mount deflection [mm]")
    ax.set_ylabel("front mount force on battery [N]")
    ax.set_title(f"(c) in the vehicle (FMU), 30 km/h, t ≥ {0.6 * float(t[-1]):.3g} s", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(f"Fig. 7 analogue: MRE hysteresis loops — {READING_TEXT[reading]}", fontsize=11)
    fig.tight_layout()
    return _save(fig, path)


def _bottom_legend(fig, axes_list, ncol=4):
    """One legend for the whole figure, below the panels, without duplicates."""
    seen = {}
    for ax in axes_list:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    fig.legend(
        list(seen.values()), list(seen.keys()), loc="lower center", ncol=ncol, fontsize=8, frameon=False
    )


def _speed_rows(sim, ylabel, fn, title, path, overlay=None):
    """Rows = speeds; left column all three configs, right column the MRE runs
    alone (own scale, where the paper's values are drawn by `overlay`)."""
    plt = _plt()
    n = len(SPEEDS_KMH)
    fig, axes = plt.subplots(n, 2, figsize=(15, 2.8 * n + 0.9), sharex=True, squeeze=False)
    for i, v in enumerate(SPEEDS_KMH):
        for j, cfgs in enumerate((CONFIGS, ("mre_1A", "mre_2A"))):
            ax = axes[i][j]
            for cfg in cfgs:
                _sc, res = sim["runs"][(int(v), cfg)]
                ax.plot(_col(res, "time"), fn(res), label=CONFIG_LABEL[cfg], **CONFIG_STYLE[cfg])
            if overlay and j == 1:
                overlay(ax, int(v))
            what = "bolted and MRE" if j == 0 else "MRE only (own scale)"
            ax.set_title(
                f"{v:g} km/h (excitation {v / 3.6 / ps.ROAD_WAVELENGTH_M:.2f} Hz): {what}", fontsize=10
            )
            ax.set_ylabel(ylabel)
            ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle(title, fontsize=11)
    _bottom_legend(fig, axes.ravel(), ncol=5)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    return _save(fig, path)


def fig8_displacement(sim, reading, path):
    """Fig. 8 analogue: battery displacement vs time, rows = speeds."""
    return _speed_rows(
        sim,
        "battery.z [mm]",
        lambda r: _col(r, "battery.z") * 1000,
        f"Fig. 8 analogue: battery displacement — {READING_TEXT[reading]}",
        path,
    )


def fig9_acceleration(sim, reading, path):
    """Fig. 9 analogue: battery acceleration vs time, with the Sec. 3.3 "stable"
    values of the paper drawn as dotted ± levels on the MRE-only panels."""

    def overlay(ax, v):
        for cfg in ("mre_1A", "mre_2A"):
            val = PAPER["steady_acc"].get((v, cfg))
            if val is not None:
                for s in (1, -1):
                    ax.axhline(
                        s * val,
                        color=CONFIG_STYLE[cfg]["color"],
                        ls=":",
                        lw=1.4,
                        label=f"paper Sec. 3.3 'stable' {CONFIG_LABEL[cfg]} (±)" if s > 0 else None,
                    )

    return _speed_rows(
        sim,
        "battery.a [m/s²]",
        lambda r: _col(r, "battery.a"),
        f"Fig. 9 analogue: battery acceleration — {READING_TEXT[reading]}",
        path,
        overlay,
    )


def fig10_force_velocity(sim, reading, path):
    """Fig. 10 analogue: front mount force on the battery vs battery velocity,
    whole run, with the paper's Table 4 points; bottom row MRE only."""
    plt = _plt()
    fig, axes = plt.subplots(2, len(SPEEDS_KMH), figsize=(16, 9))
    for j, v in enumerate(SPEEDS_KMH):
        for i, cfgs in enumerate((CONFIGS, ("mre_1A", "mre_2A"))):
            ax = axes[i][j]
            vs, Fs = [], []
            for cfg in cfgs:
                _sc, res = sim["runs"][(int(v), cfg)]
                vs.append(_col(res, "battery.v"))
                Fs.append(_col(res, "mount.front.force"))
                ax.plot(vs[-1], Fs[-1], label=CONFIG_LABEL[cfg], **CONFIG_STYLE[cfg])
            if i == 1:  # the MRE runs' own scale; paper points outside it are left out
                vlim = 1.15 * max(np.max(np.abs(x)) for x in vs)
                flim = 1.15 * max(np.max(np.abs(x)) for x in Fs)
                ax.set_xlim(-vlim, vlim)
                ax.set_ylim(-flim, flim)
                ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
            off = 0
            for cfg in cfgs:
                pts = TABLE4_PAPER[(int(v), cfg)]
                if i == 1:
                    keep = [p for p in pts if abs(p[0]) <= vlim and abs(p[1]) <= flim]
                    off += len(pts) - len(keep)
                    pts = keep
                ax.plot(
                    [p[0] for p in pts],
                    [p[1] for p in pts],
                    "o",
                    mfc="none",
                    ms=8,
                    color=CONFIG_STYLE[cfg]["color"],
                    label=f"paper Table 4 {CONFIG_LABEL[cfg]}",
                )
            what = "bolted and MRE" if i == 0 else "MRE only (own scale)"
            if off:
                what += f"; {off} paper points off scale"
            ax.set_title(f"({'abc'[j]}) {v:g} km/h: {what}", fontsize=10)
            ax.set_xlabel("battery velocity battery.v [m/s]")
            ax.set_ylabel("front mount force on battery [N]")
            ax.grid(True, alpha=0.3)
    fig.suptitle(
        f"Fig. 10 analogue: front mount force vs battery velocity (whole run) — {READING_TEXT[reading]}",
        fontsize=11,
    )
    _bottom_legend(fig, axes.ravel(), ncol=6)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    return _save(fig, path)


def fig11_psd(analysis, reading, path):
    """Fig. 11 analogue: Welch PSD of battery acceleration (top) and displacement
    (bottom) in dB/Hz, 0-50 Hz, with the paper's Table 5 peaks on the top row."""
    plt = _plt()
    fig, axes = plt.subplots(2, len(SPEEDS_KMH), figsize=(16, 8), sharex=True)
    for j, v in enumerate(SPEEDS_KMH):
        for cfg in CONFIGS:
            r = analysis[(int(v), cfg)]
            for i, key in enumerate(("psd_a", "psd_z")):
                f, S = r[key]
                keep = (f > 0) & (f <= sa.PSD_FMAX)
                axes[i][j].plot(f[keep], sa.to_db(S[keep]), label=CONFIG_LABEL[cfg], **CONFIG_STYLE[cfg])
            db, fp, _ = TABLE5_PAPER[(int(v), cfg)]
            axes[0][j].plot(
                fp,
                db,
                "o",
                mfc="none",
                ms=9,
                color=CONFIG_STYLE[cfg]["color"],
                label=f"paper Table 5 {CONFIG_LABEL[cfg]} (signal not stated)",
            )
        axes[0][j].set_title(f"({'abc'[j]}) {v:g} km/h: battery acceleration", fontsize=10)
        axes[1][j].set_title(f"{v:g} km/h: battery displacement", fontsize=10)
        axes[0][j].set_ylabel("PSD [dB re 1 (m/s²)²/Hz]")
        axes[1][j].set_ylabel("PSD [dB re 1 m²/Hz]")
        axes[1][j].set_xlabel("frequency [Hz]")
        for i in range(2):
            axes[i][j].grid(True, alpha=0.3)
            axes[i][j].set_xlim(0, sa.PSD_FMAX)
    _bottom_legend(fig, axes.ravel(), ncol=6)
    fig.suptitle(
        f"Fig. 11 analogue: Welch PSD (Hann, 4096 samples, 50 % overlap, transient "
        f"included) — {READING_TEXT[reading]}",
        fontsize=11,
    )
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    return _save(fig, path)


def fig12_transmissibility(trans, reading, path):
    """Fig. 12 analogue: road- (top) and wheel-referenced (bottom) T_b(f) from
    mrbd-linear (lines) and the Python reference (markers), Table 6 points."""
    plt = _plt()
    fig, axes = plt.subplots(2, len(SPEEDS_KMH), figsize=(16, 8.4), sharex=True)
    for j, v in enumerate(SPEEDS_KMH):
        for cfg in CONFIGS:
            e = trans[(int(v), cfg)]
            st = CONFIG_STYLE[cfg]
            for i, (key, ref) in enumerate((("road", "road_ref"), ("wheel", "wheel_ref"))):
                ax = axes[i][j]
                ax.loglog(e["f"], e[key], label=f"{CONFIG_LABEL[cfg]} ({e['source']})", **st)
                ax.loglog(
                    e["f"][::12],
                    e[ref][::12],
                    "+",
                    color=st["color"],
                    ms=6,
                    label=f"{CONFIG_LABEL[cfg]} (Python reference)",
                )
            pts = TABLE6_PAPER[(int(v), cfg)]
            for i in range(2):
                axes[i][j].plot(
                    [p[1] for p in pts],
                    [p[0] for p in pts],
                    "o",
                    mfc="none",
                    ms=7,
                    color=st["color"],
                    label=f"paper Table 6 {CONFIG_LABEL[cfg]}" if i == 0 else None,
                )
        axes[0][j].set_title(
            f"({'abc'[j]}) {v:g} km/h: road-referenced T_b (docs/linear-analysis.md)", fontsize=10
        )
        axes[1][j].set_title(f"{v:g} km/h: wheel-referenced T_b (Eq. 40 literally)", fontsize=10)
        for i in range(2):
            ax = axes[i][j]
            ax.axvline(10.0, color="gray", lw=0.8, ls=":")
            ax.grid(True, which="both", alpha=0.25)
            ax.set_ylabel("T_b [1]")
            ax.set_xlim(0.1, 50)
        axes[1][j].set_xlabel("frequency [Hz]")
    _bottom_legend(fig, axes.ravel(), ncol=5)
    fig.suptitle(f"Fig. 12 analogue: battery transmissibility — {READING_TEXT[reading]}", fontsize=11)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    return _save(fig, path)


def figures(out_dir, reading, t3, sim, analysis, trans) -> dict:
    """All PNGs for one unit reading; returns {figure key: path}."""
    out_dir = Path(out_dir)
    return {
        "fig7": fig7_hysteresis(t3, sim, reading, out_dir / f"fig7_hysteresis_{reading}.png"),
        "fig8": fig8_displacement(sim, reading, out_dir / f"fig8_displacement_{reading}.png"),
        "fig9": fig9_acceleration(sim, reading, out_dir / f"fig9_acceleration_{reading}.png"),
        "fig10": fig10_force_velocity(sim, reading, out_dir / f"fig10_force_velocity_{reading}.png"),
        "fig11": fig11_psd(analysis, reading, out_dir / f"fig11_psd_{reading}.png"),
        "fig12": fig12_transmissibility(trans, reading, out_dir / f"fig12_transmissibility_{reading}.png"),
    }


# ---------------------------------------------------------------------------
# Comparison with the paper
# ---------------------------------------------------------------------------


def battery_modes(parameter_set, current):
    """The modes in which the battery moves most (kinetic energy share of z_b and
    theta_b above 50 %), from the Python reference's matrices: [(f Hz, share)]."""
    from scipy.linalg import eigh

    M, _C, K = rm.linear_matrices("mre", current, parameter_set)
    lam, phi = eigh(K, M)
    out = []
    for i in range(lam.size):
        v = phi[:, i]
        e = v * (M @ v)
        share = float(e[4:].sum() / e.sum())
        if share > 0.5:
            out.append((float(math.sqrt(lam[i]) / (2 * math.pi)), share))
    return out


def interp_loglog(f, y, f0):
    """y(f0) by linear interpolation of log y over log f."""
    return float(np.exp(np.interp(math.log(f0), np.log(f), np.log(y))))


def psd_db_at(f, S, f0):
    """PSD in dB at f0, interpolated linearly in dB."""
    keep = f > 0
    return float(np.interp(f0, f[keep], sa.to_db(S[keep])))


def status(paper, value, rtol=0.10):
    """'agrees' (within rtol), 'within x2' (same sign, ratio 0.5..2), 'differs',
    or 'n/a' when either is missing."""
    if value is None or paper is None or not (math.isfinite(value) and math.isfinite(paper)):
        return "n/a"
    if paper == 0:
        return "agrees" if abs(value) <= rtol else "differs"
    rel = abs(value - paper) / abs(paper)
    if rel <= rtol:
        return "agrees"
    ratio = value / paper
    return "within x2" if 0.5 <= ratio <= 2.0 else "differs"


_RANK = {"agrees": 0, "residual": 1, "within x2": 1, "differs": 2, "n/a": 3}


def worst(*states):
    return max(states, key=lambda s: _RANK[s])


def g(x, sig=3):
    """Number to text with `sig` significant digits."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    return f"{x:.{sig}g}"


def paper_efficiency_candidates() -> dict:
    """Ratios of the paper's own Table 5 entries at 20 km/h, to show that none
    gives the stated 51.4 % / 39.3 %. {name: (1A %, 2A %)}"""
    wo = TABLE5_PAPER[(20, "bolted")]
    a1, a2 = TABLE5_PAPER[(20, "mre_1A")], TABLE5_PAPER[(20, "mre_2A")]
    lin = lambda db: 10 ** (db / 10)  # noqa: E731
    return {
        "E_tot(MRBD) / E_tot(WOMRBD)": (100 * a1[2] / wo[2], 100 * a2[2] / wo[2]),
        "1 - E_tot(MRBD) / E_tot(WOMRBD)": (100 * (1 - a1[2] / wo[2]), 100 * (1 - a2[2] / wo[2])),
        "S_max(MRBD) / S_max(WOMRBD), linear": (100 * lin(a1[0]) / lin(wo[0]), 100 * lin(a2[0]) / lin(wo[0])),
        "(E_tot - S_max,linear) / E_tot": (
            100 * (a1[2] - lin(a1[0])) / a1[2],
            100 * (a2[2] - lin(a2[0])) / a2[2],
        ),
    }


def context(R) -> dict:
    """Numbers the reasons quote: battery modes per reading and current, the
    ranges of a few results."""
    c = {}
    for rd in UNIT_READINGS:
        if rd not in R:
            continue
        bm = {cur: battery_modes(rd, cur) for cur in (1.0, 2.0)}
        allf = [f for cur in bm for f, _ in bm[cur]]
        red = R[rd]["ptp_red"]
        an = R[rd]["analysis"]
        c[rd] = {
            "bm": bm,
            "bm_lo": min(allf),
            "bm_hi": max(allf),
            "bm_text": "; ".join(
                f"{cur:g} A: " + ", ".join(f"{f:.2f}" for f, _ in bm[cur]) + " Hz" for cur in bm
            ),
            "red_lo": min(red.values()),
            "red_hi": max(red.values()),
            "acc_mre": [an[k]["steady_acc"] for k in an if k[1] != "bolted"],
            "F_mre": [
                max(an[k]["table4"]["restore"][1], -an[k]["table4"]["compress"][1])
                for k in an
                if k[1] != "bolted"
            ],
            "F_bolt": [
                max(an[k]["table4"]["restore"][1], -an[k]["table4"]["compress"][1])
                for k in an
                if k[1] == "bolted"
            ],
        }
    return c


def comparison_rows(R) -> list[dict]:
    """Every number of Sec. 3.1-3.6 and the abstract, with the FMU's value under
    both unit readings, a status per reading and a one-line reason.

    R: {"table3": table3(), "optimized": {...}, "paper_units": {...}} where each
    reading holds analysis, ptp_red, trans, road_work (see mrbd.report)."""
    C = context(R)
    rows = []

    def add(section, item, paper, vals, states, reason):
        rows.append(
            {
                "section": section,
                "item": item,
                "paper": paper,
                "optimized": vals.get("optimized", "n/a"),
                "paper_units": vals.get("paper_units", "n/a"),
                "status_optimized": states.get("optimized", "n/a"),
                "status_paper_units": states.get("paper_units", "n/a"),
                "reason": reason,
            }
        )

    # --- Sec. 3.1, Table 3 -------------------------------------------------
    for r in R["table3"]:
        p = r["paper"]
        si = r["si_literal"]
        for key, label, unit in (
            ("F_min", "F_min", "N"),
            ("F_max", "F_max", "N"),
            ("area", "loop area 10·∮F dδ", '"mm²"'),
        ):
            v_opt = r[key]
            v_si = si[key]
            if key == "area":
                st_opt = "agrees" if abs(r["area_err_pct"]) <= 0.5 else "differs"
            else:  # the known, unexplained 2-6 % residual (docs/paper-differences.md)
                st_opt = "residual" if abs(r[f"{key}_err_pct"]) <= 6.0 else "differs"
            if key == "area":
                reason = (
                    f"area {r['area_err_pct']:+.3f} % (∮F dδ = π c0 ω X², the sinh "
                    "term is elastic); the SI reading makes it 1000x smaller"
                )
            else:
                err = r[f"{key}_err_pct"]
                reason = (
                    f"peak force {err:+.2f} % vs printed: unexplained residual, reported "
                    f"as is (the printed loop is offset by {(p['F_max'] + p['F_min']) / 2:+.2f} N, "
                    "an F0 the model does not have)"
                )
            add(
                "3.1 Table 3",
                f"{r['label']} {label} [{unit}]",
                g(p[key], 6),
                {"optimized": g(v_opt, 6), "paper_units": g(v_si, 3)},
                {"optimized": st_opt, "paper_units": status(p[key], v_si)},
                reason,
            )

    # --- Sec. 3.2 ----------------------------------------------------------
    add(
        "3.2",
        "excitation frequency 10/20/30 km/h [Hz]",
        "1.39 / 2.78 / 4.17",
        {rd: " / ".join(f"{v / 3.6 / ps.ROAD_WAVELENGTH_M:.3f}" for v in SPEEDS_KMH) for rd in UNIT_READINGS},
        {rd: "agrees" for rd in UNIT_READINGS},
        "same road: λ = 2 m, A = 35 mm (docs/road.md)",
    )
    vals, sts = {}, {}
    for rd in UNIT_READINGS:
        red = R[rd]["ptp_red"]
        best = max(red.values())
        vals[rd] = f"max {best:.1f} (range {min(red.values()):.1f}..{best:.1f})"
        sts[rd] = status(PAPER["ptp_reduction_pct"], best)
    add(
        "3.2",
        "peak-to-peak battery displacement reduction, MRBD vs WOMRBD [%]",
        "94.88",
        vals,
        sts,
        f"optimized: battery modes {C['optimized']['bm_text']} lie in or above the 1.39-4.17 Hz "
        f"excitation, so the MRE mounts amplify (negative = increase); paper_units: mounts "
        f"1000x too soft (modes {C['paper_units']['bm_lo']:.2f}-{C['paper_units']['bm_hi']:.2f} Hz) "
        "isolate, but the lightly damped free oscillation started at t = 0 remains",
    )

    # --- Sec. 3.3 ----------------------------------------------------------
    for (v, cfg), pv in PAPER["steady_acc"].items():
        vals = {rd: g(R[rd]["analysis"][(v, cfg)]["steady_acc"]) for rd in UNIT_READINGS}
        sts = {rd: status(pv, R[rd]["analysis"][(v, cfg)]["steady_acc"]) for rd in UNIT_READINGS}
        add(
            "3.3",
            f"'stable' battery acceleration {v} km/h {CONFIG_LABEL[cfg]} [m/s²]",
            g(pv),
            vals,
            sts,
            "optimized: physical mounts make the pack follow the chassis (m/s² level); "
            "paper_units: same order as the paper, since 1000x softer mounts isolate",
        )

    # --- Sec. 3.4, Table 4 and its text ------------------------------------
    for (v, cfg), (rest, comp) in TABLE4_PAPER.items():
        for phase, pp in (("restore", rest), ("compress", comp)):
            vals, sts = {}, {}
            for rd in UNIT_READINGS:
                fv, fF = R[rd]["analysis"][(v, cfg)]["table4"][phase]
                vals[rd] = f"({fv:.3g}, {fF:.4g})"
                sts[rd] = worst(status(pp[0], fv, 0.2), status(pp[1], fF))
            if cfg == "bolted":
                reason = (
                    "FMU: bolt reaction on the pack (carries its inertia, about m_b·a/2); the "
                    "paper's WOMRBD 'damping force' of ~2 N at ~1 m/s is not defined by it"
                )
            else:
                reason = (
                    "optimized: k0+αβ = 44 kN/m per pad makes forces of 10^2-10^3 N; "
                    "paper_units: forces of ~1 N and pack velocities of mm/s"
                )
            add(
                "3.4 Table 4",
                f"{v} km/h {CONFIG_LABEL[cfg]} {phase} (v [m/s], F [N])",
                f"({pp[0]}, {pp[1]})",
                vals,
                sts,
                reason,
            )
    for (v, cfg), (fmax, fmin) in PAPER["sec34_text"].items():
        vals = {
            rd: "{:.4g} / {:.4g}".format(
                R[rd]["analysis"][(v, cfg)]["table4"]["restore"][1],
                R[rd]["analysis"][(v, cfg)]["table4"]["compress"][1],
            )
            for rd in UNIT_READINGS
        }
        sts = {
            rd: worst(
                status(fmax, R[rd]["analysis"][(v, cfg)]["table4"]["restore"][1]),
                status(fmin, R[rd]["analysis"][(v, cfg)]["table4"]["compress"][1]),
            )
            for rd in UNIT_READINGS
        }
        note = " (Table 4 prints -52.13 N: the paper contradicts itself)" if cfg == "mre_2A" else ""
        add(
            "3.4 text",
            f"{v} km/h {CONFIG_LABEL[cfg]} max / min damping force [N]",
            f"{fmax} / {fmin}",
            vals,
            sts,
            "as Table 4" + note,
        )

    # --- Sec. 3.5, Table 5 -------------------------------------------------
    vals = {}
    for rd in UNIT_READINGS:
        an = R[rd]["analysis"]
        fz = sorted({round(an[k]["psd_z_peak"]["f_hz"], 2) for k in an})
        fa = sorted({round(an[k]["energy"]["psd_peak"]["f_hz"], 2) for k in an})
        vals[rd] = (
            f"PSD max of battery.a at {', '.join(map(str, fa))} Hz, of battery.z at "
            f"{', '.join(map(str, fz))} Hz"
        )
    add(
        "3.5 text",
        "PSD rises up to about 1 Hz, then falls [Hz]",
        "~1",
        vals,
        {rd: "differs" for rd in UNIT_READINGS},
        "FMU spectra peak at the excitation frequency (1.39/2.78/4.17 Hz); with paper_units "
        "the displacement PSD peaks at the lowest bins (pack's free mode near 0.1 Hz)",
    )
    for (v, cfg), (db, fp, etot) in TABLE5_PAPER.items():
        vals, sts, vals2, sts2 = {}, {}, {}, {}
        for rd in UNIT_READINGS:
            a = R[rd]["analysis"][(v, cfg)]
            pk = a["energy"]["psd_peak"]
            at = psd_db_at(*a["psd_a"], fp)
            vals[rd] = f"{pk['db']:.1f} @ {pk['f_hz']:.2f} Hz (at {fp} Hz: {at:.1f})"
            sts[rd] = worst(status(db, pk["db"]), status(fp, pk["f_hz"]))
            vals2[rd] = f"{a['energy']['E_total']:.3g} (m/s²)²"
            sts2[rd] = "n/a"
        dup = (
            " Paper: 10 and 20 km/h MRBD entries are identical (copy error?)."
            if v in (10, 20) and cfg != "bolted"
            else ""
        )
        add(
            "3.5 Table 5",
            f"{v} km/h {CONFIG_LABEL[cfg]} S_max [dB/Hz] @ f",
            f"{db} @ {fp} Hz",
            vals,
            sts,
            "FMU: PSD of battery.a peaks at the excitation frequency (Welch bin); the paper's "
            "peaks at 5.9-21 Hz are not at any excitation or mode of the model; signal "
            "and reference of its dB not stated" + dup,
        )
        add(
            "3.5 Table 5",
            f"{v} km/h {CONFIG_LABEL[cfg]} E_tot",
            f'{etot} "kW/Hz"',
            vals2,
            sts2,
            "E_tot = ∫S df is a mean square ((m/s²)²), not kW/Hz; units cannot be compared",
        )
    cand = paper_efficiency_candidates()
    for cfg in ("mre_1A", "mre_2A"):
        pv = PAPER["efficiency_pct"][cfg]
        vals, sts = {}, {}
        for rd in UNIT_READINGS:
            an = R[rd]["analysis"]
            ratio = 100 * an[(20, cfg)]["energy"]["E_total"] / an[(20, "bolted")]["energy"]["E_total"]
            frac = R[rd]["road_work"][cfg]["pct"]
            vals[rd] = f"E_tot ratio {ratio:.3g} %; E_dis/W_road {frac:.2g} %"
            sts[rd] = worst(status(pv, ratio), status(pv, frac))
        k = 0 if cfg == "mre_1A" else 1
        tried = ", ".join(f"{name} = {c[k]:.1f} %" for name, c in cand.items())
        add(
            "abstract / 3.5",
            f"20 km/h {CONFIG_LABEL[cfg]} 'efficiency' [%]",
            g(pv),
            vals,
            sts,
            f"the paper does not define it and no ratio of its Table 5 gives it ({tried})",
        )

    # --- Sec. 3.6, Table 6, abstract ---------------------------------------
    for (v, cfg), pts in TABLE6_PAPER.items():
        for T, fp in pts:
            vals, sts = {}, {}
            for rd in UNIT_READINGS:
                e = R[rd]["trans"][(v, cfg)]
                tv = interp_loglog(e["f"], e["road"], fp)
                band = "0.1-10 Hz" if fp < 10 else "10-50 Hz"
                npk = len(e["peaks_road"][band]["peaks"])
                vals[rd] = f"{tv:.3g}" + ("" if npk else " (no peak in band)")
                sts[rd] = status(T, tv)
            reason = (
                "no resonance of the model here: T_b's only peak is the chassis bounce at "
                "0.73 Hz (paper_units: also the pack mode near 0.1 Hz); Table 6 lists more "
                "peaks than the model has modes"
            )
            if cfg == "bolted" and fp < 10:
                reason = (
                    "T_b of the bolted pack falls monotonically from its 0.73 Hz peak; "
                    "the 4-DOF bolted model has no mode at " + f"{fp} Hz"
                )
            add("3.6 Table 6", f"{v} km/h {CONFIG_LABEL[cfg]} T_b at {fp} Hz", g(T), vals, sts, reason)
    v, cfg, T, fp = PAPER["abstract_peak"]
    vals, sts = {}, {}
    for rd in UNIT_READINGS:
        e = R[rd]["trans"][(v, cfg)]
        mx = e["peaks_road"]["10-50 Hz"]["max"]
        vals[rd] = (
            f"band max {mx[1]:.3g} @ {mx[0]:.1f} Hz (edge); at {fp} Hz {interp_loglog(e['f'], e['road'], fp):.3g}"
        )
        sts[rd] = status(T, interp_loglog(e["f"], e["road"], fp))
    add(
        "abstract",
        "MRBD 2A peak T_b, 10-50 Hz, 30 km/h",
        f"{T} @ {fp} Hz",
        vals,
        sts,
        "no resonance above 10 Hz in the model: T_b falls monotonically there",
    )
    vals = {}
    for rd in UNIT_READINGS:
        fm = R[rd]["modes"]["bolted"]["reference"][0]
        vals[rd] = "modes " + ", ".join(f"{x:.2f}" for x in fm) + " Hz (all configs share 9.47, 12.19)"
    add(
        "3.6 text",
        "natural frequency shared by WOMRBD and MRBD 1A [Hz]",
        "12.7",
        vals,
        {rd: status(12.7, 12.19) for rd in UNIT_READINGS},
        "the model's rear wheel-hop mode (12.19 Hz, ζ 0.36) is common to all configs, as the "
        "paper says, but it is no peak of the battery's T_b",
    )
    return rows
