//! One function of a system as cranelift instructions: a [`FunctionTranslator`] walks the
//! expression DAG from each root and emits one instruction (or a short sequence) per node.
//!
//! Each [`ExprId`] is translated once per function, so the sharing the pool's hash-consing
//! found carries over to the native code. The walk is iterative (an explicit stack), so the
//! deepest expression a model can build does not overflow the native stack. Every value lives
//! in the function's single block: there is no control flow, `Select` is a `select`
//! instruction over two computed operands, as the interpreter computes both too.
//!
//! The semantics are the interpreter's, to the bit ([`eval1`](crate::expr::eval1),
//! [`eval2`](crate::expr::eval2)): IEEE-754 arithmetic is one instruction in both; `min`
//! and `max` are a compare and select reproducing Rust's `f64::min`/`f64::max` exactly (see
//! [`FunctionTranslator::min_max`]); the transcendental functions and the general power are
//! calls of the interpreter's own functions (`codegen::symbols`). This file does not decide
//! which functions a system has or how they are linked (`codegen::module` does).

use cranelift_codegen::ir::condcodes::FloatCC;
use cranelift_codegen::ir::{FuncRef, InstBuilder, MemFlagsData, Value, types};
use cranelift_frontend::FunctionBuilder;
use cranelift_jit::JITModule;
use cranelift_module::{FuncId, Module};

use super::symbols::Runtime;
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node};

/// The arguments every function of a system receives, as cranelift values.
#[derive(Debug, Clone, Copy)]
pub(super) struct Arguments {
    /// `t: f64`
    pub(super) t: Value,
    /// `y: *const f64` (`*mut f64` in a touchdown)
    pub(super) y: Value,
    /// `u: *const f64`
    pub(super) u: Value,
    /// `p: *const f64`
    pub(super) p: Value,
    /// `mode: u64`, the mode's first word
    pub(super) mode: Value,
    /// `rest: *const u64`, the mode's words after the first
    pub(super) rest: Value,
}

/// The cranelift value of each expression already translated in the current function.
#[derive(Debug, Default)]
pub(super) struct Memo {
    values: Vec<Option<Value>>,
    touched: Vec<ExprId>,
}

impl Memo {
    /// A memo for the expressions of a pool of `len` nodes.
    pub(super) fn new(len: usize) -> Memo {
        Memo { values: vec![None; len], touched: Vec::new() }
    }

    /// Forgets every value (they belong to one function, or to one state of `y`).
    pub(super) fn clear(&mut self) {
        for e in self.touched.drain(..) {
            self.values[e.0 as usize] = None;
        }
    }

    fn get(&self, e: ExprId) -> Option<Value> {
        self.values[e.0 as usize]
    }

    fn set(&mut self, e: ExprId, v: Value) {
        self.values[e.0 as usize] = Some(v);
        self.touched.push(e);
    }
}

/// How far into each argument array the generated code reads: the largest index plus one.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(super) struct Extent {
    /// Into `y`.
    pub(super) states: usize,
    /// Into `u`.
    pub(super) inputs: usize,
    /// Into `p`.
    pub(super) params: usize,
    /// Into the mode's words.
    pub(super) mode_words: usize,
}

impl Extent {
    /// The larger of two extents, array by array.
    pub(super) fn max(self, other: Extent) -> Extent {
        Extent {
            states: self.states.max(other.states),
            inputs: self.inputs.max(other.inputs),
            params: self.params.max(other.params),
            mode_words: self.mode_words.max(other.mode_words),
        }
    }
}

/// The imported runtime functions: declared once per module, referenced from a function the
/// first time it calls one.
pub(super) struct RuntimeImports<'c> {
    /// The module the functions are declared in.
    pub(super) module: &'c mut JITModule,
    /// Each runtime function's declaration, in the order of [`Runtime::ALL`].
    pub(super) ids: &'c [FuncId; Runtime::ALL.len()],
    /// The references made in the current function.
    pub(super) refs: [Option<FuncRef>; Runtime::ALL.len()],
}

