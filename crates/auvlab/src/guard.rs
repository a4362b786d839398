//! Checks made before any work starts, so that a run never computes for hours and then
//! fails to save: the output can be written (exit 2 naming `--out` when it cannot), no other
//! process writes it (an advisory lock), and what the run would write or hold fits the
//! machine (exit 2 naming the flag and the limit).

use crate::InputError;
use experiments::study::output::{
    OutputLock, available_memory, available_space, check_file_writable, check_writable, human_bytes,
};
use std::path::Path;

/// The output folder `dir` (`--out DIR`): created, probed for writing and locked.
pub(crate) fn out_dir(dir: &Path) -> anyhow::Result<OutputLock> {
    check_writable(dir).map_err(|e| InputError::from_display(format!("--out: {e}")))?;
    OutputLock::folder(dir).map_err(InputError::from_display)
}

/// The output file `path` (`--out FILE`): its folder probed for writing, the file locked.
pub(crate) fn out_file(path: &Path) -> anyhow::Result<OutputLock> {
    check_file_writable(path).map_err(|e| InputError::from_display(format!("--out: {e}")))?;
    OutputLock::file(path).map_err(InputError::from_display)
}

/// Refuses a run whose output (`bytes`, an estimate) would not fit the free space of the
/// file system that holds `place`; `flag` is what to change.
pub(crate) fn room_on_disk(place: &Path, what: &str, bytes: f64, flag: &str) -> anyhow::Result<()> {
    if let Some(free) = available_space(place)
        && bytes > free as f64
    {
        return Err(InputError::from_display(format!(
            "{flag}: {what} would take about {} but the file system of {} has {} free; \
             shorten the run or write elsewhere",
            human_bytes(bytes),
            place.display(),
            human_bytes(free as f64)
        )));
    }
    Ok(())
}

/// Refuses a setting whose memory (`bytes`, a lower bound) exceeds what the machine has
/// available; `flag` names the setting.
pub(crate) fn room_in_memory(what: &str, bytes: f64, flag: &str) -> anyhow::Result<()> {
    // Without /proc/meminfo, refuse only what no 64-bit machine can address.
    let limit = available_memory().map_or(2f64.powi(47), |m| m as f64);
    if bytes > limit {
        return Err(InputError::from_display(format!(
            "{flag}: {what} needs at least {} of memory but {} is available",
            human_bytes(bytes),
            human_bytes(limit)
        )));
    }
    Ok(())
}

/// The provenance of an output as JSON: program, version, git revision, command line.
pub(crate) fn provenance() -> serde_json::Value {
    serde_json::to_value(crate::study::provenance()).expect("provenance is plain data")
}

/// `--threads N` (alias `--jobs`): at least 1 when given (0 would silently mean every core).
pub(crate) fn threads(n: Option<usize>) -> anyhow::Result<()> {
    if n == Some(0) {
        return Err(InputError::from_display(
            "--threads must be at least 1 (got 0); leave it out for every core",
        ));
    }
    Ok(())
}
