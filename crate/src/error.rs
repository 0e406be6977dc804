//! Typed errors of the numerical core.

use thiserror::Error;

/// Everything that can make a cycle (or a calibration) unsolvable. Each message names the
/// problem in the surveyor's terms.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// A number in the input is NaN or infinite.
    #[error("non-finite value in {0}")]
    NonFinite(String),
    /// Tail and head of the calibration survey coincide.
    #[error("zero-length shield: tail and head of the calibration survey coincide")]
    ZeroLengthShield,
    /// The shield axis is vertical, so no heading can be defined.
    #[error("the shield axis is vertical: no heading can be defined")]
    VerticalShield,
    /// Fewer prisms than the solution needs.
    #[error("{found} prism(s) observed, {needed} needed")]
    TooFewPrisms { found: usize, needed: usize },
    /// Two prisms (calibration or observed) at the same place.
    #[error("prisms {0} and {1} coincide")]
    CoincidentPrisms(String, String),
    /// All prisms lie on one line through the shield (no roll can be found without the
    /// inclinometer).
    #[error("prisms are collinear: {0}")]
    CollinearPrisms(String),
    /// A prism name that the calibration does not know.
    #[error("unknown prism '{0}'")]
    UnknownPrism(String),
    /// The same prism twice in one cycle.
    #[error("prism '{0}' observed twice in one cycle")]
    DuplicatePrism(String),
    /// Robust estimate of the inclinometer samples is impossible.
    #[error("degenerate inclinometer samples: {0}")]
    DegenerateSamples(String),
    /// Too few prisms for a solve from prisms alone, and the inclinometer is not usable
    /// (`why` says why; the message keeps the wording of the shared expected files).
    #[error("{prisms} prism(s) and no usable inclinometer samples")]
    NoUsableInclinometer { prisms: usize, why: String },
    /// A covariance matrix is not symmetric positive definite.
    #[error("covariance matrix {0} is not positive definite")]
    NotPositiveDefinite(String),
    /// The normal equations are singular.
    #[error("singular normal equations: the geometry does not determine the attitude")]
    Singular,
    /// Gauss–Newton did not converge.
    #[error("Gauss-Newton did not converge in {0} iterations")]
    NotConverged(usize),
    /// A malformed single-cycle input.
    #[error("invalid input: {0}")]
    InvalidInput(String),
}
