//! RMS responses to a white-noise road velocity, exactly, from Lyapunov equations.
//!
//! Scaling (Smith & Wang, Vehicle System Dynamics 42(4), 2004): the road's velocity ż_r is
//! white noise of two-sided spectral density 2πκV per rad/s, i.e. E[y²] = ∫ 2πκV |T(jω)|² dω
//! over all ω, for a road of roughness κ (two-sided spatial displacement spectrum κ/n², n in
//! cycles/m; ISO 8608's one-sided Gd(n) is 2κ/n²) driven at speed V. Then
//! RMS(y) = 2π·√(κV)·‖T_{zr→y}(s)/s‖₂, with ‖·‖₂ the H2 norm ((1/2π)∫|·|²dω)^½.
//!
//! Each side of the road is one white velocity, independent of the other side, with the same
//! roughness; a side may feed several wheels, each some time after the first (a rear wheel
//! behind a front one by wheelbase / V). Its output is y = Σₖ hₖ ∗ ż_r(· − τₖ), and its
//! impulse response from the side's velocity is exact, with no rational approximation of the
//! delay: with bₖ = A⁻¹Bₖ and gₖ = Dₖ − C A⁻¹Bₖ (wheel k's gain at 0 Hz),
//! T_k(s)/s = C(sI − A)⁻¹bₖ + gₖ/s, so between the j-th and the next wheel's arrival
//! h(t) = C e^{A(t−τⱼ)} βⱼ + Gⱼ, with βⱼ = Σ_{k≤j} e^{A(τⱼ−τₖ)} bₖ and Gⱼ = Σ_{k≤j} gₖ.
//! After the last arrival the constant must vanish (Gₙ = 0, else y follows the road at rest
//! and its RMS is unbounded), and the tail contributes c Pₙ cᵀ with A P + P Aᵀ + β βᵀ = 0.
//! A segment of length L contributes ∫₀ᴸ (C e^{As} β + G)² ds
//! = c (P − E P Eᵀ) cᵀ + 2G·c A⁻¹(E − I) β + G² L, with E = e^{AL}.
//! Every Lyapunov equation is (I ⊗ A + A ⊗ I) vec P = −vec(β βᵀ), one LU factorisation for all.
//! The only errors are floating-point rounding in the LU solve and in e^{AL} (scaling and
//! squaring on the balanced matrix, refused past [`crate::MAX_STEP_NORM`]). The model is
//! balanced first; the Kronecker operator's condition number is kept below
//! [`crate::MAX_LYAPUNOV_CONDITION`] and each variance's cancellation below
//! [`crate::simulate::MAX_CANCELLATION`], else the RMS is refused as `numeric` (the facade then
//! solves a model without delays exactly, [`crate::exact_white_road_variances`]).

use mechnet_vehicle::StateSpace;
use nalgebra::{DMatrix, DVector};

use crate::numeric::{MAX_LYAPUNOV_CONDITION, NumericError, balance, exponential};
use crate::simulate::MAX_CANCELLATION;

/// A wheel on a side of the road: the model input it is, and how long after the side's first
/// wheel it sees the road, in seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheel {
    /// The model input.
    pub input: usize,
    /// Its delay behind the side's first wheel, s (0 for the first).
    pub delay: f64,
}

impl Wheel {
    /// A wheel that sees the road as given.
    pub fn undelayed(input: usize) -> Wheel {
        Wheel { input, delay: 0.0 }
    }
}

/// The gain at 0 Hz from input `u` to output `y`, D − C A⁻¹ B, with what rounding makes of an
/// exact zero (below 1e-9 of the terms' size) returned as 0; `None` when A is singular.
pub fn static_gain(ss: &StateSpace, u: usize, y: usize) -> Option<f64> {
    let (gain, scale) = raw_static_gain(ss, u, y)?;
    Some(if gain.abs() > 1e-9 * scale.max(f64::MIN_POSITIVE) { gain } else { 0.0 })
}

/// D − C A⁻¹ B and the size of its terms.
fn raw_static_gain(ss: &StateSpace, u: usize, y: usize) -> Option<(f64, f64)> {
    let b = ss.a.clone().lu().solve(&ss.b.column(u).into_owned())?;
    let c = ss.c.row(y).transpose();
    Some((ss.d[(y, u)] - c.dot(&b), ss.d[(y, u)].abs() + c.norm() * b.norm()))
}

/// Whether output `y` follows the road's height at rest on some side of `sides`: the gains at
/// 0 Hz of the side's wheels add up to something other than 0 (by rounding's measure, as in
/// [`static_gain`]), so that y's RMS under white road velocity is unbounded.
pub fn follows_road_at_rest(ss: &StateSpace, y: usize, sides: &[Vec<Wheel>]) -> bool {
    sides.iter().any(|side| {
        let (mut gain, mut scale) = (0.0, 0.0);
        for w in side {
            if let Some((g, s)) = raw_static_gain(ss, w.input, y) {
                gain += g;
                scale += s;
            }
        }
        gain.abs() > 1e-9 * f64::max(scale, f64::MIN_POSITIVE)
    })
}

