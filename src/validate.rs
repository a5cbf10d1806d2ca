//! Checks applied to every constraint before it enters a model.

use std::collections::HashSet;

use crate::constraint::{Constraint, LinearRow, SosSet};
use crate::error::ModelError;
use crate::var::VarKind;
use crate::{LinExpr, Model, Var};

impl Model {
    pub(crate) fn validate_constraint(
        &self,
        c: &Constraint,
        place: &str,
    ) -> Result<(), ModelError> {
        match c {
            Constraint::Linear(r) => check_row(self, r, place),
            Constraint::SecondOrderCone(k) => {
                non_empty(place, "the vector under the norm", k.x.len())?;
                check_expr(self, &k.t, place)?;
                k.x.iter().try_for_each(|e| check_expr(self, e, place))
            }
            Constraint::RotatedCone(k) => {
                non_empty(place, "the vector under the norm", k.w.len())?;
                check_expr(self, &k.u, place)?;
                check_expr(self, &k.v, place)?;
                k.w.iter().try_for_each(|e| check_expr(self, e, place))
            }
            Constraint::Sos1(s) | Constraint::Sos2(s) => check_sos(self, s, place),
            Constraint::Indicator(i) => {
                check_binary(self, i.binary, place)?;
                check_row(self, &i.row, place)
            }
            Constraint::BigM(b) => {
                check_binary(self, b.binary, place)?;
                if !(b.m.is_finite() && b.m >= 0.0) {
                    return Err(ModelError::InvalidBigM {
                        place: place.to_string(),
                        m: b.m,
                    });
                }
                check_row(self, &b.row, place)
            }
            Constraint::Grid(g) => {
                check_axes(place, &g.axes)?;
                let count = grid_points(place, &g.axes)?;
                if g.weights.len() != count {
                    return Err(ModelError::DimensionMismatch {
                        place: place.to_string(),
                        what: "grid weights".into(),
                        found: g.weights.len(),
                        expected: count,
                    });
                }
                check_distinct(self, &g.weights, place)
            }
            Constraint::PiecewiseLinear(p) => {
                check_breakpoints(place, &p.xs, &p.ys)?;
                check_expr(self, &p.x, place)?;
                check_expr(self, &p.y, place)
            }
        }
    }
}

/// Every handle in `e` belongs to `model` and every number is finite.
pub(crate) fn check_expr(model: &Model, e: &LinExpr, place: &str) -> Result<(), ModelError> {
    for (v, _) in e.terms() {
        model.check_owned(*v, place)?;
    }
    finite(place, e.numbers())
}

fn check_row(model: &Model, r: &LinearRow, place: &str) -> Result<(), ModelError> {
    check_expr(model, &r.expr, place)?;
    if r.lower.is_nan() || r.upper.is_nan() {
        return Err(ModelError::NonFinite {
            place: place.to_string(),
            value: f64::NAN,
        });
    }
    if r.lower > r.upper || r.lower == f64::INFINITY || r.upper == f64::NEG_INFINITY {
        return Err(ModelError::InvalidBounds {
            place: place.to_string(),
            lower: r.lower,
            upper: r.upper,
        });
    }
    Ok(())
}

fn check_binary(model: &Model, b: Var, place: &str) -> Result<(), ModelError> {
    model.check_owned(b, place)?;
    if model.vars[b.index()].kind != VarKind::Binary {
        return Err(ModelError::IndicatorNotBinary {
            place: place.to_string(),
            var: model.var_name(b).to_string(),
        });
    }
    Ok(())
}

fn check_sos(model: &Model, s: &SosSet, place: &str) -> Result<(), ModelError> {
    if s.vars.len() != s.weights.len() {
        return Err(ModelError::DimensionMismatch {
            place: place.to_string(),
            what: "SOS weights".into(),
            found: s.weights.len(),
            expected: s.vars.len(),
        });
    }
    if s.vars.len() < 2 {
        return Err(ModelError::SosTooSmall {
            place: place.to_string(),
            members: s.vars.len(),
        });
    }
    finite(place, s.weights.iter().copied())?;
    check_distinct(model, &s.vars, place)?;
    let mut sorted = s.weights.clone();
    sorted.sort_by(f64::total_cmp);
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        return Err(ModelError::SosRepeatedWeight {
            place: place.to_string(),
            weight: w[0],
        });
    }
    Ok(())
}

fn check_distinct(model: &Model, vars: &[Var], place: &str) -> Result<(), ModelError> {
    let mut seen = HashSet::with_capacity(vars.len());
    for &v in vars {
        model.check_owned(v, place)?;
        if !seen.insert(v) {
            return Err(ModelError::SosRepeatedMember {
                place: place.to_string(),
                var: model.var_name(v).to_string(),
            });
        }
    }
    Ok(())
}

/// The most points a grid may have (each is a weight variable).
pub(crate) const MAX_GRID_POINTS: usize = 1 << 24;

pub(crate) fn check_axes(place: &str, axes: &[Vec<f64>]) -> Result<(), ModelError> {
    non_empty(place, "the list of grid axes", axes.len())?;
    for axis in axes {
        increasing(place, axis)?;
    }
    grid_points(place, axes).map(|_| ())
}

/// The number of points of a grid: the product of its axis lengths,
/// checked against overflow and `MAX_GRID_POINTS`.
pub(crate) fn grid_points(place: &str, axes: &[Vec<f64>]) -> Result<usize, ModelError> {
    axes.iter()
        .try_fold(1usize, |n, a| n.checked_mul(a.len()))
        .filter(|&n| n <= MAX_GRID_POINTS)
        .ok_or_else(|| ModelError::GridTooLarge {
            place: place.to_string(),
            axes: axes.len(),
            limit: MAX_GRID_POINTS,
        })
}

pub(crate) fn check_breakpoints(place: &str, xs: &[f64], ys: &[f64]) -> Result<(), ModelError> {
    if xs.len() != ys.len() {
        return Err(ModelError::DimensionMismatch {
            place: place.to_string(),
            what: "function values".into(),
            found: ys.len(),
            expected: xs.len(),
        });
    }
    increasing(place, xs)?;
    finite(place, ys.iter().copied())
}

fn increasing(place: &str, xs: &[f64]) -> Result<(), ModelError> {
    if xs.len() < 2 {
        return Err(ModelError::SosTooSmall {
            place: place.to_string(),
            members: xs.len(),
        });
    }
    finite(place, xs.iter().copied())?;
    match xs.windows(2).position(|w| w[0] >= w[1]) {
        Some(i) => Err(ModelError::NotIncreasing {
            place: place.to_string(),
            index: i + 1,
        }),
        None => Ok(()),
    }
}

fn non_empty(place: &str, what: &str, len: usize) -> Result<(), ModelError> {
    if len == 0 {
        Err(ModelError::Empty {
            place: place.to_string(),
            what: what.to_string(),
        })
    } else {
        Ok(())
    }
}

fn finite(place: &str, mut values: impl Iterator<Item = f64>) -> Result<(), ModelError> {
    match values.find(|v| !v.is_finite()) {
        Some(value) => Err(ModelError::NonFinite {
            place: place.to_string(),
            value,
        }),
        None => Ok(()),
    }
}
