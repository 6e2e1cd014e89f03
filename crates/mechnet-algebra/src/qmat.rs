//! Small dense matrices over exact rationals or f64: enough linear algebra to build
//! state-space models once, generically, and take an exact characteristic polynomial.

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, ToPrimitive, Zero};

use crate::ZPoly;

/// A field to compute in: exact rationals, or f64.
pub trait Scalar:
    Clone
    + PartialEq
    + Zero
    + One
    + Neg<Output = Self>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
{
    /// The value of an exact rational in this field.
    fn from_rational(x: &BigRational) -> Self;
    /// The value of an integer in this field.
    fn from_integer(x: &BigInt) -> Self;
    /// The value of a small integer in this field.
    fn from_i64(x: i64) -> Self;
    /// The nearest f64.
    fn to_f64(&self) -> f64;
}

impl Scalar for BigRational {
    fn from_rational(x: &BigRational) -> Self {
        x.clone()
    }
    fn from_integer(x: &BigInt) -> Self {
        BigRational::from_integer(x.clone())
    }
    fn from_i64(x: i64) -> Self {
        BigRational::from_integer(x.into())
    }
    fn to_f64(&self) -> f64 {
        ToPrimitive::to_f64(self).unwrap_or(f64::NAN)
    }
}

impl Scalar for f64 {
    fn from_rational(x: &BigRational) -> Self {
        ToPrimitive::to_f64(x).unwrap_or(f64::NAN)
    }
    fn from_integer(x: &BigInt) -> Self {
        ToPrimitive::to_f64(x).unwrap_or(f64::NAN)
    }
    fn from_i64(x: i64) -> Self {
        x as f64
    }
    fn to_f64(&self) -> f64 {
        *self
    }
}

/// Two matrices an operation needs of one shape are not: a bug in the code that built them,
/// never a property of the input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("internal error: a {}×{} matrix combined with a {}×{} one", left.0, left.1, right.0, right.1)]
pub struct ShapeError {
    /// Rows and columns of the left operand.
    pub left: (usize, usize),
    /// Rows and columns of the right operand.
    pub right: (usize, usize),
}

/// A dense `rows × cols` matrix, row-major.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Mat<T> {
    /// Number of rows.
    pub rows: usize,
    /// Number of columns.
    pub cols: usize,
    data: Vec<T>,
}

/// A matrix of exact rationals.
pub type QMat = Mat<BigRational>;

