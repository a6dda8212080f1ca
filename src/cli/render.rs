//! Printing diagnostics: in colour on a terminal, plain otherwise or with `NO_COLOR`.

use std::io::IsTerminal;

use codespan_reporting::term::termcolor::{ColorChoice, StandardStream};

use super::Context;
use crate::diag::{self, Diagnostic, Remedy, Severity, SourceMap, Style};

/// The most diagnostics printed in full; the rest are counted (a file with thousands of the
/// same mistake, on a line thousands of characters long, would otherwise print gigabytes).
/// `stow check --json` lists them all.
pub const MAX_PRINTED_DIAGNOSTICS: usize = 100;

/// Whether colour may be used on stderr.
pub fn stderr_color() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()) && std::io::stderr().is_terminal()
}

/// A remedy in the command line's terms.
fn remedy_flag(remedy: Remedy) -> String {
    match remedy {
        Remedy::LiftOutputLimit => "`--force` runs it anyway".into(),
        Remedy::Interpreter => "run it with `--backend interp`".into(),
    }
}

/// Prints diagnostics to stderr: at most [`MAX_PRINTED_DIAGNOSTICS`], then a count of the
/// rest; without the warnings under `--no-warnings`. Control characters from the files
/// (an escape sequence in a comment) are shown escaped, never sent to the terminal.
pub fn print_diagnostics(cx: &Context, sources: &SourceMap, diagnostics: &[Diagnostic]) {
    let shown: Vec<Diagnostic> = diagnostics
        .iter()
        .filter(|d| !(cx.no_warnings && d.severity() == Severity::Warning))
        .map(|d| {
            let mut d = d.clone();
            d.notes.extend(d.remedy.map(remedy_flag));
            d
        })
        .collect();
    if shown.is_empty() {
        return;
    }
    let (printed, rest) = shown.split_at(shown.len().min(MAX_PRINTED_DIAGNOSTICS));
    let style = if cx.short { Style::Short } else { Style::Plain };
    let mut done = false;
    if !cx.short && stderr_color() && !printed.iter().any(|d| has_control_characters(sources, d)) {
        let stream = StandardStream::stderr(ColorChoice::Always);
        let mut lock = stream.lock();
        done = diag::emit_colored(sources, printed, &mut lock).is_ok();
    }
    if !done {
        {
            use std::io::Write as _;
            let _ = write!(std::io::stderr(), "{}", escape_control(&diag::render(sources, printed, style)));
        }
    }
    if !rest.is_empty() {
        let errors = rest.iter().filter(|d| d.severity() == Severity::Error).count();
        let warnings = rest.len() - errors;
        note!(
            "... and {errors} more error{} and {warnings} more warning{} (the first {MAX_PRINTED_DIAGNOSTICS} are shown; `stow check --json` lists them all)",
            if errors == 1 { "" } else { "s" },
            if warnings == 1 { "" } else { "s" }
        );
    }
}

/// Whether a diagnostic's message or source lines hold control characters.
fn has_control_characters(sources: &SourceMap, d: &Diagnostic) -> bool {
    let text = &sources.file(d.span.file).text;
    let control = |s: &str| s.chars().any(|c| c.is_control() && c != '\n' && c != '\t' && c != '\r');
    control(&d.problem.message()) || control(text)
}

/// Text with every control character but line breaks and tabs written as `\u{1b}`.
pub fn escape_control(text: &str) -> String {
    if !text.chars().any(|c| c.is_control() && c != '\n' && c != '\t') {
        return text.to_string();
    }
    text.chars()
        .map(|c| {
            if c.is_control() && c != '\n' && c != '\t' {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Writes to stdout through `write` (buffered), then a newline. A closed pipe is not an
/// error, as for [`print_stdout`]; any other failure is.
pub fn print_stdout_with(
    write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), super::Error> {
    use std::io::Write;
    let mut out = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    stdout_result(write(&mut out).and_then(|()| out.write_all(b"\n")).and_then(|()| out.flush()))
}

/// Writes to stdout. A closed pipe (`stow run --json | head`) is not an error: the output is
/// simply cut short. Any other failure (a full disk, `>/dev/full`) is, so that a command never
/// exits 0 with its output lost.
pub fn print_stdout(text: &str) -> Result<(), super::Error> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    stdout_result(out.write_all(text.as_bytes()).and_then(|()| out.flush()))
}

fn stdout_result(result: std::io::Result<()>) -> Result<(), super::Error> {
    match result {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(super::Error::Write(format!("cannot write to the standard output: {e}")))
        }
        _ => Ok(()),
    }
}
