//! Parameter sweeps (`sweep NAME { … }`): a vehicle's measures at every point of a grid of
//! parameter values, or of a seeded Latin hypercube, each point the compiled module
//! re-evaluated ([`Module::with_values`]), in parallel.

use std::time::Instant;

use mechnet_network::{Measure, Sweep};
use mechnet_syntax::{Code, Diagnostic};
use serde::Serialize;

use crate::{CompiledVehicle, Module};

/// What to run.
#[derive(Clone, Debug, Default)]
pub struct SweepOptions {
    /// The sweeps to run (all when empty).
    pub sweeps: Vec<String>,
    /// Worker threads (`None`: one per core); the rows do not depend on it.
    pub threads: Option<usize>,
}

/// `{"schema": "mechnet/1", "sweeps": [...]}`, what `mechnet sweep --json` prints.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SweepReport {
    /// `"mechnet/1"`.
    pub schema: &'static str,
    /// Each sweep run.
    pub sweeps: Vec<SweepResult>,
}

/// One sweep's rows.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SweepResult {
    /// Its name.
    pub name: String,
    /// The vehicle measured.
    pub vehicle: String,
    /// The varied parameters, the first columns.
    pub parameters: Vec<Column>,
    /// The measures, the other columns.
    pub measures: Vec<Column>,
    /// `grid` or `latin_hypercube`.
    pub design: &'static str,
    /// Points whose car is asymptotically stable (and so has every measure).
    pub stable: usize,
    /// Wall time, s.
    pub seconds: f64,
    /// One row per point, in grid order (the last parameter fastest) or sample order.
    pub rows: Vec<Row>,
}

/// A column: its name and SI unit.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Column {
    /// The parameter's name, or the measure as written.
    pub name: String,
    /// Its SI unit (`""` for a pure number).
    pub unit: String,
}

/// One point.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Row {
    /// The parameters' values, SI.
    pub at: Vec<f64>,
    /// Whether every pole of the car is in the open left half-plane (decided exactly where
    /// f64 poles leave any doubt).
    pub stable: bool,
    /// The measures, in column order; absent when the point has none (unstable, or no model).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<f64>>,
    /// Why it has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
}

/// Runs the module's sweeps (or those asked for).
pub(crate) fn sweep(module: &Module, options: &SweepOptions) -> Result<SweepReport, Diagnostic> {
    for wanted in &options.sweeps {
        if !module.sweeps.iter().any(|s| &s.name == wanted) {
            let declared = module.sweeps.iter().map(|s| s.name.as_str());
            return Err(crate::not_declared(("sweep", "sweeps"), wanted, declared));
        }
    }
    if module.sweeps.is_empty() {
        return Err(Diagnostic::unlocated(Code::BadRequest, "the file declares no `sweep`").with_help(
            "declare one: `sweep NAME { vehicle = …, vary = k 20 kN/m .. 28 kN/m by 0.5 kN/m, measure = J1 }`",
        ));
    }
    let pool = crate::search::thread_pool(options.threads)?;
    let chosen = module.sweeps.iter().filter(|s| options.sweeps.is_empty() || options.sweeps.contains(&s.name));
    let sweeps = chosen.map(|s| pool.install(|| run(module, s))).collect();
    Ok(SweepReport { schema: crate::JSON_SCHEMA, sweeps })
}

/// The points of a sweep, SI: the grid (the last axis fastest), or the hypercube's samples.
pub fn points(sweep: &Sweep) -> Vec<Vec<f64>> {
    match sweep.samples {
        Some(n) => mechnet_optimize::latin_hypercube(sweep.axes.len(), n, sweep.seed)
            .into_iter()
            .map(|p| p.iter().zip(&sweep.axes).map(|(u, a)| a.lower + (u + 1.0) / 2.0 * (a.upper - a.lower)).collect())
            .collect(),
        None => {
            let mut out = vec![Vec::new()];
            for axis in &sweep.axes {
                out = out.into_iter().flat_map(|p| axis.values.iter().map(move |&v| [&p[..], &[v]].concat())).collect();
            }
            out
        }
    }
}

fn run(module: &Module, sweep: &Sweep) -> SweepResult {
    use rayon::prelude::*;
    let clock = Instant::now();
    let names: Vec<&str> = sweep.axes.iter().map(|a| module.parameters[a.parameter].name.as_str()).collect();
    let measures: Vec<&Measure> = sweep.measures.iter().collect();
    let rows: Vec<Row> = points(sweep)
        .into_par_iter()
        .map(|at| {
            let values: Vec<(&str, f64)> = names.iter().copied().zip(at.iter().copied()).collect();
            let point = module.at_values(&values, Some(sweep.vehicle));
            let measured = point.map_err(|e| e.to_string()).and_then(|m| {
                let v = &m[sweep.vehicle];
                let stable = stable(v).map_err(|d| d.message)?;
                if !stable {
                    return Ok((false, None));
                }
                let values = crate::measure::measure_values(&measures, sweep.settings, &m.roads, v);
                values.map(|x| (true, Some(x))).map_err(|e| e.to_string())
            });
            match measured {
                Ok((stable, values)) => {
                    let problem = (!stable).then(|| "not asymptotically stable".to_owned());
                    Row { at, stable, values, problem }
                }
                Err(e) => Row { at, stable: false, values: None, problem: Some(e) },
            }
        })
        .collect();
    let parameters = sweep
        .axes
        .iter()
        .map(|a| {
            let p = &module.parameters[a.parameter];
            Column { name: p.name.clone(), unit: p.dimension.map(|d| d.si_unit()).unwrap_or_default() }
        })
        .collect();
    let measure_columns = sweep.measures.iter().map(|m| Column { name: m.to_string(), unit: m.kind.unit() }).collect();
    SweepResult {
        name: sweep.name.clone(),
        vehicle: module[sweep.vehicle].vehicle.name.clone(),
        parameters,
        measures: measure_columns,
        design: if sweep.samples.is_some() { "latin_hypercube" } else { "grid" },
        stable: rows.iter().filter(|r| r.stable).count(),
        seconds: clock.elapsed().as_secs_f64(),
        rows,
    }
}

/// Whether every pole is in the open left half-plane: f64 poles clearly inside it settle it,
/// otherwise the exact verdict.
fn stable(v: &CompiledVehicle) -> Result<bool, Diagnostic> {
    match crate::analysis::require_asymptotically_stable(v, "the point is") {
        Ok(()) => Ok(true),
        Err(d) if d.code == Code::NotStable => Ok(false),
        Err(d) => Err(d),
    }
}
