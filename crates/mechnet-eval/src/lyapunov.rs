//! White-road variances in exact rationals, for models whose Lyapunov equation f64 cannot
//! solve to the digits it prints: a nearly undamped mode (a 10⁻¹⁵ N·s/m damper) or a strut
//! far stiffer than the tyre puts eigenvalue sums λᵢ + λⱼ near 0, and the Kronecker operator's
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
