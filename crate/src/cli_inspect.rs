//! `shieldpose inspect FILE [--project P] [--log total-station|inclinometer] [--json]`: what the
//! readers see in a log (the core's [`shieldpose::pipeline::inspect`]), so that a user can write
//! the project's `import` mapping. The file is streamed.

use shieldpose::pipeline::import::LogKind;
use shieldpose::pipeline::inspect::{inspector, Inspection};
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `inspect`.
#[derive(clap::Args)]
pub struct InspectArgs {
    /// The log to inspect (CSV or a Nivel log).
    pub file: PathBuf,
    /// A project file: its `import` mapping is used to read the log.
    #[arg(long)]
    pub project: Option<PathBuf>,
    /// Which log it is (default: guessed from the project's mapping or the header).
    #[arg(long, value_parser = ["total-station", "inclinometer"])]
    pub log: Option<String>,
    /// Print the findings as JSON (for the app).
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: &InspectArgs) -> ExitCode {
    match inspect(a) {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            if out
                .write_all(text.as_bytes())
                .and_then(|_| out.flush())
                .is_err()
            {
                return ExitCode::from(2);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "{e}");
            ExitCode::from(2)
        }
    }
}

fn inspect(a: &InspectArgs) -> Result<String, String> {
    let name = a.file.display().to_string();
    let project = match &a.project {
        Some(p) => Some(std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?),
        None => None,
    };
    let kind = a.log.as_deref().map(|l| match l {
        "inclinometer" => LogKind::Inclinometer,
        _ => LogKind::TotalStation,
    });
    let mut ins = inspector(project.as_deref(), kind).map_err(|e| {
        let p = a.project.as_ref().map(|p| p.display().to_string());
        format!("{}: {e}", p.unwrap_or_default())
    })?;
    let mut f = std::fs::File::open(&a.file).map_err(|e| format!("{name}: {e}"))?;
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = match f.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(format!("{name}: {e}")),
        };
        ins.push(&buf[..n]).map_err(|e| located(&name, e))?;
    }
    let r = ins.finish().map_err(|e| located(&name, e))?;
    Ok(if a.json {
        let mut s = serde_json::to_string_pretty(&r).map_err(|e| e.to_string())?;
        s.push('\n');
        s
    } else {
        text(&name, &r)
    })
}

fn located(name: &str, e: shieldpose::pipeline::PipelineError) -> String {
    e.to_string().replace("the log", name)
}

/// The human-readable report.
fn text(name: &str, r: &Inspection) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let delim = match r.delimiter.as_str() {
        "\t" => "tab".to_string(),
        d => format!("'{d}'"),
    };
    let _ = writeln!(s, "{name}: {} log", r.log.replace('_', "-"));
    let _ = writeln!(s, "delimiter: {delim}");
    let _ = writeln!(s, "decimal: '{}'", r.decimal);
    match r.header_line {
        Some(l) => {
            let _ = writeln!(s, "header: line {l}");
        }
        None => {
            let _ = writeln!(s, "header: none");
        }
    }
    let _ = writeln!(
        s,
        "columns ({}):",
        if r.mapped {
            "roles from the project's import mapping"
        } else {
            "roles guessed from the names"
        }
    );
    for c in &r.columns {
        let _ = writeln!(
            s,
            "  {:>3}  {:<24} {}",
            c.number,
            c.name.as_deref().unwrap_or("-"),
            c.role.unwrap_or("-")
        );
    }
    if !r.nodes.is_empty() {
        let _ = writeln!(s, "nodes: {}", r.nodes.join(", "));
    }
    let _ = writeln!(s, "time: {}", r.time_kind.unwrap_or("none readable"));
    if let (Some(a), Some(b)) = (&r.first_time, &r.last_time) {
        let _ = writeln!(s, "first time: {a}");
        let _ = writeln!(s, "last time: {b}");
    }
    if r.unreadable_times > 0 {
        let _ = writeln!(s, "rows with an unreadable time: {}", r.unreadable_times);
    }
    let _ = writeln!(s, "rows: {}", r.rows);
    if let Some(o) = &r.measuring_order {
        let _ = writeln!(s, "measuring order: {}", o.join(" "));
    }
    let _ = writeln!(s, "first rows:");
    for row in &r.first_rows {
        match (&row.fields, &row.problem) {
            (Some(f), _) => {
                let _ = writeln!(s, "  {:>6}: {}", row.line, f.join(" | "));
            }
            (None, p) => {
                let _ = writeln!(s, "  {:>6}: ({})", row.line, p.as_deref().unwrap_or(""));
            }
        }
    }
    s
}
