//! Reduction of a network to its admittance by node elimination.
//!
//! One mechanism serves every network: internal nodes are eliminated one at a time, fewest
//! neighbours first, by the star–mesh (Kron) transformation — eliminating node v with
//! neighbours u_i joined by admittances y_i adds y_i·y_j / Σy between each pair u_i, u_j —
//! and parallel edges merge by adding their admittances. A node with two neighbours is a
//! series reduction (y₁y₂/(y₁+y₂)), so on a series-parallel network this *is* series-parallel
//! reduction; a network is series-parallel exactly when no eliminated node ever has more than
//! two neighbours. Otherwise (a bridge) the same steps are Gaussian elimination of the nodal
//! admittance matrix, i.e. general nodal analysis. The result is the admittance left between
//! the two terminals.

use std::cmp::Reverse;
use std::collections::{BTreeMap, BinaryHeap};

use mechnet_algebra::{BigInt, BigRational, MAX_VARS, MPoly, Mono, RationalFn, SymbolicFn, SymbolicLimit, ZPoly};
use mechnet_syntax::{Code, Diagnostic};
use num_integer::Integer;
use num_traits::One;
use num_traits::Zero;
use serde::Serialize;

use crate::ir::{Element, ElementValue, Network, Parameter, PolyTerm};

/// How a network reduced.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Serialize, schemars::JsonSchema)]
pub enum Structure {
    /// By series and parallel steps alone.
    #[serde(rename = "series-parallel")]
    SeriesParallel,
    /// Needed general nodal elimination (e.g. a bridge).
    #[serde(rename = "graph")]
    General,
}

impl Structure {
    /// `series-parallel` or `graph`.
    pub fn as_str(self) -> &'static str {
        match self {
            Structure::SeriesParallel => "series-parallel",
            Structure::General => "graph",
        }
    }
}

/// Q(s) in the parameters' names, with the names its variables stand for.
#[derive(Clone, PartialEq, Debug)]
pub struct SymbolicAdmittance {
    /// N/D; variable `i ≥ 1` of each monomial is `symbols[i - 1]`, variable 0 is `s`.
    pub function: SymbolicFn,
    /// The parameter names, sorted.
    pub symbols: Vec<String>,
}

impl SymbolicAdmittance {
    /// The numerator, e.g. `b*c*s^3 + b*k1*s^2 + c*k2*s + k1*k2`.
    pub fn num_display(&self) -> String {
        self.function.num.display(&self.symbols)
    }

    /// The denominator.
    pub fn den_display(&self) -> String {
        self.function.den.display(&self.symbols)
    }

    /// `N / D`.
    pub fn display(&self) -> String {
        self.function.display(&self.symbols)
    }
}

/// A network's admittance Q(s) = force / relative velocity.
#[derive(Clone, PartialEq, Debug)]
pub struct Admittance {
    /// Exact, for the parameters' values, in lowest terms.
    pub exact: RationalFn,
    /// Symbolic in the parameters, or why it was given up (or `None` if not asked for).
    pub symbolic: Option<Result<SymbolicAdmittance, SymbolicLimit>>,
}

/// What reducing a network found.
#[derive(Clone, PartialEq, Debug)]
pub struct Reduction {
    /// Series-parallel or general.
    pub structure: Structure,
    /// Q(s).
    pub admittance: Admittance,
}

/// What to compute.
#[derive(Clone, Copy, Debug)]
pub struct ReduceOptions {
    /// Also compute Q(s) symbolically in the parameters.
    pub symbolic: bool,
    /// Networks with more elements get no symbolic form (reported as
    /// [`SymbolicLimit::Elements`]): by then it has thousands of terms and costs far more than
    /// the exact form, which is always computed. See docs/benchmarks.md.
    pub symbolic_max_elements: usize,
}

impl ReduceOptions {
    /// The default limit on the size of a network that gets a symbolic form.
    pub const SYMBOLIC_MAX_ELEMENTS: usize = 64;
}

impl Default for ReduceOptions {
    fn default() -> Self {
        ReduceOptions { symbolic: true, symbolic_max_elements: Self::SYMBOLIC_MAX_ELEMENTS }
    }
}

/// The reductions of the networks a network names, by name: each is reduced once and its
/// Q(s) stands in wherever it is named.
pub type Subnetworks<'a> = &'a dyn Fn(&str) -> Option<&'a Reduction>;

