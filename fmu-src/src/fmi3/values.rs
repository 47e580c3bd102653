//! The getters and setters of fmi3Functions.h. FMI 3.0 value references
//! are those of the FMI 3.0 view of the table (model_description::fmi3): a
//! scalar keeps its FMI 2.0 reference (its table row), an array is one
//! reference for all its elements, and `time` is the independent variable.
//! Float64, Int32 and the enumerations (Int64) have variables; every other
//! type has none, so any reference given to its functions is an error.

use super::state::Function;
use super::types::*;
use super::{call, fail};
use crate::abi::ptr;
use crate::instance::{Failure, Fmi3Scalar, Instance, Outcome, Value};
use model_description::fmi3::{self, Fmi3Variable};
use std::slice::from_ref;

/// The FMI 3.0 variable behind `vr`, checked to be served by `accessor`.
pub(super) fn variable(inst: &Instance, vr: u32, accessor: &str) -> Outcome<Fmi3Variable> {
    let Some(v) = fmi3::lookup(inst.model, vr) else {
        return fail(format!(
            "value reference {vr} is not a variable of {} (FMI 3.0)",
            inst.model.identifier
        ));
    };
    let served = v.fmi3_type.accessor();
    if served != accessor {
        return fail(format!(
            "value reference {vr} ({}) is of type {served}, not {accessor}",
            v.name
        ));
    }
    Ok(v)
}

/// Checks that the variables behind `refs` hold `n_values` values together.
fn check_count(inst: &Instance, refs: &[u32], n_values: usize, accessor: &str) -> Outcome {
    let mut total = 0;
    for &vr in refs {
        total += variable(inst, vr, accessor)?.value_count();
    }
    if total != n_values {
        return fail(format!(
            "nValues = {n_values}, but the {} value references hold {total} values",
            refs.len()
        ));
    }
    Ok(())
}

/// The instance core's getter of scalars of one family, in FMI 2.0 references.
type ReadScalars<T> = fn(&mut Instance, &[u32], &mut [T]) -> Outcome;
/// An importer's value as the instance core takes it.
type ToValue<T> = fn(T) -> Value;

/// Whether a call with `refs` and `n_values` values is its FMI 2.0 twin's:
/// one value per reference, each a scalar of `family`, whose FMI 3.0
/// reference is its FMI 2.0 one. Every check of the general path then
/// passes, and the instance core gets `refs` as they are.
#[inline(always)]
fn scalars_only(inst: &Instance, refs: &[u32], n_values: usize, family: Fmi3Scalar) -> bool {
    refs.len() == n_values && inst.fmi3_scalars_of(refs, family)
}

/// The frame of every fmi3Get* with variables: checks the arrays and their
/// lengths, then lets `read` fill each variable's values (no allocation).
/// Scalars only, of a family with a getter in the instance core (`scalars`),
/// are read in one call of it, as by the FMI 2.0 twin.
unsafe fn get_values<T>(
    instance: fmi3Instance,
    function: Function,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*mut T, usize),
    accessor: &'static str,
    scalars: Option<(Fmi3Scalar, ReadScalars<T>)>,
    read: impl Fn(&mut Instance, Fmi3Variable, &mut [T]) -> Outcome,
) -> fmi3Status {
    unsafe {
        call(instance, function, |inst| {
            let refs = ptr::slice(vr, nvr, "valueReferences").map_err(Failure::from)?;
            let out = ptr::slice_mut(values, n_values, "values").map_err(Failure::from)?;
            if let Some((family, read_scalars)) = scalars {
                if scalars_only(inst, refs, n_values, family) {
                    return read_scalars(inst, refs, out);
                }
            }
            check_count(inst, refs, n_values, accessor)?;
            let mut at = 0;
            for &r in refs {
                let v = variable(inst, r, accessor)?;
                let n = v.value_count();
                read(inst, v, &mut out[at..at + n])?;
                at += n;
            }
            Ok(())
        })
    }
}

/// Values an fmi3Set* call converts on the stack; more (only the two arrays
/// set at once hold that many) go to the heap.
const SET_ON_STACK: usize = 32;

