//! The bolted joints of the box's back plate, each reinforced by a doubler plate: their
//! stiffness and the bending stress at the bolt hole, in closed form.
//!
//! Normal to the hull (e2), the back plate and its doubler round a bolt are an annular
//! plate: clamped by the washer at its inner radius `r0` (a rigid ring: no slope), clamped
//! where the surrounding box holds it at the outer radius `a`, loaded by the bolt's pull `P`
//! through the washer. The doubler covers the annulus out to `a` and is welded round its
//! edge only, so the two plates bend together (one curvature) but slide on each other
//! (no shear between them): the stack's rigidity is the sum of the two, `D = D_plate +
//! D_doubler`, the lower bound of a stack's (fully bonded it would be `D` of the summed
//! thickness, 2.6 times more at 2 + 5 mm). Axisymmetric Kirchhoff bending gives it exactly
//! (Timoshenko and Woinowsky-Krieger §19, §20): `w(r) = A + B r² + C ln r + E r² ln r` with
//! `E = P / (8 π D)` (the shear carried through every circle), and `w'(r0) = w'(a) = w(a)
//! = 0`. Its stiffness is `P / w(r0)`. The nominal stress is the radial surface bending
//! stress at the washer's edge in the thicker layer (each layer carries the moment in
//! proportion to its rigidity: `σ_i = 6 M_r t_i / Σ t³`), `M_r = −D (w'' + ν w'/r)`.
//!
//! The bolt hole's stress is that nominal stress times the stress concentration factor of
//! a circular hole in a plate under out-of-plane bending: Roark's Formulas for Stress and
//! Strain (Young and Budynas, 7th ed., Table 17.1, "circular hole in an infinite plate,
//! out-of-plane bending"), whose fit to Reissner's thick-plate solution for simple bending
//! is `K_t = 1.79 + 0.25 / (0.39 + d/t) + 0.81 / (1 + (d/t)²) − 0.26 / (1 + (d/t)³)`, `d`
//! the hole's diameter, `t` the layer's thickness; it meets Kirsch's 3 as `d/t → 0` and
//! Goodier's thin-plate `(5 + 3ν)/(3 + ν)` as `d/t → ∞`. At the washer's clamped edge the
//! hoop moment is `ν M_r`, between that table's simple bending and its isotropic bending
//! (`K_t = 2` at every `d/t`); the simple-bending value is taken, 2.00 at this hole.
//!
//! In the plate's plane (e1, e3) a bolt is a single-shear lap joint, whose flexibility is
//! Huth's empirical formula for bolted metallic joints (Huth 1986, ASTM STP 927):
//! `C = ((t1 + t2) / (2 d))^(2/3) · 3 · (1/(t1 E) + 1/(t2 E) + 1/(2 t1 E) + 1/(2 t2 E))`.
//!
//! `t1` is the stack's thickness (back plate and doubler), `t2` the hull's.
//!
//! Not here: the bearing stress of the in-plane load (at the hole's edge, across the
//! bending's direction; a few MPa per bolt under the loaded box at 1 g), contact of the
//! back plate with the hull (the joint is linear both ways), the doubler's weld toe at `a`
//! (its moment is below the washer's edge: `checks.rs`).

use std::f64::consts::PI;

use super::plate::Sheet;

/// One bolted joint of the back plate to the hull, through a doubler.
#[derive(Clone, Copy, Debug)]
pub struct BoltPatch {
    /// The back plate.
    pub sheet: Sheet,
    /// The doubler plate's thickness, m (the same steel as the back plate; 0 for none).
    pub doubler_thickness: f64,
    /// The bolt hole's diameter, m.
    pub hole_diameter: f64,
    /// The washer's outer radius `r0`, m.
    pub washer_radius: f64,
    /// The radius `a` at which the box holds the plate, m.
    pub clamp_radius: f64,
    /// The bolt's diameter `d`, m.
    pub bolt_diameter: f64,
    /// The hull plate's thickness, m.
    pub hull_thickness: f64,
}

/// The coefficients `(B, C, E)` of the annulus under a unit pull (`A` is not needed: only
/// differences of `w` and its derivatives are).
fn annulus(patch: &BoltPatch) -> (f64, f64, f64) {
    let (r0, a) = (patch.washer_radius, patch.clamp_radius);
    let e = 1.0 / (8.0 * PI * patch.flexural_rigidity());
    // w' = 2 B r + C / r + E (2 r ln r + r) vanishes at r0 and at a.
    let g = |r: f64| r * r * (2.0 * r.ln() + 1.0);
    let b = -e * (g(a) - g(r0)) / (2.0 * (a * a - r0 * r0));
    let c = -2.0 * b * a * a - e * g(a);
    (b, c, e)
}

