//! `cargo xtask bless`: regenerates the golden result files (`docs/testing.md`).
//!
//! The golden tests read their files and compare; with `AUVLAB_BLESS=1` they write the
//! values of this build instead (and still require the AVX2 and the portable code paths
//! to agree). A regenerate is a commit of its own whose message gives the before/after
//! figures (`git diff` of the files shows them side by side with their decimals).

use anyhow::Result;
use std::path::Path;
use std::process::Command;

/// The golden test targets: (package, test target, the files it writes under the
/// package's `tests/golden/`).
pub(crate) const GOLDEN_TESTS: [(&str, &str, &[&str]); 2] = [
    ("metaheuristics", "golden", &["optimisers.txt"]),
    (
        "experiments",
        "golden",
        &["tuned_defaults.txt", "traces.txt"],
    ),
];

/// Runs every golden test with `AUVLAB_BLESS=1`, then shows which files changed.
pub(crate) fn bless(root: &Path) -> Result<()> {
    for (package, test, _) in GOLDEN_TESTS {
        let args = ["test", "--locked", "-p", package, "--test", test];
        eprintln!("$ AUVLAB_BLESS=1 cargo {}", args.join(" "));
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(args)
            .env("AUVLAB_BLESS", "1")
            .current_dir(root)
            .status()?;
        anyhow::ensure!(
            status.success(),
            "blessing {package}'s {test} failed ({status})"
        );
    }
    let files: Vec<String> = GOLDEN_TESTS
        .iter()
        .flat_map(|(package, _, files)| {
            files
                .iter()
                .map(move |f| format!("crates/{package}/tests/golden/{f}"))
        })
        .collect();
    let status = Command::new("git")
        .args(["diff", "--stat", "--"])
        .args(&files)
        .current_dir(root)
        .status();
    if !matches!(status, Ok(s) if s.success()) {
        eprintln!(
            "(git diff unavailable: compare {} by hand)",
            files.join(", ")
        );
    }
    eprintln!(
        "golden files written. If they changed, commit them on their own with the before/after \
         figures in the message (git diff shows both)."
    );
    Ok(())
}
