//! Dense polynomials in `s` with integer coefficients, and their exact gcd.

use num_bigint::BigInt;
use num_complex::Complex64;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

use crate::display;

/// A polynomial `c0 + c1·s + c2·s² + …` with integer coefficients.
///
/// Invariant: the highest stored coefficient is nonzero (the zero polynomial stores none).
#[derive(Clone, PartialEq, Eq, Debug, Default, Hash)]
pub struct ZPoly {
    coeffs: Vec<BigInt>,
}

impl ZPoly {
    /// Builds a polynomial from ascending coefficients.
    pub fn new(mut coeffs: Vec<BigInt>) -> ZPoly {
        while coeffs.last().is_some_and(Zero::is_zero) {
            coeffs.pop();
        }
        ZPoly { coeffs }
    }

    /// The zero polynomial.
    pub fn zero() -> ZPoly {
        ZPoly { coeffs: Vec::new() }
    }

    /// The constant `c`.
    pub fn constant(c: BigInt) -> ZPoly {
        ZPoly::new(vec![c])
    }

    /// `c · s^power`.
    pub fn monomial(c: BigInt, power: usize) -> ZPoly {
        let mut coeffs = vec![BigInt::zero(); power];
        coeffs.push(c);
        ZPoly::new(coeffs)
    }

    /// The ascending coefficients.
    pub fn coeffs(&self) -> &[BigInt] {
        &self.coeffs
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// The degree, or `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.coeffs.len().checked_sub(1)
    }

    /// The leading coefficient (zero for the zero polynomial).
    pub fn leading(&self) -> BigInt {
        self.coeffs.last().cloned().unwrap_or_default()
    }

    /// The power of `s` that divides the polynomial (0 for the zero polynomial).
    pub fn s_valuation(&self) -> usize {
        self.coeffs.iter().position(|c| !c.is_zero()).unwrap_or(0)
    }

    /// Divides by `s^k`, which must divide the polynomial.
    pub fn shift_down(&self, k: usize) -> ZPoly {
        ZPoly { coeffs: self.coeffs[k.min(self.coeffs.len())..].to_vec() }
    }

    /// Multiplies by `s^k`.
    pub fn shift_up(&self, k: usize) -> ZPoly {
        if self.is_zero() || k == 0 {
            return self.clone();
        }
        let mut coeffs = vec![BigInt::zero(); k];
        coeffs.extend_from_slice(&self.coeffs);
        ZPoly { coeffs }
    }

    /// `self + other`.
    pub fn add(&self, other: &ZPoly) -> ZPoly {
        let n = self.coeffs.len().max(other.coeffs.len());
        let zero = BigInt::zero();
        ZPoly::new((0..n).map(|i| self.coeffs.get(i).unwrap_or(&zero) + other.coeffs.get(i).unwrap_or(&zero)).collect())
    }

    /// `self - other`.
    pub fn sub(&self, other: &ZPoly) -> ZPoly {
        self.add(&other.scale(&BigInt::from(-1)))
    }

    /// `self · other`.
    pub fn mul(&self, other: &ZPoly) -> ZPoly {
        if self.is_zero() || other.is_zero() {
            return ZPoly::zero();
        }
        let mut out = vec![BigInt::zero(); self.coeffs.len() + other.coeffs.len() - 1];
        for (i, a) in self.coeffs.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in other.coeffs.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        ZPoly::new(out)
    }

    /// `c · self`.
    pub fn scale(&self, c: &BigInt) -> ZPoly {
        ZPoly::new(self.coeffs.iter().map(|x| x * c).collect())
    }

    /// Divides every coefficient by `c`, which must divide them all.
    pub fn div_exact_integer(&self, c: &BigInt) -> ZPoly {
        ZPoly { coeffs: self.coeffs.iter().map(|x| x / c).collect() }
    }

    /// The gcd of the coefficients (positive; zero for the zero polynomial).
    pub fn content(&self) -> BigInt {
        content_of(self.coeffs.iter(), BigInt::zero())
    }

    /// The gcd of the coefficients of `self` and `other` together.
    pub fn joint_content(&self, other: &ZPoly) -> BigInt {
        content_of(other.coeffs.iter(), self.content())
    }

