"""The paper's results computed with the MRBDHalfCar FMU (and the MRE element alone): what the
figures (paper.figures), the comparison table (paper.comparison) and the report
(mrbd_validation.report) are made of.

Nothing here is tuned to the paper: the FMU runs with its defaults (Table 2, docs/), once per MRE
unit reading (paper.data.UNIT_READINGS):
  * "optimized":   Table 1 "Optimized" read in test-rig units and converted to SI
                   (the physical reading, the FMU's default);
  * "paper_units": the same printed numbers taken literally as SI (not physical;
                   it is what the paper's vehicle figures imply).

Pieces (each usable on its own; mrbd_validation.report strings them together):
  table3()                    the MRE element alone at 2 mm / 4 Hz (Table 3, Fig. 7)
  simulate_all()              the nine scenarios of paper.scenarios, through the FMU
  analyse_runs()              per run: peak-to-peak, steady acceleration, Table 4/5 forms
  transmissibility_all()      T_b(f) from the Rust tool mrbd-linear (mrbd_validation.build
                              builds it), with the Python reference
                              (mrbd.reference.transmissibility) as a check
  modes_all()                 modes from the FMU's calculated parameters, the Rust tool
                              and the Python reference (mrbd.reference.modal_analysis)
  road_work_fraction()        mount dissipation as a share of the road's work (reference)

Units: SI inside; the MRE element of Table 3 in test-rig units (mm, N).
"""

import math
import re
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from mrbd import reference as rm
from mrbd import signal_analysis as sa
from mrbd_validation.build import LINEAR_BIN
from mrbd_validation.paper import scenarios as ps
from mrbd_validation.paper.data import (
    CONFIGS,
    TABLE3_AMPLITUDE_MM,
    TABLE3_FREQUENCY_HZ,
    TABLE3_LABEL,
    TABLE3_PAPER,
)

DEFAULT_FMU = ps.DEFAULT_FMU
SPEEDS_KMH = ps.SPEEDS_KMH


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


def column(res, name):
    return np.asarray(res[name], dtype=float)


def analyse_runs(sim: dict) -> dict:
    """Per run of simulate_all(): the quantities the paper reports.

    {(speed, config): {ptp_z [m], steady_acc [m/s^2] (max |a| for t >= 0.6 t_end),
    table4 (front mount force vs battery velocity, whole run), energy (energy_balance
    of battery.a), psd_a (f, S), psd_z (f, S), psd_z_peak, t_end}}"""
    out = {}
    for key, (_sc, res) in sim["runs"].items():
        t = column(res, "time")
        a = column(res, "battery.a")
        z = column(res, "battery.z")
        fs = sa.sample_rate(t)
        fa, Sa = sa.psd(a, fs)
        fz, Sz = sa.psd(z, fs)
        out[key] = {
            "t_end": float(t[-1]),
            "fs": fs,
            "ptp_z": float(np.ptp(z)),
            "steady_acc": sa.steady_amplitude(t, a),
            "peak_acc": float(np.max(np.abs(a))),
            "vmax": float(np.max(np.abs(column(res, "battery.v")))),
            "table4": sa.force_velocity_peaks(column(res, "battery.v"), column(res, "mount.front.force")),
            "table4_rear": sa.force_velocity_peaks(column(res, "battery.v"), column(res, "mount.rear.force")),
            "energy": sa.energy_balance(t, a, column(res, "mount.power"), column(res, "mount.energy")),
            "energy_z": sa.energy_balance(
                t, z, column(res, "mount.power"), column(res, "mount.energy"), signal_unit="m"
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


def mount_current(cfg):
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
            mount, cur = mount_current(cfg)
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
            mount, cur = mount_current(cfg)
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
        mount, cur = mount_current(cfg)
        f_ref, z_ref, _ = rm.modal_analysis(mount, cur, parameter_set)
        cli = trans.get((20, cfg), {}).get("modes_cli") if trans else None
        out[cfg] = {"fmu": fm[cfg] if fm else None, "cli": cli or None, "reference": (f_ref, z_ref)}
    return out
