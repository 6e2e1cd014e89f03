//! Bounded, constrained minimisation of a model evaluated as a black box: one call returns
//! the objective and every constrained measure at a point.
//!
//! * [`rsm`]: the paper's method — an L27(3^13) orthogonal-array design of experiments over
//!   the bounds, a quadratic response surface per measure fitted by least squares, SQP on the
//!   surfaces, and the true model evaluated at the surfaces' optimum.
//! * [`direct`]: the true model, by COBYLA (linear approximations in a trust region; bounds
//!   and inequality constraints) from several starts — the given one, then a seeded Latin
//!   hypercube — so that the result is reproducible.
//! * [`gradient`]: the same starts by SLSQP, for a model that gives its gradient too
//!   ([`EvaluateGradient`]): a few dozen evaluations a start where COBYLA takes hundreds.
//!
//! All work in coded variables ξ ∈ [−1, 1]ⁿ, ξ = (2x − (lo + hi)) / (hi − lo), so that every
//! variable has the same scale whatever its unit.

mod direct;
mod doe;
mod gradient;
mod sqp;
mod surface;

pub use direct::{DirectOptions, DirectOutcome, Start, direct, latin_hypercube};
pub use doe::{L27_ASSIGNMENT, l27, l27_design};
pub use gradient::{Differentiated, EvaluateGradient, GradientOptions, gradient};
pub use sqp::{Constrained, SqpOutcome, sqp};
pub use surface::{Surface, Term};

use serde::Serialize;

/// How far inside each limit, relative to its size, the optimisers aim: they meet their own
/// constraints to about this, so a point they accept lies inside the limit itself, where a
/// `check` of the same limit passes. Feasibility is decided exactly ([`Problem::feasible`]).
pub const FEASIBILITY_TOLERANCE: f64 = 1e-6;

/// One side of a measure's limit: the constraint sign·(value − bound)/scale ≥ 0.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LimitSide {
    /// Which constrained measure (0: the first after the objective).
    pub(crate) measure: usize,
    /// 1 for a lower limit, −1 for an upper one.
    pub(crate) sign: f64,
    /// The limit.
    pub(crate) bound: f64,
    /// What its violation is measured against ([`Problem`]'s limit scale).
    pub(crate) scale: f64,
}

impl LimitSide {
    /// The margin, from the constrained measures (the values after the objective).
    pub(crate) fn margin(&self, measures: &[f64]) -> f64 {
        self.sign * (measures[self.measure] - self.bound) / self.scale
    }
}

/// The design space and the limits on the constrained measures.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Lower bound of each variable.
    pub lower: Vec<f64>,
    /// Upper bound of each variable.
    pub upper: Vec<f64>,
    /// `(lower, upper)` limits of each constrained measure; either may be open.
    pub limits: Vec<(Option<f64>, Option<f64>)>,
}

/// The model: at a point, the objective followed by each constrained measure, or why it
/// cannot be evaluated there (the caller's error `E`).
pub type Evaluate<'a, E> = dyn FnMut(&[f64]) -> Result<Vec<f64>, E> + 'a;

/// Why an optimisation failed; `E` is the model's own error.
#[derive(Clone, Debug, thiserror::Error)]
pub enum OptimizeError<E: std::error::Error> {
    /// No variables, or bounds in a different number.
    #[error("an optimisation needs at least one variable, each with two bounds")]
    NoVariables,
    /// A variable's bounds are not a finite interval.
    #[error("the bounds {lower} .. {upper} are not a finite interval")]
    Bounds {
        /// Lower bound.
        lower: f64,
        /// Upper bound.
        upper: f64,
    },
    /// More variables than the L27 array has columns.
    #[error("the L27 design takes 1 to 13 variables, not {0}")]
    DesignSize(usize),
    /// The design cannot estimate the surface's terms.
    #[error("the design cannot estimate a quadratic with {terms} terms in {variables} variables")]
    Underdetermined {
        /// Terms of the quadratic.
        terms: usize,
        /// Variables.
        variables: usize,
    },
    /// The model failed at a point the method must evaluate.
    #[error("at {at} {x:?}: {source}")]
    Model {
        /// Which point: `the start`, `the design point`, `the surfaces' optimum`.
        at: &'static str,
        /// The point.
        x: Vec<f64>,
        /// Why.
        source: E,
    },
    /// No point near a start could be evaluated.
    #[error("the model could not be evaluated near the start {x:?}{}", .source.as_ref().map(|e| format!(": {e}")).unwrap_or_default())]
    NothingNear {
        /// The start.
        x: Vec<f64>,
        /// The first failure there.
        source: Option<E>,
    },
}

