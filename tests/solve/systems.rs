//! Hand-written hybrid systems and a recording observer for the solver tests and
//! benchmarks: a particle on a rigid shelf (contact spring, or an instantaneous impact
//! law), the two-particle sand bag of docs/physics.md §6 (dropped, or driven by a
//! piecewise-linear specific force), and small systems for single behaviours.
//!
//! The equations follow docs/physics.md §2–§3 for a vertical mount (`c3 = z`, `W² = 0`).
//! Nothing here is used by the library itself.

#![allow(dead_code)]

use stow::solve::{
    Direction, EventRecord, Grid, HybridSystem, Mode, Observer, Options, Problem, SolveError, Stats,
    StepView, Workspace, integrate,
};

/// Standard gravity used by docs/physics.md §6's figures, m/s².
pub const GRAVITY: f64 = 9.81;

/// Mode bit of "contact 0 is in contact".
pub const IN_CONTACT: Mode = Mode::from_bits(1);

/// A recorded event, with owned copies of the states.
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedEvent {
    pub time: f64,
    pub guard_index: usize,
    pub direction: Direction,
    pub mode_before: Mode,
    pub mode_after: Mode,
    pub state_before: Vec<f64>,
    pub state_after: Vec<f64>,
}

/// Records every sample, event and step.
#[derive(Clone, Debug, Default)]
pub struct Recorder {
    pub samples: Vec<(f64, Vec<f64>, Mode)>,
    pub events: Vec<RecordedEvent>,
    pub steps: Vec<(f64, f64)>,
    /// Every call in order: `'s'` sample, `'e'` event, with its time.
    pub sequence: Vec<(char, f64)>,
}

impl Observer for Recorder {
    fn sample(&mut self, t: f64, y: &[f64], mode: &Mode) {
        self.samples.push((t, y.to_vec(), mode.clone()));
        self.sequence.push(('s', t));
    }
    fn event(&mut self, event: &EventRecord<'_>) {
        self.sequence.push(('e', event.time));
        self.events.push(RecordedEvent {
            time: event.time,
            guard_index: event.guard_index,
            direction: event.direction,
            mode_before: event.mode_before.clone(),
            mode_after: event.mode_after.clone(),
            state_before: event.state_before.to_vec(),
            state_after: event.state_after.to_vec(),
        });
    }
    fn step(&mut self, step: &StepView<'_>) {
        self.steps.push((step.t_start, step.t_end));
    }
}

/// Integrate `system` from `t = 0` to `t_end` with a fresh workspace, recording
/// everything.
pub fn run<S: HybridSystem>(
    system: &mut S,
    t_end: f64,
    y_start: &[f64],
    mode_start: impl Into<Mode>,
    breakpoints: &[f64],
    grid: Grid<'_>,
    options: &Options,
) -> (Result<Stats, SolveError>, Recorder) {
    let problem = Problem { t_start: 0.0, t_end, y_start, mode_start: mode_start.into(), breakpoints, grid };
    let mut recorder = Recorder::default();
    let result = integrate(system, &problem, options, &mut Workspace::new(), &mut recorder);
    (result, recorder)
}

/// How a particle meets the shelf.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactLaw {
    /// docs/physics.md §3 `compression_only` contact: spring `stiffness`, damper `damping`,
    /// shelf effective mass `shelf_mass` lumped in contact, touchdown restitution
    /// `restitution` (momentum balance with the shelf).
    Spring { stiffness: f64, damping: f64, shelf_mass: f64, restitution: f64 },
    /// No contact phase: an instantaneous bounce `v⁺ = −e v⁻`, always free.
    Impact { restitution: f64 },
}

/// One particle of mass `mass` above a rigid shelf under gravity. States `[q, v]`;
/// guard 0 is `q` (Falling when free, Rising in contact). With `probe_velocity`, guard
/// 1 is `v`, armed Rising in contact with a reset that changes nothing: its events
/// mark the deepest compression.
#[derive(Clone, Debug)]
pub struct Particle {
    pub mass: f64,
    pub gravity: f64,
    pub law: ContactLaw,
    pub probe_velocity: bool,
}

impl Particle {
    /// Contact force `F_c` of the `compression_only` law (0 when free).
    pub fn contact_force(&self, y: &[f64], mode: &Mode) -> f64 {
        match self.law {
            ContactLaw::Spring { stiffness, damping, .. } if mode.bit(0) => {
                -stiffness * y[0] + (-damping * y[1]).max(0.0)
            }
            _ => 0.0,
        }
    }

