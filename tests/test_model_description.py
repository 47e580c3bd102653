"""The packaged .fmu as an importer sees it: archive layout, modelDescription
contents, the exported C symbols and the published interface contract."""

import ctypes
import re
import zipfile
from datetime import datetime

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from support.exports import FMI2_FUNCTIONS, FMI3_FUNCTIONS

# The contract with users (issue 2): name -> (type, unit, display unit, start, variability).
PARAMETERS = {
    "speed": ("Real", "m/s", "km/h", 20 / 3.6, "fixed"),
    "current": ("Real", "A", None, 2.0, "tunable"),
    "mount": ("Enumeration", None, None, 2, "fixed"),
    "mre.parameterSet": ("Enumeration", None, None, 1, "fixed"),
    "mre.nPad": ("Integer", None, None, 2, "fixed"),
    "road.amplitude": ("Real", "m", "mm", 0.035, "fixed"),
    "road.wavelength": ("Real", "m", None, 2.0, "fixed"),
}
VEHICLE = "m_s m_u1 m_u2 m_b I_s I_b l_f l_r r_f r_r r_1 r_2 k_s1 k_s2 c_s1 c_s2 k_t1 k_t2 c_t1 c_t2".split()
OUTPUTS = """battery.z battery.v battery.a battery.theta chassis.z chassis.a chassis.theta
wheel.front.z wheel.rear.z road.front.height road.rear.height mount.front.deflection mount.rear.deflection
mount.front.force mount.rear.force mount.front.current mount.rear.current mount.power mount.energy""".split()


def test_fmpy_validation_reports_no_problems(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_archive_layout(fmu_path):
    names = set(zipfile.ZipFile(fmu_path).namelist())
    assert {"modelDescription.xml", "binaries/linux64/MRBDHalfCar.so", "documentation/index.html"} <= names


def test_all_44_fmi2_and_75_fmi3_functions_are_exported(unzipdir):
    lib = ctypes.CDLL(f"{unzipdir}/binaries/linux64/MRBDHalfCar.so")
    missing = [f for f in FMI2_FUNCTIONS if not hasattr(lib, f)]
    assert len(FMI2_FUNCTIONS) == 44 and len(FMI3_FUNCTIONS) == 75
    assert missing == [] and [f for f in FMI3_FUNCTIONS if not hasattr(lib, f)] == []


def test_header_and_default_experiment(model_description):
    md = model_description
    assert md.fmiVersion == "2.0"
    assert md.variableNamingConvention == "structured"
    assert md.coSimulation.modelIdentifier == "MRBDHalfCar"
    assert md.modelExchange.modelIdentifier == "MRBDHalfCar"
    assert md.numberOfEventIndicators == 2  # the tyres' contact indicators
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 20.0, 1e-3)
    # xs:dateTime, here always in UTC.
    assert re.fullmatch(r"\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}Z", md.generationDateAndTime)
    datetime.strptime(md.generationDateAndTime, "%Y-%m-%dT%H:%M:%SZ")
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}", md.guid)


