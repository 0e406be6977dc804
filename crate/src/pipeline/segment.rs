//! Observation cycles from the accepted total-station rows (formats.md "Observation cycles").
//! With a `cycle` column the rows are grouped as they arrive; without one they are kept (compact)
//! until the log ends, since the measuring order is learned from the whole log, and then split
//! by [`super::cycles`] ([`Segmenter`]). A cycle keeps only what its solve needs (prism index,
//! xyz, station) plus its id and reference time.

use super::cycles;
use super::rows::TsRow;
use super::time::{Time, TimeKind};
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
    /// The ring in progress at the cycle's last row: the `ring` field of the last row up to
    /// it that has one (`docs/steering.md` "Rings"); `None` without a `ring` column.
    pub ring: Option<String>,
}

/// How rows without a `cycle` column are split (formats.md 1.1 "Observation cycles").
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum SplitRule {
    /// The measuring order learned from the log ([`cycles::learn_order`]); version 1's rule
    /// when the log has no round.
    #[default]
    Learned,
    /// `cycles.order` (prism indices), completed by first appearance.
    Given(Vec<usize>),
    /// `"cycles": {"split": "repeat"}`: version 1's rule (a repeated point or a gap).
    Repeat,
}

/// Rows without a `cycle` column, kept until the whole log is known (the measuring order is
/// learned from all of it): observations, `(prism, ns)` keys, and the time texts end to end.
#[derive(Debug, Clone, Default)]
struct Pending {
    obs: Vec<CycleObs>,
    keys: Vec<(usize, i64)>,
    kinds: Vec<TimeKind>,
    text: String,
    text_ends: Vec<usize>,
}

impl Pending {
    fn time(&self, i: usize) -> Time {
        let a = if i == 0 { 0 } else { self.text_ends[i - 1] };
        Time {
            ns: self.keys[i].1,
            kind: self.kinds[i],
            text: self.text[a..self.text_ends[i]].to_string(),
        }
    }
}

/// Groups rows as they come (see [`segment`]).
#[derive(Debug, Clone)]
pub struct Segmenter {
    max_gap_ns: i64,
    margin_ns: i64,
    rule: SplitRule,
    explicit: Option<bool>,
    index: std::collections::HashMap<String, usize>,
    /// (cycle, first row ns, last row ns), with a `cycle` column.
    groups: Vec<(CycleDef, i64, i64)>,
    /// The rows, without one.
    pending: Pending,
    /// The measuring order used, after [`Segmenter::finish`] (prism indices).
    order: Option<Vec<usize>>,
    /// Rows pushed so far, and where the `ring` field changed: (row number, ring).
    seq: usize,
    ring_changes: Vec<(usize, String)>,
    /// The last row number of each group (explicit cycles).
    group_last: Vec<usize>,
}

impl Segmenter {
    /// The default rule ([`SplitRule::Learned`]).
    pub fn new(max_gap_ns: i64, margin_ns: i64) -> Segmenter {
        Segmenter::with_rule(max_gap_ns, margin_ns, SplitRule::Learned)
    }

    pub fn with_rule(max_gap_ns: i64, margin_ns: i64, rule: SplitRule) -> Segmenter {
        Segmenter {
            max_gap_ns,
            margin_ns,
            rule,
            explicit: None,
            index: Default::default(),
            groups: Vec::new(),
            pending: Pending::default(),
            order: None,
            seq: 0,
            ring_changes: Vec::new(),
            group_last: Vec::new(),
        }
    }

    pub fn push(&mut self, r: TsRow) {
        let explicit = *self.explicit.get_or_insert(r.cycle.is_some());
        let seq = self.seq;
        self.seq += 1;
        if let Some(ring) = r.ring {
            if self.ring_changes.last().map(|c| &c.1) != Some(&ring) {
                self.ring_changes.push((seq, ring));
            }
        }
        let obs = CycleObs {
            prism: r.prism,
            xyz: r.xyz,
            station: r.station,
            polar: r.polar,
        };
        if !explicit {
            let p = &mut self.pending;
            p.obs.push(obs);
            p.keys.push((r.prism, r.time.ns));
            p.kinds.push(r.time.kind);
            p.text.push_str(&r.time.text);
            p.text_ends.push(p.text.len());
            return;
        }
        let id = r.cycle.unwrap_or_default();
        let k = match self.index.get(&id) {
            Some(&k) => k,
            None => {
                self.index.insert(id.clone(), self.groups.len());
                self.new_group(id, &r.time)
            }
        };
        let g = &mut self.groups[k];
        g.0.rows.push(obs);
        g.2 = r.time.ns;
        g.0.time = r.time;
        self.group_last[k] = seq;
    }

    fn new_group(&mut self, id: String, t: &Time) -> usize {
        let def = CycleDef {
            id,
            rows: Vec::new(),
            lo_ns: 0,
            hi_ns: 0,
            time: t.clone(),
            ring: None,
        };
        self.groups.push((def, t.ns, t.ns));
        self.group_last.push(0);
        self.groups.len() - 1
    }

