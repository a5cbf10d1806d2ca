//! Translation of a [`StandardForm`] into Clarabel's `A x + s = b, s in K`.

use clarabel::algebra::CscMatrix as ClarabelCsc;
use clarabel::solver::SupportedConeT;
use mixcone_api::{ConeKind, StandardForm};

/// Clarabel's problem data for one standard form.
pub(crate) struct ConicData {
    pub n: usize,
    pub a: ClarabelCsc<f64>,
    pub b: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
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
    pub(crate) fn from_form(form: &StandardForm) -> ConicData {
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
        for j in 0..n {
            let (lo, up) = (form.col_lower[j], form.col_upper[j]);
            if lo == up {
                zero.push(std::iter::once((j, 1.0)), up);
                continue;
            }
            if up.is_finite() {
                nonneg.push(std::iter::once((j, 1.0)), up);
            }
            if lo.is_finite() {
                nonneg.push(std::iter::once((j, -1.0)), -lo);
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
        ConicData { n, a, b, cones }
    }
}
