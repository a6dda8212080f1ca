//! The units of column headers: the language's unit names, combined with `*`, `/`,
//! parentheses and whole or half powers (`MPa/N`, `(N*s)/m`, `N^-1`, `kg^0.5`,
//! `MPa/(t^0.5*mm)`), read to a factor to SI and a dimension.
//!
//! A half power makes a dimension the language has no quantity for (kg^½), so the reader
//! returns a [`HalfDim`], the dimension held as its square. The factor is found the same
//! way: a unit without a half power resolves as the language resolves it
//! (`units::resolve`, so every existing header keeps the bits it had); a unit with one is
//! resolved squared, where every power is whole, and the square root is taken of that
//! factor. [`unit_factor`] is for the columns of a whole dimension and refuses a half one;
//! [`half_unit_factor`] is for modal data. Neither knows what a column means.

use crate::units::{self, Dim, HalfDim};

/// Parentheses nest at most this deep in a header unit (no real unit needs more).
const MAX_NESTING: usize = 8;

/// A power's magnitude is at most this many halves (the exponents are `i8` and a header
/// needs nothing near it).
const MAX_HALVES: i32 = 40;

/// The factor to SI and the dimension of a unit written as in a column header (`MPa/N`,
/// `(N*s)/m`, `m/s^2`, `1/s`, `N^-1`), with the language's units; empty or `-` is a plain
/// number. A unit of a half dimension (`kg^0.5`) is refused: see [`half_unit_factor`].
pub fn unit_factor(text: &str) -> Result<(f64, Dim), String> {
    let (factor, dim) = half_unit_factor(text)?;
    match dim.whole() {
        Some(whole) => Ok((factor, whole)),
        None => Err(format!(
            "`{}` is {}, with a half power, which only modal data can have",
            text.trim(),
            dim.describe()
        )),
    }
}

/// The factor to SI and the dimension of a header unit that may have half powers
/// (`kg^0.5`, `MPa/(kg^0.5*m)`, `t^-0.5`); empty or `-` is a plain number.
pub fn half_unit_factor(text: &str) -> Result<(f64, HalfDim), String> {
    let text = text.trim();
    if text.is_empty() || text == "-" {
        return Ok((1.0, HalfDim::NONE));
    }
    let mut parser = Parser { text, at: 0, factors: Vec::new() };
    parser.product(0, 2)?;
    parser.skip_spaces();
    if parser.at < text.len() {
        return Err(parser.unexpected());
    }
    let factors = parser.factors;
    let whole = factors.iter().all(|(_, halves)| halves % 2 == 0);
    let (factor, dim) = if whole {
        let powers: Vec<(String, i32)> =
            factors.iter().map(|(name, halves)| (name.clone(), halves / 2)).collect();
        let (factor, dim) = units::resolve(&powers).map_err(|_| too_large(text))?;
        (factor, HalfDim::of(dim).ok_or_else(|| too_large(text))?)
    } else {
        let (squared, dim) = units::resolve(&factors).map_err(|_| too_large(text))?;
        (squared.sqrt(), HalfDim::from_squared(dim))
    };
    if !factor.is_finite() || factor == 0.0 {
        return Err(too_large(text));
    }
    Ok((factor, dim))
}

/// The factor that converts a header's unit to the SI unit of `dim` (1 without a unit): an
/// error names both when the dimensions differ.
pub fn factor_to(unit: Option<&str>, dim: Dim) -> Result<f64, String> {
    let Some(unit) = unit else { return Ok(1.0) };
    let (factor, found) = unit_factor(unit)?;
    if found != dim {
        return Err(format!("`{unit}` is {}, not {}", found.describe(), dim.describe()));
    }
    Ok(factor)
}

fn too_large(text: &str) -> String {
    format!("the powers of `{text}` are too large")
}

/// A recursive-descent reader of a unit: `product = power (("*" | "/") power)*`,
/// `power = atom ("^" number)?`, `atom = name | "1" | "(" product ")"`. It collects every
/// unit name with its power in halves, the powers of enclosing groups multiplied in.
struct Parser<'a> {
    text: &'a str,
    at: usize,
    factors: Vec<(String, i32)>,
}

impl<'a> Parser<'a> {
    /// Reads a product at nesting `depth`, each factor's power multiplied by `outer`
    /// halves divided by two (the power of the group it is in).
    fn product(&mut self, depth: usize, outer: i32) -> Result<(), String> {
        let mut sign = 1;
        loop {
            self.power(depth, sign * outer)?;
            self.skip_spaces();
            match self.peek() {
                Some('*') => sign = 1,
                Some('/') => sign = -1,
                _ => return Ok(()),
            }
            self.at += 1;
        }
    }

