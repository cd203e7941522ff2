//! An FMI 3.0 FMU's shared library, opened with dlopen, with the fmi3 functions an
//! importer calls bound by name. Each is optional: the standard wants all 75 exported,
//! but an FMU that lacks some still runs as long as those are never called (the
//! missing ones are listed, for a warning and for `cosim check`, which fails it).

use crate::binary::{function, open};
use crate::Result;
use fmi3::*;
use libloading::os::unix::Library;
use std::os::raw::{c_char, c_int};
use std::path::Path;

type Instance = Fmi3Instance;
type Vr = *const Fmi3ValueReference;
type Status = c_int;

/// FMI 3.0's `fmi3Boolean`, a C `bool` (one byte), kept apart from UInt8's byte so the
/// typed calls cannot mix them up.
#[repr(transparent)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Bool3(pub u8);

/// The functions an importer calls, named as in the standard; None if not exported.
#[allow(non_snake_case)]
pub struct Functions3 {
    pub fmi3GetVersion: Option<unsafe extern "C" fn() -> *const c_char>,
    pub fmi3SetDebugLogging: Option<unsafe extern "C" fn(Instance, Fmi3Boolean, usize, *const Fmi3String) -> Status>,
    pub fmi3InstantiateModelExchange: Option<
        unsafe extern "C" fn(
            Fmi3String,
            Fmi3String,
            Fmi3String,
            Fmi3Boolean,
            Fmi3Boolean,
            Fmi3InstanceEnvironment,
            Option<Fmi3LogMessageCallback>,
        ) -> Instance,
    >,
    #[allow(clippy::type_complexity)]
    pub fmi3InstantiateCoSimulation: Option<
        unsafe extern "C" fn(
            Fmi3String,
            Fmi3String,
            Fmi3String,
            Fmi3Boolean,
            Fmi3Boolean,
            Fmi3Boolean,
            Fmi3Boolean,
            Vr,
            usize,
            Fmi3InstanceEnvironment,
            Option<Fmi3LogMessageCallback>,
            Option<Fmi3IntermediateUpdateCallback>,
        ) -> Instance,
    >,
    pub fmi3FreeInstance: Option<unsafe extern "C" fn(Instance)>,
    pub fmi3EnterInitializationMode:
        Option<unsafe extern "C" fn(Instance, Fmi3Boolean, f64, f64, Fmi3Boolean, f64) -> Status>,
    pub fmi3ExitInitializationMode: Option<unsafe extern "C" fn(Instance) -> Status>,
    pub fmi3EnterEventMode: Option<unsafe extern "C" fn(Instance) -> Status>,
    pub fmi3EnterStepMode: Option<unsafe extern "C" fn(Instance) -> Status>,
    pub fmi3Terminate: Option<unsafe extern "C" fn(Instance) -> Status>,
    pub fmi3Reset: Option<unsafe extern "C" fn(Instance) -> Status>,
    pub fmi3GetFloat32: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut f32, usize) -> Status>,
    pub fmi3GetFloat64: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut f64, usize) -> Status>,
    pub fmi3GetInt8: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut i8, usize) -> Status>,
    pub fmi3GetUInt8: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut u8, usize) -> Status>,
    pub fmi3GetInt16: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut i16, usize) -> Status>,
    pub fmi3GetUInt16: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut u16, usize) -> Status>,
    pub fmi3GetUInt32: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut u32, usize) -> Status>,
    pub fmi3GetUInt64: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut u64, usize) -> Status>,
    pub fmi3GetBinary: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut usize, *mut Fmi3Binary, usize) -> Status>,
    pub fmi3GetInt32: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut i32, usize) -> Status>,
    pub fmi3GetInt64: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut i64, usize) -> Status>,
    pub fmi3GetBoolean: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut Bool3, usize) -> Status>,
    pub fmi3GetString: Option<unsafe extern "C" fn(Instance, Vr, usize, *mut Fmi3String, usize) -> Status>,
    pub fmi3SetFloat32: Option<unsafe extern "C" fn(Instance, Vr, usize, *const f32, usize) -> Status>,
    pub fmi3SetFloat64: Option<unsafe extern "C" fn(Instance, Vr, usize, *const f64, usize) -> Status>,
    pub fmi3SetInt8: Option<unsafe extern "C" fn(Instance, Vr, usize, *const i8, usize) -> Status>,
    pub fmi3SetUInt8: Option<unsafe extern "C" fn(Instance, Vr, usize, *const u8, usize) -> Status>,
    pub fmi3SetInt16: Option<unsafe extern "C" fn(Instance, Vr, usize, *const i16, usize) -> Status>,
    pub fmi3SetUInt16: Option<unsafe extern "C" fn(Instance, Vr, usize, *const u16, usize) -> Status>,
    pub fmi3SetUInt32: Option<unsafe extern "C" fn(Instance, Vr, usize, *const u32, usize) -> Status>,
    pub fmi3SetUInt64: Option<unsafe extern "C" fn(Instance, Vr, usize, *const u64, usize) -> Status>,
    pub fmi3SetBinary:
        Option<unsafe extern "C" fn(Instance, Vr, usize, *const usize, *const Fmi3Binary, usize) -> Status>,
    pub fmi3SetInt32: Option<unsafe extern "C" fn(Instance, Vr, usize, *const i32, usize) -> Status>,
    pub fmi3SetInt64: Option<unsafe extern "C" fn(Instance, Vr, usize, *const i64, usize) -> Status>,
    pub fmi3SetBoolean: Option<unsafe extern "C" fn(Instance, Vr, usize, *const Bool3, usize) -> Status>,
    pub fmi3SetString: Option<unsafe extern "C" fn(Instance, Vr, usize, *const Fmi3String, usize) -> Status>,
    pub fmi3GetFMUState: Option<unsafe extern "C" fn(Instance, *mut Fmi3FmuState) -> Status>,
    pub fmi3SetFMUState: Option<unsafe extern "C" fn(Instance, Fmi3FmuState) -> Status>,
    pub fmi3FreeFMUState: Option<unsafe extern "C" fn(Instance, *mut Fmi3FmuState) -> Status>,
    pub fmi3SerializedFMUStateSize: Option<unsafe extern "C" fn(Instance, Fmi3FmuState, *mut usize) -> Status>,
    pub fmi3SerializeFMUState: Option<unsafe extern "C" fn(Instance, Fmi3FmuState, *mut u8, usize) -> Status>,
    pub fmi3DeserializeFMUState: Option<unsafe extern "C" fn(Instance, *const u8, usize, *mut Fmi3FmuState) -> Status>,
    #[allow(clippy::type_complexity)]
    pub fmi3UpdateDiscreteStates: Option<
        unsafe extern "C" fn(
            Instance,
            *mut Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut f64,
        ) -> Status,
    >,
    pub fmi3EnterContinuousTimeMode: Option<unsafe extern "C" fn(Instance) -> Status>,
    pub fmi3CompletedIntegratorStep:
        Option<unsafe extern "C" fn(Instance, Fmi3Boolean, *mut Fmi3Boolean, *mut Fmi3Boolean) -> Status>,
    pub fmi3SetTime: Option<unsafe extern "C" fn(Instance, f64) -> Status>,
    pub fmi3SetContinuousStates: Option<unsafe extern "C" fn(Instance, *const f64, usize) -> Status>,
    pub fmi3GetContinuousStateDerivatives: Option<unsafe extern "C" fn(Instance, *mut f64, usize) -> Status>,
    pub fmi3GetEventIndicators: Option<unsafe extern "C" fn(Instance, *mut f64, usize) -> Status>,
    pub fmi3GetContinuousStates: Option<unsafe extern "C" fn(Instance, *mut f64, usize) -> Status>,
    pub fmi3GetNominalsOfContinuousStates: Option<unsafe extern "C" fn(Instance, *mut f64, usize) -> Status>,
    pub fmi3GetNumberOfContinuousStates: Option<unsafe extern "C" fn(Instance, *mut usize) -> Status>,
    pub fmi3GetNumberOfEventIndicators: Option<unsafe extern "C" fn(Instance, *mut usize) -> Status>,
    pub fmi3GetOutputDerivatives:
        Option<unsafe extern "C" fn(Instance, Vr, usize, *const i32, *mut f64, usize) -> Status>,
    #[allow(clippy::type_complexity)]
    pub fmi3DoStep: Option<
        unsafe extern "C" fn(
            Instance,
            f64,
            f64,
            Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut Fmi3Boolean,
            *mut f64,
        ) -> Status,
    >,
}

