//! `auvlab plot` on the plotting crate's fixture: figures and the report are written; a
//! missing study, a bad option or a bad bathymetry file exit with code 2 and say why.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../auvlab-plot/tests/fixtures")
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("auvlab-cli-plot-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn auvlab(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_auvlab"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn plot_draws_and_writes_the_report() {
    let d = tmp("ok");
    let results = fixture().join("results");
    let out = d.join("figures");
    let report = d.join("report.html");
    let (code, stdout, stderr) = auvlab(&[
        "plot",
        "--results",
        results.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--only",
        "fig3,table2,fig7",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert!(
        stdout.contains("fig3") && stdout.contains("wrote"),
        "{stdout}"
    );
    for f in [
        "fig3.png",
        "fig3.svg",
        "fig7.png",
        "table2.csv",
        "table2_ep.md",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let html = std::fs::read_to_string(&report).unwrap();
    assert!(html.contains("<svg") && html.contains("auvlab plot"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn plot_input_errors_exit_2_and_name_the_cause() {
    let d = tmp("bad");
    std::fs::create_dir_all(d.join("results")).unwrap();
    let r = d.join("results");
    let (code, _, err) = auvlab(&["plot", "--results", r.to_str().unwrap(), "--only", "fig9"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("table2/runs.csv") && err.contains("auvlab study table2"),
        "{err}"
    );
    let (code, _, err) = auvlab(&["plot", "--results", "/nonexistent/auvlab"]);
    assert_eq!(code, 2, "{err}");
    let results = fixture().join("results");
    let (code, _, err) = auvlab(&[
        "plot",
        "--results",
        results.to_str().unwrap(),
        "--out",
        d.join("f").to_str().unwrap(),
        "--only",
        "fig6",
        "--bathymetry",
        fixture().join("bathymetry/broken.asc").to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("broken.asc") && err.contains("not a number"),
        "{err}"
    );
    let (code, _, err) = auvlab(&[
        "plot",
        "--results",
        results.to_str().unwrap(),
        "--origin",
        "fifty",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--origin"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
