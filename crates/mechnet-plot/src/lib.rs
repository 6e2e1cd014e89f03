//! Plots as SVG or PNG: Bode plots (magnitude and phase, a panel per response) and time
//! histories (a panel per output), every vehicle overlaid, the legend beside each panel so it
//! never covers a curve.

use std::path::Path;
use std::sync::OnceLock;

use mechnet::VehicleReport;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Why a figure cannot be drawn.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// The file name asks for neither SVG nor PNG.
    #[error("{} is neither .svg nor .png; name the plot FILE.svg or FILE.png", .0.display())]
    Format(std::path::PathBuf),
    /// Frequencies too far apart, or too extreme, for a log axis.
    #[error(
        "frequencies from {lo:e} to {hi:e} Hz cannot be drawn on a log axis; plot between {:e} and {:e} Hz",
        LOG_AXIS_HZ.0,
        LOG_AXIS_HZ.1
    )]
    LogAxis {
        /// Lowest frequency, Hz.
        lo: f64,
        /// Highest frequency, Hz.
        hi: f64,
    },
    /// Values that no linear axis holds.
    #[error("values from {lo:e} to {hi:e} cannot be drawn on one axis")]
    Axis {
        /// Smallest value.
        lo: f64,
        /// Largest value.
        hi: f64,
    },
    /// A panel that cannot be drawn, by its title.
    #[error("{title}: {source}")]
    Panel {
        /// The panel's title.
        title: String,
        /// Why.
        source: Box<PlotError>,
    },
    /// The analysis has no response.
    #[error("there is no response to plot; choose a vehicle with --vehicle")]
    NoResponse,
    /// A response with no point a dB axis can show.
    #[error(
        "the response {input} → {output} has no point to draw on a dB axis above 0 Hz (its gain is 0 or unbounded at every frequency asked for)"
    )]
    NoPoint {
        /// The input.
        input: String,
        /// The output.
        output: String,
    },
    /// Nothing to draw: a simulation without outputs, a sweep without points, a search
    /// without candidates or constraint; the reason.
    #[error("{0}")]
    Empty(&'static str),
    /// A sweep over more than two parameters, or two not on a grid.
    #[error("a sweep is plotted over one varied parameter, or two on a grid; write the CSV for more")]
    Dimensions,
    /// The bundled font could not be read.
    #[error("the bundled font could not be read")]
    Font,
    /// The drawing or encoding backend failed.
    #[error("{0}")]
    Drawing(String),
}

/// A backend's error, as a [`PlotError`].
fn drawing(e: impl std::fmt::Display) -> PlotError {
    PlotError::Drawing(e.to_string())
}

/// The format a plot is written in, chosen by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics, text as text.
    Svg,
    /// A bitmap, text drawn with the bundled DejaVu Sans.
    Png,
}

impl Format {
    /// `.svg` or `.png` (any case); anything else is refused.
    pub fn from_path(path: &Path) -> Result<Format, PlotError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(PlotError::Format(path.to_owned())),
        }
    }
}

/// The unit of a signal, for axis labels: a model output's, or an input's (road
/// displacements in m, forces in N, moments in N·m).
fn unit(signal: &str) -> &'static str {
    match mechnet::output_unit(signal).or_else(|| mechnet::input_unit(signal)) {
        Some("m/s^2") => "m/s²",
        Some("rad/s^2") => "rad/s²",
        Some("N*m") => "N·m",
        Some(u) => u,
        None => "SI",
    }
}

/// Series colours, in order: the Okabe–Ito palette for colour-blind readers, without its
/// yellow (unreadable on white), then black and grey.
const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(120, 120, 120),
];

fn color(i: usize) -> RGBColor {
    COLORS[i % COLORS.len()]
}

/// Series with at most this many points also get a marker at each point, so that one
/// frequency or a short list shows as points rather than an empty panel.
const MARKED_POINTS: usize = 20;

/// Width of the legend strip to the right of each panel, px.
const LEGEND_WIDTH: u32 = 180;

