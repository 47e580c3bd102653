"""The FMI 3.0 FMUs under target/fmu/fmi3/ as an importer reads them: fmpy's
FMI 3.0 schema and validation, the archive layout, and every variable, unit,
start, array and dependency checked against the FMI 2.0 FMU of the same table
(read independently by fmpy) and against what the binary computes.

Everything here reads the XML; the behaviour behind the declared dependencies
is measured through the FMI 2.0 interface of the same binary, whose value
references the FMI 3.0 description keeps. Running the FMI 3.0 interface itself
is tests/test_fmi3_simulation.py's job.
"""

import ctypes
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model, FMU2Slave
from fmpy.validation import validate_fmu, validate_model_description

from mrbd import fmi_logging

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
FMI3_DIR = FMU_DIR / "fmi3"
MODELS = ("MRBDHalfCar", "MRBDPack", "HalfCarBody")
TIME_VR = 1_000_000  # modelDescription/src/fmi3.rs, TIME_VALUE_REFERENCE
ARRAYS = {"modes.frequency": 51, "modes.dampingRatio": 57}  # name: value reference of the first element
TYPES = {"Real": "Float64", "Integer": "Int32", "Enumeration": "Enumeration"}


def require(path):
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with bash validation/build_fmu.sh")
    return path


@pytest.fixture(scope="module", params=MODELS)
def name(request):
    return request.param


@pytest.fixture(scope="module")
def pair(name):
    """(FMI 2.0, FMI 3.0) model descriptions of one model, each fully validated by fmpy."""
    fmi2 = read_model_description(str(require(FMU_DIR / f"{name}.fmu")))
    fmi3 = read_model_description(
        str(require(FMI3_DIR / f"{name}.fmu")),
        validate=True,
        validate_variable_names=True,
        validate_model_structure=True,
    )
    return fmi2, fmi3


def by_vr(md):
    return {v.valueReference: v for v in md.modelVariables}


# --- fmpy's schema and validation ---


def test_fmpy_validates_every_fmi3_fmu_with_no_message(name):
    path = require(FMI3_DIR / f"{name}.fmu")
    md = read_model_description(
        str(path), validate=True, validate_variable_names=True, validate_model_structure=True
    )
    assert md.fmiVersion == "3.0"
    assert validate_model_description(md, validate_variable_names=True, validate_model_structure=True) == []
    # fmpy 0.3.32's validate_fmu checks the archive's paths and the XML (schema, names, structure),
    # not the binary: it already passes.
    assert validate_fmu(str(path)) == []


def test_the_schema_check_is_real(name, tmp_path):
    """A description that breaks fmi3ModelDescription.xsd is refused (what the test above relies on)."""
    from fmpy.model_description import ValidationError

    xml = zipfile.ZipFile(require(FMI3_DIR / f"{name}.fmu")).read("modelDescription.xml").decode()
    broken = tmp_path / "modelDescription.xml"
    broken.write_text(xml.replace('hasEventMode="false"', 'hasEventMode="no"'))
    with pytest.raises(ValidationError, match="hasEventMode"):
        read_model_description(str(broken), validate=True)


# --- the archive ---

# FMI 2.0 folder -> FMI 3.0 platform tuples (packaging/src/build.rs, PLATFORMS).
FMI3_FOLDERS = {
    "linux64": ["x86_64-linux"],
    "win64": ["x86_64-windows"],
    "aarch64-linux": ["aarch64-linux"],
    "darwin64": ["x86_64-darwin", "aarch64-darwin"],
}


