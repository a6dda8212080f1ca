//! The implicit method's matrix `E = d I − J` (`d = 1/(γh)`, `J = ∂f/∂y`), built from the
//! system's Jacobian and factorised, and kept across steps while it is the same matrix.
//!
//! Where it is stored is chosen once per run from the Jacobian's pattern:
//!
//! - **banded** (`banded.rs`) when the pattern lies within a few diagonals of the main one, as
//!   a column of particles does in the order lowering gives its states: cost linear in the
//!   states, with small constants;
//! - **sparse**, by faer's LU on the pattern with its fill-reducing symbolic analysis done
//!   once, for 16 states or more otherwise;
//! - **dense**, by nalgebra's LU with partial pivoting, for small systems and for a system
//!   that gives no Jacobian (then by forward differences, one right-hand side per state).
//!
//! **Reuse.** A step factorises `E` only when it differs from the factorised one: when the
//! Jacobian's entries are not bit for bit those of the last factorisation, or when `d`
//! differs from the last one by more than [`REUSE_DIAGONAL`] of itself. A linear system
//! (springs, dampers, a penalty contact in one mode) has the same Jacobian at every step, and
//! its steps between the input's samples are one sample interval long up to the rounding of
//! the sample times; those steps then solve with one factorisation. Using `d'` for `d`
//! amounts to the Jacobian `J + (d' − d) I`: a change of `REUSE_DIAGONAL · d`, which moves
//! the step by a relative amount of the same order, ten thousand times below the finest
//! tolerance a run accepts.

use nalgebra::DMatrix;

use super::banded::BandedLu;
use super::system::{HybridSystem, Mode};

/// Systems of at least this many states with a Jacobian pattern are factorised sparse (when
/// not banded).
const SPARSE_FROM: usize = 16;

/// A pattern is factorised banded when its elimination costs at most this many
/// multiply-adds per state, `kl · (kl + ku)` for `kl` sub- and `ku` super-diagonals...
const BANDED_WORK_PER_STATE: usize = 64;

/// ...and a solve at most this many, `2 kl + ku` (a pattern with no sub-diagonals but one far
/// super-diagonal entry costs nothing to factorise, and `n` times its reach to solve).
const BANDED_SOLVE_PER_STATE: usize = 32;

/// The relative change in `d = 1/(γh)` below which a factorisation is reused with the same
/// Jacobian; see the module documentation.
pub(super) const REUSE_DIAGONAL: f64 = 1e-12;

/// How `E` is stored and factorised.
#[derive(Clone, Debug, Default)]
enum Storage {
    /// Not prepared for a system yet.
    #[default]
    Unprepared,
    /// Dense: the Jacobian by the system's pattern or by differences, column-major; the
    /// factors of `E`.
    Dense {
        pattern: Option<Vec<(usize, usize)>>,
        jacobian: DMatrix<f64>,
        lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    },
    /// Banded, on the system's pattern.
    Banded { pattern: Vec<(usize, usize)>, band: BandedLu },
    /// Sparse, by faer's LU.
    Sparse(Box<SparseMatrix>),
}

/// `E`, the Jacobian it was built from and whether its factors are current.
#[derive(Clone, Debug, Default)]
pub(super) struct Linear {
    storage: Storage,
    /// The kinematic rows taken out of `E` before it is stored; `None` without a pattern.
    reduction: Option<Reduction>,
    /// The system's Jacobian entries at the step's start, in its pattern's order.
    entries: Vec<f64>,
    /// The entries of the reduced Jacobian that `storage` holds (`entries` without a
    /// reduction).
    stored_entries: Vec<f64>,
    /// The reduced right-hand side of a solve.
    reduced: Vec<f64>,
    /// The entries and `d` of the factorised matrix; `None` when none is.
    factorised: Option<(Vec<f64>, f64)>,
    /// A perturbed state and its derivative, for differences.
    perturbed: Vec<f64>,
    perturbed_rate: Vec<f64>,
}

/// What making `E` ready for a step cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Linearisation {
    /// Right-hand-side evaluations for a differenced Jacobian (0 with the system's).
    pub(super) rhs_evaluations: u64,
    /// Whether the Jacobian came from the system (`false`: from differences).
    pub(super) jacobian_from_system: bool,
    /// Whether `E` was factorised (`false`: the last factors were still `E`'s).
    pub(super) factorised: bool,
    /// Whether `E` is singular: the step cannot be taken.
    pub(super) singular: bool,
}

