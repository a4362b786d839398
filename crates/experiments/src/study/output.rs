//! Writing results: one file atomically, a set of files as a set, numbers as text.
//!
//! A result is usually several files (`runs.csv`, `summary.json`, the tables…) that must
//! agree. [`write_set`] stages every file of the set beside the destination, then writes a
//! journal naming them, then renames them into place and removes the journal. A failure
//! while staging (a full disk, say) removes the staged files and leaves the previous set
//! untouched; a process killed between the journal and the last rename leaves the journal,
//! and the next [`recover`] of that folder (every study calls it first) finishes the
//! renames. So a reader who calls [`recover`] never sees a new file beside an old one.

use crate::ExperimentError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Folder (inside the destination) where a set is staged.
const STAGING: &str = ".staging";
/// The journal: the staged files to rename, one relative path per line.
const JOURNAL: &str = "COMMIT";

/// One file of an output set: a path relative to the set's folder and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OutputFile {
    /// Relative path (may contain sub-folders).
    pub path: PathBuf,
    /// Contents.
    pub bytes: Vec<u8>,
}

impl OutputFile {
    /// A file of text.
    pub fn text(path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            bytes: text.into().into_bytes(),
        }
    }
}

/// An I/O error on `path` as an [`ExperimentError::Output`].
pub(crate) fn io_error(path: &Path, e: impl std::fmt::Display) -> ExperimentError {
    ExperimentError::Output {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file beside it, flushed to disk, then
/// renamed over `path` (the parent folder is created). A failure leaves `path` as it was
/// and removes the temporary file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(d) = dir {
        std::fs::create_dir_all(d)?;
    }
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let written = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    match written.and_then(|()| std::fs::rename(&tmp, path)) {
        Ok(()) => Ok(()),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

/// Finishes or discards an interrupted [`write_set`] in `dir`: with a journal, the staged
/// files it names are renamed into place (the set was complete); without one, the staging
/// folder is removed (the set never started to replace the old one).
pub fn recover(dir: &Path) -> Result<(), ExperimentError> {
    recover_named(dir, STAGING)
}

/// [`recover`] of the staging folder `dir/staging` ([`SetWriter::begin_named`]).
pub fn recover_named(dir: &Path, staging: &str) -> Result<(), ExperimentError> {
    let staging = dir.join(staging);
    if !staging.exists() {
        return Ok(());
    }
    let journal = staging.join(JOURNAL);
    if journal.exists() {
        let text = std::fs::read_to_string(&journal).map_err(|e| io_error(&journal, e))?;
        for rel in text.lines().filter(|l| !l.is_empty()) {
            let from = staging.join(rel);
            let to = dir.join(rel);
            if from.exists() {
                if let Some(p) = to.parent() {
                    std::fs::create_dir_all(p).map_err(|e| io_error(p, e))?;
                }
                std::fs::rename(&from, &to).map_err(|e| io_error(&to, e))?;
            }
        }
    }
    std::fs::remove_dir_all(&staging).map_err(|e| io_error(&staging, e))
}

/// Writes `files` into `dir` as a set (module docs): either every file is new or, after a
/// failure, every file is as it was.
pub fn write_set(dir: &Path, files: &[OutputFile]) -> Result<(), ExperimentError> {
    let mut set = SetWriter::begin(dir)?;
    for f in files {
        set.add(f)?;
    }
    set.commit()
}

/// A set of files written one by one — whole ([`SetWriter::add`]) or streamed
/// ([`SetWriter::create`], for outputs too long to hold in memory) — into a staging folder
/// and moved into place together by [`SetWriter::commit`] (the journal protocol of
/// [`write_set`]). Dropped without a commit (an error, a full disk), it removes the staging
/// folder: the previous set stays as it was and no hidden file is left behind.
#[derive(Debug)]
pub struct SetWriter {
    dir: PathBuf,
    staging: PathBuf,
    files: Vec<PathBuf>,
    committed: bool,
}

impl SetWriter {
    /// Starts a set in `dir`, staged in `dir/.staging` (an interrupted earlier set there is
    /// finished or discarded first, [`recover`]).
    pub fn begin(dir: &Path) -> Result<Self, ExperimentError> {
        Self::begin_named(dir, STAGING)
    }

    /// As [`SetWriter::begin`] with the staging folder `dir/staging` (several sets that
    /// share a folder — files named by the user, such as `simulate --out run.csv` — each
    /// stage in their own, `.run.csv.staging`).
    pub fn begin_named(dir: &Path, staging: &str) -> Result<Self, ExperimentError> {
        let dir = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir
        };
        recover_named(dir, staging)?;
        let staging = dir.join(staging);
        std::fs::create_dir_all(&staging)
            .map_err(|e| io_error(dir, format!("the output set was not written: {e}")))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            staging,
            files: Vec::new(),
            committed: false,
        })
    }

    fn staged(&mut self, rel: &Path) -> Result<PathBuf, ExperimentError> {
        let p = self.staging.join(rel);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).map_err(|e| self.failed(e))?;
        }
        self.files.push(rel.to_path_buf());
        Ok(p)
    }

    fn failed(&self, e: impl std::fmt::Display) -> ExperimentError {
        io_error(&self.dir, format!("the output set was not written: {e}"))
    }

    /// Adds a whole file to the set.
    pub fn add(&mut self, f: &OutputFile) -> Result<(), ExperimentError> {
        let p = self.staged(&f.path)?;
        (|| -> std::io::Result<()> {
            let mut h = std::fs::File::create(&p)?;
            h.write_all(&f.bytes)?;
            h.sync_all()
        })()
        .map_err(|e| self.failed(e))
    }

    /// Opens a file of the set for streaming (relative path `rel`); finish it with
    /// [`SetWriter::close`].
    pub fn create(
        &mut self,
        rel: impl AsRef<Path>,
    ) -> Result<std::io::BufWriter<std::fs::File>, ExperimentError> {
        let p = self.staged(rel.as_ref())?;
        std::fs::File::create(&p)
            .map(|f| std::io::BufWriter::with_capacity(1 << 16, f))
            .map_err(|e| self.failed(e))
    }

    /// Flushes a streamed file to disk.
    pub fn close(&self, w: std::io::BufWriter<std::fs::File>) -> Result<(), ExperimentError> {
        w.into_inner()
            .map_err(|e| self.failed(e.error()))
            .and_then(|f| f.sync_all().map_err(|e| self.failed(e)))
    }

    /// Writes the journal and moves every file into place.
    pub fn commit(mut self) -> Result<(), ExperimentError> {
        let list: String = self
            .files
            .iter()
            .map(|f| format!("{}\n", f.display()))
            .collect();
        write_atomically(&self.staging.join(JOURNAL), list.as_bytes())
            .map_err(|e| self.failed(e))?;
        self.committed = true;
        let name = self
            .staging
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| STAGING.into());
        recover_named(&self.dir, &name)
    }
}

