"""The validation report: the paper's results compared with the MRBDHalfCar FMU.

Writes <out>/report.md (PNG figures beside it, referenced relatively) and
<out>/validation.html (the same report, self-contained: the PNGs are embedded
as base64 data URIs, so it can ship inside the .fmu as documentation/).
Prints one progress line per step.

Run:  mrbd-report [--stop-time 20] [--out validation/out]   (in a checkout: it builds mrbd-linear)
Build the FMU first: cargo run --release -p packaging (validation/run_validation.sh
does everything). Nothing is tuned to the paper; see mrbd_validation.paper.reproduction.
"""

import argparse
import base64
import html
import math
import re
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from mrbd import paths
from mrbd import reference as rm
from mrbd import signal_analysis as sa
from mrbd_validation import road_report
from mrbd_validation import build
from mrbd_validation.paper import control_comparison as cc
from mrbd_validation.paper import comparison, data, runs
from mrbd_validation.paper import figures as paper_figures
from mrbd_validation.paper import scenarios as ps

DEFAULT_OUT = (paths.checkout() or Path.cwd()) / "validation" / "out"
FIGURE_CAPTION = {
    "fig7": "Fig. 7 analogue: MRE hysteresis loops (element at 2 mm / 4 Hz, and in the vehicle).",
    "fig8": "Fig. 8 analogue: battery displacement at 10/20/30 km/h, bolted vs MRE 1 A / 2 A.",
    "fig9": "Fig. 9 analogue: battery acceleration; dotted lines are the paper's Sec. 3.3 values.",
    "fig10": "Fig. 10 analogue: front mount force on the battery vs battery velocity; "
    "circles are the paper's Table 4.",
    "fig11": "Fig. 11 analogue: Welch PSD of battery acceleration and displacement; circles "
    "are the paper's Table 5 peaks.",
    "fig12": "Fig. 12 analogue: road- and wheel-referenced battery transmissibility from "
    "mrbd-linear (lines) and the Python reference (+); circles are the paper's Table 6.",
}


# ---------------------------------------------------------------------------
# A tiny document model rendered to Markdown and to HTML
# ---------------------------------------------------------------------------


class Doc:
    """Blocks: ("h", level, text) ("p", text) ("ul", [text]) ("table", header,
    rows) ("img", filename, caption) ("code", text). Inline: `code`, **bold**."""

    def __init__(self):
        self.blocks = []

    def h(self, level, text):
        self.blocks.append(("h", level, text))

    def p(self, text):
        self.blocks.append(("p", text))

    def ul(self, items):
        self.blocks.append(("ul", list(items)))

    def table(self, header, rows):
        self.blocks.append(("table", list(header), [list(map(str, r)) for r in rows]))

    def img(self, filename, caption):
        self.blocks.append(("img", str(filename), caption))

    def code(self, text):
        self.blocks.append(("code", text))

    # -- Markdown --
    def markdown(self) -> str:
        out = []
        for b in self.blocks:
            kind = b[0]
            if kind == "h":
                out.append("#" * b[1] + " " + b[2])
            elif kind == "p":
                out.append(b[1])
            elif kind == "ul":
                out.append("\n".join(f"- {item}" for item in b[1]))
            elif kind == "table":
                cell = lambda s: s.replace("|", "\\|").replace("\n", " ")  # noqa: E731
                lines = [
                    "| " + " | ".join(cell(c) for c in b[1]) + " |",
                    "|" + "|".join("---" for _ in b[1]) + "|",
                ]
                lines += ["| " + " | ".join(cell(c) for c in r) + " |" for r in b[2]]
                out.append("\n".join(lines))
            elif kind == "img":
                out.append(f"![{b[2]}]({b[1]})\n\n*{b[2]}*")
            elif kind == "code":
                out.append("```\n" + b[1].rstrip("\n") + "\n```")
        return "\n\n".join(out) + "\n"

    # -- HTML --
    @staticmethod
    def _inline(text):
        s = html.escape(text, quote=False)
        s = re.sub(r"`([^`]+)`", r"<code>\1</code>", s)
        return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", s)

    def html(self, title, image_dir) -> str:
        parts = []
        for b in self.blocks:
            kind = b[0]
            if kind == "h":
                slug = re.sub(r"[^a-z0-9]+", "-", b[2].lower()).strip("-")
                parts.append(f'<h{b[1]} id="{slug}">{self._inline(b[2])}</h{b[1]}>')
            elif kind == "p":
                parts.append(f"<p>{self._inline(b[1])}</p>")
            elif kind == "ul":
                parts.append("<ul>" + "".join(f"<li>{self._inline(i)}</li>" for i in b[1]) + "</ul>")
            elif kind == "table":
                head = "".join(f"<th>{self._inline(c)}</th>" for c in b[1])
                body = "".join(
                    "<tr>"
                    + "".join(f'<td class="{_css_class(c)}">{self._inline(c)}</td>' for c in r)
                    + "</tr>"
                    for r in b[2]
                )
                parts.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
            elif kind == "img":
                data = base64.b64encode((Path(image_dir) / b[1]).read_bytes()).decode("ascii")
                parts.append(
                    f'<figure><img alt="{html.escape(b[2])}" '
                    f'src="data:image/png;base64,{data}"><figcaption>'
                    f"{self._inline(b[2])}</figcaption></figure>"
                )
            elif kind == "code":
                parts.append(f"<pre>{html.escape(b[1])}</pre>")
        style = (
            "body{font-family:sans-serif;max-width:90em;margin:2em auto;padding:0 1em;"
            "line-height:1.45}table{border-collapse:collapse;font-size:85%;margin:.6em 0}"
            "td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}"
            "th{background:#eee}code,pre{background:#f4f4f4}pre{padding:.6em;overflow-x:auto}"
            "img{max-width:100%}figure{margin:1em 0}figcaption{font-style:italic}"
            "td.agrees{background:#dff0d8}td.within{background:#fcf8e3}"
            "td.differs{background:#f2dede}"
        )
        return (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{html.escape(title)}</title><style>{style}</style></head><body>\n"
            + "\n".join(parts)
            + "\n</body></html>\n"
        )


