//! Grey wolf optimisers: canonical GWO and the HGWO-SA reconstruction.

use crate::algorithms::check_positive;
use crate::core::{Best, Context, Population, Solver, SolverState, max_bound, metropolis_bound};
use crate::error::{Error, Result};
use crate::problem::Bounds;
use crate::rng::Rng;
use serde::{Deserialize, Serialize};

/// Where GWO's leaders α, β, δ come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum LeaderMode {
    /// The authors' MATLAB code (and niapy): after each evaluation, in index order,
    /// `f < F_α ⇒ α`; else `F_α < f < F_β ⇒ β`; else `F_β < f < F_δ ⇒ δ`. A new α does not
    /// demote the old α, so β and δ may be older, more spread-out points (more diversity).
    #[default]
    Original,
    /// The three best distinct points evaluated during the whole run (a new α pushes the
    /// old α to β and the old β to δ).
    Archive,
    /// The three best wolves of the current population (mealpy's `OriginalGWO`).
    CurrentTop3,
}

/// The best three distinct points seen so far, ordered α, β, δ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Leaders {
    /// Positions, `3 × D` row-major (α, β, δ).
    pub x: Vec<f64>,
    /// Costs (α ≤ β ≤ δ; `+∞` while unfilled).
    pub f: [f64; 3],
    d: usize,
}

impl Leaders {
    /// An empty archive for dimension `d`.
    pub fn empty(d: usize) -> Self {
        Self {
            x: vec![0.0; 3 * d],
            f: [f64::INFINITY; 3],
            d,
        }
    }

    /// Leader `k` (0 = α).
    #[inline]
    pub fn row(&self, k: usize) -> &[f64] {
        // An unfilled slot (fewer than three distinct points so far) falls back to α.
        let k = if self.f[k].is_finite() || k == 0 {
            k
        } else {
            0
        };
        &self.x[k * self.d..(k + 1) * self.d]
    }

    /// Offers a point to the archive.
    pub fn insert(&mut self, x: &[f64], f: f64) {
        let d = self.d;
        let Some(k) = (0..3).find(|&k| f < self.f[k]) else {
            return;
        };
        for j in 0..k {
            if self.x[j * d..(j + 1) * d] == *x {
                return; // already a better-or-equal leader
            }
        }
        for j in (k + 1..3).rev() {
            self.f[j] = self.f[j - 1];
            self.x.copy_within((j - 1) * d..j * d, j * d);
        }
        self.f[k] = f;
        self.x[k * d..(k + 1) * d].copy_from_slice(x);
    }

    /// The update rule of the authors' code (see [`LeaderMode::Original`]).
    pub fn insert_original(&mut self, x: &[f64], f: f64) {
        let d = self.d;
        let k = if f < self.f[0] {
            0
        } else if f > self.f[0] && f < self.f[1] {
            1
        } else if f > self.f[0] && f > self.f[1] && f < self.f[2] {
            2
        } else {
            return;
        };
        self.f[k] = f;
        self.x[k * d..(k + 1) * d].copy_from_slice(x);
    }

    /// Offers the rows of `(x, f)` in index order according to `mode`
    /// ([`LeaderMode::CurrentTop3`] is handled by [`Leaders::set_from_top3`]).
    pub fn offer(&mut self, x: &[f64], f: &[f64], mode: LeaderMode) {
        let d = self.d;
        for (i, &fi) in f.iter().enumerate() {
            let row = &x[i * d..(i + 1) * d];
            match mode {
                LeaderMode::Original => self.insert_original(row, fi),
                LeaderMode::Archive => self.insert(row, fi),
                LeaderMode::CurrentTop3 => {}
            }
        }
    }

    /// Sets α, β, δ to the three best rows of `pop` (`order` is scratch space).
    pub fn set_from_top3(&mut self, pop: &Population, order: &mut Vec<usize>) {
        crate::core::sort_indices(&pop.f, order);
        self.f = [f64::INFINITY; 3];
        for (k, &i) in order.iter().take(3).enumerate() {
            self.f[k] = pop.f[i];
            self.x[k * self.d..(k + 1) * self.d].copy_from_slice(pop.row(i));
        }
        if pop.n < 3 {
            for k in pop.n..3 {
                self.x.copy_within(0..self.d, k * self.d);
            }
        }
    }
}

