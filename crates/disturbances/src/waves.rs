//! First-order wave loads of paper eqs. (4)–(5) from a sampled sea spectrum.
//!
//! Sea state (Fossen 2011, §8.2.1; `docs/disturbances.md#waves`): the two-parameter
//! Pierson–Moskowitz (Bretschneider / ITTC) spectrum
//!
//! ```text
//! S_PM(ω) = (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−1.25 (ω_p/ω)⁴),     ω_p = 2π/T_p,   ∫S_PM dω = H_s²/16
//! S_J(ω)  = (1 − 0.287 ln γ) S_PM(ω) γ^{exp(−(ω−ω_p)²/(2σ²ω_p²))},  σ = 0.07 (ω ≤ ω_p), 0.09
//! ```
//!
//! (JONSWAP with the Goda normalisation, so that its variance is ≈ H_s²/16 too). M
//! components are taken on the fixed band [f_lo ω_p, f_hi ω_p] in equal bins Δω, ω_i = bin
//! centre + a uniform jitter of ±`jitter`·Δω (no exact periodicity), amplitude
//! A_i = √(2 ∫_bin S dω) (≈ √(2 S(ω_i) Δω), but exact in variance), deep-water dispersion k_i = ω_i²/g = 2π/λ_i, phase φ_i ~ U[0, 2π)
//! from the seed.
//!
//! Loads, body frame (paper eq. (4), with B, L, T the vehicle's breadth, length and
//! draft; for REMUS B = T = diameter, L = length:
//! `docs/disturbances.md#resolutions-of-the-papers-disturbance-model`):
//!
//! ```text
//! X_w = ρ g B L T cos χ_e Σ σ_i,     Y_w = −ρ g B L T sin χ_e Σ σ_i,     Z_w = K_w = M_w = 0,
//! N_w = (1/24) ρ g B L (L² − B²) sin 2χ_e Σ σ_i²                     (as printed: squares)
//! σ_i = A_i k_i sin ϑ_i  [· e^{−k_i z} with depth attenuation]      (paper eq. (5))
//! ```
//!
//! χ_e = β_w − ψ is the encounter angle (β_w the direction the waves travel toward, ψ the
//! vehicle's heading). The phase is, by default ([`WavePhase::Position`]),
//! ϑ_i = ω_i t − k_i (x cos β_w + y sin β_w) + φ_i: for a vehicle at constant velocity this
//! is exactly the paper's ω_e,i t + φ_i with the encounter frequency
//! ω_e,i = ω_i − k_i U cos χ_e, but it stays correct when speed and heading change.
//! [`WavePhase::Encounter`] uses the literal ω_e,i t with a fixed speed U₀ and heading ψ₀.
//!
//! The wave elevation whose along-wave slope ∂ζ_i/∂ξ is σ_i is
//! ζ(t, ξ) = Σ A_i cos ϑ_i; its variance is Σ A_i²/2 ≈ ∫ S dω = H_s²/16.

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use crate::DisturbanceError;
use crate::error::check;
use auv_core::{Disturbance, Environment, Tau, VehicleSnapshot};
use auvlab_fastmath::{EXP2_ARG_MIN, SIN_LANES_ARG_MAX};
use auvlab_simd::{Mask as _, Real};
use nalgebra::SVector;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use std::f64::consts::{LOG2_E, TAU};

/// Largest accepted number of wave components.
pub const MAX_COMPONENTS: usize = 10_000;

/// Sea spectrum family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Spectrum {
    /// Two-parameter Pierson–Moskowitz (Bretschneider/ITTC), fully developed sea.
    #[serde(rename = "pm", alias = "pierson-moskowitz")]
    PiersonMoskowitz,
    /// JONSWAP (fetch-limited, peak enhancement γ).
    Jonswap,
}

/// How the component phases advance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WavePhase {
    /// ϑ_i = ω_i t − k_i (x cos β_w + y sin β_w) + φ_i (exact for any motion).
    Position,
    /// ϑ_i = ω_e,i t + φ_i, ω_e,i = |ω_i − ω_i² U₀ cos(β_w − ψ₀)/g| (the paper, literally).
    Encounter,
}

