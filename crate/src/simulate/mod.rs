//! A synthetic TBM drive from the forward sensor model (model.md §2, §4): the project file, the
//! total-station and inclinometer logs (formats.md) and the truth, for tests, demos and
//! benchmarks.
//!
//! The shield advances `STEP_M` per cycle along its own axis on a gentle curve, with pitch, roll
//! and yaw wandering smoothly (sums of seeded sinusoids). In every cycle the prisms are measured
//! in turn (isotropic 1 mm noise or polar noise from a station that is set up anew as the shield
//! moves away); the inclinometer logs at `rate_hz` from one second before the first prism to one
//! second after the last, with the forward readings plus σ = 0.005° noise and spikes of 10–50 σ.
//! Events: blunders (120 mm on one prism), dropouts (cycles without inclinometer samples, cycles
//! with one prism fewer) and bad rows (unknown prism, `NaN`, time going backwards).
//!
//! By default the drive follows a design axis ([`design_axis`], written as LandXML by
//! [`axis_xml`]): a line–clothoid–arc (left)–clothoid–line alignment sized to the drive, with a
//! parabolic vertical curve. Tail and head are axis points plus smooth lateral and vertical
//! offsets of up to ≈ ±60 mm (so some cycles alarm at the 50 mm tolerance); yaw and pitch follow
//! from the tail→head chord, i.e. the axis azimuth and grade plus a small wander. truth.csv then
//! carries the true chainages, deviations and alarm. With `axis: false` the shield drives the
//! old free curve (no axis files, no axis columns).
//!
//! Everything is streamed: one cycle's rows at a time go to the writers, so a month-long drive
//! (86 400 cycles, ≈ 10 M inclinometer rows) needs a few MB. Deterministic for a seed: the event
//! plan, the trajectory and the noise use separate `StdRng` streams.
//!
//! ```
//! use shieldpose::simulate::{simulate_to_strings, SimConfig};
//! let drive = simulate_to_strings(&SimConfig { cycles: 5, ..SimConfig::default() }).unwrap();
//! assert!(drive.ts.contains("P1") && drive.truth.lines().count() == 6);
//! ```

mod manoeuvre;
pub use manoeuvre::Manoeuvre;

use crate::calibration::{NamedPoint, ShieldFrame, Survey};
use crate::cycle::{Calibration, Setup};
use crate::design_axis::{
    project, AlignmentBuilder, LandXmlAxis, LandXmlMeta, Profile, Pvi, VerticalCurve,
};
use crate::error::CoreError;
use crate::inclinometer::Model;
use crate::rotation::Attitude;
use nalgebra::{Matrix3, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use std::io::{self, Write};

/// The largest `cycles` a simulation accepts: 100 million cycles at 30 s is 95 years of
/// driving (and some 10 TB of logs).
pub const MAX_CYCLES: usize = 100_000_000;

/// Advance of the shield per cycle, m (a ring of 1.5 m every 20 cycles).
pub const STEP_M: f64 = 0.075;
/// Inclinometer noise, degrees.
pub const INCL_SIGMA_DEG: f64 = 0.005;
/// Isotropic prism noise, m.
pub const PRISM_SIGMA_M: f64 = 0.001;
/// Size of a blunder, m.
pub const BLUNDER_M: f64 = 0.120;
/// Polar precision of the simulated total station: 1", 1", 1 mm + 1.5 ppm.
pub const POLAR: [f64; 4] = [1.0, 1.0, 1.0, 1.5];
/// The design-axis alarm tolerance written to project.json, mm.
pub const AXIS_TOLERANCE_MM: f64 = 50.0;
/// Name of the simulated design axis (the LandXML `Alignment`).
pub const AXIS_NAME: &str = "SIM-TBM-AXIS";
/// First station of the simulated design axis, m.
pub const AXIS_STA_START: f64 = 2000.0;
/// Axis before the first tail and after the last head, m.
pub const AXIS_MARGIN_M: f64 = 5.0;

/// Delimiter and decimal separator of the written logs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SimFormat {
    /// `,` and `.`.
    #[default]
    Comma,
    /// `;` and decimal comma.
    SemicolonDecimalComma,
    /// Tab and `.`.
    Tab,
}

/// How times are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SimTime {
    /// ISO 8601 UTC with `Z`.
    #[default]
    Iso,
    /// Seconds since midnight UTC of the start day.
    Numeric,
}

/// What to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    pub cycles: usize,
    pub seed: u64,
    /// Number of prisms, 2..=8 (P1..P3 are the paper's).
    pub prisms: usize,
    /// Nominal time between cycle starts, seconds.
    pub interval_s: f64,
    /// Inclinometer sampling rate, Hz.
    pub rate_hz: f64,
    /// Probability of a spike per inclinometer sample.
    pub spikes: f64,
    /// Probability that a cycle is a dropout (half without inclinometer samples, half with one
    /// prism fewer).
    pub dropouts: f64,
    /// Number of cycles with a 120 mm blunder on one prism.
    pub blunders: usize,
    /// Number of bad rows (unknown prism, NaN, time backwards, in turn).
    pub bad_rows: usize,
    pub format: SimFormat,
    pub time: SimTime,
    /// Polar total-station errors (and `station_*` columns) instead of isotropic 1 mm.
    pub polar: bool,
    /// Start of the drive, seconds since 1970-01-01T00:00:00Z.
    pub start_unix_s: i64,
    /// Drive along a design axis ([`design_axis`]): axis.xml, `design_axis.tolerance_mm` in the
    /// project and the true deviations in truth.csv. `false`: the free curve of old.
    pub axis: bool,
    /// The true installation `[omega_p_deg, omega_s_deg, theta_deg]` that makes the
    /// inclinometer readings; `None`: the project's (Table 3 group 1, 0.1° each). The project
    /// file always carries the project's values (the calibration check's test case).
    pub true_installation_deg: Option<[f64; 3]>,
    /// A step in the true installation: from this 1-based cycle on, `step_deg` is added to it
    /// (a knocked sensor).
    pub step_at_cycle: Option<usize>,
    pub step_deg: [f64; 3],
    /// Scale of the pitch and roll wander (1: amplitudes of ≈ 0.1°–0.15°); a larger attitude
    /// range determines `theta` better (docs/calibration.md).
    pub attitude_wander: f64,
    /// A steering manoeuvre on a straight axis instead of the wandering drive on the curved
    /// one ([`Manoeuvre`]; needs `axis`).
    pub manoeuvre: Option<Manoeuvre>,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig {
            cycles: 60,
            seed: 1,
            prisms: 3,
            interval_s: 30.0,
            rate_hz: 10.0,
            spikes: 0.05,
            dropouts: 0.0,
            blunders: 0,
            bad_rows: 0,
            format: SimFormat::Comma,
            time: SimTime::Iso,
            polar: false,
            // 2025-09-16T07:45:00Z, the paper example's start.
            start_unix_s: 1_758_008_700,
            axis: true,
            true_installation_deg: None,
            step_at_cycle: None,
            step_deg: [0.0; 3],
            attitude_wander: 1.0,
            manoeuvre: None,
        }
    }
}

