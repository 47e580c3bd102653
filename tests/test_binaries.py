"""The linux64 binary inside the FMU loads on old distributions: it needs
glibc 2.17 at most and no library beyond the C runtime."""

import re
import shutil
import subprocess
import zipfile

import pytest

from conftest import ROOT

ALLOWED = {"libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0", "ld-linux-x86-64.so.2"}


@pytest.fixture(scope="module")
def linux_binary(fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("bin") / "MRBDHalfCar.so"
    out.write_bytes(zipfile.ZipFile(fmu_path).read("binaries/linux64/MRBDHalfCar.so"))
    return out


def objdump(flag, path):
    return subprocess.run(["objdump", flag, str(path)], check=True, capture_output=True, text=True).stdout


def test_linux64_needs_glibc_2_17_at_most(linux_binary):
    if shutil.which("cargo-zigbuild", path=str(ROOT / ".venv" / "bin")) is None:
        pytest.skip("cargo-zigbuild is not installed (packaging/install_toolchains.sh): linux64 was built natively")
    versions = {tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", objdump("-T", linux_binary))}
    assert versions and max(versions) <= (2, 17), sorted(versions)[-3:]


def test_linux64_needs_only_the_c_runtime(linux_binary):
    needed = set(re.findall(r"NEEDED\s+(\S+)", objdump("-p", linux_binary)))
    assert needed and needed <= ALLOWED, needed - ALLOWED


def test_documentation_lists_the_binaries(fmu_path):
    archive = zipfile.ZipFile(fmu_path)
    html = archive.read("documentation/index.html").decode()
    for name in archive.namelist():
        if name.startswith("binaries/"):
            folder = name.split("/")[1]
            assert f"<code>binaries/{folder}/</code>" in html, folder
