"""The FMU's ARM Linux binary (binaries/aarch64-linux/MRBDHalfCar.so) run
under qemu-aarch64 against the linux64 binary through the same C driver
(tests/aarch64/run_qemu_test.sh: 2000 steps of 1 ms, every output). Its ELF
checks are in test_binaries.py; the ARM-only FMU (`packaging --aarch64-in-linux64`)
is checked here too. Skipped, with the reason, when the FMU has no
aarch64-linux binary or the cross compiler or qemu-user is missing."""

import subprocess
import zipfile
from pathlib import Path

import pytest

from cross.compare_runs import run_check

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "tests" / "aarch64" / "run_qemu_test.sh"
ARM_SO = "binaries/aarch64-linux/MRBDHalfCar.so"
# Measured: 0 (bit-identical, 2001 samples x 28 outputs); the limit of the issue.
TOLERANCE = 1e-12


def test_aarch64_results_under_qemu_match_linux64(fmu_path, unzipdir, model_description):
    if ARM_SO not in zipfile.ZipFile(fmu_path).namelist():
        pytest.skip(f"{fmu_path.name} has no {ARM_SO} (packaging/install_toolchains.sh printed why)")
    so = Path(unzipdir) / "binaries" / "linux64" / "MRBDHalfCar.so"
    report, worst = run_check(
        SCRIPT, ["--fmu", fmu_path, "--so", so, "--arm-so", Path(unzipdir) / ARM_SO], timeout=600
    )
    outputs = sum(v.causality == "output" and v.type == "Real" for v in model_description.modelVariables)
    assert report.count(f"2000 steps, {outputs} outputs, ") == 2 and ", 0 non-OK statuses" in report, report
    assert worst <= TOLERANCE, report


def test_arm_only_fmu_carries_the_aarch64_binary_in_linux64(fmu_path, tmp_path):
    """`packaging --aarch64-in-linux64`: the FMU for importers that look in linux64 on ARM."""
    from fmpy import supported_platforms
    from fmpy.validation import validate_fmu

    shipped = zipfile.ZipFile(fmu_path)
    if ARM_SO not in shipped.namelist():
        pytest.skip(f"{fmu_path.name} has no {ARM_SO} (packaging/install_toolchains.sh printed why)")
    out = tmp_path / "MRBDHalfCar.fmu"
    subprocess.run(
        [
            "cargo",
            "run",
            "--release",
            "--quiet",
            "-p",
            "packaging",
            "--",
            "--aarch64-in-linux64",
            "--out",
            str(out),
        ],
        cwd=ROOT,
        check=True,
        capture_output=True,
        timeout=900,
    )
    arm = zipfile.ZipFile(out)
    assert [n for n in arm.namelist() if n.startswith("binaries/")] == ["binaries/linux64/MRBDHalfCar.so"]
    assert arm.read("binaries/linux64/MRBDHalfCar.so") == shipped.read(ARM_SO)  # the same aarch64 binary
    assert "placed in <code>linux64</code>" in arm.read("documentation/index.html").decode()
    assert validate_fmu(str(out)) == [] and supported_platforms(str(out)) == ["linux64"]