/// What is special about a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    None,
    /// 120 mm on this prism (index into the calibration prisms).
    Blunder {
        prism: usize,
    },
    /// This prism (never the first) is not measured.
    MissingPrism {
        prism: usize,
    },
    /// No inclinometer samples.
    NoInclinometer,
}

impl Event {
    /// The `event` column of truth.csv (prism names from `names`).
    pub fn label(&self, names: &[String]) -> String {
        match *self {
            Event::None => String::new(),
            Event::Blunder { prism } => format!("blunder {}", names[prism]),
            Event::MissingPrism { prism } => format!("missing {}", names[prism]),
            Event::NoInclinometer => "no-inclinometer".into(),
        }
    }
}

/// A bad row the simulator wrote on purpose.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BadRow {
    /// Total station: point `P9`, dated after the next good row.
    UnknownPrism,
    /// Inclinometer: roll `NaN`.
    NaN,
    /// Inclinometer: 5 s earlier than the previous row.
    TimeBackwards,
}

impl BadRow {
    /// Which log holds it.
    pub fn file(&self) -> SimFile {
        match self {
            BadRow::UnknownPrism => SimFile::TotalStation,
            _ => SimFile::Inclinometer,
        }
    }
    /// The column the pipeline must name.
    pub fn column(&self) -> &'static str {
        match self {
            BadRow::UnknownPrism => "point",
            BadRow::NaN => "roll",
            BadRow::TimeBackwards => "time",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SimFile {
    TotalStation,
    Inclinometer,
}

/// A bad row and where it is: 1-based physical line of its file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BadRowAt {
    pub kind: BadRow,
    pub line: u64,
    /// 1-based cycle index it was put in.
    pub cycle: usize,
}

/// What was written, for checks: row counts, the special cycles and the bad rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimSummary {
    pub cycles: usize,
    /// Data rows (good and bad) of each log.
    pub ts_rows: usize,
    pub incl_rows: usize,
    /// Good inclinometer rows outside every cycle window (margin 0).
    pub incl_outside: usize,
    /// Bytes written to each log.
    pub ts_bytes: u64,
    pub incl_bytes: u64,
    /// Cycles with an event: (1-based cycle index, event).
    pub events: Vec<(usize, Event)>,
    pub bad_rows: Vec<BadRowAt>,
    pub prism_names: Vec<String>,
}

/// A whole drive in memory (small drives: tests, benchmarks, the browser).
#[derive(Debug, Clone)]
pub struct Drive {
    pub project: String,
    /// The design axis as LandXML (`None` without an axis).
    pub axis: Option<String>,
    pub ts: String,
    pub incl: String,
    pub truth: String,
    pub summary: SimSummary,
}

/// The truth.csv header without a design axis: that of `drives/*/truth.csv`, plus `event`.
pub const TRUTH_COLUMNS: [&str; 13] = [
    "cycle_index",
    "cycle",
    "time",
    "tail_x",
    "tail_y",
    "tail_z",
    "head_x",
    "head_y",
    "head_z",
    "pitch_deg",
    "roll_deg",
    "yaw_deg",
    "event",
];

/// With a design axis these follow `yaw_deg` (as in `drives/design_axis/truth.csv`), before
/// `event`: the true tail/head projected onto the axis, mm for deviations, `true_alarm` 0/1.
pub const TRUTH_AXIS_COLUMNS: [&str; 7] = [
    "true_chainage_tail_m",
    "true_hdev_tail_mm",
    "true_vdev_tail_mm",
    "true_chainage_head_m",
    "true_hdev_head_mm",
    "true_vdev_head_mm",
    "true_alarm",
];

/// The truth.csv header of a configuration.
pub fn truth_columns(cfg: &SimConfig) -> Vec<&'static str> {
    let mut v = TRUTH_COLUMNS[..12].to_vec();
    if cfg.axis {
        v.extend(TRUTH_AXIS_COLUMNS);
    }
    v.push("event");
    v
}

/// The paper's Table 2 survey (tail, head, P1..P3), as in `drives/paper_example/project.json`.
const PAPER_TAIL: [f64; 3] = [28176.833, 23355.424, -8.670];
const PAPER_HEAD: [f64; 3] = [28176.806, 23362.304, -8.663];
const PAPER_PRISMS: [[f64; 3]; 3] = [
    [28175.998, 23358.760, -6.178],
    [28176.991, 23354.863, -6.095],
    [28177.642, 23358.762, -6.187],
];
/// Calibration readings and theta of Table 3 group 1, degrees.
const PAPER_INCL_DEG: f64 = 0.1;

/// The construction attitude the drive wanders about (paper Table 3): pitch, roll in degrees.
const BASE_PITCH_DEG: f64 = 0.56;
const BASE_ROLL_DEG: f64 = 0.50;

fn invalid(msg: String) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, msg)
}

