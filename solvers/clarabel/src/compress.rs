//! A node's problem without the columns its box fixes.
//!
//! Deep in a branch-and-bound tree most columns of a model built on grids
//! (the weights of an SOS2 set outside the cells left open) are fixed by
//! their bounds. [`ConicData::fix_column`] has substituted them out, but
//! they still take their place, and two rows each, in every KKT system of
//! the persistent solver. [`Compressed::of`] drops them, with their own
//! rows and every linear row left without an entry that its right-hand side
//! meets, and a fresh Clarabel solver runs on what is left.
//!
//! Dropping rows relaxes the problem, so the compressed problem's optimum
//! and dual bound stay bounds of the node. Its primal point, expanded with
//! the fixed values, and its dual point, expanded with zeros on the dropped
//! rows, are points of the node's full data: every proof the session
//! derives from them (`safe_bound`, the kept certificates, the cone cuts)
//! is checked on that full data, as before. An empty row whose right-hand
//! side is violated stays, so that the solve reports the infeasibility it
//! proves.

use clarabel::algebra::CscMatrix as ClarabelCsc;
use clarabel::solver::SupportedConeT;

use crate::conic_data::ConicData;

/// The default of [`crate::ClarabelBackend::compress_share`]: the share of
/// free columns at or below which a node is compressed. Above it the
/// persistent solver's reused factorisation pattern is cheaper than a fresh
/// solver's setup (its AMD ordering above all).
pub(crate) const DEFAULT_SHARE: f64 = 0.6;

/// Right-hand sides within this of holding count as met by an empty row.
const EMPTY_ROW_SLACK: f64 = 1e-9;

/// The node's data on its free columns and the rows that still bind them.
pub(crate) struct Compressed {
    pub a: ClarabelCsc<f64>,
    pub b: Vec<f64>,
    pub q: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    /// The full column of each compressed one.
    columns: Vec<usize>,
    /// The full row of each compressed one.
    rows: Vec<usize>,
}

/// Where each row of the full data belongs.
#[derive(Clone, Copy, PartialEq, Eq)]
enum RowKind {
    Zero,
    Nonnegative,
    /// A row of a second-order cone block: always kept, so that the
    /// block keeps its dimension.
    Cone,
}

impl Compressed {
    /// The compression of `node` (cost `q`) for the box whose fixed columns
    /// are `fixed`, or `None` when more than `share` of the columns are
    /// free (or none is).
    pub(crate) fn of(
        node: &ConicData,
        q: &[f64],
        fixed: &[bool],
        share: f64,
    ) -> Option<Compressed> {
        // counted before anything is built: most boxes of a search stay whole
        let free = fixed.iter().filter(|&&f| !f).count();
        if free == 0 || free as f64 > share * node.n as f64 {
            return None;
        }
        let columns: Vec<usize> = (0..node.n).filter(|&j| !fixed[j]).collect();
        let kinds = row_kinds(&node.cones)?;
        let mut binds_free_column = vec![false; kinds.len()];
        for &j in &columns {
            for k in node.a.colptr[j]..node.a.colptr[j + 1] {
                binds_free_column[node.a.rowval[k]] = true;
            }
        }
        // a fixed column's own rows hold its dummy box, and go with it
        let mut own_row_of_fixed = vec![false; kinds.len()];
        for j in (0..node.n).filter(|&j| fixed[j]) {
            for r in [node.upper_row[j], node.lower_row[j]].into_iter().flatten() {
                own_row_of_fixed[r] = true;
            }
        }
        let keep = |r: usize| match kinds[r] {
            RowKind::Cone => true,
            _ if own_row_of_fixed[r] => false,
            _ if binds_free_column[r] => true,
            RowKind::Zero => node.b[r].abs() > EMPTY_ROW_SLACK,
            RowKind::Nonnegative => node.b[r] < -EMPTY_ROW_SLACK,
        };
        let rows: Vec<usize> = (0..kinds.len()).filter(|&r| keep(r)).collect();
        let mut new_row = vec![usize::MAX; kinds.len()];
        for (i, &r) in rows.iter().enumerate() {
            new_row[r] = i;
        }
        let mut colptr = Vec::with_capacity(columns.len() + 1);
        let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
        colptr.push(0);
        for &j in &columns {
            for k in node.a.colptr[j]..node.a.colptr[j + 1] {
                // a free column's entries lie in kept rows only
                rowval.push(new_row[node.a.rowval[k]]);
                nzval.push(node.a.nzval[k]);
            }
            colptr.push(rowval.len());
        }
        let a = ClarabelCsc::new(rows.len(), columns.len(), colptr, rowval, nzval);
        Some(Compressed {
            a,
            b: rows.iter().map(|&r| node.b[r]).collect(),
            q: columns.iter().map(|&j| q[j]).collect(),
            cones: compressed_cones(&node.cones, &kinds, &rows),
            columns,
            rows,
        })
    }

