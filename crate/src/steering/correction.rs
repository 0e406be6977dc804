//! The correction curve: from the head's current deviation and direction back onto the design
//! axis, tangentially (deviation and its slope zero at the rejoin point), horizontal and
//! vertical separately (`docs/steering.md`).
//!
//! Model: in each plane the deviation d(s) along the axis obeys d'' = κ(s), κ the shield path's
//! curvature relative to the axis (small angles: the shield's direction differs from the
//! axis's by ~1e-2 rad at most, so the neglected terms are ~1e-4 relative). The curve of least
//! steering effort that rejoins within a distance S — the smallest peak |κ| — is two arcs of
//! opposite curvature, +κ over [0, x] and −κ over [x, S] (bang-bang: a one-switch control is
//! optimal for the double integrator). Its curvature solves
//!   κ²S² + κ(4d₀ + 2d₀'S) − d₀'² = 0
//! (the root of larger magnitude: the other one puts the switch outside [0, S]), and the switch
//! is at x = (S − d₀'/κ)/2. Where even the least curvature exceeds the limit, the curve is the
//! quickest one at the limit |κ| = k instead: S = (−σd₀' + √(2d₀'² − 4σk d₀))/k for the arc
//! sign σ that gives the shortest valid S (the time-optimal control), and it is flagged as not
//! rejoining within the target.

use super::{SteeringAxis, SteeringParams};

/// One plane's correction: two arcs, +`kappa` up to `switch_m`, −`kappa` up to `rejoin_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneCurve {
    /// Deviation at the start, m.
    pub d0: f64,
    /// Slope of the deviation at the start (d deviation / d chainage).
    pub slope0: f64,
    /// Curvature of the first arc relative to the axis, 1/m (the second has the opposite sign).
    pub kappa: f64,
    /// Distance of the switch between the arcs from the start, m.
    pub switch_m: f64,
    /// Distance to the rejoin point, m.
    pub rejoin_m: f64,
}

impl PlaneCurve {
    fn straight(d0: f64, slope0: f64) -> Self {
        PlaneCurve {
            d0,
            slope0,
            kappa: 0.0,
            switch_m: 0.0,
            rejoin_m: 0.0,
        }
    }

    /// The curve of smallest peak curvature that rejoins at distance `s` (> 0).
    pub fn gentlest(d0: f64, slope0: f64, s: f64) -> Self {
        if d0 == 0.0 && slope0 == 0.0 {
            return Self::straight(d0, slope0);
        }
        let b = 4.0 * d0 + 2.0 * slope0 * s;
        let disc = (b * b + 4.0 * s * s * slope0 * slope0).sqrt();
        let q = -(b + if b >= 0.0 { disc } else { -disc }) / 2.0;
        let kappa = q / (s * s);
        let switch_m = if kappa == 0.0 {
            0.5 * s
        } else {
            (0.5 * (s - slope0 / kappa)).clamp(0.0, s)
        };
        PlaneCurve {
            d0,
            slope0,
            kappa,
            switch_m,
            rejoin_m: s,
        }
    }

    /// The curve that rejoins soonest with |curvature| = `k` (> 0).
    pub fn quickest(d0: f64, slope0: f64, k: f64) -> Self {
        if d0 == 0.0 && slope0 == 0.0 {
            return Self::straight(d0, slope0);
        }
        let mut best: Option<PlaneCurve> = None;
        for sigma in [1.0, -1.0] {
            let disc = 2.0 * slope0 * slope0 - 4.0 * sigma * k * d0;
            if disc < 0.0 {
                continue;
            }
            let root = disc.sqrt();
            let x = (root - 2.0 * sigma * slope0) / (2.0 * k);
            // Round-off tolerance on the switch position.
            if x < -1e-12 * (1.0 + root / k) {
                continue;
            }
            let s = (root - sigma * slope0) / k;
            if best.is_none_or(|b| s < b.rejoin_m) {
                best = Some(PlaneCurve {
                    d0,
                    slope0,
                    kappa: sigma * k,
                    switch_m: x.clamp(0.0, s),
                    rejoin_m: s,
                });
            }
        }
        // One of the two signs is always valid (the switching-curve rule); the fallback is
        // only for non-finite input.
        best.unwrap_or_else(|| Self::gentlest(d0, slope0, 1.0))
    }

    /// The curvature relative to the axis at distance `s` (0 after the rejoin point).
    pub fn curvature_at(&self, s: f64) -> f64 {
        if s < 0.0 || s >= self.rejoin_m {
            0.0
        } else if s < self.switch_m {
            self.kappa
        } else {
            -self.kappa
        }
    }

    /// The slope of the deviation at distance `s`.
    pub fn slope_at(&self, s: f64) -> f64 {
        if s >= self.rejoin_m {
            return 0.0;
        }
        let s = s.max(0.0);
        let x = self.switch_m;
        if s <= x {
            self.slope0 + self.kappa * s
        } else {
            self.slope0 + self.kappa * x - self.kappa * (s - x)
        }
    }

