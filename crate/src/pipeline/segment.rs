//! Observation cycles from the accepted total-station rows (formats.md "Observation cycles").
//! The rows are grouped as they arrive ([`Segmenter`]); a cycle keeps only what its solve needs
//! (prism index, xyz, station) plus its id and reference time.

use super::rows::TsRow;
use super::time::Time;
use nalgebra::Vector3;

/// One prism observation of a cycle (a compact accepted total-station row).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleObs {
    /// Index into the calibration's prisms (the point name is that prism's name).
    pub prism: usize,
    pub xyz: Vector3<f64>,
    pub station: Option<Vector3<f64>>,
    /// The polar observation of a polar log (its precision is propagated from it).
    pub polar: Option<crate::polar::PolarObservation>,
}

/// A cycle: its id, observations, window `[lo, hi]` (ns, inclusive) and reference time (last
/// row's).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleDef {
    pub id: String,
    pub rows: Vec<CycleObs>,
    pub lo_ns: i64,
    pub hi_ns: i64,
    pub time: Time,
}

/// Groups rows as they come (see [`segment`]).
#[derive(Debug, Clone)]
pub struct Segmenter {
    max_gap_ns: i64,
    margin_ns: i64,
    explicit: Option<bool>,
    index: std::collections::HashMap<String, usize>,
    /// (cycle, first row ns, last row ns).
    groups: Vec<(CycleDef, i64, i64)>,
}

impl Segmenter {
    pub fn new(max_gap_ns: i64, margin_ns: i64) -> Segmenter {
        Segmenter {
            max_gap_ns,
            margin_ns,
            explicit: None,
            index: Default::default(),
            groups: Vec::new(),
        }
    }

    pub fn push(&mut self, r: TsRow) {
        let explicit = *self.explicit.get_or_insert(r.cycle.is_some());
        let obs = CycleObs {
            prism: r.prism,
            xyz: r.xyz,
            station: r.station,
            polar: r.polar,
        };
        let k = if explicit {
            let id = r.cycle.unwrap_or_default();
            match self.index.get(&id) {
                Some(&k) => k,
                None => {
                    self.index.insert(id.clone(), self.groups.len());
                    self.new_group(id, &r.time)
                }
            }
        } else {
            let new = match self.groups.last() {
                None => true,
                Some((g, _, last)) => {
                    g.rows.iter().any(|p| p.prism == obs.prism)
                        || r.time.ns - last > self.max_gap_ns
                }
            };
            if new {
                self.new_group((self.groups.len() + 1).to_string(), &r.time)
            } else {
                self.groups.len() - 1
            }
        };
        let g = &mut self.groups[k];
        g.0.rows.push(obs);
        g.2 = r.time.ns;
        g.0.time = r.time;
    }

    fn new_group(&mut self, id: String, t: &Time) -> usize {
        let def = CycleDef {
            id,
            rows: Vec::new(),
            lo_ns: 0,
            hi_ns: 0,
            time: t.clone(),
        };
        self.groups.push((def, t.ns, t.ns));
        self.groups.len() - 1
    }

    pub fn finish(self) -> Vec<CycleDef> {
        let m = self.margin_ns;
        self.groups
            .into_iter()
            .map(|(mut c, first, last)| {
                c.lo_ns = first.saturating_sub(m);
                c.hi_ns = last.saturating_add(m);
                c.rows.shrink_to_fit();
                c
            })
            .collect()
    }
}

/// Groups rows by their explicit `cycle` value (in order of first appearance) when they have one;
/// otherwise starts a new cycle at a repeated point or after a gap of more than `max_gap_ns`.
pub fn segment(rows: Vec<TsRow>, max_gap_ns: i64, margin_ns: i64) -> Vec<CycleDef> {
    let mut s = Segmenter::new(max_gap_ns, margin_ns);
    for r in rows {
        s.push(r);
    }
    s.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::time::parse_time;
    use nalgebra::Vector3;

    fn row(t: &str, p: &str, cycle: Option<&str>) -> TsRow {
        TsRow {
            line: 0,
            time: parse_time(t, false).unwrap(),
            point: p.into(),
            prism: p[1..].parse::<usize>().unwrap() - 1,
            xyz: Vector3::zeros(),
            cycle: cycle.map(Into::into),
            station: None,
            polar: None,
        }
    }

    fn ids(c: &[CycleDef]) -> Vec<(String, Vec<String>)> {
        c.iter()
            .map(|c| {
                (
                    c.id.clone(),
                    c.rows.iter().map(|r| format!("P{}", r.prism + 1)).collect(),
                )
            })
            .collect()
    }

    #[test]
    fn repeated_point_and_gap() {
        let rows = vec![
            row("0", "P1", None),
            row("5", "P2", None),
            row("10", "P1", None),
            row("15", "P2", None),
            row("200", "P3", None),
        ];
        let c = segment(rows, 120_000_000_000, 1_000_000_000);
        assert_eq!(
            ids(&c),
            [
                ("1".into(), vec!["P1".into(), "P2".into()]),
                ("2".into(), vec!["P1".into(), "P2".into()]),
                ("3".into(), vec!["P3".into()])
            ]
        );
        assert_eq!(
            (c[0].lo_ns, c[0].hi_ns, c[0].time.text.as_str()),
            (-1_000_000_000, 6_000_000_000, "5")
        );
        // Exactly max_gap is not a gap.
        let c = segment(
            vec![
                row("0", "P1", None),
                row("120", "P2", None),
                row("240.5", "P3", None),
            ],
            120_000_000_000,
            0,
        );
        assert_eq!(c.len(), 2);
    }

    #[test]
    fn explicit_ids_in_order_of_first_appearance() {
        let rows = vec![
            row("0", "P1", Some("a7")),
            row("1", "P1", Some("b")),
            row("2", "P2", Some("a7")),
            row("500", "P3", Some("b")),
        ];
        let c = segment(rows, 120_000_000_000, 0);
        assert_eq!(
            ids(&c),
            [
                ("a7".into(), vec!["P1".into(), "P2".into()]),
                ("b".into(), vec!["P1".into(), "P3".into()])
            ]
        );
        assert_eq!((c[1].lo_ns, c[1].hi_ns), (1_000_000_000, 500_000_000_000));
    }
}
