//! Affine expressions `sum a_i x_i + c` with operator overloading.
//!
//! Terms are appended, not merged, so building an expression from `n` terms
//! costs `O(n)`; duplicates are merged once, when the expression is lowered,
//! checked or [`LinExpr::simplified`].

use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

use serde::{Deserialize, Serialize};

use crate::constraint::LinearRow;
use crate::Var;

/// A sparse affine expression.
///
/// ```
/// use mixcone::{LinExpr, Model};
/// let mut m = Model::new();
/// let x = m.continuous(0.0, 1.0).unwrap();
/// let y = m.continuous(0.0, 1.0).unwrap();
/// let e = 2.0 * x + y - 3.0;
/// assert_eq!(e.constant(), -3.0);
/// assert_eq!(e.value(&[1.0, 2.0]), 1.0);
/// let total: LinExpr = [x, y].into_iter().sum();
/// assert_eq!(total.terms().len(), 2);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LinExpr {
    terms: Vec<(Var, f64)>,
    constant: f64,
}

impl LinExpr {
    /// The zero expression.
    pub fn new() -> Self {
        LinExpr::default()
    }

    /// A constant expression.
    pub fn from_constant(c: f64) -> Self {
        LinExpr {
            terms: Vec::new(),
            constant: c,
        }
    }

    /// An expression with room for `n` terms.
    pub fn with_capacity(n: usize) -> Self {
        LinExpr {
            terms: Vec::with_capacity(n),
            constant: 0.0,
        }
    }

    /// Adds `coef * var`.
    pub fn add_term(&mut self, var: Var, coef: f64) -> &mut Self {
        self.terms.push((var, coef));
        self
    }

    /// Adds a constant.
    pub fn add_constant(&mut self, c: f64) -> &mut Self {
        self.constant += c;
        self
    }

    /// The terms as stored (possibly with repeated variables).
    pub fn terms(&self) -> &[(Var, f64)] {
        &self.terms
    }

    /// The constant part.
    pub fn constant(&self) -> f64 {
        self.constant
    }

    /// The value at `values` (one per variable of the model, by index).
    /// Variables beyond the slice count as zero.
    pub fn value(&self, values: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(v, c)| c * values.get(v.index()).copied().unwrap_or(0.0))
            .sum::<f64>()
            + self.constant
    }

    /// The terms merged by variable and sorted by index, zeros dropped.
    pub fn merged_terms(&self) -> Vec<(Var, f64)> {
        let mut t = self.terms.clone();
        t.sort_by_key(|(v, _)| *v);
        let mut out: Vec<(Var, f64)> = Vec::with_capacity(t.len());
        for (v, c) in t {
            match out.last_mut() {
                Some((w, d)) if *w == v => *d += c,
                _ => out.push((v, c)),
            }
        }
        out.retain(|(_, c)| *c != 0.0);
        out
    }

    /// The same expression with terms merged by variable and zeros dropped.
    pub fn simplified(&self) -> LinExpr {
        LinExpr {
            terms: self.merged_terms(),
            constant: self.constant,
        }
    }

    /// `self <= rhs`.
    pub fn leq(self, rhs: impl Into<LinExpr>) -> LinearRow {
        LinearRow::new(self - rhs.into(), f64::NEG_INFINITY, 0.0)
    }

    /// `self >= rhs`.
    pub fn geq(self, rhs: impl Into<LinExpr>) -> LinearRow {
        LinearRow::new(self - rhs.into(), 0.0, f64::INFINITY)
    }

    /// `self == rhs`.
    pub fn equals(self, rhs: impl Into<LinExpr>) -> LinearRow {
        LinearRow::new(self - rhs.into(), 0.0, 0.0)
    }

    /// `lower <= self <= upper`.
    pub fn between(self, lower: f64, upper: f64) -> LinearRow {
        LinearRow::new(self, lower, upper)
    }

    pub(crate) fn vars_mut(&mut self) -> impl Iterator<Item = &mut Var> {
        self.terms.iter_mut().map(|(v, _)| v)
    }

    pub(crate) fn numbers(&self) -> impl Iterator<Item = f64> + '_ {
        self.terms
            .iter()
            .map(|(_, c)| *c)
            .chain(std::iter::once(self.constant))
    }
}

impl Var {
    /// `self <= rhs` as a row.
    pub fn leq(self, rhs: impl Into<LinExpr>) -> LinearRow {
        LinExpr::from(self).leq(rhs)
    }

    /// `self >= rhs` as a row.
    pub fn geq(self, rhs: impl Into<LinExpr>) -> LinearRow {
        LinExpr::from(self).geq(rhs)
    }

    /// `self == rhs` as a row.
    pub fn equals(self, rhs: impl Into<LinExpr>) -> LinearRow {
        LinExpr::from(self).equals(rhs)
    }

    /// `lower <= self <= upper` as a row.
    pub fn between(self, lower: f64, upper: f64) -> LinearRow {
        LinExpr::from(self).between(lower, upper)
    }
}

impl From<Var> for LinExpr {
    fn from(v: Var) -> Self {
        LinExpr {
            terms: vec![(v, 1.0)],
            constant: 0.0,
        }
    }
}

