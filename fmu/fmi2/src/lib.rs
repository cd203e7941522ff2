//! FMI 2.0's shared vocabulary, defined once for both sides of the C boundary: the
//! export layer (an FMU answering calls) and the importer (a master making them).
//!
//! - the C types of `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h`, exactly as the
//!   headers define them (fmi2Boolean is an `int`, not a Rust `bool`);
//! - [`Fmi2Status`], with [`Fmi2Status::from_code`] for codes from a foreign FMU, which
//!   may return any int;
//! - the modelDescription enumerations [`Causality`], [`Variability`], [`Initial`] and
//!   the variable [`Type`], each with its XML spelling;
//! - the calling-sequence [`State`]s of the Co-Simulation and Model Exchange state
//!   machines (FMI 2.0 §4.2.4, §3.2.3).

use serde::{Deserialize, Serialize};
use std::os::raw::{c_char, c_int, c_uint, c_void};

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

pub const TYPES_PLATFORM: &std::ffi::CStr = c"default";
pub const VERSION: &std::ffi::CStr = c"2.0";

#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Fmi2Status {
    /// A status code as a foreign FMU returned it; None outside the enumeration.
    pub fn from_code(code: c_int) -> Option<Fmi2Status> {
        Some(match code {
            0 => Fmi2Status::Ok,
            1 => Fmi2Status::Warning,
            2 => Fmi2Status::Discard,
            3 => Fmi2Status::Error,
            4 => Fmi2Status::Fatal,
            5 => Fmi2Status::Pending,
            _ => return None,
        })
    }

    pub fn label(self) -> &'static str {
        match self {
            Fmi2Status::Ok => "fmi2OK",
            Fmi2Status::Warning => "fmi2Warning",
            Fmi2Status::Discard => "fmi2Discard",
            Fmi2Status::Error => "fmi2Error",
            Fmi2Status::Fatal => "fmi2Fatal",
            Fmi2Status::Pending => "fmi2Pending",
        }
    }

    /// The label of any code, naming one outside the enumeration as such.
    pub fn describe(code: c_int) -> String {
        Fmi2Status::from_code(code).map_or_else(|| format!("invalid status {code}"), |s| s.label().to_string())
    }
}

/// `fmi2Type`, passed to fmi2Instantiate as a plain C int; kept as an int so an
/// out-of-range value from a host cannot create an invalid Rust enum.
pub type Fmi2Type = c_int;
pub const FMI2_MODEL_EXCHANGE: Fmi2Type = 0;
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind`, likewise an int.
pub type Fmi2StatusKind = c_int;
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// The logger is variadic in C; Rust can call (not define) such a function. The
/// status arrives as the enum's int.
pub type Fmi2CallbackLogger =
    unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(usize, usize) -> *mut c_void;
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(*mut c_void);
pub type Fmi2StepFinished = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status);

/// `fmi2EventInfo`, filled by fmi2NewDiscreteStates (Model Exchange).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fmi2EventInfo {
    pub new_discrete_states_needed: Fmi2Boolean,
    pub terminate_simulation: Fmi2Boolean,
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    pub values_of_continuous_states_changed: Fmi2Boolean,
    pub next_event_time_defined: Fmi2Boolean,
    pub next_event_time: Fmi2Real,
}

#[repr(C)]
#[derive(Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    pub step_finished: Option<Fmi2StepFinished>,
    pub component_environment: Fmi2ComponentEnvironment,
}

/// Spells an enumeration as modelDescription.xml does, and reads it back.
macro_rules! xml_enum {
    ($(#[$doc:meta])* $name:ident { $($variant:ident = $xml:literal),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name { $($variant),+ }

        impl $name {
            pub fn xml(self) -> &'static str {
                match self { $($name::$variant => $xml),+ }
            }

            pub fn from_xml(text: &str) -> Option<$name> {
                match text { $($xml => Some($name::$variant),)+ _ => None }
            }
        }
    };
}

xml_enum!(
    /// ScalarVariable `causality` (FMI 2.0 §2.2.7; FMI 3.0 §2.4.7 adds structuralParameter).
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
        // FMI 3.0 only (§2.4.7): a parameter that may change the variables' structure
        // (an array's size); the importer refuses it in an FMI 2.0 description.
        StructuralParameter = "structuralParameter",
    }
);

xml_enum!(
    /// ScalarVariable `variability` (FMI 2.0 §2.2.7).
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
);

xml_enum!(
    /// ScalarVariable `initial` (FMI 2.0 §2.2.7).
    Initial { Exact = "exact", Approx = "approx", Calculated = "calculated" }
);

xml_enum!(
    /// The type element of a ScalarVariable.
    Type { Real = "Real", Integer = "Integer", Boolean = "Boolean", String = "String", Enumeration = "Enumeration" }
);

impl Type {
    pub fn name(self) -> &'static str {
        self.xml()
    }
}

/// The calling-sequence states of the FMI 2.0 Co-Simulation (§4.2.4) and Model
/// Exchange (§3.2.3) state machines, as bits so the standard's table of allowed states per function is a mask.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
    // Model Exchange (§3.2.3); last, so serialized states of the variants above keep
    // their encoding.
    EventMode = 1 << 9,
    ContinuousTimeMode = 1 << 10,
}

impl State {
    pub fn bit(self) -> u32 {
        self as u32
    }

    /// The state's name in the standard's state diagram.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::StepComplete => "Step Complete",
            State::StepInProgress => "Step In Progress",
            State::StepFailed => "Step Failed",
            State::StepCanceled => "Step Canceled",
            State::Terminated => "Terminated",
            State::Error => "Error",
            State::Fatal => "Fatal",
            State::EventMode => "Event Mode",
            State::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }
}
