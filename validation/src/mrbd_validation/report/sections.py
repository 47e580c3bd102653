"""The validation report's sections, one function each, in the order of the report: each takes
the document (report.document.Doc), the results R (report.main) and the Numbers computed from
them (report.numbers), and adds its headings, prose, tables and figures. The paper's numbers
come from mrbd_validation.paper.data."""

import math

from mrbd import signal_analysis as sa
from mrbd_validation import road_report
from mrbd_validation.paper import comparison, data, runs
from mrbd_validation.paper import control_comparison as cc
from mrbd_validation.report import long_drive_section
from mrbd_validation.report import numbers as num
from mrbd_validation.report.document import Doc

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


def header(d, R, n):
    """The title and what was run with which FMU, from which commit."""
    d.h(1, "MRBDHalfCar: validation against the paper")
    d.p(
        f"Generated {n.generated} from commit "
        f"`{n.commit}`; FMU `{n.fmu_name}` (GUID `{n.guid}`, generated "
        f"{n.fmu_generated}); simulated window 0-{n.stop_time:g} s at {n.output_interval:g} s output "
        f"interval; transmissibility from {n.trans_src}."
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


def summary(d, R, n):
    """What agrees, what cannot agree and why, and the comparison table's status counts."""
    eff = data.PAPER["efficiency_pct"]
    rows = n.comparison
    opt = R["optimized"]
    C = n.context
    max_area = n.max_area
    fmax_err = n.fmax_err
    fmin_err = n.fmin_err
    amp_err = n.amp_err
    t_rel = n.t_rel
    wf = n.modes_worst_f
    wz = n.modes_worst_z
    modes_missing = n.modes_missing
    cnt = n.status_counts
    D = n.derived
    d.h(2, "Summary")
    agree = [
        f"**Table 3 is reproduced** in test-rig units: the four hysteresis-loop areas agree "
        f"within {max_area:.2f} % (10·∮F dδ = 10·π c0 ω X²). The peak forces are "
        f"{min(-e for e in fmax_err):.1f}-{max(-e for e in fmax_err):.1f} % (F_max) and "
        f"{min(-e for e in fmin_err):.1f}-{max(-e for e in fmin_err):.1f} % (|F_min|) below the "
        f"printed ones ({min(-e for e in amp_err):.1f}-{max(-e for e in amp_err):.1f} % on the "
        "offset-free amplitude); this residual is unexplained and reported as it is.",
        f"The excitation frequencies ({', '.join(map(str, data.EXCITATION_HZ))} Hz) and road amplitude "
        f"({data.PAPER['road_amplitude_m'] * 1000:g} mm) are the paper's.",
        f"Internal consistency: the FMU's calculated parameters `modes.*` equal the Python "
        f"reference's modal analysis (worst relative difference {wf:.1e} in frequency, {wz:.1e} in "
        f"damping ratio{'; some cases missing' if modes_missing else ''}); mrbd-linear's T_b(f) equals "
        f"the reference's within {t_rel:.1e}; the FMU's time response equals the reference's "
        f"within {max(max(R[rd]['check'].values()) for rd in data.UNIT_READINGS):.1e} (relative to "
        "the peak); its mount.energy equals the reference's energy audit.",
        f"With `paper_units`, the MRE mounts do reduce the battery's peak-to-peak displacement "
        f"({C['paper_units']['red_lo']:.1f}-{C['paper_units']['red_hi']:.1f} %, paper: up to "
        f"{data.PAPER['ptp_reduction_pct']} %) "
        f"and the MRE accelerations are of the paper's order "
        f"({min(C['paper_units']['acc_mre']):.3g}-{max(C['paper_units']['acc_mre']):.3g} m/s², "
        f"paper: {data.STEADY_ACC_RANGE[0]:g}-{data.STEADY_ACC_RANGE[1]:g} m/s²)"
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
        f"just above the {data.EXCITATION_HZ[0]}-{data.EXCITATION_HZ[-1]} Hz excitation, so the MRE pack "
        "moves "
        f"{-C['optimized']['red_hi']:.1f}-{-C['optimized']['red_lo']:.1f} % MORE (peak to peak) "
        f"than the bolted one, and its accelerations are "
        f"{min(C['optimized']['acc_mre']):.2g}-{max(C['optimized']['acc_mre']):.2g} m/s², "
        f"{D['acc_ratio'][0]:.0f}-{D['acc_ratio'][1]:.0f} times the paper's Sec. 3.3 values. "
        f"The mounts isolate only above {D['iso_from'][0]:.1f}-{D['iso_from'][1]:.1f} Hz (Fig. 12).",
        f"Mount forces (Table 4): {min(C['optimized']['F_mre']):.0f}-{max(C['optimized']['F_mre']):.0f} N "
        f"with physical units and {min(C['paper_units']['F_mre']):.2g}-{max(C['paper_units']['F_mre']):.2g} "
        "N "
        f"with paper_units, against the paper's {data.TABLE4_MRE_FORCE_RANGE[0]:.1f}-"
        f"{data.TABLE4_MRE_FORCE_RANGE[1]:.0f} N; neither reading reproduces Table 4. "
        "The paper's WOMRBD 'damping force' (~2 N at ~1 m/s) has no counterpart: a bolted pack's "
        f"mounts carry its inertia ({min(C['optimized']['F_bolt']):.0f}-{max(C['optimized']['F_bolt']):.0f} "
        "N here).",
        "Table 5 cannot be compared number for number: its dB/Hz values have no stated signal or "
        "reference, its E_tot is labelled kW/Hz although ∫S df of a motion signal is a mean square, "
        "and Eq. 57 subtracts joules (E_dis) from that. The FMU's acceleration PSD peaks at the "
        f"excitation frequency, not at the paper's {data.TABLE5_PEAK_FREQUENCIES[0]}-"
        f"{data.TABLE5_PEAK_FREQUENCIES[-1]} Hz. The {eff['mre_1A']} % / {eff['mre_2A']} % 'efficiencies' "
        "are "
        "not defined and no ratio of Table 5 gives them; the mounts dissipate "
        f"{opt['road_work']['mre_1A']['pct']:.2f} % / {opt['road_work']['mre_2A']['pct']:.2f} % of the "
        "road's "
        "work at 20 km/h (physical units).",
        f"Table 6 and the abstract's {data.PAPER['abstract_peak'][2]} at {data.PAPER['abstract_peak'][3]} Hz "
        "cannot be reproduced by this model (by no "
        "consistent linear model, docs/paper-differences.md): the battery's T_b(f) has a single resonance "
        "(chassis bounce, 0.73 Hz, "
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
            f"`{rd}`: " + ", ".join(f"{k} {v}" for k, v in sorted(cnt[rd].items()))
            for rd in data.UNIT_READINGS
        )
        + "."
    )


