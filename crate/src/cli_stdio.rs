//! Writing to stdout and stderr without panicking: a closed pipe or a full disk ends the run
//! quietly with status 2 (formats.md 1.1 "Safe outputs"). `println!`/`eprintln!` would panic.

use std::io::Write;
use std::process::ExitCode;

/// Exit status for invalid input, usage and I/O errors.
pub const FAILED: u8 = 2;

/// Writes `text` to stdout: success, or status 2 when stdout cannot take it.
pub fn out_text(text: &str) -> ExitCode {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(_) => ExitCode::from(FAILED),
    }
}

/// Writes `text` to stderr: success, or status 2 when stderr cannot take it.
pub fn err_text(text: &str) -> ExitCode {
    let mut err = std::io::stderr().lock();
    match err.write_all(text.as_bytes()).and_then(|_| err.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(_) => ExitCode::from(FAILED),
    }
}

/// Prints an error line on stderr (if it can) and gives status 2.
pub fn err_line(message: &str) -> ExitCode {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{message}").and_then(|_| err.flush());
    ExitCode::from(FAILED)
}
