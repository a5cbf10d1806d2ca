//! Conic-certificate cuts (Coey, Lubin and Vielma 2020): the dual point of
//! a Clarabel run, split by second-order cone, as linear rows that every
//! point of the form's cones satisfies.
//!
//! A cone block reads `s_K = b_K - A_K x` in `K`. For any `z_K` in the dual
//! cone `K*` (the second-order cone is self-dual), `z_K's_K >= 0`, so every
//! point of the block satisfies `(A_K'z_K)'x <= b_K'z_K`. The run's dual is
//! projected onto `K*` first, so a row holds whatever the run's accuracy,
//! and the form's own coefficients are used (never a node's substitution).
//! A dual optimum makes the rows, with the form's linear rows, bound the
//! outer approximation by the subproblem's value under the same fixings; an
//! infeasibility certificate makes them refute those fixings outright. A
//! kept certificate ([`crate::certificates`]) is one aggregated row of the
//! same kind.

use clarabel::solver::SupportedConeT;
use mixcone_api::LinearRow;

use crate::conic_data::ConicData;
use crate::safe_bound::{project_dual, MARGIN};

/// Entries below this share of a row's largest coefficient are dropped
/// (their largest effect over the column box moves into the right-hand
/// side), so that the linear program sees no coefficient of pure rounding.
const DROP: f64 = 1e-9;

/// One row per second-order cone block of `base` on which the dual point
/// `z` (one entry per row of `base`, from a run on any substitution of it)
/// is not zero, relaxed to stay valid under the column box
/// `[lower, upper]` of the form. Empty when `z` is not finite.
pub(crate) fn cone_cuts(
    base: &ConicData,
    z: &[f64],
    lower: &[f64],
    upper: &[f64],
) -> Vec<LinearRow> {
    if z.len() != base.b.len() || z.iter().any(|v| !v.is_finite()) {
        return Vec::new();
    }
    let Some(z) = project_dual(&base.cones, z) else {
        return Vec::new();
    };
    let blocks = soc_blocks(&base.cones);
    let mut block_of_row = vec![usize::MAX; base.b.len()];
    for (k, &(start, dim)) in blocks.iter().enumerate() {
        block_of_row[start..start + dim].fill(k);
    }
    let terms = per_block_products(base, &z, &block_of_row, blocks.len());
    blocks
        .iter()
        .zip(terms)
        .filter_map(|(&(start, dim), terms)| {
            let rows = start..start + dim;
            let bz: f64 = rows.clone().map(|r| base.b[r] * z[r]).sum();
            let magnitude: f64 = rows.map(|r| (base.b[r] * z[r]).abs()).sum();
            valid_row(terms, bz, magnitude, lower, upper)
        })
        .collect()
}

/// `(first row, dimension)` of every second-order cone of `cones`, whose
/// rows follow one another in order.
fn soc_blocks(cones: &[SupportedConeT<f64>]) -> Vec<(usize, usize)> {
    let mut start = 0;
    let mut blocks = Vec::new();
    for cone in cones {
        let dim = match cone {
            SupportedConeT::ZeroConeT(d) | SupportedConeT::NonnegativeConeT(d) => *d,
            SupportedConeT::SecondOrderConeT(d) => {
                blocks.push((start, *d));
                *d
            }
            // ConicData builds only the three kinds above
            _ => return Vec::new(),
        };
        start += dim;
    }
    blocks
}

/// `A_K'z_K` for every block `K` at once, sparse by column, in one pass
/// over the nonzeros of `A`.
fn per_block_products(
    base: &ConicData,
    z: &[f64],
    block_of_row: &[usize],
    blocks: usize,
) -> Vec<Vec<(usize, f64)>> {
    let a = &base.a;
    let mut terms: Vec<Vec<(usize, f64)>> = vec![Vec::new(); blocks];
    let mut sum = vec![0.0; blocks];
    let mut touched: Vec<usize> = Vec::new();
    for j in 0..base.n {
        for k in a.colptr[j]..a.colptr[j + 1] {
            let block = block_of_row[a.rowval[k]];
            if block == usize::MAX || a.nzval[k] == 0.0 {
                continue;
            }
            if sum[block] == 0.0 && !touched.contains(&block) {
                touched.push(block);
            }
            sum[block] += a.nzval[k] * z[a.rowval[k]];
        }
        for block in touched.drain(..) {
            if sum[block] != 0.0 {
                terms[block].push((j, sum[block]));
            }
            sum[block] = 0.0;
        }
    }
    terms
}

