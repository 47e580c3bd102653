//! Writes the FMI 3.0 `modelDescription.xml` from the FMI 3.0 view of the
//! table (crate::fmi3). The serde types mirror fmi3ModelDescription.xsd and
//! its includes (fmi3InterfaceType, fmi3Variable, fmi3Type,
//! fmi3VariableDependency); units, log categories and the default experiment
//! are the FMI 2.0 writer's.

use super::{
    as_int, causality, default_experiment, document, generation_tool, initial, log_categories, unit_definitions,
    variability, DefaultExperiment, LogCategories, UnitDefinitions, AUTHOR, COPYRIGHT,
};
use crate::fmi3::{self as view, Fmi3Type, Fmi3Variable};
use crate::interface::ModelInterface;
use crate::variables::{Variable, ENUMERATIONS};
use serde::Serialize;

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: &'static str,
    #[serde(rename = "@instantiationToken")]
    instantiation_token: String,
    #[serde(rename = "@description")]
    description: &'static str,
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

/// The attributes of fmi3InterfaceType that every interface element has.
#[derive(Serialize, Clone)]
struct InterfaceFlags {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    provides_directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    provides_adjoint_derivatives: bool,
    #[serde(rename = "@providesPerElementDependencies")]
    provides_per_element_dependencies: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    provides_evaluate_discrete_states: bool,
}

/// fmi3ModelExchange.
#[derive(Serialize)]
struct ModelExchange {
    #[serde(flatten)]
    common: InterfaceFlags,
    #[serde(rename = "@needsCompletedIntegratorStep")]
    needs_completed_integrator_step: bool,
}

/// fmi3CoSimulation. fixedInternalStepSize is left out: the integrator's
/// steps follow its error control.
#[derive(Serialize)]
struct CoSimulation {
    #[serde(flatten)]
    common: InterfaceFlags,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@providesIntermediateUpdate")]
    provides_intermediate_update: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    might_return_early_from_do_step: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    can_return_early_after_intermediate_update: bool,
    #[serde(rename = "@hasEventMode")]
    has_event_mode: bool,
}

#[derive(Serialize)]
struct TypeDefinitions {
    #[serde(rename = "EnumerationType")]
    types: Vec<EnumerationType>,
}

