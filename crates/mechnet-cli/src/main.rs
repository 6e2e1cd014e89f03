//! The `mechnet` command line. The only place that reads files, prints, and sets exit codes:
//! 0 when all is well, 1 when a check failed, 2 when the input is bad.

mod check;
mod io;
mod search;
mod sweep;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use mechnet::report::CompileReport;
use mechnet::stages::algebra::display;
use mechnet::{CompileOptions, CompiledNetwork, Override};

/// Compile mechanical networks of springs, dampers and inerters.
#[derive(Parser)]
#[command(name = "mechnet", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// `--deny warnings`: treat warnings (implausible values) as errors, exit 2.
    #[arg(long, global = true, value_name = "warnings", value_parser = ["warnings"])]
    deny: Option<String>,
    /// The folder imports and tables must lie in (default: the nearest folder above each
    /// file holding `.git` or `mechnet.toml`, else the current folder).
    #[arg(long, global = true, value_name = "DIR")]
    root: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Reduce every network of a file to its admittance Q(s), symbolic and exact.
    Compile(CompileArgs),
    /// Positive-realness of every network; poles, stability and frequency responses of vehicles.
    Analyze(AnalyzeArgs),
    /// Time responses of vehicles over a road: peaks, RMS, settling; JSON or CSV histories.
    Simulate(SimulateArgs),
    /// Name what a file declares: parameters (value, unit, bounds), networks, vehicles
    /// (model), roads and studies, with their kinds.
    List(ListArgs),
    /// Run a file's `optimize` studies: the optimum parameters, the objective there, the
    /// improvement over the declared values. Exits 1 when an optimum breaks a constraint.
    Optimize(OptimizeArgs),
    /// Compile every file given (a folder: every `.mnet` file under it) and run its `check`
    /// blocks, as a test runner does. Exits 0 when every check passes, 1 when one fails, 2
    /// when a file does not compile.
    Check(CheckArgs),
    /// Export a network or a quarter car as a SPICE netlist (force-current analogy, with an
    /// `.ac` analysis), or a vehicle's state-space model as a MATLAB/Octave script or JSON.
    Export(ExportArgs),
    /// Run a file's `search` blocks: every series-parallel network within the element
    /// limits as the vehicle's strut, its values optimised, ranked. Exits 1 when no candidate
    /// meets the constraints.
    Search(search::SearchArgs),
    /// Merge the `--json` results of `mechnet search --shard I/N` runs into the ranking an
    /// unsharded run gives.
    Merge(search::MergeArgs),
    /// Run a file's `sweep` blocks: every measure at every point of a grid (or a Latin
    /// hypercube) of parameter values, as a table, CSV or JSON.
    Sweep(sweep::SweepArgs),
}

/// What `export --to` writes.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ExportTo {
    /// A SPICE netlist.
    Spice,
    /// A MATLAB/Octave script.
    Matlab,
    /// The state space as JSON.
    Json,
}

impl ExportTo {
    /// As written on the command line.
    fn name(self) -> &'static str {
        match self {
            ExportTo::Spice => "spice",
            ExportTo::Matlab => "matlab",
            ExportTo::Json => "json",
        }
    }
}

/// How `check` reports besides its text.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum CheckFormat {
    /// As test runners print.
    Text,
    /// GitHub workflow commands too.
    Github,
}

/// `optimize --method`: a study method, as the library names them.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum MethodArg {
    /// The paper's response surfaces.
    Rsm,
    /// Multi-start COBYLA on the true model.
    Direct,
}

impl MethodArg {
    fn method(self) -> mechnet::Method {
        match self {
            MethodArg::Rsm => mechnet::Method::Rsm,
            MethodArg::Direct => mechnet::Method::Direct,
        }
    }
}

#[derive(Args)]
struct ExportArgs {
    file: PathBuf,
    /// The network to export (`--to spice`).
    #[arg(long, conflicts_with = "vehicle", required_unless_present = "vehicle")]
    network: Option<String>,
    /// The vehicle to export.
    #[arg(long)]
    vehicle: Option<String>,
    /// What to write.
    #[arg(long, value_enum)]
    to: ExportTo,
    /// The SPICE AC sweep, `LO:HI` in Hz (20 points a decade).
    #[arg(long, default_value = "0.1:100")]
    hz: String,
    /// The file ngspice's `wrdata` writes the sweep to (frequency, real, imaginary).
    #[arg(long, value_name = "FILE")]
    wrdata: Option<String>,
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
}

#[derive(Args)]
struct CheckArgs {
    /// Files, or folders searched for `.mnet` files.
    #[arg(required = true, value_name = "PATH")]
    paths: Vec<PathBuf>,
    /// Print a JSON report instead of text.
    #[arg(long)]
    json: bool,
    /// Also write a JUnit XML report to this file.
    #[arg(long, value_name = "FILE.xml")]
    junit: Option<PathBuf>,
    /// `github`: print GitHub workflow commands (`::error file=…,line=…::…`) for each failure.
    #[arg(long, value_enum, default_value_t = CheckFormat::Text)]
    format: CheckFormat,
    /// Set a parameter in every file, e.g. `--set k=25kN/m`.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
}

