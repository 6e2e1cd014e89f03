//! Frequency responses of a state-space model: H(jω) = C (jωI − A)⁻¹ B + D + jω D₁.

use mechnet_vehicle::StateSpace;
use nalgebra::{DMatrix, DVector};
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
pub fn frequency_response(ss: &StateSpace, u: usize, y: usize, hz: &[f64]) -> Response {
    let n = ss.a.nrows();
    let a = ss.a.map(|x| Complex64::new(x, 0.0));
    let b = DVector::from_iterator(n, ss.b.column(u).iter().map(|&x| Complex64::new(x, 0.0)));
    let c: Vec<Complex64> = ss.c.row(y).iter().map(|&x| Complex64::new(x, 0.0)).collect();
    let (d, d1) = (ss.d[(y, u)], ss.d_dot[(y, u)]);
    let mut values = Vec::with_capacity(hz.len());
    for &f in hz {
        let s = Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let mut m: DMatrix<Complex64> = -a.clone();
        for i in 0..n {
            m[(i, i)] += s;
        }
        let x = if n == 0 { Some(DVector::zeros(0)) } else { m.lu().solve(&b) };
        let h = match x {
            Some(x) => c.iter().zip(x.iter()).map(|(ci, xi)| ci * xi).sum::<Complex64>() + d + s * d1,
            None => Complex64::new(f64::INFINITY, 0.0), // exactly at a pole on the axis
        };
        values.push(h);
    }
    Response {
        input: ss.inputs[u].clone(),
        output: ss.outputs[y].clone(),
        hz: hz.to_vec(),
        magnitude: values.iter().map(|h| h.norm()).collect(),
        db: values.iter().map(|h| 20.0 * h.norm().log10()).collect(),
        phase_deg: values.iter().map(|h| h.arg().to_degrees()).collect(),
    }
}
