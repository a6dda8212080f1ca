//! The JIT backend: a system compiled to native code once, run with many parameter vectors.
//!
//! [`Jit::compile`] reads as cranelift's steps: declare every function of the system, define
//! (translate and compile) each, finalize (link and make executable). The code is shared by
//! every clone through an [`Arc`] and freed when the last clone is dropped. Each call checks
//! the slices it is given against what the code reads and writes, so no call can reach
//! memory outside them. This file does not translate expressions (`codegen::translate`) or
//! decide the functions' shape (`codegen::module`).

use std::sync::{Arc, Mutex, PoisonError};

use cranelift_jit::JITModule;

use super::error::JitError;
use super::module::{SystemModule, plan};
use crate::ir::backend::Backend;
use crate::ir::system::System;
use crate::solve::Mode;

/// Every function of a system: `(t, y, u, p, the mode's first word, its other words, out)`;
/// only a reset writes `y`.
type NativeFn = unsafe extern "C" fn(f64, *mut f64, *const f64, *const f64, u64, *const u64, *mut f64);

/// The native code of one system, with what its functions need of their arguments.
struct NativeCode {
    /// Owns the executable memory. Only [`Drop`] touches it; the mutex is there because the
    /// module is `Send` but not `Sync`, and a shared [`Arc`] needs its contents `Sync`.
    module: Mutex<Option<JITModule>>,
    rhs: NativeFn,
    guards: NativeFn,
    /// Per guard, per arm: the reset and the mode bits it writes, in order.
    resets: Vec<Vec<(NativeFn, Vec<u32>)>>,
    outputs: NativeFn,
    switches: NativeFn,
    output_rates: NativeFn,
    guard_rates: NativeFn,
    switch_rates: NativeFn,
    jacobian: NativeFn,
    /// The least length of `u` for the rate functions: the inputs and their slopes.
    rates_u_len: usize,
    /// The system's number of states (and of derivatives `rhs` writes).
    n_states: usize,
    /// The least lengths of `y`, `u` and `p` every function can be called with: what the code
    /// reads or writes, and at least the system's numbers of states, inputs and parameters.
    y_len: usize,
    u_len: usize,
    p_len: usize,
    /// The least number of words of a mode.
    mode_words: usize,
    n_guards: usize,
    n_outputs: usize,
    n_switches: usize,
    n_jacobian: usize,
}

impl Drop for NativeCode {
    fn drop(&mut self) {
        let module = self.module.get_mut().unwrap_or_else(PoisonError::into_inner).take();
        if let Some(module) = module {
            // SAFETY: the function pointers into this module live only in this struct, which
            // is being dropped: the last `Jit` sharing it is gone, so no call is running and
            // none can start.
            unsafe { module.free_memory() };
        }
    }
}

/// The native backend: a system's functions compiled by cranelift.
///
/// Cloning is cheap (the code is shared); each clone may run on its own thread.
#[derive(Clone)]
pub struct Jit {
    code: Arc<NativeCode>,
    /// A reset's mode-bit values (each clone its own).
    scratch: Vec<f64>,
}

impl std::fmt::Debug for Jit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Jit")
            .field("n_states", &self.code.n_states)
            .field("u_len", &self.code.u_len)
            .field("p_len", &self.code.p_len)
            .field("n_guards", &self.code.n_guards)
            .field("n_outputs", &self.code.n_outputs)
            .finish_non_exhaustive()
    }
}

