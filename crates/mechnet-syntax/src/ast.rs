//! The syntax tree. Every node keeps the [`Span`] it was parsed from, so later stages can
//! point at the source.

use crate::Span;

/// A parsed `.mnet` file: its items in source order.
#[derive(Clone, PartialEq, Debug, Default)]
pub struct File {
    /// Top-level declarations that parsed without error.
    pub items: Vec<Item>,
    /// Names of declarations left out because of syntax errors. Later stages treat them as
    /// declared, so that one mistake is reported once rather than at every use.
    pub broken: Vec<Ident>,
    /// `import "PATH"` lines, in order.
    pub imports: Vec<Import>,
}

/// `import "PATH"`: every declaration of another file, in this file's namespace.
#[derive(Clone, PartialEq, Debug)]
pub struct Import {
    /// The path as written, without the quotes (relative to the importing file).
    pub path: String,
    /// Where the quoted path stands.
    pub path_span: Span,
    /// The whole line.
    pub span: Span,
}

/// A top-level declaration.
#[derive(Clone, PartialEq, Debug)]
pub enum Item {
    /// `param NAME = QUANTITY [in LO .. HI]`
    Param(Param),
    /// `network NAME = EXPR` or `network NAME { … }`
    Network(Network),
    /// `vehicle NAME = MODEL { key = value … }`
    Vehicle(Vehicle),
    /// `road NAME = KIND(key = value, …)`
    Road(Road),
    /// `optimize NAME { key = term, … }`
    Optimize(Study),
    /// `search NAME { key = term, … }`: a search over networks for a vehicle's strut.
    Search(Study),
    /// `sweep NAME { key = term, … }`: measures over a grid or a sample of parameter values.
    Sweep(Study),
    /// `check NAME { assertion … }`
    Check(Check),
}

impl Item {
    /// The declared name; all items share one namespace.
    pub fn name(&self) -> &Ident {
        match self {
            Item::Param(p) => &p.name,
            Item::Network(n) => &n.name,
            Item::Vehicle(v) => &v.name,
            Item::Road(r) => &r.name,
            Item::Optimize(o) | Item::Search(o) | Item::Sweep(o) => &o.name,
            Item::Check(c) => &c.name,
        }
    }

    /// The whole declaration.
    pub fn span(&self) -> Span {
        match self {
            Item::Param(p) => p.span,
            Item::Network(n) => n.span,
            Item::Vehicle(v) => v.span,
            Item::Road(r) => r.span,
            Item::Optimize(o) | Item::Search(o) | Item::Sweep(o) => o.span,
            Item::Check(c) => c.span,
        }
    }

    /// What kind of item this is, in words.
    pub fn kind_name(&self) -> &'static str {
        match self {
            Item::Param(_) => "parameter",
            Item::Network(_) => "network",
            Item::Vehicle(_) => "vehicle",
            Item::Road(_) => "road",
            Item::Optimize(_) => "study",
            Item::Search(_) => "search",
            Item::Sweep(_) => "sweep",
            Item::Check(_) => "check",
        }
    }
}

/// An identifier `[A-Za-z_][A-Za-z0-9_]*` and where it stands.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Ident {
    /// The text.
    pub name: String,
    /// Where.
    pub span: Span,
}

/// `param NAME = QUANTITY [in LO .. HI]`
#[derive(Clone, PartialEq, Debug)]
pub struct Param {
    /// The parameter's name.
    pub name: Ident,
    /// Its value.
    pub value: Quantity,
    /// Optional bounds, used by optimisation studies (boxed: most parameters have none, and a
    /// file of a million parameters is mostly this struct).
    pub bounds: Option<Box<Bounds>>,
    /// The whole declaration.
    pub span: Span,
}

/// `in LO .. HI`
#[derive(Clone, PartialEq, Debug)]
pub struct Bounds {
    /// Lower bound.
    pub lower: Quantity,
    /// Upper bound.
    pub upper: Quantity,
    /// From `in` to the end of the upper bound.
    pub span: Span,
}

/// A number with an optional unit, e.g. `1.2 kN*s/m`.
#[derive(Clone, PartialEq, Debug)]
pub struct Quantity {
    /// The number as written (`-1.2e4`); converted exactly by the semantic stage.
    pub number: String,
    /// Where the number stands.
    pub number_span: Span,
    /// The unit, if written; without one the number is in SI units.
    pub unit: Option<Unit>,
    /// The whole quantity.
    pub span: Span,
}

