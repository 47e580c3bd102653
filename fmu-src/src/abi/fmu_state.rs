//! FMU states for either standard: what fmi2GetFMUstate / fmi3GetFMUState
//! and their siblings do once the frame has checked the instance. An FMU
//! state is a boxed [`Snapshot`]; the importer holds it as a `void *`.

use super::ptr;
use crate::guid;
use crate::instance::snapshot::Snapshot;
use crate::instance::{Failure, Instance, Outcome};
use std::ffi::c_void;
use std::ptr::null_mut;

fn fail<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure::Error(message.into()))
}

/// The snapshot behind an importer's FMU-state pointer, if it is one of ours.
///
/// # Safety
/// `s` must be NULL or a pointer this binary gave out as an FMU state.
unsafe fn snapshot<'a>(s: *mut c_void) -> Option<&'a mut Snapshot> {
    let p = s.cast::<Snapshot>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: by contract a pointer from a get-state call; the magic is checked.
    let snap = unsafe { &mut *p };
    snap.is_valid().then_some(snap)
}

/// The snapshot behind `s`, or an error naming the argument.
unsafe fn known<'a>(s: *mut c_void) -> Outcome<&'a mut Snapshot> {
    unsafe { snapshot(s) }.ok_or_else(|| Failure::Error("FMUstate is NULL or not a state of this FMU".to_string()))
}

/// Takes the instance's state into `*state`: a new one, or the one passed (the standards let an importer reuse it).
///
/// # Safety
/// `state` must be NULL or point at NULL or at an FMU state of this binary.
pub unsafe fn get(inst: &Instance, state: *mut *mut c_void) -> Outcome {
    if state.is_null() {
        return fail("FMUstate is NULL");
    }
    // SAFETY: non-null, by contract readable and writable.
    let existing = unsafe { *state };
    if existing.is_null() {
        // SAFETY: as above.
        unsafe { *state = Box::into_raw(Box::new(inst.snapshot())).cast() };
    } else {
        let snap = unsafe { snapshot(existing) }
            .ok_or_else(|| Failure::Error("*FMUstate is not a state of this FMU".to_string()))?;
        *snap = inst.snapshot();
    }
    Ok(())
}

/// # Safety
/// `state` must be NULL or an FMU state of this binary.
pub unsafe fn set(inst: &mut Instance, state: *mut c_void) -> Outcome {
    inst.restore(unsafe { known(state) }?)
}

/// Frees `*state` and sets it to NULL; NULL is a no-op.
///
/// # Safety
/// As for [`get`].
pub unsafe fn free(state: *mut *mut c_void) -> Outcome {
    // SAFETY: checked for NULL first.
    if state.is_null() || unsafe { (*state).is_null() } {
        return Ok(());
    }
    let snap = unsafe { snapshot(*state) }
        .ok_or_else(|| Failure::Error("*FMUstate is not a state of this FMU".to_string()))?;
    // Clear the magic so a second free of the same pointer is caught.
    snap.invalidate();
    // SAFETY: the box came from `get` or `deserialize`, freed once.
    unsafe {
        drop(Box::from_raw((*state).cast::<Snapshot>()));
        *state = null_mut();
    }
    Ok(())
}

/// # Safety
/// `state` as for [`set`]; `size` NULL or writable.
pub unsafe fn serialized_size(inst: &Instance, state: *mut c_void, size: *mut usize) -> Outcome {
    let bytes = unsafe { known(state) }?
        .to_bytes(guid::of(inst.model))
        .map_err(Failure::from)?;
    unsafe { ptr::write(size, bytes.len()) }.map_err(Failure::from)
}

/// # Safety
/// `state` as for [`set`]; `out` NULL or writable for `size` bytes.
pub unsafe fn serialize(inst: &Instance, state: *mut c_void, out: *mut u8, size: usize) -> Outcome {
    let bytes = unsafe { known(state) }?
        .to_bytes(guid::of(inst.model))
        .map_err(Failure::from)?;
    if size < bytes.len() {
        return fail(format!(
            "the buffer holds {size} bytes but the state needs {}",
            bytes.len()
        ));
    }
    let target = unsafe { ptr::slice_mut(out, bytes.len(), "serializedState") }.map_err(Failure::from)?;
    target.copy_from_slice(&bytes);
    Ok(())
}

/// Reads a serialised state into `*state` (a new one, or the one passed).
///
/// # Safety
/// `bytes` NULL or readable for `size` bytes; `state` as for [`get`].
pub unsafe fn deserialize(inst: &Instance, bytes: *const u8, size: usize, state: *mut *mut c_void) -> Outcome {
    if state.is_null() {
        return fail("FMUstate is NULL");
    }
    if bytes.is_null() {
        return fail("serializedState is NULL");
    }
    let data = unsafe { ptr::slice(bytes, size, "serializedState") }.map_err(Failure::from)?;
    let restored = Snapshot::from_bytes(data, inst.model, guid::of(inst.model))
        .map_err(|e| Failure::Error(format!("cannot read the state: {e}")))?;
    // SAFETY: non-null, by contract readable and writable.
    match unsafe { snapshot(*state) } {
        // An existing state of ours is overwritten, as `get` does.
        Some(existing) => *existing = restored,
        None => unsafe { *state = Box::into_raw(Box::new(restored)).cast() },
    }
    Ok(())
}
