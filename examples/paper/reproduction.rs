//! The paper's results recomputed by mechnet: `docs/paper-reproduction.md` and its figures.
//!
//! Shared by the `paper_reproduction` example, which writes the files, and by a test, which
//! regenerates the text and compares it with the committed one.

use std::fmt::Write as _;
use std::path::Path;

use mechnet::stages::optimizer::Problem;
use mechnet::{
    AnalyzeOptions, CompileOptions, FrequencyGrid, Module, OptimizeOptions, Override, SimulateOptions,
    SimulationReport, StudyReport,
};

/// The generated document and figures.
pub struct Reproduction {
    /// `docs/paper-reproduction.md`.
    pub markdown: String,
    /// `(file name, SVG)` for `docs/figures/`.
    pub figures: Vec<(String, String)>,
}

/// The command that regenerates the document, written at its top.
pub const COMMAND: &str = "cargo run --release -p mechnet-tests --example paper_reproduction";

struct Paper {
    quarter: String,
    half: String,
}

fn compile(src: &str, overrides: &[(&str, f64)]) -> Module {
    let overrides = overrides.iter().map(|(n, v)| Override::flag(*n, format!("{v}"))).collect();
    mechnet::compile(src, &CompileOptions { overrides, ..Default::default() }).expect("the paper's files compile")
}

fn simulate(module: &Module, vehicles: &[&str], road: &str, outputs: &[&str]) -> SimulationReport {
    let options = SimulateOptions {
        vehicles: vehicles.iter().map(|s| (*s).to_owned()).collect(),
        road: road.into(),
        until: 5.0,
        dt: 1e-3,
        outputs: outputs.iter().map(|s| (*s).to_owned()).collect(),
        histories: true,
    };
    module.simulate(&options).expect("the paper's vehicles simulate")
}

/// The file with a road `ramp` added: from 0 at 1 s up to `height` at 1 s + `rise`, then held
/// (a logged table of three samples), under the right wheel only when `right`.
fn with_ramp(src: &str, height: f64, rise: f64, right: bool) -> Module {
    let table = format!("0,0\n1,0\n{},{height}\n", 1.0 + rise);
    let road = if right {
        "road ramp_right = table(\"ramp.csv\")\nroad ramp = sides(left = flat, right = ramp_right)\n"
    } else {
        "road ramp = table(\"ramp.csv\")\n"
    };
    let files = mechnet::Files::from([("ramp.csv".to_owned(), table)]);
    mechnet::compile(&format!("{src}\n{road}"), &CompileOptions { files, ..Default::default() })
        .expect("the paper's files compile with a ramp")
}

