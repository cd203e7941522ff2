//! FMI 3.0's shared vocabulary, defined once for both sides of the C boundary, as
//! `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h` define it.
//!
//! `fmi3Boolean` is C's `bool`; it is declared here as `u8` (the same size and passing
//! convention) so that a foreign byte other than 0 or 1 is a value to reject, not
//! undefined behaviour in Rust.

use std::os::raw::{c_char, c_int, c_void};

pub type Fmi3Instance = *mut c_void;
pub type Fmi3InstanceEnvironment = *mut c_void;
pub type Fmi3FmuState = *mut c_void;
pub type Fmi3ValueReference = u32;
pub type Fmi3Float32 = f32;
pub type Fmi3Float64 = f64;
pub type Fmi3Int8 = i8;
pub type Fmi3UInt8 = u8;
pub type Fmi3Int16 = i16;
pub type Fmi3UInt16 = u16;
pub type Fmi3Int32 = i32;
pub type Fmi3UInt32 = u32;
pub type Fmi3Int64 = i64;
pub type Fmi3UInt64 = u64;
pub type Fmi3Boolean = u8;
pub type Fmi3Char = c_char;
pub type Fmi3String = *const c_char;
pub type Fmi3Byte = u8;
pub type Fmi3Binary = *const u8;
pub type Fmi3Clock = u8;

pub const FMI3_TRUE: Fmi3Boolean = 1;
pub const FMI3_FALSE: Fmi3Boolean = 0;

pub const VERSION: &std::ffi::CStr = c"3.0";

/// `fmi3Status`. The values are FMI 2.0's, without fmi2Pending.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Fmi3Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

impl Fmi3Status {
    /// A status code as a foreign FMU returned it; None outside the enumeration.
    pub fn from_code(code: c_int) -> Option<Fmi3Status> {
        Some(match code {
            0 => Fmi3Status::Ok,
            1 => Fmi3Status::Warning,
            2 => Fmi3Status::Discard,
            3 => Fmi3Status::Error,
            4 => Fmi3Status::Fatal,
            _ => return None,
        })
    }

    pub fn label(self) -> &'static str {
        match self {
            Fmi3Status::Ok => "fmi3OK",
            Fmi3Status::Warning => "fmi3Warning",
            Fmi3Status::Discard => "fmi3Discard",
            Fmi3Status::Error => "fmi3Error",
            Fmi3Status::Fatal => "fmi3Fatal",
        }
    }

    /// The label of any code, naming one outside the enumeration as such.
    pub fn describe(code: c_int) -> String {
        Fmi3Status::from_code(code).map_or_else(|| format!("invalid status {code}"), |s| s.label().to_string())
    }
}

/// `fmi3DependencyKind`, kept as an int for the same reason as the status codes.
pub type Fmi3DependencyKind = c_int;
pub const FMI3_INDEPENDENT: Fmi3DependencyKind = 0;
pub const FMI3_CONSTANT: Fmi3DependencyKind = 1;
pub const FMI3_FIXED: Fmi3DependencyKind = 2;
pub const FMI3_TUNABLE: Fmi3DependencyKind = 3;
pub const FMI3_DISCRETE: Fmi3DependencyKind = 4;
pub const FMI3_DEPENDENT: Fmi3DependencyKind = 5;

/// `fmi3IntervalQualifier`.
pub type Fmi3IntervalQualifier = c_int;

/// The status arrives as the enum's int: a foreign FMU may pass any value.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment, c_int, Fmi3String, Fmi3String);
pub type Fmi3ClockUpdateCallback = unsafe extern "C" fn(Fmi3InstanceEnvironment);
#[allow(clippy::type_complexity)]
pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    Fmi3InstanceEnvironment,
    Fmi3Float64,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    Fmi3Boolean,
    *mut Fmi3Boolean,
    *mut Fmi3Float64,
);
pub type Fmi3LockPreemptionCallback = unsafe extern "C" fn();
pub type Fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

/// Every function an FMI 3.0 binary exports (`fmi3Functions.h`), whatever it offers.
pub const FUNCTION_NAMES: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];
