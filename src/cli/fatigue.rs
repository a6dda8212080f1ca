//! `stow fatigue`, `stow rainflow` and `stow material`.

use serde_json::{Map, Value as Json, json};
use std::fmt::Write as _;

use super::render::{print_diagnostics, print_stdout, print_stdout_with};
use super::run::{Prepared, RunArgs, execute, prepare, sig, table};
use super::{Context, Error};
use crate::fatigue::{self, CountingMethod, RainflowOptions, RangeHistogram, Residue, StrainLife};
use crate::run::RunRecord;
use crate::run::fatigue::BlockResult;

/// `stow fatigue FILE`: runs the scenario and evaluates every fatigue block.
pub fn fatigue(cx: &Context, args: &RunArgs, json_out: bool) -> Result<(), Error> {
    let (_, results) = run_fatigue(cx, args)?;
    if json_out {
        print_stdout(&(serde_json::to_string_pretty(&fatigue_json(&results)).unwrap_or_default() + "\n"))?;
    } else {
        print_stdout(&fatigue_text(&results))?;
    }
    Ok(())
}

/// Prepares and runs the scenario of `args`, then evaluates its fatigue blocks (for `stow
/// fatigue` and `stow plot fatigue`). Diagnostics are printed.
pub fn run_fatigue(cx: &Context, args: &RunArgs) -> Result<(Prepared, Vec<BlockResult>), Error> {
    let prepared = prepare(cx, args)?;
    let lowered = &prepared.inner.lowered;
    if lowered.fatigue.is_empty() {
        return Err(Error::NoFatigueBlock(args.file.clone()));
    }
    let params = lowered.system.default_params();
    // Fatigue needs the reversals, not the samples.
    let record = execute(cx, &prepared, args, &params, true, false)?;
    let results = evaluate_fatigue(cx, &prepared, &record, &params)?;
    Ok((prepared, results))
}

/// The fatigue blocks of a run evaluated; a failure is printed as a located diagnostic.
pub fn evaluate_fatigue(
    cx: &Context,
    prepared: &Prepared,
    record: &RunRecord,
    params: &[f64],
) -> Result<Vec<BlockResult>, Error> {
    crate::pipeline::fatigue(&prepared.inner, record, params).map_err(|d| {
        print_diagnostics(cx, &prepared.sources, &[*d]);
        Error::Model
    })
}

/// `stow rainflow --json`: `{"cycles": [[range, mean, count, start, end], ...], "total": {...}}`.
#[derive(serde::Serialize)]
struct RainflowJson<'a> {
    cycles: CycleRows<'a>,
    total: Total,
}

#[derive(serde::Serialize)]
struct Total {
    count: f64,
    pseudo_damage_m5: f64,
}

/// The cycles, each as the array `[range, mean, count, start_index, end_index]`.
struct CycleRows<'a>(&'a [fatigue::Cycle]);

impl serde::Serialize for CycleRows<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        let mut seq = serializer.serialize_seq(Some(self.0.len()))?;
        for c in self.0 {
            seq.serialize_element(&(c.range, c.mean, c.count, c.start_index, c.end_index))?;
        }
        seq.end()
    }
}

/// The fatigue results as JSON: `{"fatigue": {BLOCK: {"critical", "cases": {CASE: {...}}}}}`.
pub fn fatigue_json(results: &[BlockResult]) -> Json {
    let mut blocks = Map::new();
    for b in results {
        let mut cases = Map::new();
        for c in &b.cases {
            cases.insert(
                c.name.clone(),
                json!({
                    "damage": c.damage,
                    "life": finite_or_null(c.life),
                    "life_safety": c.life_safety.map(|(lo, hi)| json!([finite_or_null(lo), finite_or_null(hi)])),
                    "change_pct": c.change_pct,
                    "cycles": c.cycles,
                    "by_location": b.locations.iter().zip(&c.by_location).map(|(l, d)| (l.clone(), json!(d))).collect::<Map<String, Json>>(),
                }),
            );
        }
        let kind = if b.miner { "miner" } else { "pseudo_damage" };
        blocks.insert(
            b.name.clone(),
            json!({"critical": b.critical, "material": b.material, "damage": kind, "cases": cases}),
        );
    }
    json!({ "fatigue": blocks })
}

