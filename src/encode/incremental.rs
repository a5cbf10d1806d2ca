//! The incremental formulation (Markowitz and Manne 1957; Dantzig 1960),
//! stated on the weights of an SOS2 (or SOS1) set.
//!
//! - Consumes: a set of convex weights.
//! - Produces, for `d = n - 1` segments: fill variables `delta_1..delta_d`
//!   in `[0, 1]`, binaries `w_1..w_(d-1)` with
//!   `delta_(s+1) <= w_s <= delta_s`, and the weights as differences:
//!   `lambda_0 = 1 - delta_1`, `lambda_v = delta_v - delta_(v+1)`,
//!   `lambda_d = delta_d`. The segments before the chosen one are full,
//!   those after it empty.
//! - SOS1: the same with binary `delta` and no `w` (`delta_(i+1) <= delta_i`):
//!   a unary code of the chosen weight.

use crate::error::ModelError;
use crate::{LinExpr, Var};

use super::sos::{binaries, fractions};
use super::Encoder;

/// SOS2 over `members` (convex weights, in weight order).
pub(crate) fn encode_sos2(enc: &mut Encoder<'_>, members: &[Var]) -> Result<(), ModelError> {
    let d = members.len() - 1;
    if d <= 1 {
        return Ok(()); // one segment: every point is in the set
    }
    let delta = fractions(enc, d, "delta")?;
    let w = binaries(enc, d - 1, "w")?;
    for s in 0..d - 1 {
        enc.push(LinExpr::from(delta[s + 1]).leq(w[s]))?;
        enc.push(LinExpr::from(w[s]).leq(delta[s]))?;
    }
    weights_from_fills(enc, members, &delta)
}

/// SOS1 over `members` (convex weights, in weight order).
pub(crate) fn encode_sos1(enc: &mut Encoder<'_>, members: &[Var]) -> Result<(), ModelError> {
    let n = members.len();
    if n <= 1 {
        return Ok(());
    }
    let delta = binaries(enc, n - 1, "delta")?;
    for s in 0..n - 2 {
        enc.push(LinExpr::from(delta[s + 1]).leq(delta[s]))?;
    }
    weights_from_fills(enc, members, &delta)
}

/// `lambda_0 = 1 - delta_1`, `lambda_v = delta_v - delta_(v+1)`, `lambda_last = delta_last`.
fn weights_from_fills(
    enc: &mut Encoder<'_>,
    members: &[Var],
    delta: &[Var],
) -> Result<(), ModelError> {
    let d = delta.len();
    for (v, &lambda) in members.iter().enumerate() {
        let mut value = LinExpr::new();
        if v == 0 {
            value += 1.0;
        } else {
            value.add_term(delta[v - 1], 1.0);
        }
        if v < d {
            value.add_term(delta[v], -1.0);
        }
        enc.push(LinExpr::from(lambda).equals(value))?;
    }
    Ok(())
}
