//! The interpreter: the reference backend, which evaluates the system straight from the IR.
//!
//! Each function of the system (right-hand side, guards, each touchdown reset, outputs) is
//! flattened once into a [`Tape`]: the nodes it needs in dependency order, each writing one
//! slot. Evaluating is then one pass over the tape. Shared subexpressions are computed once
//! per call because the DAG shares them. The arithmetic is [`eval1`]/[`eval2`], the same
//! functions the JIT calls for everything that is not a plain machine instruction, so the two
//! backends agree.

use std::collections::HashMap;
use std::sync::Arc;

use super::backend::Backend;
use super::system::{Reset, System};
use crate::expr::{ExprId, ExprPool, Func1, Func2, Node, eval1, eval2};
use crate::solve::Mode;

/// One instruction: computes its slot from earlier slots or from the arguments.
#[derive(Debug, Clone, Copy)]
enum Op {
    Const(f64),
    Time,
    Param(u32),
    Input(u32),
    State(u32),
    Mode(u32),
    Unary(Func1, u32),
    Binary(Func2, u32, u32),
    Select(u32, u32, u32),
}

/// A flattened function: instructions, and which slots are its results.
#[derive(Debug, Clone, Default)]
pub struct Tape {
    ops: Vec<Op>,
    results: Vec<u32>,
}

impl Tape {
    /// Flattens the expressions `roots` of a pool, sharing common nodes.
    pub fn new(pool: &ExprPool, roots: &[ExprId]) -> Tape {
        let mut slot_of: HashMap<ExprId, u32> = HashMap::new();
        let mut ops = Vec::new();
        for &root in roots {
            // Iterative post-order, so deep expressions cannot overflow the stack.
            let mut stack = vec![(root, false)];
            while let Some((e, children_done)) = stack.pop() {
                if slot_of.contains_key(&e) {
                    continue;
                }
                let node = pool.node(e);
                let children: &[ExprId] = match &node {
                    Node::Unary(_, a) => std::slice::from_ref(a),
                    Node::Binary(_, a, b) => &[*a, *b][..],
                    Node::Select(c, a, b) => &[*c, *a, *b][..],
                    _ => &[],
                };
                let children = children.to_vec();
                if !children_done && !children.is_empty() {
                    stack.push((e, true));
                    stack.extend(children.iter().rev().map(|&c| (c, false)));
                    continue;
                }
                let s = |c: ExprId| slot_of[&c];
                let op = match node {
                    Node::Const(v) => Op::Const(v),
                    Node::Time => Op::Time,
                    Node::Param(i) => Op::Param(i),
                    Node::Input(i) => Op::Input(i),
                    Node::State(i) => Op::State(i),
                    Node::Mode(i) => Op::Mode(i),
                    // The lowering replaces every signal; a leftover one evaluates to NaN, which
                    // the integrator reports as a non-finite value with the node's span.
                    // Never reached: the lowering resolves every signal (`System::signals_resolved`).
                    Node::Signal(_) => Op::Const(f64::NAN),
                    Node::Unary(f, a) => Op::Unary(f, s(a)),
                    Node::Binary(f, a, b) => Op::Binary(f, s(a), s(b)),
                    Node::Select(c, a, b) => Op::Select(s(c), s(a), s(b)),
                };
                slot_of.insert(e, ops.len() as u32);
                ops.push(op);
            }
        }
        let results = roots.iter().map(|r| slot_of[r]).collect();
        Tape { ops, results }
    }

    /// The number of instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape is empty.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Runs the tape, writing every slot into `slots` (resized as needed) and the results to `out`.
    #[allow(clippy::too_many_arguments)]
    pub fn run(
        &self,
        slots: &mut Vec<f64>,
        t: f64,
        y: &[f64],
        u: &[f64],
        p: &[f64],
        mode: &Mode,
        out: &mut [f64],
    ) {
        slots.resize(self.ops.len(), 0.0);
        for i in 0..self.ops.len() {
            let v = match self.ops[i] {
                Op::Const(v) => v,
                Op::Time => t,
                Op::Param(k) => p[k as usize],
                Op::Input(k) => u[k as usize],
                Op::State(k) => y[k as usize],
                Op::Mode(k) => f64::from(mode.bit(k)),
                Op::Unary(f, a) => eval1(f, slots[a as usize]),
                Op::Binary(f, a, b) => eval2(f, slots[a as usize], slots[b as usize]),
                Op::Select(c, a, b) => {
                    if slots[c as usize] != 0.0 {
                        slots[a as usize]
                    } else {
                        slots[b as usize]
                    }
                }
            };
            slots[i] = v;
        }
        for (o, &r) in out.iter_mut().zip(&self.results) {
            *o = slots[r as usize];
        }
    }
}

