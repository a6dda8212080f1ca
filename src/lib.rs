//! `stow`: a model compiler for the durability of off-road vehicle stowage.
//!
//! A `.stow` scenario (cargo particles, springs, dampers, contacts with a shelf, the mount pose
//! on a moving hull, fatigue blocks) goes through the phases below, each its own module:
//!
//! `syntax` (text to AST) → `sema` (names, imports, units: a checked scenario) → `ir` (the
//! hybrid system: states, modes, guards with their resets, outputs; lowered element kind by
//! element kind; and its interpreter) → `codegen` (native code with cranelift) / `run` (one
//! run: the hull inputs from `motion`, the event-locating integrator of `solve`, the record
//! of the loads) → `fatigue` (rainflow, strain-life, damage) → `study` (sweeps and fits) →
//! `cli`. Below them all: `expr` (the expression DAG), `diag` (diagnostics and their
//! wording), `data` (CSV and RPC III). `plot` draws figures (values in, SVG or PNG bytes
//! out) and `report` writes them into an HTML page. Files are read by `fs` (the
//! [`FsLoader`]) and written only by `cli`.
//!
//! # Using the library
//!
//! ```no_run
//! use std::path::Path;
//! use stow::{BackendKind, FsLoader, Preparation, RunOptions, SourceMap};
//!
//! let mut loader = FsLoader::new(None);
//! let mut sources = SourceMap::new();
//! let (preparation, diagnostics) = stow::prepare(Path::new("models/stowage_box.stow"), &mut loader, &mut sources, &[]);
//! let Preparation::Ready(prepared) = preparation else { panic!("{diagnostics:?}") };
//! let params = prepared.lowered.system.default_params();
//! let (record, _) = stow::run(&prepared, BackendKind::Jit, &params, &RunOptions::default()).expect("a run");
//! let damage = stow::fatigue(&prepared, &record, &params).expect("fatigue");
//! println!("{} events, damage {:?}", record.events.len(), damage.first().map(|b| b.cases.len()));
//! ```
//!
//! # Stability
//!
//! The items re-exported here, at the crate root, are the library's interface: a release
//! that changes one of them in a way that breaks a caller is a new major version (before 1.0,
//! a new minor version). The modules are public too, for the integration tests, the
//! benchmarks and tools that need the phases one by one; they carry no such promise and may
//! change in any release.

pub use diag::{Diagnostic, Problem, Severity, SourceMap, Span};
pub use fs::FsLoader;
pub use ir::Lowered;
pub use pipeline::{BackendKind, Preparation, Prepared, compile, fatigue, prepare, run};
pub use run::fatigue::{BlockResult, CaseResult};
pub use run::{RunOptions, RunRecord};
pub use sema::{Loader, MemoryLoader, Override, Purpose};

#[cfg(feature = "cli")]
pub mod cli;
pub mod codegen;
pub mod data;
pub mod diag;
pub mod expr;
pub mod fatigue;
pub mod fs;
pub mod ir;
pub mod motion;
pub mod pipeline;
#[cfg(feature = "plot")]
pub mod plot;
#[cfg(feature = "plot")]
pub mod report;
pub mod run;
pub mod sema;
pub mod solve;
pub mod spec;
pub mod study;
pub mod syntax;
pub mod units;
