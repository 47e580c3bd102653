//! The Model Exchange functions of fmi3Functions.h and the event-mode
//! updates (fmi3UpdateDiscreteStates, fmi3EvaluateDiscreteStates).

use super::call;
use super::state::Function;
use super::types::*;
use crate::abi::{ptr, state_vectors};
use crate::instance::{Failure, Instance, Outcome};

/// Writes each output flag, after checking that none is NULL.
unsafe fn write_flags(flags: &[(*mut fmi3Boolean, &str, bool)]) -> Outcome {
    if let Some((_, name, _)) = flags.iter().find(|(p, _, _)| p.is_null()) {
        return Err(Failure::Error(format!("{name} is NULL")));
    }
    for &(p, _, value) in flags {
        unsafe { ptr::write(p, value) }.map_err(Failure::from)?;
    }
    Ok(())
}

#[no_mangle]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discrete_states_need_update: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    nominals_changed: *mut fmi3Boolean,
    values_changed: *mut fmi3Boolean,
    next_event_time_defined: *mut fmi3Boolean,
    next_event_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, Function::UpdateDiscreteStates, |inst| {
            if next_event_time.is_null() {
                return Err(Failure::Error("nextEventTime is NULL".to_string()));
            }
            let update = inst.new_discrete_states()?;
            write_flags(&[
                (
                    discrete_states_need_update,
                    "discreteStatesNeedUpdate",
                    update.discrete_states_need_update,
                ),
                (terminate_simulation, "terminateSimulation", update.terminate_simulation),
                (
                    nominals_changed,
                    "nominalsOfContinuousStatesChanged",
                    update.nominals_of_continuous_states_changed,
                ),
                (
                    values_changed,
                    "valuesOfContinuousStatesChanged",
                    update.values_of_continuous_states_changed,
                ),
                (
                    next_event_time_defined,
                    "nextEventTimeDefined",
                    update.next_event_time.is_some(),
                ),
            ])?;
            ptr::write(next_event_time, update.next_event_time.unwrap_or(0.0)).map_err(Failure::from)
        })
    }
}

/// There are no discrete states to evaluate (providesEvaluateDiscreteStates="false"): nothing to do.
#[no_mangle]
pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, Function::EvaluateDiscreteStates, |_| Ok(())) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(
            instance,
            Function::EnterContinuousTimeMode,
            Instance::enter_continuous_time_mode,
        )
    }
}

/// The end of an accepted step: the validity monitors watch it, and a new episode
/// asks for event mode, where its count (an Integer output) changes
/// (needsCompletedIntegratorStep="true"). The physics does not need it: a host that
/// skips it gets the same trajectory and sees the episodes at its events only.
#[no_mangle]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    enter_event_mode: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
) -> fmi3Status {
    unsafe {
        call(instance, Function::CompletedIntegratorStep, |inst| {
            if enter_event_mode.is_null() || terminate_simulation.is_null() {
                return write_flags(&[
                    (enter_event_mode, "enterEventMode", false),
                    (terminate_simulation, "terminateSimulation", false),
                ]);
            }
            let episode = inst.completed_integrator_step()?;
            write_flags(&[
                (enter_event_mode, "enterEventMode", episode),
                (terminate_simulation, "terminateSimulation", false),
            ])
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    unsafe { call(instance, Function::SetTime, |inst| inst.set_time(time)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    x: *const fmi3Float64,
    nx: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::SetContinuousStates, |inst| {
            state_vectors::given(inst, x, nx, "continuousStates", Instance::set_continuous_states)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::GetContinuousStateDerivatives, |inst| {
            state_vectors::filled(inst, derivatives, nx, "derivatives", Instance::get_derivatives)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    indicators: *mut fmi3Float64,
    ni: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::GetEventIndicators, |inst| {
            state_vectors::event_indicators(inst, indicators, ni, "eventIndicators")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetContinuousStates(instance: fmi3Instance, x: *mut fmi3Float64, nx: usize) -> fmi3Status {
    unsafe {
        call(instance, Function::GetContinuousStates, |inst| {
            state_vectors::filled(inst, x, nx, "continuousStates", |inst, out| {
                inst.get_continuous_states(out)
            })
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nx: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::GetNominalsOfContinuousStates, |inst| {
            state_vectors::filled(inst, nominals, nx, "nominals", |inst, out| {
                inst.get_nominals_of_continuous_states(out)
            })
        })
    }
}

/// One event indicator per tyre (none for MRBDPack).
#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(instance: fmi3Instance, n: *mut usize) -> fmi3Status {
    unsafe {
        call(instance, Function::GetNumberOfEventIndicators, |inst| {
            ptr::write(n, inst.event_indicator_count()).map_err(Failure::from)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(instance: fmi3Instance, n: *mut usize) -> fmi3Status {
    unsafe {
        call(instance, Function::GetNumberOfContinuousStates, |inst| {
            ptr::write(n, inst.state_count()).map_err(Failure::from)
        })
    }
}
