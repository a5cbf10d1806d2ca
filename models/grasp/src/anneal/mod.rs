//! The sampling baseline Liu et al. compare with: GraspIt's simulated
//! annealing over the hand's pose and posture with auto-grasp and the
//! AUTO_GRASP_QUALITY_ENERGY (Miller and Allen 2004; schedule, neighbour and
//! energy as in GraspIt's `simAnn.cpp`, see [`schedule`]).
//!
//! - **State**: the 6 extrinsic parameters in an approach space
//!   ([`space`]) and one variable per degree of freedom (jump: half its range).
//! - **Schedule, neighbour, acceptance**: GraspIt's defaults ([`schedule`]).
//! - **Auto-grasp** ([`auto_grasp`]): the fingers close until their tips
//!   reach the surface. A state whose closed hand penetrates the object with
//!   a link other than a fingertip link, or whose fingers collide, is illegal
//!   (redrawn, up to 10 tries per step, as GraspIt).
//! - **Energy** with every fingertip in contact: `-(30 Q_VEW + 100 Q1)` of
//!   the contacts, GraspIt's AUTO_GRASP_QUALITY_ENERGY (Q1 clamped at 0).
//!   Two deviations, so that the baseline searches the planner's restricted
//!   space and can be compared with its proof:
//!   - each contact is snapped to its nearest surface sample, the quality is
//!     that of the samples, and the fingertip's distance to its sample (in
//!     mm, GraspIt's unit) plus the pad normal's misalignment beyond eps
//!     (times 50) are added;
//!   - where a finger made no contact the quality energy is flat, so the
//!     energy there is 1000, plus 200 per missing contact, plus the
//!     fingertips' summed distance to their nearest samples in mm (in the
//!     spirit of GraspIt's CONTACT_ENERGY): above any state with every
//!     contact.
//! - **Report**: the `candidates` lowest-energy distinct sample tuples
//!   (GraspIt's list of best states) are checked, best Q1 first, with the
//!   planner's own kinematics check (the local exact solve
//!   from the annealing's configuration, then the MICP with lazy collision
//!   rows, the same options as the planner). Only a tuple that passes is
//!   reported, so the baseline never claims a grasp the planner's
//!   restricted space does not contain.
//! - **GraspIt's own setting** ([`AnnealContacts::Surface`]): the contacts
//!   stay where the fingers close (the surface point nearest each
//!   fingertip, its triangle's normal), not snapped to samples; the
//!   candidates are settled onto their contacts by the local exact solve.
//!   GraspIt's contacts are wherever a finger touches, with the surface's
//!   normal, so this setting does not ask the pads to face the surface:
//!   its acceptance is the planner's with no bound on the pad's angle
//!   ([`SURFACE_CONTACT_EPS`]; the angle is still reported in the
//!   residuals). It is the looser of the two baselines.
//! - Both settings, like the planner, rank and report by the certified Q1
//!   ([`crate::metric::WrenchSpace::q1_certified`]) and report only configurations
//!   that pass [`GraspCheck::of`].

pub mod auto_grasp;
pub mod schedule;
pub mod space;

use std::collections::HashMap;
use std::time::Instant;

use nalgebra::Point3;
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::collision::LinkShapes;
use crate::hand::configuration::Configuration;
use crate::hand::gripper::Gripper;
use crate::ik::local::{solve_local, LocalOptions};
use crate::ik::model::{IkAnswer, IkOptions, MicpAlgorithm};
use crate::ik::pipeline::{solve_node_ik, IkRequest};
use crate::ik::target::FingerTarget;
use crate::ik::verify::{Acceptance, GraspCheck};
use crate::math::directions::Wrench;
use crate::math::rng::SplitMix64;
use crate::metric::{search_directions, Q1Bracket, Q1Options, WrenchSpace};
use crate::object::contact::Contact;
use crate::object::sampling::{sample_surface, SampleOptions, SurfaceSamples};
use crate::object::surface::Surface;
use crate::object::Object;
use crate::planner::{Grasp, PlanOptions};
use crate::reach::joint::{ContactRegion, JointReach, JointReachOptions};
use crate::reach::pair::PairReach;
use auto_grasp::{close, closing_motions, Closing};
use schedule::{accept, neighbour, temperature, Variable};

