//! Writes `modelDescription.xml` (FMI 2.0) from the variable table; the
//! FMI 3.0 writer ([`fmi3`]) shares its units, log categories, default
//! experiment and attribute values. The serde types mirror the XML schema;
//! attributes carry serde's `@` prefix.
//!
//! `<ModelVariables>` lists the rows in the order of [`crate::listing`]:
//! every state before its derivative, value references unchanged. The
//! ScalarVariable indices of `<ModelStructure>` and of `derivative` are
//! positions in that listing ([`crate::listing::positions`]), not value
//! reference + 1.

pub mod fmi3;

use crate::attributes::{causality, initial, variability};
use crate::interface::{ModelInterface, DEFAULT_EXPERIMENT, LOG_CATEGORIES};
use crate::listing;
use crate::units::UNITS;
use crate::variables::{Causality, VarType, Variable, ENUMERATIONS};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@author")]
    author: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@copyright")]
    copyright: &'static str,
    #[serde(rename = "@license")]
    license: &'static str,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@generationDateAndTime")]
    generation_date_and_time: String,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    number_of_event_indicators: u32,
    #[serde(rename = "ModelExchange")]
    model_exchange: ModelExchange,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    unit_definitions: UnitDefinitions,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: TypeDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    model_structure: ModelStructure,
}

#[derive(Serialize)]
struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@completedIntegratorStepNotNeeded")]
    completed_integrator_step_not_needed: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    provides_directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

#[derive(Serialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base_unit: BaseUnitXml,
    #[serde(rename = "DisplayUnit")]
    display_units: Vec<DisplayUnitXml>,
}

#[derive(Serialize)]
struct BaseUnitXml {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i8,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i8,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i8,
    #[serde(rename = "@A", skip_serializing_if = "is_zero")]
    a: i8,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i8,
}

fn is_zero(x: &i8) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct DisplayUnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: f64,
}

#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "SimpleType")]
    types: Vec<SimpleType>,
}

#[derive(Serialize)]
struct SimpleType {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "Enumeration")]
    enumeration: EnumerationXml,
}

#[derive(Serialize)]
struct EnumerationXml {
    #[serde(rename = "Item")]
    items: Vec<ItemXml>,
}

#[derive(Serialize)]
struct ItemXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@value")]
    value: i32,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<CategoryXml>,
}

#[derive(Serialize)]
struct CategoryXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: String,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "@tolerance")]
    tolerance: f64,
    #[serde(rename = "@stepSize")]
    step_size: f64,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<RealXml>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<IntegerXml>,
    #[serde(rename = "Enumeration", skip_serializing_if = "Option::is_none")]
    enumeration: Option<EnumerationVarXml>,
}

#[derive(Serialize)]
struct RealXml {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<f64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<f64>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<f64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<f64>,
    /// The ScalarVariable index of the state this is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<usize>,
}

#[derive(Serialize)]
struct IntegerXml {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct EnumerationVarXml {
    #[serde(rename = "@declaredType")]
    declared_type: &'static str,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
    #[serde(rename = "Derivatives")]
    derivatives: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<UnknownXml>,
}

/// `dependencies` lists the ScalarVariable indices of the knowns an unknown
/// depends on: for outputs and derivatives the continuous states and inputs,
/// for initial unknowns the inputs and the parameters (initial="exact").
#[derive(Serialize)]
struct UnknownXml {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

/// Integer-valued attributes are held as f64 in the table; they are exact.
fn as_int(x: Option<f64>) -> Option<i32> {
    x.map(|v| v as i32)
}

fn scalar_variable(model: &ModelInterface, index: &[usize], vr: usize, v: &Variable) -> ScalarVariable {
    let (mut real, mut integer, mut enumeration) = (None, None, None);
    match v.var_type {
        VarType::Real => {
            let derivative = v
                .derivative
                .and_then(|state| model.vr(state))
                .and_then(|state| index.get(state as usize).copied());
            real = Some(RealXml {
                unit: v.unit,
                display_unit: v.display_unit,
                min: v.min,
                max: v.max,
                nominal: v.nominal,
                start: v.start,
                derivative,
            })
        }
        VarType::Integer => {
            integer = Some(IntegerXml {
                min: as_int(v.min),
                max: as_int(v.max),
                start: as_int(v.start),
            })
        }
        VarType::Enumeration(name) => {
            enumeration = Some(EnumerationVarXml {
                declared_type: name,
                start: as_int(v.start),
            })
        }
    }
    ScalarVariable {
        name: v.name,
        value_reference: vr as u32,
        description: v.description,
        causality: causality(v.causality),
        variability: variability(v.variability),
        initial: v.initial.map(initial),
        real,
        integer,
        enumeration,
    }
}

/// The ScalarVariable indices of `vars` (positions in the listing), ascending, as the attribute's list.
fn index_list<'a>(model: &ModelInterface, index: &[usize], vars: impl Iterator<Item = &'a Variable>) -> String {
    let mut indices: Vec<usize> = vars
        .filter_map(|v| model.vr(v.var))
        .filter_map(|vr| index.get(vr as usize).copied())
        .collect();
    indices.sort_unstable();
    indices.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
}

fn model_structure(model: &ModelInterface) -> ModelStructure {
    let index = listing::positions(model);
    let unknown = |v: &Variable, dependencies: String| UnknownXml {
        index: model
            .vr(v.var)
            .and_then(|vr| index.get(vr as usize).copied())
            .unwrap_or(0),
        dependencies,
    };
    // Outputs and initial unknowns in listing order (ascending index, as FMI 2.0
    // requires of <InitialUnknowns>); derivatives in the state vector's order.
    let listed: Vec<&Variable> = listing::listing_order(model)
        .into_iter()
        .filter_map(|row| model.variables.get(row))
        .collect();
    let outputs = listed
        .iter()
        .copied()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| unknown(v, index_list(model, &index, model.knowns(v))))
        .collect();
    let derivatives = model
        .states()
        .map(|(_, d)| unknown(d, index_list(model, &index, model.knowns(d))))
        .collect();
    // Every output, calculated parameter, state and derivative is
    // initial="calculated": all are initial unknowns. At initialisation they
    // depend on the inputs they feed through from and on the parameters.
    let initial_unknowns = listed
        .iter()
        .copied()
        .filter(|v| model.is_initial_unknown(v))
        .map(|v| unknown(v, index_list(model, &index, model.initial_knowns(v))))
        .collect();
    ModelStructure {
        outputs: Unknowns { unknowns: outputs },
        derivatives: Unknowns { unknowns: derivatives },
        initial_unknowns: Unknowns {
            unknowns: initial_unknowns,
        },
    }
}

