//! Physical dimensions and the unit table.
//!
//! A [`Dim`] holds the exponents of length, mass and time (the only base dimensions the
//! physics of stowage needs; angles are dimensionless, as in SI). Every unit name the grammar
//! accepts is listed once in [`UNITS`] with its factor to SI and its dimension. Messages name
//! dimensions in an engineer's words ("a stiffness (N/m)") through [`Dim::describe`].
//!
//! Modal data carry half powers (a participation factor is in kg^½). The language has no
//! such quantity, so a [`Dim`] keeps integer exponents and a [`HalfDim`] holds a dimension
//! that may have half exponents as its square, which always has integer ones: kg^½ is the
//! `HalfDim` whose square is kg. The CSV headers (`data::csv::half_unit_factor`) are the one
//! place that reads them.

use std::fmt;

/// Exponents of length (m), mass (kg) and time (s).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Dim {
    /// Exponent of metres.
    pub length: i8,
    /// Exponent of kilograms.
    pub mass: i8,
    /// Exponent of seconds.
    pub time: i8,
}

const fn dim(length: i8, mass: i8, time: i8) -> Dim {
    Dim { length, mass, time }
}

impl Dim {
    /// No dimension: a plain number.
    pub const NONE: Dim = dim(0, 0, 0);
    /// Metres.
    pub const LENGTH: Dim = dim(1, 0, 0);
    /// Kilograms.
    pub const MASS: Dim = dim(0, 1, 0);
    /// Seconds.
    pub const TIME: Dim = dim(0, 0, 1);
    /// Hertz.
    pub const FREQUENCY: Dim = dim(0, 0, -1);
    /// m/s.
    pub const VELOCITY: Dim = dim(1, 0, -1);
    /// m/s².
    pub const ACCELERATION: Dim = dim(1, 0, -2);
    /// N.
    pub const FORCE: Dim = dim(1, 1, -2);
    /// N/m.
    pub const STIFFNESS: Dim = dim(0, 1, -2);
    /// N·s/m.
    pub const DAMPING: Dim = dim(0, 1, -1);
    /// Pa.
    pub const STRESS: Dim = dim(-1, 1, -2);
    /// J.
    pub const ENERGY: Dim = dim(2, 1, -2);
    /// W.
    pub const POWER: Dim = dim(2, 1, -3);
    /// rad/s.
    pub const RATE: Dim = dim(0, 0, -1);

    /// The product dimension.
    pub fn times(self, o: Dim) -> Option<Dim> {
        Some(dim(
            self.length.checked_add(o.length)?,
            self.mass.checked_add(o.mass)?,
            self.time.checked_add(o.time)?,
        ))
    }

    /// The quotient dimension.
    pub fn per(self, o: Dim) -> Option<Dim> {
        Some(dim(
            self.length.checked_sub(o.length)?,
            self.mass.checked_sub(o.mass)?,
            self.time.checked_sub(o.time)?,
        ))
    }

    /// The dimension raised to an integer power.
    pub fn pow(self, n: i32) -> Option<Dim> {
        let p = |e: i8| i8::try_from(i32::from(e).checked_mul(n)?).ok();
        Some(dim(p(self.length)?, p(self.mass)?, p(self.time)?))
    }

    /// The square root, if every exponent is even.
    pub fn sqrt(self) -> Option<Dim> {
        let h = |e: i8| (e % 2 == 0).then_some(e / 2);
        Some(dim(h(self.length)?, h(self.mass)?, h(self.time)?))
    }

    /// Whether this is a plain number.
    pub fn is_none(self) -> bool {
        self == Dim::NONE
    }

    /// The usual name of the quantity, if it has one.
    pub fn quantity_name(self) -> Option<&'static str> {
        Some(match self {
            Dim::NONE => "a plain number",
            Dim::LENGTH => "a length",
            Dim::MASS => "a mass",
            Dim::TIME => "a time",
            Dim::FREQUENCY => "a frequency",
            Dim::VELOCITY => "a velocity",
            Dim::ACCELERATION => "an acceleration",
            Dim::FORCE => "a force",
            Dim::STIFFNESS => "a stiffness",
            Dim::DAMPING => "a damping",
            Dim::STRESS => "a stress",
            Dim::ENERGY => "an energy",
            Dim::POWER => "a power",
            _ => return None,
        })
    }

    /// The SI unit of this dimension, in the notation authors write: `N/m`, `m/s^2`.
    pub fn si_unit(self) -> String {
        let named = match self {
            Dim::NONE => "1",
            Dim::LENGTH => "m",
            Dim::MASS => "kg",
            Dim::TIME => "s",
            Dim::FREQUENCY => "Hz",
            Dim::VELOCITY => "m/s",
            Dim::ACCELERATION => "m/s^2",
            Dim::FORCE => "N",
            Dim::STIFFNESS => "N/m",
            Dim::DAMPING => "N*s/m",
            Dim::STRESS => "Pa",
            Dim::ENERGY => "J",
            Dim::POWER => "W",
            _ => "",
        };
        if !named.is_empty() {
            return named.to_string();
        }
        base_units(self, |e| if e == 1 { String::new() } else { format!("^{e}") })
    }

    /// "a stiffness (N/m)", or "a quantity in kg*m^2/s" for unnamed dimensions.
    pub fn describe(self) -> String {
        match self.quantity_name() {
            Some(name) if self.is_none() => name.to_string(),
            Some(name) => format!("{name} ({})", self.si_unit()),
            None => format!("a quantity in {}", self.si_unit()),
        }
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.si_unit())
    }
}

