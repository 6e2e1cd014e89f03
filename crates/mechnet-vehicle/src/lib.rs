//! Vehicle models as state space, generated for any strut admittance Q(s).
//!
//! Each strut's dynamic stiffness Z(s) = MR²·s·Q(s) (force per relative displacement) is
//! split into a polynomial part b∞s² + c∞s + k∞, which enters the mass, damping and stiffness
//! matrices, and a strictly proper rest R(s)/Dz(s) in lowest terms, realised minimally in
//! controllable canonical form with deg Dz internal strut states. The vehicle is then
//! M ẍ + C ẋ + K x = G ξ + E₀ u + E₁ u̇ (u̇ from tyre damping on the road input), made first
//! order with the state (x, ẋ − M⁻¹E₁u, ξ), so no input derivative enters the state equation.
//! The assembly is written once, generic over the field: [`build`] runs it in f64 for
//! numerics, [`exact_state_matrix`] in exact rationals for exact verdicts. The equations and sign
//! conventions are in `docs/models.md`.

mod assemble;
mod build;
mod dynamics;
mod error;
mod matrix;
mod mechanics;
mod state_space;
mod strut;
mod transfer;
mod units;

pub use build::{
    Admittances, MAX_MASS_CONDITION, Strut, Struts, build, exact_state_matrix, exact_state_space, matrices_in,
};
pub use dynamics::Dynamics;
pub use error::CodegenError;
pub use state_space::{ExactStateSpace, Matrices, Matrix, StateSpace};
pub use transfer::{Bivariate, CandidateTransfer, Channel, candidate_transfer, channel_transfer};
pub use units::{input_unit, output_dimension, output_unit, response_unit};
