//! Project automation for auvlab, in Rust rather than shell scripts (after rust-analyzer).
//!
//! ```text
//! cargo xtask ci              # what .ci/run does: fmt check, clippy -D warnings, tests (both code paths), slurm-test
//! cargo xtask bless           # regenerate the golden result files (docs/testing.md)
//! cargo xtask bench [NAME]    # criterion benches (all, or one bench target) and a summary
//! cargo xtask run-default     # the README's main job: reproduce --quick, into out/reproduce
//! cargo xtask reproduce       # every figure and table of the paper's Section 4 and report.html
//! cargo xtask browser-check REPORT   # headless Chromium: no console error, the 3-D view plays
//! cargo xtask slurm-test      # a real one-node Slurm cluster runs a 4-shard study + merge
//! cargo xtask fuzz [SECONDS]  # the file parsers' fuzz targets (fuzz/), SECONDS each
//! cargo xtask tidy            # the repository's written invariants, checked (xtask/src/tidy.rs)
//! ```
//!
//! `reproduce` links no simulation crate: it builds the release `auvlab` binary and calls
//! `auvlab study …` (which resumes whatever is already in the output folder) and
//! `auvlab plot`.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

mod bless;
mod fuzz;
mod slurm;
mod tidy;

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = project_root();
    match args.first().map(String::as_str) {
        Some("ci") => ci(&root),
        Some("bless") => bless::bless(&root),
        Some("bench") => bench(&root, args.get(1).map(String::as_str)),
        Some("run-default") => run_default(&root),
        Some("reproduce") => reproduce(&root, &args[1..]),
        Some("browser-check") => browser_check(&root, &args[1..]),
        Some("slurm-test") => slurm::slurm_test(&root, args.iter().any(|a| a == "--dev")),
        Some("fuzz") => fuzz::fuzz(&root, &args[1..]),
        Some("tidy") => tidy::tidy(&root),
        Some("help") | Some("--help") | Some("-h") | None => {
            println!("{}", HELP);
            Ok(())
        }
        Some(other) => bail!("unknown task `{other}`\n\n{HELP}"),
    }
}

const HELP: &str = "cargo xtask <task>

tasks:
  ci             cargo fmt --check, clippy --workspace --all-targets -D warnings, tidy, cargo test --workspace --locked,
                 the dispatch-dependent crates' tests again on the portable path (AUVLAB_PORTABLE=1), the test of
                 examples/own-controller (outside the workspace), the MSRV build (Rust 1.89, when installed),
                 slurm-test --dev, reproduce --quick into out/ci-reproduce and its browser check
                 (what .ci/run does)
  bless          regenerate the golden result files (AUVLAB_BLESS=1 cargo test --test golden for metaheuristics
                 and experiments) and show which changed; commit a regenerate on its own with before/after figures
  bench [NAME]   run the criterion benches (all, or the bench target NAME) and print the medians
  run-default    run the README's main job: reproduce --quick (every study, figure, table and the report)
  reproduce [--quick|--full] [--only fig3,fig4,table1,fig5,fig6,fig7,fig8,table2,fig9,sensitivity,robustness,tuning-variance]
            [--jobs N] [--out DIR] [--bathymetry FILE [--origin LON,LAT] [--elevation]] [--synthetic-seafloor]
                 build the release auvlab, run the studies the items need (resuming what is in DIR; --quick, the
                 default, takes a few minutes, --full the paper's budgets: hours), draw every figure and table
                 (auvlab plot) and write DIR/report.html (default DIR: out/reproduce)
  browser-check REPORT [--out DIR]
                 open REPORT in headless Chromium (installed with apt-get when missing): no console error, the 3-D
                 view renders (screenshot not blank) and its play control moves the vehicle; screenshots in DIR
  slurm-test [--dev]
                 install slurm-wlm and munge if missing (root), start a one-node cluster on loopback, run
                 `auvlab slurm-script table2 --quick --controllers ans,anfsmc --shards 4` (array + merge), check the
                 merged results equal a single-process run's, stop the daemons it started (--dev: the debug
                 build of auvlab instead of a release build)
  fuzz [SECONDS] [--replay]
                 run every fuzz target of fuzz/ (scenario, vehicle, params) for SECONDS (default 60) each with
                 cargo-fuzz (installed if missing; needs a nightly toolchain); without nightly or with --replay,
                 replay the seed corpora through the same checks on stable
  tidy           check the written invariants: doc paths and anchors resolve, nothing points outside the
                 repository, the crate graph matches docs/ARCHITECTURE.md, no unused dependency, library crates
                 inherit the workspace lints, docs/equations.md resolves, one tag form for the paper's equations";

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
    tidy::tidy(root)?;
    cargo(root, &["test", "--workspace", "--locked"])?;
    portable_pass(root)?;
    example_outside_workspace(root)?;
    msrv_build(root)?;
    slurm::slurm_test(root, true)?;
    let out = root.join("out/ci-reproduce");
    let s = |a: &str| a.to_string();
    reproduce(root, &[s("--quick"), s("--out"), out.display().to_string()])?;
    browser_check(
        root,
        &[
            out.join("report.html").display().to_string(),
            s("--out"),
            root.join("out/ci-browser-check").display().to_string(),
        ],
    )
}