crate::simd::avx2_dispatch! {
    /// The GWO position update (Mirjalili et al. (2014), eqs. (3.1)–(3.7)) of every wolf of `pop`
    /// into `out`: `Y = (Σ_{L∈{α,β,δ}} X_L − A_L ⊙ |C_L ⊙ X_L − X|) / 3`, with
    /// `A_L = a(2r−1)`, `C_L = 2r` (independent per leader and dimension). No bound repair.
    ///
    /// The `6 N D` uniforms are drawn in one [`Rng::fill_uniform`] call into `rand` (wolf `i`
    /// uses the block `rand[6Di .. 6D(i+1)]`: `r_A` then `r_C` for α, β, δ in turn), so the
    /// update loop itself is branch-free and vectorisable.
    ///
    /// Runs compiled for AVX2 when the CPU has it ([`crate::simd`]; the same values bit for
    /// bit).
    pub(crate) fn gwo_move(
        pop: &Population,
        leaders: &Leaders,
        a: f64,
        rng: &mut Rng,
        rand: &mut Vec<f64>,
        out: &mut [f64],
        clip: Option<&Bounds>,
    ) => gwo_move_avx2, gwo_move_portable;
}

/// [`gwo_move`] for any CPU.
#[inline(always)]
fn gwo_move_portable(
    pop: &Population,
    leaders: &Leaders,
    a: f64,
    rng: &mut Rng,
    rand: &mut Vec<f64>,
    out: &mut [f64],
    clip: Option<&Bounds>,
) {
    let d = pop.d;
    let m = 6 * pop.n * d;
    rand.resize(m + 3 * d, 0.0);
    let (rand, two_x) = rand.split_at_mut(m);
    rng.fill_uniform(rand);
    let (xa, xb, xd) = (leaders.row(0), leaders.row(1), leaders.row(2));
    // `C·X_L = (2r)·X_L` is computed as `r·(2X_L)`: the same exact product (doubling is
    // exact), so the same rounded value, with `2X_L` formed once per iteration.
    let (x2a, rest) = two_x.split_at_mut(d);
    let (x2b, x2d) = rest.split_at_mut(d);
    for k in 0..d {
        x2a[k] = 2.0 * xa[k];
        x2b[k] = 2.0 * xb[k];
        x2d[k] = 2.0 * xd[k];
    }
    let (x2a, x2b, x2d) = (&*x2a, &*x2b, &*x2d);
    let two_a = 2.0 * a;
    let third = 1.0 / 3.0;
    for ((xi, yi), r) in pop
        .x
        .chunks_exact(d)
        .zip(out.chunks_exact_mut(d))
        .zip(rand.chunks_exact(6 * d))
    {
        let (ra_a, r) = r.split_at(d);
        let (rc_a, r) = r.split_at(d);
        let (ra_b, r) = r.split_at(d);
        let (rc_b, r) = r.split_at(d);
        let (ra_d, rc_d) = r.split_at(d);
        for k in 0..d {
            let x = xi[k];
            // A = a(2r − 1) = 2a·r − a, C = 2r.
            let ya = xa[k] - (two_a * ra_a[k] - a) * (rc_a[k] * x2a[k] - x).abs();
            let yb = xb[k] - (two_a * ra_b[k] - a) * (rc_b[k] * x2b[k] - x).abs();
            let yd = xd[k] - (two_a * ra_d[k] - a) * (rc_d[k] * x2d[k] - x).abs();
            yi[k] = (ya + yb + yd) * third;
        }
        if let Some(b) = clip {
            b.clip(yi);
        }
    }
}

/// Canonical Grey Wolf Optimizer (Mirjalili, Mirjalili & Lewis 2014, Adv. Eng. Softw.
/// 69:46–61).
///
/// `a = 2(1 − t/T)` for `t = 1..T` (reaches 0 at the last iteration); candidates are
/// clipped to the box; by default every wolf moves to its candidate (`greedy = false`) and
/// the leaders follow the authors' code ([`LeaderMode::Original`]). `greedy = true` with
/// [`LeaderMode::CurrentTop3`] reproduces mealpy's `OriginalGWO`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Gwo {
    /// Keep a wolf's old position unless its candidate is strictly better (mealpy). Default
    /// `false` (the paper: always move).
    pub greedy: bool,
    /// Leader source. Default [`LeaderMode::Original`].
    pub leaders: LeaderMode,
    /// Start value of `a` (paper: 2).
    pub a_start: f64,
}

