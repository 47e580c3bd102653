"""The validation report's section on the roads engineers use (docs/road.md):
an ISO 8608 class C road at 60 km/h and a 0.1 m half-sine bump at 20 km/h,
bolted against the MRE mounts at 0, 1 and 2 A, with the RMS and peak battery
acceleration (and the peak mount deflection over the bump), and the road PSD
the FMU applied against the class line.

    runs = road_report.run(fmu_path, out_dir, stop_time=20.0)
    road_report.add(doc, runs)
"""

import time

import numpy as np

from mrbd import road

ISO_KMH, BUMP_KMH = 60.0, 20.0
ISO_CLASS, ISO_SEED = "C", 1
BUMP = {"road.bump.height": 0.1, "road.bump.length": 0.5, "road.bump.position": 5.0}
BUMP_STOP = 4.0  # s: the rear tyre leaves the bump at 1.4 s, the pack has settled by 4 s
CONFIGS = {
    "bolted": {"mount": 1},
    "MRE 0 A": {"mount": 2, "current": 0.0},
    "MRE 1 A": {"mount": 2, "current": 1.0},
    "MRE 2 A": {"mount": 2, "current": 2.0},
}
PSD_DISTANCE, PSD_DX, PSD_SEGMENT = 4000.0, 0.1, 2000.0  # m: as tests/test_road_profiles.py
FIGURE = "road_iso8608_psd.png"


def run(fmu_path, out_dir, stop_time=20.0, output_interval=1e-3):
    """Runs the FMU on both roads in every configuration and draws the PSD figure."""
    from fmpy import extract, read_model_description

    from mrbd.stepper import CosimStepper

    md = read_model_description(str(fmu_path))
    stepper = CosimStepper(extract(str(fmu_path)), md)
    iso = {
        "speed": ISO_KMH / 3.6,
        "road.profile": 2,
        "road.iso.class": "ABCDEFGH".index(ISO_CLASS) + 1,
        "road.iso.seed": ISO_SEED,
    }
    bump = {"speed": BUMP_KMH / 3.6, "road.profile": 3, **BUMP}
    rows = []
    for name, config in CONFIGS.items():
        r_iso = stepper.simulate(
            {**iso, **config}, stop_time=stop_time, output_interval=output_interval, outputs=["battery.a"]
        )
        r_bump = stepper.simulate(
            {**bump, **config},
            stop_time=BUMP_STOP,
            output_interval=output_interval,
            outputs=["battery.a", "mount.front.deflection", "mount.rear.deflection"],
        )
        a = r_iso["battery.a"]
        deflection = max(
            np.max(np.abs(r_bump["mount.front.deflection"])), np.max(np.abs(r_bump["mount.rear.deflection"]))
        )
        rows.append(
            {
                "config": name,
                "iso_rms_a": float(np.sqrt(np.mean(a**2))),
                "iso_peak_a": float(np.max(np.abs(a))),
                "bump_peak_a": float(np.max(np.abs(r_bump["battery.a"]))),
                "bump_peak_deflection": float(deflection),
            }
        )
    # The road PSD: the front tyre's road over 4 km (bolted, loose tolerance:
    # the road outputs are the profile at each point whatever the integrator does).
    t0 = time.process_time()
    r_psd = stepper.simulate(
        {**iso, "mount": 1, "solver.tolerance": 1e-4},
        stop_time=PSD_DISTANCE / iso["speed"],
        output_interval=PSD_DX / iso["speed"],
        outputs=["road.front.height"],
    )
    gd0 = road.iso_class_gd0(ISO_CLASS)
    n, measured, expected = road.third_octave_psd(r_psd["road.front.height"], PSD_DX, PSD_SEGMENT, gd0)
    levels = 10 * np.log10(measured / expected)
    _figure(out_dir / FIGURE, n, measured, gd0)
    # The cost of the ISO road: 20 s runs (MRE 2 A) on it and on the sine, best of 3.
    cost = {}
    for label, values in (("sine", {"speed": ISO_KMH / 3.6}), ("iso8608", iso)):
        cost[label] = min(
            stepper.simulate(
                {**values, "mount": 2, "current": 2.0},
                stop_time=20.0,
                output_interval=1e-3,
                outputs=["battery.a"],
            ).fmu_cpu_s
            for _ in range(3)
        )
    return {
        "rows": rows,
        "stop_time": stop_time,
        "psd_worst_db": float(np.max(np.abs(levels))),
        "psd_bands": int(n.size),
        "psd_cpu_s": time.process_time() - t0,
        "cost": cost,
    }


def _figure(path, n, measured, gd0):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    line = np.geomspace(0.011, 2.83, 50)
    for c in "ABCDEFGH"[:6]:
        ax.loglog(line, road.class_line(line, road.iso_class_gd0(c)), color="0.8", lw=0.8)
        ax.text(2.9, road.class_line(2.83, road.iso_class_gd0(c)), c, fontsize=7, color="0.5", va="center")
    ax.loglog(line, road.class_line(line, gd0), "k-", lw=1.2, label=f"class {ISO_CLASS} line")
    ax.loglog(n, measured, "o", ms=4, label="FMU's road.front.height, Welch, third octaves")
    ax.set_xlabel("spatial frequency n [cycles/m]")
    ax.set_ylabel("G_d(n) [m³]")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def add(d, runs):
    """The section in the report's document model (mrbd_validation.report.Doc)."""
    d.h(2, "Roads engineers use: ISO 8608 and a bump")
    d.p(
        f"ISO 8608 class {ISO_CLASS} (G_d(n0) = 256e-6 m³, w = 2, 0.011-2.83 cycles/m, seed {ISO_SEED}) at "
        f"{ISO_KMH:g} km/h for {runs['stop_time']:g} s, and a {BUMP['road.bump.height']:g} m half-sine bump "
        f"{BUMP['road.bump.length']:g} m long at {BUMP_KMH:g} km/h ({BUMP_STOP:g} s), each bolted and on "
        "the MRE "
        "mounts at 0, 1 and 2 A (docs/road.md). RMS and peak over the whole run."
    )
    d.table(
        [
            "configuration",
            "ISO C: RMS battery.a [m/s²]",
            "ISO C: peak battery.a [m/s²]",
            "bump: peak battery.a [m/s²]",
            "bump: peak mount deflection [mm]",
        ],
        [
            [
                r["config"],
                f"{r['iso_rms_a']:.3f}",
                f"{r['iso_peak_a']:.3f}",
                f"{r['bump_peak_a']:.3f}",
                f"{1e3 * r['bump_peak_deflection']:.2f}" if r["config"] != "bolted" else "-",
            ]
            for r in runs["rows"]
        ],
    )
    d.img(
        FIGURE,
        f"The road the FMU applied (road.front.height over {PSD_DISTANCE / 1000:g} km, Welch PSD "
        f"averaged over third octaves) against the class {ISO_CLASS} line; grey: classes A-F.",
    )
    cost = runs["cost"]
    d.p(
        f"Measured PSD within {runs['psd_worst_db']:.2f} dB of the class line in all {runs['psd_bands']} "
        "third "
        f"octaves. Cost of a 20 s run (MRE 2 A, 60 km/h, FMU CPU time, best of 3): sine road "
        f"{cost['sine']:.3f} s, ISO 8608 road {cost['iso8608']:.3f} s "
        f"({cost['iso8608'] / cost['sine']:.1f}x: "
        "193 cosines per tyre and right-hand side)."
    )