/// A unit expression such as `kN*s/m` or `kg*m^2`.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct Unit {
    /// The factors; a factor after `/` has its power negated.
    pub factors: Vec<UnitFactor>,
    /// The whole unit.
    pub span: Span,
}

/// One unit symbol with an optional SI prefix and a power: `kN`, `s^-1`, `/m` (power −1).
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct UnitFactor {
    /// The symbol as written, prefix included (`kN`, `mm`, `lbf`).
    pub symbol: String,
    /// The power, negative for factors after `/`.
    pub power: i32,
    /// Where the symbol stands.
    pub span: Span,
}

/// `network NAME = EXPR` or `network NAME { terminals A, B … }`
#[derive(Clone, PartialEq, Debug)]
pub struct Network {
    /// The network's name.
    pub name: Ident,
    /// Its definition.
    pub body: NetworkBody,
    /// The whole declaration.
    pub span: Span,
}

/// How a network is defined.
#[derive(Clone, PartialEq, Debug)]
pub enum NetworkBody {
    /// A series-parallel expression.
    Expr(Expr),
    /// A node-to-node netlist.
    Graph(Graph),
}

/// The body of `network NAME { … }`.
#[derive(Clone, PartialEq, Debug)]
pub struct Graph {
    /// `terminals A, B`, if present (its absence is reported by the semantic stage).
    pub terminals: Option<Terminals>,
    /// One branch a line.
    pub branches: Vec<Branch>,
    /// The `{ … }` block.
    pub span: Span,
}

/// `terminals A, B`: the two nodes the network's admittance is taken between.
#[derive(Clone, PartialEq, Debug)]
pub struct Terminals {
    /// The first terminal (the top of a strut).
    pub first: Ident,
    /// The second terminal.
    pub second: Ident,
    /// The whole line.
    pub span: Span,
}

/// `EXPR NODE NODE`: an element (or any network expression) between two nodes.
#[derive(Clone, PartialEq, Debug)]
pub struct Branch {
    /// What is connected.
    pub element: Expr,
    /// One end.
    pub from: Ident,
    /// The other end.
    pub to: Ident,
    /// The whole line.
    pub span: Span,
}

/// `vehicle NAME = MODEL { key = value … }`: a vehicle model built around struts.
#[derive(Clone, PartialEq, Debug)]
pub struct Vehicle {
    /// The vehicle's name.
    pub name: Ident,
    /// `quarter_car` or `half_car`.
    pub model: Ident,
    /// `key = value` lines, in order.
    pub fields: Vec<Field>,
    /// The whole declaration.
    pub span: Span,
}

/// `road NAME = KIND(key = value, …)` or `road NAME = OTHER`: a road profile.
#[derive(Clone, PartialEq, Debug)]
pub struct Road {
    /// The road's name.
    pub name: Ident,
    /// `step`, `bump`, `sides`, `flat`, or another road's name.
    pub kind: Ident,
    /// A quoted file path given first, as in `table("logged.csv")`, without the quotes.
    pub path: Option<(String, Span)>,
    /// `key = value` arguments, in order (empty without parentheses).
    pub args: Vec<(Ident, Value)>,
    /// The whole declaration.
    pub span: Span,
}

/// `optimize NAME { key = term, … }`: an optimisation study over a vehicle's parameters.
#[derive(Clone, PartialEq, Debug)]
pub struct Study {
    /// The study's name.
    pub name: Ident,
    /// `key = term, term, …` lines, in order.
    pub fields: Vec<StudyField>,
    /// The whole declaration.
    pub span: Span,
}

/// `key = term, term, …` inside a study, e.g. `vary = k, c` or `minimize = peak(zs, hump)`.
#[derive(Clone, PartialEq, Debug)]
pub struct StudyField {
    /// The key, e.g. `vary`.
    pub key: Ident,
    /// The comma-separated terms.
    pub terms: Vec<StudyTerm>,
    /// The whole line.
    pub span: Span,
}

/// One term of a study field: a name, a quantity or a call such as `peak(zs, hump)`, with an
/// optional limit (`in LO .. HI`, `<= HI`, `>= LO`).
#[derive(Clone, PartialEq, Debug)]
pub struct StudyTerm {
    /// What the term is.
    pub head: TermHead,
    /// Its limit, if any.
    pub limit: Option<Limit>,
    /// The whole term.
    pub span: Span,
}

