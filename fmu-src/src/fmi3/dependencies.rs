//! fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies:
//! what `<ModelStructure>` says, from the same function that writes it
//! (model_description::fmi3): an output's or a state derivative's knowns
//! once initialisation has ended, an initial unknown's before. Every known
//! is a scalar (element index 0) and of kind "dependent" (no
//! dependenciesKind is declared).

use super::state::Function;
use super::types::*;
use super::{call, fail};
use crate::abi::ptr;
use crate::instance::{Failure, Instance, Mode, Outcome};
use model_description::fmi3;

/// The knowns of `vr` as the instance's mode reads `<ModelStructure>`.
fn knowns(inst: &Instance, vr: u32) -> Outcome<Vec<u32>> {
    let model = inst.model;
    let v = fmi3::lookup(model, vr).ok_or_else(|| {
        Failure::Error(format!(
            "value reference {vr} is not a variable of {} (FMI 3.0)",
            model.identifier
        ))
    })?;
    let Some(row) = v.row(model) else {
        return fail("time is the independent variable: it depends on nothing");
    };
    let initial = matches!(
        inst.mode,
        Mode::Instantiated | Mode::ConfigurationMode | Mode::InitializationMode
    );
    if initial && fmi3::initial_unknowns(model).any(|u| u.value_reference == vr) {
        return Ok(fmi3::initial_dependencies(model, row));
    }
    if fmi3::outputs(model)
        .chain(fmi3::state_derivatives(model))
        .any(|u| u.value_reference == vr)
    {
        return Ok(fmi3::dependencies(model, row));
    }
    let until = if initial {
        " (before initialisation ends, its initial unknowns)"
    } else {
        ""
    };
    fail(format!("{} is not an unknown of <ModelStructure>{until}", v.name))
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    vr: fmi3ValueReference,
    n: *mut usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::GetNumberOfVariableDependencies, |inst| {
            let count = knowns(inst, vr)?.len();
            ptr::write(n, count).map_err(Failure::from)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    element_indices_of_dependent: *mut usize,
    independents: *mut fmi3ValueReference,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut fmi3DependencyKind,
    n_dependencies: usize,
) -> fmi3Status {
    unsafe {
        call(instance, Function::GetVariableDependencies, |inst| {
            let refs = knowns(inst, dependent)?;
            if n_dependencies != refs.len() {
                return fail(format!(
                    "nDependencies = {n_dependencies}, but it has {} (fmi3GetNumberOfVariableDependencies)",
                    refs.len()
                ));
            }
            let n = refs.len();
            let of_dependent =
                ptr::slice_mut(element_indices_of_dependent, n, "elementIndicesOfDependent").map_err(Failure::from)?;
            let out = ptr::slice_mut(independents, n, "independents").map_err(Failure::from)?;
            let of_independents = ptr::slice_mut(element_indices_of_independents, n, "elementIndicesOfIndependents")
                .map_err(Failure::from)?;
            let kinds = ptr::slice_mut(dependency_kinds, n, "dependencyKinds").map_err(Failure::from)?;
            for (k, &r) in refs.iter().enumerate() {
                (of_dependent[k], out[k], of_independents[k], kinds[k]) = (0, r, 0, fmi3Dependent);
            }
            Ok(())
        })
    }
}
