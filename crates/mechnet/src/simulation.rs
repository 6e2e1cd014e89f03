//! Time simulation of vehicles over roads.

use mechnet_eval::OutputHistory;
use mechnet_syntax::{Code, Diagnostic};
use serde::Serialize;

use crate::{CompiledVehicle, Module, Road};
use mechnet_network::models::{Delay, Feed, Input, Track};

/// What to simulate.
#[derive(Clone, Debug)]
pub struct SimulateOptions {
    /// Vehicles.
    pub vehicles: Vec<String>,
    /// The road.
    pub road: String,
    /// Horizon, s.
    pub until: f64,
    /// Sample step, s.
    pub dt: f64,
    /// Outputs (empty: each model's defaults).
    pub outputs: Vec<String>,
    /// Keep every sample (for `--json --histories`, `--csv`, `--plot`); summaries alone
    /// otherwise, in constant memory.
    pub histories: bool,
}

/// `{"simulations": [...]}`, the output of `mechnet simulate --json`.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct SimulationReport {
    /// [`crate::JSON_SCHEMA`]: the version of this document's form.
    pub schema: &'static str,
    /// One per vehicle.
    pub simulations: Vec<VehicleSimulation>,
    /// Sample times, s, shared by every simulation and output (empty, and absent from JSON,
    /// unless histories were asked for).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub t: Vec<f64>,
    /// Warnings: a step too long for a vehicle's fastest mode (the samples are exact, but
    /// peaks between them are missed). Printed, not in the JSON.
    #[serde(skip)]
    pub warnings: Vec<Diagnostic>,
}

/// One vehicle over the road.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct VehicleSimulation {
    /// The vehicle.
    pub vehicle: String,
    /// The road.
    pub road: String,
    /// The chosen outputs.
    pub outputs: Vec<OutputHistory>,
}

fn default_outputs(v: &CompiledVehicle) -> Vec<String> {
    v.vehicle.model.description().simulated.iter().map(|s| (*s).to_owned()).collect()
}

/// The profile an input sees, if a road feeds it, and how long after the front wheels: a
/// rear wheel on the same track sees it the wheelbase over the road's speed later (at the
/// same time on a road without a speed).
fn feed<'r>(v: &CompiledVehicle, road: &'r Road, input: &Input) -> Option<(&'r crate::RoadProfile, f64)> {
    let profile = match input.feed {
        Feed::Road(Track::Left) => &road.left,
        Feed::Road(Track::Right) => &road.right,
        Feed::Load(_) => return None,
    };
    let delay = match (input.delay, profile.speed()) {
        (Delay::Wheelbase(a, b), Some(speed)) => {
            let wheelbase =
                mechnet_algebra::display::f64_from_rational(&(v.vehicle.quantity(a) + v.vehicle.quantity(b)));
            wheelbase / speed
        }
        (Delay::Wheelbase(..), None) => road.rear_delay.unwrap_or(0.0),
        (Delay::None, _) => 0.0,
    };
    Some((profile, delay))
}

/// What feeds each input of a vehicle on a road ([`feed`]), worked out once per run.
pub(crate) struct RoadFeeds<'r>(Vec<Option<(&'r crate::RoadProfile, f64)>>);

