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

/// A search over series-parallel networks for a vehicle's strut (`search NAME { … }`): every
/// network within the element limits, its element values optimised for the objective.
#[derive(Clone, PartialEq, Debug)]
pub struct Search {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// The vehicle whose struts are replaced by each candidate.
    pub vehicle: VehicleId,
    /// Most elements of each kind (spring, damper, inerter), and in all.
    pub limits: ElementLimits,
    /// The range of each kind's values, SI: spring, damper, inerter.
    pub ranges: [(f64, f64); 3],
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
