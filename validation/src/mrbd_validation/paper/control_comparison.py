"""The semi-active controller of Sec. 2.6 (docs/controller.md) against the
passive currents, with the MRBDHalfCar FMU: the validation report's section.

At 10, 20 and 30 km/h on the default road: bolted (for reference), passive
MRE at 1 A and 2 A, and semi-active (control.mode = semiActive, every
control.* setting at its default; nothing is tuned). Metrics over the whole
window 0..stop_time, start-up included (as mrbd_validation.paper.scenarios.summarize):
RMS battery.a [m/s^2], peak-to-peak battery.z [mm], RMS mount force [N] (both
mounts), mean coil current [A] (both mounts). The FMU's semi-active run at
20 km/h is checked against the independent mrbd.controller_reference.

Physical units only (parameter set `optimized`); paper_units is left out
because the controller's force demand (hundreds of N) has no meaning against
mounts that carry a few N.

Run on its own:  python -m mrbd_validation.paper.control_comparison [--out DIR]
mrbd_validation.report calls compare() with its own passive runs and add_section().
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from mrbd import controller_reference as cr
from mrbd import paths
from mrbd_validation.paper import data, runs
from mrbd_validation.paper import figures as paper_figures
from mrbd_validation.paper import scenarios as ps

CONFIGS = ("bolted", "mre_1A", "mre_2A", "semi_active")
LABEL = dict(data.CONFIG_LABEL, semi_active="semi-active")
STYLE = dict(paper_figures.CONFIG_STYLE, semi_active=dict(color="tab:green", lw=1.2, ls="-"))
SEMI_ACTIVE = 2  # control.mode enumeration value
CHECKED = (
    "battery.a",
    "battery.z",
    "mount.front.force",
    "mount.rear.force",
    "mount.front.current",
    "mount.rear.current",
    "control.surface",
    "control.forceDemand",
)
FIGURE = "control_comparison.png"


def _col(res, name):
    return np.asarray(res[name], dtype=float)


def metrics(res, config) -> dict:
    a, z = _col(res, "battery.a"), _col(res, "battery.z")
    f1, f2 = _col(res, "mount.front.force"), _col(res, "mount.rear.force")
    i1, i2 = _col(res, "mount.front.current"), _col(res, "mount.rear.current")
    return {
        "rms_a": float(np.sqrt(np.mean(a * a))),
        "ptp_z_mm": float(np.ptp(z) * 1e3),
        "rms_force": float(np.sqrt(np.mean((f1 * f1 + f2 * f2) / 2))),
        # A bolted pack has no coils (the FMU reports 0 A).
        "mean_current": float(np.mean((i1 + i2) / 2)) if config != "bolted" else float("nan"),
    }


def demand_shares(res) -> dict:
    """Shares of the samples, both mounts pooled: |F_c|/2 > |F_i| ("demand
    exceeds"), and u = (F_c/2 - F_i) F_i > 0 (the law asks for more current)."""
    fc = _col(res, "control.forceDemand") / 2
    forces = [_col(res, f"mount.{side}.force") for side in ("front", "rear")]
    exceeds = np.mean([np.abs(fc) > np.abs(f) for f in forces])
    on = np.mean([(fc - f) * f > 0 for f in forces])
    return {"exceeds": float(exceeds), "on": float(on)}


def _semi_active_run(fmu, speed_kmh, stop_time, output_interval, log):
    values = {"speed": speed_kmh / 3.6, "mount": ps.MOUNT_MRE, "control.mode": SEMI_ACTIVE}
    return ps.run_fmu(fmu, values, f"{speed_kmh:g}kmh_semi_active", stop_time, output_interval, log=log)


def compare(fmu=ps.DEFAULT_FMU, passive_runs=None, stop_time=20.0, output_interval=1e-3, log=None) -> dict:
    """Runs what is missing and evaluates it.

    passive_runs: {(speed km/h, config): (Scenario, result)} for the bolted and
    passive configs (paper.runs.simulate_all()["runs"]); run here if None.
    Returns {"runs": {(v, cfg): result}, "metrics": {(v, cfg): metrics()},
    "check": {output: max |FMU - reference| / peak at 20 km/h}, "wall_s": {...},
    "messages": [...], "stop_time", "output_interval"}."""
    messages = []
    out = {
        "runs": {},
        "metrics": {},
        "wall_s": {},
        "messages": messages,
        "stop_time": stop_time,
        "output_interval": output_interval,
    }
    if passive_runs is None:
        passive_runs = {
            (int(sc.speed_kmh), sc.config): (
                sc,
                ps.run_scenario(fmu, sc, "optimized", stop_time, output_interval, log=messages.append),
            )
            for sc in ps.scenarios()
        }
    for v in runs.SPEEDS_KMH:
        key = (int(v), "semi_active")
        t0 = time.perf_counter()
        out["runs"][key] = _semi_active_run(fmu, v, stop_time, output_interval, messages.append)
        out["wall_s"][key] = time.perf_counter() - t0
        for cfg in CONFIGS[:-1]:
            out["runs"][(int(v), cfg)] = passive_runs[(int(v), cfg)][1]
        if log:
            log(f"semi-active {v:g} km/h: {out['wall_s'][key]:.2f} s")
    out["metrics"] = {key: metrics(res, key[1]) for key, res in out["runs"].items()}
    out["demand"] = {
        v: demand_shares(out["runs"][(v, "semi_active")]) for v in (int(x) for x in runs.SPEEDS_KMH)
    }
    fmu_run = out["runs"][(20, "semi_active")]
    t = _col(fmu_run, "time")
    t0 = time.perf_counter()
    ref = cr.simulate(t, speed=20 / 3.6, rtol=1e-8, atol=1e-10)
    out["wall_s"]["reference"] = time.perf_counter() - t0
    out["check"] = {
        name: float(np.max(np.abs(_col(fmu_run, name) - ref[name])) / np.max(np.abs(ref[name])))
        for name in CHECKED
    }
    return out


def compare_and_plot(fmu, passive_runs, out_dir, stop_time=20.0, output_interval=1e-3) -> dict:
    """compare() and figure() into out_dir, for mrbd_validation.report (one progress step)."""
    result = compare(fmu, passive_runs, stop_time, output_interval)
    result["figure"] = figure(result, Path(out_dir) / FIGURE)
    return result


def table_rows(result) -> list[list[str]]:
    rows = []
    for v in runs.SPEEDS_KMH:
        base = result["metrics"][(int(v), "mre_2A")]["rms_a"]
        for cfg in CONFIGS:
            m = result["metrics"][(int(v), cfg)]
            rows.append(
                [
                    f"{v:g} km/h",
                    LABEL[cfg],
                    f"{m['rms_a']:.4g}",
                    f"{100 * (m['rms_a'] / base - 1):+.1f} %",
                    f"{m['ptp_z_mm']:.3f}",
                    f"{m['rms_force']:.4g}",
                    "—" if cfg == "bolted" else f"{m['mean_current']:.3f}",
                ]
            )
    return rows


TABLE_HEADER = [
    "speed",
    "configuration",
    "RMS battery.a [m/s²]",
    "vs passive 2 A",
    "p2p battery.z [mm]",
    "RMS mount force [N]",
    "mean current [A]",
]


def findings(result) -> list[str]:
    """What the numbers show, computed (never typed in)."""
    m = result["metrics"]
    out = []
    for v in (int(x) for x in runs.SPEEDS_KMH):
        sa = m[(v, "semi_active")]["rms_a"]
        passive = {cfg: m[(v, cfg)]["rms_a"] for cfg in ("mre_1A", "mre_2A")}
        best = min(passive, key=passive.get)
        ranking = sorted(CONFIGS, key=lambda c: m[(v, c)]["rms_a"])
        out.append(
            f"{v} km/h ({v / 3.6 / ps.ROAD_WAVELENGTH_M:.2f} Hz): semi-active RMS battery.a "
            f"{sa:.3g} m/s², {100 * (sa / passive[best] - 1):+.1f} % against the better passive "
            f"current ({LABEL[best]}, {passive[best]:.3g} m/s²), "
            f"{100 * (sa / m[(v, 'bolted')]['rms_a'] - 1):+.1f} % against the bolted pack; "
            "lowest to highest: " + ", ".join(LABEL[c] for c in ranking) + ". "
            f"The demanded force per mount |F_c|/2 exceeds the mount's |F_i| in "
            f"{100 * result['demand'][v]['exceeds']:.0f} % of the samples; the law asks for "
            f"more current (u > 0) in {100 * result['demand'][v]['on']:.0f} %."
        )
    return out


def figure(result, path):
    """(a) RMS battery.a per speed and configuration; (b) battery.a and (c) the
    semi-active coil currents and commands over the last 1.5 s at 20 km/h."""
    plt = paper_figures.pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(10, 10))
    ax = axes[0]
    width = 0.2
    for j, cfg in enumerate(CONFIGS):
        x = np.arange(len(runs.SPEEDS_KMH)) + (j - 1.5) * width
        ax.bar(
            x,
            [result["metrics"][(int(v), cfg)]["rms_a"] for v in runs.SPEEDS_KMH],
            width,
            label=LABEL[cfg],
            color=STYLE[cfg]["color"],
        )
    ax.set_xticks(np.arange(len(runs.SPEEDS_KMH)))
    ax.set_xticklabels([f"{v:g} km/h ({v / 3.6 / ps.ROAD_WAVELENGTH_M:.2f} Hz)" for v in runs.SPEEDS_KMH])
    ax.set_ylabel("RMS battery.a [m/s²]")
    ax.set_title(f"(a) RMS battery acceleration, 0-{result['stop_time']:g} s", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, axis="y", alpha=0.3)
    t_end = result["stop_time"]
    for cfg in CONFIGS:
        res = result["runs"][(20, cfg)]
        t = _col(res, "time")
        w = t >= t_end - 1.5
        axes[1].plot(t[w], _col(res, "battery.a")[w], label=LABEL[cfg], **STYLE[cfg])
    axes[1].set_ylabel("battery.a [m/s²]")
    axes[1].set_title("(b) battery acceleration at 20 km/h", fontsize=10)
    axes[1].legend(fontsize=8, ncol=4)
    res = result["runs"][(20, "semi_active")]
    t = _col(res, "time")
    w = t >= t_end - 1.5
    for side, color in (("front", "tab:purple"), ("rear", "tab:orange")):
        axes[2].plot(
            t[w],
            _col(res, f"mount.{side}.current")[w],
            color=color,
            lw=1.2,
            label=f"mount.{side}.current (coil)",
        )
        axes[2].plot(
            t[w],
            _col(res, f"control.{side}.currentCommand")[w],
            color=color,
            lw=0.7,
            ls=":",
            label=f"control.{side}.currentCommand",
        )
    axes[2].set_ylabel("current [A]")
    axes[2].set_title("(c) semi-active coil currents and on-off commands at 20 km/h", fontsize=10)
    axes[2].legend(fontsize=8, ncol=2, loc="upper left", framealpha=0.9)
    for ax in axes[1:]:
        ax.set_xlabel("time [s]")
        ax.grid(True, alpha=0.3)
    fig.suptitle(
        "Semi-active controller (docs/controller.md, default settings) vs passive MRE currents "
        "— optimized (physical units)",
        fontsize=11,
    )
    fig.tight_layout()
    return paper_figures.save_png(fig, path)


