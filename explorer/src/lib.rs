//! MRBDHalfCar's model as WebAssembly, for the explorer page (explorer/web/).
//! The same model and instance core as the FMU (fmu-src without its FMI
//! ABIs) and the same variable table: parameters are set by FMI name or value
//! reference through the instance's own setters, and a run is what an FMI 2.0
//! Co-Simulation importer does, so the page shows the FMU's numbers.
//!
//! - [`session`]: one explorer run in safe Rust: set, run, read, transmissibility.
//! - [`table`]: the variable table as JSON for the page.
//! - [`exports`]: the `extern "C"` functions the page calls over wasm memory,
//!   the only `unsafe` code of the crate. None may panic: errors come back as
//!   status codes with a message (catch_unwind cannot work on wasm32 with
//!   panic = abort).
#![cfg_attr(test, allow(clippy::unwrap_used, clippy::expect_used, clippy::panic))]

pub mod exports;
pub mod session;
pub mod table;
