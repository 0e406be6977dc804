//! Criterion benchmarks of the core: robust estimate of 100 samples, fusion with 3 prisms, and
//! a whole cycle (100 samples + 3 prisms, default options). Inputs are the paper's geometry.

use criterion::{criterion_group, criterion_main, Criterion};
use shieldpose::cycle::{solve_cycle, CycleOptions, InclinometerInput};
use shieldpose::fusion::{self, PrismObservation};
use shieldpose::robust::{robust_estimate, RobustOptions};
use shieldpose::single_cycle::CycleInputJson;
use std::hint::black_box;

const V6: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/vectors/fusion_v6_E_3prisms_samples.json"
));

fn inputs() -> (
    shieldpose::cycle::Setup,
    Vec<PrismObservation>,
    Vec<[f64; 2]>,
) {
    let input: CycleInputJson = serde_json::from_str(V6).unwrap();
    let setup = shieldpose::cycle::Setup::new(
        &input.calibration.to_calibration(),
        shieldpose::inclinometer::Model::Rigorous,
    )
    .unwrap();
    let obs = input
        .construction
        .prisms
        .iter()
        .map(|p| PrismObservation {
            index: setup.frame.prism_index(&p.name).unwrap(),
            xyz: nalgebra::Vector3::from(p.xyz_m),
            cov: nalgebra::Matrix3::identity() * 1e-6,
        })
        .collect();
    let samples = match input.construction.inclinometer {
        Some(shieldpose::single_cycle::InclinometerJson::Samples { samples_deg, .. }) => {
            samples_deg
        }
        _ => unreachable!("v6 carries samples"),
    };
    assert_eq!(samples.len(), 100);
    (setup, obs, samples)
}

fn benches(c: &mut Criterion) {
    let (setup, obs, samples) = inputs();
    let opts = CycleOptions::default();
    c.bench_function("robust estimate, 100 samples", |b| {
        b.iter(|| robust_estimate(black_box(&samples), None, &RobustOptions::default()).unwrap())
    });
    let est = shieldpose::cycle::estimate_samples(&samples, &opts).unwrap();
    c.bench_function("fusion, 3 prisms", |b| {
        b.iter(|| {
            fusion::solve(
                &setup.frame,
                &setup.mounting,
                black_box(&obs),
                Some(&est.prior),
            )
            .unwrap()
        })
    });
    c.bench_function("whole cycle, 100 samples + 3 prisms", |b| {
        b.iter(|| {
            solve_cycle(
                &setup,
                black_box(&obs),
                InclinometerInput::Samples(black_box(&samples)),
                &opts,
            )
            .unwrap()
        })
    });
}

criterion_group!(core, benches);
criterion_main!(core);
