//! The physics, in pure Rust: no FFI, no `unsafe`.

pub mod car;
pub mod control;
pub mod dual;
pub mod full_car;
pub mod half_car;
pub mod inputs;
pub mod integrator;
pub mod linear;
pub mod math;
pub mod model_exchange;
pub mod mre;
pub mod outputs;
pub mod parameters;
pub mod road;
pub mod segment;
pub mod sensitivities;
pub mod simulation;
pub mod tyre;
pub mod validity;
pub mod vehicle;

pub use full_car::FullCar;
pub use half_car::{HalfCar, Mount};
pub use mre::{MreCoefficients, ParameterSet};
pub use outputs::Outputs;
pub use parameters::ModelParameters;
pub use simulation::{Simulation, Stepping};
pub use vehicle::VehicleParameters;