impl<T: Scalar> Mat<T> {
    /// The zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Mat<T> {
        Mat { rows, cols, data: vec![T::zero(); rows * cols] }
    }

    /// The identity.
    pub fn identity(n: usize) -> Mat<T> {
        let mut m = Mat::zeros(n, n);
        for i in 0..n {
            m.set(i, i, T::one());
        }
        m
    }

    /// The matrix with these rows (each as long as the first).
    pub fn from_rows(rows: &[Vec<T>]) -> Mat<T> {
        let cols = rows.first().map_or(0, Vec::len);
        debug_assert!(rows.iter().all(|r| r.len() == cols), "rows of one length");
        Mat { rows: rows.len(), cols, data: rows.iter().flat_map(|r| r.iter().cloned()).collect() }
    }

    /// The matrix with these columns (each as long as the first).
    pub fn from_columns(columns: &[Vec<T>]) -> Mat<T> {
        Mat::from_rows(columns).transpose()
    }

    /// The transpose.
    pub fn transpose(&self) -> Mat<T> {
        let mut t = Mat::zeros(self.cols, self.rows);
        for i in 0..self.rows {
            for j in 0..self.cols {
                t.set(j, i, self.get(i, j).clone());
            }
        }
        t
    }

    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> &T {
        &self.data[i * self.cols + j]
    }

    /// Sets entry `(i, j)`.
    pub fn set(&mut self, i: usize, j: usize, v: T) {
        self.data[i * self.cols + j] = v;
    }

    /// Adds `v` to entry `(i, j)`.
    pub fn add_at(&mut self, i: usize, j: usize, v: &T) {
        self.data[i * self.cols + j] += v.clone();
    }

    /// `self · other`.
    pub fn mul(&self, other: &Mat<T>) -> Mat<T> {
        assert_eq!(self.cols, other.rows, "shapes");
        let mut out = Mat::zeros(self.rows, other.cols);
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.get(i, k);
                if a.is_zero() {
                    continue;
                }
                for j in 0..other.cols {
                    let b = other.get(k, j);
                    if !b.is_zero() {
                        out.data[i * other.cols + j] += a.clone() * b.clone();
                    }
                }
            }
        }
        out
    }

    /// `self + c · other`, or a [`ShapeError`] when their shapes differ (a bug in the caller:
    /// a debug build stops there).
    pub fn add_scaled(&self, other: &Mat<T>, c: &T) -> Result<Mat<T>, ShapeError> {
        self.same_shape(other)?;
        let mut out = self.clone();
        for (o, x) in out.data.iter_mut().zip(&other.data) {
            if !x.is_zero() {
                *o += x.clone() * c.clone();
            }
        }
        Ok(out)
    }

    /// `Ok` when `other` has this matrix's shape.
    pub fn same_shape(&self, other: &Mat<T>) -> Result<(), ShapeError> {
        if (self.rows, self.cols) == (other.rows, other.cols) {
            return Ok(());
        }
        let e = ShapeError { left: (self.rows, self.cols), right: (other.rows, other.cols) };
        debug_assert!(false, "{e}");
        Err(e)
    }

    /// `c · self`.
    pub fn scale(&self, c: &T) -> Mat<T> {
        Mat { rows: self.rows, cols: self.cols, data: self.data.iter().map(|x| x.clone() * c.clone()).collect() }
    }

    /// The same matrix in another field.
    pub fn convert<U: Scalar>(&self, f: impl Fn(&T) -> U) -> Mat<U> {
        Mat { rows: self.rows, cols: self.cols, data: self.data.iter().map(f).collect() }
    }

    /// The entries, row-major.
    pub fn entries(&self) -> &[T] {
        &self.data
    }

    /// The inverse by Gauss–Jordan elimination, or `None` when singular.
    pub fn inverse(&self) -> Option<Mat<T>> {
        assert_eq!(self.rows, self.cols, "square");
        let n = self.rows;
        let mut a = self.clone();
        let mut inv: Mat<T> = Mat::identity(n);
        for col in 0..n {
            let pivot = (col..n).find(|&r| !a.get(r, col).is_zero())?;
            if pivot != col {
                for j in 0..n {
                    a.data.swap(pivot * n + j, col * n + j);
                    inv.data.swap(pivot * n + j, col * n + j);
                }
            }
            let p = T::one() / a.get(col, col).clone();
            for j in 0..n {
                a.data[col * n + j] *= p.clone();
                inv.data[col * n + j] *= p.clone();
            }
            for r in 0..n {
                if r == col || a.get(r, col).is_zero() {
                    continue;
                }
                let f = a.get(r, col).clone();
                for j in 0..n {
                    let (x, y) = (a.get(col, j).clone(), inv.get(col, j).clone());
                    a.data[r * n + j] -= f.clone() * x;
                    inv.data[r * n + j] -= f.clone() * y;
                }
            }
        }
        Some(inv)
    }

    /// A rectangular block `rows × cols` starting at `(i, j)`, copied in.
    pub fn set_block(&mut self, i: usize, j: usize, block: &Mat<T>) {
        for r in 0..block.rows {
            for c in 0..block.cols {
                self.set(i + r, j + c, block.get(r, c).clone());
            }
        }
    }
}

