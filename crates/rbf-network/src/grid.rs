//! Tensor-product grid of Gaussians, evaluated by per-axis factorisation and a multiplicative
//! recurrence (two `exp` per input dimension instead of one per node).

use crate::basis::Basis;
use crate::error::{Error, check_input, check_len};

/// Largest number of nodes a grid may have (guards against accidental exponential blow-up of a
/// tensor-product grid, e.g. 20 nodes on each of 8 axes).
pub const MAX_GRID_NODES: usize = 1 << 22;

/// One input dimension of a [`GaussianGrid`]: `n` centres uniformly spaced on `[lo, hi]` and a
/// common Gaussian width `b` (standard deviation) for this axis.
///
/// Centres are `c_k = lo + k·Δ`, `Δ = (hi − lo)/(n − 1)`, `k = 0..n`; with `n = 1` the single
/// centre is the midpoint `(lo + hi)/2` (and `lo = hi` is allowed).
#[derive(Debug, Clone, PartialEq)]
pub struct GridAxis {
    lo: f64,
    hi: f64,
    n: usize,
    width: f64,
    // Derived constants of the recurrence.
    c0: f64,
    step: f64,
    inv_step: f64,
    inv_two_b2: f64,
    inv_b2: f64,
    step_over_b2: f64,
    /// `C = exp(−Δ²/(2b²))`.
    ratio_c: f64,
    /// `q = C² = exp(−Δ²/b²)`.
    ratio_q: f64,
}

impl GridAxis {
    /// An axis of `n ≥ 1` centres on `[lo, hi]` with width `width > 0`.
    ///
    /// # Errors
    /// [`Error::OutOfRange`] naming `n`, `lo`, `hi` (must be finite, `lo < hi` when `n > 1`,
    /// `lo ≤ hi` when `n = 1`) or `width` (finite, > 0).
    pub fn new(lo: f64, hi: f64, n: usize, width: f64) -> Result<Self, Error> {
        Self::validate(lo, hi, n, width, None)
    }

    fn validate(lo: f64, hi: f64, n: usize, width: f64, at: Option<usize>) -> Result<Self, Error> {
        let err = |field_plain: &'static str, field_axis: &'static str, v: f64, allowed| match at {
            Some(i) => Error::range_at(field_axis, i, v, allowed),
            None => Error::range(field_plain, v, allowed),
        };
        if n < 1 {
            return Err(err("n", "axes.n", n as f64, "n ≥ 1"));
        }
        if !lo.is_finite() {
            return Err(err("lo", "axes.lo", lo, "finite"));
        }
        if !hi.is_finite() {
            return Err(err("hi", "axes.hi", hi, "finite"));
        }
        if n > 1 && lo >= hi {
            return Err(err("hi", "axes.hi", hi, "hi > lo when n > 1"));
        }
        if n == 1 && lo > hi {
            return Err(err("hi", "axes.hi", hi, "hi ≥ lo"));
        }
        if !(width.is_finite() && width > 0.0) {
            return Err(err("width", "axes.width", width, "finite and > 0"));
        }
        let (c0, step) = if n == 1 {
            (0.5 * (lo + hi), 0.0)
        } else {
            (lo, (hi - lo) / (n - 1) as f64)
        };
        let inv_step = if n == 1 { 0.0 } else { 1.0 / step };
        let inv_b2 = 1.0 / (width * width);
        if !inv_b2.is_finite() || !(step * inv_b2).is_finite() {
            return Err(err(
                "width",
                "axes.width",
                width,
                "width with 1/b² and Δ/b² finite",
            ));
        }
        Ok(GridAxis {
            lo,
            hi,
            n,
            width,
            c0,
            step,
            inv_step,
            inv_two_b2: 0.5 * inv_b2,
            inv_b2,
            step_over_b2: step * inv_b2,
            ratio_c: (-0.5 * step * step * inv_b2).exp(),
            ratio_q: (-step * step * inv_b2).exp(),
        })
    }

    /// Lower end of the centre range.
    pub fn lo(&self) -> f64 {
        self.lo
    }
    /// Upper end of the centre range.
    pub fn hi(&self) -> f64 {
        self.hi
    }
    /// Number of centres on this axis.
    pub fn len(&self) -> usize {
        self.n
    }
    /// Always false (an axis has at least one centre); present for API symmetry with `len`.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// Gaussian width `b` of this axis.
    pub fn width(&self) -> f64 {
        self.width
    }
    /// Centre spacing `Δ` (0 for a single-centre axis).
    pub fn step(&self) -> f64 {
        self.step
    }
    /// Centre `c_k` (`k` is clamped to `0..n`).
    pub fn centre(&self, k: usize) -> f64 {
        self.c0 + k.min(self.n - 1) as f64 * self.step
    }

