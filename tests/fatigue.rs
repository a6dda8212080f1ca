//! Integration tests of the fatigue module: published cases from the Python `rainflow`
//! package, and property tests (invariants of counting and damage).

use std::collections::{BTreeMap, VecDeque};
use std::sync::OnceLock;

use approx::assert_relative_eq;
use proptest::prelude::*;
use stow::fatigue::{
    CountingMethod, Cycle, DamageModel, Knee, LocalStrainMethod, Material, MeanStressCorrection, Method,
    Miner, Neuber, NotchRule, RainflowCounter, RainflowOptions, RangeHistogram, Residue, SnCurve, StrainLife,
    masing_strain_range, notch_cycles, rainflow, rainflow_into, rainflow_of_reversals, reversals,
};

const MPA: f64 = 1e6;

fn options(method: CountingMethod, residue: Residue) -> RainflowOptions {
    RainflowOptions { method, residue, hysteresis: 0.0 }
}

fn tuples(cycles: &[Cycle]) -> Vec<(f64, f64, f64, usize, usize)> {
    cycles.iter().map(|c| (c.range, c.mean, c.count, c.start_index, c.end_index)).collect()
}

// ---------------------------------------------------------------------------------
// Published cases: iamlikeme/rainflow tests/test_rainflow.py (rainflow 3.x).
// ---------------------------------------------------------------------------------

const TEST_CASE_2: [f64; 23] = [
    -1.5, 1.0, -3.0, 10.0, -1.0, 3.0, -8.0, 4.0, -2.0, 6.0, -1.0, -4.0, -8.0, 2.0, 1.0, -5.0, 0.0, 2.5, -4.0,
    1.0, 0.0, 2.0, -0.5,
];

#[test]
fn package_test_case_2_cycles_in_order() {
    let expected = vec![
        (2.5, -0.25, 0.5, 0, 1),
        (4.0, -1.00, 0.5, 1, 2),
        (4.0, 1.00, 1.0, 4, 5),
        (13.0, 3.50, 0.5, 2, 3),
        (6.0, 1.00, 1.0, 7, 8),
        (14.0, -1.00, 1.0, 6, 9),
        (7.0, -1.50, 1.0, 13, 15),
        (1.0, 0.50, 1.0, 19, 20),
        (18.0, 1.00, 0.5, 3, 12),
        (10.5, -2.75, 0.5, 12, 17),
        (6.5, -0.75, 0.5, 17, 18),
        (6.0, -1.00, 0.5, 18, 21),
        (2.5, 0.75, 0.5, 21, 22),
    ];
    let cycles = rainflow(&TEST_CASE_2, &RainflowOptions::default()).unwrap();
    assert_eq!(tuples(&cycles), expected);
}

#[test]
fn package_test_case_2_counts_and_doubled_samples() {
    // count_cycles(series) and test_count_cycles_series_with_zero_derivatives: every
    // sample repeated twice gives the same counts.
    let expected: Vec<(f64, f64)> = vec![
        (1.0, 1.0),
        (2.5, 1.0),
        (4.0, 1.5),
        (6.0, 1.5),
        (6.5, 0.5),
        (7.0, 1.0),
        (10.5, 0.5),
        (13.0, 0.5),
        (14.0, 1.0),
        (18.0, 0.5),
    ];
    let doubled: Vec<f64> = TEST_CASE_2.iter().flat_map(|&x| [x, x]).collect();
    for signal in [TEST_CASE_2.to_vec(), doubled] {
        let mut counts: BTreeMap<u64, f64> = BTreeMap::new();
        for cycle in rainflow(&signal, &RainflowOptions::default()).unwrap() {
            *counts.entry(cycle.range.to_bits()).or_default() += cycle.count;
        }
        let found: Vec<(f64, f64)> =
            counts.into_iter().map(|(bits, count)| (f64::from_bits(bits), count)).collect();
        assert_eq!(found, expected);
    }
}

fn test_case_3() -> Vec<f64> {
    (0..1001)
        .map(|i| {
            let i = i as f64;
            0.8 * (0.01 * std::f64::consts::PI * i).sin() + 0.2 * (0.032 * std::f64::consts::PI * i).sin()
        })
        .collect()
}

