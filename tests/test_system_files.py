"""The system files, as the SSP 1.0 schema, fmpy and OMSimulator read them: two per pair,
Co-Simulation and Model Exchange, of the half car (MRBDSystem.ssp and MRBDSystemME.ssp:
HalfCarBody + MRBDPack) and of the full car (MRBDFullSystem.ssp and MRBDFullSystemME.ssp:
FullCarBody + MRBDPack4).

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
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from lxml import etree

from support.system_files import CONNECTIONS, FULL_CONNECTIONS, algebraic_loops

ROOT = Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"


@dataclass(frozen=True)
class Pair:
    """A body FMU and its pack FMU, and the two system files that couple them."""

    name: str
    body: str
    pack: str
    co_simulation: Path
    model_exchange: Path
    connections: frozenset
    #: (component, output) declared as connectors without a connection, for the master to record.
    monitored: tuple

    def connectors(self):
        """(component, connector, kind) of every connector the system declares."""
        return (
            {(a, b, "output") for a, b, _, _ in self.connections}
            | {(c, d, "input") for _, _, c, d in self.connections}
            | {(component, output, "output") for component, output in self.monitored}
        )


HALF_CAR = Pair(
    "half_car",
    "HalfCarBody",
    "MRBDPack",
    FMU_DIR / "MRBDSystem.ssp",
    FMU_DIR / "MRBDSystemME.ssp",
    frozenset(CONNECTIONS),
    (("MRBDPack", "battery.z"), ("MRBDPack", "battery.a"), ("HalfCarBody", "chassis.a")),
)
FULL_CAR = Pair(
    "full_car",
    "FullCarBody",
    "MRBDPack4",
    FMU_DIR / "MRBDFullSystem.ssp",
    FMU_DIR / "MRBDFullSystemME.ssp",
    frozenset(FULL_CONNECTIONS),
    (
        ("MRBDPack4", "battery.z"),
        ("MRBDPack4", "battery.a"),
        ("MRBDPack4", "battery.phi"),
        ("FullCarBody", "chassis.phi"),
    ),
)
PAIRS = [HALF_CAR, FULL_CAR]
# Every system file, with its pair: half_car-CS, half_car-ME, full_car-CS, full_car-ME.
SYSTEM_FILES = [
    pytest.param(pair, ssp, id=f"{pair.name}-{interface}")
    for pair in PAIRS
    for ssp, interface in ((pair.co_simulation, "CS"), (pair.model_exchange, "ME"))
]
by_pair = pytest.mark.parametrize("pair", PAIRS, ids=lambda pair: pair.name)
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


@pytest.mark.parametrize("pair, ssp", SYSTEM_FILES)
def test_every_system_validates_against_the_ssp_1_0_schema(pair, ssp):
    from fmpy.ssp.ssd import read_ssd, validate_tree

    validate_tree(ssd_root(ssp), "SystemStructureDescription.xsd")  # raises on any schema error
    ssd = read_ssd(str(ssp))
    assert ssd.version == "1.0"
    assert {c.name: c.source for c in ssd.system.elements} == {
        pair.body: f"resources/{pair.body}.fmu",
        pair.pack: f"resources/{pair.pack}.fmu",
    }


@by_pair
@pytest.mark.parametrize(
    "interface, kind, description, attributes",
    [
        ("co_simulation", "wc", "oms-ma", {"stepSize": 1e-3, "relativeTolerance": 1e-8}),
        (
            "model_exchange",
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
def test_omsimulator_reads_the_system_type_and_solver_from_the_annotation(
    pair, interface, kind, description, attributes
):
    root = ssd_root(getattr(pair, interface))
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


@pytest.mark.parametrize("pair, ssp", SYSTEM_FILES)
def test_omsimulator_reads_its_experiment_settings_without_a_deprecation_warning(pair, ssp):
    root = ssd_root(ssp)
    settings, warnings = omsimulator_default_experiment(root)
    assert warnings == 0
    assert root.get("name") == ssp.stem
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
    system = child(ssd_root(HALF_CAR.co_simulation), "ssd:System")
    system.remove(child(system, "ssd:Annotations"))
    assert omsimulator_system_type(system) is None


@by_pair
def test_the_model_exchange_system_couples_the_same_fmus_with_the_same_connections(pair):
    from fmpy.ssp.ssd import read_ssd

    files = ((pair.co_simulation, "CoSimulation"), (pair.model_exchange, "ModelExchange"))
    for ssp, implementation in files:
        components = path(ssd_root(ssp), "ssd:System/ssd:Elements")
        assert [c.get("implementation") for c in components] == [implementation] * 2
        system = read_ssd(str(ssp)).system
        assert {
            (c.startElement, c.startConnector, c.endElement, c.endConnector) for c in system.connections
        } == pair.connections
        assert {
            (component.name, connector.name, connector.kind)
            for component in system.elements
            for connector in component.connectors
        } == pair.connectors()
    # Connector by connector, with type and unit (fmpy keeps only name and kind).
    connectors = [
        [
            (c.get("name"), etree.tostring(child(c, "ssd:Connectors")))
            for c in path(ssd_root(ssp), "ssd:System/ssd:Elements")
        ]
        for ssp, _ in files
    ]
    assert connectors[0] == connectors[1]
    archives = [zipfile.ZipFile(require(ssp)) for ssp, _ in files]
    for fmu in (f"resources/{pair.body}.fmu", f"resources/{pair.pack}.fmu"):
        assert archives[0].read(fmu) == archives[1].read(fmu)
        assert archives[0].read(fmu) == (FMU_DIR / Path(fmu).name).read_bytes()


@pytest.mark.parametrize(
    "pair, parameters, moving",
    [
        (HALF_CAR, {}, ("MRBDPack.battery.a", "HalfCarBody.chassis.z", "MRBDPack.pack.force")),
        # The right track 90 degrees behind the left, so that every corner moves on its own and
        # a connection crossed between corners would change the numbers (the default road is
        # the same on both sides: no roll, left and right alike).
        (
            FULL_CAR,
            {"FullCarBody.road.phaseLeftRight": np.pi / 2},
            (
                "MRBDPack4.battery.a",
                "MRBDPack4.battery.phi",
                "FullCarBody.chassis.phi",
                "FullCarBody.attachment.rearLeft.z",
                "MRBDPack4.pack.frontRight.force",
            ),
        ),
    ],
    ids=[pair.name for pair in PAIRS],
)
def test_fmpy_ignores_the_annotation_and_runs_both_files_alike(pair, parameters, moving):
    """fmpy's SSP master instantiates every component as Co-Simulation and
    skips annotations it does not know, so the ME file gives the same numbers."""
    from fmpy.ssp.simulation import simulate_ssp

    # fmpy's SSV parameter set reduced to what simulate_ssp reads of it.
    parameter_set = SimpleNamespace(
        parameters=[SimpleNamespace(name=name, value=value) for name, value in parameters.items()]
    )
    cs, me = (
        simulate_ssp(str(require(ssp)), stop_time=0.5, step_size=1e-3, parameter_set=parameter_set)
        for ssp in (pair.co_simulation, pair.model_exchange)
    )
    # It records every connector, the monitored outputs among them.
    assert set(cs.dtype.names) == {"time"} | {f"{c}.{n}" for c, n, _ in pair.connectors()}
    assert cs.dtype.names == me.dtype.names
    # Measured peaks over the 0.5 s: roll 0.015 rad (chassis), 0.016 rad (battery).
    for name in moving:
        assert np.max(np.abs(cs[name])) > 0, name
    for name in cs.dtype.names:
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


def system_edges(pair, graph, strip_dependencies=False):
    edges = [(f"{a}.{b}", f"{c}.{d}") for a, b, c, d in pair.connections]
    for fmu in (pair.body, pair.pack):
        edges += omsimulator_component_edges(fmu, graph, strip_dependencies)
    return edges


@by_pair
@pytest.mark.parametrize("graph", ["initialization", "simulation"])
def test_omsimulator_finds_no_algebraic_loop_between_the_two_fmus(pair, graph):
    edges = system_edges(pair, graph)
    # The parameters' entries are sources that nothing drives: no loop
    # can run through them.
    parameters = [a for a, _ in edges if a.endswith(("vehicle.m_b", "vehicle.m_s"))]
    assert (len(parameters) > 0) == (graph == "initialization")
    assert algebraic_loops(edges) == []


@pytest.mark.parametrize("pair, size", [(HALF_CAR, 12), (FULL_CAR, 24)], ids=[pair.name for pair in PAIRS])
def test_without_the_dependencies_omsimulator_would_report_a_loop_at_initialisation(pair, size):
    """What the InitialUnknowns' dependencies buy: without them every initial
    unknown depends on every input, and the chassis motion the pack reads
    depends on the forces it returns. Measured: one loop through both ends of
    every connection and nothing else (the half car's six connections: 12
    nodes; the full car's twelve: 24, its four corners' attachment.z and .v
    and pack.force on either side)."""
    loops = algebraic_loops(system_edges(pair, "initialization", strip_dependencies=True))
    assert len(loops) == 1
    assert len(loops[0]) == size
    assert loops[0] == {f"{a}.{b}" for a, b, _, _ in pair.connections} | {
        f"{c}.{d}" for _, _, c, d in pair.connections
    }
