//! The local, non-convex solve of the exact IK tried before the MICP
//! (Section V of Liu et al.): when it finds a configuration that meets
//! the targets exactly, within the joint limits and free of collisions, the
//! MICP is skipped.
//!
//! Projected Levenberg-Marquardt over the joint values, the object's
//! rotation (as an increment `exp(w) R` of the current one) and its
//! translation. The residuals are the exact constraints: `tip - (R p + t)`
//! at a point target, hinges `max(0, |tip - R c - t| - r)` for spheres and
//! `max(0, |n_tip - R m| - sqrt(eps))` for normals, and the total
//! penetration depth between links of different fingers and, when an object
//! is given, against its convex parts (with parry). The joint limits are
//! kept by projection, with an active set: a joint at a limit that the
//! step would push past it is held, and the step solved again over the
//! others (`Problem::bounded_step`); the projection alone would cut the
//! step the other joints need, and grasps at the edge of the hand's reach
//! have several joints at their limits. The Jacobian is by forward
//! differences (forward kinematics is cheap). Starts: the warm
//! start when one is given, then the mid-range and seeded random
//! configurations, each with the object placed by the Kabsch alignment of
//! the targets onto the fingertips.

use nalgebra::{DMatrix, DVector, Matrix3, Point3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::collision::LinkShapes;
use crate::hand::configuration::Configuration;
use crate::hand::gripper::Gripper;
use crate::ik::model::IkAnswer;
use crate::ik::target::FingerTarget;
use crate::math::rotation;
use crate::object::Object;

/// Options of the local solve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct LocalOptions {
    /// Normal threshold eps (squared chord) at a point target (default 0.05).
    pub eps: f64,
    /// Largest fingertip distance from its target, and largest penetration,
    /// that counts as met (default 1e-5, in the object's units).
    pub tolerance: f64,
    /// Starts tried (default 6): the warm start, mid-range, then random.
    pub starts: usize,
    /// Levenberg-Marquardt iterations per start (default 60).
    pub iterations: usize,
    /// Seed of the random starts.
    pub seed: u64,
}

impl Default for LocalOptions {
    fn default() -> Self {
        LocalOptions {
            eps: 0.05,
            tolerance: 1e-5,
            starts: 6,
            iterations: 60,
            seed: 0,
        }
    }
}

/// Margin inside the hinges, so that a converged point meets them strictly.
const HINGE_MARGIN: f64 = 0.95;

struct Problem<'a> {
    gripper: &'a Gripper,
    /// The gripper's link shapes, built once for the many collision queries.
    shapes: LinkShapes,
    targets: &'a [FingerTarget],
    object: Option<&'a Object>,
    eps: f64,
    limits: Vec<(f64, f64)>,
    /// Scale of the collision residual relative to the position residuals.
    collision_weight: f64,
}