/// Reduces a network to its admittance; `subnetworks` has the reduction of every network it
/// names (see [`Network::subnetworks`]).
///
/// Fails when Q(s) is identically zero for the parameters' values (every path between the
/// terminals passes through an element whose value is zero), or a named network is missing.
pub fn reduce(
    network: &Network,
    parameters: &[Parameter],
    options: ReduceOptions,
    subnetworks: Subnetworks,
) -> Result<Reduction, Diagnostic> {
    let mut subs = Vec::new();
    for name in network.subnetworks() {
        let Some(r) = subnetworks(name) else {
            return Err(Diagnostic::new(
                Code::UndefinedName,
                format!("`{}` names `{name}`, which has no admittance", network.name),
                network.span,
                "names a network that did not reduce",
            )
            .with_help(format!("fix `{name}` first")));
        };
        subs.push((name, r));
    }
    let sub = |name: &str| subs.iter().find(|(n, _)| *n == name).map(|(_, r)| *r).expect("collected");
    let Ok((exact, mut structure)) = eliminate(network, |e| Ok::<_, Singular>(exact_weight(e, parameters, &sub)))
    else {
        return Err(Diagnostic::new(
            Code::DisconnectedTerminals,
            format!("the admittance of `{}` is undefined: its elements cancel to a short circuit", network.name),
            network.span,
            "singular for these values",
        )
        .with_help("a sum of admittances in series is zero here; this needs elements that are not passive"));
    };
    if exact.is_zero() {
        return Err(Diagnostic::new(
            Code::DisconnectedTerminals,
            format!("the admittance of `{}` is zero for these parameter values", network.name),
            network.span,
            "no force passes between the terminals",
        )
        .with_help(
            "every path between the terminals has an element whose value is zero; give those elements nonzero values",
        ));
    }
    // Series-parallel only if every network it names is.
    if subs.iter().any(|(_, r)| r.structure == Structure::General) {
        structure = Structure::General;
    }
    let elements = network.element_count();
    let symbolic = options.symbolic.then(|| {
        if elements > options.symbolic_max_elements {
            Err(SymbolicLimit::Elements(elements, options.symbolic_max_elements))
        } else {
            symbolic(network, parameters, &sub)
        }
    });
    Ok(Reduction { structure, admittance: Admittance { exact, symbolic } })
}

fn exact_weight<'r>(e: &Element, parameters: &[Parameter], sub: &impl Fn(&str) -> &'r Reduction) -> RationalFn {
    match (&e.value, e.si_value(parameters)) {
        (ElementValue::Network { name, .. }, _) => sub(name).admittance.exact.clone(),
        (_, Some(v)) => RationalFn::monomial(v, e.s_power()),
        (_, None) => rational_element(&e.value, parameters).expect("checked nonzero when lowered"),
    }
}

/// The exact value of an `admittance(N / D)` element, or `None` when D is zero.
pub(crate) fn rational_element(value: &ElementValue, parameters: &[Parameter]) -> Option<RationalFn> {
    let ElementValue::Rational(num, den) = value else { return None };
    let dense = |terms: &[PolyTerm]| {
        let mut c = vec![BigRational::zero(); terms.iter().map(|t| t.s_power as usize + 1).max().unwrap_or(0)];
        for t in terms {
            let v = t.params.iter().fold(t.coefficient.clone(), |acc, &p| acc * &parameters[p].value);
            c[t.s_power as usize] += v;
        }
        c
    };
    let (n, d) = (dense(num), dense(den));
    let lcm = n.iter().chain(&d).fold(BigInt::one(), |l, c| l.lcm(c.denom()));
    let ints = |c: &[BigRational]| {
        ZPoly::new(c.iter().map(|x| (x * BigRational::from_integer(lcm.clone())).to_integer()).collect())
    };
    RationalFn::new(ints(&n), ints(&d))
}

