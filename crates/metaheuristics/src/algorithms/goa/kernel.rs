//! GOA's O(N²D) social term as a fast kernel, bit for bit the plain pair loop.
//!
//! [`social_sums`] computes, for every grasshopper `i` and coordinate `k`,
//! `S_ik = Σ_{j≠i} c (u_k − l_k)/2 · s(2 + d_ij mod 2) · (x_jk − x_ik)/d_ij`, the sum inside
//! Saremi et al.'s eq. (2.7) ([`super::Goa`]). It is the plain loop over the pairs `i < j`
//! (each pair once: `s` is symmetric, the unit vector antisymmetric), restructured for
//! speed with every floating-point operation kept in its order:
//!
//! * positions are transposed to `D × N`, so the pair loops run over contiguous agents;
//! * per block of coordinates (a pair of coordinates, or all `D`; [`super::GoaDistance`])
//!   the squared distances of all `N(N−1)/2` pairs are summed first, then their forces
//!   `s(2 + r mod 2)/(r + ε)` in one pass: `s` by the degree-24 Chebyshev interpolant
//!   [`ForceTable`] evaluated by Clenshaw's recurrence for 16 pairs side by side (no `exp`
//!   in the O(N²) loop; the AVX2 build when the CPU has it), `r mod 2` by the branch-free
//!   [`mod2`];
//! * the terms are accumulated by [`social_terms`], up to four coordinates and two rows
//!   side by side, in the plain loop's order per coordinate.
//!
//! The tests pin each piece bit for bit to its plain form, and the whole to the plain pair
//! loop with the same table.

use super::{Goa, GoaState};

/// Degree of the Chebyshev interpolant of `m ↦ s(2 + m)` on `[0, 2]`.
const CHEB_DEGREE: usize = 24;

/// `s(2 + m)` for `m ∈ [0, 2]` (GOA only ever evaluates `s` at `2 + (d mod 2)`) as a
/// Chebyshev interpolant of degree 24 on the Chebyshev points, evaluated by Clenshaw's
/// recurrence: no `exp` in the O(N²D) loop, branch-free and vectorisable. The Chebyshev
/// coefficients of `e^{−m/ℓ}` fall like `(1/ℓ)^k/k!`, so for moderate `ℓ` only rounding
/// is left: [`ForceTable::new`] checks the interpolant against the exact `s` on 513
/// points and returns `None` (exact evaluation with `exp`) if the error exceeds
/// `10⁻¹⁴ (f e^{−2/ℓ} + e^{−2})`, the size of the two terms `s` is the difference of.
/// Measured: 4.9·10⁻¹⁷ for the defaults (`f = ½, ℓ = 1.5`), 4·10⁻¹⁶ for `ℓ = ½`.
pub(super) struct ForceTable {
    /// The Chebyshev coefficients `c_0 … c_24`.
    pub(super) c: [f64; CHEB_DEGREE + 1],
}

impl ForceTable {
    /// The interpolant of `goa`'s force, or `None` if it is not accurate to the bound above.
    pub(super) fn new(goa: &Goa) -> Option<Self> {
        const K: usize = CHEB_DEGREE + 1;
        let nodes: Vec<f64> = (0..K)
            .map(|j| (std::f64::consts::PI * (j as f64 + 0.5) / K as f64).cos())
            .collect();
        let vals: Vec<f64> = nodes.iter().map(|&t| goa.s(3.0 + t)).collect();
        let mut c = [0.0; K];
        for (k, ck) in c.iter_mut().enumerate() {
            let sum: f64 = (0..K)
                .map(|j| {
                    vals[j] * (std::f64::consts::PI * k as f64 * (j as f64 + 0.5) / K as f64).cos()
                })
                .sum();
            *ck = 2.0 * sum / K as f64;
        }
        c[0] *= 0.5;
        let table = Self { c };
        // Relative to the size of the two exponentials that s(r) is the difference of.
        let scale = goa.f * (-2.0 / goa.l).exp() + (-2.0f64).exp();
        let err = (0..=512)
            .map(|i| {
                let m = i as f64 / 256.0;
                (table.eval(m) - goa.s(2.0 + m)).abs()
            })
            .fold(0.0, f64::max);
        (err.is_finite() && err <= 1e-14 * scale).then_some(table)
    }

    /// The table with coefficients `c` (`None` unless there are exactly 25).
    pub(super) fn from_coefficients(c: &[f64]) -> Option<Self> {
        Some(Self {
            c: c.try_into().ok()?,
        })
    }

