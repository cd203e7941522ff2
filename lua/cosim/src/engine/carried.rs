//! The values the engine carries between units, signals, scripts and results: every
//! numeric type of FMI 2.0 and 3.0 as a 64-bit float (exact: a value it cannot hold,
//! an Int64 beyond 2^53 say, is an error naming the variable, never a rounded number),
//! Booleans as 0 and 1, Strings and FMI 3.0 Binary as text (Binary in hex), and FMI
//! 3.0 arrays element by element. Clocks are recognized and refused.

use super::unit::{Unit, VarRef};
use fmi_import::description::{ScalarVariable, Type, Value};
use fmi_import::instance::{Bool3, Instance, Native3};
use fmi_import::{Error, Result};

/// The largest integer below which every integer is a 64-bit float: 2^53.
const EXACT: f64 = 9_007_199_254_740_992.0;

/// Why a variable of type `ty` cannot be used where a value is needed.
pub fn not_carried(name: &str, ty: Type) -> Error {
    Error::new(format!(
        "'{name}' is of the FMI 3.0 type {}; cosim carries numbers, Booleans, Strings and Binary, not Clocks",
        ty.name()
    ))
}

/// Whether the engine can address the variable as `qualified` names it: any type but
/// Clock; an array only by element, and only of numbers or Booleans.
pub fn check_carried(qualified: &str, v: &ScalarVariable, element: bool) -> Result<()> {
    if v.ty == Type::Clock {
        return Err(not_carried(qualified, v.ty));
    }
    if !v.dimensions.is_empty() && matches!(v.ty, Type::String | Type::Binary) {
        return Err(Error::new(format!(
            "'{qualified}' is an array of {}s; cosim addresses arrays of numbers and Booleans",
            v.ty.name()
        )));
    }
    if !v.dimensions.is_empty() && !element {
        return Err(Error::new(format!(
            "'{qualified}' is an array of {} dimension(s): name an element, as {qualified}[1]",
            v.dimensions.len()
        )));
    }
    Ok(())
}

/// Whether a value of type `from` reaches `to` unchanged: the same type, a float to a
/// wider float, an integer to a wider integer or to a float that holds all its values.
/// Booleans, Strings and Binary connect only to their own type, Enumerations to their
/// own and from an Integer.
pub fn widens(from: Type, to: Type) -> bool {
    // (signed, bits) of each integer type; floats hold integers of up to 24 and 53 bits.
    let integer = |t: Type| match t {
        Type::Int8 => Some((true, 8)),
        Type::UInt8 => Some((false, 8)),
        Type::Int16 => Some((true, 16)),
        Type::UInt16 => Some((false, 16)),
        Type::Integer => Some((true, 32)),
        Type::UInt32 => Some((false, 32)),
        Type::Int64 => Some((true, 64)),
        Type::UInt64 => Some((false, 64)),
        _ => None,
    };
    let mantissa = |t: Type| match t {
        Type::Float32 => Some(24),
        Type::Real => Some(53),
        _ => None,
    };
    // An Integer into an Enumeration: the same C int in FMI 2.0, within FMI 3.0's
    // Int64; whether it is one of the items is the FMU's to judge (as OMSimulator does).
    if from == to || (from == Type::Integer && to == Type::Enumeration) {
        return true;
    }
    match (integer(from), integer(to), mantissa(from), mantissa(to)) {
        (Some((fs, fb)), Some((ts, tb)), _, _) => match (fs, ts) {
            (true, true) | (false, false) => fb <= tb,
            (false, true) => fb < tb,
            (true, false) => false,
        },
        (Some((_, fb)), None, _, Some(m)) => fb <= m,
        (None, None, Some(fm), Some(tm)) => fm <= tm,
        _ => false,
    }
}