fn finite_or_null(v: f64) -> Json {
    if v.is_finite() { json!(v) } else { Json::Null }
}

/// The fatigue results as a table per block.
pub fn fatigue_text(results: &[BlockResult]) -> String {
    let mut out = String::new();
    for b in results {
        let material = b.material.as_deref().map_or(String::new(), |m| format!(", {m}"));
        let _ = writeln!(out, "fatigue {}{material}: critical location `{}`\n", b.name, b.critical);
        let damage = if b.miner { "damage / duty cycle" } else { "pseudo-damage Σn·ΔS^m / duty cycle" };
        let mut rows = vec![vec![
            "case".to_string(),
            damage.into(),
            "life [duty cycles]".into(),
            "life with safety".into(),
            "change".into(),
        ]];
        for c in &b.cases {
            rows.push(vec![
                c.name.clone(),
                sig(c.damage),
                life_text(c.life),
                c.life_safety
                    .map_or("-".into(), |(lo, hi)| format!("{} .. {}", life_text(lo), life_text(hi))),
                c.change_pct.map_or("-".into(), |p| format!("{p:+.0}%")),
            ]);
        }
        out.push_str(&table(&rows));
        out.push('\n');
        if b.locations.len() > 1 {
            let mut header = vec!["damage / duty cycle at".to_string()];
            header.extend(b.cases.iter().map(|c| c.name.clone()));
            let mut rows = vec![header];
            for (l, location) in b.locations.iter().enumerate() {
                let mut row = vec![location.clone()];
                row.extend(b.cases.iter().map(|c| sig(c.by_location[l])));
                rows.push(row);
            }
            out.push_str(&table(&rows));
            out.push('\n');
        }
    }
    out
}

fn life_text(v: f64) -> String {
    if v.is_infinite() {
        "infinite".into()
    } else if v.is_nan() {
        // A pseudo-damage has no life.
        "-".into()
    } else if v != 0.0 && !(1e-3..1e9).contains(&v.abs()) {
        crate::diag::approx(v)
    } else {
        format!("{v:.3}")
    }
}

/// The options of `stow rainflow`.
#[derive(Debug, Clone, clap::Args)]
pub struct RainflowArgs {
    /// A CSV file with a header row (at most 1 GiB, each line at most 1 MiB).
    pub file: std::path::PathBuf,
    /// The column to count.
    #[arg(long)]
    pub column: String,
    /// Print the cycles and totals as JSON.
    #[arg(long)]
    pub json: bool,
    /// Bins of the range histogram, 1 to 10,000.
    #[arg(long, default_value_t = 10)]
    pub bins: usize,
    /// The counting method.
    #[arg(long, value_enum, default_value_t = MethodChoice::ThreePoint)]
    pub method: MethodChoice,
    /// What to do with the residue.
    #[arg(long, value_enum, default_value_t = ResidueChoice::Half)]
    pub residue: ResidueChoice,
    /// Drop excursions smaller than this (in the column's units).
    #[arg(long, default_value_t = 0.0)]
    pub hysteresis: f64,
}

/// Rainflow counting method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodChoice {
    /// ASTM E1049-85 three-point counting with half cycles.
    ThreePoint,
    /// Four-point counting.
    FourPoint,
}

/// Residue treatment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ResidueChoice {
    /// Half cycles (ASTM).
    Half,
    /// Treat the history as repeating (ASTM §5.4.5).
    Repeat,
    /// Drop it.
    Discard,
}

/// The counting options the flags ask for.
pub fn rainflow_options(method: MethodChoice, residue: ResidueChoice, hysteresis: f64) -> RainflowOptions {
    RainflowOptions {
        method: match method {
            MethodChoice::ThreePoint => CountingMethod::ThreePoint,
            MethodChoice::FourPoint => CountingMethod::FourPoint,
        },
        residue: match residue {
            ResidueChoice::Half => Residue::Half,
            ResidueChoice::Repeat => Residue::Repeat,
            ResidueChoice::Discard => Residue::Discard,
        },
        hysteresis,
    }
}

