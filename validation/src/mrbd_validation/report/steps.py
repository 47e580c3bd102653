"""The report's computing steps: what runs (the FMU, the reference, mrbd-linear) for one unit
reading, with one progress line per step."""

import subprocess
import time

import numpy as np

from mrbd import paths
from mrbd import reference as rm
from mrbd_validation.paper import figures as paper_figures
from mrbd_validation.paper import runs


class Progress:
    def __init__(self, total):
        self.total, self.k, self.times = total, 0, []

    def run(self, text, fn, *args, **kwargs):
        self.k += 1
        print(f"[report {self.k}/{self.total}] {text} ...", flush=True)
        t0 = time.perf_counter()
        out = fn(*args, **kwargs)
        dt = time.perf_counter() - t0
        self.times.append((text, dt))
        print(f"[report {self.k}/{self.total}] {text}: done in {dt:.2f} s", flush=True)
        return out


def git_commit():
    root = paths.checkout()
    if root is None:
        return "unknown (not run in a checkout)"
    try:
        p = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10
        )
        dirty = subprocess.run(
            ["git", "status", "--porcelain"], cwd=root, capture_output=True, text=True, timeout=10
        ).stdout.strip()
        return p.stdout.strip() + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"


def reference_cross_check(sim, parameter_set, stop_time, output_interval):
    """FMU vs Python reference time response for 20 km/h, MRE 2 A (if run)."""
    key = (20, "mre_2A")
    _sc, res = sim["runs"][key]
    t = np.asarray(res["time"], dtype=float)
    ref = rm.simulate(
        t, speed=20 / 3.6, mount="mre", current=2.0, parameter_set=parameter_set, rtol=1e-10, atol=1e-13
    )
    out = {}
    for name in ("battery.z", "battery.a", "mount.front.force", "mount.energy"):
        a = np.asarray(res[name], dtype=float)
        scale = max(np.max(np.abs(ref[name])), 1e-300)
        out[name] = float(np.max(np.abs(a - ref[name])) / scale)
    return out


def run_reading(prog, reading, fmu, exe, args, t3, out_dir):
    sim = prog.run(
        f"{reading}: simulate the nine scenarios with the FMU",
        runs.simulate_all,
        fmu,
        reading,
        args.stop_time,
        args.output_interval,
    )
    analysis = prog.run(f"{reading}: PSD, energy balance and peak tables", runs.analyse_runs, sim)
    ptp_red = runs.ptp_reductions(analysis)
    e_fmu = {c: analysis[(20, c)]["energy"]["E_dis"] for c in ("mre_1A", "mre_2A")}
    road = prog.run(
        f"{reading}: road work at 20 km/h (reference energy audit)",
        runs.road_work_fraction,
        reading,
        20,
        args.stop_time,
        args.output_interval,
        e_fmu,
    )
    trans = prog.run(
        f"{reading}: transmissibility ({'mrbd-linear' if exe else 'reference only'})",
        runs.transmissibility_all,
        reading,
        exe,
        out_dir / "transmissibility_csv",
    )
    modes = prog.run(
        f"{reading}: modes (FMU calculated parameters, mrbd-linear, reference)",
        runs.modes_all,
        fmu,
        reading,
        trans,
    )
    check = prog.run(
        f"{reading}: FMU vs Python reference time response (20 km/h, 2 A)",
        reference_cross_check,
        sim,
        reading,
        args.stop_time,
        args.output_interval,
    )
    figs = prog.run(
        f"{reading}: figures 7-12", paper_figures.figures, out_dir, reading, t3, sim, analysis, trans
    )
    return {
        "sim": sim,
        "analysis": analysis,
        "ptp_red": ptp_red,
        "road_work": road,
        "trans": trans,
        "modes": modes,
        "check": check,
        "figs": figs,
    }