/// A dimension whose exponents may be halves (kg^0.5, Pa/(kg^0.5·m)), held as its square,
/// whose exponents are whole: the square of kg^0.5 is kg.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct HalfDim {
    squared: Dim,
}

impl HalfDim {
    /// No dimension: a plain number.
    pub const NONE: HalfDim = HalfDim { squared: Dim::NONE };

    /// The dimension whose square is `squared`.
    pub const fn from_squared(squared: Dim) -> HalfDim {
        HalfDim { squared }
    }

    /// A whole dimension as a `HalfDim`, `None` if its square overflows the exponents.
    pub fn of(dim: Dim) -> Option<HalfDim> {
        Some(HalfDim { squared: dim.pow(2)? })
    }

    /// The square of this dimension (whole exponents).
    pub fn squared(self) -> Dim {
        self.squared
    }

    /// This dimension as a [`Dim`], if no exponent is a half.
    pub fn whole(self) -> Option<Dim> {
        self.squared.sqrt()
    }

    /// The SI unit in base units with half powers where there are: `kg^0.5`, `1/kg^0.5`,
    /// `kg^0.5/m^2/s^2`; a whole dimension is named as [`Dim::si_unit`] names it.
    pub fn si_unit(self) -> String {
        if let Some(whole) = self.whole() {
            return whole.si_unit();
        }
        // The exponents are twice the powers.
        base_units(self.squared, |twice| match (twice % 2 == 0, twice / 2) {
            (true, 1) => String::new(),
            (true, half) => format!("^{half}"),
            (false, _) => format!("^{}", f64::from(twice) / 2.0),
        })
    }

    /// As [`Dim::describe`] for a whole dimension, else "a quantity in kg^0.5".
    pub fn describe(self) -> String {
        match self.whole() {
            Some(whole) => whole.describe(),
            None => format!("a quantity in {}", self.si_unit()),
        }
    }
}

impl fmt::Display for HalfDim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.si_unit())
    }
}

/// A unit name, its factor to SI and its dimension.
#[derive(Clone, Copy, Debug)]
pub struct UnitDef {
    /// The name as written.
    pub name: &'static str,
    /// Multiply a value in this unit by this to get SI.
    pub factor: f64,
    /// Its dimension.
    pub dim: Dim,
}

const fn u(name: &'static str, factor: f64, dim: Dim) -> UnitDef {
    UnitDef { name, factor, dim }
}

/// Standard gravity, m/s² (ISO 80000-3): the unit `gn`.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Every unit the language knows. The grammar's `unit_name` rule lists the same names.
pub const UNITS: &[UnitDef] = &[
    u("m", 1.0, Dim::LENGTH),
    u("mm", 1e-3, Dim::LENGTH),
    u("cm", 1e-2, Dim::LENGTH),
    u("km", 1e3, Dim::LENGTH),
    u("um", 1e-6, Dim::LENGTH),
    u("s", 1.0, Dim::TIME),
    u("ms", 1e-3, Dim::TIME),
    u("us", 1e-6, Dim::TIME),
    u("min", 60.0, Dim::TIME),
    u("h", 3600.0, Dim::TIME),
    u("kg", 1.0, Dim::MASS),
    u("g", 1e-3, Dim::MASS),
    u("t", 1e3, Dim::MASS),
    u("tonne", 1e3, Dim::MASS),
    u("N", 1.0, Dim::FORCE),
    u("kN", 1e3, Dim::FORCE),
    u("MN", 1e6, Dim::FORCE),
    u("Pa", 1.0, Dim::STRESS),
    u("kPa", 1e3, Dim::STRESS),
    u("MPa", 1e6, Dim::STRESS),
    u("GPa", 1e9, Dim::STRESS),
    u("J", 1.0, Dim::ENERGY),
    u("kJ", 1e3, Dim::ENERGY),
    u("W", 1.0, Dim::POWER),
    u("kW", 1e3, Dim::POWER),
    u("rad", 1.0, Dim::NONE),
    u("deg", std::f64::consts::PI / 180.0, Dim::NONE),
    u("Hz", 1.0, Dim::FREQUENCY),
    u("kHz", 1e3, Dim::FREQUENCY),
    u("MHz", 1e6, Dim::FREQUENCY),
    u("mph", 0.44704, Dim::VELOCITY),
    u("gn", STANDARD_GRAVITY, Dim::ACCELERATION),
];

