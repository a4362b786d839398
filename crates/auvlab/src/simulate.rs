//! `auvlab simulate` (placeholder while the model lands).

/// Arguments of `auvlab simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {}

/// Runs `auvlab simulate`.
pub fn run(_args: SimulateArgs) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
