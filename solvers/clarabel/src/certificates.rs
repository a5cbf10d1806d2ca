//! Infeasibility certificates kept across the solves of a session.
//!
//! A node of a branch-and-bound tree that Clarabel proves infeasible leaves
//! a dual point `z` on the rows and cones. Its part on the form's own rows
//! (the column-bound rows dropped) is a statement about the form alone:
//! with `r = A'z` and `s = b - A x` in `K`, `z's >= 0` gives `r'x <= b'z`
//! for every `x` that meets the rows and cones. Any later box on which
//! `min_box r'x > b'z` is then infeasible too, which costs one pass over the
//! columns instead of an interior-point run (the conflict a sibling subtree
//! shares with one already refuted). The test is the weak-duality check of
//! [`crate::safe_bound`], with its margin, so a refutation is a proof.

use mixcone_api::LinearRow;

use crate::conic_data::ConicData;
use crate::safe_bound::{box_minimum, project_dual, transpose_times, MARGIN};

/// Most certificates a session keeps (the most recently useful first).
const CAPACITY: usize = 32;

/// `r'x <= bz` for every `x` meeting the form's rows and cones.
#[derive(Clone, Debug)]
struct Certificate {
    r: Vec<f64>,
    bz: f64,
    /// `sum |b_i z_i|`, for the margin.
    b_magnitude: f64,
}

impl Certificate {
    /// The certificate of the dual point `z` of a run on `data` (any
    /// layout, any substitution: only the form's own rows are used, with
    /// the form's unsubstituted coefficients from `base`); `None` when `z`
    /// has no usable part there.
    fn from_dual(base: &ConicData, z: &[f64]) -> Option<Certificate> {
        if z.len() != base.b.len() || z.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut z = z.to_vec();
        for r in base.upper_row.iter().chain(&base.lower_row).flatten() {
            z[*r] = 0.0;
        }
        let mut z = project_dual(&base.cones, &z)?;
        let largest = z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if largest == 0.0 {
            return None;
        }
        z.iter_mut().for_each(|v| *v /= largest);
        let bz = base.b.iter().zip(&z).map(|(b, v)| b * v).sum();
        let b_magnitude = base.b.iter().zip(&z).map(|(b, v)| (b * v).abs()).sum();
        Some(Certificate {
            r: transpose_times(base, &z),
            bz,
            b_magnitude,
        })
    }

    /// The certificate as the row `r'x <= b'z` (with its margin), which
    /// every point of the form's rows and cones meets.
    fn row(&self) -> LinearRow {
        LinearRow {
            terms: (self.r.iter().enumerate())
                .filter(|(_, v)| **v != 0.0)
                .map(|(j, v)| (j, *v))
                .collect(),
            lower: f64::NEG_INFINITY,
            upper: self.bz + MARGIN * (1.0 + self.b_magnitude),
        }
    }

    /// Whether no point of the box `[lower, upper]` meets the form.
    fn refutes(&self, lower: &[f64], upper: &[f64]) -> bool {
        match box_minimum(&self.r, lower, upper) {
            Some((min_rx, r_magnitude)) => {
                self.bz - min_rx < -MARGIN * (1.0 + self.b_magnitude + r_magnitude)
            }
            None => false,
        }
    }
}

/// The certificates of a session, most recently useful first.
#[derive(Clone, Debug, Default)]
pub(crate) struct CertificatePool {
    kept: Vec<Certificate>,
}

impl CertificatePool {
    /// Keeps the certificate of `z` (a dual point of a run on data of
    /// `base`'s rows) if it refutes the box it came from.
    pub(crate) fn keep(&mut self, base: &ConicData, z: &[f64], lower: &[f64], upper: &[f64]) {
        let Some(c) = Certificate::from_dual(base, z) else {
            return;
        };
        if !c.refutes(lower, upper) {
            return;
        }
        self.kept.truncate(CAPACITY - 1);
        self.kept.insert(0, c);
    }

    /// Whether a kept certificate refutes the box; the one that does moves
    /// to the front.
    pub(crate) fn refutes(&mut self, lower: &[f64], upper: &[f64]) -> bool {
        match self.kept.iter().position(|c| c.refutes(lower, upper)) {
            Some(i) => {
                self.kept[..=i].rotate_right(1);
                true
            }
            None => false,
        }
    }

    /// The row of the front certificate (the one that refuted the last box
    /// [`CertificatePool::refutes`] refuted, until the next `keep`).
    pub(crate) fn front_row(&self) -> Option<LinearRow> {
        self.kept.first().map(Certificate::row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::safe_bound::tests::ball_outside_box;
    use mixcone_api::StandardForm;

    /// x in [-1, 3] x [-1, 1] with ||x - (3, 0)|| <= 1.
    fn ball_and_box() -> StandardForm {
        let mut form = ball_outside_box();
        form.col_upper[0] = 3.0;
        form
    }

    #[test]
    fn a_kept_certificate_refutes_every_box_it_covers_and_no_other() {
        let data = ConicData::from_form(&ball_and_box());
        // rows: x0 <= 3, -x0 <= 1, x1 <= 3, -x1 <= 1, then the cone (1, x0 - 3, x1).
        // (1, 1, 0) on the cone: 1 + (x0 - 3) >= 0, i.e. x0 >= 2 on every point.
        let mut z = vec![0.0; data.b.len()];
        z[4] = 1.0;
        z[5] = 1.0;
        let mut pool = CertificatePool::default();
        // the bound-row part is dropped: x0 <= 1 is refuted by the cone row alone
        pool.keep(&data, &z, &[-1.0, -1.0], &[1.0, 1.0]);
        assert!(pool.refutes(&[-1.0, -1.0], &[1.0, 1.0]));
        // its row is x0 >= 2, as -x0 <= -2
        let row = pool.front_row().expect("a kept certificate");
        assert_eq!(row.terms, vec![(0, -1.0)]);
        assert!((row.upper + 2.0).abs() < 1e-6);
        assert!(pool.refutes(&[-5.0, 0.0], &[1.9, 0.0]));
        assert!(
            !pool.refutes(&[-1.0, -1.0], &[2.0, 1.0]),
            "x0 = 2 meets the cone"
        );
        assert!(!pool.refutes(&[-1.0, -1.0], &[f64::INFINITY, 1.0]));
        // a dual that refutes nothing for its own box is not kept
        let mut empty = CertificatePool::default();
        empty.keep(&data, &z, &[-1.0, -1.0], &[3.0, 1.0]);
        assert!(!empty.refutes(&[-1.0, -1.0], &[1.0, 1.0]));
        assert!(empty.front_row().is_none());
    }
}
