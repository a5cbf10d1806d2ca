//! The IK as the planner runs it: the local exact solve first (Section V),
//! then the MICP with lazy collision rows (Sections IV-C to IV-F, Algorithm
//! 4), each MICP answer polished by the local solve from its configuration.

use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::collision::detect;
use crate::hand::configuration::Configuration;
use crate::hand::gripper::Gripper;
use crate::ik::collision_rows::CollisionRows;
use crate::ik::local::{solve_local, LocalOptions};
use crate::ik::model::{answer_at, IkAnswer, IkModel, IkOptions};
use crate::ik::target::FingerTarget;
use crate::object::contact::Contact;
use crate::object::Object;

/// How to solve one IK problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IkRequest {
    /// The MICP's options (cells N, eps, algorithm, time limit).
    pub ik: IkOptions,
    /// The local solve tried first (`None`: straight to the MICP).
    pub local: Option<LocalOptions>,
    /// Separating directions per colliding pair, S (default 8).
    pub directions: usize,
    /// Most MICP solves of the collision loop (default 10); beyond it the check is unresolved.
    pub max_solves: usize,
    /// Wall-clock seconds for the whole call (default: none): each MICP
    /// gets at most what is left, and none starts once it is spent (the
    /// check is then unresolved).
    pub time_budget: Option<f64>,
    /// Only a proof of infeasibility is wanted (default false): the first
    /// MICP answer ends the call, colliding or not, with
    /// [`IkOutcome::collisions_unchecked`] set. Without its collision rows
    /// the MICP is a relaxation, so its infeasibility is still a proof.
    pub refute_only: bool,
}

impl Default for IkRequest {
    fn default() -> Self {
        IkRequest {
            ik: IkOptions::default(),
            local: Some(LocalOptions::default()),
            directions: 8,
            max_solves: 10,
            time_budget: None,
            refute_only: false,
        }
    }
}

/// What one IK solve found and did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IkOutcome {
    /// The configuration (`None`: proven infeasible by the MICP).
    pub answer: Option<IkAnswer>,
    /// `answer` meets the exact constraints (from the local solve or the
    /// polish of an MICP answer); otherwise it is the MICP's reconstruction,
    /// within the grid's resolution.
    pub exact: bool,
    /// The local solve found the answer and the MICP was skipped.
    pub local_hit: bool,
    /// MICP solves.
    pub micp_solves: usize,
    /// Collisions turned into rows.
    pub collisions_added: usize,
    /// Binaries of the last MICP once encoded (SOS2 grids and collision SOS1s).
    pub binaries: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Of which in MICP solves.
    pub micp_seconds: f64,
    /// Why the MICP ended without a proof either way (a solve stopped by a
    /// limit or numerical trouble, or the collision loop at its cap); `answer`
    /// is then `None` and proves nothing.
    pub unresolved: Option<String>,
    /// The last MICP solve stopped at [`IkOptions::node_limit`] (so the
    /// outcome is unresolved, and the same on every run).
    pub node_limited: bool,
    /// `answer` is the MICP's first answer, its collisions not looked at
    /// ([`IkRequest::refute_only`]): it proves only that the MICP without
    /// collision rows is feasible.
    pub collisions_unchecked: bool,
    /// The bodies that collided in the last MICP answer, when the call ends
    /// without a configuration (`f1_proximal / f2_proximal`, or a link and
    /// `object part K`); empty otherwise.
    #[serde(default)]
    pub colliding: Vec<String>,
    /// The joint reach ([`crate::reach::joint`]) proved the targets out of
    /// reach before any solve (`answer` is `None`).
    #[serde(default)]
    pub joint_refused: bool,
}

impl IkOutcome {
    /// Feasibility as far as it is proven: `Some(true)` with an answer,
    /// `Some(false)` proven infeasible, `None` unresolved.
    pub fn feasible(&self) -> Option<bool> {
        match (&self.answer, &self.unresolved) {
            (Some(_), _) => Some(true),
            (None, None) => Some(false),
            (None, Some(_)) => None,
        }
    }
}

