//! The state machines of FMI 2.0 Co-Simulation (section 4.2.4) and Model
//! Exchange (section 3.2.3), as two tables indexed by a function enum: for
//! each function, the modes in which it may be called. fmi2Instantiate,
//! fmi2GetTypesPlatform and fmi2GetVersion need no instance and are not
//! listed.

use crate::abi::frame::Standard;
use crate::instance::mode_bits::*;
use crate::instance::{Interface, Mode};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    // Both interfaces
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    // Model Exchange
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    // Co-Simulation
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

pub const N_FUNCTIONS: usize = 41;

impl Function {
    pub const ALL: [Function; N_FUNCTIONS] = [
        Function::SetDebugLogging,
        Function::FreeInstance,
        Function::SetupExperiment,
        Function::EnterInitializationMode,
        Function::ExitInitializationMode,
        Function::Terminate,
        Function::Reset,
        Function::GetReal,
        Function::GetInteger,
        Function::GetBoolean,
        Function::GetString,
        Function::SetReal,
        Function::SetInteger,
        Function::SetBoolean,
        Function::SetString,
        Function::GetFMUstate,
        Function::SetFMUstate,
        Function::FreeFMUstate,
        Function::SerializedFMUstateSize,
        Function::SerializeFMUstate,
        Function::DeSerializeFMUstate,
        Function::GetDirectionalDerivative,
        Function::EnterEventMode,
        Function::NewDiscreteStates,
        Function::EnterContinuousTimeMode,
        Function::CompletedIntegratorStep,
        Function::SetTime,
        Function::SetContinuousStates,
        Function::GetDerivatives,
        Function::GetEventIndicators,
        Function::GetContinuousStates,
        Function::GetNominalsOfContinuousStates,
        Function::SetRealInputDerivatives,
        Function::GetRealOutputDerivatives,
        Function::DoStep,
        Function::CancelStep,
        Function::GetStatus,
        Function::GetRealStatus,
        Function::GetIntegerStatus,
        Function::GetBooleanStatus,
        Function::GetStringStatus,
    ];

    pub fn name(self) -> &'static str {
        NAMES[self as usize]
    }
}

