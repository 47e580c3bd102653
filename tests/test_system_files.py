"""The two system files, MRBDSystem.ssp (Co-Simulation) and MRBDSystemME.ssp
(Model Exchange), as the SSP 1.0 schema, fmpy and OMSimulator read them.

OMSimulator cannot be installed here (its PyPI package fetches its binaries
from OpenModelica's own server at install time), so what it would do is
checked against its importer's rules as read in its source
(src/OMSimulatorLib, see the README's Co-simulation section):

- Model::getSystemType / getSystemTypeHelper: the system type comes only from
  ssd:Annotations/ssc:Annotation[type=org.openmodelica]/oms:Annotations/
  oms:SimulationInformation, a child with a non-empty `description` deciding
  it (VariableStepSolver: strongly coupled; FixedStepMaster: weakly coupled);
  names are matched literally, prefixes included.
- Model::importFromSnapshot: its own experiment settings come from the same
  annotation under ssd:DefaultExperiment; without it OMSimulator warns
  "Wrong/deprecated content detected but successfully loaded".
- SystemWC/SystemSC::setSolverMethod: the solver names it knows.
- ComponentFMUCS/ComponentFMUME::initializeDependencyGraph_initialUnknowns and
  _outputs, DirectedGraph::calculateSortedConnections: the dependency graphs,
  in which a strongly connected set of more than one edge is an algebraic loop.
"""

import re
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from support.system_files import CONNECTIONS, algebraic_loops

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
CO_SIMULATION = FMU_DIR / "MRBDSystem.ssp"
MODEL_EXCHANGE = FMU_DIR / "MRBDSystemME.ssp"
ANNOTATION = "ssd:Annotations/ssc:Annotation/oms:Annotations/oms:SimulationInformation"
OMS_NAMESPACE = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
# xs:decimal's lexical space: no exponent.
DECIMAL = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)$")


def require(path):
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with bash validation/build_fmu.sh")
    return path


def ssd_root(ssp):
    return etree.fromstring(zipfile.ZipFile(require(ssp)).read("SystemStructure.ssd"))


def qualified(element):
    """The name as OMSimulator's pugixml sees it: prefix and local name."""
    return (
        f"{element.prefix}:{etree.QName(element).localname}"
        if element.prefix
        else etree.QName(element).localname
    )


def child(element, name):
    return next((c for c in element if isinstance(c.tag, str) and qualified(c) == name), None)


def path(element, names):
    for name in names.split("/"):
        element = None if element is None else child(element, name)
    return element


def omsimulator_system_type(system):
    """Model::getSystemType + getSystemTypeHelper on an ssd:System of an SSP 1.0 file."""
    annotation = path(system, "ssd:Annotations/ssc:Annotation")
    if annotation is None or annotation.get("type") != "org.openmodelica":
        return None  # oms_system_none: System::NewSystem fails with "[NewSystem] internal error"
    information = path(annotation, "oms:Annotations/oms:SimulationInformation")
    if information is None:
        return None
    for solver, kind in (
        ("VariableStepSolver", "sc"),
        ("FixedStepSolver", "sc"),
        ("VariableStepMaster", "wc"),
        ("FixedStepMaster", "wc"),
    ):
        for name in (f"oms:{solver}", solver):
            node = child(information, name)
            if node is not None and node.get("description", ""):
                return kind, node
    return "tlm", None  # an annotation without a named solver makes a TLM system


@pytest.mark.parametrize("ssp", [CO_SIMULATION, MODEL_EXCHANGE], ids=["CS", "ME"])
def test_both_systems_validate_against_the_ssp_1_0_schema(ssp):
    from fmpy.ssp.ssd import read_ssd, validate_tree

    validate_tree(ssd_root(ssp), "SystemStructureDescription.xsd")  # raises on any schema error
    ssd = read_ssd(str(ssp))
    assert ssd.version == "1.0"
    assert {c.name: c.source for c in ssd.system.elements} == {
        "HalfCarBody": "resources/HalfCarBody.fmu",
        "MRBDPack": "resources/MRBDPack.fmu",
    }


@pytest.mark.parametrize(
    "ssp, kind, description, attributes",
    [
        (CO_SIMULATION, "wc", "oms-ma", {"stepSize": 1e-3, "relativeTolerance": 1e-8}),
        (
            MODEL_EXCHANGE,
            "sc",
            "cvode",
            {
                "relativeTolerance": 1e-8,
                "minimumStepSize": 1e-12,
                "maximumStepSize": 1e-3,
                "initialStepSize": 1e-6,
            },
        ),
    ],
    ids=["CS", "ME"],
)
def test_omsimulator_reads_the_system_type_and_solver_from_the_annotation(ssp, kind, description, attributes):
    root = ssd_root(ssp)
    system = child(root, "ssd:System")
    found = omsimulator_system_type(system)
    assert found is not None and found[0] == kind, found
    solver = found[1]
    assert solver.get("description") == description
    # The names SystemWC / SystemSC::setSolverMethod accept.
    assert description in ({"oms-ma", "oms-mav", "oms-mav2"} if kind == "wc" else {"euler", "cvode", "ida"})
    # Exactly the attributes oms.xsd requires, each an xs:decimal.
    assert set(solver.keys()) == {"description", *attributes}, solver.attrib
    for name, value in attributes.items():
        assert DECIMAL.match(solver.get(name)), (name, solver.get(name))
        assert float(solver.get(name)) == value, name
    assert solver.nsmap["oms"] == OMS_NAMESPACE
    # The system's annotations come last, as TSystem orders them; the stop time is the DefaultExperiment's.
    assert qualified(system[-1]) == "ssd:Annotations"
    experiment = child(root, "ssd:DefaultExperiment")
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (0.0, 20.0)