impl<'r> RoadFeeds<'r> {
    pub(crate) fn new(v: &CompiledVehicle, road: &'r Road) -> RoadFeeds<'r> {
        RoadFeeds(v.vehicle.model.description().inputs.iter().map(|i| feed(v, road, i)).collect())
    }

    /// The model's inputs at `t`, as its description feeds them: each road input from its
    /// side of the road (delayed for a rear wheel, and before time 0 the road's start), every
    /// load zero. `right`: the value just after `t` (at a step).
    pub(crate) fn at(&self, t: f64, right: bool, out: &mut [f64]) {
        for (x, feed) in out.iter_mut().zip(&self.0) {
            *x = match feed {
                Some((p, delay)) => {
                    let t = (t - delay).max(0.0);
                    if right { p.height_at(t) } else { p.height_before(t) }
                }
                None => 0.0,
            };
        }
    }
}

/// `Ok` when the road's sides can drive the vehicle: a model with one track (a quarter car)
/// is refused a road with two different sides rather than read as its left side.
pub(crate) fn road_fits(v: &CompiledVehicle, road: &Road) -> Result<(), Diagnostic> {
    if !v.vehicle.model.description().has_two_tracks() && road.left != road.right {
        return Err(Diagnostic::new(
            Code::BadRequest,
            format!("road `{}` has two different sides, and quarter car `{}` has one wheel", road.name, v.vehicle.name),
            road.span,
            "two sides",
        )
        .with_label(v.vehicle.span, "one wheel")
        .with_help("drive a quarter car over a road with one profile, e.g. the side it should feel"));
    }
    Ok(())
}

/// The input the road keeps once every wheel has seen it settle, if that happens by `until`.
pub(crate) fn settles_to(v: &CompiledVehicle, road: &Road, until: f64) -> Option<Vec<f64>> {
    let mut from: f64 = 0.0;
    for input in v.vehicle.model.description().inputs {
        if let Some((p, delay)) = feed(v, road, input) {
            from = from.max(p.settles()?.0 + delay);
        }
    }
    if from > until {
        return None;
    }
    let mut u = vec![0.0; v.model.inputs.len()];
    RoadFeeds::new(v, road).at(from, true, &mut u);
    Some(u)
}

/// The times where an input of `v` from the road jumps or changes slope (a rear wheel's
/// later than the front's), in order.
pub(crate) fn breaks(v: &CompiledVehicle, road: &Road) -> Vec<f64> {
    let mut breaks: Vec<f64> = v
        .vehicle
        .model
        .description()
        .inputs
        .iter()
        .filter_map(|input| feed(v, road, input))
        .flat_map(|(p, delay)| p.breaks().into_iter().map(move |t| t + delay))
        .collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    breaks
}

/// Simulates each vehicle over the road from rest. Fails when the request names what the
/// module lacks (`bad-request`) or f64 cannot simulate a vehicle faithfully (`numeric`).
pub(crate) fn simulate(module: &Module, options: &SimulateOptions) -> Result<SimulationReport, Diagnostic> {
    let request = |message: String, help: String| Diagnostic::unlocated(Code::BadRequest, message).with_help(help);
    let road = module.road(&options.road).ok_or_else(|| {
        crate::not_declared(("road", "roads"), &options.road, module.roads.iter().map(|r| r.name.as_str()))
    })?;
    if !(options.dt > 0.0 && options.until > 0.0 && options.until / options.dt <= 10_000_000.0) {
        return Err(request(
            format!("cannot simulate {} s in steps of {} s", options.until, options.dt),
            "choose a positive step and horizon, with at most 10 000 000 steps".into(),
        ));
    }
    if options.dt > options.until {
        return Err(request(
            format!("the step {} s is longer than the horizon {} s", options.dt, options.until),
            "choose a step shorter than the horizon, e.g. 1 ms".into(),
        ));
    }
    let mut simulations = Vec::new();
    let mut t = Vec::new();
    let mut warnings = Vec::new();
    for name in &options.vehicles {
        let v = module.vehicle(name).ok_or_else(|| {
            crate::not_declared(("vehicle", "vehicles"), name, module.vehicles.iter().map(|v| v.vehicle.name.as_str()))
        })?;
        let ss = &v.model;
        let wanted = if options.outputs.is_empty() { default_outputs(v) } else { options.outputs.clone() };
        let mut idx = Vec::new();
        for o in &wanted {
            idx.push(ss.output(o).ok_or_else(|| {
                request(
                    format!("vehicle `{name}` ({}) has no output `{o}`", v.vehicle.model.keyword()),
                    format!("its outputs are {}", ss.outputs.join(", ")),
                )
            })?);
        }
        road_fits(v, road)?;
        let (exact, poles) = crate::analysis::certify(v)?;
        warnings.extend(step_warning(v, &poles, options.dt));
        let feeds = RoadFeeds::new(v, road);
        let input = |time: f64, right: bool, out: &mut [f64]| feeds.at(time, right, out);
        let breaks = breaks(v, road);
        let settles =
            (exact.stability == mechnet_eval::Stability::Stable).then(|| settles_to(v, road, options.until)).flatten();
        let sim = mechnet_eval::simulate(
            ss,
            &input,
            &breaks,
            options.until,
            options.dt,
            &idx,
            settles.as_deref(),
            options.histories,
        )
        .map_err(|e| crate::analysis::numeric_error(v, &e))?;
        t = sim.t;
        simulations.push(VehicleSimulation { vehicle: name.clone(), road: road.name.clone(), outputs: sim.outputs });
    }
    Ok(SimulationReport { schema: crate::JSON_SCHEMA, simulations, t, warnings })
}

/// A warning when `dt` is longer than a tenth of the period of the vehicle's fastest
/// oscillating mode: the discretisation is exact, but samples that far apart miss peaks.
pub(crate) fn step_warning(v: &CompiledVehicle, poles: &[mechnet_eval::Pole], dt: f64) -> Option<Diagnostic> {
    let fastest = poles.iter().filter(|p| p.im != 0.0).map(|p| p.re.hypot(p.im)).fold(0.0, f64::max);
    let period = 2.0 * std::f64::consts::PI / fastest;
    (fastest > 0.0 && dt > period / 10.0).then(|| {
        Diagnostic::new(
            Code::Implausible,
            format!(
                "the step {dt} s is longer than a tenth of the period of vehicle `{}`'s fastest mode ({:.4} s, {:.3} Hz)",
                v.vehicle.name,
                period,
                1.0 / period
            ),
            v.vehicle.span,
            "this vehicle",
        )
        .with_help(format!(
            "the samples are exact, but peaks between them are missed: choose a step of at most {:.2e} s",
            period / 10.0
        ))
        .warning()
    })
}