/// Solves the IK of `gripper` reaching `targets` (object coordinates), free
/// of collisions with `object` (when given) and between fingers. A solve
/// that proves nothing either way is an outcome with `unresolved` set (see
/// [`IkOutcome::feasible`]), never an infeasible one.
///
/// ```no_run
/// use mixcone_grasp::{solve_grasp_ik, Contact, Gripper, IkRequest};
/// let g = Gripper::builtin("three-finger").unwrap();
/// let kin = g.forward(&g.mid()).unwrap();
/// let targets: Vec<Contact> = kin.tip_points.iter().zip(&kin.tip_normals)
///     .map(|(p, n)| Contact { point: *p, inward_normal: *n }).collect();
/// let outcome = solve_grasp_ik(&g, None, &targets, &IkRequest::default()).unwrap();
/// assert!(outcome.answer.is_some());
/// ```
pub fn solve_grasp_ik(
    gripper: &Gripper,
    object: Option<&Object>,
    targets: &[Contact],
    request: &IkRequest,
) -> Result<IkOutcome, GraspError> {
    let finger: Vec<FingerTarget> = targets.iter().map(|&c| FingerTarget::Point(c)).collect();
    let mut outcome = solve_node_ik(gripper, object, &finger, request, None)?;
    // an MICP answer at point targets: residuals with the best-fit translation
    if let (Some(a), false) = (&outcome.answer, outcome.exact) {
        outcome.answer = Some(answer_at(gripper, targets, a.joints.clone(), a.rotation)?);
    }
    Ok(outcome)
}

/// [`solve_grasp_ik`] for a BBNode's targets (points at leaves, spheres and
/// cones above), the local solve starting from `warm` first when given
/// (e.g. the parent BBNode's answer).
pub fn solve_node_ik(
    gripper: &Gripper,
    object: Option<&Object>,
    targets: &[FingerTarget],
    request: &IkRequest,
    warm: Option<&IkAnswer>,
) -> Result<IkOutcome, GraspError> {
    if request.directions == 0 {
        return Err(GraspError::input(
            "directions",
            "needs at least one separating direction per colliding pair",
        ));
    }
    let clock = Instant::now();
    let mut outcome = IkOutcome::nothing_run();
    let local = request.local.clone().map(|l| LocalOptions {
        eps: request.ik.eps,
        ..l
    });
    if let Some(l) = &local {
        let warm = warm.map(|a| Configuration {
            joints: a.joints.clone(),
            rotation: a.rotation,
            translation: a.translation,
        });
        if let Some(a) = solve_local(gripper, targets, object, warm.as_ref(), l)? {
            outcome.answer = Some(a);
            outcome.exact = true;
            outcome.local_hit = true;
            outcome.seconds = clock.elapsed().as_secs_f64();
            return Ok(outcome);
        }
    }
    let mut ik = IkModel::build_node(gripper, targets, &request.ik)?;
    let mut rows = CollisionRows::new(request.directions);
    let mut last: Option<Vec<f64>> = None;
    let polish = LocalOptions {
        starts: 1,
        ..local.unwrap_or(LocalOptions {
            eps: request.ik.eps,
            ..Default::default()
        })
    };
    let mut proven_infeasible = false;
    let mut micp_options = request.ik.clone();
    let mut previous: Option<Configuration> = None;
    while outcome.micp_solves < request.max_solves {
        if let Some(budget) = request.time_budget {
            let left = budget - clock.elapsed().as_secs_f64();
            if left <= 0.0 {
                outcome.unresolved = Some(format!("out of its {budget} s budget"));
                break;
            }
            micp_options.time_limit = Some(request.ik.time_limit.map_or(left, |t| t.min(left)));
        }
        outcome.micp_solves += 1;
        if request.ik.progress {
            eprintln!(
                "ik: MICP solve {} with {} collision rows, {:.1} s so far",
                outcome.micp_solves,
                outcome.collisions_added,
                clock.elapsed().as_secs_f64()
            );
        }
        let micp_clock = Instant::now();
        let solved = ik.solve_from(&micp_options, last.as_deref());
        outcome.micp_seconds += micp_clock.elapsed().as_secs_f64();
        let solved = match solved {
            Ok(s) => s,
            Err(e) => {
                outcome.node_limited = matches!(
                    e,
                    GraspError::Limit {
                        status: mixcone::Status::NodeLimit,
                        ..
                    }
                );
                outcome.unresolved = Some(e.to_string());
                break;
            }
        };
        let Some((values, _)) = solved else {
            proven_infeasible = true;
            break;
        };
        let config = ik.configuration(gripper, &values);
        if request.refute_only {
            outcome.answer = Some(reconstruction(config));
            outcome.collisions_unchecked = true;
            break;
        }
        if previous
            .as_ref()
            .is_some_and(|p| same_configuration(p, &config))
        {
            // The rows of the last collisions left the answer where it was:
            // its links, interpolated over the grid, are apart where the
            // exact ones collide, so more rows at the same witness points
            // change nothing.
            outcome.unresolved = Some(
                "the collision rows leave the MICP's answer unchanged \
                 (its interpolated links are apart where the exact ones collide)"
                    .into(),
            );
            break;
        }
        previous = Some(config.clone());
        if let Some(exact) = solve_local(gripper, targets, object, Some(&config), &polish)? {
            outcome.answer = Some(exact);
            outcome.exact = true;
            break;
        }
        let kin = gripper.forward(&config.joints)?;
        let hits = detect(gripper, object, &kin, &config.rotation, &config.translation);
        if hits.is_empty() {
            outcome.answer = Some(reconstruction(config));
            outcome.colliding.clear();
            break;
        }
        outcome.colliding = hits.iter().map(|h| colliding_pair(gripper, h)).collect();
        for h in &hits {
            rows.add(&mut ik, gripper, h)?;
            outcome.collisions_added += 1;
        }
        last = Some(rows.extend_start(values, ik.model.num_vars()));
    }
    outcome.binaries = ik.binaries()?;
    outcome.seconds = clock.elapsed().as_secs_f64();
    if outcome.answer.is_none() && outcome.unresolved.is_none() && !proven_infeasible {
        outcome.unresolved = Some(format!(
            "still colliding after {} MICP solves",
            request.max_solves
        ));
    }
    Ok(outcome)
}