/// Whether a number is one of the type's values (a float takes any number, rounded to
/// its precision; an integer type only whole numbers in its range; a Boolean 0 or 1).
pub fn representable(ty: Type, x: f64) -> bool {
    let whole = |min: f64, max: f64| x.fract() == 0.0 && x >= min && x <= max;
    match ty {
        Type::Real => true,
        Type::Float32 => !x.is_finite() || x.abs() <= f32::MAX.into(),
        Type::Boolean => x == 0.0 || x == 1.0,
        Type::Int8 => whole(i8::MIN.into(), i8::MAX.into()),
        Type::UInt8 => whole(0.0, u8::MAX.into()),
        Type::Int16 => whole(i16::MIN.into(), i16::MAX.into()),
        Type::UInt16 => whole(0.0, u16::MAX.into()),
        Type::Integer | Type::Enumeration => whole(i32::MIN.into(), i32::MAX.into()),
        Type::UInt32 => whole(0.0, u32::MAX.into()),
        Type::Int64 => whole(-EXACT, EXACT),
        Type::UInt64 => whole(0.0, EXACT),
        Type::String | Type::Binary | Type::Clock => false,
    }
}

/// What a number must be for `ty`, for an error message.
pub fn wanted(ty: Type) -> String {
    match ty {
        Type::Boolean => "a boolean (true, false, 1 or 0)".to_string(),
        _ => format!("a whole number in {}'s range", ty.name()),
    }
}

/// A numeric or Boolean value as a number (Booleans as 0 and 1).
pub fn read_number(unit: &mut dyn Unit, v: &VarRef) -> Result<f64> {
    if let Some(element) = v.element {
        let mut all = vec![0.0; element.count];
        unit.get_numbers(v.ty, &[v.vr], &mut all)?;
        return Ok(all[element.position]);
    }
    let mut x = [0.0];
    match v.ty {
        Type::Real => unit.get_real(&[v.vr], &mut x)?,
        Type::Integer | Type::Enumeration => {
            let mut i = [0];
            unit.get_integer(&[v.vr], &mut i)?;
            x[0] = i[0].into();
        }
        Type::Boolean => {
            let mut b = [false];
            unit.get_boolean(&[v.vr], &mut b)?;
            x[0] = if b[0] { 1.0 } else { 0.0 };
        }
        Type::String | Type::Binary => {
            return Err(Error::new(format!("'{}' is a {}, not a number", v.name, v.ty.name())))
        }
        Type::Clock => return Err(not_carried(&v.name, v.ty)),
        sized => unit.get_numbers(sized, &[v.vr], &mut x)?,
    }
    Ok(x[0])
}

/// Sets a numeric or Boolean variable (an array's element: the array read, the element
/// changed, the array set) from a number the caller has checked is [`representable`].
pub fn set_number(unit: &mut dyn Unit, v: &VarRef, value: f64) -> Result<()> {
    if let Some(element) = v.element {
        let mut all = vec![0.0; element.count];
        unit.get_numbers(v.ty, &[v.vr], &mut all)?;
        all[element.position] = value;
        return unit.set_numbers(v.ty, &[v.vr], &all);
    }
    match v.ty {
        Type::Real => unit.set_real(&[v.vr], &[value]),
        Type::Integer | Type::Enumeration => unit.set_integer(&[v.vr], &[value as i32]),
        Type::Boolean => unit.set_boolean(&[v.vr], &[value != 0.0]),
        Type::String | Type::Binary | Type::Clock => {
            Err(Error::new(format!("'{}' is a {}, not a number", v.name, v.ty.name())))
        }
        sized => unit.set_numbers(sized, &[v.vr], &[value]),
    }
}

/// Sets elements of one array before initialization: the array from its declared start
/// (one value for all, or one per element), or as the FMU reads it if the description
/// gives none, with `changes` (position, value) applied, set in one call. (FMI 3.0 has no
/// call for one element, and an FMU may refuse reads in Instantiated.)
pub fn set_elements(unit: &mut dyn Unit, v: &VarRef, changes: &[(usize, f64)]) -> Result<()> {
    let Some(element) = v.element else {
        return Err(Error::new(format!("'{}' is not an array element", v.name)));
    };
    let declared = &unit.description().variables[v.index];
    let mut all = match declared_start(declared.start.as_ref(), element.count) {
        Some(all) => all,
        None => {
            let mut all = vec![0.0; element.count];
            unit.get_numbers(v.ty, &[v.vr], &mut all)?;
            all
        }
    };
    for &(position, value) in changes {
        all[position] = value;
    }
    unit.set_numbers(v.ty, &[v.vr], &all)
}

