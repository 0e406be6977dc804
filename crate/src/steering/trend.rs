//! The optional trend (`steering.trend_cycles`, `docs/steering.md` "Trend"): the shield's current
//! curvature from the change of its direction over the last N cycles, and the prognosis that
//! continues on that curve instead of straight ahead.
//!
//! Per cycle the shield direction d = head − tail gives the plan heading θ = atan2(d_y, d_x)
//! and the grade angle φ = atan2(d_z, |d_xy|), with a-priori variances gᵀ C_d g from the
//! cycle's covariance (C_d = C_hh + C_tt − C_ht − C_th). The curvatures κ_h = dθ/dc and
//! κ_v = dφ/dc (c the head's chainage) are the weighted least-squares slopes over the window,
//! var(κ) = 1 / Σ wᵢ (cᵢ − c̄_w)², wᵢ = 1/var(θᵢ) (resp. φᵢ).
//!
//! The advance keeps the no-trend plan distance σ = a·cos φ_u and turns at the constant rates:
//! plan position along the chord σ·sinc(κ_hσ/2) at θ₀ + κ_hσ/2, height ∫₀^σ tan(φ₀ + κ_v s) ds.
//! The shield's direction u is its chord, the path's tangent at its middle, so the head starts
//! turned by κ·L/2 (θ₀ = θ_u + κ_h·L/2, likewise φ₀). With κ = 0 it is exactly the no-trend
//! advance. σ of the trend's deviations: the no-trend σ and σ(κ)·(L/2·σ + σ²/2) in quadrature.

use crate::fm::Libm;

/// One cycle in the trend window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrendPoint {
    /// Head chainage, m.
    pub chainage_m: f64,
    /// Plan heading (rad, from +X towards +Y) and grade angle (rad).
    pub heading: f64,
    pub grade: f64,
    /// Their a-priori variances, rad².
    pub var_heading: f64,
    pub var_grade: f64,
}

impl TrendPoint {
    /// From a cycle's tail, head (m) and 6×6 covariance of (tail, head), m².
    pub fn new(chainage_m: f64, tail: [f64; 3], head: [f64; 3], d: &[[f64; 6]; 6]) -> Self {
        let v = [head[0] - tail[0], head[1] - tail[1], head[2] - tail[2]];
        let rho2 = v[0] * v[0] + v[1] * v[1];
        let rho = rho2.sqrt();
        let l2 = rho2 + v[2] * v[2];
        let mut c = [[0.0; 3]; 3];
        for (i, row) in c.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = d[3 + i][3 + j] + d[i][j] - d[3 + i][j] - d[i][3 + j];
            }
        }
        let q = |g: [f64; 3]| {
            let mut s = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    s += g[i] * c[i][j] * g[j];
                }
            }
            s.max(0.0)
        };
        let g_heading = [-v[1] / rho2, v[0] / rho2, 0.0];
        let g_grade = [
            -v[2] * v[0] / (rho * l2),
            -v[2] * v[1] / (rho * l2),
            rho / l2,
        ];
        TrendPoint {
            chainage_m,
            heading: v[1].l_atan2(v[0]),
            grade: v[2].l_atan2(rho),
            var_heading: q(g_heading),
            var_grade: q(g_grade),
        }
    }
}

/// The estimated curvatures (rad per metre of chainage) and their σ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trend {
    /// Plan: positive turning right (heading increasing).
    pub kappa_h: f64,
    /// Vertical: positive turning up.
    pub kappa_v: f64,
    pub sd_kappa_h: f64,
    pub sd_kappa_v: f64,
    /// Cycles in the window.
    pub cycles: usize,
}

/// Smallest chainage span of a window, m: a shield standing still (ring building) gives no
/// curvature.
pub const MIN_SPAN_M: f64 = 0.5;

fn slope(c: &[f64], y: &[f64], var: &[f64]) -> Option<(f64, f64)> {
    let w: Vec<f64> = var.iter().map(|v| 1.0 / v.max(1e-30)).collect();
    let sw: f64 = w.iter().sum();
    let cm = c.iter().zip(&w).map(|(c, w)| c * w).sum::<f64>() / sw;
    let ym = y.iter().zip(&w).map(|(y, w)| y * w).sum::<f64>() / sw;
    let mut sxx = 0.0;
    let mut sxy = 0.0;
    for i in 0..c.len() {
        sxx += w[i] * (c[i] - cm) * (c[i] - cm);
        sxy += w[i] * (c[i] - cm) * (y[i] - ym);
    }
    (sxx > 0.0).then(|| (sxy / sxx, (1.0 / sxx).sqrt()))
}

