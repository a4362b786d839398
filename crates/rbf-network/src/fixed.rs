//! A two-input grid network of fixed size, for the controller's inner loop.
//!
//! [`Grid2Network<N>`] is the special case the ANS controller runs six times per control
//! step: an N × N tensor grid on two inputs. The node count is a compile-time constant, so
//! activations and weights live in stack arrays, the loops unroll, and nothing is checked
//! twice. It computes what [`RbfNetwork`](crate::RbfNetwork) on the same
//! [`GaussianGrid`](crate::GaussianGrid) computes, to rounding (tested to 1e-12), but
//! evaluates each of the 2N per-input factors g_k(x) = exp(−(x − c_k)²/(2b²)) directly with
//! the branch-free `auvlab_fastmath::exp_nonpositive` (relative error ≤ 2.3e-16 per factor,
//! that crate's accuracy table) instead of the general grid's two-`exp` recurrence: the 2N
//! arguments sit in one array, so the loop runs in SSE2 pairs with no call and no branch on
//! the nearest centre.

use crate::{AdaptationLaw, Error, GridAxis};
use auvlab_fastmath::exp_nonpositive;
use auvlab_simd::{Mask as _, Real};

/// An N × N Gaussian grid network on two inputs: ŷ = Ŵᵀh(x), h_{ab} = g_a(x₀)·g_b(x₁).
///
/// Generic over the lane type `T` (`f64` by default): `Grid2Network<N, auvlab_simd::F64x4>`
/// is four networks on one grid, with four weight sets, evaluated and adapted together;
/// each lane computes exactly what `Grid2Network<N>` computes on that lane's inputs
/// ([`Grid2Network::from_lanes`], [`Grid2Network::lane`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2Network<const N: usize, T: Real = f64> {
    axes: [GridAxis; 2],
    /// Centres c_{d,k} per input d (structure of arrays).
    centres: [[f64; N]; 2],
    /// 1/(2b_d²) per input d.
    inv_two_b2: [f64; 2],
    weights: [[T; N]; N],
    /// Factors of the last activations, h_ab = g[0][a]·g[1][b].
    g: [[T; N]; 2],
}

impl<const N: usize> Grid2Network<N> {
    /// A network on two axes of `N` centres each; weights 0.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] (`axes[d].n`) when an axis does not have `N` centres.
    pub fn new(axis0: GridAxis, axis1: GridAxis) -> Result<Self, Error> {
        for (d, a) in [&axis0, &axis1].into_iter().enumerate() {
            if a.len() != N {
                return Err(Error::range_at(
                    "axes.n",
                    d,
                    a.len() as f64,
                    "equal to the network's N",
                ));
            }
        }
        let centres = [
            std::array::from_fn(|k| axis0.centre(k)),
            std::array::from_fn(|k| axis1.centre(k)),
        ];
        let inv_two_b2 = [axis0.width(), axis1.width()].map(|w| 0.5 * (1.0 / (w * w)));
        Ok(Self {
            axes: [axis0, axis1],
            centres,
            inv_two_b2,
            weights: [[0.0; N]; N],
            g: [[0.0; N]; 2],
        })
    }

    /// Both inputs on `[lo, hi]` with `N` centres and width `width`.
    ///
    /// # Errors
    /// As [`GridAxis::new`].
    pub fn uniform(lo: f64, hi: f64, width: f64) -> Result<Self, Error> {
        Self::new(
            GridAxis::new(lo, hi, N, width)?,
            GridAxis::new(lo, hi, N, width)?,
        )
    }

    /// One explicit-Euler step of Ŵ̇ = −γ(s·h + σŴ) with the activations of the last
    /// [`evaluate`](Self::evaluate), then projection onto ‖Ŵ‖ ≤ W_max (the same law and sign
    /// convention as [`RbfNetwork::adapt`](crate::RbfNetwork::adapt)). A non-finite `s` or
    /// `dt` does nothing. It is [`adapt_lanes`](Self::adapt_lanes) at `T = f64`.
    #[inline]
    pub fn adapt(&mut self, s: f64, dt: f64, law: &AdaptationLaw) {
        self.adapt_lanes(s, dt, law.gamma(), law.sigma(), law.w_max());
    }

