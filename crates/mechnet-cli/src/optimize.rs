//! `mechnet optimize`: a file's `optimize` studies run, their optima reported as text or
//! JSON.

use std::path::PathBuf;

use clap::Args;
use mechnet::stages::algebra::display;
use mechnet::{CompileOptions, Override};

use crate::context::{Context, Errors, Failure};
use crate::flags::parse_override;

/// `optimize --method`: a study method, as the library names them.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum MethodArg {
    /// The paper's response surfaces.
    Rsm,
    /// Multi-start COBYLA on the true model.
    Direct,
}

impl MethodArg {
    /// The library's method.
    fn method(self) -> mechnet::Method {
        match self {
            MethodArg::Rsm => mechnet::Method::Rsm,
            MethodArg::Direct => mechnet::Method::Direct,
        }
    }
}

#[derive(Args)]
pub(crate) struct OptimizeArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// A study to run (repeatable; default: all of them).
    #[arg(long = "study", value_name = "NAME")]
    studies: Vec<String>,
    /// Use this method instead of each study's own.
    #[arg(long, value_enum)]
    method: Option<MethodArg>,
    /// Override a parameter's value (repeatable); a varied parameter starts from it.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Runs `mechnet optimize`: exit 1 when an optimum breaks a constraint.
pub(crate) fn optimize(cx: &Context, args: &OptimizeArgs) -> Result<String, Failure> {
    let program = cx.load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let request =
        mechnet::OptimizeOptions { studies: args.studies.clone(), method: args.method.map(MethodArg::method) };
    let module = mechnet::compile_program(&program, &options).map_err(|d| Failure::at(d, &program.sources))?;
    let report = module.optimize(&request).map_err(|d| Failure::at(vec![d], &program.sources))?;
    cx.warn(&report.warnings, &program.sources)?;
    let out = if args.json {
        serde_json::to_string_pretty(&report).expect("reports serialise") + "\n"
    } else {
        optimize_text(&report)
    };
    if !report.errors.is_empty() {
        // The studies that ran are reported all the same; the run is still bad input.
        return Err(Failure::BadInputAfter(out, Errors::at(report.errors.clone(), &program.sources)));
    }
    if report.studies.iter().all(|s| s.feasible) { Ok(out) } else { Err(Failure::CheckFailed(out)) }
}

/// Each study: its variables, objective and constraints at the start and the optimum.
fn optimize_text(report: &mechnet::OptimizeReport) -> String {
    let g = |v: f64| display::significant(v, 6);
    let mut out = String::new();
    for s in &report.studies {
        out.push_str(&format!(
            "study {} (vehicle {}, method {}): {} evaluations in {:.1} ms\n",
            s.study,
            s.vehicle,
            s.method,
            s.evaluations,
            s.seconds * 1e3
        ));
        let width = s.variables.iter().map(|v| v.name.len()).max().unwrap_or(0).max(8);
        out.push_str(&format!(
            "  {:width$}  {:>12}  {:>12}  {:>12}  {:>12}\n",
            "variable", "lower", "upper", "start", "optimum"
        ));
        for v in &s.variables {
            out.push_str(&format!(
                "  {:width$}  {:>12}  {:>12}  {:>12}  {:>12}\n",
                v.name,
                g(v.lower),
                g(v.upper),
                g(v.start),
                g(v.optimum)
            ));
        }
        let o = &s.objective;
        out.push_str(&format!("  minimize {}: start {}, optimum {}", o.measure, g(o.start), g(o.optimum)));
        if let Some(p) = o.predicted {
            out.push_str(&format!(" (surface predicts {})", g(p)));
        }
        out.push_str(&format!(", improvement {:.2} %\n", o.improvement_percent.unwrap_or(0.0)));
        for c in &s.constraints {
            let limits = match (c.lower, c.upper) {
                (Some(l), Some(u)) => format!("in {} .. {}", g(l), g(u)),
                (Some(l), None) => format!(">= {}", g(l)),
                (None, Some(u)) => format!("<= {}", g(u)),
                (None, None) => String::new(),
            };
            out.push_str(&format!(
                "  subject to {} {limits}: start {}, optimum {}",
                c.measure,
                g(c.start),
                g(c.optimum)
            ));
            if let Some(p) = c.predicted {
                out.push_str(&format!(" (surface predicts {})", g(p)));
            }
            out.push_str(if c.satisfied == Some(true) { ", satisfied\n" } else { ", VIOLATED\n" });
        }
        if !s.feasible {
            let surfaces_infeasible = s.constraints.iter().any(|c| c.predicted_satisfied() == Some(false));
            out.push_str(if s.rsm.is_some() && surfaces_infeasible {
                "  even the fitted surfaces find no point within the bounds that satisfies every constraint: \
                 the constraints may contradict each other there; widen the bounds or the limits\n"
            } else if s.rsm.is_some() {
                "  the surface's optimum breaks a constraint of the true model: the quadratic surfaces are \
                 too coarse here; try `--method direct`\n"
            } else {
                "  the optimum breaks a constraint: no point found satisfies them all; widen the bounds or \
                 the limits\n"
            });
        }
    }
    out
}
