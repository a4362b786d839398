//! Reading result folders: the studies' manifests, CSV tables and JSON summaries, each
//! checked against what its study writes (`docs/studies.md`), every failure an error that
//! names the file, the column and the row.

use crate::PlotError;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The studies whose folders the figures read, in the order the report shows them.
pub const STUDIES: [&str; 7] = [
    "population",
    "convergence",
    "tracking",
    "table2",
    "sensitivity",
    "robustness",
    "tuning-variance",
];

/// The command that makes study `name`'s folder under `results`.
pub fn study_command(results: &Path, name: &str) -> String {
    let out = results.join(name);
    match name {
        "convergence" => format!(
            "auvlab study convergence --quick --from {} --out {}",
            results.join("population").display(),
            out.display()
        ),
        "tracking" => format!("auvlab study tracking --out {}", out.display()),
        _ => format!("auvlab study {name} --quick --out {}", out.display()),
    }
}

/// One study's result folder, its manifest read and checked.
#[derive(Debug, Clone)]
pub struct StudyDir {
    /// The study's name.
    pub name: String,
    /// The folder.
    pub dir: PathBuf,
    /// The results folder it lives in.
    pub results: PathBuf,
    /// `manifest.json` as written.
    pub manifest: Value,
}

impl StudyDir {
    /// Opens `results/NAME`: `Ok(None)` when the folder is absent; an error when it holds
    /// no manifest, another study's manifest, or an unfinished study.
    pub fn open(results: &Path, name: &str) -> Result<Option<StudyDir>, PlotError> {
        let dir = results.join(name);
        if !dir.is_dir() {
            return Ok(None);
        }
        let path = dir.join("manifest.json");
        let command = study_command(results, name);
        if !path.is_file() {
            return Err(PlotError::Missing {
                file: path,
                command,
            });
        }
        let manifest = read_json(&path)?;
        let study = manifest.get("study").and_then(Value::as_str).unwrap_or("");
        if study != name {
            return Err(PlotError::data(
                &path,
                format!(
                    "field `study` is {study:?}, not {name:?}: this folder holds another study's \
                     results (make it with `{command}`)"
                ),
            ));
        }
        if manifest.get("complete").and_then(Value::as_bool) == Some(false) {
            let done = manifest
                .get("runs_done")
                .and_then(Value::as_u64)
                .unwrap_or(0);
            let total = manifest
                .get("runs_total")
                .and_then(Value::as_u64)
                .unwrap_or(0);
            return Err(PlotError::data(
                &path,
                format!(
                    "field `complete` is false ({done} of {total} runs): rerun `{command}` to finish \
                     the study (it resumes), or `auvlab merge` its shards"
                ),
            ));
        }
        Ok(Some(StudyDir {
            name: name.to_string(),
            dir,
            results: results.to_path_buf(),
            manifest,
        }))
    }

    /// `results/NAME` opened, absent being an error that names `file` and the command.
    pub fn require(results: &Path, name: &str, file: &str) -> Result<StudyDir, PlotError> {
        StudyDir::open(results, name)?.ok_or_else(|| PlotError::Missing {
            file: results.join(name).join(file),
            command: study_command(results, name),
        })
    }

    /// The command that makes this folder.
    pub fn command(&self) -> String {
        study_command(&self.results, &self.name)
    }

    /// A file of the folder, which must exist.
    pub fn file(&self, rel: &str) -> Result<PathBuf, PlotError> {
        let p = self.dir.join(rel);
        if p.is_file() {
            Ok(p)
        } else {
            Err(PlotError::Missing {
                file: p,
                command: self.command(),
            })
        }
    }

    /// A CSV file of the folder.
    pub fn csv(&self, rel: &str) -> Result<Csv, PlotError> {
        Csv::read(&self.file(rel)?, &self.command())
    }

    /// A JSON file of the folder.
    pub fn json(&self, rel: &str) -> Result<Value, PlotError> {
        read_json(&self.file(rel)?)
    }

    /// The provenance of the manifest: program, git revision, command.
    pub fn provenance(&self) -> (String, String, String) {
        let p = self.manifest.get("provenance");
        let s = |k: &str| {
            p.and_then(|p| p.get(k))
                .and_then(Value::as_str)
                .unwrap_or("(not recorded)")
                .to_string()
        };
        (s("program"), s("git_revision"), s("command"))
    }
}

/// Reads a JSON file.
pub fn read_json(path: &Path) -> Result<Value, PlotError> {
    let text = std::fs::read_to_string(path).map_err(|e| PlotError::io(path, e))?;
    serde_json::from_str(&text).map_err(|e| PlotError::data(path, format!("not valid JSON: {e}")))
}

/// A CSV table read whole, with its header, for column access by name.
#[derive(Debug, Clone)]
pub struct Csv {
    /// The file.
    pub path: PathBuf,
    /// The command that makes it (for the error messages).
    pub command: String,
    /// The header.
    pub headers: Vec<String>,
    /// The rows.
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    /// Reads `path` (which the command `command` makes).
    pub fn read(path: &Path, command: &str) -> Result<Csv, PlotError> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_path(path)
            .map_err(|e| PlotError::io(path, e))?;
        let headers: Vec<String> = r
            .headers()
            .map_err(|e| PlotError::data(path, format!("header: {e}")))?
            .iter()
            .map(|h| h.trim().to_string())
            .collect();
        let mut rows = Vec::new();
        for (i, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| PlotError::data(path, format!("row {}: {e}", i + 1)))?;
            rows.push(rec.iter().map(|f| f.trim().to_string()).collect());
        }
        Ok(Csv {
            path: path.to_path_buf(),
            command: command.to_string(),
            headers,
            rows,
        })
    }

    /// The index of column `name`; an error naming it when the file has no such column.
    pub fn col(&self, name: &str) -> Result<usize, PlotError> {
        self.headers.iter().position(|h| h == name).ok_or_else(|| {
            PlotError::data(
                &self.path,
                format!(
                    "has no column `{name}` (its columns: {}); a file from another version? \
                     Remake it with `{}`",
                    self.headers.join(","),
                    self.command
                ),
            )
        })
    }

    /// Whether the file has column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.headers.iter().any(|h| h == name)
    }

    /// The text of row `row`, column `col`.
    pub fn text(&self, row: usize, col: usize) -> &str {
        self.rows[row].get(col).map_or("", String::as_str)
    }

    /// A number that may be absent: an empty field, `NaN` or an infinity read as `None`; any
    /// other text that is not a number is an error naming the row and column.
    pub fn opt(&self, row: usize, col: usize) -> Result<Option<f64>, PlotError> {
        let s = self.text(row, col);
        if s.is_empty() {
            return Ok(None);
        }
        let v: f64 = s.parse().map_err(|_| {
            PlotError::data(
                &self.path,
                format!(
                    "row {}, column `{}`: {s:?} is not a number",
                    row + 1,
                    self.headers[col]
                ),
            )
        })?;
        Ok(v.is_finite().then_some(v))
    }

    /// A number that must be there and finite.
    pub fn num(&self, row: usize, col: usize) -> Result<f64, PlotError> {
        self.opt(row, col)?.ok_or_else(|| {
            PlotError::data(
                &self.path,
                format!(
                    "row {}, column `{}`: {:?} is not a finite number",
                    row + 1,
                    self.headers[col],
                    self.text(row, col)
                ),
            )
        })
    }

    /// An error about this file.
    pub fn error(&self, message: impl Into<String>) -> PlotError {
        PlotError::data(&self.path, message)
    }
}
