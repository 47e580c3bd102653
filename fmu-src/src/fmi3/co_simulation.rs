//! The Co-Simulation functions of fmi3Functions.h.

use super::state::Function;
use super::types::*;
use super::values::variable;
use super::{call, fail};
use crate::abi::ptr;
use crate::instance::Failure;

/// Without event mode there is no Event Mode to leave (hasEventMode="false").
#[no_mangle]
pub unsafe extern "C" fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status {
    unsafe { call(instance, Function::EnterStepMode, |_| Ok(())) }
}

/// First derivatives of outputs at the communication point (all outputs
/// are scalars, so nValues = nValueReferences).
#[no_mangle]
pub unsafe extern "C" fn fmi3GetOutputDerivatives(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    orders: *const fmi3Int32,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::GetOutputDerivatives, |inst| {
            let refs = ptr::slice(vr, nvr, "valueReferences").map_err(Failure::from)?;
            let orders = ptr::slice(orders, nvr, "orders").map_err(Failure::from)?;
            let out = ptr::slice_mut(values, n_values, "values").map_err(Failure::from)?;
            for &r in refs {
                let v = variable(inst, r, "Float64")?;
                if v.dimension.is_some() || v.is_time() {
                    return fail(format!(
                        "{} is not an output: fmi3GetOutputDerivatives applies to Float64 outputs only",
                        v.name
                    ));
                }
            }
            if n_values != nvr {
                return fail(format!("nValues = {n_values}, but the {nvr} outputs hold {nvr} values"));
            }
            // Scalars keep their FMI 2.0 value references.
            inst.output_derivatives(refs, orders, out, "fmi3GetOutputDerivatives")
        })
    }
}

/// One step to currentCommunicationPoint + communicationStepSize: never an
/// event, never early, never a request to terminate.
#[no_mangle]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, Function::DoStep, |inst| {
            let flags = [
                (event_handling_needed, "eventHandlingNeeded"),
                (terminate_simulation, "terminateSimulation"),
                (early_return, "earlyReturn"),
            ];
            if let Some((_, name)) = flags.iter().find(|(p, _)| p.is_null()) {
                return fail(format!("{name} is NULL"));
            }
            if last_successful_time.is_null() {
                return fail("lastSuccessfulTime is NULL");
            }
            let result = inst.do_step(current_communication_point, communication_step_size);
            for (p, _) in flags {
                p.write(false);
            }
            last_successful_time.write(inst.last_successful_time());
            result
        })
    }
}
