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
//!
//! **Run directories.** [`write_directory`] writes a set of files as one directory, all or
//! nothing: the files go into a new temporary directory beside the target (each synced), which
//! then takes the target's place in one step (on Linux, `renameat2(RENAME_EXCHANGE)` swaps it
//! with the previous run, which is then removed; a missing target is a plain rename). After
//! any interruption the target holds the previous complete run or the new one, never a mix; a
//! SIGKILL may leave a `.NAME.*.tmp` directory beside it, which SIGINT and SIGTERM do not. A
//! target that exists must be a previous run (it holds the marker file [`RUN_MARKER`]) or an
//! empty directory: anything else is refused, so a mistyped `--out` never deletes a user's
//! files.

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
/// use dea_scene::files::{read_bounded, ReadError};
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
/// use dea_scene::files::write_whole;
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

/// The directory that holds `target` (`.` for a bare name) and `target`'s file name: where its
/// temporary file or directory is made, and the stem of that temporary's name.
fn beside(target: &Path) -> (PathBuf, String) {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    (dir, name)
}

/// Writes a temporary file beside `target` and renames it over `target`, keeping `old`'s
/// permissions and, where allowed, its owner.
fn replace(target: &Path, contents: &[u8], old: Option<&fs::Metadata>) -> io::Result<()> {
    let (dir, name) = beside(target);
    // O_EXCL, O_NOFOLLOW and a random name: tempfile's guarantees.
    let mut tmp = registered(
        || {
            tempfile::Builder::new()
                .prefix(&format!(".{name}."))
                .suffix(".tmp")
                .tempfile_in(&dir)
        },
        |t| t.path().to_path_buf(),
    )?;
    let tmp_path = tmp.path().to_path_buf();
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

/// The file that marks a directory as a run written by [`write_directory`].
pub const RUN_MARKER: &str = ".dea-run";

/// Writes `files` (name and bytes; plain names, no directories) as the directory `dir`, whole
/// or not at all: see the module docs. A `dir` that exists and is neither a previous run nor
/// empty is an error of kind `AlreadyExists`; a name with a path separator is `InvalidInput`.
///
/// # Example
/// ```
/// use dea_scene::files::write_directory;
/// let tmp = tempfile::tempdir()?;
/// let out = tmp.path().join("out");
/// write_directory(&out, &[("a.csv".into(), b"x\n".to_vec())])?;
/// write_directory(&out, &[("b.csv".into(), b"y\n".to_vec())])?;
/// // The second run replaced the first whole.
/// assert!(!out.join("a.csv").exists());
/// assert_eq!(std::fs::read(out.join("b.csv"))?, b"y\n");
/// // A directory of someone's own files is never replaced.
/// let mine = tmp.path().join("mine");
/// std::fs::create_dir(&mine)?;
/// std::fs::write(mine.join("thesis.tex"), b"...")?;
/// assert!(write_directory(&mine, &[]).is_err());
/// # Ok::<(), std::io::Error>(())
/// ```
pub fn write_directory(dir: &Path, files: &[(String, Vec<u8>)]) -> io::Result<()> {
    for (name, _) in files {
        if name.is_empty()
            || name.contains('/')
            || name == "."
            || name == ".."
            || name == RUN_MARKER
        {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{name:?} is not a plain file name"),
            ));
        }
    }
    let (target, exists) = run_target(dir)?;
    let (parent, name) = beside(&target);
    let tmp = registered(
        || {
            tempfile::Builder::new()
                .prefix(&format!(".{name}."))
                .suffix(".tmp")
                .tempdir_in(&parent)
        },
        |t| t.path().to_path_buf(),
    )?;
    let tmp_path = tmp.path().to_path_buf();
    let result = (|| {
        for (file, bytes) in files {
            let mut f = OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(tmp_path.join(file))?;
            f.write_all(bytes)?;
            f.sync_all()?;
        }
        File::create(tmp_path.join(RUN_MARKER))?.sync_all()?;
        File::open(&tmp_path)?.sync_all()?;
        // The signal handler takes this lock before it removes temporaries, so it never
        // removes a directory while it is being swapped into place.
        let swap = TEMPORARIES.lock();
        if exists {
            exchange(&tmp_path, &target)?;
        } else {
            fs::rename(&tmp_path, &target)?;
        }
        drop(swap);
        File::open(&parent)?.sync_all()
    })();
    // After an exchange the temporary path holds the previous run; either way it goes.
    let _ = fs::remove_dir_all(&tmp_path);
    unregister(&tmp_path);
    drop(tmp);
    result
}