#[derive(Args)]
struct ListArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// Override a parameter's value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct OptimizeArgs {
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
    json: bool,
}

#[derive(Args)]
struct SimulateArgs {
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
    json: bool,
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

#[derive(Args)]
struct AnalyzeArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// A vehicle to analyse (repeatable).
    #[arg(long = "vehicle", value_name = "NAME")]
    vehicles: Vec<String>,
    /// A response INPUT:OUTPUT, e.g. `zr:zs_acc` (repeatable; default: each model's usual ones).
    #[arg(long = "response", value_name = "INPUT:OUTPUT")]
    responses: Vec<String>,
    /// Frequencies in Hz: a list `1,2,5,10` or a range `1:20:200` (200 points, ends included).
    #[arg(long, conflicts_with = "hz_log")]
    hz: Option<String>,
    /// A log-spaced range, e.g. `0.1:100:400` (default `0.5:50:200`).
    #[arg(long = "hz-log")]
    hz_log: Option<String>,
    /// Override a parameter's value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    json: bool,
    /// Write the responses as a Bode plot (magnitude and phase), SVG or PNG by the extension.
    #[arg(long, value_name = "FILE.svg|FILE.png")]
    plot: Option<PathBuf>,
    /// Also print each vehicle's state-space matrices A, B, C, D with the names of states,
    /// inputs and outputs (in the JSON too, as `state_space`).
    #[arg(long)]
    state_space: bool,
    /// Road roughness κ in m³/cycle, e.g. `5e-7` or `5e-7 m^3`: report the indices J1 (RMS body
    /// acceleration) and J3 (RMS dynamic tyre load) under a white-noise road velocity; needs --speed.
    #[arg(long, requires = "speed")]
    roughness: Option<String>,
    /// Speed for the white-road indices, e.g. `25`, `25 m/s` or `90 km/h`.
    #[arg(long, requires = "roughness")]
    speed: Option<String>,
}

#[derive(Args)]
struct CompileArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// Only this network (repeatable).
    #[arg(long = "network", value_name = "NAME")]
    networks: Vec<String>,
    /// Override a parameter's value, e.g. `--set k=25000` or `--set k=25kN/m` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
    /// Skip the symbolic form (for very large networks).
    #[arg(long)]
    numeric_only: bool,
}

/// A command-line value with an optional unit, in SI: `25`, `25 m/s`, `90 km/h`.
fn quantity_arg(
    flag: &str,
    text: &str,
    need: mechnet::stages::network::units::Dimension,
    example: &str,
) -> Result<f64, Failure> {
    let bad =
        |why: String| Failure::request(format!("{flag} {text}: {why}"), format!("write a value such as `{example}`"));
    let q = mechnet::ast_quantity(text).map_err(|d| bad(d.message))?;
    let (value, dim) = mechnet::stages::network::units::resolve_quantity(&q).map_err(|d| bad(d.message))?;
    if dim.is_some_and(|d| d != need) {
        return Err(bad(format!("expected {}, e.g. `{example}`", need.describe())));
    }
    Ok(mechnet::stages::algebra::display::f64_from_rational(&value))
}

/// The plot format `path`'s extension names (`.svg` or `.png`).
fn plot_format(path: &Path) -> Result<mechnet_plot::Format, Failure> {
    mechnet_plot::Format::from_path(path)
        .map_err(|e| Failure::request(format!("--plot: {e}"), "write --plot FILE.svg or --plot FILE.png"))
}

/// Refuses a name given twice to a repeatable flag (it would be analysed twice).
fn distinct(flag: &str, names: &[String]) -> Result<(), Failure> {
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(Failure::request(format!("{flag} {name} is given twice"), format!("give each {flag} once")));
        }
    }
    Ok(())
}

fn parse_override(text: &str) -> Result<Override, String> {
    let (name, value) = text.split_once('=').ok_or_else(|| format!("expected NAME=VALUE, got `{text}`"))?;
    Ok(Override { name: name.trim().to_owned(), value: value.trim().to_owned() })
}

/// How a run ends.
enum Failure {
    /// Bad input.
    BadInput(Errors),
    /// The run worked but a check failed: the report to print.
    CheckFailed(String),
    /// Part of the run failed on bad input: the report of the rest (which lists the errors
    /// too), then the errors.
    BadInputAfter(String, Errors),
}

impl Failure {
    /// The diagnostics it carries (a report's errors, when it has a report).
    fn diagnostics(self) -> Vec<mechnet::Diagnostic> {
        match self {
            Failure::BadInput(e) | Failure::BadInputAfter(_, e) => e.diagnostics,
            Failure::CheckFailed(_) => Vec::new(),
        }
    }

    /// Bad input of the command line itself (a flag's value), not located in a file.
    fn request(message: impl Into<String>, help: impl Into<String>) -> Failure {
        Failure::BadInput(Errors::unlocated(mechnet::Code::BadRequest, message, help))
    }