impl Default for Gwo {
    fn default() -> Self {
        Self {
            greedy: false,
            leaders: LeaderMode::Original,
            a_start: 2.0,
        }
    }
}

impl Gwo {
    /// mealpy 3.0.3's `OriginalGWO`: greedy replacement, leaders = current best three.
    pub fn mealpy() -> Self {
        Self {
            greedy: true,
            leaders: LeaderMode::CurrentTop3,
            ..Self::default()
        }
    }
}

/// State of [`Gwo`] and [`HgwoSa`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GwoState {
    /// Current wolves.
    pub pop: Population,
    /// α, β, δ.
    pub leaders: Leaders,
    /// Best so far.
    pub best: Best,
    /// Value of `a` used in the last iteration.
    pub a: f64,
    /// Current SA temperature (HGWO-SA only; 0 for GWO).
    pub temperature: f64,
    cand: Vec<f64>,
    /// The candidates' costs (scratch of one step, not checkpointed: with bound-aware
    /// evaluation a rejected candidate's slot holds a lower bound).
    #[serde(skip)]
    cand_f: Vec<f64>,
    accept_u: Vec<f64>,
    order: Vec<usize>,
    rand: Vec<f64>,
    /// Per-candidate evaluation bounds (scratch of one step).
    #[serde(skip)]
    bound: Vec<f64>,
}

impl SolverState for GwoState {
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

fn gwo_init(pop: Population, mode: LeaderMode) -> GwoState {
    let (n, d) = (pop.n, pop.d);
    let mut leaders = Leaders::empty(d);
    let mut order = Vec::with_capacity(n);
    match mode {
        // The initial leaders are the three best initial wolves in every mode (the MATLAB
        // code's scan from +∞ would leave β, δ at whichever agents came first).
        LeaderMode::CurrentTop3 | LeaderMode::Original => leaders.set_from_top3(&pop, &mut order),
        LeaderMode::Archive => leaders.offer(&pop.x, &pop.f, mode),
    }
    GwoState {
        best: Best::of(&pop),
        leaders,
        a: 2.0,
        temperature: 0.0,
        cand: vec![0.0; n * d],
        cand_f: vec![0.0; n],
        accept_u: vec![0.0; n],
        order,
        rand: Vec::with_capacity(6 * n * d + 3 * d),
        bound: vec![f64::INFINITY; n],
        pop,
    }
}

impl Solver for Gwo {
    type State = GwoState;

    fn name(&self) -> &'static str {
        "gwo"
    }

    fn min_population(&self) -> usize {
        3
    }

    fn validate(&self) -> Result<()> {
        check_positive(self.a_start, "Gwo.a_start")
    }

    fn init(&self, initial: Population, _ctx: &mut Context<'_, '_>) -> GwoState {
        gwo_init(initial, self.leaders)
    }

    fn step(&self, s: &mut GwoState, ctx: &mut Context<'_, '_>) {
        propose(s, self.a_start, ctx);
        // Bounds: a candidate whose cost is at least F_δ changes no leader and not the
        // best (docs/metaheuristics.md, "Bound-aware evaluation"); with greedy replacement
        // one at least as bad as its wolf is discarded. Without greedy replacement every
        // candidate's cost enters the population, so it is bounded only when the
        // population's costs are not needed; the current-top-3 leaders of a non-greedy
        // pack need every cost.
        let n = s.pop.n;
        let f_delta = s.leaders.f[2];
        let population_needed = ctx.eval.population_costs_needed();
        for i in 0..n {
            s.bound[i] = if self.greedy {
                max_bound(s.pop.f[i], f_delta)
            } else if population_needed || self.leaders == LeaderMode::CurrentTop3 {
                f64::INFINITY
            } else {
                f_delta
            };
        }
        ctx.eval.evaluate_bounded(&s.cand, &s.bound, &mut s.cand_f);
        offer_candidates(s, self.leaders);
        replace(s, self.greedy);
        if self.leaders == LeaderMode::CurrentTop3 {
            s.leaders.set_from_top3(&s.pop, &mut s.order);
        }
    }
}

