#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use super::*;
use serde::Deserialize;
use std::io::{Cursor, Read, Write};

/// (name, causality, unit) of the variables a fake FMU declares.
type Declared<'a> = [(&'a str, &'a str, &'a str)];

const BODY_VARIABLES: &Declared = &[
    ("speed", "parameter", "m/s"),
    ("pack.force", "input", "N"),
    ("pack.moment", "input", "N.m"),
    ("chassis.z", "output", "m"),
    ("chassis.theta", "output", "rad"),
    ("chassis.v", "output", "m/s"),
    ("chassis.omega", "output", "rad/s"),
    ("chassis.a", "output", "m/s2"),
];

const PACK_VARIABLES: &Declared = &[
    ("chassis.z", "input", "m"),
    ("chassis.theta", "input", "rad"),
    ("chassis.v", "input", "m/s"),
    ("chassis.omega", "input", "rad/s"),
    ("pack.force", "output", "N"),
    ("pack.moment", "output", "N.m"),
    ("battery.z", "output", "m"),
    ("battery.a", "output", "m/s2"),
];

/// The unit definitions of the fake FMUs (FMI 2.0 and 3.0 alike).
const FAKE_UNITS: &str = r#"<UnitDefinitions>
  <Unit name="m"><BaseUnit m="1"/></Unit>
  <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  <Unit name="rad"><BaseUnit rad="1"/></Unit>
  <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
  <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
</UnitDefinitions>"#;

/// A zip holding only `xml` as its modelDescription.xml.
fn zipped(xml: &str) -> Vec<u8> {
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    zip.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default())
        .unwrap();
    zip.write_all(xml.as_bytes()).unwrap();
    zip.finish().unwrap().into_inner()
}

/// A zip holding only a modelDescription.xml with `variables`.
fn fake_fmu(variables: &Declared) -> Vec<u8> {
    let units = FAKE_UNITS;
    let mut xml = format!("<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"x\" guid=\"{{0}}\">\n{units}\n<ModelVariables>\n");
    for (i, (name, causality, unit)) in variables.iter().enumerate() {
        xml.push_str(&format!(
            "<ScalarVariable name=\"{name}\" valueReference=\"{i}\" causality=\"{causality}\"><Real unit=\"{unit}\" start=\"0\"/></ScalarVariable>\n"
        ));
    }
    xml.push_str("</ModelVariables>\n<ModelStructure/>\n</fmiModelDescription>\n");
    zipped(&xml)
}

/// A fresh folder for one test under the system's temporary folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("mrbd-ssp-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn write_file(dir: &Scratch, body: &Declared, pack: &Declared, file: &SystemFile) -> Result<PathBuf, String> {
    let (body_path, pack_path) = (dir.0.join("body.fmu"), dir.0.join("pack.fmu"));
    std::fs::write(&body_path, fake_fmu(body)).unwrap();
    std::fs::write(&pack_path, fake_fmu(pack)).unwrap();
    write_ssp(&dir.0.join("out"), &body_path, &pack_path, file)
}

fn write_with(dir: &Scratch, body: &Declared, pack: &Declared) -> Result<PathBuf, String> {
    write_file(dir, body, pack, &CO_SIMULATION)
}

// What the test reads back; quick-xml matches local names, without the prefix.
#[derive(Deserialize)]
struct SsdBack {
    #[serde(rename = "@version")]
    version: String,
    #[serde(rename = "System")]
    system: SystemBack,
    #[serde(rename = "Units")]
    units: UnitsBack,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: ExperimentBack,
}

#[derive(Deserialize)]
struct SystemBack {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Elements")]
    elements: ElementsBack,
    #[serde(rename = "Connections")]
    connections: ConnectionsBack,
    #[serde(rename = "Annotations")]
    annotations: AnnotationsBack,
}

#[derive(Deserialize)]
struct AnnotationsBack {
    #[serde(rename = "Annotation")]
    annotations: Vec<AnnotationBack>,
}

#[derive(Deserialize)]
struct AnnotationBack {
    #[serde(rename = "@type")]
    kind: String,
    #[serde(rename = "Annotations")]
    oms: OmsAnnotationsBack,
}

#[derive(Deserialize)]
struct OmsAnnotationsBack {
    #[serde(rename = "SimulationInformation")]
    simulation_information: SimulationInformationBack,
}

#[derive(Deserialize)]
struct SimulationInformationBack {
    #[serde(rename = "FixedStepMaster")]
    fixed_step_master: Option<SolverBack>,
    #[serde(rename = "VariableStepSolver")]
    variable_step_solver: Option<SolverBack>,
}

