//! White-road variances with their exact gradients, for optimisation loops: the model's
//! matrices in dual numbers (the value and the derivative in each of `N` directions of every
//! entry), one Schur form, one Lyapunov solve for the gramian and one adjoint solve per output.
//!
//! With βₛ = A⁻¹ Bₛ (the side's wheels' columns summed: no delays), the variance ‖T(s)/s‖₂²
//! summed over the sides of output y = c x is v = c P cᵀ with A P + P Aᵀ + W = 0,
//! W = Σₛ βₛ βₛᵀ (as [`crate::white_road_rms_of`] has it). Differentiating, and with the adjoint
//! Aᵀ L + L A + cᵀc = 0:
//! dv = 2 tr(L dA P) + 2 Σₛ βₛᵀ L dβₛ + 2 c P dcᵀ, dβₛ = A⁻¹(dBₛ − dA βₛ),
//! with tr(L dA P) = Σⱼₖ dAⱼₖ (P L)ₖⱼ and βₛᵀ L dβₛ = zₛᵀ(dBₛ − dA βₛ), zₛ = A⁻ᵀ L βₛ — so
//! the whole gradient costs one Lyapunov solve more per output and a triangular pair per side,
//! not a solve per direction. The checks are [`crate::white_road_rms_of`]'s, looser for steering
//! ([`MAX_STEERING_CANCELLATION`]): a model stable by its Schur form, outputs that return to 0
//! at rest, each variance's cancellation; a point that fails one is refused.

use mechnet_algebra::{Dual, Mat};
use mechnet_vehicle::Matrices;
use nalgebra::{DMatrix, DVector};

use crate::indices::Lyapunov;
use crate::numeric::balance;
use crate::{NumericError, RmsError, Wheel};

/// The largest ratio of a variance's terms to itself accepted here, where
/// 10⁷ guards a reported number ([`crate::white_road_rms_of`]): these variances steer
/// an optimiser, whose optimum is measured again on the exact model before it is reported, and
/// 10¹¹ leaves five digits to steer by. For the same reason the Lyapunov operator's condition
/// number is not estimated (that costs a solve of its own): a model near an undamped mode,
/// where it grows, has variances so large that the optimiser leaves it, and one not stable at
/// all is refused by its Schur form.
pub const MAX_STEERING_CANCELLATION: f64 = 1e11;

