//! The serde types of `SystemStructure.ssd` (SSP 1.0, SystemStructureDescription.xsd),
//! only as much of the schema as the system uses. Element names carry their
//! namespace prefix (`ssd:`, `ssc:`); attributes carry serde's `@` prefix.

use serde::Serialize;

const SSD_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSC_NAMESPACE: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";

#[derive(Serialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
pub struct SystemStructureDescription {
    #[serde(rename = "@xmlns:ssd")]
    xmlns_ssd: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    xmlns_ssc: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@generationDateAndTime")]
    pub generation_date_and_time: String,
    // The schema's order: System, Units, DefaultExperiment.
    #[serde(rename = "ssd:System")]
    pub system: System,
    #[serde(rename = "ssd:Units")]
    pub units: Units,
    #[serde(rename = "ssd:DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
}

impl SystemStructureDescription {
    pub fn new(
        name: String,
        generation_tool: String,
        generation_date_and_time: String,
        system: System,
        units: Units,
        default_experiment: DefaultExperiment,
    ) -> Self {
        Self {
            xmlns_ssd: SSD_NAMESPACE,
            xmlns_ssc: SSC_NAMESPACE,
            version: "1.0",
            name,
            generation_tool,
            generation_date_and_time,
            system,
            units,
            default_experiment,
        }
    }
}

#[derive(Serialize)]
pub struct System {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "ssd:Elements")]
    pub elements: Elements,
    #[serde(rename = "ssd:Connections")]
    pub connections: Connections,
    // Last in the schema's TSystem sequence.
    #[serde(rename = "ssd:Annotations")]
    pub annotations: Annotations,
}

/// The system's tool-specific annotations (ssc:TAnnotations).
#[derive(Serialize)]
pub struct Annotations {
    #[serde(rename = "ssc:Annotation")]
    pub annotations: Vec<super::oms_annotation::Annotation>,
}

#[derive(Serialize)]
pub struct Elements {
    #[serde(rename = "ssd:Component")]
    pub components: Vec<Component>,
}

#[derive(Serialize)]
pub struct Component {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@type")]
    pub mime_type: &'static str,
    #[serde(rename = "@source")]
    pub source: String,
    #[serde(rename = "@implementation")]
    pub implementation: &'static str,
    #[serde(rename = "ssd:Connectors")]
    pub connectors: Connectors,
}

#[derive(Serialize)]
pub struct Connectors {
    #[serde(rename = "ssd:Connector")]
    pub connectors: Vec<Connector>,
}

#[derive(Serialize)]
pub struct Connector {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@kind")]
    pub kind: &'static str,
    #[serde(rename = "ssc:Real")]
    pub real: Real,
}

#[derive(Serialize)]
pub struct Real {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

#[derive(Serialize)]
pub struct Connections {
    #[serde(rename = "ssd:Connection")]
    pub connections: Vec<Connection>,
}

#[derive(Serialize)]
pub struct Connection {
    #[serde(rename = "@startElement")]
    pub start_element: String,
    #[serde(rename = "@startConnector")]
    pub start_connector: String,
    #[serde(rename = "@endElement")]
    pub end_element: String,
    #[serde(rename = "@endConnector")]
    pub end_connector: String,
}

#[derive(Serialize)]
pub struct Units {
    #[serde(rename = "ssc:Unit")]
    pub units: Vec<Unit>,
}

#[derive(Serialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "ssc:BaseUnit")]
    pub base_unit: BaseUnit,
}

/// Exponents of the SI base units; zero ones are left out (the schema's default).
#[derive(Serialize, Clone, Copy, PartialEq, Debug)]
pub struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    pub kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    pub m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    pub s: i32,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    pub a: i32,
    #[serde(rename = "@K", skip_serializing_if = "is_zero")]
    pub k: i32,
    #[serde(rename = "@mol", skip_serializing_if = "is_zero")]
    pub mol: i32,
    #[serde(rename = "@cd", skip_serializing_if = "is_zero")]
    pub cd: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    pub rad: i32,
    #[serde(rename = "@factor", skip_serializing_if = "is_one")]
    pub factor: f64,
    #[serde(rename = "@offset", skip_serializing_if = "is_zero_f64")]
    pub offset: f64,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

fn is_one(x: &f64) -> bool {
    *x == 1.0
}

fn is_zero_f64(x: &f64) -> bool {
    *x == 0.0
}

#[derive(Serialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: f64,
    #[serde(rename = "@stopTime")]
    pub stop_time: f64,
    /// OMSimulator's experiment settings (oms_annotation.rs).
    #[serde(rename = "ssd:Annotations")]
    pub annotations: Annotations,
}

/// The document with its XML declaration.
pub fn to_xml(ssd: &SystemStructureDescription) -> Result<String, String> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    ssd.serialize(ser)
        .map_err(|e| format!("writing SystemStructure.ssd: {e}"))?;
    Ok(format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"))
}
