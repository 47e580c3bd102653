//! The instantiation token (GUID): a hash of the interface, so it is stable
//! across builds and changes whenever a variable, type or capability changes.

use crate::{interface, units, variables, ModelInterface};

/// FNV-1a, 128 bit: tiny, deterministic across platforms and Rust releases
/// (unlike `std`'s `DefaultHasher`), and good enough for a change detector.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes.iter().fold(OFFSET, |h, b| (h ^ u128::from(*b)).wrapping_mul(PRIME))
}

/// Everything an importer can see of the interface, as one canonical text.
fn interface_text(model: &ModelInterface) -> String {
    let mut text = format!("{}\n{:?}\n", model.identifier, model.capabilities);
    for v in model.variables {
        text.push_str(&format!("{v:?}\n"));
    }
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
    text
}

/// The GUID in registry format, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub fn guid(model: &ModelInterface) -> String {
    let h = fnv1a_128(interface_text(model).as_bytes());
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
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
}
