//! Input sources from Lua: numbers, functions of time, tables, and the native signal
//! expressions built by cosim.sine, cosine, step and ramp.

use super::{lua_error, runtime};
use crate::engine::signal::{Expr, Signal, Source};
use mlua::{Lua, MetaMethod, Table, UserData, UserDataMethods, Value as LuaValue};

/// An input's source as the script gave it.
pub fn signal(lua: &Lua, v: LuaValue) -> mlua::Result<Signal> {
    match v {
        LuaValue::Integer(_) | LuaValue::Number(_) | LuaValue::Boolean(_) => Ok(Signal::Constant(signal_value(&v)?)),
        LuaValue::Function(f) => Ok(Signal::Function(Box::new(move |t| {
            let value = f.call::<LuaValue>(t).map_err(|e| fmi_import::Error::new(e.to_string()))?;
            signal_value(&value).map_err(|e| fmi_import::Error::new(e.to_string()))
        }))),
        LuaValue::Table(t) => {
            let times: Vec<f64> = t.get::<Vec<f64>>("t")?;
            let values: Vec<f64> =
                t.get::<Vec<LuaValue>>("v")?.iter().map(signal_value).collect::<mlua::Result<_>>()?;
            Signal::table(times, values).map_err(|e| lua_error(lua, e))
        }
        LuaValue::UserData(u) if u.is::<LuaSignal>() => Ok(Signal::Expression(u.borrow::<LuaSignal>()?.0.clone())),
        other => Err(runtime(format!(
            "an input is a number, a function of time, a table {{t = {{...}}, v = {{...}}}} or a cosim signal \
             (cosim.sine{{...}} and the like), not a {}",
            other.type_name()
        ))),
    }
}

/// A signal's value from Lua: a number, or a boolean (true is 1) for Boolean inputs.
fn signal_value(v: &LuaValue) -> mlua::Result<f64> {
    match v {
        LuaValue::Integer(i) => Ok(*i as f64),
        LuaValue::Number(x) => Ok(*x),
        LuaValue::Boolean(b) => Ok(if *b { 1.0 } else { 0.0 }),
        other => Err(runtime(format!("a signal's value is a number or a boolean, not a {}", other.type_name()))),
    }
}

/// A signal expression in Lua: built by cosim.sine, cosine, step and ramp, combined
/// with numbers and other signals by + - * / and unary -, callable as s(t).
#[derive(Clone)]
struct LuaSignal(Expr);

/// A number or a signal as an operand of signal arithmetic.
fn operand(v: LuaValue) -> mlua::Result<Box<Expr>> {
    match v {
        LuaValue::Integer(_) | LuaValue::Number(_) => Ok(Box::new(Expr::Constant(signal_value(&v)?))),
        LuaValue::UserData(u) if u.is::<LuaSignal>() => Ok(Box::new(u.borrow::<LuaSignal>()?.0.clone())),
        other => Err(runtime(format!("signal arithmetic takes numbers and signals, not a {}", other.type_name()))),
    }
}

impl UserData for LuaSignal {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        type Combine = fn(Box<Expr>, Box<Expr>) -> Expr;
        let operators: [(MetaMethod, Combine); 4] = [
            (MetaMethod::Add, Expr::Sum),
            (MetaMethod::Sub, Expr::Difference),
            (MetaMethod::Mul, Expr::Product),
            (MetaMethod::Div, Expr::Quotient),
        ];
        for (method, combine) in operators {
            methods.add_meta_function(method, move |_, (a, b): (LuaValue, LuaValue)| {
                Ok(LuaSignal(combine(operand(a)?, operand(b)?)))
            });
        }
        methods.add_meta_method(MetaMethod::Unm, |_, this, ()| Ok(LuaSignal(Expr::Negation(Box::new(this.0.clone())))));
        methods.add_meta_method(MetaMethod::Call, |_, this, t: f64| Ok(this.0.at(t)));
    }
}

type Get<'a> = &'a dyn Fn(&str, f64) -> mlua::Result<f64>;

/// cosim.sine, cosine, step and ramp.
pub fn register(lua: &Lua, cosim: &Table) -> mlua::Result<()> {
    const WAVE: &[&str] = &["amplitude", "frequency", "phase"];
    fn wave(get: Get) -> mlua::Result<[f64; 3]> {
        Ok([get("amplitude", 1.0)?, get("frequency", 1.0)?, get("phase", 0.0)?])
    }
    let sine = |get: Get| wave(get).map(|[amplitude, frequency, phase]| Source::Sine { amplitude, frequency, phase });
    let cosine =
        |get: Get| wave(get).map(|[amplitude, frequency, phase]| Source::Cosine { amplitude, frequency, phase });
    let step = |get: Get| Ok(Source::Step { height: get("height", 1.0)? });
    let ramp = |get: Get| Ok(Source::Ramp { height: get("height", 1.0)?, duration: get("duration", 1.0)? });
    cosim.set("sine", source_constructor(lua, "sine", WAVE, sine)?)?;
    cosim.set("cosine", source_constructor(lua, "cosine", WAVE, cosine)?)?;
    cosim.set("step", source_constructor(lua, "step", &["height"], step)?)?;
    cosim.set("ramp", source_constructor(lua, "ramp", &["height", "duration"], ramp)?)?;
    Ok(())
}

/// The constructor cosim.<name>{...} of a standard source: `shape` reads the source's
/// own parameters from the option table, which may also give `offset` and `start`;
/// any other key is an error (a misspelt parameter must not silently default).
fn source_constructor(
    lua: &Lua,
    name: &'static str,
    keys: &'static [&'static str],
    shape: fn(Get) -> mlua::Result<Source>,
) -> mlua::Result<mlua::Function> {
    lua.create_function(move |lua, options: Option<Table>| {
        let options = match options {
            Some(table) => table,
            None => lua.create_table()?,
        };
        for pair in options.pairs::<LuaValue, LuaValue>() {
            let (key, _) = pair?;
            let known = key.as_str().is_some_and(|k| keys.contains(&&*k) || ["offset", "start"].contains(&&*k));
            if !known {
                let shown = key.as_str().map_or_else(|| format!("a {} key", key.type_name()), |k| format!("'{k}'"));
                return Err(runtime(format!(
                    "cosim.{name}: unknown parameter {shown}; it takes {}, offset and start",
                    keys.join(", ")
                )));
            }
        }
        let get =
            |key: &str, default: f64| -> mlua::Result<f64> { Ok(options.get::<Option<f64>>(key)?.unwrap_or(default)) };
        let source = shape(&get)?;
        let expr = Expr::source(source, get("offset", 0.0)?, get("start", 0.0)?)
            .map_err(|e| runtime(format!("cosim.{name}: {e}")))?;
        Ok(LuaSignal(expr))
    })
}