    crate::simd::avx2_dispatch! {
        /// `force[p] = s(2 + (r mod 2)) / (r + ε)` with `r = √dist2[p]`, for every `p`: the
        /// same operations as [`ForceTable::eval`] element by element, run in register blocks
        /// of 16 pairs (16 independent Clenshaw chains side by side). `dist2` is overwritten
        /// with the distances `r`.
        ///
        ///
        /// Runs compiled for AVX2 when the CPU has it ([`crate::simd`]; the same values bit
        /// for bit).
        pub(super) fn eval_lockstep(&self, dist2: &mut [f64], force: &mut [f64])
            => eval_lockstep_avx2, eval_lockstep_portable;
    }

    /// [`ForceTable::eval_lockstep`] for any CPU.
    #[inline(always)]
    fn eval_lockstep_portable(&self, dist2: &mut [f64], force: &mut [f64]) {
        /// Pairs per register block: the recurrence of `W` pairs runs in registers (no
        /// loads or stores between its steps), `W` independent chains side by side.
        const W: usize = 16;
        let len = dist2.len();
        let force = &mut force[..len];
        let c0 = self.c[0];
        let mut d2_blocks = dist2.chunks_exact_mut(W);
        let mut f_blocks = force.chunks_exact_mut(W);
        for (dd, f) in (&mut d2_blocks).zip(&mut f_blocks) {
            let mut r = [0.0; W];
            let mut t = [0.0; W];
            let mut t2 = [0.0; W];
            for l in 0..W {
                r[l] = dd[l].sqrt();
                dd[l] = r[l];
                t[l] = mod2(r[l]) - 1.0;
                t2[l] = 2.0 * t[l];
            }
            // b0 = c_k + 2t·b1 − b2 from b1 = b2 = 0 (exactly `ForceTable::eval` per pair).
            let (mut b1, mut b2) = ([0.0; W], [0.0; W]);
            for &ck in self.c[1..].iter().rev() {
                for l in 0..W {
                    let b0 = ck + t2[l] * b1[l] - b2[l];
                    b2[l] = b1[l];
                    b1[l] = b0;
                }
            }
            for l in 0..W {
                f[l] = (c0 + t[l] * b1[l] - b2[l]) / (r[l] + f64::EPSILON);
            }
        }
        // The last partial block pair by pair (the same operations; a zero-padded block
        // was measured slower).
        for (dd, f) in d2_blocks
            .into_remainder()
            .iter_mut()
            .zip(f_blocks.into_remainder())
        {
            let r = dd.sqrt();
            *dd = r;
            *f = self.eval(mod2(r)) / (r + f64::EPSILON);
        }
    }

    /// `s(2 + m)`, `m ∈ [0, 2]`.
    #[inline(always)]
    pub(super) fn eval(&self, m: f64) -> f64 {
        let t = m - 1.0;
        let t2 = 2.0 * t;
        let (mut b1, mut b2) = (0.0, 0.0);
        for &ck in self.c[1..].iter().rev() {
            let b0 = ck + t2 * b1 - b2;
            b2 = b1;
            b1 = b0;
        }
        self.c[0] + t * b1 - b2
    }
}

