//! [`Real`], the lane type of the simulation code, for `f64` (one lane) and [`F64x4`]
//! (re-exported by `auvlab-simd` beside its run-time dispatch).

// Lane-wise index loops are deliberate: they are what the vectoriser packs.
#![allow(clippy::needless_range_loop)]

use std::fmt::Debug;
use std::ops::{
    Add, AddAssign, BitAnd, BitOr, Div, DivAssign, Mul, MulAssign, Neg, Not, Sub, SubAssign,
};

/// `[f(0), f(1), f(2), f(3)]` written out: `array::map` and `array::from_fn` are not always
/// inlined, and a call in a lane operation would leave the AVX2 build (and the vector
/// registers) at every operation.
macro_rules! four {
    (|$i:ident| $e:expr) => {{
        let f = |$i: usize| $e;
        [f(0), f(1), f(2), f(3)]
    }};
}

/// The scalar of code written once for one run (`f64`) and for several runs in lanes
/// ([`F64x4`]).
///
/// Every operation is applied lane by lane and computes in each lane exactly what the same
/// operation computes on `f64`: arithmetic operators, [`Real::abs`], [`Real::sqrt`] (IEEE,
/// correctly rounded), [`Real::min`], [`Real::max`], [`Real::clamp`], [`Real::round`] and
/// [`Real::signum`] with `f64`'s semantics (NaN included). A branch on a value becomes a
/// comparison giving a [`Mask`] and a [`Real::select`]; a library function is called lane by
/// lane with [`Real::map`]. `num_traits::{Zero, One}` let nalgebra's static matrices use the
/// type as their scalar.
pub trait Real:
    Copy
    + Debug
    + PartialEq
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + num_traits::Zero
    + num_traits::One
{
    /// The number of lanes.
    const LANES: usize;
    /// One `bool` per lane.
    type Mask: Mask;
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// Lane `i` is `f(i)`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `i` (`i < LANES`).
    fn lane(self, i: usize) -> f64;
    /// Sets lane `i` (`i < LANES`) to `v`.
    fn set_lane(&mut self, i: usize, v: f64);
    /// `f` applied to every lane (a library function, called lane by lane).
    fn map(self, f: impl FnMut(f64) -> f64) -> Self;
    /// |x| (`f64::abs`).
    fn abs(self) -> Self;
    /// √x (`f64::sqrt`).
    fn sqrt(self) -> Self;
    /// `f64::min` lane by lane (the other operand where one is NaN).
    fn min(self, other: Self) -> Self;
    /// `f64::max` lane by lane (the other operand where one is NaN).
    fn max(self, other: Self) -> Self;
    /// `f64::clamp(lo, hi)` lane by lane (`lo <= hi`; NaN stays NaN).
    fn clamp(self, lo: f64, hi: f64) -> Self;
    /// `f64::round` lane by lane (half away from zero).
    fn round(self) -> Self;
    /// `f64::signum` lane by lane.
    fn signum(self) -> Self;
    /// `self < other`.
    fn lt(self, other: Self) -> Self::Mask;
    /// `self <= other`.
    fn le(self, other: Self) -> Self::Mask;
    /// `self > other`.
    fn gt(self, other: Self) -> Self::Mask;
    /// `self >= other`.
    fn ge(self, other: Self) -> Self::Mask;
    /// `self == other` (IEEE: `+0 == −0`, NaN equals nothing).
    fn eq(self, other: Self) -> Self::Mask;
    /// `f64::is_finite` lane by lane.
    fn is_finite(self) -> Self::Mask;
    /// `f64::is_nan` lane by lane.
    fn is_nan(self) -> Self::Mask;
    /// `a` where `mask`, `b` elsewhere.
    fn select(mask: Self::Mask, a: Self, b: Self) -> Self;
    /// `crate::sin_lanes` of every lane of every element (|x| ≤
    /// `SIN_LANES_ARG_MAX`): for `f64` the kernel over the array itself (the elements in SSE2
    /// pairs), for [`F64x4`] over each element's four lanes. The kernel's result depends only
    /// on its argument, so every lane gets the bits the one-run array gets.
    fn sin_array<const N: usize>(x: [Self; N]) -> [Self; N];
    /// `crate::exp2_neg_lanes` of every lane of every element (u ≤ 0, ≥
    /// `EXP2_ARG_MIN`), as [`Real::sin_array`].
    fn exp2_neg_array<const N: usize>(u: [Self; N]) -> [Self; N];
    /// 2ⁿ from the rounding sum t = y + 1.5·2⁵² of an integer n ∈ [−1022, 1023] (its low bits
    /// hold n): `f64::from_bits((t.to_bits() << 52) + 0x3ff0_0000_0000_0000)` lane by lane,
    /// the scaling step of the exponentials.
    fn pow2_of_rounding_sum(t: Self) -> Self;
    /// Whether bit `bit` (0 = least significant) of each lane's IEEE representation is set:
    /// the quadrant bits of a rounding sum, for the sine and cosine.
    fn bit_set(self, bit: u32) -> Self::Mask;
}

