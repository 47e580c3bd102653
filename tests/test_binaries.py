"""The Linux binaries inside the FMU (binaries/linux64 for x86-64,
binaries/aarch64-linux for 64-bit ARM) load on old distributions: each is
an ELF file of its machine, needs glibc 2.17 at most and no library beyond
the C runtime, and exports exactly the FMI 2.0 functions."""

import re
import shutil
import struct
import subprocess
import zipfile

import pytest

from conftest import ROOT
from support.exports import EXPORTED

GLIBC = {"libc.so.6", "libm.so.6", "libdl.so.2", "libpthread.so.0"}
# folder -> (ELF e_machine, the dynamic loader's name)
LINUX = {"linux64": (62, "ld-linux-x86-64.so.2"), "aarch64-linux": (183, "ld-linux-aarch64.so.1")}


@pytest.fixture(scope="module", params=sorted(LINUX))
def linux_binary(request, fmu_path, tmp_path_factory):
    folder = request.param
    name = f"binaries/{folder}/MRBDHalfCar.so"
    archive = zipfile.ZipFile(fmu_path)
    if name not in archive.namelist():
        assert folder != "linux64", f"{fmu_path.name} has no {name}"
        pytest.skip(f"{fmu_path.name} has no {name} (packaging/install_toolchains.sh printed why)")
    out = tmp_path_factory.mktemp(folder) / "MRBDHalfCar.so"
    out.write_bytes(archive.read(name))
    return folder, out


def objdump(flag, path):
    # Debian's objdump reads any little-endian ELF file's dynamic section and symbols.
    return subprocess.run(["objdump", flag, str(path)], check=True, capture_output=True, text=True).stdout


def test_linux_binary_is_built_for_its_machine(linux_binary):
    folder, path = linux_binary
    header = path.read_bytes()[:20]
    assert header[:4] == b"\x7fELF" and header[4] == 2 and header[5] == 1, (
        "not a 64-bit little-endian ELF file"
    )
    (machine,) = struct.unpack_from("<H", header, 18)
    assert machine == LINUX[folder][0], f"{folder} holds an ELF file for machine {machine}"


def test_linux_binary_needs_glibc_2_17_at_most(linux_binary):
    folder, path = linux_binary
    if shutil.which("cargo-zigbuild", path=str(ROOT / ".venv" / "bin")) is None:
        pytest.skip(
            "cargo-zigbuild is not installed (packaging/install_toolchains.sh): linux64 was built natively"
        )
    versions = {
        tuple(int(p) for p in v.split(".")) for v in re.findall(r"GLIBC_([0-9.]+)", objdump("-T", path))
    }
    assert versions and max(versions) <= (2, 17), (folder, sorted(versions)[-3:])


def test_linux_binary_needs_only_the_c_runtime(linux_binary):
    folder, path = linux_binary
    allowed = GLIBC | {LINUX[folder][1]}
    needed = set(re.findall(r"NEEDED\s+(\S+)", objdump("-p", path)))
    assert needed and needed <= allowed, (folder, needed - allowed)


def test_linux_binary_exports_exactly_the_fmi2_functions(linux_binary):
    folder, path = linux_binary
    # Defined global symbols of the dynamic table: "<addr> g    DF .text <size> <name>".
    exports = [
        line.split()[-1] for line in objdump("-T", path).splitlines() if " g " in line and "*UND*" not in line
    ]
    assert sorted(exports) == sorted(EXPORTED), (
        folder,
        sorted(set(exports) - set(EXPORTED)),
        sorted(set(EXPORTED) - set(exports)),
    )


def test_documentation_lists_the_binaries(fmu_path):
    archive = zipfile.ZipFile(fmu_path)
    html = archive.read("documentation/index.html").decode()
    for name in archive.namelist():
        if name.startswith("binaries/"):
            folder = name.split("/")[1]
            assert f"<code>binaries/{folder}/</code>" in html, folder


def test_fmpy_validates_the_fmu_and_sees_its_x86_and_macos_folders(fmu_path):
    """What fmpy 0.3.32 makes of the platform folders (README, "Where the ARM Linux binary goes"):
    it lists linux64, win64 and darwin64 but has no name for aarch64-linux, and on an ARM machine it
    loads FMI 2.0 binaries from linux64. If this changes, the README's account of importers must too."""
    import fmpy
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmu_path)) == []
    folders = {n.split("/")[1] for n in zipfile.ZipFile(fmu_path).namelist() if n.startswith("binaries/")}
    assert sorted(fmpy.supported_platforms(str(fmu_path))) == sorted(folders - {"aarch64-linux"})
