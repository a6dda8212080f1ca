//! The elements of the box model against closed forms: the plate mesh against Timoshenko's,
//! Navier's and Lévy's series (and converging under refinement), the bolt annulus against
//! the clamped circular plate under a point load, the bolt hole's stress concentration
//! against its two closed-form limits. The closed forms are checked against each
//! other first where two exist.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use super::bolt::{self, BoltPatch};
use super::model::STEEL_2MM;
use super::plate::{self, Edge, Mesh, PointField};

/// Solves `K u = f` on the degrees of freedom `fixed` leaves free, the fixed ones zero.
fn solve_supported(stiffness: &DMatrix<f64>, load: &DVector<f64>, fixed: &[bool]) -> DVector<f64> {
    let free: Vec<usize> = (0..fixed.len()).filter(|&i| !fixed[i]).collect();
    let k = DMatrix::from_fn(free.len(), free.len(), |r, c| stiffness[(free[r], free[c])]);
    let f = DVector::from_fn(free.len(), |r, _| load[free[r]]);
    let u = k.cholesky().expect("a supported plate is stiff").solve(&f);
    let mut full = DVector::zeros(fixed.len());
    for (r, &dof) in free.iter().enumerate() {
        full[dof] = u[r];
    }
    full
}

/// The floor-sized plate on the mesh `nx × ny`, simply supported, with rotational springs
/// `k_theta` on its long edges, under a unit centre load (`point`) or a unit pressure: the
/// `field` at `(x, y)`.
fn fe_reading(nx: usize, ny: usize, k_theta: f64, point: bool, (x, y, field): (f64, f64, PointField)) -> f64 {
    let mesh = Mesh { lx: 1.6, ly: 0.5, nx, ny };
    let sheet = STEEL_2MM;
    let stiffness = plate::bending_stiffness(&mesh, &sheet)
        + plate::edge_rotation_springs(&mesh, &[(Edge::South, k_theta), (Edge::North, k_theta)]);
    let load = if point {
        plate::point_row(&mesh, &sheet, 0.0, 0.0, PointField::Deflection).unwrap()
    } else {
        plate::uniform_load(&mesh, 1.0)
    };
    let u = solve_supported(&stiffness, &load, &mesh.simply_supported_dofs());
    plate::point_row(&mesh, &sheet, x, y, field).unwrap().dot(&u)
}

/// Timoshenko's series does not depend on which side it sums along; Lévy's solution with
/// no rotational restraint is Navier's; both meet Timoshenko's tables for the square.
#[test]
fn plate_closed_forms_agree_with_each_other() {
    let sheet = STEEL_2MM;
    let d = sheet.flexural_rigidity();
    let (a, b) = (1.6, 0.5);
    let along_a = plate::simply_supported_centre_load(a, b, d, 1.0);
    let along_b = plate::simply_supported_centre_load(b, a, d, 1.0);
    assert!((along_a - along_b).abs() < 1e-13 * along_a, "{along_a:e} {along_b:e}");
    // The square's coefficient in Timoshenko's table 23: 0.01160 p a² / D.
    let square = plate::simply_supported_centre_load(1.0, 1.0, 1.0, 1.0);
    assert!((square - 0.01160).abs() < 0.000005, "{square}");
    let [navier, _, _] = plate::navier_centre_uniform(a, b, &sheet, 1.0, 801);
    let (levy, levy_edge) = plate::levy_uniform(a, b, d, 1.0, 0.0);
    assert!((navier - levy).abs() < 1e-9 * levy, "{navier:e} {levy:e}");
    assert!(levy_edge.abs() < 1e-12, "a simply supported edge carries no moment: {levy_edge:e}");
    // Table 8's square: 0.00406 q a⁴ / D and M_x = M_y = 0.0479 q a² at ν = 0.3.
    let unit = plate::Sheet { thickness: (12.0 * (1.0 - 0.09) / sheet.youngs_modulus).cbrt(), ..sheet };
    let [w, mx, my] = plate::navier_centre_uniform(1.0, 1.0, &unit, 1.0, 2001);
    assert!((unit.flexural_rigidity() - 1.0).abs() < 1e-12);
    assert!(
        (w - 0.00406).abs() < 0.000005 && (mx - 0.0479).abs() < 0.00005 && (mx - my).abs() < 1e-12,
        "{w} {mx} {my}"
    );
    // Table 35 (two edges simply supported, two clamped), the square: w = 0.00192 q a⁴ / D,
    // and the clamped edge's moment −0.0697 q a².
    let (w, edge) = plate::levy_uniform(1.0, 1.0, 1.0, 1.0, 1e12);
    assert!((w - 0.00192).abs() < 0.000005 && (edge + 0.0697).abs() < 0.0005, "{w} {edge}");
}

