//! The `simulate` block: `until` (a time, or the end of the motion table), the sample
//! interval, and the integrator's method, tolerances and largest step, with the ranges the
//! integrator can honour (refused outside, warned about where results stop being
//! trustworthy). There must be exactly one.

use crate::diag::{Problem, Span};
use crate::sema::eval::Scope;
use crate::sema::scenario::*;
use crate::sema::value::Value;
use crate::sema::{Checker, Loaded};
use crate::syntax::ast::{self, ItemKind};
use crate::units::Dim;

impl Checker<'_> {
    pub(super) fn simulate(&mut self, scope: &Scope, items: &[ast::Item], root: &Loaded) -> Option<Simulate> {
        let mut blocks = items.iter().filter_map(|i| match &i.kind {
            ItemKind::Simulate { body } => Some((body, i.span)),
            _ => None,
        });
        let Some((body, _)) = blocks.next() else {
            self.report(Problem::MissingItem { what: "`simulate` block" }, Span::new(root.file, 0..0));
            return None;
        };
        for (_, extra) in blocks {
            self.report(Problem::SecondSimulate, extra);
        }
        let mut props = self.props(
            scope,
            body,
            "simulate block",
            &["until", "sample", "rtol", "atol", "max_step", "method"],
        );
        // Every property is checked, so one bad value does not hide the next.
        let until = match props.take("until") {
            Some((Value::Symbol(w), _)) if w == "end" => Some(Until::End),
            Some((v, s)) => self.positive_const(&v, s, "`until`", Dim::TIME).map(Until::Time),
            None => {
                self.missing_property(&props, "simulate block", "until");
                None
            }
        };
        let sample_dt = match props.take("sample") {
            None => Some(1e-3),
            Some((v, s)) => match &v {
                Value::Num { dim: Some(d), .. } if *d == Dim::TIME => {
                    self.positive_const(&v, s, "`sample`", Dim::TIME)
                }
                _ => self.positive_const(&v, s, "`sample`", Dim::FREQUENCY).map(|f| 1.0 / f),
            },
        };
        let mut positive = |name: &str, default: f64, what: &'static str, dim: Dim| match props.take(name) {
            None => Some(default),
            Some((v, s)) => self.positive_const(&v, s, what, dim),
        };
        let rtol = positive("rtol", 1e-6, "`rtol`", Dim::NONE);
        let atol = positive("atol", 1e-9, "`atol`", Dim::NONE);
        let max_step = positive("max_step", f64::INFINITY, "`max_step`", Dim::TIME);
        let method = match props.take("method") {
            None => Some(MethodChoice::Auto),
            Some((Value::Symbol(w), _)) if w == "auto" => Some(MethodChoice::Auto),
            Some((Value::Symbol(w), _)) if w == "explicit" => Some(MethodChoice::Explicit),
            Some((Value::Symbol(w), _)) if w == "implicit" => Some(MethodChoice::Implicit),
            Some((Value::Error, _)) => None,
            Some((other, s)) => {
                self.type_mismatch(
                    "the method of the simulate block",
                    "`auto`, `explicit` or `implicit`",
                    &other,
                    s,
                );
                None
            }
        };
        let rtol_span =
            body.properties.iter().find(|p| p.name.name == "rtol").map_or(body.span, |p| p.value.span);
        let atol_span =
            body.properties.iter().find(|p| p.name.name == "atol").map_or(body.span, |p| p.value.span);
        let rtol = rtol.and_then(|r| self.tolerance(r, "`rtol`", RTOL_RANGE, RTOL_WARN, rtol_span));
        let atol = atol.and_then(|a| self.tolerance(a, "`atol`", ATOL_RANGE, ATOL_WARN, atol_span));
        Some(Simulate {
            until: until?,
            sample_dt: sample_dt?,
            rtol: rtol?,
            atol: atol?,
            max_step: max_step?,
            method: method?,
            span: body.span,
        })
    }

    /// A tolerance inside the range the integrator can honour (refused outside it), with a
    /// warning above the value where results stop being trustworthy (a loose tolerance lets
    /// an impact create energy).
    fn tolerance(
        &mut self,
        value: f64,
        what: &str,
        range: (f64, f64),
        warn_above: f64,
        span: Span,
    ) -> Option<f64> {
        let shown = crate::diag::number(value);
        if !(range.0..=range.1).contains(&value) {
            let range = if what == "`rtol`" { "[1e-13, 0.1]" } else { "(0, 1e-3]" };
            self.report(Problem::OutsideRange { what: what.into(), value: shown, range }, span);
            return None;
        }
        if value > warn_above {
            self.report(
                Problem::LooseTolerance {
                    what: what.into(),
                    value: shown,
                    limit: crate::diag::number(warn_above),
                },
                span,
            );
        }
        Some(value)
    }
}

/// The relative tolerances the integrator takes: below 1e-13 the step size underflows
/// against double precision; above 0.1 the result is not a solution.
pub const RTOL_RANGE: (f64, f64) = (1e-13, 0.1);
/// Relative tolerances above this are warned about (W0416).
pub const RTOL_WARN: f64 = 1e-3;
/// The absolute tolerances (m for heights, m/s for velocities) the integrator takes: above
/// 1 mm a contact's whole deflection is within it.
pub const ATOL_RANGE: (f64, f64) = (0.0, 1e-3);
/// Absolute tolerances above this are warned about (W0416): 10 µm, a few percent of a
/// typical cargo's static deflection on its contact.
pub const ATOL_WARN: f64 = 1e-5;
