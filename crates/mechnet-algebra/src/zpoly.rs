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

    /// The pseudo-remainder `lc(d)^(deg a - deg d + 1) · a mod d`.
    fn pseudo_rem(&self, d: &ZPoly) -> ZPoly {
        let dd = d.degree().expect("nonzero divisor");
        let lc = d.leading();
        let mut r = self.coeffs.clone();
        while r.len() > dd && !r.is_empty() {
            let top = r.len() - 1;
            let t = r[top].clone();
            for x in r.iter_mut() {
                *x *= &lc;
            }
            for (i, dc) in d.coeffs.iter().enumerate() {
                r[top - dd + i] -= &t * dc;
            }
            while r.last().is_some_and(Zero::is_zero) {
                r.pop();
            }
        }
        ZPoly::new(r)
    }

    /// The greatest common divisor, primitive with a positive leading coefficient
    /// (primitive polynomial remainder sequence; the integer content is not included).
    pub fn gcd(&self, other: &ZPoly) -> ZPoly {
        let (mut a, mut b) = (self.primitive(), other.primitive());
        if a.degree() < b.degree() {
            std::mem::swap(&mut a, &mut b);
        }
        while !b.is_zero() {
            if b.degree() == Some(0) {
                return ZPoly::constant(BigInt::one());
            }
            let r = a.pseudo_rem(&b).primitive();
            a = b;
            b = r;
        }
        a
    }

    /// The gcd, like [`ZPoly::gcd`], taking shortcuts first: powers of `s` are split off,
    /// a constant operand gives a constant gcd, and coprimality modulo a large prime proves
    /// coprimality over the rationals (a common factor would survive reduction mod p when
    /// both leading coefficients do), so the exact remainder sequence runs only when a
    /// common factor is likely.
    pub fn gcd_fast(&self, other: &ZPoly) -> ZPoly {
        if self.is_zero() {
            return other.primitive();
        }
        if other.is_zero() {
            return self.primitive();
        }
        let (va, vb) = (self.s_valuation(), other.s_valuation());
        let s_part = ZPoly::monomial(BigInt::one(), va.min(vb));
        let (a, b) = (self.shift_down(va), other.shift_down(vb));
        if a.degree() == Some(0) || b.degree() == Some(0) || coprime_mod_p(&a, &b) {
            return s_part;
        }
        s_part.mul(&a.gcd(&b))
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
            g = g.gcd(&r);
        }
    }
    g
}

/// The Mersenne prime 2⁶¹ − 1.
const P: u64 = (1 << 61) - 1;

fn mulmod(a: u64, b: u64) -> u64 {
    ((a as u128 * b as u128) % P as u128) as u64
}

fn powmod(mut a: u64, mut e: u64) -> u64 {
    let mut r = 1;
    while e > 0 {
        if e & 1 == 1 {
            r = mulmod(r, a);
        }
        a = mulmod(a, a);
        e >>= 1;
    }
    r
}

fn reduce_mod_p(p: &ZPoly) -> Vec<u64> {
    let modulus = BigInt::from(P);
    p.coeffs.iter().map(|c| c.mod_floor(&modulus).to_u64().expect("reduced below p")).collect()
}

/// True when `a` and `b` are certainly coprime over the rationals: their images mod p keep
/// their degrees and have a constant gcd. False means "maybe not".
fn coprime_mod_p(a: &ZPoly, b: &ZPoly) -> bool {
    let (mut x, mut y) = (reduce_mod_p(a), reduce_mod_p(b));
    if x.last() == Some(&0) || y.last() == Some(&0) {
        return false;
    }
    if x.len() < y.len() {
        std::mem::swap(&mut x, &mut y);
    }
    // Euclid over GF(p); `y` is kept trimmed and nonzero.
    while y.len() > 1 {
        let inv = powmod(*y.last().expect("nonzero"), P - 2);
        while x.len() >= y.len() {
            let f = mulmod(*x.last().expect("nonzero"), inv);
            let shift = x.len() - y.len();
            for (i, &yc) in y.iter().enumerate() {
                x[shift + i] = (x[shift + i] + P - mulmod(f, yc)) % P;
            }
            while x.last() == Some(&0) {
                x.pop();
            }
            if x.is_empty() {
                return false; // y divides x: a common factor of positive degree mod p
            }
        }
        std::mem::swap(&mut x, &mut y);
    }
    true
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
        ] {
            assert_eq!(a.gcd_fast(&b), a.gcd(&b).primitive().mul(&ZPoly::constant(1.into())), "{a:?} {b:?}");
        }
        assert!(coprime_mod_p(&p(&[1, 0, 1]), &p(&[2, 1])));
        assert!(!coprime_mod_p(&p(&[2, 3, 1]), &p(&[3, 5, 2])));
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