/// Spectral density S(ω) (m²·s) of `spectrum` for significant height `hs` (m), peak period
/// `tp` (s) and JONSWAP peak enhancement `gamma` (ignored for PM); 0 for ω ≤ 0.
pub fn spectral_density(spectrum: Spectrum, hs: f64, tp: f64, gamma: f64, omega: f64) -> f64 {
    if omega <= 0.0 {
        return 0.0;
    }
    let wp = TAU / tp;
    let ratio4 = (wp / omega).powi(4);
    let pm = 5.0 / 16.0 * hs * hs * wp.powi(4) / omega.powi(5) * (-1.25 * ratio4).exp();
    match spectrum {
        Spectrum::PiersonMoskowitz => pm,
        Spectrum::Jonswap => {
            let sigma = if omega <= wp { 0.07 } else { 0.09 };
            let r = (-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
            (1.0 - 0.287 * gamma.ln()) * pm * gamma.powf(r)
        }
    }
}

/// Parameters of the wave model (validated by [`WaveSpec::validate`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// Whether the waves act.
    pub enabled: bool,
    /// Significant wave height H_s (m, ≥ 0; 0 gives no waves).
    pub hs: f64,
    /// Peak period T_p (s, > 0).
    pub tp: f64,
    /// Spectrum family.
    pub spectrum: Spectrum,
    /// JONSWAP peak enhancement γ (in [1, 7]; 3.3 is the JONSWAP mean).
    pub gamma: f64,
    /// Number of components M (≥ 1).
    pub components: usize,
    /// Lower band edge as a multiple of ω_p (> 0).
    pub band_low: f64,
    /// Upper band edge as a multiple of ω_p (> band_low).
    pub band_high: f64,
    /// Frequency jitter as a fraction of Δω (in [0, 0.5)).
    pub jitter: f64,
    /// Direction the waves travel toward, β_w (rad, NED).
    pub direction: f64,
    /// Multiply each slope by e^{−k_i z} at depth z (a submerged body sees decayed waves).
    pub depth_attenuation: bool,
    /// Phase model.
    pub phase: WavePhase,
    /// U₀ of [`WavePhase::Encounter`] (m/s).
    pub encounter_speed: f64,
    /// ψ₀ of [`WavePhase::Encounter`] (rad).
    pub encounter_heading: f64,
    /// Gain on the loads (≥ 0; 1 = paper eq. (4) as is), for robustness sweeps.
    pub gain: f64,
}

impl WaveSpec {
    /// Checks every value; `prefix` is the TOML path of the table.
    pub fn validate(&self, prefix: &str) -> Result<(), DisturbanceError> {
        check::non_negative(prefix, "hs", self.hs)?;
        check::positive(prefix, "tp", self.tp)?;
        check::within(prefix, "gamma", self.gamma, 1.0, 7.0)?;
        if self.components == 0 || self.components > MAX_COMPONENTS {
            return Err(DisturbanceError::invalid(
                format!("{prefix}.components"),
                self.components as f64,
                format!("in [1, {MAX_COMPONENTS}]"),
            ));
        }
        check::positive(prefix, "band_low", self.band_low)?;
        check::positive(prefix, "band_high", self.band_high)?;
        check::ordered(
            prefix,
            "band_low",
            self.band_low,
            "band_high",
            self.band_high,
            true,
        )?;
        check::within_open(prefix, "jitter", self.jitter, 0.0, 0.5)?;
        check::finite(prefix, "direction", self.direction)?;
        check::non_negative(prefix, "encounter_speed", self.encounter_speed)?;
        check::finite(prefix, "encounter_heading", self.encounter_heading)?;
        check::non_negative(prefix, "gain", self.gain)?;
        Ok(())
    }

    /// Peak frequency ω_p = 2π/T_p (rad/s).
    pub fn peak_frequency(&self) -> f64 {
        TAU / self.tp
    }

    /// ∫ S dω over one bin [a, b] (composite Simpson, 32 intervals): the variance the
    /// component carries. Using the bin's integral rather than S(ω_i) Δω makes Σ A_i²/2
    /// equal the spectrum's area on the band whatever the jitter, so the sampled sea keeps
    /// its H_s (up to the band truncation) even with few components on a peaked spectrum.
    pub fn bin_energy(&self, a: f64, b: f64) -> f64 {
        const N: usize = 32;
        let h = (b - a) / N as f64;
        let s = |w: f64| spectral_density(self.spectrum, self.hs, self.tp, self.gamma, w);
        let mut sum = s(a) + s(b);
        for j in 1..N {
            sum += s(a + j as f64 * h) * if j % 2 == 1 { 4.0 } else { 2.0 };
        }
        sum * h / 3.0
    }

