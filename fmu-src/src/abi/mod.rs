//! What the C ABIs of both standards share: the pointer checks, the common
//! frame of every call, the state tables' logic, and the bodies of the calls
//! that are the same in both (FMU states, debug logging). With `fmi2/`,
//! `fmi3/` and the importer's callback in logger.rs this is the only `unsafe`
//! code of the crate.

pub mod categories;
pub mod fmu_state;
pub mod frame;
pub mod ptr;
pub mod state_table;
pub mod state_vectors;
// The status codes are the instance's too (crate::status); reachable here as before.
pub use crate::status;