/// Checks that `dir` may receive a run: it is missing, empty, or a previous run (see
/// [`write_directory`]); `--out` is checked this way before any study is computed.
pub fn check_directory(dir: &Path) -> io::Result<()> {
    run_target(dir).map(|_| ())
}

/// The final target of a run directory, and whether it exists (as an empty directory or a
/// previous run).
fn run_target(dir: &Path) -> io::Result<(PathBuf, bool)> {
    let target = resolve_links(dir)?;
    let exists = match fs::metadata(&target) {
        Ok(m) if m.is_dir() => {
            let previous = target.join(RUN_MARKER).is_file();
            if !previous && fs::read_dir(&target)?.next().is_some() {
                return Err(io::Error::new(
                    io::ErrorKind::AlreadyExists,
                    format!(
                        "{} exists and is not a dea run (no {RUN_MARKER} in it): choose a new directory, or empty it",
                        target.display()
                    ),
                ));
            }
            true
        }
        Ok(_) => {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                format!("{} exists and is not a directory", target.display()),
            ));
        }
        Err(e) if e.kind() == io::ErrorKind::NotFound => false,
        Err(e) => return Err(e),
    };
    Ok((target, exists))
}

/// Swaps two directories in one step.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    use rustix::fs::{CWD, RenameFlags, renameat_with};
    match renameat_with(CWD, a, CWD, b, RenameFlags::EXCHANGE) {
        Ok(()) => Ok(()),
        // A file system without the exchange: two renames, with a moment without the target.
        Err(rustix::io::Errno::INVAL | rustix::io::Errno::NOSYS) => exchange_by_renames(a, b),
        Err(e) => Err(e.into()),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(a: &Path, b: &Path) -> io::Result<()> {
    exchange_by_renames(a, b)
}

fn exchange_by_renames(a: &Path, b: &Path) -> io::Result<()> {
    let old = a.with_extension("old");
    fs::rename(b, &old)?;
    fs::rename(a, b)?;
    fs::rename(&old, a)
}

/// Makes a temporary and registers it for the signal handler in one step under the registry's
/// lock: the handler, which holds that lock from the moment it starts until the process exits,
/// either runs first (and nothing is made) or sees the temporary and removes it.
fn registered<T>(
    make: impl FnOnce() -> io::Result<T>,
    path_of: impl Fn(&T) -> PathBuf,
) -> io::Result<T> {
    let mut t = TEMPORARIES
        .lock()
        .map_err(|_| io::Error::other("the registry of temporary files is poisoned"))?;
    let made = make()?;
    t.push(path_of(&made));
    Ok(made)
}

fn unregister(path: &Path) {
    if let Ok(mut t) = TEMPORARIES.lock() {
        t.retain(|p| p != path);
    }
}

/// Installs a handler for SIGINT and SIGTERM that removes the temporary files being written
/// and exits with status 130. Call it once, early, in a program that writes outputs. The
/// handler keeps the registry locked until the process has exited, so no other thread makes a
/// new temporary or swaps a run directory into place after it has started.
pub fn remove_temporaries_on_signal() -> Result<(), ctrlc::Error> {
    ctrlc::set_handler(|| {
        let guard = TEMPORARIES.lock();
        if let Ok(t) = &guard {
            for p in t.iter() {
                if p.is_dir() {
                    // Another thread may still be writing a file into the directory until it
                    // next needs the registry (which this handler holds): try again until the
                    // directory is gone (at most about ten seconds).
                    for _ in 0..10_000 {
                        if fs::remove_dir_all(p).is_ok() || !p.exists() {
                            break;
                        }
                        std::thread::sleep(std::time::Duration::from_millis(1));
                    }
                } else {
                    let _ = fs::remove_file(p);
                }
            }
        }
        std::process::exit(130);
    })
}
