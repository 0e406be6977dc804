//! Safe output files (formats.md 1.1 "Written files", "Safe outputs").
//!
//! Every output named on the command line is first *planned*: an output that names an input or
//! another output (the same file, through a link or another spelling) is refused before anything
//! is read. A regular file (existing or not) is written to a fresh temporary file in its folder
//! and renamed over the target only when the whole run has succeeded ([`OutputSet::commit`]);
//! anything else (a device such as `/dev/null`, a FIFO, `/dev/stdout`, or a link to one) is a
//! *stream*: written directly and never removed or replaced. On failure ([`OutputSet::abort`],
//! also on drop) and on SIGINT/SIGTERM ([`crate::cli_signal`]) the temporary files are removed;
//! a file the run did not create is never deleted or truncated.

use crate::cli_signal;
use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Why an output cannot be used; the `Display` text is the CLI's message.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{output}: this output names the input {input} (refusing to overwrite an input)")]
    IsInput { output: String, input: String },
    #[error("{output}: this output names the same file as {other}")]
    SameOutput { output: String, other: String },
    #[error("{path}: {source}")]
    Io {
        path: String,
        #[source]
        source: io::Error,
    },
}

fn io_at(path: &Path) -> impl Fn(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// What a path is, for the comparisons of the plan: the file's identity where it exists, else
/// its absolute spelling with the folder's links resolved.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Identity {
    Inode { dev: u64, ino: u64 },
    Path(PathBuf),
}

/// A planned output.
#[derive(Debug)]
enum Kind {
    /// A regular file (or a new one): `tmp` is renamed over `target` at commit.
    File {
        target: PathBuf,
        tmp: Option<PathBuf>,
    },
    /// A device, FIFO, socket: written directly, never removed.
    Stream,
}

#[derive(Debug)]
struct Planned {
    /// The path as the user spelled it, for messages.
    given: PathBuf,
    kind: Kind,
}

/// The outputs of one run.
#[derive(Debug, Default)]
pub struct OutputSet {
    outputs: Vec<Planned>,
    /// Scratch files of the run (e.g. the JSON export's cycle objects), removed at the end.
    scratch: Vec<PathBuf>,
    done: bool,
}

/// Resolves a link chain to the path it finally names (a dangling link names its target).
fn resolve_links(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// The absolute path with the folder's links resolved (the file itself need not exist).
fn absolute(path: &Path) -> io::Result<PathBuf> {
    let path = resolve_links(path)?;
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::other("not a file name"))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok(std::fs::canonicalize(dir)?.join(name))
}

fn identity(path: &Path) -> io::Result<Identity> {
    use std::os::unix::fs::MetadataExt;
    match std::fs::metadata(path) {
        Ok(m) => Ok(Identity::Inode {
            dev: m.dev(),
            ino: m.ino(),
        }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Identity::Path(absolute(path)?)),
        Err(e) => Err(e),
    }
}

impl OutputSet {
    /// Plans `outputs` against `inputs`: refuses an output that is an input or another output.
    /// Nothing is created yet.
    pub fn plan(inputs: &[&Path], outputs: &[&Path]) -> Result<OutputSet, OutputError> {
        let mut ids: Vec<(Identity, &Path)> = Vec::new();
        for input in inputs {
            if let Ok(id) = identity(input) {
                ids.push((id, input));
            }
        }
        let n_inputs = ids.len();
        let mut set = OutputSet::default();
        for &out in outputs {
            let meta = std::fs::metadata(out);
            let stream = matches!(&meta, Ok(m) if !m.file_type().is_file());
            let id = identity(out).map_err(io_at(out))?;
            // A character device (a terminal, /dev/null) may be an input and an output at once.
            let device = matches!(&meta, Ok(m) if {
                use std::os::unix::fs::FileTypeExt;
                m.file_type().is_char_device()
            });
            if !device {
                if let Some((k, (_, other))) = ids.iter().enumerate().find(|(_, (i, _))| *i == id) {
                    return Err(if k < n_inputs {
                        OutputError::IsInput {
                            output: out.display().to_string(),
                            input: other.display().to_string(),
                        }
                    } else {
                        OutputError::SameOutput {
                            output: out.display().to_string(),
                            other: other.display().to_string(),
                        }
                    });
                }
            }
            ids.push((id, out));
            let kind = if stream {
                Kind::Stream
            } else {
                Kind::File {
                    target: absolute(out).map_err(io_at(out))?,
                    tmp: None,
                }
            };
            set.outputs.push(Planned {
                given: out.to_path_buf(),
                kind,
            });
        }
        Ok(set)
    }

