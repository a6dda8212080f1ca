//! Writing result files so that none is ever seen half-written and a set of them is
//! replaced together or, when a step fails, not at all; and checking where they go before
//! any work is done.
//!
//! **Before the work**, [`OutputPath::check`] resolves an output path: through a symlink to
//! the file it names (so the link stays and its target is written), refusing a folder, a
//! device, a FIFO or a socket where a file is wanted, a missing folder to write into, and any
//! file the same command reads (`-o model.stow`). A long sweep then cannot fail at its end
//! because of a typo in `-o`.
//!
//! **Writing** stages and rolls back: each file of a [`FileSet`] is written (and synced) to a
//! temporary file with an unpredictable name, created exclusively beside its target. The
//! commit then renames them into place one by one, each old file first moved aside to a
//! backup; if any rename fails, the files already replaced get their backups back and the
//! new ones are removed, so the folder holds the old set again. Only after every file is in
//! place are the backups deleted. A failure before the commit (a full disk) removes the
//! temporary files and leaves the previous results as they were. Stage-and-roll-back was
//! chosen over writing a new folder and swapping it in because a result folder may hold
//! other files of the user's, which a swap would take away.
//!
//! What this does not promise: it is not an atomic replacement, of a set or of one file.
//! Between moving an old file aside and renaming the new one in, the target's name names no
//! file for a moment. The roll-back is best effort: a rename back that fails too is not
//! reported. A process killed during the commit (SIGKILL, a power cut) can leave part of the
//! new set in place and old files under their `.NAME.*.old` backup names, and the folder is
//! not synced, so after a power cut a rename may not have reached the disk. All-or-none holds
//! against the errors the process sees, not against a crash.
//!
//! Ctrl-C, SIGTERM and SIGHUP while a set is open are only recorded (see `interrupt`): the
//! commit checks for them before it starts, and abandons the set instead.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use super::interrupt::{Writing, interrupted};

/// An output file's path, checked before the work that produces it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputPath {
    /// The path as given, for messages.
    pub given: PathBuf,
    /// The file to write: the given path, or the file a symlink there points to.
    pub target: PathBuf,
}

impl OutputPath {
    /// Checks an output file path: its folder exists, it is not a folder, device, FIFO or
    /// socket (a symlink is followed to the file it names), and it is none of `inputs`.
    pub fn check(given: &Path, inputs: &[PathBuf]) -> Result<OutputPath, String> {
        let shown = given.display();
        let target = resolve_link(given).map_err(|reason| format!("cannot write `{shown}`: {reason}"))?;
        match fs::metadata(&target) {
            Ok(meta) if meta.is_dir() => return Err(format!("cannot write `{shown}`: it is a folder")),
            Ok(meta) if !meta.is_file() => {
                return Err(format!(
                    "cannot write `{shown}`: it is not a regular file (a device, a FIFO or a socket)"
                ));
            }
            _ => {}
        }
        let folder = folder_of(&target);
        match fs::metadata(folder) {
            Ok(meta) if meta.is_dir() => {}
            Ok(_) => return Err(format!("cannot write `{shown}`: `{}` is not a folder", folder.display())),
            Err(_) => {
                return Err(format!(
                    "cannot write `{shown}`: the folder `{}` does not exist (stow creates no folders for `-o`)",
                    folder.display()
                ));
            }
        }
        if let Some(input) = same_file_as_any(&target, inputs) {
            return Err(format!(
                "cannot write `{shown}`: it is `{}`, which this command reads; choose another output",
                input.display()
            ));
        }
        Ok(OutputPath { given: given.to_path_buf(), target })
    }
}