/// Options of the annealing baseline. The restricted space (samples, grid,
/// eps, metric) is set as the planner's; [`AnnealOptions::matching`] copies
/// it from a [`PlanOptions`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AnnealOptions {
    /// Annealing steps (Liu et al. ran 45,000).
    pub iterations: usize,
    /// Seed of the surface sampling (as the planner's, so that both search
    /// the same samples).
    pub seed: u64,
    /// Seed of the annealing's random walk.
    pub walk_seed: u64,
    /// Wall-clock limit in seconds for the annealing steps (the check of the
    /// candidates comes after it).
    pub time_limit: Option<f64>,
    /// Most sample tuples run through the kinematics check.
    pub candidates: usize,
    /// Surface samples, P.
    pub points: usize,
    /// Grid cells per axis of the check's MICP, N.
    pub cells: usize,
    /// Separating directions per colliding pair, S.
    pub directions: usize,
    /// Normal threshold eps (squared chord).
    pub eps: f64,
    /// Friction coefficient.
    pub mu: f64,
    /// Size of the fixed direction set of Q1.
    pub metric_directions: usize,
    /// The check tries the local exact solve before the MICP.
    pub local: bool,
    /// The mixed-integer conic algorithm of the check.
    pub algorithm: MicpAlgorithm,
    /// Seconds per MICP solve of the check.
    pub micp_time_limit: Option<f64>,
    /// Wall-clock budget in seconds for checking the candidates: no check
    /// starts after it, and a check under way stops when it is spent (that
    /// check is unresolved, never infeasible).
    pub check_time_limit: Option<f64>,
    /// The check tests the gripper's pairwise reach first, as the planner's
    /// does ([`crate::planner::SearchPolicy::pair_reach`]).
    pub pair_reach: bool,
    /// Joint grid cells of the pairwise reach ([`crate::planner::SearchPolicy::reach_cells`]).
    pub reach_cells: usize,
    /// The check tests the joint reach of all fingertips first, as the
    /// planner's does ([`crate::planner::SearchPolicy::joint_reach`]).
    pub joint_reach: bool,
    /// Where the contacts are: on the samples (the restricted space) or
    /// where the fingers close (GraspIt's setting).
    pub contacts: AnnealContacts,
}

impl Default for AnnealOptions {
    fn default() -> Self {
        AnnealOptions::matching(&PlanOptions::default())
    }
}

impl AnnealOptions {
    /// GraspIt's annealing (45,000 steps, 20 candidates) in the restricted
    /// space of a plan with `plan`'s options.
    pub fn matching(plan: &PlanOptions) -> AnnealOptions {
        AnnealOptions {
            iterations: 45_000,
            seed: plan.problem.seed,
            walk_seed: 0,
            time_limit: None,
            candidates: 20,
            points: plan.problem.points,
            cells: plan.problem.cells,
            directions: plan.problem.directions,
            eps: plan.problem.eps,
            mu: plan.problem.mu,
            metric_directions: plan.problem.metric_directions,
            local: plan.policy.local,
            algorithm: plan.policy.algorithm,
            micp_time_limit: plan.limits.micp_time_limit,
            check_time_limit: None,
            pair_reach: plan.policy.pair_reach,
            reach_cells: plan.policy.reach_cells,
            joint_reach: plan.policy.joint_reach,
            contacts: AnnealContacts::Samples,
        }
    }
}