const NAMES: [&str; N_FUNCTIONS] = [
    "fmi2SetDebugLogging",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every state of Co-Simulation an instance can be in and still be talked to.
const CS_ALIVE: u32 = INST | INIT | STEP | TERM | ERR;
/// Where values can be read: after initialisation has begun, and for diagnosis.
const CS_READABLE: u32 = INIT | STEP | TERM | ERR;
const ME_ALIVE: u32 = INST | INIT | EVENT | CONT | TERM | ERR;
const ME_READABLE: u32 = INIT | EVENT | CONT | TERM | ERR;

/// Co-Simulation, section 4.2.4 (stepFailed and stepCanceled are never
/// reached: fmi2DoStep is synchronous and keeps its state on failure).
const CO_SIMULATION: [u32; N_FUNCTIONS] = {
    let mut t = [0; N_FUNCTIONS];
    t[Function::SetDebugLogging as usize] = CS_ALIVE;
    t[Function::FreeInstance as usize] = CS_ALIVE | FATAL;
    t[Function::SetupExperiment as usize] = INST;
    t[Function::EnterInitializationMode as usize] = INST;
    t[Function::ExitInitializationMode as usize] = INIT;
    t[Function::Terminate as usize] = STEP | ERR;
    t[Function::Reset as usize] = CS_ALIVE;
    t[Function::GetReal as usize] = CS_READABLE;
    t[Function::GetInteger as usize] = CS_READABLE;
    t[Function::GetBoolean as usize] = CS_READABLE;
    t[Function::GetString as usize] = CS_READABLE;
    t[Function::SetReal as usize] = INST | INIT | STEP;
    t[Function::SetInteger as usize] = INST | INIT | STEP;
    t[Function::SetBoolean as usize] = INST | INIT | STEP;
    t[Function::SetString as usize] = INST | INIT | STEP;
    t[Function::GetFMUstate as usize] = CS_ALIVE;
    t[Function::SetFMUstate as usize] = CS_ALIVE;
    t[Function::FreeFMUstate as usize] = CS_ALIVE;
    t[Function::SerializedFMUstateSize as usize] = CS_ALIVE;
    t[Function::SerializeFMUstate as usize] = CS_ALIVE;
    t[Function::DeSerializeFMUstate as usize] = CS_ALIVE;
    t[Function::GetDirectionalDerivative as usize] = CS_READABLE;
    t[Function::SetRealInputDerivatives as usize] = INST | INIT | STEP;
    t[Function::GetRealOutputDerivatives as usize] = STEP | TERM | ERR;
    // No asynchronous stepping: there is never a step in progress to cancel.
    t[Function::CancelStep as usize] = 0;
    t[Function::DoStep as usize] = STEP;
    t[Function::GetStatus as usize] = STEP | TERM;
    t[Function::GetRealStatus as usize] = STEP | TERM;
    t[Function::GetIntegerStatus as usize] = STEP | TERM;
    t[Function::GetBooleanStatus as usize] = STEP | TERM;
    t[Function::GetStringStatus as usize] = STEP | TERM;
    t
};

/// Model Exchange, section 3.2.3. Which variables may be set in which mode
/// (inputs in continuous-time mode, tunable parameters in event mode) is
/// checked per variable by the instance.
const MODEL_EXCHANGE: [u32; N_FUNCTIONS] = {
    let mut t = [0; N_FUNCTIONS];
    t[Function::SetDebugLogging as usize] = ME_ALIVE;
    t[Function::FreeInstance as usize] = ME_ALIVE | FATAL;
    t[Function::SetupExperiment as usize] = INST;
    t[Function::EnterInitializationMode as usize] = INST;
    t[Function::ExitInitializationMode as usize] = INIT;
    t[Function::Terminate as usize] = EVENT | CONT | ERR;
    t[Function::Reset as usize] = ME_ALIVE;
    t[Function::GetReal as usize] = ME_READABLE;
    t[Function::GetInteger as usize] = ME_READABLE;
    t[Function::GetBoolean as usize] = ME_READABLE;
    t[Function::GetString as usize] = ME_READABLE;
    t[Function::SetReal as usize] = INST | INIT | EVENT | CONT;
    t[Function::SetInteger as usize] = INST | INIT | EVENT;
    t[Function::SetBoolean as usize] = INST | INIT | EVENT;
    t[Function::SetString as usize] = INST | INIT | EVENT;
    t[Function::GetFMUstate as usize] = ME_ALIVE;
    t[Function::SetFMUstate as usize] = ME_ALIVE;
    t[Function::FreeFMUstate as usize] = ME_ALIVE;
    t[Function::SerializedFMUstateSize as usize] = ME_ALIVE;
    t[Function::SerializeFMUstate as usize] = ME_ALIVE;
    t[Function::DeSerializeFMUstate as usize] = ME_ALIVE;
    t[Function::GetDirectionalDerivative as usize] = ME_READABLE;
    t[Function::EnterEventMode as usize] = EVENT | CONT;
    t[Function::NewDiscreteStates as usize] = EVENT;
    t[Function::EnterContinuousTimeMode as usize] = EVENT;
    t[Function::CompletedIntegratorStep as usize] = CONT;
    t[Function::SetTime as usize] = EVENT | CONT;
    t[Function::SetContinuousStates as usize] = CONT;
    t[Function::GetDerivatives as usize] = ME_READABLE;
    t[Function::GetEventIndicators as usize] = ME_READABLE;
    t[Function::GetContinuousStates as usize] = ME_READABLE;
    // Known from instantiation on; not among the calls of Initialization Mode (3.2.3).
    t[Function::GetNominalsOfContinuousStates as usize] = INST | EVENT | CONT | TERM | ERR;
    t
};

/// FMI 2.0 for the common call frame.
pub struct Fmi2;

impl Standard for Fmi2 {
    type Function = Function;

    fn name(function: Function) -> &'static str {
        function.name()
    }

    fn interface_of(function: Function) -> Option<Interface> {
        match function as usize {
            i if i >= Function::SetRealInputDerivatives as usize => Some(Interface::CoSimulation),
            i if i >= Function::EnterEventMode as usize => Some(Interface::ModelExchange),
            _ => None,
        }
    }

    fn allowed(function: Function, interface: Interface, mode: Mode) -> bool {
        let table = match interface {
            Interface::CoSimulation => &CO_SIMULATION,
            Interface::ModelExchange => &MODEL_EXCHANGE,
        };
        table[function as usize] & mode.bit() != 0
    }

    fn mode_name(mode: Mode) -> &'static str {
        match mode {
            Mode::Instantiated => "instantiated",
            Mode::ConfigurationMode => "configurationMode",
            Mode::InitializationMode => "initializationMode",
            Mode::EventMode => "eventMode",
            Mode::ContinuousTimeMode => "continuousTimeMode",
            Mode::StepMode => "stepComplete",
            Mode::Terminated => "terminated",
            Mode::Error => "error",
            Mode::Fatal => "fatal",
        }
    }
}

