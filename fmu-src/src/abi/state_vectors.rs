//! The host's state-sized arrays of Model Exchange (states, derivatives,
//! nominals, and the event indicators), for either standard: the count is
//! checked against the number of continuous states (of event indicators)
//! before a slice is formed, so a slice longer than the host's array never exists.

use super::ptr;
use crate::instance::{Failure, Instance, Outcome};

/// Hands `n` values at `p` (the host's array `what`) to `f`.
///
/// # Safety
/// `p` must be NULL or readable for `n` values.
#[inline(always)]
pub unsafe fn given(
    inst: &mut Instance,
    p: *const f64,
    n: usize,
    what: &'static str,
    f: impl FnOnce(&mut Instance, &[f64]) -> Outcome,
) -> Outcome {
    inst.check_state_count(n, what)?;
    let values = unsafe { ptr::slice(p, n, what) }.map_err(Failure::from)?;
    f(inst, values)
}

/// Lets `f` fill `n` values at `p` (the host's array `what`).
///
/// # Safety
/// `p` must be NULL or writable for `n` values.
#[inline(always)]
pub unsafe fn filled(
    inst: &mut Instance,
    p: *mut f64,
    n: usize,
    what: &'static str,
    f: impl FnOnce(&mut Instance, &mut [f64]) -> Outcome,
) -> Outcome {
    inst.check_state_count(n, what)?;
    let values = unsafe { ptr::slice_mut(p, n, what) }.map_err(Failure::from)?;
    f(inst, values)
}

/// Lets the instance fill the `n` event indicators at `p`.
///
/// # Safety
/// `p` must be NULL or writable for `n` values.
#[inline(always)]
pub unsafe fn event_indicators(inst: &mut Instance, p: *mut f64, n: usize, what: &'static str) -> Outcome {
    inst.check_event_indicators(n)?;
    let values = unsafe { ptr::slice_mut(p, n, what) }.map_err(Failure::from)?;
    inst.get_event_indicators(values)
}
