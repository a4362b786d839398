//! `cargo xtask slurm-test`: a real, single-node Slurm cluster on this machine (loopback
//! only), running the script `auvlab slurm-script` prints, and a check that the merged
//! results equal a single-process run's.
//!
//! 1. Installs Debian's `slurm-wlm` and `munge` when `slurmctld`, `slurmd`, `sbatch` or
//!    `munged` is missing (`apt-get update`, `apt-get install -y`; needs root).
//! 2. Writes into a fresh temporary folder a munge key, a `slurm.conf` for one node
//!    (this host at 127.0.0.1, free loopback ports, every state, spool, pid and log file in
//!    the folder, no accounting database) and a `cgroup.conf` that constrains nothing.
//! 3. Starts `munged`, `slurmctld` and `slurmd` with those files and waits for the node to
//!    be idle.
//! 4. Runs the script of `auvlab slurm-script table2 --quick --controllers ans,anfsmc
//!    --shards 4 --cpus 1 --out DIR/slurm` (an array of 4 shards and a merge job with
//!    `--dependency=afterok`), polls `squeue` until every job has left the queue and
//!    `scontrol` until each reports COMPLETED (with a time limit).
//! 5. Runs `auvlab study table2 --quick --controllers ans,anfsmc --out DIR/single` in one
//!    process and checks that every file of the merged folder but `manifest.json`,
//!    `timing.csv` and the run records (which hold wall times) is byte-identical to it.
//! 6. Stops the three daemons it started, by their pid, whatever happened; removes the
//!    folder on success and keeps it (logs included) on failure.
//!
//! `--dev` runs the test-profile build of `auvlab` (`target/debug/auvlab`, which `cargo
//! test` has just built: what `.ci/run` uses) instead of building a release binary.

use anyhow::{Context, Result, bail};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// How long the jobs may take before the test fails.
const JOBS_TIMEOUT: Duration = Duration::from_secs(900);
/// How long the daemons may take to come up.
const START_TIMEOUT: Duration = Duration::from_secs(60);

/// The study both runs compute.
const STUDY: [&str; 5] = [
    "table2",
    "--quick",
    "--controllers",
    "ans,anfsmc",
    "--quiet",
];

