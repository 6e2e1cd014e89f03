//! Guards around floating-point linear algebra: every matrix handed to nalgebra is finite and
//! scaled by a power of two so that no norm can overflow (nalgebra's balancing loops forever on
//! an infinite norm, and its matrix exponential panics on a singular Padé denominator), and
//! every result is checked finite before it is used.

use nalgebra::{DMatrix, DVector};

use crate::simulate::MAX_CANCELLATION;
use num_complex::Complex64;

/// Why a floating-point computation was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NumericError {
    /// An entry is infinite or NaN (an overflow while the model was built).
    #[error("the model's matrices overflow f64 (an entry is infinite)")]
    NonFinite,
    /// The entries span more than f64 can hold at once, or the result overflowed.
    #[error("the model's values span more than f64 can hold at once")]
    OutOfRange,
    /// ‖A·h‖ of a discretisation step is beyond what the exponential resolves to seven digits.
    #[error(
        "the model is too stiff for this step: ‖A·dt‖ = {norm:.3e} after balancing, above the {MAX_STEP_NORM:e} that f64 resolves"
    )]
    TooStiff {
        /// The one-norm of the balanced A·h.
        norm: f64,
    },
    /// The eigenvalue iteration did not converge.
    #[error("the eigenvalue iteration did not converge")]
    NoConvergence,
    /// A computed pole is not certified by the exact characteristic polynomial.
    #[error(
        "f64 cannot place the pole near {re:.4e} {im:+.4e}j to six digits (the exact characteristic polynomial puts it only within {radius:.1e} of its size)"
    )]
    UncertifiedPole {
        /// Its real part, as computed.
        re: f64,
        /// Its imaginary part, as computed.
        im: f64,
        /// The certified radius relative to its size.
        radius: f64,
    },
    /// An output's value is lost to cancellation between terms far larger than it.
    #[error(
        "f64 loses the output `{output}`: its terms are {ratio:.1e} times larger than its value, beyond the {MAX_CANCELLATION:e} at which f64 still holds eight digits of it"
    )]
    Cancellation {
        /// The output.
        output: String,
        /// max Σ|terms| / max |value| over the run.
        ratio: f64,
    },
    /// A white-road Lyapunov equation whose operator f64 cannot invert to seven digits.
    #[error(
        "f64 cannot solve the white-road Lyapunov equation: its condition number is {condition:.1e} after balancing, above the {MAX_LYAPUNOV_CONDITION:e} at which f64 keeps seven digits (a nearly undamped mode, or a strut far stiffer than the tyre)"
    )]
    IllConditionedLyapunov {
        /// The bound 2‖A‖_F trace H (A H + H Aᵀ = −I) on κ₂ of the balanced Lyapunov operator
        /// P ↦ A P + P Aᵀ (the Kronecker matrix K = I ⊗ A + A ⊗ I); infinite when it is
        /// singular (λᵢ + λⱼ = 0).
        condition: f64,
    },
    /// A resonance too narrow for f64 and the peak finder to locate.
    #[error(
        "the resonance at {hz:.4} Hz has a damping ratio of {damping:.1e}, below the {MIN_RESOLVED_DAMPING:e} that the peak finder resolves in f64, so its peak gain cannot be computed"
    )]
    UnresolvedResonance {
        /// Its frequency |p|/2π.
        hz: f64,
        /// Its damping ratio −Re p/|p|.
        damping: f64,
    },
    /// A frequency response could not be evaluated at a frequency.
    #[error("the response {input}:{output} cannot be evaluated in f64 at {hz} Hz")]
    Response {
        /// Its input.
        input: String,
        /// Its output.
        output: String,
        /// Where.
        hz: f64,
    },
}

/// ‖A·h‖₁ of the balanced step matrix above which the matrix exponential is refused: its
/// rounding error grows like ε·‖A·h‖, so this keeps about seven digits.
pub const MAX_STEP_NORM: f64 = 1e9;

/// Largest condition number κ₂(K) (bounded as 2‖A‖_F trace H) of a Lyapunov operator K
/// accepted in f64: the
/// solution's relative error is bounded by about ε times it, so this keeps seven digits, as
/// [`MAX_STEP_NORM`] does for the exponential.
pub const MAX_LYAPUNOV_CONDITION: f64 = 1e9;

/// Smallest damping ratio of a resonance whose peak gain is computed: the golden-section search
/// ends within about 10⁻¹⁰ of the peak's frequency and the response's solve loses ε/ζ, so a
/// resonance this wide keeps five digits of its peak.
pub const MIN_RESOLVED_DAMPING: f64 = 1e-8;

