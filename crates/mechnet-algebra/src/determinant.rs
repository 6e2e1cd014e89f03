//! Determinants of a sparse symmetric matrix of integer polynomials in `s`, by elimination
//! modulo word-sized primes.
//!
//! The elimination pattern (the fill) is worked out once from the sparsity alone. Then, for
//! each prime, the matrix is evaluated at points `s = 1, 2, …` and eliminated there in
//! machine arithmetic; the products of the pivots are the determinants' values, and
//! interpolation gives their coefficients modulo the prime. The Chinese remainder theorem
//! joins the primes. How many primes are needed comes from a bound on the coefficients
//! (below), so the result is exact as it stands: no big number is formed until the images
//! are joined, and no fraction at all.

use std::collections::HashMap;

use num_bigint::BigInt;
use num_traits::Signed;
use rayon::prelude::*;

use crate::ZPoly;
use crate::modular::{Crt, Field, primes};

/// A symmetric `n × n` matrix whose entries are integer polynomials in `s`, given by its
/// nonzero entries on and above the diagonal.
#[derive(Clone, Debug, Default)]
pub struct SymmetricPolyMatrix {
    n: usize,
    entries: HashMap<(usize, usize), ZPoly>,
}

/// `det M` and the determinant of `M`'s leading `(n−1) × (n−1)` block (`M` without its last
/// row and column; 1 when `n = 1`).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Determinants {
    /// `det M`.
    pub whole: ZPoly,
    /// The determinant of the leading block.
    pub leading: ZPoly,
}

impl SymmetricPolyMatrix {
    /// The zero matrix of size `n`.
    pub fn zeros(n: usize) -> SymmetricPolyMatrix {
        SymmetricPolyMatrix { n, entries: HashMap::new() }
    }

    /// Adds `value` to the entries `(i, j)` and `(j, i)`.
    pub fn add(&mut self, i: usize, j: usize, value: &ZPoly) {
        assert!(i < self.n && j < self.n, "an entry outside the matrix");
        let key = (i.min(j), i.max(j));
        let entry = self.entries.entry(key).or_insert_with(ZPoly::zero);
        *entry = entry.add(value);
    }

    /// Both determinants, eliminating rows in their order (row 0 first, without pivoting),
    /// unless that would take more than `max_operations` products modulo a prime (estimated
    /// from the bounds and the fill before any is done; about 10⁹ take a second).
    pub fn determinants(&self, max_operations: f64) -> Result<Determinants, DeterminantError> {
        let n = self.n;
        if n == 0 {
            return Err(DeterminantError::Singular);
        }
        // deg det ≤ Σ over rows of the row's largest degree.
        let mut row_degree = vec![0usize; n];
        // |every coefficient| ≤ Σ |coefficients| of det ≤ Π over rows of Σ |coefficients|
        // of the row's entries (expand the determinant by permutations).
        let mut row_weight = vec![BigInt::from(0); n];
        for (&(i, j), p) in &self.entries {
            let degree = p.degree().unwrap_or(0);
            let weight: BigInt = p.coeffs().iter().map(|c| c.abs()).sum();
            for r in if i == j { vec![i] } else { vec![i, j] } {
                row_degree[r] = row_degree[r].max(degree);
                row_weight[r] += &weight;
            }
        }
        let degree: usize = row_degree.iter().sum();
        let bound_bits: u64 = row_weight.iter().map(|w| w.bits().max(1)).sum();
        // Each prime exceeds 2³⁰, and the modulus must exceed twice the bound.
        let prime_count = (bound_bits + 2).div_ceil(30);
        let too_large = |updates: usize| DeterminantError::TooLarge {
            operations: prime_count as f64 * (degree + 1) as f64 * updates as f64,
            max_operations,
            bits: bound_bits,
        };
        let max_updates = max_operations / (prime_count as f64 * (degree + 1) as f64);
        let program = Program::new(n, &self.entries, max_updates).map_err(too_large)?;
        if program.targets.len() as f64 > max_updates {
            return Err(too_large(program.targets.len()));
        }
        let entries: Vec<(&ZPoly, usize)> =
            program.initial.iter().map(|&(key, slot)| (&self.entries[&key], slot)).collect();

        // The primes' images are independent: found in parallel, joined in order.
        let mut primes = primes();
        let mut joined: Option<(Crt, Crt)> = None;
        let (mut spent, mut failed) = (0, 0);
        while spent < prime_count {
            let batch: Vec<Field> = primes.by_ref().take((prime_count - spent) as usize).map(Field::new).collect();
            let images: Vec<_> = batch.par_iter().map(|&f| program.images(f, &entries, degree)).collect();
            for (&f, image) in batch.iter().zip(images) {
                let Some((whole, leading)) = image else {
                    failed += 1;
                    if failed > 4 {
                        return Err(DeterminantError::Singular);
                    }
                    continue;
                };
                spent += 1;
                match joined.as_mut() {
                    None => joined = Some((Crt::new(f, &whole), Crt::new(f, &leading))),
                    Some((w, l)) => {
                        w.join(f, &whole);
                        l.join(f, &leading);
                    }
                }
            }
        }
        let (whole, leading) = joined.expect("at least one prime");
        Ok(Determinants { whole: ZPoly::new(whole.into_values()), leading: ZPoly::new(leading.into_values()) })
    }
}

