//! ISO 8608 road profiles with two coherent wheel tracks, by the sum of cosines.
//!
//! **Spectrum.** ISO 8608 gives the one-sided displacement PSD of a road of class A–H as
//! `G_d(n) = G_d(n0) (n / n0)^−2`, `n0 = 0.1 cycles/m`, with the class's geometric-mean
//! `G_d(n0)` = 16 · 4^k · 10⁻⁶ m³ for k = 0 (A) … 7 (H) (REFERENCES.md).
//!
//! **Profile.** A road of length `L` is periodic with period `L` and made of the cosines at
//! `n_i = i / L` (so `Δn = 1 / L`) whose spatial frequency lies in ISO 8608's band
//! [`LOWEST_SPATIAL_FREQUENCY`] = 0.011 to [`HIGHEST_SPATIAL_FREQUENCY`] = 2.83 cycles/m
//! (wavelengths 91 m to 0.35 m; a heavy truck's tyre patch, about 0.3 m long, filters the
//! shorter ones, so they are left out rather than enveloped):
//!
//! ```text
//! z_left(x) = Σ_i A_i cos(2π n_i x + φ_i),          A_i = sqrt(2 G_d(n_i) Δn)
//! ```
//!
//! Periodicity is deliberate: a course driven over it repeats without a seam.
//!
//! **Two tracks.** The right track mixes a coherent and an independent part per component,
//! `z_right = Σ_i A_i [ρ_i cos(2π n_i x + φ_i) + sqrt(1 − ρ_i²) cos(2π n_i x + ψ_i)]`, so
//! both tracks have the same expected spectrum and their coherency (the real cross-spectrum
//! over the auto-spectrum) is `ρ_i = ρ(n_i)`. The coherency is that of an isotropic road
//! surface (the isotropy hypothesis of Kamash and Robson): for an isotropic surface the
//! height difference between two points depends only on their distance, and with the ISO
//! waviness of 2 the structure function of one track is linear, `D(τ) ∝ |τ|`, so the cross
//! structure function of tracks a track width `B` apart is `D(√(τ² + B²))`. The ratio of
//! their Fourier transforms is the closed form
//!
//! ```text
//! ρ(n) = 2π n B · K₁(2π n B)
//! ```
//!
//! (K₁ the modified Bessel function of the second kind): 1 for long waves, 0.55 at
//! `n = 0.1` for `B = 2 m`, falling exponentially for waves much shorter than `B`.
//! Measured roads are often somewhat more coherent than isotropic (Ammon's and Bogsjö's
//! fits); the isotropic model is the classical, parameter-free choice.
//!
//! **Randomness.** Phases come from `ChaCha20Rng::seed_from_u64(seed)`: for each component
//! in increasing frequency, one `u64` for `φ_i` then one for `ψ_i`, each mapped to the
//! angle `2π (u >> 11) / 2⁵³`. With `portable_math.rs` and `fft.rs` the profile
//! is bit-identical for a seed on every platform.
//!
//! This file does not drive a vehicle over the road ([`super::course`] does) and does not
//! estimate spectra (the tests do).

// The platform maths library differs between platforms in the last bit (see clippy.toml).
#![deny(clippy::disallowed_methods)]

use rand_chacha::ChaCha20Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

use super::error::DataError;
use super::fft::{Complex, InverseDft};
use super::portable_math::{bessel_k1, cos_sin, cos_sin_of_turn_fraction};

/// ISO 8608 reference spatial frequency n0, cycles/m.
pub const REFERENCE_SPATIAL_FREQUENCY: f64 = 0.1;
/// Lowest spatial frequency of a generated profile, cycles/m (ISO 8608's band).
pub const LOWEST_SPATIAL_FREQUENCY: f64 = 0.011;
/// Highest spatial frequency of a generated profile, cycles/m (ISO 8608's band).
pub const HIGHEST_SPATIAL_FREQUENCY: f64 = 2.83;
/// Longest road that may be generated, m.
pub const MAX_ROAD_LENGTH: f64 = 1.0e6;

/// Relative tolerance on the band edges, so `2.83 · 300` counts as the integer 849.
const BAND_EDGE_TOLERANCE: f64 = 1e-12;

/// An ISO 8608 road class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RoadClass {
    /// Very good.
    A,
    /// Good.
    B,
    /// Average.
    C,
    /// Poor.
    D,
    /// Very poor.
    E,
    /// Off-road.
    F,
    /// Off-road, severe.
    G,
    /// Off-road, extreme.
    H,
}

