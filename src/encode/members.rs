//! Switching a set of SOS members off with one binary expression.

use crate::error::ModelError;
use crate::{LinExpr, Var};

use super::Encoder;

/// How the members of an SOS set are bounded.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum MemberBounds {
    /// Nonnegative convex weights (a row sums them to 1): the sum of any subset is at most 1.
    Convex,
    /// Finite `(lower, upper)` bounds, one per member in order.
    Bounded(Vec<(f64, f64)>),
}

/// Adds rows forcing the members in `set` (positions into `members`) to 0
/// whenever the binary expression `on` is 0, and leaving them free (within
/// their bounds) when it is 1.
///
/// - convex weights: `sum_S x_i <= on`;
/// - nonnegative bounded members: `sum_S x_i <= (sum_S u_i) on`;
/// - members that may be negative: `l_i on <= x_i <= u_i on` for each.
pub(crate) fn switch_off(
    enc: &mut Encoder<'_>,
    members: &[Var],
    set: &[usize],
    on: &LinExpr,
    bounds: &MemberBounds,
) -> Result<(), ModelError> {
    if set.is_empty() {
        return Ok(());
    }
    match bounds {
        MemberBounds::Convex => {
            let sum: LinExpr = set.iter().map(|&i| (members[i], 1.0)).collect();
            enc.push(sum.leq(on.clone()))
        }
        MemberBounds::Bounded(b) if set.iter().all(|&i| b[i].0 >= 0.0) => {
            let sum: LinExpr = set.iter().map(|&i| (members[i], 1.0)).collect();
            let m: f64 = set.iter().map(|&i| b[i].1).sum();
            enc.push(sum.leq(on.clone() * m))
        }
        MemberBounds::Bounded(b) => {
            for &i in set {
                let (lo, up) = b[i];
                enc.push(LinExpr::from(members[i]).leq(on.clone() * up))?;
                enc.push(LinExpr::from(members[i]).geq(on.clone() * lo))?;
            }
            Ok(())
        }
    }
}
