//! `mechnet search` and `mechnet merge`: a file's topology searches, whole or one shard, and
//! shard results merged into the ranking an unsharded run gives.

use std::path::PathBuf;

use clap::Args;
use mechnet::search::{SearchOptions, SearchReport};
use mechnet::stages::algebra::display;
use mechnet::{CompileOptions, Override};

use crate::context::{Context, Failure, inputs, rendered, shown, utf8};
use crate::flags::{self, parse_override};
use crate::io;

#[derive(Args)]
pub(crate) struct SearchArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// A search to run (repeatable; default: all of them).
    #[arg(long = "study", value_name = "NAME")]
    searches: Vec<String>,
    /// Worker threads (default: one per core; at most 256); the results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Evaluate one deterministic share of the candidates, `I/N` (1-based); `mechnet merge`
    /// combines the shards' `--json` results.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    shard: Option<(usize, usize)>,
    /// Write the ranking as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Plot the first search (`.svg` or `.png`): a layout search's Pareto front and ranked
    /// candidates, a positive-real search's best of each degree beside the layouts'.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Count the networks and the candidates left after pruning, and stop (to size a run).
    #[arg(long)]
    count: bool,
    /// Override a parameter's value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Args)]
pub(crate) struct MergeArgs {
    /// The `mechnet search --shard I/N --json` results, one file per shard.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Write the ranking as CSV to this file.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let parsed = text.split_once('/').and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if n >= 1 && (1..=n).contains(&i) => Ok((i, n)),
        _ => Err(format!("`{text}` is not a shard I/N with 1 ≤ I ≤ N, e.g. `--shard 2/8`")),
    }
}

pub(crate) fn search(cx: &Context, args: &SearchArgs) -> Result<String, Failure> {
    let program = cx.load(&args.file)?;
    let module = cx.compile(&program, CompileOptions { overrides: args.overrides.clone(), ..Default::default() })?;
    // A progress bar on a terminal, on standard error; none for JSON or a pipe.
    use std::io::IsTerminal;
    let bar = (!args.json && !args.count && std::io::stdout().is_terminal() && std::io::stderr().is_terminal())
        .then(progress_bar);
    let progress = bar.clone().map(|bar| -> mechnet::search::Progress {
        std::sync::Arc::new(move |done, total, best| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
            if let Some(b) = best {
                bar.set_message(format!("best {}", display::significant(b, 5)));
            }
        })
    });
    let options = SearchOptions {
        searches: args.searches.clone(),
        threads: args.threads,
        shard: args.shard,
        count_only: args.count,
        progress,
    };
    let result = module.search(&options);
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let report = result.map_err(|d| rendered(d, &program))?;
    if args.count {
        let lines: Vec<String> = report
            .searches
            .iter()
            .map(|s| match s.max_degree {
                None => {
                    format!("search {}: {} networks, {} candidates after pruning\n", s.name, s.enumerated, s.candidates)
                }
                Some(n) => format!(
                    "search {}: every positive-real admittance of degree 1 to {n}, in {} form{}\n",
                    s.name,
                    s.candidates,
                    if s.candidates == 1 { "" } else { "s" }
                ),
            })
            .collect();
        return Ok(lines.concat());
    }
    if let Some(path) = &args.plot {
        let image = mechnet_plot::search(&report.searches[0], flags::plot_format(path)?).map_err(|e| {
            Failure::request(format!("--plot: {e}"), "give a layout search a constraint: its front is drawn against it")
        })?;
        cx.write_file("plot", path, &image, &inputs(&args.file, &program))?;
    }
    finish(cx, &report, args.json, args.csv.as_ref(), &inputs(&args.file, &program))
}

/// Candidates done, the best objective so far and the time left, redrawn a few times a second.
fn progress_bar() -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::with_draw_target(Some(0), indicatif::ProgressDrawTarget::stderr());
    let style = indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} candidates, {msg} (about {eta} left)")
        .expect("a valid template");
    bar.set_style(style);
    bar.set_message("no feasible candidate yet");
    bar
}

