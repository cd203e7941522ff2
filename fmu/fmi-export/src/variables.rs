//! The one variable table per model: value references, start values, limits, units,
//! getter/setter dispatch and the generated modelDescription.xml all come from it.

pub use fmi2::{Causality, Variability};

/// How a variable reads and writes its value in the model, with its declared start and
/// range. A missing setter means the variable cannot be set (outputs).
pub enum Kind<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
        unit: Option<&'static str>,
        /// The magnitude a solver scales the variable's error by (a state's absolute
        /// tolerance is relative to it).
        nominal: Option<f64>,
        /// For a state derivative: the name of the state it is the derivative of.
        derivative: Option<&'static str>,
    },
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
        start: Option<bool>,
    },
    String {
        get: fn(&M) -> &str,
        set: Option<fn(&mut M, &str)>,
        start: Option<&'static str>,
    },
}

/// What an unknown depends on (ModelStructure `dependencies`): inputs and continuous
/// states while stepping or integrating, inputs and parameters at initialization.
#[derive(Clone, Copy, Debug)]
pub enum Dependencies {
    /// On none of them (the state only): `dependencies=""`.
    None,
    /// On these variables (by name).
    On(&'static [&'static str]),
}

pub struct Variable<M> {
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub kind: Kind<M>,
    /// Only meaningful for outputs and state derivatives: the inputs and continuous
    /// states it depends on directly while stepping or integrating
    /// (ModelStructure/Outputs and /Derivatives).
    pub dependencies: Dependencies,
    /// Only meaningful for initial unknowns (outputs, calculated parameters, states
    /// and derivatives computed at initialization): the knowns (inputs and
    /// parameters) its value at the end of initialization depends on
    /// (ModelStructure/InitialUnknowns).
    pub initial_dependencies: Dependencies,
}

impl<M> Variable<M> {
    pub fn type_name(&self) -> &'static str {
        match self.kind {
            Kind::Real { .. } => "Real",
            Kind::Integer { .. } => "Integer",
            Kind::Boolean { .. } => "Boolean",
            Kind::String { .. } => "String",
        }
    }

    /// The state this variable is the derivative of, for a state derivative.
    pub fn derivative_of(&self) -> Option<&'static str> {
        match self.kind {
            Kind::Real { derivative, .. } => derivative,
            _ => None,
        }
    }

    pub fn has_start(&self) -> bool {
        match &self.kind {
            Kind::Real { start, .. } => start.is_some(),
            Kind::Integer { start, .. } => start.is_some(),
            Kind::Boolean { start, .. } => start.is_some(),
            Kind::String { start, .. } => start.is_some(),
        }
    }

    pub fn is_settable(&self) -> bool {
        match &self.kind {
            Kind::Real { set, .. } => set.is_some(),
            Kind::Integer { set, .. } => set.is_some(),
            Kind::Boolean { set, .. } => set.is_some(),
            Kind::String { set, .. } => set.is_some(),
        }
    }

    /// Applies the declared start value through the setter (the table is the single
    /// source of start values; the model's constructor need not repeat them).
    pub fn apply_start(&self, model: &mut M) {
        match &self.kind {
            Kind::Real { set: Some(set), start: Some(v), .. } => set(model, *v),
            Kind::Integer { set: Some(set), start: Some(v), .. } => set(model, *v),
            Kind::Boolean { set: Some(set), start: Some(v), .. } => set(model, *v),
            Kind::String { set: Some(set), start: Some(v), .. } => set(model, v),
            _ => {}
        }
    }
}

/// A unit and its SI base-unit exponents, for `UnitDefinitions`.
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

impl Unit {
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
        Unit { name, kg, m, s, rad }
    }
}

/// A log category the FMU declares in `LogCategories`.
#[derive(Clone, Copy, Debug)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// Messages about rejected calls and failed computations.
pub const LOG_ERROR: &str = "logStatusError";
/// Warnings the model emits.
pub const LOG_WARNING: &str = "logStatusWarning";
/// One line per FMI call: verbose, off unless asked for.
pub const LOG_CALLS: &str = "logFmiCalls";

pub const STANDARD_LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory { name: LOG_ERROR, description: "Rejected calls, invalid arguments and failed computations" },
    LogCategory { name: LOG_WARNING, description: "Warnings" },
    LogCategory { name: LOG_CALLS, description: "Every FMI function call with its arguments" },
];