    /// Draws the components from `rng` (the waves' own stream) and precomputes the load
    /// factors for a body of breadth `b`, length `l`, draft `draft` in water of density `rho`
    /// under gravity `g`. The settings must be valid.
    pub fn realise<R: Rng>(
        &self,
        b: f64,
        l: f64,
        draft: f64,
        rho: f64,
        g: f64,
        rng: &mut R,
    ) -> Waves {
        let m = self.components;
        let wp = self.peak_frequency();
        let (lo, hi) = (self.band_low * wp, self.band_high * wp);
        let dw = (hi - lo) / m as f64;
        let padded = m.div_ceil(LANES) * LANES;
        let mut omega = vec![0.0; padded];
        let mut k = vec![0.0; padded];
        let mut amp = vec![0.0; padded];
        let mut phase = vec![0.0; padded];
        for i in 0..m {
            // Jitter then phase, component by component: the order is part of the realisation.
            let u: f64 = rng.random();
            let w = lo + (i as f64 + 0.5) * dw + (2.0 * u - 1.0) * self.jitter * dw;
            omega[i] = w;
            k[i] = w * w / g;
            let bin = lo + i as f64 * dw;
            amp[i] = (2.0 * self.bin_energy(bin, bin + dw)).sqrt();
            phase[i] = rng.random::<f64>() * TAU;
        }
        let (sb, cb) = self.direction.sin_cos();
        // Per-lane constants of ϑ_i = w_i t − kx_i ξ + φ_i.
        let (w_t, k_x): (Vec<f64>, Vec<f64>) = match self.phase {
            WavePhase::Position => (omega.clone(), k.clone()),
            WavePhase::Encounter => {
                let chi0 = self.direction - self.encounter_heading;
                let we = omega
                    .iter()
                    .map(|&w| (w - w * w * self.encounter_speed * chi0.cos() / g).abs())
                    .collect();
                (we, vec![0.0; padded])
            }
        };
        let slope_amp: Vec<f64> = amp.iter().zip(&k).map(|(a, k)| a * k).collect();
        let lanes = (0..padded / LANES)
            .map(|c| {
                let r = c * LANES..(c + 1) * LANES;
                let lane = |v: &[f64]| -> [f64; LANES] { v[r.clone()].try_into().expect("lane") };
                Lane {
                    w: lane(&w_t),
                    kx: lane(&k_x),
                    phase: lane(&phase),
                    slope_amp: lane(&slope_amp),
                    neg_k_log2e: lane(&k).map(|k| -(k * LOG2_E)),
                }
            })
            .collect();
        Waves {
            components: m,
            omega: omega[..m].to_vec(),
            k: k[..m].to_vec(),
            amp: amp[..m].to_vec(),
            phase: phase[..m].to_vec(),
            dw,
            lanes,
            max_w: w_t.iter().fold(0.0, |m, w| m.max(w.abs())),
            max_kx: k_x.iter().fold(0.0, |m, k| m.max(k.abs())),
            max_k_log2e: k.iter().fold(0.0, |m, k| m.max(k * LOG2_E)),
            cos_dir: cb,
            sin_dir: sb,
            force_xy: self.gain * rho * g * b * l * draft,
            force_n: self.gain * rho * g * b * l * (l * l - b * b) / 24.0,
            depth_attenuation: self.depth_attenuation,
        }
    }
}

/// Components per [`Lane`]: one SSE2 register per constant. Two (rather than four) keeps the
/// loop body's live values in the 16 registers (no spills) and wastes no padding for an even
/// M; an odd M gets one zero-amplitude padding component.
const LANES: usize = 2;

/// [`LANES`] components' constants, laid out for straight-line (SIMD) evaluation; 16-byte
/// aligned so the packed loads can be folded into the arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(16))]
struct Lane {
    w: [f64; LANES],
    kx: [f64; LANES],
    phase: [f64; LANES],
    slope_amp: [f64; LANES],
    /// −k_i·log₂e, for e^{−k_i z} = 2^{−k_i log₂e · z}.
    neg_k_log2e: [f64; LANES],
}

impl Lane {
    /// σ_j / e^{−k_j z} = A_j k_j sin ϑ_j, ϑ_j = w_j t − kx_j ξ + φ_j (the reference's
    /// expression for ϑ, evaluated in the same order), for every run in the lanes of `xi`.
    #[inline(always)]
    fn slopes<T: Real>(&self, t: f64, xi: T) -> [T; LANES] {
        let mut a = [T::zero(); LANES];
        for j in 0..LANES {
            a[j] = T::splat(self.w[j] * t) - T::splat(self.kx[j]) * xi + T::splat(self.phase[j]);
        }
        let sn = T::sin_array(a);
        let mut s = [T::zero(); LANES];
        for j in 0..LANES {
            s[j] = T::splat(self.slope_amp[j]) * sn[j];
        }
        s
    }