    /// The primitive part with a positive leading coefficient.
    pub fn primitive(&self) -> ZPoly {
        if self.is_zero() {
            return ZPoly::zero();
        }
        let mut g = self.content();
        if self.leading().is_negative() {
            g = -g;
        }
        self.div_exact_integer(&g)
    }

    /// The greatest common divisor, primitive with a positive leading coefficient (the
    /// integer content is not included).
    pub fn gcd(&self, other: &ZPoly) -> ZPoly {
        match self.common_factor(other) {
            Some((g, _, _)) => g,
            None if self.is_zero() && other.is_zero() => ZPoly::zero(),
            None => ZPoly::constant(BigInt::one()),
        }
    }

    /// The gcd, as [`ZPoly::gcd`], with the cofactors `self / gcd` and `other / gcd`, or
    /// `None` when the gcd is 1 (nothing to cancel).
    ///
    /// Shortcuts come first: powers of `s` are split off, a constant operand gives a constant
    /// gcd, and coprimality modulo one prime proves coprimality over the rationals (a common
    /// factor would survive reduction mod p when both leading coefficients do). Otherwise
    /// the gcd is found from images modulo primes (the `modular` module) and proved by the
    /// divisions that give the cofactors.
    pub fn common_factor(&self, other: &ZPoly) -> Option<(ZPoly, ZPoly, ZPoly)> {
        if self.is_zero() || other.is_zero() {
            let g = if self.is_zero() { other.primitive() } else { self.primitive() };
            if g.is_zero() || g.is_one() {
                return None;
            }
            let cofactor = |p: &ZPoly| p.exact_div(&g).expect("divides");
            return Some((g.clone(), cofactor(self), cofactor(other)));
        }
        let (va, vb) = (self.s_valuation(), other.s_valuation());
        let m = va.min(vb);
        let (a, b) = (self.shift_down(va), other.shift_down(vb));
        let (g, qa, qb) = if a.degree() == Some(0) || b.degree() == Some(0) || crate::modular::certainly_coprime(&a, &b)
        {
            if m == 0 {
                return None;
            }
            (ZPoly::constant(BigInt::one()), a, b)
        } else {
            crate::modular::gcd(&a, &b)
        };
        Some((g.shift_up(m), qa.shift_up(va - m), qb.shift_up(vb - m)))
    }

    /// −self.
    pub fn neg(&self) -> ZPoly {
        ZPoly::new(self.coeffs.iter().map(|c| -c).collect())
    }

    /// Whether the constant polynomial 1.
    pub fn is_one(&self) -> bool {
        self.coeffs.len() == 1 && self.coeffs[0].is_one()
    }

    /// `self / d` when `d` divides `self` exactly over the integers, else `None`.
    pub fn exact_div(&self, d: &ZPoly) -> Option<ZPoly> {
        let dd = d.degree()?;
        if self.is_zero() {
            return Some(ZPoly::zero());
        }
        let n = self.degree()?;
        if n < dd {
            return None;
        }
        let lc = d.leading();
        let mut r = self.coeffs.clone();
        let mut q = vec![BigInt::zero(); n - dd + 1];
        for k in (0..=n - dd).rev() {
            let (qk, rem) = r[k + dd].div_rem(&lc);
            if !rem.is_zero() {
                return None;
            }
            for (i, dc) in d.coeffs.iter().enumerate() {
                r[k + i] -= &qk * dc;
            }
            q[k] = qk;
        }
        r.iter().all(Zero::is_zero).then(|| ZPoly::new(q))
    }

    /// Exact evaluation at a rational point.
    pub fn eval_exact(&self, s: &BigRational) -> BigRational {
        let n = self.coeffs.len().saturating_sub(1);
        BigRational::new(self.homogeneous_at(s), num_traits::pow(s.denom().clone(), n))
    }

    /// b^n·p(a/b) for s = a/b in lowest terms (b > 0, n the degree), in integers by Horner's
    /// rule on Σ c_k a^k b^(n−k): no fraction is normalised on the way.
    pub fn homogeneous_at(&self, s: &BigRational) -> BigInt {
        let (a, b) = (s.numer(), s.denom());
        let Some((last, rest)) = self.coeffs.split_last() else { return BigInt::zero() };
        let mut acc = last.clone();
        let mut power = BigInt::one();
        for c in rest.iter().rev() {
            acc *= a;
            if b.is_one() {
                acc += c;
            } else {
                power *= b;
                acc += c * &power;
            }
        }
        acc
    }

