//! The network `ŷ = Ŵᵀh(x)` and its online weight-adaptation law.

use crate::basis::{Basis, ScatteredGaussians};
use crate::error::{Error, check_input, check_len};
use crate::grid::GaussianGrid;

/// Parameters of the adaptation law (`docs/controllers.md#weight-adaptation`: the RBF adaptive
/// sliding-mode law of Sanner & Slotine 1992 and Liu 2013 with σ-modification and norm
/// projection):
///
/// ```text
/// Ŵ̇ = −γ ( s · h(x) + σ · Ŵ ),   then  Ŵ ← Ŵ · W_max/‖Ŵ‖  if ‖Ŵ‖ > W_max
/// ```
///
/// * `gamma` (γ ≥ 0): learning rate; γ = 0 freezes the weights.
/// * `sigma` (σ ≥ 0): leakage (σ-modification); the weights decay with time constant
///   `1/(γσ)` when the excitation `s·h` vanishes. It gives uniform ultimate boundedness
///   (the `−σW̃ᵀŴ` term of the Lyapunov derivative).
/// * `w_max` (> 0, may be `+∞` for no projection): radius of the Euclidean ball the weights
///   are projected onto after each step, a hard bound independent of σ.
///
/// Defaults: γ = 20, σ = 1e-3, W_max = 50.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptationLaw {
    gamma: f64,
    sigma: f64,
    w_max: f64,
}

impl Default for AdaptationLaw {
    fn default() -> Self {
        AdaptationLaw {
            gamma: 20.0,
            sigma: 1e-3,
            w_max: 50.0,
        }
    }
}

impl AdaptationLaw {
    /// Validated law.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] naming `gamma` (finite, ≥ 0), `sigma` (finite, ≥ 0) or `w_max`
    /// (> 0, `+∞` allowed).
    pub fn new(gamma: f64, sigma: f64, w_max: f64) -> Result<Self, Error> {
        if !(gamma.is_finite() && gamma >= 0.0) {
            return Err(Error::range("gamma", gamma, "finite and ≥ 0"));
        }
        if !(sigma.is_finite() && sigma >= 0.0) {
            return Err(Error::range("sigma", sigma, "finite and ≥ 0"));
        }
        if w_max.is_nan() || w_max <= 0.0 {
            return Err(Error::range("w_max", w_max, "> 0 (+inf: no projection)"));
        }
        Ok(AdaptationLaw {
            gamma,
            sigma,
            w_max,
        })
    }

    /// Learning rate γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    /// Leakage σ.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// Projection radius W_max.
    pub fn w_max(&self) -> f64 {
        self.w_max
    }
}

/// A radial-basis-function network with one scalar output,
/// `ŷ(x) = Ŵᵀ h(x) = Σ_i Ŵ_i h_i(x)` (paper eqs. (11)–(12), `Ĝ = Ŵ₁ᵀH(ζ)`,
/// `D̂ = Ŵ₂ᵀH(ζ)`, lumped into one network per DOF: `docs/controllers.md#the-networks-inputs`).
///
/// The activation buffer and the weights are allocated once, in the constructor; `evaluate`,
/// `gradient` and `adapt` never allocate. `evaluate` keeps `h(x)` so that the following
/// `adapt` uses the activations of the same input (the control-step order of
/// `docs/controllers.md#the-law-step-by-step`: evaluate at step 4, adapt at step 9). Weights
/// start at 0.
///
/// ```
/// use rbf_network::{AdaptationLaw, GaussianGrid, RbfNetwork};
/// let mut net = RbfNetwork::new(GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5)?)?;
/// let law = AdaptationLaw::default(); // γ = 20, σ = 1e-3, W_max = 50
/// let f_hat = net.evaluate(&[0.1, -0.2])?; // 0 at first
/// let s = 0.3; // sliding variable
/// net.adapt(s, 0.005, &law)?; // Ŵ ← Ŵ − dt·γ(s·h + σŴ), then ‖Ŵ‖ ≤ W_max
/// assert!(net.evaluate(&[0.1, -0.2])? < f_hat);
/// # Ok::<(), rbf_network::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RbfNetwork<B: Basis = GaussianGrid> {
    basis: B,
    weights: Vec<f64>,
    h: Vec<f64>,
    h_valid: bool,
}

impl RbfNetwork<ScatteredGaussians> {
    /// A network on arbitrary centres; see [`ScatteredGaussians::new`].
    ///
    /// # Errors
    /// As [`ScatteredGaussians::new`].
    pub fn with_centres(centres: &[Vec<f64>], widths: &[f64]) -> Result<Self, Error> {
        Self::new(ScatteredGaussians::new(centres, widths)?)
    }
}

