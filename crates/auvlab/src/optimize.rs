//! `auvlab optimize` (being built in crates/metaheuristics; placeholder until it lands).

/// Arguments of `auvlab optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {}

/// Runs `auvlab optimize`.
pub fn run(_args: OptimizeArgs) -> anyhow::Result<()> {
    anyhow::bail!("auvlab optimize is not built yet")
}
