//! The linear outer approximation of a form's cones for LP-based
//! branch-and-bound (single-tree outer approximation): one warm linear
//! program over the form's rows and the tangent cuts of its cones, the
//! cones disaggregated as in the masters of [`crate::OuterApproximation`].
//! Each solve separates the cones its point violates and solves again, a
//! few rounds; the cuts are global and stay for every later node.

use mixcone_api::{
    Backend, BackendError, LinearRow, OuterRelaxation, OuterSession, OuterSolution, RowSession,
    SolveOptions, StandardForm, Status,
};

use crate::cones::{linear_part, Cut, Soc};

/// Tangent cuts of the cones over an LP backend's [`RowSession`] (HiGHS).
///
/// The defaults were chosen on the CBLIB set in `docs/results/cblib.md`:
/// separating at every node (one extra LP solve each) made the search two
/// to three times slower there than cutting only at the root and at the
/// conic subproblems' optima, for the same number of nodes or fewer.
///
/// ```
/// use mixcone_api::{ConeBlock, ConeKind, ConeRows, CscMatrix, OuterRelaxation, Sense,
///     SolveOptions, StandardForm};
/// use mixcone_highs::HighsBackend;
/// use mixcone_oa::TangentCuts;
///
/// // minimise t subject to t >= ||(x - 1, x + 1)||: the optimum is sqrt(2) at x = 0
/// let form = StandardForm {
///     sense: Sense::Minimize,
///     objective: vec![1.0, 0.0],
///     col_lower: vec![0.0, -5.0],
///     col_upper: vec![10.0, 5.0],
///     integer: vec![false, false],
///     cones: ConeRows {
///         matrix: CscMatrix::from_triplets(3, 2, &[(0, 0, 1.0), (1, 1, 1.0), (2, 1, 1.0)])
///             .unwrap(),
///         offset: vec![0.0, -1.0, 1.0],
///         blocks: vec![ConeBlock { kind: ConeKind::SecondOrder, dim: 3 }],
///     },
///     ..Default::default()
/// };
/// let cuts = TangentCuts::new(Box::new(HighsBackend::default()));
/// let mut session = cuts.outer_session(&form).unwrap();
/// let s = session
///     .solve_within(&form.col_lower, &form.col_upper, true, &SolveOptions::default())
///     .unwrap();
/// let value = s.solution.objective.unwrap();
/// // a relaxation: never above the optimum, and close to it after the root's rounds
/// assert!(value <= 2f64.sqrt() + 1e-9 && value > 2f64.sqrt() - 1e-3);
/// ```
pub struct TangentCuts {
    lp: Box<dyn Backend>,
    /// Separation rounds at the root (default 20).
    pub root_rounds: usize,
    /// Separation rounds at any other node (default 0: a node's cuts come
    /// from the conic subproblems at integral points).
    pub node_rounds: usize,
    /// Cone violation, relative to the size of the point, below which a
    /// point counts as lying in the cones (default 1e-6).
    pub tolerance: f64,
    /// Cone violation, relative to the size of the point, above which a
    /// round separates a cone (default 1e-4); smaller violations are left
    /// to the conic subproblems.
    pub separation_tolerance: f64,
    /// A round that raises the bound by less than this, relative to its
    /// size, ends the separation (default 1e-4).
    pub stall: f64,
}

impl TangentCuts {
    /// Tangent cuts over the row sessions of `lp`.
    pub fn new(lp: Box<dyn Backend>) -> Self {
        TangentCuts {
            lp,
            root_rounds: 20,
            node_rounds: 0,
            tolerance: 1e-6,
            separation_tolerance: 1e-4,
            stall: 1e-4,
        }
    }
}

impl OuterRelaxation for TangentCuts {
    fn name(&self) -> &str {
        "tangent-cuts"
    }

    fn outer_session<'a>(
        &'a self,
        form: &StandardForm,
    ) -> Result<Box<dyn OuterSession + 'a>, BackendError> {
        form.validate()?;
        let (cones, mut cuts) = Soc::all(form);
        for c in &cones {
            cuts.extend(c.initial());
        }
        let mut lp_form = linear_part(form, &cones, &cuts);
        lp_form.integer.iter_mut().for_each(|b| *b = false);
        lp_form.sos.clear();
        let lifted = lp_form.num_cols() - form.num_cols();
        let lp = self
            .lp
            .row_session(&lp_form)?
            .ok_or_else(|| BackendError::Unsupported {
                backend: self.lp.name().to_string(),
                capability: "row sessions",
            })?;
        Ok(Box::new(CutSession {
            cuts: self,
            columns: form.num_cols(),
            lifted,
            cones,
            lp,
            learnt: 0,
        }))
    }
}

