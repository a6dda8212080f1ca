//! Syntax: source text to an abstract syntax tree with spans.
//!
//! [`parse_file`] never fails: it returns the items that parsed and reports the rest as
//! diagnostics. Nothing here resolves names or checks units; that is `sema`'s job.

pub mod ast;
mod parser;

#[cfg(test)]
pub(crate) use parser::ELEMENT_KEYWORDS;
pub use parser::{MAX_DEPTH, MAX_FILE_BYTES, UNIT_NAMES, parse_file, parse_value};
