//! Horizontal alignment: a chain of lines, circular arcs and clothoid spirals.
//!
//! Plan coordinates follow the survey convention: X = north, Y = east. The azimuth is measured
//! from +X towards +Y (clockwise seen from above), in radians. Curvature is signed, positive for
//! a right turn (azimuth increasing with station). Every element has a curvature that is linear
//! in its length parameter, so one formula (heading `az0 + k0 s + (k1 - k0) s² / 2L`) covers
//! lines, arcs and spirals from any radius to any other.

use super::bounds::{Bound, BoundTree};
#[allow(unused_imports)]
use crate::fm::Libm;
use std::f64::consts::TAU;
use std::sync::OnceLock;
use thiserror::Error;

/// Invalid alignment geometry.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AlignmentError {
    /// The alignment has no element.
    #[error("the alignment has no element")]
    Empty,
    /// An element length is zero, negative or not finite.
    #[error("element {index}: length {length} must be positive and finite")]
    BadLength { index: usize, length: f64 },
    /// A coordinate, azimuth, curvature or station is not finite.
    #[error("element {index}: non-finite {what}")]
    NonFinite { index: usize, what: &'static str },
    /// A radius below [`MIN_RADIUS_M`] (curvature above 1/m).
    #[error("element {index}: radius {radius_m} m is below 1 m")]
    RadiusTooSmall { index: usize, radius_m: f64 },
    /// An element turning by more than a full circle.
    #[error("element {index}: turns by {turn_deg:.1}°, more than a full circle")]
    TooMuchTurning { index: usize, turn_deg: f64 },
}

/// Smallest accepted radius, metres (formats.md 1.1 "Design axis"): with it and
/// [`MAX_TURN_RAD`], every element needs a bounded number of integration panels and samples.
pub const MIN_RADIUS_M: f64 = 1.0;

/// Largest total heading change of one element, radians (a full circle; a little slack for
/// rounding in the file).
pub const MAX_TURN_RAD: f64 = TAU * (1.0 + 1e-9);

/// Heading change per Gauss–Legendre panel, radians.
const PANEL_TURN_RAD: f64 = 0.25;

/// Panels at most for one evaluation: a full circle needs 26; positions far beyond an element's
/// end (the continued formula) are evaluated with this many at most.
const MAX_PANELS: usize = 64;

/// Kind of a horizontal element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementKind {
    /// Straight line.
    Line,
    /// Circular arc.
    Arc,
    /// Clothoid spiral (curvature linear in length).
    Spiral,
}

/// One horizontal element, located by its start point and start azimuth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// Line, arc or spiral.
    pub kind: ElementKind,
    /// Start point (X north, Y east), metres.
    pub start: [f64; 2],
    /// Azimuth at the start, radians.
    pub azimuth: f64,
    /// Length along the element, metres.
    pub length: f64,
    /// Signed curvature at the start (1/m, positive to the right).
    pub k_start: f64,
    /// Signed curvature at the end (1/m, positive to the right).
    pub k_end: f64,
}

/// Signed curvature of a radius: `1/radius` for a right turn, `-1/radius` for a left turn,
/// 0 for an infinite radius.
pub fn curvature(radius: f64, right: bool) -> f64 {
    if radius.is_infinite() {
        0.0
    } else if right {
        1.0 / radius
    } else {
        -1.0 / radius
    }
}

/// Normalises an angle to [0, 2π).
pub fn normalize_azimuth(a: f64) -> f64 {
    let r = a.rem_euclid(TAU);
    if r >= TAU {
        0.0
    } else {
        r
    }
}

/// Gauss–Legendre nodes and weights on [-1, 1] (10 points), computed once.
fn gauss_legendre() -> &'static [(f64, f64); 10] {
    static GL: OnceLock<[(f64, f64); 10]> = OnceLock::new();
    GL.get_or_init(|| {
        const N: usize = 10;
        let mut out = [(0.0, 0.0); N];
        for (i, slot) in out.iter_mut().enumerate() {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (N as f64 + 0.5)).l_cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for n in 2..=N {
                    let p2 = ((2 * n - 1) as f64 * x * p1 - (n - 1) as f64 * p0) / n as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = N as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            *slot = (x, 2.0 / ((1.0 - x * x) * dp * dp));
        }
        out
    })
}

/// sin(x)/x, accurate near 0.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        x.l_sin() / x
    }
}