impl<B: Basis> RbfNetwork<B> {
    /// A network on `basis`, weights 0, activations 0.
    ///
    /// # Errors
    /// [`Error::Empty`] if the basis reports no inputs (`n_inputs`) or no nodes (`n_nodes`)
    /// (impossible for this crate's bases, possible for a foreign [`Basis`]).
    pub fn new(basis: B) -> Result<Self, Error> {
        let m = basis.n_nodes();
        if basis.n_inputs() == 0 {
            return Err(Error::Empty { field: "n_inputs" });
        }
        if m == 0 {
            return Err(Error::Empty { field: "n_nodes" });
        }
        Ok(RbfNetwork {
            basis,
            weights: vec![0.0; m],
            h: vec![0.0; m],
            h_valid: true,
        })
    }

    /// The basis.
    pub fn basis(&self) -> &B {
        &self.basis
    }
    /// Input dimension.
    pub fn n_inputs(&self) -> usize {
        self.basis.n_inputs()
    }
    /// Number of nodes (= number of weights).
    pub fn n_nodes(&self) -> usize {
        self.weights.len()
    }

    /// Output weights Ŵ.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Output weights as an nalgebra vector view.
    pub fn weights_vector(&self) -> nalgebra::DVectorView<'_, f64> {
        nalgebra::DVectorView::from_slice(&self.weights, self.weights.len())
    }

    /// Euclidean norm ‖Ŵ‖.
    pub fn weight_norm(&self) -> f64 {
        self.weights.iter().map(|w| w * w).sum::<f64>().sqrt()
    }

    /// Replaces the weights (no projection is applied).
    ///
    /// # Errors
    /// [`Error::Length`] (`weights`), [`Error::OutOfRange`] (`weights[i]` not finite);
    /// the weights are unchanged on error.
    pub fn set_weights(&mut self, weights: &[f64]) -> Result<(), Error> {
        check_len("weights", weights.len(), self.weights.len())?;
        if let Some((i, &v)) = weights.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::range_at("weights", i, v, "finite"));
        }
        self.weights.copy_from_slice(weights);
        Ok(())
    }

    /// Weights and stored activations back to 0 (the state at construction).
    pub fn reset(&mut self) {
        self.weights.iter_mut().for_each(|w| *w = 0.0);
        self.h.iter_mut().for_each(|h| *h = 0.0);
        self.h_valid = true;
    }

    /// Activations `h(x)` into `out` without touching the network's state.
    ///
    /// # Errors
    /// [`Error::Length`] (`x`, `out`), [`Error::OutOfRange`] (`x[d]` not finite).
    pub fn activations(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
        check_input(x, self.basis.n_inputs())?;
        check_len("out", out.len(), self.weights.len())?;
        self.basis.fill_activations(x, out);
        Ok(())
    }

    /// The activations stored by the last successful [`evaluate`](Self::evaluate) or
    /// [`gradient`](Self::gradient) (zeros before any).
    pub fn last_activations(&self) -> &[f64] {
        &self.h
    }

    /// `ŷ(x) = Ŵᵀh(x)`, storing `h(x)` for the next [`adapt`](Self::adapt). No allocation.
    ///
    /// # Errors
    /// [`Error::Length`] (`x`), [`Error::OutOfRange`] (`x[d]` not finite). After an error the
    /// stored activations are marked invalid and `adapt` refuses to run until the next
    /// successful evaluation.
    #[inline]
    pub fn evaluate(&mut self, x: &[f64]) -> Result<f64, Error> {
        if let Err(e) = check_input(x, self.basis.n_inputs()) {
            self.h_valid = false;
            return Err(e);
        }
        self.basis.fill_activations(x, &mut self.h);
        self.h_valid = true;
        Ok(dot(&self.weights, &self.h))
    }

    /// `ŷ(x)` using a caller-provided activation buffer (`h.len() = n_nodes`), leaving the
    /// network unchanged (for evaluating at other points, e.g. plotting the learnt function).
    ///
    /// # Errors
    /// As [`activations`](Self::activations).
    pub fn output(&self, x: &[f64], h: &mut [f64]) -> Result<f64, Error> {
        self.activations(x, h)?;
        Ok(dot(&self.weights, h))
    }

    /// Analytic gradient `∂ŷ/∂x` into `out` (`out.len() = D`); returns `ŷ(x)`. Like
    /// `evaluate`, it stores `h(x)`. For Gaussians,
    /// `∂ŷ/∂x_d = Σ_i Ŵ_i h_i(x) (c_{i,d} − x_d)/b_d²`.
    ///
    /// # Errors
    /// As [`evaluate`](Self::evaluate), plus [`Error::Length`] (`out`).
    pub fn gradient(&mut self, x: &[f64], out: &mut [f64]) -> Result<f64, Error> {
        check_len("out", out.len(), self.basis.n_inputs())?;
        let y = self.evaluate(x)?;
        self.basis.fill_gradient(x, &self.h, &self.weights, out);
        Ok(y)
    }

    /// One explicit-Euler step of the law of [`AdaptationLaw`] with the activations `h`
    /// of the last [`evaluate`](Self::evaluate):
    ///
    /// ```text
    /// Ŵ ← Ŵ − dt·γ (s·h + σ·Ŵ),   then  Ŵ ← Ŵ·W_max/‖Ŵ‖  if ‖Ŵ‖ > W_max
    /// ```
    ///
    /// **Sign convention.** This is `Ŵ̇ = −γ s h`, correct when the error is
    /// `e = reference − actual`, `s = ė + c e`, and the estimate `f̂ = Ŵᵀh` is *subtracted*
    /// in the control (`v = ÿ_d + cė − f̂ − Q`): then `ṡ = Q + (f̂ − f)` and
    /// `V = s²/2 + W̃ᵀW̃/(2γ)` gives `V̇ = sQ − sε − σW̃ᵀŴ`. With the opposite
    /// convention (e = actual − reference, or f̂ added) pass `−s`. The sign test in
    /// `tests/adaptation.rs` pins this sign.
    ///
    /// In the regression reading (`s` = prediction error `ŷ − y` on a sample), this is the
    /// LMS gradient step on `½(ŷ − y)²` with weight decay.
    ///
    /// No allocation; one pass over the weights (update and norm together) plus a second
    /// only when the projection binds. With `dt·γ·σ > 1` the explicit Euler leakage
    /// overshoots; choose `dt` accordingly (the projection still bounds the weights).
    ///
    /// # Errors
    /// [`Error::OutOfRange`] (`s` not finite, `dt` not finite or < 0),
    /// [`Error::NoActivations`] after a failed `evaluate`; the weights are unchanged on error.
    #[inline]
    pub fn adapt(&mut self, s: f64, dt: f64, law: &AdaptationLaw) -> Result<(), Error> {
        if !s.is_finite() {
            return Err(Error::range("s", s, "finite"));
        }
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(Error::range("dt", dt, "finite and ≥ 0"));
        }
        if !self.h_valid {
            return Err(Error::NoActivations);
        }
        let decay = 1.0 - dt * law.gamma * law.sigma;
        let gain = dt * law.gamma * s;
        let n2 = update_and_norm2(&mut self.weights, &self.h, decay, gain);
        if n2 > law.w_max * law.w_max {
            let scale = law.w_max / n2.sqrt();
            self.weights.iter_mut().for_each(|w| *w *= scale);
        }
        Ok(())
    }
}

