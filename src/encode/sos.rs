//! The dispatch of SOS1 and SOS2 sets to their encodings, and the pieces
//! the encodings share.

use crate::error::ModelError;
use crate::var::VarDef;
use crate::{LinExpr, Var};

use super::members::MemberBounds;
use super::{dlog, incremental, linear, log, multiple_choice, zigzag};
use super::{EncodeError, Encoder, SosEncoding};

/// SOS2 over `members` (already in weight order).
pub(crate) fn encode_sos2(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
    encoding: SosEncoding,
) -> Result<(), EncodeError> {
    if encoding == SosEncoding::Native {
        let weights: Vec<f64> = (0..members.len()).map(|i| i as f64).collect();
        enc.push(crate::Constraint::sos2(members.to_vec(), weights))?;
        return Ok(());
    }
    require_convex_weights(enc, bounds, encoding)?;
    match encoding {
        SosEncoding::Logarithmic | SosEncoding::LogarithmicIb | SosEncoding::Auto => {
            log::encode_sos2(enc, members, bounds)?
        }
        SosEncoding::Linear | SosEncoding::ConvexCombination => {
            linear::encode_sos2(enc, members, bounds)?
        }
        SosEncoding::MultipleChoice => multiple_choice::encode_sos2(enc, members, bounds)?,
        SosEncoding::ZigZag => zigzag::encode_sos2(enc, members, zigzag::Codes::Binary)?,
        SosEncoding::ZigZagInteger => zigzag::encode_sos2(enc, members, zigzag::Codes::Integer)?,
        SosEncoding::Incremental => incremental::encode_sos2(enc, members)?,
        SosEncoding::DisaggregatedLogarithmic => dlog::encode_sos2(enc, members)?,
        SosEncoding::Native => unreachable!("handled above"),
    }
    Ok(())
}

/// SOS1 over `members` (already in weight order).
pub(crate) fn encode_sos1(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
    encoding: SosEncoding,
) -> Result<(), EncodeError> {
    if encoding == SosEncoding::Native {
        let weights: Vec<f64> = (0..members.len()).map(|i| i as f64).collect();
        enc.push(crate::Constraint::sos1(members.to_vec(), weights))?;
        return Ok(());
    }
    require_convex_weights(enc, bounds, encoding)?;
    match encoding {
        SosEncoding::Logarithmic | SosEncoding::LogarithmicIb | SosEncoding::Auto => {
            log::encode_sos1(enc, members, bounds)?
        }
        SosEncoding::Linear | SosEncoding::ConvexCombination | SosEncoding::MultipleChoice => {
            linear::encode_sos1(enc, members, bounds)?
        }
        SosEncoding::ZigZag => zigzag::encode_sos1(enc, members, zigzag::Codes::Binary)?,
        SosEncoding::ZigZagInteger => zigzag::encode_sos1(enc, members, zigzag::Codes::Integer)?,
        SosEncoding::Incremental => incremental::encode_sos1(enc, members)?,
        SosEncoding::DisaggregatedLogarithmic => dlog::encode_sos1(enc, members)?,
        SosEncoding::Native => unreachable!("handled above"),
    }
    Ok(())
}

/// An error when `encoding` needs convex weights and the members are not.
fn require_convex_weights(
    enc: &Encoder<'_>,
    bounds: &MemberBounds,
    encoding: SosEncoding,
) -> Result<(), EncodeError> {
    if encoding.needs_convex_weights() && *bounds != MemberBounds::Convex {
        return Err(EncodeError::NeedsConvexWeights {
            place: enc.place(),
            encoding: encoding.name(),
        });
    }
    Ok(())
}

/// `count` new binaries named `prefix0`, `prefix1`, ...
pub(crate) fn binaries(
    enc: &mut Encoder<'_>,
    count: usize,
    prefix: &str,
) -> Result<Vec<Var>, ModelError> {
    numbered_binaries(enc, count, prefix, |_| 0)
}

/// `count` new binaries named `prefix0`, `prefix1`, ... that code the
/// segment of an SOS2 set bit by bit, bit 0 lowest, ranked for branching
/// from the highest bit down:
/// bit `j` gets priority `j + 1 - count` (the highest 0, as an unranked
/// variable). The highest bit of a binary or a Gray code halves the range
/// of the index, the next halves those halves, and so on, so branching in
/// that order is a bisection whose every child keeps a contiguous run of
/// members, where a low bit leaves every other run (on ten of the
/// gripper's IK models at N = 8, 37 to 147 nodes where the same search
/// without the ranking took 37 to 695). SOS1 sets have no order, so their
/// bits stay unranked: ranking them only delays the branchings that decide
/// them (a collision row's choice of separating direction).
pub(crate) fn ranked_bits(
    enc: &mut Encoder<'_>,
    count: usize,
    prefix: &str,
) -> Result<Vec<Var>, ModelError> {
    numbered_binaries(enc, count, prefix, |j| j as i32 + 1 - count as i32)
}

/// `count` new binaries named `prefix0`, `prefix1`, ..., binary `j` with
/// branching priority `priority(j)`.
fn numbered_binaries(
    enc: &mut Encoder<'_>,
    count: usize,
    prefix: &str,
    priority: impl Fn(usize) -> i32,
) -> Result<Vec<Var>, ModelError> {
    (0..count)
        .map(|j| {
            enc.aux(
                VarDef::binary().priority(priority(j)),
                &format!("{prefix}{j}"),
            )
        })
        .collect()
}

/// `count` new binaries named `z0`, `z1`, ... with `sum z = 1`: one chosen.
pub(crate) fn one_hot(enc: &mut Encoder<'_>, count: usize) -> Result<Vec<Var>, ModelError> {
    let z = binaries(enc, count, "z")?;
    enc.push(sum(&z).equals(1.0))?;
    Ok(z)
}

/// `count` new continuous variables in `[0, 1]` named `prefix[0]`, `prefix[1]`, ...
pub(crate) fn fractions(
    enc: &mut Encoder<'_>,
    count: usize,
    prefix: &str,
) -> Result<Vec<Var>, ModelError> {
    (0..count)
        .map(|j| {
            enc.aux(
                VarDef::continuous().bounds(0.0, 1.0),
                &format!("{prefix}[{j}]"),
            )
        })
        .collect()
}

/// The sum of `vars`.
pub(crate) fn sum(vars: &[Var]) -> LinExpr {
    vars.iter().map(|&v| (v, 1.0)).collect()
}
