//! Linear units of a design-axis file (formats.md 1.1 "Design axis", Units): LandXML
//! `Units/Metric` or `Units/Imperial` `linearUnit`, or the project's `design_axis.linear_unit`.
//! Every coordinate, station, length, radius and elevation is converted to metres on reading.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A linear unit and its length in metres.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LinearUnit {
    /// `meter` (project `"m"`).
    #[serde(rename = "m")]
    Meter,
    /// `millimeter`.
    #[serde(skip)]
    Millimeter,
    /// `centimeter`.
    #[serde(skip)]
    Centimeter,
    /// `kilometer`.
    #[serde(skip)]
    Kilometer,
    /// International foot, 0.3048 m (`foot`; project `"ft"`).
    #[serde(rename = "ft")]
    Foot,
    /// US survey foot, 1200/3937 m (`USSurveyFoot`, `usSurveyFoot`; project `"usft"`).
    #[serde(rename = "usft")]
    UsSurveyFoot,
}

impl LinearUnit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LinearUnit::Meter => 1.0,
            LinearUnit::Millimeter => 1e-3,
            LinearUnit::Centimeter => 1e-2,
            LinearUnit::Kilometer => 1e3,
            LinearUnit::Foot => 0.3048,
            LinearUnit::UsSurveyFoot => 1200.0 / 3937.0,
        }
    }

    /// The LandXML `linearUnit` value (`None`: not one of formats.md's units).
    pub fn from_landxml(name: &str) -> Option<LinearUnit> {
        Some(match name.trim() {
            "meter" => LinearUnit::Meter,
            "millimeter" => LinearUnit::Millimeter,
            "centimeter" => LinearUnit::Centimeter,
            "kilometer" => LinearUnit::Kilometer,
            "foot" => LinearUnit::Foot,
            "USSurveyFoot" | "usSurveyFoot" => LinearUnit::UsSurveyFoot,
            _ => return None,
        })
    }

    /// The project's `design_axis.linear_unit` value (`"m"`, `"ft"`, `"usft"`).
    pub fn from_project(name: &str) -> Option<LinearUnit> {
        Some(match name {
            "m" => LinearUnit::Meter,
            "ft" => LinearUnit::Foot,
            "usft" => LinearUnit::UsSurveyFoot,
            _ => return None,
        })
    }

    /// Short symbol used in messages.
    pub fn symbol(self) -> &'static str {
        match self {
            LinearUnit::Meter => "m",
            LinearUnit::Millimeter => "mm",
            LinearUnit::Centimeter => "cm",
            LinearUnit::Kilometer => "km",
            LinearUnit::Foot => "ft",
            LinearUnit::UsSurveyFoot => "US ft",
        }
    }
}

impl fmt::Display for LinearUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// A station (or length) for messages: in the file's unit, and in metres when that differs,
/// e.g. `1820.555 ft (554.905 m)` or `554.895 m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Metres.
    pub m: f64,
    /// The file's unit.
    pub unit: LinearUnit,
}

impl fmt::Display for Station {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `+ 0.0` turns -0 into 0.
        if self.unit == LinearUnit::Meter {
            write!(f, "{:.3} m", self.m + 0.0)
        } else {
            let v = self.m / self.unit.metres() + 0.0;
            write!(f, "{v:.3} {} ({:.3} m)", self.unit, self.m + 0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_and_names() {
        assert_eq!(
            LinearUnit::from_landxml("USSurveyFoot"),
            Some(LinearUnit::UsSurveyFoot)
        );
        assert_eq!(
            LinearUnit::from_landxml("usSurveyFoot"),
            Some(LinearUnit::UsSurveyFoot)
        );
        assert_eq!(LinearUnit::from_landxml("furlong"), None);
        assert_eq!(LinearUnit::Foot.metres(), 0.3048);
        assert!((LinearUnit::UsSurveyFoot.metres() - 0.304_800_609_601_219_2).abs() < 1e-16);
        let s = Station {
            m: 0.3048 * 100.0,
            unit: LinearUnit::Foot,
        };
        assert_eq!(s.to_string(), "100.000 ft (30.480 m)");
        let s = Station {
            m: -0.0,
            unit: LinearUnit::Meter,
        };
        assert_eq!(s.to_string(), "0.000 m");
    }
}