/// Why [`SymmetricPolyMatrix::determinants`] gave no result.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DeterminantError {
    /// A pivot was zero at every point tried, as it is when a leading principal minor is
    /// identically zero (a positive-definite matrix at `s > 0`, such as a connected network's
    /// reduced nodal matrix, never has one), or the matrix is empty.
    #[error("a leading principal minor is zero")]
    Singular,
    /// The elimination would take more products modulo primes than allowed.
    #[error("the determinants need about {operations:.1e} products modulo primes, more than {max_operations:.1e}")]
    TooLarge {
        /// The estimate (a lower bound once the fill passed the limit).
        operations: f64,
        /// The limit.
        max_operations: f64,
        /// Bits of the bound on the determinants' coefficients.
        bits: u64,
    },
}

/// The elimination of one sparsity pattern: for each pivot row `k`, the slots of its entries
/// right of the diagonal (`arms`) and, for each pair of them `a ≤ b`, the slot of entry
/// `(a, b)` that loses `M[k][a]·M[k][b]/M[k][k]`.
struct Program {
    slots: usize,
    /// The slot of each given entry.
    initial: Vec<((usize, usize), usize)>,
    pivots: Vec<usize>,
    /// Per pivot, the range of its arms in `arms`, and of its updates in `targets`.
    arm_ranges: Vec<(usize, usize)>,
    arms: Vec<usize>,
    targets: Vec<usize>,
}