/// The power of two nearest below the largest |entry|, so that dividing by it brings every
/// entry to at most 2 in magnitude; `None` for a non-finite entry, `Some(1)` for a zero matrix.
fn power_of_two_scale(a: &DMatrix<f64>) -> Result<f64, NumericError> {
    let mut largest: f64 = 0.0;
    for x in a.iter() {
        if !x.is_finite() {
            return Err(NumericError::NonFinite);
        }
        largest = largest.max(x.abs());
    }
    if largest == 0.0 {
        return Ok(1.0);
    }
    Ok(2f64.powi(largest.log2().floor() as i32))
}

/// Balances `a` in place (a diagonal similarity D⁻¹AD, D returned), after scaling it so that
/// no squared norm can overflow; the scale is undone exactly (powers of two) afterwards.
pub(crate) fn balance(a: &mut DMatrix<f64>) -> Result<DVector<f64>, NumericError> {
    let scale = power_of_two_scale(a)?;
    *a /= scale;
    let d = nalgebra::linalg::balancing::balance_parlett_reinsch(a);
    *a *= scale;
    if a.iter().chain(d.iter()).all(|x| x.is_finite()) { Ok(d) } else { Err(NumericError::OutOfRange) }
}

/// The eigenvalues of `a` (balanced real Schur form with an iteration cap), sorted by real
/// part then imaginary part.
pub(crate) fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex64>, NumericError> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    let scale = power_of_two_scale(a)?;
    let mut scaled = a / scale;
    nalgebra::linalg::balancing::balance_parlett_reinsch(&mut scaled);
    let schur = real_schur(scaled)?;
    let mut e: Vec<Complex64> = schur.complex_eigenvalues().iter().map(|z| z * scale).collect();
    if e.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(NumericError::OutOfRange);
    }
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Ok(e)
}

/// The real Schur form of `a` (nalgebra's Francis double-shift QR iteration), capped at 10 000
/// iterations. A subdiagonal entry is deflated below 8ε(|tₘₘ| + |tₙₙ|): at ε itself the
/// iteration stalls on repeated eigenvalues, whose subdiagonal entries stop shrinking at
/// rounding level (about 1 random matrix in 130 with repeated eigenvalues, of 1 to 14 rows),
/// and 8ε perturbs `a` by far less than the seven digits every result keeps.
pub(crate) fn real_schur(a: DMatrix<f64>) -> Result<nalgebra::linalg::Schur<f64, nalgebra::Dyn>, NumericError> {
    nalgebra::linalg::Schur::try_new(a, 8.0 * f64::EPSILON, 10_000).ok_or(NumericError::NoConvergence)
}

/// exp(F), computed on the balanced D⁻¹FD and transformed back; refused when F is not finite,
/// when its balanced norm exceeds [`MAX_STEP_NORM`], or when the result is not finite.
pub(crate) fn exponential(f: &DMatrix<f64>) -> Result<DMatrix<f64>, NumericError> {
    let mut balanced = f.clone();
    let d = balance(&mut balanced)?;
    let norm = balanced.column_iter().map(|c| c.lp_norm(1)).fold(0.0, f64::max);
    if norm > MAX_STEP_NORM {
        return Err(NumericError::TooStiff { norm });
    }
    let mut e = balanced.exp();
    nalgebra::linalg::balancing::unbalance(&mut e, &d);
    if e.iter().all(|x| x.is_finite()) { Ok(e) } else { Err(NumericError::OutOfRange) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_non_finite_matrices_are_answered_not_looped_on() {
        let huge = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -1e300, -1e155]);
        let e = eigenvalues(&huge).unwrap();
        assert!(e.iter().all(|z| z.re.is_finite() && z.im.is_finite()), "{e:?}");
        let inf = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, f64::INFINITY, -1.0]);
        assert_eq!(eigenvalues(&inf), Err(NumericError::NonFinite));
        assert_eq!(exponential(&inf), Err(NumericError::NonFinite));
        assert!(matches!(exponential(&(huge * 1e-3)), Err(NumericError::TooStiff { .. })));
    }

    #[test]
    fn balancing_keeps_the_exponential_exact_for_a_badly_scaled_matrix() {
        // [[−1, 10⁸], [0, −2]]: exp = [[e⁻¹, 10⁸(e⁻¹ − e⁻²)], [0, e⁻²]].
        let f = DMatrix::from_row_slice(2, 2, &[-1.0, 1e8, 0.0, -2.0]);
        let e = exponential(&f).unwrap();
        let (e1, e2) = ((-1f64).exp(), (-2f64).exp());
        assert!((e[(0, 0)] - e1).abs() < 1e-15);
        assert!((e[(0, 1)] / (1e8 * (e1 - e2)) - 1.0).abs() < 1e-13);
        assert!((e[(1, 1)] - e2).abs() < 1e-15);
    }
}
