//! Grasshopper optimisation algorithm (Saremi, Mirjalili & Lewis 2017).

use crate::core::{Best, Context, Population, Solver, SolverState};
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// How GOA measures the distance between two grasshoppers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GoaDistance {
    /// As the authors' MATLAB code: coordinates in consecutive pairs `(d, d+1)`, each pair
    /// with its own 2-D distance and unit vector (an odd last coordinate forms a 1-D
    /// block instead of the code's padded dummy coordinate).
    #[default]
    Blocks2,
    /// Euclidean distance over all `D` coordinates (the paper's eq. 2.7; mealpy).
    Full,
}

/// Grasshopper Optimisation Algorithm, Saremi, Mirjalili & Lewis 2017 (Adv. Eng. Softw.
/// 105:30–47), eq. 2.7:
/// `Y_i = c · Σ_{j≠i} c (u − l)/2 · s(2 + d_ij mod 2) · (x_j − x_i)/d_ij + T̂`,
/// `s(r) = f e^{−r/ℓ} − e^{−r}`, `c = c_max − t (c_max − c_min)/T`, target `T̂` = best so
/// far; clip; always replace (synchronous).
///
/// Defaults as the authors' code: `c_max = 1`, `c_min = 4e−5`, `f = 0.5`, `ℓ = 1.5`,
/// [`GoaDistance::Blocks2`]. mealpy's `OriginalGOA` = `Full`, `gaussian = true`,
/// `greedy = true`, `c_max = 2`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Goa {
    /// `c` at the start.
    pub c_max: f64,
    /// `c` at the last iteration.
    pub c_min: f64,
    /// Attraction intensity `f`.
    pub f: f64,
    /// Attractive length scale `ℓ`.
    pub l: f64,
    /// Distance mode.
    pub distance: GoaDistance,
    /// Multiply the social term componentwise by `N(0,1)` draws (mealpy). Default `false`.
    pub gaussian: bool,
    /// Replace a grasshopper only by a better candidate (mealpy). Default `false`.
    pub greedy: bool,
}

impl Default for Goa {
    fn default() -> Self {
        Self {
            c_max: 1.0,
            c_min: 4e-5,
            f: 0.5,
            l: 1.5,
            distance: GoaDistance::Blocks2,
            gaussian: false,
            greedy: false,
        }
    }
}

impl Goa {
    /// mealpy 3.0.3's `OriginalGOA`: distance over all coordinates, an extra `N(0,1)`
    /// factor per component of the social term, greedy replacement, `c_max = 2`.
    pub fn mealpy() -> Self {
        Self {
            c_max: 2.0,
            distance: GoaDistance::Full,
            gaussian: true,
            greedy: true,
            ..Self::default()
        }
    }
}

/// State of [`Goa`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GoaState {
    /// Current grasshoppers.
    pub pop: Population,
    /// Target (best so far).
    pub best: Best,
    /// `c` of the last iteration.
    pub c: f64,
    social: Vec<f64>,
    cand: Vec<f64>,
    cand_f: Vec<f64>,
    /// Scratch: positions transposed (`D × N`), pair distances and forces.
    xt: Vec<f64>,
    dist: Vec<f64>,
    force: Vec<f64>,
    #[serde(default)]
    work_a: Vec<f64>,
    #[serde(default)]
    work_b: Vec<f64>,
    #[serde(default)]
    work_c: Vec<f64>,
    /// Chebyshev coefficients of `s(2 + m)` (empty: evaluate `s` exactly).
    cheb: Vec<f64>,
}

impl SolverState for GoaState {
    fn best_position(&self) -> &[f64] {
        &self.best.x
    }
    fn best_cost(&self) -> f64 {
        self.best.f
    }
    fn population(&self) -> &Population {
        &self.pop
    }
}

impl Goa {
    /// The social force `s(r) = f e^{−r/ℓ} − e^{−r}` (eq. 2.3).
    #[inline]
    pub fn s(&self, r: f64) -> f64 {
        self.f * (-r / self.l).exp() - (-r).exp()
    }
}

/// Degree of the Chebyshev interpolant of `m ↦ s(2 + m)` on `[0, 2]`.
const CHEB_DEGREE: usize = 24;

/// `s(2 + m)` for `m ∈ [0, 2]` (GOA only ever evaluates `s` at `2 + (d mod 2)`) as a
/// Chebyshev interpolant of degree 24 on the Chebyshev points, evaluated by Clenshaw's
/// recurrence: no `exp` in the O(N²D) loop, branch-free and vectorisable. The Chebyshev
/// coefficients of `e^{−m/ℓ}` fall like `(1/ℓ)^k/k!`, so for moderate `ℓ` only rounding
/// is left: [`ForceTable::new`] checks the interpolant against the exact `s` on 513
/// points and returns `None` (exact evaluation with `exp`) if the error exceeds
/// `10⁻¹⁴ (f e^{−2/ℓ} + e^{−2})`, the size of the two terms `s` is the difference of.
/// Measured: 4.9·10⁻¹⁷ for the defaults (`f = ½, ℓ = 1.5`), 4·10⁻¹⁶ for `ℓ = ½`.
struct ForceTable {
    c: [f64; CHEB_DEGREE + 1],
}

