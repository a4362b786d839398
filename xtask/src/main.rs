//! Project automation for auvlab, in Rust rather than shell scripts (after rust-analyzer).
//!
//! ```text
//! cargo xtask ci              # what .ci/run does: fmt check, clippy -D warnings, tests, slurm-test
//! cargo xtask bench [NAME]    # criterion benches (all, or one bench target) and a summary
//! cargo xtask run-default     # the README's main job (the quick Table 2 comparison), into out/
//! cargo xtask slurm-test      # a real one-node Slurm cluster runs a 4-shard study + merge
//! cargo xtask fuzz [SECONDS]  # the file parsers' fuzz targets (fuzz/), SECONDS each
//! ```

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

mod fuzz;
mod slurm;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = project_root();
    match args.first().map(String::as_str) {
        Some("ci") => ci(&root),
        Some("bench") => bench(&root, args.get(1).map(String::as_str)),
        Some("run-default") => run_default(&root),
        Some("slurm-test") => slurm::slurm_test(&root, args.iter().any(|a| a == "--dev")),
        Some("fuzz") => fuzz::fuzz(&root, &args[1..]),
        Some("help") | Some("--help") | Some("-h") | None => {
            println!("{}", HELP);
            Ok(())
        }
        Some(other) => bail!("unknown task `{other}`\n\n{HELP}"),
    }
}

const HELP: &str = "cargo xtask <task>

tasks:
  ci             cargo fmt --check, clippy --workspace --all-targets -D warnings, cargo test --workspace --locked,
                 slurm-test --dev (what .ci/run does)
  bench [NAME]   run the criterion benches (all, or the bench target NAME) and print the medians
  run-default    run the README's main job (ANSIGWO, ANFSGA, QPSO-MPC, ANFSMC on the paper's case under the paper
                 disturbances, 8 seeds: the quick form of the paper's Table 2) into out/compare
  slurm-test [--dev]
                 install slurm-wlm and munge if missing (root), start a one-node cluster on loopback, run
                 `auvlab slurm-script table2 --quick --controllers ans,anfsmc --shards 4` (array + merge), check the
                 merged results equal a single-process run's, stop the daemons it started (--dev: the debug
                 build of auvlab instead of a release build)
  fuzz [SECONDS] [--replay]
                 run every fuzz target of fuzz/ (scenario, vehicle, params) for SECONDS (default 60) each with
                 cargo-fuzz (installed if missing; needs a nightly toolchain); without nightly or with --replay,
                 replay the seed corpora through the same checks on stable";

fn project_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace root")
        .to_path_buf()
}

pub(crate) fn cargo(root: &Path, args: &[&str]) -> Result<()> {
    eprintln!("$ cargo {}", args.join(" "));
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(args)
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot start cargo {}", args.join(" ")))?;
    if !status.success() {
        bail!("cargo {} failed ({status})", args.join(" "));
    }
    Ok(())
}

fn ci(root: &Path) -> Result<()> {
    cargo(root, &["fmt", "--all", "--", "--check"])?;
    cargo(
        root,
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--locked",
            "--",
            "-D",
            "warnings",
        ],
    )?;
    cargo(root, &["test", "--workspace", "--locked"])?;
    slurm::slurm_test(root, true)
}

fn bench(root: &Path, name: Option<&str>) -> Result<()> {
    let mut args = vec!["bench", "--locked", "-p", "auvlab-benches"];
    if let Some(n) = name {
        args.extend(["--bench", n]);
    }
    cargo(root, &args)?;
    let dir = root.join("target/criterion");
    println!("\nmedians (target/criterion/*/*/new/estimates.json):");
    print_medians(&dir, &dir)?;
    Ok(())
}

/// Walks criterion's output and prints each benchmark's median point estimate.
fn print_medians(base: &Path, dir: &Path) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    let mut entries: Vec<_> = entries.flatten().collect();
    entries.sort_by_key(|e| e.path());
    for e in entries {
        let p = e.path();
        if p.is_dir() {
            let est = p.join("new/estimates.json");
            if est.is_file() {
                let text = std::fs::read_to_string(&est)?;
                if let Some(ns) = median_ns(&text) {
                    let name = p.strip_prefix(base).unwrap_or(&p).display().to_string();
                    println!("  {name:<60} {}", human(ns));
                }
            } else if p.file_name().is_some_and(|n| n != "report") {
                print_medians(base, &p)?;
            }
        }
    }
    Ok(())
}

/// The `median.point_estimate` of criterion's estimates.json, without a JSON dependency.
fn median_ns(json: &str) -> Option<f64> {
    let m = json.find("\"median\"")?;
    let rest = &json[m..];
    let p = rest.find("\"point_estimate\":")? + "\"point_estimate\":".len();
    let tail = &rest[p..];
    let end = tail.find([',', '}'])?;
    tail[..end].trim().parse().ok()
}

fn human(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.2} s", ns / 1e9)
    }
}

fn run_default(root: &Path) -> Result<()> {
    std::fs::create_dir_all(root.join("out"))?;
    cargo(
        root,
        &[
            "run",
            "--release",
            "--locked",
            "-p",
            "auvlab",
            "--",
            "compare",
            "--out",
            "out/compare",
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_criterion_median() {
        let json = r#"{"mean":{"point_estimate":12.0},"median":{"confidence_interval":{"lower_bound":1.0},"point_estimate":98.5,"standard_error":0.1}}"#;
        assert_eq!(median_ns(json), Some(98.5));
        assert_eq!(human(98.5), "98.5 ns");
        assert_eq!(human(2.5e6), "2.50 ms");
    }
}
