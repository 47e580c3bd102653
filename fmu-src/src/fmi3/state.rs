//! The state machines of FMI 3.0 Model Exchange (section 3.2) and
//! Co-Simulation (section 4.2), as two tables indexed by a function enum:
//! for each function that takes an instance, the modes in which it may be
//! called. The instantiate functions and fmi3GetVersion need no instance.
//!
//! Readings where the standard leaves room, or where this FMU narrows it:
//! - Co-Simulation without event mode (hasEventMode="false"): Event Mode is
//!   never entered, so fmi3EnterEventMode, fmi3UpdateDiscreteStates,
//!   fmi3EvaluateDiscreteStates and fmi3EnterStepMode are refused there.
//! - Errors: after fmi3Error an instance takes fmi3SetFMUState, fmi3Reset,
//!   fmi3FreeInstance and, for diagnosis, the getters; not fmi3GetFMUState
//!   (FMI 3.0, 2.2.3) and not fmi3Terminate.
//! - Functions this FMU has nothing for (clocks, configuration mode,
//!   scheduled execution) get past the state check wherever the instance
//!   lives (configuration mode: where the standard allows it) and then
//!   refuse with a message saying why (a state error would mislead).

use crate::abi::frame::Standard;
use crate::instance::mode_bits::*;
use crate::instance::{Interface, Mode};

macro_rules! functions {
    ($($f:ident),* $(,)?) => {
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function { $($f),* }

        impl Function {
            pub const ALL: &'static [Function] = &[$(Function::$f),*];

            pub fn name(self) -> &'static str {
                match self { $(Function::$f => concat!("fmi3", stringify!($f))),* }
            }
        }
    };
}

functions! {
    // Both interfaces
    SetDebugLogging, FreeInstance, EnterInitializationMode, ExitInitializationMode, EnterEventMode, Terminate, Reset,
    GetFloat32, GetFloat64, GetInt8, GetUInt8, GetInt16, GetUInt16, GetInt32, GetUInt32, GetInt64, GetUInt64,
    GetBoolean, GetString, GetBinary, GetClock,
    SetFloat32, SetFloat64, SetInt8, SetUInt8, SetInt16, SetUInt16, SetInt32, SetUInt32, SetInt64, SetUInt64,
    SetBoolean, SetString, SetBinary, SetClock,
    GetNumberOfVariableDependencies, GetVariableDependencies,
    GetFMUState, SetFMUState, FreeFMUState, SerializedFMUStateSize, SerializeFMUState, DeserializeFMUState,
    GetDirectionalDerivative, GetAdjointDerivative,
    EnterConfigurationMode, ExitConfigurationMode,
    GetIntervalDecimal, GetIntervalFraction, GetShiftDecimal, GetShiftFraction,
    SetIntervalDecimal, SetIntervalFraction, SetShiftDecimal, SetShiftFraction,
    EvaluateDiscreteStates, UpdateDiscreteStates,
    // Scheduled Execution (never instantiated here)
    ActivateModelPartition,
    // Model Exchange
    EnterContinuousTimeMode, CompletedIntegratorStep, SetTime, SetContinuousStates, GetContinuousStateDerivatives,
    GetEventIndicators, GetContinuousStates, GetNominalsOfContinuousStates, GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    // Co-Simulation
    EnterStepMode, GetOutputDerivatives, DoStep,
}

const N: usize = Function::ALL.len();

/// The masks of one interface: where an instance lives, where values are
/// read, where Float64 and where discrete values are written, where the
/// model has been initialised and not failed.
struct Masks {
    alive: u32,
    readable: u32,
    set_continuous: u32,
    set_discrete: u32,
    running: u32,
}

const fn common(m: Masks) -> [u32; N] {
    let mut t = [0; N];
    let mut i = 0;
    while i < N {
        t[i] = match Function::ALL[i] {
            Function::SetDebugLogging | Function::Reset => m.alive,
            Function::FreeInstance => m.alive | FATAL,
            Function::EnterInitializationMode => INST,
            Function::ExitInitializationMode => INIT,
            Function::GetFloat32
            | Function::GetFloat64
            | Function::GetInt8
            | Function::GetUInt8
            | Function::GetInt16
            | Function::GetUInt16
            | Function::GetInt32
            | Function::GetUInt32
            | Function::GetInt64
            | Function::GetUInt64
            | Function::GetBoolean
            | Function::GetString
            | Function::GetBinary => m.readable,
            Function::SetFloat32 | Function::SetFloat64 => m.set_continuous,
            Function::SetInt8
            | Function::SetUInt8
            | Function::SetInt16
            | Function::SetUInt16
            | Function::SetInt32
            | Function::SetUInt32
            | Function::SetInt64
            | Function::SetUInt64
            | Function::SetBoolean
            | Function::SetString
            | Function::SetBinary => m.set_discrete,
            Function::GetNumberOfVariableDependencies | Function::GetVariableDependencies => m.alive,
            Function::GetFMUState => m.alive & !ERR,
            Function::SetFMUState
            | Function::FreeFMUState
            | Function::SerializedFMUStateSize
            | Function::SerializeFMUState
            | Function::DeserializeFMUState => m.alive,
            Function::GetDirectionalDerivative | Function::GetAdjointDerivative => INIT | m.running | TERM,
            Function::EnterConfigurationMode => INST,
            Function::ExitConfigurationMode => CONF,
            // No clocks: each call with a value reference is refused by its body.
            Function::GetClock
            | Function::SetClock
            | Function::GetIntervalDecimal
            | Function::GetIntervalFraction
            | Function::GetShiftDecimal
            | Function::GetShiftFraction
            | Function::SetIntervalDecimal
            | Function::SetIntervalFraction
            | Function::SetShiftDecimal
            | Function::SetShiftFraction => m.alive,
            Function::ActivateModelPartition => m.alive,
            _ => 0,
        };
        i += 1;
    }
    t
}

