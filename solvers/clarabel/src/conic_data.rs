//! Translation of a [`StandardForm`] into Clarabel's `A x + s = b, s in K`.

use clarabel::algebra::CscMatrix as ClarabelCsc;
use clarabel::solver::SupportedConeT;
use mixcone_api::{ConeKind, StandardForm};

/// Which column bounds have a row: a column fixed by its bounds gets both
/// (it is substituted out and the rows hold a dummy box, see
/// [`ConicData::fix_column`]), any other column a row per finite bound.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ColumnLayout {
    pub lower: Vec<bool>,
    pub upper: Vec<bool>,
}

impl ColumnLayout {
    /// The layout that bounds `lower` and `upper` need.
    pub(crate) fn for_bounds(lower: &[f64], upper: &[f64]) -> ColumnLayout {
        let fixed = |j: usize| lower[j] == upper[j];
        ColumnLayout {
            lower: (0..lower.len())
                .map(|j| fixed(j) || lower[j].is_finite())
                .collect(),
            upper: (0..upper.len())
                .map(|j| fixed(j) || upper[j].is_finite())
                .collect(),
        }
    }
}

/// Clarabel's problem data for one standard form.
#[derive(Clone)]
pub(crate) struct ConicData {
    pub n: usize,
    pub a: ClarabelCsc<f64>,
    pub b: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
    /// The row `x_j <= u_j` of each column that has one.
    pub upper_row: Vec<Option<usize>>,
    /// The row `-x_j <= -l_j` of each column that has one.
    pub lower_row: Vec<Option<usize>>,
}

/// Rows of `A` and `b` collected as triplets, in the order of their cones.
#[derive(Default)]
struct RowBuffer {
    triplets: Vec<(usize, usize, f64)>,
    b: Vec<f64>,
}

impl RowBuffer {
    /// Appends the row `sum coef * x_col + s = rhs`.
    fn push(&mut self, entries: impl Iterator<Item = (usize, f64)>, rhs: f64) {
        let r = self.b.len();
        self.triplets.extend(entries.map(|(c, v)| (r, c, v)));
        self.b.push(rhs);
    }
}

impl ConicData {
    /// The data of `form` with the column rows its own bounds need.
    #[cfg(test)]
    pub(crate) fn from_form(form: &StandardForm) -> ConicData {
        let layout = ColumnLayout::for_bounds(&form.col_lower, &form.col_upper);
        let mut data = ConicData::with_layout(form, &layout);
        data.set_bounds(&form.col_lower, &form.col_upper);
        data
    }

