//! Evaluation of admittances and vehicle models.
//!
//! Verdicts are exact: positive-realness and stability are decided on integer polynomials by
//! Routh–Hurwitz, Hermite–Biehler, Descartes' rule with bisection and gcds; floating point
//! only locates poles and witnesses for display, and every witness of a negative verdict is
//! checked exactly.

mod certify;
mod indices;
mod lyapunov;
mod numeric;
mod polynomial;
mod positive_real;
mod response;
mod simulate;
mod stability;

pub use certify::{POLE_TOLERANCE, inclusion_radii};
pub use indices::{
    RmsError, Wheel, follows_road_at_rest, static_gain, white_road_rms, white_road_rms_of, white_road_scale,
};
pub use lyapunov::{MAX_EXACT_STATES, exact_white_road_variances, minimal_channel};
pub use numeric::{MAX_LYAPUNOV_CONDITION, MAX_STEP_NORM, MIN_RESOLVED_DAMPING, NumericError};
pub use polynomial::{MAX_COEFFICIENTS, MIN_ROUTH_REMAINDER, candidate_variances, h2_squared};
pub use positive_real::{PositiveReal, Witness, positive_real, real_part_nonnegative, real_part_polynomial};
pub use response::{Peak, Response, frequency_response, peak_gain};
pub use simulate::{InputFn, OutputHistory, Simulation, Summary, simulate};
pub use stability::{
    Pole, Stability, StabilityReport, certified_poles, placed_roots, poles, polynomial_roots, stability,
};
