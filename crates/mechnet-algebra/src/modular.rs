//! Polynomial gcd over the integers by images modulo word-sized primes (Brown's dense
//! modular algorithm): the gcd modulo each prime is computed in machine arithmetic, the
//! images are joined by the Chinese remainder theorem until they stop changing, and trial
//! division proves the result. No integer gcd of large numbers and no coefficient growth
//! of a remainder sequence occur on the way.

use num_bigint::{BigInt, Sign};
use num_traits::One;

use crate::ZPoly;

/// Arithmetic modulo a prime below 2³¹, so that a product fits a `u64`.
#[derive(Clone, Copy)]
pub(crate) struct Field {
    p: u64,
}

impl Field {
    pub(crate) fn new(p: u64) -> Field {
        Field { p }
    }

    /// `a·b mod p` for `a, b < p`. (A quotient from the product in floating point was
    /// measured twice as slow as the hardware division here.)
    pub(crate) fn mul(self, a: u64, b: u64) -> u64 {
        a * b % self.p
    }

    pub(crate) fn prime(self) -> u64 {
        self.p
    }

    pub(crate) fn add(self, a: u64, b: u64) -> u64 {
        let c = a + b;
        if c >= self.p { c - self.p } else { c }
    }

    pub(crate) fn sub(self, a: u64, b: u64) -> u64 {
        if a >= b { a - b } else { a + self.p - b }
    }

    /// `1/a` for `a ≠ 0` (Fermat).
    pub(crate) fn inv(self, a: u64) -> u64 {
        let (mut r, mut base, mut e) = (1, a, self.p - 2);
        while e > 0 {
            if e & 1 == 1 {
                r = self.mul(r, base);
            }
            base = self.mul(base, base);
            e >>= 1;
        }
        r
    }

    /// `c mod p` in `0..p`.
    pub(crate) fn reduce(self, c: &BigInt) -> u64 {
        let r = c.magnitude().iter_u32_digits().rev().fold(0u64, |r, d| ((r << 32) | u64::from(d)) % self.p);
        if c.sign() == Sign::Minus && r != 0 { self.p - r } else { r }
    }

    /// The image of `a`, trimmed (it may lose its leading terms).
    fn image(self, a: &ZPoly) -> Vec<u64> {
        let mut v: Vec<u64> = a.coeffs().iter().map(|c| self.reduce(c)).collect();
        while v.last() == Some(&0) {
            v.pop();
        }
        v
    }

    /// The monic gcd of two nonzero trimmed images (Euclid over GF(p)).
    fn monic_gcd(self, mut x: Vec<u64>, mut y: Vec<u64>) -> Vec<u64> {
        if x.len() < y.len() {
            std::mem::swap(&mut x, &mut y);
        }
        while !y.is_empty() {
            let inv = self.inv(*y.last().expect("nonzero"));
            while x.len() >= y.len() {
                let f = self.mul(*x.last().expect("nonzero"), inv);
                let shift = x.len() - y.len();
                for (i, &yc) in y.iter().enumerate() {
                    x[shift + i] = self.sub(x[shift + i], self.mul(f, yc));
                }
                while x.last() == Some(&0) {
                    x.pop();
                }
                if x.is_empty() {
                    break;
                }
            }
            std::mem::swap(&mut x, &mut y);
        }
        let inv = self.inv(*x.last().expect("nonzero"));
        x.iter().map(|&c| self.mul(c, inv)).collect()
    }
}

/// Primes below 2³¹ (and above 2³⁰), descending from the largest.
pub(crate) fn primes() -> impl Iterator<Item = u64> {
    ((1u64 << 30)..(1u64 << 31)).rev().filter(|&n| is_prime(n))
}