/// The crates whose results go through the run-time AVX2 dispatch of `auvlab-simd` (the
/// optimisers' kernels, the lane-batched closed loop, and their dependents): CI tests them a
/// second time on the portable path.
const DISPATCH_DEPENDENT: [&str; 5] = [
    "auvlab-simd",
    "metaheuristics",
    "baselines",
    "experiments",
    "auvlab",
];

/// `AUVLAB_PORTABLE=1 cargo test --locked -p …` over [`DISPATCH_DEPENDENT`]: the suite on
/// the portable code path (the first pass ran the AVX2 kernels where the CPU has them).
fn portable_pass(root: &Path) -> Result<()> {
    let mut args = vec!["test", "--locked"];
    for p in DISPATCH_DEPENDENT {
        args.extend(["-p", p]);
    }
    eprintln!("$ AUVLAB_PORTABLE=1 cargo {}", args.join(" "));
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(&args)
        .env("AUVLAB_PORTABLE", "1")
        .current_dir(root)
        .status()
        .context("cannot start cargo test")?;
    if !status.success() {
        bail!("the portable-path tests failed ({status})");
    }
    Ok(())
}

/// Tests `examples/own-controller`, a crate outside the workspace that depends on the
/// library crates by path (its own Cargo.lock, built in the workspace's target folder).
fn example_outside_workspace(root: &Path) -> Result<()> {
    let args = [
        "test",
        "--locked",
        "--manifest-path",
        "examples/own-controller/Cargo.toml",
    ];
    eprintln!("$ CARGO_TARGET_DIR=target cargo {}", args.join(" "));
    let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(args)
        .env("CARGO_TARGET_DIR", root.join("target"))
        .current_dir(root)
        .status()
        .context("cannot start cargo test for examples/own-controller")?;
    if !status.success() {
        bail!("the example outside the workspace failed ({status})");
    }
    Ok(())
}

/// Builds the workspace with the toolchain of its `rust-version` (1.89) when rustup has it;
/// says so when it is skipped. Clippy's `incompatible_msrv` lint (run above) checks the
/// standard-library items against the same version on any toolchain.
fn msrv_build(root: &Path) -> Result<()> {
    const MSRV: &str = "1.89";
    let listed = Command::new("rustup")
        .args(["toolchain", "list"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).into_owned())
        .unwrap_or_default();
    if !listed.lines().any(|l| l.starts_with(MSRV)) {
        eprintln!(
            "MSRV build SKIPPED: the {MSRV} toolchain is not installed \
             (`rustup toolchain install {MSRV}`); clippy's incompatible_msrv lint still ran"
        );
        return Ok(());
    }
    eprintln!("$ rustup run {MSRV} cargo check --workspace --all-targets --locked");
    let status = Command::new("rustup")
        .args([
            "run",
            MSRV,
            "cargo",
            "check",
            "--workspace",
            "--all-targets",
            "--locked",
        ])
        .env("CARGO_TARGET_DIR", root.join("target/msrv"))
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("RUSTC")
        .current_dir(root)
        .status()
        .context("cannot start the MSRV build")?;
    if !status.success() {
        bail!("the workspace does not build with Rust {MSRV} ({status})");
    }
    Ok(())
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
    reproduce(root, &["--quick".to_string()])
}

