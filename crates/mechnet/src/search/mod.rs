//! Topology search (`search NAME { … }`): every series-parallel network within the element
//! limits, pruned, each candidate's values optimised on the true model, ranked; sharded
//! runs merge into the same ranking. docs/search.md describes the method.

mod fast;
pub mod passive;
pub mod topology;

use std::time::Instant;

use mechnet_algebra::Dual;
use mechnet_network::{ElementLimits, MAX_SEARCH_ELEMENTS, Measure, Search, SearchSpace};
use mechnet_optimize::{DirectOptions, Problem};
use mechnet_syntax::{Code, Diagnostic};
use num_traits::Zero;
use serde::{Deserialize, Serialize};

use crate::{CompiledVehicle, Module};
use topology::{Kind, Shape};

/// Called after each candidate: candidates done, candidates in all, the best feasible
/// objective so far (`None` before the first).
pub type Progress = std::sync::Arc<dyn Fn(usize, usize, Option<f64>) + Send + Sync>;

/// What to run.
#[derive(Clone, Default)]
pub struct SearchOptions {
    /// The searches to run (all when empty).
    pub searches: Vec<String>,
    /// Worker threads (`None`: one per core). Results do not depend on it.
    pub threads: Option<usize>,
    /// `(i, n)`, 1-based: evaluate only the candidates whose index is `i − 1` modulo `n`.
    pub shard: Option<(usize, usize)>,
    /// Count the networks and candidates only, optimising none (to size a sharded run).
    pub count_only: bool,
    /// Told of each candidate done (a progress bar); the results do not depend on it.
    pub progress: Option<Progress>,
}

impl std::fmt::Debug for SearchOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SearchOptions")
            .field("searches", &self.searches)
            .field("threads", &self.threads)
            .field("shard", &self.shard)
            .field("count_only", &self.count_only)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// `{"schema": "mechnet/1", "searches": [...]}`, what `mechnet search --json` prints.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
pub struct SearchReport {
    /// `"mechnet/1"`.
    pub schema: String,
    /// Each search run.
    pub searches: Vec<SearchResult>,
}

/// One search's result (or one shard's).
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct SearchResult {
    /// The search's name.
    pub name: String,
    /// The vehicle whose strut is replaced.
    pub vehicle: String,
    /// Networks within the element limits, each once (a positive-real search: its degrees).
    pub enumerated: usize,
    /// Those left after pruning (a positive-real search: the forms of its degrees, each
    /// with or without an inerter in parallel).
    pub candidates: usize,
    /// Candidates evaluated here (all, or this shard's).
    pub evaluated: usize,
    /// Those with values meeting every constraint (a positive-real search: its degrees).
    pub feasible: usize,
    /// Model evaluations in all.
    pub evaluations: usize,
    /// Wall time, s (shards merged: their sum).
    pub seconds: f64,
    /// How many of the best are reported.
    pub keep: usize,
    /// What identifies the search run: a hash of the lowered search and of every value it
    /// reads (the vehicle, the limits, the baseline), so shards of different searches never
    /// merge. Empty in a result written before it existed, which `merge` refuses.
    #[serde(default)]
    pub identity: String,
    /// The shards merged into this result, `[i, n]` each (empty: an unsharded run).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shards: Vec<[usize; 2]>,
    /// The objective, as written.
    pub objective: String,
    /// The objective of the vehicle with its own strut.
    pub baseline: f64,
    /// The best feasible candidates, best first (ties by network text).
    pub ranking: Vec<Ranked>,
    /// The objective against the first constraint's measure: the candidates no other beats on
    /// both (feasible or not), by objective; empty without constraints.
    pub pareto: Vec<ParetoPoint>,
    /// The first constraint's measure, the Pareto front's second axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto_measure: Option<String>,
    /// A layout search's best feasible candidate of each McMillan degree, by degree (a
    /// sharded run's: its shard's).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub by_degree: Vec<LayoutPoint>,
    /// A positive-real search's N (`admittance = positive_real(degree <= N)`); absent for a
    /// layout search.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_degree: Option<usize>,
    /// A positive-real search's best strut of each degree 1 ..= N, in order (up to the
    /// degree it stopped at, if it did).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub degrees: Vec<DegreeOptimum>,
    /// The degree a positive-real search stopped at, and why.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stopped: Option<Stopped>,
    /// For a positive-real search, the file's first layout search on the same vehicle,
    /// objective, limits, static stiffness and settings (run for the comparison when not
    /// asked for): its best layouts, which each degree's gap is measured against.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layouts: Option<LayoutComparison>,
}

impl SearchResult {
    /// Whether the search found a strut meeting every constraint.
    pub fn found(&self) -> bool {
        !self.ranking.is_empty() || self.degrees.iter().any(|d| d.feasible)
    }
}

/// The best positive-real strut of one degree, its measures those of its realisation.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct DegreeOptimum {
    /// The most McMillan degree it was allowed.
    pub degree_limit: usize,
    /// Its McMillan degree (lower when the degree gains nothing).
    pub degree: usize,
    /// Q(s) as found (the optimiser's values taken exactly).
    pub admittance: crate::report::Coefficients,
    /// Whether Q(s) is positive-real, decided exactly (always: the search stays in the class).
    pub positive_real: bool,
    /// The network realising Q(s), proven by compiling its text again.
    pub realisation: crate::synthesis::Realisation,
    /// The objective, on the realised network's exact model.
    pub objective: f64,
    /// Each constraint's measure there.
    pub constraints: Vec<ConstraintValue>,
    /// Whether every constraint holds.
    pub feasible: bool,
    /// (baseline − objective) / baseline × 100.
    pub improvement_percent: f64,
    /// (best layout's objective − objective) / best layout's × 100, when a layout search is
    /// compared: how much any passive strut of this degree improves on the best layout.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gap_percent: Option<f64>,
    /// The same against the best layout of degree at most this one among those compared,
    /// when there is one: the bound's own question.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degree_gap_percent: Option<f64>,
    /// Model evaluations its optimisation took.
    pub evaluations: usize,
    /// Whether the optimum presses against the parameters' widest range: the best point
    /// within it, not a bound (no gap is given).
    #[serde(default)]
    pub limited_by_range: bool,
}