/// One `bool` per lane of a [`Real`].
pub trait Mask:
    Copy + Debug + PartialEq + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self>
{
    /// Every lane `b`.
    fn splat(b: bool) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> bool;
    /// Whether every lane is set.
    fn all(self) -> bool;
    /// Whether any lane is set.
    fn any(self) -> bool;
}

impl Mask for bool {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        b
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> bool {
        self
    }
    #[inline(always)]
    fn all(self) -> bool {
        self
    }
    #[inline(always)]
    fn any(self) -> bool {
        self
    }
}

impl Real for f64 {
    const LANES: usize = 1;
    type Mask = bool;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        f(0)
    }
    #[inline(always)]
    fn lane(self, _i: usize) -> f64 {
        self
    }
    #[inline(always)]
    fn set_lane(&mut self, _i: usize, v: f64) {
        *self = v;
    }
    #[inline(always)]
    fn map(self, mut f: impl FnMut(f64) -> f64) -> Self {
        f(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64::min(self, other)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64::max(self, other)
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        f64::clamp(self, lo, hi)
    }
    #[inline(always)]
    fn round(self) -> Self {
        f64::round(self)
    }
    #[inline(always)]
    fn signum(self) -> Self {
        f64::signum(self)
    }
    #[inline(always)]
    fn lt(self, other: Self) -> bool {
        self < other
    }
    #[inline(always)]
    fn le(self, other: Self) -> bool {
        self <= other
    }
    #[inline(always)]
    fn gt(self, other: Self) -> bool {
        self > other
    }
    #[inline(always)]
    fn ge(self, other: Self) -> bool {
        self >= other
    }
    #[inline(always)]
    fn eq(self, other: Self) -> bool {
        self == other
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }
    #[inline(always)]
    fn select(mask: bool, a: Self, b: Self) -> Self {
        if mask { a } else { b }
    }
    #[inline(always)]
    fn sin_array<const N: usize>(x: [Self; N]) -> [Self; N] {
        crate::sin_lanes(x)
    }
    #[inline(always)]
    fn exp2_neg_array<const N: usize>(u: [Self; N]) -> [Self; N] {
        crate::exp2_neg_lanes(u)
    }
    #[inline(always)]
    fn pow2_of_rounding_sum(t: Self) -> Self {
        f64::from_bits((t.to_bits() << 52).wrapping_add(EXPONENT_BIAS))
    }
    #[inline(always)]
    fn bit_set(self, bit: u32) -> bool {
        (self.to_bits() >> bit) & 1 != 0
    }
}

/// The bit pattern of 1.0: the exponent bias in place.
const EXPONENT_BIAS: u64 = 0x3ff0_0000_0000_0000;

/// Four `f64` lanes: four independent runs of the same code (module docs of the crate).
/// 32-byte aligned, so that an AVX2 build loads and stores it whole.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; 4]);

