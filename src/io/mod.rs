//! Model files: native JSON, CBF and free MPS, chosen by file extension.
//!
//! ```
//! use mixcone::io::{parse, to_text, Format};
//! use mixcone::{EncodingOptions, Model};
//! let mut m = Model::new();
//! let x = m.continuous(0.0, 4.0).unwrap();
//! m.add_named("cap", (2.0 * x).leq(3.0)).unwrap();
//! m.maximize(x).unwrap();
//! let mps = to_text(&m, Format::Mps, &EncodingOptions::default()).unwrap();
//! let back = parse(&mps, Format::Mps).unwrap();
//! assert_eq!(back.num_constraints(), 1);
//! assert_eq!(back.constraint_name(0), Some("cap"));
//! ```

mod cbf_domain;
mod cbf_read;
mod cbf_write;
mod error;
mod lines;
mod mps_read;
mod mps_write;
mod names;

use std::path::Path;

pub use cbf_read::read_cbf;
pub use cbf_write::write_cbf;
pub use error::{FileError, ParseError, ParseErrorKind};
pub use mps_read::read_mps;
pub use mps_write::{write_mps, MpsWriteError};

use crate::encode::EncodingOptions;
use crate::Model;

/// A model file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The native JSON schema ([`crate::schema`]).
    Json,
    /// The Conic Benchmark Format.
    Cbf,
    /// Free-format MPS.
    Mps,
}

impl Format {
    /// The format named by a path's extension (`.json`, `.cbf`, `.mps`, any case).
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "json" => Some(Format::Json),
            "cbf" => Some(Format::Cbf),
            "mps" => Some(Format::Mps),
            _ => None,
        }
    }
}

/// Parses a model from text in the given format; errors carry the line.
pub fn parse(text: &str, format: Format) -> Result<Model, ParseError> {
    match format {
        Format::Json => Model::from_json(text).map_err(|e| match e {
            crate::ModelError::Json { line, message, .. } => {
                ParseError::new(line, ParseErrorKind::Syntax, message)
            }
            other => ParseError::new(0, ParseErrorKind::Model, other.to_string()),
        }),
        Format::Cbf => read_cbf(text),
        Format::Mps => read_mps(text),
    }
}

/// The model as text in the given format. CBF encodes SOS sets and indicators
/// with `encoding` (and refuses sets left native); MPS keeps SOS sets and
/// indicators as they are and refuses cones.
pub fn to_text(
    model: &Model,
    format: Format,
    encoding: &EncodingOptions,
) -> Result<String, FileError> {
    to_text_for(model, format, encoding, "<text>")
}

fn to_text_for(
    model: &Model,
    format: Format,
    encoding: &EncodingOptions,
    path: &str,
) -> Result<String, FileError> {
    match format {
        Format::Json => Ok(model.to_json()),
        Format::Mps => write_mps(model).map_err(|e| match e {
            MpsWriteError::Cone => FileError::Unsupported {
                path: path.to_string(),
                message: "MPS cannot hold second-order cones; write CBF instead".to_string(),
            },
            MpsWriteError::Encode(error) => FileError::Encode {
                path: path.to_string(),
                error,
            },
        }),
        Format::Cbf => {
            let encoded;
            let m = if model.stats().needs_encoding() {
                encoded = model.encode(encoding).map_err(|error| FileError::Encode {
                    path: path.to_string(),
                    error,
                })?;
                &encoded.model
            } else {
                model
            };
            let lowered = m.lower().map_err(|error| FileError::Lower {
                path: path.to_string(),
                error,
            })?;
            if lowered.form.has_sos() {
                // natively branched sets (`native`, or `auto` on unbounded members)
                return Err(FileError::Unsupported {
                    path: path.to_string(),
                    message: "CBF cannot hold SOS sets: choose an encoding that makes binaries (log, linear, ...); sets whose members have no finite bounds have none".to_string(),
                });
            }
            Ok(write_cbf(&lowered.form))
        }
    }
}

fn format_of(path: &Path) -> Result<Format, FileError> {
    Format::from_path(path).ok_or_else(|| FileError::UnknownFormat {
        path: path.display().to_string(),
    })
}

/// Reads a model file, the format chosen by its extension.
pub fn read_model(path: impl AsRef<Path>) -> Result<Model, FileError> {
    let path = path.as_ref();
    let format = format_of(path)?;
    let bytes = std::fs::read(path).map_err(|source| FileError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
        FileError::Parse {
            path: path.display().to_string(),
            error: ParseError::new(line, ParseErrorKind::Syntax, "the text is not UTF-8"),
        }
    })?;
    match format {
        Format::Json => Model::from_json(&text).map_err(|error| FileError::Json {
            path: path.display().to_string(),
            error,
        }),
        _ => parse(&text, format).map_err(|error| FileError::Parse {
            path: path.display().to_string(),
            error,
        }),
    }
}

/// Writes a model file, the format chosen by its extension.
pub fn write_model(
    model: &Model,
    path: impl AsRef<Path>,
    encoding: &EncodingOptions,
) -> Result<(), FileError> {
    let path = path.as_ref();
    let text = to_text_for(
        model,
        format_of(path)?,
        encoding,
        &path.display().to_string(),
    )?;
    std::fs::write(path, text).map_err(|source| FileError::Io {
        path: path.display().to_string(),
        source,
    })
}
