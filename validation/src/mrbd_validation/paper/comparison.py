"""The paper-vs-FMU comparison table: every number of Sec. 3.1-3.6 and the abstract (paper.data)
with the FMU's value under both unit readings (paper.runs), a status per reading and a reason."""

import math

import numpy as np

from mrbd import reference as rm
from mrbd import signal_analysis as sa
from mrbd_validation.paper import scenarios as ps
from mrbd_validation.paper.data import (
    CONFIG_LABEL,
    EXCITATION_HZ,
    PAPER,
    TABLE4_PAPER,
    TABLE5_PAPER,
    TABLE5_PEAK_FREQUENCIES,
    TABLE6_PAPER,
    UNIT_READINGS,
)
from mrbd_validation.paper.runs import SPEEDS_KMH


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
    reading holds analysis, ptp_red, trans, road_work (see mrbd_validation.report)."""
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
        " / ".join(map(str, EXCITATION_HZ)),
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
        str(PAPER["ptp_reduction_pct"]),
        vals,
        sts,
        f"optimized: battery modes {C['optimized']['bm_text']} lie in or above the "
        f"{EXCITATION_HZ[0]}-{EXCITATION_HZ[-1]} Hz "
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
        note = (
            f" (Table 4 prints {TABLE4_PAPER[(v, cfg)][1][1]} N: the paper contradicts itself)"
            if cfg == "mre_2A"
            else ""
        )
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
        f"~{PAPER['psd_rise_to_hz']}",
        vals,
        {rd: "differs" for rd in UNIT_READINGS},
        f"FMU spectra peak at the excitation frequency ({'/'.join(map(str, EXCITATION_HZ))} Hz); with "
        "paper_units "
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
            f"peaks at {TABLE5_PEAK_FREQUENCIES[0]}-{TABLE5_PEAK_FREQUENCIES[-1]} Hz are not at any "
            "excitation or mode of the model; signal "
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
            f"band max {mx[1]:.3g} @ {mx[0]:.1f} Hz (edge); at {fp} Hz "
            f"{interp_loglog(e['f'], e['road'], fp):.3g}"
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
        str(PAPER["shared_mode_hz"]),
        vals,
        {rd: status(PAPER["shared_mode_hz"], 12.19) for rd in UNIT_READINGS},
        "the model's rear wheel-hop mode (12.19 Hz, ζ 0.36) is common to all configs, as the "
        "paper says, but it is no peak of the battery's T_b",
    )
    return rows
