//! The parameter specifications of `stow fit` and `stow sweep`, as written on the command
//! line, resolved against a compiled system:
//!
//! - a fitted parameter, `NAME` or `NAME=LO..HI` (bounds);
//! - a grid axis, `NAME=LO..HI:N` (`N` values from `LO` to `HI`, both included, evenly
//!   spaced);
//! - a sampled parameter, `NAME=normal(MEAN, SD)` or `NAME=uniform(LO, HI)`.
//!
//! Values carry units as `--set` takes them (`50 kN/m`, `2000 N*s/m`, `0.4`). The name is a
//! runtime parameter of the system: a top-level `param` or a model argument (`bag.k`), not a
//! structural one (an array length), since a sweep or a fit reuses one compiled system.

use std::fmt;

use super::fit::{Bounds, FitParameter};
use super::sample::Distribution;
use crate::expr::Node;
use crate::ir::System;
use crate::spec::Rule;
use crate::units::Dim;

/// A runtime parameter named on the command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Its full name.
    pub name: String,
    /// Its index in the parameter vector.
    pub index: usize,
    /// Its dimension.
    pub dim: Dim,
    /// Its value in the compiled system (after `--set`).
    pub value: f64,
}

impl Target {
    /// Its SI unit as authors write it (`N/m`), empty for a plain number.
    pub fn unit(&self) -> String {
        if self.dim.is_none() { String::new() } else { self.dim.si_unit() }
    }
}

/// A grid axis of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    /// The parameter.
    pub target: Target,
    /// Its values, in order.
    pub values: Vec<f64>,
}

/// A sampled parameter of a Monte Carlo sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleAxis {
    /// The parameter.
    pub target: Target,
    /// What it is drawn from.
    pub distribution: Distribution,
}

/// A specification that cannot be used.
#[derive(Debug, Clone, PartialEq)]
pub enum SpecError {
    /// Not of the form the option takes.
    Form {
        /// The text.
        text: String,
        /// The form expected.
        expected: &'static str,
    },
    /// No runtime parameter has this name.
    Unknown {
        /// The name.
        name: String,
        /// The names there are.
        known: Vec<String>,
    },
    /// The parameter sets the model's structure.
    Structural {
        /// The name.
        name: String,
    },
    /// The same parameter named twice.
    Twice {
        /// The name.
        name: String,
    },
    /// A value does not parse, or has the wrong dimension.
    Value {
        /// The parameter.
        name: String,
        /// The value as written.
        text: String,
        /// Why.
        reason: String,
    },
    /// A grid axis's count is not a whole number of at least 1.
    Count {
        /// The parameter.
        name: String,
        /// The count as written.
        text: String,
    },
    /// A range or distribution whose numbers cannot be used.
    Range {
        /// The parameter.
        name: String,
        /// What is wrong.
        reason: String,
    },
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpecError::Form { text, expected } => write!(f, "`{text}` must have the form {expected}"),
            SpecError::Unknown { name, known } if known.is_empty() => {
                write!(f, "`{name}` is not a parameter: this scenario has no runtime parameters")
            }
            SpecError::Unknown { name, known } => {
                write!(f, "`{name}` is not a runtime parameter; the scenario has: {}", known.join(", "))
            }
            SpecError::Structural { name } => write!(
                f,
                "`{name}` sets the structure of the model (an array length or a loop bound): it cannot vary in one compiled scenario; run once per value with `--set {name}=...`"
            ),
            SpecError::Twice { name } => write!(f, "`{name}` is named twice"),
            SpecError::Value { name, text, reason } => write!(f, "the value `{text}` of `{name}`: {reason}"),
            SpecError::Count { name, text } => {
                write!(f, "the count `{text}` of `{name}` must be a whole number from 1 to {MAX_AXIS_VALUES}")
            }
            SpecError::Range { name, reason } => write!(f, "`{name}`: {reason}"),
        }
    }
}

/// Finds a runtime parameter by name.
pub fn target(system: &System, name: &str) -> Result<Target, SpecError> {
    let name = name.trim();
    let Some(index) = system.param_index(name) else {
        let known = system.params.iter().filter(|p| !p.structural).map(|p| p.name.clone()).collect();
        return Err(SpecError::Unknown { name: name.to_string(), known });
    };
    let def = &system.params[index];
    if def.structural {
        return Err(SpecError::Structural { name: name.to_string() });
    }
    Ok(Target { name: name.to_string(), index, dim: def.dim, value: def.value })
}

/// Parses a value of the target's dimension, with its unit as `--set` takes it.
pub fn value(target: &Target, text: &str) -> Result<f64, SpecError> {
    let text = text.trim();
    match crate::sema::constant(text, target.dim) {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(SpecError::Value {
            name: target.name.clone(),
            text: text.into(),
            reason: format!("{v} is not finite"),
        }),
        Err(reason) => Err(SpecError::Value { name: target.name.clone(), text: text.into(), reason }),
    }
}

/// Splits `LO..HI`.
fn range(target: &Target, text: &str, expected: &'static str) -> Result<(f64, f64), SpecError> {
    let (lo, hi) = text.split_once("..").ok_or(SpecError::Form { text: text.into(), expected })?;
    Ok((value(target, lo)?, value(target, hi)?))
}

fn check_twice<'a>(names: impl Iterator<Item = &'a str>) -> Result<(), SpecError> {
    let mut seen: Vec<&str> = Vec::new();
    for n in names {
        if seen.contains(&n) {
            return Err(SpecError::Twice { name: n.to_string() });
        }
        seen.push(n);
    }
    Ok(())
}

