//! The versioned JSON schema of model files.
//!
//! A file is one object:
//!
//! ```json
//! { "schema": "mixcone-model", "version": 1, "sense": "minimize",
//!   "objective": { "terms": [[0, 1.0]], "constant": 0.0 },
//!   "variables": [ { "kind": "continuous", "lower": 0.0, "upper": 1.0, "name": "x" } ],
//!   "constraints": [ { "name": null, "constraint": { "type": "linear", ... } } ] }
//! ```
//!
//! Variables are referred to by index. Infinite bounds are written as the
//! strings `"inf"` and `"-inf"` (JSON has no infinity). A variable may carry
//! a branching `"priority"` (an integer, 0 when absent; see
//! `VarDef::priority`). Reading a file checks
//! everything that adding the same parts through the API would check.

use serde::{Deserialize, Serialize};

use mixcone_api::Sense;

use crate::constraint::Constraint;
use crate::error::ModelError;
use crate::var::VarDef;
use crate::{LinExpr, Model};

/// The schema name written in every model file.
pub const SCHEMA_NAME: &str = "mixcone-model";
/// The schema version this library writes and reads.
pub const SCHEMA_VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
struct ModelFile {
    schema: String,
    version: u32,
    #[serde(default)]
    sense: Sense,
    #[serde(default)]
    objective: LinExpr,
    #[serde(default)]
    variables: Vec<VarDef>,
    #[serde(default)]
    constraints: Vec<NamedConstraint>,
}

#[derive(Serialize, Deserialize)]
struct NamedConstraint {
    #[serde(default)]
    name: Option<String>,
    constraint: Constraint,
}

/// Just the header, read first so that a file of another version gets a clear error.
#[derive(Deserialize)]
struct Header {
    schema: String,
    version: u32,
}

impl Model {
    /// The model as a JSON document of the versioned schema.
    ///
    /// ```
    /// use mixcone::Model;
    /// let mut m = Model::new();
    /// let x = m.continuous(0.0, f64::INFINITY).unwrap();
    /// m.minimize(x).unwrap();
    /// let back = Model::from_json(&m.to_json()).unwrap();
    /// assert_eq!(back.to_json(), m.to_json());
    /// ```
    pub fn to_json(&self) -> String {
        let file = ModelFile {
            schema: SCHEMA_NAME.to_string(),
            version: SCHEMA_VERSION,
            sense: self.sense,
            objective: self.objective.clone(),
            variables: self.vars.clone(),
            constraints: self
                .constraints
                .iter()
                .zip(&self.constraint_names)
                .map(|(c, n)| NamedConstraint {
                    name: n.clone(),
                    constraint: c.clone(),
                })
                .collect(),
        };
        serde_json::to_string_pretty(&file).expect("a model always serialises")
    }

    /// Reads a model from a JSON document of the versioned schema, checking
    /// every part as the API would.
    pub fn from_json(text: &str) -> Result<Model, ModelError> {
        let value: serde_json::Value = serde_json::from_str(text).map_err(json_error)?;
        let header: Header = serde_json::from_value(value.clone()).map_err(json_error)?;
        if header.schema != SCHEMA_NAME || header.version != SCHEMA_VERSION {
            return Err(ModelError::SchemaVersion {
                schema: header.schema,
                version: header.version,
                expected: SCHEMA_NAME,
                supported: SCHEMA_VERSION,
            });
        }
        let file: ModelFile = serde_json::from_value(value).map_err(json_error)?;
        let mut model = Model::new();
        for def in file.variables {
            model.add_var(def)?;
        }
        let id = model.id;
        for (index, mut nc) in file.constraints.into_iter().enumerate() {
            for v in nc.constraint.vars_mut() {
                v.model = id;
            }
            let added = match nc.name {
                Some(n) => model.add_named(n, nc.constraint),
                None => model.add(nc.constraint),
            };
            added.map_err(|e| match e {
                // a foreign handle in a file is an index out of range
                ModelError::ForeignVar { index: v, .. } => ModelError::ForeignVar {
                    place: format!("constraint {index} in the model file"),
                    index: v,
                },
                other => other,
            })?;
        }
        let mut objective = file.objective;
        for v in objective.vars_mut() {
            v.model = id;
        }
        model.set_objective(file.sense, objective)?;
        Ok(model)
    }
}

fn json_error(e: serde_json::Error) -> ModelError {
    ModelError::Json {
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    }
}

/// Serde helpers for bounds, which may be infinite: written as numbers when
/// finite and as the strings `"inf"` / `"-inf"` otherwise (JSON has no infinity).
pub(crate) mod bound {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if *v == f64::INFINITY {
            s.serialize_str("inf")
        } else if *v == f64::NEG_INFINITY {
            s.serialize_str("-inf")
        } else {
            s.serialize_f64(*v)
        }
    }

    #[derive(Deserialize)]
    #[serde(untagged)]
    enum NumberOrText {
        Number(f64),
        Text(String),
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        match NumberOrText::deserialize(d)? {
            NumberOrText::Number(v) => Ok(v),
            NumberOrText::Text(t) => match t.as_str() {
                "inf" | "+inf" | "infinity" => Ok(f64::INFINITY),
                "-inf" | "-infinity" => Ok(f64::NEG_INFINITY),
                other => Err(D::Error::custom(format!(
                    "expected a number, \"inf\" or \"-inf\", got \"{other}\""
                ))),
            },
        }
    }
}
