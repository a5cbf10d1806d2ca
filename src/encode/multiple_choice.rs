//! The multiple-choice formulation of SOS2 (Jeroslow and Lowe 1984; the
//! `MC` of Huchette and Vielma), stated on the weights: every segment owns
//! a binary and its own copy of its two members.
//!
//! - Consumes: an SOS2 set whose members are convex weights or bounded
//!   (an SOS1 under `mc` is the one-hot encoding of [`linear`](super::linear)).
//! - Produces, for segment `s` (members `s` and `s + 1`): a binary `z_s`,
//!   with `sum z = 1`, and copies `a_s` of member `s` and `b_s` of member
//!   `s + 1`; each member is the sum of its copies (`x_v = b_(v-1) + a_v`).
//!   - Convex weights: `a_s, b_s` in `[0, 1]` and `a_s + b_s = z_s`, the
//!     sharp disaggregated convex-combination rows.
//!   - Bounded members: `l z_s <= copy <= u z_s` with the member's bounds.

use crate::error::ModelError;
use crate::var::VarDef;
use crate::{LinExpr, Var};

use super::members::MemberBounds;
use super::sos::{one_hot, sum};
use super::Encoder;

/// SOS2 over `members`, in weight order.
pub(crate) fn encode_sos2(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
) -> Result<(), ModelError> {
    let n = members.len();
    if n <= 2 {
        return Ok(()); // one segment: every point is in the set
    }
    let z = one_hot(enc, n - 1)?;
    // copies[v]: the copies of member v, one per segment next to it
    let mut copies: Vec<LinExpr> = vec![LinExpr::new(); n];
    for (s, &zs) in z.iter().enumerate() {
        let mut pair = Vec::with_capacity(2);
        for (v, side) in [(s, "a"), (s + 1, "b")] {
            let (lower, upper) = match bounds {
                MemberBounds::Convex => (0.0, 1.0),
                MemberBounds::Bounded(b) => b[v],
            };
            let copy = enc.aux(
                VarDef::continuous().bounds(lower.min(0.0), upper.max(0.0)),
                &format!("{side}[{s}]"),
            )?;
            enc.push(LinExpr::from(copy).leq(LinExpr::from(zs) * upper))?;
            if lower != 0.0 {
                enc.push(LinExpr::from(copy).geq(LinExpr::from(zs) * lower))?;
            }
            copies[v].add_term(copy, 1.0);
            pair.push(copy);
        }
        if *bounds == MemberBounds::Convex {
            enc.push(sum(&pair).equals(zs))?;
        }
    }
    for (v, c) in copies.into_iter().enumerate() {
        enc.push(LinExpr::from(members[v]).equals(c))?;
    }
    Ok(())
}
