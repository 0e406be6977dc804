//! `shieldpose simulate`: the files of a simulated drive (the library's `simulate` module does
//! the work; this only opens the files).

use clap::{Args, ValueEnum};
use shieldpose::simulate::{axis_xml, project_json, simulate, SimConfig, SimFormat, SimTime};
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Clone, Copy, ValueEnum)]
pub enum FormatArg {
    Comma,
    SemicolonDecimalComma,
    Tab,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum TimeArg {
    Iso,
    Numeric,
}

#[derive(Args)]
pub struct SimulateArgs {
    /// Output folder (created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Number of cycles (86400 at 30 s is a 30-day drive).
    #[arg(long, default_value_t = 60)]
    cycles: usize,
    /// Random seed: the same seed gives the same files.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Number of prisms (2..8).
    #[arg(long, default_value_t = 3)]
    prisms: usize,
    /// Seconds between cycles.
    #[arg(long, default_value_t = 30.0)]
    interval_s: f64,
    /// Inclinometer sampling rate, Hz.
    #[arg(long, default_value_t = 10.0)]
    rate_hz: f64,
    /// Probability of a 10–50 σ spike per inclinometer sample.
    #[arg(long, default_value_t = 0.05)]
    spikes: f64,
    /// Probability that a cycle is a dropout (no inclinometer samples, or one prism fewer).
    #[arg(long, default_value_t = 0.0)]
    dropouts: f64,
    /// Number of cycles with a 120 mm blunder on one prism.
    #[arg(long, default_value_t = 0)]
    blunders: usize,
    /// Number of bad rows (unknown prism, NaN, time going backwards, in turn).
    #[arg(long, default_value_t = 0)]
    bad_rows: usize,
    /// Delimiter and decimal separator of the logs.
    #[arg(long, value_enum, default_value_t = FormatArg::Comma)]
    format: FormatArg,
    /// Times as ISO 8601 or as seconds.
    #[arg(long, value_enum, default_value_t = TimeArg::Iso)]
    time: TimeArg,
    /// Polar total-station errors (1", 1", 1 mm + 1.5 ppm) with station_* columns.
    #[arg(long)]
    polar: bool,
    /// No design axis: the shield drives a free curve, and neither axis.xml nor the project's
    /// `design_axis` nor the true deviations in truth.csv are written. By default the drive
    /// follows a line-clothoid-arc-clothoid-line axis with a parabolic vertical curve, written
    /// as axis.xml (solve with `--design-axis axis.xml`; alarm tolerance 50 mm).
    #[arg(long)]
    no_axis: bool,
    /// The sensor's true calibration reading omega_p (degrees) apart from the project's 0.1°
    /// (the project file keeps 0.1°: a wrong installation for `shieldpose calibrate` to find).
    #[arg(long, allow_negative_numbers = true)]
    true_omega_p_deg: Option<f64>,
    /// The true omega_s (degrees), as above.
    #[arg(long, allow_negative_numbers = true)]
    true_omega_s_deg: Option<f64>,
    /// The true theta (degrees), as above.
    #[arg(long, allow_negative_numbers = true)]
    true_theta_deg: Option<f64>,
    /// A step in the true installation from this cycle (1-based) on: a knocked sensor.
    #[arg(long)]
    step_at_cycle: Option<usize>,
    /// The step's change of omega_p (degrees).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    step_omega_p_deg: f64,
    /// The step's change of omega_s (degrees).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    step_omega_s_deg: f64,
    /// The step's change of theta (degrees).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    step_theta_deg: f64,
    /// Scale of the pitch/roll wander (1: about ±0.15°); larger ranges determine theta better.
    #[arg(long, default_value_t = 1.0)]
    attitude_wander: f64,
    /// A steering manoeuvre with known truth (docs/steering.md): a straight axis, the shield
    /// parallel to it at --manoeuvre-offset-mm until this cycle (1-based), where the head
    /// starts to curve at --manoeuvre-mm-per-m relative to the axis.
    #[arg(long)]
    manoeuvre_at_cycle: Option<usize>,
    /// The offsets before the manoeuvre, `H,V` in mm (right, up).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, default_values_t = [30.0, -20.0])]
    manoeuvre_offset_mm: Vec<f64>,
    /// The manoeuvre's curvature, `H,V` in mm/m per m (2 is a radius of 500 m; right, up).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true, default_values_t = [2.0, -1.0])]
    manoeuvre_mm_per_m: Vec<f64>,
}

/// The two values of a `H,V` option (NaN, refused by the check, unless there are two).
fn pair(v: &[f64]) -> [f64; 2] {
    match v {
        [h, w] => [*h, *w],
        _ => [f64::NAN; 2],
    }
}

pub fn run(a: &SimulateArgs) -> ExitCode {
    let cfg = SimConfig {
        cycles: a.cycles,
        seed: a.seed,
        prisms: a.prisms,
        interval_s: a.interval_s,
        rate_hz: a.rate_hz,
        spikes: a.spikes,
        dropouts: a.dropouts,
        blunders: a.blunders,
        bad_rows: a.bad_rows,
        format: match a.format {
            FormatArg::Comma => SimFormat::Comma,
            FormatArg::SemicolonDecimalComma => SimFormat::SemicolonDecimalComma,
            FormatArg::Tab => SimFormat::Tab,
        },
        time: match a.time {
            TimeArg::Iso => SimTime::Iso,
            TimeArg::Numeric => SimTime::Numeric,
        },
        polar: a.polar,
        axis: !a.no_axis,
        true_installation_deg: (a.true_omega_p_deg.is_some()
            || a.true_omega_s_deg.is_some()
            || a.true_theta_deg.is_some())
        .then(|| {
            let p = SimConfig::default().project_installation_deg();
            [
                a.true_omega_p_deg.unwrap_or(p[0]),
                a.true_omega_s_deg.unwrap_or(p[1]),
                a.true_theta_deg.unwrap_or(p[2]),
            ]
        }),
        step_at_cycle: a.step_at_cycle,
        step_deg: [a.step_omega_p_deg, a.step_omega_s_deg, a.step_theta_deg],
        attitude_wander: a.attitude_wander,
        manoeuvre: a
            .manoeuvre_at_cycle
            .map(|at_cycle| shieldpose::simulate::Manoeuvre {
                at_cycle,
                offset_mm: pair(&a.manoeuvre_offset_mm),
                mm_per_m_per_m: pair(&a.manoeuvre_mm_per_m),
            }),
        ..SimConfig::default()
    };
    match write_all(&cfg, &a.out) {
        Ok(s) => crate::cli_stdio::err_text(&format!(
            "{}: {} cycles, ts.csv {} rows ({} bytes), incl.csv {} rows ({} bytes), {} events, {} bad rows{}\n",
                a.out.display(),
                s.cycles,
                s.ts_rows,
                s.ts_bytes,
                s.incl_rows,
                s.incl_bytes,
                s.events.len(),
                s.bad_rows.len(),
                if cfg.axis { ", design axis axis.xml" } else { "" }
        )),
        Err(e) => crate::cli_stdio::err_line(&format!("shieldpose simulate: {e}")),
    }
}

fn write_all(
    cfg: &SimConfig,
    out: &std::path::Path,
) -> Result<shieldpose::simulate::SimSummary, String> {
    let at = |p: &std::path::Path| {
        let p = p.display().to_string();
        move |e: std::io::Error| format!("{p}: {e}")
    };
    cfg.check().map_err(|e| e.to_string())?;
    std::fs::create_dir_all(out).map_err(at(out))?;
    let path = |n: &str| out.join(n);
    let create = |n: &str| {
        std::fs::File::create(path(n))
            .map(|f| BufWriter::with_capacity(1 << 20, f))
            .map_err(at(&path(n)))
    };
    let (mut ts, mut incl, mut truth) =
        (create("ts.csv")?, create("incl.csv")?, create("truth.csv")?);
    let summary = simulate(cfg, &mut ts, &mut incl, &mut truth).map_err(|e| e.to_string())?;
    for (n, w) in [
        ("ts.csv", &mut ts),
        ("incl.csv", &mut incl),
        ("truth.csv", &mut truth),
    ] {
        w.flush().map_err(at(&path(n)))?;
    }
    std::fs::write(path("project.json"), project_json(cfg)).map_err(at(&path("project.json")))?;
    if let Some(xml) = axis_xml(cfg) {
        std::fs::write(path("axis.xml"), xml).map_err(at(&path("axis.xml")))?;
    }
    Ok(summary)
}
