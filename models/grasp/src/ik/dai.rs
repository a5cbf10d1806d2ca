//! The formulation Liu et al. measure against (its Table II): the
//! global IK of Dai, Izatt and Tedrake ("Global inverse kinematics via
//! mixed-integer convex optimization", ISRR 2017 / IJRR 2019), for the same
//! gripper and targets.
//!
//! Every revolute joint's frame `J` and the object's rotation are 3 x 3
//! matrices of variables under the mixed-integer relaxation of SO(3):
//! each entry on a grid of `N` intervals of `[-1, 1]` (convex weights with an
//! SOS2, `ceil(log2 N)` binaries per entry once encoded); unit rows and
//! columns as `||row|| <= 1` (convex) and, for the non-convex side, the sum
//! of the squares' secants on the active intervals at least 1 (the secant is
//! above the square, so every rotation is feasible); orthogonal rows and columns and
//! `c0 x c1 = c2` through piecewise McCormick envelopes of the bilinear
//! terms (weights on the corners of the product grid whose marginals are the
//! two entries' weights, so that they lie in the active cell's envelope
//! without binaries of their own). The kinematics is linear in these
//! matrices: a child's frame is `J A` (the constant transform after the
//! joint), a joint keeps its axis (`J a = R_parent O a`), its limits are
//! the cone `||J u - R_parent O R(a, q_mid) u|| <= 2 sin(half range / 2)`
//! for a unit `u` normal to the axis, and positions chain linearly. The
//! targets are the same rows as in [`crate::ik::model::IkModel`]: Eq. 4 and Eq. 7.
//!
//! Every joint must be driven by its own degree of freedom with multiplier 1
//! (the 3-finger gripper); coupled joints (the Barrett) are refused.

use std::collections::HashMap;
use std::f64::consts::PI;

use mixcone::{Constraint, LinExpr, Model, ModelSolution, Var, VarDef};
use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};

use crate::error::GraspError;
use crate::hand::gripper::{Gripper, JointKind};
use crate::ik::model::{answer_at, IkAnswer, IkOptions, MicpAlgorithm};
use crate::ik::rows;
use crate::object::contact::Contact;

type Mat = [[LinExpr; 3]; 3];
type Vec3 = [LinExpr; 3];

/// A rotation matrix of variables under the mixed-integer SO(3) relaxation.
struct RelaxedRotation {
    entries: Mat,
}

struct Builder {
    m: Model,
    breakpoints: Vec<f64>,
    products: HashMap<(usize, usize), LinExpr>,
    /// Every entry grid's weights, by a global entry number.
    weights: Vec<Vec<Var>>,
}

fn err(e: mixcone::ModelError) -> GraspError {
    GraspError::model("Dai et al. IK model")(e)
}

fn constant(r: &Matrix3<f64>) -> Mat {
    std::array::from_fn(|i| std::array::from_fn(|j| LinExpr::from(r[(i, j)])))
}

/// `a * c` for a matrix of expressions and a constant matrix.
fn times(a: &Mat, c: &Matrix3<f64>) -> Mat {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).map(|k| c[(k, j)] * a[i][k].clone()).sum())
    })
}

/// `a * v` for a matrix of expressions and a constant vector.
fn apply(a: &Mat, v: &Vector3<f64>) -> Vec3 {
    std::array::from_fn(|i| (0..3).map(|k| v[k] * a[i][k].clone()).sum())
}

