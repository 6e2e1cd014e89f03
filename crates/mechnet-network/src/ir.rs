//! The network IR: parameters and two-terminal multigraphs of elements.

use mechnet_algebra::BigRational;
use mechnet_syntax::Span;
use num_traits::{Signed, Zero};
use petgraph::graph::{NodeIndex, UnGraph};

use crate::handle::{InputId, NetworkId, OutputId, RoadId, VehicleId};
use crate::units::Dimension;

/// A declared parameter, its value in SI units.
#[derive(Clone, PartialEq, Debug)]
pub struct Parameter {
    /// Its name.
    pub name: String,
    /// The value in SI units: the declared one, or a `--set` override.
    pub value: BigRational,
    /// The dimension of the declared unit; `None` when declared without one (SI assumed).
    pub dimension: Option<Dimension>,
    /// `(lower, upper)` in SI units, if declared; `lower ≤ value ≤ upper` holds.
    pub bounds: Option<(BigRational, BigRational)>,
    /// Whether the value came from an override rather than the file.
    pub overridden: bool,
    /// The declaration.
    pub span: Span,
}

/// The kinds of element.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum ElementKind {
    /// Admittance k/s.
    Spring,
    /// Admittance c.
    Damper,
    /// Admittance b·s.
    Inerter,
    /// A rational admittance given directly.
    Admittance,
    /// Another network, named: its reduced Q(s) stands in for it (it is not copied).
    Network,
}

impl ElementKind {
    /// The keyword.
    pub fn keyword(self) -> &'static str {
        use mechnet_syntax::ast::ElementKind as Ast;
        match self {
            ElementKind::Spring => Ast::Spring.keyword(),
            ElementKind::Damper => Ast::Damper.keyword(),
            ElementKind::Inerter => Ast::Inerter.keyword(),
            ElementKind::Admittance => "admittance",
            ElementKind::Network => "network",
        }
    }
}

impl From<mechnet_syntax::ast::ElementKind> for ElementKind {
    fn from(k: mechnet_syntax::ast::ElementKind) -> Self {
        match k {
            mechnet_syntax::ast::ElementKind::Spring => ElementKind::Spring,
            mechnet_syntax::ast::ElementKind::Damper => ElementKind::Damper,
            mechnet_syntax::ast::ElementKind::Inerter => ElementKind::Inerter,
        }
    }
}

/// One term `coefficient · Π parameters · s^power` of an `admittance(…)` polynomial.
#[derive(Clone, PartialEq, Debug)]
pub struct PolyTerm {
    /// The signed numeric factor.
    pub coefficient: BigRational,
    /// Parameter indices, repeated for powers.
    pub params: Vec<usize>,
    /// The power of s.
    pub s_power: u32,
}

/// An element's value.
#[derive(Clone, PartialEq, Debug)]
pub enum ElementValue {
    /// The parameter at this index of the parameter list.
    Param(usize),
    /// A literal, in SI units.
    Literal(BigRational),
    /// The numerator and denominator terms of `admittance(N / D)`.
    Rational(Vec<PolyTerm>, Vec<PolyTerm>),
    /// A named network, with how many elements it holds once expanded.
    Network {
        /// Its name.
        name: String,
        /// Its elements, the networks it names expanded (saturating).
        elements: usize,
    },
}

/// A spring, damper or inerter between two nodes.
#[derive(Clone, PartialEq, Debug)]
pub struct Element {
    /// Which element.
    pub kind: ElementKind,
    /// Its stiffness, damping or inertance.
    pub value: ElementValue,
    /// Where the element is written.
    pub span: Span,
}

impl Element {
    /// The value in SI units, for a spring, damper or inerter.
    pub fn si_value<'a>(&'a self, parameters: &'a [Parameter]) -> Option<&'a BigRational> {
        match &self.value {
            ElementValue::Param(i) => Some(&parameters[*i].value),
            ElementValue::Literal(v) => Some(v),
            ElementValue::Rational(..) | ElementValue::Network { .. } => None,
        }
    }

    /// The power of `s` in the element's admittance: −1 for a spring (k/s), 0 for a damper
    /// (c), +1 for an inerter (b·s); 0 for a given admittance or a named network.
    pub fn s_power(&self) -> i32 {
        match self.kind {
            ElementKind::Spring => -1,
            ElementKind::Damper | ElementKind::Admittance | ElementKind::Network => 0,
            ElementKind::Inerter => 1,
        }
    }

