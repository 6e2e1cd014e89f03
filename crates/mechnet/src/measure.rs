//! Measures on a vehicle model — time statistics over a road, the white-road indices J1, J3
//! and `white_rms`, band peaks — evaluated the one way studies, searches, sweeps and checks
//! share, and checked against the vehicle before anything runs.

use mechnet_network::{Measure, MeasureKind, MeasureSettings, Road, Statistic};
use mechnet_syntax::{Code, Diagnostic};

use crate::CompiledVehicle;
use crate::simulation::{RoadFeeds, breaks};

/// Why a measure has no value on a vehicle.
#[derive(Clone, Debug, thiserror::Error)]
pub enum MeasureError {
    /// A time measure's step is longer than its horizon.
    #[error("the step {dt} s is longer than the horizon {until} s")]
    Step {
        /// The step, s.
        dt: f64,
        /// The horizon, s.
        until: f64,
    },
    /// The model refuses it: unbounded, not stable, or beyond what f64 can compute.
    #[error("{}", .0.message)]
    Refused(Box<Diagnostic>),
    /// It came out infinite or NaN.
    #[error("`{measure}` is not finite here")]
    NotFinite {
        /// The measure, as written.
        measure: String,
    },
}

/// Why the model has no value at a point of a study or a sweep.
#[derive(Clone, Debug, thiserror::Error)]
pub enum PointError {
    /// The module cannot be evaluated at the point's values.
    #[error(transparent)]
    Values(#[from] crate::ValueError),
    /// A measure has no value there.
    #[error(transparent)]
    Measure(#[from] MeasureError),
}

impl From<Diagnostic> for MeasureError {
    fn from(d: Diagnostic) -> MeasureError {
        MeasureError::Refused(Box::new(d))
    }
}

/// Checks measures against the vehicle they measure: every road fits, no white-road RMS is
/// unbounded; a simulation step too long for the vehicle's fastest mode is a warning at
/// `step` (a span and its label). (Lowering resolved their outputs and inputs on the
/// vehicle's model.)
pub(crate) fn check_measures(
    measures: &[&Measure],
    v: &CompiledVehicle,
    roads: &[Road],
    dt: f64,
    step: (crate::Span, &str),
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    if measures.iter().any(|m| matches!(m.kind, MeasureKind::Time { .. }))
        && let Ok((_, poles)) = crate::analysis::certify(v)
        && let Some(w) = crate::simulation::step_warning(v, &poles, dt)
    {
        out.push(Diagnostic { labels: vec![crate::Label { span: step.0, message: step.1.into() }], ..w });
    }
    for &m in measures {
        if let MeasureKind::Time { road, .. } = &m.kind
            && let Err(d) = crate::simulation::road_fits(v, &roads[road.index()])
        {
            out.push(d.with_label(m.span, "in this measure"));
        }
        let white_output = match &m.kind {
            MeasureKind::WhiteRms { output } => Some(*output),
            MeasureKind::J3 => Some(v.vehicle.model.j3_output()),
            _ => None,
        };
        if let Some(output) = white_output
            && crate::analysis::follows_road_at_rest(v, output.index())
        {
            out.push(
                Diagnostic::new(
                    Code::NotStable,
                    format!(
                        "`{}` follows the road's height at rest, so its RMS under a white road velocity is unbounded{}",
                        output.name(),
                        if matches!(m.kind, MeasureKind::J3) { " (J3 is the RMS load of that tyre)" } else { "" }
                    ),
                    m.span,
                    "unbounded",
                )
                .with_help(
                    "take the white-road RMS of an output that returns to 0 at rest: an acceleration, a travel, a tyre load \
                     (a full car whose front and rear tracks differ takes a warp load at rest, so its tyre loads have none)",
                ),
            );
        }
    }
    out
}

/// The values of `measures` on vehicle `v` with `settings`, over `roads` (the module's, which
/// the time measures' handles index): one simulation per road for the time measures, and
/// each white-road or frequency measure computed directly. Studies, searches, sweeps and
/// checks all measure with this.
pub(crate) fn measure_values(
    measures: &[&Measure],
    settings: MeasureSettings,
    roads: &[Road],
    v: &CompiledVehicle,
) -> Result<Vec<f64>, MeasureError> {
    let ss = &v.model;
    let mut values = vec![f64::NAN; measures.len()];
    // Time measures: one simulation per road, with every output that road needs.
    let mut simulated = Vec::new();
    for m in measures {
        if let MeasureKind::Time { road, .. } = m.kind
            && !simulated.contains(&road)
        {
            simulated.push(road);
        }
    }
    if !simulated.is_empty() && (settings.dt.is_nan() || settings.dt > settings.until) {
        return Err(MeasureError::Step { dt: settings.dt, until: settings.until });
    }
    for id in simulated {
        let road = &roads[id.index()];
        let wanted: Vec<(usize, Statistic, usize)> = measures
            .iter()
            .enumerate()
            .filter_map(|(k, m)| match m.kind {
                MeasureKind::Time { statistic, output, road } if road == id => Some((k, statistic, output.index())),
                _ => None,
            })
            .collect();
        let outputs: Vec<usize> = wanted.iter().map(|w| w.2).collect();
        let feeds = RoadFeeds::new(v, road);
        let input = |t: f64, right: bool, out: &mut [f64]| feeds.at(t, right, out);
        let sim =
            mechnet_eval::simulate(ss, &input, &breaks(v, road), settings.until, settings.dt, &outputs, None, false)
                .map_err(|e| crate::analysis::numeric_error(v, &e))?;
        for ((k, statistic, _), history) in wanted.iter().zip(&sim.outputs) {
            let s = &history.summary;
            values[*k] = match statistic {
                Statistic::Peak => s.peak,
                Statistic::Max => s.max,
                Statistic::Min => s.min,
                Statistic::Rms => s.rms,
            };
        }
    }
    // White-road measures: one RMS each (J3 scaled by its tyre's stiffness), all from one
    // stability verdict and one set of gramians.
    let white: Vec<(usize, usize, f64)> = measures
        .iter()
        .enumerate()
        .filter_map(|(k, m)| white_output(m, v).map(|(output, scale)| (k, output, scale)))
        .collect();
    if !white.is_empty() {
        let outputs: Vec<usize> = white.iter().map(|w| w.1).collect();
        let rms = crate::analysis::white_rms_of(v, &outputs, settings.roughness, settings.speed)?;
        for ((k, _, scale), r) in white.iter().zip(rms) {
            values[*k] = scale * r;
        }
    }
    for (k, m) in measures.iter().enumerate() {
        if let MeasureKind::BandPeak { input, output, from_hz, to_hz } = m.kind {
            values[k] = band_peak(v, m, input.index(), output.index(), from_hz, to_hz)?;
        }
        if !values[k].is_finite() {
            return Err(MeasureError::NotFinite { measure: m.to_string() });
        }
    }
    Ok(values)
}

impl crate::Module {
    /// The value of `measure` on vehicle `v` with `settings`, as studies, sweeps and checks
    /// measure it: for library callers (the Python package's `j1`, `j3`, `white_rms`).
    pub fn measure(
        &self,
        v: &CompiledVehicle,
        measure: &Measure,
        settings: MeasureSettings,
    ) -> Result<f64, MeasureError> {
        Ok(measure_values(&[measure], settings, &self.roads, v)?[0])
    }
}

/// A white-road measure's output (its row of the model) and the factor its RMS is
/// multiplied by (J3's tyre stiffness, else 1); `None` for a measure of another kind.
pub(crate) fn white_output(m: &Measure, v: &CompiledVehicle) -> Option<(usize, f64)> {
    let model = v.vehicle.model;
    match m.kind {
        MeasureKind::J1 => Some((model.j1_output().index(), 1.0)),
        MeasureKind::J3 => {
            let stiffness = v.vehicle.quantity(model.description().j3_stiffness);
            Some((model.j3_output().index(), mechnet_algebra::display::f64_from_rational(stiffness)))
        }
        MeasureKind::WhiteRms { output } => Some((output.index(), 1.0)),
        _ => None,
    }
}

/// max |T(j2πf)| over f in [from, to]: the one peak finder `analyze` uses too. Refused for a
/// model that is not asymptotically stable (it has no steady-state response: an undamped mode
/// rings for ever, an unstable one grows) and over a resonance too narrow to locate.
fn band_peak(v: &CompiledVehicle, m: &Measure, u: usize, y: usize, from: f64, to: f64) -> Result<f64, MeasureError> {
    crate::analysis::require_asymptotically_stable(v, &format!("`{m}` (a steady-state frequency response) is"))?;
    let (_, poles) = crate::analysis::certify(v)?;
    crate::analysis::require_resolved_peak(v, &poles, from, to)?;
    Ok(mechnet_eval::peak_gain(&v.model, u, y, from, to).magnitude)
}