/// An array's declared start as numbers (Booleans as 0 and 1), one per element.
fn declared_start(start: Option<&Value>, count: usize) -> Option<Vec<f64>> {
    let Some(Value::Other(text)) = start else { return None };
    let values: Vec<f64> = text
        .split_whitespace()
        .map(|x| match x {
            "true" => Some(1.0),
            "false" => Some(0.0),
            x => x.parse().ok(),
        })
        .collect::<Option<_>>()?;
    match values.len() {
        1 => Some(vec![values[0]; count]),
        n if n == count => Some(values),
        _ => None,
    }
}

/// A script's value as a number, for a numeric or Boolean variable.
pub fn as_number(v: &VarRef, value: &Value) -> Result<f64> {
    match value {
        Value::Real(x) => Ok(*x),
        Value::Integer(x) => Ok(f64::from(*x)),
        Value::Boolean(x) => Ok(if *x { 1.0 } else { 0.0 }),
        Value::String(_) | Value::Other(_) => Err(Error::new(format!("'{}' takes a number", v.name))),
    }
}

/// Sets a parameter or start value of any type (Binary from its hex text).
pub fn set_value(unit: &mut dyn Unit, v: &VarRef, value: &Value) -> Result<()> {
    match (value, v.ty) {
        (Value::String(text), Type::Binary) => {
            let bytes =
                unhex(text).ok_or_else(|| Error::new(format!("'{}': '{text}' is not hexadecimal bytes", v.name)))?;
            unit.set_binary(&[v.vr], &[&bytes])
        }
        (Value::String(x), _) => unit.set_string(&[v.vr], &[x.as_str()]),
        (Value::Other(text), _) => {
            Err(Error::new(format!("'{}': cosim cannot set the value '{text}' (a type it does not carry)", v.name)))
        }
        (number, _) => set_number(unit, v, as_number(v, number)?),
    }
}

/// A text value: a String as it is, a Binary in hex.
pub fn read_text(unit: &mut dyn Unit, v: &VarRef) -> Result<String> {
    match v.ty {
        Type::Binary => Ok(hex(&unit.get_binary(&[v.vr], 1)?.remove(0))),
        _ => Ok(unit.get_string(&[v.vr])?.remove(0)),
    }
}

/// Bytes as lower-case hex, two digits each (a Binary's text in CSV, Parquet and Lua).
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// Hex text as bytes (either case, an even number of digits), or None.
pub fn unhex(text: &str) -> Option<Vec<u8>> {
    let digits = text.as_bytes();
    if !digits.len().is_multiple_of(2) {
        return None;
    }
    digits.chunks(2).map(|pair| std::str::from_utf8(pair).ok().and_then(|p| u8::from_str_radix(p, 16).ok())).collect()
}

/// A C type of FMI 3.0's getters and setters, converted to and from a number exactly.
trait Carried: Native3 {
    fn number(self) -> Option<f64>;
    fn from_number(x: f64) -> Option<Self>;
}

macro_rules! carried_exactly {
    ($($t:ty),+) => {
        $(impl Carried for $t {
            fn number(self) -> Option<f64> {
                Some(self.into())
            }
            fn from_number(x: f64) -> Option<$t> {
                (x.fract() == 0.0 && x >= <$t>::MIN.into() && x <= <$t>::MAX.into()).then_some(x as $t)
            }
        })+
    };
}
carried_exactly!(i8, u8, i16, u16, i32, u32);

impl Carried for f64 {
    fn number(self) -> Option<f64> {
        Some(self)
    }
    fn from_number(x: f64) -> Option<f64> {
        Some(x)
    }
}

