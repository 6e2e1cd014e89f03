//! White-road variances in exact rationals, for models whose Lyapunov equation f64 cannot
//! solve to the digits it prints: a nearly undamped mode (a 10⁻¹⁵ N·s/m damper) or a strut
//! far stiffer than the tyre puts eigenvalue sums λᵢ + λⱼ near 0, and the Lyapunov operator's
//! condition number beyond 1/ε. The exact state space has no such trouble: P is found by
//! fraction-free (Bareiss) elimination of the n(n+1)/2 equations of the symmetric P.

use mechnet_algebra::{BigInt, BigRational, QMat};
use num_integer::Integer;
use num_traits::{One, Zero};

/// Most states the exact route takes: n(n+1)/2 = 78 unknowns, whose Bareiss elimination on
/// integers of a few thousand digits takes a few seconds at most.
pub const MAX_EXACT_STATES: usize = 12;

/// c P cᵀ for each output `ys` (rows of `c`), summed over `sides` (each a set of inputs of `b`
/// that see one road at the same time), with A P + P Aᵀ + β βᵀ = 0 and β = A⁻¹ Σ bᵤ: the
/// variances of [`crate::white_road_rms`] before scaling, exactly. `None` when the model has
/// more than [`MAX_EXACT_STATES`] states or A or the Lyapunov operator is singular.
pub fn exact_white_road_variances(
    a: &QMat,
    b: &QMat,
    c: &QMat,
    ys: &[usize],
    sides: &[Vec<usize>],
) -> Option<Vec<BigRational>> {
    let n = a.rows;
    if n > MAX_EXACT_STATES {
        return None;
    }
    let a_inv = a.inverse()?;
    let mut variances = vec![BigRational::zero(); ys.len()];
    for side in sides {
        let mut input = QMat::zeros(n, 1);
        for &u in side {
            for i in 0..n {
                input.add_at(i, 0, b.get(i, u));
            }
        }
        let beta = a_inv.mul(&input);
        let p = symmetric_lyapunov(a, &beta)?;
        for (v, &y) in variances.iter_mut().zip(ys) {
            for i in 0..n {
                for j in 0..n {
                    *v += c.get(y, i) * p[index(i, j)].clone() * c.get(y, j);
                }
            }
        }
    }
    Some(variances)
}

/// A minimal realisation (A_c, b_c, c_c) of the channel c (sI − A)⁻¹ b (`b` one column, `c`
/// one row), exactly: the part of the model that `c` sees and `b` reaches (Kalman's
/// decomposition, by Krylov sequences). A mode the channel does not see — the body's height
/// over a strut without static stiffness, seen by no acceleration — is gone, so the channel's
/// poles are those of A_c. The observable part is in observer form (rows c, cA, …, cA^{k−1},
/// whose span A keeps), then its reachable part in controller form (columns b, Ab, …).
pub fn minimal_channel(a: &QMat, b: &QMat, c: &QMat) -> (QMat, QMat, QMat) {
    let n = a.rows;
    let row = |m: &QMat, i: usize| (0..m.cols).map(|j| m.get(i, j).clone()).collect::<Vec<_>>();
    let col = |m: &QMat, j: usize| (0..m.rows).map(|i| m.get(i, j).clone()).collect::<Vec<_>>();
    // Observable part: R = [c; cA; …] until cA^k depends on the rows before, cA^k = Σ αᵢ cAⁱ.
    let mut rows: Vec<Vec<BigRational>> = vec![row(c, 0)];
    let alpha = loop {
        let last = QMat::from_rows(&rows[rows.len() - 1..]).mul(a);
        let next = row(&last, 0);
        match combination(&rows, &next) {
            Some(alpha) => break alpha,
            None if rows.len() < n => rows.push(next),
            None => unreachable!("n + 1 vectors of length n are dependent"),
        }
    };
    let k = rows.len();
    // R A = A_o R: a shift, with the dependence in the last row; b_o = R b, c_o = e₀.
    let a_o = companion_rows(&alpha);
    let b_o = QMat::from_rows(&rows).mul(b);
    // Reachable part of (A_o, b_o): K = [b_o, A_o b_o, …] until A_o^m b_o = Σ γᵢ A_oⁱ b_o.
    let mut cols: Vec<Vec<BigRational>> = vec![col(&b_o, 0)];
    let gamma = loop {
        let next = col(&a_o.mul(&QMat::from_columns(&cols[cols.len() - 1..])), 0);
        match combination(&cols, &next) {
            Some(gamma) => break gamma,
            None if cols.len() < k => cols.push(next),
            None => unreachable!("k + 1 vectors of length k are dependent"),
        }
    };
    // A_o K = K A_c: a shift down, with the dependence in the last column; b_c = e₀, c_c = c_o K.
    let a_c = companion_rows(&gamma).transpose();
    let m = cols.len();
    let mut b_c = QMat::zeros(m, 1);
    b_c.set(0, 0, BigRational::one());
    let k_mat = QMat::from_columns(&cols);
    let c_c = QMat::from_rows(&[(0..m).map(|j| k_mat.get(0, j).clone()).collect()]);
    (a_c, b_c, c_c)
}

/// The k × k matrix with ones on its superdiagonal and `alpha` as its last row: the map a
/// Krylov basis of rows obeys.
fn companion_rows(alpha: &[BigRational]) -> QMat {
    let k = alpha.len();
    let mut m = QMat::zeros(k, k);
    for i in 0..k.saturating_sub(1) {
        m.set(i, i + 1, BigRational::one());
    }
    for (j, x) in alpha.iter().enumerate() {
        m.set(k - 1, j, x.clone());
    }
    m
}