/// The frame of every fmi3Set* with variables: checks the arrays and their
/// lengths, then writes all values or none (Instance::set is atomic). A
/// master's input per step allocates nothing. Scalars only, of a family
/// whose values convert without a check (`scalars`), go to the instance
/// core as they are, as from the FMI 2.0 twin.
unsafe fn set_values<T: Copy>(
    instance: fmi3Instance,
    function: Function,
    (vr, nvr): (*const fmi3ValueReference, usize),
    (values, n_values): (*const T, usize),
    accessor: &'static str,
    scalars: Option<(Fmi3Scalar, ToValue<T>)>,
    convert: impl Fn(&Fmi3Variable, T) -> Outcome<Value>,
) -> fmi3Status {
    // The FMI 2.0 accessor of the rows: Real for Float64, Integer for both integer kinds.
    let fmi2_accessor = if accessor == "Float64" { "Real" } else { "Integer" };
    unsafe {
        call(instance, function, |inst| {
            let refs = ptr::slice(vr, nvr, "valueReferences").map_err(Failure::from)?;
            let given = ptr::slice(values, n_values, "values").map_err(Failure::from)?;
            if let Some((family, value)) = scalars {
                if scalars_only(inst, refs, n_values, family) {
                    return inst.set(refs, given, fmi2_accessor, value);
                }
            }
            check_count(inst, refs, n_values, accessor)?;
            let (mut rows_on_stack, mut converted_on_stack) = ([0u32; SET_ON_STACK], [Value::Real(0.0); SET_ON_STACK]);
            let (mut rows_on_heap, mut converted_on_heap);
            let (rows, converted): (&mut [u32], &mut [Value]) = if n_values <= SET_ON_STACK {
                (&mut rows_on_stack[..n_values], &mut converted_on_stack[..n_values])
            } else {
                (rows_on_heap, converted_on_heap) = (vec![0u32; n_values], vec![Value::Real(0.0); n_values]);
                (&mut rows_on_heap, &mut converted_on_heap)
            };
            let mut at = 0;
            for &r in refs {
                let v = variable(inst, r, accessor)?;
                if v.is_time() {
                    return fail("time is the independent variable: set it with fmi3SetTime (Model Exchange); in Co-Simulation it advances with fmi3DoStep");
                }
                for (row, &x) in v.rows().zip(&given[at..at + v.value_count()]) {
                    rows[at] = row as u32;
                    converted[at] = convert(&v, x)?;
                    at += 1;
                }
            }
            inst.set(rows, converted, fmi2_accessor, |v: Value| v)
        })
    }
}

/// Reads one variable's Float64 values: `time`, a scalar or an array's
/// elements (its rows, in one call).
fn read_float64(inst: &mut Instance, v: Fmi3Variable, out: &mut [f64]) -> Outcome {
    if v.is_time() {
        out[0] = inst.time();
        return Ok(());
    }
    inst.get_real_of(v.rows().map(|row| row as u32), out)
}

/// Reads one Integer or Enumeration variable (never an array, never time).
fn read_integer(inst: &mut Instance, v: Fmi3Variable) -> Outcome<i32> {
    let mut value = 0;
    inst.get_integer(from_ref(&(v.rows().start as u32)), std::slice::from_mut(&mut value))?;
    Ok(value)
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values(
            instance,
            Function::GetFloat64,
            (vr, nvr),
            (values, n_values),
            "Float64",
            Some((Fmi3Scalar::Float64, Instance::get_real)),
            read_float64,
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values(
            instance,
            Function::GetInt32,
            (vr, nvr),
            (values, n_values),
            "Int32",
            Some((Fmi3Scalar::Int32, Instance::get_integer)),
            |inst, v, out| {
                out[0] = read_integer(inst, v)?;
                Ok(())
            },
        )
    }
}

