//! Sparse multivariate polynomials with integer coefficients.

use std::cmp::Ordering;

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};

use crate::{Mono, SymbolicLimit, display};

/// A polynomial in `s` and parameters with integer coefficients.
///
/// Invariant: terms are sorted by strictly decreasing monomial and no coefficient is zero,
/// so two equal polynomials have equal term lists.
#[derive(Clone, PartialEq, Eq, Debug, Default, Hash)]
pub struct MPoly {
    terms: Vec<(Mono, BigInt)>,
}

impl MPoly {
    /// The most terms a polynomial may have before symbolic work is given up.
    pub const MAX_TERMS: usize = 20_000;

    /// The zero polynomial.
    pub fn zero() -> MPoly {
        MPoly { terms: Vec::new() }
    }

    /// The constant `c`.
    pub fn constant(c: BigInt) -> MPoly {
        MPoly::term(Mono::ONE, c)
    }

    /// The single term `c · m`.
    pub fn term(m: Mono, c: BigInt) -> MPoly {
        if c.is_zero() { MPoly::zero() } else { MPoly { terms: vec![(m, c)] } }
    }

    /// Builds a polynomial from terms in any order, merging equal monomials.
    pub fn from_terms(mut terms: Vec<(Mono, BigInt)>) -> MPoly {
        terms.sort_unstable_by_key(|t| std::cmp::Reverse(t.0));
        let mut out: Vec<(Mono, BigInt)> = Vec::with_capacity(terms.len());
        for (m, c) in terms {
            match out.last_mut() {
                Some((lm, lc)) if *lm == m => *lc += c,
                _ => out.push((m, c)),
            }
        }
        out.retain(|(_, c)| !c.is_zero());
        MPoly { terms: out }
    }

