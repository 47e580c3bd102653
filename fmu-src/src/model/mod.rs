//! The physics, in pure Rust: no FFI, no `unsafe`.

pub mod control;
pub mod half_car;
pub mod inputs;
pub mod integrator;
pub mod linear;
pub mod mre;
pub mod parameters;
pub mod road;
pub mod simulation;
pub mod vehicle;

pub use half_car::{HalfCar, Mount};
pub use mre::{MreCoefficients, ParameterSet};
pub use parameters::ModelParameters;
pub use simulation::{Outputs, Simulation};
pub use vehicle::VehicleParameters;
