//! Writing result files whole or not at all: each file goes to a temporary file in the same
//! folder first, and only when every file of the set is written are they renamed into place.
//! A failure (a full disk, a missing folder) removes the temporary files and leaves the
//! previous results as they were.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::interrupt::{Writing, interrupted};

/// A set of files to be written together.
#[derive(Debug)]
pub struct FileSet {
    pending: Vec<(PathBuf, PathBuf)>,
    _writing: Writing,
}

impl Default for FileSet {
    fn default() -> Self {
        FileSet { pending: Vec::new(), _writing: Writing::start() }
    }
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

    /// Renames every temporary file into place; after a Ctrl-C, removes them instead.
    pub fn commit(mut self) -> Result<(), String> {
        if interrupted() {
            self.abandon();
            return Err("interrupted: nothing was written".into());
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_replaces_every_file_or_none() {
        let dir = tempdir();
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        fs::write(&a, "old a").unwrap();
        let mut set = FileSet::new();
        set.add(&a, b"new a").unwrap();
        set.add(&b, b"new b").unwrap();
        // Nothing is visible before the commit.
        assert_eq!(fs::read_to_string(&a).unwrap(), "old a");
        assert!(!b.exists());
        set.commit().unwrap();
        assert_eq!(fs::read_to_string(&a).unwrap(), "new a");
        assert_eq!(fs::read_to_string(&b).unwrap(), "new b");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 2, "no temporary file is left");
        let _ = fs::remove_dir_all(&dir);
    }

    /// A full disk: the temporary file of `a.csv` is made a link to `/dev/full`, where every
    /// write fails with "no space left on device".
    #[test]
    #[cfg(target_os = "linux")]
    fn a_full_disk_is_an_error_and_the_old_results_stay() {
        if !Path::new("/dev/full").exists() {
            eprintln!("note: no /dev/full here; the full-disk case is not tested");
            return;
        }
        let dir = tempdir();
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        fs::write(&a, "old a").unwrap();
        fs::write(&b, "old b").unwrap();
        let temp_of_a = dir.join(format!(".a.csv.tmp-{}", std::process::id()));
        std::os::unix::fs::symlink("/dev/full", &temp_of_a).unwrap();
        let mut set = FileSet::new();
        set.add(&b, b"new b").unwrap();
        let error = set.add(&a, b"new a").unwrap_err();
        assert!(error.contains("a.csv"), "{error}");
        drop(set);
        assert_eq!(fs::read_to_string(&a).unwrap(), "old a");
        assert_eq!(fs::read_to_string(&b).unwrap(), "old b", "the whole set is abandoned");
        let left: Vec<_> = fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(left.len(), 2, "temporary files are removed: {left:?}");
        let _ = fs::remove_dir_all(&dir);
    }

    fn tempdir() -> PathBuf {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "stow-atomic-{}-{}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }
}