/// The root element's `author` and `copyright`; its `version` and `license` are the workspace's
/// (`[workspace.package]` in the root Cargo.toml), shared by every crate and the Python package.
pub const AUTHOR: &str = "mrbd-fmu contributors";
pub const COPYRIGHT: &str = "Copyright (c) 2026 mrbd-fmu contributors";

fn generation_tool() -> String {
    format!("mrbd-fmu packaging {}", env!("CARGO_PKG_VERSION"))
}

fn unit_definitions() -> UnitDefinitions {
    UnitDefinitions {
        units: UNITS
            .iter()
            .map(|u| UnitXml {
                name: u.name,
                base_unit: BaseUnitXml {
                    kg: u.base[0],
                    m: u.base[1],
                    s: u.base[2],
                    a: u.base[3],
                    rad: u.base[7],
                },
                display_units: u
                    .display
                    .iter()
                    .map(|d| DisplayUnitXml {
                        name: d.name,
                        factor: d.factor,
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// The log categories, each description passed through `describe` (which
/// names the standard's functions).
fn log_categories(describe: impl Fn(&str) -> String) -> LogCategories {
    LogCategories {
        categories: LOG_CATEGORIES
            .iter()
            .map(|&(name, description)| CategoryXml {
                name,
                description: describe(description),
            })
            .collect(),
    }
}

fn default_experiment() -> DefaultExperiment {
    DefaultExperiment {
        start_time: DEFAULT_EXPERIMENT.start_time,
        stop_time: DEFAULT_EXPERIMENT.stop_time,
        tolerance: DEFAULT_EXPERIMENT.tolerance,
        step_size: DEFAULT_EXPERIMENT.step_size,
    }
}

/// The document with its XML declaration, indented by two spaces.
fn document(root: &impl Serialize) -> Result<String, quick_xml::SeError> {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    root.serialize(ser)?;
    Ok(format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n"))
}

fn model_description(model: &ModelInterface, guid: String, generation_date_and_time: &str) -> ModelDescription {
    let c = model.capabilities;
    ModelDescription {
        fmi_version: "2.0",
        model_name: model.identifier,
        guid,
        description: model.description.to_string(),
        author: AUTHOR,
        version: env!("CARGO_PKG_VERSION"),
        copyright: COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        generation_tool: generation_tool(),
        generation_date_and_time: generation_date_and_time.to_string(),
        variable_naming_convention: "structured",
        number_of_event_indicators: model.event_indicator_count() as u32,
        model_exchange: ModelExchange {
            model_identifier: model.identifier,
            needs_execution_tool: c.needs_execution_tool,
            completed_integrator_step_not_needed: c.completed_integrator_step_not_needed,
            can_be_instantiated_only_once_per_process: c.can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions: c.can_not_use_memory_management_functions,
            can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
            can_serialize_fmu_state: c.can_serialize_fmu_state,
            provides_directional_derivative: c.provides_directional_derivative,
        },
        co_simulation: CoSimulation {
            model_identifier: model.identifier,
            needs_execution_tool: c.needs_execution_tool,
            can_handle_variable_communication_step_size: c.can_handle_variable_communication_step_size,
            can_interpolate_inputs: c.can_interpolate_inputs,
            max_output_derivative_order: c.max_output_derivative_order,
            can_run_asynchronuously: c.can_run_asynchronuously,
            can_be_instantiated_only_once_per_process: c.can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions: c.can_not_use_memory_management_functions,
            can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
            can_serialize_fmu_state: c.can_serialize_fmu_state,
            provides_directional_derivative: c.provides_directional_derivative,
        },
        unit_definitions: unit_definitions(),
        type_definitions: TypeDefinitions {
            types: ENUMERATIONS
                .iter()
                .map(|e| SimpleType {
                    name: e.name,
                    description: e.description,
                    enumeration: EnumerationXml {
                        items: e
                            .items
                            .iter()
                            .map(|&(name, value, description)| ItemXml {
                                name,
                                value,
                                description,
                            })
                            .collect(),
                    },
                })
                .collect(),
        },
        log_categories: log_categories(str::to_string),
        default_experiment: default_experiment(),
        model_variables: model_variables(model),
        model_structure: model_structure(model),
    }
}

/// The rows in listing order, each with its value reference.
fn model_variables(model: &ModelInterface) -> ModelVariables {
    let index = listing::positions(model);
    ModelVariables {
        variables: listing::listing_order(model)
            .into_iter()
            .filter_map(|vr| model.variables.get(vr).map(|v| scalar_variable(model, &index, vr, v)))
            .collect(),
    }
}

/// The complete `modelDescription.xml`. `generation_date_and_time` must be
/// an xs:dateTime such as `2026-12-12T10:00:00Z`.
pub fn model_description_xml(
    model: &ModelInterface,
    generation_date_and_time: &str,
) -> Result<String, quick_xml::SeError> {
    document(&model_description(
        model,
        crate::guid::guid(model),
        generation_date_and_time,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_lists_every_variable_with_its_reference() -> Result<(), quick_xml::SeError> {
        for model in crate::MODELS {
            let xml = model_description_xml(model, "2026-01-01T00:00:00Z")?;
            for (vr, v) in model.variables.iter().enumerate() {
                let needle = format!("name=\"{}\" valueReference=\"{vr}\"", v.name);
                assert!(xml.contains(&needle), "missing {needle}");
            }
            assert!(xml.contains("variableNamingConvention=\"structured\""));
            assert!(xml.contains(&crate::guid::guid(model)));
        }
        Ok(())
    }

    fn dependencies_of(xml: &str, list: &str, index: u32) -> Vec<u32> {
        let section = xml
            .split(&format!("<{list}>"))
            .nth(1)
            .and_then(|s| s.split(&format!("</{list}>")).next())
            .unwrap_or("");
        let needle = format!("<Unknown index=\"{index}\" dependencies=\"");
        let deps = section
            .split(&needle)
            .nth(1)
            .and_then(|s| s.split('"').next())
            .unwrap_or("MISSING");
        deps.split_whitespace().map(|d| d.parse().unwrap_or(0)).collect()
    }

    #[test]
    fn the_pack_declares_what_its_outputs_depend_on() -> Result<(), quick_xml::SeError> {
        let pack = &crate::PACK;
        let xml = model_description_xml(pack, "2026-01-01T00:00:00Z")?;
        let index = listing::positions(pack);
        let idx = |name| {
            pack.find(name)
                .and_then(|v| pack.vr(v.var))
                .map_or(0, |vr| index[vr as usize] as u32)
        };
        // The force on the chassis: the chassis motion (inputs) and the battery's states, not the commands.
        let force = dependencies_of(&xml, "Outputs", idx("pack.force"));
        for name in [
            "chassis.z",
            "chassis.theta",
            "chassis.v",
            "chassis.omega",
            "battery.z",
            "battery.v",
            "control.front.coilCurrent",
        ] {
            assert!(
                force.contains(&idx(name)),
                "pack.force should depend on {name}: {force:?}"
            );
        }
        assert!(
            !force.contains(&idx("mount.front.currentCommand")) && !force.contains(&idx("mount.energy")),
            "{force:?}"
        );
        // A state output depends on itself only; its derivative is declared with the state's index.
        assert_eq!(
            dependencies_of(&xml, "Outputs", idx("battery.z")),
            vec![idx("battery.z")]
        );
        assert_eq!(
            dependencies_of(&xml, "Derivatives", idx("battery.v")),
            vec![idx("battery.v")]
        );
        assert!(xml.contains(&format!("derivative=\"{}\"", idx("battery.z"))));
        // At initialisation the knowns are the inputs and the parameters.
        let initial = dependencies_of(&xml, "InitialUnknowns", idx("pack.force"));
        assert!(
            initial.contains(&idx("chassis.z"))
                && initial.contains(&idx("vehicle.m_b"))
                && !initial.contains(&idx("battery.z")),
            "{initial:?}"
        );
        Ok(())
    }
}
