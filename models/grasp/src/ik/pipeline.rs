//! The IK as the planner runs it: the local exact solve first (Section V),
//! then the MICP with lazy collision rows (Sections IV-C to IV-F, Algorithm
//! 4), each MICP answer polished by the local solve from its configuration.

use std::sync::Arc;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::collision::detect;
use crate::hand::configuration::Configuration;
use crate::hand::gripper::Gripper;
use crate::ik::collision_rows::{CollisionRows, ExactPose};
use crate::ik::local::{solve_local, LocalOptions};
use crate::ik::model::{answer_at, IkAnswer, IkModel, IkOptions};
use crate::ik::outcome::{Found, IkOutcome, IkVerdict, Refutation, Unresolved};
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
    /// MICP answer ends the call, colliding or not, as a
    /// [`Found::Relaxation`]. Without its collision rows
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

/// Solves the IK of `gripper` reaching `targets` (object coordinates), free
/// of collisions with `object` (when given) and between fingers. A solve
/// that proves nothing either way is an [`IkVerdict::Unresolved`]
/// outcome, never an infeasible one.
///
/// ```no_run
/// use mixcone_grasp::{solve_grasp_ik, Contact, Gripper, IkRequest};
/// let g = Gripper::builtin("three-finger").unwrap();
/// let kin = g.forward(&g.mid()).unwrap();
/// let targets: Vec<Contact> = kin.tip_points.iter().zip(&kin.tip_normals)
///     .map(|(p, n)| Contact { point: *p, inward_normal: *n }).collect();
/// let outcome = solve_grasp_ik(&g, None, &targets, &IkRequest::default()).unwrap();
/// assert!(outcome.answer().is_some());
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
    if let IkVerdict::Feasible {
        answer,
        by: Found::Micp | Found::Relaxation,
    } = &mut outcome.verdict
    {
        *answer = answer_at(gripper, targets, answer.joints.clone(), answer.rotation)?;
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
    check_directions(request)?;
    if let Some(found) = solve_node_local(gripper, object, targets, request, warm)? {
        return Ok(found);
    }
    solve_node_micp(gripper, object, targets, request)
}

/// A request's separating directions: at least one per colliding pair.
fn check_directions(request: &IkRequest) -> Result<(), GraspError> {
    if request.directions == 0 {
        return Err(GraspError::input(
            "directions",
            "needs at least one separating direction per colliding pair",
        ));
    }
    Ok(())
}

/// `request.local` with the MICP's eps (`None` when no local solve is asked for).
fn local_options(request: &IkRequest) -> Option<LocalOptions> {
    request.local.clone().map(|l| LocalOptions {
        eps: request.ik.eps,
        ..l
    })
}

/// The rest of [`solve_node_ik`] after its local solve: the MICP and its
/// collision loop (Algorithm 4), each answer polished by one local solve
/// with `request.local`'s options (the defaults without).
pub fn solve_node_micp(
    gripper: &Gripper,
    object: Option<&Object>,
    targets: &[FingerTarget],
    request: &IkRequest,
) -> Result<IkOutcome, GraspError> {
    check_directions(request)?;
    let clock = Instant::now();
    let polish = LocalOptions {
        starts: 1,
        ..local_options(request).unwrap_or(LocalOptions {
            eps: request.ik.eps,
            ..Default::default()
        })
    };
    let mut outcome = collision_loop(gripper, object, targets, request, &polish, &clock)?;
    outcome.seconds = clock.elapsed().as_secs_f64();
    Ok(outcome)
}

/// The first step of [`solve_node_ik`] alone: the local exact solve from
/// `warm` when `request.local` asks for it, its feasible outcome when it
/// meets the targets exactly, `None` otherwise (and without a local solve).
/// A caller with a cheaper refutation than the MICP runs it between this
/// and [`solve_node_micp`].
///
/// ```
/// use mixcone_grasp::ik::pipeline::solve_node_local;
/// use mixcone_grasp::{Contact, FingerTarget, Gripper, IkRequest};
/// use nalgebra::{Point3, Vector3};
/// let g = Gripper::builtin("three-finger").unwrap();
/// // three contacts a metre apart: no configuration reaches them
/// let far: Vec<FingerTarget> = (0..3)
///     .map(|i| FingerTarget::Point(Contact {
///         point: Point3::new(i as f64, 0.0, 0.0),
///         inward_normal: Vector3::x(),
///     }))
///     .collect();
/// let request = IkRequest::default();
/// assert!(solve_node_local(&g, None, &far, &request, None).unwrap().is_none());
/// // without a local solve asked for, nothing is tried
/// let micp_only = IkRequest { local: None, ..request };
/// assert!(solve_node_local(&g, None, &far, &micp_only, None).unwrap().is_none());
/// ```
pub fn solve_node_local(
    gripper: &Gripper,
    object: Option<&Object>,
    targets: &[FingerTarget],
    request: &IkRequest,
    warm: Option<&IkAnswer>,
) -> Result<Option<IkOutcome>, GraspError> {
    let clock = Instant::now();
    let Some(local) = local_options(request) else {
        return Ok(None);
    };
    let found = local_first(gripper, object, targets, warm, &local)?;
    Ok(found.map(|answer| {
        let mut outcome = IkOutcome::without_solve(IkVerdict::Feasible {
            answer,
            by: Found::Local,
        });
        outcome.seconds = clock.elapsed().as_secs_f64();
        outcome
    }))
}