pub(crate) fn merge(cx: &Context, args: &MergeArgs) -> Result<String, Failure> {
    let mut reports = Vec::new();
    for path in &args.files {
        let text = io::read_capped(path, mechnet::stages::syntax::limits::MAX_SOURCE_BYTES)
            .and_then(utf8)
            .map_err(|why| Failure::io(format!("cannot read {}: {why}", shown(path)), "give readable files"))?;
        let report = SearchReport::from_json(&text).map_err(|e| {
            Failure::request(
                format!("{}: {e}", shown(path)),
                "give the JSON each `mechnet search --shard I/N --json` run printed",
            )
        })?;
        reports.push(report);
    }
    let merged = mechnet::search::merge(&reports)
        .map_err(|e| Failure::request(e.to_string(), "give every shard's result once: 1/N, 2/N, … N/N"))?;
    finish(cx, &merged, args.json, args.csv.as_ref(), &args.files)
}

/// The report as text or JSON, the ranking as CSV when asked; exit 1 when a search found no
/// feasible candidate.
fn finish(
    cx: &Context,
    report: &SearchReport,
    json: bool,
    csv: Option<&PathBuf>,
    inputs: &[PathBuf],
) -> Result<String, Failure> {
    // `--csv -` writes the CSV to standard output, and nothing else there.
    let out = match csv {
        Some(path) if path.as_os_str() == "-" => ranking_csv(report),
        Some(path) => {
            cx.write_file("csv", path, ranking_csv(report).as_bytes(), inputs)?;
            report_text(report, json)
        }
        None => report_text(report, json),
    };
    let complete = report.searches.iter().all(|s| s.shards.is_empty());
    if complete && report.searches.iter().any(|s| !s.found()) { Err(Failure::CheckFailed(out)) } else { Ok(out) }
}

fn report_text(report: &SearchReport, json: bool) -> String {
    if json { serde_json::to_string_pretty(report).expect("reports serialise") + "\n" } else { text(report) }
}

fn text(report: &SearchReport) -> String {
    let g = |v: f64| display::significant(v, 5);
    let mut out = String::new();
    for s in &report.searches {
        if let Some(n) = s.max_degree {
            out += &positive_real_text(s, n);
            continue;
        }
        let shard = match &s.shards[..] {
            [] => String::new(),
            [[i, n]] => format!(", shard {i}/{n}"),
            more => format!(", {} shards", more.len()),
        };
        out += &format!(
            "search {}: vehicle `{}`, {} networks, {} candidates after pruning ({} evaluated{shard}), {} feasible; {} model evaluations in {:.2} s\n",
            s.name, s.vehicle, s.enumerated, s.candidates, s.evaluated, s.feasible, s.evaluations, s.seconds
        );
        out += &format!("  minimise {}; the vehicle's own strut: {}\n", s.objective, g(s.baseline));
        if s.ranking.is_empty() {
            out += "  no candidate meets every constraint\n";
        }
        for r in &s.ranking {
            let constraints: Vec<String> =
                r.constraints.iter().map(|c| format!("{} ({})", g(c.value), c.text)).collect();
            out += &format!(
                "  {:>3}. {} = {} ({:+.2} %){}  {}\n",
                r.rank,
                s.objective,
                g(r.objective),
                r.improvement_percent,
                if constraints.is_empty() { String::new() } else { format!("; {}", constraints.join(", ")) },
                rounded(r)
            );
        }
        if let Some(m) = &s.pareto_measure {
            out += &format!("  Pareto front, {} against {m}:\n", s.objective);
            for p in &s.pareto {
                let mark = if p.feasible { "" } else { " (infeasible)" };
                out += &format!("    {} {}  {}{mark}\n", g(p.objective), g(p.measure), p.network);
            }
        }
    }
    out
}

