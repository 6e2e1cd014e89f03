//! Exact questions about the roots of integer polynomials: Hurwitz tests, counts of real
//! roots (Descartes' rule with bisection on a half-line, Sturm sequences on an interval),
//! square-free decomposition. No floating point decides anything here.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::ZPoly;

impl ZPoly {
    /// The derivative.
    pub fn derivative(&self) -> ZPoly {
        ZPoly::new(self.coeffs().iter().enumerate().skip(1).map(|(k, c)| c * BigInt::from(k)).collect())
    }

    /// `p(−s)`.
    pub fn reflect(&self) -> ZPoly {
        ZPoly::new(self.coeffs().iter().enumerate().map(|(k, c)| if k % 2 == 1 { -c } else { c.clone() }).collect())
    }

    /// The real and imaginary parts of `p(jω)` as polynomials in ω.
    pub fn on_imaginary_axis(&self) -> (ZPoly, ZPoly) {
        let mut re = vec![BigInt::zero(); self.coeffs().len()];
        let mut im = vec![BigInt::zero(); self.coeffs().len()];
        for (k, c) in self.coeffs().iter().enumerate() {
            // j^k = 1, j, −1, −j
            match k % 4 {
                0 => re[k] = c.clone(),
                1 => im[k] = c.clone(),
                2 => re[k] = -c,
                _ => im[k] = -c,
            }
        }
        (ZPoly::new(re), ZPoly::new(im))
    }

    /// For an even polynomial `p(s) = P(s²)`, the polynomial `P`.
    pub fn even_part_in_square(&self) -> ZPoly {
        ZPoly::new(self.coeffs().iter().step_by(2).cloned().collect())
    }

    /// Whether every root lies in the open left half-plane.
    ///
    /// Up to degree [`ZPoly::ROUTH_MAX_DEGREE`] by the Routh array; above, by the
    /// Hermite–Biehler theorem, whose root counts cost far less than the Routh array's
    /// integers, which grow to n times the coefficients' length (docs/benchmarks.md).
    pub fn is_strictly_hurwitz(&self) -> bool {
        match self.degree() {
            Some(n) if n > Self::ROUTH_MAX_DEGREE => self.interlaces_on_the_axis(),
            _ => self.routh_hurwitz(),
        }
    }

    /// Below this degree the Routh array is the faster Hurwitz test (measured).
    pub const ROUTH_MAX_DEGREE: usize = 32;

    /// The Hermite–Biehler test. With p(s) = E(s²) + s·O(s²), p is strictly Hurwitz iff its
    /// coefficients are positive and e(x) = E(−x), o(x) = O(−x) have only simple positive
    /// roots that interlace, e's first. Given that e and o have all their roots there
    /// (counted exactly), they interlace e-first iff the Wronskian W = e′o − eo′ is negative
    /// at 0 and has no root in (0, ∞): then o/e increases between consecutive roots of e, from
    /// −∞ to +∞, so exactly one root of o lies between them, and none before the first.
    fn interlaces_on_the_axis(&self) -> bool {
        let p = if self.leading().is_negative() { self.neg() } else { self.clone() };
        if !p.coeffs().iter().all(Signed::is_positive) {
            return false;
        }
        if p.degree() <= Some(2) {
            return true; // positive coefficients suffice
        }
        let alternate = |c: Vec<BigInt>| {
            ZPoly::new(c.into_iter().enumerate().map(|(k, c)| if k % 2 == 1 { -c } else { c }).collect())
        };
        let e = alternate(p.coeffs().iter().step_by(2).cloned().collect());
        let o = alternate(p.coeffs().iter().skip(1).step_by(2).cloned().collect());
        let real_rooted = |f: &ZPoly| {
            let d = f.degree().expect("nonzero");
            d == 0 || (f.common_factor(&f.derivative()).is_none() && f.positive_root_count() == d)
        };
        if !real_rooted(&e) || !real_rooted(&o) {
            return false;
        }
        let w = e.derivative().mul(&o).sub(&e.mul(&o.derivative()));
        w.coeffs().first().is_some_and(Signed::is_negative) && w.count_real_roots(Some(&BigRational::zero()), None) == 0
    }

