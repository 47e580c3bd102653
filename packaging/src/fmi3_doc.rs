//! The FMI 3.0 section of documentation/index.html: how the FMI 3.0
//! description differs from the FMI 2.0 one of the same table (the
//! independent variable, the arrays, the types and their functions, the
//! dependencies) and which FMI 3.0 features the FMU declares, from the same
//! capability flags the XML is written from.

use model_description::fmi3::{self, Fmi3Type};
use model_description::ModelInterface;

fn yes_no(flag: bool) -> &'static str {
    if flag {
        "true"
    } else {
        "false"
    }
}

fn arrays(model: &ModelInterface) -> String {
    let listed: Vec<String> = fmi3::variables(model)
        .filter_map(|v| {
            let n = v.dimension?;
            let rows = v.rows();
            Some(format!(
                "<li><code>{name}</code>: Float64, <code>&lt;Dimension start=\"{n}\"/&gt;</code>, value reference {vr}; element i is the FMI 2.0 \
                 variable <code>{name}[i]</code> (value references {first}&ndash;{last} there). Read it whole with \
                 <code>fmi3GetFloat64</code> and <code>nValues</code> = {n}.</li>",
                name = v.name,
                vr = v.value_reference,
                first = rows.start,
                last = rows.end - 1,
            ))
        })
        .collect();
    if listed.is_empty() {
        "<li>No array variables.</li>".to_string()
    } else {
        listed.concat()
    }
}

fn flags(model: &ModelInterface) -> String {
    let c = model.capabilities;
    let rows = [
        ("providesDirectionalDerivatives", c.provides_directional_derivative),
        ("providesAdjointDerivatives", c.provides_adjoint_derivatives),
        ("canGetAndSetFMUState", c.can_get_and_set_fmu_state),
        ("canSerializeFMUState", c.can_serialize_fmu_state),
        ("providesPerElementDependencies", c.provides_per_element_dependencies),
        ("providesEvaluateDiscreteStates", c.provides_evaluate_discrete_states),
        (
            "needsCompletedIntegratorStep (ME)",
            !c.completed_integrator_step_not_needed,
        ),
        (
            "canHandleVariableCommunicationStepSize (CS)",
            c.can_handle_variable_communication_step_size,
        ),
        ("providesIntermediateUpdate (CS)", c.provides_intermediate_update),
        ("mightReturnEarlyFromDoStep (CS)", c.might_return_early_from_do_step),
        (
            "canReturnEarlyAfterIntermediateUpdate (CS)",
            c.can_return_early_after_intermediate_update,
        ),
        ("hasEventMode (CS)", c.has_event_mode),
    ];
    let mut html: String = rows
        .iter()
        .map(|(name, value)| format!("<tr><td><code>{name}</code></td><td>{}</td></tr>\n", yes_no(*value)))
        .collect();
    html.push_str(&format!(
        "<tr><td><code>maxOutputDerivativeOrder (CS)</code></td><td>{}</td></tr>\n",
        c.max_output_derivative_order
    ));
    html
}

/// How many variables of each type the FMU declares.
fn type_counts(model: &ModelInterface) -> String {
    let count = |f: fn(&Fmi3Type) -> bool| fmi3::variables(model).filter(|v| f(&v.fmi3_type)).count();
    format!(
        "{} Float64 (time included), {} Int32, {} Enumeration",
        count(|t| *t == Fmi3Type::Float64),
        count(|t| *t == Fmi3Type::Int32),
        count(|t| matches!(t, Fmi3Type::Enumeration(_)))
    )
}

pub fn section(model: &ModelInterface) -> String {
    format!(
        r#"<h2>FMI 3.0</h2>
<p>This FMU is the FMI 3.0 twin of the FMI 2.0 one of the same name: the same variable table, the same binary, the same
results. Instantiate it with <code>fmi3InstantiateCoSimulation</code> or <code>fmi3InstantiateModelExchange</code> and the
instantiation token of <code>modelDescription.xml</code>. Its variables: {types}.</p>
<ul>
<li>Value references are those of the FMI 2.0 FMU, so one number means the same quantity in both standards. FMI 3.0's
independent variable is <code>time</code> (value reference {time_vr}, unit s), placed far above every table so that
variables added later never collide with it; <code>fmi3GetFloat64</code> on it gives the instance's current time.</li>
{arrays}
<li>Real variables are Float64 (<code>fmi3GetFloat64</code>/<code>fmi3SetFloat64</code>), <code>mre.nPad</code> is Int32
(<code>fmi3GetInt32</code>/<code>fmi3SetInt32</code>), and the enumerations (<code>&lt;EnumerationType&gt;</code>s of the
list below) are read and set with <code>fmi3GetInt64</code>/<code>fmi3SetInt64</code>, as FMI 3.0 asks.</li>
<li>The dependencies of <code>&lt;ModelStructure&gt;</code> are value references. Those of outputs and state derivatives
list, as FMI 3.0 section 2.4.8 defines the knowns, the inputs and continuous states they depend on (the FMI 2.0 lists),
the tunable parameters that act on them at once (<code>current</code> and the controller's gains; fixed parameters cannot
change after initialisation and are not listed) and <code>time</code> where the internal road makes them functions of time
(the road heights and the wheels' accelerations). Initial unknowns depend on every parameter and on the inputs they feed
through from, not on the start time.</li>
<li>No structural parameters, so no configuration mode: the array sizes are fixed. No clocks and no Scheduled Execution
interface. Co-Simulation without event mode, intermediate update or early return: each <code>fmi3DoStep</code>
integrates to the communication point, handling the rear tyre's entry inside the step, so
<code>eventHandlingNeeded</code> and <code>earlyReturn</code> are always false. FMI 3.0 has no counterpart of FMI 2.0's
input derivatives: inputs are held over a step (a position input is still extrapolated with its velocity input).</li>
</ul>
<table><tr><th>capability flag</th><th>value</th></tr>
{flags}</table>
"#,
        types = type_counts(model),
        time_vr = fmi3::TIME_VALUE_REFERENCE,
        arrays = arrays(model),
        flags = flags(model),
    )
}
