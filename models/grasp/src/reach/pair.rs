//! Pairwise reach of the fingertips: a necessary condition of the exact
//! kinematics for a tuple of contacts, cheap enough to test every tuple a
//! plan lists.
//!
//! A rigid motion `(R, t)` that puts contact `(p_a, n_a)` on fingertip `i`
//! and `(p_b, n_b)` on fingertip `j` (`tip = R p + t`, the tip normal `m`
//! within the normal threshold of `R n`: `||m - R n||^2 <= eps`, an angle of
//! at most `theta = acos(1 - eps / 2)`) keeps four numbers of the pair that
//! no motion changes:
//!
//! - the distance `|p_b - p_a|`, equal to the tips' distance;
//! - the angle between `n_a` and `n_b`, within `2 theta` of the angle
//!   between the tip normals;
//! - the angle of `n_a` to `p_b - p_a`, within `theta` of the angle of `m_i`
//!   to `tip_j - tip_i`, and the same from `b`'s side.
//!
//! [`PairReach`] holds, per pair of fingers, every value of these four the
//! gripper can take over its joint ranges: a bitmap over binned
//! (distance, angle, angle, angle). It is built over a grid of the joints
//! the two fingers depend on; a cell's forward kinematics at its centre
//! stands for the whole cell widened by a Lipschitz bound (a joint turning
//! by `dq` moves a point at distance `r` from its axis by at most `r dq` and
//! turns a normal by `dq`; the pivot-to-tip distances are bounded by the
//! chain's link lengths, as in [`Gripper::tip_reach`]). The bitmap is then
//! dilated by the normal threshold. So every configuration of the exact
//! kinematics is covered: a tuple the table refuses has no exact answer,
//! and the planner skips its MICP. What it does refuse beyond that are
//! answers of the MICP's relaxation that no exact configuration realises
//! (a grid of `N` cells per axis puts tip points and rotations in convex
//! hulls of grid corners).
//!
//! [`SampleReach`] evaluates the table once per ordered pair of a plan's
//! samples and finger pair, so a tuple costs `K (K - 1) / 2` bit reads.

use std::f64::consts::PI;
use std::sync::{Arc, Mutex};

use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

use crate::error::GraspError;
use crate::hand::gripper::{Gripper, JointKind};
use crate::object::contact::Contact;

/// How finely [`PairReach`] covers the joints and bins the four numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct ReachOptions {
    /// Joint grid cells per pair of fingers (spread evenly over the joints
    /// the pair depends on; default [`DEFAULT_REACH_CELLS`]). Finer cells
    /// widen less: on the Barrett hand, 2^23 cells refuse about 30 times
    /// more of the best tuples of a prism than 2^20, built in about 5 s.
    pub cells: usize,
    /// Width of a distance bin in metres (default 3 mm).
    pub distance_bin: f64,
    /// Bins of `[0, pi]` per angle (default 32).
    pub angle_bins: usize,
    /// Position slack of an exact answer in metres (default 1e-4, ten times
    /// the local solve's tolerance).
    pub position_slack: f64,
    /// Most joints a pair of fingers may depend on to be tabled (default 4:
    /// 32 cells per joint at the default cells). A pair over more joints
    /// (two fingers of the 3-finger gripper: six) admits everything, since
    /// a grid within the budget would be too coarse to refuse anything.
    pub max_joints: usize,
    /// Cells of each dof that moves several fingers (the Barrett spread)
    /// over which the tables are kept apart (default 16; at most 16 in
    /// all): a tuple passes only if one such cell admits all its pairs, so
    /// the pairs must agree on that dof.
    pub shared_cells: usize,
}

impl Default for ReachOptions {
    fn default() -> Self {
        ReachOptions {
            cells: DEFAULT_REACH_CELLS,
            distance_bin: 0.003,
            angle_bins: 32,
            position_slack: 1e-4,
            max_joints: 4,
            shared_cells: 16,
        }
    }
}

