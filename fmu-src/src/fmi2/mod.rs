//! The FMI 2.0 Co-Simulation C ABI. All `unsafe` code of the crate lives
//! here, behind the pointer checks of `ptr`.

pub mod functions;
pub mod instance;
pub mod logger;
pub mod ptr;
pub mod snapshot;
pub mod state;
pub mod types;
