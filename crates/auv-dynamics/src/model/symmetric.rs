//! The fused force kernel for laterally symmetric vehicles: Prestero's sums with the
//! rigid-body terms merged into the hydrodynamic coefficients, and M_s⁻¹ as two 3×3 blocks.
//!
//! A fast path only: [`Remus::body_acceleration_explicit`] is the model as documented, and
//! the tests below pin this kernel to it (to 1e-12 of the acceleration's scale, with and
//! without a current, for both kinds of input).

use super::{BodyCurrent, Remus, body_current};
use crate::RemusParams;
use auv_core::{Environment, Mat6};
use auvlab_simd::Real;
use nalgebra::{Matrix3, SVector, Vector3};

/// Prestero's force sums regrouped for a vehicle with x_g = y_g = 0 and no products of
/// inertia (every torpedo-shaped AUV, REMUS among them): the rigid-body Coriolis terms merge
/// into the hydrodynamic coefficients exactly as in Prestero's own sums (for example
/// (X_wq − m) wq), and M_s splits into a longitudinal block {u, w, q} and a lateral block
/// {v, p, r}, so M_s⁻¹ is two 3×3 blocks. Equal to the explicit sums to rounding (tested).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct SymmetricKernel {
    /// M_s⁻¹ restricted to (u, w, q) × (X, Z, M).
    lon_inv: Matrix3<f64>,
    /// M_s⁻¹ restricted to (v, p, r) × (Y, K, N).
    lat_inv: Matrix3<f64>,
    c: MergedCoefficients,
}

/// Merged coefficients (names: force row, then monomial).
#[derive(Debug, Clone, PartialEq)]
struct MergedCoefficients {
    x_wq: f64,
    x_vr: f64,
    x_pr: f64,
    y_wp: f64,
    y_ur: f64,
    y_qr: f64,
    z_uq: f64,
    z_vp: f64,
    z_pp_qq: f64,
    k_qr: f64,
    k_wp_ur: f64,
    m_rp: f64,
    m_vr_wq: f64,
    n_pq: f64,
}

impl SymmetricKernel {
    /// The kernel for a vehicle laterally symmetric in mass: x_g = y_g = 0, no products of
    /// inertia, and M_s (`m_s`) exactly block-decoupled between {u, w, q} and {v, p, r};
    /// `None` otherwise.
    pub(super) fn new(p: &RemusParams, m_s: &Mat6) -> Option<Self> {
        if p.xg != 0.0 || p.yg != 0.0 || p.ixy != 0.0 || p.ixz != 0.0 || p.iyz != 0.0 {
            return None;
        }
        const LON: [usize; 3] = [0, 2, 4];
        const LAT: [usize; 3] = [1, 3, 5];
        for &i in &LON {
            for &j in &LAT {
                if m_s[(i, j)] != 0.0 || m_s[(j, i)] != 0.0 {
                    return None;
                }
            }
        }
        let block = |idx: [usize; 3]| Matrix3::from_fn(|i, j| m_s[(idx[i], idx[j])]);
        let lon_inv = block(LON).try_inverse()?;
        let lat_inv = block(LAT).try_inverse()?;
        let m = p.mass;
        let zg = p.zg;
        Some(Self {
            lon_inv,
            lat_inv,
            c: MergedCoefficients {
                x_wq: p.xwq - m,
                x_vr: p.xvr + m,
                x_pr: -m * zg,
                y_wp: p.ywp + m,
                y_ur: p.yur - m,
                y_qr: -m * zg,
                z_uq: p.zuq + m,
                z_vp: p.zvp - m,
                z_pp_qq: m * zg,
                k_qr: -(p.izz - p.iyy),
                k_wp_ur: -m * zg,
                m_rp: p.mrp - (p.ixx - p.izz),
                m_vr_wq: m * zg,
                n_pq: p.npq - (p.iyy - p.ixx),
            },
        })
    }

