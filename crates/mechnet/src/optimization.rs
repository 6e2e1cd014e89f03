//! `optimize` studies: the model re-generated at each point of the design space, its measures
//! evaluated, and the search done by `mechnet_optimize`.

use std::time::Instant;

use mechnet_network::{Measure, MeasureKind, Method, Statistic, Study};
use mechnet_optimize::{DirectOptions, Point, Problem, Start};
use mechnet_syntax::{Code, Diagnostic};
use serde::Serialize;

use crate::simulation::{RoadFeeds, breaks};
use crate::{CompileOptions, CompiledVehicle, Module};

/// Which studies to run, and how.
#[derive(Clone, Debug, Default)]
pub struct OptimizeOptions {
    /// The studies to run (all when empty).
    pub studies: Vec<String>,
    /// Use this method instead of each study's own.
    pub method: Option<Method>,
}

/// `{"studies": [...], "errors": [...]}`, the output of `mechnet optimize --json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct OptimizeReport {
    /// [`crate::JSON_SCHEMA`]: the version of this document's form.
    pub schema: &'static str,
    /// One per study that ran.
    pub studies: Vec<StudyReport>,
    /// Why each study that could not run failed, located at the study; the others still ran.
    #[serde(skip)]
    pub errors: Vec<Diagnostic>,
    /// The same errors located by file, line and column, as every JSON error is.
    #[serde(rename = "errors", skip_serializing_if = "Vec::is_empty")]
    pub located_errors: Vec<crate::LocatedDiagnostic>,
    /// The file's warnings ([`crate::Module::warnings`]); printed, not in the JSON.
    #[serde(skip)]
    pub warnings: Vec<Diagnostic>,
}

/// What one study found.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct StudyReport {
    /// The study.
    pub study: String,
    /// Its vehicle.
    pub vehicle: String,
    /// `rsm` or `direct`.
    pub method: &'static str,
    /// Each design variable: bounds, start and optimum, SI.
    pub variables: Vec<VariableReport>,
    /// The objective at the start and at the optimum.
    pub objective: MeasureReport,
    /// Each constraint at the start and at the optimum.
    pub constraints: Vec<MeasureReport>,
    /// Whether the optimum satisfies every constraint.
    pub feasible: bool,
    /// Model evaluations, the start's included.
    pub evaluations: usize,
    /// Wall-clock time, s.
    pub seconds: f64,
    /// The response-surface method's design, surfaces and SQP run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rsm: Option<RsmReport>,
    /// The direct method's starts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direct: Option<DirectReport>,
}

/// A design variable.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct VariableReport {
    /// The parameter.
    pub name: String,
    /// Lower bound, SI.
    pub lower: f64,
    /// Upper bound, SI.
    pub upper: f64,
    /// The declared value (with overrides).
    pub start: f64,
    /// The optimum.
    pub optimum: f64,
}

/// A measure at the start and at the optimum.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct MeasureReport {
    /// The measure, as written.
    pub measure: String,
    /// Lower limit (constraints only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lower: Option<f64>,
    /// Upper limit (constraints only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub upper: Option<f64>,
    /// At the start.
    pub start: f64,
    /// At the optimum, by the true model.
    pub optimum: f64,
    /// At the optimum, by the response surface (rsm only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub predicted: Option<f64>,
    /// (start − optimum) / |start|, in percent (the objective only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub improvement_percent: Option<f64>,
    /// Whether the limits hold at the optimum (constraints only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub satisfied: Option<bool>,
}

impl MeasureReport {
    /// Whether the surface's prediction at the optimum keeps the limits (rsm constraints
    /// only): `Some(false)` means even the surfaces found no point satisfying them.
    pub fn predicted_satisfied(&self) -> Option<bool> {
        let p = self.predicted?;
        (self.lower.is_some() || self.upper.is_some())
            .then(|| self.lower.is_none_or(|l| p >= l) && self.upper.is_none_or(|u| p <= u))
    }
}

