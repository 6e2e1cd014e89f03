//! Monomials: exponent vectors over a fixed set of variables, as many as a network that gets a
//! symbolic form can have parameters.

use crate::SymbolicLimit;

/// How many variables a monomial holds: `s` (index 0) and up to `MAX_VARS - 1` parameters —
/// one per element of the largest network given a symbolic form (64 elements), so that the
/// number of parameters is never what stops one: the number of terms is.
pub const MAX_VARS: usize = 65;

/// A monomial `s^e0 · p1^e1 · … `, stored as exponents; variable 0 is always `s`.
///
/// The order is lexicographic with `s` most significant, so sorting terms by
/// monomial groups them by power of `s`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Mono(pub [u8; MAX_VARS]);

impl Ord for Mono {
    /// Lexicographic on the exponents (one comparison of the bytes).
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.cmp(&other.0)
    }
}

impl Default for Mono {
    fn default() -> Mono {
        Mono::ONE
    }
}

impl PartialOrd for Mono {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Mono {
    /// The largest exponent a variable may carry.
    pub const MAX_EXPONENT: u8 = u8::MAX;

    /// The monomial 1.
    pub const ONE: Mono = Mono([0; MAX_VARS]);

    /// The monomial `x_var^exp`.
    pub fn var(var: usize, exp: u8) -> Mono {
        let mut m = Mono::ONE;
        m.0[var] = exp;
        m
    }

    /// The power of `s`.
    pub fn s_power(&self) -> u8 {
        self.0[0]
    }

    /// Product of two monomials.
    pub fn mul(&self, other: &Mono) -> Result<Mono, SymbolicLimit> {
        let mut out = [0u8; MAX_VARS];
        for (o, (a, b)) in out.iter_mut().zip(self.0.iter().zip(&other.0)) {
            *o = a.checked_add(*b).ok_or(SymbolicLimit::Exponent)?;
        }
        Ok(Mono(out))
    }

    /// `self / other` when `other` divides `self`.
    pub fn div(&self, other: &Mono) -> Option<Mono> {
        let mut out = [0u8; MAX_VARS];
        for (o, (a, b)) in out.iter_mut().zip(self.0.iter().zip(&other.0)) {
            *o = a.checked_sub(*b)?;
        }
        Some(Mono(out))
    }

    /// The greatest common divisor: the smaller exponent of each variable.
    pub fn gcd(&self, other: &Mono) -> Mono {
        let mut out = [0u8; MAX_VARS];
        for (o, (a, b)) in out.iter_mut().zip(self.0.iter().zip(&other.0)) {
            *o = (*a).min(*b);
        }
        Mono(out)
    }

    /// Whether every exponent of `self` is at most the corresponding one of `bound`.
    pub fn fits_under(&self, bound: &Mono) -> bool {
        self.0.iter().zip(&bound.0).all(|(a, b)| a <= b)
    }

    /// The larger exponent of each variable.
    pub fn lcm(&self, other: &Mono) -> Mono {
        let mut out = [0u8; MAX_VARS];
        for (o, (a, b)) in out.iter_mut().zip(self.0.iter().zip(&other.0)) {
            *o = (*a).max(*b);
        }
        Mono(out)
    }

    /// Whether this is the monomial 1.
    pub fn is_one(&self) -> bool {
        self.0.iter().all(|&e| e == 0)
    }
}
