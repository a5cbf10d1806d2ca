//! Exact bounds of BBNodes from the enumerated tuples of samples.
//!
//! Q1 over a fixed direction set is `min_d max_i h_i(d)` (`metric.rs`), so
//! with the table `h_i(d)` of every sample and direction, the Q1 of any set
//! of samples costs one pass over the directions, and equals
//! [`WrenchSpace::q1_on`] bit for bit (the same maxima and minima of the
//! same numbers).
//!
//! When the sets of K distinct samples are few enough to list (C(P, K) of
//! them: 161,700 at the paper's P = 100, K = 3), they are sorted by their
//! Q1, best first. The best tuple a BBNode `(X^1, ..., X^K)` holds, the first
//! listed set that can be assigned one sample per finger inside its `X^i`,
//! is then the exact bound of the BBNode: no grasp below it is better, and
//! one reaches it. It is never above the monotone bound
//! `Q(X^1 u ... u X^K)` of Liu et al., and often far below it. A
//! child's best tuple is never listed before its parent's, so each scan
//! starts where the parent's stopped; a scan is also cut short after
//! [`SCAN_BUDGET`] sets, and then bounds by the Q1 of the set it stopped at
//! (every later set is no better).
//!
//! With a [`Tightening`], each listed set's value is the smaller of that Q1
//! and the certified upper bound of its exact Q1 at a loose gap
//! ([`BOUND_Q1_TOLERANCE`]): both are upper bounds of the exact Q1, so the
//! best value a BBNode holds still bounds every tuple in it, and it is far
//! below the fixed-direction value (a median of about a fifth of it is the
//! exact Q1). The search's cuts compare these bounds with the incumbent's
//! certified lower bound.

use std::sync::Arc;

use rayon::prelude::*;

use crate::metric::WrenchSpace;
use crate::object::contact::Contact;
use crate::reach::pair::SampleReach;
use crate::tree::kdtree::KdTree;

/// Sets one scan looks at before it settles for the Q1 of the next one as bound.
pub(super) const SCAN_BUDGET: usize = 4096;

/// The supports `h_i(d)` of every sample over the fixed direction set.
pub(super) struct SupportTable {
    directions: usize,
    /// Sample-major: `values[i * directions + d]`.
    values: Vec<f64>,
}

impl SupportTable {
    pub(super) fn new(
        space: &WrenchSpace,
        contacts: &[Contact],
        dirs: &[crate::math::directions::Wrench],
    ) -> SupportTable {
        let values = contacts
            .iter()
            .flat_map(|c| dirs.iter().map(move |d| space.support(c, d)))
            .collect();
        SupportTable {
            directions: dirs.len(),
            values,
        }
    }