/// The response-surface method's workings.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct RsmReport {
    /// L27 columns (1-based) given to the variables, in order.
    pub columns: Vec<usize>,
    /// The 27 runs: variables (SI) and measured values, objective first.
    pub design: Vec<Point>,
    /// One surface per measure, in coded variables ξ ∈ [−1, 1].
    pub surfaces: Vec<SurfaceReport>,
    /// SQP iterations on the surfaces.
    pub sqp_iterations: usize,
    /// Whether SQP converged.
    pub sqp_converged: bool,
}

/// A fitted response surface.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SurfaceReport {
    /// The measure.
    pub measure: String,
    /// Coefficient of determination over the design.
    pub r_squared: f64,
    /// `(term, coefficient)` in coded variables, e.g. `("k*c", 1.2e-4)`.
    pub terms: Vec<(String, f64)>,
}

/// The direct method's workings.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct DirectReport {
    /// Seed of the random starts.
    pub seed: u64,
    /// Each start and where it got to.
    pub starts: Vec<Start>,
}

/// Checks a study against its vehicle's model: every output and input it names exists, and
/// each limit is written in the dimension of its measure.
pub(crate) fn check_study(study: &Study, v: &CompiledVehicle, roads: &[crate::Road]) -> Vec<Diagnostic> {
    let measures: Vec<&Measure> =
        std::iter::once(&study.objective).chain(study.constraints.iter().map(|c| &c.measure)).collect();
    let mut out = check_measures(&measures, v, roads, study.dt, (study.span, "this study's step"));
    for c in &study.constraints {
        let want = c.measure.kind.dimension();
        if let (Some(want), Some(got)) = (want, c.dimension)
            && want != got
        {
            out.push(
                Diagnostic::new(
                    Code::WrongDimension,
                    format!("`{}` is {}, but its limits are {}", c.measure, want.describe(), got.describe()),
                    c.measure.span,
                    format!("limits should be {}", want.describe()),
                )
                .with_help("write the limits in units of the measured quantity"),
            );
        }
    }
    out
}

/// Checks measures against the vehicle they measure: every output and input they name
/// exists, every road fits, no white-road RMS is unbounded; a simulation step too long for
/// the vehicle's fastest mode is a warning at `step` (a span and its label).
pub(crate) fn check_measures(
    measures: &[&Measure],
    v: &CompiledVehicle,
    roads: &[crate::Road],
    dt: f64,
    step: (crate::Span, &str),
) -> Vec<Diagnostic> {
    let ss = &v.model;
    let vehicle = &v.vehicle.name;
    let mut out = Vec::new();
    if measures.iter().any(|m| matches!(m.kind, MeasureKind::Time { .. }))
        && let Ok((_, poles)) = crate::analysis::certify(v)
        && let Some(w) = crate::simulation::step_warning(v, &poles, dt)
    {
        out.push(Diagnostic { labels: vec![crate::Label { span: step.0, message: step.1.into() }], ..w });
    }
    for &m in measures {
        if let MeasureKind::Time { road, .. } = &m.kind
            && let Some(road) = roads.iter().find(|r| &r.name == road)
            && let Err(d) = crate::simulation::road_fits(v, road)
        {
            out.push(d.with_label(m.span, "in this measure"));
        }
        let j3 = v.vehicle.model.description().j3;
        let white_output = match &m.kind {
            MeasureKind::WhiteRms { output } => Some(output.as_str()),
            MeasureKind::J3 => Some(j3),
            _ => None,
        };
        if let Some(output) = white_output
            && let Some(y) = ss.output(output)
            && crate::analysis::follows_road_at_rest(v, y)
        {
            out.push(
                Diagnostic::new(
                    Code::NotStable,
                    format!(
                        "`{output}` follows the road's height at rest, so its RMS under a white road velocity is unbounded{}",
                        if matches!(m.kind, MeasureKind::J3) { " (J3 is the RMS load of that tyre)" } else { "" }
                    ),
                    m.span,
                    "unbounded",
                )
                .with_help(
                    "take the white-road RMS of an output that returns to 0 at rest: an acceleration, a travel, a tyre load \
                     (a full car whose front and rear tracks differ takes a warp load at rest, so its tyre loads have none)",
                ),
            );
        }
        let (outputs, input): (Vec<&str>, Option<&str>) = match &m.kind {
            MeasureKind::Time { output, .. } | MeasureKind::WhiteRms { output } => (vec![output], None),
            MeasureKind::BandPeak { input, output, .. } => (vec![output], Some(input)),
            MeasureKind::J1 | MeasureKind::J3 => (vec![], None),
        };
        for o in outputs {
            if ss.output(o).is_none() {
                out.push(
                    Diagnostic::new(
                        Code::UndefinedName,
                        format!("vehicle `{vehicle}` ({}) has no output `{o}`", v.vehicle.model.keyword()),
                        m.span,
                        "unknown output",
                    )
                    .with_help(format!("its outputs are {}", ss.outputs.join(", "))),
                );
            }
        }
        if let Some(i) = input
            && ss.input(i).is_none()
        {
            out.push(
                Diagnostic::new(
                    Code::UndefinedName,
                    format!("vehicle `{vehicle}` has no input `{i}`"),
                    m.span,
                    "unknown input",
                )
                .with_help(format!("its inputs are {}", ss.inputs.join(", "))),
            );
        }
    }
    out
}

