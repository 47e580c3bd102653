//! Where an instance is in its lifecycle, in terms common to both standards
//! and both interfaces; each standard's state table (fmi2/state.rs,
//! fmi3/state.rs) says which of its functions may be called in which mode.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    /// FMI 3.0 only (structural parameters; this FMU declares none).
    ConfigurationMode,
    InitializationMode,
    /// Model Exchange between continuous-time phases; FMI 3.0 Co-Simulation too.
    EventMode,
    /// Model Exchange while the host's solver integrates.
    ContinuousTimeMode,
    /// Co-Simulation between steps (FMI 2.0 "stepComplete", FMI 3.0 "stepMode").
    StepMode,
    Terminated,
    Error,
    Fatal,
}

impl Mode {
    /// Every mode, in a fixed order (the order of FMU-state snapshots).
    pub const ALL: [Mode; 9] = [
        Mode::Instantiated,
        Mode::ConfigurationMode,
        Mode::InitializationMode,
        Mode::EventMode,
        Mode::ContinuousTimeMode,
        Mode::StepMode,
        Mode::Terminated,
        Mode::Error,
        Mode::Fatal,
    ];

    /// The bit of this mode in a state table's masks.
    pub const fn bit(self) -> u32 {
        1 << self as u32
    }
}

/// The bits of the modes, short, for the state tables of both standards
/// (fmi2/state.rs, fmi3/state.rs).
pub mod bits {
    use super::Mode;
    pub const INST: u32 = Mode::Instantiated.bit();
    pub const CONF: u32 = Mode::ConfigurationMode.bit();
    pub const INIT: u32 = Mode::InitializationMode.bit();
    pub const EVENT: u32 = Mode::EventMode.bit();
    pub const CONT: u32 = Mode::ContinuousTimeMode.bit();
    pub const STEP: u32 = Mode::StepMode.bit();
    pub const TERM: u32 = Mode::Terminated.bit();
    pub const ERR: u32 = Mode::Error.bit();
    pub const FATAL: u32 = Mode::Fatal.bit();
}

/// What the instance was instantiated for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}
