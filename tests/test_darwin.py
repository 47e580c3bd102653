"""The FMU's macOS binary (binaries/darwin64/MRBDHalfCar.dylib), built here
without Apple's SDK and inspected, not run (there is no macOS machine): one
universal Mach-O file of an x86_64 and an arm64 dylib, each exporting exactly
the FMI 2.0 functions, loading only /usr/lib/libSystem.B.dylib, built for the
documented macOS versions, and the arm64 slice carrying the ad-hoc code
signature that Apple silicon needs to load it, whose page hashes are checked
here. Read with Debian's llvm-objdump and llvm-nm and a few lines of Mach-O
parsing. Skipped, with the reason, when the FMU has no darwin64 binary."""

import hashlib
import re
import shutil
import struct
import subprocess
import zipfile

import pytest

from support.exports import EXPORTED

DYLIB = "binaries/darwin64/MRBDHalfCar.dylib"
# Mach-O architecture -> the oldest macOS it is built for (packaging/src/darwin.rs, README).
DEPLOYMENT = {"x86_64": "10.12", "arm64": "11.0"}
CPU_TYPES = {0x01000007: "x86_64", 0x0100000C: "arm64"}
LC_CODE_SIGNATURE = 0x1D
MH_DYLIB = 6


def _tool(name, *args):
    if shutil.which(name) is None:
        pytest.skip(f"{name} not found (apt-get install llvm)")
    return subprocess.run([name, *args], check=True, capture_output=True, text=True).stdout


@pytest.fixture(scope="module")
def dylib(fmu_path, tmp_path_factory):
    archive = zipfile.ZipFile(fmu_path)
    if DYLIB not in archive.namelist():
        pytest.skip(f"{fmu_path.name} has no {DYLIB} (packaging/install_toolchains.sh printed why)")
    out = tmp_path_factory.mktemp("darwin") / "MRBDHalfCar.dylib"
    out.write_bytes(archive.read(DYLIB))
    return out


def slices(data):
    """{arch: bytes of the thin Mach-O slice} of a universal binary, checking its fat header."""
    magic, count = struct.unpack_from(">II", data, 0)
    assert magic == 0xCAFEBABE, f"not a universal binary (magic {magic:#x})"
    found = {}
    for i in range(count):
        cputype, _, offset, size, align = struct.unpack_from(">iiIII", data, 8 + 20 * i)
        # dyld maps each slice from its file offset: 16 KiB pages on Apple silicon.
        assert offset % (1 << align) == 0 and offset % 16384 == 0, (cputype, offset, align)
        found[CPU_TYPES.get(cputype, hex(cputype))] = data[offset : offset + size]
    return found


def load_commands(thin):
    """[(cmd, bytes of the command)] of a thin little-endian 64-bit Mach-O file."""
    magic, _, _, filetype, ncmds = struct.unpack_from("<IiiII", thin, 0)
    assert (magic, filetype) == (0xFEEDFACF, MH_DYLIB), (hex(magic), filetype)
    at, commands = 32, []
    for _ in range(ncmds):
        cmd, size = struct.unpack_from("<II", thin, at)
        commands.append((cmd, thin[at : at + size]))
        at += size
    return commands


def test_darwin64_is_one_universal_binary_of_x86_64_and_arm64(dylib):
    assert sorted(slices(dylib.read_bytes())) == sorted(DEPLOYMENT)
    # llvm's reading of the same header agrees.
    assert sorted(
        re.findall(
            r"^architecture (\S+)", _tool("llvm-objdump", "--macho", "--universal-headers", str(dylib)), re.M
        )
    ) == sorted(DEPLOYMENT)


@pytest.mark.parametrize("arch", sorted(DEPLOYMENT))
def test_darwin_exports_exactly_the_fmi2_functions(dylib, arch):
    lines = _tool("llvm-nm", "--extern-only", "--defined-only", f"--arch={arch}", str(dylib)).splitlines()
    exports = [line.split()[2].removeprefix("_") for line in lines if len(line.split()) == 3]
    assert sorted(exports) == sorted(EXPORTED), (
        arch,
        sorted(set(exports) - set(EXPORTED))[:10],
        sorted(set(EXPORTED) - set(exports)),
    )


