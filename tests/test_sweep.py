"""mrbd-sweep (mrbd.sweep): parameter studies over the packaged FMU on Dask.

One 2-worker LocalCluster (processes, 1 thread each) is shared by the tests of
this module. Short runs (2 s of simulated time) keep the whole module well under
a minute on 2 cores.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")
pytest.importorskip("pyarrow")

from mrbd.sweep import cli  # noqa: E402
from mrbd.sweep import study as study_mod
from mrbd.sweep.engine import SweepError, run_study  # noqa: E402
from mrbd.sweep.store import PROVENANCE_COLUMNS, ResultStore, load_results  # noqa: E402
from support.studies import STUDY_24, write_study  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

STUDY_BAD_CURRENT = """
[study]
name = "bad_current"
stop_time = 1.0

[fixed]
speed_kmh = 30

[[variant]]
name = "bolted"
mount = "bolted"

[[variant]]
name = "mre"
mount = "mre"
current = [0.5, 5.0, 1.0]
"""


@pytest.fixture(scope="module")
def client():
    from distributed import Client, LocalCluster

    with (
        LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        Client(cluster) as c,
    ):
        yield c


def _bits(column):
    """A column as comparable values, floats by their bit patterns."""
    import pyarrow as pa

    col = column.combine_chunks()
    if pa.types.is_list(col.type):
        flat = col.flatten().to_numpy(zero_copy_only=False).astype(float)
        return (col.offsets.to_pylist(), flat.view(np.uint64).tolist(), col.is_null().to_pylist())
    if pa.types.is_floating(col.type):
        vals = col.to_numpy(zero_copy_only=False).astype(float)
        return (vals.view(np.uint64).tolist(), col.is_null().to_pylist())
    return col.to_pylist()


def test_study_expansion_and_stable_ids(model_description):
    s = study_mod.from_dict(
        {"study": {"name": "a", "stop_time": 1.0}, "grid": {"speed_kmh": [36.0], "current": [1, 2]}}
    )
    t = study_mod.from_dict(
        {"study": {"name": "b", "stop_time": 1.0}, "grid": {"speed": [10.0], "current": [1.0, 2.0]}}
    )
    a, b = s.cases(model_description), t.cases(model_description)
    # Same FMU start values and settings -> same id, whatever the study calls them.
    assert [c.case_id for c in a] == [c.case_id for c in b]
    assert a[0].start_values == {"current": 1.0, "speed": 10.0}
    mc = {
        "study": {"name": "mc", "stop_time": 1.0},
        "monte_carlo": {
            "samples": 5,
            "seed": 7,
            "parameters": {"current": {"uniform": [0, 2]}, "mre.nPad": {"choice": [1, 2, 3]}},
        },
    }
    ids1 = [c.case_id for c in study_mod.from_dict(mc).cases(model_description)]
    ids2 = [c.case_id for c in study_mod.from_dict(mc).cases(model_description)]
    assert ids1 == ids2 and len(set(ids1)) == 5
    with pytest.raises(study_mod.StudyError, match="unknown parameter"):
        study_mod.from_dict({"study": {"name": "x"}, "grid": {"nope": [1]}}).cases(model_description)


def test_dask_sweep_equals_serial_bit_for_bit(tmp_path, client, fmu_path):
    study = study_mod.load(write_study(tmp_path, STUDY_24))
    s_serial = run_study(study, fmu_path, tmp_path / "serial", serial=True, progress=False)
    s_dask = run_study(study, fmu_path, tmp_path / "dask", client=client, progress=False, batch_size=5)
    assert s_serial.ok == s_dask.ok == 24 and s_dask.failed == 0
    assert s_dask.workers == 2
    assert len(ResultStore(tmp_path / "dask").part_files()) == 5  # 24 rows in parts of 5

    import fmpy

    cases = study.cases(fmpy.read_model_description(str(fmu_path)))
    a = load_results(tmp_path / "serial", cases)
    b = load_results(tmp_path / "dask", cases)
    assert a.num_rows == b.num_rows == 24
    assert a.schema.names == b.schema.names
    assert set(a.column("run_worker").to_pylist()) == {"serial"}
    assert all(w.startswith("tcp://") for w in b.column("run_worker").to_pylist())
    compared = [n for n in a.schema.names if n not in PROVENANCE_COLUMNS]
    for name in compared:
        assert _bits(a.column(name)) == _bits(b.column(name)), name
    assert a.column("case_id").to_pylist() == [c.case_id for c in cases]
    # The study's figures can be drawn from the rows.
    from mrbd.sweep.plots import make_plots

    figs = make_plots(study, b, tmp_path / "plots")
    assert [p.name for p, _ in figs] == ["heatmap_1.png", "pareto_2.png"]


def test_resume_after_max_cases_completes_without_duplicates(tmp_path, client, fmu_path):
    path = write_study(tmp_path, STUDY_24)
    out = tmp_path / "out"
    common = [
        str(path),
        "--fmu",
        str(fmu_path),
        "--out",
        str(out),
        "--scheduler",
        client.scheduler.address,
        "--no-progress",
        "--no-plots",
        "--batch-size",
        "4",
    ]
    assert cli.main(common + ["--max-cases", "10"]) == 0
    store = ResultStore(out)
    assert store.read_all().num_rows == 10
    assert len(store.part_files()) == 3
    # Without --resume the existing results are protected.
    assert cli.main(common) == 2
    assert cli.main(common + ["--resume"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["already_done"] == 10 and summary["submitted"] == 14
    raw = store.read_all()
    ids = raw.column("case_id").to_pylist()
    assert len(ids) == 24 and len(set(ids)) == 24  # on disk, not only after dedup
    assert cli.main(common + ["--resume"]) == 0
    assert json.loads((out / "summary.json").read_text())["submitted"] == 0
    assert store.read_all().num_rows == 24


def test_invalid_current_is_recorded_and_the_rest_complete(tmp_path, client, fmu_path):
    study = study_mod.load(write_study(tmp_path, STUDY_BAD_CURRENT))
    s = run_study(study, fmu_path, tmp_path / "out", client=client, progress=False)
    assert (s.ok, s.failed) == (3, 1)
    rows = load_results(tmp_path / "out").to_pylist()
    bad = [r for r in rows if r["current"] == 5.0]
    assert len(bad) == 1 and bad[0]["status"] == "failed"
    assert bad[0]["error"] == "fmi2SetReal: current = 5 A is outside its range [0, 2] A"
    assert bad[0]["rms_a"] is None and bad[0]["energy"] is None
    good = [r for r in rows if r["current"] != 5.0]
    assert len(good) == 3 and all(r["status"] == "ok" and r["error"] is None for r in good)
    assert all(r["rms_a"] > 0 for r in good)
    # A failed case is finished: --resume does not run it again (unless --retry-failed).
    s2 = run_study(study, fmu_path, tmp_path / "out", client=client, progress=False, resume=True)
    assert s2.submitted == 0
    s3 = run_study(
        study, fmu_path, tmp_path / "out", client=client, progress=False, resume=True, retry_failed=True
    )
    assert (s3.submitted, s3.failed) == (1, 1)
    assert load_results(tmp_path / "out").num_rows == 4


def test_killed_sweep_process_resumes(tmp_path, client, fmu_path):
    """SIGKILL the sweep's own process mid-run; --resume completes the set."""
    path = write_study(tmp_path, STUDY_24.replace("stop_time = 2.0", "stop_time = 8.0"))
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "mrbd.sweep",
        str(path),
        "--fmu",
        str(fmu_path),
        "--out",
        str(out),
        "--scheduler",
        client.scheduler.address,
        "--no-progress",
        "--no-plots",
        "--batch-size",
        "2",
        "--max-in-flight",
        "2",
    ]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    store = ResultStore(out)
    deadline = time.monotonic() + 40
    while not store.part_files() and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    before = store.read_all()
    n_before = before.num_rows if before is not None else 0
    assert 0 < n_before < 24, "the sweep was not interrupted mid-way"
    assert (
        cli.main(
            [
                str(path),
                "--fmu",
                str(fmu_path),
                "--out",
                str(out),
                "--scheduler",
                client.scheduler.address,
                "--no-progress",
                "--no-plots",
                "--resume",
            ]
        )
        == 0
    )
    ids = store.read_all().column("case_id").to_pylist()
    assert len(ids) == 24 and len(set(ids)) == 24