/// Whether `function` may be called now (for fmi2FreeInstance, outside the frame).
pub fn allowed(function: Function, interface: Interface, mode: Mode) -> bool {
    Fmi2::allowed(function, interface, mode)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_enum_names_and_tables_line_up() {
        for (i, f) in Function::ALL.iter().enumerate() {
            assert_eq!(*f as usize, i);
            assert!(f.name().starts_with("fmi2"));
        }
        assert_eq!(
            NAMES.iter().collect::<std::collections::HashSet<_>>().len(),
            N_FUNCTIONS
        );
    }

    #[test]
    fn interface_specific_functions_are_refused_by_the_other_interface() {
        for f in Function::ALL {
            match Fmi2::interface_of(f) {
                Some(Interface::CoSimulation) => assert_eq!(MODEL_EXCHANGE[f as usize], 0, "{}", f.name()),
                Some(Interface::ModelExchange) => assert_eq!(CO_SIMULATION[f as usize], 0, "{}", f.name()),
                None => assert_ne!(
                    CO_SIMULATION[f as usize] & MODEL_EXCHANGE[f as usize],
                    0,
                    "{}",
                    f.name()
                ),
            }
        }
    }

    #[test]
    fn spot_checks_of_the_standard() {
        let cs = |f, m| allowed(f, Interface::CoSimulation, m);
        let me = |f, m| allowed(f, Interface::ModelExchange, m);
        assert!(cs(Function::DoStep, Mode::StepMode));
        assert!(!cs(Function::DoStep, Mode::Instantiated));
        assert!(!cs(Function::GetReal, Mode::Instantiated));
        assert!(cs(Function::Reset, Mode::Error));
        assert!(!cs(Function::DoStep, Mode::Error));
        assert!(cs(Function::FreeInstance, Mode::Fatal));
        assert!(!cs(Function::Reset, Mode::Fatal));
        assert!(me(Function::SetContinuousStates, Mode::ContinuousTimeMode));
        assert!(!me(Function::SetContinuousStates, Mode::EventMode));
        assert!(me(Function::NewDiscreteStates, Mode::EventMode));
        assert!(!me(Function::NewDiscreteStates, Mode::ContinuousTimeMode));
        assert!(!me(Function::SetInteger, Mode::ContinuousTimeMode));
        assert!(!me(Function::DoStep, Mode::EventMode));
        assert!(me(Function::Terminate, Mode::ContinuousTimeMode));
    }
}