struct CutSession<'a> {
    cuts: &'a TangentCuts,
    /// The form's columns; the LP's lifted columns come after them.
    columns: usize,
    lifted: usize,
    cones: Vec<Soc>,
    lp: Box<dyn RowSession + 'a>,
    learnt: usize,
}

/// The size of a point for relative tolerances: its largest entry, at least 1.
fn scale_of(x: &[f64]) -> f64 {
    x.iter().fold(1.0f64, |m, v| m.max(v.abs()))
}

impl CutSession<'_> {
    /// The LP's box: the form's columns in `[lower, upper]`, the lifted ones nonnegative.
    fn lp_box(&self, lower: &[f64], upper: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (mut lo, mut up) = (lower.to_vec(), upper.to_vec());
        lo.resize(self.columns + self.lifted, 0.0);
        up.resize(self.columns + self.lifted, f64::INFINITY);
        (lo, up)
    }

    /// Whether `x` lies in the cones within the tolerance.
    fn in_cones(&self, x: &[f64]) -> bool {
        let tol = self.cuts.tolerance * scale_of(x);
        self.cones.iter().all(|c| c.slack(x) >= -tol)
    }

    /// The pieces of the cones that `full` (an LP point) violates by more
    /// than the separation tolerance.
    fn separate(&self, full: &[f64]) -> Vec<Cut> {
        let x = &full[..self.columns];
        let tol = self.cuts.separation_tolerance * scale_of(x);
        self.cones
            .iter()
            .filter(|c| c.slack(x) < -tol)
            .flat_map(|c| c.cuts_at(full, Some(tol)))
            .collect()
    }

    fn learn(&mut self, cuts: Vec<Cut>) -> Result<(), BackendError> {
        let rows: Vec<LinearRow> = cuts
            .iter()
            .filter(|c| c.terms.iter().all(|t| t.1.is_finite()) && c.lower.is_finite())
            .map(Cut::row)
            .collect();
        self.learnt += rows.len();
        self.lp.add_rows(&rows)
    }
}

