//! Mounts: where a shelf sits on its vehicle (position, normal, the frame's forward axis)
//! and the structure under the cargo: a rigid shelf, a flexible one, or the box's modes from
//! a modal data file (docs/physics.md §7).

use crate::diag::{Diagnostic, Problem, Span};
use crate::expr::{ExprId, Func1, Func2};
use crate::sema::Checker;
use crate::sema::eval::Scope;
use crate::sema::model::Props;
use crate::sema::scenario::*;
use crate::sema::value::Value;
use crate::syntax::ast;
use crate::units::Dim;

/// A mount's `forward` axis (hull x unless given), kept until a 3-D cargo builds the frame.
#[derive(Debug, Clone, Copy)]
pub(in crate::sema) struct MountForward {
    /// The axis, hull axes (not normalised).
    forward: [ExprId; 3],
    /// Where it is written (the mount, when not).
    span: Span,
    /// Whether the model gives it.
    given: bool,
}

impl Checker<'_> {
    pub(super) fn mount(
        &mut self,
        scope: &Scope,
        name: &ast::Ident,
        vehicle: usize,
        body: &ast::Block,
        span: Span,
    ) -> Mount {
        let mut props = self.props(
            scope,
            body,
            "mount",
            &["at", "normal", "roll", "pitch", "forward", "shelf", "structure"],
        );
        let zero = self.pool.constant(0.0, body.span);
        let one = self.pool.constant(1.0, body.span);
        let at = match props.take("at") {
            Some((v, s)) => {
                self.param_vector3(v, s, "the position of a mount", Dim::LENGTH).unwrap_or([zero; 3])
            }
            None => {
                self.missing_property(&props, "mount", "at");
                [zero; 3]
            }
        };
        let normal = self.mount_normal(&mut props, &name.name);
        let forward_given = props.take("forward");
        let forward_span = forward_given.as_ref().map(|(_, s)| *s);
        let forward = match forward_given {
            Some((v, s)) => self
                .param_vector3(v, s, "the forward axis of a mount", Dim::NONE)
                .unwrap_or([one, zero, zero]),
            None => [one, zero, zero],
        };
        let structure = props.take("structure");
        let mut e1 = None;
        let shelf = match (props.take("shelf"), structure) {
            (None, None) => Shelf::Rigid,
            (Some((v, s)), None) => self.shelf(v, &name.name, s),
            (None, Some((v, s))) => {
                let frame = self.frame_e1(&name.name, normal, forward, forward_span.unwrap_or(span));
                e1 = Some(frame);
                match self.structure(v, &name.name, frame, s) {
                    Some(structure) => Shelf::Modal(structure),
                    None => {
                        self.unread_structures.insert(self.mounts.len());
                        Shelf::Rigid
                    }
                }
            }
            (Some(_), Some((_, s))) => {
                self.report(
                    Problem::NotAllowedHere {
                        what: "`structure`".into(),
                        place: "a mount that has a `shelf`",
                    },
                    s,
                );
                Shelf::Rigid
            }
        };
        // A 3-D cargo builds the frame from these when it is placed on the mount; a `forward`
        // that nothing uses is refused once every cargo is placed (`unused_forwards`).
        let given = forward_span.is_some();
        self.mount_forwards.push(MountForward { forward, span: forward_span.unwrap_or(span), given });
        Mount { name: name.name.clone(), vehicle, at, normal, shelf, e1, span }
    }

    /// The mount frame's `e1` of mount `m` for a 3-D cargo on it: built once, on first use.
    pub(in crate::sema) fn mount_e1(&mut self, m: usize) -> [ExprId; 3] {
        if let Some(e1) = self.mounts[m].e1 {
            return e1;
        }
        let MountForward { forward, span, .. } = self.mount_forwards[m];
        let (name, normal) = (self.mounts[m].name.clone(), self.mounts[m].normal);
        let e1 = self.frame_e1(&name, normal, forward, span);
        self.mounts[m].e1 = Some(e1);
        e1
    }

    /// Refuses a `forward` on a mount whose frame nothing uses (no modal structure, no 3-D
    /// cargo): it would be silently ignored.
    pub(in crate::sema) fn unused_forwards(&mut self) {
        let unused: Vec<Span> = self
            .mounts
            .iter()
            .zip(&self.mount_forwards)
            .filter(|(m, f)| f.given && m.e1.is_none())
            .map(|(_, f)| f.span)
            .collect();
        for span in unused {
            self.report(
                Problem::NotAllowedHere {
                    what: "`forward`".into(),
                    place: "a mount without a `structure` or a 3-D cargo",
                },
                span,
            );
        }
    }

    /// The shelf normal: `normal = (x, y, z)` normalised, or hull z turned by the angles
    /// `roll` (about hull x) and then `pitch` (about hull y), both right-handed (docs/physics.md
    /// §1): `(sin pitch cos roll, −sin roll, cos pitch cos roll)`. Hull z when neither is
    /// given; both together are refused (E0221), and the normal is then the one given.
    fn mount_normal(&mut self, props: &mut Props, mount: &str) -> [ExprId; 3] {
        let normal = props.take("normal");
        let roll = props.take("roll");
        let pitch = props.take("pitch");
        let zero = self.pool.constant(0.0, props.span);
        let one = self.pool.constant(1.0, props.span);
        // One mistake, one message: at the first angle given, naming every angle given.
        let angles: Vec<(&str, Span)> = [("roll", &roll), ("pitch", &pitch)]
            .into_iter()
            .filter_map(|(angle, given)| given.as_ref().map(|(_, s)| (angle, *s)))
            .collect();
        if let (Some((_, normal_span)), Some(&(_, first))) = (&normal, angles.first()) {
            let angles = angles.iter().map(|(a, _)| (*a).to_string()).collect();
            let diagnostic = Diagnostic::new(Problem::NormalAndAngles { angles }, first)
                .with_related(*normal_span, "the normal is given here");
            self.diags.push(diagnostic);
        }
        if let Some((v, s)) = normal {
            return match self.param_vector3(v, s, "the normal of a mount", Dim::NONE) {
                Some(n) => self.normalised(n, mount, s),
                None => [zero, zero, one],
            };
        }
        let mut angle = |given: Option<(Value, Span)>, context: &str| {
            given.map(|(v, s)| (self.expect_param_expr(v, s, context, Dim::NONE), s))
        };
        let roll = angle(roll, "the roll of a mount");
        let pitch = angle(pitch, "the pitch of a mount");
        if roll.is_none() && pitch.is_none() {
            return [zero, zero, one];
        }
        // An angle in error (reported) stands as 0, so that the other one is still checked.
        let roll_span = roll.map_or(props.span, |(_, s)| s);
        let pitch_span = pitch.map_or(props.span, |(_, s)| s);
        let roll = roll.and_then(|(e, _)| e).unwrap_or(zero);
        let pitch = pitch.and_then(|(e, _)| e).unwrap_or(zero);
        let pool = &mut self.pool;
        let (sin_roll, cos_roll) =
            (pool.unary(Func1::Sin, roll, roll_span), pool.unary(Func1::Cos, roll, roll_span));
        let sin_pitch = pool.unary(Func1::Sin, pitch, pitch_span);
        let cos_pitch = pool.unary(Func1::Cos, pitch, pitch_span);
        let span = roll_span.to(pitch_span);
        [
            pool.mul(sin_pitch, cos_roll, span),
            pool.neg(sin_roll, roll_span),
            pool.mul(cos_pitch, cos_roll, span),
        ]
    }

    /// The mount frame's `e1` (docs/physics.md §7): `forward` less its part along the unit
    /// `normal`, normalised. Parallel to the normal (relative to `forward`'s length, below
    /// 1e-9) is refused now when both are known, and by a constraint for a study otherwise.
    fn frame_e1(
        &mut self,
        mount: &str,
        normal: [ExprId; 3],
        forward: [ExprId; 3],
        span: Span,
    ) -> [ExprId; 3] {
        let pool = &mut self.pool;
        // Divided by its largest component first, so that neither a tiny nor a huge `forward`
        // under- or overflows its squares.
        let sizes = forward.map(|c| pool.unary(Func1::Abs, c, span));
        let largest = pool.binary(Func2::Max, sizes[0], sizes[1], span);
        let largest = pool.binary(Func2::Max, largest, sizes[2], span);
        let forward = forward.map(|c| pool.div(c, largest, span));
        let mut along = pool.mul(forward[0], normal[0], span);
        for i in 1..3 {
            let p = pool.mul(forward[i], normal[i], span);
            along = pool.add(along, p, span);
        }
        let across: Vec<ExprId> = (0..3)
            .map(|i| {
                let part = pool.mul(along, normal[i], span);
                pool.sub(forward[i], part, span)
            })
            .collect();
        let square = |pool: &mut crate::expr::ExprPool, v: &[ExprId]| {
            let mut sum = pool.mul(v[0], v[0], span);
            for &c in &v[1..] {
                let p = pool.mul(c, c, span);
                sum = pool.add(sum, p, span);
            }
            sum
        };
        let across_sq = square(pool, &across);
        let forward_sq = square(pool, &forward);
        let across_len = pool.unary(Func1::Sqrt, across_sq, span);
        let forward_len = pool.unary(Func1::Sqrt, forward_sq, span);
        // The part across, relative to forward's length, less 1e-9: positive when usable.
        let ratio = pool.div(across_len, forward_len, span);
        let tolerance = pool.constant(PARALLEL_TOLERANCE, span);
        let margin = pool.sub(ratio, tolerance, span);
        match self.eval_now(margin) {
            Some(v) if v.is_nan() || v <= 0.0 => {
                self.report(Problem::ParallelForward { mount: mount.to_string() }, span);
                let one = self.pool.constant(1.0, span);
                let zero = self.pool.constant(0.0, span);
                return [one, zero, zero];
            }
            Some(_) => {}
            None => self.constraints.push(Constraint {
                value: margin,
                rule: Rule::Positive,
                what: format!(
                    "the part of the `forward` of mount `{mount}` across its normal, less 1e-9 of its length"
                ),
                span,
            }),
        }
        let pool = &mut self.pool;
        [0, 1, 2].map(|i| pool.div(across[i], across_len, span))
    }

    /// `structure = modal("modes.csv")` or `modal("modes.csv", damping = 0.02)`: the box's
    /// modes from its data file (`data::modal`), with an optional damping ratio for every mode.
    fn structure(&mut self, v: Value, mount: &str, e1: [ExprId; 3], span: Span) -> Option<ModalStructure> {
        let (name, args) = match v {
            Value::Call { name, args } => (name, args),
            Value::Error => return None,
            other => {
                self.type_mismatch("a structure", "`modal(\"modes.csv\")`", &other, span);
                return None;
            }
        };
        if name != "modal" {
            let suggestion = crate::diag::suggest(&name, ["modal"]);
            self.report(Problem::UnknownFunction { name, suggestion }, span);
            return None;
        }
        let mut a = self.call_props("modal", &["file", "damping"], args, span);
        let file = match a.take("file") {
            Some((Value::Str(path), _)) => path,
            Some((Value::Error, _)) => return None,
            Some((other, s)) => {
                self.type_mismatch("the modal data file", "a file name in quotes", &other, s);
                return None;
            }
            None => {
                self.report(Problem::MissingArgument { callee: "modal".into(), name: "file".into() }, span);
                return None;
            }
        };
        let damping = match a.take("damping") {
            None => None,
            Some((v, s)) => {
                let d = self.expect_param_expr(v, s, "the damping ratio of a modal structure", Dim::NONE)?;
                let what = format!("the damping ratio of the structure of mount `{mount}`");
                self.constrain(d, Rule::Fraction, &what, s);
                Some(d)
            }
        };
        let bytes = self.data_file(&file, span)?;
        let data = match crate::data::modal::read(&bytes, &file) {
            Ok(data) => data,
            Err(error) => {
                let message = error.located().to_string();
                self.report(Problem::DataFile { path: file, message }, span);
                return None;
            }
        };
        let modes = data
            .modes
            .into_iter()
            .map(|m| StructureMode {
                label: m.label,
                omega: std::f64::consts::TAU * m.frequency,
                damping: damping.unwrap_or_else(|| self.pool.constant(m.damping, span)),
                participation: m.participation,
            })
            .collect();
        let shapes =
            |v: Vec<crate::data::modal::ModalShape>| v.into_iter().map(|s| (s.name, s.values)).collect();
        Some(ModalStructure {
            file,
            e1,
            modes,
            damping,
            points: shapes(data.points),
            hotspots: shapes(data.hotspots),
            span,
        })
    }

    /// The normal divided by its length; reports a zero vector. The components are first
    /// divided by the largest of their sizes, so that a normal such as `(1e300, 1e300, 0)`
    /// does not overflow to an infinite length (and a normal of zeros).
    fn normalised(&mut self, n: [ExprId; 3], mount: &str, span: Span) -> [ExprId; 3] {
        let sizes = n.map(|c| self.pool.unary(Func1::Abs, c, span));
        let largest = self.pool.binary(Func2::Max, sizes[0], sizes[1], span);
        let largest = self.pool.binary(Func2::Max, largest, sizes[2], span);
        if let Some(v) = self.eval_now(largest)
            && v == 0.0
        {
            self.report(Problem::ZeroNormal, span);
            let zero = self.pool.constant(0.0, span);
            let one = self.pool.constant(1.0, span);
            return [zero, zero, one];
        }
        // A normal that a parameter vector of a study makes zero is refused there.
        self.constraints.push(Constraint {
            value: largest,
            rule: Rule::Positive,
            what: format!("the length of the normal of mount `{mount}`"),
            span,
        });
        let scaled = n.map(|c| self.pool.div(c, largest, span));
        let squares: Vec<ExprId> = scaled.iter().map(|&c| self.pool.mul(c, c, span)).collect();
        let sum = self.pool.add(squares[0], squares[1], span);
        let sum = self.pool.add(sum, squares[2], span);
        let norm = self.pool.unary(Func1::Sqrt, sum, span);
        scaled.map(|c| self.pool.div(c, norm, span))
    }

    fn shelf(&mut self, v: Value, mount: &str, span: Span) -> Shelf {
        let (name, args) = match v {
            Value::Symbol(s) => (s, Vec::new()),
            Value::Call { name, args } => (name, args),
            Value::Error => return Shelf::Rigid,
            other => {
                self.type_mismatch("a shelf", "`rigid` or `flexible(...)`", &other, span);
                return Shelf::Rigid;
            }
        };
        match name.as_str() {
            "rigid" => Shelf::Rigid,
            "flexible" => {
                let mut a = self.call_props("flexible", &["mass", "stiffness", "damping"], args, span);
                let mass = self.num_prop(&mut a, "mass", "flexible shelf", Dim::MASS, None);
                let stiffness = self.num_prop(&mut a, "stiffness", "flexible shelf", Dim::STIFFNESS, None);
                let damping = self.num_prop(&mut a, "damping", "flexible shelf", Dim::DAMPING, Some(0.0));
                match (mass, stiffness, damping) {
                    (Some(mass), Some(stiffness), Some(damping)) => {
                        let of = format!("the flexible shelf of mount `{mount}`");
                        self.constrain(mass, Rule::Positive, &format!("the mass of {of}"), span);
                        self.constrain(stiffness, Rule::Positive, &format!("the stiffness of {of}"), span);
                        self.constrain(damping, Rule::NonNegative, &format!("the damping of {of}"), span);
                        Shelf::Flexible { mass, stiffness, damping, span }
                    }
                    _ => Shelf::Rigid,
                }
            }
            other => {
                self.report(
                    Problem::UnknownChoice {
                        property: "shelf".into(),
                        found: other.to_string(),
                        choices: vec!["rigid", "flexible"],
                    },
                    span,
                );
                Shelf::Rigid
            }
        }
    }
}

/// `forward` below 1e-9 of its length across the normal is parallel to it.
const PARALLEL_TOLERANCE: f64 = 1e-9;