def test_capability_flags_match_what_the_binary_does(model_description, make_instance, unzipdir):
    """Each flag the XML declares, then the call it promises, on the binary."""
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Model

    cs, me = model_description.coSimulation, model_description.modelExchange
    vr = {v.name: v.valueReference for v in model_description.modelVariables}
    # canBeInstantiatedOnlyOncePerProcess="false": two instances at once.
    assert not cs.canBeInstantiatedOnlyOncePerProcess and not me.canBeInstantiatedOnlyOncePerProcess
    d, other = make_instance("flags"), make_instance("flags-2")
    d.initialize({"road.source": 2})
    other.initialize()
    # canHandleVariableCommunicationStepSize: steps of 1 ms, 3.7 ms and 0.2 ms.
    assert cs.canHandleVariableCommunicationStepSize
    for h in (1e-3, 3.7e-3, 0.2e-3):
        d.step(h)  # fmpy raises unless fmi2OK (so never fmi2Pending: canRunAsynchronuously="false")
    assert not cs.canRunAsynchronuously
    # canGetAndSetFMUstate, canSerializeFMUstate: a state round trip through bytes.
    assert cs.canGetAndSetFMUstate and me.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate and me.canSerializeFMUstate
    state = d.fmu.getFMUstate()
    restored = d.fmu.deSerializeFMUstate(d.fmu.serializeFMUstate(state))
    d.fmu.setFMUstate(restored)
    d.fmu.freeFMUstate(state)
    d.fmu.freeFMUstate(restored)
    # canInterpolateInputs: input derivatives are taken.
    assert cs.canInterpolateInputs
    d.fmu.setRealInputDerivatives([vr["road.front.z"]], [1], [0.01])
    # providesDirectionalDerivative: d battery.a / d road.front.z, non-zero (the tyre force).
    assert cs.providesDirectionalDerivative and me.providesDirectionalDerivative
    assert d.fmu.getDirectionalDerivative([vr["wheel.front.a"]], [vr["road.front.z"]], [1.0])[0] > 0
    # maxOutputDerivativeOrder="1": first derivatives are given, second ones refused.
    assert cs.maxOutputDerivativeOrder == 1
    d.fmu.getRealOutputDerivatives([vr["battery.z"]], [1])
    with pytest.raises(FMICallException):
        d.fmu.getRealOutputDerivatives([vr["battery.z"]], [2])
    # Model Exchange: needsCompletedIntegratorStep="true": the validity monitors watch
    # each accepted step (the physics does not need it: tests/test_model_exchange.py
    # integrates without it); its states can be got and set like Co-Simulation's.
    assert me.needsCompletedIntegratorStep
    m = FMU2Model(
        guid=model_description.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=me.modelIdentifier,
        instanceName="flags-me",
    )
    m.instantiate()
    try:
        m.setupExperiment(startTime=0.0)
        m.enterInitializationMode()
        m.exitInitializationMode()
        m.newDiscreteStates()
        m.enterContinuousTimeMode()
        m.setFMUstate(m.getFMUstate())
        nx = model_description.numberOfContinuousStates
        dx = (ctypes.c_double * nx)()
        m.getDerivatives(dx, nx)
        assert np.all(np.isfinite(np.array(dx)))
    finally:
        m.freeInstance()


def test_public_interface_contract(model_description):
    v = {x.name: x for x in model_description.modelVariables}
    for name, (kind, unit, display, start, variability) in PARAMETERS.items():
        x = v[name]
        assert (x.type, x.causality, x.variability) == (kind, "parameter", variability), name
        assert x.unit == unit and x.displayUnit == display, name
        assert float(x.start) == pytest.approx(start, rel=1e-15), name
    assert float(v["speed"].min) == 0.0
    assert (float(v["current"].min), float(v["current"].max)) == (0.0, 2.0)
    mount_items = {i.name: int(i.value) for i in v["mount"].declaredType.items}
    assert mount_items == {"bolted": 1, "mre": 2}
    set_items = {i.name: int(i.value) for i in v["mre.parameterSet"].declaredType.items}
    assert set_items == {"optimized": 1, "yu2016": 2, "paper_units": 3}
    for name in VEHICLE:
        x = v[f"vehicle.{name}"]
        assert (x.causality, x.variability, x.type) == ("parameter", "fixed", "Real"), name
    assert float(v["vehicle.I_s"].start) == pytest.approx(850 * 1.13 * 1.12, rel=1e-15)
    assert float(v["vehicle.I_b"].start) == pytest.approx(200 * (1.5**2 + 0.2**2) / 12, rel=1e-15)
    for name in OUTPUTS:
        x = v[name]
        assert (x.causality, x.variability, x.type) == ("output", "continuous", "Real"), name


