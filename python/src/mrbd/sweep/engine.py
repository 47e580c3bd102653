"""Running a study: serially in this process, or on Dask (dask.distributed).

With Dask, cases go to the workers in tasks of a few cases each
(sweep.worker.run_cases_task; a case takes ~20-40 ms of CPU, a Dask task a few
ms of scheduling, so one case per task would spend a tenth of the time on
Dask); a task whose worker died is split up and its cases run again one per
task, so a case that crashes its worker fails alone. The .fmu goes
to the workers once, inside a worker plugin (sweep.worker.FmuPlugin). The code
is not shipped: every worker must have this package installed (its wheel and
the wheel's dependencies; no checkout, no .fmu), in the client's version, which
check_workers() verifies before anything is submitted. Results are collected with
as_completed (at most `max_in_flight` tasks submitted at a time, so a sweep of
a million cases does not flood the scheduler), shown with a tqdm progress bar
and written incrementally as Parquet parts by a BatchWriter.
"""

import collections
import json
import os
import sys
import tempfile
import time
import uuid
from dataclasses import asdict, dataclass, field
from pathlib import Path

import mrbd
from mrbd import stepper

from .store import BatchWriter, ResultStore, schema_for
from .worker import RUNNERS, FmuPlugin, failed_row, plugin_name, run_cases_task, sha256_bytes, simulate_case

#: Dask settings for the workers of our LocalCluster. Every wake-up of a worker's
#: event-loop thread takes the GIL from the task thread: with Dask's defaults a
#: case (then 0.1-0.3 s of Python stepping through ctypes) ran ~15-30 % slower on
#: a worker than in a plain process.
#: Off here: the statistical profiler (10 ms samples; only the dashboard shows
#: it, and there is none) and the nanny's MALLOC_TRIM_THRESHOLD_=65536 (eager
#: return of memory to the OS, ~10 % on its own); slower: the event-loop tick
#: check (20 ms -> 1 s), the memory monitor (100 ms -> 1 s; a case needs a few
#: MB) and the system monitor (0.5 -> 5 s). Workers of an existing cluster
#: keep their own configuration (see the README).
LOCAL_WORKER_CONFIG = {
    "distributed.worker.profile.enabled": False,
    "distributed.nanny.pre-spawn-environ": {
        "OMP_NUM_THREADS": 1,
        "MKL_NUM_THREADS": 1,
        "OPENBLAS_NUM_THREADS": 1,
    },
    "distributed.admin.tick.interval": "1s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
}


class SweepError(RuntimeError):
    """A sweep that cannot start (the message says why)."""


@dataclass
class SweepSummary:
    study: str
    out_dir: str
    mode: str  # "serial", "local", "scheduler"
    workers: int
    threads: int
    total_cases: int  # cases in the study
    already_done: int  # skipped because a row existed (--resume)
    submitted: int  # cases run in this call
    ok: int = 0
    failed: int = 0
    interrupted: bool = False
    cluster_start_s: float = 0.0
    run_s: float = 0.0  # first submission to last result
    cases_per_s: float = 0.0
    runner: str = "compiled"  # how a case runs (sweep.worker.RUNNERS)
    cases_per_task: int = 1
    case_cpu_s: float = 0.0  # CPU of the finished cases (their task threads), summed
    fmu_cpu_s: float = 0.0  # of that, inside the FMU's stepping loop (compiled runner)
    fmu_share_of_cases: float = 0.0  # fmu_cpu_s / case_cpu_s
    fmu_share_of_workers: float = 0.0  # fmu_cpu_s / (run_s x threads): Dask and idle time included
    parts: list = field(default_factory=list)
    failures: list = field(default_factory=list)  # (case_id, params, error), first 20

    def to_json(self) -> str:
        return json.dumps(asdict(self), indent=2, default=str)


def _installed_version():
    """Runs on a worker: this package's version there (ImportError if it has none)."""
    import mrbd as installed

    return installed.__version__


