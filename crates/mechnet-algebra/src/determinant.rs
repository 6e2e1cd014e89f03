//! The driving-point function of a graph Laplacian whose edge weights are rational
//! functions of `s`, by elimination modulo word-sized primes.
//!
//! For a Laplacian L with its ground row removed, det L / det L′ (L′ also without the last
//! row) is what flows into the last node per unit of its potential: a network's admittance
//! between its terminals. Scaling each row v by r_v, the lcm of its edges' denominators,
//! makes both determinants integer polynomials, P = Π r_v · det L and P′ = Π r_v · det L′
//! (the product without the last row for P′), so that det L / det L′ = P / (r_last · P′).
//!
//! The elimination pattern (the fill) is worked out once from the sparsity alone. Then, for
//! each prime, the weights are evaluated at points `s = 1, 2, …` and L is eliminated there in
//! machine arithmetic; the products of the pivots, times the row scales, are P's and P′'s
//! values, and interpolation gives their coefficients modulo the prime. The Chinese remainder
//! theorem joins the primes. How many are needed comes from a bound on the coefficients
//! (below), so the result is exact as it stands: no big number is formed until the images are
//! joined, and no fraction at all.

use std::collections::HashMap;

use num_bigint::BigInt;
use num_traits::{One, Signed, Zero};
use rayon::prelude::*;

use crate::modular::{Crt, Field, primes};
use crate::{RationalFn, ZPoly};

/// A Laplacian of `n` rows (a ground row removed) with rational-function edge weights.
#[derive(Clone, Debug, Default)]
pub struct Laplacian {
    n: usize,
    /// Each edge: its rows (`None` for the ground) and its weight.
    edges: Vec<(usize, Option<usize>, RationalFn)>,
}

impl Laplacian {
    /// No edges, `n` rows.
    pub fn new(n: usize) -> Laplacian {
        Laplacian { n, edges: Vec::new() }
    }

    /// An edge of weight `y` between rows `a` and `b`, or `a` and the ground (`None`).
    pub fn add_edge(&mut self, a: usize, b: Option<usize>, y: RationalFn) {
        assert!(a < self.n && b.is_none_or(|b| b < self.n && b != a), "an edge outside the matrix");
        if !y.is_zero() {
            self.edges.push((a, b, y));
        }
    }