/// An FMI 3.0 library with its functions bound.
pub struct Binary3 {
    functions: Functions3,
    /// Which of the standard's 75 functions the library does not export.
    pub missing: Vec<&'static str>,
    pub path: std::path::PathBuf,
    // Last, and held for its Drop: the functions point into it.
    _library: Library,
}

// SAFETY: a library handle and function pointers are plain addresses, usable from any thread; FMI instances carry their own rules.
unsafe impl Send for Binary3 {}
// SAFETY: the Binary3 is never changed after loading; calling its functions is unsafe and the callers keep the FMI rules.
unsafe impl Sync for Binary3 {}

/// Binds every field by its name, None where the library lacks it.
macro_rules! bind_optional {
    ($library:expr, $path:expr, $($name:ident),+ $(,)?) => {
        Functions3 {
            // SAFETY: each field's type is the C signature fmi3FunctionTypes.h gives the
            // function of that name, and the pointers are only used while the library
            // lives (the Binary3 holds both).
            $($name: unsafe { function($library, $path, stringify!($name)) }.ok(),)+
        }
    };
}

impl Binary3 {
    pub fn load(path: &Path) -> Result<Binary3> {
        let library = open(path)?;
        let functions = bind_optional!(
            &library,
            path,
            fmi3GetVersion,
            fmi3SetDebugLogging,
            fmi3InstantiateModelExchange,
            fmi3InstantiateCoSimulation,
            fmi3FreeInstance,
            fmi3EnterInitializationMode,
            fmi3ExitInitializationMode,
            fmi3EnterEventMode,
            fmi3EnterStepMode,
            fmi3Terminate,
            fmi3Reset,
            fmi3GetFloat32,
            fmi3GetFloat64,
            fmi3GetInt8,
            fmi3GetUInt8,
            fmi3GetInt16,
            fmi3GetUInt16,
            fmi3GetUInt32,
            fmi3GetUInt64,
            fmi3GetBinary,
            fmi3GetInt32,
            fmi3GetInt64,
            fmi3GetBoolean,
            fmi3GetString,
            fmi3SetFloat32,
            fmi3SetFloat64,
            fmi3SetInt8,
            fmi3SetUInt8,
            fmi3SetInt16,
            fmi3SetUInt16,
            fmi3SetUInt32,
            fmi3SetUInt64,
            fmi3SetBinary,
            fmi3SetInt32,
            fmi3SetInt64,
            fmi3SetBoolean,
            fmi3SetString,
            fmi3GetFMUState,
            fmi3SetFMUState,
            fmi3FreeFMUState,
            fmi3SerializedFMUStateSize,
            fmi3SerializeFMUState,
            fmi3DeserializeFMUState,
            fmi3UpdateDiscreteStates,
            fmi3EnterContinuousTimeMode,
            fmi3CompletedIntegratorStep,
            fmi3SetTime,
            fmi3SetContinuousStates,
            fmi3GetContinuousStateDerivatives,
            fmi3GetEventIndicators,
            fmi3GetContinuousStates,
            fmi3GetNominalsOfContinuousStates,
            fmi3GetNumberOfContinuousStates,
            fmi3GetNumberOfEventIndicators,
            fmi3GetOutputDerivatives,
            fmi3DoStep,
        );
        let missing = crate::binary::Binary::missing_functions(path, &FUNCTION_NAMES)?;
        Ok(Binary3 { functions, missing, path: path.to_path_buf(), _library: library })
    }

    /// The bound functions (calling one is unsafe: the caller vouches for its arguments).
    pub fn functions(&self) -> &Functions3 {
        &self.functions
    }

    /// A call outside any instance's checks (fmi3GetVersion, or a probe of what an FMU
    /// refuses): traced like every other call, its result returned as is.
    pub fn call<R>(&self, function: &'static str, f: impl FnOnce(&Binary3) -> R) -> R {
        crate::trace::calling(function, format_args!(""));
        f(self)
    }
}
