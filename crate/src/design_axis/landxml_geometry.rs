//! Placing LandXML `CoordGeom` elements by their own points (formats.md 1.1 "Design axis").
//!
//! Each element starts at its `Start` (else where the one before it ends); its start direction
//! comes from its `Center` (a `Curve`) or `PI` (a `Spiral`), else from the chord to its `End`
//! and its own shape, else from the end of the element before it. `length`, `radius`,
//! `radiusStart`, `radiusEnd` and `rot` give the shape and fill in where points are missing.
//! Every point is then checked against the element's own shape, and each start against the end
//! of the element before it (1 mm); a change of direction over 0.01° at a joint is a kink,
//! kept as written and reported as a warning.

use super::alignment::{
    curvature, normalize_azimuth, Alignment, Element, MAX_TURN_RAD, MIN_RADIUS_M,
};
use super::landxml::{name, AxisWarning, Ctx, LandXmlError, CONTINUITY_TOLERANCE_M};
use super::stations::StationEquations;
use super::DesignAxisError;
#[allow(unused_imports)]
use crate::fm::Libm;
use roxmltree::Node;
use std::f64::consts::{PI, TAU};

/// Direction change at a joint above which it is a kink, degrees.
pub const KINK_DEG: f64 = 0.01;

/// Relative tolerance of a `Curve`'s `Center` distance from its `Start` against its radius
/// (Aplitop MDT writes a radius 1.3 mm off its points on R 1387 m).
pub const CENTER_REL_TOLERANCE: f64 = 1e-5;

/// Tolerance of an element's `staStart` against the chained stations, metres (rounded lengths
/// accumulate along the alignment).
pub const STATION_TOLERANCE_M: f64 = 0.01;

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).l_hypot(a[1] - b[1])
}

fn dir(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[1] - a[1]).l_atan2(b[0] - a[0])
}

/// Start azimuth from the chord Start→End: its direction less the chord angle of the shape.
fn chord_azimuth(s0: [f64; 2], en: [f64; 2], local: &Element) -> f64 {
    let q = local.position(local.length);
    dir(s0, en) - q[1].l_atan2(q[0])
}

/// The previous element: where it ends, its end direction, its tag.
struct Prev {
    end: [f64; 2],
    az: f64,
    tag: String,
}