def test_archive_layout_mirrors_the_fmi2_fmu(name):
    fmi2, fmi3 = (zipfile.ZipFile(require(d / f"{name}.fmu")) for d in (FMU_DIR, FMI3_DIR))
    fmi2_binaries = [n for n in fmi2.namelist() if n.startswith("binaries/")]
    assert f"binaries/linux64/{name}.so" in fmi2_binaries
    expected = set()
    for path in fmi2_binaries:
        _, platform, file = path.split("/")
        binary = fmi2.read(path)
        folders = FMI3_FOLDERS[platform]
        for folder in folders:
            fmi3_path = f"binaries/{folder}/{file}"
            expected.add(fmi3_path)
            if len(folders) == 1:
                assert fmi3.read(fmi3_path) == binary, f"{fmi3_path}: the same cdylib"
            else:
                # macOS: FMI 2.0's universal binary is made of FMI 3.0's thin ones, byte for byte.
                thin = fmi3.read(fmi3_path)
                assert (
                    binary[:4] == b"\xca\xfe\xba\xbe" and thin[:4] == b"\xcf\xfa\xed\xfe" and thin in binary
                ), fmi3_path
    assert {n for n in fmi3.namelist() if n.startswith("binaries/")} == expected
    # Documentation pages and reference results: the same, except index.html, which is per standard.
    shared = [
        n
        for n in fmi2.namelist()
        if (n.startswith("documentation/") and n != "documentation/index.html") or n.startswith("extra/")
    ]
    assert shared and all(fmi3.read(n) == fmi2.read(n) for n in shared)
    # The icon: FMI 2.0's model.png is FMI 3.0's terminalsAndIcons/icon.png, the same PNG.
    assert fmi3.read("terminalsAndIcons/icon.png") == fmi2.read("model.png")
    icons = {"model.png", "terminalsAndIcons/icon.png"}
    assert {n for n in fmi3.namelist() if not n.startswith("binaries/")} - icons == {
        n for n in fmi2.namelist() if not n.startswith("binaries/")
    } - icons
    if name == "MRBDHalfCar":
        assert "extra/org.fmi-standard.fmi-ls-ref/MRBDHalfCar_out.csv" in fmi3.namelist()


def test_documentation_names_every_fmi3_variable_and_speaks_fmi3(name, pair):
    _, fmi3 = pair
    html = zipfile.ZipFile(require(FMI3_DIR / f"{name}.fmu")).read("documentation/index.html").decode()
    for v in fmi3.modelVariables:
        assert f"<code>{v.name}</code>" in html, v.name
    assert "FMI 3.0 Model Exchange and Co-Simulation" in html and fmi3.instantiationToken in html
    assert "fmi2" not in html


# --- the variables against the FMI 2.0 description of the same table ---


def raw(name):
    from lxml import etree

    return etree.fromstring(zipfile.ZipFile(require(FMI3_DIR / f"{name}.fmu")).read("modelDescription.xml"))


def test_header_capabilities_and_token(name, pair):
    fmi2, fmi3 = pair
    assert fmi3.modelName == fmi2.modelName and fmi3.variableNamingConvention == "structured"
    assert fmi3.instantiationToken != fmi2.guid and len(fmi3.instantiationToken) == 38
    # The flags as written (fmpy 0.3.32 reads some FMI 3.0 flags into its FMI 2.0 names and
    # misses providesDirectionalDerivatives).
    root = raw(name)
    common = {
        "needsExecutionTool": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canGetAndSetFMUState": "true",
        "canSerializeFMUState": "true",
        "providesDirectionalDerivatives": "true",
        "providesAdjointDerivatives": "true",
        "providesPerElementDependencies": "false",
        "providesEvaluateDiscreteStates": "false",
        "modelIdentifier": name,
    }
    assert dict(root.find("ModelExchange").attrib) == {**common, "needsCompletedIntegratorStep": "true"}
    assert dict(root.find("CoSimulation").attrib) == {
        **common,
        "canHandleVariableCommunicationStepSize": "true",
        "maxOutputDerivativeOrder": "1",
        "providesIntermediateUpdate": "false",
        "mightReturnEarlyFromDoStep": "false",
        "canReturnEarlyAfterIntermediateUpdate": "false",
        "hasEventMode": "false",
    }
    assert root.find("ScheduledExecution") is None
    assert (
        fmi3.defaultExperiment.startTime,
        fmi3.defaultExperiment.stopTime,
        fmi3.defaultExperiment.stepSize,
        fmi3.defaultExperiment.tolerance,
    ) == (
        fmi2.defaultExperiment.startTime,
        fmi2.defaultExperiment.stopTime,
        fmi2.defaultExperiment.stepSize,
        fmi2.defaultExperiment.tolerance,
    )
    assert [(c.name, c.description.replace("fmi3", "fmi2")) for c in fmi3.logCategories] == [
        (c.name, c.description) for c in fmi2.logCategories
    ]
    units2 = {
        u.name: (u.baseUnit, [(d.name, d.factor) for d in u.displayUnits]) for u in fmi2.unitDefinitions
    }
    units3 = {
        u.name: (u.baseUnit, [(d.name, d.factor) for d in u.displayUnits]) for u in fmi3.unitDefinitions
    }
    assert {k: (repr(b), d) for k, (b, d) in units3.items()} == {
        k: (repr(b), d) for k, (b, d) in units2.items()
    }