impl Problem<'_> {
    /// The residual vector at a configuration (`None` when kinematics fails).
    fn residuals(&self, s: &Configuration) -> Option<Vec<f64>> {
        self.residuals_with(s, true)
    }

    /// [`Problem::residuals`], the collision residual taken as 0 without a
    /// query unless `collisions`.
    fn residuals_with(&self, s: &Configuration, collisions: bool) -> Option<Vec<f64>> {
        let kin = self.gripper.forward(&s.joints).ok()?;
        let mut r = Vec::with_capacity(6 * self.targets.len() + 1);
        let hinge = |x: f64| x.max(0.0);
        for (f, target) in self.targets.iter().enumerate() {
            let tip = kin.tip_points[f].coords;
            let normal = kin.tip_normals[f];
            match target {
                FingerTarget::Point(c) => {
                    let d = tip - (s.rotation * c.point.coords + s.translation);
                    r.extend(d.iter());
                    let nd = (normal - s.rotation * c.inward_normal.normalize()).norm();
                    r.push(hinge(nd - HINGE_MARGIN * self.eps.sqrt()));
                }
                FingerTarget::Region { spheres, cones } => {
                    for sphere in spheres {
                        let d = (tip - (s.rotation * sphere.center.coords + s.translation)).norm();
                        r.push(hinge(d - HINGE_MARGIN * sphere.radius2.sqrt()));
                    }
                    for cone in cones {
                        let nd = (normal - s.rotation * cone.axis.normalize()).norm();
                        r.push(hinge(nd - HINGE_MARGIN * cone.eps.sqrt()));
                    }
                }
            }
        }
        let depth2: f64 = if collisions {
            self.shapes
                .detect(self.object, &kin, &s.rotation, &s.translation)
                .iter()
                .map(|h| h.depth * h.depth)
                .sum()
        } else {
            0.0
        };
        r.push(self.collision_weight * depth2.sqrt());
        Some(r)
    }

    /// The configuration moved by `step` (joints, rotation increment, translation), joints projected.
    fn moved(&self, s: &Configuration, step: &DVector<f64>) -> Configuration {
        let d = s.joints.len();
        let joints = s
            .joints
            .iter()
            .zip(&self.limits)
            .enumerate()
            .map(|(i, (q, (lo, hi)))| (q + step[i]).clamp(*lo, *hi))
            .collect();
        let w = Vector3::new(step[d], step[d + 1], step[d + 2]);
        Configuration {
            joints,
            rotation: rotation::exp(&w) * s.rotation,
            translation: s.translation + Vector3::new(step[d + 3], step[d + 4], step[d + 5]),
        }
    }

    fn cost(r: &[f64]) -> f64 {
        r.iter().map(|x| x * x).sum()
    }

    /// The damped Gauss-Newton step at `s` with the joints held that sit
    /// at a limit the step would push them past: such a joint is taken out
    /// of the system and the step solved again over the others, so that
    /// the projection does not cut the step that the free joints need
    /// (the active set of a projected Newton method). `None` when the
    /// damped system is not positive definite.
    fn bounded_step(
        &self,
        s: &Configuration,
        jtj: &DMatrix<f64>,
        g: &DVector<f64>,
        lambda: f64,
    ) -> Option<DVector<f64>> {
        let n = jtj.nrows();
        let mut held = vec![false; n];
        loop {
            let mut a = jtj.clone();
            let mut rhs = g.clone();
            for k in 0..n {
                a[(k, k)] += lambda * (1.0 + jtj[(k, k)]);
            }
            for k in (0..n).filter(|&k| held[k]) {
                a.row_mut(k).fill(0.0);
                a.column_mut(k).fill(0.0);
                a[(k, k)] = 1.0;
                rhs[k] = 0.0;
            }
            let step = -a.cholesky()?.solve(&rhs);
            let mut newly_held = false;
            for (k, (q, &(lo, hi))) in s.joints.iter().zip(&self.limits).enumerate() {
                let outward = (*q <= lo && step[k] < 0.0) || (*q >= hi && step[k] > 0.0);
                if outward && !held[k] {
                    held[k] = true;
                    newly_held = true;
                }
            }
            if !newly_held {
                return Some(step);
            }
        }
    }

    /// Projected Levenberg-Marquardt from `s`.
    fn descend(&self, mut s: Configuration, iterations: usize, tolerance: f64) -> Configuration {
        let n = s.joints.len() + 6;
        let Some(mut r) = self.residuals(&s) else {
            return s;
        };
        let mut cost = Self::cost(&r);
        let mut lambda = 1e-3;
        let h = 1e-7;
        for _ in 0..iterations {
            if cost < tolerance * tolerance * 1e-2 {
                break;
            }
            let m = r.len();
            let mut jac = DMatrix::zeros(m, n);
            // free of penetration here, the collision residual is 0 in a
            // neighbourhood: its columns of the Jacobian need no queries
            let colliding = r.last().is_some_and(|&c| c > 0.0);
            for k in 0..n {
                let mut e = DVector::zeros(n);
                e[k] = h;
                let moved = self.moved(&s, &e);
                // a joint at its limit moves the other way
                let (moved, sign) =
                    if (0..s.joints.len()).contains(&k) && moved.joints[k] == s.joints[k] {
                        e[k] = -h;
                        (self.moved(&s, &e), -1.0)
                    } else {
                        (moved, 1.0)
                    };
                let Some(rk) = self.residuals_with(&moved, colliding) else {
                    return s;
                };
                for i in 0..m {
                    jac[(i, k)] = sign * (rk[i] - r[i]) / h;
                }
            }
            let rv = DVector::from_column_slice(&r);
            let jtj = jac.transpose() * &jac;
            let g = jac.transpose() * rv;
            let mut improved = false;
            for _ in 0..10 {
                let Some(step) = self.bounded_step(&s, &jtj, &g, lambda) else {
                    lambda *= 10.0;
                    continue;
                };
                let next = self.moved(&s, &step);
                if let Some(rn) = self.residuals(&next) {
                    let c = Self::cost(&rn);
                    if c < cost {
                        s = next;
                        r = rn;
                        cost = c;
                        lambda = (lambda * 0.3).max(1e-9);
                        improved = true;
                        break;
                    }
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        s
    }
}

/// The object pose `(R, t)` that best places `points` (object frame) onto
/// `tips` (palm frame), with the normals `normals` onto `tip_normals`
/// weighted by `scale` (Kabsch's method).
fn kabsch(
    points: &[Point3<f64>],
    normals: &[Vector3<f64>],
    tips: &[Point3<f64>],
    tip_normals: &[Vector3<f64>],
    scale: f64,
) -> (Rotation3<f64>, Vector3<f64>) {
    let k = points.len().max(1) as f64;
    let pc = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / k;
    let xc = tips.iter().map(|p| p.coords).sum::<Vector3<f64>>() / k;
    let mut h = Matrix3::zeros();
    for (p, x) in points.iter().zip(tips) {
        h += (p.coords - pc) * (x.coords - xc).transpose();
    }
    for (n, m) in normals.iter().zip(tip_normals) {
        h += scale * scale * n * m.transpose();
    }
    // bounded iterations: nalgebra's unbounded SVD can fail to converge on
    // degenerate matrices (e.g. two targets with normals along their axis)
    let Some(svd) = h.try_svd(true, true, 1e-14, 1000) else {
        return (Rotation3::identity(), xc - pc);
    };
    let (Some(u), Some(vt)) = (svd.u, svd.v_t) else {
        return (Rotation3::identity(), xc - pc);
    };
    let mut d = Matrix3::identity();
    if (vt.transpose() * u.transpose()).determinant() < 0.0 {
        d[(2, 2)] = -1.0;
    }
    let r = Rotation3::from_matrix_eps(
        &(vt.transpose() * d * u.transpose()),
        1e-12,
        100,
        Rotation3::identity(),
    );
    (r, xc - r * pc)
}

/// A representative point and normal of a target (its point, or its
/// innermost sphere's centre and cone's axis).
fn anchor(t: &FingerTarget) -> (Point3<f64>, Vector3<f64>) {
    match t {
        FingerTarget::Point(c) => (c.point, c.inward_normal.normalize()),
        FingerTarget::Region { spheres, cones } => (
            spheres
                .first()
                .map(|s| s.center)
                .unwrap_or_else(Point3::origin),
            cones
                .first()
                .map(|c| c.axis.normalize())
                .unwrap_or_else(Vector3::z),
        ),
    }
}

/// The exact IK by local search: `Some` configuration that meets every
/// target (within `tolerance`, normals within eps), the joint limits and (with
/// `object`) is free of collisions; `None` when no start converged — which
/// proves nothing (the MICP decides then).
pub fn solve_local(
    gripper: &Gripper,
    targets: &[FingerTarget],
    object: Option<&Object>,
    warm: Option<&Configuration>,
    options: &LocalOptions,
) -> Result<Option<IkAnswer>, GraspError> {
    let problem = Problem::new(gripper, targets, object, options)?;
    let mut starts: Vec<Configuration> = warm.into_iter().cloned().collect();
    for i in 0..options.starts.saturating_sub(starts.len()) {
        let joints = if i == 0 {
            gripper.mid()
        } else {
            gripper.random(options.seed.wrapping_add(i as u64))
        };
        starts.push(problem.aligned_start(joints)?);
    }
    problem.first_passing(starts, options)
}

impl<'a> Problem<'a> {
    /// The local solve's problem, one target per finger.
    fn new(
        gripper: &'a Gripper,
        targets: &'a [FingerTarget],
        object: Option<&'a Object>,
        options: &LocalOptions,
    ) -> Result<Problem<'a>, GraspError> {
        let k = gripper.fingertips.len();
        if targets.len() != k {
            return Err(GraspError::input(
                "targets",
                format!(
                    "gripper {} has {k} fingers, got {}",
                    gripper.name,
                    targets.len()
                ),
            ));
        }
        Ok(Problem {
            gripper,
            shapes: LinkShapes::new(gripper),
            targets,
            object,
            eps: options.eps,
            limits: gripper.limits(),
            collision_weight: 10.0,
        })
    }

    /// A start at `joints`, the object placed by the Kabsch alignment of
    /// the targets onto the fingertips.
    fn aligned_start(&self, joints: Vec<f64>) -> Result<Configuration, GraspError> {
        let scale = self.object.map(|o| o.r_max).unwrap_or(0.05).max(1e-6);
        let (points, normals): (Vec<_>, Vec<_>) = self.targets.iter().map(anchor).unzip();
        let kin = self.gripper.forward(&joints)?;
        let (r, t) = kabsch(&points, &normals, &kin.tip_points, &kin.tip_normals, scale);
        Ok(Configuration {
            joints,
            rotation: r,
            translation: t,
        })
    }

    /// The descent from each start in turn, until one meets every exact
    /// constraint.
    fn first_passing(
        &self,
        starts: Vec<Configuration>,
        options: &LocalOptions,
    ) -> Result<Option<IkAnswer>, GraspError> {
        for start in starts {
            let s = self.descend(start, options.iterations, options.tolerance);
            if let Some(answer) = accept(self, &s, options)? {
                return Ok(Some(answer));
            }
        }
        Ok(None)
    }
}

/// The answer at `s` when it meets every exact constraint.
fn accept(
    problem: &Problem<'_>,
    s: &Configuration,
    options: &LocalOptions,
) -> Result<Option<IkAnswer>, GraspError> {
    let kin = problem.gripper.forward(&s.joints)?;
    let mut position_residual: f64 = 0.0;
    let mut normal_residual: f64 = 0.0;
    for (f, target) in problem.targets.iter().enumerate() {
        let tip = kin.tip_points[f].coords;
        let normal = kin.tip_normals[f];
        match target {
            FingerTarget::Point(c) => {
                position_residual = position_residual
                    .max((tip - (s.rotation * c.point.coords + s.translation)).norm());
                let nd = (normal - s.rotation * c.inward_normal.normalize()).norm_squared();
                normal_residual = normal_residual.max(nd);
                if nd > options.eps {
                    return Ok(None);
                }
            }
            FingerTarget::Region { spheres, cones } => {
                for sphere in spheres {
                    let d = (tip - (s.rotation * sphere.center.coords + s.translation)).norm();
                    position_residual = position_residual.max((d - sphere.radius2.sqrt()).max(0.0));
                }
                for cone in cones {
                    let nd = (normal - s.rotation * cone.axis.normalize()).norm_squared();
                    if nd > cone.eps {
                        return Ok(None);
                    }
                    normal_residual = normal_residual.max(nd);
                }
            }
        }
    }
    if position_residual > options.tolerance {
        return Ok(None);
    }
    let hits = problem
        .shapes
        .detect(problem.object, &kin, &s.rotation, &s.translation);
    if hits.iter().any(|h| h.depth > options.tolerance) {
        return Ok(None);
    }
    Ok(Some(IkAnswer {
        joints: s.joints.clone(),
        rotation: s.rotation,
        translation: s.translation,
        position_residual,
        normal_residual,
    }))
}
