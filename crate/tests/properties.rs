//! Property tests on simulated cycles with known truth: random poses, headings in all quadrants,
//! tilts to ±5°, 2–6 prisms. Noise-free data recover the truth to 1e-9 m; results are invariant
//! to a 5e5 / 3e6 offset; redundancy numbers sum to r.
// Host only (proptest is a host dev-dependency; `wasm-pack test` builds every test target).
#![cfg(not(target_arch = "wasm32"))]

mod sim;
use nalgebra::Vector3;
use proptest::prelude::*;
use shieldpose::cycle::{solve_cycle, CycleOptions, InclinometerInput, OutlierOptions, Status};
use shieldpose::inclinometer::Model;
use shieldpose::rotation::Attitude;
use sim::*;

fn prism_set(n: usize, angles: &[f64], xs: &[f64]) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|i| {
            // Spread round the upper half of a 3 m radius shell, along the shield.
            let a = -1.3 + 2.6 * (i as f64 + angles[i]) / n as f64;
            Vector3::new(xs[i], 3.0 * a.sin(), 3.0 * a.cos())
        })
        .collect()
}

fn opts() -> CycleOptions {
    CycleOptions {
        outliers: OutlierOptions {
            exclude: false,
            ..Default::default()
        },
        ..Default::default()
    }
}

prop_compose! {
    fn arb_scene()(n in 2usize..=6,
                   angles in proptest::collection::vec(0.0f64..0.8, 6),
                   xs in proptest::collection::vec(-0.5f64..6.0, 6),
                   gamma0 in 0.0f64..std::f64::consts::TAU,
                   beta in -0.03f64..0.03,
                   wp in -0.02f64..0.02, ws in -0.02f64..0.02, theta in -0.02f64..0.02,
                   yaw in 0.0f64..std::f64::consts::TAU,
                   pitch in -5.0f64..5.0, roll in -5.0f64..5.0,
                   tx in -2000.0f64..2000.0, ty in -2000.0f64..2000.0, tz in -50.0f64..50.0,
                   model1 in proptest::bool::weighted(0.2))
                   -> Scene {
        scene(7.0, &prism_set(n, &angles, &xs), Vector3::new(100.0, -200.0, 5.0), (gamma0, beta), (wp, ws, theta),
              Attitude { yaw, pitch: pitch.to_radians(), roll: roll.to_radians() }, Vector3::new(tx, ty, tz),
              if model1 { Model::AxesParallel } else { Model::Rigorous })
    }
}

fn reading(s: &Scene) -> InclinometerInput<'static> {
    InclinometerInput::Reading {
        omega_ps_deg: s.readings_deg[0],
        omega_ss_deg: s.readings_deg[1],
        d0_rad2: d0(0.0005),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn noise_free_cycles_recover_the_truth(s in arb_scene()) {
        let sol = solve_cycle(&s.setup, &s.observations(0.001), reading(&s), &opts()).unwrap();
        let f = &sol.fusion;
        prop_assert!((f.tail - s.tail).amax() < 1e-9, "tail off by {:e}", (f.tail - s.tail).amax());
        prop_assert!((f.head - s.head).amax() < 1e-9, "head off by {:e}", (f.head - s.head).amax());
        prop_assert!((f.r - s.truth.rotation()).amax() < 1e-11);
        prop_assert!((f.attitude.pitch - s.truth.pitch).abs() < 1e-11);
        prop_assert!((f.attitude.roll - s.truth.roll).abs() < 1e-11);
        prop_assert!((f.attitude.yaw_0_360_deg() - s.truth.yaw_0_360_deg()).abs().min(360.0 - (f.attitude.yaw_0_360_deg() - s.truth.yaw_0_360_deg()).abs()) < 1e-9);
        prop_assert!(f.omega < 1e-12);
        prop_assert_eq!(sol.status, Status::Ok);
        prop_assert_eq!(f.redundancy, 3 * s.prisms.len() + 2 - 6);
    }

    #[test]
    fn prisms_alone_recover_the_truth(s in arb_scene()) {
        prop_assume!(s.prisms.len() >= 3);
        let sol = solve_cycle(&s.setup, &s.observations(0.001), InclinometerInput::Samples(&[]), &opts()).unwrap();
        prop_assert_eq!(sol.status, Status::PrismsOnly);
        prop_assert!((sol.fusion.tail - s.tail).amax() < 1e-9);
        prop_assert!((sol.fusion.head - s.head).amax() < 1e-9);
        prop_assert_eq!(sol.fusion.redundancy, 3 * s.prisms.len() - 6);
    }

    #[test]
    fn results_are_invariant_to_a_large_offset(s in arb_scene(), noise in proptest::collection::vec(-0.002f64..0.002, 18)) {
        let off = Vector3::new(5e5, 3e6, 0.0);
        let mut obs = s.observations(0.001);
        for (k, o) in obs.iter_mut().enumerate() {
            o.xyz += Vector3::new(noise[3 * k], noise[3 * k + 1], noise[3 * k + 2]);
        }
        let a = solve_cycle(&s.setup, &obs, reading(&s), &opts()).unwrap();
        let mut cal = s.cal.clone();
        cal.survey.tail += off;
        cal.survey.head += off;
        for p in &mut cal.survey.prisms { p.xyz += off; }
        let setup = shieldpose::cycle::Setup::new(&cal, s.setup.model).unwrap();
        let moved: Vec<_> = obs.iter().map(|o| shieldpose::fusion::PrismObservation { xyz: o.xyz + off, ..*o }).collect();
        let b = solve_cycle(&setup, &moved, reading(&s), &opts()).unwrap();
        prop_assert!((b.fusion.tail - off - a.fusion.tail).amax() < 1e-8);
        prop_assert!((b.fusion.head - off - a.fusion.head).amax() < 1e-8);
        prop_assert!((b.fusion.r - a.fusion.r).amax() < 1e-9);
        prop_assert!((b.fusion.sigma0_sq - a.fusion.sigma0_sq).abs() < 1e-5 * a.fusion.sigma0_sq.max(1e-3));
    }

    #[test]
    fn redundancy_numbers_sum_to_r(s in arb_scene(), noise in proptest::collection::vec(-0.002f64..0.002, 18)) {
        let mut obs = s.observations(0.001);
        for (k, o) in obs.iter_mut().enumerate() {
            o.xyz += Vector3::new(noise[3 * k], noise[3 * k + 1], noise[3 * k + 2]);
        }
        let f = solve_cycle(&s.setup, &obs, reading(&s), &opts()).unwrap().fusion;
        let sum: f64 = f.prior.iter().map(|p| p.redundancy.sum()).sum::<f64>()
            + f.prisms.iter().map(|p| p.redundancy.sum()).sum::<f64>();
        prop_assert!((sum - f.redundancy as f64).abs() < 1e-8, "sum {} r {}", sum, f.redundancy);
        for p in &f.prisms {
            prop_assert!(p.redundancy.iter().all(|&r| (-1e-12..=1.0 + 1e-12).contains(&r)));
        }
    }
}
