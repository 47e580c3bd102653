//! Every exported function's signature against the official FMI 2.0 and
//! 3.0 headers: the dev-dependency fmi-sys runs bindgen over the headers the
//! Modelica Association publishes (fmi2FunctionTypes.h, fmi3FunctionTypes.h),
//! and each of the 119 functions is assigned to the header's `...TYPE`. The
//! check is the compilation: a parameter or return type that differs from
//! the header's fails the build of this test.
//!
//! Our types are compared through [`Abi`], which maps each to the type the
//! header uses: the same primitive, pointer or function pointer, the shared
//! status enum to the headers' `fmi2Status`/`fmi3Status` (a C enum, which
//! bindgen writes as `c_uint`), and the two FMI 2.0 structs to the headers'
//! structs, whose layouts are compared field by field below.
#![allow(non_snake_case)]

use fmi_sys::{fmi2 as h2, fmi3 as h3};
use std::ffi::c_void;
use std::marker::PhantomData;
use std::mem::{align_of, offset_of, size_of};
use MRBDHalfCar::abi::status::Status;
use MRBDHalfCar::fmi2::*;
use MRBDHalfCar::fmi3::*;

/// The header's type for one of ours.
trait Abi {
    type Header;
}

macro_rules! same_in_the_header {
    ($($t:ty),*) => { $(impl Abi for $t { type Header = $t; })* };
}
same_in_the_header!((), bool, f32, f64, i8, u8, i16, u16, i32, u32, i64, u64, usize, c_void);

impl<T: Abi> Abi for *mut T {
    type Header = *mut T::Header;
}
impl<T: Abi> Abi for *const T {
    type Header = *const T::Header;
}
impl<T: Abi> Abi for Option<T> {
    type Header = Option<T::Header>;
}
/// fmi2Status and fmi3Status: C enums.
impl Abi for Status {
    type Header = std::ffi::c_uint;
}
impl Abi for fmi2CallbackFunctions {
    type Header = h2::fmi2CallbackFunctions;
}
impl Abi for fmi2EventInfo {
    type Header = h2::fmi2EventInfo;
}

macro_rules! function_pointers {
    ($($a:ident),*) => {
        impl<R: Abi, $($a: Abi),*> Abi for unsafe extern "C" fn($($a),*) -> R {
            type Header = unsafe extern "C" fn($($a::Header),*) -> R::Header;
        }
    };
}
function_pointers!();
function_pointers!(A);
function_pointers!(A, B);
function_pointers!(A, B, C);
function_pointers!(A, B, C, D);
function_pointers!(A, B, C, D, E);
function_pointers!(A, B, C, D, E, F);
function_pointers!(A, B, C, D, E, F, G);
function_pointers!(A, B, C, D, E, F, G, H);
function_pointers!(A, B, C, D, E, F, G, H, I);
function_pointers!(A, B, C, D, E, F, G, H, I, J);
function_pointers!(A, B, C, D, E, F, G, H, I, J, K);
function_pointers!(A, B, C, D, E, F, G, H, I, J, K, L);

/// fmi2CallbackLogger: variadic.
impl<R: Abi, A: Abi, B: Abi, C: Abi, D: Abi, E: Abi> Abi for unsafe extern "C" fn(A, B, C, D, E, ...) -> R {
    type Header = unsafe extern "C" fn(A::Header, B::Header, C::Header, D::Header, E::Header, ...) -> R::Header;
}

/// Compiles only if both are the same type.
fn same<T>(_: PhantomData<T>, _: PhantomData<T>) {}

/// The header's function type (`Option` of a pointer) for one of ours.
fn header_of<F: Abi>(_: F) -> PhantomData<Option<F::Header>> {
    PhantomData
}

/// Compiles only if the field's type maps to the header's field type.
fn same_field<O, H, A: Abi<Header = B>, B>(_: fn(&O) -> &A, _: fn(&H) -> &B) {}

/// Assigns each of our functions to the header's type (the underscores
/// are its parameters), and returns their names.
macro_rules! signatures {
    ($header:ident; $($f:ident($($arg:tt),*) => $t:ident,)*) => {{
        $(
            let ours: unsafe extern "C" fn($($arg),*) -> _ = $f;
            same(header_of(ours), PhantomData::<$header::$t>);
        )*
        vec![$(stringify!($f)),*]
    }};
}

