//! SVG plots: Bode magnitudes (a panel per response) and time histories (a panel per
//! output), every vehicle overlaid.

use mechnet::VehicleReport;
use plotters::prelude::*;

/// The unit of a signal, for axis labels: a model output's, or an input's (road
/// displacements in m, forces in N, moments in N·m).
fn unit(signal: &str) -> &'static str {
    match mechnet::output_unit(signal) {
        Some("m/s^2") => "m/s²",
        Some("rad/s^2") => "rad/s²",
        Some(u) => u,
        None if signal == "fs" => "N",
        None if signal == "ms" => "N·m",
        None => "m",
    }
}

/// Draws one labelled line per series, in the palette's order, and the legend.
fn overlay<'a, 'b, DB, X, Y, P>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: impl Iterator<Item = (&'b str, P)>,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
    P: Iterator<Item = (f64, f64)>,
{
    for (i, (name, points)) in series.enumerate() {
        let color = Palette99::pick(i).to_rgba();
        chart
            .draw_series(LineSeries::new(points, color.stroke_width(2)))
            .map_err(|e| e.to_string())?
            .label(name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.85))
        .draw()
        .map_err(|e| e.to_string())
}

/// Frequencies a log axis can show: at most this many decades, between these bounds (Hz).
const LOG_AXIS_DECADES: f64 = 24.0;
const LOG_AXIS_HZ: (f64, f64) = (1e-12, 1e12);

/// A log axis from the decade at or below `lo` to the one at or above `hi` (at least one
/// decade), or why the points cannot be drawn on one.
fn log_axis(lo: f64, hi: f64) -> Result<(f64, f64), String> {
    let (a, b) = (lo.log10().floor(), hi.log10().ceil().max(lo.log10().floor() + 1.0));
    let (from, to) = (10f64.powf(a), 10f64.powf(b));
    if !(from >= LOG_AXIS_HZ.0 && to <= LOG_AXIS_HZ.1 && b - a <= LOG_AXIS_DECADES) {
        return Err(format!(
            "frequencies from {lo:e} to {hi:e} Hz cannot be drawn on a log axis; plot between {:e} and {:e} Hz",
            LOG_AXIS_HZ.0, LOG_AXIS_HZ.1
        ));
    }
    Ok((from, to))
}

/// A linear axis around [lo, hi] with a margin, never empty: a flat series gets a margin of
/// its own size (or `floor`).
fn linear_axis(lo: f64, hi: f64, floor: f64) -> Result<(f64, f64), String> {
    let pad = ((hi - lo) * 0.08).max(0.05 * lo.abs().max(hi.abs())).max(floor);
    let (from, to) = (lo - pad, hi + pad);
    if from.is_finite() && to.is_finite() && from < to {
        Ok((from, to))
    } else {
        Err(format!("values from {lo:e} to {hi:e} cannot be drawn on one axis"))
    }
}

/// An SVG with one panel per distinct response among the vehicles.
pub fn bode_svg(vehicles: &[VehicleReport]) -> Result<String, String> {
    let mut pairs: Vec<(String, String)> = Vec::new();
    for v in vehicles {
        for r in &v.responses {
            let p = (r.input.clone(), r.output.clone());
            if !pairs.contains(&p) {
                pairs.push(p);
            }
        }
    }
    if pairs.is_empty() {
        return Err("there is no response to plot; choose a vehicle with --vehicle".into());
    }
    let mut svg = String::new();
    {
        let height = 320 * pairs.len() as u32;
        let root = SVGBackend::with_string(&mut svg, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((pairs.len(), 1));
        for (panel, (input, output)) in panels.iter().zip(&pairs) {
            let series: Vec<(&str, Vec<(f64, f64)>)> = vehicles
                .iter()
                .filter_map(|v| {
                    let r = v.responses.iter().find(|r| &r.input == input && &r.output == output)?;
                    let pts = r.hz.iter().zip(&r.db).filter(|(f, d)| **f > 0.0 && d.is_finite()).map(|(f, d)| (*f, *d));
                    Some((v.name.as_str(), pts.collect()))
                })
                .collect();
            let all = series.iter().flat_map(|(_, p)| p.iter());
            let (mut lo, mut hi, mut ymin, mut ymax) = (f64::INFINITY, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
            for &(f, d) in all {
                lo = lo.min(f);
                hi = hi.max(f);
                ymin = ymin.min(d);
                ymax = ymax.max(d);
            }
            let title = format!("{input} → {output}");
            if !lo.is_finite() {
                return Err(format!(
                    "the response {title} has no point to draw on a dB axis above 0 Hz (its gain is 0 or unbounded at every frequency asked for)"
                ));
            }
            let (lo, hi) = log_axis(lo, hi)?;
            let (ymin, ymax) = linear_axis(ymin, ymax, 1.0).map_err(|e| format!("{title}: {e}"))?;
            let mut chart = ChartBuilder::on(panel)
                .caption(&title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d((lo..hi).log_scale(), ymin..ymax)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc("frequency (Hz)")
                .y_desc(format!("|{output}/{input}| (dB re 1 {}/{})", unit(output), unit(input)))
                .draw()
                .map_err(|e| e.to_string())?;
            overlay(&mut chart, series.iter().map(|(name, pts)| (*name, pts.iter().copied())))?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

/// An SVG with one panel per output of a simulation, every vehicle overlaid.
pub fn time_svg(report: &mechnet::SimulationReport) -> Result<String, String> {
    let mut names: Vec<String> = Vec::new();
    for s in &report.simulations {
        for o in &s.outputs {
            if !names.contains(&o.name) {
                names.push(o.name.clone());
            }
        }
    }
    if names.is_empty() || report.t.is_empty() {
        return Err("there is nothing to plot".into());
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 300 * names.len() as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let panels = root.split_evenly((names.len(), 1));
        let (t0, t1) = (report.t[0], *report.t.last().expect("samples"));
        for (panel, name) in panels.iter().zip(&names) {
            let series: Vec<(&str, &[f64])> = report
                .simulations
                .iter()
                .filter_map(|s| Some((s.vehicle.as_str(), s.outputs.iter().find(|o| &o.name == name)?.y.as_slice())))
                .collect();
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (_, y) in &series {
                for v in y.iter().filter(|v| v.is_finite()) {
                    lo = lo.min(*v);
                    hi = hi.max(*v);
                }
            }
            if !lo.is_finite() {
                (lo, hi) = (-1.0, 1.0);
            }
            let (lo, hi) = linear_axis(lo, hi, 1e-12).map_err(|e| format!("{name}: {e}"))?;
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("{name} over road {}", report.simulations[0].road), ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d(t0..t1, lo..hi)
                .map_err(|e| e.to_string())?;
            chart
                .configure_mesh()
                .x_desc("time (s)")
                .y_desc(format!("{name} ({})", unit(name)))
                .draw()
                .map_err(|e| e.to_string())?;
            overlay(
                &mut chart,
                series.iter().map(|(vehicle, y)| (*vehicle, report.t.iter().copied().zip(y.iter().copied()))),
            )?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}
