//! What modelDescription.xml looks the same in FMI 2.0 and 3.0: text escaping, numbers,
//! variable positions, and the unit, log category and default experiment sections.

use crate::variables::{Causality, Kind, Variable};
use crate::{Model, ModelInfo};
use std::fmt::Write;

/// Escapes text for an XML attribute value.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            _ => out.push(c),
        }
    }
    out
}

/// Shortest text that reads back to the same f64 (`{:?}` writes exponents, never
/// locale-dependent separators).
pub fn real(x: f64) -> String {
    format!("{x:?}")
}

/// Position of a variable in the table, by name. Panics on a name the table lacks:
/// that is a bug in the table, caught by the XML tests.
pub fn index_of<M: Model>(name: &str) -> usize {
    M::variables()
        .iter()
        .position(|v| v.name == name)
        .unwrap_or_else(|| panic!("{}: no variable named {name}", M::INFO.model_identifier))
}

/// The attributes of a Real (FMI 3.0: Float64) variable, which both versions spell alike
/// but for how `derivative` names the state (a position or a value reference), given
/// here as written.
pub(crate) fn real_attributes<M>(kind: &Kind<M>, derivative: Option<usize>) -> String {
    let mut a = String::new();
    let Kind::Real { start, min, max, unit, nominal, .. } = kind else { return a };
    if let Some(u) = unit {
        let _ = write!(a, " unit=\"{}\"", escape(u));
    }
    for (name, value) in [("min", min), ("max", max), ("nominal", nominal), ("start", start)] {
        if let Some(value) = value {
            let _ = write!(a, " {name}=\"{}\"", real(*value));
        }
    }
    if let Some(state) = derivative {
        let _ = write!(a, " derivative=\"{state}\"");
    }
    a
}

/// The attributes of an Integer (FMI 3.0: Int32) variable.
pub(crate) fn integer_attributes<M>(kind: &Kind<M>) -> String {
    let mut a = String::new();
    let Kind::Integer { start, min, max, .. } = kind else { return a };
    for (name, value) in [("min", min), ("max", max), ("start", start)] {
        if let Some(value) = value {
            let _ = write!(a, " {name}=\"{value}\"");
        }
    }
    a
}

/// UnitDefinitions, LogCategories and DefaultExperiment, which both versions spell alike.
pub(crate) fn units_categories_experiment(x: &mut String, info: &ModelInfo) {
    if !info.units.is_empty() {
        x.push_str("  <UnitDefinitions>\n");
        for u in info.units {
            let mut base = String::new();
            for (name, exp) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
                if exp != 0 {
                    let _ = write!(base, " {name}=\"{exp}\"");
                }
            }
            let _ = writeln!(x, "    <Unit name=\"{}\">\n      <BaseUnit{base}/>\n    </Unit>", escape(u.name));
        }
        x.push_str("  </UnitDefinitions>\n");
    }
    x.push_str("  <LogCategories>\n");
    for c in info.log_categories {
        let _ = writeln!(x, "    <Category name=\"{}\" description=\"{}\"/>", escape(c.name), escape(c.description));
    }
    x.push_str("  </LogCategories>\n");
    let e = &info.default_experiment;
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        real(e.start_time),
        real(e.stop_time),
        real(e.step_size)
    );
}

/// The unknowns of ModelStructure, each with its position in the table, in table order.
pub(crate) struct Structure<M: 'static> {
    pub outputs: Vec<(usize, &'static Variable<M>)>,
    pub derivatives: Vec<(usize, &'static Variable<M>)>,
    /// Outputs, calculated parameters, continuous states and their derivatives are
    /// computed (initial="calculated"), so each is an initial unknown (FMI 2.0 §2.2.8,
    /// FMI 3.0 §2.4.8), with the knowns (inputs, parameters) its initial value depends on.
    pub initial_unknowns: Vec<(usize, &'static Variable<M>)>,
}

impl<M: Model> Structure<M> {
    pub fn of_table() -> Self {
        let vars = M::variables();
        let states: Vec<&str> = crate::state_vector::states::<M>().map(|v| v.name).collect();
        let indexed = || vars.iter().enumerate();
        Structure {
            outputs: indexed().filter(|(_, v)| v.causality == Causality::Output).collect(),
            derivatives: crate::state_vector::derivatives::<M>().collect(),
            initial_unknowns: indexed()
                .filter(|(_, v)| {
                    matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
                        || v.derivative_of().is_some()
                        || states.contains(&v.name)
                })
                .collect(),
        }
    }
}
