"""The validation report's section on the example parameter study.

mrbd_validation.report calls add(doc, out_dir);
it adds nothing unless the results of validation/studies/isolation_map.toml
exist (validation/output/sweeps/isolation_map/results/, written by
`.venv/bin/mrbd-sweep validation/studies/isolation_map.toml`).
Every number in the text is computed from those results. Two of the study's
figures go into the report (REPORT_FIGURES); all of them are in the sweep's plots/.
"""

import json
import math
from pathlib import Path

from mrbd import paths
from mrbd.sweep.cli import DEFAULT_FMU, DEFAULT_OUT_ROOT, validity_line

STUDY_FILE = (paths.checkout() or Path.cwd()) / "validation" / "studies" / "isolation_map.toml"
#: The study's figures that go into the report (all of them are in the sweep's plots/).
REPORT_FIGURES = ("isolation_rms_a_speed_wavelength.png", "isolation_vs_frequency.png")
#: A case counts as isolating / amplifying when it is this many dB below / above bolted.
THRESHOLD_DB = 1.0


def isolation_table(study, table) -> list[dict]:
    """Per current: rms_a of the MRE pack relative to the bolted pack on the
    same road (dB), summarised over the excitation frequency f_road_hz.

    Returns dicts: current, n, f_iso_hz (lowest f from which on every case is
    at least THRESHOLD_DB below bolted), amp_db / amp_f (largest amplification
    and its frequency), amp_band (lowest and highest f of the cases more than
    THRESHOLD_DB above bolted), iso_db / iso_f (deepest isolation)."""
    rows = table.select([c for c in table.column_names if not c.startswith("ts:")]).to_pylist()
    ok = [r for r in rows if r["status"] == "ok"]
    match = list(study.grid)
    ref = {tuple(r[k] for k in match): r["rms_a"] for r in ok if r["variant"] == "bolted"}
    by_current = {}
    for r in ok:
        if r["variant"] == "bolted":
            continue
        b = ref.get(tuple(r[k] for k in match))
        if b:
            by_current.setdefault(r["current"], []).append((r["f_road_hz"], 20 * math.log10(r["rms_a"] / b)))
    out = []
    for cur in sorted(by_current):
        pts = sorted(by_current[cur])
        f_iso = None
        for f, db in reversed(pts):
            if db > -THRESHOLD_DB:
                break
            f_iso = f
        amp = max(pts, key=lambda p: p[1])
        iso = min(pts, key=lambda p: p[1])
        above = [f for f, db in pts if db > THRESHOLD_DB]
        out.append(
            {
                "current": cur,
                "n": len(pts),
                "f_iso_hz": f_iso,
                "amp_db": amp[1],
                "amp_f": amp[0],
                "iso_db": iso[1],
                "iso_f": iso[0],
                "amp_band": (min(above), max(above)) if above else None,
                "f_same_hz": _alike_below(pts),
            }
        )
    return out


def _alike_below(pts):
    """Highest f up to which every case is within THRESHOLD_DB of bolted."""
    f_same = None
    for f, db in pts:
        if abs(db) > THRESHOLD_DB:
            break
        f_same = f
    return f_same


