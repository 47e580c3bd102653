"""mrbd-sweep: run a parameter study over the MRBDHalfCar FMU on Dask.

    mrbd-sweep STUDY.toml [options]        (or: python -m mrbd.sweep ...)

By default the cases run on a new Dask LocalCluster with one single-threaded
worker process per core; --scheduler tcp://host:8786 (or --scheduler-file)
runs them on an existing cluster instead, --serial in this process without
Dask. Results: <out>/results/part-*.parquet (one row per case), figures in
<out>/plots/, a run summary in <out>/summary.json.
"""

import argparse
import sys
from pathlib import Path

from mrbd import paths

from . import study as study_mod
from .engine import SweepError, run_study
from .metrics import VALIDITY, left_valid_range
from .plots import make_plots
from .store import load_results
from .worker import RUNNERS

DEFAULT_FMU = paths.default_fmu()
DEFAULT_OUT_ROOT = paths.output_dir("sweeps")


def parse_args(argv=None):
    p = argparse.ArgumentParser(
        prog="mrbd-sweep",
        description="Run a parameter study over the MRBDHalfCar FMU on Dask.",
        epilog="Study file format: the docstring of mrbd.sweep.study; examples: validation/studies/.",
    )
    p.add_argument("study", type=Path, help="study file (TOML)")
    p.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help=f"the .fmu (default {DEFAULT_FMU})")
    p.add_argument(
        "--out", type=Path, default=None, help=f"output folder (default {DEFAULT_OUT_ROOT}/<study name>)"
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--scheduler", metavar="ADDRESS", help="address of an existing Dask scheduler, e.g. tcp://host:8786"
    )
    where.add_argument(
        "--scheduler-file",
        type=Path,
        metavar="FILE",
        help="scheduler file of an existing Dask cluster (dask scheduler "
        "--scheduler-file, dask-jobqueue, dask-mpi)",
    )
    where.add_argument(
        "--serial",
        action="store_true",
        help="run the cases one after the other in this process, without Dask",
    )
    p.add_argument(
        "--workers", type=int, default=None, help="LocalCluster worker processes (default: one per core)"
    )
    p.add_argument(
        "--threads-per-worker", type=int, default=1, help="threads per LocalCluster worker (default 1)"
    )
    state = p.add_mutually_exclusive_group()
    state.add_argument(
        "--resume",
        action="store_true",
        help="keep the results in the output folder and run only missing cases",
    )
    state.add_argument(
        "--overwrite", action="store_true", help="delete the results in the output folder first"
    )
    p.add_argument("--retry-failed", action="store_true", help="with --resume: run failed cases again too")
    p.add_argument(
        "--allow-other-fmu",
        action="store_true",
        help="with --resume: accept rows computed with another build of the FMU",
    )
    p.add_argument(
        "--max-cases",
        type=int,
        default=None,
        metavar="N",
        help="stop after N cases (complete the set later with --resume)",
    )
    p.add_argument(
        "--batch-size",
        type=int,
        default=64,
        help="cases per Parquet part file (default 64; a part is also written every 30 s)",
    )
    p.add_argument(
        "--max-in-flight",
        type=int,
        default=None,
        help="tasks submitted to Dask at a time (default max(4 x threads, 64))",
    )
    p.add_argument(
        "--cases-per-task",
        type=int,
        default=None,
        metavar="N",
        help="cases in one Dask task (default: up to 8, at least 16 tasks per thread)",
    )
    p.add_argument(
        "--runner",
        choices=RUNNERS,
        default="compiled",
        help="how a case steps the FMU: 'compiled' (the compiled loop around the "
        "FMU's fmi2DoStep/fmi2GetReal, default) or 'fmpy' (fmpy.simulate_fmu "
        "from Python: the same results, ~10x the CPU)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--no-plots", action="store_true", help="do not draw the study's figures")
    p.add_argument(
        "--plots-only",
        action="store_true",
        help="only redraw the figures from the results already in the output folder",
    )
    p.add_argument("--dry-run", action="store_true", help="list the cases and their ids, run nothing")
    args = p.parse_args(argv)
    if args.retry_failed and not args.resume:
        p.error("--retry-failed needs --resume")
    if args.workers is not None and args.workers < 1:
        p.error("--workers must be >= 1")
    if args.cases_per_task is not None and args.cases_per_task < 1:
        p.error("--cases-per-task must be >= 1")
    return args


