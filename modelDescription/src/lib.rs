#![cfg_attr(test, allow(clippy::unwrap_used, clippy::expect_used, clippy::panic))]
//! The single source of truth for the interfaces of the workspace's FMUs
//! (`MRBDHalfCar`, `MRBDPack`, `HalfCarBody`, `MRBDFullCar`, `MRBDPack4`, `FullCarBody`).
//!
//! [`variables::VARIABLES`] lists every scalar variable with its value
//! reference, name, type, causality, variability, initial, start, bounds,
//! units and description. The FMU binary dispatches `fmi2Get*`/`fmi2Set*`
//! through this table and the packaging tool writes `modelDescription.xml`
//! from it (feature `xml`), so the two cannot drift apart.

pub mod attributes;
#[macro_use]
pub mod declarations;
pub mod error;
pub mod fmi3;
mod full_car_dependencies;
pub mod guid;
pub mod interface;
pub mod listing;
pub mod mre_optimized;
pub mod units;
pub mod variables;
#[cfg(feature = "xml")]
pub mod xml;

pub use error::ValueError;
pub use interface::{
    Capabilities, ModelInterface, ModelKind, BODY, CAPABILITIES, DEFAULT_EXPERIMENT, FULL_BODY, FULL_CAR, HALF_CAR,
    LOG_CATEGORIES, MODELS, MODEL_IDENTIFIER, N_MODELS, PACK, PACK4,
};
pub use variables::{
    find_by_name, variable, Causality, Declared, Initial, Var, VarType, Variability, Variable, DECLARED, ENUMERATIONS,
    VARIABLES,
};