#[test]
fn package_test_case_3_cycles_in_order() {
    // Approximate in range and mean (the package compares with pytest.approx), exact in
    // count and indices.
    let expected = [
        (0.09020631993390904, 0.638796382297327, 1.0, 26, 45),
        (0.7841230166856958, 0.3920615083428479, 0.5, 0, 70),
        (0.02555985050659182, -0.556567582861063, 1.0, 122, 134),
        (1.6512875405599494, -0.04152075359427887, 0.5, 70, 166),
        (1.7986374238678868, 0.03215418805968978, 0.5, 166, 261),
        (1.906532656127566, -0.02179342807014989, 0.5, 261, 357),
        (1.9722034009805518, 0.011041944356343036, 0.5, 357, 452),
        (0.025559850506592485, 0.5565675828610637, 1.0, 866, 878),
        (0.09020631993390937, -0.6387963822973273, 1.0, 955, 974),
        (1.9942872896932382, -5.551115123125783e-17, 0.5, 452, 548),
        (1.9722034009805514, -0.01104194435634337, 0.5, 548, 643),
        (1.906532656127565, 0.021793428070149834, 0.5, 643, 739),
        (1.7986374238678864, -0.032154188059689504, 0.5, 739, 834),
        (1.6512875405599488, 0.04152075359427937, 0.5, 834, 930),
        (0.7841230166856932, -0.39206150834284836, 0.5, 930, 1000),
    ];
    let cycles = rainflow(&test_case_3(), &RainflowOptions::default()).unwrap();
    assert_eq!(cycles.len(), expected.len());
    for (cycle, &(range, mean, count, start, end)) in cycles.iter().zip(&expected) {
        assert_relative_eq!(cycle.range, range, max_relative = 1e-12);
        assert!((cycle.mean - mean).abs() < 1e-12, "{} vs {mean}", cycle.mean);
        assert_eq!((cycle.count, cycle.start_index, cycle.end_index), (count, start, end));
    }
}

#[test]
fn package_test_case_3_binsize_histogram() {
    // test_count_cycles_binsize_case_3: bins of 0.2 up to 2.0, keyed by upper edge.
    let cycles = rainflow(&test_case_3(), &RainflowOptions::default()).unwrap();
    let histogram = RangeHistogram::uniform(10, 2.0, &cycles).unwrap();
    assert_eq!(histogram.counts(), &[4.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 2.0, 2.5]);
}

// ---------------------------------------------------------------------------------
// An independent transcription of the Python package's extract_cycles, as an oracle.
// ---------------------------------------------------------------------------------

/// The package's `reversals` (rainflow 3.x), including its quirk for two samples.
fn package_reversals(series: &[f64]) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    if series.len() < 2 {
        return out;
    }
    let (mut x, mut d_last) = (series[1], series[1] - series[0]);
    out.push((0, series[0]));
    for (index, &x_next) in series.iter().enumerate().skip(2) {
        if x_next == x {
            continue;
        }
        let d_next = x_next - x;
        if d_last * d_next < 0.0 {
            out.push((index - 1, x));
        }
        x = x_next;
        d_last = d_next;
    }
    if series.len() > 2 {
        out.push((series.len() - 1, series[series.len() - 1]));
    }
    out
}

/// The package's `extract_cycles`.
fn package_extract_cycles(series: &[f64]) -> Vec<(f64, f64, f64, usize, usize)> {
    let format = |a: (usize, f64), b: (usize, f64), count: f64| {
        ((a.1 - b.1).abs(), 0.5 * (a.1 + b.1), count, a.0, b.0)
    };
    let mut points: VecDeque<(usize, f64)> = VecDeque::new();
    let mut out = Vec::new();
    for point in package_reversals(series) {
        points.push_back(point);
        while points.len() >= 3 {
            let n = points.len();
            let (x1, x2, x3) = (points[n - 3].1, points[n - 2].1, points[n - 1].1);
            if (x3 - x2).abs() < (x2 - x1).abs() {
                break;
            } else if n == 3 {
                out.push(format(points[0], points[1], 0.5));
                points.pop_front();
            } else {
                out.push(format(points[n - 3], points[n - 2], 1.0));
                let last = points.pop_back().unwrap();
                points.pop_back();
                points.pop_back();
                points.push_back(last);
            }
        }
    }
    while points.len() > 1 {
        out.push(format(points[0], points[1], 0.5));
        points.pop_front();
    }
    out
}

/// Signals with ties and plateaus: small integers.
fn integer_signal(max_len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec((-5i32..=5).prop_map(f64::from), 0..max_len)
}

