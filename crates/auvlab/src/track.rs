//! `auvlab track` (placeholder while the closed loop lands).

/// Arguments of `auvlab track`.
#[derive(Debug, clap::Args)]
pub struct TrackArgs {}

/// Runs `auvlab track`.
pub fn run(_args: TrackArgs) -> anyhow::Result<()> {
    anyhow::bail!("auvlab track is not built yet")
}
