//! Probing at the root (Savelsbergh, *Preprocessing and probing techniques
//! for mixed integer programming problems*, ORSA J. Computing 6 (1994),
//! section 4): each binary is fixed to 0 and then to 1 in the root box and
//! the rows and SOS sets propagated.
//!
//! - A side the propagation proves empty fixes the binary to the other side
//!   for the whole tree (both sides empty: the problem is infeasible).
//! - A binary's *inference count* is how many other columns its two probes
//!   fix. In a feasibility problem whose form states no branching
//!   priorities, the counts become them: branching first on the binaries
//!   that decide the most. The
//!   logarithmic encodings of an SOS2 set show why: the top bit of a Gray
//!   code switches off all but one weight on its two sides, a lower bit
//!   fewer (8, 7 and 5 of the 9 weights of a grid of 8 segments), and
//!   branching top bit first is the bisection the encodings rank their bits
//!   for when they state priorities. A file format with no place for
//!   priorities (CBF, MPS) loses the ranking and probing finds it again;
//!   counts that are all equal state no order and are dropped.
//!
//! The probes read at most [`PROBE_WORK`] row entries in all, so that a
//! large form spends a bounded time here; binaries not reached keep
//! priority 0.

use super::Search;

/// Row entries the probes may read in all (a few tens of milliseconds).
pub(super) const PROBE_WORK: usize = 20_000_000;

/// What probing found at the root.
pub(super) struct Probing {
    /// Root bounds of the binaries a probe fixed: `(column, value)`.
    pub fixed: Vec<(usize, f64)>,
    /// Inference counts per column (0 for columns not probed), or empty
    /// when every probed binary counts the same.
    pub counts: Vec<i32>,
    /// Whether a binary's two sides were both proven empty.
    pub infeasible: bool,
}

impl Search<'_> {
    /// Probes every binary of the root box `[lower, upper]`, already
    /// propagated, within [`PROBE_WORK`].
    pub(super) fn probe_root(&self, lower: &[f64], upper: &[f64]) -> Probing {
        let mut probing = Probing {
            fixed: Vec::new(),
            counts: vec![0; lower.len()],
            infeasible: false,
        };
        let (mut lower, mut upper) = (lower.to_vec(), upper.to_vec());
        let mut work = 0;
        let mut probed = Vec::new();
        // the box's fixed columns; only a probe's own fixing adds to them
        let mut already = fixed_columns(&lower, &upper);
        for col in 0..lower.len() {
            if !self.form.integer[col] || lower[col] != 0.0 || upper[col] != 1.0 {
                continue;
            }
            if work > PROBE_WORK {
                break;
            }
            let mut fixes = 0;
            let mut open_sides = Vec::new();
            for value in [0.0, 1.0] {
                let (mut lo, mut up) = (lower.clone(), upper.clone());
                lo[col] = value;
                up[col] = value;
                if let Some(read) = self.propagate_after(&mut lo, &mut up, col) {
                    work += read;
                    fixes += fixed_columns(&lo, &up).saturating_sub(already + 1);
                    open_sides.push(value);
                } else {
                    work += 1;
                }
            }
            match open_sides.as_slice() {
                [] => {
                    probing.infeasible = true;
                    return probing;
                }
                &[value] => {
                    lower[col] = value;
                    upper[col] = value;
                    already += 1;
                    probing.fixed.push((col, value));
                }
                _ => {
                    probing.counts[col] = i32::try_from(fixes).unwrap_or(i32::MAX);
                    probed.push(probing.counts[col]);
                }
            }
        }
        if probed.windows(2).all(|w| w[0] == w[1]) {
            probing.counts.clear();
        }
        probing
    }

    /// The rows' consequences of fixing `col` (from its rows on), then one
    /// pass over the SOS sets: `None` when they prove the box empty, else
    /// the number of row entries read.
    fn propagate_after(&self, lower: &mut [f64], upper: &mut [f64], col: usize) -> Option<usize> {
        let read = match &self.propagator {
            Some(p) => p.tighten_after(lower, upper, &[col])?,
            None => 0,
        };
        for set in &self.form.sos {
            set.propagate(lower, upper)?;
        }
        Some(read + self.form.sos.len())
    }
}

/// How many columns the box fixes.
fn fixed_columns(lower: &[f64], upper: &[f64]) -> usize {
    lower.iter().zip(upper).filter(|(l, u)| l == u).count()
}

#[cfg(test)]
mod tests {
    use mixcone_api::{CscMatrix, SolveOptions, StandardForm};
    use mixcone_clarabel::ClarabelBackend;

    use super::Search;
    use crate::BranchAndBound;

