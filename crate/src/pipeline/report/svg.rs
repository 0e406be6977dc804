//! The report's small plot engine: line charts as inline SVG (no script, no external resource),
//! long series reduced to per-bucket min/max, optional horizontal band (the tolerance).

use maud::{html, Markup};

/// Most points a plotted series keeps (longer series are reduced to per-bucket min/max).
const MAX_PLOT_POINTS: usize = 1500;

/// One plotted series: legend name, colour, values (`None`: a gap).
pub struct Series<'a> {
    pub name: &'a str,
    pub color: &'a str,
    pub y: Vec<Option<f64>>,
}

/// A line chart.
pub struct Chart<'a> {
    pub title: &'a str,
    pub unit: &'a str,
    pub x_label: &'a str,
    /// The x of every point (shared by the series); points with a non-finite x are gaps.
    pub x: &'a [f64],
    pub series: Vec<Series<'a>>,
    /// A band `[-b, +b]` drawn behind the lines, with its legend text.
    pub band: Option<(f64, &'a str)>,
}

fn f1(v: f64) -> String {
    format!("{v:.1}")
}

/// A "nice" tick step for a span.
fn nice_step(span: f64, ticks: f64) -> f64 {
    let raw = (span / ticks).max(1e-12);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn tick_label(v: f64, step: f64) -> String {
    let dec = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.dec$}")
}

/// Reduces a series (gaps are `None`) to at most `MAX_PLOT_POINTS` per-bucket min/max points,
/// keeping gaps as breaks.
fn reduce(x: &[f64], y: &[Option<f64>]) -> Vec<Vec<(f64, f64)>> {
    let n = x.len().min(y.len());
    let at = |k: usize| y[k].filter(|v| v.is_finite() && x[k].is_finite());
    let bucket = n.div_ceil(MAX_PLOT_POINTS / 2).max(1);
    let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut i = 0;
    while i < n {
        let end = (i + bucket).min(n);
        let pts: Vec<(f64, f64)> = (i..end).filter_map(|k| at(k).map(|v| (x[k], v))).collect();
        if pts.is_empty() {
            segments.push(Vec::new());
        } else if let Some(seg) = segments.last_mut() {
            if bucket == 1 {
                seg.extend(pts);
            } else {
                let lo = pts
                    .iter()
                    .copied()
                    .fold(pts[0], |a, b| if b.1 < a.1 { b } else { a });
                let hi = pts
                    .iter()
                    .copied()
                    .fold(pts[0], |a, b| if b.1 > a.1 { b } else { a });
                if lo.0 <= hi.0 {
                    seg.extend([lo, hi]);
                } else {
                    seg.extend([hi, lo]);
                }
            }
        }
        i = end;
    }
    segments.retain(|s| !s.is_empty());
    segments
}

