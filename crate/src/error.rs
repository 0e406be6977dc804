//! Typed errors of the numerical core.

use crate::messages::Message;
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

impl CoreError {
    /// The typed message (`cycle.*` codes of the catalogue, `crate::messages`); its English is
    /// the `Display` text.
    pub fn message(&self) -> Message {
        let m = |code: &str| Message::new(code);
        match self {
            CoreError::NonFinite(w) => m("cycle.non-finite").with("what", w.as_str()),
            CoreError::ZeroLengthShield => m("cycle.zero-length-shield"),
            CoreError::VerticalShield => m("cycle.vertical-shield"),
            CoreError::TooFewPrisms { found, needed } => m("cycle.too-few-prisms")
                .with("found", *found)
                .with("needed", *needed),
            CoreError::CoincidentPrisms(a, b) => m("cycle.coincident-prisms")
                .with("a", a.as_str())
                .with("b", b.as_str()),
            CoreError::CollinearPrisms(d) => m("cycle.collinear-prisms").with("detail", d.as_str()),
            CoreError::UnknownPrism(n) => m("cycle.unknown-prism").with("name", n.as_str()),
            CoreError::DuplicatePrism(n) => m("cycle.duplicate-prism").with("name", n.as_str()),
            CoreError::DegenerateSamples(d) => {
                m("cycle.degenerate-samples").with("detail", d.as_str())
            }
            CoreError::NoUsableInclinometer { prisms, .. } => {
                m("cycle.no-usable-inclinometer").with("prisms", *prisms)
            }
            CoreError::NotPositiveDefinite(w) => {
                m("cycle.not-positive-definite").with("what", w.as_str())
            }
            CoreError::Singular => m("cycle.singular"),
            CoreError::NotConverged(n) => m("cycle.not-converged").with("iterations", *n),
            CoreError::InvalidInput(d) => m("cycle.invalid-input").with("detail", d.as_str()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::Lang;

    #[test]
    fn catalogue_english_is_the_display_text() {
        let all = [
            CoreError::NonFinite("prism P1".into()),
            CoreError::ZeroLengthShield,
            CoreError::VerticalShield,
            CoreError::TooFewPrisms {
                found: 1,
                needed: 2,
            },
            CoreError::CoincidentPrisms("P1".into(), "P2".into()),
            CoreError::CollinearPrisms("P1, P2, P3".into()),
            CoreError::UnknownPrism("P9".into()),
            CoreError::DuplicatePrism("P1".into()),
            CoreError::DegenerateSamples("all samples are equal".into()),
            CoreError::NoUsableInclinometer {
                prisms: 2,
                why: "none".into(),
            },
            CoreError::NotPositiveDefinite("D2".into()),
            CoreError::Singular,
            CoreError::NotConverged(50),
            CoreError::InvalidInput("x".into()),
        ];
        for e in &all {
            assert_eq!(e.message().render(Lang::En), e.to_string());
            assert_ne!(e.message().render(Lang::Zh), e.to_string());
        }
    }
}
