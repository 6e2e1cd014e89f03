//! Fewer elements by search: every series-parallel network of a few elements and every
//! bridge of one element an arm, its values fitted to Q(s) in f64 and then proven exactly.
//! The fit only proposes; a network is kept when its exact admittance equals Q.

use mechnet_algebra::{BigRational, RationalFn};
use num_traits::ToPrimitive;
use rayon::prelude::*;

use crate::net::{Kind, Net};

/// Starting points per network.
const STARTS: usize = 8;

/// The largest series-parallel network the search tries.
pub const MAX_SEARCH_ELEMENTS: usize = 4;

/// The elements of the bridges the search tries: one an arm, the smallest bridges there are,
/// which are the bridges of Ladenheim's catalogue.
pub const BRIDGE_ELEMENTS: usize = 5;

const KINDS: [Kind; 3] = [Kind::Spring, Kind::Damper, Kind::Inerter];

/// Every series-parallel network of `n` elements once (children of a series or parallel
/// connection in a canonical order), without two like elements directly in series or in
/// parallel (one element of that kind does the same), each value 1.
fn shapes(n: usize, memo: &mut Vec<Vec<Net>>) -> Vec<Net> {
    while memo.len() <= n {
        let m = memo.len();
        let mut out: Vec<Net> = Vec::new();
        if m == 1 {
            out = KINDS.map(|k| Net::Element(k, one())).to_vec();
        }
        for i in 1..m {
            let j = m - i;
            if i > j {
                break;
            }
            for a in &memo[i].clone() {
                for b in &memo[j].clone() {
                    for join in [Net::series as fn(Net, Net) -> Net, Net::parallel] {
                        let net = canonical(join(a.clone(), b.clone()));
                        if !reducible(&net) && !out.contains(&net) {
                            out.push(net);
                        }
                    }
                }
            }
        }
        memo.push(out);
    }
    memo[n].clone()
}

/// Every bridge of one element an arm once: of the four arrangements the bridge's symmetries
/// (left with right, top with bottom) give, the first in the order of kinds.
fn bridges() -> Vec<Net> {
    let mut out = Vec::new();
    for code in 0..3usize.pow(5) {
        let arm = |i: u32| code / 3usize.pow(i) % 3;
        let arms: [usize; 5] = [0, 1, 2, 3, 4].map(arm);
        // [top_left, top_right, left_bottom, right_bottom, across]
        let [tl, tr, lb, rb, x] = arms;
        let images = [[tr, tl, rb, lb, x], [lb, rb, tl, tr, x], [rb, lb, tr, tl, x]];
        if images.iter().any(|image| *image < arms) {
            continue;
        }
        out.push(Net::bridge(arms.map(|k| Net::Element(KINDS[k], one()))));
    }
    out
}

fn one() -> BigRational {
    BigRational::from_integer(1.into())
}

/// Parts of every connection sorted by their text, so that one network has one form.
fn canonical(net: Net) -> Net {
    let sort = |parts: Vec<Net>| {
        let mut parts: Vec<Net> = parts.into_iter().map(canonical).collect();
        parts.sort_by_key(|p| p.expression().unwrap_or_default());
        parts
    };
    match net {
        Net::Series(p) => Net::Series(sort(p)),
        Net::Parallel(p) => Net::Parallel(sort(p)),
        e => e,
    }
}

/// Whether two like elements are directly in series or in parallel somewhere.
fn reducible(net: &Net) -> bool {
    match net {
        Net::Element(..) => false,
        Net::Bridge(b) => b.arms().into_iter().any(reducible),
        Net::Series(parts) | Net::Parallel(parts) => {
            let kinds: Vec<Kind> =
                parts.iter().filter_map(|p| if let Net::Element(k, _) = p { Some(*k) } else { None }).collect();
            (1..kinds.len()).any(|i| kinds[..i].contains(&kinds[i])) || parts.iter().any(reducible)
        }
    }
}