impl RoadClass {
    /// All classes, smoothest first.
    pub const ALL: [RoadClass; 8] = [
        RoadClass::A,
        RoadClass::B,
        RoadClass::C,
        RoadClass::D,
        RoadClass::E,
        RoadClass::F,
        RoadClass::G,
        RoadClass::H,
    ];

    /// The geometric-mean displacement PSD at n0, `G_d(n0)`, m³ (ISO 8608).
    pub fn reference_psd(self) -> f64 {
        let steps = self as i32;
        16.0e-6 * f64::from(1_u32 << (2 * steps))
    }

    /// The class letter, `'A'` to `'H'`.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }

    /// The class of a letter, either case; `None` for other characters.
    pub fn from_letter(letter: char) -> Option<RoadClass> {
        let upper = letter.to_ascii_uppercase();
        RoadClass::ALL.into_iter().find(|class| class.letter() == upper)
    }
}

/// `G_d(n) = G_d(n0) (n0 / n)²`, m³, for spatial frequency `n` > 0 in cycles/m.
pub fn displacement_psd(class: RoadClass, spatial_frequency: f64) -> f64 {
    let ratio = REFERENCE_SPATIAL_FREQUENCY / spatial_frequency;
    class.reference_psd() * ratio * ratio
}

/// The isotropic-surface coherency of two tracks `track_width` apart at spatial frequency
/// `n`: `ρ = x K₁(x)` with `x = 2π n B`; 1 at `n = 0`.
pub fn track_coherency(spatial_frequency: f64, track_width: f64) -> f64 {
    let x = std::f64::consts::TAU * spatial_frequency.abs() * track_width.abs();
    if x == 0.0 {
        return 1.0;
    }
    // K₁'s fit is accurate to 2.2e-7, so clamp the product into the valid range.
    (x * bessel_k1(x)).clamp(0.0, 1.0)
}

/// One cosine of the profile: `Re(c e^{2πi n x})` per track with `n = index / L`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Component {
    index: u64,
    left: Complex,
    right: Complex,
}

/// A generated two-track road profile, periodic in its length.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadProfile {
    class: RoadClass,
    length: f64,
    track_width: f64,
    components: Vec<Component>,
}

/// Both tracks sampled on a uniform grid, with their slopes.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackSamples {
    /// Position of the first sample, m.
    pub start: f64,
    /// Grid spacing, m.
    pub spacing: f64,
    /// Left track elevation, m.
    pub left: Vec<f64>,
    /// Right track elevation, m.
    pub right: Vec<f64>,
    /// Left track slope dz/dx.
    pub left_slope: Vec<f64>,
    /// Right track slope dz/dx.
    pub right_slope: Vec<f64>,
}

impl RoadProfile {
    /// Generates a profile of class `class`, period `length` (m, at most
    /// [`MAX_ROAD_LENGTH`], long enough to hold one component of the band: ≥ 0.36 m) with
    /// tracks `track_width` apart (m, finite, ≥ 0), from `seed`.
    pub fn generate(class: RoadClass, length: f64, track_width: f64, seed: u64) -> Result<Self, DataError> {
        if !length.is_finite() || length <= 0.0 || length > MAX_ROAD_LENGTH {
            return Err(DataError::InvalidArgument {
                argument: "road length",
                value: length,
                requirement: "a positive length of at most 1e6 m",
            });
        }
        if !track_width.is_finite() || track_width < 0.0 {
            return Err(DataError::InvalidArgument {
                argument: "track width",
                value: track_width,
                requirement: "a finite width of at least 0 m",
            });
        }
        let lowest = (LOWEST_SPATIAL_FREQUENCY * length * (1.0 - BAND_EDGE_TOLERANCE)).ceil().max(1.0) as u64;
        let highest = (HIGHEST_SPATIAL_FREQUENCY * length * (1.0 + BAND_EDGE_TOLERANCE)).floor() as u64;
        if highest < lowest {
            return Err(DataError::InvalidArgument {
                argument: "road length",
                value: length,
                requirement: "long enough to hold one wavelength of the ISO 8608 band (0.36 m)",
            });
        }
        let spacing = 1.0 / length;
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        let mut random_unit_phasor = || {
            let (cos, sin) = cos_sin_of_turn_fraction(rng.next_u64() >> 11, 1 << 53);
            Complex::new(cos, sin)
        };
        let components = (lowest..=highest)
            .map(|index| {
                let spatial_frequency = index as f64 * spacing;
                let amplitude = (2.0 * displacement_psd(class, spatial_frequency) * spacing).sqrt();
                let coherent = random_unit_phasor();
                let independent = random_unit_phasor();
                let coherency = track_coherency(spatial_frequency, track_width);
                let independence = (1.0 - coherency * coherency).sqrt();
                Component {
                    index,
                    left: Complex::new(amplitude * coherent.re, amplitude * coherent.im),
                    right: Complex::new(
                        amplitude * (coherency * coherent.re + independence * independent.re),
                        amplitude * (coherency * coherent.im + independence * independent.im),
                    ),
                }
            })
            .collect();
        Ok(RoadProfile { class, length, track_width, components })
    }