    /// A compressed primal point as a full one (the fixed columns at zero,
    /// for the caller to set to their values).
    pub(crate) fn expand_x(&self, x: &[f64], n: usize) -> Vec<f64> {
        let mut full = vec![0.0; n];
        for (&j, &v) in self.columns.iter().zip(x) {
            full[j] = v;
        }
        full
    }

    /// A compressed dual point as a full one: zero on the dropped rows.
    pub(crate) fn expand_z(&self, z: &[f64], m: usize) -> Vec<f64> {
        let mut full = vec![0.0; m];
        for (&r, &v) in self.rows.iter().zip(z) {
            full[r] = v;
        }
        full
    }
}

/// The kind of every row of data with these cones, in order (`None` for
/// a cone kind that [`ConicData`] does not build).
fn row_kinds(cones: &[SupportedConeT<f64>]) -> Option<Vec<RowKind>> {
    let mut kinds = Vec::new();
    for cone in cones {
        let (kind, dim) = match cone {
            SupportedConeT::ZeroConeT(d) => (RowKind::Zero, *d),
            SupportedConeT::NonnegativeConeT(d) => (RowKind::Nonnegative, *d),
            SupportedConeT::SecondOrderConeT(d) => (RowKind::Cone, *d),
            _ => return None,
        };
        kinds.extend(std::iter::repeat_n(kind, dim));
    }
    Some(kinds)
}