/// The row `terms . x <= bz`, scaled to a largest coefficient of 1, its
/// negligible entries moved into the right-hand side over the box and a
/// margin for rounding added; `None` when nothing is left or a dropped
/// entry meets an infinite bound.
fn valid_row(
    terms: Vec<(usize, f64)>,
    bz: f64,
    magnitude: f64,
    lower: &[f64],
    upper: &[f64],
) -> Option<LinearRow> {
    let largest = terms.iter().fold(0.0f64, |m, t| m.max(t.1.abs()));
    if largest == 0.0 {
        return None;
    }
    let mut rhs = (bz + MARGIN * (1.0 + magnitude)) / largest;
    let mut kept = Vec::with_capacity(terms.len());
    for (j, v) in terms {
        let v = v / largest;
        if v.abs() >= DROP {
            kept.push((j, v));
            continue;
        }
        // v x_j <= max over the box: the row without it stays valid
        let most = if v > 0.0 { upper[j] } else { lower[j] };
        if !most.is_finite() {
            kept.push((j, v));
            continue;
        }
        rhs -= v * most;
    }
    (!kept.is_empty() && rhs.is_finite()).then_some(LinearRow {
        terms: kept,
        lower: f64::NEG_INFINITY,
        upper: rhs,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::safe_bound::tests::ball_outside_box;

    /// Whether every row holds at `x` (to within 1e-12).
    fn holds(rows: &[LinearRow], x: &[f64]) -> bool {
        rows.iter().all(|r| {
            let v: f64 = r.terms.iter().map(|&(j, c)| c * x[j]).sum();
            v <= r.upper + 1e-12
        })
    }

    #[test]
    fn any_dual_point_gives_rows_that_every_point_of_the_cone_meets() {
        // rows: four column bounds, then the cone (1, x0 - 3, x1): ||(x0 - 3, x1)|| <= 1
        let form = ball_outside_box();
        let data = ConicData::from_form(&form);
        let (lower, upper) = (vec![-10.0; 2], vec![10.0; 2]);
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..200 {
            let z: Vec<f64> = (0..data.b.len()).map(|_| 3.0 * next()).collect();
            let rows = cone_cuts(&data, &z, &lower, &upper);
            assert!(rows.len() <= 1);
            for k in 0..64 {
                let angle = k as f64 * std::f64::consts::TAU / 64.0;
                let radius = (next() + 1.0) / 2.0;
                let x = [3.0 + radius * angle.cos(), radius * angle.sin()];
                assert!(holds(&rows, &x), "{rows:?} cuts off {x:?}");
            }
        }
    }

    #[test]
    fn the_tangent_dual_gives_the_tangent_row() {
        let data = ConicData::from_form(&ball_outside_box());
        // z on the cone (1, -1, 0): 1 - (x0 - 3) >= 0, i.e. x0 <= 4
        let mut z = vec![0.0; data.b.len()];
        let cone = data.b.len() - 3;
        z[cone] = 1.0;
        z[cone + 1] = -1.0;
        let rows = cone_cuts(&data, &z, &[-10.0; 2], &[10.0; 2]);
        assert_eq!(rows.len(), 1);
        assert_eq!(rows[0].terms, vec![(0, 1.0)]);
        assert!((rows[0].upper - 4.0).abs() < 1e-6);
        assert!(holds(&rows, &[4.0, 0.0]) && !holds(&rows, &[4.01, 0.0]));
    }

    #[test]
    fn a_zero_or_unfinished_dual_gives_no_row() {
        let data = ConicData::from_form(&ball_outside_box());
        let zero = vec![0.0; data.b.len()];
        assert!(cone_cuts(&data, &zero, &[-1.0; 2], &[1.0; 2]).is_empty());
        let mut nan = zero.clone();
        nan[0] = f64::NAN;
        assert!(cone_cuts(&data, &nan, &[-1.0; 2], &[1.0; 2]).is_empty());
        assert!(cone_cuts(&data, &zero[1..], &[-1.0; 2], &[1.0; 2]).is_empty());
    }
}