impl Drop for SetWriter {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Checks that the file `path` can be written before any work starts: it is not a folder,
/// its folder is created and a probe file written and removed there.
pub fn check_file_writable(path: &Path) -> Result<(), ExperimentError> {
    if path.as_os_str().is_empty() || path.is_dir() || path.to_string_lossy().ends_with('/') {
        return Err(io_error(path, "is a folder, not a file name"));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    check_writable(dir)?;
    if path.exists() {
        std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| io_error(path, format!("cannot write: {e}")))?;
    }
    Ok(())
}

/// An advisory lock on an output (`DIR/.lock`, or `.NAME.lock` beside a file), held while
/// the value lives: a second process that asks for it is refused. The lock is the
/// operating system's (`flock`), so a killed holder leaves no stuck lock (the file, with
/// its stale pid, may stay; the next holder takes it over). Released and removed on drop.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
    file: Option<std::fs::File>,
}

impl OutputLock {
    /// Takes the lock of the output folder `dir` (`dir/.lock`; the folder is created).
    pub fn folder(dir: &Path) -> Result<Self, ExperimentError> {
        std::fs::create_dir_all(dir).map_err(|e| io_error(dir, format!("cannot create: {e}")))?;
        Self::at(&dir.join(".lock"), dir)
    }

    /// Takes the lock of the output file `path` (`.NAME.lock` in its folder).
    pub fn file(path: &Path) -> Result<Self, ExperimentError> {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "out".into());
        Self::at(&path.with_file_name(format!(".{name}.lock")), path)
    }

    fn at(lock: &Path, what: &Path) -> Result<Self, ExperimentError> {
        // A holder that removes the file as it releases it may leave us locking a file that
        // is no longer at `lock`: check, and try again.
        for _ in 0..100 {
            let file = std::fs::OpenOptions::new()
                .read(true)
                .write(true)
                .create(true)
                .truncate(false)
                .open(lock)
                .map_err(|e| io_error(lock, format!("cannot create the lock file: {e}")))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let holder = std::fs::read_to_string(lock).unwrap_or_default();
                    let holder = holder.trim();
                    return Err(ExperimentError::Study {
                        field: "out".into(),
                        message: format!(
                            "{} is being written by another process{} (lock {}); wait for it \
                             to finish or choose another output",
                            what.display(),
                            if holder.is_empty() {
                                String::new()
                            } else {
                                format!(" (pid {holder})")
                            },
                            lock.display()
                        ),
                    });
                }
                Err(std::fs::TryLockError::Error(e)) => {
                    return Err(io_error(lock, format!("cannot lock: {e}")));
                }
            }
            if !same_file(&file, lock) {
                continue;
            }
            let mut file = file;
            (|| -> std::io::Result<()> {
                file.set_len(0)?;
                file.write_all(format!("{}\n", std::process::id()).as_bytes())?;
                file.flush()
            })()
            .map_err(|e| io_error(lock, format!("cannot write the lock file: {e}")))?;
            return Ok(Self {
                path: lock.to_path_buf(),
                file: Some(file),
            });
        }
        Err(io_error(lock, "the lock file keeps being replaced"))
    }
}

