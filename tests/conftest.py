"""Shared fixtures: the packaged FMU, its model description, and a small
driver (mrbd.fmu_driver) that steps it through fmpy's FMU2Slave while capturing
log messages. The project's Python package mrbd is installed in the venv
(validation/ensure_venv.sh); the tests import it like any user."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FMU_PATH = ROOT / "target" / "fmu" / "MRBDHalfCar.fmu"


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