    /// Q1 over the fixed directions of the samples `members` (equal to
    /// [`WrenchSpace::q1_on`] of their contacts).
    pub(super) fn q1(&self, members: &[usize]) -> f64 {
        (0..self.directions)
            .map(|d| {
                members
                    .iter()
                    .map(|&i| self.values[i * self.directions + d])
                    .fold(0.0, f64::max)
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The relative gap of the certified Q1 whose upper bound tightens a
/// listed set's value (only the upper bound is used, so a loose gap costs
/// little and still bounds within a few per cent).
pub(super) const BOUND_Q1_TOLERANCE: f64 = 0.02;

/// What tightens the listed sets' values: the certified upper bound of each
/// set's exact Q1.
pub(super) struct Tightening<'a> {
    pub space: &'a WrenchSpace,
    /// The samples' contacts, by sample index.
    pub contacts: &'a [Contact],
}

impl Tightening<'_> {
    /// The tighter of `search` (the fixed-direction Q1 of `set`) and the
    /// certified upper bound of its exact Q1.
    fn value(&self, set: &[usize], search: f64) -> f64 {
        if search <= 0.0 {
            return search; // a direction of support 0 already bounds it
        }
        let contacts: Vec<Contact> = set.iter().map(|&i| self.contacts[i]).collect();
        let options = crate::metric::Q1Options {
            tolerance: BOUND_Q1_TOLERANCE,
            ..Default::default()
        };
        search.min(self.space.q1_certified(&contacts, &options).upper)
    }
}

/// Every set of K distinct samples with its Q1, best first.
pub(super) struct TupleList {
    k: usize,
    q1: Vec<f64>,
    /// `k` ascending sample indices per set.
    members: Vec<u32>,
    /// Per KD-tree node, its samples as a bit set.
    in_node: Vec<Vec<u64>>,
    /// Only orderings whose every pair of samples the gripper may reach
    /// together count (`PlanOptions::pair_reach`).
    reach: Option<Arc<SampleReach>>,
    /// Sets left out because no ordering of them passes `reach`.
    refused: u64,
}

/// Whether some ordering of `set` (one sample per finger) passes `reach`:
/// depth-first over the fingers, each partial ordering checked.
fn orderable(reach: &SampleReach, set: &[usize], tuple: &mut Vec<usize>) -> bool {
    if tuple.len() == set.len() {
        return true;
    }
    for &sample in set {
        if tuple.contains(&sample) {
            continue;
        }
        tuple.push(sample);
        let done = reach.admits_partial(tuple) && orderable(reach, set, tuple);
        tuple.pop();
        if done {
            return true;
        }
    }
    false
}

/// What a scan found for a BBNode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Scan {
    /// An upper bound on the Q1 of every tuple the BBNode holds: the Q1 of
    /// its best tuple when the scan found it.
    pub bound: f64,
    /// Where the BBNode's children start their scans.
    pub next: usize,
}

/// C(p, k), or `None` past `u64`.
fn binomial(p: usize, k: usize) -> Option<u64> {
    let mut c: u64 = 1;
    for i in 0..k as u64 {
        c = c.checked_mul(p as u64 - i)? / (i + 1);
    }
    Some(c)
}

impl TupleList {
    /// The list over `table`'s samples, or `None` when there are more than
    /// `limit` sets (or fewer samples than fingers). With `reach`, sets
    /// without an ordering that passes it are left out.
    pub(super) fn build(
        table: &SupportTable,
        tree: &KdTree,
        points: usize,
        k: usize,
        limit: u64,
        reach: Option<Arc<SampleReach>>,
        tightening: Option<&Tightening>,
    ) -> Option<TupleList> {
        if k == 0 || points < k || points > u32::MAX as usize {
            return None;
        }
        let count = binomial(points, k)?;
        if count > limit {
            return None;
        }
        // the sets whose smallest sample is `first`, in lexicographic order
        let sets_from = |first: usize| -> Vec<(f64, Vec<u32>)> {
            let mut out = Vec::new();
            let mut set: Vec<usize> = (first..first + k).collect();
            if set[k - 1] >= points {
                return out;
            }
            let mut tuple = Vec::with_capacity(k);
            loop {
                if reach
                    .as_deref()
                    .is_none_or(|r| orderable(r, &set, &mut tuple))
                {
                    let search = table.q1(&set);
                    out.push((
                        tightening.map_or(search, |t| t.value(&set, search)),
                        set.iter().map(|&i| i as u32).collect::<Vec<u32>>(),
                    ));
                }
                // the next combination with the same first sample
                let mut j = k - 1;
                while j > 0 && set[j] == points - k + j {
                    j -= 1;
                }
                if j == 0 {
                    return out;
                }
                set[j] += 1;
                for l in j + 1..k {
                    set[l] = set[l - 1] + 1;
                }
            }
        };
        let mut sets: Vec<(f64, Vec<u32>)> = (0..points)
            .into_par_iter()
            .flat_map_iter(sets_from)
            .collect();
        // best first; ties in lexicographic order, so the list is one for every run
        sets.sort_by(|a, b| b.0.total_cmp(&a.0).then_with(|| a.1.cmp(&b.1)));
        let words = points.div_ceil(64);
        let in_node = tree
            .nodes
            .iter()
            .map(|n| {
                let mut bits = vec![0u64; words];
                for &i in &n.members {
                    bits[i / 64] |= 1 << (i % 64);
                }
                bits
            })
            .collect();
        Some(TupleList {
            k,
            q1: sets.iter().map(|s| s.0).collect(),
            refused: count - sets.len() as u64,
            members: sets.into_iter().flat_map(|s| s.1).collect(),
            in_node,
            reach,
        })
    }