    /// The activations h_ab = g₀,a g₁,b of the last evaluation, row-major (computed from
    /// the stored factors; allocates, not for inner loops).
    pub fn last_activations(&self) -> Vec<f64> {
        let [g0, g1] = &self.g;
        g0.iter()
            .flat_map(|&ga| g1.iter().map(move |&gb| ga * gb))
            .collect()
    }

    /// ‖Ŵ‖.
    pub fn weight_norm(&self) -> f64 {
        self.weights().iter().map(|w| w * w).sum::<f64>().sqrt()
    }
}

impl<const N: usize, T: Real> Grid2Network<N, T> {
    /// `T::LANES` networks in the lanes of one: lane i holds the weights and the last
    /// activations of `nets[i]`.
    ///
    /// # Errors
    /// [`Error::Length`] (`nets`) unless there are `T::LANES` networks;
    /// [`Error::OutOfRange`] (`nets[i].axes`, the value is the width of its first axis)
    /// when a network's axes differ from those of `nets[0]` (the lanes share one grid).
    pub fn from_lanes(nets: &[&Grid2Network<N>]) -> Result<Self, Error> {
        if nets.len() != T::LANES {
            return Err(Error::Length {
                field: "nets",
                expected: T::LANES,
                actual: nets.len(),
            });
        }
        let first = nets[0];
        if let Some((i, n)) = nets.iter().enumerate().find(|(_, n)| n.axes != first.axes) {
            return Err(Error::range_at(
                "nets.axes",
                i,
                n.axes[0].width(),
                "the axes of nets[0] (the lanes share one grid)",
            ));
        }
        let pack = |f: &dyn Fn(&Grid2Network<N>) -> f64| T::from_fn(|i| f(nets[i]));
        Ok(Self {
            axes: first.axes.clone(),
            centres: first.centres,
            inv_two_b2: first.inv_two_b2,
            weights: std::array::from_fn(|a| std::array::from_fn(|b| pack(&|n| n.weights[a][b]))),
            g: std::array::from_fn(|d| std::array::from_fn(|k| pack(&|n| n.g[d][k]))),
        })
    }

    /// Lane `i` as a network of its own (its weights and last activations).
    pub fn lane(&self, i: usize) -> Grid2Network<N> {
        Grid2Network {
            axes: self.axes.clone(),
            centres: self.centres,
            inv_two_b2: self.inv_two_b2,
            weights: self.weights.map(|row| row.map(|w| w.lane(i))),
            g: self.g.map(|row| row.map(|v| v.lane(i))),
        }
    }

    /// ŷ(x), storing the factors of h(x) for the next [`adapt`](Grid2Network::adapt). A
    /// non-finite input gives ŷ = 0 and h = 0, so the following adaptation does nothing
    /// (no NaN reaches the weights). With lanes, per lane: a lane whose input is not
    /// finite gets ŷ = 0 and h = 0, the others their values.
    ///
    /// ŷ = Σ_b g₁,b (Σ_a g₀,a Ŵ_ab): the N column sums run in SSE2 pairs; h_ab = g₀,a g₁,b is
    /// never stored.
    ///
    /// Inlining: with one lane the body is one out-of-line function (inlined into a control
    /// step that evaluates six networks, it makes the step slower); with several lanes it is
    /// inlined, so that a caller compiled with AVX2 compiles it with AVX2. Same code, same
    /// results.
    #[inline(always)]
    pub fn evaluate(&mut self, x0: T, x1: T) -> T {
        if T::LANES == 1 {
            self.evaluate_outlined(x0, x1)
        } else {
            self.evaluate_inlined(x0, x1)
        }
    }

