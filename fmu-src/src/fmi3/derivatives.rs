//! fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: J·seed and
//! seedᵀ·J for the Jacobian J of the unknowns (outputs, state derivatives,
//! calculated values) with respect to the knowns (inputs; in Model Exchange
//! also the continuous states), exact from dual numbers
//! (instance/directional.rs). FMI 3.0 references are expanded to the table
//! rows they hold: an array unknown is one reference for all its elements.

use super::state::Function;
use super::types::*;
use super::values::variable;
use super::{call, fail};
use crate::abi::ptr;
use crate::instance::{Failure, Instance, Outcome};

/// The table rows (FMI 2.0 references) behind FMI 3.0 references `refs`.
fn rows(inst: &Instance, refs: &[u32], what: &str) -> Outcome<Vec<u32>> {
    let mut rows = Vec::with_capacity(refs.len());
    for &r in refs {
        let v = variable(inst, r, "Float64")?;
        if v.is_time() {
            return fail(format!(
                "time cannot be among the {what}: derivatives are with respect to inputs and states"
            ));
        }
        rows.extend(v.rows().map(|row| row as u32));
    }
    Ok(rows)
}

/// Checks the arrays of either call and hands the rows and slices on.
unsafe fn derivative_call(
    instance: fmi3Instance,
    function: Function,
    (unknowns, n_unknowns): (*const fmi3ValueReference, usize),
    (knowns, n_knowns): (*const fmi3ValueReference, usize),
    (seed, n_seed): (*const fmi3Float64, usize),
    (sensitivity, n_sensitivity): (*mut fmi3Float64, usize),
    compute: impl FnOnce(&mut Instance, &[u32], &[u32], &[f64], &mut [f64]) -> Outcome,
) -> fmi3Status {
    unsafe {
        call(instance, function, |inst| {
            let adjoint = function == Function::GetAdjointDerivative;
            let enabled = if adjoint {
                inst.model.capabilities.provides_adjoint_derivatives
            } else {
                inst.model.capabilities.provides_directional_derivative
            };
            if !enabled {
                return fail(format!(
                    "{} are not provided by {}",
                    if adjoint {
                        "adjoint derivatives"
                    } else {
                        "directional derivatives"
                    },
                    inst.model.identifier
                ));
            }
            let unknown_refs = ptr::slice(unknowns, n_unknowns, "unknowns").map_err(Failure::from)?;
            let known_refs = ptr::slice(knowns, n_knowns, "knowns").map_err(Failure::from)?;
            let seed = ptr::slice(seed, n_seed, "seed").map_err(Failure::from)?;
            let result = ptr::slice_mut(sensitivity, n_sensitivity, "sensitivity").map_err(Failure::from)?;
            let (unknown_rows, known_rows) = (rows(inst, unknown_refs, "unknowns")?, rows(inst, known_refs, "knowns")?);
            // Directional: the seed runs over the knowns, the result over the unknowns; adjoint the other way.
            let (seeded, resulting) = if adjoint {
                (&unknown_rows, &known_rows)
            } else {
                (&known_rows, &unknown_rows)
            };
            if seed.len() != seeded.len() || result.len() != resulting.len() {
                return fail(format!(
                    "nSeed = {} and nSensitivity = {}, but the references hold {} and {} values",
                    seed.len(),
                    result.len(),
                    seeded.len(),
                    resulting.len()
                ));
            }
            compute(inst, &unknown_rows, &known_rows, seed, result)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    unsafe {
        derivative_call(
            instance,
            Function::GetDirectionalDerivative,
            (unknowns, n_unknowns),
            (knowns, n_knowns),
            (seed, n_seed),
            (sensitivity, n_sensitivity),
            Instance::directional_derivative,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetAdjointDerivative(
    instance: fmi3Instance,
    unknowns: *const fmi3ValueReference,
    n_unknowns: usize,
    knowns: *const fmi3ValueReference,
    n_knowns: usize,
    seed: *const fmi3Float64,
    n_seed: usize,
    sensitivity: *mut fmi3Float64,
    n_sensitivity: usize,
) -> fmi3Status {
    unsafe {
        derivative_call(
            instance,
            Function::GetAdjointDerivative,
            (unknowns, n_unknowns),
            (knowns, n_knowns),
            (seed, n_seed),
            (sensitivity, n_sensitivity),
            Instance::adjoint_derivative,
        )
    }
}
