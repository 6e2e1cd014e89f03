//! Poles and stability of a vehicle model: an exact verdict from the characteristic
//! polynomial, and the poles from the balanced state matrix.

use mechnet_algebra::{BigInt, BigRational, QMat, ZPoly};
use mechnet_vehicle::StateSpace;
use nalgebra::DMatrix;

use crate::certify::{self, POLE_TOLERANCE};
use crate::numeric::{NumericError, eigenvalues};
use num_complex::Complex64;
use num_traits::ToPrimitive;
use serde::Serialize;

/// A pole.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Pole {
    /// Real part, 1/s.
    pub re: f64,
    /// Imaginary part, rad/s.
    pub im: f64,
}

impl Pole {
    /// Its natural frequency |p|/2π, Hz.
    pub fn hz(&self) -> f64 {
        self.re.hypot(self.im) / std::f64::consts::TAU
    }

    /// Its damping ratio −Re p/|p| (`None` for a pole at 0).
    pub fn damping_ratio(&self) -> Option<f64> {
        let w = self.re.hypot(self.im);
        (w > 0.0).then(|| -self.re / w)
    }
}

/// The stability class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, schemars::JsonSchema)]
pub enum Stability {
    /// Every pole in the open left half-plane.
    #[serde(rename = "stable")]
    Stable,
    /// Poles on the imaginary axis, all simple; none to the right.
    #[serde(rename = "marginally stable")]
    Marginal,
    /// A pole in the right half-plane, or a repeated pole on the axis.
    #[serde(rename = "unstable")]
    Unstable,
}

impl Stability {
    /// As shown to users.
    pub fn as_str(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Marginal => "marginally stable",
            Stability::Unstable => "unstable",
        }
    }
}

/// The verdict and what it rests on.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct StabilityReport {
    /// Stable, marginal or unstable (exact).
    pub stability: Stability,
    /// Why, in words.
    pub cause: String,
    /// Multiplicity of the pole at s = 0.
    pub zero_poles: usize,
    /// Number of poles on the imaginary axis away from 0 (counted with multiplicity).
    pub axis_poles: usize,
    /// The characteristic polynomial det(sI − A); in JSON `characteristic`, its coefficients
    /// ascending as exact integers (strings).
    #[serde(rename = "characteristic", serialize_with = "exact_coefficients")]
    #[schemars(with = "Vec<String>")]
    pub chi: ZPoly,
}

fn exact_coefficients<S: serde::Serializer>(chi: &ZPoly, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(chi.coeffs().iter().map(ToString::to_string))
}

/// Decides stability exactly from det(sI − A) of the exact state matrix
/// ([`mechnet_vehicle::exact_state_matrix`]).
///
/// With χ = s^m·q, q(0) ≠ 0: h = gcd(q(s), q(−s)) holds the roots symmetric about the axis
/// (all axis roots among them) and r = q/h has none, so Routh–Hurwitz decides r. h = H(s²)
/// has its roots on the axis, all simple, iff H's roots are real, negative and simple
/// (counted exactly).
pub fn stability(exact_a: &QMat) -> StabilityReport {
    let chi = exact_a.characteristic_polynomial();
    let m = chi.s_valuation();
    let q = chi.shift_down(m);
    let h = q.gcd(&q.reflect());
    let r = q.exact_div(&h).or_else(|| q.scale(&num_traits::pow(h.leading(), q.coeffs().len())).exact_div(&h));
    let rest_hurwitz = r.as_ref().is_some_and(|r| r.is_strictly_hurwitz());
    let big_h = h.even_part_in_square();
    let hd = big_h.degree().unwrap_or(0);
    let zero = BigRational::from_integer(BigInt::from(0));
    let h_simple = big_h.gcd(&big_h.derivative()).degree() == Some(0);
    let h_negative_real = big_h.count_real_roots(None, Some(&zero)) == hd;
    let axis_ok = hd == 0 || (h_simple && h_negative_real);
    let (stability, cause) = if !rest_hurwitz || (hd > 0 && !h_negative_real) {
        (Stability::Unstable, "a pole in the right half-plane".to_owned())
    } else if !axis_ok {
        (Stability::Unstable, "a repeated pole on the imaginary axis".to_owned())
    } else if m >= 2 {
        (
            Stability::Unstable,
            format!(
                "a pole of multiplicity {m} at s = 0: the body drifts freely (the strut has no static stiffness and transmits no force at rest)"
            ),
        )
    } else if m == 1 && hd > 0 {
        (Stability::Marginal, "a simple pole at s = 0 (the strut has no static stiffness, so the body can sit at any height) and undamped modes on the imaginary axis".to_owned())
    } else if m == 1 {
        (
            Stability::Marginal,
            "a simple pole at s = 0: the strut has no static stiffness, so the body can sit at any height".to_owned(),
        )
    } else if hd > 0 {
        (Stability::Marginal, "undamped modes: simple poles on the imaginary axis".to_owned())
    } else {
        (Stability::Stable, "every pole is in the open left half-plane".to_owned())
    };
    StabilityReport { stability, cause, zero_poles: m, axis_poles: 2 * hd, chi }
}