/// The mesh against the closed forms: a simply supported floor under a centre load and a
/// uniform pressure, and one with the model's seam springs on its long edges; deflections
/// and the surface stresses (`6 M / t²` on the upper surface) at the centre, and at the
/// weld's place on the seam the stress from the element's curvature and the slope (whose
/// spring moment `k_θ w_y` the model takes for the weld). The model's 16 × 6 mesh is within
/// the bound measured for each (the seam's curvature 5 %, its slope 2e-6), and halving the
/// elements divides the error as the element's order says: the deflections under a pressure
/// and the seam's slope by about 16 (h⁴), the rest by about 4 (h²).
#[test]
fn plate_mesh_meets_closed_forms() {
    let sheet = STEEL_2MM;
    let d = sheet.flexural_rigidity();
    let seam = 3.0 * d / 0.6;
    let stress = |moment: f64| 6.0 * moment / sheet.thickness.powi(2);
    let [navier_w, navier_mx, navier_my] = plate::navier_centre_uniform(1.6, 0.5, &sheet, 1.0, 4001);
    let (elastic_w, elastic_edge) = plate::levy_uniform(1.6, 0.5, d, 1.0, seam);
    let centre = |field| (0.0, 0.0, field);
    let cases = [
        (
            "w, centre load",
            0.0,
            true,
            centre(PointField::Deflection),
            plate::simply_supported_centre_load(1.6, 0.5, d, 1.0),
            5e-3,
            3.5,
        ),
        ("w, pressure", 0.0, false, centre(PointField::Deflection), navier_w, 1e-5, 12.0),
        ("sigma_xx, pressure", 0.0, false, centre(PointField::StressXx), stress(navier_mx), 2e-2, 3.5),
        ("sigma_yy, pressure", 0.0, false, centre(PointField::StressYy), stress(navier_my), 2e-2, 3.5),
        ("w, elastic seams", seam, false, centre(PointField::Deflection), elastic_w, 5e-7, 12.0),
        (
            "sigma_yy at the seam",
            seam,
            false,
            (0.0, 0.25, PointField::StressYy),
            stress(elastic_edge),
            6e-2,
            3.5,
        ),
        ("slope at the seam", seam, false, (0.0, 0.25, PointField::SlopeY), elastic_edge / seam, 5e-6, 12.0),
    ];
    for (name, k_theta, point, reading, exact, bound, ratio) in cases {
        let coarse = fe_reading(16, 6, k_theta, point, reading);
        let fine = fe_reading(32, 12, k_theta, point, reading);
        let (coarse_error, fine_error) = ((coarse / exact - 1.0).abs(), (fine / exact - 1.0).abs());
        assert!(coarse_error < bound, "{name}: 16 x 6 is off by {coarse_error:e} of {exact:e}");
        assert!(coarse_error > ratio * fine_error, "{name}: {coarse_error:e}, then {fine_error:e}");
    }
}

/// The annulus with a vanishing washer is the clamped plate under a point load:
/// `w = P a² / (16 π D)`, `M_r(a) = −P / (4 π)`.
#[test]
fn bolt_annulus_tends_to_the_point_loaded_plate() {
    let patch =
        BoltPatch { washer_radius: 1e-6 * super::model::BOLT_PATCH.clamp_radius, ..super::model::BOLT_PATCH };
    let d = patch.flexural_rigidity();
    let a = patch.clamp_radius;
    let exact = a * a / (16.0 * PI * d);
    assert!((patch.compliance() / exact - 1.0).abs() < 1e-8, "{:e} {exact:e}", patch.compliance());
    let moment = -1.0 / (4.0 * PI);
    assert!((patch.radial_moment(a) / moment - 1.0).abs() < 1e-8, "{:e} {moment:e}", patch.radial_moment(a));
}