impl OuterSession for CutSession<'_> {
    fn solve_within(
        &mut self,
        lower: &[f64],
        upper: &[f64],
        at_root: bool,
        options: &SolveOptions,
    ) -> Result<OuterSolution, BackendError> {
        let (lo, up) = self.lp_box(lower, upper);
        let rounds = if at_root {
            self.cuts.root_rounds
        } else {
            self.cuts.node_rounds
        };
        let mut iterations = 0;
        let mut work = 0u64;
        let mut last = f64::NEG_INFINITY;
        let mut round = 0;
        loop {
            let mut s = self.lp.solve_within(&lo, &up, options)?;
            iterations += s.iterations;
            s.iterations = iterations;
            work = work.saturating_add(s.work);
            s.work = work;
            let full = match (s.status, s.x.take()) {
                (Status::Optimal, Some(full)) => full,
                _ => {
                    return Ok(OuterSolution {
                        solution: s,
                        in_cones: false,
                    })
                }
            };
            let cuts = self.separate(&full);
            let value = s.objective.unwrap_or(f64::NAN);
            let stalled = (value - last).abs() <= self.cuts.stall * (1.0 + value.abs());
            last = value;
            // the search's pace, asked with this solve's work so far: fewer
            // rounds leave a weaker bound, still a bound
            let paced_out = options.pace.as_ref().is_some_and(|p| !p.go_on(work));
            if cuts.is_empty() || round >= rounds || stalled || paced_out {
                let x = full[..self.columns].to_vec();
                let in_cones = self.in_cones(&x);
                s.x = Some(x);
                return Ok(OuterSolution {
                    solution: s,
                    in_cones,
                });
            }
            self.learn(cuts)?;
            round += 1;
        }
    }

    fn cut_at(&mut self, point: &[f64]) -> Result<(), BackendError> {
        if point.len() != self.columns {
            return Err(mixcone_api::FormError::Dimension {
                what: "the point of tangent cuts",
                found: point.len(),
                expected: self.columns,
            }
            .into());
        }
        let cuts: Vec<Cut> = self
            .cones
            .iter()
            .flat_map(|c| c.cuts_at(point, None))
            .collect();
        self.learn(cuts)
    }

    fn add_cuts(&mut self, rows: &[LinearRow]) -> Result<(), BackendError> {
        if let Some(bad) = rows
            .iter()
            .flat_map(|r| &r.terms)
            .find(|t| t.0 >= self.columns)
        {
            return Err(mixcone_api::FormError::Dimension {
                what: "the columns a cut reaches (its highest index + 1)",
                found: bad.0 + 1,
                expected: self.columns,
            }
            .into());
        }
        let finite: Vec<LinearRow> = rows
            .iter()
            .filter(|r| {
                r.terms.iter().all(|t| t.1.is_finite())
                    && !r.lower.is_nan()
                    && !r.upper.is_nan()
                    && (r.lower.is_finite() || r.upper.is_finite())
            })
            .cloned()
            .collect();
        self.learnt += finite.len();
        self.lp.add_rows(&finite)
    }

    fn cuts(&self) -> usize {
        self.learnt
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mixcone_api::{ConeBlock, ConeKind, ConeRows, CscMatrix, Sense};
    use mixcone_highs::HighsBackend;

    /// Minimise `t` subject to `t >= ||(x - 1, x + 1)||`, `x` in `[-5, 5]`:
    /// `sqrt(2)` at `x = 0`.
    fn tilted_cone() -> StandardForm {
        StandardForm {
            sense: Sense::Minimize,
            objective: vec![1.0, 0.0],
            col_lower: vec![0.0, -5.0],
            col_upper: vec![10.0, 5.0],
            integer: vec![false, false],
            cones: ConeRows {
                matrix: CscMatrix::from_triplets(3, 2, &[(0, 0, 1.0), (1, 1, 1.0), (2, 1, 1.0)])
                    .unwrap(),
                offset: vec![0.0, -1.0, 1.0],
                blocks: vec![ConeBlock {
                    kind: ConeKind::SecondOrder,
                    dim: 3,
                }],
            },
            ..Default::default()
        }
    }

    #[test]
    fn added_cuts_bind_the_linear_program_and_a_foreign_column_is_an_error() {
        let form = tilted_cone();
        let cuts = TangentCuts::new(Box::new(HighsBackend::default()));
        let mut session = cuts.outer_session(&form).unwrap();
        let options = SolveOptions::default();
        let before = session.cuts();
        // x >= 2 holds on no optimum of the form, but is a row the caller vouches for
        let row = LinearRow {
            terms: vec![(1, -1.0)],
            lower: f64::NEG_INFINITY,
            upper: -2.0,
        };
        session.add_cuts(&[row]).unwrap();
        assert_eq!(session.cuts(), before + 1);
        let s = session
            .solve_within(&form.col_lower, &form.col_upper, true, &options)
            .unwrap();
        let learnt = session.cuts();
        let x = s.solution.x.unwrap();
        assert!(x[1] >= 2.0 - 1e-7, "{x:?}");
        // at x = 2 the cone needs t >= sqrt(10)
        assert!(s.solution.objective.unwrap() > 10f64.sqrt() - 1e-3);
        let foreign = LinearRow {
            terms: vec![(2, 1.0)],
            lower: f64::NEG_INFINITY,
            upper: 1.0,
        };
        assert!(matches!(
            session.add_cuts(&[foreign]),
            Err(BackendError::InvalidForm(
                mixcone_api::FormError::Dimension {
                    found: 3,
                    expected: 2,
                    ..
                }
            ))
        ));
        assert_eq!(session.cuts(), learnt, "nothing of a refused batch is kept");
        // a row of NaN is dropped, not learnt
        let nan = LinearRow {
            terms: vec![(0, f64::NAN)],
            lower: f64::NEG_INFINITY,
            upper: 1.0,
        };
        session.add_cuts(&[nan]).unwrap();
        assert_eq!(session.cuts(), learnt);
    }
}
