//! End-to-end checks of the `auvlab` binary: outputs, exit codes, error messages.

use std::process::Command;

fn auvlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_auvlab"))
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("auvlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn default_simulation_writes_the_documented_csv() {
    let out = auvlab().arg("simulate").output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,x,y,z,phi,theta,psi,u,v,w,p,q,r"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 201, "20 s at 0.1 s plus the initial row");
    assert_eq!(
        rows[0],
        vec![
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0
        ]
    );
    assert!((rows[200][0] - 20.0).abs() < 1e-12);
    assert!(rows.iter().flatten().all(|v| v.is_finite()));
}

#[test]
fn scenario_file_and_out_file() {
    let scenario = tmp("s.toml");
    std::fs::write(
        &scenario,
        "duration = 2.0\nstep = 0.01\noutput_interval = 0.5\neta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nnu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]\n\n[input]\nrudder = 0.1745\nstern_plane = -0.0873\n",
    )
    .unwrap();
    let csv = tmp("out/run.csv");
    let status = auvlab()
        .args(["simulate", "--scenario"])
        .arg(&scenario)
        .arg("--out")
        .arg(&csv)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 5);
    // Positive rudder turns to port: ψ decreases.
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert!(last[6] < 0.0, "psi = {}", last[6]);
}

#[test]
fn bad_input_exits_2_and_names_the_field() {
    let scenario = tmp("bad.toml");
    std::fs::write(
        &scenario,
        "duration = 2.0\nstep = -0.01\noutput_interval = 0.5\neta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nnu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
    )
    .unwrap();
    let out = auvlab()
        .args(["simulate", "--scenario"])
        .arg(&scenario)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("step"), "{err}");

    let vehicle = tmp("vehicle.toml");
    std::fs::write(
        &vehicle,
        auv_dynamics::PRESTERO_REMUS_TOML.replace("mass = 30.479102956167", "mass = 0.0"),
    )
    .unwrap();
    let scenario = tmp("with-vehicle.toml");
    std::fs::write(
        &scenario,
        format!("duration = 2.0\nstep = 0.01\noutput_interval = 0.5\neta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nnu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]\nvehicle = {:?}\n", vehicle.display().to_string()),
    )
    .unwrap();
    let out = auvlab()
        .args(["simulate", "--scenario"])
        .arg(&scenario)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("mass"));
}

#[test]
fn a_run_that_leaves_the_envelope_stops_with_finite_rows() {
    let scenario = tmp("flip.toml");
    std::fs::write(
        &scenario,
        "duration = 20.0\nstep = 0.01\noutput_interval = 0.1\neta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\nnu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]\n[input]\ntau = [0.0, 0.0, 0.0, 0.0, 40.0, 0.0]\n",
    )
    .unwrap();
    let out = auvlab()
        .args(["simulate", "--scenario"])
        .arg(&scenario)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("t = ") && err.contains("theta"), "{err}");
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.lines().count() > 1);
    assert!(!text.contains("NaN") && !text.contains("inf"));
}

#[test]
fn disturbances_from_the_command_line() {
    let run = |args: &[&str]| {
        let out = auvlab().arg("simulate").args(args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    let plain = run(&[]);
    assert_eq!(
        run(&["--disturbances", "none", "--seed", "9"]),
        plain,
        "preset none is the undisturbed model"
    );
    let a = run(&["--disturbances", "paper", "--seed", "1"]);
    assert_ne!(a, plain);
    assert_eq!(
        run(&["--disturbances", "paper", "--seed", "1"]),
        a,
        "same seed, same run"
    );
    assert_ne!(run(&["--disturbances", "paper", "--seed", "2"]), a);
    let cols = run(&["--disturbances", "calm", "--disturbance-columns"]);
    let header = cols.lines().next().unwrap();
    assert!(
        header.starts_with("t,x,y,z,phi,theta,psi,u,v,w,p,q,r,dist_x,"),
        "{header}"
    );
    let out = auvlab()
        .args(["simulate", "--disturbances", "stormy"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}
