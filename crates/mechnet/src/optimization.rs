//! `optimize` studies: the model re-generated at each point of the design space, its measures
//! evaluated, and the search done by `mechnet_optimize`.

use std::time::Instant;

use mechnet_network::{Measure, Method, Study};
use mechnet_optimize::{DirectOptions, Point, Problem, Start};
use mechnet_syntax::{Code, Diagnostic};
use serde::Serialize;

use crate::measure::{MeasureError, PointError, check_measures, measure_values};
use crate::{CompiledVehicle, Module};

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

/// Checks a study's measures against its vehicle (lowering resolved their outputs and checked
/// their limits' dimensions).
pub(crate) fn check_study(study: &Study, v: &CompiledVehicle, roads: &[crate::Road]) -> Vec<Diagnostic> {
    let measures: Vec<&Measure> =
        std::iter::once(&study.objective).chain(study.constraints.iter().map(|c| &c.measure)).collect();
    check_measures(&measures, v, roads, study.settings.dt, (study.span, "this study's step"))
}

/// The study's measures on one model: the objective, then each constraint's.
fn measure(study: &Study, module: &Module, v: &CompiledVehicle) -> Result<Vec<f64>, MeasureError> {
    let measures: Vec<&Measure> =
        std::iter::once(&study.objective).chain(study.constraints.iter().map(|c| &c.measure)).collect();
    measure_values(&measures, study.settings, &module.roads, v)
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
    fn evaluate(&self, x: &[f64]) -> Result<Vec<f64>, PointError> {
        let values: Vec<(&str, f64)> = self.names.iter().map(String::as_str).zip(x.iter().copied()).collect();
        let module = self.module.at_values(&values, Some(self.study.vehicle))?;
        Ok(measure(self.study, &module, &module[self.study.vehicle])?)
    }
}

/// Runs the studies of a compiled module (those asked for, or all); `sources` are the files it
/// was compiled from, to locate the errors of studies that fail.
pub(crate) fn optimize_module(
    module: &Module,
    sources: &crate::Sources,
    request: &OptimizeOptions,
) -> Result<OptimizeReport, Diagnostic> {
    for wanted in &request.studies {
        if module.study(wanted).is_none() {
            let declared = module.studies.iter().map(|s| s.name.as_str());
            return Err(crate::not_declared(("study", "studies"), wanted, declared));
        }
    }
    if module.studies.is_empty() {
        return Err(Diagnostic::unlocated(Code::BadRequest, "the file declares no `optimize` study")
            .with_help("declare one: `optimize NAME { vehicle = …, vary = …, minimize = … }` (docs/language.md)"));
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
        .with_help("vary fewer parameters, or use the direct method (`method = direct`)"));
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
                Err(e) => {
                    let at_bound = bound_without_model(study, &model, &problem, &start);
                    return Err(at_bound.unwrap_or_else(|| fail(e.to_string())));
                }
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
            let r = mechnet_optimize::direct(&problem, &start, &mut evaluate, &o).map_err(|e| fail(e.to_string()))?;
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
        vehicle: module[study.vehicle].vehicle.name.clone(),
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
