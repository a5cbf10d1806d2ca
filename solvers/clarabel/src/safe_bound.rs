//! Proofs recovered from a dual point that Clarabel did not certify.
//!
//! An interior-point run that stops short of its tolerances (`AlmostSolved`,
//! `AlmostPrimalInfeasible`, `InsufficientProgress`, ...) still leaves a dual
//! point `z`. Projected onto the dual cone `K*`, any such `z` gives a bound
//! that holds for every feasible `x` in the column box `[l, u]`, by weak
//! duality: with `s = b - A x` in `K` and `z` in `K*`, `z's >= 0`, so
//!
//! - `q'x = (q + A'z)'x - z'A x >= min_box (q + A'z)'x - b'z` (a lower bound), and
//! - `b'z >= (A'z)'x >= min_box (A'z)'x`, so `b'z < min_box (A'z)'x` proves
//!   that no feasible `x` exists.
//!
//! This is the "safe bound" of Neumaier and Shcherbina, *Safe bounds in linear
//! and mixed-integer linear programming*, Math. Programming 99 (2004), here for
//! the zero, nonnegative and second-order cones. A margin proportional to the
//! magnitudes summed keeps rounding in the products from turning a near miss
//! into a claim.
//!
//! An infeasibility certificate from floating point leaves rounding noise in
//! `A'z` (about 1e-12 of `z`) on columns without bounds, where
//! `min_box (A'z)'x` is then minus infinity. Such a column counts as bounded
//! by [`FREE_COLUMN_RADIUS`] in magnitude: the certificate then proves that
//! no feasible `x` has every unbounded column within that radius (with noise
//! of 1e-12 against `b'z` of order 1, a feasible point would need entries
//! beyond 1e11). Every Clarabel `PrimalInfeasible` answer is checked this way
//! before it is reported.

use clarabel::solver::SupportedConeT;

use crate::conic_data::ConicData;

/// Relative margin applied to every recovered bound and certificate.
pub(crate) const MARGIN: f64 = 1e-9;

/// The magnitude an unbounded column counts as bounded by in an
/// infeasibility certificate (module doc).
pub(crate) const FREE_COLUMN_RADIUS: f64 = 1e8;

/// The projection of `z` onto the dual cone of `cones` (the cones are
/// self-dual except the zero cone, whose dual is free); `None` for a cone
/// kind it does not know, which then gives no bound and no proof.
pub(crate) fn project_dual(cones: &[SupportedConeT<f64>], z: &[f64]) -> Option<Vec<f64>> {
    let mut out = z.to_vec();
    let mut start = 0;
    for cone in cones {
        // from_form builds only these three kinds
        let dim = match cone {
            SupportedConeT::ZeroConeT(d) => *d,
            SupportedConeT::NonnegativeConeT(d) => {
                out[start..start + d]
                    .iter_mut()
                    .for_each(|v| *v = v.max(0.0));
                *d
            }
            SupportedConeT::SecondOrderConeT(d) => {
                project_soc(&mut out[start..start + d]);
                *d
            }
            // ConicData builds only the three kinds above
            _ => return None,
        };
        start += dim;
    }
    Some(out)
}