/// Enumerations: FMI 3.0 reads and writes them as Int64.
#[no_mangle]
pub unsafe extern "C" fn fmi3GetInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        get_values(
            instance,
            Function::GetInt64,
            (vr, nvr),
            (values, n_values),
            "Int64",
            None,
            |inst, v, out| {
                out[0] = i64::from(read_integer(inst, v)?);
                Ok(())
            },
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetFloat64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_values(
            instance,
            Function::SetFloat64,
            (vr, nvr),
            (values, n_values),
            "Float64",
            Some((Fmi3Scalar::Float64, Value::Real)),
            |_, x| Ok(Value::Real(x)),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt32(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_values(
            instance,
            Function::SetInt32,
            (vr, nvr),
            (values, n_values),
            "Int32",
            Some((Fmi3Scalar::Int32, Value::Integer)),
            |_, x| Ok(Value::Integer(x)),
        )
    }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetInt64(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int64,
    n_values: usize,
) -> fmi3Status {
    unsafe {
        set_values(
            instance,
            Function::SetInt64,
            (vr, nvr),
            (values, n_values),
            "Int64",
            None,
            |v, x| {
                i32::try_from(x)
                    .map(Value::Integer)
                    .or_else(|_| fail(format!("{} = {x} is not a value of its enumeration", v.name)))
            },
        )
    }
}

/// The types without variables: a call with no value references does
/// nothing; any reference is unknown or of another type, and the message
/// says which.
pub(super) unsafe fn no_variables(
    instance: fmi3Instance,
    function: Function,
    vr: *const fmi3ValueReference,
    nvr: usize,
    accessor: &'static str,
) -> fmi3Status {
    unsafe {
        call(instance, function, |inst| {
            let refs = ptr::slice(vr, nvr, "valueReferences").map_err(Failure::from)?;
            match refs.first() {
                Some(&r) => variable(inst, r, accessor).map(|_| ()),
                None => Ok(()),
            }
        })
    }
}

macro_rules! without_variables {
    ($($get:ident, $get_fn:ident, $set:ident, $set_fn:ident, $t:ty, $accessor:literal;)*) => {$(
        #[no_mangle]
        pub unsafe extern "C" fn $get_fn(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _values: *mut $t, _n_values: usize) -> fmi3Status {
            unsafe { no_variables(instance, Function::$get, vr, nvr, $accessor) }
        }

        #[no_mangle]
        pub unsafe extern "C" fn $set_fn(instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _values: *const $t, _n_values: usize) -> fmi3Status {
            unsafe { no_variables(instance, Function::$set, vr, nvr, $accessor) }
        }
    )*};
}

without_variables! {
    GetFloat32, fmi3GetFloat32, SetFloat32, fmi3SetFloat32, fmi3Float32, "Float32";
    GetInt8, fmi3GetInt8, SetInt8, fmi3SetInt8, fmi3Int8, "Int8";
    GetUInt8, fmi3GetUInt8, SetUInt8, fmi3SetUInt8, fmi3UInt8, "UInt8";
    GetInt16, fmi3GetInt16, SetInt16, fmi3SetInt16, fmi3Int16, "Int16";
    GetUInt16, fmi3GetUInt16, SetUInt16, fmi3SetUInt16, fmi3UInt16, "UInt16";
    GetUInt32, fmi3GetUInt32, SetUInt32, fmi3SetUInt32, fmi3UInt32, "UInt32";
    GetUInt64, fmi3GetUInt64, SetUInt64, fmi3SetUInt64, fmi3UInt64, "UInt64";
    GetBoolean, fmi3GetBoolean, SetBoolean, fmi3SetBoolean, fmi3Boolean, "Boolean";
    GetString, fmi3GetString, SetString, fmi3SetString, fmi3String, "String";
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _value_sizes: *mut usize,
    _values: *mut fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    unsafe { no_variables(instance, Function::GetBinary, vr, nvr, "Binary") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _value_sizes: *const usize,
    _values: *const fmi3Binary,
    _n_values: usize,
) -> fmi3Status {
    unsafe { no_variables(instance, Function::SetBinary, vr, nvr, "Binary") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3GetClock(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _values: *mut fmi3Clock,
) -> fmi3Status {
    unsafe { no_variables(instance, Function::GetClock, vr, nvr, "Clock") }
}

#[no_mangle]
pub unsafe extern "C" fn fmi3SetClock(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    _values: *const fmi3Clock,
) -> fmi3Status {
    unsafe { no_variables(instance, Function::SetClock, vr, nvr, "Clock") }
}
