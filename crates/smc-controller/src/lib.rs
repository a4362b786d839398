//! # smc-controller
//!
//! The adaptive neural sliding-mode (ANS) controller of Hasan & Abbas (paper eqs. (9)–(20)),
//! in the coherent reading of `docs/controllers.md`:
//!
//! ```text
//! s_j = ė_j + c_j e_j                                   (paper eq. (9), F̂ ≡ 0)
//! f̂_j = Ŵ_jᵀ h(x_j)                                     (paper eqs. (11)–(12), one lumped network)
//! Q_j = −k₁ⱼ N₁(s_j) + β_j,   β̇_j = −k₂ⱼ N₂(s_j)          (paper eqs. (13)–(14) and paper eqs. (19)–(20))
//! k₁ⱼ, k₂ⱼ from A_j, H_j, K_j, B_j                        (paper eqs. (17)–(18))
//! τ = Jᵀ M_η (η̈_d + C ė − f̂ − Q) = M₀ J⁻¹ (η̈_d + C ė − f̂ − Q)   (paper eq. (10))
//! Ŵ̇_j = −γ_j (s_j h + σ Ŵ_j), ‖Ŵ_j‖ ≤ W_max               (adaptation, docs/controllers.md)
//! ```
//!
//! with direction-preserving saturation of τ and conditional integration (β and Ŵ frozen
//! on saturated steps). [`AnsParams`] is the bounded tunable vector the optimisers search.
//!
//! # Example
//!
//! ```
//! use auv_core::{ControlInput, Controller, Eta, Measurement, Nu, Reference, ReferencePoint, Tau};
//! use auv_dynamics::Remus;
//! use smc_controller::{AnsController, AnsParams, AnsSettings};
//!
//! /// Hold the pose η_d = (1 m, 0, 0, 0, 0, 0).
//! struct Hold;
//! impl Reference for Hold {
//!     fn at(&self, _t: f64) -> ReferencePoint {
//!         let eta = Eta::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
//!         ReferencePoint { eta, eta_dot: Eta::zeros(), eta_ddot: Eta::zeros() }
//!     }
//!     fn duration(&self) -> f64 {
//!         10.0
//!     }
//!     fn name(&self) -> &str {
//!         "hold"
//!     }
//! }
//!
//! let nominal = Remus::prestero();
//! let settings = AnsSettings::new(0.01, Tau::repeat(1e5));
//! let mut ans = AnsController::new(AnsParams::default(), settings, &nominal)?;
//! let at_rest = Measurement { eta: Eta::zeros(), nu: Nu::zeros() };
//! let out = ans.control(0.0, &at_rest, &Hold);
//! let ControlInput::Generalized(tau) = out.input else {
//!     panic!("ANS outputs a generalised force")
//! };
//! // 1 m short of the reference in x: the controller pushes forward.
//! assert!(tau[0] > 0.0 && tau.iter().all(|f| f.is_finite()) && !out.saturated);
//! # Ok::<(), smc_controller::AnsError>(())
//! ```

mod ans;
mod error;
pub mod gains;
pub mod params;

pub use ans::{
    AnsController, AnsDiagnostics, AnsLanes, AnsSettings, RBF_NODES, RbfInputs, RobustTerm,
};
pub use error::{AnsError, Error, Result};
pub use gains::{GainFormula, StGains, n1, n2, st_gains};
pub use params::{AnsParams, DofParams, N_PARAMS};