/// The study's measures on one model: the objective, then each constraint's.
fn measure(study: &Study, module: &Module, v: &CompiledVehicle) -> Result<Vec<f64>, String> {
    let measures: Vec<&Measure> =
        std::iter::once(&study.objective).chain(study.constraints.iter().map(|c| &c.measure)).collect();
    measure_values(&measures, study.settings(), module, v)
}

/// The values of `measures` on vehicle `v` with `settings`: one simulation per road for the
/// time measures, and each white-road or frequency measure computed directly. Studies and
/// checks both measure with this.
pub(crate) fn measure_values(
    measures: &[&Measure],
    settings: crate::MeasureSettings,
    module: &Module,
    v: &CompiledVehicle,
) -> Result<Vec<f64>, String> {
    let ss = &v.model;
    let mut values = vec![f64::NAN; measures.len()];
    // Time measures: one simulation per road, with every output that road needs.
    let mut roads: Vec<&str> = Vec::new();
    for m in measures {
        if let MeasureKind::Time { road, .. } = &m.kind
            && !roads.contains(&road.as_str())
        {
            roads.push(road);
        }
    }
    if !roads.is_empty() && (settings.dt.is_nan() || settings.dt > settings.until) {
        return Err(format!("the step {} s is longer than the horizon {} s", settings.dt, settings.until));
    }
    for name in roads {
        let road = module.road(name).ok_or_else(|| format!("no road named `{name}`"))?;
        let wanted: Vec<(usize, Statistic, usize)> = measures
            .iter()
            .enumerate()
            .filter_map(|(k, m)| match &m.kind {
                MeasureKind::Time { statistic, output, road } if road == name => {
                    Some((k, *statistic, ss.output(output).expect("checked at compile time")))
                }
                _ => None,
            })
            .collect();
        let outputs: Vec<usize> = wanted.iter().map(|w| w.2).collect();
        let feeds = RoadFeeds::new(v, road);
        let input = |t: f64, right: bool, out: &mut [f64]| feeds.at(t, right, out);
        let sim =
            mechnet_eval::simulate(ss, &input, &breaks(v, road), settings.until, settings.dt, &outputs, None, false)
                .map_err(|e| crate::analysis::numeric_error(v, &e).message)?;
        for ((k, statistic, _), history) in wanted.iter().zip(&sim.outputs) {
            let s = &history.summary;
            values[*k] = match statistic {
                Statistic::Peak => s.peak,
                Statistic::Max => s.max,
                Statistic::Min => s.min,
                Statistic::Rms => s.rms,
            };
        }
    }
    // White-road measures: one RMS each (J3 scaled by its tyre's stiffness), all from one
    // stability verdict and one set of gramians.
    let described = v.vehicle.model.description();
    let white: Vec<(usize, usize, f64)> = measures
        .iter()
        .enumerate()
        .filter_map(|(k, m)| match &m.kind {
            MeasureKind::J1 => Some((k, ss.output(described.j1).expect("a model output"), 1.0)),
            MeasureKind::J3 => {
                let kt = mechnet_algebra::display::f64_from_rational(v.vehicle.quantity(described.j3_stiffness));
                Some((k, ss.output(described.j3).expect("a model output"), kt))
            }
            MeasureKind::WhiteRms { output } => Some((k, ss.output(output).expect("checked"), 1.0)),
            _ => None,
        })
        .collect();
    if !white.is_empty() {
        let outputs: Vec<usize> = white.iter().map(|w| w.1).collect();
        let rms =
            crate::analysis::white_rms_of(v, &outputs, settings.roughness, settings.speed).map_err(|d| d.message)?;
        for ((k, _, scale), r) in white.iter().zip(rms) {
            values[*k] = scale * r;
        }
    }
    for (k, m) in measures.iter().enumerate() {
        if let MeasureKind::BandPeak { input, output, from_hz, to_hz } = &m.kind {
            let (u, y) = (ss.input(input).expect("checked"), ss.output(output).expect("checked"));
            values[k] = band_peak(v, m, u, y, *from_hz, *to_hz)?;
        }
        if !values[k].is_finite() {
            return Err(format!("`{m}` is not finite here"));
        }
    }
    Ok(values)
}