/// The social sums of eq. (2.7) for the population of `s` into `s.social` (transposed:
/// `social[k·N + i]`), with `c` the iteration's coefficient, `lo`, `hi` the box and
/// `block` the number of consecutive coordinates that share one distance. Uses the
/// Chebyshev table `s.cheb` when there is one, else `goa.s` with `exp`.
///
/// Per coordinate, the order of operations is that of the plain loop: for `i = 0, 1, …`
/// and `j = i+1, …`, `term = c (u − l)/2 · f_ij · (x_j − x_i)` is subtracted from `S_j` and
/// added to a running sum of row `i`, which joins `S_i` after the row.
pub(super) fn social_sums(
    goa: &Goa,
    s: &mut GoaState,
    c: f64,
    lo: &[f64],
    hi: &[f64],
    block: usize,
) {
    let (n, d) = (s.pop.n, s.pop.d);
    for (j, row) in s.pop.x.chunks_exact(d).enumerate() {
        for (k, &v) in row.iter().enumerate() {
            s.xt[k * n + j] = v;
        }
    }
    s.social.fill(0.0);
    let table = ForceTable::from_coefficients(&s.cheb);
    let pairs = n * n.saturating_sub(1) / 2;
    for v in [&mut s.dist, &mut s.force] {
        v.resize(pairs, 0.0);
    }
    let mut k0 = 0;
    while k0 < d {
        let k1 = (k0 + block).min(d);
        let dist = &mut s.dist[..pairs];
        for k in k0..k1 {
            let col = &s.xt[k * n..(k + 1) * n];
            // The first coordinate starts the sums from 0 (no array to clear).
            let first = k == k0;
            let mut off = 0;
            for i in 0..n.saturating_sub(1) {
                let m = n - i - 1;
                let xi = col[i];
                for (d2, &xj) in dist[off..off + m].iter_mut().zip(&col[i + 1..]) {
                    let diff = xj - xi;
                    let acc = if first { 0.0 } else { *d2 };
                    *d2 = acc + diff * diff;
                }
                off += m;
            }
        }
        let force = &mut s.force[..pairs];
        match &table {
            Some(t) => t.eval_lockstep(dist, force),
            None => {
                for (f, dd) in force.iter_mut().zip(dist.iter()) {
                    let r = dd.sqrt();
                    *f = goa.s(2.0 + r % 2.0) / (r + f64::EPSILON);
                }
            }
        }
        let force = &s.force[..pairs];
        // Up to four coordinates side by side: each coordinate's sums keep their order
        // (the same values), and the four running sums are independent chains.
        let mut k = k0;
        while k < k1 {
            let g = (k1 - k).min(4);
            let coef = |k: usize| c * 0.5 * (hi[k] - lo[k]);
            let (xt, soc) = (&s.xt[k * n..(k + g) * n], &mut s.social[k * n..(k + g) * n]);
            match g {
                4 => social_terms::<4>(n, std::array::from_fn(|q| coef(k + q)), xt, soc, force),
                3 => social_terms::<3>(n, std::array::from_fn(|q| coef(k + q)), xt, soc, force),
                2 => social_terms::<2>(n, std::array::from_fn(|q| coef(k + q)), xt, soc, force),
                _ => social_terms::<1>(n, [coef(k)], xt, soc, force),
            }
            k += g;
        }
        k0 = k1;
    }
}

/// The social terms of `G` coordinates (transposed positions `xt` and sums `social`, `G`
/// rows of `n`): for every pair `i < j` (by `i`, then `j`) with force `f`,
/// `term = coef·f·(x_j − x_i)` is subtracted from `social_j` and added to agent `i`'s running
/// sum, which joins `social_i` after its row — per coordinate exactly the order of the pair
/// loop of [`social_sums`], the `G` coordinates interleaved.
#[inline(always)]
fn social_terms<const G: usize>(
    n: usize,
    coef: [f64; G],
    xt: &[f64],
    social: &mut [f64],
    force: &[f64],
) {
    let cols: [&[f64]; G] = std::array::from_fn(|q| &xt[q * n..(q + 1) * n]);
    let socs: [&mut [f64]; G] = {
        let mut rows = social.chunks_exact_mut(n);
        std::array::from_fn(|_| rows.next().expect("G rows of n"))
    };
    // Rows i and i + 1 together where both exist: for each j the update of `social_j` by
    // row i comes before that by row i + 1, as row by row, and the two rows' running sums
    // are independent chains.
    let rows = n.saturating_sub(1);
    let mut off = 0;
    let mut i = 0;
    while i < rows {
        let m = n - i - 1;
        let xi: [f64; G] = std::array::from_fn(|q| cols[q][i]);
        let mut acc = [0.0; G];
        if i + 1 < rows {
            let (fa, fb) = (&force[off..off + m], &force[off + m..off + 2 * m - 1]);
            let xi1: [f64; G] = std::array::from_fn(|q| cols[q][i + 1]);
            let mut acc1 = [0.0; G];
            for q in 0..G {
                let term = coef[q] * fa[0] * (cols[q][i + 1] - xi[q]);
                socs[q][i + 1] -= term;
                acc[q] += term;
            }
            let tails: [&[f64]; G] = std::array::from_fn(|q| &cols[q][i + 2..n]);
            for (jj, (&f, &f1)) in fa[1..].iter().zip(fb).enumerate() {
                for q in 0..G {
                    let xj = tails[q][jj];
                    let term = coef[q] * f * (xj - xi[q]);
                    let term1 = coef[q] * f1 * (xj - xi1[q]);
                    let sj = &mut socs[q][i + 2 + jj];
                    *sj -= term;
                    *sj -= term1;
                    acc[q] += term;
                    acc1[q] += term1;
                }
            }
            for q in 0..G {
                socs[q][i] += acc[q];
                socs[q][i + 1] += acc1[q];
            }
            off += 2 * m - 1;
            i += 2;
        } else {
            let f_row = &force[off..off + m];
            let tails: [&[f64]; G] = std::array::from_fn(|q| &cols[q][i + 1..i + 1 + m]);
            for (jj, &f) in f_row.iter().enumerate() {
                for q in 0..G {
                    let term = coef[q] * f * (tails[q][jj] - xi[q]);
                    socs[q][i + 1 + jj] -= term;
                    acc[q] += term;
                }
            }
            for q in 0..G {
                socs[q][i] += acc[q];
            }
            off += m;
            i += 1;
        }
    }
}

