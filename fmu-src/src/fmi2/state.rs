//! The state machines of FMI 2.0 Co-Simulation (section 4.2.4) and Model
//! Exchange (section 3.2.3), as one row per function: the modes in which
//! each interface may call it. fmi2Instantiate, fmi2GetTypesPlatform and
//! fmi2GetVersion need no instance and are not listed. Which variables may
//! be set in which mode (inputs in continuous-time mode, tunable parameters
//! in event mode) is checked per variable by the instance.

use crate::abi::state_table::{standard, Row};
use crate::instance::mode_bits::*;
use crate::instance::Mode;

/// FMI 2.0 for the common call frame.
pub struct Fmi2;

standard! {
    Fmi2, "fmi2", rows: row, mode_names: MODE_NAMES;
    // Both interfaces
    SetDebugLogging, FreeInstance, SetupExperiment, EnterInitializationMode, ExitInitializationMode, Terminate, Reset,
    GetReal, GetInteger, GetBoolean, GetString, SetReal, SetInteger, SetBoolean, SetString,
    GetFMUstate, SetFMUstate, FreeFMUstate, SerializedFMUstateSize, SerializeFMUstate, DeSerializeFMUstate,
    GetDirectionalDerivative,
    // Model Exchange
    EnterEventMode, NewDiscreteStates, EnterContinuousTimeMode, CompletedIntegratorStep, SetTime, SetContinuousStates,
    GetDerivatives, GetEventIndicators, GetContinuousStates, GetNominalsOfContinuousStates,
    // Co-Simulation
    SetRealInputDerivatives, GetRealOutputDerivatives, DoStep, CancelStep,
    GetStatus, GetRealStatus, GetIntegerStatus, GetBooleanStatus, GetStringStatus,
}

/// Every state an instance can be in and still be talked to.
const ME_ALIVE: u32 = INST | INIT | EVENT | CONT | TERM | ERR;
const CS_ALIVE: u32 = INST | INIT | STEP | TERM | ERR;
/// Where values can be read: after initialisation has begun, and for diagnosis.
const ME_READABLE: u32 = INIT | EVENT | CONT | TERM | ERR;
const CS_READABLE: u32 = INIT | STEP | TERM | ERR;

/// Model Exchange (3.2.3) and Co-Simulation (4.2.4; stepFailed and
/// stepCanceled are never reached: fmi2DoStep is synchronous and keeps its
/// state on failure).
const fn row(function: Function) -> Row {
    use Function::*;
    match function {
        SetDebugLogging | Reset => Row::both(ME_ALIVE, CS_ALIVE),
        GetFMUstate | SetFMUstate | FreeFMUstate | SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate => {
            Row::both(ME_ALIVE, CS_ALIVE)
        }
        FreeInstance => Row::both(ME_ALIVE | FATAL, CS_ALIVE | FATAL),
        SetupExperiment | EnterInitializationMode => Row::both(INST, INST),
        ExitInitializationMode => Row::both(INIT, INIT),
        Terminate => Row::both(EVENT | CONT | ERR, STEP | ERR),
        GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => Row::both(ME_READABLE, CS_READABLE),
        SetReal => Row::both(INST | INIT | EVENT | CONT, INST | INIT | STEP),
        SetInteger | SetBoolean | SetString => Row::both(INST | INIT | EVENT, INST | INIT | STEP),

        EnterEventMode | SetTime => Row::model_exchange(EVENT | CONT),
        NewDiscreteStates | EnterContinuousTimeMode => Row::model_exchange(EVENT),
        CompletedIntegratorStep | SetContinuousStates => Row::model_exchange(CONT),
        GetDerivatives | GetEventIndicators | GetContinuousStates => Row::model_exchange(ME_READABLE),
        // Known from instantiation on; not among the calls of Initialization Mode (3.2.3).
        GetNominalsOfContinuousStates => Row::model_exchange(INST | EVENT | CONT | TERM | ERR),

        SetRealInputDerivatives => Row::co_simulation(INST | INIT | STEP),
        GetRealOutputDerivatives => Row::co_simulation(STEP | TERM | ERR),
        DoStep => Row::co_simulation(STEP),
        // No asynchronous stepping: there is never a step in progress to cancel.
        CancelStep => Row::co_simulation(0),
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            Row::co_simulation(STEP | TERM)
        }
    }
}

/// The states' names in the standard's state machines, in the order of [`Mode::ALL`].
const MODE_NAMES: [&str; Mode::ALL.len()] = [
    "instantiated",
    "configurationMode",
    "initializationMode",
    "eventMode",
    "continuousTimeMode",
    "stepComplete",
    "terminated",
    "error",
    "fatal",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::abi::state_table::Standard;
    use crate::instance::Interface;

    #[test]
    fn the_names_are_the_standard_s_and_unique() {
        // The functions of fmi2Functions.h that take an instance.
        crate::abi::state_table::check_names::<Fmi2>(Function::ALL, "fmi2", 41);
        assert_eq!(Function::DeSerializeFMUstate.name(), "fmi2DeSerializeFMUstate");
    }

    #[test]
    fn functions_of_both_interfaces_are_callable_in_both() {
        for &f in Function::ALL {
            let row = Fmi2::TABLE[f as usize];
            if row.only.is_none() {
                assert_ne!(row.model_exchange & row.co_simulation, 0, "{}", f.name());
            }
        }
    }

    #[test]
    fn spot_checks_of_the_standard() {
        let cs = |f, m| Fmi2::allowed(f, Interface::CoSimulation, m);
        let me = |f, m| Fmi2::allowed(f, Interface::ModelExchange, m);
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
        assert_eq!(Fmi2::interface_of(Function::DoStep), Some(Interface::CoSimulation));
        assert_eq!(Fmi2::interface_of(Function::SetTime), Some(Interface::ModelExchange));
        assert_eq!(Fmi2::mode_name(Mode::StepMode), "stepComplete");
    }
}
