//! Reading and writing packings: `disks.csv` (`id,x,y,radius`, shortest round-trip f64),
//! `packing.json` ([`PackingMeta`]) and contact tables. Every file is written atomically
//! (a temporary file in the same folder, then a rename), so an interrupted run loses nothing
//! that was there before.

use crate::contact::Contact;
use crate::geometry::{Arena, Disks, Vec2};
use crate::packing::{Packing, PackingMeta};
use crate::{IsojamError, Result};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> IsojamError + '_ {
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

/// `disks.csv` text: header `id,x,y,radius`, one row per disk, f64 in Rust's shortest
/// round-trip form (parsing gives back the same bits).
pub fn disks_csv(disks: &Disks) -> String {
    let mut s = String::from("id,x,y,radius\n");
    for i in 0..disks.len() {
        let p = disks.pos[i];
        s.push_str(&format!("{i},{:?},{:?},{:?}\n", p.x, p.y, disks.radius[i]));
    }
    s
}

/// Contact table text: header `i,j,nx,ny,overlap,force`, `j = -1` for the wall.
pub fn contacts_csv(contacts: &[Contact]) -> String {
    let mut s = String::from("i,j,nx,ny,overlap,force\n");
    for c in contacts {
        s.push_str(&format!(
            "{},{},{:?},{:?},{:?},{:?}\n",
            c.i, c.j, c.normal.x, c.normal.y, c.overlap, c.force
        ));
    }
    s
}

/// The SHA-256 of `text`, in hexadecimal.
pub fn sha256_hex(text: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(text)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Writes `DIR/disks.csv` and `DIR/packing.json`, the record carrying the checksum of the disks
/// file (so a half-replaced pair, or a disks file cut or edited, is found on reading).
pub fn write_packing(dir: &Path, packing: &Packing) -> Result<()> {
    let csv = disks_csv(&packing.disks);
    let mut meta = packing.meta.clone();
    meta.disks_sha256 = Some(sha256_hex(csv.as_bytes()));
    write_atomic(&dir.join("disks.csv"), csv.as_bytes())?;
    let json = serde_json::to_string_pretty(&meta).map_err(|e| IsojamError::BadInput {
        path: dir.join("packing.json"),
        message: e.to_string(),
    })?;
    write_atomic(&dir.join("packing.json"), json.as_bytes())
}

/// Parses `disks.csv`, checking the header, finiteness, radii and unique, complete ids
/// `0..N` (rows may come in any order; disks are stored by id).
pub fn read_disks_csv(path: &Path) -> Result<Disks> {
    let bad = |message: String| IsojamError::BadInput {
        path: path.to_path_buf(),
        message,
    };
    let mut rdr = csv::Reader::from_path(path).map_err(|e| bad(e.to_string()))?;
    let headers = rdr.headers().map_err(|e| bad(e.to_string()))?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| {
                bad(format!(
                    "missing column `{name}` (header must be id,x,y,radius)"
                ))
            })
    };
    let (ci, cx, cy, cr) = (col("id")?, col("x")?, col("y")?, col("radius")?);
    let mut rows: Vec<(usize, Vec2, f64)> = Vec::new();
    let mut seen = BTreeSet::new();
    for (line, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| bad(e.to_string()))?;
        let row = line + 2;
        let field = |c: usize, name: &str| -> Result<f64> {
            let txt = rec
                .get(c)
                .ok_or_else(|| bad(format!("row {row}: missing `{name}`")))?;
            let v: f64 = txt
                .trim()
                .parse()
                .map_err(|_| bad(format!("row {row}: `{name}` = {txt:?} is not a number")))?;
            if !v.is_finite() {
                return Err(bad(format!("row {row}: `{name}` = {txt} is not finite")));
            }
            Ok(v)
        };
        let id_txt = rec.get(ci).unwrap_or("").trim();
        let id: usize = id_txt.parse().map_err(|_| {
            bad(format!(
                "row {row}: `id` = {id_txt:?} is not a non-negative integer"
            ))
        })?;
        if !seen.insert(id) {
            return Err(bad(format!("row {row}: duplicate id {id}")));
        }
        let (x, y, r) = (field(cx, "x")?, field(cy, "y")?, field(cr, "radius")?);
        if r <= 0.0 {
            return Err(bad(format!("row {row}: `radius` = {r} must be > 0")));
        }
        rows.push((id, Vec2::new(x, y), r));
    }
    let n = rows.len();
    if let Some(&missing) = (0..n).collect::<BTreeSet<_>>().difference(&seen).next() {
        return Err(bad(format!("ids must be 0..{n}; id {missing} is missing")));
    }
    rows.sort_by_key(|r| r.0);
    Disks::new(
        rows.iter().map(|r| r.1).collect(),
        rows.iter().map(|r| r.2).collect(),
    )
}

/// Reads `DIR/disks.csv` and `DIR/packing.json`, checking that every disk lies inside the
/// arena (`|x| < r_a`) and that the record matches the disks: its N, the checksum of the disks
/// file (records written before it existed have none), and the pressure recomputed from the
/// contacts (to 1e-6: a disk moved or a packing swapped for another shows).
pub fn read_packing(dir: &Path) -> Result<Packing> {
    let dpath = dir.join("disks.csv");
    let disks = read_disks_csv(&dpath)?;
    let jpath = dir.join("packing.json");
    let text = std::fs::read_to_string(&jpath).map_err(io_err(&jpath))?;
    let meta: PackingMeta = serde_json::from_str(&text).map_err(|e| IsojamError::BadInput {
        path: jpath.clone(),
        message: e.to_string(),
    })?;
    if meta.n != disks.len() {
        return Err(IsojamError::BadInput {
            path: jpath,
            message: format!("n = {} but disks.csv has {} disks", meta.n, disks.len()),
        });
    }
    let arena = Arena::new(meta.arena_radius, meta.wall)?;
    if let Some(i) = (0..disks.len()).find(|&i| disks.pos[i].norm() >= arena.radius) {
        return Err(IsojamError::BadInput {
            path: dir.join("disks.csv"),
            message: format!(
                "disk {i} at distance {} lies outside the arena of radius {}",
                disks.pos[i].norm(),
                arena.radius
            ),
        });
    }
    if let Some(sum) = &meta.disks_sha256 {
        let bytes = std::fs::read(&dpath).map_err(io_err(&dpath))?;
        if &sha256_hex(&bytes) != sum {
            return Err(IsojamError::BadInput {
                path: dpath,
                message: "does not match the checksum recorded in packing.json (cut, edited or replaced without its record): regenerate the packing".into(),
            });
        }
    }
    let packing = Packing { disks, arena, meta };
    let c = packing.contacts();
    let p = crate::observables::pressure(&packing.disks, &c, &packing.arena);
    let recorded = packing.meta.pressure;
    if (p - recorded).abs() > 1e-6 * recorded.abs() + 1e-300 {
        return Err(IsojamError::BadInput {
            path: jpath,
            message: format!(
                "records P = {recorded:e} but the disks give P = {p:e}: the record belongs to another state"
            ),
        });
    }
    Ok(packing)
}
