//! The FMI 2.0 GUID and its FMI 3.0 successor, the instantiation token: a
//! hash of the interface each standard's importers see, so it is stable
//! across builds, platforms and compiler releases and changes whenever a
//! variable, type or capability of that interface changes. Both are the
//! 128-bit FNV-1a hash of a canonical text written out field by field here
//! (never through `Debug`, whose output Rust does not promise to keep).
//!
//! # The canonical text
//! UTF-8, one record a line, each line ended by `\n`. A record is a keyword
//! followed by fields `key=value`, all separated by one tab. Values are
//! written as they are (no table text contains a tab or a line break: a test
//! checks), an absent value as `-`, an integer in decimal, a flag as `true`
//! or `false`, a real number as the 16 lowercase hexadecimal digits of its
//! IEEE 754 binary64 bits (exact, and free of any float formatting), a list
//! of value references ascending, comma-separated. In this order:
//!
//! 1. `fmi2` (FMI 2.0) or `fmi3` (FMI 3.0) with `modelIdentifier` and
//!    `description`;
//! 2. `capability` with `name` and `value`, one per flag of the standard (the
//!    11 of FMI 2.0; FMI 3.0 all 18), the FMI 2.0 attribute names where the
//!    two standards share a flag;
//! 3. FMI 2.0: `variable` for each row of the table in value-reference order
//!    (see [`write_row`]), then `listing` with `order`, the value references in
//!    the order `<ModelVariables>` lists them (states before their derivatives). FMI 3.0: `variable3` with `vr`, `name`, `type`
//!    (Float64, Int32 or Enumeration), `declaredType`, `dimension`, `rows`
//!    (`first+count`, `-` for time) for each FMI 3.0 variable, `time` first
//!    and then by value reference, each followed by the `variable` records of
//!    the rows it covers, with the FMI 3.0 dependencies;
//! 4. what both share: `type` (`name`, `description`) and its `item`s (`type`,
//!    `name`, `value`, `description`) for each enumeration; `unit` (`name` and
//!    the exponents `kg m s A K mol cd rad`) and its `displayUnit`s (`unit`,
//!    `name`, `factor`); `logCategory` (`name`, `description`); `mreOptimized`
//!    (`k0 c0 alpha beta` at 1 A and at 2 A, test-rig units) and, for fitted
//!    coefficients, `mreFitted` (`resultFile fitDate tool inputs rmse1A
//!    rmse2A`).

use crate::attributes::{causality, initial, variability};
use crate::interface::LOG_CATEGORIES;
use crate::mre_optimized::{AT_1A_AND_2A, FITTED};
use crate::units::UNITS;
use crate::variables::{VarType, Variable, ENUMERATIONS};
use crate::{fmi3, Capabilities, ModelInterface};

/// FNV-1a, 128 bit (the FNV reference's parameters): tiny, specified, and
/// the same on every platform and Rust release (unlike `std`'s
/// `DefaultHasher`); good enough for a change detector.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, b| (h ^ u128::from(*b)).wrapping_mul(PRIME))
}

/// The canonical text under construction: one record at a time.
#[derive(Default)]
struct Text(String);

impl Text {
    fn record<K: AsRef<str>>(&mut self, keyword: &str, fields: &[(K, String)]) {
        self.0.push_str(keyword);
        for (key, value) in fields {
            self.0.push('\t');
            self.0.push_str(key.as_ref());
            self.0.push('=');
            self.0.push_str(value);
        }
        self.0.push('\n');
    }
}

