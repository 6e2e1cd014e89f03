//! `mechnet list`: what a file declares (parameters, networks, vehicles, roads, studies,
//! checks), as text or JSON.

use std::path::PathBuf;

use clap::Args;
use mechnet::stages::algebra::display;
use mechnet::{CompileOptions, Override};

use crate::context::{Context, Failure};
use crate::flags::parse_override;

#[derive(Args)]
pub(crate) struct ListArgs {
    /// The `.mnet` file (`-` reads standard input).
    file: PathBuf,
    /// Override a parameter's value (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
    /// Print one JSON object.
    #[arg(long)]
    pub(crate) json: bool,
}

/// Runs `mechnet list`.
pub(crate) fn list(cx: &Context, args: &ListArgs) -> Result<String, Failure> {
    let program = cx.load(&args.file)?;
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
