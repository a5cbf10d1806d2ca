//! Cone blocks in second-order form and their tangent cuts.

use mixcone_api::{ConeKind, StandardForm};

/// An affine function `a'x + c` as sparse terms.
#[derive(Clone, Debug, Default)]
pub(crate) struct Affine {
    pub terms: Vec<(usize, f64)>,
    pub constant: f64,
}

impl Affine {
    fn value(&self, x: &[f64]) -> f64 {
        self.terms.iter().map(|&(j, a)| a * x[j]).sum::<f64>() + self.constant
    }

    fn scaled_add(&mut self, other: &Affine, k: f64) {
        self.terms
            .extend(other.terms.iter().map(|&(j, a)| (j, k * a)));
        self.constant += k * other.constant;
    }
}

/// A cone `t >= ||y||` with affine `t` and `y`; rotated cones are mapped to it.
pub(crate) struct Soc {
    pub t: Affine,
    pub y: Vec<Affine>,
}

/// A linear cut `a'x >= b`.
pub(crate) struct Cut {
    pub terms: Vec<(usize, f64)>,
    pub lower: f64,
}

impl Soc {
    /// Every cone block of the form in second-order form, plus the sign rows
    /// `u >= 0`, `v >= 0` of rotated cones as cuts.
    pub(crate) fn all(form: &StandardForm) -> (Vec<Soc>, Vec<Cut>) {
        let rows = form.cones.matrix.transpose();
        let row = |i: usize| Affine {
            terms: if rows.ncols > i {
                (rows.colptr[i]..rows.colptr[i + 1])
                    .map(|k| (rows.rowval[k], rows.nzval[k]))
                    .collect()
            } else {
                Vec::new()
            },
            constant: form.cones.offset[i],
        };
        let mut cones = Vec::new();
        let mut signs = Vec::new();
        let s = std::f64::consts::FRAC_1_SQRT_2;
        for (b, start) in form.cones.blocks.iter().zip(form.cones.block_starts()) {
            match b.kind {
                ConeKind::SecondOrder => cones.push(Soc {
                    t: row(start),
                    y: (start + 1..start + b.dim).map(row).collect(),
                }),
                ConeKind::RotatedSecondOrder => {
                    let (u, v) = (row(start), row(start + 1));
                    let mut t = Affine::default();
                    t.scaled_add(&u, s);
                    t.scaled_add(&v, s);
                    let mut d = Affine::default();
                    d.scaled_add(&u, s);
                    d.scaled_add(&v, -s);
                    let mut y = vec![d];
                    y.extend((start + 2..start + b.dim).map(row));
                    signs.push(Cut::from_affine(&u));
                    signs.push(Cut::from_affine(&v));
                    cones.push(Soc { t, y });
                }
            }
        }
        (cones, signs)
    }

    /// `t - ||y||` at `x` (negative when violated).
    pub(crate) fn slack(&self, x: &[f64]) -> f64 {
        let n = self
            .y
            .iter()
            .map(|e| e.value(x).powi(2))
            .sum::<f64>()
            .sqrt();
        self.t.value(x) - n
    }

    /// The tangent cut at the point `x`: `t >= (p/|p|)'y` with `p = y(x)`;
    /// `t >= 0` when `p = 0`. Valid everywhere on the cone.
    pub(crate) fn tangent(&self, x: &[f64]) -> Cut {
        let p: Vec<f64> = self.y.iter().map(|e| e.value(x)).collect();
        let norm = p.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut e = self.t.clone();
        if norm > 1e-12 {
            for (yi, pi) in self.y.iter().zip(&p) {
                e.scaled_add(yi, -pi / norm);
            }
        }
        Cut::from_affine(&e)
    }

    /// The initial cuts `t >= 0` and `t >= +-y_i`.
    pub(crate) fn initial(&self) -> Vec<Cut> {
        let mut cuts = vec![Cut::from_affine(&self.t)];
        for yi in &self.y {
            for k in [1.0, -1.0] {
                let mut e = self.t.clone();
                e.scaled_add(yi, -k);
                cuts.push(Cut::from_affine(&e));
            }
        }
        cuts
    }
}

impl Cut {
    /// `e(x) >= 0`.
    fn from_affine(e: &Affine) -> Cut {
        let mut terms = e.terms.clone();
        terms.sort_by_key(|t| t.0);
        let mut merged: Vec<(usize, f64)> = Vec::with_capacity(terms.len());
        for (j, a) in terms {
            match merged.last_mut() {
                Some((k, b)) if *k == j => *b += a,
                _ => merged.push((j, a)),
            }
        }
        merged.retain(|t| t.1 != 0.0);
        Cut {
            terms: merged,
            lower: -e.constant,
        }
    }
}