    /// A file that cannot be read or written.
    fn io(message: impl Into<String>, help: impl Into<String>) -> Failure {
        Failure::BadInput(Errors::unlocated(mechnet::Code::Io, message, help))
    }

    /// Diagnostics located in the files of `sources`.
    fn at(diagnostics: Vec<mechnet::Diagnostic>, sources: &mechnet::Sources) -> Failure {
        Failure::BadInput(Errors::at(diagnostics, sources))
    }
}

/// How a file is named in messages: standard input (`-`) as `<stdin>`.
fn shown(path: &Path) -> String {
    if path == Path::new("-") { "<stdin>".to_owned() } else { mechnet::escape_name(&path.display().to_string()) }
}

/// The errors of a run, and the files their spans point into when they point anywhere.
struct Errors {
    diagnostics: Vec<mechnet::Diagnostic>,
    sources: Option<mechnet::Sources>,
}

impl Errors {
    fn unlocated(code: mechnet::Code, message: impl Into<String>, help: impl Into<String>) -> Errors {
        let d = mechnet::Diagnostic::unlocated(code, message).with_help(help);
        Errors { diagnostics: vec![d], sources: None }
    }

    fn at(diagnostics: Vec<mechnet::Diagnostic>, sources: &mechnet::Sources) -> Errors {
        Errors { diagnostics, sources: Some(sources.clone()) }
    }

    /// As a terminal shows them: located ones with the source line and a caret.
    fn text(&self) -> String {
        match &self.sources {
            Some(sources) => mechnet::render_in(&self.diagnostics, sources),
            None => self.diagnostics.iter().map(|d| format!("{d}\n")).collect(),
        }
    }

    /// `{"schema": "mechnet/1", "diagnostics": [...]}`, what `--json` prints on standard
    /// output when a run fails on bad input.
    fn json(&self) -> String {
        let doc = match &self.sources {
            Some(sources) => mechnet::DiagnosticsReport::in_sources(&self.diagnostics, sources),
            None => mechnet::DiagnosticsReport::new(&self.diagnostics, None, None),
        };
        serde_json::to_string_pretty(&doc).expect("diagnostics serialise") + "\n"
    }
}

/// Whether `--deny warnings` was given; set once, at start.
static DENY_WARNINGS: std::sync::OnceLock<bool> = std::sync::OnceLock::new();

/// `--root DIR`, when given; set once, at start.
static ROOT: std::sync::OnceLock<Option<PathBuf>> = std::sync::OnceLock::new();

fn main() -> ExitCode {
    let cli = Cli::parse();
    DENY_WARNINGS.get_or_init(|| cli.deny.is_some());
    ROOT.get_or_init(|| cli.root.clone());
    let json = match &cli.command {
        Command::Compile(args) => args.json,
        Command::Analyze(args) => args.json,
        Command::Simulate(args) => args.json,
        Command::Optimize(args) => args.json,
        Command::List(args) => args.json,
        Command::Check(args) => args.json,
        Command::Export(args) => args.to == ExportTo::Json,
        Command::Search(args) => args.json,
        Command::Merge(args) => args.json,
        Command::Sweep(args) => args.json,
    };
    let result = match cli.command {
        Command::Compile(args) => compile(&args),
        Command::Analyze(args) => analyze(&args),
        Command::Simulate(args) => simulate(&args),
        Command::Optimize(args) => optimize(&args),
        Command::List(args) => list(&args),
        Command::Check(args) => check_files(&args),
        Command::Export(args) => export(&args),
        Command::Search(args) => search::search(&args),
        Command::Merge(args) => search::merge(&args),
        Command::Sweep(args) => sweep::sweep(&args),
    };
    let (out, code) = match result {
        Ok(out) => (out, ExitCode::SUCCESS),
        // With --json the errors go to standard output as JSON too, so that a program
        // reading it need not parse text.
        Err(Failure::BadInput(errors)) => {
            io::write_stderr(&errors.text());
            if !json {
                return ExitCode::from(2);
            }
            (errors.json(), ExitCode::from(2))
        }
        Err(Failure::CheckFailed(out)) => (out, ExitCode::from(1)),
        Err(Failure::BadInputAfter(out, errors)) => {
            io::write_stderr(&errors.text());
            (out, ExitCode::from(2))
        }
    };
    match io::write_stdout(&out) {
        io::Written::Done | io::Written::Closed => code,
        io::Written::Failed(message) => {
            io::write_stderr(&message);
            ExitCode::from(2)
        }
    }
}

