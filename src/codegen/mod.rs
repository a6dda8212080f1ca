//! Native code for a hybrid system: the IR lowered to cranelift, compiled in memory, and run
//! as the [`Jit`] backend (the same [`Backend`](crate::ir::Backend) as the interpreter, and
//! the same numbers, to the bit).
//!
//! The phases, one file each: `module` decides the functions of a system and their
//! signatures, `translate` turns expressions into cranelift instructions, `jit` declares,
//! defines and finalizes them and calls the result, `clif` prints the IR instead
//! (`stow emit --clif`). `symbols` holds the Rust functions native code calls, so
//! transcendental functions are the interpreter's own.
//!
//! This is the only module of the crate with `unsafe` code: turning addresses of generated
//! code into function pointers, calling them, and freeing their memory. Every block says
//! why it is sound. It does not integrate, sample inputs or know any syntax.

mod clif;
mod error;
mod jit;
mod module;
mod symbols;
mod translate;

pub use clif::clif_text;
pub use error::JitError;
pub use jit::Jit;

#[cfg(test)]
mod tests;