def add(doc, out_dir, results_dir=None) -> bool:
    """Add the section to `doc` (report.Doc) and its figures to out_dir.
    Returns False (and adds nothing) when there are no results."""
    results_dir = Path(results_dir or DEFAULT_OUT_ROOT / "isolation_map")
    if not any((results_dir / "results").glob("part-*.parquet")):
        return False
    try:
        import fmpy

        from mrbd.sweep import study as study_mod
        from mrbd.sweep.plots import make_plots
        from mrbd.sweep.store import load_results
    except ImportError as e:  # pyarrow or the like missing: no section
        print(f"  sweep section skipped: {e}")
        return False
    study = study_mod.load(STUDY_FILE)
    md = fmpy.read_model_description(str(DEFAULT_FMU))
    cases = study.cases(md)
    amplitude = float(
        study.fixed.get(
            "road.amplitude", next(v.start for v in md.modelVariables if v.name == "road.amplitude")
        )
    )
    freqs = [c.derived["f_road_hz"] for c in cases]
    table = load_results(results_dir, cases, warn=lambda m: print(f"  warning: {m}"))
    if table is None or table.num_rows == 0:
        return False
    summary = {}
    if (results_dir / "summary.json").is_file():
        summary = json.loads((results_dir / "summary.json").read_text(encoding="utf-8"))
    status = table.column("status").to_pylist()
    n_ok = status.count("ok")
    shas = set(table.column("fmu_sha256").to_pylist())
    from mrbd.sweep.worker import sha256_bytes

    same_fmu = shas == {sha256_bytes(Path(DEFAULT_FMU).read_bytes())}

    doc.h(2, "Parameter study: isolation map of the MRE mounts (mrbd-sweep)")
    g = study.grid
    doc.p(
        f"`validation/studies/isolation_map.toml`, run with `validation/mrbd_sweep.py` on "
        f"Dask: speed {', '.join(f'{v:g}' for v in g['speed_kmh'])} km/h × road wavelength "
        f"{', '.join(f'{v:g}' for v in g['road.wavelength'])} m × (bolted, MRE at "
        f"{', '.join(f'{v:g}' for v in study.variants[1]['grid']['current'])} A), "
        f"{len(cases)} cases; {table.num_rows} have results ({n_ok} ok). Each case runs "
        f"{study.stop_time:g} s of the sine road ({amplitude * 1e3:g} mm amplitude); the "
        f"metrics are taken over {study.metrics_from:g}-{study.stop_time:g} s, after the "
        "start-up transient. The excitation frequency is speed / wavelength "
        f"({min(freqs):.2g}-{max(freqs):.3g} Hz here). The colour is "
        "20 log10 of the MRE pack's RMS battery acceleration over the bolted pack's on the "
        "same road: negative means the MRE mounts isolate."
        + (
            f" Last run: {summary.get('submitted')} cases on {summary.get('workers')} "
            f"worker(s) ({summary.get('mode')}), {summary.get('run_s', 0):.1f} s, "
            f"{summary.get('cases_per_s', 0):.2f} cases/s."
            if summary
            else ""
        )
        + (
            ""
            if same_fmu
            else " **These results were computed with another build of the "
            "FMU than the one this report describes;** re-run the study to refresh them."
        )
    )
    ok_rows = [
        r
        for r in table.select([c for c in table.column_names if not c.startswith("ts:")]).to_pylist()
        if r["status"] == "ok"
    ]
    doc.p(
        "The FMU's validity monitors (the model pages' \"Where the model stops being valid\"): "
        + validity_line(ok_rows)
        + "."
    )
    rows = isolation_table(study, table)
    doc.table(
        [
            "current [A]",
            "cases",
            f"isolates (≥ {THRESHOLD_DB:g} dB) at every f ≥",
            f"amplifies (> {THRESHOLD_DB:g} dB) between",
            "largest amplification",
            "deepest isolation",
        ],
        [
            [
                f"{r['current']:g}",
                r["n"],
                f"{r['f_iso_hz']:.1f} Hz" if r["f_iso_hz"] is not None else "never",
                f"{r['amp_band'][0]:.1f}-{r['amp_band'][1]:.1f} Hz" if r["amp_band"] else "never",
                f"{r['amp_db']:+.1f} dB at {r['amp_f']:.1f} Hz",
                f"{r['iso_db']:+.1f} dB at {r['iso_f']:.1f} Hz",
            ]
            for r in rows
        ],
    )
    if rows:
        f_iso = [r["f_iso_hz"] for r in rows if r["f_iso_hz"] is not None]
        amp = max(r["amp_db"] for r in rows)
        same = [r["f_same_hz"] for r in rows if r["f_same_hz"] is not None]
        bands = [r["amp_band"] for r in rows if r["amp_band"]]
        doc.p(
            "With the physical units of the default parameter set the MRE mounts do **not** "
            "beat the bolted pack at low excitation frequency: "
            + (
                f"up to {min(same):.2g} Hz both packs move alike (within {THRESHOLD_DB:g} dB; "
                "the pack follows the chassis), and "
                if same
                else ""
            )
            + (
                f"between {min(b[0] for b in bands):.1f} and {max(b[1] for b in bands):.1f} Hz "
                f"the MRE mounts amplify the battery's acceleration, by up to {amp:+.1f} dB. "
                if bands
                else ""
            )
            + "They isolate only above "
            + (
                f"{min(f_iso):.1f}-{max(f_iso):.1f} Hz, depending on the current"
                if f_iso
                else "no frequency in this grid"
            )
            + "."
        )
    chosen = [p for p in study.plots if p.get("file") in REPORT_FIGURES] or study.plots
    study.plots = chosen
    figs = make_plots(study, table, out_dir, prefix="sweep_", warn=lambda m: print(f"  warning: {m}"))
    for path, spec in figs:
        caption = "mrbd-sweep, isolation_map: " + (
            spec.get("title") or f"{spec['kind']} of {spec.get('metric') or spec.get('y')}"
        )
        # No brackets in a Markdown image's alt text: "[dB]" becomes "(dB)".
        doc.img(Path(path).name, caption.replace("[", "(").replace("]", ")") + ".")
    return True
