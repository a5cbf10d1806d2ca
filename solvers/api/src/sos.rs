//! Special ordered sets on columns, for backends that branch on them
//! natively (Beale and Tomlin 1970): an SOS1 lets at most one of its members
//! be nonzero, an SOS2 at most two, and those adjacent in the set's order.
//! Natively branched sets need no bounds on their members, which is what
//! a binary encoding cannot do without.

use serde::{Deserialize, Serialize};

/// SOS1 or SOS2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SosKind {
    /// At most one member nonzero.
    One,
    /// At most two members nonzero, and those consecutive.
    Two,
}

/// The sum of `|values|` outside the window of `width` consecutive values
/// with the largest sum of `|values|`: how far an ordered set is from
/// letting only `width` neighbours be nonzero (0 when it does; NaN in, NaN out).
///
/// ```
/// assert_eq!(mixcone_api::window_excess(&[1.0, 0.0, -2.0, 0.5], 2), 1.0);
/// assert!(mixcone_api::window_excess(&[1.0, f64::NAN], 1).is_nan());
/// ```
pub fn window_excess(values: &[f64], width: usize) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let total: f64 = values.iter().map(|v| v.abs()).sum();
    if total.is_nan() {
        return f64::NAN;
    }
    let best = values
        .windows(width.clamp(1, values.len()))
        .map(|w| w.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    (total - best).max(0.0)
}

/// One special ordered set: its kind and its columns in the set's order.
///
/// ```
/// use mixcone_api::{SosKind, SosSet};
/// let s = SosSet { kind: SosKind::Two, columns: vec![0, 1, 2] };
/// assert_eq!(s.violation(&[0.5, 0.5, 0.0]), 0.0);
/// assert_eq!(s.violation(&[0.5, 0.0, 0.25]), 0.25);
/// ```
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SosSet {
    /// SOS1 or SOS2.
    pub kind: SosKind,
    /// The member columns, in the set's order.
    pub columns: Vec<usize>,
}

/// A branching of one set: `left` and `right` are the positions (into
/// [`SosSet::columns`]) each child fixes to zero. Every point of the set lies
/// in one of the children.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SosSplit {
    /// Positions the first child fixes to zero.
    pub left: Vec<usize>,
    /// Positions the second child fixes to zero.
    pub right: Vec<usize>,
}

impl SosSet {
    /// How many consecutive members may be nonzero: 1 or 2.
    pub fn width(&self) -> usize {
        match self.kind {
            SosKind::One => 1,
            SosKind::Two => 2,
        }
    }

    /// The start of the window of [`width`](Self::width) consecutive
    /// positions that holds the largest sum of `|x|` (the first on ties).
    pub fn best_window(&self, x: &[f64]) -> usize {
        let width = self.width().min(self.columns.len());
        let mass = |start: usize| -> f64 {
            self.columns[start..start + width]
                .iter()
                .map(|&j| x[j].abs())
                .sum()
        };
        (0..=self.columns.len() - width)
            .fold((0, f64::NEG_INFINITY), |(best, m), s| {
                let ms = mass(s);
                if ms > m {
                    (s, ms)
                } else {
                    (best, m)
                }
            })
            .0
    }

    /// The positions outside the best window of `x`: the members a point
    /// of the set must have at zero, given the pattern `x` leans to.
    pub fn outside_best_window(&self, x: &[f64]) -> Vec<usize> {
        let start = self.best_window(x);
        let width = self.width();
        (0..self.columns.len())
            .filter(|&p| p < start || p >= start + width)
            .collect()
    }

    /// The sum of `|x|` over the members outside the best window: 0 exactly
    /// when `x` satisfies the set.
    pub fn violation(&self, x: &[f64]) -> f64 {
        let values: Vec<f64> = self.columns.iter().map(|&j| x[j]).collect();
        window_excess(&values, self.width())
    }

    /// The largest `|x|` over the members, the size the violation is relative to.
    pub fn magnitude(&self, x: &[f64]) -> f64 {
        self.columns.iter().fold(0.0f64, |m, &j| m.max(x[j].abs()))
    }

    /// Whether the box `[lower, upper]` leaves nonzero only members that
    /// fit one window: then every point of the box satisfies the set.
    pub fn is_settled_by(&self, lower: &[f64], upper: &[f64]) -> bool {
        match self.open_span(lower, upper) {
            Some((first, last)) => last - first < self.width(),
            None => true,
        }
    }

    /// Fixes to zero the members that the box's members kept away from zero
    /// exclude (the others of an SOS1; those beyond the neighbours of an
    /// SOS2's). Returns `None` when the box leaves no point of the set (two
    /// members kept away from zero that no window holds), else whether a
    /// bound changed.
    ///
    /// ```
    /// use mixcone_api::{SosKind, SosSet};
    /// let s = SosSet { kind: SosKind::Two, columns: vec![0, 1, 2, 3] };
    /// let (mut lower, mut upper) = (vec![0.0, 0.5, 0.0, 0.0], vec![1.0; 4]);
    /// assert_eq!(s.propagate(&mut lower, &mut upper), Some(true));
    /// assert_eq!(upper, vec![1.0, 1.0, 1.0, 0.0]);
    /// ```
    pub fn propagate(&self, lower: &mut [f64], upper: &mut [f64]) -> Option<bool> {
        let away = |p: &usize| {
            let j = self.columns[*p];
            lower[j] > 0.0 || upper[j] < 0.0
        };
        let forced: Vec<usize> = (0..self.columns.len()).filter(away).collect();
        let (Some(&first), Some(&last)) = (forced.first(), forced.last()) else {
            return Some(false);
        };
        if last - first >= self.width() {
            return None;
        }
        // the window may reach past a single forced member on either side
        let slack = self.width() - 1 - (last - first);
        let keep = first.saturating_sub(slack)..=last + slack;
        let mut changed = false;
        for (p, &j) in self.columns.iter().enumerate() {
            if !keep.contains(&p) && (lower[j] != 0.0 || upper[j] != 0.0) {
                if lower[j] > 0.0 || upper[j] < 0.0 {
                    return None;
                }
                (lower[j], upper[j]) = (0.0, 0.0);
                changed = true;
            }
        }
        Some(changed)
    }

