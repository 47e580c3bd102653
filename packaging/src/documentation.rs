//! `documentation/index.html`: what the model is, its variables (from the
//! same table as the XML), its sign conventions and how to use it. One page
//! for both standards: written with FMI 2.0's function names, which
//! [`Standard::functions`] renames for FMI 3.0; the few statements that
//! differ are chosen by the standard.

use crate::build::Built;
use crate::standard::Standard;
use model_description::fmi3;
use model_description::variables::{Causality, VarType, Variability, Variable};
use model_description::{ModelInterface, ModelKind, ENUMERATIONS};

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn number(x: Option<f64>) -> String {
    x.map_or(String::new(), |v| format!("{v}"))
}

/// (name, value reference, type, table row) of each variable as `standard`
/// declares it: FMI 3.0 folds the linear modes into two arrays.
fn declared(model: &ModelInterface, standard: Standard) -> Vec<(&'static str, u32, String, &'static Variable)> {
    match standard {
        Standard::Fmi2 => model
            .variables
            .iter()
            .enumerate()
            .map(|(vr, v)| {
                let kind = match v.var_type {
                    VarType::Real => "Real".to_string(),
                    VarType::Integer => "Integer".to_string(),
                    VarType::Enumeration(e) => format!("Enumeration {e}"),
                };
                (v.name, vr as u32, kind, v)
            })
            .collect(),
        Standard::Fmi3 => fmi3::variables(model)
            .filter_map(|x| {
                let row = x.row(model)?;
                let kind = match (x.fmi3_type, x.dimension) {
                    (fmi3::Fmi3Type::Enumeration(e), _) => format!("Enumeration {e}"),
                    (t, Some(n)) => format!("{}[{n}]", t.element()),
                    (t, None) => t.element().to_string(),
                };
                Some((x.name, x.value_reference, kind, row))
            })
            .collect(),
    }
}

fn variable_rows(model: &ModelInterface, standard: Standard, causality: Causality) -> String {
    let mut rows = String::new();
    for (name, vr, kind, v) in declared(model, standard)
        .into_iter()
        .filter(|(_, _, _, v)| v.causality == causality)
    {
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} (shown in {d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{kind}</td><td>{variability}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(name),
            vr,
            escape(&unit),
            number(v.start),
            number(v.min),
            number(v.max),
            escape(v.description)
        ));
    }
    rows
}

fn enumeration_list() -> String {
    let mut html = String::new();
    for e in ENUMERATIONS {
        html.push_str(&format!("<li><code>{}</code>: {}<ul>", e.name, escape(e.description)));
        for (name, value, description) in e.items {
            html.push_str(&format!(
                "<li>{value} = <code>{name}</code>: {}</li>",
                escape(description)
            ));
        }
        html.push_str("</ul></li>\n");
    }
    html
}

/// The values of the parameter set `optimized` and where they come from:
/// the paper's Table 1, or an mrbd-fit result built in by `--mre-params`.
fn optimized_section() -> String {
    use model_description::mre_optimized::{AT_1A_AND_2A, FITTED};
    let source = match FITTED {
        Some(f) => format!(
            "Fitted by {} to {} (result file <code>{}</code>, fit date {}): RMSE {:.4} N at 1 A and {:.4} N at 2 A. \
             The test rig's force offset F0 is not used in the vehicle.",
            escape(f.tool),
            escape(f.inputs),
            escape(f.result_file),
            escape(f.fit_date),
            f.rmse_n[0],
            f.rmse_n[1]
        ),
        None => "The paper's Table 1 &quot;Optimized&quot; 1A*/2A*.".to_string(),
    };
    let rows: String = AT_1A_AND_2A
        .iter()
        .zip(["1 A", "2 A"])
        .map(|(p, i)| {
            format!(
                "<tr><td>{i}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                p[0], p[1], p[2], p[3]
            )
        })
        .collect();
    format!(
        "<p>{source}</p>\n<table><tr><th>current</th><th>k0 [N/mm]</th><th>c0 [N&middot;s/mm]</th><th>&alpha; [N]</th><th>&beta; [1/mm]</th></tr>\n\
         {rows}</table>\n<p>In SI k0 and c0 are &times;1000 (N/m, N&middot;s/m) and &beta; &times;1000 (1/m); the current rule above applies.</p>"
    )
}

