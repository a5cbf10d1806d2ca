//! The gripper IK as a mixed-integer conic model in the DSL (Section IV-C of
//! Liu et al.), for a leaf BBNode: one target point and inward normal per
//! finger.
//!
//! The palm is fixed; the object moves by `(R, t)`. `R` is a convex
//! combination over a grid of rotation vectors in `[-pi, pi]^3` of their
//! rotations (Eq. 3); each finger's fingertip point and normal are convex
//! combinations over the grid of its joint ranges of their forward
//! kinematics (Eqs. 1-2). Both are the DSL's grid of weights with an SOS2 on
//! every axis marginal, so a model needs `ceil(log2 N)` binaries per grid axis:
//! `12 ceil(log2 N)` for the 3-finger gripper. A dof shared by two fingers
//! (the Barrett spread) gets equal marginals on both fingers' grids. The
//! targets then are Eq. 4 (`tip_i = R p_i + t`, linear) and Eq. 7
//! (`||n_tip_i - R n_i||^2 <= eps`, a second-order cone).

use std::f64::consts::PI;

use mixcone::{Grid, LinExpr, Model, ModelSolution, SosEncoding, Status, Var, VarDef};
use nalgebra::{Point3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::GraspError;
use crate::hand::gripper::Gripper;
use crate::ik::rows;
use crate::ik::target::FingerTarget;
use crate::math::rotation;
use crate::object::contact::Contact;

/// Options of the IK model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct IkOptions {
    /// Grid cells per axis, N (default 2).
    pub cells: usize,
    /// Normal threshold eps of Eq. 7 (squared chord; default 0.05).
    pub eps: f64,
    /// The mixed-integer conic algorithm (default: [`MicpAlgorithm::Auto`]).
    pub algorithm: MicpAlgorithm,
    /// Seconds per solve (default none). A solve stopped by it is an error,
    /// never taken for infeasible.
    pub time_limit: Option<f64>,
    /// Most branch-and-bound nodes per solve (default none); like the time
    /// limit, a solve stopped by it proves nothing.
    pub node_limit: Option<u64>,
    /// Progress of each solve on stderr (default false).
    pub progress: bool,
    /// How the rotation grid's and the joints' SOS2 sets are encoded
    /// (default: [`SosEncoding::Auto`], the logarithmic encoding; see
    /// `docs/results/ik-encodings.md`).
    pub encoding: SosEncoding,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            cells: 2,
            eps: 0.05,
            algorithm: MicpAlgorithm::Auto,
            time_limit: None,
            node_limit: None,
            progress: false,
            encoding: SosEncoding::Auto,
        }
    }
}

impl IkOptions {
    /// One target per finger and at least one cell per axis.
    pub(crate) fn check(&self, gripper: &Gripper, targets: usize) -> Result<(), GraspError> {
        let k = gripper.fingertips.len();
        if targets != k {
            return Err(GraspError::input(
                "targets",
                format!(
                    "gripper {} has {k} fingers, got {targets} targets",
                    gripper.name
                ),
            ));
        }
        if self.cells < 1 {
            return Err(GraspError::input(
                "cells",
                "need at least one cell per axis",
            ));
        }
        Ok(())
    }
}

/// Which of mixcone's mixed-integer conic algorithms solves the IK models.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MicpAlgorithm {
    /// For our formulation, branch-and-bound at every grid size: with the
    /// logarithmic encoding's bits branched on from the highest down, the
    /// fastest in `docs/results/ik-table2.md` at N = 2, 4 and 8, and in the
    /// planner's checks. For Dai et al.'s formulation, outer approximation.
    #[default]
    Auto,
    /// Branch-and-bound over Clarabel relaxations.
    Bnb,
    /// Outer approximation over a HiGHS master.
    Oa,
    /// Single-tree outer approximation: one tree over warm HiGHS LPs.
    OaTree,
    /// Branch-and-bound and the single tree raced on two threads
    /// ([`mixcone::backends::race`]): the same answer on every run.
    Race,
}