/// Draws one line per series in the palette's order, with markers for short series.
fn overlay<'a, DB, X, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    series: &[Vec<(f64, f64)>],
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for (i, points) in series.iter().enumerate() {
        let c = color(i);
        chart.draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(2))).map_err(drawing)?;
        if points.len() <= MARKED_POINTS {
            chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, c.filled()))).map_err(drawing)?;
        }
    }
    Ok(())
}

/// The legend, in a strip of its own: a line of each series' colour and its name.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, names: &[&str]) -> Result<(), PlotError> {
    let font = ("sans-serif", 14).into_font();
    for (i, name) in names.iter().enumerate() {
        let y = 40 + 22 * i as i32;
        let c = color(i);
        area.draw(&PathElement::new(vec![(8, y), (34, y)], c.stroke_width(3))).map_err(drawing)?;
        let shown: String = if name.chars().count() > 18 {
            name.chars().take(17).chain(std::iter::once('…')).collect()
        } else {
            (*name).to_owned()
        };
        area.draw(&Text::new(shown, (40, y - 8), font.clone())).map_err(drawing)?;
    }
    Ok(())
}

/// Frequencies a log axis can show: at most this many decades, between these bounds (Hz).
const LOG_AXIS_DECADES: f64 = 24.0;
const LOG_AXIS_HZ: (f64, f64) = (1e-12, 1e12);

/// A log axis from the decade at or below `lo` to the one at or above `hi` (at least one
/// decade), or why the points cannot be drawn on one.
fn log_axis(lo: f64, hi: f64) -> Result<(f64, f64), PlotError> {
    let (a, b) = (lo.log10().floor(), hi.log10().ceil().max(lo.log10().floor() + 1.0));
    let (from, to) = (10f64.powf(a), 10f64.powf(b));
    if !(from >= LOG_AXIS_HZ.0 && to <= LOG_AXIS_HZ.1 && b - a <= LOG_AXIS_DECADES) {
        return Err(PlotError::LogAxis { lo, hi });
    }
    Ok((from, to))
}

/// A linear axis around [lo, hi] with a margin, never empty: a flat series gets a margin of
/// its own size (or `floor`).
fn linear_axis(lo: f64, hi: f64, floor: f64) -> Result<(f64, f64), PlotError> {
    let pad = ((hi - lo) * 0.08).max(0.05 * lo.abs().max(hi.abs())).max(floor);
    let (from, to) = (lo - pad, hi + pad);
    if from.is_finite() && to.is_finite() && from < to { Ok((from, to)) } else { Err(PlotError::Axis { lo, hi }) }
}

/// A tick label as engineers write it: four significant digits (`display::significant`, the
/// tables' format) without trailing zeros: `0.5`, `1`, `20`, `1e-4`, never `10.0`.
fn tick(v: &f64) -> String {
    let shown = mechnet::stages::algebra::display::significant(*v, 4);
    let (mantissa, exponent) = shown.split_once('e').map_or((shown.as_str(), None), |(m, e)| (m, Some(e)));
    let mantissa = if mantissa.contains('.') { mantissa.trim_end_matches('0').trim_end_matches('.') } else { mantissa };
    match exponent {
        Some(e) => format!("{mantissa}e{e}"),
        None => mantissa.to_owned(),
    }
}

/// Phase in degrees made continuous along increasing frequency: a jump of more than 180°
/// between neighbours is a wrap of the angle, not a change of the response.
fn unwrapped(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut turns = 0.0;
    let mut last: Option<f64> = None;
    points
        .map(|(f, p)| {
            if let Some(q) = last {
                turns += ((q - p) / 360.0).round();
            }
            last = Some(p);
            (f, p + 360.0 * turns)
        })
        .collect()
}

/// The smallest and largest of some values, if any is finite.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.filter(|v| v.is_finite()).fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// What a plot draws, on any backend.
trait Figure {
    /// Width and height, px.
    fn size(&self) -> (u32, u32);
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// The bundled font, registered once: the bitmap backend draws its glyphs, and both backends
/// measure text with it to lay out labels (SVG text names the family and leaves the glyphs
/// to the viewer).
fn register_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<Result<(), PlotError>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            let bytes: &'static [u8] = include_bytes!("../fonts/DejaVuSans.ttf");
            plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).map_err(|_| PlotError::Font)
        })
        .clone()
}

