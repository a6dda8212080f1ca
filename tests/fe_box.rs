//! The shipped modal data of the stowage box, `models/data/box_modes.csv`, made here from a
//! small finite-element model of the seed paper's box (issue 17; MODEL.md §7), and the
//! model's checks against independent truth.
//!
//! The model (`fe_box/model.rs`): the 1.6 × 0.5 m floor of 2 mm steel as 16 × 6
//! Bogner–Fox–Schmit plate elements (`fe_box/plate.rs`), its seams to the walls elastic
//! against rotation, hung in the walls and lid as one rigid shell, which four bolts hold to
//! the hull through the back plate, each through a 5 mm doubler (`fe_box/bolt.rs`: the two
//! plates an annulus round the washer normal to the hull, a lap joint in its plane). 390
//! degrees of freedom: 6 of the shell, 384 of the floor. Its modes are those of
//! `K φ = ω² M φ` by the Cholesky factor of `M` and a symmetric eigensolver (nalgebra); the
//! file keeps the lowest `KEPT_MODES` that move a mass, a contact point or a hot spot
//! (`SolvedBox::kept`), each with `ζ = 0.02`.
//!
//! The bolt hole's stress is the annulus's nominal bending stress per newton of bolt pull
//! times the stress concentration factor of a hole in a bent plate (Roark's Table 17.1,
//! `K_t` = 2.00 here); nothing is fitted. A static 1 N load at `floor_centre` then gives
//! 0.082 MPa there, against the unit-stress model's 0.105 MPa (models/stowage_box.stow), and
//! the box's own weight 26.3 MPa per g (the unit-stress model's 42): both are reported, and
//! `models/data/README.md` has the model's numbers.
//!
//! The checks: the plate element against Timoshenko's, Navier's and Lévy's closed forms and
//! under refinement, the bolt annulus against the clamped plate under a point load, the
//! hole's `K_t` against Kirsch's and Goodier's limits, the rigid-body mass against point
//! masses, the bolt's pull against the lever rule, the mounting's rigid-body modes above
//! the road's band, the modes mass-normalised and complete (their effective masses sum to
//! the box's mass), the modal static response equal to the direct solve `K⁻¹ f`, and the
//! file equal to the one shipped (to 1e-9 of each number, or 1e-10 of its column's largest,
//! the eigensolution's rounding, which a last-bit change of the matrices shows;
//! `STOW_BLESS=1` rewrites it).

mod bolt;
mod checks;
mod model;
mod plate;

use std::fmt::Write as _;
use std::path::PathBuf;

use nalgebra::DVector;

use model::{FLOOR_POINTS, G, Modes, Structure};

/// The modes the file keeps: the speed case is a 20-mode structure.
const KEPT_MODES: usize = 20;
/// The damping ratio of every mode (a welded and bolted sheet-steel box, no damping
/// treatment: 2 % of critical).
const ZETA: f64 = 0.02;
/// The shipped unit-stress model's bolt-hole stress per newton of cargo load, Pa/N (for
/// comparison in the summary: the model is not fitted to it).
const UNIT_STRESS_PER_NEWTON: f64 = 0.105e6;
/// The shipped unit-stress model's bolt-hole stress per g of the box's own weight, Pa.
const UNIT_STRESS_PER_G: f64 = 42e6;

/// The level, relative to a column's largest number, below which a number of the file is
/// rounding.
const NOISE: f64 = 1e-10;

/// The CSV header, the contract of issue 17 in the mount frame.
const HEADER: &str = "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],\
phi:floor_centre [kg^-0.5],phi:floor_front [kg^-0.5],phi:floor_rear [kg^-0.5],\
stress:bolt_hole [MPa/(kg^0.5*m)],stress:weld [MPa/(kg^0.5*m)]";

/// The solved box: the structure, its modes, and the bolt hole's stress row.
struct SolvedBox {
    structure: Structure,
    modes: Modes,
    /// The bolt hole's stress, Pa per unit coordinate, `K_t` included.
    bolt_row: DVector<f64>,
    /// The modes the file keeps, ascending: the lowest `KEPT_MODES` that are not null. A mode
    /// antisymmetric about both of the floor's mid-lines moves no mass along any axis, no
    /// contact point and no hot spot (every such number is rounding, below `NOISE` of its
    /// column's largest over all modes); it would be a row of zeros, two states that do
    /// nothing, so the next mode takes its place.
    kept: Vec<usize>,
}