/// The rise time of a ramp under which the old car's peak `output` is `target`, by bisection
/// (the peak falls as the rise lengthens).
fn fitted_rise(src: &str, height: f64, right: bool, output: &str, target: f64) -> f64 {
    let at = |rise: f64| peak(&with_ramp(src, height, rise, right), "old", "ramp", output);
    let (mut lo, mut hi) = (1e-4, 0.5);
    assert!(at(lo) > target && at(hi) < target, "no ramp gives the paper's {target}");
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if at(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Peak |output| of one vehicle over a road.
fn peak(module: &Module, vehicle: &str, road: &str, output: &str) -> f64 {
    simulate(module, &[vehicle], road, &[output]).simulations[0].outputs[0].summary.peak
}

fn run_study(src: &str, name: &str) -> StudyReport {
    let request = OptimizeOptions { studies: vec![name.into()], method: None };
    let module = mechnet::compile(src, &CompileOptions::default()).expect("the paper's files compile");
    module.optimize(&request).expect("the paper's studies run").studies.remove(0)
}

fn optimum(s: &StudyReport) -> Vec<(&str, f64)> {
    s.variables.iter().map(|v| (v.name.as_str(), v.optimum)).collect()
}

/// One simulation of `vehicle` over `road` under a new name, for overlays.
fn renamed(module: &Module, vehicle: &str, road: &str, outputs: &[&str], name: &str) -> SimulationReport {
    let mut r = simulate(module, &[vehicle], road, outputs);
    r.simulations[0].vehicle = name.into();
    r
}

fn merge(parts: Vec<SimulationReport>) -> SimulationReport {
    let t = parts[0].t.clone();
    let warnings = parts.iter().flat_map(|p| p.warnings.clone()).collect();
    SimulationReport {
        schema: mechnet::JSON_SCHEMA,
        simulations: parts.into_iter().flat_map(|p| p.simulations).collect(),
        t,
        warnings,
    }
}

/// Four significant digits.
fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

fn percent(old: f64, new: f64) -> String {
    format!("{:.2} %", 100.0 * (old - new) / old)
}

/// A parameter as a design table shows it: whole N/m and N·s/m, kg to two decimals.
fn param(name: &str, v: f64) -> String {
    if name == "b" { format!("{v:.2}") } else { format!("{v:.0}") }
}

/// The paper's eq. 22, its roll-angle response surface.
fn eq22(k: f64, c: f64, b: f64, kt: f64) -> f64 {
    0.159 - 5.236e-7 * k + 2.118e-11 * k * k - 1.35e-5 * c + 1.138e-8 * c * c - 1.136e-6 * kt + 6.555e-12 * kt * kt
        - 7.75e-4 * b
        + 2.838e-5 * b * b
}

/// The paper's eq. 13, its body-displacement response surface, with k_t in N/m as printed.
fn eq13(k: f64, c: f64, b: f64, kt: f64) -> f64 {
    0.052 + 1.114e-7 * k - 6.853e-12 * k * k - 1.086e-5 * c + 4.597e-9 * c * c + 2.413e-7 * b - 1.049e-12 * b * b
        + 7.957e-4 * kt
        - 6.993e-6 * kt * kt
}

/// Recomputes everything from the files under `root/networks/paper`.
pub fn reproduce(root: &Path) -> Reproduction {
    let read = |f: &str| std::fs::read_to_string(root.join("networks/paper").join(f)).expect("networks/paper");
    let paper = Paper { quarter: read("quarter.mnet"), half: read("half.mnet") };
    let mut md = String::new();
    let mut figures = Vec::new();
    header(&mut md);
    quarter_car(&paper, &mut md, &mut figures);
    half_car(&paper, &mut md, &mut figures);
    surfaces(&mut md);
    Reproduction { markdown: md, figures }
}

fn header(md: &mut String) {
    let _ = write!(
        md,
        "# The paper reproduced\n\n\
         Generated by `{COMMAND}` from `networks/paper/quarter.mnet` and `networks/paper/half.mnet`; \
         do not edit by hand (a test regenerates this file and compares). Every number below is \
         computed by mechnet; the paper's are quoted from its Tables 3, 4, 7 and 8.\n\n\
         **Readings.** The paper's \"hump\" is taken as a held step of height H₀ at t = 1 s (the paper \
         gives no shape); the equations are the physically correct ones \
         ([paper-notes.md](paper-notes.md) lists where the printed ones are wrong). Time measures \
         are over 5 s sampled at 1 ms, integrated exactly (matrix exponential). \"rsm\" is the \
         paper's method (L27 design, quadratic surfaces, SQP, then the true model at the surface's \
         optimum); \"direct\" optimises the true model ([optimisation.md](optimisation.md)).\n\n"
    );
}

/// A car's two studies run, and its models at their optima.
struct Studied {
    /// The file as written: the old, new and opt cars at the paper's values.
    base: Module,
    rsm: StudyReport,
    direct: StudyReport,
    at_rsm: Module,
    at_direct: Module,
    /// The constraint's limits, judged as the optimiser judges them.
    limits: Problem,
}

impl Studied {
    fn new(src: &str, rsm: &str, direct: &str) -> Studied {
        let (rsm, direct) = (run_study(src, rsm), run_study(src, direct));
        let c = &rsm.constraints[0];
        let limits = Problem { lower: vec![], upper: vec![], limits: vec![(c.lower, c.upper)] };
        Studied {
            base: compile(src, &[]),
            at_rsm: compile(src, &optimum(&rsm)),
            at_direct: compile(src, &optimum(&direct)),
            rsm,
            direct,
            limits,
        }
    }

    fn lower(&self) -> f64 {
        self.limits.limits[0].0.expect("a range")
    }

    fn upper(&self) -> f64 {
        self.limits.limits[0].1.expect("a range")
    }

    /// Whether a value of the constrained measure meets its limits.
    fn within(&self, value: f64) -> bool {
        self.limits.feasible(&[0.0, value])
    }
}

/// A model in Table 4 or 8: its label, the paper's value and improvement for it ("—" where the
/// paper has none), and the vehicle of a module that builds it.
struct TableModel<'a> {
    label: &'a str,
    paper: &'a str,
    paper_gain: &'a str,
    module: &'a Module,
    vehicle: &'a str,
}

/// Table 4 or 8: each model's peak `objective` over the hump (labelled `label`), its improvement
/// over the first model, and its peak `constraint` against the study's limits. Returns the
/// objective peaks.
fn peak_table(
    md: &mut String,
    s: &Studied,
    objective: (&str, &str),
    constraint: &str,
    models: &[TableModel],
) -> Vec<f64> {
    let (output, label) = objective;
    let _ = writeln!(
        md,
        "| model | paper {label} | mechnet {label} | paper improvement | mechnet improvement | mechnet max {constraint} (m) | {constraint} within limits |\n|---|---|---|---|---|---|---|"
    );
    let peaks: Vec<f64> = models.iter().map(|r| peak(r.module, r.vehicle, "hump", output)).collect();
    for (r, &p) in models.iter().zip(&peaks) {
        let c = peak(r.module, r.vehicle, "hump", constraint);
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} |",
            r.label,
            r.paper,
            sig(p),
            r.paper_gain,
            percent(peaks[0], p),
            sig(c),
            if s.within(c) { "yes" } else { "**no**" }
        );
    }
    md.push('\n');
    peaks
}