/// The most bins of `stow rainflow`'s range histogram.
pub const MAX_BINS: usize = 10_000;

/// `stow rainflow FILE.csv --column NAME`.
pub fn rainflow(args: &RainflowArgs) -> Result<(), Error> {
    if args.bins == 0 || args.bins > MAX_BINS {
        return Err(Error::RainflowBins(args.bins));
    }
    super::check::readable(&args.file)?;
    let values = super::data::read_column(&args.file, &args.column)?;
    let options = rainflow_options(args.method, args.residue, args.hysteresis);
    let cycles_error = |e: &dyn std::fmt::Display| Error::ColumnCycles {
        file: args.file.clone(),
        column: args.column.clone(),
        reason: e.to_string(),
    };
    let cycles = fatigue::rainflow(&values, &options).map_err(|e| cycles_error(&e))?;
    let count = fatigue::total_count(&cycles);
    let pseudo = fatigue::pseudo_damage(&cycles, 5.0).map_err(|e| cycles_error(&e))?;
    if args.json {
        // Streamed: a million cycles are written as they are serialised, with no tree of
        // values in between (the bytes are `json!`'s, which built one).
        let doc =
            RainflowJson { cycles: CycleRows(&cycles), total: Total { count, pseudo_damage_m5: pseudo } };
        print_stdout_with(|out| serde_json::to_writer(&mut *out, &doc).map_err(std::io::Error::other))?;
        return Ok(());
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} samples of `{}`: {} cycles ({} full, {} half), Σ n·ΔS^5 = {}",
        values.len(),
        args.column,
        count,
        cycles.iter().filter(|c| c.count == 1.0).count(),
        cycles.iter().filter(|c| c.count != 1.0).count(),
        sig(pseudo)
    );
    let max_range = cycles.iter().map(|c| c.range).fold(0.0, f64::max);
    if max_range > 0.0 {
        match RangeHistogram::uniform(args.bins, max_range, &cycles) {
            Ok(h) => {
                let mut rows = vec![vec!["range from".to_string(), "to".into(), "cycles".into()]];
                let edges = h.bins().edges();
                for (i, n) in h.counts().iter().enumerate() {
                    rows.push(vec![sig(edges[i]), sig(edges[i + 1]), format!("{n}")]);
                }
                out.push('\n');
                out.push_str(&table(&rows));
            }
            Err(e) => return Err(Error::Usage(e.to_string())),
        }
    }
    print_stdout(&out)?;
    Ok(())
}