/// The trend of a window (oldest first, the current cycle last). `None` with fewer than two
/// cycles or a chainage span below [`MIN_SPAN_M`].
pub fn estimate(window: &[TrendPoint]) -> Option<Trend> {
    let last = window.last()?;
    if window.len() < 2 {
        return None;
    }
    let (lo, hi) = window
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.chainage_m), b.max(p.chainage_m))
        });
    if !(hi - lo >= MIN_SPAN_M) {
        return None;
    }
    let c: Vec<f64> = window.iter().map(|p| p.chainage_m).collect();
    // Headings unwrapped around the current one.
    let unwrap = |a: f64| {
        let mut d = a - last.heading;
        while d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        }
        while d < -std::f64::consts::PI {
            d += std::f64::consts::TAU;
        }
        d
    };
    let th: Vec<f64> = window.iter().map(|p| unwrap(p.heading)).collect();
    let ph: Vec<f64> = window.iter().map(|p| p.grade).collect();
    let vh: Vec<f64> = window.iter().map(|p| p.var_heading).collect();
    let vv: Vec<f64> = window.iter().map(|p| p.var_grade).collect();
    let (kappa_h, sd_kappa_h) = slope(&c, &th, &vh)?;
    let (kappa_v, sd_kappa_v) = slope(&c, &ph, &vv)?;
    Some(Trend {
        kappa_h,
        kappa_v,
        sd_kappa_h,
        sd_kappa_v,
        cycles: window.len(),
    })
}

/// The last N cycles' [`TrendPoint`]s, oldest first.
#[derive(Debug, Clone, Default)]
pub struct TrendWindow {
    n: usize,
    points: std::collections::VecDeque<TrendPoint>,
}

impl TrendWindow {
    /// A window of `n` cycles (the current one included).
    pub fn new(n: usize) -> Self {
        TrendWindow {
            n,
            points: std::collections::VecDeque::with_capacity(n + 1),
        }
    }

    /// Adds the current cycle and gives the trend of the window.
    pub fn push(&mut self, p: TrendPoint) -> Option<Trend> {
        self.points.push_back(p);
        while self.points.len() > self.n {
            self.points.pop_front();
        }
        estimate(self.points.make_contiguous())
    }
}

/// `p` advanced by `a` (the no-trend distance along the shield) on the trend's curve. `u`
/// (unit) is the shield's direction, the chord from tail to head: on a curve it is the path's
/// tangent at the shield's middle, so a point `lead_m` ahead of the middle (L/2 for the head,
/// −L/2 for the tail) starts turned by κ·lead (a rigid shield whose tail and head follow the
/// same curve).
pub fn advance_on_trend(p: [f64; 3], u: [f64; 3], t: &Trend, a: f64, lead_m: f64) -> [f64; 3] {
    let rho = u[0].hypot(u[1]);
    let phi_u = u[2].l_atan2(rho);
    let theta0 = u[1].l_atan2(u[0]) + t.kappa_h * lead_m * phi_u.l_cos();
    let phi0 = phi_u + t.kappa_v * lead_m * phi_u.l_cos();
    let s = a * phi_u.l_cos();
    let half = 0.5 * t.kappa_h * s;
    let sinc = if half.abs() < 1e-8 {
        1.0 - half * half / 6.0
    } else {
        half.l_sin() / half
    };
    let chord = s * sinc;
    let dir = theta0 + half;
    // ∫₀ˢ tan(φ₀ + κ_v x) dx by Simpson's rule (φ stays within a few degrees: exact to 1e-12 m).
    let n = 16;
    let h = s / n as f64;
    let f = |x: f64| (phi0 + t.kappa_v * x).l_tan();
    let mut z = f(0.0) + f(s);
    for i in 1..n {
        z += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
    }
    z *= h / 3.0;
    [
        p[0] + chord * dir.l_cos(),
        p[1] + chord * dir.l_sin(),
        p[2] + z,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_trend_is_the_straight_advance() {
        let t = Trend {
            kappa_h: 0.0,
            kappa_v: 0.0,
            sd_kappa_h: 0.0,
            sd_kappa_v: 0.0,
            cycles: 3,
        };
        let u = {
            let v = [0.8f64, 0.59, 0.01];
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            v.map(|x| x / n)
        };
        let q = advance_on_trend([1.0, 2.0, 3.0], u, &t, 7.5, 3.4);
        for i in 0..3 {
            assert!(
                (q[i] - ([1.0, 2.0, 3.0][i] + 7.5 * u[i])).abs() < 1e-12,
                "{q:?}"
            );
        }
    }
}
