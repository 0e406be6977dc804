//! The solver's jobs as bytes: what a run split over two workers (a reader and a solver, like
//! the native run's two threads, `docs/performance.md`) hands from the one to the other. The
//! reader's [`super::Pipeline::emit_jobs`] run writes, the solver's
//! [`super::Pipeline::push_jobs`] run reads; nothing else encodes or decodes them.
//!
//! A message is a sequence of records, each a tag byte and its fields, every number little
//! endian (f64 as its IEEE 754 bits, so a decoded job is bit-identical to the encoded one):
//! - `BEGIN` (once, at the end of the total-station log): the cycle count (u32) and whether the
//!   log names rings (u8);
//! - `JOB` (per closed window): the cycle index (u32), its definition (id, observations,
//!   window, reference time, ring) and its samples (u32 count, then pitch, roll f64 pairs);
//! - `END` (once, at the end of the inclinometer log): both logs' accounting (time kind, rows
//!   read and accepted, the rejected rows with line, column and typed reason) and the count of
//!   samples outside every window.
//!
//! A string is its u32 byte length and its UTF-8 bytes; an option a 0/1 byte and the value; a
//! field role (of a missing or empty field) its index in the import mapping's role lists.

use super::solver::Job;
use crate::le_bytes::{ByteError, ByteReader, ByteWriter};
use crate::pipeline::import::{INCL_ROLES, TS_ROLES};
use crate::pipeline::reader::LineError;
use crate::pipeline::reason::{Reason, Rejection};
use crate::pipeline::rows::FileState;
use crate::pipeline::segment::{CycleDef, CycleObs};
use crate::pipeline::time::{Time, TimeKind};
use crate::polar::PolarObservation;
use nalgebra::Vector3;

const BEGIN: u8 = 1;
const JOB: u8 = 2;
const END: u8 = 3;

/// A malformed job message (the two workers run different builds, or the bytes were cut).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JobCodecError {
    #[error("cycle job message cut short at byte {at}")]
    Truncated { at: usize },
    #[error("cycle job message: unknown {what} tag {tag} at byte {at}")]
    Tag {
        what: &'static str,
        tag: u8,
        at: usize,
    },
    #[error("cycle job message: a text at byte {at} is not UTF-8")]
    Utf8 { at: usize },
}

impl From<ByteError> for JobCodecError {
    fn from(e: ByteError) -> Self {
        match e {
            ByteError::Truncated { at } => JobCodecError::Truncated { at },
            ByteError::Tag { what, tag, at } => JobCodecError::Tag { what, tag, at },
            ByteError::Utf8 { at } => JobCodecError::Utf8 { at },
        }
    }
}

/// One decoded record.
#[derive(Debug, Clone, PartialEq)]
pub enum Record {
    Begin { cycles: usize, rings: bool },
    Job(Job),
    End(Box<ReadEnd>),
}

/// The reader's accounting at the end of the logs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadEnd {
    pub ts: Tally,
    pub incl: Tally,
    /// Accepted inclinometer samples outside every cycle window.
    pub outside: usize,
}

/// What the summary of a log needs of its [`FileState`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Tally {
    pub kind: Option<TimeKind>,
    pub read: usize,
    pub accepted: usize,
    pub rejections: Vec<Rejection>,
}

impl Tally {
    pub fn of(st: &FileState) -> Tally {
        Tally {
            kind: st.kind,
            read: st.read,
            accepted: st.accepted,
            rejections: st.rejections.clone(),
        }
    }

    /// The state the run's summary is made from.
    pub fn into_state(self) -> FileState {
        FileState {
            kind: self.kind,
            read: self.read,
            accepted: self.accepted,
            rejections: self.rejections,
            ..FileState::default()
        }
    }
}

/// Writes records into a growing buffer, taken with [`JobWriter::take`].
#[derive(Debug, Default)]
pub struct JobWriter(ByteWriter);

impl std::ops::Deref for JobWriter {
    type Target = ByteWriter;
    fn deref(&self) -> &ByteWriter {
        &self.0
    }
}
impl std::ops::DerefMut for JobWriter {
    fn deref_mut(&mut self) -> &mut ByteWriter {
        &mut self.0
    }
}

impl JobWriter {
    fn kind(&mut self, k: Option<TimeKind>) {
        self.u8(match k {
            None => 0,
            Some(TimeKind::Iso) => 1,
            Some(TimeKind::Numeric) => 2,
        });
    }

    pub fn begin(&mut self, cycles: usize, rings: bool) {
        self.u8(BEGIN);
        self.u32(cycles);
        self.u8(u8::from(rings));
    }