/// Reads a source file, refusing what is too large, not UTF-8 text, or outside `root`: a
/// regular file must lie inside it; a stream given by name (a FIFO, `/dev/stdin`) is read as
/// it is.
fn read_source(path: &Path, root: &io::Root) -> Result<mechnet::Loaded, Failure> {
    let help = format!(
        "mechnet reads UTF-8 network files of at most {} bytes",
        mechnet::stages::syntax::limits::MAX_SOURCE_BYTES
    );
    let cannot = |why: String| Failure::io(format!("cannot read {}: {why}", shown(path)), help.clone());
    if path == Path::new("-") {
        let bytes = io::read_stdin_capped(mechnet::stages::syntax::limits::MAX_SOURCE_BYTES).map_err(cannot)?;
        let text = utf8(bytes).map_err(cannot)?;
        return Ok(mechnet::Loaded::new("<stdin>", text));
    }
    // A stream given by name; a link to one committed in the project is confined as any file.
    let explicit = ROOT.get().and_then(Option::as_deref);
    let stream = std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
        && io::committed_link_escapes(path, explicit).is_none();
    if !stream {
        return read_text(path, root).map_err(cannot);
    }
    let bytes = io::read_capped(path, mechnet::stages::syntax::limits::MAX_SOURCE_BYTES).map_err(cannot)?;
    Ok(mechnet::Loaded { identity: shown(path), text: utf8(bytes).map_err(cannot)? })
}

/// Bytes as text, or where the first byte that is not UTF-8 lies (never what the file holds).
fn utf8(bytes: Vec<u8>) -> Result<String, String> {
    String::from_utf8(bytes).map_err(|e| {
        let valid = std::str::from_utf8(&e.as_bytes()[..e.utf8_error().valid_up_to()]).expect("valid up to here");
        let (line, column) = mechnet::line_and_column(valid, valid.len());
        format!("it is not UTF-8 text (an invalid byte at line {line}, column {column})")
    })
}

/// A diagnostic about the program, as bad input.
fn rendered(d: mechnet::Diagnostic, program: &mechnet::Program) -> Failure {
    Failure::at(vec![d], &program.sources)
}

/// Reads the source file at `path` and every file it imports or names (a relative path is
/// relative to the folder of the file that names it), each capped and checked as UTF-8.
fn load(path: &Path) -> Result<mechnet::Program, Failure> {
    let explicit = ROOT.get().and_then(Option::as_deref);
    let root = io::Root::of(path, explicit).map_err(|why| {
        Failure::io(format!("cannot find the project root of {}: {why}", shown(path)), "pass --root DIR")
    })?;
    let source = read_source(path, &root)?;
    // The path as it is, to resolve imports against; every report escapes it when shown.
    let name = if path == Path::new("-") { "<stdin>".to_owned() } else { path.display().to_string() };
    Ok(mechnet::Program::load(&name, source, &mut |p: &str| read_text(Path::new(p), &root)))
}

/// Compiles a program, printing its warnings.
fn compile_source(program: &mechnet::Program, options: CompileOptions) -> Result<mechnet::Module, Failure> {
    let module = mechnet::compile_program(program, &options).map_err(|d| Failure::at(d, &program.sources))?;
    warn(&module.warnings, &program.sources)?;
    Ok(module)
}

/// Prints warnings on standard error, or, with `--deny warnings`, fails with them as errors.
fn warn(warnings: &[mechnet::Diagnostic], sources: &mechnet::Sources) -> Result<(), Failure> {
    if warnings.is_empty() {
        return Ok(());
    }
    if DENY_WARNINGS.get().copied().unwrap_or(false) {
        return Err(Failure::at(warnings.iter().cloned().map(mechnet::Diagnostic::denied).collect(), sources));
    }
    io::write_stderr(&Errors::at(warnings.to_vec(), sources).text());
    Ok(())
}

/// A regular file the run reads (the source, an import, a table): inside `root`, within the
/// source size limit, UTF-8, known by its canonical path.
fn read_text(path: &Path, root: &io::Root) -> Result<mechnet::Loaded, String> {
    let canonical = root.admit(path)?;
    let bytes = io::read_capped(&canonical, mechnet::stages::syntax::limits::MAX_SOURCE_BYTES)?;
    Ok(mechnet::Loaded { identity: canonical.display().to_string(), text: utf8(bytes)? })
}

/// The files a run reads: the source and the files it imports and names, which no output
/// may replace (every output flag of every command is checked against them).
fn inputs(path: &Path, program: &mechnet::Program) -> Vec<PathBuf> {
    std::iter::once(path.to_owned()).chain(program.identities().into_iter().skip(1).map(PathBuf::from)).collect()
}

/// Writes an output file a flag names, never over one of `inputs`.
fn write_file(flag: &str, path: &Path, contents: &[u8], inputs: &[PathBuf]) -> Result<(), Failure> {
    io::write_output(path, contents, inputs, ROOT.get().and_then(Option::as_deref)).map_err(|why| {
        Failure::io(format!("--{flag}: {why}"), "choose a path in a writable folder that is not an input")
    })
}

