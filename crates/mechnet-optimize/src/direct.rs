//! The true model by COBYLA from several starts.

use std::cell::RefCell;

use cobyla::{RhoBeg, StopTols};
use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde::Serialize;

use crate::{Evaluate, OptimizeError, Point, Problem};

/// How [`direct`] searches.
#[derive(Clone, Debug)]
pub struct DirectOptions {
    /// Number of starts: the given point, then points of a Latin hypercube.
    pub starts: usize,
    /// Seed of the Latin hypercube.
    pub seed: u64,
    /// Most model evaluations per start.
    pub evaluations_per_start: usize,
    /// Stop when the steps fall below this, in coded units (the box is 2 wide).
    pub tolerance: f64,
}

impl Default for DirectOptions {
    fn default() -> Self {
        DirectOptions { starts: 8, seed: 1, evaluations_per_start: 400, tolerance: 1e-5 }
    }
}

/// One start of [`direct`].
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Start {
    /// Where it started.
    pub from: Vec<f64>,
    /// The best point it evaluated.
    pub reached: Point,
    /// Whether that point satisfies every limit.
    pub feasible: bool,
    /// Model evaluations it used.
    pub evaluations: usize,
}

/// What [`direct`] found.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct DirectOutcome {
    /// The best point of every start (feasible first, then lowest objective).
    pub best: Point,
    /// Whether it satisfies every limit.
    pub feasible: bool,
    /// Each start.
    pub starts: Vec<Start>,
    /// Model evaluations in all.
    pub evaluations: usize,
}

/// What the callbacks share: the model, the last point evaluated and the best so far.
struct State<'e, 'a, E> {
    evaluate: &'e mut Evaluate<'a, E>,
    last: Option<(Vec<f64>, Vec<f64>)>,
    best: Option<Point>,
    count: usize,
    error: Option<E>,
}

/// Minimises the true objective within the bounds subject to the limits: COBYLA, from
/// `start` and then from `options.starts − 1` points of a Latin hypercube drawn from
/// `options.seed`, each in coded variables; returns the best point evaluated by any start.
pub fn direct<E: std::error::Error + Clone>(
    problem: &Problem,
    start: &[f64],
    evaluate: &mut Evaluate<E>,
    options: &DirectOptions,
) -> Result<DirectOutcome, OptimizeError<E>> {
    problem.check()?;
    let n = problem.dimension();
    let starts_coded = start_points(problem, start, options.starts, options.seed);
    // Scale the objective by its size at the start, so that COBYLA's merit weighs it and the
    // margins (relative to each limit) alike.
    let state = RefCell::new(State { evaluate, last: None, best: None, count: 0, error: None });
    let first = {
        let mut s = state.borrow_mut();
        let x = problem.from_coded(&starts_coded[0]);
        (s.evaluate)(&x).map_err(|source| OptimizeError::Model { at: "the start", x: x.clone(), source })?
    };
    let f_scale = if first[0].abs() > 0.0 { first[0].abs() } else { 1.0 };

    // The model at coded `xi`, memoised for the constraint callbacks at the same point.
    let values_at = |xi: &[f64]| -> Option<Vec<f64>> {
        let mut s = state.borrow_mut();
        if let Some((at, v)) = &s.last
            && at.as_slice() == xi
        {
            return Some(v.clone());
        }
        let x = problem.from_coded(xi);
        s.count += 1;
        match (s.evaluate)(&x) {
            Ok(v) => {
                let better = s.best.as_ref().is_none_or(|b| problem.better(&v, &b.values));
                if better {
                    s.best = Some(Point { x, values: v.clone() });
                }
                s.last = Some((xi.to_vec(), v.clone()));
                Some(v)
            }
            Err(e) => {
                s.error.get_or_insert(e);
                None
            }
        }
    };
    // An unevaluable point is made very bad and infeasible, so that COBYLA moves away.
    let objective = |xi: &[f64], _: &mut ()| values_at(xi).map_or(1e6, |v| v[0] / f_scale);
    let margins = problem.margins(&first[1..]).len();
    let margin = |k: usize| {
        let values_at = &values_at;
        move |xi: &[f64], _: &mut ()| values_at(xi).map_or(-1e6, |v| problem.target_margins(&v[1..])[k])
    };
    let constraints: Vec<_> = (0..margins).map(margin).collect();
    let bounds = vec![(-1.0, 1.0); n];
    let mut starts = Vec::with_capacity(starts_coded.len());
    for from in &starts_coded {
        {
            let mut s = state.borrow_mut();
            s.best = None;
            s.count = 0;
        }
        let stop = StopTols { xtol_abs: vec![options.tolerance; n], ..StopTols::default() };
        // COBYLA reports a failure status with its best point too; the best point evaluated
        // is kept either way.
        let _ = cobyla::minimize(
            objective,
            from,
            &bounds,
            &constraints,
            (),
            options.evaluations_per_start,
            RhoBeg::All(0.25),
            Some(stop),
        );
        let s = state.borrow();
        let Some(reached) = s.best.clone() else {
            return Err(OptimizeError::NothingNear { x: problem.from_coded(from), source: s.error.clone() });
        };
        starts.push(Start {
            from: problem.from_coded(from),
            feasible: problem.feasible(&reached.values),
            reached,
            evaluations: s.count,
        });
    }
    Ok(outcome(problem, starts))
}

