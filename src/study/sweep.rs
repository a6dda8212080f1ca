//! Design sweeps: many runs of one compiled scenario, each with some parameters changed, in
//! parallel, with one row of results per variant.
//!
//! A [`Plan`] numbers its variants `0 .. len`: a **grid** is the cartesian product of its
//! axes with the first axis varying slowest (as nested loops in the order written); a
//! **Monte Carlo** plan draws every variant's values from its own generator (see `sample`).
//! A [`Shard`] `I/N` takes the variants whose index is `I − 1` modulo `N` (`I` counts from 1,
//! as `SLURM_ARRAY_TASK_ID` does for `--array=1-N`), so `N` machines split a study evenly
//! and their rows interleave back into the unsharded order.
//!
//! [`run`] evaluates variants on a `rayon` pool of `jobs` threads (one job: on the calling
//! thread), each thread with its own clone of the backend (the compiled code is shared), its
//! own integrator workspace and its own fatigue damage models ([`FatigueModels`], rebuilt
//! only when a variant changes a material). Results come back in variant order and each
//! depends only on its own parameter vector, so the numbers are bit-identical whatever the
//! number of jobs.
//!
//! No IO: the progress callback is how a caller draws a bar; `table` turns rows into CSV.

use std::fmt;
use std::sync::{Mutex, PoisonError};

use rayon::prelude::*;

use super::sample;
use super::scenario::{Scenario, parameters};
use super::spec::{GridAxis, SampleAxis, Target};
use crate::fatigue::{DamageModel, Material};
use crate::ir::{Backend, Lowered};
use crate::run::fatigue::{self as run_fatigue, FatigueEvalError};
use crate::run::{EventKind, simulate};
use crate::solve::Workspace;

/// The event kinds a row counts, in column order.
pub const EVENT_KINDS: [EventKind; 2] = [EventKind::Touchdown, EventKind::LiftOff];

/// The variants of a study.
#[derive(Debug, Clone, PartialEq)]
pub enum Plan {
    /// The cartesian product of the axes.
    Grid {
        /// The axes, the first varying slowest.
        axes: Vec<GridAxis>,
    },
    /// Random draws.
    MonteCarlo {
        /// The sampled parameters.
        axes: Vec<SampleAxis>,
        /// How many variants.
        samples: usize,
        /// The study's seed.
        seed: u64,
    },
}

/// A plan that cannot be run.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepError {
    /// No parameter varies.
    Empty,
    /// The grid has more variants than can be counted.
    TooLarge,
    /// A shard is not `I/N` with `1 ≤ I ≤ N`.
    Shard {
        /// As written.
        text: String,
    },
    /// The thread pool could not be made.
    Threads {
        /// Why.
        reason: String,
    },
}

impl fmt::Display for SweepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SweepError::Empty => {
                write!(f, "nothing varies: give `--vary NAME=LO..HI:N` or `--sample NAME=normal(MEAN, SD)`")
            }
            SweepError::TooLarge => write!(f, "the grid has more variants than can be counted"),
            SweepError::Shard { text } => write!(
                f,
                "`--shard {text}` must be I/N with 1 ≤ I ≤ N, whole numbers (I counts from 1, as a Slurm array --array=1-N does)"
            ),
            SweepError::Threads { reason } => write!(f, "cannot start the worker threads: {reason}"),
        }
    }
}

impl Plan {
    /// A grid plan.
    pub fn grid(axes: Vec<GridAxis>) -> Result<Plan, SweepError> {
        if axes.is_empty() {
            return Err(SweepError::Empty);
        }
        let plan = Plan::Grid { axes };
        plan.checked_len().ok_or(SweepError::TooLarge)?;
        Ok(plan)
    }

    /// A Monte Carlo plan.
    pub fn monte_carlo(axes: Vec<SampleAxis>, samples: usize, seed: u64) -> Result<Plan, SweepError> {
        if axes.is_empty() {
            return Err(SweepError::Empty);
        }
        Ok(Plan::MonteCarlo { axes, samples, seed })
    }