impl Linear {
    /// Choose the storage for `n` states and the system's Jacobian `pattern`, if it gives one.
    pub(super) fn prepare(&mut self, n: usize, pattern: Option<Vec<(usize, usize)>>) {
        self.perturbed.resize(n, 0.0);
        self.perturbed_rate.resize(n, 0.0);
        self.factorised = None;
        self.entries = vec![0.0; pattern.as_ref().map_or(0, Vec::len)];
        let Some(pattern) = pattern else {
            self.reduction = None;
            self.storage = Storage::Dense { pattern: None, jacobian: DMatrix::zeros(n, n), lu: None };
            return;
        };
        let (reduction, pattern) = Reduction::new(n, &pattern);
        let m = reduction.kept.len();
        self.reduced = vec![0.0; m];
        self.stored_entries = vec![0.0; pattern.len()];
        self.reduction = Some(reduction);
        self.storage = if let Some((lower, upper)) = band_of(m, &pattern) {
            Storage::Banded { band: BandedLu::new(m, lower, upper), pattern }
        } else if m >= SPARSE_FROM
            && let Some(sparse) = SparseMatrix::new(m, &pattern)
        {
            Storage::Sparse(Box::new(sparse))
        } else {
            Storage::Dense { pattern: Some(pattern), jacobian: DMatrix::zeros(m, m), lu: None }
        };
    }

    /// The storage chosen, for the statistics: `"banded"`, `"sparse"` or `"dense"`.
    pub(super) fn storage_name(&self) -> &'static str {
        match self.storage {
            Storage::Banded { .. } => "banded",
            Storage::Sparse(_) => "sparse",
            Storage::Dense { .. } | Storage::Unprepared => "dense",
        }
    }

    /// Make `E = d I − J(t, y)` ready to solve with, factorising it unless the current
    /// factors are already its own.
    pub(super) fn linearise<S: HybridSystem>(
        &mut self,
        system: &mut S,
        (t, y, f0): (f64, &[f64], &[f64]),
        mode: &Mode,
        d: f64,
    ) -> Linearisation {
        let mut cost = Linearisation { jacobian_from_system: true, ..Linearisation::default() };
        let differenced = matches!(self.storage, Storage::Dense { pattern: None, .. });
        if differenced {
            cost = Linearisation { rhs_evaluations: y.len() as u64, ..Linearisation::default() };
        } else {
            system.jacobian_values(t, y, mode, &mut self.entries);
            if let Some((entries, factorised_d)) = &self.factorised
                && (d - factorised_d).abs() <= REUSE_DIAGONAL * d
                && entries.iter().zip(&self.entries).all(|(a, b)| a.to_bits() == b.to_bits())
            {
                return cost;
            }
        }
        cost.factorised = true;
        if let Some(reduction) = &mut self.reduction {
            reduction.reduce(&self.entries, d, &mut self.stored_entries);
        }
        let m = self.reduced.len();
        let factorised = match &mut self.storage {
            Storage::Banded { pattern, band } => {
                band.clear();
                for (&(i, j), &value) in pattern.iter().zip(&self.stored_entries) {
                    band.add(i, j, -value);
                }
                for i in 0..m {
                    band.add(i, i, d);
                }
                band.factorise()
            }
            Storage::Sparse(sparse) => sparse.factorise(&self.stored_entries, d),
            Storage::Dense { pattern, jacobian, lu } => {
                match pattern {
                    Some(pattern) => {
                        jacobian.fill(0.0);
                        for (&(i, j), &v) in pattern.iter().zip(&self.stored_entries) {
                            jacobian[(i, j)] += v;
                        }
                    }
                    None => difference_jacobian(
                        system,
                        (t, y, f0),
                        mode,
                        (&mut self.perturbed, &mut self.perturbed_rate),
                        jacobian,
                    ),
                }
                let size = jacobian.nrows();
                let mut e = lu.take().map_or_else(|| DMatrix::zeros(size, size), |lu| lu.l_unpack());
                for (e, j) in e.as_mut_slice().iter_mut().zip(jacobian.as_slice()) {
                    *e = -j;
                }
                for i in 0..size {
                    e[(i, i)] += d;
                }
                let factors = e.lu();
                let invertible = factors.is_invertible();
                *lu = Some(factors);
                invertible
            }
            Storage::Unprepared => unreachable!("the integrator prepares the implicit method before a run"),
        };
        cost.singular = !factorised;
        self.factorised = (factorised && !differenced).then(|| {
            let mut kept = self.factorised.take().map(|(kept, _)| kept).unwrap_or_default();
            kept.clone_from(&self.entries);
            (kept, d)
        });
        cost
    }

    /// `u = E⁻¹ u` by the factors of the last [`linearise`](Self::linearise), which must
    /// not have been singular.
    pub(super) fn solve(&mut self, u: &mut [f64]) {
        let mut reduced = std::mem::take(&mut self.reduced);
        match &self.reduction {
            Some(reduction) => {
                reduction.gather(u, &mut reduced);
                self.solve_stored(&mut reduced);
                reduction.scatter(&reduced, u);
            }
            None => self.solve_stored(u),
        }
        self.reduced = reduced;
    }

    /// `u = S⁻¹ u` for the stored (reduced) matrix `S`.
    fn solve_stored(&self, u: &mut [f64]) {
        match &self.storage {
            Storage::Banded { band, .. } => band.solve(u),
            Storage::Sparse(sparse) => sparse.solve(u),
            Storage::Dense { lu: Some(lu), .. } => {
                let n = u.len();
                lu.solve_mut(&mut nalgebra::DVectorViewMut::from_slice(u, n));
            }
            Storage::Dense { lu: None, .. } | Storage::Unprepared => {
                unreachable!("a step solves only after factorising")
            }
        }
    }
}

