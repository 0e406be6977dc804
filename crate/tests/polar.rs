//! The polar prism covariance against the matrix the oracle wrote into the v2 vector.

mod common;
use common::*;
use nalgebra::Vector3;
use shieldpose::prism_covariance::PrismPrecision;

#[test]
fn polar_d2_matches_vector() {
    let v = load("vectors/fusion_v2_SE_2prisms_bigoffset_polar.json");
    let d2 = &v["construction"]["D2"];
    let prec = PrismPrecision::Polar {
        sigma_hz_arcsec: f(&d2["sigma_hz_arcsec"]),
        sigma_v_arcsec: f(&d2["sigma_v_arcsec"]),
        sigma_d_mm: f(&d2["sigma_d_mm"]),
        sigma_d_ppm: f(&d2["sigma_d_ppm"]),
    };
    let s: [f64; 3] = serde_json::from_value(d2["station_m"].clone()).unwrap();
    for (k, p) in v["construction"]["prisms"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
    {
        let q: [f64; 3] = serde_json::from_value(p["xyz_m"].clone()).unwrap();
        let c = prec
            .covariance(&Vector3::from(q), Some(&Vector3::from(s)))
            .unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let want = f(&d2["matrix_m2"][3 * k + i][3 * k + j]);
                let scale = (f(&d2["matrix_m2"][3 * k + i][3 * k + i])
                    * f(&d2["matrix_m2"][3 * k + j][3 * k + j]))
                .sqrt();
                close(&format!("D2[{k}][{i}][{j}]"), c[(i, j)], want, 1e-8 * scale);
            }
        }
    }
    assert!(PrismPrecision::Isotropic { sigma_m: 0.0 }
        .covariance(&Vector3::zeros(), None)
        .is_err());
    assert!(prec.covariance(&Vector3::zeros(), None).is_err());
}