/// The variance ‖T_{side → y}(s)/s‖₂², summed over `sides`, of each output of `ys` of
/// `model`, with its derivatives in the directions `model`'s dual numbers carry. Wheels must
/// be undelayed ([`RmsError::Delayed`] otherwise: [`crate::white_road_rms_of`] takes delays).
pub fn white_road_variances<const N: usize>(
    model: &Matrices<Dual<N>>,
    ys: &[usize],
    sides: &[Vec<Wheel>],
) -> Result<Vec<Dual<N>>, RmsError> {
    if sides.iter().flatten().any(|w| w.delay != 0.0) {
        return Err(RmsError::Delayed);
    }
    let n = model.a.rows;
    let value = |m: &Mat<Dual<N>>, i: usize, j: usize| m.get(i, j).value;
    let mut a = DMatrix::from_fn(n, n, |i, j| value(&model.a, i, j));
    // Balanced coordinates x̃ = D⁻¹x (A ↦ D⁻¹AD, B ↦ D⁻¹B, C ↦ CD, D of powers of two, so
    // exactly), where the Lyapunov operator is best conditioned; the variances are the same.
    let scales = balance(&mut a)?;
    // The balanced model's entries, read through the scales (no copy of the dual matrices).
    let a_factor = |i: usize, j: usize| scales[j] / scales[i];
    let b_value = |i: usize, input: usize| model.b.get(i, input).value / scales[i];
    let c_value = |y: usize, j: usize| model.c.get(y, j).value * scales[j];
    let lu = a.clone().lu();
    if !lu.is_invertible() {
        return Err(RmsError::Unbounded("the model has a pole at s = 0".into()));
    }
    // βₛ = A⁻¹ Bₛ, Bₛ the side's input columns summed.
    let mut betas = Vec::with_capacity(sides.len());
    for side in sides {
        let column = DVector::from_fn(n, |i, _| side.iter().map(|w| b_value(i, w.input)).sum());
        betas.push(lu.solve(&column).ok_or(NumericError::OutOfRange)?);
    }
    for &y in ys {
        for (side, beta) in sides.iter().zip(&betas) {
            if side.iter().any(|w| !model.d_dot.get(y, w.input).value.eq(&0.0)) {
                return Err(RmsError::Unbounded("an output responds to the road's rate directly".into()));
            }
            // The side's gain at 0 Hz, D − C A⁻¹ B, must vanish.
            // By rounding's measure as `white_road_rms_of` takes it: |D| + ‖c‖‖β‖.
            let d: f64 = side.iter().map(|w| value(&model.d, y, w.input)).sum();
            let c_beta: f64 = (0..n).map(|j| c_value(y, j) * beta[j]).sum();
            let c_norm = (0..n).map(|j| c_value(y, j).powi(2)).sum::<f64>().sqrt();
            let size = d.abs() + c_norm * beta.norm();
            if (d - c_beta).abs() > 1e-9 * size.max(f64::MIN_POSITIVE) {
                return Err(RmsError::Unbounded("an output follows the road's height at rest".into()));
            }
        }
    }
    let lyapunov = Lyapunov::new(&a, None)?;
    if !lyapunov.stable() {
        return Err(RmsError::Unbounded("the model is not asymptotically stable".into()));
    }
    let p = lyapunov.solve_outer(&betas, false)?;
    // Aᵀ's factors, for zₛ = A⁻ᵀ L βₛ: βₛᵀ L dβₛ = zₛᵀ(dBₛ − dA βₛ), no solve per direction.
    let lu_transposed = a.transpose().lu();
    let mut out = Vec::with_capacity(ys.len());
    for &y in ys {
        let c = DVector::from_fn(n, |j, _| c_value(y, j));
        let pc = &p * &c;
        let variance = c.dot(&pc);
        let terms = c.abs().dot(&(p.abs() * c.abs()));
        if !variance.is_finite() || terms > MAX_STEERING_CANCELLATION * variance.max(0.0) {
            let ratio = terms / variance.max(f64::MIN_POSITIVE);
            return Err(NumericError::Cancellation { output: format!("output {y}"), ratio }.into());
        }
        let l = lyapunov.solve_outer(std::slice::from_ref(&c), true)?;
        let zs: Vec<DVector<f64>> = betas
            .iter()
            .map(|beta| lu_transposed.solve(&(&l * beta)).ok_or(NumericError::OutOfRange))
            .collect::<Result<_, _>>()?;
        // dv = 2 Σⱼₖ dAⱼₖ Gⱼₖ + 2 Σₛ zₛᵀ dBₛ + 2 (P c)ᵀ dc, with Gⱼₖ = (P L)ₖⱼ − Σₛ zₛⱼ βₛₖ
        // (the product written out: at these sizes a library product costs more in setup).
        let mut g = DMatrix::<f64>::zeros(n, n);
        for j in 0..n {
            for k in 0..n {
                let pl: f64 = (0..n).map(|m| p[(k, m)] * l[(m, j)]).sum();
                g[(j, k)] = pl - zs.iter().zip(&betas).map(|(z, beta)| z[j] * beta[k]).sum::<f64>();
            }
        }
        let derivatives = std::array::from_fn(|d| {
            let mut total = 0.0;
            for j in 0..n {
                for k in 0..n {
                    let da = model.a.get(j, k).derivatives[d];
                    if da != 0.0 {
                        total += da * a_factor(j, k) * g[(j, k)];
                    }
                }
                total += model.c.get(y, j).derivatives[d] * scales[j] * pc[j];
            }
            for (side, z) in sides.iter().zip(&zs) {
                for w in side {
                    total += (0..n).map(|j| z[j] * model.b.get(j, w.input).derivatives[d] / scales[j]).sum::<f64>();
                }
            }
            2.0 * total
        });
        out.push(Dual { value: variance, derivatives });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A damped oscillator ẍ + c ẋ + k x = k·u: its travel x − u and acceleration have
    /// ‖T/s‖₂² in closed form ((b₁²a₀ + b₀²)/(2a₀a₁) for (b₁s + b₀)/(s² + a₁s + a₀)), and
    /// their derivatives agree with central differences.
    #[test]
    fn variances_have_their_closed_forms_and_gradients_match_central_differences() {
        // ẋ₁ = x₂, ẋ₂ = −k x₁ − c x₂ + k u; outputs x₁ − u (the travel) and −k x₁ − c x₂ + k u.
        let model = |k: Dual<2>, c: Dual<2>| {
            let (zero, one) = (Dual::<2>::constant(0.0), Dual::<2>::constant(1.0));
            let mut a = Mat::zeros(2, 2);
            a.set(0, 1, one);
            a.set(1, 0, -k);
            a.set(1, 1, -c);
            let mut b = Mat::zeros(2, 1);
            b.set(1, 0, k);
            let mut cm = Mat::zeros(2, 2);
            cm.set(0, 0, one);
            cm.set(1, 0, -k);
            cm.set(1, 1, -c);
            let mut d = Mat::zeros(2, 1);
            d.set(0, 0, -one);
            d.set(1, 0, k);
            Matrices { a, b, c: cm, d, d_dot: Mat::from_rows(&[vec![zero], vec![zero]]) }
        };
        let sides = [vec![Wheel::undelayed(0)]];
        let at = |k: f64, c: f64| {
            white_road_variances(&model(Dual::variable(k, 0, 1.0), Dual::variable(c, 1, 1.0)), &[0, 1], &sides).unwrap()
        };
        let (k, c) = (40.0, 3.0);
        let v = at(k, c);
        // Travel: T/s = −(s + c)/(s² + cs + k); acceleration: T/s = k s/(s² + cs + k).
        let travel = (k + c * c) / (2.0 * k * c);
        assert!((v[0].value - travel).abs() < 1e-12 * travel, "{} against {travel}", v[0].value);
        let acceleration = k * k / (2.0 * c);
        assert!((v[1].value - acceleration).abs() < 1e-12 * acceleration, "{}", v[1].value);
        assert!(
            (v[1].derivatives[0] - k / c).abs() < 1e-12 * k / c
                && (v[1].derivatives[1] + acceleration / c).abs() < 1e-9
        );
        for (output, dual) in v.iter().enumerate() {
            for (direction, h) in [(0, 1e-4 * k), (1, 1e-4 * c)] {
                let (kp, cp, km, cm) = if direction == 0 { (k + h, c, k - h, c) } else { (k, c + h, k, c - h) };
                let central = (at(kp, cp)[output].value - at(km, cm)[output].value) / (2.0 * h);
                let exact = dual.derivatives[direction];
                assert!(
                    (central - exact).abs() <= 1e-7 * exact.abs().max(1e-12),
                    "output {output}, direction {direction}: {exact} against {central}"
                );
            }
        }
    }
}