/// The bandwidths `(kl, ku)` when a reduced matrix of order `m` with this pattern is stored
/// as a band: at least [`SPARSE_FROM`] states, and cheap to factorise and to solve.
fn band_of(m: usize, pattern: &[(usize, usize)]) -> Option<(usize, usize)> {
    let (lower, upper) = BandedLu::bandwidths(pattern);
    let cheap =
        lower * (lower + upper) <= BANDED_WORK_PER_STATE && 2 * lower + upper <= BANDED_SOLVE_PER_STATE;
    (m >= SPARSE_FROM && cheap).then_some((lower, upper))
}

/// How the implicit method will store the matrix of a system of `n` states with this
/// Jacobian `pattern` (`None`: the system gives none): `"banded"`, `"sparse"` or `"dense"`, as
/// [`Stats::matrix`](super::Stats::matrix) will say (`"sparse"` unless faer's analysis then
/// fails, which falls back to dense). For choosing a method before the run.
pub fn implicit_storage(n: usize, pattern: Option<&[(usize, usize)]>) -> &'static str {
    let Some(pattern) = pattern else {
        return "dense";
    };
    let (reduction, reduced) = Reduction::new(n, pattern);
    let m = reduction.kept.len();
    if band_of(m, &reduced).is_some() {
        "banded"
    } else if m >= SPARSE_FROM {
        "sparse"
    } else {
        "dense"
    }
}

/// The pattern of `E` in compressed columns, where the Jacobian's entries and the diagonal go,
/// the symbolic factorisation, and the numeric one.
#[derive(Clone, Debug)]
struct SparseMatrix {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    /// The slot in `values` of each of the system's Jacobian entries, in its order.
    jacobian_slot: Vec<usize>,
    /// The slot of each diagonal entry.
    diagonal_slot: Vec<usize>,
    /// `E`'s values in `row_idx` order.
    values: Vec<f64>,
    symbolic: faer::sparse::linalg::solvers::SymbolicLu<usize>,
    lu: Option<faer::sparse::linalg::solvers::Lu<usize, f64>>,
}

