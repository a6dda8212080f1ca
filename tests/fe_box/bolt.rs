//! The bolted joints of the box's back plate: their stiffness and the bending stress at
//! the bolt hole, in closed form.
//!
//! Normal to the hull (e2), the back plate round a bolt is an annular plate: clamped by the
//! washer at its inner radius `r0` (a rigid ring: no slope), clamped where the surrounding
//! box holds it at the outer radius `a`, loaded by the bolt's pull `P` through the washer.
//! Axisymmetric Kirchhoff bending gives it exactly (Timoshenko and Woinowsky-Krieger §19,
//! §20): `w(r) = A + B r² + C ln r + E r² ln r` with `E = P / (8 π D)` (the shear carried
//! through every circle), and `w'(r0) = w'(a) = w(a) = 0`. Its stiffness is `P / w(r0)` and
//! the bolt hole's stress is the radial surface bending stress at the washer's edge,
//! `6 |M_r(r0)| / t²`, `M_r = −D (w'' + ν w'/r)`.
//!
//! In the plate's plane (e1, e3) a bolt is a single-shear lap joint, whose flexibility is
//! Huth's empirical formula for bolted metallic joints (Huth 1986, ASTM STP 927):
//! `C = ((t1 + t2) / (2 d))^(2/3) · 3 · (1/(t1 E) + 1/(t2 E) + 1/(2 t1 E) + 1/(2 t2 E))`.
//!
//! Not here: the bearing stress of the in-plane load (a tenth of the bending stress at
//! these loads), contact of the back plate with the hull (the joint is linear both ways).

use std::f64::consts::PI;

use super::plate::Sheet;

/// One bolted joint of the back plate to the hull.
#[derive(Clone, Copy, Debug)]
pub struct BoltPatch {
    /// The back plate.
    pub sheet: Sheet,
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
    let e = 1.0 / (8.0 * PI * patch.sheet.flexural_rigidity());
    // w' = 2 B r + C / r + E (2 r ln r + r) vanishes at r0 and at a.
    let g = |r: f64| r * r * (2.0 * r.ln() + 1.0);
    let b = -e * (g(a) - g(r0)) / (2.0 * (a * a - r0 * r0));
    let c = -2.0 * b * a * a - e * g(a);
    (b, c, e)
}

impl BoltPatch {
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
        -self.sheet.flexural_rigidity() * (curvature + self.sheet.poisson * self.slope(r) / r)
    }

    /// The surface bending stress at the washer's edge per newton of pull, Pa/N.
    pub fn stress_per_newton(&self) -> f64 {
        6.0 * self.radial_moment(self.washer_radius).abs() / self.sheet.thickness.powi(2)
    }

    /// Stiffness in the hull's plane (Huth), N/m.
    pub fn in_plane_stiffness(&self) -> f64 {
        let (t1, t2, d) = (self.sheet.thickness, self.hull_thickness, self.bolt_diameter);
        let e = self.sheet.youngs_modulus;
        let flexibility = ((t1 + t2) / (2.0 * d)).powf(2.0 / 3.0)
            * 3.0
            * (1.0 / (t1 * e) + 1.0 / (t2 * e) + 1.0 / (2.0 * t1 * e) + 1.0 / (2.0 * t2 * e));
        1.0 / flexibility
    }
}
