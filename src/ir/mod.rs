//! The hybrid system: states, parameters, inputs, modes, guards, resets and outputs over one
//! expression DAG, lowered from a checked scenario; its interpreter; its start conditions.
//!
//! Nothing here knows the syntax of the language or how the system is integrated.

pub mod backend;
pub mod derivative;
pub mod display;
pub mod interp;
pub mod jacobian;
pub mod lower;
pub mod paths;
pub mod start;
pub mod switches;
pub mod system;

pub use backend::Backend;
pub use interp::Interpreter;
pub use lower::{Lowered, lower};
pub use system::System;

#[cfg(test)]
mod modal_tests;
#[cfg(test)]
mod space_tests;
#[cfg(test)]
mod tests;
