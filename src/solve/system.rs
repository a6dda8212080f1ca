//! The contract between the integrator and the model it integrates.
//!
//! A hybrid system is a set of ordinary differential equations whose right-hand side
//! depends on a discrete *mode*, plus scalar *guard* functions whose zero crossings are
//! events, each with a *reset* that may jump the state and change the mode. The
//! integrator only ever talks to a model through [`HybridSystem`]; it knows nothing of
//! the model language, the IR or the JIT.
//!
//! This file deliberately holds no numerics: it is the trait, the mode type and the
//! crossing direction.

/// The discrete mode of a hybrid system: a set of bits, as many as the system has (one per
/// contact in `stow`: bit `i` set, contact `i` is in contact). The integrator never
/// interprets the bits; it passes the mode to the system and stores what resets return.
///
/// The first 64 bits are a plain word, so a mode of up to 64 bits is copied and read as
/// cheaply as an integer; the words beyond are shared (a reset that changes one builds a new
/// set, which happens only at events).
#[derive(Clone, Default)]
pub struct Mode {
    /// Bits 0 to 63.
    first: u64,
    /// Bits 64 and up, 64 to a word (`None`: all clear).
    rest: Option<std::sync::Arc<[u64]>>,
}

impl Mode {
    /// The mode of `bits` bits, all clear.
    pub fn empty(bits: usize) -> Mode {
        let rest = (bits > 64).then(|| vec![0; bits.div_ceil(64) - 1].into());
        Mode { first: 0, rest }
    }

    /// The mode whose first 64 bits are `bits` (a system of at most 64 bits).
    pub const fn from_bits(bits: u64) -> Mode {
        Mode { first: bits, rest: None }
    }

    /// Whether bit `i` is set (a bit beyond the mode's width is clear).
    #[inline]
    pub fn bit(&self, i: u32) -> bool {
        (self.word(i as usize / 64) >> (i % 64)) & 1 == 1
    }

    /// Word `index` of the bits: bits `64 index` to `64 index + 63` (0 beyond the width).
    #[inline]
    pub fn word(&self, index: usize) -> u64 {
        match index {
            0 => self.first,
            _ => self.rest_words().get(index - 1).copied().unwrap_or(0),
        }
    }

    /// Bits 0 to 63, as one word.
    #[inline]
    pub fn first_word(&self) -> u64 {
        self.first
    }

    /// The words after the first: bit `k ≥ 64` is in word `k / 64 − 1` of these.
    #[inline]
    pub fn rest_words(&self) -> &[u64] {
        self.rest.as_deref().unwrap_or(&[])
    }

    /// Sets bit `i` to `on`; the mode widens if `i` is beyond it.
    pub fn set(&mut self, i: u32, on: bool) {
        let (index, mask) = (i as usize / 64, 1u64 << (i % 64));
        if index == 0 {
            if on {
                self.first |= mask
            } else {
                self.first &= !mask
            }
            return;
        }
        let mut rest = self.rest_words().to_vec();
        if rest.len() < index {
            rest.resize(index, 0);
        }
        if on {
            rest[index - 1] |= mask
        } else {
            rest[index - 1] &= !mask
        }
        self.rest = Some(rest.into());
    }

    /// The mode with bit `i` set to `on`.
    pub fn with(&self, i: u32, on: bool) -> Mode {
        let mut mode = self.clone();
        mode.set(i, on);
        mode
    }

    /// Whether no bit is set.
    pub fn is_empty(&self) -> bool {
        self.first == 0 && self.rest_words().iter().all(|&w| w == 0)
    }

    /// The words after the first without the clear ones at the top: two modes with the same
    /// bits set are equal whatever their width.
    fn significant_rest(&self) -> &[u64] {
        let rest = self.rest_words();
        &rest[..rest.iter().rposition(|&w| w != 0).map_or(0, |top| top + 1)]
    }
}

impl PartialEq for Mode {
    fn eq(&self, other: &Mode) -> bool {
        self.first == other.first && self.significant_rest() == other.significant_rest()
    }
}

impl Eq for Mode {}

impl std::hash::Hash for Mode {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.first.hash(state);
        self.significant_rest().hash(state);
    }
}

/// A mode equals a number when its bits are the number's.
impl PartialEq<u64> for Mode {
    fn eq(&self, bits: &u64) -> bool {
        self.first == *bits && self.significant_rest().is_empty()
    }
}

