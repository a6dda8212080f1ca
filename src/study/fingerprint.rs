//! The fingerprint of a study: a hash of everything that makes its rows what they are (the
//! model's sources, the `--set` overrides, the end time, the hull motions, the plan), written
//! into every row of a sweep's CSV so that `stow merge` refuses shards of different studies.
//!
//! FNV-1a over bytes, 64 bits, written by hand (eight lines): the value must be the same on
//! every platform and with every build of the tool, which the standard library's hasher does
//! not promise, and it guards against mistakes, not adversaries.

/// A 64-bit FNV-1a hash being built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Fingerprint(u64);

impl Default for Fingerprint {
    fn default() -> Self {
        Fingerprint(0xcbf2_9ce4_8422_2325)
    }
}

impl Fingerprint {
    /// An empty fingerprint.
    pub fn new() -> Fingerprint {
        Fingerprint::default()
    }

    /// Adds bytes, then a separator, so that `("ab", "c")` and `("a", "bc")` differ.
    pub fn add(&mut self, bytes: &[u8]) -> &mut Fingerprint {
        for &byte in bytes.iter().chain(&[0xff]) {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
        self
    }

    /// Adds numbers by their bits.
    pub fn add_numbers(&mut self, values: &[f64]) -> &mut Fingerprint {
        for v in values {
            self.add(&v.to_bits().to_le_bytes());
        }
        self
    }

    /// The hash as 16 hexadecimal digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_separation() {
        // FNV-1a 64 of the empty input is the offset basis.
        assert_eq!(Fingerprint::new().hex(), "cbf29ce484222325");
        let ab_c = Fingerprint::new().add(b"ab").add(b"c").hex();
        let a_bc = Fingerprint::new().add(b"a").add(b"bc").hex();
        assert_ne!(ab_c, a_bc);
        assert_eq!(ab_c, Fingerprint::new().add(b"ab").add(b"c").hex());
    }
}