#[cfg(unix)]
fn same_file(file: &std::fs::File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_file: &std::fs::File, path: &Path) -> bool {
    path.exists()
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        // Remove while holding the lock, then release (a waiter that opened the old file
        // sees it is gone and opens a new one).
        let _ = std::fs::remove_file(&self.path);
        self.file.take();
    }
}

/// Bytes free for an unprivileged writer on the file system that holds `path` (its
/// nearest existing ancestor), when the platform says.
pub fn available_space(path: &Path) -> Option<u64> {
    let mut p = if path.as_os_str().is_empty() {
        Path::new(".")
    } else {
        path
    };
    while !p.exists() {
        p = match p.parent() {
            Some(q) if !q.as_os_str().is_empty() => q,
            _ => Path::new("."),
        };
    }
    #[cfg(unix)]
    {
        rustix::fs::statvfs(p)
            .ok()
            .map(|s| s.f_bavail.saturating_mul(s.f_frsize))
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// Memory available to a new allocation (Linux: `MemAvailable` of `/proc/meminfo`), when
/// known.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

/// A byte count for messages: `12.3 GB`.
pub fn human_bytes(b: f64) -> String {
    const UNITS: [&str; 6] = ["B", "kB", "MB", "GB", "TB", "PB"];
    let mut v = b;
    let mut u = 0;
    while v >= 1000.0 && u + 1 < UNITS.len() {
        v /= 1000.0;
        u += 1;
    }
    if u == 0 {
        format!("{v:.0} B")
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// Checks that `dir` can hold results before any work starts: creates it, and writes and
/// removes a probe file. A file in its place or a read-only folder is an error naming it.
pub fn check_writable(dir: &Path) -> Result<(), ExperimentError> {
    if dir.exists() && !dir.is_dir() {
        return Err(io_error(dir, "exists and is not a folder"));
    }
    std::fs::create_dir_all(dir).map_err(|e| io_error(dir, format!("cannot create: {e}")))?;
    let probe = dir.join(format!(".probe{}", std::process::id()));
    std::fs::write(&probe, b"probe").map_err(|e| io_error(dir, format!("cannot write: {e}")))?;
    std::fs::remove_file(&probe).map_err(|e| io_error(&probe, e))
}

/// A number as CSV text: Rust's shortest representation that reads back to the same bits,
/// in exponent form outside 1e-4 ≤ |v| < 1e15 (so columns stay short).
pub fn fmt_f64(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// An optional number as CSV text: [`fmt_f64`], or an empty field when absent.
pub fn opt_f64(v: Option<f64>) -> String {
    v.map_or_else(String::new, fmt_f64)
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("auvlab-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_set_replaces_every_file_or_none() {
        let d = tmp("set");
        let set = |a: &str, b: &str| {
            vec![
                OutputFile::text("a.txt", a),
                OutputFile::text("sub/b.txt", b),
            ]
        };
        write_set(&d, &set("1", "1")).unwrap();
        assert_eq!(std::fs::read_to_string(d.join("sub/b.txt")).unwrap(), "1");
        // A staging that never reached its journal is discarded by the next writer…
        std::fs::create_dir_all(d.join(STAGING)).unwrap();
        std::fs::write(d.join(STAGING).join("a.txt"), "half").unwrap();
        recover(&d).unwrap();
        assert_eq!(std::fs::read_to_string(d.join("a.txt")).unwrap(), "1");
        // …one killed after its journal is rolled forward whole.
        std::fs::create_dir_all(d.join(STAGING).join("sub")).unwrap();
        std::fs::write(d.join(STAGING).join("a.txt"), "2").unwrap();
        std::fs::write(d.join(STAGING).join("sub/b.txt"), "2").unwrap();
        std::fs::write(d.join(STAGING).join(JOURNAL), "a.txt\nsub/b.txt\n").unwrap();
        // (the kill came after the first rename)
        std::fs::rename(d.join(STAGING).join("a.txt"), d.join("a.txt")).unwrap();
        recover(&d).unwrap();
        assert_eq!(std::fs::read_to_string(d.join("a.txt")).unwrap(), "2");
        assert_eq!(std::fs::read_to_string(d.join("sub/b.txt")).unwrap(), "2");
        assert!(!d.join(STAGING).exists());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn a_set_dropped_before_its_commit_leaves_the_old_files_and_nothing_hidden() {
        let d = tmp("dropped");
        write_set(&d, &[OutputFile::text("a.txt", "old")]).unwrap();
        {
            let mut set = SetWriter::begin(&d).unwrap();
            let mut w = set.create("a.txt").unwrap();
            w.write_all(b"half of a new file").unwrap();
            set.close(w).unwrap();
            // An error here (a full disk): the set is dropped uncommitted.
        }
        assert_eq!(std::fs::read_to_string(d.join("a.txt")).unwrap(), "old");
        let names: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert_eq!(names, ["a.txt"]);
        let mut set = SetWriter::begin_named(&d, ".b.staging").unwrap();
        set.add(&OutputFile::text("b.txt", "new")).unwrap();
        set.commit().unwrap();
        assert_eq!(std::fs::read_to_string(d.join("b.txt")).unwrap(), "new");
        assert!(!d.join(".b.staging").exists());
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn one_lock_holder_at_a_time_and_none_left_behind() {
        let d = tmp("lock");
        let first = OutputLock::folder(&d).unwrap();
        let pid = std::fs::read_to_string(d.join(".lock")).unwrap();
        assert_eq!(pid.trim(), std::process::id().to_string());
        let e = OutputLock::folder(&d).unwrap_err().to_string();
        assert!(
            e.contains("another process") && e.contains(pid.trim()),
            "{e}"
        );
        drop(first);
        assert!(!d.join(".lock").exists());
        // A stale file (its holder was killed) does not block.
        std::fs::write(d.join(".lock"), "999999\n").unwrap();
        let again = OutputLock::folder(&d).unwrap();
        drop(again);
        let f = d.join("out.toml");
        let held = OutputLock::file(&f).unwrap();
        assert!(d.join(".out.toml.lock").exists());
        assert!(OutputLock::file(&f).is_err());
        drop(held);
        assert!(available_space(&d).is_some_and(|b| b > 0));
        assert_eq!(human_bytes(470e9), "470.0 GB");
        let _ = std::fs::remove_dir_all(&d);
    }

    #[test]
    fn an_unwritable_place_is_refused_up_front() {
        let d = tmp("file");
        std::fs::write(&d, "not a folder").unwrap();
        let e = check_writable(&d).unwrap_err().to_string();
        assert!(e.contains("not a folder"), "{e}");
        let _ = std::fs::remove_file(&d);
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("ab"), "ab");
        assert_eq!(fmt_f64(1e-7), "1e-7");
        assert_eq!(fmt_f64(0.25), "0.25");
    }
}
