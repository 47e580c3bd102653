//! What an .fmu declares about its variables, read from its
//! `modelDescription.xml` (FMI 2.0 or FMI 3.0): causality, type and unit of
//! each variable and the base units behind each unit name. The SSD takes
//! connector units from here, so it cannot disagree with the FMUs it packages.

use super::ssd::BaseUnit;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::io::{Cursor, Read};

#[derive(Deserialize)]
struct ModelDescriptionXml {
    #[serde(rename = "UnitDefinitions", default)]
    unit_definitions: UnitDefinitionsXml,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariablesXml,
}

#[derive(Deserialize, Default)]
struct UnitDefinitionsXml {
    #[serde(rename = "Unit", default)]
    units: Vec<UnitXml>,
}

#[derive(Deserialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "BaseUnit")]
    base_unit: Option<BaseUnitXml>,
}

/// FMI 2.0 BaseUnit, and SSP 1.0's ssc:BaseUnit alike: every attribute
/// optional, exponents default 0, factor 1.
#[derive(Deserialize, Default)]
pub(super) struct BaseUnitXml {
    #[serde(rename = "@kg", default)]
    kg: i32,
    #[serde(rename = "@m", default)]
    m: i32,
    #[serde(rename = "@s", default)]
    s: i32,
    #[serde(rename = "@A", default)]
    a: i32,
    #[serde(rename = "@K", default)]
    k: i32,
    #[serde(rename = "@mol", default)]
    mol: i32,
    #[serde(rename = "@cd", default)]
    cd: i32,
    #[serde(rename = "@rad", default)]
    rad: i32,
    #[serde(rename = "@factor")]
    factor: Option<f64>,
    #[serde(rename = "@offset")]
    offset: Option<f64>,
}

impl From<BaseUnitXml> for BaseUnit {
    fn from(b: BaseUnitXml) -> Self {
        BaseUnit {
            kg: b.kg,
            m: b.m,
            s: b.s,
            a: b.a,
            k: b.k,
            mol: b.mol,
            cd: b.cd,
            rad: b.rad,
            factor: b.factor.unwrap_or(1.0),
            offset: b.offset.unwrap_or(0.0),
        }
    }
}

#[derive(Deserialize)]
struct ModelVariablesXml {
    #[serde(rename = "$value", default)]
    variables: Vec<VariableXml>,
}

/// FMI 2.0's ScalarVariable, or one of FMI 3.0's typed variable elements.
#[derive(Deserialize)]
enum VariableXml {
    ScalarVariable(ScalarVariableXml),
    Float32(Fmi3VariableXml),
    Float64(Fmi3VariableXml),
    Int8(Fmi3VariableXml),
    UInt8(Fmi3VariableXml),
    Int16(Fmi3VariableXml),
    UInt16(Fmi3VariableXml),
    Int32(Fmi3VariableXml),
    UInt32(Fmi3VariableXml),
    Int64(Fmi3VariableXml),
    UInt64(Fmi3VariableXml),
    Boolean(Fmi3VariableXml),
    String(Fmi3VariableXml),
    Binary(Fmi3VariableXml),
    Enumeration(Fmi3VariableXml),
    Clock(Fmi3VariableXml),
}

impl VariableXml {
    /// (name, variable): FMI 3.0's Float32 and Float64 are SSP's Real.
    fn into_variable(self) -> (String, FmuVariable) {
        let causality = |c: Option<String>| c.unwrap_or_else(|| "local".to_string());
        match self {
            Self::ScalarVariable(v) => {
                let variable = FmuVariable {
                    causality: causality(v.causality),
                    is_real: v.real.is_some(),
                    unit: v.real.and_then(|r| r.unit),
                };
                (v.name, variable)
            }
            Self::Float32(v) | Self::Float64(v) => (
                v.name,
                FmuVariable {
                    causality: causality(v.causality),
                    is_real: true,
                    unit: v.unit,
                },
            ),
            Self::Int8(v)
            | Self::UInt8(v)
            | Self::Int16(v)
            | Self::UInt16(v)
            | Self::Int32(v)
            | Self::UInt32(v)
            | Self::Int64(v)
            | Self::UInt64(v)
            | Self::Boolean(v)
            | Self::String(v)
            | Self::Binary(v)
            | Self::Enumeration(v)
            | Self::Clock(v) => (
                v.name,
                FmuVariable {
                    causality: causality(v.causality),
                    is_real: false,
                    unit: None,
                },
            ),
        }
    }
}

#[derive(Deserialize)]
struct Fmi3VariableXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
}

#[derive(Deserialize)]
struct ScalarVariableXml {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RealXml>,
}

#[derive(Deserialize)]
struct RealXml {
    #[serde(rename = "@unit")]
    unit: Option<String>,
}

/// One variable as the SSD needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuVariable {
    /// The default when the attribute is absent is "local" (FMI 2.0 and 3.0).
    pub causality: String,
    pub is_real: bool,
    pub unit: Option<String>,
}

pub struct FmuInterface {
    pub variables: BTreeMap<String, FmuVariable>,
    pub units: BTreeMap<String, BaseUnit>,
}

/// Reads `modelDescription.xml` out of the .fmu archive `fmu`.
pub fn read(fmu: &[u8]) -> Result<FmuInterface, String> {
    let mut archive = zip::ZipArchive::new(Cursor::new(fmu)).map_err(|e| format!("not a zip archive: {e}"))?;
    let mut xml = String::new();
    archive
        .by_name("modelDescription.xml")
        .map_err(|e| format!("no modelDescription.xml: {e}"))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("reading modelDescription.xml: {e}"))?;
    let md: ModelDescriptionXml =
        quick_xml::de::from_str(&xml).map_err(|e| format!("parsing modelDescription.xml: {e}"))?;
    let variables = md
        .model_variables
        .variables
        .into_iter()
        .map(VariableXml::into_variable)
        .collect();
    let units = md
        .unit_definitions
        .units
        .into_iter()
        .map(|u| (u.name, u.base_unit.unwrap_or_default().into()))
        .collect();
    Ok(FmuInterface { variables, units })
}