/// `Σ a_i b_i` with four independent accumulators (lets the compiler vectorise and hides the
/// add latency; the order of summation is fixed, so results are deterministic).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ac, ar) = a.split_at(a.len() - a.len() % 4);
    let mut acc = [0.0f64; 4];
    for (x, y) in ac.chunks_exact(4).zip(b.chunks_exact(4)) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ar
        .iter()
        .zip(b.get(ac.len()..).unwrap_or(&[]))
        .map(|(x, y)| x * y)
        .sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// `w ← decay·w − gain·h`, returning `‖w‖²` of the result.
#[inline(always)]
fn update_and_norm2(w: &mut [f64], h: &[f64], decay: f64, gain: f64) -> f64 {
    let split = w.len() - w.len() % 4;
    let (wc, wr) = w.split_at_mut(split);
    let mut acc = [0.0f64; 4];
    for (x, y) in wc.chunks_exact_mut(4).zip(h.chunks_exact(4)) {
        for k in 0..4 {
            let v = decay * x[k] - gain * y[k];
            x[k] = v;
            acc[k] += v * v;
        }
    }
    let mut tail = 0.0;
    for (x, y) in wr.iter_mut().zip(h.get(split..).unwrap_or(&[])) {
        let v = decay * *x - gain * y;
        *x = v;
        tail += v * v;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}
