//! What only building the run's project finds (`Project::from_json`, formats.md "Project
//! file"): typed reasons with their parameters, so that the app words them in its language
//! (`project.invalid.*` codes of `crate::messages`). `Display` is the CLI's text.

use crate::error::CoreError;
use crate::messages::Message;
use thiserror::Error;

/// Why a checked project still cannot be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProjectInvalid {
    /// A `steering` value out of its range (`expected` says the range).
    #[error("{key}: must be {expected} (got {value})")]
    Steering {
        key: String,
        value: f64,
        expected: &'static str,
    },
    /// A number out of its range, the key path in front (`total_station.sigma_mm`,
    /// `cycles.max_gap_s`).
    #[error("{key} must be {expected} (got {value})")]
    MustBe {
        key: String,
        value: f64,
        expected: &'static str,
    },
    /// `sigma_mm` together with the polar sigmas.
    #[error("total_station: give either sigma_mm (isotropic) or the polar sigmas, not both")]
    BothPrecisions,
    /// A polar sigma missing (`key` names it).
    #[error("total_station: polar precision needs {key}")]
    PolarNeeds { key: &'static str },
    /// `cycles.order[index]` names no prism of the calibration.
    #[error("cycles.order[{index}]: \"{name}\" is not a prism of the calibration (prisms: {})", prisms.join(", "))]
    NotAPrism {
        index: usize,
        name: String,
        prisms: Vec<String>,
    },
    /// `cycles.order[index]` names a prism a second time.
    #[error("cycles.order[{index}]: \"{name}\" is listed twice")]
    ListedTwice { index: usize, name: String },
    /// `model` is neither 1 nor 2.
    #[error("model must be 1 or 2 (got {0})")]
    Model(u8),
    /// The calibration cannot set up the solution.
    #[error("calibration: {0}")]
    Calibration(CoreError),
    /// The inclinometer or outlier settings are refused.
    #[error("{0}")]
    Options(CoreError),
    /// Any other run-stopping error (not given by `Project::from_json` today).
    #[error("{0}")]
    Pipeline(Box<super::PipelineError>),
}

impl ProjectInvalid {
    /// The typed message (`project.invalid.*`); its English is the `Display` text.
    pub fn message(&self) -> Message {
        let m = Message::new;
        match self {
            ProjectInvalid::Steering {
                key,
                value,
                expected,
            } => m("project.invalid.steering")
                .with("key", key.as_str())
                .with("value", *value)
                .with("expected", *expected),
            ProjectInvalid::MustBe {
                key,
                value,
                expected,
            } => m("project.invalid.must-be")
                .with("key", key.as_str())
                .with("value", *value)
                .with("expected", *expected),
            ProjectInvalid::BothPrecisions => m("project.invalid.both-precisions"),
            ProjectInvalid::PolarNeeds { key } => {
                m("project.invalid.polar-needs").with("key", *key)
            }
            ProjectInvalid::NotAPrism {
                index,
                name,
                prisms,
            } => m("project.invalid.not-a-prism")
                .with("index", *index)
                .with("name", name.as_str())
                .with("prisms", prisms.join(", ")),
            ProjectInvalid::ListedTwice { index, name } => m("project.invalid.listed-twice")
                .with("index", *index)
                .with("name", name.as_str()),
            ProjectInvalid::Model(v) => m("project.invalid.model").with("value", *v as usize),
            ProjectInvalid::Calibration(e) => {
                m("project.invalid.calibration").with("reason", e.message())
            }
            ProjectInvalid::Options(e) => e.message(),
            ProjectInvalid::Pipeline(e) => e.message(),
        }
    }
}
