//! The paper's case study against the numbers model.md §5 gives (independently reproduced):
//! model 1 within 0.6 mm of Table 4, model 2 exact to the readings' rounding, the Fig. 5 ranges,
//! and the calibration of the default robust covariance (Monte Carlo).

#[path = "../examples/support/paper_cases.rs"]
mod paper_cases;
use paper_cases::*;
use shieldpose::inclinometer::Model;

const ROWS: [(usize, usize); 4] = [(0, 2), (1, 2), (0, 3), (1, 3)];

#[test]
fn model_1_reproduces_table_4() {
    let mut sq = 0.0;
    for (k, (g, n)) in ROWS.iter().enumerate() {
        let ours = table45_row(Model::AxesParallel, *g, *n);
        for (a, b) in ours.iter().zip(&TABLE4[k]) {
            assert!((a - b).abs() < 0.6, "row {k}: {ours:?} vs {:?}", TABLE4[k]);
            sq += (a - b).powi(2);
        }
    }
    let rms = (sq / 24.0).sqrt();
    assert!(rms < 0.25, "RMS {rms} mm (model.md: 0.22 mm)");
}

#[test]
fn model_2_is_exact_to_the_rounding_of_the_readings() {
    for (g, n) in ROWS {
        let ours = table45_row(Model::Rigorous, g, n);
        assert!(ours.iter().all(|d| d.abs() < 0.002), "{ours:?} mm");
    }
}

#[test]
fn fig5_ranges_match() {
    let expect = [
        (0.3, (-0.3088, -0.2877), (-0.3174, -0.2964)),
        (0.9, (-0.9171, -0.8528), (-0.9619, -0.8986)),
    ];
    for (d, b, a) in expect {
        let (gb, ga) = fig5_ranges(d);
        for (x, y) in [(gb.0, b.0), (gb.1, b.1), (ga.0, a.0), (ga.1, a.1)] {
            assert!((x - y).abs() < 6e-5, "delta {d}: {x} vs {y}");
        }
    }
}

#[test]
fn default_covariance_is_calibrated_and_eq_11_over_covers() {
    for spikes in [0.0, 0.15] {
        let c = coverage(1500, 100, spikes, 7);
        assert!(
            (0.93..=0.97).contains(&c.m_sandwich.0),
            "m-sandwich coverage {}",
            c.m_sandwich.0
        );
        assert!(
            (0.85..1.15).contains(&c.m_sandwich.1),
            "m-sandwich variance ratio {}",
            c.m_sandwich.1
        );
        assert!(c.paper.0 > 0.99, "eq. 11 coverage {}", c.paper.0);
        assert!(c.paper.1 > 2.5, "eq. 11 variance ratio {}", c.paper.1);
    }
}

#[test]
fn table_1_experiment_is_unbiased_to_a_tenth_of_sigma() {
    let n = 200;
    let m: [f64; 2] = (0..n).map(table1_draw).fold([0.0, 0.0], |a, d| {
        [a[0] + d[0] / n as f64, a[1] + d[1] / n as f64]
    });
    // 3σ errors on 5 of 100 pairs shift the mean by at most 5·0.015/100 = 0.00075°; the
    // robust estimate must stay well inside σ/√n·3 + that bound.
    assert!(m[0].abs() < 0.0005 && m[1].abs() < 0.0005, "{m:?}");
}
