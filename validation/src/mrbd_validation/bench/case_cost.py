"""What one mrbd-sweep case costs, against the FMU's own work, and how the example
study scales on Dask (issue 15's targets; part (g) of the benchmark table).

The case: validation/studies/isolation_map.toml's settings (20 s at a 1 ms output
interval, its seven outputs and eight metrics) at MRE 2 A, 20 km/h, 2 m road.
Side by side, as medians of REPEATS runs of CPU time of the running thread:

- the FMU's CPU: inside the compiled stepping loop, i.e. the FMU's fmi2DoStep and
  fmi2GetReal (the seven outputs) at all 20 001 communication points, called from
  compiled code with nothing else in between;
- the case before (runner "fmpy": fmpy.simulate_fmu steps the FMU from Python);
- the case now (runner "compiled": mrbd.stepper), instance, start values, metrics
  and the row included. Target: at most TARGET_VS_FMU x the FMU's CPU.

The same for one case of validation/studies/iso_road_monte_carlo.toml (10 s at 60 km/h on an
ISO 8608 class C road, MRE 2 A; compiled runner only), with the cases per second of both
studies' cases run serially (1 / the case's CPU). Target: the same TARGET_VS_FMU.

Then the whole study (384 cases) on a LocalCluster of 1 and of 2 single-threaded
workers: cases per second from first submission to last result; target: 2
workers at least TARGET_SCALING x one worker's rate. Wall-clock rates need the
machine's cores: the load average is recorded with them.

Usage: python -m mrbd_validation.bench.case_cost [--out target/bench] [--fmu PATH] [--no-scaling]
Writes OUT/case_cost.json for mrbd_validation.bench.table.
"""

import argparse
import json
import os
import statistics
import tempfile
from pathlib import Path

from mrbd import paths

TARGET_VS_FMU = 1.5
TARGET_SCALING = 1.8
REPEATS = {"compiled": 9, "fmpy": 3}
CASE = {"speed_kmh": 20, "road.wavelength": 2.0, "mount": "mre", "current": 2.0}
ISO_CASE = {"road.iso.class": "C", "road.iso.seed": 1, "mount": "mre", "current": 2.0}


def study_file(name="isolation_map.toml") -> Path:
    return paths.require_checkout("the case-cost benchmark") / "validation" / "studies" / name


def case_costs(fmu, study, chosen=CASE, repeats=REPEATS):
    """{runner: {"case_cpu_s": median, "fmu_cpu_s": median or None, "runs": n}}, and the
    metrics of both runners (they must agree)."""
    import fmpy

    from mrbd.sweep.worker import simulate_case

    md = fmpy.read_model_description(str(fmu))
    case = next(c for c in study.cases(md) if all(c.params.get(k) == v for k, v in chosen.items()))
    settings = study.settings()
    out, metrics = {}, {}
    with tempfile.TemporaryDirectory(prefix="mrbd_case_cost_") as tmp:
        unzipdir = fmpy.extract(str(fmu), unzipdir=tmp)
        for runner, n in repeats.items():
            simulate_case(unzipdir, md, case.to_dict(), settings, runner=runner)  # warm-up
            rows = [simulate_case(unzipdir, md, case.to_dict(), settings, runner=runner) for _ in range(n)]
            bad = [r["error"] for r in rows if r["status"] != "ok"]
            if bad:
                raise RuntimeError(f"the {runner} runner failed: {bad[0]}")
            fmu_cpu = [r["run_fmu_cpu_s"] for r in rows if r["run_fmu_cpu_s"] is not None]
            out[runner] = {
                "case_cpu_s": statistics.median(r["run_cpu_s"] for r in rows),
                "fmu_cpu_s": statistics.median(fmu_cpu) if fmu_cpu else None,
                "runs": n,
            }
            metrics[runner] = {m: rows[0][m] for m in settings["metrics"]}
    return case, out, metrics