/// Where a positive-real search stopped, and why: the degree whose optimum could not be
/// realised or measured (the degrees below are reported).
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct Stopped {
    /// The degree.
    pub degree: usize,
    /// Why.
    pub reason: String,
}

/// A layout search's best, beside a positive-real search's bounds.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct LayoutComparison {
    /// The layout search.
    pub search: String,
    /// Its best layout.
    pub best: LayoutPoint,
    /// Its best layout of each McMillan degree, by degree.
    pub by_degree: Vec<LayoutPoint>,
    /// Whether it was run for this comparison alone (not asked for), and then its wall
    /// time, s, which the positive-real search's `seconds` leaves out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub run_for_comparison: Option<f64>,
}

/// A ranked layout, by its degree.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct LayoutPoint {
    /// The McMillan degree of its admittance.
    pub degree: usize,
    /// The network with its values.
    pub network: String,
    /// The objective.
    pub objective: f64,
}

/// A candidate in the ranking.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct Ranked {
    /// 1 for the best.
    pub rank: usize,
    /// The network as a `.mnet` expression with its optimal values as literals (SI units).
    pub network: String,
    /// The shape alone, e.g. `spring | (damper -- inerter)`.
    pub shape: String,
    /// Each element's optimal value, in the order of `network`.
    pub values: Vec<ElementValue>,
    /// The objective there.
    pub objective: f64,
    /// Each constraint's measure there.
    pub constraints: Vec<ConstraintValue>,
    /// (baseline − objective) / baseline × 100.
    pub improvement_percent: f64,
    /// Model evaluations its optimisation took.
    pub evaluations: usize,
    /// The McMillan degree of its admittance (absent in results written before it was).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degree: Option<usize>,
}

/// An element's value.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct ElementValue {
    /// `spring`, `damper` or `inerter`.
    pub element: String,
    /// SI.
    pub value: f64,
    /// Its SI unit.
    pub unit: String,
}

/// A constraint's measure at a candidate's optimum.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct ConstraintValue {
    /// The constraint, with its limits in SI (`J3 <= 612.3`).
    pub text: String,
    /// The measure's value.
    pub value: f64,
}

/// A point of the Pareto front.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema, PartialEq)]
pub struct ParetoPoint {
    /// The network with its values.
    pub network: String,
    /// The objective.
    pub objective: f64,
    /// The first constraint's measure.
    pub measure: f64,
    /// Whether the candidate meets every constraint.
    pub feasible: bool,
}

/// The networks a layout search within `l` enumerates, and the candidates left after pruning
/// (sorted: the order shards split).
pub fn candidates(l: ElementLimits) -> (usize, Vec<Shape>) {
    let all = topology::shapes_within([l.spring, l.damper, l.inerter], l.total);
    let enumerated = all.len();
    let kept = all.into_iter().filter(|s| !s.has_like_pair() && s.has_spring_path()).collect();
    (enumerated, kept)
}

/// Checks a search against its vehicles at compile time: its measures exist on the vehicle
/// (and on each vehicle a relative limit names).
pub(crate) fn validate(search: &Search, vehicles: &[CompiledVehicle], roads: &[crate::Road]) -> Vec<Diagnostic> {
    let v = &vehicles[search.vehicle.index()];
    let measures: Vec<&Measure> =
        std::iter::once(&search.objective).chain(search.constraints.iter().map(|c| &c.constraint.measure)).collect();
    let step = (search.span, "this search's step");
    let mut out = crate::measure::check_measures(&measures, v, roads, search.settings.dt, step);
    for (other, measure) in search.constraints.iter().filter_map(|c| c.relative_to.as_ref()) {
        out.extend(crate::measure::check_measures(
            &[measure],
            &vehicles[other.index()],
            roads,
            search.settings.dt,
            step,
        ));
    }
    out
}

/// Runs the module's searches (or those asked for).
pub(crate) fn search(module: &Module, options: &SearchOptions) -> Result<SearchReport, Diagnostic> {
    for wanted in &options.searches {
        if !module.searches.iter().any(|s| &s.name == wanted) {
            let declared = module.searches.iter().map(|s| s.name.as_str());
            return Err(crate::not_declared(("search", "searches"), wanted, declared));
        }
    }
    if module.searches.is_empty() {
        return Err(Diagnostic::unlocated(Code::BadRequest, "the file declares no `search`").with_help(
            "declare one: `search NAME { vehicle = …, elements = …, values = …, minimize = … }` (docs/search.md)",
        ));
    }
    if let Some((i, n)) = options.shard
        && !(n >= 1 && (1..=n).contains(&i))
    {
        return Err(Diagnostic::unlocated(Code::BadRequest, format!("no shard {i} of {n}"))
            .with_help("ask for shard i of n with 1 ≤ i ≤ n"));
    }
    let pool = thread_pool(options.threads)?;
    let chosen: Vec<&Search> =
        module.searches.iter().filter(|s| options.searches.is_empty() || options.searches.contains(&s.name)).collect();
    let mut searches = Vec::new();
    for s in &chosen {
        searches.push(pool.install(|| run(module, s, options))?);
    }
    // Each positive-real search beside a layout search that asks the same question: one run
    // with it if there is one, else the file's first, run for the comparison alone.
    let is_layouts = |s: &Search| matches!(s.space, SearchSpace::Layouts { .. });
    for i in 0..chosen.len() {
        if is_layouts(chosen[i]) || options.count_only {
            continue;
        }
        let asked = (0..chosen.len()).find(|&j| is_layouts(chosen[j]) && chosen[i].asks_the_same_as(chosen[j]));
        let comparison = match asked {
            Some(j) => layout_comparison(&searches[j], None),
            None => {
                let Some(layout) = module.searches.iter().find(|l| is_layouts(l) && chosen[i].asks_the_same_as(l))
                else {
                    continue;
                };
                let quiet = SearchOptions { progress: None, ..options.clone() };
                let result = pool.install(|| run(module, layout, &quiet))?;
                layout_comparison(&result, Some(result.seconds))
            }
        };
        if let Some(comparison) = comparison {
            compare(&mut searches[i], comparison);
        }
    }
    Ok(SearchReport { schema: crate::JSON_SCHEMA.to_owned(), searches })
}

