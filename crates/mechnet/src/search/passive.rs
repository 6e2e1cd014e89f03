//! The best passive strut of each McMillan degree: a search's objective minimised under its
//! limits over every positive-real admittance of degree ≤ N with the required static
//! stiffness (Papageorgiou & Smith's question), then realised as a network.
//!
//! With a static stiffness K, Q(s) = K/s + B·s + Q₁(s) with B ≥ 0 and Q₁ proper and
//! positive-real, of degree N − 1 (B = 0) or N − 2; each is a point of
//! [`mechnet_synth::PositiveRealFamily`], whose parameters are free, so SLSQP runs over them
//! with the gradients of the fast route (Åström's table in dual numbers). The optimum's
//! parameters, exact rationals as f64 values are, give Q exactly, positive-real by
//! construction (and checked), realised by `mechnet_synth::synthesize`; its measures are the
//! realised network's, on the exact model.

use mechnet_algebra::{BigRational, Dual, RationalFn, Scalar};
use mechnet_syntax::{Code, Diagnostic};
use mechnet_synth::PositiveRealFamily;
use num_traits::Zero;

use super::{Limits, SearchResult, fast};
use crate::synthesis::Realisation;
use crate::{Module, Search};

/// Most McMillan degree asked for (Q₁ of at most this less one states).
pub use mechnet_network::MAX_POSITIVE_REAL_DEGREE as MAX_DEGREE;

/// Each parameter's first range (in the units of [`Units`]: an admittance of K/ω₀, a
/// frequency of ω₀), widened 4× at a time, [`WIDENINGS`] times, while the optimum presses
/// against it.
const BOX: f64 = 8.0;

/// How many times the range is widened.
const WIDENINGS: usize = 3;

/// Directions of the dual numbers: the most parameters a family of [`MAX_DEGREE`] − 1
/// states has, and B's.
const DIRECTIONS: usize = PositiveRealFamily::new(MAX_DEGREE - 1).parameters() + 1;

/// The best positive-real strut of one degree.
#[derive(Clone, Debug)]
pub struct PassiveOptimum {
    /// The most McMillan degree it was allowed.
    pub degree_limit: usize,
    /// Its McMillan degree.
    pub degree: usize,
    /// Its admittance, exactly.
    pub admittance: RationalFn,
    /// The exact positive-real verdict (true: every point of the family is).
    pub positive_real: bool,
    /// Its realisation, proven to compile back to it.
    pub realisation: Realisation,
    /// The objective, then each constrained measure, of the realised network on the exact
    /// model.
    pub values: Vec<f64>,
    /// Whether every limit holds.
    pub feasible: bool,
    /// Evaluations of the fast route its optimisation took.
    pub evaluations: usize,
    /// Whether the optimum still presses against the parameters' range after it was widened
    /// three times: the best point within the range, not a bound (the infimum is
    /// approached as an element value grows without end).
    pub limited_by_range: bool,
}

/// Each degree's best, lowest first, up to the first degree that could not be found.
#[derive(Clone, Debug)]
pub struct Ladder {
    /// The optima found, degree 1 first.
    pub optima: Vec<PassiveOptimum>,
    /// The degree the ladder stopped at, and why (its optimum could not be realised or
    /// measured), when it stopped before the last.
    pub stopped: Option<(usize, String)>,
}

/// For each degree 1 ..= `max_degree`, the best positive-real strut for search `search`'s
/// vehicle, objective, limits and static stiffness (whatever its candidates are).
pub fn best_positive_real(module: &Module, search: &Search, max_degree: usize) -> Result<Ladder, Diagnostic> {
    each_degree(module, search, max_degree, &mut |_| {})
}