/// A point of the design space and the model's values there (objective first).
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Point {
    /// The variables.
    pub x: Vec<f64>,
    /// The objective, then each constrained measure.
    pub values: Vec<f64>,
}

impl Problem {
    /// Number of variables.
    pub fn dimension(&self) -> usize {
        self.lower.len()
    }

    /// Checks that the bounds are finite and ordered.
    pub fn check<E: std::error::Error>(&self) -> Result<(), OptimizeError<E>> {
        if self.lower.is_empty() || self.lower.len() != self.upper.len() {
            return Err(OptimizeError::NoVariables);
        }
        for (&lower, &upper) in self.lower.iter().zip(&self.upper) {
            if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                return Err(OptimizeError::Bounds { lower, upper });
            }
        }
        Ok(())
    }

    /// Coded variables of `x`.
    pub fn to_coded(&self, x: &[f64]) -> Vec<f64> {
        x.iter().zip(self.lower.iter().zip(&self.upper)).map(|(x, (l, u))| (2.0 * x - (l + u)) / (u - l)).collect()
    }

    /// The point with coded variables `xi`, clamped into the bounds.
    pub fn from_coded(&self, xi: &[f64]) -> Vec<f64> {
        xi.iter()
            .zip(self.lower.iter().zip(&self.upper))
            .map(|(xi, (l, u))| (0.5 * (l + u) + 0.5 * (u - l) * xi).clamp(*l, *u))
            .collect()
    }

    /// The scale a limit's violation is measured against.
    fn limit_scale(&self, j: usize) -> f64 {
        let (lo, hi) = self.limits[j];
        let s = lo.map_or(0.0, f64::abs).max(hi.map_or(0.0, f64::abs)).max(match (lo, hi) {
            (Some(l), Some(h)) => h - l,
            _ => 0.0,
        });
        if s > 0.0 { s } else { 1.0 }
    }

    /// Each side of each limit, in order (a measure's lower limit before its upper): the
    /// constraints the optimisers keep, cₖ = sign·(measure − bound)/scale ≥ 0.
    pub(crate) fn sides(&self) -> Vec<LimitSide> {
        let mut out = Vec::new();
        for (measure, &(lo, hi)) in self.limits.iter().enumerate() {
            let scale = self.limit_scale(measure);
            out.extend(lo.map(|bound| LimitSide { measure, sign: 1.0, bound, scale }));
            out.extend(hi.map(|bound| LimitSide { measure, sign: -1.0, bound, scale }));
        }
        out
    }

    /// The constraints as margins cⱼ ≥ 0 (each limit's distance inside, relative to its scale),
    /// from the constrained measures `measures` (the values after the objective).
    pub fn margins(&self, measures: &[f64]) -> Vec<f64> {
        self.sides().iter().map(|side| side.margin(measures)).collect()
    }

    /// The margins an optimiser keeps ≥ 0: [`Problem::margins`] less
    /// [`FEASIBILITY_TOLERANCE`], so that meeting them to its own tolerance lands inside.
    pub fn target_margins(&self, measures: &[f64]) -> Vec<f64> {
        self.margins(measures).into_iter().map(|c| c - FEASIBILITY_TOLERANCE).collect()
    }

    /// Largest relative violation of the limits by these values (objective first); 0 when
    /// every limit holds.
    pub fn violation(&self, values: &[f64]) -> f64 {
        self.margins(&values[1..]).iter().fold(0.0f64, |v, &c| if c.is_nan() { f64::INFINITY } else { v.max(-c) })
    }

    /// Whether the values satisfy every limit, exactly as a `check` of it decides.
    pub fn feasible(&self, values: &[f64]) -> bool {
        self.violation(values) <= 0.0
    }

    /// Whether `a` is better than `b`: feasible before infeasible, then the lower objective
    /// (or, both infeasible, the smaller violation).
    pub fn better(&self, a: &[f64], b: &[f64]) -> bool {
        match (self.feasible(a), self.feasible(b)) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => a[0] < b[0],
            (false, false) => self.violation(a) < self.violation(b),
        }
    }
}