impl Element {
    /// A straight line.
    pub fn line(start: [f64; 2], azimuth: f64, length: f64) -> Self {
        Element {
            kind: ElementKind::Line,
            start,
            azimuth,
            length,
            k_start: 0.0,
            k_end: 0.0,
        }
    }

    /// A circular arc of signed curvature `k` (positive to the right).
    pub fn arc(start: [f64; 2], azimuth: f64, length: f64, k: f64) -> Self {
        Element {
            kind: ElementKind::Arc,
            start,
            azimuth,
            length,
            k_start: k,
            k_end: k,
        }
    }

    /// A clothoid from signed curvature `k_start` to `k_end` (0 = infinite radius).
    pub fn spiral(start: [f64; 2], azimuth: f64, length: f64, k_start: f64, k_end: f64) -> Self {
        Element {
            kind: ElementKind::Spiral,
            start,
            azimuth,
            length,
            k_start,
            k_end,
        }
    }

    /// Rate of change of curvature, 1/m².
    fn dk(&self) -> f64 {
        match self.kind {
            ElementKind::Spiral => (self.k_end - self.k_start) / self.length,
            _ => 0.0,
        }
    }

    /// Azimuth (unnormalised) at distance `s` from the element start.
    pub fn azimuth_at(&self, s: f64) -> f64 {
        self.azimuth + self.k_start * s + 0.5 * self.dk() * s * s
    }

    /// Signed curvature at distance `s` from the element start.
    pub fn curvature_at(&self, s: f64) -> f64 {
        self.k_start + self.dk() * s
    }

    /// Plan position at distance `s` from the element start (the formula continues past the
    /// ends).
    pub fn position(&self, s: f64) -> [f64; 2] {
        let [dx, dy] = self.offset(s);
        [self.start[0] + dx, self.start[1] + dy]
    }

    /// Position relative to the start point (keeps full precision far from the origin).
    pub fn offset(&self, s: f64) -> [f64; 2] {
        match self.kind {
            ElementKind::Line => [s * self.azimuth.l_cos(), s * self.azimuth.l_sin()],
            ElementKind::Arc => {
                let half = 0.5 * self.k_start * s;
                let chord = s * sinc(half);
                let dir = self.azimuth + half;
                [chord * dir.l_cos(), chord * dir.l_sin()]
            }
            ElementKind::Spiral => {
                let (dx, dy) = self.integrate_heading(s);
                [dx, dy]
            }
        }
    }

    /// ∫₀ˢ (cos az, sin az) du by Gauss–Legendre on panels of at most 0.25 rad heading change
    /// (10 nodes per panel: the truncation error is far below 1e-12 m). The panel count is
    /// bounded by the turning over [0, s] (≤ 2π on the element, so ≤ 26) and by `MAX_PANELS`.
    fn integrate_heading(&self, s: f64) -> (f64, f64) {
        if s == 0.0 {
            return (0.0, 0.0);
        }
        let kmax = self.k_start.abs().max(self.curvature_at(s).abs());
        let turn = kmax * s.abs();
        let panels = ((turn / PANEL_TURN_RAD).ceil() as usize).clamp(1, MAX_PANELS);
        let h = s / panels as f64;
        let gl = gauss_legendre();
        let (mut sx, mut sy) = (0.0, 0.0);
        for p in 0..panels {
            let mid = (p as f64 + 0.5) * h;
            let (mut px, mut py) = (0.0, 0.0);
            for &(x, w) in gl.iter() {
                let a = self.azimuth_at(mid + 0.5 * h * x);
                px += w * a.l_cos();
                py += w * a.l_sin();
            }
            sx += 0.5 * h * px;
            sy += 0.5 * h * py;
        }
        (sx, sy)
    }

    /// Total absolute heading change along the element (bound), radians.
    pub fn turn(&self) -> f64 {
        let (a, b) = (self.k_start, self.k_end);
        if a * b >= 0.0 {
            0.5 * (a.abs() + b.abs()) * self.length
        } else {
            0.5 * (a * a + b * b) / (a - b).abs() * self.length
        }
    }
}

/// A point of the alignment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanPoint {
    /// Station, metres.
    pub station: f64,
    /// X (north), metres.
    pub x: f64,
    /// Y (east), metres.
    pub y: f64,
    /// Azimuth in [0, 2π), radians.
    pub azimuth: f64,
    /// Signed curvature, 1/m (positive to the right).
    pub curvature: f64,
}