def scaling(fmu, study, out_dir, workers=(1, 2)):
    """{workers: summary} of the whole study on LocalClusters of 1 and 2 workers."""
    from mrbd.sweep.engine import run_study

    result = {}
    for n in workers:
        s = run_study(
            study,
            fmu,
            Path(out_dir) / f"sweep_{n}w",
            n_workers=n,
            overwrite=True,
            progress=False,
            log=lambda m: None,
        )
        if s.failed:
            raise RuntimeError(f"{s.failed} cases failed on {n} worker(s): {s.failures[:1]}")
        result[n] = {
            "cases": s.ok,
            "run_s": s.run_s,
            "cases_per_s": s.cases_per_s,
            "case_cpu_ms": 1e3 * s.case_cpu_s / s.ok,
            "fmu_share_of_cases": s.fmu_share_of_cases,
            "fmu_share_of_workers": s.fmu_share_of_workers,
            "cases_per_task": s.cases_per_task,
        }
    return result


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=paths.target_dir() / "bench")
    parser.add_argument("--fmu", type=Path, default=paths.default_fmu())
    parser.add_argument(
        "--no-scaling", action="store_true", help="only the case costs, not the 1- and 2-worker study runs"
    )
    args = parser.parse_args(argv)
    from mrbd.sweep import study as study_mod

    study = study_mod.load(study_file())
    load_start = os.getloadavg()
    case, costs, metrics = case_costs(args.fmu, study)
    fmu_cpu = costs["compiled"]["fmu_cpu_s"]
    ratio = costs["compiled"]["case_cpu_s"] / fmu_cpu
    print(
        f"case cost ({case.params}): FMU {fmu_cpu * 1e3:.2f} ms CPU, fmpy case "
        f"{costs['fmpy']['case_cpu_s'] * 1e3:.1f} ms, compiled case "
        f"{costs['compiled']['case_cpu_s'] * 1e3:.2f} ms = {ratio:.2f}x the FMU "
        f"(target <= {TARGET_VS_FMU}x)",
        flush=True,
    )
    iso_study = study_mod.load(study_file("iso_road_monte_carlo.toml"))
    iso_case, iso_costs, _ = case_costs(args.fmu, iso_study, ISO_CASE, {"compiled": REPEATS["compiled"]})
    iso = iso_costs["compiled"]
    iso["case"] = iso_case.params
    iso["compiled_over_fmu"] = iso["case_cpu_s"] / iso["fmu_cpu_s"]
    iso["cases_per_s"] = 1.0 / iso["case_cpu_s"]
    print(
        f"{iso_study.name} case ({iso_case.params}): FMU {iso['fmu_cpu_s'] * 1e3:.2f} ms CPU, case "
        f"{iso['case_cpu_s'] * 1e3:.2f} ms = {iso['compiled_over_fmu']:.2f}x the FMU, "
        f"{iso['cases_per_s']:.1f} cases/s serially (the sine study's: "
        f"{1.0 / costs['compiled']['case_cpu_s']:.1f})",
        flush=True,
    )
    result = {
        "iso_case": iso,
        "case": case.params,
        "settings": {k: v for k, v in study.settings().items()},
        "costs": costs,
        "compiled_over_fmu": ratio,
        "target_vs_fmu": TARGET_VS_FMU,
        "metrics_equal": metrics["compiled"] == metrics["fmpy"],
        "load_average_start": load_start,
    }
    if not args.no_scaling:
        sc = scaling(args.fmu, study, args.out)
        r = sc[2]["cases_per_s"] / sc[1]["cases_per_s"]
        print(
            f"{study.name}: {sc[1]['cases_per_s']:.1f} cases/s on 1 worker, "
            f"{sc[2]['cases_per_s']:.1f} on 2 = {r:.2f}x (target >= {TARGET_SCALING}x)",
            flush=True,
        )
        result.update({"scaling": sc, "scaling_ratio": r, "target_scaling": TARGET_SCALING})
    result["load_average_end"] = os.getloadavg()
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "case_cost.json").write_text(json.dumps(result, indent=1) + "\n")
    print(f"case cost: wrote {args.out / 'case_cost.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
