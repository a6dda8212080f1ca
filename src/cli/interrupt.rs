//! Ctrl-C, SIGTERM and SIGHUP (a closed terminal, a cluster's time limit) alike: a run in
//! progress stops at once with exit status 130, and results being written are either
//! written whole or not at all.
//!
//! Nothing is on disk while a scenario runs (results are written only after it ends), so an
//! interrupt then simply ends the process. While a [`FileSet`](super::atomic::FileSet) is
//! open, the handler only records the interrupt: the set checks it before renaming its
//! temporary files into place, removes them instead, and the command exits with 130, leaving
//! the previous results as they were.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The exit status of an interrupted command (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = 130;

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static WRITING: AtomicUsize = AtomicUsize::new(0);

/// Installs the handler (once per process; a failure to install leaves the default, which
/// also ends the process without touching result files).
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        INTERRUPTED.store(true, Ordering::SeqCst);
        if WRITING.load(Ordering::SeqCst) == 0 {
            note!("\ninterrupted");
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
    });
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Marks result files as being written while it lives.
#[derive(Debug)]
pub struct Writing(());

impl Writing {
    /// Starts a write.
    pub fn start() -> Writing {
        WRITING.fetch_add(1, Ordering::SeqCst);
        Writing(())
    }
}

impl Drop for Writing {
    fn drop(&mut self) {
        WRITING.fetch_sub(1, Ordering::SeqCst);
    }
}