/// The coefficients α with `v` = Σ αᵢ `basis`ᵢ, or `None` when `v` is independent of the
/// basis (which is independent itself), by exact elimination.
fn combination(basis: &[Vec<BigRational>], v: &[BigRational]) -> Option<Vec<BigRational>> {
    let (k, n) = (basis.len(), v.len());
    // Columns: the basis vectors, then v; rows: the n coordinates.
    let mut m: Vec<Vec<BigRational>> =
        (0..n).map(|i| basis.iter().map(|b| b[i].clone()).chain([v[i].clone()]).collect()).collect();
    let mut pivots = Vec::new();
    let mut r = 0;
    for j in 0..k {
        let Some(p) = (r..n).find(|&i| !m[i][j].is_zero()) else { continue };
        m.swap(r, p);
        let inv = BigRational::one() / m[r][j].clone();
        for x in m[r].iter_mut() {
            *x *= inv.clone();
        }
        let pivot = m[r].clone();
        for (i, row) in m.iter_mut().enumerate() {
            if i != r && !row[j].is_zero() {
                let f = row[j].clone();
                for (x, p) in row.iter_mut().zip(&pivot) {
                    *x -= p.clone() * f.clone();
                }
            }
        }
        pivots.push(j);
        r += 1;
    }
    // Consistent exactly when no row left below the pivots holds a nonzero right side.
    if (r..n).any(|i| !m[i][k].is_zero()) {
        return None;
    }
    let mut alpha = vec![BigRational::zero(); k];
    for (i, &j) in pivots.iter().enumerate() {
        alpha[j] = m[i][k].clone();
    }
    Some(alpha)
}

/// The position of Pᵢⱼ = Pⱼᵢ among the unknowns (upper triangle, row by row).
fn index(i: usize, j: usize) -> usize {
    let (i, j) = (i.min(j), i.max(j));
    j * (j + 1) / 2 + i
}

/// The upper triangle of P with A P + P Aᵀ + β βᵀ = 0 (β a column), or `None` when singular.
fn symmetric_lyapunov(a: &QMat, beta: &QMat) -> Option<Vec<BigRational>> {
    let n = a.rows;
    let m = n * (n + 1) / 2;
    let mut rows = Vec::with_capacity(m);
    for j in 0..n {
        for i in 0..=j {
            // Row (i, j): Σₗ Aᵢₗ Pₗⱼ + Σₗ Aⱼₗ Pᵢₗ = −βᵢ βⱼ.
            let mut row = vec![BigRational::zero(); m + 1];
            for l in 0..n {
                row[index(l, j)] += a.get(i, l);
                row[index(i, l)] += a.get(j, l);
            }
            row[m] = -(beta.get(i, 0) * beta.get(j, 0));
            rows.push(integer_row(&row));
        }
    }
    bareiss_solve(rows)
}

/// A row of rationals times the least common multiple of its denominators.
fn integer_row(row: &[BigRational]) -> Vec<BigInt> {
    let lcm = row.iter().fold(BigInt::one(), |l, x| l.lcm(x.denom()));
    row.iter().map(|x| x.numer() * (&lcm / x.denom())).collect()
}

/// Solves the square system whose augmented integer rows are `rows` by Bareiss's
/// fraction-free elimination (every division exact), then back substitution in rationals.
fn bareiss_solve(mut rows: Vec<Vec<BigInt>>) -> Option<Vec<BigRational>> {
    let m = rows.len();
    let mut previous = BigInt::one();
    for k in 0..m {
        let pivot = (k..m).find(|&r| !rows[r][k].is_zero())?;
        rows.swap(k, pivot);
        let (done, rest) = rows.split_at_mut(k + 1);
        let top = &done[k];
        for row in rest {
            for j in k + 1..=m {
                row[j] = (&top[k] * &row[j] - &row[k] * &top[j]) / &previous;
            }
            row[k] = BigInt::zero();
        }
        previous = top[k].clone();
    }
    let mut x = vec![BigRational::zero(); m];
    for k in (0..m).rev() {
        let mut sum = BigRational::from_integer(rows[k][m].clone());
        for j in k + 1..m {
            sum -= BigRational::from_integer(rows[k][j].clone()) * &x[j];
        }
        x[k] = sum / BigRational::from_integer(rows[k][k].clone());
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(n: i64, d: i64) -> BigRational {
        BigRational::new(n.into(), d.into())
    }

    #[test]
    fn a_damped_oscillator_has_its_closed_form_gramian() {
        // ẍ + 2ζω ẋ + ω² x = u: with A = [[0, 1], [−ω², −2ζω]], b = (0, 1) and β = A⁻¹b =
        // (−1/ω², 0), P solves A P + P Aᵀ + β βᵀ = 0; check the residual exactly.
        let mut a = QMat::zeros(2, 2);
        a.set(0, 1, q(1, 1));
        a.set(1, 0, q(-9, 1));
        a.set(1, 1, q(-1, 1_000_000_000_000_000));
        let mut beta = QMat::zeros(2, 1);
        beta.set(0, 0, q(-1, 9));
        let p = symmetric_lyapunov(&a, &beta).unwrap();
        let full = |i: usize, j: usize| p[index(i, j)].clone();
        for i in 0..2 {
            for j in 0..2 {
                let mut r = beta.get(i, 0) * beta.get(j, 0);
                for l in 0..2 {
                    r += a.get(i, l) * full(l, j) + full(i, l) * a.get(j, l);
                }
                assert!(r.is_zero(), "residual ({i}, {j}) = {r}");
            }
        }
    }
}
