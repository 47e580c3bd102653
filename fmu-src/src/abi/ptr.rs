//! The only place that turns importer pointers into Rust references. Every
//! helper checks for NULL and for the instance's magic number first.

use crate::error::{Error, Result};
use crate::instance::{Instance, INSTANCE_MAGIC};
use std::ffi::{c_char, c_void, CStr};

/// The instance behind `c`, if `c` points at a live one.
///
/// # Safety
/// `c` must be NULL or a pointer returned by `fmi2Instantiate` or `fmi3Instantiate*`.
pub unsafe fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
    let p = c.cast::<Instance>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-null, aligned, and by contract from an instantiate call; the
    // magic check catches most freed or foreign pointers.
    let inst = unsafe { &mut *p };
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

/// A slice of `n` items at `p`; `n == 0` needs no pointer.
///
/// # Safety
/// If `n > 0` and `p` is not NULL, `p` must point at `n` valid items.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &'static str) -> Result<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Error::NullArray { what, n });
    }
    // SAFETY: by contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// A mutable slice of `n` items at `p`.
///
/// # Safety
/// As for [`slice`], and nothing else may alias the items during the call.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &'static str) -> Result<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Error::NullArray { what, n });
    }
    // SAFETY: by contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A NUL-terminated C string as Rust text (invalid UTF-8 is replaced).
///
/// # Safety
/// `p` must be NULL or point at a NUL-terminated string.
pub unsafe fn text(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: by contract.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Writes `value` through `p` if it is not NULL.
///
/// # Safety
/// `p` must be NULL or valid for one write of `T`.
pub unsafe fn write<T>(p: *mut T, value: T) -> Result<()> {
    if p.is_null() {
        return Err(Error::NullOutput);
    }
    // SAFETY: by contract.
    unsafe { p.write(value) };
    Ok(())
}