impl IkOutcome {
    /// No answer and nothing solved: the outcome of a check that proves
    /// infeasibility before any solve (e.g. [`crate::reach::pair`]).
    pub fn nothing_run() -> IkOutcome {
        IkOutcome {
            answer: None,
            exact: false,
            local_hit: false,
            micp_solves: 0,
            collisions_added: 0,
            binaries: 0,
            seconds: 0.0,
            micp_seconds: 0.0,
            unresolved: None,
            node_limited: false,
            collisions_unchecked: false,
            colliding: Vec::new(),
            joint_refused: false,
        }
    }
}

/// The two bodies of a collision by name.
fn colliding_pair(gripper: &Gripper, hit: &crate::hand::collision::Hit) -> String {
    let link = |l: usize| gripper.links[l].name.as_str();
    match hit.pair {
        crate::hand::collision::Pair::LinkLink { a, b } => format!("{} / {}", link(a.0), link(b.0)),
        crate::hand::collision::Pair::LinkObject { link: l, part, .. } => {
            format!("{} / object part {part}", link(l))
        }
    }
}

/// An MICP answer as it is reconstructed from the grid (its residuals
/// against the exact constraints not computed: NaN).
fn reconstruction(config: Configuration) -> IkAnswer {
    IkAnswer {
        joints: config.joints,
        rotation: config.rotation,
        translation: config.translation,
        position_residual: f64::NAN,
        normal_residual: f64::NAN,
    }
}

/// Whether two configurations agree to within 1e-9 in every joint, rotation
/// entry and translation coordinate.
fn same_configuration(a: &Configuration, b: &Configuration) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + x.abs().max(y.abs()));
    a.joints.len() == b.joints.len()
        && a.joints.iter().zip(&b.joints).all(|(x, y)| close(*x, *y))
        && a.rotation
            .matrix()
            .iter()
            .zip(b.rotation.matrix().iter())
            .all(|(x, y)| close(*x, *y))
        && a.translation
            .iter()
            .zip(b.translation.iter())
            .all(|(x, y)| close(*x, *y))
}
