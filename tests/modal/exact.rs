//! The exact solution of a cargo on a lumped structure in physical coordinates, the
//! independent reference of issue 17's modal structure.
//!
//! Between events the system is linear with a forcing linear in time (the hull's specific
//! force is a table interpolated linearly, MODEL.md §1), so the state `z = [q, u, q̇, u̇, τ, 1]`
//! obeys `ż = Â z` with a constant `Â` per contact phase and table segment, and
//! `z(t₀ + s) = exp(Â s) z(t₀)` exactly (nalgebra's Padé matrix exponential). Events and
//! extremes are found on that solution: a scan in steps of `SCAN` (far below the highest
//! structural period), a crossing bracketed by sign (or by the turn of its rate inside a
//! step, a graze), then bisection to the last representable time. No code is shared with the
//! crate: equations from MODEL.md §2, §3 and §7 in physical coordinates,
//!
//!   m_i q̈_i = −m_i f3 + Σ F_i,     M ü + C u̇ + K u = −M (R1 f1 + R3 f3) − e_c F_c,
//!
//! with the gap `δ = q_p − u_c`, the force by law, and a touchdown that strikes the node mass
//! `m_c` alone (a lumped, diagonal M: `(M⁻¹)_cc = 1/m_c`) with restitution and rest speed.
//! Rotation is not modelled: the hull cases give specific force only.

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector};

use super::lumped::Structure;

/// The scan step, s: 400 per period of a 250 Hz mode.
const SCAN: f64 = 1e-5;

/// The contact force law (MODEL.md §3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Law {
    /// `F = −k δ + max(0, −c δ̇)`.
    CompressionOnly,
    /// `F = −k δ − c δ̇`.
    Linear,
}

/// A cargo along e3: particles, springs and dampers between them, one contact.
#[derive(Debug, Clone)]
pub struct Cargo {
    pub masses: Vec<f64>,
    pub springs: Vec<(usize, usize, f64)>,
    pub dampers: Vec<(usize, usize, f64)>,
    pub contact: Contact,
    /// The drop height of every particle, m (`drop(h)`).
    pub drop: f64,
}

/// The contact of particle `particle` with the structure's node `node`.
#[derive(Debug, Clone, Copy)]
pub struct Contact {
    pub particle: usize,
    pub node: usize,
    pub stiffness: f64,
    pub damping: f64,
    pub law: Law,
    pub restitution: f64,
    pub rest_speed: f64,
}

/// The hull's specific force at the mount in the mount frame, `(t, f1, f3)` samples linear
/// between (no rotation).
#[derive(Debug, Clone)]
pub struct Motion {
    pub samples: Vec<(f64, f64, f64)>,
}

impl Motion {
    /// A hull at rest under `g` until `until`.
    pub fn stationary(g: f64, until: f64) -> Motion {
        Motion { samples: vec![(0.0, 0.0, g), (until, 0.0, g)] }
    }
}

/// The contact's phase: the linear system that holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Phase {
    Free,
    /// In contact with the damper acting (always, for the linear law).
    Pressing,
    /// In contact, compression-only, the gap opening: the damper off.
    Opening,
}

/// What an event was.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Touchdown,
    LiftOff,
}

/// One event of the reference.
#[derive(Debug, Clone)]
pub struct Event {
    pub time: f64,
    pub kind: Kind,
    /// The contact particle's velocity before and after, m/s.
    pub particle: (f64, f64),
    /// The struck node's e3 velocity before and after, m/s.
    pub node: (f64, f64),
    /// `m_p |Δq̇_p|`, N·s.
    pub impulse: f64,
}

/// An output of the reference: a row of `z` per phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// The contact force on the particle, N (0 when free).
    ContactForce,
    /// Node `n`'s e3 displacement, m.
    Displacement(usize),
    /// Hot spot `h`'s stress, Pa.
    Stress(usize),
}

/// An output's extremes over the run: `(time, value)` of the largest and the smallest.
#[derive(Debug, Clone, Copy)]
pub struct Extremes {
    pub max: (f64, f64),
    pub min: (f64, f64),
}

impl Extremes {
    fn add(&mut self, time: f64, value: f64) {
        if value > self.max.1 {
            self.max = (time, value);
        }
        if value < self.min.1 {
            self.min = (time, value);
        }
    }
}