/// A layout search's best layout and its best of each degree, `seconds` when it was run for
/// the comparison alone.
fn layout_comparison(result: &SearchResult, seconds: Option<f64>) -> Option<LayoutComparison> {
    let first = result.ranking.first()?;
    let best = LayoutPoint { degree: first.degree?, network: first.network.clone(), objective: first.objective };
    Some(LayoutComparison {
        search: result.name.clone(),
        best,
        by_degree: result.by_degree.clone(),
        run_for_comparison: seconds,
    })
}

/// Each degree's gaps to the layouts compared: to the best layout, and to the best of degree
/// at most its own; none for a degree whose optimum is limited by the parameters' range.
fn compare(result: &mut SearchResult, layouts: LayoutComparison) {
    let gap = |layout: f64, bound: f64| (layout - bound) / layout * 100.0;
    for d in result.degrees.iter_mut().filter(|d| !d.limited_by_range) {
        d.gap_percent = Some(gap(layouts.best.objective, d.objective));
        let below = layouts.by_degree.iter().filter(|p| p.degree <= d.degree_limit).map(|p| p.objective);
        d.degree_gap_percent = below.reduce(f64::min).map(|l| gap(l, d.objective));
    }
    result.layouts = Some(layouts);
}

/// The best of each degree among `points`, by degree.
fn best_by_degree(points: impl IntoIterator<Item = LayoutPoint>) -> Vec<LayoutPoint> {
    let mut best: Vec<LayoutPoint> = Vec::new();
    for p in points {
        match best.iter_mut().find(|q| q.degree == p.degree) {
            Some(q) if (p.objective, &p.network) < (q.objective, &q.network) => *q = p,
            Some(_) => {}
            None => best.push(p),
        }
    }
    best.sort_by_key(|p| p.degree);
    best
}

/// Most worker threads a search or a sweep starts, whatever is asked: more than cores gain
/// nothing, and a huge count would only exhaust the process.
pub const MAX_THREADS: usize = 256;

/// A pool of `threads` workers (`None`: one per core; at most [`MAX_THREADS`]), for searches
/// and sweeps.
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Diagnostic> {
    let threads = threads.map_or(0, |n| n.min(MAX_THREADS));
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| {
        Diagnostic::unlocated(Code::BadRequest, format!("cannot start the worker threads: {e}"))
            .with_help("ask for fewer threads")
    })
}

/// Why merging shard results failed.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// The results are of different searches or files.
    #[error("the results are not shards of one search: {0}")]
    Mismatch(String),
    /// A shard is missing or given twice.
    #[error("{0}")]
    Shards(String),
    /// A text is not a search result of this version.
    #[error("not a `mechnet search --json` result of schema mechnet/1: {0}")]
    Json(String),
}

impl SearchReport {
    /// A result as `mechnet search --json` printed it, its numbers read back exactly (so that
    /// merged shards rank bit for bit as an unsharded run).
    pub fn from_json(text: &str) -> Result<SearchReport, MergeError> {
        let report: SearchReport = serde_json::from_str(text).map_err(|e| MergeError::Json(e.to_string()))?;
        if report.schema != crate::JSON_SCHEMA {
            return Err(MergeError::Json(format!("its schema is `{}`", report.schema)));
        }
        Ok(report)
    }
}

