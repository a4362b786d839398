//! `cargo xtask tidy`: the repository's written invariants, checked (after rust-analyzer's
//! `xtask/src/tidy.rs`).
//!
//! Each check reads the tree as text (std only; the crate graph from `cargo metadata`) and
//! reports every violation with its file and line, then fails if there was any:
//!
//! * **doc-path**: every `docs/….md` path (and its `#anchor`) named in code or docs, and every
//!   relative Markdown link in `docs/` and the README, exists. Anchors are GitHub's heading
//!   slugs.
//! * **outside-ref**: nothing points outside the repository (a shared folder beside it, an
//!   absolute machine path, a "spec" document users do not have).
//! * **crate-graph**: every normal dependency between workspace crates is allowed by the
//!   crate's row of the table in `docs/ARCHITECTURE.md` ("may depend on"); every workspace crate
//!   has a row.
//! * **unused-dep**: every declared dependency is used (its name, `-` → `_`, followed by `::`
//!   or after `use` / `extern crate`): normal and build dependencies anywhere in the package,
//!   dev-dependencies in tests, benches, examples, doc comments and `#[cfg(test)]` code.
//!   [`UNUSED_DEP_ALLOWED`] lists the exceptions with their reasons.
//! * **lints**: every library crate inherits the workspace lints (`[lints] workspace = true`,
//!   which keeps `missing_docs` on; clippy `-D warnings` enforces it).
//! * **equations**: every file that `docs/equations.md` names exists and every item named
//!   after it is defined in it.
//! * **eq-tag**: the seed paper's equations are tagged in one form, `paper eq. (N)` or
//!   `paper eqs. (N)–(M)`, so `grep "paper eq. (12)"` finds eq. (12) of the paper and nothing
//!   else (other papers' numbers are cited with their authors).
//!
//! This file is the checker: it names the patterns it looks for, so the text checks skip it.

use anyhow::{Context, Result, bail};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One violation: which check, where, what.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct Finding {
    check: &'static str,
    place: String,
    message: String,
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}] {}: {}", self.check, self.place, self.message)
    }
}

/// Dependencies declared but not named in code, on purpose: (package, dependency, reason).
const UNUSED_DEP_ALLOWED: &[(&str, &str, &str)] = &[];

/// Library crates that do not inherit the workspace lints: (package, reason).
const OWN_LINTS_ALLOWED: &[(&str, &str)] = &[(
    "auvlab-benches",
    "its allocation-counting test installs a counting GlobalAlloc, which needs `unsafe`; its \
     manifest keeps the rest of the workspace lints",
)];

/// Folders never scanned (build output, run output, fuzzing corpora).
const SKIP_DIRS: &[&str] = &[
    "target",
    ".git",
    "out",
    "corpus",
    "artifacts",
    "node_modules",
];

/// Runs every check; fails with the list of findings.
pub(crate) fn tidy(root: &Path) -> Result<()> {
    let files = text_files(root)?;
    let mut findings = Vec::new();
    for (rel, text) in &files {
        findings.extend(check_doc_paths(root, rel, text));
        findings.extend(check_outside_refs(rel, text));
        findings.extend(check_eq_tags(rel, text));
    }
    let metadata = cargo_metadata(root)?;
    let packages = parse_packages(&metadata)?;
    let arch = read(root, "docs/ARCHITECTURE.md")?;
    findings.extend(check_crate_graph(&packages, &arch));
    for p in &packages {
        findings.extend(check_unused_deps(root, p)?);
        findings.extend(check_lints(root, p)?);
    }
    let eqs = read(root, "docs/equations.md")?;
    findings.extend(check_equations(root, &eqs));
    findings.sort();
    findings.dedup();
    if findings.is_empty() {
        println!(
            "tidy: {} files, {} workspace crates: all checks pass",
            files.len(),
            packages.len()
        );
        return Ok(());
    }
    let mut by_check: BTreeMap<&str, usize> = BTreeMap::new();
    for f in &findings {
        println!("{f}");
        *by_check.entry(f.check).or_default() += 1;
    }
    let summary: Vec<String> = by_check.iter().map(|(c, n)| format!("{c} {n}")).collect();
    bail!("tidy: {} findings ({})", findings.len(), summary.join(", "))
}

fn read(root: &Path, rel: &str) -> Result<String> {
    std::fs::read_to_string(root.join(rel)).with_context(|| format!("cannot read {rel}"))
}

// ---------------------------------------------------------------------------------------
// The files

/// Every text file of the repository that a reader sees (sources, manifests, docs, scripts),
/// as (path relative to the root with `/` separators, content), sorted.
fn text_files(root: &Path) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    walk(root, root, &mut out)?;
    out.sort();
    Ok(out)
}

fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, String)>) -> Result<()> {
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))?;
    for e in entries {
        let e = e?;
        let path = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if e.file_type()?.is_dir() {
            if !SKIP_DIRS.contains(&name.as_str()) {
                walk(root, &path, out)?;
            }
            continue;
        }
        let rel = rel_path(root, &path);
        let wanted = [".rs", ".md", ".toml", ".sh", ".js", ".yml", ".yaml"]
            .iter()
            .any(|x| name.ends_with(x))
            || rel.starts_with(".ci/");
        if !wanted || rel == "xtask/src/tidy.rs" {
            continue;
        }
        if let Ok(text) = std::fs::read_to_string(&path) {
            out.push((rel, text));
        }
    }
    Ok(())
}