/// The default of [`ReachOptions::cells`].
pub const DEFAULT_REACH_CELLS: usize = 1 << 23;

/// Most cells of the shared dofs together (a tuple's cells are a `u16` mask).
const MAX_SPLITS: usize = 16;

/// The four rigid-motion invariants of two contacts: distance, angle
/// between the normals, angle of each normal to the line towards the other.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Invariants {
    pub(crate) distance: f64,
    pub(crate) normals: f64,
    pub(crate) first: f64,
    pub(crate) second: f64,
}

/// The angle between two vectors (0 when one is zero).
pub(crate) fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let n = a.norm() * b.norm();
    if n <= 0.0 {
        return 0.0;
    }
    (a.dot(b) / n).clamp(-1.0, 1.0).acos()
}

impl Invariants {
    pub(crate) fn of(
        pa: &Point3<f64>,
        na: &Vector3<f64>,
        pb: &Point3<f64>,
        nb: &Vector3<f64>,
    ) -> Self {
        let v = pb - pa;
        Invariants {
            distance: v.norm(),
            normals: angle(na, nb),
            first: angle(na, &v),
            second: angle(nb, &(-v)),
        }
    }
}

/// The reachable invariants of one pair of fingers `(i, j)`, `i < j`.
#[derive(Clone, Debug)]
struct PairTable {
    distance_bins: usize,
    /// Packed bits over (shared cell, distance, normals, first, second),
    /// last fastest.
    bits: Vec<u64>,
}

/// Per pair of fingers, what the four invariants of two fingertip contacts
/// can be over the joint ranges, apart per cell of the dofs several fingers
/// share (module doc).
///
/// ```
/// use mixcone_grasp::reach::pair::{PairReach, ReachOptions};
/// use mixcone_grasp::{Contact, Gripper};
/// use nalgebra::{Point3, Vector3};
/// let hand = Gripper::builtin("barrett").unwrap();
/// let options = ReachOptions { cells: 1 << 12, ..Default::default() };
/// let reach = PairReach::new(&hand, 0.05, &options).unwrap();
/// // the gripper's own fingertips at a configuration pass
/// let k = hand.forward(&hand.mid()).unwrap();
/// let tips: Vec<Contact> = k.tip_points.iter().zip(&k.tip_normals)
///     .map(|(p, n)| Contact { point: *p, inward_normal: *n }).collect();
/// assert!(reach.admits(&tips));
/// // two contacts a metre apart do not
/// let far = Contact { point: Point3::new(1.0, 0.0, 0.0), inward_normal: Vector3::x() };
/// assert!(!reach.admits_pair(0, 1, &tips[0], &far));
/// ```
#[derive(Clone, Debug)]
pub struct PairReach {
    fingers: usize,
    /// `(i, j)` with `i < j`, in order; `None`: not tabled (admits everything).
    tables: Vec<Option<PairTable>>,
    distance_bin: f64,
    angle_bins: usize,
    /// Cells of the shared dofs together (1 without shared dofs).
    splits: usize,
}

/// Built tables by gripper, eps and options (a plan and a batch of plans build one).
type Cache = Mutex<Vec<(Gripper, u64, ReachOptions, Arc<PairReach>)>>;
static CACHE: Cache = Mutex::new(Vec::new());
const CACHE_SIZE: usize = 8;

/// The shared dofs of a gripper (each moves more than one finger), and how
/// many cells each is split into.
fn shared_dofs(gripper: &Gripper, options: &ReachOptions) -> (Vec<usize>, usize) {
    let k = gripper.fingertips.len();
    let mut moved = vec![0usize; gripper.dofs.len()];
    for f in 0..k {
        for d in gripper.finger_dofs(f) {
            moved[d] += 1;
        }
    }
    let shared: Vec<usize> = (0..moved.len()).filter(|&d| moved[d] > 1).collect();
    if shared.is_empty() {
        return (shared, 1);
    }
    let mut cells = options.shared_cells.max(1);
    while cells > 1 && cells.pow(shared.len() as u32) > MAX_SPLITS {
        cells -= 1;
    }
    (shared, cells)
}