    /// Reads an atom and its power; `outer` as for [`Parser::product`].
    fn power(&mut self, depth: usize, outer: i32) -> Result<(), String> {
        self.skip_spaces();
        let start = self.factors.len();
        let atom_at = self.at;
        match self.peek() {
            Some('(') => {
                if depth == MAX_NESTING {
                    return Err(format!("`{}` nests parentheses too deep", self.text));
                }
                self.at += 1;
                self.product(depth + 1, 2)?;
                self.skip_spaces();
                if self.peek() != Some(')') {
                    return Err(format!("`{}` has a `(` that is not closed", self.text));
                }
                self.at += 1;
            }
            Some(c) if c.is_ascii_alphanumeric() => {
                let word = self.word();
                if word != "1" {
                    if units::unit(word).is_none() {
                        return Err(format!("`{word}` is not a unit"));
                    }
                    self.factors.push((word.to_string(), 2));
                }
            }
            _ => return Err(self.unexpected()),
        }
        self.skip_spaces();
        let halves = if self.peek() == Some('^') {
            self.at += 1;
            self.skip_spaces();
            self.exponent()?
        } else {
            2
        };
        // The atom's factors (each in halves) take its power, then the group's: a half of a
        // half (`(kg^0.5)^0.5`) is no dimension this reader can hold.
        for (_, power) in &mut self.factors[start..] {
            let total = i64::from(*power) * i64::from(halves) * i64::from(outer);
            if total % 4 != 0 {
                return Err(format!(
                    "`{}` has a power finer than a half (at `{}`)",
                    self.text,
                    &self.text[atom_at..self.at]
                ));
            }
            *power = i32::try_from(total / 4)
                .ok()
                .filter(|p| p.abs() <= MAX_HALVES * 2)
                .ok_or_else(|| too_large(self.text))?;
        }
        Ok(())
    }

