//! Where model files and data files come from.
//!
//! The checker asks a [`Loader`] for every file it needs, so it does no IO itself and tests
//! can serve files from memory. The standard library is embedded in the binary
//! ([`STDLIB`]); `--stdlib DIR` lets an author replace it with a folder.

use std::path::{Path, PathBuf};

/// The stdlib files embedded in the binary: (path inside the stdlib, text).
pub const STDLIB: &[(&str, &str)] = &[
    ("cargo/sand_bag.stow", include_str!("../../stdlib/cargo/sand_bag.stow")),
    ("cargo/particle_column.stow", include_str!("../../stdlib/cargo/particle_column.stow")),
    ("cargo/sand_bag_3d.stow", include_str!("../../stdlib/cargo/sand_bag_3d.stow")),
    ("materials/steel_uml.stow", include_str!("../../stdlib/materials/steel_uml.stow")),
    ("materials/aluminium_uml.stow", include_str!("../../stdlib/materials/aluminium_uml.stow")),
];

/// A file the loader could not provide.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LoadError {
    /// There is no such file.
    NotFound,
    /// It exists but could not be read (a folder, a device, a FIFO, a symlink loop, no
    /// permission): why.
    Unreadable(String),
    /// It is larger than the limit for its kind, bytes.
    TooLarge {
        /// Its size, or at least how much was read of it.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::NotFound => f.write_str("no such file"),
            LoadError::Unreadable(reason) => f.write_str(reason),
            LoadError::TooLarge { bytes, limit } => write!(
                f,
                "it is {:.1} MiB, more than the {:.0} MiB a file of this kind may have",
                *bytes as f64 / (1u64 << 20) as f64,
                *limit as f64 / (1u64 << 20) as f64
            ),
        }
    }
}

/// Supplies the files a compilation needs.
pub trait Loader {
    /// The text of a stdlib module (`cargo/sand_bag.stow`), or `None` if there is none.
    fn stdlib(&mut self, relative: &str) -> Option<Vec<u8>>;

    /// The bytes of a model file.
    fn model_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError>;

    /// The bytes of a data file (a motion table).
    fn data_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError>;

    /// Whether a data file can be read, without reading it all.
    fn data_file_exists(&mut self, path: &Path) -> Result<(), LoadError>;
}

/// The embedded stdlib module at `relative`, if any.
pub fn embedded_stdlib(relative: &str) -> Option<&'static str> {
    STDLIB.iter().find(|(p, _)| *p == relative).map(|(_, t)| *t)
}

/// Files served from memory, over the embedded stdlib: for tests and tools.
#[derive(Debug, Default, Clone)]
pub struct MemoryLoader {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl MemoryLoader {
    /// An empty loader (the stdlib is still there).
    pub fn new() -> MemoryLoader {
        MemoryLoader::default()
    }

    /// Adds a file.
    pub fn with(mut self, path: impl Into<PathBuf>, text: impl Into<Vec<u8>>) -> MemoryLoader {
        self.files.push((path.into(), text.into()));
        self
    }

    fn get(&self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.files.iter().find(|(p, _)| p == path).map(|(_, t)| t.clone()).ok_or(LoadError::NotFound)
    }
}

impl Loader for MemoryLoader {
    fn stdlib(&mut self, relative: &str) -> Option<Vec<u8>> {
        embedded_stdlib(relative).map(|t| t.as_bytes().to_vec())
    }

    fn model_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.get(path)
    }

    fn data_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.get(path)
    }

    fn data_file_exists(&mut self, path: &Path) -> Result<(), LoadError> {
        self.get(path).map(|_| ())
    }
}