/// Every attribute as written (OMSimulator's schema wants xs:decimal text).
#[derive(Deserialize, Debug, PartialEq)]
struct SolverBack {
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
    #[serde(rename = "@relativeTolerance")]
    relative_tolerance: String,
    #[serde(rename = "@minimumStepSize")]
    minimum_step_size: Option<String>,
    #[serde(rename = "@maximumStepSize")]
    maximum_step_size: Option<String>,
    #[serde(rename = "@initialStepSize")]
    initial_step_size: Option<String>,
}

#[derive(Deserialize)]
struct ElementsBack {
    #[serde(rename = "Component")]
    components: Vec<ComponentBack>,
}

#[derive(Deserialize)]
struct ComponentBack {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "@implementation")]
    implementation: String,
    #[serde(rename = "Connectors")]
    connectors: ConnectorsBack,
}

#[derive(Deserialize)]
struct ConnectorsBack {
    #[serde(rename = "Connector")]
    connectors: Vec<ConnectorBack>,
}

#[derive(Deserialize)]
struct ConnectorBack {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind")]
    kind: String,
    #[serde(rename = "Real")]
    real: RealBack,
}

#[derive(Deserialize)]
struct RealBack {
    #[serde(rename = "@unit")]
    unit: String,
}

#[derive(Deserialize)]
struct ConnectionsBack {
    #[serde(rename = "Connection")]
    connections: Vec<ConnectionBack>,
}

#[derive(Deserialize)]
struct ConnectionBack {
    #[serde(rename = "@startElement")]
    start_element: String,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(rename = "@endElement")]
    end_element: String,
    #[serde(rename = "@endConnector")]
    end_connector: String,
}

#[derive(Deserialize)]
struct UnitsBack {
    #[serde(rename = "Unit")]
    units: Vec<UnitBack>,
}

#[derive(Deserialize)]
struct UnitBack {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit")]
    base: fmu_interface::BaseUnitXml,
}

#[derive(Deserialize)]
struct ExperimentBack {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "Annotations")]
    annotations: ExperimentAnnotationsBack,
}

#[derive(Deserialize)]
struct ExperimentAnnotationsBack {
    #[serde(rename = "Annotation")]
    annotations: Vec<ExperimentAnnotationBack>,
}

#[derive(Deserialize)]
struct ExperimentAnnotationBack {
    #[serde(rename = "@type")]
    kind: String,
    #[serde(rename = "Annotations")]
    oms: ExperimentOmsBack,
}

#[derive(Deserialize)]
struct ExperimentOmsBack {
    #[serde(rename = "SimulationInformation")]
    simulation_information: ExperimentInformationBack,
}

/// OMSimulator's experiment settings, every attribute as written.
#[derive(Deserialize, Debug, PartialEq)]
struct ExperimentInformationBack {
    #[serde(rename = "@resultFile")]
    result_file: Option<String>,
    #[serde(rename = "@loggingInterval")]
    logging_interval: Option<String>,
    #[serde(rename = "@bufferSize")]
    buffer_size: Option<String>,
    #[serde(rename = "@signalFilter")]
    signal_filter: Option<String>,
    #[serde(rename = "FixedStepMaster")]
    fixed_step_master: Option<SolverBack>,
    #[serde(rename = "VariableStepSolver")]
    variable_step_solver: Option<SolverBack>,
}

fn entry(archive: &mut zip::ZipArchive<std::fs::File>, name: &str) -> Vec<u8> {
    let mut data = vec![];
    archive.by_name(name).unwrap().read_to_end(&mut data).unwrap();
    data
}

