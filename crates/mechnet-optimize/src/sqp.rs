//! Sequential quadratic programming on response surfaces, within the coded box [−1, 1]ⁿ.
//!
//! Each iteration solves the QP  min ½dᵀHd + ∇fᵀd  s.t.  cᵢ + ∇cᵢᵀd ≥ 0  (the constraints
//! linearised, the box included), with H the Hessian of the Lagrangian made positive definite
//! by taking its eigenvalues' magnitudes (with a floor). The QP is solved in its dual — a
//! bound-constrained convex quadratic in the multipliers, 0 ≤ λ ≤ μ — by projected coordinate
//! descent; the cap μ makes it the elastic (ℓ1-penalised) QP, which always has a solution even
//! when the linearised constraints are inconsistent. The step is then cut back until the ℓ1
//! merit function f + μ·Σ max(0, −cᵢ) decreases enough (Armijo).

use nalgebra::{DMatrix, DVector};

use crate::Surface;

/// A constrained measure's surface and its limits.
#[derive(Clone, Debug)]
pub struct Constrained {
    /// The fitted surface.
    pub surface: Surface,
    /// Lower limit.
    pub lower: Option<f64>,
    /// Upper limit.
    pub upper: Option<f64>,
}

/// Where SQP stopped.
#[derive(Clone, Debug)]
pub struct SqpOutcome {
    /// Coded variables.
    pub x: Vec<f64>,
    /// Iterations taken.
    pub iterations: usize,
    /// Whether the step became negligible (a KKT point of the surfaces).
    pub converged: bool,
}

/// Cap on the multipliers of the normalised problem: the exact-penalty weight.
const PENALTY: f64 = 1e4;

/// One constraint cᵢ(ξ) = sign·(q(ξ) − limit)/scale ≥ 0 (a surface's limit) or a box side.
struct Side<'a> {
    surface: Option<&'a Surface>,
    /// For a box side: the variable.
    variable: usize,
    sign: f64,
    limit: f64,
    scale: f64,
}

impl Side<'_> {
    fn value(&self, x: &[f64]) -> f64 {
        match self.surface {
            Some(s) => self.sign * (s.value(x) - self.limit) / self.scale,
            None => self.sign * (x[self.variable] - self.limit),
        }
    }

    fn gradient(&self, x: &[f64]) -> DVector<f64> {
        match self.surface {
            Some(s) => s.gradient(x) * (self.sign / self.scale),
            None => {
                let mut g = DVector::zeros(x.len());
                g[self.variable] = self.sign;
                g
            }
        }
    }
}

