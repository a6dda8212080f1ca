//! The Rust functions native code calls: the transcendental functions and the general power,
//! as `extern "C"` wrappers around [`eval1`]/[`pow`], the very definitions the interpreter
//! evaluates, so both backends agree to the bit (`exp`, `sin`, ... are the platform's libm,
//! whose results a reimplementation in cranelift could not reproduce exactly).
//!
//! Plain arithmetic (`+ - * /`, `sqrt`, `abs`, comparisons) is not here: those are single
//! IEEE-754 instructions in both backends and need no call.

use crate::expr::{Func1, eval1, pow};

/// A runtime function native code may call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Runtime {
    /// `exp(x)`
    Exp,
    /// `ln(x)`
    Ln,
    /// `sin(x)`
    Sin,
    /// `cos(x)`
    Cos,
    /// `tan(x)`
    Tan,
    /// `a ^ b` by [`pow`] (an exponent that is not a small-integer constant).
    Pow,
}

impl Runtime {
    /// Every runtime function, in the order of [`Runtime::index`].
    pub(super) const ALL: [Runtime; 6] =
        [Runtime::Exp, Runtime::Ln, Runtime::Sin, Runtime::Cos, Runtime::Tan, Runtime::Pow];

    /// The position in [`Runtime::ALL`].
    pub(super) fn index(self) -> usize {
        self as usize
    }

    /// The symbol name native code imports it by.
    pub(super) fn symbol(self) -> &'static str {
        match self {
            Runtime::Exp => "stow_exp",
            Runtime::Ln => "stow_ln",
            Runtime::Sin => "stow_sin",
            Runtime::Cos => "stow_cos",
            Runtime::Tan => "stow_tan",
            Runtime::Pow => "stow_pow",
        }
    }

    /// How many `f64` arguments it takes (it returns one `f64`).
    pub(super) fn arity(self) -> usize {
        match self {
            Runtime::Pow => 2,
            _ => 1,
        }
    }

    /// The address of the function, for the JIT's symbol table.
    pub(super) fn address(self) -> *const u8 {
        match self {
            Runtime::Exp => stow_exp as extern "C" fn(f64) -> f64 as *const u8,
            Runtime::Ln => stow_ln as extern "C" fn(f64) -> f64 as *const u8,
            Runtime::Sin => stow_sin as extern "C" fn(f64) -> f64 as *const u8,
            Runtime::Cos => stow_cos as extern "C" fn(f64) -> f64 as *const u8,
            Runtime::Tan => stow_tan as extern "C" fn(f64) -> f64 as *const u8,
            Runtime::Pow => stow_pow as extern "C" fn(f64, f64) -> f64 as *const u8,
        }
    }
}

extern "C" fn stow_exp(x: f64) -> f64 {
    eval1(Func1::Exp, x)
}

extern "C" fn stow_ln(x: f64) -> f64 {
    eval1(Func1::Ln, x)
}

extern "C" fn stow_sin(x: f64) -> f64 {
    eval1(Func1::Sin, x)
}

extern "C" fn stow_cos(x: f64) -> f64 {
    eval1(Func1::Cos, x)
}

extern "C" fn stow_tan(x: f64) -> f64 {
    eval1(Func1::Tan, x)
}

extern "C" fn stow_pow(a: f64, b: f64) -> f64 {
    pow(a, b)
}