/// Checks the folder of `run --out DIR` and the result files it will hold: the folder may be
/// missing (it is created, its parent must exist) or a folder (through a symlink too); no
/// result file may be a file the run reads. Returns the result files' paths.
pub fn check_result_folder(
    dir: &Path,
    names: &[&str],
    inputs: &[PathBuf],
) -> Result<Vec<OutputPath>, String> {
    let shown = dir.display();
    match fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => {}
        Ok(_) => return Err(format!("cannot write into `{shown}`: it is not a folder")),
        Err(_) => {
            let parent = folder_of(dir);
            if !fs::metadata(parent).is_ok_and(|m| m.is_dir()) {
                return Err(format!(
                    "cannot write into `{shown}`: its folder `{}` does not exist (stow creates only the result folder itself)",
                    parent.display()
                ));
            }
            // A new folder holds nothing: no file in it can be an input or a link.
            return Ok(names
                .iter()
                .map(|name| OutputPath { given: dir.join(name), target: dir.join(name) })
                .collect());
        }
    }
    names.iter().map(|name| OutputPath::check(&dir.join(name), inputs)).collect()
}

/// Creates the result folder of `run --out DIR` if it is missing (its parent exists: see
/// [`check_result_folder`]).
pub fn create_result_folder(dir: &Path) -> Result<(), String> {
    if dir.is_dir() {
        return Ok(());
    }
    fs::create_dir(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))
}

/// The folder a file is in (`.` for a bare name).
fn folder_of(path: &Path) -> &Path {
    path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Follows a chain of symlinks at `path` to the path it finally names (which need not exist).
fn resolve_link(path: &Path) -> Result<PathBuf, String> {
    /// Longer chains are taken for a loop, as the kernel does.
    const MAX_LINKS: usize = 40;
    let mut current = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&current) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let next = fs::read_link(&current).map_err(|e| e.to_string())?;
                current = if next.is_absolute() { next } else { folder_of(&current).join(next) };
            }
            _ => return Ok(current),
        }
    }
    Err("it is a loop of symbolic links".into())
}

/// The input that `target` is the same file as, if any (by the file system's identity where
/// both exist, by canonical path otherwise).
fn same_file_as_any<'a>(target: &Path, inputs: &'a [PathBuf]) -> Option<&'a PathBuf> {
    let canonical_target = canonical(target)?;
    inputs.iter().find(|input| canonical(input).is_some_and(|c| c == canonical_target))
}

/// The canonical form of a path whose folder exists (the file itself need not).
fn canonical(path: &Path) -> Option<PathBuf> {
    if let Ok(c) = fs::canonicalize(path) {
        return Some(c);
    }
    let name = path.file_name()?;
    Some(fs::canonicalize(folder_of(path)).ok()?.join(name))
}

/// A set of files to be written together.
#[derive(Debug)]
pub struct FileSet {
    pending: Vec<(NamedTempFile, PathBuf)>,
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

    /// Writes `bytes` to a new temporary file beside `path`'s target.
    pub fn add(&mut self, path: &OutputPath, bytes: &[u8]) -> Result<(), String> {
        self.add_with(path, |file| {
            file.write_all(bytes)?;
            file.sync_all()
        })
    }