#[test]
fn ssp_holds_the_ssd_and_both_fmus_and_names_every_connection() {
    let dir = Scratch::new("complete");
    let path = write_with(&dir, BODY_VARIABLES, PACK_VARIABLES).unwrap();
    assert_eq!(path.file_name().unwrap(), "MRBDSystem.ssp");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let names: Vec<&str> = archive.file_names().collect();
    assert_eq!(names.len(), 3, "{names:?}");
    assert_eq!(
        entry(&mut archive, "resources/HalfCarBody.fmu"),
        fake_fmu(BODY_VARIABLES)
    );
    assert_eq!(entry(&mut archive, "resources/MRBDPack.fmu"), fake_fmu(PACK_VARIABLES));

    let xml = String::from_utf8(entry(&mut archive, "SystemStructure.ssd")).unwrap();
    assert!(
        xml.contains("xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\""),
        "{xml}"
    );
    let ssd: SsdBack = quick_xml::de::from_str(&xml).unwrap();
    assert_eq!(ssd.version, "1.0");
    let connections: Vec<(String, String, String, String)> = ssd
        .system
        .connections
        .connections
        .into_iter()
        .map(|c| (c.start_element, c.start_connector, c.end_element, c.end_connector))
        .collect();
    let wanted: Vec<(String, String, String, String)> = CONNECTIONS
        .iter()
        .map(|&(a, b, c, d)| (a.into(), b.into(), c.into(), d.into()))
        .collect();
    assert_eq!(connections, wanted);

    let components = &ssd.system.elements.components;
    assert_eq!(
        components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(),
        ["HalfCarBody", "MRBDPack"]
    );
    assert_eq!(components[1].source, "resources/MRBDPack.fmu");
    let pack: Vec<(&str, &str, &str)> = components[1]
        .connectors
        .connectors
        .iter()
        .map(|c| (c.name.as_str(), c.kind.as_str(), c.real.unit.as_str()))
        .collect();
    // The fake pack declares exactly the connectors, in the SSD's order.
    assert_eq!(pack, PACK_VARIABLES.to_vec());
    // Every connector's unit is defined once, with the FMU's base units.
    assert_eq!(ssd.units.units.len(), 7);
    let newton = ssd.units.units.into_iter().find(|u| u.name == "N").unwrap();
    let newton: ssd::BaseUnit = newton.base.into();
    assert_eq!(
        newton,
        ssd::BaseUnit {
            kg: 1,
            m: 1,
            s: -2,
            a: 0,
            k: 0,
            mol: 0,
            cd: 0,
            rad: 0,
            factor: 1.0,
            offset: 0.0
        }
    );
    assert_eq!(
        (ssd.default_experiment.start_time, ssd.default_experiment.stop_time),
        (0.0, 20.0)
    );
}

#[test]
fn a_connector_the_fmu_lacks_is_refused() {
    let err = write_with(&Scratch::new("missing"), BODY_VARIABLES, &PACK_VARIABLES[..5]).unwrap_err();
    assert!(err.contains("MRBDPack.fmu has no variable pack.moment"), "{err}");
}

#[test]
fn a_connector_of_the_wrong_causality_is_refused() {
    let mut body = BODY_VARIABLES.to_vec();
    body[3] = ("chassis.z", "input", "m");
    let err = write_with(&Scratch::new("causality"), &body, PACK_VARIABLES).unwrap_err();
    assert!(err.contains("HalfCarBody.fmu: chassis.z is input"), "{err}");
}

/// The SSD of a written system file, as text and read back.
fn ssd_of(path: &Path) -> (String, SsdBack) {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let xml = String::from_utf8(entry(&mut archive, "SystemStructure.ssd")).unwrap();
    let ssd = quick_xml::de::from_str(&xml).unwrap();
    (xml, ssd)
}

fn only_simulation_information(ssd: &SsdBack) -> &SimulationInformationBack {
    let annotations = &ssd.system.annotations.annotations;
    assert_eq!(annotations.len(), 1);
    assert_eq!(annotations[0].kind, "org.openmodelica");
    &annotations[0].oms.simulation_information
}