/// A positive-real search run (`admittance = positive_real(degree <= N)`), reported as
/// searches are; the gap to a layout search is added by the caller, which sees both.
pub(super) fn run(
    module: &Module,
    search: &Search,
    max_degree: usize,
    options: &super::SearchOptions,
) -> Result<SearchResult, Diagnostic> {
    let clock = std::time::Instant::now();
    if options.shard.is_some() {
        return Err(Diagnostic::new(
            Code::BadRequest,
            format!("search `{}` is over positive-real admittances, which are not sharded", search.name),
            search.span,
            "this search",
        )
        .with_help("run it unsharded, or shard only the layout searches, naming them"));
    }
    let Limits { baseline, limits, texts, .. } = super::limits(module, search)?;
    // Each degree's forms: Q₁ of degree − 1 states, and (from degree 2) degree − 2 states with B.
    let forms = 2 * max_degree - 1;
    let mut degrees = Vec::new();
    let mut stopped = None;
    if !options.count_only {
        let mut best = None::<f64>;
        let ladder = each_degree(module, search, max_degree, &mut |o| {
            if let Some(report) = &options.progress {
                if o.feasible {
                    best = Some(best.map_or(o.values[0], |b: f64| b.min(o.values[0])));
                }
                report(o.degree_limit, max_degree, best);
            }
        })?;
        stopped = ladder.stopped;
        degrees = ladder
            .optima
            .into_iter()
            .map(|o| super::DegreeOptimum {
                degree_limit: o.degree_limit,
                degree: o.degree,
                admittance: crate::report::Coefficients::new(&o.admittance),
                positive_real: o.positive_real,
                realisation: o.realisation,
                objective: o.values[0],
                constraints: texts
                    .iter()
                    .zip(&o.values[1..])
                    .map(|(t, &value)| super::ConstraintValue { text: t.clone(), value })
                    .collect(),
                feasible: o.feasible,
                improvement_percent: (baseline - o.values[0]) / baseline * 100.0,
                gap_percent: None,
                degree_gap_percent: None,
                evaluations: o.evaluations,
                limited_by_range: o.limited_by_range,
            })
            .collect();
    }
    let base = &module[search.vehicle];
    Ok(SearchResult {
        name: search.name.clone(),
        vehicle: base.vehicle.name.clone(),
        enumerated: max_degree,
        candidates: forms,
        evaluated: if options.count_only { 0 } else { forms },
        feasible: degrees.iter().filter(|d| d.feasible).count(),
        evaluations: degrees.iter().map(|d| d.evaluations).sum(),
        seconds: clock.elapsed().as_secs_f64(),
        keep: search.keep,
        identity: super::identity(module, search, base, &limits, baseline),
        shards: Vec::new(),
        objective: search.objective.to_string(),
        baseline,
        ranking: Vec::new(),
        pareto: Vec::new(),
        pareto_measure: None,
        by_degree: Vec::new(),
        max_degree: Some(max_degree),
        degrees,
        stopped: stopped.map(|(degree, reason)| super::Stopped { degree, reason }),
        layouts: None,
    })
}

