//! The pose reach of all fingertips: a necessary condition of the exact
//! kinematics for a gripper whose fingers move on dofs of their own (no dof
//! moves two fingers), decided by bisecting the object's pose in the hand
//! frame.
//!
//! [`crate::reach::joint`] bisects the joint box of all fingers at once,
//! which grows with the product of the fingers' dofs (nine for the 3-finger
//! gripper). Here the box is the object's pose, six dimensions whatever the
//! hand: a rotation vector `r` and a translation `t`, the contacts at
//! `R(r) (c - o) + t` in the hand frame (`o` the contacts' centroid). For a
//! pose box, each finger on its own must put its tip within reach of its
//! contact's image and its normal within the image of the contact's cone;
//! each finger keeps the boxes of its own joints that may (a lazily
//! bisected tree per finger, `FingerTree`). A pose box is dropped when
//! some finger keeps none, and halved otherwise, along the coordinate that
//! moves the contacts most, until it and the kept joint boxes are smaller
//! than [`PoseReachOptions::resolution`] and turn the normals by less than
//! [`PoseReachOptions::turn_resolution`]: then the regions pass, with the
//! configuration at the boxes' centres as a witness.
//!
//! Bounds. Within a rotation-vector box of centre `r0` and half widths `h`,
//! every rotation is within angle `|h|` of `R(r0)` (Hartley and Kahl,
//! "Global optimization through rotation space search", IJCV 2009, Lemma 1:
//! the angle between `R(a)` and `R(b)` is at most `|a - b|`), so a contact
//! at distance `l` from `o` moves by at most `|h| l` and its normal turns by
//! at most `|h|`; within a translation box, by at most its half diagonal.
//! Within a joint box, the tip moves and turns by at most the chain's bounds
//! (`TipChain::tip_within` in `reach::chain`).
//!
//! Soundness: a pose box holding a pose at which every finger reaches its
//! region is never dropped (every test widens by the bounds above), and a
//! joint box holding that configuration is never dropped from its finger's
//! list, since a child pose box's poses are among its parent's. A test that
//! runs out of its box budget passes, so a tuple is only ever refused on a
//! complete proof.

use std::time::Instant;

use nalgebra::{Point3, Vector3};

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::math::rotation;
use crate::reach::chain::{TipChain, TipInBox};
use crate::reach::pair::lipschitz;
use crate::reach::region::{check_bisection, ContactRegion};

/// How many pose boxes [`PoseReach::search`] looks at between two
/// looks at the clock.
pub const DEADLINE_EVERY: usize = 1024;

/// Most dofs of one finger (its joint boxes are arrays of this size).
const MOST_FINGER_DOFS: usize = 8;

/// A kept joint box may stay in its finger's list while its tip moves
/// within it by at most this share of the pose box's spread at its
/// contact; coarser ones are halved.
const FINE_SHARE: f64 = 0.5;

/// Most rounds of [`PoseReach::keep`]'s filtering of the fingers in turn.
const CONTRACTIONS: usize = 4;

/// A round that shrinks the translations' half diagonal by less than this
/// share is the last.
const CONTRACTED: f64 = 0.1;

/// A translation coordinate's width counts this share against a rotation
/// coordinate's width times the contacts' lever when choosing which to
/// halve: [`PoseReach::keep`] shrinks the translations by itself, so
/// halving the rotation pays more.
const TRANSLATION_WEIGHT: f64 = 0.25;

/// How far the joint boxes of a finger are halved to bound its workspace
/// for the root pose box (tips moving within a box by at most this share of
/// the root's).
const WORKSPACE_SHARE: f64 = 0.05;

/// [`PoseReachOptions::at_tolerance`]'s turn resolution (radians).
const EXACT_TURN_RESOLUTION: f64 = 1e-2;

/// How far [`PoseReach`] bisects.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseReachOptions {
    /// A kept pose box whose contacts move less than this within it, with
    /// kept joint boxes whose tips move less than this (metres; default
    /// 1 mm), passes, when it and the joint boxes also turn the normals by
    /// less than [`PoseReachOptions::turn_resolution`].
    pub resolution: f64,
    /// How far a passing box may turn the contacts' normals (the pose's
    /// rotation) and the fingertips' normals (each kept joint box) at most,
    /// in radians (default 0.05). A pass's witness has its normals within
    /// about twice this of the cones.
    pub turn_resolution: f64,
    /// Most pose boxes one test looks at (default 16,384); past it the test
    /// passes.
    pub max_boxes: usize,
    /// Position slack of an exact answer in metres (default 1e-4).
    pub position_slack: f64,
}

impl Default for PoseReachOptions {
    fn default() -> Self {
        PoseReachOptions {
            resolution: 0.001,
            turn_resolution: 0.05,
            max_boxes: 1 << 14,
            position_slack: 1e-4,
        }
    }
}

