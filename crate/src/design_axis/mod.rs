//! Design tunnel axis: a LandXML alignment with its profile, or a `chainage,x,y,z` point table.
//!
//! Pure computation, no I/O: parsers take the file contents and a path used only in messages.
//! Plan coordinates are X = north, Y = east; azimuths are radians from +X towards +Y; curvature
//! is positive to the right; deviations are in metres (hdev positive to the right looking
//! towards increasing chainage, vdev = Z − design elevation).

pub mod alignment;
mod bounds;
pub mod encoding;
pub mod landxml;
mod landxml_checks;
mod landxml_error;
mod landxml_geometry;
pub mod landxml_writer;
pub mod lines;
pub mod point_table;
pub mod profile;
pub mod projection;
pub mod stations;
pub mod units;
mod xml_error;

pub use alignment::{
    Alignment, AlignmentBuilder, AlignmentError, Element, ElementKind, PlanFoot, PlanPoint,
};
pub use encoding::GeometryError;
pub use landxml::{
    alignment_names, parse_landxml, parse_landxml_with, AxisOptions, AxisWarning, LandXmlAxis,
    LandXmlError,
};
pub use landxml_geometry::KINK_DEG;
pub use landxml_writer::{write_landxml, LandXmlMeta};
pub use point_table::{PointTable, PointTableError};
pub use profile::{CurveProblem, Profile, ProfileError, Pvi, VerticalCurve};
pub use projection::{hdev_gradient, project, project_with, vdev_gradient, AxisPoint};
pub use stations::StationEquations;
pub use units::{LinearUnit, Station};
pub use xml_error::{XmlError, XmlProblem};

use serde::Serialize;
use thiserror::Error;

/// What the app shows about an axis file before a run: its unit, the alignment read and the
/// others in the file, the stations it covers, the profile's and the reader's warnings.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisInfo {
    /// `"landxml"` or `"point-table"`.
    pub source: &'static str,
    /// The alignment read (empty for a point table).
    pub name: String,
    /// Every alignment name in the file (LandXML), for picking another.
    pub alignments: Vec<String>,
    /// The unit the file was read in (`"m"`, `"ft"`, `"US ft"`, ...).
    pub unit: &'static str,
    pub start_chainage_m: f64,
    pub end_chainage_m: f64,
    /// The profile's first and last design stations, m (`None`: plan-only).
    pub profile_m: Option<(f64, f64)>,
    /// `PATH:LINE: warning: REASON` lines.
    pub warnings: Vec<String>,
    /// The same warnings typed (`axis.warning-at`: the app shows them in its language).
    pub warning_messages: Vec<crate::messages::Message>,
}

impl AxisInfo {
    /// Reads the file as [`DesignAxis::parse_with`] does and describes it.
    pub fn read(bytes: &[u8], path: &str, opts: &AxisOptions) -> Result<AxisInfo, DesignAxisError> {
        let axis = DesignAxis::parse_with(bytes, path, opts)?;
        Ok(AxisInfo::of(&axis, bytes, opts))
    }

    /// Describes `axis`, read from `bytes` with `opts` (the file's other alignments are
    /// listed from the bytes).
    pub fn of(axis: &DesignAxis, bytes: &[u8], opts: &AxisOptions) -> AxisInfo {
        let (source, name, unit, alignments) = match axis {
            DesignAxis::Elements(a) => {
                let text =
                    std::str::from_utf8(bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes))
                        .unwrap_or("");
                ("landxml", a.name.clone(), a.unit, alignment_names(text))
            }
            DesignAxis::Table(_) => (
                "point-table",
                String::new(),
                opts.linear_unit.unwrap_or(LinearUnit::Meter),
                Vec::new(),
            ),
        };
        AxisInfo {
            source,
            name,
            alignments,
            unit: unit.symbol(),
            start_chainage_m: axis.start_chainage(),
            end_chainage_m: axis.end_chainage(),
            profile_m: axis.profile_range(),
            warnings: axis.warnings().iter().map(|w| w.to_string()).collect(),
            warning_messages: axis
                .warnings()
                .iter()
                .map(|w| w.located_message())
                .collect(),
        }
    }
}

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

/// A design axis from either source (one per run: the size difference does not matter).
#[allow(clippy::large_enum_variant)]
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
        let opts = AxisOptions {
            alignment: alignment.map(str::to_string),
            linear_unit: None,
        };
        Self::parse_with(bytes, path, &opts)
    }

    /// [`DesignAxis::parse`] with the project's options: `linear_unit` overrides a LandXML
    /// file's unit and gives the point table's.
    pub fn parse_with(
        bytes: &[u8],
        path: &str,
        opts: &AxisOptions,
    ) -> Result<Self, DesignAxisError> {
        let body = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
        if body.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'<') {
            let text = std::str::from_utf8(body).map_err(|e| DesignAxisError::LandXml {
                path: path.into(),
                line: lines::LineIndex::new(body).line(e.valid_up_to()),
                reason: LandXmlError::NotUtf8,
            })?;
            parse_landxml_with(text, path, opts).map(DesignAxis::Elements)
        } else {
            let f = opts.linear_unit.map_or(1.0, LinearUnit::metres);
            PointTable::parse_in(bytes, path, f).map(DesignAxis::Table)
        }
    }

    /// What the reader has to say about the file (kinks, a profile without `ProfAlign`).
    pub fn warnings(&self) -> &[AxisWarning] {
        match self {
            DesignAxis::Elements(a) => &a.warnings,
            DesignAxis::Table(_) => &[],
        }
    }

    /// The profile's design stations (first, last), `None` for a plan-only axis. A point table
    /// covers its whole range.
    pub fn profile_range(&self) -> Option<(f64, f64)> {
        match self {
            DesignAxis::Elements(a) => a
                .profile
                .as_ref()
                .map(|p| (p.start_station(), p.end_station())),
            DesignAxis::Table(t) => Some((t.start_chainage(), t.end_chainage())),
        }
    }

    /// First chainage (design station) of the axis, metres.
    pub fn start_chainage(&self) -> f64 {
        match self {
            DesignAxis::Elements(a) => a.stations.design(a.alignment.start_station()),
            DesignAxis::Table(t) => t.start_chainage(),
        }
    }

    /// Last chainage (design station) of the axis, metres.
    pub fn end_chainage(&self) -> f64 {
        match self {
            DesignAxis::Elements(a) => a.stations.design(a.alignment.end_station()),
            DesignAxis::Table(t) => t.end_chainage(),
        }
    }

    /// Projects (x, y, z); `None` when the point is outside the axis (its closest plan point is
    /// an end of the axis).
    pub fn project(&self, p: [f64; 3]) -> Option<AxisPoint> {
        match self {
            DesignAxis::Elements(a) => {
                project_with(&a.alignment, &a.stations, a.profile.as_ref(), p)
            }
            DesignAxis::Table(t) => t.project(p),
        }
    }

    /// (x, y, z, azimuth in [0, 2π) rad, grade dz/dchainage) of the axis at a chainage (design
    /// station). Outside the range the end element (or segment) is continued, and the end
    /// grades of the profile; a plan-only axis has z and grade NaN (no elevation).
    pub fn evaluate(&self, chainage: f64) -> (f64, f64, f64, f64, f64) {
        match self {
            DesignAxis::Elements(a) => {
                let p = a.alignment.point_at(a.stations.internal(chainage));
                let (z, g) = a
                    .profile
                    .as_ref()
                    .map_or((f64::NAN, f64::NAN), |pr| pr.at(chainage));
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