/// The baseline's answer.
#[derive(Clone, Debug)]
pub struct AnnealResult {
    /// The best checked grasp (`None`: no candidate passed the check).
    pub grasp: Option<Grasp>,
    /// The lowest energy reached.
    pub best_energy: f64,
    /// Steps run.
    pub iterations: usize,
    /// Steps whose state was taken.
    pub accepted: usize,
    /// Steps with all fingertips in contact at distinct samples.
    pub grasping_steps: usize,
    /// Distinct sample tuples the walk put every fingertip on.
    pub candidates: usize,
    /// Candidates run through the kinematics check.
    pub checked: usize,
    /// Checks that ended without a proof either way.
    pub unresolved_checks: usize,
    /// MICP solves of the checks.
    pub micp_solves: usize,
    /// Seconds annealing.
    pub anneal_seconds: f64,
    /// Seconds checking candidates.
    pub check_seconds: f64,
    /// The samples the contacts snap to.
    pub samples: SurfaceSamples,
    /// Where the contacts were.
    pub contacts: AnnealContacts,
    /// The energy along the walk (current and lowest), about 500 points:
    /// one every `iterations / 500` steps, and every new lowest energy.
    pub history: Vec<AnnealPoint>,
}

/// Where the contacts of the baseline are.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnnealContacts {
    /// Snapped to the nearest surface sample: the planner's restricted
    /// space, checked with the planner's kinematics check.
    #[default]
    Samples,
    /// Where the fingertips close on the surface (GraspIt's own setting):
    /// the surface point nearest each fingertip with its triangle's normal,
    /// settled by the local exact solve from the closed hand, with no bound
    /// on the pads' angle to the surface ([`SURFACE_CONTACT_EPS`]).
    Surface,
}

/// A state with every fingertip in contact.
struct Touch {
    /// Identifies the contacts: the sample tuple, or the contacts' points
    /// in units of a millionth of `r_max`.
    key: Vec<i64>,
    /// The sample per finger (empty for surface contacts).
    samples: Vec<usize>,
    /// The contacts, finger order.
    contacts: Vec<Contact>,
}

/// A state's evaluation.
struct Evaluation {
    energy: f64,
    /// Q1 over the fixed directions of the contacts (0 without every contact).
    q1: f64,
    /// The contacts, when every fingertip touches (at distinct samples).
    touch: Option<Touch>,
    /// The closed hand's configuration (a warm start for the check).
    at: IkAnswer,
}

/// The energy of a state where some finger made no contact, on top of 200
/// per missing contact: above every state with all contacts, whose energy
/// is at most `3 (d + 4 MISALIGNMENT)` with `d` the distance to the samples
/// in mm.
const INCOMPLETE: f64 = 1000.0;
/// Candidates by energy certified per candidate checked.
const CERTIFIED_PER_CANDIDATE: usize = 10;

/// The weight of a pad normal's misalignment beyond eps.
const MISALIGNMENT: f64 = 50.0;

struct Annealer<'a> {
    gripper: &'a Gripper,
    object: &'a Object,
    samples: &'a SurfaceSamples,
    shapes: LinkShapes,
    space: WrenchSpace,
    dirs: Vec<Wrench>,
    vars: Vec<Variable>,
    motions: Vec<Closing>,
    eps: f64,
    /// The object's surface, for contacts off the samples.
    surface: Option<Surface>,
}