/// The largest number of values a fit has.
const MAX_VALUES: usize = if BRIDGE_ELEMENTS > MAX_SEARCH_ELEMENTS { BRIDGE_ELEMENTS } else { MAX_SEARCH_ELEMENTS };

/// A value and its derivatives with respect to the logarithms of a fit's values: forward-mode
/// differentiation, so that one evaluation gives the fit's Jacobian exactly.
type Dual = mechnet_algebra::Dual<MAX_VALUES>;

impl crate::net::Arithmetic for Dual {
    fn plus(&self, other: &Dual) -> Dual {
        *self + *other
    }
    fn times(&self, other: &Dual) -> Dual {
        *self * *other
    }
    fn over(&self, other: &Dual) -> Option<Dual> {
        (other.value != 0.0).then(|| *self / *other)
    }
    fn recip(&self) -> Option<Dual> {
        (self.value != 0.0).then(|| Dual::recip(*self))
    }
}

/// ln Q(s) of `net` at real `s > 0` with values e^y (depth first), and its gradient in y.
fn log_admittance(net: &Net, y: &[f64], s: f64) -> Option<(f64, [f64; MAX_VALUES])> {
    let mut at = 0;
    let q = net.evaluate(&mut |kind, _| {
        let value = y[at].exp() * s.powi(kind.s_power());
        at += 1;
        Dual::variable(value, at - 1, value)
    })?;
    (q.value > 0.0 && q.value.is_finite()).then(|| (q.value.ln(), q.derivatives.map(|d| d / q.value)))
}

/// The smallest network found of at most `below − 1` elements (and at least `from`) whose
/// admittance is `q` exactly; bridges only when `bridges`.
pub(crate) fn smaller(q: &RationalFn, from: usize, below: usize, bridges: bool) -> Option<Net> {
    let target = Target::of(q);
    let mut memo = vec![Vec::new()];
    let wanted = Signature::of(q);
    let largest = if bridges { BRIDGE_ELEMENTS } else { MAX_SEARCH_ELEMENTS };
    for n in from.max(1)..below.min(largest + 1) {
        let mut candidates = if n <= MAX_SEARCH_ELEMENTS { shapes(n, &mut memo) } else { Vec::new() };
        if bridges && n == BRIDGE_ELEMENTS {
            candidates.extend(self::bridges());
        }
        // In parallel, the first in order that fits: the same answer on any number of threads.
        let found = candidates.par_iter().find_map_first(|shape| {
            // A network's behaviour at 0 and ∞ is the same for every choice of positive
            // values, and its degree the largest for almost every choice: those of distinct
            // primes stand for all. Special values lower the degree of a balanced bridge; a
            // series-parallel network whose degree drops is one of fewer elements, tried
            // before it.
            let primes = [2, 3, 5, 7, 11, 13, 17, 19].map(|p| BigRational::from_integer(p.into()));
            let generic = Signature::of(&shape.with_values(&mut primes.into_iter()).admittance());
            if !(generic == wanted || !shape.is_series_parallel() && generic.covers(&wanted)) {
                return None;
            }
            fit(shape, q, &target)
        });
        if found.is_some() {
            return found;
        }
    }
    None
}

/// What a network's values cannot change: the orders of Q at 0 and ∞; and its degree.
#[derive(PartialEq)]
struct Signature {
    /// The order of the pole (> 0) or zero (< 0) at ∞: deg N − deg D.
    at_infinity: i64,
    /// The order of the zero (> 0) or pole (< 0) at 0.
    at_zero: i64,
    /// The McMillan degree.
    degree: usize,
}

impl Signature {
    fn of(q: &RationalFn) -> Signature {
        let degree = |p: &mechnet_algebra::ZPoly| p.degree().unwrap_or(0) as i64;
        Signature {
            at_infinity: degree(q.num()) - degree(q.den()),
            at_zero: q.num().s_valuation() as i64 - q.den().s_valuation() as i64,
            degree: crate::rational::mcmillan_degree(q),
        }
    }