impl Jit {
    /// Compiles the system's right-hand side, guards, resets and outputs to native code.
    pub fn compile(system: &System) -> Result<Jit, JitError> {
        let plans = plan(system);
        let mut module = SystemModule::new(system)?;

        // Declare.
        let mut ids = Vec::with_capacity(plans.len());
        for p in &plans {
            match module.declare(p) {
                Ok(id) => ids.push(id),
                Err(e) => return Err(module.abandon(e)),
            }
        }
        // Define.
        let mut extents = Vec::with_capacity(plans.len());
        for (p, &id) in plans.iter().zip(&ids) {
            extents.push(module.build(p, id));
            if let Err(e) = module.define(p, id) {
                return Err(module.abandon(e));
            }
        }
        // Finalize.
        let (module, _) = module.finalize()?;
        // The functions other than the rate functions read `u` up to the inputs; those read
        // the inputs' slopes too.
        let extent_of = |slopes: bool, start: super::translate::Extent| {
            plans
                .iter()
                .zip(&extents)
                .filter(|(p, _)| p.reads_slopes == slopes)
                .fold(start, |a, (_, &b)| a.max(b))
        };
        let extent = extent_of(false, Default::default());
        let rates_extent = extent_of(true, extent);

        let function = |index: usize| -> NativeFn {
            let address = module.get_finalized_function(ids[index]);
            // SAFETY: `SystemModule::signature` declares every function of the plan with
            // exactly `NativeFn`'s parameters in the host's default calling convention, which
            // is the C ABI.
            unsafe { std::mem::transmute::<*const u8, NativeFn>(address) }
        };
        let n_guards = system.guards.len();
        let (rhs, guards) = (function(0), function(1));
        // The resets follow `guards`, guard by guard and arm by arm, as `plan` puts them.
        let mut next = 2;
        let resets = system
            .guards
            .iter()
            .map(|g| {
                g.arms
                    .iter()
                    .map(|arm| {
                        next += 1;
                        (function(next - 1), arm.reset.modes.iter().map(|&(bit, _)| bit).collect())
                    })
                    .collect()
            })
            .collect();
        let (outputs, switches) = (function(next), function(next + 1));
        let (output_rates, guard_rates, switch_rates) =
            (function(next + 2), function(next + 3), function(next + 4));
        let jacobian = function(next + 5);
        let code = NativeCode {
            module: Mutex::new(Some(module)),
            rhs,
            guards,
            resets,
            outputs,
            switches,
            output_rates,
            guard_rates,
            switch_rates,
            jacobian,
            rates_u_len: rates_extent.inputs.max(2 * system.inputs.len()),
            n_states: system.rhs.len(),
            y_len: extent.states.max(system.n_states()),
            u_len: extent.inputs.max(system.inputs.len()),
            p_len: extent.params.max(system.params.len()),
            mode_words: rates_extent.mode_words,
            n_guards,
            n_outputs: system.outputs.len(),
            n_switches: system.switches.len(),
            n_jacobian: system.jacobian.len(),
        };
        Ok(Jit { code: Arc::new(code), scratch: Vec::new() })
    }

    /// The number of guards.
    pub fn n_guards(&self) -> usize {
        self.code.n_guards
    }

    /// The number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.code.n_outputs
    }

    /// Checks the argument slices every function reads (the check inlined, its panic not).
    #[inline(always)]
    fn check(&self, y: usize, u: &[f64], p: &[f64], mode: &Mode) {
        let c = &self.code;
        // The first mode word is always there (an argument by value); only a system of more
        // than 64 mode bits reads words after it.
        let words_ok = c.mode_words <= 1 || 1 + mode.rest_words().len() >= c.mode_words;
        if !(words_ok && y >= c.y_len && u.len() >= c.u_len && p.len() >= c.p_len) {
            self.refuse(y, u.len(), p.len(), 1 + mode.rest_words().len());
        }
    }

    /// The mode's words after the first, for the code to read: only a system of more than
    /// 64 mode bits reads them (the pointer of an empty slice otherwise, never read).
    #[inline(always)]
    fn rest_words(&self, mode: &Mode) -> *const u64 {
        if self.code.mode_words > 1 {
            mode.rest_words().as_ptr()
        } else {
            std::ptr::NonNull::dangling().as_ptr()
        }
    }

    /// The panic of [`Self::check`]: which argument is too short.
    #[cold]
    #[inline(never)]
    fn refuse(&self, y: usize, u: usize, p: usize, words: usize) -> ! {
        let c = &self.code;
        assert!(y >= c.y_len, "the JIT needs {} states, got {y}", c.y_len);
        assert!(u >= c.u_len, "the JIT needs {} inputs, got {u}", c.u_len);
        assert!(p >= c.p_len, "the JIT needs {} parameters, got {p}", c.p_len);
        panic!("the JIT needs {} mode words, got {words}", c.mode_words)
    }

    /// Calls `f`, one of the functions that write `n` values and read `u` to `u_len` (the
    /// inputs, or for a rate function the inputs and their slopes), after checking every slice.
    fn call(
        &self,
        f: NativeFn,
        (n, what): (usize, &str),
        u_len: usize,
        args: (f64, &[f64], &[f64], &[f64], &Mode),
        out: &mut [f64],
    ) {
        let (t, y, u, p, mode) = args;
        self.check(y.len(), u, p, mode);
        assert!(u.len() >= u_len, "the JIT needs {u_len} inputs (and slopes), got {}", u.len());
        assert!(out.len() >= n, "the JIT writes {n} {what}");
        // SAFETY: every function reads no more than `y[..y_len]`, `u[..u_len]`, `p[..p_len]`
        // and the mode's first `mode_words` words (the extents `SystemModule` recorded; a rate
        // function's `u` extent is `rates_u_len`) and writes `out[..n]`, all checked above;
        // `out` is a distinct `&mut` slice, so it overlaps none of the inputs. A function that
        // is not a reset never writes through its `y` pointer, so casting a shared slice's
        // pointer to `*mut` is sound.
        unsafe {
            f(
                t,
                y.as_ptr().cast_mut(),
                u.as_ptr(),
                p.as_ptr(),
                mode.first_word(),
                self.rest_words(mode),
                out.as_mut_ptr(),
            )
        }
    }
}