    /// det L / det L′, L′ without the last row and column (1 when n = 1), in lowest terms,
    /// eliminating rows in their order (row 0 first, without pivoting), unless that would
    /// take more than `max_operations` products modulo a prime (estimated from the bounds
    /// and the fill before any is done; about 3·10⁸ take a second).
    pub fn driving_point(&self, max_operations: f64) -> Result<RationalFn, DeterminantError> {
        let n = self.n;
        if n == 0 {
            return Err(DeterminantError::Singular);
        }
        // det L / det L′ is homogeneous of degree one in the weights, so a factor common to
        // every numerator is taken out first: round values share one (20 kN/m and 24 kN/m,
        // 4000), and each row's integers are that much shorter.
        let common = self.edges.iter().fold(BigInt::zero(), |g, (_, _, y)| crate::integer::gcd(&g, &y.num().content()));
        if common > BigInt::one() {
            let edges = self.edges.iter().map(|(a, b, y)| {
                let y = RationalFn::new(y.num().div_exact_integer(&common), y.den().clone())
                    .expect("a nonzero denominator");
                (*a, *b, y)
            });
            let reduced = Laplacian { n, edges: edges.collect() }.driving_point(max_operations)?;
            let factor = RationalFn::new(ZPoly::constant(common), ZPoly::constant(BigInt::one())).expect("nonzero");
            return Ok(reduced.mul(&factor));
        }
        // The row scales and the rows of diag(r)·L, as integer polynomials.
        let mut scale = vec![ZPoly::constant(BigInt::one()); n];
        for (a, b, y) in &self.edges {
            for v in std::iter::once(*a).chain(*b) {
                scale[v] = lcm(&scale[v], y.den());
            }
        }
        let mut rows: Vec<HashMap<usize, ZPoly>> = vec![HashMap::new(); n];
        for (a, b, y) in &self.edges {
            for (v, u) in std::iter::once((*a, *b)).chain(b.map(|b| (b, Some(*a)))) {
                let term = scale[v].exact_div(y.den()).expect("the lcm of the denominators").mul(y.num());
                let diagonal = rows[v].entry(v).or_insert_with(ZPoly::zero);
                *diagonal = diagonal.add(&term);
                if let Some(u) = u {
                    let off = rows[v].entry(u).or_insert_with(ZPoly::zero);
                    *off = off.sub(&term);
                }
            }
        }
        // deg P ≤ Σ over rows of the row's largest degree. |every coefficient| ≤ Σ |coefficients|
        // of P ≤ Π over rows of Σ |coefficients| of the row's entries (expand by permutations).
        let degree: usize = rows.iter().map(|r| r.values().filter_map(ZPoly::degree).max().unwrap_or(0)).sum();
        let bound_bits: u64 = rows
            .iter()
            .map(|r| r.values().flat_map(|p| p.coeffs().iter().map(|c| c.abs())).sum::<BigInt>().bits().max(1))
            .sum();
        // Each prime exceeds 2³⁰, and the modulus must exceed twice the bound.
        let prime_count = (bound_bits + 2).div_ceil(30);
        let too_large = |updates: usize| DeterminantError::TooLarge {
            operations: prime_count as f64 * (degree + 1) as f64 * updates as f64,
            max_operations,
            bits: bound_bits,
        };
        let max_updates = max_operations / (prime_count as f64 * (degree + 1) as f64);
        let mut keys: Vec<(usize, usize)> = rows
            .iter()
            .enumerate()
            .flat_map(|(v, r)| r.keys().filter(move |&&u| u >= v).map(move |&u| (v, u)))
            .collect();
        keys.extend((0..n).map(|v| (v, v)));
        keys.sort_unstable();
        keys.dedup();
        let program = Program::new(n, &keys, max_updates).map_err(too_large)?;
        let evaluation = Evaluation::new(&program, &self.edges, &scale);

        // The primes' images are independent: found in parallel, joined in order.
        let mut primes = primes();
        let mut joined: Option<(Crt, Crt)> = None;
        let (mut spent, mut failed) = (0, 0);
        while spent < prime_count {
            let batch: Vec<Field> = primes.by_ref().take((prime_count - spent) as usize).map(Field::new).collect();
            let images: Vec<_> = batch.par_iter().map(|&f| evaluation.images(f, &program, degree)).collect();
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
        let (whole, leading) = (ZPoly::new(whole.into_values()), ZPoly::new(leading.into_values()));
        RationalFn::new(whole, leading.mul(&scale[n - 1])).ok_or(DeterminantError::Singular)
    }
}

/// The least common multiple, up to sign, of two nonzero integer polynomials.
fn lcm(a: &ZPoly, b: &ZPoly) -> ZPoly {
    if b.is_one() || a == b {
        return a.clone();
    }
    let (ca, cb) = (a.content(), b.content());
    let integer = &ca / crate::integer::gcd(&ca, &cb) * &cb;
    let (pa, pb) = (a.primitive(), b.primitive());
    let polynomial = match pa.common_factor(&pb) {
        Some((_, _, qb)) => pa.mul(&qb),
        None => pa.mul(&pb),
    };
    polynomial.scale(&integer)
}

/// The weights of one Laplacian, ready to evaluate: each edge's slots, and every
/// polynomial's coefficients in one array (images modulo a prime are then one array too).
struct Evaluation {
    /// Per edge: the diagonal slot of its first row, and of its second with their
    /// off-diagonal slot.
    slots: Vec<(usize, Option<(usize, usize)>)>,
    /// Per edge, the ranges of its numerator's and denominator's coefficients in `coeffs`;
    /// then, per row, the range of its scale's.
    weights: Vec<(std::ops::Range<usize>, std::ops::Range<usize>)>,
    scales: Vec<std::ops::Range<usize>>,
    coeffs: Vec<BigInt>,
}

impl Evaluation {
    fn new(program: &Program, edges: &[(usize, Option<usize>, RationalFn)], scale: &[ZPoly]) -> Evaluation {
        let mut coeffs = Vec::new();
        let mut push = |p: &ZPoly| {
            let start = coeffs.len();
            coeffs.extend_from_slice(p.coeffs());
            start..coeffs.len()
        };
        let weights = edges.iter().map(|(_, _, y)| (push(y.num()), push(y.den()))).collect();
        let scales = scale.iter().map(&mut push).collect();
        let slots = edges
            .iter()
            .map(|(a, b, _)| {
                let other = b.map(|b| (program.slot_of[&(b, b)], program.slot_of[&((*a).min(b), (*a).max(b))]));
                (program.slot_of[&(*a, *a)], other)
            })
            .collect();
        Evaluation { slots, weights, scales, coeffs }
    }