def _css_class(cell):
    return {"agrees": "agrees", "within x2": "within", "residual": "within", "differs": "differs"}.get(
        cell, ""
    )


# ---------------------------------------------------------------------------
# Steps
# ---------------------------------------------------------------------------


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


def _git_commit():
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
    figs = prog.run(f"{reading}: figures 7-12", paper_figures.figures, out_dir, reading, t3, sim, analysis, trans)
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


# ---------------------------------------------------------------------------
# The report text
# ---------------------------------------------------------------------------


def _count(rows, reading):
    c = {}
    for r in rows:
        s = r[f"status_{reading}"]
        c[s] = c.get(s, 0) + 1
    return c


def _modes_rows(R):
    rows = []
    for rd in data.UNIT_READINGS:
        for cfg in data.CONFIGS:
            m = R[rd]["modes"][cfg]
            fr, zr = m["reference"]
            n = len(fr)
            fmu = m["fmu"]
            cli = m["cli"]
            for i in range(n):
                rows.append(
                    [
                        rd,
                        data.CONFIG_LABEL[cfg],
                        i + 1,
                        f"{fmu[0][i]:.4f}" if fmu else "not in FMU",
                        f"{fmu[1][i]:.4f}" if fmu else "",
                        f"{cli[i][0]:.4f} / {cli[i][1]:.4f}" if cli and i < len(cli) else "n/a",
                        f"{fr[i]:.4f}",
                        f"{zr[i]:.4f}",
                    ]
                )
            if fmu and n == 4:
                rows.append(
                    [
                        rd,
                        data.CONFIG_LABEL[cfg],
                        "5-6",
                        " / ".join(f"{x:g}" for x in fmu[0][4:]),
                        " / ".join(f"{x:g}" for x in fmu[1][4:]),
                        "",
                        "",
                        "(bolted: 4 DOF)",
                    ]
                )
    return rows


def _modes_agreement(R):
    worst_f = worst_z = 0.0
    missing = False
    for rd in data.UNIT_READINGS:
        for cfg in data.CONFIGS:
            m = R[rd]["modes"][cfg]
            fr, zr = m["reference"]
            if m["fmu"] is None:
                missing = True
                continue
            n = len(fr)
            worst_f = max(worst_f, float(np.max(np.abs(m["fmu"][0][:n] - fr) / fr)))
            worst_z = max(worst_z, float(np.max(np.abs(m["fmu"][1][:n] - zr) / zr)))
    return worst_f, worst_z, missing


def derived(R) -> dict:
    """Numbers the prose quotes, computed from the results (never typed in)."""
    out = {}
    opt = R["optimized"]
    ratios = [opt["analysis"][k]["steady_acc"] / v for k, v in data.PAPER["steady_acc"].items()]
    out["acc_ratio"] = (min(ratios), max(ratios))
    cross, iso = [], []
    for rd in data.UNIT_READINGS:
        for (v, cfg), e in R[rd]["trans"].items():
            if cfg == "bolted":
                continue
            b = R[rd]["trans"][(v, "bolted")]
            above = np.nonzero(e["road"] > b["road"])[0]
            if rd == "optimized":
                cross.append(float(e["f"][above[-1] + 1]) if above.size else float(e["f"][0]))
                band = (e["f"] >= 10) & (e["f"] <= 50)
                iso.extend((b["road"][band] / e["road"][band]).tolist())
    out["iso_from"] = (min(cross), max(cross))
    out["iso_factor"] = (min(iso), max(iso))
    bounce = [
        e["peaks_road"]["0.1-10 Hz"]["peaks"][-1][1]
        for rd in data.UNIT_READINGS
        for (v, cfg), e in R[rd]["trans"].items()
        if e["peaks_road"]["0.1-10 Hz"]["peaks"]
        and abs(e["peaks_road"]["0.1-10 Hz"]["peaks"][-1][0] - 0.73) < 0.1
    ]
    out["bounce_T"] = (min(bounce), max(bounce))
    dev = [
        abs(a["energy"]["E_total"] / a["energy"]["variance"] - 1)
        for rd in data.UNIT_READINGS
        for a in R[rd]["analysis"].values()
    ]
    out["etot_var_dev"] = max(dev)
    pu = R["paper_units"]["analysis"]
    out["pu_1A_below_2A"] = all(
        pu[(int(v), "mre_1A")]["steady_acc"] < pu[(int(v), "mre_2A")]["steady_acc"] for v in runs.SPEEDS_KMH
    )
    return out