/// Reads `CoordGeom`: the alignment (internal stations from `sta_start`) and the kink warnings.
pub(super) fn read_geometry(
    cx: &Ctx,
    geom: Node,
    sta_start: f64,
    stations: &StationEquations,
) -> Result<(Alignment, Vec<AxisWarning>), DesignAxisError> {
    let mut elements = Vec::new();
    let mut warnings = Vec::new();
    let mut prev: Option<Prev> = None;
    let mut station = sta_start;
    let tol = CONTINUITY_TOLERANCE_M;
    for e in geom
        .children()
        .filter(|n| n.is_element() && name(*n) != "Feature")
    {
        let tag = name(e);
        let st = cx.station(stations.design(station));
        let start = cx.point(e, "Start")?;
        let end = cx.point(e, "End")?;
        let s0 = match (start, &prev) {
            (Some(s), _) => s,
            (None, Some(p)) => p.end,
            (None, None) => return Err(cx.missing(e, "Start")),
        };
        let prev_az = prev.as_ref().map(|p| p.az);
        let shape = |which: &'static str, basis: &'static str, gap: f64| {
            cx.err(
                e,
                LandXmlError::Shape {
                    element: tag.into(),
                    station: st,
                    which,
                    basis,
                    gap_mm: gap * 1e3,
                },
            )
        };
        let positive = |what: &str, v: f64| {
            if v > 0.0 {
                Ok(v)
            } else {
                Err(cx.err(
                    e,
                    LandXmlError::NotPositive {
                        element: tag.into(),
                        station: st,
                        what: what.into(),
                        value: cx.station(v),
                    },
                ))
            }
        };
        let radius_ok = |what: &str, r: f64| {
            let r = positive(what, r)?;
            if r < MIN_RADIUS_M {
                return Err(cx.err(
                    e,
                    LandXmlError::RadiusTooSmall {
                        element: tag.into(),
                        station: st,
                        what: what.into(),
                        value: cx.station(r),
                    },
                ));
            }
            Ok(r)
        };
        let (elem, basis) = match tag {
            "Line" => {
                let given = cx.opt_attr(e, "length")?;
                let chord = end.map(|en| dist(s0, en));
                let length = given
                    .or(chord)
                    .ok_or_else(|| cx.missing_attr(e, "length"))?;
                let length = positive("length", length)?;
                let az = match end {
                    Some(en) if dist(s0, en) > 0.0 => dir(s0, en),
                    _ => prev_az.ok_or_else(|| cx.missing(e, "End"))?,
                };
                (Element::line(s0, az, length), "its Start and length")
            }
            "Curve" => {
                let right = cx.rot_right(e)?;
                let center = cx.point(e, "Center")?;
                let given_r = cx.opt_attr(e, "radius")?;
                let r = given_r
                    .or(center.map(|c| dist(s0, c)))
                    .ok_or_else(|| cx.missing_attr(e, "radius"))?;
                let r = radius_ok("radius", r)?;
                if let Some(c) = center {
                    // The Center gives the start direction; its distance from the Start only
                    // has to agree with the written radius to the radius's own rounding (a
                    // radial offset of the Center moves no point of the curve: the End check
                    // below holds the curve itself to 1 mm).
                    let d0 = dist(s0, c);
                    if (d0 - r).abs() > tol.max(CENTER_REL_TOLERANCE * r) {
                        return Err(shape("Center", "its Start and radius", (d0 - r).abs()));
                    }
                }
                let k = curvature(r, right);
                let length = match cx.opt_attr(e, "length")? {
                    Some(l) => l,
                    None => match (center, end) {
                        (Some(c), Some(en)) => {
                            // Polar angle around the centre grows with the azimuth on a right
                            // turn, falls on a left one.
                            let (a0, a1) = (dir(c, s0), dir(c, en));
                            let sweep = if right { a1 - a0 } else { a0 - a1 };
                            r * sweep.rem_euclid(TAU)
                        }
                        (None, Some(en)) => {
                            2.0 * r * (0.5 * dist(s0, en) / r).clamp(-1.0, 1.0).l_asin()
                        }
                        _ => return Err(cx.missing_attr(e, "length")),
                    },
                };
                let length = positive("length", length)?;
                let az = match (center, end) {
                    (Some(c), _) if dist(s0, c) > 0.0 => {
                        let d = dist(s0, c);
                        // The centre lies on the right normal (−sin az, cos az) of a right turn.
                        let sg = if right { 1.0 } else { -1.0 };
                        let n = [sg * (c[0] - s0[0]) / d, sg * (c[1] - s0[1]) / d];
                        (-n[0]).l_atan2(n[1])
                    }
                    (_, Some(en)) if dist(s0, en) > 0.0 => {
                        chord_azimuth(s0, en, &Element::arc([0.0; 2], 0.0, length, k))
                    }
                    _ => prev_az.ok_or_else(|| cx.missing(e, "Center"))?,
                };
                let basis = if center.is_some() {
                    "its Start, Center, radius and length"
                } else {
                    "its Start, radius and length"
                };
                (Element::arc(s0, az, length, k), basis)
            }
            "Spiral" => {
                if let Some(t) = e.attribute("spiType") {
                    if !t.trim().eq_ignore_ascii_case("clothoid") {
                        return Err(cx.err(e, LandXmlError::UnsupportedSpiral(t.to_string())));
                    }
                }
                let right = cx.rot_right(e)?;
                let length = positive("length", cx.attr(e, "length")?)?;
                let r0 = cx
                    .radius(e, "radiusStart")?
                    .ok_or_else(|| cx.missing_attr(e, "radiusStart"))?;
                let r1 = cx
                    .radius(e, "radiusEnd")?
                    .ok_or_else(|| cx.missing_attr(e, "radiusEnd"))?;
                let (r0, r1) = (radius_ok("radiusStart", r0)?, radius_ok("radiusEnd", r1)?);
                let (k0, k1) = (curvature(r0, right), curvature(r1, right));
                let pi = cx.point(e, "PI")?;
                let local = Element::spiral([0.0; 2], 0.0, length, k0, k1);
                if local.turn() > MAX_TURN_RAD {
                    return Err(cx.err(
                        e,
                        LandXmlError::TooMuchTurning {
                            element: tag.into(),
                            station: st,
                            turn_deg: local.turn().to_degrees(),
                        },
                    ));
                }
                let az = match (pi, end) {
                    (Some(p), _) if dist(s0, p) > 0.0 => dir(s0, p),
                    (_, Some(en)) if dist(s0, en) > 0.0 => chord_azimuth(s0, en, &local),
                    _ => prev_az.ok_or_else(|| cx.missing(e, "PI"))?,
                };
                let el = Element::spiral(s0, az, length, k0, k1);
                if let Some(p) = pi {
                    // The PI lies on the end tangent.
                    let q = el.position(length);
                    let a1 = el.azimuth_at(length);
                    let (sn, cs) = a1.l_sin_cos();
                    let off = ((p[0] - q[0]) * sn - (p[1] - q[1]) * cs).abs();
                    if off > tol {
                        return Err(shape(
                            "PI",
                            "its Start, radii and length (its end tangent)",
                            off,
                        ));
                    }
                }
                (el, "its Start, PI, radii and length")
            }
            other => return Err(cx.err(e, LandXmlError::UnsupportedElement(other.to_string()))),
        };
        if elem.turn() > MAX_TURN_RAD {
            return Err(cx.err(
                e,
                LandXmlError::TooMuchTurning {
                    element: tag.into(),
                    station: st,
                    turn_deg: elem.turn().to_degrees(),
                },
            ));
        }
        if let Some(en) = end {
            let gap = dist(en, elem.position(elem.length));
            if gap > tol {
                return Err(shape("End", basis, gap));
            }
        }
        if let Some(given) = cx.opt_attr(e, "staStart")? {
            let design = stations.design(station);
            if (given - station).abs() > STATION_TOLERANCE_M
                && (given - design).abs() > STATION_TOLERANCE_M
            {
                return Err(cx.err(
                    e,
                    LandXmlError::StationMismatch {
                        element: tag.into(),
                        given: cx.station(given),
                        computed: cx.station(design),
                    },
                ));
            }
        }
        if let Some(p) = &prev {
            let gap = dist(s0, p.end);
            if gap > tol {
                return Err(cx.err(
                    e,
                    LandXmlError::Gap {
                        element: tag.into(),
                        station: st,
                        previous: p.tag.clone(),
                        gap_mm: gap * 1e3,
                    },
                ));
            }
            let turn = (elem.azimuth - p.az + PI).rem_euclid(TAU) - PI;
            if turn.abs().to_degrees() > KINK_DEG {
                // the turn as printed: 2 decimals
                let turn = format!("{:.2}", turn.abs().to_degrees());
                warnings.push(AxisWarning::new(
                    cx.path,
                    cx.line(e),
                    crate::messages::Message::new("axis.not-tangent")
                        .with("tag", tag)
                        .with("station", st.to_string())
                        .with("turn", turn),
                ));
            }
        }
        prev = Some(Prev {
            end: elem.position(elem.length),
            az: elem.azimuth_at(elem.length),
            tag: tag.to_string(),
        });
        station += elem.length;
        elements.push(Element {
            azimuth: normalize_azimuth(elem.azimuth),
            ..elem
        });
    }
    if elements.is_empty() {
        return Err(cx.missing(geom, "Line"));
    }
    let al = Alignment::new(sta_start, elements)
        .map_err(|r| cx.err(geom, LandXmlError::Alignment(r)))?;
    Ok((al, warnings))
}
