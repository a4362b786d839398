//! The bad-input corpus (`tests/bad_input/`): scenario, vehicle, parameter and tune files
//! and command-line flag sets that are empty, truncated, of the wrong type, NaN or infinite,
//! huge, inverted or unknown. Every case must exit with code 2 (an input error), print a
//! message naming the field, and never panic. `cases.txt` lists them (its header explains
//! the format).

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_input")
}

/// One case: the text its error must contain and its arguments (placeholders expanded).
struct Case {
    line: usize,
    expect: String,
    args: Vec<String>,
}

fn cases(tmp: &Path, file: &Path, dir: &Path) -> Vec<Case> {
    let text = std::fs::read_to_string(corpus().join("cases.txt")).unwrap();
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (expect, args) = line
            .split_once('|')
            .unwrap_or_else(|| panic!("cases.txt:{}: no `|`", i + 1));
        let args = args
            .split_whitespace()
            .map(|a| {
                let a = a
                    .replace(
                        "{out}",
                        &tmp.join(format!("out{}", i + 1)).display().to_string(),
                    )
                    .replace("{file}", &file.display().to_string())
                    .replace("{dir}", &dir.display().to_string());
                match a.split_once('@') {
                    Some((pre, rel)) => {
                        let p = corpus().join(rel);
                        assert!(p.is_file(), "cases.txt:{}: no file {}", i + 1, p.display());
                        format!("{pre}{}", p.display())
                    }
                    None => a,
                }
            })
            .collect();
        out.push(Case {
            line: i + 1,
            expect: expect.trim().to_string(),
            args,
        });
    }
    out
}

#[test]
fn every_bad_input_exits_2_naming_the_field_without_a_panic() {
    let tmp = std::env::temp_dir().join(format!("auvlab-bad-input-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).unwrap();
    let file = tmp.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let dir = tmp.join("a-folder");
    std::fs::create_dir_all(&dir).unwrap();
    let cases = cases(&tmp, &file, &dir);
    assert!(cases.len() >= 90, "the corpus lost cases: {}", cases.len());
    let mut failures = Vec::new();
    for c in &cases {
        let out = Command::new(env!("CARGO_BIN_EXE_auvlab"))
            .args(&c.args)
            .env_remove("SLURM_ARRAY_TASK_ID")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        let ok = out.status.code() == Some(2)
            && err.contains(&c.expect)
            && !err.contains("panicked")
            && !err.contains("RUST_BACKTRACE");
        if !ok {
            failures.push(format!(
                "cases.txt:{} (exit {:?}, expected {:?}): auvlab {}\n    {}",
                c.line,
                out.status.code(),
                c.expect,
                c.args.join(" "),
                err.trim()
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
    println!(
        "{} bad-input cases: all exit 2 naming the field",
        cases.len()
    );
}
