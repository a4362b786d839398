//! End-to-end checks of the protocol flags of `auvlab track` and `auvlab tune` (--prefilter,
//! --start, --mp, --control-period, --vehicle NAME): defaults unchanged, values recorded,
//! bad input exits 2 naming the flag, checkpoints keyed on the values.

use std::path::{Path, PathBuf};
use std::process::Command;

fn auvlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_auvlab"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("auvlab-protocol-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn track(dir: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--disturbances",
        "paper",
        "--seed",
        "1",
        "--out",
        dir.to_str().unwrap(),
    ];
    args.extend(extra);
    let out = auvlab().args(&args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn defaults_are_unchanged_and_every_value_is_recorded() {
    let d = tmp("default");
    let j = track(&d, &[]);
    // The cost of the code before these flags existed (commit fb7a735), bit for bit.
    assert_eq!(j["cost"].as_f64().unwrap().to_bits(), 0x4026dfbd8c82c1cb);
    assert_eq!(j["prefilter_tau"], 0.5);
    assert_eq!(j["start"], "origin");
    assert_eq!(j["mp_mode"], "offset");
    assert_eq!(j["control_period"], 0.01);
    assert_eq!(j["vehicle"], "prestero");
    let sum = j["cost_transient"].as_f64().unwrap() + j["cost_steady"].as_f64().unwrap();
    assert!((sum - j["cost"].as_f64().unwrap()).abs() < 1e-12 * sum);
    for key in ["mp_offset_dof", "mp_literal_dof", "mp_textbook_dof"] {
        assert_eq!(j[key].as_array().unwrap().len(), 6, "{key}");
    }
    // The defaults given explicitly: the same run.
    let e = tmp("explicit");
    let k = track(
        &e,
        &[
            "--prefilter",
            "0.5",
            "--start",
            "origin",
            "--mp",
            "offset",
            "--control-period",
            "0.01",
            "--vehicle",
            "prestero",
        ],
    );
    assert_eq!(k["cost"], j["cost"]);
    // Each option moves the cost and is recorded.
    let cost = j["cost"].as_f64().unwrap();
    for (name, flags, key, value) in [
        (
            "p0",
            ["--prefilter", "0"],
            "prefilter_tau",
            serde_json::json!(0.0),
        ),
        (
            "onref",
            ["--start", "on-reference"],
            "start",
            serde_json::json!("on-reference"),
        ),
        (
            "lit",
            ["--mp", "literal"],
            "mp_mode",
            serde_json::json!("literal"),
        ),
        (
            "text",
            ["--mp", "textbook"],
            "mp_mode",
            serde_json::json!("textbook"),
        ),
        (
            "cp",
            ["--control-period", "0.02"],
            "control_period",
            serde_json::json!(0.02),
        ),
        (
            "yvv",
            ["--vehicle", "prestero-yvv131"],
            "vehicle",
            serde_json::json!("prestero-yvv131"),
        ),
    ] {
        let dir = tmp(name);
        let j = track(&dir, &flags);
        assert_eq!(j[key], value, "{name}");
        assert_ne!(j["cost"].as_f64().unwrap(), cost, "{name}");
    }
    // A vehicle file is still accepted, and the embedded file by path equals its name.
    let f = tmp("vehicle").join("v.toml");
    std::fs::write(&f, auv_dynamics::PRESTERO_YVV131_TOML).unwrap();
    let by_path = track(&tmp("vpath"), &["--vehicle", f.to_str().unwrap()]);
    let by_name = track(&tmp("vname"), &["--vehicle", "prestero-yvv131"]);
    assert_eq!(by_path["cost"], by_name["cost"]);
    assert_eq!(by_path["vehicle"], f.to_str().unwrap());
}

#[test]
fn bad_protocol_input_exits_2_naming_the_flag() {
    let dir = tmp("bad");
    let d = dir.to_str().unwrap();
    for (extra, wanted) in [
        (vec!["--prefilter", "-1"], vec!["--prefilter", ">= 0"]),
        (vec!["--prefilter", "nan"], vec!["--prefilter"]),
        (
            vec!["--start", "middle"],
            vec!["--start", "origin", "on-reference"],
        ),
        (
            vec!["--mp", "peak"],
            vec!["--mp", "offset", "literal", "textbook"],
        ),
        (
            vec!["--control-period", "0.015"],
            vec!["--control-period", "whole multiple", "0.01"],
        ),
        (
            vec!["--control-period", "0"],
            vec!["--control-period", "whole multiple"],
        ),
        (
            vec!["--control-period", "-0.05"],
            vec!["--control-period", "whole multiple"],
        ),
        (
            vec!["--vehicle", "remus600"],
            vec!["--vehicle", "prestero", "prestero-yvv131"],
        ),
    ] {
        let out = auvlab()
            .args(["track", "--controller", "ans", "--trajectory", "paper"])
            .args(&extra)
            .args(["--out", d])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(wanted.iter().all(|w| err.contains(w)), "{extra:?}: {err}");
        // tune shares the flags.
        let out = auvlab()
            .args(["tune", "-q", "--controller", "ans", "--algorithm", "gwo"])
            .args(&extra)
            .args(["--out", dir.join("p.toml").to_str().unwrap()])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "tune {extra:?}: {err}");
        assert!(
            wanted.iter().all(|w| err.contains(w)),
            "tune {extra:?}: {err}"
        );
    }
    assert!(!dir.join("summary.json").exists());
}

