//! The gcd of large integers by Lehmer's algorithm: Euclid's quotients are found from the
//! leading 62 bits in machine words, and the big numbers are updated once per run of
//! quotients instead of once per bit (binary gcd) or per quotient (Euclid).

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{Signed, ToPrimitive, Zero};

/// The gcd of `a` and `b`, nonnegative.
pub(crate) fn gcd(a: &BigInt, b: &BigInt) -> BigInt {
    let (mut a, mut b) = (a.abs(), b.abs());
    if a < b {
        std::mem::swap(&mut a, &mut b);
    }
    while b.bits() > 62 {
        let shift = a.bits() - 62;
        let digits = |n: &BigInt| (n >> shift).to_i64().expect("62 bits");
        let (mut x, mut y) = (digits(&a), digits(&b));
        // Knuth's Algorithm L: the cosequence (A B; C D) while the quotient of the leading
        // digits is the true quotient of the numbers, whatever their lower bits. Every
        // entry stays below 2⁶² in size; a checked step that would not ends the run.
        let (mut ca, mut cb, mut cc, mut cd) = (1i64, 0i64, 0i64, 1i64);
        while y + cc != 0 && y + cd != 0 {
            let q = (x + ca) / (y + cc);
            if q != (x + cb) / (y + cd) {
                break;
            }
            let step = |u: i64, v: i64| q.checked_mul(v).and_then(|qv| u.checked_sub(qv));
            let (Some(nc), Some(nd), Some(ny)) = (step(ca, cc), step(cb, cd), step(x, y)) else {
                break;
            };
            (ca, cc, cb, cd, x, y) = (cc, nc, cd, nd, y, ny);
        }
        if cb == 0 {
            let r = a.mod_floor(&b);
            a = std::mem::replace(&mut b, r);
        } else {
            let next_a = &a * ca + &b * cb;
            b = &a * cc + &b * cd;
            a = next_a;
        }
    }
    if b.is_zero() {
        return a;
    }
    let r = a.mod_floor(&b).to_u64().expect("below b");
    BigInt::from(r.gcd(&b.to_u64().expect("62 bits")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn big(digits: &[u64]) -> BigInt {
        digits.iter().fold(BigInt::zero(), |acc, &d| (acc << 64) + d)
    }

    proptest! {
        #[test]
        fn agrees_with_the_binary_gcd(
            x in prop::collection::vec(any::<u64>(), 0..12),
            y in prop::collection::vec(any::<u64>(), 0..12),
            f in prop::collection::vec(any::<u64>(), 0..6),
            negate in any::<bool>(),
        ) {
            // A common factor, so that gcds are not all 1.
            let (f, x, y) = (big(&f) + 1, big(&x), big(&y));
            let b: BigInt = &y * &f;
            let (a, b) = (&x * &f, if negate { -b } else { b });
            prop_assert_eq!(gcd(&a, &b), a.gcd(&b));
        }
    }

    #[test]
    fn edge_cases() {
        let n = BigInt::from(3).pow(300);
        assert_eq!(gcd(&n, &BigInt::zero()), n);
        assert_eq!(gcd(&BigInt::zero(), &-&n), n);
        assert_eq!(gcd(&n, &(&n * 7)), n);
        assert_eq!(gcd(&(&n + 1), &n), BigInt::from(1));
        // Consecutive Fibonacci numbers: every quotient 1, the longest runs.
        let (mut f0, mut f1) = (BigInt::from(0), BigInt::from(1));
        for _ in 0..1000 {
            (f0, f1) = (f1.clone(), f0 + f1);
        }
        assert_eq!(gcd(&f1, &f0), BigInt::from(1));
        assert_eq!(gcd(&(&f1 * &n), &(&f0 * &n)), n);
    }
}
