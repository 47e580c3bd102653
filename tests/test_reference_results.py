"""The reference results shipped inside the FMU (FMI-LS-REF): present,
described by the manifest, and reproduced by the FMU itself through fmpy."""

import csv
import io
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

FOLDER = "extra/org.fmi-standard.fmi-ls-ref"


def read_reference(fmu_path):
    text = zipfile.ZipFile(fmu_path).read(f"{FOLDER}/MRBDHalfCar_out.csv").decode()
    rows = list(csv.reader(io.StringIO(text)))
    data = np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(rows[0])}


def test_manifest_names_the_reference_csv(fmu_path):
    root = ET.fromstring(zipfile.ZipFile(fmu_path).read(f"{FOLDER}/fmi-ls-manifest.xml"))
    ns = "{http://fmi-standard.org/fmi-ls-manifest}"
    assert root.tag == "fmiReferences"
    assert root.get(f"{ns}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
    related = root.findall("Related")
    assert [r.get("source") for r in related] == ["MRBDHalfCar_out.csv"]
    assert validate_fmu(str(fmu_path)) == []


def test_the_fmu_reproduces_its_shipped_reference_results(fmu_path, model_description):
    ref = read_reference(fmu_path)
    outputs = [v.name for v in model_description.modelVariables if v.causality == "output"]
    # Every output the reference covers (chassis.v, battery.omega and the
    # deflection rates are FMU extras it does not write).
    compared = [n for n in outputs if n in ref]
    assert len(compared) >= 19 and ref["time"][-1] == 20.0 and len(ref["time"]) == 2001
    de = model_description.defaultExperiment
    result = simulate_fmu(
        str(fmu_path), stop_time=float(de.stopTime), output_interval=float(de.stepSize), output=compared
    )
    every_tenth = result[::10]
    # Measured: equal.
    np.testing.assert_allclose(every_tenth["time"], ref["time"], rtol=0, atol=1e-12)
    for name in compared:
        peak = np.max(np.abs(ref[name]))
        error = np.max(np.abs(every_tenth[name] - ref[name]))
        # Measured: at most 1.2e-8 of the peak.
        assert error <= 1.5e-7 * peak, f"{name}: {error / peak:.2e} of peak"
