//! Frames and rotations (model.md "Conventions").
//!
//! Elementary rotations `Rx`, `Ry`, `Rz` as the paper defines them, their derivatives, and the
//! reporting decomposition `R = Rz(yaw) Ry(-pitch) Rx(roll)` of any shield -> project rotation.
//! The project frame is X north, Y east, Z up; every frame is used with that handedness and no
//! reflection is ever introduced.

#[allow(unused_imports)]
use crate::fm::Libm;
use nalgebra::Matrix3;

/// `Rx(a) = [[1,0,0],[0,c,-s],[0,s,c]]`.
pub fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.l_sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// `Ry(b) = [[c,0,s],[0,1,0],[-s,0,c]]` (the paper prints `Ry(-b)`).
pub fn ry(b: f64) -> Matrix3<f64> {
    let (s, c) = b.l_sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// `Rz(g) = [[c,-s,0],[s,c,0],[0,0,1]]`.
pub fn rz(g: f64) -> Matrix3<f64> {
    let (s, c) = g.l_sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `d Rx(a) / da`.
pub fn drx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.l_sin_cos();
    Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s)
}

/// `d Ry(b) / db`.
pub fn dry(b: f64) -> Matrix3<f64> {
    let (s, c) = b.l_sin_cos();
    Matrix3::new(-s, 0.0, c, 0.0, 0.0, 0.0, -c, 0.0, -s)
}

/// `d Rz(g) / dg`.
pub fn drz(g: f64) -> Matrix3<f64> {
    let (s, c) = g.l_sin_cos();
    Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0)
}

/// Yaw, pitch and roll of a shield -> project (or level) rotation, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attitude {
    /// Azimuth of the shield axis from north towards east, `atan2` range `(-π, π]`
    /// (files print it in `[0°, 360°)`, see [`Attitude::yaw_0_360_deg`]).
    pub yaw: f64,
    /// Head up positive.
    pub pitch: f64,
    /// Right side up positive.
    pub roll: f64,
}

impl Attitude {
    /// Decomposes `R = Rz(yaw) Ry(-pitch) Rx(roll)`: `pitch = asin R[2][0]`,
    /// `roll = atan2(R[2][1], R[2][2])`, `yaw = atan2(R[1][0], R[0][0])`.
    pub fn from_rotation(r: &Matrix3<f64>) -> Self {
        let pitch = r[(2, 0)].clamp(-1.0, 1.0).l_asin();
        let roll = r[(2, 1)].l_atan2(r[(2, 2)]);
        let yaw = r[(1, 0)].l_atan2(r[(0, 0)]);
        Attitude { yaw, pitch, roll }
    }

    /// Yaw in degrees in `[0, 360)`, as the results files print it.
    pub fn yaw_0_360_deg(&self) -> f64 {
        let d = self.yaw.to_degrees().rem_euclid(360.0);
        if d >= 360.0 {
            0.0
        } else {
            d
        }
    }

    /// The rotation `Rz(yaw) Ry(-pitch) Rx(roll)`.
    pub fn rotation(&self) -> Matrix3<f64> {
        rz(self.yaw) * ry(-self.pitch) * rx(self.roll)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fd(f: impl Fn(f64) -> Matrix3<f64>, x: f64) -> Matrix3<f64> {
        let h = 1e-6;
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for &x in &[-2.5, -0.3, 0.0, 0.7, 3.0] {
            assert!((drx(x) - fd(rx, x)).amax() < 1e-9);
            assert!((dry(x) - fd(ry, x)).amax() < 1e-9);
            assert!((drz(x) - fd(rz, x)).amax() < 1e-9);
        }
    }

    #[test]
    fn decomposition_round_trips_in_all_quadrants() {
        for &yaw in &[0.1, 1.7, 3.3, 5.9] {
            let a = Attitude {
                yaw,
                pitch: 0.05,
                roll: -0.08,
            };
            let b = Attitude::from_rotation(&a.rotation());
            assert!((a.yaw_0_360_deg() - b.yaw_0_360_deg()).abs() < 1e-12);
            assert!((0.0..360.0).contains(&b.yaw_0_360_deg()));
            assert!((a.pitch - b.pitch).abs() < 1e-14);
            assert!((a.roll - b.roll).abs() < 1e-14);
        }
    }

    #[test]
    fn rotations_are_proper() {
        let r = rz(0.4) * ry(-0.2) * rx(0.3);
        assert!((r.determinant() - 1.0).abs() < 1e-14);
        assert!((r.transpose() * r - Matrix3::identity()).amax() < 1e-15);
    }
}
