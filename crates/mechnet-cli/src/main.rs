//! The `mechnet` command line. The only place that reads files, prints, and sets exit codes:
//! 0 when all is well, 1 when a check failed, 2 when the input is bad.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use mechnet::algebra::display;
use mechnet::report::CompileReport;
use mechnet::{CompileOptions, CompiledNetwork, Override};

/// Compile mechanical networks of springs, dampers and inerters.
#[derive(Parser)]
#[command(name = "mechnet", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Reduce every network of a file to its admittance Q(s), symbolic and exact.
    Compile(CompileArgs),
}

#[derive(Args)]
struct CompileArgs {
    /// The `.mnet` file.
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

fn parse_override(text: &str) -> Result<Override, String> {
    let (name, value) = text.split_once('=').ok_or_else(|| format!("expected NAME=VALUE, got `{text}`"))?;
    Ok(Override { name: name.trim().to_owned(), value: value.trim().to_owned() })
}

/// How a run ends.
enum Failure {
    /// Bad input: the message is already rendered.
    BadInput(String),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Compile(args) => compile(&args),
    };
    match result {
        Ok(out) => {
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(Failure::BadInput(message)) => {
            eprint!("{message}");
            ExitCode::from(2)
        }
    }
}

/// Reads a source file, refusing what is too large or not UTF-8 text.
fn read_source(path: &PathBuf) -> Result<String, Failure> {
    let shown = path.display();
    let limit = mechnet::limits::MAX_SOURCE_BYTES as u64;
    match std::fs::metadata(path) {
        Ok(m) if m.len() > limit => {
            return Err(Failure::BadInput(format!(
                "error[limit]: {shown} is {} bytes long; mechnet reads files of at most {limit} bytes\n",
                m.len()
            )));
        }
        Ok(_) => {}
        Err(e) => {
            return Err(Failure::BadInput(format!("error: cannot read {shown}: {e}\n")));
        }
    }
    let bytes = std::fs::read(path).map_err(|e| Failure::BadInput(format!("error: cannot read {shown}: {e}\n")))?;
    String::from_utf8(bytes).map_err(|e| {
        Failure::BadInput(format!(
            "error[syntax]: {shown} is not UTF-8 text (invalid byte at offset {})\n  = help: mechnet reads UTF-8 text files; check that this is a network file\n",
            e.utf8_error().valid_up_to()
        ))
    })
}

fn compile(args: &CompileArgs) -> Result<String, Failure> {
    let source = read_source(&args.file)?;
    let shown = args.file.display().to_string();
    // Check the names first, so that a typo is reported without reducing anything.
    let declared = mechnet::network_names(&source);
    for wanted in &args.networks {
        if !declared.contains(wanted) {
            let names: Vec<String> = declared.iter().map(|n| format!("`{n}`")).collect();
            return Err(Failure::BadInput(format!(
                "error: no network named `{wanted}` in {}\n  = help: its networks are {}\n",
                args.file.display(),
                names.join(", ")
            )));
        }
    }
    let options = CompileOptions {
        overrides: args.overrides.clone(),
        numeric_only: args.numeric_only,
        networks: args.networks.clone(),
    };
    let module = mechnet::compile(&source, &options)
        .map_err(|d| Failure::BadInput(mechnet::render_diagnostics(&d, &shown, &source)))?;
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

/// `N(s) / D(s)` with f64 coefficients, D monic; with the exact integer coefficients when
/// some are beyond the range of f64.
fn numeric_text(a: &mechnet::Admittance) -> String {
    let (num, den) = a.exact.coefficients_f64();
    if num.iter().chain(&den).all(|c| c.is_finite() && (*c == 0.0 || c.abs() >= f64::MIN_POSITIVE)) {
        display::ratio(display::f64_poly(&num), display::f64_poly(&den))
    } else {
        display::ratio(a.exact.num().display(), a.exact.den().display())
            + "\n         (exact integer coefficients: the monic form exceeds the range of f64)"
    }
}
