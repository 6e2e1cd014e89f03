//! Time responses: exact discretisation of the LTI model for inputs that are linear between
//! samples (a held step is one), and summaries of each output.
//!
//! Over a step h the augmented system d/dt (x, u, v) = ([A B 0; 0 0 I; 0 0 0]) (x, u, v), with
//! v the input's slope, is exact for piecewise-linear inputs, so one matrix exponential gives
//! x(t + h) = Φ x + Γ₀ u(t⁺) + Γ₁ (u((t + h)⁻) − u(t⁺)) with no approximation. A jump between
//! two samples (a step at a time off the grid) splits that interval at the jump.

use mechnet_vehicle::StateSpace;
use nalgebra::{DMatrix, DVector};

use crate::numeric::{NumericError, exponential};

use serde::Serialize;

/// How one output behaved.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Summary {
    /// Largest value.
    pub max: f64,
    /// When.
    pub max_time: f64,
    /// Smallest (signed) value.
    pub min: f64,
    /// When.
    pub min_time: f64,
    /// Largest |y|.
    pub peak: f64,
    /// When.
    pub peak_time: f64,
    /// Root mean square over the samples.
    pub rms: f64,
    /// The value at the horizon.
    #[serde(rename = "final")]
    pub final_value: f64,
    /// The value the model settles to once the road keeps one height, (D − C A⁻¹ B)·u∞;
    /// `None` when there is none (a road that keeps changing, a model that is not
    /// asymptotically stable).
    pub steady_state: Option<f64>,
    /// From when on |y − steady_state| stays within 2 % of max(|steady_state|, peak); `None`
    /// when there is no steady state or the run ends before the output settles.
    pub settling_time: Option<f64>,
    /// Why `steady_state` or `settling_time` is `None` (JSON `null`), when one is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<&'static str>,
}

/// One output's history and summary.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct OutputHistory {
    /// The output's name.
    pub name: String,
    /// Its summary.
    #[serde(flatten)]
    pub summary: Summary,
    /// Samples, at the simulation's times (empty, and absent from JSON, unless histories
    /// were asked for).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub y: Vec<f64>,
}

/// A simulation's sample times and the chosen outputs.
#[derive(Clone, Debug)]
pub struct Simulation {
    /// Sample times, s: 0, dt, 2 dt, … up to the horizon (empty unless histories were asked for).
    pub t: Vec<f64>,
    /// The outputs asked for.
    pub outputs: Vec<OutputHistory>,
}

/// Largest ratio of an output's terms to its value that is accepted: rounding in f64 costs
/// about ε·ratio of the value, so this keeps about eight digits.
pub const MAX_CANCELLATION: f64 = 1e7;

/// Writes the input vector just after (`right`) or just before time `t` into the slice.
pub type InputFn<'a> = &'a dyn Fn(f64, bool, &mut [f64]);

/// The discrete transition of one step: (Φ, Γ₀, Γ₁).
type Transition = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);

/// Discrete transition for step `h`.
fn discretise(ss: &StateSpace, h: f64) -> Result<Transition, NumericError> {
    let (n, m) = (ss.a.nrows(), ss.b.ncols());
    let mut f = DMatrix::<f64>::zeros(n + 2 * m, n + 2 * m);
    f.view_mut((0, 0), (n, n)).copy_from(&(&ss.a * h));
    f.view_mut((0, n), (n, m)).copy_from(&(&ss.b * h));
    for i in 0..m {
        f[(n + i, n + m + i)] = 1.0; // u̇ = v, with v scaled by h below
    }
    let e = exponential(&f)?;
    let phi = e.view((0, 0), (n, n)).into_owned();
    let g0 = e.view((0, n), (n, m)).into_owned();
    let g1 = e.view((0, n + m), (n, m)).into_owned();
    Ok((phi, g0, g1))
}

