//! Evaluation of a candidate point against every original constraint.

use std::fmt;

use mixcone_api::{window_excess, ConeKind};

use crate::constraint::{Constraint, SosSet};
use crate::error::ModelError;
use crate::Model;

/// Where a violation occurs.
#[derive(Clone, Debug, PartialEq)]
pub enum Place {
    /// A variable's bounds, integrality or value.
    Variable {
        /// Its index.
        index: usize,
        /// Its name.
        name: String,
    },
    /// A constraint.
    Constraint {
        /// Its index.
        index: usize,
        /// Its name, if it has one.
        name: Option<String>,
    },
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::Variable { name, .. } => write!(f, "variable `{name}`"),
            Place::Constraint {
                index,
                name: Some(n),
            } => write!(f, "constraint {index} ({n})"),
            Place::Constraint { index, name: None } => write!(f, "constraint {index}"),
        }
    }
}

/// What is violated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ViolationKind {
    /// The value is NaN or infinite.
    NonFinite,
    /// Below the variable's lower bound.
    LowerBound,
    /// Above the variable's upper bound.
    UpperBound,
    /// An integer variable with a fractional value.
    Integrality,
    /// A linear row (or explicit big-M row).
    Row,
    /// A second-order or rotated cone.
    Cone,
    /// An SOS1 or SOS2 set.
    Sos,
    /// A row whose indicator is on.
    Indicator,
    /// A grid of convex weights (sum, sign or marginal SOS2).
    Grid,
    /// A piecewise-linear function.
    PiecewiseLinear,
}

/// One violated constraint or bound and by how much.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    /// Where.
    pub place: Place,
    /// What.
    pub kind: ViolationKind,
    /// By how much, in the constraint's own units.
    pub amount: f64,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {:?} violated by {:.3e}",
            self.place, self.kind, self.amount
        )
    }
}

/// The result of [`Model::check`].
#[derive(Clone, Debug, PartialEq, Default)]
pub struct CheckReport {
    /// Every violation larger than the tolerance.
    pub violations: Vec<Violation>,
}

impl CheckReport {
    /// True when nothing is violated.
    pub fn is_feasible(&self) -> bool {
        self.violations.is_empty()
    }

    /// The largest violation amount (0 when feasible).
    pub fn max_violation(&self) -> f64 {
        self.violations.iter().map(|v| v.amount).fold(0.0, f64::max)
    }
}

impl Model {
    /// Evaluates every original constraint at `values` (one per variable, by
    /// index): bounds, integrality, rows, cones, SOS sets, indicators, explicit
    /// big-M rows, grids and piecewise-linear functions. Returns each violation
    /// larger than `tol`, with its place and amount.
    ///
    /// ```
    /// use mixcone::{Constraint, Model, ViolationKind};
    /// let mut m = Model::new();
    /// let x = m.integer(0.0, 3.0).unwrap();
    /// let y = m.continuous(0.0, 3.0).unwrap();
    /// m.add_named("cap", (x + y).leq(4.0)).unwrap();
    /// assert!(m.check(&[2.0, 2.0], 1e-9).unwrap().is_feasible());
    /// let report = m.check(&[2.5, 2.0], 1e-9).unwrap();
    /// let kinds: Vec<_> = report.violations.iter().map(|v| v.kind).collect();
    /// assert_eq!(kinds, vec![ViolationKind::Integrality, ViolationKind::Row]);
    /// ```
    pub fn check(&self, values: &[f64], tol: f64) -> Result<CheckReport, ModelError> {
        self.check_within(values, tol, |_| tol)
    }

