//! Symbolic rational functions: ratios of [`MPoly`] with the cheap common factors cancelled.

use num_traits::{One, Signed};

use crate::{MPoly, SymbolicLimit};

/// A rational function `N/D` of `s` and the parameters, both with integer coefficients.
///
/// Invariant: `D ≠ 0`; `N` and `D` share no monomial factor (no common power of `s` or of a
/// parameter); their integer contents are jointly coprime; `D`'s leading term is positive.
/// Common polynomial factors are cancelled when [`SymbolicFn::cancel_factors`] is given them
/// (the reduction passes the sub-results it combined); others may remain.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct SymbolicFn {
    /// The numerator.
    pub num: MPoly,
    /// The denominator.
    pub den: MPoly,
}

impl SymbolicFn {
    /// `num/den` with monomial and integer content cancelled, or `None` when `den` is zero.
    pub fn new(num: MPoly, den: MPoly) -> Option<SymbolicFn> {
        if den.is_zero() {
            return None;
        }
        if num.is_zero() {
            return Some(SymbolicFn::zero());
        }
        let m = num.monomial_content().gcd(&den.monomial_content());
        let mut c = crate::integer::gcd(&num.integer_content(), &den.integer_content());
        if den.leading().is_some_and(|(_, lc)| lc.is_negative()) {
            c = -c;
        }
        if m.is_one() && c.is_one() {
            return Some(SymbolicFn { num, den });
        }
        Some(SymbolicFn { num: num.div_term_exact(&m, &c), den: den.div_term_exact(&m, &c) })
    }

    /// The zero function `0/1`.
    pub fn zero() -> SymbolicFn {
        SymbolicFn { num: MPoly::zero(), den: MPoly::constant(One::one()) }
    }

    /// Whether this is the zero function.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// Most term-by-term work one trial division may cost; larger candidates are skipped.
    const TRIAL_DIVISION_BUDGET: usize = 1 << 20;

    /// Divides numerator and denominator by each candidate that divides both, as often as it does.
    /// Trial divisions that would cost more than a fixed budget are skipped.
    pub fn cancel_factors(mut self, candidates: &[&MPoly]) -> SymbolicFn {
        for f in candidates {
            if f.terms().len() < 2 {
                continue; // monomials and constants are already cancelled
            }
            let work = self.num.terms().len().max(self.den.terms().len()).saturating_mul(f.terms().len());
            if work > Self::TRIAL_DIVISION_BUDGET {
                continue;
            }
            // Monomial and integer factors are cancelled separately (and may already be gone),
            // so only the candidate's primitive, monomial-free part is tried.
            let f = f.div_term_exact(&f.monomial_content(), &f.integer_content());
            while let (Some(n), Some(d)) = (self.num.exact_div(&f), self.den.exact_div(&f)) {
                self = SymbolicFn::new(n, d).expect("nonzero denominator");
            }
        }
        self
    }

    /// `self + other`, sharing a denominator where the two have one.
    pub fn add(&self, other: &SymbolicFn) -> Result<SymbolicFn, SymbolicLimit> {
        if self.is_zero() {
            return Ok(other.clone());
        }
        if other.is_zero() {
            return Ok(self.clone());
        }
        // Split each denominator into its monomial part and the rest: d = m·r. Monomial parts
        // combine by lcm; equal rests are shared instead of multiplied.
        let (ma, mb) = (self.den.monomial_content(), other.den.monomial_content());
        let g = ma.gcd(&mb);
        let one = One::one();
        let ra = self.den.div_term_exact(&ma, &one);
        let rb = other.den.div_term_exact(&mb, &one);
        let (fa, fb) = (mb.div(&g).expect("gcd divides"), ma.div(&g).expect("gcd divides"));
        let result = if ra == rb {
            let num = self.num.mul_term(&fa, &one)?.add(&other.num.mul_term(&fb, &one)?);
            SymbolicFn::new(num, self.den.mul_term(&fa, &one)?)
        } else {
            let num = self.num.mul(&rb)?.mul_term(&fa, &one)?.add(&other.num.mul(&ra)?.mul_term(&fb, &one)?);
            SymbolicFn::new(num, self.den.mul(&rb)?.mul_term(&fa, &one)?)
        };
        let result = result.expect("nonzero denominator");
        // A sum can have as many terms as both operands: the limit products have is kept here
        // too, or a long ladder's numerator grows without bound (2.5 times the memory every
        // two elements).
        if result.num.terms().len() > MPoly::MAX_TERMS {
            return Err(SymbolicLimit::Terms);
        }
        // With operands in lowest terms, a common factor of the sum can only come from a
        // factor the two rests share; when one rest is a constant there is none.
        if ra != rb && (ra.is_monomial() || rb.is_monomial()) {
            return Ok(result);
        }
        Ok(result.cancel_factors(&[&self.den, &other.den]))
    }

