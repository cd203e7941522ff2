//! Parameter bindings (SSP 2.0 §5.3.1.1): every binding's values, after its prefix and
//! mapping, resolved by hierarchical name to a component's variable or a system's
//! connector. Where two bindings give one parameter, a binding at a higher level wins
//! over one lower down, and at the same level the later one wins.

use super::files::{self, in_file, Binding, Node, NodeKind, ParameterSet, ParameterValue, Source, Transformation};
use super::{join, Builder, Port};
use crate::engine::algorithm::Transform;
use crate::engine::carried::representable;
use crate::engine::unit_conversion;
use fmi_import::description::{Type, Value};
use fmi_import::units::UnitDefinition;
use fmi_import::{Error, Result};
use std::collections::HashMap;

/// A value on its way to its target: a number (Booleans 0 and 1, enumeration items by
/// their value) or text, in `unit`, with the mapping's transformation still to apply.
#[derive(Clone)]
pub struct Assigned {
    pub value: Carried,
    pub unit: Option<UnitDefinition>,
    transformation: Option<Transformation>,
    suppress_unit_conversion: bool,
    /// "file:line" of the parameter, for messages.
    pub origin: String,
    depth: usize,
    order: usize,
}

#[derive(Clone, Debug)]
pub enum Carried {
    Number(f64),
    Text(String),
}

pub struct Assignments {
    /// By (owner path, variable or connector name).
    chosen: HashMap<Port, Assigned>,
}

impl Assignments {
    pub fn collect(builder: &Builder, root: &Node) -> Result<Assignments> {
        let mut collector = Collector { builder, chosen: HashMap::new(), order: 0 };
        collector.node(root, "", 0)?;
        Ok(Assignments { chosen: collector.chosen })
    }

    /// The value bound to a system's connector.
    pub fn system_value(&self, port: &Port) -> Option<&Assigned> {
        self.chosen.get(port)
    }

    /// Sets every value bound to a component's variable.
    pub fn apply_to_components(&self, builder: &mut Builder) -> Result<()> {
        let mut targets: Vec<(&Port, &Assigned)> =
            self.chosen.iter().filter(|(p, _)| builder.components.contains_key(&p.owner)).collect();
        targets.sort_by_key(|(_, a)| a.order);
        for (port, assigned) in targets {
            let qualified = port.qualified();
            let fail =
                |e: Error| Error::new(format!("{}: parameter for '{qualified}': {}", assigned.origin, e.message));
            let v = builder.system.resolve(&qualified).map_err(fail)?;
            let sv = &builder.system.units[v.unit].description().variables[v.index];
            let unit = builder.system.units[v.unit].description().unit_of(sv);
            let (value, _) = assigned.at(unit.as_ref(), v.ty).map_err(|why| fail(Error::new(why)))?;
            let value = typed(value, v.ty).map_err(|why| fail(Error::new(why)))?;
            builder.system.set(&qualified, value).map_err(fail)?;
        }
        Ok(())
    }
}

impl Assigned {
    /// The value as it reaches a target in `unit` (None: the value keeps its own) of
    /// type `ty`: converted from its unit, then through the mapping's transformation.
    /// Also the unit the value is then in.
    pub fn at(
        &self,
        unit: Option<&UnitDefinition>,
        ty: Type,
    ) -> std::result::Result<(Carried, Option<UnitDefinition>), String> {
        let Carried::Number(x) = &self.value else {
            if self.transformation.is_some() {
                return Err("a transformation cannot act on a String or Binary value".into());
            }
            return Ok((self.value.clone(), None));
        };
        let conversion = match (self.suppress_unit_conversion, unit) {
            (false, Some(_)) => unit_conversion(self.unit.as_ref(), unit, ty)?,
            _ => Transform::Identity,
        };
        // An enumeration mapping renamed the item before it became a number (`Collector::value`).
        let transformation = self.transformation.as_ref().and_then(super::on_numbers).unwrap_or_default();
        let total = transformation.after(&conversion).map_err(|e| e.message.clone())?;
        let in_unit = unit.cloned().or_else(|| self.unit.clone());
        Ok((Carried::Number(total.apply(*x)), in_unit))
    }
}

