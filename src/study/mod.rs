//! Studies of a compiled scenario: parameter identification against a reference signal
//! (`fit`) and design sweeps over grids or random samples (`sweep`), with the reliability
//! they imply.
//!
//! The pieces, one file each: `spec` parses the command line's parameter specifications
//! against a system; `scenario` turns parameter values into a checked vector and a run into
//! a signal; `signal` measures signals (interpolation, peak, first frequency) and compares
//! them; `reference` reads a reference column from CSV text; `fit` drives Nelder–Mead;
//! `sample` draws reproducible random values; `sweep` plans and runs variants in parallel;
//! `table` writes and merges the sweep's CSV; `reliability` gives the Wilson interval of a
//! failure probability.
//!
//! Nothing here reads or writes files or the terminal: text and values in, values out. The
//! scenario is compiled once by the caller; every evaluation only changes the parameter
//! vector.

pub mod fingerprint;
pub mod fit;
pub mod reference;
pub mod reliability;
pub mod sample;
pub mod scenario;
pub mod signal;
pub mod spec;
pub mod sweep;
pub mod table;
