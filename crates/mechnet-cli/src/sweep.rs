//! `mechnet sweep`: a file's parameter sweeps as a table, CSV or JSON.

use std::path::PathBuf;

use clap::Args;
use mechnet::stages::algebra::display;
use mechnet::sweep::{SweepOptions, SweepReport, SweepResult};
use mechnet::{CompileOptions, Override};

use crate::context::{Context, Failure, inputs, rendered};
use crate::flags::{self, parse_override};

#[derive(Args)]
pub(crate) struct SweepArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// A sweep to run (repeatable; default: all of them).
    #[arg(long = "study", value_name = "NAME")]
    sweeps: Vec<String>,
    /// Worker threads (default: one per core; at most 256); the rows do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Write the rows as CSV to this file (one file: the first sweep's, or the one asked for).
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Plot the first sweep (`.svg` or `.png`): each measure against one varied parameter, or
    /// a heat map over two.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Override a parameter's value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

pub(crate) fn sweep(cx: &Context, args: &SweepArgs) -> Result<String, Failure> {
    let program = cx.load(&args.file)?;
    let module = cx.compile(&program, CompileOptions { overrides: args.overrides.clone(), ..Default::default() })?;
    let options = SweepOptions { sweeps: args.sweeps.clone(), threads: args.threads };
    let report = module.sweep(&options).map_err(|d| rendered(d, &program))?;
    // One file holds one sweep: with several, say which rather than write the first.
    if report.sweeps.len() > 1
        && let Some(flag) = [("csv", &args.csv), ("plot", &args.plot)].iter().find(|(_, p)| p.is_some()).map(|f| f.0)
    {
        let names: Vec<String> = report.sweeps.iter().map(|s| format!("`{}`", s.name)).collect();
        return Err(Failure::request(
            format!("--{flag} writes one sweep, and this run has {}: {}", names.len(), names.join(", ")),
            "choose one with `--study NAME`",
        ));
    }
    if let Some(path) = &args.csv {
        let rows = csv(&report.sweeps[0]);
        // `--csv -` writes the CSV to standard output, and nothing else there.
        if path.as_os_str() == "-" {
            return Ok(rows);
        }
        cx.write_file("csv", path, rows.as_bytes(), &inputs(&args.file, &program))?;
    }
    if let Some(path) = &args.plot {
        let image = mechnet_plot::sweep(&report.sweeps[0], flags::plot_format(path)?).map_err(|e| {
            Failure::request(format!("--plot: {e}"), "plot a sweep of one parameter, or of two on a grid")
        })?;
        cx.write_file("plot", path, &image, &inputs(&args.file, &program))?;
    }
    Ok(if args.json { serde_json::to_string_pretty(&report).expect("reports serialise") + "\n" } else { text(&report) })
}

/// A column's header: `name (unit)`, or the name alone for a pure number.
fn header(c: &mechnet::sweep::Column) -> String {
    if c.unit.is_empty() { c.name.clone() } else { format!("{} ({})", c.name, c.unit) }
}

fn text(report: &SweepReport) -> String {
    let mut out = String::new();
    for s in &report.sweeps {
        out += &format!(
            "sweep {}: vehicle `{}`, {} points ({}), {} stable, {:.3} s\n",
            s.name,
            s.vehicle,
            s.rows.len(),
            s.design.replace('_', " "),
            s.stable,
            s.seconds
        );
        let headers: Vec<String> = s.parameters.iter().chain(&s.measures).map(header).collect();
        let cells: Vec<Vec<String>> = s
            .rows
            .iter()
            .map(|r| {
                let mut row: Vec<String> = r.at.iter().map(|v| display::significant(*v, 6)).collect();
                match &r.values {
                    Some(v) => row.extend(v.iter().map(|v| display::significant(*v, 6))),
                    None => {
                        row.extend(s.measures.iter().map(|_| if r.stable { "no value" } else { "unstable" }.to_owned()))
                    }
                }
                row
            })
            .collect();
        let widths: Vec<usize> = (0..headers.len())
            .map(|j| cells.iter().map(|r| r[j].len()).chain([headers[j].len()]).max().unwrap_or(0))
            .collect();
        let line = |row: &[String]| {
            let padded: Vec<String> = row.iter().zip(&widths).map(|(c, w)| format!("{c:>w$}")).collect();
            format!("  {}\n", padded.join("  "))
        };
        out += &line(&headers);
        for row in &cells {
            out += &line(row);
        }
    }
    out
}

/// One row per point: the parameters, `stable`, then the measures (empty when the point has
/// none); the header names each column's SI unit.
fn csv(s: &SweepResult) -> String {
    let headers: Vec<String> = s
        .parameters
        .iter()
        .map(header)
        .chain(["stable".to_owned()])
        .chain(s.measures.iter().map(header))
        .map(|h| format!("\"{}\"", h.replace('"', "\"\"")))
        .collect();
    let mut out = headers.join(",") + "\n";
    for r in &s.rows {
        let mut cells: Vec<String> = r.at.iter().map(f64::to_string).collect();
        cells.push(r.stable.to_string());
        match &r.values {
            Some(v) => cells.extend(v.iter().map(f64::to_string)),
            None => cells.extend(s.measures.iter().map(|_| String::new())),
        }
        out += &(cells.join(",") + "\n");
    }
    out
}