impl MicpAlgorithm {
    /// The backend that solves our formulation's model (`Auto` resolved as
    /// [`MicpAlgorithm::Auto`] says).
    ///
    /// ```
    /// use mixcone_grasp::MicpAlgorithm;
    /// assert_eq!(MicpAlgorithm::Auto.backend().name(), "bnb");
    /// assert_eq!(MicpAlgorithm::Race.backend().name(), "race");
    /// ```
    pub fn backend(self) -> Box<dyn mixcone::Backend> {
        match self {
            MicpAlgorithm::Auto | MicpAlgorithm::Bnb => mixcone::backends::branch_and_bound(),
            MicpAlgorithm::Oa => mixcone::backends::outer_approximation(),
            MicpAlgorithm::OaTree => mixcone::backends::single_tree_outer_approximation(),
            MicpAlgorithm::Race => mixcone::backends::race(),
        }
    }
}

/// The model and the handles needed to read a solution back.
pub struct IkModel {
    /// The mixed-integer conic model.
    pub model: Model,
    rotation_grid: Grid,
    /// Per finger: the dofs on its chain and their grid (none without dofs).
    pub(crate) finger_grids: Vec<(Vec<usize>, Option<Grid>)>,
    /// The object's rotation as 3 x 3 expressions.
    pub(crate) r: Vec<Vec<LinExpr>>,
    /// The object's translation.
    pub(crate) t: [Var; 3],
    /// The bound on each translation coordinate.
    pub(crate) span: f64,
    /// The mid-range configuration (dofs off a finger's chain take it).
    pub(crate) mid: Vec<f64>,
}

/// A configuration read back from a solution, with the residuals of the
/// exact (unrelaxed) constraints there.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct IkAnswer {
    /// The gripper's independent joint values.
    pub joints: Vec<f64>,
    /// The object's rotation (on SO(3): `exp` of the interpolated rotation vector).
    pub rotation: Rotation3<f64>,
    /// The object's translation.
    pub translation: Vector3<f64>,
    /// Largest distance between a fingertip and its target `R p + t`.
    pub position_residual: f64,
    /// Largest `||n_tip - R n||^2` over the fingers.
    pub normal_residual: f64,
}

fn axis(lower: f64, upper: f64, cells: usize) -> Vec<f64> {
    (0..=cells)
        .map(|d| lower * (1.0 - d as f64 / cells as f64) + upper * (d as f64 / cells as f64))
        .collect()
}

impl IkModel {
    /// The IK model of `gripper` reaching `targets` (one per finger, in object coordinates).
    pub fn build(
        gripper: &Gripper,
        targets: &[Contact],
        options: &IkOptions,
    ) -> Result<IkModel, GraspError> {
        let node_targets: Vec<FingerTarget> =
            targets.iter().map(|&c| FingerTarget::Point(c)).collect();
        IkModel::build_node(gripper, &node_targets, options)
    }

    /// The IK model of a BBNode: one [`FingerTarget`] per finger. Built in
    /// the paper's order: the object's rotation (Eq. 3), each finger's grid
    /// (Eqs. 1-2), the translation, each finger's target rows (Eqs. 4 and
    /// 7 at a leaf, 6 and 8 above), and the dofs two fingers share.
    pub fn build_node(
        gripper: &Gripper,
        targets: &[FingerTarget],
        options: &IkOptions,
    ) -> Result<IkModel, GraspError> {
        check_inputs(gripper, targets, options)?;
        let n = options.cells;
        let mut m = Model::new();
        let (rotation_grid, r) = object_rotation(&mut m, n)?;
        let fingers = (0..gripper.fingertips.len())
            .map(|f| FingerGrid::build(&mut m, gripper, f, n))
            .collect::<Result<Vec<_>, _>>()?;
        let reach = fingers.iter().map(|g| g.reach).fold(0.0, f64::max);
        // the translation: within the reach of every fingertip from every target
        let span = targets.iter().map(FingerTarget::reach).fold(0.0, f64::max) + reach;
        let t = rows::translation(&mut m, span)?;
        for (f, target) in targets.iter().enumerate() {
            target_rows(&mut m, f, target, &fingers[f], &r, &t, options.eps)?;
        }
        shared_dofs(&mut m, &fingers, n)?;
        m.minimize(LinExpr::from(0.0))
            .map_err(GraspError::model("IK model"))?;
        Ok(IkModel {
            model: m,
            rotation_grid,
            finger_grids: fingers.into_iter().map(|g| (g.dofs, g.grid)).collect(),
            r,
            t,
            span,
            mid: gripper.mid(),
        })
    }

