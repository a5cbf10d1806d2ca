//! Cone blocks in second-order form and their tangent cuts.

use mixcone_api::{ConeKind, LinearRow, StandardForm};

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
///
/// A cone with three or more `y` terms is disaggregated in the master (Vielma,
/// Dunning, Huchette and Lubin, "Extended formulations in mixed integer conic
/// quadratic programming", Math. Prog. Comp. 2017): master columns
/// `d_i >= 0` from `lift` on with `y_i^2 <= d_i t` and `sum d_i <= t`, each
/// 3-dimensional cone cut separately. Far fewer cuts reach the same accuracy.
pub(crate) struct Soc {
    pub t: Affine,
    pub y: Vec<Affine>,
    /// The master column of `d_0`, when the cone is disaggregated.
    pub lift: Option<usize>,
}

/// Cones with fewer `y` terms stay aggregated: lifting a 3-dimensional cone
/// only adds columns (measured on estein5_A and sssd-weak-15-4).
const MIN_LIFTED: usize = 3;

/// Ratios `|y_i / t|` beyond this give cuts too badly scaled to use; the
/// aggregated tangent is used instead.
const MAX_RATIO: f64 = 1e6;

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
                    lift: None,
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
                    cones.push(Soc { t, y, lift: None });
                }
            }
        }
        let mut next = form.num_cols();
        for c in cones.iter_mut().filter(|c| c.y.len() >= MIN_LIFTED) {
            c.lift = Some(next);
            next += c.y.len();
        }
        (cones, signs)
    }

    /// The values of the lifted columns at a point of the cone: `d_i = y_i^2 / t`.
    pub(crate) fn lifted_values(&self, x: &[f64]) -> Vec<f64> {
        if self.lift.is_none() {
            return Vec::new();
        }
        let t = self.t.value(x);
        self.y
            .iter()
            .map(|yi| {
                let v = yi.value(x);
                if t > 0.0 {
                    v * v / t
                } else {
                    0.0
                }
            })
            .collect()
    }

    /// The master columns this cone adds.
    pub(crate) fn lifted_columns(&self) -> usize {
        if self.lift.is_some() {
            self.y.len()
        } else {
            0
        }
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

    /// Cuts at the point `x` (a point of the original columns, or a master
    /// point with the lifted columns after them). With `violated_by`, only
    /// the pieces `x` violates by more than that (a separation); otherwise
    /// every piece (tangents at a point of the cone).
    pub(crate) fn cuts_at(&self, x: &[f64], violated_by: Option<f64>) -> Vec<Cut> {
        let Some(lift) = self.lift else {
            return vec![self.tangent(x)];
        };
        let t = self.t.value(x);
        let mut cuts = Vec::new();
        if t > 1e-9 {
            for (i, yi) in self.y.iter().enumerate() {
                let v = yi.value(x);
                let r = v / t;
                if r == 0.0 || r.abs() > MAX_RATIO {
                    continue;
                }
                if let Some(tol) = violated_by {
                    match x.get(lift + i) {
                        Some(&d) if v * v / t - d > tol => {}
                        _ => continue,
                    }
                }
                // d_i >= 2 r y_i - r^2 t: the tangent of y_i^2 / t at ratio r
                let mut e = Affine {
                    terms: vec![(lift + i, 1.0)],
                    constant: 0.0,
                };
                e.scaled_add(yi, -2.0 * r);
                e.scaled_add(&self.t, r * r);
                cuts.push(Cut::from_affine(&e));
            }
        }
        if cuts.is_empty() && (violated_by.is_none() || self.slack(x) < 0.0) {
            cuts.push(self.tangent(x));
        }
        cuts
    }

    /// The initial cuts: `t >= 0` and `t >= +-y_i`; disaggregated, `t >= sum d_i`
    /// and the tangents of each `y_i^2 <= d_i t` at ratios +-1.
    pub(crate) fn initial(&self) -> Vec<Cut> {
        let mut cuts = vec![Cut::from_affine(&self.t)];
        if let Some(lift) = self.lift {
            let mut sum = self.t.clone();
            sum.terms
                .extend((0..self.y.len()).map(|i| (lift + i, -1.0)));
            cuts.push(Cut::from_affine(&sum));
            for (i, yi) in self.y.iter().enumerate() {
                for r in [1.0, -1.0] {
                    let mut e = Affine {
                        terms: vec![(lift + i, 1.0)],
                        constant: 0.0,
                    };
                    e.scaled_add(yi, -2.0 * r);
                    e.scaled_add(&self.t, 1.0);
                    cuts.push(Cut::from_affine(&e));
                }
            }
            return cuts;
        }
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
    /// The cut as a row `a'x >= b`.
    pub(crate) fn row(&self) -> LinearRow {
        LinearRow {
            terms: self.terms.clone(),
            lower: self.lower,
            upper: f64::INFINITY,
        }
    }

    /// The row `terms . x <= upper` of a valid linear inequality (such as
    /// a conic-certificate cut), as `-terms . x >= -upper`; `None` for a
    /// row without a finite upper end.
    pub(crate) fn from_upper_row(row: &LinearRow) -> Option<Cut> {
        row.upper.is_finite().then(|| Cut {
            terms: row.terms.iter().map(|&(j, a)| (j, -a)).collect(),
            lower: -row.upper,
        })
    }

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

/// The linear part of `form` for a master or an LP relaxation: its rows
/// and `cuts`, no cones, and the lifted columns of the disaggregated
/// `cones` after its own (nonnegative, free of cost).
pub(crate) fn linear_part(form: &StandardForm, cones: &[Soc], cuts: &[Cut]) -> StandardForm {
    let mut f = form.clone();
    f.cones = Default::default();
    let lifted: usize = cones.iter().map(Soc::lifted_columns).sum();
    f.objective.resize(f.objective.len() + lifted, 0.0);
    f.col_lower.resize(f.col_lower.len() + lifted, 0.0);
    f.col_upper
        .resize(f.col_upper.len() + lifted, f64::INFINITY);
    f.integer.resize(f.integer.len() + lifted, false);
    if !f.branch_priority.is_empty() {
        f.branch_priority
            .resize(f.branch_priority.len() + lifted, 0);
    }
    let rows: Vec<LinearRow> = cuts.iter().map(Cut::row).collect();
    f.with_rows(&rows)
        .expect("cut columns are columns of the form")
}