    /// The road class.
    pub fn class(&self) -> RoadClass {
        self.class
    }

    /// The period of the profile, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The distance between the two tracks, m.
    pub fn track_width(&self) -> f64 {
        self.track_width
    }

    /// Number of cosines per track.
    pub fn component_count(&self) -> usize {
        self.components.len()
    }

    /// Lowest and highest spatial frequency present, cycles/m.
    pub fn frequency_band(&self) -> (f64, f64) {
        let first = self.components[0].index as f64 / self.length;
        let last = self.components[self.components.len() - 1].index as f64 / self.length;
        (first, last)
    }

    /// Elevations `[left, right]` at position `x`, m, by direct summation (O(components);
    /// use [`RoadProfile::sample_grid`] for many points).
    pub fn elevation(&self, x: f64) -> [f64; 2] {
        let mut left = 0.0;
        let mut right = 0.0;
        for component in &self.components {
            let (cos, sin) = self.phasor(component.index, x);
            left += component.left.re * cos - component.left.im * sin;
            right += component.right.re * cos - component.right.im * sin;
        }
        [left, right]
    }

    /// `(cos, sin)` of `2π (index / L) x`, with the turn count removed before the angle.
    fn phasor(&self, index: u64, x: f64) -> (f64, f64) {
        let turns = index as f64 * (x / self.length);
        cos_sin(std::f64::consts::TAU * (turns - turns.floor()))
    }

    /// Both tracks and their slopes at `x_j = start + j L / points` for `j < points`.
    /// `points` must exceed twice the highest component index (`2 · 2.83 · L`, the
    /// Nyquist condition); the samples equal [`RoadProfile::elevation`] to rounding.
    pub fn sample_grid(&self, points: usize, start: f64) -> Result<TrackSamples, DataError> {
        let highest = self.components[self.components.len() - 1].index;
        if (points as u64) <= 2 * highest {
            return Err(DataError::InvalidArgument {
                argument: "grid points",
                value: points as f64,
                requirement: "more than twice the highest component index (Nyquist)",
            });
        }
        if !start.is_finite() {
            return Err(DataError::InvalidArgument {
                argument: "grid start",
                value: start,
                requirement: "a finite position",
            });
        }
        // One complex inverse DFT carries two real signals: left in the real part, right in
        // the imaginary part, from Hermitian halves built per component.
        let mut elevation_spectrum = vec![Complex::default(); points];
        let mut slope_spectrum = vec![Complex::default(); points];
        for component in &self.components {
            let (cos, sin) = self.phasor(component.index, start);
            let shift = Complex::new(cos, sin);
            let left = multiply(component.left, shift);
            let right = multiply(component.right, shift);
            let wavenumber = std::f64::consts::TAU * component.index as f64 / self.length;
            // d/dx Re(c e^{ikx}) = Re(i k c e^{ikx}).
            let left_slope = Complex::new(-wavenumber * left.im, wavenumber * left.re);
            let right_slope = Complex::new(-wavenumber * right.im, wavenumber * right.re);
            let bin = component.index as usize;
            add_pair(&mut elevation_spectrum, bin, left, right);
            add_pair(&mut slope_spectrum, bin, left_slope, right_slope);
        }
        let transform = InverseDft::new(points);
        let elevations = transform.apply(&elevation_spectrum);
        let slopes = transform.apply(&slope_spectrum);
        Ok(TrackSamples {
            start,
            spacing: self.length / points as f64,
            left: elevations.iter().map(|value| value.re).collect(),
            right: elevations.iter().map(|value| value.im).collect(),
            left_slope: slopes.iter().map(|value| value.re).collect(),
            right_slope: slopes.iter().map(|value| value.im).collect(),
        })
    }
}

fn multiply(a: Complex, b: Complex) -> Complex {
    Complex::new(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re)
}

