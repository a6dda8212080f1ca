//! The hybrid system: states, parameters, inputs, modes, guards, resets and outputs over one
//! expression DAG, lowered from a checked scenario; and its interpreter.

pub mod expr;