/// The items `reproduce` knows, and the studies each needs (in the order they run).
const REPRODUCE_ITEMS: [(&str, &[&str]); 13] = [
    ("fig3", &["population"]),
    ("cd", &["population"]),
    ("fig4", &["population", "convergence"]),
    ("table1", &["population", "convergence"]),
    ("fig5", &["tracking"]),
    ("fig6", &["tracking"]),
    ("fig7", &["tracking"]),
    ("fig8", &["tracking"]),
    ("table2", &["table2"]),
    ("fig9", &["table2"]),
    ("sensitivity", &["sensitivity"]),
    ("robustness", &["robustness"]),
    ("tuning-variance", &["tuning-variance"]),
];

/// Studies that may not exist in this build of auvlab yet: an "unknown study" answer is a
/// note and the item is skipped.
const OPTIONAL_STUDIES: [&str; 3] = ["sensitivity", "robustness", "tuning-variance"];

/// The options of `cargo xtask reproduce`.
#[derive(Debug, Clone, PartialEq)]
struct ReproduceArgs {
    full: bool,
    only: Option<Vec<String>>,
    jobs: Option<usize>,
    out: PathBuf,
    plot_flags: Vec<String>,
}

fn parse_reproduce(root: &Path, args: &[String]) -> Result<ReproduceArgs> {
    let mut r = ReproduceArgs {
        full: false,
        only: None,
        jobs: None,
        out: root.join("out/reproduce"),
        plot_flags: vec![],
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
            _ => (a.as_str(), None),
        };
        let mut value = |name: &str| -> Result<String> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it
                    .next()
                    .cloned()
                    .with_context(|| format!("{name} needs a value")),
            }
        };
        match flag {
            "--quick" => r.full = false,
            "--full" => r.full = true,
            "--only" => {
                let v = value("--only")?;
                let names: Vec<String> = v
                    .split(',')
                    .map(|s| s.trim().to_string())
                    .filter(|s| !s.is_empty())
                    .collect();
                for n in &names {
                    if !REPRODUCE_ITEMS.iter().any(|(i, _)| i == n) {
                        bail!(
                            "--only: unknown item {n:?} (allowed: {})",
                            REPRODUCE_ITEMS
                                .iter()
                                .map(|(i, _)| *i)
                                .collect::<Vec<_>>()
                                .join(",")
                        );
                    }
                }
                if names.is_empty() {
                    bail!("--only: no item named");
                }
                r.only = Some(names);
            }
            "--jobs" | "-j" => {
                let v = value("--jobs")?;
                let n: usize = v
                    .parse()
                    .ok()
                    .filter(|n| *n > 0)
                    .with_context(|| format!("--jobs {v:?}: expected a whole number >= 1"))?;
                r.jobs = Some(n);
            }
            "--out" => r.out = PathBuf::from(value("--out")?),
            "--bathymetry" | "--origin" => {
                let v = value(flag)?;
                r.plot_flags.extend([flag.to_string(), v]);
            }
            "--elevation" | "--synthetic-seafloor" => r.plot_flags.push(flag.to_string()),
            other => bail!("reproduce: unknown option {other:?}\n\n{HELP}"),
        }
    }
    Ok(r)
}