impl SimConfig {
    /// The options' ranges, checked before anything is written.
    pub fn check(&self) -> io::Result<()> {
        if let Some(m) = &self.manoeuvre {
            if !self.axis {
                return Err(invalid("a manoeuvre needs the design axis".into()));
            }
            m.check(self.cycles).map_err(invalid)?;
        }
        if !(2..=8).contains(&self.prisms) {
            return Err(invalid(format!(
                "--prisms must be 2..8 (got {})",
                self.prisms
            )));
        }
        if !(self.interval_s.is_finite() && self.interval_s >= 5.0 * self.prisms as f64) {
            return Err(invalid(format!(
                "--interval-s must be at least 5 s per prism ({} s)",
                5 * self.prisms
            )));
        }
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= 1000.0) {
            return Err(invalid(format!(
                "--rate-hz must be in (0, 1000] (got {})",
                self.rate_hz
            )));
        }
        for (what, p) in [("--spikes", self.spikes), ("--dropouts", self.dropouts)] {
            if !(0.0..=1.0).contains(&p) {
                return Err(invalid(format!(
                    "{what} must be a probability in [0, 1] (got {p})"
                )));
            }
        }
        let mut installation = self
            .true_installation_deg
            .iter()
            .flatten()
            .chain(&self.step_deg);
        if installation.any(|v| !(v.abs() < 10.0)) {
            return Err(invalid(
                "--true-*-deg and --step-*-deg must be finite and within ±10°".into(),
            ));
        }
        if !(self.attitude_wander.is_finite() && (0.0..=50.0).contains(&self.attitude_wander)) {
            return Err(invalid(format!(
                "--attitude-wander must be in [0, 50] (got {})",
                self.attitude_wander
            )));
        }
        if self.step_at_cycle == Some(0) {
            return Err(invalid("--step-at-cycle is 1-based".into()));
        }
        // Two bytes of event state per cycle are allocated up front: bound the count so that
        // an absurd `--cycles` is a clear error, not a capacity overflow (issue 8).
        if self.cycles == 0 || self.cycles > MAX_CYCLES {
            return Err(invalid(format!(
                "--cycles must be 1..{MAX_CYCLES} (got {})",
                self.cycles
            )));
        }
        if self.blunders.saturating_add(self.bad_rows) > self.cycles.saturating_sub(1) {
            return Err(invalid(format!(
                "--blunders + --bad-rows must be below --cycles ({})",
                self.cycles
            )));
        }
        Ok(())
    }

    /// The installation the project file carries `[omega_p_deg, omega_s_deg, theta_deg]`.
    pub fn project_installation_deg(&self) -> [f64; 3] {
        [PAPER_INCL_DEG; 3]
    }

    fn delimiter(&self) -> u8 {
        match self.format {
            SimFormat::Comma => b',',
            SimFormat::SemicolonDecimalComma => b';',
            SimFormat::Tab => b'\t',
        }
    }

    fn decimal(&self) -> u8 {
        if self.format == SimFormat::SemicolonDecimalComma {
            b','
        } else {
            b'.'
        }
    }

    /// Milliseconds between inclinometer samples, and the decimals their times need.
    fn tick(&self) -> (i64, u32) {
        let dt = ((1000.0 / self.rate_hz).round() as i64).max(1);
        let dec = if dt % 1000 == 0 {
            0
        } else if dt % 100 == 0 {
            1
        } else if dt % 10 == 0 {
            2
        } else {
            3
        };
        (dt, dec)
    }
}

/// The calibration survey: the paper's, with prisms P4.. added on the shield's upper half.
fn survey(prisms: usize) -> Survey {
    let tail = Vector3::from(PAPER_TAIL);
    let head = Vector3::from(PAPER_HEAD);
    let base = ShieldFrame::from_survey(&Survey {
        tail,
        head,
        prisms: vec![NamedPoint {
            name: "P1".into(),
            xyz: Vector3::from(PAPER_PRISMS[0]),
        }],
    })
    .expect("paper survey");
    let points = (0..prisms)
        .map(|i| {
            let xyz = if i < 3 {
                Vector3::from(PAPER_PRISMS[i])
            } else {
                // Shield coordinates on a ring of radius 2.9 m, 30°..150° from the right side.
                let k = (i - 3) as f64;
                let ang = (35.0 + 27.0 * k).to_radians();
                let p = Vector3::new(1.2 + 1.1 * k, 2.9 * ang.cos(), 2.9 * ang.sin());
                let q = tail + base.e * p;
                q.map(|v| (v * 1e3).round() / 1e3)
            };
            NamedPoint {
                name: format!("P{}", i + 1),
                xyz,
            }
        })
        .collect();
    Survey {
        tail,
        head,
        prisms: points,
    }
}

fn calibration(prisms: usize) -> Calibration {
    Calibration {
        survey: survey(prisms),
        omega_p_deg: PAPER_INCL_DEG,
        omega_s_deg: PAPER_INCL_DEG,
        theta_deg: PAPER_INCL_DEG,
    }
}

/// The project file (formats.md) of the simulated drive; every option spelled out.
pub fn project_json(cfg: &SimConfig) -> String {
    let s = survey(cfg.prisms);
    let prisms: Vec<_> = s
        .prisms
        .iter()
        .map(|p| serde_json::json!({"name": p.name, "xyz_m": [p.xyz.x, p.xyz.y, p.xyz.z]}))
        .collect();
    let total_station = if cfg.polar {
        let st = station_for(&s.tail, &(s.head - s.tail).normalize(), 0);
        serde_json::json!({"station_m": [st.x, st.y, st.z], "sigma_hz_arcsec": POLAR[0], "sigma_v_arcsec": POLAR[1],
                           "sigma_d_mm": POLAR[2], "sigma_d_ppm": POLAR[3]})
    } else {
        serde_json::json!({"sigma_mm": PRISM_SIGMA_M * 1e3})
    };
    let doc = serde_json::json!({
        "format": crate::pipeline::FORMAT,
        "name": format!("Simulated drive: {} cycles, seed {}", cfg.cycles, cfg.seed),
        "calibration": {
            "tail_m": [s.tail.x, s.tail.y, s.tail.z],
            "head_m": [s.head.x, s.head.y, s.head.z],
            "prisms": prisms,
            "omega_p_deg": PAPER_INCL_DEG, "omega_s_deg": PAPER_INCL_DEG, "theta_deg": PAPER_INCL_DEG
        },
        "total_station": total_station,
        "inclinometer": {"k0": 1.5, "k1": 3.0, "start": "median", "covariance": "m-sandwich", "min_samples": 5},
        "cycles": {"max_gap_s": 120, "margin_s": 0},
        "outliers": {"alpha": 0.001, "exclude": true},
        "model": 2
    });
    let mut doc = doc;
    if cfg.axis {
        doc["design_axis"] = serde_json::json!({"tolerance_mm": AXIS_TOLERANCE_MM});
    }
    let mut out = serde_json::to_string_pretty(&doc).expect("json");
    out.push('\n');
    out
}

