//! Observation cycles from the accepted total-station rows (formats.md "Observation cycles").

use super::rows::TsRow;
use super::time::Time;

/// A cycle: its id, rows, window `[lo, hi]` (ns, inclusive) and reference time (last row's).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleDef {
    pub id: String,
    pub rows: Vec<TsRow>,
    pub lo_ns: i64,
    pub hi_ns: i64,
    pub time: Time,
}

/// Groups rows by their explicit `cycle` value (in order of first appearance) when they have one;
/// otherwise starts a new cycle at a repeated point or after a gap of more than `max_gap_ns`.
pub fn segment(rows: Vec<TsRow>, max_gap_ns: i64, margin_ns: i64) -> Vec<CycleDef> {
    let mut groups: Vec<(String, Vec<TsRow>)> = Vec::new();
    let explicit = rows.first().is_some_and(|r| r.cycle.is_some());
    if explicit {
        let mut index = std::collections::HashMap::new();
        for r in rows {
            let id = r.cycle.clone().unwrap_or_default();
            let k = *index.entry(id.clone()).or_insert_with(|| {
                groups.push((id, Vec::new()));
                groups.len() - 1
            });
            groups[k].1.push(r);
        }
    } else {
        for r in rows {
            let new = match groups.last() {
                None => true,
                Some((_, g)) => {
                    let prev = g.last().map_or(r.time.ns, |p| p.time.ns);
                    g.iter().any(|p| p.point == r.point) || r.time.ns - prev > max_gap_ns
                }
            };
            if new {
                groups.push(((groups.len() + 1).to_string(), Vec::new()));
            }
            if let Some(g) = groups.last_mut() {
                g.1.push(r);
            }
        }
    }
    groups
        .into_iter()
        .filter_map(|(id, rows)| {
            let first = rows.first()?.time.ns;
            let last = rows.last()?.time.clone();
            Some(CycleDef { id, lo_ns: first.saturating_sub(margin_ns), hi_ns: last.ns.saturating_add(margin_ns), time: last, rows })
        })
        .collect()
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
            prism: 0,
            xyz: Vector3::zeros(),
            cycle: cycle.map(Into::into),
            station: None,
        }
    }

    fn ids(c: &[CycleDef]) -> Vec<(String, Vec<String>)> {
        c.iter().map(|c| (c.id.clone(), c.rows.iter().map(|r| r.point.clone()).collect())).collect()
    }

    #[test]
    fn repeated_point_and_gap() {
        let rows = vec![row("0", "P1", None), row("5", "P2", None), row("10", "P1", None), row("15", "P2", None), row("200", "P3", None)];
        let c = segment(rows, 120_000_000_000, 1_000_000_000);
        assert_eq!(ids(&c), [("1".into(), vec!["P1".into(), "P2".into()]), ("2".into(), vec!["P1".into(), "P2".into()]), ("3".into(), vec!["P3".into()])]);
        assert_eq!((c[0].lo_ns, c[0].hi_ns, c[0].time.text.as_str()), (-1_000_000_000, 6_000_000_000, "5"));
        // Exactly max_gap is not a gap.
        let c = segment(vec![row("0", "P1", None), row("120", "P2", None), row("240.5", "P3", None)], 120_000_000_000, 0);
        assert_eq!(c.len(), 2);
    }

    #[test]
    fn explicit_ids_in_order_of_first_appearance() {
        let rows = vec![row("0", "P1", Some("a7")), row("1", "P1", Some("b")), row("2", "P2", Some("a7")), row("500", "P3", Some("b"))];
        let c = segment(rows, 120_000_000_000, 0);
        assert_eq!(ids(&c), [("a7".into(), vec!["P1".into(), "P2".into()]), ("b".into(), vec!["P1".into(), "P3".into()])]);
        assert_eq!((c[1].lo_ns, c[1].hi_ns), (1_000_000_000, 500_000_000_000));
    }
}
