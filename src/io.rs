//! Files, independent of what they hold: atomic writes (a temporary file in the same folder,
//! then a rename, so an interrupted run loses nothing that was there before), output-folder
//! locks, reading with the path in the error, CSV rows through serde, SHA-256. The formats
//! themselves belong to their modules (`disks.csv` and `packing.json` to
//! [`crate::packing::files`]).

use crate::{IsojamError, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The [`IsojamError::Io`] of an operation on `path`.
pub fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> IsojamError + '_ {
    move |source| IsojamError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` atomically: a temporary sibling unique to this writer (process id
/// and a per-process counter, so threads writing one path never share it), fsync, rename, and
/// an fsync of the folder so that the rename itself survives a crash. The temporary file is
/// removed on every error path.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    static WRITER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    }
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(
        ".tmp{}-{}",
        std::process::id(),
        WRITER.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
    ));
    let tmp = PathBuf::from(tmp);
    // every error names the file being written (a full disk shows as "I/O error on
    // DIR/claims.csv: No space left on device"), not only its temporary sibling
    let written = (|| {
        let mut f = std::fs::File::create(&tmp).map_err(io_err(path))?;
        f.write_all(bytes).map_err(io_err(path))?;
        f.sync_all().map_err(io_err(path))?;
        std::fs::rename(&tmp, path).map_err(io_err(path))
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
        return written;
    }
    if let Some(dir) = dir {
        // a folder cannot be opened for syncing on every platform; the data is already safe
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
    }
    Ok(())
}

/// Checks, before any work starts, that `dir` can hold the command's output: creates it (and
/// its parents) and writes and removes a probe file there. The error names `dir` and the OS
/// reason (`/proc/forbidden`: "No such file or directory"; a read-only folder: "Permission
/// denied").
pub fn check_writable_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let probe = dir.join(format!(".isojam-probe-{}", std::process::id()));
    let made = std::fs::File::create(&probe)
        .and_then(|mut f| f.write_all(b"probe"))
        .map_err(io_err(dir));
    let _ = std::fs::remove_file(&probe);
    made
}

/// Removes, under `dir` (and its sub-folders, two levels down: the packing cache), the
/// temporary files of [`write_atomic`] left by writers that were killed between creating and
/// renaming them (`NAME.tmpPID-K` whose process PID no longer runs). They are never read,
/// only left behind; a temporary of a live process (a shared packing cache) is kept. Returns
/// how many were removed.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    fn stale(name: &str) -> bool {
        let Some((_, tail)) = name.rsplit_once(".tmp") else {
            return false;
        };
        let Some((pid, k)) = tail.split_once('-') else {
            return false;
        };
        let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
        digits(pid)
            && digits(k)
            && pid != std::process::id().to_string()
            && !Path::new("/proc").join(pid).exists()
    }
    fn walk(dir: &Path, depth: usize) -> usize {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return 0;
        };
        let mut removed = 0;
        for e in entries.flatten() {
            let path = e.path();
            match e.file_type() {
                Ok(t) if t.is_dir() && depth > 0 => removed += walk(&path, depth - 1),
                Ok(t) if t.is_file() && stale(&e.file_name().to_string_lossy()) => {
                    removed += usize::from(std::fs::remove_file(&path).is_ok());
                }
                _ => {}
            }
        }
        removed
    }
    walk(dir, 2)
}

/// The lock file of an output folder (see [`DirLock`]).
pub const LOCK_FILE: &str = ".isojam.lock";

/// An exclusive lock on an output folder, held while a command writes there, so that two
/// commands never interleave their files in one folder. It is an OS advisory lock
/// (`flock`) on `DIR/.isojam.lock`: the kernel releases it when the process ends however it
/// ends (SIGKILL, power loss), so a lock file left behind never blocks a later run. The file
/// holds the pid and command of the holder, for the refusal's message.
#[derive(Debug)]
pub struct DirLock {
    // the lock lives as long as the open file
    _file: std::fs::File,
    path: PathBuf,
}

impl DirLock {
    /// Takes the lock of `dir` (created if missing) for `command`, or refuses at once when
    /// another process holds it: a typed error naming the folder and the holder. Once taken,
    /// the temporary files killed writers left under `dir` are removed
    /// ([`remove_stale_temporaries`]).
    pub fn acquire(dir: &Path, command: &str) -> Result<DirLock> {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        let path = dir.join(LOCK_FILE);
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io_err(&path))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let holder = std::fs::read_to_string(&path).unwrap_or_default();
                let holder = holder.trim();
                return Err(IsojamError::BadInput {
                    path: dir.to_path_buf(),
                    message: format!(
                        "in use by another isojam process ({}): two runs in one folder would interleave their files; wait for it or choose another --out",
                        if holder.is_empty() { "holder unknown" } else { holder }
                    ),
                });
            }
            Err(std::fs::TryLockError::Error(source)) => {
                return Err(IsojamError::Io { path, source });
            }
        }
        // the holder's note: written only once the lock is ours
        let note = format!("pid {} running `{command}`\n", std::process::id());
        file.set_len(0)
            .and_then(|()| file.write_all(note.as_bytes()))
            .map_err(io_err(&path))?;
        // the folder is ours now: what a killed writer left half-made goes
        remove_stale_temporaries(dir);
        Ok(DirLock { _file: file, path })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Serialises `rows` as CSV with a header from the record's field names (serde).
pub fn csv_string<T: serde::Serialize>(rows: &[T]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(|e| IsojamError::BadInput {
            path: "csv".into(),
            message: e.to_string(),
        })?;
    }
    let bytes = w.into_inner().map_err(|e| IsojamError::BadInput {
        path: "csv".into(),
        message: e.to_string(),
    })?;
    String::from_utf8(bytes).map_err(|e| IsojamError::BadInput {
        path: "csv".into(),
        message: e.to_string(),
    })
}

/// Reads CSV rows of `T` (header by field name); `origin` names the source in errors.
pub fn csv_rows<T: serde::de::DeserializeOwned>(text: &str, origin: &str) -> Result<Vec<T>> {
    csv::Reader::from_reader(text.as_bytes())
        .deserialize()
        .enumerate()
        .map(|(k, r)| {
            r.map_err(|e| IsojamError::BadInput {
                path: origin.into(),
                message: format!("row {}: {e}", k + 1),
            })
        })
        .collect()
}

/// The SHA-256 of `text`, in hexadecimal.
pub fn sha256_hex(text: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(text)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The text of the file at `path` (the error names it).
pub fn read_text(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(io_err(path))
}

/// The bytes of the file at `path` (the error names it).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(io_err(path))
}
