//! The zig-zag formulations of Huchette and Vielma ("Nonconvex piecewise
//! linear functions: advanced formulations and simple modeling tools",
//! Operations Research 2023, section 4), as embedding formulations
//! (Vielma 2018): segment `s` of an SOS2 gets a code `h_s` in `Z^k`, and
//! for every direction `b` of a set of hyperplanes the weights bound `b·y`:
//!
//! ```text
//! sum_v min_{s next to v} (b·h_s) lambda_v  <=  b·y  <=  sum_v max_{s next to v} (b·h_s) lambda_v
//! ```
//!
//! - Consumes: an SOS2 (or SOS1) set of convex weights.
//! - Produces, for `d` segments and `k = ceil(log2 d)`:
//!   - binary (`zigzag`): `k` binaries, the codes of `s` its binary digits,
//!     and the directions `e_i + sum_{j>i} 2^(j-i-1) e_j`, two rows each;
//!   - integer (`zigzag-integer`): `k` general integers, `y_i` in
//!     `[0, 2^(k-1-i)]`, the integer zig-zag codes (`C^1 = (0, 1)`,
//!     `C^(r+1)` = `C^r` with a 0 appended, above `C^r` plus the offsets
//!     `2^(r-1-i)` with a 1 appended), and the unit directions, two rows each.
//! - An SOS1 over `n` weights is the SOS2 over `2n - 1` members with a zero
//!   between each two: weight `i` sits between segments `2i - 1` and `2i`.

use crate::error::ModelError;
use crate::var::VarDef;
use crate::{LinExpr, Var};

use super::gray::bits_for;
use super::sos::binaries;
use super::Encoder;

/// Binary or integer zig-zag codes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Codes {
    /// `zigzag`.
    Binary,
    /// `zigzag-integer`.
    Integer,
}

/// The integer zig-zag codes of `2^k` segments, `k >= 1`.
pub(crate) fn integer_codes(k: usize) -> Vec<Vec<i64>> {
    let mut codes = vec![vec![0], vec![1]];
    for r in 1..k {
        let lower = codes.iter().map(|c| [c.as_slice(), &[0]].concat());
        let upper = codes.iter().map(|c| {
            let shifted: Vec<i64> = c
                .iter()
                .enumerate()
                .map(|(i, &v)| v + (1 << (r - 1 - i)))
                .collect();
            [shifted.as_slice(), &[1]].concat()
        });
        codes = lower.chain(upper).collect();
    }
    codes
}

/// The binary zig-zag code of segment `s`: its binary digits, least significant first.
fn binary_code(s: usize, k: usize) -> Vec<i64> {
    (0..k).map(|j| (s >> j & 1) as i64).collect()
}

/// The zig-zag hyperplane directions of `k` bits: `e_i + sum_{j>i} 2^(j-i-1) e_j`.
fn binary_directions(k: usize) -> Vec<Vec<i64>> {
    (0..k)
        .map(|i| {
            (0..k)
                .map(|j| match j.cmp(&i) {
                    std::cmp::Ordering::Less => 0,
                    std::cmp::Ordering::Equal => 1,
                    std::cmp::Ordering::Greater => 1 << (j - i - 1),
                })
                .collect()
        })
        .collect()
}

fn unit_directions(k: usize) -> Vec<Vec<i64>> {
    (0..k)
        .map(|i| (0..k).map(|j| i64::from(i == j)).collect())
        .collect()
}

fn dot(a: &[i64], b: &[i64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum::<i64>() as f64
}

/// SOS2 over `members` (convex weights, in weight order).
pub(crate) fn encode_sos2(
    enc: &mut Encoder<'_>,
    members: &[Var],
    codes: Codes,
) -> Result<(), ModelError> {
    let placed: Vec<(usize, Var)> = members.iter().copied().enumerate().collect();
    embed(enc, &placed, members.len(), codes)
}

/// SOS1 over `members` (convex weights, in weight order).
pub(crate) fn encode_sos1(
    enc: &mut Encoder<'_>,
    members: &[Var],
    codes: Codes,
) -> Result<(), ModelError> {
    let placed: Vec<(usize, Var)> = members
        .iter()
        .copied()
        .enumerate()
        .map(|(i, v)| (2 * i, v))
        .collect();
    embed(enc, &placed, 2 * members.len() - 1, codes)
}

/// The embedding rows of an SOS2 over `len` positions, of which `placed`
/// holds the weights (the others are zero).
fn embed(
    enc: &mut Encoder<'_>,
    placed: &[(usize, Var)],
    len: usize,
    codes: Codes,
) -> Result<(), ModelError> {
    let segments = len.saturating_sub(1);
    if segments <= 1 {
        return Ok(()); // at most two positions: every point is in the set
    }
    let k = bits_for(segments);
    let (code, directions, y): (Vec<Vec<i64>>, _, _) = match codes {
        Codes::Binary => (
            (0..segments).map(|s| binary_code(s, k)).collect(),
            binary_directions(k),
            binaries(enc, k, "y")?,
        ),
        Codes::Integer => {
            let mut code = integer_codes(k);
            code.truncate(segments);
            let y = (0..k)
                .map(|i| {
                    let top = code.iter().map(|c| c[i]).max().unwrap_or(0) as f64;
                    enc.aux(VarDef::integer().bounds(0.0, top), &format!("y{i}"))
                })
                .collect::<Result<Vec<_>, _>>()?;
            (code, unit_directions(k), y)
        }
    };
    for b in &directions {
        let by: LinExpr = y.iter().zip(b).map(|(&v, &c)| (v, c as f64)).collect();
        let (mut low, mut high) = (LinExpr::new(), LinExpr::new());
        for &(position, lambda) in placed {
            let next_to = [
                position.checked_sub(1),
                (position < segments).then_some(position),
            ];
            let values: Vec<f64> = next_to
                .into_iter()
                .flatten()
                .map(|s| dot(b, &code[s]))
                .collect();
            let (lo, hi) = values
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                    (l.min(v), h.max(v))
                });
            if lo != 0.0 {
                low.add_term(lambda, lo);
            }
            if hi != 0.0 {
                high.add_term(lambda, hi);
            }
        }
        enc.push(low.leq(by.clone()))?;
        enc.push(high.geq(by))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_codes_of_three_bits() {
        let c = integer_codes(3);
        assert_eq!(c.len(), 8);
        assert_eq!(c[0], vec![0, 0, 0]);
        assert_eq!(c[3], vec![2, 1, 0]);
        assert_eq!(c[4], vec![2, 1, 1]);
        assert_eq!(c[7], vec![4, 2, 1]);
    }

    #[test]
    fn binary_directions_turn_binary_codes_into_integer_codes() {
        // the zig-zag directions map each binary code to its integer code
        let k = 3;
        let dirs = binary_directions(k);
        for (s, integer) in integer_codes(k).iter().enumerate() {
            let mapped: Vec<i64> = dirs
                .iter()
                .map(|b| dot(b, &binary_code(s, k)) as i64)
                .collect();
            assert_eq!(&mapped, integer, "segment {s}");
        }
    }
}
