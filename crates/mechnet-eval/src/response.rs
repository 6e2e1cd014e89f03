//! Frequency responses of a state-space model: H(jω) = C (jωI − A)⁻¹ B + D + jω D₁.

use mechnet_vehicle::StateSpace;
use num_complex::Complex64;
use serde::Serialize;

/// A frequency response from one input to one output.
#[derive(Clone, Debug, Serialize)]
pub struct Response {
    /// The input's name.
    pub input: String,
    /// The output's name.
    pub output: String,
    /// Frequencies, Hz.
    pub hz: Vec<f64>,
    /// |H|.
    pub magnitude: Vec<f64>,
    /// 20·log10 |H|.
    pub db: Vec<f64>,
    /// arg H in degrees, in (−180, 180].
    pub phase_deg: Vec<f64>,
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
    Response { input: ss.inputs[u].clone(), output: ss.outputs[y].clone(), hz: hz.to_vec(), magnitude, db, phase_deg }
}