/// A positive-real search's report: each degree's bound, its admittance, its realisation and
/// its gap to the best layout of a layout search run beside it.
fn positive_real_text(s: &mechnet::search::SearchResult, max_degree: usize) -> String {
    let g = |v: f64| display::significant(v, 5);
    let counted = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    let degrees = if max_degree == 1 { "degree 1".to_owned() } else { format!("degree 1 to {max_degree}") };
    let mut out = format!(
        "search {}: vehicle `{}`, every positive-real admittance of {degrees} ({}), {} of {} feasible; {} in {:.2} s\n",
        s.name,
        s.vehicle,
        counted(s.candidates, "form"),
        s.feasible,
        counted(max_degree, "degree"),
        counted(s.evaluations, "model evaluation"),
        s.seconds
    );
    out += &format!("  minimise {}; the vehicle's own strut: {}\n", s.objective, g(s.baseline));
    // Coefficients to 6 significant digits, D monic (the JSON has them exactly).
    let poly = |c: &[f64]| {
        display::signed_sum(
            c.iter()
                .enumerate()
                .rev()
                .filter(|(_, c)| **c != 0.0)
                .map(|(p, c)| (*c < 0.0, display::term(&short(c.abs()), p))),
        )
    };
    for d in &s.degrees {
        let constraints: Vec<String> = d.constraints.iter().map(|c| format!("{} ({})", g(c.value), c.text)).collect();
        // The bound against the best layout of degree at most its own (its question), and
        // against the best layout when that is of a higher degree.
        let relative = |p: f64, what: &str| match p {
            p if p.abs() < 5e-3 => format!(", as good as {what}"),
            p if p > 0.0 => format!(", {p:.2} % below {what}"),
            p => format!(", {:.2} % above {what}", -p),
        };
        let mut gap = d
            .degree_gap_percent
            .map_or(String::new(), |p| relative(p, &format!("the best layout of degree <= {}", d.degree_limit)));
        if let (Some(p), Some(l)) = (d.gap_percent, &s.layouts)
            && l.best.degree > d.degree_limit
        {
            gap += &format!("; the best layout, of degree {}, is {:.2} % better", l.best.degree, -p);
        }
        let feasible = if d.feasible { "" } else { " (infeasible)" };
        let limited = if d.limited_by_range {
            " (limited by the parameters' widest range: the best point within it, not a bound)"
        } else {
            ""
        };
        out += &format!(
            "  degree <= {}: {} = {} ({:+.2} %{gap}){}{feasible}{limited}\n",
            d.degree_limit,
            s.objective,
            g(d.objective),
            d.improvement_percent,
            if constraints.is_empty() { String::new() } else { format!("; {}", constraints.join(", ")) },
        );
        let verdict = if d.positive_real { "positive-real (exact)" } else { "NOT positive-real" };
        out += &format!(
            "    Q(s) = {}, degree {}, {verdict}\n",
            display::ratio(poly(&d.admittance.num), poly(&d.admittance.den)),
            d.degree
        );
        let r = &d.realisation;
        let kind = if r.series_parallel { "series-parallel" } else { "bridge" };
        let proof = if r.exact { "exactly" } else { "to its 17-digit values" };
        out += &format!(
            "    realised {proof} by {} ({}, {}, {}; {kind}, {}), its values here to 5 digits:\n",
            counted(r.elements, "element"),
            counted(r.springs, "spring"),
            counted(r.dampers, "damper"),
            counted(r.inerters, "inerter"),
            r.method
        );
        for line in r.mnet.lines() {
            out += &format!("      {}\n", rounded_literals(line));
        }
    }
    if let Some(stop) = &s.stopped {
        out += &format!("  degree <= {}: not found: {}\n", stop.degree, stop.reason);
    }
    if let Some(l) = &s.layouts {
        let run = l.run_for_comparison.map_or(String::new(), |t| format!(" (run for this comparison: {t:.2} s)"));
        out += &format!(
            "  beside search `{}`{run}: its best layout, of degree {}, {} = {}  {}\n",
            l.search,
            l.best.degree,
            s.objective,
            g(l.best.objective),
            rounded_literals(&l.best.network)
        );
        for p in &l.by_degree {
            out +=
                &format!("    its best of degree {}: {}  {}\n", p.degree, g(p.objective), rounded_literals(&p.network));
        }
    }
    out
}

