//! mrbd-stepper: the stepping loop of an FMI 2.0 Co-Simulation FMU in compiled code.
//!
//! A sweep case steps the packaged FMU 20 000 times (20 s at 1 ms) and reads
//! its outputs after every step. Done from Python, each of those 40 000 FMI
//! calls costs microseconds of interpreter and ctypes work, ten times the
//! FMU's own work. Here the loop runs in one call: the Python side (the module
//! `mrbd.stepper`) loads and instantiates the FMU through fmpy as before, then
//! hands this library the FMU's own `fmi2DoStep` and `fmi2GetReal` (function
//! pointers taken from the FMU's shared library), the instance, the
//! communication points and a buffer for the outputs.
//!
//! No dependencies and no `unsafe` beyond turning the C arguments into slices
//! and calling the two function pointers; the loop itself is safe Rust
//! ([`run`]) and tested with closures.

use std::ffi::{c_int, c_uint, c_void};

/// Version of the C interface below; `mrbd.stepper` refuses a library with another.
pub const ABI_VERSION: c_uint = 1;

/// fmi2Status values above which a call failed (fmi2Discard, fmi2Error, fmi2Fatal),
/// as fmpy treats them: fmi2OK and fmi2Warning go on.
const FMI2_WARNING: c_int = 1;
const FMI2_TRUE: c_int = 1;

/// `fmi2DoStep(c, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)`.
pub type Fmi2DoStep = unsafe extern "C" fn(*mut c_void, f64, f64, c_int) -> c_int;
/// `fmi2GetReal(c, vr[], nvr, value[])`.
pub type Fmi2GetReal = unsafe extern "C" fn(*mut c_void, *const c_uint, usize, *mut f64) -> c_int;

/// Which call ended a run early.
pub const FAILED_NONE: c_int = 0;
pub const FAILED_DO_STEP: c_int = 1;
pub const FAILED_GET_REAL: c_int = 2;
pub const FAILED_ARGUMENTS: c_int = -1;

/// What a run did.
#[repr(C)]
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct RunOutcome {
    /// Rows of the output buffer filled, the one at the first communication point included.
    pub rows: usize,
    /// The worst status returned: fmi2OK (0), fmi2Warning (1), or the failing call's (>= 2).
    pub status: c_int,
    /// FAILED_NONE, or the call that failed (FAILED_DO_STEP, FAILED_GET_REAL), or
    /// FAILED_ARGUMENTS (a null pointer or a size that overflows).
    pub failed_call: c_int,
}

/// The loop: read the outputs at `times[0]`, then for each k step from
/// `times[k]` to `times[k + 1]` (step size `times[k + 1] - times[k]`, the same
/// arithmetic as fmpy's simulate_fmu) and read the outputs again.
///
/// `values` holds one column of `times.len()` values per output (column-major:
/// output j at point k is `values[j * times.len() + k]`), so each output's
/// series is contiguous for the metrics. The run stops at the first call that
/// returns more than fmi2Warning.
pub fn run(
    mut do_step: impl FnMut(f64, f64) -> c_int,
    mut get_real: impl FnMut(&mut [f64]) -> c_int,
    times: &[f64],
    values: &mut [f64],
    n_vr: usize,
) -> RunOutcome {
    let mut outcome = RunOutcome::default();
    let n_times = times.len();
    let mut row = vec![0.0; n_vr];
    let mut read = |outcome: &mut RunOutcome| -> bool {
        // With no outputs there is nothing to read, but every step is still taken.
        let status = if n_vr > 0 { get_real(&mut row) } else { 0 };
        outcome.status = outcome.status.max(status);
        if status > FMI2_WARNING {
            outcome.failed_call = FAILED_GET_REAL;
            return false;
        }
        for (j, v) in row.iter().enumerate() {
            if let Some(slot) = values.get_mut(j * n_times + outcome.rows) {
                *slot = *v;
            }
        }
        outcome.rows += 1;
        true
    };
    if times.is_empty() || !read(&mut outcome) {
        return outcome;
    }
    for pair in times.windows(2) {
        let status = do_step(pair[0], pair[1] - pair[0]);
        outcome.status = outcome.status.max(status);
        if status > FMI2_WARNING {
            outcome.failed_call = FAILED_DO_STEP;
            return outcome;
        }
        if !read(&mut outcome) {
            return outcome;
        }
    }
    outcome
}

