//! `cargo xtask fuzz [SECONDS] [--replay]`: the fuzz targets of `fuzz/` (cargo-fuzz
//! layout, its own workspace), one per file parser of the command line: `scenario`,
//! `vehicle`, `params` (parameter and tune files).
//!
//! With a nightly toolchain (`rustup toolchain list`), installs cargo-fuzz when it is
//! missing (`cargo install cargo-fuzz --locked`) and runs each target for SECONDS (default
//! 60) under libFuzzer with AddressSanitizer, starting from the seed corpus
//! `fuzz/corpus/TARGET/` (read only: what the fuzzer finds goes to
//! `target/fuzz-corpus/TARGET/`, crashes to `fuzz/artifacts/TARGET/`), and prints each
//! target's executions. Without nightly, or with `--replay`, it replays the seed corpora
//! (and `target/fuzz-corpus/` when earlier fuzzing left one) through the same checks on the
//! stable toolchain (no coverage guidance: a regression test of the corpora, not fuzzing).

use anyhow::{Context, Result, bail};
use std::path::Path;
use std::process::{Command, Stdio};

const TARGETS: [&str; 3] = ["scenario", "vehicle", "params"];

fn nightly() -> bool {
    Command::new("rustup")
        .args(["toolchain", "list"])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).contains("nightly"))
}

fn have_cargo_fuzz() -> bool {
    Command::new("cargo")
        .args(["fuzz", "--version"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The number after `key` in libFuzzer's output (`stat::number_of_executed_units: N`).
fn stat(log: &str, key: &str) -> Option<u64> {
    log.lines()
        .rev()
        .find_map(|l| l.strip_prefix(key))
        .and_then(|v| v.trim().parse().ok())
}

/// Runs the task (module docs).
pub fn fuzz(root: &Path, args: &[String]) -> Result<()> {
    let replay_only = args.iter().any(|a| a == "--replay");
    let seconds: u64 = match args.iter().find(|a| !a.starts_with("--")) {
        None => 60,
        Some(s) => s
            .parse()
            .with_context(|| format!("SECONDS must be a whole number, got {s:?}"))?,
    };
    let manifest = root.join("fuzz/Cargo.toml");
    if replay_only || !nightly() {
        if !replay_only {
            eprintln!(
                "fuzz: no nightly toolchain (cargo-fuzz needs one for its sanitizers): \
                 replaying the seed corpora on stable instead"
            );
        }
        // The seed corpora, and what earlier fuzzing found when it is there.
        let mut dirs = vec![root.join("fuzz/corpus")];
        if root.join("target/fuzz-corpus").is_dir() {
            dirs.push(root.join("target/fuzz-corpus"));
        }
        let mut a = vec![
            "run".to_string(),
            "--release".into(),
            "--manifest-path".into(),
            manifest.display().to_string(),
            "--no-default-features".into(),
            "--bin".into(),
            "replay".into(),
            "--".into(),
        ];
        a.extend(dirs.iter().map(|d| d.display().to_string()));
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        return crate::cargo(root, &a);
    }
    if !have_cargo_fuzz() {
        eprintln!("fuzz: installing cargo-fuzz");
        crate::cargo(root, &["install", "cargo-fuzz", "--locked"])?;
    }
    let mut summary = Vec::new();
    for t in TARGETS {
        let work = root.join("target/fuzz-corpus").join(t);
        std::fs::create_dir_all(&work)?;
        let seeds = root.join("fuzz/corpus").join(t);
        let log_path = root.join("target/fuzz-corpus").join(format!("{t}.log"));
        eprintln!(
            "$ cargo +nightly fuzz run -O {t} ({seconds} s; log {})",
            log_path.display()
        );
        let log = std::fs::File::create(&log_path)?;
        let status = Command::new("cargo")
            .args(["+nightly", "fuzz", "run", "-O", t])
            .arg(&work)
            .arg(&seeds)
            .args([
                "--",
                &format!("-max_total_time={seconds}"),
                "-print_final_stats=1",
                "-rss_limit_mb=4096",
                "-timeout=20",
            ])
            .current_dir(root)
            .stdout(log.try_clone()?)
            .stderr(log)
            .status()
            .context("cannot start cargo fuzz")?;
        let text = std::fs::read_to_string(&log_path)?;
        if !status.success() {
            let tail: Vec<&str> = text.lines().rev().take(40).collect();
            bail!(
                "fuzz target {t} failed ({status}); artifacts in fuzz/artifacts/{t}/:\n{}",
                tail.into_iter().rev().collect::<Vec<_>>().join("\n")
            );
        }
        let runs = stat(&text, "stat::number_of_executed_units:").unwrap_or(0);
        let cov = text
            .lines()
            .rev()
            .find(|l| l.contains(" cov: "))
            .and_then(|l| l.split(" cov: ").nth(1))
            .and_then(|r| r.split_whitespace().next())
            .unwrap_or("?")
            .to_string();
        summary.push(format!(
            "  {t:<9} {runs:>10} executions in {seconds} s, coverage {cov} edges, no crash"
        ));
    }
    println!("fuzz: every target ran {seconds} s under libFuzzer + AddressSanitizer:");
    for s in summary {
        println!("{s}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn reads_libfuzzer_stats() {
        let log = "#2 INITED cov: 10 ft: 11\nstat::number_of_executed_units: 12345\n";
        assert_eq!(
            super::stat(log, "stat::number_of_executed_units:"),
            Some(12345)
        );
    }
}
