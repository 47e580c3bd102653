//! The Model Exchange section of documentation/index.html: the continuous
//! states in the order of the state vector, their derivatives and nominal
//! values from the variable table, the events, and how the bolted and
//! passive variants fill the fixed state vector.

use crate::standard::Standard;
use model_description::{ModelInterface, Var};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

fn state_rows(model: &ModelInterface) -> String {
    let mut rows = String::new();
    for (k, (state, derivative)) in model.states().enumerate() {
        rows.push_str(&format!(
            "<tr><td>{k}</td><td><code>{}</code></td><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td></tr>\n",
            escape(state.name),
            escape(state.unit.unwrap_or("")),
            escape(derivative.name),
            escape(derivative.unit.unwrap_or("")),
            state.nominal.map_or(String::new(), |n| n.to_string()),
        ));
    }
    rows
}

fn has(model: &ModelInterface, var: Var) -> bool {
    model.variables.iter().any(|v| v.var == var)
}

/// The model-structure names that differ between the standards: the list of
/// state derivatives, where the event indicators are declared, the integrator-step flag.
fn names(standard: Standard) -> [&'static str; 3] {
    match standard {
        Standard::Fmi2 => [
            "<code>&lt;ModelStructure&gt;&lt;Derivatives&gt;</code>",
            "(<code>numberOfEventIndicators</code>)",
            "(<code>completedIntegratorStepNotNeeded</code> = false)",
        ],
        Standard::Fmi3 => [
            "<code>&lt;ModelStructure&gt;&lt;ContinuousStateDerivative&gt;</code> elements",
            "(<code>&lt;EventIndicator&gt;</code> elements)",
            "(<code>needsCompletedIntegratorStep</code> = true)",
        ],
    }
}

pub fn section(model: &ModelInterface, standard: Standard) -> String {
    let n = model.states().count();
    let [derivatives, indicators_declared, completed_step] = names(standard);
    let indicators = if model.event_indicator_count() > 0 {
        format!(
            "<li>Two state events {indicators_declared}: the tyres' contact indicators <code>tyre.front.contactIndicator</code>
and <code>tyre.rear.contactIndicator</code> (static load plus the linear dynamic tyre force). With
<code>tyre.contact</code> = unilateral the tyre force has a kink where one crosses zero (a wheel leaves the road or
lands); the event update changes nothing there. The floor of rho_hat and the clamp of external current commands are
continuous; the solver steps through them under its error control, as the Co-Simulation integrator does.</li>"
        )
    } else {
        "<li>No state events: the floor of rho_hat and the clamp of external current commands are continuous; the
solver steps through them under its error control, as the Co-Simulation integrator does.</li>"
            .to_string()
    };
    let events = if has(model, Var::Speed) {
        "<li>One time event: the rear tyre's entry onto the sine at start time + L/v (its road velocity jumps there).
It is announced with <code>nextEventTimeDefined</code> from the first <code>fmi2NewDiscreteStates</code> on; until the
host has handled it in event mode, the rear road is flat up to and including that instant, so a solver that stops
there integrates a smooth system on either side. The front tyre's entry is the start time itself. With
<code>road.source</code> = external or at speed 0 there is no event.</li>"
    } else {
        "<li>No events: the chassis motion comes in through the inputs.</li>"
    };
    let bolted = if has(model, Var::Mount) {
        "<li><code>mount</code> = bolted keeps all states: the battery's (<code>battery.z</code>, <code>battery.v</code>,
<code>battery.theta</code>, <code>battery.omega</code>) then integrate the chassis's motion at x_b = &minus;(r_f + r_r)/2
(battery.v' = chassis.a &minus; x_b&middot;chassis.alpha, battery.omega' = chassis.alpha), so they equal the
chassis-derived values that Co-Simulation reports up to the host's solver error, and
<code>mount.energy</code> stays 0.</li>"
    } else {
        ""
    };
    let controller = if has(model, Var::ControlMode) {
        "<li><code>control.mode</code> = passive freezes the controller's states (derivative 0): <code>control.rhoHat</code> at
1/(initialMassRatio&middot;m_b), <code>control.gHat[1..4]</code> at 0 and the coil states at 2 A; the mounts then
use the parameter <code>current</code>, reported by <code>mount.*.current</code>. With semiActive all seven evolve; with
external the two coil states follow the command inputs and the estimates stay frozen.</li>"
    } else {
        ""
    };
    format!(
        r#"<h2>Model Exchange</h2>
<p>The same binary serves Model Exchange: instantiate with <code>fmi2ModelExchange</code> and the host's solver
integrates the {n} continuous states below (the order of {derivatives}).
The nominal values (<code>fmi2GetNominalsOfContinuousStates</code>) are the scales of the Co-Simulation
integrator's absolute tolerance: 1 mm, 1 mrad, 1 mm/s, 1 mJ, 1 mA. Parameters mean the same in both interfaces;
every parameter that works in Co-Simulation works in Model Exchange, with the same results up to the two solvers'
tolerances.</p>
<table><tr><th>k</th><th>state</th><th>unit</th><th>derivative</th><th>unit</th><th>nominal</th></tr>
{rows}</table>
<ul>
{events}
{indicators}
{bolted}
{controller}
<li>Inputs hold the value set last (the host's solver evaluates its own inputs at the times it chooses); in
Co-Simulation a position input is extrapolated with its velocity input inside a step.</li>
<li>Tunable parameters (<code>current</code> and the controller's gains) can be set in event mode; in
continuous-time mode only inputs can be set. <code>fmi2CompletedIntegratorStep</code> is to be called after every
accepted step {completed_step}: the validity monitors watch it, and when an episode starts it asks for event
mode (<code>enterEventMode</code>), where the <code>validity.*</code> counts change (Integer outputs are
discrete). The physics does not need it: a host that skips it gets the same trajectory, and the monitors then
watch the event instants only.</li>
<li><code>fmi2GetDirectionalDerivative</code> is exact (one evaluation of the equations in dual numbers): outputs,
state derivatives and local values with respect to the inputs and the continuous states; with respect to
parameters it is not provided. A state derivative that is not finite at a trial state (far outside the model's
range) gives <code>fmi2Discard</code>, so that a solver can retry with a smaller step.</li>
</ul>
"#,
        rows = state_rows(model),
    )
}