/// The figure encoded in `format`.
fn encode(figure: &impl Figure, format: Format) -> Result<Vec<u8>, PlotError> {
    let (w, h) = figure.size();
    register_font()?;
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
                root.fill(&WHITE).map_err(drawing)?;
                figure.draw(&root)?;
                root.present().map_err(drawing)?;
            }
            Ok(svg.into_bytes())
        }
        Format::Png => {
            let mut rgb = vec![0u8; w as usize * h as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
                root.fill(&WHITE).map_err(drawing)?;
                figure.draw(&root)?;
                root.present().map_err(drawing)?;
            }
            let mut png = Vec::new();
            let mut encoder = png::Encoder::new(&mut png, w, h);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().map_err(drawing)?;
            writer.write_image_data(&rgb).map_err(drawing)?;
            writer.finish().map_err(drawing)?;
            Ok(png)
        }
    }
}

/// One response of every vehicle that has it: (vehicle, points (Hz, dB), points (Hz, °)).
type Curves<'a> = Vec<(&'a str, Vec<(f64, f64)>, Vec<(f64, f64)>)>;

/// Bode plots, a magnitude and a phase panel per distinct response among the vehicles.
struct Bode<'a> {
    panels: Vec<(String, String, Curves<'a>)>,
}

impl<'a> Bode<'a> {
    fn new(vehicles: &'a [VehicleReport]) -> Result<Bode<'a>, PlotError> {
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
            return Err(PlotError::NoResponse);
        }
        let mut panels = Vec::new();
        for (input, output) in pairs {
            let curves: Curves = vehicles
                .iter()
                .filter_map(|v| {
                    let r = v.responses.iter().find(|r| r.input == input && r.output == output)?;
                    // Points in increasing frequency, whatever order they were asked in.
                    let mut order: Vec<usize> = (0..r.hz.len()).filter(|&i| r.hz[i] > 0.0).collect();
                    order.sort_by(|&a, &b| r.hz[a].total_cmp(&r.hz[b]));
                    let db = order.iter().filter(|&&i| r.db[i].is_finite()).map(|&i| (r.hz[i], r.db[i])).collect();
                    let phase = unwrapped(
                        order.iter().filter(|&&i| r.phase_deg[i].is_finite()).map(|&i| (r.hz[i], r.phase_deg[i])),
                    );
                    Some((v.name.as_str(), db, phase))
                })
                .collect();
            if curves.iter().all(|(_, db, _)| Vec::is_empty(db)) {
                return Err(PlotError::NoPoint { input, output });
            }
            panels.push((input, output, curves));
        }
        Ok(Bode { panels })
    }
}