fn each_degree(
    module: &Module,
    search: &Search,
    max_degree: usize,
    on_each: &mut dyn FnMut(&PassiveOptimum),
) -> Result<Ladder, Diagnostic> {
    let fail = |why: String, help: &str| {
        Diagnostic::new(Code::BadValue, format!("search `{}`: {why}", search.name), search.span, "this search")
            .with_help(help)
    };
    if max_degree == 0 || max_degree > MAX_DEGREE {
        return Err(fail(
            format!("a positive-real search takes a degree of 1 to {MAX_DEGREE}, not {max_degree}"),
            "write `admittance = positive_real(degree <= N)` with N from 1 to 4",
        ));
    }
    let Some((stiffness, _)) = search.static_stiffness else {
        return Err(fail(
            "a positive-real search needs a required static stiffness".into(),
            "add `require = static_stiffness == 24 kN/m`",
        ));
    };
    let Limits { measures, limits, .. } = super::limits(module, search)?;
    let base = &module[search.vehicle];
    let candidate = super::candidate_handle(module);
    // Lowering has refused delayed wheels and measures other than white-road ones; what is
    // left is size.
    let route = fast::FastRoute::new(base, search, &measures, candidate).ok_or_else(|| {
        fail(
            format!("the vehicle's transfer functions for these {} measures cannot be found", measures.len()),
            "take at most 16 measures, on a vehicle with at most 16 outputs per road side",
        )
    })?;
    // Units: s = ω₀σ with ω₀ a power of two near the car's modes, Q = (K/ω₀)·q(σ).
    let poles = mechnet_eval::poles(&base.model)
        .map_err(|e| fail(e.to_string(), "the vehicle with its own strut must have poles f64 can find"))?;
    let sizes: Vec<f64> = poles.iter().map(|p| p.re.hypot(p.im)).filter(|&r| r > 0.0).collect();
    let middle =
        (sizes.iter().fold(f64::INFINITY, |a, &b| a.min(b)) * sizes.iter().fold(0.0f64, |a, &b| a.max(b))).sqrt();
    let omega = 2f64.powi(middle.log2().round() as i32);
    let units = Units { stiffness, omega };
    // Points compared by their measures alone: feasible first, then the objective.
    let ranking = mechnet_optimize::Problem { lower: vec![], upper: vec![], limits: limits.clone() };
    let mut out: Vec<PassiveOptimum> = Vec::new();
    let mut best_below: Option<(Form, Vec<f64>)> = None;
    for degree in 1..=max_degree {
        // Q₁ of degree − 1 states without B, or degree − 2 with it.
        let mut best: Option<(Form, Vec<f64>, Vec<f64>, bool)> = None;
        let mut evaluations = 0;
        for with_inerter in [false, true] {
            let Some(states) = degree.checked_sub(1 + usize::from(with_inerter)) else { continue };
            let form = Form { family: PositiveRealFamily::new(states), with_inerter };
            // Starts: the degree below's optimum embedded (so no degree is worse), the same
            // with its new state coupled a little (a decoupled state is a saddle: Q moves
            // with the product of its couplings), and the centre.
            let embedded = best_below.as_ref().and_then(|(below, x)| form.embed(below, x));
            let mut starts = vec![vec![0.5; form.parameters()]];
            if let Some(p) = embedded {
                let nudged: Vec<f64> = p.iter().map(|&x| if x == 0.0 { 0.25 } else { x }).collect();
                starts.push(p);
                starts.push(nudged);
            }
            for start in &starts {
                let Some(o) = optimise(&route, search, &limits, &form, &units, start) else {
                    continue;
                };
                evaluations += o.evaluations;
                if best.as_ref().is_none_or(|(_, _, b, _)| ranking.better(&o.values, b)) {
                    best = Some((form, o.x, o.values, o.at_edge));
                }
            }
        }
        let Some((form, x, values, limited_by_range)) = best else {
            let why = "no point of the class has every measure (the car is not stable with any)".to_owned();
            return Ok(Ladder { optima: out, stopped: Some((degree, why)) });
        };
        let x = simplified(&route, &ranking, &form, &units, x, values);
        let optimum = match realise(module, search, &measures, &ranking, &form, &units, &x, degree) {
            Ok(o) => PassiveOptimum { evaluations, limited_by_range, ..o },
            Err(Unrealised::Bug(d)) => return Err(d),
            Err(Unrealised::Unmeasured(why)) => return Ok(Ladder { optima: out, stopped: Some((degree, why)) }),
        };
        on_each(&optimum);
        out.push(optimum);
        best_below = Some((form, x));
    }
    Ok(Ladder { optima: out, stopped: None })
}

/// The search's units: the static stiffness K and the frequency ω₀, a power of two.
struct Units {
    stiffness: f64,
    omega: f64,
}

/// A point's form: Q₁'s family, and whether B·s is added.
#[derive(Clone, Copy)]
struct Form {
    family: PositiveRealFamily,
    with_inerter: bool,
}

impl Form {
    fn parameters(&self) -> usize {
        self.family.parameters() + usize::from(self.with_inerter)
    }