impl Program {
    /// The program, or the number of updates reached when it passed `max_updates`.
    fn new(n: usize, entries: &HashMap<(usize, usize), ZPoly>, max_updates: f64) -> Result<Program, usize> {
        let mut slot_of: HashMap<(usize, usize), usize> = HashMap::new();
        let slot = |key: (usize, usize), slot_of: &mut HashMap<(usize, usize), usize>| {
            let next = slot_of.len();
            *slot_of.entry(key).or_insert(next)
        };
        // The pattern right of the diagonal, row by row, filled in as elimination goes.
        let mut keys: Vec<(usize, usize)> = entries.keys().copied().collect();
        keys.sort_unstable();
        let mut right: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(i, j) in &keys {
            if i != j {
                right[i].push(j);
            }
        }
        let initial: Vec<((usize, usize), usize)> = keys.iter().map(|&key| (key, slot(key, &mut slot_of))).collect();
        let (mut pivots, mut arm_ranges, mut arms, mut targets) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            let mut row = std::mem::take(&mut right[k]);
            row.sort_unstable();
            row.dedup();
            pivots.push(slot((k, k), &mut slot_of));
            let start = arms.len();
            arms.extend(row.iter().map(|&j| slot((k, j), &mut slot_of)));
            arm_ranges.push((start, arms.len()));
            for (x, &a) in row.iter().enumerate() {
                for &b in &row[x..] {
                    if a != b {
                        right[a].push(b);
                    }
                    targets.push(slot((a, b), &mut slot_of));
                }
            }
            if targets.len() as f64 > max_updates {
                return Err(targets.len());
            }
        }
        Ok(Program { slots: slot_of.len(), initial, pivots, arm_ranges, arms, targets })
    }

    /// Eliminates the matrix given by its entries' values; the products of the pivots
    /// before the last and of all of them, or `None` when a pivot is zero.
    fn run(&self, f: Field, values: &mut [u64]) -> Option<(u64, u64)> {
        let mut product = 1;
        let mut leading = 1;
        let mut t = Vec::new();
        let mut next_target = 0;
        for (k, &pivot) in self.pivots.iter().enumerate() {
            let d = values[pivot];
            if d == 0 {
                return None;
            }
            leading = product;
            product = f.mul(product, d);
            let inv = f.inv(d);
            let (start, end) = self.arm_ranges[k];
            let arms = &self.arms[start..end];
            t.clear();
            t.extend(arms.iter().map(|&a| f.mul(values[a], inv)));
            for (x, &ta) in t.iter().enumerate() {
                for &b in &arms[x..] {
                    let target = self.targets[next_target];
                    next_target += 1;
                    values[target] = f.sub(values[target], f.mul(ta, values[b]));
                }
            }
        }
        Some((product, leading))
    }

    /// The images modulo `f`'s prime of both determinants' coefficients (degree at most
    /// `degree`), from `degree + 1` points where no pivot vanishes; `None` if too many do.
    fn images(&self, f: Field, entries: &[(&ZPoly, usize)], degree: usize) -> Option<(Vec<u64>, Vec<u64>)> {
        let residues: Vec<(Vec<u64>, usize)> =
            entries.iter().map(|(p, slot)| (p.coeffs().iter().map(|c| f.reduce(c)).collect(), *slot)).collect();
        let mut values = vec![0u64; self.slots];
        let (mut xs, mut whole, mut leading) = (Vec::new(), Vec::new(), Vec::new());
        let mut x = 0u64;
        let mut misses = 0;
        while xs.len() <= degree {
            x += 1;
            values.fill(0);
            for (coeffs, slot) in &residues {
                values[*slot] = coeffs.iter().rev().fold(0, |acc, &c| f.add(f.mul(acc, x), c));
            }
            match self.run(f, &mut values) {
                Some((w, l)) => {
                    xs.push(x);
                    whole.push(w);
                    leading.push(l);
                }
                None => {
                    // A minor vanishes at this point modulo p: rare, as a passive network's
                    // minors are positive at s > 0. Too many misses mean a singular matrix.
                    misses += 1;
                    if misses > 16 + degree / 4 {
                        return None;
                    }
                }
            }
        }
        Some((interpolate(f, &xs, &whole), interpolate(f, &xs, &leading)))
    }
}