    /// [`Model::check`] with each tolerance relative to the size of what it
    /// checks: `tol` times the largest of 1 and the bound (for a variable's
    /// bounds), the value (integrality), `sum |a_j x_j| + |constant|` and the
    /// row's finite bounds (a row, indicator or big-M row, with `M`), the
    /// largest entry (a cone), the members' magnitudes (an SOS set) or the
    /// function's values (a piecewise-linear function). One large variable
    /// loosens no other constraint. The check every solve applies to its
    /// answer, with [`CHECK_TOLERANCE`](crate::CHECK_TOLERANCE).
    ///
    /// ```
    /// use mixcone::Model;
    /// let mut m = Model::new();
    /// let x = m.continuous(0.0, 10.0).unwrap();
    /// let big = m.continuous(0.0, 1e9).unwrap();
    /// m.add_named("x at least 1", (x + 0.0).geq(1.0)).unwrap();
    /// // 1e9 elsewhere does not excuse x = 0.5 in a row of size 1
    /// assert!(!m.check_relative(&[0.5, 1e9], 1e-6).unwrap().is_feasible());
    /// assert!(m.check_relative(&[1.0 - 1e-7, 1e9], 1e-6).unwrap().is_feasible());
    /// ```
    pub fn check_relative(&self, values: &[f64], tol: f64) -> Result<CheckReport, ModelError> {
        self.check_within(values, tol, |size: f64| tol * size.abs().max(1.0))
    }

    /// The check with `allowance(size)` as the tolerance of a part of size
    /// `size` (violations of constraints whose kind is decided with `tol`,
    /// such as an indicator's binary, use `tol` itself).
    fn check_within(
        &self,
        values: &[f64],
        tol: f64,
        allowance: impl Fn(f64) -> f64,
    ) -> Result<CheckReport, ModelError> {
        if values.len() != self.vars.len() {
            return Err(ModelError::ValueCount {
                expected: self.vars.len(),
                found: values.len(),
            });
        }
        let mut report = CheckReport::default();
        for (index, (def, &x)) in self.vars.iter().zip(values).enumerate() {
            let place = || Place::Variable {
                index,
                name: def.name.clone().unwrap_or_default(),
            };
            let mut push = |kind, amount: f64, size: f64| {
                if amount > allowance(size) {
                    report.violations.push(Violation {
                        place: place(),
                        kind,
                        amount,
                    });
                }
            };
            if !x.is_finite() {
                push(ViolationKind::NonFinite, f64::INFINITY, 0.0);
                continue;
            }
            push(
                ViolationKind::LowerBound,
                def.lower - x,
                finite_or_zero(def.lower),
            );
            push(
                ViolationKind::UpperBound,
                x - def.upper,
                finite_or_zero(def.upper),
            );
            if def.kind.is_integral() {
                push(ViolationKind::Integrality, (x - x.round()).abs(), x);
            }
        }
        for (index, c) in self.constraints.iter().enumerate() {
            let (kind, amount) = violation(c, values, tol);
            if amount > allowance(size(c, values)) {
                report.violations.push(Violation {
                    place: Place::Constraint {
                        index,
                        name: self.constraint_names[index].clone(),
                    },
                    kind,
                    amount,
                });
            }
        }
        Ok(report)
    }
}

