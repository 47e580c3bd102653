"""The release bundle (bash packaging/release_bundle.sh, run by the test command after packaging) as a
user receives it: dist/mrbd-fmu-<version>.tar.gz unpacked into an empty folder, its SHA256SUMS checked
with sha256sum -c, and every FMU found in it simulated by fmpy for 1 s in each interface it declares,
against the same FMU under target/fmu/ (bit for bit). Also: one version number everywhere (the
workspace, every crate, the Python package, every modelDescription.xml), the legal attributes, the
icon and the licence notices inside each FMU, and the explorer's site folder."""

import re
import subprocess
import tarfile
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from mrbd_validation.model_exchange_agreement import signal, sine

ROOT = Path(__file__).resolve().parents[1]
VERSION = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["package"]["version"]
NAME = f"mrbd-fmu-{VERSION}"
ARCHIVE = ROOT / "dist" / f"{NAME}.tar.gz"
SITE = ROOT / "target" / "explorer" / "site"
LICENCE_FILES = ("license.txt", "third-party-licenses.html")
FILES = [
    "MRBDHalfCar.fmu",
    "MRBDPack.fmu",
    "HalfCarBody.fmu",
    "MRBDFullCar.fmu",
    "MRBDPack4.fmu",
    "FullCarBody.fmu",
    "MRBDSystem.ssp",
    "MRBDSystemME.ssp",
    "MRBDFullSystem.ssp",
    "MRBDFullSystemME.ssp",
]
STOP = 1.0

# The coupling FMUs are driven at their inputs (the packs by a chassis motion, the bodies by pack
# loads), so that each output moves; MRBDHalfCar and MRBDFullCar run their default road.
z, v = sine(0.01, 2.8)
theta, omega = sine(0.004, 2.8, 1.2)
force, _ = sine(400.0, 3.1)
moment, _ = sine(250.0, 1.7, 0.4)
CORNERS = ("frontLeft", "frontRight", "rearLeft", "rearRight")
ATTACHMENT = {
    c: sine(0.004, 2.8, -(np.pi / 2 if c.endswith("Right") else 0.0) - (1.0 if c.startswith("rear") else 0.0))
    for c in CORNERS
}
PAD_FORCE = {
    "frontLeft": sine(400.0, 3.1)[0],
    "frontRight": sine(300.0, 3.1, 0.7)[0],
    "rearLeft": sine(250.0, 1.7, 0.4)[0],
    "rearRight": sine(350.0, 2.3, 1.1)[0],
}
INPUTS = {
    "MRBDHalfCar": None,
    "MRBDPack": {
        "chassis.z": z,
        "chassis.v": v,
        "chassis.theta": theta,
        "chassis.omega": omega,
        # Read only with control.mode = external; given so that fmpy has every input.
        "mount.front.currentCommand": np.zeros_like,
        "mount.rear.currentCommand": np.zeros_like,
    },
    "HalfCarBody": {"pack.force": force, "pack.moment": moment},
    "MRBDFullCar": None,
    # The four-pad pack by its attachment points, the right-hand ones a quarter period behind the left,
    # the rear ones 1 rad behind the front (so that it rolls and pitches; 4 mm keeps the pads inside the
    # range their law was identified over).
    "MRBDPack4": {
        **{f"attachment.{c}.z": ATTACHMENT[c][0] for c in CORNERS},
        **{f"attachment.{c}.v": ATTACHMENT[c][1] for c in CORNERS},
        **{f"mount.{c}.currentCommand": np.zeros_like for c in CORNERS},
    },
    # The full car's body by four pad loads of their own (it heaves, pitches and rolls).
    "FullCarBody": {f"pack.{c}.force": PAD_FORCE[c] for c in CORNERS},
}

CONTROLLER_OUTPUTS = [
    "mount.front.current",
    "mount.rear.current",
    "control.forceDemand",
    "control.front.currentCommand",
    "control.rear.currentCommand",
]
FULL_CAR_CONTROLLER_OUTPUTS = (
    [f"mount.{c}.current" for c in CORNERS]
    + ["control.forceDemand"]
    + [f"control.{c}.currentCommand" for c in CORNERS]
)
FULL_CAR_ROLL = [
    f"{body}.{n}" for body in ("battery", "chassis") for n in ("phi", "rollRate", "rollAcceleration")
]


@pytest.fixture(scope="module")
def bundle(tmp_path_factory):
    if not ARCHIVE.is_file():
        pytest.fail(f"{ARCHIVE} is missing: write it with bash packaging/release_bundle.sh (after packaging)")
    folder = tmp_path_factory.mktemp("unpacked")
    assert list(folder.iterdir()) == []
    with tarfile.open(ARCHIVE) as archive:
        archive.extractall(folder, filter="data")
    assert [p.name for p in folder.iterdir()] == [NAME]
    return folder / NAME