    /// [`evaluate`](Grid2Network::evaluate), not inlined.
    #[inline(never)]
    fn evaluate_outlined(&mut self, x0: T, x1: T) -> T {
        self.evaluate_inlined(x0, x1)
    }

    /// The body of [`evaluate`](Grid2Network::evaluate).
    #[inline(always)]
    fn evaluate_inlined(&mut self, x0: T, x1: T) -> T {
        let finite = x0.is_finite() & x1.is_finite();
        if !finite.any() {
            self.g = [[T::zero(); N]; 2];
            return T::zero();
        }
        // The 2N arguments −(x_d − c_{d,k})²/(2b_d²) in one array, then 2N exponentials.
        let mut g = [self.factor_arguments(0, x0), self.factor_arguments(1, x1)];
        factors_from_arguments(g.as_flattened_mut());
        self.evaluate_factors(g, finite)
    }

    /// The N arguments −(x − c_{d,k})²/(2b_d²) of input `d`'s factors at `x` (every lane;
    /// a non-finite `x` gives non-finite arguments, which the caller masks).
    /// [`factors_from_arguments`] turns them into the factors g_{d,k} that
    /// [`evaluate_factors`](Self::evaluate_factors) takes.
    ///
    /// # Panics
    /// When `d > 1`.
    #[inline(always)]
    pub fn factor_arguments(&self, d: usize, x: T) -> [T; N] {
        let a = self.inv_two_b2[d];
        let mut args = [T::zero(); N];
        for (arg, &c) in args.iter_mut().zip(&self.centres[d]) {
            let dx = x - T::splat(c);
            *arg = -(dx * dx) * a;
        }
        args
    }

    /// Whether input `d` of this network and input `e` of `other` have the same factors
    /// at the same input, bit for bit (the same centres and widths): then one set of
    /// [`factor_arguments`](Self::factor_arguments) serves both.
    pub fn same_factors<U: Real>(&self, d: usize, other: &Grid2Network<N, U>, e: usize) -> bool {
        let bits = |c: &[f64; N]| c.map(f64::to_bits);
        bits(&self.centres[d]) == bits(&other.centres[e])
            && self.inv_two_b2[d].to_bits() == other.inv_two_b2[e].to_bits()
    }

    /// ŷ from the factors `g` of both inputs, which
    /// [`factor_arguments`](Self::factor_arguments) and [`factors_from_arguments`] computed
    /// (possibly shared with other networks, see [`same_factors`](Self::same_factors)), in
    /// the lanes `finite` (where both inputs are finite); the other lanes get ŷ = 0 and
    /// h = 0. Stores the factors for the next adaptation. `evaluate(x0, x1)` is this with
    /// the factors of `x0` and `x1`: same results, bit for bit.
    #[inline(always)]
    pub fn evaluate_factors(&mut self, g: [[T; N]; 2], finite: T::Mask) -> T {
        if !finite.any() {
            self.g = [[T::zero(); N]; 2];
            return T::zero();
        }
        // Lanes with a non-finite input get h = 0 (exactly the one-lane early return).
        let g = g.map(|row| row.map(|gk| T::select(finite, gk, T::zero())));
        self.g = g;
        let mut col = [T::zero(); N];
        for (w_row, &ga) in self.weights.iter().zip(&g[0]) {
            for (c, &w) in col.iter_mut().zip(w_row) {
                *c += ga * w;
            }
        }
        let mut y = T::zero();
        for (c, &gb) in col.iter().zip(&g[1]) {
            y += *c * gb;
        }
        T::select(finite, y, T::zero())
    }