impl Carried for f32 {
    fn number(self) -> Option<f64> {
        Some(self.into())
    }
    /// Rounded to the nearest Float32, as any master that hands a Float32 input a
    /// double does (a connection from a Float64 is refused instead: it would narrow);
    /// a finite number beyond Float32's range is refused, not made infinite.
    fn from_number(x: f64) -> Option<f32> {
        let rounded = x as f32;
        (rounded.is_finite() || !x.is_finite()).then_some(rounded)
    }
}

impl Carried for i64 {
    fn number(self) -> Option<f64> {
        (self.unsigned_abs() <= EXACT as u64).then_some(self as f64)
    }
    fn from_number(x: f64) -> Option<i64> {
        (x.fract() == 0.0 && x.abs() <= EXACT).then_some(x as i64)
    }
}

impl Carried for u64 {
    fn number(self) -> Option<f64> {
        (self <= EXACT as u64).then_some(self as f64)
    }
    fn from_number(x: f64) -> Option<u64> {
        (x.fract() == 0.0 && (0.0..=EXACT).contains(&x)).then_some(x as u64)
    }
}

impl Carried for Bool3 {
    fn number(self) -> Option<f64> {
        Some(if self.0 != 0 { 1.0 } else { 0.0 })
    }
    fn from_number(x: f64) -> Option<Bool3> {
        (x == 0.0 || x == 1.0).then_some(Bool3(x as u8))
    }
}

fn get_as<T: Carried>(instance: &mut Instance, ty: Type, vr: &[u32], out: &mut [f64]) -> Result<()> {
    let mut native = vec![T::default(); out.len()];
    instance.get3(vr, &mut native)?;
    for (slot, x) in out.iter_mut().zip(native) {
        *slot = x.number().ok_or_else(|| {
            Error::new(format!(
                "{}: a {} value of vr {vr:?} is beyond 2^53, which cosim does not carry exactly",
                instance.name,
                ty.name()
            ))
        })?;
    }
    Ok(())
}

fn set_as<T: Carried>(instance: &mut Instance, ty: Type, vr: &[u32], values: &[f64]) -> Result<()> {
    let native: Vec<T> = values
        .iter()
        .map(|&x| {
            T::from_number(x)
                .ok_or_else(|| Error::new(format!("{}: {x} is not {} (vr {vr:?})", instance.name, wanted(ty))))
        })
        .collect::<Result<_>>()?;
    instance.set3(vr, &native)
}

/// An FMI 3.0 instance's values of type `ty` as numbers, by the type's C type (an FMI
/// 3.0 Enumeration is an Int64). FMI 2.0 instances have none of these calls.
pub fn get_numbers(instance: &mut Instance, ty: Type, fmi3: bool, vr: &[u32], out: &mut [f64]) -> Result<()> {
    if !fmi3 {
        return Err(Error::new(format!("{}: arrays and sized types are FMI 3.0's", instance.name)));
    }
    match ty {
        Type::Real => get_as::<f64>(instance, ty, vr, out),
        Type::Float32 => get_as::<f32>(instance, ty, vr, out),
        Type::Int8 => get_as::<i8>(instance, ty, vr, out),
        Type::UInt8 => get_as::<u8>(instance, ty, vr, out),
        Type::Int16 => get_as::<i16>(instance, ty, vr, out),
        Type::UInt16 => get_as::<u16>(instance, ty, vr, out),
        Type::Integer => get_as::<i32>(instance, ty, vr, out),
        Type::UInt32 => get_as::<u32>(instance, ty, vr, out),
        Type::Int64 | Type::Enumeration => get_as::<i64>(instance, ty, vr, out),
        Type::UInt64 => get_as::<u64>(instance, ty, vr, out),
        Type::Boolean => get_as::<Bool3>(instance, ty, vr, out),
        Type::String | Type::Binary | Type::Clock => Err(not_carried(&instance.name, ty)),
    }
}