/// A carried value as the variable's type takes it (a whole number for an integer
/// type, 0 or 1 for a Boolean).
pub fn typed(value: Carried, ty: Type) -> std::result::Result<Value, String> {
    match (value, ty) {
        (Carried::Text(t), Type::String | Type::Binary) => Ok(Value::String(t)),
        (Carried::Text(t), _) => Err(format!("\"{t}\" is text, the variable is {}", ty.name())),
        (Carried::Number(x), Type::String | Type::Binary) => {
            Err(format!("{x} is a number, the variable is {}", ty.name()))
        }
        (Carried::Number(x), Type::Boolean) if x == 0.0 || x == 1.0 => Ok(Value::Boolean(x == 1.0)),
        (Carried::Number(x), t) if t.is_float() => Ok(Value::Real(x)),
        (Carried::Number(x), t) if representable(t, x) => {
            Ok(if representable(Type::Integer, x) { Value::Integer(x as i32) } else { Value::Real(x) })
        }
        (Carried::Number(x), t) => Err(format!("{x} is not a value of {}", t.name())),
    }
}

/// Applies a traced connection's transformation to a value bound to the system
/// connector it starts from.
pub fn transformed(value: &Carried, transform: &Transform, ty: Type) -> std::result::Result<Value, String> {
    match value {
        Carried::Number(x) => typed(Carried::Number(transform.apply(*x)), ty),
        text => typed(text.clone(), ty),
    }
}

struct Collector<'b, 'a> {
    builder: &'b Builder<'a>,
    chosen: HashMap<Port, Assigned>,
    order: usize,
}

impl Collector<'_, '_> {
    fn node(&mut self, node: &Node, path: &str, depth: usize) -> Result<()> {
        for binding in &node.bindings {
            self.binding(node, path, depth, binding)?;
        }
        if let NodeKind::System { elements, .. } = &node.kind {
            for e in elements {
                self.node(e, &join(path, &e.name), depth + 1)?;
            }
        }
        Ok(())
    }

    fn binding(&mut self, node: &Node, path: &str, depth: usize, binding: &Binding) -> Result<()> {
        let b = self.builder;
        let read = |uri: &str| -> Result<(String, String)> {
            let file = b
                .package
                .resolve(&b.package.ssd_dir(), uri)
                .map_err(|why| Error::new(format!("{}:{}: {why}", b.ssd_name, binding.line)))?;
            let name = b.package.shown(&file);
            let text = std::fs::read_to_string(&file).map_err(|e| Error::new(format!("{name}: {e}")))?;
            Ok((name, text))
        };
        let (file_set, origin) = match &binding.values {
            Source::Inline(_) => (None, b.ssd_name.to_string()),
            Source::File(uri) => {
                let (name, text) = read(uri)?;
                (Some(files::read_ssv(&text).map_err(in_file(&name))?), name)
            }
        };
        let set = match (&file_set, &binding.values) {
            (Some(set), _) | (None, Source::Inline(set)) => set,
            (None, Source::File(_)) => unreachable!("read above"),
        };
        let file_mapping = match &binding.mapping {
            Some(Source::File(uri)) => {
                let (name, text) = read(uri)?;
                Some(files::read_ssm(&text).map_err(in_file(&name))?)
            }
            _ => None,
        };
        let mapping = match (&file_mapping, &binding.mapping) {
            (Some(m), _) | (None, Some(Source::Inline(m))) => Some(m),
            _ => None,
        };
        self.apply_set(node, path, depth, binding, set, &origin, mapping)
    }