    fn checked_len(&self) -> Option<usize> {
        match self {
            Plan::Grid { axes } => axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len())),
            Plan::MonteCarlo { samples, .. } => Some(*samples),
        }
    }

    /// The number of variants.
    pub fn len(&self) -> usize {
        // `grid` checked the product fits.
        self.checked_len().unwrap_or(usize::MAX)
    }

    /// Whether there is no variant.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The varied parameters, in column order.
    pub fn targets(&self) -> Vec<&Target> {
        match self {
            Plan::Grid { axes } => axes.iter().map(|a| &a.target).collect(),
            Plan::MonteCarlo { axes, .. } => axes.iter().map(|a| &a.target).collect(),
        }
    }

    /// The values of variant `variant` (which must be below `len`), in column order.
    pub fn values(&self, variant: usize, out: &mut Vec<f64>) {
        match self {
            Plan::Grid { axes } => {
                out.clear();
                out.resize(axes.len(), 0.0);
                // Mixed radix, the last axis the fastest digit.
                let mut rest = variant;
                for (slot, axis) in out.iter_mut().zip(axes).rev() {
                    let n = axis.values.len();
                    *slot = axis.values[rest % n];
                    rest /= n;
                }
            }
            Plan::MonteCarlo { axes, seed, .. } => {
                let distributions: Vec<sample::Distribution> = axes.iter().map(|a| a.distribution).collect();
                sample::draw_variant(&distributions, *seed, variant, out);
            }
        }
    }
}

/// Which variants one machine of a split study runs: `number` of `count`, from 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `1 ..= count`.
    pub number: usize,
    /// How many shards.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const ALL: Shard = Shard { number: 1, count: 1 };

    /// Parses `I/N`.
    pub fn parse(text: &str) -> Result<Shard, SweepError> {
        let bad = || SweepError::Shard { text: text.to_string() };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (number, count): (usize, usize) =
            (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if number == 0 || number > count {
            return Err(bad());
        }
        Ok(Shard { number, count })
    }

    /// Whether this shard runs variant `variant`.
    pub fn contains(&self, variant: usize) -> bool {
        variant % self.count == self.number - 1
    }

    /// This shard's variants of a study of `total`, in order.
    pub fn variants(&self, total: usize) -> impl Iterator<Item = usize> + use<> {
        (self.number - 1..total).step_by(self.count)
    }
}

/// What a row holds besides the varied values, in column order.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// The visible outputs: (system output index, name, unit).
    pub outputs: Vec<(usize, String, String)>,
    /// The contacts (guard names); each has one count per [`EVENT_KINDS`].
    pub contacts: Vec<String>,
    /// The fatigue cases: `block.case`, and whether the block's damage is Miner's (a
    /// `pseudo_damage` block's has no life and no failure at 1).
    pub cases: Vec<(String, bool)>,
}

impl Columns {
    /// The columns of a scenario.
    pub fn of(lowered: &Lowered) -> Columns {
        let system = &lowered.system;
        Columns {
            outputs: system.visible_outputs().map(|(i, o)| (i, o.name.clone(), o.unit.clone())).collect(),
            contacts: system.guards.iter().map(|g| g.name.clone()).collect(),
            cases: lowered
                .fatigue
                .iter()
                .flat_map(|b| {
                    let miner = !matches!(b.method, crate::spec::Method::PseudoDamage { .. });
                    b.cases.iter().map(move |c| (format!("{}.{}", b.name, c.name), miner))
                })
                .collect(),
        }
    }
}

/// The measures of one run, in the order of [`Columns`].
#[derive(Debug, Clone, PartialEq)]
pub struct Measures {
    /// Per visible output: its largest sample and its RMS.
    pub outputs: Vec<(f64, f64)>,
    /// Per contact and event kind: the count.
    pub events: Vec<usize>,
    /// Per fatigue case: damage per duty cycle and life in duty cycles (none for a
    /// pseudo-damage).
    pub fatigue: Vec<(f64, Option<f64>)>,
}

/// One variant's row.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Its index in the plan.
    pub variant: usize,
    /// The varied values, SI.
    pub values: Vec<f64>,
    /// Its measures, or why it has none.
    pub outcome: Result<Measures, String>,
}

