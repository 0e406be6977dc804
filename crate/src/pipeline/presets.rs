//! Mapping presets: the `import.<log>` objects (formats.md "Import mapping") of the formats the
//! tests read, as data (`presets.json`), for the app's preset picker. Each preset with a
//! `fixture` is read by `tests/preview.rs` from `tests/data/real/` with that very mapping.

use serde::{Deserialize, Serialize};

/// A preset's name in the app's languages.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PresetName {
    pub en: String,
    pub zh: String,
}

/// One preset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Preset {
    pub id: String,
    /// `total_station` or `inclinometer`.
    pub log: String,
    pub name: PresetName,
    /// The real sample it was made for (under `tests/data/real/`).
    pub fixture: Option<String>,
    /// The `import.<log>` object.
    pub mapping: serde_json::Value,
}

const PRESETS_JSON: &str = include_str!("presets.json");

/// Every preset (a unit test checks that the list parses).
pub fn presets() -> Vec<Preset> {
    serde_json::from_str(PRESETS_JSON).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_list_parses_and_each_mapping_is_valid() {
        let all: Vec<super::Preset> = serde_json::from_str(super::PRESETS_JSON).expect("json");
        assert_eq!(all.len(), 6);
        for p in &all {
            let kind = match p.log.as_str() {
                "total_station" => super::super::import::LogKind::TotalStation,
                "inclinometer" => super::super::import::LogKind::Inclinometer,
                other => panic!("{}: log {other}", p.id),
            };
            let j: super::super::import::LogImportJson =
                serde_json::from_value(p.mapping.clone()).expect("mapping json");
            super::super::import::LogMapping::from_json(kind, &j)
                .unwrap_or_else(|e| panic!("{}: {e:?}", p.id));
        }
    }
}
