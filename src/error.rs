//! Typed errors of the symbolic layer.

use thiserror::Error;

/// Everything that can be wrong with a model or with what is added to it.
///
/// Every variant names the place (a variable's name, a constraint's index and
/// name, or the objective), so a user can find the offending input.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A coefficient, constant, bound or weight is NaN, or infinite where it must be finite.
    #[error("{place}: non-finite number {value}")]
    NonFinite {
        /// Where it was found.
        place: String,
        /// The offending value.
        value: f64,
    },
    /// A lower bound exceeds the upper bound.
    #[error("{place}: lower bound {lower} exceeds upper bound {upper}")]
    InvalidBounds {
        /// Where.
        place: String,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A binary variable with bounds outside [0, 1].
    #[error("{place}: a binary variable needs bounds within [0, 1], got [{lower}, {upper}]")]
    BinaryBounds {
        /// Where.
        place: String,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A variable or constraint name is used twice.
    #[error("duplicate name `{0}`")]
    DuplicateName(String),
    /// A variable handle that belongs to another model (or to none).
    #[error("{place}: variable handle #{index} does not belong to this model")]
    ForeignVar {
        /// Where it was used.
        place: String,
        /// The handle's index.
        index: usize,
    },
    /// An SOS set with fewer than two members.
    #[error("{place}: an SOS set needs at least two members, got {members}")]
    SosTooSmall {
        /// Where.
        place: String,
        /// How many members it has.
        members: usize,
    },
    /// An SOS set that lists a variable twice.
    #[error("{place}: variable `{var}` appears twice in the SOS set")]
    SosRepeatedMember {
        /// Where.
        place: String,
        /// The repeated variable's name.
        var: String,
    },
    /// An SOS set with two equal weights: the order would be ambiguous.
    #[error("{place}: weight {weight} appears twice in the SOS set")]
    SosRepeatedWeight {
        /// Where.
        place: String,
        /// The repeated weight.
        weight: f64,
    },
    /// Two lists that must have the same length do not.
    #[error("{place}: dimension mismatch: {what} has length {found}, expected {expected}")]
    DimensionMismatch {
        /// Where.
        place: String,
        /// Which list.
        what: String,
        /// Its length.
        found: usize,
        /// The expected length.
        expected: usize,
    },
    /// A grid with more points than a model can hold (the product of its
    /// axis lengths overflows or passes 2^24).
    #[error("{place}: a grid of {axes} axes has too many points (more than {limit})")]
    GridTooLarge {
        /// Where.
        place: String,
        /// Its number of axes.
        axes: usize,
        /// The most points a grid may have.
        limit: usize,
    },
    /// A cone, grid or piecewise-linear function with no arguments where some are needed.
    #[error("{place}: {what} must not be empty")]
    Empty {
        /// Where.
        place: String,
        /// What is empty.
        what: String,
    },
    /// Breakpoints that are not strictly increasing.
    #[error("{place}: breakpoints must increase strictly (index {index})")]
    NotIncreasing {
        /// Where.
        place: String,
        /// The first index out of order.
        index: usize,
    },
    /// An indicator or big-M constraint on a variable that is not binary.
    #[error("{place}: the controlling variable `{var}` is not binary")]
    IndicatorNotBinary {
        /// Where.
        place: String,
        /// The variable's name.
        var: String,
    },
    /// A negative big-M constant.
    #[error("{place}: big-M constant must be finite and nonnegative, got {m}")]
    InvalidBigM {
        /// Where.
        place: String,
        /// The constant.
        m: f64,
    },
    /// A value vector whose length differs from the number of variables.
    #[error("expected {expected} values, one per variable, got {found}")]
    ValueCount {
        /// The number of variables.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// A model file that is not valid JSON or does not follow the schema.
    #[error("model JSON, line {line}, column {column}: {message}")]
    Json {
        /// Line of the error (1-based; 0 when unknown).
        line: usize,
        /// Column of the error.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A model file of a schema version this library does not read.
    #[error("unsupported model schema `{schema}` version {version} (this library reads `{expected}` version {supported})")]
    SchemaVersion {
        /// Schema name found.
        schema: String,
        /// Version found.
        version: u32,
        /// Schema name expected.
        expected: &'static str,
        /// Version supported.
        supported: u32,
    },
    /// A name that no variable or constraint has.
    #[error("no variable or constraint named `{0}`")]
    UnknownName(String),
}

/// Why a model could not be lowered to the numeric standard form.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LowerError {
    /// A constraint no backend takes natively: run the encoding pass first.
    #[error(
        "constraint {index}{name} is a {kind} constraint: encode the model before lowering it"
    )]
    NeedsEncoding {
        /// Constraint index.
        index: usize,
        /// Constraint name, as ` (name)` or empty.
        name: String,
        /// Its kind.
        kind: &'static str,
    },
    /// The model itself is invalid.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Formats a constraint's place as `constraint 3 (name)`.
pub(crate) fn constraint_place(index: usize, name: Option<&str>) -> String {
    match name {
        Some(n) => format!("constraint {index} ({n})"),
        None => format!("constraint {index}"),
    }
}
