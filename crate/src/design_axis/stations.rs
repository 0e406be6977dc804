//! Station equations (formats.md 1.1 "Design axis"): the design station written for an
//! internal station s (the alignment's `staStart` plus the distance along it) is
//! staAhead + (s − staInternal) for the equation with the largest staInternal ≤ s, else s.

/// Station equations of an alignment, sorted by internal station.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StationEquations {
    /// (staInternal, staAhead), metres, staInternal strictly increasing.
    eqs: Vec<(f64, f64)>,
}

impl StationEquations {
    /// From (staInternal, staAhead) pairs, which must have increasing, distinct staInternal
    /// (`Err(index)` of the first that does not).
    pub fn new(eqs: Vec<(f64, f64)>) -> Result<StationEquations, usize> {
        for i in 1..eqs.len() {
            if eqs[i].0 <= eqs[i - 1].0 {
                return Err(i);
            }
        }
        Ok(StationEquations { eqs })
    }

    /// No equation.
    pub fn is_empty(&self) -> bool {
        self.eqs.is_empty()
    }

    /// The (staInternal, staAhead) pairs.
    pub fn equations(&self) -> &[(f64, f64)] {
        &self.eqs
    }

    /// Design station of an internal station.
    pub fn design(&self, s: f64) -> f64 {
        match self.eqs.partition_point(|e| e.0 <= s) {
            0 => s,
            k => {
                let (si, sa) = self.eqs[k - 1];
                sa + (s - si)
            }
        }
    }

    /// Internal station of a design station: the first stretch (in internal order) whose design
    /// stations hold it, else the nearest stretch's continuation.
    pub fn internal(&self, d: f64) -> f64 {
        // Stretch k runs from internal a_k (−∞ for the first) to a_{k+1} (+∞ for the last).
        let n = self.eqs.len();
        for k in 0..=n {
            let (lo, base, ahead) = if k == 0 {
                (f64::NEG_INFINITY, 0.0, 0.0)
            } else {
                (self.eqs[k - 1].0, self.eqs[k - 1].0, self.eqs[k - 1].1)
            };
            let hi = if k < n { self.eqs[k].0 } else { f64::INFINITY };
            // Internal s = base + (d − ahead) (k = 0: s = d).
            let s = if k == 0 { d } else { base + (d - ahead) };
            if s >= lo && s < hi {
                return s;
            }
        }
        // A design station in no stretch (a gap ahead): the stretch starting after it.
        self.eqs
            .iter()
            .find(|e| e.1 > d)
            .map_or(d, |e| e.0 + (d - e.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_and_back() {
        // A gap of 100 m at internal 1030, then an overlap of 20 m at internal 1100.
        let q = StationEquations::new(vec![(1030.0, 1130.0), (1100.0, 1180.0)]).unwrap();
        assert_eq!(q.design(1000.0), 1000.0);
        assert_eq!(q.design(1030.0), 1130.0);
        assert_eq!(q.design(1099.0), 1199.0);
        assert_eq!(q.design(1100.0), 1180.0);
        for s in [1000.0, 1029.5, 1030.0, 1064.0, 1099.9, 1100.0, 1150.0] {
            let d = q.design(s);
            // The overlap (design 1180..1200) is read on the first stretch.
            let expect = if (1180.0..1200.0).contains(&d) && s >= 1100.0 {
                s - 20.0
            } else {
                s
            };
            assert!((q.internal(d) - expect).abs() < 1e-9, "{s}");
        }
        assert!(StationEquations::new(vec![(5.0, 0.0), (5.0, 1.0)]).is_err());
    }
}
