//! Prism covariance D2 (model.md §4): isotropic, or propagated from the total station's polar
//! measurement `Q = S + D (sin z cos a, sin z sin a, cos z)` with independent angle and distance
//! errors (`sigma_D = a mm + b ppm · D`). When the log gave the polar observations themselves
//! (formats.md "Import mapping"), they are propagated directly through the reduction's Jacobian
//! ([`PrismPrecision::covariance_of`]) instead of being re-derived from the coordinates.

use crate::error::CoreError;
#[allow(unused_imports)]
use crate::fm::Libm;
use crate::polar::PolarObservation;
use nalgebra::{Matrix3, Vector3};

/// Arc-seconds to radians.
const ARCSEC: f64 = std::f64::consts::PI / (180.0 * 3600.0);

/// The total station's precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PrismPrecision {
    /// The same sigma (m) for each coordinate.
    Isotropic { sigma_m: f64 },
    /// Polar: direction sigmas (arc-seconds) and distance sigma `sigma_d_mm + sigma_d_ppm · D`.
    Polar {
        sigma_hz_arcsec: f64,
        sigma_v_arcsec: f64,
        sigma_d_mm: f64,
        sigma_d_ppm: f64,
    },
}

impl PrismPrecision {
    /// The covariance of a point reduced from the polar observation `o` (Hz, V, slope
    /// distance): `J diag(σHz², σV², σd²) Jᵀ` with `J` of [`PolarObservation::jacobian`] and
    /// `σd = a mm + b ppm · sd`; isotropic precision is the same as for coordinates.
    pub fn covariance_of(&self, o: &PolarObservation) -> Result<Matrix3<f64>, CoreError> {
        match *self {
            PrismPrecision::Isotropic { .. } => self.covariance(&Vector3::zeros(), None),
            PrismPrecision::Polar {
                sigma_hz_arcsec,
                sigma_v_arcsec,
                sigma_d_mm,
                sigma_d_ppm,
            } => {
                let sd = sigma_d_mm * 1e-3 + sigma_d_ppm * 1e-6 * o.slope_m;
                let (sh, sv) = (sigma_hz_arcsec * ARCSEC, sigma_v_arcsec * ARCSEC);
                if !(sh > 0.0 && sv > 0.0 && sd > 0.0 && sh.is_finite() && sv.is_finite()) {
                    return Err(CoreError::InvalidInput("polar sigmas must be > 0".into()));
                }
                let j = o.jacobian();
                let var = Matrix3::from_diagonal(&Vector3::new(sh * sh, sv * sv, sd * sd));
                Ok(j * var * j.transpose())
            }
        }
    }

    /// The 3×3 covariance (m²) of a prism at `prism`, measured from `station` (needed for polar).
    pub fn covariance(
        &self,
        prism: &Vector3<f64>,
        station: Option<&Vector3<f64>>,
    ) -> Result<Matrix3<f64>, CoreError> {
        match *self {
            PrismPrecision::Isotropic { sigma_m } => {
                if !(sigma_m.is_finite() && sigma_m > 0.0) {
                    return Err(CoreError::InvalidInput(format!(
                        "total_station.sigma_mm must be > 0 (got {} mm)",
                        sigma_m * 1e3
                    )));
                }
                Ok(Matrix3::identity() * (sigma_m * sigma_m))
            }
            PrismPrecision::Polar {
                sigma_hz_arcsec,
                sigma_v_arcsec,
                sigma_d_mm,
                sigma_d_ppm,
            } => {
                let s = station.ok_or_else(|| {
                    CoreError::InvalidInput("polar precision needs the station position".into())
                })?;
                let d = prism - s;
                let dist = d.norm();
                if !(dist > 1e-3) {
                    return Err(CoreError::InvalidInput(
                        "prism at the station: polar precision undefined".into(),
                    ));
                }
                let a = d.y.l_atan2(d.x);
                let z = (d.z / dist).clamp(-1.0, 1.0).l_acos();
                let (sa, ca) = a.l_sin_cos();
                let (sz, cz) = z.l_sin_cos();
                // Columns: d/da, d/dz, d/dD of S + D (sin z cos a, sin z sin a, cos z).
                let j = Matrix3::new(
                    -dist * sz * sa,
                    dist * cz * ca,
                    sz * ca,
                    dist * sz * ca,
                    dist * cz * sa,
                    sz * sa,
                    0.0,
                    -dist * sz,
                    cz,
                );
                let sd = sigma_d_mm * 1e-3 + sigma_d_ppm * 1e-6 * dist;
                let (sh, sv) = (sigma_hz_arcsec * ARCSEC, sigma_v_arcsec * ARCSEC);
                let var = Matrix3::from_diagonal(&Vector3::new(sh * sh, sv * sv, sd * sd));
                if !var.iter().all(|v| v.is_finite()) || sh <= 0.0 || sv <= 0.0 || sd <= 0.0 {
                    return Err(CoreError::InvalidInput("polar sigmas must be > 0".into()));
                }
                Ok(j * var * j.transpose())
            }
        }
    }
}
