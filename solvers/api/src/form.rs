//! The numeric standard form every backend receives.

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::{ConeKind, ConeRows, CscError, CscMatrix, LinearRow, SosSet};

/// Whether the objective is minimised or maximised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Sense {
    /// Minimise the objective.
    #[default]
    Minimize,
    /// Maximise the objective.
    Maximize,
}

/// A mixed-integer conic problem in numbers only:
///
/// ```text
/// min or max  objective' x + objective_constant
/// subject to  row_lower <= rows * x <= row_upper
///             cones.matrix * x + cones.offset  in  K_1 x ... x K_p
///             col_lower <= x <= col_upper,   x_j integer where integer[j]
///             (x_j for j in S) in SOS1 or SOS2, for every set S in sos
/// ```
///
/// Infinite bounds are `f64::INFINITY` / `f64::NEG_INFINITY`; equal lower and
/// upper bounds make an equality.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct StandardForm {
    /// Direction of optimisation.
    pub sense: Sense,
    /// Linear objective coefficients, one per column.
    pub objective: Vec<f64>,
    /// Constant added to the objective.
    pub objective_constant: f64,
    /// Lower bound of every column.
    pub col_lower: Vec<f64>,
    /// Upper bound of every column.
    pub col_upper: Vec<f64>,
    /// Integrality of every column.
    pub integer: Vec<bool>,
    /// Linear rows, `nrows x ncols`.
    pub rows: CscMatrix,
    /// Lower bound of every linear row.
    pub row_lower: Vec<f64>,
    /// Upper bound of every linear row.
    pub row_upper: Vec<f64>,
    /// Conic rows.
    pub cones: ConeRows,
    /// Special ordered sets, for backends that branch on them natively
    /// ([`Capabilities::sos`](crate::Capabilities::sos)).
    #[serde(default)]
    pub sos: Vec<SosSet>,
    /// Branching priority of every column, or empty for all 0: among the
    /// fractional integers of a relaxation, a branch-and-bound branches on
    /// one of the highest priority ([`StandardForm::priority`]). An
    /// encoding ranks the binaries it adds this way (the logarithmic
    /// encoding's high bits, which halve the set, before its low bits).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub branch_priority: Vec<i32>,
}