/// The same size, alignment, field offsets and field types as the header's struct.
macro_rules! same_layout {
    ($ours:ty, $header:ty; $($field:ident),* $(,)?) => {{
        assert_eq!(size_of::<$ours>(), size_of::<$header>());
        assert_eq!(align_of::<$ours>(), align_of::<$header>());
        $(
            assert_eq!(offset_of!($ours, $field), offset_of!($header, $field), stringify!($field));
            same_field(|s: &$ours| &s.$field, |s: &$header| &s.$field);
        )*
    }};
}

fn all_unique(names: &[&str]) -> bool {
    let set: std::collections::HashSet<_> = names.iter().collect();
    set.len() == names.len()
}

#[test]
fn the_44_fmi2_functions_have_the_header_s_signatures() {
    let names = signatures! {
        h2;
        fmi2GetTypesPlatform() => fmi2GetTypesPlatformTYPE,
        fmi2GetVersion() => fmi2GetVersionTYPE,
        fmi2SetDebugLogging(_, _, _, _) => fmi2SetDebugLoggingTYPE,
        fmi2Instantiate(_, _, _, _, _, _, _) => fmi2InstantiateTYPE,
        fmi2FreeInstance(_) => fmi2FreeInstanceTYPE,
        fmi2SetupExperiment(_, _, _, _, _, _) => fmi2SetupExperimentTYPE,
        fmi2EnterInitializationMode(_) => fmi2EnterInitializationModeTYPE,
        fmi2ExitInitializationMode(_) => fmi2ExitInitializationModeTYPE,
        fmi2Terminate(_) => fmi2TerminateTYPE,
        fmi2Reset(_) => fmi2ResetTYPE,
        fmi2GetReal(_, _, _, _) => fmi2GetRealTYPE,
        fmi2GetInteger(_, _, _, _) => fmi2GetIntegerTYPE,
        fmi2GetBoolean(_, _, _, _) => fmi2GetBooleanTYPE,
        fmi2GetString(_, _, _, _) => fmi2GetStringTYPE,
        fmi2SetReal(_, _, _, _) => fmi2SetRealTYPE,
        fmi2SetInteger(_, _, _, _) => fmi2SetIntegerTYPE,
        fmi2SetBoolean(_, _, _, _) => fmi2SetBooleanTYPE,
        fmi2SetString(_, _, _, _) => fmi2SetStringTYPE,
        fmi2GetFMUstate(_, _) => fmi2GetFMUstateTYPE,
        fmi2SetFMUstate(_, _) => fmi2SetFMUstateTYPE,
        fmi2FreeFMUstate(_, _) => fmi2FreeFMUstateTYPE,
        fmi2SerializedFMUstateSize(_, _, _) => fmi2SerializedFMUstateSizeTYPE,
        fmi2SerializeFMUstate(_, _, _, _) => fmi2SerializeFMUstateTYPE,
        fmi2DeSerializeFMUstate(_, _, _, _) => fmi2DeSerializeFMUstateTYPE,
        fmi2GetDirectionalDerivative(_, _, _, _, _, _, _) => fmi2GetDirectionalDerivativeTYPE,
        fmi2EnterEventMode(_) => fmi2EnterEventModeTYPE,
        fmi2NewDiscreteStates(_, _) => fmi2NewDiscreteStatesTYPE,
        fmi2EnterContinuousTimeMode(_) => fmi2EnterContinuousTimeModeTYPE,
        fmi2CompletedIntegratorStep(_, _, _, _) => fmi2CompletedIntegratorStepTYPE,
        fmi2SetTime(_, _) => fmi2SetTimeTYPE,
        fmi2SetContinuousStates(_, _, _) => fmi2SetContinuousStatesTYPE,
        fmi2GetDerivatives(_, _, _) => fmi2GetDerivativesTYPE,
        fmi2GetEventIndicators(_, _, _) => fmi2GetEventIndicatorsTYPE,
        fmi2GetContinuousStates(_, _, _) => fmi2GetContinuousStatesTYPE,
        fmi2GetNominalsOfContinuousStates(_, _, _) => fmi2GetNominalsOfContinuousStatesTYPE,
        fmi2SetRealInputDerivatives(_, _, _, _, _) => fmi2SetRealInputDerivativesTYPE,
        fmi2GetRealOutputDerivatives(_, _, _, _, _) => fmi2GetRealOutputDerivativesTYPE,
        fmi2DoStep(_, _, _, _) => fmi2DoStepTYPE,
        fmi2CancelStep(_) => fmi2CancelStepTYPE,
        fmi2GetStatus(_, _, _) => fmi2GetStatusTYPE,
        fmi2GetRealStatus(_, _, _) => fmi2GetRealStatusTYPE,
        fmi2GetIntegerStatus(_, _, _) => fmi2GetIntegerStatusTYPE,
        fmi2GetBooleanStatus(_, _, _) => fmi2GetBooleanStatusTYPE,
        fmi2GetStringStatus(_, _, _) => fmi2GetStringStatusTYPE,
    };
    assert_eq!(names.len(), 44, "fmi2FunctionTypes.h declares 44 functions");
    assert!(all_unique(&names));
}