fn rel_path(root: &Path, path: &Path) -> String {
    path.strip_prefix(root)
        .unwrap_or(path)
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

// ---------------------------------------------------------------------------------------
// doc-path

/// The characters of a path named in text.
fn is_path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/')
}

/// The characters of an anchor (GitHub slugs keep letters, digits, `-` and `_`).
fn is_anchor_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '-' | '_')
}

/// Every `docs/….md` path named in `text`, with its optional anchor and its line (1-based).
fn doc_paths(text: &str) -> Vec<(usize, String, Option<String>)> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut from = 0;
        while let Some(at) = line[from..].find("docs/") {
            let start = from + at;
            from = start + 5;
            let before = line[..start].chars().next_back();
            if before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                continue;
            }
            let path_len = line[start..]
                .char_indices()
                .find(|&(_, c)| !is_path_char(c))
                .map_or(line.len() - start, |(i, _)| i);
            let mut path = &line[start..start + path_len];
            // A sentence may end right after the path.
            while path.ends_with('.') && !path.ends_with(".md") {
                path = &path[..path.len() - 1];
            }
            if !path.ends_with(".md") {
                continue;
            }
            let after = &line[start + path.len()..];
            let anchor = after.strip_prefix('#').map(|a| {
                a.chars()
                    .take_while(|&c| is_anchor_char(c))
                    .collect::<String>()
            });
            out.push((n + 1, path.to_string(), anchor.filter(|a| !a.is_empty())));
            from = start + path.len();
        }
    }
    out
}

/// Relative Markdown link targets `](target)` in a Markdown file (no scheme, no mail), with
/// their line.
fn markdown_links(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut in_code = false;
    for (n, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        let mut from = 0;
        while let Some(at) = line[from..].find("](") {
            let start = from + at + 2;
            let Some(len) = line[start..].find(')') else {
                break;
            };
            let target = line[start..start + len].trim();
            from = start + len;
            if target.contains("://") || target.starts_with("mailto:") || target.is_empty() {
                continue;
            }
            out.push((n + 1, target.to_string()));
        }
    }
    out
}

/// GitHub's slug of a Markdown heading: lower case, inline markup dropped, characters other
/// than letters, digits, spaces, `-` and `_` removed, spaces turned into `-`.
fn slug(heading: &str) -> String {
    let mut text = String::new();
    // [text](url) → text
    let mut rest = heading;
    while let Some(open) = rest.find('[') {
        let Some(mid) = rest[open..].find("](") else {
            break;
        };
        let Some(close) = rest[open + mid..].find(')') else {
            break;
        };
        text.push_str(&rest[..open]);
        text.push_str(&rest[open + 1..open + mid]);
        rest = &rest[open + mid + close + 1..];
    }
    text.push_str(rest);
    text.trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| {
            if c == ' ' {
                Some('-')
            } else if c.is_alphanumeric() || c == '-' || c == '_' {
                Some(c)
            } else {
                None
            }
        })
        .collect()
}

/// The anchors of a Markdown file: its headings' slugs (repeats numbered `-1`, `-2`, … as on
/// GitHub) and explicit `<a id="…">` / `<a name="…">` anchors.
fn anchors(text: &str) -> BTreeSet<String> {
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    let mut out = BTreeSet::new();
    let mut in_code = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        let hashes = line.chars().take_while(|&c| c == '#').count();
        if (1..=6).contains(&hashes) && line[hashes..].starts_with(' ') {
            let s = slug(&line[hashes..]);
            let n = seen.entry(s.clone()).or_default();
            out.insert(if *n == 0 {
                s.clone()
            } else {
                format!("{s}-{n}")
            });
            *n += 1;
        }
        for key in ["<a id=\"", "<a name=\""] {
            let mut from = 0;
            while let Some(at) = line[from..].find(key) {
                let start = from + at + key.len();
                let Some(len) = line[start..].find('"') else {
                    break;
                };
                out.insert(line[start..start + len].to_string());
                from = start + len;
            }
        }
    }
    out
}

