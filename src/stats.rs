//! Counts and attributes of a model.

use serde::{Deserialize, Serialize};

use crate::constraint::Constraint;
use crate::var::VarKind;
use crate::Model;

/// What a model contains, counted. Drives backend choice and the `stats` command.
///
/// ```
/// use mixcone::{Constraint, Model};
/// let mut m = Model::new();
/// let b = m.binary().unwrap();
/// let x = m.continuous(0.0, 1.0).unwrap();
/// let y = m.continuous(0.0, 1.0).unwrap();
/// m.add(Constraint::sos1(vec![x, y], vec![1.0, 2.0])).unwrap();
/// m.add(Constraint::indicator(b, true, x.leq(0.5))).unwrap();
/// let s = m.stats();
/// assert_eq!((s.variables, s.binaries, s.sos1, s.indicators), (3, 1, 1, 1));
/// assert!(s.has_integers() && s.needs_encoding());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ModelStats {
    /// All variables.
    pub variables: usize,
    /// Binary variables, counting integer variables with bounds within [0, 1].
    pub binaries: usize,
    /// General integer variables (binaries excluded).
    pub integers: usize,
    /// Linear rows, counting each explicit big-M row once.
    pub rows: usize,
    /// Second-order cones.
    pub cones: usize,
    /// Rotated second-order cones.
    pub rotated_cones: usize,
    /// SOS1 sets.
    pub sos1: usize,
    /// SOS2 sets.
    pub sos2: usize,
    /// Indicator constraints.
    pub indicators: usize,
    /// Grids of convex weights.
    pub grids: usize,
    /// Piecewise-linear functions.
    pub piecewise_linear: usize,
}

impl ModelStats {
    /// True when some variable is integer or binary.
    pub fn has_integers(&self) -> bool {
        self.binaries + self.integers > 0
    }

    /// True when some constraint must be encoded before lowering.
    pub fn needs_encoding(&self) -> bool {
        self.sos1 + self.sos2 + self.indicators + self.grids + self.piecewise_linear > 0
    }

    /// All cones, plain and rotated.
    pub fn all_cones(&self) -> usize {
        self.cones + self.rotated_cones
    }

    /// All SOS sets.
    pub fn all_sos(&self) -> usize {
        self.sos1 + self.sos2
    }
}

impl Model {
    /// Counts of variables by kind and constraints by kind.
    pub fn stats(&self) -> ModelStats {
        let mut s = ModelStats {
            variables: self.vars.len(),
            ..Default::default()
        };
        for d in &self.vars {
            match d.kind {
                VarKind::Binary => s.binaries += 1,
                VarKind::Integer if d.lower >= 0.0 && d.upper <= 1.0 => s.binaries += 1,
                VarKind::Integer => s.integers += 1,
                VarKind::Continuous => {}
            }
        }
        for c in &self.constraints {
            match c {
                Constraint::Linear(_) | Constraint::BigM(_) => s.rows += 1,
                Constraint::SecondOrderCone(_) => s.cones += 1,
                Constraint::RotatedCone(_) => s.rotated_cones += 1,
                Constraint::Sos1(_) => s.sos1 += 1,
                Constraint::Sos2(_) => s.sos2 += 1,
                Constraint::Indicator(_) => s.indicators += 1,
                Constraint::Grid(_) => s.grids += 1,
                Constraint::PiecewiseLinear(_) => s.piecewise_linear += 1,
            }
        }
        s
    }
}
