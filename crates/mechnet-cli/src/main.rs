//! The `mechnet` command line. The only place that reads files, prints, and sets exit codes:
//! 0 when all is well, 1 when a check failed, 2 when the input is bad.

mod analyze;
mod check;
mod compile;
mod context;
mod export;
mod flags;
mod fmt;
mod io;
mod list;
mod lsp;
mod optimize;
mod search;
mod simulate;
mod sweep;
mod synthesize;
mod text;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use context::{Context, Deny, Failure};

/// Compile mechanical networks of springs, dampers and inerters.
#[derive(Parser)]
#[command(name = "mechnet", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// `--deny warnings`: treat warnings (implausible values) as errors, exit 2.
    #[arg(long, global = true, value_name = "warnings", value_enum)]
    deny: Option<Deny>,
    /// The folder imports and tables must lie in (default: the nearest folder above each
    /// file holding `.git` or `mechnet.toml`, else the current folder).
    #[arg(long, global = true, value_name = "DIR")]
    root: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Reduce every network of a file to its admittance Q(s), symbolic and exact.
    Compile(compile::CompileArgs),
    /// Positive-realness of every network; poles, stability and frequency responses of vehicles.
    Analyze(analyze::AnalyzeArgs),
    /// Time responses of vehicles over a road: peaks, RMS, settling; JSON or CSV histories.
    Simulate(simulate::SimulateArgs),
    /// Name what a file declares: parameters (value, unit, bounds), networks, vehicles
    /// (model), roads and studies, with their kinds.
    List(list::ListArgs),
    /// Run a file's `optimize` studies: the optimum parameters, the objective there, the
    /// improvement over the declared values. Exits 1 when an optimum breaks a constraint.
    Optimize(optimize::OptimizeArgs),
    /// Compile every file given (a folder: every `.mnet` file under it) and run its `check`
    /// blocks, as a test runner does. Exits 0 when every check passes, 1 when one fails, 2
    /// when a file does not compile.
    Check(check::CheckArgs),
    /// Export a network or a quarter car as a SPICE netlist (force-current analogy, with an
    /// `.ac` analysis), or a vehicle's state-space model as a MATLAB/Octave script or JSON.
    Export(export::ExportArgs),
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
    /// Realise a network's admittance as springs, dampers and inerters, proven by compiling
    /// the result again. Exits 1 when an admittance is not positive-real.
    Synthesize(synthesize::SynthesizeArgs),
    /// Rewrite `.mnet` files in the one canonical layout (comments and meaning kept); with
    /// `--check`, name those that would change and exit 1.
    Fmt(fmt::FmtArgs),
    /// Serve the Language Server Protocol over standard input and output, for editors:
    /// diagnostics, hover, definitions, references, rename, outline, completion, formatting.
    Lsp(lsp::LspArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let cx = Context { deny: cli.deny, root: cli.root };
    let json = match &cli.command {
        Command::Compile(args) => args.json,
        Command::Analyze(args) => args.json,
        Command::Simulate(args) => args.json,
        Command::Optimize(args) => args.json,
        Command::List(args) => args.json,
        Command::Check(args) => args.json,
        Command::Export(args) => args.json(),
        Command::Search(args) => args.json,
        Command::Merge(args) => args.json,
        Command::Sweep(args) => args.json,
        Command::Synthesize(args) => args.json,
        Command::Fmt(_) | Command::Lsp(_) => false,
    };
    let result = match cli.command {
        Command::Compile(args) => compile::compile(&cx, &args),
        Command::Analyze(args) => analyze::analyze(&cx, &args),
        Command::Simulate(args) => simulate::simulate(&cx, &args),
        Command::Optimize(args) => optimize::optimize(&cx, &args),
        Command::List(args) => list::list(&cx, &args),
        Command::Check(args) => check::check(&cx, &args),
        Command::Export(args) => export::export(&cx, &args),
        Command::Search(args) => search::search(&cx, &args),
        Command::Merge(args) => search::merge(&cx, &args),
        Command::Sweep(args) => sweep::sweep(&cx, &args),
        Command::Synthesize(args) => synthesize::synthesize(&cx, &args),
        Command::Fmt(args) => fmt::fmt(&cx, &args),
        Command::Lsp(args) => lsp::lsp(&cx, &args),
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