impl ForceTable {
    fn new(goa: &Goa) -> Option<Self> {
        const K: usize = CHEB_DEGREE + 1;
        let nodes: Vec<f64> = (0..K)
            .map(|j| (std::f64::consts::PI * (j as f64 + 0.5) / K as f64).cos())
            .collect();
        let vals: Vec<f64> = nodes.iter().map(|&t| goa.s(3.0 + t)).collect();
        let mut c = [0.0; K];
        for (k, ck) in c.iter_mut().enumerate() {
            let sum: f64 = (0..K)
                .map(|j| {
                    vals[j] * (std::f64::consts::PI * k as f64 * (j as f64 + 0.5) / K as f64).cos()
                })
                .sum();
            *ck = 2.0 * sum / K as f64;
        }
        c[0] *= 0.5;
        let table = Self { c };
        // Relative to the size of the two exponentials that s(r) is the difference of.
        let scale = goa.f * (-2.0 / goa.l).exp() + (-2.0f64).exp();
        let err = (0..=512)
            .map(|i| {
                let m = i as f64 / 256.0;
                (table.eval(m) - goa.s(2.0 + m)).abs()
            })
            .fold(0.0, f64::max);
        (err.is_finite() && err <= 1e-14 * scale).then_some(table)
    }

    fn from_coefficients(c: &[f64]) -> Option<Self> {
        Some(Self {
            c: c.try_into().ok()?,
        })
    }

    /// `force[p] = s(2 + (r mod 2)) / (r + ε)` with `r = √dist2[p]`, for every `p`: the
    /// same operations as [`ForceTable::eval`] element by element, run over all elements
    /// one Clenshaw step at a time (`b1`, `b2`: scratch of the same length).
    /// `dist2` is overwritten with the distances `r`.
    fn eval_lockstep(
        &self,
        dist2: &mut [f64],
        force: &mut [f64],
        [b1, b2, t2]: [&mut Vec<f64>; 3],
    ) {
        let len = dist2.len();
        let (force, b1, b2) = (&mut force[..len], &mut b1[..len], &mut b2[..len]);
        // `force` holds t = (r mod 2) − 1 during the recurrence.
        for (t, dd) in force.iter_mut().zip(dist2.iter_mut()) {
            let r = dd.sqrt();
            *dd = r;
            *t = mod2(r) - 1.0;
        }
        let t2 = &mut t2[..len];
        for (t2, &t) in t2.iter_mut().zip(force.iter()) {
            *t2 = 2.0 * t;
        }
        // b0 = c_k + 2t·b1 − b2 from b1 = b2 = 0. The first two steps are written out
        // (the same operations with the zeros as constants: no arrays to clear);
        // afterwards b0 is written over b2 and the roles of b1 and b2 swap.
        let mut ks = self.c[1..].iter().rev();
        let (Some(&k1), Some(&k2)) = (ks.next(), ks.next()) else {
            unreachable!("CHEB_DEGREE >= 2")
        };
        for (b, &t2) in b1.iter_mut().zip(t2.iter()) {
            *b = k1 + t2 * 0.0 - 0.0;
        }
        for ((o, &b), &t2) in b2.iter_mut().zip(b1.iter()).zip(t2.iter()) {
            *o = k2 + t2 * b - 0.0;
        }
        let (mut cur, mut old) = (b2, b1);
        for &ck in ks {
            for ((o, &b), &t2) in old.iter_mut().zip(cur.iter()).zip(t2.iter()) {
                *o = ck + t2 * b - *o;
            }
            std::mem::swap(&mut cur, &mut old);
        }
        let c0 = self.c[0];
        for (((f, &b1), &b2), &r) in force
            .iter_mut()
            .zip(cur.iter())
            .zip(old.iter())
            .zip(&*dist2)
        {
            let t = *f;
            *f = (c0 + t * b1 - b2) / (r + f64::EPSILON);
        }
    }

    /// `s(2 + m)`, `m ∈ [0, 2]`.
    #[inline(always)]
    fn eval(&self, m: f64) -> f64 {
        let t = m - 1.0;
        let t2 = 2.0 * t;
        let (mut b1, mut b2) = (0.0, 0.0);
        for &ck in self.c[1..].iter().rev() {
            let b0 = ck + t2 * b1 - b2;
            b2 = b1;
            b1 = b0;
        }
        self.c[0] + t * b1 - b2
    }
}