    /// [`adapt`](Grid2Network::adapt) of every lane with that lane's learning rate `gamma`
    /// and the leakage `sigma` and projection radius `w_max` all lanes share (the law of
    /// [`AdaptationLaw`], whose checks the caller has made). A lane whose `s` is not finite
    /// keeps its weights; a non-finite `dt` does nothing. The projection scales only the
    /// lanes whose ‖Ŵ‖ exceeds `w_max`.
    #[inline(always)]
    pub fn adapt_lanes(&mut self, s: T, dt: f64, gamma: T, sigma: f64, w_max: f64) {
        let live = s.is_finite();
        if !(dt.is_finite() && live.any()) {
            return;
        }
        // Lanes whose s is not finite keep their weights (and never project: `project`
        // below is masked by `live`).
        let all = live.all();
        let keep = T::one() - T::splat(dt) * gamma * sigma;
        let push = T::splat(dt) * gamma * s;
        // ‖Ŵ‖² in N partial sums (one per column), so the loop runs in SSE2 pairs. The loop
        // is compiled twice, so that the common case (every lane adapts) has no select in it
        // and vectorises over the lanes.
        let norm2 = if all {
            self.update_weights(keep, push, |_, new| new)
        } else {
            self.update_weights(keep, push, |old, new| T::select(live, new, old))
        };
        // The column sums in order from 0 (as `Iterator::sum`; the partial sums are ≥ +0).
        let mut total = T::zero();
        for n2 in norm2 {
            total += n2;
        }
        let project = total.gt(T::splat(w_max * w_max)) & live;
        if project.any() {
            let scale = T::splat(w_max) / total.sqrt();
            for row in &mut self.weights {
                for w in row {
                    *w = T::select(project, *w * scale, *w);
                }
            }
        }
    }

    /// Ŵ_ab ← `pick`(Ŵ_ab, Ŵ_ab·keep − push·g₀,a·g₁,b), and the column sums of the new Ŵ².
    #[inline(always)]
    fn update_weights(&mut self, keep: T, push: T, pick: impl Fn(T, T) -> T) -> [T; N] {
        let mut norm2 = [T::zero(); N];
        for (w_row, &ga) in self.weights.iter_mut().zip(&self.g[0]) {
            let pa = push * ga;
            for ((w, &gb), n2) in w_row.iter_mut().zip(&self.g[1]).zip(norm2.iter_mut()) {
                *w = pick(*w, *w * keep - pa * gb);
                *n2 += *w * *w;
            }
        }
        norm2
    }

    /// The two input axes.
    pub fn axes(&self) -> &[GridAxis; 2] {
        &self.axes
    }

    /// The weights, row-major (first input slowest), as [`RbfNetwork`](crate::RbfNetwork) orders them.
    pub fn weights(&self) -> &[T] {
        self.weights.as_flattened()
    }

    /// The per-input factors g_{d,k} = exp(−(x_d − c_{d,k})²/(2b_d²)) of the last evaluation.
    pub fn last_factors(&self) -> &[[T; N]; 2] {
        &self.g
    }

    /// Weights and activations back to 0.
    pub fn reset(&mut self) {
        self.weights = [[T::zero(); N]; N];
        self.g = [[T::zero(); N]; 2];
    }
}

