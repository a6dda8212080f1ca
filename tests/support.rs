//! Helpers shared by the integration tests: a loader over a fixture folder, one call that
//! checks a file the way `stow check` does, and the text every diagnostic snapshot shows
//! (the source first, then the diagnostics, so a reviewer needs no other file).
//!
//! Nothing here decides what is right: the tests that use it do.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use stow::diag::{self, Diagnostic, Severity, SourceMap, Style};
use stow::sema::loader::embedded_stdlib;
use stow::sema::scenario::{MotionSpec, Scenario, Start, Until};
use stow::sema::{self, Checked, LoadError, Loader, MemoryLoader, Override, Purpose};

/// The crate's root folder, where `models/`, `stdlib/` and `tests/` are.
pub fn crate_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Serves model and data files from one folder (paths are taken relative to it), and the
/// stdlib embedded in the library, as the command line does with `FsLoader`.
#[derive(Debug)]
pub struct FolderLoader {
    folder: PathBuf,
}

impl FolderLoader {
    /// A loader over `folder`.
    pub fn new(folder: impl Into<PathBuf>) -> FolderLoader {
        FolderLoader { folder: folder.into() }
    }

    fn read(&self, path: &Path) -> Result<Vec<u8>, LoadError> {
        std::fs::read(self.folder.join(path)).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => LoadError::NotFound,
            _ => LoadError::Unreadable(e.to_string()),
        })
    }
}

impl Loader for FolderLoader {
    fn stdlib(&mut self, relative: &str) -> Option<Vec<u8>> {
        embedded_stdlib(relative).map(|t| t.as_bytes().to_vec())
    }

    fn model_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.read(path)
    }

    fn data_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.read(path)
    }

    fn data_file_exists(&mut self, path: &Path) -> Result<(), LoadError> {
        match std::fs::metadata(self.folder.join(path)) {
            Ok(m) if m.is_file() => Ok(()),
            Ok(_) => Err(LoadError::Unreadable("it is not a file".into())),
            Err(_) => Err(LoadError::NotFound),
        }
    }
}

/// What checking one file gave.
#[derive(Debug)]
pub struct Outcome {
    /// Every file the check read, for rendering.
    pub sources: SourceMap,
    /// The diagnostics, sorted as `stow check` prints them.
    pub diagnostics: Vec<Diagnostic>,
    /// The scenario or library, when there were no errors.
    pub checked: Option<Checked>,
}

impl Outcome {
    /// The diagnostics as `stow check` prints them without colour.
    pub fn rendered(&self) -> String {
        diag::render(&self.sources, &self.diagnostics, Style::Plain)
    }

    /// The diagnostics one per line: `file:line:col: error[CODE]: message`.
    pub fn short(&self) -> String {
        diag::render(&self.sources, &self.diagnostics, Style::Short)
    }

    /// The number of errors (not warnings).
    pub fn errors(&self) -> usize {
        self.diagnostics.iter().filter(|d| d.severity() == Severity::Error).count()
    }

    /// The codes reported, in order, with repeats.
    pub fn codes(&self) -> Vec<&'static str> {
        self.diagnostics.iter().map(|d| d.problem.code()).collect()
    }
}

/// Checks `file` (relative to `folder`) as `stow check` would, with `--set` overrides.
pub fn check_in_folder(folder: &Path, file: &Path, purpose: Purpose, overrides: &[Override]) -> Outcome {
    let mut loader = FolderLoader::new(folder);
    check_with(&mut loader, file, purpose, overrides)
}

/// Checks `file` through any loader.
pub fn check_with(loader: &mut dyn Loader, file: &Path, purpose: Purpose, overrides: &[Override]) -> Outcome {
    let mut sources = SourceMap::new();
    let (checked, diagnostics) = sema::check(file, loader, &mut sources, purpose, overrides);
    Outcome { sources, diagnostics: diagnostics.into_vec(), checked }
}

/// Checks one in-memory file, `model.stow`, for `stow check`.
pub fn check_text(text: impl Into<Vec<u8>>) -> Outcome {
    let mut loader = MemoryLoader::new().with("model.stow", text);
    check_with(&mut loader, Path::new("model.stow"), Purpose::Check, &[])
}

/// The text of a diagnostic snapshot: the source, then what `stow check` prints.
pub fn diagnostic_snapshot(source: &[u8], outcome: &Outcome) -> String {
    let mut out = String::new();
    out.push_str("---- source ----\n");
    // Control characters are shown escaped, so a snapshot stays text that git can diff.
    for c in String::from_utf8_lossy(source).chars() {
        match c {
            '\n' | '\t' => out.push(c),
            c if c.is_control() => out.push_str(&c.escape_unicode().to_string()),
            c => out.push(c),
        }
    }
    if !source.ends_with(b"\n") {
        out.push('\n');
    }
    out.push_str("---- diagnostics ----\n");
    let rendered = outcome.rendered();
    if rendered.is_empty() {
        out.push_str("(none)\n");
    } else {
        out.push_str(&rendered);
    }
    out
}

/// Rounds to six significant digits, so a snapshot does not depend on the last bits.
pub fn round(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = 6 - 1 - x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits.clamp(-300, 300));
    let r = (x * scale).round() / scale;
    format!("{r}")
}

