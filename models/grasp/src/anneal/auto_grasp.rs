//! Auto-grasp: from a posture, every finger's closing degrees of freedom
//! advance together towards their closing limits until the fingertip reaches
//! the object's surface (a contact, found by bisection) or another link of
//! the finger meets the object first (the finger stops there without a
//! fingertip contact). As in the planner's contact model, only fingertips
//! make contacts, and the fingertip link itself is not a collision body.

use nalgebra::{Point3, Rotation3, Vector3};

use crate::error::GraspError;
use crate::hand::collision::LinkShapes;
use crate::hand::gripper::Gripper;
use crate::object::Object;

/// Steps along each finger's closing path before bisection.
const STEPS: usize = 24;
/// Bisection halvings at a contact.
const HALVINGS: usize = 12;

/// The closing motion of one finger: its degrees of freedom with the limit
/// each moves towards, and the finger's links that may stop it.
#[derive(Clone, Debug, PartialEq)]
pub struct Closing {
    /// `(dof, closing limit)`.
    pub dofs: Vec<(usize, f64)>,
    /// The finger's links other than the fingertip link.
    pub blockers: Vec<usize>,
}

/// Each finger's closing motion: the degrees of freedom of the finger alone
/// (not shared with another finger) whose increase moves the fingertip
/// markedly (at least 0.2 of the finger's largest effect) towards or away
/// from the hand's axis at mid-range, each driven towards the limit that
/// brings the tip to the axis.
pub fn closing_motions(g: &Gripper) -> Result<Vec<Closing>, GraspError> {
    let mid = g.mid();
    let base = g.forward(&mid)?;
    let axis_distance = |p: &Point3<f64>| (p.x * p.x + p.y * p.y).sqrt();
    let shared = |d: usize| {
        (0..g.fingertips.len())
            .filter(|&f| g.finger_dofs(f).contains(&d))
            .count()
            > 1
    };
    let tips = g.tip_links();
    (0..g.fingertips.len())
        .map(|f| {
            let mut effects = Vec::new();
            for d in g.finger_dofs(f).into_iter().filter(|&d| !shared(d)) {
                let mut q = mid.clone();
                let h = 1e-4 * (g.dofs[d].upper - g.dofs[d].lower).max(1e-9);
                q[d] += h;
                let moved = axis_distance(&g.forward(&q)?.tip_points[f]);
                effects.push((d, (moved - axis_distance(&base.tip_points[f])) / h));
            }
            let largest = effects.iter().map(|e| e.1.abs()).fold(0.0, f64::max);
            let dofs = effects
                .into_iter()
                .filter(|e| largest > 0.0 && e.1.abs() >= 0.2 * largest)
                .map(|(d, e)| {
                    let limit = if e < 0.0 {
                        g.dofs[d].upper
                    } else {
                        g.dofs[d].lower
                    };
                    (d, limit)
                })
                .collect();
            let blockers = g
                .finger_chain(f)
                .into_iter()
                .filter(|l| !tips.contains(l))
                .collect();
            Ok(Closing { dofs, blockers })
        })
        .collect()
}

/// What closing the hand did.
#[derive(Clone, Debug, PartialEq)]
pub struct Closed {
    /// The posture after closing.
    pub joints: Vec<f64>,
    /// Per finger: its fingertip's contact point on the surface (object
    /// coordinates), `None` when the finger made no fingertip contact.
    pub contacts: Vec<Option<Point3<f64>>>,
}

/// Closes every finger from `posture` with the object placed by
/// `(rotation, translation)` in the palm frame.
pub fn close(
    gripper: &Gripper,
    shapes: &LinkShapes,
    object: &Object,
    motions: &[Closing],
    rotation: &Rotation3<f64>,
    translation: &Vector3<f64>,
    posture: &[f64],
) -> Result<Closed, GraspError> {
    let mut q = posture.to_vec();
    let mut contacts = vec![None; motions.len()];
    let to_object = |p: &Point3<f64>| Point3::from(rotation.inverse() * (p.coords - translation));
    let inside = |p: &Point3<f64>| {
        let p = to_object(p);
        object.parts.iter().any(|part| part.depth(&p) > 0.0)
    };
    for (f, motion) in motions.iter().enumerate() {
        if motion.dofs.is_empty() {
            continue;
        }
        let start = q.clone();
        let at = |s: f64| -> Vec<f64> {
            let mut v = start.clone();
            for &(d, limit) in &motion.dofs {
                v[d] = start[d] + s * (limit - start[d]);
            }
            v
        };
        // 0: free, 1: the fingertip inside, 2: another link of the finger in the object
        let state = |s: f64| -> Result<u8, GraspError> {
            let kin = gripper.forward(&at(s))?;
            if motion
                .blockers
                .iter()
                .any(|&l| shapes.link_hits_object(object, &kin, l, rotation, translation))
            {
                return Ok(2);
            }
            Ok(u8::from(inside(&kin.tip_points[f])))
        };
        if state(0.0)? != 0 {
            continue; // starts touching: no closing contact
        }
        let mut free = 0.0;
        let mut stop = None;
        for k in 1..=STEPS {
            let s = k as f64 / STEPS as f64;
            match state(s)? {
                0 => free = s,
                hit => {
                    stop = Some((s, hit));
                    break;
                }
            }
        }
        let Some((mut hit_at, kind)) = stop else {
            q = at(free);
            continue;
        };
        for _ in 0..HALVINGS {
            let mid = 0.5 * (free + hit_at);
            match state(mid)? {
                0 => free = mid,
                _ => hit_at = mid,
            }
        }
        q = at(free);
        if kind == 1 && state(hit_at)? == 1 {
            let kin = gripper.forward(&at(hit_at))?;
            contacts[f] = Some(to_object(&kin.tip_points[f]));
            q = at(hit_at);
        }
    }
    Ok(Closed {
        joints: q,
        contacts,
    })
}