    /// Mechanical energy per the free/contact equations (the shelf mass must be 0
    /// for this to be conserved).
    pub fn energy(&self, y: &[f64]) -> f64 {
        let spring = match self.law {
            ContactLaw::Spring { stiffness, .. } if y[0] < 0.0 => 0.5 * stiffness * y[0] * y[0],
            _ => 0.0,
        };
        0.5 * self.mass * y[1] * y[1] + self.mass * self.gravity * y[0] + spring
    }
}

impl HybridSystem for Particle {
    fn n_states(&self) -> usize {
        2
    }
    fn n_guards(&self) -> usize {
        if self.probe_velocity { 2 } else { 1 }
    }
    fn rhs(&mut self, _t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]) {
        let inertia = match self.law {
            ContactLaw::Spring { shelf_mass, .. } if mode.bit(0) => self.mass + shelf_mass,
            _ => self.mass,
        };
        dydt[0] = y[1];
        dydt[1] = -self.gravity + self.contact_force(y, mode) / inertia;
    }
    fn guards(&mut self, _t: f64, y: &[f64], _mode: &Mode, g: &mut [f64]) {
        g[0] = y[0];
        if self.probe_velocity {
            g[1] = y[1];
        }
    }
    fn guard_direction(&self, guard_index: usize, mode: &Mode) -> Option<Direction> {
        let in_contact = mode.bit(0);
        match guard_index {
            0 if in_contact => Some(Direction::Rising),
            0 => Some(Direction::Falling),
            _ => in_contact.then_some(Direction::Rising),
        }
    }
    fn reset(&mut self, guard_index: usize, _t: f64, y: &mut [f64], mode: &Mode) -> Mode {
        if guard_index == 1 {
            return mode.clone();
        }
        match self.law {
            ContactLaw::Impact { restitution } => {
                y[1] *= -restitution;
                mode.clone()
            }
            ContactLaw::Spring { shelf_mass, restitution, .. } => {
                if mode.bit(0) {
                    // Lift-off: no jump.
                    return mode.with(0, false);
                }
                y[1] *= (self.mass - restitution * shelf_mass) / (self.mass + shelf_mass);
                if y[1] > 0.0 { mode.clone() } else { mode.with(0, true) }
            }
        }
    }
}

/// The vertical specific force `s(t)` of the hull at the mount, m/s².
#[derive(Clone, Debug)]
pub enum SpecificForce {
    /// A hull at rest: `s = g`.
    Constant(f64),
    /// Samples `values[k]` at `start + k·step`, linearly interpolated (held constant
    /// outside); `inverse_step = 1/step`.
    Samples { start: f64, step: f64, inverse_step: f64, values: Vec<f64> },
}

impl SpecificForce {
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        match self {
            SpecificForce::Constant(value) => *value,
            SpecificForce::Samples { start, inverse_step, values, .. } => {
                let position = ((t - start) * inverse_step).max(0.0);
                // Truncation is the floor for `position >= 0`; i64 conversions are
                // single instructions (usize ones are not), and NaN becomes 0.
                let index = position as i64;
                let fraction = position - index as f64;
                match values.get(index as usize..index as usize + 2) {
                    Some(&[low, high]) => low + fraction * (high - low),
                    _ => values.last().copied().unwrap_or(0.0),
                }
            }
        }
    }

    /// The sample times (breakpoints of the input); empty for a constant.
    pub fn sample_times(&self) -> Vec<f64> {
        match self {
            SpecificForce::Constant(_) => Vec::new(),
            SpecificForce::Samples { start, step, values, .. } => {
                (0..values.len()).map(|k| start + k as f64 * step).collect()
            }
        }
    }
}

/// A synthetic rough vertical specific force: a sum of sines between 0.5 and 15 Hz,
/// mapped affinely onto `[−0.3 g, +2.3 g]`, sampled every `step` seconds for
/// `duration` seconds.
pub fn rough_specific_force(duration: f64, step: f64) -> SpecificForce {
    const FREQUENCIES: [f64; 10] = [0.5, 0.9, 1.7, 2.3, 3.1, 4.7, 6.1, 8.3, 11.0, 15.0];
    let count = (duration / step).round() as usize + 1;
    let raw: Vec<f64> = (0..count)
        .map(|k| {
            let t = k as f64 * step;
            FREQUENCIES
                .iter()
                .enumerate()
                .map(|(j, f)| {
                    // Deterministic phases (golden angle), amplitudes falling as f^-1/2.
                    let phase = 2.399_963_229_728_653 * j as f64;
                    (2.0 * std::f64::consts::PI * f * t + phase).sin() / f.sqrt()
                })
                .sum()
        })
        .collect();
    let low = raw.iter().cloned().fold(f64::INFINITY, f64::min);
    let high = raw.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let values = raw.iter().map(|d| GRAVITY * (-0.3 + 2.6 * (d - low) / (high - low))).collect();
    SpecificForce::Samples { start: 0.0, step, inverse_step: 1.0 / step, values }
}