impl Annealer<'_> {
    fn nearest_sample(&self, p: &Point3<f64>) -> usize {
        let d = |i: usize| (self.samples.points[i] - p).norm_squared();
        (0..self.samples.points.len())
            .min_by(|&a, &b| d(a).total_cmp(&d(b)))
            .unwrap_or(0)
    }

    fn contact(&self, i: usize) -> Contact {
        self.samples.contact(i)
    }

    /// The energy of state `x`; `None` when the closed hand is illegal.
    fn evaluate(&self, x: &[f64]) -> Result<Option<Evaluation>, GraspError> {
        let (r, t) = space::object_in_palm(&x[..6], &self.object.centroid);
        let closed = close(
            self.gripper,
            &self.shapes,
            self.object,
            &self.motions,
            &r,
            &t,
            &x[6..],
        )?;
        let kin = self.gripper.forward(&closed.joints)?;
        if !self
            .shapes
            .detect(Some(self.object), &kin, &r, &t)
            .is_empty()
        {
            return Ok(None);
        }
        let at = IkAnswer {
            joints: closed.joints,
            rotation: r,
            translation: t,
            position_residual: f64::NAN,
            normal_residual: f64::NAN,
        };
        let to_object = |p: &Point3<f64>| Point3::from(r.inverse() * (p.coords - t));
        let tips: Vec<Point3<f64>> = kin.tip_points.iter().map(to_object).collect();
        if closed.contacts.iter().any(Option::is_none) {
            let missing = closed.contacts.iter().filter(|c| c.is_none()).count() as f64;
            let distance: f64 = tips.iter().map(|p| self.distance_to_contacts(p)).sum();
            return Ok(Some(Evaluation {
                energy: INCOMPLETE + 200.0 * missing + 1000.0 * distance,
                q1: 0.0,
                touch: None,
                at,
            }));
        }
        if let Some(surface) = &self.surface {
            return Ok(Some(self.surface_touch(surface, &tips, &kin, &r, at)));
        }
        let tuple: Vec<usize> = closed
            .contacts
            .iter()
            .flatten()
            .map(|p| self.nearest_sample(p))
            .collect();
        let mut off = 0.0;
        for (f, &s) in tuple.iter().enumerate() {
            off += 1000.0 * (self.samples.points[s] - tips[f]).norm();
            let pad = r.inverse() * kin.tip_normals[f];
            off += MISALIGNMENT
                * ((pad + self.samples.outward_normals[s]).norm_squared() - self.eps).max(0.0);
        }
        let mut distinct = tuple.clone();
        distinct.sort_unstable();
        distinct.dedup();
        let contacts: Vec<Contact> = distinct.iter().map(|&i| self.contact(i)).collect();
        let q1 = self.space.q1_on(&contacts, &self.dirs).max(0.0);
        let volume = self.space.qvew(&contacts);
        let touch = (distinct.len() == tuple.len()).then(|| Touch {
            key: tuple.iter().map(|&i| i as i64).collect(),
            contacts: tuple.iter().map(|&i| self.contact(i)).collect(),
            samples: tuple,
        });
        Ok(Some(Evaluation {
            energy: -(30.0 * volume) - 100.0 * q1 + off,
            q1,
            touch,
            at,
        }))
    }

    /// How far `p` is from where a contact can be: the nearest sample, or
    /// the surface.
    fn distance_to_contacts(&self, p: &Point3<f64>) -> f64 {
        match &self.surface {
            Some(surface) => surface.closest(p).distance,
            None => (self.samples.points[self.nearest_sample(p)] - p).norm(),
        }
    }

    /// The evaluation of a closed hand whose fingertips all touch, with
    /// the contacts where they touch (GraspIt's setting): the same energy
    /// as on the samples, the quality of the surface contacts.
    fn surface_touch(
        &self,
        surface: &Surface,
        tips: &[Point3<f64>],
        kin: &crate::hand::gripper::Kinematics,
        r: &nalgebra::Rotation3<f64>,
        at: IkAnswer,
    ) -> Evaluation {
        let mut off = 0.0;
        let mut contacts = Vec::with_capacity(tips.len());
        for (f, tip) in tips.iter().enumerate() {
            let near = surface.closest(tip);
            off += 1000.0 * near.distance;
            let pad = r.inverse() * kin.tip_normals[f];
            // the pad's angle shapes the energy (as on the samples) but,
            // in GraspIt's contact model, does not decide the contact
            let misaligned = (pad + near.outward_normal).norm_squared() - self.eps;
            off += MISALIGNMENT * misaligned.max(0.0);
            contacts.push(near.contact());
        }
        let q1 = self.space.q1_on(&contacts, &self.dirs).max(0.0);
        let volume = self.space.qvew(&contacts);
        let unit = 1e-6 * self.object.r_max;
        let key = contacts
            .iter()
            .flat_map(|c| {
                c.point
                    .iter()
                    .map(|x| (x / unit).round() as i64)
                    .collect::<Vec<_>>()
            })
            .collect();
        Evaluation {
            energy: -(30.0 * volume) - 100.0 * q1 + off,
            q1,
            touch: Some(Touch {
                key,
                samples: Vec::new(),
                contacts,
            }),
            at,
        }
    }
}

