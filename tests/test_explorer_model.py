"""The explorer's model (explorer/: the FMU's model core as WebAssembly, driven
through explorer/web/model.js) in node against the packaged FMU through fmpy,
with the same settings, 20 s at 1 ms: the nine paper scenarios, one ISO 8608
road, one bump and the semi-active mode, each output to 1e-12 of its peak
(CONTRACT below). Its
transmissibility is checked against the independent Python reference
(mrbd.reference.transmissibility).

Needs the site folder (explorer/build.sh, run by validation/build_fmu.sh) and
node; without either it skips, which fails under CI=true (tests/run_all.sh
installs both)."""

import json
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from mrbd import reference
from mrbd_validation.paper.scenarios import scenarios

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "target" / "explorer" / "site"
RUNNER = ROOT / "explorer" / "tests" / "run.js"

OUTPUTS = ["battery.z", "battery.a", "mount.front.force", "mount.rear.force"]
STOP_TIME = 20.0
INTERVAL = 1e-3

#: The contract: each output within 1e-12 of its peak. Measured (x86-64, glibc 2.36): 0.0 in every
#: case. The model's exp, powf, tanh, sin_cos, ... are the libm crate's in the FMUs as in the wasm
#: (fmu-src's default feature portable-math, fmu-src/src/model/math.rs); with glibc's in the FMU an
#: ulp changed an adaptive step and 30 km/h MRE 1 A differed by 2.2e-9, the bump by 1.7e-11,
#: semi-active by 4.0e-8.
CONTRACT = 1e-12


def _cases():
    cases = {}
    for s in scenarios():
        start = {"speed": s.speed_ms, "mount": s.mount, "mre.parameterSet": 1}
        if s.current_a is not None:
            start["current"] = s.current_a
        cases[s.name] = start
    cases["iso_C_seed7"] = {"speed": 20 / 3.6, "road.profile": 2, "road.iso.class": 3, "road.iso.seed": 7}
    cases["bump"] = {"speed": 20 / 3.6, "road.profile": 3}
    cases["semi_active"] = {"speed": 20 / 3.6, "control.mode": 2}
    return cases


CASES = _cases()


def _node():
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed (tests/run_all.sh installs it: apt-get install nodejs)")
    return node


def _site():
    if not (SITE / "model-wasm.js").is_file():
        pytest.skip(
            f"{SITE} is not built: bash explorer/build.sh (needs rustup target add wasm32-unknown-unknown)"
        )
    return SITE


def run_node(job):
    job = {"site": str(_site()), **job}
    done = subprocess.run(
        [_node(), str(RUNNER)],
        input=json.dumps(job),
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def explorer_runs():
    runs = [
        {"parameters": start, "stopTime": STOP_TIME, "outputInterval": INTERVAL, "outputs": OUTPUTS}
        for start in CASES.values()
    ]
    out = run_node({"runs": runs})["runs"]
    return dict(zip(CASES, out))


@pytest.fixture(scope="module")
def fmu_runs(unzipdir, model_description):
    """Each case through fmpy.simulate_fmu, every output recorded (mrbd_validation.paper.run_fmu)."""
    from mrbd_validation.paper import scenarios as paper

    return {
        case: paper.run_fmu(unzipdir, start, case, STOP_TIME, INTERVAL, model_description, log=lambda m: None)
        for case, start in CASES.items()
    }


def differences(case, explorer_runs, fmu_runs):
    """The largest difference of each output, relative to the FMU's peak."""
    page, fmu = explorer_runs[case], fmu_runs[case]
    assert "error" not in page, page
    assert np.array_equal(np.asarray(page["time"]), fmu["time"])
    worst = {}
    for name in OUTPUTS:
        a, b = np.asarray(page["values"][name]), np.asarray(fmu[name])
        peak = np.max(np.abs(b))
        assert peak > 0.0, name
        worst[name] = float(np.max(np.abs(a - b)) / peak)
    print(f"{case}: largest difference relative to the peak {worst}")
    return max(worst.values())


@pytest.mark.parametrize("case", list(CASES))
def test_the_explorer_simulates_what_the_fmu_does(case, explorer_runs, fmu_runs):
    assert differences(case, explorer_runs, fmu_runs) <= CONTRACT


def test_a_refused_value_throws_the_model_s_message():
    out = run_node({"runs": [{"parameters": {"mount": 3}, "stopTime": 1.0}]})["runs"][0]
    assert out == {"error": "mount = 3 is not one of 1 (bolted), 2 (mre)"}


#: Measured: 2.4e-15 relative (nalgebra's LU against numpy's LAPACK solve).
T_TOLERANCE = 1e-13


@pytest.mark.parametrize(
    "parameters, linearised_at",
    [
        ({"mount": 1}, {"mount": "bolted"}),
        ({"mount": 2, "current": 1.0}, {"mount": "mre", "current": 1.0}),
        ({"mount": 2, "current": 2.0}, {"mount": "mre", "current": 2.0}),
        ({"mount": 2, "current": 0.3, "mre.nPad": 3}, {"mount": "mre", "current": 0.3, "n_pad": 3}),
        # The semi-active car about static equilibrium: the on-off command stays at I_max/2 (session.rs).
        ({"mount": 2, "control.mode": 2, "current": 2.0}, {"mount": "mre", "current": 1.0}),
    ],
)
def test_the_transmissibility_is_the_reference_s(parameters, linearised_at):
    f = np.geomspace(0.1, 30.0, 200)
    speed = 20 / 3.6
    out = run_node(
        {"transmissibility": [{"parameters": {"speed": speed, **parameters}, "frequencies": list(f)}]}
    )
    page = np.asarray(out["transmissibility"][0])
    ref = reference.transmissibility(f, speed, parameter_set="optimized", **linearised_at)
    worst = float(np.max(np.abs(page - ref) / ref))
    print(f"{parameters}: largest relative difference {worst:.2e}")
    assert worst <= T_TOLERANCE
