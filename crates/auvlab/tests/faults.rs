//! Faults: outputs written as sets with nothing hidden left behind, outputs checked and
//! locked before the work starts, a full disk, non-finite numbers, absent metrics, settings
//! that would be ignored, and the provenance every output carries.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn auvlab() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_auvlab"));
    c.env_remove("SLURM_ARRAY_TASK_ID");
    c
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("auvlab-faults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    auvlab().args(args).output().unwrap()
}

fn ok(args: &[&str]) -> (String, String) {
    let o = run(args);
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    );
    assert!(o.status.success(), "auvlab {}: {err}", args.join(" "));
    (out, err)
}

fn fails(args: &[&str], code: i32, needle: &str) -> String {
    let o = run(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(
        o.status.code(),
        Some(code),
        "auvlab {}: {err}",
        args.join(" ")
    );
    assert!(err.contains(needle), "auvlab {}: {err}", args.join(" "));
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// A small tmpfs mounted for the test and unmounted when dropped; `None` where this
/// process may not mount one (not root, or a sandbox without mount).
struct SmallDisk(PathBuf);

impl SmallDisk {
    fn mount(name: &str, size: &str) -> Option<Self> {
        let dir = tmp(name);
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(&dir)
            .output()
            .is_ok_and(|o| o.status.success());
        if !ok {
            eprintln!(
                "skipped: cannot mount a tmpfs at {} (needs root)",
                dir.display()
            );
            return None;
        }
        Some(Self(dir))
    }

    /// Fills the disk up to `leave` free bytes.
    fn fill(&self, leave: u64) {
        let free = experiments_free(&self.0);
        let n = free.saturating_sub(leave);
        std::fs::write(self.0.join("filler"), vec![0u8; n as usize]).unwrap();
    }
}

impl Drop for SmallDisk {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Free bytes of the file system holding `dir` (df, in 1-k blocks).
fn experiments_free(dir: &Path) -> u64 {
    let o = Command::new("df")
        .args(["-k", "--output=avail"])
        .arg(dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout);
    text.lines().nth(1).unwrap().trim().parse::<u64>().unwrap() * 1024
}

#[test]
fn outputs_are_sets_with_nothing_hidden_left_behind_and_carry_their_provenance() {
    let d = tmp("sets");
    let track = d.join("track");
    let (stdout, _) = ok(&[
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--duration",
        "3",
        "--out",
        p(&track),
    ]);
    assert_eq!(names(&track), ["summary.json", "trajectory.csv"]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(track.join("summary.json")).unwrap())
            .unwrap();
    // A 3-s run has no sample after the 5-s settling time: absent, not zero.
    assert!(s["rms_error"].is_null() && s["peak_error"].is_null(), "{s}");
    assert!(stdout.contains("rms error after 5 s: n/a"), "{stdout}");
    assert!(s["cost"].as_f64().unwrap() > 0.0);
    assert!(
        s["provenance"]["command"]
            .as_str()
            .unwrap()
            .contains("track --controller ans")
    );
    assert!(
        s["provenance"]["program"]
            .as_str()
            .unwrap()
            .starts_with("auvlab ")
    );
    // The streamed CSV is the recorder's: one row per step plus the header.
    assert_eq!(
        std::fs::read_to_string(track.join("trajectory.csv"))
            .unwrap()
            .lines()
            .count(),
        302
    );

    let csv = d.join("sim/run.csv");
    ok(&[
        "simulate",
        "--disturbances",
        "paper",
        "--seed",
        "2",
        "--disturbance-columns",
        "--out",
        p(&csv),
    ]);
    assert_eq!(names(&d.join("sim")), ["run.csv", "run.csv.json"]);
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("sim/run.csv.json")).unwrap())
            .unwrap();
    let rows = std::fs::read_to_string(&csv).unwrap().lines().count() - 1;
    assert_eq!(meta["rows"].as_u64(), Some(rows as u64));
    assert_eq!(meta["settings"]["disturbances"]["seed"].as_u64(), Some(2));
    assert!(
        meta["provenance"]["command"]
            .as_str()
            .unwrap()
            .contains("simulate")
    );
    assert!(meta["stopped"].is_null());

    let json = d.join("opt.json");
    ok(&[
        "optimize",
        "-a",
        "gwo",
        "-f",
        "sphere",
        "--dim",
        "3",
        "--runs",
        "2",
        "--iters",
        "3",
        "--out",
        p(&json),
    ]);
    let o: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert!(
        o["provenance"]["command"]
            .as_str()
            .unwrap()
            .contains("optimize")
    );
    assert!(o["runs"].as_array().unwrap().len() == 2);

    let toml_out = d.join("tuned.toml");
    ok(&[
        "tune",
        "--controller",
        "ans",
        "--algorithm",
        "igwo",
        "--pop",
        "3",
        "--iters",
        "2",
        "--duration",
        "2",
        "--out",
        p(&toml_out),
        "-q",
    ]);
    let t: toml::Table = toml::from_str(&std::fs::read_to_string(&toml_out).unwrap()).unwrap();
    assert!(
        t["provenance"]["command"]
            .as_str()
            .unwrap()
            .contains("tune --controller ans")
    );
    // Nothing hidden (lock, checkpoint, temporary) stays beside the outputs.
    assert_eq!(names(&d), ["opt.json", "sim", "track", "tuned.toml"]);
    // track reads the new tune file (the provenance table is metadata).
    ok(&[
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--duration",
        "2",
        "--params",
        p(&toml_out),
        "--out",
        p(&d.join("t2")),
    ]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn an_unwritable_output_is_refused_before_any_work() {
    let d = tmp("unwritable");
    let file = d.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let under = file.join("ans.toml");
    let clock = Instant::now();
    // 370 iterations of 25 would take seconds; the refusal is immediate.
    fails(
        &[
            "tune",
            "--controller",
            "ans",
            "--algorithm",
            "igwo",
            "--out",
            p(&under),
        ],
        2,
        "--out",
    );
    fails(
        &[
            "track",
            "--controller",
            "ans",
            "--trajectory",
            "paper",
            "--out",
            p(&file),
        ],
        2,
        "--out",
    );
    fails(
        &["optimize", "-a", "gwo", "-f", "sphere", "--out", p(&d)],
        2,
        "--out",
    );
    fails(&["simulate", "--out", p(&under)], 2, "--out");
    fails(
        &["study", "table2", "--quick", "--out", p(&file)],
        2,
        "--out",
    );
    assert!(
        clock.elapsed() < Duration::from_secs(20),
        "{:?}",
        clock.elapsed()
    );
    // A read-only file system (mounted when this process may).
    if let Some(disk) = SmallDisk::mount("ro", "64k") {
        let ro = Command::new("mount")
            .args(["-o", "remount,ro"])
            .arg(&disk.0)
            .status()
            .is_ok_and(|s| s.success());
        if ro {
            let out = disk.0.join("ans.toml");
            fails(
                &[
                    "tune",
                    "--controller",
                    "ans",
                    "--algorithm",
                    "igwo",
                    "--out",
                    p(&out),
                ],
                2,
                "--out",
            );
            fails(
                &[
                    "track",
                    "--controller",
                    "ans",
                    "--trajectory",
                    "paper",
                    "--out",
                    p(&disk.0),
                ],
                2,
                "--out",
            );
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_full_disk_is_a_clear_error_and_leaves_earlier_results_intact() {
    let Some(disk) = SmallDisk::mount("full", "1m") else {
        return;
    };
    let m = &disk.0;
    let track = m.join("track");
    let cmp = m.join("cmp");
    let sim = m.join("run.csv");
    ok(&[
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--duration",
        "3",
        "--out",
        p(&track),
    ]);
    ok(&[
        "compare",
        "--controllers",
        "ans,anfsmc",
        "--seeds",
        "1,2",
        "--duration",
        "2",
        "--out",
        p(&cmp),
    ]);
    ok(&["simulate", "--out", p(&sim)]);
    let before = |dir: &Path| -> Vec<(String, Vec<u8>)> {
        names(dir)
            .into_iter()
            .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
            .collect()
    };
    let (t0, c0, s0) = (before(&track), before(&cmp), std::fs::read(&sim).unwrap());
    disk.fill(8 * 1024);
    // Refused up front, naming the limit…
    fails(
        &[
            "track",
            "--controller",
            "anfsmc",
            "--trajectory",
            "paper",
            "--duration",
            "3",
            "--out",
            p(&track),
        ],
        2,
        "free",
    );
    fails(
        &["simulate", "--disturbances", "calm", "--out", p(&sim)],
        2,
        "free",
    );
    // …or failing while the set is staged: the old set stays whole, nothing half-written.
    let err = fails(
        &[
            "compare",
            "--controllers",
            "ans,anfsmc",
            "--seeds",
            "1,2,3,4",
            "--duration",
            "2",
            "--out",
            p(&cmp),
        ],
        2,
        "No space left on device",
    );
    assert!(err.contains("not written"), "{err}");
    assert_eq!(before(&track), t0);
    assert_eq!(before(&cmp), c0);
    assert_eq!(std::fs::read(&sim).unwrap(), s0);
    let mut left = names(m);
    left.sort();
    assert_eq!(left, ["cmp", "filler", "run.csv", "run.csv.json", "track"]);
}

#[test]
fn two_writers_of_one_output_are_refused_and_a_killed_one_leaves_no_stuck_lock() {
    let d = tmp("locks");
    // A study folder held by another process (here: this test, through the same OS lock).
    let study = d.join("study");
    std::fs::create_dir_all(&study).unwrap();
    let lock = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(study.join(".lock"))
        .unwrap();
    lock.try_lock().unwrap();
    std::fs::write(study.join(".lock"), "12345\n").unwrap();
    let args = [
        "study",
        "table2",
        "--quick",
        "--controllers",
        "ans,anfsmc",
        "--samples",
        "2",
        "--quiet",
        "--out",
        p(&study),
    ];
    let err = fails(&args, 2, "being written by another process");
    assert!(err.contains("12345"), "{err}");
    let merged = d.join("merged");
    std::fs::create_dir_all(&merged).unwrap();
    drop(lock);
    ok(&args);
    assert!(!study.join(".lock").exists());

    // tune: a second writer of the same file is refused; after the first is killed (SIGKILL:
    // no clean-up at all) the file is free again.
    let out = d.join("ans.toml");
    let mut first = auvlab()
        .args([
            "tune",
            "--controller",
            "ans",
            "--algorithm",
            "igwo",
            "--pop",
            "10",
            "--iters",
            "100000",
            "-q",
            "--out",
        ])
        .arg(&out)
        .spawn()
        .unwrap();
    let lock_file = d.join(".ans.toml.lock");
    let clock = Instant::now();
    while std::fs::read_to_string(&lock_file).map_or(true, |s| s.trim().is_empty()) {
        assert!(
            clock.elapsed() < Duration::from_secs(30),
            "the first tune never took its lock"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let err = fails(
        &[
            "tune",
            "--controller",
            "ans",
            "--algorithm",
            "igwo",
            "--pop",
            "3",
            "--iters",
            "1",
            "--out",
            p(&out),
        ],
        2,
        "another process",
    );
    assert!(err.contains(&first.id().to_string()), "{err}");
    first.kill().unwrap();
    first.wait().unwrap();
    ok(&[
        "tune",
        "--controller",
        "ans",
        "--algorithm",
        "igwo",
        "--pop",
        "3",
        "--iters",
        "1",
        "--duration",
        "2",
        "--fresh",
        "-q",
        "--out",
        p(&out),
    ]);
    assert!(out.is_file());
    assert!(!lock_file.exists());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn non_finite_numbers_never_reach_an_output_and_ignored_settings_are_named() {
    let d = tmp("finite");
    let scenario = d.join("hs.toml");
    std::fs::write(
        &scenario,
        "duration = 2.0\nstep = 0.01\noutput_interval = 0.1\neta = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n\
         nu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]\n[disturbances]\npreset = \"paper\"\n\
         [disturbances.waves]\nhs = 1e300\n",
    )
    .unwrap();
    let csv = d.join("hs.csv");
    let err = fails(
        &[
            "simulate",
            "--scenario",
            p(&scenario),
            "--disturbance-columns",
            "--out",
            p(&csv),
        ],
        1,
        "is NaN",
    );
    assert!(err.contains("dist_"), "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        !text.to_lowercase().contains("nan") && !text.contains("inf"),
        "{text}"
    );

    // --seed without disturbances does nothing for a deterministic controller: said.
    let (_, err) = ok(&[
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--duration",
        "1",
        "--seed",
        "3",
        "--out",
        p(&d.join("t")),
    ]);
    assert!(err.contains("--seed 3 changes nothing"), "{err}");
    let (_, err) = ok(&["simulate", "--seed", "3", "--out", p(&d.join("s.csv"))]);
    assert!(err.contains("--seed 3 changes nothing"), "{err}");
    // A tune file's recorded settings that differ from the run's are named.
    let shipped =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../smc-controller/data/ans-igwo.toml");
    let (_, err) = ok(&[
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--duration",
        "1",
        "--params",
        p(&shipped),
        "--out",
        p(&d.join("t")),
    ]);
    assert!(err.contains("tuned with other settings"), "{err}");
    assert!(
        err.contains("disturbances = \"paper\" (this run: \"none\")"),
        "{err}"
    );
    assert!(err.contains("duration = 20.0 (this run: 1.0)"), "{err}");
    // …and none when they agree (seed 101 is one of the file's tuning seeds).
    let (_, err) = ok(&[
        "track",
        "--controller",
        "ans",
        "--trajectory",
        "paper",
        "--disturbances",
        "paper",
        "--seed",
        "101",
        "--params",
        p(&shipped),
        "--out",
        p(&d.join("t")),
    ]);
    assert!(!err.contains("warning"), "{err}");
    let _ = std::fs::remove_dir_all(&d);
}