    /// The parameters the element's value uses (none for a named network: its own reduction
    /// knows them).
    pub fn parameters(&self) -> Vec<usize> {
        match &self.value {
            ElementValue::Param(i) => vec![*i],
            ElementValue::Literal(_) => Vec::new(),
            ElementValue::Rational(n, d) => n.iter().chain(d).flat_map(|t| t.params.iter().copied()).collect(),
            ElementValue::Network { .. } => Vec::new(),
        }
    }

    /// How many elements this one stands for: a named network's, expanded; 1 otherwise.
    pub fn expanded_count(&self) -> usize {
        match &self.value {
            ElementValue::Network { elements, .. } => *elements,
            _ => 1,
        }
    }
}

/// Which vehicle model; each is described in [`crate::models`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum VehicleModel {
    /// Body and one wheel.
    QuarterCar,
    /// Roll-plane model: body heave and roll, two wheels.
    HalfCar,
    /// Pitch-plane model: body heave and pitch, a front and a rear axle.
    PitchCar,
    /// The whole car: heave, pitch, roll and four wheels.
    FullCar,
}

/// A vehicle: its model, its quantities in SI by field name, and the network at each of the
/// model's strut positions ([`crate::models::Model`] says which fields and positions).
#[derive(Clone, PartialEq, Debug)]
pub struct Vehicle {
    /// Its name.
    pub name: String,
    /// Which model.
    pub model: VehicleModel,
    /// The declaration.
    pub span: Span,
    /// Every quantity field of the model, in SI: the value given, or its default.
    pub quantities: std::collections::BTreeMap<&'static str, BigRational>,
    /// The network at each strut position, in the order of the model's description.
    pub struts: Vec<String>,
    /// Networks given for rate fields that take one (an anti-roll bar with an inerter): field
    /// name to network; its dynamic stiffness s·Q(s) is the rate.
    pub devices: std::collections::BTreeMap<&'static str, String>,
    /// The quantity fields whose value follows a parameter, and how (a field not here was
    /// written as a value or took its default), so the vehicle can be re-evaluated at new
    /// parameter values ([`Vehicle::rebind`]).
    pub sources: std::collections::BTreeMap<&'static str, FieldSource>,
}

/// How a vehicle quantity field's value follows the parameters.
#[derive(Clone, PartialEq, Debug)]
pub enum FieldSource {
    /// Parameter `i`'s value.
    Parameter(usize),
    /// The value of another field, its fallback (the field was not given).
    Field(&'static str),
    /// A rate at the wheels given as a roll stiffness K_φ: 2·K_φ / t², with t the value of
    /// field `track`; K_φ is parameter `parameter`'s value, or `stiffness` when it is `None`.
    RollStiffness {
        /// The parameter K_φ was given as, if any.
        parameter: Option<usize>,
        /// K_φ as written, SI (used when `parameter` is `None`).
        stiffness: BigRational,
        /// The track field it is converted through.
        track: &'static str,
    },
}

/// A vehicle field whose value at new parameter values is not allowed.
#[derive(Clone, PartialEq, Debug, thiserror::Error)]
#[error("`{field}` of vehicle `{vehicle}` would be {value}, but must be {}", if *zero_allowed { "zero or positive" } else { "positive" })]
pub struct FieldValueError {
    /// The vehicle.
    pub vehicle: String,
    /// The field.
    pub field: &'static str,
    /// The value it would take, SI.
    pub value: f64,
    /// Whether zero is allowed (a field whose default is 0, such as tyre damping).
    pub zero_allowed: bool,
}

impl Vehicle {
    /// The value of the model's quantity field `field`, SI.
    ///
    /// # Panics
    /// When the model has no such field (lowering fills every one, so that is a bug).
    pub fn quantity(&self, field: &str) -> &BigRational {
        self.quantities.get(field).unwrap_or_else(|| panic!("a {} has no field `{field}`", self.model.keyword()))
    }