impl Figure for Bode<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 520 * self.panels.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        for (panel, (input, output, curves)) in root.split_evenly((self.panels.len(), 1)).iter().zip(&self.panels) {
            let title = format!("{input} → {output}");
            let (width, height) = panel.dim_in_pixel();
            let (charts, key) = panel.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
            let (top, bottom) = charts.split_vertically(height * 3 / 5);
            let (lo, hi) = extent(curves.iter().flat_map(|(_, db, _)| db.iter().map(|p| p.0))).expect("checked");
            let (lo, hi) = log_axis(lo, hi)?;
            let (ymin, ymax) = extent(curves.iter().flat_map(|(_, db, _)| db.iter().map(|p| p.1))).expect("checked");
            let (ymin, ymax) = linear_axis(ymin, ymax, 1.0)
                .map_err(|e| PlotError::Panel { title: title.to_string(), source: Box::new(e) })?;
            let mut magnitude = ChartBuilder::on(&top)
                .caption(&title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(30)
                .y_label_area_size(70)
                .build_cartesian_2d((lo..hi).log_scale(), ymin..ymax)
                .map_err(drawing)?;
            magnitude
                .configure_mesh()
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .y_labels(8)
                .y_desc(format!("|{output}/{input}| (dB re 1 {}/{})", unit(output), unit(input)))
                .draw()
                .map_err(drawing)?;
            overlay(&mut magnitude, &curves.iter().map(|(_, db, _)| db.clone()).collect::<Vec<_>>())?;
            let (pmin, pmax) =
                extent(curves.iter().flat_map(|(_, _, p)| p.iter().map(|p| p.1))).unwrap_or((-90.0, 90.0));
            let (pmin, pmax) = linear_axis(pmin, pmax, 5.0)
                .map_err(|e| PlotError::Panel { title: title.to_string(), source: Box::new(e) })?;
            let mut phase = ChartBuilder::on(&bottom)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d((lo..hi).log_scale(), pmin..pmax)
                .map_err(drawing)?;
            phase
                .configure_mesh()
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .y_labels(5)
                .x_desc("frequency (Hz)")
                .y_desc("phase (°)")
                .draw()
                .map_err(drawing)?;
            overlay(&mut phase, &curves.iter().map(|(_, _, p)| p.clone()).collect::<Vec<_>>())?;
            legend(&key, &curves.iter().map(|(name, ..)| *name).collect::<Vec<_>>())?;
        }
        Ok(())
    }
}

/// Bode plots (magnitude and phase) of every response of `vehicles`, in `format`.
pub fn bode(vehicles: &[VehicleReport], format: Format) -> Result<Vec<u8>, PlotError> {
    encode(&Bode::new(vehicles)?, format)
}

/// [`bode`] as SVG text.
pub fn bode_svg(vehicles: &[VehicleReport]) -> Result<String, PlotError> {
    Ok(String::from_utf8(bode(vehicles, Format::Svg)?).expect("SVG is text"))
}

/// Time histories, a panel per output of a simulation, every vehicle overlaid.
struct Histories<'a> {
    report: &'a mechnet::SimulationReport,
    names: Vec<String>,
}

impl<'a> Histories<'a> {
    fn new(report: &'a mechnet::SimulationReport) -> Result<Histories<'a>, PlotError> {
        let mut names: Vec<String> = Vec::new();
        for s in &report.simulations {
            for o in &s.outputs {
                if !names.contains(&o.name) {
                    names.push(o.name.clone());
                }
            }
        }
        if names.is_empty() || report.t.is_empty() {
            return Err(PlotError::Empty("there is nothing to plot"));
        }
        Ok(Histories { report, names })
    }
}

impl Figure for Histories<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 300 * self.names.len() as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let report = self.report;
        let (t0, t1) = (report.t[0], *report.t.last().expect("samples"));
        let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
        for (panel, name) in root.split_evenly((self.names.len(), 1)).iter().zip(&self.names) {
            let series: Vec<(&str, Vec<(f64, f64)>)> = report
                .simulations
                .iter()
                .filter_map(|s| {
                    let y = &s.outputs.iter().find(|o| &o.name == name)?.y;
                    Some((s.vehicle.as_str(), report.t.iter().copied().zip(y.iter().copied()).collect()))
                })
                .collect();
            let (lo, hi) = extent(series.iter().flat_map(|(_, p)| p.iter().map(|p| p.1))).unwrap_or((-1.0, 1.0));
            let (lo, hi) = linear_axis(lo, hi, 1e-12)
                .map_err(|e| PlotError::Panel { title: name.to_string(), source: Box::new(e) })?;
            let (width, _) = panel.dim_in_pixel();
            let (chart_area, key) = panel.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
            let mut chart = ChartBuilder::on(&chart_area)
                .caption(format!("{name} over road {}", report.simulations[0].road), ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d(t0..t1, lo..hi)
                .map_err(drawing)?;
            chart
                .configure_mesh()
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .x_desc("time (s)")
                .y_desc(format!("{name} ({})", unit(name)))
                .draw()
                .map_err(drawing)?;
            overlay(&mut chart, &series.iter().map(|(_, p)| p.clone()).collect::<Vec<_>>())?;
            legend(&key, &series.iter().map(|(vehicle, _)| *vehicle).collect::<Vec<_>>())?;
        }
        Ok(())
    }
}