/// The header of a table of [`gains_row`]s, for an output shown as `symbol`.
fn gains_header(md: &mut String, symbol: &str) {
    let _ = writeln!(
        md,
        "| reading | old max {symbol} | new max {symbol} | opt max {symbol} | new vs old | opt vs old |\n|---|---|---|---|---|---|"
    );
}

/// A row of the old, new and opt cars' peak `output` over `road`, with their improvements over
/// the old car; returns the peaks.
fn gains_row(md: &mut String, label: &str, m: &Module, road: &str, output: &str) -> [f64; 3] {
    let p = ["old", "new", "opt"].map(|v| peak(m, v, road, output));
    let _ = writeln!(
        md,
        "| {label} | {} | {} | {} | {} | {} |",
        sig(p[0]),
        sig(p[1]),
        sig(p[2]),
        percent(p[0], p[1]),
        percent(p[0], p[2])
    );
    p
}

fn quarter_car(paper: &Paper, md: &mut String, figures: &mut Vec<(String, String)>) {
    let src = &paper.quarter;
    let studied = Studied::new(src, "qc_rsm", "qc_direct");
    let Studied { base: m, rsm, direct, at_rsm, at_direct, .. } = &studied;
    let (lo, hi) = (studied.lower(), studied.upper());

    md.push_str("## Quarter car (section 4)\n\n");
    let _ = write!(
        md,
        "Table 1's car (Ms = 63 kg, Mu = 12 kg) over a 0.05 m step. The studies minimise the peak \
         body displacement max|zs| subject to the peak wheel displacement max|zu| in \
         {} m .. {} m (eqs. 15–16), varying k, c, b and k_t within Table 2's bounds.\n\n",
        sig(lo),
        sig(hi)
    );
    md.push_str("### Table 4: peak body displacement\n\n");
    let row = |label, paper, paper_gain, module, vehicle| TableModel { label, paper, paper_gain, module, vehicle };
    let peaks = peak_table(
        md,
        &studied,
        ("zs", "max zs (m)"),
        "zu",
        &[
            row("old (spring ∥ damper)", "0.0752", "0 %", m, "old"),
            row("new (b = 20 kg in parallel)", "—", "—", m, "new"),
            row("opt, the paper's Table 3 values", "0.0629", "16.36 %", m, "opt"),
            row("opt, mechnet rsm", "—", "—", at_rsm, "new"),
            row("opt, mechnet direct", "—", "—", at_direct, "new"),
        ],
    );
    let (old, opt, direct_zs) = (peaks[0], peaks[2], peaks[4]);
    let paper_opt_zu = peak(m, "opt", "hump", "zu");
    let _ = write!(
        md,
        "mechnet's old car peaks {:.1} % above the paper's 0.0752 m. Its direct optimum ({} m) is {} \
         than the paper's optimal parameters evaluated in the same model ({} m), with the wheel {} \
         the limits; the paper's optimum gives max zu = {} m, {} them. Measured from the old car, as \
         Table 4 does, the improvement is {} against the paper's 16.36 %.\n\n",
        100.0 * (old - 0.0752) / 0.0752,
        sig(direct_zs),
        if direct_zs <= opt { "lower" } else { "**higher**" },
        sig(opt),
        if direct.feasible { "within" } else { "**outside**" },
        sig(paper_opt_zu),
        if studied.within(paper_opt_zu) { "within" } else { "outside" },
        percent(old, direct_zs),
    );
    let _ = write!(
        md,
        "The rsm run's surfaces predict max zs = {} m and max zu = {} m at their optimum; the true \
         model gives {} m and {} m{}.\n\n",
        sig(rsm.objective.predicted.unwrap_or(f64::NAN)),
        sig(rsm.constraints[0].predicted.unwrap_or(f64::NAN)),
        sig(rsm.objective.optimum),
        sig(rsm.constraints[0].optimum),
        if rsm.feasible {
            String::new()
        } else {
            format!(
                ": the quadratic surface puts the optimum on the wheel limit, and the true model is \
                 {:.1} µm beyond it, so `mechnet optimize` reports the constraint violated and exits 1 \
                 (the paper's method gives no such check)",
                1e6 * (rsm.constraints[0].optimum - hi)
            )
        }
    );
    table_3_or_7(md, "Table 3", [20727.0, 1363.0, 28.0, 78182.0], rsm, direct);

    // Hump shapes.
    md.push_str("### How the hump's shape changes the peaks\n\n");
    md.push_str(
        "Bumps of the same 0.05 m crossed at 10 m/s over 1 m (0.1 s), and a ramp up to a held 0.05 m, \
         against the held step:\n\n",
    );
    gains_header(md, "zs (m)");
    for (road, label) in [
        ("hump", "step (held)"),
        ("hump_cosine", "cosine bump"),
        ("hump_sine", "half-sine bump"),
        ("hump_flat", "trapezoid bump"),
    ] {
        gains_row(md, &format!("{label} (`{road}`)"), m, road, "zs");
    }
    let rise = fitted_rise(src, 0.05, false, "zs", 0.0752);
    let p = gains_row(
        md,
        &format!("a ramp to 0.05 m over {:.1} ms, then held", 1e3 * rise),
        &with_ramp(src, 0.05, rise, false),
        "ramp",
        "zs",
    );
    let _ = write!(
        md,
        "\nA bump that returns to the road's level excites the body less than a held step, and the \
         inerter's gain shrinks with it: the paper's improvements belong to a step-like input. The \
         last row's rise time is fitted (bisection) so that the old car peaks at the paper's \
         0.0752 m: reached over {:.0} ms, the held step reproduces Table 4's old value, and the \
         paper's optimum then peaks at {} m (Table 4: 0.0629 m), an improvement of {} (Table 4: \
         16.36 %). Table 4 is thus close to what the correct quarter-car equations give for a hump \
         that rises over about {:.0} ms, which the paper does not state; mechnet keeps the held \
         step, the reading that needs no invented number.\n\n",
        1e3 * rise,
        sig(p[2]),
        percent(p[0], p[2]),
        1e3 * rise,
    );

    // Figures 13–16.
    let fig = |name: &str, outputs: &[&str], parts: Vec<SimulationReport>| -> (String, String) {
        let mut report = merge(parts);
        for s in &mut report.simulations {
            s.outputs.retain(|o| outputs.contains(&o.name.as_str()));
        }
        (format!("{name}.svg"), mechnet_plot::time_svg(&report).expect("plot"))
    };
    let three = || simulate(m, &["old", "new", "series_car"], "hump", &["zs_acc", "zs"]);
    figures.push(fig("fig13-zs-acc", &["zs_acc"], vec![three()]));
    figures.push(fig("fig14-zs", &["zs"], vec![three()]));
    let mut by_b = vec![renamed(m, "old", "hump", &["zs"], "old")];
    for b in [10.0, 20.0, 30.0] {
        by_b.push(renamed(&compile(src, &[("b", b)]), "new", "hump", &["zs"], &format!("new, b = {b} kg")));
    }
    figures.push(fig("fig15-zs-by-b", &["zs"], by_b));
    figures.push(fig(
        "fig16-zs-opt",
        &["zs"],
        vec![
            simulate(m, &["old", "new"], "hump", &["zs"]),
            renamed(m, "opt", "hump", &["zs"], "opt (paper's Table 3)"),
            renamed(at_direct, "new", "hump", &["zs"], "opt (mechnet direct)"),
        ],
    ));
    // Figure 8: frequency responses zr → zs_acc.
    let grid = FrequencyGrid((0..200).map(|i| 10f64.powf(i as f64 / 199.0 * 20f64.log10())).collect());
    let options = AnalyzeOptions {
        vehicles: vec!["old".into(), "new".into(), "series_car".into()],
        responses: vec![("zr".into(), "zs_acc".into())],
        grid,
        white_road: None,
        state_space: false,
    };
    let report = m.analyze(&options).expect("analysis");
    figures.push(("fig08-zr-zs-acc.svg".into(), mechnet_plot::bode_svg(&report.vehicles).expect("plot")));
    md.push_str(
        "Figures: [13](figures/fig13-zs-acc.svg) body acceleration and [14](figures/fig14-zs.svg) \
         body displacement of the old, new and series cars; [15](figures/fig15-zs-by-b.svg) the \
         parallel strut for b = 10, 20, 30 kg; [16](figures/fig16-zs-opt.svg) old, new and both \
         optima; [8](figures/fig08-zr-zs-acc.svg) the frequency responses zr → z̈s (1–20 Hz). The \
         series car rings at its lightly damped modes and settles: it is stable, not unstable as \
         the paper says.\n\n",
    );
}