/// The body of a [`StudyTerm`].
#[derive(Clone, PartialEq, Debug)]
pub enum TermHead {
    /// A name: a parameter, a vehicle, a method, or a measure without arguments (`J1`).
    Name(Ident),
    /// A quantity such as `5 s`.
    Quantity(Quantity),
    /// `NAME(arg, …)`, e.g. `peak(zs, hump)` or `band_peak(zr:zs_acc, 1 Hz .. 20 Hz)`.
    Call(Ident, Vec<CallArg>),
}

/// An argument of a call in a study.
#[derive(Clone, PartialEq, Debug)]
pub enum CallArg {
    /// A name, e.g. an output or a road.
    Name(Ident),
    /// `INPUT:OUTPUT`, a transfer path.
    Path(Ident, Ident),
    /// `LO .. HI`, e.g. a frequency band.
    Range(Quantity, Quantity),
    /// A quantity.
    Quantity(Quantity),
    /// `NAME = QUANTITY`, a setting such as `speed = 25 m/s` (in checks).
    Named(Ident, Quantity),
    /// `NAME <= QUANTITY`, a bound such as `degree <= 3` (in `positive_real(…)`).
    AtMost(Ident, Quantity),
}

/// `check NAME { … }`: assertions a CI job runs, one a line.
#[derive(Clone, PartialEq, Debug)]
pub struct Check {
    /// The check's name.
    pub name: Ident,
    /// Its assertions, in order.
    pub assertions: Vec<Assertion>,
    /// The whole declaration.
    pub span: Span,
}

/// One line of a check: a predicate (`stable(car)`) or a comparison (`J1(car) <= 2 m/s^2`).
#[derive(Clone, PartialEq, Debug)]
pub struct Assertion {
    /// The left side, or the predicate.
    pub lhs: Operand,
    /// `OP RHS [± TOLERANCE]`, for a comparison.
    pub comparison: Option<Comparison>,
    /// The whole line.
    pub span: Span,
}

/// `OP RHS [± TOLERANCE]`.
#[derive(Clone, PartialEq, Debug)]
pub struct Comparison {
    /// The operator.
    pub op: CompareOp,
    /// Where it stands.
    pub op_span: Span,
    /// The right side.
    pub rhs: Operand,
    /// `± 1 %` or `± 0.5 mm`, for `==`.
    pub tolerance: Option<Tolerance>,
}

/// A comparison operator.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum CompareOp {
    /// `<`
    Less,
    /// `<=`
    AtMost,
    /// `>`
    Greater,
    /// `>=`
    AtLeast,
    /// `==` (with a tolerance)
    Equal,
}

impl CompareOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            CompareOp::Less => "<",
            CompareOp::AtMost => "<=",
            CompareOp::Greater => ">",
            CompareOp::AtLeast => ">=",
            CompareOp::Equal => "==",
        }
    }
}

/// A side of an assertion.
#[derive(Clone, PartialEq, Debug)]
pub enum Operand {
    /// A number with an optional unit.
    Value(Quantity),
    /// `[NUMBER *] NAME(arg, …)`: a measure, optionally scaled.
    Measure(MeasureCall),
}

impl Operand {
    /// Where it stands.
    pub fn span(&self) -> Span {
        match self {
            Operand::Value(q) => q.span,
            Operand::Measure(m) => m.span,
        }
    }
}

/// `[NUMBER *] NAME(arg, …)` in a check.
#[derive(Clone, PartialEq, Debug)]
pub struct MeasureCall {
    /// The factor before `*`, if any (a plain number).
    pub factor: Option<Quantity>,
    /// The measure's name.
    pub name: Ident,
    /// Its arguments.
    pub args: Vec<CallArg>,
    /// The whole operand.
    pub span: Span,
}

/// How far apart the sides of `==` may be.
#[derive(Clone, PartialEq, Debug)]
pub enum Tolerance {
    /// `± N %`: relative to the right side.
    Percent(String, Span),
    /// `± QUANTITY`: absolute.
    Absolute(Quantity),
}