impl PairReach {
    /// The table of `gripper` at normal threshold `eps` (squared chord).
    pub fn new(gripper: &Gripper, eps: f64, options: &ReachOptions) -> Result<Self, GraspError> {
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(GraspError::input(
                "eps",
                format!("must be at least 0, got {eps}"),
            ));
        }
        if !(options.distance_bin.is_finite() && options.distance_bin > 0.0) {
            return Err(GraspError::input(
                "reach.distance_bin",
                format!("must be positive, got {}", options.distance_bin),
            ));
        }
        for (what, count) in [
            ("reach.angle_bins", options.angle_bins),
            ("reach.cells", options.cells),
        ] {
            if count == 0 {
                return Err(GraspError::input(what, "must be at least 1, got 0"));
            }
        }
        if !(options.position_slack.is_finite() && options.position_slack >= 0.0) {
            return Err(GraspError::input(
                "reach.position_slack",
                format!("must be at least 0, got {}", options.position_slack),
            ));
        }
        let k = gripper.fingertips.len();
        let theta = (1.0 - eps / 2.0).clamp(-1.0, 1.0).acos();
        let (shared, shared_cells) = shared_dofs(gripper, options);
        let pairs: Vec<(usize, usize)> = (0..k)
            .flat_map(|i| (i + 1..k).map(move |j| (i, j)))
            .collect();
        let layout = Layout {
            theta,
            shared: &shared,
            shared_cells,
        };
        let tables = pairs
            .par_iter()
            .map(|&(i, j)| build_pair(gripper, i, j, &layout, options))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PairReach {
            fingers: k,
            tables,
            distance_bin: options.distance_bin,
            angle_bins: options.angle_bins,
            splits: shared_cells.pow(shared.len() as u32),
        })
    }

    /// [`PairReach::new`] with the default options but `cells`, built once
    /// per gripper, eps and cells in a process (a small cache).
    pub fn shared(gripper: &Gripper, eps: f64, cells: usize) -> Result<Arc<Self>, GraspError> {
        let options = ReachOptions {
            cells,
            ..Default::default()
        };
        let key = eps.to_bits();
        // held while building: a second caller waits for the same table
        let mut cache = CACHE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(hit) = cache
            .iter()
            .find(|(g, e, o, _)| *e == key && *o == options && g == gripper)
        {
            return Ok(hit.3.clone());
        }
        let built = Arc::new(PairReach::new(gripper, eps, &options)?);
        if cache.len() >= CACHE_SIZE {
            cache.remove(0);
        }
        cache.push((gripper.clone(), key, options, built.clone()));
        Ok(built)
    }

    /// The number of fingers.
    pub fn fingers(&self) -> usize {
        self.fingers
    }

    /// Whether any pair of fingers is tabled (otherwise everything passes).
    pub fn refuses_anything(&self) -> bool {
        self.tables.iter().any(Option::is_some)
    }

    fn every_cell(&self) -> u16 {
        (((1u32 << self.splits) - 1) & 0xffff) as u16
    }

    /// The cells of the shared dofs in which contact `a` on finger `i` and
    /// `b` on finger `j` may be reached together, as bits (0: nowhere).
    fn cells_of(&self, i: usize, j: usize, a: &Contact, b: &Contact) -> u16 {
        if i == j || i >= self.fingers || j >= self.fingers {
            return 0;
        }
        let (i, j, a, b) = if i < j { (i, j, a, b) } else { (j, i, b, a) };
        let x = Invariants::of(&a.point, &a.inward_normal, &b.point, &b.inward_normal);
        let Some(table) = &self.tables[pair_index(self.fingers, i, j)] else {
            return self.every_cell();
        };
        let d = (x.distance / self.distance_bin).floor();
        if !d.is_finite() || d >= table.distance_bins as f64 {
            return 0;
        }
        if x.distance <= 0.0 {
            // the two angles to the line are undefined; nothing to refuse on
            return self.every_cell();
        }
        let n = self.angle_bins;
        let [a, b, c] = [x.normals, x.first, x.second].map(|v| angle_bin(v, n));
        let layer = table.distance_bins * n * n * n;
        let at = (((d as usize) * n + a) * n + b) * n + c;
        (0..self.splits)
            .filter(|s| {
                let bit = s * layer + at;
                table.bits[bit / 64] >> (bit % 64) & 1 == 1
            })
            .fold(0u16, |m, s| m | 1 << s)
    }

    /// Whether contact `a` on finger `i` and `b` on finger `j` (`i != j`)
    /// may be reached together.
    pub fn admits_pair(&self, i: usize, j: usize, a: &Contact, b: &Contact) -> bool {
        self.cells_of(i, j, a, b) != 0
    }

    /// Whether all pairs of `contacts` (one per finger, finger order) may
    /// be reached together, in one cell of the shared dofs.
    pub fn admits(&self, contacts: &[Contact]) -> bool {
        contacts.len() == self.fingers && {
            let mut cells = self.every_cell();
            for i in 0..self.fingers {
                for j in i + 1..self.fingers {
                    cells &= self.cells_of(i, j, &contacts[i], &contacts[j]);
                }
            }
            cells != 0
        }
    }

    /// The table evaluated on every ordered pair of `contacts` (a plan's samples).
    pub fn over(&self, contacts: &[Contact]) -> SampleReach {
        let p = contacts.len();
        let mut cells = Vec::new();
        for i in 0..self.fingers {
            for j in i + 1..self.fingers {
                let pair: Vec<u16> = (0..p * p)
                    .into_par_iter()
                    .map(|at| {
                        let (a, b) = (at / p, at % p);
                        if a == b {
                            0
                        } else {
                            self.cells_of(i, j, &contacts[a], &contacts[b])
                        }
                    })
                    .collect();
                cells.push(pair);
            }
        }
        SampleReach {
            fingers: self.fingers,
            points: p,
            every: self.every_cell(),
            cells,
        }
    }
}

