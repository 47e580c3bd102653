"""The numbers the validation report quotes, computed once from the results (never typed in):
`compute()` returns a Numbers object that every section of mrbd_validation.report.sections
reads. The paper's own numbers are not here: they are mrbd_validation.paper.data."""

from dataclasses import dataclass
from datetime import UTC, datetime

import numpy as np

from mrbd_validation.paper import comparison, data, runs


@dataclass(frozen=True)
class Numbers:
    """What the sections quote. `R` holds the results themselves (see report.main)."""

    # the run
    generated: str  # UTC time the report was composed
    commit: str
    fmu_name: str
    guid: str
    fmu_generated: str
    stop_time: float
    output_interval: float
    trans_src: str  # where the transmissibility came from (mrbd-linear or the reference only)
    # computed from the results
    table3: list  # paper.runs.table3()
    comparison: list  # paper.comparison.comparison_rows()
    context: dict  # paper.comparison.context(): battery modes, ranges
    derived: dict  # derived(): ratios, isolation bands, bounce peak, ...
    max_area: float  # worst Table 3 area error, %
    fmax_err: list  # Table 3 F_max errors, %
    fmin_err: list
    amp_err: list  # Table 3 offset-free amplitude errors, %
    t_rel: float  # worst mrbd-linear vs reference T_b(f), relative
    modes_worst_f: float
    modes_worst_z: float
    modes_missing: bool
    status_counts: dict  # {reading: {status: rows}}


def status_counts(rows, reading):
    c = {}
    for r in rows:
        s = r[f"status_{reading}"]
        c[s] = c.get(s, 0) + 1
    return c


def modes_rows(R):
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


def modes_agreement(R):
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


def compute(R, *, commit, fmu_name, md_info, stop_time, output_interval, linear_tool) -> Numbers:
    """The Numbers of results R (report.main); linear_tool: whether mrbd-linear ran."""
    t3 = R["table3"]
    rows = R["comparison"]
    wf, wz, missing = modes_agreement(R)
    return Numbers(
        generated=datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
        commit=commit,
        fmu_name=fmu_name,
        guid=md_info["guid"],
        fmu_generated=md_info["date"],
        stop_time=stop_time,
        output_interval=output_interval,
        trans_src="mrbd-linear (Rust)"
        if linear_tool
        else "the Python reference ONLY (mrbd-linear was not available)",
        table3=t3,
        comparison=rows,
        context=comparison.context(R),
        derived=derived(R),
        max_area=max(abs(r["area_err_pct"]) for r in t3),
        fmax_err=[r["F_max_err_pct"] for r in t3],
        fmin_err=[r["F_min_err_pct"] for r in t3],
        amp_err=[
            100 * ((r["F_max"] - r["F_min"]) / (r["paper"]["F_max"] - r["paper"]["F_min"]) - 1) for r in t3
        ],
        t_rel=max(e["max_rel_diff"] for rd in data.UNIT_READINGS for e in R[rd]["trans"].values()),
        modes_worst_f=wf,
        modes_worst_z=wz,
        modes_missing=missing,
        status_counts={rd: status_counts(rows, rd) for rd in data.UNIT_READINGS},
    )
