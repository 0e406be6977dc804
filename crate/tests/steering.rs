//! Steering (issue 13, formats.md 1.1 "Steering CSV", docs/steering.md) against first
//! principles computed here: closed forms on a straight and on a circular axis, Monte Carlo
//! of the advance for σ, the exact two-arc geometry and an exact integration of the
//! correction path.

use nalgebra::{SMatrix, Vector3};
use rand::{rngs::StdRng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use shieldpose::design_axis::DesignAxis;
use shieldpose::steering::{advance, correction, prognosis, PlaneCurve, SteeringParams};

/// A LandXML axis with the given `CoordGeom` body and PVIs (`"station elevation"`).
fn xml_axis(geom: &str, pvis: &[&str]) -> DesignAxis {
    let pvis: String = pvis.iter().map(|p| format!("<PVI>{p}</PVI>")).collect();
    let text = format!(
        r#"<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
 <Units><Metric linearUnit="meter"/></Units>
 <Alignments><Alignment name="T" staStart="0" length="1">
  <CoordGeom>{geom}</CoordGeom>
  <Profile><ProfAlign name="P">{pvis}</ProfAlign></Profile>
 </Alignment></Alignments>
</LandXML>"#
    );
    DesignAxis::from_landxml(&text, "t.xml", None).expect("axis")
}

/// Along +X (north) from (0, 0), 1000 m, with grade `g`.
fn straight(g: f64) -> DesignAxis {
    xml_axis(
        r#"<Line staStart="0" length="1000"><Start>0 0</Start><End>1000 0</End></Line>"#,
        &["0 0", &format!("1000 {}", 1000.0 * g)],
    )
}

const R: f64 = 500.0;
const ARC_LEN: f64 = 400.0;

/// A right turn of radius R from (0, 0) heading +X: centre (0, R), flat profile at z = 0.
fn circle() -> DesignAxis {
    let phi = ARC_LEN / R;
    let end = [R * phi.sin(), R - R * phi.cos()];
    xml_axis(
        &format!(
            r#"<Curve rot="cw" staStart="0" length="{ARC_LEN}" radius="{R}"><Start>0 0</Start><Center>0 {R}</Center><End>{} {}</End></Curve>"#,
            end[0], end[1]
        ),
        &["0 0", &format!("{ARC_LEN} 0")],
    )
}

/// Closed-form location on [`circle`]: (chainage, hdev, vdev), metres.
fn circle_locate(q: [f64; 3]) -> (f64, f64, f64) {
    let (dx, dy) = (q[0], R - q[1]);
    let phi = dx.atan2(dy);
    (R * phi, R - dx.hypot(dy), q[2])
}

fn params(ahead: u32) -> SteeringParams {
    SteeringParams {
        ahead_rings: ahead,
        ..SteeringParams::default()
    }
}

/// A diagonal-ish covariance (m²) for the drift-free tests: 1 mm, uncorrelated.
fn d_iso() -> [[f64; 6]; 6] {
    let mut d = [[0.0; 6]; 6];
    for (i, row) in d.iter_mut().enumerate() {
        row[i] = 1e-6;
    }
    d
}

/// A correlated, full-rank covariance (m², ~1–2 mm) from a seeded random factor A (D = AAᵀ).
fn d_full() -> ([[f64; 6]; 6], SMatrix<f64, 6, 6>) {
    let mut rng = StdRng::seed_from_u64(13);
    let a = SMatrix::<f64, 6, 6>::from_fn(|_, _| {
        let z: f64 = StandardNormal.sample(&mut rng);
        z * 0.7e-3
    });
    let d = a * a.transpose();
    (
        [0, 1, 2, 3, 4, 5].map(|i| [0, 1, 2, 3, 4, 5].map(|j| d[(i, j)])),
        a,
    )
}

#[test]
fn straight_axis_parallel_offset_is_constant() {
    let axis = straight(0.0);
    let l = 7.0;
    let tail = [100.0, 0.030, 0.020];
    let head = [100.0 + l, 0.030, 0.020];
    for k in 1..=5u32 {
        let a = params(5).ahead_m(k);
        assert_eq!(a, 1.5 * f64::from(k));
        let g = prognosis(&axis, tail, head, &d_iso(), a);
        let (t, h) = (g.tail.unwrap(), g.head.unwrap());
        assert!((h.hdev_mm - 30.0).abs() < 1e-6, "{h:?}");
        assert!((t.hdev_mm - 30.0).abs() < 1e-6);
        assert!((h.vdev_mm.unwrap() - 20.0).abs() < 1e-6);
        assert!((h.chainage_m - (100.0 + l + a)).abs() < 1e-9);
        assert!((t.chainage_m - (100.0 + a)).abs() < 1e-9);
    }
}

#[test]
fn straight_axis_yaw_and_pitch_closed_form() {
    let g = 0.004; // design grade 4 ‰
    let axis = straight(g);
    let l = 6.88;
    // Yaw error 1 mm/m (tan), pitch 3 mm/m above the horizontal.
    let (yaw, pitch) = (0.001f64.atan(), 0.003f64.atan());
    let u = [
        pitch.cos() * yaw.cos(),
        pitch.cos() * yaw.sin(),
        pitch.sin(),
    ];
    let tail = [200.0, 0.030, 200.0 * g - 0.010];
    let head = [0, 1, 2].map(|i| tail[i] + l * u[i]);
    let mut last: Option<f64> = None;
    for k in 1..=5u32 {
        let a = 1.5 * f64::from(k);
        let p = prognosis(&axis, tail, head, &d_iso(), a);
        let h = p.head.unwrap();
        let t = p.tail.unwrap();
        // The head advanced along u: x = x_h + a·u_x; hdev = y; vdev = z − g·x.
        let hx = head[0] + a * u[0];
        let want_h = (head[1] + a * u[1]) * 1e3;
        let want_v = (head[2] + a * u[2] - g * hx) * 1e3;
        assert!((h.chainage_m - hx).abs() < 1e-9);
        assert!(
            (h.hdev_mm - want_h).abs() < 1e-6,
            "{} {}",
            h.hdev_mm,
            want_h
        );
        assert!((h.vdev_mm.unwrap() - want_v).abs() < 1e-6);
        let tx = tail[0] + a * u[0];
        assert!((t.chainage_m - tx).abs() < 1e-9);
        assert!((t.hdev_mm - (tail[1] + a * u[1]) * 1e3).abs() < 1e-6);
        // offset + ahead·tan(angle) to within the cos(angle) of the advance (< 1e-5 mm here).
        let tan_form = 30.0 + (l + a) * 1.0;
        assert!(
            (h.hdev_mm - tan_form).abs() < 2e-5 * (l + a),
            "{}",
            h.hdev_mm
        );
        // 1 mm/m: 1.5 mm more per ring.
        if let Some(prev) = last {
            assert!((h.hdev_mm - prev - 1.5).abs() < 1e-5);
        }
        last = Some(h.hdev_mm);
    }
}

#[test]
fn circular_axis_closed_form() {
    let axis = circle();
    let (phi1, delta, l) = (0.2f64, 0.030, 7.0);
    // Tail 30 mm inside (to the right of) the axis, the shield heading 2 mrad left of the
    // tangent, 5 mm/m up.
    let tail = [(R - delta) * phi1.sin(), R - (R - delta) * phi1.cos(), 0.01];
    let psi = phi1 - 0.002;
    let head = [
        tail[0] + l * psi.cos(),
        tail[1] + l * psi.sin(),
        tail[2] + l * 0.005,
    ];
    let n = (head[0] - tail[0])
        .hypot(head[1] - tail[1])
        .hypot(head[2] - tail[2]);
    let u = [0, 1, 2].map(|i| (head[i] - tail[i]) / n);
    for k in 1..=8u32 {
        let a = 1.5 * f64::from(k);
        let p = prognosis(&axis, tail, head, &d_iso(), a);
        for (got, from) in [(p.tail.unwrap(), tail), (p.head.unwrap(), head)] {
            let q = [0, 1, 2].map(|i| from[i] + a * u[i]);
            let (c, hd, vd) = circle_locate(q);
            assert!((got.chainage_m - c).abs() < 1e-7, "{} {c}", got.chainage_m);
            assert!(
                (got.hdev_mm - hd * 1e3).abs() < 1e-5,
                "{} {}",
                got.hdev_mm,
                hd * 1e3
            );
            assert!((got.vdev_mm.unwrap() - vd * 1e3).abs() < 1e-6);
        }
    }
    // Beyond the end of the axis: empty.
    let far = prognosis(&axis, tail, head, &d_iso(), 1000.0);
    assert!(far.head.is_none() && far.tail.is_none());
}

/// The covariance of `advance` against a central-difference Jacobian of head + a·u.
#[test]
fn advance_covariance_matches_finite_differences() {
    let (d, _) = d_full();
    let tail = [10.0, 5.0, -3.0];
    let head = [16.5, 7.2, -2.9];
    let a = 6.0;
    let adv = advance(tail, head, &d, a).unwrap();
    let f = |x: &[f64; 6]| {
        let t = Vector3::new(x[0], x[1], x[2]);
        let h = Vector3::new(x[3], x[4], x[5]);
        let u = (h - t).normalize();
        (t + a * u, h + a * u)
    };
    let x0 = [tail[0], tail[1], tail[2], head[0], head[1], head[2]];
    let mut jt = SMatrix::<f64, 3, 6>::zeros();
    let mut jh = SMatrix::<f64, 3, 6>::zeros();
    let e = 1e-6;
    for c in 0..6 {
        let (mut p, mut m) = (x0, x0);
        p[c] += e;
        m[c] -= e;
        let ((tp, hp), (tm, hm)) = (f(&p), f(&m));
        jt.set_column(c, &((tp - tm) / (2.0 * e)));
        jh.set_column(c, &((hp - hm) / (2.0 * e)));
    }
    let dm = SMatrix::<f64, 6, 6>::from_fn(|i, j| d[i][j]);
    for (j, got) in [(jt, adv.cov_tail), (jh, adv.cov_head)] {
        let want = j * dm * j.transpose();
        for r in 0..3 {
            for s in 0..3 {
                assert!(
                    (got[r][s] - want[(r, s)]).abs() < 1e-6 * want[(r, r)].abs().max(1e-12),
                    "{r}{s}: {} vs {}",
                    got[r][s],
                    want[(r, s)]
                );
            }
        }
    }
}

/// σ of the predicted deviations against a Monte Carlo of the advance located in closed form.
fn monte_carlo(
    axis: &DesignAxis,
    tail: [f64; 3],
    head: [f64; 3],
    a: f64,
    locate: impl Fn([f64; 3]) -> (f64, f64, f64),
) {
    let (d, fac) = d_full();
    let p = prognosis(axis, tail, head, &d, a);
    let (pt, ph) = (p.tail.unwrap(), p.head.unwrap());
    let mut rng = StdRng::seed_from_u64(2026);
    let n = 40_000;
    let mean = SMatrix::<f64, 6, 1>::from_column_slice(&[
        tail[0], tail[1], tail[2], head[0], head[1], head[2],
    ]);
    let mut sums = [[0.0f64; 2]; 4];
    for _ in 0..n {
        let z = SMatrix::<f64, 6, 1>::from_fn(|_, _| StandardNormal.sample(&mut rng));
        let x = mean + fac * z;
        let t = Vector3::new(x[0], x[1], x[2]);
        let h = Vector3::new(x[3], x[4], x[5]);
        let u = (h - t).normalize();
        let (_, th, tv) = locate((t + a * u).into());
        let (_, hh, hv) = locate((h + a * u).into());
        for (k, v) in [th, tv, hh, hv].into_iter().enumerate() {
            sums[k][0] += v;
            sums[k][1] += v * v;
        }
    }
    let sd = |k: usize| {
        let m = sums[k][0] / n as f64;
        ((sums[k][1] / n as f64 - m * m) * n as f64 / (n - 1) as f64).sqrt() * 1e3
    };
    // The standard error of a σ from 40 000 samples is 0.35 %: 2.5 % is > 7 of them.
    for (what, got, want) in [
        ("tail hdev", pt.sd_hdev_mm, sd(0)),
        ("tail vdev", pt.sd_vdev_mm.unwrap(), sd(1)),
        ("head hdev", ph.sd_hdev_mm, sd(2)),
        ("head vdev", ph.sd_vdev_mm.unwrap(), sd(3)),
    ] {
        assert!(
            (got - want).abs() < 0.025 * want,
            "{what}: propagated {got} mm, Monte Carlo {want} mm"
        );
    }
}

#[test]
fn sigma_against_monte_carlo_straight() {
    let g = 0.01;
    let axis = straight(g);
    let tail = [300.0, 0.02, 3.0 - 0.01];
    let head = [306.9, 0.01, 3.069 + 0.005];
    monte_carlo(&axis, tail, head, 7.5, |q| (q[0], q[1], q[2] - g * q[0]));
}

#[test]
fn sigma_against_monte_carlo_circle() {
    let axis = circle();
    let phi = 0.3f64;
    let tail = [R * phi.sin(), R - R * phi.cos(), 0.0];
    let head = [tail[0] + 7.0 * phi.cos(), tail[1] + 7.0 * phi.sin(), 0.02];
    monte_carlo(&axis, tail, head, 6.0, circle_locate);
}

/// Integrates the exact path (arc length σ, heading ψ relative to a straight axis along X) over
/// chainage x: dy/dx = tan ψ, dψ/dx = κ(x)/cos ψ; returns (y, ψ) at `rejoin`.
fn integrate(y0: f64, slope0: f64, c: &PlaneCurve) -> (f64, f64) {
    let (mut y, mut psi) = (y0, slope0.atan());
    let run = |from: f64, to: f64, k: f64, y: &mut f64, psi: &mut f64| {
        let n = 4000;
        let h = (to - from) / n as f64;
        let f = |s: [f64; 2]| [s[1].tan(), k / s[1].cos()];
        for _ in 0..n {
            let s = [*y, *psi];
            let k1 = f(s);
            let k2 = f([s[0] + 0.5 * h * k1[0], s[1] + 0.5 * h * k1[1]]);
            let k3 = f([s[0] + 0.5 * h * k2[0], s[1] + 0.5 * h * k2[1]]);
            let k4 = f([s[0] + h * k3[0], s[1] + h * k3[1]]);
            *y += h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            *psi += h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
        }
    };
    run(0.0, c.switch_m, c.kappa, &mut y, &mut psi);
    run(c.switch_m, c.rejoin_m, -c.kappa, &mut y, &mut psi);
    (y, psi)
}

fn shield_at(d0: f64, slope: f64, x: f64) -> ([f64; 3], [f64; 3]) {
    let l = 7.0;
    let dir = Vector3::new(1.0, slope, 0.0).normalize();
    let head = Vector3::new(x, d0, 0.0);
    ((head - l * dir).into(), head.into())
}

#[test]
fn correction_equals_the_analytic_two_arc_solution() {
    let axis = straight(0.0);
    let d0 = 0.030;
    let (tail, head) = shield_at(d0, 0.0, 300.0);
    // Target 10 rings = 15 m within R ≥ 500 m: the gentlest S-curve, two equal arcs.
    let p = SteeringParams {
        min_radius_m: Some(500.0),
        rejoin_rings: 10,
        ..SteeringParams::default()
    };
    let c = correction(&axis, tail, head, &p).unwrap();
    let s = 15.0;
    // Two tangent arcs of radius ρ each turning by φ: 2ρ(1 − cos φ) = d0, 2ρ sin φ = s,
    // so tan(φ/2) = d0/s.
    let phi = 2.0 * (d0 / s).atan();
    let rho = s / (2.0 * phi.sin());
    assert!(c.feasible);
    assert_eq!((c.rejoin_m, c.rejoin_rings(1.5)), (15.0, 10));
    assert!(
        (c.h.kappa + 1.0 / rho).abs() < 1e-4 / rho,
        "{} vs {}",
        c.h.kappa,
        -1.0 / rho
    );
    assert!((c.h.switch_m - s / 2.0).abs() < 1e-9);
    // Vertical: on the axis already.
    assert_eq!(c.v.unwrap().kappa, 0.0);
    // Half-way the deviation is halved; at the rejoin it is zero, tangentially.
    assert!((c.h.deviation_at(7.5) - d0 / 2.0).abs() < 1e-9);
    assert_eq!(c.h.deviation_at(15.0), 0.0);
    let (y, psi) = integrate(d0, 0.0, &c.h);
    assert!(y.abs() < 1e-5 && psi.abs() < 1e-6, "{y} {psi}");

    // Only 3 rings: the gentlest curve would need R = 169 m, so the quickest at R = 500 m.
    let p3 = SteeringParams {
        rejoin_rings: 3,
        ..p
    };
    let c = correction(&axis, tail, head, &p3).unwrap();
    assert!(!c.feasible);
    let phi = (1.0 - d0 / (2.0 * 500.0)).acos();
    let s = 2.0 * 500.0 * phi.sin();
    assert!((c.rejoin_m - s).abs() < 1e-4 * s, "{} vs {s}", c.rejoin_m);
    assert!((c.h.kappa.abs() - 1.0 / 500.0).abs() < 1e-15);
    assert_eq!(c.rejoin_rings(1.5), (s / 1.5).ceil() as u64);
}

#[test]
fn correction_reaches_the_axis_tangentially_within_the_limit() {
    let axis = straight(0.0);
    let rmin = 400.0;
    for &(d0, slope) in &[
        (0.030, 0.0),
        (-0.045, 0.0),
        (0.030, 0.004),   // heading away
        (0.030, -0.004),  // heading back
        (0.030, -0.012),  // heading back too fast: overshoots unless steered
        (-0.080, -0.006), // far and heading away
        (0.0, 0.003),     // on the axis, wrong direction
    ] {
        for rings in [3, 8, 20] {
            let (tail, head) = shield_at(d0, slope, 400.0);
            let p = SteeringParams {
                min_radius_m: Some(rmin),
                rejoin_rings: rings,
                ..SteeringParams::default()
            };
            let c = correction(&axis, tail, head, &p).unwrap();
            let what = format!("d0 {d0} slope {slope} rings {rings}");
            assert!((c.h.d0 - d0).abs() < 1e-9, "{what}");
            assert!((c.h.slope0 - slope).abs() < 1e-9, "{what}: {}", c.h.slope0);
            assert!(c.h.kappa.abs() <= 1.0 / rmin * (1.0 + 1e-12), "{what}");
            assert!(
                c.h.switch_m >= 0.0 && c.h.switch_m <= c.h.rejoin_m,
                "{what}"
            );
            if c.feasible {
                assert!(c.rejoin_m <= 1.5 * f64::from(rings) + 1e-9, "{what}");
            } else {
                assert!(c.rejoin_m > 1.5 * f64::from(rings), "{what}");
            }
            // The exact path with these arcs ends on the axis, parallel to it.
            // The small-angle model neglects terms of relative order ψ² (tan ψ vs ψ, the
            // 1/cos³ψ of the curvature): bounded by 3ψ²ₘₐₓ of the lateral travel.
            let (y, psi) = integrate(d0, slope, &c.h);
            let smax = slope.abs().max(c.h.slope_at(c.h.switch_m).abs());
            let tol = 1e-7 + 3.0 * smax * smax * (d0.abs() + smax * c.h.rejoin_m);
            assert!(
                y.abs() < tol,
                "{what}: {y} m at the rejoin (tolerance {tol})"
            );
            assert!(psi.abs() < 1e-5, "{what}: {psi} rad at the rejoin");
            // The model itself: zero deviation and slope at the rejoin, continuous there.
            let s = c.h.rejoin_m;
            assert!(c.h.deviation_at(s * (1.0 - 1e-9)).abs() < 1e-9, "{what}");
            assert!(c.h.slope_at(s * (1.0 - 1e-9)).abs() < 1e-9, "{what}");
        }
    }
}

#[test]
fn limit_is_on_the_shield_curvature_in_a_design_curve() {
    // R 500 design curve, R ≥ 250 m: the relative curvature may use 1/250 − 1/500.
    let axis = circle();
    let phi = 0.3f64;
    let delta = 0.2; // 200 mm right of the axis: cannot rejoin within 3 rings
    let tail = [(R - delta) * phi.sin(), R - (R - delta) * phi.cos(), 0.0];
    let head = [tail[0] + 7.0 * phi.cos(), tail[1] + 7.0 * phi.sin(), 0.0];
    let p = SteeringParams {
        min_radius_m: Some(250.0),
        rejoin_rings: 3,
        ..SteeringParams::default()
    };
    let c = correction(&axis, tail, head, &p).unwrap();
    assert!(!c.feasible);
    let k = 1.0 / 250.0 - 1.0 / 500.0;
    assert!(
        (c.h.kappa.abs() - k).abs() < 1e-6 * k,
        "{} vs {k}",
        c.h.kappa
    );
    // max_mm_per_m 1.5 (R 667 m) is below the design curvature (R 500): no room at all.
    let p = SteeringParams {
        max_mm_per_m: Some(1.5),
        ..p
    };
    assert!(!correction(&axis, tail, head, &p).unwrap().feasible);
}

#[test]
fn infeasible_before_the_end_of_the_axis() {
    let axis = straight(0.0);
    // 995 m of a 1000 m axis, 30 mm off: the gentlest curve within 5 rings ends at 1002.5 m.
    let (tail, head) = shield_at(0.030, 0.0, 995.0);
    let c = correction(&axis, tail, head, &SteeringParams::default()).unwrap();
    assert!(!c.feasible);
    let (tail, head) = shield_at(0.030, 0.0, 900.0);
    let c = correction(&axis, tail, head, &SteeringParams::default()).unwrap();
    assert!(c.feasible);
    // Large offset, tight limit: flagged.
    let p = SteeringParams {
        max_mm_per_m: Some(2.0),
        ..SteeringParams::default()
    };
    let (tail, head) = shield_at(0.200, 0.0, 400.0);
    let c = correction(&axis, tail, head, &p).unwrap();
    assert!(!c.feasible);
    // At the limit κ = 2e-3 1/m: S = 2√(d0/κ) = 20 m.
    assert!((c.rejoin_m - 20.0).abs() < 1e-9, "{}", c.rejoin_m);
}

#[test]
fn trend_on_a_circular_path_continues_the_circle() {
    use shieldpose::steering::{advance_on_trend, TrendPoint, TrendWindow};
    // The shield follows a right-hand circle of radius 300 m tangent to the X axis at the
    // origin: tail and head on the circle 7 m of arc apart, one cycle per 1.5 m.
    let rho = 300.0;
    let arc = 7.0;
    let on = |s: f64| [rho * (s / rho).sin(), rho - rho * (s / rho).cos(), 0.0];
    let d = d_iso();
    let mut w = TrendWindow::new(4);
    let mut trend = None;
    let mut heads = Vec::new();
    for i in 0..6 {
        let s = 1.5 * f64::from(i);
        let (tail, head) = (on(s - arc), on(s));
        // On a straight axis along X the head's chainage is its x.
        trend = w.push(TrendPoint::new(head[0], tail, head, &d));
        heads.push((s, tail, head));
        if i == 0 {
            assert!(trend.is_none(), "one cycle has no trend");
        }
    }
    let t = trend.unwrap();
    assert_eq!(t.cycles, 4);
    // dθ/dc = 1/(ρ cos θ): 1/ρ to within θ²/2 < 4e-4.
    assert!((t.kappa_h * rho - 1.0).abs() < 4e-4, "{}", t.kappa_h * rho);
    assert!(t.kappa_v.abs() < 1e-12);
    // σ(κ): equal heading variances (σ_t² + σ_h²)/chord² = 2e-6/chord² over Σ(c − c̄)².
    let window = &heads[2..];
    let c: Vec<f64> = window.iter().map(|h| h.2[0]).collect();
    let cm = c.iter().sum::<f64>() / c.len() as f64;
    let sxx: f64 = c.iter().map(|x| (x - cm) * (x - cm)).sum();
    let (s_last, tail, head) = *heads.last().unwrap();
    let chord = Vector3::from(head) - Vector3::from(tail);
    let sd_want = (2e-6 / chord.norm_squared() / sxx).sqrt();
    assert!(
        (t.sd_kappa_h - sd_want).abs() < 1e-3 * sd_want,
        "{} {sd_want}",
        t.sd_kappa_h
    );
    let u = chord.normalize();
    for a in [1.5, 4.5, 7.5] {
        let q = advance_on_trend(head, u.into(), &t, a, 0.5 * chord.norm());
        let want = on(s_last + a);
        let miss = (Vector3::from(q) - Vector3::from(want)).norm();
        assert!(
            miss < 2e-4,
            "a {a}: the trend misses the circle by {miss} m"
        );
        // Straight ahead misses it by about a(L + a)/(2ρ).
        let straight = Vector3::from(head) + a * u;
        let off = (straight - Vector3::from(want)).norm();
        assert!(
            (off - a * (arc + a) / (2.0 * rho)).abs() < 0.05 * off,
            "{off}"
        );
    }
}