    /// [`FileSet::add`], with the writing given (so a test can make it fail as a full disk
    /// does).
    fn add_with(
        &mut self,
        path: &OutputPath,
        write: impl FnOnce(&mut fs::File) -> std::io::Result<()>,
    ) -> Result<(), String> {
        let target = &path.target;
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        // A new file gets the mode any program's new file gets (0666 less the umask, which
        // the system applies at creation), not the temporary file's private 0600; a file
        // replaced keeps its own mode.
        let mode = fs::metadata(target).map(|m| m.permissions()).unwrap_or_else(|_| new_file_permissions());
        let result = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".tmp")
            .permissions(mode.clone())
            .tempfile_in(folder_of(target))
            .and_then(|mut temp| {
                // The umask applied at creation must not narrow a replaced file's own mode.
                if fs::metadata(target).is_ok() {
                    fs::set_permissions(temp.path(), mode)?;
                }
                write(temp.as_file_mut())?;
                Ok(temp)
            });
        match result {
            Ok(temp) => {
                self.pending.push((temp, target.clone()));
                Ok(())
            }
            Err(e) => {
                self.abandon();
                Err(format!("cannot write `{}`: {e}", path.given.display()))
            }
        }
    }

    /// Moves every temporary file into place, all or none (see the module docs); after a
    /// Ctrl-C or a termination signal, removes them instead.
    pub fn commit(mut self) -> Result<(), String> {
        if interrupted() {
            self.abandon();
            return Err("interrupted: nothing was written".into());
        }
        let pending = std::mem::take(&mut self.pending);
        // (target, backup of the old file if there was one), for the files already in place.
        let mut placed: Vec<(PathBuf, Option<tempfile::TempPath>)> = Vec::with_capacity(pending.len());
        let mut pending = pending.into_iter();
        while let Some((temp, target)) = pending.next() {
            match place(temp, &target) {
                Ok(backup) => placed.push((target, backup)),
                Err(e) => {
                    roll_back(placed);
                    // The temporary files not yet placed are removed as they drop.
                    drop(pending);
                    return Err(format!("cannot write `{}`: {e}", target.display()));
                }
            }
        }
        // Every new file is in place: the backups (temporary paths) are removed as they drop.
        Ok(())
    }

    /// Removes the temporary files written so far.
    pub fn abandon(&mut self) {
        self.pending.clear();
    }
}

/// Moves `temp` onto `target`, first moving an old `target` aside to a backup with an
/// unpredictable name (removed when the returned path drops).
fn place(temp: NamedTempFile, target: &Path) -> std::io::Result<Option<tempfile::TempPath>> {
    let backup = if fs::symlink_metadata(target).is_ok() {
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        // The name is reserved by creating an empty file, which the rename then replaces.
        let reserved = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".old")
            .tempfile_in(folder_of(target))?;
        let backup = reserved.into_temp_path();
        fs::rename(target, &backup)?;
        Some(backup)
    } else {
        None
    };
    match temp.persist(target) {
        Ok(_) => Ok(backup),
        Err(e) => {
            if let Some(b) = &backup {
                let _ = fs::rename(b, target);
            }
            Err(e.error)
        }
    }
}

/// Puts the old files back (or removes the new ones that had none), latest first.
fn roll_back(placed: Vec<(PathBuf, Option<tempfile::TempPath>)>) {
    for (target, backup) in placed.into_iter().rev() {
        match backup {
            Some(b) => {
                let _ = fs::rename(&b, &target);
                // Renamed back: nothing is left for the temporary path to remove.
                let _ = b.keep();
            }
            None => {
                let _ = fs::remove_file(&target);
            }
        }
    }
}

impl Drop for FileSet {
    fn drop(&mut self) {
        self.abandon();
    }
}

/// Writes one file as a set of one: never seen half-written, and the old file kept when
/// the writing fails (not an atomic replacement: see the module docs).
pub fn write_file(path: &OutputPath, bytes: &[u8]) -> Result<(), String> {
    let mut set = FileSet::new();
    set.add(path, bytes)?;
    set.commit()
}

