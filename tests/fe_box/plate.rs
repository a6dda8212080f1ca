//! The floor as a plate-bending mesh: Kirchhoff plate elements of Bogner, Fox and Schmit
//! (1965) on a rectangular grid, and the closed forms that test them.
//!
//! Each node carries four degrees of freedom, `w`, `w_x`, `w_y`, `w_xy` (the transverse
//! displacement along e3 and its derivatives); the element's sixteen shape functions are
//! products of one-dimensional Hermite cubics, so the mesh is conforming and reproduces a
//! linear field exactly (a rigid tilt bends nothing). Stiffness, mass, edge springs and
//! loads are integrated by 4-point Gauss rules, exact for these polynomials. Stresses are
//! the surface bending stresses from the element's curvatures.
//!
//! The closed forms are independent of the element: Timoshenko and Woinowsky-Krieger's
//! single series for a simply supported rectangle under a centre load (§34), Navier's double
//! series for one under a uniform load (§30), and Lévy's solution (§40-§45 in their
//! notation) for a uniform load on a rectangle simply supported on two opposite edges and
//! elastically restrained against rotation on the other two.
//!
//! Not here: in-plane stiffness (the floor's in-plane motion is rigid, `model.rs`), shear
//! deformation (a 2 mm sheet over 0.08 m cells is thin), anything but rectangles.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

/// Degrees of freedom per node: `w`, `w_x`, `w_y`, `w_xy`.
pub const DOFS_PER_NODE: usize = 4;
/// Index of `w` among a node's degrees of freedom.
pub const W: usize = 0;
/// Index of `w_x`.
pub const W_X: usize = 1;
/// Index of `w_y`.
pub const W_Y: usize = 2;

/// An isotropic elastic sheet.
#[derive(Clone, Copy, Debug)]
pub struct Sheet {
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Density, kg/m³.
    pub density: f64,
    /// Thickness, m.
    pub thickness: f64,
}

impl Sheet {
    /// The flexural rigidity `D = E t³ / (12 (1 − ν²))`, N·m.
    pub fn flexural_rigidity(&self) -> f64 {
        self.youngs_modulus * self.thickness.powi(3) / (12.0 * (1.0 - self.poisson * self.poisson))
    }

    /// Mass per unit area, kg/m².
    pub fn areal_density(&self) -> f64 {
        self.density * self.thickness
    }

    /// The stress on the upper surface (`z = +t/2`) per unit curvature `(w_xx, w_yy)`
    /// combination: `σ_xx = −E/(1−ν²) · t/2 · (w_xx + ν w_yy)`, and likewise for `σ_yy`.
    pub fn surface_stress_factor(&self) -> f64 {
        -self.youngs_modulus / (1.0 - self.poisson * self.poisson) * self.thickness / 2.0
    }
}

/// One of the four edges of the rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edge {
    /// `y = −ly/2`.
    South,
    /// `y = +ly/2`.
    North,
    /// `x = −lx/2`.
    West,
    /// `x = +lx/2`.
    East,
}

/// A rectangle `[−lx/2, lx/2] × [−ly/2, ly/2]` cut into `nx × ny` equal elements.
#[derive(Clone, Copy, Debug)]
pub struct Mesh {
    /// Length along x, m.
    pub lx: f64,
    /// Length along y, m.
    pub ly: f64,
    /// Elements along x.
    pub nx: usize,
    /// Elements along y.
    pub ny: usize,
}

impl Mesh {
    /// Element size along x.
    pub fn hx(&self) -> f64 {
        self.lx / self.nx as f64
    }

    /// Element size along y.
    pub fn hy(&self) -> f64 {
        self.ly / self.ny as f64
    }

    /// Number of degrees of freedom.
    pub fn n_dofs(&self) -> usize {
        (self.nx + 1) * (self.ny + 1) * DOFS_PER_NODE
    }

    /// The global index of degree of freedom `k` of node `(i, j)`.
    pub fn dof(&self, i: usize, j: usize, k: usize) -> usize {
        (j * (self.nx + 1) + i) * DOFS_PER_NODE + k
    }

    /// x of node column `i`.
    pub fn node_x(&self, i: usize) -> f64 {
        -self.lx / 2.0 + i as f64 * self.hx()
    }

    /// y of node row `j`.
    pub fn node_y(&self, j: usize) -> f64 {
        -self.ly / 2.0 + j as f64 * self.hy()
    }

