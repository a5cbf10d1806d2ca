//! The disaggregated logarithmic formulation (Vielma, Ahmed and Nemhauser
//! 2010, "Mixed-integer models for nonseparable piecewise-linear
//! optimization", Operations Research 58), stated on the weights.
//!
//! - Consumes: an SOS2 (or SOS1) set of convex weights.
//! - Produces, for `d = n - 1` segments and `k = ceil(log2 d)`: copies
//!   `a_s` of member `s` and `b_s` of member `s + 1` for every segment, in
//!   `[0, 1]`, with each member the sum of its copies and the segment
//!   masses `m_s = a_s + b_s` summing to 1, and `k` binaries with
//!   `sum_{s: bit j of s is 1} m_s = y_j`. The masses are convex weights
//!   whose combination of distinct binary codes is binary, so exactly one
//!   segment has mass.
//! - SOS1: `sum_{i: bit j of i is 1} lambda_i = y_j` over `ceil(log2 n)`
//!   binaries: the weights are their own masses.

use crate::error::ModelError;
use crate::{LinExpr, Var};

use super::gray::bits_for;
use super::sos::{binaries, fractions, ranked_bits, sum};
use super::Encoder;

/// SOS2 over `members` (convex weights, in weight order).
pub(crate) fn encode_sos2(enc: &mut Encoder<'_>, members: &[Var]) -> Result<(), ModelError> {
    let d = members.len() - 1;
    if d <= 1 {
        return Ok(()); // one segment: every point is in the set
    }
    let a = fractions(enc, d, "a")?;
    let b = fractions(enc, d, "b")?;
    for (v, &lambda) in members.iter().enumerate() {
        let mut copies = LinExpr::new();
        if v > 0 {
            copies.add_term(b[v - 1], 1.0);
        }
        if v < d {
            copies.add_term(a[v], 1.0);
        }
        enc.push(LinExpr::from(lambda).equals(copies))?;
    }
    let masses: Vec<LinExpr> = (0..d).map(|s| sum(&[a[s], b[s]])).collect();
    enc.push(masses.iter().cloned().sum::<LinExpr>().equals(1.0))?;
    let bits = ranked_bits(enc, bits_for(masses.len()), "y")?;
    code_rows(enc, &masses, &bits)
}

/// SOS1 over `members` (convex weights, in weight order).
pub(crate) fn encode_sos1(enc: &mut Encoder<'_>, members: &[Var]) -> Result<(), ModelError> {
    let masses: Vec<LinExpr> = members.iter().map(|&v| LinExpr::from(v)).collect();
    // unordered members: the bits stay unranked (see `ranked_bits`)
    let bits = binaries(enc, bits_for(masses.len()), "y")?;
    code_rows(enc, &masses, &bits)
}

/// `sum_{s: bit j of s is 1} masses_s = y_j` for every bit `j`.
fn code_rows(enc: &mut Encoder<'_>, masses: &[LinExpr], y: &[Var]) -> Result<(), ModelError> {
    for (j, &yj) in y.iter().enumerate() {
        let coded: LinExpr = masses
            .iter()
            .enumerate()
            .filter(|(s, _)| s >> j & 1 == 1)
            .map(|(_, m)| m.clone())
            .sum();
        enc.push(coded.equals(yj))?;
    }
    Ok(())
}