/// Time histories of a simulation, in `format`.
pub fn time(report: &mechnet::SimulationReport, format: Format) -> Result<Vec<u8>, PlotError> {
    encode(&Histories::new(report)?, format)
}

/// [`time`] as SVG text.
pub fn time_svg(report: &mechnet::SimulationReport) -> Result<String, PlotError> {
    Ok(String::from_utf8(time(report, Format::Svg)?).expect("SVG is text"))
}

/// A sweep: with one varied parameter, a panel per measure against it; with two (a grid), a
/// heat map per measure. Points without values (an unstable car) are left out, and shown as
/// grey cells in a heat map.
struct SweepPlot<'a> {
    sweep: &'a mechnet::sweep::SweepResult,
}

impl Figure for SweepPlot<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 320 * self.sweep.measures.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let s = self.sweep;
        let label = |c: &mechnet::sweep::Column| {
            if c.unit.is_empty() { c.name.clone() } else { format!("{} ({})", c.name, c.unit) }
        };
        let panels = root.split_evenly((s.measures.len(), 1));
        for (j, (panel, measure)) in panels.iter().zip(&s.measures).enumerate() {
            let value = |r: &mechnet::sweep::Row| r.values.as_ref().map(|v| v[j]);
            let (x0, x1) = extent(s.rows.iter().map(|r| r.at[0])).ok_or(PlotError::Empty("the sweep has no points"))?;
            let (x0, x1) = linear_axis(x0, x1, 1e-12)?;
            match s.parameters.len() {
                1 => {
                    let points: Vec<(f64, f64)> = s.rows.iter().filter_map(|r| Some((r.at[0], value(r)?))).collect();
                    let (lo, hi) = extent(points.iter().map(|p| p.1)).unwrap_or((0.0, 1.0));
                    let (lo, hi) = linear_axis(lo, hi, 1e-12)?;
                    let mut chart = ChartBuilder::on(panel)
                        .caption(format!("{} of {} (sweep {})", measure.name, s.vehicle, s.name), ("sans-serif", 18))
                        .margin(12)
                        .x_label_area_size(40)
                        .y_label_area_size(80)
                        .build_cartesian_2d(x0..x1, lo..hi)
                        .map_err(drawing)?;
                    chart
                        .configure_mesh()
                        .x_label_formatter(&tick)
                        .y_label_formatter(&tick)
                        .x_desc(label(&s.parameters[0]))
                        .y_desc(label(measure))
                        .draw()
                        .map_err(drawing)?;
                    overlay(&mut chart, &[points])?;
                }
                2 if s.design == "grid" => {
                    let xs = distinct(s.rows.iter().map(|r| r.at[0]));
                    let ys = distinct(s.rows.iter().map(|r| r.at[1]));
                    let half = |v: &[f64], i: usize| {
                        let d = if v.len() > 1 { (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64 } else { 1.0 };
                        (v[i] - d / 2.0, v[i] + d / 2.0)
                    };
                    let (lo, hi) = extent(s.rows.iter().filter_map(value)).unwrap_or((0.0, 1.0));
                    let (width, _) = panel.dim_in_pixel();
                    let (chart_area, key) = panel.split_horizontally(width.saturating_sub(LEGEND_WIDTH));
                    let (gx0, gx1) = (half(&xs, 0).0, half(&xs, xs.len() - 1).1);
                    let (gy0, gy1) = (half(&ys, 0).0, half(&ys, ys.len() - 1).1);
                    let mut chart = ChartBuilder::on(&chart_area)
                        .caption(format!("{} of {} (sweep {})", measure.name, s.vehicle, s.name), ("sans-serif", 18))
                        .margin(12)
                        .x_label_area_size(40)
                        .y_label_area_size(80)
                        .build_cartesian_2d(gx0..gx1, gy0..gy1)
                        .map_err(drawing)?;
                    chart
                        .configure_mesh()
                        .disable_mesh()
                        .x_label_formatter(&tick)
                        .y_label_formatter(&tick)
                        .x_desc(label(&s.parameters[0]))
                        .y_desc(label(&s.parameters[1]))
                        .draw()
                        .map_err(drawing)?;
                    let shade = |v: Option<f64>| match v {
                        Some(v) if hi > lo => heat((v - lo) / (hi - lo)),
                        Some(_) => heat(0.5),
                        None => RGBColor(200, 200, 200),
                    };
                    chart
                        .draw_series(s.rows.iter().map(|r| {
                            let i = xs.iter().position(|&x| x == r.at[0]).expect("a grid value");
                            let k = ys.iter().position(|&y| y == r.at[1]).expect("a grid value");
                            let ((a, b), (c, d)) = (half(&xs, i), half(&ys, k));
                            Rectangle::new([(a, c), (b, d)], shade(value(r)).filled())
                        }))
                        .map_err(drawing)?;
                    // The colour scale: low (dark) to high (light), with its ends.
                    let font = ("sans-serif", 14).into_font();
                    for step in 0..=10 {
                        let y = 40 + 18 * step;
                        let colour = heat(1.0 - f64::from(step) / 10.0);
                        key.draw(&Rectangle::new([(8, y), (30, y + 18)], colour.filled())).map_err(drawing)?;
                    }
                    key.draw(&Text::new(tick(&hi), (36, 40), font.clone())).map_err(drawing)?;
                    key.draw(&Text::new(tick(&lo), (36, 40 + 18 * 10), font.clone())).map_err(drawing)?;
                }
                _ => {
                    return Err(PlotError::Dimensions);
                }
            }
        }
        Ok(())
    }
}

