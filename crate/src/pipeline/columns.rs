//! A log's columns resolved from its header through its mapping (formats.md "Import
//! mapping": a role by header name, by 1-based number, or two or three columns joined; the
//! default names are the default mapping), and the whole-row and per-field checks that name the
//! offending column as the file spells it.

use super::error::PipelineError;
use super::import::{ColumnSel, LogKind, LogMapping};
use super::reader::{Fields, Header};
use super::reason::{Reason, Rejection};

pub(super) fn reject_at(column: &str, reason: Reason) -> Rejection {
    Rejection {
        line: 0,
        column: column.to_string(),
        reason,
    }
}
/// One role's column(s): indices and names as the file spells them.
#[derive(Debug, Clone)]
pub(super) struct RoleCols {
    pub(super) role: &'static str,
    pub(super) idx: Vec<usize>,
    pub(super) name: String,
}

/// Column positions of a log, resolved from its header and mapping.
#[derive(Debug, Clone)]
pub(super) struct Columns {
    /// The required roles, sorted by column: checked in header order so that the first bad
    /// field is named.
    pub(super) required: Vec<RoleCols>,
    pub(super) optional: Vec<RoleCols>,
    /// The header's width (`None` without a header).
    pub(super) width: Option<usize>,
}

impl Columns {
    pub(super) fn new(
        file: &str,
        h: &Header,
        m: &LogMapping,
        kind: LogKind,
        optional: &[&'static str],
    ) -> Result<Self, PipelineError> {
        let mut required = Vec::new();
        for &role in m.required(kind) {
            match resolve(file, h, m, role)? {
                Some(c) => required.push(c),
                None => {
                    return Err(PipelineError::MissingColumn {
                        file: file.to_string(),
                        line: h.line,
                        column: role.to_string(),
                        role: None,
                        header: h.names.clone(),
                    })
                }
            }
        }
        let required = crate::order::sorted_by_key(required, |c| c.idx[0] as u64);
        let mut opt = Vec::new();
        for &role in optional {
            if let Some(c) = resolve(file, h, m, role)? {
                opt.push(c);
            }
        }
        Ok(Columns {
            required,
            optional: opt,
            width: h.present.then_some(h.names.len()),
        })
    }

    /// The time field's text of a row whose fields were read (the joined text when joined).
    pub(super) fn time_text<'a>(&self, fields: &'a [&'a str], joined: &'a str) -> &'a str {
        match self.required.iter().find(|c| c.role == "time") {
            Some(c) if c.idx.len() > 1 => joined,
            Some(c) => fields.get(c.idx[0]).copied().unwrap_or(""),
            None => "",
        }
    }

    /// The column index of a required role (`usize::MAX` when it has none).
    pub(super) fn index_of(&self, role: &str) -> usize {
        self.required
            .iter()
            .find(|c| c.role == role)
            .map_or(usize::MAX, |c| c.idx[0])
    }

    pub(super) fn index_of_name(&self, name: &str) -> usize {
        self.required
            .iter()
            .find(|c| c.name == name)
            .map_or(usize::MAX, |c| c.idx[0])
    }

    pub(super) fn role_of_name(&self, name: &str) -> &'static str {
        self.required
            .iter()
            .find(|c| c.name == name)
            .map_or("-", |c| c.role)
    }

    pub(super) fn optional(&self, role: &str) -> Option<&RoleCols> {
        self.optional.iter().find(|c| c.role == role)
    }

    pub(super) fn role_name(&self, role: &str) -> &str {
        self.required
            .iter()
            .find(|c| c.role == role)
            .map_or("-", |c| c.name.as_str())
    }

    /// Whole-row checks, then the required fields in column order; `parse(role, text, column)`.
    pub(super) fn fields<'b>(
        &self,
        fields: Fields<'b>,
        joined: &mut String,
        mut parse: impl FnMut(&'static str, &str, &str) -> Result<(), Rejection>,
    ) -> Result<&'b [&'b str], Rejection> {
        self.fields_at(fields, joined, |k, text, col| {
            parse(self.required[k].role, text, col)
        })
    }

    /// [`Columns::fields`] naming the role by its index `k` in [`Columns::required`]:
    /// `parse(k, text, column)`.
    pub(super) fn fields_at<'b>(
        &self,
        fields: Fields<'b>,
        joined: &mut String,
        mut parse: impl FnMut(usize, &str, &str) -> Result<(), Rejection>,
    ) -> Result<&'b [&'b str], Rejection> {
        let fields = fields.map_err(|e| reject_at("-", e.into()))?;
        if let Some(w) = self.width {
            if fields.len() > w {
                return Err(reject_at(
                    "-",
                    Reason::TooManyFields {
                        got: fields.len(),
                        header: w,
                    },
                ));
            }
        }
        for (k, c) in self.required.iter().enumerate() {
            let text = get(fields, c)?;
            if c.idx.len() > 1 {
                joined.clear();
                joined.push_str(text);
                for &i in &c.idx[1..] {
                    let more = field(fields, i, c.role, &c.name)
                        .map_err(|r| reject_at(&c.name, r.reason))?;
                    joined.push(' ');
                    joined.push_str(more);
                }
                parse(k, joined, &c.name)?;
            } else {
                parse(k, text, &c.name)?;
            }
        }
        Ok(fields)
    }
}

/// Of two rejections of one row, the one whose column comes first in the header.
pub(super) fn first_of(cols: &Columns, a: (&str, Rejection), b: (&str, Rejection)) -> Rejection {
    if cols.index_of(a.0) <= cols.index_of(b.0) {
        a.1
    } else {
        b.1
    }
}

pub(super) fn get<'a>(fields: &[&'a str], c: &RoleCols) -> Result<&'a str, Rejection> {
    field(fields, c.idx[0], c.role, &c.name)
}

pub(super) fn field<'a>(
    fields: &[&'a str],
    idx: usize,
    role: &'static str,
    name: &str,
) -> Result<&'a str, Rejection> {
    match fields.get(idx) {
        None => Err(reject_at(name, Reason::Missing(role))),
        Some(&"") => Err(reject_at(name, Reason::Empty(role))),
        Some(f) => Ok(f),
    }
}

/// A role's columns in this header: mapped, or by its default name (`None`: absent).
pub(super) fn resolve(
    file: &str,
    h: &Header,
    m: &LogMapping,
    role: &'static str,
) -> Result<Option<RoleCols>, PipelineError> {
    let missing = |column: String| PipelineError::MissingColumn {
        file: file.to_string(),
        line: h.line,
        column,
        role: Some(role),
        header: h.names.clone(),
    };
    let Some(sels) = m.columns.get(role) else {
        if !h.present {
            return Ok(None);
        }
        return Ok(h.find(role).map(|i| RoleCols {
            role,
            idx: vec![i],
            name: h.column_name(i),
        }));
    };
    let mut idx = Vec::new();
    for s in sels {
        let i = match s {
            ColumnSel::Name(n) => h.find(n).ok_or_else(|| missing(n.clone()))?,
            ColumnSel::Number(n) => {
                let i = (*n as usize).saturating_sub(1);
                if h.present && i >= h.names.len() {
                    return Err(missing(n.to_string()));
                }
                i
            }
        };
        idx.push(i);
    }
    Ok(Some(RoleCols {
        role,
        name: h.column_name(idx[0]),
        idx,
    }))
}
