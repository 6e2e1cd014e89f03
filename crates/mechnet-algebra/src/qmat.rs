//! Small dense matrices of exact rationals: enough linear algebra to build state-space models
//! exactly and take their characteristic polynomial.

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};

use crate::ZPoly;

/// A dense `rows × cols` matrix of rationals, row-major.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct QMat {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    data: Vec<BigRational>,
}

impl QMat {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> QMat {
        QMat { rows, cols, data: vec![BigRational::zero(); rows * cols] }
    }

    /// The identity.
    pub fn identity(n: usize) -> QMat {
        let mut m = QMat::zeros(n, n);
        for i in 0..n {
            m.set(i, i, BigRational::one());
        }
        m
    }

    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> &BigRational {
        &self.data[i * self.cols + j]
    }

    /// Sets entry `(i, j)`.
    pub fn set(&mut self, i: usize, j: usize, v: BigRational) {
        self.data[i * self.cols + j] = v;
    }

    /// Adds `v` to entry `(i, j)`.
    pub fn add_at(&mut self, i: usize, j: usize, v: &BigRational) {
        self.data[i * self.cols + j] += v;
    }

    /// `self · other`.
    pub fn mul(&self, other: &QMat) -> QMat {
        assert_eq!(self.cols, other.rows, "shapes");
        let mut out = QMat::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.get(i, k);
                if a.is_zero() {
                    continue;
                }
                for j in 0..other.cols {
                    let b = other.get(k, j);
                    if !b.is_zero() {
                        out.data[i * other.cols + j] += a * b;
                    }
                }
            }
        }
        out
    }

    /// `self + c · other`.
    pub fn add_scaled(&self, other: &QMat, c: &BigRational) -> QMat {
        let mut out = self.clone();
        for (o, x) in out.data.iter_mut().zip(&other.data) {
            *o += x * c;
        }
        out
    }

    /// `c · self`.
    pub fn scale(&self, c: &BigRational) -> QMat {
        QMat { rows: self.rows, cols: self.cols, data: self.data.iter().map(|x| x * c).collect() }
    }

    /// The inverse by Gauss–Jordan elimination, or `None` when singular.
    pub fn inverse(&self) -> Option<QMat> {
        assert_eq!(self.rows, self.cols, "square");
        let n = self.rows;
        let mut a = self.clone();
        let mut inv = QMat::identity(n);
        for col in 0..n {
            let pivot = (col..n).find(|&r| !a.get(r, col).is_zero())?;
            if pivot != col {
                for j in 0..n {
                    a.data.swap(pivot * n + j, col * n + j);
                    inv.data.swap(pivot * n + j, col * n + j);
                }
            }
            let p = a.get(col, col).recip();
            for j in 0..n {
                a.data[col * n + j] *= &p;
                inv.data[col * n + j] *= &p;
            }
            for r in 0..n {
                if r == col || a.get(r, col).is_zero() {
                    continue;
                }
                let f = a.get(r, col).clone();
                for j in 0..n {
                    let (x, y) = (a.get(col, j).clone(), inv.get(col, j).clone());
                    a.data[r * n + j] -= &f * x;
                    inv.data[r * n + j] -= &f * y;
                }
            }
        }
        Some(inv)
    }

    /// A rectangular block `rows × cols` starting at `(i, j)`, copied in.
    pub fn set_block(&mut self, i: usize, j: usize, block: &QMat) {
        for r in 0..block.rows {
            for c in 0..block.cols {
                self.set(i + r, j + c, block.get(r, c).clone());
            }
        }
    }

    /// The entries as f64, row-major.
    pub fn to_f64(&self) -> Vec<f64> {
        self.data.iter().map(|x| x.to_f64().unwrap_or(f64::NAN)).collect()
    }

    /// The characteristic polynomial det(sI − A) with integer coefficients (scaled to be
    /// primitive; monic up to that positive factor), by the Faddeev–LeVerrier recurrence.
    pub fn characteristic_polynomial(&self) -> ZPoly {
        assert_eq!(self.rows, self.cols, "square");
        let n = self.rows;
        let mut coeffs = vec![BigRational::zero(); n + 1];
        coeffs[n] = BigRational::one();
        let mut m = QMat::zeros(n, n);
        for k in 1..=n {
            // M_k = A·M_{k-1} + c_{n-k+1}·I ; c_{n-k} = −tr(A·M_k)/k
            let mut next = self.mul(&m);
            for i in 0..n {
                next.add_at(i, i, &coeffs[n - k + 1]);
            }
            let am = self.mul(&next);
            let trace: BigRational = (0..n).map(|i| am.get(i, i).clone()).sum();
            coeffs[n - k] = -trace / BigRational::from_integer(BigInt::from(k));
            m = next;
        }
        let lcm = coeffs.iter().fold(BigInt::one(), |l, c| l.lcm(c.denom()));
        ZPoly::new(coeffs.iter().map(|c| (c * BigRational::from_integer(lcm.clone())).to_integer()).collect())
            .primitive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64) -> BigRational {
        BigRational::from_integer(n.into())
    }

    #[test]
    fn inverse_and_characteristic_polynomial() {
        let mut a = QMat::zeros(2, 2);
        a.set(0, 1, q(1));
        a.set(1, 0, q(-2));
        a.set(1, 1, q(-3));
        // s² + 3s + 2
        assert_eq!(a.characteristic_polynomial(), ZPoly::new(vec![2.into(), 3.into(), 1.into()]));
        let inv = a.inverse().unwrap();
        assert_eq!(a.mul(&inv), QMat::identity(2));
        assert!(QMat::zeros(2, 2).inverse().is_none());
    }
}