    /// Splits the rows without a `cycle` column by the rule (formats.md 1.1).
    fn split_pending(&mut self) {
        let mut p = std::mem::take(&mut self.pending);
        if p.keys.is_empty() {
            return;
        }
        let (given, repeat) = match &self.rule {
            SplitRule::Learned => (None, false),
            SplitRule::Given(g) => (Some(g.as_slice()), false),
            SplitRule::Repeat => (None, true),
        };
        self.order = cycles::measuring_order(&p.keys, self.max_gap_ns, given, repeat);
        let mut starts = cycles::cycle_starts(&p.keys, self.max_gap_ns, self.order.as_deref());
        starts.push(p.keys.len());
        let mut obs = std::mem::take(&mut p.obs).into_iter();
        for (n, w) in starts.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            let def = CycleDef {
                id: (n + 1).to_string(),
                rows: obs.by_ref().take(b - a).collect(),
                lo_ns: 0,
                hi_ns: 0,
                time: p.time(b - 1),
                ring: None,
            };
            self.groups.push((def, p.keys[a].1, p.keys[b - 1].1));
            // Without a `cycle` column every row is pending: row numbers are pending indices.
            self.group_last.push(b - 1);
        }
    }

    /// The measuring order the rows without a `cycle` column were split by (prism indices), once
    /// [`Segmenter::cycles`] ran; `None` for version 1's rule or a log with a `cycle` column.
    pub fn measuring_order(&self) -> Option<&[usize]> {
        self.order.as_deref()
    }

    /// Ends the log: the cycles, with their windows. See also [`Segmenter::finish`].
    pub fn cycles(&mut self) -> Vec<CycleDef> {
        self.split_pending();
        let m = self.margin_ns;
        let changes = std::mem::take(&mut self.ring_changes);
        let last = std::mem::take(&mut self.group_last);
        std::mem::take(&mut self.groups)
            .into_iter()
            .zip(last)
            .map(|((mut c, first, last), last_row)| {
                c.lo_ns = first.saturating_sub(m);
                c.hi_ns = last.saturating_add(m);
                c.rows.shrink_to_fit();
                let k = changes.partition_point(|(row, _)| *row <= last_row);
                c.ring = k.checked_sub(1).map(|k| changes[k].1.clone());
                c
            })
            .collect()
    }

    pub fn finish(mut self) -> Vec<CycleDef> {
        self.cycles()
    }
}

/// Groups rows by their explicit `cycle` value (in order of first appearance) when they have one;
/// otherwise splits them by the learned measuring order, or where a point repeats or after a gap
/// of more than `max_gap_ns` when the log has no round (formats.md 1.1 "Observation cycles").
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
            ring: None,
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
    fn rules_learned_given_repeat() {
        // P1 P2 P3 twice, then a cycle without P1: learned P1 P2 P3.
        let spec = [
            ("0", "P1"),
            ("4", "P2"),
            ("8", "P3"),
            ("30", "P1"),
            ("34", "P2"),
            ("38", "P3"),
            ("64", "P2"),
            ("68", "P3"),
        ];
        let run = |rule: SplitRule| {
            let mut s = Segmenter::with_rule(120_000_000_000, 0, rule);
            for (t, p) in spec {
                s.push(row(t, p, None));
            }
            let c = s.cycles();
            let times: Vec<String> = c.iter().map(|c| c.time.text.clone()).collect();
            (s.measuring_order().map(<[usize]>::to_vec), ids(&c), times)
        };
        let (order, c, times) = run(SplitRule::Learned);
        assert_eq!(order, Some(vec![0, 1, 2]));
        assert_eq!(c.iter().map(|c| c.1.len()).collect::<Vec<_>>(), [3, 3, 2]);
        assert_eq!(times, ["8", "38", "68"]);
        // v1: the third cycle starts where P2 repeats.
        let (order, c, _) = run(SplitRule::Repeat);
        assert_eq!(order, None);
        assert_eq!(c.iter().map(|c| c.1.len()).collect::<Vec<_>>(), [3, 3, 2]);
        // Given P3 first (order P3 P1 P2): a new cycle at every P3; the P2 after the last but
        // one P3 comes after it and joins it.
        let (order, c, times) = run(SplitRule::Given(vec![2]));
        assert_eq!(order, Some(vec![2, 0, 1]));
        assert_eq!(
            c.iter().map(|c| c.1.clone()).collect::<Vec<_>>(),
            [
                vec!["P1", "P2"],
                vec!["P3", "P1", "P2"],
                vec!["P3", "P2"],
                vec!["P3"]
            ]
        );
        assert_eq!(times, ["4", "34", "64", "68"]);
        assert_eq!(c[3].0, "4");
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
