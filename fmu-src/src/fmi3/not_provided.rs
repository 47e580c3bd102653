//! What this FMU has nothing for: clocks (no clock variables), the
//! configuration modes (no structural parameters) and Scheduled Execution.
//! Each function exists, because importers load all of fmi3Functions.h, and
//! says why it cannot do what is asked.

use super::state::Function;
use super::types::*;
use super::values::no_variables;
use super::{call, fail};

macro_rules! clock_functions {
    ($($name:ident, $function:ident, ($($arg:ident: $t:ty),*);)*) => {$(
        /// No clocks: a call with no value references does nothing, any reference is refused.
        #[no_mangle]
        #[allow(unused_variables)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, $($arg: $t),*) -> fmi3Status {
            unsafe { no_variables(instance, Function::$function, vr, nvr, "Clock") }
        }
    )*};
}

clock_functions! {
    fmi3GetIntervalDecimal, GetIntervalDecimal, (intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetIntervalFraction, GetIntervalFraction, (counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier);
    fmi3GetShiftDecimal, GetShiftDecimal, (shifts: *mut fmi3Float64);
    fmi3GetShiftFraction, GetShiftFraction, (counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
    fmi3SetIntervalDecimal, SetIntervalDecimal, (intervals: *const fmi3Float64);
    fmi3SetIntervalFraction, SetIntervalFraction, (counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
    fmi3SetShiftDecimal, SetShiftDecimal, (shifts: *const fmi3Float64);
    fmi3SetShiftFraction, SetShiftFraction, (counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
}

const NO_STRUCTURAL_PARAMETERS: &str = "this FMU has no structural parameters, so there is no configuration mode";

#[no_mangle]
pub unsafe extern "C" fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(instance, Function::EnterConfigurationMode, |_| {
            fail(NO_STRUCTURAL_PARAMETERS)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status {
    unsafe {
        call(instance, Function::ExitConfigurationMode, |_| {
            fail(NO_STRUCTURAL_PARAMETERS)
        })
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3ActivateModelPartition(
    instance: fmi3Instance,
    _clock: fmi3ValueReference,
    _time: fmi3Float64,
) -> fmi3Status {
    unsafe {
        call(instance, Function::ActivateModelPartition, |_| {
            fail("a Scheduled Execution function, but this FMU provides only Model Exchange and Co-Simulation")
        })
    }
}