#[test]
fn tune_records_the_protocol_and_keys_its_checkpoint_on_it() {
    let dir = tmp("tune");
    let out = dir.join("p.toml");
    let o = out.to_str().unwrap();
    let args = |duration: &'static str, extra: &[&'static str]| {
        let mut a = vec![
            "tune",
            "-q",
            "--controller",
            "ans",
            "--algorithm",
            "gwo",
            "--pop",
            "5",
            "--iters",
            "2",
            "--duration",
            duration,
            "--checkpoint-every",
            "1",
        ];
        a.extend(extra);
        a.extend(["--out", o]);
        a
    };
    let tune = |extra: &[&'static str]| auvlab().args(args("1", extra)).output().unwrap();
    let flags = [
        "--prefilter",
        "0",
        "--start",
        "on-reference",
        "--mp",
        "textbook",
        "--control-period",
        "0.02",
        "--vehicle",
        "prestero-yvv131",
    ];
    let r = tune(&flags);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let s = &t["settings"];
    assert_eq!(s["prefilter"].as_float(), Some(0.0));
    assert_eq!(s["start"].as_str(), Some("on-reference"));
    assert_eq!(s["mp"].as_str(), Some("textbook"));
    assert_eq!(s["control_period"].as_float(), Some(0.02));
    assert_eq!(s["vehicle"].as_str(), Some("prestero-yvv131"));

    // Leave a checkpoint behind: a default run, slow enough (2000-s loops) to be killed
    // after its first checkpoint and before it ends.
    std::fs::remove_file(&out).unwrap();
    let cp = dir.join("p.toml.checkpoint.json");
    let mut child = auvlab().args(args("2000", &[])).spawn().unwrap();
    let clock = std::time::Instant::now();
    while !cp.exists() {
        assert!(clock.elapsed().as_secs() < 120, "no checkpoint was written");
        assert!(
            child.try_wait().unwrap().is_none(),
            "the tune ended before it was killed"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(!out.exists(), "the tune ended before it was killed");
    let key: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&cp).unwrap()).unwrap();
    // A default run's key has no protocol entries (that of a run before they existed).
    for k in ["prefilter", "start", "mp", "control_period"] {
        assert!(key["key"].get(k).is_none(), "{k}");
    }
    assert_eq!(key["key"]["vehicle"], serde_json::Value::Null);
    let slow = |extra: &[&'static str]| auvlab().args(args("2000", extra)).output().unwrap();
    // Another value of any option is refused…
    for other in [
        &["--prefilter", "0"][..],
        &["--start", "on-reference"],
        &["--mp", "literal"],
        &["--control-period", "0.02"],
        &["--vehicle", "prestero-yvv131"],
    ] {
        let r = slow(other);
        assert_eq!(r.status.code(), Some(2), "{other:?}");
        assert!(String::from_utf8_lossy(&r.stderr).contains("--fresh"));
    }
    // …the defaults given explicitly resume it.
    let r = slow(&[
        "--prefilter",
        "0.5",
        "--mp",
        "offset",
        "--control-period",
        "0.01",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(String::from_utf8_lossy(&r.stderr).contains("resuming"));
}
