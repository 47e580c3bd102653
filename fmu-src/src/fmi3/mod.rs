//! The FMI 3.0 C ABI: the functions of `fmi3Functions.h`, Model Exchange and
//! Co-Simulation (Scheduled Execution is refused at instantiation), over the
//! same instance core as FMI 2.0 ([`crate::instance::Instance`]) through the
//! common frame of [`crate::abi::frame`]. Each function catches panics,
//! checks its pointers and the instance's state; a panic becomes
//! `fmi3Fatal`, after which the instance refuses everything but
//! fmi3FreeInstance.
//!
//! Value references follow the FMI 3.0 view of the variable table
//! (`model_description::fmi3`): scalars keep their FMI 2.0 references,
//! arrays are one reference, `time` is the independent variable.
//!
//! # Safety
//! The importer must pass pointers as the FMI 3.0 standard prescribes:
//! `instance` from an fmi3Instantiate function, arrays of the announced
//! lengths, NUL-terminated strings. NULL where a value is required is
//! reported as an error, never dereferenced.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments, non_upper_case_globals)]

pub mod co_simulation;
pub mod dependencies;
pub mod derivatives;
pub mod fmu_state;
pub mod lifecycle;
pub mod model_exchange;
pub mod not_provided;
pub mod state;
pub mod types;
pub mod values;

// Every exported function and the C types, for Rust importers and tests.
pub use co_simulation::*;
pub use dependencies::*;
pub use derivatives::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use not_provided::*;
pub use types::*;
pub use values::*;

use crate::abi::frame;
use crate::instance::{Failure, Instance, Outcome};
use state::{Fmi3, Function};

/// The common frame, for FMI 3.0.
unsafe fn call(instance: fmi3Instance, function: Function, body: impl FnOnce(&mut Instance) -> Outcome) -> fmi3Status {
    // SAFETY: passed on as the importer gave it.
    unsafe { frame::call::<Fmi3>(instance, function, body) }
}

fn fail<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}
