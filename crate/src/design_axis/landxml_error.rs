//! What is wrong with a LandXML axis, and the warnings about one that is used
//! (formats.md 1.1 "Design axis", "What the CLI prints on stderr").

use super::alignment::AlignmentError;
use super::profile::ProfileError;
use super::units::Station;
use std::fmt;
use thiserror::Error;

/// What is wrong with a LandXML axis (the location is added by [`DesignAxisError`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LandXmlError {
    /// The XML is not well formed.
    #[error("invalid XML: {0}")]
    Xml(super::xml_error::XmlError),
    /// The file's bytes are not UTF-8 (formats.md 1.1 "Design axis": LandXML is read as UTF-8).
    #[error("invalid XML: the file is not valid UTF-8")]
    NotUtf8,
    /// Elements nested deeper than the limit (`MAX_DEPTH`, 256) (LandXML needs about ten levels; the XML
    /// parser's recursion must stay bounded).
    #[error("elements nested deeper than {0} levels")]
    TooDeep(usize),
    /// No `Alignments/Alignment`.
    #[error("no <Alignment> in <Alignments>")]
    NoAlignment,
    /// The requested alignment name is absent.
    #[error("no alignment named '{name}' (the file has {})", quoted_list(.names))]
    AlignmentNotFound { name: String, names: Vec<String> },
    /// A `linearUnit` that formats.md does not list.
    #[error("unknown linear unit '{0}' (expected meter, millimeter, centimeter, kilometer, foot or USSurveyFoot)")]
    UnknownUnit(String),
    /// A required child element is absent.
    #[error("<{parent}> has no <{child}>")]
    MissingElement { parent: String, child: String },
    /// A required attribute is absent.
    #[error("<{element}> has no attribute '{attribute}'")]
    MissingAttribute { element: String, attribute: String },
    /// A number could not be read.
    #[error("<{element}>: bad number '{text}' for {what}")]
    BadNumber {
        element: String,
        what: String,
        text: String,
    },
    /// A value is out of its range.
    #[error("<{element}> at station {station}: {what} must be positive, found {value}")]
    NotPositive {
        element: String,
        station: Station,
        what: String,
        value: Station,
    },
    /// A radius below 1 m.
    #[error("<{element}> at station {station}: {what} {value} is below 1 m")]
    RadiusTooSmall {
        element: String,
        station: Station,
        what: String,
        value: Station,
    },
    /// An element turning by more than a full circle.
    #[error("<{element}> at station {station}: turns by {turn_deg:.1}°, more than a full circle")]
    TooMuchTurning {
        element: String,
        station: Station,
        turn_deg: f64,
    },
    /// `rot` is neither `cw` nor `ccw`.
    #[error("<{element}>: rot '{value}' is neither 'cw' nor 'ccw'")]
    BadRot { element: String, value: String },
    /// A spiral type other than clothoid.
    #[error("spiral type '{0}' is not supported (only clothoid)")]
    UnsupportedSpiral(String),
    /// An element this reader does not handle.
    #[error("<{0}> is not supported")]
    UnsupportedElement(String),
    /// An element's point disagrees with the element's own shape.
    #[error("<{element}> at station {station}: its {which} point is {gap_mm:.3} mm from where {basis} put it")]
    Shape {
        element: String,
        station: Station,
        which: &'static str,
        basis: &'static str,
        gap_mm: f64,
    },
    /// An element does not start where the one before it ends.
    #[error("<{element}> at station {station}: starts {gap_mm:.3} mm from the end of the <{previous}> before it")]
    Gap {
        element: String,
        station: Station,
        previous: String,
        gap_mm: f64,
    },
    /// The element's staStart differs from the chained stations.
    #[error("<{element}>: staStart {given} differs from {computed} (the alignment's staStart plus the lengths before it)")]
    StationMismatch {
        element: String,
        given: Station,
        computed: Station,
    },
    /// Station equations out of order.
    #[error("<StaEquation>: staInternal {0} is not after the previous equation's")]
    StaEquationOrder(Station),
    /// A CircCurve length that is neither its arc length nor its tangent-point distance.
    #[error("<CircCurve> at station {station}: length {given} is neither its arc length {arc} nor the station difference of its tangent points {tangent} (within 10 mm)")]
    CircLength {
        station: Station,
        given: Station,
        arc: Station,
        tangent: Station,
    },
    /// Invalid profile.
    #[error("<{element}> at station {station}: {reason}")]
    Profile {
        element: String,
        station: Station,
        reason: ProfileError,
    },
    /// Invalid profile as a whole.
    #[error("<ProfAlign>: {0}")]
    ProfileWhole(ProfileError),
    /// Invalid alignment.
    #[error("{0}")]
    Alignment(AlignmentError),
}

fn quoted_list(names: &[String]) -> String {
    if names.is_empty() {
        return "no named alignment".into();
    }
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A warning about an axis file that is nevertheless used (formats.md "What the CLI prints on
/// stderr"): `PATH:LINE: warning: REASON`.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisWarning {
    pub path: String,
    pub line: usize,
    /// The English text (`message` rendered in English).
    pub reason: String,
    /// The typed message (`axis.*` codes of `crate::messages`).
    pub message: crate::messages::Message,
}

impl AxisWarning {
    pub fn new(path: &str, line: usize, message: crate::messages::Message) -> AxisWarning {
        AxisWarning {
            path: path.to_string(),
            line,
            reason: message.to_string(),
            message,
        }
    }
}

impl fmt::Display for AxisWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: warning: {}", self.path, self.line, self.reason)
    }
}