    /// The configuration a solution's values stand for: joints from the grid
    /// weights (clamped to the limits), the rotation `exp` of the
    /// interpolated rotation vector, the model's translation.
    pub fn configuration(
        &self,
        gripper: &Gripper,
        values: &[f64],
    ) -> crate::hand::configuration::Configuration {
        let value = |e: &LinExpr| e.value(values);
        let mut joints = gripper.mid();
        for (dofs, g) in &self.finger_grids {
            let Some(g) = g else { continue };
            for (a, &d) in dofs.iter().enumerate() {
                joints[d] = value(&g.interpolate(|p| p[a]));
            }
        }
        for (j, (lo, hi)) in joints.iter_mut().zip(gripper.limits()) {
            *j = j.clamp(lo, hi);
        }
        let w = Vector3::from_fn(|c, _| value(&self.rotation_grid.interpolate(|p| p[c])));
        crate::hand::configuration::Configuration {
            joints,
            rotation: rotation::exp(&w),
            translation: Vector3::from_fn(|c, _| values[self.t[c].index()]),
        }
    }

    /// Joint values, object pose and exact residuals from a solution's values.
    pub fn reconstruct(
        &self,
        gripper: &Gripper,
        targets: &[Contact],
        values: &[f64],
    ) -> Result<IkAnswer, GraspError> {
        let c = self.configuration(gripper, values);
        answer_at(gripper, targets, c.joints, c.rotation)
    }
}

/// The answer at joint values and an object rotation: the translation that
/// best places the targets, and the exact residuals there.
pub(crate) fn answer_at(
    gripper: &Gripper,
    targets: &[Contact],
    joints: Vec<f64>,
    rotation: Rotation3<f64>,
) -> Result<IkAnswer, GraspError> {
    let kin = gripper.forward(&joints)?;
    let translation = targets
        .iter()
        .zip(&kin.tip_points)
        .map(|(t, tip)| tip.coords - rotation * t.point.coords)
        .sum::<Vector3<f64>>()
        / targets.len().max(1) as f64;
    let position_residual = targets
        .iter()
        .zip(&kin.tip_points)
        .map(|(t, tip)| (tip.coords - (rotation * t.point.coords + translation)).norm())
        .fold(0.0, f64::max);
    let normal_residual = targets
        .iter()
        .zip(&kin.tip_normals)
        .map(|(t, n)| (n - rotation * t.inward_normal.normalize()).norm_squared())
        .fold(0.0, f64::max);
    Ok(IkAnswer {
        joints,
        rotation,
        translation,
        position_residual,
        normal_residual,
    })
}

/// Binaries of `model` once encoded (logarithmic SOS encodings).
pub(crate) fn encoded_binaries(model: &Model, what: &str) -> Result<usize, GraspError> {
    Ok(encoded_integers(model, SosEncoding::Auto, what)?.0)
}