    /// Each strut position of the model ([`crate::models::Model::struts`], in order) and the
    /// network there.
    pub fn strut_positions(&self) -> Vec<(Option<&'static str>, &str)> {
        self.model.description().struts.iter().zip(&self.struts).map(|(p, n)| (p.side, n.as_str())).collect()
    }

    /// The vehicle at the parameter values `parameters` (the module's parameters, same
    /// order, new values): every field that follows a parameter takes its new value.
    pub fn rebind(&self, parameters: &[Parameter]) -> Result<Vehicle, FieldValueError> {
        let mut v = self.clone();
        let description = self.model.description();
        // Parameters first, then the fields that copy them, then the roll stiffnesses
        // converted through a track that may itself be one of those.
        for pass in 0..3 {
            for (&field, source) in &self.sources {
                let value = match (pass, source) {
                    (0, FieldSource::Parameter(i)) => parameters[*i].value.clone(),
                    (1, FieldSource::Field(from)) => v.quantity(from).clone(),
                    (2, FieldSource::RollStiffness { parameter, stiffness, track }) => {
                        let k_roll = parameter.map_or(stiffness, |i| &parameters[i].value);
                        let t = v.quantity(track);
                        if t.is_zero() {
                            continue; // no track, no rate: as lowering leaves it
                        }
                        k_roll * BigRational::from_integer(2.into()) / (t * t)
                    }
                    _ => continue,
                };
                let zero_allowed = description.field(field).is_some_and(|f| f.default == Some("0"));
                if value.is_negative() || (!zero_allowed && value.is_zero()) {
                    return Err(FieldValueError {
                        vehicle: self.name.clone(),
                        field,
                        value: num_traits::ToPrimitive::to_f64(&value).unwrap_or(f64::NAN),
                        zero_allowed,
                    });
                }
                v.quantities.insert(field, value);
            }
        }
        Ok(v)
    }

    /// The parameters its quantity fields follow, by index.
    pub fn parameters(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self
            .sources
            .values()
            .filter_map(|s| match s {
                FieldSource::Parameter(i) => Some(*i),
                FieldSource::RollStiffness { parameter, .. } => *parameter,
                FieldSource::Field(_) => None,
            })
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Every network the vehicle uses, distinct: its struts' in position order, then its
    /// devices'.
    pub fn networks(&self) -> Vec<&str> {
        let mut out = self.strut_networks();
        for n in self.devices.values() {
            if !out.contains(&n.as_str()) {
                out.push(n);
            }
        }
        out
    }

    /// The distinct networks of its struts, in position order.
    pub fn strut_networks(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for n in &self.struts {
            if !out.contains(&n.as_str()) {
                out.push(n);
            }
        }
        out
    }
}

/// A node of a network: a named netlist node or one made by lowering a series chain.
#[derive(Clone, PartialEq, Eq, Debug, Default)]
pub struct Node {
    /// The netlist name, for nodes written by the user.
    pub name: Option<String>,
}

/// How a network was written.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Form {
    /// `network NAME = EXPR`.
    Expression,
    /// `network NAME { … }`.
    Netlist,
}

impl Form {
    /// `expression` or `netlist`, as reports name it.
    pub fn keyword(self) -> &'static str {
        match self {
            Form::Expression => "expression",
            Form::Netlist => "netlist",
        }
    }
}

/// A two-terminal network of elements.
///
/// Invariants after [`crate::lower`]: `top ≠ bottom`; the graph is connected; no element
/// joins a node to itself; every node other than the terminals touches at least two
/// neighbours (no dangling elements); there is at least one element. Networks named inside
/// another are expanded in place, so the graph holds only springs, dampers and inerters.
#[derive(Clone, Debug)]
pub struct Network {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// How it was written.
    pub form: Form,
    /// Nodes and elements; parallel elements are parallel edges.
    pub graph: UnGraph<Node, Element>,
    /// The first terminal (the strut's top).
    pub top: NodeIndex,
    /// The second terminal.
    pub bottom: NodeIndex,
}

impl Network {
    /// How many elements the network has, the networks it names expanded (saturating at
    /// `usize::MAX`; lowering refuses more than [`mechnet_syntax::limits::MAX_ELEMENTS`]).
    pub fn element_count(&self) -> usize {
        self.graph.edge_weights().fold(0usize, |n, e| n.saturating_add(e.expanded_count()))
    }

