//! The FMI 2.0 C ABI: the 44 functions of `fmi2Functions.h`, Model Exchange
//! and Co-Simulation. Each one catches panics, checks its pointers and the
//! instance's state, and hands over to [`crate::instance::Instance`]
//! through the common frame of [`crate::abi::frame`]. No panic crosses this
//! boundary: a panic becomes `fmi2Fatal`, and the instance then refuses
//! everything but fmi2FreeInstance.
//!
//! # Safety
//! The importer must pass pointers as the FMI 2.0 standard prescribes:
//! `c` from `fmi2Instantiate`, arrays of the announced lengths, and
//! NUL-terminated strings. NULL where a value is required is reported as an
//! error, never dereferenced.
#![allow(clippy::missing_safety_doc, clippy::too_many_arguments, non_upper_case_globals)]

pub mod co_simulation;
pub mod fmu_state;
pub mod lifecycle;
pub mod model_exchange;
pub mod state;
pub mod types;
pub mod values;

// Every exported function and the C types, for Rust importers and tests.
pub use co_simulation::*;
pub use fmu_state::*;
pub use lifecycle::*;
pub use model_exchange::*;
pub use types::*;
pub use values::*;

use crate::abi::frame;
use crate::instance::{Failure, Instance, Outcome};
use state::{Fmi2, Function};

/// The common frame, for FMI 2.0.
unsafe fn call(c: fmi2Component, function: Function, body: impl FnOnce(&mut Instance) -> Outcome) -> fmi2Status {
    // SAFETY: passed on as the importer gave it.
    unsafe { frame::call::<Fmi2>(c, function, body) }
}

fn fail<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}

/// An optional capability this FMU does not provide.
unsafe fn unsupported(c: fmi2Component, function: Function, why: &'static str) -> fmi2Status {
    unsafe { call(c, function, |_| fail(why)) }
}

/// Writes an fmi2Boolean through `p`.
fn boolean(x: bool) -> types::fmi2Boolean {
    if x {
        types::fmi2True
    } else {
        types::fmi2False
    }
}
