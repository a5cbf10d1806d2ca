//! Symbolic constraints, kept as stated until the model is encoded or lowered.

use serde::{Deserialize, Serialize};

use crate::{LinExpr, Var};

/// A linear row `lower <= expr <= upper`; either side may be infinite.
///
/// ```
/// use mixcone::Model;
/// let mut m = Model::new();
/// let x = m.continuous(0.0, 10.0).unwrap();
/// let y = m.continuous(0.0, 10.0).unwrap();
/// let row = (x + 2.0 * y).leq(4.0);
/// assert_eq!(row.upper, 0.0); // stored as x + 2y - 4 <= 0
/// m.add(row).unwrap();
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearRow {
    /// The affine expression.
    pub expr: LinExpr,
    /// Lower bound, possibly `-inf`.
    #[serde(with = "crate::schema::bound")]
    pub lower: f64,
    /// Upper bound, possibly `+inf`.
    #[serde(with = "crate::schema::bound")]
    pub upper: f64,
}

impl LinearRow {
    /// `lower <= expr <= upper`.
    pub fn new(expr: LinExpr, lower: f64, upper: f64) -> Self {
        LinearRow { expr, lower, upper }
    }

    /// How far `values` lie outside the row (0 when satisfied).
    pub fn violation(&self, values: &[f64]) -> f64 {
        let v = self.expr.value(values);
        if v.is_nan() {
            return f64::INFINITY;
        }
        (self.lower - v).max(v - self.upper).max(0.0)
    }
}

/// The second-order cone `||x||_2 <= t` with affine `t` and entries of `x`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SecondOrderCone {
    /// The bound `t` (for `||A x + b|| <= c'x + d`: `c'x + d`).
    pub t: LinExpr,
    /// The entries of the vector under the norm.
    pub x: Vec<LinExpr>,
}

/// The rotated second-order cone `||w||_2^2 <= 2 u v`, `u, v >= 0`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RotatedCone {
    /// The first factor.
    pub u: LinExpr,
    /// The second factor.
    pub v: LinExpr,
    /// The entries of the vector under the squared norm.
    pub w: Vec<LinExpr>,
}

/// The members of an SOS1 or SOS2 set, ordered by their weights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SosSet {
    /// The members.
    pub vars: Vec<Var>,
    /// One distinct weight per member; members are ordered by increasing weight.
    pub weights: Vec<f64>,
}

impl SosSet {
    /// The members sorted by increasing weight.
    pub fn ordered(&self) -> Vec<Var> {
        let mut order: Vec<usize> = (0..self.vars.len()).collect();
        order.sort_by(|&a, &b| self.weights[a].total_cmp(&self.weights[b]));
        order.into_iter().map(|i| self.vars[i]).collect()
    }
}

/// `binary = active  =>  row holds`; nothing is required otherwise.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Indicator {
    /// The controlling binary variable.
    pub binary: Var,
    /// The value of the binary that switches the row on (`true` for 1).
    pub active: bool,
    /// The row enforced when on.
    pub row: LinearRow,
}

/// An explicit big-M row: `row` relaxed by `m` on each finite side unless `binary = active`.
///
/// With `active = true`: `lower - m (1 - b) <= expr <= upper + m (1 - b)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BigMRow {
    /// The controlling binary variable.
    pub binary: Var,
    /// The value of the binary that enforces the row.
    pub active: bool,
    /// The row.
    pub row: LinearRow,
    /// The relaxation constant, as given.
    pub m: f64,
}

impl BigMRow {
    /// The linear rows this big-M row stands for, one per finite side of `row`:
    /// with `off = 1 - b` (active = 1) or `off = b` (active = 0),
    /// `expr <= upper + m off` and `expr >= lower - m off`.
    pub fn rows(&self) -> Vec<LinearRow> {
        // m * off = m - m b (active) or m b (inactive)
        let slack = if self.active {
            LinExpr::from_constant(self.m) - self.binary * self.m
        } else {
            self.binary * self.m
        };
        let mut out = Vec::with_capacity(2);
        if self.row.upper.is_finite() {
            out.push(LinearRow::new(
                self.row.expr.clone() - slack.clone(),
                f64::NEG_INFINITY,
                self.row.upper,
            ));
        }
        if self.row.lower.is_finite() {
            out.push(LinearRow::new(
                self.row.expr.clone() + slack,
                self.row.lower,
                f64::INFINITY,
            ));
        }
        out
    }
}