/// Parses the fitted parameters: `NAME` or `NAME=LO..HI`, each starting from its value in
/// the compiled system.
pub fn fit_parameters(system: &System, specs: &[String]) -> Result<Vec<(Target, FitParameter)>, SpecError> {
    const FORM: &str = "NAME or NAME=LO..HI";
    let mut out = Vec::with_capacity(specs.len());
    for spec in specs {
        let (name, bounds) = match spec.split_once('=') {
            Some((name, bounds)) => (name, Some(bounds)),
            None => (spec.as_str(), None),
        };
        let t = target(system, name)?;
        let bounds = match bounds {
            // A parameter that must lie in [0, 1] (a restitution) is searched inside it;
            // any other is searched over the positive numbers.
            None if is_unit_interval(system, t.index) => Bounds::Interval { lo: 0.0, hi: 1.0 },
            None => Bounds::Positive,
            Some(text) => {
                let (lo, hi) = range(&t, text, FORM)?;
                if lo >= hi {
                    return Err(SpecError::Range {
                        name: t.name.clone(),
                        reason: format!("the lower bound {lo} must be below the upper bound {hi}"),
                    });
                }
                Bounds::Interval { lo, hi }
            }
        };
        let parameter = FitParameter { name: t.name.clone(), start: t.value, bounds };
        out.push((t, parameter));
    }
    check_twice(out.iter().map(|(t, _)| t.name.as_str()))?;
    Ok(out)
}

/// Whether the model constrains parameter `index` itself to `[0, 1]`.
fn is_unit_interval(system: &System, index: usize) -> bool {
    system
        .constraints
        .iter()
        .any(|c| c.rule == Rule::UnitInterval && system.pool.node(c.value) == Node::Param(index as u32))
}

/// The most values of one grid axis: a sweep runs at most a million variants.
pub const MAX_AXIS_VALUES: usize = 1_000_000;

/// Parses a grid axis `NAME=LO..HI:N`.
pub fn grid_axis(system: &System, spec: &str) -> Result<GridAxis, SpecError> {
    const FORM: &str = "NAME=LO..HI:N";
    let form = || SpecError::Form { text: spec.into(), expected: FORM };
    let (name, rest) = spec.split_once('=').ok_or_else(form)?;
    let (range_text, count_text) = rest.rsplit_once(':').ok_or_else(form)?;
    let t = target(system, name)?;
    let (lo, hi) = range(&t, range_text, FORM)?;
    // An axis longer than a study may be is refused here, before its values are built.
    let count: usize = match count_text.trim().parse() {
        Ok(n) if (1..=MAX_AXIS_VALUES).contains(&n) => n,
        _ => return Err(SpecError::Count { name: t.name.clone(), text: count_text.trim().into() }),
    };
    let values = if count == 1 {
        // One value is a range of one point: `LO..HI:1` with two ends would drop `HI`
        // unseen.
        if lo != hi {
            return Err(SpecError::Range {
                name: t.name.clone(),
                reason: format!(
                    "one value (`:1`) needs equal ends, not {lo} and {hi}; give a count of 2 or more"
                ),
            });
        }
        vec![lo]
    } else {
        // The last value is `hi` exactly, not `lo + (hi - lo)` rounded.
        (0..count)
            // Weighted ends rather than `lo + (hi − lo) x`: `hi − lo` overflows for ends of
            // opposite signs near the largest numbers.
            .map(|i| {
                let x = i as f64 / (count - 1) as f64;
                if i + 1 == count { hi } else { lo * (1.0 - x) + hi * x }
            })
            .collect()
    };
    Ok(GridAxis { target: t, values })
}

/// Parses a sampled parameter `NAME=normal(MEAN, SD)` or `NAME=uniform(LO, HI)`.
pub fn sample_axis(system: &System, spec: &str) -> Result<SampleAxis, SpecError> {
    const FORM: &str = "NAME=normal(MEAN, SD) or NAME=uniform(LO, HI)";
    let form = || SpecError::Form { text: spec.into(), expected: FORM };
    let (name, rest) = spec.split_once('=').ok_or_else(form)?;
    let rest = rest.trim();
    let (kind, arguments) = rest.split_once('(').ok_or_else(form)?;
    let arguments = arguments.strip_suffix(')').ok_or_else(form)?;
    let (a, b) = arguments.split_once(',').ok_or_else(form)?;
    let make = match kind.trim() {
        "normal" => Distribution::normal,
        "uniform" => Distribution::uniform,
        _ => return Err(form()),
    };
    let t = target(system, name)?;
    let (a, b) = (value(&t, a)?, value(&t, b)?);
    let distribution = make(a, b).map_err(|reason| SpecError::Range { name: t.name.clone(), reason })?;
    Ok(SampleAxis { target: t, distribution })
}

/// Parses grid axes and checks no parameter is named twice.
pub fn grid_axes(system: &System, specs: &[String]) -> Result<Vec<GridAxis>, SpecError> {
    let axes = specs.iter().map(|s| grid_axis(system, s)).collect::<Result<Vec<_>, _>>()?;
    check_twice(axes.iter().map(|a| a.target.name.as_str()))?;
    Ok(axes)
}

/// Parses sampled parameters and checks no parameter is named twice.
pub fn sample_axes(system: &System, specs: &[String]) -> Result<Vec<SampleAxis>, SpecError> {
    let axes = specs.iter().map(|s| sample_axis(system, s)).collect::<Result<Vec<_>, _>>()?;
    check_twice(axes.iter().map(|a| a.target.name.as_str()))?;
    Ok(axes)
}
