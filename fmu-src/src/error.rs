//! Why a fallible function of the crate failed. Each variant's `Display` is
//! the message the importer's logger shows after the function's name, so
//! the messages are part of the interface: tests/test_misuse*.py compare them.

use crate::instance::{Interface, Mode};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    // The importer's pointers (abi/ptr.rs).
    #[error("{what} is NULL but {n} values were announced")]
    NullArray { what: &'static str, n: usize },
    #[error("the output pointer is NULL")]
    NullOutput,

    // fmi2SetDebugLogging / fmi3SetDebugLogging.
    #[error("a category name is NULL")]
    NullCategory,
    #[error("unknown log category \"{name}\"; declared: {declared}")]
    UnknownCategory { name: String, declared: String },

    // The variable table as the binary reads it.
    #[error("{0} is read from outside the outputs' flat layout")]
    NotInFlatLayout(&'static str),
    #[error("{model} declares more than {max} states")]
    TooManyStates { model: &'static str, max: usize },
    #[error("{name} is not wired to a model {what}")]
    NotWired { name: &'static str, what: &'static str },
    #[error("{0} is not wired")]
    ParameterNotWired(&'static str),
    #[error("{0}: the compiled state order differs from the table's")]
    StateOrder(&'static str),

    // A serialised FMU state (instance/snapshot.rs, model/simulation.rs).
    #[error("truncated: {0} bytes")]
    Truncated(usize),
    #[error("not a serialised state of these FMUs (wrong magic bytes)")]
    WrongMagic,
    #[error("format version {found} is not supported (this FMU reads version {supported})")]
    UnsupportedVersion { found: u32, supported: u32 },
    #[error("the state declares {declared} bytes but {given} were given")]
    WrongLength { declared: u64, given: usize },
    #[error("checksum mismatch: the bytes are corrupt")]
    Checksum,
    #[error("the state belongs to another FMU or build (GUID {saved}, this one is {this})")]
    ForeignState { saved: String, this: String },
    #[error("the payload is not a whole number of values")]
    PartialValue,
    #[error("the payload is truncated")]
    PayloadTruncated,
    #[error("invalid interface")]
    InvalidInterface,
    #[error("invalid lifecycle state")]
    InvalidMode,
    #[error("invalid start time")]
    InvalidStartTime,
    #[error("invalid stop time")]
    InvalidStopTime,
    #[error("invalid simulation flag")]
    InvalidSimulationFlag,
    #[error("the saved time {time} s lies outside the experiment [{start}, {stop:?}] s")]
    OutsideExperiment { time: f64, start: f64, stop: Option<f64> },
    #[error("unexpected data after the state")]
    TrailingData,
    #[error("the lifecycle state {0:?} does not match the saved simulation")]
    ModeWithoutSimulation(Mode),
    #[error("the lifecycle state {mode:?} does not exist for {interface:?}")]
    ModeOfOtherInterface { mode: Mode, interface: Interface },
    #[error("the saved simulation is truncated or invalid")]
    SimulationTruncated,
    #[error("the saved current {current} A is outside [0, {max}] A")]
    CurrentOutOfRange { current: f64, max: f64 },
    #[error("the saved time or state is not finite")]
    NotFinite,
    #[error("the saved integrator time is inconsistent with the communication time")]
    InconsistentTime,

    /// A value outside what its variable may hold (the table's check).
    #[error(transparent)]
    Value(#[from] model_description::ValueError),
    #[error("{0:?} is not an Integer parameter")]
    NotAnInteger(model_description::Var),
    #[error("{var:?} = {value} is not an item of its enumeration")]
    NotAnItem { var: model_description::Var, value: i32 },
    #[error("{0} has no start value")]
    NoStart(&'static str),
    #[error("the mass matrix is not positive definite")]
    NotPositiveDefinite,
    /// The full car's right track (model/road/tracks.rs).
    #[error("road.phaseLeftRight = {0} rad is outside [0, 2 pi)")]
    PhaseLeftRight(f64),

    /// A value refused by the parameters' own checks
    /// (model/parameters.rs, model/vehicle.rs: the checks that span several values).
    #[error("{0}")]
    Invalid(String),
}

impl From<String> for Error {
    fn from(message: String) -> Self {
        Error::Invalid(message)
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
