//! `mechnet compile`: each network of a file reduced to its admittance Q(s), symbolic and
//! exact, as text or JSON.

use std::path::PathBuf;

use clap::Args;
use mechnet::report::CompileReport;
use mechnet::{CompileOptions, CompiledNetwork, Override};

use crate::context::{Context, Failure, check_network_names};
use crate::flags::parse_override;

#[derive(Args)]
pub(crate) struct CompileArgs {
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
    pub(crate) json: bool,
    /// Skip the symbolic form (for very large networks).
    #[arg(long)]
    numeric_only: bool,
}

/// Runs `mechnet compile`.
pub(crate) fn compile(cx: &Context, args: &CompileArgs) -> Result<String, Failure> {
    let program = cx.load(&args.file)?;
    // Check the names first, so that a typo is reported without reducing anything.
    check_network_names(&program, &args.file, &args.networks)?;
    let options = CompileOptions {
        overrides: args.overrides.clone(),
        numeric_only: args.numeric_only,
        networks: args.networks.clone(),
        ..Default::default()
    };
    let module = cx.compile(&program, options)?;
    if args.json {
        let report = CompileReport::new(&module, &args.networks);
        return Ok(serde_json::to_string_pretty(&report).expect("reports serialise") + "\n");
    }
    let mut out = String::new();
    for n in module.networks().iter().filter(|n| args.networks.is_empty() || args.networks.contains(&n.network.name)) {
        out.push_str(&network_text(n));
    }
    Ok(out)
}

/// A network's structure, element count and Q(s).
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

/// `N(s) / D(s)` as [`mechnet::report::admittance_text`] writes it, with a note when it is not
/// the monic form exactly.
fn numeric_text(a: &mechnet::Admittance) -> String {
    use mechnet::report::Written;
    let (text, written) = mechnet::report::admittance_text(&a.exact);
    text + match written {
        Written::Monic => "",
        Written::Integers => "\n         (exact integer coefficients: the monic form's decimals do not terminate)",
        Written::Rounded => {
            "\n         (coefficients rounded to f64; `--json` has them exactly, as num_exact and den_exact)"
        }
        Written::BeyondF64 => "\n         (exact integer coefficients: the monic form exceeds the range of f64)",
    }
}
