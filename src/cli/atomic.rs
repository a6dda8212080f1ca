//! Writing result files whole or not at all: each file goes to a temporary file in the same
//! folder first, and only when every file of the set is written are they renamed into place.
//! A failure (a full disk, a missing folder) removes the temporary files and leaves the
//! previous results as they were.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A set of files to be written together.
#[derive(Debug, Default)]
pub struct FileSet {
    pending: Vec<(PathBuf, PathBuf)>,
}

impl FileSet {
    /// An empty set.
    pub fn new() -> FileSet {
        FileSet::default()
    }

    /// Writes `bytes` to a temporary file beside `path`.
    pub fn add(&mut self, path: &Path, bytes: &[u8]) -> Result<(), String> {
        let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let temp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        let result = fs::File::create(&temp).and_then(|mut f| {
            f.write_all(bytes)?;
            f.sync_all()
        });
        match result {
            Ok(()) => {
                self.pending.push((temp, path.to_path_buf()));
                Ok(())
            }
            Err(e) => {
                let _ = fs::remove_file(&temp);
                self.abandon();
                Err(format!("cannot write `{}`: {e}", path.display()))
            }
        }
    }

    /// Renames every temporary file into place.
    pub fn commit(mut self) -> Result<(), String> {
        let pending = std::mem::take(&mut self.pending);
        for (i, (temp, path)) in pending.iter().enumerate() {
            if let Err(e) = fs::rename(temp, path) {
                for (t, _) in &pending[i..] {
                    let _ = fs::remove_file(t);
                }
                return Err(format!("cannot write `{}`: {e}", path.display()));
            }
        }
        Ok(())
    }

    /// Removes the temporary files written so far.
    pub fn abandon(&mut self) {
        for (temp, _) in self.pending.drain(..) {
            let _ = fs::remove_file(temp);
        }
    }
}

impl Drop for FileSet {
    fn drop(&mut self) {
        self.abandon();
    }
}

/// Writes one file atomically.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let mut set = FileSet::new();
    set.add(path, bytes)?;
    set.commit()
}