/// A standard form whose parts do not fit together.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FormError {
    /// Two arrays that must have the same length do not.
    #[error("dimension mismatch: {what} has length {found}, expected {expected}")]
    Dimension {
        /// Which array.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The length it should have.
        expected: usize,
    },
    /// A coefficient or bound is NaN, or infinite where only finite values fit.
    #[error("non-finite number in {what} at index {index}")]
    NonFinite {
        /// Which array.
        what: &'static str,
        /// Position in it.
        index: usize,
    },
    /// A lower bound exceeds its upper bound.
    #[error("{what} {index} has lower bound {lower} above upper bound {upper}")]
    EmptyInterval {
        /// Columns or rows.
        what: &'static str,
        /// Which one.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A cone block is smaller than its kind allows, or the blocks do not cover the cone rows.
    #[error("cone block {index}: {reason}")]
    Cone {
        /// Block index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A special ordered set is empty, repeats a column or names a missing one.
    #[error("SOS set {index}: {reason}")]
    Sos {
        /// Set index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A sparse matrix is malformed.
    #[error(transparent)]
    Matrix(#[from] crate::CscError),
}

impl Sense {
    /// `1` when minimising, `-1` when maximising: `sign * objective` is minimised.
    ///
    /// ```
    /// assert_eq!(mixcone_api::Sense::Maximize.sign(), -1.0);
    /// ```
    pub fn sign(self) -> f64 {
        match self {
            Sense::Minimize => 1.0,
            Sense::Maximize => -1.0,
        }
    }
}

impl StandardForm {
    /// The branching priority of column `col` (0 when none is given).
    ///
    /// ```
    /// use mixcone_api::StandardForm;
    /// let form = StandardForm { branch_priority: vec![0, -1], ..Default::default() };
    /// assert_eq!((form.priority(1), form.priority(5)), (-1, 0));
    /// ```
    pub fn priority(&self, col: usize) -> i32 {
        self.branch_priority.get(col).copied().unwrap_or(0)
    }

    /// Whether the form is a feasibility problem: every objective
    /// coefficient is zero.
    ///
    /// ```
    /// use mixcone_api::StandardForm;
    /// let form = StandardForm { objective: vec![0.0, 0.0], ..Default::default() };
    /// assert!(form.is_feasibility());
    /// ```
    pub fn is_feasibility(&self) -> bool {
        self.objective.iter().all(|&c| c == 0.0)
    }

    /// Rounds the integer columns of `x` to the nearest integer.
    pub fn round_integers(&self, x: &mut [f64]) {
        for (v, &int) in x.iter_mut().zip(&self.integer) {
            if int {
                *v = v.round();
            }
        }
    }

    /// Fixes, in the box `[lower, upper]`, the discrete choices `point`
    /// makes: its integer columns at their (rounded) values and, for every
    /// SOS set, the members outside the point's best window at zero. Returns
    /// false when that leaves the box empty. The continuous problem left is
    /// what both mixed-integer algorithms re-solve to polish a point.
    ///
    /// ```
    /// use mixcone_api::{SosKind, SosSet, StandardForm};
    /// let form = StandardForm {
    ///     objective: vec![0.0; 3],
    ///     col_lower: vec![0.0; 3],
    ///     col_upper: vec![1.0, 1.0, 5.0],
    ///     integer: vec![false, false, true],
    ///     sos: vec![SosSet { kind: SosKind::One, columns: vec![0, 1] }],
    ///     ..Default::default()
    /// };
    /// let (mut lower, mut upper) = (form.col_lower.clone(), form.col_upper.clone());
    /// assert!(form.pin_discrete_choices(&[0.1, 0.7, 2.2], &mut lower, &mut upper));
    /// assert_eq!((lower, upper), (vec![0.0, 0.0, 2.0], vec![0.0, 1.0, 2.0]));
    /// ```
    pub fn pin_discrete_choices(
        &self,
        point: &[f64],
        lower: &mut [f64],
        upper: &mut [f64],
    ) -> bool {
        for (j, &v) in point.iter().enumerate() {
            if self.integer[j] {
                let v = v.round();
                (lower[j], upper[j]) = (v, v);
            }
        }
        for set in &self.sos {
            for p in set.outside_best_window(point) {
                let j = set.columns[p];
                (lower[j], upper[j]) = (lower[j].max(0.0), upper[j].min(0.0));
            }
        }
        lower.iter().zip(upper.iter()).all(|(l, u)| l <= u)
    }

    /// This form with `rows` appended after its own rows (the cuts of an
    /// outer approximation); an error when a row names a column the form
    /// does not have.
    ///
    /// ```
    /// use mixcone_api::{LinearRow, StandardForm};
    /// let form = StandardForm { objective: vec![1.0; 2], col_lower: vec![0.0; 2],
    ///     col_upper: vec![1.0; 2], integer: vec![false; 2], ..Default::default() };
    /// let row = LinearRow { terms: vec![(0, 1.0), (1, 1.0)], lower: 1.0, upper: f64::INFINITY };
    /// let cut = form.with_rows(&[row]).unwrap();
    /// assert_eq!((cut.num_rows(), cut.row_lower[0]), (1, 1.0));
    /// ```
    pub fn with_rows(&self, rows: &[LinearRow]) -> Result<StandardForm, CscError> {
        let mut f = self.clone();
        let m0 = f.num_rows();
        let mut triplets: Vec<(usize, usize, f64)> = self.rows.triplets().collect();
        for (k, row) in rows.iter().enumerate() {
            triplets.extend(row.terms.iter().map(|&(j, a)| (m0 + k, j, a)));
            f.row_lower.push(row.lower);
            f.row_upper.push(row.upper);
        }
        f.rows = CscMatrix::from_triplets(m0 + rows.len(), f.num_cols(), &triplets)?;
        Ok(f)
    }

    /// Number of columns (variables).
    pub fn num_cols(&self) -> usize {
        self.objective.len()
    }

    /// Number of linear rows.
    pub fn num_rows(&self) -> usize {
        self.row_lower.len()
    }

    /// True when some column is integer.
    pub fn has_integers(&self) -> bool {
        self.integer.iter().any(|&b| b)
    }

    /// True when the form has special ordered sets.
    pub fn has_sos(&self) -> bool {
        !self.sos.is_empty()
    }

    /// True when some cone block is of the given kind.
    pub fn has_cone(&self, kind: ConeKind) -> bool {
        self.cones.blocks.iter().any(|b| b.kind == kind)
    }

    /// The objective value at `x` in the form's own sense.
    pub fn objective_value(&self, x: &[f64]) -> f64 {
        self.objective
            .iter()
            .zip(x)
            .map(|(c, v)| c * v)
            .sum::<f64>()
            + self.objective_constant
    }

    /// The largest violation at `x` of any column bound, integrality, linear row
    /// or cone block, in absolute terms (0 when `x` is feasible); infinite for a
    /// point of the wrong length or with non-finite entries.
    ///
    /// ```
    /// use mixcone_api::{CscMatrix, StandardForm};
    /// let form = StandardForm {
    ///     objective: vec![0.0],
    ///     col_lower: vec![0.0],
    ///     col_upper: vec![2.0],
    ///     integer: vec![true],
    ///     ..Default::default()
    /// };
    /// assert_eq!(form.max_violation(&[1.0]), 0.0);
    /// assert_eq!(form.max_violation(&[1.5]), 0.5);
    /// ```
    pub fn max_violation(&self, x: &[f64]) -> f64 {
        if x.len() != self.num_cols() || x.iter().any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        let mut worst = 0.0f64;
        for (j, &v) in x.iter().enumerate() {
            worst = worst.max(self.col_lower[j] - v).max(v - self.col_upper[j]);
            if self.integer[j] {
                worst = worst.max((v - v.round()).abs());
            }
        }
        if self.num_rows() > 0 {
            for (i, a) in self.rows.mul_vec(x).into_iter().enumerate() {
                worst = worst.max(self.row_lower[i] - a).max(a - self.row_upper[i]);
            }
        }
        self.cone_blocks_at(x, |kind, block| {
            worst = worst.max(kind.violation(block));
        });
        for set in &self.sos {
            worst = worst.max(set.violation(x));
        }
        worst
    }

    /// Calls `visit` with each cone block's kind and its entries `G x + h`
    /// at `x`.
    fn cone_blocks_at(&self, x: &[f64], mut visit: impl FnMut(ConeKind, &[f64])) {
        if self.cones.is_empty() {
            return;
        }
        let mut g = self.cones.matrix.mul_vec(x);
        g.iter_mut()
            .zip(&self.cones.offset)
            .for_each(|(gi, h)| *gi += h);
        for (b, start) in self.cones.blocks.iter().zip(self.cones.block_starts()) {
            visit(b.kind, &g[start..start + b.dim]);
        }
    }

    /// Whether `x` is feasible within `tolerance`, relative to the size of
    /// each part of the check: a bound's violation against the largest of 1
    /// and the bound, integrality against the largest of 1 and the value, a
    /// row's against the largest of 1, its bound and `sum_j |a_ij x_j|`, and
    /// a cone block's against the largest of 1 and its entries. One large
    /// variable elsewhere loosens no row. The test both mixed-integer
    /// algorithms apply to a candidate before it becomes an incumbent.
    ///
    /// ```
    /// use mixcone_api::{CscMatrix, StandardForm};
    /// let form = StandardForm {
    ///     objective: vec![0.0, 0.0],
    ///     col_lower: vec![0.0, 0.0],
    ///     col_upper: vec![1e6, 1e6],
    ///     integer: vec![false, false],
    ///     // x0 >= 1
    ///     rows: CscMatrix::from_triplets(1, 2, &[(0, 0, 1.0)]).unwrap(),
    ///     row_lower: vec![1.0],
    ///     row_upper: vec![f64::INFINITY],
    ///     ..Default::default()
    /// };
    /// assert!(form.is_feasible_within(&[1.0 - 1e-7, 0.0], 1e-6));
    /// assert!(!form.is_feasible_within(&[1.0 - 1e-5, 0.0], 1e-6));
    /// assert!(form.is_feasible_within(&[1.0, 1e6 + 0.5], 1e-6));
    /// // a large x1 does not excuse the row on x0
    /// assert!(!form.is_feasible_within(&[0.5, 1e6], 1e-6));
    /// ```
    pub fn is_feasible_within(&self, x: &[f64], tolerance: f64) -> bool {
        self.max_relative_violation(x) <= tolerance
    }

    /// The largest violation at `x`, each relative to its own size as in
    /// [`is_feasible_within`](Self::is_feasible_within) (0 when feasible,
    /// infinite for a point of the wrong length or with non-finite entries).
    pub fn max_relative_violation(&self, x: &[f64]) -> f64 {
        if x.len() != self.num_cols() || x.iter().any(|v| !v.is_finite()) {
            return f64::INFINITY;
        }
        // an infinite bound is never violated by a finite point
        let relative = |violation: f64, size: f64| {
            if violation.is_finite() {
                violation / size.abs().max(1.0)
            } else {
                0.0
            }
        };
        let mut worst = 0.0f64;
        for (j, &v) in x.iter().enumerate() {
            worst = worst
                .max(relative(self.col_lower[j] - v, self.col_lower[j]))
                .max(relative(v - self.col_upper[j], self.col_upper[j]));
            if self.integer[j] {
                worst = worst.max(relative((v - v.round()).abs(), v));
            }
        }
        if self.num_rows() > 0 {
            let mut magnitude = vec![0.0; self.num_rows()];
            for (i, j, a) in self.rows.triplets() {
                magnitude[i] += (a * x[j]).abs();
            }
            for (i, a) in self.rows.mul_vec(x).into_iter().enumerate() {
                let size = |bound: f64| {
                    if bound.is_finite() {
                        magnitude[i].max(bound.abs())
                    } else {
                        magnitude[i]
                    }
                };
                worst = worst
                    .max(relative(self.row_lower[i] - a, size(self.row_lower[i])))
                    .max(relative(a - self.row_upper[i], size(self.row_upper[i])));
            }
        }
        self.cone_blocks_at(x, |kind, block| {
            let size = block.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            worst = worst.max(relative(kind.violation(block), size));
        });
        for set in &self.sos {
            worst = worst.max(relative(set.violation(x), set.magnitude(x)));
        }
        worst
    }

    /// Checks dimensions, finiteness of coefficients (bounds may be infinite,
    /// never NaN), bound order and cone block sizes.
    pub fn validate(&self) -> Result<(), FormError> {
        let n = self.num_cols();
        let m = self.num_rows();
        let dim = |what, found, expected| {
            if found == expected {
                Ok(())
            } else {
                Err(FormError::Dimension {
                    what,
                    found,
                    expected,
                })
            }
        };
        dim("col_lower", self.col_lower.len(), n)?;
        dim("col_upper", self.col_upper.len(), n)?;
        dim("integer", self.integer.len(), n)?;
        if !self.branch_priority.is_empty() {
            dim("branch_priority", self.branch_priority.len(), n)?;
        }
        dim("row_upper", self.row_upper.len(), m)?;
        dim("rows (row count)", self.rows.nrows, m)?;
        // An empty matrix (no rows) fits any number of columns.
        if m > 0 {
            dim("rows (column count)", self.rows.ncols, n)?;
        }
        let k = self.cones.offset.len();
        dim("cone matrix (row count)", self.cones.matrix.nrows, k)?;
        if k > 0 {
            dim("cone matrix (column count)", self.cones.matrix.ncols, n)?;
        }
        self.rows.check()?;
        self.cones.matrix.check()?;
        finite("objective", &self.objective)?;
        finite("objective_constant", &[self.objective_constant])?;
        finite("rows", &self.rows.nzval)?;
        finite("cone matrix", &self.cones.matrix.nzval)?;
        finite("cone offset", &self.cones.offset)?;
        intervals("column", &self.col_lower, &self.col_upper)?;
        intervals("row", &self.row_lower, &self.row_upper)?;
        let mut covered = 0;
        for (index, b) in self.cones.blocks.iter().enumerate() {
            if b.dim < b.kind.min_dim() {
                return Err(FormError::Cone {
                    index,
                    reason: format!("dimension {} below the minimum {}", b.dim, b.kind.min_dim()),
                });
            }
            covered += b.dim;
        }
        if covered != k {
            return Err(FormError::Cone {
                index: self.cones.blocks.len(),
                reason: format!("blocks cover {covered} rows but there are {k} cone rows"),
            });
        }
        self.validate_sos()
    }

    /// Every set names existing columns, at least one, each once.
    fn validate_sos(&self) -> Result<(), FormError> {
        let n = self.num_cols();
        for (index, set) in self.sos.iter().enumerate() {
            let fail = |reason: String| Err(FormError::Sos { index, reason });
            if set.columns.is_empty() {
                return fail("no members".to_string());
            }
            if let Some(&j) = set.columns.iter().find(|&&j| j >= n) {
                return fail(format!("column {j} is not one of the {n} columns"));
            }
            let mut sorted = set.columns.clone();
            sorted.sort_unstable();
            if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
                return fail(format!("column {} appears twice", w[0]));
            }
        }
        Ok(())
    }
}

fn finite(what: &'static str, values: &[f64]) -> Result<(), FormError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(FormError::NonFinite { what, index }),
        None => Ok(()),
    }
}

fn intervals(what: &'static str, lower: &[f64], upper: &[f64]) -> Result<(), FormError> {
    for (index, (&lo, &up)) in lower.iter().zip(upper).enumerate() {
        if lo.is_nan() || up.is_nan() || lo == f64::INFINITY || up == f64::NEG_INFINITY {
            return Err(FormError::NonFinite {
                what: if what == "row" {
                    "row bounds"
                } else {
                    "column bounds"
                },
                index,
            });
        }
        if lo > up {
            return Err(FormError::EmptyInterval {
                what,
                index,
                lower: lo,
                upper: up,
            });
        }
    }
    Ok(())
}