    /// The deviation at distance `s` along the curve (0 after the rejoin point), m.
    pub fn deviation_at(&self, s: f64) -> f64 {
        if s >= self.rejoin_m && self.rejoin_m > 0.0 {
            return 0.0;
        }
        let s = s.max(0.0);
        let x = self.switch_m;
        let k = self.kappa;
        if s <= x {
            self.d0 + self.slope0 * s + 0.5 * k * s * s
        } else {
            let dx = self.d0 + self.slope0 * x + 0.5 * k * x * x;
            let vx = self.slope0 + k * x;
            let r = s - x;
            dx + vx * r - 0.5 * k * r * r
        }
    }

    /// The mean relative curvature over [s0, s1] (the slope change over the distance), 1/m.
    pub fn mean_curvature(&self, s0: f64, s1: f64) -> f64 {
        if s1 > s0 {
            (self.slope_at(s1) - self.slope_at(s0)) / (s1 - s0)
        } else {
            self.curvature_at(s0)
        }
    }
}

/// The plane's curve for a target distance and a limit `k` on the relative curvature (`None`:
/// no limit): the gentlest one rejoining at the target if it is within the limit, else the
/// quickest one at the limit. The flag says whether it rejoins within the target and limit.
pub fn plan(d0: f64, slope0: f64, target_m: f64, k: Option<f64>) -> (PlaneCurve, bool) {
    let g = PlaneCurve::gentlest(d0, slope0, target_m);
    match k {
        None => (g, true),
        Some(k) if g.kappa.abs() <= k * (1.0 + 1e-12) => (g, true),
        Some(k) if k > 0.0 => (PlaneCurve::quickest(d0, slope0, k), false),
        Some(_) => (g, false),
    }
}

/// A cycle's correction curve from its head.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// Chainage of the head, m.
    pub head_chainage_m: f64,
    /// Horizontal: deviation positive to the right, curvature positive turning right.
    pub h: PlaneCurve,
    /// Vertical: deviation positive up, curvature positive turning up; `None` without profile.
    pub v: Option<PlaneCurve>,
    /// The larger of the planes' rejoin distances, m.
    pub rejoin_m: f64,
    /// Both planes rejoin within `steering.rejoin_rings` within the limits, before the end of
    /// the axis.
    pub feasible: bool,
}

impl Correction {
    /// Rings to the rejoin point (rounded up).
    pub fn rejoin_rings(&self, ring_length_m: f64) -> u64 {
        let r = self.rejoin_m / ring_length_m;
        (r - 1e-9).ceil().max(0.0) as u64
    }
}

/// Half the base of the slope's central difference, m.
const SLOPE_STEP_M: f64 = 0.5;

/// The correction curve of a cycle from its head (m) and direction u = (head − tail)/L on
/// `axis`, within `params`' limits. The limit applies to the shield's own curvature: the
/// relative curvature may use what the design curvature at the head leaves,
/// k = κ_max − |κ_design|. `None` when the head is outside the axis or the shield does not
/// advance along it.
pub fn correction(
    axis: &dyn SteeringAxis,
    tail: [f64; 3],
    head: [f64; 3],
    params: &SteeringParams,
) -> Option<Correction> {
    let d = [head[0] - tail[0], head[1] - tail[1], head[2] - tail[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if !(l > 0.0 && l.is_finite()) {
        return None;
    }
    let u = d.map(|c| c / l);
    let at = |s: f64| axis.locate([0, 1, 2].map(|i| head[i] + s * u[i]));
    let here = at(0.0)?;
    // Central difference where both ends are on the axis, else one-sided.
    let (a, b) = match (at(-SLOPE_STEP_M), at(SLOPE_STEP_M)) {
        (Some(a), Some(b)) => (a, b),
        (None, Some(b)) => (here, b),
        (Some(a), None) => (a, here),
        (None, None) => return None,
    };
    let dc = b.chainage - a.chainage;
    if !(dc > 1e-9) {
        return None;
    }
    let slope_h = (b.hdev_m - a.hdev_m) / dc;
    let kmax = params.max_curvature();
    let (kh, kv) = axis.curvature_at(here.chainage);
    let target = params.rejoin_target_m();
    let (h, ok_h) = plan(here.hdev_m, slope_h, target, kmax.map(|k| k - kh.abs()));
    let v = match (here.vdev_m, a.vdev_m, b.vdev_m) {
        (Some(v0), Some(va), Some(vb)) => {
            Some(plan(v0, (vb - va) / dc, target, kmax.map(|k| k - kv.abs())))
        }
        _ => None,
    };
    let rejoin_m = v.map_or(h.rejoin_m, |(v, _)| v.rejoin_m.max(h.rejoin_m));
    let within_axis = here.chainage + rejoin_m <= axis.end_chainage();
    Some(Correction {
        head_chainage_m: here.chainage,
        h,
        v: v.map(|(v, _)| v),
        rejoin_m,
        feasible: ok_h && v.is_none_or(|(_, ok)| ok) && within_axis,
    })
}
