"""The arguments of the leak drivers that depend on the model, from an FMU's modelDescription.xml, one
a line:
FMI 2.0: GUID, number of continuous states, the Real outputs' value references (comma-separated), the
time events per cycle (1: the rear tyres' entry onto the road; 0 for MRBDPack4, which has no road);
FMI 3.0: instantiation token, number of continuous states, the Float64 outputs' value references,
modes.frequency's (- for a model without it), an acceleration's (battery.a, the body's chassis.a) and an
input's value reference (the front or front-left road, the pack's front-left attachment point, the
body's front-left pad force), the time events per cycle.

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
    return [root.get("guid"), str(nx), ",".join(outputs), events_per_cycle(root.iter("ScalarVariable"))]


def events_per_cycle(variables):
    """1 for a model with a road (the rear tyres' entry is a time event), else 0."""
    return "1" if any(v.get("name") == "road.profile" for v in variables) else "0"


def fmi3(root):
    variables = root.find("ModelVariables")
    vr = {v.get("name"): v.get("valueReference") for v in variables}
    outputs = [v.get("valueReference") for v in variables.iter("Float64") if v.get("causality") == "output"]
    nx = len(root.find("ModelStructure").findall("ContinuousStateDerivative"))
    inputs = {v.get("name") for v in variables.iter("Float64") if v.get("causality") == "input"}
    wanted = ("road.front.z", "road.frontLeft.z", "attachment.frontLeft.z", "pack.frontLeft.force")
    return [
        root.get("instantiationToken"),
        str(nx),
        ",".join(outputs),
        vr.get("modes.frequency", "-"),
        vr.get("battery.a", vr.get("chassis.a")),
        next(vr[n] for n in wanted if n in inputs),
        events_per_cycle(variables),
    ]


if __name__ == "__main__":
    xml = zipfile.ZipFile(sys.argv[1]).read("modelDescription.xml").decode()
    root = ET.fromstring(xml)
    version = re.match(r"\d", root.get("fmiVersion")).group(0)
    print("\n".join(fmi2(root) if version == "2" else fmi3(root)))