/// Every distinct set of contacts the walk put all fingertips on, with the
/// lowest energy it had and the configuration there.
#[derive(Default)]
struct Candidates {
    seen: HashMap<Vec<i64>, Candidate>,
}

/// A set of contacts the walk reached: its lowest energy, the sample per
/// finger (empty for surface contacts), the contacts and the configuration.
struct Candidate {
    energy: f64,
    samples: Vec<usize>,
    contacts: Vec<Contact>,
    at: IkAnswer,
}

/// A candidate with its certified Q1 and its key.
struct Scored {
    bracket: Q1Bracket,
    key: Vec<i64>,
    samples: Vec<usize>,
    contacts: Vec<Contact>,
    at: IkAnswer,
}

impl Candidates {
    fn offer(&mut self, energy: f64, touch: &Touch, at: &IkAnswer) {
        match self.seen.get_mut(&touch.key) {
            Some(known) if energy < known.energy => {
                known.energy = energy;
                known.at = at.clone();
            }
            Some(_) => {}
            None => {
                self.seen.insert(
                    touch.key.clone(),
                    Candidate {
                        energy,
                        samples: touch.samples.clone(),
                        contacts: touch.contacts.clone(),
                        at: at.clone(),
                    },
                );
            }
        }
    }
}

fn check_options(options: &AnnealOptions, gripper: &Gripper) -> Result<(), GraspError> {
    crate::planner::check_space(
        gripper,
        options.points,
        options.metric_directions,
        options.directions,
    )?;
    if options.candidates == 0 {
        return Err(GraspError::input("candidates", "needs at least one"));
    }
    for (what, limit) in [
        ("time_limit", options.time_limit),
        ("check_time_limit", options.check_time_limit),
        ("micp_time_limit", options.micp_time_limit),
    ] {
        if let Some(t) = limit {
            if t.is_nan() || t < 0.0 {
                return Err(GraspError::input(
                    what,
                    format!("must be a non-negative number of seconds, got {t}"),
                ));
            }
        }
    }
    Ok(())
}

/// Runs the annealing baseline on `object` with `gripper`; deterministic
/// for the seeds when no time limit cuts the steps short.
///
/// ```no_run
/// use mixcone_grasp::{anneal, AnnealOptions, Gripper, PlanOptions, PlanProblem};
/// let object = mixcone_grasp::object::catalogue::embedded(1.0).unwrap();
/// let gripper = Gripper::builtin("three-finger").unwrap();
/// let plan = PlanOptions { problem: PlanProblem { points: 12, cells: 2, ..Default::default() }, ..Default::default() };
/// let options = AnnealOptions { iterations: 2000, ..AnnealOptions::matching(&plan) };
/// let result = anneal(&object, &gripper, &options).unwrap();
/// if let Some(g) = &result.grasp {
///     println!("Q1 {:.4} at samples {:?}", g.q1, g.samples);
/// }
/// ```
pub fn anneal(
    object: &Object,
    gripper: &Gripper,
    options: &AnnealOptions,
) -> Result<AnnealResult, GraspError> {
    anneal_observed(object, gripper, options, &mut ())
}

/// Watches an annealing run ([`anneal_observed`]).
pub trait AnnealObserver {
    /// Called after every step with the steps so far, the current energy
    /// and the lowest energy reached.
    fn step(&mut self, _steps: usize, _energy: f64, _best_energy: f64) {}
    /// Called after each candidate's kinematics check.
    fn checked(&mut self, _checked: usize, _of: usize) {}
}

