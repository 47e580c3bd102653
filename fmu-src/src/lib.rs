//! MRBDHalfCar: a half-car electric vehicle whose battery pack sits on
//! magnetorheological-elastomer dampers, as an FMI 2.0 Co-Simulation FMU.
//!
//! - [`model`]: the physics, pure Rust.
//! - [`binding`]: maps the variable table of `model_description` to model fields.
//! - [`fmi2`]: the C ABI, a thin layer over the two.
// The library name is the FMI model identifier, which the standard fixes.
#![allow(non_snake_case)]
#![cfg_attr(test, allow(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod model;
pub mod binding;
pub mod fmi2;
