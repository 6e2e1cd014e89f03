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
    for &f in hz {
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let h = ss.dynamics.transfer(s, u).map_or(Complex64::new(f64::INFINITY, 0.0), |all| all[y]);
        let norm = h.norm();
        magnitude.push(norm);
        db.push(20.0 * norm.log10());
        phase_deg.push(h.im.atan2(h.re).to_degrees());
    }
    Response { input: ss.inputs[u].clone(), output: ss.outputs[y].clone(), hz: hz.to_vec(), magnitude, db, phase_deg }
}