#[test]
fn the_co_simulation_system_carries_omsimulators_fixed_step_master() {
    let (xml, ssd) = ssd_of(&write_with(&Scratch::new("oms-cs"), BODY_VARIABLES, PACK_VARIABLES).unwrap());
    let info = only_simulation_information(&ssd);
    assert!(info.variable_step_solver.is_none());
    let master = info.fixed_step_master.as_ref().unwrap();
    // 1 ms and the FMUs' tolerance, as plain decimals.
    assert_eq!(master.description, "oms-ma");
    assert_eq!(master.step_size.as_deref(), Some("0.001"));
    assert_eq!(master.relative_tolerance, "0.00000001");
    assert_eq!(
        (ssd.default_experiment.start_time, ssd.default_experiment.stop_time),
        (0.0, 20.0)
    );
    // OMSimulator matches prefixed names literally and finds the annotation
    // among the system's children, after the connections.
    let annotation = xml
        .find("<ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">")
        .unwrap();
    assert!(xml.find("</ssd:Connections>").unwrap() < annotation, "{xml}");
    assert!(
        xml.contains(&format!(
            "<oms:Annotations xmlns:oms=\"{}\">",
            oms_annotation::NAMESPACE
        )),
        "{xml}"
    );
    assert!(
        xml.contains("<oms:SimulationInformation>\n            <oms:FixedStepMaster description=\"oms-ma\""),
        "{xml}"
    );
}

#[test]
fn the_model_exchange_system_couples_the_same_fmus_under_cvode() {
    let dir = Scratch::new("oms-me");
    let cs_path = write_file(&dir, BODY_VARIABLES, PACK_VARIABLES, &CO_SIMULATION).unwrap();
    let me_path = write_file(&dir, BODY_VARIABLES, PACK_VARIABLES, &MODEL_EXCHANGE).unwrap();
    assert_eq!(me_path.file_name().unwrap(), "MRBDSystemME.ssp");
    let (cs_xml, cs) = ssd_of(&cs_path);
    let (me_xml, me) = ssd_of(&me_path);
    assert_eq!(me.system.name, "MRBDSystemME");

    let info = only_simulation_information(&me);
    assert!(info.fixed_step_master.is_none());
    let solver = info.variable_step_solver.as_ref().unwrap();
    assert_eq!(
        *solver,
        SolverBack {
            description: "cvode".into(),
            step_size: None,
            relative_tolerance: "0.00000001".into(),
            minimum_step_size: Some("0.000000000001".into()),
            maximum_step_size: Some("0.001".into()),
            initial_step_size: Some("0.000001".into()),
        }
    );
    assert!(
        me_xml.contains("<oms:VariableStepSolver description=\"cvode\""),
        "{me_xml}"
    );

    // The same two FMUs, connectors, six connections and units; only the
    // FMU interface and the annotation differ.
    let names = |ssd: &SsdBack| -> Vec<(String, String, String)> {
        ssd.system
            .elements
            .components
            .iter()
            .map(|c| (c.name.clone(), c.source.clone(), c.implementation.clone()))
            .collect()
    };
    assert_eq!(
        names(&me),
        [
            (
                "HalfCarBody".to_string(),
                "resources/HalfCarBody.fmu".to_string(),
                "ModelExchange".to_string()
            ),
            (
                "MRBDPack".to_string(),
                "resources/MRBDPack.fmu".to_string(),
                "ModelExchange".to_string()
            ),
        ]
    );
    assert!(names(&cs)
        .iter()
        .all(|(_, _, implementation)| implementation == "CoSimulation"));
    let connections = |ssd: &SsdBack| -> Vec<(String, String, String, String)> {
        ssd.system
            .connections
            .connections
            .iter()
            .map(|c| {
                (
                    c.start_element.clone(),
                    c.start_connector.clone(),
                    c.end_element.clone(),
                    c.end_connector.clone(),
                )
            })
            .collect()
    };
    let wanted: Vec<(String, String, String, String)> = CONNECTIONS
        .iter()
        .map(|&(a, b, c, d)| (a.into(), b.into(), c.into(), d.into()))
        .collect();
    assert_eq!(connections(&me), wanted);
    assert_eq!(connections(&cs), wanted);
    // From the system on (the root tag holds the name and the time stamp).
    let rest = |xml: &str, file: &SystemFile| {
        let annotation = &xml[xml.find("<ssd:Annotations>").unwrap()..xml.find("</ssd:Annotations>").unwrap()];
        let system = &xml[xml.find("<ssd:System ").unwrap()..];
        system
            .replace(annotation, "")
            .replace(file.name, "NAME")
            .replace(file.implementation, "IMPLEMENTATION")
    };
    assert_eq!(rest(&cs_xml, &CO_SIMULATION), rest(&me_xml, &MODEL_EXCHANGE));

    let mut archive = zip::ZipArchive::new(std::fs::File::open(&me_path).unwrap()).unwrap();
    assert_eq!(entry(&mut archive, "resources/MRBDPack.fmu"), fake_fmu(PACK_VARIABLES));
    assert_eq!(
        entry(&mut archive, "resources/HalfCarBody.fmu"),
        fake_fmu(BODY_VARIABLES)
    );
}

#[test]
fn the_default_experiment_carries_omsimulators_own_settings_at_their_defaults() {
    let dir = Scratch::new("oms-experiment");
    for file in [&CO_SIMULATION, &MODEL_EXCHANGE] {
        let (xml, ssd) = ssd_of(&write_file(&dir, BODY_VARIABLES, PACK_VARIABLES, file).unwrap());
        let annotations = &ssd.default_experiment.annotations.annotations;
        assert_eq!(annotations.len(), 1, "{xml}");
        assert_eq!(annotations[0].kind, "org.openmodelica");
        // Model.h's defaults: <model>_res.mat, every step, 10 rows; no signal filter, no solver.
        assert_eq!(
            annotations[0].oms.simulation_information,
            ExperimentInformationBack {
                result_file: Some(format!("{}_res.mat", file.name)),
                logging_interval: Some("0".into()),
                buffer_size: Some("10".into()),
                signal_filter: None,
                fixed_step_master: None,
                variable_step_solver: None,
            }
        );
        // Where Model::importFromSnapshot looks, prefixes and all.
        let experiment = &xml[xml.find("<ssd:DefaultExperiment ").unwrap()..];
        assert!(
            experiment.contains(&format!(
                "<ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">\n        \
                 <oms:Annotations xmlns:oms=\"{}\">\n          <oms:SimulationInformation ",
                oms_annotation::NAMESPACE
            )),
            "{experiment}"
        );
    }
}

/// A zip holding only an FMI 3.0 modelDescription.xml with `variables` as
/// Float64 elements, an Enumeration and an Int32 among them, and time.
fn fake_fmu3(variables: &Declared) -> Vec<u8> {
    let units = FAKE_UNITS;
    let mut xml = format!(
        "<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"3.0\" modelName=\"x\" instantiationToken=\"{{0}}\">\n{units}\n<ModelVariables>\n\
         <Float64 name=\"time\" valueReference=\"1000000\" causality=\"independent\" variability=\"continuous\"/>\n"
    );
    for (i, (name, causality, unit)) in variables.iter().enumerate() {
        xml.push_str(&format!(
            "<Float64 name=\"{name}\" valueReference=\"{i}\" causality=\"{causality}\" unit=\"{unit}\" start=\"0\"/>\n"
        ));
        if i == 1 {
            xml.push_str("<Enumeration name=\"mode\" valueReference=\"500\" causality=\"parameter\" declaredType=\"M\" start=\"1\"/>\n");
            xml.push_str("<Int32 name=\"count\" valueReference=\"501\" causality=\"output\"/>\n");
            xml.push_str("<Float64 name=\"modes\" valueReference=\"502\" causality=\"calculatedParameter\"><Dimension start=\"6\"/></Float64>\n");
        }
    }
    xml.push_str("</ModelVariables>\n<ModelStructure/>\n</fmiModelDescription>\n");
    zipped(&xml)
}

#[test]
fn fmi3_fmus_give_the_same_system_as_fmi2_fmus() {
    let dir = Scratch::new("fmi3");
    let fmi2 = write_with(&dir, BODY_VARIABLES, PACK_VARIABLES).unwrap();
    let (fmi2_xml, _) = ssd_of(&fmi2);
    let (body_path, pack_path) = (dir.0.join("body3.fmu"), dir.0.join("pack3.fmu"));
    std::fs::write(&body_path, fake_fmu3(BODY_VARIABLES)).unwrap();
    std::fs::write(&pack_path, fake_fmu3(PACK_VARIABLES)).unwrap();
    let fmi3 = write_ssp(&dir.0.join("out3"), &body_path, &pack_path, &CO_SIMULATION).unwrap();
    let (fmi3_xml, _) = ssd_of(&fmi3);
    let system = |xml: &str| xml[xml.find("<ssd:System ").unwrap()..].to_string();
    assert_eq!(
        system(&fmi3_xml),
        system(&fmi2_xml),
        "connectors, units and connections from FMI 3.0 descriptions"
    );
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmi3).unwrap()).unwrap();
    assert_eq!(entry(&mut archive, "resources/MRBDPack.fmu"), fake_fmu3(PACK_VARIABLES));
}

#[test]
fn an_fmi3_connector_that_is_not_float_is_refused() {
    let dir = Scratch::new("fmi3-int");
    let (body_path, pack_path) = (dir.0.join("body.fmu"), dir.0.join("pack.fmu"));
    std::fs::write(&body_path, fake_fmu3(BODY_VARIABLES)).unwrap();
    // pack.force declared as Int32.
    let pack = fake_fmu3(PACK_VARIABLES);
    let mut xml = String::new();
    zip::ZipArchive::new(Cursor::new(&pack))
        .unwrap()
        .by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    std::fs::write(
        &pack_path,
        zipped(&xml.replace("<Float64 name=\"pack.force\"", "<Int32 name=\"pack.force\"")),
    )
    .unwrap();
    let err = write_ssp(&dir.0.join("out"), &body_path, &pack_path, &CO_SIMULATION).unwrap_err();
    assert!(
        err.contains("MRBDPack.fmu: pack.force is output (Real: false)"),
        "{err}"
    );
}