def timing_line(s) -> str:
    """Where the time of a run went: the cases' CPU and the FMU's part of it."""
    n = s.ok + s.failed
    line = (
        f"time: {s.case_cpu_s / n * 1e3:.1f} ms CPU per case ({s.runner} runner, "
        f"{s.cases_per_task} case(s) per task)"
    )
    if s.fmu_cpu_s:
        line += (
            f"; the FMU's share: {100 * s.fmu_share_of_cases:.0f} % of the cases' CPU "
            f"({s.fmu_cpu_s / n * 1e3:.1f} ms per case in its stepping loop), "
            f"{100 * s.fmu_share_of_workers:.0f} % of the {s.threads} worker thread(s)' "
            f"time ({s.run_s:.1f} s each, Dask and waiting included)"
        )
    return line


def _print_table_summary(table, study, out=print):
    rows = table.select([c for c in table.column_names if not c.startswith("ts:")]).to_pylist()
    ok = [r for r in rows if r["status"] == "ok"]
    out(f"rows: {len(rows)} ({len(ok)} ok, {len(rows) - len(ok)} failed)")
    for m in study.metrics:
        vals = [r[m] for r in ok if r.get(m) is not None]
        if vals:
            out(f"  {m:<16} min {min(vals):.4g}  max {max(vals):.4g}")
    out(validity_line(ok))


def validity_line(ok_rows) -> str:
    """How many of the successful cases left the model's valid range, by monitor."""
    left = [r for r in ok_rows if left_valid_range(r)]
    by = ", ".join(
        f"{name.split('.', 1)[1]} {sum((r.get(name) or 0) > 0 for r in ok_rows)}" for name in VALIDITY
    )
    return f"valid range: {len(left)} of {len(ok_rows)} ok cases left it (cases per monitor: {by})"


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        study = study_mod.load(args.study)
    except (OSError, study_mod.StudyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out_dir = (args.out or DEFAULT_OUT_ROOT / study.name).resolve()

    if args.dry_run:
        import fmpy

        cases = study.cases(fmpy.read_model_description(str(args.fmu)))
        for c in cases:
            print(c.case_id, c.variant, c.params)
        print(f"{len(cases)} cases", file=sys.stderr)
        return 0

    code = 0
    if not args.plots_only:
        try:
            s = run_study(
                study,
                args.fmu,
                out_dir,
                scheduler=args.scheduler,
                scheduler_file=args.scheduler_file,
                n_workers=args.workers,
                threads_per_worker=args.threads_per_worker,
                serial=args.serial,
                resume=args.resume,
                overwrite=args.overwrite,
                max_cases=args.max_cases,
                batch_size=args.batch_size,
                max_in_flight=args.max_in_flight,
                retry_failed=args.retry_failed,
                allow_other_fmu=args.allow_other_fmu,
                progress=not args.no_progress,
                runner=args.runner,
                cases_per_task=args.cases_per_task,
            )
        except (SweepError, study_mod.StudyError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 2
        print(
            f"ran {s.ok + s.failed} of {s.submitted} submitted cases ({s.ok} ok, {s.failed} "
            f"failed) on {s.workers} worker(s) / {s.threads} thread(s), mode {s.mode}: "
            f"{s.run_s:.2f} s, {s.cases_per_s:.2f} cases/s (cluster ready in "
            f"{s.cluster_start_s:.1f} s); {s.already_done} were already done"
        )
        if s.ok + s.failed:
            print(timing_line(s))
        for cid, params, err in s.failures:
            print(f"  failed {cid} {params}: {err}")
        if s.interrupted:
            code = 130
        remaining = s.total_cases - s.already_done - s.ok - s.failed
        if remaining > 0:
            print(f"{remaining} cases are still missing: run again with --resume")

    import fmpy

    cases = study.cases(fmpy.read_model_description(str(args.fmu)))
    table = load_results(out_dir, cases)
    if table is None or table.num_rows == 0:
        print(f"no results in {out_dir}")
        return code or (1 if args.plots_only else 0)
    _print_table_summary(table, study)
    print(f"results: {out_dir / 'results'} ({table.num_rows} of {len(cases)} cases)")
    if not args.no_plots:
        for path, _spec in make_plots(study, table, out_dir / "plots"):
            print(f"figure:  {path}")
    return code


if __name__ == "__main__":
    sys.exit(main())