/// Simulates from rest for `until` seconds with sample step `dt`. `input(t, right)` gives the
/// inputs just after (`right`) or just before t; `breaks` (sorted) are the times where they
/// jump or change slope. An interval with a break inside is split there, so that every piece
/// is exact; breaks on the sample grid cost nothing. `settles_to` is the input the road keeps
/// from some time within the run on, if it does (and the model is asymptotically stable): the
/// outputs' steady states follow from it. Summaries are kept as the run goes; the samples
/// only when `histories` asks for them, so a long run costs no memory. Fails when f64 cannot
/// discretise the model faithfully (see [`NumericError`]) or a sample is not finite.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    ss: &StateSpace,
    input: InputFn,
    breaks: &[f64],
    until: f64,
    dt: f64,
    outputs: &[usize],
    settles_to: Option<&[f64]>,
    histories: bool,
) -> Result<Simulation, NumericError> {
    let steps = (until / dt).round().max(1.0) as usize;
    let (phi, g0, g1) = discretise(ss, dt)?;
    let (n, m) = (ss.a.nrows(), ss.b.ncols());
    // One step is x⁺ = Φ x + Γ₀ u + Γ₁ Δu: a single product of [Φ Γ₀ Γ₁] with the stacked
    // w = [x; u; Δu], and each output a single dot product of [c d d₁/dt] with w.
    let width = n + 2 * m;
    let mut step = DMatrix::<f64>::zeros(n, width);
    step.columns_mut(0, n).copy_from(&phi);
    step.columns_mut(n, m).copy_from(&g0);
    step.columns_mut(n + m, m).copy_from(&g1);
    let rows: Vec<DVector<f64>> = outputs
        .iter()
        .map(|&o| {
            let mut r = DVector::<f64>::zeros(width);
            r.rows_mut(0, n).copy_from(&ss.c.row(o).transpose());
            r.rows_mut(n, m).copy_from(&ss.d.row(o).transpose());
            r.rows_mut(n + m, m).copy_from(&(ss.d_dot.row(o).transpose() / dt));
            r
        })
        .collect();
    let time = |k: usize| k as f64 * dt;
    // One pass over the run, handing `visit` each sample's w = [x; u; Δu]; returns the last w.
    let run = |visit: &mut dyn FnMut(usize, &DVector<f64>)| -> Result<DVector<f64>, NumericError> {
        let mut w = DVector::<f64>::zeros(width);
        let mut next = DVector::<f64>::zeros(n);
        let mut u_end = vec![0.0; m];
        let mut next_break = 0;
        // Whether the input just after this sample equals the one just before it (no break
        // here), which the previous step has already evaluated.
        let mut continuous = false;
        for k in 0..=steps {
            let tk = time(k);
            if continuous {
                w.as_mut_slice()[n..n + m].copy_from_slice(&u_end);
            } else {
                input(tk, true, &mut w.as_mut_slice()[n..n + m]);
            }
            if k < steps {
                input(time(k + 1), false, &mut u_end);
            } else {
                u_end.copy_from_slice(&w.as_slice()[n..n + m]);
            }
            for i in 0..m {
                w[n + m + i] = u_end[i] - w[n + i];
            }
            visit(k, &w);
            if k == steps {
                break;
            }
            // Breaks strictly inside (tk, tk+1), to within a billionth of a step.
            let (lo, hi) = (tk + 1e-9 * dt, time(k + 1) - 1e-9 * dt);
            while next_break < breaks.len() && breaks[next_break] <= lo {
                next_break += 1;
            }
            let first_inside = next_break;
            while next_break < breaks.len() && breaks[next_break] < hi {
                next_break += 1;
            }
            let cuts = &breaks[first_inside..next_break];
            continuous = breaks.get(next_break).is_none_or(|&b| b > time(k + 1) + 1e-9 * dt);
            if cuts.is_empty() {
                next.gemv(1.0, &step, &w, 0.0);
            } else {
                // Split at each break: exact on each piece.
                let (mut u, mut du) = (DVector::<f64>::zeros(m), DVector::<f64>::zeros(m));
                next.copy_from(&w.rows(0, n));
                let mut from = tk;
                for &cut in cuts.iter().chain(std::iter::once(&time(k + 1))) {
                    let (p, a0, a1) = discretise(ss, cut - from)?;
                    input(from, true, u.as_mut_slice());
                    input(cut, false, du.as_mut_slice());
                    du -= &u;
                    next = &p * &next + &a0 * &u + &a1 * &du;
                    from = cut;
                }
            }
            w.rows_mut(0, n).copy_from(&next);
        }
        Ok(w)
    };

    // The first pass: streaming statistics, the histories if asked for, and each entry's
    // largest |wⱼ|, so that Σⱼ|rⱼ|·max|wⱼ| bounds an output's terms: against its largest |y| it
    // measures what cancellation has taken.
    let mut stats = vec![Running::default(); outputs.len()];
    let mut largest = DVector::<f64>::zeros(width);
    let mut y: Vec<Vec<f64>> = vec![Vec::with_capacity(if histories { steps + 1 } else { 0 }); outputs.len()];
    let mut finite = true;
    let mut w = run(&mut |k, w| {
        largest.zip_apply(w, |l, x| *l = l.max(x.abs()));
        for i in 0..rows.len() {
            let v = rows[i].dot(w);
            finite &= v.is_finite();
            stats[i].add(time(k), v);
            if histories {
                y[i].push(v);
            }
        }
    })?;
    if !finite {
        return Err(NumericError::OutOfRange);
    }
    for ((&o, s), r) in outputs.iter().zip(&stats).zip(&rows) {
        let (value, terms) = (s.max.abs().max(s.min.abs()), r.abs().dot(&largest));
        if terms > MAX_CANCELLATION * value {
            return Err(NumericError::Cancellation { output: ss.outputs[o].clone(), ratio: terms / value });
        }
    }

    // y∞ = D u∞ + C x∞ with A x∞ + B u∞ = 0.
    let settled = settles_to.and_then(|u| {
        let u = DVector::from_column_slice(u);
        let x = ss.a.clone().lu().solve(&(-(&ss.b * &u)))?;
        x.iter().all(|v| v.is_finite()).then_some((u, x))
    });
    let steady_states: Vec<Option<f64>> = outputs
        .iter()
        .map(|&o| settled.as_ref().map(|(u, x)| ss.c.row(o).dot(&x.transpose()) + ss.d.row(o).dot(&u.transpose())))
        .collect();
    let bands: Vec<f64> = stats
        .iter()
        .zip(&steady_states)
        .map(|(s, steady)| steady.map_or(0.0, |steady| SETTLING_BAND * steady.abs().max(s.max.abs()).max(s.min.abs())))
        .collect();
    // The last sample outside each band, from the histories or from a second, identical pass.
    let mut last_out: Vec<Option<usize>> = vec![None; outputs.len()];
    if settled.is_some() {
        let mut mark = |k: usize, i: usize, v: f64| {
            if (v - steady_states[i].expect("settled")).abs() > bands[i] {
                last_out[i] = Some(k);
            }
        };
        if histories {
            for (i, h) in y.iter().enumerate() {
                for (k, &v) in h.iter().enumerate() {
                    mark(k, i, v);
                }
            }
        } else {
            run(&mut |k, w| {
                for (i, r) in rows.iter().enumerate() {
                    mark(k, i, r.dot(w));
                }
            })?;
        }
    }
    // An output inside its band at the end of the run may still leave it: the run goes on with
    // the settled input until every output's deviation bound Σ|cⱼ|·|xⱼ − x∞ⱼ| is well inside
    // its band, and an output that leaves the band meanwhile has not settled within the run.
    let mut stays = vec![settled.is_some(); outputs.len()];
    if let Some((u, x_inf)) = &settled {
        w.rows_mut(n, m).copy_from(u);
        w.rows_mut(n + m, m).fill(0.0);
        let mut next = DVector::<f64>::zeros(n);
        let c_abs: Vec<DVector<f64>> = outputs.iter().map(|&o| ss.c.row(o).transpose().abs()).collect();
        let mut resolved = false;
        for _ in 0..MAX_SETTLING_STEPS {
            let deviation = (w.rows(0, n) - x_inf).abs();
            resolved = true;
            for (i, r) in rows.iter().enumerate() {
                let steady = steady_states[i].expect("settled");
                if (r.dot(&w) - steady).abs() > bands[i] {
                    stays[i] = false;
                }
                resolved &= c_abs[i].dot(&deviation) <= 0.5 * bands[i];
            }
            // Settled, or every output has left its band (nothing more to learn): done.
            if resolved || !stays.contains(&true) {
                break;
            }
            next.gemv(1.0, &step, &w, 0.0);
            w.rows_mut(0, n).copy_from(&next);
        }
        if !resolved {
            stays.fill(false);
        }
    }
    let t = if histories { (0..=steps).map(time).collect() } else { Vec::new() };
    let outputs = (0..outputs.len())
        .zip(y)
        .map(|(i, y)| {
            let settling_time = match (stays[i], last_out[i]) {
                (false, _) => None,
                (true, None) => Some(0.0),
                (true, Some(k)) if k < steps => Some(time(k + 1)),
                (true, Some(_)) => None, // still outside the band at the last sample
            };
            OutputHistory {
                name: ss.outputs[outputs[i]].clone(),
                summary: stats[i].summary(steady_states[i], settling_time),
                y,
            }
        })
        .collect();
    Ok(Simulation { t, outputs })
}

