//! What the C ABIs of both standards share: the status codes, the logger,
//! the pointer checks, the common frame of every call, the state tables'
//! logic, and the bodies of the calls that are the same in both (FMU
//! states, debug logging). With
//! `fmi2/` and `fmi3/` this is the only `unsafe` code of the crate.

pub mod categories;
pub mod fmu_state;
pub mod frame;
pub mod logger;
pub mod ptr;
pub mod state_table;
pub mod state_vectors;
pub mod status;
