//! The `shieldpose` command line: a thin layer over the library.

use clap::{Parser, Subcommand};
use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{Pipeline, StreamOutputs};
use std::io::{IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// ShieldPose: TBM shield attitude from prisms and an inclinometer (Pan & Fan 2018).
#[derive(Parser)]
#[command(name = "shieldpose", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

// Parsed once per run: the size of `Solve`'s options does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Subcommand)]
enum Command {
    /// Solve one cycle given as single-cycle JSON (formats.md) and print the result JSON.
    Cycle {
        /// The single-cycle JSON file (a fusion vector file works as is).
        file: PathBuf,
    },
    /// Solve every cycle of a total-station log with an inclinometer log (formats.md).
    Solve {
        /// The project file (shieldpose-project/1).
        #[arg(long)]
        project: PathBuf,
        /// The total-station log (CSV).
        #[arg(long)]
        total_station: PathBuf,
        /// The inclinometer log (CSV), streamed.
        #[arg(long)]
        inclinometer: PathBuf,
        /// The results CSV to write.
        #[arg(long)]
        out: PathBuf,
        /// The residuals CSV to write.
        #[arg(long)]
        residuals: Option<PathBuf>,
        /// A JSON export of everything.
        #[arg(long)]
        json: Option<PathBuf>,
        /// The printable HTML report (formats.md "HTML report").
        #[arg(long)]
        report: Option<PathBuf>,
        /// The report's language.
        #[arg(long, default_value = "en", value_parser = ["en", "zh"])]
        lang: String,
        /// The design axis (LandXML 1.2 or chainage,x,y,z CSV): adds the design-axis columns.
        #[arg(long)]
        design_axis: Option<PathBuf>,
        /// The LandXML alignment to use (default: the first).
        #[arg(long, requires = "design_axis")]
        alignment: Option<String>,
        #[command(flatten)]
        steering: cli_steering::SteeringArgs,
    },
    /// Write a simulated drive (project.json, ts.csv, incl.csv, truth.csv) into a folder.
    Simulate(sim_cli::SimulateArgs),
    /// Show how a log is read: delimiter, header, columns and their roles, times, first rows.
    Inspect(cli_inspect::InspectArgs),
    /// Check the project's inclinometer installation against the drive (formats.md 1.1).
    Calibrate(cli_calibrate::CalibrateArgs),
}

/// Bytes per inclinometer chunk.
const CHUNK: usize = 1 << 20;

mod cli_calibrate;
mod cli_inspect;
mod cli_outputs;
mod cli_signal;
mod cli_stdio;
mod sim_cli;
// The steering outputs of `solve` (issue 13).
mod cli_steering;

use cli_outputs::OutputSet;
use cli_stdio::{err_line, out_text};

fn main() -> ExitCode {
    let cli = Cli::parse();
    cli_signal::install();
    match cli.command {
        Command::Simulate(args) => sim_cli::run(&args),
        Command::Inspect(args) => cli_inspect::run(&args),
        Command::Calibrate(args) => cli_calibrate::run(&args),
        Command::Cycle { file } => cycle(&file),
        Command::Solve {
            project,
            total_station,
            inclinometer,
            out,
            residuals,
            json,
            report,
            lang,
            design_axis,
            alignment,
            steering,
        } => {
            let inputs = Inputs {
                project: &project,
                ts: &total_station,
                incl: &inclinometer,
                axis: design_axis.as_deref(),
                alignment: alignment.as_deref(),
            };
            let files = Files {
                out: &out,
                residuals: residuals.as_deref(),
                json: json.as_deref(),
                report: report.as_deref(),
                report_options: shieldpose::pipeline::ReportOptions {
                    lang: lang.parse().unwrap_or_default(),
                    axis_file: design_axis.as_deref().map(|p| p.display().to_string()),
                    axis_unit: None,
                },
                steering: &steering,
            };
            solve(&inputs, &files)
        }
    }
}

/// `shieldpose cycle FILE`: the result JSON on stdout (a closed pipe or a full disk ends the
/// run quietly with status 2).
fn cycle(file: &Path) -> ExitCode {
    let text = match std::fs::read_to_string(file) {
        Ok(t) => t,
        Err(e) => return err_line(&format!("{}: {e}", file.display())),
    };
    match shieldpose::single_cycle::solve_str(&text) {
        Ok(out) => out_text(&format!("{out}\n")),
        Err(e) => err_line(&format!("{}: {e}", file.display())),
    }
}

/// The files `solve` reads.
struct Inputs<'a> {
    project: &'a Path,
    ts: &'a Path,
    incl: &'a Path,
    axis: Option<&'a Path>,
    alignment: Option<&'a str>,
}

/// The files `solve` writes.
struct Files<'a> {
    out: &'a Path,
    residuals: Option<&'a Path>,
    json: Option<&'a Path>,
    report: Option<&'a Path>,
    report_options: shieldpose::pipeline::ReportOptions,
    steering: &'a cli_steering::SteeringArgs,
}

/// `shieldpose solve`: every output is planned (an output naming an input or another output
/// is refused before anything is read), written to temporary files, and renamed into place only
/// when the whole run succeeded (formats.md "Safe outputs").
fn solve(inputs: &Inputs, files: &Files) -> ExitCode {
    let ins: Vec<&Path> = [
        Some(inputs.project),
        Some(inputs.ts),
        Some(inputs.incl),
        inputs.axis,
        files.steering.rings.as_deref(),
    ]
    .into_iter()
    .flatten()
    .collect();
    let outs: Vec<&Path> = [Some(files.out), files.residuals, files.json, files.report]
        .into_iter()
        .flatten()
        .chain(files.steering.outputs())
        .collect();
    let mut set = match OutputSet::plan(&ins, &outs) {
        Ok(s) => s,
        Err(e) => return err_line(&e.to_string()),
    };
    match run(inputs, files, &mut set) {
        Ok(stderr_text) => {
            // The outputs are complete: they are kept even when stderr cannot take the summary.
            let committed = set.commit();
            let printed = cli_stdio::err_text(&stderr_text);
            match committed {
                Err(e) => err_line(&e.to_string()),
                Ok(()) => printed,
            }
        }
        Err(message) => {
            set.abort();
            err_line(&message)
        }
    }
}