/// The design axis of a configuration (`None` when `cfg.axis` is off). It starts
/// [`AXIS_MARGIN_M`] behind the calibration tail in the calibration heading and ends that much
/// beyond the last head, at station [`AXIS_STA_START`]. Plan: line, clothoid (INF → R, left),
/// arc R left, clothoid (R → INF), line, in lengths 1 : 1 : 2 : 1 : 1 of the total T (a multiple of 6 m), with
/// R = 600 m · max(1, T / 270 m) (T = 270 m is the shape of `drives/design_axis/`). Profile: +0.6 %,
/// then a parabola of 0.37 T at 0.52 T, then −1.1 %.
pub fn design_axis(cfg: &SimConfig) -> Option<LandXmlAxis> {
    if !cfg.axis {
        return None;
    }
    let s = survey(cfg.prisms);
    let frame = ShieldFrame::from_survey(&s).expect("paper survey");
    let drive = cfg.cycles.saturating_sub(1) as f64 * STEP_M + frame.length;
    // A multiple of 6 m: whole-metre elements.
    let total = 6.0 * ((2.0 * AXIS_MARGIN_M + drive) / 6.0).ceil();
    let az = frame.gamma0;
    let (sin, cos) = az.sin_cos();
    let start = [
        s.tail.x - AXIS_MARGIN_M * cos,
        s.tail.y - AXIS_MARGIN_M * sin,
    ];
    let (g1, g2) = (0.006, -0.011);
    let z0 = s.tail.z - AXIS_MARGIN_M * g1;
    if cfg.manoeuvre.is_some() {
        // A straight line of constant grade g1: the manoeuvre's closed forms hold exactly.
        let alignment = AlignmentBuilder::new(AXIS_STA_START, start, az)
            .line(total)
            .build()
            .expect("simulated alignment");
        let profile = Profile::new(vec![
            Pvi::new(AXIS_STA_START, z0),
            Pvi::new(AXIS_STA_START + total, z0 + g1 * total),
        ])
        .expect("simulated profile");
        return Some(LandXmlAxis::new(AXIS_NAME, alignment, Some(profile)));
    }
    let k = -1.0 / (600.0 * (total / 270.0).max(1.0));
    let e = total / 6.0;
    let alignment = AlignmentBuilder::new(AXIS_STA_START, start, az)
        .line(e)
        .spiral(e, 0.0, k)
        .arc(2.0 * e, k)
        .spiral(e, k, 0.0)
        .line(total - 5.0 * e)
        .build()
        .expect("simulated alignment");
    let mut pvi = Pvi::new(AXIS_STA_START + 0.52 * total, z0 + g1 * 0.52 * total);
    pvi.curve = VerticalCurve::Parabola {
        length: 0.37 * total,
    };
    let end = Pvi::new(AXIS_STA_START + total, pvi.elevation + g2 * 0.48 * total);
    let profile =
        Profile::new(vec![Pvi::new(AXIS_STA_START, z0), pvi, end]).expect("simulated profile");
    Some(LandXmlAxis::new(AXIS_NAME, alignment, Some(profile)))
}

/// Where the manoeuvre's curve starts ([`Manoeuvre`]): the head's chainage at its cycle,
/// taken as the tail's + `length` (the shield's length; parallel to the axis until then).
pub fn manoeuvre_start_chainage(cfg: &SimConfig, length: f64) -> f64 {
    let at = cfg.manoeuvre.map_or(1, |m| m.at_cycle);
    AXIS_STA_START + AXIS_MARGIN_M + at.saturating_sub(1) as f64 * STEP_M + length
}

/// [`design_axis`] as LandXML 1.2 (axis.xml).
pub fn axis_xml(cfg: &SimConfig) -> Option<String> {
    let axis = design_axis(cfg)?;
    let meta = LandXmlMeta {
        date: "2025-09-16".into(),
        time: "07:45:00".into(),
        project: "ShieldPose simulated drive".into(),
        desc: match axis.alignment.elements().get(2) {
            Some(arc) => format!(
                "Simulated design tunnel axis: L-S-C(R{:.0} left)-S-L, one ParaCurve",
                1.0 / arc.k_start.abs()
            ),
            None => "Simulated straight design tunnel axis, grade 0.6 %".into(),
        },
        application: "shieldpose simulate".into(),
    };
    Some(axis.to_landxml(&meta))
}

/// Where the shield is on the design axis in a cycle: offsets of tail and head (m, positive to
/// the right and up), smooth wanders of up to ≈ ±60 mm.
struct AxisWander {
    /// Horizontal and vertical: the common part and the head-minus-tail part.
    common: [Wander; 2],
    diff: [Wander; 2],
}

impl AxisWander {
    fn new(rng: &mut StdRng) -> AxisWander {
        let mut w = || {
            (
                Wander::raw(rng, &[0.036, 0.012], (70.0, 18.0)),
                Wander::raw(rng, &[0.020, 0.008], (50.0, 12.0)),
            )
        };
        let (h, hd) = w();
        let (v, vd) = w();
        AxisWander {
            common: [h, v],
            diff: [hd, vd],
        }
    }
    /// (hdev, vdev) of the tail and of the head, m.
    fn at(&self, k: f64) -> ([f64; 2], [f64; 2]) {
        let c = [self.common[0].at(k), self.common[1].at(k)];
        let d = [self.diff[0].at(k), self.diff[1].at(k)];
        (
            [c[0] - 0.5 * d[0], c[1] - 0.5 * d[1]],
            [c[0] + 0.5 * d[0], c[1] + 0.5 * d[1]],
        )
    }
}

/// The point `off` = (hdev, vdev) off the axis at chainage `c`.
fn off_axis(axis: &LandXmlAxis, c: f64, off: [f64; 2]) -> Vector3<f64> {
    let p = axis.alignment.point_at(c);
    let (s, co) = p.azimuth.sin_cos();
    Vector3::new(
        p.x - off[0] * s,
        p.y + off[0] * co,
        axis.profile.as_ref().map_or(0.0, |pr| pr.elevation(c)) + off[1],
    )
}