impl SolvedBox {
    fn new() -> SolvedBox {
        SolvedBox::from_structure(model::build())
    }

    fn from_structure(structure: Structure) -> SolvedBox {
        let modes = model::solve(&structure);
        let bolt_row = &structure.bolt_pull_row * (structure.bolt_stress_per_newton * structure.bolt_kt);
        let mut solved = SolvedBox { bolt_row, structure, modes, kept: Vec::new() };
        let all: Vec<Vec<f64>> = (0..solved.modes.omega_squared.len()).map(|j| solved.file_row(j)).collect();
        let largest: Vec<f64> =
            (0..all[0].len()).map(|c| all.iter().map(|r| r[c].abs()).fold(0.0, f64::max)).collect();
        // Columns 0 and 1 are f and ζ, which every mode has.
        let null = |row: &Vec<f64>| (2..row.len()).all(|c| row[c].abs() < NOISE * largest[c]);
        solved.kept = (0..all.len()).filter(|&j| !null(&all[j])).take(KEPT_MODES).collect();
        solved
    }

    /// The hot-spot rows, Pa per unit coordinate: bolt hole, weld.
    fn stress_rows(&self) -> [&DVector<f64>; 2] {
        [&self.bolt_row, &self.structure.weld_row]
    }

    fn omega(&self, j: usize) -> f64 {
        self.modes.omega_squared[j].sqrt()
    }

    fn shape(&self, j: usize) -> DVector<f64> {
        self.modes.shapes.column(j).into_owned()
    }

    /// `Γ_jd = φ_jᵀ M R_d`, kg^½.
    fn gamma(&self, j: usize, d: usize) -> f64 {
        self.shape(j).dot(&(&self.structure.mass * self.structure.translation(d)))
    }

    /// A row of the file, in its units: f in Hz, stresses in MPa per unit coordinate.
    fn file_row(&self, j: usize) -> Vec<f64> {
        let phi = self.shape(j);
        let mut row = vec![self.omega(j) / (2.0 * std::f64::consts::PI), ZETA];
        row.extend((0..3).map(|d| self.gamma(j, d)));
        row.extend(self.structure.point_rows.iter().map(|r| r.dot(&phi)));
        row.extend(self.stress_rows().iter().map(|r| r.dot(&phi) / 1e6));
        row
    }

    /// The static response to a generalised load, by superposing every mode:
    /// `u = Σ_j φ_j (φ_jᵀ f) / ω_j²`.
    fn modal_static(&self, load: &DVector<f64>) -> DVector<f64> {
        let mut u = DVector::zeros(self.structure.n());
        for j in 0..self.modes.omega_squared.len() {
            let phi = self.shape(j);
            u += &phi * (phi.dot(load) / self.modes.omega_squared[j]);
        }
        u
    }

    /// The generalised load of the box's own weight at 1 g: `−g M R_3`.
    fn self_weight(&self) -> DVector<f64> {
        -(&self.structure.mass * self.structure.translation(2)) * G
    }
}

/// `K⁻¹ f` by a Cholesky solve of the stiffness, independent of the modes.
fn direct_static(structure: &Structure, load: &DVector<f64>) -> DVector<f64> {
    structure.stiffness.clone().cholesky().expect("the stiffness is positive definite").solve(load)
}

/// The kept modes' rows. A number below `NOISE` of its column's largest is a zero by the
/// box's symmetry (an e1 participation of a mode symmetric about the mid-length, ...) left
/// as rounding, and is written as 0, so the file does not depend on rounding there. The
/// rounding of these zeros is below 1e-12 of their column; every other number is above
/// 1e-4 of it.
fn file_rows(solved: &SolvedBox) -> Vec<Vec<f64>> {
    let mut rows: Vec<Vec<f64>> = solved.kept.iter().map(|&j| solved.file_row(j)).collect();
    for column in 0..rows[0].len() {
        let largest = rows.iter().map(|r| r[column].abs()).fold(0.0, f64::max);
        for row in &mut rows {
            if row[column].abs() < NOISE * largest {
                row[column] = 0.0;
            }
        }
    }
    rows
}

/// The file's text: the header, then one row per kept mode in ascending frequency.
fn csv_text(rows: &[Vec<f64>]) -> String {
    let mut text = format!("{HEADER}\n");
    for (j, row) in rows.iter().enumerate() {
        write!(text, "{}", j + 1).unwrap();
        for value in row {
            write!(text, ",{value:.9e}").unwrap();
        }
        text.push('\n');
    }
    text
}