/// Adds `Re(first e^{iθ}) + i Re(second e^{iθ})` at bin `bin` of a length-M spectrum:
/// `(first + i second)/2` at `bin` and `(conj first + i conj second)/2` at `M − bin`.
fn add_pair(spectrum: &mut [Complex], bin: usize, first: Complex, second: Complex) {
    let mirror = spectrum.len() - bin;
    spectrum[bin].re += 0.5 * (first.re - second.im);
    spectrum[bin].im += 0.5 * (first.im + second.re);
    spectrum[mirror].re += 0.5 * (first.re + second.im);
    spectrum[mirror].im += 0.5 * (second.re - first.im);
}

#[cfg(test)]
// The platform's functions are the tests' independent reference (or a test input), not course output.
#[allow(clippy::disallowed_methods)]
mod tests {
    use super::*;

    /// Welch estimate of the one-sided auto- and cross-spectra of two tracks sampled at
    /// `spacing`: periodic Hann windows of `segment` samples, 50 % overlap,
    /// `G(n_k) = 2 |X_k|² Δx / Σ w²` averaged over segments. Returns
    /// `(n_k, G_left, G_right, Re G_left,right)` for `0 < k < segment / 2`.
    fn welch(left: &[f64], right: &[f64], spacing: f64, segment: usize) -> Vec<(f64, f64, f64, f64)> {
        let window: Vec<f64> = (0..segment)
            .map(|j| 0.5 * (1.0 - (std::f64::consts::TAU * j as f64 / segment as f64).cos()))
            .collect();
        let window_power: f64 = window.iter().map(|w| w * w).sum();
        let starts: Vec<usize> =
            (0..).map(|s| s * segment / 2).take_while(|start| start + segment <= left.len()).collect();
        (1..segment / 2)
            .map(|k| {
                let mut sums = (0.0, 0.0, 0.0);
                for &start in &starts {
                    let (mut lr, mut li, mut rr, mut ri) = (0.0, 0.0, 0.0, 0.0);
                    for j in 0..segment {
                        let angle = std::f64::consts::TAU * (k * j) as f64 / segment as f64;
                        let (c, s) = (angle.cos(), -angle.sin());
                        lr += window[j] * left[start + j] * c;
                        li += window[j] * left[start + j] * s;
                        rr += window[j] * right[start + j] * c;
                        ri += window[j] * right[start + j] * s;
                    }
                    sums.0 += lr * lr + li * li;
                    sums.1 += rr * rr + ri * ri;
                    sums.2 += lr * rr + li * ri;
                }
                let scale = 2.0 * spacing / window_power / starts.len() as f64;
                (k as f64 / (segment as f64 * spacing), sums.0 * scale, sums.1 * scale, sums.2 * scale)
            })
            .collect()
    }

    /// `G_d(n0)` estimated from a profile: the mean over 0.1–2.0 cycles/m of the Welch
    /// spectrum flattened by `(n / n0)²`.
    fn estimated_reference_psd(samples: &[f64], spacing: f64) -> f64 {
        let spectrum = welch(samples, samples, spacing, 512);
        let flattened: Vec<f64> = spectrum
            .iter()
            .filter(|(n, ..)| (0.1..=2.0).contains(n))
            .map(|(n, g, ..)| g * (n / REFERENCE_SPATIAL_FREQUENCY).powi(2))
            .collect();
        flattened.iter().sum::<f64>() / flattened.len() as f64
    }

    #[test]
    fn class_reference_values_follow_iso_8608() {
        let expected = [16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0];
        for (class, value) in RoadClass::ALL.iter().zip(expected) {
            assert_eq!(class.reference_psd(), value * 1e-6);
        }
        assert_eq!(RoadClass::from_letter('e'), Some(RoadClass::E));
        assert_eq!(RoadClass::from_letter('Z'), None);
        assert_eq!(RoadClass::H.letter(), 'H');
        assert!((displacement_psd(RoadClass::C, 0.2) - 64e-6).abs() < 1e-18);
    }

    #[test]
    fn generated_spectrum_matches_the_class_within_ten_percent_for_c_and_e() {
        for (class, seed) in [(RoadClass::C, 1), (RoadClass::E, 1), (RoadClass::E, 2)] {
            let road = RoadProfile::generate(class, 300.0, 2.0, seed).expect("valid");
            let samples = road.sample_grid(3000, 0.0).expect("fine grid");
            for track in [&samples.left, &samples.right] {
                let estimate = estimated_reference_psd(track, samples.spacing);
                let ratio = estimate / class.reference_psd();
                assert!((ratio - 1.0).abs() < 0.10, "{class:?} seed {seed}: ratio {ratio}");
            }
        }
    }

