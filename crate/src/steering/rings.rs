//! The per-ring table (`docs/steering.md` "Ring table"): which cycles belong to which ring, the
//! ring's median attitude, the deviations at its end, its alarms and the prognosis there.
//!
//! Rings come from a rings file, as (name, chainage), sorted by chainage, and/or from the
//! total-station log's `ring` column, by name. A ring's chainage is where it is built, at the
//! shield tail; the advance that makes room for ring k takes the tail from the previous ring's
//! chainage to ring k's, so with a rings file ring k's cycles are those whose tail chainage lies
//! in (c_{k−1}, c_k] (the first ring: (c_1 − ring length, c_1]). A cycle that carries a ring
//! name (the log's `ring` column) belongs to that ring instead; a name the rings file lacks
//! adds a ring after the file's, in order of first appearance, whose chainage is its last
//! cycle's tail chainage. "At the ring's end" is the ring's last cycle (in cycle order).

use super::PointPrognosis;

/// One ring of the rings file.
#[derive(Debug, Clone, PartialEq)]
pub struct Ring {
    pub name: String,
    pub chainage_m: f64,
}

/// A point's chainage and deviations (m, mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingDeviation {
    pub chainage_m: f64,
    pub hdev_mm: f64,
    pub vdev_mm: Option<f64>,
}

/// What the ring table needs of a solved cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct RingCycle {
    pub cycle: String,
    /// The ring named by the log's `ring` column, if any (else the tail chainage decides).
    pub ring: Option<String>,
    /// Pitch, roll, yaw in degrees.
    pub attitude_deg: [f64; 3],
    pub tail: Option<RingDeviation>,
    pub head: Option<RingDeviation>,
    pub alarm: Option<bool>,
    /// The head's prognosis at the horizon (`ahead_rings` rings).
    pub prognosis: Option<(f64, PointPrognosis)>,
    /// The correction curve's rejoin distance (m) and feasibility.
    pub correction: Option<(f64, bool)>,
    /// What the prognosis and the correction curve are made from, when they are computed
    /// later (for a ring's last cycle only): tail, head (m) and their covariance (m²).
    pub steering_input: Option<SteeringInput>,
}

/// A solved cycle's tail, head (m) and their 6×6 covariance (m²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringInput {
    pub tail_m: [f64; 3],
    pub head_m: [f64; 3],
    pub d_tail_head_m2: [[f64; 6]; 6],
}

#[derive(Debug, Clone, Default)]
struct Acc {
    cycles: usize,
    first: Option<String>,
    last: Option<RingCycle>,
    attitudes: Vec<[f64; 3]>,
    alarms: usize,
}

/// A row of the ring table.
#[derive(Debug, Clone, PartialEq)]
pub struct RingRow {
    pub ring: String,
    /// The rings file's chainage; for a ring known only from the log's `ring` column, the tail
    /// chainage of its last cycle (`None`: no cycle with one).
    pub chainage_m: Option<f64>,
    pub cycles: usize,
    pub first_cycle: Option<String>,
    /// The ring's last cycle (its deviations, prognosis, correction are the row's).
    pub last: Option<RingCycle>,
    /// Median pitch, roll, yaw of the ring's cycles, degrees (yaw in [0, 360)).
    pub median_attitude_deg: Option<[f64; 3]>,
    /// Cycles of the ring with `alarm` 1.
    pub alarms: usize,
}

/// Builds the ring table as the cycles come.
#[derive(Debug, Clone)]
pub struct RingTable {
    /// The rings file's rings (sorted by chainage), then the rings named only in the log.
    rings: Vec<Ring>,
    /// How many of `rings` come from the rings file.
    from_file: usize,
    by_name: std::collections::HashMap<String, usize>,
    ring_length_m: f64,
    acc: Vec<Acc>,
}

impl RingTable {
    /// `rings` in any order (sorted here by chainage; the caller rejects equal chainages).
    pub fn new(rings: Vec<Ring>, ring_length_m: f64) -> Self {
        let rings = crate::order::sorted_by_key(rings, |r| crate::order::f64_key(r.chainage_m));
        let acc = vec![Acc::default(); rings.len()];
        let mut by_name = std::collections::HashMap::new();
        for (k, r) in rings.iter().enumerate() {
            by_name.entry(r.name.clone()).or_insert(k);
        }
        RingTable {
            from_file: rings.len(),
            rings,
            by_name,
            ring_length_m,
            acc,
        }
    }

    /// A table of the rings the log's `ring` column names (no rings file).
    pub fn from_log(ring_length_m: f64) -> Self {
        RingTable::new(Vec::new(), ring_length_m)
    }

    /// The ring of a name (added after the others when new).
    fn named(&mut self, name: &str) -> usize {
        if let Some(&k) = self.by_name.get(name) {
            return k;
        }
        let k = self.rings.len();
        self.rings.push(Ring {
            name: name.to_string(),
            chainage_m: f64::NAN,
        });
        self.acc.push(Acc::default());
        self.by_name.insert(name.to_string(), k);
        k
    }

    /// The ring a tail chainage belongs to.
    pub fn ring_of(&self, tail_chainage_m: f64) -> Option<usize> {
        let file = &self.rings[..self.from_file];
        let k = file.partition_point(|r| r.chainage_m < tail_chainage_m);
        let r = file.get(k)?;
        let lower = match k {
            0 => r.chainage_m - self.ring_length_m,
            _ => file[k - 1].chainage_m,
        };
        (tail_chainage_m > lower).then_some(k)
    }

