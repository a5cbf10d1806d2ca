//! Bounds implied by the linear rows (interval propagation, as in feasibility-based
//! bound tightening), used where an encoding needs finite bounds that the
//! variables do not state. Every feasible point satisfies the rows, hence these
//! bounds, so a big-M computed from them never cuts a feasible point.

use crate::constraint::Constraint;
use crate::Model;

/// A row as (column, coefficient) terms with its lower and upper bound.
type SparseRow = (Vec<(usize, f64)>, f64, f64);

/// Passes over the rows; each pass tightens every bound the rows imply.
const PASSES: usize = 20;

/// Lower and upper bounds of every variable, tightened by the model's linear rows.
pub(crate) fn implied_bounds(model: &Model) -> Vec<(f64, f64)> {
    let mut b: Vec<(f64, f64)> = model.vars.iter().map(|d| (d.lower, d.upper)).collect();
    let rows: Vec<SparseRow> = model
        .constraints
        .iter()
        .filter_map(|c| match c {
            Constraint::Linear(r) => Some((
                r.expr
                    .merged_terms()
                    .iter()
                    .map(|(v, a)| (v.index(), *a))
                    .collect(),
                r.lower - r.expr.constant(),
                r.upper - r.expr.constant(),
            )),
            _ => None,
        })
        .collect();
    for _ in 0..PASSES {
        let mut changed = false;
        for (terms, lo, up) in &rows {
            changed |= tighten_row(&mut b, terms, *lo, *up);
        }
        if !changed {
            break;
        }
    }
    for (d, bound) in model.vars.iter().zip(&mut b) {
        if d.kind.is_integral() {
            bound.0 = (bound.0 - 1e-9).ceil();
            bound.1 = (bound.1 + 1e-9).floor();
        }
    }
    b
}

/// The lowest (or highest) activity of `sum a x`: the finite parts' total, the
/// number of infinite parts, and every term's part.
fn activity(b: &[(f64, f64)], terms: &[(usize, f64)], high: bool) -> (f64, usize, Vec<f64>) {
    let mut total = 0.0;
    let mut infinite = 0;
    let mut parts = Vec::with_capacity(terms.len());
    for &(j, a) in terms {
        let (l, u) = b[j];
        let v = if (a > 0.0) == high { a * u } else { a * l };
        if v.is_finite() {
            total += v;
        } else {
            infinite += 1;
        }
        parts.push(v);
    }
    (total, infinite, parts)
}

fn tighten_row(b: &mut [(f64, f64)], terms: &[(usize, f64)], lo: f64, up: f64) -> bool {
    let (min_sum, min_inf, min_parts) = activity(b, terms, false);
    let (max_sum, max_inf, max_parts) = activity(b, terms, true);
    let mut changed = false;
    for (k, &(j, a)) in terms.iter().enumerate() {
        // a x_j <= up - (min activity of the others), a x_j >= lo - (max activity of the others)
        let others_min = residual(min_sum, min_inf, min_parts[k], false);
        let others_max = residual(max_sum, max_inf, max_parts[k], true);
        let cap = up - others_min; // bound on a x_j from above
        let floor = lo - others_max; // bound on a x_j from below
        let (mut l, mut u) = b[j];
        if a > 0.0 {
            u = u.min(cap / a);
            l = l.max(floor / a);
        } else {
            l = l.max(cap / a);
            u = u.min(floor / a);
        }
        let tol = 1e-9 * (1.0 + b[j].0.abs().max(b[j].1.abs()).min(1e12));
        if l > b[j].0 + tol || u < b[j].1 - tol {
            // never cross: an infeasible row leaves the bounds as they were
            if l <= u {
                b[j] = (l.max(b[j].0), u.min(b[j].1));
                changed = true;
            }
        }
    }
    changed
}

/// The activity of all terms but one, given the total of the finite parts, the
/// number of infinite parts and the term's own part; infinite (towards `high`)
/// when another part is.
fn residual(sum: f64, infinite: usize, own: f64, high: bool) -> f64 {
    let others_infinite = if own.is_finite() {
        infinite
    } else {
        infinite - 1
    };
    if others_infinite > 0 {
        if high {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }
    } else if own.is_finite() {
        sum - own
    } else {
        sum
    }
}

/// The continuous relaxation of a model's linear rows and bounds, lowered once,
/// for optimisation-based bound tightening: `min` and `max` of one variable.
pub(crate) struct LpRelaxation {
    form: mixcone_api::StandardForm,
}

impl LpRelaxation {
    pub(crate) fn new(model: &Model) -> Option<LpRelaxation> {
        let mut lp = Model::new();
        for d in &model.vars {
            let mut d = d.clone();
            d.kind = crate::VarKind::Continuous;
            lp.add_var(d).ok()?;
        }
        for c in &model.constraints {
            if let Constraint::Linear(r) = c {
                let mut r = r.clone();
                for v in r.expr.vars_mut() {
                    v.model = lp.id;
                }
                lp.add(r).ok()?;
            }
        }
        Some(LpRelaxation {
            form: lp.lower().ok()?.form,
        })
    }

    /// Bounds of variable `index` over the relaxation, widened by a small
    /// margin for the LP's tolerances; infinite where the LP proves no bound or
    /// gives no proof. An infeasible relaxation gives `(0, 0)`: no point exists
    /// for any encoding to cut.
    pub(crate) fn bounds(&mut self, index: usize) -> (f64, f64) {
        use mixcone_api::{Sense, SolveOptions, Status};
        let mut out = [f64::NEG_INFINITY, f64::INFINITY];
        let Some(lp) = crate::backends::linear_programs() else {
            return (out[0], out[1]);
        };
        for (k, sense) in [Sense::Minimize, Sense::Maximize].into_iter().enumerate() {
            self.form.objective.iter_mut().for_each(|c| *c = 0.0);
            self.form.objective[index] = 1.0;
            self.form.sense = sense;
            let Ok(s) = lp.solve(&self.form, &SolveOptions::default()) else {
                continue;
            };
            match (s.status, s.objective) {
                (Status::Optimal, Some(v)) => {
                    let margin = 1e-6 * (1.0 + v.abs());
                    out[k] = if k == 0 { v - margin } else { v + margin };
                }
                (Status::Infeasible, _) => return (0.0, 0.0),
                _ => {}
            }
        }
        (out[0], out[1])
    }
}