/// Where pair `(i, j)`, `i < j`, of `fingers` sits when pairs are listed row by row.
fn pair_index(fingers: usize, i: usize, j: usize) -> usize {
    debug_assert!(i < j && j < fingers);
    let before: usize = (0..i).map(|r| fingers - 1 - r).sum();
    before + j - i - 1
}

fn angle_bin(a: f64, bins: usize) -> usize {
    ((a / PI * bins as f64).floor().max(0.0) as usize).min(bins - 1)
}

/// [`PairReach`] on every ordered pair of a plan's samples.
#[derive(Clone, Debug)]
pub struct SampleReach {
    fingers: usize,
    points: usize,
    every: u16,
    /// Per finger pair `(i < j)`: at `a P + b` the shared cells where
    /// sample `a` on `i` and `b` on `j` may be reached together.
    cells: Vec<Vec<u16>>,
}

impl SampleReach {
    fn cells_of(&self, i: usize, j: usize, a: usize, b: usize) -> u16 {
        if i == j || i >= self.fingers || j >= self.fingers {
            return 0;
        }
        if a >= self.points || b >= self.points {
            return 0;
        }
        let (i, j, a, b) = if i < j { (i, j, a, b) } else { (j, i, b, a) };
        self.cells[pair_index(self.fingers, i, j)][a * self.points + b]
    }

    /// Whether sample `a` on finger `i` and `b` on finger `j` may be reached together.
    pub fn admits_pair(&self, i: usize, j: usize, a: usize, b: usize) -> bool {
        self.cells_of(i, j, a, b) != 0
    }