/// The shield on the axis: tail at chainage `c` with offsets `tail_off`, head at distance
/// `length` from it with offsets `head_off(head chainage)`. Returns the tail and the unit
/// tail→head vector.
fn place_on_axis(
    axis: &LandXmlAxis,
    c: f64,
    tail_off: [f64; 2],
    head_off: &dyn Fn(f64) -> [f64; 2],
    length: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let tail = off_axis(axis, c, tail_off);
    let f = |ch: f64| (off_axis(axis, ch, head_off(ch)) - tail).norm() - length;
    // Secant on the head chainage (f' ≈ 1).
    let (mut a, mut b) = (c + length - 0.01, c + length);
    let (mut fa, mut fb) = (f(a), f(b));
    for _ in 0..30 {
        if fb == 0.0 || fb == fa {
            break;
        }
        let next = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = next;
        fb = f(b);
        if fb.abs() < 1e-13 {
            break;
        }
    }
    let dir = (off_axis(axis, b, head_off(b)) - tail).normalize();
    (tail, dir)
}

/// A total-station set-up 40 m behind `tail` along `-dir`, on alternating tunnel walls.
fn station_for(tail: &Vector3<f64>, dir: &Vector3<f64>, n: usize) -> Vector3<f64> {
    let h = Vector3::new(dir.x, dir.y, 0.0).normalize();
    let right = Vector3::new(-h.y, h.x, 0.0);
    let side = if n.is_multiple_of(2) { 1.6 } else { -1.6 };
    (tail - dir * 40.0 + right * side + Vector3::new(0.0, 0.0, 1.1))
        .map(|v| (v * 1e4).round() / 1e4)
}

/// Smooth bounded wander: `Σ a_j sin(2π k / T_j + φ_j)`.
struct Wander {
    terms: Vec<(f64, f64, f64)>,
}

impl Wander {
    /// Amplitudes in degrees, the wander in radians.
    fn new(rng: &mut StdRng, amplitudes_deg: &[f64], periods: (f64, f64)) -> Wander {
        let a: Vec<f64> = amplitudes_deg.iter().map(|a| a.to_radians()).collect();
        Wander::raw(rng, &a, periods)
    }
    /// Amplitudes and wander in the same unit; periods in cycles, from `periods.0` down to
    /// about `periods.1`.
    fn raw(rng: &mut StdRng, amplitudes: &[f64], periods: (f64, f64)) -> Wander {
        let terms = amplitudes
            .iter()
            .enumerate()
            .map(|(j, &a)| {
                let t = periods.0
                    * (periods.1 / periods.0).powf(j as f64 / amplitudes.len().max(1) as f64)
                    * rng.random_range(0.8..1.25);
                (a, t, rng.random_range(0.0..std::f64::consts::TAU))
            })
            .collect();
        Wander { terms }
    }
    fn at(&self, k: f64) -> f64 {
        self.terms
            .iter()
            .map(|&(a, t, phi)| a * (std::f64::consts::TAU * k / t + phi).sin())
            .sum()
    }
}

/// The event plan: events per cycle, bad rows per cycle (both 0-based).
fn plan(cfg: &SimConfig) -> (Vec<Event>, Vec<Option<BadRow>>) {
    let mut rng = StdRng::seed_from_u64(cfg.seed ^ 0x5EED_0001);
    let n = cfg.cycles;
    let mut events = vec![Event::None; n];
    let mut bad = vec![None; n];
    if n < 2 {
        return (events, bad);
    }
    // Cycle 0 stays clean; blunder and bad-row cycles are distinct.
    let special = rand::seq::index::sample(&mut rng, n - 1, cfg.blunders + cfg.bad_rows);
    let kinds = [BadRow::UnknownPrism, BadRow::NaN, BadRow::TimeBackwards];
    for (j, i) in special.iter().enumerate() {
        if j < cfg.blunders {
            events[i + 1] = Event::Blunder {
                prism: rng.random_range(0..cfg.prisms),
            };
        } else {
            bad[i + 1] = Some(kinds[(j - cfg.blunders) % 3]);
        }
    }
    for i in 1..n {
        if events[i] == Event::None
            && bad[i].is_none()
            && cfg.dropouts > 0.0
            && rng.random_bool(cfg.dropouts)
        {
            events[i] = if cfg.prisms >= 3 && rng.random_bool(0.5) {
                Event::MissingPrism {
                    prism: rng.random_range(1..cfg.prisms),
                }
            } else {
                Event::NoInclinometer
            };
        }
    }
    (events, bad)
}

/// Fixed-point number with `dec` decimals and the given decimal separator.
fn push_fixed(buf: &mut Vec<u8>, v: f64, dec: u32, sep: u8) {
    if !v.is_finite() {
        buf.extend_from_slice(b"NaN");
        return;
    }
    let scale = 10u64.pow(dec);
    let r = (v.abs() * scale as f64).round() as u64;
    if v < 0.0 && r != 0 {
        buf.push(b'-');
    }
    push_uint(buf, r / scale, 1);
    if dec > 0 {
        buf.push(sep);
        push_uint(buf, r % scale, dec as usize);
    }
}

/// An unsigned integer with at least `width` digits.
fn push_uint(buf: &mut Vec<u8>, mut v: u64, width: usize) {
    let mut tmp = [0u8; 20];
    let mut i = tmp.len();
    while v > 0 || tmp.len() - i < width {
        i -= 1;
        tmp[i] = b'0' + (v % 10) as u8;
        v /= 10;
    }
    buf.extend_from_slice(&tmp[i..]);
}

/// Civil date of days since 1970-01-01 (H. Hinnant's algorithm).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// Writes times: ISO (`Z`) or seconds since midnight of the start day.
struct TimeFmt {
    kind: SimTime,
    start_ms: i64,
    day0_ms: i64,
    sep: u8,
}