    /// Weights `l0..l4` of an SOS2 set over four segments, `sum l = 1`, in
    /// the logarithmic encoding with the Gray code 00, 01, 11, 10 (Vielma
    /// and Nemhauser 2011): bit `b` (columns 5 and 6, the top bit first)
    /// bounds the weights whose segments all have the bit set by `b` and
    /// those whose segments all have it clear by `1 - b`.
    fn gray_coded_sos2(priority: Vec<i32>) -> StandardForm {
        let (top, low) = (5, 6);
        // rows: sum l = 1; l3 + l4 <= top; l0 + l1 <= 1 - top; l2 <= low; l0 + l4 <= 1 - low
        let mut triplets = (0..5).map(|j| (0, j, 1.0)).collect::<Vec<_>>();
        triplets.extend([(1, 3, 1.0), (1, 4, 1.0), (1, top, -1.0)]);
        triplets.extend([(2, 0, 1.0), (2, 1, 1.0), (2, top, 1.0)]);
        triplets.extend([(3, 2, 1.0), (3, low, -1.0)]);
        triplets.extend([(4, 0, 1.0), (4, 4, 1.0), (4, low, 1.0)]);
        StandardForm {
            objective: vec![0.0; 7],
            col_lower: vec![0.0; 7],
            col_upper: vec![1.0; 7],
            integer: (0..7).map(|j| j >= 5).collect(),
            rows: CscMatrix::from_triplets(5, 7, &triplets).unwrap(),
            row_lower: vec![
                1.0,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
            ],
            row_upper: vec![1.0, 0.0, 1.0, 0.0, 1.0],
            branch_priority: priority,
            ..Default::default()
        }
    }

    fn bnb() -> BranchAndBound {
        BranchAndBound::new(Box::new(ClarabelBackend::default()))
    }

    #[test]
    fn the_top_bit_of_a_gray_code_fixes_the_most_weights_and_ranks_first() {
        let (bnb, form, options) = (bnb(), gray_coded_sos2(Vec::new()), SolveOptions::default());
        let search = Search::new(&bnb, &form, &options).unwrap();
        // the top bit fixes l3, l4 (down) and l0, l1 (up); the low bit l2 and l0, l4
        assert_eq!(search.priority(5), 4);
        assert_eq!(search.priority(6), 3);
        assert_eq!(search.priority(0), 0);
    }

    #[test]
    fn stated_priorities_win_over_probing() {
        let (bnb, options) = (bnb(), SolveOptions::default());
        let form = gray_coded_sos2(vec![0, 0, 0, 0, 0, -1, 0]);
        let search = Search::new(&bnb, &form, &options).unwrap();
        assert_eq!(search.priority(5), -1);
        assert_eq!(search.priority(6), 0);
    }

    #[test]
    fn with_an_objective_the_pseudo_costs_choose_alone() {
        let (bnb, options) = (bnb(), SolveOptions::default());
        let mut form = gray_coded_sos2(Vec::new());
        form.objective[2] = 1.0;
        let search = Search::new(&bnb, &form, &options).unwrap();
        assert_eq!(search.priority(5), 0);
        assert_eq!(search.priority(6), 0);
    }

    #[test]
    fn without_probing_nothing_is_inferred() {
        let (mut bnb, form, options) =
            (bnb(), gray_coded_sos2(Vec::new()), SolveOptions::default());
        bnb.probing = false;
        let search = Search::new(&bnb, &form, &options).unwrap();
        assert_eq!(search.priority(5), 0);
        assert_eq!(search.priority(6), 0);
    }

    #[test]
    fn a_side_proven_empty_fixes_the_binary_the_other_way() {
        // y + z >= 1 and y <= z over binaries: the rows alone fix nothing,
        // but z = 0 forces y to 1 and to 0, so z = 1 at the root
        let form = StandardForm {
            objective: vec![1.0, 1.0],
            col_lower: vec![0.0, 0.0],
            col_upper: vec![1.0, 1.0],
            integer: vec![true, true],
            rows: CscMatrix::from_triplets(
                2,
                2,
                &[(0, 0, 1.0), (0, 1, 1.0), (1, 0, 1.0), (1, 1, -1.0)],
            )
            .unwrap(),
            row_lower: vec![1.0, f64::NEG_INFINITY],
            row_upper: vec![f64::INFINITY, 0.0],
            ..Default::default()
        };
        let (bnb, options) = (bnb(), SolveOptions::default());
        let search = Search::new(&bnb, &form, &options).unwrap();
        assert_eq!(
            (search.relaxed.col_lower[1], search.relaxed.col_upper[1]),
            (1.0, 1.0)
        );
        assert_eq!(
            (search.relaxed.col_lower[0], search.relaxed.col_upper[0]),
            (0.0, 1.0)
        );
        assert!(!search.root_proven_empty);
    }
}
