//! Projection of a 3-D point onto an axis (alignment + profile): chainage, deviations and their
//! gradients for σ propagation.

use super::alignment::{frame, Alignment};
use super::profile::Profile;
use super::stations::StationEquations;

/// A point projected onto the design axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisPoint {
    /// Design station of the closest point in plan, metres.
    pub chainage: f64,
    /// Signed plan distance, positive to the right looking towards increasing chainage, m.
    pub hdev_m: f64,
    /// Z minus the profile elevation at the chainage, m; `None` where the chainage lies
    /// outside the profile (or the axis has none).
    pub vdev_m: Option<f64>,
    /// ∂hdev/∂(x, y, z).
    pub grad_hdev: [f64; 3],
    /// ∂vdev/∂(x, y, z) (`None` with `vdev_m`).
    pub grad_vdev: Option<[f64; 3]>,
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

/// Projects `p` = (x, y, z) onto the alignment and profile (no station equation). `None` when
/// the closest plan point is an end of the axis (the point is outside it).
pub fn project(alignment: &Alignment, profile: Option<&Profile>, p: [f64; 3]) -> Option<AxisPoint> {
    project_with(alignment, &StationEquations::default(), profile, p)
}

/// [`project`] with station equations: the chainage is the design station, at which the
/// profile (in design stations) is read.
pub fn project_with(
    alignment: &Alignment,
    stations: &StationEquations,
    profile: Option<&Profile>,
    p: [f64; 3],
) -> Option<AxisPoint> {
    let foot = alignment.closest([p[0], p[1]])?;
    let chainage = stations.design(foot.point.station);
    let vert = profile
        .filter(|pr| pr.covers(chainage))
        .map(|pr| pr.at(chainage));
    Some(AxisPoint {
        chainage,
        hdev_m: foot.offset,
        vdev_m: vert.map(|(z, _)| p[2] - z),
        grad_hdev: hdev_gradient(foot.point.azimuth),
        grad_vdev: vert
            .map(|(_, g)| vdev_gradient(foot.point.azimuth, g, foot.point.curvature, foot.offset)),
    })
}
