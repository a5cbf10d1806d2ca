//! Variables: kinds, definitions and the cheap handles tied to their model.

use std::sync::atomic::{AtomicU32, Ordering};

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Identity of one [`crate::Model`]; handles carry it so that a handle used with
/// another model is detected.
pub(crate) type ModelId = u32;

/// Model id of handles read from a file before they are bound to a model.
pub(crate) const UNBOUND: ModelId = 0;

static NEXT_MODEL_ID: AtomicU32 = AtomicU32::new(1);

pub(crate) fn fresh_model_id() -> ModelId {
    NEXT_MODEL_ID.fetch_add(1, Ordering::Relaxed)
}

/// A handle to a variable of one model: a cheap `Copy` id.
///
/// Handles are made by [`crate::Model::add_var`] and friends. Using a handle
/// with a model that did not make it is an error ([`crate::ModelError::ForeignVar`]),
/// never a silent mix-up.
///
/// ```
/// let mut m = mixcone::Model::new();
/// let x = m.continuous(0.0, 1.0).unwrap();
/// assert_eq!(x.index(), 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var {
    pub(crate) model: ModelId,
    pub(crate) index: u32,
}

impl Var {
    /// Position of the variable in its model (0-based, in order of creation).
    pub fn index(self) -> usize {
        self.index as usize
    }
}

impl Serialize for Var {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u32(self.index)
    }
}

impl<'de> Deserialize<'de> for Var {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Var {
            model: UNBOUND,
            index: u32::deserialize(d)?,
        })
    }
}

/// The domain of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum VarKind {
    /// A real number.
    Continuous,
    /// An integer.
    Integer,
    /// An integer in [0, 1].
    Binary,
}

impl VarKind {
    /// True for integer and binary variables.
    pub fn is_integral(self) -> bool {
        !matches!(self, VarKind::Continuous)
    }
}

/// The definition of a variable: kind, bounds, an optional name and a
/// branching priority.
///
/// ```
/// use mixcone::{Model, VarDef};
/// let mut m = Model::new();
/// let n = m.add_var(VarDef::integer().bounds(0.0, 5.0).named("n").priority(1)).unwrap();
/// assert_eq!(m.var_name(n), "n");
/// assert_eq!(m.var_def(n).map(|d| d.priority), Some(1));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VarDef {
    /// The domain.
    pub kind: VarKind,
    /// Lower bound (may be `-inf`).
    #[serde(with = "crate::schema::bound")]
    pub lower: f64,
    /// Upper bound (may be `+inf`).
    #[serde(with = "crate::schema::bound")]
    pub upper: f64,
    /// Name, unique within the model; generated (`x<index>`) when absent.
    pub name: Option<String>,
    /// Branching priority (default 0): among the fractional integers of a
    /// relaxation, branch-and-bound branches on one of the highest
    /// priority. Only a search order, never a constraint; backends without
    /// priorities ignore it.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub priority: i32,
}

fn is_zero(p: &i32) -> bool {
    *p == 0
}

impl VarDef {
    /// A free continuous variable.
    pub fn continuous() -> Self {
        VarDef {
            kind: VarKind::Continuous,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            name: None,
            priority: 0,
        }
    }

    /// A free integer variable.
    pub fn integer() -> Self {
        VarDef {
            kind: VarKind::Integer,
            ..VarDef::continuous()
        }
    }

    /// A binary variable, bounds [0, 1].
    pub fn binary() -> Self {
        VarDef {
            kind: VarKind::Binary,
            lower: 0.0,
            upper: 1.0,
            ..VarDef::continuous()
        }
    }

    /// Sets both bounds.
    pub fn bounds(mut self, lower: f64, upper: f64) -> Self {
        self.lower = lower;
        self.upper = upper;
        self
    }

    /// Sets the lower bound.
    pub fn lower(mut self, lower: f64) -> Self {
        self.lower = lower;
        self
    }

    /// Sets the upper bound.
    pub fn upper(mut self, upper: f64) -> Self {
        self.upper = upper;
        self
    }

    /// Sets the name.
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = Some(name.into());
        self
    }

    /// Sets the branching priority (higher is branched on first).
    pub fn priority(mut self, priority: i32) -> Self {
        self.priority = priority;
        self
    }
}
