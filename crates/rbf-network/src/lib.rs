//! Gaussian radial-basis-function (RBF) networks for adaptive control: allocation-free
//! evaluation and a bounded online weight-adaptation law.
//!
//! Domain-free: vectors in, scalars out. The adaptive neural sliding-mode controller uses one
//! network per degree of freedom (`docs/controllers.md#the-networks-inputs`): inputs
//! `x = [e/E, ė/Ė, …]`, `m` Gaussian nodes on a grid, output `f̂ = Ŵᵀh(x)`
//! (paper eqs. (11)–(12)), adapted online by `Ŵ̇ = −γ(s·h + σŴ)` with projection
//! `‖Ŵ‖ ≤ W_max` (`docs/controllers.md#weight-adaptation`).
//!
//! * [`GaussianGrid`]: tensor-product grid, `h_i(x) = Π_d exp(−(x_d − c_{d,i_d})²/(2b_d²))`,
//!   evaluated with two `exp` per input (a multiplicative recurrence along each axis) instead
//!   of one per node.
//! * [`Grid2Network`]: the two-input N × N case with compile-time size, for inner loops.
//! * [`ScatteredGaussians`]: arbitrary centres, one `exp` per node.
//! * [`RbfNetwork`]: weights + activation buffer; [`RbfNetwork::evaluate`],
//!   [`RbfNetwork::gradient`], [`RbfNetwork::adapt`] with an [`AdaptationLaw`].
//!
//! ```
//! use rbf_network::{AdaptationLaw, GaussianGrid, RbfNetwork};
//! let grid = GaussianGrid::uniform(2, -1.0, 1.0, 5, 0.5)?; // 5 × 5 on [−1, 1]², width 0.5
//! let mut net = RbfNetwork::new(grid)?;
//! let law = AdaptationLaw::new(20.0, 1e-3, 50.0)?;        // γ, σ, W_max: the defaults
//! let x = [0.2, -0.3];
//! let target = 1.5;
//! for _ in 0..200 {
//!     let y_hat = net.evaluate(&x)?;                      // stores h(x)
//!     net.adapt(y_hat - target, 0.005, &law)?;            // LMS reading: s = ŷ − y
//! }
//! assert!((net.evaluate(&x)? - target).abs() < 1e-2);     // σ leaves a small bias
//! assert!(net.weight_norm() <= law.w_max());
//! # Ok::<(), rbf_network::Error>(())
//! ```

mod basis;
mod error;
mod fixed;
mod grid;
mod network;

pub use basis::{Basis, ScatteredGaussians};
pub use error::{Error, RbfError, Result};
pub use fixed::{Grid2Network, factors_from_arguments};
pub use grid::{GaussianGrid, GridAxis, MAX_GRID_NODES};
pub use network::{AdaptationLaw, RbfNetwork};