impl AnnealObserver for () {}

/// One point of an annealing run's history.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AnnealPoint {
    /// Steps run.
    pub step: usize,
    /// The current state's energy.
    pub energy: f64,
    /// The lowest energy so far.
    pub best_energy: f64,
    /// The current state's Q1 over the fixed directions (0 unless every
    /// fingertip touches).
    pub q1: f64,
    /// The best such Q1 of a state with every fingertip in contact so far.
    pub best_q1: f64,
}

/// Points kept in [`AnnealResult::history`] (about; one every
/// `iterations / HISTORY_POINTS` steps, and every new lowest energy).
const HISTORY_POINTS: usize = 500;

/// [`anneal`], reporting each step and check to `observer`.
pub fn anneal_observed(
    object: &Object,
    gripper: &Gripper,
    options: &AnnealOptions,
    observer: &mut dyn AnnealObserver,
) -> Result<AnnealResult, GraspError> {
    check_options(options, gripper)?;
    let clock = Instant::now();
    let samples = sample_surface(
        object,
        &SampleOptions {
            points: options.points,
            seed: options.seed,
            ..Default::default()
        },
    )?;
    let reach = (0..gripper.fingertips.len())
        .map(|f| gripper.tip_reach(f))
        .fold(0.0, f64::max);
    let mut vars: Vec<Variable> = space::pose_variables(object.r_max, reach).to_vec();
    vars.extend(gripper.dofs.iter().map(|d| Variable {
        lower: d.lower,
        upper: d.upper,
        jump: 0.5 * (d.upper - d.lower),
        circular: false,
    }));
    let a = Annealer {
        gripper,
        object,
        samples: &samples,
        shapes: LinkShapes::new(gripper),
        space: WrenchSpace::new(object.centroid, object.r_max, options.mu)?,
        dirs: search_directions(options.metric_directions),
        vars,
        motions: closing_motions(gripper)?,
        eps: options.eps,
        surface: match options.contacts {
            AnnealContacts::Samples => None,
            AnnealContacts::Surface => Some(Surface::new(&object.mesh)?),
        },
    };
    let mut rng = SplitMix64::new(options.walk_seed ^ 0xA22E_A1ED);
    let mut candidates = Candidates::default();
    // a legal start: the middle of every range, else random states
    let mut x: Vec<f64> = a.vars.iter().map(Variable::mid).collect();
    let mut current = a.evaluate(&x)?;
    for _ in 0..1000 {
        if current.is_some() {
            break;
        }
        x = a
            .vars
            .iter()
            .map(|v| v.lower + rng.uniform() * (v.upper - v.lower))
            .collect();
        current = a.evaluate(&x)?;
    }
    let mut energy = current.as_ref().map_or(f64::INFINITY, |c| c.energy);
    let mut q1 = current.as_ref().map_or(0.0, |c| c.q1);
    let mut best_q1 = q1;
    let mut best_energy = energy;
    let (mut steps, mut accepted, mut grasping_steps) = (0, 0, 0);
    let every = (options.iterations / HISTORY_POINTS).max(1);
    let mut history = Vec::new();
    if let Some(Evaluation {
        energy,
        touch: Some(touch),
        at,
        ..
    }) = &current
    {
        candidates.offer(*energy, touch, at);
    }
    for k in 0..options.iterations {
        if options
            .time_limit
            .is_some_and(|l| clock.elapsed().as_secs_f64() >= l)
        {
            break;
        }
        steps += 1;
        let t = temperature(k);
        let mut next = None;
        for _ in 0..10 {
            let y: Vec<f64> = x
                .iter()
                .zip(&a.vars)
                .map(|(&v, var)| neighbour(v, var, t, &mut rng))
                .collect();
            if let Some(e) = a.evaluate(&y)? {
                next = Some((y, e));
                break;
            }
        }
        let Some((y, e)) = next else { continue };
        if let Some(touch) = &e.touch {
            grasping_steps += 1;
            candidates.offer(e.energy, touch, &e.at);
            best_q1 = best_q1.max(e.q1);
        }
        let lowest = best_energy;
        if accept(energy, e.energy, t, rng.uniform()) {
            x = y;
            energy = e.energy;
            q1 = e.q1;
            accepted += 1;
            best_energy = best_energy.min(energy);
        }
        if steps % every == 0 || best_energy < lowest {
            history.push(AnnealPoint {
                step: steps,
                energy,
                best_energy,
                q1,
                best_q1,
            });
        }
        observer.step(steps, energy, best_energy);
    }
    let anneal_seconds = clock.elapsed().as_secs_f64();
    let kept = candidates.seen.len();
    let (grasp, checked, unresolved, micp_solves) =
        check_candidates(&a, options, candidates, observer)?;
    Ok(AnnealResult {
        grasp,
        best_energy,
        iterations: steps,
        accepted,
        grasping_steps,
        candidates: kept,
        checked,
        unresolved_checks: unresolved,
        micp_solves,
        anneal_seconds,
        check_seconds: clock.elapsed().as_secs_f64() - anneal_seconds,
        samples,
        contacts: options.contacts,
        history,
    })
}

