//! Lowering of an encoded model (rows, cones, SOS sets, bounds, integrality) to the
//! numeric [`StandardForm`].

use mixcone_api::{ConeBlock, ConeKind, ConeRows, CscMatrix, SosKind, StandardForm};

use crate::constraint::{BigMRow, Constraint, LinearRow};
use crate::error::LowerError;
use crate::{LinExpr, Model, Var};

/// A lowered model: the standard form and the maps between model variables
/// and columns, and between rows or cone blocks and the constraints they come from.
#[derive(Clone, Debug, PartialEq)]
pub struct Lowered {
    /// The numeric problem.
    pub form: StandardForm,
    /// Column of every model variable, by variable index (every variable gets one).
    pub var_columns: Vec<usize>,
    /// Constraint index of every linear row.
    pub row_constraint: Vec<usize>,
    /// Constraint index of every cone block.
    pub cone_constraint: Vec<usize>,
}

impl Lowered {
    /// The column of a model variable.
    pub fn column(&self, v: Var) -> Option<usize> {
        self.var_columns.get(v.index()).copied()
    }

    /// Model variable values (by variable index) from a vector of column values.
    pub fn model_values(&self, x: &[f64]) -> Vec<f64> {
        self.var_columns.iter().map(|&c| x[c]).collect()
    }
}

#[derive(Default)]
struct Rows {
    triplets: Vec<(usize, usize, f64)>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    origin: Vec<usize>,
}

impl Rows {
    /// Appends `lower <= terms + constant <= upper` as `lower - c <= terms <= upper - c`.
    fn push(&mut self, terms: &[(Var, f64)], constant: f64, lower: f64, upper: f64, origin: usize) {
        let r = self.lower.len();
        self.triplets
            .extend(terms.iter().map(|(v, c)| (r, v.index(), *c)));
        self.lower.push(lower - constant);
        self.upper.push(upper - constant);
        self.origin.push(origin);
    }

    fn push_row(&mut self, row: &LinearRow, origin: usize) {
        let terms = row.expr.merged_terms();
        self.push(&terms, row.expr.constant(), row.lower, row.upper, origin);
    }

    fn push_big_m(&mut self, b: &BigMRow, origin: usize) {
        for row in b.rows() {
            self.push_row(&row, origin);
        }
    }
}

#[derive(Default)]
struct Cones {
    triplets: Vec<(usize, usize, f64)>,
    offset: Vec<f64>,
    blocks: Vec<ConeBlock>,
    origin: Vec<usize>,
}

impl Cones {
    fn push(&mut self, kind: ConeKind, entries: &[&LinExpr], origin: usize) {
        for e in entries {
            let r = self.offset.len();
            self.triplets
                .extend(e.merged_terms().iter().map(|(v, c)| (r, v.index(), *c)));
            self.offset.push(e.constant());
        }
        self.blocks.push(ConeBlock {
            kind,
            dim: entries.len(),
        });
        self.origin.push(origin);
    }
}

impl Model {
    /// Lowers a model made only of linear rows, explicit big-M rows, cones,
    /// SOS sets (as natively branched sets, [`StandardForm::sos`]), bounds
    /// and integrality to the numeric standard form. Indicators, grids and
    /// piecewise-linear functions need the encoding pass first
    /// ([`LowerError::NeedsEncoding`]).
    ///
    /// ```
    /// use mixcone::Model;
    /// let mut m = Model::new();
    /// let x = m.continuous(0.0, 4.0).unwrap();
    /// let y = m.integer(0.0, 3.0).unwrap();
    /// m.add((x + 2.0 * y).between(1.0, 5.0)).unwrap();
    /// m.maximize(x + y + 1.0).unwrap();
    /// let low = m.lower().unwrap();
    /// assert_eq!(low.form.row_lower, vec![1.0]);
    /// assert_eq!(low.form.rows.get(0, 1), 2.0);
    /// assert_eq!(low.form.integer, vec![false, true]);
    /// assert_eq!(low.form.objective_constant, 1.0);
    /// ```
    pub fn lower(&self) -> Result<Lowered, LowerError> {
        let n = self.vars.len();
        let mut rows = Rows::default();
        let mut cones = Cones::default();
        let mut sos = Vec::new();
        for (index, c) in self.constraints.iter().enumerate() {
            match c {
                Constraint::Linear(r) => rows.push_row(r, index),
                Constraint::BigM(b) => rows.push_big_m(b, index),
                Constraint::SecondOrderCone(k) => {
                    let entries: Vec<&LinExpr> = std::iter::once(&k.t).chain(&k.x).collect();
                    cones.push(ConeKind::SecondOrder, &entries, index);
                }
                Constraint::RotatedCone(k) => {
                    let entries: Vec<&LinExpr> = [&k.u, &k.v].into_iter().chain(&k.w).collect();
                    cones.push(ConeKind::RotatedSecondOrder, &entries, index);
                }
                Constraint::Sos1(set) => sos.push(native_set(SosKind::One, set)),
                Constraint::Sos2(set) => sos.push(native_set(SosKind::Two, set)),
                other => {
                    return Err(LowerError::NeedsEncoding {
                        index,
                        name: self
                            .constraint_name(index)
                            .map(|n| format!(" ({n})"))
                            .unwrap_or_default(),
                        kind: other.kind_name(),
                    });
                }
            }
        }
        let mut objective = vec![0.0; n];
        for (v, c) in self.objective.merged_terms() {
            objective[v.index()] = c;
        }
        let m = rows.lower.len();
        let k = cones.offset.len();
        let form = StandardForm {
            sense: self.sense,
            objective,
            objective_constant: self.objective.constant(),
            col_lower: self.vars.iter().map(|d| d.lower).collect(),
            col_upper: self.vars.iter().map(|d| d.upper).collect(),
            integer: self.vars.iter().map(|d| d.kind.is_integral()).collect(),
            rows: CscMatrix::from_triplets(m, n, &rows.triplets)
                .expect("variables were checked when the constraints were added"),
            row_lower: rows.lower,
            row_upper: rows.upper,
            cones: ConeRows {
                matrix: CscMatrix::from_triplets(k, n, &cones.triplets)
                    .expect("variables were checked when the constraints were added"),
                offset: cones.offset,
                blocks: cones.blocks,
            },
            sos,
            branch_priority: self.branch_priorities(),
        };
        Ok(Lowered {
            form,
            var_columns: (0..n).collect(),
            row_constraint: rows.origin,
            cone_constraint: cones.origin,
        })
    }

    /// The variables' branching priorities, or none when all are 0.
    fn branch_priorities(&self) -> Vec<i32> {
        if self.vars.iter().all(|d| d.priority == 0) {
            Vec::new()
        } else {
            self.vars.iter().map(|d| d.priority).collect()
        }
    }
}

/// A model's SOS set as the form's: its members' columns in weight order.
fn native_set(kind: SosKind, set: &crate::constraint::SosSet) -> mixcone_api::SosSet {
    mixcone_api::SosSet {
        kind,
        columns: set.ordered().iter().map(|v| v.index()).collect(),
    }
}
