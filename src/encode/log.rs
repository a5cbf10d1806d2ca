//! The logarithmic encodings (Vielma and Nemhauser 2011, "Modeling
//! disjunctive constraints with a logarithmic number of binary variables
//! and constraints", Math. Prog. 128), the independent-branching
//! formulation of Huchette and Vielma.
//!
//! - Consumes: an SOS1 or SOS2 set whose members are convex weights or
//!   bounded.
//! - Produces: SOS1, `ceil(log2 n)` binaries coding the member; SOS2,
//!   `ceil(log2(n-1))` binaries Gray-coding the segment. For every bit, the
//!   members its value excludes are switched off
//!   ([`switch_off`](super::members::switch_off)): one row per side of the
//!   bit for convex weights or nonnegative members, two per member otherwise.

use crate::error::ModelError;
use crate::{LinExpr, Var};

use super::gray::{bits_for, sos1_member_sets, sos2_vertex_sets};
use super::members::{switch_off, MemberBounds};
use super::sos::{binaries, ranked_bits};
use super::Encoder;

/// SOS2 over `members`, in weight order.
pub(crate) fn encode_sos2(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
) -> Result<(), ModelError> {
    let (left, right) = sos2_vertex_sets(members.len());
    let bits = ranked_bits(enc, bits_for(members.len() - 1), "y")?;
    log_rows(enc, members, bounds, &bits, &left, &right)
}

/// SOS1 over `members`, in weight order.
pub(crate) fn encode_sos1(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
) -> Result<(), ModelError> {
    let (left, right) = sos1_member_sets(members.len());
    // an SOS1 set has no order, so a run of its members is no tighter
    // than any other choice: its bits stay unranked
    let bits = binaries(enc, bits_for(members.len()), "y")?;
    log_rows(enc, members, bounds, &bits, &left, &right)
}

/// For every bit `j`: the members of `left[j]` are off when `y_j = 0`, those of
/// `right[j]` when `y_j = 1`.
fn log_rows(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
    bits: &[Var],
    left: &[Vec<usize>],
    right: &[Vec<usize>],
) -> Result<(), ModelError> {
    for (j, &y) in bits.iter().enumerate() {
        switch_off(enc, members, &left[j], &LinExpr::from(y), bounds)?;
        switch_off(enc, members, &right[j], &(1.0 - y), bounds)?;
    }
    Ok(())
}