/// max |T(j2πf)| over f in [from, to]: the one peak finder `analyze` uses too. Refused for a
/// model that is not asymptotically stable (it has no steady-state response: an undamped mode
/// rings for ever, an unstable one grows) and over a resonance too narrow to locate.
fn band_peak(v: &CompiledVehicle, m: &Measure, u: usize, y: usize, from: f64, to: f64) -> Result<f64, String> {
    crate::analysis::require_asymptotically_stable(v, &format!("`{m}` (a steady-state frequency response) is"))
        .map_err(|d| d.message)?;
    let (_, poles) = crate::analysis::certify(v).map_err(|d| d.message)?;
    crate::analysis::require_resolved_peak(v, &poles, from, to).map_err(|d| d.message)?;
    Ok(mechnet_eval::peak_gain(&v.model, u, y, from, to).magnitude)
}

/// The study's measures at parameter values: the module re-evaluated there for the study's
/// vehicle ([`Module::with_values`]: nothing parsed or lowered again).
struct Model<'a> {
    study: &'a Study,
    names: Vec<String>,
    module: &'a Module,
}

impl<'a> Model<'a> {
    fn new(study: &'a Study, module: &'a Module) -> Model<'a> {
        let names: Vec<String> = study.vary.iter().map(|v| module.parameters[v.parameter].name.clone()).collect();
        Model { study, names, module }
    }

    /// The measures at `x` (SI values of the varied parameters).
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>, String> {
        let values: Vec<(&str, f64)> = self.names.iter().map(String::as_str).zip(x.iter().copied()).collect();
        let module = self.module.at_values(&values, Some(&self.study.vehicle)).map_err(|e| e.to_string())?;
        let vehicle = module.vehicle(&self.study.vehicle).ok_or("the vehicle is gone")?;
        measure(self.study, &module, vehicle)
    }
}

/// Runs the file's studies (or those asked for). `options` must be the ones the file was
/// compiled with (overrides and files); the file is compiled first, so a bad file fails with
/// its diagnostics before anything is optimised.
pub fn optimize(
    source: &str,
    options: &CompileOptions,
    request: &OptimizeOptions,
) -> Result<OptimizeReport, OptimizeError> {
    optimize_program(&crate::Program::from_text(source, &options.files), options, request)
}

/// Runs a program's studies, as [`optimize`] does.
pub fn optimize_program(
    program: &crate::Program,
    options: &CompileOptions,
    request: &OptimizeOptions,
) -> Result<OptimizeReport, OptimizeError> {
    let module = crate::compile_program(program, options).map_err(OptimizeError::Diagnostics)?;
    optimize_module(&module, &program.sources, request)
}