    /// The first and last positions the box leaves free to be nonzero.
    fn open_span(&self, lower: &[f64], upper: &[f64]) -> Option<(usize, usize)> {
        let open = |p: &usize| {
            let j = self.columns[*p];
            !(lower[j] == 0.0 && upper[j] == 0.0)
        };
        let mut positions = (0..self.columns.len()).filter(open);
        let first = positions.next()?;
        let last = positions.next_back().unwrap_or(first);
        Some((first, last))
    }

    /// A branching that separates `x` when `x` violates the set by more
    /// than `tolerance` (members with `|x| <= tolerance` count as zero):
    /// the split falls where the cumulative `|x|` of the nonzero members
    /// passes half, so both children cut off part of `x`.
    pub fn split_at(&self, x: &[f64], tolerance: f64) -> Option<SosSplit> {
        let nonzero: Vec<usize> = (0..self.columns.len())
            .filter(|&p| x[self.columns[p]].abs() > tolerance)
            .collect();
        let (&first, &last) = (nonzero.first()?, nonzero.last()?);
        if last - first < self.width() {
            return None;
        }
        let total: f64 = nonzero.iter().map(|&p| x[self.columns[p]].abs()).sum();
        let mut running = 0.0;
        let mut pivot = first;
        for p in first..last {
            running += x[self.columns[p]].abs();
            pivot = p;
            if running >= total / 2.0 {
                break;
            }
        }
        Some(self.split_after(pivot.clamp(first, last - 1), first, last))
    }

    /// A branching of a set the box leaves unsettled, at the middle of the
    /// positions it leaves free; `None` when the box settles the set.
    pub fn split_open(&self, lower: &[f64], upper: &[f64]) -> Option<SosSplit> {
        let (first, last) = self.open_span(lower, upper)?;
        if last - first < self.width() {
            return None;
        }
        Some(self.split_after((first + last - 1) / 2, first, last))
    }

    /// The children around `pivot`, with `first < last` the outer nonzero
    /// positions (`first <= pivot < last`): SOS1 zeroes the positions after
    /// `pivot` in one child and those up to it in the other; SOS2 keeps one
    /// position in both (`pivot` or, when that would leave `first` free in
    /// both, `pivot + 1`).
    fn split_after(&self, pivot: usize, first: usize, last: usize) -> SosSplit {
        let n = self.columns.len();
        match self.kind {
            SosKind::One => SosSplit {
                left: (pivot + 1..n).collect(),
                right: (0..=pivot).collect(),
            },
            SosKind::Two => {
                let shared = pivot.max(first + 1).min(last - 1);
                SosSplit {
                    left: (shared + 1..n).collect(),
                    right: (0..shared).collect(),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(kind: SosKind, n: usize) -> SosSet {
        SosSet {
            kind,
            columns: (0..n).collect(),
        }
    }

    #[test]
    fn a_satisfied_point_has_no_split() {
        let s = set(SosKind::Two, 4);
        assert_eq!(s.split_at(&[0.0, 0.3, 0.7, 0.0], 1e-9), None);
        let s1 = set(SosKind::One, 4);
        assert_eq!(s1.split_at(&[0.0, 0.0, -5.0, 0.0], 1e-9), None);
    }

    #[test]
    fn every_split_cuts_the_point_off_in_both_children() {
        for kind in [SosKind::One, SosKind::Two] {
            let s = set(kind, 6);
            let x = [0.2, 0.0, 0.0, 0.3, 0.0, 0.5];
            let split = s.split_at(&x, 1e-9).unwrap();
            for zeroed in [&split.left, &split.right] {
                assert!(zeroed.iter().any(|&p| x[p] != 0.0), "{kind:?}: {split:?}");
            }
        }
    }

    #[test]
    fn the_children_cover_every_point_of_the_set() {
        for kind in [SosKind::One, SosKind::Two] {
            let s = set(kind, 5);
            let split = s.split_at(&[1.0, 0.0, 0.0, 0.0, 1.0], 1e-9).unwrap();
            // every admissible support lies in a child
            for start in 0..=5 - s.width() {
                let support: Vec<usize> = (start..start + s.width()).collect();
                let fits = |zeroed: &Vec<usize>| support.iter().all(|p| !zeroed.contains(p));
                assert!(
                    fits(&split.left) || fits(&split.right),
                    "{kind:?} {support:?}"
                );
            }
        }
    }

    #[test]
    fn a_box_settles_a_set_when_the_free_members_fit_a_window() {
        let s = set(SosKind::Two, 4);
        let upper = [0.0, 1.0, 1.0, 0.0];
        let lower = [0.0, -1.0, 0.0, 0.0];
        assert!(s.is_settled_by(&lower, &upper));
        assert!(!s.is_settled_by(&[0.0; 4], &[1.0; 4]));
        assert!(s.split_open(&lower, &upper).is_none());
        assert!(s.split_open(&[0.0; 4], &[1.0; 4]).is_some());
    }
}