/// Each binary's folder under `binaries/` in `standard`, where it runs and how it was built.
fn binary_list(standard: Standard, binaries: &[Built]) -> String {
    binaries
        .iter()
        .flat_map(|b| standard.binaries(b).into_iter().map(move |(folder, _)| (b, folder)))
        .map(|(b, folder)| {
            let moved = if standard == Standard::Fmi3 || b.folder == b.platform.folder() {
                String::new()
            } else {
                format!(" &mdash; placed in <code>{}</code> for importers that look there on these machines, so this FMU is for them only", b.folder)
            };
            let (runs_on, how) = (escape(b.platform.row().runs_on), escape(&b.how));
            format!("<li><code>binaries/{folder}/</code>: {runs_on}{moved}; built by {how}; its imports and exports checked at packaging</li>\n")
        })
        .collect()
}

/// How inputs move inside a step: FMI 3.0 has no fmi3SetInputDerivatives.
fn extrapolation(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => {
            "Inside a step the positions are extrapolated with the \
velocity inputs (or with their derivatives from fmi2SetRealInputDerivatives) and the velocities with their \
derivatives;"
        }
        Standard::Fmi3 => {
            "Inside a step the positions are extrapolated with the velocity inputs and the velocities are held;"
        }
    }
}

/// What this FMU is for, before the model description they share.
fn role(model: &ModelInterface, standard: Standard) -> String {
    match model.kind {
        ModelKind::HalfCar => "<p>The whole half-car. With <code>road.source</code> = external the tyres follow the road inputs; \
with <code>control.mode</code> = semiActive the adaptive sliding-mode controller (<a href=\"controller.html\">controller.html</a>) sets the coil \
currents through the clipped on-off law and a first-order coil lag; with external they follow the current-command inputs.</p>"
            .to_string(),
        ModelKind::Pack => format!("<p><b>MRBDPack</b> is the battery pack on its two MRE mounts, for attaching to your own chassis \
model: give it the chassis CG motion (<code>chassis.z</code>, <code>chassis.theta</code>, <code>chassis.v</code>, \
<code>chassis.omega</code>) and apply <code>pack.force</code> and <code>pack.moment</code> to the chassis at its CG. \
Coupled with HalfCarBody it reproduces MRBDHalfCar. {} fmi2GetRealOutputDerivatives gives the rates of the force and moment, and \
fmi2GetDirectionalDerivative their sensitivities to the inputs.</p>", extrapolation(standard)),
        ModelKind::Body => "<p><b>HalfCarBody</b> is the half-car without its battery pack (chassis and two wheels on the \
sinusoidal road), loaded at the chassis CG by <code>pack.force</code> (up) and <code>pack.moment</code> (nose-down); it \
stands in for a user's vehicle model. fmi2GetRealOutputDerivatives gives the chassis velocities and accelerations.</p>"
            .to_string(),
        ModelKind::FullCar => "<p><b>MRBDFullCar</b> is the full vehicle: the chassis heaves, pitches and rolls on four \
wheels, and the battery pack heaves, pitches and rolls on four MRE pads, one at each corner (or is bolted). Each side \
has its own track: the sine with <code>road.phaseLeftRight</code>, ISO 8608 roads with <code>road.iso.seed</code> \
(left) and <code>road.iso.seedRight</code>, the bump on <code>road.bump.sides</code>, or the road inputs \
<code>road.frontLeft.z</code> &hellip; With the same road on both sides and each corner half of MRBDHalfCar's axle \
values (the defaults), its heave and pitch are MRBDHalfCar's and its roll stays zero. Names mean what they mean in \
MRBDHalfCar; where the half car has a front and a rear, the full car has <code>.frontLeft</code>, \
<code>.frontRight</code>, <code>.rearLeft</code>, <code>.rearRight</code>; roll is <code>chassis.phi</code> and \
<code>battery.phi</code>, left side up positive.</p>"
            .to_string(),
        ModelKind::Pack4 => format!("<p><b>MRBDPack4</b> is the full car's battery pack on its four MRE pads, for \
attaching to a full-vehicle or multibody model by points: give it the vertical position and velocity of each pad's \
chassis attachment point (<code>attachment.frontLeft.z</code>, <code>attachment.frontLeft.v</code>, &hellip;, world \
frame, from static equilibrium) and apply each <code>pack.frontLeft.force</code> &hellip; to the chassis at that point \
(upward positive). The pads' points on the battery are the parameters <code>pad.frontLeft.x</code>, \
<code>pad.frontLeft.y</code>, &hellip; Coupled with FullCarBody it reproduces MRBDFullCar. {} \
fmi2GetDirectionalDerivative gives the forces' sensitivities to the inputs.</p>", extrapolation(standard)),
        ModelKind::FullBody => "<p><b>FullCarBody</b> is the full car without its battery pack (chassis heave, pitch \
and roll on four wheels, a road per side), loaded at the pads' chassis attachment points by \
<code>pack.frontLeft.force</code> &hellip; (upward positive), whose motion it returns as \
<code>attachment.frontLeft.z</code>, <code>attachment.frontLeft.v</code>, &hellip;; it stands in for a user's \
full-vehicle model.</p>"
            .to_string(),
    }
}

