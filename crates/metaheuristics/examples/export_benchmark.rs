//! Prints a benchmark's box and optimum as JSON, to cross-check the same (shifted)
//! function in another library.
//!
//! `cargo run -p metaheuristics --example export_benchmark -- shifted-rastrigin 30`

use metaheuristics::Problem;
use metaheuristics::benchmarks::Benchmark;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("shifted-rastrigin", String::as_str);
    let dim: usize = args.get(1).map_or(Ok(30), |s| s.parse())?;
    let b = Benchmark::by_name(name, dim)?;
    let x = b.optimum_position();
    let json = serde_json::json!({
        "name": b.name(),
        "dim": dim,
        "lower": b.bounds().lower(),
        "upper": b.bounds().upper(),
        "optimum_position": x,
        "optimum_value": b.cost(&x),
    });
    println!("{json}");
    Ok(())
}