/// Closest plan point of the alignment to a given point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanFoot {
    /// The foot point on the axis.
    pub point: PlanPoint,
    /// Signed plan offset of the given point, positive to the right, metres.
    pub offset: f64,
}

/// A horizontal alignment: elements chained from a start station.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    sta_start: f64,
    elements: Vec<Element>,
    /// Distance along the alignment at each element start (plus the total at the end).
    offsets: Vec<f64>,
    /// Bounding circles over ranges of consecutive elements (see [`BoundTree`]).
    tree: BoundTree,
    /// Per element, the offsets of the samples of [`closest_on_element`]: they do not depend
    /// on the point located, so they are computed once.
    samples: Vec<Vec<[f64; 2]>>,
}

/// Builds an alignment element by element, each one starting where the previous one ends
/// with the same azimuth.
#[derive(Debug, Clone)]
pub struct AlignmentBuilder {
    sta_start: f64,
    point: [f64; 2],
    azimuth: f64,
    elements: Vec<Element>,
}

impl AlignmentBuilder {
    /// Starts at `start` with the given azimuth (radians) and station.
    pub fn new(sta_start: f64, start: [f64; 2], azimuth: f64) -> Self {
        AlignmentBuilder {
            sta_start,
            point: start,
            azimuth,
            elements: Vec::new(),
        }
    }

    /// Where the next element would start, and its azimuth.
    pub fn current(&self) -> ([f64; 2], f64) {
        (self.point, self.azimuth)
    }

    /// Appends an element given its shape; returns it as placed.
    pub fn push(&mut self, kind: ElementKind, length: f64, k_start: f64, k_end: f64) -> Element {
        let e = match kind {
            ElementKind::Line => Element::line(self.point, self.azimuth, length),
            ElementKind::Arc => Element::arc(self.point, self.azimuth, length, k_start),
            ElementKind::Spiral => {
                Element::spiral(self.point, self.azimuth, length, k_start, k_end)
            }
        };
        self.point = e.position(length);
        self.azimuth = e.azimuth_at(length);
        self.elements.push(e);
        e
    }

    /// Appends a line.
    pub fn line(mut self, length: f64) -> Self {
        self.push(ElementKind::Line, length, 0.0, 0.0);
        self
    }

    /// Appends an arc of signed curvature `k`.
    pub fn arc(mut self, length: f64, k: f64) -> Self {
        self.push(ElementKind::Arc, length, k, k);
        self
    }

    /// Appends a spiral from curvature `k_start` to `k_end`.
    pub fn spiral(mut self, length: f64, k_start: f64, k_end: f64) -> Self {
        self.push(ElementKind::Spiral, length, k_start, k_end);
        self
    }

    /// Finishes the alignment.
    pub fn build(self) -> Result<Alignment, AlignmentError> {
        Alignment::new(self.sta_start, self.elements)
    }
}

impl Alignment {
    /// An alignment from placed elements (not checked for continuity).
    pub fn new(sta_start: f64, elements: Vec<Element>) -> Result<Self, AlignmentError> {
        if elements.is_empty() {
            return Err(AlignmentError::Empty);
        }
        if !sta_start.is_finite() {
            return Err(AlignmentError::NonFinite {
                index: 0,
                what: "station",
            });
        }
        let mut offsets = Vec::with_capacity(elements.len() + 1);
        let mut total = 0.0;
        for (index, e) in elements.iter().enumerate() {
            if !(e.length.is_finite() && e.length > 0.0) {
                return Err(AlignmentError::BadLength {
                    index,
                    length: e.length,
                });
            }
            if !(e.start[0].is_finite() && e.start[1].is_finite()) {
                return Err(AlignmentError::NonFinite {
                    index,
                    what: "start point",
                });
            }
            if !e.azimuth.is_finite() {
                return Err(AlignmentError::NonFinite {
                    index,
                    what: "azimuth",
                });
            }
            if !(e.k_start.is_finite() && e.k_end.is_finite()) {
                return Err(AlignmentError::NonFinite {
                    index,
                    what: "curvature",
                });
            }
            let k = e.k_start.abs().max(e.k_end.abs());
            if k > 1.0 / MIN_RADIUS_M {
                return Err(AlignmentError::RadiusTooSmall {
                    index,
                    radius_m: 1.0 / k,
                });
            }
            if e.turn() > MAX_TURN_RAD {
                return Err(AlignmentError::TooMuchTurning {
                    index,
                    turn_deg: e.turn().to_degrees(),
                });
            }
            offsets.push(total);
            total += e.length;
        }
        offsets.push(total);
        let leaves: Vec<Bound> = elements
            .iter()
            .map(|e| {
                (
                    e.position(0.5 * e.length),
                    0.5 * e.length * (1.0 + 1e-12) + 1e-9,
                )
            })
            .collect();
        let samples = elements.iter().map(element_samples).collect();
        Ok(Alignment {
            sta_start,
            elements,
            offsets,
            tree: BoundTree::new(&leaves),
            samples,
        })
    }

