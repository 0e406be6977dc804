//! The `shieldpose` command line: a thin layer over the library.

use clap::{Parser, Subcommand};
use shieldpose::design_axis::DesignAxis;
use shieldpose::pipeline::{Output, Pipeline};
use std::io::{IsTerminal, Read};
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
}

/// Bytes per inclinometer chunk.
const CHUNK: usize = 1 << 20;

mod sim_cli;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Simulate(args) => sim_cli::run(&args),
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
        Command::Solve { project, total_station, inclinometer, out, residuals, json, report, design_axis, alignment } => {
            let axis = match design_axis.as_deref().map(|p| read_axis(p, alignment.as_deref())).transpose() {
                Ok(a) => a,
                Err(e) => {
                    eprintln!("{e}");
                    return ExitCode::from(2);
                }
            };
            let output = match run(&project, &total_station, &inclinometer, axis) {
                Ok(o) => o,
                Err(e) => {
                    eprintln!("{e}");
                    return ExitCode::from(2);
                }
            };
            eprint!("{}", output.stderr_text());
            let mut files: Vec<(&Path, String)> = vec![(&out, output.results_csv())];
            if let Some(p) = &residuals {
                files.push((p, output.residuals_csv()));
            }
            if let Some(p) = &json {
                files.push((p, output.json()));
            }
            if let Some(p) = &report {
                files.push((p, output.report_html()));
            }
            for (path, text) in files {
                if let Err(e) = std::fs::write(path, text) {
                    eprintln!("{}: {e}", path.display());
                    return ExitCode::from(2);
                }
            }
            ExitCode::SUCCESS
        }
    }
}

/// Reads and parses the design axis; errors are `PATH:LINE: REASON` with PATH as given (a file
/// that cannot be read at all is reported at line 1).
fn read_axis(path: &Path, alignment: Option<&str>) -> Result<DesignAxis, String> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| format!("{name}:1: cannot read the design axis: {e}"))?;
    DesignAxis::parse(&bytes, &name, alignment).map_err(|e| e.to_string())
}

fn run(project: &Path, ts: &Path, incl: &Path, axis: Option<DesignAxis>) -> Result<Output, String> {
    fn at(p: &Path) -> impl Fn(std::io::Error) -> String + '_ {
        move |e| format!("{}: {e}", p.display())
    }
    let project_text = std::fs::read_to_string(project).map_err(at(project))?;
    let ts_bytes = std::fs::read(ts).map_err(at(ts))?;
    let mut file = std::fs::File::open(incl).map_err(at(incl))?;
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    let mut p = Pipeline::from_project_json(&project_text, &ts.display().to_string(), &incl.display().to_string())
        .map_err(|e| format!("{}: {e}", project.display()))?;
    if let Some(a) = axis {
        p.set_design_axis(a).map_err(|e| e.to_string())?;
    }
    p.push_total_station(&ts_bytes).map_err(|e| e.to_string())?;
    p.end_total_station().map_err(|e| e.to_string())?;
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(size);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {bytes}/{total_bytes} {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let mut buf = vec![0u8; CHUNK];
    loop {
        let n = match file.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(at(incl)(e)),
        };
        p.push_inclinometer(&buf[..n]).map_err(|e| e.to_string())?;
        if let Some(b) = &bar {
            b.inc(n as u64);
            b.set_message(format!("{}/{} cycles", p.cycles_solved(), p.cycle_count()));
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    p.finish().map_err(|e| e.to_string())
}