impl Builder {
    /// A new relaxed rotation; its entries get global numbers `9 r .. 9 r + 9`.
    fn rotation(&mut self) -> Result<(RelaxedRotation, usize), GraspError> {
        let first = self.weights.len();
        let mut grids = Vec::with_capacity(9);
        for _ in 0..9 {
            let g = self
                .m
                .add_grid(vec![self.breakpoints.clone()])
                .map_err(err)?;
            self.weights.push(g.weights().to_vec());
            grids.push(g);
        }
        let entries: Mat = std::array::from_fn(|i| {
            std::array::from_fn(|j| grids[3 * i + j].interpolate(|p| p[0]))
        });
        let squares: Vec<LinExpr> = grids
            .iter()
            .map(|g| g.interpolate(|p| p[0] * p[0]))
            .collect();
        for k in 0..3 {
            // unit rows and columns: secants of the squares sum to at least 1; the convex side as cones
            let row: LinExpr = (0..3).map(|j| squares[3 * k + j].clone()).sum();
            let col: LinExpr = (0..3).map(|i| squares[3 * i + k].clone()).sum();
            self.m.add(row.geq(1.0)).map_err(err)?;
            self.m.add(col.geq(1.0)).map_err(err)?;
            self.m
                .add(Constraint::soc(1.0, entries[k].clone()))
                .map_err(err)?;
            self.m
                .add(Constraint::soc(
                    1.0,
                    (0..3).map(|i| entries[i][k].clone()).collect::<Vec<_>>(),
                ))
                .map_err(err)?;
        }
        let e = |i: usize, j: usize| first + 3 * i + j;
        // orthogonal columns and rows
        for (a, b) in [(0, 1), (0, 2), (1, 2)] {
            let cols: LinExpr = (0..3)
                .map(|k| self.product(e(k, a), e(k, b)))
                .collect::<Result<Vec<_>, _>>()?
                .into_iter()
                .sum();
            let rows: LinExpr = (0..3)
                .map(|k| self.product(e(a, k), e(b, k)))
                .collect::<Result<Vec<_>, _>>()?
                .into_iter()
                .sum();
            self.m.add(cols.equals(0.0)).map_err(err)?;
            self.m.add(rows.equals(0.0)).map_err(err)?;
        }
        // c0 x c1 = c2
        for (i, row) in entries.iter().enumerate() {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            let cross = self.product(e(j, 0), e(k, 1))? - self.product(e(k, 0), e(j, 1))?;
            self.m
                .add((cross - row[2].clone()).equals(0.0))
                .map_err(err)?;
        }
        Ok((RelaxedRotation { entries }, first))
    }

    /// The piecewise McCormick envelope of the product of two entries.
    fn product(&mut self, a: usize, b: usize) -> Result<LinExpr, GraspError> {
        let key = (a.min(b), a.max(b));
        if let Some(p) = self.products.get(&key) {
            return Ok(p.clone());
        }
        let n = self.breakpoints.len();
        let mu = self
            .m
            .add_vars(n * n, VarDef::continuous().bounds(0.0, 1.0))
            .map_err(err)?;
        let (wa, wb) = (self.weights[key.0].clone(), self.weights[key.1].clone());
        for x in 0..n {
            let row: LinExpr = (0..n).map(|y| LinExpr::from(mu[x * n + y])).sum();
            self.m.add((row - wa[x]).equals(0.0)).map_err(err)?;
            let col: LinExpr = (0..n).map(|y| LinExpr::from(mu[y * n + x])).sum();
            self.m.add((col - wb[x]).equals(0.0)).map_err(err)?;
        }
        let p: LinExpr = (0..n)
            .flat_map(|x| (0..n).map(move |y| (x, y)))
            .map(|(x, y)| (mu[x * n + y], self.breakpoints[x] * self.breakpoints[y]))
            .collect();
        self.products.insert(key, p.clone());
        Ok(p)
    }
}

/// The Dai et al. model and what is needed to read a solution back.
pub struct DaiModel {
    /// The mixed-integer conic model.
    pub model: Model,
    object: RelaxedRotation,
    /// Per link: the frame's rotation as expressions (the palm's is constant).
    frames: Vec<Mat>,
}

fn rotation_of(p: &crate::hand::gripper::Pose) -> Matrix3<f64> {
    p.isometry().rotation.to_rotation_matrix().into_inner()
}

fn translation_of(p: &crate::hand::gripper::Pose) -> Vector3<f64> {
    Vector3::from(p.translation)
}

/// A unit vector normal to `a`.
fn normal_to(a: &Vector3<f64>) -> Vector3<f64> {
    crate::math::rotation::perpendiculars(a).0
}