fn symbolic<'r>(
    network: &Network,
    parameters: &[Parameter],
    sub: &impl Fn(&str) -> &'r Reduction,
) -> Result<SymbolicAdmittance, SymbolicLimit> {
    // Its own elements' parameters, and those the named networks' symbolic forms use.
    let index_of = |name: &str| parameters.iter().position(|p| p.name == name).expect("a declared parameter");
    let mut used: Vec<usize> = network.parameters();
    for name in network.subnetworks() {
        match &sub(name).admittance.symbolic {
            Some(Ok(theirs)) => used.extend(theirs.symbols.iter().map(|n| index_of(n))),
            Some(Err(limit)) => return Err(limit.clone()),
            None => return Err(SymbolicLimit::Named(name.to_owned())),
        }
    }
    used.sort_unstable_by(|a, b| parameters[*a].name.cmp(&parameters[*b].name));
    used.dedup();
    if used.len() > MAX_VARS - 1 {
        return Err(SymbolicLimit::Symbols);
    }
    let var_of = |param: usize| used.iter().position(|&u| u == param).expect("collected") + 1;
    let s = Mono::var(0, 1);
    let (function, _) = eliminate(network, |e| {
        // value · s^power with value a symbol or a literal p/q.
        let (mut num, mut den) = match &e.value {
            ElementValue::Network { name, .. } => {
                // The named network's symbolic Q(s), its variables renumbered into this one's.
                let theirs = match &sub(name).admittance.symbolic {
                    Some(Ok(theirs)) => theirs,
                    Some(Err(limit)) => return Err(limit.clone()),
                    None => return Err(SymbolicLimit::Named(name.clone())),
                };
                let ours: Vec<usize> = theirs.symbols.iter().map(|n| var_of(index_of(n))).collect();
                let renumber = |p: &MPoly| {
                    MPoly::from_terms(
                        p.terms()
                            .iter()
                            .map(|(m, c)| {
                                let mut out = Mono::var(0, m.s_power());
                                for (j, &var) in ours.iter().enumerate() {
                                    out.0[var] = m.0[j + 1];
                                }
                                (out, c.clone())
                            })
                            .collect(),
                    )
                };
                let f = &theirs.function;
                return SymbolicFn::new(renumber(&f.num), renumber(&f.den)).ok_or(SymbolicLimit::Singular);
            }
            ElementValue::Param(i) => {
                (MPoly::term(Mono::var(var_of(*i), 1), BigInt::one()), MPoly::constant(BigInt::one()))
            }
            ElementValue::Literal(v) => (MPoly::constant(v.numer().clone()), MPoly::constant(v.denom().clone())),
            ElementValue::Rational(n, d) => {
                // Integer coefficients: scale both by the lcm of every coefficient's denominator.
                let lcm = n.iter().chain(d).fold(BigInt::one(), |l, t| l.lcm(t.coefficient.denom()));
                let poly = |terms: &[PolyTerm]| -> Result<MPoly, SymbolicLimit> {
                    let mut out = Vec::new();
                    for t in terms {
                        let mut m = Mono::var(0, u8::try_from(t.s_power).map_err(|_| SymbolicLimit::Exponent)?);
                        for &p in &t.params {
                            m = m.mul(&Mono::var(var_of(p), 1))?;
                        }
                        out.push((m, (&t.coefficient * BigRational::from_integer(lcm.clone())).to_integer()));
                    }
                    Ok(MPoly::from_terms(out))
                };
                let (n, d) = (poly(n)?, poly(d)?);
                return SymbolicFn::new(n, d).ok_or(SymbolicLimit::Singular);
            }
        };
        match e.s_power() {
            1 => num = num.mul_term(&s, &BigInt::one())?,
            -1 => den = den.mul_term(&s, &BigInt::one())?,
            _ => {}
        }
        Ok(SymbolicFn::new(num, den).expect("nonzero denominator"))
    })?;
    Ok(SymbolicAdmittance { function, symbols: used.iter().map(|&i| parameters[i].name.clone()).collect() })
}

/// Admittances that node elimination can combine.
trait Weight: Clone {
    type Error;
    fn zero() -> Self;
    fn is_zero(&self) -> bool;
    fn add(&self, other: &Self) -> Result<Self, Self::Error>;
    /// `a · b / sum`, with `sum` nonzero.
    fn mesh(a: &Self, b: &Self, sum: &Self) -> Result<Self, Self::Error>;
    /// `a` and `b` in series, both nonzero: 1 / (1/a + 1/b).
    fn series(a: &Self, b: &Self) -> Result<Self, Self::Error>;
}

/// A series step whose two admittances sum (as reciprocals) to zero: a short circuit, which
/// only non-passive `admittance(…)` elements can make.
#[derive(Debug)]
struct Singular;

impl Weight for RationalFn {
    type Error = Singular;
    fn zero() -> Self {
        RationalFn::zero()
    }
    fn is_zero(&self) -> bool {
        RationalFn::is_zero(self)
    }
    fn add(&self, other: &Self) -> Result<Self, Singular> {
        Ok(RationalFn::add(self, other))
    }
    fn mesh(a: &Self, b: &Self, sum: &Self) -> Result<Self, Singular> {
        a.mul(b).div(sum).ok_or(Singular)
    }
    fn series(a: &Self, b: &Self) -> Result<Self, Singular> {
        let inverse = a.recip().ok_or(Singular)?.add(&b.recip().ok_or(Singular)?);
        inverse.recip().ok_or(Singular)
    }
}

