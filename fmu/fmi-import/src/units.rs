//! Units as FMI's UnitDefinitions and SSP's Units define them: a name, and optionally
//! a BaseUnit (exponents of the SI base units and rad, a factor and an offset, with
//! value in base units = factor · value + offset). Values pass between two units only
//! by these definitions.

use crate::xml::Attributes;
use crate::Result;

/// The base units, in the order the standards list them.
pub const BASE_UNITS: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

#[derive(Debug, Clone, PartialEq)]
pub struct UnitDefinition {
    pub name: String,
    /// None: the definition names the unit but does not say what it is.
    pub base: Option<BaseUnit>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BaseUnit {
    pub exponents: [i32; 8],
    pub factor: f64,
    pub offset: f64,
}

impl BaseUnit {
    /// A `<BaseUnit>` element (absent attributes are 0, factor 1).
    pub fn read(a: &Attributes) -> Result<BaseUnit> {
        let mut exponents = [0; 8];
        for (e, key) in exponents.iter_mut().zip(BASE_UNITS) {
            *e = a.number::<i32>(key)?.unwrap_or(0);
        }
        Ok(BaseUnit { exponents, factor: a.real("factor")?.unwrap_or(1.0), offset: a.real("offset")?.unwrap_or(0.0) })
    }

    /// The exponents as text ("kg·m2·s-2"), for messages.
    pub fn dimension(&self) -> String {
        let parts: Vec<String> = BASE_UNITS
            .iter()
            .zip(self.exponents)
            .filter(|(_, e)| *e != 0)
            .map(|(u, e)| if e == 1 { u.to_string() } else { format!("{u}{e}") })
            .collect();
        if parts.is_empty() {
            "1".into()
        } else {
            parts.join("·")
        }
    }
}

/// A linear map y = factor · x + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    pub factor: f64,
    pub offset: f64,
}

impl Linear {
    pub const IDENTITY: Linear = Linear { factor: 1.0, offset: 0.0 };

    pub fn apply(&self, x: f64) -> f64 {
        self.factor * x + self.offset
    }

    /// `self` after `first`.
    pub fn after(&self, first: &Linear) -> Linear {
        Linear { factor: self.factor * first.factor, offset: self.factor * first.offset + self.offset }
    }
}

/// How a value in unit `from` reads in unit `to`: the identity for the same name,
/// otherwise through both BaseUnits, which must have the same dimension. The error
/// says why not, naming both.
pub fn conversion(from: &UnitDefinition, to: &UnitDefinition) -> std::result::Result<Linear, String> {
    if from.name == to.name {
        return Ok(Linear::IDENTITY);
    }
    let (Some(a), Some(b)) = (&from.base, &to.base) else {
        let undefined = if from.base.is_none() { &from.name } else { &to.name };
        return Err(format!(
            "units '{}' and '{}' differ and '{undefined}' has no BaseUnit to convert by",
            from.name, to.name
        ));
    };
    if a.exponents != b.exponents {
        return Err(format!(
            "units '{}' [{}] and '{}' [{}] are of different dimensions",
            from.name,
            a.dimension(),
            to.name,
            b.dimension()
        ));
    }
    // x in `from` is a.factor·x + a.offset in base units, which is (that − b.offset)/b.factor in `to`.
    Ok(Linear { factor: a.factor / b.factor, offset: (a.offset - b.offset) / b.factor })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(name: &str, exponents: [i32; 8], factor: f64, offset: f64) -> UnitDefinition {
        UnitDefinition { name: name.into(), base: Some(BaseUnit { exponents, factor, offset }) }
    }

    #[test]
    fn temperatures_convert_by_factor_and_offset() {
        let kelvin = unit("K", [0, 0, 0, 0, 1, 0, 0, 0], 1.0, 0.0);
        let celsius = unit("degC", [0, 0, 0, 0, 1, 0, 0, 0], 1.0, 273.15);
        let fahrenheit = unit("degF", [0, 0, 0, 0, 1, 0, 0, 0], 5.0 / 9.0, 273.15 - 32.0 * 5.0 / 9.0);
        assert_eq!(conversion(&celsius, &kelvin).unwrap().apply(100.0), 373.15);
        assert!((conversion(&fahrenheit, &celsius).unwrap().apply(212.0) - 100.0).abs() < 1e-12);
        assert!((conversion(&kelvin, &fahrenheit).unwrap().apply(273.15) - 32.0).abs() < 1e-12);
    }

    #[test]
    fn different_dimensions_and_undefined_units_are_refused() {
        let metre = unit("m", [0, 1, 0, 0, 0, 0, 0, 0], 1.0, 0.0);
        let second = unit("s", [0, 0, 1, 0, 0, 0, 0, 0], 1.0, 0.0);
        let bare = UnitDefinition { name: "mm".into(), base: None };
        assert!(conversion(&metre, &second).unwrap_err().contains("different dimensions"));
        assert!(conversion(&bare, &metre).unwrap_err().contains("'mm' has no BaseUnit"));
        assert_eq!(conversion(&bare, &bare.clone()).unwrap(), Linear::IDENTITY);
    }

    #[test]
    fn composition_applies_the_first_map_first() {
        let (f, g) = (Linear { factor: 2.0, offset: 1.0 }, Linear { factor: 3.0, offset: -4.0 });
        assert_eq!(g.after(&f).apply(5.0), g.apply(f.apply(5.0)));
    }
}