/// The first item of "Behaviour at the interface": what is exported and provided.
fn interface_summary(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => "Every one of the 44 FMI 2.0 functions (Model Exchange and Co-Simulation) is exported. FMU states can be saved, restored
and serialised: the bytes hold no pointers and carry a format version, the GUID, their length and a
checksum; a restored state continues bit-identically, also in another process. Input derivatives
(order 1) make an input a straight line over the following steps until its value is set again; output
derivatives (order 1) are central differences along the solution (~1e-9 relative); directional
derivatives are exact (see Model Exchange). Asynchronous stepping is not provided.",
        Standard::Fmi3 => "The FMI 3.0 functions of Model Exchange and Co-Simulation are exported by the same binary as the FMI 2.0
ones; those of Scheduled Execution and clocks refuse with a message (see FMI 3.0 below). FMU states can be saved,
restored and serialised: the bytes hold no pointers and carry a format version, the model's identity, their length
and a checksum; a restored state continues bit-identically, also in another process. Output derivatives (order 1)
are central differences along the solution (~1e-9 relative); directional and adjoint derivatives are exact (see
Model Exchange).",
    }
}

/// The page of `model` in `standard`. `with_validation`: the archive also
/// carries documentation/validation.html; `with_explorer`: documentation/explorer/.
pub fn index_html(
    model: &ModelInterface,
    standard: Standard,
    with_validation: bool,
    with_explorer: bool,
    binaries: &[Built],
) -> String {
    let (token_name, token) = standard.token(model);
    let validation = if with_validation {
        "<p>How this FMU compares with the paper and with the independent reference: \
         <a href=\"validation.html\">validation report</a>.</p>"
    } else {
        ""
    };
    let explorer = if with_explorer {
        "<p>Simulate MRBDHalfCar in the browser (its model compiled to WebAssembly; works offline): \
         <a href=\"explorer/index.html\">explorer</a>.</p>"
    } else {
        ""
    };
    let head = "<tr><th>name</th><th>value reference</th><th>type</th><th>variability</th><th>unit</th>\
                <th>start</th><th>min</th><th>max</th><th>description</th></tr>";
    let page = format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto;line-height:1.45}}