/// The permissions asked for a new result file: read and write for everyone, which the
/// system narrows by the umask at creation.
fn new_file_permissions() -> fs::Permissions {
    use std::os::unix::fs::PermissionsExt;
    fs::Permissions::from_mode(0o666)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn out(path: &Path) -> OutputPath {
        OutputPath::check(path, &[]).unwrap()
    }

    #[test]
    fn a_set_replaces_every_file_or_none() {
        let dir = tempdir();
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        fs::write(&a, "old a").unwrap();
        let mut set = FileSet::new();
        set.add(&out(&a), b"new a").unwrap();
        set.add(&out(&b), b"new b").unwrap();
        // Nothing is visible before the commit.
        assert_eq!(fs::read_to_string(&a).unwrap(), "old a");
        assert!(!b.exists());
        set.commit().unwrap();
        assert_eq!(fs::read_to_string(&a).unwrap(), "new a");
        assert_eq!(fs::read_to_string(&b).unwrap(), "new b");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 2, "no temporary file or backup is left");
        let _ = fs::remove_dir_all(&dir);
    }

    /// The third rename fails (its target became a folder after the check): the first two
    /// files are put back as they were, and nothing else is left in the folder.
    #[test]
    fn a_failed_rename_rolls_the_whole_set_back() {
        let dir = tempdir();
        let names = ["timeseries.csv", "events.csv", "summary.json"];
        for name in &names[..2] {
            fs::write(dir.join(name), format!("old {name}")).unwrap();
        }
        let paths: Vec<OutputPath> = names.iter().map(|n| out(&dir.join(n))).collect();
        let mut set = FileSet::new();
        for (p, name) in paths.iter().zip(names) {
            set.add(p, format!("new {name}").as_bytes()).unwrap();
        }
        fs::create_dir(dir.join("summary.json")).unwrap();
        fs::write(dir.join("summary.json").join("inside"), "x").unwrap();
        let error = set.commit().unwrap_err();
        assert!(error.contains("summary.json"), "{error}");
        for name in &names[..2] {
            assert_eq!(fs::read_to_string(dir.join(name)).unwrap(), format!("old {name}"));
        }
        let left: Vec<_> = fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(left.len(), 3, "only the old files and the folder are left: {left:?}");
        let _ = fs::remove_dir_all(&dir);
    }

    /// A full disk: the second file's write fails as a full disk's does. The whole set is
    /// abandoned: the old files stay, and no temporary file is left.
    #[test]
    fn a_full_disk_is_an_error_and_the_old_results_stay() {
        let dir = tempdir();
        let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
        fs::write(&a, "old a").unwrap();
        fs::write(&b, "old b").unwrap();
        let mut set = FileSet::new();
        set.add(&out(&b), b"new b").unwrap();
        let full = |_: &mut fs::File| Err(std::io::Error::from(std::io::ErrorKind::StorageFull));
        let error = set.add_with(&out(&a), full).unwrap_err();
        assert!(error.contains("a.csv"), "{error}");
        drop(set);
        assert_eq!(fs::read_to_string(&a).unwrap(), "old a");
        assert_eq!(fs::read_to_string(&b).unwrap(), "old b", "the whole set is abandoned");
        let left: Vec<_> = fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
        assert_eq!(left.len(), 2, "temporary files are removed: {left:?}");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    #[cfg(unix)]
    fn a_symlink_is_written_through_and_stays_a_link() {
        let dir = tempdir();
        let real = dir.join("real.csv");
        let link = dir.join("link.csv");
        fs::write(&real, "old").unwrap();
        std::os::unix::fs::symlink("real.csv", &link).unwrap();
        write_file(&out(&link), b"new").unwrap();
        assert!(fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(fs::read_to_string(&real).unwrap(), "new");
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn outputs_that_are_inputs_folders_or_in_missing_folders_are_refused() {
        let dir = tempdir();
        let model = dir.join("m.stow");
        fs::write(&model, "x").unwrap();
        let sneaky = dir.join("sub").join("..").join("m.stow");
        fs::create_dir(dir.join("sub")).unwrap();
        let e = OutputPath::check(&sneaky, std::slice::from_ref(&model)).unwrap_err();
        assert!(e.contains("which this command reads"), "{e}");
        let e = OutputPath::check(&dir.join("sub"), &[]).unwrap_err();
        assert!(e.contains("it is a folder"), "{e}");
        let e = OutputPath::check(&dir.join("nowhere").join("x.csv"), &[]).unwrap_err();
        assert!(e.contains("does not exist"), "{e}");
        #[cfg(target_os = "linux")]
        {
            let e = OutputPath::check(Path::new("/dev/null"), &[]).unwrap_err();
            assert!(e.contains("not a regular file"), "{e}");
        }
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
