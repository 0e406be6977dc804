//! Projection of a 3-D point onto an axis (alignment + profile): chainage, deviations and their
//! gradients for σ propagation.

use super::alignment::{frame, Alignment};
use super::profile::Profile;

/// A point projected onto the design axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisPoint {
    /// Station of the closest point in plan, metres.
    pub chainage: f64,
    /// Signed plan distance, positive to the right looking towards increasing chainage, m.
    pub hdev_m: f64,
    /// Z minus the profile elevation at the chainage, m.
    pub vdev_m: f64,
    /// ∂hdev/∂(x, y, z).
    pub grad_hdev: [f64; 3],
    /// ∂vdev/∂(x, y, z).
    pub grad_vdev: [f64; 3],
}

/// Gradient of the horizontal deviation: the right normal (−sin az, cos az, 0).
pub fn hdev_gradient(azimuth: f64) -> [f64; 3] {
    let (_, n) = frame(azimuth);
    [n[0], n[1], 0.0]
}

/// Gradient of the vertical deviation: (0, 0, 1) − g·t / (1 − k·h), with t the plan tangent,
/// g the grade, k the signed curvature (positive right) and h the hdev.
pub fn vdev_gradient(azimuth: f64, grade: f64, curvature: f64, hdev: f64) -> [f64; 3] {
    let (t, _) = frame(azimuth);
    let f = grade / (1.0 - curvature * hdev);
    [-f * t[0], -f * t[1], 1.0]
}

/// Projects `p` = (x, y, z) onto the alignment and profile. `None` when the closest plan point
/// is an end of the axis (the point is outside it).
pub fn project(alignment: &Alignment, profile: &Profile, p: [f64; 3]) -> Option<AxisPoint> {
    let foot = alignment.closest([p[0], p[1]])?;
    let (z, g) = profile.at(foot.point.station);
    Some(AxisPoint {
        chainage: foot.point.station,
        hdev_m: foot.offset,
        vdev_m: p[2] - z,
        grad_hdev: hdev_gradient(foot.point.azimuth),
        grad_vdev: vdev_gradient(foot.point.azimuth, g, foot.point.curvature, foot.offset),
    })
}