/// Binaries and general integers of `model` once encoded with `encoding`.
pub(crate) fn encoded_integers(
    model: &Model,
    encoding: SosEncoding,
    what: &str,
) -> Result<(usize, usize), GraspError> {
    let options = mixcone::EncodingOptions {
        sos: encoding,
        ..Default::default()
    };
    let encoded = model
        .encode(&options)
        .map_err(|source| GraspError::Encode {
            what: what.into(),
            source,
        })?;
    let stats = encoded.model.stats();
    Ok((stats.binaries, stats.integers))
}

/// Solves a feasibility model with `options`' algorithm and time limit,
/// from `start` when given: `Some` with the values when optimal, `None`
/// when proven infeasible, an error when the solve ends without proof.
pub(crate) fn solve_model(
    model: &Model,
    options: &IkOptions,
    start: Option<&[f64]>,
) -> Result<Option<(Vec<f64>, ModelSolution)>, GraspError> {
    let unproven = |status| GraspError::Unproven {
        what: "IK".into(),
        status,
    };
    let solve_options = mixcone::SolveOptions {
        time_limit: options.time_limit,
        node_limit: options.node_limit,
        progress: options.progress,
        ..Default::default()
    };
    let backend = options.algorithm.backend();
    let encoding = mixcone::EncodingOptions {
        sos: options.encoding,
        ..Default::default()
    };
    let s = model
        .solve_configured(Some(backend.as_ref()), &solve_options, &encoding, start)
        .map_err(GraspError::solve("IK"))?;
    match s.status {
        Status::Optimal => {
            let values = s.values.clone().ok_or_else(|| unproven(Status::Optimal))?;
            Ok(Some((values, s)))
        }
        Status::Infeasible => Ok(None),
        status @ (Status::TimeLimit | Status::NodeLimit) => Err(GraspError::Limit {
            what: "IK".into(),
            status,
        }),
        other => Err(unproven(other)),
    }
}

impl IkModel {
    /// Solves the model with `options`' algorithm and time limit, from
    /// `start` (values of the model's variables, e.g. an earlier solution; a
    /// start that violates the model is dropped): `Some` with the values and
    /// the solution when feasible, `None` when proven infeasible, an error
    /// when the solve ends without proof.
    pub fn solve_from(
        &self,
        options: &IkOptions,
        start: Option<&[f64]>,
    ) -> Result<Option<(Vec<f64>, ModelSolution)>, GraspError> {
        solve_model(&self.model, options, start)
    }

    /// Binaries of the model once encoded (logarithmic SOS encodings).
    pub fn binaries(&self) -> Result<usize, GraspError> {
        encoded_binaries(&self.model, "IK model")
    }

    /// Binaries and general integers of the model once encoded with `encoding`.
    pub fn integers_under(&self, encoding: SosEncoding) -> Result<(usize, usize), GraspError> {
        encoded_integers(&self.model, encoding, "IK model")
    }

    /// [`IkModel::solve_from`] with default options and no start.
    pub fn solve(&self) -> Result<Option<(Vec<f64>, ModelSolution)>, GraspError> {
        self.solve_from(&IkOptions::default(), None)
    }
}

/// Builds and solves the IK model with the default options; `None` when the
/// model is proven infeasible, an error when the solve ends without proof.
pub fn solve_ik(
    gripper: &Gripper,
    targets: &[Contact],
    options: &IkOptions,
) -> Result<Option<(IkAnswer, ModelSolution)>, GraspError> {
    let ik = IkModel::build(gripper, targets, options)?;
    match ik.solve_from(options, None)? {
        Some((values, s)) => Ok(Some((ik.reconstruct(gripper, targets, &values)?, s))),
        None => Ok(None),
    }
}

/// Is the BBNode with these finger targets feasible for the relaxed IK?
/// `Some(solution)` when feasible, `None` when proven infeasible, an error
/// when the solve ends without proof (never taken for infeasible).
pub fn node_feasible(
    gripper: &Gripper,
    targets: &[FingerTarget],
    options: &IkOptions,
) -> Result<Option<ModelSolution>, GraspError> {
    Ok(IkModel::build_node(gripper, targets, options)?
        .solve_from(options, None)?
        .map(|(_, s)| s))
}

