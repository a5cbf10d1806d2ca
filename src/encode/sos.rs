//! SOS1 and SOS2 encodings: logarithmic (Vielma and Nemhauser 2011) and linear.

use crate::error::ModelError;
use crate::var::VarDef;
use crate::{LinExpr, Var};

use super::gray::{bits_for, sos1_member_sets, sos2_vertex_sets};
use super::members::{switch_off, MemberBounds};
use super::{EncodeError, Encoder, SosEncoding};

/// SOS2 over `members` (already in weight order).
pub(crate) fn encode_sos2(
    enc: &mut Encoder<'_>,
    members: &[Var],
    bounds: &MemberBounds,
    encoding: SosEncoding,
) -> Result<(), EncodeError> {
    let n = members.len();
    if enc.keep_sos {
        let weights: Vec<f64> = (0..n).map(|i| i as f64).collect();
        enc.push(crate::Constraint::sos2(members.to_vec(), weights))?;
        return Ok(());
    }
    match encoding {
        SosEncoding::Logarithmic => {
            let (left, right) = sos2_vertex_sets(n);
            let bits = binaries(enc, bits_for(n - 1), "y")?;
            log_rows(enc, members, bounds, &bits, &left, &right)?;
        }
        SosEncoding::Linear => {
            // one binary per segment; member i is free when segment i-1 or i is chosen
            let z = binaries(enc, n - 1, "z")?;
            enc.push(z.iter().sum::<LinExpr>().equals(1.0))?;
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
        }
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
    let n = members.len();
    match encoding {
        SosEncoding::Logarithmic => {
            let (left, right) = sos1_member_sets(n);
            let bits = binaries(enc, bits_for(n), "y")?;
            log_rows(enc, members, bounds, &bits, &left, &right)?;
        }
        SosEncoding::Linear => {
            let z = binaries(enc, n, "z")?;
            enc.push(z.iter().sum::<LinExpr>().equals(1.0))?;
            for (i, &zi) in z.iter().enumerate() {
                switch_off(enc, members, &[i], &LinExpr::from(zi), bounds)?;
            }
        }
    }
    Ok(())
}

fn binaries(enc: &mut Encoder<'_>, count: usize, prefix: &str) -> Result<Vec<Var>, ModelError> {
    (0..count)
        .map(|j| enc.aux(VarDef::binary(), &format!("{prefix}{j}")))
        .collect()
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