impl TimeFmt {
    /// Time `ms` after the start, with `dec` decimals (`ms` must be a multiple of 10^(3-dec)).
    fn push(&self, buf: &mut Vec<u8>, ms: i64, dec: u32) {
        let abs = self.start_ms + ms;
        let div = 10i64.pow(3 - dec);
        match self.kind {
            SimTime::Numeric => {
                let v = (abs - self.day0_ms) / div;
                let scale = 10i64.pow(dec);
                push_uint(buf, (v / scale) as u64, 1);
                if dec > 0 {
                    buf.push(self.sep);
                    push_uint(buf, (v % scale) as u64, dec as usize);
                }
            }
            SimTime::Iso => {
                let days = abs.div_euclid(86_400_000);
                let in_day = abs.rem_euclid(86_400_000);
                let (y, m, d) = civil_from_days(days);
                push_uint(buf, y as u64, 4);
                buf.push(b'-');
                push_uint(buf, m as u64, 2);
                buf.push(b'-');
                push_uint(buf, d as u64, 2);
                buf.push(b'T');
                let s = in_day / 1000;
                push_uint(buf, (s / 3600) as u64, 2);
                buf.push(b':');
                push_uint(buf, (s / 60 % 60) as u64, 2);
                buf.push(b':');
                push_uint(buf, (s % 60) as u64, 2);
                if dec > 0 {
                    buf.push(b'.');
                    push_uint(buf, ((in_day % 1000) / div) as u64, dec as usize);
                }
                buf.push(b'Z');
            }
        }
    }
}

/// Counts bytes written.
struct Counting<'a, W: Write> {
    inner: &'a mut W,
    bytes: u64,
}

impl<W: Write> Counting<'_, W> {
    fn put(&mut self, buf: &[u8]) -> io::Result<()> {
        self.bytes += buf.len() as u64;
        self.inner.write_all(buf)
    }
}

