//! Indicators to big-M rows, with M from interval arithmetic over the row.

use crate::constraint::{Constraint, Indicator, LinearRow};
use crate::LinExpr;

use super::{EncodeError, Encoder};

/// The largest (`need_hi`) or smallest value of `expr` over the variable
/// bounds (stated, or implied by the rows where a stated one is infinite), or the first
/// variable whose needed bound is infinite with the side that is needed.
fn expr_range(
    enc: &mut Encoder<'_>,
    expr: &LinExpr,
    need_hi: bool,
) -> Result<f64, (usize, &'static str)> {
    let mut total = expr.constant();
    for (v, a) in expr.merged_terms() {
        let (lower, upper) = enc.bounds(v.index());
        // the end of the interval of a*x that pushes the sum up (need_hi) or down
        let use_upper = (a > 0.0) == need_hi;
        let bound = if use_upper { upper } else { lower };
        if !bound.is_finite() {
            return Err((v.index(), if use_upper { "upper" } else { "lower" }));
        }
        total += a * bound;
    }
    Ok(total)
}

/// `b = active => lower <= expr <= upper` becomes, per finite side, an explicit
/// big-M row with the tightest valid M: `M_up = max(0, max(expr) - upper)` and
/// `M_lo = max(0, lower - min(expr))`. A side that no point within the bounds
/// can violate needs no row.
pub(crate) fn encode_indicator(enc: &mut Encoder<'_>, ind: &Indicator) -> Result<(), EncodeError> {
    let row = &ind.row;
    let fail =
        |enc: &Encoder<'_>, (var, side): (usize, &'static str)| EncodeError::UnboundedIndicator {
            place: enc.place(),
            var: enc
                .out
                .var_name(enc.out.var_at(var).expect("index of a model variable"))
                .to_string(),
            side,
        };
    if row.upper.is_finite() {
        let hi = expr_range(enc, &row.expr, true).map_err(|e| fail(enc, e))?;
        let m = hi - row.upper;
        if m > 0.0 {
            let side = LinearRow::new(row.expr.clone(), f64::NEG_INFINITY, row.upper);
            enc.push(Constraint::big_m(ind.binary, ind.active, side, m))?;
        }
    }
    if row.lower.is_finite() {
        let lo = expr_range(enc, &row.expr, false).map_err(|e| fail(enc, e))?;
        let m = row.lower - lo;
        if m > 0.0 {
            let side = LinearRow::new(row.expr.clone(), row.lower, f64::INFINITY);
            enc.push(Constraint::big_m(ind.binary, ind.active, side, m))?;
        }
    }
    Ok(())
}