    /// e^{−k_j depth}, 0 ≤ depth and k_j log₂e · depth ≤ 1020 (checked by the caller).
    #[inline(always)]
    fn attenuation<T: Real>(&self, depth: T) -> [T; LANES] {
        let mut u = [T::zero(); LANES];
        for j in 0..LANES {
            u[j] = T::splat(self.neg_k_log2e[j]) * depth;
        }
        T::exp2_neg_array(u)
    }
}

/// A realised wave field and its load model (paper eqs. (4)–(5)), a function of (t, position,
/// heading).
#[derive(Debug, Clone, PartialEq)]
pub struct Waves {
    components: usize,
    omega: Vec<f64>,
    k: Vec<f64>,
    amp: Vec<f64>,
    phase: Vec<f64>,
    dw: f64,
    lanes: Vec<Lane>,
    /// max_i |w_i| and max_i |kx_i|, for the per-call bound on the phases.
    max_w: f64,
    max_kx: f64,
    /// max_i k_i log₂e, for the per-call range check of the attenuation.
    max_k_log2e: f64,
    cos_dir: f64,
    sin_dir: f64,
    force_xy: f64,
    force_n: f64,
    depth_attenuation: bool,
}

impl Waves {
    /// Number of components M.
    pub fn len(&self) -> usize {
        self.components
    }

    /// `true` if there are no components (never, for validated settings).
    pub fn is_empty(&self) -> bool {
        self.components == 0
    }

    /// Component frequencies ω_i (rad/s).
    pub fn frequencies(&self) -> &[f64] {
        &self.omega
    }

    /// Wave numbers k_i = ω_i²/g = 2π/λ_i (rad/m).
    pub fn wavenumbers(&self) -> &[f64] {
        &self.k
    }

