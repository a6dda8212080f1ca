//! Checking: parsed files to a [`Scenario`] with names resolved and units checked.
//!
//! [`check`] loads the root file and its imports (through a [`Loader`]), collects the models
//! and materials they define, evaluates parameters, instantiates every cargo's model, and
//! checks each property's dimension and each physical constraint it can check before a
//! run. It reports every error it finds, each with a span. It does no IO of its own and
//! never panics on user input.
//!
//! What it deliberately leaves to the IR lowering: equations of motion, start conditions
//! that need solving (`settled`), and the meaning of signals such as a contact force.

mod contact_names;
mod eval;
pub(crate) mod hotspots;
mod impulses;
mod items;
pub mod loader;
mod model;
pub mod registry;
pub mod scenario;
pub use crate::units;
mod unused;
mod value;

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use crate::diag::{Diagnostics, FileId, Problem, SourceMap, Span};
use crate::expr::{ExprId, ExprPool, Node};
use crate::syntax::{self, ast};
pub use eval::Scope;
pub use loader::{LoadError, Loader, MemoryLoader};
pub use model::MAX_ITERATIONS;
pub use scenario::Scenario;
use scenario::{Cargo, Mount, ParamDef, Signal, Vehicle};
use value::{Ref, Value};

/// The deepest chain of imports allowed.
pub const MAX_IMPORT_DEPTH: usize = 16;

/// The most particles one cargo may have.
pub const MAX_PARTICLES: usize = 100_000;

/// How strict the checker is about things only a run needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// `stow check`: a missing data file is a warning.
    Check,
    /// `stow run` and friends: a missing data file is an error.
    Run,
}

/// A `--set NAME=VALUE` override.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// The parameter: `height` or `bag.ratio`.
    pub name: String,
    /// The value as written: `80mm`.
    pub value: String,
}

/// What checking a file produced.
#[derive(Debug)]
pub enum Checked {
    /// A runnable scenario.
    Scenario(Box<Scenario>),
    /// A library file (models and materials only): nothing to run.
    Library,
}

/// Checks the file at `path` (and everything it imports).
///
/// Sources are added to `sources`, so the diagnostics can be rendered. Returns `None` when
/// there are errors.
pub fn check(
    path: &Path,
    loader: &mut dyn Loader,
    sources: &mut SourceMap,
    purpose: Purpose,
    overrides: &[Override],
) -> (Option<Checked>, Diagnostics) {
    let mut checker = Checker::new(loader, sources, purpose, overrides);
    let display = path.display().to_string();
    let root = checker.load_root(path, &display);
    let result = root.and_then(|root| checker.check_root(root, path));
    checker.report_unused_overrides();
    let definitions = checker.definition_problems.clone();
    checker.diags.drop_repeats_of(definitions);
    // A model or function the failed import would have defined is unknown because of it: one
    // mistake, reported once, at the `use`.
    if checker.failed_imports {
        checker.diags.retain(|d| !matches!(d.problem, Problem::UnknownFunction { .. }));
    }
    let has_errors = checker.diags.has_errors();
    let diags = std::mem::take(&mut checker.diags);
    (if has_errors { None } else { result }, diags)
}

/// Evaluates a constant given as text (`2 s`, `80mm`) and checks its dimension: for command
/// options such as `--until`. The error is a one-line message.
pub fn constant(text: &str, dim: units::Dim) -> Result<f64, String> {
    let mut loader = MemoryLoader::new();
    let mut sources = SourceMap::new();
    let mut checker = Checker::new(&mut loader, &mut sources, Purpose::Check, &[]);
    let file = checker.sources.add("value", text);
    let value = syntax::parse_value(file, text, &mut checker.diags).map(|e| checker.eval(&Scope::new(), &e));
    let result =
        value.and_then(|v| checker.const_number(&v, Span::new(file, 0..text.len()), "the value", Some(dim)));
    let diags = std::mem::take(&mut checker.diags).into_vec();
    match result {
        Some(v) if diags.is_empty() => Ok(v),
        _ => Err(diags.first().map_or_else(|| "not a valid value".to_string(), |d| d.problem.message())),
    }
}