    /// The elements in order.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// Station of the start.
    pub fn start_station(&self) -> f64 {
        self.sta_start
    }

    /// Station of the end.
    pub fn end_station(&self) -> f64 {
        self.sta_start + self.length()
    }

    /// Total length, metres.
    pub fn length(&self) -> f64 {
        self.offsets[self.elements.len()]
    }

    /// Station at the start of element `i`.
    pub fn element_station(&self, i: usize) -> f64 {
        self.sta_start + self.offsets[i]
    }

    /// Index of the element holding distance `d` from the start, and the local distance.
    fn locate(&self, d: f64) -> (usize, f64) {
        let n = self.elements.len();
        let i = match self.offsets[..n].binary_search_by(|o| o.total_cmp(&d)) {
            Ok(i) => i,
            Err(0) => 0,
            Err(i) => i - 1,
        };
        (i, d - self.offsets[i])
    }

    /// Point at a station. Beyond the ends the first/last element's formula is continued.
    pub fn point_at(&self, station: f64) -> PlanPoint {
        let (i, s) = self.locate(station - self.sta_start);
        self.point_on(i, s)
    }

    fn point_on(&self, i: usize, s: f64) -> PlanPoint {
        let e = &self.elements[i];
        let [x, y] = e.position(s);
        PlanPoint {
            station: self.sta_start + self.offsets[i] + s,
            x,
            y,
            azimuth: normalize_azimuth(e.azimuth_at(s)),
            curvature: e.curvature_at(s),
        }
    }