/// The damage models of a scenario's fatigue blocks, kept while the materials they were
/// made for stay the same to the bit (building them costs more than a history's damage,
/// about a fifth of a stowage-box variant's time). One per thread.
#[derive(Debug, Default)]
pub struct FatigueModels {
    materials: Option<Vec<Option<Material>>>,
    models: Vec<DamageModel>,
}

/// Whether two materials are the same to the bit (so the models made from them are).
fn same_material(a: &Material, b: &Material) -> bool {
    let bits = |m: &Material| {
        [m.modulus, m.sigma_f, m.b, m.eps_f, m.c, m.k_cyclic, m.n_cyclic, m.endurance].map(f64::to_bits)
    };
    bits(a) == bits(b)
}

impl FatigueModels {
    /// The models at `params`: the kept ones if their materials are the same, else new ones.
    pub fn models(&mut self, lowered: &Lowered, params: &[f64]) -> Result<&[DamageModel], FatigueEvalError> {
        let pool = &lowered.system.pool;
        let materials = lowered
            .fatigue
            .iter()
            .map(|block| {
                block.material.as_ref().map(|def| run_fatigue::material(pool, def, params)).transpose()
            })
            .collect::<Result<Vec<_>, _>>()?;
        let same = self.materials.as_ref().is_some_and(|kept| {
            kept.len() == materials.len()
                && kept.iter().zip(&materials).all(|(a, b)| match (a, b) {
                    (Some(a), Some(b)) => same_material(a, b),
                    (None, None) => true,
                    _ => false,
                })
        });
        if !same {
            self.models = run_fatigue::damage_models(lowered, params)?;
            self.materials = Some(materials);
        }
        Ok(&self.models)
    }
}

/// Runs one parameter vector and measures it.
pub fn measure<B: Backend>(
    scenario: &Scenario<'_>,
    columns: &Columns,
    backend: &B,
    params: &[f64],
    workspace: &mut Workspace,
    fatigue_models: &mut FatigueModels,
) -> Result<Measures, String> {
    let system = &scenario.lowered.system;
    let record = simulate(system, backend, scenario.motions, params, &scenario.options, workspace)
        .map_err(|e| e.message)?;
    // An output that is not finite somewhere is this variant's error: a row of numbers over
    // the finite samples only would read as a valid result.
    if let Some(n) = record.non_finite.first() {
        let (problem, _) = crate::run::explain_non_finite(system, &record, params, n);
        return Err(problem.message());
    }
    let outputs = columns
        .outputs
        .iter()
        .map(|(index, name, _)| {
            let column = record
                .columns
                .iter()
                .position(|c| c == index)
                .ok_or_else(|| format!("the output `{name}` was not recorded"))?;
            let s = record.summary(column);
            Ok((s.max, s.rms))
        })
        .collect::<Result<Vec<_>, String>>()?;
    let mut events = vec![0usize; columns.contacts.len() * EVENT_KINDS.len()];
    for e in &record.events {
        let kind = EVENT_KINDS.iter().position(|&k| k == e.kind).unwrap_or(0);
        if let Some(slot) = events.get_mut(e.guard * EVENT_KINDS.len() + kind) {
            *slot += 1;
        }
    }
    let models = fatigue_models.models(scenario.lowered, params).map_err(|e| e.message)?;
    let blocks =
        run_fatigue::evaluate_with_models(scenario.lowered, &record, models).map_err(|e| e.message)?;
    let fatigue =
        blocks.iter().flat_map(|b| b.cases.iter().map(|c| (c.damage, b.miner.then_some(c.life)))).collect();
    Ok(Measures { outputs, events, fatigue })
}