    /// Adds a solved cycle: to the ring it names, else by its tail chainage (a cycle with
    /// neither belongs to no ring).
    pub fn push(&mut self, c: RingCycle) {
        let k = match &c.ring {
            Some(name) => Some(self.named(name)),
            None => c.tail.and_then(|t| self.ring_of(t.chainage_m)),
        };
        let Some(k) = k else {
            return;
        };
        let a = &mut self.acc[k];
        a.cycles += 1;
        if a.first.is_none() {
            a.first = Some(c.cycle.clone());
        }
        a.attitudes.push(c.attitude_deg);
        a.alarms += usize::from(c.alarm == Some(true));
        a.last = Some(c);
    }

    /// One row per ring: the rings file's in chainage order, then those named only in the log
    /// in order of first appearance.
    pub fn rows(&self) -> Vec<RingRow> {
        self.rings
            .iter()
            .zip(&self.acc)
            .enumerate()
            .map(|(k, (r, a))| RingRow {
                ring: r.name.clone(),
                chainage_m: if k < self.from_file {
                    Some(r.chainage_m)
                } else {
                    a.last.as_ref().and_then(|l| l.tail).map(|t| t.chainage_m)
                },
                cycles: a.cycles,
                first_cycle: a.first.clone(),
                last: a.last.clone(),
                median_attitude_deg: median_attitude(&a.attitudes),
                alarms: a.alarms,
            })
            .collect()
    }
}

fn median(v: Vec<f64>) -> f64 {
    let o = crate::order::order_by(v.len(), |i| crate::order::f64_key(v[i]));
    let n = v.len();
    if n % 2 == 1 {
        v[o[n / 2]]
    } else {
        0.5 * (v[o[n / 2 - 1]] + v[o[n / 2]])
    }
}

/// Component-wise median; yaw unwrapped around the first cycle's yaw (no jump at 0°/360°).
pub fn median_attitude(a: &[[f64; 3]]) -> Option<[f64; 3]> {
    let y0 = a.first()?[2];
    let unwrap = |y: f64| y0 + (y - y0 + 180.0).rem_euclid(360.0) - 180.0;
    let yaw = median(a.iter().map(|x| unwrap(x[2])).collect()).rem_euclid(360.0);
    Some([
        median(a.iter().map(|x| x[0]).collect()),
        median(a.iter().map(|x| x[1]).collect()),
        yaw,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn yaw_median_across_north() {
        let m = median_attitude(&[[0.0, 0.0, 359.0], [1.0, 0.0, 1.0], [2.0, 0.0, 0.5]]).unwrap();
        assert_eq!(m[0], 1.0);
        assert!((m[2] - 0.5).abs() < 1e-12, "{m:?}");
        let m = median_attitude(&[[0.0, 0.0, 358.0], [0.0, 0.0, 359.0]]).unwrap();
        assert!((m[2] - 358.5).abs() < 1e-12, "{m:?}");
    }

    #[test]
    fn membership_by_tail_chainage() {
        let ring = |n: &str, c| Ring {
            name: n.into(),
            chainage_m: c,
        };
        let t = RingTable::new(vec![ring("2", 103.0), ring("1", 101.5)], 1.5);
        assert_eq!(t.ring_of(100.0), None);
        assert_eq!(t.ring_of(100.01), Some(0));
        assert_eq!(t.ring_of(101.5), Some(0));
        assert_eq!(t.ring_of(101.51), Some(1));
        assert_eq!(t.ring_of(103.0), Some(1));
        assert_eq!(t.ring_of(103.01), None);
    }

    fn cycle(id: &str, ring: Option<&str>, tail: f64) -> RingCycle {
        RingCycle {
            cycle: id.into(),
            ring: ring.map(Into::into),
            attitude_deg: [0.0; 3],
            tail: Some(RingDeviation {
                chainage_m: tail,
                hdev_mm: 0.0,
                vdev_mm: None,
            }),
            head: None,
            alarm: None,
            prognosis: None,
            correction: None,
            steering_input: None,
        }
    }

    #[test]
    fn named_rings_override_chainage() {
        let ring = |n: &str, c| Ring {
            name: n.into(),
            chainage_m: c,
        };
        let mut t = RingTable::new(vec![ring("1", 101.5), ring("2", 103.0)], 1.5);
        t.push(cycle("a", None, 101.0)); // ring 1 by chainage
        t.push(cycle("b", Some("2"), 101.2)); // ring 2 by name, though at ring 1's chainage
        t.push(cycle("c", Some("9"), 104.2)); // a ring the file lacks
        t.push(cycle("d", Some("9"), 104.4));
        let rows = t.rows();
        let got: Vec<(&str, Option<f64>, usize)> = rows
            .iter()
            .map(|r| (r.ring.as_str(), r.chainage_m, r.cycles))
            .collect();
        assert_eq!(
            got,
            [
                ("1", Some(101.5), 1),
                ("2", Some(103.0), 1),
                ("9", Some(104.4), 2)
            ]
        );
        assert_eq!(rows[2].first_cycle.as_deref(), Some("c"));
    }
}