    /// `1 / self`; the zero function's reciprocal is taken as zero (callers check first).
    pub fn recip(&self) -> SymbolicFn {
        SymbolicFn::new(self.den.clone(), self.num.clone()).unwrap_or_else(SymbolicFn::zero)
    }

    /// `self · other`.
    pub fn mul(&self, other: &SymbolicFn) -> Result<SymbolicFn, SymbolicLimit> {
        let r = SymbolicFn::new(self.num.mul(&other.num)?, self.den.mul(&other.den)?).expect("nonzero");
        Ok(r.cancel_factors(&[&self.num, &self.den, &other.num, &other.den]))
    }

    /// `self / other`, or `None` when `other` is zero.
    pub fn div(&self, other: &SymbolicFn) -> Result<Option<SymbolicFn>, SymbolicLimit> {
        if other.is_zero() {
            return Ok(None);
        }
        let r = SymbolicFn::new(self.num.mul(&other.den)?, self.den.mul(&other.num)?).expect("nonzero");
        Ok(Some(r.cancel_factors(&[&self.num, &self.den, &other.num, &other.den])))
    }

    /// Renders as `N / D` with the parentheses the precedence needs, and `N` alone when `D = 1`.
    pub fn display(&self, names: &[String]) -> String {
        crate::display::ratio(self.num.display(names), self.den.display(names))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BigInt, Mono};

    fn v(var: usize) -> SymbolicFn {
        SymbolicFn::new(MPoly::term(Mono::var(var, 1), BigInt::one()), MPoly::constant(BigInt::one())).unwrap()
    }
    fn spring(var: usize) -> SymbolicFn {
        SymbolicFn::new(MPoly::term(Mono::var(var, 1), BigInt::one()), MPoly::term(Mono::var(0, 1), BigInt::one()))
            .unwrap()
    }
    fn series(a: &SymbolicFn, b: &SymbolicFn) -> SymbolicFn {
        a.mul(b).unwrap().div(&a.add(b).unwrap()).unwrap().unwrap()
    }
    fn names() -> Vec<String> {
        ["b", "c", "k1", "k2"].map(String::from).to_vec()
    }

    #[test]
    fn paper_series_layout_eq_11() {
        // (c | k1) -- (b | k2), with s·b the inerter.
        let s = v(0);
        let left = v(2).add(&spring(3)).unwrap();
        let right = s.mul(&v(1)).unwrap().add(&spring(4)).unwrap();
        let q = series(&left, &right);
        assert_eq!(q.num.display(&names()), "b*c*s^3 + b*k1*s^2 + c*k2*s + k1*k2");
        assert_eq!(q.den.display(&names()), "b*s^3 + c*s^2 + (k1+k2)*s");
    }

    #[test]
    fn repeated_subnetwork_factor_cancels() {
        // (k1 -- k2) | (k1 -- k2) = 2 k1 k2 / ((k1 + k2) s)
        let a = series(&spring(3), &spring(4));
        let q = a.add(&a).unwrap();
        assert_eq!(q.display(&names()), "2*k1*k2 / ((k1+k2)*s)");
    }
}