/// Why a white-road RMS was not computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RmsError {
    /// The RMS is unbounded (the model is not stable, or the output follows the road at
    /// rest); the message says why.
    #[error("{0}")]
    Unbounded(String),
    /// A wheel's delay is negative or not finite.
    #[error("a wheel's delay behind the front one is {0} s; it must be finite and ≥ 0")]
    Delay(f64),
    /// f64 cannot compute it faithfully.
    #[error(transparent)]
    Numeric(#[from] NumericError),
}

/// RMS of output `y` under a white road velocity of roughness `kappa` (m³/cycle, two-sided) at
/// `speed` (m/s) on each of `sides`, independent of one another. Fails when the RMS is
/// unbounded, a delay is negative or not finite, or f64 cannot solve it to seven digits.
pub fn white_road_rms(
    ss: &StateSpace,
    y: usize,
    sides: &[Vec<Wheel>],
    kappa: f64,
    speed: f64,
) -> Result<f64, RmsError> {
    Ok(white_road_rms_of(ss, &[y], sides, kappa, speed)?[0])
}

/// The model in balanced coordinates x̃ = D⁻¹x (A ↦ D⁻¹AD, B ↦ D⁻¹B, C ↦ CD), in which the
/// Lyapunov operator is best conditioned; every quantity of [`white_road_rms_of`] is the same
/// in either coordinates.
fn balanced(ss: &StateSpace) -> Result<[DMatrix<f64>; 3], NumericError> {
    let mut a = ss.a.clone();
    let d = balance(&mut a)?;
    let mut b = ss.b.clone();
    let mut c = ss.c.clone();
    for (i, di) in d.iter().enumerate() {
        b.row_mut(i).unscale_mut(*di);
        c.column_mut(i).scale_mut(*di);
    }
    Ok([a, b, c])
}

/// Refuses a variance lost to cancellation: `terms` bounds the size of what was added up.
fn check_cancellation(ss: &StateSpace, y: usize, variance: f64, terms: f64) -> Result<(), NumericError> {
    if terms > MAX_CANCELLATION * variance.max(0.0) || !variance.is_finite() {
        let ratio = terms / variance.max(f64::MIN_POSITIVE);
        return Err(NumericError::Cancellation { output: ss.outputs[y].clone(), ratio });
    }
    Ok(())
}

/// [`white_road_rms`] of each output of `ys`, in order, sharing the gramians (they depend on
/// the road, not on the output). The model is balanced first, and the Lyapunov operator's
/// condition number and each variance's cancellation are checked against f64's precision.
pub fn white_road_rms_of(
    ss: &StateSpace,
    ys: &[usize],
    sides: &[Vec<Wheel>],
    kappa: f64,
    speed: f64,
) -> Result<Vec<f64>, RmsError> {
    let n = ss.a.nrows();
    if ss.a.clone().try_inverse().is_none() {
        let name = ys.first().map_or("an output", |&y| ss.outputs[y].as_str());
        return Err(RmsError::Unbounded(format!(
            "the model has a pole at s = 0, so `{name}` has no stationary RMS under a random road"
        )));
    }
    for &y in ys {
        let name = &ss.outputs[y];
        if follows_road_at_rest(ss, y, sides) {
            return Err(RmsError::Unbounded(format!(
                "`{name}` follows the road's height at rest: it keeps a value when a side of the road is raised and held, and a white road velocity lets that height wander without bound, so its RMS is unbounded"
            )));
        }
        if sides.iter().flatten().any(|w| ss.d_dot[(y, w.input)] != 0.0) {
            return Err(RmsError::Unbounded(format!(
                "`{name}` responds to the road's rate directly (tyre damping with an inerter), so its RMS under white road velocity is unbounded"
            )));
        }
    }
    if let Some(w) = sides.iter().flatten().find(|w| !(w.delay.is_finite() && w.delay >= 0.0)) {
        return Err(RmsError::Delay(w.delay));
    }
    let [a, b, c] = balanced(ss)?;
    let a_inv = a.clone().try_inverse().ok_or(NumericError::OutOfRange)?;
    let lyapunov = Lyapunov::new(&a)?;
    let cs: Vec<DVector<f64>> = ys.iter().map(|&y| c.row(y).transpose()).collect();
    let abs_cs: Vec<DVector<f64>> = cs.iter().map(|c| c.abs()).collect();
    let mut variance = vec![0.0; ys.len()];
    let mut terms = vec![0.0; ys.len()];
    for side in sides {
        let mut wheels = side.clone();
        wheels.sort_by(|p, q| p.delay.total_cmp(&q.delay));
        let mut beta = DVector::<f64>::zeros(n);
        let mut gain = vec![0.0; ys.len()];
        for (j, w) in wheels.iter().enumerate() {
            beta += &a_inv * b.column(w.input);
            for (g, &y) in gain.iter_mut().zip(ys) {
                *g += raw_static_gain(ss, w.input, y).map_or(0.0, |(g, _)| g);
            }
            let p = lyapunov.gramian(&beta)?;
            match wheels.get(j + 1).map(|next| next.delay - w.delay) {
                // The tail, after the last wheel: its constant is 0 (checked above).
                None => {
                    for ((v, t), (c, ac)) in variance.iter_mut().zip(&mut terms).zip(cs.iter().zip(&abs_cs)) {
                        *v += c.dot(&(&p * c));
                        *t += ac.dot(&(p.abs() * ac));
                    }
                }
                Some(length) if length > 0.0 => {
                    let e = exponential(&(&a * length))?;
                    let decayed = &p - &e * &p * e.transpose();
                    let drift = &a_inv * ((&e * &beta) - &beta);
                    let parts = variance.iter_mut().zip(&mut terms).zip(cs.iter().zip(&abs_cs)).zip(&gain);
                    for (((v, t), (c, ac)), g) in parts {
                        *v += c.dot(&(&decayed * c)) + 2.0 * g * c.dot(&drift) + g * g * length;
                        let size = p.abs() + (&e * &p * e.transpose()).abs();
                        *t += ac.dot(&(size * ac)) + 2.0 * (g * c.dot(&drift)).abs() + g * g * length;
                    }
                    beta = &e * beta;
                }
                Some(_) => {} // two wheels at once
            }
        }
    }
    for ((&y, &v), &t) in ys.iter().zip(&variance).zip(&terms) {
        check_cancellation(ss, y, v, t)?;
    }
    let scale = white_road_scale(kappa, speed);
    Ok(variance.into_iter().map(|v| scale * v.max(0.0).sqrt()).collect())
}

