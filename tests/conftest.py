"""Shared fixtures: the packaged FMU, its model description, its library through
ctypes (lib, guid), and a small driver (mrbd.fmu_driver) that steps it through
fmpy's FMU2Slave while capturing log messages. Helpers that test modules share
are in tests/support/, never in another test module. The project's Python
package mrbd is installed in the venv (validation/ensure_venv.sh); the tests
import it like any user."""

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FMU_PATH = ROOT / "target" / "fmu" / "MRBDHalfCar.fmu"

#: In CI (CI=true, 1 or yes) the test command promises every platform and tool
#: its tests need (tests/run_all.sh installs them), so a skip there is a
#: failure, unless the test is marked skip_allowed_in_ci (it needs something
#: the test command does not install). Outside CI a skip stays a skip.
CI = os.environ.get("CI", "").lower() in ("true", "1", "yes")


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "skip_allowed_in_ci(reason): the test may skip with CI=true; the reason says why"
    )


def _failed_in_ci(report):
    """Turns a skip report into a failure that gives the skip's reason."""
    reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
    report.outcome = "failed"
    report.longrepr = (
        f"skipped with CI={os.environ.get('CI')}, but the test command promises what this "
        f"needs (mark it skip_allowed_in_ci if it does not): {reason}"
    )


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    report = (yield).get_result()
    if (
        CI
        and report.skipped
        and not hasattr(report, "wasxfail")
        and not item.get_closest_marker("skip_allowed_in_ci")
    ):
        _failed_in_ci(report)


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    report = (yield).get_result()
    if CI and report.skipped:  # a module-level importorskip
        _failed_in_ci(report)


@pytest.fixture(scope="session")
def fmu_path():
    if not FMU_PATH.is_file():
        pytest.fail(f"{FMU_PATH} is missing: build it with `cargo run --release -p packaging`")
    return FMU_PATH


@pytest.fixture(scope="session")
def model_description(fmu_path):
    from fmpy import read_model_description

    return read_model_description(str(fmu_path))


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory):
    from fmpy import extract

    return extract(str(fmu_path), unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def lib(unzipdir):
    """The packaged FMU's linux64 library through ctypes (tests/support/fmi2_abi.py)."""
    from support.fmi2_abi import load_library

    return load_library(Path(unzipdir) / "binaries" / "linux64" / "MRBDHalfCar.so")


@pytest.fixture(scope="session")
def guid(model_description):
    return model_description.guid


@pytest.fixture()
def make_instance(unzipdir, model_description):
    """Factory for driven instances; frees them after the test."""
    from mrbd.fmu_driver import Driver

    made = []

    def make(name="instance", **kwargs):
        d = Driver(unzipdir, model_description, name=name, **kwargs)
        made.append(d)
        return d

    yield make
    for d in made:
        d.free()
