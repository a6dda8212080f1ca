//! Start conditions: the state vector and mode bits at the start of a run (docs/physics.md §5).
//!
//! `drop(h)` and explicit heights are direct. `settled` is the static equilibrium under the
//! initial normal specific force `s(0)` (the centripetal term ignored), solved as a linear
//! problem over the unknown heights of the settled particles and of a flexible shelf, with the
//! set of contacts in contact found by iteration: solve with a guess, switch off contacts
//! whose gap came out non-negative and on those that came out negative, repeat until the set
//! no longer changes. It is a general solver, not a formula for the two-particle bag.
//!
//! The linear system is symmetric and positive definite when every settled particle rests on
//! a contact; it is solved by banded Gaussian elimination, so a column of particles costs
//! `O(n)`, not `O(n³)`.

mod lateral;

use std::collections::HashMap;
use std::fmt;

use super::system::{StartBlock, StartHow, System};
use crate::diag::Span;
use crate::expr::{ExprId, Node};
use crate::solve::Mode;

/// Why a start could not be computed.
#[derive(Debug, Clone, PartialEq)]
pub enum StartError {
    /// A start value evaluated to infinity or NaN.
    NonFinite {
        /// The mount.
        mount: String,
    },
    /// The static problem is singular: some settled particle rests on nothing.
    NoEquilibrium {
        /// The mount.
        mount: String,
        /// Why.
        reason: &'static str,
    },
    /// A settled 3-D cargo's friction cannot hold it on its slope (docs/physics.md §8); no
    /// friction at all is `μ = 0`.
    Slides {
        /// The cargo.
        cargo: String,
        /// Where it is declared.
        span: Span,
        /// The friction coefficient.
        mu: f64,
        /// The slope at the start, degrees: the angle of the specific force to the normal.
        slope: f64,
        /// The steepest slope the friction holds, degrees.
        holds: f64,
    },
    /// A particle of a settled 3-D cargo on a slope that nothing holds across the normal: it has
    /// no floor friction and no lateral spring joins it to the particle friction holds.
    Adrift {
        /// The cargo.
        cargo: String,
        /// Where it is declared.
        span: Span,
        /// The particle.
        particle: String,
    },
    /// A 3-D cargo's particle starts outside a wall or above the lid of its box.
    OutsideBox {
        /// The cargo's declaration.
        span: Span,
        /// The plane's contact: `crate.sides.x_hi`.
        plane: String,
        /// How far outside, m.
        by: f64,
    },
    /// Nothing presses the cargo onto its shelf at the start: the normal specific force is
    /// zero or negative (the shelf is in free fall, upside down, or the hull is weightless).
    NoWeight {
        /// The mount.
        mount: String,
        /// The normal specific force at the start, m/s².
        specific_force: f64,
    },
}

impl StartError {
    /// The declaration the error is about, when it is one cargo's (the others are the mount's).
    pub fn span(&self) -> Option<Span> {
        match self {
            StartError::Slides { span, .. }
            | StartError::Adrift { span, .. }
            | StartError::OutsideBox { span, .. } => Some(*span),
            _ => None,
        }
    }
}

impl fmt::Display for StartError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StartError::NonFinite { mount } => {
                write!(f, "the start of the cargo on `{mount}` is not a finite number")
            }
            StartError::NoEquilibrium { mount, reason } => {
                write!(f, "the cargo on `{mount}` has no static equilibrium to settle in: {reason}")
            }
            StartError::Slides { cargo, mu, slope, holds, .. } if *mu == 0.0 => write!(
                f,
                "the cargo `{cargo}` cannot start settled: its slope at t = 0 is {}°, and no floor friction holds it; it would slide (start it with `drop(h)`, or give its floor contact `friction`)",
                crate::diag::approx(*slope),
            ),
            StartError::Slides { cargo, mu, slope, holds, .. } => {
                // Two angles that round alike are told apart with more digits.
                let (mut slope_text, mut holds_text) =
                    (crate::diag::approx(*slope), crate::diag::approx(*holds));
                if slope_text == holds_text {
                    (slope_text, holds_text) = (format!("{slope:.4}"), format!("{holds:.4}"));
                }
                write!(
                    f,
                    "the cargo `{cargo}` cannot start settled: its slope at t = 0 is {slope_text}°, and its floor friction μ = {} holds it up to {holds_text}° only; it would slide (start it with `drop(h)`, or raise `mu`)",
                    crate::diag::approx(*mu),
                )
            }
            StartError::Adrift { cargo, particle, .. } => write!(
                f,
                "the cargo `{cargo}` cannot start settled on its slope: its particle `{particle}` has no floor friction and no lateral spring to the particle friction holds, so nothing holds it across the normal (give its spring a `lateral` stiffness, or start with `drop(h)`)"
            ),
            StartError::OutsideBox { plane, by, .. } => write!(
                f,
                "the contact `{plane}` starts {} m outside its plane: a 3-D cargo must start inside its walls and under its lid",
                crate::diag::approx(*by)
            ),
            StartError::NoWeight { mount, specific_force } => write!(
                f,
                "the cargo on `{mount}` cannot settle: its g-load at t = 0 is {} (a normal specific force of {} m/s²), so nothing presses it onto the shelf; `settled` needs a g-load above 0 at the start",
                crate::diag::approx(specific_force / crate::units::STANDARD_GRAVITY),
                crate::diag::approx(*specific_force)
            ),
        }
    }
}