/// A coefficient to 6 significant digits, without trailing zeros.
fn short(v: f64) -> String {
    let shown = display::significant(v, 6);
    match shown.split_once('e') {
        Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
        None if shown.contains('.') => shown.trim_end_matches('0').trim_end_matches('.').to_owned(),
        _ => shown,
    }
}

/// A line of `.mnet` text with each element's value literal, `(VALUE UNIT)` with VALUE a
/// decimal or a fraction, written to 5 significant digits (the JSON has the text in full).
fn rounded_literals(line: &str) -> String {
    let mut out = String::new();
    let mut rest = line;
    while let Some(at) = rest.find('(') {
        out += &rest[..=at];
        rest = &rest[at + 1..];
        let Some((value, after)) = rest.split_once(' ') else { continue };
        let parsed = match value.split_once('/') {
            Some((n, d)) => n.parse::<f64>().ok().zip(d.parse::<f64>().ok()).map(|(n, d)| n / d),
            None => value.parse::<f64>().ok(),
        };
        if let Some(v) = parsed.filter(|v| v.is_finite() && *v > 0.0) {
            out += &display::significant(v, 5);
            out.push(' ');
            rest = after;
        }
    }
    out + rest
}

/// The candidate's network with its values to 5 significant digits (the JSON has them in full).
fn rounded(r: &mechnet::search::Ranked) -> String {
    let mut values = r.values.iter().peekable();
    r.shape
        .split(' ')
        .map(|token| {
            let open = token.len() - token.trim_start_matches('(').len();
            let close = token.len() - token.trim_end_matches(')').len();
            let word = &token[open..token.len() - close];
            match values.next_if(|v| v.element == word) {
                Some(v) => format!(
                    "{}{word}({} {}){}",
                    &token[..open],
                    display::significant(v.value, 5),
                    v.unit,
                    &token[token.len() - close..]
                ),
                None => token.to_owned(),
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// One row per ranked candidate of every search.
fn ranking_csv(report: &SearchReport) -> String {
    // Constraints as written and their values at the candidate, in two columns (each
    // `; `-separated, in the same order), so that a value reads as a number.
    let mut out =
        String::from("search,rank,objective,value,improvement_percent,constraints,constraint_values,network\n");
    let quote = |t: &str| format!("\"{}\"", t.replace('"', "\"\""));
    let mut row = |s: &mechnet::search::SearchResult,
                   rank: String,
                   objective: f64,
                   improvement: f64,
                   constraints: &[mechnet::search::ConstraintValue],
                   network: &str| {
        let texts: Vec<&str> = constraints.iter().map(|c| c.text.as_str()).collect();
        let values: Vec<String> = constraints.iter().map(|c| c.value.to_string()).collect();
        out += &format!(
            "{},{rank},{},{objective},{improvement},{},{},{}\n",
            quote(&s.name),
            quote(&s.objective),
            quote(&texts.join("; ")),
            quote(&values.join("; ")),
            quote(network)
        );
    };
    for s in &report.searches {
        // A positive-real search's rows: one per degree, its rank `degree<=N`, its network the
        // realisation's text.
        for d in &s.degrees {
            let rank = format!("degree<={}", d.degree_limit);
            row(s, rank, d.objective, d.improvement_percent, &d.constraints, &d.realisation.mnet);
        }
        for r in &s.ranking {
            row(s, r.rank.to_string(), r.objective, r.improvement_percent, &r.constraints, &r.network);
        }
    }
    out
}
