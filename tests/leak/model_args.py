"""The model-specific arguments of the leak drivers, from an FMU's modelDescription.xml, one a line:
FMI 2.0: GUID, number of continuous states, the Real outputs' value references (comma-separated);
FMI 3.0: instantiation token, number of continuous states, the Float64 outputs' value references,
modes.frequency's (- for a model without it), battery.a's and the front (front-left) road input's value
reference.

Usage: python model_args.py FMU"""

import re
import sys
import xml.etree.ElementTree as ET
import zipfile


def fmi2(root):
    outputs = [
        v.get("valueReference")
        for v in root.iter("ScalarVariable")
        if v.get("causality") == "output" and v.find("Real") is not None
    ]
    nx = len(root.find("ModelStructure").find("Derivatives"))
    return [root.get("guid"), str(nx), ",".join(outputs)]


def fmi3(root):
    variables = root.find("ModelVariables")
    vr = {v.get("name"): v.get("valueReference") for v in variables}
    outputs = [v.get("valueReference") for v in variables.iter("Float64") if v.get("causality") == "output"]
    nx = len(root.find("ModelStructure").findall("ContinuousStateDerivative"))
    road = vr.get("road.front.z", vr.get("road.frontLeft.z"))
    return [
        root.get("instantiationToken"),
        str(nx),
        ",".join(outputs),
        vr.get("modes.frequency", "-"),
        vr["battery.a"],
        road,
    ]


if __name__ == "__main__":
    xml = zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode()
    root = ET.fromstring(xml)
    version = re.match(r"\d", root.get("fmiVersion")).group(0)
    print("\n".join(fmi2(root) if version == "2" else fmi3(root)))
