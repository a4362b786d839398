//! End-to-end checks of `auvlab track`: outputs, settings recorded, exit codes.

use std::path::PathBuf;
use std::process::Command;

fn auvlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_auvlab"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("auvlab-track-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run_ok(args: &[&str]) -> String {
    let out = auvlab().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn read_json(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn writes_the_trajectory_and_the_summary() {
    let dir = tmp("paper");
    let stdout = run_ok(&[
        "track",
        "--controller",
        "ctc",
        "--trajectory",
        "paper",
        "--duration",
        "6",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(stdout.contains("J = "), "{stdout}");
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let wanted = "t,x_ref,y_ref,z_ref,phi_ref,theta_ref,psi_ref,x,y,z,phi,theta,psi,u,v,w,p,q,r,tau_x,tau_y,tau_z,tau_k,tau_m,tau_n";
    assert!(wanted.split(',').all(|c| header.contains(&c)), "{header:?}");
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 601, "6 s at 10 ms plus the initial row");
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap();
    // Case 1 starts 4 m behind in x, and the vehicle ends close to the reference.
    assert_eq!(rows[0][col("x_ref")], 4.0);
    let last = rows.last().unwrap();
    assert!((last[col("x_ref")] - last[col("x")]).abs() < 0.01);
    let j = read_json(&dir);
    for key in ["cost", "ise", "iae", "effort", "chattering"] {
        assert!(j[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert!(j["mp"].as_f64().unwrap() >= 0.0);
    for key in [
        "ise_dof",
        "iae_dof",
        "mp_dof",
        "effort_dof",
        "chattering_dof",
        "rms_error",
        "peak_error",
    ] {
        assert_eq!(j[key].as_array().unwrap().len(), 6, "{key}");
    }
    assert_eq!(j["diverged"], false);
    assert_eq!(j["controller"], "ctc");
    assert_eq!(j["trajectory"], "paper");
    assert_eq!(j["disturbances"], "none");
    assert_eq!(j["step"], 0.01);
    assert_eq!(j["duration"], 6.0);
    assert_eq!(j["tau_max"][1], 8000.0);
    // Cost is paper eq. (58) of the per-DOF terms.
    let sum: f64 = (0..6)
        .map(|k| {
            j["ise_dof"][k].as_f64().unwrap()
                + j["iae_dof"][k].as_f64().unwrap()
                + j["mp_dof"][k].as_f64().unwrap() / 4.0
        })
        .sum();
    assert!((sum - j["cost"].as_f64().unwrap()).abs() < 1e-9 * sum);
}

#[test]
fn disturbances_seed_and_parameters_change_the_run() {
    let params = tmp("params");
    std::fs::create_dir_all(&params).unwrap();
    let file = params.join("ctc.toml");
    std::fs::write(&file, "omega = 3.0\n").unwrap();
    let mut costs = Vec::new();
    for (name, extra) in [
        ("a", vec!["--disturbances", "paper", "--seed", "1"]),
        ("b", vec!["--disturbances", "paper", "--seed", "2"]),
        ("c", vec!["--params", file.to_str().unwrap()]),
        ("d", vec![]),
    ] {
        let dir = tmp(name);
        let mut args = vec![
            "track",
            "--controller",
            "ctc",
            "--trajectory",
            "straight",
            "--duration",
            "4",
        ];
        args.extend(extra);
        args.extend(["--out", dir.to_str().unwrap()]);
        run_ok(&args);
        let j = read_json(&dir);
        costs.push(j["cost"].as_f64().unwrap());
        if name == "c" {
            assert_eq!(j["params"]["omega"], 3.0);
        }
        if name == "a" {
            assert_eq!(j["disturbances"], "paper");
            assert_eq!(j["seed"], 1);
        }
    }
    assert!(
        costs[0] != costs[1] && costs[0] != costs[3] && costs[2] != costs[3],
        "{costs:?}"
    );
}

#[test]
fn bad_input_exits_2_with_the_allowed_names() {
    let dir = tmp("bad");
    let d = dir.to_str().unwrap();
    for (args, wanted) in [
        (
            vec!["--controller", "pid", "--trajectory", "paper"],
            vec!["ctc"],
        ),
        (
            vec!["--controller", "ctc", "--trajectory", "loop"],
            vec!["paper", "straight", "spiral"],
        ),
        (
            vec![
                "--controller",
                "ctc",
                "--trajectory",
                "paper",
                "--disturbances",
                "storm",
            ],
            vec!["calm", "rough"],
        ),
        (
            vec!["--controller", "ctc", "--trajectory", "paper", "--step=-1"],
            vec!["step"],
        ),
        (
            vec![
                "--controller",
                "ctc",
                "--trajectory",
                "paper",
                "--tau-max",
                "1,1,1,1,0,1",
            ],
            vec!["--tau-max", "M limit is 0"],
        ),
        (
            vec![
                "--controller",
                "ctc",
                "--trajectory",
                "paper",
                "--tau-max",
                "1,1,1",
            ],
            vec!["6"],
        ),
    ] {
        let out = auvlab()
            .arg("track")
            .args(&args)
            .args(["--out", d])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(wanted.iter().all(|w| err.contains(w)), "{args:?}: {err}");
    }
    assert!(!dir.join("summary.json").exists());
}