/// Translates expressions into the instructions of one function.
pub(super) struct FunctionTranslator<'f, 'c> {
    /// The function being built.
    pub(super) builder: FunctionBuilder<'f>,
    pool: &'c ExprPool,
    args: Arguments,
    memo: &'c mut Memo,
    stack: &'c mut Vec<(ExprId, bool)>,
    runtime: RuntimeImports<'c>,
    /// Flags of the loads from `y`: read-only and movable except in a touchdown, which
    /// writes `y`.
    state_flags: MemFlagsData,
    /// Flags of the loads from `u` and `p`, which nothing writes while the function runs:
    /// read-only and movable.
    readonly_flags: MemFlagsData,
    extent: Extent,
}

impl<'f, 'c> FunctionTranslator<'f, 'c> {
    /// A translator emitting into `builder` (positioned in the function's block), reading the
    /// arguments `args`. `writes_states` says whether the function stores into `y`.
    pub(super) fn new(
        builder: FunctionBuilder<'f>,
        pool: &'c ExprPool,
        args: Arguments,
        memo: &'c mut Memo,
        stack: &'c mut Vec<(ExprId, bool)>,
        runtime: RuntimeImports<'c>,
        writes_states: bool,
    ) -> FunctionTranslator<'f, 'c> {
        // The backends' callers pass non-overlapping, aligned, valid slices (checked before
        // each call), so no load traps; `u` and `p` are never written during a call, and `y`
        // only by a touchdown, whose later loads must then see the stores. A load that may
        // move is placed by cranelift next to its first use: without it every load stays
        // where the function starts, and a long function spills them all.
        let trusted = MemFlagsData::trusted();
        let readonly_flags = trusted.with_readonly().with_can_move();
        let state_flags = if writes_states { trusted } else { readonly_flags };
        FunctionTranslator {
            builder,
            pool,
            args,
            memo,
            stack,
            runtime,
            state_flags,
            readonly_flags,
            extent: Extent::default(),
        }
    }

    /// How far into `y`, `u` and `p` the instructions emitted so far read.
    pub(super) fn extent(&self) -> Extent {
        self.extent
    }

    /// Forgets the values translated so far, so the next expressions are computed afresh
    /// (after a touchdown has written new states into `y`).
    pub(super) fn forget_values(&mut self) {
        self.memo.clear();
    }

    /// The value of `root`, emitting the instructions of every node below it not yet
    /// translated in this function.
    pub(super) fn translate(&mut self, root: ExprId) -> Value {
        if let Some(v) = self.memo.get(root) {
            return v;
        }
        self.stack.clear();
        self.stack.push((root, false));
        while let Some((e, children_done)) = self.stack.pop() {
            if self.memo.get(e).is_some() {
                continue;
            }
            let node = self.pool.node(e);
            if !children_done {
                let (children, n) = children_of(node);
                let missing = children[..n].iter().any(|&c| self.memo.get(c).is_none());
                if missing {
                    self.stack.push((e, true));
                    // Reversed, so operands are emitted left to right (easier to read in CLIF).
                    self.stack.extend(children[..n].iter().rev().map(|&c| (c, false)));
                    continue;
                }
            }
            let v = self.emit(node);
            self.memo.set(e, v);
        }
        self.value(root)
    }

    /// Stores `value` at `base[index]`.
    pub(super) fn store(&mut self, value: Value, base: Value, index: usize) {
        let (address, offset) = self.address(base, index);
        self.builder.ins().store(MemFlagsData::trusted(), value, address, offset);
    }

    /// The value of an expression translated earlier.
    fn value(&self, e: ExprId) -> Value {
        // `translate` emits every child before its parent and the root last, and nothing
        // forgets values during a walk, so an operand is always there.
        self.memo.get(e).expect("operands are translated before the nodes that use them")
    }