impl BoltPatch {
    /// The doubler as a sheet.
    pub fn doubler(&self) -> Sheet {
        Sheet { thickness: self.doubler_thickness, ..self.sheet }
    }

    /// The stack's flexural rigidity, the two plates bending unbonded: `D_plate + D_doubler`,
    /// N·m.
    pub fn flexural_rigidity(&self) -> f64 {
        self.sheet.flexural_rigidity() + self.doubler().flexural_rigidity()
    }

    /// The thickness of the layer that sees the higher stress, the thicker one, m.
    pub fn hot_layer_thickness(&self) -> f64 {
        self.sheet.thickness.max(self.doubler_thickness)
    }

    /// The stack's thickness, m.
    pub fn stack_thickness(&self) -> f64 {
        self.sheet.thickness + self.doubler_thickness
    }

    /// The deflection at radius `r` per newton of pull, m/N, zero at the clamp circle.
    pub fn deflection(&self, r: f64) -> f64 {
        let (b, c, e) = annulus(self);
        let a = self.clamp_radius;
        let w = |r: f64| b * r * r + c * r.ln() + e * r * r * r.ln();
        w(r) - w(a)
    }

    /// The slope `w'(r)` per newton of pull, 1/N.
    pub fn slope(&self, r: f64) -> f64 {
        let (b, c, e) = annulus(self);
        2.0 * b * r + c / r + e * (2.0 * r * r.ln() + r)
    }

    /// The deflection of the washer relative to the clamp circle per newton of pull, m/N.
    pub fn compliance(&self) -> f64 {
        self.deflection(self.washer_radius)
    }

    /// Stiffness normal to the hull, N/m.
    pub fn normal_stiffness(&self) -> f64 {
        1.0 / self.compliance()
    }

    /// The radial bending moment per unit length at radius `r` per newton of pull,
    /// `M_r = −D (w'' + ν w'/r)`, N·m/m/N.
    pub fn radial_moment(&self, r: f64) -> f64 {
        let (b, c, e) = annulus(self);
        let curvature = 2.0 * b - c / (r * r) + e * (2.0 * r.ln() + 3.0);
        -self.flexural_rigidity() * (curvature + self.sheet.poisson * self.slope(r) / r)
    }

    /// The surface bending stress of a layer of thickness `t` of the stack under a moment
    /// per unit length `m` of the whole stack, Pa: its share `m D_t / D` over its section
    /// modulus `t² / 6`.
    pub fn layer_stress(&self, m: f64, t: f64) -> f64 {
        let cubes = self.sheet.thickness.powi(3) + self.doubler_thickness.powi(3);
        6.0 * m * t / cubes
    }

    /// The nominal surface bending stress at the washer's edge, in the hot layer, per
    /// newton of pull, Pa/N.
    pub fn stress_per_newton(&self) -> f64 {
        self.layer_stress(self.radial_moment(self.washer_radius).abs(), self.hot_layer_thickness())
    }

    /// The bolt hole's stress concentration factor in the hot layer (Roark, Table 17.1: a
    /// circular hole in a plate under simple bending).
    pub fn stress_concentration(&self) -> f64 {
        hole_in_bending_kt(self.hole_diameter / self.hot_layer_thickness())
    }

    /// Stiffness in the hull's plane (Huth), N/m.
    pub fn in_plane_stiffness(&self) -> f64 {
        let (t1, t2, d) = (self.stack_thickness(), self.hull_thickness, self.bolt_diameter);
        let e = self.sheet.youngs_modulus;
        let flexibility = ((t1 + t2) / (2.0 * d)).powf(2.0 / 3.0)
            * 3.0
            * (1.0 / (t1 * e) + 1.0 / (t2 * e) + 1.0 / (2.0 * t1 * e) + 1.0 / (2.0 * t2 * e));
        1.0 / flexibility
    }
}

/// The stress concentration factor of a circular hole of diameter `d` in a plate of
/// thickness `t` under simple bending, as a function of `d / t` (Roark, Table 17.1, the fit
/// to Reissner's solution, ν = 0.3).
pub fn hole_in_bending_kt(d_over_t: f64) -> f64 {
    let x = d_over_t;
    1.79 + 0.25 / (0.39 + x) + 0.81 / (1.0 + x * x) - 0.26 / (1.0 + x.powi(3))
}
