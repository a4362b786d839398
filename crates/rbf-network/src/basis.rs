//! The basis abstraction and the arbitrary-centre Gaussian basis.

use crate::error::{Error, check_input, check_len};

/// A set of `m` basis functions `h_i : ℝ^D → ℝ` (the hidden layer of an RBF network).
///
/// Implementors: [`GaussianGrid`](crate::GaussianGrid) (tensor-product grid, fast) and
/// [`ScatteredGaussians`] (arbitrary centres, one `exp` per node). [`RbfNetwork`](crate::RbfNetwork)
/// checks every length and that `x` is finite before calling these methods, so
/// implementations may assume `x.len() = n_inputs()`, `out`/`h`/`weights` of the documented
/// lengths; they must not allocate (they run in the control loop).
pub trait Basis {
    /// Input dimension `D` (≥ 1).
    fn n_inputs(&self) -> usize;
    /// Number of nodes `m` (≥ 1).
    fn n_nodes(&self) -> usize;
    /// Writes `h_i(x)` for every node into `out` (`out.len() = m`).
    fn fill_activations(&self, x: &[f64], out: &mut [f64]);
    /// Writes `∂/∂x_d Σ_i w_i h_i(x)` for every input `d` into `out` (`out.len() = D`), given
    /// `h = h(x)` already evaluated (`h.len() = weights.len() = m`).
    fn fill_gradient(&self, x: &[f64], h: &[f64], weights: &[f64], out: &mut [f64]);
}

/// Gaussian nodes at arbitrary centres: `h_i(x) = exp(−‖x − c_i‖²/(2 b_i²))`, one width per
/// node. For centres on a regular grid prefer [`GaussianGrid`](crate::GaussianGrid), which is
/// several times cheaper.
#[derive(Debug, Clone, PartialEq)]
pub struct ScatteredGaussians {
    dim: usize,
    /// Row-major `m × D`.
    centres: Vec<f64>,
    widths: Vec<f64>,
    inv_two_b2: Vec<f64>,
}

impl ScatteredGaussians {
    /// Nodes at `centres` (each of the same length `D ≥ 1`) with per-node `widths`
    /// (`widths.len() = centres.len()`, or a single common width).
    ///
    /// # Errors
    /// [`Error::Empty`] (`centres`, or `centres[0]` for `D = 0`), [`Error::Length`]
    /// (`centres[i]`, `widths`), [`Error::OutOfRange`] (`centres` for a non-finite
    /// coordinate, at the node index; `widths` for a width that is not finite and > 0).
    pub fn new(centres: &[Vec<f64>], widths: &[f64]) -> Result<Self, Error> {
        let first = centres.first().ok_or(Error::Empty { field: "centres" })?;
        let dim = first.len();
        let mut flat = Vec::with_capacity(dim * centres.len());
        for c in centres {
            check_len("centres[i]", c.len(), dim)?;
            flat.extend_from_slice(c);
        }
        Self::from_flat(dim, flat, widths)
    }

    /// As [`ScatteredGaussians::new`] with centres stored row-major in one `m·D` vector.
    ///
    /// # Errors
    /// As [`ScatteredGaussians::new`]; [`Error::Length`] (`centres`) if the length is not a
    /// multiple of `dim`.
    pub fn from_flat(dim: usize, centres: Vec<f64>, widths: &[f64]) -> Result<Self, Error> {
        if dim == 0 {
            return Err(Error::Empty {
                field: "centres[0]",
            });
        }
        if centres.is_empty() {
            return Err(Error::Empty { field: "centres" });
        }
        if !centres.len().is_multiple_of(dim) {
            return Err(Error::Length {
                field: "centres",
                expected: (centres.len() / dim + 1) * dim,
                actual: centres.len(),
            });
        }
        let m = centres.len() / dim;
        if let Some((i, &v)) = centres.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::range_at("centres", i / dim, v, "finite coordinates"));
        }
        let widths: Vec<f64> = match widths.len() {
            1 => vec![widths[0]; m],
            l if l == m => widths.to_vec(),
            l => {
                return Err(Error::Length {
                    field: "widths",
                    expected: m,
                    actual: l,
                });
            }
        };
        let mut inv_two_b2 = Vec::with_capacity(m);
        for (i, &b) in widths.iter().enumerate() {
            let v = 0.5 / (b * b);
            if !(b.is_finite() && b > 0.0 && v.is_finite()) {
                return Err(Error::range_at("widths", i, b, "finite and > 0"));
            }
            inv_two_b2.push(v);
        }
        Ok(ScatteredGaussians {
            dim,
            centres,
            widths,
            inv_two_b2,
        })
    }

    /// Centre of node `i` (`None` past the end).
    pub fn centre(&self, i: usize) -> Option<&[f64]> {
        self.centres.get(i * self.dim..(i + 1) * self.dim)
    }

    /// Per-node widths.
    pub fn widths(&self) -> &[f64] {
        &self.widths
    }

    /// Activations, checked.
    ///
    /// # Errors
    /// [`Error::Length`] for `x` or `out`, [`Error::OutOfRange`] for a non-finite `x[d]`.
    pub fn activations(&self, x: &[f64], out: &mut [f64]) -> Result<(), Error> {
        check_input(x, self.dim)?;
        check_len("out", out.len(), self.widths.len())?;
        self.fill_activations(x, out);
        Ok(())
    }
}

impl Basis for ScatteredGaussians {
    fn n_inputs(&self) -> usize {
        self.dim
    }

    fn n_nodes(&self) -> usize {
        self.widths.len()
    }

    fn fill_activations(&self, x: &[f64], out: &mut [f64]) {
        for ((o, c), &k) in out
            .iter_mut()
            .zip(self.centres.chunks_exact(self.dim))
            .zip(&self.inv_two_b2)
        {
            let q: f64 = c.iter().zip(x).map(|(c, x)| (x - c) * (x - c)).sum();
            *o = (-q * k).exp();
        }
    }

    fn fill_gradient(&self, x: &[f64], h: &[f64], weights: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for (((c, &k), &h), &w) in self
            .centres
            .chunks_exact(self.dim)
            .zip(&self.inv_two_b2)
            .zip(h)
            .zip(weights)
        {
            // ∂h/∂x_d = h (c_d − x_d)/b² = 2k h (c_d − x_d)
            let f = 2.0 * k * h * w;
            for ((o, &cd), &xd) in out.iter_mut().zip(c).zip(x) {
                *o += f * (cd - xd);
            }
        }
    }
}
