"""docs/ says what the packaged FMU does: the parameter table's defaults and
units are the FMU's, the MRE coefficients are the ones its mount force law
uses, the schematic is what its script draws from the FMU's geometry, and
nothing in the repository points outside it."""

import importlib.util
import re
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import least_squares

from mrbd.fmu_driver import Driver

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def table_rows(markdown, first_cell=r"`[^`]+`"):
    """Cells of the Markdown table rows whose first cell matches `first_cell`."""
    rows = []
    for line in markdown.splitlines():
        if line.startswith("|") and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if re.fullmatch(first_cell, cells[0]):
                rows.append(cells)
    return rows


def si(unit):
    """A docs unit in the XML's spelling: kg·m² -> kg.m2."""
    return unit.replace("·", ".").replace("²", "2")


def test_every_parameter_is_in_the_table_with_the_fmus_default_and_unit(model_description):
    rows = {cells[0].strip("`"): cells for cells in table_rows((DOCS / "parameters.md").read_text())}
    parameters = [v for v in model_description.modelVariables if v.causality == "parameter"]
    assert len(parameters) > 30
    missing = [v.name for v in parameters if v.name not in rows]
    assert missing == [], f"parameters.md lacks {missing}"
    wrong = []
    for v in parameters:
        cells = rows[v.name]
        documented = float(cells[2].split()[0])
        if documented != pytest.approx(float(v.start), rel=1e-5, abs=1e-12):
            wrong.append(f"{v.name}: docs {cells[2]}, FMU {v.start}")
        if v.unit and si(cells[3]) != v.unit:
            wrong.append(f"{v.name}: docs unit {cells[3]!r}, FMU {v.unit!r}")
    assert wrong == [], wrong


@pytest.fixture(scope="module")
def pack():
    """MRBDPack, whose mount force is a direct function of the chassis inputs."""
    import fmpy

    path = ROOT / "target" / "fmu" / "MRBDPack.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with bash validation/build_fmu.sh")
    with tempfile.TemporaryDirectory(prefix="mrbd_docs_") as tmp:
        d = Driver(
            fmpy.extract(str(path), unzipdir=tmp), fmpy.read_model_description(str(path)), name="docs-pack"
        )
        d.initialize({"current": 1.0})
        yield d
        d.free()


def mount_force(pack, deflection, rate=0.0):
    """Front mount force [N] with the battery at rest and the chassis at `deflection` [m]."""
    pack.set_values({"chassis.z": deflection, "chassis.theta": 0.0, "chassis.v": rate, "chassis.omega": 0.0})
    return pack.get(["mount.front.force"])[0]


@pytest.mark.parametrize("current", [1.0, 2.0])
def test_the_mre_table_is_what_the_fmus_mount_force_law_uses(pack, current):
    """k0, c0, α, β identified from the FMU's own force-deflection curve equal parameters.md."""
    rows = [
        c
        for c in table_rows((DOCS / "parameters.md").read_text(), r"`optimized` \(default\)")
        if c[1] == f"{current:g} A"
    ]
    assert len(rows) == 1, rows
    k0, c0, alpha, beta = (float(x) for x in rows[0][2:6])
    pack.set_values({"current": current})
    n_pad = 2
    deflections = np.linspace(-6e-3, 6e-3, 25)
    forces = np.array([mount_force(pack, d) for d in deflections]) / n_pad
    fit = least_squares(
        lambda p: p[0] * deflections + p[1] * np.sinh(p[2] * deflections) - forces,
        x0=[0.8 * k0, 1.5 * alpha, 0.8 * beta],
        x_scale=[k0, alpha, beta],
    )
    viscous = (mount_force(pack, 0.0, rate=1e-3) - mount_force(pack, 0.0)) / 1e-3 / n_pad
    # Measured: the identified values equal the table to 2.4e-14 (the FMU's sinh is exact to
    # 1e-16; the fit's stopping rule decides the last digits, hence 1e-12), the viscous
    # coefficient exactly.
    assert fit.x == pytest.approx([k0, alpha, beta], rel=1e-12)
    assert viscous == pytest.approx(c0, rel=1e-12)


def test_the_current_rule_table_is_the_references_rule():
    from mrbd import reference as reference_model

    rows = table_rows((DOCS / "mre-mount.md").read_text(), r"[0-9.]+")
    assert [float(r[0]) for r in rows] == [0, 0.5, 1, 1.5, 2]
    for cells in rows:
        documented = [float(c.replace(" ", "")) for c in cells[1:6]]
        p = reference_model.mre_params("optimized", float(cells[0]))
        expected = [p["k0"], p["c0"], p["alpha"], p["beta"], p["k0"] + p["alpha"] * p["beta"]]
        # The page rounds to the unit (N/m, N·s/m, 1/m) and to 1e-3 N for α.
        assert documented == pytest.approx(expected, abs=0.6), cells


def load_drawing():
    spec = importlib.util.spec_from_file_location("draw_half_car", DOCS / "figures" / "draw_half_car.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_schematic_is_drawn_to_the_fmus_geometry(model_description):
    drawing = load_drawing()
    start = {v.name: float(v.start) for v in model_description.modelVariables if v.causality == "parameter"}
    drawn = {
        "l_f": drawing.L_F,
        "l_r": drawing.L_R,
        "r_f": drawing.R_F,
        "r_r": drawing.R_R,
        "r_1": drawing.R_1,
        "r_2": drawing.R_2,
    }
    assert drawn == {k: start[f"vehicle.{k}"] for k in drawn}


def test_the_committed_schematic_is_what_the_script_draws(tmp_path):
    drawing = load_drawing()
    out = tmp_path / "half_car.svg"
    drawing.draw(out)
    committed = (DOCS / "figures" / "half_car.svg").read_text()
    assert out.read_text() == committed, (
        "run .venv/bin/python docs/figures/draw_half_car.py and commit the SVG"
    )
    # The lever arms and sign conventions the pages refer to are labelled.
    for label in (
        "$l_f$",
        "$l_r$",
        "$r_f$",
        "$r_r$",
        "$r_1$",
        "$r_2$",
        r"$\theta_s$",
        r"$\theta_b$",
        "$z_s$",
        "$z_b$",
        "nose-down",
        "$x$ forward",
        "$z$ up",
    ):
        assert label in committed, label


def test_nothing_in_the_repository_points_outside_it():
    files = subprocess.run(
        ["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    outside = ["../" + "shared", "/work/" + "shared", "model" + "-spec"]
    hits = []
    for name in files:
        path = ROOT / name
        if path.suffix in (".png", ".svg", ".fmu", ".lock") or not path.is_file():
            continue
        text = path.read_text(errors="replace")
        hits += [f"{name}: {o}" for o in outside if o in text]
    assert hits == [], hits