impl PoseReachOptions {
    /// The test at an exact acceptance's fingertip tolerance (object units):
    /// the position slack is the tolerance itself, within 2^22 pose boxes.
    /// Its refusal proves that no configuration within the joint limits
    /// puts every fingertip within `tolerance` of its contact with its
    /// normal in the contact's cone. Boxes are halved until the contacts
    /// and tips move less than ten times the tolerance and turn less than
    /// 0.01 rad: a box that small is a start from which the local solve
    /// reaches the tolerance, and the refusals come at far coarser boxes.
    ///
    /// ```
    /// use mixcone_grasp::reach::pose::PoseReachOptions;
    /// let exact = PoseReachOptions::at_tolerance(1e-5);
    /// assert_eq!((exact.resolution, exact.position_slack), (1e-4, 1e-5));
    /// assert_eq!(exact.turn_resolution, 0.01);
    /// ```
    pub fn at_tolerance(tolerance: f64) -> Self {
        PoseReachOptions {
            resolution: 10.0 * tolerance,
            turn_resolution: EXACT_TURN_RESOLUTION,
            position_slack: tolerance,
            max_boxes: 1 << 22,
        }
    }
}

/// What [`PoseReach::search`] found.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseVerdict {
    /// No configuration reaches the regions: a proof.
    Refused,
    /// A box small enough passed; the configuration at its centre.
    Passed(PoseWitness),
    /// No proof either way: the box budget or the deadline ran out, or
    /// the test cannot refuse anything here.
    Unsettled,
}

impl PoseVerdict {
    /// Whether the regions may be reached (everything but a refusal).
    pub fn admits(&self) -> bool {
        !matches!(self, PoseVerdict::Refused)
    }
}

/// A configuration near one that reaches the regions: every fingertip
/// within the resolution (and the slack) of its region, its normal within
/// about the region's cone (the last box's turns wider), the object's
/// contacts at `rotation * c + translation` in the hand frame.
#[derive(Clone, Debug, PartialEq)]
pub struct PoseWitness {
    /// The gripper's dofs (mid-range where no fingertip depends on them).
    pub joints: Vec<f64>,
    /// The object's rotation in the hand frame.
    pub rotation: nalgebra::Rotation3<f64>,
    /// The object's translation in the hand frame.
    pub translation: Vector3<f64>,
}

/// One finger of [`PoseReach`]: its chain over its own dofs, their limits
/// and the tip's global motion per unit of each.
#[derive(Clone, Debug)]
struct Finger {
    /// The gripper's dofs that move this finger, ascending.
    dofs: Vec<usize>,
    chain: TipChain,
    root: Vec<(f64, f64)>,
    per_unit: Vec<f64>,
    /// A box holding every tip position (hand frame): lower and upper corner.
    workspace: (Point3<f64>, Point3<f64>),
}

/// A gripper's pose reach test (module doc).
///
/// ```
/// use mixcone_grasp::reach::pose::{PoseReach, PoseReachOptions};
/// use mixcone_grasp::reach::joint::ContactRegion;
/// use mixcone_grasp::Gripper;
/// let hand = Gripper::builtin("three-finger").unwrap();
/// let reach = PoseReach::new(&hand, &PoseReachOptions::default()).unwrap();
/// assert!(reach.refuses_anything());
/// let k = hand.forward(&hand.mid()).unwrap();
/// let tips: Vec<ContactRegion> = k.tip_points.iter().zip(&k.tip_normals)
///     .map(|(p, n)| ContactRegion { centre: *p, radius: 0.0, axis: *n, angle: 0.2 })
///     .collect();
/// assert!(reach.admits(&tips));
/// // contacts spread eight times as wide about their centroid are out of reach
/// let centroid = tips.iter().map(|r| r.centre.coords).sum::<nalgebra::Vector3<f64>>() / 3.0;
/// let wide: Vec<ContactRegion> = tips.iter()
///     .map(|r| ContactRegion { centre: (r.centre - centroid) * 8.0 + centroid, ..*r })
///     .collect();
/// assert!(!reach.admits(&wide));
/// ```
#[derive(Clone, Debug)]
pub struct PoseReach {
    options: PoseReachOptions,
    fingers: Vec<Finger>,
    /// Whether no dof moves two fingers and no finger has too many dofs.
    applies: bool,
    /// The gripper's mid-range configuration (a witness's other dofs).
    mid: Vec<f64>,
}