def method(d, R, n):
    """What was run and how each quantity is computed."""
    stop = n.stop_time
    trans_src = n.trans_src
    d.h(2, "What was run")
    d.ul(
        [
            f"The FMU `{n.fmu_name}` through fmpy (`mrbd_validation.paper.scenarios.run_scenario`), nine "
            "scenarios per "
            "reading: 10/20/30 km/h × {bolted (WOMRBD), MRE 1 A, MRE 2 A}, all states zero at t = 0, "
            f"0-{stop:g} s, output every {n.output_interval:g} s.",
            "Time-domain maxima (peak to peak, Table 4) use the whole run, start-up transient "
            "included; the 'stable' accelerations of Sec. 3.3 are max |battery.a| over t ≥ 0.6·t_end "
            f"(t ≥ {0.6 * stop:g} s; the paper says the response is stable from "
            f"{data.PAPER['stable_from_s']} s).",
            "Table 4 form: **front mount force on the battery (`mount.front.force`) against the "
            "battery's vertical velocity (`battery.v`)**, as the paper's Eq. 54 uses ż_b. For the "
            "bolted pack the FMU reports the bolt reaction. Restore = largest force and the "
            "velocity at that instant, compress = smallest force.",
            "PSD: " + sa.welch_settings_text(1.0 / n.output_interval) + ". dB are 10·log10 of "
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


def element_table3(d, R, n):
    """Sec. 3.1: the MRE element alone (Table 3, Fig. 7)."""
    t3 = n.table3
    max_area = n.max_area
    fmax_err = n.fmax_err
    fmin_err = n.fmin_err
    amp_err = n.amp_err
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


def displacement_and_acceleration(d, R, n):
    """Sec. 3.2-3.3: battery displacement and acceleration (Figs. 8-9)."""
    C = n.context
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
        f"(negative = reduction; the paper claims up to {data.minus(-data.PAPER['ptp_reduction_pct'])} %). "
        "With physical units the bolted "
        "and MRE curves nearly coincide at 10 km/h and the MRE pack moves more at 20 and 30 km/h "
        "(battery modes " + C["optimized"]["bm_text"] + "). With paper_units the pack is isolated; "
        "what remains is its free oscillation near 0.1 Hz (damping ratio ≈ 0.01), started at t = 0, "
        "which does not decay within the run."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig8"].name, f"{FIGURE_CAPTION['fig8']} Reading: {rd}.")
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig9"].name, f"{FIGURE_CAPTION['fig9']} Reading: {rd}.")


def force_and_velocity(d, R, n):
    """Sec. 3.4: mount force against battery velocity (Table 4, Fig. 10)."""
    amp = data.PAPER["road_amplitude_m"]
    road_v = [2 * math.pi * f * amp for f in (data.EXCITATION_HZ[0], data.EXCITATION_HZ[-1])]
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
        "mount's peaks are of the same size). The paper's text gives "
        f"{data.minus(data.PAPER['sec34_text'][(30, 'mre_2A')][1])} N for MRBD 2A at "
        f"30 km/h where its Table 4 prints {data.minus(data.TABLE4_PAPER[(30, 'mre_2A')][1][1])} N. The "
        "paper's MRBD velocities at the force peaks "
        f"({data.TABLE4_MRE_VELOCITY_RANGE[0]:.2f}-{data.TABLE4_MRE_VELOCITY_RANGE[1]:.2f} m/s) are of the "
        "order of the largest battery velocity with physical "
        f"units (max |v| = {min(vm_opt):.2f}-{max(vm_opt):.2f} m/s), but the paper's peaks sit at "
        "the velocity extremes (a damper-like, monotonic force-velocity curve), whereas the "
        "model's mount force is mostly elastic (k0·δ + α·sinh βδ) and peaks near zero velocity, "
        "so Fig. 10's curves are loops. The paper's WOMRBD velocities (about 1 m/s) are no "
        f"battery velocity of either reading (max {min(vm_b):.2f}-{max(vm_b):.2f} m/s bolted); they "
        "are of the order of "
        f"the road's vertical velocity ({road_v[0]:.2f}-{road_v[1]:.2f} m/s at {amp * 1000:g} mm and "
        f"{data.EXCITATION_HZ[0]}-{data.EXCITATION_HZ[-1]} Hz)."
    )
    for rd in data.UNIT_READINGS:
        d.img(R[rd]["figs"]["fig10"].name, f"{FIGURE_CAPTION['fig10']} Reading: {rd}.")


def psd_and_energy(d, R, n):
    """Sec. 3.5: PSD and energy (Table 5, Fig. 11) and the abstract's 'efficiencies'."""
    eff = data.PAPER["efficiency_pct"]
    D = n.derived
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
        "is not stationary, and each segment is weighted by its Hann window). The FMU's acceleration PSD "
        "peaks at the "
        f"excitation frequency (the 0.244 Hz bin nearest to {'/'.join(map(str, data.EXCITATION_HZ))} Hz) "
        "in every case; "
        "the MRE's odd sinh term adds odd harmonics (3f, 5f, …) that are visible in Fig. 11, "
        "strongest for MRBD 1A. The paper's peak frequencies "
        f"({', '.join(map(str, data.TABLE5_PEAK_FREQUENCIES))} Hz) are all within 0.01 Hz of multiples of "
        "0.390625 Hz = 100 Hz/256, which "
        "is consistent with an FFT/Welch segment of 2.56 s; its 10 and 20 km/h MRBD rows are "
        "identical, which looks like a copy error."
    )
    cand = comparison.paper_efficiency_candidates()
    d.p(
        f"The abstract's 'efficiencies' {eff['mre_1A']} % (MRBD 1A) and {eff['mre_2A']} % (MRBD 2A) at "
        "20 km/h are not "
        "defined in the paper. Ratios of its own Table 5 at 20 km/h: "
        + "; ".join(f"{k} = {a:.1f} % / {b:.1f} %" for k, (a, b) in cand.items())
        + f" — none gives {eff['mre_1A']} % / {eff['mre_2A']} %. Two consistent counterparts from the "
        "FMU:"
    )
    erows = []
    for rd in data.UNIT_READINGS:
        an = R[rd]["analysis"]
        for cfg in ("mre_1A", "mre_2A"):
            rw = R[rd]["road_work"][cfg]
            ratio = 100 * an[(20, cfg)]["energy"]["E_total"] / an[(20, "bolted")]["energy"]["E_total"]
            erows.append(
                [
                    rd,
                    data.CONFIG_LABEL[cfg],
                    f"{ratio:.3g} %",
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


def transmissibility(d, R, n):
    """Sec. 3.6: transmissibility (Table 6, Fig. 12)."""
    t_rel = n.t_rel
    D = n.derived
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
        f"0.73 Hz (T = {D['bounce_T'][0]:.2f}-{D['bounce_T'][1]:.2f} over speeds and mounts), plus, with "
        "paper_units, the pack's own "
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


def modes(d, R, n):
    """The linearised model's modes: the FMU, mrbd-linear and the reference."""
    C = n.context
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
        num.modes_rows(R),
    )


def comparison_table(d, R, n):
    """Every number of Sec. 3.1-3.6 and the abstract against the FMU (paper.comparison)."""
    rows = n.comparison
    d.h(2, "Comparison table: every number of Sec. 3.1-3.6 and the abstract")
    d.p(
        "Status: 'agrees' = within 10 % (Table 3 areas: 0.5 %; Table 4 velocities: 20 %), "
        "'residual' = Table 3's known, unexplained peak-force residual (docs/paper-differences.md), 'within "
        "x2' = "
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


def notes(d, R, n):
    """The FMU's log messages, the paper's inconsistencies, what cannot be reproduced at all."""
    eff = data.PAPER["efficiency_pct"]
    acc = data.PAPER["steady_acc"]
    amp = data.PAPER["road_amplitude_m"]
    road21 = data.PAPER["sec21_road"]
    shared = data.PAPER["shared_mode_hz"]
    # Table 6's 30 km/h row without a WOMRBD entry: MRBD 1A's 5th and MRBD 2A's 2nd peak.
    t6_1a, t6_2a = data.TABLE6_PAPER[(30, "mre_1A")][4], data.TABLE6_PAPER[(30, "mre_2A")][1]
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
        f"({data.minus(data.TABLE4_PAPER[(30, 'mre_2A')][1][1])} vs "
        f"{data.minus(data.PAPER['sec34_text'][(30, 'mre_2A')][1])} N); Table 5 10 and 20 km/h MRBD rows "
        "identical; Table 5 units "
        f"(dB/Hz labelled E_dis, kW/Hz for ∫S df); the {eff['mre_1A']} %/{eff['mre_2A']} % not derivable; "
        f"the text of Sec. 3.6 assigns {data.table6_at(10, 'bolted', shared)}/"
        f"{data.table6_at(10, 'mre_1A', shared)} to MRBD 1A/WOMRBD while Table 6 assigns "
        f"them to WOMRBD/MRBD 1A; Table 6's 30 km/h row '{t6_1a[0]} @ {t6_1a[1]}, {t6_2a[0]} @ {t6_2a[1]}' "
        "has no WOMRBD entry and is read by column position; Sec. 3.3's "
        f"'{acc[(10, 'mre_1A')]} and {acc[(20, 'mre_1A')]} "
        "m/s² lower than MRBD 2A' is read as the MRBD 1A values; Sec. 2.1 gives "
        f"A = {road21[0] * 1000:g} mm, λ = {road21[1]} m, Sec. 3.2 A = {amp * 1000:g} mm (the model uses "
        f"{amp * 1000:g} mm, λ = 2 m)."
    )
    notes.append(
        "Not reproducible at all: the GA convergence of Fig. 4 (fitness "
        f"{data.PAPER['ga_fitness'][0]}/{data.PAPER['ga_fitness'][1]} "
        "needs the experimental loops of Yu et al.). The paper's Figs. 8-12 are compared with "
        "constant currents, as its labels MRBD 1A / MRBD 2A suggest; the semi-active "
        "controller of Sec. 2.6 has its own section above, with no paper result to "
        "compare with."
    )
    d.ul(notes)


def control(d, R, n):
    """The semi-active controller against the passive currents (paper.control_comparison)."""
    cc.add_section(d, R["control"], R["control"]["figure"].name)


def roads(d, R, n):
    """ISO 8608 road and bump (mrbd_validation.road_report)."""
    road_report.add(d, R["roads"])


def long_drives(d, R, n):
    """The adaptation laws over 1 200 s (mrbd_validation.report.long_drive_section)."""
    long_drive_section.add(d, R["long_drive"])


def sweep(d, R, n, out_dir):
    """The example parameter study (validation/studies/isolation_map.toml), if its results exist
    in validation/output/sweeps/isolation_map/; else nothing."""
    try:
        from mrbd_validation.report import sweep_section
    except ImportError as e:  # mrbd.sweep needs dask and pyarrow
        print(f"  sweep section skipped: {e}", flush=True)
        return
    sweep_section.add(d, out_dir)


def run_times(d, R, n, step_times):
    """The wall time of every step and of the FMU runs; how to reproduce the report."""
    d.h(2, "Run times")
    d.table(["step", "wall time [s]"], [[t, f"{s:.2f}"] for t, s in step_times])
    for rd in data.UNIT_READINGS:
        w = R[rd]["sim"]["wall_s"]
        d.p(
            f"FMU runs ({rd}): {len(w)} runs of {n.stop_time:g} s, {sum(w.values()):.2f} s wall in total, "
            f"{max(w.values()):.2f} s the longest."
        )
    d.p(
        "Reproduce: `bash validation/run_validation.sh` (builds the FMU, writes this report, "
        "re-packages the FMU with it as documentation/validation.html)."
    )


def build_document(R, n, out_dir, step_times) -> Doc:
    """The whole report, section by section."""
    d = Doc()
    for section in (
        header,
        summary,
        method,
        element_table3,
        displacement_and_acceleration,
        force_and_velocity,
        psd_and_energy,
        transmissibility,
        modes,
        comparison_table,
        control,
        notes,
        roads,
        long_drives,
    ):
        section(d, R, n)
    sweep(d, R, n, out_dir)
    run_times(d, R, n, step_times)
    return d
