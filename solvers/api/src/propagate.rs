//! Bound propagation over the linear rows at a node, before its relaxation.
//!
//! Feasibility-based bound tightening (the activity arguments of Savelsbergh,
//! *Preprocessing and probing techniques for mixed integer programming
//! problems*, ORSA J. Computing 6 (1994)): a row `L <= a'x <= U` whose least
//! activity over the node's box exceeds `U` (or whose greatest falls short of
//! `L`) proves the node infeasible without a solve; otherwise each entry
//! bounds its column by what the rest of the row leaves. A few passes carry
//! the consequences along chains of rows: fixing a Gray-code binary empties
//! the weights it excludes, which moves the marginals they feed.
//!
//! Integer columns leave with their implied bounds rounded inwards (exact
//! for integers). A continuous column leaves with new bounds only when its
//! implied interval lies within `1e-7 (1 + |l|)` of one of its own bounds
//! `l`: it is then fixed there, which an interior-point relaxation needs,
//! since rows that force `x_j = 0` over `x_j >= 0` leave it no interior (the
//! weights a fixed Gray-code binary excludes). A column pinned elsewhere is
//! left alone: fixing it at a rounded value could leave the rest of the
//! problem a hair infeasible. Other tightened continuous bounds are used only inside
//! the passes, so a relaxation never meets a sliver of a box. A margin
//! proportional to the magnitudes in each row keeps rounding in the sums
//! from turning a near miss into a claim.

use crate::StandardForm;

/// Relative margin on every activity comparison.
const MARGIN: f64 = 1e-9;
/// Passes over the rows at most.
const PASSES: usize = 4;
/// A continuous column whose implied interval lies this close to one of its
/// own bounds, relative to `1 + |bound|`, is fixed at that bound.
const COLLAPSED: f64 = 1e-7;

/// The linear rows of a form kept row-wise for bound propagation.
///
/// ```
/// use mixcone_api::{BoundPropagator, CscMatrix, StandardForm};
///
/// // w0 + w1 <= z, w >= 0, z binary: z = 0 forces both weights to 0
/// let form = StandardForm {
///     objective: vec![0.0; 3],
///     col_lower: vec![0.0; 3],
///     col_upper: vec![1.0; 3],
///     integer: vec![false, false, true],
///     rows: CscMatrix::from_triplets(1, 3, &[(0, 0, 1.0), (0, 1, 1.0), (0, 2, -1.0)]).unwrap(),
///     row_lower: vec![f64::NEG_INFINITY],
///     row_upper: vec![0.0],
///     ..Default::default()
/// };
/// let p = BoundPropagator::new(&form, 1e-6);
/// let (mut lower, mut upper) = (vec![0.0; 3], vec![1.0, 1.0, 0.0]);
/// assert!(p.tighten(&mut lower, &mut upper));
/// assert_eq!(upper, vec![0.0, 0.0, 0.0]);
/// ```
pub struct BoundPropagator {
    rows: Vec<Vec<(usize, f64)>>,
    /// The rows each column appears in.
    rows_of: Vec<Vec<usize>>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    integer: Vec<bool>,
    integrality_tolerance: f64,
}

/// The least (or greatest) activity of a row over a box: the finite part,
/// the number of infinite terms, and the sum of the finite terms' magnitudes.
struct Activity {
    finite: f64,
    infinite: usize,
    magnitude: f64,
}

impl Activity {
    fn of(row: &[(usize, f64)], ends: impl Fn(usize, f64) -> f64) -> Activity {
        let mut a = Activity {
            finite: 0.0,
            infinite: 0,
            magnitude: 0.0,
        };
        for &(j, c) in row {
            let t = c * ends(j, c);
            if t.is_finite() {
                a.finite += t;
                a.magnitude += t.abs();
            } else {
                a.infinite += 1;
            }
        }
        a
    }

    /// The activity without the term `t` of one column, if finite.
    fn without(&self, t: f64) -> Option<f64> {
        match (self.infinite, t.is_finite()) {
            (0, _) => Some(self.finite - t),
            (1, false) => Some(self.finite),
            _ => None,
        }
    }
}