def test_every_variable_is_described_and_every_real_has_a_defined_unit(model_description):
    units = {u.name: u for u in model_description.unitDefinitions}
    for x in model_description.modelVariables:
        assert x.description, x.name
        # control.sigma2 multiplies a regressor of mixed units: it has none.
        if x.type == "Real" and x.name not in ("solver.tolerance", "control.sigma2"):
            assert x.unit in units, x.name
        if x.displayUnit:
            assert x.displayUnit in [d.name for d in units[x.unit].displayUnits], x.name
    km_h = [d for d in units["m/s"].displayUnits if d.name == "km/h"][0]
    assert km_h.factor == 3.6


def test_model_structure_lists_every_output_and_initial_unknown(model_description):
    variables = model_description.modelVariables
    outputs = [x for x in variables if x.causality == "output"]
    calculated = [x for x in variables if x.causality == "calculatedParameter"]
    listed = [u.variable for u in model_description.outputs]
    assert listed == outputs
    assert len(calculated) == 14  # the 12 modal results and the two static tyre loads
    # The 20 continuous states of the MRBD half-car (6 DOF positions and
    # velocities, the dissipated energy, the controller's rho_hat, g_hat[1..4]
    # and two coil currents), each with its derivative.
    states = {d.variable.derivative.name for d in model_description.derivatives}
    assert len(model_description.derivatives) == 20 and len(states) == 20
    for name in (
        "battery.z",
        "battery.v",
        "chassis.theta",
        "wheel.front.v",
        "mount.energy",
        "control.rhoHat",
    ):
        assert name in states
    derivative = {d.variable.derivative.name: d.variable.name for d in model_description.derivatives}
    assert derivative["battery.v"] == "battery.a" and derivative["mount.energy"] == "mount.power"
    expected = {x.name for x in outputs + calculated} | states | set(derivative.values())
    assert {u.variable.name for u in model_description.initialUnknowns} == expected
    # Direct feedthrough from the inputs: the road heights and the wheel
    # accelerations from the road inputs (a road height moves with its
    # velocity input inside a step), the road velocities from the velocity
    # inputs, the current commands from the command inputs.
    fed = {}
    for u in model_description.outputs:
        inputs = sorted(d.name for d in u.dependencies if d.causality == "input")
        if inputs:
            fed[u.variable.name] = inputs
    assert fed == {
        "road.front.height": ["road.front.v", "road.front.z"],
        "road.rear.height": ["road.rear.v", "road.rear.z"],
        "wheel.front.a": ["road.front.v", "road.front.z"],
        "wheel.rear.a": ["road.rear.v", "road.rear.z"],
        "road.front.heightRate": ["road.front.v"],
        "road.rear.heightRate": ["road.rear.v"],
        "control.front.currentCommand": ["mount.front.currentCommand"],
        "control.rear.currentCommand": ["mount.rear.currentCommand"],
    }
    # At initialisation the knowns are the inputs and the parameters.
    initial = {u.variable.name: {d.name for d in u.dependencies} for u in model_description.initialUnknowns}
    assert "vehicle.m_b" in initial["battery.a"] and "road.front.z" in initial["road.front.height"]
    assert not {"battery.z", "battery.v"} & initial["battery.a"]


def test_documentation_covers_every_variable(fmu_path, model_description):
    html = zipfile.ZipFile(fmu_path).read("documentation/index.html").decode()
    for x in model_description.modelVariables:
        assert f"<code>{x.name}</code>" in html, x.name
    for topic in ("Sign conventions", "fmpy", "paper_units", "nose-down"):
        assert topic in html


def test_a_wrong_guid_is_refused_with_a_message(unzipdir, model_description):
    from fmpy.fmi2 import FMU2Slave

    from mrbd import fmi_logging

    fmu = FMU2Slave(
        guid="{00000000-0000-0000-0000-000000000000}",
        unzipDirectory=unzipdir,
        modelIdentifier="MRBDHalfCar",
        instanceName="wrong-guid",
    )
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.instantiate(callbacks=fmi_logging.callbacks())
    texts = fmi_logging.messages_of("wrong-guid")
    assert any("does not match" in t and model_description.guid in t for t in texts), texts
