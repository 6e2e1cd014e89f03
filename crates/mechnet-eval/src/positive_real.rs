//! Positive-realness of a rational admittance, decided exactly.
//!
//! Criterion (Chen & Smith; see docs/evaluation.md): for Q = N/D with N, D coprime real
//! polynomials, Q is positive-real iff N + D is strictly Hurwitz and Re Q(jω) ≥ 0 for all real
//! ω. Re Q(jω) has the sign of P(ω) = Re N(jω)·Re D(jω) + Im N(jω)·Im D(jω), an even
//! polynomial P(ω) = R(ω²); R ≥ 0 on [0, ∞) iff R's leading coefficient is positive (or R = 0)
//! and no root of odd multiplicity lies in (0, ∞) — counted by a Sturm sequence.

use mechnet_algebra::{BigRational, RationalFn, ZPoly};
use num_complex::Complex64;
use num_traits::{Signed, Zero};
use serde::Serialize;

use crate::stability::polynomial_roots;

/// Evidence that an admittance is not positive-real.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Witness {
    /// Re Q(jω) < 0 at this ω (rad/s), checked exactly at a rational ω².
    NegativeRealPart {
        /// Angular frequency, rad/s.
        omega: f64,
        /// Re Q(jω) there.
        real_part: f64,
    },
    /// A pole in the open right half-plane.
    RightHalfPlanePole {
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// A pole on the imaginary axis that is repeated or has a negative residue.
    ImaginaryAxisPole {
        /// Angular frequency, rad/s.
        omega: f64,
    },
    /// Q grows faster than s at infinity, or like −s.
    PoleAtInfinity,
}

/// The verdict, with a witness when negative.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PositiveReal {
    /// Whether Q is positive-real.
    pub positive_real: bool,
    /// Why not, when not.
    pub witness: Option<Witness>,
}

/// Decides whether `q` is positive-real.
pub fn positive_real(q: &RationalFn) -> PositiveReal {
    let (n, d) = (q.num(), q.den());
    let r = real_part_polynomial(n, d);
    let real_part_ok = nonnegative_on_half_line(&r);
    let hurwitz = n.add(d).is_strictly_hurwitz();
    if hurwitz && real_part_ok {
        return PositiveReal { positive_real: true, witness: None };
    }
    let witness = if !real_part_ok { negative_real_part_witness(q, &r) } else { pole_witness(n, d) };
    PositiveReal { positive_real: false, witness: Some(witness) }
}

/// R with R(ω²) = Re N(jω)·Re D(jω) + Im N(jω)·Im D(jω).
fn real_part_polynomial(n: &ZPoly, d: &ZPoly) -> ZPoly {
    let (en, on) = n.on_imaginary_axis();
    let (ed, od) = d.on_imaginary_axis();
    en.mul(&ed).add(&on.mul(&od)).even_part_in_square()
}

fn nonnegative_on_half_line(r: &ZPoly) -> bool {
    if r.is_zero() {
        return true;
    }
    if r.leading().is_negative() {
        return false;
    }
    let zero = BigRational::zero();
    // Odd-multiplicity roots are where R changes sign.
    r.square_free_factors().iter().enumerate().filter(|(i, f)| i % 2 == 0 && f.degree() > Some(0)).all(|(_, f)| {
        let v = f.s_valuation();
        f.shift_down(v).count_real_roots(Some(&zero), None) == 0
    })
}

/// A rational x = ω² ≥ 0 with R(x) < 0, from numeric roots checked exactly.
fn negative_real_part_witness(q: &RationalFn, r: &ZPoly) -> Witness {
    let mut candidates: Vec<f64> = vec![0.0, 1e-6, 1.0, 1e6, 1e12];
    for root in polynomial_roots(r) {
        if root.im.abs() <= 1e-9 * root.re.abs().max(1.0) && root.re > 0.0 {
            for f in [1.0 - 1e-6, 1.0 + 1e-6, 1.0 - 1e-3, 1.0 + 1e-3, 0.5, 2.0] {
                candidates.push(root.re * f);
            }
        }
    }
    let best = candidates
        .iter()
        .filter_map(|&x| {
            let xr = BigRational::from_float(x)?;
            let v = r.eval_exact(&xr);
            v.is_negative().then_some(x)
        })
        .next();
    let x = best.unwrap_or(1.0);
    let omega = x.sqrt();
    let real_part = q.eval(Complex64::new(0.0, omega)).re;
    Witness::NegativeRealPart { omega, real_part }
}

fn pole_witness(n: &ZPoly, d: &ZPoly) -> Witness {
    let (dn, dd) = (n.degree().unwrap_or(0), d.degree().unwrap_or(0));
    if dn > dd + 1 || (dn == dd + 1 && (n.leading().is_negative() != d.leading().is_negative())) {
        return Witness::PoleAtInfinity;
    }
    let roots = polynomial_roots(d);
    if let Some(p) = roots.iter().filter(|z| z.re > 0.0).max_by(|a, b| a.re.total_cmp(&b.re)) {
        return Witness::RightHalfPlanePole { re: p.re, im: p.im };
    }
    // Otherwise a pole on the axis: the root of D nearest to it.
    let p = roots.iter().min_by(|a, b| a.re.abs().total_cmp(&b.re.abs())).copied().unwrap_or_default();
    Witness::ImaginaryAxisPole { omega: p.im.abs() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rf(num: &[i64], den: &[i64]) -> RationalFn {
        let p = |c: &[i64]| ZPoly::new(c.iter().map(|&x| mechnet_algebra::BigInt::from(x)).collect());
        RationalFn::new(p(num), p(den)).unwrap()
    }

    #[test]
    fn passive_struts_are_positive_real() {
        assert!(positive_real(&rf(&[24000, 1200, 20], &[0, 1])).positive_real); // k/s + c + bs
        assert!(positive_real(&rf(&[1, 0, 1], &[0, 1])).positive_real); // lossless s + 1/s
        assert!(positive_real(&rf(&[5], &[1])).positive_real);
    }

    #[test]
    fn non_positive_real_admittances_have_witnesses() {
        // (1000 s² + 5000 s + 100000)/(s² + 5 s + 400): Re < 0 near ω² ≈ 400.
        let w = positive_real(&rf(&[100000, 5000, 1000], &[400, 5, 1]));
        assert!(!w.positive_real);
        let Some(Witness::NegativeRealPart { omega, real_part }) = w.witness else { panic!("{w:?}") };
        assert!(real_part < 0.0 && omega > 10.0 && omega < 30.0, "{omega} {real_part}");
        // −s: Re = 0 on the axis but a pole at infinity with negative residue.
        assert_eq!(positive_real(&rf(&[0, -1], &[1])).witness, Some(Witness::PoleAtInfinity));
        // 1/(s − 1): a right-half-plane pole (Re Q(jω) = −1/(1+ω²) < 0 too).
        assert!(!positive_real(&rf(&[1], &[-1, 1])).positive_real);
        // 1/s²: a double pole at 0.
        assert!(!positive_real(&rf(&[1], &[0, 0, 1])).positive_real);
    }
}