def check_workers(client):
    """SweepError unless every worker of `client` has this package in our version."""
    try:
        versions = client.run(_installed_version, on_error="return")
    except Exception as e:  # noqa: BLE001 - the workers could not be asked at all
        raise SweepError(f"cannot ask the Dask workers for their mrbd version: {e}") from None
    wrong = {w: v for w, v in versions.items() if v != mrbd.__version__}
    if wrong:
        found = "; ".join(
            f"{w}: " + (f"mrbd {v}" if isinstance(v, str) else f"no mrbd ({type(v).__name__}: {v})")
            for w, v in sorted(wrong.items())
        )
        raise SweepError(
            f"{len(wrong)} of {len(versions)} Dask workers lack mrbd "
            f"{mrbd.__version__} ({found}); install this package's wheel on every "
            "worker host (pip install mrbd-<version>-<tags>.whl, see the README)"
        )


def _default_workers() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def _bar(total, enabled, desc):
    from tqdm import tqdm

    return tqdm(
        total=total,
        unit="case",
        desc=desc,
        disable=not enabled,
        file=sys.stderr,
        dynamic_ncols=True,
        smoothing=0.1,
    )


def run_study(
    study,
    fmu_path,
    out_dir,
    *,
    client=None,
    scheduler=None,
    scheduler_file=None,
    n_workers=None,
    threads_per_worker=1,
    serial=False,
    resume=False,
    overwrite=False,
    max_cases=None,
    batch_size=64,
    max_in_flight=None,
    retry_failed=False,
    allow_other_fmu=False,
    progress=True,
    on_result=None,
    log=None,
    runner="compiled",
    cases_per_task=None,
) -> SweepSummary:
    """Run the cases of `study` that have no row yet and write their rows.

    Where the cases run: serial=True in this process; client=<Client> on
    that client's cluster; scheduler="tcp://host:8786" or scheduler_file on an
    existing cluster; otherwise on a new LocalCluster with n_workers worker
    processes (default: one per core) of threads_per_worker threads.

    resume: keep the rows already in out_dir and run only the missing cases
    (without it, existing results are an error unless overwrite=True, which
    deletes them). retry_failed: with resume, also re-run failed cases.
    max_cases: run at most this many of the missing cases, then stop (an
    interruption on purpose; --resume completes the set). on_result(row, k):
    called after each finished case (k = how many so far), e.g. by tests.
    runner: how a case runs, "compiled" or "fmpy" (sweep.worker.RUNNERS; the
    same rows). cases_per_task: cases in one Dask task (default: up to 8, fewer
    when there are few cases per thread).
    """
    import fmpy

    log = log or (lambda m: print(m, file=sys.stderr, flush=True))
    if runner not in RUNNERS:
        raise SweepError(f"runner {runner!r}: give one of {', '.join(RUNNERS)}")
    if cases_per_task is not None and cases_per_task < 1:
        raise SweepError(f"cases_per_task must be >= 1, not {cases_per_task}")
    fmu_path = Path(fmu_path).resolve()
    if not fmu_path.is_file():
        raise SweepError(f"FMU not found: {fmu_path} (build it with bash validation/build_fmu.sh)")
    fmu_bytes = fmu_path.read_bytes()
    fmu_sha = sha256_bytes(fmu_bytes)
    md = fmpy.read_model_description(str(fmu_path))
    cases = study.cases(md)
    schema = schema_for(study, cases)
    out_dir = Path(out_dir).resolve()
    store = ResultStore(out_dir)

    existing = store.latest(warn=log)
    clear_first = False
    if existing is not None and existing.num_rows:
        if overwrite:
            # Deleted only when the first new part is written, so a sweep that
            # cannot start (e.g. no scheduler) loses nothing.
            clear_first = True
            existing = None
        elif not resume:
            raise SweepError(
                f"{store.dir} already holds results; pass --resume to complete "
                "them or --overwrite to start again"
            )
    done = {}
    if existing is not None:
        for cid, status, sha in zip(
            existing.column("case_id").to_pylist(),
            existing.column("status").to_pylist(),
            existing.column("fmu_sha256").to_pylist(),
        ):
            done[cid] = (status, sha)
    ids = {c.case_id for c in cases}
    other_fmu = sum(1 for cid, (_, sha) in done.items() if cid in ids and sha != fmu_sha)
    if other_fmu and not allow_other_fmu:
        raise SweepError(
            f"{other_fmu} finished cases in {store.dir} were computed with another "
            "build of the FMU; use a new --out, --overwrite, or --allow-other-fmu"
        )
    stale = sum(1 for cid in done if cid not in ids)
    if stale:
        log(
            f"note: {stale} rows in {store.dir} belong to no case of this study "
            "(an earlier version of it?); they are kept but not used"
        )

    def finished(c):
        st = done.get(c.case_id)
        return st is not None and not (retry_failed and st[0] == "failed")

    pending = [c for c in cases if not finished(c)]
    already = len(cases) - len(pending)
    if max_cases is not None:
        pending = pending[: max(0, int(max_cases))]

    out_dir.mkdir(parents=True, exist_ok=True)
    if study.text:
        (out_dir / "study.toml").write_text(study.text, encoding="utf-8")
    writer = BatchWriter(
        store,
        schema,
        batch_size=batch_size,
        extra={"fmu_sha256": fmu_sha},
        before_first_write=store.clear if clear_first else None,
    )
    settings = study.settings()
    summary = SweepSummary(
        study=study.name,
        out_dir=str(out_dir),
        mode="serial",
        workers=1,
        threads=1,
        total_cases=len(cases),
        already_done=already,
        submitted=len(pending),
        runner=runner,
    )
    log(
        f"study {study.name}: {len(cases)} cases, {already} already done, "
        f"{len(pending)} to run; results in {store.dir}"
    )

    def record(row):
        summary.case_cpu_s += row.get("run_cpu_s") or 0.0
        summary.fmu_cpu_s += row.get("run_fmu_cpu_s") or 0.0
        writer.add(row)
        if row["status"] == "ok":
            summary.ok += 1
        else:
            summary.failed += 1
            if len(summary.failures) < 20:
                summary.failures.append(
                    (
                        row["case_id"],
                        {k: row.get(k) for k in study.parameter_names() if row.get(k) is not None},
                        row["error"],
                    )
                )
        if on_result is not None:
            on_result(row, summary.ok + summary.failed)

    try:
        if not pending:
            pass
        elif serial:
            _run_serial(pending, settings, fmu_path, md, record, summary, progress)
        else:
            _run_dask(
                pending,
                settings,
                fmu_bytes,
                fmu_sha,
                record,
                summary,
                progress,
                client=client,
                scheduler=scheduler,
                scheduler_file=scheduler_file,
                n_workers=n_workers,
                threads_per_worker=threads_per_worker,
                max_in_flight=max_in_flight,
                log=log,
                cases_per_task=cases_per_task,
            )
    except KeyboardInterrupt:
        summary.interrupted = True
        log("interrupted: the finished cases are saved; run again with --resume to complete")
    finally:
        writer.flush()
        summary.parts = [p.name for p in writer.parts]
        summary.cases_per_s = (summary.ok + summary.failed) / summary.run_s if summary.run_s else 0.0
        if summary.case_cpu_s:
            summary.fmu_share_of_cases = summary.fmu_cpu_s / summary.case_cpu_s
        if summary.run_s:
            summary.fmu_share_of_workers = summary.fmu_cpu_s / (summary.run_s * summary.threads)
        (out_dir / "summary.json").write_text(summary.to_json(), encoding="utf-8")
    return summary


