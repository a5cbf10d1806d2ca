//! Cone blocks: groups of affine rows constrained to lie in a cone.

use serde::{Deserialize, Serialize};

use crate::CscMatrix;

/// The cone a block of affine rows `g = G x + h` must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ConeKind {
    /// Second-order cone: `g[0] >= ||g[1..]||_2`.
    SecondOrder,
    /// Rotated second-order cone: `2 g[0] g[1] >= ||g[2..]||_2^2`, `g[0], g[1] >= 0`.
    RotatedSecondOrder,
}

impl ConeKind {
    /// The smallest dimension a block of this kind may have.
    pub fn min_dim(self) -> usize {
        match self {
            ConeKind::SecondOrder => 1,
            ConeKind::RotatedSecondOrder => 2,
        }
    }

    /// How far `g` lies outside the cone (0 when inside), in the units of `g`.
    ///
    /// ```
    /// use mixcone_api::ConeKind;
    /// assert_eq!(ConeKind::SecondOrder.violation(&[5.0, 3.0, 4.0]), 0.0);
    /// assert!((ConeKind::SecondOrder.violation(&[4.0, 3.0, 4.0]) - 1.0).abs() < 1e-12);
    /// ```
    pub fn violation(self, g: &[f64]) -> f64 {
        match self {
            ConeKind::SecondOrder => {
                let norm = g[1..].iter().map(|v| v * v).sum::<f64>().sqrt();
                (norm - g[0]).max(0.0)
            }
            ConeKind::RotatedSecondOrder => {
                // 2uv >= ||w||^2, u, v >= 0  <=>  (u+v)/sqrt2 >= ||((u-v)/sqrt2, w)||
                let (u, v) = (g[0], g[1]);
                let s = std::f64::consts::FRAC_1_SQRT_2;
                let w2: f64 = g[2..].iter().map(|x| x * x).sum();
                let norm = (((u - v) * s).powi(2) + w2).sqrt();
                (norm - (u + v) * s).max(0.0).max(-u).max(-v)
            }
        }
    }
}

/// One cone block: `dim` consecutive rows of [`ConeRows`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ConeBlock {
    /// The cone.
    pub kind: ConeKind,
    /// Number of rows in the block.
    pub dim: usize,
}

/// All cone rows of a standard form: `g = matrix * x + offset`, split into
/// consecutive blocks, each of which must lie in its cone.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct ConeRows {
    /// The linear part, one row per cone coordinate.
    pub matrix: CscMatrix,
    /// The constant part, one entry per cone coordinate.
    pub offset: Vec<f64>,
    /// The blocks, covering the rows in order.
    pub blocks: Vec<ConeBlock>,
}

impl ConeRows {
    /// Number of cone blocks.
    pub fn len(&self) -> usize {
        self.blocks.len()
    }

    /// True when there are no cone blocks.
    pub fn is_empty(&self) -> bool {
        self.blocks.is_empty()
    }

    /// The first row of every block, in order.
    pub fn block_starts(&self) -> Vec<usize> {
        let mut starts = Vec::with_capacity(self.blocks.len());
        let mut at = 0;
        for b in &self.blocks {
            starts.push(at);
            at += b.dim;
        }
        starts
    }
}