    /// Every node as `(i, j, x, y)`.
    pub fn nodes(&self) -> impl Iterator<Item = (usize, usize, f64, f64)> + '_ {
        (0..=self.ny).flat_map(move |j| (0..=self.nx).map(move |i| (i, j, self.node_x(i), self.node_y(j))))
    }

    /// The sixteen global indices of element `(ei, ej)`, in the order of `ShapeValues`.
    fn element_dofs(&self, ei: usize, ej: usize) -> [usize; 16] {
        let mut dofs = [0; 16];
        for (local, dof) in dofs.iter_mut().enumerate() {
            let (corner, k) = (local / DOFS_PER_NODE, local % DOFS_PER_NODE);
            *dof = self.dof(ei + corner % 2, ej + corner / 2, k);
        }
        dofs
    }

    /// The degrees of freedom a simply supported edge fixes: `w` and its tangential slope
    /// on every boundary node (so `w = 0` all along the edge; the normal slope and the
    /// twist stay free).
    pub fn simply_supported_dofs(&self) -> Vec<bool> {
        let mut fixed = vec![false; self.n_dofs()];
        for (i, j, _, _) in self.nodes() {
            if j == 0 || j == self.ny {
                fixed[self.dof(i, j, W)] = true;
                fixed[self.dof(i, j, W_X)] = true;
            }
            if i == 0 || i == self.nx {
                fixed[self.dof(i, j, W)] = true;
                fixed[self.dof(i, j, W_Y)] = true;
            }
        }
        fixed
    }

    /// The elements whose closed rectangle holds `(x, y)`, each with the point's local
    /// coordinates `(ξ, η) ∈ [0, 1]²`. A point on a shared edge or node is in each of them.
    fn elements_at(&self, x: f64, y: f64) -> Vec<(usize, usize, f64, f64)> {
        let slack = 1e-9;
        let mut found = Vec::new();
        for ej in 0..self.ny {
            for ei in 0..self.nx {
                let xi = (x - self.node_x(ei)) / self.hx();
                let eta = (y - self.node_y(ej)) / self.hy();
                if (-slack..=1.0 + slack).contains(&xi) && (-slack..=1.0 + slack).contains(&eta) {
                    found.push((ei, ej, xi.clamp(0.0, 1.0), eta.clamp(0.0, 1.0)));
                }
            }
        }
        found
    }
}

/// The four 1-D Hermite cubics on an element of length `h` at `ξ ∈ [0, 1]` (value at the
/// first node, slope at the first node, value at the second, slope at the second): their
/// values, first and second derivatives along the physical coordinate.
fn hermite(xi: f64, h: f64) -> [[f64; 4]; 3] {
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        [1.0 - 3.0 * x2 + 2.0 * x3, h * (xi - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, h * (x3 - x2)],
        [
            (6.0 * x2 - 6.0 * xi) / h,
            1.0 - 4.0 * xi + 3.0 * x2,
            (6.0 * xi - 6.0 * x2) / h,
            3.0 * x2 - 2.0 * xi,
        ],
        [
            (12.0 * xi - 6.0) / (h * h),
            (6.0 * xi - 4.0) / h,
            (6.0 - 12.0 * xi) / (h * h),
            (6.0 * xi - 2.0) / h,
        ],
    ]
}

/// The element's sixteen shape functions at one point: `value[d][n]` is the derivative
/// `d` (0 `N`, 1 `N_x`, 2 `N_y`, 3 `N_xx`, 4 `N_yy`, 5 `N_xy`) of function `n`, numbered
/// corner by corner (`(0,0)`, `(1,0)`, `(0,1)`, `(1,1)`), then `w, w_x, w_y, w_xy`.
struct ShapeValues {
    value: [[f64; 16]; 6],
}

impl ShapeValues {
    fn at(xi: f64, eta: f64, hx: f64, hy: f64) -> ShapeValues {
        let (bx, by) = (hermite(xi, hx), hermite(eta, hy));
        // (derivative order along x, along y) of each row of `value`.
        let orders = [(0, 0), (1, 0), (0, 1), (2, 0), (0, 2), (1, 1)];
        let mut value = [[0.0; 16]; 6];
        for (row, &(dx, dy)) in value.iter_mut().zip(&orders) {
            for (local, entry) in row.iter_mut().enumerate() {
                let (corner, k) = (local / DOFS_PER_NODE, local % DOFS_PER_NODE);
                let x_fn = 2 * (corner % 2) + (k & 1);
                let y_fn = 2 * (corner / 2) + (k >> 1);
                *entry = bx[dx][x_fn] * by[dy][y_fn];
            }
        }
        ShapeValues { value }
    }
}

