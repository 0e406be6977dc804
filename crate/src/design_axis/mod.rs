//! Design tunnel axis: a LandXML alignment with its profile, or a `chainage,x,y,z` point table.
//!
//! Pure computation, no I/O: parsers take the file contents and a path used only in messages.
//! Plan coordinates are X = north, Y = east; azimuths are radians from +X towards +Y; curvature
//! is positive to the right; deviations are in metres (hdev positive to the right looking
//! towards increasing chainage, vdev = Z − design elevation).

pub mod alignment;
pub mod landxml;
pub mod landxml_writer;
pub mod point_table;
pub mod profile;
pub mod projection;

pub use alignment::{
    Alignment, AlignmentBuilder, AlignmentError, Element, ElementKind, PlanFoot, PlanPoint,
};
pub use landxml::{parse_landxml, LandXmlAxis, LandXmlError};
pub use landxml_writer::{write_landxml, LandXmlMeta};
pub use point_table::{PointTable, PointTableError};
pub use profile::{Profile, ProfileError, Pvi, VerticalCurve};
pub use projection::{hdev_gradient, project, vdev_gradient, AxisPoint};

use thiserror::Error;

/// An unreadable or invalid axis file, displayed `PATH:LINE: REASON`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DesignAxisError {
    /// A LandXML file.
    #[error("{path}:{line}: {reason}")]
    LandXml {
        path: String,
        line: usize,
        reason: LandXmlError,
    },
    /// A point-table CSV file.
    #[error("{path}:{line}: {reason}")]
    PointTable {
        path: String,
        line: usize,
        reason: PointTableError,
    },
}

impl DesignAxisError {
    /// The file path given to the parser.
    pub fn path(&self) -> &str {
        match self {
            DesignAxisError::LandXml { path, .. } | DesignAxisError::PointTable { path, .. } => {
                path
            }
        }
    }

    /// The 1-based line number.
    pub fn line(&self) -> usize {
        match self {
            DesignAxisError::LandXml { line, .. } | DesignAxisError::PointTable { line, .. } => {
                *line
            }
        }
    }
}

/// A design axis from either source.
#[derive(Debug, Clone, PartialEq)]
pub enum DesignAxis {
    /// Alignment elements and a profile (LandXML).
    Elements(LandXmlAxis),
    /// A densified point table.
    Table(PointTable),
}

impl DesignAxis {
    /// Reads a LandXML 1.2 axis (`alignment`: the name to pick, else the first).
    pub fn from_landxml(
        text: &str,
        path: &str,
        alignment: Option<&str>,
    ) -> Result<Self, DesignAxisError> {
        parse_landxml(text, path, alignment).map(DesignAxis::Elements)
    }

    /// Reads a `chainage,x,y,z` point table.
    pub fn from_point_table(bytes: &[u8], path: &str) -> Result<Self, DesignAxisError> {
        PointTable::parse(bytes, path).map(DesignAxis::Table)
    }

    /// Reads either kind: LandXML when the first non-blank character (after a BOM) is `<`,
    /// otherwise a point table.
    pub fn parse(
        bytes: &[u8],
        path: &str,
        alignment: Option<&str>,
    ) -> Result<Self, DesignAxisError> {
        let body = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
        if body.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'<') {
            let text = std::str::from_utf8(body).map_err(|e| DesignAxisError::LandXml {
                path: path.into(),
                line: 1 + body[..e.valid_up_to()]
                    .iter()
                    .filter(|&&b| b == b'\n')
                    .count(),
                reason: LandXmlError::Xml("the file is not valid UTF-8".into()),
            })?;
            Self::from_landxml(text, path, alignment)
        } else {
            Self::from_point_table(bytes, path)
        }
    }

    /// First chainage of the axis, metres.
    pub fn start_chainage(&self) -> f64 {
        match self {
            DesignAxis::Elements(a) => a.alignment.start_station(),
            DesignAxis::Table(t) => t.start_chainage(),
        }
    }

    /// Last chainage of the axis, metres.
    pub fn end_chainage(&self) -> f64 {
        match self {
            DesignAxis::Elements(a) => a.alignment.end_station(),
            DesignAxis::Table(t) => t.end_chainage(),
        }
    }

    /// Projects (x, y, z); `None` when the point is outside the axis (its closest plan point is
    /// an end of the axis).
    pub fn project(&self, p: [f64; 3]) -> Option<AxisPoint> {
        match self {
            DesignAxis::Elements(a) => project(&a.alignment, &a.profile, p),
            DesignAxis::Table(t) => t.project(p),
        }
    }

    /// (x, y, z, azimuth in [0, 2π) rad, grade dz/dchainage) of the axis at a chainage. Outside
    /// the range the end element (or segment) is continued.
    pub fn evaluate(&self, chainage: f64) -> (f64, f64, f64, f64, f64) {
        match self {
            DesignAxis::Elements(a) => {
                let p = a.alignment.point_at(chainage);
                let (z, g) = a.profile.at(chainage);
                (p.x, p.y, z, p.azimuth, g)
            }
            DesignAxis::Table(t) => t.evaluate(chainage),
        }
    }
}

/// Standard deviation of a deviation with gradient `grad` for a point covariance `cov` (m²):
/// sqrt(gᵀ C g), in metres.
pub fn deviation_sigma(grad: &[f64; 3], cov: &[[f64; 3]; 3]) -> f64 {
    let mut v = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            v += grad[i] * cov[i][j] * grad[j];
        }
    }
    v.max(0.0).sqrt()
}