    /// Calls `sink(k, g_k)` for every centre, with `g_k = exp(−(x − c_k)²/(2b²))`, using two
    /// `exp` calls. The order is outward from the centre `k*` nearest to `x`: `k*`, then
    /// `k*+1, …, n−1`, then `k*−1, …, 0`.
    ///
    /// Recurrence: with `δ = x − c_{k*}`, `C = exp(−Δ²/2b²)`, `E = exp(δΔ/b²)`, `q = C²`,
    /// upward `g_{k+1} = g_k·r`, `r₀ = C·E`, `r ← r·q`; downward `g_{k−1} = g_k·r`, `r₀ = C/E`,
    /// `r ← r·q`. Inside the grid `|δ| ≤ Δ/2`, so every ratio is ≤ 1 and no intermediate can
    /// overflow; outside it, only the direction that points back into the grid is taken,
    /// whose ratio is `≤ C < 1` (an overflowing `E` gives ratio 0, i.e. correct underflow).
    /// Hence no NaN/inf for any finite `x` (and for `±inf`, every factor is 0).
    #[inline(always)]
    pub(crate) fn factors(&self, x: f64, mut sink: impl FnMut(usize, f64)) {
        let n = self.n;
        let kmax = n - 1;
        let u = (x - self.c0) * self.inv_step + 0.5;
        // `as usize` truncates; after the clamp u ≥ 0, so this is floor(u) = round-half-up of
        // (x − c0)/Δ. NaN → 0 (saturating cast), never a panic.
        let k = (u.clamp(0.0, kmax as f64) as usize).min(kmax);
        let d = x - (self.c0 + k as f64 * self.step);
        let g_peak = (-d * d * self.inv_two_b2).exp();
        sink(k, g_peak);
        if n == 1 {
            return;
        }
        let e = (d * self.step_over_b2).exp();
        let (mut g, mut r) = (g_peak, self.ratio_c * e);
        for j in k + 1..n {
            g *= r;
            r *= self.ratio_q;
            sink(j, g);
        }
        let (mut g, mut r) = (g_peak, self.ratio_c / e);
        for j in (0..k).rev() {
            g *= r;
            r *= self.ratio_q;
            sink(j, g);
        }
    }
}

/// A tensor-product grid of Gaussian nodes (`docs/rbf-network.md#the-basis`).
///
/// Node `i ↔ (i_0, …, i_{D−1})` (row-major: the **last** input varies fastest) has centre
/// `c_i = (c_{0,i_0}, …, c_{D−1,i_{D−1}})` and activation
///
/// ```text
/// h_i(x) = Π_d exp(−(x_d − c_{d,i_d})² / (2 b_d²))  =  exp(−Σ_d (x_d − c_{d,i_d})²/(2 b_d²))
/// ```
///
/// i.e. the standard Gaussian `exp(−‖x − c_i‖²/(2b²))` when all widths are equal. (The
/// paper's printed `h_j = exp(‖e − π_j‖/2b_j²)` lacks the minus sign and the square: a typo,
/// resolution A2 of `docs/controllers.md#resolutions-of-the-papers-ambiguities`.) Each node's
/// activation is in `(0, 1]` for inputs near the grid, and may underflow to 0 far from it.
///
/// Evaluation costs two `exp` per input dimension plus one multiply per node, instead of one
/// `exp` per node; see [`GridAxis`] for the recurrence and `docs/rbf-network.md` for its
/// accuracy (≤ a few 1e-15 relative on practical grids).
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianGrid {
    axes: Vec<GridAxis>,
    n_nodes: usize,
}

impl GaussianGrid {
    /// A grid from its axes (axis `d` belongs to input `x_d`).
    ///
    /// # Errors
    /// [`Error::Empty`] for no axes, [`Error::OutOfRange`] (field `axes`) if the node count
    /// exceeds [`MAX_GRID_NODES`].
    pub fn new(axes: Vec<GridAxis>) -> Result<Self, Error> {
        if axes.is_empty() {
            return Err(Error::Empty { field: "axes" });
        }
        let mut n_nodes: usize = 1;
        for a in &axes {
            n_nodes = n_nodes.saturating_mul(a.n);
        }
        if n_nodes > MAX_GRID_NODES {
            return Err(Error::range(
                "axes",
                n_nodes as f64,
                "total node count ≤ MAX_GRID_NODES (4 194 304)",
            ));
        }
        Ok(GaussianGrid { axes, n_nodes })
    }

    /// A grid from per-axis specifications `(lo, hi, n, width)`; errors name `axes[d].…`.
    ///
    /// ```
    /// # use rbf_network::GaussianGrid;
    /// // The controller's default: 5 × 5 centres on [−1, 1]², width 0.5.
    /// let g = GaussianGrid::from_specs(&[(-1.0, 1.0, 5, 0.5), (-1.0, 1.0, 5, 0.5)])?;
    /// assert_eq!(g.n_nodes(), 25);
    /// # Ok::<(), rbf_network::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`GridAxis::new`] (with the axis index) and [`GaussianGrid::new`].
    pub fn from_specs(specs: &[(f64, f64, usize, f64)]) -> Result<Self, Error> {
        let axes = specs
            .iter()
            .enumerate()
            .map(|(i, &(lo, hi, n, b))| GridAxis::validate(lo, hi, n, b, Some(i)))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(axes)
    }