/// Projects `(t, w)` onto `{ ||w|| <= t }` in place.
fn project_soc(block: &mut [f64]) {
    let t = block[0];
    let norm = block[1..].iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm <= t {
        return;
    }
    if norm <= -t {
        block.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    let scale = (t + norm) / 2.0;
    block[0] = scale;
    for v in &mut block[1..] {
        *v *= scale / norm;
    }
}

/// `min over l <= x <= u of r'x` and the sum of the magnitudes involved, or
/// `None` when a nonzero `r_j` meets an infinite bound.
pub(crate) fn box_minimum(r: &[f64], lower: &[f64], upper: &[f64]) -> Option<(f64, f64)> {
    let mut value = 0.0;
    let mut magnitude = 0.0;
    for ((&rj, &l), &u) in r.iter().zip(lower).zip(upper) {
        if rj == 0.0 {
            continue;
        }
        let end = if rj > 0.0 { l } else { u };
        if !end.is_finite() {
            return None;
        }
        value += rj * end;
        magnitude += (rj * end).abs();
    }
    Some((value, magnitude))
}

/// `A'z` for Clarabel's column-compressed `A`.
pub(crate) fn transpose_times(data: &ConicData, z: &[f64]) -> Vec<f64> {
    let a = &data.a;
    (0..data.n)
        .map(|j| {
            (a.colptr[j]..a.colptr[j + 1])
                .map(|k| a.nzval[k] * z[a.rowval[k]])
                .sum()
        })
        .collect()
}

/// The dual point, projected and scaled to a largest entry of 1, with `b'z`
/// and `sum |b_i z_i|`; `None` when it is zero or not finite.
fn normalised_dual(data: &ConicData, z: &[f64]) -> Option<(Vec<f64>, f64, f64)> {
    if z.len() != data.b.len() || z.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut z = project_dual(&data.cones, z)?;
    let largest = z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if largest == 0.0 {
        return None;
    }
    z.iter_mut().for_each(|v| *v /= largest);
    let bz: f64 = data.b.iter().zip(&z).map(|(b, v)| b * v).sum();
    let magnitude: f64 = data.b.iter().zip(&z).map(|(b, v)| (b * v).abs()).sum();
    Some((z, bz, magnitude))
}

/// Whether `z` proves that `A x + s = b, s in K, l <= x <= u` has no
/// solution with its unbounded columns within [`FREE_COLUMN_RADIUS`].
pub(crate) fn proves_infeasible(data: &ConicData, z: &[f64], lower: &[f64], upper: &[f64]) -> bool {
    let Some((z, bz, b_magnitude)) = normalised_dual(data, z) else {
        return false;
    };
    let r = transpose_times(data, &z);
    let within = |bound: f64, radius: f64| if bound.is_finite() { bound } else { radius };
    let lower: Vec<f64> = lower
        .iter()
        .map(|&l| within(l, -FREE_COLUMN_RADIUS))
        .collect();
    let upper: Vec<f64> = upper
        .iter()
        .map(|&u| within(u, FREE_COLUMN_RADIUS))
        .collect();
    let Some((min_rx, r_magnitude)) = box_minimum(&r, &lower, &upper) else {
        return false;
    };
    bz - min_rx < -MARGIN * (1.0 + b_magnitude + r_magnitude)
}

/// A lower bound on `q'x` over every feasible `x` in the box, from the dual
/// point `z` (in Clarabel's minimisation sense); `None` when `z` gives none.
pub(crate) fn lower_bound(
    data: &ConicData,
    q: &[f64],
    z: &[f64],
    lower: &[f64],
    upper: &[f64],
) -> Option<f64> {
    if z.len() != data.b.len() || z.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let z = project_dual(&data.cones, z)?;
    let bz: f64 = data.b.iter().zip(&z).map(|(b, v)| b * v).sum();
    let b_magnitude: f64 = data.b.iter().zip(&z).map(|(b, v)| (b * v).abs()).sum();
    let r: Vec<f64> = transpose_times(data, &z)
        .iter()
        .zip(q)
        .map(|(a, c)| a + c)
        .collect();
    let (min_rx, r_magnitude) = box_minimum(&r, lower, upper)?;
    let bound = min_rx - bz;
    bound
        .is_finite()
        .then_some(bound - MARGIN * (1.0 + b_magnitude + r_magnitude))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use mixcone_api::{ConeBlock, ConeKind, ConeRows, CscMatrix, Sense, StandardForm};

    /// x in [-1, 1]^2 with ||x - (3, 0)|| <= 1: infeasible (the ball misses the box).
    pub(crate) fn ball_outside_box() -> StandardForm {
        StandardForm {
            sense: Sense::Minimize,
            objective: vec![1.0, 0.0],
            col_lower: vec![-1.0, -1.0],
            col_upper: vec![1.0, 1.0],
            integer: vec![false, false],
            cones: ConeRows {
                matrix: CscMatrix::from_triplets(3, 2, &[(1, 0, 1.0), (2, 1, 1.0)]).unwrap(),
                offset: vec![1.0, -3.0, 0.0],
                blocks: vec![ConeBlock {
                    kind: ConeKind::SecondOrder,
                    dim: 3,
                }],
            },
            ..Default::default()
        }
    }

    fn rows_of(data: &ConicData) -> usize {
        data.b.len()
    }

    #[test]
    fn a_separating_dual_proves_infeasibility_and_zero_does_not() {
        let form = ball_outside_box();
        let data = ConicData::from_form(&form);
        // rows: x0 <= 1, -x0 <= 1, x1 <= 1, -x1 <= 1, then the cone (1, x0 - 3, x1).
        // 1 on x0 <= 1 and (1, 1, 0) on the cone give z's = (1 - x0) + 1 + (x0 - 3) = -1.
        let mut z = vec![0.0; rows_of(&data)];
        z[0] = 1.0;
        z[4] = 1.0;
        z[5] = 1.0;
        assert!(proves_infeasible(
            &data,
            &z,
            &form.col_lower,
            &form.col_upper
        ));
        let zero = vec![0.0; rows_of(&data)];
        assert!(!proves_infeasible(
            &data,
            &zero,
            &form.col_lower,
            &form.col_upper
        ));
    }

    /// A certificate whose `A'z` has rounding noise on a column without
    /// bounds still proves infeasibility within the free-column radius; a
    /// column that really matters (noise far above rounding) voids it.
    #[test]
    fn rounding_noise_on_a_free_column_keeps_the_certificate_within_the_radius() {
        for (coefficient, proves) in [(1e-12, true), (1e-3, false)] {
            let mut form = ball_outside_box();
            form.col_lower[1] = f64::NEG_INFINITY;
            form.col_upper[1] = f64::INFINITY;
            // the cone's second entry x0 - 3 + c x1: only |x1| >= 1 / c reaches the box
            form.cones.matrix =
                CscMatrix::from_triplets(3, 2, &[(1, 0, 1.0), (1, 1, coefficient), (2, 1, 1.0)])
                    .unwrap();
            let data = ConicData::from_form(&form);
            let cone = rows_of(&data) - 3;
            let mut z = vec![0.0; rows_of(&data)];
            z[0] = 1.0; // x0 <= 1
            z[cone] = 1.0;
            z[cone + 1] = 1.0;
            assert_eq!(
                proves_infeasible(&data, &z, &form.col_lower, &form.col_upper),
                proves,
                "coefficient {coefficient}"
            );
        }
    }

    #[test]
    fn a_feasible_problem_is_never_proved_infeasible() {
        let mut form = ball_outside_box();
        form.cones.offset[1] = -1.5; // centre (1.5, 0): now x = (1, 0) is feasible
        let data = ConicData::from_form(&form);
        let mut seed = 7u64;
        for _ in 0..2000 {
            let z: Vec<f64> = (0..rows_of(&data))
                .map(|_| {
                    seed = seed
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    ((seed >> 11) as f64 / (1u64 << 53) as f64) * 4.0 - 2.0
                })
                .collect();
            assert!(!proves_infeasible(
                &data,
                &z,
                &form.col_lower,
                &form.col_upper
            ));
            let q = [1.0, 0.0];
            if let Some(b) = lower_bound(&data, &q, &z, &form.col_lower, &form.col_upper) {
                assert!(b <= 0.5 + 1e-12, "bound {b} above the optimum 0.5");
            }
        }
    }
}