def fmus(bundle):
    return sorted(bundle.rglob("*.fmu"))


def root_attributes(fmu):
    with zipfile.ZipFile(fmu) as archive:
        xml = archive.read("modelDescription.xml").decode()
    start = xml.index("<fmiModelDescription")
    return dict(re.findall(r'\s([A-Za-z]+)="([^"]*)"', xml[start : xml.index(">", start)]))


def test_the_bundle_holds_both_standards_and_the_project_files(bundle):
    present = sorted(str(p.relative_to(bundle)) for p in bundle.rglob("*") if p.is_file())
    # The explorer's site folder (explorer/build.sh), when it was built (release_bundle.sh fails without
    # it under CI=true).
    site = sorted(str(p.relative_to(SITE)) for p in SITE.rglob("*") if p.is_file()) if SITE.is_dir() else []
    expected = sorted(
        ["README.md", "CHANGELOG.md", "LICENSE", "SHA256SUMS"]
        + [f"{standard}/{file}" for standard in ("fmi2", "fmi3") for file in FILES]
        + [f"explorer/{file}" for file in site]
        + ([f"explorer/licenses/{file}" for file in LICENCE_FILES] if site else [])
    )
    assert present == expected
    for file in ("README.md", "CHANGELOG.md", "LICENSE"):
        assert (bundle / file).read_bytes() == (ROOT / file).read_bytes(), file
    for file in site:
        assert (bundle / "explorer" / file).read_bytes() == (SITE / file).read_bytes(), file
    if site:
        # The explorer's licence notices are the FMUs' (which cover what its WebAssembly links).
        with zipfile.ZipFile(ROOT / "target" / "fmu" / "MRBDHalfCar.fmu") as fmu:
            for file in LICENCE_FILES:
                notice = fmu.read(f"documentation/licenses/{file}")
                assert (bundle / "explorer" / "licenses" / file).read_bytes() == notice, file
    # Each FMU and system is the one packaging wrote, in its standard's folder.
    for standard, packaged in (("fmi2", ROOT / "target" / "fmu"), ("fmi3", ROOT / "target" / "fmu" / "fmi3")):
        for file in FILES:
            assert (bundle / standard / file).read_bytes() == (packaged / file).read_bytes(), (standard, file)
        for fmu in (bundle / standard).glob("*.fmu"):
            assert root_attributes(fmu)["fmiVersion"] == {"fmi2": "2.0", "fmi3": "3.0"}[standard], fmu


def test_sha256sums_lists_every_file_and_each_checks_out(bundle):
    listed = sorted(line.split("  ", 1)[1] for line in (bundle / "SHA256SUMS").read_text().splitlines())
    files = sorted(
        str(p.relative_to(bundle)) for p in bundle.rglob("*") if p.is_file() and p.name != "SHA256SUMS"
    )
    assert listed == files
    check = subprocess.run(
        ["sha256sum", "-c", "--strict", "SHA256SUMS"], cwd=bundle, capture_output=True, text=True
    )
    assert check.returncode == 0, check.stdout + check.stderr
    site = len([p for p in SITE.rglob("*") if p.is_file()]) if SITE.is_dir() else 0
    licences = len(LICENCE_FILES) if site else 0
    assert check.stdout.count(": OK") == len(files) == 3 + 2 * len(FILES) + site + licences


def test_one_version_number_everywhere(bundle):
    """The workspace's version is every crate's, the Python package's and every FMU's."""
    members = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["members"]
    for member in members:
        package = tomllib.loads((ROOT / member / "Cargo.toml").read_text())["package"]
        assert package["version"] == {"workspace": True}, member
    python = tomllib.loads((ROOT / "python" / "pyproject.toml").read_text())["project"]["version"]
    assert python == VERSION
    import mrbd

    assert mrbd.__version__ == VERSION  # as installed in the venv
    for fmu in fmus(bundle):
        assert root_attributes(fmu)["version"] == VERSION, fmu


def test_every_fmu_names_its_author_copyright_and_license(bundle):
    for fmu in fmus(bundle):
        attributes = root_attributes(fmu)
        assert attributes["author"] == "mrbd-fmu contributors", fmu
        assert attributes["copyright"] == "Copyright (c) 2026 mrbd-fmu contributors", fmu
        assert attributes["license"] == "MIT", fmu