/// The constants of a material written as a call (`steel_uml(uts = 300 MPa)`), for `stow
/// material`: every material of the stdlib's `materials/` folder is in scope. The error is the
/// rendered diagnostics.
pub fn material_constants(text: &str, loader: &mut dyn Loader) -> Result<crate::fatigue::Material, String> {
    let mut sources = SourceMap::new();
    let mut checker = Checker::new(loader, &mut sources, Purpose::Check, &[]);
    for (relative, _) in loader::STDLIB.iter().filter(|(p, _)| p.starts_with("materials/")) {
        let Some(bytes) = checker.loader.stdlib(relative) else { continue };
        if let Some(loaded) = checker.add_and_parse(&format!("<stdlib>/{relative}"), bytes, None) {
            checker.collect_definitions(&loaded, false);
        }
    }
    let file = checker.sources.add("material", text);
    let span = Span::new(file, 0..text.len());
    let def = syntax::parse_value(file, text, &mut checker.diags)
        .map(|e| checker.eval(&Scope::new(), &e))
        .and_then(|v| checker.material_value(v, span));
    let values = def.as_ref().map(|d| {
        let value = |e| checker.eval_now(e).unwrap_or(f64::NAN);
        crate::fatigue::Material {
            modulus: value(d.modulus),
            sigma_f: value(d.sigma_f),
            b: value(d.b),
            eps_f: value(d.eps_f),
            c: value(d.c),
            k_cyclic: value(d.k_cyclic),
            n_cyclic: value(d.n_cyclic),
            endurance: value(d.endurance),
        }
    });
    let diags = std::mem::take(&mut checker.diags).into_vec();
    match values {
        Some(m) if !diags.iter().any(|d| d.severity() == crate::diag::Severity::Error) => Ok(m),
        _ => Err(crate::diag::render(checker.sources, &diags, crate::diag::Style::Plain)),
    }
}

/// The state of one check: everything found so far.
pub(crate) struct Checker<'a> {
    loader: &'a mut dyn Loader,
    sources: &'a mut SourceMap,
    purpose: Purpose,
    overrides: Vec<(Override, bool)>,
    diags: Diagnostics,
    pool: ExprPool,
    params: Vec<ParamDef>,
    signals: Vec<Signal>,
    signal_ids: HashMap<Signal, u32>,
    models: HashMap<String, ast::Model>,
    materials: HashMap<String, ast::Material>,
    vehicles: Vec<Vehicle>,
    mounts: Vec<Mount>,
    cargos: Vec<Cargo>,
    /// The physical constraints on parameter values found so far.
    constraints: Vec<scenario::Constraint>,
    /// The diagnostics found by checking the root file's definitions on their own.
    definition_problems: std::ops::Range<usize>,
    /// The names of the scenario's parameters, kept for messages after the scenario took them.
    param_names: Vec<String>,
    /// Whether an import could not be loaded: the names it would have defined are then
    /// unknown, which is not a mistake of its own.
    failed_imports: bool,
    /// Names in the scope currently being checked, for suggestions.
    current_scope_names: Vec<String>,
    /// Folders of the files being checked, innermost last (data paths are relative to them).
    base_dirs: Vec<PathBuf>,
    /// Mounts whose `structure` is in error (reported) or could not be read by `check`: their
    /// cargos' `point`s are not checked against it.
    unread_structures: HashSet<usize>,
    /// Per mount, its `forward` axis, for the frame of a 3-D cargo on it.
    mount_forwards: Vec<items::mount::MountForward>,
    /// The contacts' names and the contact arrays.
    contact_names: contact_names::ContactNames,
}

/// One loaded, parsed file.
struct Loaded {
    file: FileId,
    ast: ast::File,
}