/// The most sweeps of the contact-set iteration.
const MAX_ACTIVE_SET_ITERATIONS: usize = 100;

/// The largest banded matrix the start solver builds (entries).
const MAX_BAND_ENTRIES: usize = 50_000_000;

/// Computes the initial states and mode bits, given the parameters and the inputs at the start.
pub fn initial_state(system: &System, p: &[f64], u0: &[f64]) -> Result<(Vec<f64>, Mode), StartError> {
    let mut y = vec![0.0; system.n_states()];
    let mut mode = Mode::empty(system.modes.len());
    let mut memo = HashMap::new();
    let mut eval = |e: ExprId| {
        system
            .pool
            .eval_with(e, &mut memo, &mut |n| match n {
                Node::Param(i) => p.get(i as usize).copied(),
                Node::Input(i) => u0.get(i as usize).copied(),
                Node::Time => Some(0.0),
                _ => None,
            })
            .unwrap_or(f64::NAN)
    };
    for block in &system.starts {
        solve_block(block, &mut eval, &mut y, &mut mode)?;
    }
    Ok((y, mode))
}

/// What the unknowns of one mount's static problem are.
#[derive(Clone, Copy, PartialEq)]
enum Unknown {
    Shelf,
    /// Mode `j` of a modal structure.
    Mode(usize),
    Particle(usize),
}

/// What the structure under the cargo is, with its values at the start.
struct Structure<'a> {
    /// A flexible shelf's mass and stiffness.
    shelf: Option<(f64, f64)>,
    /// A modal structure's modes: `ω²` and the static load `−Γ · f_B(0)`.
    modes: Vec<(f64, f64)>,
    /// Per contact, the mode shapes at its point (on a modal structure).
    points: Vec<Option<&'a [f64]>>,
}

impl Structure<'_> {
    /// The e3 displacement under contact `c` from the unknowns' `solution`.
    fn surface(&self, c: usize, solution: &[f64]) -> f64 {
        if self.shelf.is_some() {
            return solution[0];
        }
        match self.points[c] {
            // The modes are the first unknowns.
            Some(phi) => phi.iter().zip(solution).map(|(p, eta)| p * eta).sum(),
            None => 0.0,
        }
    }
}