fn check_doc_paths(root: &Path, rel: &str, text: &str) -> Vec<Finding> {
    let mut out = Vec::new();
    let mut anchor_cache: BTreeMap<PathBuf, Option<BTreeSet<String>>> = BTreeMap::new();
    let mut check = |line: usize, target: &Path, shown: &str, anchor: Option<&str>| {
        let place = format!("{rel}:{line}");
        let entry = anchor_cache.entry(target.to_path_buf()).or_insert_with(|| {
            std::fs::read_to_string(target).ok().map(|t| {
                if target.extension().is_some_and(|x| x == "md") {
                    anchors(&t)
                } else {
                    BTreeSet::new()
                }
            })
        });
        match (entry, anchor) {
            (None, _) if !target.exists() => out.push(Finding {
                check: "doc-path",
                place,
                message: format!("`{shown}` does not exist"),
            }),
            (Some(set), Some(a)) if !set.contains(a) => out.push(Finding {
                check: "doc-path",
                place,
                message: format!("`{shown}` has no heading or anchor `#{a}`"),
            }),
            _ => {}
        }
    };
    for (line, path, anchor) in doc_paths(text) {
        let shown = match &anchor {
            Some(a) => format!("{path}#{a}"),
            None => path.clone(),
        };
        check(line, &root.join(&path), &shown, anchor.as_deref());
    }
    if rel.ends_with(".md") {
        let dir = Path::new(rel).parent().unwrap_or(Path::new(""));
        for (line, target) in markdown_links(text) {
            let (path, anchor) = match target.split_once('#') {
                Some((p, a)) => (p, Some(a)),
                None => (target.as_str(), None),
            };
            let file = if path.is_empty() {
                root.join(rel)
            } else {
                root.join(dir).join(path)
            };
            check(line, &file, &target, anchor);
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// outside-ref

/// Text that points outside the repository, and why it is wrong. (The patterns are spelled
/// with `concat!` so that a plain grep of the repository for them finds no false hit here.)
const OUTSIDE: &[(&str, &str)] = &[
    (concat!("..", "/shared"), "a folder outside the repository"),
    ("/work/", "an absolute path on one machine"),
    (
        concat!("controllers", " spec"),
        "a document users do not have: cite docs/ or the paper",
    ),
    (
        concat!("controllers", "-spec"),
        "a document users do not have: cite docs/ or the paper",
    ),
    (
        "spec §",
        "a document users do not have: cite docs/ or the paper",
    ),
];

fn check_outside_refs(rel: &str, text: &str) -> Vec<Finding> {
    let mut out = Vec::new();
    let mut fenced = false;
    for (n, line) in text.lines().enumerate() {
        let lower = line.to_lowercase();
        let fence = prose(rel, line).contains("```");
        if fence {
            fenced = !fenced;
        }
        let found = OUTSIDE
            .iter()
            .find(|(pat, _)| lower.contains(pat))
            .map(|(pat, why)| format!("`{pat}`: {why}"))
            .or_else(|| {
                (!fenced && !fence && names_a_spec(&prose(rel, line))).then(|| {
                    "\"the spec\": a document users do not have: cite docs/ or the paper"
                        .to_string()
                })
            });
        if let Some(message) = found {
            out.push(Finding {
                check: "outside-ref",
                place: format!("{rel}:{}", n + 1),
                message,
            });
        }
    }
    out
}

/// The prose of a line: a Rust or shell comment's text, a Markdown line without its code
/// spans (code may name `spec` variables; prose may not name a spec document). Lines inside
/// code fences are skipped by the caller.
fn prose(rel: &str, line: &str) -> String {
    let text = if rel.ends_with(".md") {
        line
    } else {
        let marker = if rel.ends_with(".rs") || rel.ends_with(".js") {
            "//"
        } else {
            "#"
        };
        line.find(marker).map_or("", |i| &line[i..])
    };
    if text.contains("```") {
        return "```".into();
    }
    text.split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 0)
        .map(|(_, s)| s)
        .collect::<Vec<_>>()
        .join(" ")
}

/// Whether prose names "spec" as a word ("the spec", "spec's", "Spec B9").
fn names_a_spec(prose: &str) -> bool {
    let lower = prose.to_lowercase();
    let mut from = 0;
    while let Some(at) = lower[from..].find("spec") {
        let start = from + at;
        from = start + 4;
        let before = lower[..start].chars().next_back();
        let after = lower[start + 4..].chars().next();
        let word_start = !before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':');
        let word_end = !after.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '(');
        if word_start && word_end {
            return true;
        }
    }
    false
}

// ---------------------------------------------------------------------------------------
// eq-tag

/// Whether `tail` (the text right after "paper eq") is one of the two allowed forms:
/// `. (N)` or `s. (N)–(M)` (N, M whole numbers, an en dash between).
fn valid_eq_tag(tail: &str) -> bool {
    fn number_in_parens(s: &str) -> Option<&str> {
        let s = s.strip_prefix('(')?;
        let digits = s.chars().take_while(char::is_ascii_digit).count();
        if digits == 0 {
            return None;
        }
        s[digits..].strip_prefix(')')
    }
    let boundary = |rest: &str| {
        !rest.starts_with(|c: char| c.is_alphanumeric() || matches!(c, '(' | '–' | '-'))
    };
    if let Some(rest) = tail.strip_prefix(". ") {
        return number_in_parens(rest).is_some_and(boundary);
    }
    if let Some(rest) = tail.strip_prefix("s. ") {
        return number_in_parens(rest)
            .and_then(|r| r.strip_prefix('–'))
            .and_then(number_in_parens)
            .is_some_and(boundary);
    }
    false
}

