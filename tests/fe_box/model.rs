//! The stowage box as a small finite-element model: the floor a plate mesh (`plate.rs`)
//! hung in a rigid shell of walls and lid, the shell held to the hull by four bolts, and
//! its normal modes in the mount frame.
//!
//! Coordinates: origin at the floor's centre, x = e1 (hull forward), y = e2 (hull left,
//! toward the hull side the box hangs on), z = e3 (up, the mount normal). The box is the
//! seed paper's (§ "Stowage box"): 1.6 m along x, 0.5 m deep along y, 0.6 m tall, 39 kg,
//! bolted through its back plate (`y = +0.25 m`) at four points 0.6 m apart side to side
//! and 0.2 m vertically about the plate's centre, as the paper's is (its FE model holds the
//! box at these four attachments). Each bolt goes through a 5 mm steel doubler, 200 mm
//! square, welded round its edge to the inside of the back plate: without one, the 2 mm
//! plate round the washer is so soft (10⁶ N/m per bolt) that the box nods on its bolts at
//! 12.6 Hz, in the road's 1-20 Hz band, and the plate's bending there under the rated load
//! is past the steel's strength. The doublers are part of the box's 39 kg.
//!
//! The generalised coordinates are the shell's rigid motion `(t1, t2, t3, θ1, θ2, θ3)` at
//! the origin, then the floor's deflection relative to the shell, `w_rel`, on the mesh's
//! free degrees of freedom (`w_rel = 0` along the seams, where the walls hold the floor:
//! each wall is 0.6 m deep in its own plane, so it does not bend with the floor). The
//! floor's total deflection is `t3 + θ1 y − θ2 x + w_rel`; in its own plane it moves with
//! the shell. What bends: the floor (plate elements), the seams (a rotational spring per
//! unit length, each wall a 2 mm strip from the floor to the lid, pinned at the lid:
//! `k_θ = 3 D / h`), and the back plate and doubler round each bolt (`bolt.rs`). What does
//! not: the
//! walls and lid, whose own panel modes are left out (no contact point or hot spot is on
//! them; they are a rigid body of their mass).
//!
//! Not here: the CSV file (`fe_box.rs`), the closed forms (`plate.rs`, `bolt.rs`).

use nalgebra::{DMatrix, DVector, Matrix3, SymmetricEigen, Vector3};

use super::bolt::BoltPatch;
use super::plate::{self, Edge, Mesh, PointField, Sheet};

/// Standard gravity for "per g", m/s² (the paper's 9.81, as MODEL.md §6).
pub const G: f64 = 9.81;

/// Steel, as the issue asks: E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³, and the paper's 2.0 mm.
pub const STEEL_2MM: Sheet =
    Sheet { youngs_modulus: 210e9, poisson: 0.3, density: 7850.0, thickness: 2.0e-3 };

/// The box's size along x, y, z, m (the paper's 1.6 × 0.5 × 0.6 m).
pub const SIZE: [f64; 3] = [1.6, 0.5, 0.6];
/// The box's mass, kg (the paper's 39 kg).
pub const TOTAL_MASS: f64 = 39.0;
/// The floor mesh: 16 × 6 elements of 0.1 × 0.083 m.
pub const MESH: Mesh = Mesh { lx: SIZE[0], ly: SIZE[1], nx: 16, ny: 6 };
/// The bolts' x (side to side) and z (above the floor): 0.6 m and 0.2 m apart about the
/// back plate's centre.
pub const BOLT_X: [f64; 2] = [-0.3, 0.3];
/// See `BOLT_X`.
pub const BOLT_Z: [f64; 2] = [0.2, 0.4];
/// The bolted joints: M10 bolts in 11 mm holes (ISO 273, medium) through the 2 mm back
/// plate and a 5 mm doubler, washers of 20 mm outside diameter, the stack taken as clamped
/// 0.1 m from each bolt (half the bolts' vertical pitch, the doubler's half-width), into a
/// hull plate of 10 mm.
pub const BOLT_PATCH: BoltPatch = BoltPatch {
    sheet: STEEL_2MM,
    doubler_thickness: 5.0e-3,
    hole_diameter: 0.011,
    washer_radius: 0.010,
    clamp_radius: 0.1,
    bolt_diameter: 0.010,
    hull_thickness: 0.010,
};

