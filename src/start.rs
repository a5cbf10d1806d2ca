//! Warm starts given in a model's own variables: completed to the encoded
//! model's auxiliary variables (marginals, SOS binaries) and mapped to the
//! standard form's columns, so that a backend can take them as a MIP start.

use mixcone_api::{SolveOptions, Status};

use crate::encode::Encoded;
use crate::{LinExpr, Model, VarKind};

/// How far a start value may lie outside its variable's bounds and still be
/// taken (it is clamped onto them).
const START_TOLERANCE: f64 = 1e-6;

impl Encoded {
    /// Values of every variable of the encoded model from values of the
    /// original model's variables: the auxiliary variables (grid marginals,
    /// SOS binaries, ...) are found by solving the encoded model with the
    /// original variables fixed, which the encoding's rows determine almost
    /// entirely (a presolve-sized MILP). `None` when `values` has the wrong
    /// length, lies outside the bounds, or admits no completion (the point
    /// violates the model).
    ///
    /// ```
    /// use mixcone::{Constraint, EncodingOptions, Model};
    /// let mut m = Model::new();
    /// let w = m.add_vars(3, mixcone::VarDef::continuous().bounds(0.0, 1.0)).unwrap();
    /// m.add(Constraint::sos2(w.clone(), vec![1.0, 2.0, 3.0])).unwrap();
    /// let e = m.encode(&EncodingOptions::default()).unwrap();
    /// let full = e.complete(&[0.0, 0.5, 0.5]).unwrap();
    /// assert_eq!(full.len(), e.model.num_vars());
    /// assert!(e.complete(&[0.5, 0.0, 0.5]).is_none()); // not adjacent: no completion
    /// ```
    pub fn complete(&self, values: &[f64]) -> Option<Vec<f64>> {
        if values.len() != self.original_vars {
            return None;
        }
        if self.model.num_vars() == self.original_vars {
            return Some(values.to_vec());
        }
        let mut fixed = self.model.clone();
        for (i, &x) in values.iter().enumerate() {
            let v = fixed.var_at(i)?;
            let def = fixed.var_def(v)?;
            if !x.is_finite() || x < def.lower - START_TOLERANCE || x > def.upper + START_TOLERANCE
            {
                return None;
            }
            let mut x = x.clamp(def.lower, def.upper);
            if def.kind != VarKind::Continuous {
                x = x.round();
            }
            fixed.set_bounds(v, x, x).ok()?;
        }
        fixed.minimize(LinExpr::from(0.0)).ok()?;
        let s = fixed.solve().ok()?;
        (s.status == Status::Optimal).then_some(s.values?)
    }
}

impl Model {
    /// The column values of a start given in this model's variables, for
    /// [`SolveOptions::start`]: completed through `encoded` when the model
    /// was encoded, then placed by `lowered`'s column map.
    pub(crate) fn start_columns(
        &self,
        encoded: Option<&Encoded>,
        lowered: &crate::Lowered,
        values: &[f64],
    ) -> Option<Vec<f64>> {
        // a point that violates the model has no completion: say so cheaply
        if !self
            .check_relative(values, crate::CHECK_TOLERANCE)
            .ok()?
            .is_feasible()
        {
            return None;
        }
        let full = match encoded {
            Some(e) => e.complete(values)?,
            None if values.len() == self.num_vars() => values.to_vec(),
            None => return None,
        };
        let mut columns = vec![0.0; lowered.form.num_cols()];
        for (i, &c) in lowered.var_columns.iter().enumerate() {
            columns[c] = *full.get(i)?;
        }
        Some(columns)
    }
}

/// `options` with `start` (column values) as its start.
pub(crate) fn with_start(options: &SolveOptions, start: Option<Vec<f64>>) -> SolveOptions {
    let mut o = options.clone();
    if start.is_some() {
        o.start = start;
    }
    o
}
