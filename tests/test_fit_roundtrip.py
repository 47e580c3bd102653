"""Round trip: fit loops at 1 A and 2 A with mrbd-fit, build an FMU with
`packaging --mre-params`, simulate it with fmpy. The fitted parameters must
be visible in the FMU (item description, documentation, a GUID of its own)
and used: the mount force equals the fitted law at every output point."""

import json
import subprocess
import zipfile

import numpy as np
import pytest

from conftest import ROOT
from mrbd import fit_reference as ref

# Neither is in Table 1.
SETS = [(1.0, (14.0, 0.65, 1.5, 2.1)), (2.0, (19.0, 1.0, 6.0, 1.6))]
N_PAD = 2  # mre.nPad's default


@pytest.fixture(scope="module")
def fitted_fmu(tmp_path_factory):
    d = tmp_path_factory.mktemp("fit_roundtrip")
    csv = ref.synthetic_csv(d / "rig_loops.csv", SETS, seed=11)
    exe = ref.mrbd_fit_command(ROOT)
    subprocess.run(
        [str(exe), "--seed", "1", "--quiet", "--no-plots", "--out", str(d / "fit.json"), str(csv)],
        check=True,
        capture_output=True,
    )
    fmu = d / "MRBDHalfCar.fmu"
    cmd = [
        "cargo",
        "run",
        "--release",
        "--quiet",
        "-p",
        "packaging",
        "--",
        "--mre-params",
        str(d / "fit.json"),
        "--out",
        str(fmu),
    ]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    return fmu, json.loads((d / "fit.json").read_text())


def si(fit):
    p = fit["parameters_si"]
    return p["k0_n_per_m"], p["c0_n_s_per_m"], p["alpha_n"], p["beta_per_m"]


def test_fitted_values_are_visible(fitted_fmu, model_description):
    from fmpy import read_model_description

    fmu, result = fitted_fmu
    md = read_model_description(str(fmu))
    assert md.guid != model_description.guid, "a fitted FMU must not pass for the default one"
    items = {
        i.name: i.description for t in md.typeDefinitions if t.name == "MreParameterSet" for i in t.items
    }
    assert items["optimized"].startswith("Fitted by mrbd-fit")
    assert "rig_loops.csv (fit.json, " in items["optimized"]
    html = zipfile.ZipFile(fmu).read("documentation/index.html").decode()
    assert "result file <code>fit.json</code>" in html
    for fit in result["fits"]:
        assert repr(fit["parameters_mm"]["k0_n_per_mm"]) in html
    binaries = [n for n in zipfile.ZipFile(fmu).namelist() if n.startswith("binaries/")]
    assert binaries == ["binaries/linux64/MRBDHalfCar.so"], "--mre-params builds linux64 only"


@pytest.mark.parametrize("current", [1.0, 2.0])
def test_fitted_values_are_used(fitted_fmu, current):
    from fmpy import simulate_fmu

    fmu, result = fitted_fmu
    fit = next(f for f in result["fits"] if f["current_a"] == current)
    r = simulate_fmu(
        str(fmu),
        stop_time=2.0,
        output_interval=2e-3,
        start_values={"speed": 30 / 3.6, "mount": 2, "mre.parameterSet": 1, "current": current},
        output=["mount.front.deflection", "mount.front.deflectionRate", "mount.front.force"],
    )
    d, dd, force = r["mount.front.deflection"], r["mount.front.deflectionRate"], r["mount.front.force"]
    assert np.max(np.abs(d)) > 1e-4, "the mount must move for this check to mean anything"

    def law(k0, c0, alpha, beta):
        return N_PAD * (k0 * d + c0 * dd + alpha * np.sinh(beta * d))

    scale = np.max(np.abs(force))
    # Measured: 2.0e-16 of the scale (rounding).
    assert np.max(np.abs(force - law(*si(fit)))) < 1e-12 * scale
    # Table 1's values would give another force: the fit is really what runs.
    table1 = {1.0: (18020.0, 713.0, 4.174, 1350.0), 2.0: (22096.0, 1063.0, 33.916, 648.0)}[current]
    assert np.max(np.abs(force - law(*table1))) > 0.02 * scale