/// Signals with distinct values almost surely.
fn real_signal(max_len: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1000.0f64..1000.0, 0..max_len)
}

/// Whether the package's degenerate cases apply (two samples, or no movement).
fn is_degenerate(signal: &[f64]) -> bool {
    signal.len() == 2 || signal.windows(2).all(|w| w[0] == w[1])
}

/// Count-weighted (range, mean) histogram, keys exact.
fn weighted(cycles: &[Cycle]) -> BTreeMap<(u64, u64), f64> {
    let mut map = BTreeMap::new();
    for cycle in cycles {
        // Normalise −0.0 so that equal means share a key.
        let mean = cycle.mean + 0.0;
        *map.entry((cycle.range.to_bits(), mean.to_bits())).or_default() += cycle.count;
    }
    map
}

fn full_cycles(cycles: &[Cycle]) -> Vec<Cycle> {
    cycles.iter().copied().filter(|c| c.count == 1.0).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn three_point_equals_the_package(signal in prop::collection::vec((-5i32..=5).prop_map(f64::from), 3..40)) {
        prop_assume!(!is_degenerate(&signal));
        let cycles = rainflow(&signal, &RainflowOptions::default()).unwrap();
        prop_assert_eq!(tuples(&cycles), package_extract_cycles(&signal));
    }

    #[test]
    fn three_point_equals_the_package_on_real_values(signal in prop::collection::vec(-1000.0f64..1000.0, 3..200)) {
        prop_assume!(!is_degenerate(&signal));
        let cycles = rainflow(&signal, &RainflowOptions::default()).unwrap();
        prop_assert_eq!(tuples(&cycles), package_extract_cycles(&signal));
    }

    #[test]
    fn half_counts_every_reversal_range_once(
        signal in integer_signal(60),
        gate in prop_oneof![Just(0.0), 0.5f64..4.0],
        four_point in any::<bool>(),
    ) {
        let method = if four_point { CountingMethod::FourPoint } else { CountingMethod::ThreePoint };
        let opts = RainflowOptions { method, residue: Residue::Half, hysteresis: gate };
        let n_reversals = reversals(&signal, gate).unwrap().len();
        let total: f64 = rainflow(&signal, &opts).unwrap().iter().map(|c| 2.0 * c.count).sum();
        prop_assert_eq!(total, n_reversals.saturating_sub(1) as f64);
    }

    #[test]
    fn repeat_gives_only_full_cycles_of_the_closed_sequence(
        signal in integer_signal(60),
        four_point in any::<bool>(),
    ) {
        let method = if four_point { CountingMethod::FourPoint } else { CountingMethod::ThreePoint };
        let cycles = rainflow(&signal, &options(method, Residue::Repeat)).unwrap();
        prop_assert!(cycles.iter().all(|c| c.count == 1.0));
        // Counting the history twice over, the second pass holds exactly these cycles.
        let twice: Vec<f64> = signal.iter().chain(&signal).copied().collect();
        let once = weighted(&cycles);
        let mut doubled = weighted(&rainflow(&twice, &options(method, Residue::Repeat)).unwrap());
        for value in doubled.values_mut() {
            *value /= 2.0;
        }
        prop_assert_eq!(once, doubled);
    }

    #[test]
    fn shifting_shifts_means_and_keeps_ranges(signal in integer_signal(60), shift in -8i32..8) {
        // Integer values and shifts: all arithmetic is exact.
        let shifted: Vec<f64> = signal.iter().map(|x| x + f64::from(shift)).collect();
        let a = rainflow(&signal, &RainflowOptions::default()).unwrap();
        let b = rainflow(&shifted, &RainflowOptions::default()).unwrap();
        prop_assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            prop_assert_eq!(x.range, y.range);
            prop_assert_eq!(x.mean + f64::from(shift), y.mean);
            prop_assert_eq!((x.count, x.start_index, x.end_index), (y.count, y.start_index, y.end_index));
        }
    }

    #[test]
    fn scaling_scales_ranges_and_means(signal in real_signal(100), scale in 0.01f64..100.0) {
        let scaled: Vec<f64> = signal.iter().map(|x| x * scale).collect();
        let a = rainflow(&signal, &RainflowOptions::default()).unwrap();
        let b = rainflow(&scaled, &RainflowOptions::default()).unwrap();
        prop_assert_eq!(a.len(), b.len());
        for (x, y) in a.iter().zip(&b) {
            // Values up to 1000·scale: a few roundings of that size at most.
            prop_assert!((x.range * scale - y.range).abs() <= 1e-9 * scale);
            prop_assert!((x.mean * scale - y.mean).abs() <= 1e-9 * scale);
            prop_assert_eq!((x.count, x.start_index, x.end_index), (y.count, y.start_index, y.end_index));
        }
    }

    #[test]
    fn four_point_closes_the_three_point_full_cycles(signal in real_signal(300)) {
        // Distinct values: the closed cycles are identical, in order, indices included.
        let three = rainflow(&signal, &options(CountingMethod::ThreePoint, Residue::Discard)).unwrap();
        let four = rainflow(&signal, &options(CountingMethod::FourPoint, Residue::Discard)).unwrap();
        prop_assert_eq!(three, four);
    }

    #[test]
    fn four_and_three_point_weigh_ranges_alike_with_ties(signal in integer_signal(60)) {
        // With ties the four-point method may close a loop the three-point method counts
        // as two halves of the same range and mean; the weighted histograms agree.
        for residue in [Residue::Half, Residue::Repeat] {
            let three = rainflow(&signal, &options(CountingMethod::ThreePoint, residue)).unwrap();
            let four = rainflow(&signal, &options(CountingMethod::FourPoint, residue)).unwrap();
            prop_assert_eq!(weighted(&three), weighted(&four));
        }
        // Every full cycle of the three-point method is a full cycle of the four-point one.
        let three = full_cycles(&rainflow(&signal, &options(CountingMethod::ThreePoint, Residue::Half)).unwrap());
        let four = weighted(&full_cycles(&rainflow(&signal, &options(CountingMethod::FourPoint, Residue::Half)).unwrap()));
        for (key, count) in weighted(&three) {
            prop_assert!(four.get(&key).copied().unwrap_or(0.0) >= count);
        }
    }

    #[test]
    fn streaming_in_random_chunks_equals_one_call(
        signal in real_signal(300),
        chunk in 1usize..50,
        four_point in any::<bool>(),
        residue in prop_oneof![Just(Residue::Half), Just(Residue::Repeat), Just(Residue::Discard)],
    ) {
        let method = if four_point { CountingMethod::FourPoint } else { CountingMethod::ThreePoint };
        let opts = options(method, residue);
        let mut counter = RainflowCounter::new(&opts).unwrap();
        let mut found = Vec::new();
        let mut sink = |c: Cycle| found.push(c);
        for piece in signal.chunks(chunk) {
            counter.push_slice(piece, &mut sink).unwrap();
        }
        counter.finish(&mut sink);
        let whole = rainflow(&signal, &opts).unwrap();
        prop_assert_eq!(&found, &whole);
        // Counting the extracted reversals gives the same cycles too.
        let from_reversals = rainflow_of_reversals(&reversals(&signal, 0.0).unwrap(), &opts);
        prop_assert_eq!(&from_reversals, &whole);
        // And so does reusing a buffer.
        let mut reused = [whole.clone(), whole.clone()].concat();
        rainflow_into(&signal, &opts, &mut reused).unwrap();
        prop_assert_eq!(&reused, &whole);
    }
}