/// Runs the `options.candidates` lowest-energy tuples (GraspIt's list of
/// best states) through the planner's kinematics check, best Q1 first; the
/// first that passes is the best of them. Returns it with the counts of
/// checks, unresolved checks and MICP solves.
fn check_candidates(
    a: &Annealer,
    options: &AnnealOptions,
    candidates: Candidates,
    observer: &mut dyn AnnealObserver,
) -> Result<(Option<Grasp>, usize, usize, usize), GraspError> {
    let clock = Instant::now();
    let mut request = IkRequest {
        ik: IkOptions {
            cells: options.cells,
            eps: options.eps,
            algorithm: options.algorithm,
            time_limit: options.micp_time_limit,
            node_limit: None,
            progress: false,
            ..Default::default()
        },
        local: options.local.then(LocalOptions::default),
        directions: options.directions,
        ..Default::default()
    };
    let mut best: Vec<_> = candidates.seen.into_iter().collect();
    best.sort_by(|p, q| {
        p.1.energy
            .total_cmp(&q.1.energy)
            .then_with(|| p.0.cmp(&q.0))
    });
    // the walk's energy uses the monotone Q1 over fixed directions, which
    // can be positive without force closure: ten times the candidates by
    // energy are certified, and the best of them by certified Q1 are
    // checked (a set not certified in force closure is no grasp)
    best.truncate(CERTIFIED_PER_CANDIDATE * options.candidates);
    let mut scored: Vec<Scored> = best
        .into_iter()
        .map(|(key, c)| Scored {
            bracket: a.space.q1_certified(&c.contacts, &Q1Options::default()),
            key,
            samples: c.samples,
            contacts: c.contacts,
            at: c.at,
        })
        .filter(|c| c.bracket.in_force_closure())
        .collect();
    scored.sort_by(|p, q| {
        q.bracket
            .lower
            .total_cmp(&p.bracket.lower)
            .then_with(|| p.key.cmp(&q.key))
    });
    scored.truncate(options.candidates);
    let of = scored.len();
    if a.surface.is_some() {
        return settle_surface_candidates(a, options, scored);
    }
    let reach = if options.pair_reach {
        Some(PairReach::shared(
            a.gripper,
            options.eps,
            options.reach_cells,
        )?)
    } else {
        None
    };
    let joint = options
        .joint_reach
        .then(|| JointReach::new(a.gripper, &JointReachOptions::default()))
        .transpose()?;
    let (mut checked, mut unresolved, mut micp_solves) = (0, 0, 0);
    for Scored {
        bracket,
        samples: tuple,
        at,
        ..
    } in scored
    {
        if let Some(budget) = options.check_time_limit {
            let left = budget - clock.elapsed().as_secs_f64();
            if left <= 0.0 {
                break;
            }
            request.time_budget = Some(left);
        }
        let contacts: Vec<Contact> = tuple.iter().map(|&i| a.contact(i)).collect();
        let regions: Vec<ContactRegion> = contacts
            .iter()
            .map(|c| ContactRegion::point(c, options.eps))
            .collect();
        if reach.as_ref().is_some_and(|r| !r.admits(&contacts))
            || joint.as_ref().is_some_and(|j| !j.admits(&regions))
        {
            // no exact configuration reaches them (crate::reach::pair, crate::reach::joint)
            checked += 1;
            continue;
        }
        let targets: Vec<FingerTarget> = contacts.iter().map(|&c| FingerTarget::Point(c)).collect();
        let outcome = solve_node_ik(a.gripper, Some(a.object), &targets, &request, Some(&at))?;
        checked += 1;
        observer.checked(checked, of);
        micp_solves += outcome.micp_solves;
        match outcome.feasible() {
            Some(true) => {
                let ik = outcome
                    .into_answer()
                    .expect("a feasible outcome has an answer");
                let check = GraspCheck::of(
                    a.gripper,
                    Some(a.object),
                    &contacts,
                    &ik,
                    &Acceptance {
                        eps: options.eps,
                        ..Acceptance::default()
                    },
                )?;
                if !check.accepted {
                    // not an exact configuration: no grasp, and no proof
                    unresolved += 1;
                    continue;
                }
                let q1_search = a.space.q1_on(&contacts, &a.dirs);
                let grasp = Grasp::certified(tuple, contacts, bracket, q1_search, ik, check);
                return Ok((Some(grasp), checked, unresolved, micp_solves));
            }
            Some(false) => {}
            None => unresolved += 1,
        }
    }
    Ok((None, checked, unresolved, micp_solves))
}