/// `stow material 'steel_uml(uts = 300 MPa)'`.
pub fn material(
    cx: &Context,
    text: &str,
    strain_amplitude: Option<f64>,
    swt: Option<&str>,
    json_out: bool,
) -> Result<(), Error> {
    let mut loader = super::fs::FsLoader::new(cx.stdlib.clone());
    let m = crate::sema::material_constants(text, &mut loader).map_err(|rendered| {
        // The material's diagnostics, rendered by the checker.
        {
            use std::io::Write as _;
            let _ = write!(std::io::stderr(), "{rendered}");
        }
        Error::Model
    })?;
    let curve = StrainLife::new(&m)
        .map_err(|e| Error::MaterialCurve { material: text.to_string(), reason: e.to_string() })?;
    let swt_value = swt
        .map(|s| crate::sema::constant(s, crate::units::Dim::STRESS))
        .transpose()
        .map_err(Error::SwtNotAStress)?;
    // An amplitude is a size: a negative or NaN one is a mistake, not an infinite life; and it
    // is a fraction, so 1 or more (100 % strain) is a percentage or a microstrain mistyped.
    if let Some(ea) = strain_amplitude
        && !(0.0..1.0).contains(&ea)
    {
        return Err(Error::StrainAmplitude(ea));
    }
    if let Some(p) = swt_value
        && (p.is_nan() || p < 0.0)
    {
        return Err(Error::SwtNegative(p));
    }
    let life_at_strain = strain_amplitude.map(|ea| curve.life_from_strain_amplitude(ea));
    let life_at_swt = swt_value.map(|p| curve.life_swt(p, 1.0));
    if json_out {
        let doc = json!({
            "material": text,
            "modulus": m.modulus, "sigma_f": m.sigma_f, "b": m.b, "eps_f": m.eps_f, "c": m.c,
            "k_cyclic": m.k_cyclic, "n_cyclic": m.n_cyclic, "endurance": m.endurance,
            "life_at_strain_amplitude": life_at_strain.map(finite_or_null),
            "life_at_swt": life_at_swt.map(finite_or_null),
        });
        print_stdout(&(serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n"))?;
        return Ok(());
    }
    let mut out = format!("{text}\n\n");
    let rows = vec![
        vec!["E".to_string(), format!("{} MPa", sig(m.modulus / 1e6)), "Young's modulus".into()],
        vec![
            "sigma_f".into(),
            format!("{} MPa", sig(m.sigma_f / 1e6)),
            "fatigue strength coefficient σ'f".into(),
        ],
        vec!["b".into(), sig(m.b), "fatigue strength exponent".into()],
        vec!["eps_f".into(), sig(m.eps_f), "fatigue ductility coefficient ε'f".into()],
        vec!["c".into(), sig(m.c), "fatigue ductility exponent".into()],
        vec![
            "k_cyclic".into(),
            format!("{} MPa", sig(m.k_cyclic / 1e6)),
            "cyclic strength coefficient K'".into(),
        ],
        vec!["n_cyclic".into(), sig(m.n_cyclic), "cyclic hardening exponent n'".into()],
        vec!["endurance".into(), format!("{} cycles", sig(m.endurance)), "endurance life N_D".into()],
    ];
    out.push_str(&table(&rows));
    // Below one reversal the curve is past the fracture of a single loading: no life to read.
    let beyond = |n: f64| {
        if n < 0.5 { " (less than one reversal: the part breaks at the first loading)" } else { "" }
    };
    if let (Some(ea), Some(n)) = (strain_amplitude, life_at_strain) {
        let _ = writeln!(
            out,
            "\nat a strain amplitude of {}: N = {} cycles{}",
            crate::diag::number(ea),
            life_text(n),
            beyond(n)
        );
    }
    if let (Some(p), Some(n)) = (swt_value, life_at_swt) {
        let _ = writeln!(
            out,
            "\nat σmax·εa = {} MPa (SWT): N = {} cycles{}",
            sig(p / 1e6),
            life_text(n),
            beyond(n)
        );
    }
    print_stdout(&out)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The streamed document is the bytes the tree of values gave, odd numbers included.
    #[test]
    fn the_streamed_rainflow_json_is_the_tree_of_values() {
        let cycle = |range: f64, mean: f64, count: f64, start_index, end_index| fatigue::Cycle {
            range,
            mean,
            count,
            start_index,
            end_index,
        };
        let cycles =
            [cycle(1.5, -0.0, 1.0, 0, 3), cycle(1e300, 2.5e-320, 0.5, 7, 2), cycle(0.1, -3.25, 0.5, 9, 10)];
        for (count, pseudo) in [(2.0, 7.5e12), (0.0, f64::INFINITY), (-0.0, f64::NAN)] {
            let doc =
                RainflowJson { cycles: CycleRows(&cycles), total: Total { count, pseudo_damage_m5: pseudo } };
            let list: Vec<Json> = cycles
                .iter()
                .map(|c| json!([c.range, c.mean, c.count, c.start_index, c.end_index]))
                .collect();
            let tree = json!({"cycles": list, "total": {"count": count, "pseudo_damage_m5": pseudo}});
            assert_eq!(serde_json::to_string(&doc).unwrap(), serde_json::to_string(&tree).unwrap());
        }
    }
}