    /// The element nearest to `p` by best-first search of the bounding-circle tree: (distance,
    /// element, distance along it) and the number of tree nodes opened.
    fn nearest_element(&self, p: [f64; 2]) -> (Option<(f64, usize, f64)>, usize) {
        use std::cmp::Reverse;
        use std::collections::BinaryHeap;
        #[derive(PartialEq)]
        struct Key(f64);
        impl Eq for Key {}
        impl PartialOrd for Key {
            fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Key {
            fn cmp(&self, o: &Self) -> std::cmp::Ordering {
                self.0.total_cmp(&o.0)
            }
        }
        let root = self.tree.nodes.len() - 1;
        let mut heap = BinaryHeap::new();
        heap.push(Reverse((Key(self.tree.lower(root, p)), root)));
        let mut best: Option<(f64, usize, f64)> = None;
        let mut opened = 0;
        while let Some(Reverse((Key(bound), k))) = heap.pop() {
            if let Some((bd, _, _)) = best {
                if bound > bd + 1e-9 {
                    break;
                }
            }
            opened += 1;
            let (_, lo, _, children) = self.tree.nodes[k];
            match children {
                None => {
                    let (s, d) = closest_on_element(&self.elements[lo], &self.samples[lo], p);
                    let better = best.is_none_or(|(bd, bi, _)| d < bd || (d == bd && lo < bi));
                    if better {
                        best = Some((d, lo, s));
                    }
                }
                Some((a, b)) => {
                    for c in [a, b] {
                        heap.push(Reverse((Key(self.tree.lower(c, p)), c)));
                    }
                }
            }
        }
        (best, opened)
    }

    /// Closest point in plan. `None` when the closest point is an end of the alignment with
    /// the perpendicular foot beyond it (the point lies outside the axis).
    ///
    /// Best-first search of the bounding-circle tree: nodes are opened in the order of their
    /// distance lower bound until that bound exceeds the best distance found; each element
    /// visited costs a bounded number of samples and Newton steps ([`closest_on_element`]).
    /// Where the foot is an interior joint with a change of direction (a kink), the offset is
    /// the distance to the joint, on the side of the bisector of the two normals.
    pub fn closest(&self, p: [f64; 2]) -> Option<PlanFoot> {
        let (best, _) = self.nearest_element(p);
        let (_, mut i, mut s) = best?;
        let last = self.elements.len() - 1;
        // A foot at a joint is taken on the later element (its start), so that a kink is seen
        // from both sides.
        if i < last && s >= self.elements[i].length {
            i += 1;
            s = 0.0;
        }
        let pt = self.point_on(i, s);
        let (t, n) = frame(pt.azimuth);
        let e = &self.elements[i];
        let q = e.offset(s);
        let (dx, dy) = ((p[0] - e.start[0]) - q[0], (p[1] - e.start[1]) - q[1]);
        let along = dx * t[0] + dy * t[1];
        if (i == 0 && s <= 0.0 && along < -1e-9) || (i == last && s >= e.length && along > 1e-9) {
            return None;
        }
        let mut offset = dx * n[0] + dy * n[1];
        if i > 0 && s <= 0.0 {
            // At the joint with the element before: a kink when the directions differ.
            let prev = &self.elements[i - 1];
            let az_in = prev.azimuth_at(prev.length);
            let (t0, n0) = frame(az_in);
            let along_in = dx * t0[0] + dy * t0[1];
            if along < -1e-9 || along_in > 1e-9 {
                let side = dx * (n0[0] + n[0]) + dy * (n0[1] + n[1]);
                let dist = dx.l_hypot(dy);
                offset = if side < 0.0 { -dist } else { dist };
            }
        }
        Some(PlanFoot { point: pt, offset })
    }
}

/// Unit tangent (cos az, sin az) and right normal (−sin az, cos az).
pub fn frame(az: f64) -> ([f64; 2], [f64; 2]) {
    let (s, c) = az.l_sin_cos();
    ([c, s], [-s, c])
}

/// Along-tangent component of (position − p), whose zero is a foot of the perpendicular, and
/// the squared distance.
fn foot_fn(e: &Element, s: f64, p: [f64; 2]) -> (f64, f64, f64) {
    let q = e.offset(s);
    let (t, n) = frame(e.azimuth_at(s));
    let (dx, dy) = ((e.start[0] - p[0]) + q[0], (e.start[1] - p[1]) + q[1]);
    let g = dx * t[0] + dy * t[1];
    let h = -(dx * n[0] + dy * n[1]);
    // d g / d s = 1 - k h
    let dg = 1.0 - e.curvature_at(s) * h;
    (g, dg, dx * dx + dy * dy)
}

/// The offsets of the `n + 1` samples of `e` that [`closest_on_element`] starts from, `n` one
/// per 0.1 rad of turning (2 to 64: the turning is at most a full circle, `MAX_TURN_RAD`).
fn element_samples(e: &Element) -> Vec<[f64; 2]> {
    let n = ((e.turn() / 0.1).ceil() as usize).clamp(2, 64);
    let step = e.length / n as f64;
    (0..=n).map(|j| e.offset(j as f64 * step)).collect()
}

/// Distance along `e` of its point closest to `p`, and that distance; `samples`: the
/// element's [`element_samples`].
fn closest_on_element(e: &Element, samples: &[[f64; 2]], p: [f64; 2]) -> (f64, f64) {
    let n = samples.len() - 1;
    let step = e.length / n as f64;
    let mut jbest = 0;
    let mut fbest = f64::INFINITY;
    let (bx, by) = (e.start[0] - p[0], e.start[1] - p[1]);
    for (j, q) in samples.iter().enumerate() {
        let f = (bx + q[0]).powi(2) + (by + q[1]).powi(2);
        if f < fbest {
            fbest = f;
            jbest = j;
        }
    }
    let mut a = jbest.saturating_sub(1) as f64 * step;
    let mut b = if jbest == n {
        e.length
    } else {
        (jbest + 1) as f64 * step
    };
    let (ga, _, fa) = foot_fn(e, a, p);
    let (gb, _, fb) = foot_fn(e, b, p);
    if ga >= 0.0 && gb >= 0.0 {
        return (a, fa.sqrt());
    }
    if ga <= 0.0 && gb <= 0.0 {
        return (b, fb.sqrt());
    }
    if ga > 0.0 {
        // g decreasing through the bracket: a maximum of distance, take the better end.
        return if fa <= fb {
            (a, fa.sqrt())
        } else {
            (b, fb.sqrt())
        };
    }
    // Safeguarded Newton on g with a sign bracket [a, b], g(a) < 0 < g(b).
    let mut s = jbest as f64 * step;
    s = s.clamp(a, b);
    for _ in 0..100 {
        let (g, dg, _) = foot_fn(e, s, p);
        if g == 0.0 {
            break;
        }
        if g < 0.0 {
            a = s;
        } else {
            b = s;
        }
        let mut next = if dg > 0.0 { s - g / dg } else { f64::NAN };
        if !(next > a && next < b) {
            next = 0.5 * (a + b);
        }
        let done = (next - s).abs() <= 1e-13 * (1.0 + e.length);
        s = next;
        if done || b - a <= 1e-14 * (1.0 + e.length) {
            break;
        }
    }
    let (_, _, f) = foot_fn(e, s, p);
    (s, f.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_integrates_degree_19_exactly() {
        let gl = gauss_legendre();
        let w: f64 = gl.iter().map(|g| g.1).sum();
        assert!((w - 2.0).abs() < 1e-14);
        for deg in 0..20 {
            let q: f64 = gl.iter().map(|&(x, w)| w * x.powi(deg)).sum();
            let exact = if deg % 2 == 1 {
                0.0
            } else {
                2.0 / (deg as f64 + 1.0)
            };
            assert!((q - exact).abs() < 1e-14, "deg {deg}: {q} vs {exact}");
        }
    }

    #[test]
    fn locating_opens_a_logarithmic_number_of_tree_nodes() {
        // A winding alignment of 2^k elements (lines, spirals, arcs R 300 m to both sides):
        // points near it open O(log N) nodes of the bounding-circle tree, whatever N.
        for k in [8u32, 12, 15] {
            let n = 1usize << k;
            let mut b = AlignmentBuilder::new(0.0, [1e5, 2e5], 0.3);
            for i in 0..n {
                let c = if i % 8 < 4 { 1.0 / 300.0 } else { -1.0 / 300.0 };
                b = match i % 4 {
                    0 => b.line(20.0),
                    1 => b.spiral(15.0, 0.0, c),
                    2 => b.arc(30.0, c),
                    _ => b.spiral(15.0, c, 0.0),
                };
            }
            let al = b.build().unwrap();
            let mut worst = 0;
            for j in 0..500 {
                let c = al.length() * (j as f64 + 0.5) / 500.0;
                let q = al.point_at(c);
                let (_, nrm) = frame(q.azimuth);
                let p = [q.x + 1.5 * nrm[0], q.y + 1.5 * nrm[1]];
                let (best, opened) = al.nearest_element(p);
                let (d, _, _) = best.unwrap();
                assert!((d - 1.5).abs() < 1e-6, "{d}");
                worst = worst.max(opened);
            }
            // A root-to-leaf path has k + 1 nodes; about as many neighbours are opened too
            // (measured: 15, 23 and 29 nodes for N = 256, 4096, 32768).
            assert!(
                worst <= 3 * (k as usize + 1),
                "N = {n}: {worst} nodes opened"
            );
        }
    }

    #[test]
    fn line_and_arc_closed_forms() {
        let e = Element::line([100.0, 200.0], 0.3, 50.0);
        let q = e.position(20.0);
        assert!((q[0] - (100.0 + 20.0 * 0.3f64.l_cos())).abs() < 1e-12);
        assert!((q[1] - (200.0 + 20.0 * 0.3f64.l_sin())).abs() < 1e-12);
        // Right arc R 250: centre on the right normal; point at angle s/R around it.
        let (r, az0) = (250.0, 1.0f64);
        let a = Element::arc([10.0, 20.0], az0, 100.0, 1.0 / r);
        let c = [10.0 - r * az0.l_sin(), 20.0 + r * az0.l_cos()];
        for s in [0.0, 13.0, 57.5, 100.0] {
            let az = az0 + s / r;
            let expect = [c[0] + r * az.l_sin(), c[1] - r * az.l_cos()];
            let q = a.position(s);
            assert!((q[0] - expect[0]).abs() < 1e-10 && (q[1] - expect[1]).abs() < 1e-10);
        }
    }
}
