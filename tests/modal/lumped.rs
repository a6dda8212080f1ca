//! A lumped structure in physical coordinates: point masses at nodes, axial springs between
//! nodes or from a node to the mount (ground), Rayleigh damping `C = a M + b K`. Its mass,
//! stiffness and damping matrices, its static deflection under the mount's specific force,
//! and its exact modes (the generalised eigenproblem `K φ = ω² M φ`, mass-normalised), written
//! as issue 17's modal data file.
//!
//! A structure is a chain along e3 (one degree of freedom per node, every spring vertical) or
//! planar in e1–e3 (two per node), so that a spring at an angle gives the modes participation
//! along e1. Nothing here knows the compiler: the modal file is the only thing handed to it.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// One end of a spring.
#[derive(Debug, Clone, Copy)]
pub enum End {
    /// The mount: no displacement.
    Ground,
    /// A node, by index.
    Node(usize),
}

/// An axial spring along `direction` (a unit vector `(e1, e3)`; `(0, 1)` in a chain).
#[derive(Debug, Clone, Copy)]
pub struct Spring {
    pub a: End,
    pub b: End,
    pub stiffness: f64,
    pub direction: (f64, f64),
}

/// A hot spot: spring `spring`'s force over `area`, `σ = k (n·(u_a − u_b)) / A`.
#[derive(Debug, Clone, Copy)]
pub struct HotSpot {
    pub name: &'static str,
    pub spring: usize,
    pub area: f64,
}

/// A lumped structure bolted at the mount.
#[derive(Debug, Clone)]
pub struct Structure {
    /// Node names (the modal file's contact points are their e3 components) and masses, kg.
    pub nodes: Vec<(&'static str, f64)>,
    pub springs: Vec<Spring>,
    pub hot_spots: Vec<HotSpot>,
    /// Rayleigh damping `C = a M + b K`: `(a [1/s], b [s])`.
    pub rayleigh: (f64, f64),
    /// Two degrees of freedom per node (e1, e3), or one (e3).
    pub planar: bool,
}

/// The exact modes of a structure, ascending in frequency.
#[derive(Debug, Clone)]
pub struct Modes {
    /// Circular frequencies ω_j, rad/s.
    pub omega: Vec<f64>,
    /// Damping ratios ζ_j = a/(2ω_j) + b ω_j/2.
    pub zeta: Vec<f64>,
    /// Mass-normalised shapes, one column per mode (φᵀ M φ = I), kg^-½.
    pub shapes: DMatrix<f64>,
    /// Participation factors Γ_j = φ_jᵀ M R along e1, e2, e3, kg^½.
    pub gamma: Vec<[f64; 3]>,
}

impl Structure {
    /// Degrees of freedom per node.
    pub fn dofs_per_node(&self) -> usize {
        if self.planar { 2 } else { 1 }
    }

    /// The number of degrees of freedom.
    pub fn n_dofs(&self) -> usize {
        self.nodes.len() * self.dofs_per_node()
    }

    /// The index of node `node`'s e3 displacement.
    pub fn z_dof(&self, node: usize) -> usize {
        node * self.dofs_per_node() + self.dofs_per_node() - 1
    }

    /// The index of the node named `name`.
    pub fn node(&self, name: &str) -> usize {
        self.nodes.iter().position(|(n, _)| *n == name).unwrap_or_else(|| panic!("no node {name}"))
    }

    /// The diagonal mass matrix, kg.
    pub fn mass(&self) -> DMatrix<f64> {
        let dpn = self.dofs_per_node();
        DMatrix::from_fn(
            self.n_dofs(),
            self.n_dofs(),
            |i, j| if i == j { self.nodes[i / dpn].1 } else { 0.0 },
        )
    }

    /// The vector `b` with `b·u` = spring `s`'s extension `n·(u_a − u_b)`.
    pub fn extension(&self, s: usize) -> DVector<f64> {
        let spring = &self.springs[s];
        let mut b = DVector::zeros(self.n_dofs());
        let (n1, n3) = spring.direction;
        assert!(self.planar || n1 == 0.0, "a chain's springs are vertical");
        for (end, sign) in [(spring.a, 1.0), (spring.b, -1.0)] {
            if let End::Node(i) = end {
                b[self.z_dof(i)] += sign * n3;
                if self.planar {
                    b[self.z_dof(i) - 1] += sign * n1;
                }
            }
        }
        b
    }

    /// The stiffness matrix, N/m: Σ k b bᵀ.
    pub fn stiffness(&self) -> DMatrix<f64> {
        let mut k = DMatrix::zeros(self.n_dofs(), self.n_dofs());
        for (s, spring) in self.springs.iter().enumerate() {
            let b = self.extension(s);
            k += spring.stiffness * &b * b.transpose();
        }
        k
    }

    /// The damping matrix, N·s/m.
    pub fn damping(&self) -> DMatrix<f64> {
        let (a, b) = self.rayleigh;
        a * self.mass() + b * self.stiffness()
    }

    /// The influence vector of a unit translation along e1 (`axis` 0) or e3 (`axis` 2).
    pub fn rigid(&self, axis: usize) -> DVector<f64> {
        let dpn = self.dofs_per_node();
        DVector::from_fn(self.n_dofs(), |i, _| {
            let is_z = i % dpn == dpn - 1;
            match axis {
                2 => f64::from(u8::from(is_z)),
                0 => f64::from(u8::from(!is_z)),
                _ => 0.0,
            }
        })
    }

    /// Hot spot `h`'s stress per unit displacement: `σ = row · u`, Pa/m.
    pub fn stress_row(&self, h: usize) -> DVector<f64> {
        let spot = &self.hot_spots[h];
        self.extension(spot.spring) * (self.springs[spot.spring].stiffness / spot.area)
    }