/// The release binary of auvlab (honouring CARGO_TARGET_DIR).
fn auvlab_binary(root: &Path) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .map(|p| if p.is_absolute() { p } else { root.join(p) })
        .unwrap_or_else(|| root.join("target"));
    target
        .join("release")
        .join(format!("auvlab{}", std::env::consts::EXE_SUFFIX))
}

/// Runs the binary with `args`, output shown; an error with its status on failure.
fn run_shown(bin: &Path, args: &[String]) -> Result<()> {
    eprintln!("$ auvlab {}", args.join(" "));
    let status = Command::new(bin)
        .args(args)
        .status()
        .with_context(|| format!("cannot start {}", bin.display()))?;
    if !status.success() {
        bail!("auvlab {} failed ({status})", args.join(" "));
    }
    Ok(())
}

/// What happened to one study.
enum StudyRun {
    Done,
    Unknown(String),
}

/// Runs a study that this build may not know: its error output is captured so that
/// "unknown study" can be told apart from a real failure.
fn run_optional(bin: &Path, args: &[String]) -> Result<StudyRun> {
    eprintln!("$ auvlab {}", args.join(" "));
    let out = Command::new(bin)
        .args(args)
        .stdout(std::process::Stdio::inherit())
        .stderr(std::process::Stdio::piped())
        .output()
        .with_context(|| format!("cannot start {}", bin.display()))?;
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    if out.status.success() {
        eprint!("{err}");
        return Ok(StudyRun::Done);
    }
    if err.contains("unknown study") {
        return Ok(StudyRun::Unknown(err.trim().to_string()));
    }
    eprint!("{err}");
    bail!("auvlab {} failed ({})", args.join(" "), out.status)
}

fn reproduce(root: &Path, args: &[String]) -> Result<()> {
    let opts = parse_reproduce(root, args)?;
    let start = std::time::Instant::now();
    let mut times: Vec<(String, f64)> = Vec::new();
    let t = std::time::Instant::now();
    cargo(root, &["build", "--release", "--locked", "-p", "auvlab"])?;
    times.push(("build".into(), t.elapsed().as_secs_f64()));
    let bin = auvlab_binary(root);
    if !bin.is_file() {
        bail!("the build did not leave {}", bin.display());
    }
    std::fs::create_dir_all(&opts.out)
        .with_context(|| format!("cannot create {}", opts.out.display()))?;
    let wanted: Vec<&str> = match &opts.only {
        Some(v) => REPRODUCE_ITEMS
            .iter()
            .map(|(i, _)| *i)
            .filter(|i| v.iter().any(|x| x == i))
            .collect(),
        None => REPRODUCE_ITEMS.iter().map(|(i, _)| *i).collect(),
    };
    let mut studies: Vec<&str> = Vec::new();
    for (i, s) in REPRODUCE_ITEMS {
        if wanted.contains(&i) {
            for st in s {
                if !studies.contains(st) {
                    studies.push(st);
                }
            }
        }
    }
    let order = [
        "population",
        "convergence",
        "tracking",
        "table2",
        "sensitivity",
        "robustness",
        "tuning-variance",
    ];
    studies.sort_by_key(|s| order.iter().position(|o| o == s));
    let mut unavailable: Vec<&str> = Vec::new();
    for s in &studies {
        let dir = opts.out.join(s);
        let mut a: Vec<String> = vec!["study".into(), s.to_string()];
        if opts.full {
            // The paper's budgets: the studies' defaults.
        } else if *s != "tracking" {
            a.push("--quick".into());
        }
        if *s == "convergence" {
            a.extend([
                "--from".into(),
                opts.out.join("population").display().to_string(),
            ]);
        }
        if let Some(j) = opts.jobs {
            a.extend(["--jobs".into(), j.to_string()]);
        }
        a.extend(["--out".into(), dir.display().to_string()]);
        let t = std::time::Instant::now();
        if OPTIONAL_STUDIES.contains(s) {
            if let StudyRun::Unknown(msg) = run_optional(&bin, &a)? {
                println!("note: skipping {s}: this build of auvlab has no `{s}` study yet ({msg})");
                unavailable.push(s);
                continue;
            }
        } else {
            run_shown(&bin, &a)?;
        }
        times.push((format!("study {s}"), t.elapsed().as_secs_f64()));
    }
    let items: Vec<&str> = wanted
        .iter()
        .copied()
        .filter(|i| {
            REPRODUCE_ITEMS
                .iter()
                .find(|(n, _)| n == i)
                .is_some_and(|(_, s)| s.iter().all(|st| !unavailable.contains(st)))
        })
        .collect();
    let report = opts.out.join("report.html");
    if items.is_empty() {
        println!("nothing to draw: every requested item's study is unavailable");
    } else {
        let mut a: Vec<String> = vec![
            "plot".into(),
            "--results".into(),
            opts.out.display().to_string(),
            "--out".into(),
            opts.out.join("figures").display().to_string(),
            "--only".into(),
            items.join(","),
            "--report".into(),
            report.display().to_string(),
        ];
        a.extend(opts.plot_flags.iter().cloned());
        let t = std::time::Instant::now();
        run_shown(&bin, &a)?;
        times.push(("plot and report".into(), t.elapsed().as_secs_f64()));
    }
    println!(
        "\nreproduce ({}):",
        if opts.full { "full budgets" } else { "quick" }
    );
    for (what, s) in &times {
        println!("  {what:<24} {s:>8.1} s");
    }
    println!("  {:<24} {:>8.1} s", "total", start.elapsed().as_secs_f64());
    if items.is_empty() {
        return Ok(());
    }
    println!("report: {}", report.display());
    println!("figures and tables: {}", opts.out.join("figures").display());
    Ok(())
}