    /// The coefficients divided by `scale`, each rounded to the nearest f64.
    pub fn to_f64_scaled(&self, scale: &BigInt) -> Vec<f64> {
        self.coeffs.iter().map(|c| BigRational::new(c.clone(), scale.clone()).to_f64().unwrap_or(f64::NAN)).collect()
    }

    /// Renders with descending powers, e.g. `480000*s^3 + 28800*s + 7`.
    pub fn display(&self) -> String {
        display::signed_sum(
            self.coeffs
                .iter()
                .enumerate()
                .rev()
                .filter(|(_, c)| !c.is_zero())
                .map(|(p, c)| (c.is_negative(), display::term(&c.abs().to_string(), p))),
        )
    }
}

/// The gcd of `start` and all of `coeffs`. Each coefficient is first reduced modulo the
/// running gcd, which is started from the smallest coefficient, so the cost stays linear in
/// the coefficients' size however large they are.
fn content_of<'a>(coeffs: impl Iterator<Item = &'a BigInt> + Clone, start: BigInt) -> BigInt {
    let mut g = start.abs();
    if g.is_zero() {
        match coeffs.clone().filter(|c| !c.is_zero()).min_by_key(|c| c.bits()) {
            Some(c) => g = c.abs(),
            None => return g,
        }
    }
    for c in coeffs {
        if g.is_one() {
            break;
        }
        if !c.is_zero() {
            let r = c % &g;
            g = crate::integer::gcd(&g, &r);
        }
    }
    g
}

/// Evaluates the polynomial with coefficients `coeffs` (ascending) at `s` by Horner's rule.
pub fn horner(coeffs: &[f64], s: Complex64) -> Complex64 {
    coeffs.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, &c| acc * s + c)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&x| BigInt::from(x)).collect())
    }

    #[test]
    fn gcd_finds_the_common_factor() {
        // (s+1)(s+2) and (s+1)(2s+3)
        let a = p(&[2, 3, 1]);
        let b = p(&[3, 5, 2]);
        assert_eq!(a.gcd(&b), p(&[1, 1]));
        assert_eq!(p(&[6, 12]).gcd(&p(&[0, 4])), p(&[1]));
        assert_eq!(p(&[0, 0, 3]).gcd(&p(&[0, 5])), p(&[0, 1]));
        assert_eq!(p(&[]).gcd(&p(&[2, 4])), p(&[1, 2]));
        for (a, b) in [
            (p(&[2, 3, 1]), p(&[3, 5, 2])),
            (p(&[0, 0, 3]), p(&[0, 5])),
            (p(&[6, 12]), p(&[0, 4])),
            (p(&[1, 0, 1]), p(&[2, 1])),
            (p(&[0, 0, 6, 6]), p(&[0, 0, 0, 4, 4])),
        ] {
            let g = a.gcd(&b);
            let (qa, qb) = match a.common_factor(&b) {
                Some((g2, qa, qb)) => {
                    assert_eq!(g2, g);
                    (qa, qb)
                }
                None => (a.clone(), b.clone()),
            };
            assert_eq!((g.mul(&qa), g.mul(&qb)), (a.clone(), b.clone()), "{a:?} {b:?}");
            assert_eq!(qa.gcd(&qb), p(&[1]), "{a:?} {b:?}");
        }
        assert!(crate::modular::certainly_coprime(&p(&[1, 0, 1]), &p(&[2, 1])));
        assert!(!crate::modular::certainly_coprime(&p(&[2, 3, 1]), &p(&[3, 5, 2])));
    }

    #[test]
    fn exact_division() {
        let a = p(&[2, 3, 1]);
        assert_eq!(a.exact_div(&p(&[1, 1])), Some(p(&[2, 1])));
        assert_eq!(a.exact_div(&p(&[1, 2])), None);
        assert_eq!(p(&[4, 6]).exact_div(&p(&[2])), Some(p(&[2, 3])));
    }

    #[test]
    fn display_descends() {
        assert_eq!(p(&[7, 0, -1, 3]).display(), "3*s^3 - s^2 + 7");
    }
}