impl Weight for SymbolicFn {
    type Error = SymbolicLimit;
    fn zero() -> Self {
        SymbolicFn::zero()
    }
    fn is_zero(&self) -> bool {
        SymbolicFn::is_zero(self)
    }
    fn add(&self, other: &Self) -> Result<Self, SymbolicLimit> {
        SymbolicFn::add(self, other)
    }
    fn mesh(a: &Self, b: &Self, sum: &Self) -> Result<Self, SymbolicLimit> {
        Ok(a.mul(b)?.div(sum)?.expect("nonzero sum"))
    }
    fn series(a: &Self, b: &Self) -> Result<Self, SymbolicLimit> {
        let inverse = a.recip().add(&b.recip())?;
        if inverse.is_zero() {
            return Err(SymbolicLimit::Singular);
        }
        Ok(inverse.recip())
    }
}

/// Eliminates every internal node; returns the admittance between the terminals and whether
/// only series and parallel steps were needed.
fn eliminate<W: Weight>(
    network: &Network,
    weight: impl Fn(&Element) -> Result<W, W::Error>,
) -> Result<(W, Structure), W::Error> {
    let n = network.graph.node_count();
    // Merged edges: adjacency maps a neighbour to an index into `weights`.
    let mut adjacency: Vec<BTreeMap<usize, usize>> = vec![BTreeMap::new(); n];
    let mut weights: Vec<W> = Vec::new();
    let connect = |adjacency: &mut Vec<BTreeMap<usize, usize>>, weights: &mut Vec<W>, a: usize, b: usize, w: W| {
        match adjacency[a].get(&b) {
            Some(&id) => weights[id] = weights[id].add(&w)?,
            None => {
                weights.push(w);
                adjacency[a].insert(b, weights.len() - 1);
                adjacency[b].insert(a, weights.len() - 1);
            }
        }
        Ok::<_, W::Error>(())
    };
    for e in network.graph.raw_edges() {
        let (a, b) = (e.source().index(), e.target().index());
        if a != b {
            connect(&mut adjacency, &mut weights, a, b, weight(&e.weight)?)?;
        }
    }
    let (top, bottom) = (network.top.index(), network.bottom.index());
    let mut alive = vec![true; n];
    let mut structure = Structure::SeriesParallel;
    // Fewest neighbours first (ties: lowest index), from a heap whose stale entries (the
    // degree has changed since) are skipped.
    let mut queue: BinaryHeap<Reverse<(usize, usize)>> =
        (0..n).filter(|&v| v != top && v != bottom).map(|v| Reverse((adjacency[v].len(), v))).collect();
    while let Some(Reverse((degree, v))) = queue.pop() {
        if !alive[v] || degree != adjacency[v].len() {
            continue;
        }
        alive[v] = false;
        let star = std::mem::take(&mut adjacency[v]);
        if star.len() > 2 {
            structure = Structure::General;
        }
        for u in star.keys() {
            adjacency[*u].remove(&v);
        }
        let arms: Vec<(usize, W)> = star.into_iter().map(|(u, id)| (u, weights[id].clone())).collect();
        if let [(u, a), (w, b)] = arms.as_slice()
            && !a.is_zero()
            && !b.is_zero()
        {
            // A series step.
            let y = W::series(a, b)?;
            connect(&mut adjacency, &mut weights, *u, *w, y)?;
            for x in [*u, *w] {
                if x != top && x != bottom {
                    queue.push(Reverse((adjacency[x].len(), x)));
                }
            }
            continue;
        }
        let mut sum = W::zero();
        for (_, w) in &arms {
            sum = sum.add(w)?;
        }
        if sum.is_zero() {
            continue; // every element at this node is open
        }
        for i in 0..arms.len() {
            for j in i + 1..arms.len() {
                let w = W::mesh(&arms[i].1, &arms[j].1, &sum)?;
                connect(&mut adjacency, &mut weights, arms[i].0, arms[j].0, w)?;
            }
        }
        for (u, _) in &arms {
            if *u != top && *u != bottom {
                queue.push(Reverse((adjacency[*u].len(), *u)));
            }
        }
    }
    let q = adjacency[top].get(&bottom).map_or_else(W::zero, |&id| weights[id].clone());
    Ok((q, structure))
}
