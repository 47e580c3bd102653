//! The state machines of FMI 3.0 Model Exchange (section 3.2) and
//! Co-Simulation (section 4.2), as one row per function that takes an
//! instance: the modes in which each interface may call it. The instantiate
//! functions and fmi3GetVersion need no instance.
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

use crate::abi::state_table::{standard, Row};
use crate::instance::mode_bits::*;
use crate::instance::Mode;

/// FMI 3.0 for the common call frame.
pub struct Fmi3;

standard! {
    Fmi3, "fmi3", rows: row, mode_names: MODE_NAMES;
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

/// Every state an instance can be in and still be talked to.
const ME_ALIVE: u32 = INST | INIT | EVENT | CONT | TERM | ERR;
const CS_ALIVE: u32 = INST | INIT | STEP | TERM | ERR;
/// Where values are read.
const ME_READABLE: u32 = INIT | EVENT | CONT | TERM | ERR;
const CS_READABLE: u32 = INIT | STEP | TERM | ERR;
/// Where the model has been initialised and not failed.
const ME_RUNNING: u32 = EVENT | CONT;
const CS_RUNNING: u32 = STEP;

const fn row(function: Function) -> Row {
    use Function::*;
    match function {
        SetDebugLogging | Reset | GetNumberOfVariableDependencies | GetVariableDependencies => {
            Row::both(ME_ALIVE, CS_ALIVE)
        }
        SetFMUState | FreeFMUState | SerializedFMUStateSize | SerializeFMUState | DeserializeFMUState => {
            Row::both(ME_ALIVE, CS_ALIVE)
        }
        GetFMUState => Row::both(ME_ALIVE & !ERR, CS_ALIVE & !ERR),
        FreeInstance => Row::both(ME_ALIVE | FATAL, CS_ALIVE | FATAL),
        EnterInitializationMode | EnterConfigurationMode => Row::both(INST, INST),
        ExitInitializationMode => Row::both(INIT, INIT),
        ExitConfigurationMode => Row::both(CONF, CONF),
        EnterEventMode => Row::both(CONT, 0),
        Terminate => Row::both(ME_RUNNING, CS_RUNNING),
        EvaluateDiscreteStates | UpdateDiscreteStates => Row::both(EVENT, 0),
        GetFloat32 | GetFloat64 | GetInt8 | GetUInt8 | GetInt16 | GetUInt16 | GetInt32 | GetUInt32 | GetInt64
        | GetUInt64 | GetBoolean | GetString | GetBinary => Row::both(ME_READABLE, CS_READABLE),
        SetFloat32 | SetFloat64 => Row::both(INST | INIT | EVENT | CONT, INST | INIT | STEP),
        SetInt8 | SetUInt8 | SetInt16 | SetUInt16 | SetInt32 | SetUInt32 | SetInt64 | SetUInt64 | SetBoolean
        | SetString | SetBinary => Row::both(INST | INIT | EVENT, INST | INIT | STEP),
        GetDirectionalDerivative | GetAdjointDerivative => {
            Row::both(INIT | ME_RUNNING | TERM, INIT | CS_RUNNING | TERM)
        }
        // No clocks: each call with a value reference is refused by its body.
        GetClock
        | SetClock
        | GetIntervalDecimal
        | GetIntervalFraction
        | GetShiftDecimal
        | GetShiftFraction
        | SetIntervalDecimal
        | SetIntervalFraction
        | SetShiftDecimal
        | SetShiftFraction
        | ActivateModelPartition => Row::both(ME_ALIVE, CS_ALIVE),

        EnterContinuousTimeMode => Row::model_exchange(EVENT),
        CompletedIntegratorStep | SetContinuousStates => Row::model_exchange(CONT),
        SetTime => Row::model_exchange(EVENT | CONT),
        GetContinuousStateDerivatives | GetEventIndicators | GetContinuousStates => Row::model_exchange(ME_READABLE),
        GetNominalsOfContinuousStates | GetNumberOfEventIndicators | GetNumberOfContinuousStates => {
            Row::model_exchange(ME_ALIVE)
        }

        EnterStepMode => Row::co_simulation(0),
        GetOutputDerivatives => Row::co_simulation(STEP | TERM | ERR),
        DoStep => Row::co_simulation(STEP),
    }
}

/// The states' names in the standard's text, in the order of [`Mode::ALL`].
const MODE_NAMES: [&str; Mode::ALL.len()] = [
    "Instantiated",
    "Configuration Mode",
    "Initialization Mode",
    "Event Mode",
    "Continuous-Time Mode",
    "Step Mode",
    "Terminated",
    "an error state (after fmi3Error)",
    "a fatal state (after fmi3Fatal)",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::abi::state_table::Standard;
    use crate::instance::Interface;

    #[test]
    fn the_names_are_the_standard_s_and_unique() {
        // The functions of fmi3Functions.h that take an instance.
        crate::abi::state_table::check_names::<Fmi3>(Function::ALL, "fmi3", 71);
    }

    #[test]
    fn spot_checks_of_the_standard() {
        let cs = |f, m| Fmi3::allowed(f, Interface::CoSimulation, m);
        let me = |f, m| Fmi3::allowed(f, Interface::ModelExchange, m);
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
        assert_eq!(
            Fmi3::interface_of(Function::EnterStepMode),
            Some(Interface::CoSimulation)
        );
        assert_eq!(Fmi3::interface_of(Function::EnterEventMode), None);
        assert_eq!(Fmi3::mode_name(Mode::ContinuousTimeMode), "Continuous-Time Mode");
    }
}
