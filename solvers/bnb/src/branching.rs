//! Choice of the branching variable: pseudo-costs with the product rule once a
//! variable's both directions have been observed, most fractional before.
//!
//! Children that turn out infeasible (or are cut off by the incumbent) give
//! no objective gain to record, yet they are what a proof of infeasibility
//! is made of, and a feasibility problem (a constant objective, as the
//! gripper's IK) has no gains at all. So each variable also counts, per
//! direction, how often its children were cut off, and the score is the
//! pseudo-cost product times `1 + ` the sum of the two cut-off rates
//! (a cutoff score in the spirit of SCIP's hybrid branching: Achterberg,
//! *Constraint Integer Programming*, 2007, section 5.3). The sum, which
//! also rewards a variable whose children die on one side, took 10 % fewer
//! nodes than the product on 90 IK trials at N = 2 and 29 % fewer on 30 at
//! N = 4.

/// Average objective gain per unit of bound change, per variable and direction.
#[derive(Clone, Debug)]
pub(crate) struct PseudoCosts {
    sum: Vec<[f64; 2]>,
    count: Vec<[u32; 2]>,
    /// Children cut off (infeasible or pruned by the incumbent), per direction.
    cutoffs: Vec<[u32; 2]>,
}

/// Observations per direction after which a variable's pseudo-costs are
/// trusted and strong branching skips it.
const RELIABLE: u32 = 1;

/// Down (towards floor) or up (towards ceil).
pub(crate) const DOWN: usize = 0;
pub(crate) const UP: usize = 1;

impl PseudoCosts {
    pub(crate) fn new(n: usize) -> Self {
        PseudoCosts {
            sum: vec![[0.0; 2]; n],
            count: vec![[0; 2]; n],
            cutoffs: vec![[0; 2]; n],
        }
    }

    /// Records that branching `col` in `dir` gave a child that was cut off.
    pub(crate) fn record_cutoff(&mut self, col: usize, dir: usize) {
        self.cutoffs[col][dir] += 1;
    }

    /// The share of `col`'s children in `dir` that were cut off, with one
    /// imaginary child that was not (so unobserved variables score 0).
    fn cutoff_rate(&self, col: usize, dir: usize) -> f64 {
        let c = f64::from(self.cutoffs[col][dir]);
        c / (c + f64::from(self.count[col][dir]) + 1.0)
    }

    /// Records that moving `col` by `distance` in `dir` raised the bound by `gain`.
    pub(crate) fn record(&mut self, col: usize, dir: usize, distance: f64, gain: f64) {
        if distance > 1e-9 && gain.is_finite() {
            self.sum[col][dir] += gain.max(0.0) / distance;
            self.count[col][dir] += 1;
        }
    }

    /// Whether both directions of `col` have been observed
    /// [`RELIABLE`] times.
    pub(crate) fn reliable(&self, col: usize) -> bool {
        self.count[col].iter().all(|&c| c >= RELIABLE)
    }

    fn mean(&self, col: usize, dir: usize) -> Option<f64> {
        let c = self.count[col][dir];
        (c > 0).then(|| self.sum[col][dir] / f64::from(c))
    }

    /// The mean over all observed variables, used for variables not yet observed.
    fn global(&self, dir: usize) -> Option<f64> {
        let (s, c) = self
            .sum
            .iter()
            .zip(&self.count)
            .fold((0.0, 0u32), |(s, c), (a, b)| (s + a[dir], c + b[dir]));
        (c > 0).then(|| s / f64::from(c))
    }

    /// The best column to branch on among `(col, value)` fractional candidates.
    pub(crate) fn choose(&self, candidates: &[(usize, f64)]) -> usize {
        let (g_down, g_up) = (self.global(DOWN), self.global(UP));
        let score = |&(col, v): &(usize, f64)| -> f64 {
            let f = v - v.floor();
            let inference = 1.0 + self.cutoff_rate(col, DOWN) + self.cutoff_rate(col, UP);
            let gains = match (self.mean(col, DOWN).or(g_down), self.mean(col, UP).or(g_up)) {
                (Some(d), Some(u)) => (d * f).max(1e-6) * (u * (1.0 - f)).max(1e-6),
                _ => f.min(1.0 - f),
            };
            gains * inference
        };
        candidates
            .iter()
            .max_by(|a, b| score(a).total_cmp(&score(b)))
            .map(|c| c.0)
            .expect("choose is called with at least one candidate")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn most_fractional_without_history_then_pseudo_costs() {
        let mut pc = PseudoCosts::new(3);
        assert_eq!(pc.choose(&[(0, 0.1), (1, 0.45), (2, 0.8)]), 1);
        // variable 2 moves the bound a lot in both directions
        pc.record(2, DOWN, 0.5, 10.0);
        pc.record(2, UP, 0.5, 10.0);
        pc.record(1, DOWN, 0.5, 0.01);
        pc.record(1, UP, 0.5, 0.01);
        assert_eq!(pc.choose(&[(1, 0.45), (2, 0.8)]), 2);
    }

    #[test]
    fn without_gains_the_variable_whose_children_die_is_chosen() {
        let mut pc = PseudoCosts::new(3);
        for col in 0..3 {
            for dir in [DOWN, UP] {
                pc.record(col, dir, 0.5, 0.0); // a feasibility problem: no gains
            }
        }
        for dir in [DOWN, UP] {
            pc.record_cutoff(0, dir);
            pc.record_cutoff(0, dir);
        }
        pc.record_cutoff(2, UP); // one side only
        assert_eq!(pc.choose(&[(0, 0.5), (1, 0.5), (2, 0.5)]), 0);
    }
}