def omsimulator_default_experiment(root):
    """Model::importFromSnapshot on ssd:DefaultExperiment (SSP 1.0): the experiment and
    OMSimulator's own settings from its annotation, and how often it warns "Wrong/deprecated
    content detected but successfully loaded"."""
    experiment = child(root, "ssd:DefaultExperiment")
    settings = {
        "startTime": float(experiment.get("startTime", 0.0)),
        "stopTime": float(experiment.get("stopTime", 1.0)),
    }
    warnings = 0
    annotation = path(experiment, "ssd:Annotations/ssc:Annotation")
    if annotation is None:  # "check for ssd:annotation to support older version"
        annotation = path(experiment, "ssd:Annotations/ssd:Annotation")
        warnings += 1
    if annotation is not None and annotation.get("type") == "org.openmodelica":
        oms = child(annotation, "oms:Annotations")
        if oms is None:
            oms, warnings = annotation, warnings + 1
        information = child(oms, "oms:SimulationInformation")
        if information is not None:
            # pugixml's as_string() / as_double() / as_int() of an absent attribute: "", 0, 0.
            settings.update(
                resultFile=information.get("resultFile", ""),
                loggingInterval=float(information.get("loggingInterval", 0)),
                bufferSize=int(information.get("bufferSize", 0)),
                signalFilter=information.get("signalFilter", ""),
            )
    return settings, warnings


@pytest.mark.parametrize("ssp", [CO_SIMULATION, MODEL_EXCHANGE], ids=["CS", "ME"])
def test_omsimulator_reads_its_experiment_settings_without_a_deprecation_warning(ssp):
    root = ssd_root(ssp)
    settings, warnings = omsimulator_default_experiment(root)
    assert warnings == 0
    # Its Model.h defaults: result file <model>_res.mat (the model is named after the SSD), every
    # step logged, 10 rows buffered; no signal filter (every signal is recorded).
    assert settings == {
        "startTime": 0.0,
        "stopTime": 20.0,
        "resultFile": f"{root.get('name')}_res.mat",
        "loggingInterval": 0.0,
        "bufferSize": 10,
        "signalFilter": "",
    }
    information = path(
        child(root, "ssd:DefaultExperiment"),
        "ssd:Annotations/ssc:Annotation/oms:Annotations/oms:SimulationInformation",
    )
    assert information.nsmap["oms"] == OMS_NAMESPACE and len(information) == 0  # no solver here
    assert DECIMAL.match(information.get("loggingInterval"))
    # Without it OMSimulator warns once (what it printed for each file before).
    experiment = child(root, "ssd:DefaultExperiment")
    experiment.remove(child(experiment, "ssd:Annotations"))
    assert omsimulator_default_experiment(root)[1] == 1


def test_omsimulator_would_find_no_system_type_without_the_annotation():
    system = child(ssd_root(CO_SIMULATION), "ssd:System")
    system.remove(child(system, "ssd:Annotations"))
    assert omsimulator_system_type(system) is None


def test_the_model_exchange_system_couples_the_same_fmus_with_the_same_connections():
    from fmpy.ssp.ssd import read_ssd

    systems = {
        name: read_ssd(str(ssp)).system for name, ssp in (("CS", CO_SIMULATION), ("ME", MODEL_EXCHANGE))
    }
    for (_name, system), (ssp, implementation) in zip(
        systems.items(), ((CO_SIMULATION, "CoSimulation"), (MODEL_EXCHANGE, "ModelExchange"))
    ):
        components = path(ssd_root(ssp), "ssd:System/ssd:Elements")
        assert [c.get("implementation") for c in components] == [implementation] * 2
        assert {
            (c.startElement, c.startConnector, c.endElement, c.endConnector) for c in system.connections
        } == CONNECTIONS
    # Connector by connector, with type and unit (fmpy keeps only name and kind).
    connectors = [
        [
            (c.get("name"), etree.tostring(child(c, "ssd:Connectors")))
            for c in path(ssd_root(ssp), "ssd:System/ssd:Elements")
        ]
        for ssp in (CO_SIMULATION, MODEL_EXCHANGE)
    ]
    assert connectors[0] == connectors[1]
    assert (
        sum(
            len(child(c, "ssd:Connectors")) for c in path(ssd_root(MODEL_EXCHANGE), "ssd:System/ssd:Elements")
        )
        == 15
    )
    archives = [zipfile.ZipFile(require(ssp)) for ssp in (CO_SIMULATION, MODEL_EXCHANGE)]
    for fmu in ("resources/HalfCarBody.fmu", "resources/MRBDPack.fmu"):
        assert archives[0].read(fmu) == archives[1].read(fmu)
        assert archives[0].read(fmu) == (FMU_DIR / Path(fmu).name).read_bytes()