/// An output's statistics, kept sample by sample.
#[derive(Clone, Debug)]
struct Running {
    max: f64,
    max_time: f64,
    min: f64,
    min_time: f64,
    sum_squares: f64,
    count: usize,
    last: f64,
}

impl Default for Running {
    fn default() -> Running {
        Running {
            max: f64::NEG_INFINITY,
            max_time: 0.0,
            min: f64::INFINITY,
            min_time: 0.0,
            sum_squares: 0.0,
            count: 0,
            last: 0.0,
        }
    }
}

impl Running {
    fn add(&mut self, t: f64, v: f64) {
        // The first sample that reaches an extreme keeps it.
        if v > self.max {
            (self.max, self.max_time) = (v, t);
        }
        if v < self.min {
            (self.min, self.min_time) = (v, t);
        }
        self.sum_squares += v * v;
        self.count += 1;
        self.last = v;
    }

    fn summary(&self, steady_state: Option<f64>, settling_time: Option<f64>) -> Summary {
        let (peak, peak_time) = if self.max.abs() >= self.min.abs() {
            (self.max.abs(), self.max_time)
        } else {
            (self.min.abs(), self.min_time)
        };
        Summary {
            max: self.max,
            max_time: self.max_time,
            min: self.min,
            min_time: self.min_time,
            peak,
            peak_time,
            rms: (self.sum_squares / self.count as f64).sqrt(),
            final_value: self.last,
            steady_state,
            settling_time,
            note: match (steady_state, settling_time) {
                (None, _) => Some(
                    "no steady state: the road still changes at the end of the run, or the car is not asymptotically stable",
                ),
                (Some(_), None) => {
                    Some("not settled within the run: still outside the 2 % band at its end, or after it")
                }
                _ => None,
            },
        }
    }
}

/// The settling band: this fraction of max(|steady state|, peak).
pub const SETTLING_BAND: f64 = 0.02;

/// Most steps the run is continued past its horizon to see whether an output stays settled.
const MAX_SETTLING_STEPS: usize = 1_000_000;
