//! Line splitting shared by the text readers.

use super::error::{ParseError, ParseErrorKind};

/// One meaningful line: its 1-based number and its whitespace-separated fields.
#[derive(Clone)]
pub(crate) struct Line<'a> {
    pub number: usize,
    pub fields: Vec<&'a str>,
    /// True when the line starts in column 1 (an MPS section header).
    pub header: bool,
}

/// The lines of `text` that are not blank and not comments (first character in `comment`).
pub(crate) fn meaningful_lines<'a>(
    text: &'a str,
    comment: &'a [char],
) -> impl Iterator<Item = Line<'a>> + 'a {
    text.lines().enumerate().filter_map(move |(i, raw)| {
        let raw = raw.trim_end_matches('\r');
        if raw.trim().is_empty() || raw.starts_with(comment) {
            return None;
        }
        Some(Line {
            number: i + 1,
            fields: raw.split_whitespace().collect(),
            header: !raw.starts_with([' ', '\t']),
        })
    })
}

/// Parses a finite number (a field of `what`).
pub(crate) fn number(field: &str, line: usize, what: &str) -> Result<f64, ParseError> {
    match field.parse::<f64>() {
        Ok(v) if !v.is_nan() => Ok(v),
        _ => Err(ParseError::new(
            line,
            ParseErrorKind::BadNumber,
            format!("{what}: `{field}` is not a number"),
        )),
    }
}

/// Parses a nonnegative integer (a field of `what`).
pub(crate) fn count(field: &str, line: usize, what: &str) -> Result<usize, ParseError> {
    field.parse::<usize>().map_err(|_| {
        ParseError::new(
            line,
            ParseErrorKind::BadNumber,
            format!("{what}: `{field}` is not a nonnegative integer"),
        )
    })
}
