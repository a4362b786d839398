//! End-to-end checks of `auvlab study` and `auvlab merge` at small budgets: results are the
//! same for any number of threads, any sharding and any interruption; a run's recorded
//! `auvlab tune` command reproduces its cost; best-so-far never rises; the enhancement and
//! the p-values recompute from the data files; bad input exits 2 and keeps what was written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn auvlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_auvlab"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("auvlab-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn run(args: &[&str]) -> Output {
    auvlab().args(args).output().unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "{:?}: {}",
        args,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

fn fails(args: &[&str], needle: &str) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err:?} lacks {needle:?}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// Every file of a study folder that must be reproducible (all but the manifest, which
/// records the command line, and timing.csv), by relative path.
fn results(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(base: &Path, d: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            let rel = p.strip_prefix(base).unwrap().display().to_string();
            if p.is_dir() {
                if rel != "runs" {
                    walk(base, &p, out);
                }
            } else if rel != "manifest.json" && rel != "timing.csv" {
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn assert_same(a: &Path, b: &Path) {
    let (x, y) = (results(a), results(b));
    assert_eq!(
        x.keys().collect::<Vec<_>>(),
        y.keys().collect::<Vec<_>>(),
        "{} vs {}",
        a.display(),
        b.display()
    );
    for (k, v) in &x {
        assert!(
            v == &y[k],
            "{k} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

const SMALL: [&str; 8] = [
    "--algorithms",
    "igwo,ga",
    "--populations",
    "5,6",
    "--runs",
    "2",
    "--iters",
    "3",
];

fn population(out: &Path, extra: &[&str]) -> String {
    let o = out.to_str().unwrap();
    let mut args = vec!["study", "population", "-q", "--out", o];
    args.extend(SMALL);
    args.extend(extra);
    ok(&args)
}

fn csv(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().clone();
    r.records()
        .map(|rec| {
            h.iter()
                .zip(rec.unwrap().iter())
                .map(|(k, v)| (k.to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

#[test]
fn results_do_not_depend_on_threads_shards_or_interruption() {
    let base = tmp("det");
    let (one, two) = (base.join("j1"), base.join("j2"));
    population(&one, &["--jobs", "1"]);
    population(&two, &["--jobs", "2"]);
    assert_same(&one, &two);
    let rows = csv(&one.join("runs.csv"));
    assert_eq!(rows.len(), 8);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["run"], i.to_string());
    }
    // The Friedman test in summary.json recomputes from runs.csv (blocks = replicates).
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("summary.json")).unwrap()).unwrap();
    let test = &summary["friedman_by_population"][0]["test"];
    let cost = |alg: &str, r: &str| -> f64 {
        rows.iter()
            .find(|x| x["algorithm"] == alg && x["population"] == "5" && x["replicate"] == r)
            .unwrap()["cost"]
            .parse()
            .unwrap()
    };
    let blocks: Vec<Vec<f64>> = ["0", "1"]
        .iter()
        .map(|r| vec![cost("igwo", r), cost("ga", r)])
        .collect();
    let f = auvlab_stats::friedman(&blocks).unwrap();
    assert_eq!(
        test["p_value"].as_f64().unwrap().to_bits(),
        f.p_value.to_bits()
    );
    assert_eq!(
        test["statistic"].as_f64().unwrap().to_bits(),
        f.statistic.to_bits()
    );
    // Common random numbers: replicate r has the same seeds in every cell.
    let seeds: Vec<(&str, &str)> = rows
        .iter()
        .filter(|r| r["replicate"] == "1")
        .map(|r| (r["seed"].as_str(), r["case_seed"].as_str()))
        .collect();
    assert!(seeds.windows(2).all(|w| w[0] == w[1]), "{seeds:?}");

    // Three shards, merged.
    let shards: Vec<PathBuf> = (0..3).map(|i| base.join(format!("s{i}"))).collect();
    for (i, s) in shards.iter().enumerate() {
        let out = population(s, &["--shard", &i.to_string(), "--shards", "3"]);
        assert!(out.contains("merge"), "{out}");
        assert!(!s.join("summary.json").exists());
    }
    // Two of three shards do not cover the study.
    let merged = base.join("merged");
    let m = merged.to_str().unwrap();
    fails(
        &[
            "merge",
            "--out",
            m,
            shards[0].to_str().unwrap(),
            shards[1].to_str().unwrap(),
        ],
        "missing",
    );
    let mut args = vec!["merge", "--out", m];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    ok(&args);
    assert_same(&one, &merged);

    // An interrupted study (runs lost) resumes to the same files.
    for f in ["000001.json", "000006.json"] {
        std::fs::remove_file(one.join("runs").join(f)).unwrap();
    }
    std::fs::remove_file(one.join("summary.json")).unwrap();
    let out = population(&one, &[]);
    assert!(out.contains("2 runs simulated, 6 reused"), "{out}");
    assert_same(&one, &two);
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_killed_study_resumes_to_the_same_files() {
    let base = tmp("kill");
    let (full, killed) = (base.join("full"), base.join("killed"));
    let args = |o: &Path| {
        vec![
            "study".to_string(),
            "population".into(),
            "-q".into(),
            "--jobs".into(),
            "1".into(),
            "--out".into(),
            o.display().to_string(),
            "--algorithms".into(),
            "pso".into(),
            "--populations".into(),
            "8".into(),
            "--runs".into(),
            "6".into(),
            "--iters".into(),
            "8".into(),
        ]
    };
    let a: Vec<String> = args(&full);
    ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    // Kill it (SIGKILL) after its second run file, at several points.
    for after in [1, 3] {
        let mut child = auvlab().args(args(&killed)).spawn().unwrap();
        let runs = killed.join("runs");
        let t = std::time::Instant::now();
        loop {
            let n = std::fs::read_dir(&runs).map(|d| d.count()).unwrap_or(0);
            if n >= after || t.elapsed().as_secs() > 60 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        child.kill().unwrap();
        child.wait().unwrap();
    }
    let a: Vec<String> = args(&killed);
    let out = ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(out.contains("reused"), "{out}");
    assert_same(&full, &killed);
    let files = std::fs::read_dir(killed.join("runs"))
        .unwrap()
        .flatten()
        .count();
    assert_eq!(files, 6, "no run lost or duplicated");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_recorded_tune_command_reproduces_its_run_and_best_so_far_never_rises() {
    let base = tmp("cmd");
    let dir = base.join("pop");
    population(&dir, &[]);
    let rows = csv(&dir.join("runs.csv"));
    let row = &rows[5];
    let file = base.join("run.toml");
    let cmd = row["command"].replace("--out run.toml", &format!("--out {}", file.display()));
    let args: Vec<&str> = cmd.split_whitespace().skip(1).collect();
    ok(&[args.as_slice(), &["-q"]].concat());
    let table: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let cost = table["cost"].as_float().unwrap();
    let recorded: f64 = row["cost"].parse().unwrap();
    assert_eq!(cost.to_bits(), recorded.to_bits(), "{cmd}");
    // The parameters too.
    const FIXED: [&str; 12] = [
        "run",
        "algorithm",
        "population",
        "replicate",
        "seed",
        "case_seed",
        "cost",
        "heldout_cost",
        "evaluations",
        "iterations",
        "diverged",
        "command",
    ];
    assert_eq!(row.len(), FIXED.len() + 36, "the 36 ANS parameters");
    for (k, v) in row.iter().filter(|(k, _)| !FIXED.contains(&k.as_str())) {
        let p = table[k.as_str()].as_float().unwrap();
        assert_eq!(p.to_bits(), v.parse::<f64>().unwrap().to_bits(), "{k}");
    }
    // Best-so-far never rises, in every run and in the convergence table's medians.
    for e in std::fs::read_dir(dir.join("runs")).unwrap().flatten() {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(e.path()).unwrap()).unwrap();
        let h: Vec<f64> = serde_json::from_value(v["record"]["history"].clone()).unwrap();
        assert_eq!(h.len(), 4);
        assert!(h.windows(2).all(|w| w[1] <= w[0]), "{h:?}");
    }
    let conv = csv(&dir.join("convergence.csv"));
    assert_eq!(conv.len(), 4 * 4);
    for w in conv.windows(2) {
        if w[0]["algorithm"] == w[1]["algorithm"] && w[0]["population"] == w[1]["population"] {
            let (a, b): (f64, f64) = (w[0]["max"].parse().unwrap(), w[1]["max"].parse().unwrap());
            assert!(b <= a);
        }
    }
    // The convergence study reuses these runs: nothing simulated twice.
    let c = base.join("conv");
    let out = ok(&[
        "study",
        "convergence",
        "-q",
        "--out",
        c.to_str().unwrap(),
        "--from",
        dir.to_str().unwrap(),
        "--algorithms",
        "igwo,ga",
        "--populations",
        "5,6",
        "--runs",
        "2",
        "--iters",
        "3",
    ]);
    assert!(out.contains("0 runs simulated, 8 reused"), "{out}");
    let t1 = csv(&c.join("table1.csv"));
    assert_eq!(t1.len(), 2, "iteration 1 and the last iteration (3)");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn table2_statistics_recompute_from_its_runs() {
    let base = tmp("t2");
    let d = base.join("t2");
    ok(&[
        "study",
        "table2",
        "-q",
        "--out",
        d.to_str().unwrap(),
        "--controllers",
        "ans,anfsmc",
        "--samples",
        "9",
    ]);
    let runs = csv(&d.join("runs.csv"));
    assert_eq!(runs.len(), 18);
    let costs = |c: &str, n: usize| -> Vec<f64> {
        runs.iter()
            .filter(|r| r["controller"] == c)
            .take(n)
            .map(|r| r["cost"].parse().unwrap())
            .collect()
    };
    let stats = csv(&d.join("table2_stats.csv"));
    assert_eq!(stats.len(), 2, "the paper's 8 samples and all 9");
    for s in &stats {
        let n: usize = s["samples"].parse().unwrap();
        let (a, b) = (costs("ans", n), costs("anfsmc", n));
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let ep = (1.0 - mean(&a) / mean(&b)) * 100.0;
        let got: f64 = s["enhancement_percent"].parse().unwrap();
        assert!(
            (got - ep).abs() <= 1e-12 * ep.abs().max(1.0),
            "{got} vs {ep}"
        );
        let w = auvlab_stats::wilcoxon_signed_rank(&a, &b).unwrap();
        let p: f64 = s["wilcoxon_p"].parse().unwrap();
        assert_eq!(p.to_bits(), w.p_value.to_bits());
        let lo: f64 = s["enhancement_low"].parse().unwrap();
        let hi: f64 = s["enhancement_high"].parse().unwrap();
        assert!(lo <= got && got <= hi, "{lo} {got} {hi}");
        let wins = a.iter().zip(&b).filter(|(x, y)| x < y).count();
        assert_eq!(s["first_wins"], wins.to_string());
    }
    // The transient and steady parts add up to J, per run.
    for r in &runs {
        let (j, t, s): (f64, f64, f64) = (
            r["cost"].parse().unwrap(),
            r["cost_transient"].parse().unwrap(),
            r["cost_steady"].parse().unwrap(),
        );
        assert!((t + s - j).abs() <= 1e-9 * j, "{t} + {s} vs {j}");
        assert!(t > 0.5 * j, "the 4-m x transient dominates: {t} of {j}");
    }
    // The paper's case with the shipped defaults: its columns stand beside ours.
    let table = std::fs::read_to_string(d.join("table2.md")).unwrap();
    assert!(
        table.contains("paper ans"),
        "ans and anfsmc on case 1 are the paper's"
    );
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn bad_study_input_exits_2_and_keeps_what_was_written() {
    let base = tmp("bad");
    let o = base.join("x");
    let out = o.to_str().unwrap();
    fails(&["study", "fig3", "--out", out], "unknown study");
    fails(
        &[
            "study",
            "population",
            "--out",
            out,
            "--algorithms",
            "igwo,foo",
        ],
        "foo",
    );
    fails(
        &[
            "study",
            "population",
            "--out",
            out,
            "--algorithms",
            "igwo",
            "--populations",
            "2",
        ],
        "at least 3",
    );
    fails(
        &["study", "population", "--out", out, "--samples", "3"],
        "--samples",
    );
    fails(
        &["study", "table2", "--out", out, "--controllers", "ans,pid"],
        "pid",
    );
    fails(
        &["study", "table2", "--out", out, "--controllers", "ans,ans"],
        "twice",
    );
    fails(
        &[
            "study",
            "population",
            "--out",
            out,
            "--shard",
            "3",
            "--shards",
            "3",
        ],
        "shard",
    );
    fails(
        &[
            "study",
            "convergence",
            "--out",
            out,
            "--populations",
            "igwo=25",
        ],
        "no population for",
    );
    // An output folder of another configuration is refused, and left as it was.
    population(&o, &[]);
    let before = results(&o);
    let e = fails(
        &[
            "study",
            "population",
            "-q",
            "--out",
            out,
            "--algorithms",
            "igwo,ga",
            "--populations",
            "5,6",
            "--runs",
            "2",
            "--iters",
            "4",
        ],
        "another configuration",
    );
    assert!(e.contains("--force") && e.contains("base"), "{e}");
    assert_eq!(before, results(&o));
    // Shards whose manifests disagree (another study, another configuration) are refused.
    let t2 = base.join("t2");
    ok(&[
        "study",
        "table2",
        "-q",
        "--out",
        t2.to_str().unwrap(),
        "--controllers",
        "ans",
        "--samples",
        "2",
        "--shard",
        "0",
        "--shards",
        "2",
    ]);
    let t2b = base.join("t2b");
    ok(&[
        "study",
        "table2",
        "-q",
        "--out",
        t2b.to_str().unwrap(),
        "--controllers",
        "ans",
        "--samples",
        "3",
        "--shard",
        "1",
        "--shards",
        "2",
    ]);
    let m = base.join("m");
    fails(
        &[
            "merge",
            "--out",
            m.to_str().unwrap(),
            t2.to_str().unwrap(),
            t2b.to_str().unwrap(),
        ],
        "another configuration",
    );
    fails(
        &[
            "merge",
            "--out",
            m.to_str().unwrap(),
            t2.to_str().unwrap(),
            out,
        ],
        "another configuration",
    );
    // A file where the folder should be.
    let f = base.join("file");
    std::fs::write(&f, "x").unwrap();
    fails(
        &["study", "table2", "--out", f.to_str().unwrap()],
        "not a folder",
    );
    let _ = std::fs::remove_dir_all(&base);
}

/// The `cost` that `auvlab track` writes for a recorded command (its `--out` replaced).
fn track_cost(command: &str, out: &Path) -> f64 {
    let cmd = command.replace("--out out/track", &format!("--out {}", out.display()));
    let args: Vec<&str> = cmd.split_whitespace().skip(1).collect();
    let o = run(&args);
    // A diverged run exits 1 but writes its summary.
    assert!(
        o.status.code() == Some(0) || o.status.code() == Some(1),
        "{cmd}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    s["cost"].as_f64().unwrap()
}

#[test]
fn sensitivity_rows_reproduce_from_their_commands() {
    let base = tmp("sens");
    let d = base.join("s");
    ok(&[
        "study",
        "sensitivity",
        "-q",
        "--out",
        d.to_str().unwrap(),
        "--controllers",
        "ans,anfsmc",
        "--samples",
        "2",
    ]);
    let runs = csv(&d.join("runs.csv"));
    assert_eq!(
        runs.len(),
        14 * 2 * 2,
        "14 settings, 2 controllers, 2 samples"
    );
    let mut checked = 0;
    for r in runs.iter().filter(|r| r["sample"] == "2") {
        let out = base.join(format!("t{checked}"));
        let cost = track_cost(&r["command"], &out);
        let recorded: f64 = r["cost"].parse().unwrap();
        assert_eq!(cost.to_bits(), recorded.to_bits(), "{}", r["command"]);
        checked += 1;
    }
    assert_eq!(checked, 28);
    // Every study takes the loop flags: table2 with the literal steps is that sensitivity row.
    let t2 = base.join("t2");
    ok(&[
        "study",
        "table2",
        "-q",
        "--out",
        t2.to_str().unwrap(),
        "--controllers",
        "ans",
        "--samples",
        "1",
        "--prefilter",
        "0",
    ]);
    let literal = runs
        .iter()
        .find(|r| r["factor"] == "prefilter" && r["controller"] == "ans" && r["seed"] == "1")
        .unwrap();
    assert_eq!(csv(&t2.join("runs.csv"))[0]["cost"], literal["cost"]);
    let rows = csv(&d.join("sensitivity.csv"));
    // Every factor's default level plus its other levels, per controller.
    assert_eq!(rows.len(), (7 + 13) * 2);
    for r in &rows {
        let empty = r["ep_percent"].is_empty();
        assert_eq!(empty, r["controller"] == "ans", "{r:?}");
        assert!(!r["mean_low"].is_empty(), "2 samples give an interval");
    }
    let defaults: Vec<&BTreeMap<String, String>> = rows
        .iter()
        .filter(|r| r["level"].ends_with("(base)") && r["controller"] == "ans")
        .collect();
    assert_eq!(defaults.len(), 7);
    assert!(defaults.windows(2).all(|w| w[0]["mean"] == w[1]["mean"]));
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn robustness_points_at_the_preset_values_equal_the_preset_and_variance_runs_reproduce() {
    let base = tmp("rob");
    let d = base.join("r");
    ok(&[
        "study",
        "robustness",
        "-q",
        "--out",
        d.to_str().unwrap(),
        "--controllers",
        "ans",
        "--samples",
        "1",
        "--sweep-current",
        "0,0.3",
        "--sweep-hs",
        "0.5",
        "--sweep-model-error",
        "20",
        "--grid-current",
        "0.3",
        "--grid-model-error",
        "20",
    ]);
    let rows = csv(&d.join("robustness.csv"));
    assert_eq!(rows.len(), 5);
    // Overrides equal to the `paper` preset's values (0.3 m/s, 0.5 m, ±20 %) are the preset.
    let t2 = base.join("t2");
    ok(&[
        "study",
        "table2",
        "-q",
        "--out",
        t2.to_str().unwrap(),
        "--controllers",
        "ans",
        "--samples",
        "1",
    ]);
    let preset = &csv(&t2.join("runs.csv"))[0]["cost"];
    let at_preset: Vec<&String> = rows
        .iter()
        .filter(|r| r["current"] != "0")
        .map(|r| &r["mean"])
        .collect();
    assert_eq!(at_preset.len(), 4);
    assert!(
        at_preset.iter().all(|m| *m == preset),
        "{at_preset:?} vs {preset}"
    );
    assert_ne!(rows[0]["mean"], *preset, "no current changes the run");
    fails(
        &[
            "study",
            "robustness",
            "--out",
            d.to_str().unwrap(),
            "--sweep-current",
            "0.6,0.3",
        ],
        "increase",
    );
    fails(
        &[
            "study",
            "robustness",
            "--out",
            d.to_str().unwrap(),
            "--grid-model-error",
            "",
        ],
        "grid-model-error",
    );

    // Tuning variance: each run's recorded tune command gives its tuning cost.
    let v = base.join("v");
    ok(&[
        "study",
        "tuning-variance",
        "-q",
        "--out",
        v.to_str().unwrap(),
        "--tuning-seeds",
        "2",
        "--pop",
        "5",
        "--iters",
        "2",
    ]);
    let runs = csv(&v.join("runs.csv"));
    assert_eq!(runs.len(), 4);
    assert_eq!(runs[0]["tuning_seed"], "0");
    let file = base.join("run.toml");
    let cmd = runs[3]["command"].replace("--out run.toml", &format!("--out {}", file.display()));
    let args: Vec<&str> = cmd.split_whitespace().skip(1).collect();
    ok(&[args.as_slice(), &["-q"]].concat());
    let table: toml::Table = toml::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let recorded: f64 = runs[3]["cost"].parse().unwrap();
    assert_eq!(
        table["cost"].as_float().unwrap().to_bits(),
        recorded.to_bits()
    );
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn the_tracking_study_writes_what_track_writes() {
    let base = tmp("track");
    let d = base.join("t");
    ok(&[
        "study",
        "tracking",
        "-q",
        "--out",
        d.to_str().unwrap(),
        "--controllers",
        "ans,anfsmc",
        "--trajectories",
        "straight,paper",
    ]);
    let rows = csv(&d.join("runs.csv"));
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let (t, c) = (&r["trajectory"], &r["controller"]);
        let one = base.join(format!("{t}-{c}"));
        ok(&[
            "track",
            "--controller",
            c,
            "--trajectory",
            t,
            "--disturbances",
            "paper",
            "--seed",
            "1",
            "--out",
            one.to_str().unwrap(),
        ]);
        let dir = d.join(t).join(c);
        assert_eq!(
            std::fs::read(dir.join("trajectory.csv")).unwrap(),
            std::fs::read(one.join("trajectory.csv")).unwrap()
        );
        let mut a: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        let mut b: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(one.join("summary.json")).unwrap())
                .unwrap();
        b.as_object_mut().unwrap().remove("wall_time_s");
        a.as_object_mut().unwrap().remove("provenance");
        b.as_object_mut().unwrap().remove("provenance");
        assert_eq!(a, b, "{t} {c}");
    }
    let _ = std::fs::remove_dir_all(&base);
}

fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).unwrap()).unwrap()
}

#[test]
fn slurm_array_variables_choose_the_shard_and_the_script_chains_the_merge() {
    let base = tmp("slurm");
    let study = [
        "study",
        "table2",
        "--quick",
        "--controllers",
        "ans,anfsmc",
        "--samples",
        "2",
        "--quiet",
    ];
    // An array task as Slurm starts it: no --shard flags, the shard from the environment.
    let env_run = |out: &Path, vars: &[(&str, &str)]| {
        let mut c = auvlab();
        c.args(study).arg("--out").arg(out);
        for v in [
            "SLURM_ARRAY_TASK_ID",
            "SLURM_ARRAY_TASK_COUNT",
            "SLURM_ARRAY_TASK_MIN",
            "SLURM_ARRAY_TASK_MAX",
            "SLURM_CPUS_PER_TASK",
        ] {
            c.env_remove(v);
        }
        c.envs(vars.iter().copied());
        c.output().unwrap()
    };
    let a = base.join("a");
    let o = env_run(
        &a,
        &[
            ("SLURM_ARRAY_TASK_ID", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_CPUS_PER_TASK", "1"),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = manifest(&a);
    assert_eq!(
        (m["shard"]["index"].as_u64(), m["shard"]["count"].as_u64()),
        (Some(1), Some(3))
    );
    // 4 runs (2 controllers x 2 samples); shard 1 of 3 holds run 1 only.
    assert_eq!(m["runs_done"].as_u64(), Some(1));
    // MIN/MAX instead of COUNT (an array 4-6: task 6 is shard 2 of 3).
    let b = base.join("b");
    let o = env_run(
        &b,
        &[
            ("SLURM_ARRAY_TASK_ID", "6"),
            ("SLURM_ARRAY_TASK_MIN", "4"),
            ("SLURM_ARRAY_TASK_MAX", "6"),
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = manifest(&b);
    assert_eq!(
        (m["shard"]["index"].as_u64(), m["shard"]["count"].as_u64()),
        (Some(2), Some(3))
    );
    // Shard 0 by flag, then the merge equals a single-process run.
    let c = base.join("c");
    ok(&[
        &study[..],
        &[
            "--shard",
            "0",
            "--shards",
            "3",
            "--out",
            c.to_str().unwrap(),
        ],
    ]
    .concat());
    let merged = base.join("merged");
    ok(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        c.to_str().unwrap(),
    ]);
    let single = base.join("single");
    ok(&[&study[..], &["--out", single.to_str().unwrap()]].concat());
    assert_same(&merged, &single);
    // Bad variables are input errors naming them.
    let o = env_run(
        &base.join("d"),
        &[
            ("SLURM_ARRAY_TASK_ID", "x"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("SLURM_ARRAY_TASK_ID"));
    let o = env_run(
        &base.join("d"),
        &[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
        ],
    );
    assert_eq!(o.status.code(), Some(2));

    // The driver script: an array 0..K-1 of the study's own flags, each task writing
    // OUT/shard-$ID, and a merge after all of them succeeded.
    let script = ok(&[
        "slurm-script",
        "table2",
        "--quick",
        "--controllers",
        "ans,anfsmc",
        "--shards",
        "4",
        "--cpus",
        "3",
        "--partition",
        "short",
        "--time",
        "01:00:00",
        "--binary",
        "/opt/auvlab",
        "--out",
        "/scratch/t2",
    ]);
    assert!(script.starts_with("#!/usr/bin/env bash\n"), "{script}");
    for needle in [
        "set -euo pipefail",
        "OUT=/scratch/t2",
        "--array=0-3",
        "--cpus-per-task=3",
        "--time=01:00:00",
        "--partition=short",
        "--wrap=\"/opt/auvlab study table2 --quick --controllers ans,anfsmc --shards 4 --out $OUT/shard-\\$SLURM_ARRAY_TASK_ID\"",
        "--dependency=afterok:$array",
        "/opt/auvlab merge --out $OUT/merged",
        "$(seq 0 3)",
    ] {
        assert!(script.contains(needle), "{needle:?} is not in\n{script}");
    }
    // The script is valid shell.
    let check = Command::new("bash")
        .arg("-n")
        .arg("-c")
        .arg(&script)
        .status()
        .unwrap();
    assert!(check.success());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_resubmitted_single_array_index_is_still_its_shard() {
    let base = tmp("resubmit");
    let out = base.join("shard-2");
    let o = auvlab()
        .args([
            "study",
            "table2",
            "--quick",
            "--controllers",
            "ans,anfsmc",
            "--samples",
            "2",
            "--quiet",
        ])
        .args(["--shards", "3", "--out", out.to_str().unwrap()])
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_MIN", "2")
        .env("SLURM_ARRAY_TASK_MAX", "2")
        .env("SLURM_ARRAY_TASK_COUNT", "1")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = manifest(&out);
    assert_eq!(
        (m["shard"]["index"].as_u64(), m["shard"]["count"].as_u64()),
        (Some(2), Some(3))
    );
    let _ = std::fs::remove_dir_all(&base);
}