fn check_eq_tags(rel: &str, text: &str) -> Vec<Finding> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let lower = line.to_lowercase();
        let mut from = 0;
        while let Some(at) = lower[from..].find("paper eq") {
            let start = from + at;
            let tail = &line[start + "paper eq".len()..];
            from = start + "paper eq".len();
            if !valid_eq_tag(tail) {
                let shown: String = line[start..].chars().take(24).collect();
                out.push(Finding {
                    check: "eq-tag",
                    place: format!("{rel}:{}", n + 1),
                    message: format!("`{shown}…`: write `paper eq. (N)` or `paper eqs. (N)–(M)`"),
                });
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// cargo metadata, read with a small JSON parser (xtask keeps to std and anyhow)

/// A JSON value.
#[derive(Debug, Clone, PartialEq)]
enum Json {
    Null,
    Bool(bool),
    Num(f64),
    Str(String),
    Arr(Vec<Json>),
    Obj(Vec<(String, Json)>),
}

impl Json {
    fn get(&self, key: &str) -> Option<&Json> {
        match self {
            Json::Obj(kv) => kv.iter().find(|(k, _)| k == key).map(|(_, v)| v),
            _ => None,
        }
    }
    fn str(&self) -> Option<&str> {
        match self {
            Json::Str(s) => Some(s),
            _ => None,
        }
    }
    fn arr(&self) -> &[Json] {
        match self {
            Json::Arr(a) => a,
            _ => &[],
        }
    }
}

/// Parses one JSON document.
fn parse_json(text: &str) -> Result<Json> {
    let mut p = JsonParser {
        s: text.as_bytes(),
        i: 0,
    };
    let v = p.value()?;
    p.ws();
    if p.i != p.s.len() {
        bail!("JSON: trailing text at byte {}", p.i);
    }
    Ok(v)
}

struct JsonParser<'a> {
    s: &'a [u8],
    i: usize,
}

impl JsonParser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn eat(&mut self, b: u8) -> Result<()> {
        self.ws();
        if self.s.get(self.i) == Some(&b) {
            self.i += 1;
            Ok(())
        } else {
            bail!("JSON: expected `{}` at byte {}", b as char, self.i)
        }
    }
    fn literal(&mut self, word: &str, v: Json) -> Result<Json> {
        if self.s[self.i..].starts_with(word.as_bytes()) {
            self.i += word.len();
            Ok(v)
        } else {
            bail!("JSON: bad literal at byte {}", self.i)
        }
    }
    fn value(&mut self) -> Result<Json> {
        self.ws();
        match self.s.get(self.i) {
            None => bail!("JSON: unexpected end"),
            Some(b'n') => self.literal("null", Json::Null),
            Some(b't') => self.literal("true", Json::Bool(true)),
            Some(b'f') => self.literal("false", Json::Bool(false)),
            Some(b'"') => Ok(Json::Str(self.string()?)),
            Some(b'[') => {
                self.i += 1;
                let mut items = Vec::new();
                self.ws();
                if self.s.get(self.i) == Some(&b']') {
                    self.i += 1;
                    return Ok(Json::Arr(items));
                }
                loop {
                    items.push(self.value()?);
                    self.ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b']') => {
                            self.i += 1;
                            return Ok(Json::Arr(items));
                        }
                        _ => bail!("JSON: expected `,` or `]` at byte {}", self.i),
                    }
                }
            }
            Some(b'{') => {
                self.i += 1;
                let mut kv = Vec::new();
                self.ws();
                if self.s.get(self.i) == Some(&b'}') {
                    self.i += 1;
                    return Ok(Json::Obj(kv));
                }
                loop {
                    self.ws();
                    let k = self.string()?;
                    self.eat(b':')?;
                    kv.push((k, self.value()?));
                    self.ws();
                    match self.s.get(self.i) {
                        Some(b',') => self.i += 1,
                        Some(b'}') => {
                            self.i += 1;
                            return Ok(Json::Obj(kv));
                        }
                        _ => bail!("JSON: expected `,` or `}}` at byte {}", self.i),
                    }
                }
            }
            Some(_) => {
                let start = self.i;
                while self.i < self.s.len()
                    && matches!(
                        self.s[self.i],
                        b'-' | b'+' | b'.' | b'e' | b'E' | b'0'..=b'9'
                    )
                {
                    self.i += 1;
                }
                let t = std::str::from_utf8(&self.s[start..self.i])?;
                t.parse()
                    .map(Json::Num)
                    .with_context(|| format!("JSON: bad number {t:?} at byte {start}"))
            }
        }
    }
    fn string(&mut self) -> Result<String> {
        if self.s.get(self.i) != Some(&b'"') {
            bail!("JSON: expected a string at byte {}", self.i);
        }
        self.i += 1;
        let mut out: Vec<u8> = Vec::new();
        loop {
            match self.s.get(self.i) {
                None => bail!("JSON: unterminated string"),
                Some(b'"') => {
                    self.i += 1;
                    return Ok(String::from_utf8(out)?);
                }
                Some(b'\\') => {
                    let esc = *self.s.get(self.i + 1).context("JSON: bad escape")?;
                    self.i += 2;
                    let c = match esc {
                        b'"' => '"',
                        b'\\' => '\\',
                        b'/' => '/',
                        b'b' => '\u{8}',
                        b'f' => '\u{c}',
                        b'n' => '\n',
                        b'r' => '\r',
                        b't' => '\t',
                        b'u' => {
                            let hex = std::str::from_utf8(
                                self.s.get(self.i..self.i + 4).context("JSON: bad \\u")?,
                            )?;
                            self.i += 4;
                            char::from_u32(u32::from_str_radix(hex, 16)?).unwrap_or('\u{fffd}')
                        }
                        other => bail!("JSON: bad escape \\{}", other as char),
                    };
                    let mut buf = [0; 4];
                    out.extend_from_slice(c.encode_utf8(&mut buf).as_bytes());
                }
                Some(&b) => {
                    out.push(b);
                    self.i += 1;
                }
            }
        }
    }
}

fn cargo_metadata(root: &Path) -> Result<String> {
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args([
            "metadata",
            "--format-version",
            "1",
            "--no-deps",
            "--offline",
        ])
        .current_dir(root)
        .output()
        .context("cannot run cargo metadata")?;
    if !out.status.success() {
        bail!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(String::from_utf8(out.stdout)?)
}

/// What kind of dependency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DepKind {
    Normal,
    Dev,
    Build,
}

/// One declared dependency of a workspace package.
#[derive(Debug, Clone, PartialEq)]
struct Dep {
    /// The package name.
    name: String,
    /// The name code uses (the rename, or the package name with `-` → `_`).
    ident: String,
    kind: DepKind,
}

/// A workspace package as `cargo metadata` describes it.
#[derive(Debug, Clone, PartialEq)]
struct Package {
    name: String,
    /// The package's folder, relative to the root.
    dir: String,
    has_lib: bool,
    deps: Vec<Dep>,
}