    /// `n_inputs` identical axes: `n` centres on `[lo, hi]`, width `width`.
    ///
    /// # Errors
    /// [`Error::Empty`] (field `axes`) if `n_inputs = 0`; otherwise as [`GridAxis::new`].
    pub fn uniform(n_inputs: usize, lo: f64, hi: f64, n: usize, width: f64) -> Result<Self, Error> {
        let axis = GridAxis::new(lo, hi, n, width)?;
        Self::new(vec![axis; n_inputs])
    }

    /// The axes, one per input.
    pub fn axes(&self) -> &[GridAxis] {
        &self.axes
    }

    /// Number of inputs `D`.
    pub fn n_inputs(&self) -> usize {
        self.axes.len()
    }

    /// Number of nodes `Π_d n_d`.
    pub fn n_nodes(&self) -> usize {
        self.n_nodes
    }

    /// Writes the centre of node `node` into `out` (`out.len() = D`).
    ///
    /// # Errors
    /// [`Error::Length`] for a wrong `out`, [`Error::OutOfRange`] (field `node`) past the end.
    pub fn node_centre(&self, node: usize, out: &mut [f64]) -> Result<(), Error> {
        check_len("out", out.len(), self.axes.len())?;
        if node >= self.n_nodes {
            return Err(Error::range("node", node as f64, "node < n_nodes"));
        }
        let mut rest = node;
        for (a, o) in self.axes.iter().zip(out.iter_mut()).rev() {
            *o = a.centre(rest % a.n);
            rest /= a.n;
        }
        Ok(())
    }

    /// Activations by the factorised recurrence (the fast path), checked.
    ///
    /// # Errors
    /// [`Error::Length`] for `x` or `out`, [`Error::OutOfRange`] for a non-finite `x[d]`.
    pub fn activations(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
        check_input(x, self.n_inputs())?;
        check_len("out", out.len(), self.n_nodes)?;
        self.fill_activations(x, out);
        Ok(())
    }

    /// Reference implementation: one `exp(−Σ_d (x_d − c_{d,i_d})²/(2b_d²))` per node. Slow;
    /// for tests and benchmarks of the fast path.
    ///
    /// # Errors
    /// As [`GaussianGrid::activations`].
    pub fn activations_direct(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
        check_input(x, self.n_inputs())?;
        check_len("out", out.len(), self.n_nodes)?;
        for (i, o) in out.iter_mut().enumerate() {
            let mut rest = i;
            let mut q = 0.0;
            for (a, &xd) in self.axes.iter().zip(x).rev() {
                let d = xd - a.centre(rest % a.n);
                rest /= a.n;
                q += d * d * a.inv_two_b2;
            }
            *o = (-q).exp();
        }
        Ok(())
    }
}

impl Basis for GaussianGrid {
    fn n_inputs(&self) -> usize {
        self.axes.len()
    }

    fn n_nodes(&self) -> usize {
        self.n_nodes
    }

    /// Tensor product built in place, from the last axis (fastest index) outward: after axes
    /// `d+1..D` the buffer's first `len` entries hold their product; axis `d`'s factor `g_k`
    /// then scales that prefix into block `k`. Blocks `k ≥ 1` lie beyond the prefix, and block
    /// 0 (the prefix itself) is scaled last, so no scratch memory is needed.
    #[inline]
    fn fill_activations(&self, x: &[f64], out: &mut [f64]) {
        let Some((last, rest)) = self.axes.split_last() else {
            return;
        };
        let x_last = x.get(rest.len()).copied().unwrap_or(f64::NAN);
        last.factors(x_last, |k, g| {
            if let Some(o) = out.get_mut(k) {
                *o = g;
            }
        });
        let mut len = last.n;
        for (a, &xd) in rest.iter().zip(x).rev() {
            let (head, tail) = out.split_at_mut(len.min(out.len()));
            let mut g0 = 1.0;
            a.factors(xd, |k, g| {
                if k == 0 {
                    g0 = g;
                } else if let Some(block) = tail.get_mut((k - 1) * len..k * len) {
                    for (o, &h) in block.iter_mut().zip(head.iter()) {
                        *o = g * h;
                    }
                }
            });
            for h in head.iter_mut() {
                *h *= g0;
            }
            len *= a.n;
        }
    }

    /// `∂y/∂x_d = Σ_i w_i h_i (c_{d,i_d} − x_d)/b_d²`, grouped by `i_d` (blocks of the
    /// row-major stride), so no per-node index arithmetic.
    fn fill_gradient(&self, x: &[f64], h: &[f64], weights: &[f64], out: &mut [f64]) {
        let mut stride = self.n_nodes;
        for ((a, &xd), o) in self.axes.iter().zip(x).zip(out.iter_mut()) {
            stride /= a.n;
            let mut acc = 0.0;
            for (j, (hb, wb)) in h.chunks(stride).zip(weights.chunks(stride)).enumerate() {
                let s: f64 = hb.iter().zip(wb).map(|(h, w)| h * w).sum();
                acc += s * (a.centre(j % a.n) - xd);
            }
            *o = acc * a.inv_b2;
        }
    }
}
