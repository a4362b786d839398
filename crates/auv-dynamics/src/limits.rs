//! The REMUS 100's default force limits.

use auv_core::Tau;

/// Default per-axis limits of the generalised force τ = [X, Y, Z, K, M, N] (N, N·m) of the
/// default vehicle (Prestero's REMUS 100): [300, 8000, 1000, 10, 200, 200].
///
/// The paper gives no force limits, so they are sized from the vehicle's own needs, measured
/// with `cargo run --release -p experiments --example yardstick` (figures and reasoning in
/// `docs/experiments.md`), on the default vehicle (Prestero, Y_v|v| = −1310):
///
/// * nominal inverse dynamics of the three references over their whole duration, prefilter
///   transients included (max over `paper`, `straight`, `spiral`):
///   [40.4, 4901, 327, 4.19, 104.6, 49.7]; after 5 s: [21.6, 2958, 327, 4.15, 20.3, 49.7];
/// * the yardstick's steady peak (t ≥ 5 s) under the `paper` preset, seeds 1–8:
///   [180, 6443, 653, 6.05, 54.4, 102.7].
///
/// Rule: every axis ≥ 1.5× the first and ≥ 1.2× the second (tested in `experiments`'
/// closed-loop tests). The sway limit is large because Prestero's cross-flow drag
/// Y_v|v| = −1310 dominates when case 1 translates broadside at up to 2.3 m/s; with the
/// symmetric −131 the case-1 need is 483 N.
///
/// Valid as [`auv_core::TauLimits`]:
///
/// ```
/// let lim = auv_core::TauLimits::finite(auv_dynamics::DEFAULT_TAU_MAX).unwrap();
/// assert_eq!(lim.as_tau()[1], 8000.0);
/// ```
pub const DEFAULT_TAU_MAX: Tau = Tau::new(300.0, 8000.0, 1000.0, 10.0, 200.0, 200.0);