/// `v mod 2` for `v ≥ 0` (or NaN), exactly as `v % 2.0` (`fmod`) but branch-free:
/// `v − 2⌊v/2⌋` with the floor by the `2⁵²` rounding trick (values ≥ 2⁵² are integers).
#[inline(always)]
pub(super) fn mod2(v: f64) -> f64 {
    const TWO52: f64 = 4_503_599_627_370_496.0;
    let h = 0.5 * v;
    let r = if h < TWO52 { (h + TWO52) - TWO52 } else { h };
    let fl = if r > h { r - 1.0 } else { r };
    v - 2.0 * fl
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_table_matches_s() {
        for (goa, tol) in [
            (Goa::default(), 1e-16),
            (
                Goa {
                    f: 0.9,
                    l: 0.5,
                    ..Goa::default()
                },
                1e-15,
            ),
        ] {
            let t = ForceTable::new(&goa).expect("accurate for l >= 0.5");
            for i in 0..=10_000 {
                let m = 2.0 * i as f64 / 10_000.0;
                let (a, b) = (t.eval(m), goa.s(2.0 + m));
                assert!((a - b).abs() <= tol, "{m}: {a} vs {b}");
            }
        }
        // Whenever a table is built it is accurate (else GOA evaluates `s` exactly).
        for l in [0.01, 0.05, 0.1, 0.2, 0.3, 5.0, 50.0] {
            let goa = Goa {
                l,
                f: 2.0,
                ..Goa::default()
            };
            if let Some(t) = ForceTable::new(&goa) {
                let scale = goa.f * (-2.0 / l).exp() + (-2.0f64).exp();
                for i in 0..=2_000 {
                    let m = i as f64 / 1_000.0;
                    assert!(
                        (t.eval(m) - goa.s(2.0 + m)).abs() <= 1e-14 * scale,
                        "l = {l}"
                    );
                }
            }
        }
    }

    #[test]
    fn lockstep_equals_pairwise() {
        // The lockstep evaluation gives bit for bit the values of the per-pair one, in
        // both builds (the AVX2 one where this CPU has it).
        if !crate::simd::avx2_available() {
            eprintln!(
                "note: lockstep_equals_pairwise compares the portable build only: the AVX2 \
                 path is not active here (no AVX2, or AUVLAB_PORTABLE=1)"
            );
        }
        let goa = Goa::default();
        let t = ForceTable::new(&goa).unwrap();
        let mut r = crate::rng::Rng::seed_from_u64(8);
        let mut d2: Vec<f64> = (0..301).map(|_| r.range(0.0, 40.0).powi(2)).collect();
        d2[0] = 0.0;
        let want: Vec<f64> = d2
            .iter()
            .map(|v| {
                let r = v.sqrt();
                t.eval(mod2(r)) / (r + f64::EPSILON)
            })
            .collect();
        // Both builds (AVX2 when this CPU has it, the portable one), from the same input.
        let mut d2_portable = d2.clone();
        let mut got = vec![0.0; d2.len()];
        let mut got_portable = vec![0.0; d2.len()];
        t.eval_lockstep(&mut d2, &mut got);
        t.eval_lockstep_portable(&mut d2_portable, &mut got_portable);
        for ((g, p), w) in got.iter().zip(&got_portable).zip(&want) {
            assert_eq!(g.to_bits(), w.to_bits());
            assert_eq!(p.to_bits(), w.to_bits());
        }
        assert_eq!(d2, d2_portable);
    }

    #[test]
    fn interleaved_social_terms_equal_one_coordinate_at_a_time() {
        // `social_terms::<G>` (rows in pairs, G coordinates side by side) gives bit for bit
        // what the plain pair loop gives, for an odd and an even number of rows.
        for n in [7, 8] {
            social_terms_case(n);
        }
    }

    fn social_terms_case(n: usize) {
        let mut r = crate::rng::Rng::seed_from_u64(12);
        let xt: Vec<f64> = (0..4 * n).map(|_| r.range(-3.0, 3.0)).collect();
        let force: Vec<f64> = (0..n * (n - 1) / 2).map(|_| r.range(-1.0, 1.0)).collect();
        let coef = [0.3, -1.7, 2.2, 0.9];
        // The reference: one coordinate at a time, pair by pair (i < j, by i then j).
        let mut reference = vec![0.0; 4 * n];
        for q in 0..4 {
            let (col, soc) = (&xt[q * n..(q + 1) * n], &mut reference[q * n..(q + 1) * n]);
            let mut off = 0;
            for i in 0..n - 1 {
                let mut acc = 0.0;
                for j in i + 1..n {
                    let term = coef[q] * force[off + j - i - 1] * (col[j] - col[i]);
                    soc[j] -= term;
                    acc += term;
                }
                soc[i] += acc;
                off += n - i - 1;
            }
        }
        let mut one = vec![0.0; 4 * n];
        for q in 0..4 {
            social_terms::<1>(
                n,
                [coef[q]],
                &xt[q * n..(q + 1) * n],
                &mut one[q * n..(q + 1) * n],
                &force,
            );
        }
        assert_eq!(one, reference);
        let mut four = vec![0.0; 4 * n];
        social_terms::<4>(n, coef, &xt, &mut four, &force);
        let mut two = vec![0.0; 4 * n];
        social_terms::<2>(
            n,
            [coef[0], coef[1]],
            &xt[..2 * n],
            &mut two[..2 * n],
            &force,
        );
        social_terms::<2>(
            n,
            [coef[2], coef[3]],
            &xt[2 * n..],
            &mut two[2 * n..],
            &force,
        );
        assert_eq!(one, four);
        assert_eq!(one, two);
        assert!(one.iter().any(|v| *v != 0.0));
    }

    #[test]
    fn mod2_is_fmod() {
        let mut r = crate::rng::Rng::seed_from_u64(4);
        for _ in 0..100_000 {
            let v = r.range(0.0, 50.0);
            assert_eq!(mod2(v).to_bits(), (v % 2.0).to_bits());
        }
        for v in [
            0.0,
            2.0,
            3.0,
            1e15 + 1.0,
            4_503_599_627_370_497.0,
            9.1e15 + 1.0,
            1e300,
        ] {
            assert_eq!(mod2(v).to_bits(), (v % 2.0).to_bits(), "{v}");
        }
        assert!(mod2(f64::NAN).is_nan() && mod2(f64::INFINITY).is_nan());
    }

    /// The kernel equals, bit for bit, the plain pair loop (per block, pair by pair, the
    /// distance, the same table's force, then every coordinate's term), for both distance
    /// modes, an odd and an even population and an odd dimension; and without a table
    /// (exact `s`) likewise.
    #[test]
    fn social_sums_equal_the_plain_pair_loop_with_the_same_table() {
        for (n, d) in [(7, 5), (8, 4), (2, 3), (20, 7)] {
            for block in [2, d] {
                for exact in [false, true] {
                    let goa = Goa::default();
                    let mut r = crate::rng::Rng::seed_from_u64(n as u64 * 31 + d as u64);
                    let (lo, hi) = (vec![-3.0; d], vec![4.0; d]);
                    let mut pop = crate::core::Population::zeros(n, d);
                    for v in pop.x.iter_mut() {
                        *v = r.range(-3.0, 4.0);
                    }
                    let mut s = goa.new_state(pop);
                    if exact {
                        s.cheb.clear();
                    }
                    let c = 0.37;
                    social_sums(&goa, &mut s, c, &lo, &hi, block);
                    let table = ForceTable::from_coefficients(&s.cheb);
                    let x = |i: usize, k: usize| s.pop.x[i * d + k];
                    let mut plain = vec![0.0; n * d];
                    let mut k0 = 0;
                    while k0 < d {
                        let k1 = (k0 + block).min(d);
                        for i in 0..n {
                            let mut acc = vec![0.0; k1 - k0];
                            for j in i + 1..n {
                                let mut d2 = 0.0;
                                for k in k0..k1 {
                                    let diff = x(j, k) - x(i, k);
                                    d2 += diff * diff;
                                }
                                let rr = f64::sqrt(d2);
                                let f = match &table {
                                    Some(t) => t.eval(mod2(rr)) / (rr + f64::EPSILON),
                                    None => goa.s(2.0 + rr % 2.0) / (rr + f64::EPSILON),
                                };
                                for k in k0..k1 {
                                    let term = c * 0.5 * (hi[k] - lo[k]) * f * (x(j, k) - x(i, k));
                                    plain[k * n + j] -= term;
                                    acc[k - k0] += term;
                                }
                            }
                            for k in k0..k1 {
                                plain[k * n + i] += acc[k - k0];
                            }
                        }
                        k0 = k1;
                    }
                    for (a, b) in s.social.iter().zip(&plain) {
                        assert_eq!(a.to_bits(), b.to_bits(), "n {n} d {d} block {block}");
                    }
                    assert!(plain.iter().any(|v| *v != 0.0));
                }
            }
        }
    }
}
