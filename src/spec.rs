//! The specifications a checked scenario hands on to the system and the run: the runtime
//! parameters and the physical constraints on them, the hull motions, the integrator's
//! settings and the fatigue blocks. Below both the checker (which builds them) and the IR,
//! the run and the studies (which use them), so that those depend on the checker only
//! through `ir::lower`.

use std::path::PathBuf;

use crate::diag::{Problem, Span};
use crate::expr::ExprId;
use crate::units::Dim;

/// A physical constraint on a value that depends on runtime parameters.
///
/// The checker evaluates it on the values it compiles with; `sweep`, `fit` and Monte Carlo
/// samples evaluate the same list for each parameter vector, so a value is refused with the
/// same words wherever it comes from.
#[derive(Debug, Clone)]
pub struct Constraint {
    /// The constrained value, over parameters only.
    pub value: ExprId,
    /// What it must satisfy.
    pub rule: Rule,
    /// What it is, as a message names it: "the damping of contact `floor` of `bag`".
    pub what: String,
    /// Where the value is written.
    pub span: Span,
}

/// What a constrained value must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rule {
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
    /// In `[0, 1]` (a restitution).
    UnitInterval,
    /// `< 0` (a strain-life exponent).
    Negative,
    /// In `[0, 1)` (a damping ratio).
    Fraction,
}

impl Constraint {
    /// The problem with `value`, if it breaks the rule. A value that is not finite breaks
    /// every rule.
    pub fn violation(&self, value: f64) -> Option<Problem> {
        let what = self.what.clone();
        if !value.is_finite() {
            return Some(Problem::NonFinite { what });
        }
        let text = crate::diag::number(value);
        match self.rule {
            Rule::Positive if value <= 0.0 => Some(Problem::NotPositive { what, value: text }),
            Rule::NonNegative if value < 0.0 => Some(Problem::Negative { what, value: text }),
            Rule::UnitInterval if !(0.0..=1.0).contains(&value) => {
                Some(Problem::OutsideRange { what, value: text, range: "[0, 1]" })
            }
            Rule::Negative if value >= 0.0 => Some(Problem::NotNegativeExponent { what, value: text }),
            Rule::Fraction if !(0.0..1.0).contains(&value) => {
                Some(Problem::OutsideRange { what, value: text, range: "[0, 1)" })
            }
            _ => None,
        }
    }
}

/// A runtime parameter: a top-level `param` or a cargo's model argument.
#[derive(Debug, Clone)]
pub struct ParamDef {
    /// Its full name: `height`, `bag.ratio`.
    pub name: String,
    /// Its dimension.
    pub dim: Dim,
    /// Its value as an expression of earlier parameters (a default may refer to another).
    pub init: ExprId,
    /// Its value in this compilation.
    pub value: f64,
    /// Whether the model's structure depends on it (an array length): changing it needs a
    /// recompilation, not just a new parameter vector.
    pub structural: bool,
    /// Where it is declared.
    pub span: Span,
}

/// Where a hull's motion comes from, with every option resolved to SI.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionSpec {
    /// At rest under gravity `g` (m/s²).
    Stationary {
        /// The gravity, m/s².
        g: f64,
    },
    /// A table read from a file.
    Table(TableSpec),
    /// A synthetic ISO 8608 course.
    Course(CourseSpec),
}

/// The layouts a motion table may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// `t,fx,fy,fz,wx,wy,wz[,alpha_x,alpha_y,alpha_z]` in SI, hull axes.
    Canonical,
    /// An IMU log: time, gyro, accelerometer.
    Imu,
    /// Multibody output: time, inertial acceleration, orientation, body rates.
    Kinematics,
}

/// `table("file.csv", ...)`.
#[derive(Debug, Clone, PartialEq)]
pub struct TableSpec {
    /// The file, resolved against the model file's folder.
    pub path: PathBuf,
    /// The path as written.
    pub written: String,
    /// The layout.
    pub format: TableFormat,
    /// Column-name overrides: (channel, column name).
    pub columns: Vec<(String, String)>,
    /// Unit factors to SI per channel: (channel, factor).
    pub units: Vec<(String, f64)>,
    /// Offset from the IMU to the centre of mass, m.
    pub offset: [f64; 3],
    /// Number of back-to-back repetitions.
    pub repeat: u32,
    /// Start of the window, s.
    pub from: Option<f64>,
    /// End of the window, s.
    pub to: Option<f64>,
    /// Severity scale.
    pub scale: f64,
    /// The spike detector's threshold in robust standard deviations (`None`: off).
    pub spike_threshold: Option<f64>,
    /// Where it is written.
    pub span: Span,
}

/// `course(class = E, speed = 21 mph, length = 300 m, seed = 1)`.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseSpec {
    /// ISO 8608 class letter, `A` to `H`.
    pub class: char,
    /// Speed, m/s.
    pub speed: f64,
    /// Length, m.
    pub length: f64,
    /// Random seed.
    pub seed: u64,
    /// Output sample rate, Hz.
    pub sample_rate: f64,
    /// Where it is written.
    pub span: Span,
}