def fmi3_of_fmi2(name, vr):
    """The FMI 3.0 value reference holding FMI 2.0 variable `vr`."""
    for array, first in ARRAYS.items():
        if name.startswith(array + "[") and first <= vr < first + 6:
            return first
    return vr


def test_every_fmi2_variable_is_there_under_its_reference(pair):
    fmi2, fmi3 = pair
    variables3 = by_vr(fmi3)
    covered = {}
    for v in fmi2.modelVariables:
        x = variables3[fmi3_of_fmi2(v.name, v.valueReference)]
        covered.setdefault(x.valueReference, []).append(v)
        assert x.type == TYPES[v.type], v.name
        for attribute in (
            "causality",
            "variability",
            "initial",
            "unit",
            "displayUnit",
            "description",
            "min",
            "max",
            "nominal",
        ):
            a, b = getattr(x, attribute), getattr(v, attribute)
            assert (None if b is None else str(b)) == (None if a is None else str(a)), (
                v.name,
                attribute,
                a,
                b,
            )
        if x.shape == ():
            assert x.name == v.name and str(x.start) == str(v.start), v.name
        if v.type == "Enumeration":
            assert x.declaredType.name == v.declaredType.name
            assert [(i.name, int(i.value)) for i in x.declaredType.items] == [
                (i.name, int(i.value)) for i in v.declaredType.items
            ]
        if v.derivative is not None:
            # FMI 3.0's derivative names the state by value reference (FMI 2.0: by index).
            assert x.derivative.valueReference == v.derivative.valueReference, v.name
    # Besides the FMI 2.0 variables there is only time.
    assert set(variables3) - set(covered) == {TIME_VR}
    for vr, rows in covered.items():
        x = variables3[vr]
        if len(rows) > 1:
            assert x.name in ARRAYS and ARRAYS[x.name] == vr and x.shape == (6,)
            assert [r.name for r in rows] == [f"{x.name}[{i}]" for i in range(1, 7)]
            assert [r.valueReference for r in rows] == list(range(vr, vr + 6))
            assert x.start is None and x.causality == "calculatedParameter"
        else:
            assert x.shape == () and x.name not in ARRAYS


def test_time_is_the_one_independent_variable(pair):
    _, fmi3 = pair
    independent = [v for v in fmi3.modelVariables if v.causality == "independent"]
    assert [(v.name, v.valueReference, v.type, v.variability, v.unit, v.start) for v in independent] == [
        ("time", TIME_VR, "Float64", "continuous", "s", None)
    ]
    assert TIME_VR > 1000 * len(fmi3.modelVariables)


def fmi2_dependencies(unknown):
    return None if unknown.dependencies is None else [d.valueReference for d in unknown.dependencies]


def test_model_structure_is_the_fmi2_one_plus_time_and_tunable_parameters(pair):
    fmi2, fmi3 = pair
    variables3 = by_vr(fmi3)
    assert [u.variable.valueReference for u in fmi3.outputs] == [
        u.variable.valueReference for u in fmi2.outputs
    ]
    # One state vector for both standards.
    assert [u.variable.valueReference for u in fmi3.derivatives] == [
        u.variable.valueReference for u in fmi2.derivatives
    ]
    assert fmi3.numberOfContinuousStates == len(fmi2.derivatives)
    for list2, list3 in ((fmi2.outputs, fmi3.outputs), (fmi2.derivatives, fmi3.derivatives)):
        for u2, u3 in zip(list2, list3):
            deps3 = fmi2_dependencies(u3)
            assert deps3 == sorted(deps3), "ascending"
            extra = set(deps3) - set(fmi2_dependencies(u2))
            assert set(fmi2_dependencies(u2)) <= set(deps3), u2.variable.name
            for d in extra:
                k = variables3[d]
                assert d == TIME_VR or (k.causality, k.variability) == ("parameter", "tunable"), (
                    u2.variable.name,
                    k.name,
                )
    initial2 = {}
    for u in fmi2.initialUnknowns:
        deps = sorted({fmi3_of_fmi2(variables3.get(d, u.variable).name, d) for d in fmi2_dependencies(u)})
        initial2.setdefault(fmi3_of_fmi2(u.variable.name, u.variable.valueReference), deps)
    initial3 = {u.variable.valueReference: fmi2_dependencies(u) for u in fmi3.initialUnknowns}
    assert initial3 == initial2
    assert len(fmi3.initialUnknowns) == len(initial3), "an array once"