/// Runs the studies of a compiled module (those asked for, or all); `sources` are the files it
/// was compiled from, to locate the errors of studies that fail.
pub fn optimize_module(
    module: &Module,
    sources: &crate::Sources,
    request: &OptimizeOptions,
) -> Result<OptimizeReport, OptimizeError> {
    for wanted in &request.studies {
        if module.study(wanted).is_none() {
            let declared = module.studies.iter().map(|s| s.name.as_str());
            return Err(OptimizeError::Request(crate::not_declared(("study", "studies"), wanted, declared)));
        }
    }
    if module.studies.is_empty() {
        return Err(OptimizeError::Request(
            Diagnostic::unlocated(Code::BadRequest, "the file declares no `optimize` study")
                .with_help("declare one: `optimize NAME { vehicle = …, vary = …, minimize = … }` (docs/language.md)"),
        ));
    }
    let (mut studies, mut errors) = (Vec::new(), Vec::new());
    for study in module.studies.iter().filter(|s| request.studies.is_empty() || request.studies.contains(&s.name)) {
        match run(module, study, request.method.unwrap_or(study.method)) {
            Ok(report) => studies.push(report),
            Err(d) => errors.push(d),
        }
    }
    let located_errors = errors.iter().map(|d| crate::LocatedDiagnostic::in_sources(d, sources)).collect();
    Ok(OptimizeReport {
        schema: crate::JSON_SCHEMA,
        studies,
        errors,
        located_errors,
        warnings: module.warnings.clone(),
    })
}

/// Why optimisation could not run.
#[derive(Clone, Debug, thiserror::Error)]
pub enum OptimizeError {
    /// The file does not compile.
    #[error("the file does not compile ({} errors; the first: {})", .0.len(), .0.first().map_or(String::new(), ToString::to_string))]
    Diagnostics(Vec<Diagnostic>),
    /// The request names no study of the file, or the file has none.
    #[error("{0}")]
    Request(Diagnostic),
}

/// The first varied parameter with a bound at which (the others at their starts) the model
/// cannot be built, as a diagnostic at that variable.
fn bound_without_model(study: &Study, model: &Model, problem: &Problem, start: &[f64]) -> Option<Diagnostic> {
    for (i, v) in study.vary.iter().enumerate() {
        for (end, value) in [("lower", problem.lower[i]), ("upper", problem.upper[i])] {
            let mut x = start.to_vec();
            x[i] = value;
            if let Err(e) = model.evaluate(&x) {
                return Some(
                    Diagnostic::new(
                        Code::OutOfBounds,
                        format!(
                            "study `{}`: at `{}` = {value} (its {end} bound, SI) there is no model: {e}",
                            study.name, model.names[i]
                        ),
                        v.span,
                        "this variable's bounds",
                    )
                    .with_help(
                        "`rsm` evaluates every bound: narrow them to where the model exists, or use `method = direct`",
                    ),
                );
            }
        }
    }
    None
}

