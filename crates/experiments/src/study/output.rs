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
    let staging = dir.join(STAGING);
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
    recover(dir)?;
    let staging = dir.join(STAGING);
    let stage = || -> std::io::Result<()> {
        std::fs::create_dir_all(&staging)?;
        for f in files {
            let p = staging.join(&f.path);
            if let Some(parent) = p.parent() {
                std::fs::create_dir_all(parent)?;
            }
            let mut h = std::fs::File::create(&p)?;
            h.write_all(&f.bytes)?;
            h.sync_all()?;
        }
        let list: String = files
            .iter()
            .map(|f| format!("{}\n", f.path.display()))
            .collect();
        write_atomically(&staging.join(JOURNAL), list.as_bytes())
    };
    if let Err(e) = stage() {
        let _ = std::fs::remove_dir_all(&staging);
        return Err(io_error(
            dir,
            format!("the output set was not written: {e}"),
        ));
    }
    recover(dir)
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