def _run_serial(pending, settings, fmu_path, md, record, summary, progress):
    import fmpy

    with tempfile.TemporaryDirectory(prefix="mrbd_sweep_") as tmp:
        unzipdir = fmpy.extract(str(fmu_path), unzipdir=tmp)
        bar = _bar(len(pending), progress, "serial")
        t0 = time.perf_counter()
        try:
            for c in pending:
                record(simulate_case(unzipdir, md, c.to_dict(), settings, runner=summary.runner))
                summary.run_s = time.perf_counter() - t0
                bar.update(1)
        finally:
            bar.close()
            stepper.forget(unzipdir)


def default_cases_per_task(n_cases: int, threads: int) -> int:
    """Up to 8 cases per task (~0.2-0.3 s of work), but at least 16 tasks per
    thread, so the last tasks do not leave threads idle for long."""
    return max(1, min(8, n_cases // (16 * max(1, threads))))


def _run_dask(
    pending,
    settings,
    fmu_bytes,
    fmu_sha,
    record,
    summary,
    progress,
    *,
    client,
    scheduler,
    scheduler_file,
    n_workers,
    threads_per_worker,
    max_in_flight,
    log,
    cases_per_task=None,
):
    import dask
    from distributed import Client, LocalCluster, as_completed

    cluster = None
    own_client = client is None
    t_start = time.perf_counter()
    try:
        if client is not None:
            summary.mode = "client"
        elif scheduler or scheduler_file:
            summary.mode = "scheduler"
            where = scheduler or f"the scheduler file {scheduler_file}"
            try:
                client = Client(
                    address=scheduler,
                    scheduler_file=str(scheduler_file) if scheduler_file else None,
                    timeout="30s",
                )
            except (OSError, TimeoutError) as e:
                raise SweepError(f"cannot reach the Dask scheduler at {where}: {e}") from None
            try:
                client.wait_for_workers(1, timeout=120)
            except TimeoutError:
                raise SweepError(
                    f"the Dask scheduler at {where} has no workers (none joined within 120 s)"
                ) from None
        else:
            summary.mode = "local"
            n = n_workers or _default_workers()
            with dask.config.set(LOCAL_WORKER_CONFIG):
                cluster = LocalCluster(
                    n_workers=n, threads_per_worker=threads_per_worker, processes=True, dashboard_address=None
                )
            client = Client(cluster)
        if summary.mode in ("scheduler", "client"):
            check_workers(client)
        client.register_plugin(FmuPlugin(fmu_bytes))
        info = client.scheduler_info()["workers"]
        summary.workers = len(info)
        summary.threads = sum(w["nthreads"] for w in info.values())
        summary.cluster_start_s = time.perf_counter() - t_start
        log(
            f"dask: {summary.mode} cluster at {client.scheduler.address}, {summary.workers} "
            f"workers, {summary.threads} threads (ready in {summary.cluster_start_s:.1f} s)"
        )

        pname = plugin_name(fmu_sha)
        window = max_in_flight or max(4 * summary.threads, 64)
        k = cases_per_task or default_cases_per_task(len(pending), summary.threads)
        summary.cases_per_task = k
        batches = collections.deque(
            [c.to_dict() for c in pending[i : i + k]] for i in range(0, len(pending), k)
        )
        meta = {}
        ac = as_completed()

        def submit_next():
            if not batches:
                return
            cds = batches.popleft()
            f = client.submit(
                run_cases_task,
                cds,
                settings,
                pname,
                summary.runner,
                key=f"mrbd-cases-{cds[0]['case_id']}-{len(cds)}-{uuid.uuid4().hex[:8]}",
                pure=False,
                retries=0,
            )
            meta[f.key] = (cds, f)
            ac.add(f)

        bar = _bar(len(pending), progress, f"dask {summary.workers}w")
        t0 = time.perf_counter()
        try:
            for _ in range(min(window, len(batches))):
                submit_next()
            for fut in ac:
                cds, _ = meta.pop(fut.key)
                try:
                    rows = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: record, go on
                    if len(cds) > 1:
                        # Run them again one per task: only a case that kills its worker fails.
                        batches.extendleft([cd] for cd in reversed(cds))
                        rows = []
                    else:
                        rows = [failed_row(cds[0], settings, f"{type(exc).__name__}: {exc}")]
                fut.release()
                for row in rows:
                    record(row)
                summary.run_s = time.perf_counter() - t0
                bar.update(len(rows))
                submit_next()
        finally:
            bar.close()
            if meta:  # interrupted: do not leave tasks running on a shared cluster
                client.cancel([f for _, f in meta.values()])
                meta.clear()
    finally:
        if own_client and client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
