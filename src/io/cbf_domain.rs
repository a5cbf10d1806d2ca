//! The CBF cone domains shared by the reader and the writer.

use super::error::{ParseError, ParseErrorKind as K};
use super::lines::Line;

/// A CBF domain of variables or constraint rows.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Domain {
    /// `F`: free.
    Free,
    /// `L+`: nonnegative.
    NonNeg,
    /// `L-`: nonpositive.
    NonPos,
    /// `L=`: zero.
    Zero,
    /// `Q`: second-order cone.
    Soc,
    /// `QR`: rotated second-order cone.
    RotatedSoc,
}

impl Domain {
    /// The keyword of the domain in a CBF file.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Domain::Free => "F",
            Domain::NonNeg => "L+",
            Domain::NonPos => "L-",
            Domain::Zero => "L=",
            Domain::Soc => "Q",
            Domain::RotatedSoc => "QR",
        }
    }

    /// True for the two cone domains.
    pub(crate) fn is_cone(self) -> bool {
        matches!(self, Domain::Soc | Domain::RotatedSoc)
    }

    /// Reads a domain keyword; exponential, power and PSD domains are unsupported.
    pub(crate) fn parse(line: &Line<'_>, word: &str) -> Result<Domain, ParseError> {
        const ALL: [Domain; 6] = [
            Domain::Free,
            Domain::NonNeg,
            Domain::NonPos,
            Domain::Zero,
            Domain::Soc,
            Domain::RotatedSoc,
        ];
        if let Some(d) = ALL.into_iter().find(|d| d.name() == word) {
            return Ok(d);
        }
        if word.starts_with('@') || matches!(word, "EXP" | "EXP*" | "SVECPSD") {
            return Err(ParseError::new(
                line.number,
                K::Unsupported,
                format!("cone domain `{word}` is not supported"),
            ));
        }
        Err(ParseError::new(
            line.number,
            K::UnknownKeyword,
            format!("unknown cone domain `{word}`"),
        ))
    }
}
