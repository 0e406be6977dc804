//! Steering: where the shield is heading and the way back to the design axis (issue 13).
//!
//! Pure computation, no I/O (formats.md 1.1 "Steering CSV", `docs/steering.md`):
//!
//! | module | what |
//! |---|---|
//! | [`prognosis`] | tail and head advanced along the shield axis by k rings, located on the axis, σ by the formats.md Jacobian |
//! | [`correction`] | the two-arc correction curve back to the axis (horizontal and vertical separately) within the project's limits |
//! | [`trend`] | optional: the curvature of the last N cycles, and the prognosis on that curve |
//! | [`rings`] | the per-ring table: a ring's cycles, median attitude, deviations at its end, alarms, prognosis |
//!
//! The design axis is used only through its public `project`/`evaluate` API, behind the small
//! [`SteeringAxis`] trait (so tests can also use a closed-form axis).

pub mod correction;
pub mod prognosis;
pub mod rings;
pub mod trend;

pub use correction::{correction, Correction, PlaneCurve};
pub use prognosis::{advance, prognosis, Advanced, PointPrognosis, Prognosis};
pub use rings::{RingCycle, RingRow, RingTable, SteeringInput};
pub use trend::{advance_on_trend, Trend, TrendPoint, TrendWindow};

use crate::design_axis::{deviation_sigma, DesignAxis};

/// Ring length when the project has no `steering.ring_length_m` (formats.md "Project file").
pub const DEFAULT_RING_LENGTH_M: f64 = 1.5;
/// Rings ahead when the project has no `steering.ahead_rings`.
pub const DEFAULT_AHEAD_RINGS: u32 = 5;

/// The project's `steering` settings, checked (see `pipeline::Project`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringParams {
    /// Length of one ring, m (`steering.ring_length_m`).
    pub ring_length_m: f64,
    /// Rings of the prognosis, k = 1 … `ahead_rings` (`steering.ahead_rings`).
    pub ahead_rings: u32,
    /// Smallest radius the shield may steer, m (`steering.min_radius_m`).
    pub min_radius_m: Option<f64>,
    /// Largest change of direction per metre of advance, mm/m per m, i.e. 1000 × curvature
    /// (`steering.max_mm_per_m`).
    pub max_mm_per_m: Option<f64>,
    /// The correction curve should rejoin the axis within this many rings
    /// (`steering.rejoin_rings`, default `ahead_rings`).
    pub rejoin_rings: u32,
    /// Cycles of the trend window (`steering.trend_cycles`); `None`: no trend.
    pub trend_cycles: Option<u32>,
}

impl Default for SteeringParams {
    fn default() -> Self {
        SteeringParams {
            ring_length_m: DEFAULT_RING_LENGTH_M,
            ahead_rings: DEFAULT_AHEAD_RINGS,
            min_radius_m: None,
            max_mm_per_m: None,
            rejoin_rings: DEFAULT_AHEAD_RINGS,
            trend_cycles: None,
        }
    }
}

impl SteeringParams {
    /// The largest curvature (1/m) the limits allow: the smaller of 1/`min_radius_m` and
    /// `max_mm_per_m`/1000; `None` when neither is set.
    pub fn max_curvature(&self) -> Option<f64> {
        let a = self.min_radius_m.map(|r| 1.0 / r);
        let b = self.max_mm_per_m.map(|m| m * 1e-3);
        match (a, b) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// `ahead_m` of ring k: k · ring length, rounded to 1e-9 m (3 × 1.2 is 3.6, not
    /// 3.5999999999999996).
    pub fn ahead_m(&self, k: u32) -> f64 {
        (f64::from(k) * self.ring_length_m * 1e9).round() / 1e9
    }

    /// The distance within which the correction should rejoin: `rejoin_rings` · ring length.
    pub fn rejoin_target_m(&self) -> f64 {
        f64::from(self.rejoin_rings) * self.ring_length_m
    }
}

/// A point located on the design axis, metres. `vdev_m` (and its gradient) is `None` where the
/// axis has no profile at that chainage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Located {
    pub chainage: f64,
    pub hdev_m: f64,
    pub vdev_m: Option<f64>,
    /// ∂hdev/∂(x, y, z).
    pub grad_hdev: [f64; 3],
    /// ∂vdev/∂(x, y, z).
    pub grad_vdev: Option<[f64; 3]>,
}

impl Located {
    /// σ of hdev and vdev (m) for a point covariance `cov` (m²).
    pub fn sigmas(&self, cov: &[[f64; 3]; 3]) -> (f64, Option<f64>) {
        (
            deviation_sigma(&self.grad_hdev, cov),
            self.grad_vdev.map(|g| deviation_sigma(&g, cov)),
        )
    }
}

/// What steering needs of a design axis.
pub trait SteeringAxis {
    /// Chainage and deviations of a point, as in the results CSV; `None` outside the axis.
    fn locate(&self, p: [f64; 3]) -> Option<Located>;
    /// Plan azimuth (rad, from +X towards +Y) and grade (dz/dchainage) at a chainage.
    fn direction_at(&self, chainage: f64) -> (f64, f64);
    /// The last chainage of the axis, m.
    fn end_chainage(&self) -> f64;

    /// Design curvatures at a chainage (1/m): plan (positive to the right) and vertical
    /// (d grade / d chainage, positive sag), as central differences over ±5 m (a point
    /// table's azimuth is constant per segment; 5 m averages over its vertices).
    fn curvature_at(&self, chainage: f64) -> (f64, f64) {
        const H: f64 = 5.0;
        let (a0, g0) = self.direction_at(chainage - H);
        let (a1, g1) = self.direction_at(chainage + H);
        let mut da = a1 - a0;
        while da > std::f64::consts::PI {
            da -= std::f64::consts::TAU;
        }
        while da < -std::f64::consts::PI {
            da += std::f64::consts::TAU;
        }
        // Azimuth grows clockwise (from X towards Y): a right turn is a positive curvature.
        (da / (2.0 * H), (g1 - g0) / (2.0 * H))
    }
}

/// A vertical value that may be absent: the design axis gives `f64` (NaN when absent) or
/// `Option` (formats.md 1.1 profile coverage); steering takes either as an `Option`.
pub(crate) trait Present<T> {
    fn present(self) -> Option<T>;
}

impl Present<f64> for f64 {
    fn present(self) -> Option<f64> {
        Some(self).filter(|v| v.is_finite())
    }
}

impl Present<f64> for Option<f64> {
    fn present(self) -> Option<f64> {
        self.filter(|v| v.is_finite())
    }
}

impl Present<[f64; 3]> for [f64; 3] {
    fn present(self) -> Option<[f64; 3]> {
        Some(self).filter(|g| g.iter().all(|v| v.is_finite()))
    }
}

impl Present<[f64; 3]> for Option<[f64; 3]> {
    fn present(self) -> Option<[f64; 3]> {
        self.and_then(Present::present)
    }
}

impl SteeringAxis for DesignAxis {
    fn locate(&self, p: [f64; 3]) -> Option<Located> {
        let a = self.project(p)?;
        let vdev_m = a.vdev_m.present();
        Some(Located {
            chainage: a.chainage,
            hdev_m: a.hdev_m,
            vdev_m,
            grad_hdev: a.grad_hdev,
            grad_vdev: a.grad_vdev.present().filter(|_| vdev_m.is_some()),
        })
    }

    fn direction_at(&self, chainage: f64) -> (f64, f64) {
        let (_, _, _, az, g) = self.evaluate(chainage);
        (az, g)
    }

    fn end_chainage(&self) -> f64 {
        DesignAxis::end_chainage(self)
    }
}