#[derive(Serialize)]
struct EnumerationType {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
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
struct ModelVariables {
    #[serde(rename = "$value")]
    variables: Vec<VariableXml>,
}

/// One element of the fmi3Variable choice; the variant names the element.
#[derive(Serialize)]
enum VariableXml {
    Float64(Float64Xml),
    Int32(Int32Xml),
    Enumeration(EnumerationXml),
}

/// The attributes of fmi3AbstractVariable and fmi3InitializableVariable.
#[derive(Serialize)]
struct Common {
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
}

#[derive(Serialize)]
struct Float64Xml {
    #[serde(flatten)]
    common: Common,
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
    /// The value reference of the state this is the derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<u32>,
    #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty")]
    dimensions: Vec<DimensionXml>,
}

#[derive(Serialize)]
struct Int32Xml {
    #[serde(flatten)]
    common: Common,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct EnumerationXml {
    #[serde(flatten)]
    common: Common,
    #[serde(rename = "@declaredType")]
    declared_type: &'static str,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

/// A fixed array size (no structural parameter sets it).
#[derive(Serialize)]
struct DimensionXml {
    #[serde(rename = "@start")]
    start: usize,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Output")]
    outputs: Vec<UnknownXml>,
    #[serde(rename = "ContinuousStateDerivative")]
    derivatives: Vec<UnknownXml>,
    #[serde(rename = "InitialUnknown")]
    initial_unknowns: Vec<UnknownXml>,
    #[serde(rename = "EventIndicator")]
    event_indicators: Vec<UnknownXml>,
}

/// fmi3Unknown: `dependencies` lists value references (FMI 3.0), an empty
/// list meaning "depends on no known".
#[derive(Serialize)]
struct UnknownXml {
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@dependencies")]
    dependencies: String,
}

fn time_variable() -> VariableXml {
    VariableXml::Float64(Float64Xml {
        common: Common {
            name: view::TIME_NAME,
            value_reference: view::TIME_VALUE_REFERENCE,
            description: view::TIME_DESCRIPTION,
            causality: "independent",
            variability: "continuous",
            initial: None,
        },
        unit: Some(view::TIME_UNIT),
        display_unit: None,
        min: None,
        max: None,
        nominal: None,
        start: None,
        derivative: None,
        dimensions: vec![],
    })
}

fn model_variable(model: &ModelInterface, v: &Fmi3Variable, row: &Variable) -> VariableXml {
    let common = Common {
        name: v.name,
        value_reference: v.value_reference,
        description: row.description,
        causality: causality(row.causality),
        variability: variability(row.variability),
        initial: row.initial.map(initial),
    };
    match v.fmi3_type {
        Fmi3Type::Float64 => VariableXml::Float64(Float64Xml {
            common,
            unit: row.unit,
            display_unit: row.display_unit,
            min: row.min,
            max: row.max,
            nominal: row.nominal,
            start: row.start,
            derivative: row.derivative.and_then(|state| view::value_reference(model, state)),
            dimensions: v.dimension.map(|start| DimensionXml { start }).into_iter().collect(),
        }),
        Fmi3Type::Int32 => VariableXml::Int32(Int32Xml {
            common,
            min: as_int(row.min),
            max: as_int(row.max),
            start: as_int(row.start),
        }),
        Fmi3Type::Enumeration(declared_type) => VariableXml::Enumeration(EnumerationXml {
            common,
            declared_type,
            start: as_int(row.start),
        }),
    }
}

fn reference_list(refs: &[u32]) -> String {
    refs.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
}

/// The `<ModelStructure>` entry of `v` (a table variable) with `dependencies`.
fn unknown(
    model: &ModelInterface,
    v: Fmi3Variable,
    dependencies: fn(&ModelInterface, &Variable) -> Vec<u32>,
) -> UnknownXml {
    let refs = v.row(model).map(|row| dependencies(model, row)).unwrap_or_default();
    UnknownXml {
        value_reference: v.value_reference,
        dependencies: reference_list(&refs),
    }
}

fn model_structure(model: &ModelInterface) -> ModelStructure {
    ModelStructure {
        outputs: view::outputs(model)
            .map(|v| unknown(model, v, view::dependencies))
            .collect(),
        derivatives: view::state_derivatives(model)
            .map(|v| unknown(model, v, view::dependencies))
            .collect(),
        initial_unknowns: view::initial_unknowns(model)
            .map(|v| unknown(model, v, view::initial_dependencies))
            .collect(),
        event_indicators: view::variables(model)
            .filter(|v| {
                v.row(model)
                    .is_some_and(|r| model.event_indicators().any(|e| e.var == r.var))
            })
            .map(|v| unknown(model, v, view::dependencies))
            .collect(),
    }
}

/// A log category's text with the FMI 3.0 function names.
fn fmi3_names(description: &str) -> String {
    description.replace("fmi2", "fmi3")
}

fn model_description(model: &ModelInterface, generation_date_and_time: &str) -> ModelDescription {
    let c = model.capabilities;
    let common = InterfaceFlags {
        model_identifier: model.identifier,
        needs_execution_tool: c.needs_execution_tool,
        can_be_instantiated_only_once_per_process: c.can_be_instantiated_only_once_per_process,
        can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
        can_serialize_fmu_state: c.can_serialize_fmu_state,
        provides_directional_derivatives: c.provides_directional_derivative,
        provides_adjoint_derivatives: c.provides_adjoint_derivatives,
        provides_per_element_dependencies: c.provides_per_element_dependencies,
        provides_evaluate_discrete_states: c.provides_evaluate_discrete_states,
    };
    let variables = view::variables(model)
        .map(|v| match v.row(model) {
            Some(row) => model_variable(model, &v, row),
            None => time_variable(),
        })
        .collect();
    ModelDescription {
        fmi_version: "3.0",
        model_name: model.identifier,
        instantiation_token: crate::guid::instantiation_token(model),
        description: model.description,
        author: AUTHOR,
        version: env!("CARGO_PKG_VERSION"),
        copyright: COPYRIGHT,
        license: env!("CARGO_PKG_LICENSE"),
        generation_tool: generation_tool(),
        generation_date_and_time: generation_date_and_time.to_string(),
        variable_naming_convention: "structured",
        model_exchange: ModelExchange {
            common: common.clone(),
            needs_completed_integrator_step: !c.completed_integrator_step_not_needed,
        },
        co_simulation: CoSimulation {
            common,
            can_handle_variable_communication_step_size: c.can_handle_variable_communication_step_size,
            max_output_derivative_order: c.max_output_derivative_order,
            provides_intermediate_update: c.provides_intermediate_update,
            might_return_early_from_do_step: c.might_return_early_from_do_step,
            can_return_early_after_intermediate_update: c.can_return_early_after_intermediate_update,
            has_event_mode: c.has_event_mode,
        },
        unit_definitions: unit_definitions(),
        type_definitions: TypeDefinitions {
            types: ENUMERATIONS
                .iter()
                .map(|e| EnumerationType {
                    name: e.name,
                    description: e.description,
                    items: e
                        .items
                        .iter()
                        .map(|&(name, value, description)| ItemXml {
                            name,
                            value,
                            description,
                        })
                        .collect(),
                })
                .collect(),
        },
        log_categories: log_categories(fmi3_names),
        default_experiment: default_experiment(),
        model_variables: ModelVariables { variables },
        model_structure: model_structure(model),
    }
}

/// The complete FMI 3.0 `modelDescription.xml`. `generation_date_and_time`
/// must be an xs:dateTime such as `2026-12-12T10:00:00Z`.
pub fn model_description_xml(
    model: &ModelInterface,
    generation_date_and_time: &str,
) -> Result<String, quick_xml::SeError> {
    document(&model_description(model, generation_date_and_time))
}

#[cfg(test)]
mod tests;