    /// The Routh test: the Routh array, computed exactly, has a first column of one sign
    /// with no zero.
    fn routh_hurwitz(&self) -> bool {
        let Some(n) = self.degree() else { return false };
        if n == 0 {
            return true;
        }
        // Descending coefficients, oriented so that the leading one is positive. The Routh
        // step (lead·a − prev₀·b)/lead is done without the division, and each new row is
        // divided by its content: both are positive factors, so every sign in the array is the
        // same as in the rational one, and the integers stay as small as a primitive
        // remainder sequence keeps them (no fraction is ever normalised).
        let flip = self.leading().is_negative();
        let c: Vec<BigInt> = self.coeffs().iter().rev().map(|x| if flip { -x } else { x.clone() }).collect();
        let mut prev: Vec<BigInt> = c.iter().step_by(2).cloned().collect();
        let mut cur: Vec<BigInt> = c.iter().skip(1).step_by(2).cloned().collect();
        let zero = BigInt::zero();
        for _ in 0..n {
            let Some(lead) = cur.first().cloned() else { return false };
            if !lead.is_positive() {
                return false;
            }
            let mut next: Vec<BigInt> = (0..prev.len().saturating_sub(1))
                .map(|i| {
                    let a = prev.get(i + 1).unwrap_or(&zero);
                    let b = cur.get(i + 1).unwrap_or(&zero);
                    &lead * a - &prev[0] * b
                })
                .collect();
            let g = ZPoly::new(next.clone()).content();
            if !g.is_zero() && !g.is_one() {
                for x in &mut next {
                    *x /= &g;
                }
            }
            prev = cur;
            cur = next;
        }
        true
    }

    /// Sign changes in the coefficient sequence (of p(−s) when `reflected`), zeros skipped:
    /// Descartes' bound on the positive (negative) roots.
    fn sign_changes(&self, reflected: bool) -> usize {
        sign_variations(
            self.coeffs()
                .iter()
                .enumerate()
                .filter(|(_, c)| !c.is_zero())
                .map(|(k, c)| c.is_positive() != (reflected && k % 2 == 1)),
        )
    }

    /// The sign (−1, 0, 1) at a rational point, from the integer b^n·p(a/b) (b > 0).
    pub fn sign_at(&self, x: &BigRational) -> i32 {
        let v = self.homogeneous_at(x);
        if v.is_zero() {
            0
        } else if v.is_positive() {
            1
        } else {
            -1
        }
    }

    fn sign_at_infinity(&self, positive: bool) -> i32 {
        let Some(d) = self.degree() else { return 0 };
        let s = if self.leading().is_positive() { 1 } else { -1 };
        if positive || d % 2 == 0 { s } else { -s }
    }

    /// The Sturm sequence p, p′, −rem(p, p′), … (each made primitive with a positive factor,
    /// which keeps the signs). A subresultant sequence avoids the contents but keeps
    /// integers several times longer here: measured slower (docs/benchmarks.md).
    pub fn sturm_sequence(&self) -> Vec<ZPoly> {
        let mut seq = vec![self.clone(), self.derivative()];
        loop {
            let n = seq.len();
            if seq[n - 1].is_zero() {
                seq.pop();
                break;
            }
            if seq[n - 1].degree() == Some(0) {
                break;
            }
            let r = seq[n - 2].positive_pseudo_rem(&seq[n - 1]).neg();
            let g = r.content();
            seq.push(if g.is_zero() { r } else { r.div_exact_integer(&g) });
        }
        seq
    }

    /// `|lc(d)|^k · self mod d` with k large enough for an integer result; positive factor.
    fn positive_pseudo_rem(&self, d: &ZPoly) -> ZPoly {
        let lc = d.leading().abs();
        let dd = d.degree().expect("nonzero");
        let mut r = self.clone();
        while let Some(rd) = r.degree() {
            if rd < dd {
                break;
            }
            let t = r.leading();
            // r ← |lc|·r − sign(lc)·t·s^(rd−dd)·d
            let sign = if d.leading().is_negative() { -BigInt::one() } else { BigInt::one() };
            let shifted = ZPoly::monomial(t * sign, rd - dd).mul(d);
            r = r.scale(&lc).sub(&shifted);
        }
        r
    }