fn compile(args: &CompileArgs) -> Result<String, Failure> {
    let program = load(&args.file)?;
    // Check the names first, so that a typo is reported without reducing anything.
    let declared = program.network_names();
    for wanted in &args.networks {
        if !declared.contains(wanted) {
            let names: Vec<String> = declared.iter().map(|n| format!("`{n}`")).collect();
            return Err(Failure::request(
                format!("--network {wanted}: no network named `{wanted}` in {}", shown(&args.file)),
                format!("its networks are {}", names.join(", ")),
            ));
        }
    }
    let options = CompileOptions {
        overrides: args.overrides.clone(),
        numeric_only: args.numeric_only,
        networks: args.networks.clone(),
        ..Default::default()
    };
    let module = compile_source(&program, options)?;
    if args.json {
        let report = CompileReport::new(&module, &args.networks);
        return Ok(serde_json::to_string_pretty(&report).expect("reports serialise") + "\n");
    }
    let mut out = String::new();
    for n in module.networks.iter().filter(|n| args.networks.is_empty() || args.networks.contains(&n.network.name)) {
        out.push_str(&network_text(n));
    }
    Ok(out)
}

fn list(args: &ListArgs) -> Result<String, Failure> {
    let program = load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let listing = mechnet::list_program(&program, &options).map_err(|d| Failure::at(d, &program.sources))?;
    if args.json {
        return Ok(serde_json::to_string_pretty(&listing).expect("listings serialise") + "\n");
    }
    let mut out = String::new();
    let mut section = |title: &str, rows: Vec<(String, String)>| {
        if rows.is_empty() {
            return;
        }
        let width = rows.iter().map(|(name, _)| name.chars().count()).max().unwrap_or(0);
        out.push_str(&format!("{title}\n"));
        for (name, what) in rows {
            out.push_str(&format!("  {name:width$}  {what}\n"));
        }
    };
    let with_unit = |v: f64, unit: &Option<String>| match unit.as_deref() {
        Some(u) if !u.is_empty() => format!("{} {u}", display::f64_number(v)),
        _ => display::f64_number(v),
    };
    section(
        "parameters",
        listing
            .parameters
            .iter()
            .map(|p| {
                let mut what = with_unit(p.value, &p.unit);
                if p.unit.is_none() {
                    what.push_str(" (SI; no unit and no use gives it a dimension)");
                }
                if let Some([lo, hi]) = p.bounds {
                    what.push_str(&format!("  in {} .. {}", with_unit(lo, &p.unit), with_unit(hi, &p.unit)));
                }
                (p.name.clone(), what)
            })
            .collect(),
    );
    section(
        "networks",
        listing
            .networks
            .iter()
            .map(|n| {
                let plural = if n.elements == 1 { "" } else { "s" };
                (n.name.clone(), format!("{}, {} element{plural}", n.form, n.elements))
            })
            .collect(),
    );
    section(
        "vehicles",
        listing
            .vehicles
            .iter()
            .map(|v| (v.name.clone(), format!("{}, strut {}", v.model, v.struts.join(" / "))))
            .collect(),
    );
    section("roads", listing.roads.iter().map(|r| (r.name.clone(), r.kind.to_owned())).collect());
    section("studies", listing.studies.iter().map(|s| (s.name.clone(), s.kind.to_owned())).collect());
    section("checks", listing.checks.iter().map(|s| (s.name.clone(), s.kind.to_owned())).collect());
    Ok(out)
}