    /// Whether a network of this generic signature may, at special values, have `wanted`'s.
    fn covers(&self, wanted: &Signature) -> bool {
        self.at_infinity == wanted.at_infinity && self.at_zero == wanted.at_zero && self.degree >= wanted.degree
    }
}

/// What a fit matches: ln Q(s) at real samples s > 0, from a decade below the smallest root
/// of N and D to a decade above the largest (Q is real and positive there), so that every
/// pole and zero shapes the fit. Fits start where each element's value gives admittance
/// `level` at `centre`, times a spread of factors.
struct Target {
    samples: Vec<f64>,
    targets: Vec<f64>,
    centre: f64,
    level: f64,
}

impl Target {
    fn of(q: &RationalFn) -> Target {
        let at = |s: f64| q.eval(num_complex::Complex64::new(s, 0.0)).re;
        let (low, high) = crate::rational::root_sizes(q);
        let centre = (low * high).sqrt();
        let decades = ((high / low).log10() / 2.0 + 2.0).max(2.0);
        let samples: Vec<f64> = (0..16).map(|i| centre * 10f64.powf(decades * (i as f64 / 7.5 - 1.0))).collect();
        let targets = samples.iter().map(|&s| at(s).ln()).collect();
        Target { samples, targets, centre, level: at(centre) }
    }
}

/// Values for `shape` whose admittance is `q` exactly, if a fit in f64 proposes them.
fn fit(shape: &Net, q: &RationalFn, target: &Target) -> Option<Net> {
    let (samples, targets, from) = (&target.samples, &target.targets, target);
    let kinds = shape.elements().into_iter().map(|(k, _)| k).collect::<Vec<_>>();
    let n = kinds.len();
    // The residuals ln Q(s) − target at the samples, and their Jacobian (rows: samples).
    let residual = |y: &[f64]| -> Option<(Vec<f64>, Vec<[f64; MAX_VALUES]>)> {
        samples.iter().zip(targets).map(|(&s, t)| log_admittance(shape, y, s).map(|(v, g)| (v - t, g))).collect()
    };
    let norm = |r: &[f64]| r.iter().map(|v| v * v).sum::<f64>();
    // Deterministic pseudo-random spreads of up to ±1.5 decades around each element's natural
    // value (xorshift): the values' polynomial system may have several solutions, of which
    // only the rational one is wanted, so the starts must not all fall to the same one.
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut spread = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 3.0 - 1.5
    };
    for _ in 0..STARTS {
        let mut y: Vec<f64> = kinds
            .iter()
            .map(|k| (from.level * from.centre.powi(-k.s_power())).ln() + spread() * std::f64::consts::LN_10)
            .collect();
        let Some((mut r, mut jac)) = residual(&y) else { continue };
        let mut lambda = 1e-3;
        let mut before = norm(&r);
        for iteration in 1..=1000 {
            // Levenberg–Marquardt: (JᵀJ + λ·diag JᵀJ) step = −Jᵀr.
            let a = nalgebra::DMatrix::from_fn(n, n, |i, j| {
                let p: f64 = jac.iter().map(|row| row[i] * row[j]).sum();
                if i == j { p * (1.0 + lambda) + 1e-12 } else { p }
            });
            let g = nalgebra::DVector::from_fn(n, |i, _| -jac.iter().zip(&r).map(|(row, v)| row[i] * v).sum::<f64>());
            let Some(step) = a.lu().solve(&g) else { break };
            let trial: Vec<f64> = y.iter().zip(step.iter()).map(|(v, d)| v + d.clamp(-5.0, 5.0)).collect();
            match residual(&trial) {
                Some((rt, jt)) if norm(&rt) < norm(&r) => {
                    (y, r, jac) = (trial, rt, jt);
                    lambda = (lambda / 5.0).max(1e-12);
                }
                _ => lambda *= 4.0,
            }
            if norm(&r) < 1e-24 || lambda > 1e8 {
                break;
            }
            // A fit that stops improving has found a minimum that is not a solution.
            if iteration % 25 == 0 {
                if norm(&r) > 0.9 * before {
                    break;
                }
                before = norm(&r);
            }
        }
        if norm(&r) > 1e-16 {
            continue;
        }
        // Propose each value as its simplest rational near the fit, and prove it. Where the
        // values make the network's degree drop (a balanced bridge), the fit pins them only
        // to about the square root of its precision: looser tolerances try simpler fractions.
        for tolerance in [1e-9, 1e-6, 1e-4] {
            let values: Option<Vec<BigRational>> = y.iter().map(|v| nearby_rational(v.exp(), tolerance)).collect();
            let Some(values) = values else { continue };
            let net = shape.with_values(&mut values.into_iter());
            if net.admittance() == *q {
                return Some(net);
            }
        }
    }
    None
}