#[test]
fn the_75_fmi3_functions_have_the_header_s_signatures() {
    let names = signatures! {
        h3;
        fmi3GetVersion() => fmi3GetVersionTYPE,
        fmi3SetDebugLogging(_, _, _, _) => fmi3SetDebugLoggingTYPE,
        fmi3InstantiateModelExchange(_, _, _, _, _, _, _) => fmi3InstantiateModelExchangeTYPE,
        fmi3InstantiateCoSimulation(_, _, _, _, _, _, _, _, _, _, _, _) => fmi3InstantiateCoSimulationTYPE,
        fmi3InstantiateScheduledExecution(_, _, _, _, _, _, _, _, _, _) => fmi3InstantiateScheduledExecutionTYPE,
        fmi3FreeInstance(_) => fmi3FreeInstanceTYPE,
        fmi3EnterInitializationMode(_, _, _, _, _, _) => fmi3EnterInitializationModeTYPE,
        fmi3ExitInitializationMode(_) => fmi3ExitInitializationModeTYPE,
        fmi3EnterEventMode(_) => fmi3EnterEventModeTYPE,
        fmi3Terminate(_) => fmi3TerminateTYPE,
        fmi3Reset(_) => fmi3ResetTYPE,
        fmi3GetFloat32(_, _, _, _, _) => fmi3GetFloat32TYPE,
        fmi3GetFloat64(_, _, _, _, _) => fmi3GetFloat64TYPE,
        fmi3GetInt8(_, _, _, _, _) => fmi3GetInt8TYPE,
        fmi3GetUInt8(_, _, _, _, _) => fmi3GetUInt8TYPE,
        fmi3GetInt16(_, _, _, _, _) => fmi3GetInt16TYPE,
        fmi3GetUInt16(_, _, _, _, _) => fmi3GetUInt16TYPE,
        fmi3GetInt32(_, _, _, _, _) => fmi3GetInt32TYPE,
        fmi3GetUInt32(_, _, _, _, _) => fmi3GetUInt32TYPE,
        fmi3GetInt64(_, _, _, _, _) => fmi3GetInt64TYPE,
        fmi3GetUInt64(_, _, _, _, _) => fmi3GetUInt64TYPE,
        fmi3GetBoolean(_, _, _, _, _) => fmi3GetBooleanTYPE,
        fmi3GetString(_, _, _, _, _) => fmi3GetStringTYPE,
        fmi3GetBinary(_, _, _, _, _, _) => fmi3GetBinaryTYPE,
        fmi3GetClock(_, _, _, _) => fmi3GetClockTYPE,
        fmi3SetFloat32(_, _, _, _, _) => fmi3SetFloat32TYPE,
        fmi3SetFloat64(_, _, _, _, _) => fmi3SetFloat64TYPE,
        fmi3SetInt8(_, _, _, _, _) => fmi3SetInt8TYPE,
        fmi3SetUInt8(_, _, _, _, _) => fmi3SetUInt8TYPE,
        fmi3SetInt16(_, _, _, _, _) => fmi3SetInt16TYPE,
        fmi3SetUInt16(_, _, _, _, _) => fmi3SetUInt16TYPE,
        fmi3SetInt32(_, _, _, _, _) => fmi3SetInt32TYPE,
        fmi3SetUInt32(_, _, _, _, _) => fmi3SetUInt32TYPE,
        fmi3SetInt64(_, _, _, _, _) => fmi3SetInt64TYPE,
        fmi3SetUInt64(_, _, _, _, _) => fmi3SetUInt64TYPE,
        fmi3SetBoolean(_, _, _, _, _) => fmi3SetBooleanTYPE,
        fmi3SetString(_, _, _, _, _) => fmi3SetStringTYPE,
        fmi3SetBinary(_, _, _, _, _, _) => fmi3SetBinaryTYPE,
        fmi3SetClock(_, _, _, _) => fmi3SetClockTYPE,
        fmi3GetNumberOfVariableDependencies(_, _, _) => fmi3GetNumberOfVariableDependenciesTYPE,
        fmi3GetVariableDependencies(_, _, _, _, _, _, _) => fmi3GetVariableDependenciesTYPE,
        fmi3GetFMUState(_, _) => fmi3GetFMUStateTYPE,
        fmi3SetFMUState(_, _) => fmi3SetFMUStateTYPE,
        fmi3FreeFMUState(_, _) => fmi3FreeFMUStateTYPE,
        fmi3SerializedFMUStateSize(_, _, _) => fmi3SerializedFMUStateSizeTYPE,
        fmi3SerializeFMUState(_, _, _, _) => fmi3SerializeFMUStateTYPE,
        fmi3DeserializeFMUState(_, _, _, _) => fmi3DeserializeFMUStateTYPE,
        fmi3GetDirectionalDerivative(_, _, _, _, _, _, _, _, _) => fmi3GetDirectionalDerivativeTYPE,
        fmi3GetAdjointDerivative(_, _, _, _, _, _, _, _, _) => fmi3GetAdjointDerivativeTYPE,
        fmi3EnterConfigurationMode(_) => fmi3EnterConfigurationModeTYPE,
        fmi3ExitConfigurationMode(_) => fmi3ExitConfigurationModeTYPE,
        fmi3GetIntervalDecimal(_, _, _, _, _) => fmi3GetIntervalDecimalTYPE,
        fmi3GetIntervalFraction(_, _, _, _, _, _) => fmi3GetIntervalFractionTYPE,
        fmi3GetShiftDecimal(_, _, _, _) => fmi3GetShiftDecimalTYPE,
        fmi3GetShiftFraction(_, _, _, _, _) => fmi3GetShiftFractionTYPE,
        fmi3SetIntervalDecimal(_, _, _, _) => fmi3SetIntervalDecimalTYPE,
        fmi3SetIntervalFraction(_, _, _, _, _) => fmi3SetIntervalFractionTYPE,
        fmi3SetShiftDecimal(_, _, _, _) => fmi3SetShiftDecimalTYPE,
        fmi3SetShiftFraction(_, _, _, _, _) => fmi3SetShiftFractionTYPE,
        fmi3EvaluateDiscreteStates(_) => fmi3EvaluateDiscreteStatesTYPE,
        fmi3UpdateDiscreteStates(_, _, _, _, _, _, _) => fmi3UpdateDiscreteStatesTYPE,
        fmi3EnterContinuousTimeMode(_) => fmi3EnterContinuousTimeModeTYPE,
        fmi3CompletedIntegratorStep(_, _, _, _) => fmi3CompletedIntegratorStepTYPE,
        fmi3SetTime(_, _) => fmi3SetTimeTYPE,
        fmi3SetContinuousStates(_, _, _) => fmi3SetContinuousStatesTYPE,
        fmi3GetContinuousStateDerivatives(_, _, _) => fmi3GetContinuousStateDerivativesTYPE,
        fmi3GetEventIndicators(_, _, _) => fmi3GetEventIndicatorsTYPE,
        fmi3GetContinuousStates(_, _, _) => fmi3GetContinuousStatesTYPE,
        fmi3GetNominalsOfContinuousStates(_, _, _) => fmi3GetNominalsOfContinuousStatesTYPE,
        fmi3GetNumberOfEventIndicators(_, _) => fmi3GetNumberOfEventIndicatorsTYPE,
        fmi3GetNumberOfContinuousStates(_, _) => fmi3GetNumberOfContinuousStatesTYPE,
        fmi3EnterStepMode(_) => fmi3EnterStepModeTYPE,
        fmi3GetOutputDerivatives(_, _, _, _, _, _) => fmi3GetOutputDerivativesTYPE,
        fmi3DoStep(_, _, _, _, _, _, _, _) => fmi3DoStepTYPE,
        fmi3ActivateModelPartition(_, _, _) => fmi3ActivateModelPartitionTYPE,
    };
    assert_eq!(names.len(), 75, "fmi3FunctionTypes.h declares 75 functions");
    assert!(all_unique(&names));
}

#[test]
fn the_fmi2_structs_have_the_header_s_layout() {
    same_layout!(fmi2CallbackFunctions, h2::fmi2CallbackFunctions;
        logger, allocateMemory, freeMemory, stepFinished, componentEnvironment);
    same_layout!(fmi2EventInfo, h2::fmi2EventInfo;
        newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime);
}