/// The coded points a multi-start search starts from: `start` (clamped into the box), then
/// `count − 1` points of the Latin hypercube drawn from `seed`.
pub(crate) fn start_points(problem: &Problem, start: &[f64], count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut points = vec![problem.to_coded(start).iter().map(|v| v.clamp(-1.0, 1.0)).collect::<Vec<f64>>()];
    points.extend(latin_hypercube(problem.dimension(), count.saturating_sub(1), seed));
    points
}

/// What a multi-start search found: the best point of the starts (at least one), feasible
/// first, and the evaluations in all (the first start's first point counted once more, as
/// the objective's scale was taken there).
pub(crate) fn outcome(problem: &Problem, starts: Vec<Start>) -> DirectOutcome {
    let evaluations = 1 + starts.iter().map(|s| s.evaluations).sum::<usize>();
    let best = starts
        .iter()
        .map(|s| &s.reached)
        .reduce(|a, b| if problem.better(&b.values, &a.values) { b } else { a })
        .expect("at least one start")
        .clone();
    DirectOutcome { feasible: problem.feasible(&best.values), best, starts, evaluations }
}

/// `count` points of a Latin hypercube in [−1, 1]ⁿ: each variable's range cut into `count`
/// strata, each stratum used once, the pairing and the place within each stratum drawn from a
/// PCG generator (`Pcg64Mcg`) seeded with `seed`.
pub fn latin_hypercube(n: usize, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    // The top 53 bits of a random word, uniform in [0, 1).
    let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    let mut points = vec![vec![0.0; n]; count];
    for j in 0..n {
        let mut strata: Vec<usize> = (0..count).collect();
        for i in (1..count).rev() {
            strata.swap(i, (uniform() * (i + 1) as f64) as usize % (i + 1));
        }
        for (p, s) in points.iter_mut().zip(strata) {
            p[j] = -1.0 + 2.0 * (s as f64 + uniform()) / count as f64;
        }
    }
    points
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercubes_fill_each_stratum_once_and_repeat_from_the_seed() {
        let p = latin_hypercube(3, 10, 7);
        for j in 0..3 {
            let mut strata: Vec<usize> = p.iter().map(|x| ((x[j] + 1.0) / 2.0 * 10.0) as usize).collect();
            strata.sort();
            assert_eq!(strata, (0..10).collect::<Vec<_>>());
        }
        assert_eq!(p, latin_hypercube(3, 10, 7));
        assert_ne!(p, latin_hypercube(3, 10, 8));
    }

    #[test]
    fn finds_a_constrained_minimum_of_a_multimodal_function() {
        // Two basins; the deeper one is at x ≈ (2.5, 0.5) but x₀ + x₁ ≤ 2.5 cuts it to the edge.
        let problem = Problem { lower: vec![0.0, 0.0], upper: vec![4.0, 2.0], limits: vec![(None, Some(2.5))] };
        let mut model = |x: &[f64]| -> Result<Vec<f64>, std::fmt::Error> {
            let f = -(-((x[0] - 2.5).powi(2) + (x[1] - 0.5).powi(2))).exp() * 2.0
                - (-((x[0] - 0.5).powi(2) + (x[1] - 1.5).powi(2))).exp();
            Ok(vec![f, x[0] + x[1]])
        };
        let r = direct(&problem, &[0.5, 1.5], &mut model, &DirectOptions::default()).unwrap();
        assert!(r.feasible);
        // On the line x₀ + x₁ = 2.5 (a fine scan along it gives x₀ = 2.241271, f = −1.775054).
        assert!((r.best.x[0] - 2.241271).abs() < 1e-4, "{:?}", r.best.x);
        // Just inside the limit (the direct method aims FEASIBILITY_TOLERANCE inside it), so
        // the point is feasible exactly.
        assert!((r.best.values[0] + 1.775054).abs() < 1e-5 && r.best.values[1] <= 2.5, "{:?}", r.best.values);
        // Reproducible.
        let again = direct(&problem, &[0.5, 1.5], &mut model, &DirectOptions::default()).unwrap();
        assert_eq!(r.best.x, again.best.x);
        assert_eq!(r.evaluations, again.evaluations);
    }
}