    /// Q = K/s + B·s + Q₁ = N/D at point `p`, ascending, in any field: Q₁(s) = (K/ω₀)·q₁(s/ω₀)
    /// and B = (K/ω₀²)·b², so that the parameters are of order one.
    fn admittance<T: Scalar>(&self, p: &[T], units: &Units, exact: &dyn Fn(f64) -> T) -> (Vec<T>, Vec<T>) {
        let k = exact(units.stiffness);
        let omega = exact(units.omega);
        let q0 = k.clone() / omega.clone();
        let n_family = self.family.parameters();
        let (num, den) = self.family.admittance(&p[..n_family]);
        // q₁(s/ω₀) = Σ nᵢ (s/ω₀)ⁱ / Σ dᵢ (s/ω₀)ⁱ.
        let mut power = T::one();
        let (mut n1, mut d1) = (Vec::new(), Vec::new());
        for (a, b) in num.iter().zip(&den) {
            n1.push(q0.clone() * a.clone() * power.clone());
            d1.push(b.clone() * power.clone());
            power = power / omega.clone();
        }
        let b = if self.with_inerter {
            let x = p[n_family].clone();
            q0.clone() / omega.clone() * x.clone() * x
        } else {
            T::zero()
        };
        // N = K·D₁ + B·s²·D₁ + s·N₁, D = s·D₁.
        let len = d1.len() + 2;
        let mut n = vec![T::zero(); len];
        for (i, di) in d1.iter().enumerate() {
            n[i] += k.clone() * di.clone();
            n[i + 2] += b.clone() * di.clone();
        }
        for (i, ni) in n1.iter().enumerate() {
            n[i + 1] += ni.clone();
        }
        while n.len() > 1 && n.last().is_some_and(Zero::is_zero) {
            n.pop();
        }
        let mut d = vec![T::zero()];
        d.extend(d1);
        (n, d)
    }

    /// Point `x` of `below` as a point of this form with the same Q, when there is one
    /// (the same states or one more, and B kept if it had one): the extra state decoupled
    /// (L's new row 0 but its diagonal, 1; S's and v's new entries 0 — a state neither driven
    /// nor seen), B = 0 when it had none.
    fn embed(&self, below: &Form, x: &[f64]) -> Option<Vec<f64>> {
        let (n_from, n_to) = (below.family.parameters(), self.family.parameters());
        let (from_states, to_states) = (below.family.states(), self.family.states());
        if (below.with_inerter && !self.with_inerter) || !(from_states == to_states || from_states + 1 == to_states) {
            return None;
        }
        let mut p = vec![0.0; self.parameters()];
        if to_states == from_states {
            p[..n_from].copy_from_slice(&x[..n_from]);
        } else {
            // L's rows: the old state rows, a new state row (0 … 0, 1 on its diagonal), then the
            // old last row (d's) with a 0 in the new column. S: the old entries, then 0 for the
            // new column. v: the old, then 0.
            let (m_from, m_to) = (from_states + 1, to_states + 1);
            let mut l_from = vec![0.0; m_from * m_from];
            let mut at = 0;
            for i in 0..m_from {
                for j in 0..=i {
                    l_from[i * m_from + j] = x[at];
                    at += 1;
                }
            }
            let row_map = |i: usize| if i < from_states { i } else { i + 1 };
            let mut l_to = vec![0.0; m_to * m_to];
            for i in 0..m_from {
                for j in 0..=i {
                    l_to[row_map(i) * m_to + row_map(j)] = l_from[i * m_from + j];
                }
            }
            l_to[from_states * m_to + from_states] = 1.0;
            let mut out = 0;
            for i in 0..m_to {
                for j in 0..=i {
                    p[out] = l_to[i * m_to + j];
                    out += 1;
                }
            }
            let skew_from = from_states * from_states.saturating_sub(1) / 2;
            // S by rows (i < j): old rows gain a 0 at the new column's end.
            let mut k = at;
            for i in 0..to_states {
                for j in i + 1..to_states {
                    p[out] = if j < from_states { x[k] } else { 0.0 };
                    if j < from_states {
                        k += 1;
                    }
                    out += 1;
                }
            }
            debug_assert_eq!(k, at + skew_from);
            for i in 0..to_states {
                p[out] = if i < from_states { x[k + i] } else { 0.0 };
                out += 1;
            }
        }
        if below.with_inerter {
            p[n_to] = x[n_from];
        }
        Some(p)
    }
}