impl SparseMatrix {
    /// `E`'s structure for `n` states and the Jacobian entries `pattern`; `None` when faer
    /// cannot analyse it (then the dense path is taken).
    fn new(n: usize, pattern: &[(usize, usize)]) -> Option<SparseMatrix> {
        let mut entries: Vec<(usize, usize)> = pattern.iter().map(|&(i, j)| (j, i)).collect();
        entries.extend((0..n).map(|i| (i, i)));
        entries.sort_unstable();
        entries.dedup();
        let mut col_ptr = vec![0; n + 1];
        for &(j, _) in &entries {
            col_ptr[j + 1] += 1;
        }
        for j in 0..n {
            col_ptr[j + 1] += col_ptr[j];
        }
        let row_idx: Vec<usize> = entries.iter().map(|&(_, i)| i).collect();
        let slot = |i: usize, j: usize| entries.binary_search(&(j, i)).ok();
        let jacobian_slot = pattern.iter().map(|&(i, j)| slot(i, j)).collect::<Option<Vec<_>>>()?;
        let diagonal_slot = (0..n).map(|i| slot(i, i)).collect::<Option<Vec<_>>>()?;
        let structure = faer::sparse::SymbolicSparseColMatRef::new_checked(n, n, &col_ptr, None, &row_idx);
        let symbolic = faer::sparse::linalg::solvers::SymbolicLu::try_new(structure).ok()?;
        let values = vec![0.0; row_idx.len()];
        Some(SparseMatrix { col_ptr, row_idx, jacobian_slot, diagonal_slot, values, symbolic, lu: None })
    }

    /// `E = d I − J` from the Jacobian's entries, factorised; `false` when it is singular.
    fn factorise(&mut self, jacobian: &[f64], d: f64) -> bool {
        self.values.fill(0.0);
        for (&slot, &value) in self.jacobian_slot.iter().zip(jacobian) {
            self.values[slot] -= value;
        }
        for &slot in &self.diagonal_slot {
            self.values[slot] += d;
        }
        let n = self.diagonal_slot.len();
        let structure =
            faer::sparse::SymbolicSparseColMatRef::new_checked(n, n, &self.col_ptr, None, &self.row_idx);
        let matrix = faer::sparse::SparseColMatRef::new(structure, &self.values);
        self.lu =
            faer::sparse::linalg::solvers::Lu::try_new_with_symbolic(self.symbolic.clone(), matrix).ok();
        self.lu.is_some()
    }

    fn solve(&self, u: &mut [f64]) {
        use faer::linalg::solvers::Solve;
        let lu = self.lu.as_ref().expect("a step solves only after factorising");
        let n = u.len();
        lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(u, n, 1));
    }
}

/// The Jacobian by forward differences, column by column, into `jacobian` (column-major).
fn difference_jacobian<S: HybridSystem>(
    system: &mut S,
    (t, y, f0): (f64, &[f64], &[f64]),
    mode: &Mode,
    (perturbed, rate): (&mut [f64], &mut [f64]),
    jacobian: &mut DMatrix<f64>,
) {
    let n = y.len();
    perturbed.copy_from_slice(y);
    for j in 0..n {
        let saved = perturbed[j];
        let delta = (f64::EPSILON * saved.abs().max(1e-5)).sqrt();
        perturbed[j] = saved + delta;
        // The increment actually represented.
        let delta = perturbed[j] - saved;
        system.rhs(t, perturbed, mode, rate);
        perturbed[j] = saved;
        let column = &mut jacobian.as_mut_slice()[j * n..(j + 1) * n];
        for i in 0..n {
            column[i] = (rate[i] - f0[i]) / delta;
        }
    }
}

/// The kinematic rows of `E`, solved for outside the stored matrix.
///
/// A state whose derivative is a multiple of one other state's, `ẏ_i = a y_k` (a position
/// whose rate is its velocity), has the row `d u_i − a u_k = r_i` in `E u = r`: so
/// `u_i = (r_i + a u_k)/d`. Put into the other rows, that leaves the matrix
/// `S = d I − J_S` on the remaining states, with `J_S = J_kept + J_(kept, i) a / d` moved onto
/// column `k`: for particles on springs `S = d I − C − K/d` on the velocities alone, half the
/// order and (for a column) a third of the bandwidth. A state whose derivative depends on no
/// state is eliminated the same way with `a = 0`. A state whose `k` is itself eliminated is
/// kept, so the remaining states determine every eliminated one.
#[derive(Clone, Debug)]
struct Reduction {
    /// The kept states, in order: the reduced system's states.
    kept: Vec<usize>,
    /// Each eliminated state `i` with its `k` and the entry index of `a`, if any.
    eliminated: Vec<(usize, Option<(usize, usize)>)>,
    /// The reduced Jacobian's entries: `(entry index of J_rj, None)` for a kept column `j`, or
    /// `(entry index of J_ri, Some(entry index of a_i))` for an eliminated column `i` with its
    /// `k`, in the order of the reduced pattern.
    stored: Vec<(usize, Option<usize>)>,
    /// For the right-hand side: `(reduced row r, state i, entry index of J_ri)` for each entry
    /// of a kept row in an eliminated column.
    couplings: Vec<(usize, usize, usize)>,
    /// `J_ri / d` for each coupling, `a / d` for each eliminated state, and `1/d`, of the
    /// factorised matrix.
    coupling_factors: Vec<f64>,
    elimination_factors: Vec<f64>,
    inverse_d: f64,
}