/// The factors g = exp(a) of the arguments `a` that
/// [`Grid2Network::factor_arguments`] computed, in place: one branch-free
/// `auvlab_fastmath::exp_nonpositive` per entry, in one loop (so a caller that gathers the
/// arguments of several inputs gives the loop independent work to overlap).
#[inline(always)]
pub fn factors_from_arguments<T: Real>(args: &mut [T]) {
    for a in args {
        *a = exp_nonpositive(*a);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{GaussianGrid, RbfNetwork};

    /// Same grid, same inputs, same adaptation: the fixed network and the general one agree.
    #[test]
    fn equals_the_general_network() {
        let law = AdaptationLaw::new(50.0, 1e-2, 3.0).unwrap();
        let mut fixed = Grid2Network::<5>::uniform(-1.0, 1.0, 0.5).unwrap();
        let mut general =
            RbfNetwork::new(GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5).unwrap()).unwrap();
        for k in 0..400 {
            let t = k as f64 * 0.01;
            let (x0, x1) = ((1.3 * t).sin() * 1.4, (0.7 * t).cos() * 0.9);
            let a = fixed.evaluate(x0, x1);
            let b = general.evaluate(&[x0, x1]).unwrap();
            assert!(
                (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                "step {k}: {a} vs {b}"
            );
            for (p, q) in fixed
                .last_activations()
                .iter()
                .zip(general.last_activations())
            {
                assert!((p - q).abs() <= 1e-13, "step {k}: h {p} vs {q}");
            }
            let s = (2.0 * t).sin() - a;
            fixed.adapt(s, 0.01, &law);
            general.adapt(s, 0.01, &law).unwrap();
        }
        for (a, b) in fixed.weights().iter().zip(general.weights()) {
            assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0));
        }
        assert!(fixed.weight_norm() <= 3.0 * (1.0 + 1e-12));
    }

    /// Four networks in the lanes of one: every output, factor and weight bit for bit the
    /// scalar network's, with a lane of non-finite inputs, a lane of non-finite s, and γ
    /// far apart so that the projection binds in some lanes only.
    #[test]
    fn lanes_are_the_scalar_networks_bit_for_bit() {
        use auvlab_simd::F64x4;
        let (sigma, w_max) = (1e-2, 0.8);
        let gamma = [0.1, 500.0, 50.0, 5.0];
        let mut scalar: Vec<Grid2Network<5>> = (0..4)
            .map(|_| Grid2Network::<5>::uniform(-1.0, 1.0, 0.5).unwrap())
            .collect();
        let mut lanes = {
            let refs: Vec<&Grid2Network<5>> = scalar.iter().collect();
            Grid2Network::<5, F64x4>::from_lanes(&refs).unwrap()
        };
        let laws = gamma.map(|g| AdaptationLaw::new(g, sigma, w_max).unwrap());
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        let mut uni = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut mixed_projection = 0;
        for k in 0..600 {
            let mut x: [[f64; 2]; 4] = std::array::from_fn(|_| [1.5 * uni(), 1.5 * uni()]);
            let mut s: [f64; 4] = std::array::from_fn(|_| 2.0 * uni());
            match k % 13 {
                3 => x[2][0] = f64::NAN,
                6 => x[2][1] = f64::INFINITY,
                9 => s[1] = f64::NAN,
                11 => s[3] = f64::NEG_INFINITY,
                _ => {}
            }
            let y = lanes.evaluate(F64x4::from_fn(|i| x[i][0]), F64x4::from_fn(|i| x[i][1]));
            lanes.adapt_lanes(
                F64x4::from_fn(|i| s[i]),
                0.01,
                F64x4::from_fn(|i| gamma[i]),
                sigma,
                w_max,
            );
            let mut on_radius = [false; 4];
            for (i, net) in scalar.iter_mut().enumerate() {
                let yi = net.evaluate(x[i][0], x[i][1]);
                assert_eq!(y.lane(i).to_bits(), yi.to_bits(), "step {k} lane {i}");
                let lane = lanes.lane(i);
                for d in 0..2 {
                    for (a, b) in lane.last_factors()[d].iter().zip(&net.last_factors()[d]) {
                        assert_eq!(a.to_bits(), b.to_bits(), "step {k} lane {i} g");
                    }
                }
                net.adapt(s[i], 0.01, &laws[i]);
                for (a, b) in lane.weights().iter().zip(net.weights()) {
                    assert_eq!(a.to_bits(), b.to_bits(), "step {k} lane {i} w");
                }
                on_radius[i] = (net.weight_norm() - w_max).abs() < 1e-12;
            }
            mixed_projection += (on_radius.contains(&true) && on_radius.contains(&false)) as usize;
        }
        assert!(mixed_projection > 100, "{mixed_projection}");
        let refs: Vec<&Grid2Network<5>> = scalar.iter().collect();
        assert!(Grid2Network::<5, F64x4>::from_lanes(&refs[..3]).is_err());
        let other = Grid2Network::<5>::uniform(-1.0, 1.0, 0.4).unwrap();
        let e = Grid2Network::<5, F64x4>::from_lanes(&[refs[0], refs[1], &other, refs[3]])
            .unwrap_err()
            .to_string();
        assert!(e.contains("nets[2].axes"), "{e}");
    }

    #[test]
    fn non_finite_input_is_harmless() {
        let law = AdaptationLaw::default();
        let mut n = Grid2Network::<5>::uniform(-1.0, 1.0, 0.5).unwrap();
        n.evaluate(0.1, 0.2);
        n.adapt(1.0, 0.01, &law);
        let w = n.weights().to_vec();
        assert_eq!(n.evaluate(f64::NAN, 0.0), 0.0);
        n.adapt(1.0, 0.01, &law);
        n.adapt(f64::NAN, 0.01, &law);
        // h = 0 after a non-finite input: only the leakage acts; a non-finite s does nothing.
        let keep = 1.0 - 0.01 * law.gamma() * law.sigma();
        assert!(n.weights().iter().zip(&w).all(|(a, b)| *a == b * keep));
        assert!(n.weights().iter().all(|v| v.is_finite()));
        assert!(Grid2Network::<4>::uniform(-1.0, 1.0, 0.5).is_ok());
        assert!(
            Grid2Network::<4>::new(
                GridAxis::new(-1.0, 1.0, 5, 0.5).unwrap(),
                GridAxis::new(-1.0, 1.0, 4, 0.5).unwrap()
            )
            .is_err()
        );
    }

    /// Factors computed once and handed to several networks give what each network's own
    /// `evaluate` gives, bit for bit (a non-finite lane included); `same_factors` tells
    /// which inputs may share them.
    #[test]
    fn shared_factors_are_the_networks_own() {
        use auvlab_simd::{F64x4, Mask as _};
        let a = Grid2Network::<5>::uniform(-1.0, 1.0, 0.5).unwrap();
        let wide = Grid2Network::<5>::uniform(-1.0, 1.0, 0.6).unwrap();
        let mixed = Grid2Network::<5>::new(
            GridAxis::new(-1.0, 1.0, 5, 0.5).unwrap(),
            GridAxis::new(-2.0, 1.0, 5, 0.5).unwrap(),
        )
        .unwrap();
        assert!(a.same_factors(0, &a, 1) && a.same_factors(1, &mixed, 0));
        assert!(!a.same_factors(0, &wide, 0) && !a.same_factors(0, &mixed, 1));
        let mut nets: Vec<Grid2Network<5, F64x4>> = (0..3)
            .map(|k| {
                let mut n = a.clone();
                n.weights = std::array::from_fn(|i| {
                    std::array::from_fn(|j| (i * 5 + j + k) as f64 * 0.01 - 0.1)
                });
                Grid2Network::from_lanes(&[&n, &n, &n, &n]).unwrap()
            })
            .collect();
        let mut own = nets.clone();
        let x0 = F64x4::from_fn(|i| [0.3, -1.7, f64::NAN, 0.0][i]);
        let x1 = F64x4::from_fn(|i| [-0.2, 0.9, 0.4, 1e300][i]);
        let finite = x0.is_finite() & x1.is_finite();
        let mut g = [
            nets[0].factor_arguments(0, x0),
            nets[0].factor_arguments(1, x1),
        ];
        factors_from_arguments(g.as_flattened_mut());
        for (n, o) in nets.iter_mut().zip(own.iter_mut()) {
            let (y, want) = (n.evaluate_factors(g, finite), o.evaluate(x0, x1));
            for i in 0..4 {
                assert_eq!(y.lane(i).to_bits(), want.lane(i).to_bits(), "lane {i}");
            }
            assert_eq!(n.lane(2).last_factors(), &[[0.0; 5]; 2]);
            assert_eq!(n, o);
        }
        assert!(!finite.all() && finite.any());
    }
}