/// The version of this C interface ([`ABI_VERSION`]).
#[no_mangle]
pub extern "C" fn mrbd_stepper_abi_version() -> c_uint {
    ABI_VERSION
}

/// Runs [`run`] on an FMU instance through its own `fmi2DoStep` and `fmi2GetReal`.
///
/// `times` holds `n_times` communication points, `vrs` the `n_vr` value
/// references read at each, `values` room for `n_vr * n_times` doubles (column
/// j: output j at every point, see [`run`]). The outcome goes to `*outcome`; returns 0, or -1
/// (and FAILED_ARGUMENTS) when a pointer is null or the sizes overflow.
///
/// # Safety
/// `do_step` and `get_real` must be the FMU's functions and `component` an
/// instance of that FMU that is initialised (stepComplete); `times`, `vrs`
/// and `values` must point to at least the said number of elements (`vrs` and
/// `values` may be null when `n_vr` is 0), `values` must not overlap the
/// others, and `outcome` must point to a writable RunOutcome.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // the C signature: one pointer or size per argument
pub unsafe extern "C" fn mrbd_stepper_run(
    do_step: Option<Fmi2DoStep>,
    get_real: Option<Fmi2GetReal>,
    component: *mut c_void,
    times: *const f64,
    n_times: usize,
    vrs: *const c_uint,
    n_vr: usize,
    values: *mut f64,
    outcome: *mut RunOutcome,
) -> c_int {
    let Some(outcome) = (unsafe { outcome.as_mut() }) else {
        return -1;
    };
    let bad = RunOutcome {
        failed_call: FAILED_ARGUMENTS,
        ..RunOutcome::default()
    };
    let (Some(do_step), Some(get_real)) = (do_step, get_real) else {
        *outcome = bad;
        return -1;
    };
    let Some(n_values) = n_times.checked_mul(n_vr) else {
        *outcome = bad;
        return -1;
    };
    if component.is_null() || times.is_null() || (n_vr > 0 && (vrs.is_null() || values.is_null())) {
        *outcome = bad;
        return -1;
    }
    // SAFETY: non-null and, by the caller's contract, of these lengths.
    let times = unsafe { std::slice::from_raw_parts(times, n_times) };
    let (vrs, values): (&[c_uint], &mut [f64]) = if n_vr > 0 {
        unsafe {
            (
                std::slice::from_raw_parts(vrs, n_vr),
                std::slice::from_raw_parts_mut(values, n_values),
            )
        }
    } else {
        (&[], &mut [])
    };
    *outcome = run(
        // SAFETY: the FMU's own functions on its own initialised instance.
        |t, h| unsafe { do_step(component, t, h, FMI2_TRUE) },
        |row| unsafe { get_real(component, vrs.as_ptr(), vrs.len(), row.as_mut_ptr()) },
        times,
        values,
        n_vr,
    );
    0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fake FMU: x(t) = t, outputs [x, 2x]; fails (status 3) at `fail_at`.
    struct Fake {
        t: f64,
        calls: Vec<(f64, f64)>,
        fail_step_at: Option<usize>,
        fail_read_at: Option<usize>,
        reads: usize,
    }

    fn fake() -> Fake {
        Fake {
            t: 0.0,
            calls: Vec::new(),
            fail_step_at: None,
            fail_read_at: None,
            reads: 0,
        }
    }

    fn run_fake(f: &mut Fake, times: &[f64], n_vr: usize) -> (RunOutcome, Vec<f64>) {
        let mut values = vec![f64::NAN; times.len() * n_vr];
        let cell = std::cell::RefCell::new(f);
        let out = run(
            |t, h| {
                let mut f = cell.borrow_mut();
                if f.fail_step_at == Some(f.calls.len()) {
                    return 3;
                }
                f.calls.push((t, h));
                f.t = t + h;
                if f.calls.len() == 2 {
                    1
                } else {
                    0
                }
            },
            |row| {
                let mut f = cell.borrow_mut();
                if f.fail_read_at == Some(f.reads) {
                    return 3;
                }
                f.reads += 1;
                for (j, v) in row.iter_mut().enumerate() {
                    *v = f.t * (j + 1) as f64;
                }
                0
            },
            times,
            &mut values,
            n_vr,
        );
        (out, values)
    }

    #[test]
    fn steps_between_the_points_and_reads_after_each() {
        let times = [0.0, 0.1, 0.25, 0.3];
        let mut f = fake();
        let (out, values) = run_fake(&mut f, &times, 2);
        // The second step returned fmi2Warning: the run goes on and reports it.
        assert_eq!(
            out,
            RunOutcome {
                rows: 4,
                status: 1,
                failed_call: FAILED_NONE
            }
        );
        assert_eq!(f.calls, vec![(0.0, 0.1), (0.1, 0.25 - 0.1), (0.25, 0.3 - 0.25)]);
        assert_eq!(values, vec![0.0, 0.1, 0.25, 0.3, 0.0, 0.2, 0.5, 0.6]);
    }

    #[test]
    fn stops_at_the_first_failing_call() {
        let times = [0.0, 1.0, 2.0, 3.0];
        let mut f = Fake {
            fail_step_at: Some(1),
            ..fake()
        };
        let (out, values) = run_fake(&mut f, &times, 1);
        assert_eq!(
            out,
            RunOutcome {
                rows: 2,
                status: 3,
                failed_call: FAILED_DO_STEP
            }
        );
        // The points not reached are left as they were.
        assert_eq!(&values[..2], &[0.0, 1.0]);
        assert!(values[2].is_nan() && values[3].is_nan());

        let mut f = Fake {
            fail_read_at: Some(2),
            ..fake()
        };
        let (out, _) = run_fake(&mut f, &times, 1);
        assert_eq!(
            out,
            RunOutcome {
                rows: 2,
                status: 3,
                failed_call: FAILED_GET_REAL
            }
        );
        assert_eq!(f.calls.len(), 2);
    }

    #[test]
    fn no_outputs_still_steps_and_no_points_does_nothing() {
        let mut f = fake();
        let (out, _) = run_fake(&mut f, &[0.0, 0.5, 1.0], 0);
        assert_eq!(
            out,
            RunOutcome {
                rows: 3,
                status: 1,
                failed_call: FAILED_NONE
            }
        );
        assert_eq!(f.calls.len(), 2);
        let mut f = fake();
        let (out, _) = run_fake(&mut f, &[], 2);
        assert_eq!(out, RunOutcome::default());
        assert!(f.calls.is_empty() && f.reads == 0);
    }

    #[test]
    fn null_arguments_are_refused() {
        let mut out = RunOutcome::default();
        let times = [0.0, 1.0];
        // SAFETY: every pointer is null or valid; the function must check before use.
        let rc = unsafe {
            mrbd_stepper_run(
                None,
                None,
                std::ptr::null_mut(),
                times.as_ptr(),
                2,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                &mut out,
            )
        };
        assert_eq!((rc, out.failed_call), (-1, FAILED_ARGUMENTS));
        assert_eq!(
            unsafe {
                mrbd_stepper_run(
                    None,
                    None,
                    std::ptr::null_mut(),
                    std::ptr::null(),
                    0,
                    std::ptr::null(),
                    0,
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                )
            },
            -1
        );
        assert_eq!(mrbd_stepper_abi_version(), ABI_VERSION);
    }
}