    /// The static deflection under the mount's specific force `(f1, f3)`:
    /// `K u = −M (R1 f1 + R3 f3)`.
    pub fn static_deflection(&self, f1: f64, f3: f64) -> DVector<f64> {
        let load = -(self.mass() * (self.rigid(0) * f1 + self.rigid(2) * f3));
        self.stiffness().lu().solve(&load).expect("the structure is held")
    }

    /// The exact modes: with `L = M^½`, the symmetric eigenproblem of `L⁻¹ K L⁻¹`.
    pub fn modes(&self) -> Modes {
        let n = self.n_dofs();
        let root_mass: Vec<f64> = (0..n).map(|i| self.mass()[(i, i)].sqrt()).collect();
        let k = self.stiffness();
        let scaled = DMatrix::from_fn(n, n, |i, j| k[(i, j)] / (root_mass[i] * root_mass[j]));
        let eigen = SymmetricEigen::new(scaled);
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
        let shapes = DMatrix::from_fn(n, n, |i, j| eigen.eigenvectors[(i, order[j])] / root_mass[i]);
        let omega: Vec<f64> = order.iter().map(|&j| eigen.eigenvalues[j].sqrt()).collect();
        let (a, b) = self.rayleigh;
        let zeta = omega.iter().map(|w| a / (2.0 * w) + b * w / 2.0).collect();
        let mass = self.mass();
        let gamma = (0..n)
            .map(|j| {
                let phi = shapes.column(j);
                let along = |axis: usize| (phi.transpose() * &mass * self.rigid(axis))[(0, 0)];
                [along(0), 0.0, along(2)]
            })
            .collect();
        Modes { omega, zeta, shapes, gamma }
    }
}

/// A modal data file (issue 17's format) of `modes`, with the e3 component of every node as a
/// contact point named after the node and every hot spot, in shortest round-trip numbers.
pub fn modal_file(structure: &Structure, modes: &Modes) -> String {
    let mut header = String::from("mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5]");
    for (name, _) in &structure.nodes {
        header.push_str(&format!(",phi:{name} [kg^-0.5]"));
    }
    for spot in &structure.hot_spots {
        header.push_str(&format!(",stress:{} [MPa/(kg^0.5*m)]", spot.name));
    }
    let mut text = header + "\n";
    for j in 0..modes.omega.len() {
        let phi = modes.shapes.column(j);
        let mut row = format!(
            "{},{:e},{:e},{:e},{:e},{:e}",
            j + 1,
            modes.omega[j] / (2.0 * std::f64::consts::PI),
            modes.zeta[j],
            modes.gamma[j][0],
            modes.gamma[j][1],
            modes.gamma[j][2]
        );
        for node in 0..structure.nodes.len() {
            row.push_str(&format!(",{:e}", phi[structure.z_dof(node)]));
        }
        for h in 0..structure.hot_spots.len() {
            let stress = structure.stress_row(h).dot(&phi);
            row.push_str(&format!(",{:e}", stress / 1e6));
        }
        text.push_str(&row);
        text.push('\n');
    }
    text
}

/// A chain along e3 of three masses: m1 on the mount by `k1`, m2 on m1 by `k12`, m3 on m2 by
/// `k23`; the hot spot `bracket` is the spring `k1` over 40 mm². Its modes are about 33, 90 and
/// 155 Hz, its damping 1 % to 3 % of critical (Rayleigh).
pub fn chain() -> Structure {
    let vertical = (0.0, 1.0);
    let spring = |a, b, stiffness| Spring { a, b, stiffness, direction: vertical };
    Structure {
        nodes: vec![("node1", 4.0), ("node2", 2.5), ("node3", 1.5)],
        springs: vec![
            spring(End::Node(0), End::Ground, 2.0e6),
            spring(End::Node(1), End::Node(0), 1.2e6),
            spring(End::Node(2), End::Node(1), 0.9e6),
        ],
        hot_spots: vec![
            HotSpot { name: "bracket", spring: 0, area: 40e-6 },
            HotSpot { name: "stiffener", spring: 2, area: 25e-6 },
        ],
        rayleigh: (4.0, 4.0e-5),
        planar: false,
    }
}

/// A planar frame in e1–e3: three nodes held to the mount and to each other by springs, one of
/// them at 45°, so the modes couple e1 and e3 (Γ_1 ≠ 0 and Γ_3 ≠ 0 in most modes).
pub fn frame() -> Structure {
    let diagonal = std::f64::consts::FRAC_1_SQRT_2;
    let spring = |a, b, stiffness, direction| Spring { a, b, stiffness, direction };
    Structure {
        nodes: vec![("floor", 3.0), ("wall", 2.0), ("lid", 1.2)],
        springs: vec![
            spring(End::Node(0), End::Ground, 2.5e6, (0.0, 1.0)),
            spring(End::Node(0), End::Ground, 1.5e6, (1.0, 0.0)),
            spring(End::Node(1), End::Node(0), 1.0e6, (0.0, 1.0)),
            spring(End::Node(1), End::Ground, 0.8e6, (diagonal, diagonal)),
            spring(End::Node(2), End::Node(1), 0.6e6, (diagonal, -diagonal)),
            spring(End::Node(2), End::Node(0), 0.5e6, (0.0, 1.0)),
        ],
        hot_spots: vec![
            HotSpot { name: "foot", spring: 0, area: 30e-6 },
            HotSpot { name: "brace", spring: 3, area: 20e-6 },
        ],
        rayleigh: (3.0, 3.0e-5),
        planar: true,
    }
}