/// A d-dimensional grid of convex weights (Liu et al.'s Eqs. 1 and 3):
/// `w >= 0`, `sum w = 1`, and on every axis the marginal weights
/// `mu_k[j] = sum of w over grid points whose k-th index is j` form an SOS2.
/// So the weights are supported on the corners of one grid cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GridSos2 {
    /// Breakpoints of every axis, strictly increasing.
    pub axes: Vec<Vec<f64>>,
    /// One weight per grid point, row-major (the last axis varies fastest).
    pub weights: Vec<Var>,
}

impl GridSos2 {
    /// Number of points along every axis.
    pub fn shape(&self) -> Vec<usize> {
        self.axes.iter().map(Vec::len).collect()
    }

    /// The row-major flat position of a multi-index.
    pub fn flat_index(&self, index: &[usize]) -> Option<usize> {
        if index.len() != self.axes.len() {
            return None;
        }
        let mut flat = 0;
        for (&i, axis) in index.iter().zip(&self.axes) {
            if i >= axis.len() {
                return None;
            }
            flat = flat * axis.len() + i;
        }
        Some(flat)
    }

    /// The multi-index of a row-major flat position.
    pub fn multi_index(&self, mut flat: usize) -> Vec<usize> {
        let mut index = vec![0; self.axes.len()];
        for (k, axis) in self.axes.iter().enumerate().rev() {
            index[k] = flat % axis.len();
            flat /= axis.len();
        }
        index
    }

    /// The marginal weight values of one axis at `values`.
    pub fn marginal_values(&self, axis: usize, values: &[f64]) -> Vec<f64> {
        let mut mu = vec![0.0; self.axes[axis].len()];
        for (flat, w) in self.weights.iter().enumerate() {
            mu[self.multi_index(flat)[axis]] += values[w.index()];
        }
        mu
    }
}

/// `y = f(x)` for the piecewise-linear `f` through `(xs[i], ys[i])`, with
/// `xs[0] <= x <= xs[n-1]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PiecewiseLinear {
    /// The argument.
    pub x: LinExpr,
    /// The value.
    pub y: LinExpr,
    /// Breakpoints, strictly increasing.
    pub xs: Vec<f64>,
    /// Function values at the breakpoints.
    pub ys: Vec<f64>,
}

impl PiecewiseLinear {
    /// `f(x)` by linear interpolation, `None` outside `[xs[0], xs[n-1]]`.
    pub fn eval(&self, x: f64) -> Option<f64> {
        let n = self.xs.len();
        if !(x >= self.xs[0] && x <= self.xs[n - 1]) {
            return None;
        }
        let seg = self.xs.partition_point(|&b| b <= x).clamp(1, n - 1) - 1;
        let (x0, x1) = (self.xs[seg], self.xs[seg + 1]);
        let t = (x - x0) / (x1 - x0);
        Some(self.ys[seg] + t * (self.ys[seg + 1] - self.ys[seg]))
    }
}

/// One symbolic constraint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Constraint {
    /// A linear row.
    Linear(LinearRow),
    /// A second-order cone.
    SecondOrderCone(SecondOrderCone),
    /// A rotated second-order cone.
    RotatedCone(RotatedCone),
    /// At most one member nonzero.
    Sos1(SosSet),
    /// At most two members nonzero, and then adjacent in weight order.
    Sos2(SosSet),
    /// A row switched on by a binary.
    Indicator(Indicator),
    /// A row relaxed by an explicit big-M unless a binary switches it on.
    BigM(BigMRow),
    /// A grid of convex weights with SOS2 marginals.
    Grid(GridSos2),
    /// A piecewise-linear function of one argument.
    PiecewiseLinear(PiecewiseLinear),
}