/// Runs `variants` of `plan` on `jobs` threads, calling `progress` after each; the rows
/// come back in the order of `variants`.
pub fn run<B: Backend + Sync>(
    scenario: &Scenario<'_>,
    backend: &B,
    plan: &Plan,
    variants: &[usize],
    jobs: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Row>, SweepError> {
    let columns = Columns::of(scenario.lowered);
    let system = &scenario.lowered.system;
    let indices: Vec<usize> = plan.targets().iter().map(|t| t.index).collect();
    let one = |state: &mut WorkerState<B>, variant: usize| {
        plan.values(variant, &mut state.values);
        state.set.clear();
        state.set.extend(indices.iter().copied().zip(state.values.iter().copied()));
        let outcome = parameters(system, &state.set).and_then(|params| {
            measure(
                scenario,
                &columns,
                &state.backend,
                &params,
                &mut state.workspace,
                &mut state.fatigue_models,
            )
        });
        progress();
        Row { variant, values: state.values.clone(), outcome }
    };
    if jobs <= 1 {
        // One job runs on the caller's thread: no pool to start.
        let mut state = WorkerState::new(backend);
        return Ok(variants.iter().map(|&variant| one(&mut state, variant)).collect());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| SweepError::Threads { reason: e.to_string() })?;
    // One state per worker thread, not per rayon job: `map_init` would make a new one for
    // every piece rayon splits the work into, and each would rebuild the damage models.
    // Each thread locks only its own slot, so the locks are never contended.
    let states: Vec<Mutex<WorkerState<B>>> =
        (0..pool.current_num_threads()).map(|_| Mutex::new(WorkerState::new(backend))).collect();
    let rows = pool.install(|| {
        variants
            .par_iter()
            .map(|&variant| {
                let slot = rayon::current_thread_index().unwrap_or(0).min(states.len() - 1);
                let mut state = states[slot].lock().unwrap_or_else(PoisonError::into_inner);
                one(&mut state, variant)
            })
            .collect()
    });
    Ok(rows)
}

/// What one worker thread keeps from variant to variant.
struct WorkerState<B> {
    backend: B,
    workspace: Workspace,
    fatigue_models: FatigueModels,
    values: Vec<f64>,
    set: Vec<(usize, f64)>,
}

impl<B: Backend> WorkerState<B> {
    fn new(backend: &B) -> WorkerState<B> {
        WorkerState {
            backend: backend.clone(),
            workspace: Workspace::new(),
            fatigue_models: FatigueModels::default(),
            values: Vec::new(),
            set: Vec::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::Dim;

    fn target(name: &str, index: usize) -> Target {
        Target { name: name.into(), index, dim: Dim::NONE, value: 0.0 }
    }

    #[test]
    fn grid_variants_run_the_last_axis_fastest() {
        let plan = Plan::grid(vec![
            GridAxis { target: target("a", 0), values: vec![1.0, 2.0] },
            GridAxis { target: target("b", 1), values: vec![10.0, 20.0, 30.0] },
        ])
        .unwrap();
        assert_eq!(plan.len(), 6);
        let mut v = Vec::new();
        let all: Vec<Vec<f64>> = (0..6)
            .map(|i| {
                plan.values(i, &mut v);
                v.clone()
            })
            .collect();
        assert_eq!(
            all,
            vec![
                vec![1.0, 10.0],
                vec![1.0, 20.0],
                vec![1.0, 30.0],
                vec![2.0, 10.0],
                vec![2.0, 20.0],
                vec![2.0, 30.0]
            ]
        );
    }

    #[test]
    fn shards_partition_the_variants() {
        for total in [0, 1, 5, 17, 100] {
            for count in 1..=6 {
                let mut seen: Vec<usize> = Vec::new();
                for number in 1..=count {
                    let shard = Shard { number, count };
                    let mine: Vec<usize> = shard.variants(total).collect();
                    assert!(mine.iter().all(|&v| shard.contains(v)));
                    seen.extend(mine);
                }
                seen.sort_unstable();
                assert_eq!(seen, (0..total).collect::<Vec<_>>(), "{total} in {count}");
            }
        }
    }

    #[test]
    fn shard_text() {
        assert_eq!(Shard::parse("2/5"), Ok(Shard { number: 2, count: 5 }));
        assert_eq!(Shard::parse(" 1 / 1 "), Ok(Shard::ALL));
        for bad in ["0/3", "4/3", "1", "a/b", "1/0", "-1/3", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn plans_refuse_nothing_and_overflow() {
        assert_eq!(Plan::grid(vec![]), Err(SweepError::Empty));
        assert_eq!(Plan::monte_carlo(vec![], 10, 1), Err(SweepError::Empty));
        let huge = || GridAxis { target: target("a", 0), values: vec![0.0; 1 << 17] };
        assert_eq!(Plan::grid(vec![huge(), huge(), huge(), huge()]), Err(SweepError::TooLarge));
    }
}