/// A form's optimum: its point, its steering values, the evaluations it took, and whether it
/// still presses against the widest range.
struct Optimum {
    x: Vec<f64>,
    values: Vec<f64>,
    evaluations: usize,
    at_edge: bool,
}

/// SLSQP from `start` and the search's other starts over the form's parameters (each in
/// −[`BOX`] .. [`BOX`], widened 4× from the optimum while it presses against the range), on
/// the fast route.
fn optimise(
    route: &fast::FastRoute,
    search: &Search,
    limits: &[(Option<f64>, Option<f64>)],
    form: &Form,
    units: &Units,
    start: &[f64],
) -> Option<Optimum> {
    let n = form.parameters();
    let mut evaluate = |x: &[f64]| -> Result<mechnet_optimize::Differentiated, mechnet_eval::RmsError> {
        let p: Vec<Dual<DIRECTIONS>> = x.iter().enumerate().map(|(i, &v)| Dual::variable(v, i, 1.0)).collect();
        let (num, den) = form.admittance(&p, units, &|v| Dual::constant(v));
        let mut out = vec![Dual::<DIRECTIONS>::zero(); route.len()];
        route.measures((&num, &den), &mut out)?;
        Ok(mechnet_optimize::Differentiated {
            values: out.iter().map(|m| m.value).collect(),
            gradients: out.iter().map(|m| m.derivatives[..n].to_vec()).collect(),
        })
    };
    let options = mechnet_optimize::GradientOptions {
        starts: search.starts,
        seed: search.seed,
        evaluations_per_start: 60 * (1 + n),
        tolerance: 1e-10,
    };
    let mut bound = BOX;
    let mut from: Vec<f64> = start.iter().map(|x| x.clamp(-bound, bound)).collect();
    let mut evaluations = 0;
    for widening in 0..=WIDENINGS {
        let problem =
            mechnet_optimize::Problem { lower: vec![-bound; n], upper: vec![bound; n], limits: limits.to_vec() };
        let outcome = mechnet_optimize::gradient(&problem, &from, &mut evaluate, &options).ok()?;
        evaluations += outcome.evaluations;
        let at_edge = outcome.best.x.iter().any(|x| x.abs() >= bound * (1.0 - 1e-9));
        if !at_edge || widening == WIDENINGS {
            return Some(Optimum { x: outcome.best.x, values: outcome.best.values, evaluations, at_edge });
        }
        from = outcome.best.x;
        bound *= 4.0;
    }
    None
}

/// Parameters smaller than this (of order one) are tried at zero by [`simplified`].
const NEGLIGIBLE: f64 = 1e-3;

/// `x` with each negligible parameter set to zero, smallest first, where the point does not
/// get worse — the objective by no more than 10⁻¹² of itself, the limits' violation not at
/// all — and Q₁ gains no pole at s = 0 (which would change the static stiffness): an optimum
/// on the edge of the class, a parameter the optimiser drove towards zero (at degree 2 here,
/// Q(∞) of 10⁻¹² N·s/m, a damper in parallel), then has the zero it tends to, and its
/// realisation no element for it. Every point of the family is positive-real, so no zero can
/// leave the class. A vestige that is no single parameter (a minimum of Re Q(jω) just above
/// zero, which the synthesis extracts as a parallel damper) is left as it is.
fn simplified(
    route: &fast::FastRoute,
    ranking: &mechnet_optimize::Problem,
    form: &Form,
    units: &Units,
    mut x: Vec<f64>,
    mut values: Vec<f64>,
) -> Vec<f64> {
    let measured = |x: &[f64]| -> Option<Vec<f64>> {
        let p: Vec<Dual<1>> = x.iter().map(|&v| Dual::constant(v)).collect();
        let (num, den) = form.admittance(&p, units, &|v| Dual::constant(v));
        // A zero that leaves Q₁ a pole at s = 0 (D = s·D₁ with D₁(0) = 0) would add to the
        // static stiffness: refused.
        if den.get(1).is_none_or(|d| d.value == 0.0) {
            return None;
        }
        let mut out = vec![Dual::<1>::zero(); route.len()];
        route.measures((&num, &den), &mut out).ok()?;
        Some(out.iter().map(|m| m.value).collect())
    };
    let mut order: Vec<usize> = (0..x.len()).filter(|&i| x[i] != 0.0 && x[i].abs() < NEGLIGIBLE).collect();
    order.sort_by(|&a, &b| x[a].abs().total_cmp(&x[b].abs()));
    for i in order {
        let mut y = x.clone();
        y[i] = 0.0;
        let Some(v) = measured(&y) else { continue };
        let close = v[0] <= values[0] + 1e-12 * values[0].abs();
        let keep = match (ranking.feasible(&v), ranking.feasible(&values)) {
            (true, false) => true,
            (false, true) => false,
            (true, true) => close,
            (false, false) => close && ranking.violation(&v) <= ranking.violation(&values),
        };
        if keep {
            (x, values) = (y, v);
        }
    }
    x
}

