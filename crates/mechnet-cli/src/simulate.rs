//! `mechnet simulate`: time responses of vehicles over a road (peaks, RMS, settling) as a
//! table or JSON, the histories as CSV or a plot.

use std::path::{Path, PathBuf};

use clap::Args;
use mechnet::stages::algebra::display;
use mechnet::stages::network::units::Dimension;
use mechnet::{CompileOptions, Override};

use crate::context::{Context, Failure, inputs, rendered};
use crate::flags::{self, parse_override};
use crate::text::table;

#[derive(Args)]
pub(crate) struct SimulateArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// A vehicle (repeatable).
    #[arg(long = "vehicle", value_name = "NAME", required = true)]
    vehicles: Vec<String>,
    /// The road.
    #[arg(long)]
    road: String,
    /// Horizon, e.g. `5s` or `500ms` (default 5 s).
    #[arg(long, default_value = "5s")]
    until: String,
    /// Sample step, e.g. `1ms` (default 1 ms).
    #[arg(long, default_value = "1ms")]
    dt: String,
    /// An output to report (repeatable; default: each model's usual ones).
    #[arg(long = "output", value_name = "NAME")]
    outputs: Vec<String>,
    /// Override a parameter's value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object.
    #[arg(long, conflicts_with = "csv")]
    pub(crate) json: bool,
    /// With --json, include every sample (`t` and `y`).
    #[arg(long, requires = "json")]
    histories: bool,
    /// Write the histories as CSV (`-` for standard output): a time column, then one column
    /// per vehicle and output, each header with its unit.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Write the histories as a plot, SVG or PNG by the extension: a panel per output, the
    /// vehicles overlaid.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    plot: Option<PathBuf>,
}

/// A duration such as `5s`, `0.1ms` or `2` (seconds).
fn duration(flag: &str, text: &str) -> Result<f64, Failure> {
    flags::quantity(&format!("--{flag}"), text, Dimension::TIME, "5s")
}

/// Runs `mechnet simulate`.
pub(crate) fn simulate(cx: &Context, args: &SimulateArgs) -> Result<String, Failure> {
    flags::distinct("--vehicle", &args.vehicles)?;
    flags::distinct("--output", &args.outputs)?;
    let program = cx.load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let module = cx.compile(&program, options)?;
    let options = mechnet::SimulateOptions {
        vehicles: args.vehicles.clone(),
        road: args.road.clone(),
        until: duration("until", &args.until)?,
        dt: duration("dt", &args.dt)?,
        outputs: args.outputs.clone(),
        histories: args.histories || args.csv.is_some() || args.plot.is_some(),
    };
    let report = module.simulate(&options).map_err(|d| rendered(d, &program))?;
    cx.warn(&report.warnings, &program.sources)?;
    if let Some(path) = &args.plot {
        let format = flags::plot_format(path)?;
        let image = mechnet_plot::time(&report, format)
            .map_err(|e| Failure::request(format!("--plot: {e}"), "choose outputs with something to draw"))?;
        cx.write_file("plot", path, &image, &inputs(&args.file, &program))?;
    }
    if let Some(path) = &args.csv {
        // The header names each column's unit: `t (s)`, `car:zs (m)`.
        let mut csv = String::from("t (s)");
        for s in &report.simulations {
            for o in &s.outputs {
                csv.push_str(&format!(",{}:{} ({})", s.vehicle, o.name, mechnet::output_unit(&o.name).unwrap_or("SI")));
            }
        }
        csv.push('\n');
        for (k, t) in report.t.iter().enumerate() {
            csv.push_str(&format!("{t}"));
            for s in &report.simulations {
                for o in &s.outputs {
                    csv.push_str(&format!(",{}", o.y[k]));
                }
            }
            csv.push('\n');
        }
        // `--csv -` writes the CSV to standard output, and nothing else there.
        if path == Path::new("-") {
            return Ok(csv);
        }
        cx.write_file("csv", path, csv.as_bytes(), &inputs(&args.file, &program))?;
    }
    if args.json {
        // The samples were kept for a plot or CSV; the JSON has them only with --histories:
        // `t` once, each output's `y`.
        let mut report = report;
        if !args.histories {
            report.t.clear();
            report.simulations.iter_mut().flat_map(|s| &mut s.outputs).for_each(|o| o.y.clear());
        }
        return Ok(serde_json::to_string_pretty(&report).expect("json") + "\n");
    }
    let mut out = String::new();
    let (mut unsettled, mut no_steady) = (false, false);
    for s in &report.simulations {
        out.push_str(&format!("vehicle {} on road {}\n", s.vehicle, s.road));
        let mut rows = Vec::new();
        for o in &s.outputs {
            let m = &o.summary;
            let settle = match (m.steady_state, m.settling_time) {
                (Some(_), Some(t)) => format!("{t:.3}"),
                (Some(_), None) => {
                    unsettled = true;
                    format!("> {:.3}", report.t.last().copied().unwrap_or(0.0))
                }
                (None, _) => {
                    no_steady = true;
                    "—".to_owned()
                }
            };
            let e = display::engineering;
            rows.push(vec![
                format!("{} ({})", o.name, mechnet::output_unit(&o.name).unwrap_or("SI")),
                e(m.max),
                format!("{:.3}", m.max_time),
                e(m.min),
                format!("{:.3}", m.min_time),
                e(m.peak),
                format!("{:.3}", m.peak_time),
                e(m.rms),
                e(m.final_value),
                settle,
            ]);
        }
        let headers = ["output", "max", "at (s)", "min", "at (s)", "peak", "at (s)", "rms", "final", "settles (s)"];
        out.push_str(&table(&headers.map(str::to_owned), rows.into_iter(), 2, true));
    }
    if unsettled {
        out.push_str(
            "settles > T: still outside 2 % of its steady state when the run ends; simulate longer with --until\n",
        );
    }
    if no_steady {
        out.push_str(
            "settles —: no steady state to settle to (the road still changes at the end of the run, or the car is not asymptotically stable)\n",
        );
    }
    Ok(out)
}