/// The cones of the kept rows: the zero and nonnegative blocks shrunk to
/// their kept rows (and left out when none is), the others as they were.
fn compressed_cones(
    cones: &[SupportedConeT<f64>],
    kinds: &[RowKind],
    rows: &[usize],
) -> Vec<SupportedConeT<f64>> {
    let kept = |kind: RowKind| rows.iter().filter(|&&r| kinds[r] == kind).count();
    let mut out = Vec::with_capacity(cones.len());
    for cone in cones {
        match cone {
            SupportedConeT::ZeroConeT(_) => match kept(RowKind::Zero) {
                0 => {}
                d => out.push(SupportedConeT::ZeroConeT(d)),
            },
            SupportedConeT::NonnegativeConeT(_) => match kept(RowKind::Nonnegative) {
                0 => {}
                d => out.push(SupportedConeT::NonnegativeConeT(d)),
            },
            other => out.push(other.clone()),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ClarabelBackend;
    use mixcone_api::{
        Backend, ConeBlock, ConeKind, ConeRows, CscMatrix, Sense, SolveOptions, StandardForm,
        Status,
    };

    /// Minimise `x0` over `x in [0, 5]^3` with `x0 + x1 <= 4`, `x2 >= 2`
    /// and `||x1|| <= x0`, `x2` fixed at `fixed`.
    fn form(fixed: f64) -> StandardForm {
        StandardForm {
            sense: Sense::Minimize,
            objective: vec![1.0, 0.0, 0.0],
            col_lower: vec![0.0, 0.0, fixed],
            col_upper: vec![5.0, 5.0, fixed],
            integer: vec![false; 3],
            rows: CscMatrix::from_triplets(2, 3, &[(0, 0, 1.0), (0, 1, 1.0), (1, 2, 1.0)]).unwrap(),
            row_lower: vec![f64::NEG_INFINITY, 2.0],
            row_upper: vec![4.0, f64::INFINITY],
            cones: ConeRows {
                matrix: CscMatrix::from_triplets(2, 3, &[(0, 0, 1.0), (1, 1, 1.0)]).unwrap(),
                offset: vec![0.0, 0.0],
                blocks: vec![ConeBlock {
                    kind: ConeKind::SecondOrder,
                    dim: 2,
                }],
            },
            ..Default::default()
        }
    }

    /// The data of `form` with `x2` substituted out, as a session prepares it.
    fn prepared(form: &StandardForm) -> ConicData {
        let mut data = ConicData::from_form(form);
        let v = form.col_lower[2];
        data.fix_column(2, v);
        let (mut lower, mut upper) = (form.col_lower.clone(), form.col_upper.clone());
        (lower[2], upper[2]) = (v - 1.0, v + 1.0);
        data.set_bounds(&lower, &upper);
        data
    }

    #[test]
    fn a_fixed_column_goes_with_its_own_rows_and_the_rows_it_alone_met() {
        // x2 = 4: its dummy box [3, 5] would read as a violated empty row
        // (-x2 <= -3) once x2 is gone, and x2 >= 2 is met
        let data = prepared(&form(4.0));
        let fixed = [false, false, true];
        let c = Compressed::of(&data, &[1.0, 0.0, 0.0], &fixed, 1.0).unwrap();
        assert_eq!((c.a.m, c.a.n), (1 + 4 + 2, 2));
        assert_eq!(c.q, vec![1.0, 0.0]);
        assert!(matches!(
            c.cones.as_slice(),
            [
                SupportedConeT::NonnegativeConeT(5),
                SupportedConeT::SecondOrderConeT(2)
            ]
        ));
        // points come back in the full data's places
        assert_eq!(c.expand_x(&[1.5, 2.5], 3), vec![1.5, 2.5, 0.0]);
        let z = c.expand_z(&[1.0; 7], data.b.len());
        assert_eq!(z.iter().filter(|&&v| v == 1.0).count(), 7);
        assert_eq!(z.len(), data.b.len());
    }

    #[test]
    fn an_empty_row_its_fixed_column_violates_stays_and_proves_infeasibility() {
        // x2 = 1 violates x2 >= 2
        let data = prepared(&form(1.0));
        let c = Compressed::of(&data, &[1.0, 0.0, 0.0], &[false, false, true], 1.0).unwrap();
        assert_eq!(c.a.m, 1 + 1 + 4 + 2);
        let always = ClarabelBackend {
            compress_share: 1.0,
            ..Default::default()
        };
        let s = always.solve(&form(1.0), &SolveOptions::default()).unwrap();
        assert_eq!(s.status, Status::Infeasible);
        let s = always.solve(&form(4.0), &SolveOptions::default()).unwrap();
        assert_eq!(s.status, Status::Optimal);
        assert!(s.objective.unwrap().abs() < 1e-6);
        assert_eq!(s.x.unwrap()[2], 4.0);
    }

    #[test]
    fn a_box_with_more_free_columns_than_the_share_is_left_whole() {
        let data = prepared(&form(4.0));
        let fixed = [false, false, true];
        assert!(Compressed::of(&data, &[1.0, 0.0, 0.0], &fixed, 0.6).is_none());
        assert!(Compressed::of(&data, &[1.0, 0.0, 0.0], &fixed, 0.7).is_some());
        assert!(Compressed::of(&data, &[1.0, 0.0, 0.0], &[true; 3], 1.0).is_none());
    }
}