fn have(tool: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {tool}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn run(cmd: &mut Command) -> Result<Output> {
    let out = cmd
        .output()
        .with_context(|| format!("cannot start {cmd:?}"))?;
    if !out.status.success() {
        bail!(
            "{cmd:?} failed ({}):\n{}{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(out)
}

fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).trim().to_string()
}

/// Installs slurm-wlm and munge from Debian when a tool is missing.
fn install() -> Result<()> {
    let tools = [
        "slurmctld",
        "slurmd",
        "sbatch",
        "squeue",
        "scontrol",
        "sinfo",
        "munged",
    ];
    let missing: Vec<&str> = tools.iter().copied().filter(|t| !have(t)).collect();
    if missing.is_empty() {
        return Ok(());
    }
    eprintln!(
        "slurm-test: {} missing; installing slurm-wlm and munge",
        missing.join(", ")
    );
    let uid = text(&run(Command::new("id").arg("-u"))?);
    if uid != "0" {
        bail!("installing slurm-wlm and munge needs root (apt-get); run as root or install them");
    }
    run(Command::new("apt-get").args(["update", "-qq"]))?;
    run(Command::new("apt-get")
        .args(["install", "-y", "-qq", "slurm-wlm", "munge"])
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    Ok(())
}

/// A free TCP port on the loopback interface.
fn free_port() -> Result<u16> {
    let l = std::net::TcpListener::bind("127.0.0.1:0").context("cannot bind a loopback port")?;
    Ok(l.local_addr()?.port())
}

/// The daemons this test started, stopped by their pid when dropped (also on failure).
struct Daemons {
    pids: Vec<(String, u32)>,
}

impl Daemons {
    /// Waits for `pid_file` (written by a daemon that forked) and records its pid.
    fn started(&mut self, name: &str, pid_file: &Path) -> Result<()> {
        let clock = Instant::now();
        loop {
            if let Ok(s) = std::fs::read_to_string(pid_file)
                && let Ok(pid) = s.trim().parse::<u32>()
            {
                self.pids.push((name.to_string(), pid));
                return Ok(());
            }
            if clock.elapsed() > START_TIMEOUT {
                bail!("{name} wrote no pid file {} in time", pid_file.display());
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Daemons {
    fn drop(&mut self) {
        let alive = |pid: u32| Path::new(&format!("/proc/{pid}")).exists();
        for (name, pid) in self.pids.iter().rev() {
            let _ = Command::new("kill").arg(pid.to_string()).status();
            let clock = Instant::now();
            while alive(*pid) && clock.elapsed() < Duration::from_secs(10) {
                std::thread::sleep(Duration::from_millis(100));
            }
            if alive(*pid) {
                let _ = Command::new("kill").args(["-9", &pid.to_string()]).status();
            }
            eprintln!("slurm-test: stopped {name} (pid {pid})");
        }
    }
}

/// Every file of a study folder that must be reproducible, by relative path.
fn results(dir: &Path) -> Result<BTreeMap<String, Vec<u8>>> {
    fn walk(base: &Path, d: &Path, out: &mut BTreeMap<String, Vec<u8>>) -> Result<()> {
        for e in std::fs::read_dir(d).with_context(|| format!("cannot read {}", d.display()))? {
            let p = e?.path();
            let rel = p.strip_prefix(base)?.display().to_string();
            if p.is_dir() {
                if rel != "runs" {
                    walk(base, &p, out)?;
                }
            } else if rel != "manifest.json" && rel != "timing.csv" && !rel.starts_with('.') {
                out.insert(rel, std::fs::read(&p)?);
            }
        }
        Ok(())
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out)?;
    Ok(out)
}

/// Runs the test (module docs); `dev` uses the test-profile build (`target/debug/auvlab`,
/// which `cargo test` has already built) instead of a release build.
pub fn slurm_test(root: &Path, dev: bool) -> Result<()> {
    let clock = Instant::now();
    install()?;
    let auvlab = if dev {
        crate::cargo(
            root,
            &["build", "--locked", "--profile", "test", "-p", "auvlab"],
        )?;
        root.join("target/debug/auvlab")
    } else {
        crate::cargo(root, &["build", "--release", "--locked", "-p", "auvlab"])?;
        root.join("target/release/auvlab")
    };
    let dir = std::env::temp_dir().join(format!("auvlab-slurm-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir)?;
    let built = clock.elapsed();
    let result = cluster_run(&dir, &auvlab);
    match &result {
        Ok(t) => {
            let _ = std::fs::remove_dir_all(&dir);
            println!(
                "slurm-test: passed in {:.1} s ({:.1} s install and build, {:.1} s from starting \
                 the daemons to the merged results, {:.1} s single-process reference)",
                clock.elapsed().as_secs_f64(),
                built.as_secs_f64(),
                t.0,
                t.1
            );
            println!("slurm-test: 1 passed, 0 failed");
        }
        Err(_) => eprintln!(
            "slurm-test: failed; the cluster's files and logs are in {}",
            dir.display()
        ),
    }
    result.map(|_| ())
}

/// Starts the cluster, runs both ways and compares; returns (cluster s, single s).
fn cluster_run(dir: &Path, auvlab: &Path) -> Result<(f64, f64)> {
    let clock = Instant::now();
    let abs = |p: &str| dir.join(p);
    for d in ["munge", "state", "spool", "log"] {
        std::fs::create_dir_all(abs(d))?;
    }
    // munge: a fresh key, its socket in the folder.
    let key = abs("munge/munge.key");
    let mut bytes = vec![0u8; 1024];
    {
        use std::io::Read;
        std::fs::File::open("/dev/urandom")?.read_exact(&mut bytes)?;
    }
    std::fs::write(&key, &bytes)?;
    set_mode(&key, 0o400)?;
    set_mode(&abs("munge"), 0o755)?;
    let socket = abs("munge/munge.socket");
    let host = text(&run(Command::new("hostname").arg("-s"))?);
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let (ctl_port, d_port) = (free_port()?, free_port()?);
    let conf = abs("slurm.conf");
    let d = dir.display();
    std::fs::write(
        &conf,
        format!(
            "# Written by cargo xtask slurm-test: one node, this host on loopback only.
ClusterName=auvlabtest
SlurmctldHost={host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort={ctl_port}
SlurmdPort={d_port}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={socket}
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/log/slurmctld.log
SlurmdLogFile={d}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
MinJobAge=3600
NodeName={host} NodeAddr=127.0.0.1 CPUs={cpus} State=UNKNOWN
PartitionName=auvlab Nodes={host} Default=YES MaxTime=INFINITE State=UP
",
            socket = socket.display()
        ),
    )?;
    // Process tracking and task plugins that need no cgroup; the cgroup plugin slurmd
    // still loads constrains nothing.
    std::fs::write(
        abs("cgroup.conf"),
        "CgroupPlugin=autodetect\nConstrainCores=no\nConstrainRAMSpace=no\nConstrainDevices=no\n",
    )?;

    let mut daemons = Daemons { pids: Vec::new() };
    run(Command::new("munged")
        .arg("--force")
        .arg(format!("--key-file={}", key.display()))
        .arg(format!("--socket={}", socket.display()))
        .arg(format!("--pid-file={}", abs("munge/munged.pid").display()))
        .arg(format!("--log-file={}", abs("log/munged.log").display()))
        .arg(format!(
            "--seed-file={}",
            abs("munge/munged.seed").display()
        )))?;
    daemons.started("munged", &abs("munge/munged.pid"))?;
    run(Command::new("slurmctld").arg("-f").arg(&conf))?;
    daemons.started("slurmctld", &abs("slurmctld.pid"))?;
    run(Command::new("slurmd").arg("-f").arg(&conf))?;
    daemons.started("slurmd", &abs("slurmd.pid"))?;
    let slurm = |prog: &str| {
        let mut c = Command::new(prog);
        c.env("SLURM_CONF", &conf);
        c
    };
    let up = Instant::now();
    loop {
        let state = slurm("sinfo").args(["-h", "-o", "%T"]).output();
        if let Ok(o) = &state
            && text(o) == "idle"
        {
            break;
        }
        if up.elapsed() > START_TIMEOUT {
            bail!(
                "the node did not become idle in {} s (sinfo: {:?}); see {}",
                START_TIMEOUT.as_secs(),
                state.map(|o| text(&o)).unwrap_or_default(),
                abs("log").display()
            );
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    eprintln!(
        "slurm-test: munged, slurmctld and slurmd up in {:.1} s (host {host}, {cpus} CPUs, \
         ports {ctl_port}/{d_port})",
        clock.elapsed().as_secs_f64()
    );

    // The driver script, exactly as a user would get it.
    let out = abs("slurm");
    let script = run(Command::new(auvlab)
        .arg("slurm-script")
        .args(STUDY)
        .args([
            "--shards", "4", "--cpus", "1", "--time", "00:20:00", "--binary",
        ])
        .arg(auvlab)
        .arg("--out")
        .arg(&out))?;
    let script_path = abs("submit.sh");
    std::fs::write(&script_path, &script.stdout)?;
    let submitted = text(&run(slurm("bash").arg(&script_path))?);
    eprintln!("slurm-test: {submitted}");
    let ids: Vec<String> = submitted
        .split_whitespace()
        .filter(|w| !w.is_empty() && w.chars().all(|c| c.is_ascii_digit()))
        .map(String::from)
        .collect();
    let [array, merge] = ids.as_slice() else {
        bail!("cannot read the two job ids from the script's output {submitted:?}");
    };
    // Wait until both jobs left the queue, then read their final states.
    let waited = Instant::now();
    loop {
        let q =
            run(slurm("squeue").args(["-h", "-j", &format!("{array},{merge}"), "-o", "%i %T %r"]))?;
        let q = text(&q);
        if q.is_empty() {
            break;
        }
        if q.contains("DependencyNeverSatisfied") {
            bail!("the merge job can never run (a shard failed):\n{q}");
        }
        if waited.elapsed() > JOBS_TIMEOUT {
            bail!(
                "the jobs did not finish in {} s:\n{q}",
                JOBS_TIMEOUT.as_secs()
            );
        }
        std::thread::sleep(Duration::from_secs(1));
    }
    let cluster_s = clock.elapsed().as_secs_f64();
    for id in [array, merge] {
        let s = text(&run(slurm("scontrol").args(["show", "job", id]))?);
        let states: Vec<&str> = s
            .split_whitespace()
            .filter_map(|w| w.strip_prefix("JobState="))
            .collect();
        let expected = if id == array { 4 } else { 1 };
        if states.len() != expected || states.iter().any(|s| *s != "COMPLETED") {
            bail!("job {id} did not complete: states {states:?}\n{s}");
        }
    }
    eprintln!(
        "slurm-test: 4 shards and the merge completed in {:.1} s",
        waited.elapsed().as_secs_f64()
    );

    // The same study in one process.
    let single = abs("single");
    let t = Instant::now();
    run(Command::new(auvlab)
        .arg("study")
        .args(STUDY)
        .arg("--out")
        .arg(&single))?;
    let single_s = t.elapsed().as_secs_f64();
    let merged = out.join("merged");
    let manifest = std::fs::read_to_string(merged.join("manifest.json"))?;
    if !manifest.contains("\"complete\": true") {
        bail!("the merged manifest is not complete:\n{manifest}");
    }
    let (a, b) = (results(&merged)?, results(&single)?);
    if a.keys().ne(b.keys()) {
        bail!(
            "the merged folder holds other files than the single run's: {:?} vs {:?}",
            a.keys().collect::<Vec<_>>(),
            b.keys().collect::<Vec<_>>()
        );
    }
    for (k, v) in &a {
        if v != &b[k] {
            bail!(
                "{k} differs between {} and {}",
                merged.display(),
                single.display()
            );
        }
    }
    eprintln!(
        "slurm-test: merged = single-process run, {} files byte-identical ({})",
        a.len(),
        a.keys().cloned().collect::<Vec<_>>().join(", ")
    );
    drop(daemons);
    Ok((cluster_s, single_s))
}

#[cfg(unix)]
fn set_mode(p: &Path, mode: u32) -> Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(mode))
        .with_context(|| format!("cannot chmod {}", p.display()))
}

#[cfg(not(unix))]
fn set_mode(_p: &Path, _mode: u32) -> Result<()> {
    bail!("the Slurm test needs a Unix machine")
}
