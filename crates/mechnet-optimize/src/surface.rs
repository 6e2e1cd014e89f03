//! Quadratic response surfaces in coded variables, fitted by least squares.

use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// One term of a quadratic: 1, ξᵢ, ξᵢ² or ξᵢξⱼ.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Term {
    /// The constant.
    Constant,
    /// ξᵢ.
    Linear(usize),
    /// ξᵢ².
    Square(usize),
    /// ξᵢ ξⱼ, i < j.
    Product(usize, usize),
}

impl Term {
    fn value(self, xi: &[f64]) -> f64 {
        match self {
            Term::Constant => 1.0,
            Term::Linear(i) => xi[i],
            Term::Square(i) => xi[i] * xi[i],
            Term::Product(i, j) => xi[i] * xi[j],
        }
    }

    /// The term written with variable names, e.g. `k*c` (coded variables).
    pub fn display(self, names: &[String]) -> String {
        match self {
            Term::Constant => "1".into(),
            Term::Linear(i) => names[i].clone(),
            Term::Square(i) => format!("{}^2", names[i]),
            Term::Product(i, j) => format!("{}*{}", names[i], names[j]),
        }
    }
}

/// A fitted quadratic q(ξ) = Σ βₜ·termₜ(ξ) in coded variables.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Surface {
    /// The terms, in order.
    pub terms: Vec<Term>,
    /// Their coefficients.
    pub coefficients: Vec<f64>,
    /// Coefficient of determination over the design (1 for an exact fit).
    pub r_squared: f64,
}

impl Surface {
    /// The terms of a quadratic in `n` variables: constant, linear, squares, then (with
    /// `interactions`) the products.
    pub fn terms(n: usize, interactions: bool) -> Vec<Term> {
        let mut t = vec![Term::Constant];
        t.extend((0..n).map(Term::Linear));
        t.extend((0..n).map(Term::Square));
        if interactions {
            for i in 0..n {
                t.extend((i + 1..n).map(|j| Term::Product(i, j)));
            }
        }
        t
    }

    /// The least-squares quadratic through `(points, y)`; `None` when the design cannot
    /// estimate every term.
    pub fn fit(points: &[Vec<f64>], y: &[f64], interactions: bool) -> Option<Surface> {
        let n = points.first().map_or(0, Vec::len);
        let terms = Surface::terms(n, interactions);
        let m = DMatrix::from_fn(points.len(), terms.len(), |r, c| terms[c].value(&points[r]));
        let svd = m.clone().svd(true, true);
        let (largest, smallest) = (svd.singular_values.max(), svd.singular_values.min());
        if points.len() < terms.len() || smallest <= 1e-10 * largest {
            return None;
        }
        let rhs = DVector::from_column_slice(y);
        let beta = svd.solve(&rhs, 0.0).ok()?;
        let fitted = &m * &beta;
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        let total: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
        let residual: f64 = y.iter().zip(fitted.iter()).map(|(v, f)| (v - f).powi(2)).sum();
        let r_squared = if total > 0.0 { 1.0 - residual / total } else { 1.0 };
        Some(Surface { terms, coefficients: beta.iter().copied().collect(), r_squared })
    }

    /// q(ξ).
    pub fn value(&self, xi: &[f64]) -> f64 {
        self.terms.iter().zip(&self.coefficients).map(|(t, b)| b * t.value(xi)).sum()
    }

    /// ∇q(ξ).
    pub fn gradient(&self, xi: &[f64]) -> DVector<f64> {
        let mut g = DVector::zeros(xi.len());
        for (t, b) in self.terms.iter().zip(&self.coefficients) {
            match *t {
                Term::Constant => {}
                Term::Linear(i) => g[i] += b,
                Term::Square(i) => g[i] += 2.0 * b * xi[i],
                Term::Product(i, j) => {
                    g[i] += b * xi[j];
                    g[j] += b * xi[i];
                }
            }
        }
        g
    }

    /// ∇²q (constant).
    pub fn hessian(&self, n: usize) -> DMatrix<f64> {
        let mut h = DMatrix::zeros(n, n);
        for (t, b) in self.terms.iter().zip(&self.coefficients) {
            match *t {
                Term::Square(i) => h[(i, i)] += 2.0 * b,
                Term::Product(i, j) => {
                    h[(i, j)] += b;
                    h[(j, i)] += b;
                }
                _ => {}
            }
        }
        h
    }

    /// The size of q's variation over the box: Σ |βₜ| over the non-constant terms.
    pub fn spread(&self) -> f64 {
        self.terms.iter().zip(&self.coefficients).filter(|(t, _)| **t != Term::Constant).map(|(_, b)| b.abs()).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::l27_design;

    #[test]
    fn a_quadratic_is_recovered_exactly_from_the_l27_design() {
        for n in 1..=6 {
            let interactions = n <= 4;
            let (_, points) = l27_design(n).unwrap();
            let truth = |x: &[f64]| -> f64 {
                let mut v = 0.3;
                for i in 0..n {
                    v += (i as f64 + 1.0) * 0.1 * x[i] - 0.05 * x[i] * x[i];
                    if interactions {
                        for j in i + 1..n {
                            v += 0.01 * (i + 2 * j) as f64 * x[i] * x[j];
                        }
                    }
                }
                v
            };
            let y: Vec<f64> = points.iter().map(|p| truth(p)).collect();
            let s = Surface::fit(&points, &y, interactions).unwrap();
            assert!((s.r_squared - 1.0).abs() < 1e-12, "n = {n}");
            for probe in [vec![0.3; n], vec![-0.7; n]] {
                assert!((s.value(&probe) - truth(&probe)).abs() < 1e-12, "n = {n}");
            }
            // Gradient and Hessian against differences.
            let x: Vec<f64> = (0..n).map(|i| 0.1 * i as f64 - 0.2).collect();
            let g = s.gradient(&x);
            let h = s.hessian(n);
            for i in 0..n {
                let mut xp = x.clone();
                xp[i] += 1e-6;
                let mut xm = x.clone();
                xm[i] -= 1e-6;
                assert!(((s.value(&xp) - s.value(&xm)) / 2e-6 - g[i]).abs() < 1e-8);
                let (gp, gm) = (s.gradient(&xp), s.gradient(&xm));
                for j in 0..n {
                    assert!(((gp[j] - gm[j]) / 2e-6 - h[(i, j)]).abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn five_variables_cannot_carry_every_interaction() {
        let (_, points) = l27_design(5).unwrap();
        let y = vec![0.0; 27];
        assert!(Surface::fit(&points, &y, true).is_none());
    }
}
