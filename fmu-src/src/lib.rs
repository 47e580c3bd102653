//! MRBDHalfCar, MRBDPack and HalfCarBody: a half-car electric vehicle whose
//! battery pack sits on magnetorheological-elastomer dampers, as FMI 2.0 and
//! FMI 3.0 Model Exchange and Co-Simulation FMUs from one binary.
//!
//! - [`model`]: the physics, pure Rust.
//! - [`binding`]: maps the variable table of `model_description` to model fields.
//! - [`instance`]: one FMU instance, whatever the standard and the interface.
//! - [`logger`] and [`status`]: where an instance's messages go, and their status codes.
//! - [`abi`], [`fmi2`] and [`fmi3`]: the C ABIs, thin layers over the instance,
//!   behind the default feature `fmi` (the explorer's WebAssembly build has
//!   the model and the instance without them).
//! - [`error`]: why a fallible function failed, with the message importers read.
// The library name is the FMI model identifier, which the standard fixes.
#![allow(non_snake_case)]
#![cfg_attr(test, allow(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

#[cfg(feature = "fmi")]
pub mod abi;
pub mod binding;
pub mod error;
#[cfg(feature = "fmi")]
pub mod fmi2;
#[cfg(feature = "fmi")]
pub mod fmi3;
#[cfg(feature = "fmi")]
pub mod guid;
pub mod instance;
pub mod logger;
pub mod model;
pub mod status;