/// Streams a drive: the total-station log to `ts`, the inclinometer log to `incl`, the truth
/// (one row per cycle) to `truth`. The project file is [`project_json`].
pub fn simulate<T: Write, I: Write, U: Write>(
    cfg: &SimConfig,
    ts: &mut T,
    incl: &mut I,
    truth: &mut U,
) -> io::Result<SimSummary> {
    cfg.check()?;
    let cal = calibration(cfg.prisms);
    let setup = Setup::new(&cal, Model::Rigorous).map_err(|e: CoreError| invalid(e.to_string()))?;
    let frame = &setup.frame;
    let names: Vec<String> = frame.prisms.iter().map(|p| p.name.clone()).collect();
    let (events, bad) = plan(cfg);
    let mut traj_rng = StdRng::seed_from_u64(cfg.seed ^ 0x7AA1_0002);
    let mut noise = StdRng::seed_from_u64(cfg.seed ^ 0x4015_0003);
    let g = cfg.attitude_wander;
    let pitch_w = Wander::new(
        &mut traj_rng,
        &[0.04 * g, 0.025 * g, 0.01 * g],
        (300.0, 12.0),
    );
    let roll_w = Wander::new(
        &mut traj_rng,
        &[0.08 * g, 0.04 * g, 0.015 * g],
        (250.0, 10.0),
    );
    // The sensor's true installation, before and after the step.
    let truth_mounting = |add: [f64; 3]| {
        let t = cfg.true_installation_deg.unwrap_or([PAPER_INCL_DEG; 3]);
        crate::inclinometer::Mounting::new(
            (t[0] + add[0]).to_radians(),
            (t[1] + add[1]).to_radians(),
            (t[2] + add[2]).to_radians(),
            frame.beta,
            Model::Rigorous,
        )
        .map_err(|e| invalid(format!("the true installation: {e}")))
    };
    let mounting_before = truth_mounting([0.0; 3])?;
    let mounting_after = truth_mounting(cfg.step_deg)?;
    let yaw_w = Wander::new(&mut traj_rng, &[0.08, 0.04, 0.015], (400.0, 15.0));
    // A gentle curve: curvature k0 sin(2π s / LAMBDA + φ), radius ≥ 800 m.
    let (k0, lambda, phi) = (
        1.0 / 800.0,
        2400.0,
        traj_rng.random_range(0.0..std::f64::consts::TAU),
    );
    let heading = |s: f64| {
        k0 * lambda / std::f64::consts::TAU
            * (phi.cos() - (std::f64::consts::TAU * s / lambda + phi).cos())
    };
    let axis = design_axis(cfg);
    let axis_wander = AxisWander::new(&mut StdRng::seed_from_u64(cfg.seed ^ 0xA715_0004));

    let (delim, sep) = (cfg.delimiter(), cfg.decimal());
    let start_ms = cfg.start_unix_s * 1000;
    let tf = TimeFmt {
        kind: cfg.time,
        start_ms,
        day0_ms: start_ms.div_euclid(86_400_000) * 86_400_000,
        sep,
    };
    let (dt_ms, incl_dec) = cfg.tick();
    let interval_ms = (cfg.interval_s * 1000.0).round() as i64;
    let sigma_rad = INCL_SIGMA_DEG.to_radians();
    let arcsec = std::f64::consts::PI / 648_000.0;

    let mut ts_out = Counting {
        inner: ts,
        bytes: 0,
    };
    let mut incl_out = Counting {
        inner: incl,
        bytes: 0,
    };
    let d = delim as char;
    let station_cols = if cfg.polar {
        format!("{d}station_x{d}station_y{d}station_z")
    } else {
        String::new()
    };
    ts_out.put(format!("# total-station log, simulated by shieldpose simulate (seed {})\ntime{d}point{d}x{d}y{d}z{station_cols}\n", cfg.seed).as_bytes())?;
    incl_out.put(format!("# inclinometer log, simulated by shieldpose simulate (seed {}), {} Hz\ntime{d}pitch{d}roll\n", cfg.seed, cfg.rate_hz).as_bytes())?;
    truth.write_all(format!("{}\n", truth_columns(cfg).join(",")).as_bytes())?;

    let mut sum = SimSummary {
        cycles: cfg.cycles,
        prism_names: names.clone(),
        ..SimSummary::default()
    };
    let (mut ts_line, mut incl_line) = (2u64, 2u64);
    let mut last_tick: i64 = i64::MIN;
    let mut tail = Vector3::from(PAPER_TAIL);
    let mut station_n = 0usize;
    let mut station = station_for(&tail, &(Vector3::from(PAPER_HEAD) - tail).normalize(), 0);
    let (mut tb, mut ib, mut ub) = (
        Vec::with_capacity(1024),
        Vec::with_capacity(16 * 1024),
        Vec::with_capacity(512),
    );

    for k in 0..cfg.cycles {
        let kf = k as f64;
        let (att, on_axis) = match &axis {
            None => {
                let base_yaw = frame.gamma0 + heading(kf * STEP_M);
                let att = Attitude {
                    yaw: base_yaw + yaw_w.at(kf),
                    pitch: BASE_PITCH_DEG.to_radians() + pitch_w.at(kf),
                    roll: BASE_ROLL_DEG.to_radians() + roll_w.at(kf),
                };
                tail += att.rotation() * Vector3::x() * STEP_M;
                (att, None)
            }
            Some(ax) => {
                // The tail advances along the axis; yaw and pitch are those of the chord to
                // the head, which has its own offsets.
                let c = AXIS_STA_START + AXIS_MARGIN_M + kf * STEP_M;
                let (t, dir) = match &cfg.manoeuvre {
                    None => {
                        let (tail_off, head_off) = axis_wander.at(kf);
                        place_on_axis(ax, c, tail_off, &|_| head_off, frame.length)
                    }
                    Some(m) => {
                        let c_m = manoeuvre_start_chainage(cfg, frame.length);
                        let path = |ch: f64| m.offsets_at(ch, c_m);
                        place_on_axis(ax, c, path(c), &path, frame.length)
                    }
                };
                tail = t;
                let att = Attitude {
                    yaw: dir.y.atan2(dir.x),
                    pitch: dir.z.clamp(-1.0, 1.0).asin(),
                    roll: BASE_ROLL_DEG.to_radians() + roll_w.at(kf),
                };
                (att, Some(ax))
            }
        };
        let r: Matrix3<f64> = att.rotation();
        let axis_dir = r * Vector3::x();
        let head = tail + axis_dir * frame.length;
        if cfg.polar && (tail - station).norm() > 150.0 {
            station_n += 1;
            station = station_for(&tail, &axis_dir, station_n);
        }
        let stepped = cfg.step_at_cycle.is_some_and(|n| k + 1 >= n);
        let mounting = if stepped {
            &mounting_after
        } else {
            &mounting_before
        };
        let (wp, ws) = mounting.forward_readings(&r);
        let event = events[k];
        if event != Event::None {
            sum.events.push((k + 1, event));
        }

        // Prism times (10 ms resolution) and observed coordinates.
        let cycle0 = k as i64 * interval_ms;
        let mut t = cycle0 + noise.random_range(0..200) * 10;
        let mut rows: Vec<(i64, usize, Vector3<f64>)> = Vec::with_capacity(cfg.prisms);
        for (i, p) in frame.prisms.iter().enumerate() {
            if i > 0 {
                t += noise.random_range(350..600) * 10;
            }
            if event == (Event::MissingPrism { prism: i }) {
                continue;
            }
            let truth_q = tail + r * p.xyz;
            let mut q = if cfg.polar {
                let dv = truth_q - station;
                let dist = dv.norm();
                let a = dv.y.atan2(dv.x) + POLAR[0] * arcsec * gauss(&mut noise);
                let z = (dv.z / dist).acos() + POLAR[1] * arcsec * gauss(&mut noise);
                let dd = dist + (POLAR[2] * 1e-3 + POLAR[3] * 1e-6 * dist) * gauss(&mut noise);
                station + dd * Vector3::new(z.sin() * a.cos(), z.sin() * a.sin(), z.cos())
            } else {
                truth_q
                    + Vector3::new(gauss(&mut noise), gauss(&mut noise), gauss(&mut noise))
                        * PRISM_SIGMA_M
            };
            if event == (Event::Blunder { prism: i }) {
                // Mostly vertical: the redundancy of a prism's z is ≈ 2/3, while a horizontal
                // blunder across the shield is largely absorbed by the yaw and the translation
                // (redundancy numbers down to 0.02) and may then pin the wrong prism.
                let up = if noise.random_bool(0.5) { 1.0 } else { -1.0 };
                let dir =
                    Vector3::new(0.3 * gauss(&mut noise), 0.3 * gauss(&mut noise), up).normalize();
                q += dir * BLUNDER_M;
            }
            rows.push((t, i, q));
        }
        let (first_ms, last_ms) = (rows[0].0, rows[rows.len() - 1].0);

        // Total-station rows.
        tb.clear();
        let ts_row = |tb: &mut Vec<u8>, t: i64, name: &str, q: &Vector3<f64>| {
            tf.push(tb, t, 2);
            tb.push(delim);
            tb.extend_from_slice(name.as_bytes());
            for v in [q.x, q.y, q.z] {
                tb.push(delim);
                push_fixed(tb, v, 4, sep);
            }
            if cfg.polar {
                for v in [station.x, station.y, station.z] {
                    tb.push(delim);
                    push_fixed(tb, v, 4, sep);
                }
            }
            tb.push(b'\n');
        };
        for (j, (t, i, q)) in rows.iter().enumerate() {
            ts_row(&mut tb, *t, &names[*i], q);
            ts_line += 1;
            sum.ts_rows += 1;
            if j == 0 && bad[k] == Some(BadRow::UnknownPrism) {
                // Unknown prism, dated after the next good row (order check uses accepted rows).
                let t_bad = rows.get(1).map_or(*t, |r| r.0) + 1000;
                ts_row(&mut tb, t_bad, "P9", q);
                ts_line += 1;
                sum.ts_rows += 1;
                sum.bad_rows.push(BadRowAt {
                    kind: BadRow::UnknownPrism,
                    line: ts_line,
                    cycle: k + 1,
                });
            }
        }
        ts_out.put(&tb)?;

        // Inclinometer rows: one second either side of the prism measurements.
        ib.clear();
        if event != Event::NoInclinometer {
            let lo = ((first_ms - 1000) as f64 / dt_ms as f64).ceil() as i64;
            let hi = (last_ms + 1000).div_euclid(dt_ms);
            let mid = (lo + hi) / 2;
            let incl_row = |ib: &mut Vec<u8>, t: i64, x: [f64; 2], nan_roll: bool| {
                tf.push(ib, t, incl_dec);
                ib.push(delim);
                push_fixed(ib, x[0], 6, sep);
                ib.push(delim);
                if nan_roll {
                    ib.extend_from_slice(b"NaN");
                } else {
                    push_fixed(ib, x[1], 6, sep);
                }
                ib.push(b'\n');
            };
            for tick in lo..=hi {
                let tm = tick * dt_ms;
                if tm <= last_tick {
                    continue;
                }
                last_tick = tm;
                let mut x = [
                    wp + sigma_rad * gauss(&mut noise),
                    ws + sigma_rad * gauss(&mut noise),
                ];
                if noise.random_bool(cfg.spikes) {
                    let m = noise.random_range(10.0..50.0) * sigma_rad;
                    let a: f64 = noise.random_range(0.0..std::f64::consts::TAU);
                    x[0] += m * a.cos();
                    x[1] += m * a.sin();
                }
                incl_row(&mut ib, tm, [x[0].to_degrees(), x[1].to_degrees()], false);
                incl_line += 1;
                sum.incl_rows += 1;
                if tm < first_ms || tm > last_ms {
                    sum.incl_outside += 1;
                }
                if tick == mid {
                    match bad[k] {
                        Some(BadRow::NaN) => incl_row(&mut ib, tm, [x[0].to_degrees(), 0.0], true),
                        Some(BadRow::TimeBackwards) => incl_row(
                            &mut ib,
                            tm - 5000,
                            [wp.to_degrees(), ws.to_degrees()],
                            false,
                        ),
                        _ => continue,
                    }
                    incl_line += 1;
                    sum.incl_rows += 1;
                    sum.bad_rows.push(BadRowAt {
                        kind: bad[k].expect("bad row"),
                        line: incl_line,
                        cycle: k + 1,
                    });
                }
            }
            incl_out.put(&ib)?;
        }

        // Truth, at full precision (comma-delimited whatever the log format).
        ub.clear();
        let id = (k + 1).to_string();
        let _ = write!(ub, "{id},{id},");
        // The reference time as the pipeline reports it (decimal point).
        let tf_dot = TimeFmt { sep: b'.', ..tf };
        tf_dot.push(&mut ub, last_ms, 2);
        for v in [tail.x, tail.y, tail.z, head.x, head.y, head.z] {
            let _ = write!(ub, ",{v}");
        }
        let _ = write!(
            ub,
            ",{},{},{}",
            att.pitch.to_degrees(),
            att.roll.to_degrees(),
            att.yaw_0_360_deg()
        );
        if let Some(ax) = on_axis {
            let mut alarm = false;
            for p in [tail, head] {
                let a = project(&ax.alignment, ax.profile.as_ref(), [p.x, p.y, p.z]).ok_or_else(
                    || invalid(format!("cycle {id}: the shield is outside the design axis")),
                )?;
                let (h, v) = (a.hdev_m * 1e3, a.vdev_m.unwrap_or(0.0) * 1e3);
                alarm |= h.abs() > AXIS_TOLERANCE_MM || v.abs() > AXIS_TOLERANCE_MM;
                let _ = write!(ub, ",{},{h},{v}", a.chainage);
            }
            let _ = write!(ub, ",{}", u8::from(alarm));
        }
        let _ = writeln!(ub, ",{}", event.label(&names));
        truth.write_all(&ub)?;
    }
    sum.ts_bytes = ts_out.bytes;
    sum.incl_bytes = incl_out.bytes;
    Ok(sum)
}