/// The tapes of one system, shared by every interpreter of it.
#[derive(Debug)]
pub struct Tapes {
    rhs: Tape,
    guards: Tape,
    /// Per guard, per arm: the jumps' tape and their states, then the mode bits' tape and
    /// their bits.
    resets: Vec<Vec<ResetTapes>>,
    outputs: Tape,
    output_rates: Tape,
    guard_rates: Tape,
    switches: Tape,
    switch_rates: Tape,
    jacobian: Tape,
    n_states: usize,
}

/// The tapes of one reset.
#[derive(Debug)]
struct ResetTapes {
    jumps: Tape,
    states: Vec<u32>,
    modes: Tape,
    bits: Vec<u32>,
}

/// The reference backend.
#[derive(Debug, Clone)]
pub struct Interpreter {
    tapes: Arc<Tapes>,
    slots: Vec<f64>,
    values: Vec<f64>,
}

impl Interpreter {
    /// Flattens the system's functions.
    pub fn new(system: &System) -> Interpreter {
        let pool = &system.pool;
        let gaps: Vec<ExprId> = system.guards.iter().map(|g| g.function).collect();
        let resets = system
            .guards
            .iter()
            .map(|g| {
                let arm = |reset: &Reset| {
                    let jumps: Vec<ExprId> = reset.jumps.iter().map(|(_, e)| *e).collect();
                    let modes: Vec<ExprId> = reset.modes.iter().map(|(_, e)| *e).collect();
                    ResetTapes {
                        jumps: Tape::new(pool, &jumps),
                        states: reset.jumps.iter().map(|(s, _)| *s).collect(),
                        modes: Tape::new(pool, &modes),
                        bits: reset.modes.iter().map(|(b, _)| *b).collect(),
                    }
                };
                g.arms.iter().map(|a| arm(&a.reset)).collect()
            })
            .collect();
        let outputs: Vec<ExprId> = system.outputs.iter().map(|o| o.expr).collect();
        let switches: Vec<ExprId> = system.switches.iter().map(|s| s.function).collect();
        let jacobian: Vec<ExprId> = system.jacobian.iter().map(|e| e.value).collect();
        let tapes = Tapes {
            rhs: Tape::new(pool, &system.rhs),
            guards: Tape::new(pool, &gaps),
            resets,
            outputs: Tape::new(pool, &outputs),
            output_rates: Tape::new(pool, &system.output_rates),
            guard_rates: Tape::new(pool, &system.guard_rates),
            switches: Tape::new(pool, &switches),
            switch_rates: Tape::new(pool, &system.switch_rates),
            jacobian: Tape::new(pool, &jacobian),
            n_states: system.n_states(),
        };
        Interpreter { tapes: Arc::new(tapes), slots: Vec::new(), values: Vec::new() }
    }

    /// The number of instructions of the right-hand side.
    pub fn rhs_len(&self) -> usize {
        self.tapes.rhs.len()
    }
}

impl Backend for Interpreter {
    fn rhs(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, dydt: &mut [f64]) {
        self.tapes.rhs.run(&mut self.slots, t, y, u, p, mode, dydt);
    }

    fn guards(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, g: &mut [f64]) {
        self.tapes.guards.run(&mut self.slots, t, y, u, p, mode, g);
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
        let r = &self.tapes.resets[guard][arm];
        self.values.resize(r.states.len().max(r.bits.len()), 0.0);
        r.jumps.run(&mut self.slots, t, y, u, p, mode, &mut self.values);
        for (&s, &v) in r.states.iter().zip(&self.values) {
            y[s as usize] = v;
        }
        r.modes.run(&mut self.slots, t, y, u, p, mode, &mut self.values);
        super::backend::mode_after(mode, &r.bits, &self.values)
    }

    fn outputs(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        self.tapes.outputs.run(&mut self.slots, t, y, u, p, mode, out);
    }

    fn output_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        self.tapes.output_rates.run(&mut self.slots, t, y, u, p, mode, out);
    }

    fn guard_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, g: &mut [f64]) {
        self.tapes.guard_rates.run(&mut self.slots, t, y, u, p, mode, g);
    }

    fn switches(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        self.tapes.switches.run(&mut self.slots, t, y, u, p, mode, out);
    }

    fn switch_rates(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        self.tapes.switch_rates.run(&mut self.slots, t, y, u, p, mode, out);
    }

    fn jacobian(&mut self, t: f64, y: &[f64], u: &[f64], p: &[f64], mode: &Mode, out: &mut [f64]) {
        self.tapes.jacobian.run(&mut self.slots, t, y, u, p, mode, out);
    }

    fn n_states(&self) -> usize {
        self.tapes.n_states
    }
}