// ---------------------------------------------------------------------------------
// Damage properties.
// ---------------------------------------------------------------------------------

fn uml_300() -> Material {
    Material::steel_uml(300.0 * MPA, 210e9).unwrap()
}

/// A damage model with a name for messages, and whether damage is monotone in the
/// history's scale for it.
struct NamedModel {
    name: String,
    model: DamageModel,
    monotone_in_scale: bool,
}

/// Every method worth checking, prepared once (tables are built per model).
fn all_models() -> &'static Vec<NamedModel> {
    static MODELS: OnceLock<Vec<NamedModel>> = OnceLock::new();
    MODELS.get_or_init(|| {
        let material = uml_300();
        let mut models = Vec::new();
        for correction in
            [MeanStressCorrection::None, MeanStressCorrection::Morrow, MeanStressCorrection::Swt]
        {
            for local in [LocalStrainMethod::Hcm, LocalStrainMethod::PerCycleNeuber] {
                for miner in [Miner::Elementary, Miner::Original] {
                    let method = Method::StrainLife { correction, local, notch: NotchRule::Neuber };
                    models.push(NamedModel {
                        name: format!("{correction:?} {local:?} {miner:?}"),
                        model: DamageModel::new(&method, &material, miner).unwrap(),
                        // See `swt_with_hcm_can_fall_when_the_history_is_scaled_up`.
                        monotone_in_scale: !(correction == MeanStressCorrection::Swt
                            && local == LocalStrainMethod::Hcm),
                    });
                }
            }
        }
        let curve = SnCurve::new(100.0 * MPA, 2e6, 5.0, Knee::Slope(9.0)).unwrap();
        for miner in [Miner::Elementary, Miner::Original] {
            models.push(NamedModel {
                name: format!("stress-life {miner:?}"),
                model: DamageModel::new(&Method::StressLife { curve }, &material, miner).unwrap(),
                monotone_in_scale: true,
            });
        }
        models.push(NamedModel {
            name: "pseudo-damage".to_string(),
            model: DamageModel::new(&Method::PseudoDamage { exponent: 5.0 }, &material, Miner::Elementary)
                .unwrap(),
            monotone_in_scale: true,
        });
        models
    })
}

