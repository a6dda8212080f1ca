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
/// Up to 64 bits live inline, so a mode is copied without allocating; a wider mode shares
/// its words (a reset that changes one builds a new set, which happens only at events).
#[derive(Clone)]
pub struct Mode {
    words: Words,
}

#[derive(Clone)]
enum Words {
    Inline(u64),
    Wide(std::sync::Arc<[u64]>),
}

impl Mode {
    /// The mode of `bits` bits, all clear.
    pub fn empty(bits: usize) -> Mode {
        let words =
            if bits <= 64 { Words::Inline(0) } else { Words::Wide(vec![0; bits.div_ceil(64)].into()) };
        Mode { words }
    }

    /// The mode whose first 64 bits are `bits` (a system of at most 64 bits).
    pub const fn from_bits(bits: u64) -> Mode {
        Mode { words: Words::Inline(bits) }
    }

    /// Whether bit `i` is set (a bit beyond the mode's width is clear).
    #[inline]
    pub fn bit(&self, i: u32) -> bool {
        let word = self.words().get(i as usize / 64).copied().unwrap_or(0);
        (word >> (i % 64)) & 1 == 1
    }

    /// Sets bit `i` to `on`; the mode widens if `i` is beyond it.
    pub fn set(&mut self, i: u32, on: bool) {
        let (index, mask) = (i as usize / 64, 1u64 << (i % 64));
        match &mut self.words {
            Words::Inline(word) if index == 0 => {
                if on {
                    *word |= mask
                } else {
                    *word &= !mask
                }
            }
            words => {
                let mut all = match words {
                    Words::Inline(word) => vec![*word],
                    Words::Wide(shared) => shared.to_vec(),
                };
                if all.len() <= index {
                    all.resize(index + 1, 0);
                }
                if on {
                    all[index] |= mask
                } else {
                    all[index] &= !mask
                }
                *words = Words::Wide(all.into());
            }
        }
    }

    /// The mode with bit `i` set to `on`.
    pub fn with(&self, i: u32, on: bool) -> Mode {
        let mut mode = self.clone();
        mode.set(i, on);
        mode
    }

    /// The bits, 64 to a word, bit `i` in word `i / 64` at position `i % 64`.
    #[inline]
    pub fn words(&self) -> &[u64] {
        match &self.words {
            Words::Inline(word) => std::slice::from_ref(word),
            Words::Wide(words) => words,
        }
    }

    /// Whether no bit is set.
    pub fn is_empty(&self) -> bool {
        self.words().iter().all(|&w| w == 0)
    }
}

impl Mode {
    /// The words without the clear ones at the top: two modes with the same bits set are
    /// equal whatever their width.
    fn significant(&self) -> &[u64] {
        let words = self.words();
        &words[..words.iter().rposition(|&w| w != 0).map_or(0, |top| top + 1)]
    }
}

impl PartialEq for Mode {
    fn eq(&self, other: &Mode) -> bool {
        self.significant() == other.significant()
    }
}

impl Eq for Mode {}

/// A mode equals a number when its bits are the number's.
impl PartialEq<u64> for Mode {
    fn eq(&self, bits: &u64) -> bool {
        match self.significant() {
            [] => *bits == 0,
            [word] => word == bits,
            _ => false,
        }
    }
}

impl std::hash::Hash for Mode {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.significant().hash(state);
    }
}

impl Default for Mode {
    /// No bit set.
    fn default() -> Mode {
        Mode::from_bits(0)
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
        let words = self.words();
        let top = words.iter().rposition(|&w| w != 0).unwrap_or(0);
        if f.alternate() {
            f.write_str("0x")?;
        }
        write!(f, "{:x}", words[top])?;
        for word in words[..top].iter().rev() {
            write!(f, "{word:016x}")?;
        }
        Ok(())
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

    /// Apply guard `guard_index`'s reset at time `t`: update `y` in place and return
    /// the new mode (`mode.clone()` for a reset that only jumps the state).
    fn reset(&mut self, guard_index: usize, t: f64, y: &mut [f64], mode: &Mode) -> Mode;
}