/// The optimum at `x` made exact, checked, realised and measured on the exact model.
#[allow(clippy::too_many_arguments)]
fn realise(
    module: &Module,
    search: &Search,
    measures: &[&mechnet_network::Measure],
    ranking: &mechnet_optimize::Problem,
    form: &Form,
    units: &Units,
    x: &[f64],
    degree_limit: usize,
) -> Result<PassiveOptimum, Unrealised> {
    let bug = |why: String| {
        Unrealised::Bug(
            Diagnostic::new(Code::BadRequest, format!("search `{}`: {why}", search.name), search.span, "this search")
                .with_help("report it with the file: the search's optimum is positive-real by construction"),
        )
    };
    let unmeasured = |what: &str, why: String| Unrealised::Unmeasured(format!("{what}: {why}"));
    let exact = |v: f64| BigRational::from_float(v).unwrap_or_else(BigRational::zero);
    let p: Vec<BigRational> = x.iter().map(|&v| exact(v)).collect();
    let (num, den) = form.admittance(&p, units, &exact);
    let q = RationalFn::from_rational_coefficients(&num, &den)
        .ok_or_else(|| bug("the optimum's admittance has no denominator".into()))?;
    let positive_real = mechnet_eval::positive_real(&q).positive_real;
    let degree = mechnet_synth::mcmillan_degree(&q);
    if !positive_real || degree > degree_limit {
        return Err(bug(format!(
            "the optimum is not a positive-real admittance of degree ≤ {degree_limit}: a bug in mechnet"
        )));
    }
    // Q₁ may have a pole at 0 of its own, which adds to K: the static stiffness must still be
    // the one required.
    let static_stiffness =
        q.static_stiffness().map_or(f64::INFINITY, |k| mechnet_algebra::display::f64_from_rational(&k));
    if let Some((target, tolerance)) = search.static_stiffness
        && (static_stiffness - target).abs() > tolerance + 1e-12 * target
    {
        return Err(bug(format!(
            "the best positive-real strut of degree {degree_limit} has a static stiffness of {static_stiffness} N/m, not \
             the {target} N/m required: a pole of its own at s = 0"
        )));
    }
    let synthesis = mechnet_synth::synthesize(&q, mechnet_synth::Topology::Any)
        .map_err(|e| unmeasured("its optimum cannot be realised", e.to_string()))?;
    let name = format!("{}_degree_{degree_limit}", search.name);
    let (realisation, admittance) = crate::synthesis::realisation(&synthesis, &name, &q)
        .map_err(|d| unmeasured("its optimum cannot be realised", d.message))?;
    let strut = crate::Strut { network: super::candidate_handle(module), name: name.clone(), admittance };
    let base = &module[search.vehicle];
    let vehicle = Module::with_strut(base, &base.vehicle.name, strut)
        .map_err(|e| unmeasured("its realised optimum gives the car no model", e.to_string()))?;
    let values = crate::measure::measure_values(measures, search.settings, &module.roads, &vehicle)
        .map_err(|e| unmeasured("its realised optimum cannot be measured on the exact model", e.to_string()))?;
    let feasible = ranking.feasible(&values);
    Ok(PassiveOptimum {
        degree_limit,
        degree,
        admittance: q,
        positive_real,
        realisation,
        values,
        feasible,
        evaluations: 0,
        limited_by_range: false,
    })
}

