//! The handle returned by [`crate::Model::add_grid`].

use crate::constraint::GridSos2;
use crate::{ConstraintId, LinExpr, Var};

/// The weight variables of a grid of convex weights, indexed by grid point.
///
/// A caller forms `sum coefficient(point) * weight` for anything that is
/// interpolated over the grid: rotation entries, positions, joint values.
///
/// ```
/// use mixcone::Model;
/// let mut m = Model::new();
/// let g = m.add_grid(vec![vec![0.0, 0.5, 1.0]; 2]).unwrap();
/// assert_eq!(g.shape(), vec![3, 3]);
/// let w = g.weight(&[2, 1]).unwrap();
/// assert_eq!(g.coordinates(&[2, 1]), Some(vec![1.0, 0.5]));
/// assert!(g.points().any(|(idx, v)| idx == vec![2, 1] && v == w));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    sos: GridSos2,
    id: ConstraintId,
}

impl Grid {
    pub(crate) fn new(sos: GridSos2, id: ConstraintId) -> Self {
        Grid { sos, id }
    }

    /// The grid constraint in its model.
    pub fn constraint(&self) -> ConstraintId {
        self.id
    }

    /// Breakpoints of every axis.
    pub fn axes(&self) -> &[Vec<f64>] {
        &self.sos.axes
    }

    /// Number of points along every axis.
    pub fn shape(&self) -> Vec<usize> {
        self.sos.shape()
    }

    /// All weights, row-major (the last axis varies fastest).
    pub fn weights(&self) -> &[Var] {
        &self.sos.weights
    }

    /// The weight of the grid point with the given multi-index.
    pub fn weight(&self, index: &[usize]) -> Option<Var> {
        self.sos.flat_index(index).map(|f| self.sos.weights[f])
    }

    /// The coordinates of the grid point with the given multi-index.
    pub fn coordinates(&self, index: &[usize]) -> Option<Vec<f64>> {
        self.sos.flat_index(index)?;
        Some(
            index
                .iter()
                .zip(&self.sos.axes)
                .map(|(&i, a)| a[i])
                .collect(),
        )
    }

    /// Every grid point's multi-index with its weight, row-major.
    pub fn points(&self) -> impl Iterator<Item = (Vec<usize>, Var)> + '_ {
        self.sos
            .weights
            .iter()
            .enumerate()
            .map(|(flat, &w)| (self.sos.multi_index(flat), w))
    }

    /// `sum over grid points of f(coordinates) * weight`: the convex-combination
    /// interpolation of `f` over the grid.
    pub fn interpolate(&self, mut f: impl FnMut(&[f64]) -> f64) -> LinExpr {
        let mut coords = vec![0.0; self.sos.axes.len()];
        let mut e = LinExpr::with_capacity(self.sos.weights.len());
        for (flat, &w) in self.sos.weights.iter().enumerate() {
            for (k, &i) in self.sos.multi_index(flat).iter().enumerate() {
                coords[k] = self.sos.axes[k][i];
            }
            let c = f(&coords);
            if c != 0.0 {
                e.add_term(w, c);
            }
        }
        e
    }

    /// The marginal weight of point `j` on `axis`: the sum of the weights whose
    /// `axis`-th index is `j`.
    pub fn marginal(&self, axis: usize, j: usize) -> LinExpr {
        self.points()
            .filter(|(idx, _)| idx.get(axis) == Some(&j))
            .map(|(_, w)| (w, 1.0))
            .collect()
    }
}