// ---------------------------------------------------------------------------------------
// browser-check

/// Finds a Chromium binary, installing Debian's `chromium` with apt-get when none is there.
fn chromium() -> Result<PathBuf> {
    let find = || {
        ["chromium", "chromium-browser", "google-chrome", "chrome"]
            .iter()
            .find_map(|n| {
                std::env::var_os("PATH").and_then(|paths| {
                    std::env::split_paths(&paths)
                        .map(|d| d.join(n))
                        .find(|p| p.is_file())
                })
            })
    };
    if let Some(p) = find() {
        return Ok(p);
    }
    eprintln!("chromium is not installed: installing Debian's `chromium` with apt-get");
    for args in [
        vec!["update", "-qq"],
        vec![
            "install",
            "-y",
            "-qq",
            "--no-install-recommends",
            "chromium",
        ],
    ] {
        let status = Command::new("apt-get")
            .args(&args)
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .context("cannot run apt-get (install chromium by hand)")?;
        if !status.success() {
            bail!(
                "apt-get {} failed ({status}); install chromium by hand",
                args.join(" ")
            );
        }
    }
    find().context("apt-get installed chromium but no chromium binary is on PATH")
}

/// A fresh, empty folder for Chromium's profile.
fn temp_dir(tag: &str) -> Result<PathBuf> {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let d = std::env::temp_dir().join(format!("auvlab-{tag}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&d).with_context(|| format!("cannot create {}", d.display()))?;
    Ok(d)
}

/// Runs headless Chromium on `url` with `extra` flags; returns (stdout, stderr).
fn headless(bin: &Path, url: &str, extra: &[String]) -> Result<(String, String)> {
    let profile = temp_dir("chromium")?;
    let mut args: Vec<String> = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--no-first-run",
        "--hide-scrollbars",
        "--enable-logging=stderr",
        "--v=0",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.push(format!("--user-data-dir={}", profile.display()));
    args.extend(extra.iter().cloned());
    args.push(url.to_string());
    let out = Command::new(bin)
        .args(&args)
        .output()
        .with_context(|| format!("cannot start {}", bin.display()))?;
    let _ = std::fs::remove_dir_all(&profile);
    if !out.status.success() {
        bail!(
            "chromium failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok((
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    ))
}

/// The text content of the first element with `id` (a plain scan of the dumped DOM).
fn element<'a>(dom: &'a str, id: &str) -> Option<(&'a str, &'a str)> {
    let key = format!("id=\"{id}\"");
    let at = dom.find(&key)?;
    let open_start = dom[..at].rfind('<')?;
    let open_end = at + dom[at..].find('>')?;
    let tag: String = dom[open_start + 1..]
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric())
        .collect();
    let close = format!("</{tag}>");
    let body_end = open_end + 1 + dom[open_end + 1..].find(&close)?;
    Some((&dom[open_start..=open_end], &dom[open_end + 1..body_end]))
}

