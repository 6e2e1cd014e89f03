//! Poles and stability of a vehicle model: an exact verdict from the characteristic
//! polynomial, and the poles from the balanced state matrix.

use mechnet_algebra::{BigInt, BigRational, QMat, ZPoly};
use mechnet_vehicle::StateSpace;
use nalgebra::DMatrix;
use num_complex::Complex64;
use num_traits::ToPrimitive;
use serde::Serialize;

/// A pole.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pole {
    /// Real part, 1/s.
    pub re: f64,
    /// Imaginary part, rad/s.
    pub im: f64,
}

/// The stability class.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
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
#[derive(Clone, Debug, Serialize)]
pub struct StabilityReport {
    /// Stable, marginal or unstable (exact).
    pub stability: Stability,
    /// Why, in words.
    pub cause: String,
    /// Multiplicity of the pole at s = 0.
    pub zero_poles: usize,
    /// Number of poles on the imaginary axis away from 0 (counted with multiplicity).
    pub axis_poles: usize,
    /// The characteristic polynomial's coefficients, ascending, as exact integers.
    pub characteristic: Vec<String>,
}

/// Decides stability exactly from det(sI − A) of the exact state matrix
/// ([`mechnet_vehicle::exact_state_matrix`]).
///
/// With χ = s^m·q, q(0) ≠ 0: h = gcd(q(s), q(−s)) holds the roots symmetric about the axis
/// (all axis roots among them) and r = q/h has none, so Routh–Hurwitz decides r. h = H(s²)
/// has its roots on the axis, all simple, iff H's roots are real, negative and simple (Sturm).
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
    StabilityReport {
        stability,
        cause,
        zero_poles: m,
        axis_poles: 2 * hd,
        characteristic: chi.coeffs().iter().map(ToString::to_string).collect(),
    }
}

/// The eigenvalues of the balanced state matrix (real Schur form with an iteration cap),
/// sorted by real part then imaginary part.
pub fn poles(ss: &StateSpace) -> Option<Vec<Pole>> {
    eigenvalues(ss.a.clone()).map(|e| e.into_iter().map(|z| Pole { re: z.re, im: z.im }).collect())
}

fn eigenvalues(mut a: DMatrix<f64>) -> Option<Vec<Complex64>> {
    if a.nrows() == 0 {
        return Some(Vec::new());
    }
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut a);
    let schur = nalgebra::linalg::Schur::try_new(a, f64::EPSILON, 10_000)?;
    let mut e: Vec<Complex64> = schur.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Some(e)
}

/// Numeric roots of an integer polynomial, from its companion matrix.
pub(crate) fn polynomial_roots(p: &ZPoly) -> Vec<Complex64> {
    let Some(n) = p.degree() else { return Vec::new() };
    if n == 0 {
        return Vec::new();
    }
    let lead = p.leading();
    let c: Vec<f64> =
        p.coeffs().iter().map(|x| (BigRational::new(x.clone(), lead.clone())).to_f64().unwrap_or(0.0)).collect();
    let mut m = DMatrix::<f64>::zeros(n, n);
    for i in 1..n {
        m[(i, i - 1)] = 1.0;
    }
    for i in 0..n {
        m[(i, n - 1)] = -c[i];
    }
    eigenvalues(m).unwrap_or_default()
}
