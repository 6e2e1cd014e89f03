//! Exports of a compiled module for other tools (the `mechnet-export` stage): networks and
//! quarter cars as SPICE netlists, vehicles as MATLAB/Octave scripts or JSON.

use mechnet_export::ExportError;
use serde::Serialize;

pub use mechnet_export::Analysis;

use crate::{Code, Diagnostic, Module, StateSpaceReport};

/// What to export as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// A SPICE netlist (a network, or a quarter car), with an `.ac` analysis.
    Spice,
    /// A MATLAB/Octave script building a vehicle's `ss` model.
    Matlab,
    /// A vehicle's model as JSON ([`StateSpaceExport`]).
    Json,
}

impl Target {
    /// Every target, in the order help lists them.
    pub const ALL: [Target; 3] = [Target::Spice, Target::Matlab, Target::Json];

    /// The target named `keyword` (`spice`, `matlab`, `json`).
    pub fn from_keyword(keyword: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.keyword() == keyword)
    }

    /// The target's name, as `--to` takes it.
    pub fn keyword(self) -> &'static str {
        match self {
            Target::Spice => "spice",
            Target::Matlab => "matlab",
            Target::Json => "json",
        }
    }
}

/// What is exported: a network or a vehicle of the module, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exported<'a> {
    /// A network (SPICE only).
    Network(&'a str),
    /// A vehicle.
    Vehicle(&'a str),
}

/// `{"schema", "vehicle", "model", "state_space": {...}}`: a vehicle's model as JSON.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct StateSpaceExport {
    /// [`crate::JSON_SCHEMA`].
    pub schema: &'static str,
    /// The vehicle's name.
    pub vehicle: String,
    /// Its model's keyword.
    pub model: &'static str,
    /// The matrices with the names of states, inputs and outputs.
    pub state_space: StateSpaceReport,
}

fn refused(e: ExportError) -> Diagnostic {
    let help = match e {
        ExportError::Admittance { .. } => {
            "export the network's elements instead of a rational admittance, or its vehicle as MATLAB or JSON"
        }
        ExportError::NotACircuit { .. } => "export the vehicle to MATLAB or JSON instead",
        ExportError::BadValue { .. } => "check the network's element values",
    };
    Diagnostic::unlocated(Code::BadRequest, e.to_string()).with_help(help)
}

/// `what` exported as `target`: the text `mechnet export` writes.
pub(crate) fn export(
    module: &Module,
    what: Exported,
    target: Target,
    analysis: &Analysis,
) -> Result<String, Diagnostic> {
    match (what, target) {
        (Exported::Network(n), Target::Spice) => network_spice(module, n, analysis),
        (Exported::Network(_), to) => Err(Diagnostic::unlocated(
            Code::BadRequest,
            format!("a network exports to SPICE only, not {}", to.keyword()),
        )
        .with_help("export the vehicle it is a strut of to MATLAB or JSON")),
        (Exported::Vehicle(v), target) => vehicle(module, v, target, analysis),
    }
}

/// Network `name` as a SPICE netlist whose AC analysis gives Q(j2πf) = 1 / V(top).
fn network_spice(module: &Module, name: &str, analysis: &Analysis) -> Result<String, Diagnostic> {
    let n = module.network(name).ok_or_else(|| {
        crate::not_declared(("network", "networks"), name, module.networks.iter().map(|n| n.network.name.as_str()))
    })?;
    mechnet_export::network_netlist(&n.network, &module.arena, &module.parameters, analysis).map_err(refused)
}

fn find<'m>(module: &'m Module, name: &str) -> Result<&'m crate::CompiledVehicle, Diagnostic> {
    module.vehicle(name).ok_or_else(|| {
        crate::not_declared(("vehicle", "vehicles"), name, module.vehicles.iter().map(|v| v.vehicle.name.as_str()))
    })
}

/// Vehicle `name`'s state-space model with its names, for `--to json`.
pub fn state_space(module: &Module, name: &str) -> Result<StateSpaceExport, Diagnostic> {
    let v = find(module, name)?;
    Ok(StateSpaceExport {
        schema: crate::JSON_SCHEMA,
        vehicle: name.to_owned(),
        model: v.vehicle.model.keyword(),
        state_space: StateSpaceReport::new(&v.model),
    })
}

/// Vehicle `name` exported as `target`.
fn vehicle(module: &Module, name: &str, target: Target, analysis: &Analysis) -> Result<String, Diagnostic> {
    let v = find(module, name)?;
    match target {
        Target::Spice => mechnet_export::quarter_car_netlist(&v.vehicle, &module.arena, &module.parameters, analysis)
            .map_err(refused),
        Target::Matlab => {
            // MATLAB's `ss` holds no D₁: a script without it would be another system.
            let rate: Vec<String> = (0..v.model.outputs.len())
                .flat_map(|y| (0..v.model.inputs.len()).map(move |u| (y, u)))
                .filter(|&(y, u)| v.model.d_dot[(y, u)] != 0.0)
                .map(|(y, u)| format!("{} -> {}", v.model.inputs[u], v.model.outputs[y]))
                .collect();
            if !rate.is_empty() {
                return Err(crate::analysis::at_vehicle(
                    v,
                    Code::BadRequest,
                    format!(
                        "its outputs respond to an input's rate ({}), which MATLAB's ss(A, B, C, D) cannot hold",
                        rate.join(", ")
                    ),
                    "export it as JSON, whose d_dot holds D₁ (H(s) = C(sI - A)⁻¹B + D + s·D₁), or drop the tyre damping",
                ));
            }
            Ok(mechnet_export::state_space_script(name, v.vehicle.model.keyword(), &v.model))
        }
        Target::Json => {
            let doc = state_space(module, name)?;
            Ok(serde_json::to_string_pretty(&doc).expect("exports serialise") + "\n")
        }
    }
}
