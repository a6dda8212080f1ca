//! A modal structure (docs/physics.md §7): the box by its finite-element modes, each mode a
//! modal coordinate `η_j` (kg^½·m) with
//! `η̈_j + 2 ζ_j ω_j η̇_j + ω_j² η_j = −Γ_j · f_B − Σ_c φ_j(c) F_c`,
//! driven by the mount's specific force in the mount frame and by the forces of the contacts
//! standing on its points. Its signals: the e3 displacement at a contact point,
//! `u_c = Σ_j φ_j(c) η_j`, and the stress at a hot spot, `σ_h = Σ_j σ_j(h) η_j`. Every sum
//! skips the modes whose coefficient is zero, and is straight-line code once compiled.

use super::cx::LowerCx;
use super::mount::MountFrame;
use crate::diag::Span;
use crate::expr::{ExprId, ExprPool};
use crate::ir::system::{ParticleStates, StartMode};
use crate::sema::scenario::ModalStructure;

/// The unit of a modal coordinate and of its rate.
const ETA_UNIT: &str = "kg^0.5*m";
const RATE_UNIT: &str = "kg^0.5*m/s";

/// A modal structure being lowered.
pub(super) struct ModalStructureLowering<'a> {
    structure: &'a ModalStructure,
    /// Per mode: its states, and its coordinate and rate as expressions.
    modes: Vec<(ParticleStates, ExprId, ExprId)>,
    /// Per mode, its base load `Γ_j · f_B` (over the inputs).
    loads: Vec<ExprId>,
}

/// The mount frame's e1 and e2 axes in hull axes (e3 is the mount normal).
fn frame_axes(pool: &mut ExprPool, e1: [ExprId; 3], e3: [ExprId; 3], span: Span) -> [[ExprId; 3]; 2] {
    // e2 = e3 × e1
    let mut e2 = [e1[0]; 3];
    for (i, c) in e2.iter_mut().enumerate() {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let a = pool.mul(e3[j], e1[k], span);
        let b = pool.mul(e3[k], e1[j], span);
        *c = pool.sub(a, b, span);
    }
    [e1, e2]
}

impl<'a> ModalStructureLowering<'a> {
    /// Adds the modal coordinates of mount `mount`'s structure: `MOUNT.structure.mode<LABEL>.eta`
    /// and `.rate`, mode by mode; and their base loads from the mount's `frame` and `normal`.
    pub(super) fn add(
        cx: &mut LowerCx,
        mount: &str,
        structure: &'a ModalStructure,
        frame: &MountFrame,
        normal: [ExprId; 3],
    ) -> Self {
        let span = structure.span;
        // One absolute tolerance for every mode of the structure, in units of `atol`: the
        // modal coordinate that moves the structure's most mobile point by 1 m, or moves the
        // mass the modes capture (`max_d Σ_j Γ_jd²`) by 1 m (`η = √M u`), whichever is finer.
        // Not per mode, and bounded by the mass: a mode that barely moves any point may still
        // carry large stresses, and `atol / |φ|` with a tiny φ (one mode's, or every point's)
        // let its error grow unchecked. With one mode, φ = 1/√m and Γ3 = √m: both are √m.
        let reach =
            structure.points.iter().flat_map(|(_, phi)| phi.iter()).fold(0.0f64, |m, p| m.max(p.abs()));
        let captured = (0..3)
            .map(|d| structure.modes.iter().map(|m| m.participation[d] * m.participation[d]).sum::<f64>())
            .fold(0.0f64, f64::max);
        let by_points = if reach > 0.0 { 1.0 / reach } else { f64::INFINITY };
        let by_mass = if captured > 0.0 { captured.sqrt() } else { f64::INFINITY };
        let finest = by_points.min(by_mass);
        let scale = if finest.is_finite() { finest } else { 1.0 };
        let modes = structure
            .modes
            .iter()
            .map(|m| {
                let name = format!("{mount}.structure.mode{}", m.label);
                let states = cx.add_coordinate(&name, ("eta", ETA_UNIT), ("rate", RATE_UNIT), scale, span);
                (states, cx.state(states.q, span), cx.state(states.v, span))
            })
            .collect();
        let loads = base_loads(&mut cx.pool, structure, frame, normal);
        ModalStructureLowering { structure, modes, loads }
    }

    /// `Σ_j c_j x_j` over the modes with `c_j ≠ 0` (`x` the coordinates or their rates).
    fn modal_sum(&self, pool: &mut ExprPool, coefficients: &[f64], rates: bool) -> ExprId {
        let span = self.structure.span;
        let mut sum = pool.constant(0.0, span);
        for (&c, &(_, eta, rate)) in coefficients.iter().zip(&self.modes) {
            if c != 0.0 {
                let k = pool.constant(c, span);
                let term = pool.mul(k, if rates { rate } else { eta }, span);
                sum = pool.add(sum, term, span);
            }
        }
        sum
    }

