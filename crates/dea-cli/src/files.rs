//! Files in and out: reads that stop at a limit whatever the file is, and outputs that are
//! written whole or not at all without changing what the path names.
//!
//! **Reads.** [`read_bounded`] reads at most `limit` bytes (plus one, to tell a file of exactly
//! the limit from a longer one) from a regular file, a pipe, a device or standard input (`-`),
//! so `/dev/zero` or an endless pipe is refused at the limit instead of read forever.
//!
//! **Writes.** [`write_whole`] resolves symbolic links first and works on the final target, so
//! a link stays a link. A target that exists and is not a regular file (a pipe, a character or
//! block device such as `/dev/stdout`) is written in place, directly, because there is nothing
//! to rename over it: atomicity does not apply there. A directory is refused. A regular file
//! (or a new one) is written to a temporary file created exclusively, with an unpredictable
//! name, beside the target; the data is synced, the temporary file takes the replaced file's
//! permission bits (and its owner and group where the process may set them), it is renamed
//! over the target, and the directory is synced, so a crash leaves the old file or the new
//! one. The temporary file is removed on every error path, and on SIGINT or SIGTERM once
//! [`remove_temporaries_on_signal`] has been called (the `dea` binary calls it first thing).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Temporary files being written, removed by the signal handler.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// How a bounded read failed.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read.
    #[error(transparent)]
    Io(io::Error),
    /// The file holds more than the limit, in bytes.
    #[error("larger than the limit of {0} bytes")]
    TooLarge(u64),
}

/// Reads all of `path` (`-`: standard input), refusing more than `limit` bytes.
///
/// # Example
/// ```
/// use dea_cli::files::{read_bounded, ReadError};
/// let dir = tempfile::tempdir()?;
/// let p = dir.path().join("scene.toml");
/// std::fs::write(&p, b"0123456789")?;
/// assert_eq!(read_bounded(&p, 10).unwrap(), b"0123456789");
/// assert!(matches!(read_bounded(&p, 9), Err(ReadError::TooLarge(9))));
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn read_bounded(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
    let mut bytes = Vec::new();
    let reader: Box<dyn Read> = if path == Path::new("-") {
        Box::new(io::stdin().lock())
    } else {
        Box::new(File::open(path).map_err(ReadError::Io)?)
    };
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge(limit));
    }
    Ok(bytes)
}

/// The final target of `path` after following symbolic links (up to 40, as the kernel does);
/// a dangling link resolves to the path it points at.
fn resolve_links(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let target = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if target.is_relative() => dir.join(target),
                    _ => target,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other(format!(
        "{}: too many levels of symbolic links",
        path.display()
    )))
}

/// Writes `contents` to `path` whole or not at all, keeping what the path names: see the
/// module docs. A directory is an error of kind `IsADirectory`.
///
/// # Example
/// ```
/// use dea_cli::files::write_whole;
/// let dir = tempfile::tempdir()?;
/// let target = dir.path().join("result.json");
/// let link = dir.path().join("link.json");
/// std::os::unix::fs::symlink(&target, &link)?;
/// write_whole(&link, b"{}")?;
/// // The link is still a link, and its target holds the result.
/// assert!(std::fs::symlink_metadata(&link)?.file_type().is_symlink());
/// assert_eq!(std::fs::read(&target)?, b"{}");
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn write_whole(path: &Path, contents: &[u8]) -> io::Result<()> {
    let target = resolve_links(path)?;
    match fs::metadata(&target) {
        Ok(m) if m.is_dir() => Err(io::Error::new(
            io::ErrorKind::IsADirectory,
            format!("{} is a directory", target.display()),
        )),
        // A pipe or a device: write in place; there is no file to replace.
        Ok(m) if !m.is_file() => {
            let mut f = OpenOptions::new().write(true).open(&target)?;
            f.write_all(contents)?;
            f.flush()
        }
        Ok(m) => replace(&target, contents, Some(&m)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => replace(&target, contents, None),
        Err(e) => Err(e),
    }
}

/// Writes a temporary file beside `target` and renames it over `target`, keeping `old`'s
/// permissions and, where allowed, its owner.
fn replace(target: &Path, contents: &[u8], old: Option<&fs::Metadata>) -> io::Result<()> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // O_EXCL, O_NOFOLLOW and a random name: tempfile's guarantees.
    let mut tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(&dir)?;
    let tmp_path = tmp.path().to_path_buf();
    register(&tmp_path);
    let result = (|| {
        tmp.write_all(contents)?;
        if let Some(old) = old {
            tmp.as_file().set_permissions(old.permissions())?;
            keep_owner(tmp.as_file(), old);
        }
        tmp.as_file().sync_all()?;
        tmp.persist(target).map_err(|e| e.error)?;
        // The rename itself is durable once the directory is synced.
        File::open(&dir)?.sync_all()
    })();
    unregister(&tmp_path);
    // On an error before the rename the temporary file is removed when `tmp` drops.
    result
}

/// Gives the new file the replaced file's owner and group; a process that may not (not root,
/// not the owner) leaves the new file its own, as any editor does.
fn keep_owner(file: &File, old: &fs::Metadata) {
    use std::os::unix::fs::MetadataExt;
    let _ = std::os::unix::fs::fchown(file, Some(old.uid()), Some(old.gid()));
}

fn register(path: &Path) {
    if let Ok(mut t) = TEMPORARIES.lock() {
        t.push(path.to_path_buf());
    }
}

fn unregister(path: &Path) {
    if let Ok(mut t) = TEMPORARIES.lock() {
        t.retain(|p| p != path);
    }
}

/// Installs a handler for SIGINT and SIGTERM that removes the temporary files being written
/// and exits with status 130. Call it once, early, in a program that writes outputs.
pub fn remove_temporaries_on_signal() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        if let Ok(t) = TEMPORARIES.lock() {
            for p in t.iter() {
                let _ = fs::remove_file(p);
            }
        }
        std::process::exit(130);
    })
}
