//! File access for the compiler: [`FsLoader`], the [`Loader`] that reads model and data files
//! from disk, with the stdlib embedded in the library or taken from a folder; and the
//! bounded reads every data file goes through (regular files only, within a size limit).
//! The only module of the library that reads files.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::sema::loader::embedded_stdlib;
use crate::sema::{LoadError, Loader};

/// The largest data file (motion table, reference, hot-spot table, CSV column, shard)
/// read into memory, so that a wrong path to a huge file gives an error instead of
/// exhausting memory.
pub const MAX_DATA_BYTES: u64 = 1 << 30;

/// The longest line of a text data file (a CSV row or header). The readers copy a line or
/// a cell a few times over, and a suggestion compares a header with every name: a file of
/// one endless line would take many times its size in memory.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The largest model file read: one byte more than the parser takes, so that a larger file
/// is reported by its size (E0106) without reading it all.
const MAX_MODEL_READ_BYTES: u64 = crate::syntax::MAX_FILE_BYTES as u64 + 1;

/// Reads files from disk, and remembers which: a command's outputs may not overwrite them.
#[derive(Debug, Default)]
pub struct FsLoader {
    /// A folder replacing the embedded stdlib (`--stdlib DIR` on the command line).
    pub stdlib_dir: Option<PathBuf>,
    /// Every file read so far, in order.
    pub read: Vec<PathBuf>,
}

impl FsLoader {
    /// A loader using the given stdlib folder, or the embedded stdlib.
    pub fn new(stdlib_dir: Option<PathBuf>) -> FsLoader {
        FsLoader { stdlib_dir, read: Vec::new() }
    }

    fn read(&mut self, path: &Path, limit: u64) -> Result<Vec<u8>, LoadError> {
        let bytes = read_file(path, limit)?;
        self.read.push(path.to_path_buf());
        Ok(bytes)
    }
}

/// Reads a whole regular file of at most `limit` bytes. Folders, devices, FIFOs, sockets and
/// symlink loops are refused at once, before anything is read (a FIFO would block for
/// ever, `/dev/zero` never ends); the size the file system reports is checked first and
/// the read itself stops one byte past the limit, so a file that grows, or one whose
/// reported size is wrong, cannot make it read more. The buffer is reserved fallibly: too
/// little memory is an error, not an abort.
pub fn read_file(path: &Path, limit: u64) -> Result<Vec<u8>, LoadError> {
    let unreadable = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::NotFound => LoadError::NotFound,
        _ => LoadError::Unreadable(e.to_string()),
    };
    let meta = std::fs::metadata(path).map_err(unreadable)?;
    check_regular(&meta)?;
    if meta.len() > limit {
        return Err(LoadError::TooLarge { bytes: meta.len(), limit });
    }
    let file = std::fs::File::open(path).map_err(unreadable)?;
    // The file opened may not be the one looked at (it was replaced in between).
    check_regular(&file.metadata().map_err(unreadable)?)?;
    let mut bytes = Vec::new();
    let expected = usize::try_from(meta.len()).unwrap_or(usize::MAX);
    bytes.try_reserve_exact(expected.saturating_add(1)).map_err(|_| {
        LoadError::Unreadable(format!("there is not enough memory to read its {expected} bytes"))
    })?;
    file.take(limit + 1).read_to_end(&mut bytes).map_err(unreadable)?;
    if bytes.len() as u64 > limit {
        return Err(LoadError::TooLarge { bytes: bytes.len() as u64, limit });
    }
    Ok(bytes)
}

/// Reads a text data file (a CSV): [`read_file`] within [`MAX_DATA_BYTES`], every line
/// within [`MAX_LINE_BYTES`].
pub fn read_text_data(path: &Path) -> Result<Vec<u8>, LoadError> {
    let bytes = read_file(path, MAX_DATA_BYTES)?;
    check_lines(&bytes)?;
    Ok(bytes)
}

/// Refuses a text whose line is longer than [`MAX_LINE_BYTES`], naming it.
fn check_lines(bytes: &[u8]) -> Result<(), LoadError> {
    for (index, line) in bytes.split(|&b| b == b'\n').enumerate() {
        if line.len() > MAX_LINE_BYTES {
            return Err(LoadError::Unreadable(format!(
                "line {} is {} bytes long; a line of a data file may have at most {MAX_LINE_BYTES}",
                index + 1,
                line.len()
            )));
        }
    }
    Ok(())
}

/// Refuses anything but a regular file.
fn check_regular(meta: &std::fs::Metadata) -> Result<(), LoadError> {
    if meta.is_dir() {
        return Err(LoadError::Unreadable("it is a folder".into()));
    }
    if !meta.is_file() {
        return Err(LoadError::Unreadable("it is not a regular file (a device, a FIFO or a socket)".into()));
    }
    Ok(())
}

impl Loader for FsLoader {
    fn stdlib(&mut self, relative: &str) -> Option<Vec<u8>> {
        match &self.stdlib_dir {
            Some(dir) => self.read(&dir.join(relative), MAX_MODEL_READ_BYTES).ok(),
            None => embedded_stdlib(relative).map(|t| t.as_bytes().to_vec()),
        }
    }

    fn model_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        self.read(path, MAX_MODEL_READ_BYTES)
    }

    fn data_file(&mut self, path: &Path) -> Result<Vec<u8>, LoadError> {
        let bytes = self.read(path, MAX_DATA_BYTES)?;
        check_lines(&bytes)?;
        Ok(bytes)
    }

    fn data_file_exists(&mut self, path: &Path) -> Result<(), LoadError> {
        match std::fs::metadata(path) {
            Ok(m) => check_regular(&m),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(LoadError::NotFound),
            Err(e) => Err(LoadError::Unreadable(e.to_string())),
        }
    }
}
