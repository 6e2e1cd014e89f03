//! The model kept in second-order form, for frequency responses: a small dense complex solve
//! per frequency with each strut's dynamic stiffness evaluated directly.

use mechnet_algebra::Mat;
use num_complex::Complex64;

/// The model as M ẍ + C ẋ + K x + Σ Lᵢᵀ Fᵢ_rest = E₀ u + E₁ u̇ with each strut's strictly
/// proper rest R/Dz kept as polynomials, so that H(s) is a small dense solve per frequency with
/// the struts' dynamic stiffness evaluated directly — no realisation scaling, and no
/// amplification near a pole at 0 that cancels (a strut without static stiffness).
#[derive(Clone, Debug)]
pub struct Dynamics {
    pub(crate) mass: Mat<f64>,
    pub(crate) damping: Mat<f64>,
    pub(crate) stiffness: Mat<f64>,
    pub(crate) e0: Mat<f64>,
    pub(crate) e1: Mat<f64>,
    /// Per strut: travel vector L and dynamic stiffness Z = MR²·s·Q (numerator, denominator).
    pub(crate) struts: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// Per output: coefficients of x, ẋ, ẍ and u, or the strut whose force it is.
    pub(crate) outputs: Vec<([Vec<f64>; 4], Option<usize>)>,
}

impl Dynamics {
    /// The same model with one more input, the combination Σ wᵢ·(input uᵢ).
    pub(crate) fn with_combined_input(&self, weights: &[(usize, f64)]) -> Dynamics {
        let widen = |e: &Mat<f64>| {
            let mut out = Mat::zeros(e.rows, e.cols + 1);
            for i in 0..e.rows {
                for j in 0..e.cols {
                    out.set(i, j, *e.get(i, j));
                }
                out.set(i, e.cols, weights.iter().map(|&(u, w)| w * e.get(i, u)).sum());
            }
            out
        };
        let mut d = self.clone();
        d.e0 = widen(&self.e0);
        d.e1 = widen(&self.e1);
        for (coefficients, _) in &mut d.outputs {
            let u = &coefficients[3];
            let combined = weights.iter().map(|&(i, w)| w * u.get(i).copied().unwrap_or(0.0)).sum();
            coefficients[3].resize(self.e0.cols, 0.0);
            coefficients[3].push(combined);
        }
        d
    }