/// `v mod 2` for `v ≥ 0` (or NaN), exactly as `v % 2.0` (`fmod`) but branch-free:
/// `v − 2⌊v/2⌋` with the floor by the `2⁵²` rounding trick (values ≥ 2⁵² are integers).
#[inline(always)]
fn mod2(v: f64) -> f64 {
    const TWO52: f64 = 4_503_599_627_370_496.0;
    let h = 0.5 * v;
    let r = if h < TWO52 { (h + TWO52) - TWO52 } else { h };
    let fl = if r > h { r - 1.0 } else { r };
    v - 2.0 * fl
}

impl Solver for Goa {
    type State = GoaState;

    fn name(&self) -> &'static str {
        "goa"
    }

    fn validate(&self) -> Result<()> {
        for (v, name) in [
            (self.c_max, "Goa.c_max"),
            (self.c_min, "Goa.c_min"),
            (self.f, "Goa.f"),
            (self.l, "Goa.l"),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::Parameter {
                    name,
                    value: v,
                    allowed: "a finite number > 0",
                });
            }
        }
        if self.c_min > self.c_max {
            return Err(Error::Parameter {
                name: "Goa.c_min",
                value: self.c_min,
                allowed: "c_min <= c_max",
            });
        }
        Ok(())
    }

    fn init(&self, pop: Population, _ctx: &mut Context<'_, '_>) -> GoaState {
        let (n, d) = (pop.n, pop.d);
        GoaState {
            best: Best::of(&pop),
            c: self.c_max,
            social: vec![0.0; n * d],
            cand: vec![0.0; n * d],
            cand_f: vec![0.0; n],
            xt: vec![0.0; n * d],
            dist: Vec::new(),
            force: Vec::new(),
            work_a: Vec::new(),
            work_b: Vec::new(),
            work_c: Vec::new(),
            cheb: ForceTable::new(self).map_or(Vec::new(), |t| t.c.to_vec()),
            pop,
        }
    }

    fn step(&self, s: &mut GoaState, ctx: &mut Context<'_, '_>) {
        let (n, d) = (s.pop.n, s.pop.d);
        let c = self.c_max - ctx.progress() * (self.c_max - self.c_min);
        s.c = c;
        let bounds = ctx.eval.bounds();
        let (lo, hi) = (bounds.lower(), bounds.upper());
        // Positions transposed (`xt[k·N + j]`) so that the pair loops below run over
        // contiguous agents; `social` is kept transposed too.
        for (j, row) in s.pop.x.chunks_exact(d).enumerate() {
            for (k, &v) in row.iter().enumerate() {
                s.xt[k * n + j] = v;
            }
        }
        s.social.fill(0.0);
        let block = match self.distance {
            GoaDistance::Blocks2 => 2,
            GoaDistance::Full => d,
        };
        let table = ForceTable::from_coefficients(&s.cheb);
        // Pairwise terms, each pair once: s(·) is symmetric and the unit vector antisymmetric.
        // Per block of coordinates, the distances and forces of all `N(N−1)/2` pairs
        // (`i < j`, by `i` then `j`) are computed first, side by side (the Chebyshev
        // recurrence of many pairs in lockstep instead of one long dependency chain per
        // pair), then the terms are accumulated in the same order as pair by pair.
        let pairs = n * n.saturating_sub(1) / 2;
        for v in [
            &mut s.dist,
            &mut s.force,
            &mut s.work_a,
            &mut s.work_b,
            &mut s.work_c,
        ] {
            v.resize(pairs, 0.0);
        }
        let mut k0 = 0;
        while k0 < d {
            let k1 = (k0 + block).min(d);
            let dist = &mut s.dist[..pairs];
            for k in k0..k1 {
                let col = &s.xt[k * n..(k + 1) * n];
                // The first coordinate starts the sums from 0 (no array to clear).
                let first = k == k0;
                let mut off = 0;
                for i in 0..n.saturating_sub(1) {
                    let m = n - i - 1;
                    let xi = col[i];
                    for (d2, &xj) in dist[off..off + m].iter_mut().zip(&col[i + 1..]) {
                        let diff = xj - xi;
                        let acc = if first { 0.0 } else { *d2 };
                        *d2 = acc + diff * diff;
                    }
                    off += m;
                }
            }
            let force = &mut s.force[..pairs];
            match &table {
                Some(t) => {
                    t.eval_lockstep(dist, force, [&mut s.work_a, &mut s.work_b, &mut s.work_c])
                }
                None => {
                    for (f, dd) in force.iter_mut().zip(dist.iter()) {
                        let r = dd.sqrt();
                        *f = self.s(2.0 + r % 2.0) / (r + f64::EPSILON);
                    }
                }
            }
            let force = &s.force[..pairs];
            for k in k0..k1 {
                let coef = c * 0.5 * (hi[k] - lo[k]);
                let col = &s.xt[k * n..(k + 1) * n];
                let soc = &mut s.social[k * n..(k + 1) * n];
                let mut off = 0;
                for i in 0..n.saturating_sub(1) {
                    let m = n - i - 1;
                    let (head, tail) = col.split_at(i + 1);
                    let xi = head[i];
                    let (sh, st) = soc.split_at_mut(i + 1);
                    let mut acc = 0.0;
                    for ((sj, &xj), &f) in st.iter_mut().zip(tail).zip(&force[off..off + m]) {
                        let term = coef * f * (xj - xi);
                        *sj -= term;
                        acc += term;
                    }
                    sh[i] += acc;
                    off += m;
                }
            }
            k0 = k1;
        }
        let rng = &mut *ctx.rng;
        for i in 0..n {
            for k in 0..d {
                let z = if self.gaussian { rng.normal() } else { 1.0 };
                s.cand[i * d + k] = c * z * s.social[k * n + i] + s.best.x[k];
            }
            bounds.clip(&mut s.cand[i * d..(i + 1) * d]);
        }
        ctx.eval.evaluate(&s.cand, &mut s.cand_f);
        if self.greedy {
            super::pso::update_pbest(&mut s.pop, &s.cand, &s.cand_f);
        } else {
            std::mem::swap(&mut s.pop.x, &mut s.cand);
            std::mem::swap(&mut s.pop.f, &mut s.cand_f);
        }
        s.best.update(&s.pop.x, &s.pop.f, d);
        if self.greedy {
            s.best.update(&s.cand, &s.cand_f, d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_table_matches_s() {
        for (goa, tol) in [
            (Goa::default(), 1e-16),
            (
                Goa {
                    f: 0.9,
                    l: 0.5,
                    ..Goa::default()
                },
                1e-15,
            ),
        ] {
            let t = ForceTable::new(&goa).expect("accurate for l >= 0.5");
            for i in 0..=10_000 {
                let m = 2.0 * i as f64 / 10_000.0;
                let (a, b) = (t.eval(m), goa.s(2.0 + m));
                assert!((a - b).abs() <= tol, "{m}: {a} vs {b}");
            }
        }
        // Whenever a table is built it is accurate (else GOA evaluates `s` exactly).
        for l in [0.01, 0.05, 0.1, 0.2, 0.3, 5.0, 50.0] {
            let goa = Goa {
                l,
                f: 2.0,
                ..Goa::default()
            };
            if let Some(t) = ForceTable::new(&goa) {
                let scale = goa.f * (-2.0 / l).exp() + (-2.0f64).exp();
                for i in 0..=2_000 {
                    let m = i as f64 / 1_000.0;
                    assert!(
                        (t.eval(m) - goa.s(2.0 + m)).abs() <= 1e-14 * scale,
                        "l = {l}"
                    );
                }
            }
        }
    }

    #[test]
    fn lockstep_equals_pairwise() {
        // The lockstep evaluation gives bit for bit the values of the per-pair one.
        let goa = Goa::default();
        let t = ForceTable::new(&goa).unwrap();
        let mut r = crate::rng::Rng::seed_from_u64(8);
        let mut d2: Vec<f64> = (0..301).map(|_| r.range(0.0, 40.0).powi(2)).collect();
        d2[0] = 0.0;
        let want: Vec<f64> = d2
            .iter()
            .map(|v| {
                let r = v.sqrt();
                t.eval(mod2(r)) / (r + f64::EPSILON)
            })
            .collect();
        let mut got = vec![0.0; d2.len()];
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        for w in [&mut a, &mut b, &mut c] {
            w.resize(d2.len(), 0.0);
        }
        t.eval_lockstep(&mut d2, &mut got, [&mut a, &mut b, &mut c]);
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.to_bits(), w.to_bits());
        }
    }

    #[test]
    fn mod2_is_fmod() {
        let mut r = crate::rng::Rng::seed_from_u64(4);
        for _ in 0..100_000 {
            let v = r.range(0.0, 50.0);
            assert_eq!(mod2(v).to_bits(), (v % 2.0).to_bits());
        }
        for v in [
            0.0,
            2.0,
            3.0,
            1e15 + 1.0,
            4_503_599_627_370_497.0,
            9.1e15 + 1.0,
            1e300,
        ] {
            assert_eq!(mod2(v).to_bits(), (v % 2.0).to_bits(), "{v}");
        }
        assert!(mod2(f64::NAN).is_nan() && mod2(f64::INFINITY).is_nan());
    }
}
