//! An FMU's shared library, opened with dlopen, with every FMI 2.0 function of the
//! common and Co-Simulation interfaces bound, and those of Model Exchange where the
//! library exports them all. Statuses arrive as C ints (a foreign
//! FMU may return any value) and are converted by [`Status::from_code`]; the types are
//! the vocabulary crate's (`fmi2`), under the shorter names an importer reads.

use crate::{Error, Result};
use libloading::os::unix::{Library, RTLD_LOCAL, RTLD_NOW};
use std::ffi::{c_void, CString};
use std::os::raw::{c_char, c_int};
use std::path::Path;

pub use fmi2::{
    Fmi2Boolean as Boolean, Fmi2CallbackFunctions as CallbackFunctions, Fmi2Component as Component,
    Fmi2ComponentEnvironment as Environment, Fmi2FmuState as FmuState, Fmi2Status as Status, Fmi2String as FmiString,
    Fmi2ValueReference as ValueReference,
};

type Vr = *const ValueReference;

/// The functions of both interfaces, named as in the standard.
#[allow(non_snake_case)]
pub struct Functions {
    pub fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char,
    pub fmi2GetVersion: unsafe extern "C" fn() -> *const c_char,
    pub fmi2SetDebugLogging: unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> c_int,
    pub fmi2Instantiate: unsafe extern "C" fn(
        FmiString,
        c_int,
        FmiString,
        FmiString,
        *const CallbackFunctions,
        Boolean,
        Boolean,
    ) -> Component,
    pub fmi2FreeInstance: unsafe extern "C" fn(Component),
    pub fmi2SetupExperiment: unsafe extern "C" fn(Component, Boolean, f64, f64, Boolean, f64) -> c_int,
    pub fmi2EnterInitializationMode: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2ExitInitializationMode: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2Terminate: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2Reset: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2GetReal: unsafe extern "C" fn(Component, Vr, usize, *mut f64) -> c_int,
    pub fmi2GetInteger: unsafe extern "C" fn(Component, Vr, usize, *mut c_int) -> c_int,
    pub fmi2GetBoolean: unsafe extern "C" fn(Component, Vr, usize, *mut Boolean) -> c_int,
    pub fmi2GetString: unsafe extern "C" fn(Component, Vr, usize, *mut FmiString) -> c_int,
    pub fmi2SetReal: unsafe extern "C" fn(Component, Vr, usize, *const f64) -> c_int,
    pub fmi2SetInteger: unsafe extern "C" fn(Component, Vr, usize, *const c_int) -> c_int,
    pub fmi2SetBoolean: unsafe extern "C" fn(Component, Vr, usize, *const Boolean) -> c_int,
    pub fmi2SetString: unsafe extern "C" fn(Component, Vr, usize, *const FmiString) -> c_int,
    pub fmi2GetFMUstate: unsafe extern "C" fn(Component, *mut FmuState) -> c_int,
    pub fmi2SetFMUstate: unsafe extern "C" fn(Component, FmuState) -> c_int,
    pub fmi2FreeFMUstate: unsafe extern "C" fn(Component, *mut FmuState) -> c_int,
    pub fmi2SerializedFMUstateSize: unsafe extern "C" fn(Component, FmuState, *mut usize) -> c_int,
    pub fmi2SerializeFMUstate: unsafe extern "C" fn(Component, FmuState, *mut c_char, usize) -> c_int,
    pub fmi2DeSerializeFMUstate: unsafe extern "C" fn(Component, *const c_char, usize, *mut FmuState) -> c_int,
    pub fmi2GetDirectionalDerivative:
        unsafe extern "C" fn(Component, Vr, usize, Vr, usize, *const f64, *mut f64) -> c_int,
}

/// The Co-Simulation functions, named as in the standard.
#[allow(non_snake_case)]
pub struct CoSimulationFunctions {
    pub fmi2SetRealInputDerivatives: unsafe extern "C" fn(Component, Vr, usize, *const c_int, *const f64) -> c_int,
    pub fmi2GetRealOutputDerivatives: unsafe extern "C" fn(Component, Vr, usize, *const c_int, *mut f64) -> c_int,
    pub fmi2DoStep: unsafe extern "C" fn(Component, f64, f64, Boolean) -> c_int,
    pub fmi2CancelStep: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2GetStatus: unsafe extern "C" fn(Component, c_int, *mut c_int) -> c_int,
    pub fmi2GetRealStatus: unsafe extern "C" fn(Component, c_int, *mut f64) -> c_int,
    pub fmi2GetIntegerStatus: unsafe extern "C" fn(Component, c_int, *mut c_int) -> c_int,
    pub fmi2GetBooleanStatus: unsafe extern "C" fn(Component, c_int, *mut Boolean) -> c_int,
    pub fmi2GetStringStatus: unsafe extern "C" fn(Component, c_int, *mut FmiString) -> c_int,
}

