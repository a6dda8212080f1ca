//! Printing diagnostics: in colour on a terminal, plain otherwise or with `NO_COLOR`.

use std::io::IsTerminal;

use codespan_reporting::term::termcolor::{ColorChoice, StandardStream};

use crate::diag::{self, Diagnostic, SourceMap, Style};

/// Whether colour may be used on stderr.
pub fn stderr_color() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty()) && std::io::stderr().is_terminal()
}

/// Prints diagnostics to stderr.
pub fn print_diagnostics(sources: &SourceMap, diagnostics: &[Diagnostic], short: bool) {
    if diagnostics.is_empty() {
        return;
    }
    if short {
        eprint!("{}", diag::render(sources, diagnostics, Style::Short));
        return;
    }
    if stderr_color() {
        let stream = StandardStream::stderr(ColorChoice::Always);
        let mut lock = stream.lock();
        if diag::emit_colored(sources, diagnostics, &mut lock).is_ok() {
            return;
        }
    }
    eprint!("{}", diag::render(sources, diagnostics, Style::Plain));
}

/// Writes to stdout. A closed pipe (`stow run --json | head`) is not an error worth a panic:
/// the output is simply cut short.
pub fn print_stdout(text: &str) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}
