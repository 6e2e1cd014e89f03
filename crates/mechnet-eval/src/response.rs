//! Frequency responses of a state-space model: H(jω) = C (jωI − A)⁻¹ B + D + jω D₁.

use mechnet_vehicle::StateSpace;
use num_complex::Complex64;
use serde::Serialize;

/// A frequency response from one input to one output.
#[derive(Clone, Debug, Serialize, schemars::JsonSchema)]
pub struct Response {
    /// The input's name.
    pub input: String,
    /// The output's name.
    pub output: String,
    /// Frequencies, Hz.
    pub hz: Vec<f64>,
    /// |H|.
    pub magnitude: Vec<f64>,
    /// 20·log10 |H|: −∞ (null in JSON) where |H| is exactly 0, as at 0 Hz for an
    /// acceleration; `notes` says so when it happens.
    pub db: Vec<f64>,
    /// arg H in degrees, in (−180, 180].
    pub phase_deg: Vec<f64>,
    /// The largest gain between the grid's lowest and highest frequency above 0 Hz, located
    /// between the grid points ([`Response::with_peak`]); `None` until asked for, or for a
    /// grid without such a range.
    pub peak: Option<Peak>,
    /// What the JSON's nulls mean, when there are any: a gain of exactly 0 (−∞ dB) or a
    /// frequency that is a pole on the imaginary axis (unbounded gain).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl Response {
    /// The response with its peak found ([`peak_gain`] over the grid's range above 0 Hz).
    pub fn with_peak(mut self, ss: &StateSpace, u: usize, y: usize) -> Response {
        let positive = self.hz.iter().copied().filter(|f| *f > 0.0 && f.is_finite());
        let (from, to) = positive.fold((f64::INFINITY, 0.0f64), |(lo, hi), f| (lo.min(f), hi.max(f)));
        self.peak = (from < to).then(|| peak_gain(ss, u, y, from, to));
        self
    }
}

/// Where a response's gain is largest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Peak {
    /// Frequency, Hz.
    pub hz: f64,
    /// |H| there.
    pub magnitude: f64,
    /// 20·log10 |H| there.
    pub db: f64,
}

/// max |H(j2πf)| over f in [from, to] Hz: 256 log-spaced points, then a golden-section search
/// between the neighbours of the largest, so a resonance narrower than the grid is found.
pub fn peak_gain(ss: &StateSpace, u: usize, y: usize, from: f64, to: f64) -> Peak {
    let gain = |log_f: &[f64]| -> Vec<f64> {
        let points: Vec<Complex64> =
            log_f.iter().map(|lf| Complex64::new(0.0, 2.0 * std::f64::consts::PI * lf.exp())).collect();
        ss.dynamics.response(u, y, &points).into_iter().map(|h| h.map_or(f64::INFINITY, |h| h.norm())).collect()
    };
    let (a, b) = (from.ln(), to.ln());
    let count = 256;
    let grid: Vec<f64> = (0..count).map(|i| a + (b - a) * i as f64 / (count - 1) as f64).collect();
    let values = gain(&grid);
    let best = (0..count).max_by(|&i, &j| values[i].total_cmp(&values[j])).expect("points");
    let (mut lo, mut hi) = (grid[best.saturating_sub(1)], grid[(best + 1).min(count - 1)]);
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut at, mut peak) = (grid[best], values[best]);
    for _ in 0..40 {
        let (p, q) = (hi - ratio * (hi - lo), lo + ratio * (hi - lo));
        let g = gain(&[p, q]);
        for (x, v) in [(p, g[0]), (q, g[1])] {
            if v > peak {
                (at, peak) = (x, v);
            }
        }
        if g[0] >= g[1] {
            hi = q;
        } else {
            lo = p;
        }
    }
    Peak { hz: at.exp(), magnitude: peak, db: 20.0 * peak.log10() }
}

/// H(j·2πf) for each f in `hz`, for input `u` and output `y` (indices).
///
/// Evaluated from the model's second-order form ([`mechnet_vehicle::Dynamics`]): one small
/// dense solve per frequency with the struts' dynamic stiffness evaluated directly. It equals
/// C (sI − A)⁻¹ B + D + s·D₁ (a test checks this) but stays accurate where that resolvent is
/// ill-conditioned, near a pole at 0 that cancels or with stiff strut modes.
pub fn frequency_response(ss: &StateSpace, u: usize, y: usize, hz: &[f64]) -> Response {
    let (mut magnitude, mut db, mut phase_deg) =
        (Vec::with_capacity(hz.len()), Vec::with_capacity(hz.len()), Vec::with_capacity(hz.len()));
    let points: Vec<Complex64> = hz.iter().map(|f| Complex64::new(0.0, 2.0 * std::f64::consts::PI * f)).collect();
    for h in ss.dynamics.response(u, y, &points) {
        let h = h.unwrap_or(Complex64::new(f64::INFINITY, 0.0)); // exactly at a pole on the axis
        // |h|² directly: hypot's overflow guard is not needed at these magnitudes, and one
        // logarithm of |h|² gives the decibels.
        let norm_sqr = h.re * h.re + h.im * h.im;
        magnitude.push(if h.re.is_finite() { norm_sqr.sqrt() } else { f64::INFINITY });
        db.push(if h.re.is_finite() { 10.0 * norm_sqr.log10() } else { f64::INFINITY });
        phase_deg.push(h.im.atan2(h.re).to_degrees());
    }
    let mut notes = Vec::new();
    if magnitude.contains(&0.0) {
        notes.push("db is null where the gain is exactly 0 (−∞ dB)".to_owned());
    }
    if magnitude.contains(&f64::INFINITY) {
        notes.push(
            "magnitude and db are null where the frequency is a pole on the imaginary axis (unbounded gain)".to_owned(),
        );
    }
    Response {
        input: ss.inputs[u].clone(),
        output: ss.outputs[y].clone(),
        hz: hz.to_vec(),
        magnitude,
        db,
        phase_deg,
        peak: None,
        notes,
    }
}