impl<'a> Checker<'a> {
    fn new(
        loader: &'a mut dyn Loader,
        sources: &'a mut SourceMap,
        purpose: Purpose,
        overrides: &[Override],
    ) -> Checker<'a> {
        Checker {
            loader,
            sources,
            purpose,
            overrides: overrides.iter().map(|o| (o.clone(), false)).collect(),
            diags: Diagnostics::new(),
            pool: ExprPool::new(),
            params: Vec::new(),
            signals: Vec::new(),
            signal_ids: HashMap::new(),
            models: HashMap::new(),
            materials: HashMap::new(),
            vehicles: Vec::new(),
            mounts: Vec::new(),
            cargos: Vec::new(),
            constraints: Vec::new(),
            definition_problems: 0..0,
            failed_imports: false,
            param_names: Vec::new(),
            current_scope_names: Vec::new(),
            base_dirs: Vec::new(),
            unread_structures: HashSet::new(),
            mount_forwards: Vec::new(),
            contact_names: contact_names::ContactNames::default(),
        }
    }

    /// Records a problem.
    fn report(&mut self, problem: Problem, span: Span) {
        self.diags.report(problem, span);
    }

    /// Records a value of the wrong kind: `context` must be `expected`, but `found` is not.
    fn type_mismatch(
        &mut self,
        context: impl Into<String>,
        expected: &'static str,
        found: &Value,
        span: Span,
    ) {
        let found = found.kind_name();
        self.report(Problem::TypeMismatch { context: context.into(), expected, found }, span);
    }

    /// Adds a file's text to the source map and parses it. Reports undecodable files.
    fn add_and_parse(&mut self, name: &str, bytes: Vec<u8>, error_span: Option<Span>) -> Option<Loaded> {
        let text = match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(e) => {
                let valid = e.utf8_error().valid_up_to();
                let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
                let file = self.sources.add(name, lossy);
                // The lossy text has U+FFFD where the first bad byte was: underline all of it.
                let span = Span::new(file, valid..valid + char::REPLACEMENT_CHARACTER.len_utf8());
                self.report(Problem::NotUtf8, error_span.unwrap_or(span));
                return None;
            }
        };
        let file = self.sources.add(name, text);
        let text = self.sources.file(file).text.clone();
        let ast = syntax::parse_file(file, &text, &mut self.diags);
        if ast.items.is_empty() && !self.diags.has_errors() {
            self.report(Problem::EmptyFile, Span::new(file, 0..0));
        }
        Some(Loaded { file, ast })
    }

    fn load_root(&mut self, path: &Path, display: &str) -> Option<Loaded> {
        match self.loader.model_file(path) {
            Ok(bytes) => self.add_and_parse(display, bytes, None),
            Err(e) => {
                // A missing root file is a usage error, reported by the caller as such; here it
                // still needs a place: an empty file of that name.
                let file = self.sources.add(display, "");
                let problem = match e {
                    LoadError::TooLarge { bytes, limit } => Problem::FileTooLarge {
                        bytes: usize::try_from(bytes).unwrap_or(usize::MAX),
                        limit: usize::try_from(limit.saturating_sub(1)).unwrap_or(usize::MAX),
                    },
                    other => Problem::UnreadableFile { path: display.to_string(), reason: other.to_string() },
                };
                self.report(problem, Span::new(file, 0..0));
                None
            }
        }
    }

    /// Resolves the imports of a file, depth first, detecting cycles; collects definitions.
    ///
    /// `chain` holds the files on the current import path, root first, as (the name to show:
    /// the module path as written, or the root's file name; the file's name in the sources).
    /// A cycle is a file that is already on the path, however the import that reaches it is
    /// spelt (`use first` from a sibling, `use lib.first` from the parent folder).
    fn load_imports(&mut self, loaded: &Loaded, dir: &Path, chain: &mut Vec<(String, String)>) {
        for item in &loaded.ast.items {
            let ast::ItemKind::Use { path } = &item.kind else { continue };
            let dotted: Vec<&str> = path.iter().map(|p| p.name.as_str()).collect();
            let module = dotted.join(".");
            // The root is on the chain but is not an import.
            if chain.len() > MAX_IMPORT_DEPTH {
                self.report(Problem::ImportTooDeep { limit: MAX_IMPORT_DEPTH }, item.span);
                continue;
            }
            let relative = format!("{}.stow", dotted.join("/"));
            let local = dir.join(&relative);
            let (name, bytes, next_dir) = if let Some(bytes) = self.loader.stdlib(&relative) {
                (format!("<stdlib>/{relative}"), bytes, PathBuf::from("<stdlib>"))
            } else {
                match self.loader.model_file(&local) {
                    Ok(bytes) => {
                        let next_dir = local.parent().map(Path::to_path_buf).unwrap_or_default();
                        (local.display().to_string(), bytes, next_dir)
                    }
                    Err(LoadError::NotFound) => {
                        let searched =
                            vec![format!("`<stdlib>/{relative}`"), format!("`{}`", local.display())];
                        self.report(Problem::UnknownImport { path: module, searched }, item.span);
                        self.failed_imports = true;
                        continue;
                    }
                    // It is there but cannot be used (a folder, a device, too large): say so.
                    Err(e) => {
                        let path = local.display().to_string();
                        self.report(Problem::UnreadableFile { path, reason: e.to_string() }, item.span);
                        self.failed_imports = true;
                        continue;
                    }
                }
            };
            if let Some(first) = chain.iter().position(|(_, file)| *file == name) {
                let mut cycle: Vec<String> = chain[first..].iter().map(|(shown, _)| shown.clone()).collect();
                cycle.push(module);
                self.report(Problem::ImportCycle { chain: cycle }, item.span);
                continue;
            }
            // A module imported twice along different paths is loaded once.
            if self.sources_has(&name) {
                continue;
            }
            let Some(imported) = self.add_and_parse(&name, bytes, Some(item.span)) else { continue };
            chain.push((module, name));
            self.load_imports(&imported, &next_dir, chain);
            chain.pop();
            self.collect_definitions(&imported, false);
        }
    }

    fn sources_has(&self, name: &str) -> bool {
        self.sources.find(name).is_some()
    }

    /// Records the models and materials of a file; a library file may hold nothing else.
    fn collect_definitions(&mut self, loaded: &Loaded, is_root: bool) {
        for item in &loaded.ast.items {
            match &item.kind {
                ast::ItemKind::Model(m) => {
                    if let Some(prev) = self.models.get(&m.name.name) {
                        let prev_span = prev.name.span;
                        let d = crate::diag::Diagnostic::new(
                            Problem::Duplicate { kind: "model", name: m.name.name.clone() },
                            m.name.span,
                        )
                        .with_related(prev_span, "first defined here");
                        self.diags.push(d);
                        continue;
                    }
                    self.models.insert(m.name.name.clone(), m.clone());
                }
                ast::ItemKind::Material(m) => {
                    if let Some(prev) = self.materials.get(&m.name.name) {
                        let prev_span = prev.name.span;
                        let d = crate::diag::Diagnostic::new(
                            Problem::Duplicate { kind: "material", name: m.name.name.clone() },
                            m.name.span,
                        )
                        .with_related(prev_span, "first defined here");
                        self.diags.push(d);
                        continue;
                    }
                    self.materials.insert(m.name.name.clone(), m.clone());
                }
                ast::ItemKind::Use { .. } => {}
                _ if !is_root => {
                    self.report(
                        Problem::NotAllowedHere {
                            what: "this item".into(),
                            place: "an imported file (only `model`, `material` and `use`)",
                        },
                        item.span,
                    );
                }
                _ => {}
            }
        }
    }

    fn check_root(&mut self, root: Loaded, path: &Path) -> Option<Checked> {
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let root_name = self.sources.file(root.file).name.clone();
        let mut chain = vec![(root_name.clone(), root_name)];
        self.load_imports(&root, &dir, &mut chain);
        self.collect_definitions(&root, true);
        self.base_dirs.push(dir);
        let is_scenario = root.ast.items.iter().any(|i| {
            !matches!(
                i.kind,
                ast::ItemKind::Use { .. } | ast::ItemKind::Model(_) | ast::ItemKind::Material(_)
            )
        });
        // Every definition of the root file is checked on its own, with its defaults, so a
        // library file gets the same scrutiny as a model that uses it.
        self.check_definitions(&root);
        self.report_unused_parameters(&root);
        if !is_scenario {
            return Some(Checked::Library);
        }
        // A syntax error drops the item it is in. Checking the scenario without that item
        // would report its absence, and every use of its names, as errors of their own.
        if self.diags.as_slice().iter().any(|d| d.problem.code().starts_with("E01")) {
            return None;
        }
        let name =
            path.file_stem().map_or_else(|| "scenario".to_string(), |s| s.to_string_lossy().into_owned());
        let scenario = self.check_scenario(&root, name)?;
        impulses::warn_impulsive_loads(&scenario, &mut self.diags);
        Some(Checked::Scenario(Box::new(scenario)))
    }

    /// W0603 for every parameter of the root file that nothing refers to. Not after a syntax
    /// error: the item it dropped may be the one that used the parameter.
    fn report_unused_parameters(&mut self, root: &Loaded) {
        if self.diags.as_slice().iter().any(|d| d.problem.code().starts_with("E01")) {
            return;
        }
        for (name, span) in unused::unused_parameters(&root.ast) {
            self.report(Problem::UnusedParameter { name }, span);
        }
    }

    /// The placeholder node of a signal (one per distinct signal).
    fn signal_expr(&mut self, signal: Signal, span: Span) -> ExprId {
        let id = match self.signal_ids.get(&signal) {
            Some(&id) => id,
            None => {
                let id = self.signals.len() as u32;
                self.signals.push(signal);
                self.signal_ids.insert(signal, id);
                id
            }
        };
        self.pool.leaf(Node::Signal(id), span)
    }

    /// The value of a parameter expression with the current parameter values.
    fn eval_now(&self, e: ExprId) -> Option<f64> {
        // Read the parameters in place: copying them all for every evaluation made a file
        // of many parameters take quadratic time.
        let mut memo = HashMap::new();
        self.pool.eval_with(e, &mut memo, &mut |node| match node {
            Node::Param(i) => self.params.get(i as usize).map(|p| p.value),
            _ => None,
        })
    }

    /// Marks every parameter `e` depends on as structural.
    fn mark_structural(&mut self, e: ExprId) {
        let mut used = HashSet::new();
        self.pool.depends_only_on(e, |n| {
            if let Node::Param(i) = n {
                used.insert(i);
            }
            true
        });
        for i in used {
            if let Some(p) = self.params.get_mut(i as usize) {
                p.structural = true;
            }
        }
    }

    /// Adds a runtime parameter with the given initial expression; returns its node.
    fn add_param(&mut self, name: String, dim: units::Dim, init: ExprId, span: Span) -> ExprId {
        let value = self.eval_now(init).unwrap_or(f64::NAN);
        let index = self.params.len() as u32;
        self.params.push(ParamDef { name, dim, init, value, structural: false, span });
        self.pool.leaf(Node::Param(index), span)
    }

    /// The override for a parameter, marked as used.
    fn take_override(&mut self, name: &str) -> Option<Override> {
        let entry = self.overrides.iter_mut().find(|(o, _)| o.name == name)?;
        entry.1 = true;
        Some(entry.0.clone())
    }

    /// Parses and evaluates an override's value in an empty scope.
    fn override_value(&mut self, o: &Override) -> Value {
        let file = self.sources.add(format!("--set {}", o.name), o.value.clone());
        let text = o.value.clone();
        match syntax::parse_value(file, &text, &mut self.diags) {
            Some(expr) => self.eval(&Scope::new(), &expr),
            None => Value::Error,
        }
    }

    fn report_unused_overrides(&mut self) {
        let unused: Vec<Override> =
            self.overrides.iter().filter(|(_, used)| !used).map(|(o, _)| o.clone()).collect();
        if unused.is_empty() {
            return;
        }
        // The scenario has taken the parameters by now: their names were kept.
        let names: Vec<String> = if self.params.is_empty() {
            self.param_names.clone()
        } else {
            self.params.iter().map(|p| p.name.clone()).collect()
        };
        for o in unused {
            let file = self.sources.add(format!("--set {}", o.name), format!("{}={}", o.name, o.value));
            let suggestion = crate::diag::suggest(&o.name, names.iter().map(String::as_str));
            self.report(
                Problem::UnknownSetTarget { name: o.name.clone(), suggestion, known: names.clone() },
                Span::new(file, 0..o.name.len()),
            );
        }
    }

    fn mount_is_flexible(&self, m: usize) -> bool {
        matches!(self.mounts.get(m).map(|m| &m.shelf), Some(scenario::Shelf::Flexible { .. }))
    }

    fn mount_structure(&self, m: usize) -> Option<&scenario::ModalStructure> {
        match self.mounts.get(m).map(|m| &m.shelf) {
            Some(scenario::Shelf::Modal(structure)) => Some(structure),
            _ => None,
        }
    }

    fn particle_name(&self, cargo: usize, index: usize) -> String {
        self.cargos
            .get(cargo)
            .and_then(|c| c.particles.get(index))
            .map_or_else(String::new, |p| p.name.clone())
    }

    /// `cargo.field`: a model output, particle, contact or parameter of a cargo.
    fn cargo_field(&mut self, c: usize, field: &str) -> Option<Value> {
        let cargo = self.cargos.get(c)?;
        if let Some(o) = cargo.outputs.iter().find(|o| o.name == field) {
            return Some(Value::Num { e: o.value, dim: Some(o.dim), unit: None });
        }
        if let Some(i) = cargo.particles.iter().position(|p| p.name == field) {
            return Some(Value::Ref(Ref::Particle { cargo: c, index: i }));
        }
        let prefix = format!("{field}[");
        if let Some(start) = cargo.particles.iter().position(|p| p.name.starts_with(&prefix)) {
            let len = cargo.particles[start..].iter().take_while(|p| p.name.starts_with(&prefix)).count();
            return Some(Value::Ref(Ref::ParticleArray { cargo: c, start, len }));
        }
        if let Some(i) = cargo.contacts.iter().position(|k| k.name == field) {
            return Some(Value::Ref(Ref::Contact { cargo: c, index: i }));
        }
        if let Some(array) = self.contact_names.array(c, field) {
            return Some(Value::Ref(array));
        }
        let param = format!("{}.{field}", cargo.name);
        let index = self.params.iter().position(|p| p.name == param)?;
        let dim = self.params[index].dim;
        let span = self.params[index].span;
        Some(Value::num(self.pool.leaf(Node::Param(index as u32), span), dim))
    }

    fn cargo_field_names(&self, c: usize) -> Vec<String> {
        let Some(cargo) = self.cargos.get(c) else { return Vec::new() };
        let mut names: Vec<String> = cargo.outputs.iter().map(|o| o.name.clone()).collect();
        for p in &cargo.particles {
            let base = p.name.split('[').next().unwrap_or(&p.name).to_string();
            if !names.contains(&base) {
                names.push(base);
            }
        }
        // A contact array by its name, once, as a particle array.
        let mut arrays = HashSet::new();
        for k in &cargo.contacts {
            match k.name.split_once('[') {
                Some((base, _)) if arrays.insert(base) => names.push(base.to_string()),
                Some(_) => {}
                None => names.push(k.name.clone()),
            }
        }
        names
    }

    fn scope_names_for_suggestion(&self) -> Vec<String> {
        self.current_scope_names.clone()
    }
}