/// The [`Mask`] of [`F64x4`]: per lane all ones (set) or all zeros, the form a vector
/// comparison gives and a blend takes (a `[bool; 4]` would go through byte registers at
/// every select).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Mask4([u64; 4]);

impl Mask4 {
    /// The mask with lane i set where `lanes[i]`.
    #[inline(always)]
    pub fn new(lanes: [bool; 4]) -> Self {
        Mask4(four!(|i| if lanes[i] { u64::MAX } else { 0 }))
    }
}

macro_rules! lanewise_binary {
    ($($tr:ident $f:ident $tra:ident $fa:ident $op:tt),*) => {$(
        impl $tr for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $f(self, o: F64x4) -> F64x4 {
                let (a, b) = (self.0, o.0);
                F64x4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
        impl $tra for F64x4 {
            #[inline(always)]
            fn $fa(&mut self, o: F64x4) {
                *self = *self $op o;
            }
        }
    )*};
}

lanewise_binary!(
    Add add AddAssign add_assign +,
    Sub sub SubAssign sub_assign -,
    Mul mul MulAssign mul_assign *,
    Div div DivAssign div_assign /
);

impl Mul<f64> for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn mul(self, o: f64) -> F64x4 {
        self * F64x4::splat(o)
    }
}

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        let a = self.0;
        F64x4([-a[0], -a[1], -a[2], -a[3]])
    }
}

impl num_traits::Zero for F64x4 {
    #[inline(always)]
    fn zero() -> Self {
        F64x4([0.0; 4])
    }
    #[inline(always)]
    fn is_zero(&self) -> bool {
        self.0.iter().all(|v| *v == 0.0)
    }
}

impl num_traits::One for F64x4 {
    #[inline(always)]
    fn one() -> Self {
        F64x4([1.0; 4])
    }
}

impl BitAnd for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitand(self, o: Mask4) -> Mask4 {
        Mask4(four!(|i| self.0[i] & o.0[i]))
    }
}

impl BitOr for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn bitor(self, o: Mask4) -> Mask4 {
        Mask4(four!(|i| self.0[i] | o.0[i]))
    }
}

impl Not for Mask4 {
    type Output = Mask4;
    #[inline(always)]
    fn not(self) -> Mask4 {
        Mask4(four!(|i| !self.0[i]))
    }
}

impl Mask for Mask4 {
    #[inline(always)]
    fn splat(b: bool) -> Self {
        Mask4([if b { u64::MAX } else { 0 }; 4])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> bool {
        self.0[i] != 0
    }
    #[inline(always)]
    fn all(self) -> bool {
        (self.0[0] & self.0[1] & self.0[2] & self.0[3]) != 0
    }
    #[inline(always)]
    fn any(self) -> bool {
        (self.0[0] | self.0[1] | self.0[2] | self.0[3]) != 0
    }
}

impl F64x4 {
    #[inline(always)]
    fn cmp(self, o: F64x4, f: impl Fn(f64, f64) -> bool) -> Mask4 {
        let (a, b) = (self.0, o.0);
        let m = |v: bool| if v { u64::MAX } else { 0 };
        Mask4([
            m(f(a[0], b[0])),
            m(f(a[1], b[1])),
            m(f(a[2], b[2])),
            m(f(a[3], b[3])),
        ])
    }