/// The named floor points (the contact points of the modal file), `(name, x, y)`: the
/// centre, and the centres of the front and rear halves of the floor.
pub const FLOOR_POINTS: [(&str, f64, f64); 3] =
    [("floor_centre", 0.0, 0.0), ("floor_front", 0.4, 0.0), ("floor_rear", -0.4, 0.0)];

/// The weld hot spot: the floor's upper surface at the floor-to-back-plate seam, mid-length,
/// the bending stress across the seam, `6 M / t²` with `M` the seam's moment (positive in
/// tension, as when the floor is loaded down).
pub const WELD_POINT: (f64, f64) = (0.0, 0.25);
/// The bolt-hole hot spot: the upper rear bolt (it pulls when the floor is loaded down).
pub const HOT_BOLT: (f64, f64) = (BOLT_X[0], BOLT_Z[1]);
/// The doublers' side, m: square, centred on each bolt, the annulus's clamp circle
/// inscribed.
pub const DOUBLER_SIDE: f64 = 0.2;

/// The assembled structure: mass and stiffness over the generalised coordinates, and the
/// rows that read physical quantities out of them.
pub struct Structure {
    /// Mass matrix, kg (and kg·m, kg·m² on the rotations).
    pub mass: DMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: DMatrix<f64>,
    /// e3 displacement at each of `FLOOR_POINTS`, m per unit coordinate.
    pub point_rows: Vec<DVector<f64>>,
    /// The weld's stress, Pa per unit coordinate.
    pub weld_row: DVector<f64>,
    /// The hot bolt's pull on the back plate (positive pulling the box off the hull), N.
    pub bolt_pull_row: DVector<f64>,
    /// Nominal bending stress at the bolt hole per newton of pull, Pa/N (before `K_t`).
    pub bolt_stress_per_newton: f64,
    /// The bolt hole's stress concentration factor.
    pub bolt_kt: f64,
    /// The floor's mass, kg.
    pub floor_mass: f64,
    /// The four doublers, kg.
    pub doubler_mass: f64,
    /// The rest of the box (walls and lid), kg.
    pub shell_mass: f64,
    /// The seams' rotational stiffness, N·m/rad per m.
    pub seam_stiffness: f64,
    /// Bolt stiffness normal to the hull (e2) and in its plane (e1, e3), N/m.
    pub bolt_stiffness: (f64, f64),
}

/// `[r×]`, the matrix of `v ↦ r × v`.
fn cross_matrix(r: Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// The 6×6 rigid-body mass of thin rectangular panels about the origin, for the
/// coordinates `(t, θ)` with a point's displacement `t + θ × r`: `[[m I, −m [c×]], [m [c×],
/// J]]`, `J = tr(S) I − S`, `S = ∫ r rᵀ dm`. A panel is (centre, edge vector 1, edge vector 2)
/// at an area density `mu`.
fn rigid_panels_mass(panels: &[(Vector3<f64>, Vector3<f64>, Vector3<f64>)], mu: f64) -> DMatrix<f64> {
    let mut out = DMatrix::zeros(6, 6);
    for &(centre, u, v) in panels {
        let m = mu * u.norm() * v.norm();
        let second = m * (centre * centre.transpose() + u * u.transpose() / 12.0 + v * v.transpose() / 12.0);
        let inertia = Matrix3::identity() * second.trace() - second;
        let coupling = -m * cross_matrix(centre);
        for r in 0..3 {
            out[(r, r)] += m;
            for c in 0..3 {
                out[(r, 3 + c)] += coupling[(r, c)];
                out[(3 + c, r)] += coupling[(r, c)];
                out[(3 + r, 3 + c)] += inertia[(r, c)];
            }
        }
    }
    out
}

/// The walls and lid as panels: back plate, front wall, the two ends, the lid.
pub fn shell_panels() -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let [lx, ly, h] = SIZE;
    let (ex, ey, ez) = (Vector3::x() * lx, Vector3::y() * ly, Vector3::z() * h);
    vec![
        (Vector3::new(0.0, ly / 2.0, h / 2.0), ex, ez),
        (Vector3::new(0.0, -ly / 2.0, h / 2.0), ex, ez),
        (Vector3::new(-lx / 2.0, 0.0, h / 2.0), ey, ez),
        (Vector3::new(lx / 2.0, 0.0, h / 2.0), ey, ez),
        (Vector3::new(0.0, 0.0, h), ex, ey),
    ]
}