/// A limit on a study term.
#[derive(Clone, PartialEq, Debug)]
pub enum Limit {
    /// `in LO .. HI`.
    Within(Quantity, Quantity),
    /// `<= HI`.
    AtMost(Quantity),
    /// `>= LO`.
    AtLeast(Quantity),
    /// `LO .. HI [by STEP | in COUNT]` after a name: a search's range of element values, a
    /// sweep's axis.
    Range(Quantity, Quantity, Option<Step>),
    /// `== VALUE [± TOLERANCE]`.
    Equal(Quantity, Option<Tolerance>),
    /// `<= FACTOR * MEASURE` (or `>=`): relative to a measure of another vehicle, such as
    /// `J3 <= 1.0 * J3(new)`.
    Relative {
        /// `true` for `<=`, `false` for `>=`.
        at_most: bool,
        /// The factor.
        factor: Quantity,
        /// The measure, e.g. `J3(new)`.
        reference: TermHead,
    },
}

/// How a sweep's range is divided.
#[derive(Clone, PartialEq, Debug)]
pub enum Step {
    /// `by STEP`: LO, LO + STEP, … up to HI.
    By(Quantity),
    /// `in COUNT`: COUNT points from LO to HI, both included.
    Count(Quantity),
}

/// `key = value` inside a vehicle.
#[derive(Clone, PartialEq, Debug)]
pub struct Field {
    /// The key, e.g. `sprung_mass`.
    pub key: Ident,
    /// A quantity, a parameter or a network.
    pub value: Value,
    /// The whole line.
    pub span: Span,
}

/// A series-parallel network expression.
#[derive(Clone, PartialEq, Debug)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where.
    pub span: Span,
}

/// The forms of [`Expr`].
#[derive(Clone, PartialEq, Debug)]
pub enum ExprKind {
    /// `spring(x)`, `damper(x)`, `inerter(x)`.
    Element(ElementKind, Value),
    /// `a | b | …` or `parallel(a, b, …)`: same relative velocity, forces add.
    Parallel(Vec<Expr>),
    /// `a -- b -- …` or `series(a, b, …)`: same force, velocities add.
    Series(Vec<Expr>),
    /// Another network, by name.
    Ref(Ident),
    /// `admittance(N / D)`: a rational function of s given directly (in N*s/m).
    Admittance(Rational),
}

/// `N` or `N / D` with `N` and `D` polynomials in `s`.
#[derive(Clone, PartialEq, Debug)]
pub struct Rational {
    /// The numerator's terms.
    pub num: Vec<Term>,
    /// The denominator's terms (`1` when absent).
    pub den: Option<Vec<Term>>,
}

/// `±factor*factor*…` in a polynomial.
#[derive(Clone, PartialEq, Debug)]
pub struct Term {
    /// Whether the term is subtracted.
    pub negative: bool,
    /// Its factors: numbers, parameters and powers of `s`.
    pub factors: Vec<Factor>,
    /// Where.
    pub span: Span,
}

/// One factor of a [`Term`].
#[derive(Clone, PartialEq, Debug)]
pub enum Factor {
    /// A number, SI.
    Number(String, Span),
    /// A parameter.
    Param(Ident),
    /// `s^power` (`s` is `s^1`).
    S(u32, Span),
}

/// The three ideal mechanical elements, in this order.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub enum ElementKind {
    /// Force ∝ relative displacement: admittance k/s.
    Spring,
    /// Force ∝ relative velocity: admittance c.
    Damper,
    /// Force ∝ relative acceleration: admittance b·s.
    Inerter,
}

impl ElementKind {
    /// Every kind of element.
    pub const ALL: [ElementKind; 3] = [ElementKind::Spring, ElementKind::Damper, ElementKind::Inerter];

    /// The keyword, `spring`, `damper` or `inerter`.
    pub fn keyword(self) -> &'static str {
        match self {
            ElementKind::Spring => "spring",
            ElementKind::Damper => "damper",
            ElementKind::Inerter => "inerter",
        }
    }
}

/// An element's value: a parameter's name or a literal quantity.
#[derive(Clone, PartialEq, Debug)]
pub enum Value {
    /// A parameter.
    Name(Ident),
    /// A number with an optional unit.
    Literal(Quantity),
}

impl Value {
    /// Where the value stands.
    pub fn span(&self) -> Span {
        match self {
            Value::Name(i) => i.span,
            Value::Literal(q) => q.span,
        }
    }
}
