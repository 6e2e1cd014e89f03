//! Flag values several subcommands read: `--set NAME=VALUE`, quantities with units, plot
//! paths, repeatable names.

use std::path::Path;

use mechnet::Override;
use mechnet::stages::network::units::Dimension;

use crate::context::Failure;

/// `--set NAME=VALUE`, as clap's value parser.
pub(crate) fn parse_override(text: &str) -> Result<Override, String> {
    let (name, value) = text.split_once('=').ok_or_else(|| format!("expected NAME=VALUE, got `{text}`"))?;
    Ok(Override::flag(name.trim(), value.trim()))
}

/// A command-line value with an optional unit, in SI: `25`, `25 m/s`, `90 km/h`.
pub(crate) fn quantity(flag: &str, text: &str, need: Dimension, example: &str) -> Result<f64, Failure> {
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
pub(crate) fn plot_format(path: &Path) -> Result<mechnet_plot::Format, Failure> {
    mechnet_plot::Format::from_path(path)
        .map_err(|e| Failure::request(format!("--plot: {e}"), "write --plot FILE.svg or --plot FILE.png"))
}

/// Refuses a name given twice to a repeatable flag (it would be analysed twice).
pub(crate) fn distinct(flag: &str, names: &[String]) -> Result<(), Failure> {
    for (i, name) in names.iter().enumerate() {
        if names[..i].contains(name) {
            return Err(Failure::request(format!("{flag} {name} is given twice"), format!("give each {flag} once")));
        }
    }
    Ok(())
}
