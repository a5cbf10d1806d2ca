//! Errors of the file readers and writers.

use thiserror::Error;

use crate::encode::EncodeError;
use crate::error::{LowerError, ModelError};

/// What kind of problem a parse error is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParseErrorKind {
    /// A line that does not have the expected fields.
    Syntax,
    /// A field that should be a number and is not (or is NaN).
    BadNumber,
    /// A section, keyword, row type or bound type this reader does not know.
    UnknownKeyword,
    /// A keyword this reader knows but does not support (PSD, exponential, power cones).
    Unsupported,
    /// A count that disagrees with the entries that follow.
    Count,
    /// An index outside its range.
    Index,
    /// A row or column name that was never declared, or is declared twice.
    Name,
    /// The file ends before it is complete.
    Truncated,
    /// The content is read but does not make a valid model.
    Model,
}

/// A problem in a model file, with the 1-based line it was found on.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("line {line}: {message}")]
pub struct ParseError {
    /// Line number (1-based).
    pub line: usize,
    /// The kind of problem.
    pub kind: ParseErrorKind,
    /// What is wrong.
    pub message: String,
}

impl ParseError {
    pub(crate) fn new(line: usize, kind: ParseErrorKind, message: impl Into<String>) -> Self {
        ParseError {
            line,
            kind,
            message: message.into(),
        }
    }
}

/// Why a model file could not be read or written.
#[derive(Debug, Error)]
pub enum FileError {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The system's error.
        source: std::io::Error,
    },
    /// The file name has no known extension.
    #[error("{path}: unknown model format (expected .json, .cbf or .mps)")]
    UnknownFormat {
        /// The file.
        path: String,
    },
    /// A syntax or content error at a line.
    #[error("{path}:{}: {}", .error.line, .error.message)]
    Parse {
        /// The file.
        path: String,
        /// The error.
        error: ParseError,
    },
    /// A native JSON model file that is not valid.
    #[error("{path}: {error}")]
    Json {
        /// The file.
        path: String,
        /// The error.
        error: ModelError,
    },
    /// The model holds something the format cannot express.
    #[error("{path}: {message}")]
    Unsupported {
        /// The file.
        path: String,
        /// What cannot be written.
        message: String,
    },
    /// The model could not be encoded for a format that needs it.
    #[error("{path}: {error}")]
    Encode {
        /// The file.
        path: String,
        /// The error.
        error: EncodeError,
    },
    /// The model could not be lowered for a format that needs it.
    #[error("{path}: {error}")]
    Lower {
        /// The file.
        path: String,
        /// The error.
        error: LowerError,
    },
}

impl FileError {
    /// The line of a parse error, when there is one.
    pub fn line(&self) -> Option<usize> {
        match self {
            FileError::Parse { error, .. } => Some(error.line),
            FileError::Json {
                error: ModelError::Json { line, .. },
                ..
            } => Some(*line),
            _ => None,
        }
    }
}