/// The numbers of a modal file's text (after the mode index), row by row; the header must
/// be `HEADER`.
fn parse_csv(text: &str) -> Result<Vec<Vec<f64>>, String> {
    let mut lines = text.lines();
    if lines.next() != Some(HEADER) {
        return Err("the header is not the contract's".into());
    }
    lines
        .enumerate()
        .map(|(i, line)| {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.first() != Some(&(i + 1).to_string().as_str()) {
                return Err(format!("row {} is not mode {}", i + 2, i + 1));
            }
            fields[1..]
                .iter()
                .map(|f| f.parse::<f64>().map_err(|e| format!("row {}: {f}: {e}", i + 2)))
                .collect()
        })
        .collect()
}

/// The rows agree to 1e-9 of each number, or to `NOISE` of its column's largest, whichever
/// is larger: the small numbers are differences of large ones, and a last-bit change of the
/// matrices (another platform's rounding) moves them by about 1e-12 of the column.
fn assert_rows_match(theirs: &[Vec<f64>], ours: &[Vec<f64>], what: &str) {
    assert_eq!(theirs.len(), ours.len(), "{what}: the number of modes");
    for column in 0..ours[0].len() {
        let largest = ours.iter().map(|r| r[column].abs()).fold(0.0, f64::max);
        for (j, (mine, other)) in ours.iter().zip(theirs).enumerate() {
            assert_eq!(mine.len(), other.len(), "{what}: mode {}'s columns", j + 1);
            let (a, b) = (mine[column], other[column]);
            let tolerance = (1e-9 * a.abs().max(b.abs())).max(NOISE * largest);
            assert!(
                (a - b).abs() <= tolerance,
                "{what}: mode {}, column {}: {a:e} here, {b:e} there",
                j + 1,
                column + 2
            );
        }
    }
}

fn shipped_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("models/data/box_modes.csv")
}

/// A summary of the model and its results, for the report and `--nocapture`.
fn summary(solved: &SolvedBox) -> String {
    let s = &solved.structure;
    let mut out = String::new();
    let n_modes = solved.modes.omega_squared.len();
    writeln!(out, "coordinates: {} (6 shell, {} floor)", s.n(), s.n() - 6).unwrap();
    writeln!(
        out,
        "mass: floor {:.3} kg, doublers {:.3} kg, shell {:.3} kg",
        s.floor_mass, s.doubler_mass, s.shell_mass
    )
    .unwrap();
    writeln!(
        out,
        "seam k_theta {:.1} N m/rad/m; bolt k_n {:.4e} N/m, k_t {:.4e} N/m",
        s.seam_stiffness, s.bolt_stiffness.0, s.bolt_stiffness.1
    )
    .unwrap();
    let patch = model::BOLT_PATCH;
    writeln!(
        out,
        "bolt nominal {:.5} MPa per N of pull (the doubler's layer; the back plate's {:.5}); Kt {:.4}; \
         the back plate at the doubler's edge {:.5} MPa per N",
        s.bolt_stress_per_newton / 1e6,
        patch.layer_stress(patch.radial_moment(patch.washer_radius).abs(), patch.sheet.thickness) / 1e6,
        s.bolt_kt,
        patch.layer_stress(patch.radial_moment(patch.clamp_radius).abs(), patch.sheet.thickness) / 1e6,
    )
    .unwrap();
    for (i, &j) in solved.kept.iter().enumerate() {
        let row = solved.file_row(j);
        let numbers: Vec<String> = row[2..].iter().map(|v| format!("{v:+.4e}")).collect();
        writeln!(out, "mode {:2} (of all, {:3}): {:8.3} Hz  {}", i + 1, j + 1, row[0], numbers.join(" "))
            .unwrap();
    }
    for d in 0..3 {
        let kept: f64 = solved.kept.iter().map(|&j| solved.gamma(j, d).powi(2)).sum();
        let all: f64 = (0..n_modes).map(|j| solved.gamma(j, d).powi(2)).sum();
        writeln!(
            out,
            "effective mass e{}: kept {:.3} kg ({:.1} %), all {:.6} kg",
            d + 1,
            kept,
            100.0 * kept / model::TOTAL_MASS,
            all
        )
        .unwrap();
    }
    let cases: Vec<(String, DVector<f64>)> = FLOOR_POINTS
        .iter()
        .zip(&s.point_rows)
        .map(|(p, row)| (format!("1 N down at {}", p.0), -row))
        .chain(std::iter::once(("1 g self-weight".to_string(), solved.self_weight())))
        .collect();
    for (name, load) in cases {
        let direct = direct_static(s, &load);
        let kept = solved.kept.iter().fold(DVector::zeros(s.n()), |u, &j| {
            let phi = solved.shape(j);
            u + &phi * (phi.dot(&load) / solved.modes.omega_squared[j])
        });
        let [bolt, weld] = solved.stress_rows();
        let reference = if name.contains("self-weight") { UNIT_STRESS_PER_G } else { UNIT_STRESS_PER_NEWTON };
        writeln!(
            out,
            "{name}: bolt {:.5} MPa (20 modes {:.5}; unit-stress model {:.3}), weld {:.5} MPa (20 modes {:.5}), \
             u3 centre {:.4e} m, hot bolt pull {:.4} N",
            bolt.dot(&direct) / 1e6,
            bolt.dot(&kept) / 1e6,
            reference / 1e6,
            weld.dot(&direct) / 1e6,
            weld.dot(&kept) / 1e6,
            s.point_rows[0].dot(&direct),
            s.bolt_pull_row.dot(&direct)
        )
        .unwrap();
    }
    let rigid = partition_frequencies(s, 0..6);
    let floor = partition_frequencies(s, 6..s.n());
    writeln!(out, "the box as a rigid body on its bolts: {:.1?} Hz", rigid).unwrap();
    writeln!(out, "the floor on a fixed shell: first {:.1?} Hz", &floor[..3]).unwrap();
    let centre = -&s.point_rows[0];
    let lowest: f64 = (0..KEPT_MODES)
        .map(|j| {
            let phi = solved.shape(j);
            solved.bolt_row.dot(&phi) * phi.dot(&centre) / solved.modes.omega_squared[j]
        })
        .sum();
    writeln!(
        out,
        "1 N down at floor_centre, the {KEPT_MODES} lowest modes with the null ones: bolt {:.5} MPa",
        lowest / 1e6
    )
    .unwrap();
    out
}

