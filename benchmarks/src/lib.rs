//! Shared by the benches of issue 7: the packaged FMU loaded as an importer
//! loads it, the configurations to measure, CPU clocks, and where results go.
// Benchmark harness code: a broken setup should stop the run loudly.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

pub mod configurations;
pub mod cpu_clock;
pub mod error;
pub mod fmu3_library;
pub mod fmu_library;
pub mod model_description_xml;
pub mod results;