    /// The parameters its own elements use (not through the networks it names), sorted and
    /// once each.
    pub fn parameters(&self) -> Vec<usize> {
        let mut used: Vec<usize> = self.graph.edge_weights().flat_map(Element::parameters).collect();
        used.sort_unstable();
        used.dedup();
        used
    }

    /// The networks it names directly, once each.
    pub fn subnetworks(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self
            .graph
            .edge_weights()
            .filter_map(|e| match &e.value {
                ElementValue::Network { name, .. } => Some(name.as_str()),
                _ => None,
            })
            .collect();
        names.sort_unstable();
        names.dedup();
        names
    }
}

/// The shape of a bump.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum BumpShape {
    /// (1 − cos)/2 over its length: smooth at both ends.
    Cosine,
    /// sin over its length: a kink at each end.
    HalfSine,
    /// Ramps over the first and last quarter, flat in between.
    Trapezoid,
}

/// One wheel's road displacement as a function of time, SI.
#[derive(Clone, PartialEq, Debug)]
pub enum RoadProfile {
    /// Zero.
    Flat,
    /// Rises to `height` at time `at` and stays (the paper's hump).
    Step {
        /// m.
        height: f64,
        /// s.
        at: f64,
    },
    /// A bump of `height` and `length` passed at `speed`, starting at `at`.
    Bump {
        /// m.
        height: f64,
        /// m.
        length: f64,
        /// m/s.
        speed: f64,
        /// s.
        at: f64,
        /// Its shape.
        shape: BumpShape,
    },
    /// A logged profile: (time s, displacement m) samples in increasing time, linear between
    /// them, held at the first value before the first sample and at the last after the last.
    Table {
        /// The samples.
        samples: Vec<(f64, f64)>,
    },
    /// A random road (ISO 8608) at constant speed: Σ aᵢ cos(2π nᵢ V t + φᵢ) − Σ aᵢ cos φᵢ, so
    /// that a simulation from rest starts on the road's level rather than with a step.
    Random {
        /// (spatial frequency nᵢ in cycles/m, amplitude aᵢ in m, phase φᵢ).
        harmonics: Vec<(f64, f64, f64)>,
        /// m/s.
        speed: f64,
        /// Σ aᵢ cos φᵢ, the sum's value at t = 0, taken off.
        start: f64,
    },
}

impl RoadProfile {
    /// What kind of profile: `flat`, `step`, `bump`, `table` or `random`.
    pub fn keyword(&self) -> &'static str {
        match self {
            RoadProfile::Flat => "flat",
            RoadProfile::Step { .. } => "step",
            RoadProfile::Bump { .. } => "bump",
            RoadProfile::Table { .. } => "table",
            RoadProfile::Random { .. } => "random",
        }
    }

    /// The displacement at time `t`; at a step's time, the value just after it.
    pub fn height_at(&self, t: f64) -> f64 {
        match *self {
            RoadProfile::Random { ref harmonics, speed, start } => {
                let x = speed * t;
                let sum: f64 =
                    harmonics.iter().map(|&(n, a, phase)| a * (2.0 * std::f64::consts::PI * n * x + phase).cos()).sum();
                sum - start
            }
            RoadProfile::Flat => 0.0,
            RoadProfile::Table { ref samples } => {
                let after = samples.partition_point(|&(ts, _)| ts <= t);
                match (after.checked_sub(1).map(|i| samples[i]), samples.get(after)) {
                    (None, Some(&(_, z))) | (Some((_, z)), None) => z,
                    (Some((t0, z0)), Some(&(t1, z1))) => z0 + (z1 - z0) * (t - t0) / (t1 - t0),
                    (None, None) => 0.0,
                }
            }
            RoadProfile::Step { height, at } => {
                if t >= at {
                    height
                } else {
                    0.0
                }
            }
            RoadProfile::Bump { height, length, speed, at, shape } => {
                let duration = length / speed;
                let x = (t - at) / duration;
                if !(0.0..=1.0).contains(&x) {
                    return 0.0;
                }
                let pi = std::f64::consts::PI;
                height
                    * match shape {
                        BumpShape::Cosine => 0.5 * (1.0 - (2.0 * pi * x).cos()),
                        BumpShape::HalfSine => (pi * x).sin(),
                        BumpShape::Trapezoid => (4.0 * x).min(1.0).min(4.0 * (1.0 - x)),
                    }
            }
        }
    }

    /// The displacement just before time `t` (differs from [`RoadProfile::height_at`] only at a step).
    pub fn height_before(&self, t: f64) -> f64 {
        match *self {
            RoadProfile::Step { height, at } => {
                if t > at {
                    height
                } else {
                    0.0
                }
            }
            _ => self.height_at(t),
        }
    }

    /// Times where the profile jumps (a step) or changes slope (a table's samples), in
    /// order: between them it is linear or smooth, so splitting the simulation there is exact.
    pub fn breaks(&self) -> Vec<f64> {
        match self {
            RoadProfile::Step { at, .. } => vec![*at],
            RoadProfile::Table { samples } => samples.iter().map(|&(t, _)| t).collect(),
            _ => Vec::new(),
        }
    }

    /// The speed the road is driven at, for profiles laid out along the road (a bump, a
    /// random road); `None` for profiles given in time (a step, a table).
    pub fn speed(&self) -> Option<f64> {
        match *self {
            RoadProfile::Bump { speed, .. } | RoadProfile::Random { speed, .. } => Some(speed),
            RoadProfile::Flat | RoadProfile::Step { .. } | RoadProfile::Table { .. } => None,
        }
    }

    /// `(from, height)`: the time from which the profile keeps one height, and that height;
    /// `None` for a profile that never stops changing (a random road).
    pub fn settles(&self) -> Option<(f64, f64)> {
        match *self {
            RoadProfile::Flat => Some((0.0, 0.0)),
            RoadProfile::Step { height, at } => Some((at, height)),
            RoadProfile::Bump { length, speed, at, .. } => Some((at + length / speed, 0.0)),
            RoadProfile::Table { ref samples } => samples.last().map(|&(t, z)| (t, z)).or(Some((0.0, 0.0))),
            RoadProfile::Random { .. } => None,
        }
    }
}