/// The first continued-fraction convergent of `x` within `tolerance` of it, relatively.
fn nearby_rational(x: f64, tolerance: f64) -> Option<BigRational> {
    crate::rational::convergents(x).into_iter().find(|c| {
        let v = c.to_f64().unwrap_or(f64::NAN);
        (v - x).abs() <= tolerance * x.abs()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shapes_are_the_series_parallel_networks_without_like_pairs() {
        let mut memo = vec![Vec::new()];
        // 3 single elements; 3 unlike pairs, each in series or parallel.
        assert_eq!(shapes(1, &mut memo).len(), 3);
        assert_eq!(shapes(2, &mut memo).len(), 6);
        assert!(shapes(3, &mut memo).iter().all(|n| n.counts().elements() == 3 && !reducible(n)));
    }

    #[test]
    fn two_parallel_pairs_in_series_are_found_with_their_values() {
        // (inerter 2 | damper 9) -- (spring 3 | damper 3): Foster's preamble needs five.
        let r = |v: i64| BigRational::from_integer(v.into());
        let source = Net::series(
            Net::parallel(Net::Element(Kind::Inerter, r(2)), Net::Element(Kind::Damper, r(9))),
            Net::parallel(Net::Element(Kind::Spring, r(3)), Net::Element(Kind::Damper, r(3))),
        );
        let found = smaller(&source.admittance(), 3, 5, false).expect("found");
        assert_eq!(found.counts().elements(), 4);
        assert_eq!(found.admittance(), source.admittance());
        // Values four decades apart: the samples span every pole and zero.
        let wide = Net::series(
            Net::parallel(Net::Element(Kind::Inerter, r(10)), Net::Element(Kind::Damper, r(9))),
            Net::parallel(Net::Element(Kind::Spring, r(8)), Net::Element(Kind::Damper, r(40000))),
        );
        assert_eq!(smaller(&wide.admittance(), 3, 5, false).map(|n| n.counts().elements()), Some(4));
    }

    #[test]
    fn the_bridges_are_every_arrangement_of_kinds_but_the_symmetric_images() {
        // 3⁵ = 243 arrangements; those a symmetry fixes are counted once: by Burnside's lemma,
        // (243 + 27 + 27 + 27) / 4 = 81.
        let all = bridges();
        assert_eq!(all.len(), 81);
        assert!(all.iter().all(|b| !b.is_series_parallel() && b.counts().elements() == 5));
    }

    #[test]
    fn a_bridge_of_five_elements_is_found_with_its_values() {
        // Ladenheim's bridges have two reactive elements and three dampers.
        let r = |v: i64| BigRational::from_integer(v.into());
        let e = |k, v| Net::Element(k, r(v));
        let source = Net::bridge([
            e(Kind::Spring, 3),
            e(Kind::Damper, 2),
            e(Kind::Damper, 5),
            e(Kind::Inerter, 7),
            e(Kind::Damper, 11),
        ]);
        let found = smaller(&source.admittance(), 3, 6, true).expect("found");
        assert_eq!(found.admittance(), source.admittance());
        assert!(found.counts().elements() <= 5);
        assert_eq!(smaller(&source.admittance(), 3, 6, false), None);
    }
}