impl DaiModel {
    /// The model of `gripper` reaching `targets` (one per finger, object coordinates).
    pub fn build(
        gripper: &Gripper,
        targets: &[Contact],
        options: &IkOptions,
    ) -> Result<DaiModel, GraspError> {
        options.check(gripper, targets.len())?;
        if let Some(l) =
            (0..gripper.links.len()).find(|&l| gripper.links[l].joint.kind != JointKind::Revolute)
        {
            return Err(GraspError::input(
                "formulation",
                format!(
                    "the Dai et al. formulation models turning joints only; link {} of {} slides",
                    gripper.links[l].name, gripper.name
                ),
            ));
        }
        let dofs = gripper.link_dofs();
        for (d, _) in gripper.dofs.iter().enumerate() {
            let driven: Vec<usize> = (0..gripper.links.len())
                .filter(|&l| dofs[l] == Some(d))
                .collect();
            if driven.len() != 1 || gripper.links[driven[0]].joint.multiplier != 1.0 {
                return Err(GraspError::input(
                    "formulation",
                    format!(
                        "the Dai et al. formulation needs every joint driven by its own degree of freedom; {} drives {} joints of {}",
                        gripper.dofs[d].name,
                        driven.len(),
                        gripper.name
                    ),
                ));
            }
        }
        let n = options.cells;
        let mut b = Builder {
            m: Model::new(),
            breakpoints: (0..=n).map(|i| -1.0 + 2.0 * i as f64 / n as f64).collect(),
            products: HashMap::new(),
            weights: Vec::new(),
        };
        let parents = gripper.parents();
        let axes = gripper.axes();
        let mut frames: Vec<Mat> = Vec::with_capacity(gripper.links.len());
        let mut origins: Vec<Vec3> = Vec::with_capacity(gripper.links.len());
        let mut reach: f64 = 0.0;
        let mut placement = Vec::new(); // rows added after the translation bound is known
        for (i, link) in gripper.links.iter().enumerate() {
            let j = &link.joint;
            let (rp, pp) = match parents[i] {
                Some(p) => (frames[p].clone(), origins[p].clone()),
                None => (
                    constant(&Matrix3::identity()),
                    std::array::from_fn(|_| LinExpr::new()),
                ),
            };
            let o = rotation_of(&j.origin);
            let a: &Unit<Vector3<f64>> = &axes[i];
            // the frame of the joint after its rotation
            let joint_frame: Mat = match dofs[i] {
                None => times(
                    &rp,
                    &(o * UnitQuaternion::from_axis_angle(a, j.offset)
                        .to_rotation_matrix()
                        .into_inner()),
                ),
                Some(d) => {
                    let (jr, _) = b.rotation()?;
                    let jm = jr.entries.clone();
                    // the axis is kept: J a = R_parent O a
                    let ja = apply(&jm, a);
                    let pa = apply(&rp, &(o * a.into_inner()));
                    for c in 0..3 {
                        b.m.add((ja[c].clone() - pa[c].clone()).equals(0.0))
                            .map_err(err)?;
                    }
                    // limits: the angle from mid-range within half the range
                    let (lo, hi) = (
                        gripper.dofs[d].lower + j.offset,
                        gripper.dofs[d].upper + j.offset,
                    );
                    let half = (0.5 * (hi - lo)).min(PI);
                    let mid = UnitQuaternion::from_axis_angle(a, 0.5 * (lo + hi))
                        .to_rotation_matrix()
                        .into_inner();
                    let u = normal_to(a);
                    let ju = apply(&jm, &u);
                    let pu = apply(&rp, &(o * mid * u));
                    b.m.add(Constraint::soc(
                        2.0 * (0.5 * half).sin(),
                        (0..3)
                            .map(|c| ju[c].clone() - pu[c].clone())
                            .collect::<Vec<_>>(),
                    ))
                    .map_err(err)?;
                    jm
                }
            };
            let origin = apply(&rp, &translation_of(&j.origin));
            let after = apply(&joint_frame, &translation_of(&j.after));
            origins.push(std::array::from_fn(|c| {
                pp[c].clone() + origin[c].clone() + after[c].clone()
            }));
            frames.push(times(&joint_frame, &rotation_of(&j.after)));
            reach += translation_of(&j.origin).norm() + translation_of(&j.after).norm();
        }
        let (object, _) = b.rotation()?;
        for (f, tip) in gripper.fingertips.iter().enumerate() {
            let l = gripper.tip_links()[f];
            let point = apply(&frames[l], &Vector3::from(tip.point));
            let tip_point: Vec3 = std::array::from_fn(|c| origins[l][c].clone() + point[c].clone());
            let tip_normal = apply(&frames[l], &Vector3::from(tip.normal));
            placement.push((f, tip_point, tip_normal));
            reach += Vector3::from(tip.point).norm();
        }
        let span = targets
            .iter()
            .map(|t| t.point.coords.norm())
            .fold(0.0, f64::max)
            + reach;
        let t = rows::translation(&mut b.m, span)?;
        for (f, tip_point, tip_normal) in placement {
            let target = &targets[f];
            let rp = apply(&object.entries, &target.point.coords);
            let rn = apply(&object.entries, &target.inward_normal.normalize());
            rows::tip_on_point(&mut b.m, f, &tip_point, &rp, &t)?;
            rows::normal_in_cone(
                &mut b.m,
                format!("finger{f}_normal"),
                &tip_normal,
                &rn,
                options.eps,
            )?;
        }
        b.m.minimize(LinExpr::from(0.0)).map_err(err)?;
        Ok(DaiModel {
            model: b.m,
            object,
            frames,
        })
    }

