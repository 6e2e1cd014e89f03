//! The true model with its gradient, by SLSQP (Kraft's sequential least-squares quadratic
//! programming, the algorithm of SciPy's `minimize(method="SLSQP")`; the `slsqp` crate's
//! translation of NLopt's) from several starts, as [`crate::direct`] runs COBYLA: the given
//! start, then a seeded Latin hypercube, in coded variables; the best point any start
//! evaluated is kept.

use std::cell::RefCell;

use slsqp::StopTols;

use crate::direct::{DirectOutcome, Start, outcome, start_points};
use crate::{FEASIBILITY_TOLERANCE, OptimizeError, Point, Problem};

/// The model with its derivatives: at a point, the objective and every constrained measure
/// (as [`crate::Evaluate`] gives them) and the gradient of each in the problem's variables,
/// or why it cannot be evaluated there.
pub type EvaluateGradient<'a, E> = dyn FnMut(&[f64]) -> Result<Differentiated, E> + 'a;

/// Values with their gradients.
#[derive(Clone, Debug, PartialEq)]
pub struct Differentiated {
    /// The objective, then each constrained measure.
    pub values: Vec<f64>,
    /// `gradients[m][i]`: ∂`values[m]`/∂xᵢ.
    pub gradients: Vec<Vec<f64>>,
}

/// How [`gradient`] searches.
#[derive(Clone, Debug)]
pub struct GradientOptions {
    /// Number of starts: the given point, then points of a Latin hypercube.
    pub starts: usize,
    /// Seed of the Latin hypercube.
    pub seed: u64,
    /// Most model evaluations per start.
    pub evaluations_per_start: usize,
    /// Stop when an iteration changes the objective by less than this, relatively.
    pub tolerance: f64,
}

impl Default for GradientOptions {
    fn default() -> Self {
        GradientOptions { starts: 4, seed: 1, evaluations_per_start: 100, tolerance: 1e-10 }
    }
}

/// How far past its boundary, in margin units, a constraint counts as met for SLSQP's stopping
/// rules (rounding's size, far inside [`crate::FEASIBILITY_TOLERANCE`]).
const ACTIVE: f64 = 1e-12;

/// What the SLSQP callbacks share: the model, the last point evaluated, the best so far.
struct State<'e, 'a, E> {
    evaluate: &'e mut EvaluateGradient<'a, E>,
    /// The last point asked for and the model there (`None`: no value there).
    last: Option<(Vec<f64>, Option<Differentiated>)>,
    best: Option<Point>,
    count: usize,
    error: Option<E>,
}