/// The coefficients (ascending) of the polynomial of degree below `xs.len()` through the
/// points `(xs[i], ys[i])`, by Newton's divided differences.
/// The points are positive integers, ascending, below the prime.
fn interpolate(f: Field, xs: &[u64], ys: &[u64]) -> Vec<u64> {
    let n = xs.len();
    // 1/d for every difference d of two points, by inv(d) = −⌊p/d⌋·inv(p mod d).
    let largest = xs.last().map_or(0, |&x| x as usize);
    let mut inverse = vec![0u64, 1];
    for d in 2..largest.max(2) {
        let p = f.prime();
        let q = p / d as u64;
        inverse.push(f.sub(0, f.mul(q, inverse[(p % d as u64) as usize])));
    }
    let mut c = ys.to_vec();
    for j in 1..n {
        for i in (j..n).rev() {
            let num = f.sub(c[i], c[i - 1]);
            c[i] = f.mul(num, inverse[(xs[i] - xs[i - j]) as usize]);
        }
    }
    // Newton form to monomials: p = c0 + (x − x0)(c1 + (x − x1)(c2 + …)).
    let mut p = vec![0u64; n];
    for i in (0..n).rev() {
        // p ← p·(x − xs[i]) + c[i]
        for k in (1..n).rev() {
            p[k] = f.sub(p[k - 1], f.mul(p[k], xs[i]));
        }
        p[0] = f.sub(c[i], f.mul(p[0], xs[i]));
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    use proptest::prelude::*;

    fn poly(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&x| BigInt::from(x)).collect())
    }

    /// det by cofactor expansion over ZPoly, for small matrices.
    fn det(m: &[Vec<ZPoly>]) -> ZPoly {
        if m.is_empty() {
            return poly(&[1]);
        }
        let mut total = ZPoly::zero();
        for (j, entry) in m[0].iter().enumerate() {
            let minor: Vec<Vec<ZPoly>> = m[1..]
                .iter()
                .map(|row| row.iter().enumerate().filter(|&(c, _)| c != j).map(|(_, p)| p.clone()).collect())
                .collect();
            let term = entry.mul(&det(&minor));
            total = if j % 2 == 0 { total.add(&term) } else { total.sub(&term) };
        }
        total
    }

    #[test]
    fn interpolation_recovers_coefficients() {
        let f = Field::new(2147483647);
        let p = [5u64, 0, 7, 2147483646];
        let xs = [1u64, 2, 4, 9];
        let ys: Vec<u64> = xs.iter().map(|&x| p.iter().rev().fold(0, |acc, &c| f.add(f.mul(acc, x), c))).collect();
        assert_eq!(interpolate(f, &xs, &ys), p);
    }

    #[test]
    fn a_path_of_springs_and_dampers() {
        // Tridiagonal [[2+s, -1], [-1, 1+s]]: det = s² + 3s + 1, leading 2 + s.
        let mut m = SymmetricPolyMatrix::zeros(2);
        m.add(0, 0, &poly(&[2, 1]));
        m.add(0, 1, &poly(&[-1]));
        m.add(1, 1, &poly(&[1, 1]));
        let d = m.determinants(f64::INFINITY).unwrap();
        assert_eq!(d.whole, poly(&[1, 3, 1]));
        assert_eq!(d.leading, poly(&[2, 1]));
    }

    #[test]
    fn a_singular_leading_block_is_refused() {
        let mut m = SymmetricPolyMatrix::zeros(2);
        m.add(0, 1, &poly(&[1]));
        m.add(1, 1, &poly(&[1]));
        assert_eq!(m.determinants(f64::INFINITY), Err(DeterminantError::Singular));
        assert!(matches!(m.determinants(0.5), Err(DeterminantError::TooLarge { .. })));
    }

    #[test]
    fn large_integers_need_many_primes() {
        // Diagonal entries of 400 bits: the determinant has 1 200.
        let big = BigInt::from(3).pow(250u32);
        let mut m = SymmetricPolyMatrix::zeros(3);
        for i in 0..3 {
            m.add(i, i, &ZPoly::new(vec![big.clone(), BigInt::from(i as i64 + 1)]));
        }
        m.add(0, 2, &poly(&[-7, 0, 1]));
        let dense: Vec<Vec<ZPoly>> = (0..3)
            .map(|i| {
                (0..3).map(|j| m.entries.get(&(i.min(j), i.max(j))).cloned().unwrap_or_else(ZPoly::zero)).collect()
            })
            .collect();
        let d = m.determinants(f64::INFINITY).unwrap();
        assert_eq!(d.whole, det(&dense));
        let lead: Vec<Vec<ZPoly>> = dense[..2].iter().map(|r| r[..2].to_vec()).collect();
        assert_eq!(d.leading, det(&lead));
    }

    proptest! {
        /// Reduced Laplacians of random weighted graphs (positive definite at s > 0),
        /// against cofactor expansion.
        #[test]
        fn agrees_with_cofactor_expansion(
            n in 1usize..6,
            edges in prop::collection::vec((0usize..7, 0usize..7, 0i64..1_000_000_000_000, 0i64..1000, 0i64..1000), 1..14),
        ) {
            // Node n is the ground; every node is tied to it so the matrix is definite.
            let mut m = SymmetricPolyMatrix::zeros(n);
            for i in 0..n {
                m.add(i, i, &poly(&[1, 1]));
            }
            for (a, b, k, c, bb) in edges {
                let (a, b) = (a % (n + 1), b % (n + 1));
                if a == b {
                    continue;
                }
                let y = poly(&[k, c, bb]);
                for x in [a, b] {
                    if x < n {
                        m.add(x, x, &y);
                    }
                }
                if a < n && b < n {
                    m.add(a, b, &y.neg());
                }
            }
            let dense: Vec<Vec<ZPoly>> = (0..n)
                .map(|i| (0..n).map(|j| m.entries.get(&(i.min(j), i.max(j))).cloned().unwrap_or_else(ZPoly::zero)).collect())
                .collect();
            let d = m.determinants(f64::INFINITY).unwrap();
            prop_assert_eq!(&d.whole, &det(&dense));
            let lead: Vec<Vec<ZPoly>> = dense[..n - 1].iter().map(|r| r[..n - 1].to_vec()).collect();
            prop_assert_eq!(&d.leading, &det(&lead));
        }
    }
}