    /// Amplitudes A_i = √(2 ∫_bin S dω) (m).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amp
    }

    /// Random phases φ_i (rad).
    pub fn phases(&self) -> &[f64] {
        &self.phase
    }

    /// Bin width Δω (rad/s).
    pub fn bin_width(&self) -> f64 {
        self.dw
    }

    /// Surface elevation ζ(t, x, y) = Σ A_i cos(ω_i t − k_i ξ + φ_i), ξ = x cos β_w + y sin β_w
    /// (m, positive up), the field whose slopes drive paper eq. (5).
    pub fn elevation(&self, t: f64, x: f64, y: f64) -> f64 {
        let xi = x * self.cos_dir + y * self.sin_dir;
        (0..self.components)
            .map(|i| self.amp[i] * (self.omega[i] * t - self.k[i] * xi + self.phase[i]).cos())
            .sum()
    }

    /// The sums Σσ_i and Σσ_i² of paper eq. (4) at time t for a body at NED (x, y, depth z),
    /// for every run in the lanes of (x, y, z) (`f64`: one run; the same operations in each
    /// lane). The components run in pairs ([`LANES`]) within each run's lane.
    #[inline(always)]
    fn slope_sums<T: Real>(&self, t: f64, x: T, y: T, z: T) -> (T, T) {
        let xi = x * T::splat(self.cos_dir) + y * T::splat(self.sin_dir);
        // The fast kernels' ranges, checked once per call: every phase |ϑ_i| ≤ max|w| |t| +
        // max|kx| |ξ| + 2π within the sine's, and with attenuation k_i log₂e · depth ≤ 1020
        // (deeper than ~240 m for the paper's sea). Both are false for NaN input.
        let sin_ok = (T::splat(t.abs() * self.max_w) + xi.abs() * T::splat(self.max_kx))
            .le(T::splat(SIN_LANES_ARG_MAX - TAU));
        let in_range = if self.depth_attenuation {
            sin_ok & (z * T::splat(self.max_k_log2e)).le(T::splat(-EXP2_ARG_MIN))
        } else {
            sin_ok
        };
        if !in_range.all() {
            // A lane out of range (or NaN) takes the plain evaluation, each lane on its own.
            let mut s = (T::zero(), T::zero());
            for i in 0..T::LANES {
                let (a, b) = if in_range.lane(i) {
                    self.slope_sums(t, x.lane(i), y.lane(i), z.lane(i))
                } else {
                    self.slope_sums_std(t, xi.lane(i), z.lane(i))
                };
                s.0.set_lane(i, a);
                s.1.set_lane(i, b);
            }
            return s;
        }
        let mut s1 = [T::zero(); LANES];
        let mut s2 = [T::zero(); LANES];
        if self.depth_attenuation {
            let depth = z.max(T::zero());
            for lane in &self.lanes {
                let sl = lane.slopes(t, xi);
                let e = lane.attenuation(depth);
                for j in 0..LANES {
                    let s = sl[j] * e[j];
                    s1[j] += s;
                    s2[j] += s * s;
                }
            }
        } else {
            for lane in &self.lanes {
                let sl = lane.slopes(t, xi);
                for j in 0..LANES {
                    s1[j] += sl[j];
                    s2[j] += sl[j] * sl[j];
                }
            }
        }
        // `Iterator::sum` of the partial sums: a fold from −0.
        let sum = |v: [T; LANES]| v.into_iter().fold(T::splat(-0.0), |a, b| a + b);
        (sum(s1), sum(s2))
    }

    /// [`Waves::slope_sums`] with `f64::sin`/`f64::exp`, for phases beyond the fast kernel's
    /// range (or NaN input): the straightforward evaluation of paper eq. (5).
    #[cold]
    #[inline(never)]
    fn slope_sums_std(&self, t: f64, xi: f64, z: f64) -> (f64, f64) {
        let (mut s1, mut s2) = (0.0, 0.0);
        for lane in &self.lanes {
            for j in 0..LANES {
                let arg = lane.w[j] * t - lane.kx[j] * xi + lane.phase[j];
                let mut s = lane.slope_amp[j] * arg.sin();
                if self.depth_attenuation {
                    s *= (lane.neg_k_log2e[j] * z.max(0.0)).exp2();
                }
                s1 += s;
                s2 += s * s;
            }
        }
        (s1, s2)
    }

    /// Wave slope Σσ_i (rad) felt by the vehicle (paper eq. (5), with attenuation if enabled).
    pub fn slope(&self, t: f64, vehicle: &VehicleSnapshot) -> f64 {
        let p = &vehicle.position;
        self.slope_sums(t, p.x, p.y, p.z).0
    }

    /// The body-frame load [X_w, Y_w, 0, 0, 0, N_w] of paper eq. (4).
    #[inline(always)]
    pub fn force(&self, t: f64, vehicle: &VehicleSnapshot) -> Tau {
        self.force_lanes(t, vehicle)
    }

    /// [`Waves::force`] of every run in the lanes of `vehicle` (`f64`: one run, the same
    /// code; `F64x4`: four, each lane bit for bit its own [`Waves::force`]).
    #[inline(always)]
    pub fn force_lanes<T: Real>(&self, t: f64, vehicle: &VehicleSnapshot<T>) -> SVector<T, 6> {
        let p = &vehicle.position;
        let (s1, s2) = self.slope_sums(t, p.x, p.y, p.z);
        // Heading from R: (R₀₀, R₁₀) = cos θ (cos ψ, sin ψ); straight up or down (cos θ = 0)
        // the heading is undefined and ψ = 0 is used.
        let r = &vehicle.rotation;
        let (c, s) = (r[(0, 0)], r[(1, 0)]);
        let h2 = c * c + s * s;
        let level = h2.gt(T::splat(1e-24));
        let inv = T::one() / h2.sqrt();
        let cpsi = T::select(level, c * inv, T::one());
        let spsi = T::select(level, s * inv, T::zero());
        // χ_e = β_w − ψ.
        let (cd, sd) = (T::splat(self.cos_dir), T::splat(self.sin_dir));
        let cchi = cd * cpsi + sd * spsi;
        let schi = sd * cpsi - cd * spsi;
        let zero = T::zero();
        SVector::<T, 6>::new(
            T::splat(self.force_xy) * cchi * s1,
            T::splat(-self.force_xy) * schi * s1,
            zero,
            zero,
            zero,
            T::splat(self.force_n * 2.0) * schi * cchi * s2,
        )
    }
}

impl Disturbance for Waves {
    #[inline(always)]
    fn environment(&self, t: f64, vehicle: &VehicleSnapshot) -> Environment {
        Environment {
            force: self.force(t, vehicle),
            ..Environment::CALM
        }
    }
}