/// The local exact solve from `warm` (Section V of Liu et al.).
fn local_first(
    gripper: &Gripper,
    object: Option<&Object>,
    targets: &[FingerTarget],
    warm: Option<&IkAnswer>,
    options: &LocalOptions,
) -> Result<Option<IkAnswer>, GraspError> {
    let warm = warm.map(|a| Configuration {
        joints: a.joints.clone(),
        rotation: a.rotation,
        translation: a.translation,
    });
    solve_local(gripper, targets, object, warm.as_ref(), options)
}

/// Algorithm 4 of Liu et al.: the MICP, then the exact collision queries
/// at its answer, the rows of Eqs. 9-10 for every collision, and the MICP
/// again from the last answer, until an answer is free of collisions (or
/// polishes to an exact one), the MICP is infeasible, or a cap or limit
/// ends the loop without proof. An answer the rows leave in place (the
/// model's interpolated links apart where the exact ones collide) gets the
/// rows again, asking for the depth plus the model's error at it.
fn collision_loop(
    gripper: &Gripper,
    object: Option<&Object>,
    targets: &[FingerTarget],
    request: &IkRequest,
    polish: &LocalOptions,
    clock: &Instant,
) -> Result<IkOutcome, GraspError> {
    let mut ik = IkModel::build_node(gripper, targets, &request.ik)?;
    let mut rows = CollisionRows::new(request.directions);
    let mut outcome = IkOutcome::without_solve(IkVerdict::Unresolved {
        why: Unresolved::CollisionCap {
            solves: request.max_solves,
        },
    });
    let mut last: Option<Vec<f64>> = None;
    let mut micp_options = request.ik.clone();
    let mut previous: Option<Configuration> = None;
    let mut last_rows_beyond_error = false;
    while outcome.micp_solves < request.max_solves {
        if let Some(budget) = request.time_budget {
            let left = budget - clock.elapsed().as_secs_f64();
            if left <= 0.0 {
                outcome.verdict = IkVerdict::Unresolved {
                    why: Unresolved::Budget { seconds: budget },
                };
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
        let micp_seconds = micp_clock.elapsed().as_secs_f64();
        outcome.micp_seconds += micp_seconds;
        if outcome.micp_solves == 1 {
            outcome.first_micp_seconds = micp_seconds;
        }
        let values = match solved {
            Ok(Some((values, _))) => values,
            Ok(None) => {
                outcome.verdict = IkVerdict::Infeasible {
                    by: Refutation::Micp,
                };
                break;
            }
            Err(e) if e.is_unproven_solve() => {
                outcome.verdict = IkVerdict::Unresolved {
                    why: Unresolved::Solve(Arc::new(e)),
                };
                break;
            }
            Err(e) => return Err(e),
        };
        let config = ik.configuration(gripper, &values);
        if request.refute_only {
            outcome.verdict = IkVerdict::Feasible {
                answer: reconstruction(config),
                by: Found::Relaxation,
            };
            break;
        }
        let repeated = previous
            .as_ref()
            .is_some_and(|p| same_configuration(p, &config));
        if repeated && last_rows_beyond_error {
            // even rows beyond the model's error left the answer where it was
            outcome.verdict = IkVerdict::Unresolved {
                why: Unresolved::Stalled,
            };
            break;
        }
        previous = Some(config.clone());
        // a repeated answer failed its polish already
        if !repeated {
            if let Some(exact) = solve_local(gripper, targets, object, Some(&config), polish)? {
                outcome.verdict = IkVerdict::Feasible {
                    answer: exact,
                    by: Found::Polished,
                };
                break;
            }
        }
        let kin = gripper.forward(&config.joints)?;
        let hits = detect(gripper, object, &kin, &config.rotation, &config.translation);
        if hits.is_empty() {
            outcome.verdict = IkVerdict::Feasible {
                answer: reconstruction(config),
                by: Found::Micp,
            };
            break;
        }
        outcome.colliding = hits.iter().map(|h| colliding_pair(gripper, h)).collect();
        // A repeated answer: the rows left it where it was, its links,
        // interpolated over the grid, apart where the exact ones collide.
        // Its hits get rows asking for the depth plus the model's error.
        let exact = ExactPose {
            values: &values,
            configuration: &config,
            kin: &kin,
        };
        for h in &hits {
            if repeated {
                rows.add_beyond_model_error(&mut ik, gripper, h, &exact)?;
            } else {
                rows.add(&mut ik, gripper, h)?;
            }
            outcome.collisions_added += 1;
        }
        last_rows_beyond_error = repeated;
        last = Some(rows.extend_start(values, ik.model.num_vars()));
    }
    if outcome.feasible() == Some(true) {
        outcome.colliding.clear();
    }
    outcome.binaries = ik.binaries()?;
    Ok(outcome)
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