def private_headers(dylib, arch):
    """{load command name: [its "key value" lines]} as llvm-objdump prints them."""
    text = _tool("llvm-objdump", "--macho", "--private-headers", f"--arch={arch}", str(dylib))
    commands = []
    for block in re.split(r"^Load command \d+$", text, flags=re.M)[1:]:
        fields = dict(
            line.strip().split(None, 1) for line in block.strip().splitlines() if len(line.split()) >= 2
        )
        commands.append(fields)
    return commands


@pytest.mark.parametrize("arch", sorted(DEPLOYMENT))
def test_darwin_loads_only_libsystem_and_names_itself_by_rpath(dylib, arch):
    commands = private_headers(dylib, arch)
    loads = [
        c["name"].split(" (offset")[0]
        for c in commands
        if c.get("cmd", "").startswith(("LC_LOAD", "LC_REEXPORT", "LC_LAZY_LOAD"))
    ]
    assert loads == ["/usr/lib/libSystem.B.dylib"], (arch, loads)
    ident = [c["name"].split(" (offset")[0] for c in commands if c.get("cmd") == "LC_ID_DYLIB"]
    assert ident == ["@rpath/MRBDHalfCar.dylib"], (arch, ident)


@pytest.mark.parametrize("arch", sorted(DEPLOYMENT))
def test_darwin_deployment_target(dylib, arch):
    # LC_BUILD_VERSION (minos) since macOS 10.14; before it LC_VERSION_MIN_MACOSX (version).
    versions = [
        (c["cmd"], c.get("minos", c.get("version")))
        for c in private_headers(dylib, arch)
        if c.get("cmd") in ("LC_BUILD_VERSION", "LC_VERSION_MIN_MACOSX")
    ]
    assert len(versions) == 1, (arch, versions)
    cmd, minimum = versions[0]
    assert minimum == DEPLOYMENT[arch], (arch, cmd, minimum)
    if cmd == "LC_BUILD_VERSION":
        assert any(c.get("platform") == "macos" for c in private_headers(dylib, arch)), arch


def test_arm64_slice_has_a_valid_adhoc_code_signature(dylib):
    """macOS on Apple silicon kills a process that maps arm64 code without a
    valid signature; the linker's ad-hoc one is a SHA-256 per 4 KiB page up to
    the signature, in the CodeDirectory of LC_CODE_SIGNATURE's SuperBlob."""
    thin = slices(dylib.read_bytes())["arm64"]
    signature = [c for cmd, c in load_commands(thin) if cmd == LC_CODE_SIGNATURE]
    assert len(signature) == 1, "the arm64 slice has no LC_CODE_SIGNATURE"
    dataoff, datasize = struct.unpack_from("<II", signature[0], 8)
    blob = thin[dataoff : dataoff + datasize]
    magic, _, count = struct.unpack_from(">III", blob, 0)
    assert magic == 0xFADE0CC0, hex(magic)  # embedded signature SuperBlob
    index = [struct.unpack_from(">II", blob, 12 + 8 * i) for i in range(count)]
    cd_offset = dict(index)[0]  # slot 0: the CodeDirectory
    cd = blob[cd_offset:]
    (magic, _, _, flags, hash_offset, _, _, n_code, code_limit, hash_size, hash_type, _, page_log2) = (
        struct.unpack_from(">IIIIIIIIIBBBB", cd, 0)
    )
    assert magic == 0xFADE0C02 and hash_type == 2 and hash_size == 32, (hex(magic), hash_type, hash_size)
    assert flags & 0x2, f"not ad-hoc signed (flags {flags:#x})"
    assert code_limit == dataoff, "the signature does not cover the whole file before it"
    page = 1 << page_log2
    assert n_code == -(-code_limit // page)
    for i in range(n_code):
        want = cd[hash_offset + 32 * i : hash_offset + 32 * (i + 1)]
        assert hashlib.sha256(thin[i * page : min((i + 1) * page, code_limit)]).digest() == want, (
            f"page {i} of {n_code}"
        )