/// Elastic stress histories of up to ±800 MPa: elastic and plastic cycles.
fn stress_signal() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec((-800.0f64..800.0).prop_map(|x| x * MPA), 0..60)
}

fn residue_strategy() -> impl Strategy<Value = Residue> {
    prop_oneof![Just(Residue::Half), Just(Residue::Repeat), Just(Residue::Discard)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn damage_never_falls_when_the_history_is_scaled_up(
        signal in stress_signal(),
        scale in 1.0f64..3.0,
        residue in residue_strategy(),
        four_point in any::<bool>(),
    ) {
        let method = if four_point { CountingMethod::FourPoint } else { CountingMethod::ThreePoint };
        let opts = options(method, residue);
        let scaled: Vec<f64> = signal.iter().map(|x| x * scale).collect();
        for named in all_models().iter().filter(|named| named.monotone_in_scale) {
            let low = named.model.evaluate(&signal, &opts).unwrap().damage;
            let high = named.model.evaluate(&scaled, &opts).unwrap().damage;
            prop_assert!(
                high >= low * (1.0 - 1e-12),
                "{}: scale {} lowered the damage from {:e} to {:e}", named.name, scale, low, high
            );
        }
    }

    #[test]
    fn damage_is_invariant_to_repeating_samples(
        signal in stress_signal(),
        repeats in 1usize..4,
        residue in residue_strategy(),
    ) {
        let stretched: Vec<f64> = signal
            .iter()
            .flat_map(|&x| std::iter::repeat_n(x, repeats))
            .collect();
        let opts = options(CountingMethod::ThreePoint, residue);
        for named in all_models() {
            let a = named.model.evaluate(&signal, &opts).unwrap();
            let b = named.model.evaluate(&stretched, &opts).unwrap();
            prop_assert_eq!(a.damage, b.damage, "{}", named.name);
            prop_assert_eq!(a.cycle_count, b.cycle_count, "{}", named.name);
        }
    }

    #[test]
    fn hcm_closed_loops_are_masing_loops(signal in stress_signal(), residue in residue_strategy()) {
        // Every closed loop: Δσ·Δε = ΔS²/E (Neuber) and Δε on the Masing branch of Δσ
        // (Ramberg–Osgood closed form).
        let material = uml_300();
        let neuber = Neuber::new(&material).unwrap();
        let mut loops = Vec::new();
        notch_cycles(&signal, &neuber, LocalStrainMethod::Hcm, &options(CountingMethod::ThreePoint, residue), &mut |c| {
            if c.elastic.count == 1.0 {
                loops.push(c);
            }
        })
        .unwrap();
        for cycle in loops {
            let (stress_range, strain_range) = (cycle.local.stress_range(), cycle.local.strain_range());
            let elastic = cycle.elastic.range;
            prop_assert!(
                (stress_range * strain_range - elastic * elastic / material.modulus).abs()
                    <= 1e-8 * elastic * elastic / material.modulus
            );
            prop_assert!(
                (strain_range - masing_strain_range(&material, stress_range)).abs() <= 1e-8 * strain_range
            );
        }
    }

    #[test]
    fn hcm_repeated_history_closes_the_rainflow_repeat_cycles(signal in prop::collection::vec((-5i32..=5).prop_map(|x| f64::from(x) * 100.0 * MPA), 0..40)) {
        // The loops HCM closes in its second pass are the cycles of the history treated
        // as repeating (ASTM §5.4.5), as (range, mean).
        let neuber = Neuber::new(&uml_300()).unwrap();
        let repeat = options(CountingMethod::ThreePoint, Residue::Repeat);
        let mut hcm = Vec::new();
        notch_cycles(&signal, &neuber, LocalStrainMethod::Hcm, &repeat, &mut |c| hcm.push(c.elastic)).unwrap();
        prop_assert_eq!(weighted(&hcm), weighted(&rainflow(&signal, &repeat).unwrap()));
    }
}

#[test]
fn swt_with_hcm_can_fall_when_the_history_is_scaled_up() {
    // Found by `damage_never_falls_when_the_history_is_scaled_up`: a compressive history
    // whose small loop (−310 → −295 MPa elastic) hangs just above zero local stress after
    // the plastic unloading from −722 MPa. Scaled by 2.58, the unloading rebound grows
    // less than linearly (plasticity) while the descent to the loop grows linearly, so the
    // loop's σmax falls from +8 MPa to −65 MPa and SWT counts no damage. This is the
    // physics of SWT with material memory, not a solver fault; every other method is
    // monotone in the scale (checked above).
    let signal = [-722.515414, -194.327062, -310.160333, -295.179328, -498.564242].map(|x| x * MPA);
    let scaled = signal.map(|x| x * 2.582102514);
    let method = Method::StrainLife {
        correction: MeanStressCorrection::Swt,
        local: LocalStrainMethod::Hcm,
        notch: NotchRule::Neuber,
    };
    let model = DamageModel::new(&method, &uml_300(), Miner::Elementary).unwrap();
    let discard = options(CountingMethod::ThreePoint, Residue::Discard);
    let low = model.evaluate(&signal, &discard).unwrap();
    let high = model.evaluate(&scaled, &discard).unwrap();
    let loop_before = low.worst.unwrap().local.unwrap();
    assert!(loop_before.stress_max > 0.0 && low.damage > 0.0);
    assert_eq!(high.damage, 0.0);
    assert!(high.worst.is_none());
}

/// A material whose cyclic curve is compatible with its strain–life curve
/// (`n' = b/c`, `K' = σ'f / ε'f^(b/c)`): the two then describe the same stable loops.
fn compatible_material() -> Material {
    let uml = uml_300();
    let n_cyclic = uml.b / uml.c;
    Material { n_cyclic, k_cyclic: uml.sigma_f / uml.eps_f.powf(n_cyclic), ..uml }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn swt_equals_the_plain_curve_for_fully_reversed_cycles(amplitude in 10.0f64..2000.0) {
        // A fully reversed elastic history ±S: HCM loops sit on the cyclic curve with
        // zero mean, σmax = σa. With a compatible material σa = σ'f(2N)^b on the curve,
        // so σmax·εa equals the SWT curve exactly when εa equals the plain curve: the
        // lives agree. Morrow with zero mean is the plain curve by construction.
        let material = compatible_material();
        let signal: Vec<f64> = (0..41).map(|i| if i % 2 == 0 { amplitude * MPA } else { -amplitude * MPA }).collect();
        let repeat = options(CountingMethod::ThreePoint, Residue::Repeat);
        let evaluate = |correction| {
            let method = Method::StrainLife { correction, local: LocalStrainMethod::Hcm, notch: NotchRule::Neuber };
            DamageModel::new(&method, &material, Miner::Elementary).unwrap().evaluate(&signal, &repeat).unwrap().damage
        };
        let plain = evaluate(MeanStressCorrection::None);
        prop_assert!(plain > 0.0);
        prop_assert!((evaluate(MeanStressCorrection::Swt) - plain).abs() <= 1e-8 * plain);
        // Morrow's mean is zero only to rounding here, so it takes the general solve path
        // (within 1e-10 of Newton, as the plain curve's table is).
        prop_assert!((evaluate(MeanStressCorrection::Morrow) - plain).abs() <= 1e-9 * plain);
    }
}

#[test]
fn swt_life_of_a_compatible_material_on_its_cyclic_curve() {
    // The same identity checked point by point on the curves, without HCM.
    let material = compatible_material();
    let model = StrainLife::new(&material).unwrap();
    for k in 0..50 {
        let stress = (20.0 + 20.0 * k as f64) * MPA;
        let strain = stow::fatigue::cyclic_strain(&material, stress);
        let plain = model.life_from_strain_amplitude(strain);
        let swt = model.life_swt(stress, strain);
        assert_relative_eq!(swt, plain, max_relative = 1e-8);
    }
}