    #[test]
    fn the_variance_is_the_band_integral_of_the_spectrum() {
        // Σ A_i²/2 over the grid's full period equals ∫ G_d dn ≈ Σ G_d(n_i) Δn exactly for a
        // periodic sum of cosines with the left track's deterministic amplitudes.
        let road = RoadProfile::generate(RoadClass::D, 200.0, 2.0, 5).expect("valid");
        let samples = road.sample_grid(4096, 0.0).expect("fine grid");
        let variance = samples.left.iter().map(|z| z * z).sum::<f64>() / samples.left.len() as f64;
        let expected: f64 = (3..=566).map(|i| displacement_psd(RoadClass::D, i as f64 / 200.0) / 200.0).sum();
        assert_eq!(road.component_count(), 564);
        assert!((variance / expected - 1.0).abs() < 1e-10);
    }

    #[test]
    fn grid_samples_equal_the_direct_sum_and_are_periodic() {
        let road = RoadProfile::generate(RoadClass::E, 50.0, 2.0, 9).expect("valid");
        let samples = road.sample_grid(1000, -3.7).expect("fine grid");
        for j in (0..1000).step_by(37) {
            let x = -3.7 + j as f64 * samples.spacing;
            let direct = road.elevation(x);
            assert!((samples.left[j] - direct[0]).abs() < 1e-12);
            assert!((samples.right[j] - direct[1]).abs() < 1e-12);
            // Slope against a central difference of the direct sum.
            let h = 1e-5;
            let slope = (road.elevation(x + h)[0] - road.elevation(x - h)[0]) / (2.0 * h);
            assert!((samples.left_slope[j] - slope).abs() < 1e-6);
            let periodic = road.elevation(x + 50.0);
            assert!((periodic[1] - direct[1]).abs() < 1e-12);
        }
    }

    #[test]
    fn coherency_closed_form_and_its_estimate_from_generated_tracks() {
        assert_eq!(track_coherency(0.0, 2.0), 1.0);
        let at_one = track_coherency(1.0 / (std::f64::consts::TAU * 2.0), 2.0);
        assert!((at_one - 0.601_907_230_197_234_6).abs() < 2e-7);
        assert_eq!(track_coherency(0.3, 0.0), 1.0);
        // Estimate from a long road: Welch cross-spectrum over auto-spectra, averaged in
        // bands, against the model averaged over the same bins.
        let road = RoadProfile::generate(RoadClass::D, 3000.0, 2.0, 3).expect("valid");
        let samples = road.sample_grid(30_000, 0.0).expect("fine grid");
        let spectrum = welch(&samples.left, &samples.right, samples.spacing, 1024);
        for (low, high) in [(0.03, 0.06), (0.08, 0.15), (0.2, 0.4), (0.8, 1.6)] {
            let bins: Vec<_> = spectrum.iter().filter(|(n, ..)| (low..high).contains(n)).collect();
            let estimate = bins.iter().map(|(_, gl, gr, cross)| cross / (gl * gr).sqrt()).sum::<f64>()
                / bins.len() as f64;
            let model = bins.iter().map(|(n, ..)| track_coherency(*n, 2.0)).sum::<f64>() / bins.len() as f64;
            assert!((estimate - model).abs() < 0.1, "band {low}-{high}: estimate {estimate}, model {model}");
        }
    }

    #[test]
    fn same_seed_same_profile_other_seed_other_profile() {
        let a = RoadProfile::generate(RoadClass::E, 300.0, 2.0, 1).expect("valid");
        let b = RoadProfile::generate(RoadClass::E, 300.0, 2.0, 1).expect("valid");
        let c = RoadProfile::generate(RoadClass::E, 300.0, 2.0, 2).expect("valid");
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn band_edges_and_invalid_arguments() {
        let road = RoadProfile::generate(RoadClass::C, 300.0, 2.0, 1).expect("valid");
        let (low, high) = road.frequency_band();
        assert!((low - 4.0 / 300.0).abs() < 1e-15);
        assert!((high - 2.83).abs() < 1e-12);
        assert_eq!(road.component_count(), 846);
        assert!(RoadProfile::generate(RoadClass::C, 0.2, 2.0, 1).is_err());
        assert!(RoadProfile::generate(RoadClass::C, f64::NAN, 2.0, 1).is_err());
        assert!(RoadProfile::generate(RoadClass::C, 100.0, -1.0, 1).is_err());
        assert!(road.sample_grid(1698, 0.0).is_err());
        assert!(road.sample_grid(1699, 0.0).is_ok());
        assert!(road.sample_grid(2000, f64::INFINITY).is_err());
    }
}