impl Constraint {
    /// A short name of the constraint's kind (`linear`, `soc`, `sos2`, ...).
    pub fn kind_name(&self) -> &'static str {
        match self {
            Constraint::Linear(_) => "linear",
            Constraint::SecondOrderCone(_) => "soc",
            Constraint::RotatedCone(_) => "rotated_soc",
            Constraint::Sos1(_) => "sos1",
            Constraint::Sos2(_) => "sos2",
            Constraint::Indicator(_) => "indicator",
            Constraint::BigM(_) => "big_m",
            Constraint::Grid(_) => "grid",
            Constraint::PiecewiseLinear(_) => "piecewise_linear",
        }
    }

    /// `||x||_2 <= t`.
    ///
    /// ```
    /// use mixcone::{Constraint, Model};
    /// let mut m = Model::new();
    /// let t = m.continuous(0.0, 10.0).unwrap();
    /// let x = m.continuous(-1.0, 1.0).unwrap();
    /// let y = m.continuous(-1.0, 1.0).unwrap();
    /// m.add(Constraint::soc(t, [x - 0.5, y.into()])).unwrap();
    /// ```
    pub fn soc(t: impl Into<LinExpr>, x: impl IntoIterator<Item = LinExpr>) -> Constraint {
        Constraint::SecondOrderCone(SecondOrderCone {
            t: t.into(),
            x: x.into_iter().collect(),
        })
    }

    /// `||A x + b||_2 <= c'x + d` from dense data; `a` has one row per entry of `b`
    /// and one column per variable in `vars`. Dimensions are checked when the
    /// constraint is added ([`crate::ModelError::DimensionMismatch`]).
    pub fn soc_affine(
        a: &[Vec<f64>],
        b: &[f64],
        c: &[f64],
        d: f64,
        vars: &[Var],
    ) -> Result<Constraint, crate::ModelError> {
        let mismatch = |what: &str, found, expected| crate::ModelError::DimensionMismatch {
            place: "second-order cone".into(),
            what: what.into(),
            found,
            expected,
        };
        if a.len() != b.len() {
            return Err(mismatch("A (rows)", a.len(), b.len()));
        }
        if c.len() != vars.len() {
            return Err(mismatch("c", c.len(), vars.len()));
        }
        let mut x = Vec::with_capacity(a.len());
        for (row, &bi) in a.iter().zip(b) {
            if row.len() != vars.len() {
                return Err(mismatch("a row of A", row.len(), vars.len()));
            }
            let mut e: LinExpr = vars.iter().copied().zip(row.iter().copied()).collect();
            e.add_constant(bi);
            x.push(e);
        }
        let mut t: LinExpr = vars.iter().copied().zip(c.iter().copied()).collect();
        t.add_constant(d);
        Ok(Constraint::soc(t, x))
    }

    /// `||w||_2^2 <= 2 u v`, `u, v >= 0`.
    pub fn rotated_soc(
        u: impl Into<LinExpr>,
        v: impl Into<LinExpr>,
        w: impl IntoIterator<Item = LinExpr>,
    ) -> Constraint {
        Constraint::RotatedCone(RotatedCone {
            u: u.into(),
            v: v.into(),
            w: w.into_iter().collect(),
        })
    }

    /// SOS1 over `vars`, ordered by `weights`.
    pub fn sos1(vars: impl Into<Vec<Var>>, weights: impl Into<Vec<f64>>) -> Constraint {
        Constraint::Sos1(SosSet {
            vars: vars.into(),
            weights: weights.into(),
        })
    }

    /// SOS2 over `vars`, ordered by `weights`.
    pub fn sos2(vars: impl Into<Vec<Var>>, weights: impl Into<Vec<f64>>) -> Constraint {
        Constraint::Sos2(SosSet {
            vars: vars.into(),
            weights: weights.into(),
        })
    }

    /// `binary = active => row`.
    pub fn indicator(binary: Var, active: bool, row: LinearRow) -> Constraint {
        Constraint::Indicator(Indicator {
            binary,
            active,
            row,
        })
    }

    /// `row` relaxed by `m` on each finite side unless `binary = active`.
    pub fn big_m(binary: Var, active: bool, row: LinearRow, m: f64) -> Constraint {
        Constraint::BigM(BigMRow {
            binary,
            active,
            row,
            m,
        })
    }

    /// Every variable handle the constraint mentions, mutably.
    pub(crate) fn vars_mut(&mut self) -> Vec<&mut Var> {
        let mut out: Vec<&mut Var> = Vec::new();
        match self {
            Constraint::Linear(r) => out.extend(r.expr.vars_mut()),
            Constraint::SecondOrderCone(c) => {
                out.extend(c.t.vars_mut());
                c.x.iter_mut().for_each(|e| out.extend(e.vars_mut()));
            }
            Constraint::RotatedCone(c) => {
                out.extend(c.u.vars_mut());
                out.extend(c.v.vars_mut());
                c.w.iter_mut().for_each(|e| out.extend(e.vars_mut()));
            }
            Constraint::Sos1(s) | Constraint::Sos2(s) => out.extend(s.vars.iter_mut()),
            Constraint::Indicator(i) => {
                out.push(&mut i.binary);
                out.extend(i.row.expr.vars_mut());
            }
            Constraint::BigM(b) => {
                out.push(&mut b.binary);
                out.extend(b.row.expr.vars_mut());
            }
            Constraint::Grid(g) => out.extend(g.weights.iter_mut()),
            Constraint::PiecewiseLinear(p) => {
                out.extend(p.x.vars_mut());
                out.extend(p.y.vars_mut());
            }
        }
        out
    }

    /// Every variable handle the constraint mentions.
    pub fn vars(&self) -> Vec<Var> {
        self.clone().vars_mut().into_iter().map(|v| *v).collect()
    }
}

impl From<LinearRow> for Constraint {
    fn from(r: LinearRow) -> Self {
        Constraint::Linear(r)
    }
}