/// The ISO 8608 classes A–H: the degree of roughness Gd(n₀) at n₀ = 0.1 cycles/m, in m³
/// (geometric mean of each class; ISO 8608:2016, Table 1).
pub const ISO_8608_GD: [(char, f64); 8] = [
    ('A', 16e-6),
    ('B', 64e-6),
    ('C', 256e-6),
    ('D', 1024e-6),
    ('E', 4096e-6),
    ('F', 16384e-6),
    ('G', 65536e-6),
    ('H', 262144e-6),
];

impl RoadProfile {
    /// An ISO 8608 road of class `gd` (Gd(n₀) in m³) driven at `speed` for `duration`, by
    /// harmonic superposition: Gd(n) = Gd(n₀)·(n/n₀)⁻² at the multiples of Δn = 1/(V·duration)
    /// in 0.011 … 2.83 cycles/m (so the road repeats after `duration`), aᵢ = √(2·Gd(nᵢ)·Δn), phases uniform from a seeded generator,
    /// so that the profile's variance is Σ aᵢ²/2 ≈ ∫ Gd(n) dn.
    pub fn iso8608(gd: f64, speed: f64, duration: f64, seed: u64) -> RoadProfile {
        let dn = 1.0 / (speed * duration);
        let (n_min, n_max) = (0.011f64.max(dn), 2.83);
        let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        let mut uniform = move || {
            // xorshift64*: a small, well-distributed generator, reproducible from the seed.
            state ^= state >> 12;
            state ^= state << 25;
            state ^= state >> 27;
            (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
        };
        // Whole multiples of Δn, so the profile repeats exactly over the duration.
        let (first, last) = ((n_min / dn).ceil() as usize, (n_max / dn).floor() as usize);
        let harmonics = (first..=last.max(first))
            .map(|k| {
                let n = k as f64 * dn;
                let g = gd * (n / 0.1).powi(-2);
                (n, (2.0 * g * dn).sqrt(), 2.0 * std::f64::consts::PI * uniform())
            })
            .collect::<Vec<_>>();
        let start = harmonics.iter().map(|&(_, a, phase)| a * f64::cos(phase)).sum();
        RoadProfile::Random { harmonics, speed, start }
    }
}

/// A road: the profile under each side (a single profile drives both).
#[derive(Clone, PartialEq, Debug)]
pub struct Road {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// Under the left (or only) wheel.
    pub left: RoadProfile,
    /// Under the right wheel.
    pub right: RoadProfile,
    /// How long after the front wheels a rear wheel meets a road given in time (no speed),
    /// s; `None`: at the same time. Roads with a speed delay the rear by the wheelbase over it.
    pub rear_delay: Option<f64>,
}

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

/// Something measured on a vehicle model, its outputs, inputs and road resolved.
#[derive(Clone, PartialEq, Debug)]
pub struct Measure {
    /// What.
    pub kind: MeasureKind,
    /// Where it is written.
    pub span: Span,
    /// How reports name it, e.g. `peak(zs_acc, hump)`.
    pub text: String,
}

/// The kinds of [`Measure`].
#[derive(Clone, PartialEq, Debug)]
pub enum MeasureKind {
    /// A statistic of an output's time response over a road.
    Time {
        /// Which statistic.
        statistic: Statistic,
        /// The output.
        output: OutputId,
        /// The road.
        road: RoadId,
    },
    /// Ride comfort: RMS body acceleration under a white road velocity.
    J1,
    /// Tyre grip: RMS dynamic tyre load under a white road velocity.
    J3,
    /// RMS of any output under a white road velocity.
    WhiteRms {
        /// The output.
        output: OutputId,
    },
    /// The largest gain |T(j2πf)| of a transfer path over a band of frequencies.
    BandPeak {
        /// The input.
        input: InputId,
        /// The output.
        output: OutputId,
        /// Lower end, Hz.
        from_hz: f64,
        /// Upper end, Hz.
        to_hz: f64,
    },
}

/// A statistic of a time history (as `mechnet simulate` reports it).
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Statistic {
    /// Largest |y|.
    Peak,
    /// Largest y.
    Max,
    /// Smallest y.
    Min,
    /// Root mean square over the samples.
    Rms,
}

impl Measure {
    /// The measure `kind` written at `span`, named with the names of `roads`.
    pub fn new(kind: MeasureKind, span: Span, roads: &[Road]) -> Measure {
        let text = match &kind {
            MeasureKind::Time { statistic, output, road } => {
                format!("{}({}, {})", statistic.keyword(), output.name(), roads[road.index()].name)
            }
            MeasureKind::J1 | MeasureKind::J3 => kind.description().keyword.to_owned(),
            MeasureKind::WhiteRms { output } => format!("{}({})", kind.description().keyword, output.name()),
            MeasureKind::BandPeak { input, output, from_hz, to_hz } => {
                let keyword = kind.description().keyword;
                format!("{keyword}({}:{}, {from_hz} Hz .. {to_hz} Hz)", input.name(), output.name())
            }
        };
        Measure { kind, span, text }
    }
}

impl std::fmt::Display for Measure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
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

/// The settings of time and white-road measures: a study's fields, or a check measure's named
/// arguments, with the same defaults.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct MeasureSettings {
    /// Simulation horizon for time-domain measures, s.
    pub until: f64,
    /// Simulation step, s.
    pub dt: f64,
    /// Road roughness κ for `J1`, `J3` and `white_rms`, m³/cycle (two-sided, Smith & Wang).
    pub roughness: f64,
    /// Speed for the white-road measures, m/s.
    pub speed: f64,
}

