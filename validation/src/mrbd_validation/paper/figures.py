"""The PNG analogues of the paper's Figs. 7-12 (matplotlib, Agg), from what paper.runs computed,
with the paper's printed values (paper.data) drawn on them."""

from pathlib import Path

import numpy as np

from mrbd import signal_analysis as sa
from mrbd_validation.paper import scenarios as ps
from mrbd_validation.paper.data import (
    CONFIG_LABEL,
    CONFIGS,
    PAPER,
    READING_TEXT,
    TABLE3_AMPLITUDE_MM,
    TABLE3_LABEL,
    TABLE3_PAPER,
    TABLE4_PAPER,
    TABLE5_PAPER,
    TABLE6_PAPER,
)
from mrbd_validation.paper.runs import SPEEDS_KMH, column, hysteresis_loop, table1_column

CONFIG_STYLE = {
    "bolted": dict(color="black", lw=1.3, ls="-"),
    "mre_1A": dict(color="tab:blue", lw=1.0, ls="-"),
    "mre_2A": dict(color="tab:red", lw=1.0, ls="--"),
}


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_png(fig, path, dpi=90):
    """Save as a palette PNG (256 colours): a third of the size of a full-colour
    PNG for these line plots, which matters because validation.html embeds them."""
    import io

    from PIL import Image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buf = io.BytesIO()
    fig.savefig(buf, dpi=dpi, format="png")
    pyplot().close(fig)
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
    plt = pyplot()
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
        t = column(res, "time")
        keep = sa.steady_window(t)
        ax.plot(
            column(res, "mount.front.deflection")[keep] * 1000,
            column(res, "mount.front.force")[keep],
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
    return save_png(fig, path)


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
    plt = pyplot()
    n = len(SPEEDS_KMH)
    fig, axes = plt.subplots(n, 2, figsize=(15, 2.8 * n + 0.9), sharex=True, squeeze=False)
    for i, v in enumerate(SPEEDS_KMH):
        for j, cfgs in enumerate((CONFIGS, ("mre_1A", "mre_2A"))):
            ax = axes[i][j]
            for cfg in cfgs:
                _sc, res = sim["runs"][(int(v), cfg)]
                ax.plot(column(res, "time"), fn(res), label=CONFIG_LABEL[cfg], **CONFIG_STYLE[cfg])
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
    return save_png(fig, path)


def fig8_displacement(sim, reading, path):
    """Fig. 8 analogue: battery displacement vs time, rows = speeds."""
    return _speed_rows(
        sim,
        "battery.z [mm]",
        lambda r: column(r, "battery.z") * 1000,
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
        lambda r: column(r, "battery.a"),
        f"Fig. 9 analogue: battery acceleration — {READING_TEXT[reading]}",
        path,
        overlay,
    )


def fig10_force_velocity(sim, reading, path):
    """Fig. 10 analogue: front mount force on the battery vs battery velocity,
    whole run, with the paper's Table 4 points; bottom row MRE only."""
    plt = pyplot()
    fig, axes = plt.subplots(2, len(SPEEDS_KMH), figsize=(16, 9))
    for j, v in enumerate(SPEEDS_KMH):
        for i, cfgs in enumerate((CONFIGS, ("mre_1A", "mre_2A"))):
            ax = axes[i][j]
            vs, Fs = [], []
            for cfg in cfgs:
                _sc, res = sim["runs"][(int(v), cfg)]
                vs.append(column(res, "battery.v"))
                Fs.append(column(res, "mount.front.force"))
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
    return save_png(fig, path)


def fig11_psd(analysis, reading, path):
    """Fig. 11 analogue: Welch PSD of battery acceleration (top) and displacement
    (bottom) in dB/Hz, 0-50 Hz, with the paper's Table 5 peaks on the top row."""
    plt = pyplot()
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
    return save_png(fig, path)


def fig12_transmissibility(trans, reading, path):
    """Fig. 12 analogue: road- (top) and wheel-referenced (bottom) T_b(f) from
    mrbd-linear (lines) and the Python reference (markers), Table 6 points."""
    plt = pyplot()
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
    return save_png(fig, path)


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
