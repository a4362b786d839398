//! Classic benchmark functions with their standard bounds and known optima, plus shifted
//! and shifted-rotated variants (so that a bias toward the origin cannot flatter an
//! algorithm).
//!
//! Bounds are those of Yao, Liu & Lin 1999 (IEEE TEC 3(2), table I), used by the GWO, SMA
//! and GOA papers: sphere `[−100,100]`, Schwefel 2.22 `[−10,10]`, Rosenbrock `[−30,30]`,
//! step `[−100,100]`, Rastrigin `[−5.12,5.12]`, Ackley `[−32,32]`, Griewank `[−600,600]`.
//! Every function has minimum 0.
//!
//! * `shifted-NAME`: `f(x − o)` (Rosenbrock `f(x − o + 1)`), `o_k ~ U(0.8 l_k, 0.8 u_k)`
//!   drawn from a fixed per-function seed, so the optimum `o` is inside the box and away
//!   from the origin.
//! * `rotated-NAME`: `f(M(x − o))` with the same `o` and a random orthogonal `M`
//!   (Gram–Schmidt of a Gaussian matrix, fixed seed): non-separable.

use crate::error::{Error, Result};
use crate::problem::{Bounds, Problem};
use crate::rng::{Rng, splitmix64};
use std::cell::RefCell;
use std::f64::consts::PI;

/// The base functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// `Σ z²`.
    Sphere,
    /// `10D + Σ (z² − 10 cos 2πz)`.
    Rastrigin,
    /// `Σ 100(z_{k+1} − z_k²)² + (z_k − 1)²` (minimum at `z = 1`).
    Rosenbrock,
    /// `−20 exp(−0.2 √(Σz²/D)) − exp(Σ cos(2πz)/D) + 20 + e`.
    Ackley,
    /// `Σ z²/4000 − Π cos(z_k/√k) + 1`.
    Griewank,
    /// Schwefel 2.22: `Σ|z| + Π|z|`.
    Schwefel222,
    /// Step (Yao's f6): `Σ ⌊z + 0.5⌋²`.
    Step,
}

impl Function {
    /// All base functions.
    pub const ALL: [Function; 7] = [
        Function::Sphere,
        Function::Rastrigin,
        Function::Rosenbrock,
        Function::Ackley,
        Function::Griewank,
        Function::Schwefel222,
        Function::Step,
    ];

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Function::Sphere => "sphere",
            Function::Rastrigin => "rastrigin",
            Function::Rosenbrock => "rosenbrock",
            Function::Ackley => "ackley",
            Function::Griewank => "griewank",
            Function::Schwefel222 => "schwefel222",
            Function::Step => "step",
        }
    }

    /// Standard symmetric bound `b` (box `[−b, b]^D`).
    pub fn bound(self) -> f64 {
        match self {
            Function::Sphere | Function::Step => 100.0,
            Function::Rastrigin => 5.12,
            Function::Rosenbrock => 30.0,
            Function::Ackley => 32.0,
            Function::Griewank => 600.0,
            Function::Schwefel222 => 10.0,
        }
    }

    /// Value at `z` (unshifted coordinates).
    pub fn eval(self, z: &[f64]) -> f64 {
        let d = z.len() as f64;
        match self {
            Function::Sphere => z.iter().map(|v| v * v).sum(),
            Function::Rastrigin => z
                .iter()
                .map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0)
                .sum(),
            Function::Rosenbrock => z
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2))
                .sum(),
            Function::Ackley => {
                let s2: f64 = z.iter().map(|v| v * v).sum::<f64>() / d;
                let sc: f64 = z.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>() / d;
                (-20.0 * (-0.2 * s2.sqrt()).exp() - sc.exp() + 20.0 + std::f64::consts::E).max(0.0)
            }
            Function::Griewank => {
                let s: f64 = z.iter().map(|v| v * v).sum::<f64>() / 4000.0;
                let p: f64 = z
                    .iter()
                    .enumerate()
                    .map(|(k, v)| (v / ((k + 1) as f64).sqrt()).cos())
                    .product();
                s - p + 1.0
            }
            Function::Schwefel222 => {
                z.iter().map(|v| v.abs()).sum::<f64>() + z.iter().map(|v| v.abs()).product::<f64>()
            }
            Function::Step => z.iter().map(|v| (v + 0.5).floor().powi(2)).sum(),
        }
    }
}

/// Which transform of the base function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transform {
    /// None: optimum at the origin (Rosenbrock at `1`).
    Plain,
    /// `f(x − o)`.
    Shifted,
    /// `f(M(x − o))`.
    Rotated,
}

/// A benchmark problem.
#[derive(Clone, Debug)]
pub struct Benchmark {
    function: Function,
    transform: Transform,
    bounds: Bounds,
    shift: Vec<f64>,
    rotation: Vec<f64>,
    name: String,
}