/// An attribute of an opening tag.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    let end = at + tag[at..].find('"')?;
    Some(&tag[at..end])
}

/// Console errors in Chromium's log (uncaught exceptions and console.error).
fn console_errors(log: &str) -> Vec<String> {
    log.lines()
        .filter(|l| {
            l.contains("CONSOLE")
                && (l.contains("Uncaught") || l.contains("Error") || l.contains("error"))
        })
        .map(|l| l.trim().to_string())
        .collect()
}

/// Pixel statistics of a PNG: (pixels, pixels of the viewer's dark-sea background, distinct
/// colours among a sample).
fn png_stats(path: &Path) -> Result<(usize, usize, usize)> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().context("the screenshot is not a PNG")?;
    let size = reader
        .output_buffer_size()
        .context("the screenshot's size is unknown")?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .context("cannot decode the screenshot")?;
    let ch = info.color_type.samples();
    let px = (info.width * info.height) as usize;
    let mut dark_blue = 0;
    let mut colours = std::collections::BTreeSet::new();
    for i in 0..px {
        let p = &buf[i * ch..i * ch + ch.min(3)];
        let (r, g, b) = (
            p[0],
            p.get(1).copied().unwrap_or(p[0]),
            p.get(2).copied().unwrap_or(p[0]),
        );
        if b > r.saturating_add(20) && b < 200 && r < 90 {
            dark_blue += 1;
        }
        if i % 7 == 0 {
            colours.insert((r, g, b));
        }
    }
    Ok((px, dark_blue, colours.len()))
}