def test_existing_cluster_without_checkout(tmp_path, fmu_path):
    """`--scheduler` on workers started elsewhere, without the .fmu: they have the
    package (the venv's), the .fmu goes in the worker plugin."""
    dask = Path(sys.executable).parent / "dask"
    if not dask.is_file():
        pytest.skip("no dask command in the venv")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    cwd = tmp_path / "elsewhere"
    cwd.mkdir()
    sched_file = tmp_path / "scheduler.json"
    procs = [
        subprocess.Popen(
            [
                str(dask),
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(sched_file),
            ],
            cwd=cwd,
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    try:
        deadline = time.monotonic() + 30
        while not sched_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.05)
        procs.append(
            subprocess.Popen(
                [
                    str(dask),
                    "worker",
                    "--scheduler-file",
                    str(sched_file),
                    "--nworkers",
                    "1",
                    "--nthreads",
                    "1",
                    "--no-dashboard",
                    "--local-directory",
                    str(cwd),
                ],
                cwd=cwd,
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
        study = study_mod.load(write_study(tmp_path, STUDY_BAD_CURRENT))
        s = run_study(study, fmu_path, tmp_path / "out", scheduler_file=sched_file, progress=False)
        assert (s.mode, s.workers, s.ok, s.failed) == ("scheduler", 1, 3, 1)
        rows = load_results(tmp_path / "out").to_pylist()
        assert {r["status"] for r in rows} == {"ok", "failed"}
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(cwd, ignore_errors=True)


def test_other_fmu_build_is_refused_on_resume(tmp_path, client, fmu_path):
    study = study_mod.load(write_study(tmp_path, STUDY_BAD_CURRENT))
    out = tmp_path / "out"
    run_study(study, fmu_path, out, serial=True, progress=False, max_cases=2)
    other = tmp_path / "other.fmu"
    other.write_bytes(fmu_path.read_bytes() + b"\0")  # same model, different bytes
    with pytest.raises(SweepError, match="another build"):
        run_study(study, other, out, serial=True, progress=False, resume=True)