impl MeasureSettings {
    /// 5 s at 1 ms; κ = 5e-7 m³ at 25 m/s.
    pub const DEFAULT: MeasureSettings = MeasureSettings { until: 5.0, dt: 1e-3, roughness: 5e-7, speed: 25.0 };

    /// Each setting: its name, dimension, and an example value as written.
    pub const FIELDS: [(&'static str, Dimension, &'static str); 4] = [
        ("until", Dimension::TIME, "5 s"),
        ("dt", Dimension::TIME, "1 ms"),
        ("roughness", Dimension::new(0, 3, 0), "5e-7 m^3"),
        ("speed", Dimension::VELOCITY, "25 m/s"),
    ];

    /// The setting named `key`, to be set.
    pub fn slot(&mut self, key: &str) -> Option<&mut f64> {
        match key {
            "until" => Some(&mut self.until),
            "dt" => Some(&mut self.dt),
            "roughness" => Some(&mut self.roughness),
            "speed" => Some(&mut self.speed),
            _ => None,
        }
    }
}

impl MeasureKind {
    /// The SI unit its values are printed in: its output's own (`m/s^2`), a gain's as output
    /// over input (`(m/s^2)/m`).
    pub fn unit(&self) -> String {
        match self {
            MeasureKind::Time { output, .. } | MeasureKind::WhiteRms { output } => output.description().unit.to_owned(),
            MeasureKind::BandPeak { input, output, .. } => {
                crate::models::gain_unit(output.description().unit, input.description().unit())
            }
            MeasureKind::J1 | MeasureKind::J3 => self.dimension().si_unit(),
        }
    }

