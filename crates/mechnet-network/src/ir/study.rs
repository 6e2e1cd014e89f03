//! Studies, sweeps and searches: what is varied, within which bounds, and what is measured.

use mechnet_algebra::BigRational;
use mechnet_syntax::Span;

use super::{Measure, MeasureSettings};
use crate::handle::VehicleId;
use crate::units::Dimension;

/// A parameter sweep (`sweep NAME { … }`): measures of a vehicle at every point of a grid of
/// parameter values, or at a seeded Latin-hypercube sample of their ranges.
#[derive(Clone, PartialEq, Debug)]
pub struct Sweep {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// The vehicle measured.
    pub vehicle: VehicleId,
    /// The varied parameters, in order.
    pub axes: Vec<SweepAxis>,
    /// `Some(n)`: n points of a Latin hypercube over the axes' ranges instead of the grid.
    pub samples: Option<usize>,
    /// The hypercube's seed.
    pub seed: u64,
    /// What is measured at each point.
    pub measures: Vec<Measure>,
    /// The measures' settings.
    pub settings: MeasureSettings,
}

/// One varied parameter of a sweep.
#[derive(Clone, PartialEq, Debug)]
pub struct SweepAxis {
    /// Index into the parameters.
    pub parameter: usize,
    /// The range, SI.
    pub lower: f64,
    /// The range, SI.
    pub upper: f64,
    /// Its grid values, SI, in order.
    pub values: Vec<f64>,
}

/// A search for a vehicle's strut (`search NAME { … }`): over series-parallel networks within
/// element limits, their values optimised for the objective, or over every positive-real
/// admittance of a bounded degree.
#[derive(Clone, PartialEq, Debug)]
pub struct Search {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// The vehicle whose struts are replaced by each candidate.
    pub vehicle: VehicleId,
    /// What its candidates are.
    pub space: SearchSpace,
    /// `(value, tolerance)`, SI: the static stiffness every candidate must have.
    pub static_stiffness: Option<(f64, f64)>,
    /// What to minimise.
    pub objective: Measure,
    /// What to keep within limits.
    pub constraints: Vec<SearchConstraint>,
    /// How many of the best to report.
    pub keep: usize,
    /// The settings of its measures.
    pub settings: MeasureSettings,
    /// Seed of the multi-start optimisation.
    pub seed: u64,
    /// Starts per candidate.
    pub starts: usize,
}

impl Search {
    /// Whether `other` asks what this search asks of its candidates, whatever they are: the
    /// same vehicle and static stiffness (its tolerance aside: every candidate is scaled to
    /// the value itself), the same objective, the same constraints in any order, and the
    /// same value of each setting its measures read (measures compared by what they
    /// measure, not where they are written).
    pub fn asks_the_same_as(&self, other: &Search) -> bool {
        let same_constraint = |a: &SearchConstraint, b: &SearchConstraint| {
            let (p, q) = (&a.constraint, &b.constraint);
            p.measure.kind == q.measure.kind
                && (p.lower, p.upper, p.dimension) == (q.lower, q.upper, q.dimension)
                && match (&a.relative_to, &b.relative_to) {
                    (None, None) => true,
                    (Some((v, m)), Some((w, n))) => v == w && m.kind == n.kind,
                    _ => false,
                }
        };
        // The same constraints as multisets: each of one matched to a distinct one of the other.
        let mut unmatched: Vec<&SearchConstraint> = other.constraints.iter().collect();
        let constraints_match = self.constraints.len() == other.constraints.len()
            && self.constraints.iter().all(|c| match unmatched.iter().position(|d| same_constraint(c, d)) {
                Some(k) => {
                    unmatched.swap_remove(k);
                    true
                }
                None => false,
            });
        let read = std::iter::once(&self.objective)
            .chain(self.constraints.iter().map(|c| &c.constraint.measure))
            .flat_map(|m| m.kind.description().settings.iter());
        let (mut mine, mut theirs) = (self.settings, other.settings);
        let settings_match = read.into_iter().all(|key| mine.slot(key).map(|v| *v) == theirs.slot(key).map(|v| *v));
        self.vehicle == other.vehicle
            && self.objective.kind == other.objective.kind
            && constraints_match
            && self.static_stiffness.map(|(k, _)| k) == other.static_stiffness.map(|(k, _)| k)
            && settings_match
    }
}

/// What a search's candidates are.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum SearchSpace {
    /// `elements = …` and `values = …`: every series-parallel network within the limits.
    Layouts {
        /// Most elements of each kind (spring, damper, inerter), and in all.
        limits: ElementLimits,
        /// The range of each kind's values, SI: spring, damper, inerter.
        ranges: [(f64, f64); 3],
    },
    /// `admittance = positive_real(degree <= N)`: every positive-real admittance of McMillan
    /// degree 1 to N, the best of each degree.
    PositiveReal {
        /// N.
        max_degree: usize,
    },
}

/// Most elements a search's networks have, of each kind and in all.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub struct ElementLimits {
    /// Springs.
    pub spring: usize,
    /// Dampers.
    pub damper: usize,
    /// Inerters.
    pub inerter: usize,
    /// In all.
    pub total: usize,
}

/// A limit on a measure in a search: absolute, or relative to the same measure of another
/// vehicle (`J3 <= 1.0 * J3(new)`).
#[derive(Clone, PartialEq, Debug)]
pub struct SearchConstraint {
    /// The measure, and its limits (factors when `relative_to` is given).
    pub constraint: Constraint,
    /// The vehicle whose measure the limits multiply, and that measure resolved on its model.
    pub relative_to: Option<(VehicleId, Measure)>,
}

/// An optimisation study: vary some parameters of a vehicle within bounds to minimise one
/// measure, keeping others within limits.
#[derive(Clone, PartialEq, Debug)]
pub struct Study {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// The vehicle whose parameters are varied.
    pub vehicle: VehicleId,
    /// The design variables.
    pub vary: Vec<Variable>,
    /// What to minimise.
    pub objective: Measure,
    /// What to keep within limits.
    pub constraints: Vec<Constraint>,
    /// How to search.
    pub method: Method,
    /// The settings of its measures.
    pub settings: MeasureSettings,
    /// Seed of the direct method's random starts.
    pub seed: u64,
    /// Number of starts of the direct method (the declared values first).
    pub starts: usize,
}

/// A design variable: a parameter and the interval it may take.
#[derive(Clone, PartialEq, Debug)]
pub struct Variable {
    /// Index into the module's parameters.
    pub parameter: usize,
    /// Lower end, SI.
    pub lower: BigRational,
    /// Upper end, SI.
    pub upper: BigRational,
    /// Where it is named.
    pub span: Span,
}

/// A measure bounded by limits, SI; either end may be open.
#[derive(Clone, PartialEq, Debug)]
pub struct Constraint {
    /// The measure.
    pub measure: Measure,
    /// Lower limit.
    pub lower: Option<f64>,
    /// Upper limit.
    pub upper: Option<f64>,
    /// The dimension the limits were written in, if they had units.
    pub dimension: Option<Dimension>,
}

/// How a study searches.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Method {
    /// The paper's: an L27 design of experiments, quadratic response surfaces, SQP on them,
    /// and the true model checked at the surfaces' optimum.
    Rsm,
    /// The true model, by multi-start COBYLA within the bounds.
    Direct,
}

impl Method {
    /// The word used in the language.
    pub fn keyword(self) -> &'static str {
        match self {
            Method::Rsm => "rsm",
            Method::Direct => "direct",
        }
    }
}
