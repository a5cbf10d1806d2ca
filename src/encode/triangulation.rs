//! The independent-branching triangle selection of a grid's cells (Vielma
//! and Nemhauser 2011, section 4, for the union-jack triangulation), for
//! every pair of axes: what `log-ib` adds to a grid's per-axis SOS2 sets.
//!
//! - Consumes: a grid of `d >= 2` axes whose weights the per-axis SOS2 sets
//!   already hold to one cell.
//! - Produces, for every pair of axes `i < j`: a binary `z_ij` and two rows,
//!   `sum {w_p : p_i even, p_j odd} <= z_ij` and
//!   `sum {w_p : p_i odd, p_j even} <= 1 - z_ij` (`p` a point's index).
//! - In two dimensions each cell's diagonal joins its (even, even) and
//!   (odd, odd) corners, and `z` picks the triangle on one side of it: the
//!   union-jack triangulation. In `d` dimensions no two weighted corners may
//!   differ in the parities of two axes in opposite directions, so the
//!   parity vectors of the weighted corners form a chain: the weights lie on
//!   one simplex of the J1 triangulation of the cell (Todd 1977), `d + 1`
//!   corners of `d!` simplices per cell, with `d (d - 1) / 2` binaries. From
//!   three dimensions on, pairwise choices can be intransitive; they then
//!   leave a chain of fewer corners, a face shared by simplices, so the
//!   weights still lie on one simplex.
//!   Interpolation over the grid is then piecewise linear on the simplices,
//!   and its feasible set a subset of the per-axis encoding's.

use crate::constraint::GridSos2;
use crate::error::ModelError;
use crate::var::VarDef;
use crate::LinExpr;

use super::Encoder;

/// The triangle-selection binaries and rows of `grid`.
pub(crate) fn select_simplices(enc: &mut Encoder<'_>, grid: &GridSos2) -> Result<(), ModelError> {
    let d = grid.axes.len();
    for i in 0..d {
        for j in i + 1..d {
            let z = enc.aux(VarDef::binary(), &format!("t{i}_{j}"))?;
            let (mut even_odd, mut odd_even) = (LinExpr::new(), LinExpr::new());
            for (flat, &w) in grid.weights.iter().enumerate() {
                let p = grid.multi_index(flat);
                let parities = (p[i] % 2, p[j] % 2);
                if parities == (0, 1) {
                    even_odd.add_term(w, 1.0);
                } else if parities == (1, 0) {
                    odd_even.add_term(w, 1.0);
                }
            }
            enc.push(even_odd.leq(z))?;
            enc.push(odd_even.leq(1.0 - z))?;
        }
    }
    Ok(())
}
