//! A steering manoeuvre with known truth (issue 13's test list, `docs/steering.md`
//! "Simulated manoeuvre"): the drive follows a straight design axis of constant grade, the
//! shield parallel to it at a fixed offset, until at a given cycle the cutting wheel (head)
//! starts a curve of constant curvature relative to the axis, horizontally and vertically. The
//! shield is rigid and its tail follows the head's path, so with c the chainage and c_m the
//! head's chainage at that cycle the path's offsets are, exactly,
//!
//!   d(c) = d₀ + ½ κ (c − c_m)²  for c > c_m,  d₀ before,
//!
//! (hdev positive to the right, vdev positive up, κ in 1/m, mm/m per m / 1000), and the tail
//! and head of every cycle lie on it. The prognosis and the correction curve of such a drive
//! have closed forms (`crate/tests/steering_sim.rs`).

/// The manoeuvre of a simulated drive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Manoeuvre {
    /// The 1-based cycle at which the head starts to turn.
    pub at_cycle: usize,
    /// The offsets before it, (hdev, vdev) in mm.
    pub offset_mm: [f64; 2],
    /// Curvature relative to the axis from then on, (horizontal, vertical) in mm/m per m
    /// (1000 × 1/m; 2 mm/m per m is a radius of 500 m).
    pub mm_per_m_per_m: [f64; 2],
}

impl Manoeuvre {
    /// The path's (hdev, vdev) offsets in m at chainage `c`, given `c_m`, the chainage where the
    /// curve starts.
    pub fn offsets_at(&self, c: f64, c_m: f64) -> [f64; 2] {
        let s = (c - c_m).max(0.0);
        [0, 1].map(|i| self.offset_mm[i] * 1e-3 + 0.5 * self.mm_per_m_per_m[i] * 1e-3 * s * s)
    }

    /// Its checks (with the other options, before anything is written).
    pub fn check(&self, cycles: usize) -> Result<(), String> {
        if self.at_cycle < 1 || self.at_cycle > cycles {
            return Err(format!(
                "--manoeuvre-at-cycle must be a cycle 1..{cycles} (got {})",
                self.at_cycle
            ));
        }
        let ok = |v: &[f64; 2], max: f64| v.iter().all(|x| x.is_finite() && x.abs() <= max);
        if !ok(&self.offset_mm, 1000.0) {
            return Err("--manoeuvre-offset-mm must be two values H,V within ±1000 mm".into());
        }
        if !ok(&self.mm_per_m_per_m, 20.0) {
            return Err(
                "--manoeuvre-mm-per-m must be two values H,V within ±20 mm/m per m (R ≥ 50 m)"
                    .into(),
            );
        }
        Ok(())
    }
}