    /// ν̇ at zero current: Prestero's sums as he writes them (section 7a of his parameter
    /// notes) at velocity `nu` with every state-independent force in `tau`, then the two
    /// 3×3 blocks of M_s⁻¹. `env.acceleration` is the caller's to add. Generic over the lane
    /// type (`f64`, or four runs in `auvlab_simd::F64x4`: the same operations in each lane).
    #[inline(always)]
    pub(super) fn acceleration<T: Real>(
        &self,
        model: &Remus,
        nu: &SVector<T, 6>,
        gb: &Vector3<T>,
        tau: &SVector<T, 6>,
    ) -> SVector<T, 6> {
        let p = &model.params;
        let c = &self.c;
        let k = T::splat;
        let (u, v, w, pp, q, r) = (nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]);
        let hs = model.restoring(gb);
        let x = hs[0]
            + k(p.xuu) * u.abs() * u
            + k(c.x_wq) * w * q
            + k(p.xqq) * q * q
            + k(c.x_vr) * v * r
            + k(p.xrr) * r * r
            + k(c.x_pr) * pp * r
            + tau[0];
        let y = hs[1]
            + k(p.yvv) * v.abs() * v
            + k(p.yrr) * r.abs() * r
            + k(p.yuv) * u * v
            + k(c.y_wp) * w * pp
            + k(c.y_ur) * u * r
            + k(p.ypq) * pp * q
            + k(c.y_qr) * q * r
            + tau[1];
        let z = hs[2]
            + k(p.zww) * w.abs() * w
            + k(p.zqq) * q.abs() * q
            + k(p.zuw) * u * w
            + k(c.z_uq) * u * q
            + k(c.z_vp) * v * pp
            + k(p.zrp) * r * pp
            + k(c.z_pp_qq) * (pp * pp + q * q)
            + tau[2];
        let kk = hs[3]
            + k(p.kpp) * pp.abs() * pp
            + k(c.k_qr) * q * r
            + k(c.k_wp_ur) * (w * pp - u * r)
            + tau[3];
        let mm = hs[4]
            + k(p.mww) * w.abs() * w
            + k(p.mqq) * q.abs() * q
            + k(p.muq) * u * q
            + k(p.mvp) * v * pp
            + k(c.m_rp) * r * pp
            + k(c.m_vr_wq) * (v * r - w * q)
            + k(p.muw) * u * w
            + tau[4];
        let nn = hs[5]
            + k(p.nvv) * v.abs() * v
            + k(p.nrr) * r.abs() * r
            + k(p.nuv) * u * v
            + k(p.nur) * u * r
            + k(p.nwp) * w * pp
            + k(c.n_pq) * pp * q
            + tau[5];
        let lon = self.lon_inv.map(T::splat) * Vector3::new(x, z, mm);
        let lat = self.lat_inv.map(T::splat) * Vector3::new(y, kk, nn);
        SVector::<T, 6>::new(lon.x, lat.x, lon.y, lat.y, lon.z, lat.z)
    }

    /// ν̇ under a current, `env.acceleration` included (`tau` = every state-independent
    /// force: control + external). The merged sums are evaluated at the relative velocity
    /// ν_r = ν − ν_c; since the rigid-body Coriolis terms are linear in the linear velocity
    /// for a given ω, C_RB(ν)ν − C_RB(ν_r)ν_r = [m ω × ν_c; m r_g × (ω × ν_c)], which is added
    /// back with the added-mass term M_A ν̇_c (ν̇_c = Rᵀ v̇_c − ω × ν_c, only its linear part
    /// is non-zero). Equal to [`Remus::body_acceleration_explicit`] to rounding (tested).
    /// Generic over the lane type, as [`SymmetricKernel::acceleration`].
    #[inline(always)]
    pub(super) fn current_acceleration<T: Real>(
        &self,
        model: &Remus,
        nu: &SVector<T, 6>,
        rot: &Matrix3<T>,
        tau: &SVector<T, 6>,
        env: &Environment<T>,
    ) -> SVector<T, 6> {
        let p = &model.params;
        let k = T::splat;
        let gb = Vector3::new(rot[(2, 0)], rot[(2, 1)], rot[(2, 2)]);
        let BodyCurrent {
            nu_r,
            nuc_dot,
            w_cross_nuc: wxc,
        } = body_current(nu, rot, env);
        let m = p.mass;
        // −C_RB(ν)ν + C_RB(ν_r)ν_r: force −m ω×ν_c, moment −m r_g×(ω×ν_c), r_g = (0, 0, z_g).
        let zg = p.zg;
        let f = -wxc * k(m);
        let mo = Vector3::new(k(zg) * wxc.y, k(-zg) * wxc.x, T::zero()) * k(m);
        // M_A [ν̇_c; 0] with Prestero's added-mass pattern (see `Remus::new`).
        let (a, b, c) = (nuc_dot.x, nuc_dot.y, nuc_dot.z);
        let extra = SVector::<T, 6>::new(
            f.x - k(p.xudot) * a,
            f.y - k(p.yvdot) * b,
            f.z - k(p.zwdot) * c,
            mo.x,
            mo.y - k(p.mwdot) * c,
            k(-p.nvdot) * b,
        );
        self.acceleration(model, &nu_r, &gb, &(tau + extra)) + env.acceleration
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::rotation_zyx;
    use auv_core::ControlInput;
    use auv_core::{Mat3, Nu, Tau, Vec3};
    use auvlab_fastmath::accuracy::Sampler;
    use proptest::prelude::*;

    /// A random state, attitude, force and environment (with a current) from `rng`.
    fn draw(rng: &mut Sampler) -> (Nu, Mat3, Tau, Environment) {
        let nu = Nu::from_fn(|i, _| 2.0 * rng.signed_unit() * if i < 3 { 1.0 } else { 0.7 });
        let rot = rotation_zyx(
            1.4 * rng.signed_unit(),
            1.4 * rng.signed_unit(),
            3.0 * rng.signed_unit(),
        );
        let tau = Tau::from_fn(|_, _| 100.0 * rng.signed_unit());
        let env = Environment {
            force: Tau::from_fn(|_, _| 20.0 * rng.signed_unit()),
            acceleration: Nu::from_fn(|_, _| 0.1 * rng.signed_unit()),
            current: Vec3::from_fn(|_, _| 0.5 * rng.signed_unit()),
            current_rate: Vec3::from_fn(|_, _| 0.05 * rng.signed_unit()),
        };
        (nu, rot, tau, env)
    }

    /// The fused kernel under a current, and the pre-summed forcing entry point, equal the
    /// explicit force sums to rounding; at zero current both entry points give the same bits.
    #[test]
    fn fused_current_kernel_equals_explicit_sums() {
        let model = Remus::prestero();
        assert!(model.uses_symmetric_kernel());
        let mut rng = Sampler::new(0x0ddb_1a5e);
        for _ in 0..2000 {
            let (nu, rot, tau, env) = draw(&mut rng);
            let input = ControlInput::Generalized(tau);
            let slow = model.body_acceleration_explicit(&nu, &rot, &input, &env);
            let fast = model.body_acceleration(&nu, &rot, &input, &env);
            let forced = model.body_acceleration_forced(&nu, &rot, &(tau + env.force), &env);
            let scale = slow.amax().max(1.0);
            assert!(
                (fast - slow).amax() <= 1e-12 * scale,
                "{fast:?} vs {slow:?}"
            );
            assert!(
                (forced - slow).amax() <= 1e-12 * scale,
                "{forced:?} vs {slow:?}"
            );
            let calm = Environment {
                current: Vec3::zeros(),
                current_rate: Vec3::zeros(),
                ..env
            };
            let a = model.body_acceleration(&nu, &rot, &input, &calm);
            let b = model.body_acceleration_forced(&nu, &rot, &(tau + calm.force), &calm);
            assert_eq!(a, b);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// The fused zero-current kernel equals the explicit force sums to rounding.
        #[test]
        fn fused_kernel_equals_explicit_sums(
            nu in proptest::array::uniform6(-2.0f64..2.0),
            ang in proptest::array::uniform3(-1.4f64..1.4),
            tau in proptest::array::uniform6(-100.0f64..100.0),
            fins in proptest::array::uniform2(-0.3f64..0.3),
        ) {
            let model = Remus::prestero();
            prop_assert!(model.uses_symmetric_kernel());
            let nu = Nu::from_row_slice(&nu);
            let rot = rotation_zyx(ang[0], ang[1] * 2.0, ang[2] * 2.0);
            let calm = Environment::CALM;
            let tau = Tau::from_row_slice(&tau);
            for input in [ControlInput::Generalized(tau), model.actuators(fins[0], fins[1])] {
                let fast = model.body_acceleration(&nu, &rot, &input, &calm);
                let slow = model.body_acceleration_explicit(&nu, &rot, &input, &calm);
                let scale = slow.amax().max(1.0);
                prop_assert!((fast - slow).amax() <= 1e-12 * scale, "{fast:?} vs {slow:?}");
            }
        }
    }

    /// A vehicle with x_g ≠ 0 has no fused kernel: the dispatcher's general branches equal
    /// the explicit sums (bit for bit for a control input at zero current, the same
    /// expression; to rounding for a pre-summed force, summed in another order).
    #[test]
    fn asymmetric_vehicle_takes_the_general_path() {
        let mut p = RemusParams::prestero();
        p.xg = 0.01;
        let model = Remus::new(p).unwrap();
        assert!(!model.uses_symmetric_kernel());
        let nu = Nu::new(1.4, 0.1, -0.05, 0.2, -0.1, 0.15);
        let rot = rotation_zyx(0.1, -0.2, 0.3);
        let input = model.actuators(-0.1, 0.05);
        let calm = Environment::CALM;
        let a = model.body_acceleration(&nu, &rot, &input, &calm);
        let b = model.body_acceleration_explicit(&nu, &rot, &input, &calm);
        assert_eq!(a, b);
        // ... and x_g changes the answer (the rigid-body terms are general).
        let c = Remus::prestero().body_acceleration(&nu, &rot, &input, &calm);
        assert!((a - c).amax() > 1e-6);
        let mut rng = Sampler::new(17);
        for _ in 0..200 {
            let (nu, rot, tau, env) = draw(&mut rng);
            let input = ControlInput::Generalized(tau);
            for env in [
                env,
                Environment {
                    current: Vec3::zeros(),
                    current_rate: Vec3::zeros(),
                    ..env
                },
            ] {
                let slow = model.body_acceleration_explicit(&nu, &rot, &input, &env);
                let fast = model.body_acceleration(&nu, &rot, &input, &env);
                let forced = model.body_acceleration_forced(&nu, &rot, &(tau + env.force), &env);
                let scale = slow.amax().max(1.0);
                assert!(
                    (fast - slow).amax() <= 1e-12 * scale,
                    "{fast:?} vs {slow:?}"
                );
                assert!(
                    (forced - slow).amax() <= 1e-12 * scale,
                    "{forced:?} vs {slow:?}"
                );
            }
        }
    }
}