/// Deterministic Miller–Rabin for n < 3.2·10⁹ (bases 2, 3, 5, 7).
fn is_prime(n: u64) -> bool {
    if n < 2 || n.is_multiple_of(2) {
        return n == 2;
    }
    let (mut d, mut r) = (n - 1, 0);
    while d.is_multiple_of(2) {
        d /= 2;
        r += 1;
    }
    let f = Field::new(n);
    'bases: for a in [2u64, 3, 5, 7] {
        if a % n == 0 {
            continue;
        }
        let mut x = {
            let (mut acc, mut base, mut e) = (1u64, a, d);
            while e > 0 {
                if e & 1 == 1 {
                    acc = f.mul(acc, base);
                }
                base = f.mul(base, base);
                e >>= 1;
            }
            acc
        };
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..r {
            x = f.mul(x, x);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// Integers known modulo a growing product of primes, kept in its symmetric range and
/// joined one image at a time (Garner's form of the Chinese remainder theorem).
pub(crate) struct Crt {
    values: Vec<BigInt>,
    modulus: BigInt,
}

impl Crt {
    /// The integers whose residues modulo `f`'s prime are `image`.
    pub(crate) fn new(f: Field, image: &[u64]) -> Crt {
        let half = f.p / 2;
        let values = image.iter().map(|&c| if c > half { BigInt::from(c) - f.p } else { BigInt::from(c) }).collect();
        Crt { values, modulus: BigInt::from(f.p) }
    }

    /// Joins the residues modulo one more prime; returns whether any value changed.
    pub(crate) fn join(&mut self, f: Field, image: &[u64]) -> bool {
        let m_inv = f.inv(f.reduce(&self.modulus));
        let pm = &self.modulus * f.p;
        let half = &pm >> 1;
        let mut changed = false;
        for (h, &r) in self.values.iter_mut().zip(image) {
            let t = f.mul(f.sub(r, f.reduce(h)), m_inv);
            if t == 0 {
                continue;
            }
            changed = true;
            *h += &self.modulus * t;
            if *h > half {
                *h -= &pm;
            }
        }
        self.modulus = pm;
        changed
    }

    pub(crate) fn values(&self) -> &[BigInt] {
        &self.values
    }

    pub(crate) fn into_values(self) -> Vec<BigInt> {
        self.values
    }
}

/// True when `a` and `b` (nonzero) are certainly coprime over the rationals: modulo one
/// prime that keeps both degrees their gcd is constant. False means "maybe not".
pub(crate) fn certainly_coprime(a: &ZPoly, b: &ZPoly) -> bool {
    let f = Field::new(primes().next().expect("a prime below 2^31"));
    let (x, y) = (f.image(a), f.image(b));
    x.len() == a.coeffs().len() && y.len() == b.coeffs().len() && f.monic_gcd(x, y).len() == 1
}

/// The gcd of two polynomials of positive degree, primitive with a positive leading
/// coefficient, and the cofactors `a/gcd` and `b/gcd`.
pub(crate) fn gcd(a: &ZPoly, b: &ZPoly) -> (ZPoly, ZPoly, ZPoly) {
    let gamma = crate::integer::gcd(&a.leading(), &b.leading());
    // The candidate γ/lc(G)·G and its degree.
    let mut candidate: Option<Crt> = None;
    let mut degree = a.coeffs().len().min(b.coeffs().len());
    for p in primes() {
        let f = Field::new(p);
        let (x, y) = (f.image(a), f.image(b));
        if x.len() != a.coeffs().len() || y.len() != b.coeffs().len() {
            continue; // p divides a leading coefficient
        }
        let g = f.monic_gcd(x, y);
        if g.len() == 1 {
            return (ZPoly::constant(BigInt::one()), a.clone(), b.clone());
        }
        if g.len() > degree {
            continue; // an unlucky prime: the true gcd has lower degree
        }
        let scale = f.reduce(&gamma);
        let image: Vec<u64> = g.iter().map(|&c| f.mul(c, scale)).collect();
        match candidate.as_mut() {
            Some(h) if g.len() == degree => {
                if !h.join(f, &image)
                    && let Some(g) = proven(a, b, h.values())
                {
                    return g;
                }
            }
            _ => {
                // The first image, or one of lower degree than all before: start again.
                degree = g.len();
                candidate = Some(Crt::new(f, &image));
            }
        }
    }
    unreachable!("there are more primes below 2^31 than any gcd needs")
}

/// The primitive part of `h` and the cofactors, when it divides both `a` and `b`.
fn proven(a: &ZPoly, b: &ZPoly, h: &[BigInt]) -> Option<(ZPoly, ZPoly, ZPoly)> {
    let g = ZPoly::new(h.to_vec()).primitive();
    let qa = a.exact_div(&g)?;
    let qb = b.exact_div(&g)?;
    Some((g, qa, qb))
}

#[cfg(test)]
mod tests {
    use super::*;

    use num_integer::Integer;
    use num_traits::Zero;
    use proptest::prelude::*;

    fn p(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&x| BigInt::from(x)).collect())
    }

    /// The pseudo-remainder `lc(d)^(deg a - deg d + 1) · a mod d`.
    fn pseudo_rem(a: &ZPoly, d: &ZPoly) -> ZPoly {
        let dd = d.degree().expect("nonzero divisor");
        let lc = d.leading();
        let mut r = a.coeffs().to_vec();
        while r.len() > dd && !r.is_empty() {
            let top = r.len() - 1;
            let t = r[top].clone();
            for x in r.iter_mut() {
                *x *= &lc;
            }
            for (i, dc) in d.coeffs().iter().enumerate() {
                r[top - dd + i] -= &t * dc;
            }
            while r.last().is_some_and(Zero::is_zero) {
                r.pop();
            }
        }
        ZPoly::new(r)
    }

    /// The gcd by the primitive remainder sequence: slow, and independent of the images.
    fn prs_gcd(a: &ZPoly, b: &ZPoly) -> ZPoly {
        let (mut a, mut b) = (a.primitive(), b.primitive());
        if a.degree() < b.degree() {
            std::mem::swap(&mut a, &mut b);
        }
        while !b.is_zero() {
            if b.degree() == Some(0) {
                return p(&[1]);
            }
            let r = pseudo_rem(&a, &b).primitive();
            a = b;
            b = r;
        }
        a
    }

    fn poly(max_len: usize) -> impl Strategy<Value = ZPoly> {
        prop::collection::vec(-1_000_000_000_000i64..1_000_000_000_000, 1..max_len)
            .prop_map(|c| ZPoly::new(c.into_iter().map(BigInt::from).collect()))
    }

    proptest! {
        #[test]
        fn agrees_with_the_remainder_sequence(g in poly(5), u in poly(6), v in poly(6)) {
            let (a, b) = (g.mul(&u), g.mul(&v));
            prop_assume!(a.degree() > Some(0) && b.degree() > Some(0));
            prop_assert_eq!(a.gcd(&b), prs_gcd(&a, &b));
        }
    }

    #[test]
    fn primes_are_prime() {
        let first: Vec<u64> = primes().take(3).collect();
        assert_eq!(first, [2147483647, 2147483629, 2147483587]);
        assert!(!is_prime(2147483649)); // 3 · 715827883
        assert!((2..200u64).filter(|&n| is_prime(n)).count() == 46);
    }

    #[test]
    fn reduction_handles_signs_and_sizes() {
        let f = Field::new(2147483647);
        let big: BigInt = BigInt::from(3).pow(200u32);
        let expected = big.mod_floor(&BigInt::from(2147483647u64));
        assert_eq!(BigInt::from(f.reduce(&big)), expected);
        assert_eq!(BigInt::from(f.reduce(&-&big)), (-&big).mod_floor(&BigInt::from(2147483647u64)));
        assert_eq!(f.reduce(&BigInt::from(-1)), 2147483646);
    }

    #[test]
    fn gcd_of_products_with_large_coefficients() {
        // Factors with coefficients far beyond one prime, so several images are joined.
        let big = |k: u32| BigInt::from(7).pow(k) + 1;
        let g = ZPoly::new(vec![big(40), -big(33), big(51)]).primitive();
        let u = ZPoly::new(vec![big(20), BigInt::from(3), -big(25)]);
        let v = ZPoly::new(vec![-big(29), big(31), BigInt::from(1), big(12)]);
        let (a, b) = (g.mul(&u), g.mul(&v));
        assert_eq!(gcd(&a, &b), (g.clone(), u.clone(), v.clone()));
        assert_eq!(gcd(&a.mul(&p(&[6])), &b).0, g);
        assert_eq!(gcd(&u, &v).0, p(&[1]));
        // A leading coefficient divisible by the first prime.
        let q = p(&[1, 2147483647]);
        assert_eq!(gcd(&q.mul(&p(&[3, 1])), &q.mul(&p(&[5, 1]))).0, q);
    }
}