    /// Output `y`'s response to a unit of input `u` at each of `points` (`None` exactly at a
    /// pole), reusing one workspace for all of them.
    pub fn response(&self, u: usize, y: usize, points: &[Complex64]) -> Vec<Option<Complex64>> {
        let n = self.mass.rows;
        let (m, c, k0) = (self.mass.entries(), self.damping.entries(), self.stiffness.entries());
        // Each strut's Lᵢ·Lⱼ, once.
        let outer: Vec<Vec<f64>> =
            self.struts.iter().map(|(l, _, _)| (0..n * n).map(|ij| l[ij / n] * l[ij % n]).collect()).collect();
        let e0: Vec<f64> = (0..n).map(|i| *self.e0.get(i, u)).collect();
        let e1: Vec<f64> = (0..n).map(|i| *self.e1.get(i, u)).collect();
        let (out, strut) = (&self.outputs[y].0, self.outputs[y].1);
        let direct = out[3].get(u).copied().unwrap_or(0.0);
        let mut k = vec![Complex64::new(0.0, 0.0); n * n];
        let mut x = vec![Complex64::new(0.0, 0.0); n];
        let mut z = vec![Complex64::new(0.0, 0.0); self.struts.len()];
        points
            .iter()
            .map(|&s| {
                let s2 = s * s;
                let horner = |c: &[f64]| c.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, &x| acc * s + x);
                for i in 0..z.len() {
                    // Identical struts (the usual half car) share one evaluation.
                    let (_, num, den) = &self.struts[i];
                    let same = (0..i).find(|&j| self.struts[j].1 == *num && self.struts[j].2 == *den);
                    z[i] = match same {
                        Some(j) => z[j],
                        None => horner(num) / horner(den),
                    };
                }
                for ij in 0..n * n {
                    let mut v = s2 * m[ij] + s * c[ij] + k0[ij];
                    for (zi, o) in z.iter().zip(&outer) {
                        v += zi * o[ij];
                    }
                    k[ij] = v;
                }
                for i in 0..n {
                    x[i] = e0[i] + s * e1[i];
                }
                solve_dense(&mut k, &mut x, n)?;
                let dot = |c: &[f64]| c.iter().zip(&x).map(|(a, b)| b * a).sum::<Complex64>();
                Some(match strut {
                    Some(i) => z[i] * dot(&self.struts[i].0),
                    None => dot(&out[0]) + dot(&out[1]) * s + dot(&out[2]) * s2 + direct,
                })
            })
            .collect()
    }

    /// Every output's response to a unit of input `u` at complex frequency `s`, or `None`
    /// exactly at a pole.
    pub fn transfer(&self, s: Complex64, u: usize) -> Option<Vec<Complex64>> {
        let n = self.mass.rows;
        let at = |m: &Mat<f64>, i: usize, j: usize| *m.get(i, j);
        let horner = |c: &[f64]| c.iter().rev().fold(Complex64::new(0.0, 0.0), |acc, &x| acc * s + x);
        let z: Vec<Complex64> = self.struts.iter().map(|(_, num, den)| horner(num) / horner(den)).collect();
        let mut k = vec![Complex64::new(0.0, 0.0); n * n];
        for i in 0..n {
            for j in 0..n {
                let mut v = s * s * at(&self.mass, i, j) + s * at(&self.damping, i, j) + at(&self.stiffness, i, j);
                for ((l, _, _), zi) in self.struts.iter().zip(&z) {
                    v += zi * l[i] * l[j];
                }
                k[i * n + j] = v;
            }
        }
        let mut x: Vec<Complex64> = (0..n).map(|i| at(&self.e0, i, u) + s * at(&self.e1, i, u)).collect();
        solve_dense(&mut k, &mut x, n)?;
        let dot = |c: &[f64], v: &[Complex64]| c.iter().zip(v).map(|(a, b)| b * a).sum::<Complex64>();
        Some(
            self.outputs
                .iter()
                .map(|([px, pv, pa, pu], strut)| match strut {
                    Some(i) => z[*i] * dot(&self.struts[*i].0, &x),
                    None => {
                        let direct = pu.get(u).copied().unwrap_or(0.0);
                        dot(px, &x) + dot(pv, &x) * s + dot(pa, &x) * s * s + direct
                    }
                })
                .collect(),
        )
    }
}

/// Gaussian elimination with partial pivoting, in place (Cramer's rule for 2 × 2); `None`
/// when singular.
fn solve_dense(a: &mut [Complex64], b: &mut [Complex64], n: usize) -> Option<()> {
    if n == 2 {
        let det = a[0] * a[3] - a[1] * a[2];
        if det.norm_sqr() == 0.0 {
            return None;
        }
        let (b0, b1) = (b[0], b[1]);
        b[0] = (b0 * a[3] - b1 * a[1]) / det;
        b[1] = (a[0] * b1 - a[2] * b0) / det;
        return Some(());
    }
    // One reciprocal per pivot: complex division costs several multiplications.
    let mut inverse_pivots = [Complex64::new(0.0, 0.0); 8];
    let mut inverse_pivots_heap = Vec::new();
    let inv: &mut [Complex64] = if n <= 8 {
        &mut inverse_pivots[..n]
    } else {
        inverse_pivots_heap.resize(n, Complex64::new(0.0, 0.0));
        &mut inverse_pivots_heap
    };
    for k in 0..n {
        let mut p = k;
        for i in k + 1..n {
            if a[i * n + k].norm_sqr() > a[p * n + k].norm_sqr() {
                p = i;
            }
        }
        if a[p * n + k].norm_sqr() == 0.0 {
            return None;
        }
        if p != k {
            for j in k..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        inv[k] = a[k * n + k].inv();
        for i in k + 1..n {
            let f = a[i * n + k] * inv[k];
            if f.norm_sqr() == 0.0 {
                continue;
            }
            for j in k + 1..n {
                let t = a[k * n + j];
                a[i * n + j] -= f * t;
            }
            let t = b[k];
            b[i] -= f * t;
        }
    }
    for i in (0..n).rev() {
        let mut acc = b[i];
        for j in i + 1..n {
            acc -= a[i * n + j] * b[j];
        }
        b[i] = acc * inv[i];
    }
    Some(())
}