/// The paper's sand bag (docs/physics.md §6): two particles joined by a spring and damper,
/// the lower one in `compression_only` contact with a rigid shelf whose effective mass
/// is lumped with it in contact. States `[q_upper, v_upper, q_lower, v_lower]`; one
/// guard `q_lower`.
#[derive(Clone, Debug)]
pub struct SandBag {
    pub mass_upper: f64,
    pub mass_lower: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub contact_stiffness: f64,
    pub contact_damping: f64,
    pub shelf_mass: f64,
    pub restitution: f64,
    pub input: SpecificForce,
    /// `[1/m_upper, 1/m_lower, 1/(m_lower + m_s)]`, set by [`SandBag::paper`]; keep
    /// in step when changing a mass.
    pub inverse_masses: [f64; 3],
}

impl SandBag {
    /// docs/physics.md §6 numbers, on a hull at rest (`s = 9.81`).
    pub fn paper() -> Self {
        let total = 91.0;
        let ratio = 0.4;
        let (mass_upper, mass_lower, shelf_mass) = ((1.0 - ratio) * total, ratio * total, 12.6 / 9.0);
        SandBag {
            mass_upper,
            mass_lower,
            stiffness: 75e3,
            damping: 350.0,
            contact_stiffness: 9.0 * 59e3,
            contact_damping: 2000.0,
            shelf_mass,
            restitution: 0.0,
            input: SpecificForce::Constant(GRAVITY),
            inverse_masses: [1.0 / mass_upper, 1.0 / mass_lower, 1.0 / (mass_lower + shelf_mass)],
        }
    }

    /// `drop(h)`: both particles at `h`, at rest, free.
    pub fn drop_state(height: f64) -> [f64; 4] {
        [height, 0.0, height, 0.0]
    }

    /// `settled` under `s(0)` (docs/physics.md §5), and its mode.
    pub fn settled_state(&self) -> ([f64; 4], Mode) {
        let s0 = self.input.at(0.0);
        let lower = -(self.mass_upper + self.mass_lower + self.shelf_mass) * s0 / self.contact_stiffness;
        let upper = lower - self.mass_upper * s0 / self.stiffness;
        let mode = if lower < 0.0 { IN_CONTACT } else { Mode::from_bits(0) };
        ([upper, 0.0, lower, 0.0], mode)
    }

    /// The contact's output `force`: `F_c` in contact, 0 free.
    pub fn contact_force(&self, y: &[f64], mode: &Mode) -> f64 {
        if mode.bit(0) {
            -self.contact_stiffness * y[2] + (-self.contact_damping * y[3]).max(0.0)
        } else {
            0.0
        }
    }
}

impl HybridSystem for SandBag {
    fn n_states(&self) -> usize {
        4
    }
    fn n_guards(&self) -> usize {
        1
    }
    #[inline]
    fn rhs(&mut self, t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]) {
        // Slice patterns: one length check instead of one per index.
        let (&[q_upper, v_upper, q_lower, v_lower], [dq_upper, dv_upper, dq_lower, dv_lower]) = (y, dydt)
        else {
            return;
        };
        let s = self.input.at(t);
        // Spring and damper force on the upper particle (on the lower: the opposite).
        let coupling = self.stiffness * (q_lower - q_upper) + self.damping * (v_lower - v_upper);
        // Reciprocal masses: a multiplication is several times cheaper than a division.
        let [upper_inverse_mass, free_inverse_mass, contact_inverse_mass] = self.inverse_masses;
        let (contact_force, lower_inverse_inertia) = if mode.bit(0) {
            let force = -self.contact_stiffness * q_lower + (-self.contact_damping * v_lower).max(0.0);
            (force, contact_inverse_mass)
        } else {
            (0.0, free_inverse_mass)
        };
        *dq_upper = v_upper;
        *dv_upper = -s + coupling * upper_inverse_mass;
        *dq_lower = v_lower;
        *dv_lower = -s + (contact_force - coupling) * lower_inverse_inertia;
    }
    #[inline]
    fn guards(&mut self, _t: f64, y: &[f64], _mode: &Mode, g: &mut [f64]) {
        g[0] = y[2];
    }
    fn guard_direction(&self, _guard_index: usize, mode: &Mode) -> Option<Direction> {
        Some(if mode.bit(0) { Direction::Rising } else { Direction::Falling })
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, y: &mut [f64], mode: &Mode) -> Mode {
        if mode.bit(0) {
            return mode.with(0, false);
        }
        y[3] *= (self.mass_lower - self.restitution * self.shelf_mass) / (self.mass_lower + self.shelf_mass);
        if y[3] > 0.0 { mode.clone() } else { mode.with(0, true) }
    }
}

