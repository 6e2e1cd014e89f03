//! Why a vehicle model could not be built, and the diagnostic that says so.

/// Why a model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CodegenError {
    /// The strut's admittance grows faster than an inerter's (degree of N > degree of D + 1).
    #[error(
        "the admittance of strut `{0}` grows faster than b·s, so its force would depend on the third derivative of the travel"
    )]
    TooImproper(String),
    /// The mass matrix is singular (possible only with non-passive struts).
    #[error("the mass matrix is singular: strut `{0}` cancels a mass (a negative inertance?)")]
    SingularMass(String),
    /// The mass matrix is regular (decided exactly) but too ill-conditioned to invert in f64.
    #[error(
        "the mass matrix is regular but its condition number ({condition:.1e}) is beyond what f64 inverts faithfully: the masses and inertances differ by too many orders of magnitude"
    )]
    IllConditionedMass {
        /// max|M|·max|M⁻¹| in f64 (infinite when f64 finds M singular).
        condition: f64,
    },
    /// A model's matrices or an output's coefficients do not have the shapes its description
    /// gives: a bug in the model's code, reported rather than computed past.
    #[error("{0} (in the model's assembly: please report it)")]
    Shape(#[from] mechnet_algebra::ShapeError),
}

impl CodegenError {
    /// The diagnostic for a vehicle declared at `at` that got no model: its code, label and
    /// what to do.
    pub fn diagnostic(&self, at: mechnet_syntax::Span) -> mechnet_syntax::Diagnostic {
        use mechnet_syntax::{Code, Diagnostic};
        let (code, label, help) = match self {
            CodegenError::TooImproper(_) | CodegenError::SingularMass(_) => (
                Code::BadValue,
                "no model for this vehicle",
                "a strut must be a passive network or an admittance that grows at most like b·s",
            ),
            CodegenError::IllConditionedMass { .. } => (
                Code::Numeric,
                "no f64 model for this vehicle",
                "check the masses and inertances for a wrong exponent or unit",
            ),
            CodegenError::Shape(_) => (
                Code::Numeric,
                "no model for this vehicle",
                "this is a fault in mechnet, not in the file: please report it with the file",
            ),
        };
        Diagnostic::new(code, self.to_string(), at, label).with_help(help)
    }
}