fn solve_block(
    block: &StartBlock,
    eval: &mut dyn FnMut(ExprId) -> f64,
    y: &mut [f64],
    mode: &mut Mode,
) -> Result<(), StartError> {
    let non_finite = || StartError::NonFinite { mount: block.mount.clone() };
    let s = eval(block.specific_force);
    let masses: Vec<f64> = block.particles.iter().map(|p| eval(p.mass)).collect();
    let springs: Vec<(usize, usize, f64)> = block.springs.iter().map(|&(a, b, k)| (a, b, eval(k))).collect();
    let contacts: Vec<(usize, f64, f64)> =
        block.contacts.iter().map(|c| (c.particle, eval(c.stiffness), eval(c.shelf_mass))).collect();
    let shelf = block.shelf.as_ref().map(|sh| (eval(sh.mass), eval(sh.stiffness)));
    let structure = Structure {
        shelf,
        modes: block.modes.iter().map(|m| (m.stiffness, eval(m.load))).collect(),
        points: block.contacts.iter().map(|c| c.point.as_deref()).collect(),
    };
    if !s.is_finite()
        || masses.iter().any(|m| !m.is_finite())
        || structure.modes.iter().any(|m| !m.1.is_finite())
    {
        return Err(non_finite());
    }
    // Without weight towards the shelf a settled particle rests on nothing, which the
    // linear solve would report as a particle held by no spring: say what is wrong instead.
    if s <= 0.0 && block.particles.iter().any(|p| matches!(p.how, StartHow::Settled)) {
        return Err(StartError::NoWeight { mount: block.mount.clone(), specific_force: s });
    }

    // Known heights, and the unknowns in an order that keeps the matrix banded (shelf first,
    // then particles as declared, which for a column is its order along the normal).
    let mut height: Vec<Option<f64>> = vec![None; block.particles.len()];
    for (i, p) in block.particles.iter().enumerate() {
        match p.how {
            StartHow::At(h) => {
                height[i] = Some(eval(h));
                y[p.states.v as usize] = 0.0;
            }
            StartHow::Moving(q, v) => {
                height[i] = Some(eval(q));
                y[p.states.v as usize] = eval(v);
            }
            StartHow::Settled => y[p.states.v as usize] = 0.0,
        }
    }
    let mut unknowns = Vec::new();
    if shelf.is_some() {
        unknowns.push(Unknown::Shelf);
    }
    unknowns.extend((0..block.modes.len()).map(Unknown::Mode));
    unknowns.extend((0..block.particles.len()).filter(|&i| height[i].is_none()).map(Unknown::Particle));
    let index_of: HashMap<usize, usize> = unknowns
        .iter()
        .enumerate()
        .filter_map(|(k, u)| match u {
            Unknown::Particle(i) => Some((*i, k)),
            Unknown::Shelf | Unknown::Mode(_) => None,
        })
        .collect();

    // Start with every contact of a settled particle in contact, and the others by their gap.
    let mut active: Vec<bool> = contacts.iter().map(|&(p, _, _)| height[p].is_none_or(|h| h < 0.0)).collect();
    let mut solution = vec![0.0; unknowns.len()];
    for _ in 0..MAX_ACTIVE_SET_ITERATIONS {
        solution =
            solve_static(&unknowns, &index_of, &height, &masses, &springs, &contacts, &structure, &active, s)
                .ok_or_else(|| StartError::NoEquilibrium {
                    mount: block.mount.clone(),
                    reason: "a settled particle is not held by any contact or spring",
                })?;
        let q_of = |i: usize| height[i].unwrap_or_else(|| solution[index_of[&i]]);
        let next: Vec<bool> = contacts
            .iter()
            .enumerate()
            .map(|(c, &(p, _, _))| q_of(p) - structure.surface(c, &solution) < 0.0)
            .collect();
        if next == active {
            break;
        }
        active = next;
    }
    if solution.iter().any(|v| !v.is_finite()) {
        return Err(non_finite());
    }
    for (i, p) in block.particles.iter().enumerate() {
        let q = height[i].unwrap_or_else(|| solution[index_of[&i]]);
        if !q.is_finite() || !y[p.states.v as usize].is_finite() {
            return Err(non_finite());
        }
        y[p.states.q as usize] = q;
    }
    if let Some(sh) = &block.shelf {
        y[sh.states.q as usize] = solution[0];
        y[sh.states.v as usize] = 0.0;
    }
    for (j, m) in block.modes.iter().enumerate() {
        y[m.states.q as usize] = solution[j];
        y[m.states.v as usize] = 0.0;
    }
    // Each contact's force at the start, for the friction that holds a 3-D cargo.
    let mut forces = vec![0.0; block.contacts.len()];
    for (ci, (c, &(p, k_c, _))) in block.contacts.iter().zip(&contacts).enumerate() {
        let q = height[p].unwrap_or_else(|| solution[index_of[&p]]);
        let gap = q - structure.surface(ci, &solution);
        if gap < 0.0 {
            mode.set(c.bit, true);
            forces[ci] = -k_c * gap;
        }
    }
    for b in &block.boxes {
        lateral::start(b, block, &forces, eval, y)?;
    }
    Ok(())
}