/// Reads and parses the design axis; errors are `PATH:LINE: REASON` with PATH as given (a file
/// that cannot be read at all is reported at line 1).
fn read_axis(
    path: &Path,
    alignment: Option<&str>,
    linear_unit: Option<shieldpose::design_axis::LinearUnit>,
) -> Result<DesignAxis, String> {
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| format!("{name}:1: cannot read the design axis: {e}"))?;
    let opts = shieldpose::design_axis::AxisOptions {
        alignment: alignment.map(str::to_string),
        linear_unit,
    };
    DesignAxis::parse_with(&bytes, &name, &opts).map_err(|e| e.to_string())
}

fn at(p: &Path) -> impl Fn(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", p.display())
}

/// Reads into `buf`, retrying on EINTR.
fn read_chunk(f: &mut std::fs::File, path: &Path, buf: &mut [u8]) -> Result<usize, String> {
    loop {
        match f.read(buf) {
            Ok(n) => return Ok(n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(at(path)(e)),
        }
    }
}

/// Streams the run into the planned outputs: results and residual rows are written as the
/// cycles are solved, the JSON cycle objects go to a scratch file (the document's summary comes
/// first and is known at the end). Returns the stderr text.
fn run(inputs: &Inputs, files: &Files, set: &mut OutputSet) -> Result<String, String> {
    let project_text = std::fs::read_to_string(inputs.project).map_err(at(inputs.project))?;
    let mut p = Pipeline::from_project_json(
        &project_text,
        &inputs.ts.display().to_string(),
        &inputs.incl.display().to_string(),
    )
    .map_err(|e| e.located(&inputs.project.display().to_string()))?;
    if let Some(axis) = inputs.axis {
        let a = read_axis(axis, inputs.alignment, p.linear_unit())?;
        p.set_design_axis(a).map_err(|e| e.to_string())?;
    }
    let mut ts_file = std::fs::File::open(inputs.ts).map_err(at(inputs.ts))?;
    let mut incl_file = std::fs::File::open(inputs.incl).map_err(at(inputs.incl))?;
    let size = incl_file.metadata().map(|m| m.len()).unwrap_or(0);
    // Output indices follow the order of `solve`'s plan.
    let mut next = 0usize;
    let mut index = |present: bool| {
        present.then(|| {
            next += 1;
            next - 1
        })
    };
    let (i_out, i_res, i_json, i_report) = (
        index(true),
        index(files.residuals.is_some()),
        index(files.json.is_some()),
        index(files.report.is_some()),
    );
    let open = |set: &mut OutputSet, i: Option<usize>| {
        i.map(|i| set.open(i).map_err(|e| e.to_string()))
            .transpose()
    };
    let scratch = i_json
        .map(|i| set.scratch(i).map_err(|e| e.to_string()))
        .transpose()?;
    let json_cycles = scratch
        .as_ref()
        .map(|(_, f)| f.try_clone().map_err(|e| e.to_string()))
        .transpose()?
        .map(|f| Box::new(std::io::BufWriter::with_capacity(1 << 16, f)) as Box<dyn Write + Send>);
    let outputs = StreamOutputs {
        results: open(set, i_out)?,
        residuals: open(set, i_res)?,
        json_cycles,
        report: files.report.is_some(),
    };
    p.stream(outputs).map_err(|e| e.to_string())?;
    let (i_steer, i_table) = (
        index(files.steering.steering.is_some()),
        index(files.steering.ring_table.is_some()),
    );
    let rings = files.steering.read_rings()?;
    files
        .steering
        .attach(&mut p, rings, open(set, i_steer)?, open(set, i_table)?)?;
    let mut buf = vec![0u8; CHUNK];
    loop {
        let n = read_chunk(&mut ts_file, inputs.ts, &mut buf)?;
        if n == 0 {
            break;
        }
        p.push_total_station(&buf[..n]).map_err(|e| e.to_string())?;
    }
    p.end_total_station().map_err(|e| e.to_string())?;
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(size);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {bytes}/{total_bytes} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    loop {
        let n = read_chunk(&mut incl_file, inputs.incl, &mut buf)?;
        if n == 0 {
            break;
        }
        p.push_inclinometer(&buf[..n]).map_err(|e| e.to_string())?;
        if let Some(b) = &bar {
            b.inc(n as u64);
            b.set_message(format!("{}/{} cycles", p.cycles_solved(), p.cycle_count()));
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let summary = p.finish_streaming().map_err(|e| e.to_string())?;
    if let (Some(i), Some((scratch_path, _))) = (i_json, &scratch) {
        let mut cycles = std::fs::File::open(scratch_path).map_err(at(scratch_path))?;
        let mut w = set.open(i).map_err(|e| e.to_string())?;
        let path = files.json.unwrap_or(scratch_path);
        summary
            .write_json(&mut cycles, &mut w)
            .and_then(|_| w.flush())
            .map_err(at(path))?;
    }
    if let (Some(i), Some(path)) = (i_report, files.report) {
        let mut w = set.open(i).map_err(|e| e.to_string())?;
        let html = summary
            .report_html_with(&files.report_options)
            .unwrap_or_default();
        w.write_all(html.as_bytes())
            .and_then(|_| w.flush())
            .map_err(at(path))?;
    }
    Ok(summary.stderr_text())
}