/// Refuses a target count other than the fingers', no cells, a negative
/// or non-finite eps and non-finite targets.
fn check_inputs(
    gripper: &Gripper,
    targets: &[FingerTarget],
    options: &IkOptions,
) -> Result<(), GraspError> {
    options.check(gripper, targets.len())?;
    if !(options.eps.is_finite() && options.eps >= 0.0) {
        return Err(GraspError::input(
            "eps",
            format!("must be at least 0, got {}", options.eps),
        ));
    }
    for (i, t) in targets.iter().enumerate() {
        t.check(i)?;
    }
    Ok(())
}

/// A variable of its own for an interpolated quantity, defined by one row:
/// the cones and the outer approximation's cuts then touch a few variables
/// instead of every grid weight (dense cuts made the masters slow).
fn defined(m: &mut Model, name: String, e: LinExpr, bound: f64) -> Result<LinExpr, GraspError> {
    let err = GraspError::model("IK model");
    let v = m
        .add_var(VarDef::continuous().bounds(-bound, bound).named(name))
        .map_err(err)?;
    m.add((LinExpr::from(v) - e).equals(0.0)).map_err(err)?;
    Ok(LinExpr::from(v))
}

/// Eq. 3: the object's rotation `R` as a convex combination over a grid of
/// rotation vectors in `[-pi, pi]^3` (`N + 1` breakpoints per axis) of
/// their rotations, each entry a variable of its own.
fn object_rotation(m: &mut Model, n: usize) -> Result<(Grid, Vec<Vec<LinExpr>>), GraspError> {
    let rot_axis = axis(-PI, PI, n);
    let grid = m
        .add_grid(vec![rot_axis; 3])
        .map_err(GraspError::model("IK model"))?;
    let mut r: Vec<Vec<LinExpr>> = Vec::with_capacity(3);
    for i in 0..3 {
        let mut row = Vec::with_capacity(3);
        for j in 0..3 {
            let entry =
                grid.interpolate(|w| rotation::exp(&Vector3::new(w[0], w[1], w[2]))[(i, j)]);
            row.push(defined(m, format!("R{i}{j}"), entry, 1.0)?);
        }
        r.push(row);
    }
    Ok((grid, r))
}

/// Eqs. 1-2 for one finger: a grid over the dofs on its chain, with the
/// fingertip point and normal interpolated from forward kinematics at the
/// grid points (the other dofs at mid-range: they do not move the finger).
struct FingerGrid {
    dofs: Vec<usize>,
    /// `None` for a finger no dof moves.
    grid: Option<Grid>,
    tip: Vec<LinExpr>,
    normal: Vec<LinExpr>,
    /// The largest distance of the tip from the palm over the grid.
    reach: f64,
}