/// Merges shard results (each a [`SearchReport`] of `--shard I/N` runs) into the result an
/// unsharded run gives: the same ranking and Pareto front, counts summed.
pub fn merge(reports: &[SearchReport]) -> Result<SearchReport, MergeError> {
    let mut by_name: Vec<(String, Vec<&SearchResult>)> = Vec::new();
    for r in reports.iter().flat_map(|r| &r.searches) {
        match by_name.iter_mut().find(|(n, _)| *n == r.name) {
            Some((_, list)) => list.push(r),
            None => by_name.push((r.name.clone(), vec![r])),
        }
    }
    let mut searches = Vec::new();
    for (name, parts) in by_name {
        let first = parts[0];
        let same = |p: &&SearchResult| {
            p.identity == first.identity
                && p.vehicle == first.vehicle
                && p.enumerated == first.enumerated
                && p.candidates == first.candidates
                && p.keep == first.keep
                && p.objective == first.objective
                && p.baseline.to_bits() == first.baseline.to_bits()
                && p.pareto_measure == first.pareto_measure
        };
        if parts.iter().any(|p| p.max_degree.is_some()) {
            return Err(MergeError::Mismatch(format!(
                "search `{name}` is over positive-real admittances, which is never sharded: its result is whole as it is"
            )));
        }
        if parts.iter().any(|p| p.identity.is_empty()) {
            return Err(MergeError::Mismatch(format!(
                "search `{name}`: a result without the identity of its search (written by an earlier mechnet); run its shards again"
            )));
        }
        if !parts.iter().all(same) {
            return Err(MergeError::Mismatch(format!("search `{name}` differs between the results")));
        }
        let mut shards: Vec<[usize; 2]> = parts.iter().flat_map(|p| p.shards.iter().copied()).collect();
        shards.sort_unstable();
        let n = shards.first().map_or(0, |s| s[1]);
        let complete = n > 0 && shards.len() == n && shards.iter().enumerate().all(|(k, s)| *s == [k + 1, n]);
        if !complete {
            return Err(MergeError::Shards(format!(
                "search `{name}`: the shards given are {shards:?}; merge needs each of 1/N … N/N once"
            )));
        }
        let ranked: Vec<Ranked> = parts.iter().flat_map(|p| p.ranking.iter().cloned()).collect();
        let pareto: Vec<ParetoPoint> = parts.iter().flat_map(|p| p.pareto.iter().cloned()).collect();
        searches.push(SearchResult {
            name,
            identity: first.identity.clone(),
            vehicle: first.vehicle.clone(),
            enumerated: first.enumerated,
            candidates: first.candidates,
            evaluated: parts.iter().map(|p| p.evaluated).sum(),
            feasible: parts.iter().map(|p| p.feasible).sum(),
            evaluations: parts.iter().map(|p| p.evaluations).sum(),
            seconds: parts.iter().map(|p| p.seconds).sum(),
            keep: first.keep,
            shards: Vec::new(),
            objective: first.objective.clone(),
            baseline: first.baseline,
            ranking: rank(ranked, first.keep),
            pareto: front(pareto),
            pareto_measure: first.pareto_measure.clone(),
            by_degree: best_by_degree(parts.iter().flat_map(|p| p.by_degree.iter().cloned())),
            max_degree: None,
            degrees: Vec::new(),
            stopped: None,
            layouts: None,
        });
    }
    Ok(SearchReport { schema: crate::JSON_SCHEMA.to_owned(), searches })
}

/// The best `keep` of `ranked`, by objective then network text, numbered from 1.
fn rank(mut ranked: Vec<Ranked>, keep: usize) -> Vec<Ranked> {
    ranked.sort_by(ranking_order);
    ranked.truncate(keep);
    for (k, r) in ranked.iter_mut().enumerate() {
        r.rank = k + 1;
    }
    ranked
}

/// The ranking's order: by objective, then network text.
fn ranking_order(a: &Ranked, b: &Ranked) -> std::cmp::Ordering {
    a.objective.total_cmp(&b.objective).then_with(|| a.network.cmp(&b.network))
}

/// The points no other point beats in both coordinates (lower is better), by objective.
fn front(mut points: Vec<ParetoPoint>) -> Vec<ParetoPoint> {
    points.sort_by(|a, b| {
        a.objective
            .total_cmp(&b.objective)
            .then(a.measure.total_cmp(&b.measure))
            .then_with(|| a.network.cmp(&b.network))
    });
    let mut out: Vec<ParetoPoint> = Vec::new();
    for p in points {
        if out.last().is_none_or(|last| p.measure < last.measure) {
            out.push(p);
        }
    }
    out
}

/// A number to 6 significant digits, for text.
fn shown(v: f64) -> String {
    mechnet_algebra::display::significant(v, 6)
}

/// One candidate's optimum.
struct Outcome {
    shape: Shape,
    x: Vec<f64>,
    values: Vec<f64>,
    feasible: bool,
    evaluations: usize,
}

