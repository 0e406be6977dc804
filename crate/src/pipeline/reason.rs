//! Why a row is rejected (formats.md "Reading rules", "Inclinometer log", "Import mapping"): a
//! typed reason, so that the app can translate it; its `Display` is the English REASON of the
//! `PATH:LINE:COLUMN: REASON` line. Quoted field text is cut to 60 characters
//! ([`quote_field`]) when the reason is made.

use super::reader::{quote_field, LineError};
use crate::messages::Message;
use thiserror::Error;

/// A rejected row's reason.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Reason {
    /// The physical line cannot be split into fields.
    #[error("{0}")]
    Line(LineError),
    /// A required field is beyond the row's end.
    #[error("missing field {0}")]
    Missing(&'static str),
    /// A required field is empty.
    #[error("missing field {0} (empty)")]
    Empty(&'static str),
    /// More fields than the header has.
    #[error("row has {got} fields, the header {header}")]
    TooManyFields { got: usize, header: usize },
    #[error("unparsable number '{0}'")]
    Number(String),
    #[error("non-finite value '{0}'")]
    NonFinite(String),
    #[error("unparsable time '{0}'")]
    Time(String),
    /// An ISO time in a log of numeric times, or the reverse.
    #[error("{kind} time {raw} in a log of {log} times")]
    TimeKind {
        kind: &'static str,
        log: &'static str,
        raw: String,
    },
    #[error("time {0} is earlier than the previous accepted row")]
    Earlier(String),
    #[error("unknown prism '{0}'")]
    UnknownPrism(String),
    /// An inclinometer reading beyond `inclinometer.range_deg`.
    #[error("outside ±{0}°")]
    OutsideRange(f64),
    /// A packed `ddd.mmss` angle with minutes or seconds of 60 or more.
    #[error("invalid dms angle '{0}' (minutes and seconds must be below 60)")]
    Dms(String),
    /// A Nivel response that the sensor flags as out of its range.
    #[error("the sensor flags the reading '{0}' out of range")]
    SensorRange(String),
    /// A Nivel line whose response cannot be read.
    #[error("unreadable Nivel response '{0}'")]
    Nivel(String),
    /// A polar row without a station (no `station_m`, no `station_x/y/z`).
    #[error(
        "no station: polar observations need total_station.station_m or the row's station_x/y/z"
    )]
    NoStation,
    /// Accelerations of zero length.
    #[error("zero acceleration vector")]
    ZeroAcceleration,
}

impl Reason {
    /// A field's text, cut for the message.
    pub fn number(s: &str) -> Reason {
        Reason::Number(quote_field(s))
    }
    pub fn non_finite(s: &str) -> Reason {
        Reason::NonFinite(quote_field(s))
    }
    pub fn time(s: &str) -> Reason {
        Reason::Time(quote_field(s))
    }

    /// A stable identifier of the kind of reason (for translations).
    pub fn code(&self) -> &'static str {
        match self {
            Reason::Line(LineError::TooLong) => "line-too-long",
            Reason::Line(LineError::InvalidUtf8) => "invalid-utf8",
            Reason::Line(LineError::OpenQuote) => "open-quote",
            Reason::Missing(_) => "missing-field",
            Reason::Empty(_) => "empty-field",
            Reason::TooManyFields { .. } => "too-many-fields",
            Reason::Number(_) => "unparsable-number",
            Reason::NonFinite(_) => "non-finite",
            Reason::Time(_) => "unparsable-time",
            Reason::TimeKind { .. } => "time-kind",
            Reason::Earlier(_) => "time-earlier",
            Reason::UnknownPrism(_) => "unknown-prism",
            Reason::OutsideRange(_) => "outside-range",
            Reason::Dms(_) => "invalid-dms",
            Reason::SensorRange(_) => "sensor-range",
            Reason::Nivel(_) => "unreadable-nivel",
            Reason::NoStation => "no-station",
            Reason::ZeroAcceleration => "zero-acceleration",
        }
    }

    /// The data in the text, by name, as strings (the wasm results table's rejected rows blank
    /// these out to group rows by reason); the catalogue's parameters are [`Reason::message`].
    pub fn params(&self) -> Vec<(&'static str, String)> {
        match self {
            Reason::Missing(r) | Reason::Empty(r) => vec![("field", r.to_string())],
            Reason::TooManyFields { got, header } => {
                vec![("got", got.to_string()), ("header", header.to_string())]
            }
            Reason::Number(t)
            | Reason::NonFinite(t)
            | Reason::Time(t)
            | Reason::Earlier(t)
            | Reason::UnknownPrism(t)
            | Reason::Dms(t)
            | Reason::SensorRange(t)
            | Reason::Nivel(t) => vec![("text", t.clone())],
            Reason::TimeKind { kind, log, raw } => vec![
                ("kind", kind.to_string()),
                ("log", log.to_string()),
                ("text", raw.clone()),
            ],
            Reason::OutsideRange(d) => vec![("limit", d.to_string())],
            Reason::Line(_) | Reason::NoStation | Reason::ZeroAcceleration => Vec::new(),
        }
    }
}