fn browser_check(root: &Path, args: &[String]) -> Result<()> {
    let mut report: Option<PathBuf> = None;
    let mut out = root.join("out/browser-check");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(it.next().context("--out needs a folder")?),
            s if !s.starts_with("--") && report.is_none() => report = Some(PathBuf::from(s)),
            other => bail!("browser-check: unexpected argument {other:?}\n\n{HELP}"),
        }
    }
    let report =
        report.context("browser-check needs the report: cargo xtask browser-check REPORT")?;
    let report = std::path::absolute(&report)
        .with_context(|| format!("cannot resolve {}", report.display()))?;
    if !report.is_file() {
        bail!(
            "{} is not a file (make it with `cargo xtask reproduce`)",
            report.display()
        );
    }
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let bin = chromium()?;
    let base = format!("file://{}", report.display());
    let page = out.join("page.png");
    let viewer = out.join("viewer.png");
    let budget = "--virtual-time-budget=6000".to_string();
    let (_, log1) = headless(
        &bin,
        &base,
        &[
            "--window-size=1280,2400".into(),
            budget.clone(),
            format!("--screenshot={}", page.display()),
        ],
    )?;
    let played = format!("{base}?autoplay=1&speed=4&only=viewer");
    let (_, log2) = headless(
        &bin,
        &played,
        &[
            "--window-size=1280,1000".into(),
            budget.clone(),
            format!("--screenshot={}", viewer.display()),
        ],
    )?;
    let (dom, log3) = headless(&bin, &played, &[budget, "--dump-dom".into()])?;
    let (still, _) = headless(
        &bin,
        &base,
        &["--virtual-time-budget=2000".into(), "--dump-dom".into()],
    )?;
    std::fs::write(out.join("dom.html"), &dom).context("cannot write dom.html")?;
    let mut failures = Vec::new();
    let errors: Vec<String> = [log1, log2, log3]
        .iter()
        .flat_map(|l| console_errors(l))
        .collect();
    if !errors.is_empty() {
        failures.push(format!("console errors:\n  {}", errors.join("\n  ")));
    }
    match element(&dom, "js-errors") {
        Some((tag, body)) if tag.contains("hidden") && body.trim().is_empty() => {}
        Some((_, body)) => failures.push(format!("the page caught script errors: {}", body.trim())),
        None => {
            failures.push("the report has no #js-errors element (not an auvlab report?)".into())
        }
    }
    let frame = |d: &str| -> Option<usize> {
        element(d, "frame-index").and_then(|(_, b)| b.trim().parse().ok())
    };
    let (f0, f1) = (frame(&still), frame(&dom));
    match (f0, f1) {
        (Some(0), Some(n)) if n > 0 => {
            println!("play control: frame 0 before, frame {n} after the scripted play")
        }
        _ => failures.push(format!(
            "the play control did not move the vehicle (frame before {f0:?}, after {f1:?})"
        )),
    }
    let drawn = element(&dom, "view3d")
        .and_then(|(tag, _)| attribute(tag, "data-drawn"))
        .and_then(|v| v.parse::<usize>().ok())
        .unwrap_or(0);
    if drawn == 0 {
        failures.push("the 3-D canvas was never drawn (data-drawn missing)".into());
    }
    let (px, sea, colours) = png_stats(&viewer)?;
    println!(
        "viewer screenshot {}: {colours} colours in a sample, {:.0} % viewer background, canvas drawn {drawn} times",
        viewer.display(),
        100.0 * sea as f64 / px.max(1) as f64
    );
    if colours < 50 || (sea as f64) < 0.15 * px as f64 {
        failures.push(format!(
            "the 3-D view looks blank in {} ({colours} colours, {sea} of {px} pixels of its background)",
            viewer.display()
        ));
    }
    println!("page screenshot {}", page.display());
    if failures.is_empty() {
        println!("browser check passed: {}", report.display());
        Ok(())
    } else {
        bail!("browser check failed:\n- {}", failures.join("\n- "))
    }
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

    #[test]
    fn reproduce_flags() {
        let root = Path::new("/r");
        let a = parse_reproduce(root, &[]).unwrap();
        assert!(!a.full && a.only.is_none() && a.out == root.join("out/reproduce"));
        let v: Vec<String> = [
            "--full",
            "--only",
            "fig3,table2",
            "--jobs=2",
            "--out",
            "x",
            "--synthetic-seafloor",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let a = parse_reproduce(root, &v).unwrap();
        assert!(a.full);
        assert_eq!(a.only, Some(vec!["fig3".to_string(), "table2".to_string()]));
        assert_eq!(a.jobs, Some(2));
        assert_eq!(a.out, PathBuf::from("x"));
        assert_eq!(a.plot_flags, vec!["--synthetic-seafloor".to_string()]);
        let bad = parse_reproduce(root, &["--only".into(), "fig10".into()]).unwrap_err();
        assert!(bad.to_string().contains("fig10"));
        assert!(parse_reproduce(root, &["--jobs".into(), "0".into()]).is_err());
    }

    #[test]
    fn reads_the_dumped_dom() {
        let dom = r#"<div><output id="frame-index">12</output><canvas id="view3d" width="3" data-drawn="4"></canvas><div id="js-errors" hidden=""></div></div>"#;
        assert_eq!(element(dom, "frame-index").unwrap().1, "12");
        let (tag, _) = element(dom, "view3d").unwrap();
        assert_eq!(attribute(tag, "data-drawn"), Some("4"));
        let (tag, body) = element(dom, "js-errors").unwrap();
        assert!(tag.contains("hidden") && body.is_empty());
        assert_eq!(
            console_errors("[1:2:INFO:CONSOLE(3)] \"Uncaught TypeError: x\", source: f (3)\nok")
                .len(),
            1
        );
    }
}