/// Minimises `objective` within the coded box subject to each constraint's limits, from `x0`.
pub fn sqp(objective: &Surface, constraints: &[Constrained], x0: &[f64]) -> SqpOutcome {
    let n = x0.len();
    let f_scale = if objective.spread() > 0.0 { objective.spread() } else { 1.0 };
    let mut sides: Vec<Side> = Vec::new();
    for c in constraints {
        let scale = {
            let s = c.lower.map_or(0.0, f64::abs).max(c.upper.map_or(0.0, f64::abs)).max(c.surface.spread());
            if s > 0.0 { s } else { 1.0 }
        };
        if let Some(lo) = c.lower {
            sides.push(Side { surface: Some(&c.surface), variable: 0, sign: 1.0, limit: lo, scale });
        }
        if let Some(hi) = c.upper {
            sides.push(Side { surface: Some(&c.surface), variable: 0, sign: -1.0, limit: hi, scale });
        }
    }
    for i in 0..n {
        sides.push(Side { surface: None, variable: i, sign: 1.0, limit: -1.0, scale: 1.0 });
        sides.push(Side { surface: None, variable: i, sign: -1.0, limit: 1.0, scale: 1.0 });
    }
    let m = sides.len();
    let f = |x: &[f64]| objective.value(x) / f_scale;
    let merit = |x: &[f64]| f(x) + PENALTY * sides.iter().map(|s| (-s.value(x)).max(0.0)).sum::<f64>();
    let hessians: Vec<DMatrix<f64>> =
        sides.iter().map(|s| s.surface.map_or(DMatrix::zeros(n, n), |q| q.hessian(n) * (s.sign / s.scale))).collect();
    let h_objective = objective.hessian(n) / f_scale;

    let mut x: Vec<f64> = x0.iter().map(|v| v.clamp(-1.0, 1.0)).collect();
    let mut lambda = DVector::<f64>::zeros(m);
    for iteration in 1..=200 {
        // The Lagrangian's Hessian, made positive definite.
        let mut h = h_objective.clone();
        for (l, hs) in lambda.iter().zip(&hessians) {
            if *l != 0.0 {
                h -= hs * *l;
            }
        }
        let eig = h.symmetric_eigen();
        let floor = 1e-6 * eig.eigenvalues.amax().max(1.0);
        let inverse_values = eig.eigenvalues.map(|v| 1.0 / v.abs().max(floor));
        let h_pd = &eig.eigenvectors
            * DMatrix::from_diagonal(&eig.eigenvalues.map(|v| v.abs().max(floor)))
            * eig.eigenvectors.transpose();
        let h_inv = &eig.eigenvectors * DMatrix::from_diagonal(&inverse_values) * eig.eigenvectors.transpose();

        let g = objective.gradient(&x) / f_scale;
        let a = DMatrix::from_fn(m, n, |i, j| sides[i].gradient(&x)[j]);
        let c = DVector::from_iterator(m, sides.iter().map(|s| s.value(&x)));
        // Dual: min ½λᵀMλ − λᵀr over 0 ≤ λ ≤ μ, M = A H⁻¹ Aᵀ, r = A H⁻¹ g − c.
        let ah = &a * &h_inv;
        let mm = &ah * a.transpose();
        let r = &ah * &g - &c;
        let mut l = lambda.map(|v| v.clamp(0.0, PENALTY));
        let mut ml = &mm * &l;
        for _ in 0..10_000 {
            let mut change = 0.0f64;
            for i in 0..m {
                if mm[(i, i)] <= 1e-300 {
                    continue;
                }
                let new = (l[i] + (r[i] - ml[i]) / mm[(i, i)]).clamp(0.0, PENALTY);
                let delta = new - l[i];
                if delta != 0.0 {
                    for k in 0..m {
                        ml[k] += mm[(k, i)] * delta;
                    }
                    l[i] = new;
                    change = change.max(delta.abs() * mm[(i, i)].sqrt());
                }
            }
            if change <= 1e-14 {
                break;
            }
        }
        let d = &h_inv * (a.transpose() * &l - &g);
        if d.amax() < 1e-12 {
            return SqpOutcome { x, iterations: iteration, converged: true };
        }
        // Armijo on the ℓ1 merit function.
        let violation: f64 = c.iter().map(|v| (-v).max(0.0)).sum();
        let mut slope = g.dot(&d) - PENALTY * violation;
        if slope >= 0.0 {
            slope = -d.dot(&(&h_pd * &d));
        }
        let base = merit(&x);
        let mut alpha = 1.0;
        let mut trial: Vec<f64>;
        loop {
            trial = x.iter().zip(d.iter()).map(|(xi, di)| xi + alpha * di).collect();
            if merit(&trial) <= base + 1e-4 * alpha * slope || alpha < 1e-12 {
                break;
            }
            alpha *= 0.5;
        }
        let moved = alpha * d.amax();
        x = trial.iter().map(|v| v.clamp(-1.0, 1.0)).collect();
        lambda = l;
        if moved < 1e-12 {
            return SqpOutcome { x, iterations: iteration, converged: true };
        }
    }
    SqpOutcome { x, iterations: 200, converged: false }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Term;

    fn quadratic(constant: f64, linear: &[f64], squares: &[f64]) -> Surface {
        let n = linear.len();
        let mut terms = vec![Term::Constant];
        let mut coefficients = vec![constant];
        terms.extend((0..n).map(Term::Linear));
        coefficients.extend_from_slice(linear);
        terms.extend((0..n).map(Term::Square));
        coefficients.extend_from_slice(squares);
        Surface { terms, coefficients, r_squared: 1.0 }
    }

    #[test]
    fn an_interior_minimum() {
        // (x − 0.3)² + 2(y + 0.4)².
        let f = quadratic(0.09 + 0.32, &[-0.6, 1.6], &[1.0, 2.0]);
        let r = sqp(&f, &[], &[0.9, 0.9]);
        assert!(r.converged);
        assert!((r.x[0] - 0.3).abs() < 1e-9 && (r.x[1] + 0.4).abs() < 1e-9, "{:?}", r.x);
    }

    #[test]
    fn a_minimum_on_the_box() {
        // A linear objective: the corner (−1, 1).
        let f = quadratic(0.0, &[1.0, -2.0], &[0.0, 0.0]);
        let r = sqp(&f, &[], &[0.0, 0.0]);
        assert!((r.x[0] + 1.0).abs() < 1e-9 && (r.x[1] - 1.0).abs() < 1e-9, "{:?}", r.x);
    }

    #[test]
    fn an_active_nonlinear_constraint() {
        // min x + y subject to x² + y² ≤ 0.5: the optimum is (−0.5, −0.5).
        let f = quadratic(0.0, &[1.0, 1.0], &[0.0, 0.0]);
        let g = quadratic(0.0, &[0.0, 0.0], &[1.0, 1.0]);
        let c = Constrained { surface: g, lower: None, upper: Some(0.5) };
        let r = sqp(&f, &[c], &[0.8, -0.1]);
        assert!((r.x[0] + 0.5).abs() < 1e-7 && (r.x[1] + 0.5).abs() < 1e-7, "{:?}", r.x);
    }

    #[test]
    fn a_nonconvex_objective_with_a_band_constraint() {
        // min −x² − y² (a concave bowl) with 0.1 ≤ x + y ≤ 0.2 in the box: the optimum is a
        // far corner of the band, (1, −0.9) or (−0.9, 1), at −1.81.
        let f = quadratic(0.0, &[0.0, 0.0], &[-1.0, -1.0]);
        let g = quadratic(0.0, &[1.0, 1.0], &[0.0, 0.0]);
        let c = Constrained { surface: g.clone(), lower: Some(0.1), upper: Some(0.2) };
        let r = sqp(&f, &[c], &[0.3, 0.2]);
        let s = g.value(&r.x);
        assert!((0.1 - 1e-9..=0.2 + 1e-9).contains(&s), "{:?}", r.x);
        assert!((f.value(&r.x) + 1.81).abs() < 1e-6, "{:?} {}", r.x, f.value(&r.x));
    }
}