def test_fmpy_ignores_the_annotation_and_runs_both_files_alike():
    """fmpy's SSP master instantiates every component as Co-Simulation and
    skips annotations it does not know, so the ME file gives the same numbers."""
    from fmpy.ssp.simulation import simulate_ssp

    cs, me = (
        simulate_ssp(str(require(ssp)), stop_time=0.5, step_size=1e-3)
        for ssp in (CO_SIMULATION, MODEL_EXCHANGE)
    )
    for name in ("MRBDPack.battery.a", "HalfCarBody.chassis.z", "MRBDPack.pack.force"):
        assert np.max(np.abs(cs[name])) > 0, name
        assert np.array_equal(cs[name], me[name]), name


# --- OMSimulator's dependency graphs over the packaged model descriptions ---


def model_description(fmu):
    return etree.fromstring(zipfile.ZipFile(require(FMU_DIR / f"{fmu}.fmu")).read("modelDescription.xml"))


def omsimulator_component_edges(fmu, graph, strip_dependencies=False):
    """The edges ComponentFMUCS/ME adds for `fmu`: initialization graph from
    <InitialUnknowns>, simulation graph from <Outputs>. An Unknown without a
    `dependencies` attribute depends on every input."""
    md = model_description(fmu)
    variables = md.find("ModelVariables").findall("ScalarVariable")
    names = [v.get("name") for v in variables]
    inputs = [n for v, n in zip(variables, names) if v.get("causality") == "input"]

    # Variable.h isInitialUnknown(): outputs, calculated parameters and
    # continuous-time states and derivatives, with initial approx or calculated.
    derivative_of = {
        i: int(v[0].get("derivative")) - 1
        for i, v in enumerate(variables)
        if v[0].tag == "Real"
        and v[0].get("derivative")
        and v.get("variability", "continuous") == "continuous"
    }
    states = set(derivative_of.values())

    def initial(i):
        v = variables[i]
        default = (
            "exact"
            if v.get("causality") in ("parameter", None) and v.get("variability") in ("fixed", "tunable")
            else "calculated"
        )
        return v.get("initial", default)

    exposed = {
        names[i]
        for i, v in enumerate(variables)
        if initial(i) in ("approx", "calculated")
        and (v.get("causality") in ("output", "calculatedParameter") or i in states or i in derivative_of)
    }

    listed = md.find("ModelStructure").find("InitialUnknowns" if graph == "initialization" else "Outputs")
    unknowns = listed.findall("Unknown") if listed is not None else []
    if graph == "initialization":
        # A different set makes OMSimulator warn "bad initial unknowns".
        assert {names[int(u.get("index")) - 1] for u in unknowns} == exposed, fmu
    edges = []
    for unknown in unknowns:
        target = names[int(unknown.get("index")) - 1]
        if strip_dependencies or unknown.get("dependencies") is None:
            sources = inputs
        else:
            sources = [names[int(j) - 1] for j in unknown.get("dependencies").split()]
        edges += [(f"{fmu}.{s}", f"{fmu}.{target}") for s in sources]
    return edges


def system_edges(graph, strip_dependencies=False):
    edges = [(f"{a}.{b}", f"{c}.{d}") for a, b, c, d in CONNECTIONS]
    for fmu in ("HalfCarBody", "MRBDPack"):
        edges += omsimulator_component_edges(fmu, graph, strip_dependencies)
    return edges


@pytest.mark.parametrize("graph", ["initialization", "simulation"])
def test_omsimulator_finds_no_algebraic_loop_between_the_two_fmus(graph):
    edges = system_edges(graph)
    # The parameters' entries are sources that nothing drives: no loop
    # can run through them.
    parameters = [a for a, _ in edges if a.endswith(("vehicle.m_b", "vehicle.m_s"))]
    assert (len(parameters) > 0) == (graph == "initialization")
    assert algebraic_loops(edges) == []


def test_without_the_dependencies_omsimulator_would_report_a_loop_at_initialisation():
    """What the InitialUnknowns' dependencies buy: without them every initial
    unknown depends on every input, and the chassis position that MRBDPack
    reads depends on the force it returns."""
    loops = algebraic_loops(system_edges("initialization", strip_dependencies=True))
    assert len(loops) == 1
    assert {
        "HalfCarBody.chassis.z",
        "MRBDPack.chassis.z",
        "MRBDPack.pack.force",
        "HalfCarBody.pack.force",
    } <= loops[0]