/// The doublers as panels, one per bolt, in the back plate's plane.
pub fn doubler_panels() -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let (ex, ez) = (Vector3::x() * DOUBLER_SIDE, Vector3::z() * DOUBLER_SIDE);
    let mut panels = Vec::new();
    for &bx in &BOLT_X {
        for &bz in &BOLT_Z {
            panels.push((Vector3::new(bx, SIZE[1] / 2.0, bz), ex, ez));
        }
    }
    panels
}

/// `B` with `B (t, θ) = t + θ × r`, the displacement of a point `r` of the shell.
pub fn rigid_point_map(r: Vector3<f64>) -> nalgebra::Matrix3x6<f64> {
    let mut map = nalgebra::Matrix3x6::zeros();
    map.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::identity());
    map.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-cross_matrix(r)));
    map
}

/// Builds the structure.
pub fn build() -> Structure {
    build_with(BOLT_PATCH)
}

/// Builds the structure with the bolted joints `patch` (the doublers' mass follows their
/// thickness).
pub fn build_with(patch: BoltPatch) -> Structure {
    let mesh = MESH;
    let sheet = STEEL_2MM;
    let fixed = mesh.simply_supported_dofs();
    let free: Vec<usize> = (0..mesh.n_dofs()).filter(|&dof| !fixed[dof]).collect();
    let n = 6 + free.len();

    // The floor's nodal values of the total field, from the coordinates: `total` with the
    // shell's tilt and heave, `relative` without (what the seams' springs see).
    let mut relative = DMatrix::zeros(mesh.n_dofs(), n);
    for (column, &dof) in free.iter().enumerate() {
        relative[(dof, 6 + column)] = 1.0;
    }
    let mut total = relative.clone();
    for (i, j, x, y) in mesh.nodes() {
        // w = t3 + θ1 y − θ2 x: w_x = −θ2, w_y = θ1, w_xy = 0.
        total[(mesh.dof(i, j, plate::W), 2)] = 1.0;
        total[(mesh.dof(i, j, plate::W), 3)] = y;
        total[(mesh.dof(i, j, plate::W), 4)] = -x;
        total[(mesh.dof(i, j, plate::W_X), 4)] = -1.0;
        total[(mesh.dof(i, j, plate::W_Y), 3)] = 1.0;
    }

    let floor_mass = sheet.areal_density() * mesh.lx * mesh.ly;
    let doubler_density = patch.doubler().areal_density();
    let doubler_mass = doubler_density * DOUBLER_SIDE * DOUBLER_SIDE * doubler_panels().len() as f64;
    let shell_mass = TOTAL_MASS - floor_mass - doubler_mass;
    let panels = shell_panels();
    let shell_area: f64 = panels.iter().map(|(_, u, v)| u.norm() * v.norm()).sum();

    let mut mass = total.transpose() * plate::mass(&mesh, &sheet) * &total;
    let mut rigid_mass = rigid_panels_mass(&panels, shell_mass / shell_area)
        + rigid_panels_mass(&doubler_panels(), doubler_density);
    // The floor in its own plane moves with the shell: u1 = t1 − θ3 y, u2 = t2 + θ3 x.
    rigid_mass[(0, 0)] += floor_mass;
    rigid_mass[(1, 1)] += floor_mass;
    rigid_mass[(5, 5)] += floor_mass * (mesh.lx.powi(2) + mesh.ly.powi(2)) / 12.0;
    let mut rigid_block = mass.view_mut((0, 0), (6, 6));
    rigid_block += &rigid_mass;

    let seam_stiffness = 3.0 * sheet.flexural_rigidity() / SIZE[2];
    let seams: Vec<(Edge, f64)> =
        [Edge::South, Edge::North, Edge::West, Edge::East].iter().map(|&e| (e, seam_stiffness)).collect();
    let floor_stiffness =
        plate::bending_stiffness(&mesh, &sheet) + plate::edge_rotation_springs(&mesh, &seams);
    let mut stiffness = relative.transpose() * floor_stiffness * &relative;

    let (k_normal, k_plane) = (patch.normal_stiffness(), patch.in_plane_stiffness());
    let bolt_springs = Matrix3::from_diagonal(&Vector3::new(k_plane, k_normal, k_plane));
    let mut bolt_pull_row = DVector::zeros(n);
    for &bx in &BOLT_X {
        for &bz in &BOLT_Z {
            let map = rigid_point_map(Vector3::new(bx, SIZE[1] / 2.0, bz));
            let k = map.transpose() * bolt_springs * map;
            let mut rigid_block = stiffness.view_mut((0, 0), (6, 6));
            rigid_block += &k;
            if (bx, bz) == HOT_BOLT {
                // The plate moving off the hull (−e2) pulls on the bolt.
                for c in 0..6 {
                    bolt_pull_row[c] = -k_normal * map[(1, c)];
                }
            }
        }
    }

    let to_coordinates = |row: DVector<f64>| total.transpose() * row;
    let point_rows = FLOOR_POINTS
        .iter()
        .map(|&(_, x, y)| {
            to_coordinates(plate::point_row(&mesh, &sheet, x, y, PointField::Deflection).unwrap())
        })
        .collect();
    // The seam's moment is its spring's, `k_θ` times the floor's slope relative to the wall
    // (by the edge's equilibrium the floor's bending moment there, `−D w_yy`, which the
    // element's curvature gives only to 5 % on this mesh, its slope to 2e-6: `checks.rs`).
    let seam_slope = plate::point_row(&mesh, &sheet, WELD_POINT.0, WELD_POINT.1, PointField::SlopeY).unwrap();
    let weld_row = relative.transpose() * seam_slope * (6.0 * seam_stiffness / sheet.thickness.powi(2));

    Structure {
        mass,
        stiffness,
        point_rows,
        weld_row,
        bolt_pull_row,
        bolt_stress_per_newton: patch.stress_per_newton(),
        bolt_kt: patch.stress_concentration(),
        floor_mass,
        doubler_mass,
        shell_mass,
        seam_stiffness,
        bolt_stiffness: (k_normal, k_plane),
    }
}