def add_section(d, result, figure_name=FIGURE):
    """Appends the section to a report.Doc."""
    check = result["check"]
    d.h(2, "Semi-active controller (Sec. 2.6, docs/controller.md)")
    d.p(
        "The FMU with `control.mode = semiActive` (the adaptive sliding-mode force demand F_c, the "
        "clipped on-off current law per mount with the smoothed Heaviside, the 10 ms coil lag; every "
        "`control.*` setting at its default, nothing tuned) against the passive MRE mounts at 1 A and "
        "2 A and the bolted pack, on the default road, physical units (`optimized`). Metrics over "
        f"0-{result['stop_time']:g} s, start-up included."
    )
    d.table(TABLE_HEADER, table_rows(result))
    d.ul(findings(result))
    d.p(
        "What the model shows: with physical units the battery-mount modes sit at about 2-6 Hz, at "
        "or just above the excitation (1.39-4.17 Hz), so the pack is driven near its own resonance "
        "and the mount force is mostly elastic. The clipped on-off law can only switch each mount "
        "between its softer and stiffer state (the current, not the force, is the input), so it "
        "tracks F_c only where the demanded force is in the direction of the mount's own force "
        "and larger than it. Whether that helps at a given speed is what the table says; the "
        "paper's Sec. 2.6 gives no semi-active result to compare with."
    )
    d.p(
        "FMU vs the independent reference (`mrbd.controller_reference`, scipy DOP853) at "
        "20 km/h, max |difference| / peak: " + ", ".join(f"`{k}` {v:.1e}" for k, v in check.items()) + "."
    )
    d.img(
        figure_name,
        "Semi-active vs passive: (a) RMS battery acceleration per speed; (b) battery "
        "acceleration and (c) the semi-active coil currents and on-off commands at 20 km/h over "
        "the last 1.5 s.",
    )
    if result["messages"]:
        d.p(
            "FMU log messages of the semi-active runs: "
            + "; ".join(f'"{m}"' for m in sorted(set(result["messages"])))
            + "."
        )


def format_table(result) -> str:
    rows = [TABLE_HEADER] + table_rows(result)
    widths = [max(len(r[i]) for r in rows) for i in range(len(TABLE_HEADER))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in rows)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--fmu", type=Path, default=ps.DEFAULT_FMU)
    p.add_argument("--out", type=Path, default=paths.output_dir("control"))
    p.add_argument("--stop-time", type=float, default=20.0)
    p.add_argument("--output-interval", type=float, default=1e-3)
    args = p.parse_args(argv)
    result = compare(args.fmu, stop_time=args.stop_time, output_interval=args.output_interval, log=print)
    print(format_table(result))
    print("\n".join(findings(result)))
    print(
        "FMU vs reference at 20 km/h (max |diff| / peak): "
        + ", ".join(f"{k} {v:.1e}" for k, v in result["check"].items())
    )
    print(f"figure: {figure(result, args.out / FIGURE)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