/// The Model Exchange functions, named as in the standard.
#[allow(non_snake_case)]
pub struct ModelExchangeFunctions {
    pub fmi2EnterEventMode: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2NewDiscreteStates: unsafe extern "C" fn(Component, *mut fmi2::Fmi2EventInfo) -> c_int,
    pub fmi2EnterContinuousTimeMode: unsafe extern "C" fn(Component) -> c_int,
    pub fmi2CompletedIntegratorStep: unsafe extern "C" fn(Component, Boolean, *mut Boolean, *mut Boolean) -> c_int,
    pub fmi2SetTime: unsafe extern "C" fn(Component, f64) -> c_int,
    pub fmi2SetContinuousStates: unsafe extern "C" fn(Component, *const f64, usize) -> c_int,
    pub fmi2GetDerivatives: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
    pub fmi2GetEventIndicators: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
    pub fmi2GetContinuousStates: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
    pub fmi2GetNominalsOfContinuousStates: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
}

/// The functions of both interfaces (FMI 2.0 §2.1), for reports of what is missing.
pub const COMMON_FUNCTION_NAMES: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
];

/// The Co-Simulation functions (§4.2).
pub const CO_SIMULATION_FUNCTION_NAMES: &[&str] = &[
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// The Model Exchange functions (§3.2).
pub const MODEL_EXCHANGE_FUNCTION_NAMES: &[&str] = &[
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

/// An open library with its functions bound; closed when dropped. It reads as its
/// common functions (`binary.fmi2GetReal`); each interface's come from
/// [`Binary::co_simulation`] and [`Binary::model_exchange`].
pub struct Binary {
    functions: Functions,
    /// Each interface's functions, or why they are not bound (the first one missing).
    co_simulation: Result<CoSimulationFunctions>,
    model_exchange: Result<ModelExchangeFunctions>,
    pub path: std::path::PathBuf,
    // Last, and held for its Drop: the functions point into it.
    _library: Library,
}

// The library handle and function pointers are plain addresses; FMI instances carry
// their own thread-safety rules.
// SAFETY: a library handle and function pointers are plain addresses, usable from any thread; FMI instances carry their own rules.
unsafe impl Send for Binary {}
// SAFETY: the Binary is never changed after loading; calling its functions is unsafe and the callers keep the FMI rules.
unsafe impl Sync for Binary {}

/// Binds every field of a struct of functions by its name.
macro_rules! bind {
    ($functions:ident, $library:expr, $path:expr, $($name:ident),+ $(,)?) => {
        $functions {
            // SAFETY: each field's type is the C signature the standard gives the
            // function of that name (fmi2FunctionTypes.h), and the pointers are only
            // used while the library lives (the Binary holds both).
            $($name: unsafe { function($library, $path, stringify!($name))? },)+
        }
    };
}

/// The function `name` of `library`, as an `F`.
///
/// # Safety
/// `F` must be the function pointer type of the symbol's C signature.
pub(crate) unsafe fn function<F: Copy>(library: &Library, path: &Path, name: &str) -> Result<F> {
    let c_name = CString::new(name).map_err(|_| Error::new(format!("{name}: a symbol name holds NUL")))?;
    // SAFETY: the caller vouches for F; the symbol is copied out as a plain pointer.
    unsafe { library.get::<F>(c_name.as_bytes_with_nul()) }
        .map(|symbol| *symbol)
        .map_err(|_| Error::new(format!("{}: does not export {name}", path.display())))
}

/// dlopen with RTLD_LOCAL, so two FMUs' identically named symbols do not clash, and
/// RTLD_NOW, so a missing dependency fails here rather than mid-run.
pub(crate) fn open(path: &Path) -> Result<Library> {
    // Traced as a call: loading runs the library's constructors, which may hang.
    crate::trace::calling("dlopen", format_args!("{}", path.display()));
    // SAFETY: loading runs the library's constructors: FMU code, which the master
    // trusts as much as every FMI call it makes (cosim check loads it only in a child).
    unsafe { Library::open(Some(path), RTLD_NOW | RTLD_LOCAL) }
        .map_err(|e| Error::new(format!("{}: cannot be loaded: {e}", path.display())))
}

impl Binary {
    pub fn load(path: &Path) -> Result<Binary> {
        let library = open(path)?;
        let functions = Self::bind(&library, path)?;
        let co_simulation = Self::bind_co_simulation(&library, path);
        let model_exchange = Self::bind_model_exchange(&library, path);
        if let (Err(e), Err(_)) = (&co_simulation, &model_exchange) {
            return Err(e.clone());
        }
        Ok(Binary { functions, co_simulation, model_exchange, path: path.to_path_buf(), _library: library })
    }

    /// The bound functions (calling one is unsafe: the caller vouches for its arguments).
    pub fn functions(&self) -> &Functions {
        &self.functions
    }

    /// The Co-Simulation functions, or which one the library lacks.
    pub fn co_simulation(&self) -> Result<&CoSimulationFunctions> {
        self.co_simulation.as_ref().map_err(Error::clone)
    }

    /// The Model Exchange functions, or which one the library lacks.
    pub fn model_exchange(&self) -> Result<&ModelExchangeFunctions> {
        self.model_exchange.as_ref().map_err(Error::clone)
    }

    fn bind_co_simulation(library: &Library, path: &Path) -> Result<CoSimulationFunctions> {
        Ok(bind!(
            CoSimulationFunctions,
            library,
            path,
            fmi2SetRealInputDerivatives,
            fmi2GetRealOutputDerivatives,
            fmi2DoStep,
            fmi2CancelStep,
            fmi2GetStatus,
            fmi2GetRealStatus,
            fmi2GetIntegerStatus,
            fmi2GetBooleanStatus,
            fmi2GetStringStatus,
        ))
    }

    fn bind_model_exchange(library: &Library, path: &Path) -> Result<ModelExchangeFunctions> {
        Ok(bind!(
            ModelExchangeFunctions,
            library,
            path,
            fmi2EnterEventMode,
            fmi2NewDiscreteStates,
            fmi2EnterContinuousTimeMode,
            fmi2CompletedIntegratorStep,
            fmi2SetTime,
            fmi2SetContinuousStates,
            fmi2GetDerivatives,
            fmi2GetEventIndicators,
            fmi2GetContinuousStates,
            fmi2GetNominalsOfContinuousStates,
        ))
    }

    fn bind(library: &Library, path: &Path) -> Result<Functions> {
        Ok(bind!(
            Functions,
            library,
            path,
            fmi2GetTypesPlatform,
            fmi2GetVersion,
            fmi2SetDebugLogging,
            fmi2Instantiate,
            fmi2FreeInstance,
            fmi2SetupExperiment,
            fmi2EnterInitializationMode,
            fmi2ExitInitializationMode,
            fmi2Terminate,
            fmi2Reset,
            fmi2GetReal,
            fmi2GetInteger,
            fmi2GetBoolean,
            fmi2GetString,
            fmi2SetReal,
            fmi2SetInteger,
            fmi2SetBoolean,
            fmi2SetString,
            fmi2GetFMUstate,
            fmi2SetFMUstate,
            fmi2FreeFMUstate,
            fmi2SerializedFMUstateSize,
            fmi2SerializeFMUstate,
            fmi2DeSerializeFMUstate,
            fmi2GetDirectionalDerivative,
        ))
    }

    /// A call outside any instance's checks (the platform queries, or a probe of what
    /// an FMU refuses): traced like every other call, its result returned as is.
    pub fn call<R>(&self, function: &'static str, f: impl FnOnce(&Binary) -> R) -> R {
        crate::trace::calling(function, format_args!(""));
        f(self)
    }

    /// Which of the named functions a library lacks (for reports).
    pub fn missing_functions(path: &Path, names: &[&'static str]) -> Result<Vec<&'static str>> {
        let library = open(path)?;
        // SAFETY: only the symbols' presence is asked; nothing is called.
        let present = |name: &&str| unsafe { function::<*mut c_void>(&library, path, name) }.is_ok();
        Ok(names.iter().copied().filter(|n| !present(n)).collect())
    }
}

impl std::ops::Deref for Binary {
    type Target = Functions;
    fn deref(&self) -> &Functions {
        &self.functions
    }
}