/// `x'' = −ω² x`, no guards.
#[derive(Clone, Debug)]
pub struct Oscillator {
    pub omega: f64,
}

impl HybridSystem for Oscillator {
    fn n_states(&self) -> usize {
        2
    }
    fn n_guards(&self) -> usize {
        0
    }
    fn rhs(&mut self, _t: f64, y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
        dydt[0] = y[1];
        dydt[1] = -self.omega * self.omega * y[0];
    }
    fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
    fn guard_direction(&self, _guard_index: usize, _mode: &Mode) -> Option<Direction> {
        None
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
        mode.clone()
    }
}

/// `y' = 1` with one guard `(t − centre)² − half_width²`, armed `direction`, whose
/// reset does nothing: it dips below zero on `(centre − w, centre + w)` only.
#[derive(Clone, Debug)]
pub struct Dip {
    pub centre: f64,
    pub half_width: f64,
    pub direction: Direction,
}

impl HybridSystem for Dip {
    fn n_states(&self) -> usize {
        1
    }
    fn n_guards(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, _y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
        dydt[0] = 1.0;
    }
    fn guards(&mut self, t: f64, _y: &[f64], _mode: &Mode, g: &mut [f64]) {
        g[0] = (t - self.centre) * (t - self.centre) - self.half_width * self.half_width;
    }
    fn guard_direction(&self, _guard_index: usize, _mode: &Mode) -> Option<Direction> {
        Some(self.direction)
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
        mode.clone()
    }
}

/// Two independent free-falling balls that stick to the floor at touchdown (velocity
/// set to 0, gravity switched off). States `[q0, v0, q1, v1]`; guard `i` is `q_i`,
/// armed Falling while ball `i` is free (mode bit `i` clear).
#[derive(Clone, Debug)]
pub struct TwoBalls {
    pub gravity: f64,
}

impl HybridSystem for TwoBalls {
    fn n_states(&self) -> usize {
        4
    }
    fn n_guards(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]) {
        for ball in 0..2 {
            let stuck = mode.bit(ball as u32);
            dydt[2 * ball] = if stuck { 0.0 } else { y[2 * ball + 1] };
            dydt[2 * ball + 1] = if stuck { 0.0 } else { -self.gravity };
        }
    }
    fn guards(&mut self, _t: f64, y: &[f64], _mode: &Mode, g: &mut [f64]) {
        g[0] = y[0];
        g[1] = y[2];
    }
    fn guard_direction(&self, guard_index: usize, mode: &Mode) -> Option<Direction> {
        (!mode.bit(guard_index as u32)).then_some(Direction::Falling)
    }
    fn reset(&mut self, guard_index: usize, _t: f64, y: &mut [f64], mode: &Mode) -> Mode {
        y[2 * guard_index + 1] = 0.0;
        mode.with(guard_index as u32, true)
    }
}

/// `y' = f(t)` for a closure `f`, no guards: for error paths and order tests.
pub struct Scalar<F> {
    pub derivative: F,
}

impl<F: FnMut(f64, f64) -> f64> HybridSystem for Scalar<F> {
    fn n_states(&self) -> usize {
        1
    }
    fn n_guards(&self) -> usize {
        0
    }
    fn rhs(&mut self, t: f64, y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
        dydt[0] = (self.derivative)(t, y[0]);
    }
    fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
    fn guard_direction(&self, _guard_index: usize, _mode: &Mode) -> Option<Direction> {
        None
    }
    fn reset(&mut self, _guard_index: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
        mode.clone()
    }
}
