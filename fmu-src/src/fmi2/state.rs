//! The Co-Simulation state machine of FMI 2.0 (section 4.2.4), as one
//! table: for each function, the states in which it may be called.

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepFailed = 1 << 3,
    StepCanceled = 1 << 4,
    Terminated = 1 << 5,
    Error = 1 << 6,
    Fatal = 1 << 7,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }
}

const INST: u32 = State::Instantiated as u32;
const INIT: u32 = State::InitializationMode as u32;
const DONE: u32 = State::StepComplete as u32;
const FAIL: u32 = State::StepFailed as u32;
const CANC: u32 = State::StepCanceled as u32;
const TERM: u32 = State::Terminated as u32;
const ERR: u32 = State::Error as u32;

/// Every state an instance can be in and still be talked to.
const ALIVE: u32 = INST | INIT | DONE | FAIL | CANC | TERM | ERR;
/// Where values can be read: after initialisation has begun, and for diagnosis.
const READABLE: u32 = INIT | DONE | FAIL | CANC | TERM | ERR;

/// (function, allowed states). `fmi2Instantiate`, `fmi2GetTypesPlatform`
/// and `fmi2GetVersion` need no instance and are not listed.
/// The calls made every communication step come first: the table is
/// searched on every call.
pub const ALLOWED: &[(&str, u32)] = &[
    ("fmi2DoStep", DONE),
    ("fmi2GetReal", READABLE),
    ("fmi2SetReal", INST | INIT | DONE),
    ("fmi2SetDebugLogging", ALIVE),
    ("fmi2FreeInstance", ALIVE | State::Fatal as u32),
    ("fmi2SetupExperiment", INST),
    ("fmi2EnterInitializationMode", INST),
    ("fmi2ExitInitializationMode", INIT),
    ("fmi2Terminate", DONE | FAIL | ERR),
    ("fmi2Reset", ALIVE),
    ("fmi2GetInteger", READABLE),
    ("fmi2GetBoolean", READABLE),
    ("fmi2GetString", READABLE),
    ("fmi2SetInteger", INST | INIT | DONE),
    ("fmi2SetBoolean", INST | INIT | DONE),
    ("fmi2SetString", INST | INIT | DONE),
    ("fmi2GetFMUstate", ALIVE),
    ("fmi2SetFMUstate", ALIVE),
    ("fmi2FreeFMUstate", ALIVE),
    ("fmi2SerializedFMUstateSize", ALIVE),
    ("fmi2SerializeFMUstate", ALIVE),
    ("fmi2DeSerializeFMUstate", ALIVE),
    ("fmi2GetDirectionalDerivative", READABLE),
    ("fmi2SetRealInputDerivatives", INST | INIT | DONE),
    ("fmi2GetRealOutputDerivatives", DONE | FAIL | CANC | TERM | ERR),
    // No asynchronous stepping: there is never a step in progress to cancel.
    ("fmi2CancelStep", 0),
    ("fmi2GetStatus", DONE | FAIL | TERM),
    ("fmi2GetRealStatus", DONE | FAIL | TERM),
    ("fmi2GetIntegerStatus", DONE | FAIL | TERM),
    ("fmi2GetBooleanStatus", DONE | FAIL | TERM),
    ("fmi2GetStringStatus", DONE | FAIL | TERM),
];

/// Whether `function` may be called in `state`. Unknown names are refused.
pub fn allowed(function: &str, state: State) -> bool {
    ALLOWED.iter().find(|(f, _)| *f == function).is_some_and(|(_, mask)| mask & state as u32 != 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_covers_the_31_instance_functions_once() {
        assert_eq!(ALLOWED.len(), 31);
        for (i, (f, _)) in ALLOWED.iter().enumerate() {
            assert!(ALLOWED[i + 1..].iter().all(|(g, _)| g != f), "{f} twice");
        }
    }

    #[test]
    fn spot_checks_of_the_standard() {
        assert!(allowed("fmi2DoStep", State::StepComplete));
        assert!(!allowed("fmi2DoStep", State::Instantiated));
        assert!(!allowed("fmi2GetReal", State::Instantiated));
        assert!(allowed("fmi2Reset", State::Error));
        assert!(!allowed("fmi2DoStep", State::Error));
        assert!(allowed("fmi2FreeInstance", State::Fatal));
        assert!(!allowed("fmi2Reset", State::Fatal));
        assert!(!allowed("fmi2NoSuchFunction", State::StepComplete));
    }
}
