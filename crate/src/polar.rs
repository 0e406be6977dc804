//! Polar total-station observations to project coordinates (formats.md "Import mapping",
//! polar observations): grid azimuth `az = Hz + orientation`, a face-II zenith angle
//! `V > 180°` read as `V' = 360° − V`, `Hz' = Hz + 180°`, and
//!
//! ```text
//! d_h = sd · sin V · scale_factor
//! x   = x_s + d_h cos az
//! y   = y_s + d_h sin az
//! z   = z_s + instrument_height + sd cos V + (1 − k) d_h² / (2 R) − target_height
//! ```
//!
//! with R = 6 371 000 m and k = `refraction_k` (no curvature and refraction term when `None`).
//! The reduced observation is kept with the point so that the polar precision is propagated
//! from these very observations ([`crate::prism_covariance`]).

#[allow(unused_imports)]
use crate::fm::Libm;
use nalgebra::Vector3;

/// The Earth radius of the curvature term, m.
pub const EARTH_RADIUS_M: f64 = 6_371_000.0;

/// The instrument setup of a polar log (project `total_station`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarSetup {
    /// Grid azimuth of the Hz zero direction, degrees.
    pub orientation_deg: f64,
    pub instrument_height_m: f64,
    pub target_height_m: f64,
    /// `None`: no curvature and refraction term.
    pub refraction_k: Option<f64>,
    pub scale_factor: f64,
}

/// One reduced observation: face I, azimuth and zenith angle in radians, slope distance in m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarObservation {
    pub azimuth_rad: f64,
    pub zenith_rad: f64,
    pub slope_m: f64,
    pub scale_factor: f64,
    /// `(1 − k) / (2 R)`, 0 without the term.
    pub curvature: f64,
}

impl PolarSetup {
    /// Reduces `hz`, `v` (degrees) and `sd` (m) to face I with the grid azimuth.
    pub fn observation(&self, hz_deg: f64, v_deg: f64, sd_m: f64) -> PolarObservation {
        let (hz, v) = if v_deg > 180.0 {
            (hz_deg + 180.0, 360.0 - v_deg)
        } else {
            (hz_deg, v_deg)
        };
        PolarObservation {
            azimuth_rad: (hz + self.orientation_deg).to_radians(),
            zenith_rad: v.to_radians(),
            slope_m: sd_m,
            scale_factor: self.scale_factor,
            curvature: self
                .refraction_k
                .map_or(0.0, |k| (1.0 - k) / (2.0 * EARTH_RADIUS_M)),
        }
    }

    /// The target's coordinates seen from `station` (the mark).
    pub fn coordinates(&self, station: &Vector3<f64>, o: &PolarObservation) -> Vector3<f64> {
        let (sv, cv) = o.zenith_rad.l_sin_cos();
        let (sa, ca) = o.azimuth_rad.l_sin_cos();
        let dh = o.slope_m * sv * o.scale_factor;
        Vector3::new(
            station.x + dh * ca,
            station.y + dh * sa,
            station.z + self.instrument_height_m + o.slope_m * cv + o.curvature * dh * dh
                - self.target_height_m,
        )
    }
}

impl PolarObservation {
    /// ∂(x, y, z)/∂(azimuth, zenith, slope distance) of the reduction above: the columns are
    /// the derivatives by the three observations.
    pub fn jacobian(&self) -> nalgebra::Matrix3<f64> {
        let (sv, cv) = self.zenith_rad.l_sin_cos();
        let (sa, ca) = self.azimuth_rad.l_sin_cos();
        let (d, s) = (self.slope_m, self.scale_factor);
        let dh = d * sv * s;
        let c2 = 2.0 * self.curvature * dh;
        nalgebra::Matrix3::new(
            -dh * sa,
            d * cv * s * ca,
            sv * s * ca,
            dh * ca,
            d * cv * s * sa,
            sv * s * sa,
            0.0,
            -d * sv + c2 * d * cv * s,
            cv + c2 * sv * s,
        )
    }
}
