//! RMS responses to a white-noise road velocity, exactly, from a Lyapunov equation.
//!
//! Scaling (Smith & Wang, Vehicle System Dynamics 42(4), 2004): the road's velocity ż_r is
//! white noise of two-sided spectral density 2πκV per rad/s, i.e. E[y²] = ∫ 2πκV |T(jω)|² dω
//! over all ω, for a road of roughness κ (two-sided spatial displacement spectrum κ/n², n in
//! cycles/m; ISO 8608's one-sided Gd(n) is 2κ/n²) driven at speed V. Then
//! RMS(y) = 2π·√(κV)·‖T_{zr→y}(s)/s‖₂, with ‖·‖₂ the H2 norm ((1/2π)∫|·|²dω)^½.
//!
//! When T_{zr→y}(0) = 0 (an acceleration, a tyre deflection, a strut travel) T(s)/s is
//! realised by (A, A⁻¹B, C, 0): (sI − A)⁻¹/s = (sI − A)⁻¹A⁻¹ − A⁻¹/s, and the 1/s terms cancel.
//! So ‖T/s‖₂² = c P cᵀ with A P + P Aᵀ + (A⁻¹B)(A⁻¹B)ᵀ = 0, solved as
//! (I ⊗ A + A ⊗ I) vec P = −vec Q — at most a 64 × 64 system here. Several road inputs (the
//! two wheels of a half car) are taken as independent roads of the same roughness.

use mechnet_vehicle::StateSpace;
use nalgebra::{DMatrix, DVector};

/// The gain at 0 Hz from input `u` to output `y`, D − C A⁻¹ B, with what rounding makes of an
/// exact zero (below 1e-9 of the terms' size) returned as 0; `None` when A is singular.
pub fn static_gain(ss: &StateSpace, u: usize, y: usize) -> Option<f64> {
    let b = ss.a.clone().lu().solve(&ss.b.column(u).into_owned())?;
    let c = ss.c.row(y).transpose();
    let dc = ss.d[(y, u)] - c.dot(&b);
    let scale = ss.d[(y, u)].abs() + c.norm() * b.norm();
    Some(if dc.abs() > 1e-9 * scale.max(f64::MIN_POSITIVE) { dc } else { 0.0 })
}

/// RMS of output `y` under white road velocity on each of `inputs`, roughness `kappa`
/// (m³/cycle, two-sided) at `speed` (m/s). Fails when the RMS is unbounded.
pub fn white_road_rms(ss: &StateSpace, y: usize, inputs: &[usize], kappa: f64, speed: f64) -> Result<f64, String> {
    let n = ss.a.nrows();
    let name = &ss.outputs[y];
    let a_inv = ss.a.clone().try_inverse().ok_or_else(|| {
        format!("the model has a pole at s = 0, so `{name}` has no stationary RMS under a random road")
    })?;
    let c = ss.c.row(y).transpose();
    let mut q = DMatrix::<f64>::zeros(n, n);
    for &u in inputs {
        if ss.d_dot[(y, u)] != 0.0 {
            return Err(format!(
                "`{name}` responds to the road's rate directly (tyre damping with an inerter), so its RMS under white road velocity is unbounded"
            ));
        }
        let b = a_inv.clone() * ss.b.column(u);
        // T(0) = D − C A⁻¹ B must vanish for T(s)/s to be proper.
        if static_gain(ss, u, y).is_some_and(|g| g != 0.0) {
            return Err(format!(
                "`{name}` follows the road's height at rest, so its RMS under white road velocity is unbounded"
            ));
        }
        q += &b * b.transpose();
    }
    // (I ⊗ A + A ⊗ I) vec P = −vec Q, column-major vec.
    let mut k = DMatrix::<f64>::zeros(n * n, n * n);
    for i in 0..n {
        for j in 0..n {
            for l in 0..n {
                k[(j * n + i, j * n + l)] += ss.a[(i, l)]; // (I ⊗ A)
                k[(j * n + i, l * n + i)] += ss.a[(j, l)]; // (A ⊗ I)
            }
        }
    }
    let rhs = DVector::from_iterator(n * n, q.iter().map(|x| -x));
    let p = k.lu().solve(&rhs).ok_or("the Lyapunov equation is singular: the model is not stable")?;
    let p = DMatrix::from_column_slice(n, n, p.as_slice());
    let h2 = (c.transpose() * &p * &c)[(0, 0)].max(0.0);
    Ok(2.0 * std::f64::consts::PI * (kappa * speed).sqrt() * h2.sqrt())
}
