//! The cranelift module of one system: which native functions a system has, their
//! signatures, the imported runtime functions, and how each function's body is built.
//!
//! A system has, in this order: `rhs` (every `dy/dt`), `guards` (every guard function), one
//! `reset_<g>_<a>` per arm of each guard, `outputs`, `switches`, the rate functions and
//! `jacobian` (the values of the Jacobian's entries). They share one signature,
//!
//! ```text
//! extern "C" fn(t: f64, y: *mut f64, u: *const f64, p: *const f64, mode: u64, rest: *const u64, out: *mut f64)
//! ```
//!
//! (`mode` the mode's first word, bits 0 to 63, in a register; `rest` its words after the
//! first, bit `k ≥ 64` in `rest[k / 64 − 1]`). The evaluating ones write their
//! values to `out` in the system's order and only read `y`; a reset evaluates its jumps on the
//! state before the event, writes them into `y`, and then evaluates its mode bits on the new
//! `y` (as the interpreter does), writing them to `out`. This file builds and links; it does
//! not call the code (`codegen::jit` does).

use cranelift_codegen::Context;
use cranelift_codegen::ir::{AbiParam, InstBuilder, Signature, UserFuncName, types};
use cranelift_codegen::settings::{self, Configurable};
use cranelift_frontend::{FunctionBuilder, FunctionBuilderContext};
use cranelift_jit::{JITBuilder, JITModule};
use cranelift_module::{FuncId, Linkage, Module, default_libcall_names};

use super::error::JitError;
use super::symbols::Runtime;
use super::translate::{Arguments, Extent, FunctionTranslator, Memo, RuntimeImports};
use crate::expr::ExprId;
use crate::ir::system::System;

/// What one native function of a system computes.
#[derive(Debug, Clone)]
pub(super) enum Body {
    /// Evaluates the expressions and writes them to `out`, in order.
    Values(Vec<ExprId>),
    /// Evaluates the jumps `(state, value)`, writes them into `y`, then evaluates the mode
    /// bits on the new `y` and writes them to `out`, in order.
    Reset {
        /// The state jumps.
        jumps: Vec<(u32, ExprId)>,
        /// The mode bits' values.
        modes: Vec<ExprId>,
    },
}

/// One native function of a system.
#[derive(Debug, Clone)]
pub(super) struct FunctionPlan {
    /// Its symbol name in the module: `rhs`, `guards`, `reset_0_1`, `outputs`.
    pub(super) name: String,
    /// What it computes.
    pub(super) body: Body,
    /// Whether it reads the inputs' slopes after the inputs (`u` twice as long): the rate
    /// functions do.
    pub(super) reads_slopes: bool,
}

impl FunctionPlan {
    fn values(name: &str, roots: Vec<ExprId>, reads_slopes: bool) -> FunctionPlan {
        FunctionPlan { name: name.into(), body: Body::Values(roots), reads_slopes }
    }
}

/// The functions of a system, in the order the module declares them: `rhs`, `guards`, one
/// reset per arm of each guard (guard by guard), `outputs`, `switches`, the rate functions
/// (`output_rates`, `guard_rates`, `switch_rates`), then `jacobian`.
pub(super) fn plan(system: &System) -> Vec<FunctionPlan> {
    let mut plans = Vec::with_capacity(system.guards.len() + 3);
    plans.push(FunctionPlan::values("rhs", system.rhs.clone(), false));
    let functions = system.guards.iter().map(|g| g.function).collect();
    plans.push(FunctionPlan::values("guards", functions, false));
    for (k, g) in system.guards.iter().enumerate() {
        for (a, arm) in g.arms.iter().enumerate() {
            let modes = arm.reset.modes.iter().map(|&(_, e)| e).collect();
            plans.push(FunctionPlan {
                name: format!("reset_{k}_{a}"),
                body: Body::Reset { jumps: arm.reset.jumps.clone(), modes },
                reads_slopes: false,
            });
        }
    }
    let outputs = system.outputs.iter().map(|o| o.expr).collect();
    plans.push(FunctionPlan::values("outputs", outputs, false));
    let switches = system.switches.iter().map(|s| s.function).collect();
    plans.push(FunctionPlan::values("switches", switches, false));
    plans.push(FunctionPlan::values("output_rates", system.output_rates.clone(), true));
    plans.push(FunctionPlan::values("guard_rates", system.guard_rates.clone(), true));
    plans.push(FunctionPlan::values("switch_rates", system.switch_rates.clone(), true));
    // Appended after the others, so their listings and ids stay as they were.
    let jacobian = system.jacobian.iter().map(|e| e.value).collect();
    plans.push(FunctionPlan::values("jacobian", jacobian, false));
    plans
}