/// Runs one study; a failure is located at the study.
fn run(module: &Module, study: &Study, method: Method) -> Result<StudyReport, Diagnostic> {
    let clock = Instant::now();
    let fail = |e: String| {
        Diagnostic::new(Code::BadValue, format!("study `{}`: {e}", study.name), study.span, "this study").with_help(
            "every point within the bounds must give a model: narrow the bounds of the varied parameters, \
             or use `method = direct`, which steps around points without one",
        )
    };
    if method == Method::Rsm && study.vary.len() > mechnet_network::MAX_RSM_VARIABLES {
        return Err(Diagnostic::new(
            Code::Limit,
            format!(
                "study `{}` varies {} parameters; `rsm` takes at most {} (the L27 array's columns)",
                study.name,
                study.vary.len(),
                mechnet_network::MAX_RSM_VARIABLES
            ),
            study.span,
            "too many for rsm",
        )
        .with_help("vary fewer parameters, or use `--method direct`"));
    }
    let to_f64 = mechnet_algebra::display::f64_from_rational;
    let model = Model::new(study, module);
    let problem = Problem {
        lower: study.vary.iter().map(|v| to_f64(&v.lower)).collect(),
        upper: study.vary.iter().map(|v| to_f64(&v.upper)).collect(),
        limits: study.constraints.iter().map(|c| (c.lower, c.upper)).collect(),
    };
    let start: Vec<f64> = study.vary.iter().map(|v| to_f64(&module.parameters[v.parameter].value)).collect();
    let mut evaluations = 0usize;
    let mut evaluate = |x: &[f64]| {
        evaluations += 1;
        model.evaluate(x)
    };
    let at_start = evaluate(&start).map_err(|e| fail(format!("at the declared values: {e}")))?;
    let (optimum, predicted, rsm, direct) = match method {
        Method::Rsm => {
            let r = match mechnet_optimize::rsm(&problem, &mut evaluate) {
                Ok(r) => r,
                // The L27 design evaluates every variable at both of its bounds: when it fails,
                // a bound where the model does not exist is named, at the variable.
                Err(e) => return Err(bound_without_model(study, &model, &problem, &start).unwrap_or_else(|| fail(e))),
            };
            let names: Vec<String> = model.names.clone();
            let measures = std::iter::once(&study.objective).chain(study.constraints.iter().map(|c| &c.measure));
            let surfaces = r
                .surfaces
                .iter()
                .zip(measures)
                .map(|(s, m)| SurfaceReport {
                    measure: m.to_string(),
                    r_squared: s.r_squared,
                    terms: s.terms.iter().zip(&s.coefficients).map(|(t, c)| (t.display(&names), *c)).collect(),
                })
                .collect();
            let report = RsmReport {
                columns: r.columns.clone(),
                design: r.design.clone(),
                surfaces,
                sqp_iterations: r.sqp_iterations,
                sqp_converged: r.sqp_converged,
            };
            (r.actual, Some(r.predicted.values), Some(report), None)
        }
        Method::Direct => {
            let o = DirectOptions { starts: study.starts, seed: study.seed, ..DirectOptions::default() };
            let r = mechnet_optimize::direct(&problem, &start, &mut evaluate, &o).map_err(fail)?;
            // The start itself competes when it lies in the box: a start that cannot be improved
            // is the answer.
            let inside = start.iter().zip(problem.lower.iter().zip(&problem.upper)).all(|(x, (l, u))| l <= x && x <= u);
            let start_point = Point { x: start.clone(), values: at_start.clone() };
            let best =
                if !inside || problem.better(&r.best.values, &start_point.values) { r.best } else { start_point };
            (best, None, None, Some(DirectReport { seed: study.seed, starts: r.starts }))
        }
    };
    let variables = (0..study.vary.len())
        .map(|i| VariableReport {
            name: model.names[i].clone(),
            lower: problem.lower[i],
            upper: problem.upper[i],
            start: start[i],
            optimum: optimum.x[i],
        })
        .collect();
    let predicted_at = |k: usize| predicted.as_ref().map(|p| p[k]);
    let objective = MeasureReport {
        measure: study.objective.to_string(),
        lower: None,
        upper: None,
        start: at_start[0],
        optimum: optimum.values[0],
        predicted: predicted_at(0),
        improvement_percent: Some(100.0 * (at_start[0] - optimum.values[0]) / at_start[0].abs()),
        satisfied: None,
    };
    let constraints = study
        .constraints
        .iter()
        .enumerate()
        .map(|(j, c)| {
            let value = optimum.values[j + 1];
            let single = Problem { lower: vec![], upper: vec![], limits: vec![(c.lower, c.upper)] };
            MeasureReport {
                measure: c.measure.to_string(),
                lower: c.lower,
                upper: c.upper,
                start: at_start[j + 1],
                optimum: value,
                predicted: predicted_at(j + 1),
                improvement_percent: None,
                satisfied: Some(single.feasible(&[0.0, value])),
            }
        })
        .collect();
    let feasible = problem.feasible(&optimum.values);
    Ok(StudyReport {
        study: study.name.clone(),
        vehicle: study.vehicle.clone(),
        method: method.keyword(),
        variables,
        objective,
        constraints,
        feasible,
        evaluations,
        seconds: clock.elapsed().as_secs_f64(),
        rsm,
        direct,
    })
}