impl From<u64> for Mode {
    fn from(bits: u64) -> Mode {
        Mode::from_bits(bits)
    }
}

/// `0x1`: the bits as one hexadecimal number, the highest word first.
impl std::fmt::LowerHex for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if f.alternate() {
            f.write_str("0x")?;
        }
        let rest = self.significant_rest();
        match rest.split_last() {
            None => write!(f, "{:x}", self.first),
            Some((top, below)) => {
                write!(f, "{top:x}")?;
                for word in below.iter().rev() {
                    write!(f, "{word:016x}")?;
                }
                write!(f, "{:016x}", self.first)
            }
        }
    }
}

impl std::fmt::Debug for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Mode({self:#x})")
    }
}

/// The direction of a zero crossing of a guard.
///
/// A guard is *armed* in a mode with one of these directions (see
/// [`HybridSystem::guard_direction`]); an event reported to the observer carries the
/// direction it actually crossed in, which is always [`Direction::Rising`] or
/// [`Direction::Falling`], never [`Direction::Either`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// From a value `<= 0` to a value `> 0` (lift-off in `stow`).
    Rising,
    /// From a value `>= 0` to a value `< 0` (touchdown in `stow`).
    Falling,
    /// Either of the two.
    Either,
}

/// A hybrid system the integrator can drive.
///
/// The integrator is generic over this trait (monomorphised, no `dyn`), calls it
/// through `&mut self` so an implementation may cache (an input segment cursor, a
/// JIT context), and never allocates on its behalf. The methods must be
/// deterministic functions of their arguments: the integrator re-evaluates the same
/// point more than once (dense output, root finding) and relies on equal answers.
///
/// Implementations must not panic on finite input; a non-finite value they return is
/// reported by the integrator as a typed error naming the state or guard index.
pub trait HybridSystem {
    /// Number of continuous states; `y` and `dydt` always have this length.
    fn n_states(&self) -> usize;

    /// Number of guards; `g` always has this length.
    fn n_guards(&self) -> usize;

    /// The right-hand side: write `dy/dt` at time `t`, state `y`, in `mode`.
    fn rhs(&mut self, t: f64, y: &[f64], mode: &Mode, dydt: &mut [f64]);

    /// Evaluate every guard at time `t`, state `y`, in `mode`, into `g`.
    fn guards(&mut self, t: f64, y: &[f64], mode: &Mode, g: &mut [f64]);

    /// Which crossing of guard `guard_index` is an event in `mode`; `None` when the
    /// guard is not armed in that mode.
    fn guard_direction(&self, guard_index: usize, mode: &Mode) -> Option<Direction>;

    /// The guards' time derivatives along the solution at time `t`, state `y`, in `mode`,
    /// into `out`; `false` (the default) when the system does not provide them. With them
    /// the integrator also finds a crossing that comes and goes between two of its checks
    /// (a guard's extremum past its level, located where its rate is zero).
    fn guard_rates(&mut self, t: f64, y: &[f64], mode: &Mode, out: &mut [f64]) -> bool {
        let _ = (t, y, mode, out);
        false
    }

    /// The sparsity of the Jacobian `∂f/∂y` of the right-hand side: the `(row, column)` of
    /// every entry that can be non-zero in some mode, in the order
    /// [`jacobian_values`](Self::jacobian_values) writes them; `None` (the default) when the
    /// system does not provide its Jacobian, and the implicit method then takes it from
    /// differences of [`rhs`](Self::rhs). Asked once per run.
    fn jacobian_pattern(&self) -> Option<Vec<(usize, usize)>> {
        None
    }

    /// The Jacobian's entries at time `t`, state `y`, in `mode`, into `out` in the order of
    /// [`jacobian_pattern`](Self::jacobian_pattern).
    fn jacobian_values(&mut self, t: f64, y: &[f64], mode: &Mode, out: &mut [f64]) {
        let _ = (t, y, mode, out);
    }

    /// Apply guard `guard_index`'s reset at time `t`: update `y` in place and return
    /// the new mode (`mode.clone()` for a reset that only jumps the state).
    fn reset(&mut self, guard_index: usize, t: f64, y: &mut [f64], mode: &Mode) -> Mode;
}
