"""The package as a user installs it: the wheel of python/ (pip wheel) into an
empty venv, with its dependencies at the project's pinned versions, gives
working console scripts, and a Dask scheduler and worker started from that
venv, far from any checkout, run an mrbd-sweep study with the compiled loop
the wheel carries. This is what a cluster worker host needs: the wheel and its
dependencies, no checkout and no .fmu (the sweep ships the .fmu).

The dependencies come from the wheelhouse validation/ensure_venv.sh keeps in
.venv/wheels (offline), else from PyPI pinned by validation/requirements.txt.
Unpacking them (~700 MB installed) takes most of this test's time; the venv is
removed at the end.
"""

import contextlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

from conftest import ROOT

SCRIPTS = ("mrbd-sweep", "mrbd-transmissibility")
STUDY = """
[study]
name = "wheel"
stop_time = 1.0

[fixed]
speed_kmh = 30

[grid]
current = [0.5, 1.0, 2.0]
"""


def run(cmd, **kw):
    p = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert p.returncode == 0, (
        f"{' '.join(map(str, cmd))} failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}"
    )
    return p


@contextlib.contextmanager
def cluster(bindir, cwd, env):
    """A Dask scheduler and one single-threaded worker from `bindir`; yields the scheduler file."""
    sched_file = cwd / "scheduler.json"
    common = dict(cwd=cwd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    procs = [
        subprocess.Popen(
            [
                str(bindir / "dask"),
                "scheduler",
                "--host",
                "127.0.0.1",
                "--port",
                "0",
                "--no-dashboard",
                "--scheduler-file",
                str(sched_file),
            ],
            **common,
        )
    ]
    try:
        deadline = time.monotonic() + 60
        while not sched_file.is_file() and time.monotonic() < deadline:
            time.sleep(0.05)
        procs.append(
            subprocess.Popen(
                [
                    str(bindir / "dask"),
                    "worker",
                    "--scheduler-file",
                    str(sched_file),
                    "--nworkers",
                    "1",
                    "--nthreads",
                    "1",
                    "--no-dashboard",
                ],
                **common,
            )
        )
        yield sched_file
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()


def test_wheel_in_an_empty_venv_runs_the_console_scripts_and_a_dask_worker(tmp_path, fmu_path):
    wheels = tmp_path / "wheels"
    run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "-w",
            wheels,
            ROOT / "python",
        ]
    )
    (wheel,) = wheels.glob("mrbd-*.whl")
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        entry_points = next(z.read(n).decode() for n in names if n.endswith("entry_points.txt"))
    assert any(re.fullmatch(r"mrbd/_stepper\..*\.(so|pyd|dylib)", n) for n in names), names
    # The library alone: the study (validation/, mrbd_validation) is not in it.
    assert not [n for n in names if n.startswith(("mrbd_validation", "mrbd/paper", "mrbd/bench"))], names
    assert all(f"{s} = " in entry_points for s in SCRIPTS), entry_points

    venv = tmp_path / "venv"
    bindir = venv / "bin"
    elsewhere = tmp_path / "elsewhere"  # outside the checkout: nothing may come from it
    elsewhere.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["PATH"] = f"{bindir}{os.pathsep}{env.get('PATH', '')}"
    try:
        run([sys.executable, "-m", "venv", venv])
        wheelhouse = ROOT / ".venv" / "wheels"
        if wheelhouse.is_dir():
            source = ["--no-index", "--find-links", wheelhouse]
        else:  # the project's pins as constraints (pip takes no extras there)
            constraints = tmp_path / "constraints.txt"
            pins = (ROOT / "validation" / "requirements.txt").read_text()
            constraints.write_text(re.sub(r"\[[^\]]*\]", "", pins))
            source = ["-c", constraints]
        # --no-compile: byte-compiling all of numpy, scipy, dask, ... would double the time.
        run(
            [
                bindir / "python",
                "-m",
                "pip",
                "install",
                "--quiet",
                "--disable-pip-version-check",
                "--no-compile",
                wheel,
                *source,
            ],
            cwd=elsewhere,
            env=env,
            timeout=900,
        )

        where = run(
            [
                bindir / "python",
                "-c",
                "import mrbd, mrbd.paths; print(mrbd.__file__); print(mrbd.paths.checkout())",
            ],
            cwd=elsewhere,
            env=env,
        ).stdout.split()
        assert Path(where[0]).is_relative_to(venv) and where[1] == "None", where
        for script in SCRIPTS:
            p = run([bindir / script, "--help"], cwd=elsewhere, env=env)
            assert p.stdout.startswith(f"usage: {script}"), p.stdout[:200]

        (elsewhere / "study.toml").write_text(STUDY)
        with cluster(bindir, elsewhere, env) as sched_file:
            p = run(
                [
                    bindir / "mrbd-sweep",
                    "study.toml",
                    "--fmu",
                    fmu_path,
                    "--scheduler-file",
                    sched_file,
                    "--out",
                    "out",
                    "--no-progress",
                    "--no-plots",
                ],
                cwd=elsewhere,
                env=env,
                timeout=300,
            )
        assert "ran 3 of 3 submitted cases (3 ok, 0 failed) on 1 worker(s)" in p.stdout, p.stdout
        assert "the FMU's share" in p.stdout, p.stdout
        summary = json.loads((elsewhere / "out" / "summary.json").read_text())
        assert (summary["mode"], summary["runner"], summary["ok"]) == ("scheduler", "compiled", 3)
        # The compiled loop ran on the worker: it timed the FMU in every case.
        import pyarrow.parquet as pq

        rows = pq.read_table(elsewhere / "out" / "results").to_pylist()
        assert len(rows) == 3 and all(r["status"] == "ok" and r["rms_a"] > 0 for r in rows)
        assert all(r["run_worker"].startswith("tcp://") and r["run_fmu_cpu_s"] > 0 for r in rows)
    finally:
        shutil.rmtree(venv, ignore_errors=True)