/// `v`, or 0 when it is infinite (an infinite bound has no size).
fn finite_or_zero(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// `sum |a_j x_j| + |constant|` of `e` at `x`.
fn magnitude(e: &crate::LinExpr, x: &[f64]) -> f64 {
    e.terms()
        .iter()
        .map(|(v, c)| (c * x.get(v.index()).copied().unwrap_or(0.0)).abs())
        .sum::<f64>()
        + e.constant().abs()
}

/// The size of a row: its magnitude at `x` and its finite bounds.
fn row_size(r: &crate::constraint::LinearRow, x: &[f64]) -> f64 {
    magnitude(&r.expr, x)
        .max(finite_or_zero(r.lower).abs())
        .max(finite_or_zero(r.upper).abs())
}

/// The size of constraint `c` at `x`, which its violation is measured against
/// in [`Model::check_relative`].
fn size(c: &Constraint, x: &[f64]) -> f64 {
    let largest = |es: &[&crate::LinExpr]| es.iter().map(|e| magnitude(e, x)).fold(0.0, f64::max);
    let members = |s: &SosSet| s.ordered().iter().map(|v| x[v.index()].abs()).sum::<f64>();
    let size = match c {
        Constraint::Linear(r) => row_size(r, x),
        Constraint::SecondOrderCone(k) => {
            largest(&std::iter::once(&k.t).chain(&k.x).collect::<Vec<_>>())
        }
        Constraint::RotatedCone(k) => {
            largest(&[&k.u, &k.v].into_iter().chain(&k.w).collect::<Vec<_>>())
        }
        Constraint::Sos1(s) | Constraint::Sos2(s) => members(s),
        Constraint::Indicator(i) => row_size(&i.row, x),
        Constraint::BigM(b) => row_size(&b.row, x).max(b.m.abs()),
        Constraint::Grid(_) => 1.0,
        Constraint::PiecewiseLinear(p) => {
            let ys = p.ys.iter().fold(0.0f64, |m, y| m.max(y.abs()));
            magnitude(&p.x, x).max(magnitude(&p.y, x)).max(ys)
        }
    };
    if size.is_nan() {
        0.0
    } else {
        size
    }
}

fn violation(c: &Constraint, x: &[f64], tol: f64) -> (ViolationKind, f64) {
    let eval = |es: &[crate::LinExpr]| es.iter().map(|e| e.value(x)).collect::<Vec<_>>();
    match c {
        Constraint::Linear(r) => (ViolationKind::Row, r.violation(x)),
        Constraint::SecondOrderCone(k) => {
            let mut g = vec![k.t.value(x)];
            g.extend(eval(&k.x));
            (
                ViolationKind::Cone,
                nan_is_inf(ConeKind::SecondOrder.violation(&g)),
            )
        }
        Constraint::RotatedCone(k) => {
            let mut g = vec![k.u.value(x), k.v.value(x)];
            g.extend(eval(&k.w));
            (
                ViolationKind::Cone,
                nan_is_inf(ConeKind::RotatedSecondOrder.violation(&g)),
            )
        }
        Constraint::Sos1(s) => (ViolationKind::Sos, sos_excess(s, x, 1)),
        Constraint::Sos2(s) => (ViolationKind::Sos, sos_excess(s, x, 2)),
        Constraint::Indicator(i) => {
            let b = x[i.binary.index()];
            let on = if i.active { 1.0 } else { 0.0 };
            let amount = if (b - on).abs() <= tol {
                i.row.violation(x)
            } else {
                0.0
            };
            (ViolationKind::Indicator, amount)
        }
        Constraint::BigM(b) => {
            let v = b.row.expr.value(x);
            let bin = x[b.binary.index()];
            let off = if b.active { 1.0 - bin } else { bin };
            let slack = b.m * off;
            let amount = (b.row.lower - slack - v)
                .max(v - b.row.upper - slack)
                .max(0.0);
            (ViolationKind::Row, nan_is_inf(amount))
        }
        Constraint::Grid(g) => {
            let w: Vec<f64> = g.weights.iter().map(|v| x[v.index()]).collect();
            let mut amount = (w.iter().sum::<f64>() - 1.0).abs();
            amount = amount.max(w.iter().map(|&v| -v).fold(0.0, f64::max));
            for axis in 0..g.axes.len() {
                amount = amount.max(window_excess(&g.marginal_values(axis, x), 2));
            }
            (ViolationKind::Grid, nan_is_inf(amount))
        }
        Constraint::PiecewiseLinear(p) => {
            let (xv, yv) = (p.x.value(x), p.y.value(x));
            let n = p.xs.len();
            let clamped = xv.clamp(p.xs[0], p.xs[n - 1]);
            let outside = (xv - clamped).abs();
            let fy = p.eval(clamped).unwrap_or(f64::NAN);
            (
                ViolationKind::PiecewiseLinear,
                nan_is_inf(outside + (yv - fy).abs()),
            )
        }
    }
}

fn nan_is_inf(v: f64) -> f64 {
    if v.is_nan() {
        f64::INFINITY
    } else {
        v
    }
}

/// Total magnitude of the members outside the best window of `width`
/// consecutive members in weight order.
fn sos_excess(s: &SosSet, x: &[f64], width: usize) -> f64 {
    let values: Vec<f64> = s.ordered().iter().map(|v| x[v.index()]).collect();
    nan_is_inf(window_excess(&values, width))
}