/// [`SearchResult::identity`]: FNV-1a over what the search means, written by names (never by
/// handles, whose positions move when declarations are reordered, nor spans, which move with
/// edits that change nothing): its settings and measures, the roads they run over, its vehicle's
/// model, quantities and devices' Q(s), the limits its constraints come to and the baseline.
fn identity(
    module: &Module,
    search: &Search,
    base: &crate::CompiledVehicle,
    limits: &[(Option<f64>, Option<f64>)],
    baseline: f64,
) -> String {
    use std::fmt::Write;
    let mut text = String::new();
    let measure = |text: &mut String, m: &Measure| {
        let _ = write!(text, "measure {}", m.text);
        if let mechnet_network::MeasureKind::Time { road, .. } = m.kind {
            let road = &module[road];
            let _ = write!(text, " over {:?} {:?} {:?}", road.left, road.right, road.rear_delay);
        }
        text.push('\n');
    };
    let Search { space, static_stiffness, keep, settings, seed, starts, .. } = search;
    let _ = writeln!(text, "search {} {space:?} {static_stiffness:?} {keep} {settings:?} {seed} {starts}", search.name);
    measure(&mut text, &search.objective);
    for c in &search.constraints {
        measure(&mut text, &c.constraint.measure);
        let _ = writeln!(text, "within {:?} {:?} {:?}", c.constraint.lower, c.constraint.upper, c.constraint.dimension);
        if let Some((other, m)) = &c.relative_to {
            let _ = write!(text, "relative to {} ", module[*other].vehicle.name);
            measure(&mut text, m);
        }
    }
    let v = &base.vehicle;
    let _ = writeln!(text, "vehicle {} {} {:?}", v.name, v.model.keyword(), v.quantities);
    for (field, &device) in &v.devices {
        let _ = writeln!(text, "device {field} {:?}", base.strut(device));
    }
    let _ = write!(text, "{limits:?}\n{:x}", baseline.to_bits());
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for byte in text.bytes() {
        hash = (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}

/// A search's measures (objective first), its objective's value on the vehicle as declared,
/// and each constraint's limits (a relative one times its vehicle's measure) with its text.
struct Limits<'a> {
    measures: Vec<&'a Measure>,
    baseline: f64,
    limits: Vec<(Option<f64>, Option<f64>)>,
    texts: Vec<String>,
}

fn limits<'a>(module: &Module, search: &'a Search) -> Result<Limits<'a>, Diagnostic> {
    let fail = |e: String| {
        Diagnostic::new(Code::BadValue, format!("search `{}`: {e}", search.name), search.span, "this search")
            .with_help("the vehicle with its own strut must have every measure the search takes")
    };
    let base = &module[search.vehicle];
    let measures: Vec<&Measure> =
        std::iter::once(&search.objective).chain(search.constraints.iter().map(|c| &c.constraint.measure)).collect();
    let baseline = crate::measure::measure_values(&measures[..1], search.settings, &module.roads, base)
        .map_err(|e| fail(e.to_string()))?[0];
    let mut limits = Vec::new();
    let mut texts = Vec::new();
    for c in &search.constraints {
        let scale = match &c.relative_to {
            None => 1.0,
            Some((other, measure)) => {
                let other = &module[*other];
                crate::measure::measure_values(&[measure], search.settings, &module.roads, other)
                    .map_err(|e| fail(format!("`{}` of vehicle `{}`: {e}", c.constraint.measure, other.vehicle.name)))?
                    [0]
            }
        };
        let (lo, hi) = (c.constraint.lower.map(|l| l * scale), c.constraint.upper.map(|u| u * scale));
        let m = &c.constraint.measure;
        let (lo_shown, hi_shown) = (lo.map(shown), hi.map(shown));
        texts.push(match (lo_shown, hi_shown) {
            (Some(lo), Some(hi)) => format!("{m} in {lo} .. {hi}"),
            (None, Some(hi)) => format!("{m} <= {hi}"),
            (Some(lo), None) => format!("{m} >= {lo}"),
            (None, None) => m.to_string(),
        });
        limits.push((lo, hi));
    }
    Ok(Limits { measures, baseline, limits, texts })
}

fn run(module: &Module, search: &Search, options: &SearchOptions) -> Result<SearchResult, Diagnostic> {
    match &search.space {
        SearchSpace::Layouts { limits, ranges } => run_layouts(module, search, *limits, ranges, options),
        SearchSpace::PositiveReal { max_degree } => passive::run(module, search, *max_degree, options),
    }
}

fn run_layouts(
    module: &Module,
    search: &Search,
    elements: ElementLimits,
    ranges: &Ranges,
    options: &SearchOptions,
) -> Result<SearchResult, Diagnostic> {
    let clock = Instant::now();
    let shard = options.shard;
    let base = &module[search.vehicle];
    let Limits { measures, baseline, limits, texts } = limits(module, search)?;
    let (enumerated, all) = candidates(elements);
    let candidates = all.len();
    let mine: Vec<Shape> = match shard {
        _ if options.count_only => Vec::new(),
        None => all,
        Some((i, n)) => all.into_iter().enumerate().filter(|(k, _)| k % n == i - 1).map(|(_, s)| s).collect(),
    };
    let evaluated = mine.len();
    let route = fast::FastRoute::new(base, search, &measures, candidate_handle(module));
    use rayon::prelude::*;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let best = std::sync::Mutex::new(None::<f64>);
    let outcomes: Vec<Option<Outcome>> = mine
        .into_par_iter()
        .map(|shape| {
            let outcome = optimise(module, search, ranges, &measures, &limits, route.as_ref(), shape);
            if let Some(report) = &options.progress {
                let mut best = best.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                if let Some(o) = outcome.as_ref().filter(|o| o.feasible) {
                    *best = Some(best.map_or(o.values[0], |b: f64| b.min(o.values[0])));
                }
                report(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, evaluated, *best);
            }
            outcome
        })
        .collect();
    let outcomes: Vec<Outcome> = outcomes.into_iter().flatten().collect();
    let evaluations = outcomes.iter().map(|o| o.evaluations).sum();
    let feasible = outcomes.iter().filter(|o| o.feasible).count();
    // Each feasible candidate's McMillan degree, from its exact admittance.
    let degrees: Vec<Option<usize>> = outcomes
        .par_iter()
        .map(|o| {
            o.feasible
                .then(|| o.shape.spec(&o.x).exact_admittance("candidate").ok())
                .flatten()
                .map(|q| mechnet_synth::mcmillan_degree(&q))
        })
        .collect();
    let by_degree = best_by_degree(outcomes.iter().zip(&degrees).filter_map(|(o, d)| {
        Some(LayoutPoint { degree: (*d)?, network: o.shape.mnet(Some(&o.x)), objective: o.values[0] })
    }));
    let ranked: Vec<Ranked> = outcomes
        .iter()
        .zip(&degrees)
        .filter(|(o, _)| o.feasible)
        .map(|(o, &degree)| Ranked {
            rank: 0,
            network: o.shape.mnet(Some(&o.x)),
            shape: o.shape.mnet(None),
            values: o
                .shape
                .leaves()
                .iter()
                .zip(&o.x)
                .map(|(k, &value)| ElementValue { element: k.keyword().into(), value, unit: topology::unit(*k) })
                .collect(),
            objective: o.values[0],
            constraints: texts
                .iter()
                .zip(&o.values[1..])
                .map(|(t, &value)| ConstraintValue { text: t.clone(), value })
                .collect(),
            improvement_percent: (baseline - o.values[0]) / baseline * 100.0,
            evaluations: o.evaluations,
            degree,
        })
        .collect();
    let pareto = if search.constraints.is_empty() {
        Vec::new()
    } else {
        front(
            outcomes
                .iter()
                .map(|o| ParetoPoint {
                    network: o.shape.mnet(Some(&o.x)),
                    objective: o.values[0],
                    measure: o.values[1],
                    feasible: o.feasible,
                })
                .collect(),
        )
    };
    Ok(SearchResult {
        name: search.name.clone(),
        identity: identity(module, search, base, &limits, baseline),
        vehicle: base.vehicle.name.clone(),
        enumerated,
        candidates,
        evaluated,
        feasible,
        evaluations,
        seconds: clock.elapsed().as_secs_f64(),
        keep: search.keep,
        shards: shard.map(|(i, n)| vec![[i, n]]).unwrap_or_default(),
        objective: search.objective.to_string(),
        baseline,
        ranking: rank(ranked, search.keep),
        pareto,
        pareto_measure: search.constraints.first().map(|c| c.constraint.measure.to_string()),
        by_degree,
        max_degree: None,
        degrees: Vec::new(),
        stopped: None,
        layouts: None,
    })
}