    /// The instructions of one node whose operands are translated.
    fn emit(&mut self, node: Node) -> Value {
        match node {
            Node::Const(v) => self.builder.ins().f64const(v),
            Node::Time => self.args.t,
            Node::Param(i) => {
                self.extent.params = self.extent.params.max(i as usize + 1);
                self.load(self.args.p, i, self.readonly_flags)
            }
            Node::Input(i) => {
                self.extent.inputs = self.extent.inputs.max(i as usize + 1);
                self.load(self.args.u, i, self.readonly_flags)
            }
            Node::State(i) => {
                self.extent.states = self.extent.states.max(i as usize + 1);
                self.load(self.args.y, i, self.state_flags)
            }
            Node::Mode(k) => {
                // `((word >> (k % 64)) & 1) as f64`, the word `mode` (in a register) for the
                // first 64 bits and `rest[k / 64 - 1]` beyond; the signed conversion is exact
                // (and shorter than the unsigned one) because the value is 0 or 1.
                let word_index = k / 64;
                self.extent.mode_words = self.extent.mode_words.max(word_index as usize + 1);
                let word = if word_index == 0 {
                    self.args.mode
                } else {
                    // A word is as wide as an `f64`, so `address` serves.
                    let (address, offset) = self.address(self.args.rest, word_index as usize - 1);
                    self.builder.ins().load(types::I64, self.readonly_flags, address, offset)
                };
                let shifted = match k % 64 {
                    0 => word,
                    shift => self.builder.ins().ushr_imm_u(word, i64::from(shift)),
                };
                let bit = self.builder.ins().band_imm_u(shifted, 1);
                self.builder.ins().fcvt_from_sint(types::F64, bit)
            }
            // Never reached: the lowering resolves every signal (`System::signals_resolved`,
            // asserted on every model); the interpreter would read one as NaN too.
            Node::Signal(_) => self.builder.ins().f64const(f64::NAN),
            Node::Unary(f, a) => self.unary(f, a),
            Node::Binary(f, a, b) => self.binary(f, a, b),
            Node::Select(c, a, b) => {
                let (c, a, b) = (self.value(c), self.value(a), self.value(b));
                let zero = self.builder.ins().f64const(0.0);
                // `c != 0.0` is true for a NaN `c`, as in the interpreter.
                let condition = self.builder.ins().fcmp(FloatCC::NotEqual, c, zero);
                self.builder.ins().select(condition, a, b)
            }
        }
    }

    fn unary(&mut self, f: Func1, a: ExprId) -> Value {
        let x = self.value(a);
        match f {
            // Sign-bit operations, as Rust's `-x` and `x.abs()` are (NaNs included).
            Func1::Neg => self.builder.ins().fneg(x),
            Func1::Abs => self.builder.ins().fabs(x),
            // Correctly rounded in both (IEEE-754 square root).
            Func1::Sqrt => self.builder.ins().sqrt(x),
            Func1::Not => {
                let zero = self.builder.ins().f64const(0.0);
                let is_zero = self.builder.ins().fcmp(FloatCC::Equal, x, zero);
                self.flag(is_zero)
            }
            Func1::Exp => self.call(Runtime::Exp, &[x]),
            Func1::Ln => self.call(Runtime::Ln, &[x]),
            Func1::Sin => self.call(Runtime::Sin, &[x]),
            Func1::Cos => self.call(Runtime::Cos, &[x]),
            Func1::Tan => self.call(Runtime::Tan, &[x]),
        }
    }

    fn binary(&mut self, f: Func2, a: ExprId, b: ExprId) -> Value {
        let (x, y) = (self.value(a), self.value(b));
        match f {
            Func2::Add => self.builder.ins().fadd(x, y),
            Func2::Sub => self.builder.ins().fsub(x, y),
            Func2::Mul => self.builder.ins().fmul(x, y),
            Func2::Div => self.builder.ins().fdiv(x, y),
            Func2::Pow => self.pow(x, y, self.pool.as_const(b)),
            Func2::Min | Func2::Max => {
                let a_is_number = self.pool.as_const(a).is_some_and(|v| !v.is_nan());
                self.min_max(f == Func2::Max, x, y, a_is_number)
            }
            Func2::Lt => self.compare(FloatCC::LessThan, x, y),
            Func2::Le => self.compare(FloatCC::LessThanOrEqual, x, y),
            Func2::Eq => self.compare(FloatCC::Equal, x, y),
            // Unordered or not equal: `NaN != x` is true, as in Rust.
            Func2::Ne => self.compare(FloatCC::NotEqual, x, y),
        }
    }

    /// `a ^ b` as [`pow`](crate::expr::pow) computes it: a constant small-integer or
    /// one-half exponent is the same product, quotient or square root inline; any other
    /// exponent calls `pow` itself.
    fn pow(&mut self, a: Value, b: Value, constant_exponent: Option<f64>) -> Value {
        let ins = self.builder.ins();
        match constant_exponent {
            Some(2.0) => ins.fmul(a, a),
            Some(3.0) => {
                let square = ins.fmul(a, a);
                self.builder.ins().fmul(square, a)
            }
            Some(-1.0) => {
                let one = ins.f64const(1.0);
                self.builder.ins().fdiv(one, a)
            }
            Some(0.5) => ins.sqrt(a),
            _ => self.call(Runtime::Pow, &[a, b]),
        }
    }