impl Reason {
    /// The typed message (`code` as [`Reason::code`], the data as parameters): the app and the
    /// report render it in their language through the one catalogue (`crate::messages`).
    pub fn message(&self) -> Message {
        self.params()
            .into_iter()
            .fold(Message::new(self.code()), |m, (k, v)| m.with(k, v))
    }
}

impl From<LineError> for Reason {
    fn from(e: LineError) -> Reason {
        Reason::Line(e)
    }
}

/// A rejected row: `PATH:LINE:COLUMN: REASON` on stderr.
#[derive(Debug, Clone, PartialEq)]
pub struct Rejection {
    pub line: u64,
    /// The header name as spelled (the 1-based number without a header), or `-` for a
    /// whole-row problem.
    pub column: String,
    pub reason: Reason,
}

/// As JSON: `{"line", "column", "reason": the English text, "code": Reason::code, "params": the
/// message's parameters}` (`{code, params}` is what the wasm `messageText` renders).
impl serde::Serialize for Rejection {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Rejection", 5)?;
        st.serialize_field("line", &self.line)?;
        st.serialize_field("column", &self.column)?;
        st.serialize_field("reason", &self.reason.to_string())?;
        st.serialize_field("code", self.reason.code())?;
        st.serialize_field("params", &self.reason.message().params)?;
        st.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::messages::Lang;

    /// One of each reason: the catalogue's English is the `Display` text (the stderr contract),
    /// and its Chinese keeps no English word but the data.
    #[test]
    fn catalogue_english_is_the_display_text() {
        let all = [
            Reason::Line(LineError::TooLong),
            Reason::Line(LineError::InvalidUtf8),
            Reason::Line(LineError::OpenQuote),
            Reason::Missing("roll"),
            Reason::Empty("pitch"),
            Reason::TooManyFields { got: 7, header: 5 },
            Reason::number("abc"),
            Reason::non_finite("NaN"),
            Reason::time("yesterday"),
            Reason::TimeKind {
                kind: "ISO 8601",
                log: "numeric",
                raw: "2025-01-01T00:00:00Z".into(),
            },
            Reason::Earlier("53120.5".into()),
            Reason::UnknownPrism("P9".into()),
            Reason::OutsideRange(12.5),
            Reason::Dms("10.6000".into()),
            Reason::SensorRange("X".into()),
            Reason::Nivel("?".into()),
            Reason::NoStation,
            Reason::ZeroAcceleration,
        ];
        // data (field text, names) and the format words a Chinese text keeps
        let keep = [
            "roll",
            "pitch",
            "abc",
            "NaN",
            "yesterday",
            "P9",
            "UTF",
            "MiB",
            "Nivel",
            "ISO",
            "total",
            "station",
        ];
        for r in &all {
            let m = r.message();
            assert!(Message::is_known(&m.code), "{}", m.code);
            assert_eq!(m.render(Lang::En), r.to_string());
            let zh = m.render(Lang::Zh);
            for w in zh
                .split(|c: char| !c.is_ascii_alphabetic())
                .filter(|w| w.len() > 1)
            {
                assert!(keep.contains(&w), "{zh}: {w}");
            }
        }
    }
}