const ME_ALIVE: u32 = INST | INIT | EVENT | CONT | TERM | ERR;
const CS_ALIVE: u32 = INST | INIT | STEP | TERM | ERR;

const MODEL_EXCHANGE: [u32; N] = {
    let readable = INIT | EVENT | CONT | TERM | ERR;
    let mut t = common(Masks {
        alive: ME_ALIVE,
        readable,
        set_continuous: INST | INIT | EVENT | CONT,
        set_discrete: INST | INIT | EVENT,
        running: EVENT | CONT,
    });
    t[Function::EnterEventMode as usize] = CONT;
    t[Function::Terminate as usize] = EVENT | CONT;
    t[Function::EvaluateDiscreteStates as usize] = EVENT;
    t[Function::UpdateDiscreteStates as usize] = EVENT;
    t[Function::EnterContinuousTimeMode as usize] = EVENT;
    t[Function::CompletedIntegratorStep as usize] = CONT;
    t[Function::SetTime as usize] = EVENT | CONT;
    t[Function::SetContinuousStates as usize] = CONT;
    t[Function::GetContinuousStateDerivatives as usize] = readable;
    t[Function::GetEventIndicators as usize] = readable;
    t[Function::GetContinuousStates as usize] = readable;
    t[Function::GetNominalsOfContinuousStates as usize] = ME_ALIVE;
    t[Function::GetNumberOfEventIndicators as usize] = ME_ALIVE;
    t[Function::GetNumberOfContinuousStates as usize] = ME_ALIVE;
    t
};

const CO_SIMULATION: [u32; N] = {
    let mut t = common(Masks {
        alive: CS_ALIVE,
        readable: INIT | STEP | TERM | ERR,
        set_continuous: INST | INIT | STEP,
        set_discrete: INST | INIT | STEP,
        running: STEP,
    });
    t[Function::Terminate as usize] = STEP;
    t[Function::GetOutputDerivatives as usize] = STEP | TERM | ERR;
    t[Function::DoStep as usize] = STEP;
    t
};

/// FMI 3.0 for the common call frame.
pub struct Fmi3;

impl Standard for Fmi3 {
    type Function = Function;

    fn name(function: Function) -> &'static str {
        function.name()
    }

    fn interface_of(function: Function) -> Option<Interface> {
        match function as usize {
            i if i >= Function::EnterStepMode as usize => Some(Interface::CoSimulation),
            i if i >= Function::EnterContinuousTimeMode as usize => Some(Interface::ModelExchange),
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
            Mode::Instantiated => "Instantiated",
            Mode::ConfigurationMode => "Configuration Mode",
            Mode::InitializationMode => "Initialization Mode",
            Mode::EventMode => "Event Mode",
            Mode::ContinuousTimeMode => "Continuous-Time Mode",
            Mode::StepMode => "Step Mode",
            Mode::Terminated => "Terminated",
            Mode::Error => "an error state (after fmi3Error)",
            Mode::Fatal => "a fatal state (after fmi3Fatal)",
        }
    }
}

/// Whether `function` may be called now (for fmi3FreeInstance, outside the frame).
pub fn allowed(function: Function, interface: Interface, mode: Mode) -> bool {
    Fmi3::allowed(function, interface, mode)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_names_are_the_standard_s_and_unique() {
        for (i, f) in Function::ALL.iter().enumerate() {
            assert_eq!(*f as usize, i);
            assert!(f.name().starts_with("fmi3"));
        }
        let names: std::collections::HashSet<_> = Function::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(names.len(), N);
        assert_eq!(N, 71, "the functions of fmi3Functions.h that take an instance");
    }

    #[test]
    fn interface_specific_functions_are_refused_by_the_other_interface() {
        for &f in Function::ALL {
            match Fmi3::interface_of(f) {
                Some(Interface::CoSimulation) => assert_eq!(MODEL_EXCHANGE[f as usize], 0, "{}", f.name()),
                Some(Interface::ModelExchange) => assert_eq!(CO_SIMULATION[f as usize], 0, "{}", f.name()),
                None => {}
            }
        }
    }

    #[test]
    fn spot_checks_of_the_standard() {
        let cs = |f, m| allowed(f, Interface::CoSimulation, m);
        let me = |f, m| allowed(f, Interface::ModelExchange, m);
        assert!(cs(Function::DoStep, Mode::StepMode));
        assert!(!cs(Function::DoStep, Mode::InitializationMode));
        assert!(!cs(Function::EnterStepMode, Mode::InitializationMode));
        assert!(cs(Function::SetFloat64, Mode::StepMode));
        assert!(!cs(Function::GetFMUState, Mode::Error));
        assert!(cs(Function::SetFMUState, Mode::Error));
        assert!(cs(Function::FreeInstance, Mode::Fatal));
        assert!(!cs(Function::Reset, Mode::Fatal));
        assert!(me(Function::SetFloat64, Mode::ContinuousTimeMode));
        assert!(!me(Function::SetInt64, Mode::ContinuousTimeMode));
        assert!(me(Function::UpdateDiscreteStates, Mode::EventMode));
        assert!(!me(Function::UpdateDiscreteStates, Mode::ContinuousTimeMode));
        assert!(me(Function::EnterEventMode, Mode::ContinuousTimeMode));
        assert!(!me(Function::DoStep, Mode::EventMode));
        assert!(!me(Function::GetFloat64, Mode::Instantiated));
    }
}