    /// Whether the samples of `tuple` (the first `tuple.len()` fingers, in
    /// finger order) may be reached together, in one cell of the shared
    /// dofs; a partial tuple passes when its pairs do.
    pub fn admits_partial(&self, tuple: &[usize]) -> bool {
        let mut cells = self.every;
        for i in 0..tuple.len() {
            for j in i + 1..tuple.len() {
                cells &= self.cells_of(i, j, tuple[i], tuple[j]);
            }
        }
        tuple.len() <= self.fingers && cells != 0
    }

    /// Whether the samples of `tuple` (one per finger, finger order) may be
    /// reached together.
    pub fn admits(&self, tuple: &[usize]) -> bool {
        tuple.len() == self.fingers && self.admits_partial(tuple)
    }
}

/// Per dof, how far a finger's tip can move and its normal turn per radian
/// (per metre for a sliding joint) of that dof (the Lipschitz bounds of the
/// module doc).
pub(crate) fn lipschitz(gripper: &Gripper, f: usize) -> (Vec<f64>, Vec<f64>) {
    let dofs = gripper.dofs.len();
    let (mut position, mut normal) = (vec![0.0; dofs], vec![0.0; dofs]);
    for (l, pivot) in pivots(gripper, f) {
        let joint = &gripper.links[l].joint;
        if let Some(k) = gripper.link_dofs()[l] {
            match joint.kind {
                JointKind::Revolute => {
                    position[k] += joint.multiplier.abs() * pivot;
                    normal[k] += joint.multiplier.abs();
                }
                JointKind::Prismatic => position[k] += joint.multiplier.abs(),
            }
        }
    }
    (position, normal)
}

/// Each link of finger `f`'s chain, from the fingertip's link towards the
/// palm, with an upper bound on the distance of its joint's pivot from the
/// fingertip's contact point over every configuration (the translations
/// after it and the slides, by the triangle inequality).
pub(crate) fn pivots(gripper: &Gripper, f: usize) -> Vec<(usize, f64)> {
    let mut below = Vector3::from(gripper.fingertips[f].point).norm();
    let mut out = Vec::new();
    for &l in &gripper.finger_chain(f) {
        let joint = &gripper.links[l].joint;
        let pivot = Vector3::from(joint.after.translation).norm() + below + gripper.slide_reach(l);
        out.push((l, pivot));
        below = pivot + Vector3::from(joint.origin.translation).norm();
    }
    out
}

/// The cell centre `m` of `count` cells over `(lo, hi)`.
fn centre(lo: f64, hi: f64, m: usize, count: usize) -> f64 {
    lo + (m as f64 + 0.5) * (hi - lo) / count as f64
}

/// A fingertip's point and unit normal.
type Tip = (Point3<f64>, Vector3<f64>);

/// One finger's tip (point, normal) at the centre of every cell of its own
/// dofs' grid, `dofs` ascending with `counts[k]` cells each, last dof fastest.
fn finger_grid(
    gripper: &Gripper,
    f: usize,
    dofs: &[usize],
    counts: &[usize],
) -> Result<Vec<Tip>, GraspError> {
    let limits = gripper.limits();
    let mut q = gripper.mid();
    let total: usize = dofs.iter().map(|&k| counts[k]).product();
    let mut out = Vec::with_capacity(total);
    for cell in 0..total {
        let mut rest = cell;
        for &k in dofs.iter().rev() {
            let m = rest % counts[k];
            rest /= counts[k];
            q[k] = centre(limits[k].0, limits[k].1, m, counts[k]);
        }
        let kin = gripper.forward(&q)?;
        out.push((kin.tip_points[f], kin.tip_normals[f]));
    }
    Ok(out)
}

/// What every pair's table shares: the normal threshold's angle and the
/// split over the shared dofs.
struct Layout<'a> {
    theta: f64,
    shared: &'a [usize],
    shared_cells: usize,
}