/// Looks a unit name up.
pub fn unit(name: &str) -> Option<&'static UnitDef> {
    UNITS.iter().find(|u| u.name == name)
}

/// The factor to SI and the dimension of a unit written as factors with powers.
pub fn resolve(factors: &[(String, i32)]) -> Result<(f64, Dim), String> {
    let mut factor = 1.0;
    let mut d = Dim::NONE;
    for (name, power) in factors {
        let def = unit(name).ok_or_else(|| name.clone())?;
        factor *= def.factor.powi(*power);
        d = def.dim.pow(*power).and_then(|p| d.times(p)).ok_or_else(|| name.clone())?;
    }
    Ok((factor, d))
}

/// `kg^a*m^b/s^c` from the exponents of `dim`, each positive one written `NAME` + `power(e)`
/// (`power` of the exponent's size): the one notation of [`Dim::si_unit`] and
/// [`HalfDim::si_unit`].
fn base_units(dim: Dim, power: impl Fn(i8) -> String) -> String {
    let mut num = Vec::new();
    let mut den = Vec::new();
    for (name, e) in [("kg", dim.mass), ("m", dim.length), ("s", dim.time)] {
        match e.cmp(&0) {
            std::cmp::Ordering::Greater => num.push(format!("{name}{}", power(e))),
            std::cmp::Ordering::Less => den.push(format!("{name}{}", power(-e))),
            std::cmp::Ordering::Equal => {}
        }
    }
    let num = if num.is_empty() { "1".to_string() } else { num.join("*") };
    if den.is_empty() { num } else { format!("{num}/{}", den.join("/")) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(text: &[(&str, i32)]) -> (f64, Dim) {
        resolve(&text.iter().map(|(n, p)| (n.to_string(), *p)).collect::<Vec<_>>()).unwrap()
    }

    #[test]
    fn derived_units_have_their_dimensions() {
        assert_eq!(of(&[("N", 1), ("mm", -1)]), (1e3, Dim::STIFFNESS));
        assert_eq!(of(&[("N", 1), ("s", 1), ("m", -1)]), (1.0, Dim::DAMPING));
        assert_eq!(of(&[("m", 1), ("s", -2)]), (1.0, Dim::ACCELERATION));
        let (f, d) = of(&[("km", 1), ("h", -1)]);
        assert!((f - 1.0 / 3.6).abs() < 1e-15);
        assert_eq!(d, Dim::VELOCITY);
        assert_eq!(of(&[("MPa", 1), ("N", -1)]).1, dim(-2, 0, 0));
    }

    #[test]
    fn grammar_and_table_list_the_same_units() {
        let grammar = include_str!("../grammar/stow.pest");
        let rule = grammar.split("unit_name = @{").nth(1).and_then(|r| r.split('}').next()).unwrap();
        let mut in_grammar: Vec<&str> = rule.split('"').skip(1).step_by(2).collect();
        let mut in_table: Vec<&str> = UNITS.iter().map(|u| u.name).collect();
        in_grammar.sort_unstable();
        in_table.sort_unstable();
        assert_eq!(in_grammar, in_table);
    }

    #[test]
    fn half_dimensions_are_held_squared() {
        let root_kg = HalfDim::from_squared(Dim::MASS);
        assert_eq!(root_kg.whole(), None);
        assert_eq!(root_kg.si_unit(), "kg^0.5");
        assert_eq!(HalfDim::from_squared(dim(0, -1, 0)).si_unit(), "1/kg^0.5");
        // Pa/(kg^0.5*m): squared, Pa^2/(kg*m^2).
        let modal_stress = HalfDim::from_squared(dim(-4, 1, -4));
        assert_eq!(modal_stress.describe(), "a quantity in kg^0.5/m^2/s^2");
        assert_eq!(HalfDim::from_squared(dim(0, 3, 0)).si_unit(), "kg^1.5");
        assert_eq!(HalfDim::of(Dim::STIFFNESS).and_then(HalfDim::whole), Some(Dim::STIFFNESS));
        assert_eq!(HalfDim::of(Dim::FORCE).map(HalfDim::describe).as_deref(), Some("a force (N)"));
        assert_eq!(HalfDim::of(dim(100, 0, 0)), None);
    }

    #[test]
    fn descriptions_name_the_quantity() {
        assert_eq!(Dim::STIFFNESS.describe(), "a stiffness (N/m)");
        assert_eq!(dim(2, 1, -1).describe(), "a quantity in kg*m^2/s");
        assert_eq!(Dim::NONE.describe(), "a plain number");
    }
}