/// A layout search's range of each kind's values, in [`Kind::ALL`]'s order.
type Ranges = [(f64, f64); 3];

/// The value range of elements of `kind`.
fn value_range(ranges: &Ranges, kind: Kind) -> (f64, f64) {
    ranges[Kind::ALL.iter().position(|&j| j == kind).expect("a kind")]
}

/// The handle a candidate's network takes: it is none of the module's, so one past theirs.
fn candidate_handle(module: &Module) -> mechnet_network::NetworkId {
    mechnet_network::NetworkId::new(module.arena.len())
}

/// Why a candidate has no model at a point of its values.
#[derive(Clone, Debug, thiserror::Error)]
enum CandidateError {
    /// Scaling the springs to the static stiffness pushed one outside its range.
    #[error("a spring outside its range at this static stiffness")]
    SpringOutOfRange,
    /// The network does not reduce.
    #[error("{}", .0.message)]
    Network(#[from] Box<Diagnostic>),
    /// The vehicle's model cannot be built with it.
    #[error(transparent)]
    Model(#[from] mechnet_vehicle::CodegenError),
    /// A measure has no value.
    #[error(transparent)]
    Measure(#[from] crate::MeasureError),
    /// The candidate's polynomials exceed what the fast route holds.
    #[error(transparent)]
    Capacity(#[from] mechnet_algebra::CapacityError),
    /// The fast route's white-road variances have no value.
    #[error(transparent)]
    Variance(#[from] mechnet_eval::RmsError),
}

/// The candidate's values optimised for the objective under the limits, in the logarithms of
/// the values, from several starts: by SLSQP on the fast route's values and gradients when
/// the search has one (its optimum measured again on the exact model), else by COBYLA on the
/// exact model; `None` when no point within the ranges gives a model with every measure.
fn optimise(
    module: &Module,
    search: &Search,
    ranges: &Ranges,
    measures: &[&Measure],
    limits: &[(Option<f64>, Option<f64>)],
    route: Option<&fast::FastRoute>,
    shape: Shape,
) -> Option<Outcome> {
    let base = &module[search.vehicle];
    let kinds = shape.leaves();
    let range = |k: Kind| value_range(ranges, k);
    let problem = Problem {
        lower: kinds.iter().map(|&k| range(k).0.ln()).collect(),
        upper: kinds.iter().map(|&k| range(k).1.ln()).collect(),
        limits: limits.to_vec(),
    };
    let values_at = |x: &[f64]| -> Result<Vec<f64>, CandidateError> {
        let mut v: Vec<f64> = x.iter().map(|l| l.exp()).collect();
        if let Some((target, _)) = search.static_stiffness {
            // The static stiffness is homogeneous of degree one in the springs: scaling them
            // meets it exactly; a spring pushed outside its range is no candidate point.
            let scale = target / shape.static_stiffness(&v);
            for (value, &k) in v.iter_mut().zip(&kinds) {
                if k == Kind::Spring {
                    *value *= scale;
                    let (lo, hi) = range(k);
                    if !(*value >= lo * (1.0 - 1e-12) && *value <= hi * (1.0 + 1e-12)) {
                        return Err(CandidateError::SpringOutOfRange);
                    }
                }
            }
        }
        Ok(v)
    };
    let candidate = candidate_handle(module);
    let mut evaluate = |x: &[f64]| -> Result<Vec<f64>, CandidateError> {
        let v = values_at(x)?;
        const NAME: &str = "candidate";
        let admittance = shape.spec(&v).exact_admittance(NAME).map_err(Box::new)?;
        let strut = crate::Strut { network: candidate, name: NAME.to_owned(), admittance };
        let vehicle = Module::with_strut(base, &base.vehicle.name, strut)?;
        Ok(crate::measure::measure_values(measures, search.settings, &module.roads, &vehicle)?)
    };
    let start: Vec<f64> = problem.lower.iter().zip(&problem.upper).map(|(l, u)| 0.5 * (l + u)).collect();
    // The gradient route's optimum, its numbers the exact model's; when the route reaches no
    // point, or the exact model refuses the one it reached (its checks are stricter than the
    // steering ones), or that point is out of range, the direct route decides.
    // A candidate without a damper that the route finds no value for is a lossless car (the
    // tyre undamped too), which the direct route would only find again, at length.
    let mut spent = 0;
    if let Some(route) = route {
        match optimise_with_gradients(route, search, range(Kind::Spring), &problem, &start, &shape) {
            Some((x, evaluations)) => {
                spent = evaluations + 1;
                if let (Ok(values), Ok(scaled)) = (evaluate(&x), values_at(&x)) {
                    let feasible = problem.feasible(&values);
                    return Some(Outcome { x: scaled, shape, values, feasible, evaluations: spent });
                }
            }
            None if !kinds.contains(&Kind::Damper) => return None,
            None => {}
        }
    }
    let options = DirectOptions {
        starts: search.starts,
        seed: search.seed,
        evaluations_per_start: 80 * (1 + kinds.len()),
        tolerance: 1e-5,
    };
    let outcome = mechnet_optimize::direct(&problem, &start, &mut evaluate, &options).ok()?;
    let x = values_at(&outcome.best.x).ok()?;
    Some(Outcome {
        shape,
        x,
        values: outcome.best.values,
        feasible: outcome.feasible,
        evaluations: spent + outcome.evaluations,
    })
}

/// A candidate on the fast route, with the search's spring scaling.
struct Candidate<'a> {
    route: &'a fast::FastRoute,
    shape: &'a Shape,
    /// The static stiffness required.
    scaled: Option<f64>,
    /// Which values are springs.
    springs: &'a [usize],
    /// Which values are optimised, in order (one spring is held when the stiffness is).
    free: &'a [usize],
}

impl Candidate<'_> {
    /// The measures at the logarithms `x` of the values (each scaled spring's logarithm after
    /// them when the stiffness is required), with their gradients in the free values'
    /// logarithms, in dual numbers of `D` ≥ `free.len()` directions.
    fn measures<const D: usize>(&self, x: &[f64]) -> Result<mechnet_optimize::Differentiated, CandidateError> {
        // On the stack: the values, then the measures and each scaled spring's logarithm.
        let mut values = [Dual::<D>::zero(); MAX_SEARCH_ELEMENTS];
        let v = &mut values[..x.len()];
        for (vi, l) in v.iter_mut().zip(x) {
            *vi = Dual::constant(l.exp());
        }
        for (k, &i) in self.free.iter().enumerate() {
            v[i] = Dual::variable(v[i].value, k, v[i].value);
        }
        if let Some(target) = self.scaled {
            let scale = Dual::constant(target) / self.shape.static_stiffness(v);
            for &i in self.springs {
                v[i] *= scale;
            }
        }
        let (n, d) = self.shape.admittance(v)?;
        let mut measured = [Dual::<D>::zero(); fast::MAX_MEASURES + MAX_SEARCH_ELEMENTS];
        let count = self.route.len();
        self.route.measures((n.coeffs(), d.coeffs()), &mut measured[..count])?;
        let springs = if self.scaled.is_some() { self.springs } else { &[] };
        for (slot, &i) in measured[count..].iter_mut().zip(springs) {
            let s = v[i];
            *slot = Dual { value: s.value.ln(), derivatives: s.derivatives.map(|d| d / s.value) };
        }
        let measured = &measured[..count + springs.len()];
        Ok(mechnet_optimize::Differentiated {
            values: measured.iter().map(|m| m.value).collect(),
            gradients: measured.iter().map(|m| m.derivatives[..self.free.len()].to_vec()).collect(),
        })
    }
}

/// SLSQP from the search's starts on the fast route: the best point in the problem's
/// variables (the logarithms of the values) and the evaluations it took.
///
/// A required static stiffness scales the springs as on the direct route, so the measures do
/// not change when every spring's logarithm moves by one amount: a flat direction, in which
/// a quasi-Newton method wanders. The first spring is therefore held at its box's centre and
/// the others' boxes are widened by half their width each way, so that every ratio to it the
/// ranges allow is reached; each scaled spring's range is then one more constraint, in its
/// logarithm with its gradient, instead of a point refused.
fn optimise_with_gradients(
    route: &fast::FastRoute,
    search: &Search,
    spring_range: (f64, f64),
    problem: &Problem,
    start: &[f64],
    shape: &Shape,
) -> Option<(Vec<f64>, usize)> {
    let kinds = shape.leaves();
    let springs: Vec<usize> = (0..kinds.len()).filter(|&i| kinds[i] == Kind::Spring).collect();
    let scaled = search.static_stiffness.map(|(target, _)| target);
    // The variables optimised, each its index in `x`; the held spring at its value.
    let held = scaled.and(springs.first().copied());
    let free: Vec<usize> = (0..kinds.len()).filter(|&i| Some(i) != held).collect();
    let full = |y: &[f64]| -> Vec<f64> {
        let mut x = start.to_vec();
        for (&i, &yi) in free.iter().zip(y) {
            x[i] = yi;
        }
        x
    };
    let (spring_lo, spring_hi) = (spring_range.0.ln(), spring_range.1.ln());
    let widened = |i: usize| {
        let (lo, hi) = (problem.lower[i], problem.upper[i]);
        if held.is_some() && kinds[i] == Kind::Spring { (lo - 0.5 * (hi - lo), hi + 0.5 * (hi - lo)) } else { (lo, hi) }
    };
    let mut reduced = Problem {
        lower: free.iter().map(|&i| widened(i).0).collect(),
        upper: free.iter().map(|&i| widened(i).1).collect(),
        limits: problem.limits.clone(),
    };
    if scaled.is_some() {
        reduced.limits.extend(springs.iter().map(|_| (Some(spring_lo), Some(spring_hi))));
    }
    let at = Candidate { route, shape, scaled, springs: &springs, free: &free };
    let mut evaluate = |y: &[f64]| -> Result<mechnet_optimize::Differentiated, CandidateError> {
        let x = full(y);
        match free.len() {
            0..=2 => at.measures::<2>(&x),
            3..=4 => at.measures::<4>(&x),
            _ => at.measures::<{ fast::MAX_DIRECTIONS }>(&x),
        }
    };
    let options = mechnet_optimize::GradientOptions {
        starts: search.starts,
        seed: search.seed,
        evaluations_per_start: 40 * (1 + kinds.len()),
        tolerance: 1e-10,
    };
    let start: Vec<f64> = free.iter().map(|&i| start[i]).collect();
    if start.is_empty() {
        // One spring and nothing else: the static stiffness fixes it.
        return Some((full(&[]), 0));
    }
    let outcome = mechnet_optimize::gradient(&reduced, &start, &mut evaluate, &options).ok()?;
    Some((full(&outcome.best.x), outcome.evaluations))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast route's J1 and J3 against the exact model's, and their gradients against
    /// central differences, for every candidate of the bundled search at random values, on
    /// its quarter car and on a roll-plane half car (two road sides).
    #[test]
    fn the_fast_route_agrees_with_the_exact_model_and_its_gradients_with_differences() {
        let quarter = include_str!("../../../../networks/search.mnet");
        let half = quarter.replace(
            "quarter_car {\n  sprung_mass    = 250 kg\n",
            "half_car {\n  body_mass      = 500 kg\n  roll_inertia   = 180 kg*m^2\n  half_track     = 0.75 m\n",
        );
        assert_ne!(half, quarter);
        for source in [quarter, half.as_str()] {
            check_fast_route(source);
        }
    }

    fn check_fast_route(source: &str) {
        let module = crate::compile(source, &Default::default()).unwrap();
        let search = &module.searches[0];
        let base = &module[search.vehicle];
        let measures: Vec<&Measure> = std::iter::once(&search.objective)
            .chain(search.constraints.iter().map(|c| &c.constraint.measure))
            .collect();
        let candidate = candidate_handle(&module);
        let route = fast::FastRoute::new(base, search, &measures, candidate).expect("white-road measures");
        let SearchSpace::Layouts { limits, ranges } = search.space else { panic!("a layout search") };
        let (_, shapes) = candidates(limits);
        let mut rng = <rand_pcg::Pcg64Mcg as rand_core::SeedableRng>::seed_from_u64(1);
        let mut uniform = move || (rand_core::Rng::next_u64(&mut rng) >> 11) as f64 / (1u64 << 53) as f64;
        let mut checked = 0;
        for shape in &shapes {
            let kinds = shape.leaves();
            let x: Vec<f64> = kinds
                .iter()
                .map(|&k| {
                    let (lo, hi) = value_range(&ranges, k);
                    (lo.ln() + (hi.ln() - lo.ln()) * uniform()).exp()
                })
                .collect();
            let at = |x: &[f64]| {
                let v: Vec<Dual<{ fast::MAX_DIRECTIONS }>> =
                    x.iter().enumerate().map(|(i, &value)| Dual::variable(value, i, 1.0)).collect();
                let (n, d) = shape.admittance(&v).unwrap();
                let mut out = vec![Dual::zero(); route.len()];
                route.measures((n.coeffs(), d.coeffs()), &mut out).map(|()| out)
            };
            // Only a candidate without a damper (a lossless car, no white-road measure) has none.
            let lossless = shape.counts()[Kind::Damper as usize] == 0;
            let fast = match at(&x) {
                Ok(fast) => fast,
                Err(e) => {
                    assert!(lossless, "{}: {e}", shape.mnet(Some(&x)));
                    continue;
                }
            };
            let strut = crate::Strut {
                network: candidate,
                name: "candidate".into(),
                admittance: shape.spec(&x).exact_admittance("candidate").unwrap(),
            };
            let vehicle = Module::with_strut(base, "car", strut).unwrap();
            let exact = crate::measure::measure_values(&measures, search.settings, &module.roads, &vehicle)
                .unwrap_or_else(|e| panic!("{}: {e}", shape.mnet(Some(&x))));
            // To 10⁻⁸: a stiff candidate (a 700 kN/m spring beside a 2 kg inerter) keeps about
            // nine digits of its steering value.
            for (f, e) in fast.iter().zip(&exact) {
                assert!((f.value - e).abs() < 1e-8 * e, "{}: {} against {e}", shape.mnet(Some(&x)), f.value);
            }
            for i in 0..x.len() {
                // Central differences at steps of 10⁻³ and half that, extrapolated (Richardson:
                // an error of order h⁴). The values carry rounding of up to ~10⁻⁷ of themselves
                // at a stiff candidate's random point, ~10⁻⁴·f/x in such a difference.
                let central = |h: f64| -> Vec<f64> {
                    let step = |sign: f64| {
                        let mut y = x.clone();
                        y[i] += sign * h;
                        at(&y).unwrap()
                    };
                    let (up, down) = (step(1.0), step(-1.0));
                    up.iter().zip(&down).map(|(u, d)| (u.value - d.value) / (2.0 * h)).collect()
                };
                let (coarse, fine) = (central(1e-3 * x[i]), central(0.5e-3 * x[i]));
                for m in 0..fast.len() {
                    let extrapolated = (4.0 * fine[m] - coarse[m]) / 3.0;
                    let exact = fast[m].derivatives[i];
                    let size = fast[m].value / x[i];
                    assert!(
                        (extrapolated - exact).abs() < 1e-5 * exact.abs() + 1e-4 * size,
                        "{}: ∂{}/∂x{i} = {exact} against {extrapolated}",
                        shape.mnet(Some(&x)),
                        measures[m]
                    );
                }
            }
            checked += 1;
        }
        assert_eq!(checked, shapes.iter().filter(|s| s.counts()[Kind::Damper as usize] > 0).count());
    }
}