/// The table of fingers `i < j` (`None`: over more than `max_joints` joints).
fn build_pair(
    gripper: &Gripper,
    i: usize,
    j: usize,
    layout: &Layout<'_>,
    options: &ReachOptions,
) -> Result<Option<PairTable>, GraspError> {
    let (di, dj) = (gripper.finger_dofs(i), gripper.finger_dofs(j));
    let mut union: Vec<usize> = di.iter().chain(&dj).copied().collect();
    union.sort_unstable();
    union.dedup();
    if union.len() > options.max_joints {
        return Ok(None);
    }
    let sc = layout.shared_cells;
    let base = if union.is_empty() {
        1
    } else {
        ((options.cells as f64)
            .powf(1.0 / union.len() as f64)
            .floor() as usize)
            .max(1)
    };
    // a shared dof's cells nest in its split cells: a multiple of them
    let mut counts = vec![1usize; gripper.dofs.len()];
    for &k in &union {
        counts[k] = if layout.shared.contains(&k) {
            (base / sc).max(1) * sc
        } else {
            base
        };
    }
    let grid_i = finger_grid(gripper, i, &di, &counts)?;
    let grid_j = finger_grid(gripper, j, &dj, &counts)?;
    // a cell's half widths bound how far each tip moves and turns in it
    let limits = gripper.limits();
    let half = |k: usize| 0.5 * (limits[k].1 - limits[k].0) / counts[k] as f64;
    let moves = |f: usize, dofs: &[usize]| {
        let (position, normal) = lipschitz(gripper, f);
        dofs.iter().fold((0.0, 0.0), |(p, n), &k| {
            (p + position[k] * half(k), n + normal[k] * half(k))
        })
    };
    let (move_i, turn_i) = moves(i, &di);
    let (move_j, turn_j) = moves(j, &dj);
    let spread = move_i + move_j + 2.0 * options.position_slack;
    let reach = gripper.tip_reach(i) + gripper.tip_reach(j) + spread;
    let distance_bins = (reach / options.distance_bin).floor() as usize + 1;
    let n = options.angle_bins;
    let width = PI / n as f64;
    let splits = sc.pow(layout.shared.len() as u32);
    let layer = distance_bins * n * n * n;
    let mut marks = vec![false; splits * layer];
    let bin_range = |lo: f64, hi: f64| {
        let a = ((lo / width).floor().max(0.0) as usize).min(n - 1);
        let b = ((hi / width).floor().max(0.0) as usize).min(n - 1);
        (a, b)
    };
    let total: usize = union.iter().map(|&k| counts[k]).product();
    let position_in = |dofs: &[usize], digits: &[usize]| {
        dofs.iter().fold(0usize, |acc, k| {
            let u = union
                .binary_search(k)
                .expect("a finger's dof is in the union");
            acc * counts[*k] + digits[u]
        })
    };
    let mut digits = vec![0usize; union.len()];
    let mut layers = Vec::with_capacity(splits);
    for cell in 0..total {
        let mut rest = cell;
        for u in (0..union.len()).rev() {
            digits[u] = rest % counts[union[u]];
            rest /= counts[union[u]];
        }
        let (pi, ni) = &grid_i[position_in(&di, &digits)];
        let (pj, nj) = &grid_j[position_in(&dj, &digits)];
        let x = Invariants::of(pi, ni, pj, nj);
        // the cell's values: the centre's widened by the Lipschitz bounds
        // (the distance's and the normals' widening is the same in every
        // cell: the dilation below; the line's depends on the distance)
        let line = if spread < x.distance {
            (spread / x.distance).asin()
        } else {
            PI
        };
        let d = ((x.distance / options.distance_bin).floor() as usize).min(distance_bins - 1);
        let a = angle_bin(x.normals, n);
        let (b0, b1) = bin_range(x.first - turn_i - line, x.first + turn_i + line);
        let (c0, c1) = bin_range(x.second - turn_j - line, x.second + turn_j + line);
        // the split cells this grid cell lies in: its own along a shared dof
        // of the pair, every one along a shared dof the pair does not move
        layers.clear();
        layers.push(0usize);
        for &k in layout.shared {
            let own = union
                .binary_search(&k)
                .ok()
                .map(|u| digits[u] * sc / counts[k]);
            layers = layers
                .iter()
                .flat_map(|&l| {
                    (0..sc)
                        .filter(move |&s| own.is_none_or(|o| o == s))
                        .map(move |s| l * sc + s)
                })
                .collect();
        }
        for &l in &layers {
            for b in b0..=b1 {
                let row = l * layer + ((d * n + a) * n + b) * n;
                marks[row + c0..=row + c1].fill(true);
            }
        }
    }
    // the cells' widening of the distance and of the normals' angle, then
    // the normal threshold: 2 theta between the normals, theta to the line
    let slack = 1e-9;
    let wide = |angle: f64| ((angle + slack) / width).ceil() as usize;
    let dims = [splits, distance_bins, n, n, n];
    let apart = ((spread + slack) / options.distance_bin).ceil() as usize;
    let theta = layout.theta;
    dilate(&mut marks, &dims, 1, apart);
    dilate(&mut marks, &dims, 2, wide(turn_i + turn_j + 2.0 * theta));
    dilate(&mut marks, &dims, 3, wide(theta));
    dilate(&mut marks, &dims, 4, wide(theta));
    let mut bits = vec![0u64; marks.len().div_ceil(64)];
    for (at, _) in marks.iter().enumerate().filter(|(_, &m)| m) {
        bits[at / 64] |= 1 << (at % 64);
    }
    Ok(Some(PairTable {
        distance_bins,
        bits,
    }))
}

