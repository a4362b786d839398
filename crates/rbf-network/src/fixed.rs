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

/// An N × N Gaussian grid network on two inputs: ŷ = Ŵᵀh(x), h_{ab} = g_a(x₀)·g_b(x₁).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid2Network<const N: usize> {
    axes: [GridAxis; 2],
    /// Centres c_{d,k} per input d (structure of arrays).
    centres: [[f64; N]; 2],
    /// 1/(2b_d²) per input d.
    inv_two_b2: [f64; 2],
    weights: [[f64; N]; N],
    /// Factors of the last activations, h_ab = g[0][a]·g[1][b].
    g: [[f64; N]; 2],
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

    /// ŷ(x), storing the factors of h(x) for the next [`adapt`](Self::adapt). A non-finite
    /// input gives ŷ = 0 and h = 0, so the following adaptation does nothing (no NaN reaches
    /// the weights).
    ///
    /// ŷ = Σ_b g₁,b (Σ_a g₀,a Ŵ_ab): the N column sums run in SSE2 pairs; h_ab = g₀,a g₁,b is
    /// never stored.
    #[inline]
    pub fn evaluate(&mut self, x0: f64, x1: f64) -> f64 {
        if !(x0.is_finite() && x1.is_finite()) {
            self.g = [[0.0; N]; 2];
            return 0.0;
        }
        // The 2N arguments −(x_d − c_{d,k})²/(2b_d²) in one array, then 2N exponentials.
        let mut g = [[0.0; N]; 2];
        for (d, x) in [x0, x1].into_iter().enumerate() {
            let a = self.inv_two_b2[d];
            for (gk, &c) in g[d].iter_mut().zip(&self.centres[d]) {
                let dx = x - c;
                *gk = -(dx * dx) * a;
            }
        }
        for gk in g.as_flattened_mut() {
            *gk = exp_nonpositive(*gk);
        }
        self.g = g;
        let mut col = [0.0; N];
        for (w_row, &ga) in self.weights.iter().zip(&g[0]) {
            for (c, &w) in col.iter_mut().zip(w_row) {
                *c += ga * w;
            }
        }
        let mut y = 0.0;
        for (c, &gb) in col.iter().zip(&g[1]) {
            y += c * gb;
        }
        y
    }

    /// One explicit-Euler step of Ŵ̇ = −γ(s·h + σŴ) with the activations of the last
    /// [`evaluate`](Self::evaluate), then projection onto ‖Ŵ‖ ≤ W_max (the same law and sign
    /// convention as [`RbfNetwork::adapt`](crate::RbfNetwork::adapt)). A non-finite `s` or
    /// `dt` does nothing.
    #[inline]
    pub fn adapt(&mut self, s: f64, dt: f64, law: &AdaptationLaw) {
        if !(s.is_finite() && dt.is_finite()) {
            return;
        }
        let keep = 1.0 - dt * law.gamma() * law.sigma();
        let push = dt * law.gamma() * s;
        // ‖Ŵ‖² in N partial sums (one per column), so the loop runs in SSE2 pairs.
        let mut norm2 = [0.0; N];
        for (w_row, &ga) in self.weights.iter_mut().zip(&self.g[0]) {
            let pa = push * ga;
            for ((w, &gb), n2) in w_row.iter_mut().zip(&self.g[1]).zip(norm2.iter_mut()) {
                *w = *w * keep - pa * gb;
                *n2 += *w * *w;
            }
        }
        let norm2: f64 = norm2.iter().sum();
        let w_max = law.w_max();
        if norm2 > w_max * w_max {
            let scale = w_max / norm2.sqrt();
            for row in &mut self.weights {
                for w in row {
                    *w *= scale;
                }
            }
        }
    }

    /// The two input axes.
    pub fn axes(&self) -> &[GridAxis; 2] {
        &self.axes
    }

    /// The weights, row-major (first input slowest), as [`RbfNetwork`](crate::RbfNetwork) orders them.
    pub fn weights(&self) -> &[f64] {
        self.weights.as_flattened()
    }

    /// The activations h_ab = g₀,a g₁,b of the last evaluation, row-major (computed from
    /// the stored factors; allocates, not for inner loops).
    pub fn last_activations(&self) -> Vec<f64> {
        let [g0, g1] = &self.g;
        g0.iter()
            .flat_map(|&ga| g1.iter().map(move |&gb| ga * gb))
            .collect()
    }

    /// The per-input factors g_{d,k} = exp(−(x_d − c_{d,k})²/(2b_d²)) of the last evaluation.
    pub fn last_factors(&self) -> &[[f64; N]; 2] {
        &self.g
    }

    /// ‖Ŵ‖.
    pub fn weight_norm(&self) -> f64 {
        self.weights().iter().map(|w| w * w).sum::<f64>().sqrt()
    }

    /// Weights and activations back to 0.
    pub fn reset(&mut self) {
        self.weights = [[0.0; N]; N];
        self.g = [[0.0; N]; 2];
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
}
