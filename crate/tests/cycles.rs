//! The rules of formats.md "Solving a cycle" on simulated cycles with known truth.

mod sim;
use nalgebra::Vector3;
use rand::{rngs::StdRng, Rng, SeedableRng};
use rand_distr::{Distribution, Normal};
use shieldpose::cycle::{solve_cycle, CycleOptions, InclinometerInput, OutlierOptions, Status};
use shieldpose::error::CoreError;
use shieldpose::inclinometer::Model;
use shieldpose::rotation::Attitude;
use sim::*;

fn four_prism_scene() -> Scene {
    let mut p = three_prisms();
    p.push(Vector3::new(1.5, 0.1, 2.9));
    scene(
        6.9,
        &p,
        Vector3::new(28176.8, 23355.4, -8.7),
        (1.5747, 0.001),
        (
            0.1f64.to_radians(),
            0.1f64.to_radians(),
            0.1f64.to_radians(),
        ),
        Attitude {
            yaw: 1.58,
            pitch: 0.0098,
            roll: 0.0087,
        },
        Vector3::new(28176.9, 23357.5, -8.65),
        Model::Rigorous,
    )
}

fn noisy(s: &Scene, seed: u64) -> Vec<shieldpose::fusion::PrismObservation> {
    let mut rng = StdRng::seed_from_u64(seed);
    let n = Normal::new(0.0, 0.001).unwrap();
    let mut obs = s.observations(0.001);
    for o in &mut obs {
        o.xyz += Vector3::new(n.sample(&mut rng), n.sample(&mut rng), n.sample(&mut rng));
    }
    obs
}

fn reading(s: &Scene) -> InclinometerInput<'static> {
    InclinometerInput::Reading {
        omega_ps_deg: s.readings_deg[0],
        omega_ss_deg: s.readings_deg[1],
        d0_rad2: d0(0.0005),
    }
}

#[test]
fn critical_value_for_alpha_0_001() {
    assert!((OutlierOptions::default().critical_value() - 3.290_526_731_491_926).abs() < 1e-12);
}