    #[allow(clippy::too_many_arguments)]
    fn apply_set(
        &mut self,
        node: &Node,
        path: &str,
        depth: usize,
        binding: &Binding,
        set: &ParameterSet,
        origin: &str,
        mapping: Option<&files::Mapping>,
    ) -> Result<()> {
        for p in &set.parameters {
            let name = format!("{}{}", binding.prefix, p.name);
            let at = format!("{origin}:{}", p.line);
            // Without a mapping every value by its name; with one, only the mapped ones,
            // by their new names (a value may be mapped to several).
            let targets: Vec<(String, Option<Transformation>, bool)> = match &mapping {
                None => vec![(name, None, false)],
                Some(m) => m
                    .entries
                    .iter()
                    .filter(|e| e.source == name)
                    .map(|e| (e.target.clone(), e.transformation.clone(), e.suppress_unit_conversion))
                    .collect(),
            };
            for (target, transformation, suppress) in targets {
                let value =
                    self.value(set, p, transformation.as_ref()).map_err(|why| Error::new(format!("{at}: {why}")))?;
                let unit = p
                    .unit
                    .as_ref()
                    .map(|u| {
                        set.units.iter().chain(&self.builder.ssd.units).find(|d| &d.name == u).cloned().ok_or_else(
                            || {
                                Error::new(format!(
                                    "{at}: unit '{u}' is defined neither in the parameter set nor the SSD"
                                ))
                            },
                        )
                    })
                    .transpose()?;
                let assigned = Assigned {
                    value,
                    unit,
                    transformation,
                    suppress_unit_conversion: suppress,
                    origin: at.clone(),
                    depth,
                    order: self.order,
                };
                self.order += 1;
                let ports = self.resolve(node, path, &target);
                if ports.is_empty() {
                    eprintln!(
                        "cosim: warning: {at}: parameter '{target}' names nothing in '{}'; ignored (SSP 2.0 §5.3.1.1)",
                        if path.is_empty() { &node.name } else { path }
                    );
                }
                for port in ports {
                    // A higher level (smaller depth) wins; at one level, the later binding.
                    let wins = self
                        .chosen
                        .get(&port)
                        .is_none_or(|held| depth < held.depth || (depth == held.depth && assigned.order > held.order));
                    if wins {
                        self.chosen.insert(port, assigned.clone());
                    }
                }
            }
        }
        Ok(())
    }

    /// A parameter's value as carried: Booleans as 0 and 1, an enumeration item by its
    /// value (after an EnumerationMappingTransformation renamed it).
    fn value(
        &self,
        set: &ParameterSet,
        p: &files::Parameter,
        t: Option<&Transformation>,
    ) -> std::result::Result<Carried, String> {
        Ok(match &p.value {
            ParameterValue::Real(x) => Carried::Number(*x),
            ParameterValue::Integer(i) => Carried::Number(*i as f64),
            ParameterValue::Boolean(b) => Carried::Number(f64::from(u8::from(*b))),
            ParameterValue::String(s) | ParameterValue::Binary(s) => Carried::Text(s.clone()),
            ParameterValue::Enumeration { item, enumeration } => {
                let item = match t {
                    Some(Transformation::Enumeration(map)) => {
                        map.iter().find(|(s, _)| s == item).map_or(item.clone(), |(_, t)| t.clone())
                    }
                    _ => item.clone(),
                };
                // The SSV's Enumerations, the SSD's, then the components' FMUs' types.
                let declared =
                    set.enumerations.iter().chain(&self.builder.ssd.enumerations).map(|e| (&e.name, &e.items));
                let fmus = self.builder.system.units.iter().flat_map(|u| &u.description().type_items);
                let mut candidates =
                    declared.chain(fmus).filter(|(name, _)| enumeration.as_ref().is_none_or(|n| n == *name));
                let value = candidates.find_map(|(_, items)| items.iter().find(|(n, _)| *n == item).map(|&(_, v)| v));
                Carried::Number(value.ok_or_else(|| {
                    format!("enumeration item '{item}' is defined in no <Enumeration> and by no component's FMU")
                })? as f64)
            }
        })
    }

    /// Whatever `name` names seen from `node`: a component's variable, a system's
    /// connector, or (through "element.rest") what the rest names in an element; all
    /// of them when names pun.
    fn resolve(&self, node: &Node, path: &str, name: &str) -> Vec<Port> {
        match &node.kind {
            NodeKind::Component { .. } => {
                let unit = self.builder.components[path];
                match self.builder.description(unit).variable(name) {
                    Some(_) => vec![Port { owner: path.to_string(), connector: name.to_string() }],
                    None => Vec::new(),
                }
            }
            NodeKind::System { elements, .. } => {
                let mut found = Vec::new();
                if node.connectors.iter().any(|c| c.name == name) {
                    found.push(Port { owner: path.to_string(), connector: name.to_string() });
                }
                for e in elements {
                    if let Some(rest) = name.strip_prefix(&e.name).and_then(|r| r.strip_prefix('.')) {
                        found.extend(self.resolve(e, &join(path, &e.name), rest));
                    }
                }
                found
            }
        }
    }
}