/// A piece of the solution: from `time`, `z` in `phase` on table segment `segment`.
#[derive(Debug, Clone)]
struct Piece {
    time: f64,
    z: DVector<f64>,
    phase: Phase,
    segment: usize,
}

/// The matrices of one phase on one segment, and what the scan needs of them.
struct Linear {
    a_hat: DMatrix<f64>,
    scan: DMatrix<f64>,
    outputs: Vec<(DVector<f64>, DVector<f64>)>,
}

/// The physical model: a structure, a cargo on it, a hull motion.
pub struct Physical<'a> {
    pub structure: &'a Structure,
    pub cargo: Cargo,
    pub motion: Motion,
    pub outputs: Vec<Output>,
}

/// The reference's run: events, extremes, and its pieces to evaluate at any time.
pub struct Solution {
    pub events: Vec<Event>,
    pub extremes: Vec<Extremes>,
    pieces: Vec<Piece>,
    linear: HashMap<(Phase, usize), Linear>,
}

impl Physical<'_> {
    fn n_particles(&self) -> usize {
        self.cargo.masses.len()
    }

    fn n_positions(&self) -> usize {
        self.n_particles() + self.structure.n_dofs()
    }

    /// The index of the struck node's e3 displacement among the positions.
    fn node_position(&self) -> usize {
        self.n_particles() + self.structure.z_dof(self.cargo.contact.node)
    }

    /// The row of `z` that is the gap `δ = q_p − u_c`, and that of its rate.
    fn gap_rows(&self) -> (DVector<f64>, DVector<f64>) {
        let n = self.n_positions();
        let mut gap = DVector::zeros(2 * n + 2);
        let mut rate = DVector::zeros(2 * n + 2);
        gap[self.cargo.contact.particle] = 1.0;
        gap[self.node_position()] = -1.0;
        rate[n + self.cargo.contact.particle] = 1.0;
        rate[n + self.node_position()] = -1.0;
        (gap, rate)
    }

    /// The masses of the positions.
    fn masses(&self) -> Vec<f64> {
        let m = self.structure.mass();
        let mut masses = self.cargo.masses.clone();
        masses.extend((0..self.structure.n_dofs()).map(|i| m[(i, i)]));
        masses
    }

    /// `ż = Â z` in `phase` on table segment `segment`.
    fn a_hat(&self, phase: Phase, segment: usize) -> DMatrix<f64> {
        let (np, n) = (self.n_particles(), self.n_positions());
        let mut stiffness = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        let couple = |matrix: &mut DMatrix<f64>, a: usize, b: usize, value: f64| {
            matrix[(a, a)] += value;
            matrix[(b, b)] += value;
            matrix[(a, b)] -= value;
            matrix[(b, a)] -= value;
        };
        for &(a, b, k) in &self.cargo.springs {
            couple(&mut stiffness, a, b, k);
        }
        for &(a, b, c) in &self.cargo.dampers {
            couple(&mut damping, a, b, c);
        }
        let contact = &self.cargo.contact;
        if phase != Phase::Free {
            couple(&mut stiffness, contact.particle, self.node_position(), contact.stiffness);
        }
        if phase == Phase::Pressing {
            couple(&mut damping, contact.particle, self.node_position(), contact.damping);
        }
        let nu = self.structure.n_dofs();
        let mut structural = stiffness.view_mut((np, np), (nu, nu));
        structural += &self.structure.stiffness();
        let mut structural = damping.view_mut((np, np), (nu, nu));
        structural += &self.structure.damping();
        // The specific force per unit f1 and f3, as accelerations: the cargo feels −f3 along
        // its e3 only, the structure −R1 f1 − R3 f3.
        let (r1, r3) = (self.structure.rigid(0), self.structure.rigid(2));
        let per_f1 = DVector::from_fn(n, |i, _| if i < np { 0.0 } else { -r1[i - np] });
        let per_f3 = DVector::from_fn(n, |i, _| if i < np { -1.0 } else { -r3[i - np] });
        let (t0, a1, a3) = self.motion.samples[segment];
        let (t1, b1, b3) = self.motion.samples[segment + 1];
        let slope = ((b1 - a1) / (t1 - t0), (b3 - a3) / (t1 - t0));
        let masses = self.masses();
        let mut a_hat = DMatrix::zeros(2 * n + 2, 2 * n + 2);
        for i in 0..n {
            a_hat[(i, n + i)] = 1.0;
            for j in 0..n {
                a_hat[(n + i, j)] = -stiffness[(i, j)] / masses[i];
                a_hat[(n + i, n + j)] = -damping[(i, j)] / masses[i];
            }
            a_hat[(n + i, 2 * n)] = per_f1[i] * slope.0 + per_f3[i] * slope.1;
            a_hat[(n + i, 2 * n + 1)] = per_f1[i] * a1 + per_f3[i] * a3;
        }
        a_hat[(2 * n, 2 * n + 1)] = 1.0;
        a_hat
    }

    /// Output `output`'s row of `z` in `phase`.
    fn output_row(&self, output: Output, phase: Phase) -> DVector<f64> {
        let n = self.n_positions();
        let np = self.n_particles();
        let mut row = DVector::zeros(2 * n + 2);
        match output {
            Output::ContactForce => {
                if phase != Phase::Free {
                    let (gap, rate) = self.gap_rows();
                    let contact = &self.cargo.contact;
                    row -= gap * contact.stiffness;
                    if phase == Phase::Pressing {
                        row -= rate * contact.damping;
                    }
                }
            }
            Output::Displacement(node) => row[np + self.structure.z_dof(node)] = 1.0,
            Output::Stress(h) => {
                let stress = self.structure.stress_row(h);
                row.rows_mut(np, stress.len()).copy_from(&stress);
            }
        }
        row
    }

    fn linear(&self, phase: Phase, segment: usize) -> Linear {
        let a_hat = self.a_hat(phase, segment);
        let scan = (&a_hat * SCAN).exp();
        let outputs = self
            .outputs
            .iter()
            .map(|&o| {
                let row = self.output_row(o, phase);
                let rate = a_hat.tr_mul(&row);
                (row, rate)
            })
            .collect();
        Linear { a_hat, scan, outputs }
    }

    /// The start: `drop(h)` for the cargo, the structure at rest at its static deflection
    /// under the first sample's specific force, everything free.
    fn start(&self) -> DVector<f64> {
        let (np, n) = (self.n_particles(), self.n_positions());
        let (_, f1, f3) = self.motion.samples[0];
        let deflection = self.structure.static_deflection(f1, f3);
        let mut z = DVector::zeros(2 * n + 2);
        for i in 0..np {
            z[i] = self.cargo.drop;
        }
        z.rows_mut(np, deflection.len()).copy_from(&deflection);
        z[2 * n + 1] = 1.0;
        z
    }

    /// The phase a contact takes with gap rate `rate` and gap acceleration `acceleration`.
    fn contact_phase(&self, rate: f64, acceleration: f64) -> Phase {
        let opening = rate > 0.0 || (rate == 0.0 && acceleration > 0.0);
        if self.cargo.contact.law == Law::CompressionOnly && opening {
            Phase::Opening
        } else {
            Phase::Pressing
        }
    }

    /// Touchdown at state `z`: the particle strikes the node mass alone. Returns the event
    /// and whether the gap opens at once (a rebound, or a plastic impact whose relative
    /// acceleration separates the bodies).
    fn touchdown(&self, time: f64, z: &mut DVector<f64>, linear_contact: &DMatrix<f64>) -> (Event, bool) {
        let n = self.n_positions();
        let contact = &self.cargo.contact;
        let (vp, vc) = (n + contact.particle, n + self.node_position());
        let (mp, mc) = (self.cargo.masses[contact.particle], self.masses()[self.node_position()]);
        let before = (z[vp], z[vc]);
        let w = before.0 - before.1;
        let e = if contact.restitution * w.abs() < contact.rest_speed { 0.0 } else { contact.restitution };
        if e == 0.0 {
            // The common velocity: the relative velocity after is exactly 0.
            let common = (mp * before.0 + mc * before.1) / (mp + mc);
            z[vp] = common;
            z[vc] = common;
        } else {
            let impulse = -(1.0 + e) * w / (1.0 / mp + 1.0 / mc);
            z[vp] += impulse / mp;
            z[vc] -= impulse / mc;
        }
        let (_, rate_row) = self.gap_rows();
        let acceleration = rate_row.dot(&(linear_contact * &*z));
        let opens = e > 0.0 || acceleration > 0.0;
        let event = Event {
            time,
            kind: Kind::Touchdown,
            particle: (before.0, z[vp]),
            node: (before.1, z[vc]),
            impulse: mp * (z[vp] - before.0).abs(),
        };
        (event, opens)
    }

    /// The solution until the last sample of the motion.
    pub fn solve(&self) -> Solution {
        let n = self.n_positions();
        let mut solution =
            Solution { events: Vec::new(), extremes: Vec::new(), pieces: Vec::new(), linear: HashMap::new() };
        let mut z = self.start();
        let (mut time, mut phase, mut segment) = (0.0, Phase::Free, 0);
        let t_end = self.motion.samples.last().expect("a sample").0;
        let (gap_row, rate_row) = self.gap_rows();
        let first = self.linear(phase, segment);
        solution.extremes = first
            .outputs
            .iter()
            .map(|(row, _)| {
                let value = row.dot(&z);
                Extremes { max: (0.0, value), min: (0.0, value) }
            })
            .collect();
        solution.pieces.push(Piece { time, z: z.clone(), phase, segment });
        while time < t_end {
            let key = (phase, segment);
            solution.linear.entry(key).or_insert_with(|| self.linear(phase, segment));
            let linear = &solution.linear[&key];
            let segment_end = self.motion.samples[segment + 1].0.min(t_end);
            let step = SCAN.min(segment_end - time);
            let next = if step == SCAN { &linear.scan * &z } else { (&linear.a_hat * step).exp() * &z };
            // The guards of this phase: (row, rising?) and what follows a crossing.
            let guards: Vec<(DVector<f64>, bool, Phase)> = match phase {
                Phase::Free => vec![(gap_row.clone(), false, Phase::Pressing)],
                Phase::Pressing if self.cargo.contact.law == Law::CompressionOnly => {
                    vec![(rate_row.clone(), true, Phase::Opening)]
                }
                Phase::Pressing => vec![(gap_row.clone(), true, Phase::Free)],
                Phase::Opening => {
                    vec![(rate_row.clone(), false, Phase::Pressing), (gap_row.clone(), true, Phase::Free)]
                }
            };
            let mut earliest: Option<(f64, Phase)> = None;
            for (row, rising, then) in &guards {
                let rate = linear.a_hat.tr_mul(row);
                let ends = Ends { start: &z, end: &next };
                if let Some(s) = crossing(&linear.a_hat, ends, step, (row, &rate), *rising)
                    && earliest.is_none_or(|(e, _)| s < e)
                {
                    earliest = Some((s, *then));
                }
            }
            let (reach, reached) = match earliest {
                Some((s, _)) => (s, (&linear.a_hat * s).exp() * &z),
                None => (step, next),
            };
            for (k, (row, rate)) in linear.outputs.iter().enumerate() {
                let ends = Ends { start: &z, end: &reached };
                if let Some((s, value)) = extremum(&linear.a_hat, ends, reach, row, rate) {
                    solution.extremes[k].add(time + s, value);
                }
            }
            z = reached;
            let Some((_, then)) = earliest else {
                time = if step < segment_end - time { time + step } else { segment_end };
                for (k, (row, _)) in linear.outputs.iter().enumerate() {
                    solution.extremes[k].add(time, row.dot(&z));
                }
                if time >= segment_end && segment + 2 < self.motion.samples.len() {
                    segment += 1;
                    z[2 * n] = 0.0;
                    solution.pieces.push(Piece { time, z: z.clone(), phase, segment });
                }
                continue;
            };
            time += reach;
            self.record_outputs(&mut solution, time, &z, phase);
            match (phase, then) {
                (Phase::Free, _) => {
                    let contact = self.a_hat(Phase::Pressing, segment);
                    let (event, opens) = self.touchdown(time, &mut z, &contact);
                    solution.events.push(event);
                    let rate = rate_row.dot(&z);
                    let acceleration = rate_row.dot(&(&contact * &z));
                    let after = self.contact_phase(rate, acceleration);
                    self.record_outputs(&mut solution, time, &z, after);
                    if opens {
                        solution.events.push(lift_off(
                            time,
                            &z,
                            n,
                            self.cargo.contact.particle,
                            self.node_position(),
                        ));
                        phase = Phase::Free;
                    } else {
                        phase = after;
                    }
                }
                (_, Phase::Free) => {
                    solution.events.push(lift_off(
                        time,
                        &z,
                        n,
                        self.cargo.contact.particle,
                        self.node_position(),
                    ));
                    phase = Phase::Free;
                }
                (_, switched) => phase = switched,
            }
            self.record_outputs(&mut solution, time, &z, phase);
            solution.pieces.push(Piece { time, z: z.clone(), phase, segment });
        }
        solution
    }

    /// Adds the outputs' values at `z` in `phase` (one side of an event) to the extremes.
    fn record_outputs(&self, solution: &mut Solution, time: f64, z: &DVector<f64>, phase: Phase) {
        for (k, &output) in self.outputs.iter().enumerate() {
            solution.extremes[k].add(time, self.output_row(output, phase).dot(z));
        }
    }

    /// The state at `time`: positions first (cargo, then the structure), then velocities.
    pub fn state_at(&self, solution: &Solution, time: f64) -> DVector<f64> {
        let piece = solution.pieces.iter().rev().find(|p| p.time <= time).expect("a piece");
        let a_hat = &solution.linear[&(piece.phase, piece.segment)].a_hat;
        (a_hat * (time - piece.time)).exp() * &piece.z
    }
}