    /// Opens the `index`-th planned output for writing: a fresh temporary file beside a regular
    /// target (registered for removal on a signal), or the stream itself.
    pub fn open(&mut self, index: usize) -> Result<Box<dyn Write + Send>, OutputError> {
        let Some(planned) = self.outputs.get_mut(index) else {
            return Err(OutputError::Io {
                path: format!("output #{index}"),
                source: io::Error::other("no such planned output"),
            });
        };
        let given = planned.given.clone();
        match &mut planned.kind {
            Kind::Stream => {
                let f = OpenOptions::new()
                    .write(true)
                    .open(&given)
                    .map_err(io_at(&given))?;
                Ok(Box::new(BufWriter::with_capacity(1 << 16, f)))
            }
            Kind::File { target, tmp } => {
                let (path, f) = create_beside(target).map_err(io_at(&given))?;
                // Keep the permissions of the file that will be replaced.
                if let Ok(m) = std::fs::metadata(&*target) {
                    let _ = f.set_permissions(m.permissions());
                }
                *tmp = Some(path);
                Ok(Box::new(BufWriter::with_capacity(1 << 16, f)))
            }
        }
    }

    /// A scratch file for the run, beside the `index`-th output when that is a regular file, else
    /// in the system's temporary folder; removed when the set is committed or aborted.
    pub fn scratch(&mut self, index: usize) -> Result<(PathBuf, File), OutputError> {
        let beside = match self.outputs.get(index).map(|p| &p.kind) {
            Some(Kind::File { target, .. }) => target.clone(),
            _ => std::env::temp_dir().join("shieldpose-scratch"),
        };
        let (path, f) = create_beside(&beside).map_err(io_at(&beside))?;
        self.scratch.push(path.clone());
        Ok((path, f))
    }

    /// The run succeeded: every temporary file is renamed over its target, scratch files removed.
    pub fn commit(mut self) -> Result<(), OutputError> {
        // The signal handler waits while the targets are replaced: all of them or none.
        let mut reg = cli_signal::lock();
        self.done = true;
        let mut first_err = None;
        for p in &mut self.outputs {
            if let Kind::File { target, tmp } = &mut p.kind {
                if let Some(t) = tmp.take() {
                    let r = std::fs::rename(&t, &*target);
                    reg.forget(&t);
                    if let Err(e) = r {
                        let _ = std::fs::remove_file(&t);
                        first_err.get_or_insert(OutputError::Io {
                            path: p.given.display().to_string(),
                            source: e,
                        });
                    }
                }
            }
        }
        for s in self.scratch.drain(..) {
            let _ = std::fs::remove_file(&s);
            reg.forget(&s);
        }
        if first_err.is_none() {
            reg.committed();
        }
        drop(reg);
        first_err.map_or(Ok(()), Err)
    }

    /// The run failed: temporary and scratch files are removed; targets keep their content.
    pub fn abort(mut self) {
        self.cleanup();
    }

    fn cleanup(&mut self) {
        if self.done {
            return;
        }
        self.done = true;
        let mut reg = cli_signal::lock();
        for p in &mut self.outputs {
            if let Kind::File { tmp, .. } = &mut p.kind {
                if let Some(t) = tmp.take() {
                    let _ = std::fs::remove_file(&t);
                    reg.forget(&t);
                }
            }
        }
        for s in self.scratch.drain(..) {
            let _ = std::fs::remove_file(&s);
            reg.forget(&s);
        }
    }
}

impl Drop for OutputSet {
    fn drop(&mut self) {
        self.cleanup();
    }
}

/// Creates a new file (never an existing one) named `.NAME.PID-N.tmp` in `target`'s folder and
/// registers it for removal on a signal (under the registry's lock, so that a signal cannot
/// come between the creation and the registration).
fn create_beside(target: &Path) -> io::Result<(PathBuf, File)> {
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "output".to_string());
    let pid = std::process::id();
    let mut reg = cli_signal::lock();
    for n in 0..1000u32 {
        let path = dir.join(format!(".{name}.{pid}-{n}.tmp"));
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(f) => {
                reg.register(&path);
                return Ok((path, f));
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other("cannot create a temporary file"))
}
