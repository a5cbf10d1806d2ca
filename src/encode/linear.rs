//! The linear encodings: one binary per member (SOS1) or per segment
//! (SOS2). For SOS2 these are the rows of the convex-combination
//! formulation (Dantzig 1960), which `cc` names.
//!
//! - Consumes: an SOS1 or SOS2 set whose members are convex weights or
//!   bounded.
//! - Produces: binaries `z` with `sum z = 1`; SOS1, member `i` switched off
//!   unless `z_i = 1`; SOS2, member `i` switched off unless the segment
//!   before or after it is chosen (`x_i <= z_{i-1} + z_i` for convex weights).

use crate::error::ModelError;
use crate::{LinExpr, Var};

use super::members::{switch_off, MemberBounds};
use super::sos::one_hot;
use super::Encoder;

/// SOS2 over `members`, in weight order.
pub(crate) fn encode_sos2(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
) -> Result<(), ModelError> {
    let n = members.len();
    let z = one_hot(enc, n - 1)?;
    for i in 0..n {
        let mut on = LinExpr::new();
        if i > 0 {
            on.add_term(z[i - 1], 1.0);
        }
        if i < n - 1 {
            on.add_term(z[i], 1.0);
        }
        switch_off(enc, members, &[i], &on, bounds)?;
    }
    Ok(())
}

/// SOS1 over `members`, in weight order.
pub(crate) fn encode_sos1(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
) -> Result<(), ModelError> {
    let z = one_hot(enc, members.len())?;
    for (i, &zi) in z.iter().enumerate() {
        switch_off(enc, members, &[i], &LinExpr::from(zi), bounds)?;
    }
    Ok(())
}