    /// Joint values, object pose and exact residuals from a solution's values:
    /// each joint's angle read from its relaxed frame against its parent's
    /// (both projected on SO(3)), the object's rotation projected on SO(3).
    pub fn reconstruct(
        &self,
        gripper: &Gripper,
        targets: &[Contact],
        values: &[f64],
    ) -> Result<IkAnswer, GraspError> {
        let numeric = |m: &Mat| -> Rotation3<f64> {
            let raw = Matrix3::from_fn(|i, j| m[i][j].value(values));
            Rotation3::from_matrix_eps(&raw, 1e-12, 200, Rotation3::identity())
        };
        let dofs = gripper.link_dofs();
        let parents = gripper.parents();
        let axes = gripper.axes();
        let mut joints = gripper.mid();
        for (i, link) in gripper.links.iter().enumerate() {
            let (Some(d), Some(p)) = (dofs[i], parents[i]) else {
                continue;
            };
            let j = &link.joint;
            let parent = numeric(&self.frames[p]).into_inner() * rotation_of(&j.origin);
            let frame = numeric(&self.frames[i]).into_inner() * rotation_of(&j.after).transpose();
            let m = parent.transpose() * frame;
            let a = axes[i].into_inner();
            let u = normal_to(&a);
            let mu = m * u;
            let q = a.dot(&u.cross(&mu)).atan2(u.dot(&mu));
            let (lo, hi) = (gripper.dofs[d].lower, gripper.dofs[d].upper);
            // the angle nearest the range, modulo 2 pi
            let centre = 0.5 * (lo + hi);
            let mut v = q - j.offset;
            v -= (2.0 * PI) * ((v - centre) / (2.0 * PI)).round();
            joints[d] = v.clamp(lo, hi);
        }
        let rotation = numeric(&self.object.entries);
        answer_at(gripper, targets, joints, rotation)
    }

    /// Binaries of the model once encoded.
    pub fn binaries(&self) -> Result<usize, GraspError> {
        crate::ik::model::encoded_binaries(&self.model, "Dai et al. IK model")
    }

    /// Solves with `options`' algorithm (`Auto`: outer approximation):
    /// `Some` when feasible, `None` when proven infeasible, an error
    /// without proof.
    pub fn solve(
        &self,
        options: &IkOptions,
    ) -> Result<Option<(Vec<f64>, ModelSolution)>, GraspError> {
        let mut options = options.clone();
        if options.algorithm == MicpAlgorithm::Auto {
            options.algorithm = MicpAlgorithm::Oa;
        }
        crate::ik::model::solve_model(&self.model, &options, None)
    }
}

/// Builds and solves the Dai et al. model (no collision rows).
pub fn solve_dai_ik(
    gripper: &Gripper,
    targets: &[Contact],
    options: &IkOptions,
) -> Result<Option<(IkAnswer, ModelSolution)>, GraspError> {
    let d = DaiModel::build(gripper, targets, options)?;
    match d.solve(options)? {
        Some((values, s)) => Ok(Some((d.reconstruct(gripper, targets, &values)?, s))),
        None => Ok(None),
    }
}