thread_local! {
    static SCRATCH: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

impl Benchmark {
    /// The benchmark `function` with `transform` in dimension `dim ≥ 1` (Rosenbrock ≥ 2).
    pub fn new(function: Function, transform: Transform, dim: usize) -> Result<Self> {
        if dim == 0 || (function == Function::Rosenbrock && dim < 2) {
            return Err(Error::Study(format!(
                "dim: {} needs dimension >= {} (got {dim})",
                function.name(),
                if function == Function::Rosenbrock {
                    2
                } else {
                    1
                }
            )));
        }
        let b = function.bound();
        let bounds = Bounds::uniform(dim, -b, b)?;
        let seed = splitmix64(
            function
                .name()
                .bytes()
                .fold(0xF00D_u64, |h, c| splitmix64(h ^ c as u64)),
        );
        let mut rng = Rng::seed_from_u64(seed);
        let shift: Vec<f64> = match transform {
            Transform::Plain => vec![0.0; dim],
            _ => (0..dim).map(|_| rng.range(-0.8 * b, 0.8 * b)).collect(),
        };
        let rotation = if transform == Transform::Rotated {
            random_orthogonal(dim, &mut rng)
        } else {
            Vec::new()
        };
        let name = match transform {
            Transform::Plain => function.name().to_string(),
            Transform::Shifted => format!("shifted-{}", function.name()),
            Transform::Rotated => format!("rotated-{}", function.name()),
        };
        Ok(Self {
            function,
            transform,
            bounds,
            shift,
            rotation,
            name,
        })
    }

    /// All accepted names (`NAME`, `shifted-NAME`, `rotated-NAME`).
    pub fn names() -> Vec<String> {
        let mut v = Vec::new();
        for prefix in ["", "shifted-", "rotated-"] {
            for f in Function::ALL {
                v.push(format!("{prefix}{}", f.name()));
            }
        }
        v
    }

    /// Looks a benchmark up by name (`schwefel2.22` and `schwefel-2.22` are accepted
    /// aliases of `schwefel222`).
    pub fn by_name(name: &str, dim: usize) -> Result<Self> {
        let lower = name.to_ascii_lowercase();
        let (transform, base) = if let Some(b) = lower.strip_prefix("shifted-") {
            (Transform::Shifted, b)
        } else if let Some(b) = lower.strip_prefix("rotated-") {
            (Transform::Rotated, b)
        } else {
            (Transform::Plain, lower.as_str())
        };
        let base = match base {
            "schwefel2.22" | "schwefel-2.22" | "schwefel_2_22" | "schwefel-222" => "schwefel222",
            b => b,
        };
        let f = Function::ALL
            .into_iter()
            .find(|f| f.name() == base)
            .ok_or_else(|| Error::UnknownName {
                kind: "function",
                name: name.to_string(),
                allowed: Self::names().join(", "),
            })?;
        Self::new(f, transform, dim)
    }

    /// The name (`shifted-rastrigin`, …).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The known global minimum value (0 for every function here).
    pub fn optimum_value(&self) -> f64 {
        0.0
    }

    /// A global minimiser.
    pub fn optimum_position(&self) -> Vec<f64> {
        let one = if self.function == Function::Rosenbrock {
            1.0
        } else {
            0.0
        };
        match self.transform {
            Transform::Plain => vec![one; self.bounds.dim()],
            Transform::Shifted => self.shift.clone(),
            // z = M(x − o) + 1·[rosenbrock] = one ⇒ x = o + Mᵀ(one − 1) = o.
            Transform::Rotated => self.shift.clone(),
        }
    }
}

fn random_orthogonal(d: usize, rng: &mut Rng) -> Vec<f64> {
    let mut m: Vec<f64> = (0..d * d).map(|_| rng.normal()).collect();
    for i in 0..d {
        for j in 0..i {
            let dot: f64 = (0..d).map(|k| m[i * d + k] * m[j * d + k]).sum();
            for k in 0..d {
                m[i * d + k] -= dot * m[j * d + k];
            }
        }
        let norm = (0..d).map(|k| m[i * d + k].powi(2)).sum::<f64>().sqrt();
        for k in 0..d {
            m[i * d + k] /= norm;
        }
    }
    m
}

impl Problem for Benchmark {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    fn cost(&self, x: &[f64]) -> f64 {
        let rosen = if self.function == Function::Rosenbrock {
            1.0
        } else {
            0.0
        };
        match self.transform {
            Transform::Plain => self.function.eval(x),
            Transform::Shifted | Transform::Rotated => SCRATCH.with(|buf| {
                let mut z = buf.borrow_mut();
                let d = x.len();
                z.clear();
                if self.transform == Transform::Shifted {
                    z.extend(x.iter().zip(&self.shift).map(|(a, o)| a - o + rosen));
                } else {
                    for i in 0..d {
                        let row = &self.rotation[i * d..(i + 1) * d];
                        let v: f64 = row
                            .iter()
                            .zip(x.iter().zip(&self.shift))
                            .map(|(m, (a, o))| m * (a - o))
                            .sum();
                        z.push(v + rosen);
                    }
                }
                self.function.eval(&z)
            }),
        }
    }
}