table{{border-collapse:collapse;font-size:90%}}td,th{{border:1px solid #bbb;padding:2px 6px;vertical-align:top}}
code,pre{{background:#f4f4f4}}pre{{padding:.6em}}</style></head><body>
<h1>{id} &mdash; {standard} Model Exchange and Co-Simulation</h1>
{role}
<p>A half-car electric vehicle on a sinusoidal road whose battery pack sits on semi-active
magnetorheological-elastomer (MRE) battery-pack dampers (MRBD, 6 degrees of freedom), or is bolted
to the chassis (WOMRBD, 4 degrees of freedom). The model follows the paper "Design and Dynamic Modeling of
Magnetorheological Elastomer Battery Pack Dampers for Electric Vehicles" made self-consistent where the paper contradicts itself (<a href=\"paper-differences.html\">paper-differences.html</a>). {token_name} <code>{token}</code>.</p>
{validation}{explorer}
{model_page}
<p>Version {version}, {copyright}; MIT licence (<a href="licenses/license.txt">licenses/license.txt</a>). The licences of the
third-party Rust crates linked into the binaries: <a href="licenses/third-party-licenses.html">licenses/third-party-licenses.html</a>.</p>

<h2>Model</h2>
<ul>
<li>Degrees of freedom: front and rear wheel heave z<sub>u1</sub>, z<sub>u2</sub>; chassis heave z<sub>s</sub> and
pitch &theta;<sub>s</sub>; battery heave z<sub>b</sub> and pitch &theta;<sub>b</sub> (the last two only with <code>mount</code> = mre).
Motions are measured from static equilibrium; gravity is not modelled; all states start at zero.</li>
<li>Each mount has <code>mre.nPad</code> pads, each with force F = k0&middot;&delta; + c0&middot;&delta;' + &alpha;&middot;sinh(&beta;&middot;&delta;).</li>
<li>Current rule on [0, 2] A: k0, c0 and &beta; are linear through the 1 A and 2 A values of Table 1;
&alpha;(I) = &alpha;<sub>1</sub>&middot;I<sup>p</sup> with p = log<sub>2</sub>(&alpha;<sub>2</sub>/&alpha;<sub>1</sub>), so there is no field stiffening at 0 A.</li>
<li>Table 1 is read in the test rig's units (N/mm, N&middot;s/mm, N, 1/mm) and converted to SI; only this reading
reproduces the paper's Table 3. With these physical units the battery modes lie at about 2&ndash;6 Hz, so at the
paper's excitation frequencies (1.4&ndash;4.2 Hz) the MRE mounts do <em>not</em> reduce battery motion compared with
the bolted pack; they isolate above about 8 Hz. The set <code>paper_units</code> takes the printed numbers as SI;
it reproduces the paper's vehicle-level figures but is not physical (the pack would sag about 4 m), and the FMU
logs a warning when it is used.</li>
<li>Road: z<sub>r</sub>(x) = A&middot;sin(2&pi;x/&lambda;) for x &ge; 0, flat before. The front tyre reaches the sine at
the start time, the rear tyre L/v later (L = l_f + l_r); road velocities are exact derivatives. At speed 0 the
vehicle stands still and nothing moves.</li>
<li>Chassis pitch inertia default I_s = m_s&middot;l_f&middot;l_r and battery pitch inertia I_b = m_b&middot;(1.5&sup2; + 0.2&sup2;)/12
(values the paper does not give).</li>
<li>When bolted, the battery CG sits on the chassis at x_b = &minus;(r_f + r_r)/2, and the reported mount forces are the
two bolt reactions.</li>
<li>Dissipated power is the viscous part n_pad&middot;&Sigma;c0&middot;&delta;'&sup2;; the k0 and sinh terms are elastic.</li>
</ul>

<h2>Sign conventions</h2>
<ul>
<li>z is up; pitch &theta; is positive nose-down; x is forward from each body's own CG, so a point at x moves z &minus; x&middot;&theta;.</li>
<li>Front wheel at x = +l_f, rear wheel at x = &minus;l_r; both mounts are behind the chassis CG, at x = &minus;r_f and &minus;r_r.
On the battery the front attachment is at +r_1 and the rear one at &minus;r_2.</li>
<li>Mount deflection = chassis attachment minus battery attachment. Mount force is the force on the battery, upward
positive (it pushes the chassis down by the same amount).</li>
</ul>

<h2>Numerics</h2>
<p>An adaptive Dormand&ndash;Prince 5(4) integrator with error control runs inside each <code>fmi2DoStep</code>, with
relative tolerance <code>solver.tolerance</code> (default 1e-8: battery acceleration within about 1e-8 of its peak
of the exact solution; each factor 10 tighter costs about 1.6 times the CPU time). It takes the steps its error
control chooses, independently of the communication points, and interpolates the state at each communication
point from the step that covers it (Dormand&ndash;Prince dense output), so small communication steps cost almost
nothing extra and results do not depend on the communication step size. It stops exactly at the rear tyre's entry
onto the road and never steps past the stop time. The importer's tolerance from
<code>fmi2SetupExperiment</code> is not used.</p>

<h2>Using it from fmpy</h2>
<pre>from fmpy import simulate_fmu
result = simulate_fmu("MRBDHalfCar.fmu", stop_time=20.0, output_interval=1e-3,
                      start_values={{"speed": 30 / 3.6, "mount": 2, "current": 1.0}},
                      output=["battery.z", "battery.a", "mount.front.force"])
print(result["time"][-1], result["battery.z"][-1])</pre>
<p><code>current</code> is tunable: set it between steps (e.g. with <code>fmpy.fmi2.FMU2Slave.setReal</code>) and the new
value acts from the next <code>fmi2DoStep</code> on. All other parameters are fixed after initialisation. A value
outside a variable's range, NaN or infinity is refused with <code>fmi2Error</code> and a log message naming the variable.</p>

<h2>Binaries</h2>
<ul>
{binaries}</ul>
<p>Every binary needs only the system's own libraries (glibc, Windows system DLLs, libSystem) and exports
exactly the FMI functions. FMI 2.0 names no folder for 64-bit ARM Linux; the binary is in
<code>binaries/aarch64-linux/</code>, the platform tuple FMI 2.0.4 (section 2.3) prescribes for other platforms.
Importers that look in <code>linux64</code> on an ARM machine (fmpy 0.3, FMI Library) need an ARM-only copy of
this FMU with that file in <code>binaries/linux64/</code>, which the project's packaging tool writes with
<code>--aarch64-in-linux64</code>.</p>

<h2>Behaviour at the interface</h2>
<ul>
<li>{interface}</li>
<li>Without a logger callback, messages go to the standard error stream.</li>
<li>Any <code>fmi2Error</code> moves the instance to the error state, where only reading values, fmi2Terminate,
fmi2Reset, fmi2SetFMUstate and fmi2FreeInstance are accepted.</li>
<li>Log categories <code>logStatusWarning</code>, <code>logStatusError</code>, <code>logStatusFatal</code> and
<code>logValidity</code> (the validity warnings) are on from instantiation; <code>logEvents</code> and <code>logAll</code> (one line per step) with debug logging.</li>
</ul>

{model_exchange}{fmi3_section}
<h2>Enumerations</h2>
<ul>
{enums}</ul>

<h2>Parameter set <code>optimized</code></h2>
{optimized}

<h2>Parameters</h2>
<table>{head}
{parameters}</table>

<h2>Inputs</h2>
<table>{head}
{inputs}</table>

<h2>Outputs</h2>
<table>{head}
{outputs}</table>

<h2>Local variables</h2>
<p>The controller's states and the derivatives of those states: readable in both interfaces.</p>
<table>{head}
{locals}</table>

<h2>Calculated parameters</h2>
<p>The linear modes (<a href="linear-analysis.html">linear-analysis.html</a>: sinh linearised at &delta; = 0, so each pad's stiffness is k0 + &alpha;&middot;&beta;), valid from
fmi2ExitInitializationMode on and recomputed when <code>current</code> changes.</p>
<table>{head}
{calculated}</table>
</body></html>
"#,
        version = env!("CARGO_PKG_VERSION"),
        copyright = model_description::xml::COPYRIGHT,
        enums = enumeration_list(),
        optimized = optimized_section(),
        validation = validation,
        explorer = explorer,
        model_page = crate::model_docs::index_link(),
        binaries = binary_list(standard, binaries),
        id = model.identifier,
        standard = standard.name(),
        role = role(model, standard),
        interface = interface_summary(standard),
        inputs = variable_rows(model, standard, Causality::Input),
        parameters = variable_rows(model, standard, Causality::Parameter),
        outputs = variable_rows(model, standard, Causality::Output),
        calculated = variable_rows(model, standard, Causality::CalculatedParameter),
        locals = variable_rows(model, standard, Causality::Local),
        model_exchange = crate::model_exchange_doc::section(model, standard),
        fmi3_section = if standard == Standard::Fmi3 {
            crate::fmi3_doc::section(model)
        } else {
            String::new()
        },
    );
    standard.functions(&page)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn page(model: &ModelInterface, standard: Standard) -> String {
        index_html(
            model,
            standard,
            false,
            false,
            &[crate::standard::tests::built(crate::build::Platform::Linux64)],
        )
    }

    #[test]
    fn the_fmi3_page_speaks_fmi3_and_lists_the_arrays_and_time() {
        for model in model_description::MODELS {
            let html = page(model, Standard::Fmi3);
            assert!(
                !html.contains("fmi2") && !html.contains("GUID"),
                "{}: an FMI 2.0 name is left",
                model.identifier
            );
            assert!(html.contains("FMI 3.0 Model Exchange and Co-Simulation") && html.contains("<code>time</code>"));
            assert!(html.contains(&model_description::guid::instantiation_token(model)));
            assert!(html.contains("<code>fmi3DoStep</code>") && html.contains("fmi3InstantiateModelExchange"));
        }
        let html = page(&model_description::HALF_CAR, Standard::Fmi3);
        assert!(
            html.contains("<tr><td><code>modes.frequency</code></td><td>51</td><td>Float64[6]</td>"),
            "the array's row"
        );
        assert!(!html.contains("modes.frequency[2]"));
        assert!(html.contains("<td><code>mount</code></td><td>2</td><td>Enumeration MountType</td>"));
    }

    #[test]
    fn the_fmi2_page_speaks_fmi2() {
        for model in model_description::MODELS {
            let html = page(model, Standard::Fmi2);
            assert!(
                !html.contains("fmi3") && !html.contains("FMI 3.0"),
                "{}",
                model.identifier
            );
            assert!(html.contains(&model_description::guid::guid(model)));
        }
        assert!(page(&model_description::PACK, Standard::Fmi2).contains("fmi2SetRealInputDerivatives"));
        assert!(page(&model_description::HALF_CAR, Standard::Fmi2)
            .contains("<td><code>modes.frequency[6]</code></td><td>56</td><td>Real</td>"));
    }
}