/// When to stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Until {
    /// At this time, s.
    Time(f64),
    /// At the end of the hull motion table.
    End,
}

/// `simulate { method = ... }`: the integration method, or `auto` to let the run choose it by
/// the model's stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MethodChoice {
    /// The explicit method unless the model's fastest motion would hold its step well below
    /// the step the hull motion's samples allow (docs/physics.md §10).
    #[default]
    Auto,
    /// Dormand–Prince 5(4).
    Explicit,
    /// Rodas4.
    Implicit,
}

/// The integrator settings of `simulate { }`.
#[derive(Debug, Clone)]
pub struct Simulate {
    /// When to stop.
    pub until: Until,
    /// Output sample interval, s.
    pub sample_dt: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step, s (infinite when not set).
    pub max_step: f64,
    /// Which integration method, or how to choose it.
    pub method: MethodChoice,
    /// Where it is declared (the file start when there is no block).
    pub span: Span,
}

/// The strain-life or stress-life constants of a material, as parameter expressions.
#[derive(Debug, Clone)]
pub struct MaterialDef {
    /// How it was written: `steel_uml(uts = 300 MPa)`.
    pub written: String,
    /// Young's modulus, Pa.
    pub modulus: ExprId,
    /// Fatigue strength coefficient σ'f, Pa.
    pub sigma_f: ExprId,
    /// Fatigue strength exponent b.
    pub b: ExprId,
    /// Fatigue ductility coefficient ε'f.
    pub eps_f: ExprId,
    /// Fatigue ductility exponent c.
    pub c: ExprId,
    /// Cyclic strength coefficient K', Pa.
    pub k_cyclic: ExprId,
    /// Cyclic strain-hardening exponent n'.
    pub n_cyclic: ExprId,
    /// Endurance life, cycles.
    pub endurance: ExprId,
    /// Where it is written.
    pub span: Span,
}

/// Mean-stress correction of the strain-life method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeanStress {
    /// None.
    None,
    /// Morrow.
    Morrow,
    /// Smith–Watson–Topper.
    Swt,
}

/// The damage method of a fatigue block.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// `strain_life(mean = ..., notch = ...)`.
    StrainLife {
        /// Mean-stress correction.
        mean: MeanStress,
        /// `notch = neuber` (the default): the stress is elastic, Neuber's rule gives the
        /// local values; `false` for `notch = none`, the stress is the local stress.
        neuber: bool,
    },
    /// `stress_life(s_d = ..., n_d = ..., k = ..., k2 = ...)`: a Basquin curve, stress in Pa.
    StressLife {
        /// Endurance amplitude, Pa.
        s_d: f64,
        /// Endurance life, cycles.
        n_d: f64,
        /// Slope above the knee.
        k: f64,
        /// Slope below the knee (infinite: a cut-off).
        k2: f64,
    },
    /// `pseudo_damage(m = 5)`: Σ n·ΔSᵐ.
    PseudoDamage {
        /// The exponent.
        m: f64,
    },
}

/// How a fatigue block counts the residue of its history (docs/physics.md §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResidueRule {
    /// The history is one pass of a repeated sequence: counted as repeating (ASTM E1049
    /// §5.4.5; the second pass of the local path), so its largest loop closes once per pass.
    Repeat,
    /// Half cycles at the ends (one pass).
    Half,
    /// The residue is dropped.
    Discard,
}

/// Miner's rule variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Miner {
    /// Every cycle counts.
    Elementary,
    /// Cycles below the endurance do no damage.
    Original,
}

/// One load case of a fatigue block.
#[derive(Debug, Clone)]
pub struct FatigueCase {
    /// Its name.
    pub name: String,
    /// Its elastic stress history per hot spot (one entry without hot spots), Pa.
    pub stress: Vec<ExprId>,
    /// Where it is declared.
    pub span: Span,
}

/// `fatigue NAME { ... }`.
#[derive(Debug, Clone)]
pub struct FatigueBlock {
    /// Its name.
    pub name: String,
    /// The material (absent for `pseudo_damage` and `stress_life`).
    pub material: Option<MaterialDef>,
    /// The method.
    pub method: Method,
    /// Miner's rule variant.
    pub miner: Miner,
    /// The hot spot names (one unnamed entry when there is no table).
    pub locations: Vec<String>,
    /// The load cases, first the reference.
    pub cases: Vec<FatigueCase>,
    /// Repetitions of the segment in one duty cycle.
    pub repeats: f64,
    /// How the history's residue is counted.
    pub residue: ResidueRule,
    /// The safety factor range on life.
    pub safety: Option<(f64, f64)>,
    /// Where it is declared.
    pub span: Span,
}