    pub fn job(&mut self, (i, def, samples): &Job) {
        self.buf
            .reserve(64 + 16 * samples.len() + 96 * def.rows.len());
        self.u8(JOB);
        self.u32(*i);
        self.str(&def.id);
        self.u32(def.rows.len());
        for r in &def.rows {
            self.u32(r.prism);
            for v in r.xyz.iter() {
                self.f64(*v);
            }
            self.u8(u8::from(r.station.is_some()));
            if let Some(s) = &r.station {
                for v in s.iter() {
                    self.f64(*v);
                }
            }
            self.u8(u8::from(r.polar.is_some()));
            if let Some(p) = &r.polar {
                for v in [
                    p.azimuth_rad,
                    p.zenith_rad,
                    p.slope_m,
                    p.scale_factor,
                    p.curvature,
                ] {
                    self.f64(v);
                }
            }
        }
        self.i64(def.lo_ns);
        self.i64(def.hi_ns);
        self.i64(def.time.ns);
        self.kind(Some(def.time.kind));
        self.str(&def.time.text);
        self.opt_str(def.ring.as_deref());
        self.u32(samples.len());
        for s in samples {
            self.f64(s[0]);
            self.f64(s[1]);
        }
    }

    pub fn end(&mut self, end: &ReadEnd) {
        self.u8(END);
        for t in [&end.ts, &end.incl] {
            self.kind(t.kind);
            self.u64(t.read as u64);
            self.u64(t.accepted as u64);
            self.u32(t.rejections.len());
            for r in &t.rejections {
                self.u64(r.line);
                self.str(&r.column);
                self.reason(&r.reason);
            }
        }
        self.u64(end.outside as u64);
    }

    fn reason(&mut self, r: &Reason) {
        match r {
            Reason::Line(e) => {
                self.u8(0);
                self.u8(match e {
                    LineError::TooLong => 0,
                    LineError::InvalidUtf8 => 1,
                    LineError::OpenQuote => 2,
                });
            }
            Reason::Missing(role) => {
                self.u8(1);
                self.role(role);
            }
            Reason::Empty(role) => {
                self.u8(2);
                self.role(role);
            }
            Reason::TooManyFields { got, header } => {
                self.u8(3);
                self.u64(*got as u64);
                self.u64(*header as u64);
            }
            Reason::Number(t) => self.tagged_str(4, t),
            Reason::NonFinite(t) => self.tagged_str(5, t),
            Reason::Time(t) => self.tagged_str(6, t),
            Reason::TimeKind { kind, log, raw } => {
                self.u8(7);
                self.kind_name(kind);
                self.kind_name(log);
                self.str(raw);
            }
            Reason::Earlier(t) => self.tagged_str(8, t),
            Reason::UnknownPrism(t) => self.tagged_str(9, t),
            Reason::OutsideRange(d) => {
                self.u8(10);
                self.f64(*d);
            }
            Reason::Dms(t) => self.tagged_str(11, t),
            Reason::SensorRange(t) => self.tagged_str(12, t),
            Reason::Nivel(t) => self.tagged_str(13, t),
            Reason::NoStation => self.u8(14),
            Reason::ZeroAcceleration => self.u8(15),
        }
    }

    /// A role as its index in [`TS_ROLES`] then [`INCL_ROLES`] (255: not a role, an error
    /// when read).
    fn role(&mut self, role: &str) {
        let i = TS_ROLES
            .iter()
            .chain(INCL_ROLES.iter())
            .position(|r| *r == role);
        self.u8(i.and_then(|i| u8::try_from(i).ok()).unwrap_or(u8::MAX));
    }

    fn tagged_str(&mut self, tag: u8, s: &str) {
        self.u8(tag);
        self.str(s);
    }

    /// A time kind's name ([`TimeKind::as_str`]) as its kind.
    fn kind_name(&mut self, name: &str) {
        self.kind(
            [TimeKind::Iso, TimeKind::Numeric]
                .into_iter()
                .find(|k| k.as_str() == name),
        );
    }

    /// The records written since the last take. The next records go into a buffer the size of
    /// these (a take per chunk of log: about the same size each), not one grown from empty.
    pub fn take(&mut self) -> Vec<u8> {
        let next = Vec::with_capacity(self.buf.len());
        std::mem::replace(&mut self.buf, next)
    }
}

/// Reads the records of one message in order.
#[derive(Debug)]
pub struct JobReader<'a>(ByteReader<'a>);

impl<'a> std::ops::Deref for JobReader<'a> {
    type Target = ByteReader<'a>;
    fn deref(&self) -> &ByteReader<'a> {
        &self.0
    }
}
impl std::ops::DerefMut for JobReader<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.0
    }
}

impl<'a> JobReader<'a> {
    pub fn new(b: &'a [u8]) -> Self {
        JobReader(ByteReader::new(b))
    }

    fn usize(&mut self) -> Result<usize, JobCodecError> {
        Ok(usize::try_from(self.u64()?).unwrap_or(usize::MAX))
    }
    fn vec3(&mut self) -> Result<Vector3<f64>, JobCodecError> {
        Ok(Vector3::new(self.f64()?, self.f64()?, self.f64()?))
    }
    fn kind(&mut self) -> Result<Option<TimeKind>, JobCodecError> {
        let at = self.at;
        match self.u8()? {
            0 => Ok(None),
            1 => Ok(Some(TimeKind::Iso)),
            2 => Ok(Some(TimeKind::Numeric)),
            tag => Err(JobCodecError::Tag {
                what: "time kind",
                tag,
                at,
            }),
        }
    }
    fn some_kind(&mut self) -> Result<TimeKind, JobCodecError> {
        let at = self.at;
        self.kind()?.ok_or(JobCodecError::Tag {
            what: "time kind",
            tag: 0,
            at,
        })
    }