/// The poles of `ss`, each certified against the exact characteristic polynomial of the same
/// model (`exact`, from [`stability`]) to [`POLE_TOLERANCE`]: the exact pole count at s = 0 is
/// placed there exactly, poles the exact analysis puts on the imaginary axis are placed on it
/// (where their inclusion disk reaches it), and a pole f64 cannot place to six digits is an
/// error rather than a number.
pub fn certified_poles(ss: &StateSpace, exact: &StabilityReport) -> Result<Vec<Pole>, NumericError> {
    let mut z = eigenvalues(&ss.a)?;
    if z.len() != exact.chi.degree().unwrap_or(0) {
        return Err(NumericError::OutOfRange);
    }
    // The exact number of poles at the origin: the computed ones nearest it.
    z.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let m = exact.zero_poles;
    let rest: Vec<Complex64> = z[m..].to_vec();
    let q = exact.chi.shift_down(m);
    let radii = certify::inclusion_radii(&q, &rest);
    if let Some((i, &r)) =
        radii.iter().enumerate().filter(|(_, r)| **r > POLE_TOLERANCE).max_by(|a, b| a.1.total_cmp(b.1))
    {
        return Err(NumericError::UncertifiedPole { re: rest[i].re, im: rest[i].im, radius: r });
    }
    let mut poles: Vec<Pole> = vec![Pole { re: 0.0, im: 0.0 }; m];
    // Poles on the axis: the exact count, nearest it relative to their size, whose disks reach it.
    let mut by_axis: Vec<usize> = (0..rest.len()).collect();
    by_axis.sort_by(|&a, &b| (rest[a].re.abs() / rest[a].norm()).total_cmp(&(rest[b].re.abs() / rest[b].norm())));
    let on_axis: Vec<usize> =
        by_axis.into_iter().take(exact.axis_poles).filter(|&i| rest[i].re.abs() <= radii[i] * rest[i].norm()).collect();
    for (i, p) in rest.iter().enumerate() {
        let re = if on_axis.contains(&i) { 0.0 } else { p.re };
        poles.push(Pole { re, im: p.im });
    }
    poles.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Ok(poles)
}

/// The eigenvalues of the balanced state matrix (real Schur form with an iteration cap),
/// sorted by real part then imaginary part.
pub fn poles(ss: &StateSpace) -> Result<Vec<Pole>, NumericError> {
    eigenvalues(&ss.a).map(|e| e.into_iter().map(|z| Pole { re: z.re, im: z.im }).collect())
}