/// The slices must be at least as long as the system needs: `y` its states, `u` its input
/// channels, `p` its parameters, and the output slice the number of values written (states,
/// guards or outputs). A shorter slice panics, as indexing it would in the interpreter.
impl Backend for Jit {
    fn rhs(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, dydt: &mut [f64]) {
        let c = &self.code;
        self.call(c.rhs, (c.n_states, "derivatives"), c.u_len, (t, y, u, p, mode), dydt);
    }

    fn guards(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, g: &mut [f64]) {
        let c = &self.code;
        self.call(c.guards, (c.n_guards, "guards"), c.u_len, (t, y, u, p, mode), g);
    }

    fn reset(
        &mut self,
        guard: usize,
        arm: usize,
        t: f64,
        y: &mut [f64],
        u: &[f64],
        p: &[f64],
        mode: &Mode,
    ) -> Mode {
        self.check(y.len(), u, p, mode);
        let (reset, bits) = &self.code.resets[guard][arm];
        let rest = self.rest_words(mode);
        self.scratch.resize(bits.len(), 0.0);
        let out = &mut self.scratch[..];
        // SAFETY: a reset reads and writes no more than `y[..y_len]` (the extent covers every
        // state it jumps), reads `u[..u_len]`, `p[..p_len]` and the mode's first `mode_words` words,
        // all checked above, and writes `out[..bits.len()]`, which `out` holds; `y` and `out`
        // are `&mut` slices, so they overlap nothing else.
        unsafe {
            reset(t, y.as_mut_ptr(), u.as_ptr(), p.as_ptr(), mode.first_word(), rest, out.as_mut_ptr())
        };
        crate::ir::backend::mode_after(mode, bits, out)
    }

    fn outputs(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        let c = &self.code;
        self.call(c.outputs, (c.n_outputs, "outputs"), c.u_len, (t, y, u, p, mode), out);
    }

    fn output_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        let c = &self.code;
        self.call(c.output_rates, (c.n_outputs, "output rates"), c.rates_u_len, (t, y, u, p, mode), out);
    }

    fn guard_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        let c = &self.code;
        self.call(c.guard_rates, (c.n_guards, "guard rates"), c.rates_u_len, (t, y, u, p, mode), out);
    }

    fn switches(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        let c = &self.code;
        self.call(c.switches, (c.n_switches, "switching functions"), c.u_len, (t, y, u, p, mode), out);
    }

    fn switch_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        let c = &self.code;
        self.call(c.switch_rates, (c.n_switches, "switching rates"), c.rates_u_len, (t, y, u, p, mode), out);
    }

    fn jacobian(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        let c = &self.code;
        self.call(c.jacobian, (c.n_jacobian, "Jacobian entries"), c.u_len, (t, y, u, p, mode), out);
    }

    fn n_states(&self) -> usize {
        self.code.n_states
    }
}