impl From<&Var> for LinExpr {
    fn from(v: &Var) -> Self {
        LinExpr::from(*v)
    }
}

impl From<f64> for LinExpr {
    fn from(c: f64) -> Self {
        LinExpr::from_constant(c)
    }
}

impl From<&LinExpr> for LinExpr {
    fn from(e: &LinExpr) -> Self {
        e.clone()
    }
}

impl FromIterator<(Var, f64)> for LinExpr {
    fn from_iter<I: IntoIterator<Item = (Var, f64)>>(iter: I) -> Self {
        LinExpr {
            terms: iter.into_iter().collect(),
            constant: 0.0,
        }
    }
}

impl<R: Into<LinExpr>> AddAssign<R> for LinExpr {
    fn add_assign(&mut self, rhs: R) {
        let rhs = rhs.into();
        self.terms.extend(rhs.terms);
        self.constant += rhs.constant;
    }
}

impl<R: Into<LinExpr>> SubAssign<R> for LinExpr {
    fn sub_assign(&mut self, rhs: R) {
        let rhs = rhs.into();
        self.terms
            .extend(rhs.terms.into_iter().map(|(v, c)| (v, -c)));
        self.constant -= rhs.constant;
    }
}

impl MulAssign<f64> for LinExpr {
    fn mul_assign(&mut self, k: f64) {
        self.terms.iter_mut().for_each(|(_, c)| *c *= k);
        self.constant *= k;
    }
}

impl<R: Into<LinExpr>> Add<R> for LinExpr {
    type Output = LinExpr;
    fn add(mut self, rhs: R) -> LinExpr {
        self += rhs;
        self
    }
}

impl<R: Into<LinExpr>> Sub<R> for LinExpr {
    type Output = LinExpr;
    fn sub(mut self, rhs: R) -> LinExpr {
        self -= rhs;
        self
    }
}

impl<R: Into<LinExpr>> Add<R> for Var {
    type Output = LinExpr;
    fn add(self, rhs: R) -> LinExpr {
        LinExpr::from(self) + rhs
    }
}

impl<R: Into<LinExpr>> Sub<R> for Var {
    type Output = LinExpr;
    fn sub(self, rhs: R) -> LinExpr {
        LinExpr::from(self) - rhs
    }
}

impl Add<Var> for f64 {
    type Output = LinExpr;
    fn add(self, rhs: Var) -> LinExpr {
        LinExpr::from(rhs) + self
    }
}

impl Add<LinExpr> for f64 {
    type Output = LinExpr;
    fn add(self, rhs: LinExpr) -> LinExpr {
        rhs + self
    }
}

impl Sub<Var> for f64 {
    type Output = LinExpr;
    fn sub(self, rhs: Var) -> LinExpr {
        LinExpr::from_constant(self) - rhs
    }
}

impl Sub<LinExpr> for f64 {
    type Output = LinExpr;
    fn sub(self, rhs: LinExpr) -> LinExpr {
        LinExpr::from_constant(self) - rhs
    }
}

impl Mul<f64> for LinExpr {
    type Output = LinExpr;
    fn mul(mut self, k: f64) -> LinExpr {
        self *= k;
        self
    }
}

impl Mul<LinExpr> for f64 {
    type Output = LinExpr;
    fn mul(self, e: LinExpr) -> LinExpr {
        e * self
    }
}

impl Mul<f64> for Var {
    type Output = LinExpr;
    fn mul(self, k: f64) -> LinExpr {
        LinExpr {
            terms: vec![(self, k)],
            constant: 0.0,
        }
    }
}

impl Mul<Var> for f64 {
    type Output = LinExpr;
    fn mul(self, v: Var) -> LinExpr {
        v * self
    }
}

impl Div<f64> for LinExpr {
    type Output = LinExpr;
    fn div(self, k: f64) -> LinExpr {
        self * (1.0 / k)
    }
}

impl Div<f64> for Var {
    type Output = LinExpr;
    fn div(self, k: f64) -> LinExpr {
        self * (1.0 / k)
    }
}

impl Neg for LinExpr {
    type Output = LinExpr;
    fn neg(self) -> LinExpr {
        self * -1.0
    }
}

impl Neg for Var {
    type Output = LinExpr;
    fn neg(self) -> LinExpr {
        self * -1.0
    }
}

impl std::iter::Sum<LinExpr> for LinExpr {
    fn sum<I: Iterator<Item = LinExpr>>(iter: I) -> LinExpr {
        let mut total = LinExpr::new();
        for e in iter {
            total += e;
        }
        total
    }
}

impl std::iter::Sum<Var> for LinExpr {
    fn sum<I: Iterator<Item = Var>>(iter: I) -> LinExpr {
        iter.map(|v| (v, 1.0)).collect()
    }
}

impl<'a> std::iter::Sum<&'a Var> for LinExpr {
    fn sum<I: Iterator<Item = &'a Var>>(iter: I) -> LinExpr {
        iter.map(|v| (*v, 1.0)).collect()
    }
}