fn lift_off(time: f64, z: &DVector<f64>, n: usize, particle: usize, node: usize) -> Event {
    let (vp, vc) = (z[n + particle], z[n + node]);
    Event { time, kind: Kind::LiftOff, particle: (vp, vp), node: (vc, vc), impulse: 0.0 }
}

/// The state at both ends of a step.
#[derive(Clone, Copy)]
struct Ends<'a> {
    start: &'a DVector<f64>,
    end: &'a DVector<f64>,
}

/// The first time `s` in `(0, step]` at which `row · z` crosses 0 (upward if `rising`), on
/// `z(s) = exp(Â s) z`: bracketed by sign at the ends, or at the turn of its rate inside the
/// step (a graze), then bisected to the last representable time. A guard at exactly 0 at the
/// start (just after an event) counts on the side its rate leaves towards.
fn crossing(
    a_hat: &DMatrix<f64>,
    ends: Ends,
    step: f64,
    (row, rate): (&DVector<f64>, &DVector<f64>),
    rising: bool,
) -> Option<f64> {
    let sign = if rising { -1.0 } else { 1.0 };
    // `g` is positive on the side the guard leaves, and crossed where it is ≤ 0.
    let g = |s: f64| sign * row.dot(&((a_hat * s).exp() * ends.start));
    let g_rate = |s: f64| sign * rate.dot(&((a_hat * s).exp() * ends.start));
    let (g0, g1) = (sign * row.dot(ends.start), sign * row.dot(ends.end));
    let (r0, r1) = (sign * rate.dot(ends.start), sign * rate.dot(ends.end));
    if g0 < 0.0 || (g0 == 0.0 && r0 <= 0.0) {
        return None;
    }
    let mut hi = step;
    if g1 > 0.0 {
        // A graze: the guard turns back inside the step.
        if !(r0 < 0.0 && r1 > 0.0) {
            return None;
        }
        let turn = bisect(|s| g_rate(s) >= 0.0, 0.0, step, 60);
        if g(turn) > 0.0 {
            return None;
        }
        hi = turn;
    }
    Some(bisect(|s| g(s) <= 0.0, 0.0, hi, 60))
}

/// The interior extremum of `row · z` in `(0, reach)`, where its rate changes sign.
fn extremum(
    a_hat: &DMatrix<f64>,
    ends: Ends,
    reach: f64,
    row: &DVector<f64>,
    rate: &DVector<f64>,
) -> Option<(f64, f64)> {
    let at = |s: f64| (a_hat * s).exp() * ends.start;
    let (r0, r1) = (rate.dot(ends.start), rate.dot(ends.end));
    if r0 == 0.0 || r1 == 0.0 || r0.signum() == r1.signum() {
        return None;
    }
    // The value is stationary at the extremum: 1e-9 s of the turn is exact to (ω 1e-9)².
    let turn = bisect(|s| rate.dot(&at(s)).signum() == r1.signum(), 0.0, reach, 16);
    Some((turn, row.dot(&at(turn))))
}

/// The smallest `s` in `(lo, hi]` with `crossed(s)`, given `!crossed(lo)` and `crossed(hi)`,
/// to the last representable time or `iterations` halvings.
fn bisect(crossed: impl Fn(f64) -> bool, mut lo: f64, mut hi: f64, iterations: usize) -> f64 {
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if crossed(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}