/// Why a degree's optimum was not reported.
enum Unrealised {
    /// An invariant broke (the optimum not positive-real, of too high a degree, of another
    /// static stiffness): a bug, which ends the search.
    Bug(Diagnostic),
    /// Its realisation could not be found or measured (f64 cannot solve the realised car's
    /// Lyapunov equation, say): the ladder stops there, the degrees below kept.
    Unmeasured(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On Smith & Wang's car (the bundled search): each degree's best is positive-real, of
    /// at most that degree, realised, feasible, no worse than the degree below, and a bound on
    /// the layouts of that degree — the optimally damped spring | damper (degree 1, J1
    /// 1.759967) and k | ((k₂ | c) -- b) (degree 3, J1 1.548016); its J1 and J3 are the
    /// frequency-domain integrals'.
    #[test]
    fn each_degree_bounds_the_layouts_of_that_degree() {
        let module = crate::compile(include_str!("../../../../networks/search.mnet"), &Default::default()).unwrap();
        let ladder = best_positive_real(&module, &module.searches[0], 3).unwrap();
        assert!(ladder.stopped.is_none());
        let optima = ladder.optima;
        let j1: Vec<f64> = optima.iter().map(|o| o.values[0]).collect();
        for o in &optima {
            assert!(o.positive_real && o.degree <= o.degree_limit && o.feasible, "{o:?}");
        }
        assert!(j1[0] <= 1.759967 * (1.0 + 1e-6), "{j1:?}");
        assert!(j1[1] <= j1[0] * (1.0 + 1e-9) && j1[2] <= j1[1] * (1.0 + 1e-9), "{j1:?}");
        assert!(j1[2] <= 1.548016 * (1.0 + 1e-6), "{j1:?}");
        // J1 and J3 again, by the frequency-domain integral of the two-mass equations with
        // the optimum's Q(jω): zs/zr = kt·q / (ms s²(mu s² + kt) + q((ms + mu)s² + kt)),
        // q = s·Q, and zu/zr = (zs/zr)(ms s² + q)/q.
        let (ms, mu, kt) = (250.0, 35.0, 150e3);
        let settings = module.searches[0].settings;
        let scale = mechnet_eval::white_road_scale(settings.roughness, settings.speed);
        for o in &optima {
            let (mut j1, mut j3) = (0.0, 0.0);
            // ∫₀^∞ f dω on a log grid, ω from 10⁻² to 10⁵ rad/s, by the trapezoidal rule in ln ω.
            let steps = 200_000;
            let (lo, hi) = (1e-2f64.ln(), 1e5f64.ln());
            let h = (hi - lo) / steps as f64;
            for i in 0..=steps {
                let omega = (lo + h * i as f64).exp();
                let s = num_complex::Complex64::new(0.0, omega);
                let q = s * o.admittance.eval(s);
                let zs = kt * q / (ms * s * s * (mu * s * s + kt) + q * ((ms + mu) * s * s + kt));
                let zu = zs * (ms * s * s + q) / q;
                let weight = if i == 0 || i == steps { 0.5 } else { 1.0 } * h * omega;
                j1 += weight * (s * zs).norm_sqr();
                j3 += weight * (kt * (zu - 1.0) / s).norm_sqr();
            }
            // The tyre's tail beyond the grid: |kt(zu/zr − 1)/s|² → kt²/ω², whose integral is kt²/ω.
            j3 += kt * kt / hi.exp();
            let (j1, j3) = (scale * (j1 / std::f64::consts::PI).sqrt(), scale * (j3 / std::f64::consts::PI).sqrt());
            assert!((j1 - o.values[0]).abs() < 1e-5 * j1, "J1 {} against the integral's {j1}", o.values[0]);
            assert!((j3 - o.values[1]).abs() < 1e-5 * j3, "J3 {} against the integral's {j3}", o.values[1]);
        }
    }
}