impl QMat {
    /// The characteristic polynomial det(sI − A) with integer coefficients (scaled to be
    /// primitive with a positive leading coefficient), in O(n³) exact operations: reduction to
    /// upper Hessenberg form by exact similarity transforms, then the Hessenberg recurrence
    /// (H. Cohen, *A Course in Computational Algebraic Number Theory*, Algorithm 2.2.9).
    pub fn characteristic_polynomial(&self) -> ZPoly {
        assert_eq!(self.rows, self.cols, "square");
        let n = self.rows;
        let mut h = self.clone();
        for m in 1..n.saturating_sub(1) {
            let Some(i) = (m..n).find(|&i| !h.get(i, m - 1).is_zero()) else { continue };
            if i != m {
                for j in 0..n {
                    h.data.swap(i * n + j, m * n + j);
                }
                for r in 0..n {
                    h.data.swap(r * n + i, r * n + m);
                }
            }
            let pivot = h.get(m, m - 1).clone();
            for i in m + 1..n {
                if h.get(i, m - 1).is_zero() {
                    continue;
                }
                let u = h.get(i, m - 1) / &pivot;
                // row_i -= u·row_m, then col_m += u·col_i (a similarity transform).
                for j in 0..n {
                    let t = &u * h.get(m, j);
                    h.data[i * n + j] -= t;
                }
                for r in 0..n {
                    let t = &u * h.get(r, i);
                    h.data[r * n + m] += t;
                }
            }
        }
        // p_m = (s − h_mm) p_{m−1} − Σ_i h_{m−i,m} · Π h_{j,j−1} · p_{m−i−1}  (0-based below)
        let mut p: Vec<Vec<BigRational>> = vec![vec![BigRational::one()]];
        for m in 1..=n {
            let prev = &p[m - 1];
            let mut next = vec![BigRational::zero(); m + 1];
            for (k, c) in prev.iter().enumerate() {
                next[k + 1] += c;
                next[k] -= c * h.get(m - 1, m - 1);
            }
            let mut t = BigRational::one();
            for i in 1..m {
                t *= h.get(m - i, m - i - 1);
                if t.is_zero() {
                    break;
                }
                let f = &t * h.get(m - i - 1, m - 1);
                if !f.is_zero() {
                    for (k, c) in p[m - i - 1].iter().enumerate() {
                        next[k] -= &f * c;
                    }
                }
            }
            p.push(next);
        }
        let coeffs = &p[n];
        let lcm = coeffs.iter().fold(BigInt::one(), |l, c| l.lcm(c.denom()));
        ZPoly::new(coeffs.iter().map(|c| (c * BigRational::from_integer(lcm.clone())).to_integer()).collect())
            .primitive()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_core::{Rng, SeedableRng};
    use rand_pcg::Pcg64Mcg;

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

    /// det(sI − A) by the Faddeev–LeVerrier recurrence: an independent O(n⁴) method.
    fn faddeev_leverrier(a: &QMat) -> ZPoly {
        let n = a.rows;
        let mut c = vec![BigRational::zero(); n + 1];
        c[n] = BigRational::one();
        let mut m = QMat::zeros(n, n);
        for k in 1..=n {
            let mut next = a.mul(&m);
            for i in 0..n {
                next.add_at(i, i, &c[n - k + 1]);
            }
            let am = a.mul(&next);
            let trace: BigRational = (0..n).map(|i| am.get(i, i).clone()).sum();
            c[n - k] = -trace / BigRational::from_integer(BigInt::from(k));
            m = next;
        }
        let lcm = c.iter().fold(BigInt::one(), |l, x| l.lcm(x.denom()));
        ZPoly::new(c.iter().map(|x| (x * BigRational::from_integer(lcm.clone())).to_integer()).collect()).primitive()
    }

    #[test]
    fn hessenberg_characteristic_polynomial_matches_faddeev_leverrier() {
        let mut rng = Pcg64Mcg::seed_from_u64(1);
        for n in 1..9 {
            for sparse in [false, true] {
                let mut a = QMat::zeros(n, n);
                for i in 0..n {
                    for j in 0..n {
                        let word = rng.next_u64();
                        let v = (word % 19) as i64 - 9;
                        if !sparse || word.is_multiple_of(3) {
                            a.set(i, j, BigRational::new(v.into(), ((word >> 8) % 5 + 1).into()));
                        }
                    }
                }
                assert_eq!(a.characteristic_polynomial(), faddeev_leverrier(&a), "n = {n}, sparse = {sparse}");
            }
        }
    }
}
