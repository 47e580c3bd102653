//! The ten Model Exchange functions of fmi2Functions.h.

use super::state::Function;
use super::types::*;
use super::{boolean, call};
use crate::abi::ptr;
use crate::abi::state_vectors;
use crate::instance::{Failure, Instance};

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    unsafe { call(c, Function::EnterEventMode, |inst| inst.enter_event_mode()) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    unsafe {
        call(c, Function::NewDiscreteStates, |inst| {
            if event_info.is_null() {
                return Err(Failure::Error("fmi2EventInfo is NULL".to_string()));
            }
            let update = inst.new_discrete_states()?;
            let info = fmi2EventInfo {
                newDiscreteStatesNeeded: boolean(update.discrete_states_need_update),
                terminateSimulation: boolean(update.terminate_simulation),
                nominalsOfContinuousStatesChanged: boolean(update.nominals_of_continuous_states_changed),
                valuesOfContinuousStatesChanged: boolean(update.values_of_continuous_states_changed),
                nextEventTimeDefined: boolean(update.next_event_time.is_some()),
                nextEventTime: update.next_event_time.unwrap_or(0.0),
            };
            ptr::write(event_info, info).map_err(Failure::from)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        call(c, Function::EnterContinuousTimeMode, |inst| {
            inst.enter_continuous_time_mode()
        })
    }
}

/// The end of an accepted step: the validity monitors watch it, and a new episode
/// asks for event mode, where its count (an Integer output) changes
/// (completedIntegratorStepNotNeeded="false"). The physics does not need it: a host
/// that skips it gets the same trajectory and sees the episodes at its events only.
#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call(c, Function::CompletedIntegratorStep, |inst| {
            for (p, name) in [
                (enter_event_mode, "enterEventMode"),
                (terminate_simulation, "terminateSimulation"),
            ] {
                if p.is_null() {
                    return Err(Failure::Error(format!("{name} is NULL")));
                }
            }
            let episode = inst.completed_integrator_step()?;
            ptr::write(enter_event_mode, if episode { fmi2True } else { fmi2False }).map_err(Failure::from)?;
            ptr::write(terminate_simulation, fmi2False).map_err(Failure::from)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    unsafe { call(c, Function::SetTime, |inst| inst.set_time(time)) }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    unsafe {
        call(c, Function::SetContinuousStates, |inst| {
            state_vectors::given(inst, x, nx, "x", Instance::set_continuous_states)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(c: fmi2Component, derivatives: *mut fmi2Real, nx: usize) -> fmi2Status {
    unsafe {
        call(c, Function::GetDerivatives, |inst| {
            state_vectors::filled(inst, derivatives, nx, "derivatives", Instance::get_derivatives)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    event_indicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    unsafe {
        call(c, Function::GetEventIndicators, |inst| {
            state_vectors::event_indicators(inst, event_indicators, ni, "eventIndicators")
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: fmi2Component, x: *mut fmi2Real, nx: usize) -> fmi2Status {
    unsafe {
        call(c, Function::GetContinuousStates, |inst| {
            state_vectors::filled(inst, x, nx, "x", |inst, out| inst.get_continuous_states(out))
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    unsafe {
        call(c, Function::GetNominalsOfContinuousStates, |inst| {
            state_vectors::filled(inst, x_nominal, nx, "x_nominal", |inst, out| {
                inst.get_nominals_of_continuous_states(out)
            })
        })
    }
}