fn table_3_or_7(md: &mut String, table: &str, paper: [f64; 4], rsm: &StudyReport, direct: &StudyReport) {
    let _ = write!(md, "### {table}: optimal parameters\n\n");
    md.push_str("| model | k (N/m) | c (N·s/m) | b (kg) | k_t (N/m) | evaluations |\n|---|---|---|---|---|---|\n");
    md.push_str("| old | 24000 | 1200 | — | 70000 | |\n| new | 24000 | 1200 | 20 | 70000 | |\n");
    let names = ["k", "c", "b", "kt"];
    let _ = writeln!(
        md,
        "| opt, paper | {} | |",
        names.iter().zip(paper).map(|(n, v)| param(n, v)).collect::<Vec<_>>().join(" | ")
    );
    for s in [rsm, direct] {
        let cells: Vec<String> = s.variables.iter().map(|v| param(&v.name, v.optimum)).collect();
        let _ = writeln!(md, "| opt, mechnet {} | {} | {} |", s.method, cells.join(" | "), s.evaluations);
    }
    md.push('\n');
}

fn half_car(paper: &Paper, md: &mut String, figures: &mut Vec<(String, String)>) {
    let src = &paper.half;
    let studied = Studied::new(src, "hc_rsm", "hc_direct");
    let Studied { base: m, rsm, direct, at_rsm, at_direct, .. } = &studied;

    md.push_str("## Half car (section 5)\n\n");
    let _ = write!(
        md,
        "Table 5's roll-plane car (M = 126 kg, I = 15.1 kg·m², a = 0.6 m) with a 0.1 m step under \
         the right wheel. The studies minimise the peak roll angle subject to the peak body heave \
         max|z| in {} m .. {} m (eq. 24).\n\n",
        sig(studied.lower()),
        sig(studied.upper())
    );
    md.push_str("### Table 8: peak roll angle\n\n");
    let row = |label, paper, paper_gain, module, vehicle| TableModel { label, paper, paper_gain, module, vehicle };
    let peaks = peak_table(
        md,
        &studied,
        ("roll", "max φ (rad)"),
        "z",
        &[
            row("old", "0.114", "0 %", m, "old"),
            row("new (b = 20 kg)", "0.098", "14.03 %", m, "new"),
            row("opt, the paper's Table 7 values", "0.090", "21.05 %", m, "opt"),
            row("opt, mechnet rsm", "—", "—", at_rsm, "new"),
            row("opt, mechnet direct", "—", "—", at_direct, "new"),
        ],
    );
    let (old, new, opt, direct_roll) = (peaks[0], peaks[1], peaks[2], peaks[4]);
    let _ = write!(
        md,
        "mechnet's direct optimum ({} rad) is {} than the paper's optimal parameters in the same \
         model ({} rad), and lands near the paper's Table 7 in b and c (below). The inerter's gains \
         are {} the paper's.\n\n",
        sig(direct_roll),
        if direct_roll <= opt { "lower" } else { "**higher**" },
        sig(opt),
        if 100.0 * (old - new) / old < 14.03 && 100.0 * (old - opt) / old < 21.05 {
            "smaller than"
        } else {
            "as large as"
        },
    );
    table_3_or_7(md, "Table 7", [20727.0, 1036.0, 16.63, 78182.0], rsm, direct);

    // Why Table 8 differs.
    md.push_str("### Why mechnet's roll angles differ from Table 8\n\n");
    let _ = write!(
        md,
        "The half car splits exactly into a heave quarter car and a roll quarter car (see \
         [models.md](models.md)); for roll, the body's effective mass per side is I/(2a²) = {} kg \
         against the wheel's 12 kg, so a right-wheel step drives a light, wheel-dominated mode. \
         mechnet's old-car roll peak is {} rad against the paper's 0.114. Candidate readings, each \
         computed by mechnet:\n\n",
        sig(15.1 / (2.0 * 0.36)),
        sig(old)
    );
    gains_header(md, "φ");
    let _ = writeln!(md, "| the paper, Table 8 | 0.114 | 0.098 | 0.090 | 14.03 % | 21.05 % |");
    let mut gains: Vec<f64> = Vec::new();
    let mut row = |md: &mut String, label: &str, m: &Module, road: &str| {
        let p = gains_row(md, label, m, road, "roll");
        gains.extend([100.0 * (p[0] - p[1]) / p[0], 100.0 * (p[0] - p[2]) / p[0]]);
    };
    row(md, "mechnet: I = 15.1 kg·m², held step", m, "hump");
    let heavy = src.replace("roll_inertia   = 15.1 kg*m^2", "roll_inertia   = 45.36 kg*m^2");
    assert_ne!(&heavy, src, "half.mnet declares I = 15.1 kg*m^2");
    row(md, "I = M a² = 45.36 kg·m² (eq. 17 without its /3)", &compile(&heavy, &[]), "hump");
    for (road, label) in [
        ("hump_cosine", "cosine bump, 1 m at 10 m/s"),
        ("hump_sine", "half-sine bump, 1 m at 10 m/s"),
        ("hump_flat", "trapezoid bump, 1 m at 10 m/s"),
    ] {
        row(md, label, m, road);
    }
    let long = src.replace("length = 1 m", "length = 2 m");
    assert_ne!(&long, src, "half.mnet's bumps are 1 m long");
    for (road, label) in [("hump_cosine", "cosine bump, 2 m at 10 m/s"), ("hump_sine", "half-sine bump, 2 m at 10 m/s")]
    {
        row(md, label, &compile(&long, &[]), road);
    }
    let rise = fitted_rise(src, 0.1, true, "roll", 0.114);
    row(
        md,
        &format!("a ramp to 0.1 m over {:.1} ms (rise fitted to the old car's 0.114 rad)", 1e3 * rise),
        &with_ramp(src, 0.1, rise, true),
        "ramp",
    );
    let (least, most) = gains.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| (a.min(g), b.max(g)));
    let _ = write!(
        md,
        "\nNo reading tried reproduces the paper's improvements: across these rows the new and opt \
         cars gain {least:.1} % to {most:.1} % over the old one, where the paper reports 14.03 % \
         and 21.05 %. The printed equations do not explain it either. Eq. 17's moment signs make \
         the roll stiffness negative (the car would capsize). Eq. 18's damper term on the body \
         displacement z₂ instead of ż₂ acts only in heave (heave and roll decouple for a symmetric \
         car), where it makes the car unstable. Its right-side inerter term aφ instead of aφ̈ takes \
         the roll acceleration out of that inerter, which weakens its effect on roll rather than \
         strengthening it. The paper's eq. 22 surface evaluated at old, new and opt gives "
    );
    let _ = write!(
        md,
        "{}, {} and {} rad: close to Table 8's old value but not to the others, so Table 8 does \
         not come from eq. 22 either. mechnet keeps the physically correct model and reports its \
         own numbers.\n\n",
        sig(eq22(24000.0, 1200.0, 0.0, 70000.0)),
        sig(eq22(24000.0, 1200.0, 20.0, 70000.0)),
        sig(eq22(20727.0, 1036.0, 16.63, 78182.0)),
    );

    // Figure 19.
    let mut report = merge(vec![
        simulate(m, &["old", "new"], "hump", &["roll"]),
        renamed(m, "opt", "hump", &["roll"], "opt (paper's Table 7)"),
        renamed(at_direct, "new", "hump", &["roll"], "opt (mechnet direct)"),
    ]);
    report.simulations.iter_mut().for_each(|s| s.road = "hump (right wheel)".into());
    figures.push(("fig19-roll.svg".into(), mechnet_plot::time_svg(&report).expect("plot")));
    md.push_str("Figure [19](figures/fig19-roll.svg): the roll angle of the old, new and both optimal cars.\n\n");
}

fn surfaces(md: &mut String) {
    md.push_str("## The paper's response surfaces (eqs. 13 and 22)\n\n");
    let _ = writeln!(
        md,
        "Eq. 13 as printed gives max zs = {} m at Table 1's values: its k_t terms are off by the \
         scale of k_t. Read with k_t in kN/m it gives {} m (old) and {} m (opt), still not Table 4's \
         0.0752 and 0.0629, and its terms pull the other way from Table 3: within the bounds it \
         decreases with k (the optimum would be k = 28000, not 20727) and increases with b (b = 10, \
         not 28). Eq. 22's b terms are least at b = {} kg, where Table 7 has 16.63. Neither surface \
         is used; mechnet fits its own from its own L27 runs (`mechnet optimize --json` lists their \
         terms and R²).",
        sig(eq13(24000.0, 1200.0, 20.0, 70000.0)),
        sig(eq13(24000.0, 1200.0, 0.0, 70.0)),
        sig(eq13(20727.0, 1363.0, 28.0, 78.182)),
        sig(7.75e-4 / (2.0 * 2.838e-5)),
    );
}
