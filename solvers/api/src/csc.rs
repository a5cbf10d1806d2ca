//! Compressed sparse column matrices.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A sparse matrix in compressed sparse column form.
///
/// Column `j` holds the entries `rowval[colptr[j]..colptr[j + 1]]` with values
/// `nzval[..]` at the same positions; row indices within a column are strictly
/// increasing.
///
/// ```
/// use mixcone_api::CscMatrix;
/// let a = CscMatrix::from_triplets(2, 2, &[(1, 0, 3.0), (0, 0, 1.0), (1, 0, 1.0)]).unwrap();
/// assert_eq!(a.get(1, 0), 4.0); // duplicates are summed
/// assert_eq!(a.nnz(), 2);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CscMatrix {
    /// Number of rows.
    pub nrows: usize,
    /// Number of columns.
    pub ncols: usize,
    /// Column pointers, `ncols + 1` entries.
    pub colptr: Vec<usize>,
    /// Row index of every stored entry.
    pub rowval: Vec<usize>,
    /// Value of every stored entry.
    pub nzval: Vec<f64>,
}

/// A malformed sparse matrix or triplet.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CscError {
    /// A triplet names a row or column outside the matrix.
    #[error("entry ({row}, {col}) lies outside a {nrows} x {ncols} matrix")]
    OutOfRange {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// Rows of the matrix.
        nrows: usize,
        /// Columns of the matrix.
        ncols: usize,
    },
    /// The compressed arrays disagree with each other.
    #[error("inconsistent CSC structure: {0}")]
    Structure(String),
}

impl Default for CscMatrix {
    /// The empty `0 x 0` matrix.
    fn default() -> Self {
        CscMatrix::zeros(0, 0)
    }
}

impl CscMatrix {
    /// An `nrows x ncols` matrix with no entries.
    pub fn zeros(nrows: usize, ncols: usize) -> Self {
        CscMatrix {
            nrows,
            ncols,
            colptr: vec![0; ncols + 1],
            rowval: Vec::new(),
            nzval: Vec::new(),
        }
    }

    /// Builds a matrix from `(row, col, value)` triplets in any order, summing
    /// duplicates and keeping explicit zeros out. Runs in `O(nnz + ncols)`
    /// plus a sort within each column.
    pub fn from_triplets(
        nrows: usize,
        ncols: usize,
        triplets: &[(usize, usize, f64)],
    ) -> Result<Self, CscError> {
        let mut counts = vec![0usize; ncols + 1];
        for &(r, c, _) in triplets {
            if r >= nrows || c >= ncols {
                return Err(CscError::OutOfRange {
                    row: r,
                    col: c,
                    nrows,
                    ncols,
                });
            }
            counts[c + 1] += 1;
        }
        for j in 0..ncols {
            counts[j + 1] += counts[j];
        }
        let mut next = counts.clone();
        let mut slots = vec![(0usize, 0.0f64); triplets.len()];
        for &(r, c, v) in triplets {
            slots[next[c]] = (r, v);
            next[c] += 1;
        }
        let mut colptr = Vec::with_capacity(ncols + 1);
        let mut rowval = Vec::with_capacity(triplets.len());
        let mut nzval = Vec::with_capacity(triplets.len());
        colptr.push(0);
        for j in 0..ncols {
            let col = &mut slots[counts[j]..counts[j + 1]];
            col.sort_by_key(|&(r, _)| r);
            let mut k = 0;
            while k < col.len() {
                let r = col[k].0;
                let mut v = 0.0;
                while k < col.len() && col[k].0 == r {
                    v += col[k].1;
                    k += 1;
                }
                if v != 0.0 {
                    rowval.push(r);
                    nzval.push(v);
                }
            }
            colptr.push(rowval.len());
        }
        Ok(CscMatrix {
            nrows,
            ncols,
            colptr,
            rowval,
            nzval,
        })
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.nzval.len()
    }

    /// The entry at `(row, col)`, zero when not stored or out of range.
    pub fn get(&self, row: usize, col: usize) -> f64 {
        if col >= self.ncols {
            return 0.0;
        }
        let range = self.colptr[col]..self.colptr[col + 1];
        match self.rowval[range.clone()].binary_search(&row) {
            Ok(k) => self.nzval[range.start + k],
            Err(_) => 0.0,
        }
    }

    /// The product `A x`.
    ///
    /// # Panics
    /// Never for a matrix that passes [`CscMatrix::check`] and `x.len() == ncols`;
    /// callers must ensure the length.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.nrows];
        for (j, &xj) in x.iter().enumerate().take(self.ncols) {
            if xj == 0.0 {
                continue;
            }
            for k in self.colptr[j]..self.colptr[j + 1] {
                y[self.rowval[k]] += self.nzval[k] * xj;
            }
        }
        y
    }

    /// All stored entries as `(row, col, value)` in column order.
    pub fn triplets(&self) -> impl Iterator<Item = (usize, usize, f64)> + '_ {
        (0..self.ncols).flat_map(move |j| {
            (self.colptr[j]..self.colptr[j + 1]).map(move |k| (self.rowval[k], j, self.nzval[k]))
        })
    }

    /// The transpose, in CSC form (equivalently, this matrix in CSR form).
    pub fn transpose(&self) -> CscMatrix {
        let t: Vec<(usize, usize, f64)> = self.triplets().map(|(r, c, v)| (c, r, v)).collect();
        CscMatrix::from_triplets(self.ncols, self.nrows, &t)
            .expect("transposed indices are in range by construction")
    }

    /// Checks that the compressed arrays describe a valid matrix.
    pub fn check(&self) -> Result<(), CscError> {
        let bad = |m: &str| Err(CscError::Structure(m.to_string()));
        if self.colptr.len() != self.ncols + 1 {
            return bad("colptr must have ncols + 1 entries");
        }
        if self.colptr[0] != 0 || *self.colptr.last().unwrap_or(&0) != self.nzval.len() {
            return bad("colptr must start at 0 and end at nnz");
        }
        if self.rowval.len() != self.nzval.len() {
            return bad("rowval and nzval differ in length");
        }
        for j in 0..self.ncols {
            if self.colptr[j] > self.colptr[j + 1] {
                return bad("colptr must be nondecreasing");
            }
            let rows = &self.rowval[self.colptr[j]..self.colptr[j + 1]];
            if rows.windows(2).any(|w| w[0] >= w[1]) {
                return bad("row indices within a column must increase strictly");
            }
            if rows.iter().any(|&r| r >= self.nrows) {
                return bad("row index out of range");
            }
        }
        Ok(())
    }
}