def build_document(R, args, prog, fmu, exe, md_info) -> Doc:
    d = Doc()
    t3 = R["table3"]
    rows = R["comparison"]
    opt, pu = R["optimized"], R["paper_units"]
    C = comparison.context(R)
    stop = args.stop_time
    trans_src = "mrbd-linear (Rust)" if exe else "the Python reference ONLY (mrbd-linear was not available)"
    max_area = max(abs(r["area_err_pct"]) for r in t3)
    fmax_err = [r["F_max_err_pct"] for r in t3]
    fmin_err = [r["F_min_err_pct"] for r in t3]
    amp_err = [
        100 * ((r["F_max"] - r["F_min"]) / (r["paper"]["F_max"] - r["paper"]["F_min"]) - 1) for r in t3
    ]
    t_rel = max(e["max_rel_diff"] for rd in data.UNIT_READINGS for e in R[rd]["trans"].values())
    wf, wz, modes_missing = _modes_agreement(R)
    cnt = {rd: _count(rows, rd) for rd in data.UNIT_READINGS}
    D = derived(R)

    d.h(1, "MRBDHalfCar: validation against the paper")
    d.p(
        f"Generated {datetime.now(timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} from commit "
        f"`{_git_commit()}`; FMU `{fmu.name}` (GUID `{md_info['guid']}`, generated "
        f"{md_info['date']}); simulated window 0-{stop:g} s at {args.output_interval:g} s output "
        f"interval; transmissibility from {trans_src}."
    )
    d.p(
        'The paper is "Design and Dynamic Modeling of Magnetorheological Elastomer Battery Pack '
        'Dampers for Electric Vehicles"; the model is the one self-consistent reading of it described in '
        "the repository's docs/ (docs/paper-differences.md says where and why it departs "
        "from the paper). **No parameter was tuned to match the paper.** Every vehicle-level "
        "result is shown for two readings of the paper's Table 1: `optimized` (test-rig "
        "units N/mm, N·s/mm, 1/mm converted to SI: the physical reading and the FMU default) "
        "and `paper_units` (the printed numbers taken as N/m, N·s/m, 1/m: not physical, the "
        "200 kg pack would sag about 4 m, but it is what the paper's vehicle figures imply)."
    )

    # ---- summary ----
    d.h(2, "Summary")
    agree = [
        f"**Table 3 is reproduced** in test-rig units: the four hysteresis-loop areas agree "
        f"within {max_area:.2f} % (10·∮F dδ = 10·π c0 ω X²). The peak forces are "
        f"{min(-e for e in fmax_err):.1f}-{max(-e for e in fmax_err):.1f} % (F_max) and "
        f"{min(-e for e in fmin_err):.1f}-{max(-e for e in fmin_err):.1f} % (|F_min|) below the "
        f"printed ones ({min(-e for e in amp_err):.1f}-{max(-e for e in amp_err):.1f} % on the "
        "offset-free amplitude); this residual is unexplained and reported as it is.",
        "The excitation frequencies (1.39, 2.78, 4.17 Hz) and road amplitude (35 mm) are the paper's.",
        f"Internal consistency: the FMU's calculated parameters `modes.*` equal the Python "
        f"reference's modal analysis (worst relative difference {wf:.1e} in frequency, {wz:.1e} in "
        f"damping ratio{'; some cases missing' if modes_missing else ''}); mrbd-linear's T_b(f) equals "
        f"the reference's within {t_rel:.1e}; the FMU's time response equals the reference's "
        f"within {max(max(R[rd]['check'].values()) for rd in data.UNIT_READINGS):.1e} (relative to "
        "the peak); its mount.energy equals the reference's energy audit.",
        f"With `paper_units`, the MRE mounts do reduce the battery's peak-to-peak displacement "
        f"({C['paper_units']['red_lo']:.1f}-{C['paper_units']['red_hi']:.1f} %, paper: up to 94.88 %) "
        f"and the MRE accelerations are of the paper's order "
        f"({min(C['paper_units']['acc_mre']):.3g}-{max(C['paper_units']['acc_mre']):.3g} m/s², "
        "paper: 0.001-0.014 m/s²)"
        + (
            ", with MRBD 1A below MRBD 2A at every speed as in the paper."
            if D["pu_1A_below_2A"]
            else "; the ranking of MRBD 1A and 2A differs from the paper's at some speed."
        ),
        f"Above {D['iso_from'][1]:.1f} Hz the MRE mounts isolate the pack better than the bolts "
        f"(physical units; T_b {D['iso_factor'][0]:.1f}-{D['iso_factor'][1]:.0f} times lower in "
        "10-50 Hz), the one qualitative claim of Sec. 3.6 that the model supports.",
    ]
    cannot = [
        f"**With physical units the MRE mounts do not isolate at the paper's excitation "
        f"frequencies.** The battery modes are at {C['optimized']['bm_text']}, i.e. in or "
        f"just above the 1.39-4.17 Hz excitation, so the MRE pack moves "
        f"{-C['optimized']['red_hi']:.1f}-{-C['optimized']['red_lo']:.1f} % MORE (peak to peak) "
        f"than the bolted one, and its accelerations are "
        f"{min(C['optimized']['acc_mre']):.2g}-{max(C['optimized']['acc_mre']):.2g} m/s², "
        f"{D['acc_ratio'][0]:.0f}-{D['acc_ratio'][1]:.0f} times the paper's Sec. 3.3 values. "
        f"The mounts isolate only above {D['iso_from'][0]:.1f}-{D['iso_from'][1]:.1f} Hz (Fig. 12).",
        f"Mount forces (Table 4): {min(C['optimized']['F_mre']):.0f}-{max(C['optimized']['F_mre']):.0f} N "
        f"with physical units and {min(C['paper_units']['F_mre']):.2g}-{max(C['paper_units']['F_mre']):.2g} N "
        "with paper_units, against the paper's 4.5-54 N; neither reading reproduces Table 4. "
        "The paper's WOMRBD 'damping force' (~2 N at ~1 m/s) has no counterpart: a bolted pack's "
        f"mounts carry its inertia ({min(C['optimized']['F_bolt']):.0f}-{max(C['optimized']['F_bolt']):.0f} N here).",
        "Table 5 cannot be compared number for number: its dB/Hz values have no stated signal or "
        "reference, its E_tot is labelled kW/Hz although ∫S df of a motion signal is a mean square, "
        "and Eq. 57 subtracts joules (E_dis) from that. The FMU's acceleration PSD peaks at the "
        "excitation frequency, not at the paper's 5.9-21 Hz. The 51.4 % / 39.3 % 'efficiencies' are "
        "not defined and no ratio of Table 5 gives them; the mounts dissipate "
        f"{opt['road_work']['mre_1A']['pct']:.2f} % / {opt['road_work']['mre_2A']['pct']:.2f} % of the road's "
        "work at 20 km/h (physical units).",
        "Table 6 and the abstract's 0.086 at 13.4 Hz cannot be reproduced by this model (by no "
        "consistent linear model, docs/paper-differences.md): the battery's T_b(f) has a single resonance (chassis bounce, 0.73 Hz, "
        f"T = {D['bounce_T'][0]:.2f}-{D['bounce_T'][1]:.2f}; "
        "with paper_units also the pack mode near 0.1 Hz) and falls monotonically above 10 Hz, where "
        "the paper lists up to six peaks per curve; the bolted model has only four modes in all.",
    ]
    d.p("What agrees:")
    d.ul(agree)
    d.p("What cannot agree, and why:")
    d.ul(cannot)
    d.p(
        f"Status counts over the {len(rows)} rows of the comparison table: "
        + "; ".join(
            f"`{rd}`: " + ", ".join(f"{k} {v}" for k, v in sorted(cnt[rd].items())) for rd in data.UNIT_READINGS
        )
        + "."
    )

    # ---- method ----
    d.h(2, "What was run")
    d.ul(
        [
            f"The FMU `{fmu.name}` through fmpy (`mrbd_validation.paper.scenarios.run_scenario`), nine scenarios per "
            "reading: 10/20/30 km/h × {bolted (WOMRBD), MRE 1 A, MRE 2 A}, all states zero at t = 0, "
            f"0-{stop:g} s, output every {args.output_interval:g} s.",
            "Time-domain maxima (peak to peak, Table 4) use the whole run, start-up transient "
            "included; the 'stable' accelerations of Sec. 3.3 are max |battery.a| over t ≥ 0.6·t_end "
            f"(t ≥ {0.6 * stop:g} s; the paper says the response is stable from 12 s).",
            "Table 4 form: **front mount force on the battery (`mount.front.force`) against the "
            "battery's vertical velocity (`battery.v`)**, as the paper's Eq. 54 uses ż_b. For the "
            "bolted pack the FMU reports the bolt reaction. Restore = largest force and the "
            "velocity at that instant, compress = smallest force.",
            "PSD: " + sa.welch_settings_text(1.0 / args.output_interval) + ". dB are 10·log10 of "
            "the density re 1 (m/s²)²/Hz (acceleration) or 1 m²/Hz (displacement).",
            "Energy (Eq. 55-57 made consistent, docs/model.md): E_dis = ∫P dt from the FMU's "
            "`mount.energy` (checked against the trapezoidal integral of `mount.power`); "
            "E_total = ∫S df over 0-50 Hz of the battery acceleration PSD, as the paper does; "
            "E_trans = E_total − E_dis as printed (mixed units, see Section 3.5).",
            f"Transmissibility: `mrbd-linear --mount … --current … --parameter-set … --speed-kmh … "
            f"--csv …` (400 log-spaced points, 0.1-50 Hz) — source here: {trans_src}; the Python "
            "reference `mrbd.reference.transmissibility()` is overlaid as a check. Peaks: interior "
            "local maxima (prominence ≥ 1 % of height) in 0.1-10 Hz and 10-50 Hz.",
            "Modes: the FMU's calculated parameters `modes.frequency[i]`, `modes.dampingRatio[i]` "
            "read after fmi2ExitInitializationMode, next to mrbd-linear and "
            "`mrbd.reference.modal_analysis()`.",
        ]
    )

    # ---- Table 3 ----
    d.h(2, "3.1 MRE element alone: Table 3 and Fig. 7")
    d.p(
        "δ = 2 mm·sin(2π·4 Hz·t), one cycle, F = k0·δ + c0·δ' + α·sinh(β·δ) with Table 1 in "
        'test-rig units (δ mm, F N). The model reads Table 3\'s "area [mm²]" as 10 × ∮F dδ in N·mm; '
        "∮F dδ = π c0 ω X² because the k0 and sinh terms are elastic. The last columns take the "
        "printed numbers as SI (δ = 0.002 m), the paper_units reading."
    )
    d.table(
        [
            "Table 1 column",
            "k0, c0, α, β (printed)",
            "F_min [N] paper / model (Δ)",
            "F_max [N] paper / model (Δ)",
            "area paper",
            "area model (trapezoid)",
            "area 10πc0ωX²",
            "Δ area",
            "SI reading: F_max [N], area",
        ],
        [
            [
                r["label"],
                ", ".join(f"{r['params'][k]:g}" for k in ("k0", "c0", "alpha", "beta")),
                f"{r['paper']['F_min']} / {r['F_min']:.2f} ({r['F_min_err_pct']:+.2f} %)",
                f"{r['paper']['F_max']} / {r['F_max']:.2f} ({r['F_max_err_pct']:+.2f} %)",
                f"{r['paper']['area']}",
                f"{r['area']:.2f}",
                f"{r['area_analytic']:.2f}",
                f"{r['area_err_pct']:+.3f} %",
                f"{r['si_literal']['F_max']:.3g}, {r['si_literal']['area']:.4g}",
            ]
            for r in t3
        ],
    )
    d.p(
        f"Areas agree within {max_area:.3f} % (requirement 0.5 %). The printed loops are not "
        "symmetric (F_max + F_min = "
        + ", ".join(f"{r['paper']['F_max'] + r['paper']['F_min']:+.2f}" for r in t3)
        + " N), i.e. they carry a test-rig offset F0 that the vehicle model sets to 0; the "
        "model's loop is symmetric. Even on the offset-free amplitude (F_max − F_min)/2 the model "
        f"is {min(-e for e in amp_err):.2f}-{max(-e for e in amp_err):.2f} % low. Computed "
        "per extreme the residual spans "
        f"{min(-e for e in fmin_err + fmax_err):.2f}-{max(-e for e in fmin_err + fmax_err):.2f} %. "
        "It is not explained and nothing was adjusted. In the SI reading the forces are ~0.1 N: "
        "Table 3 can only come from test-rig units. Panel (c) of Fig. 7 shows the in-vehicle "
        "loop at 30 km/h: the mounts deflect about 4 mm, twice the 2 mm amplitude at which "
        "Table 1 was identified, so the sinh term is used beyond its fitted range."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig7"].name, f"{FIGURE_CAPTION['fig7']} Reading: {rd}.")

    # ---- 3.2/3.3 ----
    d.h(2, "3.2-3.3 Displacement and acceleration: Figs. 8-9")
    hdr = ["speed", "config"] + [
        f"{q} ({rd})"
        for rd in data.UNIT_READINGS
        for q in ("p2p z [mm]", "Δp2p vs bolted", "stable |a| [m/s²]")
    ]
    trows = []
    for v in runs.SPEEDS_KMH:
        for cfg in data.CONFIGS:
            row = [f"{v:g} km/h", data.CONFIG_LABEL[cfg]]
            for rd in data.UNIT_READINGS:
                a = R[rd]["analysis"][(int(v), cfg)]
                red = R[rd]["ptp_red"].get((int(v), cfg))
                row += [
                    f"{a['ptp_z'] * 1000:.3f}",
                    "" if red is None else f"{-red:+.1f} %",
                    f"{a['steady_acc']:.4g}",
                ]
            trows.append(row)
    d.table(hdr, trows)
    d.p(
        "Δp2p: change of the peak-to-peak battery displacement against the bolted pack "
        "(negative = reduction; the paper claims up to −94.88 %). With physical units the bolted "
        "and MRE curves nearly coincide at 10 km/h and the MRE pack moves more at 20 and 30 km/h "
        "(battery modes " + C["optimized"]["bm_text"] + "). With paper_units the pack is isolated; "
        "what remains is its free oscillation near 0.1 Hz (damping ratio ≈ 0.01), started at t = 0, "
        "which does not decay within the run."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig8"].name, f"{FIGURE_CAPTION['fig8']} Reading: {rd}.")
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig9"].name, f"{FIGURE_CAPTION['fig9']} Reading: {rd}.")

    # ---- 3.4 ----
    d.h(2, "3.4 Damping force vs velocity: Table 4 and Fig. 10")
    hdr = ["speed", "config", "paper restore (v, F)", "paper compress (v, F)"] + [
        f"{ph} ({rd})" for rd in data.UNIT_READINGS for ph in ("restore", "compress", "max |v|")
    ]
    trows = []
    for (v, cfg), (rest, comp) in data.TABLE4_PAPER.items():
        row = [f"{v} km/h", data.CONFIG_LABEL[cfg], f"{rest}", f"{comp}"]
        for rd in data.UNIT_READINGS:
            a = R[rd]["analysis"][(v, cfg)]
            t4 = a["table4"]
            row += [
                f"({t4['restore'][0]:.3g}, {t4['restore'][1]:.4g})",
                f"({t4['compress'][0]:.3g}, {t4['compress'][1]:.4g})",
                f"{a['vmax']:.3g}",
            ]
        trows.append(row)
    d.table(hdr, trows)
    vm_opt = [R["optimized"]["analysis"][k]["vmax"] for k in R["optimized"]["analysis"] if k[1] != "bolted"]
    vm_b = [R["optimized"]["analysis"][k]["vmax"] for k in R["optimized"]["analysis"] if k[1] == "bolted"]
    d.p(
        "v in m/s (battery velocity), F in N (front mount force on the battery; the rear "
        "mount's peaks are of the same size). The paper's text gives −52.43 N for MRBD 2A at "
        "30 km/h where its Table 4 prints −52.13 N. The paper's MRBD velocities at the force "
        "peaks (0.04-0.18 m/s) are of the order of the largest battery velocity with physical "
        f"units (max |v| = {min(vm_opt):.2f}-{max(vm_opt):.2f} m/s), but the paper's peaks sit at "
        "the velocity extremes (a damper-like, monotonic force-velocity curve), whereas the "
        "model's mount force is mostly elastic (k0·δ + α·sinh βδ) and peaks near zero velocity, "
        "so Fig. 10's curves are loops. The paper's WOMRBD velocities (about 1 m/s) are no "
        f"battery velocity of either reading (max {min(vm_b):.2f}-{max(vm_b):.2f} m/s bolted); they "
        "are of the order of "
        "the road's vertical velocity (0.31-0.92 m/s at 35 mm and 1.39-4.17 Hz)."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig10"].name, f"{FIGURE_CAPTION['fig10']} Reading: {rd}.")

    # ---- 3.5 ----
    d.h(2, "3.5 Power spectral density and energy: Table 5 and Fig. 11")
    d.p(
        "Why the paper's energy balance has no consistent units: Eq. 55's E_dis = ∫c·ż² dt is an "
        "energy in J (made consistent here with the mounts' relative velocity, docs/model.md). Eq. 56's "
        "E_total = ∫S_x(f) df of a PSD is the mean square of the signal — (m/s²)² for an "
        "acceleration, m² for a displacement — not an energy, let alone kW/Hz (Table 5's unit for "
        "E_tot). Table 5's 'E_dis = S_x,max [dB/Hz]' column is a PSD peak level, a third kind of "
        "quantity, and its footnote converts dB/Hz to W/Hz, which is only meaningful for a signal "
        "whose square is a power. Eq. 57's E_trans = E_total − E_dis therefore subtracts joules "
        "from a mean square; it is computed below only to show this, and is not a physical "
        "quantity."
    )
    hdr = ["speed", "config", "paper S_max @ f", "paper E_tot"] + [
        f"{q} ({rd})"
        for rd in data.UNIT_READINGS
        for q in ("S_max [dB re (m/s²)²/Hz] @ f", "E_total [(m/s²)²]", "E_dis [J]", "E_trans (mixed)")
    ]
    trows = []
    for (v, cfg), (db, fp, et) in data.TABLE5_PAPER.items():
        row = [f"{v} km/h", data.CONFIG_LABEL[cfg], f"{db} @ {fp} Hz", f"{et}"]
        for rd in data.UNIT_READINGS:
            e = R[rd]["analysis"][(v, cfg)]["energy"]
            row += [
                f"{e['psd_peak']['db']:.2f} @ {e['psd_peak']['f_hz']:.2f} Hz",
                f"{e['E_total']:.4g}",
                f"{e['E_dis']:.4g}",
                f"{e['E_trans']:.4g}",
            ]
        trows.append(row)
    d.table(hdr, trows)
    chk = max(
        abs(R[rd]["analysis"][k]["energy"]["E_dis"] - R[rd]["analysis"][k]["energy"]["E_dis_trapezoid"])
        / max(R[rd]["analysis"][k]["energy"]["E_dis"], 1e-300)
        for rd in data.UNIT_READINGS
        for k in R[rd]["analysis"]
        if k[1] != "bolted"
    )
    d.p(
        f"E_dis from `mount.energy` agrees with the trapezoidal integral of `mount.power` within "
        f"{chk:.1e} (relative). E_total matches the signal's variance within "
        f"{100 * D['etot_var_dev']:.0f} % (the Welch PSD integrates to the mean square; the record "
        "is not stationary, and each segment is weighted by its Hann window). The FMU's acceleration PSD peaks at the "
        "excitation frequency (the 0.244 Hz bin nearest to 1.39/2.78/4.17 Hz) in every case; "
        "the MRE's odd sinh term adds odd harmonics (3f, 5f, …) that are visible in Fig. 11, "
        "strongest for MRBD 1A. The paper's peak frequencies (5.85, 8.98, 12.89, 14.45, 17.19, "
        "18.36, 21.09 Hz) are all within 0.01 Hz of multiples of 0.390625 Hz = 100 Hz/256, which "
        "is consistent with an FFT/Welch segment of 2.56 s; its 10 and 20 km/h MRBD rows are "
        "identical, which looks like a copy error."
    )
    cand = comparison.paper_efficiency_candidates()
    d.p(
        "The abstract's 'efficiencies' 51.4 % (MRBD 1A) and 39.3 % (MRBD 2A) at 20 km/h are not "
        "defined in the paper. Ratios of its own Table 5 at 20 km/h: "
        + "; ".join(f"{k} = {a:.1f} % / {b:.1f} %" for k, (a, b) in cand.items())
        + " — none gives 51.4 % / 39.3 %. Two consistent counterparts from the FMU:"
    )
    erows = []
    for rd in data.UNIT_READINGS:
        an = R[rd]["analysis"]
        for cfg in ("mre_1A", "mre_2A"):
            rw = R[rd]["road_work"][cfg]
            erows.append(
                [
                    rd,
                    data.CONFIG_LABEL[cfg],
                    f"{100 * an[(20, cfg)]['energy']['E_total'] / an[(20, 'bolted')]['energy']['E_total']:.3g} %",
                    f"{rw['E_dis_fmu']:.4g}",
                    f"{rw['E_dis_ref']:.4g}",
                    f"{rw['road_work']:.5g}",
                    f"{rw['pct']:.3g} %",
                    f"{data.PAPER['efficiency_pct'][cfg]} %",
                ]
            )
    d.table(
        [
            "reading",
            "config",
            "E_total(MRE)/E_total(bolted), battery.a",
            "E_dis FMU [J]",
            "E_dis reference [J]",
            "road work W_road [J] (reference)",
            "E_dis / W_road",
            "paper",
        ],
        erows,
    )
    d.p(
        "The road's work on the vehicle is not an FMU output; it comes from the Python reference's "
        "energy audit (`mrbd.reference.energy_budget`), whose mount dissipation matches the FMU's. "
        "Most of the road's work is dissipated in the suspension dampers."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig11"].name, f"{FIGURE_CAPTION['fig11']} Reading: {rd}.")

    # ---- 3.6 ----
    d.h(2, "3.6 Transmissibility: Table 6 and Fig. 12")
    d.p(
        "Road-referenced T_b = |Z_b|/√(|Z_r1|²+|Z_r2|²) (docs/linear-analysis.md) and wheel-referenced "
        "T_b = |Z_b|/√(|Z_u1|²+|Z_u2|²) (the paper's Eq. 40 literally). Both have the same peaks. "
        f"mrbd-linear and the Python reference agree within {t_rel:.1e} (relative) on every curve."
    )
    hdr = [
        "reading",
        "speed",
        "config",
        "peaks 0.1-10 Hz (f Hz: T)",
        "max 10-50 Hz (f Hz: T)",
        "paper Table 6 (f Hz: T)",
    ]
    trows = []
    for rd in data.UNIT_READINGS:
        for (v, cfg), e in R[rd]["trans"].items():
            lo = e["peaks_road"]["0.1-10 Hz"]
            hi = e["peaks_road"]["10-50 Hz"]
            trows.append(
                [
                    rd,
                    f"{v} km/h",
                    data.CONFIG_LABEL[cfg],
                    ", ".join(f"{f:.2f}: {T:.3g}" for f, T in lo["peaks"]) or "none",
                    ", ".join(f"{f:.2f}: {T:.3g}" for f, T in hi["peaks"])
                    or f"no peak; {hi['max'][0]:.1f}: {hi['max'][1]:.3g} (band edge)",
                    ", ".join(f"{f}: {T}" for T, f in data.TABLE6_PAPER[(v, cfg)]),
                ]
            )
    d.table(hdr, trows)
    d.p(
        "The model has one resonance in the battery's transmissibility: the chassis bounce at "
        f"0.73 Hz (T = {D['bounce_T'][0]:.2f}-{D['bounce_T'][1]:.2f} over speeds and mounts), plus, with paper_units, the pack's own "
        "mode near 0.1 Hz (T ≈ 28, nearly undamped). The wheel-hop modes (9.47 Hz front, 12.19 Hz "
        "rear) exist in every configuration but are damped (ζ = 0.81 and 0.36 with the suspension "
        "damping of Table 2 on 30 kg wheels) and leave no peak. The paper lists six WOMRBD peaks "
        "at 3.9-34.8 Hz for a bolted system that has four modes, at the same frequencies for every "
        "speed but with speed-dependent heights. They cannot be resonances of the model, and "
        "they are not the interference of the front and rear inputs either (the wheelbase delay "
        "L/v would move such ripples with speed; here the damping smooths them out entirely). "
        "Above 10 Hz the MRE mounts do isolate: with physical units T_b is "
        f"{D['iso_factor'][0]:.1f}-{D['iso_factor'][1]:.0f} times below the bolted pack's in "
        f"10-50 Hz, and below it from {D['iso_from'][0]:.1f}-{D['iso_from'][1]:.1f} Hz on; this is "
        "the one qualitative claim of Sec. 3.6 the model supports."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig12"].name, f"{FIGURE_CAPTION['fig12']} Reading: {rd}.")

    # ---- modes ----
    d.h(2, "Modes")
    d.p(
        "Undamped natural frequencies [Hz] and damping ratios ζ = −Re(s)/|s| of the linearised "
        "model (sinh linearised at δ = 0: pad stiffness k0 + αβ), from the FMU's calculated "
        "parameters after initialisation, from mrbd-linear (printed at 20 km/h; modes do not "
        "depend on speed) and from the Python reference. Battery-dominated modes (more than half "
        "the kinetic energy in z_b, θ_b): optimized "
        + C["optimized"]["bm_text"]
        + "; paper_units "
        + C["paper_units"]["bm_text"]
        + "."
    )
    d.table(
        [
            "reading",
            "config",
            "mode",
            "FMU f [Hz]",
            "FMU ζ",
            "mrbd-linear f / ζ",
            "reference f [Hz]",
            "reference ζ",
        ],
        _modes_rows(R),
    )

    # ---- comparison table ----
    d.h(2, "Comparison table: every number of Sec. 3.1-3.6 and the abstract")
    d.p(
        "Status: 'agrees' = within 10 % (Table 3 areas: 0.5 %; Table 4 velocities: 20 %), "
        "'residual' = Table 3's known, unexplained peak-force residual (docs/paper-differences.md), 'within x2' = "
        "same sign and within a factor 2, 'differs' otherwise, 'n/a' = not "
        "comparable (different units). Table 6 values are the FMU's road-referenced T_b at the "
        "paper's frequency. Table 3's paper_units column takes the printed numbers as SI."
    )
    d.table(
        ["section", "item", "paper", "FMU optimized", "status", "FMU paper_units", "status", "reason"],
        [
            [
                r["section"],
                r["item"],
                r["paper"],
                r["optimized"],
                r["status_optimized"],
                r["paper_units"],
                r["status_paper_units"],
                r["reason"],
            ]
            for r in rows
        ],
    )

    cc.add_section(d, R["control"], R["control"]["figure"].name)

    # ---- findings ----
    d.h(2, "Notes on the FMU, the tool and the paper")
    notes = []
    msgs = sorted({m.split(": ", 1)[1] for rd in data.UNIT_READINGS for m in R[rd]["sim"]["messages"]})
    notes.append(
        "FMU log messages during the runs: "
        + ("; ".join(f'"{m}"' for m in msgs) if msgs else "none")
        + " (the paper_units warning is expected, docs/mre-mount.md)."
    )
    notes.append(
        "The paper's internal inconsistencies found while comparing: Table 4 vs text "
        "(−52.13 vs −52.43 N); Table 5 10 and 20 km/h MRBD rows identical; Table 5 units "
        "(dB/Hz labelled E_dis, kW/Hz for ∫S df); the 51.4 %/39.3 % not derivable; the "
        "text of Sec. 3.6 assigns 0.682/0.398 to MRBD 1A/WOMRBD while Table 6 assigns "
        "them to WOMRBD/MRBD 1A; Table 6's 30 km/h row '0.117 @ 24.6, 0.126 @ 22.4' has "
        "no WOMRBD entry and is read by column position; Sec. 3.3's '0.002 and 0.01 "
        "m/s² lower than MRBD 2A' is read as the MRBD 1A values; Sec. 2.1 gives "
        "A = 5 mm, λ = 0.3 m, Sec. 3.2 A = 35 mm (the model uses 35 mm, λ = 2 m)."
    )
    notes.append(
        "Not reproducible at all: the GA convergence of Fig. 4 (fitness 224.265/121.212 "
        "needs the experimental loops of Yu et al.). The paper's Figs. 8-12 are compared with "
        "constant currents, as its labels MRBD 1A / MRBD 2A suggest; the semi-active "
        "controller of Sec. 2.6 has its own section above, with no paper result to "
        "compare with."
    )
    d.ul(notes)

    road_report.add(d, R["roads"])
    sweep_section(d, args.out.resolve())

    d.h(2, "Run times")
    d.table(["step", "wall time [s]"], [[t, f"{s:.2f}"] for t, s in prog.times])
    for rd in data.UNIT_READINGS:
        w = R[rd]["sim"]["wall_s"]
        d.p(
            f"FMU runs ({rd}): {len(w)} runs of {stop:g} s, {sum(w.values()):.2f} s wall in total, "
            f"{max(w.values()):.2f} s the longest."
        )
    d.p(
        "Reproduce: `bash validation/run_validation.sh` (builds the FMU, writes this report, "
        "re-packages the FMU with it as documentation/validation.html)."
    )
    return d


def sweep_section(d, out_dir):
    """The example parameter study (validation/studies/isolation_map.toml), if its
    results exist in validation/output/sweeps/isolation_map/; else nothing."""
    try:
        from mrbd_validation.report import sweep_section as section
    except ImportError as e:
        print(f"  sweep section skipped: {e}", flush=True)
        return
    section.add(d, out_dir)


def parse_args(argv=None):
    p = argparse.ArgumentParser(description="Write the paper-vs-FMU validation report.")
    p.add_argument("--fmu", type=Path, default=runs.DEFAULT_FMU, help="the .fmu file")
    p.add_argument("--out", type=Path, default=DEFAULT_OUT, help=f"output folder (default {DEFAULT_OUT})")
    p.add_argument("--stop-time", type=float, default=20.0, help="simulated time, s (default 20)")
    p.add_argument("--output-interval", type=float, default=1e-3, help="output interval, s (default 1e-3)")
    p.add_argument(
        "--no-linear-tool",
        action="store_true",
        help="do not build/use mrbd-linear (transmissibility from the Python reference)",
    )
    args = p.parse_args(argv)
    if not (args.stop_time > 0 and math.isfinite(args.stop_time)):
        p.error("--stop-time must be positive")
    if not 0 < args.output_interval <= args.stop_time / 8:
        p.error("--output-interval must be > 0 and at most stop-time/8")
    return args


def main(argv=None) -> int:
    args = parse_args(argv)
    fmu = args.fmu.resolve()
    if not fmu.is_file():
        print(f"error: FMU not found: {fmu}\nBuild it with: {ps.BUILD_COMMAND}", file=sys.stderr)
        return 2
    import fmpy

    out_dir = args.out.resolve()
    out_dir.mkdir(parents=True, exist_ok=True)
    md = fmpy.read_model_description(str(fmu))
    md_info = {"guid": md.guid, "date": md.generationDateAndTime}
    t_start = time.perf_counter()
    prog = Progress(total=2 + 7 * len(data.UNIT_READINGS) + 5)
    R = {"table3": prog.run("Table 3: MRE element loops", runs.table3)}
    exe = None
    if args.no_linear_tool:
        prog.run("mrbd-linear: skipped (--no-linear-tool)", lambda: None)
    else:
        exe = prog.run(
            "build mrbd-linear (cargo build --release -p mrbd-fmu --bin mrbd-linear)",
            build.build_linear_tool,
            lambda m: print(f"  warning: {m}", flush=True),
        )
    for rd in data.UNIT_READINGS:
        R[rd] = run_reading(prog, rd, fmu, exe, args, R["table3"], out_dir)
    R["control"] = prog.run(
        "semi-active controller vs passive currents (FMU; reference at 20 km/h)",
        cc.compare_and_plot,
        fmu,
        R["optimized"]["sim"]["runs"],
        out_dir,
        args.stop_time,
        args.output_interval,
    )
    R["roads"] = prog.run(
        "ISO 8608 road and bump, bolted and MRE 0/1/2 A (FMU)",
        road_report.run,
        fmu,
        out_dir,
        args.stop_time,
        args.output_interval,
    )
    R["comparison"] = prog.run("comparison table", comparison.comparison_rows, R)
    doc = prog.run("compose the report", build_document, R, args, prog, fmu, exe, md_info)
    md_path = out_dir / "report.md"
    html_path = out_dir / "validation.html"

    def write():
        md_path.write_text(doc.markdown(), encoding="utf-8")
        html_path.write_text(doc.html("MRBDHalfCar: validation against the paper", out_dir), encoding="utf-8")

    prog.run("write report.md and validation.html", write)
    print(f"report:      {md_path}")
    print(f"html:        {html_path}")
    print(f"total wall time {time.perf_counter() - t_start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
