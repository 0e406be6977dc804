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
        /// An HTML report (summary and results table).
        #[arg(long)]
        report: Option<PathBuf>,
        /// The design axis (LandXML 1.2 or chainage,x,y,z CSV): adds the design-axis columns.
        #[arg(long)]
        design_axis: Option<PathBuf>,
        /// The LandXML alignment to use (default: the first).
        #[arg(long, requires = "design_axis")]
        alignment: Option<String>,
    },
    /// Write a simulated drive (project.json, ts.csv, incl.csv, truth.csv) into a folder.
    Simulate(sim_cli::SimulateArgs),
    /// Show how a log is read: delimiter, header, columns and their roles, times, first rows.
    Inspect(cli_inspect::InspectArgs),
}

/// Bytes per inclinometer chunk.
const CHUNK: usize = 1 << 20;

mod cli_inspect;
mod sim_cli;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Simulate(args) => sim_cli::run(&args),
        Command::Inspect(args) => cli_inspect::run(&args),
        Command::Cycle { file } => {
            let text = match std::fs::read_to_string(&file) {
                Ok(t) => t,
                Err(e) => {
                    eprintln!("{}: {e}", file.display());
                    return ExitCode::from(2);
                }
            };
            match shieldpose::single_cycle::solve_str(&text) {
                Ok(out) => {
                    println!("{out}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("{}: {e}", file.display());
                    ExitCode::FAILURE
                }
            }
        }
        Command::Solve {
            project,
            total_station,
            inclinometer,
            out,
            residuals,
            json,
            report,
            design_axis,
            alignment,
        } => {
            let axis = match design_axis
                .as_deref()
                .map(|p| read_axis(p, alignment.as_deref()))
                .transpose()
            {
                Ok(a) => a,
                Err(e) => {
                    eprintln!("{e}");
                    return ExitCode::from(2);
                }
            };
            let files = Files {
                out: &out,
                residuals: residuals.as_deref(),
                json: json.as_deref(),
                report: report.as_deref(),
            };
            match run(&project, &total_station, &inclinometer, axis, &files) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    // No partly written outputs are left behind.
                    if e.written {
                        for p in [Some(files.out), files.residuals, files.json, files.report]
                            .into_iter()
                            .flatten()
                        {
                            let _ = std::fs::remove_file(p);
                        }
                        if let Some(j) = files.json {
                            let _ = std::fs::remove_file(json_tmp(j));
                        }
                    }
                    eprintln!("{}", e.message);
                    ExitCode::from(2)
                }
            }
        }
    }
}

/// The files `solve` writes.
struct Files<'a> {
    out: &'a Path,
    residuals: Option<&'a Path>,
    json: Option<&'a Path>,
    report: Option<&'a Path>,
}

/// Reads and parses the design axis; errors are `PATH:LINE: REASON` with PATH as given (a file
/// that cannot be read at all is reported at line 1).
fn read_axis(path: &Path, alignment: Option<&str>) -> Result<DesignAxis, String> {
    let name = path.display().to_string();
    let bytes =
        std::fs::read(path).map_err(|e| format!("{name}:1: cannot read the design axis: {e}"))?;
    DesignAxis::parse(&bytes, &name, alignment).map_err(|e| e.to_string())
}

/// A failed run: the message, and whether output files had been created.
struct Failed {
    message: String,
    written: bool,
}

fn json_tmp(j: &Path) -> PathBuf {
    let mut name = j.file_name().unwrap_or_default().to_os_string();
    name.push(".cycles.tmp");
    j.with_file_name(name)
}

fn create(p: &Path) -> Result<Box<dyn Write + Send>, String> {
    let f = std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?;
    Ok(Box::new(std::io::BufWriter::with_capacity(1 << 16, f)))
}

/// Streams the run: results and residual rows are written as the cycles are solved, the JSON
/// cycle objects go to a temporary file next to the JSON file (the document's summary comes
/// first and is known at the end), and the stderr text is printed at the end.
fn run(
    project: &Path,
    ts: &Path,
    incl: &Path,
    axis: Option<DesignAxis>,
    files: &Files,
) -> Result<(), Failed> {
    let mut written = false;
    run_streaming(project, ts, incl, axis, files, &mut written)
        .map_err(|message| Failed { message, written })
}

fn run_streaming(
    project: &Path,
    ts: &Path,
    incl: &Path,
    axis: Option<DesignAxis>,
    files: &Files,
    written: &mut bool,
) -> Result<(), String> {
    fn at(p: &Path) -> impl Fn(std::io::Error) -> String + '_ {
        move |e| format!("{}: {e}", p.display())
    }
    let project_text = std::fs::read_to_string(project).map_err(at(project))?;
    let mut ts_file = std::fs::File::open(ts).map_err(at(ts))?;
    let mut file = std::fs::File::open(incl).map_err(at(incl))?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut p = Pipeline::from_project_json(
        &project_text,
        &ts.display().to_string(),
        &incl.display().to_string(),
    )
    .map_err(|e| format!("{}: {e}", project.display()))?;
    if let Some(a) = axis {
        p.set_design_axis(a).map_err(|e| e.to_string())?;
    }
    let json_tmp = files.json.map(json_tmp);
    *written = true;
    let outputs = StreamOutputs {
        results: Some(create(files.out)?),
        residuals: files.residuals.map(create).transpose()?,
        json_cycles: json_tmp.as_deref().map(create).transpose()?,
        report: files.report.is_some(),
    };
    p.stream(outputs).map_err(|e| e.to_string())?;
    let mut buf = vec![0u8; CHUNK];
    let read = |f: &mut std::fs::File, path: &Path, buf: &mut [u8]| loop {
        match f.read(buf) {
            Ok(n) => return Ok(n),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(at(path)(e)),
        }
    };
    loop {
        let n = read(&mut ts_file, ts, &mut buf)?;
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
        let n = read(&mut file, incl, &mut buf)?;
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
    eprint!("{}", summary.stderr_text());
    if let (Some(path), Some(tmp)) = (files.json, &json_tmp) {
        let mut cycles = std::fs::File::open(tmp).map_err(at(tmp))?;
        let mut w = create(path)?;
        summary
            .write_json(&mut cycles, &mut w)
            .and_then(|_| w.flush())
            .map_err(at(path))?;
        let _ = std::fs::remove_file(tmp);
    }
    if let Some(path) = files.report {
        std::fs::write(path, summary.report_html().unwrap_or_default()).map_err(at(path))?;
    }
    Ok(())
}