    /// How many distinct real roots lie in the open interval `(lo, hi)`; `None` stands for ∓∞.
    /// Endpoints must not be roots.
    pub fn count_real_roots(&self, lo: Option<&BigRational>, hi: Option<&BigRational>) -> usize {
        // Descartes' rule of signs settles the half-lines at once when the coefficients change
        // sign at most once: no sign change, no root; one, exactly one (and it is simple).
        let zero = BigRational::zero();
        let half_line = match (lo, hi) {
            (Some(a), None) if *a == zero => Some((self.sign_changes(false), 0)),
            (None, Some(b)) if *b == zero => {
                Some((self.sign_changes(true), usize::from(self.coeffs().first().is_some_and(Zero::is_zero))))
            }
            _ => None,
        };
        if let Some((changes, at_zero)) = half_line {
            if changes <= 1 {
                return changes + at_zero;
            }
            // The distinct roots are the square-free part's.
            let p = if lo.is_some() { self.clone() } else { self.reflect() };
            let v = p.s_valuation();
            let p = p.shift_down(v);
            let square_free = if p.degree() > Some(0) && !crate::modular::certainly_coprime(&p, &p.derivative()) {
                exact_div_rational(&p, &p.gcd(&p.derivative()))
            } else {
                p
            };
            return square_free.positive_root_count() + at_zero;
        }
        let seq = self.sturm_sequence();
        let changes = |at: Option<&BigRational>, positive: bool| {
            sign_variations(
                seq.iter()
                    .map(|p| match at {
                        Some(x) => p.sign_at(x),
                        None => p.sign_at_infinity(positive),
                    })
                    .filter(|&s| s != 0),
            )
        };
        changes(lo, false).saturating_sub(changes(hi, true))
    }

    /// How many roots a square-free polynomial with `p(0) ≠ 0` has in (0, ∞), by the
    /// Vincent–Collins–Akritas method: Descartes' rule on the images of (0, 1) and (1, ∞) in
    /// (0, ∞), bisected until each image has no sign change (no root) or one (one root).
    /// Bisection stops at the roots' separation, which for a square-free polynomial is
    /// positive; a Sturm sequence grows integers of n times the coefficients' length, these
    /// Taylor shifts only by n bits per halving.
    pub fn positive_root_count(&self) -> usize {
        let Some(n) = self.degree() else { return 0 };
        debug_assert!(!self.coeffs()[0].is_zero(), "a root at 0");
        // (0, 1) of p, the point 1, and (0, 1) of x^n·p(1/x) (the roots above 1).
        let reversed = ZPoly::new(self.coeffs().iter().rev().cloned().collect());
        let at_one = usize::from(self.coeffs().iter().sum::<BigInt>().is_zero());
        let mut count = at_one;
        let mut stack = vec![self.coeffs().to_vec(), reversed.coeffs().to_vec()];
        while let Some(p) = stack.pop() {
            // The roots in (0, 1) of p are those in (0, ∞) of (x + 1)^n·p(1/(x + 1)).
            let mut image: Vec<BigInt> = p.iter().rev().cloned().collect();
            taylor_shift_one(&mut image);
            match sign_variations(image.iter().filter(|c| !c.is_zero()).map(Signed::is_positive)) {
                0 => continue,
                1 => {
                    count += 1;
                    continue;
                }
                _ => {}
            }
            // Halve: 2^n·p(x/2) on (0, 1) holds (0, ½); shifted by one, (½, 1).
            let mut left: Vec<BigInt> = p.iter().enumerate().map(|(k, c)| c << (n - k)).collect();
            let twos = left.iter().filter(|c| !c.is_zero()).map(|c| c.trailing_zeros().unwrap_or(0)).min().unwrap_or(0);
            for c in &mut left {
                *c >>= twos;
            }
            let mut right = left.clone();
            taylor_shift_one(&mut right);
            if right[0].is_zero() {
                // The midpoint is a root: p(x + 1) = x·r(x), and the other roots of (½, 1)
                // are r's in (0, 1).
                count += 1;
                right.remove(0);
            }
            stack.push(right);
            stack.push(left);
        }
        count
    }

    /// The square-free decomposition: `[f1, f2, …]` with `self = c · f1 · f2² · f3³ …`, each
    /// fᵢ square-free and coprime to the others (fᵢ = 1 when no root has multiplicity i).
    /// With R₁ = self and Rₖ₊₁ = gcd(Rₖ, Rₖ′), Sₖ = Rₖ/Rₖ₊₁ holds the roots of multiplicity ≥ k,
    /// and fₖ = Sₖ/Sₖ₊₁.
    pub fn square_free_factors(&self) -> Vec<ZPoly> {
        let mut r = vec![self.primitive()];
        while r.last().is_some_and(|p| p.degree() > Some(0)) {
            let p = r.last().expect("nonempty");
            r.push(p.gcd(&p.derivative()));
        }
        let s: Vec<ZPoly> = r.windows(2).map(|w| exact_div_rational(&w[0], &w[1])).collect();
        let one = ZPoly::constant(BigInt::one());
        (0..s.len())
            .map(|k| if k + 1 < s.len() { exact_div_rational(&s[k], &s[k + 1]) } else { s[k].clone() })
            .map(|f| if f.degree() == Some(0) { one.clone() } else { f })
            .collect()
    }
}