/// The natural frequencies, Hz, of the structure with only the coordinates `range` free
/// (the others held at zero).
fn partition_frequencies(s: &Structure, range: std::ops::Range<usize>) -> Vec<f64> {
    let n = range.len();
    let k = s.stiffness.view((range.start, range.start), (n, n)).into_owned();
    let m = s.mass.view((range.start, range.start), (n, n)).into_owned();
    let l = m.cholesky().expect("the mass is positive definite").l();
    let l_inv_k = l.solve_lower_triangular(&k).expect("L is regular");
    let a = l.solve_lower_triangular(&l_inv_k.transpose()).expect("L is regular");
    let mut f: Vec<f64> = nalgebra::SymmetricEigen::new((&a + a.transpose()) / 2.0)
        .eigenvalues
        .iter()
        .map(|w2| w2.sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    f.sort_by(f64::total_cmp);
    f
}

/// The model's modes are mass-normalised and complete, and orthogonal in the stiffness.
#[test]
fn box_modes_are_mass_normalised_and_complete() {
    let solved = SolvedBox::new();
    let (s, phi) = (&solved.structure, &solved.modes.shapes);
    let identity = phi.transpose() * &s.mass * phi;
    let off = (&identity - nalgebra::DMatrix::identity(s.n(), s.n())).abs().max();
    assert!(off < 1e-10, "phi^T M phi deviates from I by {off:e}");
    let modal_stiffness = phi.transpose() * &s.stiffness * phi;
    let largest = solved.modes.omega_squared.last().unwrap();
    for i in 0..s.n() {
        for j in 0..s.n() {
            let expected = if i == j { solved.modes.omega_squared[i] } else { 0.0 };
            assert!((modal_stiffness[(i, j)] - expected).abs() < 1e-9 * largest, "phi^T K phi at ({i}, {j})");
        }
    }
    assert!(solved.modes.omega_squared[0] > 0.0, "the box is held: no rigid-body mode");
    for d in 0..3 {
        // The rigid translation carries the whole box, and every mode's share of it sums
        // back to the whole: Σ Γ² = Rᵀ M R.
        let carried = s.translation(d).dot(&(&s.mass * s.translation(d)));
        assert!((carried - model::TOTAL_MASS).abs() < 1e-12 * model::TOTAL_MASS, "e{}: {carried} kg", d + 1);
        let effective: f64 = (0..s.n()).map(|j| solved.gamma(j, d).powi(2)).sum();
        assert!(
            (effective - model::TOTAL_MASS).abs() < 1e-9 * model::TOTAL_MASS,
            "e{}: {effective} kg",
            d + 1
        );
    }
}

/// The structure moved as a rigid body has the box's mass, centre and inertia: its 6×6
/// rigid-body mass `Rᵀ M R` equals that of point masses at each panel's 2 × 2 Gauss points
/// (exact for the second moments of a uniform rectangle), the floor at its areal density,
/// the walls and lid at theirs and each doubler at its own.
#[test]
fn box_rigid_body_mass_is_the_boxs() {
    let s = model::build();
    let rigid = s.mass.view((0, 0), (6, 6)).into_owned();
    let floor = (
        nalgebra::Vector3::zeros(),
        nalgebra::Vector3::x() * model::SIZE[0],
        nalgebra::Vector3::y() * model::SIZE[1],
    );
    let panels = model::shell_panels();
    let shell_area: f64 = panels.iter().map(|(_, u, v)| u.norm() * v.norm()).sum();
    let doublers = model::doubler_panels();
    let weighted = std::iter::once((floor, s.floor_mass))
        .chain(panels.iter().map(|&p| (p, s.shell_mass * p.1.norm() * p.2.norm() / shell_area)))
        .chain(doublers.iter().map(|&p| (p, s.doubler_mass / doublers.len() as f64)));
    let mut points = nalgebra::DMatrix::zeros(6, 6);
    let offset = 0.5 / 3.0f64.sqrt();
    for ((centre, u, v), mass) in weighted {
        for (a, b) in [(-offset, -offset), (offset, -offset), (-offset, offset), (offset, offset)] {
            let map = model::rigid_point_map(centre + u * a + v * b);
            points += map.transpose() * map * (mass / 4.0);
        }
    }
    assert!((points[(0, 0)] - model::TOTAL_MASS).abs() < 1e-12 * model::TOTAL_MASS);
    let difference = (&rigid - &points).abs().max();
    assert!(
        difference < 1e-12 * points.abs().max(),
        "rigid-body mass off by {difference:e}:\n{rigid}{points}"
    );
}

/// Superposing every mode gives the direct static solve, for a point load at each floor
/// point and for the self-weight, at every hot spot and floor point.
#[test]
fn box_modal_static_response_equals_direct_solve() {
    let solved = SolvedBox::new();
    let s = &solved.structure;
    let mut loads: Vec<DVector<f64>> = s.point_rows.iter().map(|row| -row).collect();
    loads.push(solved.self_weight());
    for load in &loads {
        let (direct, modal) = (direct_static(s, load), solved.modal_static(load));
        let readings = solved.stress_rows().into_iter().chain(&s.point_rows);
        for row in readings {
            let (a, b) = (row.dot(&direct), row.dot(&modal));
            assert!((a - b).abs() <= 1e-8 * a.abs(), "direct {a:e}, modal {b:e}");
        }
    }
}

/// The hot bolt's pull and stress under the static loads equal the lever rule's. The four
/// bolts' springs normal to the hull alone resist the moment about e1 through their
/// centroid, `c` = (0, 0.25, 0.3) m (a vertical load makes no moment about e3, and the
/// in-plane springs lie in the bolts' plane), each in proportion to its height above `c`:
/// a downward load `F` at `y` pulls the upper bolts by `(0.25 − y) F · 0.1 / (4 · 0.1²)`,
/// whatever the floor's flexibility. The self-weight acts at the box's centre of mass,
/// whose `y` is taken here from the panels' masses and centres. The bolt hole's stress is
/// that pull times the annulus's nominal stress and `K_t`.
#[test]
fn box_bolt_pull_obeys_the_lever_rule() {
    let solved = SolvedBox::new();
    let s = &solved.structure;
    let (bolt_y, bolt_z) = (model::SIZE[1] / 2.0, (model::BOLT_Z[0] + model::BOLT_Z[1]) / 2.0);
    let arm = model::BOLT_Z[1] - bolt_z;
    let pull_per_newton = |y: f64| (bolt_y - y) * arm / (4.0 * arm * arm);
    // The centre of mass across the box: the floor at y = 0, the doublers on the back
    // plate, the walls and lid at the shell's areal density.
    let panels = model::shell_panels();
    let shell_area: f64 = panels.iter().map(|(_, u, v)| u.norm() * v.norm()).sum();
    let shell_moment: f64 =
        panels.iter().map(|(c, u, v)| s.shell_mass * u.norm() * v.norm() / shell_area * c.y).sum();
    let doublers = model::doubler_panels();
    let doubler_moment: f64 =
        doublers.iter().map(|(c, _, _)| s.doubler_mass / doublers.len() as f64 * c.y).sum();
    let centre_y = (shell_moment + doubler_moment) / model::TOTAL_MASS;
    let stress_per_pull = s.bolt_stress_per_newton * s.bolt_kt;
    let mut cases: Vec<(DVector<f64>, f64)> =
        FLOOR_POINTS.iter().zip(&s.point_rows).map(|(p, row)| (-row, pull_per_newton(p.2))).collect();
    cases.push((solved.self_weight(), pull_per_newton(centre_y) * model::TOTAL_MASS * G));
    for (load, pull) in cases {
        let direct = direct_static(s, &load);
        let (model_pull, stress) = (s.bolt_pull_row.dot(&direct), solved.bolt_row.dot(&direct));
        assert!((model_pull - pull).abs() < 1e-9 * pull, "pull {model_pull} N, the lever rule's {pull} N");
        assert!((stress - pull * stress_per_pull).abs() < 1e-9 * stress, "stress {stress:e} Pa");
    }
    // A genuine stress concentration, in the classical range of a bolt hole.
    assert!((1.0..3.0).contains(&s.bolt_kt), "K_t {}", s.bolt_kt);
}

/// The file is the model's kept modes (`STOW_BLESS=1` rewrites it).
#[test]
fn box_modes_csv_matches_shipped() {
    let solved = SolvedBox::new();
    println!("{}", summary(&solved));
    let rows = file_rows(&solved);
    let text = csv_text(&rows);
    assert_rows_match(&parse_csv(&text).unwrap(), &rows, "the text read back");
    let path = shipped_path();
    if std::env::var_os("STOW_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(&path, &text).unwrap();
        return;
    }
    let shipped = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let shipped = parse_csv(&shipped).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_rows_match(&shipped, &rows, "the shipped file");
}

/// The file does not depend on the last bits of the matrices: a relative change of 2e-16
/// in every entry of `K` and `M` (what another platform's rounding may do) leaves it within
/// the tolerance of the comparison.
#[test]
fn box_modes_file_is_stable_under_last_bit_changes() {
    let base = file_rows(&SolvedBox::new());
    let mut structure = model::build();
    let n = structure.n();
    for i in 0..n {
        for j in 0..=i {
            // A fixed pattern of signs and sizes in [−1, 1], different for K and M.
            let pattern = |seed: usize| ((i * 7919 + j * 104_729 + seed) % 1000) as f64 / 500.0 - 1.0;
            for (matrix, seed) in [(&mut structure.stiffness, 17), (&mut structure.mass, 613)] {
                let changed = matrix[(i, j)] * (1.0 + 2e-16 * pattern(seed));
                matrix[(i, j)] = changed;
                matrix[(j, i)] = changed;
            }
        }
    }
    let perturbed = SolvedBox::from_structure(structure);
    assert_rows_match(&file_rows(&perturbed), &base, "the perturbed model");
}

/// The design's requirement: the box on its bolts, as a rigid body, has no mode in the
/// road's band. Its lowest (nodding about the bolts' line) is above 40 Hz with the doublers;
/// the 2 mm back plate alone puts it in the band, below 20 Hz.
#[test]
fn box_mounting_modes_are_above_the_road() {
    let reinforced = partition_frequencies(&model::build(), 0..6);
    assert!(reinforced[0] > 40.0, "the box nods on its bolts at {:.1} Hz", reinforced[0]);
    let bare = model::build_with(bolt::BoltPatch { doubler_thickness: 0.0, ..model::BOLT_PATCH });
    let bare = partition_frequencies(&bare, 0..6);
    assert!(bare[0] < 20.0, "without doublers the box nods at {:.1} Hz", bare[0]);
    println!("the box nods on its bolts at {:.2} Hz, without doublers {:.2} Hz", reinforced[0], bare[0]);
}
