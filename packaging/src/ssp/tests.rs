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

/// A zip holding only a modelDescription.xml with `variables`.
fn fake_fmu(variables: &Declared) -> Vec<u8> {
    let units = r#"<UnitDefinitions>
  <Unit name="m"><BaseUnit m="1"/></Unit>
  <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
  <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
  <Unit name="rad"><BaseUnit rad="1"/></Unit>
  <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
  <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
  <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
</UnitDefinitions>"#;
    let mut xml = format!("<?xml version=\"1.0\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"x\" guid=\"{{0}}\">\n{units}\n<ModelVariables>\n");
    for (i, (name, causality, unit)) in variables.iter().enumerate() {
        xml.push_str(&format!(
            "<ScalarVariable name=\"{name}\" valueReference=\"{i}\" causality=\"{causality}\"><Real unit=\"{unit}\" start=\"0\"/></ScalarVariable>\n"
        ));
    }
    xml.push_str("</ModelVariables>\n<ModelStructure/>\n</fmiModelDescription>\n");
    let mut zip = zip::ZipWriter::new(Cursor::new(Vec::new()));
    zip.start_file("modelDescription.xml", zip::write::SimpleFileOptions::default()).unwrap();
    zip.write_all(xml.as_bytes()).unwrap();
    zip.finish().unwrap().into_inner()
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

fn write_with(dir: &Scratch, body: &Declared, pack: &Declared) -> Result<PathBuf, String> {
    let (body_path, pack_path) = (dir.0.join("body.fmu"), dir.0.join("pack.fmu"));
    std::fs::write(&body_path, fake_fmu(body)).unwrap();
    std::fs::write(&pack_path, fake_fmu(pack)).unwrap();
    write_ssp(&dir.0.join("out"), &body_path, &pack_path)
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
    #[serde(rename = "Elements")]
    elements: ElementsBack,
    #[serde(rename = "Connections")]
    connections: ConnectionsBack,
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
    assert_eq!(entry(&mut archive, "resources/HalfCarBody.fmu"), fake_fmu(BODY_VARIABLES));
    assert_eq!(entry(&mut archive, "resources/MRBDPack.fmu"), fake_fmu(PACK_VARIABLES));

    let xml = String::from_utf8(entry(&mut archive, "SystemStructure.ssd")).unwrap();
    assert!(xml.contains("xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\""), "{xml}");
    let ssd: SsdBack = quick_xml::de::from_str(&xml).unwrap();
    assert_eq!(ssd.version, "1.0");
    let connections: Vec<(String, String, String, String)> = ssd
        .system
        .connections
        .connections
        .into_iter()
        .map(|c| (c.start_element, c.start_connector, c.end_element, c.end_connector))
        .collect();
    let wanted: Vec<(String, String, String, String)> =
        CONNECTIONS.iter().map(|&(a, b, c, d)| (a.into(), b.into(), c.into(), d.into())).collect();
    assert_eq!(connections, wanted);

    let components = &ssd.system.elements.components;
    assert_eq!(components.iter().map(|c| c.name.as_str()).collect::<Vec<_>>(), ["HalfCarBody", "MRBDPack"]);
    assert_eq!(components[1].source, "resources/MRBDPack.fmu");
    let pack: Vec<(&str, &str, &str)> =
        components[1].connectors.connectors.iter().map(|c| (c.name.as_str(), c.kind.as_str(), c.real.unit.as_str())).collect();
    // The fake pack declares exactly the connectors, in the SSD's order.
    assert_eq!(pack, PACK_VARIABLES.to_vec());
    // Every connector's unit is defined once, with the FMU's base units.
    assert_eq!(ssd.units.units.len(), 7);
    let newton = ssd.units.units.into_iter().find(|u| u.name == "N").unwrap();
    let newton: ssd::BaseUnit = newton.base.into();
    assert_eq!(newton, ssd::BaseUnit { kg: 1, m: 1, s: -2, a: 0, k: 0, mol: 0, cd: 0, rad: 0, factor: 1.0, offset: 0.0 });
    assert_eq!((ssd.default_experiment.start_time, ssd.default_experiment.stop_time), (0.0, 20.0));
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