impl PoseReach {
    /// The test of `gripper`.
    pub fn new(gripper: &Gripper, options: &PoseReachOptions) -> Result<Self, GraspError> {
        check_bisection(
            "pose_reach",
            options.resolution,
            options.max_boxes,
            options.position_slack,
        )?;
        if !(options.turn_resolution.is_finite() && options.turn_resolution > 0.0) {
            return Err(GraspError::input(
                "pose_reach.turn_resolution",
                format!("must be positive, got {}", options.turn_resolution),
            ));
        }
        let k = gripper.fingertips.len();
        let dofs: Vec<Vec<usize>> = (0..k)
            .map(|f| {
                let mut d = gripper.finger_dofs(f);
                d.sort_unstable();
                d.dedup();
                d
            })
            .collect();
        let mut owner = vec![None; gripper.dofs.len()];
        let mut applies = true;
        for (f, ds) in dofs.iter().enumerate() {
            applies &= ds.len() <= MOST_FINGER_DOFS;
            for &d in ds {
                applies &= owner[d].replace(f).is_none();
            }
        }
        let limits = gripper.limits();
        let fingers = if applies {
            dofs.iter()
                .enumerate()
                .map(|(f, ds)| {
                    let global = lipschitz(gripper, f).0;
                    let mut finger = Finger {
                        dofs: ds.clone(),
                        chain: TipChain::new(gripper, f, ds),
                        root: ds.iter().map(|&d| limits[d]).collect(),
                        per_unit: ds.iter().map(|&d| global[d]).collect(),
                        workspace: (Point3::origin(), Point3::origin()),
                    };
                    finger.workspace = finger.bound_workspace();
                    finger
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(PoseReach {
            options: options.clone(),
            fingers,
            applies,
            mid: gripper.mid(),
        })
    }

    /// The length at which a turn counts as a move: a box whose moves are
    /// within the resolution then turns by at most the turn resolution.
    fn turn_length(&self) -> f64 {
        self.options.resolution / self.options.turn_resolution
    }

    /// Whether the test can refuse anything: no dof moves two fingers
    /// (otherwise everything passes).
    pub fn refuses_anything(&self) -> bool {
        self.applies && !self.fingers.is_empty()
    }

    /// The box budget of [`PoseReach::admits`].
    pub fn max_boxes(&self) -> usize {
        self.options.max_boxes
    }

    /// Whether some pose and joint values put every finger's tip in its
    /// region (finger order); `false` is a proof that none do.
    pub fn admits(&self, regions: &[ContactRegion]) -> bool {
        self.admits_within(regions, self.options.max_boxes)
    }

    /// [`PoseReach::admits`] within at most `max_boxes` pose boxes.
    pub fn admits_within(&self, regions: &[ContactRegion], max_boxes: usize) -> bool {
        self.search(regions, max_boxes, None).admits()
    }

    /// The bisection within at most `max_boxes` pose boxes and until
    /// `deadline` (looked at every [`DEADLINE_EVERY`] boxes): a refusal (a
    /// proof), the configuration at the centre of the first box small
    /// enough to pass, or a pass for want of budget.
    pub fn search(
        &self,
        regions: &[ContactRegion],
        max_boxes: usize,
        deadline: Option<Instant>,
    ) -> PoseVerdict {
        if !self.refuses_anything() || regions.iter().any(|r| !r.is_finite()) {
            return PoseVerdict::Unsettled;
        }
        if regions.len() != self.fingers.len() {
            return PoseVerdict::Refused;
        }
        let targets = Targets::of(regions, self.options.position_slack);
        let Some(root) = self.root_box(&targets) else {
            return PoseVerdict::Refused;
        };
        let turn_length = self.turn_length();
        let mut trees: Vec<FingerTree> = self
            .fingers
            .iter()
            .map(|f| FingerTree::new(f, turn_length))
            .collect();
        // a turn of the pose counts as a move at this lever at least, so
        // that a passing box also turns less than the turn resolution
        let lever = targets.lever.max(turn_length);
        let mut stack = vec![root];
        let mut boxes = 0usize;
        while let Some(mut pose) = stack.pop() {
            boxes += 1;
            let late = || deadline.is_some_and(|d| Instant::now() >= d);
            if boxes > max_boxes || (boxes % DEADLINE_EVERY == 0 && late()) {
                return PoseVerdict::Unsettled;
            }
            let Some(kept) = self.keep(&mut pose, &targets, &mut trees) else {
                continue;
            };
            let resolution = self.options.resolution;
            let fine = kept
                .iter()
                .zip(&trees)
                .all(|(list, tree)| list.iter().all(|&n| tree.size(n) <= resolution));
            if pose.spread(lever) <= resolution && fine {
                return PoseVerdict::Passed(self.witness(&pose, &kept, &trees, &targets));
            }
            let (lower, upper) = pose.halves(lever, kept);
            stack.push(upper);
            stack.push(lower);
        }
        PoseVerdict::Refused
    }

    /// The configuration at the centre of pose box `pose` and of each
    /// finger's first kept joint box, in object coordinates: the pose maps
    /// a contact `c` to `R0 (c - o) + t0 = R0 c + (t0 - R0 o)`.
    fn witness(
        &self,
        pose: &PoseBox,
        kept: &[Vec<u32>],
        trees: &[FingerTree],
        targets: &Targets,
    ) -> PoseWitness {
        let (r0, t0) = pose.centre();
        let rotation = rotation::exp(&r0);
        let mut joints = self.mid.clone();
        for ((finger, tree), list) in self.fingers.iter().zip(trees).zip(kept) {
            let node = &tree.nodes[list[0] as usize];
            for (u, &d) in finger.dofs.iter().enumerate() {
                joints[d] = 0.5 * (node.lo[u] + node.hi[u]);
            }
        }
        PoseWitness {
            joints,
            rotation,
            translation: t0 - rotation * targets.centroid,
        }
    }

    /// The whole pose space: rotation vectors in `[-pi, pi]^3` and the
    /// translations at which every contact can lie in its finger's
    /// workspace; `None` when no translation does.
    fn root_box(&self, targets: &Targets) -> Option<PoseBox> {
        let pi = std::f64::consts::PI;
        let mut lo = [
            -pi,
            -pi,
            -pi,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut hi = [pi, pi, pi, f64::INFINITY, f64::INFINITY, f64::INFINITY];
        for (finger, target) in self.fingers.iter().zip(&targets.each) {
            // R (c - o) + t lies in the workspace, |R (c - o)| = l
            let reach = target.lever + target.radius + target.slack;
            for a in 0..3 {
                lo[3 + a] = lo[3 + a].max(finger.workspace.0[a] - reach);
                hi[3 + a] = hi[3 + a].min(finger.workspace.1[a] + reach);
            }
        }
        if (3..6).any(|a| lo[a] > hi[a]) {
            return None;
        }
        Some(PoseBox {
            lo,
            hi,
            lists: vec![vec![0]; self.fingers.len()],
        })
    }

    /// The joint boxes each finger keeps for pose box `pose`, or `None`
    /// when some finger keeps none; the box's translations shrink to those
    /// at which every finger's kept boxes can reach its contact.
    ///
    /// For a rotation near `R0`, finger `i`'s tip at `p` within `m` in a
    /// kept box puts the translation within `m + reach` of `p - R0 (c - o)`:
    /// the translations of all its kept boxes bound the pose box's. The
    /// fingers are filtered in turn until the box stops shrinking.
    fn keep(
        &self,
        pose: &mut PoseBox,
        targets: &Targets,
        trees: &mut [FingerTree],
    ) -> Option<Vec<Vec<u32>>> {
        let (r0, _) = pose.centre();
        let (turn, _) = pose.half_diagonals();
        let turn = turn.min(std::f64::consts::PI);
        let rotation = rotation::exp(&r0);
        let mut kept = std::mem::take(&mut pose.lists);
        for _ in 0..CONTRACTIONS {
            let before = pose.half_diagonals().1;
            for ((tree, target), list) in trees.iter_mut().zip(&targets.each).zip(&mut kept) {
                let offset = rotation * target.offset;
                let angle = (target.angle + turn).min(std::f64::consts::PI);
                let mut query = Query {
                    lo: Point3::from(pose.translation_lo() + offset),
                    hi: Point3::from(pose.translation_hi() + offset),
                    reach: turn.min(2.0) * target.lever + target.radius + target.slack,
                    axis: rotation * target.axis,
                    angle,
                    cos_angle: angle.cos(),
                    sin_angle: angle.sin(),
                };
                let spread = query.reach + 0.5 * (query.hi - query.lo).norm();
                let fine = (FINE_SHARE * spread).max(self.options.resolution);
                *list = tree.filter(list, &query, fine);
                if list.is_empty() {
                    return None;
                }
                query.lo = Point3::from(Vector3::repeat(f64::INFINITY));
                query.hi = -query.lo;
                for &n in list.iter() {
                    let node = &tree.tips[n as usize];
                    let r = node.moves + query.reach;
                    let t = node.point.coords - offset;
                    for a in 0..3 {
                        query.lo[a] = query.lo[a].min(t[a] - r);
                        query.hi[a] = query.hi[a].max(t[a] + r);
                    }
                }
                for a in 0..3 {
                    pose.lo[3 + a] = pose.lo[3 + a].max(query.lo[a]);
                    pose.hi[3 + a] = pose.hi[3 + a].min(query.hi[a]);
                    if pose.lo[3 + a] > pose.hi[3 + a] {
                        return None;
                    }
                }
            }
            if pose.half_diagonals().1 > (1.0 - CONTRACTED) * before {
                break;
            }
        }
        Some(kept)
    }
}

impl Finger {
    /// A box holding every tip position: the corners of the tip's balls
    /// over joint boxes halved until each moves the tip by at most
    /// [`WORKSPACE_SHARE`] of the whole box's motion.
    fn bound_workspace(&self) -> (Point3<f64>, Point3<f64>) {
        let mut tree = FingerTree::new(self, 0.0);
        let limit = WORKSPACE_SHARE * tree.moves(0);
        let mut lo = Point3::new(f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut hi = -lo;
        let mut todo = vec![0u32];
        while let Some(n) = todo.pop() {
            let m = tree.moves(n);
            if m > limit && tree.splits(n) {
                let (a, b) = tree.children(n);
                todo.extend([a, b]);
                continue;
            }
            let p = tree.tips[n as usize].point;
            for a in 0..3 {
                lo[a] = lo[a].min(p[a] - m);
                hi[a] = hi[a].max(p[a] + m);
            }
        }
        (lo, hi)
    }
}

/// Each region relative to the regions' centroid, with the slack.
struct Targets {
    each: Vec<Target>,
    centroid: Vector3<f64>,
    /// The largest lever of a region about the centroid (its distance plus
    /// its radius).
    lever: f64,
}

struct Target {
    offset: Vector3<f64>,
    lever: f64,
    radius: f64,
    axis: Vector3<f64>,
    angle: f64,
    slack: f64,
}

impl Targets {
    fn of(regions: &[ContactRegion], slack: f64) -> Targets {
        let centroid = regions
            .iter()
            .map(|r| r.centre.coords)
            .sum::<Vector3<f64>>()
            / regions.len() as f64;
        let each: Vec<Target> = regions
            .iter()
            .map(|r| {
                let offset = r.centre.coords - centroid;
                Target {
                    offset,
                    lever: offset.norm(),
                    radius: r.radius,
                    axis: r.axis.normalize(),
                    angle: r.angle,
                    slack,
                }
            })
            .collect();
        let lever = each.iter().map(|t| t.lever + t.radius).fold(0.0, f64::max);
        Targets {
            each,
            centroid,
            lever,
        }
    }
}

/// Where a finger's tip must be for the poses of a box: within `reach` of
/// the box `[lo, hi]`, its normal within `angle` of the unit `axis` (hand
/// frame).
struct Query {
    lo: Point3<f64>,
    hi: Point3<f64>,
    reach: f64,
    axis: Vector3<f64>,
    angle: f64,
    cos_angle: f64,
    sin_angle: f64,
}

impl Query {
    /// The squared distance from `p` to the box.
    fn distance2(&self, p: &Point3<f64>) -> f64 {
        (0..3)
            .map(|a| (self.lo[a] - p[a]).max(p[a] - self.hi[a]).max(0.0).powi(2))
            .sum::<f64>()
    }
}

/// A box of poses: rotation vector (coordinates 0-2) and translation (3-5),
/// with the joint boxes each finger kept for its parent.
struct PoseBox {
    lo: [f64; 6],
    hi: [f64; 6],
    lists: Vec<Vec<u32>>,
}

impl PoseBox {
    fn translation_lo(&self) -> Vector3<f64> {
        Vector3::new(self.lo[3], self.lo[4], self.lo[5])
    }

    fn translation_hi(&self) -> Vector3<f64> {
        Vector3::new(self.hi[3], self.hi[4], self.hi[5])
    }

    fn centre(&self) -> (Vector3<f64>, Vector3<f64>) {
        let c = |a: usize| 0.5 * (self.lo[a] + self.hi[a]);
        (
            Vector3::new(c(0), c(1), c(2)),
            Vector3::new(c(3), c(4), c(5)),
        )
    }

    /// The half diagonals of the rotation and the translation parts.
    fn half_diagonals(&self) -> (f64, f64) {
        let h = |a: usize| 0.5 * (self.hi[a] - self.lo[a]);
        (
            Vector3::new(h(0), h(1), h(2)).norm(),
            Vector3::new(h(3), h(4), h(5)).norm(),
        )
    }

    /// How far a contact at distance `lever` from the centroid moves within
    /// the box, at most.
    fn spread(&self, lever: f64) -> f64 {
        let (turn, shift) = self.half_diagonals();
        turn.min(2.0) * lever + shift
    }

    /// The two halves across the coordinate that moves the contacts most,
    /// each with the joint boxes kept for this box.
    fn halves(&self, lever: f64, kept: Vec<Vec<u32>>) -> (PoseBox, PoseBox) {
        let effect =
            |a: usize| (self.hi[a] - self.lo[a]) * if a < 3 { lever } else { TRANSLATION_WEIGHT };
        let split = (0..6)
            .max_by(|&a, &b| effect(a).total_cmp(&effect(b)))
            .expect("six coordinates");
        let middle = 0.5 * (self.lo[split] + self.hi[split]);
        let mut lower = PoseBox {
            lo: self.lo,
            hi: self.hi,
            lists: kept.clone(),
        };
        lower.hi[split] = middle;
        let mut upper = PoseBox {
            lo: self.lo,
            hi: self.hi,
            lists: kept,
        };
        upper.lo[split] = middle;
        (lower, upper)
    }
}

/// A finger's joint boxes, halved on demand: node 0 is the whole box, and a
/// node's children are made the first time they are asked for.
struct FingerTree<'a> {
    finger: &'a Finger,
    /// [`PoseReach::turn_length`].
    turn_length: f64,
    /// Each node's box and children.
    nodes: Vec<FingerNode>,
    /// Each node's tip, apart from its box: the test reads only these.
    tips: Vec<NodeTip>,
    /// Room for [`FingerTree::filter`]'s work list.
    todo: Vec<u32>,
}

struct FingerNode {
    lo: [f64; MOST_FINGER_DOFS],
    hi: [f64; MOST_FINGER_DOFS],
    /// The first of its two children (0: not made yet).
    children: u32,
}

/// A node's tip at its box's centre, how far it moves within the box, and
/// the cosine and sine of how far its normal turns (at most pi).
struct NodeTip {
    point: Point3<f64>,
    normal: Vector3<f64>,
    moves: f64,
    turns: f64,
    cos_turns: f64,
    sin_turns: f64,
}

impl<'a> FingerTree<'a> {
    fn new(finger: &'a Finger, turn_length: f64) -> FingerTree<'a> {
        let mut lo = [0.0; MOST_FINGER_DOFS];
        let mut hi = [0.0; MOST_FINGER_DOFS];
        for (u, &(l, h)) in finger.root.iter().enumerate() {
            lo[u] = l;
            hi[u] = h;
        }
        let mut tree = FingerTree {
            finger,
            turn_length,
            nodes: Vec::new(),
            tips: Vec::new(),
            todo: Vec::new(),
        };
        tree.push(lo, hi);
        tree
    }

    fn dofs(&self) -> usize {
        self.finger.root.len()
    }

    fn push(&mut self, lo: [f64; MOST_FINGER_DOFS], hi: [f64; MOST_FINGER_DOFS]) -> u32 {
        let m = self.dofs();
        let mut centre = [0.0; MOST_FINGER_DOFS];
        let mut half = [0.0; MOST_FINGER_DOFS];
        for u in 0..m {
            centre[u] = 0.5 * (lo[u] + hi[u]);
            half[u] = 0.5 * (hi[u] - lo[u]);
        }
        let tip: TipInBox = self.finger.chain.tip_within(&centre[..m], &half[..m]);
        let global: f64 = (0..m).map(|u| self.finger.per_unit[u] * half[u]).sum();
        let turns = tip.turns.min(std::f64::consts::PI);
        self.tips.push(NodeTip {
            point: tip.point,
            normal: tip.normal,
            moves: tip.moves.min(global),
            turns,
            cos_turns: turns.cos(),
            sin_turns: turns.sin(),
        });
        self.nodes.push(FingerNode {
            lo,
            hi,
            children: 0,
        });
        (self.nodes.len() - 1) as u32
    }

    /// How far node `n`'s tip moves within its box, at most.
    fn moves(&self, n: u32) -> f64 {
        self.tips[n as usize].moves
    }

    /// Node `n`'s size for halving and passing: how far its tip moves, or
    /// its normal's turn at the turn length, whichever is more.
    fn size(&self, n: u32) -> f64 {
        let tip = &self.tips[n as usize];
        tip.moves.max(tip.turns * self.turn_length)
    }

    /// Whether node `n`'s box can be halved (it has a dof of positive width).
    fn splits(&self, n: u32) -> bool {
        let node = &self.nodes[n as usize];
        (0..self.dofs()).any(|u| node.hi[u] > node.lo[u])
    }

    /// Node `n`'s two halves across the dof that moves the tip most, made
    /// on first use.
    fn children(&mut self, n: u32) -> (u32, u32) {
        let node = &self.nodes[n as usize];
        if node.children != 0 {
            return (node.children, node.children + 1);
        }
        let per_unit = &self.finger.per_unit;
        let split = (0..self.dofs())
            .max_by(|&a, &b| {
                let effect = |u: usize| per_unit[u] * (node.hi[u] - node.lo[u]);
                effect(a).total_cmp(&effect(b))
            })
            .expect("a dof");
        let (lo, hi) = (node.lo, node.hi);
        let middle = 0.5 * (lo[split] + hi[split]);
        let (mut lower_hi, mut upper_lo) = (hi, lo);
        lower_hi[split] = middle;
        upper_lo[split] = middle;
        let first = self.push(lo, lower_hi);
        self.push(upper_lo, hi);
        self.nodes[n as usize].children = first;
        (first, first + 1)
    }

    /// Whether node `n`'s tip may meet `query` somewhere in its box.
    ///
    /// The normal's angle to the axis is at most `a + u` (`a` the query's,
    /// `u` the node's turn) when `a + u >= pi` or its cosine, the unit
    /// vectors' dot product, is at least `cos(a + u) = cos a cos u - sin a
    /// sin u` (less 1e-9 for rounding).
    fn meets(&self, n: u32, query: &Query) -> bool {
        let tip = &self.tips[n as usize];
        let tol = 1e-9;
        let within = query.reach + tip.moves + tol;
        query.distance2(&tip.point) <= within * within
            && (query.angle + tip.turns >= std::f64::consts::PI
                || tip.normal.dot(&query.axis)
                    >= query.cos_angle * tip.cos_turns - query.sin_angle * tip.sin_turns - tol)
    }

    /// The boxes under `list` that may meet `query`, each halved until its
    /// tip moves by at most `fine` within it.
    fn filter(&mut self, list: &[u32], query: &Query, fine: f64) -> Vec<u32> {
        let mut kept = Vec::with_capacity(list.len());
        let mut todo = std::mem::take(&mut self.todo);
        todo.extend_from_slice(list);
        while let Some(n) = todo.pop() {
            if !self.meets(n, query) {
                continue;
            }
            if self.size(n) > fine && self.splits(n) {
                let (a, b) = self.children(n);
                todo.extend([a, b]);
            } else {
                kept.push(n);
            }
        }
        self.todo = todo;
        kept
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::rng::SplitMix64 as Rng;
    use crate::reach::pair::angle;
    use crate::reach::region::chord_angle;

    /// Turns `v` by `angle` about an axis at right angles to it, drawn from `rng`.
    fn turned(v: &Vector3<f64>, angle: f64, rng: &mut Rng) -> Vector3<f64> {
        let axis = Vector3::new(rng.normal(), rng.normal(), rng.normal());
        let side = axis.cross(v).normalize();
        nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(side), angle) * v
    }

    /// The regions of a random configuration's contacts under a random pose:
    /// each ball of radius up to `radius` holds its contact, each cone of
    /// chord bound `eps` holds its normal.
    fn regions_of(
        g: &Gripper,
        trial: u64,
        radius: f64,
        eps: f64,
        rng: &mut Rng,
    ) -> Vec<ContactRegion> {
        let q = g.random(trial);
        let axis_angle = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 1.5;
        let kin = g.forward(&q).unwrap();
        let contacts =
            kin.contacts_on_object(&rotation::exp(&axis_angle), &Vector3::new(0.1, -0.2, 0.3));
        contacts
            .iter()
            .map(|c| {
                let r = radius * rng.uniform();
                let away = Vector3::new(rng.normal(), rng.normal(), rng.normal()).normalize();
                let axis = turned(
                    &c.inward_normal,
                    chord_angle(eps) * 0.999 * rng.uniform(),
                    rng,
                );
                ContactRegion::ball(c.point + away * r * rng.uniform(), r * r, axis, eps)
            })
            .collect()
    }

    /// Within a rotation-vector box every rotation is within the box's half
    /// diagonal of the centre's (the bound the test widens by).
    #[test]
    fn rotations_in_a_box_stay_within_its_half_diagonal() {
        let mut rng = Rng::new(3);
        for _ in 0..2000 {
            let centre = Vector3::new(rng.normal(), rng.normal(), rng.normal()) * 1.5;
            let half = Vector3::new(rng.uniform(), rng.uniform(), rng.uniform()) * 0.5;
            let r = centre
                + half.component_mul(&Vector3::new(
                    2.0 * rng.uniform() - 1.0,
                    2.0 * rng.uniform() - 1.0,
                    2.0 * rng.uniform() - 1.0,
                ));
            let between = rotation::exp(&centre).angle_to(&rotation::exp(&r));
            assert!(
                between <= half.norm() + 1e-12,
                "{between} > {}",
                half.norm()
            );
        }
    }

    /// Every exact configuration of the 3-finger gripper under any pose,
    /// with normals turned by up to the threshold and points within the
    /// slack, passes; so do balls and cones around them.
    #[test]
    fn every_configuration_of_the_three_finger_gripper_passes() {
        let g = Gripper::builtin("three-finger").unwrap();
        let reach = PoseReach::new(&g, &PoseReachOptions::default()).unwrap();
        assert!(reach.refuses_anything());
        let mut rng = Rng::new(7);
        for trial in 0..24 {
            let points = regions_of(&g, trial, 1e-4, 0.05, &mut rng)
                .into_iter()
                .map(|r| ContactRegion { radius: 0.0, ..r })
                .collect::<Vec<_>>();
            assert!(reach.admits(&points), "points, trial {trial}");
            let balls = regions_of(&g, trial, 0.02, 0.3, &mut rng);
            assert!(reach.admits(&balls), "balls, trial {trial}");
        }
    }

    /// Contacts spread wider than the fingers reach, or with a finger's
    /// normal turned away from every normal its tip can take there, are
    /// refused: the test is not vacuous.
    #[test]
    fn unreachable_contacts_are_refused() {
        let g = Gripper::builtin("three-finger").unwrap();
        let reach = PoseReach::new(&g, &PoseReachOptions::default()).unwrap();
        let mut rng = Rng::new(9);
        let mut refused = 0;
        for trial in 0..20 {
            let regions = regions_of(&g, trial, 0.0, 0.05, &mut rng);
            let centroid = regions
                .iter()
                .map(|r| r.centre.coords)
                .sum::<Vector3<f64>>()
                / 3.0;
            let wide: Vec<ContactRegion> = regions
                .iter()
                .map(|r| ContactRegion {
                    centre: Point3::from(centroid + (r.centre.coords - centroid) * 8.0),
                    ..*r
                })
                .collect();
            assert!(!reach.admits(&wide), "trial {trial}");
            // every normal pointing away from the others' centroid
            let outward: Vec<ContactRegion> = regions
                .iter()
                .map(|r| ContactRegion {
                    axis: (r.centre.coords - centroid).normalize(),
                    ..*r
                })
                .collect();
            refused += usize::from(!reach.admits(&outward));
        }
        assert!(refused >= 8, "{refused} of 20 outward grasps refused");
    }

    /// An exact configuration's contacts are never refused, and a pass
    /// comes with a witness whose fingertips are within the resolution of
    /// them, normals within twice the turn resolution of the cones.
    #[test]
    fn a_pass_comes_with_a_configuration_near_the_contacts() {
        let g = Gripper::builtin("three-finger").unwrap();
        let options = PoseReachOptions {
            turn_resolution: 0.02,
            ..PoseReachOptions::default()
        };
        let reach = PoseReach::new(&g, &options).unwrap();
        let mut rng = Rng::new(13);
        let mut passed = 0;
        for trial in 0..6 {
            let regions = regions_of(&g, trial, 0.0, 0.05, &mut rng);
            let near = match reach.search(&regions, 1 << 14, None) {
                PoseVerdict::Passed(near) => near,
                PoseVerdict::Unsettled => continue,
                PoseVerdict::Refused => panic!("trial {trial}: refused"),
            };
            passed += 1;
            let kin = g.forward(&near.joints).unwrap();
            for (f, r) in regions.iter().enumerate() {
                let target = near.rotation * r.centre.coords + near.translation;
                let off = (kin.tip_points[f].coords - target).norm();
                assert!(
                    off <= 3.0 * options.resolution,
                    "trial {trial} finger {f}: {off}"
                );
                // the pose box and the joint box each turn by at most
                // the turn resolution about their centres
                let turn = angle(&kin.tip_normals[f], &(near.rotation * r.axis));
                let most = r.angle + 2.0 * options.turn_resolution + 1e-9;
                assert!(turn <= most, "trial {trial} finger {f}: {turn}");
            }
        }
        assert!(passed >= 1, "{passed} of 6 passed");
    }

    /// A turn resolution that is not a positive number is refused by name.
    #[test]
    fn a_bad_turn_resolution_is_an_input_error() {
        let g = Gripper::builtin("three-finger").unwrap();
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let options = PoseReachOptions {
                turn_resolution: bad,
                ..PoseReachOptions::default()
            };
            let error = PoseReach::new(&g, &options).unwrap_err().to_string();
            assert!(error.contains("turn_resolution"), "{bad}: {error}");
        }
    }

    /// A gripper with a dof moving two fingers (the Barrett hand's spread)
    /// is not for this test: everything passes.
    #[test]
    fn a_shared_dof_passes_everything() {
        let g = Gripper::builtin("barrett").unwrap();
        let reach = PoseReach::new(&g, &PoseReachOptions::default()).unwrap();
        assert!(!reach.refuses_anything());
        let far = vec![
            ContactRegion {
                centre: Point3::new(9.0, 0.0, 0.0),
                radius: 0.0,
                axis: Vector3::x(),
                angle: 0.1
            };
            3
        ];
        assert!(reach.admits(&far));
    }
}