/// The GWO proposal shared by GWO and HGWO-SA: `a = a₀(1 − t/T)`, then every wolf's move
/// toward the three leaders into `s.cand` (clipped to the box).
fn propose(s: &mut GwoState, a_start: f64, ctx: &mut Context<'_, '_>) {
    // The scratch buffers are not checkpointed: restore their size after a resume.
    s.cand_f.resize(s.pop.n, 0.0);
    s.bound.resize(s.pop.n, f64::INFINITY);
    s.a = a_start * (1.0 - ctx.progress());
    gwo_move(
        &s.pop,
        &s.leaders,
        s.a,
        ctx.rng,
        &mut s.rand,
        &mut s.cand,
        Some(ctx.eval.bounds()),
    );
}

fn replace(s: &mut GwoState, greedy: bool) {
    let d = s.pop.d;
    if greedy {
        for i in 0..s.pop.n {
            if s.cand_f[i] < s.pop.f[i] {
                s.pop.f[i] = s.cand_f[i];
                s.pop.x[i * d..(i + 1) * d].copy_from_slice(&s.cand[i * d..(i + 1) * d]);
            }
        }
    } else {
        std::mem::swap(&mut s.pop.x, &mut s.cand);
        std::mem::swap(&mut s.pop.f, &mut s.cand_f);
    }
}

/// Offers the evaluated candidates to the leader archive and to the best-so-far.
fn offer_candidates(s: &mut GwoState, mode: LeaderMode) {
    s.leaders.offer(&s.cand, &s.cand_f, mode);
    let d = s.pop.d;
    s.best.update(&s.cand, &s.cand_f, d);
}

/// **Reconstruction** of the seed paper's IGWO, the hybrid grey wolf optimiser with
/// simulated annealing HGWO-SA of Hasan & Abbas 2020 (TELKOMNIKA 18(6):3173–3183, the
/// paper's ref. [10]). The exact coupling of that paper is not available; this is the
/// documented assumption of `docs/metaheuristics.md` §2.2:
///
/// * candidates are built exactly as in canonical GWO (`a = 2(1 − t/T)`, clip);
/// * a candidate replaces its wolf by a Metropolis test: always if `Δ = f(Y) − f(X) ≤ 0`,
///   else with probability `exp(−Δ/τ_t)`;
/// * `τ_t = τ_0 · ρ^(t−1)`, `τ_0 = std(F⁰)` of the initial costs (1 if that is 0 or not
///   finite) unless [`HgwoSa::t0`] is set; `ρ = 0.95` (geometric cooling);
/// * leaders are kept over the whole run as in [`Gwo`] (α is always the best so far), so
///   an accepted worse move never loses the best.
///
/// No extra evaluations: the budget equals GWO's. As `τ → 0` it becomes greedy GWO.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HgwoSa {
    /// Initial temperature; `None` = sample std of the initial costs.
    pub t0: Option<f64>,
    /// Geometric cooling factor `ρ ∈ (0, 1]`. Default 0.95.
    pub cooling: f64,
    /// Start value of `a` (2).
    pub a_start: f64,
    /// Leader source (as [`Gwo::leaders`]; [`LeaderMode::CurrentTop3`] is treated as
    /// [`LeaderMode::Archive`] so that an accepted worse move cannot lose the best).
    pub leaders: LeaderMode,
}

impl Default for HgwoSa {
    fn default() -> Self {
        Self {
            t0: None,
            cooling: 0.95,
            a_start: 2.0,
            leaders: LeaderMode::Original,
        }
    }
}

impl HgwoSa {
    fn leader_mode(&self) -> LeaderMode {
        match self.leaders {
            LeaderMode::CurrentTop3 => LeaderMode::Archive,
            m => m,
        }
    }
}

impl Solver for HgwoSa {
    type State = GwoState;