/// The 4-point Gauss–Legendre rule on `[0, 1]`: (point, weight).
fn gauss4() -> [(f64, f64); 4] {
    let (a, b) = (
        (3.0 / 7.0 - 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt(),
        (3.0 / 7.0 + 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt(),
    );
    let (wa, wb) = ((18.0 + 30.0f64.sqrt()) / 36.0, (18.0 - 30.0f64.sqrt()) / 36.0);
    [
        ((1.0 - b) / 2.0, wb / 2.0),
        ((1.0 - a) / 2.0, wa / 2.0),
        ((1.0 + a) / 2.0, wa / 2.0),
        ((1.0 + b) / 2.0, wb / 2.0),
    ]
}

/// Adds `scale · vᵀ v`-type element products over the Gauss points of every element:
/// `integrand(shape)` gives the rows `r` whose `Σ rᵀ r` (weighted) is the element matrix.
fn assemble(mesh: &Mesh, integrand: impl Fn(&ShapeValues) -> Vec<[f64; 16]>) -> DMatrix<f64> {
    let mut global = DMatrix::zeros(mesh.n_dofs(), mesh.n_dofs());
    let area = mesh.hx() * mesh.hy();
    for ej in 0..mesh.ny {
        for ei in 0..mesh.nx {
            let dofs = mesh.element_dofs(ei, ej);
            for &(xi, wx) in &gauss4() {
                for &(eta, wy) in &gauss4() {
                    let shape = ShapeValues::at(xi, eta, mesh.hx(), mesh.hy());
                    let weight = wx * wy * area;
                    for row in integrand(&shape) {
                        for (a, &ga) in dofs.iter().enumerate() {
                            for (b, &gb) in dofs.iter().enumerate() {
                                global[(ga, gb)] += weight * row[a] * row[b];
                            }
                        }
                    }
                }
            }
        }
    }
    global
}

/// The bending stiffness `∫ D (w_xx² + w_yy² + 2ν w_xx w_yy + 2(1−ν) w_xy²) dA` as a
/// matrix, written as a sum of squares: `(w_xx + ν w_yy)² + (1−ν²) w_yy² + 2(1−ν) w_xy²`.
pub fn bending_stiffness(mesh: &Mesh, sheet: &Sheet) -> DMatrix<f64> {
    let d = sheet.flexural_rigidity();
    let nu = sheet.poisson;
    assemble(mesh, |shape| {
        let [_, _, _, nxx, nyy, nxy] = &shape.value;
        let mut rows = vec![[0.0; 16]; 3];
        for n in 0..16 {
            rows[0][n] = d.sqrt() * (nxx[n] + nu * nyy[n]);
            rows[1][n] = (d * (1.0 - nu * nu)).sqrt() * nyy[n];
            rows[2][n] = (2.0 * d * (1.0 - nu)).sqrt() * nxy[n];
        }
        rows
    })
}

/// The consistent mass matrix of the transverse motion, `∫ ρ t w² dA`.
pub fn mass(mesh: &Mesh, sheet: &Sheet) -> DMatrix<f64> {
    let scale = sheet.areal_density().sqrt();
    assemble(mesh, |shape| vec![shape.value[0].map(|n| scale * n)])
}

/// Rotational springs along edges, `k_θ` per unit length (N·m/rad per m) against the
/// normal slope: `Σ_edges ∫ k_θ (∂w/∂n)² ds`. An edge given 0 has none.
pub fn edge_rotation_springs(mesh: &Mesh, springs: &[(Edge, f64)]) -> DMatrix<f64> {
    let mut global = DMatrix::zeros(mesh.n_dofs(), mesh.n_dofs());
    for &(edge, k_theta) in springs {
        // Each boundary element of the edge, with the local coordinate fixed on the edge
        // and the derivative row that is the normal slope there.
        let (count, length) = match edge {
            Edge::South | Edge::North => (mesh.nx, mesh.hx()),
            Edge::West | Edge::East => (mesh.ny, mesh.hy()),
        };
        for along in 0..count {
            for &(s, weight) in &gauss4() {
                let (ei, ej, xi, eta, row) = match edge {
                    Edge::South => (along, 0, s, 0.0, 2),
                    Edge::North => (along, mesh.ny - 1, s, 1.0, 2),
                    Edge::West => (0, along, 0.0, s, 1),
                    Edge::East => (mesh.nx - 1, along, 1.0, s, 1),
                };
                let slope = ShapeValues::at(xi, eta, mesh.hx(), mesh.hy()).value[row];
                let dofs = mesh.element_dofs(ei, ej);
                for (a, &ga) in dofs.iter().enumerate() {
                    for (b, &gb) in dofs.iter().enumerate() {
                        global[(ga, gb)] += k_theta * weight * length * slope[a] * slope[b];
                    }
                }
            }
        }
    }
    global
}

/// The consistent load vector of a uniform pressure `q` along +e3, Pa.
pub fn uniform_load(mesh: &Mesh, q: f64) -> DVector<f64> {
    let mut load = DVector::zeros(mesh.n_dofs());
    let area = mesh.hx() * mesh.hy();
    for ej in 0..mesh.ny {
        for ei in 0..mesh.nx {
            let dofs = mesh.element_dofs(ei, ej);
            for &(xi, wx) in &gauss4() {
                for &(eta, wy) in &gauss4() {
                    let shape = ShapeValues::at(xi, eta, mesh.hx(), mesh.hy());
                    for (a, &ga) in dofs.iter().enumerate() {
                        load[ga] += q * wx * wy * area * shape.value[0][a];
                    }
                }
            }
        }
    }
    load
}

/// A quantity of the field at one point, as a row over the mesh's degrees of freedom.
#[derive(Clone, Copy, Debug)]
pub enum PointField {
    /// `w`, m per unit of the degrees of freedom.
    Deflection,
    /// The slope `w_y`.
    SlopeY,
    /// The upper-surface bending stress along x, `σ_xx(z = t/2)`, Pa.
    StressXx,
    /// The upper-surface bending stress along y, `σ_yy(z = t/2)`, Pa.
    StressYy,
}

/// The row `r` with `r · u` the `field` at `(x, y)` of the displacement `u`. Where the
/// point is on the boundary between elements, the elements' values are averaged (the
/// deflection is continuous; the curvatures are not, and this is the usual nodal average).
/// `None` if the point is outside the mesh.
pub fn point_row(mesh: &Mesh, sheet: &Sheet, x: f64, y: f64, field: PointField) -> Option<DVector<f64>> {
    let elements = mesh.elements_at(x, y);
    if elements.is_empty() {
        return None;
    }
    let mut row = DVector::zeros(mesh.n_dofs());
    let share = 1.0 / elements.len() as f64;
    for (ei, ej, xi, eta) in elements {
        let shape = ShapeValues::at(xi, eta, mesh.hx(), mesh.hy());
        let [n, _, ny, nxx, nyy, _] = &shape.value;
        for (a, &g) in mesh.element_dofs(ei, ej).iter().enumerate() {
            let nu = sheet.poisson;
            row[g] += share
                * match field {
                    PointField::Deflection => n[a],
                    PointField::SlopeY => ny[a],
                    PointField::StressXx => sheet.surface_stress_factor() * (nxx[a] + nu * nyy[a]),
                    PointField::StressYy => sheet.surface_stress_factor() * (nyy[a] + nu * nxx[a]),
                };
        }
    }
    Some(row)
}

/// The centre deflection of a simply supported `a × b` rectangle under a load `p` at its
/// centre (Timoshenko and Woinowsky-Krieger, *Theory of Plates and Shells*, §34):
/// `w = p a² / (2 π³ D) Σ_{m odd} (tanh α_m − α_m / cosh² α_m) / m³`, `α_m = m π b / (2a)`.
/// The terms tend to `1/m³`, whose sum over odd `m` is `7 ζ(3) / 8`; the series is summed
/// as that plus the corrections, which vanish like `e^{−2α_m}`.
pub fn simply_supported_centre_load(a: f64, b: f64, d: f64, p: f64) -> f64 {
    const ZETA_3: f64 = 1.202_056_903_159_594_2;
    let mut sum = 7.0 * ZETA_3 / 8.0;
    let mut m = 1.0;
    loop {
        let alpha = m * PI * b / (2.0 * a);
        let correction = (alpha.tanh() - alpha / alpha.cosh().powi(2) - 1.0) / (m * m * m);
        sum += correction;
        if correction.abs() < 1e-18 * sum || alpha > 40.0 {
            break;
        }
        m += 2.0;
    }
    p * a * a / (2.0 * PI.powi(3) * d) * sum
}

/// The centre of a simply supported `a × b` rectangle under a uniform pressure `q`, by
/// Navier's double series (summed to `m, n < terms`): the deflection
/// `16 q / (π⁶ D) Σ_{m,n odd} s_mn / (m n (m²/a² + n²/b²)²)` and the bending moments
/// `M_x = 16 q / π⁴ Σ s_mn (m²/a² + ν n²/b²) / (m n (m²/a² + n²/b²)²)` and `M_y` likewise,
/// `s_mn = sin(mπ/2) sin(nπ/2)`.
pub fn navier_centre_uniform(a: f64, b: f64, sheet: &Sheet, q: f64, terms: usize) -> [f64; 3] {
    let (d, nu) = (sheet.flexural_rigidity(), sheet.poisson);
    let mut sums = [0.0; 3];
    for m in (1..terms).step_by(2) {
        for n in (1..terms).step_by(2) {
            let sign = if ((m + n) / 2 - 1) % 2 == 0 { 1.0 } else { -1.0 };
            let (kx, ky) = ((m as f64 / a).powi(2), (n as f64 / b).powi(2));
            let term = sign / ((m * n) as f64 * (kx + ky).powi(2));
            sums[0] += term;
            sums[1] += term * (kx + nu * ky);
            sums[2] += term * (ky + nu * kx);
        }
    }
    [16.0 * q / (PI.powi(6) * d) * sums[0], 16.0 * q / PI.powi(4) * sums[1], 16.0 * q / PI.powi(4) * sums[2]]
}

/// An `a × b` rectangle under a uniform pressure `q`, simply supported on `x = 0, a` and
/// restrained on `y = ±b/2` by rotational springs `k_theta` per unit length (0: simply
/// supported, ∞: clamped), by Lévy's single series:
/// `w = Σ_{m odd} C_m (1 + A_m cosh α y + B_m α y sinh α y) sin α x`, `α = m π / a`,
/// `C_m = 4 q a⁴ / (π⁵ D m⁵)`, with `A_m`, `B_m` from `w = 0` and `D w_yy = −k_θ w_y` at
/// `y = b/2`. Returns the centre's deflection and the bending moment across the restrained
/// edge at its middle, `M_y = −D w_yy` (`w_xx` is 0 along the edge). `A_m`, `B_m` are solved
/// scaled by `cosh β`, `β = α b / 2`, so no term overflows.
pub fn levy_uniform(a: f64, b: f64, d: f64, q: f64, k_theta: f64) -> (f64, f64) {
    let (mut deflection, mut edge_moment) = (0.0, 0.0);
    for m in (1..4000).step_by(2) {
        let mf = m as f64;
        let alpha = mf * PI / a;
        let beta = alpha * b / 2.0;
        let tanh = beta.tanh();
        // Unknowns A' = A cosh β, B' = B cosh β:
        //   A' + B' β tanh β = −1
        //   A' (D α + k tanh β) + B' (D α (2 + β tanh β) + k (tanh β + β)) = 0
        let (a11, a12) = (1.0, beta * tanh);
        let (a21, a22) =
            (d * alpha + k_theta * tanh, d * alpha * (2.0 + beta * tanh) + k_theta * (tanh + beta));
        let det = a11 * a22 - a12 * a21;
        let (a_scaled, b_scaled) = (-a22 / det, a21 / det);
        let coefficient = 4.0 * q * a.powi(4) / (PI.powi(5) * d * mf.powi(5));
        let sign = if (m / 2) % 2 == 0 { 1.0 } else { -1.0 };
        deflection += sign * coefficient * (1.0 + a_scaled / beta.cosh());
        // w_yy at y = b/2: C α² (A cosh β + B (2 cosh β + β sinh β)).
        let curvature = coefficient * alpha * alpha * (a_scaled + b_scaled * (2.0 + beta * tanh));
        edge_moment -= d * sign * curvature;
    }
    (deflection, edge_moment)
}