impl BoundPropagator {
    /// A propagator over the linear rows of `form`; its integer columns'
    /// bounds are rounded to integers within `integrality_tolerance`.
    pub fn new(form: &StandardForm, integrality_tolerance: f64) -> Self {
        let mut rows = vec![Vec::new(); form.num_rows()];
        let mut rows_of = vec![Vec::new(); form.num_cols()];
        for (r, c, v) in form.rows.triplets() {
            if v != 0.0 {
                rows[r].push((c, v));
                rows_of[c].push(r);
            }
        }
        BoundPropagator {
            rows,
            rows_of,
            lower: form.row_lower.clone(),
            upper: form.row_upper.clone(),
            integer: form.integer.clone(),
            integrality_tolerance,
        }
    }

    /// Tightens the box `[lower, upper]` in place: integer columns to their
    /// implied bounds, continuous columns only when their implied interval
    /// collapses onto one of their own bounds (then fixed there). Returns `false` when the rows prove that the
    /// box holds no point.
    pub fn tighten(&self, lower: &mut [f64], upper: &mut [f64]) -> bool {
        let every_row = (0..self.rows.len()).collect();
        self.tighten_from(lower, upper, every_row).is_some()
    }

    /// [`Self::tighten`] after the bounds of `columns` alone changed in a
    /// box the rows had already tightened: the first pass visits only the
    /// rows those columns are in, so the work follows the consequences (the
    /// probing of a binary, fixed one way and then the other). `None` when
    /// the rows prove the box empty, else the number of row entries read.
    ///
    /// ```
    /// use mixcone_api::{BoundPropagator, CscMatrix, StandardForm};
    ///
    /// // w <= z, z binary: fixing z to 0 fixes w to 0
    /// let form = StandardForm {
    ///     objective: vec![0.0; 2],
    ///     col_lower: vec![0.0; 2],
    ///     col_upper: vec![1.0; 2],
    ///     integer: vec![false, true],
    ///     rows: CscMatrix::from_triplets(1, 2, &[(0, 0, 1.0), (0, 1, -1.0)]).unwrap(),
    ///     row_lower: vec![f64::NEG_INFINITY],
    ///     row_upper: vec![0.0],
    ///     ..Default::default()
    /// };
    /// let p = BoundPropagator::new(&form, 1e-6);
    /// let (mut lower, mut upper) = (vec![0.0; 2], vec![1.0, 0.0]);
    /// assert!(p.tighten_after(&mut lower, &mut upper, &[1]).is_some());
    /// assert_eq!(upper, vec![0.0, 0.0]);
    /// ```
    pub fn tighten_after(
        &self,
        lower: &mut [f64],
        upper: &mut [f64],
        columns: &[usize],
    ) -> Option<usize> {
        let mut visit: Vec<usize> = columns
            .iter()
            .filter_map(|&j| self.rows_of.get(j))
            .flatten()
            .copied()
            .collect();
        visit.sort_unstable();
        visit.dedup();
        self.tighten_from(lower, upper, visit)
    }

    /// The passes of [`Self::tighten`], the first over the rows `visit`, a
    /// later one over the rows of the columns the pass before moved: `None`
    /// when a row cannot be met, else the number of row entries read.
    fn tighten_from(
        &self,
        lower: &mut [f64],
        upper: &mut [f64],
        mut visit: Vec<usize>,
    ) -> Option<usize> {
        let (mut lo, mut up) = (lower.to_vec(), upper.to_vec());
        let mut queued = vec![false; self.rows.len()];
        let mut moved = Vec::new();
        let mut read = 0;
        for _ in 0..PASSES {
            for &i in &visit {
                let row = &self.rows[i];
                read += row.len();
                self.row_pass(
                    row,
                    self.lower[i],
                    self.upper[i],
                    &mut lo,
                    &mut up,
                    &mut moved,
                )?;
            }
            visit.clear();
            for j in moved.drain(..) {
                for &i in &self.rows_of[j] {
                    if !queued[i] {
                        queued[i] = true;
                        visit.push(i);
                    }
                }
            }
            if visit.is_empty() {
                break;
            }
            visit.iter().for_each(|&i| queued[i] = false);
        }
        for j in 0..lower.len() {
            if self.integer[j] {
                lower[j] = lower[j].max(lo[j]);
                upper[j] = upper[j].min(up[j]);
            } else if lower[j] < upper[j] {
                // the implied interval lies within a hair of one of the
                // column's own bounds: the column sits on that bound
                let near = |bound: f64, end: f64| {
                    bound.is_finite() && (end - bound).abs() <= COLLAPSED * (1.0 + bound.abs())
                };
                if near(lower[j], up[j]) {
                    upper[j] = lower[j];
                } else if near(upper[j], lo[j]) {
                    lower[j] = upper[j];
                }
            }
        }
        Some(read)
    }