/// The model's annulus solves its boundary-value problem: no slope at the washer and at
/// the clamp, the slope the derivative of the deflection, the moment `−D (w'' + ν w'/r)`,
/// and the shear through every circle carrying the pull, `2 π r Q_r = −P` (by central
/// differences of the closed form).
#[test]
fn bolt_annulus_solves_its_boundary_value_problem() {
    let patch = super::model::BOLT_PATCH;
    let (r0, a) = (patch.washer_radius, patch.clamp_radius);
    let d = patch.flexural_rigidity();
    let largest_slope =
        (1..100).map(|i| patch.slope(r0 + (a - r0) * i as f64 / 100.0).abs()).fold(0.0, f64::max);
    assert!(patch.slope(r0).abs() < 1e-12 * largest_slope && patch.slope(a).abs() < 1e-12 * largest_slope);
    let h = 1e-5 * a;
    let derivative = |f: &dyn Fn(f64) -> f64, r: f64| (f(r + h) - f(r - h)) / (2.0 * h);
    let laplacian = |r: f64| derivative(&|r| patch.slope(r), r) + patch.slope(r) / r;
    for r in [r0, 0.3 * a, 0.7 * a, a] {
        let slope = derivative(&|r| patch.deflection(r), r);
        assert!((slope - patch.slope(r)).abs() < 1e-7 * largest_slope, "slope at {r}");
        let moment = -d * (derivative(&|r| patch.slope(r), r) + patch.sheet.poisson * patch.slope(r) / r);
        assert!(
            (moment - patch.radial_moment(r)).abs() < 1e-6 * patch.radial_moment(r0).abs(),
            "moment at {r}"
        );
        let shear = -d * derivative(&laplacian, r);
        assert!((2.0 * PI * r * shear + 1.0).abs() < 1e-4, "shear at {r}: {shear:e}");
    }
    // The washer's edge is where the plate bends most: the hot spot.
    assert!(patch.radial_moment(r0).abs() > patch.radial_moment(a).abs());
}

/// Roark's fit for a hole in a bent plate meets the two closed forms it spans: Kirsch's
/// `K_t = 3` of the plate's surface as the hole shrinks against the thickness, Goodier's
/// thin-plate `(5 + 3ν)/(3 + ν)` as it grows (to the fit's two decimals); between them it
/// falls monotonically. The model's hole is in that range.
#[test]
fn bolt_hole_kt_meets_its_limits() {
    let nu = super::model::STEEL_2MM.poisson;
    let goodier = (5.0 + 3.0 * nu) / (3.0 + nu);
    assert!((bolt::hole_in_bending_kt(0.0) - 3.0).abs() < 0.02, "{}", bolt::hole_in_bending_kt(0.0));
    assert!((bolt::hole_in_bending_kt(1e6) - goodier).abs() < 0.005, "{}", bolt::hole_in_bending_kt(1e6));
    let samples: Vec<f64> = (0..200).map(|i| bolt::hole_in_bending_kt(0.05 * i as f64)).collect();
    assert!(samples.windows(2).all(|w| w[1] < w[0]), "K_t is not monotonic in d/t");
    let kt = super::model::BOLT_PATCH.stress_concentration();
    assert!(kt > goodier && kt < 3.0, "{kt}");
}

/// The doubler and the back plate bend as two unbonded plates with one curvature: each
/// layer's moment is the stack's in proportion to its rigidity, and its surface stress
/// that moment over its own section modulus; without a doubler the stack is the plate.
#[test]
fn bolt_stack_shares_the_moment_by_rigidity() {
    let patch = super::model::BOLT_PATCH;
    let (plate, doubler) = (patch.sheet, patch.doubler());
    let total = plate.flexural_rigidity() + doubler.flexural_rigidity();
    assert!((patch.flexural_rigidity() - total).abs() < 1e-12 * total);
    let moment = 1.0;
    for sheet in [plate, doubler] {
        let share = moment * sheet.flexural_rigidity() / total;
        let stress = 6.0 * share / sheet.thickness.powi(2);
        let from_stack = patch.layer_stress(moment, sheet.thickness);
        assert!((from_stack - stress).abs() < 1e-12 * stress, "{from_stack:e} {stress:e}");
    }
    // The curvature is common: each layer's stress is E/(1 − ν²) · t/2 · κ with κ = M / D.
    let curvature = moment / total;
    let thin = -plate.surface_stress_factor() * curvature;
    assert!((patch.layer_stress(moment, plate.thickness) - thin).abs() < 1e-12 * thin);
    let bare = BoltPatch { doubler_thickness: 0.0, ..patch };
    assert!((bare.flexural_rigidity() - plate.flexural_rigidity()).abs() < 1e-15);
    assert!(
        (bare.stress_per_newton() * plate.thickness.powi(2) / 6.0
            - bare.radial_moment(patch.washer_radius).abs())
        .abs()
            < 1e-12
    );
    assert_eq!(patch.hot_layer_thickness(), doubler.thickness);
}