/// The roots of `p`, those that are exactly at 0 or on the imaginary axis placed there: `p`'s
/// factor symmetric under s ↦ −s, gcd(q(s), q(−s)) = H(s²), has its axis roots at the
/// negative real roots of H, whose number is found exactly (by Sturm's sequence) and whose
/// nearest numeric roots become s = ±j√(−x); the rest are [`polynomial_roots`]'. Sorted by
/// real part, then imaginary part.
pub fn placed_roots(p: &ZPoly) -> Vec<Complex64> {
    let Some(_) = p.degree() else { return Vec::new() };
    let m = p.s_valuation();
    let q = p.shift_down(m);
    let h = q.gcd(&q.reflect());
    let rest = q.exact_div(&h);
    let mut roots = vec![Complex64::new(0.0, 0.0); m];
    match (h.degree(), rest) {
        (Some(d), Some(rest)) if d > 0 && d % 2 == 0 => {
            let big_h = h.even_part_in_square();
            let zero = BigRational::from_integer(BigInt::from(0));
            let on_axis = big_h.count_real_roots(None, Some(&zero));
            let mut xs = polynomial_roots(&big_h);
            // The negative real roots: the `on_axis` nearest the negative real axis.
            xs.sort_by(|a, b| {
                let off = |z: &Complex64| if z.re < 0.0 { z.im.abs() / z.norm() } else { f64::INFINITY };
                off(a).total_cmp(&off(b))
            });
            for (k, x) in xs.iter().enumerate() {
                if k < on_axis {
                    let root = Complex64::new(0.0, (-x.re).sqrt());
                    roots.extend([root, root.conj()]);
                } else {
                    let root = x.sqrt();
                    roots.extend([root, -root]);
                }
            }
            roots.extend(polynomial_roots(&rest));
        }
        _ => roots.extend(polynomial_roots(&q)),
    }
    roots.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    roots
}

/// Numeric roots of an integer polynomial, from its companion matrix after the substitution
/// s = σ·t (σ a power of two near the geometric mean of the roots' sizes), made exactly, so
/// that coefficients of any size reach f64 without overflow. Empty if they cannot.
pub fn polynomial_roots(p: &ZPoly) -> Vec<Complex64> {
    let Some(n) = p.degree() else { return Vec::new() };
    let v = p.s_valuation();
    if n == v {
        return vec![Complex64::new(0.0, 0.0); n];
    }
    let c = p.coeffs();
    // log2 |c_v / c_n| / (n − v): the roots' geometric mean size, as a power of two.
    let bits = |x: &BigInt| x.bits() as i64;
    let k = (bits(&c[v]) - bits(&c[n])).div_euclid((n - v) as i64);
    let sigma = |j: usize| -> BigRational {
        let two = BigRational::from_integer(BigInt::from(2));
        num_traits::pow(if k >= 0 { two } else { two.recip() }, (k.unsigned_abs() as usize) * j)
    };
    // t-coefficients c_j σ^j / (c_n σ^n), monic.
    let lead = BigRational::from_integer(c[n].clone()) * sigma(n);
    let t: Vec<f64> = (0..n)
        .map(|j| (BigRational::from_integer(c[j].clone()) * sigma(j) / &lead).to_f64().unwrap_or(f64::NAN))
        .collect();
    let mut m = DMatrix::<f64>::zeros(n, n);
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    for i in 0..n {
        m[(i, n - 1)] = -t[i];
    }
    let scale = 2f64.powi(k as i32);
    eigenvalues(&m).map(|e| e.into_iter().map(|z| z * scale).collect()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(coeffs: &[i64]) -> ZPoly {
        ZPoly::new(coeffs.iter().map(|&c| BigInt::from(c)).collect())
    }

    /// s·(s² + 1200)(s + 40)(s² − 4): the zero at 0, ±j√1200 exactly on the axis (their real
    /// parts 0, not a rounding's 10⁻¹⁵), ±2 and −40.
    #[test]
    fn roots_on_the_axis_are_placed_on_it() {
        // (s² + 1200)(s + 40) = s³ + 40s² + 1200s + 48000; times (s² − 4), times s.
        let cubic = [48000, 1200, 40, 1];
        let mut p = vec![0i64; 7];
        for (i, &a) in cubic.iter().enumerate() {
            for (j, &b) in [-4i64, 0, 1].iter().enumerate() {
                p[i + j + 1] += a * b;
            }
        }
        let roots = placed_roots(&poly(&p));
        assert_eq!(roots.len(), 6);
        let on_axis: Vec<&Complex64> = roots.iter().filter(|z| z.im != 0.0).collect();
        assert_eq!(on_axis.len(), 2);
        for z in on_axis {
            assert_eq!(z.re, 0.0);
            assert!((z.im.abs() - 1200f64.sqrt()).abs() < 1e-12 * 1200f64.sqrt());
        }
        let mut real: Vec<f64> = roots.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
        real.sort_by(f64::total_cmp);
        let expected = [-40.0, -2.0, 0.0, 2.0];
        for (r, e) in real.iter().zip(expected) {
            assert!((r - e).abs() < 1e-12 * (1.0 + e.abs()), "{real:?}");
        }
    }
}