def test_every_fmu_has_its_icon_and_the_licences(bundle):
    license = (ROOT / "LICENSE").read_bytes()
    icons, notices = {}, {}
    for fmu in fmus(bundle):
        with zipfile.ZipFile(fmu) as archive:
            names = set(archive.namelist())
            icon = "terminalsAndIcons/icon.png" if fmu.parent.name == "fmi3" else "model.png"
            png = archive.read(icon)
            assert png[:8] == b"\x89PNG\r\n\x1a\n" and png[16:24] == (256).to_bytes(4, "big") * 2, fmu
            icons.setdefault(fmu.name, set()).add(png)
            assert archive.read("documentation/licenses/license.txt") == license, fmu
            if "documentation/licenses/third-party-licenses.html" in names:
                notices[fmu] = archive.read("documentation/licenses/third-party-licenses.html").decode()
    # One icon per model, the same in both standards.
    assert all(len(pngs) == 1 for pngs in icons.values()) and len({p for s in icons.values() for p in s}) == 6
    if not notices:
        pytest.skip(
            "the FMUs have no third-party notices: cargo-about was not installed at packaging "
            "(bash packaging/install_license_tool.sh)"
        )
    assert len(notices) == 2 * 6 and len(set(notices.values())) == 1, sorted(notices)
    text = next(iter(notices.values()))
    # nalgebra and its own dependencies are what the binary links from crates.io.
    for crate in ("nalgebra", "num-traits", "simba"):
        assert f"<li>{crate} " in text, crate
    assert "Permission is hereby granted" in text and "Apache License" in text


def expected_held(model, kind):
    """The outputs that hold in 1 s under the passive default: none of the bodies', the controller's and
    the coils' of the others. The full car has the same sine under both sides: in Co-Simulation (its own
    integrator) it does not roll at all. (Measured, both standards, both interfaces: MRBDPack4 holds its
    nine controller and coil outputs and moves every other, FullCarBody moves all 41.)"""
    if model in ("HalfCarBody", "FullCarBody"):
        return []
    if model == "MRBDFullCar":
        roll = FULL_CAR_ROLL if kind == "CoSimulation" else []
        return roll + FULL_CAR_CONTROLLER_OUTPUTS
    if model == "MRBDPack4":
        return FULL_CAR_CONTROLLER_OUTPUTS
    return CONTROLLER_OUTPUTS


def interfaces(fmu):
    md = read_model_description(str(fmu))
    return [
        kind
        for kind, present in (("CoSimulation", md.coSimulation), ("ModelExchange", md.modelExchange))
        if present is not None
    ]


def simulate(fmu, fmi_type):
    md = read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    columns = INPUTS[fmu.stem]
    return outputs, simulate_fmu(
        str(fmu),
        fmi_type=fmi_type,
        stop_time=STOP,
        output_interval=1e-2,
        output=outputs,
        input=signal(STOP, columns) if columns else None,
    )


@pytest.mark.parametrize("standard", ["fmi2", "fmi3"])
@pytest.mark.parametrize(
    "model", ["MRBDHalfCar", "MRBDPack", "HalfCarBody", "MRBDFullCar", "MRBDPack4", "FullCarBody"]
)
def test_each_bundled_fmu_simulates_as_the_packaged_one(bundle, standard, model):
    fmu = bundle / standard / f"{model}.fmu"
    packaged = ROOT / "target" / "fmu" / ("fmi3" if standard == "fmi3" else "") / f"{model}.fmu"
    assert fmu.is_file() and packaged.is_file(), (fmu, packaged)
    kinds = interfaces(fmu)
    assert kinds == ["CoSimulation", "ModelExchange"]
    for kind in kinds:
        outputs, ours = simulate(fmu, kind)
        _, reference = simulate(packaged, kind)
        assert ours["time"][-1] == pytest.approx(STOP)
        assert all(np.all(np.isfinite(ours[n])) for n in outputs), (fmu, kind)
        # Measured: in 1 s every output moves but the controller's and the coils', which hold under the
        # passive default (control.mode = passive, 1 A).
        held = [n for n in outputs if np.ptp(ours[n]) == 0 and not n.startswith("validity.")]  # counts: 0
        assert held == expected_held(model, kind), (fmu, kind, held)
        if model == "MRBDFullCar" and kind == "ModelExchange":
            # fmpy's CVode rolls the car by round-off only (measured: 3.6e-17 rad, 1.9e-14 rad/s2 at most).
            assert max(np.max(np.abs(ours[n])) for n in FULL_CAR_ROLL) < 2e-13
        differing = [n for n in outputs if not np.array_equal(ours[n], reference[n])]
        assert differing == [], (fmu, kind, differing)