impl Structure {
    /// Number of generalised coordinates.
    pub fn n(&self) -> usize {
        self.mass.nrows()
    }

    /// The rigid translation along `e_d` (d = 0, 1, 2): the shell's `t_d = 1`, nothing else.
    pub fn translation(&self, d: usize) -> DVector<f64> {
        let mut r = DVector::zeros(self.n());
        r[d] = 1.0;
        r
    }
}

/// The normal modes: `K φ = ω² M φ`, `φᵀ M φ = 1`, ascending.
pub struct Modes {
    /// `ω_j²`, rad²/s².
    pub omega_squared: Vec<f64>,
    /// The mode shapes as columns.
    pub shapes: DMatrix<f64>,
}

/// Solves the generalised symmetric eigenproblem by the Cholesky factor of the mass,
/// `M = L Lᵀ`: the modes of `L⁻¹ K L⁻ᵀ` are `Lᵀ φ`. Each mode's sign makes a fixed generic
/// combination of its coordinates positive, so the file does not depend on the solver's
/// choice of sign.
pub fn solve(structure: &Structure) -> Modes {
    let l = structure.mass.clone().cholesky().expect("the mass matrix is positive definite").l();
    let l_inv_k = l.solve_lower_triangular(&structure.stiffness).expect("L is regular");
    let a = l.solve_lower_triangular(&l_inv_k.transpose()).expect("L is regular");
    let a = (&a + a.transpose()) / 2.0;
    let eigen = SymmetricEigen::new(a);
    let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let sorted = DMatrix::from_fn(structure.n(), order.len(), |r, c| eigen.eigenvectors[(r, order[c])]);
    let mut shapes = l.transpose().solve_upper_triangular(&sorted).expect("L is regular");
    let generic = DVector::from_fn(structure.n(), |i, _| (0.7 + 1.3 * i as f64).sin());
    for mut column in shapes.column_iter_mut() {
        if column.dot(&generic) < 0.0 {
            column.neg_mut();
        }
    }
    Modes { omega_squared: order.iter().map(|&i| eigen.eigenvalues[i]).collect(), shapes }
}
