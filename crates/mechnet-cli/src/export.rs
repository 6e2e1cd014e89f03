//! `mechnet export`: a network or a quarter car as a SPICE netlist, or a vehicle's state
//! space as a MATLAB/Octave script or JSON.

use std::path::PathBuf;

use clap::Args;
use mechnet::{CompileOptions, Override};

use crate::context::{Context, Failure, rendered};
use crate::flags::parse_override;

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

#[derive(Args)]
pub(crate) struct ExportArgs {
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

impl ExportArgs {
    /// Whether the export is JSON (then errors are reported as JSON too).
    pub(crate) fn json(&self) -> bool {
        self.to == ExportTo::Json
    }
}

/// Runs `mechnet export`.
pub(crate) fn export(cx: &Context, args: &ExportArgs) -> Result<String, Failure> {
    let program = cx.load(&args.file)?;
    let options = CompileOptions { overrides: args.overrides.clone(), ..Default::default() };
    let module = cx.compile(&program, options)?;
    let (lo, hi) = args
        .hz
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
        .filter(|(a, b)| *a > 0.0 && a < b && b.is_finite())
        .ok_or_else(|| Failure::request(format!("--hz {}: not LO:HI", args.hz), "write e.g. `--hz 0.1:100` (Hz)"))?;
    let analysis = mechnet::export::Analysis { from_hz: lo, to_hz: hi, per_decade: 20, output: args.wrdata.clone() };
    let exported = match (&args.network, &args.vehicle, args.to) {
        (Some(n), _, ExportTo::Spice) => {
            module.export(mechnet::export::Exported::Network(n), mechnet::export::Target::Spice, &analysis)
        }
        (Some(_), _, to) => {
            return Err(Failure::request(
                format!("--network exports to SPICE only, not {}", to.name()),
                "use `--to spice`, or export a vehicle with `--vehicle NAME --to matlab|json`",
            ));
        }
        (None, Some(v), ExportTo::Spice) => {
            module.export(mechnet::export::Exported::Vehicle(v), mechnet::export::Target::Spice, &analysis)
        }
        (None, Some(v), ExportTo::Matlab) => {
            module.export(mechnet::export::Exported::Vehicle(v), mechnet::export::Target::Matlab, &analysis)
        }
        (None, Some(v), ExportTo::Json) => mechnet::export::state_space(&module, v)
            .map(|doc| serde_json::to_string_pretty(&doc).expect("exports serialise") + "\n"),
        (None, None, _) => unreachable!("clap requires --network or --vehicle"),
    };
    exported.map_err(|d| rendered(d, &program))
}
