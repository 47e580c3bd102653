"""The order of <ModelVariables> in every packaged FMU, both standards: every
continuous state is listed before its derivative (importers assume it:
OMSimulator's Python API fails with an IndexError otherwise), the value
references are the variable table's (only a derivative that came before its
state has moved, to right after it), and the FMI 2.0 <ModelStructure>
indices are positions in this listing. Read from the raw XML, as an importer
that indexes the list would."""

import zipfile
from pathlib import Path

import pytest
from lxml import etree

FMU_DIR = Path(__file__).resolve().parents[1] / "target" / "fmu"
FMUS = sorted(FMU_DIR.glob("*.fmu")) + sorted((FMU_DIR / "fmi3").glob("*.fmu"))


def variables_of(fmu):
    md = etree.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    listed = [v for v in md.find("ModelVariables") if isinstance(v.tag, str)]
    return md, listed


def state_positions(md, listed):
    """(state position, derivative position) of every continuous state, 0-based."""
    if md.get("fmiVersion") == "2.0":
        return [
            (int(v[0].get("derivative")) - 1, k)
            for k, v in enumerate(listed)
            if v[0].tag == "Real" and v[0].get("derivative")
        ]
    position = {int(v.get("valueReference")): k for k, v in enumerate(listed)}
    return [(position[int(v.get("derivative"))], k) for k, v in enumerate(listed) if v.get("derivative")]


def test_every_fmu_is_here():
    # The six FMUs in both standards (the FMI 3.0 ones under fmi3/).
    names = ("FullCarBody", "HalfCarBody", "MRBDFullCar", "MRBDHalfCar", "MRBDPack", "MRBDPack4")
    assert [(f.parent.name, f.stem) for f in FMUS] == [(d, n) for d in ("fmu", "fmi3") for n in names], FMUS


@pytest.mark.parametrize("fmu", FMUS, ids=[f"{f.parent.name}-{f.stem}" for f in FMUS])
def test_every_state_is_listed_before_its_derivative(fmu):
    md, listed = variables_of(fmu)
    pairs = state_positions(md, listed)
    assert pairs, f"{fmu.name} declares no continuous state"
    late = [(listed[s].get("name"), listed[d].get("name")) for s, d in pairs if not s < d]
    assert late == [], late


@pytest.mark.parametrize("fmu", FMUS, ids=[f"{f.parent.name}-{f.stem}" for f in FMUS])
def test_only_derivatives_that_came_before_their_state_moved(fmu):
    """The value references are the table's rows: in listing order they ascend,
    except for a derivative moved to right after its state (and FMI 3.0's time)."""
    md, listed = variables_of(fmu)
    refs = [int(v.get("valueReference")) for v in listed]
    state_of = {d: s for s, d in state_positions(md, listed)}
    moved = {d for d, s in state_of.items() if refs[d] < refs[s]}
    assert all(state_of[d] == d - 1 for d in moved), [listed[d].get("name") for d in moved]
    # FMI 3.0's independent variable `time` comes first, under its own reference.
    stayed = [r for k, r in enumerate(refs) if k not in moved and listed[k].get("causality") != "independent"]
    assert stayed == sorted(stayed) and len(set(refs)) == len(refs)


@pytest.mark.parametrize(
    "fmu",
    [f for f in FMUS if variables_of(f)[0].get("fmiVersion") == "2.0"],
    ids=lambda f: f"{f.parent.name}-{f.stem}",
)
def test_fmi2_model_structure_indices_are_positions_in_the_listing(fmu):
    md, listed = variables_of(fmu)
    structure = md.find("ModelStructure")

    def indices(section):
        return [int(u.get("index")) for u in structure.find(section).findall("Unknown")]

    outputs = [k + 1 for k, v in enumerate(listed) if v.get("causality") == "output"]
    assert indices("Outputs") == outputs
    assert all(listed[i - 1][0].get("derivative") for i in indices("Derivatives"))
    initial = indices("InitialUnknowns")
    assert initial == sorted(set(initial)), "InitialUnknowns ascend by index (FMI 2.0, 2.2.8)"
    for unknown in structure.iter("Unknown"):
        deps = [int(j) for j in (unknown.get("dependencies") or "").split()]
        assert all(1 <= j <= len(listed) for j in deps) and deps == sorted(deps), unknown.get("index")