    /// Sets left out by the pairwise reach.
    pub(super) fn refused_sets(&self) -> u64 {
        self.refused
    }

    /// How many sets are listed.
    pub(super) fn len(&self) -> usize {
        self.q1.len()
    }

    /// The samples of the set at `position`, ascending.
    pub(super) fn set(&self, position: usize) -> impl Iterator<Item = usize> + '_ {
        self.members[position * self.k..(position + 1) * self.k]
            .iter()
            .map(|&i| i as usize)
    }

    /// The Q1 of the set at `position`.
    pub(super) fn q1_at(&self, position: usize) -> f64 {
        self.q1[position]
    }

    fn holds(&self, node: usize, sample: usize) -> bool {
        self.in_node[node][sample / 64] >> (sample % 64) & 1 == 1
    }

    /// The orderings of the set at `position` (one sample per finger, in
    /// finger order) that BBNode `nodes` holds; with `cyclic`, only those
    /// whose first finger has the smallest sample.
    pub(super) fn assignments(
        &self,
        position: usize,
        nodes: &[usize],
        cyclic: bool,
    ) -> Vec<Vec<usize>> {
        let set: Vec<usize> = self.set(position).collect();
        let mut found = Vec::new();
        let mut tuple = Vec::with_capacity(self.k);
        self.assign(&set, nodes, cyclic, 0, &mut tuple, &mut found, usize::MAX);
        found
    }

    /// Whether BBNode `nodes` holds some ordering of the set at `position`.
    fn holds_set(&self, position: usize, nodes: &[usize], cyclic: bool) -> bool {
        let set: Vec<usize> = self.set(position).collect();
        let mut found = Vec::new();
        let mut tuple = Vec::with_capacity(self.k);
        self.assign(&set, nodes, cyclic, 0, &mut tuple, &mut found, 1);
        !found.is_empty()
    }

    /// Depth-first over the assignments of `set` to the fingers from
    /// `finger` on, collecting at most `most` complete ones.
    #[allow(clippy::too_many_arguments)]
    fn assign(
        &self,
        set: &[usize],
        nodes: &[usize],
        cyclic: bool,
        finger: usize,
        tuple: &mut Vec<usize>,
        found: &mut Vec<Vec<usize>>,
        most: usize,
    ) {
        if found.len() >= most {
            return;
        }
        if finger == nodes.len() {
            found.push(tuple.clone());
            return;
        }
        for (j, &sample) in set.iter().enumerate() {
            // the cyclic rule: finger 0 takes the smallest sample (set is ascending)
            if cyclic && finger == 0 && j > 0 {
                break;
            }
            if tuple.contains(&sample) || !self.holds(nodes[finger], sample) {
                continue;
            }
            tuple.push(sample);
            if self.reach.as_ref().is_none_or(|r| r.admits_partial(tuple)) {
                self.assign(set, nodes, cyclic, finger + 1, tuple, found, most);
            }
            tuple.pop();
        }
    }

