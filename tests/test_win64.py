"""The FMU's win64 binary (binaries/win64/MRBDHalfCar.dll, cross-built with
mingw-w64): its PE import and export tables, and its results under Wine
against the linux64 binary's through the same C driver
(tests/win64/run_wine_test.sh). Skipped, with the reason, when the FMU has
no win64 binary yet or when mingw-w64 or Wine is not installed."""

import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest

from cross.compare_runs import run_check
from support.exports import EXPORTED  # the DLL must export these and nothing else

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "tests" / "win64" / "run_wine_test.sh"
DLL = "binaries/win64/MRBDHalfCar.dll"
OBJDUMP = "x86_64-w64-mingw32-objdump"
# Bit for bit: the model's transcendental functions are the libm crate's on every platform
# (fmu-src/src/model/math.rs), and Rust contracts no a*b + c into an FMA, so the DLL under Wine
# computes what the linux64 binary does (measured: 0 difference in all 36 outputs; with Windows'
# own libm the runs differ by up to 6.1e-14 of a peak).
TOLERANCE = 0.0

# DLLs every Windows 10/11 installation has. Anything else, notably the
# mingw-w64 runtime (libgcc_s_seh-1.dll, libwinpthread-1.dll,
# libstdc++-6.dll, ...), would make the FMU fail to load on a clean machine.
SYSTEM_DLLS = {
    "kernel32.dll",
    "kernelbase.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "ucrtbase.dll",
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "userenv.dll",
    "ws2_32.dll",
    "user32.dll",
    "shell32.dll",
    "ole32.dll",
    "oleaut32.dll",
    "secur32.dll",
    "crypt32.dll",
    "synchronization.dll",
}
SYSTEM_DLL_PATTERNS = (re.compile(r"api-ms-win-[a-z0-9-]+\.dll"),)


def _objdump(dll):
    if shutil.which(OBJDUMP) is None:
        pytest.skip(f"{OBJDUMP} not found (apt-get install binutils-mingw-w64-x86-64)")
    return subprocess.run([OBJDUMP, "-p", str(dll)], check=True, capture_output=True, text=True).stdout


def _wine():
    if shutil.which("wine64"):
        return shutil.which("wine64")
    return "/usr/lib/wine/wine64" if os.access("/usr/lib/wine/wine64", os.X_OK) else None


@pytest.fixture(scope="module")
def win64_dll(fmu_path, unzipdir):
    if DLL not in zipfile.ZipFile(fmu_path).namelist():
        pytest.skip(f"{fmu_path.name} has no {DLL} (packaging/install_toolchains.sh printed why)")
    return Path(unzipdir) / DLL


def test_dll_imports_only_system_dlls(win64_dll):
    imports = re.findall(r"^\s*DLL Name:\s*(\S+)", _objdump(win64_dll), re.M)
    assert imports, "objdump found no import table"
    foreign = [
        d
        for d in imports
        if d.lower() not in SYSTEM_DLLS and not any(p.fullmatch(d.lower()) for p in SYSTEM_DLL_PATTERNS)
    ]
    assert foreign == [], f"imports non-system DLLs {foreign} (all imports: {imports})"


def test_dll_exports_exactly_the_fmi2_and_fmi3_functions(win64_dll):
    text = _objdump(win64_dll)
    table = text.split("[Ordinal/Name Pointer] Table", 1)
    assert len(table) == 2, "objdump found no export name table"
    exports = []
    for line in table[1].splitlines()[1:]:
        m = re.match(r"^\s*\[\s*\d+\]\s+(\S+)\s*$", line)
        if not m:
            break
        exports.append(m.group(1))
    assert len(EXPORTED) == 44 + 75
    assert sorted(exports) == sorted(EXPORTED), (
        f"extra: {sorted(set(exports) - set(EXPORTED))}, missing: {sorted(set(EXPORTED) - set(exports))}"
    )


def test_win64_results_under_wine_match_linux64(fmu_path, win64_dll, unzipdir):
    if shutil.which("x86_64-w64-mingw32-gcc") is None:
        pytest.skip("x86_64-w64-mingw32-gcc not found (apt-get install gcc-mingw-w64-x86-64)")
    if _wine() is None:
        pytest.skip("wine64 not found (apt-get install wine64)")
    so = Path(unzipdir) / "binaries" / "linux64" / "MRBDHalfCar.so"
    report, worst = run_check(SCRIPT, ["--fmu", fmu_path, "--so", so, "--dll", win64_dll], timeout=900)
    assert worst <= TOLERANCE, report


def test_fmi3_win64_results_under_wine_match_linux64(fmu_path, win64_dll, unzipdir):
    """The FMI 3.0 FMU's x86_64-windows DLL under Wine against its x86_64-linux binary, through FMI 3.0
    Co-Simulation (tests/cross/driver_fmi3.c: 2000 steps of 1 ms): bit for bit (TOLERANCE), and each
    platform's FMI 3.0 run is the FMI 2.0 run of the same platform bit for bit (one binary, one
    integrator)."""
    fmu3 = fmu_path.parent / "fmi3" / "MRBDHalfCar.fmu"
    if "binaries/x86_64-windows/MRBDHalfCar.dll" not in zipfile.ZipFile(fmu3).namelist():
        pytest.skip(f"{fmu3} has no binaries/x86_64-windows/MRBDHalfCar.dll")
    if shutil.which("x86_64-w64-mingw32-gcc") is None:
        pytest.skip("x86_64-w64-mingw32-gcc not found (apt-get install gcc-mingw-w64-x86-64)")
    if _wine() is None:
        pytest.skip("wine64 not found (apt-get install wine64)")
    work = ROOT / "target" / "win64-test"
    fmi2_csvs = [work / "linux.csv", work / "win.csv"]
    if not all(p.is_file() and p.stat().st_mtime > fmu_path.stat().st_mtime for p in fmi2_csvs):
        so = Path(unzipdir) / "binaries" / "linux64" / "MRBDHalfCar.so"
        run_check(SCRIPT, ["--fmu", fmu_path, "--so", so, "--dll", win64_dll], timeout=900)
    report, worst = run_check(SCRIPT, ["--fmi3", "--fmu", fmu3], timeout=900)
    assert worst <= TOLERANCE, report
    for platform in ("linux", "win"):
        fmi2, fmi3 = (work / f"{platform}{tag}.csv" for tag in ("", "_fmi3"))
        assert fmi3.read_bytes() == fmi2.read_bytes(), (
            f"{platform}: the FMI 3.0 run differs from the FMI 2.0 run"
        )