/// A short, rounded account of a checked scenario: what its parameters, particles, links,
/// contacts and outputs came to, for the snapshots of the files that check clean.
pub fn scenario_summary(s: &Scenario) -> String {
    let values: Vec<f64> = s.params.iter().map(|p| p.value).collect();
    let value = |e| s.pool.eval_params(e, &values).map_or_else(|| "(run-time)".to_string(), round);
    let mut out = String::new();
    let _ = writeln!(out, "scenario {}", s.name);
    for p in &s.params {
        let structural = if p.structural { ", structural" } else { "" };
        let unit = if p.dim.is_none() { String::new() } else { format!(" {}", p.dim.si_unit()) };
        let _ = writeln!(out, "  param {} = {}{unit}{structural}", p.name, round(p.value));
    }
    for v in &s.vehicles {
        let motion = match &v.motion {
            MotionSpec::Stationary { g } => format!("stationary, g {} m/s^2", round(*g)),
            MotionSpec::Table(t) => format!(
                "table {:?} ({:?}), columns {:?}, units {:?}, offset {:?} m, repeat {}, from {:?} to {:?}, scale {}",
                t.written,
                t.format,
                t.columns,
                t.units,
                t.offset,
                t.repeat,
                t.from,
                t.to,
                round(t.scale)
            ),
            MotionSpec::Course(c) => format!(
                "course class {}, {} m/s, {} m, seed {}, {} Hz",
                c.class,
                round(c.speed),
                round(c.length),
                c.seed,
                round(c.sample_rate)
            ),
        };
        let _ = writeln!(out, "  vehicle {}: {motion}", v.name);
    }
    for m in &s.mounts {
        let at: Vec<String> = m.at.iter().map(|&e| value(e)).collect();
        let normal: Vec<String> = m.normal.iter().map(|&e| value(e)).collect();
        let _ = writeln!(
            out,
            "  mount {} at ({}) m, normal ({}), shelf {}",
            m.name,
            at.join(", "),
            normal.join(", "),
            match m.shelf {
                stow::sema::scenario::Shelf::Rigid => "rigid",
                stow::sema::scenario::Shelf::Flexible { .. } => "flexible",
                stow::sema::scenario::Shelf::Modal(_) => "modal",
            }
        );
    }
    for c in &s.cargos {
        let _ = writeln!(out, "  cargo {} = {} on mount {}", c.name, c.model, c.mount);
        for p in &c.particles {
            let _ = writeln!(out, "    particle {} mass {} kg", p.name, value(p.mass));
        }
        let name = |i: usize| c.particles.get(i).map_or("?", |p| p.name.as_str());
        for l in &c.springs {
            let _ = writeln!(out, "    spring {} -- {} {} N/m", name(l.a), name(l.b), value(l.coefficient));
        }
        for l in &c.dampers {
            let _ = writeln!(out, "    damper {} -- {} {} N*s/m", name(l.a), name(l.b), value(l.coefficient));
        }
        for k in &c.contacts {
            let _ = writeln!(
                out,
                "    contact {}: {} k {} N/m, c {} N*s/m, {:?}, shelf mass {} kg, e {}",
                k.name,
                name(k.particle),
                value(k.stiffness),
                value(k.damping),
                k.law,
                value(k.shelf_mass),
                value(k.restitution)
            );
        }
        for o in &c.outputs {
            let _ = writeln!(out, "    output {} in {}", o.name, o.unit);
        }
        let start = match &c.start {
            Start::Drop(h) => format!("drop from {} m", value(*h)),
            Start::Settled => "settled".to_string(),
            Start::Explicit { q, v } => {
                let q: Vec<String> = q.iter().map(|&e| value(e)).collect();
                let v: Vec<String> = v.iter().map(|&e| value(e)).collect();
                format!("heights ({}) m, velocities ({}) m/s", q.join(", "), v.join(", "))
            }
        };
        let _ = writeln!(out, "    start {start}");
    }
    for o in &s.outputs {
        let _ = writeln!(out, "  output {} in {}", o.name, o.unit);
    }
    let until = match s.simulate.until {
        Until::Time(t) => format!("{} s", round(t)),
        Until::End => "end".to_string(),
    };
    let _ = writeln!(
        out,
        "  simulate until {until}, sample {} s, rtol {}, atol {}, max_step {}",
        round(s.simulate.sample_dt),
        round(s.simulate.rtol),
        round(s.simulate.atol),
        round(s.simulate.max_step)
    );
    for f in &s.fatigue {
        let cases: Vec<&str> = f.cases.iter().map(|c| c.name.as_str()).collect();
        let _ = writeln!(
            out,
            "  fatigue {}: material {}, {:?}, {:?}, repeats {}, safety {:?}, cases {}",
            f.name,
            f.material.as_ref().map_or("none", |m| m.written.as_str()),
            f.method,
            f.miner,
            round(f.repeats),
            f.safety,
            cases.join(", ")
        );
    }
    out
}

/// The `.stow` files directly in `folder`, sorted.
pub fn stow_files(folder: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "stow"))
                .collect()
        })
        .unwrap_or_default();
    files.sort();
    files
}