fn parse_packages(metadata: &str) -> Result<Vec<Package>> {
    let json = parse_json(metadata)?;
    let root = json
        .get("workspace_root")
        .and_then(Json::str)
        .context("cargo metadata: no workspace_root")?;
    let mut out = Vec::new();
    for p in json.get("packages").map_or(&[][..], Json::arr) {
        let name = p.get("name").and_then(Json::str).context("package name")?;
        let manifest = p
            .get("manifest_path")
            .and_then(Json::str)
            .context("manifest_path")?;
        let dir = Path::new(manifest)
            .parent()
            .context("manifest folder")?
            .strip_prefix(root)
            .map(|d| rel_path(Path::new(""), d))
            .unwrap_or_default();
        let has_lib = p.get("targets").map_or(&[][..], Json::arr).iter().any(|t| {
            t.get("kind")
                .map_or(&[][..], Json::arr)
                .iter()
                .any(|k| matches!(k.str(), Some("lib" | "rlib" | "proc-macro")))
        });
        let mut deps = Vec::new();
        for d in p.get("dependencies").map_or(&[][..], Json::arr) {
            let dname = d
                .get("name")
                .and_then(Json::str)
                .context("dependency name")?;
            let kind = match d.get("kind").and_then(Json::str) {
                Some("dev") => DepKind::Dev,
                Some("build") => DepKind::Build,
                _ => DepKind::Normal,
            };
            let ident = d
                .get("rename")
                .and_then(Json::str)
                .unwrap_or(dname)
                .replace('-', "_");
            deps.push(Dep {
                name: dname.to_string(),
                ident,
                kind,
            });
        }
        out.push(Package {
            name: name.to_string(),
            dir,
            has_lib,
            deps,
        });
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// crate-graph

/// The "may depend on" column of the crate table in ARCHITECTURE.md, per workspace package:
/// the workspace crates each row allows (rows in table order). A cell allows every workspace
/// crate it names (backticks and parenthesised remarks aside), every row above it for
/// "everything above", every library crate for "the library crates".
fn allowed_deps(arch: &str, packages: &[Package]) -> Vec<(String, BTreeSet<String>)> {
    let names: BTreeSet<&str> = packages.iter().map(|p| p.name.as_str()).collect();
    let mut rows: Vec<(String, BTreeSet<String>)> = Vec::new();
    let mut column: Option<usize> = None;
    for line in arch.lines() {
        let line = line.trim();
        if !line.starts_with('|') {
            column = None;
            continue;
        }
        let cells = table_cells(line);
        if let Some(i) = cells.iter().position(|c| c.trim() == "may depend on") {
            column = Some(i);
            continue;
        }
        let Some(col) = column else { continue };
        if cells
            .iter()
            .all(|c| c.trim().chars().all(|ch| "-: ".contains(ch)))
        {
            continue;
        }
        let Some(first) = cells.first() else { continue };
        let Some(crate_name) = backticked(first)
            .into_iter()
            .find(|t| names.contains(t.as_str()))
        else {
            continue;
        };
        let cell = cells.get(col).map(String::as_str).unwrap_or("");
        let plain = strip_parens(&cell.replace('`', ""));
        let mut allowed = BTreeSet::new();
        if plain.contains("everything above") {
            allowed.extend(rows.iter().map(|(n, _)| n.clone()));
        }
        if plain.contains("the library crates") {
            allowed.extend(
                packages
                    .iter()
                    .filter(|p| p.has_lib)
                    .map(|p| p.name.clone()),
            );
        }
        for token in plain.split([',', ';']) {
            let t = token.trim();
            if names.contains(t) {
                allowed.insert(t.to_string());
            }
        }
        allowed.remove(&crate_name);
        rows.push((crate_name, allowed));
    }
    rows
}

/// The cells of a Markdown table row (`|` inside backticks or escaped as `\\|` kept).
fn table_cells(line: &str) -> Vec<String> {
    let inner = line.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut cells = vec![String::new()];
    let mut code = false;
    let mut escaped = false;
    for c in inner.chars() {
        let last = cells.last_mut().expect("cells is never empty");
        match c {
            '`' => {
                code = !code;
                last.push(c);
            }
            '|' if !code && !escaped => cells.push(String::new()),
            _ => last.push(c),
        }
        escaped = c == '\\';
    }
    cells
}

fn backticked(cell: &str) -> Vec<String> {
    cell.split('`')
        .enumerate()
        .filter(|(i, _)| i % 2 == 1)
        .map(|(_, s)| s.trim().to_string())
        .collect()
}

/// `text` without its parenthesised remarks (nested ones included).
fn strip_parens(text: &str) -> String {
    let mut depth = 0usize;
    let mut out = String::new();
    for c in text.chars() {
        match c {
            '(' => depth += 1,
            ')' => depth = depth.saturating_sub(1),
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

fn check_crate_graph(packages: &[Package], arch: &str) -> Vec<Finding> {
    let rows = allowed_deps(arch, packages);
    let names: BTreeSet<&str> = packages.iter().map(|p| p.name.as_str()).collect();
    let mut out = Vec::new();
    for p in packages {
        let Some((_, allowed)) = rows.iter().find(|(n, _)| *n == p.name) else {
            out.push(Finding {
                check: "crate-graph",
                place: "docs/ARCHITECTURE.md".into(),
                message: format!("the crate table has no row for `{}`", p.name),
            });
            continue;
        };
        for d in &p.deps {
            if d.kind == DepKind::Normal
                && names.contains(d.name.as_str())
                && !allowed.contains(&d.name)
            {
                out.push(Finding {
                    check: "crate-graph",
                    place: format!("{}/Cargo.toml", p.dir),
                    message: format!(
                        "`{}` depends on `{}`, which its row in docs/ARCHITECTURE.md does not allow",
                        p.name, d.name
                    ),
                });
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// unused-dep

/// Whether `text` uses the crate `ident`: `ident::`, `use ident`, `extern crate ident`, at a
/// word start.
fn uses_crate(text: &str, ident: &str) -> bool {
    let mut from = 0;
    while let Some(at) = text[from..].find(ident) {
        let start = from + at;
        from = start + ident.len();
        let before = text[..start].chars().next_back();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let after = &text[start + ident.len()..];
        if after.starts_with("::") {
            return true;
        }
        if after.starts_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let head = text[..start].trim_end();
        if head.ends_with("use") || head.ends_with("extern crate") {
            let kw = if head.ends_with("use") {
                "use"
            } else {
                "crate"
            };
            let pre = head[..head.len() - kw.len()].chars().next_back();
            if !pre.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                return true;
            }
        }
    }
    false
}

/// The part of a source file that only tests see: doc comments (doctests) and everything
/// from the first `#[cfg(test)]` on.
fn test_only_part(text: &str) -> String {
    let mut out = String::new();
    let mut in_test = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") {
            in_test = true;
        }
        if in_test || t.starts_with("///") || t.starts_with("//!") {
            out.push_str(t.trim_start_matches('/').trim_start_matches('!'));
            out.push('\n');
        }
    }
    out
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for e in entries {
        let e = e?;
        let path = e.path();
        if e.file_type()?.is_dir() {
            let name = e.file_name();
            if !SKIP_DIRS.contains(&name.to_string_lossy().as_ref()) {
                rs_files(&path, out)?;
            }
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
    Ok(())
}

fn check_unused_deps(root: &Path, p: &Package) -> Result<Vec<Finding>> {
    let dir = root.join(&p.dir);
    let mut files = Vec::new();
    rs_files(&dir, &mut files)?;
    let mut all = String::new();
    let mut test_side = String::new();
    for f in &files {
        let text = std::fs::read_to_string(f)?;
        let rel = rel_path(&dir, f);
        if rel.starts_with("src/") || rel == "build.rs" {
            test_side.push_str(&test_only_part(&text));
        } else {
            test_side.push_str(&text);
        }
        all.push_str(&text);
        all.push('\n');
    }
    let mut out = Vec::new();
    for d in &p.deps {
        if UNUSED_DEP_ALLOWED
            .iter()
            .any(|(pk, dn, _)| *pk == p.name && *dn == d.name)
        {
            continue;
        }
        let (used, where_) = match d.kind {
            DepKind::Normal | DepKind::Build => (uses_crate(&all, &d.ident), "in the package"),
            DepKind::Dev => (
                uses_crate(&test_side, &d.ident),
                "in tests, benches, examples, doctests or #[cfg(test)] code",
            ),
        };
        if !used {
            let kind = match d.kind {
                DepKind::Normal => "dependency",
                DepKind::Dev => "dev-dependency",
                DepKind::Build => "build-dependency",
            };
            out.push(Finding {
                check: "unused-dep",
                place: format!("{}/Cargo.toml", p.dir),
                message: format!(
                    "`{}` declares the {kind} `{}`, which is never used {where_}",
                    p.name, d.name
                ),
            });
        }
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// lints

/// Whether a manifest inherits the workspace lints.
fn inherits_lints(manifest: &str) -> bool {
    let mut in_lints = false;
    for line in manifest.lines() {
        let t = line.split('#').next().unwrap_or("").trim();
        if t.starts_with('[') {
            in_lints = t == "[lints]";
            continue;
        }
        let compact: String = t.chars().filter(|c| !c.is_whitespace()).collect();
        if (in_lints && compact == "workspace=true") || compact == "lints.workspace=true" {
            return true;
        }
    }
    false
}

fn check_lints(root: &Path, p: &Package) -> Result<Vec<Finding>> {
    if !p.has_lib || OWN_LINTS_ALLOWED.iter().any(|(n, _)| *n == p.name) {
        return Ok(vec![]);
    }
    let rel = format!("{}/Cargo.toml", p.dir);
    let manifest = read(root, &rel)?;
    Ok(if inherits_lints(&manifest) {
        vec![]
    } else {
        vec![Finding {
            check: "lints",
            place: rel,
            message: format!(
                "library crate `{}` does not inherit the workspace lints (`[lints] workspace = true`)",
                p.name
            ),
        }]
    })
}

// ---------------------------------------------------------------------------------------
// equations

/// The (line, file, items) entries of docs/equations.md: in each table row, every backticked
/// `….rs` path and the backticked items after it (up to the next path). `.md` paths are
/// the doc-path check's.
fn equation_entries(text: &str) -> Vec<(usize, String, Vec<String>)> {
    let mut out: Vec<(usize, String, Vec<String>)> = Vec::new();
    for (n, line) in text.lines().enumerate() {
        if !line.trim_start().starts_with('|') {
            continue;
        }
        for cell in table_cells(line) {
            let mut current: Option<usize> = None;
            for token in backticked(&cell) {
                if token.ends_with(".rs") {
                    out.push((n + 1, token, vec![]));
                    current = Some(out.len() - 1);
                } else if token.ends_with(".md") || token.contains(".md#") {
                    current = None;
                } else if let Some(i) = current {
                    out[i].2.push(token);
                }
            }
        }
    }
    out
}

/// Whether `file_text` defines `item` (`Type::method`, `module::function`, …): the last
/// segment after a definition keyword, every earlier segment named in the file.
fn defines_item(file_text: &str, item: &str) -> bool {
    let segments: Vec<&str> = item
        .trim_end_matches("()")
        .split("::")
        .filter(|s| !s.is_empty())
        .collect();
    let Some((last, earlier)) = segments.split_last() else {
        return false;
    };
    let is_word = |w: &str| {
        let mut from = 0;
        while let Some(at) = file_text[from..].find(w) {
            let s = from + at;
            let e = s + w.len();
            from = e;
            let ok_before = !file_text[..s]
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '_');
            let ok_after = !file_text[e..]
                .chars()
                .next()
                .is_some_and(|c| c.is_alphanumeric() || c == '_');
            if ok_before && ok_after {
                return true;
            }
        }
        false
    };
    if !earlier.iter().all(|s| is_word(s)) {
        return false;
    }
    [
        "fn ",
        "struct ",
        "enum ",
        "trait ",
        "const ",
        "static ",
        "type ",
        "mod ",
        "macro_rules! ",
    ]
    .iter()
    .any(|kw| is_word(&format!("{kw}{last}")) || file_text.contains(&format!("{kw}{last}<")))
}

fn check_equations(root: &Path, text: &str) -> Vec<Finding> {
    let mut out = Vec::new();
    for (line, file, items) in equation_entries(text) {
        let place = format!("docs/equations.md:{line}");
        let Ok(src) = std::fs::read_to_string(root.join(&file)) else {
            out.push(Finding {
                check: "equations",
                place,
                message: format!("`{file}` does not exist"),
            });
            continue;
        };
        for item in items {
            if !defines_item(&src, &item) {
                out.push(Finding {
                    check: "equations",
                    place: place.clone(),
                    message: format!("`{item}` is not defined in `{file}`"),
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_doc_paths_and_anchors() {
        let t = "see docs/model.md#frames-states-and-signs, and (docs/a-b.md). Not mydocs/x.md\n\
                 `docs/x.md`: docs/y.md.";
        let p = doc_paths(t);
        assert_eq!(
            p,
            vec![
                (
                    1,
                    "docs/model.md".into(),
                    Some("frames-states-and-signs".into())
                ),
                (1, "docs/a-b.md".into(), None),
                (2, "docs/x.md".into(), None),
                (2, "docs/y.md".into(), None),
            ]
        );
        assert!(doc_paths("docs/ and docs/*.md and docs/foo.rs").is_empty());
    }

    #[test]
    fn slugs_like_github() {
        assert_eq!(
            slug(" The law, step by step (`s = ė + λe`)"),
            "the-law-step-by-step-s--ė--λe"
        );
        assert_eq!(slug("N₂ (eq. 20): 3/2, not 1/3"), "n₂-eq-20-32-not-13");
        assert_eq!(slug("See [the model](model.md) here"), "see-the-model-here");
        let a =
            anchors("# A\n## Speed\n```\n# not a heading\n```\n### Speed\n<a id=\"x-1\"></a>\n#no");
        let want: BTreeSet<String> = ["a", "speed", "speed-1", "x-1"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        assert_eq!(a, want);
    }

    #[test]
    fn reads_markdown_links() {
        let t = "[a](model.md#x) [b](https://e.org) [c](#speed)\n```\n[d](no.md)\n```";
        assert_eq!(
            markdown_links(t),
            vec![(1, "model.md#x".to_string()), (1, "#speed".to_string())]
        );
    }

    #[test]
    fn flags_outside_references() {
        let f = check_outside_refs("a.rs", "ok\n// see the Controllers Spec §1\n/work/shared/x");
        let lines: Vec<&str> = f.iter().map(|f| f.place.as_str()).collect();
        assert_eq!(lines, ["a.rs:2", "a.rs:3"]);
        assert!(check_outside_refs("a.rs", "docs/controllers.md#the-law").is_empty());
        let f = check_outside_refs(
            "a.rs",
            "let spec = x.spec; // a WaveSpec\n/// The spec's table\n// as in spec B9\nfn spec_table()",
        );
        let lines: Vec<&str> = f.iter().map(|f| f.place.as_str()).collect();
        assert_eq!(lines, ["a.rs:2", "a.rs:3"]);
        assert!(check_outside_refs("a.md", "`spec.realise()` and `DisturbanceSpec`").is_empty());
        assert!(check_outside_refs("a.md", "```rust\nlet spec = 1;\n```").is_empty());
        assert!(check_outside_refs("a.rs", "//! ```\n//! let spec = 1;\n//! ```").is_empty());
        assert_eq!(check_outside_refs("a.md", "the spec's values").len(), 1);
    }

    #[test]
    fn checks_the_tag_form() {
        for ok in [
            ". (12)",
            ". (12), ",
            ". (12).",
            "s. (11)–(12)",
            "s. (59)–(61) and",
        ] {
            assert!(valid_eq_tag(ok), "{ok}");
        }
        for bad in [
            ". 12",
            " (12)",
            "s. 11–12",
            "s. (11)-(12)",
            ". (1)–(2)",
            "s. (1)–(2)–(3)",
            ". (12a)",
            ". (12)(13)",
            "s. (11)",
            "uation (12)",
        ] {
            assert!(!valid_eq_tag(bad), "{bad}");
        }
        let f = check_eq_tags(
            "x.md",
            "paper eq. (1) and Paper eq. 2 and paper eqs. (3)–(4)",
        );
        assert_eq!(f.len(), 1);
        assert!(f[0].message.contains("Paper eq. 2"));
    }

    #[test]
    fn parses_json() {
        let j = parse_json(r#"{"a": [1, -2.5e1, true, null], "b": {"c": "x\"\u00e9\n"}, "d": []}"#)
            .unwrap();
        assert_eq!(
            j.get("a").unwrap().arr(),
            &[
                Json::Num(1.0),
                Json::Num(-25.0),
                Json::Bool(true),
                Json::Null
            ]
        );
        assert_eq!(j.get("b").unwrap().get("c").unwrap().str(), Some("x\"é\n"));
        assert!(j.get("d").unwrap().arr().is_empty());
        assert!(parse_json("{\"a\": 1,}").is_err());
        assert!(parse_json("[1] x").is_err());
    }

    fn pkg(name: &str, deps: &[(&str, DepKind)]) -> Package {
        Package {
            name: name.into(),
            dir: format!("crates/{name}"),
            has_lib: name != "cli",
            deps: deps
                .iter()
                .map(|(d, k)| Dep {
                    name: d.to_string(),
                    ident: d.replace('-', "_"),
                    kind: *k,
                })
                .collect(),
        }
    }

    #[test]
    fn reads_the_crate_table() {
        let arch = "\
| crate | job | may depend on | must never import |
|---|---|---|---|
| `core` | a \\| b | nalgebra | any workspace crate |
| `model` | m | core, nalgebra (not `ctl`) | ctl |
| `ctl` | c | `core`, model (nominal) | cli |
| `cli` (`crates/cli`) | leaf | everything above, serde | — |
";
        let packages = [
            pkg("core", &[]),
            pkg("model", &[("core", DepKind::Normal), ("ctl", DepKind::Dev)]),
            pkg(
                "ctl",
                &[("model", DepKind::Normal), ("cli", DepKind::Normal)],
            ),
            pkg("cli", &[("ctl", DepKind::Normal)]),
            pkg("extra", &[]),
        ];
        let rows = allowed_deps(arch, &packages);
        let get = |n: &str| rows.iter().find(|(r, _)| r == n).unwrap().1.clone();
        assert!(get("core").is_empty());
        assert_eq!(get("model"), BTreeSet::from(["core".to_string()]));
        assert_eq!(
            get("ctl"),
            BTreeSet::from(["core".to_string(), "model".to_string()])
        );
        assert_eq!(get("cli").len(), 3);
        let f = check_crate_graph(&packages, arch);
        let msgs: Vec<&str> = f.iter().map(|f| f.message.as_str()).collect();
        assert_eq!(msgs.len(), 2, "{msgs:?}");
        assert!(msgs[0].contains("`ctl` depends on `cli`"));
        assert!(msgs[1].contains("no row for `extra`"));
    }

    #[test]
    fn detects_crate_use() {
        assert!(uses_crate(
            "let x = nalgebra::Vector3::zeros();",
            "nalgebra"
        ));
        assert!(uses_crate("use serde::{Deserialize};", "serde"));
        assert!(uses_crate("pub use auv_core;", "auv_core"));
        assert!(uses_crate("extern crate libm;", "libm"));
        assert!(!uses_crate("// serde is fine\nlet serde_x = 1;", "serde"));
        assert!(!uses_crate("my_rand::x(); rand_chacha::Y", "rand"));
        assert!(!uses_crate("misuse rand;", "rand"));
        let t = "use a::b;\n/// ```\n/// approx::assert_relative_eq!(1.0, 1.0);\n/// ```\nfn f() {}\n#[cfg(test)]\nmod tests { use proptest::prelude::*; }";
        let test_side = test_only_part(t);
        assert!(uses_crate(&test_side, "approx") && uses_crate(&test_side, "proptest"));
        assert!(!uses_crate(&test_side, "a"));
    }

    #[test]
    fn reads_lints_tables() {
        assert!(inherits_lints(
            "[package]\nname = \"x\"\n\n[lints]\nworkspace = true\n"
        ));
        assert!(inherits_lints("lints.workspace = true"));
        assert!(!inherits_lints(
            "[lints.rust]\nunsafe_code = \"deny\"\nworkspace = true"
        ));
        assert!(!inherits_lints("[package]\n# [lints]\n"));
    }

    #[test]
    fn reads_equation_entries() {
        let t = "\
| eq. | what | implemented in | documented in |
|---|---|---|---|
| (1) | kinematics | `crates/a/src/k.rs` `jacobian`, `Remus::step`; `crates/b/src/m.rs` `M` | `docs/model.md#x` |
| (2) | proof | not implemented | `docs/c.md` `not_an_item` |
";
        let e = equation_entries(t);
        assert_eq!(
            e,
            vec![
                (
                    3,
                    "crates/a/src/k.rs".into(),
                    vec!["jacobian".into(), "Remus::step".into()]
                ),
                (3, "crates/b/src/m.rs".into(), vec!["M".into()]),
            ]
        );
        let src = "pub struct Remus;\nimpl Remus {\n    pub fn step(&self) {}\n}\npub fn jacobian<T>() {}\n";
        assert!(defines_item(src, "Remus::step"));
        assert!(defines_item(src, "jacobian"));
        assert!(defines_item(src, "Remus"));
        assert!(!defines_item(src, "Remus::stepper"));
        assert!(!defines_item(src, "Other::step"));
        assert!(!defines_item(src, "jacob"));
    }
}
