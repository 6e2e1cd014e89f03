//! Small constructors of scalars, vectors and matrices in any field, and the conversion of an
//! f64 matrix to nalgebra's.

use mechnet_algebra::{Mat, Scalar};
use nalgebra::DMatrix;

/// The integer `x` in field `T`.
pub(crate) fn q<T: Scalar>(x: i64) -> T {
    T::from_i64(x)
}

/// The `i`th unit vector of length `n`.
pub(crate) fn unit_vector<T: Scalar>(n: usize, i: usize) -> Vec<T> {
    let mut v = vec![q(0); n];
    v[i] = q(1);
    v
}

/// The diagonal matrix with diagonal `d`.
pub(crate) fn diag<T: Scalar>(d: &[T]) -> Mat<T> {
    let mut m = Mat::zeros(d.len(), d.len());
    for (i, x) in d.iter().enumerate() {
        m.set(i, i, x.clone());
    }
    m
}

/// The matrix with rows `rows`, all of one length.
pub(crate) fn from_rows<T: Scalar>(rows: &[Vec<T>]) -> Mat<T> {
    let mut m = Mat::zeros(rows.len(), rows[0].len());
    for (i, r) in rows.iter().enumerate() {
        for (j, x) in r.iter().enumerate() {
            m.set(i, j, x.clone());
        }
    }
    m
}

/// The 1 × n matrix `v`.
pub(crate) fn row<T: Scalar>(v: &[T]) -> Mat<T> {
    from_rows(&[v.to_vec()])
}

/// The same f64 matrix as nalgebra's.
pub(crate) fn to_dmatrix(m: &Mat<f64>) -> DMatrix<f64> {
    DMatrix::from_row_slice(m.rows, m.cols, m.entries())
}