    /// The next record (`None` at the end of the message).
    pub fn next_record(&mut self) -> Result<Option<Record>, JobCodecError> {
        if self.at >= self.b.len() {
            return Ok(None);
        }
        let at = self.at;
        Ok(Some(match self.u8()? {
            BEGIN => Record::Begin {
                cycles: self.u32()?,
                rings: self.flag("flag")?,
            },
            JOB => Record::Job(self.job()?),
            END => Record::End(Box::new(ReadEnd {
                ts: self.tally()?,
                incl: self.tally()?,
                outside: self.usize()?,
            })),
            tag => {
                return Err(JobCodecError::Tag {
                    what: "record",
                    tag,
                    at,
                })
            }
        }))
    }

    fn job(&mut self) -> Result<Job, JobCodecError> {
        let i = self.u32()?;
        let id = self.str()?;
        let n = self.u32()?;
        let mut rows = Vec::with_capacity(n.min(self.b.len()));
        for _ in 0..n {
            let prism = self.u32()?;
            let xyz = self.vec3()?;
            let station = if self.flag("flag")? {
                Some(self.vec3()?)
            } else {
                None
            };
            let polar = if self.flag("flag")? {
                Some(PolarObservation {
                    azimuth_rad: self.f64()?,
                    zenith_rad: self.f64()?,
                    slope_m: self.f64()?,
                    scale_factor: self.f64()?,
                    curvature: self.f64()?,
                })
            } else {
                None
            };
            rows.push(CycleObs {
                prism,
                xyz,
                station,
                polar,
            });
        }
        let lo_ns = self.i64()?;
        let hi_ns = self.i64()?;
        let ns = self.i64()?;
        let kind = self.some_kind()?;
        let text = self.str()?;
        let ring = self.opt_str("flag")?;
        let n = self.u32()?;
        let len = self.b.len();
        let raw = self.take(
            n.checked_mul(16)
                .ok_or(JobCodecError::Truncated { at: len })?,
        )?;
        let samples = raw
            .chunks_exact(16)
            .map(|c| {
                let (a, b) = c.split_at(8);
                let f = |x: &[u8]| {
                    let mut w = [0; 8];
                    w.copy_from_slice(x);
                    f64::from_le_bytes(w)
                };
                [f(a), f(b)]
            })
            .collect();
        let def = CycleDef {
            id,
            rows,
            lo_ns,
            hi_ns,
            time: Time { ns, kind, text },
            ring,
        };
        Ok((i, def, samples))
    }

    fn tally(&mut self) -> Result<Tally, JobCodecError> {
        let kind = self.kind()?;
        let read = self.usize()?;
        let accepted = self.usize()?;
        let n = self.u32()?;
        let mut rejections = Vec::with_capacity(n.min(self.b.len()));
        for _ in 0..n {
            rejections.push(Rejection {
                line: self.u64()?,
                column: self.str()?,
                reason: self.reason()?,
            });
        }
        Ok(Tally {
            kind,
            read,
            accepted,
            rejections,
        })
    }

    fn role(&mut self) -> Result<&'static str, JobCodecError> {
        let at = self.at;
        let tag = self.u8()?;
        TS_ROLES
            .iter()
            .chain(INCL_ROLES.iter())
            .nth(usize::from(tag))
            .copied()
            .ok_or(JobCodecError::Tag {
                what: "field role",
                tag,
                at,
            })
    }

    fn reason(&mut self) -> Result<Reason, JobCodecError> {
        let at = self.at;
        let tag = self.u8()?;
        Ok(match tag {
            0 => Reason::Line(match self.u8()? {
                0 => LineError::TooLong,
                1 => LineError::InvalidUtf8,
                2 => LineError::OpenQuote,
                tag => {
                    return Err(JobCodecError::Tag {
                        what: "line error",
                        tag,
                        at: at + 1,
                    })
                }
            }),
            1 => Reason::Missing(self.role()?),
            2 => Reason::Empty(self.role()?),
            3 => Reason::TooManyFields {
                got: self.usize()?,
                header: self.usize()?,
            },
            4 => Reason::Number(self.str()?),
            5 => Reason::NonFinite(self.str()?),
            6 => Reason::Time(self.str()?),
            7 => Reason::TimeKind {
                kind: self.some_kind()?.as_str(),
                log: self.some_kind()?.as_str(),
                raw: self.str()?,
            },
            8 => Reason::Earlier(self.str()?),
            9 => Reason::UnknownPrism(self.str()?),
            10 => Reason::OutsideRange(self.f64()?),
            11 => Reason::Dms(self.str()?),
            12 => Reason::SensorRange(self.str()?),
            13 => Reason::Nivel(self.str()?),
            14 => Reason::NoStation,
            15 => Reason::ZeroAcceleration,
            tag => {
                return Err(JobCodecError::Tag {
                    what: "reason",
                    tag,
                    at,
                })
            }
        })
    }
}

#[cfg(test)]
#[path = "job_codec_tests.rs"]
mod tests;