/// Minimises the objective within the bounds subject to the limits with SLSQP, from `start`
/// and then from `options.starts − 1` points of the Latin hypercube [`crate::direct`] draws
/// from `options.seed`; returns the best point any start evaluated (feasible first).
pub fn gradient<E: std::error::Error + Clone>(
    problem: &Problem,
    start: &[f64],
    evaluate: &mut EvaluateGradient<E>,
    options: &GradientOptions,
) -> Result<DirectOutcome, OptimizeError<E>> {
    problem.check()?;
    let n = problem.dimension();
    let starts_coded = start_points(problem, start, options.starts, options.seed);
    // x = centre + half-width·ξ: each gradient in ξ is the gradient in x times the half-width.
    let half: Vec<f64> = problem.lower.iter().zip(&problem.upper).map(|(l, u)| 0.5 * (u - l)).collect();
    let state = RefCell::new(State { evaluate, last: None, best: None, count: 0, error: None });
    // The objective scaled by its size at the first start where the model has a value, as
    // the margins are by their limits.
    let mut first = Err(None);
    let mut probes = 0;
    for from in &starts_coded {
        let x = problem.from_coded(from);
        probes += 1;
        let mut s = state.borrow_mut();
        match (s.evaluate)(&x) {
            Ok(d) => {
                // SLSQP asks for its start first: it is this point.
                s.last = Some((from.clone(), Some(d.clone())));
                first = Ok(d);
                break;
            }
            Err(e) => first = first.map_err(|f: Option<(Vec<f64>, E)>| f.or(Some((x, e)))),
        }
    }
    let first = match first {
        Ok(d) => d,
        Err(Some((x, source))) => return Err(OptimizeError::Model { at: "every start", x, source }),
        Err(None) => return Err(OptimizeError::NoVariables),
    };
    let f_scale = if first.values[0].abs() > 0.0 { first.values[0].abs() } else { 1.0 };
    // The model at coded `xi`: the last point's again when asked for it (SLSQP asks for the
    // objective and then each constraint at one point), else evaluated; each start keeps the
    // best point it met.
    let at = |xi: &[f64]| -> Option<Differentiated> {
        let mut s = state.borrow_mut();
        let (d, fresh) = match &s.last {
            Some((last, d)) if last.as_slice() == xi => (d.clone(), false),
            _ => {
                s.count += 1;
                let d = match (s.evaluate)(&problem.from_coded(xi)) {
                    Ok(d) if d.values.iter().chain(d.gradients.iter().flatten()).all(|v| v.is_finite()) => Some(d),
                    Ok(_) => None,
                    Err(e) => {
                        s.error.get_or_insert(e);
                        None
                    }
                };
                s.last = Some((xi.to_vec(), d.clone()));
                (d, true)
            }
        };
        // A point met again was weighed when it was evaluated, unless it opens a start.
        if let Some(d) = &d
            && (fresh || s.best.is_none())
            && s.best.as_ref().is_none_or(|b| problem.better(&d.values, &b.values))
        {
            s.best = Some(Point { x: problem.from_coded(xi), values: d.values.clone() });
        }
        d
    };
    let write = |gradient: Option<&mut [f64]>, d: Option<&[f64]>, scale: f64| {
        if let Some(g) = gradient {
            for (i, gi) in g.iter_mut().enumerate() {
                *gi = d.map_or(0.0, |d| d[i] * half[i] * scale);
            }
        }
    };
    // An unevaluable point is made very bad, so that SLSQP's line search steps back.
    let objective = |xi: &[f64], g: Option<&mut [f64]>, _: &mut ()| match at(xi) {
        Some(d) => {
            write(g, Some(&d.gradients[0]), 1.0 / f_scale);
            d.values[0] / f_scale
        }
        None => {
            write(g, None, 0.0);
            f64::MAX.sqrt()
        }
    };
    // Each margin cⱼ ≥ 0 of [`Problem::target_margins`], as SLSQP's −cⱼ ≤ 0.
    let sides = problem.sides();
    let margin = |k: usize| {
        let (at, write, side) = (&at, &write, sides[k]);
        move |xi: &[f64], g: Option<&mut [f64]>, _: &mut ()| {
            match at(xi) {
                Some(d) => {
                    write(g, Some(&d.gradients[1 + side.measure]), -side.sign / side.scale);
                    // SLSQP tests its stopping rules only at points it finds feasible with no
                    // tolerance, and an active constraint met to rounding is above 0 half the
                    // time: within [`ACTIVE`] of the boundary it is on it. The margin is
                    // [`crate::FEASIBILITY_TOLERANCE`] inside the limit, so the limit holds.
                    let violation = FEASIBILITY_TOLERANCE - side.margin(&d.values[1..]);
                    if violation > 0.0 && violation <= ACTIVE { 0.0 } else { violation }
                }
                None => {
                    write(g, None, 0.0);
                    f64::MAX.sqrt()
                }
            }
        }
    };
    let constraints: Vec<_> = (0..sides.len()).map(margin).collect();
    let bounds = vec![(-1.0, 1.0); n];
    let mut starts = Vec::with_capacity(starts_coded.len());
    let mut skipped = 0;
    for from in &starts_coded {
        {
            let mut s = state.borrow_mut();
            s.best = None;
            s.count = 0;
        }
        let stop = StopTols { ftol_rel: options.tolerance, xtol_rel: 1e-7, ..StopTols::default() };
        // A failure status (a line search that could not decrease, say) comes with its best
        // point too; the best point evaluated is kept either way.
        let _ = slsqp::minimize(objective, from, &bounds, &constraints, (), options.evaluations_per_start, Some(stop));
        let s = state.borrow();
        // A start where the model has no value is left out; the other starts may reach one.
        let Some(reached) = s.best.clone() else {
            skipped += s.count;
            continue;
        };
        starts.push(Start {
            from: problem.from_coded(from),
            feasible: problem.feasible(&reached.values),
            reached,
            evaluations: s.count,
        });
    }
    if starts.is_empty() {
        let s = state.borrow();
        return Err(OptimizeError::NothingNear { x: problem.from_coded(&starts_coded[0]), source: s.error.clone() });
    }
    let mut found = outcome(problem, starts);
    // `outcome` counts one evaluation before the starts; here there were `probes`.
    found.evaluations += probes - 1 + skipped;
    Ok(found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_constrained_minimum_with_few_evaluations() {
        // Rosenbrock's valley cut by a disc: min (1 − x)² + 100(y − x²)² with x² + y² ≤ 1.5
        // lies on the circle: x = 0.9072340, f = 0.00861565 (SciPy's bounded scalar minimiser along
        // it), aimed at from 10⁻⁶ inside (f = 0.00861571).
        let problem = Problem { lower: vec![-2.0, -2.0], upper: vec![2.0, 2.0], limits: vec![(None, Some(1.5))] };
        let mut model = |x: &[f64]| -> Result<Differentiated, std::fmt::Error> {
            let (a, b) = (x[0], x[1]);
            Ok(Differentiated {
                values: vec![(1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2), a * a + b * b],
                gradients: vec![
                    vec![-2.0 * (1.0 - a) - 400.0 * a * (b - a * a), 200.0 * (b - a * a)],
                    vec![2.0 * a, 2.0 * b],
                ],
            })
        };
        let options = GradientOptions { starts: 2, ..GradientOptions::default() };
        let r = gradient(&problem, &[-1.0, 1.0], &mut model, &options).unwrap();
        assert!(r.feasible, "{r:?}");
        assert!((r.best.x[0] - 0.907234).abs() < 1e-5 && (r.best.values[0] - 0.00861571).abs() < 1e-7, "{:?}", r.best);
        assert!(r.evaluations < 150, "{} evaluations", r.evaluations);
        let again = gradient(&problem, &[-1.0, 1.0], &mut model, &options).unwrap();
        assert_eq!((r.best.x, r.evaluations), (again.best.x, again.evaluations));
    }
}
