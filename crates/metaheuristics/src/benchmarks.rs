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
use crate::rng::splitmix64;
use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;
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

    crate::simd::avx2_dispatch! {
        /// Value at `z` (unshifted coordinates).
        ///
        /// Runs compiled for AVX2 when the CPU has it ([`crate::simd`]: the same value bit
        /// for bit, twice the vector width for the polynomial kernels).
        #[inline]
        pub fn eval(self, z: &[f64]) -> f64 => eval_avx2, eval_portable;
    }

    /// [`Function::eval`] for any CPU.
    #[inline(always)]
    fn eval_portable(self, z: &[f64]) -> f64 {
        let d = z.len() as f64;
        match self {
            Function::Sphere => z.iter().map(|v| v * v).sum(),
            Function::Rastrigin => {
                if fast_cos_ok(z) {
                    lane_sum(z, |v| v * v - 10.0 * cos_2pi(v) + 10.0)
                } else {
                    z.iter()
                        .map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0)
                        .sum()
                }
            }
            Function::Rosenbrock => z
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (w[0] - 1.0).powi(2))
                .sum(),
            Function::Ackley => {
                let s2: f64 = z.iter().map(|v| v * v).sum::<f64>() / d;
                let sc: f64 = if fast_cos_ok(z) {
                    lane_sum(z, cos_2pi)
                } else {
                    z.iter().map(|v| (2.0 * PI * v).cos()).sum::<f64>()
                } / d;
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

/// Largest `|x|` for which [`cos_2pi`] is used (beyond it the library `cos` is).
const FAST_COS_MAX: f64 = 1.0e6;

/// Whether every component is finite and small enough for [`cos_2pi`].
#[inline]
fn fast_cos_ok(z: &[f64]) -> bool {
    z.iter().fold(true, |ok, v| ok & (v.abs() <= FAST_COS_MAX))
}

/// `Σ g(z_k)` summed in eight interleaved lanes (then pairwise, then the remainder in
/// index order), a fixed order. The values `g(z_k)` are computed 32 at a time into a stack
/// block before they are summed: independent evaluations side by side keep the
/// floating-point units busy (evaluating `g` inside the summation loop leaves one long
/// Horner chain per lane), and the sum is exactly the same.
#[inline(always)]
fn lane_sum(z: &[f64], g: impl Fn(f64) -> f64) -> f64 {
    const BLOCK: usize = 32;
    let mut acc = [0.0f64; 8];
    let mut blocks = z.chunks_exact(BLOCK);
    for b in &mut blocks {
        let mut v = [0.0; BLOCK];
        for (vi, &zi) in v.iter_mut().zip(b) {
            *vi = g(zi);
        }
        for c in v.chunks_exact(8) {
            for j in 0..8 {
                acc[j] += c[j];
            }
        }
    }
    let rest = blocks.remainder();
    let mut v = [0.0; BLOCK];
    for (vi, &zi) in v.iter_mut().zip(rest) {
        *vi = g(zi);
    }
    let v = &v[..rest.len()];
    let chunks = v.chunks_exact(8);
    let rem = chunks.remainder();
    for c in chunks {
        for j in 0..8 {
            acc[j] += c[j];
        }
    }
    let mut s = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
    for &x in rem {
        s += x;
    }
    s
}

/// Taylor coefficients `(−1)^k/(2k)!` of `cos θ` in powers of `θ²`, `k = 0..=10`.
const COS_TAYLOR: [f64; 11] = [
    1.0,
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
    -1.0 / 6_402_373_705_728_000.0,
    1.0 / 2_432_902_008_176_640_000.0,
];

/// `cos(2πx)` for `|x| ≤ 10⁶`, branch-free and vectorisable.
///
/// Exact reduction to half periods: `q = round(2x)` (by the `1.5·2⁵²` trick),
/// `r = 2x − q ∈ [−½, ½]` (exact), `θ = π r ∈ [−π/2, π/2]`, and
/// `cos(2πx) = (−1)^q cos θ` with `cos θ` from its Taylor polynomial to `θ²⁰`
/// (truncation error below `2·10⁻¹⁷`). Absolute error ≤ 5·10⁻¹⁶ against the exact
/// `cos(2πx)` (tested against `f64::cos` on the reduced argument); integers and
/// half-integers give exactly `1` and `−1`, so every optimum value is unaffected. It is
/// more accurate than `(2π·x).cos()`, whose product `2πx` is itself rounded (an error of
/// up to `|2πx|·2⁻⁵³`, 3.6·10⁻¹⁵ at `x = 5.12`).
#[inline(always)]
pub fn cos_2pi(x: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 · 2^52
    let y = 2.0 * x;
    let t = y + MAGIC;
    let q = t - MAGIC;
    let th = (y - q) * PI;
    let z = th * th;
    // cos θ = Σ_{k=0}^{10} (−1)^k θ^{2k}/(2k)!, by Horner's rule in z = θ².
    // (Starting from the last coefficient is exactly Horner from 0: 0·z + c₁₀ = c₁₀.)
    let c = COS_TAYLOR[..10]
        .iter()
        .rev()
        .fold(COS_TAYLOR[10], |acc, &ck| acc * z + ck);
    let sign = t.to_bits() << 63; // bit 0 of t's mantissa is q mod 2
    f64::from_bits(c.to_bits() ^ sign)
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
        let mut rng = InstanceRng::seed_from_u64(seed);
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

/// The generator that defines the benchmark instances (shift vectors, rotations):
/// `ChaCha8Rng::seed_from_u64` with 53-bit uniforms and polar normals — the generator the
/// crate used when the instances (and the peer comparison in `docs/metaheuristics.md`)
/// were first made. It is deliberately separate from the optimisers' [`crate::rng::Rng`],
/// so that a change to the optimisers' generator never changes the problems:
/// `shifted-NAME` and `rotated-NAME` are fixed instances.
struct InstanceRng(ChaCha8Rng);

impl InstanceRng {
    fn seed_from_u64(seed: u64) -> Self {
        Self(ChaCha8Rng::seed_from_u64(seed))
    }

    fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    fn normal(&mut self) -> f64 {
        crate::rng::polar_normal(|| self.uniform())
    }
}

fn random_orthogonal(d: usize, rng: &mut InstanceRng) -> Vec<f64> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `Function::eval` through the AVX2 build (when this CPU has it) and the portable one
    /// give the same bits for every function, for lengths around the lane and block sizes
    /// and for arguments outside the fast cosine's range.
    #[test]
    fn avx2_eval_equals_portable() {
        if !crate::simd::avx2_available() {
            eprintln!(
                "note: avx2_eval_equals_portable skipped: the AVX2 path is not active here \
                 (no AVX2, or AUVLAB_PORTABLE=1)"
            );
            return;
        }
        let mut r = crate::rng::Rng::seed_from_u64(21);
        for f in Function::ALL {
            for len in [1usize, 2, 3, 7, 8, 9, 31, 32, 33, 64, 100] {
                for scale in [1.0, 1e7] {
                    let b = f.bound() * scale;
                    let z: Vec<f64> = (0..len).map(|_| r.range(-b, b)).collect();
                    assert_eq!(
                        f.eval(&z).to_bits(),
                        f.eval_portable(&z).to_bits(),
                        "{} len {len} scale {scale}",
                        f.name()
                    );
                }
            }
        }
    }

    #[test]
    fn cos_2pi_accuracy() {
        let mut worst: f64 = 0.0;
        let mut rng = crate::rng::Rng::seed_from_u64(3);
        for i in 0..200_000 {
            let x = if i < 100_000 {
                rng.range(-10.0, 10.0)
            } else {
                rng.range(-1e6, 1e6)
            };
            // Reference: the exact reduction, then the library on the small argument.
            let y = 2.0 * x;
            let q = y.round_ties_even();
            let th = (y - q) * PI;
            let r = if (q as i64).rem_euclid(2) == 0 {
                th.cos()
            } else {
                -th.cos()
            };
            worst = worst.max((cos_2pi(x) - r).abs());
            if x.abs() <= 10.0 {
                assert!((cos_2pi(x) - (2.0 * PI * x).cos()).abs() <= 1e-14, "{x}");
            }
        }
        assert!(worst <= 5e-16, "{worst}");
        for k in -50..=50 {
            assert_eq!(cos_2pi(k as f64), 1.0);
            assert_eq!(cos_2pi(k as f64 + 0.5), -1.0);
            assert!(cos_2pi(k as f64 + 0.25).abs() < 1e-16);
        }
        assert_eq!(Function::Rastrigin.eval(&[0.0; 30]), 0.0);
        assert!(Function::Ackley.eval(&[0.0; 30]) < 1e-15);
        assert!(Function::Rastrigin.eval(&[f64::NAN; 3]).is_nan());
        let z: Vec<f64> = (0..30).map(|k| 0.37 * k as f64 - 5.0).collect();
        let slow: f64 = z
            .iter()
            .map(|v| v * v - 10.0 * (2.0 * PI * v).cos() + 10.0)
            .sum();
        assert!((Function::Rastrigin.eval(&z) - slow).abs() < 1e-11);
    }

    /// `lane_sum` adds in its documented order (eight lanes over chunks of 8 in index
    /// order, the lanes pairwise, then the remainder), whatever the length.
    #[test]
    fn lane_sum_order() {
        let mut rng = crate::rng::Rng::seed_from_u64(21);
        for len in 0..=100 {
            let z: Vec<f64> = (0..len).map(|_| rng.range(-5.12, 5.12)).collect();
            let g = |v: f64| v * v - 10.0 * cos_2pi(v) + 10.0;
            let mut acc = [0.0f64; 8];
            let full = len / 8 * 8;
            for (k, &v) in z[..full].iter().enumerate() {
                acc[k % 8] += g(v);
            }
            let mut want =
                ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
            for &v in &z[full..] {
                want += g(v);
            }
            assert_eq!(lane_sum(&z, g).to_bits(), want.to_bits(), "len {len}");
        }
    }

    #[test]
    fn instances_are_fixed() {
        // The shift of 30-D shifted-sphere used by the peer comparison (`docs/metaheuristics.md` §5).
        let b = Benchmark::by_name("shifted-sphere", 30).unwrap();
        let o = b.optimum_position();
        assert_eq!(o.len(), 30);
        assert!(o.iter().all(|v| v.abs() <= 80.0));
        assert_eq!(o[0], 56.234757969430945);
        assert_eq!(b.cost(&o), 0.0);
    }
}