/// RMS(y) = 2π·√(κV)·‖T(s)/s‖₂: the factor from a variance ‖T/s‖₂² to the RMS under a white
/// road velocity of roughness `kappa` at `speed` (docs/evaluation.md, "Scaling").
pub fn white_road_scale(kappa: f64, speed: f64) -> f64 {
    2.0 * std::f64::consts::PI * (kappa * speed).sqrt()
}

/// The Lyapunov operator P ↦ A P + P Aᵀ as an LU factorisation of I ⊗ A + A ⊗ I.
struct Lyapunov {
    n: usize,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl Lyapunov {
    /// The factorisation, refused when the operator is singular or its condition number
    /// exceeds [`MAX_LYAPUNOV_CONDITION`] (then f64 cannot hold seven digits of P). The number
    /// is bounded without inverting K (n⁶): ‖K‖₂ ≤ 2‖A‖₂, and for a stable A, ‖K⁻¹‖₂ = ‖H‖₂
    /// where A H + H Aᵀ = −I (Hewer & Kenney, "The sensitivity of the stable Lyapunov
    /// equation", SIAM J. Control Optim. 26, 1988) — one more solve with the same factors;
    /// the bound taken is 2‖A‖_F trace H.
    fn new(a: &DMatrix<f64>) -> Result<Lyapunov, NumericError> {
        let n = a.nrows();
        // Column-major vec: (I ⊗ A) and (A ⊗ I).
        let mut k = DMatrix::<f64>::zeros(n * n, n * n);
        for i in 0..n {
            for j in 0..n {
                for l in 0..n {
                    k[(j * n + i, j * n + l)] += a[(i, l)];
                    k[(j * n + i, l * n + i)] += a[(j, l)];
                }
            }
        }
        let lyapunov = Lyapunov { n, lu: k.lu() };
        let identity = DVector::from_iterator(n * n, (0..n * n).map(|k| if k % n == k / n { -1.0 } else { 0.0 }));
        let h = lyapunov.lu.solve(&identity).map(|h| DMatrix::from_column_slice(n, n, h.as_slice()));
        // ‖A‖₂ ≤ ‖A‖_F, and H is positive definite for a stable A, so ‖H‖₂ ≤ trace H: an
        // over-estimate by at most n^1.5, cheap beside a decomposition of either.
        let condition = match h {
            Some(h) if h.trace() > 0.0 => 2.0 * a.norm() * h.trace(),
            _ => f64::INFINITY,
        };
        if condition.is_nan() || condition > MAX_LYAPUNOV_CONDITION {
            return Err(NumericError::IllConditionedLyapunov { condition });
        }
        Ok(lyapunov)
    }

    /// P with A P + P Aᵀ + β βᵀ = 0.
    fn gramian(&self, beta: &DVector<f64>) -> Result<DMatrix<f64>, NumericError> {
        let n = self.n;
        let rhs = DVector::from_iterator(n * n, (0..n * n).map(|k| -beta[k % n] * beta[k / n]));
        let p = self.lu.solve(&rhs).ok_or(NumericError::OutOfRange)?;
        Ok(DMatrix::from_column_slice(n, n, p.as_slice()))
    }
}