    /// One row: `None` if it cannot be met over the box, else the columns
    /// whose bounds moved are pushed onto `moved`.
    fn row_pass(
        &self,
        row: &[(usize, f64)],
        row_lower: f64,
        row_upper: f64,
        lo: &mut [f64],
        up: &mut [f64],
        moved: &mut Vec<usize>,
    ) -> Option<()> {
        let least = Activity::of(row, |j, c| if c > 0.0 { lo[j] } else { up[j] });
        let most = Activity::of(row, |j, c| if c > 0.0 { up[j] } else { lo[j] });
        let margin = |a: &Activity, bound: f64| MARGIN * (1.0 + bound.abs() + a.magnitude);
        if row_upper.is_finite()
            && least.infinite == 0
            && least.finite > row_upper + margin(&least, row_upper)
        {
            return None;
        }
        if row_lower.is_finite()
            && most.infinite == 0
            && most.finite < row_lower - margin(&most, row_lower)
        {
            return None;
        }
        for &(j, c) in row {
            let (l, u) = (lo[j], up[j]);
            // from a'x <= U: c x_j <= U - (least activity of the rest)
            if row_upper.is_finite() {
                let own = c * if c > 0.0 { l } else { u };
                if let Some(rest) = least.without(own) {
                    let limit = (row_upper - rest) / c;
                    let slack = margin(&least, row_upper) / c.abs();
                    if self.apply(j, c > 0.0, limit, slack, lo, up)? {
                        moved.push(j);
                    }
                }
            }
            // from a'x >= L: c x_j >= L - (greatest activity of the rest)
            if row_lower.is_finite() {
                let own = c * if c > 0.0 { u } else { l };
                if let Some(rest) = most.without(own) {
                    let limit = (row_lower - rest) / c;
                    let slack = margin(&most, row_lower) / c.abs();
                    if self.apply(j, c < 0.0, limit, slack, lo, up)? {
                        moved.push(j);
                    }
                }
            }
        }
        Some(())
    }