    /// How many tuples (orderings of listed sets) BBNode `nodes` holds with
    /// Q1 above `floor`, scanning from `from`; `most` once it reaches that
    /// or the scan runs past [`SCAN_BUDGET`] sets.
    pub(super) fn count_above(
        &self,
        nodes: &[usize],
        from: usize,
        cyclic: bool,
        floor: f64,
        most: usize,
    ) -> usize {
        let mut count = 0;
        for position in from..self.len() {
            if self.q1[position] <= floor {
                return count;
            }
            if position - from >= SCAN_BUDGET {
                return most;
            }
            count += self.assignments(position, nodes, cyclic).len();
            if count >= most {
                return most;
            }
        }
        count
    }

    /// The best set BBNode `nodes` holds, scanning from `from` (where its
    /// parent's scan stopped). A set with Q1 at most `floor` ends the scan
    /// with that Q1 as bound (the BBNode is cut by the incumbent anyway).
    /// `None`: the BBNode holds no set at all (only tuples that repeat a
    /// sample or, with `cyclic`, that are not canonical).
    pub(super) fn best_in(
        &self,
        nodes: &[usize],
        from: usize,
        cyclic: bool,
        floor: f64,
    ) -> Option<Scan> {
        let end = self.len().min(from.saturating_add(SCAN_BUDGET));
        for position in from..end {
            let q1 = self.q1[position];
            if q1 <= floor || self.holds_set(position, nodes, cyclic) {
                return Some(Scan {
                    bound: q1,
                    next: position,
                });
            }
        }
        (end < self.len()).then(|| Scan {
            bound: self.q1[end],
            next: end,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metric::search_directions;
    use crate::object::sampling::{sample_surface, SampleOptions};

    fn setup(
        points: usize,
    ) -> (
        SupportTable,
        KdTree,
        Vec<Contact>,
        WrenchSpace,
        Vec<crate::math::directions::Wrench>,
    ) {
        let object = crate::object::catalogue::embedded(1.0).unwrap();
        let samples = sample_surface(
            &object,
            &SampleOptions {
                points,
                seed: 3,
                ..Default::default()
            },
        )
        .unwrap();
        let contacts = samples.contacts();
        let space = WrenchSpace::new(object.centroid, object.r_max, 0.7).unwrap();
        let dirs = search_directions(64);
        let table = SupportTable::new(&space, &contacts, &dirs);
        (table, KdTree::build(&samples.points), contacts, space, dirs)
    }

    #[test]
    fn the_table_gives_the_metric_bit_for_bit() {
        let (table, _, contacts, space, dirs) = setup(9);
        for set in [
            vec![0, 1, 2],
            vec![2, 5, 8],
            vec![0, 1, 2, 3, 4, 5, 6, 7, 8],
        ] {
            let c: Vec<Contact> = set.iter().map(|&i| contacts[i]).collect();
            assert_eq!(table.q1(&set).to_bits(), space.q1_on(&c, &dirs).to_bits());
        }
    }

    #[test]
    fn the_list_holds_every_set_once_best_first() {
        let (table, tree, _, _, _) = setup(9);
        let list = TupleList::build(&table, &tree, 9, 3, 1000, None, None).unwrap();
        assert_eq!(list.len(), 84);
        let mut seen: Vec<Vec<usize>> = (0..list.len()).map(|p| list.set(p).collect()).collect();
        assert!((1..list.len()).all(|p| list.q1_at(p - 1) >= list.q1_at(p)));
        for (p, s) in seen.iter().enumerate() {
            assert!(s.windows(2).all(|w| w[0] < w[1]));
            assert_eq!(list.q1_at(p), table.q1(s));
        }
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), 84);
        assert!(TupleList::build(&table, &tree, 9, 3, 83, None, None).is_none());
    }

    #[test]
    fn a_scan_finds_the_best_tuple_a_bbnode_holds() {
        let (table, tree, _, _, _) = setup(10);
        let list = TupleList::build(&table, &tree, 10, 3, 1000, None, None).unwrap();
        scans_match_brute_force(&table, &tree, &list, None);
    }

    /// With the Barrett hand's pairwise reach, sets without an ordering it
    /// admits leave the list, and scans count only admitted tuples.
    #[test]
    fn with_the_pair_reach_a_scan_finds_the_best_admitted_tuple() {
        let (table, tree, contacts, _, _) = setup(10);
        let hand = crate::hand::gripper::Gripper::builtin("barrett").unwrap();
        let options = crate::reach::pair::ReachOptions {
            cells: 1 << 15,
            ..Default::default()
        };
        let reach = Arc::new(
            crate::reach::pair::PairReach::new(&hand, 0.05, &options)
                .unwrap()
                .over(&contacts),
        );
        let list = TupleList::build(&table, &tree, 10, 3, 1000, Some(reach.clone()), None).unwrap();
        assert_eq!(list.len() as u64 + list.refused_sets(), 120);
        let ordered = |admitted: bool| {
            let all =
                (0..10).flat_map(|i| (0..10).flat_map(move |j| (0..10).map(move |k| [i, j, k])));
            all.filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
                .filter(|t| reach.admits(t) == admitted)
                .count()
        };
        assert!(
            ordered(true) > 0 && ordered(false) > 0,
            "the reach refuses some tuples, not all"
        );
        for p in 0..list.len() {
            let set: Vec<usize> = list.set(p).collect();
            assert!(
                !list.assignments(p, &[0, 0, 0], false).is_empty(),
                "{set:?}"
            );
        }
        scans_match_brute_force(&table, &tree, &list, Some(&reach));
    }

    fn scans_match_brute_force(
        table: &SupportTable,
        tree: &KdTree,
        list: &TupleList,
        reach: Option<&SampleReach>,
    ) {
        // BBNodes of every combination of KD nodes of depth at most 2
        let shallow: Vec<usize> = (0..tree.nodes.len())
            .filter(|&n| tree.nodes[n].depth <= 2)
            .collect();
        for &a in &shallow {
            for &b in &shallow {
                for &c in &shallow {
                    let nodes = [a, b, c];
                    for cyclic in [false, true] {
                        // brute force over the tuples the BBNode holds
                        let mut best: Option<f64> = None;
                        let mut above_median = 0;
                        let median = list.q1_at(list.len() / 2);
                        for &i in &tree.nodes[a].members {
                            for &j in &tree.nodes[b].members {
                                for &k in &tree.nodes[c].members {
                                    if i == j || j == k || i == k || (cyclic && (i > j || i > k)) {
                                        continue;
                                    }
                                    if reach.is_some_and(|r| !r.admits(&[i, j, k])) {
                                        continue;
                                    }
                                    let q = table.q1(&[i, j, k]);
                                    best = Some(best.map_or(q, |b: f64| b.max(q)));
                                    above_median += usize::from(q > median);
                                }
                            }
                        }
                        let scan = list.best_in(&nodes, 0, cyclic, f64::NEG_INFINITY);
                        assert_eq!(scan.map(|s| s.bound), best, "{nodes:?} cyclic {cyclic}");
                        let from = scan.map_or(0, |s| s.next);
                        assert_eq!(
                            list.count_above(&nodes, from, cyclic, median, usize::MAX),
                            above_median
                        );
                        assert_eq!(
                            list.count_above(&nodes, from, cyclic, median, 2),
                            above_median.min(2)
                        );
                        // a floor above the best ends the scan at once, below the floor
                        if let Some(b) = best {
                            let cut = list.best_in(&nodes, 0, cyclic, b + 1e-9).unwrap();
                            assert!(cut.bound <= b + 1e-9);
                        }
                        if let Some(s) = scan {
                            let held = list.assignments(s.next, &nodes, cyclic);
                            assert!(!held.is_empty());
                            for t in held {
                                assert!(reach.is_none_or(|r| r.admits(&t)));
                                assert!(t
                                    .iter()
                                    .zip(&nodes)
                                    .all(|(&i, &n)| tree.nodes[n].members.contains(&i)));
                            }
                        }
                    }
                }
            }
        }
    }
}