    /// The data of `form` with the column rows of `layout`; the right-hand
    /// sides of the column rows are left at zero for [`ConicData::set_bounds`].
    pub(crate) fn with_layout(form: &StandardForm, layout: &ColumnLayout) -> ConicData {
        let n = form.num_cols();
        let by_row = &form.rows.transpose(); // column j of by_row is row j of the form
        let row = |i: usize| {
            (by_row.colptr[i]..by_row.colptr[i + 1])
                .map(move |k| (by_row.rowval[k], by_row.nzval[k]))
        };
        let mut zero = RowBuffer::default();
        let mut nonneg = RowBuffer::default();
        for i in 0..form.num_rows() {
            let (lo, up) = (form.row_lower[i], form.row_upper[i]);
            if lo == up {
                zero.push(row(i), up);
                continue;
            }
            if up.is_finite() {
                nonneg.push(row(i), up);
            }
            if lo.is_finite() {
                nonneg.push(row(i).map(|(c, v)| (c, -v)), -lo);
            }
        }
        let mut upper_row = vec![None; n];
        let mut lower_row = vec![None; n];
        for j in 0..n {
            if layout.upper[j] {
                upper_row[j] = Some(nonneg.b.len());
                nonneg.push(std::iter::once((j, 1.0)), 0.0);
            }
            if layout.lower[j] {
                lower_row[j] = Some(nonneg.b.len());
                nonneg.push(std::iter::once((j, -1.0)), 0.0);
            }
        }
        let mut cones = Vec::new();
        if !zero.b.is_empty() {
            cones.push(SupportedConeT::ZeroConeT(zero.b.len()));
        }
        if !nonneg.b.is_empty() {
            cones.push(SupportedConeT::NonnegativeConeT(nonneg.b.len()));
        }
        let mut soc = RowBuffer::default();
        let cone_rows = &form.cones.matrix.transpose();
        let g = |i: usize| {
            (cone_rows.colptr[i]..cone_rows.colptr[i + 1])
                .map(move |k| (cone_rows.rowval[k], cone_rows.nzval[k]))
        };
        let h = &form.cones.offset;
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for (block, start) in form.cones.blocks.iter().zip(form.cones.block_starts()) {
            // s = b - A x = G x + h  =>  A = -G, b = h.
            match block.kind {
                ConeKind::SecondOrder => {
                    for (i, &hi) in h.iter().enumerate().skip(start).take(block.dim) {
                        soc.push(g(i).map(|(c, v)| (c, -v)), hi);
                    }
                }
                ConeKind::RotatedSecondOrder => {
                    let (u, v) = (start, start + 1);
                    let plus = g(u).chain(g(v)).map(|(c, x)| (c, -s * x));
                    soc.push(plus, s * (h[u] + h[v]));
                    let minus = g(u)
                        .map(|(c, x)| (c, -s * x))
                        .chain(g(v).map(|(c, x)| (c, s * x)));
                    soc.push(minus, s * (h[u] - h[v]));
                    for (i, &hi) in h.iter().enumerate().skip(start + 2).take(block.dim - 2) {
                        soc.push(g(i).map(|(c, x)| (c, -x)), hi);
                    }
                }
            }
            cones.push(SupportedConeT::SecondOrderConeT(block.dim));
        }
        let nonneg_start = zero.b.len();
        for r in upper_row.iter_mut().chain(lower_row.iter_mut()).flatten() {
            *r += nonneg_start;
        }
        let mut triplets = zero.triplets;
        let mut b = zero.b;
        for part in [nonneg, soc] {
            let offset = b.len();
            triplets.extend(
                part.triplets
                    .into_iter()
                    .map(|(r, c, v)| (r + offset, c, v)),
            );
            b.extend(part.b);
        }
        let m = b.len();
        let csc = mixcone_api::CscMatrix::from_triplets(m, n, &triplets)
            .expect("row and column indices come from a validated form");
        let a = ClarabelCsc::new(m, n, csc.colptr, csc.rowval, csc.nzval);
        ConicData {
            n,
            a,
            b,
            cones,
            upper_row,
            lower_row,
        }
    }

    /// Sets the right-hand sides of the column rows to the box
    /// `[lower, upper]` (infinite ends only where the layout has no row).
    pub(crate) fn set_bounds(&mut self, lower: &[f64], upper: &[f64]) {
        for j in 0..self.n {
            if let Some(r) = self.upper_row[j] {
                self.b[r] = upper[j];
            }
            if let Some(r) = self.lower_row[j] {
                self.b[r] = -lower[j];
            }
        }
    }

    /// Substitutes `x_j = value` into every row but the column's own: its
    /// entries move into `b` and become explicit zeros (the sparsity pattern
    /// stays), so that `x_j` is tied to nothing but its own rows.
    pub(crate) fn fix_column(&mut self, j: usize, value: f64) {
        let own = [self.upper_row[j], self.lower_row[j]];
        for k in self.a.colptr[j]..self.a.colptr[j + 1] {
            let r = self.a.rowval[k];
            if own.contains(&Some(r)) {
                continue;
            }
            self.b[r] -= self.a.nzval[k] * value;
            self.a.nzval[k] = 0.0;
        }
    }
}