fn gauss(rng: &mut StdRng) -> f64 {
    StandardNormal.sample(rng)
}

/// The whole drive as strings.
pub fn simulate_to_strings(cfg: &SimConfig) -> io::Result<Drive> {
    let (mut ts, mut incl, mut truth) = (Vec::new(), Vec::new(), Vec::new());
    let summary = simulate(cfg, &mut ts, &mut incl, &mut truth)?;
    let s = |v: Vec<u8>| String::from_utf8(v).expect("utf-8");
    Ok(Drive {
        project: project_json(cfg),
        axis: axis_xml(cfg),
        ts: s(ts),
        incl: s(incl),
        truth: s(truth),
        summary,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::{ry, rz};

    #[test]
    fn fixed_and_time_formatting() {
        let mut b = Vec::new();
        push_fixed(&mut b, -0.00004, 4, b'.');
        b.push(b' ');
        push_fixed(&mut b, 28176.00775, 4, b',');
        b.push(b' ');
        push_fixed(&mut b, -1.5, 6, b'.');
        assert_eq!(String::from_utf8(b).unwrap(), "0.0000 28176,0078 -1.500000");
        let tf = TimeFmt {
            kind: SimTime::Iso,
            start_ms: 1_758_008_700_000,
            day0_ms: 0,
            sep: b'.',
        };
        let mut b = Vec::new();
        tf.push(&mut b, 18_850, 2);
        assert_eq!(String::from_utf8(b).unwrap(), "2025-09-16T07:45:18.85Z");
        let tf = TimeFmt {
            kind: SimTime::Numeric,
            start_ms: 1_758_008_700_000,
            day0_ms: 1_757_980_800_000,
            sep: b',',
        };
        let mut b = Vec::new();
        tf.push(&mut b, 18_800, 1);
        assert_eq!(String::from_utf8(b).unwrap(), "27918,8");
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
    }

    #[test]
    fn deterministic_for_a_seed() {
        let cfg = SimConfig {
            cycles: 20,
            blunders: 2,
            bad_rows: 3,
            dropouts: 0.2,
            ..SimConfig::default()
        };
        let a = simulate_to_strings(&cfg).unwrap();
        let b = simulate_to_strings(&cfg).unwrap();
        assert_eq!(
            (a.ts.as_str(), a.incl.as_str(), a.truth.as_str()),
            (b.ts.as_str(), b.incl.as_str(), b.truth.as_str())
        );
        let c = simulate_to_strings(&SimConfig { seed: 2, ..cfg }).unwrap();
        assert_ne!(a.incl, c.incl);
    }

    #[test]
    fn forward_model_round_trip() {
        // The calibration survey rebuilds the same shield frame.
        let cal = calibration(5);
        let frame = ShieldFrame::from_survey(&cal.survey).unwrap();
        assert_eq!(frame.prisms.len(), 5);
        assert!((frame.length - 6.88006).abs() < 1e-5);
        let e = rz(frame.gamma0) * ry(-frame.beta);
        assert!((e - frame.e).amax() < 1e-12);
    }
}