impl Reduction {
    /// The reduction of a Jacobian `pattern` of `n` states, and the reduced pattern in the
    /// kept states' numbering.
    fn new(n: usize, pattern: &[(usize, usize)]) -> (Reduction, Vec<(usize, usize)>) {
        let mut row_entries = vec![Vec::new(); n];
        for (entry, &(i, j)) in pattern.iter().enumerate() {
            row_entries[i].push((j, entry));
        }
        // A row with no entry, or a single one off the diagonal.
        let single = |i: usize| match row_entries[i].as_slice() {
            [] => true,
            [(j, _)] => *j != i,
            _ => false,
        };
        let eliminable: Vec<bool> =
            (0..n).map(|i| single(i) && row_entries[i].first().is_none_or(|&(k, _)| !single(k))).collect();
        let kept: Vec<usize> = (0..n).filter(|&i| !eliminable[i]).collect();
        let mut reduced_index = vec![usize::MAX; n];
        for (r, &i) in kept.iter().enumerate() {
            reduced_index[i] = r;
        }
        let eliminated: Vec<(usize, Option<(usize, usize)>)> =
            (0..n).filter(|&i| eliminable[i]).map(|i| (i, row_entries[i].first().copied())).collect();
        let (mut stored, mut reduced_pattern, mut couplings) = (Vec::new(), Vec::new(), Vec::new());
        for (entry, &(i, j)) in pattern.iter().enumerate() {
            let r = reduced_index[i];
            if r == usize::MAX {
                continue;
            }
            if !eliminable[j] {
                stored.push((entry, None));
                reduced_pattern.push((r, reduced_index[j]));
                continue;
            }
            couplings.push((r, j, entry));
            if let Some((k, a)) = row_entries[j].first().copied() {
                stored.push((entry, Some(a)));
                reduced_pattern.push((r, reduced_index[k]));
            }
        }
        let reduction = Reduction {
            kept,
            eliminated,
            stored,
            couplings,
            coupling_factors: Vec::new(),
            elimination_factors: Vec::new(),
            inverse_d: 0.0,
        };
        (reduction, reduced_pattern)
    }

    /// The reduced Jacobian's entries `J_S` from the system's, for `d`, and the factors the
    /// solves need: `J_ri / d` for each coupling and `a / d` for each eliminated state.
    fn reduce(&mut self, entries: &[f64], d: f64, stored: &mut [f64]) {
        let inverse = 1.0 / d;
        for (out, &(entry, a)) in stored.iter_mut().zip(&self.stored) {
            *out = match a {
                None => entries[entry],
                Some(a) => entries[entry] * entries[a] * inverse,
            };
        }
        self.coupling_factors.clear();
        self.coupling_factors.extend(self.couplings.iter().map(|&(_, _, entry)| entries[entry] * inverse));
        self.elimination_factors.clear();
        self.elimination_factors.extend(
            self.eliminated.iter().map(|&(_, source)| source.map_or(0.0, |(_, a)| entries[a] * inverse)),
        );
        self.inverse_d = inverse;
    }

    /// The reduced right-hand side of `E u = r` (`r` in `u`): `r_r + Σ_i J_ri r_i / d` on the
    /// kept rows.
    fn gather(&self, u: &[f64], reduced: &mut [f64]) {
        for (out, &i) in reduced.iter_mut().zip(&self.kept) {
            *out = u[i];
        }
        for (&(r, i, _), &factor) in self.couplings.iter().zip(&self.coupling_factors) {
            reduced[r] += factor * u[i];
        }
    }