# --- the declared dependencies against what the binary computes ---


def unknowns(fmi3):
    """FMI 3.0 value reference -> declared dependencies, for the Float64 outputs and the state
    derivatives (the Int32 validity.* counts are discrete: they change at events, with no dependency)."""
    return {
        u.variable.valueReference: set(fmi2_dependencies(u))
        for u in list(fmi3.outputs) + list(fmi3.derivatives)
        if u.variable.type == "Float64"
    }


MODES = {
    "MRBDHalfCar": [{"control.mode": c, "mount": m} for c in (1, 2, 3) for m in (1, 2)],
    "MRBDPack": [{"control.mode": c} for c in (1, 2, 3)],
    "HalfCarBody": [{}],
}
# Where the controller's tanh terms would saturate at the defaults (and hide a gain's effect).
UNSATURATED = {"control.boundaryLayer": 1.0, "control.epsilonH": 1e8}
MOVING_INPUTS = {
    "chassis.z": 0.01,
    "chassis.v": 0.05,
    "chassis.theta": 0.002,
    "chassis.omega": 0.01,
    "mount.front.currentCommand": 1.2,
    "mount.rear.currentCommand": 0.7,
    "pack.force": 300.0,
    "pack.moment": 50.0,
}


@pytest.fixture(scope="module")
def unzipped2(name, tmp_path_factory):
    return extract(str(require(FMU_DIR / f"{name}.fmu")), unzipdir=str(tmp_path_factory.mktemp(f"{name}2")))


def test_tunable_parameter_dependencies_are_exactly_what_moves_the_values(name, pair, unzipped2):
    """Each tunable parameter, changed by 0.1 % at a communication point of the
    FMI 2.0 Co-Simulation FMU (whose values act at once), changes exactly the
    outputs and state derivatives whose FMI 3.0 dependencies list it: in at
    least one control mode and mount, and no other."""
    fmi2, fmi3 = pair
    variables2 = {v.name: v for v in fmi2.modelVariables}
    declared = unknowns(fmi3)
    tunable = [v for v in fmi2.modelVariables if v.causality == "parameter" and v.variability == "tunable"]
    observed = {vr: set() for vr in declared}
    refs = sorted(declared)
    for k, mode in enumerate(MODES[name]):
        fmu = FMU2Slave(
            guid=fmi2.guid, unzipDirectory=unzipped2, modelIdentifier=name, instanceName=f"tunable{k}"
        )
        fmu.instantiate(callbacks=fmi_logging.callbacks())
        try:
            fmu.setupExperiment(startTime=0.0)
            for n, value in {**mode, **UNSATURATED, **MOVING_INPUTS}.items():
                v = variables2.get(n)
                if v is not None and v.causality in ("input", "parameter"):
                    if v.type in ("Enumeration", "Integer"):
                        fmu.setInteger([v.valueReference], [int(value)])
                    else:
                        fmu.setReal([v.valueReference], [float(value)])
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            for i in range(60):
                fmu.doStep(currentCommunicationPoint=i * 0.01, communicationStepSize=0.01)
            base = np.array(fmu.getReal(refs))
            for p in tunable:
                p0 = fmu.getReal([p.valueReference])[0]
                fmu.setReal([p.valueReference], [p0 * 0.999])
                moved = np.array(fmu.getReal(refs)) != base
                fmu.setReal([p.valueReference], [p0])
                assert np.array_equal(np.array(fmu.getReal(refs)), base), (
                    f"{p.name}: restoring it restores the values"
                )
                for vr, m in zip(refs, moved):
                    if m:
                        observed[vr].add(p.valueReference)
        finally:
            fmu.terminate()
            fmu.freeInstance()
    tunable_vrs = {p.valueReference for p in tunable}
    names = by_vr(fmi3)
    wrong = {
        names[vr].name: (
            sorted(names[d].name for d in declared[vr] & tunable_vrs),
            sorted(names[d].name for d in seen),
        )
        for vr, seen in observed.items()
        if declared[vr] & tunable_vrs != seen
    }
    assert wrong == {}, "declared vs moved"
    if name != "HalfCarBody":
        assert sum(len(s) for s in observed.values()) > 20, "the perturbations move something"