/// A JIT module being filled with the functions of one system.
pub(super) struct SystemModule<'s> {
    system: &'s System,
    module: JITModule,
    context: Context,
    builder_context: FunctionBuilderContext,
    memo: Memo,
    stack: Vec<(ExprId, bool)>,
    runtime: [FuncId; Runtime::ALL.len()],
    /// How far into `y`, `u` and `p` the functions built so far read or write.
    extent: Extent,
}

impl<'s> SystemModule<'s> {
    /// An empty module for the host processor, with the runtime functions declared.
    pub(super) fn new(system: &'s System) -> Result<SystemModule<'s>, JitError> {
        let mut flags = settings::builder();
        let mut set = |name: &'static str, value: &str| {
            flags.set(name, value).map_err(|e| JitError::Setting { name, message: e.to_string() })
        };
        // Code runs many times per compilation: optimise it.
        set("opt_level", "speed")?;
        // The checks of cranelift's own output are for developing this module; a release
        // build saves their time on every compilation.
        set("enable_verifier", if cfg!(debug_assertions) { "true" } else { "false" })?;
        // What cranelift-jit needs: absolute addresses, calls that reach anywhere.
        set("use_colocated_libcalls", "false")?;
        set("is_pic", "false")?;
        let isa_builder =
            cranelift_native::builder().map_err(|reason| JitError::UnsupportedHost { reason })?;
        let isa = isa_builder
            .finish(settings::Flags::new(flags))
            .map_err(|e| JitError::Isa { message: e.to_string() })?;
        let mut builder = JITBuilder::with_isa(isa, default_libcall_names());
        builder.symbols(Runtime::ALL.iter().map(|r| (r.symbol(), r.address())));
        let mut module = JITModule::new(builder);

        let mut runtime = [FuncId::from_u32(0); Runtime::ALL.len()];
        for (slot, r) in runtime.iter_mut().zip(Runtime::ALL) {
            let mut signature = module.make_signature();
            signature.params.extend((0..r.arity()).map(|_| AbiParam::new(types::F64)));
            signature.returns.push(AbiParam::new(types::F64));
            *slot = module
                .declare_function(r.symbol(), Linkage::Import, &signature)
                .map_err(|e| module_error(r.symbol(), e))?;
        }
        let context = module.make_context();
        Ok(SystemModule {
            system,
            module,
            context,
            builder_context: FunctionBuilderContext::new(),
            memo: Memo::new(system.pool.len()),
            stack: Vec::new(),
            runtime,
            extent: Extent::default(),
        })
    }

    /// The imported runtime functions as the IR names them: `(u0:0, stow_exp)`, ...
    pub(super) fn runtime_names(&self) -> Vec<(String, &'static str)> {
        self.runtime
            .iter()
            .zip(Runtime::ALL)
            .map(|(id, r)| (format!("u0:{}", id.as_u32()), r.symbol()))
            .collect()
    }

    /// Declares a function of the system (its body comes later, with [`Self::define`]).
    pub(super) fn declare(&mut self, plan: &FunctionPlan) -> Result<FuncId, JitError> {
        let signature = self.signature();
        self.module
            .declare_function(&plan.name, Linkage::Local, &signature)
            .map_err(|e| module_error(&plan.name, e))
    }