    /// `u` from the reduced solution: the kept states, then `u_i = r_i / d + (a / d) u_k`.
    fn scatter(&self, reduced: &[f64], u: &mut [f64]) {
        for (&value, &i) in reduced.iter().zip(&self.kept) {
            u[i] = value;
        }
        for (&(i, source), &factor) in self.eliminated.iter().zip(&self.elimination_factors) {
            let from = source.map_or(0.0, |(k, _)| u[k]);
            u[i] = u[i] * self.inverse_d + factor * from;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::system::{Direction, HybridSystem, Mode};
    use super::Linear;
    use nalgebra::{DMatrix, DVector};

    /// A system that is only a Jacobian: `pattern` with `values`.
    struct Jacobian {
        n: usize,
        pattern: Vec<(usize, usize)>,
        values: Vec<f64>,
    }

    impl HybridSystem for Jacobian {
        fn n_states(&self) -> usize {
            self.n
        }
        fn n_guards(&self) -> usize {
            0
        }
        fn rhs(&mut self, _t: f64, _y: &[f64], _mode: &Mode, dydt: &mut [f64]) {
            dydt.fill(0.0);
        }
        fn jacobian_pattern(&self) -> Option<Vec<(usize, usize)>> {
            Some(self.pattern.clone())
        }
        fn jacobian_values(&mut self, _t: f64, _y: &[f64], _mode: &Mode, out: &mut [f64]) {
            out.copy_from_slice(&self.values);
        }
        fn guards(&mut self, _t: f64, _y: &[f64], _mode: &Mode, _g: &mut [f64]) {}
        fn guard_direction(&self, _i: usize, _mode: &Mode) -> Option<Direction> {
            None
        }
        fn reset(&mut self, _i: usize, _t: f64, _y: &mut [f64], mode: &Mode) -> Mode {
            mode.clone()
        }
    }

    /// A deterministic pseudo-random number in [−1, 1).
    fn noise(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Three states, then `particles` particles, each a position whose rate is its velocity
    /// and a velocity coupled to the positions and velocities of its neighbours within
    /// `reach`, and with `far` a few of them further away. State 0 depends on nothing; state 2
    /// is the rate of the first velocity and state 1 its rate (a chain: 1 is kept, 2
    /// eliminated).
    fn particles(particles: usize, reach: usize, far: bool, seed: &mut u64) -> Jacobian {
        let (q, v) = (|p: usize| 3 + 2 * p, |p: usize| 4 + 2 * p);
        let mut pattern = vec![(1, 2), (2, v(0)), (v(0), 1), (v(1), 2)];
        for p in 0..particles {
            pattern.push((q(p), v(p)));
            for r in p.saturating_sub(reach)..(p + reach + 1).min(particles) {
                pattern.push((v(p), q(r)));
                pattern.push((v(p), v(r)));
            }
            if far && p % 5 == 0 {
                pattern.push((v(p), q((p * 7 + 3) % particles)));
            }
        }
        pattern.sort_unstable();
        pattern.dedup();
        let values =
            pattern.iter().map(|&(i, j)| 50.0 * noise(seed) + if i == j { -100.0 } else { 0.0 }).collect();
        Jacobian { n: 3 + 2 * particles, pattern, values }
    }

    /// `E⁻¹ r` by nalgebra's dense LU.
    fn dense_solution(system: &Jacobian, d: f64, r: &[f64]) -> Vec<f64> {
        let n = system.n;
        let mut e = DMatrix::<f64>::identity(n, n) * d;
        for (&(i, j), &v) in system.pattern.iter().zip(&system.values) {
            e[(i, j)] -= v;
        }
        e.lu().solve(&DVector::from_column_slice(r)).unwrap().as_slice().to_vec()
    }

    fn check(system: &mut Jacobian, storage: &str, seed: &mut u64) {
        let n = system.n;
        let mut linear = Linear::default();
        linear.prepare(n, system.jacobian_pattern());
        assert_eq!(linear.storage_name(), storage);
        let y = vec![0.0; n];
        for d in [4000.0, 0.7, 1e7] {
            let cost = linear.linearise(system, (0.0, &y, &y), &Mode::from_bits(0), d);
            assert!(cost.factorised && !cost.singular && cost.jacobian_from_system);
            let r: Vec<f64> = (0..n).map(|_| noise(seed)).collect();
            let mut u = r.clone();
            linear.solve(&mut u);
            let reference = dense_solution(system, d, &r);
            for i in 0..n {
                assert!(
                    (u[i] - reference[i]).abs() <= 1e-10 * (1.0 + reference[i].abs()),
                    "{storage}, d = {d}: u[{i}] = {} against {}",
                    u[i],
                    reference[i]
                );
            }
        }
    }

    #[test]
    fn kinematic_rows_are_eliminated_and_the_rest_solved_banded_sparse_or_dense() {
        let mut seed = 11;
        check(&mut particles(30, 1, false, &mut seed), "banded", &mut seed);
        check(&mut particles(30, 3, false, &mut seed), "banded", &mut seed);
        check(&mut particles(40, 1, true, &mut seed), "sparse", &mut seed);
        check(&mut particles(5, 1, true, &mut seed), "dense", &mut seed);
    }

    #[test]
    fn the_storage_is_known_before_the_run() {
        let mut seed = 23;
        for (system, storage) in [
            (particles(30, 1, false, &mut seed), "banded"),
            (particles(40, 1, true, &mut seed), "sparse"),
            (particles(5, 1, false, &mut seed), "dense"),
        ] {
            assert_eq!(super::implicit_storage(system.n, Some(&system.pattern)), storage);
            let mut linear = Linear::default();
            linear.prepare(system.n, Some(system.pattern.clone()));
            assert_eq!(linear.storage_name(), storage);
        }
        assert_eq!(super::implicit_storage(100, None), "dense");
    }

    #[test]
    fn one_far_entry_above_the_diagonal_is_not_stored_as_a_band() {
        // Nothing to factorise below the diagonal, but a solve would sweep 40 columns a row.
        let mut seed = 17;
        let mut pattern: Vec<(usize, usize)> = (0..40).map(|i| (i, i)).collect();
        pattern.push((0, 39));
        let values = pattern
            .iter()
            .map(|&(i, j)| 10.0 * noise(&mut seed) + if i == j { -100.0 } else { 0.0 })
            .collect();
        check(&mut Jacobian { n: 40, pattern, values }, "sparse", &mut seed);
    }

    #[test]
    fn the_reduction_keeps_the_velocities_and_the_chained_position() {
        let system = particles(4, 1, false, &mut 3);
        let (reduction, pattern) = super::Reduction::new(system.n, &system.pattern);
        // State 1 and the four velocities; state 0, state 2 and the positions go.
        assert_eq!(reduction.kept, vec![1, 4, 6, 8, 10]);
        let eliminated: Vec<usize> = reduction.eliminated.iter().map(|&(i, _)| i).collect();
        assert_eq!(eliminated, vec![0, 2, 3, 5, 7, 9]);
        // A column of particles reduces to a tridiagonal matrix on the velocities.
        assert!(pattern.iter().all(|&(i, j)| i.abs_diff(j) <= 1), "{pattern:?}");
    }

    #[test]
    fn the_same_matrix_is_factorised_once_and_a_new_step_size_refactorises() {
        let mut system = particles(20, 1, false, &mut 5);
        let n = system.n;
        let mut linear = Linear::default();
        linear.prepare(n, system.jacobian_pattern());
        let y = vec![0.0; n];
        let mode = Mode::from_bits(0);
        let d = 4000.0;
        assert!(linear.linearise(&mut system, (0.0, &y, &y), &mode, d).factorised);
        // The same Jacobian, `d` changed by rounding only: reused.
        assert!(!linear.linearise(&mut system, (1.0, &y, &y), &mode, d * (1.0 + 1e-15)).factorised);
        // A new step size.
        assert!(linear.linearise(&mut system, (2.0, &y, &y), &mode, 1.001 * d).factorised);
        // A changed Jacobian entry.
        system.values[3] += 1e-9;
        assert!(linear.linearise(&mut system, (3.0, &y, &y), &mode, 1.001 * d).factorised);
        // The solve after a reuse uses the factorised matrix, the reused one's `d`.
        assert!(!linear.linearise(&mut system, (4.0, &y, &y), &mode, 1.001 * d * (1.0 - 1e-14)).factorised);
        let r: Vec<f64> = (0..n).map(|i| (i as f64).sin()).collect();
        let mut u = r.clone();
        linear.solve(&mut u);
        let reference = dense_solution(&system, 1.001 * d, &r);
        assert!(u.iter().zip(&reference).all(|(a, b)| (a - b).abs() <= 1e-12 * (1.0 + b.abs())));
    }
}