    /// Applies `x_j <= limit + slack` (`is_upper`) or `x_j >= limit - slack`.
    /// `None` if the column's interval becomes empty, else whether it moved.
    fn apply(
        &self,
        j: usize,
        is_upper: bool,
        limit: f64,
        slack: f64,
        lo: &mut [f64],
        up: &mut [f64],
    ) -> Option<bool> {
        if !limit.is_finite() {
            return Some(false);
        }
        let tol = self.integrality_tolerance;
        let moved = if is_upper {
            let mut bound = limit + slack + MARGIN * (1.0 + limit.abs());
            if self.integer[j] {
                bound = (bound + tol).floor();
            }
            let significant = bound < up[j] - 1e-6 * (1.0 + up[j].abs().min(1e12));
            if significant || (self.integer[j] && bound < up[j]) {
                up[j] = bound;
                true
            } else {
                false
            }
        } else {
            let mut bound = limit - slack - MARGIN * (1.0 + limit.abs());
            if self.integer[j] {
                bound = (bound - tol).ceil();
            }
            let significant = bound > lo[j] + 1e-6 * (1.0 + lo[j].abs().min(1e12));
            if significant || (self.integer[j] && bound > lo[j]) {
                lo[j] = bound;
                true
            } else {
                false
            }
        };
        if lo[j] > up[j] + MARGIN * (1.0 + lo[j].abs().max(up[j].abs())) {
            return None;
        }
        Some(moved)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CscMatrix;

    /// x0 + x1 + x2 = 1 over binaries, with x0 + x1 <= 0.5 (so x2 = 1).
    fn form() -> StandardForm {
        StandardForm {
            objective: vec![0.0; 3],
            col_lower: vec![0.0; 3],
            col_upper: vec![1.0; 3],
            integer: vec![true; 3],
            rows: CscMatrix::from_triplets(
                2,
                3,
                &[
                    (0, 0, 1.0),
                    (0, 1, 1.0),
                    (0, 2, 1.0),
                    (1, 0, 1.0),
                    (1, 1, 1.0),
                ],
            )
            .unwrap(),
            row_lower: vec![1.0, f64::NEG_INFINITY],
            row_upper: vec![1.0, 0.5],
            ..Default::default()
        }
    }

    #[test]
    fn rows_fix_what_they_force_and_refuse_what_they_exclude() {
        let f = form();
        let p = BoundPropagator::new(&f, 1e-6);
        let (mut lo, mut up) = (f.col_lower.clone(), f.col_upper.clone());
        assert!(p.tighten(&mut lo, &mut up));
        assert_eq!(
            (lo.clone(), up.clone()),
            (vec![0.0, 0.0, 1.0], vec![0.0, 0.0, 1.0])
        );
        // x2 = 0 leaves x0 + x1 = 1 against x0 + x1 <= 0.5
        let (mut lo, mut up) = (f.col_lower.clone(), f.col_upper.clone());
        up[2] = 0.0;
        assert!(!p.tighten(&mut lo, &mut up));
    }

    /// Every integer point of a small box, in order.
    fn points(lo: &[f64], up: &[f64]) -> Vec<Vec<f64>> {
        let mut all = vec![vec![]];
        for (l, u) in lo.iter().zip(up) {
            let values: Vec<f64> = (l.ceil() as i64..=u.floor() as i64)
                .map(|v| v as f64)
                .collect();
            all = all
                .into_iter()
                .flat_map(|p| {
                    values.iter().map(move |&v| {
                        let mut q = p.clone();
                        q.push(v);
                        q
                    })
                })
                .collect();
        }
        all
    }

    proptest::proptest! {
        /// Over random pure-integer rows: a refusal means no integer point of
        /// the box meets the rows, and tightening keeps every one that does.
        #[test]
        fn propagation_never_loses_a_feasible_integer_point(
            n in 2usize..4,
            rows in proptest::collection::vec(
                (proptest::collection::vec(-3i32..4, 3), -4i32..3, 0i32..5), 1..4),
            bounds in proptest::collection::vec((-2i32..1, 0i32..3), 3),
        ) {
            let triplets: Vec<(usize, usize, f64)> = rows
                .iter()
                .enumerate()
                .flat_map(|(r, (a, _, _))| a.iter().take(n).enumerate().map(move |(c, &v)| (r, c, f64::from(v))))
                .collect();
            let f = StandardForm {
                objective: vec![0.0; n],
                col_lower: bounds.iter().take(n).map(|b| f64::from(b.0)).collect(),
                col_upper: bounds.iter().take(n).map(|b| f64::from(b.1)).collect(),
                integer: vec![true; n],
                rows: CscMatrix::from_triplets(rows.len(), n, &triplets).unwrap(),
                row_lower: rows.iter().map(|r| f64::from(r.1)).collect(),
                row_upper: rows.iter().map(|r| f64::from(r.1 + r.2)).collect(),
                ..Default::default()
            };
            let feasible: Vec<Vec<f64>> = points(&f.col_lower, &f.col_upper)
                .into_iter()
                .filter(|x| f.max_violation(x) == 0.0)
                .collect();
            let p = BoundPropagator::new(&f, 1e-6);
            let (mut lo, mut up) = (f.col_lower.clone(), f.col_upper.clone());
            let kept = p.tighten(&mut lo, &mut up);
            if !kept {
                proptest::prop_assert!(feasible.is_empty(), "refused a box holding {:?}", feasible);
            }
            for x in &feasible {
                for j in 0..n {
                    proptest::prop_assert!(lo[j] <= x[j] && x[j] <= up[j], "{:?} lost by [{:?}, {:?}]", x, lo, up);
                }
            }
        }
    }

    #[test]
    fn continuous_columns_keep_their_bounds_unless_they_collapse() {
        let mut f = form();
        f.integer = vec![false; 3];
        let p = BoundPropagator::new(&f, 1e-6);
        let (mut lo, mut up) = (f.col_lower.clone(), f.col_upper.clone());
        assert!(p.tighten(&mut lo, &mut up));
        assert_eq!((lo, up), (f.col_lower.clone(), f.col_upper.clone()));
        // no bound at all, or only one, is never a point
        let (mut lo, mut up) = (vec![f64::NEG_INFINITY, 0.0, 0.0], vec![f64::INFINITY; 3]);
        assert!(p.tighten(&mut lo, &mut up));
        assert_eq!(up[1], f64::INFINITY);
        assert!(lo[0] < up[0] && lo[1] < up[1] && lo[2] < up[2]);
        // with x2 = 1, x0 + x1 = 0 over x >= 0 collapses both to 0
        let (mut lo, mut up) = (f.col_lower.clone(), f.col_upper.clone());
        lo[2] = 1.0;
        assert!(p.tighten(&mut lo, &mut up));
        assert_eq!((lo, up), (vec![0.0, 0.0, 1.0], vec![0.0, 0.0, 1.0]));
    }
}