fn analyze(args: &AnalyzeArgs) -> Result<String, Failure> {
    distinct("--vehicle", &args.vehicles)?;
    distinct("--response", &args.responses)?;
    let program = load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let module = compile_source(&program, options)?;
    let grid = match (&args.hz, &args.hz_log) {
        (Some(h), _) => mechnet::FrequencyGrid::parse(h, false),
        (_, Some(h)) => mechnet::FrequencyGrid::parse(h, true),
        _ => Ok(mechnet::FrequencyGrid::default()),
    }
    .map_err(|e| Failure::request(format!("--hz: {e}"), "write a list `1,2,5` or a range `1:20:200` in Hz"))?;
    let mut responses = Vec::new();
    for r in &args.responses {
        let (i, o) = r.split_once(':').ok_or_else(|| {
            Failure::request(format!("--response {r}: not INPUT:OUTPUT"), "write INPUT:OUTPUT, e.g. zr:zs_acc")
        })?;
        responses.push((i.to_owned(), o.to_owned()));
    }
    let white_road = match (&args.roughness, &args.speed) {
        (Some(kappa), Some(v)) => {
            let kappa = quantity_arg(
                "--roughness",
                kappa,
                mechnet::stages::network::units::Dimension::new(0, 3, 0),
                "5e-7 m^3",
            )?;
            let speed = quantity_arg("--speed", v, mechnet::stages::network::units::Dimension::VELOCITY, "25 m/s")?;
            if !(kappa > 0.0 && speed > 0.0) {
                return Err(Failure::request(
                    "--roughness and --speed must be positive",
                    "a typical road has κ = 5e-7 m^3 at 25 m/s",
                ));
            }
            Some((kappa, speed))
        }
        _ => None,
    };
    let options = mechnet::AnalyzeOptions {
        vehicles: args.vehicles.clone(),
        responses,
        grid,
        white_road,
        state_space: args.state_space,
    };
    let report = mechnet::analyze(&module, &options).map_err(|d| rendered(d, &program))?;
    if let Some(path) = &args.plot {
        let format = plot_format(path)?;
        let image = mechnet_plot::bode(&report.vehicles, format).map_err(|e| {
            Failure::request(format!("--plot: {e}"), "choose frequencies and responses with something to draw")
        })?;
        write_file("plot", path, &image, &inputs(&args.file, &program))?;
    }
    if args.json {
        return Ok(serde_json::to_string_pretty(&report).expect("reports serialise") + "\n");
    }
    let mut out = String::from("networks\n");
    let width = report.networks.iter().map(|n| n.name.len()).max().unwrap_or(0);
    for n in &report.networks {
        out.push_str(&format!("  {:width$}  {}\n", n.name, verdict_text(&n.verdict)));
    }
    if args.vehicles.is_empty() && !module.vehicles.is_empty() {
        let names: Vec<String> =
            module.vehicles.iter().map(|v| format!("{} ({})", v.vehicle.name, v.vehicle.model.keyword())).collect();
        out.push_str(&format!("\nvehicles: {}\n  analyse one with --vehicle NAME (repeatable)\n", names.join(", ")));
    }
    for v in &report.vehicles {
        out.push_str(&format!("\nvehicle {}: {}, {} states, {}\n", v.name, v.model, v.states, v.stability));
        out.push_str(&format!("  {}\n", v.stability_detail.cause));
        for s in &v.struts {
            let side = s.side.map_or(String::new(), |side| format!(" ({side})"));
            out.push_str(&format!("  strut {}{side}: {}\n", s.name, verdict_text(&s.verdict)));
        }
        if let Some(ix) = &v.indices {
            let shown = |x: Option<f64>, unit: &str| {
                x.map_or("unbounded".to_owned(), |x| format!("{} {unit}", display::engineering(x)))
            };
            out.push_str(&format!(
                "  white road (κ = {} m³/cycle, V = {} m/s): J1 = {} (RMS body acceleration), J3 = {} (RMS dynamic tyre load)\n",
                display::engineering(ix.kappa),
                display::engineering(ix.speed),
                shown(ix.j1, "m/s²"),
                shown(ix.j3, "N")
            ));
            for u in &ix.unbounded {
                out.push_str(&format!("    {} is unbounded: {}\n", u.index, u.reason));
            }
        }
        out.push_str("  poles (1/s)                       frequency   damping ratio\n");
        for p in v.poles.iter().filter(|p| p.im >= 0.0) {
            let w = p.re.hypot(p.im);
            let pole = if p.im > 0.0 { format!("{:.4} ± {:.4}j", p.re, p.im) } else { format!("{:.4}", p.re) };
            let zeta = if w > 0.0 { format!("{:.4}", -p.re / w) } else { "—".into() };
            out.push_str(&format!("    {pole:<32}  {:>7.3} Hz   {zeta}\n", w / (2.0 * std::f64::consts::PI)));
        }
        if args.state_space {
            let m = &module.vehicle(&v.name).expect("analysed").model;
            out.push_str(&state_space_text(m));
        }
        let every_point = args.hz.is_some() || args.hz_log.is_some();
        for r in &v.responses {
            let unit = mechnet::response_unit(&r.input, &r.output);
            match &r.peak {
                Some(p) => out.push_str(&format!(
                    "  response {} → {}: peak {} {unit} ({:.2} dB) at {} Hz\n",
                    r.input,
                    r.output,
                    display::engineering(p.magnitude),
                    p.db,
                    display::engineering(p.hz)
                )),
                None => out.push_str(&format!("  response {} → {}\n", r.input, r.output)),
            }
            // Without an explicit grid, a dozen rows of the default 200 points.
            let step = if every_point { 1 } else { (r.hz.len() / 12).max(1) };
            let rows = (0..r.hz.len()).step_by(step).map(|i| {
                // A gain of exactly 0 is −∞ dB; a pole on the axis is an unbounded gain.
                let db = match r.db[i] {
                    d if d == f64::NEG_INFINITY => "−∞".to_owned(),
                    d if d == f64::INFINITY => "∞".to_owned(),
                    d => format!("{d:.3}"),
                };
                vec![
                    display::engineering(r.hz[i]),
                    display::engineering(r.magnitude[i]),
                    db,
                    format!("{:.2}", r.phase_deg[i]),
                ]
            });
            let headers = ["frequency (Hz)".to_owned(), format!("|H| ({unit})"), "dB".into(), "phase (deg)".into()];
            out.push_str(&table(&headers, rows, 4, false));
        }
    }
    Ok(out)
}

/// A duration such as `5s`, `0.1ms` or `2` (seconds).
fn duration(flag: &str, text: &str) -> Result<f64, Failure> {
    quantity_arg(&format!("--{flag}"), text, mechnet::stages::network::units::Dimension::TIME, "5s")
}