    /// The images modulo `f`'s prime of P's and P′'s coefficients (degree at most `degree`),
    /// from `degree + 1` points where no denominator and no pivot vanishes; `None` if too many
    /// do.
    fn images(&self, f: Field, program: &Program, degree: usize) -> Option<(Vec<u64>, Vec<u64>)> {
        let residues: Vec<u64> = self.coeffs.iter().map(|c| f.reduce(c)).collect();
        let at = |range: &std::ops::Range<usize>, x: u64| {
            residues[range.clone()].iter().rev().fold(0, |acc, &c| f.add(f.mul(acc, x), c))
        };
        let weights = &self.weights;
        let scales = &self.scales;
        let mut values = vec![0u64; program.slots];
        let (mut dens, mut prefix) = (vec![0u64; weights.len()], vec![0u64; weights.len()]);
        let (mut xs, mut whole, mut leading) = (Vec::new(), Vec::new(), Vec::new());
        let mut x = 0u64;
        let mut misses = 0;
        while xs.len() <= degree {
            x += 1;
            let found = (|| {
                // Every denominator at x, inverted together (one inversion, three products each).
                let mut running = 1;
                for (i, (_, den)) in weights.iter().enumerate() {
                    dens[i] = at(den, x);
                    prefix[i] = running;
                    running = f.mul(running, dens[i]);
                }
                if running == 0 {
                    return None;
                }
                let mut inverse = f.inv(running);
                values.fill(0);
                for i in (0..weights.len()).rev() {
                    let inv_den = f.mul(inverse, prefix[i]);
                    inverse = f.mul(inverse, dens[i]);
                    let y = f.mul(at(&weights[i].0, x), inv_den);
                    let (diagonal, other) = self.slots[i];
                    values[diagonal] = f.add(values[diagonal], y);
                    if let Some((diagonal, off)) = other {
                        values[diagonal] = f.add(values[diagonal], y);
                        values[off] = f.sub(values[off], y);
                    }
                }
                let (det, det_leading) = program.run(f, &mut values)?;
                // Times the row scales: all of them for P, all but the last for P′.
                let mut r = 1;
                for s in &scales[..scales.len() - 1] {
                    r = f.mul(r, at(s, x));
                }
                let last = at(&scales[scales.len() - 1], x);
                Some((f.mul(det, f.mul(r, last)), f.mul(det_leading, r)))
            })();
            match found {
                Some((w, l)) => {
                    xs.push(x);
                    whole.push(w);
                    leading.push(l);
                }
                None => {
                    // A denominator or a minor vanishes at this point modulo p: rare, as a
                    // passive network's are positive at s > 0. Too many misses mean a
                    // singular matrix.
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

/// Why [`Laplacian::driving_point`] gave no result.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum DeterminantError {
    /// A pivot was zero at every point tried, as it is when a leading principal minor is
    /// identically zero (a connected passive network's nodal matrix is positive definite at
    /// `s > 0` and never has one), or the matrix is empty.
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
    /// The slot of every entry on and above the diagonal that is or becomes nonzero.
    slot_of: HashMap<(usize, usize), usize>,
    slots: usize,
    pivots: Vec<usize>,
    /// Per pivot, the range of its arms in `arms`; its updates follow in `targets`.
    arm_ranges: Vec<(usize, usize)>,
    arms: Vec<usize>,
    targets: Vec<usize>,
}

impl Program {
    /// The program for the entries `keys` (`i ≤ j`, sorted, every diagonal among them), or
    /// the number of updates reached when it passed `max_updates`.
    fn new(n: usize, keys: &[(usize, usize)], max_updates: f64) -> Result<Program, usize> {
        let mut slot_of: HashMap<(usize, usize), usize> = HashMap::new();
        let slot = |key: (usize, usize), slot_of: &mut HashMap<(usize, usize), usize>| {
            let next = slot_of.len();
            *slot_of.entry(key).or_insert(next)
        };
        // The pattern right of the diagonal, row by row, filled in as elimination goes.
        let mut right: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(i, j) in keys {
            slot((i, j), &mut slot_of);
            if i != j {
                right[i].push(j);
            }
        }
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
        Ok(Program { slots: slot_of.len(), slot_of, pivots, arm_ranges, arms, targets })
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

    fn ratio(n: &[i64], d: &[i64]) -> RationalFn {
        RationalFn::new(poly(n), poly(d)).unwrap()
    }

    /// The dense Laplacian in rational functions.
    fn dense(l: &Laplacian) -> Vec<Vec<RationalFn>> {
        let mut m = vec![vec![RationalFn::zero(); l.n]; l.n];
        for (a, b, y) in &l.edges {
            m[*a][*a] = m[*a][*a].add(y);
            if let Some(b) = *b {
                m[b][b] = m[b][b].add(y);
                m[*a][b] = m[*a][b].add(&y.mul(&ratio(&[-1], &[1])));
                m[b][*a] = m[*a][b].clone();
            }
        }
        m
    }

    /// det by cofactor expansion over rational functions, for small matrices: independent of
    /// elimination and of primes.
    fn det(m: &[Vec<RationalFn>]) -> RationalFn {
        if m.is_empty() {
            return ratio(&[1], &[1]);
        }
        let mut total = RationalFn::zero();
        for (j, entry) in m[0].iter().enumerate() {
            let minor: Vec<Vec<RationalFn>> = m[1..]
                .iter()
                .map(|row| row.iter().enumerate().filter(|&(c, _)| c != j).map(|(_, p)| p.clone()).collect())
                .collect();
            let term = entry.mul(&det(&minor));
            total = if j % 2 == 0 { total.add(&term) } else { total.add(&term.mul(&ratio(&[-1], &[1]))) };
        }
        total
    }

    fn by_cofactors(l: &Laplacian) -> RationalFn {
        let m = dense(l);
        let n = m.len();
        let lead: Vec<Vec<RationalFn>> = m[..n - 1].iter().map(|r| r[..n - 1].to_vec()).collect();
        det(&m).div(&det(&lead)).unwrap()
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
    fn a_path_by_hand() {
        // L = [[2 + s, −1], [−1, 1 + s]]: det L = s² + 3s + 1, det L′ = 2 + s.
        let mut l = Laplacian::new(2);
        l.add_edge(0, None, ratio(&[1, 1], &[1]));
        l.add_edge(0, Some(1), ratio(&[1], &[1]));
        l.add_edge(1, None, ratio(&[0, 1], &[1]));
        assert_eq!(l.driving_point(f64::INFINITY).unwrap(), ratio(&[1, 3, 1], &[2, 1]));
        // Springs (k/s) everywhere: the rows' scales cancel.
        let mut l = Laplacian::new(2);
        l.add_edge(0, None, ratio(&[2], &[0, 1]));
        l.add_edge(0, Some(1), ratio(&[3], &[0, 1]));
        l.add_edge(1, None, ratio(&[5], &[0, 1]));
        assert_eq!(l.driving_point(f64::INFINITY).unwrap(), ratio(&[31], &[0, 5])); // 5 + 2·3/5
        // With a factor common to every weight, taken out and put back.
        let mut l = Laplacian::new(2);
        l.add_edge(0, None, ratio(&[2000], &[0, 1]));
        l.add_edge(0, Some(1), ratio(&[3000, 6000], &[0, 7]));
        l.add_edge(1, None, ratio(&[5000], &[0, 1]));
        assert_eq!(l.driving_point(f64::INFINITY).unwrap(), by_cofactors(&l));
    }

    #[test]
    fn a_singular_block_and_too_much_work_are_refused() {
        let mut l = Laplacian::new(2);
        l.add_edge(1, None, ratio(&[1], &[1]));
        assert_eq!(l.driving_point(f64::INFINITY), Err(DeterminantError::Singular));
        l.add_edge(0, Some(1), ratio(&[1], &[1]));
        assert!(matches!(l.driving_point(0.5), Err(DeterminantError::TooLarge { .. })));
    }

    #[test]
    fn large_integers_need_many_primes() {
        let big = BigInt::from(3).pow(250u32);
        let mut l = Laplacian::new(3);
        for i in 0..3 {
            let y = RationalFn::new(ZPoly::new(vec![big.clone(), BigInt::from(i + 1)]), poly(&[1, 7])).unwrap();
            l.add_edge(i as usize, None, y);
        }
        l.add_edge(0, Some(2), ratio(&[7, 0, 1], &[3, 1]));
        l.add_edge(1, Some(2), RationalFn::new(ZPoly::constant(big.clone()), poly(&[0, 1])).unwrap());
        assert_eq!(l.driving_point(f64::INFINITY).unwrap(), by_cofactors(&l));
    }

    proptest! {
        /// Random graphs with positive-real weights (so definite at s > 0), against cofactor
        /// expansion in rational functions.
        #[test]
        fn agrees_with_cofactor_expansion(
            n in 1usize..5,
            edges in prop::collection::vec((0usize..6, 0usize..6, prop::collection::vec(1i64..1_000_000, 4), 0..3usize), 1..10),
            factor in 1i64..1000,
        ) {
            // Row n stands for the ground; every row is tied to it so the matrix is definite.
            // Every numerator is a multiple of `factor`.
            let mut l = Laplacian::new(n);
            for i in 0..n {
                l.add_edge(i, None, ratio(&[factor, factor], &[1]));
            }
            for (a, b, c, shape) in edges {
                let (a, b) = (a % (n + 1), b % (n + 1));
                if a == b {
                    continue;
                }
                let f = factor;
                let y = match shape {
                    0 => ratio(&[f * c[0], f * c[1], f * c[2]], &[0, 1]), // k/s + c + b·s
                    1 => ratio(&[f * c[0], f * c[1]], &[c[2], c[3]]),
                    _ => ratio(&[f * c[0]], &[0, 1]),
                };
                let (a, b) = if a == n { (b, None) } else if b == n { (a, None) } else { (a, Some(b)) };
                l.add_edge(a, b, y);
            }
            prop_assert_eq!(l.driving_point(f64::INFINITY).unwrap(), by_cofactors(&l));
        }
    }
}