/// As [`get_numbers`], the other way.
pub fn set_numbers(instance: &mut Instance, ty: Type, fmi3: bool, vr: &[u32], values: &[f64]) -> Result<()> {
    if !fmi3 {
        return Err(Error::new(format!("{}: arrays and sized types are FMI 3.0's", instance.name)));
    }
    match ty {
        Type::Real => set_as::<f64>(instance, ty, vr, values),
        Type::Float32 => set_as::<f32>(instance, ty, vr, values),
        Type::Int8 => set_as::<i8>(instance, ty, vr, values),
        Type::UInt8 => set_as::<u8>(instance, ty, vr, values),
        Type::Int16 => set_as::<i16>(instance, ty, vr, values),
        Type::UInt16 => set_as::<u16>(instance, ty, vr, values),
        Type::Integer => set_as::<i32>(instance, ty, vr, values),
        Type::UInt32 => set_as::<u32>(instance, ty, vr, values),
        Type::Int64 | Type::Enumeration => set_as::<i64>(instance, ty, vr, values),
        Type::UInt64 => set_as::<u64>(instance, ty, vr, values),
        Type::Boolean => set_as::<Bool3>(instance, ty, vr, values),
        Type::String | Type::Binary | Type::Clock => Err(not_carried(&instance.name, ty)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn connections_widen_and_never_narrow() {
        assert!(widens(Type::Float32, Type::Real) && !widens(Type::Real, Type::Float32));
        assert!(
            widens(Type::Int8, Type::Int16) && widens(Type::UInt8, Type::Int16) && !widens(Type::Int8, Type::UInt8)
        );
        assert!(widens(Type::Integer, Type::Real) && !widens(Type::Integer, Type::Float32));
        assert!(widens(Type::UInt16, Type::Float32) && !widens(Type::Int64, Type::Real));
        assert!(!widens(Type::UInt32, Type::Integer) && widens(Type::UInt32, Type::Int64));
        assert!(!widens(Type::Boolean, Type::Integer) && !widens(Type::Enumeration, Type::Int64));
        assert!(widens(Type::Integer, Type::Enumeration) && !widens(Type::Enumeration, Type::Integer));
    }

    #[test]
    fn only_exact_values_cross() {
        assert!(representable(Type::UInt8, 255.0) && !representable(Type::UInt8, 256.0));
        assert!(!representable(Type::Int16, 1.5) && representable(Type::Int64, -EXACT));
        assert!(!representable(Type::UInt64, EXACT * 2.0));
        assert_eq!(u64::from_number(EXACT * 2.0), None);
        assert_eq!((1u64 << 53).number(), Some(EXACT));
        assert_eq!(((1u64 << 53) + 1).number(), None, "2^53 + 1 has no f64");
        assert_eq!(i64::MIN.number(), None);
        assert_eq!(Bool3::from_number(2.0), None);
        assert_eq!(f32::from_number(0.1), Some(0.1f32));
        assert_eq!(f32::from_number(1e300), None, "finite beyond Float32: refused");
        assert!(f32::from_number(f64::INFINITY).is_some_and(f32::is_infinite));
    }

    #[test]
    fn an_array_start_is_one_value_for_all_or_one_each() {
        let start = |text: &str| Some(Value::Other(text.into()));
        assert_eq!(declared_start(start("1 2 3").as_ref(), 3), Some(vec![1.0, 2.0, 3.0]));
        assert_eq!(declared_start(start("7").as_ref(), 2), Some(vec![7.0, 7.0]));
        assert_eq!(declared_start(start("true false").as_ref(), 2), Some(vec![1.0, 0.0]));
        assert_eq!(declared_start(start("1 2").as_ref(), 3), None, "read from the FMU instead");
        assert_eq!(declared_start(None, 3), None);
    }

    #[test]
    fn binary_text_is_hex() {
        assert_eq!(hex(&[0x0a, 0xff, 0]), "0aff00");
        assert_eq!(unhex("0AfF00"), Some(vec![0x0a, 0xff, 0]));
        assert_eq!(unhex("abc"), None);
        assert_eq!(unhex("zz"), None);
        assert_eq!(unhex(""), Some(vec![]));
    }
}