/// Assembles and solves `K q = f` for the unknown heights with the given contacts active.
#[allow(clippy::too_many_arguments)]
fn solve_static(
    unknowns: &[Unknown],
    index_of: &HashMap<usize, usize>,
    height: &[Option<f64>],
    masses: &[f64],
    springs: &[(usize, usize, f64)],
    contacts: &[(usize, f64, f64)],
    structure: &Structure,
    active: &[bool],
    s: f64,
) -> Option<Vec<f64>> {
    let n = unknowns.len();
    if n == 0 {
        return Some(Vec::new());
    }
    let shelf = structure.shelf;
    let shelf_index = shelf.map(|_| 0usize);
    // Equations, one per unknown: Σ (stiffness terms) q = load. Entries collected sparsely.
    let mut entries: Vec<(usize, usize, f64)> = Vec::new();
    let mut load = vec![0.0; n];
    // Each unknown particle carries its weight; a shelf its own.
    for (k, u) in unknowns.iter().enumerate() {
        match u {
            Unknown::Particle(i) => load[k] -= masses[*i] * s,
            Unknown::Shelf => {
                let (m_sh, k_sh) = shelf?;
                load[k] -= m_sh * s;
                entries.push((k, k, k_sh));
            }
            Unknown::Mode(j) => {
                let (omega2, static_load) = structure.modes[*j];
                load[k] += static_load;
                entries.push((k, k, omega2));
            }
        }
    }
    // A force k (q_b − q_a) on a and its opposite on b: rows of -force = load form.
    let couple = |a: Option<usize>,
                  qa: f64,
                  b: Option<usize>,
                  qb: f64,
                  k: f64,
                  entries: &mut Vec<(usize, usize, f64)>,
                  load: &mut [f64]| {
        // Equation of a: 0 = −w_a + k (q_b − q_a) → k q_a − k q_b = −w_a.
        if let Some(ia) = a {
            entries.push((ia, ia, k));
            match b {
                Some(ib) => entries.push((ia, ib, -k)),
                None => load[ia] += k * qb,
            }
        }
        if let Some(ib) = b {
            entries.push((ib, ib, k));
            match a {
                Some(ia) => entries.push((ib, ia, -k)),
                None => load[ib] += k * qa,
            }
        }
    };
    let unknown_of = |i: usize| index_of.get(&i).copied();
    let known_of = |i: usize| height[i].unwrap_or(0.0);
    for &(a, b, k) in springs {
        couple(unknown_of(a), known_of(a), unknown_of(b), known_of(b), k, &mut entries, &mut load);
    }
    for (c, &(p, k_c, m_s)) in contacts.iter().enumerate() {
        if !active[c] {
            continue;
        }
        if let Some(phi) = structure.points[c] {
            // The contact spring between the particle and the structure's point, u = Σ φ_j η_j
            // (the modes are unknowns 0..): k (q_p − u) on the particle, −φ_j times it on mode j.
            let modes = || phi.iter().enumerate().filter(|(_, f)| **f != 0.0);
            match unknown_of(p) {
                Some(ip) => {
                    entries.push((ip, ip, k_c));
                    for (j, &f) in modes() {
                        entries.push((ip, j, -k_c * f));
                        entries.push((j, ip, -k_c * f));
                    }
                }
                None => {
                    for (j, &f) in modes() {
                        load[j] += k_c * f * known_of(p);
                    }
                }
            }
            for (j, &fj) in modes() {
                for (i, &fi) in modes() {
                    entries.push((j, i, k_c * fj * fi));
                }
            }
            continue;
        }
        // The contact spring between the particle and the shelf (q = 0 for a rigid shelf).
        couple(unknown_of(p), known_of(p), shelf_index, 0.0, k_c, &mut entries, &mut load);
        // A rigid shelf's lumped mass rides on the particle while in contact.
        if shelf.is_none()
            && let Some(ip) = unknown_of(p)
        {
            load[ip] -= m_s * s;
        }
    }
    banded_solve(n, &entries, &mut load)?;
    Some(load)
}

/// Solves `A x = b` in place for a banded `A` given by entries (summed where repeated),
/// by Gaussian elimination without pivoting (`A` is symmetric positive definite here).
/// `None` when `A` is singular or too large.
fn banded_solve(n: usize, entries: &[(usize, usize, f64)], b: &mut [f64]) -> Option<()> {
    let band = entries.iter().map(|&(i, j, _)| i.abs_diff(j)).max().unwrap_or(0);
    let width = 2 * band + 1;
    if n.checked_mul(width)? > MAX_BAND_ENTRIES {
        return None;
    }
    // Row i holds columns i-band ..= i+band at offsets 0 .. width.
    let mut a = vec![0.0; n * width];
    let at = |i: usize, j: usize| i * width + (j + band - i);
    for &(i, j, v) in entries {
        a[at(i, j)] += v;
    }
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for k in 0..n {
        let pivot = a[at(k, k)];
        if pivot.abs() <= scale * 1e-13 {
            return None;
        }
        let last = (k + band).min(n - 1);
        for i in k + 1..=last {
            let factor = a[at(i, k)] / pivot;
            if factor == 0.0 {
                continue;
            }
            for j in k..=last {
                a[at(i, j)] -= factor * a[at(k, j)];
            }
            b[i] -= factor * b[k];
        }
    }
    for k in (0..n).rev() {
        let last = (k + band).min(n - 1);
        let mut sum = b[k];
        for j in k + 1..=last {
            sum -= a[at(k, j)] * b[j];
        }
        b[k] = sum / a[at(k, k)];
    }
    Some(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn banded_solver_solves_a_tridiagonal_system() {
        // 2 -1 0 / -1 2 -1 / 0 -1 2, x = (1, 2, 3) → b = (0, 0, 4).
        let entries =
            [(0, 0, 2.0), (0, 1, -1.0), (1, 0, -1.0), (1, 1, 2.0), (1, 2, -1.0), (2, 1, -1.0), (2, 2, 2.0)];
        let mut b = [0.0, 0.0, 4.0];
        banded_solve(3, &entries, &mut b).unwrap();
        for (x, want) in b.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - want).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn singular_systems_are_refused() {
        let entries = [(0, 0, 1.0), (0, 1, -1.0), (1, 0, -1.0), (1, 1, 1.0)];
        let mut b = [1.0, -1.0];
        assert!(banded_solve(2, &entries, &mut b).is_none());
    }
}