/// The chart as inline SVG.
pub fn chart(c: &Chart<'_>) -> Markup {
    let (w, h) = (520.0, 220.0);
    let (ml, mr, mt, mb) = (58.0, 10.0, 36.0, 34.0);
    let mut values: Vec<f64> = c
        .series
        .iter()
        .flat_map(|s| s.y.iter().flatten().copied())
        .filter(|v| v.is_finite())
        .collect();
    if let Some((b, _)) = c.band {
        values.extend([b, -b]);
    }
    let xs: Vec<f64> = c.x.iter().copied().filter(|v| v.is_finite()).collect();
    let x0 = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let x1 = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (x0, x1) = if x0.is_finite() && x1 > x0 {
        (x0, x1)
    } else if x0.is_finite() {
        (x0 - 0.5, x0 + 0.5)
    } else {
        (0.0, 1.0)
    };
    let (mut y0, mut y1) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !(y0.is_finite() && y1.is_finite()) {
        (y0, y1) = (0.0, 1.0);
    }
    if y1 - y0 < 1e-12 {
        (y0, y1) = (y0 - 0.5 * y0.abs().max(1e-3), y1 + 0.5 * y1.abs().max(1e-3));
    }
    let pad = (y1 - y0) * 0.05;
    let (y0, y1) = (y0 - pad, y1 + pad);
    let sx = |v: f64| ml + (v - x0) / (x1 - x0) * (w - ml - mr);
    let sy = |v: f64| h - mb - (v - y0) / (y1 - y0) * (h - mt - mb);
    let ystep = nice_step(y1 - y0, 5.0);
    let xstep = nice_step(x1 - x0, 6.0);
    let yticks: Vec<f64> = (((y0 / ystep).ceil() as i64)..=((y1 / ystep).floor() as i64))
        .map(|k| k as f64 * ystep)
        .collect();
    let xticks: Vec<f64> = (((x0 / xstep).ceil() as i64)..=((x1 / xstep).floor() as i64))
        .map(|k| k as f64 * xstep)
        .collect();
    let polylines: Vec<(&str, String)> = c
        .series
        .iter()
        .flat_map(|s| {
            reduce(c.x, &s.y).into_iter().map(move |seg| {
                let pts: Vec<String> = seg
                    .iter()
                    .map(|&(a, b)| format!("{:.1},{:.1}", sx(a), sy(b)))
                    .collect();
                (s.color, pts.join(" "))
            })
        })
        .collect();
    let legend_w = 74.0;
    let n = c.series.len() + usize::from(c.band.is_some());
    html! {
        svg viewBox=(format!("0 0 {w} {h}")) role="img" aria-label=(c.title) {
            title { (c.title) }
            text x=(ml) y="14" font-weight="600" { (c.title) " (" (c.unit) ")" }
            @if let Some((b, _)) = c.band {
                rect.band x=(ml) y=(f1(sy(b))) width=(w - ml - mr) height=(f1(sy(-b) - sy(b))) fill="#e3f1e3" {}
                line x1=(ml) x2=(w - mr) y1=(f1(sy(b))) y2=(f1(sy(b))) stroke="#6a6" stroke-dasharray="4 3" {}
                line x1=(ml) x2=(w - mr) y1=(f1(sy(-b))) y2=(f1(sy(-b))) stroke="#6a6" stroke-dasharray="4 3" {}
            }
            @for t in &yticks {
                line x1=(ml) x2=(w - mr) y1=(f1(sy(*t))) y2=(f1(sy(*t))) stroke="#ddd" {}
                text x=(ml - 4.0) y=(f1(sy(*t) + 4.0)) text-anchor="end" { (tick_label(*t, ystep)) }
            }
            @for t in &xticks {
                line x1=(f1(sx(*t))) x2=(f1(sx(*t))) y1=(mt) y2=(h - mb) stroke="#eee" {}
                text x=(f1(sx(*t))) y=(h - mb + 13.0) text-anchor="middle" { (tick_label(*t, xstep)) }
            }
            rect x=(ml) y=(mt) width=(w - ml - mr) height=(h - mt - mb) fill="none" stroke="#999" {}
            text x=(f1((ml + w - mr) / 2.0)) y=(h - 4.0) text-anchor="middle" { (c.x_label) }
            @for (color, pts) in &polylines {
                polyline points=(pts) fill="none" stroke=(color) stroke-width="1.3" stroke-linejoin="round" {}
            }
            @for (k, s) in c.series.iter().enumerate() {
                rect x=(f1(w - mr - legend_w * (n - k) as f64)) y="21" width="10" height="10" fill=(s.color) {}
                text x=(f1(w - mr - legend_w * (n - k) as f64 + 14.0)) y="30" { (s.name) }
            }
            @if let Some((_, name)) = c.band {
                rect x=(f1(w - mr - legend_w)) y="21" width="10" height="10" fill="#e3f1e3" stroke="#6a6" {}
                text x=(f1(w - mr - legend_w + 14.0)) y="30" { (name) }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduction_keeps_extremes_and_gaps() {
        let x: Vec<f64> = (0..10_000).map(f64::from).collect();
        let mut y: Vec<Option<f64>> = x.iter().map(|v| Some((v * 0.01).sin())).collect();
        y[5000] = Some(9.0);
        for v in &mut y[7000..7100] {
            *v = None;
        }
        let segs = reduce(&x, &y);
        assert_eq!(segs.len(), 2);
        let n: usize = segs.iter().map(Vec::len).sum();
        assert!(n <= MAX_PLOT_POINTS + 4, "{n}");
        assert!(segs[0].iter().any(|p| p.1 == 9.0));
    }
}