/// The distinct values, in increasing order.
fn distinct(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// A colour from dark blue (0) through green to yellow (1), as viridis does.
fn heat(t: f64) -> RGBColor {
    let stops =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let t = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let (i, f) = ((t.floor() as usize).min(stops.len() - 2), t - t.floor().min((stops.len() - 2) as f64));
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A sweep's measures over its varied parameters, in `format`.
pub fn sweep(result: &mechnet::sweep::SweepResult, format: Format) -> Result<Vec<u8>, PlotError> {
    encode(&SweepPlot { sweep: result }, format)
}

/// A search's candidates: the ranked ones (grey) and the Pareto front (coloured), the
/// objective against the first constraint's measure.
struct Pareto<'a> {
    search: &'a mechnet::search::SearchResult,
}

impl Figure for Pareto<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 600)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let s = self.search;
        let measure = s
            .pareto_measure
            .as_deref()
            .ok_or(PlotError::Empty("the search has no constraint: no Pareto front to plot"))?;
        let ranked: Vec<(f64, f64)> =
            s.ranking.iter().filter_map(|r| Some((r.objective, r.constraints.first()?.value))).collect();
        let front: Vec<(f64, f64)> = s.pareto.iter().map(|p| (p.objective, p.measure)).collect();
        let all = || ranked.iter().chain(&front);
        let (x0, x1) = extent(all().map(|p| p.0)).ok_or(PlotError::Empty("the search has no candidate to plot"))?;
        let (y0, y1) = extent(all().map(|p| p.1)).ok_or(PlotError::Empty("the search has no candidate to plot"))?;
        let ((x0, x1), (y0, y1)) = (linear_axis(x0, x1, 1e-12)?, linear_axis(y0, y1, 1e-12)?);
        let mut chart = ChartBuilder::on(root)
            .caption(format!("search {}: {} against {measure}", s.name, s.objective), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .x_desc(s.objective.clone())
            .y_desc(measure.to_owned())
            .draw()
            .map_err(drawing)?;
        let grey = RGBColor(150, 150, 150);
        chart.draw_series(ranked.iter().map(|&p| Circle::new(p, 4, grey.filled()))).map_err(drawing)?;
        overlay(&mut chart, &[front])?;
        Ok(())
    }
}

