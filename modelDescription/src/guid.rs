//! The FMI 2.0 GUID and its FMI 3.0 successor, the instantiation token: a
//! hash of the interface each standard's importers see, so it is stable
//! across builds and changes whenever a variable, type or capability of that
//! interface changes. Both are FNV-1a over a canonical text; the FMI 3.0 text
//! is the FMI 2.0 text's content seen through the FMI 3.0 view (fmi3.rs), so
//! the two differ.

use crate::{fmi3, interface, units, variables, Capabilities, ModelInterface};

/// FNV-1a, 128 bit: tiny, deterministic across platforms and Rust releases
/// (unlike `std`'s `DefaultHasher`), and good enough for a change detector.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, b| (h ^ u128::from(*b)).wrapping_mul(PRIME))
}

/// The capability flags an FMI 2.0 importer sees, under the struct's old
/// name, so that their `Debug` text (and with it every FMI 2.0 GUID) is what
/// it was before the FMI 3.0 flags joined [`Capabilities`].
mod fmi2 {
    // Only its Debug text is used: that is its purpose.
    #[allow(dead_code)]
    #[derive(Debug)]
    pub struct Capabilities {
        pub can_handle_variable_communication_step_size: bool,
        pub can_interpolate_inputs: bool,
        pub max_output_derivative_order: u32,
        pub can_run_asynchronuously: bool,
        pub can_be_instantiated_only_once_per_process: bool,
        pub can_not_use_memory_management_functions: bool,
        pub can_get_and_set_fmu_state: bool,
        pub can_serialize_fmu_state: bool,
        pub provides_directional_derivative: bool,
        pub needs_execution_tool: bool,
        pub completed_integrator_step_not_needed: bool,
    }

    impl From<super::Capabilities> for Capabilities {
        fn from(c: super::Capabilities) -> Self {
            Self {
                can_handle_variable_communication_step_size: c.can_handle_variable_communication_step_size,
                can_interpolate_inputs: c.can_interpolate_inputs,
                max_output_derivative_order: c.max_output_derivative_order,
                can_run_asynchronuously: c.can_run_asynchronuously,
                can_be_instantiated_only_once_per_process: c.can_be_instantiated_only_once_per_process,
                can_not_use_memory_management_functions: c.can_not_use_memory_management_functions,
                can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
                can_serialize_fmu_state: c.can_serialize_fmu_state,
                provides_directional_derivative: c.provides_directional_derivative,
                needs_execution_tool: c.needs_execution_tool,
                completed_integrator_step_not_needed: c.completed_integrator_step_not_needed,
            }
        }
    }
}

/// What both standards share: enumerations, units, log categories and the
/// MRE values built in.
fn shared_text(text: &mut String) {
    for e in variables::ENUMERATIONS {
        text.push_str(&format!("{e:?}\n"));
    }
    for u in units::UNITS {
        text.push_str(&format!("{} {:?}\n", u.name, u.base));
    }
    for (name, _) in interface::LOG_CATEGORIES {
        text.push_str(name);
    }
    text.push_str(&crate::mre_optimized::guid_text());
}

/// Everything an FMI 2.0 importer can see of the interface, as one canonical text.
fn interface_text(model: &ModelInterface) -> String {
    let capabilities: fmi2::Capabilities = model.capabilities.into();
    let mut text = format!("{}\n{capabilities:?}\n", model.identifier);
    for v in model.variables {
        text.push_str(&format!("{v:?}\n"));
    }
    // The ScalarVariable indices an importer sees follow the listing order.
    text.push_str(&format!("listed {:?}\n", crate::listing::listing_order(model)));
    shared_text(&mut text);
    text
}

/// Everything an FMI 3.0 importer can see: every capability flag, and each
/// FMI 3.0 variable with its table rows and the dependencies it declares.
fn fmi3_interface_text(model: &ModelInterface) -> String {
    let capabilities: Capabilities = model.capabilities;
    let mut text = format!("FMI 3.0\n{}\n{capabilities:?}\n", model.identifier);
    for v in fmi3::variables(model) {
        text.push_str(&format!("{v:?}\n"));
        for row in &model.variables[v.rows()] {
            let initial = fmi3::initial_dependencies(model, row);
            text.push_str(&format!("{row:?} {:?} {initial:?}\n", fmi3::dependencies(model, row)));
        }
    }
    shared_text(&mut text);
    text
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

    #[test]
    fn the_fmi2_capability_text_is_the_struct_s_former_debug_text() {
        // The FMI 2.0 GUIDs of earlier releases hash this exact text.
        let text = format!("{:?}", fmi2::Capabilities::from(crate::CAPABILITIES));
        assert_eq!(
            text,
            "Capabilities { can_handle_variable_communication_step_size: true, can_interpolate_inputs: false, \
             max_output_derivative_order: 0, can_run_asynchronuously: false, can_be_instantiated_only_once_per_process: false, \
             can_not_use_memory_management_functions: true, can_get_and_set_fmu_state: true, can_serialize_fmu_state: true, \
             provides_directional_derivative: true, needs_execution_tool: false, completed_integrator_step_not_needed: true }"
        );
    }
}