impl FingerGrid {
    fn build(
        m: &mut Model,
        gripper: &Gripper,
        f: usize,
        n: usize,
    ) -> Result<FingerGrid, GraspError> {
        let mid = gripper.mid();
        let dofs = gripper.finger_dofs(f);
        let axes: Vec<Vec<f64>> = dofs
            .iter()
            .map(|&d| axis(gripper.dofs[d].lower, gripper.dofs[d].upper, n))
            .collect();
        let tip_at = |coords: &[f64]| -> Result<(Point3<f64>, Vector3<f64>), GraspError> {
            let mut q = mid.clone();
            for (&d, &c) in dofs.iter().zip(coords) {
                q[d] = c;
            }
            let kin = gripper.forward(&q)?;
            Ok((kin.tip_points[f], kin.tip_normals[f]))
        };
        if axes.is_empty() {
            let (p, nv) = tip_at(&[])?;
            return Ok(FingerGrid {
                dofs,
                grid: None,
                tip: (0..3).map(|c| LinExpr::from(p[c])).collect(),
                normal: (0..3).map(|c| LinExpr::from(nv[c])).collect(),
                reach: p.coords.norm(),
            });
        }
        let grid = m.add_grid(axes).map_err(GraspError::model("IK model"))?;
        let mut at = std::collections::HashMap::new();
        let mut reach: f64 = 0.0;
        for (idx, _) in grid.points() {
            let coords = grid.coordinates(&idx).expect("a grid point");
            let value = tip_at(&coords)?;
            reach = reach.max(value.0.coords.norm());
            at.insert(idx, value);
        }
        let pick = |c: usize, normal: bool| -> LinExpr {
            grid.points()
                .map(|(idx, w)| {
                    let (p, nv) = at[&idx];
                    (w, if normal { nv[c] } else { p[c] })
                })
                .collect()
        };
        let mut tip = Vec::with_capacity(3);
        let mut normal = Vec::with_capacity(3);
        for c in 0..3 {
            tip.push(defined(
                m,
                format!("tip{f}_{c}"),
                pick(c, false),
                f64::INFINITY,
            )?);
        }
        for c in 0..3 {
            normal.push(defined(m, format!("normal{f}_{c}"), pick(c, true), 1.0)?);
        }
        Ok(FingerGrid {
            dofs,
            grid: Some(grid),
            tip,
            normal,
            reach,
        })
    }
}

/// `R v` for a constant vector `v`, as three expressions.
fn rotate(r: &[Vec<LinExpr>], v: &Vector3<f64>) -> Vec<LinExpr> {
    (0..3)
        .map(|c| (0..3).map(|j| v[j] * r[c][j].clone()).sum())
        .collect()
}

/// Finger `f`'s target rows: Eqs. 4 and 7 at a point, Eqs. 6 and 8 for
/// every sphere and cone of a region.
fn target_rows(
    m: &mut Model,
    f: usize,
    target: &FingerTarget,
    finger: &FingerGrid,
    r: &[Vec<LinExpr>],
    t: &[Var; 3],
    eps: f64,
) -> Result<(), GraspError> {
    match target {
        FingerTarget::Point(c) => {
            rows::tip_on_point(m, f, &finger.tip, &rotate(r, &c.point.coords), t)?;
            let axis = rotate(r, &c.inward_normal.normalize());
            rows::normal_in_cone(m, format!("finger{f}_normal0"), &finger.normal, &axis, eps)
        }
        FingerTarget::Region { spheres, cones } => {
            for (k, s) in spheres.iter().enumerate() {
                let centre = rotate(r, &s.center.coords);
                rows::tip_in_sphere(m, (f, k), &finger.tip, &centre, t, s.radius2)?;
            }
            for (k, c) in cones.iter().enumerate() {
                let axis = rotate(r, &c.axis.normalize());
                rows::normal_in_cone(
                    m,
                    format!("finger{f}_normal{k}"),
                    &finger.normal,
                    &axis,
                    c.eps,
                )?;
            }
            Ok(())
        }
    }
}

/// A dof on two fingers' chains (the Barrett spread): equal marginals on
/// both fingers' grids.
fn shared_dofs(m: &mut Model, fingers: &[FingerGrid], n: usize) -> Result<(), GraspError> {
    let err = GraspError::model("IK model");
    for (a, fa) in fingers.iter().enumerate() {
        for fb in &fingers[a + 1..] {
            let (Some(ga), Some(gb)) = (&fa.grid, &fb.grid) else {
                continue;
            };
            for (ia, d) in fa.dofs.iter().enumerate() {
                if let Some(ib) = fb.dofs.iter().position(|x| x == d) {
                    for j in 0..=n {
                        m.add((ga.marginal(ia, j) - gb.marginal(ib, j)).equals(0.0))
                            .map_err(err)?;
                    }
                }
            }
        }
    }
    Ok(())
}