    /// The dimension of its value, where one is defined (a gain's is the output's over the
    /// input's).
    pub fn dimension(&self) -> Dimension {
        match self {
            MeasureKind::Time { output, .. } | MeasureKind::WhiteRms { output } => output.description().dimension,
            MeasureKind::J1 => Dimension::new(0, 1, -2),
            MeasureKind::J3 => Dimension::FORCE,
            MeasureKind::BandPeak { input, output, .. } => {
                let (i, o) = (input.description().feed.dimension(), output.description().dimension);
                Dimension::new(o.mass - i.mass, o.length - i.length, o.time - i.time)
            }
        }
    }
}

/// A `check`: assertions about the file's networks and vehicles.
#[derive(Clone, PartialEq, Debug)]
pub struct Check {
    /// Its name.
    pub name: String,
    /// The declaration.
    pub span: Span,
    /// Its assertions, in order.
    pub assertions: Vec<Assertion>,
}

/// One line of a check.
#[derive(Clone, PartialEq, Debug)]
pub struct Assertion {
    /// What it asserts.
    pub kind: AssertionKind,
    /// The line.
    pub span: Span,
}

/// The kinds of [`Assertion`].
#[derive(Clone, PartialEq, Debug)]
pub enum AssertionKind {
    /// `positive_real(NETWORK)`, decided exactly.
    PositiveReal {
        /// The network.
        network: NetworkId,
    },
    /// `stable(VEHICLE)`, decided exactly.
    Stable {
        /// The vehicle.
        vehicle: VehicleId,
    },
    /// `LHS OP RHS [± TOLERANCE]`.
    Compare {
        /// The left side.
        lhs: Box<Operand>,
        /// The operator.
        op: mechnet_syntax::ast::CompareOp,
        /// The right side.
        rhs: Box<Operand>,
        /// For `==`: how far apart the sides may be.
        tolerance: Option<Tolerance>,
        /// The dimension both sides share, where known.
        dimension: Option<Dimension>,
    },
}

/// How far apart the sides of `==` may be.
#[derive(Clone, Copy, PartialEq, Debug)]
pub enum Tolerance {
    /// A fraction of the right side's magnitude (`± 1 %` is 0.01).
    Relative(f64),
    /// An absolute amount, SI.
    Absolute(f64),
}

impl Tolerance {
    /// The allowed |lhs − rhs| for a right side `rhs`.
    pub fn allowance(self, rhs: f64) -> f64 {
        match self {
            Tolerance::Relative(f) => f * rhs.abs(),
            Tolerance::Absolute(a) => a,
        }
    }
}

/// A side of a comparison: `factor × value`.
#[derive(Clone, PartialEq, Debug)]
pub struct Operand {
    /// The plain-number factor before `*` (1 without one).
    pub factor: f64,
    /// What is scaled.
    pub value: OperandValue,
    /// Where it is written.
    pub span: Span,
}

/// What an [`Operand`] scales.
#[derive(Clone, PartialEq, Debug)]
pub enum OperandValue {
    /// A number, SI.
    Constant(f64),
    /// A measure.
    Measure(CheckMeasure),
}

/// Something a check measures.
#[derive(Clone, PartialEq, Debug)]
pub enum CheckMeasure {
    /// A study's measure on a vehicle, with its settings.
    Vehicle {
        /// The vehicle.
        vehicle: VehicleId,
        /// The measure.
        measure: Measure,
        /// Its settings.
        settings: MeasureSettings,
    },
    /// A property of a network's admittance or topology.
    Network {
        /// The network.
        network: NetworkId,
        /// Which.
        property: NetworkProperty,
    },
    /// A property of a vehicle's poles.
    Modal {
        /// The vehicle.
        vehicle: VehicleId,
        /// Which.
        property: ModalProperty,
    },
}