/// Dilates a row-major grid of marks along `axis` by `radius` cells: a
/// cell is marked when one within `radius` along that axis was. Whole rows
/// of the faster axes are swept at once, with a running count per cell.
fn dilate(marks: &mut [bool], dims: &[usize], axis: usize, radius: usize) {
    if radius == 0 {
        return;
    }
    let stride: usize = dims[axis + 1..].iter().product();
    let length = dims[axis];
    let mut counts = vec![0u32; stride];
    for block in marks.chunks_mut(length * stride) {
        let source = block.to_vec();
        let row = |x: usize| &source[x * stride..(x + 1) * stride];
        counts.fill(0);
        let add = |counts: &mut [u32], x: usize, up: bool| {
            for (c, &m) in counts.iter_mut().zip(row(x)) {
                if m {
                    if up {
                        *c += 1;
                    } else {
                        *c -= 1;
                    }
                }
            }
        };
        for x in 0..radius.min(length) {
            add(&mut counts, x, true);
        }
        for x in 0..length {
            if x + radius < length {
                add(&mut counts, x + radius, true);
            }
            for (out, &c) in block[x * stride..(x + 1) * stride].iter_mut().zip(&counts) {
                *out = c > 0;
            }
            if x >= radius {
                add(&mut counts, x - radius, false);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rng::SplitMix64 as Rng;
    use crate::math::rotation;

    fn contacts_at(
        gripper: &Gripper,
        q: &[f64],
        axis_angle: Vector3<f64>,
        t: Vector3<f64>,
    ) -> Vec<Contact> {
        let kin = gripper.forward(q).unwrap();
        kin.contacts_on_object(&rotation::exp(&axis_angle), &t)
    }

    #[test]
    fn dilation_marks_the_window_around_each_mark() {
        let dims = [1, 1, 1, 9];
        let mut marks = vec![false; 9];
        marks[4] = true;
        dilate(&mut marks, &dims, 3, 2);
        assert_eq!(
            marks,
            [false, false, true, true, true, true, true, false, false]
        );
        let mut edge = vec![false; 9];
        edge[0] = true;
        dilate(&mut edge, &dims, 3, 3);
        assert_eq!(edge.iter().filter(|&&m| m).count(), 4);
    }

    /// Every exact configuration, off the grid, with its tip normals turned
    /// by up to the threshold, passes: the table is sound.
    #[test]
    fn every_configuration_of_both_grippers_passes() {
        let eps: f64 = 0.05;
        let theta = (1.0 - eps / 2.0).acos();
        let options = ReachOptions {
            cells: 1 << 14,
            ..Default::default()
        };
        for name in ["barrett", "three-finger"] {
            let g = Gripper::builtin(name).unwrap();
            let reach = PairReach::new(&g, eps, &options).unwrap();
            // two fingers of the 3-finger gripper move six joints: not tabled
            assert_eq!(reach.refuses_anything(), name == "barrett");
            let mut rng = Rng::new(7);
            for trial in 0..400 {
                let q = g.random(trial);
                let axis_angle = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0;
                let mut contacts = contacts_at(&g, &q, axis_angle, Vector3::new(0.1, -0.2, 0.3));
                // turn each normal by just under theta about a random axis
                for c in &mut contacts {
                    let axis = Vector3::new(rng.normal(), rng.normal(), rng.normal());
                    let side = axis.cross(&c.inward_normal).normalize();
                    let r = nalgebra::Rotation3::from_axis_angle(
                        &nalgebra::Unit::new_normalize(side),
                        theta * 0.999 * rng.uniform(),
                    );
                    c.inward_normal = r * c.inward_normal;
                    // and the point by up to the local solve's tolerance
                    let shift = Vector3::new(rng.normal(), rng.normal(), rng.normal());
                    c.point += shift.normalize() * 1e-5;
                }
                assert!(reach.admits(&contacts), "{name} trial {trial}: {q:?}");
            }
        }
    }

    #[test]
    fn pairs_the_hand_cannot_span_are_refused_and_samples_agree() {
        let g = Gripper::builtin("barrett").unwrap();
        let options = ReachOptions {
            cells: 1 << 12,
            ..Default::default()
        };
        let reach = PairReach::new(&g, 0.05, &options).unwrap();
        let tips = contacts_at(&g, &g.mid(), Vector3::zeros(), Vector3::zeros());
        // the same tips with finger 1's normal reversed: the pads would face away
        let mut away = tips.clone();
        away[1].inward_normal = -away[1].inward_normal;
        let far = Contact {
            point: Point3::new(2.0, 0.0, 0.0),
            ..tips[1]
        };
        assert!(reach.admits(&tips));
        assert!(!reach.admits_pair(0, 1, &tips[0], &far));
        assert!(!reach.admits_pair(1, 0, &far, &tips[0]));
        let samples = vec![tips[0], tips[1], tips[2], far, away[1]];
        let table = reach.over(&samples);
        for i in 0..3 {
            for j in 0..3 {
                for a in 0..samples.len() {
                    for b in 0..samples.len() {
                        let expected =
                            a != b && i != j && reach.admits_pair(i, j, &samples[a], &samples[b]);
                        assert_eq!(table.admits_pair(i, j, a, b), expected);
                    }
                }
            }
        }
        assert!(table.admits(&[0, 1, 2]));
        assert!(!table.admits(&[0, 3, 2]));
        assert!(!table.admits(&[0, 1]));
        assert!(PairReach::new(&g, f64::NAN, &options).is_err());
    }

    /// Each bad option is named in its error (`--reach-cells 0` names the cells).
    #[test]
    fn bad_options_name_themselves() {
        let g = Gripper::builtin("barrett").unwrap();
        let named = |options: ReachOptions| match PairReach::new(&g, 0.05, &options) {
            Err(GraspError::Input { what, .. }) => what,
            other => panic!("expected an input error, got {:?}", other.map(|_| ())),
        };
        let base = ReachOptions::default();
        assert_eq!(
            named(ReachOptions {
                cells: 0,
                ..base.clone()
            }),
            "reach.cells"
        );
        assert_eq!(
            named(ReachOptions {
                angle_bins: 0,
                ..base.clone()
            }),
            "reach.angle_bins"
        );
        assert_eq!(
            named(ReachOptions {
                distance_bin: f64::INFINITY,
                ..base
            }),
            "reach.distance_bin"
        );
    }
}
