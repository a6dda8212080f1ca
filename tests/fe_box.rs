//! The shipped modal data of the stowage box, `models/data/box_modes.csv`, made here from a
//! small finite-element model of the seed paper's box (issue 17; MODEL.md §7), and the
//! model's checks against independent truth.
//!
//! The model (`fe_box/model.rs`): the 1.6 × 0.5 m floor of 2 mm steel as 16 × 6
//! Bogner–Fox–Schmit plate elements (`fe_box/plate.rs`), its seams to the walls elastic
//! against rotation, hung in the walls and lid as one rigid shell, which four bolts hold to
//! the hull through the back plate (`fe_box/bolt.rs`: each an annular plate round its
//! washer normal to the hull, a lap joint in its plane). 390 degrees of freedom: 6 of the
//! shell, 384 of the floor. Its modes are those of `K φ = ω² M φ` by the Cholesky factor of
//! `M` and a symmetric eigensolver (nalgebra); the file keeps the lowest `KEPT_MODES`, each
//! with `ζ = 0.02`.
//!
//! The bolt hole's stress is calibrated once: the annulus gives a nominal bending stress
//! per newton of bolt pull, and a factor `Kt` makes a static 1 N load at `floor_centre` give
//! the shipped unit-stress model's 0.105 MPa (models/stowage_box.stow), so the three
//! approaches of the stowage box example start from one stress per newton. `Kt` comes out
//! at 0.385: below 1, a calibration rather than a stress concentration (the annulus round a
//! rigid washer is severe; the unit-stress model was itself scaled to the paper's damage).
//! The self-weight's stress then follows from the model (40.2 MPa per g at the bolt hole);
//! it is reported, not fitted. `models/data/README.md` has the model's numbers.
//!
//! The checks: the plate element against Timoshenko's, Navier's and Lévy's closed forms and
//! under refinement, the bolt annulus against the clamped plate under a point load, the
//! rigid-body mass against point masses, the modes mass-normalised and complete (their effective masses sum to the box's mass), the
//! modal static response equal to the direct solve `K⁻¹ f`, and the file equal to the one
//! shipped (to 1e-9 of each number, or 1e-10 of its column's largest, the eigensolution's
//! rounding, which a last-bit change of the matrices shows; `STOW_BLESS=1` rewrites it).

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
/// The shipped unit-stress model's bolt-hole stress per newton of cargo load, Pa/N.
const BOLT_HOLE_PER_NEWTON: f64 = 0.105e6;

/// The level, relative to a column's largest number, below which a number of the file is
/// rounding.
const NOISE: f64 = 1e-10;

/// The CSV header, the contract of issue 17 in the mount frame.
const HEADER: &str = "mode,f [Hz],zeta,gamma_1 [kg^0.5],gamma_2 [kg^0.5],gamma_3 [kg^0.5],\
phi:floor_centre [kg^-0.5],phi:floor_front [kg^-0.5],phi:floor_rear [kg^-0.5],\
stress:bolt_hole [MPa/(kg^0.5*m)],stress:weld [MPa/(kg^0.5*m)]";

/// The solved box: the structure, its modes, and the calibrated hot-spot rows.
struct SolvedBox {
    structure: Structure,
    modes: Modes,
    /// The bolt hole's calibration factor (`Kt`).
    kt: f64,
    /// The bolt hole's stress, Pa per unit coordinate, `Kt` included.
    bolt_row: DVector<f64>,
}

impl SolvedBox {
    fn new() -> SolvedBox {
        SolvedBox::from_structure(model::build())
    }

    fn from_structure(structure: Structure) -> SolvedBox {
        let modes = model::solve(&structure);
        let nominal_row = &structure.bolt_pull_row * structure.bolt_stress_per_newton;
        let nominal = nominal_row.dot(&direct_static(&structure, &-&structure.point_rows[0]));
        let kt = BOLT_HOLE_PER_NEWTON / nominal;
        SolvedBox { bolt_row: nominal_row * kt, structure, modes, kt }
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
    let mut rows: Vec<Vec<f64>> = (0..KEPT_MODES).map(|j| solved.file_row(j)).collect();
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
    writeln!(out, "mass: floor {:.3} kg, shell {:.3} kg", s.floor_mass, s.shell_mass).unwrap();
    writeln!(
        out,
        "seam k_theta {:.1} N m/rad/m; bolt k_n {:.4e} N/m, k_t {:.4e} N/m",
        s.seam_stiffness, s.bolt_stiffness.0, s.bolt_stiffness.1
    )
    .unwrap();
    writeln!(
        out,
        "bolt nominal {:.4} MPa per N of pull; Kt {:.4}",
        s.bolt_stress_per_newton / 1e6,
        solved.kt
    )
    .unwrap();
    for j in 0..KEPT_MODES {
        let row = solved.file_row(j);
        let numbers: Vec<String> = row[2..].iter().map(|v| format!("{v:+.4e}")).collect();
        writeln!(out, "mode {:2}: {:8.3} Hz  {}", j + 1, row[0], numbers.join(" ")).unwrap();
    }
    for d in 0..3 {
        let kept: f64 = (0..KEPT_MODES).map(|j| solved.gamma(j, d).powi(2)).sum();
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
        let kept = (0..KEPT_MODES).fold(DVector::zeros(s.n()), |u, j| {
            let phi = solved.shape(j);
            u + &phi * (phi.dot(&load) / solved.modes.omega_squared[j])
        });
        let [bolt, weld] = solved.stress_rows();
        writeln!(
            out,
            "{name}: bolt {:.5} MPa (20 modes {:.5}), weld {:.5} MPa (20 modes {:.5}), u3 centre {:.4e} m",
            bolt.dot(&direct) / 1e6,
            bolt.dot(&kept) / 1e6,
            weld.dot(&direct) / 1e6,
            weld.dot(&kept) / 1e6,
            s.point_rows[0].dot(&direct)
        )
        .unwrap();
    }
    out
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
/// (exact for the second moments of a uniform rectangle), the floor at its areal density
/// and the walls and lid at theirs.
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
    let weighted = std::iter::once((floor, s.floor_mass))
        .chain(panels.iter().map(|&p| (p, s.shell_mass * p.1.norm() * p.2.norm() / shell_area)));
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
/// point and for the self-weight, at every hot spot and floor point; the calibration holds.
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
    let bolt_at_centre = solved.bolt_row.dot(&direct_static(s, &loads[0]));
    assert!((bolt_at_centre - BOLT_HOLE_PER_NEWTON).abs() < 1e-9 * BOLT_HOLE_PER_NEWTON);
    assert!(solved.kt > 0.0 && solved.kt.is_finite());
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
