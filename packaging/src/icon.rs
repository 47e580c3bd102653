//! The FMU's icon, drawn from the half-car schematic by packaging/assets/draw_icons.py (one per
//! model: its own part in colour). FMI 2.0 (section 2.3) puts it at the archive's root as `model.png`;
//! FMI 3.0 (section 2.5) as `terminalsAndIcons/icon.png`.

use crate::standard::Standard;
use model_description::{ModelInterface, ModelKind};

/// The icon's path inside the archive of `standard`.
pub fn path(standard: Standard) -> &'static str {
    match standard {
        Standard::Fmi2 => "model.png",
        Standard::Fmi3 => "terminalsAndIcons/icon.png",
    }
}

/// The PNG of `model`.
pub fn png(model: &ModelInterface) -> &'static [u8] {
    match model.kind {
        ModelKind::HalfCar => include_bytes!("../assets/MRBDHalfCar.png"),
        ModelKind::Pack => include_bytes!("../assets/MRBDPack.png"),
        ModelKind::Body => include_bytes!("../assets/HalfCarBody.png"),
        ModelKind::FullCar => include_bytes!("../assets/MRBDFullCar.png"),
        ModelKind::Pack4 => include_bytes!("../assets/MRBDPack4.png"),
        ModelKind::FullBody => include_bytes!("../assets/FullCarBody.png"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_icon_is_a_png_of_256_by_256_pixels() {
        for model in model_description::MODELS {
            let png = png(model);
            assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{}", model.identifier);
            // IHDR: width and height, big-endian, at bytes 16..24.
            let size = |at: usize| u32::from_be_bytes([png[at], png[at + 1], png[at + 2], png[at + 3]]);
            assert_eq!((size(16), size(20)), (256, 256), "{}", model.identifier);
        }
    }
}