    fn name(&self) -> &'static str {
        "igwo"
    }

    fn min_population(&self) -> usize {
        3
    }

    fn validate(&self) -> Result<()> {
        check_positive(self.a_start, "HgwoSa.a_start")?;
        if !(self.cooling > 0.0 && self.cooling <= 1.0) {
            return Err(Error::Parameter {
                name: "HgwoSa.cooling",
                value: self.cooling,
                allowed: "0 < cooling <= 1",
            });
        }
        if let Some(t0) = self.t0 {
            check_positive(t0, "HgwoSa.t0")?;
        }
        Ok(())
    }

    fn init(&self, initial: Population, _ctx: &mut Context<'_, '_>) -> GwoState {
        let t0 = self.t0.unwrap_or_else(|| {
            let finite: Vec<f64> = initial
                .f
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            let n = finite.len() as f64;
            if finite.len() < 2 {
                return 1.0;
            }
            let m = finite.iter().sum::<f64>() / n;
            let sd = (finite.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1.0)).sqrt();
            if sd.is_finite() && sd > 0.0 { sd } else { 1.0 }
        });
        let mut s = gwo_init(initial, self.leader_mode());
        s.temperature = t0;
        s
    }

    fn step(&self, s: &mut GwoState, ctx: &mut Context<'_, '_>) {
        propose(s, self.a_start, ctx);
        ctx.rng.fill_uniform(&mut s.accept_u);
        if ctx.iteration > 1 {
            s.temperature *= self.cooling;
        }
        // Bounds: a candidate matters only if it is accepted or becomes a leader (or the
        // best, which is α). Its wolf's cost is exact (only accepted, hence exact, costs
        // enter the population), the uniform and the temperature are known: the Metropolis
        // test rejects every cost past `metropolis_bound`, and a cost at least F_δ changes
        // no leader (docs/metaheuristics.md, "Bound-aware evaluation").
        let f_delta = s.leaders.f[2];
        for i in 0..s.pop.n {
            s.bound[i] = max_bound(
                f_delta,
                metropolis_bound(s.pop.f[i], s.accept_u[i], s.temperature),
            );
        }
        ctx.eval.evaluate_bounded(&s.cand, &s.bound, &mut s.cand_f);
        offer_candidates(s, self.leader_mode());
        let d = s.pop.d;
        for i in 0..s.pop.n {
            let delta = s.cand_f[i] - s.pop.f[i];
            let accept = delta <= 0.0 || s.accept_u[i] < (-delta / s.temperature).exp();
            if accept {
                s.pop.f[i] = s.cand_f[i];
                s.pop.x[i * d..(i + 1) * d].copy_from_slice(&s.cand[i * d..(i + 1) * d]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The AVX2 build of the GWO move and the portable one give the same candidates and
    /// leave the generator in the same state, with and without clipping, for dimensions
    /// with and without a partial vector at the end.
    #[test]
    fn avx2_move_equals_portable() {
        if !crate::simd::avx2_available() {
            eprintln!(
                "note: avx2_move_equals_portable skipped: the AVX2 path is not active here \
                 (no AVX2, or AUVLAB_PORTABLE=1)"
            );
            return;
        }
        let mut r = Rng::seed_from_u64(17);
        for (n, d) in [(5, 1), (7, 3), (12, 8), (25, 30)] {
            let mut pop = Population::zeros(n, d);
            for v in pop.x.iter_mut() {
                *v = r.range(-9.0, 9.0);
            }
            for v in pop.f.iter_mut() {
                *v = r.range(0.0, 5.0);
            }
            let mut leaders = Leaders::empty(d);
            leaders.set_from_top3(&pop, &mut Vec::new());
            let b = Bounds::uniform(d, -5.0, 5.0).unwrap();
            for clip in [None, Some(&b)] {
                let (mut rng_a, mut rng_p) = (r.clone(), r.clone());
                let (mut rand_a, mut rand_p) = (Vec::new(), Vec::new());
                let (mut out_a, mut out_p) = (vec![0.0; n * d], vec![0.0; n * d]);
                gwo_move(
                    &pop,
                    &leaders,
                    1.3,
                    &mut rng_a,
                    &mut rand_a,
                    &mut out_a,
                    clip,
                );
                gwo_move_portable(
                    &pop,
                    &leaders,
                    1.3,
                    &mut rng_p,
                    &mut rand_p,
                    &mut out_p,
                    clip,
                );
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(&out_a),
                    bits(&out_p),
                    "n {n} d {d} clip {}",
                    clip.is_some()
                );
                assert_eq!(rng_a, rng_p);
                assert!(out_a.iter().any(|v| *v != 0.0));
            }
            let _ = r.next_u64();
        }
    }
}