    /// Builds the body of a declared function into the module's context (not yet compiled).
    pub(super) fn build(&mut self, plan: &FunctionPlan, id: FuncId) -> Extent {
        let target = self.module.target_config();
        self.context.func.signature = self.signature();
        self.context.func.name = UserFuncName::user(0, id.as_u32());
        let mut builder = FunctionBuilder::new(&mut self.context.func, &mut self.builder_context);
        let block = builder.create_block();
        builder.append_block_params_for_function_params(block);
        builder.switch_to_block(block);
        builder.seal_block(block);
        // `signature` gives every function these seven parameters.
        let params = builder.block_params(block).to_vec();
        let args = Arguments {
            t: params[0],
            y: params[1],
            u: params[2],
            p: params[3],
            mode: params[4],
            rest: params[5],
        };
        self.memo.clear();
        let runtime =
            RuntimeImports { module: &mut self.module, ids: &self.runtime, refs: [None; Runtime::ALL.len()] };
        let writes_states = matches!(plan.body, Body::Reset { .. });
        let mut tr = FunctionTranslator::new(
            builder,
            &self.system.pool,
            args,
            &mut self.memo,
            &mut self.stack,
            runtime,
            writes_states,
        );
        let out = params[6];
        match &plan.body {
            Body::Values(roots) => {
                for (i, &root) in roots.iter().enumerate() {
                    // Stored as soon as computed, so long functions keep few values live.
                    let v = tr.translate(root);
                    tr.store(v, out, i);
                }
            }
            Body::Reset { jumps, modes } => {
                // Every new value is computed from the state before the event, then all are
                // written, in order (a later assignment to the same state wins).
                let values: Vec<_> = jumps.iter().map(|&(_, e)| tr.translate(e)).collect();
                for (&(state, _), &v) in jumps.iter().zip(&values) {
                    tr.store(v, args.y, state as usize);
                }
                // The mode bits read the new `y`: nothing computed before is reused.
                tr.forget_values();
                for (i, &root) in modes.iter().enumerate() {
                    let v = tr.translate(root);
                    tr.store(v, out, i);
                }
            }
        }
        tr.builder.ins().return_(&[]);
        let mut extent = tr.extent();
        if let Body::Reset { jumps, .. } = &plan.body {
            let written = jumps.iter().map(|&(s, _)| s as usize + 1).max().unwrap_or(0);
            extent.states = extent.states.max(written);
        }
        tr.builder.finalize(target);
        self.extent = self.extent.max(extent);
        extent
    }

    /// The body built by [`Self::build`], as cranelift IR text under its symbol name
    /// (`function %rhs(...)`, where the module knows it as `u0:<id>`); clears it.
    pub(super) fn take_text(&mut self, name: &str) -> String {
        self.context.func.name = UserFuncName::testcase(name);
        let text = self.context.func.display().to_string();
        self.module.clear_context(&mut self.context);
        text
    }

    /// Compiles the body built by [`Self::build`] into the module; clears it.
    pub(super) fn define(&mut self, plan: &FunctionPlan, id: FuncId) -> Result<(), JitError> {
        let result =
            self.module.define_function(id, &mut self.context).map_err(|e| module_error(&plan.name, e));
        self.module.clear_context(&mut self.context);
        result
    }

    /// Links every defined function and makes the code executable: the module and how far
    /// into `y`, `u` and `p` its functions reach.
    pub(super) fn finalize(mut self) -> Result<(JITModule, Extent), JitError> {
        match self.module.finalize_definitions() {
            Ok(()) => Ok((self.module, self.extent)),
            Err(e) => Err(self.abandon(module_error("(linking)", e))),
        }
    }

    /// Frees the module, from which no function pointer was taken, and passes on `error`.
    pub(super) fn abandon(self, error: JitError) -> JitError {
        // SAFETY: nothing was taken from the module that could call into or read its memory
        // (function pointers are only taken after `finalize` succeeds, and it consumes `self`).
        unsafe { self.module.free_memory() };
        error
    }

    /// Frees the module after its text was taken (nothing was compiled to be called).
    pub(super) fn discard(self) {
        // SAFETY: as for `abandon`: no pointer into the module exists.
        unsafe { self.module.free_memory() };
    }

    fn signature(&self) -> Signature {
        let pointer = self.module.target_config().pointer_type();
        let mut signature = self.module.make_signature();
        signature.params.push(AbiParam::new(types::F64));
        signature.params.extend([pointer, pointer, pointer].map(AbiParam::new));
        signature.params.push(AbiParam::new(types::I64));
        signature.params.extend([pointer, pointer].map(AbiParam::new));
        signature
    }
}

fn module_error(function: &str, e: cranelift_module::ModuleError) -> JitError {
    JitError::Module { function: function.to_string(), source: Box::new(e) }
}
