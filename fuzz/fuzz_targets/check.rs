//! Fuzzes the parser and the checker: any bytes as a model file (importing the stdlib is
//! allowed), checked and lowered as `stow check` and `stow emit --ir` do. Nothing may panic,
//! overflow the stack or hang.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use stow::diag::{self, SourceMap, Style};
use stow::sema::{MemoryLoader, Purpose};

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.stow");
    let mut loader = MemoryLoader::new().with(path, data);
    let mut sources = SourceMap::new();
    let (_, diags) = stow::pipeline::compile(path, &mut loader, &mut sources, Purpose::Check, &[]);
    // Rendering must not fail either: every span must fit its file.
    let _ = diag::render(&sources, &diags.into_vec(), Style::Plain);
});