/// A search's figure, in `format`: a layout search's Pareto front and ranked candidates, or
/// a positive-real search's bounds against degree.
pub fn search(result: &mechnet::search::SearchResult, format: Format) -> Result<Vec<u8>, PlotError> {
    match result.max_degree {
        None => encode(&Pareto { search: result }, format),
        Some(_) => encode(&Bounds { search: result }, format),
    }
}

/// A positive-real search's objective against the degree allowed (the bound any passive strut
/// of that degree meets), with the layout search beside it: its best ranked layout of each
/// degree, and its best as a level line.
struct Bounds<'a> {
    search: &'a mechnet::search::SearchResult,
}

impl Figure for Bounds<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 600)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let s = self.search;
        let bounds: Vec<(f64, f64)> = s.degrees.iter().map(|d| (d.degree_limit as f64, d.objective)).collect();
        let layouts: Vec<(f64, f64)> =
            s.layouts.iter().flat_map(|l| &l.by_degree).map(|p| (p.degree as f64, p.objective)).collect();
        let best = s.layouts.as_ref().map(|l| l.best.objective);
        let ys = || bounds.iter().chain(&layouts).map(|p| p.1).chain(best);
        let (y0, y1) = extent(ys()).ok_or(PlotError::Empty("the search has no degree to plot"))?;
        let (y0, y1) = linear_axis(y0, y1, 1e-12)?;
        let last = bounds.iter().chain(&layouts).map(|p| p.0).fold(1.0, f64::max);
        let (x0, x1) = (0.5, last + 0.5);
        let (plot, side) = root.split_horizontally(root.dim_in_pixel().0 - LEGEND_WIDTH);
        let mut chart = ChartBuilder::on(&plot)
            .caption(format!("search {}: the best {} of each degree", s.name, s.objective), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_labels(last as usize + 1)
            .x_label_formatter(&|x: &f64| if x.fract() == 0.0 { format!("{x}") } else { String::new() })
            .y_label_formatter(&tick)
            .x_desc("McMillan degree")
            .y_desc(s.objective.clone())
            .draw()
            .map_err(drawing)?;
        let mut series = vec![bounds];
        let mut names = vec!["passive bound"];
        if s.layouts.is_some() {
            series.push(layouts);
            names.push("best layouts");
        }
        overlay(&mut chart, &series)?;
        if let Some(b) = best {
            let c = color(series.len());
            chart.draw_series(LineSeries::new([(x0, b), (x1, b)], c.stroke_width(1))).map_err(drawing)?;
            names.push("the best layout");
        }
        legend(&side, &names)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_read_as_written_and_never_repeat() {
        assert_eq!(tick(&10.0), "10");
        assert_eq!(tick(&0.5), "0.5");
        assert_eq!(tick(&2.0), "2");
        assert_eq!(tick(&1e-4), "1e-4");
        assert_eq!(tick(&0.0), "0");
        assert_ne!(tick(&10.0), tick(&20.0));
    }

    #[test]
    fn phase_is_unwrapped_across_the_180_degree_cut() {
        let wrapped = [(1.0, 170.0), (2.0, -175.0), (3.0, -100.0), (4.0, 175.0)];
        let p: Vec<f64> = unwrapped(wrapped.into_iter()).iter().map(|p| p.1).collect();
        assert_eq!(p, [170.0, 185.0, 260.0, 175.0]);
    }

    #[test]
    fn formats_follow_the_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.svg")), Ok(Format::Svg));
        assert_eq!(Format::from_path(Path::new("b.PNG")), Ok(Format::Png));
        assert!(Format::from_path(Path::new("b.pdf")).is_err());
        assert!(Format::from_path(Path::new("b")).is_err());
    }

    #[test]
    fn no_series_colour_is_yellow_and_all_differ() {
        for (i, c) in COLORS.iter().enumerate() {
            // Yellow: strong red and green, weak blue.
            assert!(!(c.0 > 200 && c.1 > 200 && c.2 < 120), "{c:?}");
            assert!(COLORS[..i].iter().all(|d| d != c));
        }
    }
}
