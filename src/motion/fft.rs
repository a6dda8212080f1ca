//! Discrete Fourier transforms for the road generator: a radix-2 FFT and, on top of it,
//! Bluestein's algorithm for an inverse DFT of any length.
//!
//! The road is a sum of cosines sampled on a grid whose size is set by the course (not a
//! power of two); evaluating that sum directly costs O(grid × components), which grows with
//! the square of the course length. Bluestein's chirp-z identity
//! `mj = (m² + j² − (j − m)²) / 2` turns the length-M inverse DFT into a convolution that a
//! power-of-two FFT of length ≥ 2M − 1 computes in O(M log M). Twiddles and chirps come
//! from `portable_math.rs` with exact integer reduction of their angles, and the
//! operation order is fixed, so the output is bit-identical on every platform.
//!
//! This file is not a general FFT library: no real-input specialisation, no SIMD, no
//! planning; it is private to the motion module.

// The platform maths library differs between platforms in the last bit (see clippy.toml).
#![deny(clippy::disallowed_methods)]

use super::portable_math::cos_sin_of_turn_fraction;

/// A complex number, just enough arithmetic for the transforms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Complex {
    pub re: f64,
    pub im: f64,
}

impl Complex {
    pub fn new(re: f64, im: f64) -> Self {
        Complex { re, im }
    }

    fn times(self, other: Complex) -> Complex {
        Complex { re: self.re * other.re - self.im * other.im, im: self.re * other.im + self.im * other.re }
    }

    fn plus(self, other: Complex) -> Complex {
        Complex { re: self.re + other.re, im: self.im + other.im }
    }

    fn minus(self, other: Complex) -> Complex {
        Complex { re: self.re - other.re, im: self.im - other.im }
    }

    fn conjugate(self) -> Complex {
        Complex { re: self.re, im: -self.im }
    }

    fn scaled(self, factor: f64) -> Complex {
        Complex { re: self.re * factor, im: self.im * factor }
    }
}

/// In-place radix-2 FFT of one power-of-two size.
struct Radix2 {
    size: usize,
    /// `e^{−2πi k / size}` for `k < size / 2`.
    twiddles: Vec<Complex>,
}

impl Radix2 {
    fn new(size: usize) -> Self {
        debug_assert!(size.is_power_of_two());
        let twiddles = (0..size / 2)
            .map(|k| {
                let (cos, sin) = cos_sin_of_turn_fraction(k as u64, size as u64);
                Complex::new(cos, -sin)
            })
            .collect();
        Radix2 { size, twiddles }
    }

    /// `X_k = Σ_j x_j e^{−2πi jk/N}` in place.
    fn forward(&self, data: &mut [Complex]) {
        let size = self.size;
        let bits = size.trailing_zeros();
        if size < 2 {
            return;
        }
        for index in 0..size {
            let reversed = index.reverse_bits() >> (usize::BITS - bits);
            if reversed > index {
                data.swap(index, reversed);
            }
        }
        let mut length = 2;
        while length <= size {
            let half = length / 2;
            let stride = size / length;
            for start in (0..size).step_by(length) {
                for offset in 0..half {
                    let twiddle = self.twiddles[offset * stride];
                    let upper = data[start + offset];
                    let lower = data[start + offset + half].times(twiddle);
                    data[start + offset] = upper.plus(lower);
                    data[start + offset + half] = upper.minus(lower);
                }
            }
            length *= 2;
        }
    }

    /// `x_j = Σ_k X_k e^{+2πi jk/N}` in place (unnormalised), via conjugation.
    fn inverse_unnormalised(&self, data: &mut [Complex]) {
        for value in data.iter_mut() {
            *value = value.conjugate();
        }
        self.forward(data);
        for value in data.iter_mut() {
            *value = value.conjugate();
        }
    }
}

/// The inverse DFT `y_j = Σ_{m<M} x_m e^{+2πi mj/M}` (unnormalised) for one length M ≥ 1.
pub struct InverseDft {
    length: usize,
    fft: Radix2,
    /// `c_k = e^{iπ k²/M}` for `k < M`.
    chirp: Vec<Complex>,
    /// FFT of the convolution kernel `conj(c_k)` laid out circularly.
    kernel_spectrum: Vec<Complex>,
}

