//! File access for the compiler: the [`Loader`] that reads model and data files from disk,
//! with the stdlib embedded in the binary or taken from `--stdlib DIR`.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::sema::loader::embedded_stdlib;
use crate::sema::{LoadError, Loader};

/// The largest file read into memory (model or data), so a wrong path to a huge file gives
/// an error instead of exhausting memory.
const MAX_READ_BYTES: u64 = 1 << 30;

/// Reads files from disk.
#[derive(Debug, Default)]
pub struct FsLoader {
    /// `--stdlib DIR`, replacing the embedded stdlib.
    pub stdlib_dir: Option<PathBuf>,
}

impl FsLoader {
    /// A loader using the given stdlib folder, or the embedded stdlib.
    pub fn new(stdlib_dir: Option<PathBuf>) -> FsLoader {
        FsLoader { stdlib_dir }
    }
}

/// Reads a whole file, refusing folders and files larger than the limit.
pub fn read_file(path: &Path) -> Result<Vec<u8>, LoadError> {
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => LoadError::NotFound,
        _ => LoadError::Unreadable(e.to_string()),
    })?;
    if meta.is_dir() {
        return Err(LoadError::Unreadable("it is a folder".into()));
    }
    if meta.len() > MAX_READ_BYTES {
        return Err(LoadError::Unreadable(format!("it is larger than {} GiB", MAX_READ_BYTES >> 30)));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|e| LoadError::Unreadable(e.to_string()))?;
    Ok(bytes)
}

impl Loader for FsLoader {
    fn stdlib(&mut self, relative: &str) -> Option<Vec<u8>> {
        match &self.stdlib_dir {
            Some(dir) => read_file(&dir.join(relative)).ok(),
            None => embedded_stdlib(relative).map(|t| t.as_bytes().to_vec()),
        }
    }

    fn model_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        read_file(path)
    }

    fn data_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        read_file(path)
    }

    fn data_file_exists(&mut self, path: &Path) -> Result<(), LoadError> {
        match std::fs::metadata(path) {
            Ok(m) if m.is_file() => Ok(()),
            Ok(_) => Err(LoadError::Unreadable("it is not a file".into())),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(LoadError::NotFound),
            Err(e) => Err(LoadError::Unreadable(e.to_string())),
        }
    }
}