    /// `f` of every lane, written out.
    #[inline(always)]
    fn each(self, f: impl Fn(f64) -> f64) -> F64x4 {
        let a = self.0;
        F64x4([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }
}

impl Real for F64x4 {
    const LANES: usize = 4;
    type Mask = Mask4;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F64x4([v; 4])
    }
    #[inline(always)]
    fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        F64x4([f(0), f(1), f(2), f(3)])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn set_lane(&mut self, i: usize, v: f64) {
        self.0[i] = v;
    }
    #[inline(always)]
    fn map(self, mut f: impl FnMut(f64) -> f64) -> Self {
        let a = self.0;
        F64x4([f(a[0]), f(a[1]), f(a[2]), f(a[3])])
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.each(f64::abs)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.each(f64::sqrt)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        F64x4(four!(|i| f64::min(self.0[i], o.0[i])))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        F64x4(four!(|i| f64::max(self.0[i], o.0[i])))
    }
    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> Self {
        self.each(|v| v.clamp(lo, hi))
    }
    #[inline(always)]
    fn round(self) -> Self {
        self.each(f64::round)
    }
    #[inline(always)]
    fn signum(self) -> Self {
        self.each(f64::signum)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> Mask4 {
        self.cmp(o, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> Mask4 {
        self.cmp(o, |a, b| a <= b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> Mask4 {
        self.cmp(o, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> Mask4 {
        self.cmp(o, |a, b| a >= b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> Mask4 {
        self.cmp(o, |a, b| a == b)
    }
    #[inline(always)]
    fn is_finite(self) -> Mask4 {
        let a = self.0;
        Mask4::new([
            a[0].is_finite(),
            a[1].is_finite(),
            a[2].is_finite(),
            a[3].is_finite(),
        ])
    }
    #[inline(always)]
    fn is_nan(self) -> Mask4 {
        // x != x: the comparison form of is_nan.
        self.cmp(self, |a, b| a != b)
    }
    #[inline(always)]
    fn select(mask: Mask4, a: Self, b: Self) -> Self {
        // A blend on the bits: lanes are all ones or all zeros.
        F64x4(four!(|i| f64::from_bits(
            (a.0[i].to_bits() & mask.0[i]) | (b.0[i].to_bits() & !mask.0[i])
        )))
    }
    #[inline(always)]
    fn sin_array<const N: usize>(x: [Self; N]) -> [Self; N] {
        let mut out = x;
        for j in 0..N {
            out[j] = F64x4(crate::sin_lanes(x[j].0));
        }
        out
    }
    #[inline(always)]
    fn exp2_neg_array<const N: usize>(u: [Self; N]) -> [Self; N] {
        let mut out = u;
        for j in 0..N {
            out[j] = F64x4(crate::exp2_neg_lanes(u[j].0));
        }
        out
    }
    #[inline(always)]
    fn pow2_of_rounding_sum(t: Self) -> Self {
        let b = four!(|i| (t.0[i].to_bits() << 52).wrapping_add(EXPONENT_BIAS));
        F64x4([
            f64::from_bits(b[0]),
            f64::from_bits(b[1]),
            f64::from_bits(b[2]),
            f64::from_bits(b[3]),
        ])
    }
    #[inline(always)]
    fn bit_set(self, bit: u32) -> Mask4 {
        Mask4(four!(
            |i| 0u64.wrapping_sub((self.0[i].to_bits() >> bit) & 1)
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    /// Values that exercise every special case: signed zeros, subnormals, ±∞, NaN, halves.
    const SPECIAL: [f64; 16] = [
        0.0,
        -0.0,
        1.0,
        -1.5,
        2.5,
        -2.5,
        0.49999999999999994,
        1e-310,
        -1e-310,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        f64::MAX,
        f64::MIN_POSITIVE,
        3.0e300,
        -7.25,
    ];

    fn lanes(i: usize) -> F64x4 {
        F64x4::from_fn(|k| SPECIAL[(i + 5 * k) % SPECIAL.len()])
    }

    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Every operation of F64x4 equals the f64 operation in each lane, bit for bit, on
    /// every pair of special values.
    #[test]
    fn every_lane_computes_what_f64_computes() {
        for i in 0..SPECIAL.len() {
            for j in 0..SPECIAL.len() {
                let (a, b) = (lanes(i), lanes(j));
                for k in 0..4 {
                    let (x, y) = (a.0[k], b.0[k]);
                    let pairs = [
                        ((a + b).0[k], x + y),
                        ((a - b).0[k], x - y),
                        ((a * b).0[k], x * y),
                        ((a / b).0[k], x / y),
                        ((a * y).0[k], x * y),
                        ((-a).0[k], -x),
                        (a.abs().0[k], x.abs()),
                        (a.sqrt().0[k], x.sqrt()),
                        (Real::min(a, b).0[k], x.min(y)),
                        (Real::max(a, b).0[k], x.max(y)),
                        (Real::clamp(a, -2.0, 3.0).0[k], x.clamp(-2.0, 3.0)),
                        (Real::round(a).0[k], x.round()),
                        (Real::signum(a).0[k], x.signum()),
                        (F64x4::select(a.lt(b), a, b).0[k], if x < y { x } else { y }),
                    ];
                    for (n, (got, want)) in pairs.into_iter().enumerate() {
                        assert!(
                            same(got, want),
                            "op {n} on ({x:e}, {y:e}): {got:e} vs {want:e}"
                        );
                    }
                    assert_eq!(a.le(b).lane(k), x <= y);
                    assert_eq!(a.gt(b).lane(k), x > y);
                    assert_eq!(a.ge(b).lane(k), x >= y);
                    assert_eq!(Real::eq(a, b).lane(k), x == y);
                    assert_eq!(Real::is_finite(a).lane(k), x.is_finite());
                    assert_eq!(Real::is_nan(a).lane(k), x.is_nan());
                }
            }
        }
    }

    /// nalgebra's products over F64x4 give in each lane the bits of the same product over f64
    /// (the same generic code, the same summation order).
    #[test]
    fn nalgebra_products_are_lanewise() {
        let m = Matrix3::from_fn(|i, j| 0.3 * i as f64 - 1.7 * j as f64 + 0.11);
        let v = [
            Vector3::new(1.0, -2.0, 0.5),
            Vector3::new(1e-3, 7.0, -3.25),
            Vector3::new(0.1, 0.2, 0.3),
            Vector3::new(-9.0, 1e5, 2.0),
        ];
        let ml = m.map(F64x4::splat);
        let vl = Vector3::from_fn(|i, _| F64x4::from_fn(|k| v[k][i]));
        let got = ml * vl;
        let got_t = ml.transpose() * vl;
        for k in 0..4 {
            let want = m * v[k];
            let want_t = m.transpose() * v[k];
            for i in 0..3 {
                assert_eq!(got[i].0[k].to_bits(), want[i].to_bits());
                assert_eq!(got_t[i].0[k].to_bits(), want_t[i].to_bits());
            }
        }
    }

    /// The array kernels give each lane the bits of the one-run array.
    #[test]
    fn array_kernels_are_lanewise() {
        let x: [F64x4; 3] =
            std::array::from_fn(|j| F64x4::from_fn(|i| 0.37 * (i as f64 + 1.0) * (j as f64 - 1.3)));
        let u = x.map(|v| -v.abs() * 9.0);
        let (s, e) = (F64x4::sin_array(x), F64x4::exp2_neg_array(u));
        for i in 0..4 {
            let xs: [f64; 3] = std::array::from_fn(|j| x[j].0[i]);
            let us: [f64; 3] = std::array::from_fn(|j| u[j].0[i]);
            let (ws, we) = (f64::sin_array(xs), f64::exp2_neg_array(us));
            for j in 0..3 {
                assert_eq!(s[j].0[i].to_bits(), ws[j].to_bits());
                assert_eq!(e[j].0[i].to_bits(), we[j].to_bits());
            }
        }
    }

    #[test]
    fn masks_combine_lane_by_lane() {
        let a = Mask4::new([true, false, true, false]);
        let b = Mask4::new([true, true, false, false]);
        assert_eq!(a & b, Mask4::new([true, false, false, false]));
        assert_eq!(a | b, Mask4::new([true, true, true, false]));
        assert_eq!(!a, Mask4::new([false, true, false, true]));
        assert!(a.any() && !a.all() && Mask4::splat(true).all() && !Mask4::splat(false).any());
    }
}