fn simulate(args: &SimulateArgs) -> Result<String, Failure> {
    distinct("--vehicle", &args.vehicles)?;
    distinct("--output", &args.outputs)?;
    let program = load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let module = compile_source(&program, options)?;
    let options = mechnet::SimulateOptions {
        vehicles: args.vehicles.clone(),
        road: args.road.clone(),
        until: duration("until", &args.until)?,
        dt: duration("dt", &args.dt)?,
        outputs: args.outputs.clone(),
        histories: args.histories || args.csv.is_some() || args.plot.is_some(),
    };
    let report = mechnet::simulate(&module, &options).map_err(|d| rendered(d, &program))?;
    warn(&report.warnings, &program.sources)?;
    if let Some(path) = &args.plot {
        let format = plot_format(path)?;
        let image = mechnet_plot::time(&report, format)
            .map_err(|e| Failure::request(format!("--plot: {e}"), "choose outputs with something to draw"))?;
        write_file("plot", path, &image, &inputs(&args.file, &program))?;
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
        write_file("csv", path, csv.as_bytes(), &inputs(&args.file, &program))?;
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

/// A text table, each column as wide as its widest cell, numbers right-aligned (and the first
/// column left-aligned when it holds names), indented by `indent` spaces.
fn table(headers: &[String], rows: impl Iterator<Item = Vec<String>>, indent: usize, names_first: bool) -> String {
    let rows: Vec<Vec<String>> = std::iter::once(headers.to_vec()).chain(rows).collect();
    let width = |c: usize| rows.iter().map(|r| r.get(c).map_or(0, |cell| cell.chars().count())).max().unwrap_or(0);
    let widths: Vec<usize> = (0..headers.len()).map(width).collect();
    let mut out = String::new();
    for row in &rows {
        let cells: Vec<String> = row
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(c, (cell, &w))| if c == 0 && names_first { format!("{cell:<w$}") } else { format!("{cell:>w$}") })
            .collect();
        out.push_str(&format!("{:indent$}{}\n", "", cells.join("  ").trim_end()));
    }
    out
}

fn verdict_text(v: &mechnet::stages::eval::PositiveReal) -> String {
    v.describe()
}

fn state_space_text(m: &mechnet::StateSpace) -> String {
    let matrix = |name: &str, x: &mechnet::Matrix, rows: &[String], cols: &[String]| {
        let mut out = format!("  {name} (rows: {}; columns: {})\n", rows.join(", "), cols.join(", "));
        for i in 0..x.nrows() {
            let cells: Vec<String> = (0..x.ncols()).map(|j| format!("{:>12.5e}", x[(i, j)])).collect();
            out.push_str(&format!("    {}\n", cells.join(" ")));
        }
        out
    };
    let mut out = String::new();
    out.push_str(&matrix("A", &m.a, &m.states, &m.states));
    out.push_str(&matrix("B", &m.b, &m.states, &m.inputs));
    out.push_str(&matrix("C", &m.c, &m.outputs, &m.states));
    out.push_str(&matrix("D", &m.d, &m.outputs, &m.inputs));
    if m.d_dot.iter().any(|x| *x != 0.0) {
        out.push_str(&matrix("D1 (input rates)", &m.d_dot, &m.outputs, &m.inputs));
    }
    out
}

fn network_text(n: &CompiledNetwork) -> String {
    let a = &n.reduction.admittance;
    let elements = n.network.element_count();
    let mut out = format!(
        "{}: {}, {} element{}\n",
        n.network.name,
        n.reduction.structure.as_str(),
        elements,
        if elements == 1 { "" } else { "s" }
    );
    match &a.symbolic {
        Some(Ok(s)) => out.push_str(&format!("  Q(s) = {}\n       = {}\n", s.display(), numeric_text(a))),
        Some(Err(limit)) => {
            out.push_str(&format!("  Q(s) = {}\n  (symbolic form given up: {limit})\n", numeric_text(a)))
        }
        None => out.push_str(&format!("  Q(s) = {}\n", numeric_text(a))),
    }
    out
}

/// Digits up to which exact coefficients are printed as they are; longer ones are rounded.
const EXACT_DIGITS: usize = 24;

/// `N(s) / D(s)` exactly when that reads well: D monic with terminating decimals, else the
/// integer coefficients (not monic); when those are too long, f64 coefficients with D monic
/// and a note that they are rounded (or the exact integers, with a note, when f64 cannot
/// hold the monic form at all).
fn numeric_text(a: &mechnet::Admittance) -> String {
    use mechnet::stages::algebra::{BigRational, ZPoly};
    let (n, d) = (a.exact.num(), a.exact.den());
    let lead = d.leading();
    let monic = |p: &ZPoly| -> Option<Vec<String>> {
        p.coeffs()
            .iter()
            .map(|c| {
                let q = BigRational::new(c.clone(), lead.clone());
                let text = mechnet::display_rational(&q);
                // Exact only when the decimal terminates (display_rational falls back to f64).
                let digits = text.chars().filter(char::is_ascii_digit).count();
                let exact = !text.contains('e')
                    && digits <= EXACT_DIGITS
                    && mechnet::stages::algebra::parse_decimal(&text).is_ok_and(|back| back == q);
                exact.then_some(text)
            })
            .collect()
    };
    let poly = |coeffs: &[String]| {
        display::signed_sum(coeffs.iter().enumerate().rev().filter(|(_, c)| c.as_str() != "0").map(|(p, c)| {
            let negative = c.starts_with('-');
            (negative, display::term(c.trim_start_matches('-'), p))
        }))
    };
    if let (Some(num), Some(den)) = (monic(n), monic(d)) {
        return display::ratio(poly(&num), poly(&den));
    }
    let short = |p: &ZPoly| p.coeffs().iter().all(|c| c.to_string().trim_start_matches('-').len() <= EXACT_DIGITS);
    if short(n) && short(d) {
        return display::ratio(n.display(), d.display())
            + "\n         (exact integer coefficients: the monic form's decimals do not terminate)";
    }
    let (num, den) = a.exact.coefficients_f64();
    if num.iter().chain(&den).all(|c| c.is_finite() && (*c == 0.0 || c.abs() >= f64::MIN_POSITIVE)) {
        display::ratio(display::f64_poly(&num), display::f64_poly(&den))
            + "\n         (coefficients rounded to f64; `--json` has them exactly, as num_exact and den_exact)"
    } else {
        display::ratio(n.display(), d.display())
            + "\n         (exact integer coefficients: the monic form exceeds the range of f64)"
    }
}

fn optimize(args: &OptimizeArgs) -> Result<String, Failure> {
    let program = load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let request =
        mechnet::OptimizeOptions { studies: args.studies.clone(), method: args.method.map(MethodArg::method) };
    let report = mechnet::optimize_program(&program, &options, &request).map_err(|e| match e {
        mechnet::OptimizeError::Diagnostics(d) => Failure::at(d, &program.sources),
        mechnet::OptimizeError::Request(d) => Failure::at(vec![d], &program.sources),
    })?;
    warn(&report.warnings, &program.sources)?;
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

fn export(args: &ExportArgs) -> Result<String, Failure> {
    let program = load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let module = compile_source(&program, options)?;
    let (lo, hi) = args
        .hz
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
        .filter(|(a, b)| *a > 0.0 && a < b && b.is_finite())
        .ok_or_else(|| Failure::request(format!("--hz {}: not LO:HI", args.hz), "write e.g. `--hz 0.1:100` (Hz)"))?;
    let analysis = mechnet::export::Analysis { from_hz: lo, to_hz: hi, per_decade: 20, output: args.wrdata.clone() };
    let exported = match (&args.network, &args.vehicle, args.to) {
        (Some(n), _, ExportTo::Spice) => mechnet::export::network_spice(&module, n, &analysis),
        (Some(_), _, to) => {
            return Err(Failure::request(
                format!("--network exports to SPICE only, not {}", to.name()),
                "use `--to spice`, or export a vehicle with `--vehicle NAME --to matlab|json`",
            ));
        }
        (None, Some(v), ExportTo::Spice) => {
            mechnet::export::vehicle(&module, v, mechnet::export::Target::Spice, &analysis)
        }
        (None, Some(v), ExportTo::Matlab) => {
            mechnet::export::vehicle(&module, v, mechnet::export::Target::Matlab, &analysis)
        }
        (None, Some(v), ExportTo::Json) => mechnet::export::state_space(&module, v)
            .map(|doc| serde_json::to_string_pretty(&doc).expect("exports serialise") + "\n"),
        (None, None, _) => unreachable!("clap requires --network or --vehicle"),
    };
    exported.map_err(|d| rendered(d, &program))
}

fn check_files(args: &CheckArgs) -> Result<String, Failure> {
    let files = check::files(&args.paths).map_err(|why| Failure::io(why, "give files or folders that can be read"))?;
    if files.is_empty() {
        let given: Vec<String> = args.paths.iter().map(|p| p.display().to_string()).collect();
        return Err(Failure::request(
            format!("no .mnet file in {}", given.join(", ")),
            "give a network file, or a folder that holds some",
        ));
    }
    let outcomes = check::run(&files, &args.overrides);
    let github = args.format == CheckFormat::Github;
    io::write_stderr(&check::diagnostics_text(&outcomes));
    if let Some(path) = &args.junit {
        let read = outcomes.iter().filter_map(|o| o.program.as_ref()).flat_map(|p| p.identities()).map(PathBuf::from);
        let inputs: Vec<PathBuf> = files.iter().cloned().chain(read).collect();
        write_file("junit", path, check::junit(&outcomes).as_bytes(), &inputs)?;
    }
    let out = match (args.json, github) {
        (true, g) => {
            if g {
                io::write_stderr(&check::github(&outcomes));
            }
            check::json(&outcomes)
        }
        (false, true) => check::github(&outcomes) + &check::text(&outcomes),
        (false, false) => check::text(&outcomes),
    };
    let (_, failed) = check::counts(&outcomes);
    if outcomes.iter().any(|o| !o.errors.is_empty()) {
        // The diagnostics were printed above.
        return Err(Failure::BadInputAfter(out, Errors { diagnostics: Vec::new(), sources: None }));
    }
    if failed > 0 { Err(Failure::CheckFailed(out)) } else { Ok(out) }
}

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