    /// `Σ_j φ_j(c)²` at contact point `point`: the inverse of the structure's effective mass
    /// there (kg⁻¹).
    pub(super) fn flexibility(&self, point: usize) -> f64 {
        self.shapes(point).iter().map(|p| p * p).sum()
    }

    /// The mode shapes at contact point `point`, one per mode.
    pub(super) fn shapes(&self, point: usize) -> &'a [f64] {
        &self.structure.points[point].1
    }

    /// The e3 displacement `u_c` and velocity `u̇_c` of contact point `point`, m and m/s.
    pub(super) fn point_motion(&self, pool: &mut ExprPool, point: usize) -> (ExprId, ExprId) {
        let phi = &self.structure.points[point].1;
        (self.modal_sum(pool, phi, false), self.modal_sum(pool, phi, true))
    }

    /// The stress at hot spot `hotspot`, `Σ_j σ_j(h) η_j`, Pa.
    pub(super) fn stress(&self, pool: &mut ExprPool, hotspot: usize) -> ExprId {
        self.modal_sum(pool, &self.structure.hotspots[hotspot].1, false)
    }

    /// The rate states of the modes, in order.
    pub(super) fn rate_states(&self) -> Vec<u32> {
        self.modes.iter().map(|(s, _, _)| s.v).collect()
    }

    /// The rates as expressions, in order.
    pub(super) fn rates(&self) -> Vec<ExprId> {
        self.modes.iter().map(|&(_, _, rate)| rate).collect()
    }

    /// The modal equations, with `forces` the contacts standing on the structure: each its
    /// point and its force on the particle (the structure takes it with the opposite sign).
    pub(super) fn equations(&self, cx: &mut LowerCx, forces: &[(usize, ExprId)], rhs: &mut [ExprId]) {
        let span = self.structure.span;
        let pool = &mut cx.pool;
        for (j, ((m, &(states, eta, rate)), &load)) in
            self.structure.modes.iter().zip(&self.modes).zip(&self.loads).enumerate()
        {
            // η̈ = −2 ζ ω η̇ − ω² η − Γ · f_B − Σ_c φ_j(c) F_c
            let two_omega = pool.constant(2.0 * m.omega, span);
            let damping = pool.mul(two_omega, m.damping, span);
            let damper = pool.mul(damping, rate, span);
            let omega2 = pool.constant(m.omega * m.omega, span);
            let spring = pool.mul(omega2, eta, span);
            let mut acc = pool.add(damper, spring, span);
            acc = pool.add(acc, load, span);
            for &(point, force) in forces {
                let phi = self.structure.points[point].1[j];
                if phi != 0.0 {
                    let k = pool.constant(phi, span);
                    let term = pool.mul(k, force, span);
                    acc = pool.add(acc, term, span);
                }
            }
            rhs[states.q as usize] = rate;
            rhs[states.v as usize] = pool.neg(acc, span);
        }
    }

    /// What the start solver needs: per mode, `ω²` and the static load `−Γ · f_B(0)`.
    pub(super) fn start(&self, cx: &mut LowerCx) -> Vec<StartMode> {
        let span = self.structure.span;
        self.structure
            .modes
            .iter()
            .zip(&self.modes)
            .zip(&self.loads)
            .map(|((m, &(states, _, _)), &load)| StartMode {
                states,
                stiffness: m.omega * m.omega,
                load: cx.pool.neg(load, span),
            })
            .collect()
    }
}

/// `Γ_j · f_B` per mode, with `f_B` the mount's specific force in the mount frame.
fn base_loads(
    pool: &mut ExprPool,
    structure: &ModalStructure,
    frame: &MountFrame,
    normal: [ExprId; 3],
) -> Vec<ExprId> {
    let span = structure.span;
    let [e1, e2] = frame_axes(pool, structure.e1, normal, span);
    let lateral = |pool: &mut ExprPool, axis: [ExprId; 3]| {
        let mut sum = pool.mul(axis[0], frame.f_p[0], span);
        for (&a, &f) in axis.iter().zip(&frame.f_p).skip(1) {
            let p = pool.mul(a, f, span);
            sum = pool.add(sum, p, span);
        }
        sum
    };
    let uses = |d: usize| structure.modes.iter().any(|m| m.participation[d] != 0.0);
    let f_b1 = uses(0).then(|| lateral(pool, e1));
    let f_b2 = uses(1).then(|| lateral(pool, e2));
    let f_b = [f_b1, f_b2, Some(frame.s)];
    structure
        .modes
        .iter()
        .map(|m| {
            let mut load = pool.constant(0.0, span);
            for (d, f) in f_b.iter().enumerate() {
                if let (Some(f), gamma) = (*f, m.participation[d])
                    && gamma != 0.0
                {
                    let g = pool.constant(gamma, span);
                    let term = pool.mul(g, f, span);
                    load = pool.add(load, term, span);
                }
            }
            load
        })
        .collect()
}