fn real(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

fn text(s: &str) -> String {
    s.to_string()
}

fn or_absent<T>(value: Option<T>, write: impl Fn(T) -> String) -> String {
    value.map_or_else(|| "-".to_string(), write)
}

fn references(refs: impl IntoIterator<Item = u32>) -> String {
    let list: Vec<String> = refs.into_iter().map(|r| r.to_string()).collect();
    if list.is_empty() {
        "-".to_string()
    } else {
        list.join(",")
    }
}

/// The FMI 2.0 type of a row and its declared type (an enumeration's name).
fn row_type(t: VarType) -> (&'static str, Option<&'static str>) {
    match t {
        VarType::Real => ("Real", None),
        VarType::Integer => ("Integer", None),
        VarType::Enumeration(name) => ("Enumeration", Some(name)),
    }
}

/// How many of [`capabilities`] an FMI 2.0 importer sees (the first ones).
const FMI2_CAPABILITIES: usize = 11;

/// Every capability flag by its name in the standards' attributes: the FMI
/// 2.0 ones first (FMI 3.0 names the shared ones alike, but for
/// needsCompletedIntegratorStep, the negation of the last of them).
fn capabilities(c: &Capabilities) -> [(&'static str, String); 18] {
    let flag = |name, on: bool| (name, on.to_string());
    [
        ("maxOutputDerivativeOrder", c.max_output_derivative_order.to_string()),
        flag(
            "canHandleVariableCommunicationStepSize",
            c.can_handle_variable_communication_step_size,
        ),
        flag("canInterpolateInputs", c.can_interpolate_inputs),
        flag("canRunAsynchronuously", c.can_run_asynchronuously),
        flag(
            "canBeInstantiatedOnlyOncePerProcess",
            c.can_be_instantiated_only_once_per_process,
        ),
        flag(
            "canNotUseMemoryManagementFunctions",
            c.can_not_use_memory_management_functions,
        ),
        flag("canGetAndSetFMUstate", c.can_get_and_set_fmu_state),
        flag("canSerializeFMUstate", c.can_serialize_fmu_state),
        flag("providesDirectionalDerivative", c.provides_directional_derivative),
        flag("needsExecutionTool", c.needs_execution_tool),
        flag(
            "completedIntegratorStepNotNeeded",
            c.completed_integrator_step_not_needed,
        ),
        flag("providesAdjointDerivatives", c.provides_adjoint_derivatives),
        flag("providesPerElementDependencies", c.provides_per_element_dependencies),
        flag("providesEvaluateDiscreteStates", c.provides_evaluate_discrete_states),
        flag("providesIntermediateUpdate", c.provides_intermediate_update),
        flag("mightReturnEarlyFromDoStep", c.might_return_early_from_do_step),
        flag(
            "canReturnEarlyAfterIntermediateUpdate",
            c.can_return_early_after_intermediate_update,
        ),
        flag("hasEventMode", c.has_event_mode),
    ]
}

/// The `capability` records of the first `count` of [`capabilities`].
fn capability_records(out: &mut Text, c: &Capabilities, count: usize) {
    for (name, value) in capabilities(c).into_iter().take(count) {
        out.record("capability", &[("name", text(name)), ("value", value)]);
    }
}

/// One `variable` record: the row with value reference `vr` and everything
/// the importer sees of it, with the value references of the knowns it
/// depends on (`dependencies`) and, for an initial unknown, depends on at
/// initialisation (`initial_dependencies`, asked only for those).
fn write_row(
    out: &mut Text,
    model: &ModelInterface,
    vr: u32,
    row: &Variable,
    dependencies: &[u32],
    initial_dependencies: impl FnOnce() -> Vec<u32>,
) {
    let initial_dependencies = if model.is_initial_unknown(row) {
        initial_dependencies()
    } else {
        Vec::new()
    };
    let (type_name, declared) = row_type(row.var_type);
    let derivative_of = row.derivative.and_then(|state| model.vr(state));
    out.record(
        "variable",
        &[
            ("vr", vr.to_string()),
            ("name", text(row.name)),
            ("type", text(type_name)),
            ("declaredType", or_absent(declared, text)),
            ("causality", text(causality(row.causality))),
            ("variability", text(variability(row.variability))),
            ("initial", or_absent(row.initial, |i| text(initial(i)))),
            ("unit", or_absent(row.unit, text)),
            ("displayUnit", or_absent(row.display_unit, text)),
            ("start", or_absent(row.start, real)),
            ("min", or_absent(row.min, real)),
            ("max", or_absent(row.max, real)),
            ("nominal", or_absent(row.nominal, real)),
            ("derivative", or_absent(derivative_of, |s| s.to_string())),
            ("dependencies", references(dependencies.iter().copied())),
            ("initialDependencies", references(initial_dependencies.iter().copied())),
            ("description", text(row.description)),
        ],
    );
}

/// Value references of `knowns` (FMI 2.0: a row's index), ascending.
fn fmi2_references<'a>(model: &ModelInterface, knowns: impl Iterator<Item = &'a Variable>) -> Vec<u32> {
    let mut refs: Vec<u32> = knowns.filter_map(|k| model.vr(k.var)).collect();
    refs.sort_unstable();
    refs.dedup();
    refs
}

/// Record 1 (`standard` is `fmi2` or `fmi3`) and the standard's `count` capabilities.
fn head(out: &mut Text, standard: &str, model: &ModelInterface, count: usize) {
    out.record(
        standard,
        &[
            ("modelIdentifier", text(model.identifier)),
            ("description", text(model.description)),
        ],
    );
    capability_records(out, &model.capabilities, count);
}

/// Records 1 to 3 of the FMI 2.0 text.
fn fmi2_model_text(out: &mut Text, model: &ModelInterface) {
    head(out, "fmi2", model, FMI2_CAPABILITIES);
    for (vr, row) in (0u32..).zip(model.variables) {
        let dependencies = fmi2_references(model, model.knowns(row));
        write_row(out, model, vr, row, &dependencies, || {
            fmi2_references(model, model.initial_knowns(row))
        });
    }
    // The ScalarVariable indices an importer sees follow the listing order.
    let order: Vec<String> = crate::listing::listing_order(model)
        .iter()
        .map(usize::to_string)
        .collect();
    out.record("listing", &[("order", order.join(","))]);
}

/// Records 1 to 3 of the FMI 3.0 text.
fn fmi3_model_text(out: &mut Text, model: &ModelInterface) {
    head(out, "fmi3", model, capabilities(&model.capabilities).len());
    let by_reference = (0..model.variables.len()).filter_map(|row| fmi3::lookup(model, row as u32));
    let variables = fmi3::lookup(model, fmi3::TIME_VALUE_REFERENCE)
        .into_iter()
        .chain(by_reference);
    for v in variables {
        let (type_name, declared) = match v.fmi3_type {
            fmi3::Fmi3Type::Float64 => ("Float64", None),
            fmi3::Fmi3Type::Int32 => ("Int32", None),
            fmi3::Fmi3Type::Enumeration(name) => ("Enumeration", Some(name)),
        };
        let rows = match v.source {
            fmi3::Source::Time => text("-"),
            fmi3::Source::Rows { first, count } => format!("{first}+{count}"),
        };
        out.record(
            "variable3",
            &[
                ("vr", v.value_reference.to_string()),
                ("name", text(v.name)),
                ("type", text(type_name)),
                ("declaredType", or_absent(declared, text)),
                ("dimension", or_absent(v.dimension, |n| n.to_string())),
                ("rows", rows),
            ],
        );
        for index in v.rows() {
            if let Some(row) = model.variables.get(index) {
                let dependencies = fmi3::dependencies(model, row);
                write_row(out, model, index as u32, row, &dependencies, || {
                    fmi3::initial_dependencies(model, row)
                });
            }
        }
    }
}

/// Record 4: what both standards share.
fn shared_text(out: &mut Text) {
    for e in ENUMERATIONS {
        out.record("type", &[("name", text(e.name)), ("description", text(e.description))]);
        for (name, value, description) in e.items {
            out.record(
                "item",
                &[
                    ("type", text(e.name)),
                    ("name", text(name)),
                    ("value", value.to_string()),
                    ("description", text(description)),
                ],
            );
        }
    }
    const BASE: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
    for u in UNITS {
        let mut fields = vec![("name", text(u.name))];
        fields.extend(BASE.iter().zip(u.base).map(|(b, e)| (*b, e.to_string())));
        out.record("unit", &fields);
        for d in u.display {
            out.record(
                "displayUnit",
                &[
                    ("unit", text(u.name)),
                    ("name", text(d.name)),
                    ("factor", real(d.factor)),
                ],
            );
        }
    }
    for (name, description) in LOG_CATEGORIES {
        out.record(
            "logCategory",
            &[("name", text(name)), ("description", text(description))],
        );
    }
    let coefficients = ["k0", "c0", "alpha", "beta"];
    let mut fields = Vec::new();
    for (current, values) in ["1A", "2A"].iter().zip(AT_1A_AND_2A) {
        for (name, value) in coefficients.iter().zip(values) {
            fields.push((format!("{name}{current}"), real(value)));
        }
    }
    out.record("mreOptimized", &fields);
    if let Some(f) = FITTED {
        out.record(
            "mreFitted",
            &[
                ("resultFile", text(f.result_file)),
                ("fitDate", text(f.fit_date)),
                ("tool", text(f.tool)),
                ("inputs", text(f.inputs)),
                ("rmse1A", real(f.rmse_n[0])),
                ("rmse2A", real(f.rmse_n[1])),
            ],
        );
    }
}

/// Everything an FMI 2.0 importer can see of the interface, as one canonical text.
pub fn interface_text(model: &ModelInterface) -> String {
    let mut out = Text::default();
    fmi2_model_text(&mut out, model);
    shared_text(&mut out);
    out.0
}

/// Everything an FMI 3.0 importer can see: every capability flag, and each
/// FMI 3.0 variable with its table rows and the dependencies it declares.
pub fn fmi3_interface_text(model: &ModelInterface) -> String {
    let mut out = Text::default();
    fmi3_model_text(&mut out, model);
    shared_text(&mut out);
    out.0
}

/// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` of the text's hash.
fn registry_format(text: &str) -> String {
    let hex = format!("{:032x}", fnv1a_128(text.as_bytes()));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The FMI 2.0 GUID in registry format, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub fn guid(model: &ModelInterface) -> String {
    registry_format(&interface_text(model))
}

/// The FMI 3.0 instantiation token, in the same format as the GUID.
pub fn instantiation_token(model: &ModelInterface) -> String {
    registry_format(&fmi3_interface_text(model))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{Causality, Initial, Var, Variability};
    use crate::{ModelKind, CAPABILITIES};

    const fn row(var: Var, name: &'static str, causality: Causality, variability: Variability) -> Variable {
        Variable {
            var,
            name,
            var_type: VarType::Real,
            causality,
            variability,
            initial: None,
            start: None,
            min: None,
            max: None,
            unit: None,
            display_unit: None,
            description: "",
            depends_on: &[],
            depends_when_bolted: &[],
            derivative: None,
            nominal: None,
        }
    }

    /// A parameter, an input, a state and its derivative.
    const SMALL_TABLE: &[Variable] = &[
        Variable {
            initial: Some(Initial::Exact),
            start: Some(1.5),
            min: Some(0.0),
            unit: Some("kg"),
            description: "mass",
            ..row(Var::VehicleMs, "m", Causality::Parameter, Variability::Fixed)
        },
        Variable {
            start: Some(0.0),
            unit: Some("m"),
            description: "road",
            ..row(Var::RoadFrontZ, "u", Causality::Input, Variability::Continuous)
        },
        Variable {
            initial: Some(Initial::Exact),
            start: Some(-0.25),
            unit: Some("m"),
            display_unit: Some("mm"),
            nominal: Some(0.01),
            description: "position",
            ..row(Var::ChassisZ, "x", Causality::Output, Variability::Continuous)
        },
        Variable {
            initial: Some(Initial::Calculated),
            unit: Some("m/s"),
            depends_on: &[Var::ChassisZ, Var::RoadFrontZ],
            derivative: Some(Var::ChassisZ),
            description: "der(x)",
            ..row(Var::ChassisV, "der(x)", Causality::Local, Variability::Continuous)
        },
    ];

    const SMALL: ModelInterface = ModelInterface {
        kind: ModelKind::Pack,
        identifier: "Small",
        description: "A small table",
        variables: SMALL_TABLE,
        capabilities: CAPABILITIES,
    };

    /// The records of the small table's variables, in either standard.
    fn variable_records(text: &str) -> Vec<&str> {
        text.lines().filter(|l| l.starts_with("variable")).collect()
    }

    #[test]
    fn the_canonical_text_of_a_small_table_is_pinned() {
        // A change here changes every GUID: make it on purpose, and say so in the CHANGELOG.
        let fmi2 = interface_text(&SMALL);
        let rows = [
            "variable\tvr=0\tname=m\ttype=Real\tdeclaredType=-\tcausality=parameter\tvariability=fixed\t\
             initial=exact\tunit=kg\tdisplayUnit=-\tstart=3ff8000000000000\tmin=0000000000000000\tmax=-\tnominal=-\t\
             derivative=-\tdependencies=-\tinitialDependencies=-\tdescription=mass",
            "variable\tvr=1\tname=u\ttype=Real\tdeclaredType=-\tcausality=input\tvariability=continuous\t\
             initial=-\tunit=m\tdisplayUnit=-\tstart=0000000000000000\tmin=-\tmax=-\tnominal=-\t\
             derivative=-\tdependencies=-\tinitialDependencies=-\tdescription=road",
            "variable\tvr=2\tname=x\ttype=Real\tdeclaredType=-\tcausality=output\tvariability=continuous\t\
             initial=exact\tunit=m\tdisplayUnit=mm\tstart=bfd0000000000000\tmin=-\tmax=-\tnominal=3f847ae147ae147b\t\
             derivative=-\tdependencies=-\tinitialDependencies=0\tdescription=position",
            "variable\tvr=3\tname=der(x)\ttype=Real\tdeclaredType=-\tcausality=local\tvariability=continuous\t\
             initial=calculated\tunit=m/s\tdisplayUnit=-\tstart=-\tmin=-\tmax=-\tnominal=-\t\
             derivative=2\tdependencies=1,2\tinitialDependencies=0,1\tdescription=der(x)",
        ];
        assert_eq!(variable_records(&fmi2), rows);
        let head: Vec<&str> = fmi2.lines().take(3).collect();
        assert_eq!(
            head,
            [
                "fmi2\tmodelIdentifier=Small\tdescription=A small table",
                "capability\tname=maxOutputDerivativeOrder\tvalue=0",
                "capability\tname=canHandleVariableCommunicationStepSize\tvalue=true",
            ]
        );
        let shared: Vec<&str> = fmi2.lines().filter(|l| !l.starts_with("variable")).collect();
        assert_eq!(shared[12], "listing\torder=0,1,2,3");
        assert_eq!(
            shared[13],
            "type\tname=MountType\tdescription=How the battery pack is attached to the chassis"
        );
        assert_eq!(
            shared[14],
            "item\ttype=MountType\tname=bolted\tvalue=1\tdescription=Bolted rigidly to the chassis (WOMRBD, 4 DOF)"
        );
        assert!(fmi2.contains("\nunit\tname=m\tkg=0\tm=1\ts=0\tA=0\tK=0\tmol=0\tcd=0\trad=0\ndisplayUnit\tunit=m\tname=mm\tfactor=408f400000000000\n"));
        assert!(fmi2
            .contains("\nlogCategory\tname=logStatusFatal\tdescription=Fatal errors: the instance cannot continue\n"));
        assert!(
            fmi2.ends_with(&format!(
                "mreOptimized\tk01A={}\tc01A={}\talpha1A={}\tbeta1A={}\tk02A={}\tc02A={}\talpha2A={}\tbeta2A={}\n",
                real(AT_1A_AND_2A[0][0]),
                real(AT_1A_AND_2A[0][1]),
                real(AT_1A_AND_2A[0][2]),
                real(AT_1A_AND_2A[0][3]),
                real(AT_1A_AND_2A[1][0]),
                real(AT_1A_AND_2A[1][1]),
                real(AT_1A_AND_2A[1][2]),
                real(AT_1A_AND_2A[1][3]),
            )) || FITTED.is_some()
        );

        let fmi3 = fmi3_interface_text(&SMALL);
        assert!(fmi3.starts_with("fmi3\tmodelIdentifier=Small\tdescription=A small table\n"));
        assert!(fmi3.contains("\ncapability\tname=hasEventMode\tvalue=false\n"));
        let fmi3_variables: Vec<&str> = fmi3.lines().filter(|l| l.starts_with("variable3")).collect();
        assert_eq!(
            fmi3_variables,
            [
                "variable3\tvr=1000000\tname=time\ttype=Float64\tdeclaredType=-\tdimension=-\trows=-",
                "variable3\tvr=0\tname=m\ttype=Float64\tdeclaredType=-\tdimension=-\trows=0+1",
                "variable3\tvr=1\tname=u\ttype=Float64\tdeclaredType=-\tdimension=-\trows=1+1",
                "variable3\tvr=2\tname=x\ttype=Float64\tdeclaredType=-\tdimension=-\trows=2+1",
                "variable3\tvr=3\tname=der(x)\ttype=Float64\tdeclaredType=-\tdimension=-\trows=3+1",
            ]
        );
        // The rows as in FMI 2.0 (no tunable parameter, no time dependency in this table).
        assert_eq!(
            fmi3.lines().filter(|l| l.starts_with("variable\t")).collect::<Vec<_>>(),
            rows
        );
    }

    #[test]
    fn the_hash_of_the_small_table_s_records_is_pinned() {
        // Records 1 to 3 only: the shared tables change with the model, this must not.
        let mut fmi2 = Text::default();
        fmi2_model_text(&mut fmi2, &SMALL);
        let mut fmi3 = Text::default();
        fmi3_model_text(&mut fmi3, &SMALL);
        assert_eq!(registry_format(&fmi2.0), "{9f586390-097f-731c-862e-e3508edc5217}");
        assert_eq!(registry_format(&fmi3.0), "{1b459f16-ffdf-9f60-584c-0f6fc5ac99ea}");
    }

    #[test]
    fn no_table_text_contains_a_separator() {
        // A tab or a line break inside a value would make two texts alike.
        for model in crate::MODELS {
            for text in [interface_text(model), fmi3_interface_text(model)] {
                for line in text.lines() {
                    let keyword = line.split('\t').next().unwrap_or("");
                    let known = [
                        "fmi2",
                        "fmi3",
                        "capability",
                        "variable",
                        "variable3",
                        "listing",
                        "type",
                        "item",
                        "unit",
                        "displayUnit",
                        "logCategory",
                        "mreOptimized",
                        "mreFitted",
                    ];
                    assert!(known.contains(&keyword), "{line}");
                    for field in line.split('\t').skip(1) {
                        assert!(field.contains('='), "{line}");
                    }
                }
                let rows = text.lines().filter(|l| l.starts_with("variable\t")).count();
                assert_eq!(rows, model.variables.len(), "{}", model.identifier);
            }
        }
    }

    #[test]
    fn fnv_matches_published_vectors() {
        // Test vectors of the FNV reference implementation.
        assert_eq!(fnv1a_128(b""), 0x6c62272e07bb014262b821756295c58d);
        assert_eq!(fnv1a_128(b"a"), 0xd228cb696f1a8caf78912b704e4a8964);
    }

    #[test]
    fn guid_is_stable_and_well_formed() {
        let g = guid(&crate::HALF_CAR);
        assert_eq!(g, guid(&crate::HALF_CAR));
        assert_ne!(g, guid(&crate::PACK));
        assert_ne!(guid(&crate::PACK), guid(&crate::BODY));
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
    }

    #[test]
    fn tokens_are_well_formed_and_differ_from_the_guids_and_each_other() {
        let tokens: Vec<String> = crate::MODELS.iter().map(|m| instantiation_token(m)).collect();
        for (model, token) in crate::MODELS.iter().zip(&tokens) {
            assert_eq!(token, &instantiation_token(model));
            assert_eq!(token.len(), 38);
            assert!(token.starts_with('{') && token.ends_with('}'));
            for other in crate::MODELS {
                assert_ne!(token, &guid(other));
            }
        }
        assert!(tokens[0] != tokens[1] && tokens[1] != tokens[2] && tokens[0] != tokens[2]);
    }

    #[test]
    fn fmi3_flags_change_the_token_and_not_the_guid() {
        let adjoint_off = ModelInterface {
            capabilities: Capabilities {
                provides_adjoint_derivatives: false,
                ..crate::HALF_CAR.capabilities
            },
            ..crate::HALF_CAR
        };
        assert_eq!(guid(&adjoint_off), guid(&crate::HALF_CAR));
        assert_ne!(instantiation_token(&adjoint_off), instantiation_token(&crate::HALF_CAR));
        // A flag both standards see changes both.
        let no_states = ModelInterface {
            capabilities: Capabilities {
                can_get_and_set_fmu_state: false,
                ..crate::HALF_CAR.capabilities
            },
            ..crate::HALF_CAR
        };
        assert_ne!(guid(&no_states), guid(&crate::HALF_CAR));
        assert_ne!(instantiation_token(&no_states), instantiation_token(&crate::HALF_CAR));
    }
}