/// What [`rsm`] found.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct RsmOutcome {
    /// The L27 columns (1-based) the variables were assigned to, in order.
    pub columns: Vec<usize>,
    /// The 27 runs of the design and the model's values at each.
    pub design: Vec<Point>,
    /// The fitted surfaces: the objective's, then each constrained measure's.
    pub surfaces: Vec<Surface>,
    /// The surfaces' optimum and the surfaces' values there.
    pub predicted: Point,
    /// The true model at the surfaces' optimum.
    pub actual: Point,
    /// SQP iterations of the run that gave the optimum.
    pub sqp_iterations: usize,
    /// Whether that SQP run converged.
    pub sqp_converged: bool,
    /// Model evaluations (the design and the check at the optimum).
    pub evaluations: usize,
}

/// The paper's method: an L27 design over the bounds, a quadratic surface per measure (with
/// all two-factor interactions when the design can estimate them, i.e. up to four variables;
/// pure quadratic otherwise), SQP on the surfaces from the centre and from the best run, and
/// the true model at the surfaces' optimum.
pub fn rsm<E: std::error::Error>(
    problem: &Problem,
    evaluate: &mut Evaluate<E>,
) -> Result<RsmOutcome, OptimizeError<E>> {
    problem.check()?;
    let n = problem.dimension();
    let (columns, coded) = l27_design(n).ok_or(OptimizeError::DesignSize(n))?;
    let mut design = Vec::with_capacity(coded.len());
    for xi in &coded {
        let x = problem.from_coded(xi);
        let values =
            evaluate(&x).map_err(|source| OptimizeError::Model { at: "the design point", x: x.clone(), source })?;
        design.push(Point { x, values });
    }
    let interactions = n <= 4;
    let measures = problem.limits.len() + 1;
    let mut surfaces = Vec::with_capacity(measures);
    for m in 0..measures {
        let y: Vec<f64> = design.iter().map(|p| p.values[m]).collect();
        let fitted = Surface::fit(&coded, &y, interactions);
        surfaces.push(
            fitted
                .ok_or(OptimizeError::Underdetermined { terms: Surface::terms(n, interactions).len(), variables: n })?,
        );
    }
    let constraints: Vec<Constrained> = surfaces[1..]
        .iter()
        .zip(&problem.limits)
        .map(|(s, &(lower, upper))| Constrained { surface: s.clone(), lower, upper })
        .collect();
    // From the centre, and from the run the surfaces rate best.
    let predicted_at = |xi: &[f64]| -> Vec<f64> { surfaces.iter().map(|s| s.value(xi)).collect() };
    let best_run = (0..coded.len())
        .reduce(|a, b| if problem.better(&predicted_at(&coded[b]), &predicted_at(&coded[a])) { b } else { a })
        .expect("27 runs");
    let mut best: Option<SqpOutcome> = None;
    for x0 in [vec![0.0; n], coded[best_run].clone()] {
        let run = sqp(&surfaces[0], &constraints, &x0);
        let better = match &best {
            None => true,
            Some(b) => problem.better(&predicted_at(&run.x), &predicted_at(&b.x)),
        };
        if better {
            best = Some(run);
        }
    }
    let run = best.expect("two runs");
    let x = problem.from_coded(&run.x);
    let predicted = Point { x: x.clone(), values: predicted_at(&run.x) };
    let values =
        evaluate(&x).map_err(|source| OptimizeError::Model { at: "the surfaces' optimum", x: x.clone(), source })?;
    Ok(RsmOutcome {
        columns,
        evaluations: design.len() + 1,
        design,
        surfaces,
        predicted,
        actual: Point { x, values },
        sqp_iterations: run.iterations,
        sqp_converged: run.converged,
    })
}