    /// The terms, by decreasing monomial.
    pub fn terms(&self) -> &[(Mono, BigInt)] {
        &self.terms
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The leading (largest) term.
    pub fn leading(&self) -> Option<&(Mono, BigInt)> {
        self.terms.first()
    }

    /// Whether this polynomial is a single term.
    pub fn is_monomial(&self) -> bool {
        self.terms.len() == 1
    }

    fn merge(&self, other: &MPoly, negate_other: bool) -> MPoly {
        let mut out = Vec::with_capacity(self.terms.len() + other.terms.len());
        let (mut i, mut j) = (0, 0);
        let (a, b) = (&self.terms, &other.terms);
        let sign = |c: &BigInt| if negate_other { -c } else { c.clone() };
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                Ordering::Greater => {
                    out.push(a[i].clone());
                    i += 1;
                }
                Ordering::Less => {
                    out.push((b[j].0, sign(&b[j].1)));
                    j += 1;
                }
                Ordering::Equal => {
                    let c = if negate_other { &a[i].1 - &b[j].1 } else { &a[i].1 + &b[j].1 };
                    if !c.is_zero() {
                        out.push((a[i].0, c));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend(a[i..].iter().cloned());
        out.extend(b[j..].iter().map(|(m, c)| (*m, sign(c))));
        MPoly { terms: out }
    }

    /// `self + other`.
    pub fn add(&self, other: &MPoly) -> MPoly {
        self.merge(other, false)
    }

    /// `self - other`.
    pub fn sub(&self, other: &MPoly) -> MPoly {
        self.merge(other, true)
    }

    /// `-self`.
    pub fn neg(&self) -> MPoly {
        MPoly { terms: self.terms.iter().map(|(m, c)| (*m, -c)).collect() }
    }

    /// `self · other`, or the limit that stopped it.
    pub fn mul(&self, other: &MPoly) -> Result<MPoly, SymbolicLimit> {
        if self.is_zero() || other.is_zero() {
            return Ok(MPoly::zero());
        }
        if other.is_monomial() {
            let (m, c) = &other.terms[0];
            return self.mul_term(m, c);
        }
        if self.is_monomial() {
            let (m, c) = &self.terms[0];
            return other.mul_term(m, c);
        }
        if self.terms.len().saturating_mul(other.terms.len()) > 16 * Self::MAX_TERMS {
            return Err(SymbolicLimit::Terms);
        }
        let mut products = Vec::with_capacity(self.terms.len() * other.terms.len());
        for (ma, ca) in &self.terms {
            for (mb, cb) in &other.terms {
                products.push((ma.mul(mb)?, ca * cb));
            }
        }
        let p = MPoly::from_terms(products);
        if p.terms.len() > Self::MAX_TERMS {
            return Err(SymbolicLimit::Terms);
        }
        Ok(p)
    }

    /// `self · c · m`; multiplying by a monomial keeps the term order.
    pub fn mul_term(&self, m: &Mono, c: &BigInt) -> Result<MPoly, SymbolicLimit> {
        if c.is_zero() {
            return Ok(MPoly::zero());
        }
        let terms = self.terms.iter().map(|(tm, tc)| Ok((tm.mul(m)?, tc * c))).collect::<Result<_, SymbolicLimit>>()?;
        Ok(MPoly { terms })
    }

    /// The gcd of all coefficients (positive; zero for the zero polynomial).
    pub fn integer_content(&self) -> BigInt {
        let mut g = BigInt::zero();
        for (_, c) in &self.terms {
            g = crate::integer::gcd(&g, c);
            if g.is_one() {
                break;
            }
        }
        g
    }

    /// The monomial gcd of all terms (1 for the zero polynomial).
    pub fn monomial_content(&self) -> Mono {
        let mut it = self.terms.iter();
        let Some((first, _)) = it.next() else {
            return Mono::ONE;
        };
        it.fold(*first, |g, (m, _)| g.gcd(m))
    }

    /// The largest exponent of each variable over all terms.
    pub fn degree_bound(&self) -> Mono {
        self.terms.iter().fold(Mono::ONE, |b, (m, _)| b.lcm(m))
    }

    /// Divides every term by `m` and `c`, which must divide them exactly.
    pub fn div_term_exact(&self, m: &Mono, c: &BigInt) -> MPoly {
        MPoly {
            terms: self
                .terms
                .iter()
                .map(|(tm, tc)| (tm.div(m).expect("monomial divides every term"), tc / c))
                .collect(),
        }
    }

    /// `self / divisor` when the division is exact in the integer polynomial ring, else `None`.
    pub fn exact_div(&self, divisor: &MPoly) -> Option<MPoly> {
        let (dm, dc) = divisor.leading()?;
        if self.is_zero() {
            return Some(MPoly::zero());
        }
        if divisor.terms.len() > self.terms.len() {
            return None;
        }
        // Cheap necessary conditions first: the extreme terms of a product are the products
        // of the extreme terms, and no variable's degree can exceed the dividend's.
        let (tm, tc) = self.terms.last().expect("nonzero");
        let (dtm, dtc) = divisor.terms.last().expect("nonzero");
        if tm.div(dtm).is_none() || !(tc % dtc).is_zero() || self.leading().and_then(|(m, _)| m.div(dm)).is_none() {
            return None;
        }
        let bound = self.degree_bound();
        if !divisor.degree_bound().fits_under(&bound) {
            return None;
        }
        let mut rest = self.clone();
        let mut quotient = Vec::new();
        while let Some((m, c)) = rest.leading() {
            let qm = m.div(dm)?;
            if !qm.fits_under(&bound) {
                return None;
            }
            let (qc, r) = c.div_rem(dc);
            if !r.is_zero() {
                return None;
            }
            // The quotient's terms come out in decreasing order, so the list stays sorted.
            rest = rest.sub(&divisor.mul_term(&qm, &qc).ok()?);
            quotient.push((qm, qc));
            if quotient.len() > Self::MAX_TERMS {
                return None;
            }
        }
        Some(MPoly { terms: quotient })
    }

    /// The coefficients of `s^0, s^1, …` as polynomials in the parameters alone.
    pub fn by_s_power(&self) -> Vec<MPoly> {
        let Some((lead, _)) = self.leading() else {
            return Vec::new();
        };
        let mut out = vec![Vec::new(); lead.s_power() as usize + 1];
        for (m, c) in &self.terms {
            let mut p = *m;
            p.0[0] = 0;
            out[m.s_power() as usize].push((p, c.clone()));
        }
        out.into_iter().map(|t| MPoly { terms: t }).collect()
    }

    /// Substitutes `values[i-1]` for parameter `i`, giving the coefficients of `s^0, s^1, …`.
    pub fn substitute(&self, values: &[BigRational]) -> Vec<BigRational> {
        let Some((lead, _)) = self.leading() else {
            return Vec::new();
        };
        let mut out = vec![BigRational::zero(); lead.s_power() as usize + 1];
        for (m, c) in &self.terms {
            let mut t = BigRational::from_integer(c.clone());
            for (var, &e) in m.0.iter().enumerate().skip(1) {
                if e > 0 {
                    t *= num_traits::pow(values[var - 1].clone(), e as usize);
                }
            }
            out[m.s_power() as usize] += t;
        }
        out
    }

    /// Renders the polynomial grouped by descending power of `s`, e.g. `b*s^3 + (k1+k2)*s`.
    /// `names[i-1]` names parameter `i`.
    pub fn display(&self, names: &[String]) -> String {
        let groups = self.by_s_power();
        display::signed_sum(groups.iter().enumerate().rev().filter(|(_, c)| !c.is_zero()).map(|(power, coef)| {
            if coef.is_monomial() {
                let (m, c) = &coef.terms[0];
                let mut factors = monomial_factors(m, names);
                if !c.abs().is_one() || factors.is_empty() {
                    factors.insert(0, c.abs().to_string());
                }
                (c.is_negative(), display::term(&factors.join("*"), power))
            } else {
                (false, display::term(&format!("({})", coef.display_flat(names)), power))
            }
        }))
    }

    /// Renders a polynomial in the parameters alone, without spaces: `k1+k2`, `2*b*c-k`.
    fn display_flat(&self, names: &[String]) -> String {
        let mut out = String::new();
        for (i, (m, c)) in self.terms.iter().enumerate() {
            if c.is_negative() {
                out.push('-');
            } else if i > 0 {
                out.push('+');
            }
            let mut factors = Vec::new();
            if !c.abs().is_one() || m.is_one() {
                factors.push(c.abs().to_string());
            }
            factors.extend(monomial_factors(m, names));
            out.push_str(&factors.join("*"));
        }
        out
    }
}

fn monomial_factors(m: &Mono, names: &[String]) -> Vec<String> {
    m.0.iter()
        .enumerate()
        .skip(1)
        .filter(|&(_, &e)| e > 0)
        .map(|(var, &e)| {
            let name = names.get(var - 1).map_or("?", String::as_str);
            if e == 1 { name.to_owned() } else { format!("{name}^{e}") }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names() -> Vec<String> {
        ["b", "c", "k1", "k2"].map(String::from).to_vec()
    }
    fn v(var: usize) -> MPoly {
        MPoly::term(Mono::var(var, 1), BigInt::one())
    }
    fn s() -> MPoly {
        v(0)
    }

    #[test]
    fn display_groups_by_power_of_s() {
        let (b, c, k1, k2) = (v(1), v(2), v(3), v(4));
        let s2 = s().mul(&s()).unwrap();
        let s3 = s2.mul(&s()).unwrap();
        let den = b.mul(&s3).unwrap().add(&c.mul(&s2).unwrap()).add(&k1.add(&k2).mul(&s()).unwrap());
        assert_eq!(den.display(&names()), "b*s^3 + c*s^2 + (k1+k2)*s");
        let p = k1.mul(&k2).unwrap().sub(&MPoly::constant(3.into()).mul(&s()).unwrap());
        assert_eq!(p.display(&names()), "-3*s + k1*k2");
        assert_eq!(MPoly::constant((-7).into()).display(&names()), "-7");
    }

    #[test]
    fn exact_division_recovers_factors_and_rejects_non_factors() {
        let (b, c, k1) = (v(1), v(2), v(3));
        let f = b.mul(&s()).unwrap().add(&c);
        let g = k1.add(&s()).add(&MPoly::constant(2.into()));
        let fg = f.mul(&g).unwrap();
        assert_eq!(fg.exact_div(&f), Some(g.clone()));
        assert_eq!(fg.exact_div(&g), Some(f.clone()));
        assert_eq!(fg.add(&MPoly::constant(1.into())).exact_div(&f), None);
        assert_eq!(f.exact_div(&fg), None);
    }
}