/// The bound on the squared chord between a pad's normal and the surface's
/// in GraspIt's setting ([`AnnealContacts::Surface`]): 4, which is no bound
/// (a squared chord of unit vectors is at most 4).
pub const SURFACE_CONTACT_EPS: f64 = 4.0;

/// GraspIt's report with surface contacts: the candidates, best certified
/// Q1 first, each settled by the local exact solve from the closed hand
/// onto its contacts (auto-grasp stops within its bisection's resolution);
/// the first whose configuration passes [`GraspCheck::of`] is the grasp.
fn settle_surface_candidates(
    a: &Annealer,
    options: &AnnealOptions,
    scored: Vec<Scored>,
) -> Result<(Option<Grasp>, usize, usize, usize), GraspError> {
    let clock = Instant::now();
    let local = LocalOptions {
        eps: SURFACE_CONTACT_EPS,
        ..LocalOptions::default()
    };
    let acceptance = Acceptance {
        eps: SURFACE_CONTACT_EPS,
        ..Acceptance::default()
    };
    let mut checked = 0;
    for Scored {
        bracket,
        contacts,
        at,
        ..
    } in scored
    {
        if options
            .check_time_limit
            .is_some_and(|budget| clock.elapsed().as_secs_f64() >= budget)
        {
            break;
        }
        checked += 1;
        let targets: Vec<FingerTarget> = contacts.iter().map(|&c| FingerTarget::Point(c)).collect();
        let start = Configuration {
            joints: at.joints.clone(),
            rotation: at.rotation,
            translation: at.translation,
        };
        let settled = solve_local(a.gripper, &targets, Some(a.object), Some(&start), &local)?;
        let ik = settled.unwrap_or(at);
        let check = GraspCheck::of(a.gripper, Some(a.object), &contacts, &ik, &acceptance)?;
        if !check.accepted {
            continue;
        }
        let q1_search = a.space.q1_on(&contacts, &a.dirs);
        let grasp = Grasp::certified(Vec::new(), contacts, bracket, q1_search, ik, check);
        return Ok((Some(grasp), checked, 0, 0));
    }
    Ok((None, checked, 0, 0))
}