#[test]
fn a_blunder_is_excluded_and_the_right_prism_named() {
    let s = four_prism_scene();
    let mut obs = noisy(&s, 7);
    obs[2].xyz.y += 0.120;
    let sol = solve_cycle(&s.setup, &obs, reading(&s), &CycleOptions::default()).unwrap();
    assert_eq!(sol.status, Status::PrismExcluded);
    assert_eq!(sol.excluded.len(), 1);
    assert_eq!(sol.excluded[0].0, 2);
    // Residual = adjusted - observed: about minus the blunder.
    assert!(
        (sol.excluded[0].1.y + 0.120).abs() < 0.006,
        "{:?}",
        sol.excluded[0].1
    );
    assert_eq!(sol.fusion.prisms.len(), 3);
    assert!((sol.fusion.tail - s.tail).amax() < 0.005);
    assert!(sol.fusion.prisms.iter().all(|p| p.index != 2));

    // Without exclusion the same cycle is "ok" with flagged observations, the largest |w| on P3.y.
    let keep = CycleOptions {
        outliers: OutlierOptions {
            exclude: false,
            ..Default::default()
        },
        ..Default::default()
    };
    let sol = solve_cycle(&s.setup, &obs, reading(&s), &keep).unwrap();
    assert_eq!(sol.status, Status::Ok);
    assert!(sol.flagged >= 1);
    let (worst, _) = sol
        .fusion
        .prisms
        .iter()
        .flat_map(|p| {
            p.w.iter()
                .enumerate()
                .map(move |(k, w)| ((p.index, k), w.abs()))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert_eq!(worst, (2, 1));
}

#[test]
fn no_exclusion_below_the_minimum_number_of_prisms() {
    let s = four_prism_scene();
    let mut obs = noisy(&s, 11);
    obs.truncate(2);
    obs[1].xyz.z += 0.2;
    let sol = solve_cycle(&s.setup, &obs, reading(&s), &CycleOptions::default()).unwrap();
    assert_eq!(
        sol.status,
        Status::Ok,
        "two prisms are the minimum with the inclinometer"
    );
    assert!(sol.excluded.is_empty());
    assert!(sol.flagged > 0);
}

#[test]
fn missing_inclinometer_gives_prisms_only_or_an_error() {
    let s = four_prism_scene();
    let obs = noisy(&s, 3);
    let few = [[0.56, 0.5]; 4];
    let sol = solve_cycle(
        &s.setup,
        &obs[..3],
        InclinometerInput::Samples(&few),
        &CycleOptions::default(),
    )
    .unwrap();
    assert_eq!(sol.status, Status::PrismsOnly);
    assert!(sol.inclinometer.is_none());
    assert!(matches!(
        sol.inclinometer_unusable,
        Some(CoreError::DegenerateSamples(_))
    ));
    assert_eq!(sol.fusion.redundancy, 3);
    assert!((sol.fusion.tail - s.tail).amax() < 0.01);
    let err = solve_cycle(
        &s.setup,
        &obs[..2],
        InclinometerInput::Samples(&[]),
        &CycleOptions::default(),
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .starts_with("2 prism(s) and no usable inclinometer samples"),
        "{err}"
    );
    let err = solve_cycle(&s.setup, &obs[..1], reading(&s), &CycleOptions::default()).unwrap_err();
    assert_eq!(
        err,
        CoreError::TooFewPrisms {
            found: 1,
            needed: 2
        }
    );
}

#[test]
fn raw_samples_with_spikes_solve_close_to_the_truth() {
    let s = four_prism_scene();
    let mut rng = StdRng::seed_from_u64(5);
    let n = Normal::new(0.0, 0.005).unwrap();
    let samples: Vec<[f64; 2]> = (0..100)
        .map(|i| {
            let spike = if i % 10 == 3 {
                0.005 * rng.random_range(10.0..50.0)
            } else {
                0.0
            };
            [
                s.readings_deg[0] + n.sample(&mut rng) + spike,
                s.readings_deg[1] + n.sample(&mut rng) - spike,
            ]
        })
        .collect();
    let sol = solve_cycle(
        &s.setup,
        &noisy(&s, 9),
        InclinometerInput::Samples(&samples),
        &CycleOptions::default(),
    )
    .unwrap();
    assert_eq!(sol.status, Status::Ok);
    let r = sol.inclinometer.as_ref().unwrap().robust.as_ref().unwrap();
    assert!(
        r.n_rejected >= 10,
        "all spikes rejected, got {}",
        r.n_rejected
    );
    let sd = |i: usize| sol.fusion.d_tail_head[(i, i)].sqrt();
    for i in 0..3 {
        assert!((sol.fusion.tail[i] - s.tail[i]).abs() < 4.0 * sd(i));
        assert!((sol.fusion.head[i] - s.head[i]).abs() < 4.0 * sd(3 + i));
    }
}

/// Issue 8: one prism at x = 0 (a 28 km blunder) makes Gauss–Newton fail from its start
/// values; the cycle still goes through the exclusion and names that prism, with and without
/// the inclinometer.
#[test]
fn a_blunder_too_large_for_the_start_values_is_excluded() {
    let s = four_prism_scene();
    for with_incl in [true, false] {
        for k in 0..4 {
            let mut obs = s.observations(0.001);
            obs[k].xyz.x = 0.0;
            let incl = if with_incl {
                reading(&s)
            } else {
                InclinometerInput::Samples(&[])
            };
            let sol = solve_cycle(&s.setup, &obs, incl, &CycleOptions::default())
                .unwrap_or_else(|e| panic!("prism {k}, inclinometer {with_incl}: {e}"));
            assert_eq!(sol.status, Status::PrismExcluded, "prism {k}");
            assert_eq!(sol.excluded.len(), 1, "prism {k}");
            assert_eq!(sol.excluded[0].0, k);
            // Noise-free: the rest gives the truth.
            assert!((sol.fusion.tail - s.tail).amax() < 1e-9, "prism {k}");
            assert!((sol.fusion.head - s.head).amax() < 1e-9, "prism {k}");
            // Its residual is the blunder, about +28 km in x.
            assert!((sol.excluded[0].1.x - s.prisms[k].x).abs() < 1e-6);
        }
    }
}