/// Sign changes in a sequence of signs (zeros already left out).
fn sign_variations<T: PartialEq>(signs: impl Iterator<Item = T>) -> usize {
    let signs: Vec<T> = signs.collect();
    signs.windows(2).filter(|w| w[0] != w[1]).count()
}

/// `p(x) ← p(x + 1)`, coefficients ascending (Horner's scheme for the shift, n² additions).
fn taylor_shift_one(c: &mut [BigInt]) {
    let n = c.len();
    for i in 0..n {
        for j in (i..n - 1).rev() {
            let (low, high) = c.split_at_mut(j + 1);
            low[j] += &high[0];
        }
    }
}

/// `n / d` for an exact divisor over the rationals, scaled to integers (primitive).
fn exact_div_rational(n: &ZPoly, d: &ZPoly) -> ZPoly {
    // Scale n so that the integer division is exact: by lc(d)^(deg n − deg d + 1).
    let Some(nd) = n.degree() else { return ZPoly::zero() };
    let dd = d.degree().expect("nonzero divisor");
    if nd < dd {
        return ZPoly::zero();
    }
    let scale = num_traits::pow(d.leading().abs(), nd - dd + 1);
    let q = n.scale(&scale).exact_div(d).expect("an exact divisor over the rationals");
    let g = q.content();
    if g.is_zero() { q } else { q.div_exact_integer(&g) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&x| BigInt::from(x)).collect())
    }
    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn routh_hurwitz() {
        assert!(p(&[2, 3, 1]).is_strictly_hurwitz()); // (s+1)(s+2)
        assert!(!p(&[-2, 1, 1]).is_strictly_hurwitz()); // (s−1)(s+2)
        assert!(!p(&[1, 0, 1]).is_strictly_hurwitz()); // s² + 1: on the axis
        assert!(!p(&[3, 2, 2, 1, 1]).is_strictly_hurwitz()); // s⁴+s³+2s²+2s+3: a zero in the first column
        assert!(p(&[1, 3, 3, 1]).is_strictly_hurwitz()); // (s+1)³
        assert!(!p(&[0, 1, 1]).is_strictly_hurwitz()); // root at 0
    }

    proptest::proptest! {
        /// The two Hurwitz tests agree: products of first- and second-order factors with
        /// roots on either side of the axis (and on it), and random polynomials.
        #[test]
        fn hermite_biehler_agrees_with_routh(
            factors in proptest::collection::vec((-3i64..40, -3i64..40, 1i64..60, proptest::bool::ANY), 1..18),
            random in proptest::collection::vec(1i64..1_000_000, 3..40),
        ) {
            let mut f = p(&[1]);
            for (a, b, c, quadratic) in factors {
                f = f.mul(&if quadratic { p(&[c, b, 1]) } else { p(&[a, 1]) });
            }
            for g in [f.clone(), f.mul(&f), ZPoly::new(random.iter().map(|&x| BigInt::from(x)).collect())] {
                proptest::prop_assert_eq!(g.interlaces_on_the_axis(), g.routh_hurwitz(), "{:?}", g);
            }
        }
    }

    #[test]
    fn hermite_biehler_on_known_polynomials() {
        for (c, hurwitz) in [
            (vec![1, 3, 3, 1], true),  // (s + 1)³
            (vec![2, 1, 1, 1], false), // a₁a₂ < a₀a₃
            (vec![1, 0, 1], false),    // on the axis
            (vec![2, 3, 1], true),
            (vec![3, 2, 2, 1, 1], false), // a zero in the Routh array's first column
            (vec![1, 2, 3, 4, 5, 6], false),
            (vec![1, 5, 10, 10, 5, 1], true), // (s + 1)⁵
        ] {
            assert_eq!(p(&c).interlaces_on_the_axis(), hurwitz, "{c:?}");
            assert_eq!(p(&c).routh_hurwitz(), hurwitz, "{c:?}");
        }
    }

    #[test]
    fn sturm_counts() {
        // (x−1)(x−2)(x+3) = x³ − 7x + 6
        let f = p(&[6, -7, 0, 1]);
        assert_eq!(f.count_real_roots(None, None), 3);
        assert_eq!(f.count_real_roots(Some(&q(0, 1)), None), 2);
        assert_eq!(f.count_real_roots(None, Some(&q(0, 1))), 1);
        assert_eq!(f.count_real_roots(Some(&q(3, 2)), Some(&q(5, 2))), 1);
        assert_eq!(p(&[1, 0, 1]).count_real_roots(None, None), 0);
    }

    #[test]
    fn sturm_counts_match_known_roots_and_descartes_shortcuts_agree() {
        use rand_core::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
        let mut next = |m: u64| ((rng.next_u64() >> 33) % m) as i64;
        for _ in 0..300 {
            // Known real roots (some repeated) times a factor without real roots.
            let count = 1 + next(6) as usize;
            let roots: Vec<i64> = (0..count).map(|_| next(11) - 5).collect();
            let mut f = p(&[1 + next(9), 0, 1]);
            if next(2) == 0 {
                f = f.mul(&p(&[1 + next(7), 1, 1 + next(3)])); // b² < 4ac: no real root
            }
            for &r in &roots {
                f = f.mul(&p(&[-r, 1]));
            }
            let positive = roots.iter().filter(|&&r| r > 0).collect::<std::collections::BTreeSet<_>>().len();
            let negative = roots.iter().filter(|&&r| r < 0).collect::<std::collections::BTreeSet<_>>().len();
            if !roots.contains(&0) {
                assert_eq!(f.count_real_roots(Some(&q(0, 1)), None), positive, "{f:?}");
                assert_eq!(f.count_real_roots(None, Some(&q(0, 1))), negative, "{f:?}");
            }
            // Distinct real roots between half-integers.
            let mut distinct = roots.clone();
            distinct.sort_unstable();
            distinct.dedup();
            for lo in -6..6 {
                let hi = lo + 3;
                let want = distinct.iter().filter(|&&r| 2 * r > 2 * lo + 1 && 2 * r < 2 * hi + 1).count();
                let got = f.count_real_roots(Some(&q(2 * lo + 1, 2)), Some(&q(2 * hi + 1, 2)));
                assert_eq!(got, want, "{f:?} on ({lo}.5, {hi}.5)");
            }
        }
    }

    #[test]
    fn positive_roots_close_together_and_at_bisection_points() {
        // Roots 1000/1001 and 1001/1002 (1e-6 apart), ½, 1, 3/4, 2 and 7, with −1 and a
        // complex pair: seven positive roots.
        let mut f = p(&[1, 1]).mul(&p(&[1, 1, 1]));
        for (num, den) in [(1000, 1001), (1001, 1002), (1, 2), (1, 1), (3, 4), (2, 1), (7, 1)] {
            f = f.mul(&p(&[-num, den]));
        }
        assert_eq!(f.positive_root_count(), 7);
        assert_eq!(f.count_real_roots(Some(&q(0, 1)), None), 7);
        assert_eq!(f.count_real_roots(None, Some(&q(0, 1))), 1);
        // Repeated, through the square-free part.
        assert_eq!(f.mul(&f).count_real_roots(Some(&q(0, 1)), None), 7);
        // Wilkinson's polynomial of degree 20: twenty positive roots.
        let w = (1..=20).fold(p(&[1]), |acc, r| acc.mul(&p(&[-r, 1])));
        assert_eq!(w.positive_root_count(), 20);
        assert_eq!(p(&[1, 0, 1]).positive_root_count(), 0);
        assert_eq!(p(&[5]).positive_root_count(), 0);
    }

    #[test]
    fn square_free() {
        // (x+1)(x−2)²(x+3)³
        let f = p(&[1, 1]).mul(&p(&[-2, 1])).mul(&p(&[-2, 1])).mul(&p(&[3, 1])).mul(&p(&[3, 1])).mul(&p(&[3, 1]));
        let parts = f.square_free_factors();
        assert_eq!(parts, vec![p(&[1, 1]), p(&[-2, 1]), p(&[3, 1])]);
        assert_eq!(p(&[2, 3, 1]).square_free_factors(), vec![p(&[2, 3, 1])]);
    }

    #[test]
    fn imaginary_axis_parts() {
        // p(s) = s² + 2s + 5: p(jω) = (5 − ω²) + j·2ω
        let (re, im) = p(&[5, 2, 1]).on_imaginary_axis();
        assert_eq!(re, p(&[5, 0, -1]));
        assert_eq!(im, p(&[0, 2]));
        assert_eq!(p(&[1, 2, 3]).reflect(), p(&[1, -2, 3]));
    }
}