/// Properties of a network a check can measure.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum NetworkProperty {
    /// `elements(N)`: how many springs, dampers and inerters it holds, named networks expanded.
    Elements,
    /// `count(N, KIND)`: how many of one kind.
    Count(ElementKind),
    /// `static_stiffness(N)`: lim s→0 of s·Q(s), N/m.
    StaticStiffness,
    /// `inertance(N)`: lim s→∞ of Q(s)/s, kg (the inertance seen at high frequency).
    Inertance,
}

impl NetworkProperty {
    /// Every property's keyword.
    pub const KEYWORDS: [&'static str; 4] = ["elements", "count", "static_stiffness", "inertance"];

    /// The property named `keyword`, with `kind` the element kind `count` takes.
    pub fn from_keyword(keyword: &str, kind: Option<ElementKind>) -> Option<NetworkProperty> {
        Some(match (keyword, kind) {
            ("elements", None) => NetworkProperty::Elements,
            ("count", Some(k)) => NetworkProperty::Count(k),
            ("static_stiffness", None) => NetworkProperty::StaticStiffness,
            ("inertance", None) => NetworkProperty::Inertance,
            _ => return None,
        })
    }

    /// Its keyword (`count` for every kind it counts).
    pub fn keyword(self) -> &'static str {
        match self {
            NetworkProperty::Elements => "elements",
            NetworkProperty::Count(_) => "count",
            NetworkProperty::StaticStiffness => "static_stiffness",
            NetworkProperty::Inertance => "inertance",
        }
    }

    /// Whether `keyword` names a network property.
    pub fn is_keyword(keyword: &str) -> bool {
        Self::KEYWORDS.contains(&keyword)
    }

    /// The dimension of its value.
    pub fn dimension(self) -> Dimension {
        match self {
            NetworkProperty::Elements | NetworkProperty::Count(_) => Dimension::NONE,
            NetworkProperty::StaticStiffness => Dimension::STIFFNESS,
            NetworkProperty::Inertance => Dimension::MASS,
        }
    }
}

/// Properties of a vehicle's poles a check can measure.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum ModalProperty {
    /// `least_damping(V)`: the smallest damping ratio −Re p/|p| of its poles.
    LeastDamping,
    /// `natural_frequency(V)`: the lowest undamped frequency |p|/2π of its oscillatory poles,
    /// Hz; refused when every pole is real (an overdamped car has no natural frequency).
    NaturalFrequency,
    /// `stability_margin(V)`: −max Re p, 1/s (negative when unstable).
    StabilityMargin,
    /// `states(V)`: the number of states of its minimal model.
    States,
}

impl ModalProperty {
    /// Every property's keyword.
    pub const KEYWORDS: [&'static str; 4] = ["least_damping", "natural_frequency", "stability_margin", "states"];

    /// The property named `keyword`.
    pub fn from_keyword(keyword: &str) -> Option<ModalProperty> {
        Some(match keyword {
            "least_damping" => ModalProperty::LeastDamping,
            "natural_frequency" => ModalProperty::NaturalFrequency,
            "stability_margin" => ModalProperty::StabilityMargin,
            "states" => ModalProperty::States,
            _ => return None,
        })
    }

    /// Its keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            ModalProperty::LeastDamping => "least_damping",
            ModalProperty::NaturalFrequency => "natural_frequency",
            ModalProperty::StabilityMargin => "stability_margin",
            ModalProperty::States => "states",
        }
    }

    /// The unit its value is printed in.
    pub fn unit(self) -> &'static str {
        match self {
            ModalProperty::LeastDamping | ModalProperty::States => "",
            ModalProperty::NaturalFrequency => "Hz",
            ModalProperty::StabilityMargin => "1/s",
        }
    }

    /// The dimension of its value.
    pub fn dimension(self) -> Dimension {
        match self {
            ModalProperty::LeastDamping | ModalProperty::States => Dimension::NONE,
            ModalProperty::NaturalFrequency | ModalProperty::StabilityMargin => Dimension::new(0, 0, -1),
        }
    }
}