    /// A power after `^`: a whole or half number (`2`, `-1`, `0.5`, `-1.5`), in halves.
    fn exponent(&mut self) -> Result<i32, String> {
        let start = self.at;
        if self.peek() == Some('-') {
            self.at += 1;
        }
        while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
            self.at += 1;
        }
        let written = &self.text[start..self.at];
        if written.is_empty() {
            return Err(format!("`{}` has a `^` without a power such as `2`, `-1` or `0.5`", self.text));
        }
        let halves = written
            .parse::<f64>()
            .ok()
            .map(|p| p * 2.0)
            .filter(|h| h.fract() == 0.0 && h.abs() <= f64::from(MAX_HALVES));
        match halves {
            // Exact: a whole number of at most MAX_HALVES.
            Some(h) => Ok(h as i32),
            None => Err(format!("`{written}` is not a whole or half power (such as `2`, `-1` or `0.5`)")),
        }
    }

    fn word(&mut self) -> &'a str {
        let start = self.at;
        while self.peek().is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            self.at += 1;
        }
        let text: &'a str = self.text;
        &text[start..self.at]
    }

    fn peek(&self) -> Option<char> {
        self.text[self.at..].chars().next()
    }

    fn skip_spaces(&mut self) {
        while self.peek().is_some_and(|c| c == ' ') {
            self.at += 1;
        }
    }

    fn unexpected(&self) -> String {
        match self.peek() {
            Some(c) => format!(
                "`{}` is not a unit: `{c}` was not expected after `{}`",
                self.text,
                &self.text[..self.at]
            ),
            None => format!("`{}` is not a unit: it ends where a unit was expected", self.text),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative agreement to a few units in the last place.
    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 4.0 * f64::EPSILON * b.abs()
    }

    #[test]
    fn header_units_are_the_languages() {
        assert_eq!(unit_factor("MPa/N").unwrap(), (1e6, Dim { length: -2, mass: 0, time: 0 }));
        assert_eq!(unit_factor("ms").unwrap(), (1e-3, Dim::TIME));
        assert_eq!(unit_factor("1/s").unwrap(), (1.0, Dim::FREQUENCY));
        assert_eq!(unit_factor("").unwrap(), (1.0, Dim::NONE));
        assert_eq!(unit_factor("-").unwrap(), (1.0, Dim::NONE));
        assert!(unit_factor("furlongs").unwrap_err().contains("`furlongs` is not a unit"));
        assert_eq!(factor_to(Some("min"), Dim::TIME).unwrap(), 60.0);
        assert!(factor_to(Some("kg"), Dim::TIME).unwrap_err().contains("a mass"));
        assert_eq!(unit_factor("tonne").unwrap(), (1e3, Dim::MASS));
    }

    #[test]
    fn whole_units_keep_the_bits_the_language_gives_them() {
        for (text, factors) in [
            ("N/mm", vec![("N", 1), ("mm", -1)]),
            ("N*s/m", vec![("N", 1), ("s", 1), ("m", -1)]),
            ("km/h", vec![("km", 1), ("h", -1)]),
            ("m/s^2", vec![("m", 1), ("s", -2)]),
            ("MPa/N", vec![("MPa", 1), ("N", -1)]),
            ("deg/s", vec![("deg", 1), ("s", -1)]),
        ] {
            let factors: Vec<(String, i32)> = factors.into_iter().map(|(n, p)| (n.to_string(), p)).collect();
            assert_eq!(unit_factor(text).unwrap(), units::resolve(&factors).unwrap(), "{text}");
        }
    }

    #[test]
    fn parentheses_and_negative_powers_group_as_written() {
        assert_eq!(unit_factor("(N*s)/m").unwrap(), unit_factor("N*s/m").unwrap());
        assert_eq!(unit_factor("N^-1").unwrap(), (1.0, Dim { length: -1, mass: -1, time: 2 }));
        assert_eq!(unit_factor("1/(N*m)").unwrap().1, Dim { length: -2, mass: -1, time: 2 });
        // `/` binds left to right: m/s/s is m/s^2, m/(s/s) is m.
        assert_eq!(unit_factor("m/s/s").unwrap().1, Dim::ACCELERATION);
        assert_eq!(unit_factor("m/(s/s)").unwrap().1, Dim::LENGTH);
        assert_eq!(unit_factor("(mm)^2").unwrap().1, Dim { length: 2, mass: 0, time: 0 });
        assert!(close(unit_factor("(mm)^2").unwrap().0, 1e-6));
        assert_eq!(unit_factor(" ( kN * mm ) / s ^ 2 ").unwrap().1, Dim { length: 2, mass: 1, time: -4 });
        assert_eq!(unit_factor("kg^0.5*kg^0.5").unwrap(), (1.0, Dim::MASS));
        assert_eq!(unit_factor("(kg^0.5)^2").unwrap(), (1.0, Dim::MASS));
    }

    #[test]
    fn half_powers_are_resolved_squared() {
        let (factor, dim) = half_unit_factor("kg^0.5").unwrap();
        assert_eq!((factor, dim), (1.0, HalfDim::from_squared(Dim::MASS)));
        let (factor, dim) = half_unit_factor("t^0.5").unwrap();
        assert_eq!(factor, 1000f64.sqrt());
        assert_eq!(dim, HalfDim::from_squared(Dim::MASS));
        let (factor, dim) = half_unit_factor("kg^-0.5").unwrap();
        assert_eq!((factor, dim.si_unit()), (1.0, "1/kg^0.5".to_string()));
        assert!(close(half_unit_factor("tonne^-0.5").unwrap().0, 1.0 / 1000f64.sqrt()));
        let modal_stress = HalfDim::from_squared(Dim { length: -4, mass: 1, time: -4 });
        assert_eq!(half_unit_factor("MPa/(kg^0.5*m)").unwrap(), (1e6, modal_stress));
        let (factor, dim) = half_unit_factor("MPa/(t^0.5*mm)").unwrap();
        assert!(close(factor, 1e6 / (1000f64.sqrt() * 1e-3)), "{factor}");
        assert_eq!(dim, modal_stress);
        assert_eq!(half_unit_factor("Pa*kg^-0.5/m").unwrap(), (1.0, modal_stress));
        assert_eq!(
            half_unit_factor("kg^1.5").unwrap().1,
            HalfDim::from_squared(Dim { length: 0, mass: 3, time: 0 })
        );
        assert_eq!(half_unit_factor("N").unwrap(), (1.0, HalfDim::of(Dim::FORCE).unwrap()));
    }

    #[test]
    fn bad_units_say_what_is_wrong() {
        let error = |text: &str| half_unit_factor(text).unwrap_err();
        assert_eq!(error("kg^0.3"), "`0.3` is not a whole or half power (such as `2`, `-1` or `0.5`)");
        assert_eq!(error("kg^x"), "`kg^x` has a `^` without a power such as `2`, `-1` or `0.5`");
        assert_eq!(error("(kg^0.5)^0.5"), "`(kg^0.5)^0.5` has a power finer than a half (at `(kg^0.5)^0.5`)");
        assert_eq!(error("MPa/(kg^0.5*m"), "`MPa/(kg^0.5*m` has a `(` that is not closed");
        assert_eq!(error("kg)"), "`kg)` is not a unit: `)` was not expected after `kg`");
        assert_eq!(error("kg*"), "`kg*` is not a unit: it ends where a unit was expected");
        assert_eq!(error("kg^100"), "`100` is not a whole or half power (such as `2`, `-1` or `0.5`)");
        assert_eq!(
            error("km^20*km^20*km^20*km^20*km^20*km^20*km^20"),
            "the powers of `km^20*km^20*km^20*km^20*km^20*km^20*km^20` are too large"
        );
        assert!(error(&format!("{}kg{}", "(".repeat(20), ")".repeat(20))).contains("too deep"));
        assert_eq!(
            unit_factor("kg^0.5").unwrap_err(),
            "`kg^0.5` is a quantity in kg^0.5, with a half power, which only modal data can have"
        );
        assert_eq!(factor_to(Some("t^0.5"), Dim::MASS).unwrap_err(), unit_factor("t^0.5").unwrap_err());
    }
}