def test_time_dependencies_are_exactly_what_moves_with_time(name, pair, unzipped2):
    """fmi2SetTime alone (same states, same inputs) in the FMI 2.0 Model
    Exchange FMU changes exactly the outputs and derivatives whose FMI 3.0
    dependencies list time, before and after the rear tyre's entry."""
    fmi2, fmi3 = pair
    declared = unknowns(fmi3)
    refs = sorted(declared)
    nx = len(fmi2.derivatives)
    fmu = FMU2Model(guid=fmi2.guid, unzipDirectory=unzipped2, modelIdentifier=name, instanceName="time")
    fmu.instantiate(callbacks=fmi_logging.callbacks())
    moved = np.zeros(len(refs), dtype=bool)
    rng = np.random.default_rng(14)
    x = rng.normal(scale=1e-3, size=nx)
    xp = x.ctypes.data_as(ctypes.POINTER(ctypes.c_double))

    def values_at(t):
        fmu.setTime(t)
        fmu.setContinuousStates(xp, nx)
        return np.array(fmu.getReal(refs))

    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        _, _, _, _, defined, event = fmu.newDiscreteStates()
        fmu.enterContinuousTimeMode()
        before = event if defined else 1.0
        moved |= values_at(0.3 * before) != values_at(0.6 * before)
        if defined:
            fmu.setTime(event)
            fmu.enterEventMode()
            while fmu.newDiscreteStates()[0]:
                pass
            fmu.enterContinuousTimeMode()
            moved |= values_at(event + 0.1) != values_at(event + 0.2)
    finally:
        fmu.terminate()
        fmu.freeInstance()
    names = by_vr(fmi3)
    expected = {names[vr].name for vr in refs if TIME_VR in declared[vr]}
    assert {names[vr].name for vr, m in zip(refs, moved) if m} == expected
    assert bool(expected) == (name != "MRBDPack"), "the pack has no road"


# --- the FMI 3.0 system file ---


def test_the_fmi3_systems_hold_the_fmi3_fmus_with_the_fmi2_connectors():
    from fmpy.ssp.ssd import read_ssd, validate_tree
    from lxml import etree

    for file in ("MRBDSystem.ssp", "MRBDSystemME.ssp"):
        fmi2, fmi3 = (zipfile.ZipFile(require(d / file)) for d in (FMU_DIR, FMI3_DIR))
        root = etree.fromstring(fmi3.read("SystemStructure.ssd"))
        validate_tree(root, "SystemStructureDescription.xsd")
        assert read_ssd(str(FMI3_DIR / file)).version == "1.0"
        for fmu in ("HalfCarBody", "MRBDPack"):
            assert fmi3.read(f"resources/{fmu}.fmu") == (FMI3_DIR / f"{fmu}.fmu").read_bytes()
        system = [fmi.read("SystemStructure.ssd").decode() for fmi in (fmi2, fmi3)]
        assert [s[s.index("<ssd:System ") :] for s in system][0] == [
            s[s.index("<ssd:System ") :] for s in system
        ][1]


def test_omsimulator_finds_no_algebraic_loop_with_the_fmi3_dependencies():
    """The graph of test_system_files.py over the FMI 3.0 lists (value
    references; time and the parameters are sources nothing drives)."""
    from support.system_files import CONNECTIONS, algebraic_loops

    edges = [(f"{a}.{b}", f"{c}.{d}") for a, b, c, d in CONNECTIONS]
    for fmu in ("HalfCarBody", "MRBDPack"):
        md = read_model_description(str(require(FMI3_DIR / f"{fmu}.fmu")))
        for unknown in list(md.outputs) + list(md.initialUnknowns):
            edges += [(f"{fmu}.{d.name}", f"{fmu}.{unknown.variable.name}") for d in unknown.dependencies]
    assert any(e[0] == "HalfCarBody.time" for e in edges)
    assert algebraic_loops(edges) == []