impl InverseDft {
    /// Prepares the transform of length `length` (at least 1).
    pub fn new(length: usize) -> Self {
        let length = length.max(1);
        let padded = (2 * length - 1).next_power_of_two();
        let fft = Radix2::new(padded);
        let double = 2 * length as u64;
        let chirp: Vec<Complex> = (0..length as u64)
            .map(|k| {
                // k² mod 2M in integers: the angle π k²/M is reduced exactly.
                let square = (k as u128 * k as u128 % double as u128) as u64;
                let (cos, sin) = cos_sin_of_turn_fraction(square, double);
                Complex::new(cos, sin)
            })
            .collect();
        let mut kernel_spectrum = vec![Complex::default(); padded];
        kernel_spectrum[0] = chirp[0].conjugate();
        for k in 1..length {
            kernel_spectrum[k] = chirp[k].conjugate();
            kernel_spectrum[padded - k] = chirp[k].conjugate();
        }
        fft.forward(&mut kernel_spectrum);
        InverseDft { length, fft, chirp, kernel_spectrum }
    }

    /// The transform of `input`, which must have the prepared length.
    pub fn apply(&self, input: &[Complex]) -> Vec<Complex> {
        debug_assert_eq!(input.len(), self.length);
        let padded = self.fft.size;
        let mut work = vec![Complex::default(); padded];
        for (slot, (value, chirp)) in work.iter_mut().zip(input.iter().zip(&self.chirp)) {
            *slot = value.times(*chirp);
        }
        self.fft.forward(&mut work);
        for (value, kernel) in work.iter_mut().zip(&self.kernel_spectrum) {
            *value = value.times(*kernel);
        }
        self.fft.inverse_unnormalised(&mut work);
        let normalisation = 1.0 / padded as f64;
        work.truncate(self.length);
        for (value, chirp) in work.iter_mut().zip(&self.chirp) {
            *value = value.times(*chirp).scaled(normalisation);
        }
        work
    }
}

#[cfg(test)]
// The platform's functions are the tests' independent reference (or a test input), not course output.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    fn direct_inverse(input: &[Complex]) -> Vec<Complex> {
        let length = input.len();
        (0..length)
            .map(|j| {
                input.iter().enumerate().fold(Complex::default(), |sum, (m, x)| {
                    let angle = std::f64::consts::TAU * ((m * j) % length) as f64 / length as f64;
                    sum.plus(x.times(Complex::new(angle.cos(), angle.sin())))
                })
            })
            .collect()
    }

    fn test_input(length: usize) -> Vec<Complex> {
        (0..length).map(|k| Complex::new((k as f64 * 0.37).sin() + 0.5, (k as f64 * 1.3).cos())).collect()
    }

    #[test]
    fn bluestein_matches_the_direct_sum_for_awkward_lengths() {
        for length in [1, 2, 3, 5, 7, 12, 64, 97, 100, 255] {
            let input = test_input(length);
            let fast = InverseDft::new(length).apply(&input);
            let slow = direct_inverse(&input);
            for (a, b) in fast.iter().zip(&slow) {
                assert!((a.re - b.re).abs() < 1e-11, "length {length}");
                assert!((a.im - b.im).abs() < 1e-11, "length {length}");
            }
        }
    }

    #[test]
    fn radix2_forward_then_inverse_is_identity_times_size() {
        let size = 256;
        let fft = Radix2::new(size);
        let input = test_input(size);
        let mut data = input.clone();
        fft.forward(&mut data);
        fft.inverse_unnormalised(&mut data);
        for (a, b) in data.iter().zip(&input) {
            assert!((a.re / size as f64 - b.re).abs() < 1e-13);
            assert!((a.im / size as f64 - b.im).abs() < 1e-13);
        }
    }

    #[test]
    fn a_single_bin_gives_a_pure_tone() {
        let length = 30;
        let mut input = vec![Complex::default(); length];
        input[4] = Complex::new(1.0, 0.0);
        let output = InverseDft::new(length).apply(&input);
        for (j, value) in output.iter().enumerate() {
            let angle = std::f64::consts::TAU * 4.0 * j as f64 / length as f64;
            assert!((value.re - angle.cos()).abs() < 1e-14);
            assert!((value.im - angle.sin()).abs() < 1e-14);
        }
    }
}