    /// Rust's `a.max(b)` / `a.min(b)` (what [`eval2`](crate::expr::eval2) computes).
    ///
    /// Cranelift's `fmax`/`fmin` are IEEE-754-2019 `maximum`/`minimum`, which propagate NaN;
    /// Rust's ignore it. Rust leaves which zero `max(+0.0, -0.0)` returns unspecified; on
    /// x86-64 (the code LLVM emits for `f64::max`, at every optimisation level) it is
    /// `if a.is_nan() { b } else if b > a { b } else { a }`, and likewise with `<` for `min`.
    /// That is exactly this sequence: the inner select is a single `maxsd`/`minsd` on x86-64,
    /// the outer one a never-taken branch. The tests compare both backends on every pair of
    /// special values (NaNs, signed zeros, infinities), so a target where Rust resolves the
    /// zeros differently is caught rather than silently disagreeing.
    fn min_max(&mut self, is_max: bool, a: Value, b: Value, a_is_number: bool) -> Value {
        let ins = self.builder.ins();
        // `b > a` is `a < b`; `b < a` as it reads.
        let b_wins =
            if is_max { ins.fcmp(FloatCC::LessThan, a, b) } else { ins.fcmp(FloatCC::LessThan, b, a) };
        let ordered = self.builder.ins().select(b_wins, b, a);
        if a_is_number {
            // A constant operand that is not NaN (the `0` of `max(0, -c v)`) needs no test.
            return ordered;
        }
        let a_is_nan = self.builder.ins().fcmp(FloatCC::Unordered, a, a);
        self.builder.ins().select(a_is_nan, b, ordered)
    }

    /// A comparison as `1.0` or `0.0`.
    fn compare(&mut self, cc: FloatCC, a: Value, b: Value) -> Value {
        let truth = self.builder.ins().fcmp(cc, a, b);
        self.flag(truth)
    }

    /// A cranelift truth value (`i8` 1 or 0) as `1.0` or `0.0`, without a branch.
    fn flag(&mut self, truth: Value) -> Value {
        let wide = self.builder.ins().uextend(types::I32, truth);
        self.builder.ins().fcvt_from_sint(types::F64, wide)
    }

    /// Calls a runtime function and returns its result.
    fn call(&mut self, r: Runtime, args: &[Value]) -> Value {
        let func_ref = match self.runtime.refs[r.index()] {
            Some(f) => f,
            None => {
                let f =
                    self.runtime.module.declare_func_in_func(self.runtime.ids[r.index()], self.builder.func);
                self.runtime.refs[r.index()] = Some(f);
                f
            }
        };
        let call = self.builder.ins().call(func_ref, args);
        // Every runtime function is declared returning one `f64` (`codegen::module`).
        self.builder.inst_results(call)[0]
    }

    /// Loads `base[index]`.
    fn load(&mut self, base: Value, index: u32, flags: MemFlagsData) -> Value {
        let (address, offset) = self.address(base, index as usize);
        self.builder.ins().load(types::F64, flags, address, offset)
    }

    /// The address of `base[index]` as a base and an immediate offset.
    fn address(&mut self, base: Value, index: usize) -> (Value, i32) {
        let bytes = index.saturating_mul(std::mem::size_of::<f64>());
        match i32::try_from(bytes) {
            Ok(offset) => (base, offset),
            // Beyond 2 GiB of offset (2^28 states): add the offset to the pointer instead.
            Err(_) => {
                let offset = i64::try_from(bytes).unwrap_or(i64::MAX);
                (self.builder.ins().iadd_imm_s(base, offset), 0)
            }
        }
    }
}

/// The operands of a node, and how many there are.
fn children_of(node: Node) -> ([ExprId; 3], usize) {
    match node {
        Node::Unary(_, a) => ([a, a, a], 1),
        Node::Binary(_, a, b) => ([a, b, b], 2),
        Node::Select(c, a, b) => ([c, a, b], 3),
        _ => ([ExprId(0); 3], 0),
    }
}
