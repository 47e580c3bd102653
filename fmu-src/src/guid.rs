//! The GUID of each FMU, computed from the variable table at build time
//! (build.rs) by the same function that writes it into modelDescription.xml.

use model_description::{ModelInterface, ModelKind, MODELS};

mod generated {
    include!(concat!(env!("OUT_DIR"), "/guids.rs"));
}

pub fn of(model: &ModelInterface) -> &'static str {
    match model.kind {
        ModelKind::HalfCar => generated::HALF_CAR,
        ModelKind::Pack => generated::PACK,
        ModelKind::Body => generated::BODY,
        ModelKind::FullCar => generated::FULL_CAR,
        ModelKind::Pack4 => generated::PACK4,
        ModelKind::FullBody => generated::FULL_BODY,
    }
}

/// The FMI 3.0 instantiation token of `model` (fmi3Instantiate* compare with it).
pub fn instantiation_token(model: &ModelInterface) -> &'static str {
    MODELS
        .iter()
        .position(|m| m.kind == model.kind)
        .map_or("", |i| generated::TOKENS[i])
}

/// The model whose GUID is `given`: one binary serves all the workspace's FMUs.
pub fn model_of(given: &str) -> Option<&'static ModelInterface> {
    MODELS.into_iter().find(|m| of(m) == given)
}

/// The model whose FMI 3.0 instantiation token is `given`.
pub fn model_of_token(given: &str) -> Option<&'static ModelInterface> {
    MODELS.into_iter().find(|m| instantiation_token(m) == given)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_constants_are_the_table_s_guids() {
        for model in model_description::MODELS {
            assert_eq!(
                super::of(model),
                model_description::guid::guid(model),
                "{}",
                model.identifier
            );
            assert_eq!(
                super::instantiation_token(model),
                model_description::guid::instantiation_token(model)
            );
        }
    }
}
